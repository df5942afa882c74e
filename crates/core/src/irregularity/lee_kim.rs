//! The Lee–Kim measured monorail spectrum (Lee, Kawatani & Kim 2006, J.
//! Sound Vib. 294; seed 001 eq 6, seed 003 §2.4).
//!
//! S(Ω) = α / (Ωⁿ + βⁿ), one coefficient set per tyre family.
//!
//! **Units read.** Seed 003 gives Ω in cycle/m; neither seed states the unit
//! of S. We read S in **cm²/(cycle/m)**, one-sided: with the seeds'
//! coefficients σ ≈ 0.7 mm for the running surface, so a 500 m sample spans
//! about ±2 mm, the range seed 001 §2.3 reports. Reading S in m² would give
//! σ ≈ 70 mm, in mm² σ ≈ 0.07 mm. Seed 001 calls Ω "angular" (rad/m); that
//! reading is available as `frequency_unit = "rad/m"` (same variance, the
//! spectrum's corner moved from 0.35 cycle/m to 0.35 rad/m).

use super::synthesis::OneSidedPsd;
use serde::Deserialize;
use std::f64::consts::TAU;

/// Frequency variable of the Lee–Kim formula.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, schemars::JsonSchema)]
pub enum FrequencyUnit {
    /// Ω in cycle/m and S in cm²/(cycle/m) (seed 003, the default).
    #[default]
    #[serde(rename = "cycle/m")]
    CyclePerM,
    /// Ω in rad/m and S in cm²/(rad/m) (seed 001 calls Ω "angular").
    #[serde(rename = "rad/m")]
    RadPerM,
}

/// Coefficients of one tyre family.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeeKim {
    /// α, cm²·(unit of Ω)^(n−1).
    pub alpha_cm2: f64,
    /// β, in the unit of Ω.
    pub beta: f64,
    /// n.
    pub exponent: f64,
    /// Unit of Ω (and of the PSD's denominator).
    pub unit: FrequencyUnit,
}

/// Seed coefficients (α, β, n) of the running (traveling) tyres.
pub const RUNNING: (f64, f64, f64) = (0.0005, 0.35, 3.00);
/// Seed coefficients of the guide (steering) tyres.
pub const GUIDE: (f64, f64, f64) = (0.0006, 0.50, 2.80);
/// Seed coefficients of the stabilizing tyres.
pub const STABILIZING: (f64, f64, f64) = (0.0006, 0.50, 2.60);

impl LeeKim {
    /// The spectrum of coefficients (α, β, n) in `unit` (e.g. [`RUNNING`]).
    pub fn from_coefficients(
        (alpha_cm2, beta, exponent): (f64, f64, f64),
        unit: FrequencyUnit,
    ) -> LeeKim {
        LeeKim {
            alpha_cm2,
            beta,
            exponent,
            unit,
        }
    }

    /// S(Ω) in the paper's units, cm²/(unit of Ω).
    pub fn paper_psd(&self, omega: f64) -> f64 {
        self.alpha_cm2 / (omega.powf(self.exponent) + self.beta.powf(self.exponent))
    }
}

impl OneSidedPsd for LeeKim {
    fn psd(&self, n_cycle_per_m: f64) -> f64 {
        const CM2_TO_M2: f64 = 1e-4;
        match self.unit {
            FrequencyUnit::CyclePerM => CM2_TO_M2 * self.paper_psd(n_cycle_per_m),
            // G(n) dn = S(Ω) dΩ with Ω = 2πn.
            FrequencyUnit::RadPerM => CM2_TO_M2 * TAU * self.paper_psd(TAU * n_cycle_per_m),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::irregularity::synthesis::integrate_psd;

    #[test]
    fn variance_matches_closed_form_and_is_unit_invariant() {
        // ∫₀^∞ dΩ/(Ω³+β³) = 2π/(3√3 β²).
        let c = LeeKim::from_coefficients(RUNNING, FrequencyUnit::CyclePerM);
        let exact = 1e-4 * 0.0005 * TAU / (3.0 * 3f64.sqrt() * 0.35 * 0.35);
        let num = integrate_psd(&c, 1e-9, 1e4);
        assert!((num / exact - 1.0).abs() < 1e-6, "{num} vs {exact}");
        let r = LeeKim::from_coefficients(RUNNING, FrequencyUnit::RadPerM);
        let num_r = integrate_psd(&r, 1e-9 / TAU, 1e4 / TAU);
        assert!((num_r / exact - 1.0).abs() < 1e-6, "{num_r} vs {exact}");
    }
}
