//! JSON Schemas (draft 7) of the input files — case, vehicle, grid —
//! generated from the serde types that read them (`schemars`: each spec
//! type derives `JsonSchema` beside `Deserialize`, its doc comments become
//! the descriptions; [`crate::case::json_schema`] has the helpers), so that
//! an editor (Taplo / Even Better TOML, through a `#:schema` line or
//! `.taplo.toml`) completes and checks the keys. `monorail-vbi schema
//! --kind …` prints them; `schema/` ships them, and a test keeps both equal
//! and validates every shipped file against them.
//!
//! A schema checks the shape: keys, types, enumerations, required keys.
//! The ranges and cross-references (`case::bounds`, the `validate` checks)
//! are the reader's, which remains the authority. Where the format is
//! more than its types, the schema is looser, never stricter:
//! - in a case, `[vehicle]` is a whole vehicle, or (beside
//!   `train.vehicle_file`) any table of keys patching the file's;
//! - in a grid, `[axes]` is a tree of key paths whose leaves are lists or
//!   range tables: the key paths and values are not checked against the
//!   case (a sweep checks every point before anything runs).

use crate::case::CaseSpec;
use crate::case::vehicle::VehicleSpec;
use crate::sweep::grid::GridSpec;
use schemars::Schema;
use schemars::generate::SchemaSettings;

/// An input file with a schema.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SchemaKind {
    /// A case file.
    Case,
    /// A vehicle file.
    Vehicle,
    /// A sweep grid file.
    Grid,
}

impl SchemaKind {
    /// Every kind.
    pub const ALL: [SchemaKind; 3] = [SchemaKind::Case, SchemaKind::Vehicle, SchemaKind::Grid];

    /// The kind's name (`case`, `vehicle`, `grid`).
    pub fn name(self) -> &'static str {
        match self {
            SchemaKind::Case => "case",
            SchemaKind::Vehicle => "vehicle",
            SchemaKind::Grid => "grid",
        }
    }

    /// The file name of its schema in `schema/` (`case.schema.json`).
    pub fn file_name(self) -> String {
        format!("{}.schema.json", self.name())
    }
}

/// The schema of `kind`.
pub fn schema(kind: SchemaKind) -> Schema {
    let generator = SchemaSettings::draft07().into_generator();
    let mut s = match kind {
        SchemaKind::Case => generator.into_root_schema_for::<CaseSpec>(),
        SchemaKind::Vehicle => generator.into_root_schema_for::<VehicleSpec>(),
        SchemaKind::Grid => generator.into_root_schema_for::<GridSpec>(),
    };
    s.insert(
        "title".into(),
        format!("monorail-vbi {} file", kind.name()).into(),
    );
    s
}

/// The schema of `kind` as the text `schema/` holds: pretty JSON, one
/// final newline.
pub fn text(kind: SchemaKind) -> String {
    let mut t = serde_json::to_string_pretty(&schema(kind)).unwrap_or_default();
    t.push('\n');
    t
}
