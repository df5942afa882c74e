//! The seed studies' trend directions (issue 14, "Done when"): a reduced
//! version of each study of `cases/studies/` — its grid file itself, two
//! points of its axis (the ends of the paper's range), two irregularity
//! seeds, and the model coarsened where the trend survives it (one car, no
//! approach spans, 1.1 m elements, 30 modes; see [`REDUCED`]) — run through
//! the sweep's own runner, and the directions physics and the papers agree on
//! asserted on the seed means:
//!
//! * deck acceleration rises with speed (seed 001 §3.2 Fig 10b, seed 003 Fig 7);
//! * vertical deflection rises with the passenger load (seed 003 §3.3 Fig 9b);
//! * car-body acceleration and Sperling rise with the irregularity class
//!   (seed 001 §3.4 Fig 12) and the amplitude factor (seed 002 §3.2 Fig 1);
//! * the lateral bridge response falls as the pier stiffens, i.e. rises with
//!   the pier height (seed 001 §3.3 Fig 11, Table 8);
//! * on seed 000's 18-DOF car and 24 m beam, deck acceleration rises with
//!   speed and vertical deflection with the load (seed 000 §4.2–4.3).
//!
//! A regression that flips one of these fails here. The full studies, with
//! 20 seeds and every point, are `scripts/reproduce.sh` and the report
//! (docs/validation.md, "Seed studies").

use std::collections::HashMap;

use monorail_vbi_core::internals::app::solver_runner::SolverRunner;
use monorail_vbi_core::internals::case::overrides::parse_value;
use monorail_vbi_core::internals::sweep::{CaseRunner, Grid, RowValue};
use monorail_vbi_verification::case_path;

/// Coarsening of the bridge cases (every trend below survives it; the full
/// grids' values are in docs/validation.md, "Seed studies"): one car
/// instead of three or four, the judged spans without approach spans,
/// 1.1 m beam elements (the contact still moves less than half an element
/// per step) and the 30 lowest modes (up to ~40 Hz here, above the 30 Hz
/// low-pass of the judged deck accelerations).
const REDUCED: &[(&str, &str)] = &[
    ("train.cars", "1"),
    ("bridge.approach.spans_per_end", "0"),
    ("bridge.element_length_m", "1.1"),
    ("modal.n_modes", "30"),
];

/// Irregularity seeds per point.
const SEEDS: i64 = 2;

/// The seed means of every numeric results column over the points of
/// `cases/studies/<grid>.toml` whose axes have the values of `at` (axis key,
/// value as TOML text) and whose `irregularity.seed` is at most [`SEEDS`],
/// each point run with `overrides` on top of its case.
fn means(grid: &str, at: &[(&str, &str)], overrides: &[(&str, &str)]) -> HashMap<String, f64> {
    means_over(grid, at, overrides, SEEDS)
}

/// [`means`] over the first `seeds` irregularity seeds.
fn means_over(
    grid: &str,
    at: &[(&str, &str)],
    overrides: &[(&str, &str)],
    seeds: i64,
) -> HashMap<String, f64> {
    let g = Grid::from_file(case_path(&format!("studies/{grid}.toml")))
        .unwrap_or_else(|e| panic!("{grid}: {e}"));
    let keys: Vec<&str> = g.axes().iter().map(|a| a.key.as_str()).collect();
    let want: Vec<(usize, toml::Value)> = at
        .iter()
        .map(|(k, v)| {
            let i = keys
                .iter()
                .position(|x| x == k)
                .unwrap_or_else(|| panic!("{grid}: no axis {k} (axes {keys:?})"));
            (i, parse_value(v))
        })
        .collect();
    let seed_axis = keys.iter().position(|k| *k == "irregularity.seed");
    let mut sums = HashMap::<String, (f64, usize)>::new();
    let mut runs = 0;
    for k in 0..g.len() {
        let p = g.point(k);
        if want.iter().any(|(i, v)| p[*i] != v) {
            continue;
        }
        if seed_axis.is_some_and(|s| p[s].as_integer().unwrap() > seeds) {
            continue;
        }
        let case = g
            .case(k)
            .unwrap()
            .with_overrides(overrides.iter().map(|(k, v)| (*k, parse_value(v))))
            .unwrap_or_else(|e| panic!("{grid} point {k}: {e}"));
        let row = SolverRunner::default()
            .run(&case, None)
            .unwrap_or_else(|e| panic!("{grid} point {k}: {e}"));
        for (c, v) in row.columns {
            if let RowValue::Number(x) = v {
                let e = sums.entry(c).or_default();
                e.0 += x;
                e.1 += 1;
            }
        }
        runs += 1;
    }
    let expected = if seed_axis.is_some() {
        seeds as usize
    } else {
        1
    };
    assert_eq!(runs, expected, "{grid} at {at:?}: {runs} points");
    sums.into_iter()
        .map(|(c, (s, n))| (c, s / n as f64))
        .collect()
}

/// `column` rises from `lo` to `hi` by more than `factor` (a ratio > 1).
fn rises(
    what: &str,
    lo: &HashMap<String, f64>,
    hi: &HashMap<String, f64>,
    column: &str,
    factor: f64,
) {
    let (a, b) = (lo[column], hi[column]);
    assert!(
        b > factor * a,
        "{what}: {column} {a:.4} -> {b:.4} (ratio {:.3}), expected a rise by more than x{factor}",
        b / a
    );
}

/// Deck acceleration rises with speed: seed 001 (Chongqing, AAR 6) over the
/// paper's 20 -> 80 km/h (with one car the vertical one is not monotonic in
/// between: 0.15, 0.37, 0.30, 0.35 m/s² at 20/40/60/80 km/h; with the
/// study's four cars the medians are 0.10, 0.37, 0.48 m/s² at 20/50/80
/// km/h), and seed 003 (Wuhu, Lee-Kim)
/// on the rough track 40 -> 80 km/h.
#[test]
fn deck_acceleration_rises_with_speed() {
    let lo = means("seed001-speed", &[("train.speed_kmh", "20")], REDUCED);
    let hi = means("seed001-speed", &[("train.speed_kmh", "80")], REDUCED);
    rises(
        "seed 001, 20 -> 80 km/h",
        &lo,
        &hi,
        "deck_acc_vertical_max_mps2",
        1.5,
    );
    rises(
        "seed 001, 20 -> 80 km/h",
        &lo,
        &hi,
        "deck_acc_lateral_max_mps2",
        1.5,
    );
    let rough = ("irregularity.amplitude_scale", "1.0");
    let lo = means(
        "seed003-speed",
        &[("train.speed_kmh", "40"), rough],
        REDUCED,
    );
    let hi = means(
        "seed003-speed",
        &[("train.speed_kmh", "80"), rough],
        REDUCED,
    );
    rises(
        "seed 003, rough, 40 -> 80 km/h",
        &lo,
        &hi,
        "deck_acc_lateral_max_mps2",
        1.2,
    );
}

/// Vertical deflection rises with the passenger load (seed 003 Fig 9b):
/// empty -> overload (10550 kg more per car).
#[test]
fn vertical_deflection_rises_with_passenger_load() {
    let at = |load| [("train.speed_kmh", "80.0"), ("train.passenger_load", load)];
    let lo = means("seed003-load", &at("\"empty\""), REDUCED);
    let hi = means("seed003-load", &at("\"overload\""), REDUCED);
    rises(
        "seed 003, empty -> overload",
        &lo,
        &hi,
        "deflection_vertical_max_m",
        1.1,
    );
}

/// Seed 000's own studies, on its 18-DOF car on the straight 24 m Chongqing
/// beam (one seed each: the rises asserted are well above the spread of the
/// seeds in the study runs, docs/validation.md "seed000-speed,
/// seed000-load"): deck accelerations rise with speed (seed 000 §4.2 Fig
/// 10, 20 -> 80 km/h) and the vertical deflection with the load (§4.3 Fig
/// 12, empty -> full at 60 km/h).
#[test]
fn seed000_deck_acceleration_rises_with_speed_and_deflection_with_load() {
    let speed = |v| [("train.speed_kmh", v)];
    let lo = means_over("seed000-speed", &speed("20"), REDUCED, 1);
    let hi = means_over("seed000-speed", &speed("80"), REDUCED, 1);
    for c in ["deck_acc_vertical_max_mps2", "deck_acc_lateral_max_mps2"] {
        rises("seed 000, 20 -> 80 km/h", &lo, &hi, c, 1.5);
    }
    let load = |l| [("train.passenger_load", l)];
    let lo = means_over("seed000-load", &load("\"empty\""), REDUCED, 1);
    let hi = means_over("seed000-load", &load("\"overload\""), REDUCED, 1);
    rises(
        "seed 000, empty -> full",
        &lo,
        &hi,
        "deflection_vertical_max_m",
        1.1,
    );
}

/// Car-body acceleration and Sperling rise with the irregularity class
/// (seed 001 Fig 12): smooth < AAR 6 < ISO B at 65 km/h.
#[test]
fn car_body_response_rises_with_irregularity_class() {
    let smooth = means("smooth/seed001-irregularity-none", &[], REDUCED);
    let aar6 = means("seed001-irregularity-aar6", &[], REDUCED);
    let iso_b = means("seed001-irregularity-iso-b", &[], REDUCED);
    for c in ["body_acc_vertical_max_mps2", "sperling_vertical_max"] {
        rises("seed 001, smooth -> AAR 6", &smooth, &aar6, c, 1.05);
        rises("seed 001, AAR 6 -> ISO B", &aar6, &iso_b, c, 1.05);
    }
}

/// Car-body acceleration and Sperling rise with the amplitude factor of the
/// AAR 6 roughness (seed 002 Fig 1): factor 0.5 -> 2.0 at 40 km/h.
#[test]
fn car_body_response_rises_with_amplitude_factor() {
    let at = |f| [("irregularity.amplitude_scale", f)];
    let lo = means("seed002-amplitude-aar6", &at("0.5"), REDUCED);
    let hi = means("seed002-amplitude-aar6", &at("2.0"), REDUCED);
    for c in [
        "body_acc_vertical_max_mps2",
        "body_acc_lateral_max_mps2",
        "sperling_vertical_max",
        "sperling_lateral_max",
    ] {
        rises("seed 002, factor 0.5 -> 2.0", &lo, &hi, c, 1.05);
    }
}

/// The lateral bridge response falls as the pier stiffens (seed 001 §3.3,
/// Table 8: 1352 kN/cm at 7 m, 400 kN/cm at 13 m), so it rises 7 -> 13 m.
#[test]
fn lateral_bridge_response_falls_as_the_pier_stiffens() {
    let lo = means(
        "seed001-pier-height",
        &[("bridge.piers.heights_m", "[7.0]")],
        REDUCED,
    );
    let hi = means(
        "seed001-pier-height",
        &[("bridge.piers.heights_m", "[13.0]")],
        REDUCED,
    );
    rises(
        "seed 001, pier 7 -> 13 m",
        &lo,
        &hi,
        "deflection_lateral_max_m",
        1.05,
    );
}
