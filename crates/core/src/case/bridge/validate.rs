//! Checks of `[bridge]` that serde cannot express: ranges, list lengths,
//! references, a rough node count before meshing.

use crate::case::bounds::{
    MAX_CANT_DEG, MAX_PIER_HEIGHT_M, MAX_SPAN_M, MAX_STRUCTURE_M, MAX_TRACK_LENGTH_M,
    MIN_CURVE_RADIUS_M,
};
use crate::case::bridge::spec::{BridgeSpec, CurveSpec};
use crate::case::{CaseError, CaseSpec, Validator, sections};
use crate::fe::{Continuity, MAX_NODES, Restraint, SupportKind};

fn validate_restraint(
    v: &Validator<'_>,
    path: &str,
    r: Restraint,
    unit: &str,
) -> Result<(), CaseError> {
    match r {
        Restraint::Spring(k) => v.positive(
            path,
            k,
            &format!("a stiffness in {unit} (or \"rigid\" or \"free\")"),
        ),
        _ => Ok(()),
    }
}

/// Checks `[bridge]` (its section references against `[sections]`).
pub fn validate(spec: &CaseSpec, v: &Validator<'_>) -> Result<(), CaseError> {
    let Some(b) = &spec.bridge else {
        return Ok(());
    };
    let len = "a length in metres";
    v.check(
        !b.spans_m.is_empty(),
        "bridge.spans_m",
        "[]",
        "must list at least one span length in metres",
    )?;
    for (i, l) in b.spans_m.iter().enumerate() {
        v.positive_at_most(&format!("bridge.spans_m[{i}]"), *l, MAX_SPAN_M, len)?;
    }
    let total: f64 = b.spans_m.iter().sum();
    v.check(
        total <= MAX_TRACK_LENGTH_M,
        "bridge.spans_m",
        format!("{} spans of {total} m in all", b.spans_m.len()),
        format!("must be spans of at most {MAX_TRACK_LENGTH_M} m together"),
    )?;
    sections::check_ref(spec, v, "bridge.track_beam_section", &b.track_beam_section)?;
    v.check(
        b.track_beams == 1 || b.track_beams == 2,
        "bridge.track_beams",
        b.track_beams,
        "must be 1 or 2",
    )?;
    match (b.track_beams, b.beam_spacing_m) {
        (2, None) => {
            return Err(v.error(
                "bridge.beam_spacing_m",
                "(missing)",
                "is required with track_beams = 2 (centre distance in metres)",
            ));
        }
        (_, Some(s)) => v.positive_at_most("bridge.beam_spacing_m", s, MAX_STRUCTURE_M, len)?,
        _ => {}
    }
    v.positive_at_most(
        "bridge.element_length_m",
        b.element_length_m,
        MAX_STRUCTURE_M,
        len,
    )?;
    for (key, x) in [
        (
            "bridge.running_surface_height_m",
            b.running_surface_height_m,
        ),
        ("bridge.half_width_m", b.half_width_m),
    ] {
        if let Some(x) = x {
            v.positive_at_most(key, x, MAX_STRUCTURE_M, len)?;
        }
    }
    if let (Some(s), Some(hw)) = (b.beam_spacing_m, b.half_width_m) {
        v.check(
            s > 2.0 * hw,
            "bridge.beam_spacing_m",
            s,
            format!("must exceed the track-beam width {} m", 2.0 * hw),
        )?;
    }
    let n_supports = b.spans_m.len() + 1;
    if let Some(s) = &b.supports {
        v.check(
            s.len() == n_supports,
            "bridge.supports",
            format!("a list of {}", s.len()),
            format!(
                "must list one support kind per span end ({n_supports} for {} spans)",
                b.spans_m.len()
            ),
        )?;
    }
    let kinds = b.support_kinds();
    let n_piers = kinds.iter().filter(|k| **k == SupportKind::Pier).count();
    match &b.piers {
        Some(p) => {
            v.check(
                p.heights_m.len() == 1 || p.heights_m.len() == n_piers,
                "bridge.piers.heights_m",
                format!("a list of {}", p.heights_m.len()),
                format!("must give one height for all piers or one per pier support ({n_piers})"),
            )?;
            for (i, h) in p.heights_m.iter().enumerate() {
                v.positive_at_most(
                    &format!("bridge.piers.heights_m[{i}]"),
                    *h,
                    MAX_PIER_HEIGHT_M,
                    len,
                )?;
            }
            sections::check_ref(spec, v, "bridge.piers.section", &p.section)?;
            v.non_negative("bridge.piers.cap_height_m", p.cap_height_m, len)?;
            v.non_negative("bridge.piers.cap_mass_kg", p.cap_mass_kg, "a mass in kg")?;
            for (i, j) in p.cap_inertia_kg_m2.iter().enumerate() {
                v.non_negative(
                    &format!("bridge.piers.cap_inertia_kg_m2[{i}]"),
                    *j,
                    "a mass moment of inertia in kg·m²",
                )?;
            }
        }
        None => v.check(
            n_piers == 0,
            "bridge.supports",
            "\"pier\"",
            "a pier support needs a [bridge.piers] table",
        )?,
    }
    let bb = &b.bearings;
    for (r, key) in bb
        .components(true)
        .into_iter()
        .chain([bb.components(false)[0]])
    {
        let unit = if key.contains("_n_m_per_rad") {
            "N·m/rad"
        } else {
            "N/m"
        };
        validate_restraint(v, &format!("bridge.bearings.{key}"), r, unit)?;
    }
    if let Some(o) = bb.offset_below_axis_m {
        v.non_negative("bridge.bearings.offset_below_axis_m", o, len)?;
    }
    if b.continuity == Continuity::Continuous {
        v.check(
            bb.fixed_support < n_supports,
            "bridge.bearings.fixed_support",
            bb.fixed_support,
            format!("must be a support index from 0 to {}", n_supports - 1),
        )?;
    }
    for (i, c) in b.cross_beams.iter().enumerate() {
        let p = format!("bridge.cross_beams[{i}]");
        v.check(
            b.track_beams == 2,
            &p,
            "a cross-beam",
            "cross-beams need track_beams = 2",
        )?;
        sections::check_ref(spec, v, &format!("{p}.section"), &c.section)?;
        span_fractions(v, &format!("{p}.span_fractions"), &c.span_fractions)?;
        v.finite(&format!("{p}.z_offset_m"), c.z_offset_m)?;
        // The rigid arms frame the cross-beam into the track beams' inner
        // faces (fe::bridge): its axis must meet them, between the soffit
        // and the running surface; outside, the "rigid arm" would be a
        // stiff lever through air that no connection has.
        // (to the micrometre: a box's centroid carries round-off)
        let (top, bottom) = inner_face_extent_m(spec, v, b)?;
        let (top, bottom) = ((top * 1e6).round() / 1e6, (bottom * 1e6).round() / 1e6);
        v.check(
            c.z_offset_m >= -bottom && c.z_offset_m <= top,
            &format!("{p}.z_offset_m"),
            c.z_offset_m,
            format!(
                "must put the cross-beam axis on the track beams' inner faces: a height in metres from -{bottom} (the soffit) to {top} (the running surface) above the beam axis"
            ),
        )?;
        span_list(
            v,
            &format!("{p}.spans"),
            c.spans.as_deref(),
            b.spans_m.len(),
        )?;
    }
    for (i, d) in b.diaphragms.iter().enumerate() {
        let p = format!("bridge.diaphragms[{i}]");
        span_fractions(v, &format!("{p}.span_fractions"), &d.span_fractions)?;
        match (d.mass_kg, &d.section, d.thickness_m) {
            (Some(m), None, None) => {
                v.positive(&format!("{p}.mass_kg"), m, "a mass in kg")?;
                for (j, x) in d.inertia_kg_m2.unwrap_or_default().iter().enumerate() {
                    v.non_negative(
                        &format!("{p}.inertia_kg_m2[{j}]"),
                        *x,
                        "a mass moment of inertia in kg·m²",
                    )?;
                }
            }
            (None, Some(sec), Some(t)) => {
                sections::check_ref(spec, v, &format!("{p}.section"), sec)?;
                let shortest = crate::fe::input::shortest_span_m(&b.spans_m, d.spans.as_deref());
                v.check(
                    t > 0.0 && t < shortest,
                    &format!("{p}.thickness_m"),
                    t,
                    format!("must be a length in metres above 0 and below the span ({shortest} m)"),
                )?;
                v.check(
                    d.inertia_kg_m2.is_none(),
                    &format!("{p}.inertia_kg_m2"),
                    "[…]",
                    "goes with mass_kg: a diaphragm with a section takes its inertia from the section",
                )?;
            }
            _ => {
                return Err(v.error(
                    &p,
                    "{…}",
                    "give either mass_kg (a point mass), or section together with thickness_m (a stiff segment of the beam)",
                ));
            }
        }
        span_list(
            v,
            &format!("{p}.spans"),
            d.spans.as_deref(),
            b.spans_m.len(),
        )?;
    }
    if let Some(a) = &b.approach {
        let n = a.spans_per_end;
        v.check(
            n <= 10,
            "bridge.approach.spans_per_end",
            n,
            "must be a number of spans from 0 to 10",
        )?;
        if n > 0 {
            v.check(
                b.continuity == Continuity::SimplySupported,
                "bridge.approach.spans_per_end",
                n,
                "approach spans repeat simply supported end spans: they need continuity = \"simply-supported\"",
            )?;
            v.check(
                kinds.first() == Some(&SupportKind::Pier) && kinds.last() == Some(&SupportKind::Pier),
                "bridge.approach.spans_per_end",
                n,
                "approach spans stand on the bridge's end piers: both end supports must be \"pier\" (bridge.supports)",
            )?;
        }
    }
    if let Some(c) = &b.curve {
        curve(v, c, "bridge.curve", b.total_length_m(), b.beam_spacing_m)?;
    }
    if let Some(br) = &b.bracing {
        v.check(
            b.track_beams == 2,
            "bridge.bracing",
            "a bracing",
            "plan bracing needs track_beams = 2",
        )?;
        sections::check_ref(spec, v, "bridge.bracing.section", &br.section)?;
        v.check(
            br.panels_per_span >= 1 && br.panels_per_span <= 1000,
            "bridge.bracing.panels_per_span",
            br.panels_per_span,
            "must be a number of panels from 1 to 1000",
        )?;
        v.finite("bridge.bracing.z_offset_m", br.z_offset_m)?;
    }
    // Rough node count before meshing (the mesh itself re-checks).
    let modelled = b.total_length_m()
        + b.approach_spans_per_end() as f64 * (b.spans_m[0] + b.spans_m[b.spans_m.len() - 1]);
    let total: f64 = modelled * b.track_beams as f64 / b.element_length_m;
    v.check(
        total < MAX_NODES as f64,
        "bridge.element_length_m",
        b.element_length_m,
        format!("is too small: the mesh would exceed {MAX_NODES} nodes"),
    )?;
    Ok(())
}

/// Extent of the track beams' side faces about their axis, m: (top, bottom)
/// = the running surface above the axis (`running_surface_height_m`, else
/// the section's top) and the soffit below it (the section's bottom, else
/// `bearings.offset_below_axis_m`, else as deep as the top is high).
fn inner_face_extent_m(
    spec: &CaseSpec,
    v: &Validator<'_>,
    b: &BridgeSpec,
) -> Result<(f64, f64), CaseError> {
    let sec = sections::resolve(spec, v, "bridge.track_beam_section", &b.track_beam_section)?
        .shape
        .properties();
    let top = super::resolve::running_surface_height_m(v, b, &sec)?;
    let bottom = sec
        .bottom_below_axis_m
        .or(b.bearings.offset_below_axis_m)
        .unwrap_or(top);
    Ok((top, bottom))
}

fn span_fractions(v: &Validator<'_>, path: &str, list: &[f64]) -> Result<(), CaseError> {
    v.check(
        !list.is_empty(),
        path,
        "[]",
        "must list at least one position (fraction of the span, 0 to 1)",
    )?;
    for (j, f) in list.iter().enumerate() {
        v.in_range(
            &format!("{path}[{j}]"),
            *f,
            0.0,
            1.0,
            "a fraction of the span length",
        )?;
    }
    Ok(())
}

fn span_list(
    v: &Validator<'_>,
    path: &str,
    spans: Option<&[usize]>,
    n_spans: usize,
) -> Result<(), CaseError> {
    for (j, s) in spans.unwrap_or(&[]).iter().enumerate() {
        v.check(
            *s < n_spans,
            &format!("{path}[{j}]"),
            s,
            format!("must be a span index from 0 to {}", n_spans - 1),
        )?;
    }
    Ok(())
}

/// Checks `[bridge.curve]`: radius, cant and lengths within their bounds,
/// an arc left after the tangent and both transitions, beams inside the
/// radius.
/// `judged_m` is the judged length the default arc fills (the judged
/// bridge, or the rigid track section).
pub(crate) fn curve(
    v: &Validator<'_>,
    c: &CurveSpec,
    p: &str,
    judged_m: f64,
    beam_spacing_m: Option<f64>,
) -> Result<(), CaseError> {
    v.check(
        c.radius_m.is_finite() && c.radius_m.abs() >= MIN_CURVE_RADIUS_M,
        &format!("{p}.radius_m"),
        crate::case::bounds::number(c.radius_m),
        format!(
            "must be a radius in metres of magnitude at least {MIN_CURVE_RADIUS_M} (> 0 turns left, < 0 right)"
        ),
    )?;
    v.magnitude_at_most(
        &format!("{p}.cant_deg"),
        c.cant_deg,
        MAX_CANT_DEG,
        "a cant in degrees",
    )?;
    let len = "a length in metres";
    v.non_negative_at_most(
        &format!("{p}.transition_m"),
        c.transition_m,
        MAX_TRACK_LENGTH_M,
        len,
    )?;
    v.non_negative_at_most(&format!("{p}.start_m"), c.start_m, MAX_TRACK_LENGTH_M, len)?;
    // An explicit arc may run the curve past the judged end (the approach
    // spans and the rigid ground beyond follow the alignment), but a curve
    // that starts beyond it leaves the judged track straight.
    v.check(
        c.start_m < judged_m,
        &format!("{p}.start_m"),
        crate::case::bounds::number(c.start_m),
        format!(
            "must be shorter than the judged length ({judged_m} m): the curve must begin on the judged track"
        ),
    )?;
    let arc = c
        .arc_m
        .unwrap_or(judged_m - c.start_m - 2.0 * c.transition_m);
    match c.arc_m {
        Some(a) => v.positive_at_most(&format!("{p}.arc_m"), a, MAX_TRACK_LENGTH_M, len)?,
        None => v.check(
            arc > 0.0,
            &format!("{p}.transition_m"),
            crate::case::bounds::number(c.transition_m),
            format!(
                "start_m + 2 × transition_m must be shorter than the judged length ({judged_m} m) to leave an arc; or give arc_m"
            ),
        )?,
    }
    if let Some(s) = beam_spacing_m {
        v.check(
            s / 2.0 < c.radius_m.abs(),
            &format!("{p}.radius_m"),
            crate::case::bounds::number(c.radius_m),
            format!("must exceed half the beam spacing ({} m)", s / 2.0),
        )?;
    }
    Ok(())
}
