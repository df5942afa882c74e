//! The application layer: the pipelines the front ends (the CLI and the
//! Python module) call, assembled from the layers below.
//!
//! * [`job`]: one case end to end: prepare, run, summarize, and optionally
//!   stream an MCAP log and write `summary.json` (`run`, each sweep case,
//!   Python `run()`).
//! * [`run_log`]: a run streamed into an MCAP file, the adapter from
//!   [`crate::simulate`]'s frames to [`crate::io`]'s writers.
//! * [`solver_runner`]: the sweep's [`crate::sweep::CaseRunner`] of the
//!   coupled solver, a [`job`] turned into a results row.
//! * [`comfort`]: comfort indices of the columns of a CSV file (`comfort`,
//!   Python `comfort_csv()`).
//! * [`input_schema`]: the JSON Schemas of the case, vehicle and grid files
//!   (`schema`); [`template`]: a new case from a shipped one (`init`).
//! * [`mcap_example`]: a synthetic MCAP log with every topic, for the
//!   readers' tests and the write benchmark.
//!
//! It sits on top: `app` uses [`crate::sweep`], [`crate::simulate`],
//! [`crate::io`] and the model layers; none of them uses `app`. So `io` stays
//! a leaf of format writers that knows no simulation, and `sweep` runs any
//! [`crate::sweep::CaseRunner`] without knowing the solver.

pub mod comfort;
pub mod envelope;
pub mod input_schema;
pub mod job;
pub mod mcap_example;
pub mod run_log;
pub mod solver_runner;
pub mod template;
