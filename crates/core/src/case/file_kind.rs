//! What a TOML input file is — a case, a sweep grid or a vehicle — told by
//! its top-level keys, so that a file given to the wrong reader is refused
//! with what it is and what reads it, not with a list of unknown keys.

use super::CaseError;

/// The kind of an input file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    /// A case: `[bridge]` or `[rigid_track]`, `[train]`.
    Case,
    /// A sweep grid: `base_case` and `[axes]`.
    Grid,
    /// A vehicle: a top-level `[bodies]` table.
    Vehicle,
    /// None of these keys: left to the reader's own checks.
    Unknown,
}

impl FileKind {
    /// The kind of a parsed file.
    pub fn of(tree: &toml::Table) -> FileKind {
        let has = |k: &str| tree.contains_key(k);
        if has("bodies") {
            FileKind::Vehicle
        } else if has("axes") || has("base_case") {
            FileKind::Grid
        } else if has("bridge") || has("rigid_track") || has("train") {
            FileKind::Case
        } else {
            FileKind::Unknown
        }
    }

    /// What the file is and what reads it.
    fn describe(self) -> &'static str {
        match self {
            FileKind::Case => {
                "this is a case file (`[bridge]`/`[rigid_track]`, `[train]`), not a sweep grid: run it with `run` (Python `mv.run`); a grid has `base_case` and `[axes]`"
            }
            FileKind::Grid => {
                "this is a sweep grid file (`base_case`, `[axes]`), not a case: run it with `sweep` (Python `mv.sweep`)"
            }
            FileKind::Vehicle => {
                "this is a vehicle file (top-level `[bodies]`), not a case: name it in a case as `train.vehicle_file`, or validate it with `check`"
            }
            FileKind::Unknown => "",
        }
    }

    /// An error unless `tree` is of kind `want` (or [`FileKind::Unknown`],
    /// which the reader's own checks report).
    pub fn expect(tree: &toml::Table, want: FileKind, file: &str) -> Result<(), CaseError> {
        match FileKind::of(tree) {
            k if k == want || k == FileKind::Unknown => Ok(()),
            k => Err(CaseError::WrongKind {
                file: file.to_string(),
                message: k.describe().to_string(),
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tree(text: &str) -> toml::Table {
        text.parse().unwrap()
    }

    #[test]
    fn kinds_are_told_by_top_level_keys() {
        let grid = tree("base_case = \"c.toml\"\n[axes]\n\"train.speed_kmh\" = [40]\n");
        let case = tree("[train]\nspeed_kmh = 60\n[bridge]\nspans_m = [22]\n");
        let vehicle = tree("[bodies.body]\nmass_kg = 1\n");
        assert_eq!(FileKind::of(&grid), FileKind::Grid);
        assert_eq!(FileKind::of(&case), FileKind::Case);
        assert_eq!(FileKind::of(&vehicle), FileKind::Vehicle);
        assert_eq!(FileKind::of(&tree("title = \"x\"")), FileKind::Unknown);
        let e = FileKind::expect(&grid, FileKind::Case, "g.toml").unwrap_err();
        assert_eq!(
            e.to_string(),
            "g.toml: this is a sweep grid file (`base_case`, `[axes]`), not a case: run it with `sweep` (Python `mv.sweep`)"
        );
        assert!(
            FileKind::expect(&case, FileKind::Grid, "c.toml")
                .unwrap_err()
                .to_string()
                .contains("run it with `run`")
        );
        assert!(
            FileKind::expect(&vehicle, FileKind::Case, "v.toml")
                .unwrap_err()
                .to_string()
                .contains("vehicle file")
        );
        assert!(FileKind::expect(&case, FileKind::Case, "c.toml").is_ok());
        assert!(FileKind::expect(&tree("x = 1"), FileKind::Grid, "x.toml").is_ok());
    }
}
