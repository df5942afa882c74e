//! The train as the solver sees it, at each fidelity level: multibody cars
//! with their tyre contacts, one sprung mass per axle, or moving constant
//! forces.

use crate::case::vehicle::{DofName, TyreKind};
use crate::coupling::SectionPoint;
use crate::integrate::coupled::{CarBlock, ContactSpec, CurveLoading, MovingForce};
use crate::vehicle::{TrackCurve, Train, VehicleError, VehicleModel};
use nalgebra::{DMatrix, DVector};

/// Standard gravity, m/s².
const G: f64 = 9.81;

/// The track-beam cross-section the train runs on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamSection {
    /// Track beam index.
    pub beam: usize,
    /// Height of the running surface above the shear centre, m.
    pub running_surface_height_m: f64,
    /// Half the beam width (side faces), m.
    pub half_width_m: f64,
}

/// Where the tyre touches the section: running tyres on the top surface at
/// their own lateral position, guide and stabilizing tyres on the side face
/// their normal points away from, at their own height below the running
/// surface.
pub fn section_point(
    contact_m: [f64; 3],
    normal: [f64; 3],
    kind: TyreKind,
    beam: &BeamSection,
) -> SectionPoint {
    match kind {
        TyreKind::Running => SectionPoint {
            lever_y_m: contact_m[1],
            lever_z_m: beam.running_surface_height_m,
            normal_y: normal[1],
            normal_z: normal[2],
        },
        TyreKind::Guide | TyreKind::Stabilizing => SectionPoint {
            lever_y_m: beam.half_width_m * normal[1].signum(),
            lever_z_m: beam.running_surface_height_m + contact_m[2],
            normal_y: normal[1],
            normal_z: normal[2],
        },
    }
}

/// Identifies a contact: car and tyre index within the car's model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TyreRef {
    /// Car index.
    pub car: usize,
    /// Tyre index in the car's `VehicleModel::tyres`.
    pub tyre: usize,
}

fn sparse_g(g: &DVector<f64>) -> Vec<(usize, f64)> {
    g.iter()
        .enumerate()
        .filter(|(_, v)| **v != 0.0)
        .map(|(i, v)| (i, *v))
        .collect()
}

/// Checks that the side tyres of a car sit where the beam's faces are.
pub fn check_fit(model: &VehicleModel, beam: &BeamSection, warnings: &mut Vec<String>) {
    let side: Vec<f64> = model
        .tyres
        .iter()
        .filter(|t| t.kind != TyreKind::Running)
        .map(|t| t.contact_m[1].abs())
        .collect();
    if let Some(max) = side.iter().cloned().reduce(f64::max)
        && (max - beam.half_width_m).abs() > 0.05
    {
        warnings.push(format!(
            "vehicle \"{}\" has side tyres at |y| = {max:.3} m but the track beam's faces are at ±{:.3} m: the side contacts are placed on the beam faces",
            model.name, beam.half_width_m
        ));
    }
}

/// The multibody train: one car block per car and one contact per tyre.
pub fn multibody(
    train: &Train,
    beam: &BeamSection,
) -> (Vec<CarBlock>, Vec<ContactSpec>, Vec<TyreRef>) {
    let mut cars = Vec::new();
    let mut contacts = Vec::new();
    let mut refs = Vec::new();
    for (k, car) in train.cars.iter().enumerate() {
        let m = &car.model;
        cars.push(CarBlock {
            mass: m.mass.clone(),
            damping: m.damping.clone(),
            stiffness: m.stiffness.clone(),
            load: m.gravity.clone(),
        });
        for (i, t) in m.tyres.iter().enumerate() {
            contacts.push(ContactSpec {
                car: k,
                g: sparse_g(&t.g),
                stiffness_n_per_m: t.stiffness_n_per_m,
                damping_n_s_per_m: t.damping_n_s_per_m,
                preload_n: t.preload_n,
                beam: beam.beam,
                offset_m: -car.offset_m + t.contact_m[0],
                point: section_point(t.contact_m, t.normal, t.kind, beam),
                path: t.path,
            });
            refs.push(TyreRef { car: k, tyre: i });
        }
    }
    (cars, contacts, refs)
}

/// Each car's static equilibrium on a smooth rigid track, the initial state
/// of every multibody run: [`VehicleModel::static_equilibrium`], whose free
/// motions (e.g. longitudinal DOFs no tyre restrains) carry no load and stay
/// at 0. The same solve gives the moving forces, the sprung masses and the
/// static reference, so every fidelity starts from one equilibrium.
pub fn static_states(train: &Train) -> Result<Vec<DVector<f64>>, VehicleError> {
    train
        .cars
        .iter()
        .map(|c| c.model.static_equilibrium().map(|e| e.x))
        .collect()
}

/// The curve loads of every body of every multibody car, at each body's own
/// track coordinate (train front + its offset).
pub fn curve_loading<'a>(train: &Train, curve: &'a dyn TrackCurve) -> CurveLoading<'a> {
    let mut bodies = Vec::new();
    for (k, car) in train.cars.iter().enumerate() {
        for b in car.model.curve_bodies() {
            bodies.push((k, -car.offset_m + b.x_m, b));
        }
    }
    CurveLoading { curve, bodies }
}

/// Each car's quasi-static curving state with the train front at
/// `front_s_m` and the speed `speed_m_per_s`
/// ([`VehicleModel::curving_equilibrium`]): the initial state of a run in a
/// curve, so that only the dynamics remain in the histories.
pub fn curving_states(
    train: &Train,
    curve: &dyn TrackCurve,
    front_s_m: f64,
    speed_m_per_s: f64,
) -> Result<Vec<DVector<f64>>, VehicleError> {
    train
        .cars
        .iter()
        .map(|c| {
            c.model
                .curving_equilibrium(curve, front_s_m - c.offset_m, speed_m_per_s)
                .map(|e| e.x)
        })
        .collect()
}

/// Sets up what `run` sets up for a multibody car — its blocks and tyre
/// contacts, the initial state from [`static_states`], the step matrices —
/// on a smooth rigid track, and takes one step. `monorail-vbi check
/// VEHICLE.toml` calls it, so that it refuses what a run would refuse, with
/// the same error.
pub fn check_on_rigid_track(model: &VehicleModel) -> Result<(), crate::Error> {
    use crate::coupling::TrackModes;
    use crate::coupling::surface::Smooth;
    use crate::integrate::coupled::{CoupledStepper, CoupledSystem, ModalBlock};
    const SPEED_MPS: f64 = 10.0;
    const DT_S: f64 = 1e-3;
    let train = Train::uniform(model, 1, 0.0, SPEED_MPS);
    let half_width_m = model
        .tyres
        .iter()
        .filter(|t| t.kind != TyreKind::Running)
        .map(|t| t.contact_m[1].abs())
        .fold(0.0, f64::max);
    let section = BeamSection {
        beam: 0,
        running_surface_height_m: 0.0,
        half_width_m,
    };
    let track = TrackModes::rigid(1.0).map_err(crate::fe::FeError::Build)?;
    let (cars, contacts, _) = multibody(&train, &section);
    let mut sys = CoupledSystem::new(
        ModalBlock {
            omega: Vec::new(),
            zeta: Vec::new(),
        },
        &track,
        &Smooth,
        vec![0.0, SPEED_MPS * DT_S],
        vec![SPEED_MPS; 2],
        DT_S,
    );
    sys.cars = cars;
    sys.contacts = contacts;
    sys.initial_cars = Some(static_states(&train)?);
    CoupledStepper::new(sys)?.step()?;
    Ok(())
}

/// The moving-force train: every tyre's static force (from the car's static
/// equilibrium on a rigid track) as a constant force moving with the train.
pub fn moving_forces(
    train: &Train,
    beam: &BeamSection,
) -> Result<(Vec<MovingForce>, Vec<TyreRef>), VehicleError> {
    let mut forces = Vec::new();
    let mut refs = Vec::new();
    for (k, car) in train.cars.iter().enumerate() {
        let eq = car.model.static_equilibrium()?;
        for (i, t) in car.model.tyres.iter().enumerate() {
            forces.push(MovingForce {
                beam: beam.beam,
                offset_m: -car.offset_m + t.contact_m[0],
                point: section_point(t.contact_m, t.normal, t.kind, beam),
                force_n: eq.tyre_forces_n[i],
            });
            refs.push(TyreRef { car: k, tyre: i });
        }
    }
    Ok((forces, refs))
}

/// One sprung mass per axle (the simplified model): each axle, i.e. each
/// group of running tyres of one bogie at one x, becomes a vertical mass
/// M = P/g carrying the axle's static load P, on its running tyres with
/// their shares of a spring k = P/δ that gives the car body's static
/// deflection δ on a rigid track (suspension and tyres in series), damped at
/// the car's body-bounce damping ratio: c = 2ζ√(kM). Guide and stabilizing
/// tyres, roll, pitch and lateral motion are not represented.
pub fn sprung_masses(train: &Train, beam: &BeamSection) -> Result<SprungTrain, VehicleError> {
    let mut cars = Vec::new();
    let mut contacts = Vec::new();
    let mut axles_out = Vec::new();
    for (k, car) in train.cars.iter().enumerate() {
        let m = &car.model;
        let eq = m.static_equilibrium()?;
        let body = &m.bodies[m.car_body];
        let zi = m.dof_index(&body.name, DofName::Z).ok_or_else(|| {
            VehicleError::Assemble(format!(
                "the sprung-mass model needs the vertical DOF of the car body \"{}\"",
                body.name
            ))
        })?;
        let delta = -eq.x[zi];
        if delta.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return Err(VehicleError::Assemble(format!(
                "the car body of \"{}\" does not sag under gravity (static z = {}): no sprung-mass equivalent",
                m.name, eq.x[zi]
            )));
        }
        let zeta = m
            .natural_modes()?
            .iter()
            .find(|md| md.description.starts_with("body bounce"))
            .map(|md| md.damping_ratio.min(1.0))
            .unwrap_or(0.0);
        // Axles: running tyres grouped by body and x.
        let mut groups: Vec<(usize, f64, Vec<usize>)> = Vec::new();
        for (i, t) in m.tyres.iter().enumerate() {
            if t.kind != TyreKind::Running {
                continue;
            }
            match groups
                .iter_mut()
                .find(|(b, x, _)| *b == t.body && (x - t.contact_m[0]).abs() < 1e-6)
            {
                Some(g) => g.2.push(i),
                None => groups.push((t.body, t.contact_m[0], vec![i])),
            }
        }
        for (body_i, x, tyres) in groups {
            let p: f64 = tyres.iter().map(|&i| eq.tyre_forces_n[i]).sum();
            if p.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
                continue;
            }
            let mass = p / G;
            let ka = p / delta;
            let ca = 2.0 * zeta * (ka * mass).sqrt();
            let idx = cars.len();
            cars.push(CarBlock {
                mass: DMatrix::from_element(1, 1, mass),
                damping: DMatrix::zeros(1, 1),
                stiffness: DMatrix::zeros(1, 1),
                load: DVector::from_element(1, -mass * G),
            });
            for &i in &tyres {
                let t = &m.tyres[i];
                let share = eq.tyre_forces_n[i] / p;
                contacts.push(ContactSpec {
                    car: idx,
                    g: vec![(0, 1.0)],
                    stiffness_n_per_m: ka * share,
                    damping_n_s_per_m: ca * share,
                    preload_n: 0.0,
                    beam: beam.beam,
                    offset_m: -car.offset_m + t.contact_m[0],
                    point: section_point(t.contact_m, t.normal, t.kind, beam),
                    path: t.path,
                });
            }
            axles_out.push(SprungAxle {
                car: k,
                body: m.bodies[body_i].name.clone(),
                x_m: x,
                mass_kg: mass,
                stiffness_n_per_m: ka,
                damping_n_s_per_m: ca,
            });
        }
    }
    Ok((cars, contacts, axles_out))
}

/// The sprung-mass train: one single-DOF block per axle, its contacts, and
/// what each block stands for.
pub type SprungTrain = (Vec<CarBlock>, Vec<ContactSpec>, Vec<SprungAxle>);

/// One axle of the sprung-mass model.
#[derive(Debug, Clone, PartialEq)]
pub struct SprungAxle {
    /// Car it comes from.
    pub car: usize,
    /// Bogie body.
    pub body: String,
    /// Axle x in the car frame, m.
    pub x_m: f64,
    /// Sprung mass, kg.
    pub mass_kg: f64,
    /// Equivalent stiffness, N/m.
    pub stiffness_n_per_m: f64,
    /// Equivalent damping, N·s/m.
    pub damping_n_s_per_m: f64,
}
