//! The linear solve of a step: the effective system K̂ Δu = R of the module
//! docs, reduced per car by the constant blocks V_k⁻¹, h_c and (I − E_k),
//! and on the bridge either by the Schur complement on the modes or by the
//! Woodbury identity on the contacts. Also the small dense kernels the
//! stepper shares.

use super::super::SimError;
use super::super::scheme::NewmarkCoefficients;
use super::contact::{Contacts, Tyre};
use super::system::{Car, CarBlock, CoupledSystem, Elimination};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::{Mat, Par};
use nalgebra::{DMatrix, DVector};

/// Column-major small dense matrix times vector: y ← y + A x (n × n).
#[inline]
pub(super) fn matvec_add(a: &[f64], n: usize, x: &[f64], y: &mut [f64]) {
    for (j, col) in a.chunks_exact(n).enumerate() {
        let xj = x[j];
        if xj != 0.0 {
            for (yi, aij) in y.iter_mut().zip(col) {
                *yi += aij * xj;
            }
        }
    }
}

/// Dot product with four partial sums, so that it vectorizes (a plain
/// floating-point reduction does not).
#[inline]
pub(super) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0f64; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        acc[0] += x[0] * y[0];
        acc[1] += x[1] * y[1];
        acc[2] += x[2] * y[2];
        acc[3] += x[3] * y[3];
    }
    let tail: f64 = ra.iter().zip(rb).map(|(x, y)| x * y).sum();
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

/// A car's step blocks: V⁻¹ (column-major), h_c per contact (flattened),
/// (I − E)ᵀ.
type CarBlocks = (Vec<f64>, Vec<f64>, Mat<f64>);

/// The constant blocks of car `k` with the contacts in `active` only:
/// V⁻¹ (column-major), h_c = V⁻¹g_c for every contact of the car (an
/// inactive one's is unused) and (I − E)ᵀ with E's rows and columns of
/// inactive contacts zero.
#[allow(clippy::too_many_arguments)]
fn car_blocks(
    k: usize,
    car: &CarBlock,
    coef: &NewmarkCoefficients,
    tyres: &[Tyre],
    active: &[bool],
    g_dof: &[usize],
    g_val: &[f64],
) -> Result<CarBlocks, SimError> {
    let fa = 1.0 + coef.alpha;
    let n = car.mass.nrows();
    let nc = tyres.len();
    let mut v = &car.mass * coef.c0 + (&car.damping * coef.c1 + &car.stiffness) * fa;
    for (t, _) in tyres.iter().zip(active).filter(|(_, a)| **a) {
        let g = dense_g(&g_dof[t.g.clone()], &g_val[t.g.clone()], n);
        v += &g * g.transpose() * t.w;
    }
    let v_inv = invert(&v, &format!("the step matrix of car {k}"))?;
    let mut h = Vec::with_capacity(nc * n);
    for t in tyres {
        let hc = &v_inv * dense_g(&g_dof[t.g.clone()], &g_val[t.g.clone()], n);
        h.extend(hc.iter());
    }
    // (I − E)ᵀ with E[c, d] = w_c g_cᵀ h_d over the active contacts.
    let mut imek_t = Mat::zeros(nc, nc);
    for a in 0..nc {
        let ta = &tyres[a];
        for b in 0..nc {
            let e = if active[a] && active[b] {
                let hb = &h[b * n..(b + 1) * n];
                let gh: f64 = g_dof[ta.g.clone()]
                    .iter()
                    .zip(&g_val[ta.g.clone()])
                    .map(|(&d, &gv)| gv * hb[d])
                    .sum();
                ta.w * gh
            } else {
                0.0
            };
            imek_t[(b, a)] = if a == b { 1.0 } else { 0.0 } - e;
        }
    }
    Ok((col_major(&v_inv), h, imek_t))
}

/// Whether the Woodbury form on the contacts (~2n_c²n_m + n_c³ per step)
/// costs less than the Schur complement on the modes (~n_m²n_c + n_m³).
fn woodbury_is_cheaper(fm: f64, fc: f64) -> bool {
    2.0 * fc * fc * fm + fc.powi(3) < fm * fm * fc + fm.powi(3)
}

fn invert(m: &DMatrix<f64>, what: &str) -> Result<DMatrix<f64>, SimError> {
    m.clone()
        .try_inverse()
        .filter(|inv| inv.iter().all(|v| v.is_finite()))
        .ok_or_else(|| SimError::Setup(format!("{what} is singular")))
}

pub(super) fn col_major(m: &DMatrix<f64>) -> Vec<f64> {
    // nalgebra stores column-major.
    m.as_slice().to_vec()
}

/// Expands a sparse generalized direction to a dense vector of length n.
pub(super) fn dense_g(dofs: &[usize], w: &[f64], n: usize) -> DVector<f64> {
    let mut v = DVector::zeros(n);
    for (&d, &wv) in dofs.iter().zip(w) {
        v[d] += wv;
    }
    v
}

/// A car's constant step blocks with its active contacts.
struct CarStep {
    /// V⁻¹, column-major.
    v_inv: Vec<f64>,
    /// (I − E_k)ᵀ.
    imek_t: Mat<f64>,
}

/// The constant blocks of the step matrix and the workspaces of its solve.
pub(super) struct StepSolve {
    /// Diagonal of the modal effective matrix,
    /// A_b = c₀ + (1+α)(c₁ 2ξω + ω²).
    a_b: Vec<f64>,
    /// 1 / A_b.
    inv_a_b: Vec<f64>,
    cars: Vec<CarStep>,
    /// h_c = V⁻¹g_c, flattened (each of its car's size), start per tyre.
    h: Vec<f64>,
    h_start: Vec<usize>,
    /// z_k = V_k⁻¹R_k (stacked).
    zv: Vec<f64>,
    /// Schur path: S, its LU factors' right-hand side and permutation.
    s: Mat<f64>,
    sol: Mat<f64>,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    /// Which elimination: Woodbury forced (`woodbury`), Schur forced, or
    /// (`auto`) the cheaper of the two for the contacts on the bridge at
    /// each step.
    woodbury: bool,
    auto: bool,
    /// The contacts on the bridge and in contact this step (internal
    /// order, so grouped by car), and per such contact (compact columns)
    /// b_c, the column of Y = B (I − E)ᵀ and, on the Schur path, ψ_c. An
    /// off-bridge contact has ψ = b = 0 and adds nothing to S or to the
    /// capacitance matrix, so both products run over the n_on contacts
    /// that do.
    on_idx: Vec<usize>,
    b_on: Mat<f64>,
    y_on: Mat<f64>,
    psi_on: Mat<f64>,
    /// (I − E_k)ᵀ restricted to a car's on-bridge contacts.
    imek_on: Mat<f64>,
    /// Woodbury path: A⁻¹Ψ (on-bridge columns), the capacitance matrix and
    /// its permutation and right-hand side.
    w1: Mat<f64>,
    cap: Mat<f64>,
    cperm: Vec<usize>,
    cperm_inv: Vec<usize>,
    csol: Mat<f64>,
    stack: MemBuffer,
}

impl StepSolve {
    /// Checks the mass matrices, factors the constant car blocks with every
    /// contact active, picks the elimination and sizes the workspaces.
    pub(super) fn new(
        sys: &CoupledSystem<'_>,
        coef: &NewmarkCoefficients,
        layout: &[Car],
        contacts: &Contacts,
    ) -> Result<Self, SimError> {
        let nm = sys.modal.omega.len();
        let nv = layout.last().map_or(0, |c| c.offset + c.n);
        let fa = 1.0 + coef.alpha;
        let a_b: Vec<f64> = (0..nm)
            .map(|i| {
                let om = sys.modal.omega[i];
                coef.c0 + fa * (coef.c1 * 2.0 * sys.modal.zeta[i] * om + om * om)
            })
            .collect();
        let inv_a_b = a_b.iter().map(|a| 1.0 / a).collect();
        let tyres = &contacts.tyres;
        let (g_dof, g_val) = contacts.g_arrays();
        let mut cars = Vec::with_capacity(sys.cars.len());
        let mut h = Vec::new();
        let mut h_start = vec![0; tyres.len()];
        let all_active = vec![true; tyres.len()];
        for (k, car) in sys.cars.iter().enumerate() {
            let (n, first, nc) = (layout[k].n, layout[k].first, layout[k].nc);
            invert(&car.mass, &format!("the mass matrix of car {k}"))?;
            let (v_inv, hk, imek_t) = car_blocks(
                k,
                car,
                coef,
                &tyres[first..first + nc],
                &all_active[first..first + nc],
                g_dof,
                g_val,
            )?;
            for i in 0..nc {
                h_start[first + i] = h.len() + i * n;
            }
            h.extend(hk);
            cars.push(CarStep { v_inv, imek_t });
        }

        let nc = tyres.len();
        // Schur on the modes costs ~n_m²n_c + n_m³ per step, Woodbury on
        // the contacts ~2n_c²n_m + n_c³: take the cheaper.
        let (fm, fc) = (nm as f64, nc as f64);
        let auto = sys.elimination == Elimination::Auto;
        let woodbury = nm > 0
            && nc > 0
            && match sys.elimination {
                Elimination::Auto => woodbury_is_cheaper(fm, fc),
                Elimination::Modes => false,
                Elimination::Contacts => true,
            };
        let (wn, wc) = if woodbury || auto { (nm, nc) } else { (0, 0) };
        let dim = nm.max(wc);
        let lu_req = faer::linalg::lu::partial_pivoting::factor::lu_in_place_scratch::<usize, f64>(
            dim,
            dim,
            Par::Seq,
            Default::default(),
        );
        let solve_req = faer::linalg::lu::partial_pivoting::solve::solve_in_place_scratch::<
            usize,
            f64,
        >(dim, 1, Par::Seq);
        let max_car_nc = layout.iter().map(|c| c.nc).max().unwrap_or(0);
        Ok(StepSolve {
            a_b,
            inv_a_b,
            cars,
            h,
            h_start,
            zv: vec![0.0; nv],
            s: Mat::zeros(nm, nm),
            sol: Mat::zeros(nm, 1),
            perm: vec![0; nm],
            perm_inv: vec![0; nm],
            woodbury,
            auto,
            on_idx: Vec::with_capacity(nc),
            b_on: Mat::zeros(nm, nc),
            y_on: Mat::zeros(nm, nc),
            psi_on: Mat::zeros(if woodbury && !auto { 0 } else { nm }, nc),
            imek_on: Mat::zeros(max_car_nc, max_car_nc),
            w1: Mat::zeros(wn, wc),
            cap: Mat::zeros(wc, wc),
            cperm: vec![0; wc],
            cperm_inv: vec![0; wc],
            csol: Mat::zeros(wc, 1),
            stack: MemBuffer::new(lu_req.or(solve_req)),
        })
    }

    /// Rebuilds the constant blocks of car `k` for the contacts now active
    /// (allocates; only when a tyre lifts off or touches down).
    pub(super) fn rebuild_car(
        &mut self,
        k: usize,
        car: &CarBlock,
        coef: &NewmarkCoefficients,
        layout: &Car,
        contacts: &Contacts,
    ) -> Result<(), SimError> {
        let (first, nc) = (layout.first, layout.nc);
        let (g_dof, g_val) = contacts.g_arrays();
        let (v_inv, h, imek_t) = car_blocks(
            k,
            car,
            coef,
            &contacts.tyres[first..first + nc],
            &contacts.active[first..first + nc],
            g_dof,
            g_val,
        )?;
        let start = if nc > 0 { self.h_start[first] } else { 0 };
        self.h[start..start + h.len()].copy_from_slice(&h);
        self.cars[k].v_inv = v_inv;
        self.cars[k].imek_t = imek_t;
        Ok(())
    }

    /// Solves K̂ Δu = R in place: `rhs` holds R (modes then cars) on entry
    /// and Δu on return. `v` is the train speed and `fa` = 1 + α. Returns
    /// false if the modal system is singular.
    pub(super) fn solve(
        &mut self,
        rhs: &mut [f64],
        layout: &[Car],
        contacts: &Contacts,
        v: f64,
        fa: f64,
    ) -> bool {
        let nm = self.a_b.len();
        let nv = self.zv.len();
        for (car, blocks) in layout.iter().zip(&self.cars) {
            let (o, n) = (car.offset, car.n);
            // z_k = V_k⁻¹ R_k.
            let z = &mut self.zv[o..o + n];
            z.fill(0.0);
            matvec_add(&blocks.v_inv, n, &rhs[nm + o..nm + o + n], z);
        }
        // b_c = w_c ψ_c + (1+α) v c_c ψ_c′ of the contacts on the bridge
        // (compact columns) and the modal right-hand side
        // R_b + Σ_c w_c ψ_c (g_cᵀ z).
        self.on_idx.clear();
        for (i, t) in contacts.tyres.iter().enumerate() {
            if !contacts.on[i] || !contacts.active[i] {
                continue;
            }
            let e = fa * v * t.c;
            let o = layout[t.car].offset;
            let (gd, gv) = contacts.g(t);
            let gz: f64 = gd.iter().zip(gv).map(|(&d, &w)| w * self.zv[o + d]).sum();
            let wgz = t.w * gz;
            let psi = contacts.psi.col_as_slice(i);
            let dpsi = contacts.dpsi.col_as_slice(i);
            let b = self.b_on.col_as_slice_mut(self.on_idx.len());
            // Zipped (not indexed) so that the loop has no bounds checks and
            // vectorizes; the same operations per element.
            for (((bm, rm), &pm), &dm) in b.iter_mut().zip(&mut rhs[..nm]).zip(psi).zip(dpsi) {
                *bm = t.w * pm + e * dm;
                *rm += wgz * pm;
            }
            self.on_idx.push(i);
        }
        let n_on = self.on_idx.len();
        // Δq from the Schur complement S = A_b + Σ_k Ψ_k (I − E_k) B_kᵀ.
        let dq_ok = if nm == 0 {
            true
        } else if n_on == 0 {
            for m in 0..nm {
                rhs[m] /= self.a_b[m];
            }
            true
        } else {
            // Y = B (I − E)ᵀ per car, over its on-bridge contacts (a
            // contiguous run of the compact columns: contacts are grouped
            // by car).
            let mut j0 = 0;
            while j0 < n_on {
                let k = contacts.tyres[self.on_idx[j0]].car;
                let first = layout[k].first;
                let mut j1 = j0;
                while j1 < n_on && contacts.tyres[self.on_idx[j1]].car == k {
                    j1 += 1;
                }
                let imek = &self.cars[k].imek_t;
                let nk = j1 - j0;
                for (a, &ia) in self.on_idx[j0..j1].iter().enumerate() {
                    for (b, &ib) in self.on_idx[j0..j1].iter().enumerate() {
                        self.imek_on[(a, b)] = imek[(ia - first, ib - first)];
                    }
                }
                faer::linalg::matmul::matmul(
                    self.y_on.as_mut().subcols_mut(j0, nk),
                    faer::Accum::Replace,
                    self.b_on.as_ref().subcols(j0, nk),
                    self.imek_on.as_ref().submatrix(0, 0, nk, nk),
                    1.0,
                    Par::Seq,
                );
                j0 = j1;
            }
            let woodbury = if self.auto {
                woodbury_is_cheaper(nm as f64, n_on as f64)
            } else {
                self.woodbury
            };
            if woodbury {
                self.solve_woodbury(&mut rhs[..nm], contacts)
            } else {
                for (j, &i) in self.on_idx.iter().enumerate() {
                    self.psi_on
                        .col_as_slice_mut(j)
                        .copy_from_slice(contacts.psi.col_as_slice(i));
                }
                self.solve_schur(&mut rhs[..nm])
            }
        };
        if !dq_ok {
            return false;
        }
        // rhs[..nm] = Δq. Car increments: Δx_k = z_k + Σ_c (b_cᵀΔq) h_c.
        rhs[nm..nm + nv].copy_from_slice(&self.zv);
        for (j, &i) in self.on_idx.iter().enumerate() {
            let t = &contacts.tyres[i];
            let o = layout[t.car].offset;
            let n = layout[t.car].n;
            let beta = dot(self.b_on.col_as_slice(j), &rhs[..nm]);
            let h = &self.h[self.h_start[i]..self.h_start[i] + n];
            for (r, hv) in rhs[nm + o..nm + o + n].iter_mut().zip(h) {
                *r += beta * hv;
            }
        }
        true
    }

    /// Solves S Δq = r in place with S = A_b + Ψ Yᵀ formed and factored
    /// (cost O(n_m² n_on + n_m³)). Returns false if S is singular.
    fn solve_schur(&mut self, r: &mut [f64]) -> bool {
        let nm = self.a_b.len();
        let n_on = self.on_idx.len();
        self.s.fill(0.0);
        for m in 0..nm {
            self.s[(m, m)] = self.a_b[m];
        }
        faer::linalg::matmul::matmul(
            self.s.as_mut(),
            faer::Accum::Add,
            self.psi_on.as_ref().subcols(0, n_on),
            self.y_on.as_ref().subcols(0, n_on).transpose(),
            1.0,
            Par::Seq,
        );
        let stack = MemStack::new(&mut self.stack);
        faer::linalg::lu::partial_pivoting::factor::lu_in_place(
            self.s.as_mut(),
            &mut self.perm,
            &mut self.perm_inv,
            Par::Seq,
            stack,
            Default::default(),
        );
        if (0..nm).any(|i| {
            let d = self.s[(i, i)];
            d == 0.0 || !d.is_finite()
        }) {
            return false;
        }
        self.sol.col_as_slice_mut(0).copy_from_slice(r);
        let perm = faer::perm::PermRef::new_checked(&self.perm, &self.perm_inv, nm);
        faer::linalg::lu::partial_pivoting::solve::solve_in_place(
            self.s.as_ref(),
            self.s.as_ref(),
            perm,
            self.sol.as_mut(),
            Par::Seq,
            stack,
        );
        r.copy_from_slice(self.sol.col_as_slice(0));
        true
    }

    /// Solves S Δq = r in place by the Woodbury identity on the diagonal
    /// A_b: S⁻¹ = A⁻¹ − A⁻¹Ψ (I + YᵀA⁻¹Ψ)⁻¹ YᵀA⁻¹ (cost O(n_c² n_m + n_c³),
    /// cheaper than the Schur form when there are more modes than
    /// contacts), over the n_on contacts on the bridge. Returns false if
    /// the capacitance matrix is singular.
    fn solve_woodbury(&mut self, r: &mut [f64], contacts: &Contacts) -> bool {
        let nc = self.on_idx.len();
        for (c, &i) in self.on_idx.iter().enumerate() {
            let psi = contacts.psi.col_as_slice(i);
            let w = self.w1.col_as_slice_mut(c);
            for ((wm, &pm), &am) in w.iter_mut().zip(psi).zip(&self.inv_a_b) {
                *wm = pm * am;
            }
        }
        let mut cap = self.cap.as_mut().submatrix_mut(0, 0, nc, nc);
        faer::linalg::matmul::matmul(
            cap.as_mut(),
            faer::Accum::Replace,
            self.y_on.as_ref().subcols(0, nc).transpose(),
            self.w1.as_ref().subcols(0, nc),
            1.0,
            Par::Seq,
        );
        for c in 0..nc {
            cap[(c, c)] += 1.0;
        }
        let stack = MemStack::new(&mut self.stack);
        faer::linalg::lu::partial_pivoting::factor::lu_in_place(
            cap.as_mut(),
            &mut self.cperm[..nc],
            &mut self.cperm_inv[..nc],
            Par::Seq,
            stack,
            Default::default(),
        );
        if (0..nc).any(|i| {
            let d = self.cap[(i, i)];
            d == 0.0 || !d.is_finite()
        }) {
            return false;
        }
        for (rm, &am) in r.iter_mut().zip(&self.inv_a_b) {
            *rm *= am;
        }
        {
            let t = &mut self.csol.col_as_slice_mut(0)[..nc];
            for (c, tc) in t.iter_mut().enumerate() {
                *tc = dot(self.y_on.col_as_slice(c), r);
            }
        }
        let perm = faer::perm::PermRef::new_checked(&self.cperm[..nc], &self.cperm_inv[..nc], nc);
        let cap = self.cap.as_ref().submatrix(0, 0, nc, nc);
        faer::linalg::lu::partial_pivoting::solve::solve_in_place(
            cap,
            cap,
            perm,
            self.csol.as_mut().subrows_mut(0, nc),
            Par::Seq,
            stack,
        );
        let u = &self.csol.col_as_slice(0)[..nc];
        for (c, &uc) in u.iter().enumerate() {
            if uc != 0.0 {
                for (rm, wm) in r.iter_mut().zip(self.w1.col_as_slice(c)) {
                    *rm -= wm * uc;
                }
            }
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::super::fixtures::{banded_car, sine_modes, tyre};
    use super::super::stepper::CoupledStepper;
    use super::super::system::{CoupledSystem, Elimination, ModalBlock};
    use super::*;
    use crate::coupling::{SectionPoint, Smooth, TrackModes};
    use crate::integrate::scheme::Scheme;
    use faer::linalg::solvers::Solve;

    /// Three cars (4, 3 and 5 DOFs) over a 30 m beam with 5 modes at
    /// s = 20 m: the first car's tyres on the bridge, the second's partly
    /// (one ahead of the beam end), the third's all behind its start.
    fn system<'a>(
        shapes: &'a TrackModes,
        scheme: Scheme,
        elimination: Elimination,
    ) -> CoupledSystem<'a> {
        let lateral = SectionPoint {
            lever_y_m: 0.4,
            lever_z_m: 0.5,
            normal_y: 1.0,
            normal_z: 0.0,
        };
        let eccentric = SectionPoint {
            lever_y_m: -0.3,
            ..SectionPoint::VERTICAL
        };
        let v = SectionPoint::VERTICAL;
        let mut contacts = vec![
            // Listed out of car order: the stepper groups them by car.
            tyre(1, -12.0, &[(0, 1.0), (2, 0.2)], v),
            tyre(0, -2.0, &[(0, 1.0), (1, 0.5)], v),
            tyre(0, -2.5, &[(0, 1.0), (1, -0.5)], eccentric),
            tyre(2, -40.0, &[(0, 1.0)], v),
            tyre(1, -13.0, &[(1, 1.0)], lateral),
            tyre(0, -6.0, &[(2, 1.0), (3, 0.3)], lateral),
            tyre(2, -41.0, &[(1, 1.0), (4, 0.5)], lateral),
            tyre(1, 15.0, &[(0, 0.5), (1, 0.5)], v),
            tyre(0, -6.5, &[(2, 0.8)], v),
            tyre(2, -42.0, &[(2, 1.0), (3, 1.0)], v),
        ];
        for (i, c) in contacts.iter_mut().enumerate() {
            c.stiffness_n_per_m *= 1.0 + 0.1 * i as f64;
            c.damping_n_s_per_m *= 1.0 + 0.05 * i as f64;
        }
        CoupledSystem {
            cars: vec![banded_car(4), banded_car(3), banded_car(5)],
            contacts,
            scheme,
            elimination,
            unilateral: true,
            ..CoupledSystem::new(
                ModalBlock {
                    omega: (1..=5).map(|i| 25.0 * (i * i) as f64).collect(),
                    zeta: vec![0.02; 5],
                },
                shapes,
                &Smooth,
                vec![20.0; 2],
                vec![15.0; 2],
                1e-3,
            )
        }
    }

    /// K̂ = c₀M + (1+α)(c₁C + K) of the full coupled system, assembled from
    /// the contact law: with j_c = [ψ_c; −g_c] and j′_c = [ψ′_c; 0], the
    /// compression is Δ = j_cᵀu and its rate j_cᵀu̇ + v j′_cᵀu, and the tyre
    /// force (k Δ + c Δ̇) acts along −j_c, so each active tyre adds
    /// k j jᵀ + c v j j′ᵀ to K and c j jᵀ to C.
    fn dense_step_matrix(st: &CoupledStepper<'_>, v: f64) -> Mat<f64> {
        let sys = &st.sys;
        let (nm, nt) = (st.nm, st.nm + st.nv);
        let (mut m, mut c, mut k) = (Mat::zeros(nt, nt), Mat::zeros(nt, nt), Mat::zeros(nt, nt));
        for i in 0..nm {
            let om = sys.modal.omega[i];
            m[(i, i)] = 1.0;
            c[(i, i)] = 2.0 * sys.modal.zeta[i] * om;
            k[(i, i)] = om * om;
        }
        for (car, &o) in sys.cars.iter().zip(&st.car_offsets) {
            for a in 0..car.mass.nrows() {
                for b in 0..car.mass.nrows() {
                    m[(nm + o + a, nm + o + b)] = car.mass[(a, b)];
                    c[(nm + o + a, nm + o + b)] = car.damping[(a, b)];
                    k[(nm + o + a, nm + o + b)] = car.stiffness[(a, b)];
                }
            }
        }
        let ct = &st.contacts;
        for (i, t) in ct.tyres.iter().enumerate() {
            if !ct.active[i] {
                continue;
            }
            let spec = &sys.contacts[t.user];
            let (mut j, mut jd) = (vec![0.0; nt], vec![0.0; nt]);
            if ct.on[i] {
                j[..nm].copy_from_slice(ct.psi.col_as_slice(i));
                jd[..nm].copy_from_slice(ct.dpsi.col_as_slice(i));
            }
            for &(d, w) in &spec.g {
                j[nm + st.car_offsets[spec.car] + d] -= w;
            }
            let (kc, cc) = (spec.stiffness_n_per_m, spec.damping_n_s_per_m);
            for a in 0..nt {
                for b in 0..nt {
                    k[(a, b)] += kc * j[a] * j[b] + cc * v * j[a] * jd[b];
                    c[(a, b)] += cc * j[a] * j[b];
                }
            }
        }
        let co = &st.coef;
        let fa = 1.0 + co.alpha;
        Mat::from_fn(nt, nt, |a, b| {
            co.c0 * m[(a, b)] + fa * (co.c1 * c[(a, b)] + k[(a, b)])
        })
    }

    #[test]
    fn schur_and_woodbury_solve_the_dense_coupled_step_matrix() {
        // Reference: K̂ Δu = R solved densely (faer full-pivoting LU) with
        // K̂ assembled from the contact law, for Newmark and HHT-α, both
        // eliminations, all tyres in contact and two lifted off (their cars'
        // blocks rebuilt). Tolerance: 1e-12 of the largest |Δu| of each
        // block (modes, cars); measured 5e-15 (round-off).
        let shapes = sine_modes(5, 30.0);
        let v = 15.0;
        for scheme in [Scheme::average_acceleration(), Scheme::Hht { alpha: -0.1 }] {
            for elimination in [Elimination::Modes, Elimination::Contacts] {
                for lifted in [&[][..], &[1, 5][..]] {
                    let mut st = CoupledStepper::new(system(&shapes, scheme, elimination)).unwrap();
                    assert_eq!(st.solver.woodbury, elimination == Elimination::Contacts);
                    st.contacts.update(&st.sys, 1);
                    let on = st.contacts.on.iter().filter(|&&o| o).count();
                    assert_eq!(on, 6, "tyres on the bridge: {:?}", st.contacts.on);
                    for &i in lifted {
                        st.contacts.active[i] = false;
                        let k = st.contacts.tyres[i].car;
                        st.solver
                            .rebuild_car(k, &st.sys.cars[k], &st.coef, &st.cars[k], &st.contacts)
                            .unwrap();
                    }
                    let nt = st.nm + st.nv;
                    let r: Vec<f64> = (0..nt)
                        .map(|i| (1.7 * i as f64 + 0.3).sin() * 1e3)
                        .collect();
                    let mut du = r.clone();
                    let fa = 1.0 + st.coef.alpha;
                    assert!(st.solver.solve(&mut du, &st.cars, &st.contacts, v, fa));
                    let reference = dense_step_matrix(&st, v).full_piv_lu().solve(Mat::from_fn(
                        nt,
                        1,
                        |i, _| r[i],
                    ));
                    for (block, range) in [("modes", 0..st.nm), ("cars", st.nm..nt)] {
                        let scale = range
                            .clone()
                            .map(|i| reference[(i, 0)].abs())
                            .fold(0.0, f64::max);
                        for i in range {
                            let err = (du[i] - reference[(i, 0)]).abs();
                            assert!(
                                err <= 1e-12 * scale,
                                "{scheme:?} {elimination:?} lifted {lifted:?}, {block} {i}: {} vs {} ({:e})",
                                du[i],
                                reference[(i, 0)],
                                err / scale
                            );
                        }
                    }
                }
            }
        }
    }
}
