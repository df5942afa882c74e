//! `monorail-vbi run` as a user runs it: the `--json` contract (the keys
//! `docs/outputs.md` documents), `summary.json` equal to the JSON on stdout,
//! the index table with failing rows marked, and bad input (exit status 2,
//! the key and the allowed values named, nothing written) or divergence
//! (exit status 1, the reason, nothing written).

mod common;

use common::{on_all_six_faces, short_chongqing_toml};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_monorail-vbi");

/// The short Chongqing case (`common::short_chongqing_toml`) written into
/// `dir`.
fn short_case(dir: &Path) -> PathBuf {
    let p = dir.join("short.toml");
    std::fs::write(&p, short_chongqing_toml()).unwrap();
    p
}

fn run(dir: &Path, args: &[&str]) -> Output {
    Command::new(BIN)
        .current_dir(dir)
        .arg("run")
        .args(args)
        .output()
        .unwrap()
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn files(dir: &Path) -> Vec<String> {
    match std::fs::read_dir(dir) {
        Ok(rd) => rd
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect(),
        Err(_) => Vec::new(),
    }
}

#[test]
fn json_contract_summary_file_and_index_table() {
    let d = tempfile::tempdir().unwrap();
    let case = short_case(d.path());
    let case = case.to_str().unwrap();
    let o = run(
        d.path(),
        &[case, "--json", "--out", "o", "--mcap", "summary"],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    let s: serde_json::Value = serde_json::from_slice(&o.stdout).expect("stdout is JSON");
    for key in [
        "tool_version",
        "case",
        "title",
        "input_hash",
        "status",
        "fidelity",
        "speed_kmh",
        "cars_count",
        "n_modes",
        "dt_s",
        "n_steps",
        "duration_s",
        "bridge_acceleration_cutoff_hz",
        "points",
        "cars",
        "indices",
        "warnings",
    ] {
        assert!(s.get(key).is_some(), "summary lacks `{key}`");
    }
    assert_eq!(s["status"], "ok");
    assert_eq!(s["fidelity"], "multibody");
    assert_eq!(s["cars_count"], 1);
    assert_eq!(s["n_modes"], 20);
    // Default points: every span's ends, quarter points and mid-span on each
    // beam (3 spans x 5 points x 2 beams).
    let points = s["points"].as_array().unwrap();
    assert_eq!(points.len(), 30);
    for p in points {
        for key in [
            "beam",
            "span",
            "point",
            "x_m",
            "disp_vertical_max_abs_m",
            "static_disp_vertical_max_abs_m",
            "acc_vertical_max_abs_mps2",
            "acc_vertical_filtered_max_abs_mps2",
            "impact_coefficient",
        ] {
            assert!(p.get(key).is_some(), "point lacks `{key}`: {p}");
        }
    }
    let car = &s["cars"][0];
    for key in [
        "car",
        "sperling_vertical",
        "sperling_lateral",
        "iso2631_vertical_weighted_rms_mps2",
        "wheel_load_reduction_max",
        "tyre_force_min_n",
        "lift_off",
    ] {
        assert!(car.get(key).is_some(), "car lacks `{key}`: {car}");
    }
    // ΔP/P per running-tyre pair; the car's value is their maximum.
    let pairs = car["wheel_load_reduction_pairs"].as_array().unwrap();
    assert!(!pairs.is_empty(), "{car}");
    let worst = pairs
        .iter()
        .map(|p| p["max_rate"].as_f64().unwrap())
        .fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(car["wheel_load_reduction_max"].as_f64(), Some(worst));
    assert_eq!(
        car["lift_off"].as_bool().unwrap(),
        !car["lift_off_tyres"].as_array().unwrap().is_empty()
    );
    for key in [
        "iso2631_vertical_crest_factor",
        "iso2631_vertical_vdv_m_per_s1_75",
        "iso2631_lateral_crest_factor",
        "iso2631_lateral_vdv_m_per_s1_75",
        "iso2631_vertical_mtvv_mps2",
        "iso2631_lateral_mtvv_mps2",
    ] {
        assert!(car[key].as_f64().unwrap() > 0.0, "{key}: {car}");
    }
    // MTVV is a 1 s running r.m.s.: at least the whole record's.
    assert!(
        car["iso2631_vertical_mtvv_mps2"].as_f64()
            >= car["iso2631_vertical_weighted_rms_mps2"].as_f64()
    );
    assert!(car["iso2631_basic_method_adequate"].is_boolean());
    assert!(car["sperling_vertical_sensation"].is_string(), "{car}");
    for ix in s["indices"].as_array().unwrap() {
        for key in [
            "name",
            "kind",
            "value",
            "unit",
            "limit",
            "utilisation",
            "pass",
            "source",
        ] {
            assert!(ix.get(key).is_some(), "index lacks `{key}`: {ix}");
        }
    }
    // summary.json is the same document, and the MCAP log is complete.
    let file: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.path().join("o/summary.json")).unwrap())
            .unwrap();
    assert_eq!(file, s);
    let bytes = std::fs::read(d.path().join("o/run.mcap")).unwrap();
    assert!(mcap::Summary::read(&bytes).unwrap().is_some());

    // The tables: a limit of L/1e6 (22 µm) on the vertical deflection fails every
    // span, and each failing row is marked `!!`.
    let o = run(
        d.path(),
        &[
            case,
            "--set",
            "limits.bridge_vertical_deflection_span_ratio=1e6",
        ],
    );
    let stdout = text(&o.stdout);
    assert!(o.status.success(), "{}\n{}", stdout, text(&o.stderr));
    assert!(stdout.contains("low-pass filtered at"), "{stdout}");
    let failing: Vec<&str> = stdout.lines().filter(|l| l.starts_with("!!")).collect();
    assert!(
        failing.len() >= 3
            && failing
                .iter()
                .all(|l| l.contains("FAIL") && !l.contains(" PASS")),
        "{stdout}"
    );
    assert!(
        failing
            .iter()
            .filter(|l| l.contains("bridge_vertical_deflection"))
            .count()
            >= 3,
        "{stdout}"
    );
}

#[test]
fn bad_set_exits_2_naming_the_key_and_writes_nothing() {
    let d = tempfile::tempdir().unwrap();
    let case = short_case(d.path());
    let case = case.to_str().unwrap();
    // An unknown key: did you mean.
    let o = run(
        d.path(),
        &[case, "--set", "train.sped_kmh=60", "--out", "o"],
    );
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(
        e.contains("train.sped_kmh") && e.contains("did you mean") && e.contains("speed_kmh"),
        "{e}"
    );
    // A value out of range: the key, the value and what is allowed.
    let o = run(
        d.path(),
        &[case, "--set", "train.speed_kmh=-5", "--out", "o"],
    );
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(e.contains("train.speed_kmh") && e.contains("-5"), "{e}");
    assert!(e.contains("short.toml"), "the file is named: {e}");
    // A malformed --set.
    let o = run(d.path(), &[case, "--set", "train.speed_kmh"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("KEY=VALUE"));
    assert!(files(&d.path().join("o")).is_empty(), "nothing is written");
}

#[test]
fn divergence_exits_1_with_the_reason_and_writes_nothing() {
    let d = tempfile::tempdir().unwrap();
    let case = short_case(d.path());
    let o = run(
        d.path(),
        &[
            case.to_str().unwrap(),
            "--set",
            "solver.divergence_bound_m=1e-6",
            "--out",
            "o",
        ],
    );
    assert_eq!(o.status.code(), Some(1), "{}", text(&o.stderr));
    let e = text(&o.stderr);
    assert!(e.contains("diverge"), "{e}");
    let left: Vec<String> = files(&d.path().join("o"))
        .into_iter()
        .filter(|f| !f.starts_with('.'))
        .collect();
    assert!(left.is_empty(), "no summary.json or run.mcap: {left:?}");
    assert!(
        files(&d.path().join("o")).is_empty(),
        "no temporary left either"
    );
}

#[test]
fn unilateral_tyres_lift_off_instead_of_pulling() {
    // With AAR class 6 on all six surfaces (the guide and stabilizing faces
    // too, not the shipped running-surfaces-only reading) the guide tyres'
    // linear forces go tensile; with solver.tyre_contact = "unilateral"
    // they lift off: no force below 0, the same tyres reported.
    let d = tempfile::tempdir().unwrap();
    let case = d.path().join("six-faces.toml");
    std::fs::write(&case, on_all_six_faces(&short_chongqing_toml())).unwrap();
    let case = case.to_str().unwrap();
    let summary = |mode: &str| -> serde_json::Value {
        let o = run(
            d.path(),
            &[
                case,
                "--json",
                "--set",
                &format!("solver.tyre_contact={mode}"),
            ],
        );
        assert!(o.status.success(), "{}", text(&o.stderr));
        serde_json::from_slice(&o.stdout).unwrap()
    };
    let (linear, unilateral) = (summary("linear"), summary("unilateral"));
    let (cl, cu) = (&linear["cars"][0], &unilateral["cars"][0]);
    assert!(cl["tyre_force_min_n"].as_f64().unwrap() < 0.0, "{cl}");
    assert_eq!(cu["tyre_force_min_n"].as_f64(), Some(0.0), "{cu}");
    assert_eq!(cu["lift_off"], true);
    assert!(!cu["lift_off_tyres"].as_array().unwrap().is_empty());
    let (longest, first) = (
        cu["lift_off_longest_s"].as_f64().unwrap(),
        cu["lift_off_first_t_s"].as_f64().unwrap(),
    );
    assert!(longest > 0.0 && first >= 0.0 && first < unilateral["duration_s"].as_f64().unwrap());
    assert!(
        unilateral["warnings"]
            .to_string()
            .contains("lift off at some time"),
        "{}",
        unilateral["warnings"]
    );
    let o = run(d.path(), &[case, "--set", "solver.tyre_contact=sticky"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("tyre_contact"),
        "{}",
        text(&o.stderr)
    );
}

#[test]
fn set_reaches_tyres_and_suspension_by_name_and_group() {
    // Issue 11 item 5: `--set vehicle.tyres.<name or group>.<key>`. Doubling
    // the running tyres' stiffness (the group) raises ΔP/P (their roll
    // stiffness carries the cross-level); a misspelt name exits 2 naming
    // the file, the key and the allowed names, and writes nothing.
    let d = tempfile::tempdir().unwrap();
    let case = short_case(d.path());
    let case = case.to_str().unwrap();
    let dpp = |sets: &[&str]| -> f64 {
        let mut args = vec![case, "--json"];
        for s in sets {
            args.extend(["--set", s]);
        }
        let o = run(d.path(), &args);
        assert!(o.status.success(), "{}", text(&o.stderr));
        let s: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        s["cars"][0]["wheel_load_reduction_max"].as_f64().unwrap()
    };
    let base = dpp(&[]);
    let stiff = dpp(&["vehicle.tyres.running.stiffness_n_per_m=2.36e6"]);
    assert!(stiff > 1.3 * base, "ΔP/P {base} -> {stiff}");
    // By name, both entries: the same car as the group.
    let named = dpp(&[
        "vehicle.tyres.running_front.stiffness_n_per_m=2.36e6",
        "vehicle.tyres.running_rear.stiffness_n_per_m=2.36e6",
    ]);
    assert_eq!(named, stiff);
    let o = run(
        d.path(),
        &[
            case,
            "--out",
            "o",
            "--set",
            "vehicle.connections.air_sprng.stiffness_n_per_m.y=1.5e5",
        ],
    );
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    for w in [
        "short.toml",
        "vehicle.connections.air_sprng",
        "did you mean `air_spring`?",
        "air_spring_front, air_spring_rear",
    ] {
        assert!(e.contains(w), "{w}: {e}");
    }
    assert!(files(&d.path().join("o")).is_empty());
}

#[test]
fn fail_on_limit_exits_3_after_writing_and_the_default_view_is_compact() {
    let d = tempfile::tempdir().unwrap();
    let case = short_case(d.path());
    let case = case.to_str().unwrap();
    let tight = "limits.bridge_vertical_deflection_span_ratio=1e6";
    // Without the flag, a failing index is a result, not an error: exit 0.
    let o = run(d.path(), &[case, "--set", tight, "--mcap", "none"]);
    let compact = text(&o.stdout);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(
        compact.contains("indices exceed their limits:"),
        "{compact}"
    );
    assert!(compact.contains("worst index of each kind"), "{compact}");
    // --all-indices prints every index: more rows than the compact view.
    let o = run(
        d.path(),
        &[case, "--set", tight, "--mcap", "none", "--all-indices"],
    );
    let full = text(&o.stdout);
    assert!(o.status.success());
    assert!(!full.contains("worst index of each kind"), "{full}");
    assert!(full.lines().count() > compact.lines().count() + 10);
    // With it: status 3 (not 1, 2 or 130), the outputs still written.
    let o = run(
        d.path(),
        &[
            case,
            "--set",
            tight,
            "--out",
            "o",
            "--mcap",
            "none",
            "--fail-on-limit",
        ],
    );
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(
        err.contains("exceed their limits (--fail-on-limit)"),
        "{err}"
    );
    assert!(d.path().join("o/summary.json").is_file());
    // Every limit met: exit 0 with the flag.
    let o = run(d.path(), &[case, "--mcap", "none", "--fail-on-limit"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(text(&o.stdout).contains("indices within their limits"));
}
