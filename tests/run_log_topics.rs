//! The MCAP log of a real run (issue 15, items 6, 7, 9): every topic holds
//! what the run computed, the shipped Foxglove layout names only topics and
//! fields the log has, and the file is left in `mcap_samples_dir()` for the
//! independent readers of `scripts/test.sh` (Python `mcap` + `jsonschema`,
//! Foxglove's `@mcap/core` with the official `@foxglove/schemas`).
//!
//! Reference: the run's own recorded histories (`RunResult`) and summary.
//! Each logged message is the recorder's sample at the same time, exactly
//! (the numbers are printed in shortest round-trip form); the `/tf` pose of a
//! car is the pose of its box in the `/scene` message of the same time.

use std::collections::{BTreeMap, BTreeSet};
use std::sync::OnceLock;

use monorail_vbi_core::internals::app::job::{RunOutput, run_case};
use monorail_vbi_core::internals::app::run_log::RunLogOptions;
use monorail_vbi_core::internals::case::Case;
use monorail_vbi_core::internals::case::overrides::parse_value;
use monorail_vbi_core::internals::indices::limits::IndexKind;
use monorail_vbi_core::internals::io::foxglove::{FrameTransforms, SceneUpdate};
use monorail_vbi_verification::{case_path, mcap_samples_dir};
use serde_json::Value;

/// AAR 6 on all six surfaces of the Chongqing case (the shipped case has it
/// on the running surfaces only): the guide tyres go tensile, so the run
/// has a warning and `/log` a message (the Node reader checks the topic).
const SIX_FACES: &str = "[\"running_left\", \"running_right\", \"guide_left\", \"guide_right\", \"stabilizing_left\", \"stabilizing_right\"]";

/// The run: the Chongqing viaduct, one car at 80 km/h, 40 modes (a short
/// debug-build run), AAR 6 on all six faces, every recorded sample logged.
struct Logged {
    out: RunOutput,
    bytes: Vec<u8>,
}

/// The shipped Chongqing case with one car at 80 km/h on 40 modes, and
/// `extra` overrides.
fn short_chongqing(extra: Vec<(&str, toml::Value)>) -> Case {
    let mut sets = vec![
        ("train.cars", 1.into()),
        ("train.speed_kmh", 80.0.into()),
        ("modal.n_modes", 40.into()),
    ];
    sets.extend(extra);
    Case::from_file(case_path("chongqing-pc-22m.toml"))
        .unwrap()
        .with_overrides(sets)
        .unwrap()
}

fn logged() -> &'static Logged {
    static RUN: OnceLock<Logged> = OnceLock::new();
    RUN.get_or_init(|| {
        let case = short_chongqing(vec![("irregularity.paths", parse_value(SIX_FACES))]);
        let path = mcap_samples_dir().join("run-chongqing.mcap");
        let opts = RunLogOptions {
            // Every recorded sample (the recording is 1600 Hz).
            history_rate_hz: 1e9,
            ..RunLogOptions::default()
        };
        let out = run_case(&case, Some((&path, opts))).unwrap();
        Logged {
            out,
            bytes: std::fs::read(&path).unwrap(),
        }
    })
}

/// Messages per topic, decoded, with their log times.
fn messages(bytes: &[u8]) -> BTreeMap<String, Vec<(u64, Value)>> {
    let mut out: BTreeMap<String, Vec<(u64, Value)>> = BTreeMap::new();
    for m in mcap::MessageStream::new(bytes).unwrap() {
        let m = m.unwrap();
        let v: Value = serde_json::from_slice(&m.data).unwrap();
        out.entry(m.channel.topic.clone())
            .or_default()
            .push((m.log_time, v));
    }
    out
}

/// Field names of every channel's schema, by topic.
fn schema_fields(bytes: &[u8]) -> BTreeMap<String, BTreeSet<String>> {
    let summary = mcap::Summary::read(bytes).unwrap().unwrap();
    summary
        .channels
        .values()
        .map(|c| {
            let schema: Value = serde_json::from_slice(&c.schema.as_ref().unwrap().data).unwrap();
            let fields = schema["properties"]
                .as_object()
                .map(|p| p.keys().cloned().collect())
                .unwrap_or_default();
            (c.topic.clone(), fields)
        })
        .collect()
}

fn sample_index(out: &RunOutput) -> BTreeMap<u64, usize> {
    out.result
        .time_s
        .iter()
        .enumerate()
        .map(|(i, t)| (((t * 1e9).round()) as u64, i))
        .collect()
}

#[test]
fn bridge_points_carry_the_recorded_histories_with_the_bending_rotation() {
    let l = logged();
    let msgs = messages(&l.bytes);
    let at = sample_index(&l.out);
    let r = &l.out.result;
    let mut checked = 0;
    let mut max_rotation = 0.0f64;
    for (p, s) in r.points.iter().zip(&r.point_series) {
        let topic = format!("/bridge/{}/{}", p.beam, p.name);
        let list = &msgs[&topic];
        assert_eq!(list.len(), r.time_s.len(), "{topic}: every sample");
        for (t, m) in list {
            let i = at[t];
            for (field, series) in s.named() {
                assert_eq!(
                    m[field].as_f64(),
                    Some(series[i]),
                    "{topic}.{field} at {t} ns"
                );
            }
            max_rotation = max_rotation.max(s.rotation_rad[i].abs());
            checked += 1;
        }
    }
    assert!(checked > 1000);
    // The beam-end rotation index is the largest |rotation_rad| at a span
    // end: the log holds the quantity behind it.
    let end_rotation = l
        .out
        .summary
        .indices
        .iter()
        .filter(|i| i.kind == IndexKind::BeamEndRotation)
        .map(|i| i.value)
        .fold(0.0f64, f64::max);
    assert!(end_rotation > 0.0);
    assert!(
        max_rotation >= end_rotation,
        "{max_rotation} < {end_rotation}"
    );
}

#[test]
fn train_topic_is_the_front_position_and_speed() {
    let l = logged();
    let msgs = messages(&l.bytes);
    let at = sample_index(&l.out);
    let train = &msgs["/train"];
    assert_eq!(train.len(), l.out.result.time_s.len());
    for (t, m) in train {
        let i = at[t];
        assert_eq!(m["position_m"].as_f64(), Some(l.out.result.position_m[i]));
        assert_eq!(m["speed_mps"].as_f64(), Some(l.out.result.speed_mps[i]));
    }
    // 80 km/h.
    assert!((train[0].1["speed_mps"].as_f64().unwrap() - 80.0 / 3.6).abs() < 1e-9);
}

#[test]
fn body_topic_has_the_body_point_accelerations() {
    let l = logged();
    let msgs = messages(&l.bytes);
    let at = sample_index(&l.out);
    let car = &l.out.result.cars[0];
    for (t, m) in &msgs["/vehicle/car0/body"] {
        let i = at[t];
        for (j, name) in car.body_point_names.iter().enumerate() {
            let key = name.replace('-', "_");
            assert_eq!(
                m[format!("{key}_acc_vertical_mps2")].as_f64(),
                Some(car.body_acc_vertical_mps2[j][i])
            );
            assert_eq!(
                m[format!("{key}_acc_lateral_mps2")].as_f64(),
                Some(car.body_acc_lateral_mps2[j][i])
            );
        }
    }
    for (t, m) in &msgs["/vehicle/car0/tyres"] {
        let i = at[t];
        for (j, name) in car.tyre_names.iter().enumerate() {
            let key = format!("{}_force_n", name.replace(['.', '-'], "_"));
            assert_eq!(m[&key].as_f64(), Some(car.tyre_force_n[j][i]), "{key}");
        }
    }
}

#[test]
fn warnings_are_log_messages_and_indices_are_metadata() {
    let l = logged();
    let msgs = messages(&l.bytes);
    let warnings = &l.out.summary.warnings;
    assert!(
        !warnings.is_empty(),
        "the six-face run should warn (tensile tyres)"
    );
    let logged: Vec<&str> = msgs
        .get("/log")
        .map(|v| {
            v.iter()
                .map(|(_, m)| m["message"].as_str().unwrap())
                .collect()
        })
        .unwrap_or_default();
    assert_eq!(
        logged,
        warnings.iter().map(String::as_str).collect::<Vec<_>>()
    );
    for (_, m) in msgs.get("/log").into_iter().flatten() {
        assert_eq!(m["level"], 3, "foxglove.LogLevel WARNING");
    }

    let summary = mcap::Summary::read(&l.bytes).unwrap().unwrap();
    let meta = summary
        .metadata_indexes
        .iter()
        .map(|mi| mcap::read::metadata(&l.bytes, mi).unwrap())
        .find(|m| m.name == "indices")
        .expect("an `indices` metadata record");
    let fails = l
        .out
        .summary
        .indices
        .iter()
        .filter(|i| i.pass == Some(false))
        .count();
    assert_eq!(meta.metadata["n_fail"], fails.to_string());
    assert_eq!(meta.metadata.len(), l.out.summary.indices.len() + 1);
    let end = &msgs["/indices"][0].1["indices"];
    for row in end.as_array().unwrap() {
        let key = format!(
            "{}/{}",
            row["name"].as_str().unwrap(),
            row["kind"].as_str().unwrap()
        );
        let m: Value = serde_json::from_str(&meta.metadata[&key]).unwrap();
        assert_eq!(&m, row, "{key}");
    }
}

#[test]
fn frame_transforms_follow_the_car_boxes_and_the_scene_has_piers_and_ground() {
    let l = logged();
    let msgs = messages(&l.bytes);
    let scenes = &msgs["/scene"];
    let tfs = &msgs["/tf"];
    assert_eq!(scenes.len(), tfs.len());
    let mut moved = 0.0f64;
    for ((ts, s), (tt, tf)) in scenes.iter().zip(tfs) {
        assert_eq!(ts, tt);
        let scene: SceneUpdate = serde_json::from_value(s.clone()).unwrap();
        let tf: FrameTransforms = serde_json::from_value(tf.clone()).unwrap();
        assert_eq!(tf.transforms.len(), 1);
        let car = scene.entities.iter().find(|e| e.id == "car/car0").unwrap();
        let t = &tf.transforms[0];
        assert_eq!(
            (t.parent_frame_id.as_str(), t.child_frame_id.as_str()),
            ("world", "car0")
        );
        assert_eq!(t.translation, car.cubes[0].pose.position);
        assert_eq!(t.rotation, car.cubes[0].pose.orientation);
        assert_eq!(t.timestamp, car.timestamp);
        moved = moved.max(t.translation.x - tf_x0(tfs));
    }
    // The frame travels with the train (80 km/h over the run).
    assert!(moved > 50.0, "{moved}");

    let first: SceneUpdate = serde_json::from_value(scenes[0].1.clone()).unwrap();
    let piers = first.entities.iter().find(|e| e.id == "piers").unwrap();
    // Chongqing stands on piers.
    assert!(!piers.lines.is_empty());
    let ground = first.entities.iter().find(|e| e.id == "ground").unwrap();
    let g = ground.cubes[0];
    let top = g.pose.position.z + 0.5 * g.size.z;
    for line in &piers.lines {
        // Each pier stands on the ground and reaches up to the bearings,
        // below the beams' running surface.
        assert!(
            (line.points[0].z - top).abs() < 1e-9,
            "{} vs {top}",
            line.points[0].z
        );
        assert!(line.points[1].z > line.points[0].z + 1.0);
        let x = line.points[0].x;
        assert!(g.pose.position.x - 0.5 * g.size.x < x && x < g.pose.position.x + 0.5 * g.size.x);
    }
}

fn tf_x0(tfs: &[(u64, Value)]) -> f64 {
    tfs[0].1["transforms"][0]["translation"]["x"]
        .as_f64()
        .unwrap()
}

/// Every message path (`/topic.field`) and topic the layout names.
fn layout_paths(layout: &Value) -> (Vec<String>, Vec<String>) {
    let (mut paths, mut topics) = (Vec::new(), Vec::new());
    for (id, panel) in layout["configById"].as_object().unwrap() {
        if let Some(list) = panel["paths"].as_array() {
            for p in list {
                paths.push(p["value"].as_str().unwrap().to_string());
            }
        }
        if let Some(t) = panel["topics"].as_object() {
            topics.extend(t.keys().cloned());
        }
        for key in ["topicPath", "topicToRender"] {
            if let Some(t) = panel[key].as_str() {
                topics.push(t.to_string());
            }
        }
        if let Some(f) = panel["followTf"].as_str() {
            topics.push(format!("tf:{f}"));
        }
        assert!(id.contains('!'), "panel id {id} is <type>!<name>");
    }
    (paths, topics)
}

#[test]
fn shipped_foxglove_layout_names_only_what_the_log_has() {
    let l = logged();
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/foxglove-layout.json"),
    )
    .unwrap();
    let layout: Value = serde_json::from_str(&text).unwrap();
    let fields = schema_fields(&l.bytes);
    let frames: BTreeSet<String> = messages(&l.bytes)["/tf"][0].1["transforms"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["child_frame_id"].as_str().unwrap().to_string())
        .collect();
    let (paths, topics) = layout_paths(&layout);
    assert!(paths.len() >= 8, "{paths:?}");
    for p in &paths {
        let (topic, field) = p.split_once('.').unwrap_or_else(|| panic!("{p}: no field"));
        let have = fields
            .get(topic)
            .unwrap_or_else(|| panic!("layout path {p}: no topic {topic} in the log"));
        assert!(
            have.contains(field),
            "layout path {p}: {topic} has no field {field}"
        );
    }
    for t in &topics {
        match t.strip_prefix("tf:") {
            Some(frame) => assert!(frames.contains(frame), "followTf {frame}"),
            None => assert!(fields.contains_key(t), "layout topic {t} is not in the log"),
        }
    }
    // The layout plots what the issue asks for.
    for want in [
        ".disp_vertical_m",
        ".acc_vertical_mps2",
        "body.centre_acc_vertical_mps2",
        "_force_n",
    ] {
        assert!(paths.iter().any(|p| p.contains(want)), "no plot of {want}");
    }
    // The layout's check can fail: a made-up field is not in the log.
    assert!(!fields["/bridge/0/s1-mid"].contains("uz_m"));
}

/// A summary-only log of a run without warnings (the shipped Chongqing case,
/// one car): every chunk holds messages and so has a message index (the
/// `indices` metadata, written before `/indices`, used to close a chunk of
/// schema and channel records only; the Node reader refuses such a chunk).
#[test]
fn a_summary_log_without_warnings_has_no_chunk_without_messages() {
    use monorail_vbi_core::internals::app::run_log::LogLevel;
    let case = short_chongqing(Vec::new());
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let opts = RunLogOptions {
        level: LogLevel::Summary,
        ..RunLogOptions::default()
    };
    let out = run_case(&case, Some((&path, opts))).unwrap();
    assert!(
        out.summary.warnings.is_empty(),
        "{:?}",
        out.summary.warnings
    );
    let bytes = std::fs::read(&path).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    assert!(!summary.chunk_indexes.is_empty());
    for ci in &summary.chunk_indexes {
        assert!(
            !ci.message_index_offsets.is_empty(),
            "chunk at {} has no message index",
            ci.chunk_start_offset
        );
    }
    assert_eq!(messages(&bytes).keys().collect::<Vec<_>>(), ["/indices"]);
}
