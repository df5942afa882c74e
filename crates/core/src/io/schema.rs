//! Flat numeric message types and their JSON Schemas.
//!
//! Foxglove's Plot panel plots numeric fields by message path
//! (`/bridge/0/s1-mid.disp_vertical_m`), so every time history we log is a *flat*
//! JSON object of numbers: `{"t_s": 0.125, "disp_vertical_m": -0.0031, ...}`. A
//! [`FlatLayout`] is the one description of such a message type: the MCAP
//! writer derives the channel's JSON Schema from it ([`FlatLayout::json_schema`])
//! and writes value slices against it ([`FlatLayout::write_json`]), so schema and
//! messages agree by construction.
//!
//! Field names carry their unit (`disp_vertical_m`, `acc_vertical_mps2`,
//! `running_front_1_left_force_n`) as case keys do, and are the base names of
//! the `summary.json` keys of the same quantity (`disp_vertical_max_abs_m`); the first field is always `t_s`, the simulation time in
//! seconds (the same instant as the message's `log_time` in ns), filled in by
//! the writer.
//!
//! The standard layouts of the topics the solver writes are here too:
//! [`bridge_point_layout`], [`vehicle_body_layout`], [`tyre_forces_layout`],
//! [`train_layout`],
//! and the one structured message, the `/indices` summary
//! ([`IndicesMessage`], [`indices_schema`]).

use serde::Serialize;
use serde_json::ser::{CompactFormatter, Formatter};

use serde_json::{Map, Value, json};

/// Name of the time field every flat message starts with.
pub const TIME_FIELD: &str = "t_s";

/// Schema name of [`bridge_point_layout`].
pub const BRIDGE_POINT_SCHEMA: &str = "monorail_vbi.BridgePoint";
/// Schema name of [`vehicle_body_layout`].
pub const VEHICLE_BODY_SCHEMA: &str = "monorail_vbi.VehicleBody";
/// Schema name of [`tyre_forces_layout`].
pub const TYRE_FORCES_SCHEMA: &str = "monorail_vbi.TyreForces";
/// Schema name of [`train_layout`].
pub const TRAIN_SCHEMA: &str = "monorail_vbi.Train";
/// Schema name of the `/indices` summary ([`indices_schema`]).
pub const INDICES_SCHEMA: &str = "monorail_vbi.Indices";

/// One numeric field of a flat message.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Field {
    /// JSON key, with the unit in it (`disp_vertical_m`); letters, digits and `_`.
    pub name: String,
    /// Unit (SI, e.g. `m`, `m/s^2`, `N`, `rad`; `1` for a dimensionless index).
    pub unit: String,
    /// What the number is.
    pub description: String,
}

/// The fields of a flat numeric message type and its schema name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FlatLayout {
    schema_name: String,
    description: String,
    fields: Vec<Field>,
    /// `,"<name>":` per field, JSON-encoded once so that writing a message
    /// only formats numbers.
    keys: Vec<String>,
}

impl FlatLayout {
    /// An empty layout; add fields with [`FlatLayout::field`] or
    /// [`FlatLayout::push`].
    pub fn new(schema_name: impl Into<String>, description: impl Into<String>) -> Self {
        FlatLayout {
            schema_name: schema_name.into(),
            description: description.into(),
            fields: Vec::new(),
            keys: Vec::new(),
        }
    }

    /// Adds a field (builder style).
    pub fn field(mut self, name: &str, unit: &str, description: &str) -> Self {
        self.push(name, unit, description);
        self
    }

    /// Adds a field.
    pub fn push(&mut self, name: &str, unit: &str, description: &str) {
        let key = serde_json::to_string(name).unwrap_or_else(|_| format!("{name:?}"));
        self.keys.push(format!(",{key}:"));
        self.fields.push(Field {
            name: name.to_string(),
            unit: unit.to_string(),
            description: description.to_string(),
        });
    }

    /// The schema name (the MCAP schema record's name, e.g.
    /// `monorail_vbi.BridgePoint`).
    pub fn schema_name(&self) -> &str {
        &self.schema_name
    }

    /// The value fields, in the order values are given (without `t_s`).
    pub fn fields(&self) -> &[Field] {
        &self.fields
    }

    /// Number of value fields (without `t_s`).
    pub fn len(&self) -> usize {
        self.fields.len()
    }

    /// Whether the layout has no value fields.
    pub fn is_empty(&self) -> bool {
        self.fields.is_empty()
    }

    /// Checks the schema and field names: non-empty, letters, digits, `_`
    /// and `.` (schema only), fields unique and not `t_s`. Returns the kind
    /// of name, the offending name and the reason.
    pub fn check_names(&self) -> Result<(), (&'static str, String, String)> {
        let schema_ok = !self.schema_name.is_empty()
            && self
                .schema_name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '.');
        if !schema_ok {
            return Err((
                "schema",
                self.schema_name.clone(),
                "a schema name is non-empty ASCII letters, digits, '_' and '.'".into(),
            ));
        }
        let mut seen = std::collections::BTreeSet::new();
        for f in &self.fields {
            if let Err(reason) = check_identifier(&f.name) {
                return Err(("field", f.name.clone(), reason));
            }
            if f.name == TIME_FIELD {
                return Err((
                    "field",
                    f.name.clone(),
                    "`t_s` is the time field the writer adds itself".into(),
                ));
            }
            if !seen.insert(f.name.as_str()) {
                return Err((
                    "field",
                    f.name.clone(),
                    format!("appears twice in {}", self.schema_name),
                ));
            }
        }
        Ok(())
    }

    /// The JSON Schema of the messages: an object with `t_s` and every field
    /// as a required number, no other keys. Uses only keywords that draft-07
    /// and 2020-12 read alike, and no `$schema` (as Foxglove's own schemas).
    pub fn json_schema(&self) -> Value {
        let mut props = Map::new();
        props.insert(
            TIME_FIELD.into(),
            json!({"type": "number", "minimum": 0, "description": "simulation time [s]"}),
        );
        for f in &self.fields {
            props.insert(
                f.name.clone(),
                json!({"type": "number", "description": format!("{} [{}]", f.description, f.unit)}),
            );
        }
        let required: Vec<&str> = std::iter::once(TIME_FIELD)
            .chain(self.fields.iter().map(|f| f.name.as_str()))
            .collect();
        json!({
            "title": self.schema_name,
            "description": self.description,
            "type": "object",
            "properties": props,
            "required": required,
            "additionalProperties": false,
        })
    }

    /// Appends the message `{"t_s":…,"<field>":…,…}` to `out`: `t_s`,
    /// then `values` in field order, numbers formatted as serde_json does
    /// (shortest round-trip form). Refuses a length mismatch, and NaN or ±∞
    /// (JSON has no such numbers) naming the field; `out` may then hold a
    /// partial message.
    pub fn write_json(&self, t_s: f64, values: &[f64], out: &mut Vec<u8>) -> Result<(), String> {
        if values.len() != self.fields.len() {
            return Err(format!(
                "{} values for the {} fields of {}",
                values.len(),
                self.fields.len(),
                self.schema_name
            ));
        }
        let number = |out: &mut Vec<u8>, name: &str, v: f64| {
            if !v.is_finite() {
                return Err(format!("{name} = {v}: JSON numbers are finite"));
            }
            CompactFormatter
                .write_f64(out, v)
                .map_err(|e| format!("{name}: {e}"))
        };
        out.extend_from_slice(b"{\"t_s\":");
        number(out, TIME_FIELD, t_s)?;
        for ((key, f), &v) in self.keys.iter().zip(&self.fields).zip(values) {
            out.extend_from_slice(key.as_bytes());
            number(out, &f.name, v)?;
        }
        out.push(b'}');
        Ok(())
    }
}

/// Identifier rule for field names: `[A-Za-z_][A-Za-z0-9_]*`, so that
/// Foxglove message paths (`/topic.field`) need no quoting.
fn check_identifier(name: &str) -> Result<(), String> {
    let mut chars = name.chars();
    let first_ok = chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_');
    if first_ok && chars.all(|c| c.is_ascii_alphanumeric() || c == '_') {
        Ok(())
    } else {
        Err("a field name is ASCII letters, digits and '_', not starting with a digit".into())
    }
}

/// A translational or rotational degree of freedom of a vehicle body.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BodyDof {
    /// Name without unit, e.g. `body_z`, `bogie1_roll`.
    pub name: String,
    /// Whether the DOF is an angle (rad) rather than a length (m).
    pub rotational: bool,
}

impl BodyDof {
    /// A translational DOF (m).
    pub fn translation(name: &str) -> Self {
        BodyDof {
            name: name.into(),
            rotational: false,
        }
    }

    /// A rotational DOF (rad).
    pub fn rotation(name: &str) -> Self {
        BodyDof {
            name: name.into(),
            rotational: true,
        }
    }
}

/// Fields of [`bridge_point_layout`]: name, unit, description. The names
/// are the base names of `summary.json`'s point keys (`disp_vertical_m` ↔
/// `disp_vertical_max_abs_m`) and the Python `Point` arrays
/// (docs/outputs.md, *One name per quantity*).
const BRIDGE_POINT_FIELDS: [(&str, &str, &str); 10] = [
    ("disp_lateral_m", "m", "lateral displacement"),
    (
        "disp_vertical_m",
        "m",
        "vertical displacement (up positive)",
    ),
    ("torsion_rad", "rad", "torsion angle about the beam axis"),
    (
        "rotation_rad",
        "rad",
        "vertical bending rotation about the lateral axis (the beam-end rotation at a span end)",
    ),
    ("vel_lateral_mps", "m/s", "lateral velocity"),
    ("vel_vertical_mps", "m/s", "vertical velocity"),
    ("vel_torsion_radps", "rad/s", "torsional angular velocity"),
    (
        "acc_lateral_mps2",
        "m/s^2",
        "lateral acceleration (unfiltered)",
    ),
    (
        "acc_vertical_mps2",
        "m/s^2",
        "vertical acceleration (unfiltered)",
    ),
    (
        "acc_torsion_radps2",
        "rad/s^2",
        "torsional angular acceleration",
    ),
];

/// Layout of `/bridge/<beam>/<point>`: lateral and vertical displacement,
/// torsion angle and bending rotation of a beam point, then the rates and
/// accelerations of the translations and the torsion, in the order of
/// [`BridgePointSample::values`]. Axes: y lateral, z up, x along the beam
/// (torsion about x, bending rotation about y).
pub fn bridge_point_layout() -> FlatLayout {
    let mut l = FlatLayout::new(
        BRIDGE_POINT_SCHEMA,
        "Response of one track-beam point: lateral (y) and vertical (z) displacement, torsion (rotation about the beam axis x) and bending rotation (about y), the rates and accelerations of the translations and the torsion",
    );
    for (name, unit, what) in BRIDGE_POINT_FIELDS {
        l.push(name, unit, what);
    }
    l
}

/// One sample of a bridge point in the order of [`bridge_point_layout`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct BridgePointSample {
    /// Lateral displacement, m.
    pub disp_lateral_m: f64,
    /// Vertical displacement (up positive), m.
    pub disp_vertical_m: f64,
    /// Torsion angle about the beam axis, rad.
    pub torsion_rad: f64,
    /// Vertical bending rotation (about the lateral axis), rad.
    pub rotation_rad: f64,
    /// Lateral velocity, m/s.
    pub vel_lateral_mps: f64,
    /// Vertical velocity, m/s.
    pub vel_vertical_mps: f64,
    /// Torsional angular velocity, rad/s.
    pub vel_torsion_radps: f64,
    /// Lateral acceleration, m/s².
    pub acc_lateral_mps2: f64,
    /// Vertical acceleration, m/s².
    pub acc_vertical_mps2: f64,
    /// Torsional angular acceleration, rad/s².
    pub acc_torsion_radps2: f64,
}

impl BridgePointSample {
    /// The values in layout order.
    pub fn values(&self) -> [f64; 10] {
        [
            self.disp_lateral_m,
            self.disp_vertical_m,
            self.torsion_rad,
            self.rotation_rad,
            self.vel_lateral_mps,
            self.vel_vertical_mps,
            self.vel_torsion_radps,
            self.acc_lateral_mps2,
            self.acc_vertical_mps2,
            self.acc_torsion_radps2,
        ]
    }
}

/// Layout of `/vehicle/<car>/body`: the car's DOFs (body and bogies), then
/// their velocities, then their accelerations — values are
/// `[u_0..u_n, v_0..v_n, a_0..a_n]`, so a solver copies three slices —,
/// then the vertical and lateral acceleration of each body point
/// (`body_points`: `centre`, `above-<bogie>`).
/// Field names are `<dof>_disp_m`, `<dof>_vel_mps`, `<dof>_acc_mps2` (`_rad`,
/// `_radps`, `_radps2` for a rotation) and `<point>_acc_vertical_mps2`,
/// `<point>_acc_lateral_mps2` (`-` in a point name becomes `_`).
pub fn vehicle_body_layout(dofs: &[BodyDof], body_points: &[&str]) -> FlatLayout {
    let mut l = FlatLayout::new(
        VEHICLE_BODY_SCHEMA,
        "Degrees of freedom of one car (body and bogies), their velocities and accelerations, and the accelerations of the car-body points",
    );
    for (quantity, what) in [
        ("disp", "displacement"),
        ("vel", "velocity"),
        ("acc", "acceleration"),
    ] {
        for d in dofs {
            let (suffix, unit) = match (d.rotational, quantity) {
                (false, "disp") => ("m", "m"),
                (false, "vel") => ("mps", "m/s"),
                (false, _) => ("mps2", "m/s^2"),
                (true, "disp") => ("rad", "rad"),
                (true, "vel") => ("radps", "rad/s"),
                (true, _) => ("radps2", "rad/s^2"),
            };
            l.push(
                &format!("{}_{quantity}_{suffix}", d.name),
                unit,
                &format!("{} {what}", d.name),
            );
        }
    }
    for p in body_points {
        let name = p.replace(['-', '.'], "_");
        for dir in ["vertical", "lateral"] {
            l.push(
                &format!("{name}_acc_{dir}_mps2"),
                "m/s^2",
                &format!("{dir} acceleration of the car body at {p}"),
            );
        }
    }
    l
}

/// Layout of `/vehicle/<car>/tyres`: the contact force of every tyre,
/// `<tyre>_force_n` (compression positive; negative where the tyre would
/// lift off, since the linear contact stays attached).
pub fn tyre_forces_layout(tyres: &[&str]) -> FlatLayout {
    let mut l = FlatLayout::new(
        TYRE_FORCES_SCHEMA,
        "Contact force of every tyre of one car (running tyres vertical, guide and stabilising tyres lateral; compression positive)",
    );
    for t in tyres {
        l.push(
            &format!("{t}_force_n"),
            "N",
            &format!("{t} tyre contact force"),
        );
    }
    l
}

/// Layout of `/train`: the train-front position and the speed.
pub fn train_layout() -> FlatLayout {
    FlatLayout::new(
        TRAIN_SCHEMA,
        "Reference motion of the train: position of its front along the track and its speed",
    )
    .field("position_m", "m", "train-front position along the track")
    .field("speed_mps", "m/s", "train speed")
}

/// One row of [`IndicesMessage`]: an index as in `summary.json`, except
/// that absent and non-finite numbers are left out instead of being `null`
/// (JSON numbers are finite; our messages hold no `null`). `K` is the
/// index kind, serialized as its name.
#[derive(Debug, Clone, Serialize)]
pub struct IndexRow<'a, K> {
    /// Where the index was taken (`beam0.span1.midspan`).
    pub name: &'a str,
    /// Which index (`bridge_vertical_deflection`, …).
    pub kind: K,
    /// The value (left out if not finite).
    #[serde(skip_serializing_if = "not_finite")]
    pub value: f64,
    /// Its unit.
    pub unit: &'a str,
    /// The limit, if any.
    #[serde(skip_serializing_if = "no_finite")]
    pub limit: Option<f64>,
    /// |value| / limit.
    #[serde(skip_serializing_if = "no_finite")]
    pub utilisation: Option<f64>,
    /// |value| ≤ limit.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pass: Option<bool>,
    /// Grade on the index's graded scale.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub grade: Option<&'a str>,
    /// Source of the limit.
    pub source: &'a str,
}

fn not_finite(v: &f64) -> bool {
    !v.is_finite()
}

fn no_finite(v: &Option<f64>) -> bool {
    !v.is_some_and(f64::is_finite)
}

/// The `/indices` message: the run's summary once, at the end time.
#[derive(Debug, Clone, Serialize)]
pub struct IndicesMessage<'a, K> {
    /// Simulation time of the summary, s.
    pub t_s: f64,
    /// Number of indices that exceed their limit.
    pub n_fail: usize,
    /// Every index, in `summary.json` order.
    pub indices: Vec<IndexRow<'a, K>>,
}

impl<'a, K> IndicesMessage<'a, K> {
    /// The message for `rows` at `t_s`.
    pub fn new(t_s: f64, rows: Vec<IndexRow<'a, K>>) -> Self {
        IndicesMessage {
            t_s,
            n_fail: rows.iter().filter(|r| r.pass == Some(false)).count(),
            indices: rows,
        }
    }
}

/// JSON Schema of [`IndicesMessage`] (`monorail_vbi.Indices`); `kinds` are
/// the names an index kind may take.
pub fn indices_schema(kinds: &[Value]) -> Value {
    let number = |d: &str| json!({"type": "number", "description": d});
    json!({
        "title": INDICES_SCHEMA,
        "description": "Summary indices of the run (as summary.json), judged against their limits",
        "type": "object",
        "properties": {
            "t_s": {"type": "number", "minimum": 0, "description": "simulation time of the summary [s]"},
            "n_fail": {"type": "integer", "minimum": 0, "description": "indices exceeding their limit"},
            "indices": {
                "type": "array",
                "items": {
                    "type": "object",
                    "properties": {
                        "name": {"type": "string", "description": "where the index was taken"},
                        "kind": {"type": "string", "enum": kinds},
                        "value": number("the index, in `unit` (absent if not finite)"),
                        "unit": {"type": "string"},
                        "limit": number("limit in `unit`, if any"),
                        "utilisation": number("|value| / limit"),
                        "pass": {"type": "boolean", "description": "|value| <= limit"},
                        "grade": {"type": "string", "description": "class on the index's graded scale"},
                        "source": {"type": "string", "description": "standard or case key of the limit"}
                    },
                    "required": ["name", "kind", "unit", "source"],
                    "additionalProperties": false
                }
            }
        },
        "required": ["t_s", "n_fail", "indices"],
        "additionalProperties": false
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn record_serializes_time_then_fields_in_order() {
        let l = FlatLayout::new("x.Y", "d")
            .field("a_m", "m", "a")
            .field("b_N", "N", "b");
        let mut out = Vec::new();
        l.write_json(0.5, &[1.25, -3.0], &mut out).unwrap();
        assert_eq!(out, br#"{"t_s":0.5,"a_m":1.25,"b_N":-3.0}"#);
        // Each number is formatted as serde_json formats it.
        for (v, text) in [
            (0.1 + 0.2, "0.30000000000000004"),
            (1e300, "1e+300"),
            (-0.0, "-0.0"),
        ] {
            out.clear();
            l.write_json(v, &[0.0, 0.0], &mut out).unwrap();
            let head = format!("{{\"t_s\":{text},");
            assert!(
                out.starts_with(head.as_bytes()),
                "{}",
                String::from_utf8_lossy(&out)
            );
            assert_eq!(serde_json::to_string(&v).unwrap(), text);
        }
        out.clear();
        let err = l.write_json(0.5, &[f64::NAN, 1.0], &mut out).unwrap_err();
        assert!(err.contains("a_m"), "{err}");
        assert!(l.write_json(0.5, &[1.0], &mut out).is_err());
    }

    #[test]
    fn schema_requires_every_field_and_nothing_else() {
        let l = FlatLayout::new("x.Y", "d").field("a_m", "m", "a");
        let s = l.json_schema();
        assert_eq!(s["title"], "x.Y");
        assert_eq!(s["required"], json!(["t_s", "a_m"]));
        assert_eq!(s["additionalProperties"], json!(false));
        assert_eq!(s["properties"]["a_m"]["type"], "number");
    }

    #[test]
    fn names_are_checked() {
        let ok = bridge_point_layout();
        assert!(ok.check_names().is_ok());
        let dup = FlatLayout::new("x.Y", "")
            .field("a", "m", "")
            .field("a", "m", "");
        assert_eq!(dup.check_names().unwrap_err().1, "a");
        let bad = FlatLayout::new("x.Y", "").field("1a", "m", "");
        assert_eq!(bad.check_names().unwrap_err().0, "field");
        let dash = FlatLayout::new("x.Y", "").field("a-b", "m", "");
        assert!(dash.check_names().is_err());
        let time = FlatLayout::new("x.Y", "").field("t_s", "s", "");
        assert!(time.check_names().is_err());
        let schema = FlatLayout::new("x Y", "");
        assert_eq!(schema.check_names().unwrap_err().0, "schema");
    }

    #[test]
    fn bridge_point_sample_matches_its_layout() {
        // The typed sample and the layout must list the same fields in the
        // same order: compare the struct's serde keys with the layout.
        let s = BridgePointSample {
            disp_lateral_m: 1.0,
            disp_vertical_m: 2.0,
            torsion_rad: 3.0,
            rotation_rad: 3.5,
            vel_lateral_mps: 4.0,
            vel_vertical_mps: 5.0,
            vel_torsion_radps: 6.0,
            acc_lateral_mps2: 7.0,
            acc_vertical_mps2: 8.0,
            acc_torsion_radps2: 9.0,
        };
        let typed = serde_json::to_value(s).unwrap();
        let l = bridge_point_layout();
        let values = s.values();
        let names: Vec<&str> = l.fields().iter().map(|f| f.name.as_str()).collect();
        let typed_names: Vec<&str> = typed
            .as_object()
            .unwrap()
            .keys()
            .map(|k| k.as_str())
            .collect();
        let mut sorted = names.clone();
        sorted.sort_unstable();
        // serde_json's Map is sorted by key (no preserve_order feature).
        assert_eq!(typed_names, sorted);
        for (f, v) in l.fields().iter().zip(values) {
            assert_eq!(typed[&f.name], json!(v), "field {}", f.name);
        }
    }

    #[test]
    fn body_layout_groups_displacements_velocities_accelerations() {
        let l = vehicle_body_layout(
            &[
                BodyDof::translation("body_z"),
                BodyDof::rotation("body_roll"),
            ],
            &["above-bogie_front"],
        );
        let names: Vec<&str> = l.fields().iter().map(|f| f.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "body_z_disp_m",
                "body_roll_disp_rad",
                "body_z_vel_mps",
                "body_roll_vel_radps",
                "body_z_acc_mps2",
                "body_roll_acc_radps2",
                "above_bogie_front_acc_vertical_mps2",
                "above_bogie_front_acc_lateral_mps2"
            ]
        );
        assert_eq!(l.fields()[5].unit, "rad/s^2");
        assert!(l.check_names().is_ok());
    }

    #[test]
    fn tyre_layout_names_forces_in_newton() {
        let l = tyre_forces_layout(&["run_b1_fl", "guide_b1_fr"]);
        assert_eq!(l.fields()[1].name, "guide_b1_fr_force_n");
        assert_eq!(l.fields()[1].unit, "N");
    }
}
