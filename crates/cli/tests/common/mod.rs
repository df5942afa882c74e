//! Helpers shared by the CLI's integration tests (each test file includes
//! this module with `mod common;` and uses what it needs).
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// The shipped `cases/` directory.
pub fn cases_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../cases")
}

/// The shipped Chongqing case cut down to one car and 20 modes, its vehicle
/// file by absolute path (so that the copy can live in a temporary
/// directory).
pub fn short_chongqing_toml() -> String {
    let src = std::fs::read_to_string(cases_dir().join("chongqing-pc-22m.toml")).unwrap();
    let vehicles = cases_dir().join("vehicles");
    let out = src
        .replace(
            "vehicle_file = \"vehicles/",
            &format!("vehicle_file = \"{}/", vehicles.display()),
        )
        .replace("cars = 4", "cars = 1")
        .replace("n_modes = 200", "n_modes = 20");
    assert!(out.contains("cars = 1") && out.contains("n_modes = 20"));
    out
}

/// A Chongqing case text with its AAR profile on all six surfaces (running,
/// guide and stabilizing faces) instead of the shipped running surfaces
/// only: the guide tyres then go tensile (docs/validation.md, "Where the AAR
/// profile acts on Chongqing").
pub fn on_all_six_faces(toml: &str) -> String {
    let line = "paths = [\"running_left\", \"running_right\"]\n";
    assert!(toml.contains(line), "the Chongqing case names its paths");
    toml.replace(line, "")
}

/// Where `scripts/test.sh` collects MCAP files for the Python and Node
/// readers: `$MONORAIL_MCAP_SAMPLES`, else `<target>/mcap-samples`.
pub fn samples_dir() -> PathBuf {
    let dir = std::env::var_os("MONORAIL_MCAP_SAMPLES")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_TARGET_TMPDIR")).join("../mcap-samples"));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
