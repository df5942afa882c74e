//! Templates of new cases (`monorail-vbi init`): a shipped bridge (or the
//! rigid track) with a shipped vehicle, as a commented case file and the
//! vehicle file it names, checked before they are handed out.
//!
//! A template is the shipped case itself (its comments give the sources
//! and the choices of every value), with `train.vehicle_file` naming the
//! chosen vehicle, written beside it as `vehicles/<name>.toml`. Both files
//! start with a `#:schema` directive naming the JSON Schema files
//! ([`input_schema`]) written beside them, so that an editor with
//! Taplo (Even Better TOML) completes and checks the keys.

use crate::app::input_schema::{self, SchemaKind};
use crate::case::{Case, CaseError};

/// A bridge of a template: a shipped case.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TemplateBridge {
    /// `cases/chongqing-pc-22m.toml`: 3 × 22 m prestressed-concrete track
    /// beams on piers (seed 001).
    Chongqing,
    /// `cases/wuhu-composite-28.71m.toml`: a 28.71 m steel–concrete
    /// composite span (seed 003).
    Wuhu,
    /// `cases/seed004-car-alone.toml`: no bridge, a 500 m rigid track (the
    /// car alone, seed 004's setting).
    Rigid,
}

/// A vehicle of a template: a shipped vehicle file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TemplateVehicle {
    /// `cases/vehicles/seed001_double_axle_15dof.toml`.
    Seed001DoubleAxle15,
    /// `cases/vehicles/seed000_double_axle_18dof.toml`.
    Seed000DoubleAxle18,
    /// `cases/vehicles/seed003_single_axle_13dof.toml`.
    Seed003SingleAxle13,
}

impl TemplateBridge {
    /// Every bridge, in the order `init --help` lists them.
    pub const ALL: [TemplateBridge; 3] = [
        TemplateBridge::Chongqing,
        TemplateBridge::Wuhu,
        TemplateBridge::Rigid,
    ];

    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            TemplateBridge::Chongqing => "chongqing",
            TemplateBridge::Wuhu => "wuhu",
            TemplateBridge::Rigid => "rigid",
        }
    }

    /// The shipped case it comes from, relative to `cases/`.
    pub fn shipped_case(self) -> &'static str {
        match self {
            TemplateBridge::Chongqing => "chongqing-pc-22m.toml",
            TemplateBridge::Wuhu => "wuhu-composite-28.71m.toml",
            TemplateBridge::Rigid => "seed004-car-alone.toml",
        }
    }

    fn text(self) -> &'static str {
        match self {
            TemplateBridge::Chongqing => include_str!("../../../../cases/chongqing-pc-22m.toml"),
            TemplateBridge::Wuhu => include_str!("../../../../cases/wuhu-composite-28.71m.toml"),
            TemplateBridge::Rigid => include_str!("../../../../cases/seed004-car-alone.toml"),
        }
    }

    /// The vehicle its shipped case runs.
    pub fn shipped_vehicle(self) -> TemplateVehicle {
        match self {
            TemplateBridge::Chongqing => TemplateVehicle::Seed001DoubleAxle15,
            TemplateBridge::Wuhu | TemplateBridge::Rigid => TemplateVehicle::Seed003SingleAxle13,
        }
    }
}

impl TemplateVehicle {
    /// Every vehicle.
    pub const ALL: [TemplateVehicle; 3] = [
        TemplateVehicle::Seed001DoubleAxle15,
        TemplateVehicle::Seed000DoubleAxle18,
        TemplateVehicle::Seed003SingleAxle13,
    ];

    /// The name on the command line: the shipped file's stem.
    pub fn name(self) -> &'static str {
        match self {
            TemplateVehicle::Seed001DoubleAxle15 => "seed001_double_axle_15dof",
            TemplateVehicle::Seed000DoubleAxle18 => "seed000_double_axle_18dof",
            TemplateVehicle::Seed003SingleAxle13 => "seed003_single_axle_13dof",
        }
    }

    fn text(self) -> &'static str {
        match self {
            TemplateVehicle::Seed001DoubleAxle15 => {
                include_str!("../../../../cases/vehicles/seed001_double_axle_15dof.toml")
            }
            TemplateVehicle::Seed000DoubleAxle18 => {
                include_str!("../../../../cases/vehicles/seed000_double_axle_18dof.toml")
            }
            TemplateVehicle::Seed003SingleAxle13 => {
                include_str!("../../../../cases/vehicles/seed003_single_axle_13dof.toml")
            }
        }
    }

    /// The vehicle file's path as the case names it.
    pub fn file(self) -> String {
        format!("vehicles/{}.toml", self.name())
    }
}

/// File name of the case a template writes.
pub const CASE_FILE: &str = "case.toml";
/// File name of the case schema written beside it.
pub const CASE_SCHEMA_FILE: &str = "case.schema.json";
/// File name of the vehicle schema written beside the case.
pub const VEHICLE_SCHEMA_FILE: &str = "vehicle.schema.json";

/// A new case: the files to write, relative to its directory, in order.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Template {
    /// (relative path, text): the case, the vehicle file, the two schemas.
    pub files: Vec<(String, String)>,
}

/// The template of `bridge` with `vehicle`, checked: the case it writes is
/// read and validated (with the vehicle file inlined, as `run` reads it)
/// before it is returned. `command` is the command line recorded in its
/// header. A combination the case's checks reject is that error.
pub fn template(
    bridge: TemplateBridge,
    vehicle: TemplateVehicle,
    command: &str,
) -> Result<Template, CaseError> {
    let shipped = bridge.shipped_vehicle().file();
    let line = format!("vehicle_file = \"{shipped}\"");
    let body = bridge.text();
    debug_assert!(body.contains(&line), "{}", bridge.shipped_case());
    let body = body.replacen(&line, &format!("vehicle_file = \"{}\"", vehicle.file()), 1);
    let case = format!(
        "#:schema ./{CASE_SCHEMA_FILE}\n\
         # A new case, written by `{command}` (monorail-vbi {version}):\n\
         # the shipped case cases/{case} with the vehicle {vfile} beside it.\n\
         # Change what your study needs: every key is documented in\n\
         # docs/case-format.md; the comments below give the sources of the\n\
         # shipped values. The #:schema line above lets an editor with Taplo\n\
         # (Even Better TOML) complete and check the keys.\n\
         #   monorail-vbi check {CASE_FILE}            validate, summarise the model\n\
         #   monorail-vbi run {CASE_FILE} --out out    run it\n\
         #\n{body}",
        version = crate::VERSION,
        case = bridge.shipped_case(),
        vfile = vehicle.file(),
    );
    let vehicle_text = format!("#:schema ../{VEHICLE_SCHEMA_FILE}\n{}", vehicle.text());

    // Checked as `run` reads it: the vehicle file inlined as [vehicle].
    let parse = |text: &str, file: &str| {
        text.parse::<toml::Table>()
            .map_err(|e| CaseError::syntax(file, e))
    };
    let mut tree = parse(&case, CASE_FILE)?;
    if let Some(toml::Value::Table(train)) = tree.get_mut("train") {
        train.remove("vehicle_file");
    }
    let vehicle_tree = parse(&vehicle_text, &vehicle.file())?;
    tree.insert("vehicle".into(), toml::Value::Table(vehicle_tree));
    Case::from_tree(tree, CASE_FILE, std::path::Path::new("."))?;

    Ok(Template {
        files: vec![
            (CASE_FILE.to_string(), case),
            (vehicle.file(), vehicle_text),
            (
                CASE_SCHEMA_FILE.to_string(),
                input_schema::text(SchemaKind::Case),
            ),
            (
                VEHICLE_SCHEMA_FILE.to_string(),
                input_schema::text(SchemaKind::Vehicle),
            ),
        ],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_bridge_with_its_own_vehicle_makes_a_valid_case() {
        for b in TemplateBridge::ALL {
            let t = template(b, b.shipped_vehicle(), "monorail-vbi init").unwrap();
            assert_eq!(t.files.len(), 4);
            assert!(t.files[0].1.starts_with("#:schema ./case.schema.json\n"));
            assert!(t.files[0].1.contains(&b.shipped_vehicle().file()));
        }
    }
}
