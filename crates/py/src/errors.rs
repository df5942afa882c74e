//! Core errors mapped once to Python exceptions.
//!
//! Bad input (`monorail_vbi.CaseError`, a `ValueError`) carries the file,
//! the dotted key path and the message as attributes; an index that cannot
//! be computed from the arrays given (too short, non-finite, bad rate) is a
//! `ValueError`; an output that cannot be written is an `OSError`; any other
//! failure (divergence, a singular matrix) is a `RuntimeError`.

use monorail_vbi_core as core;
use monorail_vbi_core::{SweepError, error_chain};
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;

// Module `monorail_vbi` (where the package re-exports it), so that a
// `CaseError` pickles: Dask sends a worker's exceptions back to the client.
pyo3::create_exception!(
    monorail_vbi,
    CaseError,
    PyValueError,
    "Invalid input: the file, key path (`path`) and value are in the message."
);

/// A core error on its way to Python.
#[derive(Debug)]
pub struct CoreError(pub core::Error);

impl From<core::Error> for CoreError {
    fn from(e: core::Error) -> Self {
        CoreError(e)
    }
}

impl From<core::CaseError> for CoreError {
    fn from(e: core::CaseError) -> Self {
        CoreError(core::Error::Case(e))
    }
}

/// A [`CaseError`] exception with the message and its `file`, `path` and
/// `detail`.
fn case_error_with(message: String, file: &str, path: Option<&str>, detail: &str) -> PyErr {
    Python::attach(|py| {
        let err = CaseError::new_err(message);
        let value = err.value(py);
        // Attributes are best effort: the message already has them.
        let _ = value.setattr("file", file);
        let _ = value.setattr("path", path);
        let _ = value.setattr("detail", detail);
        err
    })
}

fn case_error(c: &core::CaseError) -> PyErr {
    case_error_with(error_chain(c), c.file(), c.path(), &c.message())
}

impl From<CoreError> for PyErr {
    fn from(e: CoreError) -> PyErr {
        match e.0 {
            core::Error::Case(c) => case_error(&c),
            // A bad grid (`path` is its key) or grid point (`path` is the
            // axis blamed, else the case key), found before anything runs.
            core::Error::Sweep(SweepError::Grid(c)) => case_error(&c),
            core::Error::Sweep(SweepError::Point(p)) => case_error_with(
                p.to_string(),
                &p.grid,
                p.axis.as_deref().or(p.error.path()),
                &p.error.message(),
            ),
            core::Error::Index(i) => PyValueError::new_err(error_chain(&i)),
            core::Error::Output(o) => PyOSError::new_err(error_chain(&o)),
            // An output directory in use or unwritable (`envelope(out=…)`).
            core::Error::Sweep(e @ (SweepError::OutDir { .. } | SweepError::Io { .. })) => {
                PyOSError::new_err(error_chain(&e))
            }
            other => PyRuntimeError::new_err(error_chain(&other)),
        }
    }
}
