//! Output formats: MCAP logs for Foxglove, their message schemas, and the
//! one atomic-file writer every output goes through.
//!
//! [`mcap`] streams time histories to an MCAP file as they are computed
//! (JSON messages with `jsonschema` schemas), [`schema`] describes the flat
//! numeric messages and generates their JSON Schemas, [`foxglove`] has the
//! `foxglove.SceneUpdate` types and the builders that draw the bridge and the
//! train in Foxglove's 3D panel, and [`atomic`] writes a file under a
//! temporary name and renames it when complete.
//!
//! A leaf: `io` knows the case (to record it) and the index values (to log
//! them), never the simulation or the sweep; what streams a run into a log
//! is [`crate::app::run_log`].

pub mod atomic;
pub mod export;
pub mod foxglove;
pub mod mcap;
pub mod schema;

/// `": {text}"`, or nothing for an empty `text`.
fn colon(text: &str) -> String {
    if text.is_empty() {
        String::new()
    } else {
        format!(": {text}")
    }
}

impl OutputError {
    /// [`OutputError::Write`] of `path` caused by `source`, with `context`
    /// (possibly empty) saying what was being done.
    pub(crate) fn write(
        path: impl std::fmt::Display,
        context: impl Into<String>,
        source: impl Into<Box<dyn std::error::Error + Send + Sync>>,
    ) -> Self {
        OutputError::Write {
            path: path.to_string(),
            context: context.into(),
            source: Some(source.into()),
        }
    }

    /// [`OutputError::Write`] of `path` with no cause but `what`.
    pub(crate) fn write_without_cause(
        path: impl std::fmt::Display,
        what: impl Into<String>,
    ) -> Self {
        OutputError::Write {
            path: path.to_string(),
            context: what.into(),
            source: None,
        }
    }

    /// [`OutputError::Mcap`] of `path` caused by `source`, with `context`.
    pub(crate) fn mcap(
        path: impl std::fmt::Display,
        context: impl Into<String>,
        source: ::mcap::McapError,
    ) -> Self {
        OutputError::Mcap {
            path: path.to_string(),
            context: context.into(),
            source,
        }
    }
}

/// Errors while writing outputs.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OutputError {
    /// A file could not be written.
    #[error("cannot write {path}{}", colon(context))]
    Write {
        /// File path.
        path: String,
        /// What was being done when it failed ("cannot sync the temporary
        /// file"), or what is wrong when nothing else is ("the log is
        /// finished"); empty when the cause says it all.
        context: String,
        /// The cause (an I/O error, a serializer's error), if any.
        #[source]
        source: Option<Box<dyn std::error::Error + Send + Sync>>,
    },
    /// The MCAP library rejected a record or could not write it.
    #[error("cannot write MCAP file {path}{}", colon(context))]
    Mcap {
        /// File path (the final name; the data go to a temporary beside it).
        path: String,
        /// What was being written ("cannot add channel /x"), or empty.
        context: String,
        /// The MCAP library's error.
        #[source]
        source: ::mcap::McapError,
    },
    /// A message is earlier than the previous message on its channel (log
    /// times must be non-decreasing per channel).
    #[error(
        "{path}: message on topic {topic} at t = {t_ns} ns is earlier than the previous one at {previous_ns} ns (log times must be non-decreasing per channel)"
    )]
    TimeWentBack {
        /// File path.
        path: String,
        /// Channel topic.
        topic: String,
        /// Log time of the rejected message, ns.
        t_ns: u64,
        /// Log time of the previous message on that channel, ns.
        previous_ns: u64,
    },
    /// A topic, schema or field name is not allowed, or used twice.
    #[error("{path}: invalid {what} {name:?}: {reason}")]
    InvalidName {
        /// File path.
        path: String,
        /// "topic", "schema" or "field".
        what: &'static str,
        /// The rejected name.
        name: String,
        /// Why.
        reason: String,
    },
    /// A channel handle or message does not fit the channel it is written to
    /// (handle of another log, wrong number of values, wrong scene shape).
    #[error("{path}: {what}: expected {expected}, got {got}")]
    Mismatch {
        /// File path (or the builder that found the mismatch).
        path: String,
        /// What does not fit.
        what: String,
        /// What was expected.
        expected: String,
        /// What was given.
        got: String,
    },
    /// A message cannot be encoded as JSON, e.g. it holds a NaN or an
    /// infinity, which JSON cannot represent (serde_json would write `null`).
    #[error("{path}: cannot encode the message on topic {topic} at t = {t_ns} ns: {message}")]
    Encode {
        /// File path.
        path: String,
        /// Channel topic.
        topic: String,
        /// Log time, ns.
        t_ns: u64,
        /// What went wrong.
        message: String,
    },
}
