//! Checks of `[sections]`: positive dimensions, shear areas or
//! coefficients, webs and flanges that fit, existing materials.

use super::spec::SectionSpec;
use crate::case::{CaseError, CaseSpec, Validator, materials};

/// Checks every section.
pub fn validate(spec: &CaseSpec, v: &Validator<'_>) -> Result<(), CaseError> {
    for (name, s) in &spec.sections {
        validate_section(spec, v, name, s)?;
    }
    Ok(())
}

/// A section reference (`path` = `name`): must exist.
pub(crate) fn check_ref(
    spec: &CaseSpec,
    v: &Validator<'_>,
    path: &str,
    name: &str,
) -> Result<(), CaseError> {
    v.defined(path, name, &spec.sections, "section", "sections")
}

fn validate_section(
    spec: &CaseSpec,
    v: &Validator<'_>,
    name: &str,
    s: &SectionSpec,
) -> Result<(), CaseError> {
    let p = format!("sections.{name}");
    materials::check_ref(spec, v, &format!("{p}.material"), s.material())?;
    let len = "a length in metres";
    match s {
        SectionSpec::Explicit(e) => {
            v.positive(&format!("{p}.area_m2"), e.area_m2, "an area in m²")?;
            v.positive(
                &format!("{p}.i_y_m4"),
                e.i_y_m4,
                "a second moment of area in m⁴",
            )?;
            v.positive(
                &format!("{p}.i_z_m4"),
                e.i_z_m4,
                "a second moment of area in m⁴",
            )?;
            v.positive(
                &format!("{p}.torsion_constant_m4"),
                e.torsion_constant_m4,
                "a torsion constant in m⁴",
            )?;
            for (area, coef, axis) in [
                (e.shear_area_y_m2, e.shear_coefficient_y, "y"),
                (e.shear_area_z_m2, e.shear_coefficient_z, "z"),
            ] {
                if let (Some(a), Some(_)) = (area, coef) {
                    return Err(v.error(
                        &format!("{p}.shear_area_{axis}_m2"),
                        a,
                        format!(
                            "give either shear_area_{axis}_m2 or shear_coefficient_{axis}, not both"
                        ),
                    ));
                }
                v.opt_positive(&format!("{p}.shear_area_{axis}_m2"), area, "an area in m²")?;
                if let Some(k) = coef {
                    v.check(
                        k.is_finite() && k > 0.0 && k <= 1.0,
                        &format!("{p}.shear_coefficient_{axis}"),
                        k,
                        "must be a shear coefficient greater than 0 and at most 1",
                    )?;
                }
            }
            v.opt_positive(
                &format!("{p}.mass_per_length_kg_per_m"),
                e.mass_per_length_kg_per_m,
                "a mass per length in kg/m",
            )?;
            v.opt_positive(
                &format!("{p}.polar_mass_moment_kg_m"),
                e.polar_mass_moment_kg_m,
                "a polar mass moment per length in kg·m²/m",
            )?;
            v.non_negative(
                &format!("{p}.added_mass_kg_per_m"),
                e.added_mass_kg_per_m,
                "a mass per length in kg/m",
            )?;
            v.opt_positive(&format!("{p}.width_m"), e.width_m, len)?;
            v.opt_positive(&format!("{p}.height_m"), e.height_m, len)?;
        }
        SectionSpec::Box(b) => {
            v.positive(&format!("{p}.outer_width_m"), b.outer_width_m, len)?;
            v.positive(&format!("{p}.outer_height_m"), b.outer_height_m, len)?;
            v.positive(&format!("{p}.web_thickness_m"), b.web_thickness_m, len)?;
            v.positive(
                &format!("{p}.top_flange_thickness_m"),
                b.top_flange_thickness_m,
                len,
            )?;
            v.positive(
                &format!("{p}.bottom_flange_thickness_m"),
                b.bottom_flange_thickness_m,
                len,
            )?;
            v.check(
                2.0 * b.web_thickness_m < b.outer_width_m,
                &format!("{p}.web_thickness_m"),
                b.web_thickness_m,
                format!(
                    "two webs must be thinner than the outer width {} m (web thickness below {} m)",
                    b.outer_width_m,
                    b.outer_width_m / 2.0
                ),
            )?;
            v.check(
                b.top_flange_thickness_m + b.bottom_flange_thickness_m < b.outer_height_m,
                &format!("{p}.top_flange_thickness_m"),
                b.top_flange_thickness_m,
                format!(
                    "top and bottom flanges together must be thinner than the outer height {} m",
                    b.outer_height_m
                ),
            )?;
            v.non_negative(
                &format!("{p}.added_mass_kg_per_m"),
                b.added_mass_kg_per_m,
                "a mass per length in kg/m",
            )?;
        }
        SectionSpec::Rectangle(r) => {
            v.positive(&format!("{p}.width_m"), r.width_m, len)?;
            v.positive(&format!("{p}.height_m"), r.height_m, len)?;
            v.non_negative(
                &format!("{p}.added_mass_kg_per_m"),
                r.added_mass_kg_per_m,
                "a mass per length in kg/m",
            )?;
        }
    }
    Ok(())
}
