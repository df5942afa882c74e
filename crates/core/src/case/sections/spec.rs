//! The serde types of `[sections]`: explicit, box and rectangle sections.

use serde::Deserialize;

/// A section given by its properties about its principal axes through the
/// shear centre (taken as the centroid: doubly symmetric sections).
#[derive(Debug, Clone, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ExplicitSectionSpec {
    /// Name of the material (under `[materials]`).
    pub material: String,
    /// Cross-section area A in m².
    pub area_m2: f64,
    /// Second moment of area about the local y axis (lateral for a track
    /// beam: vertical bending), m⁴.
    pub i_y_m4: f64,
    /// Second moment of area about the local z axis (vertical for a track
    /// beam: lateral bending), m⁴.
    pub i_z_m4: f64,
    /// St Venant torsion constant J in m⁴.
    pub torsion_constant_m4: f64,
    /// Shear area for shear along local y (lateral), m²; alternative to
    /// `shear_coefficient_y`. Default: 5/6 of the area.
    #[serde(default)]
    pub shear_area_y_m2: Option<f64>,
    /// Shear area for shear along local z (vertical), m²; alternative to
    /// `shear_coefficient_z`. Default: 5/6 of the area.
    #[serde(default)]
    pub shear_area_z_m2: Option<f64>,
    /// Shear coefficient κ_y (shear area = κ_y A), in (0, 1].
    #[serde(default)]
    pub shear_coefficient_y: Option<f64>,
    /// Shear coefficient κ_z (shear area = κ_z A), in (0, 1].
    #[serde(default)]
    pub shear_coefficient_z: Option<f64>,
    /// Mass per metre in kg/m, overriding ρA (default ρA).
    #[serde(default)]
    pub mass_per_length_kg_per_m: Option<f64>,
    /// Polar mass moment of inertia per metre about the axis, kg·m²/m
    /// (= kg·m), overriding ρ(I_y + I_z) (default ρ(I_y + I_z)).
    #[serde(default)]
    pub polar_mass_moment_kg_m: Option<f64>,
    /// Non-structural mass per metre added to the mass, kg/m (default 0).
    #[serde(default)]
    pub added_mass_kg_per_m: f64,
    /// Overall width along local y in m (needed for a track beam: side
    /// faces of guide and stabilizing tyres).
    #[serde(default)]
    pub width_m: Option<f64>,
    /// Overall height along local z in m (needed for a track beam: running
    /// surface at half the height above the axis unless overridden).
    #[serde(default)]
    pub height_m: Option<f64>,
}

/// A hollow rectangular (box) section with two webs; properties computed
/// (Bredt–Batho torsion on the wall mid-line).
#[derive(Debug, Clone, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BoxSectionSpec {
    /// Name of the material.
    pub material: String,
    /// Outer width (along local y) in m.
    pub outer_width_m: f64,
    /// Outer height (along local z) in m.
    pub outer_height_m: f64,
    /// Thickness of each of the two webs in m.
    pub web_thickness_m: f64,
    /// Thickness of the top flange in m.
    pub top_flange_thickness_m: f64,
    /// Thickness of the bottom flange in m.
    pub bottom_flange_thickness_m: f64,
    /// Non-structural mass per metre, kg/m (default 0).
    #[serde(default)]
    pub added_mass_kg_per_m: f64,
}

/// A solid rectangle (piers, cross-beams).
#[derive(Debug, Clone, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RectangleSectionSpec {
    /// Name of the material.
    pub material: String,
    /// Width along local y in m.
    pub width_m: f64,
    /// Height along local z in m.
    pub height_m: f64,
    /// Non-structural mass per metre, kg/m (default 0).
    #[serde(default)]
    pub added_mass_kg_per_m: f64,
}

crate::tagged_enum! {
    /// A cross-section, chosen by `kind`.
    pub enum SectionSpec (tag = "kind") {
        /// Properties given explicitly.
        Explicit(ExplicitSectionSpec) = "explicit",
        /// Hollow rectangular box; properties computed.
        Box(BoxSectionSpec) = "box",
        /// Solid rectangle; properties computed.
        Rectangle(RectangleSectionSpec) = "rectangle",
    }
}

impl SectionSpec {
    /// The material name the section refers to.
    pub fn material(&self) -> &str {
        match self {
            SectionSpec::Explicit(s) => &s.material,
            SectionSpec::Box(s) => &s.material,
            SectionSpec::Rectangle(s) => &s.material,
        }
    }
}
