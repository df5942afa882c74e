//! The case format (TOML): serde input types, loading with includes,
//! dotted-path overrides, validation, and the translation of each table
//! into the plain input of its physics module ([`build`]).
//!
//! One module per table: [`materials`], [`sections`], [`bridge`],
//! [`modal`], [`damping`], [`train`], [`vehicle`],
//! [`irregularity`], [`solver`], [`output`], [`limits`]. The larger ones
//! keep their serde types (`spec`), the checks made when a case is read
//! (`validate`) and the translation into physics inputs (`resolve`) apart.
//! `case` depends on the physics modules, never the reverse.
//!
//! A [`Case`] keeps both the typed [`CaseSpec`] and the *resolved* TOML tree
//! it came from (includes inlined, relative paths made absolute), so that a
//! case can be overridden by key path, hashed, written back with
//! [`Case::to_toml`] and re-read anywhere with the same result.
//!
//! Key names carry their unit (`speed_kmh`, `length_m`); unknown keys are
//! errors with a "did you mean" suggestion. `docs/case-format.md` documents
//! every key.

pub mod bounds;
pub mod bridge;
pub mod build;
pub mod damping;
#[doc(hidden)]
pub mod deser;
mod error;
pub mod file_kind;
pub mod irregularity;
pub mod json_schema;
pub mod limits;
mod load;
pub mod materials;
pub mod modal;
pub mod output;
pub mod overrides;
pub mod rigid_track;
pub mod sections;
pub mod solver;
// "Did you mean" lives beneath every layer (a measured CSV's header uses it
// too); the case format's modules reach it as `case::suggest`.
pub(crate) use crate::suggest;
pub mod train;
pub mod validate;
pub mod vehicle;

pub use error::{CaseError, Cause};
pub use load::{hash_table, read_toml_file};
pub use validate::Validator;

use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The current (and only) case format version.
pub const SCHEMA_VERSION: u32 = 1;

/// Longest `title`, characters (a 300 MB title took 4 GB).
pub const MAX_TITLE_CHARS: usize = 1000;

/// A whole case as written in a TOML file.
#[derive(Debug, Clone, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CaseSpec {
    /// Format version; `1` (default `1`).
    #[serde(default = "default_schema_version")]
    pub schema_version: u32,
    /// Free-text title shown in summaries (default empty).
    #[serde(default)]
    pub title: String,
    /// Named materials referenced by sections.
    #[serde(default)]
    pub materials: BTreeMap<String, materials::MaterialSpec>,
    /// Named cross-sections referenced by the bridge members.
    #[serde(default)]
    pub sections: BTreeMap<String, sections::SectionSpec>,
    /// The bridge: spans, track beams, bearings, piers, cross-beams, mesh.
    /// A case has a bridge or a rigid track.
    #[serde(default)]
    pub bridge: Option<bridge::BridgeSpec>,
    /// A rigid track instead of a bridge (vehicle-only runs).
    #[serde(default)]
    pub rigid_track: Option<rigid_track::RigidTrackSpec>,
    /// Modal reduction: modes to keep.
    #[serde(default)]
    pub modal: modal::ModalSpec,
    /// Bridge damping model.
    #[serde(default)]
    pub damping: damping::DampingSpec,
    /// The train (cars, speed, load); required by `run` and `sweep`.
    #[serde(default)]
    pub train: Option<train::TrainSpec>,
    /// The vehicle (one car), inline or resolved from `train.vehicle_file`.
    #[serde(default)]
    #[schemars(schema_with = "json_schema::case_vehicle")]
    pub vehicle: Option<vehicle::VehicleSpec>,
    /// Running-surface irregularity (default: none).
    #[serde(default)]
    pub irregularity: irregularity::IrregularitySpec,
    /// Solver settings: fidelity, scheme, time step, window.
    #[serde(default)]
    pub solver: solver::SolverSpec,
    /// Observation points and recording.
    #[serde(default)]
    pub output: output::OutputSpec,
    /// Overrides of the index limits (default: the seed limits).
    #[serde(default)]
    pub limits: limits::LimitsSpec,
}

fn default_schema_version() -> u32 {
    SCHEMA_VERSION
}

impl CaseSpec {
    /// Length of the judged track, m: the bridge's spans, or the rigid
    /// track's `length_m`.
    pub fn track_length_m(&self) -> f64 {
        match (&self.bridge, &self.rigid_track) {
            (Some(b), _) => b.total_length_m(),
            (None, Some(r)) => r.length_m,
            (None, None) => 0.0,
        }
    }

    /// Semantic checks that serde cannot express (ranges, references).
    pub fn validate(&self, v: &Validator<'_>) -> Result<(), CaseError> {
        v.check(
            self.schema_version == SCHEMA_VERSION,
            "schema_version",
            self.schema_version,
            format!("this version of monorail-vbi reads schema_version = {SCHEMA_VERSION}"),
        )?;
        v.check(
            self.title.chars().count() <= MAX_TITLE_CHARS,
            "title",
            format!("a text of {} characters", self.title.chars().count()),
            format!("must be at most {MAX_TITLE_CHARS} characters"),
        )?;
        match (&self.bridge, &self.rigid_track) {
            (Some(_), Some(_)) => {
                return Err(v.error(
                    "rigid_track",
                    "{…}",
                    "a case has either a [bridge] or a [rigid_track], not both",
                ));
            }
            (None, None) => {
                return Err(CaseError::Type {
                    file: v.file.to_string(),
                    path: "bridge".into(),
                    message: "this required table is missing: describe the bridge in [bridge], or give [rigid_track] (length_m) to run the cars on a rigid track".into(),
                });
            }
            (None, Some(r)) => r.validate(v, "rigid_track")?,
            (Some(_), None) => {}
        }
        materials::validate(self, v)?;
        sections::validate(self, v)?;
        bridge::validate(self, v)?;
        modal::validate(&self.modal, v)?;
        damping::validate(&self.damping, v)?;
        if let Some(t) = &self.train {
            t.validate(v, "train")?;
        }
        if let Some(veh) = &self.vehicle {
            veh.validate(v, "vehicle")?;
        }
        self.solver.validate(v, "solver")?;
        self.output.validate(v, "output")?;
        self.irregularity.validate(v, "irregularity")?;
        self.limits.validate(v, "limits")?;
        Ok(())
    }
}

/// A validated case together with its resolved TOML tree.
#[derive(Debug, Clone)]
pub struct Case {
    spec: CaseSpec,
    /// The tree as written (before includes), where overrides apply.
    raw: toml::Table,
    /// The resolved tree.
    tree: toml::Table,
    label: String,
    base_dir: PathBuf,
}

impl Case {
    /// Reads, resolves and validates a case file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Case, CaseError> {
        let path = path.as_ref();
        let label = path.display().to_string();
        let tree = read_toml_file(path, &label)?;
        let base = path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("."));
        Self::from_tree(tree, &label, &base)
    }

    /// Parses, resolves and validates a case given as TOML text; relative
    /// paths inside it are taken relative to `base_dir`.
    pub fn from_toml_str(
        text: &str,
        label: &str,
        base_dir: impl AsRef<Path>,
    ) -> Result<Case, CaseError> {
        let tree = load::parse_toml(text, label)?;
        Self::from_tree(tree, label, base_dir.as_ref())
    }

    /// Resolves includes in `tree`, deserializes and validates it.
    pub fn from_tree(raw: toml::Table, label: &str, base_dir: &Path) -> Result<Case, CaseError> {
        file_kind::FileKind::expect(&raw, file_kind::FileKind::Case, label)?;
        let tree = load::resolve_includes(raw.clone(), label, base_dir)?;
        let spec: CaseSpec = deser::from_value(toml::Value::Table(tree.clone()), label, "")?;
        spec.validate(&Validator::new(label))?;
        Ok(Case {
            spec,
            raw,
            tree,
            label: label.to_string(),
            base_dir: base_dir.to_path_buf(),
        })
    }

    /// A copy with `overrides` (dotted key path, value) applied, re-validated.
    /// Errors name the overridden key. Vehicle parts are addressed by name or
    /// group (`vehicle.tyres.guide.preload_n`); names are applied after
    /// groups, so a name holds where both set a key ([`overrides::set_paths`]).
    pub fn with_overrides<'a>(
        &self,
        overrides: impl IntoIterator<Item = (&'a str, toml::Value)>,
    ) -> Result<Case, CaseError> {
        // Overrides apply to the tree as written, so that overriding an
        // include (`train.vehicle_file`) re-resolves it.
        let mut tree = self.raw.clone();
        let applied = overrides::set_paths(&mut tree, overrides, &self.label)?;
        let label = if applied.is_empty() {
            self.label.clone()
        } else {
            format!("{} (with overrides: {})", self.label, applied.join(", "))
        };
        let mut case = Self::from_tree(tree, &label, &self.base_dir)?;
        case.label = self.label.clone();
        Ok(case)
    }

    /// The value at the dotted key path `path` of the resolved case
    /// (includes inlined, so an include key such as `train.vehicle_file` is
    /// gone and gives `Ok(None)`): `Ok(None)` when the format has the key but the
    /// case does not set it (defaults are not filled in). A key the format
    /// does not have is [`CaseError::UnknownKey`] with "did you mean", the
    /// error [`Case::with_overrides`] gives for it; a malformed path is
    /// [`CaseError::Type`].
    pub fn get(&self, path: &str) -> Result<Option<&toml::Value>, CaseError> {
        overrides::parse_path(path).map_err(|message| CaseError::Type {
            file: self.label.clone(),
            path: path.to_string(),
            message,
        })?;
        if let Some(v) = overrides::get_path(&self.tree, path) {
            return Ok(Some(v));
        }
        // Unset: whether the format knows the key is what the deserializer
        // says when the key is set (to any value: a wrong type or range
        // still names a key it knows).
        match self.with_overrides([(path, toml::Value::Boolean(false))]) {
            Err(e @ CaseError::UnknownKey { .. }) => Err(e),
            _ => Ok(None),
        }
    }

    /// The input hash of this case with `overrides` applied, without the
    /// typed and semantic checks: it identifies a grid point whose
    /// combination of values the case rejects (a sweep records such a point
    /// as a failed case). Errors are those of the key paths and includes.
    pub fn input_hash_with_overrides<'a>(
        &self,
        overrides: impl IntoIterator<Item = (&'a str, toml::Value)>,
    ) -> Result<String, CaseError> {
        let mut tree = self.raw.clone();
        overrides::set_paths(&mut tree, overrides, &self.label)?;
        let tree = load::resolve_includes(tree, &self.label, &self.base_dir)?;
        Ok(load::hash_table(&tree))
    }

    /// The typed, validated spec.
    pub fn spec(&self) -> &CaseSpec {
        &self.spec
    }

    /// The resolved TOML tree (includes inlined).
    pub fn tree(&self) -> &toml::Table {
        &self.tree
    }

    /// The same case under another source label.
    pub fn with_label(mut self, label: &str) -> Case {
        self.label = label.to_string();
        self
    }

    /// The source label used in error messages (the path as given).
    pub fn label(&self) -> &str {
        &self.label
    }

    /// Directory against which relative paths in the case are resolved.
    pub fn base_dir(&self) -> &Path {
        &self.base_dir
    }

    /// The resolved case as self-contained TOML text.
    pub fn to_toml(&self) -> String {
        toml::to_string(&self.tree).unwrap_or_default()
    }

    /// A stable hash (SHA-256, hex) of the resolved case, independent of key
    /// order and formatting in the source.
    pub fn input_hash(&self) -> String {
        hash_table(&self.tree)
    }

    /// A validator reporting against this case's file.
    pub fn validator(&self) -> Validator<'_> {
        Validator::new(&self.label)
    }
}

#[cfg(test)]
mod get_tests {
    use super::*;

    fn quickstart_base() -> Case {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../cases");
        Case::from_file(dir.join("chongqing-pc-22m.toml")).unwrap()
    }

    #[test]
    fn get_tells_a_set_key_an_unset_key_and_a_typo_apart() {
        let case = quickstart_base();
        assert_eq!(
            case.get("train.speed_kmh").unwrap(),
            Some(&toml::Value::Float(60.0))
        );
        // The included vehicle file is inlined in the resolved tree.
        assert_eq!(case.get("train.vehicle_file").unwrap(), None);
        assert!(case.get("vehicle.name").unwrap().is_some());
        // Known to the format, not set by this case.
        assert_eq!(case.get("train.car_gap_m").unwrap(), None);
        assert_eq!(case.get("solver.dt_s").unwrap(), None);
        let e = case.get("train.speed_kmhh").unwrap_err();
        assert!(
            matches!(&e, CaseError::UnknownKey { suggestion: Some(s), .. } if s == "speed_kmh"),
            "{e}"
        );
        assert!(e.to_string().contains("did you mean `speed_kmh`"), "{e}");
        let e = case.get("trian.cars").unwrap_err();
        assert!(matches!(&e, CaseError::UnknownKey { suggestion: Some(s), .. } if s == "train"));
        assert!(matches!(
            case.get("train..cars"),
            Err(CaseError::Type { .. })
        ));
    }
}
