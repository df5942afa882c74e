//! Measured profiles read from CSV.
//!
//! Format: a header row naming `x_m` and one or more tyre paths
//! (`running_left`, …, `stabilizing_right`, any order; or with the unit,
//! `running_left_m`, as `monorail-vbi profile` writes them), then one row per
//! station, comma-separated, values in metres; `x_m` increases strictly.
//! Empty lines and lines starting with `#` are skipped (a numeric CSV of
//! [`crate::table::csv`], with comments). The CSV written by
//! `monorail-vbi profile` reads back unchanged. Paths without a column are
//! zero.

use super::TrackPath;
use super::profile::{Grid, Profile, hermite};
use crate::suggest::closest;
use crate::table::csv::{CsvError, CsvOptions, NumericCsv};
use std::path::Path;

/// A measured profile file that cannot be used. It is the user's input:
/// the case layer reports it as an input error naming the file, the line,
/// the column and the value.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MeasuredError {
    /// The file cannot be read.
    #[error("{file}: cannot read the file")]
    Io {
        /// File label.
        file: String,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The file is not a numeric CSV (the reader's error gives the line).
    #[error("{file}: not a numeric CSV")]
    Csv {
        /// File label.
        file: String,
        /// The reader's error.
        #[source]
        source: CsvError,
    },
    /// The file has no header row.
    #[error("{file}: the file is empty: expected a header row `x_m,<path>,...`")]
    Empty {
        /// File label.
        file: String,
    },
    /// A header name or a value that is not allowed.
    #[error("{file}: {place} = {value}: {allowed}")]
    Invalid {
        /// File label.
        file: String,
        /// Where: `line 4, column x_m`.
        place: String,
        /// The value as written.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// Fewer than two data rows.
    #[error("{file}: {rows} data rows: a profile needs at least 2")]
    TooFewRows {
        /// File label.
        file: String,
        /// Data rows found.
        rows: usize,
    },
}

impl MeasuredError {
    /// The file label.
    pub fn file(&self) -> &str {
        match self {
            MeasuredError::Io { file, .. }
            | MeasuredError::Csv { file, .. }
            | MeasuredError::Empty { file }
            | MeasuredError::Invalid { file, .. }
            | MeasuredError::TooFewRows { file, .. } => file,
        }
    }

    /// Where in the file the error is (`line 4, column x_m`), if it is at
    /// one place.
    pub fn path(&self) -> Option<&str> {
        match self {
            MeasuredError::Invalid { place, .. } => Some(place),
            _ => None,
        }
    }
}

/// A measured profile as read: stations and one column per path given.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredProfile {
    x_m: Vec<f64>,
    columns: Vec<(TrackPath, Vec<f64>)>,
}

/// Largest magnitude of a measured profile's `x_m`, m (100 km: no track
/// section of one run is longer; [`crate::case::bounds`] re-exports it).
pub const MAX_ABS_X_M: f64 = 100_000.0;

/// Reads and checks a CSV profile file.
pub fn read_csv(path: &Path) -> Result<MeasuredProfile, MeasuredError> {
    let label = path.display().to_string();
    let text = crate::table::input::read_input_text(path, crate::table::input::MAX_CSV_BYTES)
        .map_err(|source| MeasuredError::Io {
            file: label.clone(),
            source,
        })?;
    parse_csv(&text, &label)
}

/// Parses CSV text ([`crate::table::csv`], with comments); errors name
/// `label`, the line and the column.
pub fn parse_csv(text: &str, label: &str) -> Result<MeasuredProfile, MeasuredError> {
    let invalid = |line: u64, col: &str, value: &str, allowed: String| MeasuredError::Invalid {
        file: label.into(),
        place: format!("line {line}, column {col}"),
        value: value.into(),
        allowed,
    };
    let csv_error = |e: CsvError| match e {
        CsvError::NotANumber {
            line, name, field, ..
        } => invalid(line, &name, &field, "must be a finite number".into()),
        source => MeasuredError::Csv {
            file: label.into(),
            source,
        },
    };
    let mut csv = NumericCsv::from_text(text, CsvOptions { comments: true }).map_err(csv_error)?;
    if csv.names().is_empty() {
        return Err(MeasuredError::Empty { file: label.into() });
    }
    let header_line = csv.header_line();
    let names: Vec<&str> = TrackPath::ALL.iter().map(|p| p.name()).collect();
    let mut x_col = None;
    let mut cols: Vec<(usize, TrackPath)> = Vec::new();
    for (j, name) in csv.names().iter().enumerate() {
        let name = name.as_str();
        if name == "x_m" && x_col.is_none() {
            x_col = Some(j);
        } else if let Some(p) = TrackPath::from_name(name.strip_suffix("_m").unwrap_or(name))
            && !cols.iter().any(|(_, q)| *q == p)
        {
            cols.push((j, p));
        } else {
            let mut allowed = String::from("each column once: x_m");
            for n in &names {
                allowed.push_str(", ");
                allowed.push_str(n);
            }
            allowed.push_str(
                " (each path with or without the unit suffix `_m`, as `profile` writes it)",
            );
            if let Some(s) = closest(name, names.iter().copied().chain(["x_m"])) {
                allowed = format!("did you mean \"{s}\"? {allowed}");
            }
            return Err(invalid(
                header_line,
                &format!("{}", j + 1),
                &format!("\"{name}\""),
                allowed,
            ));
        }
    }
    let Some(x_col) = x_col else {
        return Err(invalid(
            header_line,
            "x_m",
            "(missing)",
            "the header must name an `x_m` column".into(),
        ));
    };
    if cols.is_empty() {
        return Err(invalid(
            header_line,
            "(paths)",
            "(none)",
            format!(
                "the header must name at least one path: {}",
                names.join(", ")
            ),
        ));
    }
    let mut x_m = Vec::new();
    let mut data: Vec<Vec<f64>> = vec![Vec::new(); cols.len()];
    while let Some(row) = csv.next_row() {
        let row = row.map_err(csv_error)?;
        let x = row.number(x_col).map_err(csv_error)?;
        if let Some(&prev) = x_m.last()
            && x <= prev
        {
            return Err(invalid(
                row.line(),
                "x_m",
                row.field(x_col),
                format!(
                    "x_m must increase strictly down the file (the row before has x_m = {prev})"
                ),
            ));
        }
        if x.abs() > MAX_ABS_X_M {
            return Err(invalid(
                row.line(),
                "x_m",
                row.field(x_col),
                format!("x_m must be a track position from -{MAX_ABS_X_M} to {MAX_ABS_X_M} m"),
            ));
        }
        x_m.push(x);
        for (d, (j, _)) in data.iter_mut().zip(&cols) {
            d.push(row.number(*j).map_err(csv_error)?);
        }
    }
    if x_m.len() < 2 {
        return Err(MeasuredError::TooFewRows {
            file: label.into(),
            rows: x_m.len(),
        });
    }
    Ok(MeasuredProfile {
        x_m,
        columns: cols.into_iter().map(|(_, p)| p).zip(data).collect(),
    })
}

impl MeasuredProfile {
    /// Stations, m (file coordinates).
    pub fn x_m(&self) -> &[f64] {
        &self.x_m
    }

    /// The column of `path`, if the file has one.
    pub fn column(&self, path: TrackPath) -> Option<&[f64]> {
        self.columns
            .iter()
            .find(|(p, _)| *p == path)
            .map(|(_, v)| v.as_slice())
    }

    /// Largest station spacing, m.
    pub fn max_spacing_m(&self) -> f64 {
        self.x_m.windows(2).fold(0.0, |m, w| m.max(w[1] - w[0]))
    }

    /// The column of `path` resampled onto `grid` (track x = file x +
    /// `x_offset_m`) by the cubic Hermite interpolant of the stations, with
    /// slopes from the three-point formula for uneven spacing (one-sided at
    /// the ends). Outside the file's range the end value is held (slope 0).
    /// `None` if the file has no such column.
    pub fn resample(&self, path: TrackPath, x_offset_m: f64, grid: Grid) -> Option<Profile> {
        let y = self.column(path)?;
        let x = &self.x_m;
        let n = x.len();
        let d: Vec<f64> = (0..n - 1)
            .map(|i| (y[i + 1] - y[i]) / (x[i + 1] - x[i]))
            .collect();
        let m: Vec<f64> = (0..n)
            .map(|i| match i {
                0 => d[0],
                i if i == n - 1 => d[n - 2],
                i => {
                    let (h0, h1) = (x[i] - x[i - 1], x[i + 1] - x[i]);
                    (h1 * d[i - 1] + h0 * d[i]) / (h0 + h1)
                }
            })
            .collect();
        let mut values = Vec::with_capacity(grid.n);
        let mut slopes = Vec::with_capacity(grid.n);
        let mut seg = 0;
        for k in 0..grid.n {
            let u = grid.x(k) - x_offset_m;
            if u <= x[0] {
                values.push(y[0]);
                slopes.push(0.0);
                continue;
            }
            if u >= x[n - 1] {
                values.push(y[n - 1]);
                slopes.push(0.0);
                continue;
            }
            while x[seg + 1] < u {
                seg += 1;
            }
            let h = x[seg + 1] - x[seg];
            let (v, d) = hermite(
                (u - x[seg]) / h,
                h,
                [y[seg], y[seg + 1]],
                [m[seg], m[seg + 1]],
            );
            values.push(v);
            slopes.push(d);
        }
        Profile::new(grid.x0_m, grid.dx_m, values, slopes).ok()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn path_columns_may_carry_their_unit() {
        // The header `monorail-vbi profile` writes (`running_left_m`) names
        // the same paths as the bare names.
        let bare = parse_csv("x_m,running_left,guide_right\n0,1,2\n1,3,4\n", "p.csv").unwrap();
        let unit = parse_csv("x_m,running_left_m,guide_right_m\n0,1,2\n1,3,4\n", "p.csv").unwrap();
        for p in [TrackPath::RunningLeft, TrackPath::GuideRight] {
            assert_eq!(bare.column(p), unit.column(p));
            assert!(unit.column(p).is_some());
        }
        // One path twice (with and without the unit) is refused.
        assert!(parse_csv("x_m,running_left,running_left_m\n0,1,2\n1,3,4\n", "p.csv").is_err());
    }

    #[test]
    fn reads_columns_in_any_order_and_resamples() {
        let text =
            "# measured\nguide_left, x_m ,running_left\n1.0,0.0,0.0\n\n2.0,1.0,0.5\n3.0,3.0,1.5\n";
        let m = parse_csv(text, "p.csv").unwrap();
        assert_eq!(m.x_m(), &[0.0, 1.0, 3.0]);
        assert_eq!(m.column(TrackPath::GuideLeft), Some(&[1.0, 2.0, 3.0][..]));
        assert!(m.column(TrackPath::GuideRight).is_none());
        // running_left = x/2 is linear: reproduced exactly, held outside.
        let grid = Grid {
            x0_m: -1.0,
            dx_m: 0.5,
            n: 11,
        };
        let p = m.resample(TrackPath::RunningLeft, 0.0, grid).unwrap();
        for (k, v) in p.values_m().iter().enumerate() {
            let u = grid.x(k).clamp(0.0, 3.0);
            assert!((v - 0.5 * u).abs() < 1e-15, "{k}: {v}");
        }
        assert_eq!(p.slopes()[0], 0.0);
        assert!((p.slopes()[4] - 0.5).abs() < 1e-15);
    }

    #[test]
    fn bad_files_name_line_column_and_value() {
        let e = parse_csv("x_m,running_left\n0,0\n1,0\n0.5,0\n", "p.csv").unwrap_err();
        assert_eq!(e.path(), Some("line 4, column x_m"), "{e}");
        assert!(e.to_string().contains("increase strictly"), "{e}");
        let e = parse_csv("x_m,running_left\n0,0\n0,0\n", "p.csv").unwrap_err();
        assert_eq!(e.path(), Some("line 3, column x_m"), "{e}");
        let e = parse_csv("x_m,runing_left\n0,0\n1,0\n", "p.csv").unwrap_err();
        assert!(
            e.to_string().contains("did you mean \"running_left\""),
            "{e}"
        );
        let e = parse_csv("x_m,running_left\n0,0\n1,abc\n", "p.csv").unwrap_err();
        assert_eq!(e.path(), Some("line 3, column running_left"), "{e}");
        assert!(parse_csv("running_left\n0\n1\n", "p.csv").is_err());
        assert!(parse_csv("x_m\n0\n1\n", "p.csv").is_err());
        assert!(parse_csv("x_m,guide_left\n0,0\n", "p.csv").is_err());
        assert!(parse_csv("x_m,guide_left\n0,0,1\n1,0\n", "p.csv").is_err());
        assert!(parse_csv("", "p.csv").is_err());
    }

    #[test]
    fn track_positions_beyond_100_km_are_refused() {
        // x up to 1e300 was accepted and resampled (issue 16).
        let e = parse_csv("x_m,running_left\n0,0\n1e300,0\n", "p.csv").unwrap_err();
        assert_eq!(e.path(), Some("line 3, column x_m"), "{e}");
        assert!(e.to_string().contains("100000"), "{e}");
        parse_csv("x_m,running_left\n-100000,0\n100000,0\n", "p.csv").unwrap();
    }
}
