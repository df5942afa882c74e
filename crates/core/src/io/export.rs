//! Time histories of an MCAP log as CSV files (`monorail-vbi export`):
//! one file per flat topic, `<out>/<topic>.csv` (`/bridge/0/s1-mid` →
//! `bridge/0/s1-mid.csv`), header `t_s` then the topic's fields in schema
//! order (every name carries its unit, as in the log), one row per message.
//!
//! The log is read as a stream (the `mcap` crate's `LinearReader`, chunks
//! decompressed one at a time), so memory does not grow with the file.
//! Numbers are written as they are in the log (shortest round-trip form).
//! Structured topics (`/indices`, `/log`, `/scene`, `/tf`) are not tables
//! and are left out. Everything is written into a temporary directory beside
//! `out` and renamed to `out` when complete: an error leaves nothing.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Read, Write};
use std::path::{Path, PathBuf};

use ::mcap::records::Record;
use ::mcap::sans_io::linear_reader::{LinearReadEvent, LinearReader};
use serde_json::Value;

use super::OutputError;
use super::schema::TIME_FIELD;

/// Why an export failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ExportError {
    /// The input is not a readable MCAP log with time histories, or the
    /// output directory is not usable (the user's input: exit status 2).
    #[error("{path}: {message}")]
    Input {
        /// The file or directory.
        path: String,
        /// What is wrong (without its cause).
        message: String,
        /// The cause (an I/O, MCAP or JSON error), if any.
        #[source]
        source: Option<Box<dyn std::error::Error + Send + Sync>>,
    },
    /// A file could not be written.
    #[error(transparent)]
    Output(#[from] OutputError),
}

/// One CSV file written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ExportedTopic {
    /// The topic.
    pub topic: String,
    /// The file, relative to the output directory.
    pub file: PathBuf,
    /// Columns, `t_s` first.
    pub columns: Vec<String>,
    /// Rows (messages).
    pub rows: u64,
}

/// What an export wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ExportSummary {
    /// The output directory.
    pub out_dir: PathBuf,
    /// The files, by topic.
    pub topics: Vec<ExportedTopic>,
    /// Structured topics left out.
    pub skipped: Vec<String>,
}

/// A flat schema's columns (`t_s` first, then the `required` order), or
/// `None` for a structured message type.
fn flat_columns(schema: &[u8]) -> Option<Vec<String>> {
    let doc: Value = serde_json::from_slice(schema).ok()?;
    let props = doc.get("properties")?.as_object()?;
    let required: Vec<String> = doc
        .get("required")?
        .as_array()?
        .iter()
        .map(|v| v.as_str().map(str::to_string))
        .collect::<Option<_>>()?;
    let numeric = props
        .values()
        .all(|p| p.get("type").and_then(Value::as_str) == Some("number"));
    (numeric && required.first().map(String::as_str) == Some(TIME_FIELD)).then_some(required)
}

/// `/bridge/0/s1-mid` → `bridge/0/s1-mid.csv`. Topic parts are checked by
/// the writer (`[A-Za-z0-9_.-]`); a part `.` or `..`, or any other character,
/// is refused so that a foreign file cannot write outside `out`.
fn topic_file(topic: &str) -> Option<PathBuf> {
    let rest = topic.strip_prefix('/')?;
    let mut p = PathBuf::new();
    for part in rest.split('/') {
        let ok = !part.is_empty()
            && part != "."
            && part != ".."
            && part
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'));
        if !ok {
            return None;
        }
        p.push(part);
    }
    p.set_extension(match p.extension() {
        Some(e) => format!("{}.csv", e.to_string_lossy()),
        None => "csv".into(),
    });
    Some(p)
}

struct Open {
    topic: String,
    file: PathBuf,
    columns: Vec<String>,
    out: BufWriter<File>,
    rows: u64,
}

/// Writes every flat topic of the MCAP file `mcap_path` as CSV into
/// `out_dir` (which must not exist, or be an empty directory); see the
/// [module docs](self).
pub fn export_csv(mcap_path: &Path, out_dir: &Path) -> Result<ExportSummary, ExportError> {
    let input = |message: String| ExportError::Input {
        path: mcap_path.display().to_string(),
        message,
        source: None,
    };
    let input_from =
        |message: &str, e: Box<dyn std::error::Error + Send + Sync>| ExportError::Input {
            path: mcap_path.display().to_string(),
            message: message.to_string(),
            source: Some(e),
        };
    let write_err = |path: &Path, e: std::io::Error| {
        ExportError::Output(OutputError::write(path.display(), "", e))
    };
    let mut f = File::open(mcap_path).map_err(|e| input_from("cannot open", e.into()))?;
    if !f.metadata().map(|m| m.is_file()).unwrap_or(false) {
        return Err(input("not a regular file".into()));
    }
    if out_dir.exists() {
        let empty = std::fs::read_dir(out_dir)
            .map(|mut d| d.next().is_none())
            .unwrap_or(false);
        if !empty {
            return Err(ExportError::Input {
                path: out_dir.display().to_string(),
                message: "already exists and is not an empty directory: give a new directory"
                    .into(),
                source: None,
            });
        }
    }
    let parent = match out_dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&parent).map_err(|e| write_err(&parent, e))?;
    let name = out_dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "export".into());
    // Removed on drop unless renamed into place.
    let tmp = tempfile::Builder::new()
        .prefix(&format!(".{name}."))
        .suffix(".tmp")
        .tempdir_in(&parent)
        .map_err(|e| write_err(&parent, e))?;

    let mut schemas: BTreeMap<u16, Option<Vec<String>>> = BTreeMap::new();
    // Channel id → index into `open` (None: a structured topic).
    let mut channels: BTreeMap<u16, Option<usize>> = BTreeMap::new();
    let mut open: Vec<Open> = Vec::new();
    let mut skipped = Vec::new();
    let mut reader = LinearReader::new();
    let mut magic_seen = false;
    while let Some(event) = reader.next_event() {
        let event = event.map_err(|e| input_from("not a readable MCAP file", e.into()))?;
        match event {
            LinearReadEvent::ReadRequest(n) => {
                let read = f
                    .read(reader.insert(n))
                    .map_err(|e| input_from("cannot read", e.into()))?;
                reader.notify_read(read);
            }
            LinearReadEvent::Record { opcode, data } => {
                magic_seen = true;
                let record = ::mcap::parse_record(opcode, data)
                    .map_err(|e| input_from("a record cannot be read", e.into()))?;
                match record {
                    Record::Schema { header, data } => {
                        let cols = (header.encoding == super::mcap::SCHEMA_ENCODING)
                            .then(|| flat_columns(&data))
                            .flatten();
                        schemas.insert(header.id, cols);
                    }
                    Record::Channel(ch) => {
                        if channels.contains_key(&ch.id) {
                            continue;
                        }
                        let cols = schemas.get(&ch.schema_id).cloned().flatten();
                        let slot = match (cols, ch.message_encoding.as_str()) {
                            (Some(columns), super::mcap::MESSAGE_ENCODING) => {
                                let rel = topic_file(&ch.topic).ok_or_else(|| {
                                    input(format!("topic {:?} is not a file name", ch.topic))
                                })?;
                                let path = tmp.path().join(&rel);
                                if let Some(dir) = path.parent() {
                                    std::fs::create_dir_all(dir).map_err(|e| write_err(dir, e))?;
                                }
                                let file = File::create(&path).map_err(|e| write_err(&path, e))?;
                                let mut out = BufWriter::new(file);
                                writeln!(out, "{}", columns.join(","))
                                    .map_err(|e| write_err(&path, e))?;
                                open.push(Open {
                                    topic: ch.topic.clone(),
                                    file: rel,
                                    columns,
                                    out,
                                    rows: 0,
                                });
                                Some(open.len() - 1)
                            }
                            _ => {
                                skipped.push(ch.topic.clone());
                                None
                            }
                        };
                        channels.insert(ch.id, slot);
                    }
                    Record::Message { header, data } => {
                        let Some(slot) = channels.get(&header.channel_id) else {
                            return Err(input(format!(
                                "a message on channel {} before its channel record",
                                header.channel_id
                            )));
                        };
                        let Some(k) = *slot else { continue };
                        let o = &mut open[k];
                        let msg: serde_json::Map<String, Value> = serde_json::from_slice(&data)
                            .map_err(|e| {
                                input_from(
                                    &format!(
                                        "{} at {} ns: not a JSON object",
                                        o.topic, header.log_time
                                    ),
                                    e.into(),
                                )
                            })?;
                        let path = &o.file;
                        for (j, c) in o.columns.iter().enumerate() {
                            let Some(Value::Number(v)) = msg.get(c) else {
                                return Err(input(format!(
                                    "{} at {} ns: field {c} is missing or not a number",
                                    o.topic, header.log_time
                                )));
                            };
                            let sep = if j == 0 { "" } else { "," };
                            write!(o.out, "{sep}{v}").map_err(|e| write_err(path, e))?;
                        }
                        writeln!(o.out).map_err(|e| write_err(path, e))?;
                        o.rows += 1;
                    }
                    _ => {}
                }
            }
        }
    }
    if !magic_seen {
        return Err(input("not an MCAP file (no records)".into()));
    }
    if open.is_empty() {
        return Err(input(
            "has no time-history topic to export (a log written with --mcap summary holds only the case and the indices)"
                .into(),
        ));
    }
    let mut topics = Vec::with_capacity(open.len());
    for o in open {
        let path = tmp.path().join(&o.file);
        let file = o
            .out
            .into_inner()
            .map_err(|e| write_err(&path, e.into_error()))?;
        file.sync_all().map_err(|e| write_err(&path, e))?;
        topics.push(ExportedTopic {
            topic: o.topic,
            file: o.file,
            columns: o.columns,
            rows: o.rows,
        });
    }
    let tmp_path = tmp.keep();
    if out_dir.exists() {
        // An empty directory (checked above): replaced by the export.
        let _ = std::fs::remove_dir(out_dir);
    }
    if let Err(e) = std::fs::rename(&tmp_path, out_dir) {
        let _ = std::fs::remove_dir_all(&tmp_path);
        return Err(write_err(out_dir, e));
    }
    topics.sort_by(|a, b| a.topic.cmp(&b.topic));
    skipped.sort();
    Ok(ExportSummary {
        out_dir: out_dir.to_path_buf(),
        topics,
        skipped,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn input_errors_keep_their_cause_as_source() {
        use crate::io::mcap::tests::chain;
        use std::error::Error as _;
        let d = tempfile::tempdir().unwrap();
        let missing = d.path().join("missing.mcap");
        let e = export_csv(&missing, &d.path().join("out")).unwrap_err();
        assert!(matches!(e, ExportError::Input { .. }), "{e}");
        let io = e
            .source()
            .and_then(|s| s.downcast_ref::<std::io::Error>())
            .expect("an io::Error source");
        assert_eq!(e.to_string(), format!("{}: cannot open", missing.display()));
        assert_eq!(
            chain(&e),
            format!("{}: cannot open: {io}", missing.display())
        );
        // Not an MCAP file: the library's error is the source.
        let text = d.path().join("text.mcap");
        std::fs::write(&text, b"not an mcap file at all").unwrap();
        let e = export_csv(&text, &d.path().join("out")).unwrap_err();
        let m = e
            .source()
            .and_then(|s| s.downcast_ref::<::mcap::McapError>())
            .expect("an McapError source");
        assert_eq!(
            chain(&e),
            format!("{}: not a readable MCAP file: {m}", text.display())
        );
    }

    #[test]
    fn topics_map_to_relative_csv_paths_only() {
        assert_eq!(
            topic_file("/bridge/0/s1-mid"),
            Some(PathBuf::from("bridge/0/s1-mid.csv"))
        );
        assert_eq!(topic_file("/train"), Some(PathBuf::from("train.csv")));
        assert_eq!(topic_file("/a/v1.2"), Some(PathBuf::from("a/v1.2.csv")));
        for bad in ["train", "/../x", "/a//b", "/a/./b", "/a b", "/"] {
            assert_eq!(topic_file(bad), None, "{bad}");
        }
    }

    #[test]
    fn only_flat_numeric_schemas_are_tables() {
        let flat = br#"{"properties":{"t_s":{"type":"number"},"a_m":{"type":"number"}},"required":["t_s","a_m"]}"#;
        assert_eq!(flat_columns(flat), Some(vec!["t_s".into(), "a_m".into()]));
        let nested = br#"{"properties":{"t_s":{"type":"number"},"rows":{"type":"array"}},"required":["t_s","rows"]}"#;
        assert_eq!(flat_columns(nested), None);
        let no_time = br#"{"properties":{"a_m":{"type":"number"}},"required":["a_m"]}"#;
        assert_eq!(flat_columns(no_time), None);
        assert_eq!(flat_columns(b"not json"), None);
    }
}
