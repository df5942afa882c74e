//! A car as [`VehicleModel::new`](super::VehicleModel::new) takes it: its
//! bodies, suspension connections and tyres, plain and resolved (every
//! mirrored or repeated copy written out, every normal and track path
//! given), SI, in the car frame: origin at the car centre on the running
//! surface, x forward, y left, z up.

use super::{DofName, TyreKind};
use crate::irregularity::TrackPath;

/// Added passenger masses of the load cases, kg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Passengers {
    /// Standard load, kg.
    pub standard_kg: f64,
    /// Overload, kg.
    pub overload_kg: f64,
}

/// One rigid body (car body or bogie frame).
#[derive(Debug, Clone, PartialEq)]
pub struct BodyInput {
    /// Unique name.
    pub name: String,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Principal moments of inertia about the centre of gravity (roll,
    /// pitch, yaw; principal axes along the car axes), kg·m².
    pub inertia_kg_m2: [f64; 3],
    /// Centre of gravity, m.
    pub cg_m: [f64; 3],
    /// Degrees of freedom (any subset, any order); none: the body moves
    /// with the car frame.
    pub dofs: Vec<DofName>,
}

/// What a suspension connection is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ConnectionKind {
    /// Air spring: springs and dampers along x, y, z at one point.
    AirSpring,
    /// Traction link (rubber pile, centre pin): along x, y, z at one point.
    TractionLink,
    /// Damper (and optional spring) along the line between two points.
    Damper,
}

impl ConnectionKind {
    /// The snake_case name (`air_spring`, `traction_link`, `damper`).
    pub fn name(self) -> &'static str {
        match self {
            ConnectionKind::AirSpring => "air_spring",
            ConnectionKind::TractionLink => "traction_link",
            ConnectionKind::Damper => "damper",
        }
    }
}

/// The geometry and coefficients of one connection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ConnectionForm {
    /// Springs and dampers along x, y, z at one point (N/m, N·s/m).
    Bushing {
        /// Attachment point, car frame, m.
        point_m: [f64; 3],
        /// Stiffness along x, y, z.
        stiffness: [f64; 3],
        /// Damping along x, y, z.
        damping: [f64; 3],
    },
    /// Spring and damper along the line from `point_a_m` to `point_b_m`.
    Axial {
        /// Point on the first body.
        point_a_m: [f64; 3],
        /// Point on the second body.
        point_b_m: [f64; 3],
        /// Stiffness, N/m.
        stiffness: f64,
        /// Damping, N·s/m.
        damping: f64,
    },
}

/// One suspension connection between two bodies.
#[derive(Debug, Clone, PartialEq)]
pub struct ConnectionInput {
    /// Unique name.
    pub name: String,
    /// What it is.
    pub kind: ConnectionKind,
    /// The two body names (the first carries `point_a_m` of an axial
    /// element).
    pub bodies: [String; 2],
    /// Geometry and coefficients.
    pub form: ConnectionForm,
}

/// One tyre between a body and a surface of the track beam.
#[derive(Debug, Clone, PartialEq)]
pub struct TyreInput {
    /// Unique name.
    pub name: String,
    /// Running, guide or stabilizing.
    pub kind: TyreKind,
    /// Name of the body it is mounted on.
    pub body: String,
    /// Contact point, car frame, m.
    pub contact_m: [f64; 3],
    /// Unit normal from the beam surface towards the tyre.
    pub normal: [f64; 3],
    /// Track path whose profile the tyre runs over.
    pub path: TrackPath,
    /// Radial stiffness, N/m.
    pub stiffness_n_per_m: f64,
    /// Radial damping, N·s/m.
    pub damping_n_s_per_m: f64,
    /// Force in the reference state (x = 0, smooth track), N.
    pub preload_n: f64,
}

impl TyreInput {
    /// Sign relating the path's profile (+z or +y, see [`TrackPath`]) to the
    /// surface displacement along this tyre's normal: `s = sign · r`.
    pub fn path_sign(&self) -> f64 {
        let a = if self.path.is_vertical() {
            [0.0, 0.0, 1.0]
        } else {
            [0.0, 1.0, 0.0]
        };
        a[0] * self.normal[0] + a[1] * self.normal[1] + a[2] * self.normal[2]
    }
}

/// A whole car.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleInput {
    /// Name shown in summaries.
    pub name: String,
    /// Length over couplers, m.
    pub length_m: f64,
    /// Name of the body that carries the passengers.
    pub car_body: String,
    /// Passenger masses of the load cases.
    pub passengers: Passengers,
    /// The bodies, in DOF order.
    pub bodies: Vec<BodyInput>,
    /// Suspension connections between bodies.
    pub connections: Vec<ConnectionInput>,
    /// Tyres between bodies and the track.
    pub tyres: Vec<TyreInput>,
}
