//! Static equilibrium on a smooth rigid track under gravity and preloads.

use super::{VehicleError, VehicleModel};
use nalgebra::{DMatrix, DVector, SymmetricEigen};

/// The static state of a car on a smooth rigid track.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticEquilibrium {
    /// DOF displacements from the reference geometry, m and rad.
    pub x: DVector<f64>,
    /// Static force of each tyre along its normal (preload plus
    /// compression), N, in the order of [`VehicleModel::tyres`].
    pub tyre_forces_n: Vec<f64>,
}

/// Relative size below which a mass-normalized stiffness eigenvalue (ω²)
/// counts as a free motion.
const FREE_MOTION_TOL: f64 = 1e-10;

impl VehicleModel {
    /// Solves `(K + Σ k g gᵀ) x = f_g + Σ preload g`.
    ///
    /// Free motions (zero-stiffness modes, e.g. the longitudinal DOFs, which
    /// no tyre restrains) carry no static load and are left at 0; if the
    /// load acts along one, there is no equilibrium and the error names the
    /// DOF that dominates it.
    pub fn static_equilibrium(&self) -> Result<StaticEquilibrium, VehicleError> {
        self.equilibrium_under(&self.static_load())
    }

    /// Solves `(K + Σ k g gᵀ) x = f` on a smooth rigid track for a given
    /// generalized load (gravity, preloads and any curve loads), with the
    /// free motions of [`VehicleModel::static_equilibrium`].
    pub(crate) fn equilibrium_under(
        &self,
        f: &DVector<f64>,
    ) -> Result<StaticEquilibrium, VehicleError> {
        let k = self.rigid_track_stiffness();
        let x = solve_free_aware(&k, &self.mass, f).map_err(|i| VehicleError::NoEquilibrium {
            dof: self.dofs[i].to_string(),
        })?;
        let zero = DVector::zeros(self.n_dofs());
        let tyre_forces_n = self
            .tyres
            .iter()
            .map(|t| t.force(&x, &zero, 0.0, 0.0))
            .collect();
        Ok(StaticEquilibrium { x, tyre_forces_n })
    }
}

/// Solves `K x = f` for symmetric positive semi-definite K, in the
/// mass-normalized coordinates `y = M^{1/2} x` (M diagonal) where the
/// eigenvalues are ω². Fails with the dominant DOF of a free motion that
/// `f` loads.
pub(crate) fn solve_free_aware(
    k: &DMatrix<f64>,
    m: &DMatrix<f64>,
    f: &DVector<f64>,
) -> Result<DVector<f64>, usize> {
    let n = k.nrows();
    let s = DVector::from_iterator(n, (0..n).map(|i| 1.0 / m[(i, i)].sqrt()));
    let mut a = k.clone();
    for i in 0..n {
        for j in 0..n {
            a[(i, j)] *= s[i] * s[j];
        }
    }
    let fs = f.component_mul(&s);
    let eig = SymmetricEigen::new(a);
    let max = eig.eigenvalues.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let fnorm = fs.norm();
    let mut y = DVector::zeros(n);
    for (i, lam) in eig.eigenvalues.iter().enumerate() {
        let v = eig.eigenvectors.column(i);
        let c = v.dot(&fs);
        if lam.abs() <= FREE_MOTION_TOL * max {
            if c.abs() > 1e-9 * fnorm.max(f64::MIN_POSITIVE) {
                let dominant = v.iamax();
                return Err(dominant);
            }
            continue;
        }
        y.axpy(c / lam, &v, 1.0);
    }
    Ok(y.component_mul(&s))
}
