//! `monorail-vbi init` and `schema` (issue 15 item 10): init writes a
//! commented case that `check` and `run` accept, with its vehicle file and
//! the JSON Schemas beside it, and never overwrites (exit 2, nothing
//! written); `schema --kind` prints what `schema/` holds.

use std::path::Path;
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_monorail-vbi");

fn cli(dir: &Path, args: &[&str]) -> Output {
    Command::new(BIN)
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap()
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Every file below `dir`, relative, sorted.
fn tree(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p.strip_prefix(dir).unwrap().display().to_string());
            }
        }
    }
    out.sort();
    out
}

#[test]
fn init_writes_a_case_that_runs_and_never_overwrites() {
    let d = tempfile::tempdir().unwrap();
    let o = cli(d.path(), &["init", "new", "--bridge", "chongqing"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let new = d.path().join("new");
    assert_eq!(
        tree(&new),
        [
            "case.schema.json",
            "case.toml",
            "vehicle.schema.json",
            "vehicles/seed001_double_axle_15dof.toml"
        ]
    );
    let case = std::fs::read_to_string(new.join("case.toml")).unwrap();
    assert!(case.starts_with("#:schema ./case.schema.json\n"), "{case}");
    assert!(case.contains("vehicle_file = \"vehicles/seed001_double_axle_15dof.toml\""));
    assert!(case.contains("docs/case-format.md"));

    let o = cli(&new, &["check", "case.toml"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(text(&o.stdout).contains("valid case"));
    // Shortened (one car, 20 modes) to keep the test quick in debug.
    let o = cli(
        &new,
        &[
            "run",
            "case.toml",
            "--set",
            "train.cars=1",
            "--set",
            "modal.n_modes=20",
            "--mcap",
            "none",
            "--json",
        ],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    let s: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(s["input_hash"].is_string());

    // Again into the same directory: refused, nothing changed.
    let before: Vec<(String, Vec<u8>)> = tree(&new)
        .into_iter()
        .map(|f| {
            let bytes = std::fs::read(new.join(&f)).unwrap();
            (f, bytes)
        })
        .collect();
    let o = cli(d.path(), &["init", "new", "--bridge", "wuhu"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains("already exists"),
        "{}",
        text(&o.stderr)
    );
    let after: Vec<(String, Vec<u8>)> = tree(&new)
        .into_iter()
        .map(|f| {
            let bytes = std::fs::read(new.join(&f)).unwrap();
            (f, bytes)
        })
        .collect();
    assert_eq!(before, after);
}

#[test]
fn init_of_each_bridge_checks_and_a_file_in_the_way_is_refused() {
    let d = tempfile::tempdir().unwrap();
    for (bridge, vehicle) in [
        ("wuhu", "seed003_single_axle_13dof"),
        ("rigid", "seed003_single_axle_13dof"),
        ("chongqing", "seed000_double_axle_18dof"),
    ] {
        let o = cli(
            d.path(),
            &["init", bridge, "--bridge", bridge, "--vehicle", vehicle],
        );
        assert!(o.status.success(), "{bridge}: {}", text(&o.stderr));
        let o = cli(&d.path().join(bridge), &["check", "case.toml"]);
        assert!(o.status.success(), "{bridge}: {}", text(&o.stderr));
    }
    std::fs::write(d.path().join("file"), "x").unwrap();
    let o = cli(d.path(), &["init", "file"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("not a directory"),
        "{}",
        text(&o.stderr)
    );
}

#[test]
fn schema_prints_the_shipped_schema_files() {
    let d = tempfile::tempdir().unwrap();
    let schema_dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../schema");
    for kind in ["case", "vehicle", "grid"] {
        let o = cli(d.path(), &["schema", "--kind", kind]);
        assert!(o.status.success(), "{}", text(&o.stderr));
        let shipped = std::fs::read(schema_dir.join(format!("{kind}.schema.json"))).unwrap();
        assert!(
            o.stdout == shipped,
            "schema/{kind}.schema.json differs from `schema --kind {kind}`"
        );
    }
    let o = cli(d.path(), &["schema", "--kind", "cases"]);
    assert_eq!(o.status.code(), Some(2));
}
