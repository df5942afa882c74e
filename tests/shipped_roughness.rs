//! The shipped cases on a perfectly smooth track against the same cases
//! under their roughness: no tyre goes tensile with the default contact
//! patch, the car bodies' lateral response on a smooth track is small next
//! to the rough one, and on the Wuhu case the roughness raises the impact
//! coefficient and the deck accelerations as seed 003 Fig. 7 and §3.4 say
//! (docs/validation.md, "Smooth against rough track", which has the Monte
//! Carlo over five seeds this test samples with two cars and three seeds).

use monorail_vbi_core::app::job::{RunOutput, run_case};
use monorail_vbi_core::case::Case;
use monorail_vbi_core::case::overrides::parse_value;
use monorail_vbi_core::simulate::prepare::Prepared;
use monorail_vbi_core::simulate::summary::Summary;
use monorail_vbi_verification::case_path;

fn case(rel: &str, sets: &[(&str, &str)]) -> Case {
    Case::from_file(case_path(rel))
        .unwrap()
        .with_overrides(sets.iter().map(|(k, v)| (*k, parse_value(v))))
        .unwrap()
}

fn run(rel: &str, sets: &[(&str, &str)]) -> RunOutput {
    run_case(&case(rel, sets), None).expect("run succeeds")
}

const SMOOTH: (&str, &str) = ("irregularity", "{ kind = \"none\" }");

/// max over the cars of a car value.
fn car_max(
    s: &Summary,
    f: impl Fn(&monorail_vbi_core::simulate::summary::CarSummary) -> Option<f64>,
) -> f64 {
    s.cars.iter().filter_map(f).fold(0.0, f64::max)
}

/// Deck peaks: vertical and lateral acceleration, m/s², impact coefficient.
type Deck = (f64, f64, f64);

/// The judged deck peaks of beam 0 (the train's beam): filtered vertical and
/// lateral acceleration over its points, and the largest impact coefficient.
fn deck(s: &Summary) -> Deck {
    let pts = s.points.iter().filter(|p| p.beam == 0);
    let (mut av, mut al, mut mu) = (0.0f64, 0.0f64, 0.0f64);
    for p in pts {
        av = av.max(p.acc_vertical_filtered_max_abs_mps2.unwrap());
        al = al.max(p.acc_lateral_filtered_max_abs_mps2.unwrap());
        mu = mu.max(p.impact_coefficient.unwrap_or(0.0));
    }
    (av, al, mu)
}

/// One shipped case, two cars, smooth and under its own roughness (seed 1);
/// `vertical` bounds the smooth/rough ratio of the car-body vertical
/// accelerations.
fn smooth_against_rough(rel: &str, vertical: f64) {
    let cars = ("train.cars", "2");
    let prepared = Prepared::new(&case(rel, &[SMOOTH, cars])).unwrap();
    let smooth = run(rel, &[SMOOTH, cars]);
    let rough = run(rel, &[cars]);
    // Reference: each tyre's static force (the car on a rigid track); on a
    // smooth track no tyre may lose half of it, none may pull.
    let statics = prepared.train.cars[0].model.static_equilibrium().unwrap();
    let names: Vec<&str> = prepared.train.cars[0]
        .model
        .tyres
        .iter()
        .map(|t| t.name.as_str())
        .collect();
    for car in &smooth.result.cars {
        for (name, f) in car.tyre_names.iter().zip(&car.tyre_force_n) {
            let i = names.iter().position(|n| n == name).unwrap();
            let lowest = f.iter().copied().fold(f64::INFINITY, f64::min);
            assert!(
                lowest > 0.5 * statics.tyre_forces_n[i],
                "{rel}, smooth track: {} tyre {name} down to {lowest:.0} N (static {:.0} N)",
                car.name,
                statics.tyre_forces_n[i]
            );
        }
    }
    for c in &smooth.summary.cars {
        assert_eq!(c.lift_off, Some(false), "{rel}, smooth: {}", c.car);
    }
    // Car bodies (over each car's time on the judged spans): laterally the
    // smooth response is a tenth of the rough one or less; vertically the
    // spans' deflection under the train, the kinks of the beam-end rotations
    // and the bearing steps at the joints keep some (docs/validation.md,
    // "Smooth against rough track"), and roughness raises it by 1/`vertical`
    // or more.
    let (s, r) = (&smooth.summary, &rough.summary);
    let lat = |x: &Summary| car_max(x, |c| c.body_acc_lateral_max_abs_mps2);
    let ver = |x: &Summary| car_max(x, |c| c.body_acc_vertical_max_abs_mps2);
    assert!(
        lat(s) < 0.1 * lat(r),
        "{rel}: lateral {} smooth vs {} rough",
        lat(s),
        lat(r)
    );
    assert!(
        ver(s) < vertical * ver(r),
        "{rel}: vertical {} smooth vs {} rough",
        ver(s),
        ver(r)
    );
}

#[test]
fn chongqing_on_a_smooth_track_keeps_every_tyre_pressed() {
    smooth_against_rough("chongqing-pc-22m.toml", 0.7);
}

#[test]
fn wuhu_on_a_smooth_track_keeps_every_tyre_pressed() {
    // Wuhu's elastic bearings (2e8 N/m per beam end) step by 1.4 mm at each
    // joint under the train: on a smooth track the body's vertical peak is
    // 0.72 of the rough one (measured 0.283 against 0.391 m/s², 2 cars).
    smooth_against_rough("wuhu-composite-28.71m.toml", 0.75);
}

#[test]
fn seed004_car_alone_on_a_smooth_track_keeps_every_tyre_pressed() {
    // The vehicle-only case (rigid track, Lee–Kim on the running surfaces):
    // a smooth rigid track leaves the car at rest on its static forces.
    smooth_against_rough("seed004-car-alone.toml", 0.1);
}

#[test]
fn every_shipped_case_is_covered() {
    // The three tests above are the shipped run cases: every file in cases/
    // that is a case (the others are sweep grids over them); the curved
    // case is covered by tests/curved_beams.rs.
    let mut found: Vec<String> = std::fs::read_dir(case_path(""))
        .unwrap()
        .filter_map(|e| {
            let p = e.ok()?.path();
            let name = p.file_name()?.to_str()?.to_string();
            (p.extension()? == "toml" && Case::from_file(&p).is_ok()).then_some(name)
        })
        .collect();
    found.sort();
    assert_eq!(
        found,
        [
            "chongqing-curved-24m.toml",
            "chongqing-pc-22m.toml",
            "seed004-car-alone.toml",
            "wuhu-composite-28.71m.toml"
        ]
    );
}

/// Smooth, and Lee–Kim seeds 1–3, on the Wuhu case with two cars, 120
/// modes (the orderings are tested, not the levels: the deck peaks are
/// within 6 % of the case's 320 modes) and `sets`: (smooth deck, mean of
/// the rough decks, smallest rough deck).
fn wuhu_monte_carlo(sets: &[(&str, &str)]) -> (Deck, Deck, Deck) {
    let rel = "wuhu-composite-28.71m.toml";
    let mut base = vec![("train.cars", "2"), ("modal.n_modes", "120")];
    base.extend_from_slice(sets);
    let mut smooth_sets = base.clone();
    smooth_sets.push(SMOOTH);
    let smooth = deck(&run(rel, &smooth_sets).summary);
    let seeds = ["1", "2", "3"];
    let rough: Vec<Deck> = seeds
        .iter()
        .map(|s| {
            let mut r = base.clone();
            r.push(("irregularity.seed", s));
            deck(&run(rel, &r).summary)
        })
        .collect();
    let n = rough.len() as f64;
    let mean = (
        rough.iter().map(|d| d.0).sum::<f64>() / n,
        rough.iter().map(|d| d.1).sum::<f64>() / n,
        rough.iter().map(|d| d.2).sum::<f64>() / n,
    );
    let min = rough
        .iter()
        .fold((f64::INFINITY, f64::INFINITY, f64::INFINITY), |m, d| {
            (m.0.min(d.0), m.1.min(d.1), m.2.min(d.2))
        });
    (smooth, mean, min)
}

#[test]
fn lee_kim_roughness_raises_the_wuhu_impact_coefficient_and_lateral_deck_acceleration() {
    // Seed 003 §3.2–3.4: the bridge responses and the impact coefficient are
    // "considerably greater" with irregularity. Every seed: the dynamic
    // increment μ − 1 at least 1.4 times the smooth one, the lateral deck
    // acceleration at least 3 times. The vertical deck acceleration is
    // dominated by the bearing-compression step at the joints with seed
    // 003's 1e8 N/m bearings (two per beam end): roughness raises it, but
    // by 5–10 % only (docs/validation.md); the next test shows the step.
    let (smooth, mean, min) = wuhu_monte_carlo(&[]);
    assert!(
        min.2 - 1.0 > 1.4 * (smooth.2 - 1.0),
        "μ: smooth {}, rough ≥ {}",
        smooth.2,
        min.2
    );
    assert!(
        min.1 > 3.0 * smooth.1,
        "lateral: smooth {}, rough ≥ {}",
        smooth.1,
        min.1
    );
    assert!(
        mean.0 > 1.03 * smooth.0,
        "vertical: smooth {}, rough mean {}",
        smooth.0,
        mean.0
    );
}

#[test]
fn without_the_bearing_step_lee_kim_roughness_dominates_the_wuhu_deck() {
    // The same Monte Carlo with rigid vertical bearings (no compression step
    // at the joints): the vertical deck acceleration under roughness is then
    // more than 4 times the smooth one on every seed, as seed 003 Fig. 7
    // shows, and the impact coefficient rises as before.
    let (smooth, _, min) = wuhu_monte_carlo(&[("bridge.bearings.vertical_n_per_m", "\"rigid\"")]);
    assert!(
        min.0 > 4.0 * smooth.0,
        "vertical: smooth {}, rough ≥ {}",
        smooth.0,
        min.0
    );
    assert!(
        min.2 - 1.0 > 3.0 * (smooth.2 - 1.0),
        "μ: smooth {}, rough ≥ {}",
        smooth.2,
        min.2
    );
}
