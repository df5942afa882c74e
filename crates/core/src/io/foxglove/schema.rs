//! The JSON Schemas written with the `/scene`, `/tf` and `/log` channels.

use serde_json::{Value, json};

/// Schema name of [`super::SceneUpdate`] (Foxglove's well-known type name).
pub const SCENE_UPDATE_SCHEMA: &str = "foxglove.SceneUpdate";
/// Schema name of [`super::FrameTransforms`].
pub const FRAME_TRANSFORMS_SCHEMA: &str = "foxglove.FrameTransforms";
/// Schema name of [`super::Log`].
pub const LOG_SCHEMA: &str = "foxglove.Log";

fn xyz_schema() -> Value {
    json!({
        "type": "object",
        "properties": {"x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}},
        "required": ["x", "y", "z"]
    })
}

fn quaternion_schema() -> Value {
    json!({
        "type": "object",
        "properties": {
            "x": {"type": "number"}, "y": {"type": "number"},
            "z": {"type": "number"}, "w": {"type": "number"}
        },
        "required": ["x", "y", "z", "w"]
    })
}

fn time_schema() -> Value {
    json!({
        "type": "object",
        "properties": {
            "sec": {"type": "integer", "minimum": 0},
            "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}
        },
        "required": ["sec", "nsec"]
    })
}

/// JSON Schema of the `foxglove.FrameTransforms` messages we write (one
/// transform `world` → `car<k>` per car); the official schema is the
/// reference the test suite validates against.
pub fn frame_transforms_schema() -> Value {
    json!({
        "title": FRAME_TRANSFORMS_SCHEMA,
        "description": "Pose of every car body as drawn in /scene (frame car<k> in world), so a 3D panel can follow a car (monorail-vbi)",
        "type": "object",
        "properties": {
            "transforms": {
                "type": "array",
                "items": {
                    "type": "object",
                    "description": "foxglove.FrameTransform",
                    "properties": {
                        "timestamp": time_schema(),
                        "parent_frame_id": {"type": "string"},
                        "child_frame_id": {"type": "string"},
                        "translation": xyz_schema(),
                        "rotation": quaternion_schema()
                    },
                    "required": ["timestamp", "parent_frame_id", "child_frame_id", "translation", "rotation"]
                }
            }
        },
        "required": ["transforms"]
    })
}

/// JSON Schema of the `foxglove.Log` messages we write (the run's
/// warnings).
pub fn log_schema() -> Value {
    json!({
        "title": LOG_SCHEMA,
        "description": "The run's warnings (summary.json `warnings`) as log messages (monorail-vbi)",
        "type": "object",
        "properties": {
            "timestamp": time_schema(),
            "level": {"type": "integer", "enum": [2, 3, 4], "description": "2 INFO, 3 WARNING, 4 ERROR"},
            "message": {"type": "string"},
            "name": {"type": "string"},
            "file": {"type": "string"},
            "line": {"type": "integer", "minimum": 0}
        },
        "required": ["timestamp", "level", "message", "name", "file", "line"]
    })
}

/// JSON Schema of the `foxglove.SceneUpdate` messages we write: written
/// for this project to describe exactly what [`super::SceneBuilder`] sends (lines
/// and cubes; every other primitive list empty). The official schema is the
/// reference the test suite validates against; it is not copied here.
pub fn scene_update_schema() -> Value {
    let xyz = xyz_schema();
    let quat = quaternion_schema();
    let color = json!({
        "type": "object",
        "properties": {
            "r": {"type": "number"}, "g": {"type": "number"},
            "b": {"type": "number"}, "a": {"type": "number"}
        },
        "required": ["r", "g", "b", "a"]
    });
    let time = time_schema();
    let duration = json!({
        "type": "object",
        "properties": {
            "sec": {"type": "integer"},
            "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}
        },
        "required": ["sec", "nsec"]
    });
    let pose = json!({
        "type": "object",
        "properties": {"position": xyz, "orientation": quat},
        "required": ["position", "orientation"]
    });
    let empty = json!({"type": "array", "maxItems": 0});
    let line = json!({
        "type": "object",
        "description": "foxglove.LinePrimitive",
        "properties": {
            "type": {"type": "integer", "enum": [0, 1, 2], "description": "0 LINE_STRIP, 1 LINE_LOOP, 2 LINE_LIST"},
            "pose": pose,
            "thickness": {"type": "number", "minimum": 0},
            "scale_invariant": {"type": "boolean"},
            "points": {"type": "array", "items": xyz},
            "color": color,
            "colors": {"type": "array", "items": color},
            "indices": {"type": "array", "items": {"type": "integer", "minimum": 0}}
        },
        "required": ["type", "pose", "thickness", "scale_invariant", "points", "color", "colors", "indices"]
    });
    let cube = json!({
        "type": "object",
        "description": "foxglove.CubePrimitive",
        "properties": {"pose": pose, "size": xyz, "color": color},
        "required": ["pose", "size", "color"]
    });
    let entity = json!({
        "type": "object",
        "description": "foxglove.SceneEntity",
        "properties": {
            "timestamp": time,
            "frame_id": {"type": "string"},
            "id": {"type": "string"},
            "lifetime": duration,
            "frame_locked": {"type": "boolean"},
            "metadata": {
                "type": "array",
                "items": {
                    "type": "object",
                    "properties": {"key": {"type": "string"}, "value": {"type": "string"}},
                    "required": ["key", "value"]
                }
            },
            "arrows": empty, "cubes": {"type": "array", "items": cube},
            "spheres": empty, "cylinders": empty,
            "lines": {"type": "array", "items": line},
            "triangles": empty, "texts": empty, "models": empty
        },
        "required": [
            "timestamp", "frame_id", "id", "lifetime", "frame_locked", "metadata", "arrows",
            "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models"
        ]
    });
    let deletion = json!({
        "type": "object",
        "description": "foxglove.SceneEntityDeletion",
        "properties": {
            "timestamp": time,
            "type": {"type": "integer", "enum": [0, 1], "description": "0 MATCHING_ID, 1 ALL"},
            "id": {"type": "string"}
        },
        "required": ["timestamp", "type", "id"]
    });
    json!({
        "title": SCENE_UPDATE_SCHEMA,
        "description": "The track beams as line strips with magnified deflection, the piers and the ground, and the cars as boxes (monorail-vbi)",
        "type": "object",
        "properties": {
            "deletions": {"type": "array", "items": deletion},
            "entities": {"type": "array", "items": entity}
        },
        "required": ["deletions", "entities"]
    })
}
