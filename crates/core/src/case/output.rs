//! `[output]`: observation points and recording rate.

use super::{CaseError, Validator};
use serde::Deserialize;

/// One observation point on a track beam: either a global `x_m`, or a
/// `span` index with a `fraction` of its length.
#[derive(Debug, Clone, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PointSpec {
    /// Track beam index (0 = left beam, 1 = right beam).
    #[serde(default)]
    pub beam: usize,
    /// Position along the track, m (x = 0 at the start of the first span).
    pub x_m: Option<f64>,
    /// Span index (with `fraction`).
    pub span: Option<usize>,
    /// Fraction of the span length from its start, 0–1 (with `span`).
    pub fraction: Option<f64>,
    /// Name used in outputs (default derived from the position).
    pub name: Option<String>,
}

/// Over which part of the record the car indices (Sperling, ISO 2631,
/// ΔP/P, tyre forces and lift-off, body-acceleration maxima) are judged.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum CarWindowKind {
    /// While the car is on the bridge: from its front-most tyre reaching the
    /// first span to its rear-most tyre leaving the last (default).
    #[default]
    Bridge,
    /// The whole record: approach, bridge and tail.
    Record,
}

impl CarWindowKind {
    /// The name used in case files and `summary.json`.
    pub fn name(self) -> &'static str {
        match self {
            CarWindowKind::Bridge => "bridge",
            CarWindowKind::Record => "record",
        }
    }
}

fn default_true() -> bool {
    true
}
fn one() -> u32 {
    1
}

/// Output settings.
#[derive(Debug, Clone, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Include the default points: every span's ends, quarter points and
    /// mid-span on each beam (default true).
    #[serde(default = "default_true")]
    pub default_points: bool,
    /// Extra observation points.
    #[serde(default)]
    pub points: Vec<PointSpec>,
    /// Record every n-th step in the time histories (default 1). Indices are
    /// computed from the recorded histories.
    #[serde(default = "one")]
    pub decimate: u32,
    /// Window of the car indices: `"bridge"` (default) or `"record"`.
    #[serde(default)]
    pub car_window: CarWindowKind,
}

impl Default for OutputSpec {
    fn default() -> Self {
        OutputSpec {
            default_points: true,
            points: Vec::new(),
            decimate: 1,
            car_window: CarWindowKind::Bridge,
        }
    }
}

impl OutputSpec {
    /// Checks below `path`.
    pub fn validate(&self, v: &Validator<'_>, path: &str) -> Result<(), CaseError> {
        for (i, p) in self.points.iter().enumerate() {
            let pp = format!("{path}.points[{i}]");
            match (p.x_m, p.span, p.fraction) {
                (Some(x), None, None) => v.magnitude_at_most(
                    &format!("{pp}.x_m"),
                    x,
                    super::bounds::MAX_TRACK_COORDINATE_M,
                    "a track position in metres",
                )?,
                (None, Some(_), Some(f)) => v.in_range(
                    &format!("{pp}.fraction"),
                    f,
                    0.0,
                    1.0,
                    "a fraction of the span",
                )?,
                _ => {
                    return Err(v.error(
                        &pp,
                        "{…}",
                        "give either `x_m`, or `span` together with `fraction`",
                    ));
                }
            }
        }
        v.check(
            self.decimate >= 1,
            &format!("{path}.decimate"),
            self.decimate,
            "must be at least 1",
        )?;
        Ok(())
    }
}
