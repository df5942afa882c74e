//! Suspension elements: scalar springs and dampers between two body points.

use super::RigidBody;
use super::parts::{ConnectionForm, ConnectionInput};
use nalgebra::{DMatrix, DVector, Matrix3xX};

/// One scalar spring–damper between a point of body A and a point of body B
/// along a fixed unit direction e. Its extension is `δ = bᵀx` with
/// `b = (J_B(Q) − J_A(P))ᵀ e`, its tension `k δ + c δ̇`, and it adds `k bbᵀ`
/// to the stiffness and `c bbᵀ` to the damping matrix. An air spring is
/// three of these (x, y, z) at one point.
#[derive(Debug, Clone, PartialEq)]
pub struct SuspensionElement {
    /// `<connection name>.<axis>` (`air_spring_front_left.z`) or the
    /// connection name for an axial element.
    pub name: String,
    /// `air_spring`, `traction_link` or `damper`.
    pub kind: &'static str,
    /// Index of body A (the first body of the connection).
    pub body_a: usize,
    /// Index of body B.
    pub body_b: usize,
    /// Generalized direction: extension `δ = bᵀx`.
    pub b: DVector<f64>,
    /// Stiffness, N/m.
    pub stiffness_n_per_m: f64,
    /// Damping, N·s/m.
    pub damping_n_s_per_m: f64,
}

impl SuspensionElement {
    /// Extension (positive when B moves away from A along e), m.
    pub fn extension(&self, x: &DVector<f64>) -> f64 {
        self.b.dot(x)
    }

    /// Tension `k δ + c δ̇`, N.
    pub fn force(&self, x: &DVector<f64>, v: &DVector<f64>) -> f64 {
        self.stiffness_n_per_m * self.b.dot(x) + self.damping_n_s_per_m * self.b.dot(v)
    }
}

/// The generalized direction of a relative displacement along `e` between
/// point `p` of `a` and point `q` of `b`.
fn relative_direction(
    a: &RigidBody,
    p: [f64; 3],
    b: &RigidBody,
    q: [f64; 3],
    e: [f64; 3],
    n: usize,
) -> DVector<f64> {
    let mut j = Matrix3xX::zeros(n);
    b.add_point_jacobian(q, 1.0, &mut j);
    a.add_point_jacobian(p, -1.0, &mut j);
    j.transpose() * nalgebra::Vector3::new(e[0], e[1], e[2])
}

/// Expands one connection into scalar elements (zero coefficients skipped).
pub(crate) fn elements_of(
    c: &ConnectionInput,
    bodies: &[RigidBody],
    a: usize,
    b: usize,
    n: usize,
) -> Vec<SuspensionElement> {
    let mut out = Vec::new();
    match c.form {
        ConnectionForm::Bushing {
            point_m,
            stiffness,
            damping,
        } => {
            for (axis, name) in ["x", "y", "z"].iter().enumerate() {
                if stiffness[axis] == 0.0 && damping[axis] == 0.0 {
                    continue;
                }
                let mut e = [0.0; 3];
                e[axis] = 1.0;
                out.push(SuspensionElement {
                    name: format!("{}.{name}", c.name),
                    kind: c.kind.name(),
                    body_a: a,
                    body_b: b,
                    b: relative_direction(&bodies[a], point_m, &bodies[b], point_m, e, n),
                    stiffness_n_per_m: stiffness[axis],
                    damping_n_s_per_m: damping[axis],
                });
            }
        }
        ConnectionForm::Axial {
            point_a_m,
            point_b_m,
            stiffness,
            damping,
        } => {
            let d = [
                point_b_m[0] - point_a_m[0],
                point_b_m[1] - point_a_m[1],
                point_b_m[2] - point_a_m[2],
            ];
            let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            let e = [d[0] / len, d[1] / len, d[2] / len];
            out.push(SuspensionElement {
                name: c.name.clone(),
                kind: c.kind.name(),
                body_a: a,
                body_b: b,
                b: relative_direction(&bodies[a], point_a_m, &bodies[b], point_b_m, e, n),
                stiffness_n_per_m: stiffness,
                damping_n_s_per_m: damping,
            });
        }
    }
    out
}

/// Adds `coef · bbᵀ` into `m`.
pub(crate) fn add_rank_one(m: &mut DMatrix<f64>, b: &DVector<f64>, coef: f64) {
    if coef != 0.0 {
        m.ger(coef, b, b, 1.0);
    }
}
