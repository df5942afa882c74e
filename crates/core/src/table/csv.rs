//! Numeric CSV files: a header row naming the columns, then one row of
//! numbers per line — the measured irregularity profiles, the records of
//! `monorail-vbi comfort` and of Python's `comfort_csv()`.
//!
//! Read with the `csv` crate: fields are trimmed, RFC 4180 quoting is
//! understood (`"car 1"`, the quote first in its field), empty lines are
//! skipped, and every row has the header's number of fields. With
//! [`CsvOptions::comments`], lines holding only spaces or starting with `#`
//! are skipped too. A number is what
//! Rust's `f64` parser reads and must be finite. Line numbers in errors
//! are those of the file (1-based), whatever lines were skipped before.
//!
//! ```
//! use monorail_vbi_core::internals::table::csv::{CsvOptions, NumericCsv};
//!
//! let text = "# ride\nt_s,\"car 1\"\n0.0, 0.1\n0.5, -0.2\n";
//! let mut csv = NumericCsv::from_text(text, CsvOptions { comments: true })?;
//! assert_eq!(csv.names(), ["t_s", "car 1"]);
//! let mut rows = Vec::new();
//! while let Some(row) = csv.next_row() {
//!     let row = row?;
//!     rows.push((row.line(), row.number(1)?));
//! }
//! assert_eq!(rows, [(3, 0.1), (4, -0.2)]);
//! # Ok::<(), monorail_vbi_core::internals::table::csv::CsvError>(())
//! ```

use std::io::Cursor;
use std::path::Path;

/// Which lines a reader skips besides empty ones.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct CsvOptions {
    /// Skip lines holding only whitespace or starting with `#` (default
    /// off: such a line is a row, and an error).
    pub comments: bool,
}

/// Errors reading a numeric CSV; the caller names the file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CsvError {
    /// The file cannot be read (shown as the operating system's error:
    /// transparent, so that a chain of causes prints it once).
    #[error(transparent)]
    Io {
        /// The operating system's error.
        #[from]
        source: std::io::Error,
    },
    /// A row is not valid CSV (bad UTF-8; without
    /// [`CsvOptions::comments`], a row whose number of fields differs from
    /// the header's); its cause, the `csv` crate's error, gives the place.
    #[error("line {line}: not valid CSV")]
    Syntax {
        /// Line of the row (1-based).
        line: u64,
        /// The `csv` crate's error.
        source: csv::Error,
    },
    /// A row whose number of fields differs from the header's (with
    /// [`CsvOptions::comments`]).
    #[error("line {line}: {found} fields, the header has {expected}")]
    FieldCount {
        /// Line of the row (1-based).
        line: u64,
        /// Fields in the row.
        found: usize,
        /// Fields in the header.
        expected: usize,
    },
    /// A field that is not a finite number.
    #[error("line {line}, column {name}: \"{field}\" is not a finite number")]
    NotANumber {
        /// Line of the row (1-based).
        line: u64,
        /// Zero-based column index.
        column: usize,
        /// The column's name in the header.
        name: String,
        /// The field as written (trimmed).
        field: String,
    },
}

/// Physical line numbers from byte offsets: the `csv` crate counts a
/// record from the end of the previous one, so after skipped empty lines
/// its own line number points at the first of them.
#[derive(Debug)]
struct Lines {
    byte: usize,
    line: u64,
}

impl Lines {
    /// The line of the record whose parse started at byte `start` of `data`.
    fn at(&mut self, data: &[u8], start: u64) -> u64 {
        let mut start = (start as usize).min(data.len()).max(self.byte);
        while start < data.len() && matches!(data[start], b'\r' | b'\n') {
            start += 1;
        }
        self.line += data[self.byte..start]
            .iter()
            .filter(|&&b| b == b'\n')
            .count() as u64;
        self.byte = start;
        self.line
    }
}

/// A numeric CSV read row by row; see the [module docs](self).
#[derive(Debug)]
pub struct NumericCsv {
    reader: csv::Reader<Cursor<Vec<u8>>>,
    options: CsvOptions,
    names: Vec<String>,
    header_line: u64,
    record: csv::StringRecord,
    lines: Lines,
}

/// One row of a [`NumericCsv`].
#[derive(Debug, Clone, Copy)]
pub struct Row<'a> {
    line: u64,
    fields: &'a csv::StringRecord,
    names: &'a [String],
}

impl Row<'_> {
    /// Line of the row in the file (1-based).
    pub fn line(&self) -> u64 {
        self.line
    }

    /// Number of fields (the header's).
    pub fn len(&self) -> usize {
        self.fields.len()
    }

    /// Whether the row has no field (never, for a row read).
    pub fn is_empty(&self) -> bool {
        self.fields.is_empty()
    }

    /// Field `j` as written (trimmed); empty past the last field.
    pub fn field(&self, j: usize) -> &str {
        self.fields.get(j).unwrap_or("")
    }

    /// Field `j` as a finite number.
    pub fn number(&self, j: usize) -> Result<f64, CsvError> {
        let field = self.field(j);
        field
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| CsvError::NotANumber {
                line: self.line,
                column: j,
                name: self.names.get(j).cloned().unwrap_or_default(),
                field: field.to_string(),
            })
    }
}

impl NumericCsv {
    /// Reads the file at `path` (whole: the rows hold numbers, which take
    /// about as much memory as their text) and its header.
    pub fn open(path: &Path, options: CsvOptions) -> Result<NumericCsv, CsvError> {
        Self::from_bytes(
            super::input::read_input(path, super::input::MAX_CSV_BYTES)?,
            options,
        )
    }

    /// A CSV given as text, and its header.
    pub fn from_text(text: &str, options: CsvOptions) -> Result<NumericCsv, CsvError> {
        Self::from_bytes(text.as_bytes().to_vec(), options)
    }

    fn from_bytes(data: Vec<u8>, options: CsvOptions) -> Result<NumericCsv, CsvError> {
        let reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .trim(csv::Trim::All)
            // With comments, skipped lines have their own number of fields:
            // the count is checked here on the rows kept.
            .flexible(options.comments)
            .from_reader(Cursor::new(data));
        let mut csv = NumericCsv {
            reader,
            options,
            names: Vec::new(),
            header_line: 1,
            record: csv::StringRecord::new(),
            lines: Lines { byte: 0, line: 1 },
        };
        if csv.read()? {
            csv.names = csv.record.iter().map(str::to_string).collect();
            csv.header_line = csv.line_of_record();
        }
        Ok(csv)
    }

    /// The header's names (empty for a file without rows).
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Line of the header (1-based).
    pub fn header_line(&self) -> u64 {
        self.header_line
    }

    fn line_of_record(&mut self) -> u64 {
        let start = self.record.position().map_or(0, |p| p.byte());
        self.lines.at(self.reader.get_ref().get_ref(), start)
    }

    fn skipped(&self) -> bool {
        self.options.comments
            && (self.record.iter().all(str::is_empty)
                || self.record.get(0).is_some_and(|f| f.starts_with('#')))
    }

    /// Reads the next record that is not skipped into `self.record`;
    /// `false` at the end.
    fn read(&mut self) -> Result<bool, CsvError> {
        loop {
            match self.reader.read_record(&mut self.record) {
                Ok(false) => return Ok(false),
                Ok(true) if self.skipped() => continue,
                Ok(true) => return Ok(true),
                Err(source) => {
                    let start = source.position().map_or(0, |p| p.byte());
                    let line = self.lines.at(self.reader.get_ref().get_ref(), start);
                    return Err(CsvError::Syntax { line, source });
                }
            }
        }
    }

    /// The next row, `None` after the last.
    pub fn next_row(&mut self) -> Option<Result<Row<'_>, CsvError>> {
        match self.read() {
            Ok(false) => None,
            Err(e) => Some(Err(e)),
            Ok(true) => {
                let line = self.line_of_record();
                if self.record.len() != self.names.len() {
                    return Some(Err(CsvError::FieldCount {
                        line,
                        found: self.record.len(),
                        expected: self.names.len(),
                    }));
                }
                Some(Ok(Row {
                    line,
                    fields: &self.record,
                    names: &self.names,
                }))
            }
        }
    }
}

/// Every column of a numeric CSV, read at once.
#[derive(Debug, Clone, PartialEq)]
pub struct NumericTable {
    /// The header's names.
    pub names: Vec<String>,
    /// One column per name, the rows in file order.
    pub columns: Vec<Vec<f64>>,
    /// Line of each row in the file (1-based).
    pub lines: Vec<u64>,
}

impl NumericTable {
    /// Reads every row of `csv` (after its header); a field that is not a
    /// finite number is an error naming its line and column.
    pub fn read(mut csv: NumericCsv) -> Result<NumericTable, CsvError> {
        let names = csv.names().to_vec();
        let mut columns = vec![Vec::new(); names.len()];
        let mut lines = Vec::new();
        while let Some(row) = csv.next_row() {
            let row = row?;
            for (j, col) in columns.iter_mut().enumerate() {
                col.push(row.number(j)?);
            }
            lines.push(row.line());
        }
        Ok(NumericTable {
            names,
            columns,
            lines,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str, comments: bool) -> Result<NumericTable, CsvError> {
        NumericTable::read(NumericCsv::from_text(text, CsvOptions { comments })?)
    }

    #[test]
    fn reads_quoted_names_and_counts_lines_of_the_file() {
        let t = table(" t_s ,\"car 1\"\n\n0, 1.5\n\n\n1,-2e-3\n", false).unwrap();
        assert_eq!(t.names, ["t_s", "car 1"]);
        assert_eq!(t.columns, [vec![0.0, 1.0], vec![1.5, -2e-3]]);
        // Empty lines are skipped but counted.
        assert_eq!(t.lines, [3, 6]);
        let t = table("# c\nx,y\n  \n  # c2\n1,2\n", true).unwrap();
        assert_eq!((t.lines.as_slice(), t.columns[1][0]), (&[5u64][..], 2.0));
        assert!(table("", false).unwrap().names.is_empty());
    }

    #[test]
    fn bad_rows_name_their_line() {
        let e = table("a,b\n\n1,2\n3,x\n", false).unwrap_err();
        assert!(
            matches!(&e, CsvError::NotANumber { line: 4, column: 1, name, field } if name == "b" && field == "x"),
            "{e:?}"
        );
        for bad in ["inf", "NaN", "", "1,5"] {
            assert!(table(&format!("a,b\n1,{bad}\n"), false).is_err(), "{bad}");
        }
        // Without comments, the csv crate counts the fields (its message).
        let e = table("a,b\n1,2\n1,2,3\n", false).unwrap_err();
        assert!(matches!(e, CsvError::Syntax { line: 3, .. }), "{e:?}");
        // The csv crate's message is the cause, not repeated in Display (a
        // chain of causes, `crate::error_chain`, prints it once).
        use std::error::Error as _;
        assert_eq!(e.to_string(), "line 3: not valid CSV");
        let cause = e.source().expect("the csv crate's error").to_string();
        assert!(cause.contains("line: 3"), "{cause}");
        let e = table("a,b\n# c\n1\n", true).unwrap_err();
        assert!(
            matches!(
                e,
                CsvError::FieldCount {
                    line: 3,
                    found: 1,
                    expected: 2
                }
            ),
            "{e:?}"
        );
        assert_eq!(e.to_string(), "line 3: 1 fields, the header has 2");
        let e =
            NumericCsv::open(Path::new("/nonexistent/r.csv"), CsvOptions::default()).unwrap_err();
        // Transparent: the operating system's message, and no source that
        // a chain would print a second time.
        let CsvError::Io { source } = &e else {
            panic!("{e:?}")
        };
        assert_eq!(e.to_string(), source.to_string());
        assert!(e.source().is_none());
    }
}
