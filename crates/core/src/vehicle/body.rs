//! Rigid bodies and the small-rotation kinematics of their points.

use nalgebra::{DMatrix, Matrix3xX};
use serde::Deserialize;

/// The name of one rigid-body degree of freedom.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum DofName {
    /// Longitudinal translation.
    X,
    /// Lateral translation (left positive).
    Y,
    /// Vertical translation (up positive).
    Z,
    /// Rotation about x.
    Roll,
    /// Rotation about y.
    Pitch,
    /// Rotation about z.
    Yaw,
}

impl DofName {
    /// All six, in the order DOFs are numbered within a body.
    pub const ALL: [DofName; 6] = [
        DofName::X,
        DofName::Y,
        DofName::Z,
        DofName::Roll,
        DofName::Pitch,
        DofName::Yaw,
    ];

    /// The name as written in files.
    pub fn name(self) -> &'static str {
        match self {
            DofName::X => "x",
            DofName::Y => "y",
            DofName::Z => "z",
            DofName::Roll => "roll",
            DofName::Pitch => "pitch",
            DofName::Yaw => "yaw",
        }
    }

    /// Index 0..6 in [`DofName::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }
}

/// A rigid body (car body or bogie frame) with its selected DOFs.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidBody {
    /// Name (as in the vehicle file).
    pub name: String,
    /// Mass, kg (passengers included for the car body).
    pub mass_kg: f64,
    /// Principal moments of inertia about the CG (roll, pitch, yaw), kg·m².
    pub inertia_kg_m2: [f64; 3],
    /// Centre of gravity in the car frame, m.
    pub cg_m: [f64; 3],
    /// Active DOFs in the order x, y, z, roll, pitch, yaw.
    pub dofs: Vec<DofName>,
    /// Index of the body's first DOF in the vehicle's DOF vector.
    pub first_dof: usize,
}

impl RigidBody {
    /// Index in the vehicle's DOF vector of `component`, if active.
    pub fn dof_index(&self, component: DofName) -> Option<usize> {
        self.dofs
            .iter()
            .position(|d| *d == component)
            .map(|i| self.first_dof + i)
    }

    /// The generalized mass of one DOF (mass or principal inertia).
    pub fn generalized_mass(&self, component: DofName) -> f64 {
        match component {
            DofName::X | DofName::Y | DofName::Z => self.mass_kg,
            DofName::Roll => self.inertia_kg_m2[0],
            DofName::Pitch => self.inertia_kg_m2[1],
            DofName::Yaw => self.inertia_kg_m2[2],
        }
    }

    /// Partial derivative of the displacement of point `p` (car frame) with
    /// respect to one DOF of this body: `e` for translations, `e × (p − G)`
    /// for small rotations.
    pub fn point_column(&self, component: DofName, p: [f64; 3]) -> [f64; 3] {
        let r = [
            p[0] - self.cg_m[0],
            p[1] - self.cg_m[1],
            p[2] - self.cg_m[2],
        ];
        match component {
            DofName::X => [1.0, 0.0, 0.0],
            DofName::Y => [0.0, 1.0, 0.0],
            DofName::Z => [0.0, 0.0, 1.0],
            // e_x × r, e_y × r, e_z × r
            DofName::Roll => [0.0, -r[2], r[1]],
            DofName::Pitch => [r[2], 0.0, -r[0]],
            DofName::Yaw => [-r[1], r[0], 0.0],
        }
    }

    /// Adds `scale ·` the 3×n Jacobian of point `p` of this body into `j`
    /// (`u_P = J x`, n = the vehicle's DOF count).
    pub fn add_point_jacobian(&self, p: [f64; 3], scale: f64, j: &mut Matrix3xX<f64>) {
        for (i, d) in self.dofs.iter().enumerate() {
            let col = self.point_column(*d, p);
            for (row, c) in col.iter().enumerate() {
                j[(row, self.first_dof + i)] += scale * c;
            }
        }
    }

    /// The 3×n Jacobian of point `p` (car frame) of this body.
    pub fn point_jacobian(&self, p: [f64; 3], n_dofs: usize) -> Matrix3xX<f64> {
        let mut j = Matrix3xX::zeros(n_dofs);
        self.add_point_jacobian(p, 1.0, &mut j);
        j
    }

    /// Adds the body's diagonal mass entries into `m`.
    pub(crate) fn add_mass(&self, m: &mut DMatrix<f64>) {
        for (i, d) in self.dofs.iter().enumerate() {
            let k = self.first_dof + i;
            m[(k, k)] += self.generalized_mass(*d);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_rotation_columns_are_e_cross_r() {
        let b = RigidBody {
            name: "b".into(),
            mass_kg: 1.0,
            inertia_kg_m2: [1.0; 3],
            cg_m: [1.0, 2.0, 3.0],
            dofs: DofName::ALL.to_vec(),
            first_dof: 0,
        };
        let p = [2.0, 4.0, 6.0];
        let j = b.point_jacobian(p, 6);
        // A small rotation θ about axis e moves p by θ e × r; check against a
        // finite rotation by the Rodrigues formula at θ = 1e-7.
        let r = nalgebra::Vector3::new(1.0, 2.0, 3.0);
        for (axis, col) in [(0usize, 3usize), (1, 4), (2, 5)] {
            let mut e = nalgebra::Vector3::zeros();
            e[axis] = 1.0;
            let th = 1e-7;
            let rot = nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(e), th);
            let du = (rot * r - r) / th;
            for row in 0..3 {
                assert!(
                    (j[(row, col)] - du[row]).abs() < 1e-6,
                    "axis {axis} row {row}"
                );
            }
        }
        for c in 0..3 {
            assert_eq!(j[(c, c)], 1.0);
        }
    }
}
