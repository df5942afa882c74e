//! A car (or a train) running at constant speed over a rigid track with
//! irregular surfaces.
//!
//! On a rigid track the tyres are springs to the prescribed surface, so
//! each car is the linear time-invariant system
//! `M ẍ + (C + Σ c g gᵀ) ẋ + (K + Σ k g gᵀ) x = f_g + Σ g (preload + k s + c ṡ)`
//! with `s = ±r(X_tyre)` the surface displacement along the tyre normal and
//! `ṡ = ±v dr/dx` (the rate term of the moving contact). It starts from
//! the static equilibrium and is integrated with [`LtiStepper`].

use super::SimError;
use super::lti::LtiStepper;
use super::scheme::Scheme;
use crate::irregularity::TrackPath;
use crate::vehicle::{StaticEquilibrium, Train, VehicleModel};
use nalgebra::{DMatrix, DVector};

/// Settings of a rigid-track run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidTrackRun {
    /// Speed, m/s.
    pub speed_m_per_s: f64,
    /// Time step, s.
    pub dt_s: f64,
    /// Number of steps.
    pub steps: usize,
    /// Time-integration scheme.
    pub scheme: Scheme,
    /// Track position at t = 0 of the car centre ([`run_car`]) or of the
    /// train front ([`run_train`]), m.
    pub start_x_m: f64,
}

/// Time histories of one car on a rigid track; row `i` is time
/// `time_s[i] = i · dt`.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidTrackResult {
    /// Times, s.
    pub time_s: Vec<f64>,
    /// The static equilibrium the run started from.
    pub static_state: StaticEquilibrium,
    /// DOF displacements from the reference geometry (static deflection
    /// included), m and rad: `(steps + 1) × n`.
    pub displacement: DMatrix<f64>,
    /// DOF velocities.
    pub velocity: DMatrix<f64>,
    /// DOF accelerations.
    pub acceleration: DMatrix<f64>,
    /// Tyre forces along their normals, N: `(steps + 1) × tyres`.
    pub tyre_force_n: DMatrix<f64>,
    /// Soft events (a tyre force below 0: the linear model keeps the tyre in
    /// contact where a real one would lift off).
    pub warnings: Vec<String>,
}

/// Runs one car over the profiles `profile(path, x) = (r, dr/dx)` (m, m/m)
/// along the track coordinate x; the car centre is at
/// `run.start_x_m + v t`.
pub fn run_car<P>(
    model: &VehicleModel,
    profile: &P,
    run: &RigidTrackRun,
) -> Result<RigidTrackResult, SimError>
where
    P: Fn(TrackPath, f64) -> (f64, f64),
{
    let n = model.n_dofs();
    let k = model.rigid_track_stiffness();
    let c = model.rigid_track_damping();
    let static_state = model.static_equilibrium()?;
    let base = model.static_load();
    let mut stepper = LtiStepper::new(&model.mass, &c, &k, run.scheme, run.dt_s)?;
    let nt = model.tyres.len();
    let rows = run.steps + 1;
    let mut out = RigidTrackResult {
        time_s: Vec::with_capacity(rows),
        displacement: DMatrix::zeros(rows, n),
        velocity: DMatrix::zeros(rows, n),
        acceleration: DMatrix::zeros(rows, n),
        tyre_force_n: DMatrix::zeros(rows, nt),
        warnings: Vec::new(),
        static_state,
    };
    let mut f = DVector::zeros(n);
    let mut surface = vec![(0.0, 0.0); nt];
    let mut lift_off = vec![None; nt];
    let load = |t: f64, f: &mut DVector<f64>, surface: &mut [(f64, f64)]| {
        f.copy_from(&base);
        let xc = run.start_x_m + run.speed_m_per_s * t;
        for (tyre, s) in model.tyres.iter().zip(surface.iter_mut()) {
            let (r, drdx) = profile(tyre.path, xc + tyre.contact_m[0]);
            *s = (
                tyre.surface_displacement(r),
                tyre.surface_displacement(run.speed_m_per_s * drdx),
            );
            let q = tyre.stiffness_n_per_m * s.0 + tyre.damping_n_s_per_m * s.1;
            f.axpy(q, &tyre.g, 1.0);
        }
    };
    load(0.0, &mut f, &mut surface);
    stepper.start(0.0, &out.static_state.x, &DVector::zeros(n), &f)?;
    for i in 0..rows {
        if i > 0 {
            let t = i as f64 * run.dt_s;
            load(t, &mut f, &mut surface);
            stepper.step(&f)?;
        }
        let t = i as f64 * run.dt_s;
        out.time_s.push(t);
        let (x, v, a) = (
            stepper.displacement(),
            stepper.velocity(),
            stepper.acceleration(),
        );
        for j in 0..n {
            out.displacement[(i, j)] = x[j];
            out.velocity[(i, j)] = v[j];
            out.acceleration[(i, j)] = a[j];
        }
        for (j, tyre) in model.tyres.iter().enumerate() {
            let force = tyre.force(x, v, surface[j].0, surface[j].1);
            out.tyre_force_n[(i, j)] = force;
            if force < 0.0 && lift_off[j].is_none() {
                lift_off[j] = Some(t);
            }
        }
    }
    for (tyre, t) in model.tyres.iter().zip(lift_off) {
        if let Some(t) = t {
            out.warnings.push(format!(
                "tyre {}: force below 0 from t = {t} s (a real tyre would lift off; the linear \
                 model keeps it in contact)",
                tyre.name
            ));
        }
    }
    Ok(out)
}

/// Runs every car of a train (the cars are independent on a rigid track);
/// the train front is at `run.start_x_m + v t`.
pub fn run_train<P>(
    train: &Train,
    profile: &P,
    run: &RigidTrackRun,
) -> Result<Vec<RigidTrackResult>, SimError>
where
    P: Fn(TrackPath, f64) -> (f64, f64),
{
    train
        .cars
        .iter()
        .map(|car| {
            let r = RigidTrackRun {
                start_x_m: run.start_x_m - car.offset_m,
                ..*run
            };
            run_car(&car.model, profile, &r)
        })
        .collect()
}
