//! The vehicle in a curve: the centrifugal and cant loads on every body,
//! each written in the body's own track frame (the canted frame of the
//! alignment at the body's own track coordinate), and the quasi-static
//! curving equilibrium.
//!
//! # Loads (seed 004 eq 3)
//!
//! A body of mass m whose reference follows the track at speed v sees, in
//! the canted frame at its own s (curvature κ > 0 turning left, cant φ > 0
//! tilting `up` towards +lateral), the gravity −m g e_z and the
//! centrifugal pseudo-force m v² κ outwards (−y of the horizontal frame).
//! Resolved in the canted frame (lateral ℓ, normal u):
//!
//! - lateral: f_ℓ = −m a_u, a_u = v²κ cos φ − g sin φ (the unbalanced lateral
//!   acceleration, acting outwards; 0 at the balance speed v²κ = g tan φ);
//! - normal: f_u = −m a_n, a_n = g cos φ + v²κ sin φ.
//!
//! Seed 004 eq 3 writes the same two terms on each body (m(z̈ − V²φ/R) and
//! m(ÿ − gφ), small-angle, garbled in the extracted text) and the moment of
//! the cant's gravity component about its roll axis (L_z g φ). Our DOFs sit
//! at each body's centre of gravity, so the loads act at G and the moments
//! about the tyres and springs follow from the point Jacobians of those
//! elements: no separate moment term is written.
//!
//! Kept: the two translations above, exact in κ and φ. Neglected (stated in
//! docs/model.md): the rotary inertia of the reference's rotation — the yaw
//! moment I_z d(vκ)/dt along a transition (I_z v² dκ/ds at constant speed)
//! and the roll moment I_x d(v dφ/ds)/dt at the ends of a cant ramp —, the
//! gyroscopic moment v²κ² sin φ cos φ (I_z − I_y), the Coriolis forces
//! 2 m vκ × (ẋ, ẏ) of the body's motion relative to the rotating frame, and
//! the change of radius with the body's own lateral offset and height
//! (relative size y/R, h/R).
//!
//! # Geometry (issue 12 item 3)
//!
//! Every body's DOFs are displacements from its reference pose on its own
//! track frame, and every tyre touches the track at its own s. The
//! geometric offsets between these frames (the versine ≈ l²κ/2 of a bogie at
//! l from the car centre, the relative yaw lκ, the cant difference) are
//! subtracted: the suspension elongations δ = bᵀx and tyre compressions
//! keep their straight-track form and are zero in the geometric curving
//! state. So the curve loads the springs only through the loads above (a
//! car at rest on an uncanted curve has exactly its straight-track forces),
//! and the relative rotation between the frames (≤ lκ) multiplying the
//! dynamic displacements is neglected, as the linear model neglects every
//! product of small motions.

use super::{DofName, GRAVITY_M_PER_S2, StaticEquilibrium, VehicleError, VehicleModel};
use nalgebra::DVector;

/// The plan geometry one body sees at its own track coordinate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurveSample {
    /// Signed curvature, 1/m: > 0 turns left (towards +y).
    pub curvature_1_per_m: f64,
    /// Cant (bank angle), rad: > 0 tilts the section's `up` towards
    /// +lateral (left), i.e. raises the right side.
    pub cant_rad: f64,
}

impl CurveSample {
    /// A straight, uncanted track.
    pub const STRAIGHT: CurveSample = CurveSample {
        curvature_1_per_m: 0.0,
        cant_rad: 0.0,
    };

    /// Unbalanced lateral acceleration (cant deficiency) in the canted
    /// frame, acting outwards (towards −lateral for κ > 0), m/s²:
    /// a_u = v²κ cos φ − g sin φ.
    pub fn unbalanced_lateral_m_per_s2(&self, speed_m_per_s: f64) -> f64 {
        let (s, c) = self.cant_rad.sin_cos();
        speed_m_per_s * speed_m_per_s * self.curvature_1_per_m * c - GRAVITY_M_PER_S2 * s
    }

    /// Acceleration pressing the body onto the canted running surface,
    /// m/s²: a_n = g cos φ + v²κ sin φ (g on a straight track).
    pub fn normal_m_per_s2(&self, speed_m_per_s: f64) -> f64 {
        let (s, c) = self.cant_rad.sin_cos();
        GRAVITY_M_PER_S2 * c + speed_m_per_s * speed_m_per_s * self.curvature_1_per_m * s
    }

    /// The load per kg in the canted frame beyond the straight-track
    /// gravity the car already carries: (lateral, normal) = (−a_u, g − a_n),
    /// N/kg.
    pub fn extra_load_per_kg(&self, speed_m_per_s: f64) -> (f64, f64) {
        (
            -self.unbalanced_lateral_m_per_s2(speed_m_per_s),
            GRAVITY_M_PER_S2 - self.normal_m_per_s2(speed_m_per_s),
        )
    }
}

/// The plan geometry along the track, as the vehicle needs it: curvature
/// and cant at a track coordinate s (arc length along the centre line).
pub trait TrackCurve: Sync {
    /// Curvature and cant at `s_m`.
    fn curve_at(&self, s_m: f64) -> CurveSample;
}

impl<F: Fn(f64) -> CurveSample + Sync> TrackCurve for F {
    fn curve_at(&self, s_m: f64) -> CurveSample {
        self(s_m)
    }
}

impl TrackCurve for crate::alignment::Alignment {
    fn curve_at(&self, s_m: f64) -> CurveSample {
        CurveSample {
            curvature_1_per_m: self.curvature_1_per_m(s_m),
            cant_rad: self.cant_rad(s_m),
        }
    }
}

/// What the curve loads of one body need: where its centre of gravity is
/// along the car and which of its DOFs take the lateral and normal loads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurveBody {
    /// x of the centre of gravity in the car frame, m (the body's own track
    /// coordinate is the car centre's plus this).
    pub x_m: f64,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Index of its lateral DOF, if it has one.
    pub y_dof: Option<usize>,
    /// Index of its vertical DOF, if it has one.
    pub z_dof: Option<usize>,
}

impl CurveBody {
    /// Adds the body's curve load (beyond gravity) at `sample` and `speed`
    /// into the car's generalized load `f`. A body without a lateral
    /// (vertical) DOF moves with the car frame, which carries its lateral
    /// (normal) load, as for gravity.
    #[inline]
    pub fn add_load(&self, sample: &CurveSample, speed_m_per_s: f64, f: &mut [f64]) {
        let (lateral, normal) = sample.extra_load_per_kg(speed_m_per_s);
        if let Some(k) = self.y_dof {
            f[k] += self.mass_kg * lateral;
        }
        if let Some(k) = self.z_dof {
            f[k] += self.mass_kg * normal;
        }
    }
}

impl VehicleModel {
    /// The bodies that carry curve loads (those with a lateral or vertical
    /// DOF), in body order.
    pub fn curve_bodies(&self) -> Vec<CurveBody> {
        self.bodies
            .iter()
            .map(|b| CurveBody {
                x_m: b.cg_m[0],
                mass_kg: b.mass_kg,
                y_dof: b.dof_index(DofName::Y),
                z_dof: b.dof_index(DofName::Z),
            })
            .filter(|b| b.y_dof.is_some() || b.z_dof.is_some())
            .collect()
    }

    /// The generalized curve load (beyond gravity) on the car whose centre
    /// is at track coordinate `centre_s_m`, running at `speed_m_per_s`:
    /// each body's load at its own s.
    pub fn curve_load(
        &self,
        curve: &dyn TrackCurve,
        centre_s_m: f64,
        speed_m_per_s: f64,
    ) -> DVector<f64> {
        let mut f = DVector::zeros(self.n_dofs());
        for b in self.curve_bodies() {
            b.add_load(
                &curve.curve_at(centre_s_m + b.x_m),
                speed_m_per_s,
                f.as_mut_slice(),
            );
        }
        f
    }

    /// The quasi-static curving state: the static equilibrium on a smooth
    /// rigid track under gravity, preloads and the curve loads of every body
    /// at its own s (the car centre at `centre_s_m`, running at
    /// `speed_m_per_s`) — guide and stabilizing tyres balancing the
    /// unbalanced lateral acceleration.
    pub fn curving_equilibrium(
        &self,
        curve: &dyn TrackCurve,
        centre_s_m: f64,
        speed_m_per_s: f64,
    ) -> Result<StaticEquilibrium, VehicleError> {
        let f = self.static_load() + self.curve_load(curve, centre_s_m, speed_m_per_s);
        self.equilibrium_under(&f)
    }
}

/// The static tyre forces of a car as the linear function of its curve
/// loads they are: the straight-track forces plus, per loaded body, the
/// response to its lateral and normal load per kg times its mass. Cheap to
/// evaluate at every standing position of a static reference.
#[derive(Debug, Clone, PartialEq)]
pub struct CurvingTyreForces {
    straight_n: Vec<f64>,
    /// Per body: the body, tyre forces per N of lateral load, per N of
    /// normal load.
    bodies: Vec<(CurveBody, Vec<f64>, Vec<f64>)>,
}

impl CurvingTyreForces {
    /// Number of tyres.
    pub fn n_tyres(&self) -> usize {
        self.straight_n.len()
    }

    /// The tyre forces (along their normals, N, in the order of
    /// [`VehicleModel::tyres`]) of the quasi-static curving state with the
    /// car centre at `centre_s_m`, into `out`.
    pub fn at(&self, curve: &dyn TrackCurve, centre_s_m: f64, speed_m_per_s: f64, out: &mut [f64]) {
        out.copy_from_slice(&self.straight_n);
        for (b, lateral, normal) in &self.bodies {
            let (fl, fn_) = curve
                .curve_at(centre_s_m + b.x_m)
                .extra_load_per_kg(speed_m_per_s);
            for ((o, l), n) in out.iter_mut().zip(lateral).zip(normal) {
                *o += b.mass_kg * (fl * l + fn_ * n);
            }
        }
    }
}

impl VehicleModel {
    /// The linear map from curve loads to static tyre forces
    /// ([`CurvingTyreForces`]).
    pub fn curving_tyre_forces(&self) -> Result<CurvingTyreForces, VehicleError> {
        let straight = self.static_equilibrium()?;
        let unit = |dof: Option<usize>| -> Result<Vec<f64>, VehicleError> {
            let Some(k) = dof else {
                return Ok(vec![0.0; self.tyres.len()]);
            };
            let mut f = DVector::zeros(self.n_dofs());
            f[k] = 1.0;
            let eq = self.equilibrium_under(&f)?;
            Ok(eq
                .tyre_forces_n
                .iter()
                .zip(&self.tyres)
                .map(|(f, t)| f - t.preload_n)
                .collect())
        };
        let bodies = self
            .curve_bodies()
            .into_iter()
            .map(|b| Ok((b, unit(b.y_dof)?, unit(b.z_dof)?)))
            .collect::<Result<_, VehicleError>>()?;
        Ok(CurvingTyreForces {
            straight_n: straight.tyre_forces_n,
            bodies,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference: the resolution of gravity and the centrifugal
    /// pseudo-force onto the canted axes (lateral (0, cos φ, −sin φ) and
    /// normal (0, sin φ, cos φ) in the horizontal frame), by hand.
    #[test]
    fn unbalanced_and_normal_accelerations_resolve_gravity_and_centrifugal_force() {
        let (v, r, phi) = (20.0f64, 200.0f64, 0.1f64);
        let c = CurveSample {
            curvature_1_per_m: 1.0 / r,
            cant_rad: phi,
        };
        let g = GRAVITY_M_PER_S2;
        // Per kg in the horizontal frame: centrifugal (0, −v²/R, 0) and
        // gravity (0, 0, −g).
        let force = [0.0, -v * v / r, -g];
        let lateral = [0.0, phi.cos(), -phi.sin()];
        let normal = [0.0, phi.sin(), phi.cos()];
        let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        let close = |a: f64, b: f64| assert!((a - b).abs() < 1e-13 * b.abs().max(1.0), "{a} {b}");
        close(-c.unbalanced_lateral_m_per_s2(v), dot(force, lateral));
        close(-c.normal_m_per_s2(v), dot(force, normal));
        // Balance speed: no unbalanced acceleration, a_n = g / cos φ.
        let vb = (g * phi.tan() * r).sqrt();
        assert!(c.unbalanced_lateral_m_per_s2(vb).abs() < 1e-14);
        close(c.normal_m_per_s2(vb), g / phi.cos());
        // Straight track: nothing beyond gravity, exactly.
        assert_eq!(CurveSample::STRAIGHT.extra_load_per_kg(30.0), (0.0, 0.0));
    }
}
