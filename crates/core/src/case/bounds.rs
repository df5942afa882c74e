//! Physical bounds of the case format, in one place: values beyond them
//! describe no monorail, and would only make a run meaningless (a train
//! that crosses the bridge in one step) or unbounded in time and memory.
//! `docs/case-format.md` ("Bounds") states each one and why.
//!
//! The checks are [`Validator`] methods used by the tables' `validate`; a
//! bound that needs the resolved time step (the contact travel per step)
//! is checked by `simulate::prepare` with [`MAX_STEP_TRAVEL_ELEMENTS`].

use super::{CaseError, Validator};

/// Most cars in a train: twice the longest monorail trains (8 cars). The
/// record grows with the cars (100 cars wrote 1 GB of MCAP in 2 min).
pub const MAX_CARS: u32 = 16;

pub use super::irregularity::MAX_N_FREQUENCIES;

/// Highest running speed, km/h. Straddle monorails run at up to about
/// 100 km/h, the wheel-on-rail record is 574.8 km/h, maglev 603 km/h;
/// 1000 km/h still admits the speed parameter α = 1 of the moving-force
/// benchmark (2 f₁ L = 860 km/h on its 25 m beam, tests/coupled_cases.rs).
pub const MAX_SPEED_KMH: f64 = 1000.0;

/// Longest span, m (the longest monorail bridges, cable-stayed, have main
/// spans of about 450 m).
pub const MAX_SPAN_M: f64 = 1000.0;

/// Longest track: the spans of a bridge together, or a rigid track, m.
pub const MAX_TRACK_LENGTH_M: f64 = 10_000.0;

/// Longest distance along the track outside the bridge (`solver.approach_m`,
/// `solver.irregularity_fade_in_m`), m.
pub const MAX_DISTANCE_M: f64 = 10_000.0;

/// Largest structural dimension across the track (element length, beam
/// spacing, running-surface height, half width, gaps between cars), m.
pub const MAX_STRUCTURE_M: f64 = 100.0;

/// Tallest pier, m (the tallest bridge piers are about 250 m).
pub const MAX_PIER_HEIGHT_M: f64 = 500.0;

/// Longest car (`vehicle.length_m`), m; monorail cars are 10–16 m long.
pub const MAX_VEHICLE_LENGTH_M: f64 = 100.0;

/// Largest magnitude of a coordinate inside a car (centres of gravity,
/// connection points, tyre contacts, axle offsets), m.
pub const MAX_VEHICLE_COORDINATE_M: f64 = 100.0;

/// Largest magnitude of a track coordinate (a measured profile's `x_m`, its
/// `x_offset_m`, an observation point's `x_m`), m.
pub const MAX_TRACK_COORDINATE_M: f64 = crate::irregularity::measured::MAX_ABS_X_M;

/// Most elements a tyre contact may cross in one time step. Beyond half an
/// element the contact skips the beam's shape functions between two steps
/// and the interaction force is sampled too coarsely to mean anything
/// (a 1e6 km/h train crossed the bridge in one step).
pub const MAX_STEP_TRAVEL_ELEMENTS: f64 = 0.5;

/// Smallest plan radius of a curve, m: a guard against a radius typed in
/// km, not a design limit (straddle monorail main lines keep R ≥ 100 m, seed
/// 000 studies 100–1000 m; depot tracks go to about 50 m).
pub const MIN_CURVE_RADIUS_M: f64 = 10.0;

/// Largest cant, degrees: a guard against cant typed in mm or percent, not
/// a design limit (railway practice stays below about 7°: EN 13803 caps
/// cant at 160–180 mm on 1435 mm gauge).
pub const MAX_CANT_DEG: f64 = 15.0;

impl Validator<'_> {
    /// A finite number in `(0, max]`; the error states the range and the
    /// unit in `what` ("a length in metres").
    pub fn positive_at_most(
        &self,
        path: &str,
        v: f64,
        max: f64,
        what: &str,
    ) -> Result<(), CaseError> {
        self.check(
            v.is_finite() && v > 0.0 && v <= max,
            path,
            number(v),
            format!("must be {what} greater than 0 and at most {max}"),
        )
    }

    /// A finite number in `[0, max]`.
    pub fn non_negative_at_most(
        &self,
        path: &str,
        v: f64,
        max: f64,
        what: &str,
    ) -> Result<(), CaseError> {
        self.check(
            v.is_finite() && (0.0..=max).contains(&v),
            path,
            number(v),
            format!("must be {what} from 0 to {max}"),
        )
    }

    /// A finite number of magnitude at most `max`.
    pub fn magnitude_at_most(
        &self,
        path: &str,
        v: f64,
        max: f64,
        what: &str,
    ) -> Result<(), CaseError> {
        self.check(
            v.is_finite() && v.abs() <= max,
            path,
            number(v),
            format!("must be {what} from -{max} to {max}"),
        )
    }
}

/// `x` as written in errors: plain for everyday magnitudes, in exponent
/// form beyond them (`1e308`, not 309 digits).
pub fn number(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-4..1e15).contains(&x.abs()) {
        x.to_string()
    } else {
        format!("{x:e}")
    }
}

#[cfg(test)]
mod tests {
    use crate::case::{Case, CaseError};

    fn base() -> Case {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../cases");
        Case::from_toml_str(
            &format!(
                "{}\n[train]\nvehicle_file = \"vehicles/seed003_single_axle_13dof.toml\"\nspeed_kmh = 60\n",
                crate::case::bridge::MINIMAL_BRIDGE_TOML
            ),
            "c.toml",
            dir,
        )
        .unwrap()
    }

    fn refused(key: &str, value: &str) -> CaseError {
        let v: toml::Value =
            toml::from_str::<toml::Table>(&format!("v = {value}")).unwrap()["v"].clone();
        base()
            .with_overrides([(key, v)])
            .map(|_| ())
            .expect_err(&format!("{key} = {value} was accepted"))
    }

    #[test]
    fn values_beyond_the_physical_bounds_are_refused_naming_the_key() {
        // Each was accepted before (issues 15 and 16): the train crossed the
        // bridge in one step, or the run never started.
        for (key, value, path) in [
            ("train.speed_kmh", "1e6", "train.speed_kmh"),
            ("train.speed_kmh", "1e12", "train.speed_kmh"),
            ("train.speed_kmh", "1001.0", "train.speed_kmh"),
            ("train.cars", "100", "train.cars"),
            ("train.car_gap_m", "1e9", "train.car_gap_m"),
            ("solver.approach_m", "1e9", "solver.approach_m"),
            (
                "solver.irregularity_fade_in_m",
                "1e7",
                "solver.irregularity_fade_in_m",
            ),
            ("vehicle.length_m", "1e308", "vehicle.length_m"),
            ("bridge.spans_m", "[10000.0]", "bridge.spans_m[0]"),
            (
                "bridge.spans_m",
                "[900.0, 900.0, 900.0, 900.0, 900.0, 900.0, 900.0, 900.0, 900.0, 900.0, 900.0, 900.0]",
                "bridge.spans_m",
            ),
            ("bridge.element_length_m", "1e5", "bridge.element_length_m"),
            (
                "irregularity",
                "{ kind = \"aar\", class = 6, n_frequencies = 1000000 }",
                "irregularity.n_frequencies",
            ),
        ] {
            let e = refused(key, value);
            assert_eq!(e.path(), Some(path), "{key} = {value}: {e}");
            assert!(e.to_string().contains(": must"), "{e}");
        }
        // A huge value is written in exponent form, not 309 digits.
        let e = refused("vehicle.length_m", "1e308");
        assert!(e.to_string().contains("= 1e308:"), "{e}");
        // The bounds themselves are accepted.
        for (key, value) in [
            ("train.speed_kmh", "1000.0"),
            ("train.cars", "16"),
            ("solver.approach_m", "10000.0"),
        ] {
            let v: toml::Value =
                toml::from_str::<toml::Table>(&format!("v = {value}")).unwrap()["v"].clone();
            base().with_overrides([(key, v)]).unwrap();
        }
    }
}
