//! Checks of a vehicle that serde cannot express: positive masses and
//! stiffnesses, existing bodies, unique names after expansion, mirror
//! copies that do not coincide.

use super::select::Collection;
use super::spec::{BodySpec, ConnectionSpec, VehicleSpec};
use crate::case::bounds::{MAX_VEHICLE_COORDINATE_M, MAX_VEHICLE_LENGTH_M};
use crate::case::deser::join_path;
use crate::case::suggest::closest;
use crate::case::{CaseError, Validator};
use std::collections::BTreeSet;

impl VehicleSpec {
    /// Semantic checks below `path` (empty for a standalone vehicle file).
    pub fn validate(&self, v: &Validator<'_>, path: &str) -> Result<(), CaseError> {
        let at = |k: &str| join_path(path, k);
        v.check(
            !self.name.trim().is_empty(),
            &at("name"),
            "\"\"",
            "must name the vehicle",
        )?;
        v.positive_at_most(
            &at("length_m"),
            self.length_m,
            MAX_VEHICLE_LENGTH_M,
            "a length in metres",
        )?;
        v.non_negative(
            &at("passengers.standard_kg"),
            self.passengers.standard_kg,
            "a mass in kg",
        )?;
        v.non_negative(
            &at("passengers.overload_kg"),
            self.passengers.overload_kg,
            "a mass in kg",
        )?;
        v.check(
            !self.bodies.is_empty(),
            &at("bodies"),
            "{}",
            "must define at least one body ([bodies.<name>])",
        )?;
        let mut total_dofs = 0;
        for (name, b) in &self.bodies {
            let p = at(&format!("bodies.{name}"));
            b.validate(v, &p)?;
            total_dofs += b.dofs.len();
        }
        v.check(
            total_dofs > 0,
            &at("bodies"),
            "no DOFs",
            "at least one body must list DOFs in `dofs`",
        )?;
        self.check_body(v, &at("car_body"), &self.car_body)?;
        for (i, c) in self.connections.iter().enumerate() {
            self.validate_connection(v, &at(&format!("connections[{i}]")), c)?;
        }
        for (i, t) in self.tyres.iter().enumerate() {
            self.check_body(v, &at(&format!("tyres[{i}].body")), &t.body)?;
            finite3(v, &at(&format!("tyres[{i}].contact_m")), t.contact_m)?;
            for (j, dx) in t.x_offsets_m.iter().enumerate() {
                v.magnitude_at_most(
                    &at(&format!("tyres[{i}].x_offsets_m[{j}]")),
                    *dx,
                    MAX_VEHICLE_COORDINATE_M,
                    "an offset in metres",
                )?;
            }
            check_not_a_group(
                v,
                &at(&format!("tyres[{i}].name")),
                Collection::Tyres,
                &t.name,
            )?;
        }
        for (i, c) in self.connections.iter().enumerate() {
            let name = match c {
                ConnectionSpec::AirSpring(b) | ConnectionSpec::TractionLink(b) => &b.name,
                ConnectionSpec::Damper(a) => &a.name,
            };
            let p = at(&format!("connections[{i}].name"));
            check_not_a_group(v, &p, Collection::Connections, name)?;
        }
        let tyres = self.expanded_tyres_at(v, path)?;
        let mut seen = BTreeSet::new();
        for (t, source) in &tyres {
            v.check(
                seen.insert(t.name.clone()),
                &format!("{source}.name"),
                format!("\"{}\"", t.name),
                "tyre names must be unique (after the `_1`, `_left`, … suffixes of copies)",
            )?;
        }
        let mut seen = BTreeSet::new();
        for (i, c) in self.expanded_connections().iter().enumerate() {
            v.check(
                seen.insert(c.name.clone()),
                &at(&format!("connections[{i}].name")),
                format!("\"{}\"", c.name),
                "connection names must be unique (after the `_left`/`_right` suffixes)",
            )?;
        }
        Ok(())
    }

    fn check_body(&self, v: &Validator<'_>, path: &str, name: &str) -> Result<(), CaseError> {
        if self.bodies.contains_key(name) {
            return Ok(());
        }
        let allowed = one_of(
            "must name a body defined under [bodies]:",
            name,
            self.bodies.keys().map(String::as_str),
        );
        Err(v.error(path, format!("\"{name}\""), allowed))
    }

    fn validate_connection(
        &self,
        v: &Validator<'_>,
        p: &str,
        c: &ConnectionSpec,
    ) -> Result<(), CaseError> {
        let bodies = match c {
            ConnectionSpec::AirSpring(b) | ConnectionSpec::TractionLink(b) => &b.bodies,
            ConnectionSpec::Damper(a) => &a.bodies,
        };
        for (j, b) in bodies.iter().enumerate() {
            self.check_body(v, &format!("{p}.bodies[{j}]"), b)?;
        }
        v.check(
            bodies[0] != bodies[1],
            &format!("{p}.bodies"),
            format!("[\"{}\", \"{}\"]", bodies[0], bodies[1]),
            "must name two different bodies",
        )?;
        match c {
            ConnectionSpec::AirSpring(b) | ConnectionSpec::TractionLink(b) => {
                finite3(v, &format!("{p}.point_m"), b.point_m)?;
                check_mirror(v, p, b.mirror_y, b.point_m[1], "point_m")?;
                let k = b.stiffness_n_per_m.to_array();
                let d = b.damping_n_s_per_m.to_array();
                for (axis, (kk, dd)) in ["x", "y", "z"].iter().zip(k.iter().zip(d.iter())) {
                    v.non_negative(
                        &format!("{p}.stiffness_n_per_m.{axis}"),
                        *kk,
                        "a stiffness in N/m",
                    )?;
                    v.non_negative(
                        &format!("{p}.damping_n_s_per_m.{axis}"),
                        *dd,
                        "a damping coefficient in N·s/m",
                    )?;
                }
                v.check(
                    k.iter().chain(d.iter()).any(|x| *x > 0.0),
                    &format!("{p}.stiffness_n_per_m"),
                    "0",
                    "the element needs a stiffness or a damping greater than 0 along some axis",
                )?;
            }
            ConnectionSpec::Damper(a) => {
                finite3(v, &format!("{p}.point_a_m"), a.point_a_m)?;
                finite3(v, &format!("{p}.point_b_m"), a.point_b_m)?;
                v.check(
                    dist(a.point_a_m, a.point_b_m) > 1e-6,
                    &format!("{p}.point_b_m"),
                    format!("{:?}", a.point_b_m),
                    "must differ from point_a_m: the element acts along the line between them",
                )?;
                check_mirror(
                    v,
                    p,
                    a.mirror_y,
                    a.point_a_m[1].abs().max(a.point_b_m[1].abs()),
                    "point_a_m",
                )?;
                v.non_negative(
                    &format!("{p}.stiffness_n_per_m"),
                    a.stiffness_n_per_m,
                    "a stiffness in N/m",
                )?;
                v.non_negative(
                    &format!("{p}.damping_n_s_per_m"),
                    a.damping_n_s_per_m,
                    "a damping coefficient in N·s/m",
                )?;
                v.check(
                    a.stiffness_n_per_m > 0.0 || a.damping_n_s_per_m > 0.0,
                    &format!("{p}.damping_n_s_per_m"),
                    "0",
                    "the element needs a stiffness or a damping greater than 0",
                )?;
            }
        }
        Ok(())
    }
}

impl BodySpec {
    fn validate(&self, v: &Validator<'_>, p: &str) -> Result<(), CaseError> {
        v.positive(&format!("{p}.mass_kg"), self.mass_kg, "a mass in kg")?;
        for (k, x) in [
            ("roll", self.inertia_kg_m2.roll),
            ("pitch", self.inertia_kg_m2.pitch),
            ("yaw", self.inertia_kg_m2.yaw),
        ] {
            v.positive(
                &format!("{p}.inertia_kg_m2.{k}"),
                x,
                "a moment of inertia in kg·m²",
            )?;
        }
        finite3(v, &format!("{p}.cg_m"), self.cg_m)?;
        let mut seen = BTreeSet::new();
        for (i, d) in self.dofs.iter().enumerate() {
            v.check(
                seen.insert(*d),
                &format!("{p}.dofs[{i}]"),
                format!("\"{}\"", d.name()),
                "each DOF may be listed once",
            )?;
        }
        Ok(())
    }
}

pub(super) fn check_mirror(
    v: &Validator<'_>,
    p: &str,
    mirror: bool,
    y: f64,
    key: &str,
) -> Result<(), CaseError> {
    v.check(
        !mirror || y != 0.0,
        &format!("{p}.mirror_y"),
        "true",
        format!("a mirrored copy of a point at y = 0 ({key}) would coincide with it"),
    )
}

/// `"<lead> "a", "b" (did you mean "a"?)"`.
pub(super) fn one_of<'a>(
    lead: &str,
    given: &str,
    names: impl Iterator<Item = &'a str> + Clone,
) -> String {
    let list: Vec<String> = names.clone().map(|n| format!("\"{n}\"")).collect();
    let mut out = format!("{lead} {}", list.join(", "));
    if let Some(c) = closest(given, names) {
        out.push_str(&format!(" (did you mean \"{c}\"?)"));
    }
    out
}

pub(super) fn finite3(v: &Validator<'_>, p: &str, x: [f64; 3]) -> Result<(), CaseError> {
    v.check(
        x.iter()
            .all(|c| c.is_finite() && c.abs() <= MAX_VEHICLE_COORDINATE_M),
        p,
        format!("{x:?}"),
        format!(
            "must be three finite coordinates in metres, each from -{m} to {m}",
            m = MAX_VEHICLE_COORDINATE_M
        ),
    )
}

pub(super) fn close3(a: [f64; 3], b: [f64; 3]) -> bool {
    dist(a, b) <= 1e-9
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// A name that is also a group name (`guide`, `air_spring`, `all`) would
/// make `vehicle.tyres.<name>` ambiguous in key paths.
fn check_not_a_group(
    v: &Validator<'_>,
    path: &str,
    c: Collection,
    name: &Option<String>,
) -> Result<(), CaseError> {
    match name {
        Some(n) if c.is_group(n) => Err(v.error(
            path,
            format!("\"{n}\""),
            format!(
                "is the name of a group in key paths (`vehicle.{}.{n}` selects every such entry): choose another name",
                c.key()
            ),
        )),
        _ => Ok(()),
    }
}
