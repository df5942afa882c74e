//! ISO 2631-1:1997 whole-body vibration: frequency weightings W_k
//! (vertical) and W_d (horizontal), the weighted r.m.s. a_w, the crest
//! factor, the vibration dose value (VDV), the maximum transient vibration
//! value (MTVV) and the vibration total value a_v (seed 004 eq 8).
//!
//! The weightings follow ISO 2631-1:1997 Annex A (parameters Table A.2,
//! identical to ISO 8041 Table 3.1), with p = 2πi f:
//!
//! - band limiting: H_h = 1 / (1 + √2 ω₁/p + (ω₁/p)²),
//!   H_l = 1 / (1 + √2 p/ω₂ + (p/ω₂)²), f₁ = 0.4 Hz, f₂ = 100 Hz;
//! - acceleration–velocity transition:
//!   H_t = (1 + p/ω₃) / (1 + p/(Q₄ω₄) + (p/ω₄)²);
//! - upward step: H_s = (1 + p/(Q₅ω₅) + (p/ω₅)²) / (1 + p/(Q₆ω₆) + (p/ω₆)²) · (ω₅/ω₆)²;
//!
//! W_k: f₃ = f₄ = 12.5 Hz, Q₄ = 0.63, f₅ = 2.37 Hz, Q₅ = 0.91, f₆ = 3.35 Hz,
//! Q₆ = 0.91. W_d: f₃ = f₄ = 2.0 Hz, Q₄ = 0.63, no step (f₅ = f₆ = ∞).
//!
//! The weighting is applied exactly in the frequency domain (no bilinear
//! warping) on a zero-padded record, which equals the analogue filter
//! started from rest at the first sample ([`weighted`]).

use super::band_limit::BandLimitHighPass;
use super::spectrum::{TAIL_E_FOLDS, apply_frequency_response, apply_frequency_response_bins};
use super::{IndexError, check_fs, check_signal};
use rustfft::num_complex::Complex;
use std::f64::consts::{PI, SQRT_2};

/// ISO 2631-1 frequency weighting.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Hash,
    serde::Serialize,
    serde::Deserialize,
    schemars::JsonSchema,
)]
pub enum Weighting {
    /// W_k: vertical (z) acceleration, seated/standing/recumbent, for
    /// health, comfort and perception (ISO 2631-1 Table 1).
    Wk,
    /// W_d: horizontal (x, y) acceleration (ISO 2631-1 Table 1).
    Wd,
}

/// Parameters of one weighting (ISO 2631-1 Table A.2), Hz.
struct Params {
    f1: f64,
    f2: f64,
    f3: f64,
    f4: f64,
    q4: f64,
    /// Upward step (f₅, Q₅, f₆, Q₆), if any.
    step: Option<(f64, f64, f64, f64)>,
}

impl Weighting {
    fn params(self) -> Params {
        match self {
            Weighting::Wk => Params {
                f1: 0.4,
                f2: 100.0,
                f3: 12.5,
                f4: 12.5,
                q4: 0.63,
                step: Some((2.37, 0.91, 3.35, 0.91)),
            },
            Weighting::Wd => Params {
                f1: 0.4,
                f2: 100.0,
                f3: 2.0,
                f4: 2.0,
                q4: 0.63,
                step: None,
            },
        }
    }

    /// Name as printed in the standard (`W_k`, `W_d`).
    pub fn name(self) -> &'static str {
        match self {
            Weighting::Wk => "W_k",
            Weighting::Wd => "W_d",
        }
    }

    /// Complex frequency response H(2πi f) of the weighting (band limiting ×
    /// transition × step), ISO 2631-1 Annex A.
    ///
    /// Each factor is a ratio of polynomials of degree ≤ 2 in p = iω, so
    /// each polynomial is a + b p + c p² = (a − c ω²) + i b ω, and H is one
    /// complex division of the products: H_h = p² / (p² + √2 ω₁ p + ω₁²),
    /// H_l = ω₂² / (p² + √2 ω₂ p + ω₂²), H_t and H_s as in the module docs.
    /// (A run evaluates H at every bin of a transform of a few 10⁵ points.)
    pub fn response(self, f_hz: f64) -> Complex<f64> {
        let p = self.params();
        if f_hz == 0.0 {
            return Complex::new(0.0, 0.0); // the high-pass blocks DC
        }
        let w = 2.0 * PI * f_hz;
        let ang = |f: f64| 2.0 * PI * f;
        // a + b p + c p² at p = iω.
        let poly = |a: f64, b: f64, c: f64| Complex::new(a - c * w * w, b * w);
        let (w1, w2, w3, w4) = (ang(p.f1), ang(p.f2), ang(p.f3), ang(p.f4));
        let mut num = Complex::new(-w * w * w2 * w2, 0.0) * Complex::new(1.0, w / w3);
        let mut den = poly(w1 * w1, SQRT_2 * w1, 1.0)
            * poly(w2 * w2, SQRT_2 * w2, 1.0)
            * poly(1.0, 1.0 / (p.q4 * w4), 1.0 / (w4 * w4));
        if let Some((f5, q5, f6, q6)) = p.step {
            let (w5, w6) = (ang(f5), ang(f6));
            num = num * poly(1.0, 1.0 / (q5 * w5), 1.0 / (w5 * w5)) * (w5 / w6).powi(2);
            den *= poly(1.0, 1.0 / (q6 * w6), 1.0 / (w6 * w6));
        }
        num / den
    }

    /// Weighting factor |H(f)| (the quantity ISO 2631-1 Table 3 tabulates
    /// ×1000).
    pub fn factor(self, f_hz: f64) -> f64 {
        self.response(f_hz).norm()
    }

    /// Slowest decay rate of the weighting's impulse response, 1/s: that of
    /// the f₁ = 0.4 Hz band-limiting high-pass, ω₁/(2Q₁) = ω₁/√2.
    fn slowest_decay_per_s(self) -> f64 {
        2.0 * PI * self.params().f1 / SQRT_2
    }

    /// Zero padding, samples at `fs_hz`, for the impulse response to
    /// decay by e^{-TAIL_E_FOLDS} (7.9 s at e^{-14}): that of a transform
    /// of the whole weighting (the converged reference of the tests).
    fn pad(self, fs_hz: f64) -> usize {
        let tail_s = TAIL_E_FOLDS / self.slowest_decay_per_s();
        (tail_s * fs_hz).ceil() as usize
    }

    /// Slowest decay rate, 1/s, of the factors other than the band-limiting
    /// high-pass: the pole pairs of H_l (ω₂, Q = 1/√2), H_t (ω₄, Q₄) and
    /// H_s (ω₆, Q₆); a pair of 1 + p/(Qω) + (p/ω)² decays at ω/(2Q) if
    /// Q ≥ 1/2, else at its slower real root.
    fn slowest_fast_decay_per_s(self) -> f64 {
        let p = self.params();
        let decay = |f: f64, q: f64| {
            let w = 2.0 * PI * f;
            let a = 1.0 / (2.0 * q);
            if a <= 1.0 {
                w * a
            } else {
                w * (a - (a * a - 1.0).sqrt())
            }
        };
        let mut d = decay(p.f2, 1.0 / SQRT_2).min(decay(p.f4, p.q4));
        if let Some((_, _, f6, q6)) = p.step {
            d = d.min(decay(f6, q6));
        }
        d
    }

    /// Zero padding, samples at `fs_hz`, of the frequency-domain part of
    /// [`weighted`] (H/H_d, the high-pass H_d applied in the time domain):
    /// the fast factors' impulse response decays by e^{-TAIL_E_FOLDS}
    /// (1.2 s for W_k, 1.4 s for W_d), and so does what H_d's mismatch
    /// with the analogue high-pass leaves in H/H_d — a pole pair at the
    /// high-pass's poles (decay ω₁/√2) whose residue is (ω₁Δt)²/3 of the
    /// record's scale (the bilinear transform's Ω = ω(1 + (ωΔt)²/12 + …)
    /// with the corner prewarped), negligible at the solver's rates
    /// (ω₁Δt ≈ 10⁻³ at 2 kHz) and bounded here at any rate.
    fn split_pad(self, fs_hz: f64) -> usize {
        let fast_s = TAIL_E_FOLDS / self.slowest_fast_decay_per_s();
        let w1_dt = 2.0 * PI * self.params().f1 / fs_hz;
        let mismatch_s = (TAIL_E_FOLDS + (w1_dt * w1_dt / 3.0).ln()) / self.slowest_decay_per_s();
        (fast_s.max(mismatch_s) * fs_hz).ceil() as usize
    }

    /// H(f) / H_h(f) at f = 0: the gain of the other factors at rest (the
    /// upward step's (ω₅/ω₆)², 1 without a step).
    fn dc_gain_without_high_pass(self) -> f64 {
        match self.params().step {
            Some((f5, _, f6, _)) => (f5 / f6).powi(2),
            None => 1.0,
        }
    }
}

/// Largest weighting gain at the Nyquist frequency for which [`weighted`]
/// runs the high-pass in the time domain. The two ways differ in the
/// brick-wall ringing of a transform ahead of the record's start (the
/// time-domain filter starts from rest), which grows as the square of
/// that gain: measured 2·10⁻⁴ relative at 100 Hz (gain 0.25), 2.5·10⁻⁷ at
/// 500 Hz (8·10⁻³); below 10⁻³ (W_k sampled at ≥ 1 kHz, W_d at ≥ 0.6 kHz)
/// it is under the padding's own 10⁻⁸. Coarser records take the whole
/// weighting in the frequency domain.
const SPLIT_MAX_NYQUIST_GAIN: f64 = 1e-3;

/// The frequency-weighted acceleration a_w(t) (m/s²) of `acc_mps2` sampled
/// at `fs_hz`: the analogue weighting filter started from rest at the first
/// sample, evaluated exactly at every DFT bin of a record zero-padded long
/// enough for the impulse response to decay by e^{-14}
/// (`spectrum::TAIL_E_FOLDS`).
///
/// The 0.4 Hz band-limiting high-pass, whose slow decay would set that
/// padding (7.9 s), is run in the time domain as its bilinear transform
/// H_d (`band_limit`), causally from rest, and the transform applies
/// H(f)/H_d(f): their product is H at every bin, and the transform's
/// padding is that of the fast factors (1.2–1.4 s), a 4× shorter
/// transform on the sprung-mass benchmark. Equal to the whole weighting
/// on a long-padded transform within 10⁻⁹ of the record's scale
/// (`split_high_pass_equals_the_whole_transform`).
pub fn weighted(
    acc_mps2: &[f64],
    fs_hz: f64,
    weighting: Weighting,
) -> Result<Vec<f64>, IndexError> {
    check_fs(fs_hz)?;
    check_signal("acceleration", acc_mps2, 2)?;
    if weighting.factor(fs_hz / 2.0) > SPLIT_MAX_NYQUIST_GAIN {
        return Ok(apply_frequency_response(
            acc_mps2,
            fs_hz,
            weighting.pad(fs_hz),
            |f| weighting.response(f),
        ));
    }
    let hp = BandLimitHighPass::new(weighting.params().f1, fs_hz);
    let dc = Complex::new(weighting.dc_gain_without_high_pass() * hp.dc_ratio(), 0.0);
    let mut aw =
        apply_frequency_response_bins(acc_mps2, fs_hz, weighting.split_pad(fs_hz), |f, z| {
            if f == 0.0 {
                dc
            } else {
                weighting.response(f) / hp.response(z)
            }
        });
    hp.filter_in_place(&mut aw);
    Ok(aw)
}

/// Integration time of the running r.m.s. for the MTVV, s (ISO 2631-1
/// §6.3.1 recommends τ = 1 s).
pub const MTVV_TAU_S: f64 = 1.0;

/// Crest factor above which ISO 2631-1 §6.2.1 says the basic method may
/// underestimate the effect (additional methods, §6.3).
pub const CREST_FACTOR_BASIC_LIMIT: f64 = 9.0;

/// ISO 2631-1 evaluation of one acceleration record.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Iso2631Result {
    /// Weighting applied.
    pub weighting: Weighting,
    /// Frequency-weighted r.m.s. acceleration a_w over the record, m/s²
    /// (ISO 2631-1 eq 1).
    pub a_w_mps2: f64,
    /// Crest factor max|a_w(t)| / a_w (ISO 2631-1 §6.2.1).
    pub crest_factor: f64,
    /// Vibration dose value (∫ a_w⁴ dt)^{1/4}, m/s^1.75 (ISO 2631-1 eq 9).
    pub vdv_m_per_s1_75: f64,
    /// Maximum transient vibration value: the largest 1 s running r.m.s.
    /// of a_w (ISO 2631-1 eqs 7–8), m/s²; `None` for records shorter than
    /// 1 s.
    pub mtvv_mps2: Option<f64>,
    /// Largest |a_w(t)|, m/s².
    pub peak_weighted_mps2: f64,
    /// Largest |a(t)| of the unweighted input, m/s².
    pub max_abs_mps2: f64,
    /// Record duration N/fs, s.
    pub duration_s: f64,
    /// Whether the basic method suffices by ISO 2631-1 §6.3.3: crest factor
    /// ≤ 9, MTVV/a_w ≤ 1.5 and VDV/(a_w T^{1/4}) ≤ 1.75.
    pub basic_method_adequate: bool,
}

/// ISO 2631-1 evaluation of the acceleration `acc` (m/s²) sampled at
/// `fs_hz`, weighted with `weighting`.
pub fn iso2631(acc: &[f64], fs_hz: f64, weighting: Weighting) -> Result<Iso2631Result, IndexError> {
    let aw = weighted(acc, fs_hz, weighting)?;
    let max_abs = acc.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    from_weighted(&aw, fs_hz, weighting, max_abs)
}

/// ISO 2631-1 evaluation of the part `window` (sample indices) of the
/// record `acc` (m/s²): the whole record is weighted — the filter starts
/// from rest at its first sample, where the car is at rest — and a_w,
/// crest factor, VDV and MTVV are taken over the window. Weighting the
/// window alone would start the filter from rest at the window's start: a
/// transient of the 0.4 Hz band-limiting high-pass, which decays as
/// e^{−t ω₁/√2} (time constant 0.56 s), as long as a short span's window.
pub fn iso2631_window(
    acc: &[f64],
    window: std::ops::Range<usize>,
    fs_hz: f64,
    weighting: Weighting,
) -> Result<Iso2631Result, IndexError> {
    let aw = weighted(acc, fs_hz, weighting)?;
    let part = acc.get(window.clone()).unwrap_or(&[]);
    let max_abs = part.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    from_weighted(aw.get(window).unwrap_or(&[]), fs_hz, weighting, max_abs)
}

/// The ISO 2631-1 statistics of an already weighted record `aw` (m/s²);
/// `max_abs_mps2` is the unweighted peak, reported as is. Rectangle-rule
/// integrals with dt = 1/fs.
pub fn from_weighted(
    aw: &[f64],
    fs_hz: f64,
    weighting: Weighting,
    max_abs_mps2: f64,
) -> Result<Iso2631Result, IndexError> {
    check_fs(fs_hz)?;
    check_signal("weighted acceleration", aw, 1)?;
    let n = aw.len() as f64;
    let dt = 1.0 / fs_hz;
    let duration_s = n * dt;
    let sum2: f64 = aw.iter().map(|a| a * a).sum();
    let sum4: f64 = aw.iter().map(|a| (a * a) * (a * a)).sum();
    let a_w = (sum2 / n).sqrt();
    let peak = aw.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let crest_factor = if a_w > 0.0 { peak / a_w } else { 0.0 };
    let vdv = (sum4 * dt).powf(0.25);
    let mtvv = running_rms_max(aw, (MTVV_TAU_S * fs_hz).round() as usize);
    let ratio_ok = |num: f64, den: f64, lim: f64| den <= 0.0 || num / den <= lim;
    let basic_method_adequate = crest_factor <= CREST_FACTOR_BASIC_LIMIT
        && mtvv.is_none_or(|m| ratio_ok(m, a_w, 1.5))
        && ratio_ok(vdv, a_w * duration_s.powf(0.25), 1.75);
    Ok(Iso2631Result {
        weighting,
        a_w_mps2: a_w,
        crest_factor,
        vdv_m_per_s1_75: vdv,
        mtvv_mps2: mtvv,
        peak_weighted_mps2: peak,
        max_abs_mps2,
        duration_s,
        basic_method_adequate,
    })
}

/// Largest r.m.s. over `m` consecutive samples (linear integration, ISO
/// 2631-1 eq 7), windows entirely inside the record; `None` if shorter.
fn running_rms_max(x: &[f64], m: usize) -> Option<f64> {
    if m == 0 || x.len() < m {
        return None;
    }
    // Window sums recomputed from a compensated running sum: the add/
    // subtract recurrence alone drifts on long records.
    let mut sum: f64 = x[..m].iter().map(|v| v * v).sum();
    let mut best = sum;
    for i in m..x.len() {
        sum += x[i] * x[i] - x[i - m] * x[i - m];
        if i.is_multiple_of(m) {
            sum = x[i + 1 - m..=i].iter().map(|v| v * v).sum();
        }
        best = best.max(sum);
    }
    Some((best.max(0.0) / m as f64).sqrt())
}

/// Multiplying factors k of the vibration total value for comfort of a
/// seated person, seat surface (ISO 2631-1 §8.2.3): k_x = k_y = k_z = 1.
/// (Health, §7.2.3, uses k_x = k_y = 1.4.)
pub const COMFORT_K: [f64; 3] = [1.0, 1.0, 1.0];

/// Vibration total value a_v = (k_x² a_wx² + k_y² a_wy² + k_z² a_wz²)^{1/2}
/// (ISO 2631-1 eq 10; seed 004 eq 8 with k = 1), m/s².
pub fn vibration_total_value(a_w_xyz_mps2: [f64; 3], k: [f64; 3]) -> f64 {
    a_w_xyz_mps2
        .iter()
        .zip(k)
        .map(|(a, k)| (k * a) * (k * a))
        .sum::<f64>()
        .sqrt()
}

/// Likely comfort reaction in public transport (ISO 2631-1 Annex C.2.3)
/// for a weighted r.m.s. or total value, m/s². The standard's ranges
/// overlap; each is cut at its upper end (0.315, 0.63, 1, 1.6, 2.5).
pub fn comfort_reaction(a_mps2: f64) -> &'static str {
    match a_mps2 {
        a if a < 0.315 => "not uncomfortable",
        a if a < 0.63 => "a little uncomfortable",
        a if a < 1.0 => "fairly uncomfortable",
        a if a < 1.6 => "uncomfortable",
        a if a < 2.5 => "very uncomfortable",
        _ => "extremely uncomfortable",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn response_is_the_product_of_the_annex_a_factors() {
        // The one-division form against the four factors of ISO 2631-1
        // Annex A written as printed (H_h H_l H_t H_s, p = 2πi f), from
        // 0.01 Hz to 10 kHz and at negative frequencies (H(−f) = conj H(f)):
        // agreement to 1e-13 relative (round-off of either form).
        for w in [Weighting::Wk, Weighting::Wd] {
            let p = w.params();
            let om = |f: f64| 2.0 * PI * f;
            let one = Complex::new(1.0, 0.0);
            let printed = |f: f64| {
                let s = Complex::new(0.0, om(f));
                let (w1, w2, w3, w4) = (om(p.f1), om(p.f2), om(p.f3), om(p.f4));
                let hh = one / (one + SQRT_2 * w1 / s + (w1 / s) * (w1 / s));
                let hl = one / (one + SQRT_2 * s / w2 + (s / w2) * (s / w2));
                let ht = (one + s / w3) / (one + s / (p.q4 * w4) + (s / w4) * (s / w4));
                let hs = p.step.map_or(one, |(f5, q5, f6, q6)| {
                    let (w5, w6) = (om(f5), om(f6));
                    (one + s / (q5 * w5) + (s / w5) * (s / w5))
                        / (one + s / (q6 * w6) + (s / w6) * (s / w6))
                        * (w5 / w6).powi(2)
                });
                hh * hl * ht * hs
            };
            for i in 0..=120 {
                let f = 0.01 * 10f64.powf(i as f64 / 20.0);
                for f in [f, -f] {
                    let (a, b) = (w.response(f), printed(f));
                    assert!((a - b).norm() <= 1e-13 * b.norm(), "{f} Hz: {a} vs {b}");
                }
            }
            assert_eq!(w.response(0.0), Complex::new(0.0, 0.0));
        }
    }

    #[test]
    fn running_rms_of_a_burst() {
        let mut x = vec![0.0; 1000];
        for v in &mut x[300..500] {
            *v = 2.0;
        }
        let r = running_rms_max(&x, 100).unwrap();
        assert!((r - 2.0).abs() < 1e-12);
        assert_eq!(running_rms_max(&x[..50], 100), None);
    }

    #[test]
    fn total_value_with_unit_factors_is_euclidean() {
        assert!((vibration_total_value([3.0, 4.0, 12.0], COMFORT_K) - 13.0).abs() < 1e-12);
        let h = vibration_total_value([1.0, 0.0, 0.0], [1.4, 1.4, 1.0]);
        assert!((h - 1.4).abs() < 1e-12);
    }

    /// A record that ends in full motion and off its mean, the worst case
    /// for the tail that wraps onto the start: the sprung mass still
    /// oscillating when its record stops, 1.5 s at 2 kHz.
    fn record_ending_in_motion() -> Vec<f64> {
        (0..3000)
            .map(|i| {
                let t = i as f64 / 2000.0;
                0.8 + (2.0 * PI * 1.3 * t).sin() + 0.4 * (2.0 * PI * 7.0 * t + 0.3).cos()
            })
            .collect()
    }

    #[test]
    fn padding_converges() {
        // Convergence of the zero padding (spectrum::TAIL_E_FOLDS): the
        // indices of the default padding (e^{-14}) against a padding of
        // e^{-36} (the impulse response decayed to machine precision, the
        // converged value); tolerance 1e-6 relative (the summary's
        // equality criterion, 1000 times finer than 0.1 %).
        let x = record_ending_in_motion();
        let fs = 2000.0;
        for w in [Weighting::Wk, Weighting::Wd] {
            let max_abs = x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            let long_pad = (36.0 / w.slowest_decay_per_s() * fs).ceil() as usize;
            let converged = apply_frequency_response(&x, fs, long_pad, |f| w.response(f));
            let reference = from_weighted(&converged, fs, w, max_abs).unwrap();
            let r = iso2631(&x, fs, w).unwrap();
            let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
            for (name, a, b) in [
                ("a_w", r.a_w_mps2, reference.a_w_mps2),
                ("crest", r.crest_factor, reference.crest_factor),
                ("VDV", r.vdv_m_per_s1_75, reference.vdv_m_per_s1_75),
                ("MTVV", r.mtvv_mps2.unwrap(), reference.mtvv_mps2.unwrap()),
                ("peak", r.peak_weighted_mps2, reference.peak_weighted_mps2),
            ] {
                assert!(rel(a, b) < 1e-6, "{w:?} {name}: {a} vs {b}");
            }
        }
    }

    #[test]
    fn split_high_pass_equals_the_whole_transform() {
        // `weighted` against the whole weighting on a transform padded for
        // e^{-36} (the converged reference), at rates from 100 Hz (the
        // whole transform: W_k's gain at 50 Hz is 0.25) to the sprung
        // mass's 25.6 kHz (the split), on records that start off zero, end
        // in full motion and off their mean, with content up to 300 Hz.
        // Tolerances: the split's samples within 1e-7 of the reference's
        // peak and its indices within 1e-8 relative (measured: 5.5e-8 and
        // 6e-9; the summary's equality criterion is 1e-6), and never
        // further from the reference than the whole weighting padded for
        // e^{-14} (the summary's former rule, 5e-8..4e-7 here).
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
        for fs in [100.0, 500.0, 1923.0, 25_600.0] {
            let n = (1.5 * fs) as usize;
            let x: Vec<f64> = (0..n)
                .map(|i| {
                    let t = i as f64 / fs;
                    let hf = if fs > 700.0 {
                        0.2 * (2.0 * PI * 300.0 * t).sin()
                    } else {
                        0.0
                    };
                    0.8 + (2.0 * PI * 1.3 * t).sin() + 0.4 * (2.0 * PI * 7.0 * t + 0.3).cos() + hf
                })
                .collect();
            let max_abs = x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            for w in [Weighting::Wk, Weighting::Wd] {
                let long_pad = (36.0 / w.slowest_decay_per_s() * fs).ceil() as usize;
                let reference = apply_frequency_response(&x, fs, long_pad, |f| w.response(f));
                let former = apply_frequency_response(&x, fs, w.pad(fs), |f| w.response(f));
                let split = weighted(&x, fs, w).unwrap();
                let peak = reference.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
                let worst = |y: &[f64]| {
                    y.iter()
                        .zip(&reference)
                        .map(|(a, b)| (a - b).abs())
                        .fold(0.0_f64, f64::max)
                };
                let is_split = w.factor(fs / 2.0) <= SPLIT_MAX_NYQUIST_GAIN;
                assert_eq!(is_split, fs > 1000.0, "{w:?} at {fs} Hz");
                assert!(worst(&split) <= worst(&former), "{w:?} at {fs} Hz");
                if is_split {
                    assert!(
                        worst(&split) < 1e-7 * peak,
                        "{w:?} at {fs} Hz: {}",
                        worst(&split)
                    );
                }
                let r = from_weighted(&split, fs, w, max_abs).unwrap();
                let c = from_weighted(&reference, fs, w, max_abs).unwrap();
                let tol = if is_split { 1e-8 } else { 1e-5 };
                for (name, a, b) in [
                    ("a_w", r.a_w_mps2, c.a_w_mps2),
                    ("VDV", r.vdv_m_per_s1_75, c.vdv_m_per_s1_75),
                    ("MTVV", r.mtvv_mps2.unwrap(), c.mtvv_mps2.unwrap()),
                    ("peak", r.peak_weighted_mps2, c.peak_weighted_mps2),
                ] {
                    assert!(rel(a, b) < tol, "{w:?} at {fs} Hz {name}: {a} vs {b}");
                }
            }
        }
    }

    #[test]
    fn weighting_has_unit_gain_nowhere_above_the_table_peak() {
        // W_k peaks near 6 Hz at 1.054 (Table 3), W_d near 1 Hz at 1.011.
        let max = |w: Weighting| {
            (1..4000)
                .map(|i| w.factor(i as f64 * 0.025))
                .fold(0.0, f64::max)
        };
        assert!((max(Weighting::Wk) - 1.055).abs() < 0.005);
        assert!((max(Weighting::Wd) - 1.012).abs() < 0.005);
    }
}
