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
name = "guide"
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
            "guide_1_left",
            "guide_1_right",
            "guide_2_left",
            "guide_2_right"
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
            "name = \"guide\"\nkind = \"guide\"\nbody = \"bogie\"\ncontact_m = [4.8, 0.35, -0.25]\nx_offsets_m = [-1.25, 1.25]",
            "name = \"run\"\nkind = \"guide\"\nbody = \"bogie\"\ncontact_m = [4.8, 0.35, -0.25]",
        )),
    )
    .unwrap_err();
    invalid_at(&e, "tyres[1].name");

    let e = with("", Some(("\"roll\", \"yaw\"]", "\"roll\", \"roll\"]"))).unwrap_err();
    invalid_at(&e, "bodies.bogie.dofs[3]");

    let e = with(
        "",
        Some(("length_m = 15.0", "length_m = 15.0\ncar_body = \"carbody\"")),
    )
    .unwrap_err();
    invalid_at(&e, "car_body");
}
