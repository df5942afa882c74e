//! `[bridge]` (with its sections and materials) to the FE model's
//! [`BridgeInput`]: defaults taken from the track-beam section, piers per
//! support, bearings per component; and the FE model's errors back in the
//! file's terms.

use super::spec::{BearingSpec, BridgeSpec};
use crate::alignment::Alignment;
use crate::case::{CaseError, CaseSpec, Validator, sections};
use crate::fe::{
    Bearings, Bracing, BridgeInput, CrossBeams, DiaphragmKind, Diaphragms, FeError, Piers,
    Restraint, SectionProperties, SupportKind,
};

/// Height of the running surface above the track-beam axis, m:
/// `bridge.running_surface_height_m`, else the top of the track-beam
/// section `sec`.
pub(super) fn running_surface_height_m(
    v: &Validator<'_>,
    b: &BridgeSpec,
    sec: &SectionProperties,
) -> Result<f64, CaseError> {
    b.running_surface_height_m
        .or(sec.top_above_axis_m)
        .ok_or_else(|| {
            v.error(
                "bridge.running_surface_height_m",
                "(missing)",
                format!(
                    "is required: section \"{}\" has no height_m",
                    b.track_beam_section
                ),
            )
        })
}

/// The bridge of `spec` as the FE model takes it. The defaults that need
/// the track-beam section (half-width, running surface, bearing offset)
/// are taken here, and fail here when the section cannot give them.
pub fn resolve(spec: &CaseSpec, v: &Validator<'_>) -> Result<BridgeInput, CaseError> {
    let Some(b) = &spec.bridge else {
        return Err(v.error(
            "rigid_track",
            "{…}",
            "the case runs on a rigid track: it has no bridge model (no modes, no static reference)",
        ));
    };
    let tb = &b.track_beam_section;
    let track_beam = sections::resolve(spec, v, "bridge.track_beam_section", tb)?;
    let sec = track_beam.shape.properties();
    let half_width = b
        .half_width_m
        .or(sec.width_m.map(|w| w / 2.0))
        .ok_or_else(|| {
            v.error(
                "bridge.half_width_m",
                "(missing)",
                format!("is required: section \"{tb}\" has no width_m"),
            )
        })?;
    let running = running_surface_height_m(v, b, &sec)?;
    let offset_below_axis_m = b
        .bearings
        .offset_below_axis_m
        .or(sec.bottom_below_axis_m)
        .unwrap_or(0.0);
    let beam_spacing_m = match (b.track_beams, b.beam_spacing_m) {
        (2, Some(s)) => {
            v.check(
                s > 2.0 * half_width,
                "bridge.beam_spacing_m",
                s,
                format!("must exceed the track-beam width {} m", 2.0 * half_width),
            )?;
            Some(s)
        }
        _ => None,
    };
    // Approach spans repeat the end spans outwards: supports, pier heights
    // and the span lists of cross-beams and diaphragms follow.
    let n_ap = b.approach_spans_per_end();
    let n_j = b.spans_m.len();
    let judged_kinds = b.support_kinds();
    let n_judged_piers = judged_kinds
        .iter()
        .filter(|k| **k == SupportKind::Pier)
        .count();
    let approach_kinds: Vec<SupportKind> = match &b.approach {
        Some(a) if n_ap > 0 => std::iter::once(a.outer_support)
            .chain(std::iter::repeat_n(SupportKind::Pier, n_ap - 1))
            .collect(),
        _ => Vec::new(),
    };
    let approach_piers = approach_kinds
        .iter()
        .filter(|k| **k == SupportKind::Pier)
        .count();
    let mut supports = approach_kinds.clone();
    supports.extend(&judged_kinds);
    supports.extend(approach_kinds.iter().rev());
    let mut spans_m = vec![b.spans_m[0]; n_ap];
    spans_m.extend(&b.spans_m);
    spans_m.extend(std::iter::repeat_n(b.spans_m[n_j - 1], n_ap));
    let remap = |list: &Option<Vec<usize>>| -> Option<Vec<usize>> {
        list.as_ref().map(|l| {
            let mut out: Vec<usize> = l.iter().map(|i| i + n_ap).collect();
            if l.contains(&0) {
                out.extend(0..n_ap);
            }
            if l.contains(&(n_j - 1)) {
                out.extend(n_ap + n_j..2 * n_ap + n_j);
            }
            out.sort_unstable();
            out.dedup();
            out
        })
    };
    let piers = match &b.piers {
        Some(p) => {
            // One height for all piers, or one per (judged) pier support;
            // approach piers take the height of the adjacent end pier.
            let judged: Vec<f64> = (0..n_judged_piers)
                .map(|i| {
                    p.heights_m
                        .get(i)
                        .or(p.heights_m.first())
                        .copied()
                        .unwrap_or(0.0)
                })
                .collect();
            let (first, last) = (
                judged.first().copied().unwrap_or(0.0),
                judged.last().copied().unwrap_or(0.0),
            );
            let mut heights_m = vec![first; approach_piers];
            heights_m.extend(&judged);
            heights_m.extend(std::iter::repeat_n(last, approach_piers));
            Some(Piers {
                heights_m,
                section: sections::resolve(spec, v, "bridge.piers.section", &p.section)?,
                cap_height_m: p.cap_height_m,
                cap_mass_kg: p.cap_mass_kg,
                cap_inertia_kg_m2: p.cap_inertia_kg_m2,
                base: p.base,
            })
        }
        None => None,
    };
    let cross_beams = b
        .cross_beams
        .iter()
        .enumerate()
        .map(|(i, c)| {
            Ok(CrossBeams {
                section: sections::resolve(
                    spec,
                    v,
                    &format!("bridge.cross_beams[{i}].section"),
                    &c.section,
                )?,
                span_fractions: c.span_fractions.clone(),
                z_offset_m: c.z_offset_m,
                spans: remap(&c.spans),
            })
        })
        .collect::<Result<_, CaseError>>()?;
    let diaphragms = b
        .diaphragms
        .iter()
        .enumerate()
        .map(|(i, d)| {
            let kind = match (&d.section, d.thickness_m) {
                (Some(sec), Some(t)) => DiaphragmKind::Segment {
                    section: sections::resolve(
                        spec,
                        v,
                        &format!("bridge.diaphragms[{i}].section"),
                        sec,
                    )?,
                    thickness_m: t,
                },
                _ => DiaphragmKind::Mass {
                    mass_kg: d.mass_kg.unwrap_or(0.0),
                    inertia_kg_m2: d.inertia_kg_m2.unwrap_or_default(),
                },
            };
            Ok(Diaphragms {
                span_fractions: d.span_fractions.clone(),
                kind,
                spans: remap(&d.spans),
            })
        })
        .collect::<Result<_, CaseError>>()?;
    let bracing = match &b.bracing {
        Some(br) => Some(Bracing {
            section: sections::resolve(spec, v, "bridge.bracing.section", &br.section)?,
            panels_per_span: br.panels_per_span,
            pattern: br.pattern,
            z_offset_m: br.z_offset_m,
            struts: br.struts,
        }),
        None => None,
    };
    Ok(BridgeInput {
        first_support_x_m: -(n_ap as f64) * b.spans_m[0],
        spans_m,
        continuity: b.continuity,
        track_beam,
        beam_spacing_m,
        element_length_m: b.element_length_m,
        shear_deformation: b.shear_deformation,
        mass_matrix: b.mass_matrix,
        rotary_inertia: b.rotary_inertia,
        running_surface_height_m: running,
        half_width_m: half_width,
        supports,
        bearings: bearings(&b.bearings, offset_below_axis_m),
        piers,
        cross_beams,
        diaphragms,
        bracing,
        expansion_joints: b.expansion_joints,
        alignment: match &b.curve {
            Some(c) => Some(curve_alignment(c, b.total_length_m(), v, "bridge.curve")?),
            None => None,
        },
    })
}

/// The centre-line alignment of a curve table (`[bridge.curve]`,
/// `[rigid_track.curve]`, at `path`; validated before) whose default arc
/// fills the judged length `judged_m`.
pub(crate) fn curve_alignment(
    c: &crate::case::bridge::spec::CurveSpec,
    judged_m: f64,
    v: &Validator<'_>,
    path: &str,
) -> Result<Alignment, CaseError> {
    let arc = c
        .arc_m
        .unwrap_or(judged_m - c.start_m - 2.0 * c.transition_m);
    Alignment::curve(
        c.start_m,
        c.transition_m,
        arc,
        c.radius_m,
        c.cant_deg.to_radians(),
    )
    .map_err(|e| v.error(path, "[…]", e.to_string()))
}

fn bearings(b: &BearingSpec, offset_below_axis_m: f64) -> Bearings {
    let of = |fixed: bool| -> [Restraint; 6] { b.components(fixed).map(|(r, _)| r) };
    Bearings {
        fixed: of(true),
        free: of(false),
        fixed_end: b.fixed_end,
        fixed_support: b.fixed_support,
        offset_below_axis_m,
    }
}

/// An error of [`crate::fe::BridgeModel::build`] on the input of `spec`,
/// worded against the key that causes it where there is one.
pub fn explain(e: FeError, spec: &CaseSpec, v: &Validator<'_>) -> crate::Error {
    match e {
        FeError::TooManyNodes { limit, .. } => v
            .error(
                "bridge.element_length_m",
                spec.bridge.as_ref().map_or(0.0, |b| b.element_length_m),
                format!("is too small: the mesh would exceed {limit} nodes"),
            )
            .into(),
        other => other.into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::Case;

    /// Three 22 m spans on four piers with cross-beams on the first span
    /// and diaphragms on the last.
    fn viaduct(extra: &str) -> String {
        format!(
            r#"{}
track_beams = 2
beam_spacing_m = 3.7
{extra}
[sections.pier]
kind = "rectangle"
material = "c60"
width_m = 1.7
height_m = 1.7

[bridge.piers]
heights_m = [7.0, 8.0, 9.0, 10.0]
section = "pier"
cap_height_m = 1.5

[[bridge.cross_beams]]
section = "pier"
span_fractions = [0.5]
spans = [0]

[[bridge.diaphragms]]
span_fractions = [0.5]
mass_kg = 300.0
spans = [2]
"#,
            crate::case::bridge::MINIMAL_BRIDGE_TOML.replace("[22.0]", "[22.0, 22.0, 22.0]")
        )
    }

    fn input(text: &str) -> BridgeInput {
        let c = Case::from_toml_str(text, "t.toml", ".").expect("valid case");
        resolve(c.spec(), &c.validator()).expect("resolves")
    }

    #[test]
    fn approach_spans_repeat_the_end_spans_outwards() {
        // Reference: the same viaduct written out span by span (two more
        // spans, their supports, pier heights and span lists by hand).
        let got = input(&viaduct(
            "[bridge.approach]\nspans_per_end = 1\nouter_support = \"pier\"\n",
        ));
        let mut want = input(
            &viaduct("supports = [\"pier\", \"pier\", \"pier\", \"pier\", \"pier\", \"pier\"]\n")
                .replace("[22.0, 22.0, 22.0]", "[22.0, 22.0, 22.0, 22.0, 22.0]")
                .replace("[7.0, 8.0, 9.0, 10.0]", "[7.0, 7.0, 8.0, 9.0, 10.0, 10.0]")
                .replace("spans = [0]", "spans = [0, 1]")
                .replace("spans = [2]", "spans = [3, 4]"),
        );
        want.first_support_x_m = -22.0;
        assert_eq!(got, want);
        // Two per end, outer ends on abutments: the intermediate approach
        // supports are piers of the end piers' height.
        let two = input(&viaduct("[bridge.approach]\nspans_per_end = 2\n"));
        use SupportKind::{Abutment as A, Pier as P};
        assert_eq!(two.supports, [A, P, P, P, P, P, P, A]);
        assert_eq!(
            two.piers.as_ref().unwrap().heights_m,
            [7.0, 7.0, 8.0, 9.0, 10.0, 10.0]
        );
        assert_eq!(two.first_support_x_m, -44.0);
        assert_eq!(two.cross_beams[0].spans, Some(vec![0, 1, 2]));
        assert_eq!(two.diaphragms[0].spans, Some(vec![4, 5, 6]));
        // None: the input of the judged spans alone.
        let none = input(&viaduct("[bridge.approach]\nspans_per_end = 0\n"));
        assert_eq!(none, input(&viaduct("")));
    }

    #[test]
    fn approach_spans_need_end_piers_and_simple_spans() {
        for (extra, needle) in [
            (
                "supports = [\"abutment\", \"pier\", \"pier\", \"pier\"]\n[bridge.approach]\nspans_per_end = 1\n",
                "both end supports must be \"pier\"",
            ),
            (
                "continuity = \"continuous\"\n[bridge.approach]\nspans_per_end = 1\n",
                "simply-supported",
            ),
            ("[bridge.approach]\nspans_per_end = 11\n", "from 0 to 10"),
        ] {
            let text = viaduct(extra).replace("[7.0, 8.0, 9.0, 10.0]", "[7.0]");
            let e = Case::from_toml_str(&text, "t.toml", ".").unwrap_err();
            let s = e.to_string();
            assert!(
                s.contains("bridge.approach.spans_per_end") && s.contains(needle),
                "{s}"
            );
        }
    }

    #[test]
    fn a_cross_beam_axis_must_meet_the_track_beams_inner_faces() {
        // The 1.5 m box: faces from 0.75 m below the axis (soffit) to 0.75 m
        // above (running surface, its top); the bounds themselves are
        // allowed, a millimetre beyond is an error naming key and value.
        let with = |z: &str| {
            viaduct("").replace("spans = [0]\n", &format!("spans = [0]\nz_offset_m = {z}\n"))
        };
        for z in ["-0.75", "0.75", "-0.675"] {
            let b = input(&with(z));
            assert_eq!(b.cross_beams[0].z_offset_m, z.parse::<f64>().unwrap());
        }
        for z in ["-0.751", "0.751", "-10.0", "1e6"] {
            let e = Case::from_toml_str(&with(z), "t.toml", ".").unwrap_err();
            let s = e.to_string();
            assert!(
                s.contains("t.toml")
                    && s.contains("bridge.cross_beams[0].z_offset_m")
                    && s.contains(&z.parse::<f64>().unwrap().to_string())
                    && s.contains("from -0.75 (the soffit) to 0.75"),
                "{z}: {s}"
            );
        }
        // An explicit running-surface height moves the top bound.
        let b = input(&with("1.0").replace(
            "track_beams = 2",
            "track_beams = 2\nrunning_surface_height_m = 1.0",
        ));
        assert_eq!(b.cross_beams[0].z_offset_m, 1.0);
    }

    #[test]
    fn bad_curves_are_errors_naming_the_key() {
        for (extra, key, needle) in [
            ("radius_m = 0.0", "bridge.curve.radius_m", "at least 10"),
            ("radius_m = -5.0", "bridge.curve.radius_m", "at least 10"),
            (
                "radius_m = 300.0\ncant_deg = 20.0",
                "bridge.curve.cant_deg",
                "from -15 to 15",
            ),
            (
                "radius_m = 300.0\ntransition_m = 40.0",
                "bridge.curve.transition_m",
                "leave an arc",
            ),
            (
                "radius_m = 300.0\narc_m = -1.0",
                "bridge.curve.arc_m",
                "greater than 0",
            ),
            (
                "radius_m = 300.0\nstart_m = 66.0\narc_m = 50.0",
                "bridge.curve.start_m",
                "must begin on the judged track",
            ),
            ("radius = 300.0", "radius", "did you mean `radius_m`"),
        ] {
            let text = viaduct(&format!("[bridge.curve]\n{extra}\n"));
            let e = Case::from_toml_str(&text, "t.toml", ".").unwrap_err();
            let s = e.to_string();
            assert!(s.contains(key) && s.contains(needle), "{extra}: {s}");
        }
    }

    #[test]
    fn a_curved_viaduct_puts_each_beam_on_its_own_radius() {
        // A left arc of R = 200 m from x = 0 over the 66 m viaduct, centre
        // (0, R): beam 0 (left) on R − s/2, beam 1 on R + s/2, the piers on
        // R; each beam's track coordinate ends at its own arc length.
        let r = 200.0;
        let b = input(&viaduct(&format!(
            "[bridge.curve]\nradius_m = {r}\ncant_deg = 3.0\n"
        )));
        let m = crate::fe::BridgeModel::build(&b).unwrap();
        let d = |n: usize| {
            let v = m.model.nodes[n];
            (v.x * v.x + (v.y - r).powi(2)).sqrt()
        };
        for (g, radius) in m.track_beams.iter().zip([r - 1.85, r + 1.85]) {
            for sp in &g.spans {
                for &n in &sp.nodes {
                    assert!((d(n) - radius).abs() < 1e-9, "{} vs {radius}", d(n));
                }
                assert_eq!(sp.frames.len(), sp.nodes.len());
            }
            let last = g.spans.last().unwrap();
            let end = last.stations_m[last.stations_m.len() - 1];
            assert!((end - 66.0 * radius / r).abs() < 1e-9, "{end}");
        }
        for p in &m.piers {
            assert!((d(p.top_node) - r).abs() < 1e-9);
        }
        // The canted frame of a node: up leans towards the centre by 3°.
        let f = m.track_beams[0].spans[1].frames[0];
        assert!((f[2][2] - 3.0f64.to_radians().cos()).abs() < 1e-12);
    }
}
