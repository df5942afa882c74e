//! Sperling ride index W (Wertungsziffer) as GB 5599-85 and UIC define it.
//!
//! For one sinusoidal component of amplitude A at frequency f
//! (seed 001 eq 9, seed 003 §3.5, seed 004 eq 7):
//!
//! W_i = 0.896 (A_i³ F(f_i) / f_i)^{1/10}, A_i in cm/s²,
//!
//! and the components combine as W = (Σ W_i¹⁰)^{1/10}. The seeds print the
//! same index in two forms: 0.896 with A in cm/s² (seeds 001, 003) and
//! 7.08 with A in g (seed 004; 0.896 · 981^{0.3} = 7.077). Seed 001 labels
//! A "m/s²" next to the 0.896 form, which would give W ≈ 0.7 for a typical
//! 0.5 m/s² body acceleration instead of the W ≈ 2.5 its results show: we
//! read it as cm/s². This module implements the cm/s² form, converting the
//! SI input (m/s²) by ×100; in m/s² the constant is 0.896 · 100^{0.3} = 3.57.
//!
//! F(f) is seed 001 Table 6 / seed 003 Table 4 (boundaries as seed 003):
//!
//! | direction | 0.5 < f ≤ f_a | f_a < f ≤ f_b | f > f_b |
//! |---|---|---|---|
//! | vertical (f_a = 5.9, f_b = 20 Hz) | 0.325 f² | 400/f² | 1 |
//! | lateral (f_a = 5.4, f_b = 26 Hz) | 0.8 f² | 650/f² | 1 |
//!
//! and F = 0 for f ≤ 0.5 Hz.
//!
//! **How A_i come from a time history** (the seeds do not say; this is the
//! implementation's definition, documented in `docs/model.md`): the record
//! (or each segment of `segment_s`, see [`SperlingOptions`]) has its mean
//! removed and is transformed without window or zero padding; each bin k of
//! the single-sided amplitude spectrum ([`super::spectrum`]) is one
//! component, A_k at f_k = k/T, summed for 0.5 Hz < f_k ≤ `f_max_hz`
//! (default 40 Hz). With segments, the index is the largest segment value.

use super::spectrum::amplitude_spectrum_up_to;
use super::{Direction, IndexError, check_fs, check_positive, check_signal};

/// Sperling's constant for A in cm/s² (seed 001 eq 9).
pub const SPERLING_CONSTANT_CM: f64 = 0.896;

/// Default upper frequency of the summation, Hz.
pub const DEFAULT_F_MAX_HZ: f64 = 40.0;

/// Frequency correction factor F(f) (seed 001 Table 6, seed 003 Table 4).
pub fn frequency_correction(f_hz: f64, direction: Direction) -> f64 {
    let (fa, ca, fb, cb) = match direction {
        Direction::Vertical => (5.9, 0.325, 20.0, 400.0),
        Direction::Lateral => (5.4, 0.8, 26.0, 650.0),
    };
    if f_hz.is_nan() || f_hz <= 0.5 {
        0.0
    } else if f_hz <= fa {
        ca * f_hz * f_hz
    } else if f_hz <= fb {
        cb / (f_hz * f_hz)
    } else {
        1.0
    }
}

/// W_i¹⁰ / 0.896¹⁰ = A³ F(f) / f of one component, A in cm/s².
fn tenth_power_sum_term(a_mps2: f64, f_hz: f64, direction: Direction) -> f64 {
    let f = frequency_correction(f_hz, direction);
    if f == 0.0 {
        return 0.0;
    }
    let a_cm = a_mps2.abs() * 100.0;
    a_cm * a_cm * a_cm * f / f_hz
}

/// W of one sinusoidal component of amplitude `a_mps2` (m/s², peak) at
/// `f_hz`: 0.896 (A³ F(f)/f)^{1/10}, A in cm/s². Zero where F(f) = 0.
pub fn component(a_mps2: f64, f_hz: f64, direction: Direction) -> f64 {
    SPERLING_CONSTANT_CM * tenth_power_sum_term(a_mps2, f_hz, direction).powf(0.1)
}

/// Combines component indices: W = (Σ W_i¹⁰)^{1/10} (seed 001 eq 9).
pub fn combine(components: &[f64]) -> f64 {
    components.iter().map(|w| w.powi(10)).sum::<f64>().powf(0.1)
}

/// Vibration sensation of a Sperling value (seed 003 Table 5, Sperling's
/// scale): the highest level not above `w`.
pub fn sensation(w: f64) -> &'static str {
    const LEVELS: [(f64, &str); 7] = [
        (1.0, "slight feeling"),
        (2.0, "obvious feeling"),
        (2.5, "not uncomfortable feeling"),
        (3.0, "uncomfortable feeling but bearable"),
        (3.25, "very uncomfortable feeling"),
        (
            3.5,
            "extremely uncomfortable feeling, not bearable for long",
        ),
        (4.0, "unpleasant and unhealthy to bear for a long time"),
    ];
    LEVELS
        .iter()
        .rev()
        .find(|(level, _)| w >= *level)
        .map_or("below slight feeling", |(_, name)| name)
}

/// How the spectrum of a record is taken.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SperlingOptions {
    /// Duration of the analysed segments, s. `None` (default): the whole
    /// record is one segment. With `Some(T)`, the record is cut into
    /// consecutive, non-overlapping segments of T (the incomplete last one
    /// is dropped) and the index is the largest segment index. Fixing T
    /// fixes the bin spacing 1/T, which makes W of a broadband signal
    /// independent of the record length (W ∝ (1/T)^{1/20} otherwise).
    pub segment_s: Option<f64>,
    /// Highest frequency summed, Hz (default 40; capped at the Nyquist
    /// frequency fs/2).
    pub f_max_hz: f64,
}

impl Default for SperlingOptions {
    fn default() -> Self {
        Self {
            segment_s: None,
            f_max_hz: DEFAULT_F_MAX_HZ,
        }
    }
}

/// The Sperling index of a record.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SperlingIndex {
    /// The index W (largest over segments).
    pub w: f64,
    /// Direction whose F(f) was used.
    pub direction: Direction,
    /// W of each segment, in time order.
    pub segments: Vec<f64>,
    /// Segment duration, s (the record duration without segmenting).
    pub segment_s: f64,
    /// Bin spacing of the spectrum, Hz.
    pub df_hz: f64,
    /// Highest frequency summed, Hz.
    pub f_max_hz: f64,
    /// Frequency of the bin that contributes most to W¹⁰ in the governing
    /// segment, Hz (0 when W = 0).
    pub dominant_frequency_hz: f64,
}

/// Sperling index of the acceleration `acc_mps2` (m/s²) sampled at `fs_hz`,
/// whole record, 0.5–40 Hz (see the module docs).
pub fn sperling(
    acc_mps2: &[f64],
    fs_hz: f64,
    direction: Direction,
) -> Result<SperlingIndex, IndexError> {
    sperling_with(acc_mps2, fs_hz, direction, &SperlingOptions::default())
}

/// Sperling index with explicit [`SperlingOptions`].
pub fn sperling_with(
    acc_mps2: &[f64],
    fs_hz: f64,
    direction: Direction,
    options: &SperlingOptions,
) -> Result<SperlingIndex, IndexError> {
    check_fs(fs_hz)?;
    check_positive("f_max_hz", options.f_max_hz)?;
    check_signal("acceleration", acc_mps2, 4)?;
    let seg_len = match options.segment_s {
        None => acc_mps2.len(),
        Some(t) => {
            check_positive("segment_s", t)?;
            let m = (t * fs_hz).round();
            if m < 4.0 || m > acc_mps2.len() as f64 {
                return Err(IndexError::TooShort {
                    what: "acceleration (one Sperling segment)",
                    len: acc_mps2.len(),
                    min: m.max(4.0) as usize,
                });
            }
            m as usize
        }
    };
    let f_max = options.f_max_hz.min(0.5 * fs_hz);
    let mut segments = Vec::new();
    let mut best = (f64::NEG_INFINITY, 0.0);
    let mut df_hz = 0.0;
    for seg in acc_mps2.chunks_exact(seg_len) {
        // Only the bins up to f_max enter the sum.
        let spec = amplitude_spectrum_up_to(seg, fs_hz, f_max)?;
        df_hz = spec.df_hz;
        let mut sum = 0.0;
        let mut peak = (0.0, 0.0);
        for (f, a) in spec.bins().filter(|&(f, _)| f <= f_max) {
            let term = tenth_power_sum_term(a, f, direction);
            sum += term;
            if term > peak.0 {
                peak = (term, f);
            }
        }
        let w = SPERLING_CONSTANT_CM * sum.powf(0.1);
        if w > best.0 {
            best = (w, peak.1);
        }
        segments.push(w);
    }
    Ok(SperlingIndex {
        w: best.0,
        direction,
        segments,
        segment_s: seg_len as f64 / fs_hz,
        df_hz,
        f_max_hz: f_max,
        dominant_frequency_hz: best.1,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn correction_matches_table_6_and_is_zero_below_half_hertz() {
        let v = Direction::Vertical;
        let l = Direction::Lateral;
        assert_eq!(frequency_correction(0.4, v), 0.0);
        assert_eq!(frequency_correction(0.5, l), 0.0);
        assert!((frequency_correction(2.0, v) - 1.3).abs() < 1e-12);
        assert!((frequency_correction(10.0, v) - 4.0).abs() < 1e-12);
        assert_eq!(frequency_correction(30.0, v), 1.0);
        assert!((frequency_correction(2.0, l) - 3.2).abs() < 1e-12);
        assert!((frequency_correction(10.0, l) - 6.5).abs() < 1e-12);
        assert_eq!(frequency_correction(30.0, l), 1.0);
    }

    #[test]
    fn g_form_and_si_form_are_the_same_index() {
        // Seed 004 eq 7: W = 7.08 (A³ F/f)^{1/10}, A in g (g = 9.81).
        let (a, f) = (0.5, 3.0);
        let w = component(a, f, Direction::Vertical);
        let g_form = 7.08
            * ((a / 9.81_f64).powi(3) * frequency_correction(f, Direction::Vertical) / f).powf(0.1);
        assert!((w - g_form).abs() / w < 1e-3, "{w} {g_form}");
    }

    #[test]
    fn sensation_levels_of_table_5() {
        assert_eq!(sensation(0.5), "below slight feeling");
        assert_eq!(sensation(2.0), "obvious feeling");
        assert_eq!(sensation(2.7), "not uncomfortable feeling");
        assert_eq!(
            sensation(5.0),
            "unpleasant and unhealthy to bear for a long time"
        );
    }

    #[test]
    fn bad_options_are_errors() {
        let x = vec![0.0; 100];
        let o = SperlingOptions {
            segment_s: Some(10.0),
            ..Default::default()
        };
        assert!(matches!(
            sperling_with(&x, 100.0, Direction::Vertical, &o),
            Err(IndexError::TooShort { .. })
        ));
        let o = SperlingOptions {
            f_max_hz: -1.0,
            ..Default::default()
        };
        assert!(matches!(
            sperling_with(&x, 100.0, Direction::Vertical, &o),
            Err(IndexError::Parameter { .. })
        ));
    }
}
