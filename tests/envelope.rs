//! Design envelopes (issue 17) against Frýba's moving force: a 10 t force
//! crossing the 25 m simply supported benchmark beam, judged only by an
//! impact-coefficient limit μ ≤ 1.05 (every other limit out of reach). The
//! speed at which μ first exceeds 1.05 follows from Frýba's modal series
//! (10 modes, each solved exactly, over the exact static deflection
//! P L³/48EI); the envelope's search must find it within its tolerance
//! (1 km/h) plus the engine's agreement with the series (the moving-force
//! test: < 1e-3 on the peak; here 0.5 km/h on the speed).

use monorail_vbi_core::app::envelope::{Search, envelopes};
use monorail_vbi_core::sweep::Grid;
use monorail_vbi_core::sweep::envelope::{Boundary, SearchRange};
use monorail_vbi_verification::analytic::{SsBeam, moving_force_deflection};
use monorail_vbi_verification::case_path;

const LIMIT: f64 = 1.05;

/// Frýba's impact coefficient at `v_mps`: the peak mid-span deflection of
/// the series (10 modes, 2 % damping, over the passage and 0.5 s after, on
/// a 0.1 ms grid) over P L³/48EI.
fn mu_reference(beam: &SsBeam, v_mps: f64) -> f64 {
    let p = 10_000.0 * 9.81;
    let static_m = p * beam.length_m.powi(3) / (48.0 * beam.ei);
    let t_end = beam.length_m / v_mps + 0.5;
    let n = (t_end / 1e-4) as usize;
    let peak = (0..=n)
        .map(|i| moving_force_deflection(beam, 0.02, p, v_mps, 12.5, i as f64 * 1e-4, 10).abs())
        .fold(0.0f64, f64::max);
    peak / static_m
}

#[test]
fn the_envelope_speed_is_where_frybas_impact_coefficient_reaches_the_limit() {
    let beam = SsBeam {
        length_m: 25.0,
        ei: 2.87e9 * 2.9,
        mass_per_m: 2303.0,
    };
    // Reference crossing: bisection of μ_ref(v) − LIMIT to 1e-3 km/h from a
    // 10 km/h scan (the first speed where μ_ref exceeds the limit).
    let mu = |kmh: f64| mu_reference(&beam, kmh / 3.6) - LIMIT;
    let mut lo = 20.0;
    while mu(lo + 10.0) <= 0.0 {
        lo += 10.0;
        assert!(lo < 400.0, "no crossing below 400 km/h");
    }
    let mut hi = lo + 10.0;
    while hi - lo > 1e-3 {
        let mid = 0.5 * (lo + hi);
        if mu(mid) <= 0.0 { lo = mid } else { hi = mid }
    }
    let v_ref = lo;

    let dir = tempfile::tempdir().unwrap();
    let base = std::fs::read_to_string(case_path("benchmarks/moving-force-ss-beam.toml")).unwrap();
    std::fs::write(
        dir.path().join("base.toml"),
        format!(
            "{base}\n[limits]\nimpact_coefficient = {LIMIT}\nbridge_vertical_acceleration_mps2 = 1000.0\nbridge_vertical_deflection_span_ratio = 10.0\nbeam_end_rotation_rad = 1.0\n"
        ),
    )
    .unwrap();
    let grid = Grid::from_toml_str(
        "base_case = \"base.toml\"\n[axes]\ndamping.ratio = [0.02]\n",
        "grid.toml",
        dir.path(),
    )
    .unwrap();
    let range = SearchRange::checked(20.0, 200.0, 20.0, 1.0).unwrap();
    let search = Search::checked(&grid, "train.speed_kmh", range).unwrap();
    let v = envelopes(&grid, &search, 1).unwrap();
    let env = v[0].envelope.as_ref().unwrap();
    let first = &env.intervals[0];
    assert_eq!(first.start, Boundary::RangeEnd(20.0));
    let Boundary::Limit {
        value,
        failing_value,
        governing,
        ..
    } = &first.end
    else {
        panic!("{:?}", first.end)
    };
    assert!(governing.starts_with("impact_coefficient"), "{governing}");
    assert!(failing_value - value <= 1.0);
    assert!(
        (value - v_ref).abs() <= 1.5 && *value <= v_ref + 0.5,
        "envelope {value} km/h (failing at {failing_value}) vs Frýba {v_ref:.3} km/h"
    );
    // 10 scan runs + ⌈log2(20 / 1)⌉ = 5 per boundary.
    assert!(
        env.runs() <= 10 + 5 * 2 * env.intervals.len(),
        "{} runs",
        env.runs()
    );
}
