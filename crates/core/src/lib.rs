//! # monorail-vbi-core
//!
//! The engine behind `monorail-vbi`: a straddle-type monorail train crossing
//! elevated track beams (vehicle–bridge interaction).
//!
//! ## The API
//!
//! The crate root is the API the front ends (the CLI, the Python module)
//! use, and the only one with a stability promise: the items below,
//! re-exported from the modules that define them, under their own names
//! (four are renamed where the name alone would not say what it does:
//! [`run_sweep`], [`run_sweep_rows`], [`schema_text`], [`bridge_model`];
//! the envelope search is the namespace [`envelope`]). The modules
//! themselves are private to the crate. The verification suite and the
//! benchmarks reach further through [`internals`], which mirrors the module
//! tree (`internals::fe::beam::local_stiffness`) and promises nothing.
//!
//! ## The modules
//!
//! The module tree follows the model. The physics modules (`alignment`,
//! `fe`, `modal`, `vehicle`, `irregularity`, `coupling`, `integrate`,
//! `indices`) take plain, resolved inputs and know nothing of the input
//! format; `case` reads the format, validates it once and builds their
//! inputs (it depends on them, never the reverse); `io` (output formats)
//! sits beneath `simulate` and `sweep`, and `app` (the pipelines the front
//! ends call) on top. `table` (numeric CSV in, aligned text out) and
//! `suggest` ("did you mean") are leaves every layer may use.
//! `ARCHITECTURE.md` draws the graph; a unit test (`layers`) fails on an
//! import against it.
//!
//! Everything is SI inside (m, kg, s, N, rad, Pa); input keys carry their unit
//! in their name.

mod alignment;
mod app;
mod case;
mod coupling;
mod error;
mod fe;
mod indices;
mod integrate;
mod io;
mod irregularity;
mod modal;
mod simulate;
mod suggest;
mod sweep;
mod table;
mod vehicle;

pub mod internals;

// The case format's `kind`-tagged enums (`crate::tagged_enum!`).
pub(crate) use case::deser::tagged_enum;

#[cfg(test)]
mod layers;

/// Version of this crate (and of the tool), as written into outputs.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

// Errors and the exit status.
pub use error::{Error, ExitStatus, Result, error_chain};
pub use indices::IndexError;
pub use io::OutputError;
pub use io::export::{ExportError, export_csv};

// Input files: a case, a vehicle, `--set`
// overrides, the JSON Schemas and the template of `init`.
pub use app::input_schema::SchemaKind;
pub use app::input_schema::text as schema_text;
pub use app::template::{Template, TemplateBridge, TemplateVehicle, template};
pub use case::overrides::parse_set;
pub use case::vehicle::VehicleSpec;
pub use case::{Case, CaseError, Cause, read_toml_file};

// One case: the bridge and its modes, the prepared run, the run end to end
// with its MCAP log, and what it returns.
pub use app::job::{RunOutput, create_parent_dir, run_case, run_case_shared, write_summary};
pub use app::run_log::{LogLevel, RunLogOptions};
pub use fe::BridgeModel;
pub use io::mcap::LogSummary;
pub use irregularity::{ProfileSet, TrackPath, preview_range_m};
pub use modal::{ModalBasis, ModelSummary, modes_json};
pub use simulate::modes::bridge as bridge_model;
pub use simulate::modes::{BridgeModes, bridge_modes};
pub use simulate::prepare::Prepared;
pub use simulate::record::{Histories, PointRole};
pub use simulate::summary::Summary;
pub use simulate::vehicles::check_on_rigid_track;
pub use vehicle::{PassengerLoad, VehicleModel};

// Indices: comfort of a signal or of a CSV, the verdict against the limits.
pub use app::comfort::{ComfortCsv, comfort_csv};
pub use indices::iso2631::{iso2631, iso2631_window};
pub use indices::report::{failing, render_table, render_verdict};
pub use indices::sperling::sperling;
pub use indices::{Direction, IndexKind, Weighting};

// Sweeps: the grid, the options, the runner, the observer, the report, the
// rows and their statistics, the names of the files written.
pub use app::solver_runner::SolverRunner;
pub use sweep::file_names::{RESULTS_CSV, STATS_CSV};
#[cfg(feature = "progress")]
pub use sweep::progress::SweepProgress;
pub use sweep::results::toml_text;
pub use sweep::stats::statistics;
pub use sweep::test_runner;
pub use sweep::{
    CaseDone, CaseRunner, Grid, GridTable, GridTree, MAX_JOBS, McapMode, PlanSummary, Shard,
    SweepError, SweepObserver, SweepOptions, SweepReport, SweepRows, SweepState, default_out_dir,
};
pub use sweep::{run as run_sweep, run_rows as run_sweep_rows};

/// The design envelope of a grid (`docs/sweeps.md`): for every variant, the
/// intervals of one searched key in which every code limit holds, with the
/// index governing each boundary.
pub mod envelope {
    pub use crate::app::envelope::{
        ENVELOPE_CSV, ENVELOPE_JOURNAL, EvaluationJournal, Search, envelopes, header, json_rows,
        variant_axes, variant_values, write,
    };
    pub use crate::sweep::envelope::{Criterion, SearchRange};
}

// Text tables, files written whole or not at all, an MCAP log as CSV.
pub use io::atomic::{AtomicFile, write_atomic};
pub use table::text::{Align, Column, TextTable, significant, text_table};
