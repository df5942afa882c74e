//! Quiet defaults (issue 15 item 13): the shipped cases and benchmarks run
//! with no warning but the documented one (docs/outputs.md, "Warnings"),
//! asserted by exact list, and a sweep keeps each case's warnings in its
//! manifest entry. The two bridge cases run shortened (one car, 20 modes)
//! to keep the test quick in debug; their warning is the same.

mod common;

use common::cases_dir;
use std::path::Path;
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_monorail-vbi");

/// The one warning the shipped cases give, as it starts and ends.
const TENSILE: (&str, &str) = (
    "tyre forces become tensile on 1 of 1 cars (up to ",
    "docs/outputs.md, \"Warnings\")",
);

fn cli(dir: &Path, args: &[&str]) -> Output {
    Command::new(BIN)
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap()
}

fn warnings_of(o: &Output) -> Vec<String> {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    s["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap().to_string())
        .collect()
}

#[test]
fn shipped_cases_warn_only_as_documented() {
    let d = tempfile::tempdir().unwrap();
    let short = ["--set", "train.cars=1", "--set", "modal.n_modes=20"];
    // (case, shortened, expected warnings as (start, end))
    type Expected<'a> = &'a [(&'a str, &'a str)];
    let cases: [(&str, bool, Expected); 5] = [
        // Chongqing's AAR 6 acts on the running surfaces only (seed 001's
        // reading): no guide tyre answers a side-face alignment, every tyre
        // keeps ≥ +3.9 kN (docs/validation.md, "Where the AAR profile acts
        // on Chongqing"), so it warns of nothing; with the profile on all
        // six faces it warned TENSILE (tests/shipped_roughness.rs).
        ("chongqing-pc-22m.toml", true, &[]),
        ("wuhu-composite-28.71m.toml", true, &[TENSILE]),
        ("seed004-car-alone.toml", false, &[]),
        ("benchmarks/moving-force-ss-beam.toml", false, &[]),
        ("benchmarks/yang-yau-sprung-mass.toml", false, &[]),
    ];
    for (name, shortened, expected) in cases {
        let path = cases_dir().join(name);
        let mut args = vec!["run", path.to_str().unwrap(), "--json", "--mcap", "none"];
        if shortened {
            args.extend(short);
        }
        let w = warnings_of(&cli(d.path(), &args));
        assert_eq!(w.len(), expected.len(), "{name}: {w:#?}");
        for (w, (start, end)) in w.iter().zip(expected) {
            assert!(w.starts_with(start) && w.ends_with(end), "{name}: {w}");
        }
    }
    // The modes-only benchmark: `modes` warns of nothing.
    let path = cases_dir().join("benchmarks/ss-beam-22m.toml");
    let w = warnings_of(&cli(d.path(), &["modes", path.to_str().unwrap(), "--json"]));
    assert!(w.is_empty(), "{w:?}");
}

#[test]
fn a_sweep_keeps_each_cases_warnings_in_its_manifest() {
    let d = tempfile::tempdir().unwrap();
    // A case that warns: the short Chongqing case with its profile on all
    // six faces (tensile guide tyres).
    std::fs::write(
        d.path().join("short.toml"),
        common::on_all_six_faces(&common::short_chongqing_toml()),
    )
    .unwrap();
    std::fs::write(
        d.path().join("grid.toml"),
        "base_case = \"short.toml\"\n[axes]\ntrain.speed_kmh = [60.0]\n",
    )
    .unwrap();
    // The sweep (with `extra` options) and the manifest it leaves.
    let sweep = |extra: &[&str]| -> serde_json::Value {
        let mut args = vec![
            "sweep",
            "grid.toml",
            "--out",
            "o",
            "--mcap",
            "none",
            "--quiet",
        ];
        args.extend_from_slice(extra);
        let o = cli(d.path(), &args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_str(&std::fs::read_to_string(d.path().join("o/manifest.json")).unwrap())
            .unwrap()
    };
    let first = sweep(&[]);
    let w = first["cases"][0]["warnings"]
        .as_array()
        .expect("the case's warnings");
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(w[0].as_str().unwrap().starts_with(TENSILE.0), "{w:?}");
    // Resumed, the case is not run again and keeps its warnings (they are
    // read back from the journal).
    let m = sweep(&["--resume"]);
    assert_eq!(m["cases"][0]["resumed"], true, "{}", m["cases"][0]);
    assert_eq!(
        m["cases"][0]["warnings"].as_array(),
        Some(w),
        "after --resume"
    );
}
