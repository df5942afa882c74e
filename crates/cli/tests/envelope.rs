//! `monorail-vbi envelope`: bad searches are input errors (exit status 2,
//! naming the problem, nothing written), and a real search writes
//! `envelope.csv` with one row per passing interval.

use std::path::Path;
use std::process::{Command, Output};

fn run(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_monorail-vbi"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("the binary runs")
}

/// A grid over the minimal bridge under a moving force (fast runs).
fn grid(dir: &Path) {
    let bridge = monorail_vbi_core::case::bridge::MINIMAL_BRIDGE_TOML;
    let vehicle = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../cases/vehicles/seed003_single_axle_13dof.toml");
    let case = format!(
        "{bridge}\n[train]\nspeed_kmh = 60\nvehicle_file = {:?}\n[damping]\nkind = \"constant\"\nratio = 0.02\n[solver]\nfidelity = \"force\"\n[limits]\nimpact_coefficient = 1.02\n",
        vehicle.display().to_string()
    );
    std::fs::write(dir.join("base.toml"), case).unwrap();
    std::fs::write(
        dir.join("grid.toml"),
        "base_case = \"base.toml\"\n[axes]\ndamping.ratio = [0.01, 0.05]\n",
    )
    .unwrap();
}

#[test]
fn bad_searches_are_input_errors_that_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    grid(dir.path());
    for (search, want) in [
        ("train.speed_kmh=120..20", "empty"),
        ("train.speed_kmh", "KEY=LO..HI"),
        ("train.speed_kmhh=20..120", "did you mean"),
        ("train.vehicle_file=1..2", "train.vehicle_file"),
        ("damping.ratio=0.01..0.1", "axis of the grid"),
    ] {
        let out = run(dir.path(), &["envelope", "grid.toml", "--search", search]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{search}: {err}");
        assert!(err.contains(want), "{search}: {err}");
        assert!(!dir.path().join("grid.envelope").exists(), "{search}");
    }
}

/// Searches the grid of a fresh directory on `jobs` threads: envelope.csv.
fn search(jobs: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    grid(dir.path());
    let args = [
        "envelope",
        "grid.toml",
        "--search",
        "train.speed_kmh=20..200",
        "--step",
        "30",
        "--jobs",
        jobs,
    ];
    let out = run(dir.path(), &args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::read_to_string(dir.path().join("grid.envelope/envelope.csv")).unwrap()
}

#[test]
fn a_search_writes_one_row_per_passing_interval() {
    let csv = search("2");
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "variant,damping.ratio,interval,from,from_governing,to,to_governing,to_failing_value,to_margin,runs,status,error"
    );
    let rows: Vec<&str> = lines.collect();
    assert!(rows.iter().any(|r| r.starts_with("0,0.01,")), "{csv}");
    assert!(rows.iter().any(|r| r.starts_with("1,0.05,")), "{csv}");
    assert!(
        rows.iter()
            .all(|r| r.ends_with(",ok,") || r.ends_with(",none-passes,")),
        "{csv}"
    );
    // The same with one thread, byte for byte.
    assert_eq!(search("1"), csv);
}
