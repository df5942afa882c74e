//! Streaming MCAP logs for Foxglove.
//!
//! An [`McapLog`] writes JSON-encoded messages (`message_encoding = "json"`)
//! with `jsonschema` schemas into a chunked, compressed MCAP file with a
//! summary, statistics and chunk/message indexes, so viewers can seek.
//! Messages are written as they are computed: memory stays bounded by one
//! chunk (1 MiB by default) plus the indexes, whatever the run length.
//!
//! * `log_time = publish_time = t_ns`, the **simulation** time in
//!   nanoseconds, non-decreasing per channel (enforced).
//! * The file is written to a temporary name beside `path` and renamed to
//!   `path` by [`McapLog::finish`] (an [`AtomicFile`]); a log dropped
//!   without `finish` (error, panic, cancelled sweep) removes its
//!   temporary and never leaves a half-written file at `path`. A killed
//!   process can leave a temporary `.<name>.<random>.tmp` beside it.
//! * The writer never spawns threads (zstd runs with no worker threads on
//!   the calling thread), so a parallel sweep's writers use only the sweep's
//!   own pool. Output bytes depend only on what is written (no wall-clock
//!   time in the file): same input, same file.
//!
//! ```
//! use monorail_vbi_core::internals::io::mcap::{LogOptions, McapLog};
//! use monorail_vbi_core::internals::io::schema::{bridge_point_layout, BridgePointSample};
//!
//! let dir = std::env::temp_dir().join(format!("mcap-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&dir).unwrap();
//! let path = dir.join("run.mcap");
//! let mut log = McapLog::create(&path, &LogOptions::default())?;
//! let mid = log.add_flat_channel("/bridge/beam1/mid", &bridge_point_layout())?;
//! for step in 0..1000u64 {
//!     let t_ns = step * 1_000_000; // 1 kHz
//!     let sample = BridgePointSample { disp_vertical_m: -0.002, ..Default::default() };
//!     log.write_values(&mid, t_ns, &sample.values())?;
//! }
//! let summary = log.finish()?;
//! assert_eq!(summary.message_count, 1000);
//! # std::fs::remove_dir_all(&dir).unwrap();
//! # Ok::<(), monorail_vbi_core::internals::io::OutputError>(())
//! ```

use std::borrow::Cow;
use std::collections::BTreeMap;
use std::io::{Seek, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use ::mcap::records::{MessageHeader, Metadata};
use ::mcap::{Attachment, Compression, WriteOptions, Writer};
use serde::Serialize;

use super::OutputError;
use super::atomic::AtomicFile;
use super::foxglove::{
    FRAME_TRANSFORMS_SCHEMA, LOG_SCHEMA, SCENE_UPDATE_SCHEMA, frame_transforms_schema, log_schema,
    scene_update_schema,
};
use super::schema::{FlatLayout, INDICES_SCHEMA, IndexRow, IndicesMessage, indices_schema};

/// Schema encoding of every channel.
pub const SCHEMA_ENCODING: &str = "jsonschema";
/// Message encoding of every channel.
pub const MESSAGE_ENCODING: &str = "json";
/// Name of the metadata record holding the resolved case (dotted keys).
pub const CASE_METADATA: &str = "case";
/// Name of the metadata record holding the tool version and input hash.
pub const RUN_METADATA: &str = "monorail-vbi";
/// Name of the attachment holding the resolved case as TOML.
pub const CASE_ATTACHMENT: &str = "case.toml";
/// Media type of [`CASE_ATTACHMENT`].
pub const TOML_MEDIA_TYPE: &str = "application/toml";

/// Chunk compression.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LogCompression {
    /// zstd at `level` (0: zstd's own default, 3). The default is level 1:
    /// on our JSON (`benches/mcap_write.rs`) it is both faster and ~11 %
    /// smaller than level 3.
    Zstd {
        /// zstd level, 0 or 1..=19.
        level: u32,
    },
    /// LZ4 (faster, larger files).
    Lz4,
    /// No compression (chunks stay indexed).
    None,
}

/// How an MCAP log is written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LogOptions {
    /// Chunk compression (default zstd level 1).
    pub compression: LogCompression,
    /// Target uncompressed chunk size, bytes (default 1 MiB); it bounds the
    /// writer's memory.
    pub chunk_size_bytes: u64,
}

impl Default for LogOptions {
    fn default() -> Self {
        LogOptions {
            compression: LogCompression::Zstd { level: 1 },
            chunk_size_bytes: WriteOptions::DEFAULT_CHUNK_SIZE,
        }
    }
}

/// A channel of one [`McapLog`], returned by its `add_*_channel` methods.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ChannelHandle {
    log: u64,
    index: usize,
}

/// What a finished log holds.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub struct LogSummary {
    /// Final path of the file.
    pub path: PathBuf,
    /// File size, bytes.
    pub bytes: u64,
    /// Messages written.
    pub message_count: u64,
    /// Messages per topic.
    pub messages_per_topic: BTreeMap<String, u64>,
    /// Chunks written.
    pub chunk_count: u32,
    /// Attachments written.
    pub attachment_count: u32,
    /// Metadata records written.
    pub metadata_count: u32,
}

struct Channel {
    id: u16,
    topic: String,
    layout: Option<FlatLayout>,
    last_ns: Option<u64>,
    count: u64,
}

type FileWriter = Writer<AtomicFile>;

/// Distinguishes logs so a handle is never used with another log.
static NEXT_LOG_ID: AtomicU64 = AtomicU64::new(1);

/// A streaming MCAP writer; see the [module docs](self).
pub struct McapLog {
    path: PathBuf,
    id: u64,
    writer: Option<FileWriter>,
    channels: Vec<Channel>,
    /// Schema name → schema text, to refuse one name with two contents
    /// (Foxglove keys message definitions by schema name).
    schemas: BTreeMap<String, String>,
    /// Serialization buffer, reused for every message.
    buf: Vec<u8>,
}

impl std::fmt::Debug for McapLog {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("McapLog")
            .field("path", &self.path)
            .field("channels", &self.channels.len())
            .finish_non_exhaustive()
    }
}

impl McapLog {
    /// Starts a log that [`McapLog::finish`] will rename to `path`. The
    /// directory must exist.
    pub fn create(path: impl AsRef<Path>, options: &LogOptions) -> Result<Self, OutputError> {
        let path = path.as_ref().to_path_buf();
        let file = AtomicFile::create(&path)?;
        let compression = match options.compression {
            LogCompression::Zstd { .. } => Some(Compression::Zstd),
            LogCompression::Lz4 => Some(Compression::Lz4),
            LogCompression::None => None,
        };
        let level = match options.compression {
            LogCompression::Zstd { level } => level,
            _ => 0,
        };
        let writer = WriteOptions::new()
            .compression(compression)
            .compression_level(level)
            // Never spawn zstd worker threads: compression runs on the
            // calling thread (a parallel sweep would otherwise start one
            // thread per core per writer).
            .compression_threads(0)
            .chunk_size(Some(options.chunk_size_bytes.max(1)))
            .library(format!(
                "monorail-vbi/{}; {}",
                crate::VERSION,
                ::mcap::LIBRARY_IDENTIFIER
            ))
            .create(file)
            .map_err(|e| OutputError::mcap(path.display(), "", e))?;
        Ok(McapLog {
            path,
            id: NEXT_LOG_ID.fetch_add(1, Ordering::Relaxed),
            writer: Some(writer),
            channels: Vec::new(),
            schemas: BTreeMap::new(),
            buf: Vec::with_capacity(4096),
        })
    }

    /// The final path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Adds a channel on `topic` with a JSON Schema (`schema_json`, the
    /// schema text) named `schema_name`. Topics are unique per log.
    pub fn add_json_channel(
        &mut self,
        topic: &str,
        schema_name: &str,
        schema_json: &str,
    ) -> Result<ChannelHandle, OutputError> {
        self.add_channel(topic, schema_name, schema_json, None)
    }

    /// Adds a channel of flat numeric messages described by `layout`; its
    /// schema is [`FlatLayout::json_schema`]. Write with
    /// [`McapLog::write_values`].
    pub fn add_flat_channel(
        &mut self,
        topic: &str,
        layout: &FlatLayout,
    ) -> Result<ChannelHandle, OutputError> {
        if let Err((what, name, reason)) = layout.check_names() {
            return Err(self.invalid(what, &name, reason));
        }
        let schema = layout.json_schema().to_string();
        self.add_channel(topic, layout.schema_name(), &schema, Some(layout.clone()))
    }

    /// Adds a `foxglove.SceneUpdate` channel (schema
    /// [`scene_update_schema`]); write [`super::foxglove::SceneUpdate`]s
    /// with [`McapLog::write`].
    pub fn add_scene_channel(&mut self, topic: &str) -> Result<ChannelHandle, OutputError> {
        let schema = scene_update_schema().to_string();
        self.add_channel(topic, SCENE_UPDATE_SCHEMA, &schema, None)
    }

    /// Adds a `foxglove.FrameTransforms` channel (schema
    /// [`frame_transforms_schema`]); write
    /// [`super::foxglove::FrameTransforms`] with [`McapLog::write`].
    pub fn add_transforms_channel(&mut self, topic: &str) -> Result<ChannelHandle, OutputError> {
        let schema = frame_transforms_schema().to_string();
        self.add_channel(topic, FRAME_TRANSFORMS_SCHEMA, &schema, None)
    }

    /// Adds a `foxglove.Log` channel (schema [`log_schema`]); write
    /// [`super::foxglove::Log`] messages with [`McapLog::write`].
    pub fn add_log_channel(&mut self, topic: &str) -> Result<ChannelHandle, OutputError> {
        let schema = log_schema().to_string();
        self.add_channel(topic, LOG_SCHEMA, &schema, None)
    }

    /// Adds the `/indices` channel (schema [`indices_schema`] over the
    /// index `kinds`); write the summary once with
    /// [`McapLog::write_indices`].
    pub fn add_indices_channel(
        &mut self,
        topic: &str,
        kinds: &[serde_json::Value],
    ) -> Result<ChannelHandle, OutputError> {
        let schema = indices_schema(kinds).to_string();
        self.add_channel(topic, INDICES_SCHEMA, &schema, None)
    }

    /// Writes the summary indices (`summary.json` rows) at `t_ns`, usually
    /// the end time, as an [`IndicesMessage`].
    pub fn write_indices<K: serde::Serialize>(
        &mut self,
        channel: &ChannelHandle,
        t_ns: u64,
        rows: Vec<IndexRow<'_, K>>,
    ) -> Result<(), OutputError> {
        self.write(channel, t_ns, &IndicesMessage::new(ns_to_s(t_ns), rows))
    }

    fn add_channel(
        &mut self,
        topic: &str,
        schema_name: &str,
        schema_json: &str,
        layout: Option<FlatLayout>,
    ) -> Result<ChannelHandle, OutputError> {
        check_topic(topic).map_err(|reason| self.invalid("topic", topic, reason))?;
        if self.channels.iter().any(|c| c.topic == topic) {
            return Err(self.invalid("topic", topic, "added twice to this log".into()));
        }
        if schema_name.is_empty() {
            return Err(self.invalid("schema", schema_name, "the name is empty".into()));
        }
        match serde_json::from_str::<serde_json::Value>(schema_json) {
            Ok(serde_json::Value::Object(_)) => {}
            Ok(_) => {
                return Err(self.invalid("schema", schema_name, "not a JSON object".into()));
            }
            Err(e) => {
                return Err(self.invalid("schema", schema_name, format!("not JSON: {e}")));
            }
        }
        if let Some(previous) = self.schemas.get(schema_name)
            && previous != schema_json
        {
            return Err(self.invalid(
                "schema",
                schema_name,
                "used twice with different contents (give each layout its own name)".into(),
            ));
        }
        let path = self.path.display().to_string();
        let writer = self.writer_mut()?;
        let added = writer
            .add_schema(schema_name, SCHEMA_ENCODING, schema_json.as_bytes())
            .and_then(|schema_id| {
                writer.add_channel(schema_id, topic, MESSAGE_ENCODING, &BTreeMap::new())
            });
        let id =
            added.map_err(|e| OutputError::mcap(path, format!("cannot add channel {topic}"), e))?;
        self.schemas
            .insert(schema_name.to_string(), schema_json.to_string());
        self.channels.push(Channel {
            id,
            topic: topic.to_string(),
            layout,
            last_ns: None,
            count: 0,
        });
        Ok(ChannelHandle {
            log: self.id,
            index: self.channels.len() - 1,
        })
    }

    /// Writes `message` as JSON on `channel` at simulation time `t_ns`
    /// (`log_time = publish_time = t_ns`). Fails if `t_ns` is earlier than
    /// the channel's previous message, or if the message holds a value JSON
    /// cannot represent (NaN, ±∞: serde_json would write `null`).
    pub fn write<T: Serialize + ?Sized>(
        &mut self,
        channel: &ChannelHandle,
        t_ns: u64,
        message: &T,
    ) -> Result<(), OutputError> {
        let index = self.check_channel(channel, t_ns)?;
        self.buf.clear();
        let mut ser = serde_json::Serializer::with_formatter(&mut self.buf, NoNullFormatter);
        if let Err(e) = message.serialize(&mut ser) {
            return Err(self.encode_error(index, t_ns, e));
        }
        self.write_buffer(index, t_ns)
    }

    /// Writes one flat message on a channel added with
    /// [`McapLog::add_flat_channel`]: `t_s` (from `t_ns`) then `values` in
    /// layout order. `values.len()` must equal the layout's.
    pub fn write_values(
        &mut self,
        channel: &ChannelHandle,
        t_ns: u64,
        values: &[f64],
    ) -> Result<(), OutputError> {
        let index = self.check_channel(channel, t_ns)?;
        let ch = &self.channels[index];
        let Some(layout) = ch.layout.as_ref() else {
            return Err(OutputError::Mismatch {
                path: self.path.display().to_string(),
                what: format!("channel {}", ch.topic),
                expected: "a flat channel (add_flat_channel)".into(),
                got: "a JSON channel: use write()".into(),
            });
        };
        if values.len() != layout.len() {
            return Err(OutputError::Mismatch {
                path: self.path.display().to_string(),
                what: format!("values on {} ({})", ch.topic, layout.schema_name()),
                expected: layout.len().to_string(),
                got: values.len().to_string(),
            });
        }
        self.buf.clear();
        if let Err(message) = layout.write_json(ns_to_s(t_ns), values, &mut self.buf) {
            return Err(OutputError::Encode {
                path: self.path.display().to_string(),
                topic: ch.topic.clone(),
                t_ns,
                message,
            });
        }
        self.write_buffer(index, t_ns)
    }

    /// Attaches a file (e.g. the case TOML), `log_time = create_time = 0`.
    pub fn attach(&mut self, name: &str, media_type: &str, data: &[u8]) -> Result<(), OutputError> {
        let path = self.path.display().to_string();
        let attachment = Attachment {
            log_time: 0,
            create_time: 0,
            name: name.to_string(),
            media_type: media_type.to_string(),
            data: Cow::Borrowed(data),
        };
        self.writer_mut()?
            .attach(&attachment)
            .map_err(|e| OutputError::mcap(path, format!("cannot attach {name}"), e))
    }

    /// Writes a metadata record (string → string map).
    pub fn metadata(
        &mut self,
        name: &str,
        entries: &BTreeMap<String, String>,
    ) -> Result<(), OutputError> {
        let path = self.path.display().to_string();
        let record = Metadata {
            name: name.to_string(),
            metadata: entries.clone(),
        };
        self.writer_mut()?
            .write_metadata(&record)
            .map_err(|e| OutputError::mcap(path, format!("cannot write metadata {name}"), e))
    }

    /// Records the resolved case from its parts (a label, the resolved
    /// tree, its TOML text and its input hash): metadata [`CASE_METADATA`]
    /// (every key by its dotted path), metadata [`RUN_METADATA`] (tool
    /// version, input hash, case label) and the attachment
    /// [`CASE_ATTACHMENT`] (the resolved case as TOML, re-readable as a case
    /// file).
    pub fn write_case(
        &mut self,
        label: &str,
        tree: &toml::Table,
        toml_text: &str,
        input_hash: &str,
    ) -> Result<(), OutputError> {
        let run = BTreeMap::from([
            ("tool_version".to_string(), crate::VERSION.to_string()),
            ("input_hash".to_string(), input_hash.to_string()),
            ("case_label".to_string(), label.to_string()),
        ]);
        self.metadata(RUN_METADATA, &run)?;
        self.metadata(CASE_METADATA, &flatten_toml(tree))?;
        self.attach(CASE_ATTACHMENT, TOML_MEDIA_TYPE, toml_text.as_bytes())
    }

    /// Writes the summary and indexes, closes the file and renames it to its
    /// final path. Until this returns `Ok`, nothing exists at that path.
    pub fn finish(mut self) -> Result<LogSummary, OutputError> {
        let path_s = self.path.display().to_string();
        let mut writer = self
            .writer
            .take()
            .ok_or_else(|| OutputError::write_without_cause(&path_s, "already finished"))?;
        let summary = writer
            .finish()
            .map_err(|e| OutputError::mcap(&path_s, "", e))?;
        let mut file = writer.into_inner();
        let bytes = file
            .stream_position()
            .map_err(|e| OutputError::write(&path_s, "", e))?;
        // On failure the temporary is removed.
        file.commit()?;
        let stats = summary.stats.unwrap_or_default();
        let messages_per_topic = self
            .channels
            .iter()
            .map(|c| (c.topic.clone(), c.count))
            .collect();
        Ok(LogSummary {
            path: self.path.clone(),
            bytes,
            message_count: stats.message_count,
            messages_per_topic,
            chunk_count: stats.chunk_count,
            attachment_count: stats.attachment_count,
            metadata_count: stats.metadata_count,
        })
    }

    fn writer_mut(&mut self) -> Result<&mut FileWriter, OutputError> {
        let path = self.path.display().to_string();
        self.writer
            .as_mut()
            .ok_or_else(|| OutputError::write_without_cause(path, "the log is finished"))
    }

    /// Checks the handle belongs to this log and time does not go back;
    /// returns the channel index.
    fn check_channel(&self, channel: &ChannelHandle, t_ns: u64) -> Result<usize, OutputError> {
        let Some(ch) = self
            .channels
            .get(channel.index)
            .filter(|_| channel.log == self.id)
        else {
            return Err(OutputError::Mismatch {
                path: self.path.display().to_string(),
                what: "channel handle".into(),
                expected: "a handle returned by this log".into(),
                got: "a handle of another log".into(),
            });
        };
        match ch.last_ns {
            Some(previous_ns) if t_ns < previous_ns => Err(OutputError::TimeWentBack {
                path: self.path.display().to_string(),
                topic: ch.topic.clone(),
                t_ns,
                previous_ns,
            }),
            _ => Ok(channel.index),
        }
    }

    fn write_buffer(&mut self, index: usize, t_ns: u64) -> Result<(), OutputError> {
        let path = &self.path;
        let ch = &mut self.channels[index];
        let header = MessageHeader {
            channel_id: ch.id,
            // Sequence numbers count per channel from 0 (wrapping after
            // 2^32 messages, as the format's u32 allows).
            sequence: ch.count as u32,
            log_time: t_ns,
            publish_time: t_ns,
        };
        let Some(writer) = self.writer.as_mut() else {
            return Err(OutputError::write_without_cause(
                path.display(),
                "the log is finished",
            ));
        };
        writer
            .write_to_known_channel(&header, &self.buf)
            .map_err(|e| {
                OutputError::mcap(
                    path.display(),
                    format!("cannot write a message on {}", ch.topic),
                    e,
                )
            })?;
        ch.last_ns = Some(t_ns);
        ch.count += 1;
        Ok(())
    }

    fn encode_error(&self, index: usize, t_ns: u64, e: serde_json::Error) -> OutputError {
        let message = if e.is_io() {
            "a value is NaN or infinite (or null), which JSON messages cannot hold".to_string()
        } else {
            e.to_string()
        };
        OutputError::Encode {
            path: self.path.display().to_string(),
            topic: self
                .channels
                .get(index)
                .map(|c| c.topic.clone())
                .unwrap_or_default(),
            t_ns,
            message,
        }
    }

    fn invalid(&self, what: &'static str, name: &str, reason: String) -> OutputError {
        OutputError::InvalidName {
            path: self.path.display().to_string(),
            what,
            name: name.to_string(),
            reason,
        }
    }
}

impl Drop for McapLog {
    fn drop(&mut self) {
        // Not finished: hand the stream back without writing a summary
        // (the mcap writer's own drop would write one); dropping the
        // temporary file then removes it.
        if let Some(writer) = self.writer.take() {
            drop(writer.into_inner());
        }
    }
}

/// A topic is `/`-separated non-empty parts of ASCII letters, digits, `_`,
/// `-` and `.`, starting with `/` (`/bridge/beam1/mid`).
fn check_topic(topic: &str) -> Result<(), String> {
    let Some(rest) = topic.strip_prefix('/') else {
        return Err("a topic starts with '/'".into());
    };
    let ok_part = |p: &str| {
        !p.is_empty()
            && p.chars()
                .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
    };
    if rest.split('/').all(ok_part) {
        Ok(())
    } else {
        Err("topic parts are non-empty ASCII letters, digits, '_', '-', '.'".into())
    }
}

/// `/bridge/<beam>/<point>`.
pub fn bridge_topic(beam: &str, point: &str) -> String {
    format!("/bridge/{beam}/{point}")
}

/// `/vehicle/<car>/body`.
pub fn body_topic(car: &str) -> String {
    format!("/vehicle/{car}/body")
}

/// `/vehicle/<car>/tyres`.
pub fn tyres_topic(car: &str) -> String {
    format!("/vehicle/{car}/tyres")
}

/// The summary topic, written once.
pub const INDICES_TOPIC: &str = "/indices";
/// The 3D scene topic.
pub const SCENE_TOPIC: &str = "/scene";
/// The train's position and speed.
pub const TRAIN_TOPIC: &str = "/train";
/// The cars' frames (`foxglove.FrameTransforms`).
pub const TF_TOPIC: &str = "/tf";
/// The run's warnings (`foxglove.Log`).
pub const LOG_TOPIC: &str = "/log";
/// Name of the metadata record holding the summary indices (known before
/// playback starts, unlike the `/indices` message at the end time).
pub const INDICES_METADATA: &str = "indices";

/// Every key of a TOML tree by its dotted path (`train.speed_kmh`), arrays
/// of tables as `a[0].b`; strings unquoted, other values as inline TOML.
pub fn flatten_toml(tree: &toml::Table) -> BTreeMap<String, String> {
    fn walk(prefix: &str, value: &toml::Value, out: &mut BTreeMap<String, String>) {
        match value {
            toml::Value::Table(t) => {
                for (k, v) in t {
                    let key = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    walk(&key, v, out);
                }
            }
            toml::Value::Array(a) if !a.is_empty() && a.iter().all(toml::Value::is_table) => {
                for (i, v) in a.iter().enumerate() {
                    walk(&format!("{prefix}[{i}]"), v, out);
                }
            }
            toml::Value::String(s) => {
                out.insert(prefix.to_string(), s.clone());
            }
            other => {
                out.insert(prefix.to_string(), other.to_string());
            }
        }
    }
    let mut out = BTreeMap::new();
    for (k, v) in tree {
        walk(k, v, &mut out);
    }
    out
}

/// Checks that the MCAP file at `path` is complete: it starts with the
/// MCAP magic, ends with a footer and its magic, and its summary section
/// (which [`McapLog::finish`] always writes) parses, with statistics.
/// Returns the message count from the statistics. Only the start and the
/// summary are read (seeking), not the whole file.
///
/// A truncated, empty or foreign file fails with the reader's reason:
/// `sweep --resume` reruns a case whose log fails this.
pub fn verify_file(path: &Path) -> Result<u64, String> {
    use ::mcap::sans_io::{SummaryReadEvent, SummaryReader, SummaryReaderOptions};
    use std::io::Read;
    let mut f = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let size = f.metadata().map_err(|e| e.to_string())?.len();
    let mut magic = [0u8; 8];
    f.read_exact(&mut magic)
        .map_err(|_| format!("{size} bytes: too short for an MCAP file"))?;
    if magic[..] != *::mcap::MAGIC {
        return Err("does not start with the MCAP magic".into());
    }
    let mut reader =
        SummaryReader::new_with_options(SummaryReaderOptions::default().with_file_size(size));
    while let Some(event) = reader.next_event() {
        match event.map_err(|e| format!("unreadable summary or footer: {e}"))? {
            SummaryReadEvent::ReadRequest(n) => {
                let read = f.read(reader.insert(n)).map_err(|e| e.to_string())?;
                reader.notify_read(read);
            }
            SummaryReadEvent::SeekRequest(to) => {
                let pos = f.seek(to).map_err(|e| e.to_string())?;
                reader.notify_seeked(pos);
            }
        }
    }
    let summary = reader
        .finish()
        .ok_or("no summary section (the file was not finished)")?;
    let stats = summary
        .stats
        .ok_or("no statistics in the summary (the file was not finished)")?;
    Ok(stats.message_count)
}

/// Decimates a stream of step times to a fixed rate of simulation time
/// (e.g. `/scene` at 30 Hz from 1 kHz steps): due at the first step of
/// every period, deterministic.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Throttle {
    period_ns: u64,
    next_ns: u64,
}

impl Throttle {
    /// At most one event per `1 / rate_hz` of simulation time (a rate that
    /// is not positive and finite means every step).
    pub fn hz(rate_hz: f64) -> Self {
        let period = 1e9 / rate_hz;
        let period_ns = if period.is_finite() && period >= 1.0 {
            period.round() as u64
        } else {
            1
        };
        Throttle {
            period_ns,
            next_ns: 0,
        }
    }

    /// Whether an event is due at `t_ns`; if so, schedules the next one.
    pub fn due(&mut self, t_ns: u64) -> bool {
        if t_ns < self.next_ns {
            return false;
        }
        self.next_ns = (t_ns / self.period_ns + 1) * self.period_ns;
        true
    }
}

/// Simulation time in ns from a step count and a step in ns (exact, no
/// accumulated rounding).
pub fn step_time_ns(step: u64, dt_ns: u64) -> u64 {
    step.saturating_mul(dt_ns)
}

/// Seconds from nanoseconds, correctly rounded (`t_ns / 1e9`, so that
/// 11 ms prints as `0.011`, not `0.011000000000000001`).
pub fn ns_to_s(t_ns: u64) -> f64 {
    t_ns as f64 / 1e9
}

/// JSON formatter that refuses `null`: serde_json writes NaN and ±∞ as
/// `null`, which our schemas (numbers) reject; failing loudly here names
/// the topic and time instead.
struct NoNullFormatter;

impl serde_json::ser::Formatter for NoNullFormatter {
    fn write_null<W: ?Sized + Write>(&mut self, _writer: &mut W) -> std::io::Result<()> {
        Err(std::io::Error::other("null"))
    }
}

#[cfg(test)]
pub(crate) mod tests;
