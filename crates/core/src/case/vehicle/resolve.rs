//! A vehicle spec to the vehicle model's [`VehicleInput`]: the mirror and
//! repeat helpers written out, tyre normals and track paths resolved.

use super::spec::{ConnectionSpec, VehicleSpec};
use super::validate::{check_mirror, close3, finite3, one_of};
use crate::case::deser::join_path;
use crate::case::{CaseError, Validator};
use crate::irregularity::TrackPath;
use crate::vehicle::{
    BodyInput, ConnectionForm, ConnectionInput, ConnectionKind, Passengers, TyreInput, TyreKind,
    VehicleInput,
};

impl VehicleSpec {
    /// The car as the vehicle model takes it. Fails like
    /// [`VehicleSpec::expanded_tyres`] on a tyre that does not resolve.
    pub fn input(&self) -> Result<VehicleInput, CaseError> {
        Ok(VehicleInput {
            name: self.name.clone(),
            length_m: self.length_m,
            car_body: self.car_body.clone(),
            passengers: Passengers {
                standard_kg: self.passengers.standard_kg,
                overload_kg: self.passengers.overload_kg,
            },
            bodies: self
                .bodies
                .iter()
                .map(|(name, b)| BodyInput {
                    name: name.clone(),
                    mass_kg: b.mass_kg,
                    inertia_kg_m2: [
                        b.inertia_kg_m2.roll,
                        b.inertia_kg_m2.pitch,
                        b.inertia_kg_m2.yaw,
                    ],
                    cg_m: b.cg_m,
                    dofs: b.dofs.clone(),
                })
                .collect(),
            connections: self.expanded_connections(),
            tyres: self.expanded_tyres()?,
        })
    }

    /// The connections with mirrored copies expanded (in file order, each
    /// mirrored pair left then right).
    pub fn expanded_connections(&self) -> Vec<ConnectionInput> {
        let mut out = Vec::new();
        for (i, c) in self.connections.iter().enumerate() {
            let kind = match c {
                ConnectionSpec::AirSpring(_) => ConnectionKind::AirSpring,
                ConnectionSpec::TractionLink(_) => ConnectionKind::TractionLink,
                ConnectionSpec::Damper(_) => ConnectionKind::Damper,
            };
            let (name, bodies, mirror) = match c {
                ConnectionSpec::AirSpring(b) | ConnectionSpec::TractionLink(b) => {
                    (&b.name, &b.bodies, b.mirror_y)
                }
                ConnectionSpec::Damper(a) => (&a.name, &a.bodies, a.mirror_y),
            };
            let base = name
                .clone()
                .unwrap_or_else(|| format!("{}_{i}", kind.name()));
            let form = match c {
                ConnectionSpec::AirSpring(b) | ConnectionSpec::TractionLink(b) => {
                    ConnectionForm::Bushing {
                        point_m: b.point_m,
                        stiffness: b.stiffness_n_per_m.to_array(),
                        damping: b.damping_n_s_per_m.to_array(),
                    }
                }
                ConnectionSpec::Damper(a) => ConnectionForm::Axial {
                    point_a_m: a.point_a_m,
                    point_b_m: a.point_b_m,
                    stiffness: a.stiffness_n_per_m,
                    damping: a.damping_n_s_per_m,
                },
            };
            let y_of = |f: &ConnectionForm| match f {
                ConnectionForm::Bushing { point_m, .. } => point_m[1],
                ConnectionForm::Axial {
                    point_a_m,
                    point_b_m,
                    ..
                } => point_a_m[1] + point_b_m[1],
            };
            if mirror {
                let m = match form {
                    ConnectionForm::Bushing {
                        point_m,
                        stiffness,
                        damping,
                    } => ConnectionForm::Bushing {
                        point_m: mirrored(point_m),
                        stiffness,
                        damping,
                    },
                    ConnectionForm::Axial {
                        point_a_m,
                        point_b_m,
                        stiffness,
                        damping,
                    } => ConnectionForm::Axial {
                        point_a_m: mirrored(point_a_m),
                        point_b_m: mirrored(point_b_m),
                        stiffness,
                        damping,
                    },
                };
                for f in [form, m] {
                    out.push(ConnectionInput {
                        name: format!("{base}{}", side_suffix(y_of(&f))),
                        kind,
                        bodies: bodies.clone(),
                        form: f,
                    });
                }
            } else {
                out.push(ConnectionInput {
                    name: base,
                    kind,
                    bodies: bodies.clone(),
                    form,
                });
            }
        }
        out
    }

    /// The tyres with the repeat and mirror helpers expanded, normals and
    /// paths resolved. Fails like [`VehicleSpec::validate`] on a bad entry
    /// (reported against a standalone file label `<vehicle>`; use
    /// `validate` first to get the right file and path).
    pub fn expanded_tyres(&self) -> Result<Vec<TyreInput>, CaseError> {
        let tyres = self.expanded_tyres_at(&Validator::new("<vehicle>"), "")?;
        Ok(tyres.into_iter().map(|(t, _)| t).collect())
    }

    /// The expanded tyres, each with the key path of the entry it came
    /// from (for errors).
    pub(super) fn expanded_tyres_at(
        &self,
        v: &Validator<'_>,
        path: &str,
    ) -> Result<Vec<(TyreInput, String)>, CaseError> {
        let mut out = Vec::new();
        for (i, t) in self.tyres.iter().enumerate() {
            let p = join_path(path, &format!("tyres[{i}]"));
            v.positive(
                &format!("{p}.stiffness_n_per_m"),
                t.stiffness_n_per_m,
                "a tyre stiffness in N/m",
            )?;
            v.non_negative(
                &format!("{p}.damping_n_s_per_m"),
                t.damping_n_s_per_m,
                "a damping coefficient in N·s/m",
            )?;
            v.non_negative(&format!("{p}.preload_n"), t.preload_n, "a force in N")?;
            finite3(v, &format!("{p}.contact_m"), t.contact_m)?;
            v.check(
                !t.x_offsets_m.is_empty(),
                &format!("{p}.x_offsets_m"),
                "[]",
                "must list at least one offset (default [0.0])",
            )?;
            for (j, dx) in t.x_offsets_m.iter().enumerate() {
                v.finite(&format!("{p}.x_offsets_m[{j}]"), *dx)?;
            }
            check_mirror(v, &p, t.mirror_y, t.contact_m[1], "contact_m")?;
            let explicit_path = match &t.path {
                None => None,
                Some(s) => Some(TrackPath::from_name(s).ok_or_else(|| {
                    let allowed =
                        one_of("must be one of", s, TrackPath::ALL.iter().map(|p| p.name()));
                    v.error(&format!("{p}.path"), format!("\"{s}\""), allowed)
                })?),
            };
            let base = t
                .name
                .clone()
                .unwrap_or_else(|| format!("{}_{i}", t.kind.name()));
            let sides: &[bool] = if t.mirror_y { &[false, true] } else { &[false] };
            for (j, dx) in t.x_offsets_m.iter().enumerate() {
                for &mirror in sides {
                    let mut c = t.contact_m;
                    c[0] += dx;
                    let mut normal = t.normal;
                    let mut path_ = explicit_path;
                    if mirror {
                        c = mirrored(c);
                        normal = normal.map(mirrored);
                        path_ = path_.map(mirror_path);
                    }
                    let normal = resolve_normal(v, &p, t.kind, normal, c)?;
                    let track = match path_ {
                        Some(tp) => tp,
                        None => default_path(v, &p, t.kind, c, normal)?,
                    };
                    check_path(v, &p, t.kind, track, normal)?;
                    let mut name = base.clone();
                    if t.x_offsets_m.len() > 1 {
                        name.push_str(&format!("_{}", j + 1));
                    }
                    if t.mirror_y {
                        name.push_str(side_suffix(c[1]));
                    }
                    let tyre = TyreInput {
                        name,
                        kind: t.kind,
                        body: t.body.clone(),
                        contact_m: c,
                        normal,
                        path: track,
                        stiffness_n_per_m: t.stiffness_n_per_m,
                        damping_n_s_per_m: t.damping_n_s_per_m,
                        preload_n: t.preload_n,
                    };
                    out.push((tyre, p.clone()));
                }
            }
        }
        Ok(out)
    }
}

fn mirrored(p: [f64; 3]) -> [f64; 3] {
    [p[0], -p[1], p[2]]
}

/// Suffix of a mirrored copy by the side it lies on.
fn side_suffix(y: f64) -> &'static str {
    if y >= 0.0 { "_left" } else { "_right" }
}

fn mirror_path(p: TrackPath) -> TrackPath {
    match p {
        TrackPath::RunningLeft => TrackPath::RunningRight,
        TrackPath::RunningRight => TrackPath::RunningLeft,
        TrackPath::GuideLeft => TrackPath::GuideRight,
        TrackPath::GuideRight => TrackPath::GuideLeft,
        TrackPath::StabilizingLeft => TrackPath::StabilizingRight,
        TrackPath::StabilizingRight => TrackPath::StabilizingLeft,
    }
}

fn resolve_normal(
    v: &Validator<'_>,
    p: &str,
    kind: TyreKind,
    given: Option<[f64; 3]>,
    contact: [f64; 3],
) -> Result<[f64; 3], CaseError> {
    let n = match (given, kind) {
        (Some(n), _) => n,
        (None, TyreKind::Running) => [0.0, 0.0, 1.0],
        (None, _) => {
            v.check(
                contact[1] != 0.0,
                &format!("{p}.contact_m"),
                format!("{contact:?}"),
                "a guide or stabilizing tyre touches a side face: its contact y must not be 0 \
                 (or give `normal`)",
            )?;
            [0.0, contact[1].signum(), 0.0]
        }
    };
    let allowed = match kind {
        TyreKind::Running => "must be [0, 0, 1] for a running tyre (it presses on the top surface)",
        _ => {
            "must be [0, 1, 0] (left side face) or [0, -1, 0] (right side face) for a guide or \
             stabilizing tyre"
        }
    };
    let ok = match kind {
        TyreKind::Running => close3(n, [0.0, 0.0, 1.0]),
        _ => close3(n, [0.0, 1.0, 0.0]) || close3(n, [0.0, -1.0, 0.0]),
    };
    v.check(ok, &format!("{p}.normal"), format!("{n:?}"), allowed)?;
    if kind != TyreKind::Running {
        v.check(
            contact[1] * n[1] > 0.0,
            &format!("{p}.normal"),
            format!("{n:?}"),
            format!(
                "must point away from the beam: a contact at y = {} m has its normal along {}y",
                contact[1],
                if contact[1] >= 0.0 { "+" } else { "-" }
            ),
        )?;
    }
    Ok(n)
}

fn default_path(
    v: &Validator<'_>,
    p: &str,
    kind: TyreKind,
    contact: [f64; 3],
    normal: [f64; 3],
) -> Result<TrackPath, CaseError> {
    Ok(match kind {
        TyreKind::Running => {
            v.check(
                contact[1] != 0.0,
                &format!("{p}.path"),
                "(none)",
                "a running tyre on the centre line (contact y = 0) needs an explicit `path` \
                 (\"running_left\" or \"running_right\")",
            )?;
            if contact[1] > 0.0 {
                TrackPath::RunningLeft
            } else {
                TrackPath::RunningRight
            }
        }
        TyreKind::Guide if normal[1] > 0.0 => TrackPath::GuideLeft,
        TyreKind::Guide => TrackPath::GuideRight,
        TyreKind::Stabilizing if normal[1] > 0.0 => TrackPath::StabilizingLeft,
        TyreKind::Stabilizing => TrackPath::StabilizingRight,
    })
}

fn check_path(
    v: &Validator<'_>,
    p: &str,
    kind: TyreKind,
    path: TrackPath,
    normal: [f64; 3],
) -> Result<(), CaseError> {
    let expected: &[TrackPath] = match (kind, normal[1] > 0.0) {
        (TyreKind::Running, _) => &[TrackPath::RunningLeft, TrackPath::RunningRight],
        (TyreKind::Guide, true) => &[TrackPath::GuideLeft],
        (TyreKind::Guide, false) => &[TrackPath::GuideRight],
        (TyreKind::Stabilizing, true) => &[TrackPath::StabilizingLeft],
        (TyreKind::Stabilizing, false) => &[TrackPath::StabilizingRight],
    };
    v.check(
        expected.contains(&path),
        &format!("{p}.path"),
        format!("\"{path}\""),
        format!(
            "a {} tyre with normal {normal:?} runs on {}",
            kind.name(),
            expected
                .iter()
                .map(|t| format!("\"{t}\""))
                .collect::<Vec<_>>()
                .join(" or ")
        ),
    )
}
