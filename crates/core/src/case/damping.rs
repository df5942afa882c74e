//! `[damping]`: the bridge damping model, chosen by `kind`; and its
//! errors from the modal analysis in the file's terms.

use super::{CaseError, Validator};
use crate::modal::{DEFAULT_DAMPING_RATIO, Damping, DampingReference, ModalError};
use serde::Deserialize;

/// Same damping ratio for every mode.
#[derive(Debug, Clone, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ConstantDampingSpec {
    /// Modal damping ratio ξ in [0, 1).
    pub ratio: f64,
}

/// One ratio per retained mode; modes beyond the list take its last value.
#[derive(Debug, Clone, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PerModeDampingSpec {
    /// Damping ratios in [0, 1), mode 1 first (≥ 1 entry).
    pub ratios: Vec<f64>,
}

/// Rayleigh damping C = a₀M + a₁K through two (frequency, ratio) pairs,
/// seed 000 eqs 10–12.
#[derive(Debug, Clone, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RayleighDampingSpec {
    /// Ratio at the first frequency.
    pub ratio_1: f64,
    /// Ratio at the second frequency.
    pub ratio_2: f64,
    /// First frequency, Hz (default: the first natural frequency).
    #[serde(default)]
    pub frequency_1_hz: Option<f64>,
    /// Second frequency, Hz (default: the second natural frequency).
    #[serde(default)]
    pub frequency_2_hz: Option<f64>,
}

/// Stiffness-proportional damping C = (2ξ/ω) K, seed 002 eq 8.
#[derive(Debug, Clone, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StiffnessProportionalDampingSpec {
    /// Ratio ξ at the reference frequency.
    pub ratio: f64,
    /// Reference frequency, Hz (default: the first natural frequency).
    #[serde(default)]
    pub frequency_hz: Option<f64>,
}

crate::tagged_enum! {
    /// Bridge damping, chosen by `kind`; becomes one modal ratio per
    /// retained mode (classical damping). Default: constant 2 %.
    pub enum DampingSpec (tag = "kind") {
        /// Same ratio for every mode.
        Constant(ConstantDampingSpec) = "constant",
        /// A ratio per mode.
        PerMode(PerModeDampingSpec) = "per-mode",
        /// Rayleigh from two frequencies and ratios.
        Rayleigh(RayleighDampingSpec) = "rayleigh",
        /// Stiffness-proportional.
        StiffnessProportional(StiffnessProportionalDampingSpec) = "stiffness-proportional",
    }
}

impl Default for DampingSpec {
    fn default() -> Self {
        DampingSpec::Constant(ConstantDampingSpec {
            ratio: DEFAULT_DAMPING_RATIO,
        })
    }
}

fn ratio(v: &Validator<'_>, path: &str, x: f64) -> Result<(), CaseError> {
    v.check(
        x.is_finite() && (0.0..1.0).contains(&x),
        path,
        x,
        "must be a damping ratio of at least 0 and below 1 (0.02 is 2 %)",
    )
}

/// Checks `[damping]`.
pub fn validate(d: &DampingSpec, v: &Validator<'_>) -> Result<(), CaseError> {
    match d {
        DampingSpec::Constant(c) => ratio(v, "damping.ratio", c.ratio),
        DampingSpec::PerMode(p) => {
            v.check(
                !p.ratios.is_empty(),
                "damping.ratios",
                "[]",
                "must list at least one damping ratio",
            )?;
            for (i, r) in p.ratios.iter().enumerate() {
                ratio(v, &format!("damping.ratios[{i}]"), *r)?;
            }
            Ok(())
        }
        DampingSpec::Rayleigh(r) => {
            ratio(v, "damping.ratio_1", r.ratio_1)?;
            ratio(v, "damping.ratio_2", r.ratio_2)?;
            v.opt_positive(
                "damping.frequency_1_hz",
                r.frequency_1_hz,
                "a frequency in Hz",
            )?;
            v.opt_positive(
                "damping.frequency_2_hz",
                r.frequency_2_hz,
                "a frequency in Hz",
            )?;
            if let (Some(f1), Some(f2)) = (r.frequency_1_hz, r.frequency_2_hz) {
                v.check(
                    f1 != f2,
                    "damping.frequency_2_hz",
                    f2,
                    "must differ from frequency_1_hz",
                )?;
            }
            Ok(())
        }
        DampingSpec::StiffnessProportional(s) => {
            ratio(v, "damping.ratio", s.ratio)?;
            v.opt_positive("damping.frequency_hz", s.frequency_hz, "a frequency in Hz")
        }
    }
}

impl DampingSpec {
    /// The damping model of the modal analysis.
    pub fn model(&self) -> Damping {
        match self {
            DampingSpec::Constant(c) => Damping::Constant { ratio: c.ratio },
            DampingSpec::PerMode(p) => Damping::PerMode {
                ratios: p.ratios.clone(),
            },
            DampingSpec::Rayleigh(r) => Damping::Rayleigh {
                ratio_1: r.ratio_1,
                ratio_2: r.ratio_2,
                frequency_1_hz: r.frequency_1_hz,
                frequency_2_hz: r.frequency_2_hz,
            },
            DampingSpec::StiffnessProportional(s) => Damping::StiffnessProportional {
                ratio: s.ratio,
                frequency_hz: s.frequency_hz,
            },
        }
    }
}

/// A damping error of the modal analysis as an input error at its key.
pub fn explain(e: &ModalError, v: &Validator<'_>) -> Option<CaseError> {
    match e {
        ModalError::NoModeForDamping { reference, mode } => {
            let key = match reference {
                DampingReference::RayleighFirst => "damping.frequency_1_hz",
                DampingReference::RayleighSecond => "damping.frequency_2_hz",
                DampingReference::StiffnessProportional => "damping.frequency_hz",
            };
            Some(v.error(
                key,
                "(default)",
                format!(
                    "needs a frequency in Hz: the model has no mode {mode} with a positive frequency"
                ),
            ))
        }
        ModalError::CoincidentRayleighFrequencies { frequency_2_hz } => Some(v.error(
            "damping.frequency_2_hz",
            frequency_2_hz,
            "must differ from the first Rayleigh frequency",
        )),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::modal::damping::modal_damping;

    /// [`modal_damping`] of a spec, its errors worded as the case reports
    /// them.
    fn damping_of(
        spec: &DampingSpec,
        omega: &[f64],
        v: &Validator<'_>,
    ) -> Result<crate::modal::ModalDamping, CaseError> {
        modal_damping(&spec.model(), omega)
            .map_err(|e| explain(&e, v).unwrap_or_else(|| panic!("not a damping error: {e}")))
    }

    #[test]
    fn defaults_take_the_model_frequencies() {
        let v = Validator::new("t.toml");
        let omega = [10.0, 20.0, 40.0];
        let d = damping_of(
            &DampingSpec::Rayleigh(RayleighDampingSpec {
                ratio_1: 0.05,
                ratio_2: 0.05,
                frequency_1_hz: None,
                frequency_2_hz: None,
            }),
            &omega,
            &v,
        )
        .unwrap();
        assert!((d.ratios[0] - 0.05).abs() < 1e-15 && (d.ratios[1] - 0.05).abs() < 1e-15);
        assert!(d.ratios[2] > 0.05);
        let s = damping_of(
            &DampingSpec::StiffnessProportional(StiffnessProportionalDampingSpec {
                ratio: 0.02,
                frequency_hz: None,
            }),
            &omega,
            &v,
        )
        .unwrap();
        for (r, e) in s.ratios.iter().zip([0.02, 0.04, 0.08]) {
            assert!((r - e).abs() < 1e-15, "{r} vs {e}");
        }
        let e = damping_of(
            &DampingSpec::Rayleigh(RayleighDampingSpec {
                ratio_1: 0.05,
                ratio_2: 0.05,
                frequency_1_hz: None,
                frequency_2_hz: None,
            }),
            &omega[..1],
            &v,
        )
        .unwrap_err();
        assert_eq!(e.path(), Some("damping.frequency_2_hz"));
    }
}
