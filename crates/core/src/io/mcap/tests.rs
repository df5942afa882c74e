//! Unit tests of the MCAP writer. The files are read back with the `mcap`
//! crate's reader here; the independent readers (Python `mcap`, Foxglove's
//! `@mcap/core`) check the samples written by `tests/mcap_samples.rs`.

use super::*;
use crate::io::atomic::tests::entries;
use crate::io::schema::{BridgePointSample, FlatLayout, bridge_point_layout};
use std::fs;

fn dir() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

fn two_field() -> FlatLayout {
    FlatLayout::new("test.Two", "two numbers")
        .field("a_m", "m", "a")
        .field("b_N", "N", "b")
}

#[test]
fn messages_round_trip_with_times_schema_and_encoding() {
    let d = dir();
    let path = d.path().join("rt.mcap");
    let mut log = McapLog::create(&path, &LogOptions::default()).unwrap();
    let flat = log.add_flat_channel("/flat", &two_field()).unwrap();
    let json = log
        .add_json_channel("/json", "test.Any", r#"{"type":"object"}"#)
        .unwrap();
    let values = [
        [0.1, -2.5e-7],
        [1.0 / 3.0, 6.02e23],
        [f64::MIN_POSITIVE, -0.0],
    ];
    for (i, v) in values.iter().enumerate() {
        log.write_values(&flat, i as u64 * 1_000_000, v).unwrap();
    }
    log.write(&json, 5, &serde_json::json!({"k": [1, 2]}))
        .unwrap();
    // Equal times are allowed (non-decreasing).
    log.write(&json, 5, &serde_json::json!({"k": []})).unwrap();
    let summary = log.finish().unwrap();
    assert_eq!(summary.message_count, 5);
    assert_eq!(summary.messages_per_topic["/flat"], 3);
    assert_eq!(summary.bytes, fs::metadata(&path).unwrap().len());
    assert_eq!(entries(d.path()), ["rt.mcap"], "temporary left behind");

    let bytes = fs::read(&path).unwrap();
    let mut flat_seen = 0;
    for m in ::mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        assert_eq!(m.log_time, m.publish_time);
        assert_eq!(m.channel.message_encoding, MESSAGE_ENCODING);
        let schema = m.channel.schema.as_ref().unwrap();
        assert_eq!(schema.encoding, SCHEMA_ENCODING);
        let v: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
        if m.channel.topic == "/flat" {
            assert_eq!(schema.name, "test.Two");
            let want = values[flat_seen];
            // serde_json writes the shortest round-trip form (ryu) and
            // parses it back to within 1 ulp.
            for (key, w) in [("a_m", want[0]), ("b_N", want[1])] {
                let got = v[key].as_f64().unwrap();
                assert!(
                    (got - w).abs() <= w.abs() * f64::EPSILON,
                    "{key}: {got} vs {w}"
                );
            }
            let t_s = v["t_s"].as_f64().unwrap();
            assert!((t_s - ns_to_s(m.log_time)).abs() <= t_s * f64::EPSILON);
            assert_eq!(m.sequence as usize, flat_seen);
            flat_seen += 1;
        } else {
            assert_eq!(m.log_time, 5);
        }
    }
    assert_eq!(flat_seen, 3);
}

#[test]
fn summary_has_statistics_chunk_and_message_indexes() {
    let d = dir();
    let path = d.path().join("idx.mcap");
    // Small chunks: the 400 messages span several chunks.
    let opts = LogOptions {
        chunk_size_bytes: 2048,
        ..LogOptions::default()
    };
    let mut log = McapLog::create(&path, &opts).unwrap();
    let ch = log
        .add_flat_channel("/bridge/b1/mid", &bridge_point_layout())
        .unwrap();
    for i in 0..400u64 {
        let s = BridgePointSample {
            disp_vertical_m: -(i as f64) * 1e-5,
            ..Default::default()
        };
        log.write_values(&ch, i * 1_000_000, &s.values()).unwrap();
    }
    let written = log.finish().unwrap();
    assert!(written.chunk_count > 3, "{} chunks", written.chunk_count);
    let bytes = fs::read(&path).unwrap();
    let summary = ::mcap::Summary::read(&bytes)
        .unwrap()
        .expect("summary section");
    let stats = summary.stats.as_ref().expect("statistics");
    assert_eq!(stats.message_count, 400);
    assert_eq!(stats.chunk_count, written.chunk_count);
    assert_eq!(stats.message_start_time, 0);
    assert_eq!(stats.message_end_time, 399_000_000);
    assert_eq!(summary.chunk_indexes.len(), written.chunk_count as usize);
    let mut indexed = 0;
    for ci in &summary.chunk_indexes {
        assert_eq!(ci.compression, "zstd");
        let idx = summary.read_message_indexes(&bytes, ci).unwrap();
        indexed += idx.values().map(Vec::len).sum::<usize>();
    }
    assert_eq!(indexed, 400, "every message is in a message index");
}

#[test]
fn lz4_and_uncompressed_logs_are_readable() {
    for (compression, name) in [(LogCompression::Lz4, "lz4"), (LogCompression::None, "")] {
        let d = dir();
        let path = d.path().join("c.mcap");
        let opts = LogOptions {
            compression,
            ..LogOptions::default()
        };
        let mut log = McapLog::create(&path, &opts).unwrap();
        let ch = log.add_flat_channel("/x", &two_field()).unwrap();
        log.write_values(&ch, 0, &[1.0, 2.0]).unwrap();
        log.finish().unwrap();
        let bytes = fs::read(&path).unwrap();
        let summary = ::mcap::Summary::read(&bytes).unwrap().unwrap();
        assert_eq!(summary.chunk_indexes[0].compression, name);
        assert_eq!(::mcap::MessageStream::new(&bytes).unwrap().count(), 1);
    }
}

#[test]
fn time_going_back_on_a_channel_is_an_error() {
    let d = dir();
    let mut log = McapLog::create(d.path().join("t.mcap"), &LogOptions::default()).unwrap();
    let a = log.add_flat_channel("/a", &two_field()).unwrap();
    let b = log.add_flat_channel("/b", &two_field()).unwrap();
    log.write_values(&a, 2_000, &[0.0, 0.0]).unwrap();
    // Another channel may be behind: the order is per channel.
    log.write_values(&b, 1_000, &[0.0, 0.0]).unwrap();
    let err = log.write_values(&a, 1_999, &[0.0, 0.0]).unwrap_err();
    match err {
        OutputError::TimeWentBack {
            topic,
            t_ns,
            previous_ns,
            ..
        } => {
            assert_eq!((topic.as_str(), t_ns, previous_ns), ("/a", 1_999, 2_000));
        }
        other => panic!("unexpected {other}"),
    }
}

#[test]
fn dropped_log_leaves_no_file() {
    let d = dir();
    let path = d.path().join("dropped.mcap");
    {
        let mut log = McapLog::create(&path, &LogOptions::default()).unwrap();
        let ch = log.add_flat_channel("/a", &two_field()).unwrap();
        for i in 0..10_000 {
            log.write_values(&ch, i, &[1.0, 2.0]).unwrap();
        }
        // The temporary exists while writing, under another name.
        let names = entries(d.path());
        assert_eq!(names.len(), 1);
        assert!(names[0].starts_with(".dropped.mcap.") && names[0].ends_with(".tmp"));
        assert!(!path.exists());
    }
    assert!(!path.exists());
    assert!(entries(d.path()).is_empty(), "{:?}", entries(d.path()));
}

#[test]
fn missing_directory_is_reported_with_the_path() {
    let d = dir();
    let path = d.path().join("no-such-dir").join("x.mcap");
    let err = McapLog::create(&path, &LogOptions::default()).unwrap_err();
    let text = err.to_string();
    assert!(matches!(err, OutputError::Write { .. }), "{text}");
    assert!(
        text.contains("no-such-dir") && text.contains("x.mcap"),
        "{text}"
    );
}

#[test]
fn failed_rename_is_reported_and_cleans_up() {
    // The target is an existing non-empty directory: rename(2) fails at
    // finish(), after the whole file was written.
    let d = dir();
    let path = d.path().join("taken");
    fs::create_dir(&path).unwrap();
    fs::write(path.join("keep"), b"x").unwrap();
    let mut log = McapLog::create(&path, &LogOptions::default()).unwrap();
    let ch = log.add_flat_channel("/a", &two_field()).unwrap();
    log.write_values(&ch, 0, &[1.0, 2.0]).unwrap();
    let err = log.finish().unwrap_err();
    assert!(matches!(err, OutputError::Write { .. }), "{err}");
    assert!(err.to_string().contains("rename"), "{err}");
    assert_eq!(entries(d.path()), ["taken"], "temporary left behind");
}

#[test]
fn non_finite_values_are_refused() {
    let d = dir();
    let mut log = McapLog::create(d.path().join("n.mcap"), &LogOptions::default()).unwrap();
    let ch = log.add_flat_channel("/a", &two_field()).unwrap();
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let err = log.write_values(&ch, 7, &[1.0, bad]).unwrap_err();
        match &err {
            OutputError::Encode { topic, t_ns, .. } => {
                assert_eq!((topic.as_str(), *t_ns), ("/a", 7))
            }
            other => panic!("unexpected {other}"),
        }
    }
    let j = log.add_json_channel("/j", "test.J", "{}").unwrap();
    assert!(
        log.write(&j, 0, &serde_json::json!({"x": f64::NAN}))
            .is_err()
    );
    // A refused message is not counted and does not move the channel time.
    log.write_values(&ch, 0, &[1.0, 2.0]).unwrap();
    assert_eq!(log.finish().unwrap().message_count, 1);
}

#[test]
fn handles_value_counts_and_names_are_checked() {
    let d = dir();
    let mut log = McapLog::create(d.path().join("h.mcap"), &LogOptions::default()).unwrap();
    let mut other = McapLog::create(d.path().join("o.mcap"), &LogOptions::default()).unwrap();
    let ch = log.add_flat_channel("/a", &two_field()).unwrap();
    let foreign = other.add_flat_channel("/a", &two_field()).unwrap();
    let e = log.write_values(&foreign, 0, &[1.0, 2.0]).unwrap_err();
    assert!(matches!(e, OutputError::Mismatch { .. }), "{e}");
    let e = log.write_values(&ch, 0, &[1.0]).unwrap_err();
    assert!(e.to_string().contains("expected 2, got 1"), "{e}");
    let j = log.add_json_channel("/j", "test.J", "{}").unwrap();
    assert!(log.write_values(&j, 0, &[]).is_err());
    for (topic, why) in [
        ("/a", "twice"),
        ("a", "starts with"),
        ("/a//b", "parts"),
        ("/a b", "parts"),
    ] {
        let e = log.add_flat_channel(topic, &two_field()).unwrap_err();
        assert!(e.to_string().contains(why), "{topic}: {e}");
    }
    // One schema name, two contents: refused (Foxglove keys by name).
    let changed = two_field().field("c_m", "m", "c");
    let e = log.add_flat_channel("/c", &changed).unwrap_err();
    assert!(e.to_string().contains("different contents"), "{e}");
    // Same name, same contents: fine (several cars share a layout).
    log.add_flat_channel("/d", &two_field()).unwrap();
    assert!(log.add_json_channel("/e", "test.E", "not json").is_err());
    assert!(log.add_json_channel("/e", "test.E", "[1]").is_err());
    let bad_field = FlatLayout::new("test.Bad", "").field("x-y", "m", "");
    let e = log.add_flat_channel("/f", &bad_field).unwrap_err();
    assert!(
        matches!(e, OutputError::InvalidName { what: "field", .. }),
        "{e}"
    );
}

fn write_sample(path: &Path) {
    let mut log = McapLog::create(path, &LogOptions::default()).unwrap();
    let ch = log.add_flat_channel("/a", &two_field()).unwrap();
    for i in 0..3000u64 {
        log.write_values(&ch, i * 1000, &[(i as f64).sin(), 1.0])
            .unwrap();
    }
    log.attach("x.toml", TOML_MEDIA_TYPE, b"a = 1\n").unwrap();
    log.finish().unwrap();
}

#[test]
fn same_input_gives_the_same_bytes() {
    let d = dir();
    write_sample(&d.path().join("1.mcap"));
    write_sample(&d.path().join("2.mcap"));
    assert_eq!(
        fs::read(d.path().join("1.mcap")).unwrap(),
        fs::read(d.path().join("2.mcap")).unwrap()
    );
}

#[test]
fn case_metadata_and_attachment_are_written() {
    let d = dir();
    let path = d.path().join("case.mcap");
    let text = "title = \"demo\"\n[train]\nspeed_kmh = 60.0\ncars = [{ name = \"a\" }, { name = \"b\" }]\n";
    let tree: toml::Table = toml::from_str(text).unwrap();
    let mut log = McapLog::create(&path, &LogOptions::default()).unwrap();
    log.write_case("demo.toml", &tree, text, "abc123").unwrap();
    let s = log.finish().unwrap();
    assert_eq!((s.metadata_count, s.attachment_count), (2, 1));

    let bytes = fs::read(&path).unwrap();
    let summary = ::mcap::Summary::read(&bytes).unwrap().unwrap();
    let mut by_name = BTreeMap::new();
    for mi in &summary.metadata_indexes {
        let m = ::mcap::read::metadata(&bytes, mi).unwrap();
        by_name.insert(m.name.clone(), m.metadata);
    }
    let case = &by_name[CASE_METADATA];
    assert_eq!(case["title"], "demo");
    assert_eq!(case["train.speed_kmh"], "60.0");
    assert_eq!(case["train.cars[1].name"], "b");
    let run = &by_name[RUN_METADATA];
    assert_eq!(run["input_hash"], "abc123");
    assert_eq!(run["tool_version"], crate::VERSION);
    let att = ::mcap::read::attachment(&bytes, &summary.attachment_indexes[0]).unwrap();
    assert_eq!(att.name, CASE_ATTACHMENT);
    assert_eq!(att.media_type, TOML_MEDIA_TYPE);
    assert_eq!(&att.data[..], text.as_bytes());
}

#[test]
fn flatten_keeps_plain_arrays_inline() {
    let tree: toml::Table = toml::from_str("a = [20, 40]\n[b.c]\nd = true\n").unwrap();
    let flat = flatten_toml(&tree);
    assert_eq!(flat["a"], "[20, 40]");
    assert_eq!(flat["b.c.d"], "true");
    assert_eq!(flat.len(), 2);
}

#[test]
fn throttle_fires_once_per_period_of_simulation_time() {
    // 1 kHz steps, 30 Hz scene: 2 s give 60 frames (t = 0, 34, 67, ... ms).
    let mut th = Throttle::hz(30.0);
    let fired: Vec<u64> = (0..2000u64)
        .map(|i| step_time_ns(i, 1_000_000))
        .filter(|&t| th.due(t))
        .collect();
    assert_eq!(fired.len(), 60);
    assert_eq!(&fired[..3], &[0, 34_000_000, 67_000_000]);
    let mut every = Throttle::hz(0.0);
    assert!(every.due(0) && every.due(1) && every.due(2));
}

#[test]
fn verify_accepts_a_finished_log_and_refuses_truncated_ones() {
    let d = dir();
    let path = d.path().join("v.mcap");
    let mut log = McapLog::create(&path, &LogOptions::default()).unwrap();
    let flat = log.add_flat_channel("/flat", &two_field()).unwrap();
    for i in 0..100u64 {
        log.write_values(&flat, i * 1000, &[i as f64, 1.0]).unwrap();
    }
    log.finish().unwrap();
    assert_eq!(verify_file(&path), Ok(100));
    let bytes = fs::read(&path).unwrap();
    // Cut anywhere (a power loss, a full disk), down to an empty file.
    for keep in [bytes.len() - 1, bytes.len() - 8, bytes.len() / 2, 8, 3, 0] {
        fs::write(&path, &bytes[..keep]).unwrap();
        assert!(
            verify_file(&path).is_err(),
            "kept {keep} of {} bytes",
            bytes.len()
        );
    }
    fs::write(&path, b"not an mcap file at all, but long enough").unwrap();
    assert!(verify_file(&path).is_err());
}

/// The message and its causes joined by ": ", as `crate::error_chain`
/// renders them (which `io` does not import).
pub(crate) fn chain(e: &dyn std::error::Error) -> String {
    let mut text = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        text = format!("{text}: {c}");
        cause = c.source();
    }
    text
}

#[test]
fn write_error_keeps_its_io_error_as_source_and_its_old_message() {
    let d = dir();
    let missing = d.path().join("no-such-dir");
    let path = missing.join("x.mcap");
    let err = McapLog::create(&path, &LogOptions::default()).unwrap_err();
    let source = std::error::Error::source(&err).expect("a source");
    let io = source
        .downcast_ref::<std::io::Error>()
        .expect("an io::Error source");
    assert_eq!(io.kind(), std::io::ErrorKind::NotFound, "{io}");
    // The message does not repeat the cause; the chain is the old message.
    assert_eq!(
        err.to_string(),
        format!(
            "cannot write {}: cannot create a temporary file in {}",
            path.display(),
            missing.display()
        )
    );
    assert_eq!(
        chain(&err),
        format!(
            "cannot write {}: cannot create a temporary file in {}: {io}",
            path.display(),
            missing.display()
        )
    );
    // A write error with no cause: its message alone.
    let err = OutputError::write_without_cause("x.mcap", "the log is finished");
    assert!(std::error::Error::source(&err).is_none());
    assert_eq!(chain(&err), "cannot write x.mcap: the log is finished");
}

#[test]
fn mcap_error_keeps_the_libraries_error_as_source() {
    let err = OutputError::mcap(
        "x.mcap",
        "cannot add channel /a",
        ::mcap::McapError::UnknownChannel(1, 2),
    );
    let source = std::error::Error::source(&err).expect("a source");
    let m = source
        .downcast_ref::<::mcap::McapError>()
        .expect("an McapError source");
    assert_eq!(
        err.to_string(),
        "cannot write MCAP file x.mcap: cannot add channel /a"
    );
    assert_eq!(
        chain(&err),
        format!("cannot write MCAP file x.mcap: cannot add channel /a: {m}")
    );
}
