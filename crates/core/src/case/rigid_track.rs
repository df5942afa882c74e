//! `[rigid_track]`: the train on a rigid track over its irregularity
//! profile, without a bridge — for studies of the car alone (seed 004).
//! It replaces `[bridge]`; the car indices are judged over the time each
//! car is on the track section from x = 0 to `length_m` (the same window
//! as on a bridge, `output.car_window`).

use super::{CaseError, Validator};
use serde::Deserialize;

/// A rigid, straight track section.
#[derive(Debug, Clone, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RigidTrackSpec {
    /// Length of the judged section, m (x = 0 … `length_m`); the run starts
    /// `solver.approach_m` before it and ends `solver.tail_s` after the
    /// last tyre has passed its end, on the same rigid track.
    pub length_m: f64,
    /// A plan curve of the track (`[rigid_track.curve]`, the keys of
    /// `[bridge.curve]`, stations from x = 0; absent = straight): the cars
    /// carry its centrifugal and cant loads.
    #[serde(default)]
    pub curve: Option<super::bridge::spec::CurveSpec>,
}

impl RigidTrackSpec {
    /// Range checks below `path`.
    pub fn validate(&self, v: &Validator<'_>, path: &str) -> Result<(), CaseError> {
        v.positive_at_most(
            &format!("{path}.length_m"),
            self.length_m,
            super::bounds::MAX_TRACK_LENGTH_M,
            "a length in metres",
        )?;
        if let Some(c) = &self.curve {
            super::bridge::validate_curve(v, c, &format!("{path}.curve"), self.length_m, None)?;
        }
        Ok(())
    }

    /// The alignment of `[rigid_track.curve]` (validated before), `None`
    /// without one.
    pub fn alignment(
        &self,
        v: &Validator<'_>,
    ) -> Result<Option<crate::alignment::Alignment>, CaseError> {
        self.curve
            .as_ref()
            .map(|c| super::bridge::curve_alignment(c, self.length_m, v, "rigid_track.curve"))
            .transpose()
    }
}
