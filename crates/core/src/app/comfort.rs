//! Comfort indices of recorded accelerations in a CSV file: the first
//! column time in seconds (uniformly sampled), every other column an
//! acceleration in m/s², each evaluated with [`comfort_summary`]
//! (`monorail-vbi comfort`, Python `comfort_csv()`).
//!
//! The file is a numeric CSV ([`crate::table::csv`]: a header, quoted names
//! allowed, fields trimmed). Every problem is a [`CaseError`] naming the
//! file, the column and the line.

use crate::case::{CaseError, Cause};
use crate::indices::{
    ComfortSummary, Direction, IndexError, comfort_summary, sampling_rate_from_times,
};
use crate::table::csv::{CsvError, CsvOptions, NumericCsv, NumericTable};
use std::path::Path;

/// The comfort indices of every acceleration column of a CSV file.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[non_exhaustive]
pub struct ComfortCsv {
    /// Sampling rate found from the time column, Hz.
    pub fs_hz: f64,
    /// One summary per acceleration column, in file order.
    pub columns: Vec<ComfortSummary>,
}

/// Reads the columns of the comfort CSV at `path`.
fn read(path: &Path) -> Result<NumericTable, CaseError> {
    let file = path.display().to_string();
    let csv_error = |e: CsvError| match e {
        CsvError::Io { source } => CaseError::io(&file, source),
        CsvError::NotANumber {
            line, name, field, ..
        } => CaseError::invalid(
            &file,
            format!("{name} (line {line})"),
            format!("\"{field}\""),
            "a finite number",
        ),
        other => CaseError::Syntax {
            file: file.clone(),
            source: Cause::new(other),
        },
    };
    let csv = NumericCsv::open(path, CsvOptions::default()).map_err(csv_error)?;
    let names = csv.names();
    if names.len() < 2 {
        return Err(CaseError::invalid(
            &file,
            "header (line 1)",
            format!("\"{}\"", names.join(",")),
            "a time column in seconds followed by at least one acceleration column in m/s²",
        ));
    }
    NumericTable::read(csv).map_err(csv_error)
}

/// Evaluates every acceleration column of the CSV at `path` in
/// `direction`; see the [module docs](self).
pub fn comfort_csv(path: &Path, direction: Direction) -> Result<ComfortCsv, CaseError> {
    let file = path.display().to_string();
    let table = read(path)?;
    let time = &table.names[0];
    let fs = sampling_rate_from_times(&table.columns[0]).map_err(|e| match e {
        IndexError::NonUniformTime {
            index,
            t_s,
            dt_s,
            expected_dt_s,
        } => CaseError::invalid(
            &file,
            format!(
                "{time} (line {})",
                table.lines.get(index).copied().unwrap_or(0)
            ),
            t_s,
            format!(
                "time must be uniformly sampled (steps within 0.1 % of the typical step {expected_dt_s} s); this step is {dt_s} s"
            ),
        ),
        other => CaseError::invalid(&file, time.clone(), "-", other.to_string()),
    })?;
    let mut columns = Vec::new();
    for (name, col) in table.names.iter().zip(&table.columns).skip(1) {
        let s = comfort_summary(name, col, fs, direction)
            .map_err(|e| CaseError::invalid(&file, name.clone(), "-", e.to_string()))?;
        columns.push(s);
    }
    Ok(ComfortCsv { fs_hz: fs, columns })
}
