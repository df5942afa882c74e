//! # monorail-vbi-core
//!
//! The engine behind `monorail-vbi`: a straddle-type monorail train crossing
//! elevated track beams (vehicle–bridge interaction).
//!
//! The module tree follows the model. The physics modules ([`alignment`], [`fe`],
//! [`modal`], [`vehicle`], [`irregularity`], [`coupling`], [`integrate`],
//! [`indices`]) take plain, resolved inputs and know nothing of the input
//! format; [`case`] reads the format, validates it once and builds their
//! inputs (it depends on them, never the reverse); [`io`] (output formats)
//! sits beneath [`simulate`] and [`sweep`], and [`app`] (the pipelines the
//! front ends call) on top. [`table`] (numeric CSV in, aligned text out) and
//! [`suggest`] ("did you mean") are leaves every layer may use.
//! `ARCHITECTURE.md` draws the graph; a unit test (`layers`) fails on an
//! import against it.
//!
//! Everything is SI inside (m, kg, s, N, rad, Pa); input keys carry their unit
//! in their name.

pub mod alignment;
pub mod app;
pub mod case;
pub mod coupling;
pub mod error;
pub mod fe;
pub mod indices;
pub mod integrate;
pub mod io;
pub mod irregularity;
pub mod modal;
pub mod simulate;
pub mod suggest;
pub mod sweep;
pub mod table;
pub mod vehicle;

#[cfg(test)]
mod layers;

pub use error::{Error, ExitStatus, Result};

/// Version of this crate (and of the tool), as written into outputs.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
