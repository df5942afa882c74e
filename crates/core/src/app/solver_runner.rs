//! The sweep's case runner of the real solver: one case end to end
//! ([`run_case`](crate::app::job::run_case)) turned into a flat results row.

use super::job::run_case_shared;
use super::run_log::{LogLevel, RunLogOptions};
use crate::case::Case;
use crate::indices::IndexKind;
use crate::indices::limits::IndexValue;
use crate::indices::report::failing;
use crate::simulate::record::Histories;
use crate::simulate::shared::SharedWork;
use crate::simulate::summary::{CarSummary, Summary};
use crate::sweep::{CaseRow, CaseRunner, McapLevel, McapRequest, RowValue};
use std::sync::Arc;

/// Runs each case with the coupled solver. Its cases share the work that
/// depends only on part of their input (bridge and modes, static
/// reference, profiles: [`SharedWork`]); clones share it too.
#[derive(Debug, Clone, Default)]
pub struct SolverRunner {
    /// Rate of the MCAP time histories with `--mcap full`, Hz (default 200).
    pub mcap_history_rate_hz: Option<f64>,
    /// The parts built once and reused by later cases.
    pub shared: Arc<SharedWork>,
}

/// Headline bridge columns: the worst index of the kind over every span.
const BRIDGE_HEADLINE: [(&str, IndexKind); 5] = [
    (
        "deflection_vertical_max_m",
        IndexKind::BridgeVerticalDeflection,
    ),
    (
        "deflection_lateral_max_m",
        IndexKind::BridgeLateralDeflection,
    ),
    (
        "deck_acc_vertical_max_mps2",
        IndexKind::BridgeVerticalAcceleration,
    ),
    (
        "deck_acc_lateral_max_mps2",
        IndexKind::BridgeLateralAcceleration,
    ),
    ("impact_coefficient_max", IndexKind::ImpactCoefficient),
];

/// A car's value for a headline column.
type CarValue = fn(&CarSummary) -> Option<f64>;

/// Headline car columns: the worst value over the cars.
const CAR_HEADLINE: [(&str, CarValue); 5] = [
    ("body_acc_vertical_max_mps2", |c| {
        c.body_acc_vertical_max_abs_mps2
    }),
    ("body_acc_lateral_max_mps2", |c| {
        c.body_acc_lateral_max_abs_mps2
    }),
    ("sperling_vertical_max", |c| c.sperling_vertical),
    ("sperling_lateral_max", |c| c.sperling_lateral),
    ("wheel_load_reduction_max", |c| c.wheel_load_reduction_max),
];

/// Whether every judged index passes (the last headline column).
const ALL_PASS: &str = "all_pass";

/// The results columns of the failing indices, space-separated (after the
/// count `failing_indices`).
pub const FAILING_NAMES: &str = "failing_index_names";

/// The headline columns, in order.
fn headline() -> impl Iterator<Item = &'static str> {
    BRIDGE_HEADLINE
        .iter()
        .map(|(n, _)| *n)
        .chain(CAR_HEADLINE.iter().map(|(n, _)| *n))
        .chain([ALL_PASS])
}

/// Per-span columns, `beam<b>.span<s>.<field>` (one per index of the span).
const SPAN_FIELDS: [&str; 8] = [
    "deflection_vertical_m",
    "deflection_lateral_m",
    "deck_acc_vertical_mps2",
    "deck_acc_lateral_mps2",
    "torsion_rad",
    "end_rotation_start_rad",
    "end_rotation_end_rad",
    "impact_coefficient",
];

/// Per-car columns, `car<k>.<field>` (one per index of the car, and the
/// lift-off flag).
const CAR_FIELDS: [&str; 9] = [
    "body_acc_vertical_mps2",
    "body_acc_lateral_mps2",
    "sperling_vertical",
    "sperling_lateral",
    "iso2631_vertical_mps2",
    "iso2631_lateral_mps2",
    "iso2631_total_mps2",
    "wheel_load_reduction",
    "lift_off",
];

/// Per-car columns of a run on a curved alignment, `car<k>.<field>` (the
/// curve indices, [`IndexKind::CURVE`] in order).
const CURVE_CAR_FIELDS: [&str; 4] = [
    "unbalanced_lateral_acceleration_mps2",
    "guide_tyre_force_quasi_static_n",
    "guide_tyre_force_dynamic_n",
    "overturning_coefficient",
];

/// Whether the case's track follows a plan curve (`[bridge.curve]` or
/// `[rigid_track.curve]`): its runs write the curve indices.
pub fn is_curved(case: &Case) -> bool {
    let spec = case.spec();
    spec.bridge.as_ref().is_some_and(|b| b.curve.is_some())
        || spec.rigid_track.as_ref().is_some_and(|t| t.curve.is_some())
}

fn shape(case: &Case) -> (usize, usize, usize) {
    let spec = case.spec();
    let (beams, spans) = spec
        .bridge
        .as_ref()
        .map_or((0, 0), |b| (b.track_beams, b.spans_m.len()));
    let cars = spec.train.as_ref().map(|t| t.cars as usize).unwrap_or(0);
    (beams, spans, cars)
}

fn num(v: Option<f64>) -> RowValue {
    match v {
        Some(x) if x.is_finite() => RowValue::Number(x),
        _ => RowValue::Missing,
    }
}

/// The results column of the index `kind` named `name` in `summary.json`
/// (`beam0.span1` → `beam0.span1.deflection_vertical_m`, `car2.centre.lateral`
/// → `car2.iso2631_lateral_mps2`, ...), `None` for a name this table does not
/// know.
pub fn index_column(kind: IndexKind, name: &str) -> Option<String> {
    use IndexKind as K;
    let car = || name.strip_suffix(".centre");
    let column = match kind {
        K::BridgeVerticalDeflection => format!("{name}.deflection_vertical_m"),
        K::BridgeLateralDeflection => format!("{name}.deflection_lateral_m"),
        K::BridgeVerticalAcceleration => format!("{name}.deck_acc_vertical_mps2"),
        K::BridgeLateralAcceleration => format!("{name}.deck_acc_lateral_mps2"),
        K::MidspanTorsionAngle => format!("{}.torsion_rad", name.strip_suffix(".midspan")?),
        K::ImpactCoefficient => format!("{}.impact_coefficient", name.strip_suffix(".midspan")?),
        K::BeamEndRotation => {
            let (span, end) = name.rsplit_once('.')?;
            if end != "start" && end != "end" {
                return None;
            }
            format!("{span}.end_rotation_{end}_rad")
        }
        K::WheelLoadReductionRate => format!("{name}.wheel_load_reduction"),
        K::BodyVerticalAcceleration => format!("{}.body_acc_vertical_mps2", car()?),
        K::BodyLateralAcceleration => format!("{}.body_acc_lateral_mps2", car()?),
        K::SperlingVertical => format!("{}.sperling_vertical", car()?),
        K::SperlingLateral => format!("{}.sperling_lateral", car()?),
        K::Iso2631WeightedRms => {
            let (point, dir) = name.rsplit_once('.')?;
            format!("{}.iso2631_{dir}_mps2", point.strip_suffix(".centre")?)
        }
        K::Iso2631TotalValue => format!("{}.iso2631_total_mps2", car()?),
        K::UnbalancedLateralAcceleration => format!("{name}.{}", CURVE_CAR_FIELDS[0]),
        K::GuideTyreForceQuasiStatic => format!("{name}.{}", CURVE_CAR_FIELDS[1]),
        K::GuideTyreForceDynamic => format!("{name}.{}", CURVE_CAR_FIELDS[2]),
        K::OverturningCoefficient => format!("{name}.{}", CURVE_CAR_FIELDS[3]),
    };
    Some(column)
}

/// The flat row of a summary: the headline columns, then every index of
/// `summary.json` under its [`index_column`] name, the lift-off flags and the
/// step count.
pub fn summary_row(s: &Summary) -> CaseRow {
    let mut row = CaseRow::new();
    for (name, kind) in BRIDGE_HEADLINE {
        let worst = s
            .indices
            .iter()
            .filter(|i| i.kind == kind)
            .map(|i| i.value)
            .reduce(f64::max);
        row.push(name, num(worst));
    }
    for (name, value) in CAR_HEADLINE {
        row.push(name, num(s.cars.iter().filter_map(value).reduce(f64::max)));
    }
    let all_pass = s.indices.iter().all(|i| i.pass != Some(false));
    row.push(ALL_PASS, RowValue::Bool(all_pass));
    let fails: Vec<&IndexValue> = failing(&s.indices).collect();
    row.push("failing_indices", RowValue::Integer(fails.len() as i64));
    // The failing indices by their results column, space-separated.
    let names: Vec<String> = fails
        .iter()
        .map(|i| index_column(i.kind, &i.name).unwrap_or_else(|| i.name.clone()))
        .collect();
    row.push(FAILING_NAMES, RowValue::Text(names.join(" ")));
    for i in &s.indices {
        if let Some(c) = index_column(i.kind, &i.name) {
            row.push(c, num(Some(i.value)));
        }
    }
    for c in &s.cars {
        row.push(
            format!("{}.lift_off", c.car),
            c.lift_off.map(RowValue::Bool).unwrap_or(RowValue::Missing),
        );
    }
    row.push("n_steps", RowValue::Integer(s.n_steps as i64));
    row.push("dt_s", RowValue::Number(s.dt_s));
    row
}

impl CaseRunner for SolverRunner {
    fn columns(&self, case: &Case) -> Vec<String> {
        let (beams, spans, cars) = shape(case);
        let mut c: Vec<String> = headline().map(String::from).collect();
        c.push("failing_indices".into());
        c.push(FAILING_NAMES.into());
        for b in 0..beams {
            for s in 0..spans {
                c.extend(SPAN_FIELDS.iter().map(|f| format!("beam{b}.span{s}.{f}")));
            }
        }
        let curved = is_curved(case);
        for k in 0..cars {
            c.extend(CAR_FIELDS.iter().map(|f| format!("car{k}.{f}")));
            if curved {
                c.extend(CURVE_CAR_FIELDS.iter().map(|f| format!("car{k}.{f}")));
            }
        }
        c.push("n_steps".into());
        c.push("dt_s".into());
        c
    }

    fn headline_columns(&self, _case: &Case) -> Vec<String> {
        headline().map(String::from).collect()
    }

    fn run(&self, case: &Case, mcap: Option<&McapRequest>) -> Result<CaseRow, crate::Error> {
        let opts = mcap.map(|m| {
            (
                m.path.as_path(),
                RunLogOptions {
                    level: match m.level {
                        McapLevel::Summary => LogLevel::Summary,
                        McapLevel::Full => LogLevel::Full,
                    },
                    history_rate_hz: self.mcap_history_rate_hz.unwrap_or(200.0),
                    ..RunLogOptions::default()
                },
            )
        });
        // A sweep row is the summary: no history beyond what it reads.
        let out = run_case_shared(case, opts, Some(&self.shared), Histories::ForIndices)?;
        let mut row = summary_row(&out.summary);
        row.warnings = out.summary.warnings.clone();
        Ok(row)
    }
}
