//! Modal damping ratios from a damping model.
//!
//! The modal reduction assumes classical damping (ΦᵀCΦ diagonal), which
//! holds exactly for Rayleigh and stiffness-proportional C; constant and
//! per-mode ratios are specified directly in modal coordinates.

use super::{DampingReference, ModalError, ModalNote};
use std::f64::consts::TAU;

/// Default constant modal damping ratio.
pub const DEFAULT_DAMPING_RATIO: f64 = 0.02;

/// A bridge damping model; it becomes one ratio per retained mode.
#[derive(Debug, Clone, PartialEq)]
pub enum Damping {
    /// The same ratio ξ for every mode.
    Constant {
        /// ξ in [0, 1).
        ratio: f64,
    },
    /// One ratio per mode, mode 1 first; modes beyond the list take its
    /// last value.
    PerMode {
        /// Ratios in [0, 1) (at least one).
        ratios: Vec<f64>,
    },
    /// Rayleigh C = a₀M + a₁K through two (frequency, ratio) pairs, seed 000
    /// eqs 10–12.
    Rayleigh {
        /// Ratio at the first frequency.
        ratio_1: f64,
        /// Ratio at the second frequency.
        ratio_2: f64,
        /// First frequency, Hz (`None`: the first natural frequency).
        frequency_1_hz: Option<f64>,
        /// Second frequency, Hz (`None`: the second natural frequency).
        frequency_2_hz: Option<f64>,
    },
    /// Stiffness-proportional C = (2ξ/ω) K, seed 002 eq 8.
    StiffnessProportional {
        /// Ratio ξ at the reference frequency.
        ratio: f64,
        /// Reference frequency, Hz (`None`: the first natural frequency).
        frequency_hz: Option<f64>,
    },
}

impl Default for Damping {
    fn default() -> Self {
        Damping::Constant {
            ratio: DEFAULT_DAMPING_RATIO,
        }
    }
}

/// Modal damping: one ratio per mode, and the Rayleigh coefficients where
/// the model has them.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalDamping {
    /// ξᵢ per retained mode.
    pub ratios: Vec<f64>,
    /// (a₀ in 1/s, a₁ in s) of C = a₀M + a₁K, for the Rayleigh and
    /// stiffness-proportional models.
    pub rayleigh: Option<(f64, f64)>,
    /// Soft events (a per-mode list shorter than the modes).
    pub notes: Vec<ModalNote>,
}

/// Rayleigh coefficients through (ω_m, ξ_m) and (ω_n, ξ_n), seed 000
/// eqs 11–12: a₀ = 2ω_mω_n(ω_nξ_m − ω_mξ_n)/(ω_n² − ω_m²),
/// a₁ = 2ω_mω_n(ξ_n/ω_m − ξ_m/ω_n)/(ω_n² − ω_m²).
pub fn rayleigh_coefficients(wm: f64, xm: f64, wn: f64, xn: f64) -> (f64, f64) {
    let d = wn * wn - wm * wm;
    (
        2.0 * wm * wn * (wn * xm - wm * xn) / d,
        2.0 * wm * wn * (xn / wm - xm / wn) / d,
    )
}

/// ξ(ω) = a₀/(2ω) + a₁ω/2 of C = a₀M + a₁K; 0 for a zero-frequency mode.
pub fn rayleigh_ratio(a0: f64, a1: f64, omega: f64) -> f64 {
    if omega > 0.0 {
        a0 / (2.0 * omega) + a1 * omega / 2.0
    } else {
        0.0
    }
}

/// Damping ratios for modes of circular frequencies `omega` (ascending).
/// A reference frequency left to the model needs that mode with a positive
/// frequency; the two Rayleigh frequencies must differ.
pub fn modal_damping(model: &Damping, omega: &[f64]) -> Result<ModalDamping, ModalError> {
    let n = omega.len();
    let mut notes = Vec::new();
    let from_coefficients = |a0: f64, a1: f64| -> Vec<f64> {
        omega.iter().map(|w| rayleigh_ratio(a0, a1, *w)).collect()
    };
    let mode_omega = |reference: DampingReference| -> Result<f64, ModalError> {
        let mode = reference.default_mode();
        match omega.get(mode - 1) {
            Some(w) if *w > 0.0 => Ok(*w),
            _ => Err(ModalError::NoModeForDamping { reference, mode }),
        }
    };
    let out = match model {
        Damping::Constant { ratio } => ModalDamping {
            ratios: vec![*ratio; n],
            rayleigh: None,
            notes,
        },
        Damping::PerMode { ratios } => {
            let last = ratios.last().copied().unwrap_or(0.0);
            if ratios.len() < n {
                notes.push(ModalNote::ShortRatioList {
                    given: ratios.len(),
                    n_modes: n,
                    last,
                });
            }
            ModalDamping {
                ratios: (0..n)
                    .map(|i| ratios.get(i).copied().unwrap_or(last))
                    .collect(),
                rayleigh: None,
                notes,
            }
        }
        Damping::Rayleigh {
            ratio_1,
            ratio_2,
            frequency_1_hz,
            frequency_2_hz,
        } => {
            let wm = match frequency_1_hz {
                Some(f) => TAU * f,
                None => mode_omega(DampingReference::RayleighFirst)?,
            };
            let wn = match frequency_2_hz {
                Some(f) => TAU * f,
                None => mode_omega(DampingReference::RayleighSecond)?,
            };
            if (wn - wm).abs() <= 1e-9 * wn.abs().max(wm.abs()) {
                return Err(ModalError::CoincidentRayleighFrequencies {
                    frequency_2_hz: wn / TAU,
                });
            }
            let (a0, a1) = rayleigh_coefficients(wm, *ratio_1, wn, *ratio_2);
            ModalDamping {
                ratios: from_coefficients(a0, a1),
                rayleigh: Some((a0, a1)),
                notes,
            }
        }
        Damping::StiffnessProportional {
            ratio,
            frequency_hz,
        } => {
            // Seed 002 eq 8: C = (2ξ/ω) K.
            let w = match frequency_hz {
                Some(f) => TAU * f,
                None => mode_omega(DampingReference::StiffnessProportional)?,
            };
            let a1 = 2.0 * ratio / w;
            ModalDamping {
                ratios: from_coefficients(0.0, a1),
                rayleigh: Some((0.0, a1)),
                notes,
            }
        }
    };
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rayleigh_passes_through_both_points() {
        let (wm, wn) = (TAU * 3.1, TAU * 6.4);
        let (a0, a1) = rayleigh_coefficients(wm, 0.02, wn, 0.03);
        assert!((rayleigh_ratio(a0, a1, wm) - 0.02).abs() < 1e-15);
        assert!((rayleigh_ratio(a0, a1, wn) - 0.03).abs() < 1e-15);
        // Equal ratios: the classic a₀ = 2ξω_mω_n/(ω_m+ω_n), a₁ = 2ξ/(ω_m+ω_n).
        let (b0, b1) = rayleigh_coefficients(wm, 0.02, wn, 0.02);
        assert!((b0 - 0.04 * wm * wn / (wm + wn)).abs() < 1e-14 * b0);
        assert!((b1 - 0.04 / (wm + wn)).abs() < 1e-14 * b1);
    }

    #[test]
    fn a_default_frequency_needs_its_mode_and_the_two_must_differ() {
        let rayleigh = Damping::Rayleigh {
            ratio_1: 0.05,
            ratio_2: 0.05,
            frequency_1_hz: None,
            frequency_2_hz: None,
        };
        // One mode: the second Rayleigh frequency has no mode to default to.
        assert_eq!(
            modal_damping(&rayleigh, &[10.0]),
            Err(ModalError::NoModeForDamping {
                reference: DampingReference::RayleighSecond,
                mode: 2
            })
        );
        // A rigid-body first mode cannot give the stiffness reference.
        let stiff = Damping::StiffnessProportional {
            ratio: 0.02,
            frequency_hz: None,
        };
        assert!(matches!(
            modal_damping(&stiff, &[0.0, 5.0]),
            Err(ModalError::NoModeForDamping { mode: 1, .. })
        ));
        let same = Damping::Rayleigh {
            ratio_1: 0.02,
            ratio_2: 0.03,
            frequency_1_hz: Some(2.0),
            frequency_2_hz: Some(2.0),
        };
        assert_eq!(
            modal_damping(&same, &[10.0, 20.0]),
            Err(ModalError::CoincidentRayleighFrequencies {
                frequency_2_hz: TAU * 2.0 / TAU
            })
        );
    }

    #[test]
    fn a_short_ratio_list_repeats_its_last_value_with_a_note() {
        let d = modal_damping(
            &Damping::PerMode {
                ratios: vec![0.01, 0.03],
            },
            &[1.0, 2.0, 3.0, 4.0],
        )
        .unwrap();
        assert_eq!(d.ratios, [0.01, 0.03, 0.03, 0.03]);
        assert_eq!(
            d.notes,
            [ModalNote::ShortRatioList {
                given: 2,
                n_modes: 4,
                last: 0.03
            }]
        );
    }
}
