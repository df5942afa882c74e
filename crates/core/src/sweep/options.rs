//! How a sweep runs: its options, the MCAP mode and the default output
//! directory.

use super::runner::McapLevel;
use super::shard::Shard;
use std::path::{Path, PathBuf};
use std::str::FromStr;

/// Which MCAP file each case gets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum McapMode {
    /// No MCAP files.
    None,
    /// One [`McapLevel::Summary`] file per case (the default: a few kilobytes
    /// per case, so every case of a large sweep keeps its resolved case and
    /// indices in a file Foxglove opens; `full` time histories are megabytes
    /// per case and meant for the cases one looks at).
    #[default]
    Summary,
    /// One [`McapLevel::Full`] file per case.
    Full,
}

impl McapMode {
    /// The name on the command line and in the manifest.
    pub fn name(self) -> &'static str {
        match self {
            McapMode::None => "none",
            McapMode::Summary => "summary",
            McapMode::Full => "full",
        }
    }

    /// The level asked of the runner, if any.
    pub fn level(self) -> Option<McapLevel> {
        match self {
            McapMode::None => None,
            McapMode::Summary => Some(McapLevel::Summary),
            McapMode::Full => Some(McapLevel::Full),
        }
    }
}

impl FromStr for McapMode {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "none" => Ok(McapMode::None),
            "summary" => Ok(McapMode::Summary),
            "full" => Ok(McapMode::Full),
            other => Err(format!("`{other}`: expected none, summary or full")),
        }
    }
}

/// How a sweep runs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SweepOptions {
    /// Output directory (created if missing).
    pub out_dir: PathBuf,
    /// Worker threads; 0 (the default) for all cores.
    pub jobs: usize,
    /// MCAP files per case (default [`McapMode::Summary`]).
    pub mcap: McapMode,
    /// Continue the sweep in `out_dir`, skipping the cases its journal holds
    /// with the same input hash, tool version and MCAP level (default off:
    /// an `out_dir` that holds a sweep is then an error).
    pub resume: bool,
    /// With `resume`, run failed cases again (default off: a failure is a
    /// result, and the solver is deterministic).
    pub retry_failed: bool,
    /// The part of the grid to run (default all).
    pub shard: Shard,
}

impl SweepOptions {
    /// Defaults, writing into `out_dir`.
    pub fn new(out_dir: impl Into<PathBuf>) -> Self {
        SweepOptions {
            out_dir: out_dir.into(),
            jobs: 0,
            mcap: McapMode::default(),
            resume: false,
            retry_failed: false,
            shard: Shard::ALL,
        }
    }
}

/// The default output directory of a grid file: beside it, named after it
/// (`studies/speed.toml` → `studies/speed`), with `.shard-i-of-n` appended
/// for a shard other than the whole grid (each shard needs a directory of
/// its own).
pub fn default_out_dir(grid_file: &Path, shard: Shard) -> PathBuf {
    let stem = grid_file
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "sweep".to_string());
    let same_as_file = grid_file.extension().is_none();
    let mut name = if same_as_file {
        format!("{stem}.out")
    } else {
        stem
    };
    if !shard.is_all() {
        name.push_str(&format!(".shard-{}-of-{}", shard.index(), shard.count()));
    }
    grid_file.with_file_name(name)
}
