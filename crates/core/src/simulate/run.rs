//! Runs a prepared case at its fidelity and collects the histories.

use super::prepare::Prepared;
use super::record::{
    BodyProbe, CarProbe, CarSeries, FrameSink, Histories, PointDef, PointSeries, Recorder,
};
use super::shared::SharedWork;
use super::statics::{StaticReference, static_reference};
use super::vehicles::{self, TyreRef};
use crate::Error;
use crate::case::solver::{EliminationKind, Fidelity};
use crate::integrate::coupled::{
    BridgeHistory, CoupledStepper, CoupledSystem, Elimination, ModalBlock,
};
use crate::vehicle::{TrackCurve, Train};

/// Everything a run produced.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// Recorded times, s.
    pub time_s: Vec<f64>,
    /// Train-front position at the recorded times, m.
    pub position_m: Vec<f64>,
    /// Train speed at the recorded times, m/s.
    pub speed_mps: Vec<f64>,
    /// Observation points.
    pub points: Vec<PointDef>,
    /// Their histories (the velocities empty in a run that kept
    /// [`Histories::ForIndices`]).
    pub point_series: Vec<PointSeries>,
    /// Car histories (empty with the moving-force model; the DOF histories
    /// empty in a run that kept [`Histories::ForIndices`]).
    pub cars: Vec<CarSeries>,
    /// The static reference.
    pub statics: StaticReference,
    /// Time step, s.
    pub dt_s: f64,
    /// Recording interval, s.
    pub sample_dt_s: f64,
    /// Number of steps taken.
    pub n_steps: usize,
    /// Fidelity used.
    pub fidelity: Fidelity,
    /// Soft events (modes cut, lift-off, fit of the vehicle on the beam…).
    pub warnings: Vec<String>,
}

fn sparse_row(j: &nalgebra::Matrix3xX<f64>, row: usize, offset: usize) -> Vec<(usize, f64)> {
    (0..j.ncols())
        .filter(|&c| j[(row, c)] != 0.0)
        .map(|c| (offset + c, j[(row, c)]))
        .collect()
}

/// Probes of the multibody cars: every DOF, the car body at its centre and
/// above each bogie, every tyre.
fn multibody_probes(train: &Train, refs: &[TyreRef]) -> Vec<CarProbe> {
    let mut offset = 0;
    let mut out = Vec::new();
    for (k, car) in train.cars.iter().enumerate() {
        let m = &car.model;
        let body = &m.bodies[m.car_body];
        let mut points = Vec::new();
        let mut add = |name: String, p: [f64; 3]| {
            if let Some(j) = m.point_jacobian(m.car_body, p) {
                points.push(BodyProbe {
                    name,
                    lateral: sparse_row(&j, 1, offset),
                    vertical: sparse_row(&j, 2, offset),
                });
            }
        };
        add("centre".into(), body.cg_m);
        for (bi, b) in m.bodies.iter().enumerate() {
            if bi != m.car_body {
                add(format!("above-{}", b.name), [b.cg_m[0], 0.0, body.cg_m[2]]);
            }
        }
        let dofs = m
            .dofs
            .iter()
            .enumerate()
            .map(|(i, d)| (format!("{}.{}", d.body, d.component.name()), offset + i))
            .collect();
        let tyres = refs
            .iter()
            .enumerate()
            .filter(|(_, r)| r.car == k)
            .map(|(ci, r)| (m.tyres[r.tyre].name.clone(), ci))
            .collect();
        out.push(CarProbe {
            name: format!("car{k}"),
            dofs,
            body_points: points,
            tyres,
            lateral_modelled: true,
        });
        offset += m.n_dofs();
    }
    out
}

/// The coupled system of a prepared case without vehicles or forces: the
/// bridge modes, tables, profiles, trajectory and the `[solver]` settings.
pub fn base_system<'a>(p: &'a Prepared, modal: &ModalBlock) -> CoupledSystem<'a> {
    let s = &p.case.spec().solver;
    let mut sys = CoupledSystem::new(
        modal.clone(),
        &p.track,
        &p.profiles,
        p.window.position_m.clone(),
        p.window.speed_mps.clone(),
        p.window.dt_s,
    );
    sys.scheme = s.scheme();
    sys.convective = s.convective_terms;
    sys.fade_in_m = s.irregularity_fade_in_m;
    // Every tyre starts behind the fade-in, so the run starts at rest.
    sys.fade_in_start_m = p.window.position_m[0] + p.train.tyre_extent_m().1;
    sys.divergence_bound = s.divergence_bound_m;
    sys.modal_peak = p.modal.peak_amplitudes();
    sys.patch_half_m = 0.5 * s.tyre_patch_length_m;
    sys.unilateral = s.tyre_contact == crate::case::solver::TyreContactKind::Unilateral;
    sys.elimination = match s.elimination {
        EliminationKind::Auto => Elimination::Auto,
        EliminationKind::Modes => Elimination::Modes,
        EliminationKind::Contacts => Elimination::Contacts,
    };
    sys
}

fn integrate(
    sys: CoupledSystem<'_>,
    rec: &mut Recorder,
    mut sink: Option<&mut dyn FrameSink>,
    mut history: Option<&mut BridgeHistory>,
) -> Result<usize, Error> {
    let mut st = CoupledStepper::new(sys)?;
    loop {
        let view = st.view();
        if let Some(h) = history.as_deref_mut() {
            h.q.extend_from_slice(view.q);
            h.qd.extend_from_slice(view.qd);
            h.qdd.extend_from_slice(view.qdd);
        }
        match sink.as_mut() {
            Some(s) => rec.observe(&view, Some(&mut **s))?,
            None => rec.observe(&view, None)?,
        }
        if st.step_index() >= st.n_steps() {
            break;
        }
        st.step()?;
    }
    Ok(st.n_steps())
}

/// The multibody cars' initial states: the static equilibrium on a straight
/// track, the quasi-static curving state where the train starts in a curve.
fn initial_states(p: &Prepared) -> Result<Vec<nalgebra::DVector<f64>>, Error> {
    Ok(match p.curve.as_deref() {
        None => vehicles::static_states(&p.train)?,
        Some(c) => {
            vehicles::curving_states(&p.train, c, p.window.position_m[0], p.window.speed_mps[0])?
        }
    })
}

/// The warning of a run in a curve whose bridge does not carry the curve
/// loads: the moving forces (`"force"`, and the bridge pass of
/// `"decoupled"`) and the sprung masses are the straight-track static tyre
/// forces, so the centrifugal force and the cant's gravity component never
/// reach the beam; only `"multibody"` carries them to it through the tyres.
/// The static reference of the impact coefficient carries them whatever the
/// fidelity. `None` for `"multibody"`.
pub fn curve_fidelity_warning(fidelity: Fidelity) -> Option<String> {
    let (model, cars) = match fidelity {
        Fidelity::Multibody => return None,
        Fidelity::Force => ("moving-force", "there are no cars to carry them"),
        Fidelity::SprungMass => ("sprung-mass", "the sprung masses have no lateral motion"),
        Fidelity::Decoupled => (
            "decoupled",
            "they act on the cars, driven by the beam's motion under those forces",
        ),
    };
    Some(format!(
        "{model} model in a curve: the bridge is loaded by the straight-track static tyre forces, so the centrifugal and cant loads do not reach it ({cars}); the bridge results are those of a train without curving loads, and the impact coefficient compares them with a static reference that has them. solver.fidelity = \"multibody\" carries the curve loads to the bridge through the tyres"
    ))
}

/// What a run integrates, per fidelity.
enum Plan<'p> {
    /// One coupled system (multibody, sprung masses or moving forces).
    Single(Box<CoupledSystem<'p>>),
    /// Moving forces first, then the cars on the recorded beam motion.
    Decoupled {
        forces: Box<CoupledSystem<'p>>,
        cars: Box<CoupledSystem<'p>>,
    },
}

/// A run ready to go: its systems are assembled and its recorded channels
/// known (so a log can be opened before the first step).
pub struct Runner<'p> {
    p: &'p Prepared,
    plan: Plan<'p>,
    probes: Vec<CarProbe>,
    warnings: Vec<String>,
    keep: Histories,
}

impl<'p> Runner<'p> {
    /// Assembles the systems of the case's fidelity.
    pub fn new(p: &'p Prepared) -> Result<Runner<'p>, Error> {
        let modal = ModalBlock {
            omega: p.modal.omega_rad_s.clone(),
            zeta: p.modal.damping_ratios.clone(),
        };
        let mut warnings = p.warnings.clone();
        if p.curve.is_some() {
            warnings.extend(curve_fidelity_warning(p.fidelity));
        }
        let (plan, probes) = match p.fidelity {
            Fidelity::Multibody => {
                let mut sys = base_system(p, &modal);
                let (cars, contacts, refs) = vehicles::multibody(&p.train, &p.section);
                sys.cars = cars;
                sys.contacts = contacts;
                sys.initial_cars = Some(initial_states(p)?);
                sys.curving = p
                    .curve
                    .as_deref()
                    .map(|c| vehicles::curve_loading(&p.train, c as &dyn TrackCurve));
                (
                    Plan::Single(Box::new(sys)),
                    multibody_probes(&p.train, &refs),
                )
            }
            Fidelity::Force => {
                let mut sys = base_system(p, &modal);
                let (forces, _) = vehicles::moving_forces(&p.train, &p.section)?;
                sys.forces = forces;
                (Plan::Single(Box::new(sys)), Vec::new())
            }
            Fidelity::SprungMass => {
                let mut sys = base_system(p, &modal);
                let (cars, contacts, axles) = vehicles::sprung_masses(&p.train, &p.section)?;
                let mut probes: Vec<CarProbe> = (0..p.train.cars.len())
                    .map(|k| CarProbe {
                        name: format!("car{k}"),
                        dofs: Vec::new(),
                        body_points: Vec::new(),
                        tyres: Vec::new(),
                        lateral_modelled: false,
                    })
                    .collect();
                for (a, axle) in axles.iter().enumerate() {
                    probes[axle.car]
                        .dofs
                        .push((format!("{}@{:.3}.z", axle.body, axle.x_m), a));
                }
                for (ci, c) in contacts.iter().enumerate() {
                    let car = axles[c.car].car;
                    probes[car].tyres.push((format!("axle{}-{ci}", c.car), ci));
                }
                for probe in probes.iter_mut() {
                    let n = probe.dofs.len().max(1) as f64;
                    let vertical = probe.dofs.iter().map(|d| (d.1, 1.0 / n)).collect();
                    probe.body_points.push(BodyProbe {
                        name: "centre".into(),
                        lateral: Vec::new(),
                        vertical,
                    });
                }
                warnings.push(
                    "sprung-mass model: one vertical mass per axle; body accelerations are the mean of the car's axle masses, lateral motion is not modelled".into(),
                );
                sys.cars = cars;
                sys.contacts = contacts;
                (Plan::Single(Box::new(sys)), probes)
            }
            Fidelity::Decoupled => {
                let mut forces = base_system(p, &modal);
                forces.forces = vehicles::moving_forces(&p.train, &p.section)?.0;
                let mut cars = base_system(p, &modal);
                let (blocks, contacts, refs) = vehicles::multibody(&p.train, &p.section);
                cars.cars = blocks;
                cars.contacts = contacts;
                cars.initial_cars = Some(initial_states(p)?);
                cars.curving = p
                    .curve
                    .as_deref()
                    .map(|c| vehicles::curve_loading(&p.train, c as &dyn TrackCurve));
                warnings.push(
                    "decoupled model: bridge under moving forces, cars driven by that beam motion without feedback".into(),
                );
                (
                    Plan::Decoupled {
                        forces: Box::new(forces),
                        cars: Box::new(cars),
                    },
                    multibody_probes(&p.train, &refs),
                )
            }
        };
        Ok(Runner {
            p,
            plan,
            probes,
            warnings,
            keep: Histories::All,
        })
    }

    /// Keeps the histories `keep` (every channel by default).
    pub fn keeping(mut self, keep: Histories) -> Self {
        self.keep = keep;
        self
    }

    /// What is recorded of each car.
    pub fn probes(&self) -> &[CarProbe] {
        &self.probes
    }

    /// Integrates; `sink` receives every recorded sample.
    pub fn run(self, sink: Option<&mut dyn FrameSink>) -> Result<RunResult, Error> {
        self.run_shared(sink, None)
    }

    /// [`Runner::run`], taking the static reference from `shared` when an
    /// earlier case with the same bridge and standing train computed it.
    pub fn run_shared(
        self,
        sink: Option<&mut dyn FrameSink>,
        shared: Option<&SharedWork>,
    ) -> Result<RunResult, Error> {
        let p = self.p;
        let decimate = p.case.spec().output.decimate as usize;
        let n_rec = p.window.position_m.len() / decimate + 1;
        let mut warnings = self.warnings;
        let keep = self.keep;
        let (rec, n_steps) = match self.plan {
            Plan::Single(sys) => {
                let mut rec =
                    Recorder::keeping(&p.track, &p.points, self.probes, decimate, n_rec, keep);
                let n = integrate(*sys, &mut rec, sink, None)?;
                (rec, n)
            }
            Plan::Decoupled { forces, mut cars } => {
                let mut bridge_rec =
                    Recorder::keeping(&p.track, &p.points, Vec::new(), decimate, n_rec, keep);
                let mut history = BridgeHistory::default();
                integrate(*forces, &mut bridge_rec, None, Some(&mut history))?;
                cars.prescribed_bridge = Some(history);
                let mut rec =
                    Recorder::keeping(&p.track, &p.points, self.probes, decimate, n_rec, keep);
                let n = integrate(*cars, &mut rec, sink, None)?;
                rec.points = bridge_rec.points;
                (rec, n)
            }
        };
        let step_m = p.case.spec().solver.static_step_m;
        let statics = match shared {
            Some(s) => s.static_reference(p, step_m)?,
            None => static_reference(p, step_m)?,
        };
        let unilateral =
            p.case.spec().solver.tyre_contact == crate::case::solver::TyreContactKind::Unilateral;
        if let Some(w) = tyre_warning(&rec.car_series, unilateral) {
            warnings.push(w);
        }
        Ok(RunResult {
            time_s: rec.time_s,
            position_m: rec.position_m,
            speed_mps: rec.speed_mps,
            points: p.points.clone(),
            point_series: rec.points,
            cars: rec.car_series,
            statics,
            dt_s: p.window.dt_s,
            sample_dt_s: p.window.dt_s * decimate as f64,
            n_steps,
            fidelity: p.fidelity,
            warnings,
        })
    }
}

/// Runs the case at its fidelity. `sink` receives every recorded sample
/// (for streaming logs).
pub fn run(p: &Prepared, sink: Option<&mut dyn FrameSink>) -> Result<RunResult, Error> {
    Runner::new(p)?.run(sink)
}

/// Where the tyre-force warning is explained.
pub const TYRE_WARNING_DOC: &str = "docs/outputs.md, \"Warnings\"";

/// One warning for the whole train when tyre forces reach 0 (unilateral
/// tyres: lift-off) or become tensile (linear tyres): how many cars, the
/// most tyres of one car, the lowest force and where; `None` when no tyre
/// does. One line however many cars (the shipped cases' guide tyres pull on
/// every car).
fn tyre_warning(cars: &[CarSeries], unilateral: bool) -> Option<String> {
    let mut n_cars = 0;
    let mut most = (0, 0);
    let mut worst: Option<(f64, &str, &str)> = None;
    for car in cars {
        let mut tensile = 0;
        for (j, f) in car.tyre_force_n.iter().enumerate() {
            if let Some(min) = f.iter().cloned().reduce(f64::min)
                && min <= 0.0
            {
                tensile += 1;
                if worst.is_none_or(|(w, _, _)| min < w) {
                    worst = Some((min, &car.name, &car.tyre_names[j]));
                }
            }
        }
        if tensile > 0 {
            n_cars += 1;
            if tensile > most.0 {
                most = (tensile, car.tyre_names.len());
            }
        }
    }
    let (min, car, tyre) = worst?;
    let (tyres, of) = most;
    let total = cars.len();
    Some(if unilateral {
        format!(
            "tyres lift off at some time on {n_cars} of {total} cars (up to {tyres} of {of} tyres of a car, e.g. {car} {tyre}; solver.tyre_contact = \"unilateral\"; {TYRE_WARNING_DOC})"
        )
    } else {
        format!(
            "tyre forces become tensile on {n_cars} of {total} cars (up to {tyres} of {of} tyres of a car; lowest {min:.0} N, {car} tyre {tyre}): those tyres would lift off; the linear contact model keeps them attached (solver.tyre_contact = \"unilateral\" lets them lift off; {TYRE_WARNING_DOC})"
        )
    })
}
