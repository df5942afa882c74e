//! Helpers of the sweep's unit tests: a directory with a base case.

use super::error::SweepError;
use super::grid::Grid;
use std::path::Path;

/// The base case of the sweep tests: the minimal bridge with two 22 m
/// spans, and a train.
pub(crate) fn base_toml() -> String {
    let bridge = crate::case::bridge::MINIMAL_BRIDGE_TOML
        .replace("spans_m = [22.0]", "spans_m = [22.0, 22.0]");
    format!("title = \"base\"\n{bridge}\n[train]\nspeed_kmh = 60\n")
}

/// A temporary directory holding `base.toml`.
pub(crate) struct Dir(tempfile::TempDir);

impl Dir {
    pub(crate) fn new() -> Dir {
        let d = tempfile::tempdir().unwrap();
        std::fs::write(d.path().join("base.toml"), base_toml()).unwrap();
        Dir(d)
    }

    pub(crate) fn path(&self) -> &Path {
        self.0.path()
    }

    /// The grid `base_case = "base.toml"` + `body`, every point validated.
    pub(crate) fn grid(&self, body: &str) -> Result<Grid, SweepError> {
        let text = format!("base_case = \"base.toml\"\n{body}");
        let g = Grid::from_toml_str(&text, "grid.toml", self.path())?;
        g.validate()?;
        Ok(g)
    }
}
