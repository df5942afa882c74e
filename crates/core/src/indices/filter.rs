//! Low-pass filter for bridge accelerations, applied before their peak is
//! judged against the deck-acceleration limit (a run always filters; the
//! raw peaks are reported beside the filtered ones).
//!
//! EN 1990:2002/A1:2005 A2.4.4.2.1(4) judges the peak deck acceleration
//! "considering frequencies up to the greater of 30 Hz, 1.5 times the
//! frequency of the fundamental mode of the member and the frequency of the
//! third mode": [`bridge_acceleration_cutoff_hz`]. TB 10002-2017, the source
//! of the 3.5 m/s² limit the seeds use, does not state a cut-off in the
//! seeds; we adopt the Eurocode rule, simplified in the run summary
//! (`simulate::summary`): f₁ is the lowest retained mode of the whole
//! bridge, no f₃ is passed, and the cut-off is kept below 0.45 f_s.
//!
//! The filter is a zero-phase Butterworth of order n: gain
//! G(f) = 1/√(1 + (f/f_c)^{2n}) (−3 dB at f_c), no phase shift, applied in
//! the frequency domain on a zero-padded record (an offline filter; the
//! record's ends are taken as followed and preceded by zeros).

use super::spectrum::{TAIL_E_FOLDS, apply_frequency_response};
use super::{IndexError, check_fs, check_positive, check_signal};
use rustfft::num_complex::Complex;
use std::f64::consts::PI;

/// Minimum cut-off of EN 1990 A2.4.4.2.1(4), Hz.
pub const MIN_BRIDGE_CUTOFF_HZ: f64 = 30.0;

/// Default filter order.
pub const DEFAULT_ORDER: u32 = 4;

/// Cut-off for bridge deck accelerations (EN 1990 A2.4.4.2.1(4)):
/// max(30 Hz, 1.5 f₁, f₃), f₁ the fundamental and f₃ the third frequency of
/// the member where known.
pub fn bridge_acceleration_cutoff_hz(f1_hz: Option<f64>, f3_hz: Option<f64>) -> f64 {
    let mut fc = MIN_BRIDGE_CUTOFF_HZ;
    if let Some(f1) = f1_hz.filter(|f| f.is_finite()) {
        fc = fc.max(1.5 * f1);
    }
    if let Some(f3) = f3_hz.filter(|f| f.is_finite()) {
        fc = fc.max(f3);
    }
    fc
}

/// Gain of the zero-phase Butterworth low-pass of `order` at `f_hz`.
pub fn low_pass_gain(f_hz: f64, cutoff_hz: f64, order: u32) -> f64 {
    1.0 / (1.0 + (f_hz / cutoff_hz).abs().powi(2 * order as i32)).sqrt()
}

/// `x` sampled at `fs_hz`, low-pass filtered with zero phase (gain
/// [`low_pass_gain`]). A cut-off at or above the Nyquist frequency still
/// applies its gain to the bins below it.
pub fn low_pass(x: &[f64], fs_hz: f64, cutoff_hz: f64, order: u32) -> Result<Vec<f64>, IndexError> {
    let pad = low_pass_pad(fs_hz, cutoff_hz, order)?;
    check_signal("history", x, 2)?;
    Ok(apply_frequency_response(x, fs_hz, pad, |f| {
        Complex::new(low_pass_gain(f, cutoff_hz, order), 0.0)
    }))
}

/// [`low_pass`] of two records sampled at the same rate (a deck point's
/// vertical and lateral accelerations): the values of two [`low_pass`]
/// calls, each record transformed alone (real-input transforms cost what
/// one shared complex transform of the pair did, and each record keeps
/// its own relative precision).
#[allow(clippy::type_complexity)]
pub fn low_pass_two(
    x: &[f64],
    y: &[f64],
    fs_hz: f64,
    cutoff_hz: f64,
    order: u32,
) -> (Result<Vec<f64>, IndexError>, Result<Vec<f64>, IndexError>) {
    (
        low_pass(x, fs_hz, cutoff_hz, order),
        low_pass(y, fs_hz, cutoff_hz, order),
    )
}

/// Checks the filter parameters and returns the zero padding: the slowest
/// pole of a Butterworth of order n decays at ω_c sin(π/2n); pad for
/// e^{-TAIL_E_FOLDS} on each side of the two-sided response.
fn low_pass_pad(fs_hz: f64, cutoff_hz: f64, order: u32) -> Result<usize, IndexError> {
    check_fs(fs_hz)?;
    check_positive("cutoff_hz", cutoff_hz)?;
    if order == 0 {
        return Err(IndexError::Parameter {
            name: "order",
            value: 0.0,
            allowed: "must be at least 1",
        });
    }
    let decay = 2.0 * PI * cutoff_hz * (PI / (2.0 * order as f64)).sin();
    Ok((2.0 * TAIL_E_FOLDS / decay * fs_hz).ceil() as usize)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cutoff_rule_of_en_1990() {
        assert_eq!(bridge_acceleration_cutoff_hz(None, None), 30.0);
        assert_eq!(bridge_acceleration_cutoff_hz(Some(25.0), None), 37.5);
        assert_eq!(bridge_acceleration_cutoff_hz(Some(5.0), Some(42.0)), 42.0);
    }

    #[test]
    fn padding_converges() {
        // Convergence of the zero padding (spectrum::TAIL_E_FOLDS) on a
        // record that ends in full motion: the default padding (e^{-14} on
        // each side) against e^{-36} (converged); tolerance 1e-6 of the
        // peak, 1000 times finer than 0.1 %.
        let x: Vec<f64> = (0..3000)
            .map(|i| {
                let t = i as f64 / 2000.0;
                0.8 + (2.0 * PI * 13.0 * t).sin() + 0.4 * (2.0 * PI * 70.0 * t + 0.3).cos()
            })
            .collect();
        let (fs, fc, order) = (2000.0, 30.0, DEFAULT_ORDER);
        let decay = 2.0 * PI * fc * (PI / (2.0 * order as f64)).sin();
        let long_pad = (2.0 * 36.0 / decay * fs).ceil() as usize;
        let converged = apply_frequency_response(&x, fs, long_pad, |f| {
            Complex::new(low_pass_gain(f, fc, order), 0.0)
        });
        let y = low_pass(&x, fs, fc, order).unwrap();
        let peak = converged.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let err = y
            .iter()
            .zip(&converged)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-6 * peak, "{err:e} of peak {peak}");
    }

    #[test]
    fn bad_parameters_are_errors() {
        let x = [0.0; 10];
        assert!(low_pass(&x, 100.0, 0.0, 4).is_err());
        assert!(low_pass(&x, 100.0, 10.0, 0).is_err());
        assert!(low_pass(&x, -1.0, 10.0, 4).is_err());
    }
}
