//! An `[irregularity]` spec to the [`ProfileRequest`] the profile
//! generator takes (class tables looked up, omitted coefficients taken
//! from the seeds), and the profiles of a spec.

use super::IrregularitySpec;
use crate::Error;
use crate::case::Validator;
use crate::irregularity::aar::AarParams;
use crate::irregularity::iso8608::{Iso8608, class_gd_n0_m3};
use crate::irregularity::lee_kim::{self, LeeKim};
use crate::irregularity::{
    MeasuredRequest, ProfileRequest, ProfileSet, Sampling, default_dx_m, generate,
};
use std::path::PathBuf;

impl IrregularitySpec {
    /// What the profile generator is asked for (the spec taken as valid).
    pub fn request(&self) -> ProfileRequest {
        match self {
            IrregularitySpec::None(_) => ProfileRequest::None,
            IrregularitySpec::Iso8608(s) => ProfileRequest::Iso8608 {
                spectrum: Iso8608 {
                    gd_n0_m3: s.gd_n0_m3.or(s.class.map(class_gd_n0_m3)).unwrap_or(0.0),
                    waviness: s.waviness,
                },
                left_right: s.left_right,
                sampling: s.sampling(),
            },
            IrregularitySpec::Aar(s) => {
                let base = AarParams::class(s.class).unwrap_or(AarParams {
                    a_v_cm2_rad_per_m: 0.0,
                    a_a_cm2_rad_per_m: 0.0,
                    omega_s_rad_per_m: 1.0,
                    omega_c_rad_per_m: 1.0,
                    safety_factor: 0.0,
                });
                ProfileRequest::Aar {
                    params: AarParams {
                        a_v_cm2_rad_per_m: s.a_v_cm2_rad_per_m.unwrap_or(base.a_v_cm2_rad_per_m),
                        a_a_cm2_rad_per_m: s.a_a_cm2_rad_per_m.unwrap_or(base.a_a_cm2_rad_per_m),
                        omega_s_rad_per_m: s.omega_s_rad_per_m.unwrap_or(base.omega_s_rad_per_m),
                        omega_c_rad_per_m: s.omega_c_rad_per_m.unwrap_or(base.omega_c_rad_per_m),
                        safety_factor: s.safety_factor,
                    },
                    sampling: s.sampling(),
                }
            }
            IrregularitySpec::LeeKim(s) => {
                let u = s.frequency_unit;
                // Omitted coefficients take the seed's value for the family.
                let family = |d: (f64, f64, f64), c: &super::LeeKimCoefficientsSpec| {
                    LeeKim::from_coefficients(
                        (
                            c.alpha_cm2.unwrap_or(d.0),
                            c.beta.unwrap_or(d.1),
                            c.exponent.unwrap_or(d.2),
                        ),
                        u,
                    )
                };
                ProfileRequest::LeeKim {
                    running: family(lee_kim::RUNNING, &s.running),
                    guide: family(lee_kim::GUIDE, &s.guide),
                    stabilizing: family(lee_kim::STABILIZING, &s.stabilizing),
                    left_right: s.left_right,
                    sampling: s.sampling(),
                }
            }
            IrregularitySpec::Measured(m) => ProfileRequest::Measured(MeasuredRequest {
                file: PathBuf::from(&m.file),
                amplitude_scale: m.amplitude_scale,
                x_offset_m: m.x_offset_m,
            }),
        }
    }

    /// How a random spectrum is sampled (`None` for `none` and `measured`).
    pub fn sampling(&self) -> Option<Sampling> {
        match self {
            IrregularitySpec::Iso8608(s) => Some(s.sampling()),
            IrregularitySpec::Aar(s) => Some(s.sampling()),
            IrregularitySpec::LeeKim(s) => Some(s.sampling()),
            IrregularitySpec::None(_) | IrregularitySpec::Measured(_) => None,
        }
    }

    /// A grid spacing that resolves the spec ([`default_dx_m`]).
    pub fn default_dx_m(&self) -> f64 {
        default_dx_m(&self.request())
    }

    /// The profiles of this spec on `[x_start_m, x_end_m]` every `dx_m`
    /// ([`generate`]). The spec is checked first, so that one built in code
    /// fails as a case file would (reported against `<irregularity spec>`).
    pub fn generate(&self, x_start_m: f64, x_end_m: f64, dx_m: f64) -> Result<ProfileSet, Error> {
        self.validate(&Validator::new("<irregularity spec>"), "irregularity")?;
        Ok(generate(&self.request(), x_start_m, x_end_m, dx_m)?)
    }
}
