//! Range checks with errors that name file, key, value and what is allowed.

use super::CaseError;
use std::collections::BTreeMap;
use std::fmt::Display;

/// Context for semantic validation of a deserialized spec: knows the file
/// label so every check produces a complete [`CaseError`].
#[derive(Debug, Clone, Copy)]
pub struct Validator<'a> {
    /// File label used in errors.
    pub file: &'a str,
}

impl<'a> Validator<'a> {
    /// A validator reporting against `file`.
    pub fn new(file: &'a str) -> Self {
        Self { file }
    }

    /// An [`CaseError::Invalid`] for `path`.
    pub fn error(&self, path: &str, value: impl Display, allowed: impl Into<String>) -> CaseError {
        CaseError::invalid(self.file, path, value, allowed)
    }

    /// Fails with `allowed` unless `ok`.
    pub fn check(
        &self,
        ok: bool,
        path: &str,
        value: impl Display,
        allowed: impl Into<String>,
    ) -> Result<(), CaseError> {
        if ok {
            Ok(())
        } else {
            Err(self.error(path, value, allowed))
        }
    }

    /// `name` (at `path`) must be a key of `entries`, the `[table]` of
    /// `what`s; the error lists those defined.
    pub fn defined<T>(
        &self,
        path: &str,
        name: &str,
        entries: &BTreeMap<String, T>,
        what: &str,
        table: &str,
    ) -> Result<(), CaseError> {
        let defined: Vec<&str> = entries.keys().map(String::as_str).collect();
        let defined = if defined.is_empty() {
            "none".to_string()
        } else {
            defined.join(", ")
        };
        self.check(
            entries.contains_key(name),
            path,
            format!("\"{name}\""),
            format!("must name a {what} defined under [{table}]; defined: {defined}"),
        )
    }

    /// A finite number.
    pub fn finite(&self, path: &str, v: f64) -> Result<(), CaseError> {
        self.check(v.is_finite(), path, v, "must be a finite number")
    }

    /// A finite number > 0 (`what` names the quantity and unit, e.g.
    /// "a length in metres").
    pub fn positive(&self, path: &str, v: f64, what: &str) -> Result<(), CaseError> {
        self.check(
            v.is_finite() && v > 0.0,
            path,
            v,
            format!("must be {what} greater than 0"),
        )
    }

    /// Unless `None`, a finite number > 0 (as [`Validator::positive`]).
    pub fn opt_positive(&self, path: &str, v: Option<f64>, what: &str) -> Result<(), CaseError> {
        v.map_or(Ok(()), |x| self.positive(path, x, what))
    }

    /// A finite number >= 0.
    pub fn non_negative(&self, path: &str, v: f64, what: &str) -> Result<(), CaseError> {
        self.check(
            v.is_finite() && v >= 0.0,
            path,
            v,
            format!("must be {what} of at least 0"),
        )
    }

    /// A finite number in the closed range `[lo, hi]`.
    pub fn in_range(
        &self,
        path: &str,
        v: f64,
        lo: f64,
        hi: f64,
        what: &str,
    ) -> Result<(), CaseError> {
        self.check(
            v.is_finite() && v >= lo && v <= hi,
            path,
            v,
            format!("must be {what} between {lo} and {hi}"),
        )
    }
}
