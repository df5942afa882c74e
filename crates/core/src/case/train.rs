//! `[train]`: identical cars of `[vehicle]`, their number, spacing,
//! passenger load and speed.

use super::bounds::{MAX_SPEED_KMH, MAX_STRUCTURE_M, MAX_TRACK_COORDINATE_M};
use super::deser::join_path;
use super::{CaseError, Validator};
use crate::vehicle::PassengerLoad;
use serde::Deserialize;

/// Passenger load case of the cars of a train.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum PassengerLoadSpec {
    /// No passengers.
    Empty,
    /// `vehicle.passengers.standard_kg` (default 7550 kg).
    #[default]
    Standard,
    /// `vehicle.passengers.overload_kg` (default 10550 kg).
    Overload,
    /// `train.passenger_mass_kg`.
    Custom,
}

impl PassengerLoadSpec {
    /// The name as written in files.
    pub fn name(self) -> &'static str {
        match self {
            PassengerLoadSpec::Empty => "empty",
            PassengerLoadSpec::Standard => "standard",
            PassengerLoadSpec::Overload => "overload",
            PassengerLoadSpec::Custom => "custom",
        }
    }
}

/// The train: identical cars of `[vehicle]`, uncoupled, at constant speed.
#[derive(Debug, Clone, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(transform = crate::case::json_schema::add_vehicle_file)]
pub struct TrainSpec {
    /// Number of cars (default 1).
    #[serde(default = "default_cars")]
    pub cars: u32,
    /// Running speed, km/h.
    pub speed_kmh: f64,
    /// `empty`, `standard`, `overload` or `custom` (default `standard`).
    #[serde(default)]
    pub passenger_load: PassengerLoadSpec,
    /// Added passenger mass per car with `passenger_load = "custom"`, kg.
    #[serde(default)]
    pub passenger_mass_kg: Option<f64>,
    /// Gap between the coupler faces of two cars, m (default 0: the cars'
    /// `length_m` is over couplers).
    #[serde(default)]
    pub car_gap_m: f64,
    /// Track beam the train runs on (default 0, the left beam).
    #[serde(default)]
    pub track_beam: usize,
    /// Speed varying along the run (acceleration or braking); replaces
    /// `speed_kmh`, which then only labels the case.
    #[serde(default)]
    pub speed_profile: Option<SpeedProfileSpec>,
}

/// A speed table against the position of the train front (`x_m`, x = 0 at
/// the start of the first span) or against time (`t_s`); piecewise linear,
/// constant beyond its ends.
#[derive(Debug, Clone, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SpeedProfileSpec {
    /// Positions of the train front, m (ascending).
    pub x_m: Option<Vec<f64>>,
    /// Times, s (ascending, from the start of the run).
    pub t_s: Option<Vec<f64>>,
    /// Speeds, km/h (≥ 0).
    pub speed_kmh: Vec<f64>,
}

impl SpeedProfileSpec {
    /// Checks below `path`.
    pub fn validate(&self, v: &Validator<'_>, path: &str) -> Result<(), CaseError> {
        let (key, xs) = match (&self.x_m, &self.t_s) {
            (Some(x), None) => ("x_m", x),
            (None, Some(t)) => ("t_s", t),
            _ => {
                return Err(v.error(
                    path,
                    "{…}",
                    "give exactly one of `x_m` (speed against position) or `t_s` (against time)",
                ));
            }
        };
        v.check(
            xs.len() >= 2 && xs.len() == self.speed_kmh.len(),
            &format!("{path}.speed_kmh"),
            format!("{} values", self.speed_kmh.len()),
            format!(
                "needs at least two values, one per entry of `{key}` ({})",
                xs.len()
            ),
        )?;
        if key == "x_m" {
            for (i, x) in xs.iter().enumerate() {
                v.magnitude_at_most(
                    &format!("{path}.x_m[{i}]"),
                    *x,
                    MAX_TRACK_COORDINATE_M,
                    "a track position in metres",
                )?;
            }
        }
        for (i, w) in xs.windows(2).enumerate() {
            v.check(
                w[0].is_finite() && w[1].is_finite() && w[1] > w[0],
                &format!("{path}.{key}[{}]", i + 1),
                w[1],
                "must be finite and strictly ascending",
            )?;
        }
        for (i, s) in self.speed_kmh.iter().enumerate() {
            v.in_range(
                &format!("{path}.speed_kmh[{i}]"),
                *s,
                0.0,
                MAX_SPEED_KMH,
                "a speed in km/h",
            )?;
        }
        Ok(())
    }
}

fn default_cars() -> u32 {
    1
}

pub use super::bounds::MAX_CARS;

impl TrainSpec {
    /// Semantic checks below `path`.
    pub fn validate(&self, v: &Validator<'_>, path: &str) -> Result<(), CaseError> {
        let at = |k: &str| join_path(path, k);
        v.check(
            (1..=MAX_CARS).contains(&self.cars),
            &at("cars"),
            self.cars,
            format!("must be a number of cars from 1 to {MAX_CARS}"),
        )?;
        v.positive_at_most(
            &at("speed_kmh"),
            self.speed_kmh,
            MAX_SPEED_KMH,
            "a speed in km/h",
        )?;
        v.non_negative_at_most(
            &at("car_gap_m"),
            self.car_gap_m,
            MAX_STRUCTURE_M,
            "a length in metres",
        )?;
        if let Some(p) = &self.speed_profile {
            p.validate(v, &at("speed_profile"))?;
        }
        match (self.passenger_load, self.passenger_mass_kg) {
            (PassengerLoadSpec::Custom, None) => Err(v.error(
                &at("passenger_mass_kg"),
                "(missing)",
                "passenger_load = \"custom\" needs passenger_mass_kg, the added mass per car in kg",
            )),
            (PassengerLoadSpec::Custom, Some(m)) => {
                v.non_negative(&at("passenger_mass_kg"), m, "a mass in kg")
            }
            (other, Some(m)) => Err(v.error(
                &at("passenger_mass_kg"),
                m,
                format!(
                    "is only read with passenger_load = \"custom\" (here \"{}\")",
                    other.name()
                ),
            )),
            (_, None) => Ok(()),
        }
    }

    /// Speed in m/s.
    pub fn speed_m_per_s(&self) -> f64 {
        self.speed_kmh / 3.6
    }

    /// The passenger load of every car.
    pub fn passenger_load(&self) -> PassengerLoad {
        match self.passenger_load {
            PassengerLoadSpec::Empty => PassengerLoad::Empty,
            PassengerLoadSpec::Standard => PassengerLoad::Standard,
            PassengerLoadSpec::Overload => PassengerLoad::Overload,
            PassengerLoadSpec::Custom => {
                PassengerLoad::Custom(self.passenger_mass_kg.unwrap_or(0.0))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::{Case, build};

    fn case(train: &str) -> Result<Case, CaseError> {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../cases");
        Case::from_toml_str(
            &format!(
                "{}\n[train]\n{train}",
                crate::case::bridge::MINIMAL_BRIDGE_TOML
            ),
            "c.toml",
            dir,
        )
    }

    #[test]
    fn case_train_with_vehicle_file_builds_spaced_loaded_cars() {
        let c = case(
            "vehicle_file = \"vehicles/seed003_single_axle_13dof.toml\"\ncars = 3\n\
             speed_kmh = 72\ncar_gap_m = 0.5\npassenger_load = \"custom\"\npassenger_mass_kg = 5000\n",
        )
        .unwrap();
        let s = c.spec();
        let t = build::train(s.train.as_ref().unwrap(), s.vehicle.as_ref(), c.label()).unwrap();
        assert_eq!(t.cars.len(), 3);
        assert_eq!(t.speed_m_per_s, 20.0);
        let offsets: Vec<f64> = t.cars.iter().map(|c| c.offset_m).collect();
        assert_eq!(offsets, [7.4, 7.4 + 15.3, 7.4 + 30.6]);
        assert!((t.length_m() - (3.0 * 14.8 + 1.0)).abs() < 1e-12);
        let car = &t.cars[0].model;
        assert_eq!(car.passenger_mass_kg, 5000.0);
        assert_eq!(t.mass_kg(), 3.0 * (26620.0 + 5000.0));
        // Inertia scaled with the mass (same radii of gyration).
        let body = &car.bodies[car.car_body];
        assert!((body.inertia_kg_m2[0] - 19970.0 * 19220.0 / 14220.0).abs() < 1e-9);
        assert_eq!(t.n_dofs(), 39);
        assert_eq!(t.n_tyres(), 48);
    }

    #[test]
    fn bad_train_inputs_are_reported_against_the_case() {
        let e = case("speed_kmh = 60\n").map(|c| {
            let s = c.spec().clone();
            build::train(s.train.as_ref().unwrap(), s.vehicle.as_ref(), c.label())
        });
        let e = e.unwrap().unwrap_err();
        assert!(e.is_input_error(), "{e}");
        assert!(e.to_string().contains("train.vehicle_file"), "{e}");
        let e = case("vehicle_file = \"vehicles/seed003_single_axle_13dof.toml\"\nspeed_kmh = 60\npassenger_load = \"full\"\n")
            .unwrap_err();
        assert_eq!(e.path(), Some("train.passenger_load"), "{e}");
        let e = case("vehicle_file = \"vehicles/seed003_single_axle_13dof.toml\"\nspeed_kmh = 60\ncars = 0\n")
            .unwrap_err();
        assert_eq!(e.path(), Some("train.cars"), "{e}");
        // A bad key inside the included vehicle names the vehicle path.
        let e = case("vehicle_file = \"vehicles/seed003_single_axle_13dof.toml\"\nspeed_kmh = 60\n[vehicle.bodies.body]\nmass_kg = 0.0\n")
            .unwrap_err();
        assert_eq!(e.path(), Some("vehicle.bodies.body.mass_kg"), "{e}");
    }

    #[test]
    fn train_checks() {
        let v = Validator::new("c.toml");
        let t: TrainSpec = toml::from_str("speed_kmh = 60\ncars = 3").unwrap();
        assert_eq!(t.passenger_load, PassengerLoadSpec::Standard);
        t.validate(&v, "train").unwrap();
        let t: TrainSpec = toml::from_str("speed_kmh = 60\npassenger_load = \"custom\"").unwrap();
        let e = t.validate(&v, "train").unwrap_err();
        assert_eq!(e.path(), Some("train.passenger_mass_kg"));
        let t: TrainSpec = toml::from_str("speed_kmh = -1").unwrap();
        assert_eq!(
            t.validate(&v, "train").unwrap_err().path(),
            Some("train.speed_kmh")
        );
        let t: TrainSpec = toml::from_str("speed_kmh = 1\ncars = 0").unwrap();
        assert_eq!(
            t.validate(&v, "train").unwrap_err().path(),
            Some("train.cars")
        );
    }
}
