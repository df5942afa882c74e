//! Sparse symmetric matrices and their Cholesky factor (faer), always run
//! sequentially (`Par::Seq`) so that results do not depend on the thread
//! count.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, LltRef, SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering,
    factorize_symbolic_cholesky, supernodal::SupernodalLltRef,
};
use faer::sparse::{SparseColMat, Triplet};
use faer::{Conj, MatMut, Par, Side};

/// A sparse symmetric matrix (both triangles stored), column major.
pub type SparseMatrix = SparseColMat<usize, f64>;

/// Builds an `n × n` sparse matrix from triplets (duplicates are summed).
pub fn from_triplets(n: usize, triplets: &[Triplet<usize, usize, f64>]) -> SparseMatrix {
    // Indices are produced by the assembly and are always in range.
    SparseColMat::try_new_from_triplets(n, n, triplets)
        .unwrap_or_else(|_| SparseColMat::try_new_from_triplets(n, n, &[]).expect("empty matrix"))
}

/// y = A x for a sparse matrix and dense vectors.
pub fn mat_vec(a: &SparseMatrix, x: &[f64], y: &mut [f64]) {
    y.iter_mut().for_each(|v| *v = 0.0);
    for (j, &xj) in x.iter().enumerate().take(a.ncols()) {
        if xj == 0.0 {
            continue;
        }
        let rows = a.symbolic().row_idx_of_col_raw(j);
        let vals = a.val_of_col(j);
        for (i, v) in rows.iter().zip(vals) {
            y[*i] += v * xj;
        }
    }
}

/// A = K + s M on the union of both patterns.
pub fn add_scaled(k: &SparseMatrix, m: &SparseMatrix, s: f64) -> SparseMatrix {
    faer::sparse::ops::binary_op(k.as_ref(), m.as_ref(), |a, b| {
        a.copied().unwrap_or(0.0) + s * b.copied().unwrap_or(0.0)
    })
    .unwrap_or_else(|_| k.clone())
}

/// The Cholesky factor P A Pᵀ = L Lᵀ of a sparse symmetric positive
/// definite matrix (AMD fill-reducing ordering P), supernodal so that the
/// half solves with L and Lᵀ are available.
#[derive(Debug)]
pub struct SparseCholesky {
    symbolic: SymbolicCholesky<usize>,
    values: Vec<f64>,
    n: usize,
}

/// Why a matrix could not be factored.
#[derive(Debug, Clone, PartialEq)]
pub enum FactorError {
    /// Not positive definite (a mechanism or a negative stiffness).
    NotPositiveDefinite,
    /// Memory or structure error from the sparse library.
    Other(String),
}

impl SparseCholesky {
    /// Factors `a` (its lower triangle is read).
    pub fn new(a: &SparseMatrix) -> Result<Self, FactorError> {
        let n = a.nrows();
        let params = CholeskySymbolicParams {
            supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
            ..Default::default()
        };
        let symbolic =
            factorize_symbolic_cholesky(a.symbolic(), Side::Lower, SymmetricOrdering::Amd, params)
                .map_err(|e| FactorError::Other(format!("{e:?}")))?;
        let mut values = vec![0.0; symbolic.len_val()];
        let req = symbolic.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default());
        let mut buf = MemBuffer::try_new(req).map_err(|e| FactorError::Other(format!("{e:?}")))?;
        symbolic
            .factorize_numeric_llt(
                &mut values,
                a.as_ref(),
                Side::Lower,
                LltRegularization::default(),
                Par::Seq,
                MemStack::new(&mut buf),
                Default::default(),
            )
            .map_err(|_| FactorError::NotPositiveDefinite)?;
        Ok(SparseCholesky {
            symbolic,
            values,
            n,
        })
    }

    /// Dimension.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// A workspace large enough for [`Self::solve_in_place`],
    /// [`Self::half_solve_l`] and [`Self::half_solve_lt`] on `ncols`
    /// right-hand sides.
    pub fn workspace(&self, ncols: usize) -> MemBuffer {
        MemBuffer::new(self.scratch(ncols))
    }

    /// The scratch requirement behind [`Self::workspace`].
    pub fn scratch(&self, ncols: usize) -> StackReq {
        self.symbolic.solve_in_place_scratch::<f64>(ncols, Par::Seq)
    }

    /// Solves A X = B in place.
    pub fn solve_in_place(&self, rhs: MatMut<'_, f64>, stack: &mut MemStack) {
        LltRef::new(&self.symbolic, &self.values).solve_in_place_with_conj(
            Conj::No,
            rhs,
            Par::Seq,
            stack,
        );
    }

    fn supernodal(&self) -> SupernodalLltRef<'_, usize, f64> {
        match self.symbolic.raw() {
            SymbolicCholeskyRaw::Supernodal(s) => SupernodalLltRef::new(s, &self.values),
            // `new` forces the supernodal variant.
            SymbolicCholeskyRaw::Simplicial(_) => unreachable!("supernodal factor forced"),
        }
    }

    /// Solves L y = x in place, x in the permuted ordering.
    pub fn half_solve_l(&self, rhs: MatMut<'_, f64>, stack: &mut MemStack) {
        self.supernodal()
            .l_solve_with_conj(Conj::No, rhs, Par::Seq, stack);
    }

    /// Solves Lᵀ y = x in place, x in the permuted ordering.
    pub fn half_solve_lt(&self, rhs: MatMut<'_, f64>, stack: &mut MemStack) {
        self.supernodal()
            .l_transpose_solve_with_conj(Conj::No, rhs, Par::Seq, stack);
    }

    /// The fill-reducing permutation as `fwd`: (P x)\[i\] = x\[fwd\[i\]\].
    pub fn perm_fwd(&self) -> Vec<usize> {
        match self.symbolic.perm() {
            Some(p) => p.arrays().0.to_vec(),
            None => (0..self.n).collect(),
        }
    }
}
