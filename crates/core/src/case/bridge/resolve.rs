//! `[bridge]` (with its sections and materials) to the FE model's
//! [`BridgeInput`]: defaults taken from the track-beam section, piers per
//! support, bearings per component; and the FE model's errors back in the
//! file's terms.

use super::spec::BearingSpec;
use crate::case::{CaseError, CaseSpec, Validator, sections};
use crate::fe::{
    Bearings, Bracing, BridgeInput, CrossBeams, Diaphragms, FeError, Piers, Restraint, SupportKind,
};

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
    let running = b
        .running_surface_height_m
        .or(sec.top_above_axis_m)
        .ok_or_else(|| {
            v.error(
                "bridge.running_surface_height_m",
                "(missing)",
                format!("is required: section \"{tb}\" has no height_m"),
            )
        })?;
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
    let supports = b.support_kinds();
    let n_piers = supports.iter().filter(|k| **k == SupportKind::Pier).count();
    let piers = match &b.piers {
        Some(p) => Some(Piers {
            // One height for all piers, or one per pier support.
            heights_m: (0..n_piers)
                .map(|i| {
                    p.heights_m
                        .get(i)
                        .or(p.heights_m.first())
                        .copied()
                        .unwrap_or(0.0)
                })
                .collect(),
            section: sections::resolve(spec, v, "bridge.piers.section", &p.section)?,
            cap_height_m: p.cap_height_m,
            cap_mass_kg: p.cap_mass_kg,
            cap_inertia_kg_m2: p.cap_inertia_kg_m2,
            base: p.base,
        }),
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
                spans: c.spans.clone(),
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
        spans_m: b.spans_m.clone(),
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
        diaphragms: b
            .diaphragms
            .iter()
            .map(|d| Diaphragms {
                span_fractions: d.span_fractions.clone(),
                mass_kg: d.mass_kg,
                inertia_kg_m2: d.inertia_kg_m2,
                spans: d.spans.clone(),
            })
            .collect(),
        bracing,
        expansion_joints: b.expansion_joints,
    })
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
