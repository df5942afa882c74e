//! One component of a connection between two points: a spring, an exact
//! constraint or nothing.

use serde::Deserialize;
use serde::de::{self, Deserializer, Visitor};
use std::fmt;

/// One component of a bearing or joint: a spring, an exact constraint or
/// nothing. Written as a number (N/m or N·m/rad) or `"rigid"` / `"free"`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Restraint {
    /// Exact constraint (eliminated, master–slave).
    Rigid,
    /// No connection.
    Free,
    /// A linear spring of this stiffness.
    Spring(f64),
}

impl<'de> Deserialize<'de> for Restraint {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = Restraint;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a stiffness (number) or \"rigid\" or \"free\"")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Restraint, E> {
                Ok(Restraint::Spring(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Restraint, E> {
                Ok(Restraint::Spring(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Restraint, E> {
                Ok(Restraint::Spring(v as f64))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Restraint, E> {
                match v {
                    "rigid" => Ok(Restraint::Rigid),
                    "free" => Ok(Restraint::Free),
                    other => Err(E::invalid_value(de::Unexpected::Str(other), &self)),
                }
            }
        }
        d.deserialize_any(V)
    }
}

impl schemars::JsonSchema for Restraint {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "Restraint".into()
    }

    fn json_schema(_: &mut schemars::SchemaGenerator) -> schemars::Schema {
        schemars::json_schema!({
            "description": "A stiffness (N/m or N·m/rad), or \"rigid\" (an exact constraint) or \"free\" (no connection).",
            "anyOf": [{ "type": "number" }, { "enum": ["rigid", "free"] }]
        })
    }
}

impl fmt::Display for Restraint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Restraint::Rigid => f.write_str("\"rigid\""),
            Restraint::Free => f.write_str("\"free\""),
            Restraint::Spring(k) => write!(f, "{k}"),
        }
    }
}
