//! ISO 8608 / GB/T 7031 road-roughness spectrum (seed 001 eq 3 and Table 4).
//!
//! G_d(n) = G_d(n0) · (n / n0)^(−w), with n the spatial frequency in
//! **cycle/m**, n0 = 0.1 cycle/m, G_d in **m²/(cycle/m) = m³**, one-sided
//! (σ² = ∫₀^∞ G_d dn), w = 2. This is the ISO 8608 definition; seed 004
//! eq 6 prints a garbled mixture of this law and the Lee–Kim form (with the
//! ratio inverted), so it is not followed.

use super::synthesis::OneSidedPsd;
use serde::Deserialize;

/// ISO 8608 road class (geometric mean of the class's G_d(n0)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, schemars::JsonSchema)]
pub enum IsoClass {
    /// G_d(n0) = 16e-6 m³ (very good).
    A,
    /// 64e-6 m³ (good).
    B,
    /// 256e-6 m³ (average).
    C,
    /// 1024e-6 m³ (poor).
    D,
    /// 4096e-6 m³ (very poor).
    E,
    /// 16384e-6 m³.
    F,
    /// 65536e-6 m³.
    G,
    /// 262144e-6 m³.
    H,
}

/// Reference spatial frequency n0, cycle/m (ISO 8608).
pub const N0_CYCLE_PER_M: f64 = 0.1;

/// G_d(n0) of a class, m³: the geometric mean of the class range (ISO 8608
/// Table; seed 001 Table 4 prints the same values in 10⁻⁶ m²/m⁻¹).
pub fn class_gd_n0_m3(class: IsoClass) -> f64 {
    let micro = match class {
        IsoClass::A => 16.0,
        IsoClass::B => 64.0,
        IsoClass::C => 256.0,
        IsoClass::D => 1024.0,
        IsoClass::E => 4096.0,
        IsoClass::F => 16384.0,
        IsoClass::G => 65536.0,
        IsoClass::H => 262144.0,
    };
    micro * 1e-6
}

/// The ISO 8608 displacement PSD.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Iso8608 {
    /// G_d(n0), m³.
    pub gd_n0_m3: f64,
    /// Waviness w (2 in ISO 8608's classification).
    pub waviness: f64,
}

impl OneSidedPsd for Iso8608 {
    fn psd(&self, n_cycle_per_m: f64) -> f64 {
        let r = n_cycle_per_m / N0_CYCLE_PER_M;
        // powi for the usual w = 2 (exact and faster than powf).
        let p = if self.waviness == 2.0 {
            r.powi(-2)
        } else {
            r.powf(-self.waviness)
        };
        self.gd_n0_m3 * p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn class_levels_quadruple_and_psd_passes_through_n0() {
        let a = class_gd_n0_m3(IsoClass::A);
        assert_eq!(a, 16e-6);
        assert_eq!(class_gd_n0_m3(IsoClass::H) / a, 4f64.powi(7));
        let p = Iso8608 {
            gd_n0_m3: a,
            waviness: 2.0,
        };
        assert_eq!(p.psd(0.1), a);
        assert!((p.psd(1.0) - a / 100.0).abs() < 1e-20);
    }
}
