//! The journal: one JSON line per finished case, appended in completion
//! order. It holds each case's row exactly (numbers round-trip bit for
//! bit), so the results files can be written from it in case order at the
//! end, and `--resume` knows what is done.
//!
//! A line is written with one `write_all` and ends in `\n`; a process killed
//! mid-line leaves a tail without `\n`, which [`Journal::recover`] cuts off
//! before anything is appended.

use super::error::SweepError;
use super::runner::{CaseRow, RowValue};
use serde_json::{Map, Value, json};
use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

/// Journal line format version.
const JOURNAL_VERSION: u64 = 1;

/// Outcome of a finished case.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Outcome {
    /// The runner returned a row.
    Ok,
    /// The runner returned an error or panicked.
    Failed,
}

impl Outcome {
    pub(crate) fn name(self) -> &'static str {
        match self {
            Outcome::Ok => "ok",
            Outcome::Failed => "failed",
        }
    }
}

/// One finished case.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Entry {
    pub index: usize,
    pub case_id: String,
    pub input_hash: String,
    pub tool_version: String,
    /// `none`, `summary` or `full`: the MCAP written with this case.
    pub mcap: String,
    pub outcome: Outcome,
    pub error: Option<String>,
    pub elapsed_s: f64,
    pub row: CaseRow,
}

/// A row value as JSON, exactly: `{"n": x}` (non-finite as the strings
/// `"NaN"`, `"inf"`, `"-inf"`), `{"i": n}`, `{"s": text}`, `{"b": bool}`,
/// `null` for missing.
fn encode_value(v: &RowValue) -> Value {
    match v {
        RowValue::Number(x) if x.is_finite() => json!({ "n": x }),
        RowValue::Number(x) => json!({ "n": format!("{x:?}") }),
        RowValue::Integer(i) => json!({ "i": i }),
        RowValue::Text(s) => json!({ "s": s }),
        RowValue::Bool(b) => json!({ "b": b }),
        RowValue::Missing => Value::Null,
    }
}

fn decode_value(v: &Value) -> Option<RowValue> {
    if v.is_null() {
        return Some(RowValue::Missing);
    }
    let (tag, x) = v.as_object()?.iter().next()?;
    Some(match (tag.as_str(), x) {
        ("n", Value::String(s)) => RowValue::Number(match s.as_str() {
            "NaN" => f64::NAN,
            "inf" => f64::INFINITY,
            "-inf" => f64::NEG_INFINITY,
            _ => return None,
        }),
        ("n", x) => RowValue::Number(x.as_f64()?),
        ("i", x) => RowValue::Integer(x.as_i64()?),
        ("s", x) => RowValue::Text(x.as_str()?.to_string()),
        ("b", x) => RowValue::Bool(x.as_bool()?),
        _ => return None,
    })
}

impl Entry {
    /// The journal line, `\n` included.
    pub(crate) fn encode(&self) -> String {
        let names: Vec<&str> = self.row.columns.iter().map(|(n, _)| n.as_str()).collect();
        let values: Vec<Value> = self
            .row
            .columns
            .iter()
            .map(|(_, v)| encode_value(v))
            .collect();
        let mut m = Map::new();
        m.insert("v".into(), json!(JOURNAL_VERSION));
        m.insert("index".into(), json!(self.index));
        m.insert("case_id".into(), json!(self.case_id));
        m.insert("input_hash".into(), json!(self.input_hash));
        m.insert("tool_version".into(), json!(self.tool_version));
        m.insert("mcap".into(), json!(self.mcap));
        m.insert("status".into(), json!(self.outcome.name()));
        m.insert("error".into(), json!(self.error));
        m.insert("elapsed_s".into(), json!(self.elapsed_s));
        m.insert("names".into(), json!(names));
        m.insert("values".into(), Value::Array(values));
        // Only when there are any: a journal of warning-free cases reads as
        // before.
        if !self.row.warnings.is_empty() {
            m.insert("warnings".into(), json!(self.row.warnings));
        }
        let mut line = Value::Object(m).to_string();
        line.push('\n');
        line
    }

    /// Parses a journal line; `None` if it is not one.
    pub(crate) fn decode(line: &str) -> Option<Entry> {
        let v: Value = serde_json::from_str(line).ok()?;
        if v.get("v")?.as_u64()? != JOURNAL_VERSION {
            return None;
        }
        let s = |k: &str| v.get(k).and_then(Value::as_str).map(str::to_string);
        let names = v.get("names")?.as_array()?;
        let values = v.get("values")?.as_array()?;
        if names.len() != values.len() {
            return None;
        }
        let mut row = CaseRow::new();
        for (n, x) in names.iter().zip(values) {
            row.push(n.as_str()?, decode_value(x)?);
        }
        if let Some(w) = v.get("warnings") {
            row.warnings = w
                .as_array()?
                .iter()
                .map(|x| x.as_str().map(str::to_string))
                .collect::<Option<_>>()?;
        }
        Some(Entry {
            index: usize::try_from(v.get("index")?.as_u64()?).ok()?,
            case_id: s("case_id")?,
            input_hash: s("input_hash")?,
            tool_version: s("tool_version")?,
            mcap: s("mcap")?,
            outcome: match v.get("status")?.as_str()? {
                "ok" => Outcome::Ok,
                "failed" => Outcome::Failed,
                _ => return None,
            },
            error: s("error"),
            elapsed_s: v.get("elapsed_s")?.as_f64()?,
            row,
        })
    }
}

/// The journal open for appending.
pub(crate) struct Journal {
    path: PathBuf,
    file: File,
    len: u64,
}

/// What [`Journal::recover`] found.
pub(crate) struct Recovered {
    /// `(offset, entry without its row but with its warnings)` of every
    /// readable line, in file order.
    pub entries: Vec<(u64, Entry)>,
    /// Bytes of an unfinished last line that were cut off.
    pub cut_bytes: u64,
    /// Complete lines that could not be read (skipped).
    pub bad_lines: usize,
}

impl Journal {
    /// A new, empty journal (an existing file is emptied).
    pub(crate) fn create(path: &Path) -> Result<Journal, SweepError> {
        let file = OpenOptions::new()
            .create(true)
            .write(true)
            .truncate(true)
            .open(path)
            .map_err(|e| SweepError::io(path, e))?;
        Ok(Journal {
            path: path.to_path_buf(),
            file,
            len: 0,
        })
    }

    /// Opens an existing journal (or starts one), cutting off an unfinished
    /// last line; returns what it holds.
    pub(crate) fn recover(path: &Path) -> Result<(Journal, Recovered), SweepError> {
        if !path.exists() {
            let j = Self::create(path)?;
            let r = Recovered {
                entries: Vec::new(),
                cut_bytes: 0,
                bad_lines: 0,
            };
            return Ok((j, r));
        }
        let io = |e: std::io::Error| SweepError::io(path, e);
        let mut reader = BufReader::new(File::open(path).map_err(io)?);
        let mut entries = Vec::new();
        let (mut offset, mut bad_lines, mut cut_bytes) = (0u64, 0usize, 0u64);
        let mut line = Vec::new();
        loop {
            line.clear();
            let n = reader.read_until(b'\n', &mut line).map_err(io)? as u64;
            if n == 0 {
                break;
            }
            if line.last() != Some(&b'\n') {
                cut_bytes = n;
                break;
            }
            match std::str::from_utf8(&line).ok().and_then(Entry::decode) {
                Some(mut e) => {
                    // The row is read back by offset when the results are
                    // written (a large sweep does not hold them all); its
                    // warnings go to the manifest now, so they are kept.
                    let warnings = std::mem::take(&mut e.row.warnings);
                    e.row = CaseRow::new();
                    e.row.warnings = warnings;
                    entries.push((offset, e));
                }
                None => bad_lines += 1,
            }
            offset += n;
        }
        let file = OpenOptions::new().write(true).open(path).map_err(io)?;
        file.set_len(offset).map_err(io)?;
        let mut j = Journal {
            path: path.to_path_buf(),
            file,
            len: offset,
        };
        j.file.seek(SeekFrom::Start(offset)).map_err(io)?;
        Ok((
            j,
            Recovered {
                entries,
                cut_bytes,
                bad_lines,
            },
        ))
    }

    /// Appends one entry; returns its offset.
    pub(crate) fn append(&mut self, e: &Entry) -> Result<u64, SweepError> {
        let line = e.encode();
        let at = self.len;
        self.file
            .write_all(line.as_bytes())
            .map_err(|err| SweepError::io(&self.path, err))?;
        self.len += line.len() as u64;
        Ok(at)
    }

    /// Flushes the journal to disk.
    pub(crate) fn sync(&self) -> Result<(), SweepError> {
        self.file
            .sync_data()
            .map_err(|e| SweepError::io(&self.path, e))
    }
}

/// Reads entries back by offset.
pub(crate) struct JournalReader {
    path: PathBuf,
    reader: BufReader<File>,
    line: String,
}

impl JournalReader {
    pub(crate) fn open(path: &Path) -> Result<JournalReader, SweepError> {
        let file = File::open(path).map_err(|e| SweepError::io(path, e))?;
        Ok(JournalReader {
            path: path.to_path_buf(),
            reader: BufReader::new(file),
            line: String::new(),
        })
    }

    /// The entry at `offset`.
    pub(crate) fn read_at(&mut self, offset: u64) -> Result<Entry, SweepError> {
        let io = |e: std::io::Error| SweepError::io(&self.path, e);
        self.reader.seek(SeekFrom::Start(offset)).map_err(io)?;
        self.line.clear();
        self.reader.read_line(&mut self.line).map_err(io)?;
        Entry::decode(&self.line).ok_or_else(|| {
            SweepError::io_without_cause(
                &self.path,
                format!("the line at byte {offset} is not a journal entry"),
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entry(index: usize, outcome: Outcome) -> Entry {
        let mut row = CaseRow::new();
        row.push("a_m", 0.1 + 0.2);
        row.push("tiny", 1e-310);
        // serde_json without `float_roundtrip` reads this back 1 ulp off.
        row.push("hard", 0.49443279951810837);
        row.push("nan", f64::NAN);
        row.push("inf", f64::NEG_INFINITY);
        row.push("n", 42i64);
        row.push("text", "a, \"b\"\nc");
        row.push("flag", true);
        row.push("none", RowValue::Missing);
        Entry {
            index,
            case_id: format!("{index:04}-0123abcd"),
            input_hash: "0123abcd".repeat(8),
            tool_version: "0.1.0".into(),
            mcap: "summary".into(),
            outcome,
            error: (outcome == Outcome::Failed).then(|| "diverged".to_string()),
            elapsed_s: 0.25,
            row,
        }
    }

    #[test]
    fn entries_round_trip_exactly() {
        let e = entry(3, Outcome::Ok);
        let line = e.encode();
        assert!(line.ends_with('\n') && line.matches('\n').count() == 1);
        let back = Entry::decode(&line).unwrap();
        // NaN != NaN: compare the bits.
        for ((n1, v1), (n2, v2)) in e.row.columns.iter().zip(&back.row.columns) {
            assert_eq!(n1, n2);
            match (v1, v2) {
                (RowValue::Number(a), RowValue::Number(b)) => assert_eq!(a.to_bits(), b.to_bits()),
                _ => assert_eq!(v1, v2),
            }
        }
        assert_eq!(back.case_id, e.case_id);
        assert_eq!(back.outcome, Outcome::Ok);
        assert!(Entry::decode("{\"v\":1}").is_none());
        assert!(Entry::decode("not json").is_none());
    }

    #[test]
    fn recover_cuts_an_unfinished_line_and_appends_after_it() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("journal.jsonl");
        let mut j = Journal::create(&p).unwrap();
        let o0 = j.append(&entry(0, Outcome::Ok)).unwrap();
        let mut warned = entry(1, Outcome::Failed);
        warned.row.warnings = vec!["tyre forces become tensile".into()];
        let o1 = j.append(&warned).unwrap();
        drop(j);
        // A kill mid-line: half a line, no newline.
        let half = entry(2, Outcome::Ok).encode();
        let mut bytes = std::fs::read(&p).unwrap();
        let full_len = bytes.len() as u64;
        bytes.extend_from_slice(&half.as_bytes()[..half.len() / 2]);
        std::fs::write(&p, &bytes).unwrap();

        let (mut j, r) = Journal::recover(&p).unwrap();
        assert_eq!(r.entries.len(), 2);
        assert_eq!((r.entries[0].0, r.entries[1].0), (o0, o1));
        assert_eq!(r.entries[1].1.outcome, Outcome::Failed);
        // Rows are left in the file, their warnings are not.
        assert!(r.entries[0].1.row.columns.is_empty() && r.entries[1].1.row.columns.is_empty());
        assert_eq!(r.entries[1].1.row.warnings, ["tyre forces become tensile"]);
        assert!(r.entries[0].1.row.warnings.is_empty());
        assert_eq!(r.cut_bytes, (half.len() / 2) as u64);
        assert_eq!(r.bad_lines, 0);
        assert_eq!(std::fs::metadata(&p).unwrap().len(), full_len);
        let o2 = j.append(&entry(2, Outcome::Ok)).unwrap();
        assert_eq!(o2, full_len);
        drop(j);
        let mut rd = JournalReader::open(&p).unwrap();
        assert_eq!(rd.read_at(o2).unwrap().index, 2);
        assert_eq!(
            rd.read_at(o0).unwrap().encode(),
            entry(0, Outcome::Ok).encode()
        );
        let text = std::fs::read_to_string(&p).unwrap();
        assert_eq!(text.lines().count(), 3);
        assert!(text.lines().all(|l| Entry::decode(l).is_some()));
    }
}
