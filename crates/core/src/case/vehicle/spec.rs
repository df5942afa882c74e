//! The serde types of a vehicle: bodies, connections, tyres (with their
//! mirror and repeat helpers), passenger masses.

use crate::vehicle::{DofName, TyreKind};
use serde::Deserialize;
use std::collections::BTreeMap;

/// Passenger masses of the standard and overload cases of seed 003 §3.3, kg.
pub const SEED003_STANDARD_PASSENGERS_KG: f64 = 7550.0;
/// Overload passenger mass of seed 003 §3.3, kg.
pub const SEED003_OVERLOAD_PASSENGERS_KG: f64 = 10550.0;

/// One car: bodies, suspension elements, tyres.
#[derive(Debug, Clone, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct VehicleSpec {
    /// Name shown in summaries.
    pub name: String,
    /// Length over couplers, m: the distance between the centres of two
    /// coupled cars is `length_m + train.car_gap_m`.
    pub length_m: f64,
    /// The body that carries the passengers and whose accelerations are the
    /// comfort outputs (default `"body"`).
    #[serde(default = "default_car_body")]
    pub car_body: String,
    /// Passenger masses of the load cases (default seed 003: 7550 and
    /// 10550 kg).
    #[serde(default)]
    pub passengers: PassengersSpec,
    /// Rigid bodies by name. DOFs are numbered body by body in name order.
    pub bodies: BTreeMap<String, BodySpec>,
    /// Suspension elements between two bodies (default none).
    #[serde(default)]
    pub connections: Vec<ConnectionSpec>,
    /// Tyres between a body (a bogie) and the track beam (default none).
    #[serde(default)]
    pub tyres: Vec<TyreSpec>,
}

fn default_car_body() -> String {
    "body".to_string()
}

/// Added passenger masses of the load cases, kg.
#[derive(Debug, Clone, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PassengersSpec {
    /// Standard load (default 7550 kg, seed 003 §3.3).
    #[serde(default = "default_standard")]
    pub standard_kg: f64,
    /// Overload (default 10550 kg, seed 003 §3.3).
    #[serde(default = "default_overload")]
    pub overload_kg: f64,
}

fn default_standard() -> f64 {
    SEED003_STANDARD_PASSENGERS_KG
}
fn default_overload() -> f64 {
    SEED003_OVERLOAD_PASSENGERS_KG
}

impl Default for PassengersSpec {
    fn default() -> Self {
        Self {
            standard_kg: default_standard(),
            overload_kg: default_overload(),
        }
    }
}

/// A rigid body (car body or bogie frame).
#[derive(Debug, Clone, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Principal moments of inertia about the centre of gravity, with the
    /// principal axes along the car axes, kg·m².
    pub inertia_kg_m2: InertiaSpec,
    /// Centre of gravity in the car frame, m.
    pub cg_m: [f64; 3],
    /// Degrees of freedom of the body, any subset of
    /// `x, y, z, roll, pitch, yaw` (rotations about x, y, z). A body
    /// without DOFs moves with the car frame.
    pub dofs: Vec<DofName>,
}

/// Moments of inertia about the centre of gravity, kg·m².
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct InertiaSpec {
    /// About x (roll).
    pub roll: f64,
    /// About y (pitch).
    pub pitch: f64,
    /// About z (yaw).
    pub yaw: f64,
}

crate::tagged_enum! {
    /// A suspension element between two bodies, chosen by `kind`.
    pub enum ConnectionSpec (tag = "kind") {
        /// Air spring: springs and dampers along x, y and z at one point.
        AirSpring(BushingSpec) = "air_spring",
        /// Traction link (rubber pile, centre pin): springs and dampers
        /// along x, y and z at one point.
        TractionLink(BushingSpec) = "traction_link",
        /// Damper (and optional spring) along the line between two points,
        /// e.g. a lateral damper.
        Damper(AxialSpec) = "damper",
    }
}

/// An element acting along the car axes at one attachment point shared by
/// both bodies (air spring, traction link).
#[derive(Debug, Clone, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BushingSpec {
    /// Name (default `<kind>_<index>`); a mirrored pair gets `_left` and
    /// `_right`.
    #[serde(default)]
    pub name: Option<String>,
    /// The two bodies it connects.
    pub bodies: [String; 2],
    /// Attachment point in the car frame, m.
    pub point_m: [f64; 3],
    /// Also place a copy at −y (default false).
    #[serde(default)]
    pub mirror_y: bool,
    /// Stiffness along x, y, z, N/m (default 0 each).
    #[serde(default)]
    pub stiffness_n_per_m: AxesSpec,
    /// Damping along x, y, z, N·s/m (default 0 each).
    #[serde(default)]
    pub damping_n_s_per_m: AxesSpec,
}

/// Per-axis values (default 0 each).
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AxesSpec {
    /// Along x (longitudinal).
    #[serde(default)]
    pub x: f64,
    /// Along y (lateral).
    #[serde(default)]
    pub y: f64,
    /// Along z (vertical).
    #[serde(default)]
    pub z: f64,
}

impl AxesSpec {
    /// The values as `[x, y, z]`.
    pub fn to_array(self) -> [f64; 3] {
        [self.x, self.y, self.z]
    }
}

/// An element acting along the line between two attachment points.
#[derive(Debug, Clone, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AxialSpec {
    /// Name (default `<kind>_<index>`); a mirrored pair gets `_left` and
    /// `_right`.
    #[serde(default)]
    pub name: Option<String>,
    /// The two bodies it connects, in the order of the points.
    pub bodies: [String; 2],
    /// Attachment point on the first body, car frame, m.
    pub point_a_m: [f64; 3],
    /// Attachment point on the second body, car frame, m.
    pub point_b_m: [f64; 3],
    /// Also place a copy mirrored to −y (default false).
    #[serde(default)]
    pub mirror_y: bool,
    /// Stiffness along the line, N/m (default 0).
    #[serde(default)]
    pub stiffness_n_per_m: f64,
    /// Damping along the line, N·s/m (default 0).
    #[serde(default)]
    pub damping_n_s_per_m: f64,
}

/// A tyre (or a family of tyres, with the mirror and repeat helpers).
#[derive(Debug, Clone, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TyreSpec {
    /// Name (default `<kind>_<index>`); copies get `_1`, `_2`, … for the
    /// x offsets and `_left`/`_right` for a mirrored pair.
    #[serde(default)]
    pub name: Option<String>,
    /// `running`, `guide` or `stabilizing`.
    pub kind: TyreKind,
    /// The body the tyre is mounted on (a bogie).
    pub body: String,
    /// Contact point in the car frame, m (on the running surface, z = 0, for
    /// running tyres; on a side face for guide and stabilizing tyres).
    pub contact_m: [f64; 3],
    /// Unit normal from the beam surface towards the tyre (default: +z for
    /// running tyres, ±y on the side of the contact point for the others).
    #[serde(default)]
    pub normal: Option<[f64; 3]>,
    /// Track path whose profile the tyre runs over (default from the kind
    /// and the side of the contact point: `running_left`, `guide_right`, …).
    #[serde(default)]
    pub path: Option<String>,
    /// Copies at `contact_m[0] + offset` for each offset, m (default `[0]`).
    #[serde(default = "default_offsets")]
    pub x_offsets_m: Vec<f64>,
    /// Also place a mirrored copy at −y (default false).
    #[serde(default)]
    pub mirror_y: bool,
    /// Radial stiffness, N/m.
    pub stiffness_n_per_m: f64,
    /// Radial damping, N·s/m (default 0).
    #[serde(default)]
    pub damping_n_s_per_m: f64,
    /// Force the tyre exerts in the reference state (x = 0, smooth track),
    /// N (default 0). Seed 004 §4: guide and stabilizing tyres are
    /// pre-compressed with 5000 N.
    #[serde(default)]
    pub preload_n: f64,
}

fn default_offsets() -> Vec<f64> {
    vec![0.0]
}
