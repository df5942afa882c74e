//! `summary.json`: headline responses per observation point and car, and
//! every index judged against its limit (the contract is documented in
//! `docs/outputs.md`; field names stay stable).

use super::car_window::{CarWindow, CarWindowSummary};
use super::prepare::Prepared;
use super::record::PointRole;
use super::run::RunResult;
use super::statics::JointStep;
use crate::case::output::CarWindowKind;
use crate::case::vehicle::TyreKind;
use crate::indices::curving::CurveIndex;
use crate::indices::limits::{IndexKind, IndexValue};
use crate::indices::{self, Direction, Weighting};
use serde::Serialize;

/// Headline responses at one observation point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointSummary {
    /// Track beam index.
    pub beam: usize,
    /// Point name (e.g. `s0-mid`).
    pub point: String,
    /// Position along the track, m.
    pub x_m: f64,
    /// Span index.
    pub span: usize,
    /// max |vertical displacement|, m.
    pub disp_vertical_max_abs_m: f64,
    /// max |lateral displacement|, m.
    pub disp_lateral_max_abs_m: f64,
    /// Peak-to-peak vertical displacement ("vibration amplitude", seed 000), m.
    pub disp_vertical_peak_to_peak_m: f64,
    /// Peak-to-peak lateral displacement, m.
    pub disp_lateral_peak_to_peak_m: f64,
    /// max |vertical acceleration|, m/s².
    pub acc_vertical_max_abs_mps2: f64,
    /// max |lateral acceleration|, m/s².
    pub acc_lateral_max_abs_mps2: f64,
    /// max |vertical acceleration| after the low-pass filter, m/s².
    pub acc_vertical_filtered_max_abs_mps2: Option<f64>,
    /// max |lateral acceleration| after the low-pass filter, m/s².
    pub acc_lateral_filtered_max_abs_mps2: Option<f64>,
    /// max |torsion angle|, rad.
    pub torsion_max_abs_rad: f64,
    /// max |vertical bending rotation|, rad.
    pub rotation_max_abs_rad: f64,
    /// max |vertical displacement| of the static reference (full FE), m.
    pub static_disp_vertical_max_abs_m: f64,
    /// Impact coefficient μ = R_d,max / R_s,max of the vertical displacement,
    /// at mid-span points whose static response is significant
    /// ([`MU_STATIC_FRACTION`] of the bridge's largest); `None` elsewhere.
    pub impact_coefficient: Option<f64>,
}

/// μ is a ratio of two responses: it is taken only at points whose static
/// vertical displacement is at least this fraction of the largest static
/// displacement of the bridge. Elsewhere (the beam the train does not run
/// on, 2 % of the loaded beam's on the Chongqing viaduct) it is a ratio of
/// two tiny numbers, 1.4 where the loaded beam gives 1.02, and says nothing
/// about the dynamic amplification of the load effects (seed 003 §3.4
/// defines μ on the loaded member).
pub const MU_STATIC_FRACTION: f64 = 0.1;

/// Headline responses of one car.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CarSummary {
    /// Car name (`car0`, …).
    pub car: String,
    /// The recorded samples every value below is taken over
    /// (`output.car_window`).
    pub window: CarWindowSummary,
    /// max |vertical acceleration| at the body centre, m/s².
    pub body_acc_vertical_max_abs_mps2: Option<f64>,
    /// max |lateral acceleration| at the body centre, m/s².
    pub body_acc_lateral_max_abs_mps2: Option<f64>,
    /// Per body point (centre, above each bogie): max |vertical|, |lateral|.
    pub body_points: Vec<BodyPointSummary>,
    /// Vertical Sperling index at the body centre.
    pub sperling_vertical: Option<f64>,
    /// Lateral Sperling index at the body centre.
    pub sperling_lateral: Option<f64>,
    /// Passengers' sensation for the vertical Sperling index (seed 003
    /// Table 5).
    pub sperling_vertical_sensation: Option<String>,
    /// Passengers' sensation for the lateral Sperling index.
    pub sperling_lateral_sensation: Option<String>,
    /// ISO 2631-1 W_k-weighted r.m.s. vertical acceleration, m/s².
    pub iso2631_vertical_weighted_rms_mps2: Option<f64>,
    /// ISO 2631-1 W_d-weighted r.m.s. lateral acceleration, m/s².
    pub iso2631_lateral_weighted_rms_mps2: Option<f64>,
    /// Vibration total value a_v (k = 1), m/s².
    pub iso2631_total_value_mps2: Option<f64>,
    /// Crest factor of the vertical weighted acceleration.
    pub iso2631_vertical_crest_factor: Option<f64>,
    /// Vibration dose value of the vertical weighted acceleration, m/s^1.75.
    pub iso2631_vertical_vdv_m_per_s1_75: Option<f64>,
    /// Crest factor of the lateral weighted acceleration.
    pub iso2631_lateral_crest_factor: Option<f64>,
    /// Vibration dose value of the lateral weighted acceleration, m/s^1.75.
    pub iso2631_lateral_vdv_m_per_s1_75: Option<f64>,
    /// Maximum transient vibration value (largest 1 s running r.m.s.) of
    /// the vertical weighted acceleration, m/s² (ISO 2631-1 eq 8).
    pub iso2631_vertical_mtvv_mps2: Option<f64>,
    /// The same, lateral.
    pub iso2631_lateral_mtvv_mps2: Option<f64>,
    /// Whether the basic r.m.s. method of ISO 2631-1 suffices in both
    /// directions (§6.3.3: crest factor ≤ 9, MTVV/a_w ≤ 1.5,
    /// VDV/(a_w T^¼) ≤ 1.75); otherwise judge by MTVV or VDV.
    pub iso2631_basic_method_adequate: Option<bool>,
    /// Largest wheel-load reduction rate ΔP/P over the running-tyre pairs.
    pub wheel_load_reduction_max: Option<f64>,
    /// ΔP/P of each running-tyre pair (left and right tyre at one x).
    pub wheel_load_reduction_pairs: Vec<WheelLoadPair>,
    /// Smallest tyre force, N.
    pub tyre_force_min_n: Option<f64>,
    /// Largest tyre force, N.
    pub tyre_force_max_n: Option<f64>,
    /// Whether any tyre force reached 0 or became tensile (lift-off).
    pub lift_off: Option<bool>,
    /// The tyres whose force reached 0 or became tensile (with linear
    /// tyres they stay attached: lift-off is reported, not modelled; with
    /// `solver.tyre_contact = "unilateral"` they separate).
    pub lift_off_tyres: Vec<String>,
    /// Longest continuous loss of contact of any tyre, s.
    pub lift_off_longest_s: Option<f64>,
    /// First time any tyre lost contact, s (run time).
    pub lift_off_first_t_s: Option<f64>,
    /// The curve indices (multibody cars on a curved alignment; absent on a
    /// straight track).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub curving: Option<CarCurving>,
}

/// The indices of a car in a curve, over its window (docs/outputs.md).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CarCurving {
    /// max |a_u| = |v²κ cos φ − g sin φ| at the car body's own track
    /// coordinate and the recorded speed, m/s² (cant deficiency).
    pub unbalanced_lateral_acceleration_max_abs_mps2: CurveIndex,
    /// Largest guide-tyre force of the quasi-static curving state (the car
    /// standing at each recorded position with the curve loads of its
    /// speed), N.
    pub guide_tyre_force_quasi_static_max_n: Option<f64>,
    /// Largest guide-tyre force of the run, N.
    pub guide_tyre_force_dynamic_max_n: Option<f64>,
    /// max D = |P_left − P_right| / (P_left + P_right) of the running tyres'
    /// summed side loads in the run (GB 5599-85 overturning coefficient).
    pub overturning_coefficient_max: Option<CurveIndex>,
    /// The same in the quasi-static curving state.
    pub overturning_coefficient_quasi_static_max: Option<f64>,
}

/// The wheel-load reduction rate of one running-tyre pair.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WheelLoadPair {
    /// The left tyre (y > 0).
    pub left: String,
    /// The right tyre.
    pub right: String,
    /// max ΔP/P = max |P₁ − P₂| / (P₁ + P₂) over the run (seed 001 eq 8).
    pub max_rate: f64,
}

/// Peak body accelerations at one body point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BodyPointSummary {
    /// Point name.
    pub point: String,
    /// max |vertical acceleration|, m/s².
    pub acc_vertical_max_abs_mps2: f64,
    /// max |lateral acceleration|, m/s².
    pub acc_lateral_max_abs_mps2: Option<f64>,
}

/// The curve indices of car `k` over its window `win` (module docs of
/// [`crate::indices::curving`]), and the same judged against `limits` as
/// rows of `indices` named `car<k>`; `None` without samples or if the car
/// has no curving equilibrium.
#[allow(clippy::too_many_arguments)]
fn car_curving(
    p: &Prepared,
    r: &RunResult,
    k: usize,
    s: &super::record::CarSeries,
    win: &CarWindow,
    curve: &dyn crate::vehicle::TrackCurve,
    limits: &crate::indices::limits::Limits,
    warnings: &mut Vec<String>,
) -> Option<(CarCurving, Vec<IndexValue>)> {
    use crate::indices::curving::overturning_coefficient;
    let car = &p.train.cars[k];
    let m = &car.model;
    let map = m.curving_tyre_forces().ok()?;
    let body_x = m.bodies[m.car_body].cg_m[0];
    // Recorded series of each model tyre (by name).
    let series: Vec<Option<&Vec<f64>>> = m
        .tyres
        .iter()
        .map(|t| {
            s.tyre_names
                .iter()
                .position(|n| *n == t.name)
                .map(|i| &s.tyre_force_n[i])
        })
        .collect();
    let side = |forces: &mut dyn Iterator<Item = (usize, f64)>| {
        let (mut l, mut rt) = (0.0, 0.0);
        for (j, f) in forces {
            let t = &m.tyres[j];
            if t.kind == TyreKind::Running {
                if t.contact_m[1] > 0.0 {
                    l += f;
                } else if t.contact_m[1] < 0.0 {
                    rt += f;
                }
            }
        }
        overturning_coefficient(l, rt)
    };
    let mut buf = vec![0.0; m.tyres.len()];
    let (mut a_u, mut qs_guide, mut dyn_guide) = (None::<f64>, None::<f64>, None::<f64>);
    let (mut d_dyn, mut d_qs) = (None::<f64>, None::<f64>);
    let up = |acc: &mut Option<f64>, v: f64| *acc = Some(acc.map_or(v, |a| a.max(v)));
    for i in win.samples.clone() {
        let (front, v) = (r.position_m[i], r.speed_mps[i]);
        let centre = front - car.offset_m;
        up(
            &mut a_u,
            curve
                .curve_at(centre + body_x)
                .unbalanced_lateral_m_per_s2(v)
                .abs(),
        );
        map.at(curve, centre, v, &mut buf);
        for (j, t) in m.tyres.iter().enumerate() {
            if t.kind == TyreKind::Guide {
                up(&mut qs_guide, buf[j]);
                if let Some(f) = series[j] {
                    up(&mut dyn_guide, f[i]);
                }
            }
        }
        if let Some(d) = side(&mut buf.iter().copied().enumerate()) {
            up(&mut d_qs, d);
        }
        let recorded = &mut series
            .iter()
            .enumerate()
            .filter_map(|(j, f)| f.map(|f| (j, f[i])));
        if let Some(d) = side(recorded) {
            up(&mut d_dyn, d);
        }
    }
    let name = &s.name;
    let mut rows = vec![limits.judge(IndexKind::UnbalancedLateralAcceleration, name, a_u?, None)];
    let a_u = CurveIndex::from_row(&rows[0]);
    for (kind, value) in [
        (IndexKind::GuideTyreForceQuasiStatic, qs_guide),
        (IndexKind::GuideTyreForceDynamic, dyn_guide),
        (IndexKind::OverturningCoefficient, d_dyn),
    ] {
        if let Some(v) = value {
            rows.push(limits.judge(kind, name, v, None));
        }
    }
    let d = rows
        .iter()
        .find(|r| r.kind == IndexKind::OverturningCoefficient)
        .map(CurveIndex::from_row);
    if a_u.pass == Some(false) {
        warnings.push(format!(
            "{name}: unbalanced lateral acceleration {:.3} m/s² exceeds its limit {:.3} m/s² ({})",
            a_u.value,
            a_u.limit.unwrap_or(f64::NAN),
            a_u.limit_source.as_deref().unwrap_or("")
        ));
    }
    if let Some(d) = d.as_ref().filter(|d| d.pass == Some(false)) {
        warnings.push(format!(
            "{name}: overturning coefficient {:.3} exceeds its limit {:.3} ({})",
            d.value,
            d.limit.unwrap_or(f64::NAN),
            d.limit_source.as_deref().unwrap_or("")
        ));
    }
    let curving = CarCurving {
        unbalanced_lateral_acceleration_max_abs_mps2: a_u,
        guide_tyre_force_quasi_static_max_n: qs_guide,
        guide_tyre_force_dynamic_max_n: dyn_guide,
        overturning_coefficient_max: d,
        overturning_coefficient_quasi_static_max: d_qs,
    };
    Some((curving, rows))
}

/// The rule of the car-index window (`output.car_window`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CarWindowRule {
    /// `"bridge"`: each car from its front-most tyre reaching `x_start_m`
    /// to its rear-most tyre passing `x_end_m`; `"record"`: the whole
    /// record.
    pub kind: &'static str,
    /// Start of the judged bridge, m (`null` with `"record"`).
    pub x_start_m: Option<f64>,
    /// End of the judged bridge, m.
    pub x_end_m: Option<f64>,
}

/// What the indices judge: the judged spans, and the modelled approach
/// spans beyond them (`[bridge.approach]`), which carry the train but are
/// not judged.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StructureSummary {
    /// Number of judged spans (`bridge.spans_m`; 0 on a rigid track).
    pub judged_spans: usize,
    /// Extent of the judged spans (or the rigid track) along the track, m.
    pub judged_x_m: [f64; 2],
    /// Modelled approach spans at each end.
    pub approach_spans_per_end: usize,
    /// What carries the outer end of the approach spans (`"abutment"`,
    /// `"pier"`), `null` without approach spans.
    pub approach_outer_support: Option<&'static str>,
    /// Extent of every modelled span along the track, m; beyond it the
    /// track is rigid ground.
    pub modelled_x_m: [f64; 2],
}

/// The whole summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct Summary {
    /// Tool version.
    pub tool_version: &'static str,
    /// Case label (file).
    pub case: String,
    /// Case title.
    pub title: String,
    /// SHA-256 of the resolved case.
    pub input_hash: String,
    /// `ok`.
    pub status: &'static str,
    /// Vehicle fidelity.
    pub fidelity: &'static str,
    /// Nominal speed, km/h.
    pub speed_kmh: f64,
    /// Number of cars.
    pub cars_count: usize,
    /// Retained modes.
    pub n_modes: usize,
    /// Time step, s.
    pub dt_s: f64,
    /// Steps taken.
    pub n_steps: usize,
    /// Simulated duration, s.
    pub duration_s: f64,
    /// Cut-off of the bridge-acceleration low-pass filter, Hz.
    pub bridge_acceleration_cutoff_hz: f64,
    /// What the train runs on: `"bridge"`, or `"rigid"` (`[rigid_track]`:
    /// no bridge, no points, no bridge indices).
    pub track: &'static str,
    /// How the car indices are windowed (per car in `cars[].window`).
    pub car_window: CarWindowRule,
    /// Judged and modelled spans.
    pub structure: StructureSummary,
    /// Static steps of the contact surfaces at every joint of the train's
    /// track beam under the standing train.
    pub joints: Vec<JointStep>,
    /// Observation points.
    pub points: Vec<PointSummary>,
    /// Cars.
    pub cars: Vec<CarSummary>,
    /// Every index with value, unit, limit, utilisation, pass/fail, source.
    pub indices: Vec<IndexValue>,
    /// Soft events.
    pub warnings: Vec<String>,
}

fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

fn p2p(x: &[f64]) -> f64 {
    let (lo, hi) = x
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    if lo.is_finite() { hi - lo } else { 0.0 }
}

/// Builds the summary of a run.
pub fn summarize(p: &Prepared, r: &RunResult) -> Summary {
    let spec = p.case.spec();
    let limits = spec.limits.limits();
    let fs = 1.0 / r.sample_dt_s;
    let cutoff = indices::filter::bridge_acceleration_cutoff_hz(
        p.modal.frequencies_hz.first().copied(),
        None,
    )
    .min(0.45 * fs);
    // A point's vertical and lateral accelerations, each low-passed alone.
    let filtered = |x: &[f64], y: &[f64]| {
        let (fx, fy) =
            indices::filter::low_pass_two(x, y, fs, cutoff, indices::filter::DEFAULT_ORDER);
        (fx.ok().map(|v| max_abs(&v)), fy.ok().map(|v| max_abs(&v)))
    };
    let static_max = r
        .statics
        .disp_vertical_max_abs_m
        .iter()
        .copied()
        .fold(0.0, f64::max);
    let mut points = Vec::new();
    for (i, (d, s)) in r.points.iter().zip(&r.point_series).enumerate() {
        let dyn_v = max_abs(&s.disp_vertical_m);
        let st_v = r
            .statics
            .disp_vertical_max_abs_m
            .get(i)
            .copied()
            .unwrap_or(0.0);
        let (acc_v_filtered, acc_l_filtered) = filtered(&s.acc_vertical_mps2, &s.acc_lateral_mps2);
        points.push(PointSummary {
            beam: d.beam,
            point: d.name.clone(),
            x_m: d.x_m,
            span: d.span,
            disp_vertical_max_abs_m: dyn_v,
            disp_lateral_max_abs_m: max_abs(&s.disp_lateral_m),
            disp_vertical_peak_to_peak_m: p2p(&s.disp_vertical_m),
            disp_lateral_peak_to_peak_m: p2p(&s.disp_lateral_m),
            acc_vertical_max_abs_mps2: max_abs(&s.acc_vertical_mps2),
            acc_lateral_max_abs_mps2: max_abs(&s.acc_lateral_mps2),
            acc_vertical_filtered_max_abs_mps2: acc_v_filtered,
            acc_lateral_filtered_max_abs_mps2: acc_l_filtered,
            torsion_max_abs_rad: max_abs(&s.torsion_rad),
            rotation_max_abs_rad: max_abs(&s.rotation_rad),
            static_disp_vertical_max_abs_m: st_v,
            impact_coefficient: (st_v > 0.0
                && st_v >= MU_STATIC_FRACTION * static_max
                && d.role == PointRole::Mid)
                .then(|| dyn_v / st_v),
        });
    }

    let mut idx: Vec<IndexValue> = Vec::new();
    // Bridge indices per beam and span: the worst point of the span.
    let n_beams = p.track.n_beams();
    for beam in 0..n_beams {
        let ranges = p.track.span_ranges(beam);
        for (span, (x0, x1)) in ranges[p.judged_spans.clone()].iter().copied().enumerate() {
            let l = x1 - x0;
            let at: Vec<(usize, &PointSummary)> = points
                .iter()
                .enumerate()
                .filter(|(_, q)| q.beam == beam && q.span == span)
                .collect();
            if at.is_empty() {
                continue;
            }
            let name = format!("beam{beam}.span{span}");
            let worst =
                |f: fn(&PointSummary) -> f64| at.iter().map(|(_, q)| f(q)).fold(0.0, f64::max);
            idx.push(limits.judge(
                IndexKind::BridgeVerticalDeflection,
                &name,
                worst(|q| q.disp_vertical_max_abs_m),
                Some(l),
            ));
            idx.push(limits.judge(
                IndexKind::BridgeLateralDeflection,
                &name,
                worst(|q| q.disp_lateral_max_abs_m),
                Some(l),
            ));
            // Deck accelerations are judged after the low-pass filter at
            // min(max(30 Hz, 1.5 f1), 0.45 fs), simplified from EN 1990
            // A2.4.4.2.1(4) (max(30 Hz, 1.5 f1, f3) of the member: here f1 is
            // the bridge's lowest mode, no f3); the raw peaks stay in the
            // point summaries.
            idx.push(limits.judge(
                IndexKind::BridgeVerticalAcceleration,
                &name,
                worst(|q| {
                    q.acc_vertical_filtered_max_abs_mps2
                        .unwrap_or(q.acc_vertical_max_abs_mps2)
                }),
                Some(l),
            ));
            idx.push(limits.judge(
                IndexKind::BridgeLateralAcceleration,
                &name,
                worst(|q| {
                    q.acc_lateral_filtered_max_abs_mps2
                        .unwrap_or(q.acc_lateral_max_abs_mps2)
                }),
                Some(l),
            ));
            for (i, q) in &at {
                match r.points[*i].role {
                    PointRole::Mid => {
                        let n = format!("{name}.midspan");
                        idx.push(limits.judge(
                            IndexKind::MidspanTorsionAngle,
                            &n,
                            q.torsion_max_abs_rad,
                            Some(l),
                        ));
                        if let Some(mu) = q.impact_coefficient {
                            idx.push(limits.judge(IndexKind::ImpactCoefficient, &n, mu, Some(l)));
                        }
                    }
                    PointRole::Start | PointRole::End => {
                        let n = format!("{name}.{}", q.point.rsplit('-').next().unwrap_or("end"));
                        idx.push(limits.judge(
                            IndexKind::BeamEndRotation,
                            &n,
                            q.rotation_max_abs_rad,
                            Some(l),
                        ));
                    }
                    _ => {}
                }
            }
        }
    }

    // Cars, each over its window (docs/outputs.md, "Car indices").
    let window_kind = spec.output.car_window;
    let mut warnings = r.warnings.clone();
    let mut cars = Vec::new();
    for (k, car) in p.train.cars.iter().enumerate() {
        let name = format!("car{k}");
        let win = CarWindow::of_car(window_kind, car, &r.position_m, p.bridge_x_m);
        let Some(s) = r.cars.iter().find(|c| c.name == name) else {
            cars.push(CarSummary {
                car: name,
                window: win.summary(&r.time_s),
                body_acc_vertical_max_abs_mps2: None,
                body_acc_lateral_max_abs_mps2: None,
                body_points: Vec::new(),
                sperling_vertical: None,
                sperling_lateral: None,
                sperling_vertical_sensation: None,
                sperling_lateral_sensation: None,
                iso2631_vertical_weighted_rms_mps2: None,
                iso2631_lateral_weighted_rms_mps2: None,
                iso2631_total_value_mps2: None,
                iso2631_vertical_crest_factor: None,
                iso2631_vertical_vdv_m_per_s1_75: None,
                iso2631_lateral_crest_factor: None,
                iso2631_lateral_vdv_m_per_s1_75: None,
                iso2631_vertical_mtvv_mps2: None,
                iso2631_lateral_mtvv_mps2: None,
                iso2631_basic_method_adequate: None,
                wheel_load_reduction_max: None,
                wheel_load_reduction_pairs: Vec::new(),
                tyre_force_min_n: None,
                tyre_force_max_n: None,
                lift_off: None,
                lift_off_tyres: Vec::new(),
                lift_off_longest_s: None,
                lift_off_first_t_s: None,
                curving: None,
            });
            continue;
        };
        if win.samples.is_empty() {
            warnings.push(format!(
                "{name} is never on the bridge in the record: its indices over the bridge window are empty (output.car_window = \"record\" judges the whole record)"
            ));
        }
        let lat = s.lateral_modelled;
        let any = !win.samples.is_empty();
        let body_points: Vec<BodyPointSummary> = s
            .body_point_names
            .iter()
            .enumerate()
            .map(|(j, n)| BodyPointSummary {
                point: n.clone(),
                acc_vertical_max_abs_mps2: max_abs(win.slice(&s.body_acc_vertical_mps2[j])),
                acc_lateral_max_abs_mps2: lat
                    .then(|| max_abs(win.slice(&s.body_acc_lateral_mps2[j]))),
            })
            .collect();
        let centre_v = s
            .body_acc_vertical_mps2
            .first()
            .map(Vec::as_slice)
            .unwrap_or(&[]);
        let centre_l = s
            .body_acc_lateral_mps2
            .first()
            .map(Vec::as_slice)
            .unwrap_or(&[]);
        // Sperling is spectral (no filter): the window's own samples. ISO
        // 2631 weights the whole record and judges the window's part, so
        // the weighting filter does not restart at the window's start.
        let sp_v = indices::sperling::sperling(win.slice(centre_v), fs, Direction::Vertical)
            .ok()
            .map(|x| x.w);
        let sp_l = if lat {
            indices::sperling::sperling(win.slice(centre_l), fs, Direction::Lateral)
                .ok()
                .map(|x| x.w)
        } else {
            None
        };
        // Each record weighted alone, as `iso2631` weights a history given to
        // it: Python's `mv.iso2631` equals the summary bit for bit (a shared
        // complex transform of the two would differ in the last bits).
        let iso =
            |a: &[f64], w| indices::iso2631::iso2631_window(a, win.samples.clone(), fs, w).ok();
        let iso_v = iso(centre_v, Weighting::Wk);
        let iso_l = if lat {
            iso(centre_l, Weighting::Wd)
        } else {
            None
        };
        let total = iso_v.as_ref().map(|v| {
            indices::iso2631::vibration_total_value(
                [
                    0.0,
                    iso_l.as_ref().map(|l| l.a_w_mps2).unwrap_or(0.0),
                    v.a_w_mps2,
                ],
                indices::iso2631::COMFORT_K,
            )
        });
        // Running-tyre pairs (same body and x, opposite sides) for ΔP/P.
        let mut pairs = Vec::new();
        if r.fidelity != crate::case::solver::Fidelity::SprungMass {
            let tyres = &car.model.tyres;
            for ta in tyres.iter() {
                if ta.kind != TyreKind::Running || ta.contact_m[1] <= 0.0 {
                    continue;
                }
                let partner = tyres.iter().position(|tb| {
                    tb.kind == TyreKind::Running
                        && tb.body == ta.body
                        && (tb.contact_m[0] - ta.contact_m[0]).abs() < 1e-6
                        && tb.contact_m[1] < 0.0
                });
                let (Some(ia), Some(ib)) = (
                    s.tyre_names.iter().position(|n| *n == ta.name),
                    partner.and_then(|b| s.tyre_names.iter().position(|n| *n == tyres[b].name)),
                ) else {
                    continue;
                };
                if let Ok(w) = indices::safety::wheel_load_reduction(
                    win.slice(&s.tyre_force_n[ia]),
                    win.slice(&s.tyre_force_n[ib]),
                    fs,
                ) {
                    pairs.push(WheelLoadPair {
                        left: ta.name.clone(),
                        right: s.tyre_names[ib].clone(),
                        max_rate: w.max_rate,
                    });
                }
            }
        }
        let dpp = pairs.iter().map(|p| p.max_rate).reduce(f64::max);
        // Extremes and loss of contact (F ≤ 0) per tyre, in one pass
        // (indices::safety::tyre_force).
        let mut lift_off_tyres = Vec::new();
        let (mut longest, mut first_t): (Option<f64>, Option<f64>) = (None, None);
        let (mut fmin, mut fmax) = (f64::INFINITY, f64::NEG_INFINITY);
        for (n, f) in s.tyre_names.iter().zip(&s.tyre_force_n) {
            let Ok(tf) = indices::safety::tyre_force(win.slice(f), fs, 0.0) else {
                continue;
            };
            fmin = fmin.min(tf.extremes.min);
            fmax = fmax.max(tf.extremes.max);
            if tf.lift_off.occurred {
                lift_off_tyres.push(n.clone());
                longest =
                    Some(longest.map_or(tf.lift_off.longest_s, |l| l.max(tf.lift_off.longest_s)));
                // Run time: the window's start plus the time into it.
                if let Some(t) = tf.lift_off.first_t_s {
                    let t = r.time_s.get(win.samples.start).copied().unwrap_or(0.0) + t;
                    first_t = Some(first_t.map_or(t, |u| u.min(t)));
                }
            }
        }
        let has_tyres = fmin.is_finite();
        let (curving, curve_rows) = match p.curve.as_deref() {
            Some(curve) if lat => {
                car_curving(p, r, k, s, &win, curve, &limits, &mut warnings).unzip()
            }
            _ => (None, None),
        };
        let cs = CarSummary {
            car: name.clone(),
            window: win.summary(&r.time_s),
            body_acc_vertical_max_abs_mps2: any.then(|| max_abs(win.slice(centre_v))),
            body_acc_lateral_max_abs_mps2: (any && lat).then(|| max_abs(win.slice(centre_l))),
            body_points,
            sperling_vertical: sp_v,
            sperling_lateral: sp_l,
            sperling_vertical_sensation: sp_v.map(|w| indices::sperling::sensation(w).to_string()),
            sperling_lateral_sensation: sp_l.map(|w| indices::sperling::sensation(w).to_string()),
            iso2631_vertical_weighted_rms_mps2: iso_v.as_ref().map(|v| v.a_w_mps2),
            iso2631_lateral_weighted_rms_mps2: iso_l.as_ref().map(|v| v.a_w_mps2),
            iso2631_total_value_mps2: total,
            iso2631_vertical_crest_factor: iso_v.as_ref().map(|v| v.crest_factor),
            iso2631_vertical_vdv_m_per_s1_75: iso_v.as_ref().map(|v| v.vdv_m_per_s1_75),
            iso2631_lateral_crest_factor: iso_l.as_ref().map(|v| v.crest_factor),
            iso2631_lateral_vdv_m_per_s1_75: iso_l.as_ref().map(|v| v.vdv_m_per_s1_75),
            iso2631_vertical_mtvv_mps2: iso_v.as_ref().and_then(|v| v.mtvv_mps2),
            iso2631_lateral_mtvv_mps2: iso_l.as_ref().and_then(|v| v.mtvv_mps2),
            iso2631_basic_method_adequate: iso_v.as_ref().map(|v| {
                v.basic_method_adequate && iso_l.as_ref().is_none_or(|l| l.basic_method_adequate)
            }),
            wheel_load_reduction_max: dpp,
            wheel_load_reduction_pairs: pairs,
            tyre_force_min_n: has_tyres.then_some(fmin),
            tyre_force_max_n: has_tyres.then_some(fmax),
            // F ≤ 0: tensile (linear tyres) or separated (unilateral ones).
            lift_off: has_tyres.then_some(!lift_off_tyres.is_empty()),
            lift_off_tyres,
            lift_off_longest_s: longest,
            lift_off_first_t_s: first_t,
            curving,
        };
        let c = format!("{name}.centre");
        if let Some(v) = cs.body_acc_vertical_max_abs_mps2 {
            idx.push(limits.judge(IndexKind::BodyVerticalAcceleration, &c, v, None));
        }
        if let Some(v) = cs.body_acc_lateral_max_abs_mps2 {
            idx.push(limits.judge(IndexKind::BodyLateralAcceleration, &c, v, None));
        }
        if let Some(v) = cs.sperling_vertical {
            idx.push(limits.judge(IndexKind::SperlingVertical, &c, v, None));
        }
        if let Some(v) = cs.sperling_lateral {
            idx.push(limits.judge(IndexKind::SperlingLateral, &c, v, None));
        }
        if let Some(v) = cs.iso2631_vertical_weighted_rms_mps2 {
            idx.push(limits.judge(
                IndexKind::Iso2631WeightedRms,
                format!("{c}.vertical"),
                v,
                None,
            ));
        }
        if let Some(v) = cs.iso2631_lateral_weighted_rms_mps2 {
            idx.push(limits.judge(
                IndexKind::Iso2631WeightedRms,
                format!("{c}.lateral"),
                v,
                None,
            ));
        }
        if let Some(v) = cs.iso2631_total_value_mps2 {
            idx.push(limits.judge(IndexKind::Iso2631TotalValue, &c, v, None));
        }
        if let Some(v) = cs.wheel_load_reduction_max {
            idx.push(limits.judge(IndexKind::WheelLoadReductionRate, &name, v, None));
        }
        idx.extend(curve_rows.into_iter().flatten());
        cars.push(cs);
    }

    let duration = r.time_s.last().copied().unwrap_or(0.0);
    Summary {
        tool_version: crate::VERSION,
        case: p.case.label().to_string(),
        title: spec.title.clone(),
        input_hash: p.case.input_hash(),
        status: "ok",
        fidelity: r.fidelity.name(),
        speed_kmh: spec.train.as_ref().map(|t| t.speed_kmh).unwrap_or(0.0),
        cars_count: p.train.cars.len(),
        n_modes: p.modal.n_modes(),
        dt_s: r.dt_s,
        n_steps: r.n_steps,
        duration_s: duration,
        bridge_acceleration_cutoff_hz: cutoff,
        track: if p.bridge.is_some() {
            "bridge"
        } else {
            "rigid"
        },
        car_window: CarWindowRule {
            kind: window_kind.name(),
            x_start_m: (window_kind == CarWindowKind::Bridge).then_some(p.bridge_x_m.0),
            x_end_m: (window_kind == CarWindowKind::Bridge).then_some(p.bridge_x_m.1),
        },
        structure: StructureSummary {
            judged_spans: spec.bridge.as_ref().map_or(0, |b| b.spans_m.len()),
            judged_x_m: [p.bridge_x_m.0, p.bridge_x_m.1],
            approach_spans_per_end: spec
                .bridge
                .as_ref()
                .map_or(0, |b| b.approach_spans_per_end()),
            approach_outer_support: spec
                .bridge
                .as_ref()
                .and_then(|b| b.approach.as_ref())
                .filter(|a| a.spans_per_end > 0)
                .map(|a| match a.outer_support {
                    crate::fe::SupportKind::Abutment => "abutment",
                    crate::fe::SupportKind::Pier => "pier",
                }),
            modelled_x_m: [p.modelled_x_m.0, p.modelled_x_m.1],
        },
        joints: r.statics.joints.clone(),
        points,
        cars,
        indices: idx,
        warnings,
    }
}
