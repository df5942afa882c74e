//! `results.csv` and `results.jsonl`: one row per case, in case-id order,
//! with the same columns: `case_id`, every axis (by its key path), the
//! runner's columns, `status`, `error`.
//!
//! Numbers are written with Rust's shortest round-trip formatting (`{:?}`:
//! `0.1`, `1e-7`, `60.0`), so identical results give identical bytes and
//! every number reads back to the same `f64`. JSON has no NaN or infinity:
//! `results.jsonl` writes non-finite numbers as `null` (as it writes missing
//! values), `results.csv` as `NaN`, `inf`, `-inf`.

use super::error::SweepError;
use super::files;
use super::runner::RowValue;
use crate::io::atomic::AtomicFile;
use serde_json::Value;
use std::io::Write;
use std::path::Path;

/// The first column: the case id.
pub const CASE_ID_COLUMN: &str = "case_id";
/// The status column: `ok`, `failed` or `pending` (not run yet: the sweep
/// was stopped).
pub const STATUS_COLUMN: &str = "status";
/// The error column: why a case failed (empty otherwise).
pub const ERROR_COLUMN: &str = "error";

/// A number as written in `results.csv`: shortest round trip.
pub fn number_text(x: f64) -> String {
    if x.is_nan() {
        "NaN".to_string()
    } else {
        format!("{x:?}")
    }
}

/// A runner value as written in `results.csv` (missing: empty).
pub fn value_text(v: &RowValue) -> String {
    match v {
        RowValue::Number(x) => number_text(*x),
        RowValue::Integer(i) => i.to_string(),
        RowValue::Text(s) => s.clone(),
        RowValue::Bool(b) => b.to_string(),
        RowValue::Missing => String::new(),
    }
}

/// A runner value in `results.jsonl` (missing and non-finite: `null`).
pub fn value_json(v: &RowValue) -> Value {
    match v {
        RowValue::Number(x) => serde_json::Number::from_f64(*x).map_or(Value::Null, Value::Number),
        RowValue::Integer(i) => Value::from(*i),
        RowValue::Text(s) => Value::from(s.as_str()),
        RowValue::Bool(b) => Value::from(*b),
        RowValue::Missing => Value::Null,
    }
}

/// An axis value as written in `results.csv`: strings bare, numbers as in
/// [`number_text`], arrays and tables as TOML inline values.
pub fn toml_text(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Float(x) => number_text(*x),
        toml::Value::Boolean(b) => b.to_string(),
        toml::Value::Datetime(d) => d.to_string(),
        other => other.to_string(),
    }
}

/// An axis value in `results.jsonl` (datetimes as strings, non-finite
/// floats as `null`).
pub fn toml_json(v: &toml::Value) -> Value {
    match v {
        toml::Value::String(s) => Value::from(s.as_str()),
        toml::Value::Integer(i) => Value::from(*i),
        toml::Value::Float(x) => {
            serde_json::Number::from_f64(*x).map_or(Value::Null, Value::Number)
        }
        toml::Value::Boolean(b) => Value::from(*b),
        toml::Value::Datetime(d) => Value::from(d.to_string()),
        toml::Value::Array(a) => Value::Array(a.iter().map(toml_json).collect()),
        toml::Value::Table(t) => {
            Value::Object(t.iter().map(|(k, v)| (k.clone(), toml_json(v))).collect())
        }
    }
}

/// A JSON value as a results cell (strings bare, numbers as in
/// [`number_text`], `null` empty).
pub fn json_text(v: &Value) -> String {
    match v {
        Value::Null => String::new(),
        Value::String(s) => s.clone(),
        Value::Number(n) => n.as_i64().map_or_else(
            || n.as_f64().map_or_else(|| n.to_string(), number_text),
            |i| i.to_string(),
        ),
        other => other.to_string(),
    }
}

/// One cell of a results row, in both encodings.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Cell {
    pub text: String,
    pub json: Value,
}

impl Cell {
    pub(crate) fn text(s: &str) -> Cell {
        Cell {
            text: s.to_string(),
            json: Value::from(s),
        }
    }

    pub(crate) fn optional_text(s: Option<&str>) -> Cell {
        Cell {
            text: s.unwrap_or_default().to_string(),
            json: s.map_or(Value::Null, Value::from),
        }
    }

    pub(crate) fn value(v: &RowValue) -> Cell {
        Cell {
            text: value_text(v),
            json: value_json(v),
        }
    }

    pub(crate) fn json(v: &Value) -> Cell {
        Cell {
            text: json_text(v),
            json: v.clone(),
        }
    }

    pub(crate) fn axis(v: &toml::Value) -> Cell {
        Cell {
            text: toml_text(v),
            json: toml_json(v),
        }
    }
}

/// The header names encoded as JSON strings (the keys of [`json_line`]).
pub(crate) fn json_keys(header: &[String]) -> Vec<String> {
    header
        .iter()
        .map(|h| Value::from(h.as_str()).to_string())
        .collect()
}

/// One row of `results.jsonl` without its `\n`: a JSON object with the
/// header's keys in header order (`json_keys` from [`json_keys`]).
pub(crate) fn json_line(json_keys: &[String], cells: &[Cell]) -> String {
    let mut s = String::with_capacity(64 * cells.len());
    s.push('{');
    for (i, (k, c)) in json_keys.iter().zip(cells).enumerate() {
        if i > 0 {
            s.push(',');
        }
        s.push_str(k);
        s.push(':');
        s.push_str(&c.json.to_string());
    }
    s.push('}');
    s
}

/// Writes both results files row by row, under temporary names renamed by
/// [`ResultsWriter::commit`].
pub(crate) struct ResultsWriter {
    /// The CSV and JSON-lines file names (for errors).
    names: (&'static str, &'static str),
    header: Vec<String>,
    /// The header names encoded as JSON strings, once.
    json_keys: Vec<String>,
    csv: AtomicFile,
    jsonl: AtomicFile,
    line: Vec<u8>,
}

fn csv_error(path: &Path, e: impl Into<Box<dyn std::error::Error + Send + Sync>>) -> SweepError {
    SweepError::io(path, e)
}

impl ResultsWriter {
    /// Starts `results.csv` and `results.jsonl` in `dir` with `header`.
    pub(crate) fn create(dir: &Path, header: Vec<String>) -> Result<ResultsWriter, SweepError> {
        use super::file_names::{RESULTS_CSV, RESULTS_JSONL};
        Self::create_named(dir, (RESULTS_CSV, RESULTS_JSONL), header)
    }

    /// Starts a CSV and a JSON-lines file of the same rows, `names`, in
    /// `dir` with `header`.
    pub(crate) fn create_named(
        dir: &Path,
        names: (&'static str, &'static str),
        header: Vec<String>,
    ) -> Result<ResultsWriter, SweepError> {
        let csv = files::create(&dir.join(names.0))?;
        let jsonl = files::create(&dir.join(names.1))?;
        let json_keys = json_keys(&header);
        let mut w = ResultsWriter {
            names,
            header,
            json_keys,
            csv,
            jsonl,
            line: Vec::new(),
        };
        let header = w.header.clone();
        w.csv_line(header.iter().map(String::as_str))?;
        Ok(w)
    }

    fn csv_line<'a>(&mut self, fields: impl Iterator<Item = &'a str>) -> Result<(), SweepError> {
        self.line.clear();
        {
            let mut wtr = csv::WriterBuilder::new()
                .buffer_capacity(1024)
                .from_writer(&mut self.line);
            wtr.write_record(fields)
                .map_err(|e| csv_error(Path::new(self.names.0), e))?;
            wtr.flush()
                .map_err(|e| csv_error(Path::new(self.names.0), e))?;
        }
        self.csv
            .write_all(&self.line)
            .map_err(|e| csv_error(Path::new(self.names.0), e))
    }

    /// Writes one row (one cell per header column).
    pub(crate) fn row(&mut self, cells: &[Cell]) -> Result<(), SweepError> {
        debug_assert_eq!(cells.len(), self.header.len());
        self.csv_line(cells.iter().map(|c| c.text.as_str()))?;
        let mut s = json_line(&self.json_keys, cells);
        s.push('\n');
        self.jsonl
            .write_all(s.as_bytes())
            .map_err(|e| csv_error(Path::new(self.names.1), e))
    }

    /// Renames both files onto their final names.
    pub(crate) fn commit(self) -> Result<(), SweepError> {
        files::commit(self.csv)?;
        files::commit(self.jsonl)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip_and_are_stable() {
        for x in [0.1 + 0.2, 60.0, 1e-7, 1.5e300, -0.0, 5e-324, 123456.789] {
            let t = number_text(x);
            assert_eq!(t.parse::<f64>().unwrap().to_bits(), x.to_bits(), "{t}");
        }
        assert_eq!(number_text(60.0), "60.0");
        assert_eq!(number_text(f64::NAN), "NaN");
        assert_eq!(number_text(f64::INFINITY), "inf");
        assert_eq!(value_json(&RowValue::Number(f64::NAN)), Value::Null);
        assert_eq!(value_text(&RowValue::Missing), "");
        let a: toml::Value = toml::Value::Array(vec![22.0.into(), 24.5.into()]);
        assert_eq!(toml_text(&a), "[22.0, 24.5]");
        assert_eq!(toml_text(&"empty".into()), "empty");
        assert_eq!(toml_json(&a), serde_json::json!([22.0, 24.5]));
    }

    #[test]
    fn writes_quoted_csv_and_ordered_jsonl() {
        let dir = tempfile::tempdir().unwrap();
        let header: Vec<String> = ["case_id", "b", "a"].map(String::from).to_vec();
        let mut w = ResultsWriter::create(dir.path(), header).unwrap();
        w.row(&[
            Cell::text("0000-x"),
            Cell::value(&RowValue::Text("p, \"q\"".into())),
            Cell::value(&RowValue::Number(2.5)),
        ])
        .unwrap();
        assert!(!dir.path().join("results.csv").exists());
        w.commit().unwrap();
        let csv = std::fs::read_to_string(dir.path().join("results.csv")).unwrap();
        assert_eq!(csv, "case_id,b,a\n0000-x,\"p, \"\"q\"\"\",2.5\n");
        let jl = std::fs::read_to_string(dir.path().join("results.jsonl")).unwrap();
        assert_eq!(
            jl,
            "{\"case_id\":\"0000-x\",\"b\":\"p, \\\"q\\\"\",\"a\":2.5}\n"
        );
    }
}
