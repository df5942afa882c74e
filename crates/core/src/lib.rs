//! # monorail-vbi-core
//!
//! The engine behind `monorail-vbi`: a straddle-type monorail train crossing
//! elevated track beams (vehicle–bridge interaction).
//!
//! The module tree follows the model. The physics modules ([`fe`],
//! [`modal`], [`vehicle`], [`irregularity`], [`coupling`], [`integrate`],
//! [`indices`]) take plain, resolved inputs and know nothing of the input
//! format; [`case`] reads the format, validates it once and builds their
//! inputs (it depends on them, never the reverse); [`simulate`], [`io`] and
//! [`sweep`] sit on top.
//!
//! Everything is SI inside (m, kg, s, N, rad, Pa); input keys carry their unit
//! in their name.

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
pub mod sweep;
pub mod vehicle;

pub use error::{Error, Result};

/// Version of this crate (and of the tool), as written into outputs.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
