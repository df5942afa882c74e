//! A vehicle (one car) as written in a file.
//!
//! A vehicle is written as rigid **bodies**, **connections** between bodies
//! (air springs, traction links, dampers) and **tyres** between a body and
//! the track, all in the *car frame*: origin at the car centre on the
//! running surface (top of the track beam), x forward, y left, z up. The
//! same table is read from a standalone vehicle file (`monorail-vbi check
//! VEHICLE.toml`) and as `[vehicle]` inside a case (where the loader inlines
//! `train.vehicle_file`).
//!
//! The serde types are in [`spec`], the checks in `validate`, and the
//! translation into the [`VehicleInput`](crate::vehicle::VehicleInput) that
//! [`crate::vehicle::VehicleModel`] assembles in `resolve`.
//! `docs/case-format.md` documents every key.

mod resolve;
pub(crate) mod select;
pub mod spec;
#[cfg(test)]
mod tests;
mod validate;

pub use crate::vehicle::{DofName, TyreKind};
pub use spec::{
    AxesSpec, AxialSpec, BodySpec, BushingSpec, ConnectionSpec, InertiaSpec, PassengersSpec,
    SEED003_OVERLOAD_PASSENGERS_KG, SEED003_STANDARD_PASSENGERS_KG, TyreSpec, VehicleSpec,
};

use crate::case::{CaseError, Validator};
use std::path::Path;

impl VehicleSpec {
    /// Reads and validates a standalone vehicle file; errors name the file
    /// and the key path inside it.
    pub fn from_file(path: impl AsRef<Path>) -> Result<VehicleSpec, CaseError> {
        let path = path.as_ref();
        let label = path.display().to_string();
        let tree = crate::case::read_toml_file(path, &label)?;
        Self::from_table(tree, &label)
    }

    /// Parses and validates a vehicle given as TOML text.
    pub fn from_toml_str(text: &str, label: &str) -> Result<VehicleSpec, CaseError> {
        let tree = crate::case::load::parse_toml(text, label)?;
        Self::from_table(tree, label)
    }

    /// Deserializes and validates a vehicle table (the file's root).
    pub fn from_table(tree: toml::Table, label: &str) -> Result<VehicleSpec, CaseError> {
        let spec: VehicleSpec =
            crate::case::deser::from_value(toml::Value::Table(tree), label, "")?;
        spec.validate(&Validator::new(label), "")?;
        Ok(spec)
    }
}
