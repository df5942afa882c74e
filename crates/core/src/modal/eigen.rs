//! The generalized symmetric-definite eigenproblem K φ = λ M φ, λ = ω².
//!
//! Sparse solver: shift-invert. With K − σM = Pᵀ L Lᵀ P (sparse Cholesky,
//! AMD ordering P) the symmetric standard operator
//! A = L⁻¹ P M Pᵀ L⁻ᵀ has eigenvalues θ = 1/(λ − σ) and eigenvectors
//! y = Lᵀ P φ, so the *lowest* λ become the *largest* θ, which faer's
//! Krylov–Schur (`partial_self_adjoint_eigen`, full re-orthogonalization)
//! finds quickly. We use the symmetric form with the two Cholesky half
//! solves rather than Lanczos on (K − σM)⁻¹M in the M-inner product
//! (ARPACK mode 3) because faer's Krylov–Schur only takes a standard
//! symmetric operator; the two are mathematically equivalent. σ is slightly
//! negative so that a singular K (a mechanism) still gives a definite
//! K − σM; such modes come out at ≈ 0 Hz.
//!
//! The Ritz vectors are then refined by a Rayleigh–Ritz projection onto the
//! computed subspace (dense, small), which makes ΦᵀMΦ = I to rounding, and
//! every pair is checked by its residual ‖Kφ − λMφ‖ / ‖Kφ‖.
//!
//! Dense reference (tests, small models): M = L Lᵀ, eigen-decomposition of
//! L⁻¹ K L⁻ᵀ, φ = L⁻ᵀ u.

use super::ModalError;
use crate::fe::sparse::{SparseCholesky, SparseMatrix, add_scaled, mat_vec};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::matrix_free::LinOp;
use faer::matrix_free::eigen::{
    PartialEigenParams, partial_self_adjoint_eigen, partial_self_adjoint_eigen_scratch,
};
use faer::reborrow::ReborrowMut;
use faer::{Mat, MatMut, MatRef, Par, Side};

/// Relative level of ‖Kφ‖ (against ‖K‖₁‖φ‖) below which a mode counts as
/// rigid in the residual: ‖Kφ − λMφ‖ / max(‖Kφ‖, 10⁻⁸ ‖K‖₁ ‖φ‖).
pub const RIGID_FLOOR: f64 = 1e-8;

/// Relative residual above which a Krylov–Schur pair is refined by inverse
/// iteration (well below the acceptance limit of the modal
/// analysis, so that a healthy solve is left as it is).
pub const REFINE_ABOVE: f64 = 1e-7;

/// Most inverse-iteration steps of the refinement of one pair.
const REFINE_STEPS: usize = 6;

/// Largest model (free DOFs) the dense fallback of [`lowest_modes`] takes:
/// its n × n matrices (a few copies, 8 bytes an entry) stay near 0.5 GB and
/// the dense decomposition within about a minute.
pub const DENSE_FALLBACK_MAX_DOFS: usize = 4000;

/// Krylov subspace size for `nev` wanted pairs (faer's Krylov–Schur needs
/// it strictly below the model size, else it panics).
fn krylov_dim(nev: usize, n: usize) -> usize {
    (2 * nev + 20).max(40).min(n)
}

/// The most pairs the sparse solver can be asked for on `n` free DOFs: the
/// largest `nev` whose Krylov subspace stays below `n`.
pub fn max_sparse_modes(n: usize) -> usize {
    if n <= 41 { 0 } else { (n - 21) / 2 }
}

/// Default spectral shift σ = −(2π · 0.1 Hz)², rad²/s².
pub const DEFAULT_SHIFT: f64 = -0.394_784_176_043_574_3;

/// Eigenpairs on the free DOFs.
#[derive(Debug, Clone)]
pub struct EigenPairs {
    /// λ = ω² ascending, rad²/s².
    pub eigenvalues: Vec<f64>,
    /// Mass-normalised eigenvectors (columns), free DOFs.
    pub vectors: Mat<f64>,
    /// Relative residual ‖Kφ − λMφ‖ / max(‖Kφ‖, 10⁻⁸ ‖K‖₁ ‖φ‖) of each pair.
    pub residuals: Vec<f64>,
}

#[derive(Debug)]
struct ShiftInvert<'a> {
    chol: &'a SparseCholesky,
    m: &'a SparseMatrix,
    fwd: Vec<usize>,
}

impl LinOp<f64> for ShiftInvert<'_> {
    fn apply_scratch(&self, rhs_ncols: usize, _par: Par) -> StackReq {
        let n = self.fwd.len();
        StackReq::all_of(&[
            StackReq::new::<f64>(n),
            StackReq::new::<f64>(n),
            self.chol.scratch(rhs_ncols),
        ])
    }
    fn nrows(&self) -> usize {
        self.fwd.len()
    }
    fn ncols(&self) -> usize {
        self.fwd.len()
    }
    fn apply(
        &self,
        mut out: MatMut<'_, f64>,
        rhs: MatRef<'_, f64>,
        _par: Par,
        stack: &mut MemStack,
    ) {
        let n = self.fwd.len();
        let (mut w, stack) = stack.make_with(n, |_| 0.0f64);
        let (mut u, stack) = stack.make_with(n, |_| 0.0f64);
        for j in 0..rhs.ncols() {
            let mut col = out.rb_mut().col_mut(j);
            col.copy_from(rhs.col(j));
            self.chol.half_solve_lt(col.rb_mut().as_mat_mut(), stack);
            for (i, f) in self.fwd.iter().enumerate() {
                w[*f] = col[i];
            }
            mat_vec(self.m, &w, &mut u);
            for (i, f) in self.fwd.iter().enumerate() {
                col[i] = u[*f];
            }
            self.chol.half_solve_l(col.rb_mut().as_mat_mut(), stack);
        }
    }
    fn conj_apply(
        &self,
        out: MatMut<'_, f64>,
        rhs: MatRef<'_, f64>,
        par: Par,
        stack: &mut MemStack,
    ) {
        self.apply(out, rhs, par, stack);
    }
}

/// Deterministic pseudo-random start vector (splitmix64), so that no mode
/// is missed by symmetry and results are reproducible.
fn start_vector(n: usize) -> Mat<f64> {
    let mut s: u64 = 0x9E37_79B9_7F4A_7C15;
    Mat::from_fn(n, 1, |_, _| {
        s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    })
}

/// The `n_modes` lowest eigenpairs of K φ = λ M φ by shift-invert
/// Krylov–Schur with shift `sigma` (rad²/s², < the lowest λ).
///
/// One strategy for every request:
/// - when the Krylov subspace for `n_modes` would span the whole model, the
///   dense [`dense_shift_invert`] solves it (up to
///   [`DENSE_FALLBACK_MAX_DOFS`]; beyond that, [`ModalError::TooManyModes`]);
/// - every pair above [`REFINE_ABOVE`] is refined by inverse iteration;
/// - a Krylov solve that leaves a pair above the acceptance limit, fails to
///   converge or returns dependent Ritz vectors (a tight cluster) starts
///   again with more vectors than asked for (guard vectors, dropped
///   afterwards), at most [`GUARD_ATTEMPTS`] times, falling back to the
///   dense solver once the guard vectors would fill the model. A healthy
///   solve is done once.
pub fn lowest_modes(
    k: &SparseMatrix,
    m: &SparseMatrix,
    n_modes: usize,
    sigma: f64,
) -> Result<EigenPairs, ModalError> {
    let n = k.nrows();
    let nev = n_modes.min(n);
    if nev == 0 {
        return Err(ModalError::NotConverged("the model has no free DOF".into()));
    }
    let dense_ok = n <= DENSE_FALLBACK_MAX_DOFS;
    if krylov_dim(nev, n) >= n && !dense_ok {
        return Err(ModalError::TooManyModes {
            requested: nev,
            n_free: n,
            max_modes: max_sparse_modes(n),
        });
    }
    let shifted = add_scaled(k, m, -sigma);
    let chol = SparseCholesky::new(&shifted).map_err(|e| {
        ModalError::NotConverged(format!(
            "K − σM is not positive definite (σ = {sigma:.3e}): {e:?}; the mass matrix may be singular"
        ))
    })?;
    // The most vectors a solve may use: the whole model densely, else the
    // largest Krylov request.
    let most = if dense_ok { n } else { max_sparse_modes(n) };
    let mut search = nev;
    let mut attempt = 0;
    loop {
        let dense = krylov_dim(search, n) >= n;
        let solved = if dense {
            dense_shift_invert(k, m, search, sigma)
        } else {
            krylov_schur(k, m, &chol, search)
        };
        let next = (search + (nev / 4).max(20)).min(most);
        let last = dense || attempt == GUARD_ATTEMPTS || next <= search;
        let mut pairs = match solved {
            Ok(p) => truncate(p, nev),
            Err(e) if last => return Err(e),
            Err(_) => {
                attempt += 1;
                search = next;
                continue;
            }
        };
        refine(k, m, &chol, &mut pairs);
        let worst = pairs.residuals.iter().copied().fold(0.0f64, f64::max);
        if worst <= super::RESIDUAL_LIMIT || last {
            return Ok(pairs);
        }
        attempt += 1;
        search = next;
    }
}

/// How many times [`lowest_modes`] starts again with guard vectors.
pub const GUARD_ATTEMPTS: usize = 2;

/// The first `p` pairs of `pairs`.
fn truncate(mut pairs: EigenPairs, p: usize) -> EigenPairs {
    if pairs.eigenvalues.len() > p {
        pairs.eigenvalues.truncate(p);
        pairs.residuals.truncate(p);
        pairs.vectors = pairs.vectors.subcols(0, p).to_owned();
    }
    pairs
}

/// `nev` pairs from faer's Krylov–Schur on the shift-inverted operator of
/// `chol` (K − σM) and `m`, then the Rayleigh–Ritz projection on K, M.
fn krylov_schur(
    k: &SparseMatrix,
    m: &SparseMatrix,
    chol: &SparseCholesky,
    nev: usize,
) -> Result<EigenPairs, ModalError> {
    let n = m.nrows();
    let op = ShiftInvert {
        chol,
        m,
        fwd: chol.perm_fwd(),
    };
    let mut params = PartialEigenParams::default();
    params.max_dim = krylov_dim(nev, n);
    params.min_dim = (nev + 10).min(params.max_dim);
    params.max_restarts = 1000;
    let v0 = start_vector(n);
    // Scale of θ for the absolute tolerance: a few power steps from v0.
    let theta_scale = {
        let mut buf = MemBuffer::new(op.apply_scratch(1, Par::Seq));
        let mut x = v0.clone();
        let mut y = Mat::<f64>::zeros(n, 1);
        let mut est = 0.0;
        for _ in 0..4 {
            let nx = x.norm_l2();
            x /= nx;
            op.apply(y.as_mut(), x.as_ref(), Par::Seq, MemStack::new(&mut buf));
            est = y.norm_l2();
            std::mem::swap(&mut x, &mut y);
        }
        est
    };
    let tol = 1e-12 * theta_scale.max(f64::MIN_POSITIVE);
    let mut vecs = Mat::<f64>::zeros(n, nev);
    let mut vals = vec![0.0; nev];
    let mut buf = MemBuffer::new(partial_self_adjoint_eigen_scratch(
        &op,
        nev,
        Par::Seq,
        params,
    ));
    let info = partial_self_adjoint_eigen(
        vecs.as_mut(),
        &mut vals,
        &op,
        v0.col(0),
        tol,
        Par::Seq,
        MemStack::new(&mut buf),
        params,
    );
    if info.n_converged_eigen < nev {
        return Err(ModalError::PartlyConverged {
            converged: info.n_converged_eigen,
            wanted: nev,
        });
    }
    // φ = Pᵀ L⁻ᵀ y.
    let fwd = &op.fwd;
    let mut ws = chol.workspace(nev);
    chol.half_solve_lt(vecs.as_mut(), MemStack::new(&mut ws));
    let mut phi = Mat::<f64>::zeros(n, nev);
    for j in 0..nev {
        for (i, f) in fwd.iter().enumerate() {
            phi[(*f, j)] = vecs[(i, j)];
        }
    }
    rayleigh_ritz(k, m, phi)
}

/// Inverse iteration on each pair whose residual is above [`REFINE_ABOVE`]:
/// x ← (K − σM)⁻¹ M φ, mass-normalised, λ its Rayleigh quotient. The
/// Rayleigh–Ritz combination of a large Krylov block can leave
/// round-off-level components of very stiff local motions in a mode (its
/// eigenvalue exact to 12 digits, its residual ‖Kφ − λMφ‖/‖Kφ‖ not); one
/// step divides them by (λ_stiff − σ)/(λ − σ). The vector is iterated
/// alone (no new combination with the block, which would bring such
/// components back), and a step is kept only while it lowers the residual:
/// repeated steps drift towards the lower neighbours.
fn refine(k: &SparseMatrix, m: &SparseMatrix, chol: &SparseCholesky, pairs: &mut EigenPairs) {
    let n = pairs.vectors.nrows();
    let k_norm = norm_1(k);
    let mut ws = chol.workspace(1);
    let (mut kx, mut mx) = (vec![0.0; n], vec![0.0; n]);
    for j in 0..pairs.eigenvalues.len() {
        for _ in 0..REFINE_STEPS {
            if pairs.residuals[j] <= REFINE_ABOVE {
                break;
            }
            let phi: Vec<f64> = (0..n).map(|i| pairs.vectors[(i, j)]).collect();
            mat_vec(m, &phi, &mut mx);
            let mut x = Mat::from_fn(n, 1, |i, _| mx[i]);
            chol.solve_in_place(x.as_mut(), MemStack::new(&mut ws));
            let mut x: Vec<f64> = (0..n).map(|i| x[(i, 0)]).collect();
            mat_vec(m, &x, &mut mx);
            mat_vec(k, &x, &mut kx);
            let xmx: f64 = x.iter().zip(&mx).map(|(a, b)| a * b).sum();
            let xkx: f64 = x.iter().zip(&kx).map(|(a, b)| a * b).sum();
            if xmx.is_nan() || xmx <= 0.0 {
                break;
            }
            let (s, lambda) = (xmx.sqrt().recip(), xkx / xmx);
            // Keep the sign convention of the pair.
            let dot: f64 = x.iter().zip(&phi).map(|(a, b)| a * b).sum();
            let s = if dot < 0.0 { -s } else { s };
            for ((a, b), c) in x.iter_mut().zip(kx.iter_mut()).zip(mx.iter_mut()) {
                *a *= s;
                *b *= s;
                *c *= s;
            }
            let r = residual(&kx, &mx, &x, lambda, k_norm);
            if r.is_nan() || r >= pairs.residuals[j] {
                break;
            }
            for (i, v) in x.iter().enumerate() {
                pairs.vectors[(i, j)] = *v;
            }
            pairs.eigenvalues[j] = lambda;
            pairs.residuals[j] = r;
        }
    }
}

/// ‖K‖₁ (largest column sum): the round-off floor of ‖Kφ‖ for a (nearly)
/// rigid mode, where ‖Kφ‖ itself is noise.
fn norm_1(k: &SparseMatrix) -> f64 {
    (0..k.ncols())
        .map(|j| k.val_of_col(j).iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0f64, f64::max)
}

/// ‖Kφ − λMφ‖ / max(‖Kφ‖, 10⁻⁸ ‖K‖₁ ‖φ‖) from Kφ, Mφ and φ.
fn residual(kv: &[f64], mv: &[f64], phi: &[f64], lambda: f64, k_norm: f64) -> f64 {
    let (mut r2, mut k2, mut p2) = (0.0, 0.0, 0.0);
    for ((k, m), p) in kv.iter().zip(mv).zip(phi) {
        let r = k - lambda * m;
        r2 += r * r;
        k2 += k * k;
        p2 += p * p;
    }
    let scale = k2
        .sqrt()
        .max(RIGID_FLOOR * k_norm * p2.sqrt())
        .max(f64::MIN_POSITIVE);
    r2.sqrt() / scale
}

/// Rayleigh–Ritz on the column space of `phi`: solves the projected
/// problem (ΦᵀKΦ) q = λ (ΦᵀMΦ) q densely and returns Φq, ascending and
/// mass-normalised, with residuals.
pub fn rayleigh_ritz(
    k: &SparseMatrix,
    m: &SparseMatrix,
    phi: Mat<f64>,
) -> Result<EigenPairs, ModalError> {
    let (n, p) = (phi.nrows(), phi.ncols());
    let kp = sparse_times(k, phi.as_ref());
    let mp = sparse_times(m, phi.as_ref());
    let kr = phi.transpose() * &kp;
    let mr = phi.transpose() * &mp;
    let kr = symmetrize(kr);
    let mr = symmetrize(mr);
    let (lambda, q) = dense_generalized(kr.as_ref(), mr.as_ref())?;
    let vectors = &phi * &q;
    let mut out = EigenPairs {
        eigenvalues: lambda,
        vectors,
        residuals: vec![0.0; p],
    };
    normalise_signs(&mut out.vectors);
    let kv = sparse_times(k, out.vectors.as_ref());
    let mv = sparse_times(m, out.vectors.as_ref());
    let k_norm = norm_1(k);
    for j in 0..p {
        let col = |a: &Mat<f64>| -> Vec<f64> { (0..n).map(|i| a[(i, j)]).collect() };
        out.residuals[j] = residual(
            &col(&kv),
            &col(&mv),
            &col(&out.vectors),
            out.eigenvalues[j],
            k_norm,
        );
    }
    Ok(out)
}

fn symmetrize(a: Mat<f64>) -> Mat<f64> {
    let n = a.nrows();
    Mat::from_fn(n, n, |i, j| 0.5 * (a[(i, j)] + a[(j, i)]))
}

/// A X for sparse A and dense X.
pub fn sparse_times(a: &SparseMatrix, x: MatRef<'_, f64>) -> Mat<f64> {
    let mut y = Mat::<f64>::zeros(a.nrows(), x.ncols());
    let mut col = vec![0.0; a.nrows()];
    let mut out = vec![0.0; a.nrows()];
    for j in 0..x.ncols() {
        for i in 0..x.nrows() {
            col[i] = x[(i, j)];
        }
        mat_vec(a, &col, &mut out);
        for i in 0..a.nrows() {
            y[(i, j)] = out[i];
        }
    }
    y
}

/// Makes the largest-magnitude entry of each column positive (first one
/// among equals), so shapes have a reproducible sign.
pub fn normalise_signs(v: &mut Mat<f64>) {
    for j in 0..v.ncols() {
        let mut best = (0usize, 0.0f64);
        for i in 0..v.nrows() {
            if v[(i, j)].abs() > best.1.abs() * (1.0 + 1e-9) {
                best = (i, v[(i, j)]);
            }
        }
        if best.1 < 0.0 {
            for i in 0..v.nrows() {
                v[(i, j)] = -v[(i, j)];
            }
        }
    }
}

/// Dense K q = λ M q for symmetric K and SPD M: all pairs, ascending,
/// qᵀ M q = I.
pub fn dense_generalized(
    k: MatRef<'_, f64>,
    m: MatRef<'_, f64>,
) -> Result<(Vec<f64>, Mat<f64>), ModalError> {
    let n = k.nrows();
    let llt = m.llt(Side::Lower).map_err(|e| {
        ModalError::NotConverged(format!("mass matrix not positive definite: {e:?}"))
    })?;
    let l = llt.L();
    // A = L⁻¹ K L⁻ᵀ.
    let mut a = k.to_owned();
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(l, a.as_mut(), Par::Seq);
    let mut at = a.transpose().to_owned();
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(l, at.as_mut(), Par::Seq);
    let a = symmetrize(at);
    let evd = a
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| ModalError::NotConverged(format!("dense eigensolver: {e:?}")))?;
    let lambda: Vec<f64> = (0..n).map(|i| evd.S().column_vector()[i]).collect();
    let mut q = evd.U().to_owned();
    faer::linalg::triangular_solve::solve_upper_triangular_in_place(
        l.transpose(),
        q.as_mut(),
        Par::Seq,
    );
    Ok((lambda, q))
}

/// The `n_modes` lowest pairs of a small model by dense shift-invert:
/// K − σM = L Lᵀ, eigen-decomposition of L⁻¹ M L⁻ᵀ (θ = 1/(λ − σ)), so a
/// singular M (massless DOFs, lumped mass without rotary inertia) is fine:
/// its massless modes have θ = 0 and are never among the lowest.
pub fn dense_shift_invert(
    k: &SparseMatrix,
    m: &SparseMatrix,
    n_modes: usize,
    sigma: f64,
) -> Result<EigenPairs, ModalError> {
    let a = symmetrize(add_scaled(k, m, -sigma).to_dense());
    let md = symmetrize(m.to_dense());
    let llt = a.llt(Side::Lower).map_err(|e| {
        ModalError::NotConverged(format!(
            "K − σM not positive definite (σ = {sigma:.3e}): {e:?}"
        ))
    })?;
    let l = llt.L();
    let mut b = md.clone();
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(l, b.as_mut(), Par::Seq);
    let mut bt = b.transpose().to_owned();
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(l, bt.as_mut(), Par::Seq);
    let evd = symmetrize(bt)
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| ModalError::NotConverged(format!("dense eigensolver: {e:?}")))?;
    let n = a.nrows();
    let theta: Vec<f64> = (0..n).map(|i| evd.S().column_vector()[i]).collect();
    let top = theta.iter().fold(0.0f64, |t, x| t.max(*x));
    // Ascending θ: the largest (lowest λ) are last.
    let massive = theta.iter().filter(|t| **t > 1e-12 * top).count();
    let p = n_modes.min(massive);
    let mut y = Mat::<f64>::zeros(n, p);
    for j in 0..p {
        for i in 0..n {
            y[(i, j)] = evd.U()[(i, n - 1 - j)];
        }
    }
    faer::linalg::triangular_solve::solve_upper_triangular_in_place(
        l.transpose(),
        y.as_mut(),
        Par::Seq,
    );
    rayleigh_ritz(k, m, y)
}

/// Dense reference for the whole spectrum of a (small) sparse model.
pub fn dense_modes(k: &SparseMatrix, m: &SparseMatrix) -> Result<EigenPairs, ModalError> {
    let kd = symmetrize(k.to_dense());
    let md = symmetrize(m.to_dense());
    let (lambda, mut q) = dense_generalized(kd.as_ref(), md.as_ref())?;
    normalise_signs(&mut q);
    let p = lambda.len();
    Ok(EigenPairs {
        eigenvalues: lambda,
        vectors: q,
        residuals: vec![0.0; p],
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fe::MassMatrix;
    use crate::fe::{BeamProperties, Group, ModelBuilder, SectionProperties, Vec3};

    /// Simply supported beam in 3D (fork supports), `n` elements.
    fn ss_beam(n: usize, shear: bool) -> crate::fe::Model {
        let s = SectionProperties {
            area_m2: 0.825,
            i_y_m4: 0.2016,
            i_z_m4: 0.0692,
            torsion_constant_m4: 0.1486,
            shear_area_y_m2: 0.325,
            shear_area_z_m2: 0.5,
            width_m: None,
            height_m: None,
            top_above_axis_m: None,
            bottom_below_axis_m: None,
        };
        let p = BeamProperties::new(34.5e9, 14.4e9, 2500.0, s, 2062.5, None);
        let mut b = ModelBuilder::new();
        let nodes = b
            .add_member(
                Vec3::zeros(),
                Vec3::new(22.0, 0.0, 0.0),
                n,
                p,
                shear,
                MassMatrix::Consistent,
                Group::Other,
            )
            .unwrap();
        for d in [0, 1, 2, 3] {
            b.fix(nodes[0], d).unwrap();
        }
        for d in [1, 2, 3] {
            b.fix(nodes[n], d).unwrap();
        }
        b.build().unwrap()
    }

    #[test]
    fn sparse_shift_invert_matches_the_dense_reference() {
        let m = ss_beam(16, true);
        let dense = dense_modes(&m.k, &m.m).unwrap();
        let sparse = lowest_modes(&m.k, &m.m, 12, DEFAULT_SHIFT).unwrap();
        for j in 0..12 {
            let (a, b) = (sparse.eigenvalues[j], dense.eigenvalues[j]);
            assert!((a - b).abs() <= 1e-9 * b, "mode {j}: {a} vs {b}");
            assert!(
                sparse.residuals[j] < 1e-9,
                "residual {}",
                sparse.residuals[j]
            );
        }
        // ΦᵀMΦ = I.
        let mp = sparse_times(&m.m, sparse.vectors.as_ref());
        let g = sparse.vectors.transpose() * &mp;
        for i in 0..12 {
            for j in 0..12 {
                let e = if i == j { 1.0 } else { 0.0 };
                assert!((g[(i, j)] - e).abs() < 1e-10, "({i},{j}) = {}", g[(i, j)]);
            }
        }
    }

    #[test]
    fn many_modes_fall_back_to_the_dense_solver() {
        // 16 elements: 94 free DOFs. 40 modes need a Krylov subspace of
        // 100 ≥ 94, which made faer's Krylov–Schur panic.
        let m = ss_beam(16, true);
        let n = m.dofs.n_free();
        assert!(krylov_dim(40, n) >= n, "{n} free DOFs");
        let dense = dense_modes(&m.k, &m.m).unwrap();
        for nev in [40, n] {
            let p = lowest_modes(&m.k, &m.m, nev, DEFAULT_SHIFT).unwrap();
            assert_eq!(p.eigenvalues.len(), nev);
            for j in 0..nev {
                let (a, b) = (p.eigenvalues[j], dense.eigenvalues[j]);
                assert!((a - b).abs() <= 1e-8 * b, "mode {j}: {a} vs {b}");
            }
        }
        // Just below the limit the sparse solver still runs.
        let nev = max_sparse_modes(n);
        assert!(krylov_dim(nev, n) < n);
        let p = lowest_modes(&m.k, &m.m, nev, DEFAULT_SHIFT).unwrap();
        assert_eq!(p.eigenvalues.len(), nev);
    }

    #[test]
    fn dense_shift_invert_handles_massless_rotations() {
        // Lumped translational mass only: M is singular in the rotations.
        let mut m = ss_beam(4, false);
        let dense = {
            let all = dense_modes(&m.k, &m.m).unwrap();
            all.eigenvalues
        };
        let si = dense_shift_invert(&m.k, &m.m, 6, DEFAULT_SHIFT).unwrap();
        for j in 0..6 {
            assert!((si.eigenvalues[j] - dense[j]).abs() <= 1e-9 * dense[j]);
        }
        // Now drop every rotational mass.
        let keep: Vec<faer::sparse::Triplet<usize, usize, f64>> = {
            let mut t = Vec::new();
            let n = m.m.nrows();
            let dense_m = m.m.to_dense();
            for i in 0..n {
                let rot = m.dofs.free_to_full()[i] % 6 >= 3;
                if !rot {
                    t.push(faer::sparse::Triplet::new(
                        i,
                        i,
                        dense_m[(i, i)].abs() + 1.0,
                    ));
                }
            }
            t
        };
        m.m = crate::fe::sparse::from_triplets(m.m.nrows(), &keep);
        let si = dense_shift_invert(&m.k, &m.m, 4, DEFAULT_SHIFT).unwrap();
        assert_eq!(si.eigenvalues.len(), 4);
        assert!(si.eigenvalues.iter().all(|l| l.is_finite() && *l > 0.0));
        assert!(si.residuals.iter().all(|r| *r < 1e-9), "{:?}", si.residuals);
    }
}
