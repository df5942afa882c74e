//! The `foxglove.SceneUpdate` message family, the part we send: field names
//! and types as in Foxglove's published JSON Schemas, every field the
//! official schema marks required always written (the primitives we never
//! send as empty lists).

use nalgebra::UnitQuaternion;
use serde::{Deserialize, Serialize};

/// A timestamp, `{sec, nsec}` (Foxglove `Time`/`Timestamp`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Time {
    /// Whole seconds.
    pub sec: u32,
    /// Nanoseconds, `0..=999_999_999`.
    pub nsec: u32,
}

impl Time {
    /// From nanoseconds (saturates past `u32::MAX` seconds, 136 years).
    pub fn from_ns(t_ns: u64) -> Self {
        Time {
            sec: u32::try_from(t_ns / 1_000_000_000).unwrap_or(u32::MAX),
            // The remainder is below 1e9 < u32::MAX.
            nsec: (t_ns % 1_000_000_000) as u32,
        }
    }
}

/// A duration, `{sec, nsec}`; zero lifetime means "until replaced".
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Duration {
    /// Whole seconds.
    pub sec: i32,
    /// Nanoseconds, `0..=999_999_999`.
    pub nsec: u32,
}

/// A 3-vector (`foxglove.Vector3`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Vector3 {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}

/// A point (`foxglove.Point3`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Point3 {
    /// x, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
    /// z, m.
    pub z: f64,
}

impl Point3 {
    pub(crate) fn from_array(p: [f64; 3]) -> Self {
        Point3 {
            x: p[0],
            y: p[1],
            z: p[2],
        }
    }
}

/// A rotation quaternion (`foxglove.Quaternion`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Quaternion {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w (scalar part).
    pub w: f64,
}

impl Default for Quaternion {
    fn default() -> Self {
        Quaternion::IDENTITY
    }
}

impl Quaternion {
    /// No rotation.
    pub const IDENTITY: Quaternion = Quaternion {
        x: 0.0,
        y: 0.0,
        z: 0.0,
        w: 1.0,
    };

    /// Rotation `Rz(yaw) · Ry(pitch) · Rx(roll)` (roll applied first), the
    /// usual vehicle convention; computed by nalgebra.
    pub fn from_roll_pitch_yaw(roll_rad: f64, pitch_rad: f64, yaw_rad: f64) -> Self {
        Self::from_unit(&UnitQuaternion::from_euler_angles(
            roll_rad, pitch_rad, yaw_rad,
        ))
    }

    pub(crate) fn from_unit(q: &UnitQuaternion<f64>) -> Self {
        Quaternion {
            x: q.i,
            y: q.j,
            z: q.k,
            w: q.w,
        }
    }
}

/// A position and orientation (`foxglove.Pose`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Position, m.
    pub position: Vector3,
    /// Orientation.
    pub orientation: Quaternion,
}

/// An RGBA colour, each channel in `0..=1` (`foxglove.Color`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Color {
    /// Red.
    pub r: f64,
    /// Green.
    pub g: f64,
    /// Blue.
    pub b: f64,
    /// Alpha (1 = opaque).
    pub a: f64,
}

/// A key–value pair of entity metadata (`foxglove.KeyValuePair`).
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct KeyValuePair {
    /// Key.
    pub key: String,
    /// Value.
    pub value: String,
}

/// How a [`LinePrimitive`]'s points are joined; serialized as Foxglove's
/// integer enum (`LINE_STRIP = 0`, `LINE_LOOP = 1`, `LINE_LIST = 2`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(into = "u8", try_from = "u8")]
pub enum LineType {
    /// Connected segments 0-1, 1-2, …
    LineStrip,
    /// Closed polygon.
    LineLoop,
    /// Separate segments 0-1, 2-3, …
    LineList,
}

impl From<LineType> for u8 {
    fn from(t: LineType) -> u8 {
        match t {
            LineType::LineStrip => 0,
            LineType::LineLoop => 1,
            LineType::LineList => 2,
        }
    }
}

impl TryFrom<u8> for LineType {
    type Error = String;
    fn try_from(v: u8) -> Result<Self, String> {
        match v {
            0 => Ok(LineType::LineStrip),
            1 => Ok(LineType::LineLoop),
            2 => Ok(LineType::LineList),
            _ => Err(format!("line type {v} is not 0, 1 or 2")),
        }
    }
}

/// A polyline (`foxglove.LinePrimitive`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinePrimitive {
    /// How points are joined.
    #[serde(rename = "type")]
    pub kind: LineType,
    /// Origin of the points.
    pub pose: Pose,
    /// Line width (m, or pixels when `scale_invariant`).
    pub thickness: f64,
    /// Whether `thickness` is in pixels.
    pub scale_invariant: bool,
    /// The points.
    pub points: Vec<Point3>,
    /// Colour of the whole line (used when `colors` is empty).
    pub color: Color,
    /// Per-point colours (we send none).
    pub colors: Vec<Color>,
    /// Point indices to draw (empty: all, in order).
    pub indices: Vec<u32>,
}

/// A box (`foxglove.CubePrimitive`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CubePrimitive {
    /// Centre and orientation.
    pub pose: Pose,
    /// Edge lengths along the box's own x, y, z, m.
    pub size: Vector3,
    /// Colour.
    pub color: Color,
}

/// A primitive list we never send: always serialized as `[]` (the official
/// schema requires the key).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Unused;

impl Serialize for Unused {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeSeq;
        s.serialize_seq(Some(0))?.end()
    }
}

impl<'de> Deserialize<'de> for Unused {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v: Vec<serde::de::IgnoredAny> = Deserialize::deserialize(d)?;
        if v.is_empty() {
            Ok(Unused)
        } else {
            Err(serde::de::Error::custom("expected an empty list"))
        }
    }
}

/// One drawable object (`foxglove.SceneEntity`). An entity with the same
/// `id` replaces the previous one on the same topic.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneEntity {
    /// Time the entity is valid from.
    pub timestamp: Time,
    /// Frame its poses are in.
    pub frame_id: String,
    /// Identifier, unique per topic.
    pub id: String,
    /// How long it stays (zero: until replaced or deleted).
    pub lifetime: Duration,
    /// Whether it moves with its frame after `timestamp`.
    pub frame_locked: bool,
    /// Free key–value pairs shown in Foxglove on selection.
    pub metadata: Vec<KeyValuePair>,
    /// Unused.
    pub arrows: Unused,
    /// Boxes.
    pub cubes: Vec<CubePrimitive>,
    /// Unused.
    pub spheres: Unused,
    /// Unused.
    pub cylinders: Unused,
    /// Polylines.
    pub lines: Vec<LinePrimitive>,
    /// Unused.
    pub triangles: Unused,
    /// Unused.
    pub texts: Unused,
    /// Unused.
    pub models: Unused,
}

impl SceneEntity {
    /// An empty entity in `frame_id` (no primitives, lives until replaced).
    pub fn new(frame_id: &str, id: &str) -> Self {
        SceneEntity {
            timestamp: Time::default(),
            frame_id: frame_id.to_string(),
            id: id.to_string(),
            lifetime: Duration::default(),
            frame_locked: false,
            metadata: Vec::new(),
            arrows: Unused,
            cubes: Vec::new(),
            spheres: Unused,
            cylinders: Unused,
            lines: Vec::new(),
            triangles: Unused,
            texts: Unused,
            models: Unused,
        }
    }
}

/// Deletion of entities (`foxglove.SceneEntityDeletion`).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct SceneEntityDeletion {
    /// Entities older than this are deleted.
    pub timestamp: Time,
    /// `0`: the entity `id`; `1`: all entities of the topic.
    #[serde(rename = "type")]
    pub kind: u8,
    /// Entity id (for `kind = 0`).
    pub id: String,
}

/// Entities to add or replace and to delete (`foxglove.SceneUpdate`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SceneUpdate {
    /// Deletions, applied first.
    pub deletions: Vec<SceneEntityDeletion>,
    /// Entities to add or replace.
    pub entities: Vec<SceneEntity>,
}

/// A transform from a parent frame to a child frame
/// (`foxglove.FrameTransform`): a point `p` of the child frame is at
/// `translation + rotation · p` in the parent frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrameTransform {
    /// Time of the transform.
    pub timestamp: Time,
    /// Parent frame (`world`).
    pub parent_frame_id: String,
    /// Child frame (`car0`, …).
    pub child_frame_id: String,
    /// Origin of the child frame in the parent frame, m.
    pub translation: Vector3,
    /// Orientation of the child frame in the parent frame.
    pub rotation: Quaternion,
}

/// Several transforms in one message (`foxglove.FrameTransforms`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct FrameTransforms {
    /// The transforms.
    pub transforms: Vec<FrameTransform>,
}

/// Level of a [`Log`] message; serialized as Foxglove's integer enum
/// (`foxglove.LogLevel`: UNKNOWN 0, DEBUG 1, INFO 2, WARNING 3, ERROR 4,
/// FATAL 5; we send the three below).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(into = "u8", try_from = "u8")]
pub enum LogLevel {
    /// Information.
    Info,
    /// A warning (the run's soft events).
    Warning,
    /// An error.
    Error,
}

impl From<LogLevel> for u8 {
    fn from(l: LogLevel) -> u8 {
        match l {
            LogLevel::Info => 2,
            LogLevel::Warning => 3,
            LogLevel::Error => 4,
        }
    }
}

impl TryFrom<u8> for LogLevel {
    type Error = String;
    fn try_from(v: u8) -> Result<Self, String> {
        match v {
            2 => Ok(LogLevel::Info),
            3 => Ok(LogLevel::Warning),
            4 => Ok(LogLevel::Error),
            _ => Err(format!("log level {v} is not 2, 3 or 4")),
        }
    }
}

/// A log message (`foxglove.Log`), shown by Foxglove's Log panel.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Log {
    /// Time of the message.
    pub timestamp: Time,
    /// Level.
    pub level: LogLevel,
    /// The text.
    pub message: String,
    /// Who wrote it (`monorail-vbi`).
    pub name: String,
    /// Source file (the case file).
    pub file: String,
    /// Line in `file` (0: not known).
    pub line: u32,
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use nalgebra::{Matrix3, Rotation3};
    use serde_json::json;

    pub(crate) fn rot_x(a: f64) -> Matrix3<f64> {
        Matrix3::new(1.0, 0.0, 0.0, 0.0, a.cos(), -a.sin(), 0.0, a.sin(), a.cos())
    }
    pub(crate) fn rot_y(a: f64) -> Matrix3<f64> {
        Matrix3::new(a.cos(), 0.0, a.sin(), 0.0, 1.0, 0.0, -a.sin(), 0.0, a.cos())
    }
    pub(crate) fn rot_z(a: f64) -> Matrix3<f64> {
        Matrix3::new(a.cos(), -a.sin(), 0.0, a.sin(), a.cos(), 0.0, 0.0, 0.0, 1.0)
    }
    pub(crate) fn matrix(q: Quaternion) -> Matrix3<f64> {
        let u = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q.w, q.x, q.y, q.z));
        Rotation3::from(u).into_inner()
    }

    #[test]
    fn roll_pitch_yaw_is_rz_ry_rx() {
        // Reference: the product of the elementary rotation matrices
        // (roll about x first, then pitch about y, then yaw about z).
        let (roll, pitch, yaw) = (0.3, -0.2, 1.1);
        let q = Quaternion::from_roll_pitch_yaw(roll, pitch, yaw);
        let norm = (q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w).sqrt();
        assert!((norm - 1.0).abs() < 4.0 * f64::EPSILON);
        let diff = matrix(q) - rot_z(yaw) * rot_y(pitch) * rot_x(roll);
        assert!(diff.amax() < 8.0 * f64::EPSILON, "{diff}");
    }

    #[test]
    fn time_splits_seconds_and_nanoseconds() {
        assert_eq!(Time::from_ns(2_000_000_001), Time { sec: 2, nsec: 1 });
        assert_eq!(Time::from_ns(u64::MAX).sec, u32::MAX);
    }

    #[test]
    fn entity_serializes_every_required_key() {
        let e = SceneEntity::new("world", "x");
        let v = serde_json::to_value(&e).unwrap();
        for key in [
            "timestamp",
            "frame_id",
            "id",
            "lifetime",
            "frame_locked",
            "metadata",
            "arrows",
            "cubes",
            "spheres",
            "cylinders",
            "lines",
            "triangles",
            "texts",
            "models",
        ] {
            assert!(v.get(key).is_some(), "{key} missing");
        }
        assert_eq!(v["arrows"], json!([]));
        let back: SceneEntity = serde_json::from_value(v).unwrap();
        assert_eq!(back, e);
    }

    #[test]
    fn log_level_is_foxgloves_integer() {
        // foxglove.LogLevel: INFO 2, WARNING 3, ERROR 4.
        assert_eq!(serde_json::to_string(&LogLevel::Warning).unwrap(), "3");
        assert_eq!(
            serde_json::from_str::<LogLevel>("4").unwrap(),
            LogLevel::Error
        );
        assert!(serde_json::from_str::<LogLevel>("7").is_err());
    }

    #[test]
    fn line_type_is_an_integer() {
        assert_eq!(serde_json::to_string(&LineType::LineList).unwrap(), "2");
        assert!(serde_json::from_str::<LineType>("3").is_err());
    }
}
