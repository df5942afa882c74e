//! `[sections]`: named cross-sections, referenced by the bridge members.
//!
//! Section axes of a track beam: local y = global y (lateral), local z =
//! global z (vertical), so `i_y_m4` (about the lateral axis) governs
//! *vertical* bending and `i_z_m4` *lateral* bending.

mod spec;
mod validate;

pub use spec::{BoxSectionSpec, ExplicitSectionSpec, RectangleSectionSpec, SectionSpec};
pub(crate) use validate::check_ref;
pub use validate::validate;

use super::{CaseError, CaseSpec, Validator};
use crate::fe::section::RECTANGLE_SHEAR_COEFFICIENT;
use crate::fe::{HollowBox, Rectangle, Section, SectionProperties, SectionShape};

/// The section `name` (referenced at key `path`) with its material, as the
/// FE model takes it. Errors if either is not defined (a spec that skipped
/// validation).
pub fn resolve(
    spec: &CaseSpec,
    v: &Validator<'_>,
    path: &str,
    name: &str,
) -> Result<Section, CaseError> {
    check_ref(spec, v, path, name)?;
    let Some(section) = spec.sections.get(name) else {
        return Err(v.error(path, name, "must name a section"));
    };
    let material = spec.materials.get(section.material()).ok_or_else(|| {
        v.error(
            &format!("sections.{name}.material"),
            format!("\"{}\"", section.material()),
            "must name a material defined under [materials]",
        )
    })?;
    Ok(section.resolve(material.resolve()))
}

impl SectionSpec {
    /// The section in `material`, defaults applied.
    pub fn resolve(&self, material: crate::fe::Material) -> Section {
        match self {
            SectionSpec::Explicit(e) => Section {
                shape: SectionShape::Explicit(e.properties()),
                material,
                mass_per_length_kg_per_m: e.mass_per_length_kg_per_m,
                polar_mass_moment_kg_m: e.polar_mass_moment_kg_m,
                added_mass_kg_per_m: e.added_mass_kg_per_m,
            },
            SectionSpec::Box(b) => Section {
                added_mass_kg_per_m: b.added_mass_kg_per_m,
                ..Section::new(
                    SectionShape::HollowBox(HollowBox {
                        outer_width_m: b.outer_width_m,
                        outer_height_m: b.outer_height_m,
                        web_thickness_m: b.web_thickness_m,
                        top_flange_thickness_m: b.top_flange_thickness_m,
                        bottom_flange_thickness_m: b.bottom_flange_thickness_m,
                    }),
                    material,
                )
            },
            SectionSpec::Rectangle(r) => Section {
                added_mass_kg_per_m: r.added_mass_kg_per_m,
                ..Section::new(
                    SectionShape::Rectangle(Rectangle {
                        width_m: r.width_m,
                        height_m: r.height_m,
                    }),
                    material,
                )
            },
        }
    }
}

impl ExplicitSectionSpec {
    /// The properties as given; shear areas default to κA (κ = 5/6 unless
    /// a coefficient is given), the axis at half the height.
    pub fn properties(&self) -> SectionProperties {
        let shear = |area: Option<f64>, coef: Option<f64>| {
            area.unwrap_or(coef.unwrap_or(RECTANGLE_SHEAR_COEFFICIENT) * self.area_m2)
        };
        SectionProperties {
            area_m2: self.area_m2,
            i_y_m4: self.i_y_m4,
            i_z_m4: self.i_z_m4,
            torsion_constant_m4: self.torsion_constant_m4,
            shear_area_y_m2: shear(self.shear_area_y_m2, self.shear_coefficient_y),
            shear_area_z_m2: shear(self.shear_area_z_m2, self.shear_coefficient_z),
            width_m: self.width_m,
            height_m: self.height_m,
            top_above_axis_m: self.height_m.map(|h| h / 2.0),
            bottom_below_axis_m: self.height_m.map(|h| h / 2.0),
        }
    }
}
