//! The shipped cases on a perfectly smooth track against the same cases
//! under their roughness: no tyre goes tensile with the default contact
//! patch, the car bodies' response on a smooth track is small next to the
//! rough one (laterally, on Chongqing's running-surface roughness, below
//! the threshold of perception), and on the Wuhu case the roughness raises the impact
//! coefficient and the deck accelerations as seed 003 Fig. 7 and §3.4 say
//! (docs/validation.md, "Smooth against rough track", which has the Monte
//! Carlo over five seeds this test samples with two cars and three seeds,
//! and "Wuhu vertical deck acceleration and the bearings", whose ten-seed
//! Monte Carlo at 40 and 60 km/h is tested here).

use monorail_vbi_core::internals::app::job::{RunOutput, run_case};
use monorail_vbi_core::internals::case::Case;
use monorail_vbi_core::internals::case::overrides::parse_value;
use monorail_vbi_core::internals::simulate::prepare::Prepared;
use monorail_vbi_core::internals::simulate::summary::Summary;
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
    f: impl Fn(&monorail_vbi_core::internals::simulate::summary::CarSummary) -> Option<f64>,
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

/// Two cars: the smooth-track run of `rel`.
fn smooth(rel: &str) -> RunOutput {
    run(rel, &[SMOOTH, ("train.cars", "2")])
}

/// Two cars: `rel` under its own roughness (seed 1) with `sets`.
fn rough(rel: &str, sets: &[(&str, &str)]) -> RunOutput {
    let mut all = vec![("train.cars", "2")];
    all.extend_from_slice(sets);
    run(rel, &all)
}

/// AAR 6 on all six surfaces of the Chongqing case (running, guide and
/// stabilizing faces): its default before issue 11 item 7 applied seed
/// 001's running-surfaces-only reading, and still the mapping when
/// `irregularity.paths` is absent.
const SIX_FACES: (&str, &str) = (
    "irregularity.paths",
    "[\"running_left\", \"running_right\", \"guide_left\", \"guide_right\", \"stabilizing_left\", \"stabilizing_right\"]",
);

/// Chongqing, two cars, 60 km/h, seed 1, AAR 6 on all six surfaces: one
/// run shared by the two tests that need it (the same inputs).
fn chongqing_six_faces() -> &'static RunOutput {
    static RUN: std::sync::OnceLock<RunOutput> = std::sync::OnceLock::new();
    RUN.get_or_init(|| rough("chongqing-pc-22m.toml", &[SIX_FACES]))
}

/// Lateral and vertical car-body peaks (over each car's time on the judged
/// spans), max over the cars, m/s².
fn body(s: &Summary) -> (f64, f64) {
    (
        car_max(s, |c| c.body_acc_lateral_max_abs_mps2),
        car_max(s, |c| c.body_acc_vertical_max_abs_mps2),
    )
}

/// The smooth-track run of `rel` keeps every tyre pressed: none loses half
/// of its static force, none lifts off.
fn keeps_every_tyre_pressed(rel: &str, smooth: &RunOutput) {
    let prepared = Prepared::new(&case(rel, &[SMOOTH, ("train.cars", "2")])).unwrap();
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
}

/// Car bodies, smooth against rough: laterally the smooth response is a
/// tenth of the rough one or less (where the roughness reaches the side
/// faces); vertically the spans' deflection under the train, the kinks of
/// the beam-end rotations and the bearing steps at the joints keep some
/// (docs/validation.md, "Smooth against rough track"), and roughness raises
/// it by 1/`vertical` or more.
fn smooth_body_small_next_to_rough(rel: &str, s: &Summary, r: &Summary, vertical: f64) {
    let ((ls, vs), (lr, vr)) = (body(s), body(r));
    assert!(ls < 0.1 * lr, "{rel}: lateral {ls} smooth vs {lr} rough");
    assert!(
        vs < vertical * vr,
        "{rel}: vertical {vs} smooth vs {vr} rough"
    );
}

/// One shipped case, two cars, smooth and under its own roughness (seed 1);
/// `vertical` bounds the smooth/rough ratio of the car-body vertical
/// accelerations.
fn smooth_against_rough(rel: &str, vertical: f64) {
    let s = smooth(rel);
    keeps_every_tyre_pressed(rel, &s);
    smooth_body_small_next_to_rough(rel, &s.summary, &rough(rel, &[]).summary, vertical);
}

/// ISO 2631-1:1997 Annex C.3: half of alert, fit persons just perceive a
/// weighted vibration of 0.015 m/s² peak (interquartile 0.01–0.02 m/s²).
const PERCEPTION_PEAK_MPS2: f64 = 0.015;

#[test]
fn chongqing_on_a_smooth_track_keeps_every_tyre_pressed() {
    let rel = "chongqing-pc-22m.toml";
    let s = smooth(rel);
    keeps_every_tyre_pressed(rel, &s);
    // Today's check, unchanged, on the model it was written for: AAR 6 on
    // all six surfaces, whose guide and stabilizing faces excite the car
    // laterally (the smooth lateral a tenth of the rough one or less).
    smooth_body_small_next_to_rough(rel, &s.summary, &chongqing_six_faces().summary, 0.7);
    // The shipped reading (seed 001: AAR on the running surfaces only, side
    // faces smooth; docs/validation.md "Where the AAR profile acts on
    // Chongqing"). Vertically the same excitation as above: smooth below
    // 0.7 of rough. Laterally the rough track then reaches the body only
    // through the cross-level (the car's roll about the running surface)
    // and the deck's sway, so its lateral level is itself small (0.04–0.06
    // m/s², 4 cars) and a ratio against it bounds nothing physical; the
    // smooth lateral is bounded absolutely, below what a passenger can
    // perceive (the judged value is the unweighted peak, at least the
    // W_d-weighted one in the 0.5–2 Hz band where the body sways), and
    // roughness must still add to it.
    let shipped = rough(rel, &[]);
    let ((ls, vs), (lr, vr)) = (body(&s.summary), body(&shipped.summary));
    assert!(vs < 0.7 * vr, "{rel}: vertical {vs} smooth vs {vr} rough");
    assert!(
        ls < PERCEPTION_PEAK_MPS2,
        "{rel}: smooth lateral {ls} m/s² perceptible"
    );
    assert!(ls < lr, "{rel}: lateral {ls} smooth vs {lr} rough");
}

#[test]
fn wuhu_on_a_smooth_track_keeps_every_tyre_pressed() {
    // Wuhu's elastic bearings (3e9 N/m per beam end) step by 0.11 mm at
    // each judged joint under the train: on a smooth track the body's
    // vertical peak is 0.68 of the rough one (measured 0.229 against 0.336
    // m/s², 2 cars; 0.72 with seed 003's literal 1e8 N/m per bearing).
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
    let (smooth, rough) = wuhu_decks(sets, 3);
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

/// The Wuhu case with two cars, 120 modes and `sets`, smooth and under
/// Lee–Kim seeds 1..=`seeds`: (smooth summary, rough summaries).
fn wuhu_runs(sets: &[(&str, &str)], seeds: u64) -> (Summary, Vec<Summary>) {
    let rel = "wuhu-composite-28.71m.toml";
    let mut base = vec![("train.cars", "2"), ("modal.n_modes", "120")];
    base.extend_from_slice(sets);
    let mut smooth_sets = base.clone();
    smooth_sets.push(SMOOTH);
    let smooth = run(rel, &smooth_sets).summary;
    let rough = (1..=seeds)
        .map(|s| {
            let seed = s.to_string();
            let mut r = base.clone();
            r.push(("irregularity.seed", &seed));
            run(rel, &r).summary
        })
        .collect();
    (smooth, rough)
}

/// [`wuhu_runs`] reduced to the deck peaks of beam 0.
fn wuhu_decks(sets: &[(&str, &str)], seeds: u64) -> (Deck, Vec<Deck>) {
    let (smooth, rough) = wuhu_runs(sets, seeds);
    (deck(&smooth), rough.iter().map(deck).collect())
}

/// The filtered vertical deck acceleration at the judged mid-span of beam
/// 0, m/s² (where seed 003 Fig. 7 reads it).
fn midspan_vertical(s: &Summary) -> f64 {
    s.points
        .iter()
        .find(|p| p.beam == 0 && p.point.ends_with("-mid"))
        .and_then(|p| p.acc_vertical_filtered_max_abs_mps2)
        .expect("a filtered mid-span point on beam 0")
}

#[test]
fn lee_kim_roughness_raises_the_wuhu_impact_coefficient_and_lateral_deck_acceleration() {
    // Seed 003 §3.2–3.4: the bridge responses and the impact coefficient are
    // "considerably greater" with irregularity. Every seed: the dynamic
    // increment μ − 1 at least 1.4 times the smooth one, the lateral deck
    // acceleration at least 3 times, the vertical one on average (the
    // ten-seed test below bounds it tighter).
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

#[test]
fn lee_kim_roughness_raises_the_wuhu_vertical_deck_acceleration_at_40_and_60_kmh() {
    // Seed 003 Fig. 7d and §3.2: the vertical deck acceleration with track
    // irregularity is "considerably greater" than without, which shows
    // "little variation" with speed. Lee–Kim seeds 1–10 at 40 and 60 km/h:
    // the judged value (the largest over the span's points) averages at
    // least 1.5 times the smooth-track one and every seed exceeds it by
    // 20 %; at mid-span, where the paper reads it, the mean is at least
    // twice the smooth value. With seed 003's literal 1e8 N/m per bearing
    // the load transfer at the joints sets the deck instead and the ratio
    // is 1.0–1.05 (docs/validation.md, "Wuhu vertical deck acceleration
    // and the bearings"; this test fails with
    // bridge.bearings.vertical_n_per_m = 2e8).
    for speed in ["40.0", "60.0"] {
        let (smooth, rough) = wuhu_runs(&[("train.speed_kmh", speed)], 10);
        let judged = |s: &Summary| deck(s).0;
        let n = rough.len() as f64;
        let mean = rough.iter().map(judged).sum::<f64>() / n;
        let min = rough.iter().map(judged).fold(f64::INFINITY, f64::min);
        let mean_mid = rough.iter().map(midspan_vertical).sum::<f64>() / n;
        let (s, s_mid) = (judged(&smooth), midspan_vertical(&smooth));
        assert!(
            mean > 1.5 * s && min > 1.2 * s,
            "{speed} km/h: smooth {s:.3}, rough mean {mean:.3}, min {min:.3} m/s²"
        );
        assert!(
            mean_mid > 2.0 * s_mid,
            "{speed} km/h, mid-span: smooth {s_mid:.3}, rough mean {mean_mid:.3} m/s²"
        );
    }
}

#[test]
fn chongqing_guide_tyres_pull_only_where_aar_6_excites_the_side_faces() {
    // Issue 11 item 7 (docs/validation.md, "Response levels against seed
    // 001"): AAR 6 on all six surfaces (the shipped mapping before seed
    // 001's reading was applied) puts the alignment on the guide and
    // stabilizing faces, and at 60 km/h the guide tyres (5 kN preload,
    // 185.5 kN·s/m) go tensile. Seed 001's reading R* (AAR on the running
    // surfaces only, with its cross-level; air springs 150 kN/m
    // horizontally) keeps every tyre above 2 kN at 60 and 80 km/h and puts
    // the car body's vertical response above the lateral one, as seed 001
    // reports (acceleration and Sperling index).
    let rel = "chongqing-pc-22m.toml";
    let shipped = chongqing_six_faces();
    assert!(
        shipped
            .summary
            .cars
            .iter()
            .any(|c| c.lift_off == Some(true)),
        "the six-surface mapping pulls guide tyres at 60 km/h"
    );
    for speed in ["60.0", "80.0"] {
        let out = run(
            rel,
            &[
                ("train.cars", "2"),
                ("train.speed_kmh", speed),
                (
                    "irregularity.paths",
                    "[\"running_left\", \"running_right\"]",
                ),
                (
                    "vehicle.connections.air_spring.stiffness_n_per_m.x",
                    "150000.0",
                ),
                (
                    "vehicle.connections.air_spring.stiffness_n_per_m.y",
                    "150000.0",
                ),
            ],
        );
        for c in &out.summary.cars {
            assert_eq!(c.lift_off, Some(false), "{speed} km/h: {}", c.car);
            let f = c.tyre_force_min_n.unwrap();
            assert!(f > 2000.0, "{speed} km/h, {}: lowest tyre {f:.0} N", c.car);
            let (av, al) = (
                c.body_acc_vertical_max_abs_mps2.unwrap(),
                c.body_acc_lateral_max_abs_mps2.unwrap(),
            );
            let (wv, wl) = (c.sperling_vertical.unwrap(), c.sperling_lateral.unwrap());
            assert!(av > 3.0 * al, "{speed} km/h, {}: a_v {av}, a_l {al}", c.car);
            assert!(wv > wl, "{speed} km/h, {}: W_v {wv}, W_l {wl}", c.car);
        }
    }
}

#[test]
fn wuhu_lateral_deck_response_comes_from_the_side_faces_short_wavelengths() {
    // Issue 11 (docs/validation.md, "Rough Wuhu: lateral deck acceleration
    // and tensile guide tyres"): under Lee–Kim roughness (seed 1, 60 km/h)
    // the deck's lateral peak exceeds seed 001's 1.0 m/s² and guide tyres
    // pull; both come from the guide and stabilizing faces' profiles
    // (seed 003 §2.4 excites them) at wavelengths below 2 m. With the side
    // faces smooth no tyre pulls and the deck stays below half the limit;
    // cutting the band at 2 m keeps less than half of the shipped peak. The
    // side faces are also what puts the lateral Sperling index above the
    // vertical one, as seed 003 Fig. 12 reports; without them the order
    // reverses. Two cars, 120 modes (levels within a few % of the case's).
    let rel = "wuhu-composite-28.71m.toml";
    let base = [("train.cars", "2"), ("modal.n_modes", "120")];
    let with = |extra: &[(&str, &str)]| {
        let mut s = base.to_vec();
        s.extend_from_slice(extra);
        run(rel, &s).summary
    };
    let sperling = |s: &Summary| {
        (
            car_max(s, |c| c.sperling_vertical),
            car_max(s, |c| c.sperling_lateral),
        )
    };
    let shipped = with(&[]);
    let running = with(&[(
        "irregularity.paths",
        "[\"running_left\", \"running_right\"]",
    )]);
    let long = with(&[("irregularity.wavelength_min_m", "2.0")]);
    let (ay_shipped, ay_running, ay_long) = (deck(&shipped).1, deck(&running).1, deck(&long).1);
    assert!(ay_shipped > 1.0, "shipped: deck a_y {ay_shipped:.3} m/s²");
    assert!(
        shipped.cars.iter().any(|c| c.lift_off == Some(true)),
        "shipped: guide tyres pull"
    );
    assert!(
        ay_running < 0.5,
        "side faces smooth: deck a_y {ay_running:.3} m/s²"
    );
    for c in &running.cars {
        let f = c.tyre_force_min_n.unwrap();
        assert!(
            f > 2000.0,
            "side faces smooth, {}: lowest tyre {f:.0} N",
            c.car
        );
    }
    assert!(
        ay_long < 0.5 * ay_shipped,
        "band from 2 m: deck a_y {ay_long:.3} against {ay_shipped:.3} m/s²"
    );
    let ((wv_s, wl_s), (wv_r, wl_r)) = (sperling(&shipped), sperling(&running));
    assert!(wl_s > wv_s, "shipped: W_y {wl_s:.3}, W_z {wv_s:.3}");
    assert!(
        wl_r < wv_r,
        "side faces smooth: W_y {wl_r:.3}, W_z {wv_r:.3}"
    );
}
