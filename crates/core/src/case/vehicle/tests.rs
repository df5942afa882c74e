//! Vehicle input: expansion of the mirror and repeat helpers, and errors
//! that name key, value and what is allowed.

use super::*;
use crate::irregularity::TrackPath;

const MINI: &str = r#"
name = "mini"
length_m = 15.0
[bodies.body]
mass_kg = 10000.0
inertia_kg_m2 = { roll = 1.0e4, pitch = 1.0e5, yaw = 1.0e5 }
cg_m = [0.0, 0.0, 1.2]
dofs = ["y", "z", "roll", "pitch", "yaw"]
[bodies.bogie]
mass_kg = 5000.0
inertia_kg_m2 = { roll = 2.0e3, pitch = 9.0e3, yaw = 3.0e3 }
cg_m = [4.8, 0.0, 0.4]
dofs = ["y", "z", "roll", "yaw"]
[[connections]]
kind = "air_spring"
bodies = ["body", "bogie"]
point_m = [4.8, 1.0, 0.7]
mirror_y = true
stiffness_n_per_m = { y = 1.0e5, z = 2.0e5 }
[[tyres]]
name = "run"
kind = "running"
body = "bogie"
contact_m = [4.8, 0.2, 0.0]
mirror_y = true
stiffness_n_per_m = 1.0e6
[[tyres]]
name = "side"
kind = "guide"
body = "bogie"
contact_m = [4.8, 0.35, -0.25]
x_offsets_m = [-1.25, 1.25]
mirror_y = true
stiffness_n_per_m = 1.0e6
preload_n = 5000.0
"#;

fn with(extra: &str, replace: Option<(&str, &str)>) -> Result<VehicleSpec, CaseError> {
    let mut text = MINI.to_string();
    if let Some((a, b)) = replace {
        assert!(text.contains(a), "{a}");
        text = text.replacen(a, b, 1);
    }
    text.push_str(extra);
    VehicleSpec::from_toml_str(&text, "v.toml")
}

fn invalid_at(e: &CaseError, path: &str) {
    assert_eq!(e.path(), Some(path), "{e}");
    assert_eq!(e.file(), "v.toml");
}

#[test]
fn mini_vehicle_expands_tyres_and_connections() {
    let v = with("", None).unwrap();
    let t = v.expanded_tyres().unwrap();
    let names: Vec<&str> = t.iter().map(|t| t.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "run_left",
            "run_right",
            "side_1_left",
            "side_1_right",
            "side_2_left",
            "side_2_right"
        ]
    );
    assert_eq!(t[1].path, TrackPath::RunningRight);
    assert_eq!(t[3].path, TrackPath::GuideRight);
    assert_eq!(t[3].normal, [0.0, -1.0, 0.0]);
    assert_eq!(t[3].contact_m, [3.55, -0.35, -0.25]);
    assert_eq!(t[3].path_sign(), -1.0);
    assert_eq!(t[2].path_sign(), 1.0);
    let c = v.expanded_connections();
    assert_eq!(c.len(), 2);
    assert_eq!(c[1].name, "air_spring_0_right");
}

#[test]
fn bad_vehicle_inputs_name_key_value_and_allowed() {
    let e = with("", Some(("mass_kg = 10000.0", "mass_kg = -10.0"))).unwrap_err();
    invalid_at(&e, "bodies.body.mass_kg");
    assert!(e.to_string().contains("-10"), "{e}");
    assert!(e.to_string().contains("greater than 0"), "{e}");

    let e = with(
        "",
        Some(("stiffness_n_per_m = 1.0e6", "stiffness_n_per_m = 0.0")),
    )
    .unwrap_err();
    invalid_at(&e, "tyres[0].stiffness_n_per_m");
    assert!(e.to_string().contains("tyre stiffness"), "{e}");

    let e = with("", Some(("body = \"bogie\"", "body = \"bogi\""))).unwrap_err();
    invalid_at(&e, "tyres[0].body");
    assert!(e.to_string().contains("did you mean \"bogie\""), "{e}");

    let e = with(
        "",
        Some(("\"yaw\"]\n[bodies.bogie]", "\"yawn\"]\n[bodies.bogie]")),
    )
    .unwrap_err();
    assert_eq!(e.path(), Some("bodies.body.dofs[4]"), "{e}");
    assert!(e.to_string().contains("did you mean \"yaw\""), "{e}");

    let e = with("", Some(("kind = \"guide\"", "kind = \"guiding\""))).unwrap_err();
    assert_eq!(e.path(), Some("tyres[1].kind"), "{e}");

    let e = with(
        "",
        Some((
            "bodies = [\"body\", \"bogie\"]",
            "bodies = [\"body\", \"body\"]",
        )),
    )
    .unwrap_err();
    invalid_at(&e, "connections[0].bodies");

    let e = with("", Some(("kind = \"air_spring\"", "kind = \"airspring\""))).unwrap_err();
    assert_eq!(e.path(), Some("connections[0].kind"), "{e}");
    assert!(e.to_string().contains("did you mean \"air_spring\""), "{e}");

    let e = with(
        "",
        Some(("stiffness_n_per_m = { y", "stifness_n_per_m = { y")),
    )
    .unwrap_err();
    assert!(
        matches!(&e, CaseError::UnknownKey { path, suggestion: Some(s), .. }
            if path == "connections[0].stifness_n_per_m" && s == "stiffness_n_per_m"),
        "{e}"
    );

    let e = with(
        "",
        Some((
            "contact_m = [4.8, 0.35, -0.25]",
            "contact_m = [4.8, 0.0, -0.25]",
        )),
    )
    .unwrap_err();
    invalid_at(&e, "tyres[1].mirror_y");

    let e = with(
        "",
        Some((
            "preload_n = 5000.0",
            "preload_n = 5000.0\nnormal = [0.0, 0.0, 1.0]",
        )),
    )
    .unwrap_err();
    invalid_at(&e, "tyres[1].normal");

    let e = with(
        "",
        Some(("name = \"run\"", "name = \"run\"\npath = \"runing_left\"")),
    )
    .unwrap_err();
    invalid_at(&e, "tyres[0].path");
    assert!(
        e.to_string().contains("did you mean \"running_left\""),
        "{e}"
    );

    let e = with(
        "",
        Some((
            "name = \"side\"\nkind = \"guide\"\nbody = \"bogie\"\ncontact_m = [4.8, 0.35, -0.25]\nx_offsets_m = [-1.25, 1.25]",
            "name = \"run\"\nkind = \"guide\"\nbody = \"bogie\"\ncontact_m = [4.8, 0.35, -0.25]",
        )),
    )
    .unwrap_err();
    invalid_at(&e, "tyres[1].name");

    // A name that is a group name would make key paths ambiguous.
    let e = with("", Some(("name = \"side\"", "name = \"guide\""))).unwrap_err();
    invalid_at(&e, "tyres[1].name");
    assert!(e.to_string().contains("group"), "{e}");
    let e = with(
        "",
        Some((
            "kind = \"air_spring\"",
            "kind = \"air_spring\"\nname = \"all\"",
        )),
    )
    .unwrap_err();
    invalid_at(&e, "connections[0].name");

    let e = with("", Some(("\"roll\", \"yaw\"]", "\"roll\", \"roll\"]"))).unwrap_err();
    invalid_at(&e, "bodies.bogie.dofs[3]");

    let e = with(
        "",
        Some(("length_m = 15.0", "length_m = 15.0\ncar_body = \"carbody\"")),
    )
    .unwrap_err();
    invalid_at(&e, "car_body");
}

// Vehicle parts by name and group in key paths (issue 11 item 5).

use crate::case::Case;
use crate::case::CaseError;

fn shipped(rel: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../cases")
        .join(rel)
}

fn set(case: &Case, sets: &[(&str, f64)]) -> Result<Case, CaseError> {
    case.with_overrides(sets.iter().map(|(k, v)| (*k, toml::Value::Float(*v))))
}

fn tyre<'a>(c: &'a Case, name: &str) -> &'a TyreSpec {
    let v = c.spec().vehicle.as_ref().unwrap();
    v.tyres
        .iter()
        .find(|t| t.name.as_deref() == Some(name))
        .unwrap()
}

fn bushing<'a>(c: &'a Case, name: &str) -> &'a BushingSpec {
    let v = c.spec().vehicle.as_ref().unwrap();
    v.connections
        .iter()
        .find_map(|c| match c {
            ConnectionSpec::AirSpring(b) | ConnectionSpec::TractionLink(b)
                if b.name.as_deref() == Some(name) =>
            {
                Some(b)
            }
            _ => None,
        })
        .unwrap()
}

/// Names, groups and bodies over the included vehicle file of the shipped
/// Chongqing case, and the same overrides over the same vehicle written
/// inline: the same vehicle and the same input hash. The name is given
/// before its group and still holds (names are applied after groups).
#[test]
fn parts_by_name_and_group_over_an_included_and_an_inline_vehicle() {
    let base = Case::from_file(shipped("chongqing-pc-22m.toml")).unwrap();
    let sets = [
        ("vehicle.tyres.guide_front.damping_n_s_per_m", 1850.0),
        ("vehicle.tyres.guide.damping_n_s_per_m", 18500.0),
        ("vehicle.tyres.running_rear.stiffness_n_per_m", 2.36e6),
        ("vehicle.connections.air_spring.stiffness_n_per_m.y", 1.5e5),
        ("vehicle.bodies.body.mass_kg", 15000.0),
    ];
    let included = set(&base, &sets).unwrap();
    let c = &included;
    assert_eq!(tyre(c, "guide_front").damping_n_s_per_m, 1850.0);
    assert_eq!(tyre(c, "guide_rear").damping_n_s_per_m, 18500.0);
    assert_eq!(tyre(c, "stabilizing_front").damping_n_s_per_m, 185000.0);
    assert_eq!(tyre(c, "running_rear").stiffness_n_per_m, 2.36e6);
    assert_eq!(tyre(c, "running_front").stiffness_n_per_m, 1.18e6);
    for name in ["air_spring_front", "air_spring_rear"] {
        let s = bushing(c, name).stiffness_n_per_m;
        assert_eq!((s.x, s.y, s.z), (980000.0, 1.5e5, 160000.0), "{name}");
    }
    assert_eq!(bushing(c, "traction_front").stiffness_n_per_m.y, 50000.0);
    let v = c.spec().vehicle.as_ref().unwrap();
    assert_eq!(v.bodies["body"].mass_kg, 15000.0);
    assert_eq!(v.bodies["bogie_front"].mass_kg, 6596.0);
    // The group reaches every copy: four guide tyres per bogie.
    let model = crate::vehicle::VehicleModel::new(
        &v.input().unwrap(),
        crate::vehicle::PassengerLoad::Empty,
    )
    .unwrap();
    let guides: Vec<f64> = model
        .tyres
        .iter()
        .filter(|t| t.name.starts_with("guide_rear"))
        .map(|t| t.damping_n_s_per_m)
        .collect();
    assert_eq!(guides, [18500.0; 4]);

    let inline = Case::from_toml_str(&base.to_toml(), "inline.toml", shipped("")).unwrap();
    assert!(inline.spec().vehicle == base.spec().vehicle);
    let inline = set(&inline, &sets).unwrap();
    assert!(inline.spec().vehicle == included.spec().vehicle);
    assert_eq!(inline.input_hash(), included.input_hash());
    // Reading by name.
    let get = |p: &str| crate::case::overrides::get_path(included.tree(), p).cloned();
    assert_eq!(
        get("vehicle.tyres.guide_rear.damping_n_s_per_m"),
        Some(toml::Value::Float(18500.0))
    );
    assert_eq!(get("vehicle.tyres.guide.damping_n_s_per_m"), None);
}

/// A case may patch its included vehicle with `[vehicle.tyres.<selector>]`
/// tables, as the overrides do.
#[test]
fn a_case_file_patches_its_vehicle_by_name() {
    let text = std::fs::read_to_string(shipped("chongqing-pc-22m.toml")).unwrap()
        + "\n[vehicle.tyres.guide]\npreload_n = 10000.0\n[vehicle.tyres.guide_rear]\npreload_n = 7000.0\n";
    let c = Case::from_toml_str(&text, "patched.toml", shipped("")).unwrap();
    assert_eq!(tyre(&c, "guide_front").preload_n, 10000.0);
    assert_eq!(tyre(&c, "guide_rear").preload_n, 7000.0);
    assert_eq!(tyre(&c, "stabilizing_front").preload_n, 5000.0);
    let o = set(
        &Case::from_file(shipped("chongqing-pc-22m.toml")).unwrap(),
        &[
            ("vehicle.tyres.guide.preload_n", 10000.0),
            ("vehicle.tyres.guide_rear.preload_n", 7000.0),
        ],
    )
    .unwrap();
    assert_eq!(o.input_hash(), c.input_hash());
}

#[test]
fn bad_names_are_errors_with_a_suggestion() {
    let base = Case::from_file(shipped("chongqing-pc-22m.toml")).unwrap();
    let inline = Case::from_toml_str(&base.to_toml(), "inline.toml", shipped("")).unwrap();
    for case in [&base, &inline] {
        let err = |path: &str| set(case, &[(path, 1.0)]).unwrap_err();
        let e = err("vehicle.tyres.gude.stiffness_n_per_m");
        assert_eq!(e.path(), Some("vehicle.tyres.gude"), "{e}");
        let m = e.to_string();
        assert!(m.contains("did you mean `guide`?"), "{m}");
        assert!(m.contains("guide_front, guide_rear"), "{m}");
        assert!(
            m.contains("groups: running, guide, stabilizing, all"),
            "{m}"
        );
        assert!(m.starts_with(case.label()), "{m}");
        let e = err("vehicle.connections.air_sprng_front.damping_n_s_per_m.z");
        assert!(
            e.to_string().contains("did you mean `air_spring_front`?"),
            "{e}"
        );
        let e = err("vehicle.connections.damper.damping_n_s_per_m");
        assert!(e.to_string().contains("no damper connection"), "{e}");
        let e = err("vehicle.tyres.running_front_1_left.stiffness_n_per_m");
        assert!(e.to_string().contains("address `running_front`"), "{e}");
        let e = err("vehicle.tyres.guide");
        assert!(e.to_string().contains("set a key below it"), "{e}");
        let e = err("vehicle.bodies.bogie_frnt.mass_kg");
        assert_eq!(e.path(), Some("vehicle.bodies.bogie_frnt"), "{e}");
        assert!(e.to_string().contains("did you mean `bogie_front`?"), "{e}");
        // A key the entries do not have is the format's unknown key.
        let e = err("vehicle.tyres.guide.stifness_n_per_m");
        assert!(
            e.to_string().contains("did you mean `stiffness_n_per_m`?"),
            "{e}"
        );
    }
}
