//! The coupled system definition: what the stepper integrates (bridge
//! modes, car blocks, tyre contacts, moving forces, the train's motion and
//! the solver options), its consistency checks, and each car's place in the
//! stacked vector of unknowns.

use super::super::SimError;
use super::super::scheme::Scheme;
use crate::coupling::{SectionPoint, Surface, TrackModes};
use crate::irregularity::TrackPath;
use crate::vehicle::{CurveBody, TrackCurve};
use nalgebra::{DMatrix, DVector};

/// The bridge in modal coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalBlock {
    /// Circular frequencies ω, rad/s.
    pub omega: Vec<f64>,
    /// Modal damping ratios ξ.
    pub zeta: Vec<f64>,
}

/// One car's suspension system (tyres excluded; they are contacts).
#[derive(Debug, Clone, PartialEq)]
pub struct CarBlock {
    /// Mass matrix.
    pub mass: DMatrix<f64>,
    /// Suspension damping matrix.
    pub damping: DMatrix<f64>,
    /// Suspension stiffness matrix.
    pub stiffness: DMatrix<f64>,
    /// Constant generalized load (gravity), N or N·m.
    pub load: DVector<f64>,
}

/// A tyre in contact with a track beam.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactSpec {
    /// Index of the car the tyre belongs to.
    pub car: usize,
    /// Generalized direction on the car: (DOF index within the car, weight).
    pub g: Vec<(usize, f64)>,
    /// Tyre stiffness along its normal, N/m.
    pub stiffness_n_per_m: f64,
    /// Tyre damping along its normal, N·s/m.
    pub damping_n_s_per_m: f64,
    /// Preload (static compression force before gravity), N.
    pub preload_n: f64,
    /// Track beam it runs on.
    pub beam: usize,
    /// Position along the track relative to the train reference point, m
    /// (x_c(t) = s(t) + offset).
    pub offset_m: f64,
    /// Contact point and normal in the beam cross-section.
    pub point: SectionPoint,
    /// Irregularity path it runs over.
    pub path: TrackPath,
}

/// A constant force moving with the train (the "moving force" model).
#[derive(Debug, Clone, PartialEq)]
pub struct MovingForce {
    /// Track beam.
    pub beam: usize,
    /// Position relative to the train reference point, m.
    pub offset_m: f64,
    /// Contact point and normal; the beam is pushed along −normal.
    pub point: SectionPoint,
    /// Force magnitude, N (positive = compression of the contact).
    pub force_n: f64,
}

/// The curve loads of the cars' bodies (centrifugal force and the cant's
/// gravity component, [`crate::vehicle::CurveSample`]): evaluated at every
/// step at each body's own track coordinate, train reference position plus
/// `offset_m`, with the train speed of that step.
#[derive(Clone)]
pub struct CurveLoading<'a> {
    /// Curvature and cant along the track.
    pub curve: &'a dyn TrackCurve,
    /// Every loaded body: (car index, position relative to the train
    /// reference point along the track in m, the body).
    pub bodies: Vec<(usize, f64, CurveBody)>,
}

impl std::fmt::Debug for CurveLoading<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CurveLoading")
            .field("bodies", &self.bodies)
            .finish_non_exhaustive()
    }
}

/// Everything the stepper integrates.
pub struct CoupledSystem<'a> {
    /// Bridge modes (may be empty: rigid track).
    pub modal: ModalBlock,
    /// Mode shapes along the track beams (n_modes must match `modal`).
    pub shapes: &'a TrackModes,
    /// Cars.
    pub cars: Vec<CarBlock>,
    /// Tyre contacts of all cars.
    pub contacts: Vec<ContactSpec>,
    /// Moving constant forces (no vehicle DOFs).
    pub forces: Vec<MovingForce>,
    /// Surface irregularity.
    pub surface: &'a dyn Surface,
    /// Train reference position s(tₙ) at every step n = 0..=N, m.
    pub position_m: Vec<f64>,
    /// Train speed v(tₙ) at every step, m/s.
    pub speed_mps: Vec<f64>,
    /// Time step, s.
    pub dt_s: f64,
    /// Integration scheme.
    pub scheme: Scheme,
    /// Keep the convective term v ∂ψ/∂x in the contact rate (default true).
    pub convective: bool,
    /// Irregularity fade-in: profiles are tapered by a half cosine over this
    /// distance after `fade_in_start_m`, so the run does not start with a
    /// step in the surface.
    pub fade_in_m: f64,
    /// Where the fade-in starts, m (track coordinate).
    pub fade_in_start_m: f64,
    /// Initial car states; `None` = static equilibrium on a smooth rigid
    /// track under the constant loads and preloads.
    pub initial_cars: Option<Vec<DVector<f64>>>,
    /// Initial modal displacements (default zero).
    pub initial_q: Option<Vec<f64>>,
    /// Divergence bound on the bridge's and the cars' displacements (m or
    /// rad); beyond it the run fails.
    pub divergence_bound: f64,
    /// Per mode, the largest physical displacement of its shape per unit
    /// modal coordinate (m or rad; `ModalBasis::peak_amplitudes`):
    /// the bound is checked on |qⱼ| times it. Mass-normalised coordinates
    /// are in m·kg^½, so checking |qⱼ| itself would stop a heavy bridge
    /// (a 38.5 m span: |q| = 10 at 49 mm) long before anything diverges.
    /// Empty: the bound applies to |qⱼ| itself.
    pub modal_peak: Vec<f64>,
    /// When set, the bridge is not integrated: its modal motion is taken
    /// from this history (the *decoupled* model: the cars ride on the beam
    /// motion computed beforehand under moving forces, without feedback).
    pub prescribed_bridge: Option<BridgeHistory>,
    /// How the step system is reduced (default: the cheaper of the two).
    pub elimination: Elimination,
    /// Half the length of the tyre contact patch, m (0 = point contact).
    /// Beam displacements and the surface profile are averaged over the
    /// patch (see [`TrackModes::contact_patch`]).
    pub patch_half_m: f64,
    /// Unilateral tyres: a tyre whose force would become tensile lifts off
    /// (force 0) until it touches again, found by an active-set iteration
    /// within each step. `false` (linear tyres that stay attached, as the
    /// seed papers' models) is the default.
    pub unilateral: bool,
    /// Curve loads on the car bodies (`None`: a straight track, nothing is
    /// added).
    pub curving: Option<CurveLoading<'a>>,
}

/// How the coupled step system is solved; both are exact.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Elimination {
    /// The cheaper for the problem's size.
    #[default]
    Auto,
    /// Schur complement on the modes: factor an n_modes matrix per step.
    Modes,
    /// Woodbury on the contacts: factor an n_contacts matrix per step.
    Contacts,
}

/// Modal displacements and velocities at every step (n_steps + 1 rows of
/// n_modes, row-major).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BridgeHistory {
    /// q at every step.
    pub q: Vec<f64>,
    /// q̇ at every step.
    pub qd: Vec<f64>,
    /// q̈ at every step.
    pub qdd: Vec<f64>,
}

impl<'a> CoupledSystem<'a> {
    /// A system with no cars, contacts or forces, average-acceleration
    /// Newmark, convective terms on, no fade-in, zero initial bridge state,
    /// cars at static equilibrium, and a 10 m divergence bound; fill in the
    /// rest with struct update syntax or field assignment.
    pub fn new(
        modal: ModalBlock,
        shapes: &'a TrackModes,
        surface: &'a dyn Surface,
        position_m: Vec<f64>,
        speed_mps: Vec<f64>,
        dt_s: f64,
    ) -> Self {
        CoupledSystem {
            modal,
            shapes,
            cars: Vec::new(),
            contacts: Vec::new(),
            forces: Vec::new(),
            surface,
            position_m,
            speed_mps,
            dt_s,
            scheme: Scheme::average_acceleration(),
            convective: true,
            fade_in_m: 0.0,
            fade_in_start_m: 0.0,
            initial_cars: None,
            initial_q: None,
            divergence_bound: 10.0,
            modal_peak: Vec::new(),
            prescribed_bridge: None,
            elimination: Elimination::Auto,
            patch_half_m: 0.0,
            unilateral: false,
            curving: None,
        }
    }
}

impl CoupledSystem<'_> {
    /// Checks that the blocks agree in size and that every contact refers to
    /// an existing car, DOF and beam; returns the start of each car's DOFs in
    /// the stacked vectors (len = cars + 1).
    pub(super) fn car_offsets(&self) -> Result<Vec<usize>, SimError> {
        let nm = self.modal.omega.len();
        if self.modal.zeta.len() != nm || self.shapes.n_modes() != nm {
            return Err(SimError::Setup(
                "modal block and mode shapes disagree on the number of modes".into(),
            ));
        }
        if self.position_m.len() != self.speed_mps.len() || self.position_m.is_empty() {
            return Err(SimError::Setup(
                "position and speed histories must have equal, non-zero length".into(),
            ));
        }
        if !(self.dt_s > 0.0 && self.dt_s.is_finite()) {
            return Err(SimError::Setup(format!(
                "time step {} s is not positive",
                self.dt_s
            )));
        }
        let mut car_offsets = vec![0usize];
        for c in &self.cars {
            let n = c.mass.nrows();
            if c.mass.ncols() != n
                || c.damping.shape() != (n, n)
                || c.stiffness.shape() != (n, n)
                || c.load.len() != n
            {
                return Err(SimError::Setup("car block dimensions disagree".into()));
            }
            car_offsets.push(car_offsets.last().copied().unwrap_or(0) + n);
        }
        for (i, c) in self.contacts.iter().enumerate() {
            if c.car >= self.cars.len() {
                return Err(SimError::Setup(format!(
                    "contact {i} refers to a missing car"
                )));
            }
            if c.g.iter().any(|&(d, _)| d >= self.cars[c.car].mass.nrows()) {
                return Err(SimError::Setup(format!(
                    "contact {i} refers to a missing DOF"
                )));
            }
            if nm > 0 && c.beam >= self.shapes.n_beams() {
                return Err(SimError::Setup(format!(
                    "contact {i} refers to a missing beam"
                )));
            }
        }
        for (car, _, b) in self.curving.iter().flat_map(|c| &c.bodies) {
            let n = self.cars.get(*car).map_or(0, |c| c.mass.nrows());
            if [b.y_dof, b.z_dof].iter().flatten().any(|&d| d >= n) {
                return Err(SimError::Setup(format!(
                    "a curve-loaded body of car {car} refers to a missing car or DOF"
                )));
            }
        }
        Ok(car_offsets)
    }
}

/// A car's place in the stacked unknowns and its constant matrices.
pub(super) struct Car {
    /// First DOF in the stacked vectors.
    pub(super) offset: usize,
    /// Number of DOFs.
    pub(super) n: usize,
    /// First internal contact and number of contacts.
    pub(super) first: usize,
    pub(super) nc: usize,
    /// Column-major copies of M, C, K.
    pub(super) mass: Vec<f64>,
    pub(super) damping: Vec<f64>,
    pub(super) stiffness: Vec<f64>,
}

#[cfg(test)]
mod tests {
    use super::super::fixtures::{banded_car, linear_modes, tyre};
    use super::*;
    use crate::coupling::Smooth;

    #[test]
    fn inconsistent_systems_are_refused_with_the_reason() {
        // Reference: the car offsets are the running sums of the car sizes;
        // every inconsistency is a setup error naming it.
        let shapes = linear_modes(10.0, &[(1.0, 0.0), (0.0, 0.1)]);
        let base = || CoupledSystem {
            cars: vec![banded_car(2), banded_car(3)],
            contacts: vec![tyre(1, 0.0, &[(2, 1.0)], SectionPoint::VERTICAL)],
            ..CoupledSystem::new(
                ModalBlock {
                    omega: vec![10.0, 20.0],
                    zeta: vec![0.02; 2],
                },
                &shapes,
                &Smooth,
                vec![0.0; 4],
                vec![1.0; 4],
                0.01,
            )
        };
        assert_eq!(base().car_offsets().unwrap(), vec![0, 2, 5]);
        let refused = |sys: CoupledSystem<'_>, reason: &str| match sys.car_offsets() {
            Err(SimError::Setup(msg)) => assert!(msg.contains(reason), "{msg}"),
            other => panic!("expected a setup error about {reason}, got {other:?}"),
        };
        let mut s = base();
        s.modal.zeta.pop();
        refused(s, "number of modes");
        let mut s = base();
        s.speed_mps.pop();
        refused(s, "equal, non-zero length");
        refused(
            CoupledSystem {
                dt_s: 0.0,
                ..base()
            },
            "not positive",
        );
        let mut s = base();
        s.cars[1].load = DVector::zeros(2);
        refused(s, "car block dimensions");
        let mut s = base();
        s.contacts[0].car = 2;
        refused(s, "missing car");
        let mut s = base();
        s.contacts[0].g = vec![(3, 1.0)];
        refused(s, "missing DOF");
        let mut s = base();
        s.contacts[0].beam = 1;
        refused(s, "missing beam");
    }
}
