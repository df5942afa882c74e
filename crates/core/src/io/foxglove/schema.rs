//! The JSON Schema written with the `/scene` channel.

use serde_json::{Value, json};

/// Schema name of [`super::SceneUpdate`] (Foxglove's well-known type name).
pub const SCENE_UPDATE_SCHEMA: &str = "foxglove.SceneUpdate";

/// JSON Schema of the `foxglove.SceneUpdate` messages we write: written
/// for this project to describe exactly what [`super::SceneBuilder`] sends (lines
/// and cubes; every other primitive list empty). The official schema is the
/// reference the test suite validates against; it is not copied here.
pub fn scene_update_schema() -> Value {
    let xyz = json!({
        "type": "object",
        "properties": {"x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}},
        "required": ["x", "y", "z"]
    });
    let quat = json!({
        "type": "object",
        "properties": {
            "x": {"type": "number"}, "y": {"type": "number"},
            "z": {"type": "number"}, "w": {"type": "number"}
        },
        "required": ["x", "y", "z", "w"]
    });
    let color = json!({
        "type": "object",
        "properties": {
            "r": {"type": "number"}, "g": {"type": "number"},
            "b": {"type": "number"}, "a": {"type": "number"}
        },
        "required": ["r", "g", "b", "a"]
    });
    let time = json!({
        "type": "object",
        "properties": {
            "sec": {"type": "integer", "minimum": 0},
            "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}
        },
        "required": ["sec", "nsec"]
    });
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
        "description": "The track beams as line strips with magnified deflection and the cars as boxes (monorail-vbi)",
        "type": "object",
        "properties": {
            "deletions": {"type": "array", "items": deletion},
            "entities": {"type": "array", "items": entity}
        },
        "required": ["deletions", "entities"]
    })
}
