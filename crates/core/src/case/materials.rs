//! `[materials]`: named isotropic materials, referenced by sections.

use super::{CaseError, CaseSpec, Validator};
use crate::fe::Material;
use serde::Deserialize;

/// An isotropic linear-elastic material. Give exactly one of
/// `shear_modulus_pa` and `poisson_ratio` (G = E / (2 (1 + ν))).
#[derive(Debug, Clone, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    /// Young's modulus E in Pa (> 0).
    pub youngs_modulus_pa: f64,
    /// Shear modulus G in Pa (> 0); alternative to `poisson_ratio`.
    #[serde(default)]
    pub shear_modulus_pa: Option<f64>,
    /// Poisson's ratio ν in (−1, 0.5); alternative to `shear_modulus_pa`.
    #[serde(default)]
    pub poisson_ratio: Option<f64>,
    /// Mass density in kg/m³ (> 0).
    pub density_kg_per_m3: f64,
}

impl MaterialSpec {
    /// The shear modulus in Pa (from G or ν; validated first).
    pub fn shear_modulus(&self) -> f64 {
        match (self.shear_modulus_pa, self.poisson_ratio) {
            (Some(g), _) => g,
            (None, Some(nu)) => self.youngs_modulus_pa / (2.0 * (1.0 + nu)),
            (None, None) => f64::NAN,
        }
    }

    /// The material as the FE model takes it.
    pub fn resolve(&self) -> Material {
        Material {
            youngs_modulus_pa: self.youngs_modulus_pa,
            shear_modulus_pa: self.shear_modulus(),
            density_kg_per_m3: self.density_kg_per_m3,
        }
    }
}

/// Checks every material.
pub fn validate(spec: &CaseSpec, v: &Validator<'_>) -> Result<(), CaseError> {
    for (name, m) in &spec.materials {
        let p = format!("materials.{name}");
        v.positive(
            &format!("{p}.youngs_modulus_pa"),
            m.youngs_modulus_pa,
            "a modulus in Pa",
        )?;
        v.positive(
            &format!("{p}.density_kg_per_m3"),
            m.density_kg_per_m3,
            "a density in kg/m³",
        )?;
        match (m.shear_modulus_pa, m.poisson_ratio) {
            (Some(g), None) => {
                v.positive(&format!("{p}.shear_modulus_pa"), g, "a modulus in Pa")?
            }
            (None, Some(nu)) => v.check(
                nu.is_finite() && nu > -1.0 && nu < 0.5,
                &format!("{p}.poisson_ratio"),
                nu,
                "must be a Poisson's ratio between -1 and 0.5 (exclusive)",
            )?,
            (Some(g), Some(_)) => {
                return Err(v.error(
                    &format!("{p}.shear_modulus_pa"),
                    g,
                    "give either shear_modulus_pa or poisson_ratio, not both",
                ));
            }
            (None, None) => {
                return Err(v.error(&p, "(neither)", "needs shear_modulus_pa or poisson_ratio"));
            }
        }
    }
    Ok(())
}

/// A material reference (`path` = `name`): must exist.
pub(crate) fn check_ref(
    spec: &CaseSpec,
    v: &Validator<'_>,
    path: &str,
    name: &str,
) -> Result<(), CaseError> {
    v.defined(path, name, &spec.materials, "material", "materials")
}
