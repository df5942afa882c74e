//! Cross-section properties: explicit, hollow box (Bredt–Batho torsion) and
//! solid rectangle (St Venant series), combined with a material into the
//! beam properties the element needs.

/// An isotropic linear-elastic material, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Young's modulus E, Pa.
    pub youngs_modulus_pa: f64,
    /// Shear modulus G, Pa.
    pub shear_modulus_pa: f64,
    /// Mass density ρ, kg/m³.
    pub density_kg_per_m3: f64,
}

/// A hollow rectangular box with two webs (outer dimensions and wall
/// thicknesses, m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HollowBox {
    /// Outer width along local y, m.
    pub outer_width_m: f64,
    /// Outer height along local z, m.
    pub outer_height_m: f64,
    /// Thickness of each of the two webs, m.
    pub web_thickness_m: f64,
    /// Thickness of the top flange, m.
    pub top_flange_thickness_m: f64,
    /// Thickness of the bottom flange, m.
    pub bottom_flange_thickness_m: f64,
}

/// A solid rectangle `width_m` (local y) × `height_m` (local z).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rectangle {
    /// Width along local y, m.
    pub width_m: f64,
    /// Height along local z, m.
    pub height_m: f64,
}

/// The geometry of a cross-section.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SectionShape {
    /// Properties given as they are.
    Explicit(SectionProperties),
    /// Hollow box; properties computed ([`SectionProperties::hollow_box`]).
    HollowBox(HollowBox),
    /// Solid rectangle; properties computed ([`SectionProperties::rectangle`]).
    Rectangle(Rectangle),
}

impl SectionShape {
    /// The geometric properties of the shape.
    pub fn properties(&self) -> SectionProperties {
        match self {
            SectionShape::Explicit(p) => *p,
            SectionShape::HollowBox(b) => SectionProperties::hollow_box(b),
            SectionShape::Rectangle(r) => SectionProperties::rectangle(r),
        }
    }
}

/// A member's cross-section: shape, material and how its mass is taken.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Section {
    /// Geometry.
    pub shape: SectionShape,
    /// Material.
    pub material: Material,
    /// Mass per metre replacing ρA, kg/m (`None`: ρA).
    pub mass_per_length_kg_per_m: Option<f64>,
    /// Polar mass moment per metre replacing ρ(I_y + I_z), kg·m²/m
    /// (`None`: ρ(I_y + I_z)).
    pub polar_mass_moment_kg_m: Option<f64>,
    /// Non-structural mass per metre added to the mass, kg/m.
    pub added_mass_kg_per_m: f64,
}

impl Section {
    /// A section of `shape` in `material` whose mass is ρA, with nothing
    /// added.
    pub fn new(shape: SectionShape, material: Material) -> Self {
        Section {
            shape,
            material,
            mass_per_length_kg_per_m: None,
            polar_mass_moment_kg_m: None,
            added_mass_kg_per_m: 0.0,
        }
    }
}

/// Timoshenko's shear coefficient of a solid rectangle, κ = 5/6, also the
/// default of explicit sections without a shear area.
pub const RECTANGLE_SHEAR_COEFFICIENT: f64 = 5.0 / 6.0;

/// Geometric properties of a section about its principal axes through the
/// centroid (taken as the shear centre).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionProperties {
    /// Area A, m².
    pub area_m2: f64,
    /// Second moment about local y (vertical bending of a track beam), m⁴.
    pub i_y_m4: f64,
    /// Second moment about local z (lateral bending of a track beam), m⁴.
    pub i_z_m4: f64,
    /// St Venant torsion constant J, m⁴.
    pub torsion_constant_m4: f64,
    /// Shear area for shear along local y, m².
    pub shear_area_y_m2: f64,
    /// Shear area for shear along local z, m².
    pub shear_area_z_m2: f64,
    /// Overall width along local y, m, if known.
    pub width_m: Option<f64>,
    /// Overall height along local z, m, if known.
    pub height_m: Option<f64>,
    /// Distance from the axis (centroid) up to the top face, m, if known.
    pub top_above_axis_m: Option<f64>,
    /// Distance from the axis (centroid) down to the bottom face, m, if known.
    pub bottom_below_axis_m: Option<f64>,
}

impl SectionProperties {
    /// Properties of a hollow rectangular box with two webs.
    ///
    /// Bending about the centroid (which moves off mid-height when the
    /// flanges differ); Bredt–Batho J = 4 A_m² / ∮ ds/t on the wall
    /// mid-line (thin-walled closed section); shear areas: the two webs
    /// between flange mid-lines for vertical shear, the two flanges between
    /// web mid-lines for lateral shear.
    pub fn hollow_box(b: &HollowBox) -> Self {
        let (w, h) = (b.outer_width_m, b.outer_height_m);
        let (tw, tt, tb) = (
            b.web_thickness_m,
            b.top_flange_thickness_m,
            b.bottom_flange_thickness_m,
        );
        let (wi, hi) = (w - 2.0 * tw, h - tt - tb);
        let area = w * h - wi * hi;
        // Centroid height above the soffit.
        let zc = (w * h * h / 2.0 - wi * hi * (tb + hi / 2.0)) / area;
        let i_y = w * h.powi(3) / 12.0 + w * h * (h / 2.0 - zc).powi(2)
            - (wi * hi.powi(3) / 12.0 + wi * hi * (tb + hi / 2.0 - zc).powi(2));
        let i_z = h * w.powi(3) / 12.0 - hi * wi.powi(3) / 12.0;
        let (wm, hm) = (w - tw, h - (tt + tb) / 2.0);
        let am = wm * hm;
        let j = 4.0 * am * am / (2.0 * hm / tw + wm / tt + wm / tb);
        SectionProperties {
            area_m2: area,
            i_y_m4: i_y,
            i_z_m4: i_z,
            torsion_constant_m4: j,
            shear_area_y_m2: (tt + tb) * wm,
            shear_area_z_m2: 2.0 * tw * hm,
            width_m: Some(w),
            height_m: Some(h),
            top_above_axis_m: Some(h - zc),
            bottom_below_axis_m: Some(zc),
        }
    }

    /// Properties of a solid rectangle `width` (local y) × `height` (local z).
    /// J from St Venant's series (Timoshenko & Goodier, *Theory of
    /// Elasticity*, §109); κ = 5/6.
    pub fn rectangle(r: &Rectangle) -> Self {
        let (w, h) = (r.width_m, r.height_m);
        let area = w * h;
        SectionProperties {
            area_m2: area,
            i_y_m4: w * h.powi(3) / 12.0,
            i_z_m4: h * w.powi(3) / 12.0,
            torsion_constant_m4: rectangle_torsion_constant(w, h),
            shear_area_y_m2: RECTANGLE_SHEAR_COEFFICIENT * area,
            shear_area_z_m2: RECTANGLE_SHEAR_COEFFICIENT * area,
            width_m: Some(w),
            height_m: Some(h),
            top_above_axis_m: Some(h / 2.0),
            bottom_below_axis_m: Some(h / 2.0),
        }
    }
}

/// St Venant torsion constant of a solid rectangle with sides `a`, `b`:
/// J = (a c³/3) [1 − (192/π⁵)(c/a) Σ_{n odd} tanh(nπa/2c)/n⁵], a ≥ c
/// (Timoshenko & Goodier §109). The series converges like n⁻⁵; 50 terms
/// reach machine precision.
pub fn rectangle_torsion_constant(a: f64, b: f64) -> f64 {
    let (a, c) = if a >= b { (a, b) } else { (b, a) };
    let pi = std::f64::consts::PI;
    let mut sum = 0.0;
    for k in 0..50 {
        let n = (2 * k + 1) as f64;
        sum += (n * pi * a / (2.0 * c)).tanh() / n.powi(5);
    }
    a * c.powi(3) / 3.0 * (1.0 - 192.0 / pi.powi(5) * (c / a) * sum)
}

/// Everything a beam element needs: stiffness and inertia per unit length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamProperties {
    /// Young's modulus E, Pa.
    pub youngs_modulus_pa: f64,
    /// Shear modulus G, Pa.
    pub shear_modulus_pa: f64,
    /// Section geometry.
    pub section: SectionProperties,
    /// Translational mass per metre m̄ (ρA plus added mass), kg/m.
    pub mass_per_length_kg_per_m: f64,
    /// Polar mass moment per metre about the axis, kg·m²/m.
    pub polar_mass_moment_kg_m: f64,
    /// Rotary inertia per metre about local y, ρI_y, kg·m²/m.
    pub rotary_y_kg_m: f64,
    /// Rotary inertia per metre about local z, ρI_z, kg·m²/m.
    pub rotary_z_kg_m: f64,
}

impl BeamProperties {
    /// The properties of a member of `section`.
    pub fn of(section: &Section) -> Self {
        let m = section.material;
        let rho = m.density_kg_per_m3;
        let props = section.shape.properties();
        Self::new(
            m.youngs_modulus_pa,
            m.shear_modulus_pa,
            rho,
            props,
            section
                .mass_per_length_kg_per_m
                .unwrap_or(rho * props.area_m2)
                + section.added_mass_kg_per_m,
            section.polar_mass_moment_kg_m,
        )
    }

    /// Properties from a material (E, G, ρ) and a section; `mass` is m̄ and
    /// `polar` overrides ρ(I_y + I_z).
    pub fn new(
        e: f64,
        g: f64,
        rho: f64,
        section: SectionProperties,
        mass: f64,
        polar: Option<f64>,
    ) -> Self {
        BeamProperties {
            youngs_modulus_pa: e,
            shear_modulus_pa: g,
            section,
            mass_per_length_kg_per_m: mass,
            polar_mass_moment_kg_m: polar.unwrap_or(rho * (section.i_y_m4 + section.i_z_m4)),
            rotary_y_kg_m: rho * section.i_y_m4,
            rotary_z_kg_m: rho * section.i_z_m4,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    #[test]
    fn square_torsion_constant_matches_the_tabulated_coefficient() {
        // Timoshenko & Goodier Table (§109): J = β a b³, β = 0.141 for a/b = 1,
        // 0.229 for 2, 0.281 for 4, 0.333 as a/b → ∞ (4-figure values
        // 0.1406, 0.2287, 0.2808).
        for (ratio, beta) in [(1.0, 0.1406), (2.0, 0.2287), (4.0, 0.2808), (100.0, 0.3313)] {
            let j = rectangle_torsion_constant(ratio, 1.0);
            assert!(
                rel(j / ratio, beta) < 5e-4,
                "a/b = {ratio}: β = {}",
                j / ratio
            );
        }
        assert_eq!(
            rectangle_torsion_constant(0.3, 1.2),
            rectangle_torsion_constant(1.2, 0.3)
        );
    }

    #[test]
    fn box_properties_by_hand() {
        // 0.85 x 1.5 box, webs 0.2, flanges 0.25 (equal: centroid at mid-height).
        let b = HollowBox {
            outer_width_m: 0.85,
            outer_height_m: 1.5,
            web_thickness_m: 0.2,
            top_flange_thickness_m: 0.25,
            bottom_flange_thickness_m: 0.25,
        };
        let p = SectionProperties::hollow_box(&b);
        // Hand values: A = 0.85·1.5 − 0.45·1.0 = 0.825 m²;
        // I_y = (0.85·1.5³ − 0.45·1.0³)/12 = 0.2015625 m⁴;
        // I_z = (1.5·0.85³ − 1.0·0.45³)/12 = 0.0691719 m⁴;
        // mid-line 0.65 x 1.25: J = 4(0.8125)²/(2·1.25/0.2 + 2·0.65/0.25) = 0.1485577 m⁴.
        assert!(rel(p.area_m2, 0.825) < 1e-14);
        assert!(rel(p.i_y_m4, 0.2015625) < 1e-14);
        assert!(rel(p.i_z_m4, (1.5 * 0.614125 - 0.091125) / 12.0) < 1e-14);
        assert!(rel(p.torsion_constant_m4, 4.0 * 0.8125f64.powi(2) / 17.7) < 1e-14);
        assert!(rel(p.shear_area_z_m2, 2.0 * 0.2 * 1.25) < 1e-14);
        assert!(rel(p.shear_area_y_m2, 0.5 * 0.65) < 1e-14);
        assert!(rel(p.top_above_axis_m.unwrap(), 0.75) < 1e-14);
        // Unequal flanges: centroid by hand. Top 0.3, bottom 0.2: inner 0.45 x 1.0
        // from 0.2 to 1.2. A = 1.275 − 0.45 = 0.825; zc = (1.275·0.75 − 0.45·0.7)/0.825.
        let b2 = HollowBox {
            top_flange_thickness_m: 0.3,
            bottom_flange_thickness_m: 0.2,
            ..b
        };
        let p2 = SectionProperties::hollow_box(&b2);
        let zc = (1.275 * 0.75 - 0.45 * 0.7) / 0.825;
        assert!(rel(p2.bottom_below_axis_m.unwrap(), zc) < 1e-14);
        let iy = 0.85 * 1.5f64.powi(3) / 12.0 + 1.275 * (0.75 - zc).powi(2)
            - (0.45 / 12.0 + 0.45 * (0.7 - zc).powi(2));
        assert!(rel(p2.i_y_m4, iy) < 1e-13);
    }

    #[test]
    fn thin_box_approaches_the_thin_walled_closed_form() {
        // Thin square tube, side a, wall t: J → a³ t (Bredt), I → 2 a³ t / 3.
        let (a, t) = (1.0, 0.001);
        let b = HollowBox {
            outer_width_m: a + t,
            outer_height_m: a + t,
            web_thickness_m: t,
            top_flange_thickness_m: t,
            bottom_flange_thickness_m: t,
        };
        let p = SectionProperties::hollow_box(&b);
        assert!(rel(p.torsion_constant_m4, a.powi(3) * t) < 1e-12);
        assert!(rel(p.i_y_m4, 2.0 * a.powi(3) * t / 3.0) < 1e-5);
    }
}
