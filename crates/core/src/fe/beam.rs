//! Two-node, 12-DOF 3D Timoshenko beam element in local axes.
//!
//! Local DOFs per node: (u, v, w, θx, θy, θz); x along the element, y and z
//! the principal axes of the section.
//!
//! Stiffness: Przemieniecki, *Theory of Matrix Structural Analysis* (1968)
//! §5.6, with Φ_y = 12 E I_z / (G A_sy L²) for bending in the x–y plane and
//! Φ_z = 12 E I_y / (G A_sz L²) in the x–z plane (Φ = 0: Euler–Bernoulli).
//! Consistent mass: the same interdependent interpolation (exact static
//! deflection shapes of the Timoshenko beam; Friedman & Kosmatka, *Comput.
//! Struct.* 47 (1993) 473) for displacements and bending rotations,
//! integrated with 4-point Gauss–Legendre — exact, the integrands being
//! polynomials of degree 6. Axial and torsional mass are linear
//! (ρA L/6 [2 1; 1 2], J_m L/6 [2 1; 1 2]).
//!
//! Seed 002 eqs 3–7 are the continuous Timoshenko equations this element
//! discretises; seed 000 eqs 1–8 use a quintic/cubic Euler–Bernoulli
//! interpolation instead, which this element reproduces for Φ = 0 with
//! cubic Hermite shapes.

use super::section::BeamProperties;
use nalgebra::{SMatrix, SVector};
use serde::Deserialize;

/// Consistent or lumped element mass matrices.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum MassMatrix {
    /// Consistent mass from the element shape functions (default).
    #[default]
    Consistent,
    /// Diagonal (lumped) mass: half the translational mass and rotary
    /// inertia of each element at each of its nodes.
    Lumped,
}

/// 12 × 12 element matrix.
pub type Mat12 = SMatrix<f64, 12, 12>;
/// 4 × 4 bending-plane matrix.
type Mat4 = SMatrix<f64, 4, 4>;

/// Gauss–Legendre points and weights on [0, 1] (4 points: exact up to
/// degree 7).
const GAUSS4: [(f64, f64); 4] = {
    // Points ±0.3399810435848563, ±0.8611363115940526 on [−1, 1].
    const A: f64 = 0.339_981_043_584_856_3;
    const B: f64 = 0.861_136_311_594_052_6;
    const WA: f64 = 0.652_145_154_862_546_1;
    const WB: f64 = 0.347_854_845_137_453_9;
    [
        ((1.0 - B) / 2.0, WB / 2.0),
        ((1.0 - A) / 2.0, WA / 2.0),
        ((1.0 + A) / 2.0, WA / 2.0),
        ((1.0 + B) / 2.0, WB / 2.0),
    ]
};

/// Shear parameter Φ = 12 E I / (G A_s L²), 0 without shear deformation.
fn phi(p: &BeamProperties, i: f64, shear_area: f64, l: f64, shear: bool) -> f64 {
    if shear {
        12.0 * p.youngs_modulus_pa * i / (p.shear_modulus_pa * shear_area * l * l)
    } else {
        0.0
    }
}

/// Bending stiffness in one plane for (v₁, θ₁, v₂, θ₂) with θ = dv/dx in
/// the Euler–Bernoulli limit (the x–y plane convention).
fn plane_stiffness(ei: f64, l: f64, ph: f64) -> Mat4 {
    let c = ei / ((1.0 + ph) * l.powi(3));
    let l2 = l * l;
    Mat4::new(
        12.0,
        6.0 * l,
        -12.0,
        6.0 * l,
        6.0 * l,
        (4.0 + ph) * l2,
        -6.0 * l,
        (2.0 - ph) * l2,
        -12.0,
        -6.0 * l,
        12.0,
        -6.0 * l,
        6.0 * l,
        (2.0 - ph) * l2,
        -6.0 * l,
        (4.0 + ph) * l2,
    ) * c
}

/// Interdependent shape functions at ξ = x/L: the displacement row N and
/// the bending-rotation row Θ for (v₁, θ₁, v₂, θ₂).
fn plane_shapes(xi: f64, l: f64, ph: f64) -> (SVector<f64, 4>, SVector<f64, 4>) {
    let d = 1.0 + ph;
    let (x2, x3) = (xi * xi, xi * xi * xi);
    let n = SVector::<f64, 4>::new(
        (1.0 - 3.0 * x2 + 2.0 * x3 + ph * (1.0 - xi)) / d,
        l * (xi - 2.0 * x2 + x3 + ph * (xi - x2) / 2.0) / d,
        (3.0 * x2 - 2.0 * x3 + ph * xi) / d,
        l * (-x2 + x3 + ph * (x2 - xi) / 2.0) / d,
    );
    let t = SVector::<f64, 4>::new(
        6.0 * (x2 - xi) / (l * d),
        (1.0 - 4.0 * xi + 3.0 * x2 + ph * (1.0 - xi)) / d,
        6.0 * (xi - x2) / (l * d),
        (-2.0 * xi + 3.0 * x2 + ph * xi) / d,
    );
    (n, t)
}

/// Consistent bending-plane mass: m̄ ∫NᵀN dx + ρI ∫ΘᵀΘ dx.
fn plane_mass(mass: f64, rotary: f64, l: f64, ph: f64) -> Mat4 {
    let mut m = Mat4::zeros();
    for (xi, w) in GAUSS4 {
        let (n, t) = plane_shapes(xi, l, ph);
        m += (n * n.transpose() * mass + t * t.transpose() * rotary) * (w * l);
    }
    m
}

/// Local DOF indices of the x–y plane (v₁, θz₁, v₂, θz₂) and of the x–z
/// plane (w₁, θy₁, w₂, θy₂) with the sign flips that map θy = −dw/dx onto
/// the x–y convention.
const XY: [usize; 4] = [1, 5, 7, 11];
const XZ: [usize; 4] = [2, 4, 8, 10];
const XZ_SIGN: [f64; 4] = [1.0, -1.0, 1.0, -1.0];

fn scatter_plane(out: &mut Mat12, m: &Mat4, idx: [usize; 4], sign: [f64; 4]) {
    for a in 0..4 {
        for b in 0..4 {
            out[(idx[a], idx[b])] += sign[a] * sign[b] * m[(a, b)];
        }
    }
}

fn scatter_bar(out: &mut Mat12, i: usize, j: usize, diag: f64, off: f64) {
    out[(i, i)] += diag;
    out[(j, j)] += diag;
    out[(i, j)] += off;
    out[(j, i)] += off;
}

/// Local stiffness matrix of a beam of length `l`.
pub fn local_stiffness(p: &BeamProperties, l: f64, shear: bool) -> Mat12 {
    let s = &p.section;
    let e = p.youngs_modulus_pa;
    let mut k = Mat12::zeros();
    let ea = e * s.area_m2 / l;
    scatter_bar(&mut k, 0, 6, ea, -ea);
    let gj = p.shear_modulus_pa * s.torsion_constant_m4 / l;
    scatter_bar(&mut k, 3, 9, gj, -gj);
    let phi_y = phi(p, s.i_z_m4, s.shear_area_y_m2, l, shear);
    let phi_z = phi(p, s.i_y_m4, s.shear_area_z_m2, l, shear);
    scatter_plane(
        &mut k,
        &plane_stiffness(e * s.i_z_m4, l, phi_y),
        XY,
        [1.0; 4],
    );
    scatter_plane(
        &mut k,
        &plane_stiffness(e * s.i_y_m4, l, phi_z),
        XZ,
        XZ_SIGN,
    );
    k
}

/// Local consistent mass matrix of a beam of length `l`, with rotary and
/// torsional inertia.
pub fn local_consistent_mass(p: &BeamProperties, l: f64, shear: bool) -> Mat12 {
    let s = &p.section;
    let mut m = Mat12::zeros();
    let ma = p.mass_per_length_kg_per_m * l / 6.0;
    scatter_bar(&mut m, 0, 6, 2.0 * ma, ma);
    let mt = p.polar_mass_moment_kg_m * l / 6.0;
    scatter_bar(&mut m, 3, 9, 2.0 * mt, mt);
    let phi_y = phi(p, s.i_z_m4, s.shear_area_y_m2, l, shear);
    let phi_z = phi(p, s.i_y_m4, s.shear_area_z_m2, l, shear);
    let mass = p.mass_per_length_kg_per_m;
    scatter_plane(
        &mut m,
        &plane_mass(mass, p.rotary_z_kg_m, l, phi_y),
        XY,
        [1.0; 4],
    );
    scatter_plane(
        &mut m,
        &plane_mass(mass, p.rotary_y_kg_m, l, phi_z),
        XZ,
        XZ_SIGN,
    );
    m
}

/// Local lumped (diagonal) mass matrix: half of m̄L, J_m L, ρI_y L and
/// ρI_z L at each node.
pub fn local_lumped_mass(p: &BeamProperties, l: f64) -> Mat12 {
    let half = l / 2.0;
    let node = [
        p.mass_per_length_kg_per_m,
        p.mass_per_length_kg_per_m,
        p.mass_per_length_kg_per_m,
        p.polar_mass_moment_kg_m,
        p.rotary_y_kg_m,
        p.rotary_z_kg_m,
    ];
    let mut m = Mat12::zeros();
    for (i, v) in node.iter().enumerate() {
        m[(i, i)] = v * half;
        m[(i + 6, i + 6)] = v * half;
    }
    m
}

/// Local DOF groups used to split element energies by deformation kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LocalBlock {
    /// Axial (u).
    Axial,
    /// Bending in the x–y plane (v, θz).
    BendingXy,
    /// Bending in the x–z plane (w, θy).
    BendingXz,
    /// Torsion (θx).
    Torsion,
}

impl LocalBlock {
    /// All blocks.
    pub const ALL: [LocalBlock; 4] = [
        LocalBlock::Axial,
        LocalBlock::BendingXy,
        LocalBlock::BendingXz,
        LocalBlock::Torsion,
    ];

    /// The block a local DOF (0..12) belongs to.
    pub fn of_dof(i: usize) -> LocalBlock {
        match i % 6 {
            0 => LocalBlock::Axial,
            1 | 5 => LocalBlock::BendingXy,
            2 | 4 => LocalBlock::BendingXz,
            _ => LocalBlock::Torsion,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fe::section::SectionProperties;

    fn props(shear_area: f64) -> BeamProperties {
        let s = SectionProperties {
            area_m2: 0.5,
            i_y_m4: 0.04,
            i_z_m4: 0.01,
            torsion_constant_m4: 0.02,
            shear_area_y_m2: shear_area,
            shear_area_z_m2: shear_area,
            width_m: None,
            height_m: None,
            top_above_axis_m: None,
            bottom_below_axis_m: None,
        };
        BeamProperties::new(30e9, 12e9, 2500.0, s, 1250.0, None)
    }

    #[test]
    fn matrices_are_symmetric_and_rigid_modes_are_free() {
        let p = props(0.4);
        let l = 1.7;
        for shear in [false, true] {
            let k = local_stiffness(&p, l, shear);
            let m = local_consistent_mass(&p, l, shear);
            assert!((k - k.transpose()).abs().max() <= 1e-12 * k.abs().max());
            assert!((m - m.transpose()).abs().max() <= 1e-12 * m.abs().max());
            // Rigid translation along y, z and rigid rotation about y, z:
            // zero strain energy.
            let mut ry = SVector::<f64, 12>::zeros();
            ry[1] = 1.0;
            ry[7] = 1.0;
            let mut rot_z = SVector::<f64, 12>::zeros();
            rot_z[5] = 1.0;
            rot_z[11] = 1.0;
            rot_z[7] = l; // v₂ = θ L
            let mut rot_y = SVector::<f64, 12>::zeros();
            rot_y[4] = 1.0;
            rot_y[10] = 1.0;
            rot_y[8] = -l; // w₂ = −θy L
            for r in [ry, rot_z, rot_y] {
                assert!((k * r).norm() <= 1e-9 * k.abs().max(), "{}", (k * r).norm());
            }
            // Total translational mass is m̄L in each direction.
            for d in 0..3 {
                let mut t = SVector::<f64, 12>::zeros();
                t[d] = 1.0;
                t[d + 6] = 1.0;
                let mt = (t.transpose() * m * t)[0];
                assert!((mt - 1250.0 * l).abs() < 1e-9 * mt, "{d}: {mt}");
            }
            assert!(m.cholesky().is_some());
        }
    }

    #[test]
    fn euler_bernoulli_limit_is_the_textbook_consistent_mass() {
        // Przemieniecki Eq. 11.47 with no rotary inertia: m̄L/420 [156 22L 54 −13L; ...].
        let mut p = props(1.0);
        p.rotary_z_kg_m = 0.0;
        let l = 2.0;
        let m = local_consistent_mass(&p, l, false);
        let c = 1250.0 * l / 420.0;
        let expected = [
            (1, 1, 156.0),
            (1, 5, 22.0 * l),
            (1, 7, 54.0),
            (1, 11, -13.0 * l),
            (5, 5, 4.0 * l * l),
            (5, 11, -3.0 * l * l),
        ];
        for (i, j, v) in expected {
            assert!((m[(i, j)] - c * v).abs() < 1e-10 * c * 156.0, "({i},{j})");
        }
    }

    #[test]
    fn shear_flexibility_adds_to_the_tip_deflection() {
        // Cantilever, one element: tip deflection P L³/3EI + P L/(G A_s).
        let p = props(0.3);
        let l = 2.0;
        let k = local_stiffness(&p, l, true);
        // Fix node 1, solve the x–y plane tip (v₂, θz₂) under unit load.
        let sub = nalgebra::Matrix2::new(k[(7, 7)], k[(7, 11)], k[(11, 7)], k[(11, 11)]);
        let u = sub.try_inverse().unwrap() * nalgebra::Vector2::new(1.0, 0.0);
        let exact = l.powi(3) / (3.0 * 30e9 * 0.01) + l / (12e9 * 0.3);
        assert!((u[0] - exact).abs() < 1e-12 * exact);
    }

    #[test]
    fn an_oblique_member_has_the_rigid_modes_and_axial_stiffness_of_its_axis() {
        // A member along an arbitrary direction, transformed to global axes
        // (K_g = Tᵀ K T, T = diag(R, R, R, R) with the member frame R): the
        // six rigid motions of the element in global coordinates cost no
        // strain energy, the spectrum is that of the local matrix (an
        // orthogonal similarity), and a stretch along the axis carries EA/L.
        use crate::fe::frame::{Vec3, member_frame, rotate6};
        let p = props(0.4);
        let axis = Vec3::new(2.0, -1.3, 0.9);
        let l = axis.norm();
        let r = member_frame(axis);
        let mut t = Mat12::zeros();
        for k in 0..2 {
            t.fixed_view_mut::<6, 6>(6 * k, 6 * k)
                .copy_from(&rotate6(&r));
        }
        for shear in [false, true] {
            let kl = local_stiffness(&p, l, shear);
            let kg = t.transpose() * kl * t;
            let scale = kg.abs().max();
            let node_b = axis;
            for d in 0..6 {
                let mut u = SVector::<f64, 12>::zeros();
                if d < 3 {
                    u[d] = 1.0;
                    u[6 + d] = 1.0;
                } else {
                    // Rotation about global axis d − 3 through node a.
                    let mut w = Vec3::zeros();
                    w[d - 3] = 1.0;
                    let ub = w.cross(&node_b);
                    u[3 + d - 3] = 1.0;
                    u[9 + d - 3] = 1.0;
                    for i in 0..3 {
                        u[6 + i] = ub[i];
                    }
                }
                assert!((kg * u).abs().max() <= 1e-9 * scale, "rigid motion {d}");
            }
            let mut el: Vec<f64> = kl.symmetric_eigenvalues().iter().copied().collect();
            let mut eg: Vec<f64> = kg.symmetric_eigenvalues().iter().copied().collect();
            el.sort_by(f64::total_cmp);
            eg.sort_by(f64::total_cmp);
            for (a, b) in el.iter().zip(&eg) {
                assert!((a - b).abs() <= 1e-9 * scale, "{a} vs {b}");
            }
            let e = axis / l;
            let mut u = SVector::<f64, 12>::zeros();
            for i in 0..3 {
                u[6 + i] = e[i] * 1e-3;
            }
            let f = kg * u;
            let axial = Vec3::new(f[6], f[7], f[8]);
            let ea_l = p.youngs_modulus_pa * p.section.area_m2 / l;
            assert!(
                (axial - e * ea_l * 1e-3).norm() <= 1e-9 * ea_l * 1e-3,
                "{axial}"
            );
        }
    }
}
