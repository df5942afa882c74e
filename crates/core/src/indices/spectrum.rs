//! Discrete Fourier transforms of sampled records (rustfft): the
//! single-sided amplitude spectrum used by the Sperling index, and the
//! frequency-domain application of a filter's frequency response used by
//! the ISO 2631-1 weightings and the bridge low-pass filter.
//!
//! A run filters many records of one length (two per deck point, two per
//! car), so the forward plans of the last few lengths are kept per thread
//! (`forward_plan`; a plan's twiddle factors cost as much as a transform),
//! the inverse transform reuses the forward plan (x = conj(F(conj X)) / N),
//! and two real records share one complex transform
//! (`apply_frequency_responses`).

use super::{IndexError, check_fs, check_signal};
use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};
use std::cell::RefCell;
use std::sync::Arc;

/// Smallest ratio of the smaller to the larger peak of two records that
/// share a transform ([`apply_frequency_responses`]): the smaller record's
/// values then carry a relative round-off of about 1e-16 / 1e-4.
pub(crate) const SHARED_PEAK_RATIO: f64 = 1e-4;

/// e-folds by which the slowest pole of a filter applied in the frequency
/// domain ([`apply_frequency_response`]) decays within the record's zero
/// padding. The part of the response beyond the padding wraps onto the
/// record's start; at e^{-14} ≈ 8·10⁻⁷ of the filter's state at the
/// record's end it moves the summary of the shipped cases and of the
/// sprung-mass benchmark by less than 10⁻⁸ relative from a padding of
/// e^{-36} (machine precision, 2.6 times as long: the ISO 2631-1
/// weighting's 0.4 Hz high-pass then needed 20 s of padding, now 7.9 s);
/// `iso2631::tests::padding_converges` and `filter::tests::padding_converges`
/// bound the difference on a record that ends in full motion.
pub(crate) const TAIL_E_FOLDS: f64 = 14.0;

/// How many forward plans (distinct lengths) a thread keeps.
const CACHED_PLANS: usize = 4;

/// A forward plan and its length.
type Plan = (usize, Arc<dyn Fft<f64>>);

thread_local! {
    /// The forward plans of the last lengths used on this thread, most
    /// recent last. A plan depends on its length only, so a cached plan
    /// gives the values a new one would (bit-identical, whatever the
    /// thread).
    static PLANS: RefCell<Vec<Plan>> = const { RefCell::new(Vec::new()) };
}

/// Largest work array (complex values) a thread keeps between transforms,
/// 32 MiB; larger ones are freed after use.
const KEPT_WORK_LEN: usize = 1 << 21;

/// A padded record and rustfft's scratch.
type Work = (Vec<Complex<f64>>, Vec<Complex<f64>>);

thread_local! {
    /// This thread's work arrays, kept between transforms: a run filters
    /// several records of one length, and fresh arrays of a few MB cost
    /// more in page faults than the transform itself (rustfft's `process`
    /// allocates its scratch on every call).
    static WORK: RefCell<Work> = const { RefCell::new((Vec::new(), Vec::new())) };
}

/// Runs `f` on this thread's work arrays: `len` zeros, and the scratch
/// for [`transform`].
fn with_work<R>(len: usize, f: impl FnOnce(&mut [Complex<f64>], &mut Vec<Complex<f64>>) -> R) -> R {
    WORK.with(|work| {
        let mut work = work.borrow_mut();
        let (buf, scratch) = &mut *work;
        buf.clear();
        buf.resize(len, Complex::new(0.0, 0.0));
        let r = f(buf, scratch);
        if buf.capacity() > KEPT_WORK_LEN {
            *buf = Vec::new();
        }
        if scratch.capacity() > KEPT_WORK_LEN {
            *scratch = Vec::new();
        }
        r
    })
}

/// The transform `fft` of `buf` in place, with `scratch` grown to its
/// need: the values of `fft.process(buf)` (which allocates the same
/// scratch afresh).
fn transform(fft: &dyn Fft<f64>, buf: &mut [Complex<f64>], scratch: &mut Vec<Complex<f64>>) {
    let need = fft.get_inplace_scratch_len();
    if scratch.len() < need {
        scratch.resize(need, Complex::new(0.0, 0.0));
    }
    fft.process_with_scratch(buf, &mut scratch[..need]);
}

/// The forward FFT plan of length `len`, from this thread's cache.
fn forward_plan(len: usize) -> Arc<dyn Fft<f64>> {
    PLANS.with(|plans| {
        let mut plans = plans.borrow_mut();
        if let Some(i) = plans.iter().position(|(l, _)| *l == len) {
            let entry = plans.remove(i);
            let plan = Arc::clone(&entry.1);
            plans.push(entry);
            return plan;
        }
        let plan = FftPlanner::new().plan_fft_forward(len);
        if plans.len() >= CACHED_PLANS {
            plans.remove(0);
        }
        plans.push((len, Arc::clone(&plan)));
        plan
    })
}

/// N times the inverse DFT of `buf` in place with the forward plan `fft`:
/// conj(F(conj X)). Only the real parts are needed by the callers that
/// pass `conj_out = false` (the last conjugation only negates the
/// imaginary parts).
fn inverse_unscaled(
    fft: &dyn Fft<f64>,
    buf: &mut [Complex<f64>],
    scratch: &mut Vec<Complex<f64>>,
    conj_out: bool,
) {
    for c in buf.iter_mut() {
        *c = c.conj();
    }
    transform(fft, buf, scratch);
    if conj_out {
        for c in buf.iter_mut() {
            *c = c.conj();
        }
    }
}

/// Single-sided amplitude spectrum of a real record: `amplitude[k]` is the
/// amplitude (peak, not r.m.s.) of the sinusoid at `k * df_hz`.
#[derive(Debug, Clone, PartialEq)]
pub struct AmplitudeSpectrum {
    /// Bin spacing 1/T, Hz, T = N/fs the record duration.
    pub df_hz: f64,
    /// Amplitude of each bin, in the unit of the signal; bin 0 (the mean)
    /// is zero because the mean is removed.
    pub amplitude: Vec<f64>,
}

impl AmplitudeSpectrum {
    /// Frequency of bin `k`, Hz.
    pub fn frequency_hz(&self, k: usize) -> f64 {
        k as f64 * self.df_hz
    }

    /// `(frequency_hz, amplitude)` of every bin.
    pub fn bins(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.amplitude
            .iter()
            .enumerate()
            .map(|(k, &a)| (self.frequency_hz(k), a))
    }
}

/// Single-sided amplitude spectrum of `x` sampled at `fs_hz`, after removing
/// its mean, with a rectangular window (no taper) and no zero padding:
///
/// A_k = 2 |X_k| / N for 0 < k < N/2, A_{N/2} = |X_{N/2}| / N (N even),
/// X_k = Σ_n x_n e^{-2πi kn/N}.
///
/// A sinusoid with an integer number of periods in the record appears in
/// one bin with its exact amplitude. Other frequencies leak into
/// neighbouring bins (no window is applied because a taper would also
/// spread bin-centred lines, see `docs/model.md`).
pub fn amplitude_spectrum(x: &[f64], fs_hz: f64) -> Result<AmplitudeSpectrum, IndexError> {
    check_fs(fs_hz)?;
    check_signal("signal", x, 2)?;
    let n = x.len();
    let mean = x.iter().sum::<f64>() / n as f64;
    if x.iter().all(|&v| v - mean == 0.0) {
        // A constant record (zeros: no lateral DOFs) has no spectrum.
        return Ok(AmplitudeSpectrum {
            df_hz: fs_hz / n as f64,
            amplitude: vec![0.0; n / 2 + 1],
        });
    }
    let half = n / 2;
    let scale = 2.0 / n as f64;
    let mut amplitude: Vec<f64> = with_work(n, |buf, scratch| {
        for (b, &v) in buf.iter_mut().zip(x) {
            b.re = v - mean;
        }
        transform(forward_plan(n).as_ref(), buf, scratch);
        buf[..=half].iter().map(|c| c.norm() * scale).collect()
    });
    amplitude[0] = 0.0;
    if n.is_multiple_of(2) {
        amplitude[half] *= 0.5;
    }
    Ok(AmplitudeSpectrum {
        df_hz: fs_hz / n as f64,
        amplitude,
    })
}

/// Smallest length >= `n` whose prime factors are 2, 3 and 5 (fast FFT
/// sizes).
pub(crate) fn fast_len(n: usize) -> usize {
    let mut m = n.max(1);
    loop {
        let mut r = m;
        for p in [2, 3, 5] {
            while r.is_multiple_of(p) {
                r /= p;
            }
        }
        if r == 1 {
            return m;
        }
        m += 1;
    }
}

/// Applies the frequency response `h(f_hz)` of a real linear filter to `x`
/// in the frequency domain, on a record zero-padded by at least `pad`
/// samples, and returns the first `x.len()` output samples.
///
/// With a causal `h` this is the response of the analogue filter started
/// from rest at the first sample, exact at every DFT bin (no bilinear
/// frequency warping), as long as the impulse response has decayed within
/// the padding (otherwise its tail wraps onto the start). Negative
/// frequencies use h(−f) = conj h(f); at the Nyquist bin the real part of
/// h is used so that the output stays real.
pub(crate) fn apply_frequency_response(
    x: &[f64],
    fs_hz: f64,
    pad: usize,
    h: impl Fn(f64) -> Complex<f64>,
) -> Vec<f64> {
    let n = x.len();
    if x.iter().all(|&v| v == 0.0) {
        // A linear filter's response to zeros (a lateral record of a car
        // without lateral DOFs): no transform needed.
        return vec![0.0; n];
    }
    let len = fast_len(n + pad);
    with_work(len, |buf, scratch| {
        for (b, &v) in buf.iter_mut().zip(x) {
            b.re = v;
        }
        let fft = forward_plan(len);
        transform(fft.as_ref(), buf, scratch);
        let df = fs_hz / len as f64;
        let half = len / 2;
        buf[0] *= h(0.0).re;
        for k in 1..=half {
            let hk = h(k as f64 * df);
            if 2 * k == len {
                buf[k] *= hk.re;
            } else {
                buf[k] *= hk;
                buf[len - k] *= hk.conj();
            }
        }
        inverse_unscaled(fft.as_ref(), buf, scratch, false);
        let scale = 1.0 / len as f64;
        buf[..n].iter().map(|c| c.re * scale).collect()
    })
}

/// [`apply_frequency_response`] of two real records at once, `hx` applied
/// to `x` and `hy` to `y`, in one complex transform of z = x + i y (half
/// the work of two calls; the values agree with two calls to round-off).
/// The spectra separate as X_k = (Z_k + conj Z_{N−k}) / 2 and
/// Y_k = (Z_k − conj Z_{N−k}) / 2i; the filtered spectra recombine as
/// W = H_x X + i H_y Y, whose inverse has the filtered x as real and the
/// filtered y as imaginary part (both filters real).
///
/// Records of different lengths are filtered one at a time (the transform
/// length, and with it the discretisation of a response that is not band
/// limited, depends on the record's length). The shared transform's
/// round-off is relative to the larger record, so records whose peaks
/// differ by more than [`SHARED_PEAK_RATIO`] (an all-zero lateral record,
/// noise beside a signal) are filtered one at a time too: each output then
/// keeps its own relative precision (an all-zero record stays exactly
/// zero, without a transform).
pub(crate) fn apply_frequency_responses(
    x: &[f64],
    y: &[f64],
    fs_hz: f64,
    pad: usize,
    hx: impl Fn(f64) -> Complex<f64>,
    hy: impl Fn(f64) -> Complex<f64>,
) -> (Vec<f64>, Vec<f64>) {
    let peak = |r: &[f64]| r.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let (px, py) = (peak(x), peak(y));
    let shared =
        x.len() == y.len() && px > 0.0 && py > 0.0 && px.min(py) >= SHARED_PEAK_RATIO * px.max(py);
    if !shared {
        return (
            apply_frequency_response(x, fs_hz, pad, hx),
            apply_frequency_response(y, fs_hz, pad, hy),
        );
    }
    let n = x.len();
    let len = fast_len(n + pad);
    with_work(len, |buf, scratch| {
        for ((b, &u), &v) in buf.iter_mut().zip(x).zip(y) {
            *b = Complex::new(u, v);
        }
        let fft = forward_plan(len);
        transform(fft.as_ref(), buf, scratch);
        let df = fs_hz / len as f64;
        let i = Complex::new(0.0, 1.0);
        // Bin 0 (and the Nyquist bin): X and Y are the real and imaginary
        // parts of Z; the real parts of the responses keep the outputs real.
        buf[0] = Complex::new(hx(0.0).re * buf[0].re, hy(0.0).re * buf[0].im);
        for k in 1..=len / 2 {
            let f = k as f64 * df;
            let (hxk, hyk) = (hx(f), hy(f));
            let m = len - k;
            if k == m {
                buf[k] = Complex::new(hxk.re * buf[k].re, hyk.re * buf[k].im);
                continue;
            }
            let (zk, zm) = (buf[k], buf[m].conj());
            let xk = (zk + zm) * 0.5;
            let yk = (zk - zm) * Complex::new(0.0, -0.5);
            buf[k] = hxk * xk + i * (hyk * yk);
            buf[m] = (hxk * xk).conj() + i * (hyk * yk).conj();
        }
        inverse_unscaled(fft.as_ref(), buf, scratch, true);
        let scale = 1.0 / len as f64;
        (
            buf[..n].iter().map(|c| c.re * scale).collect(),
            buf[..n].iter().map(|c| c.im * scale).collect(),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn bin_centred_sinusoid_has_its_amplitude_in_one_bin() {
        let (fs, n) = (100.0, 1000);
        let x: Vec<f64> = (0..n)
            .map(|i| 3.0 + 0.7 * (2.0 * PI * 2.5 * i as f64 / fs + 0.3).sin())
            .collect();
        let s = amplitude_spectrum(&x, fs).unwrap();
        assert!((s.df_hz - 0.1).abs() < 1e-15);
        let k = 25;
        assert!((s.amplitude[k] - 0.7).abs() < 1e-12);
        let rest: f64 = s
            .amplitude
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != k)
            .map(|(_, a)| a)
            .sum();
        assert!(rest < 1e-10, "leakage {rest}");
    }

    #[test]
    fn nyquist_bin_is_not_doubled() {
        let x: Vec<f64> = (0..64)
            .map(|i| if i % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let s = amplitude_spectrum(&x, 2.0).unwrap();
        assert!((s.amplitude[32] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn fast_len_is_5_smooth_and_minimal() {
        assert_eq!(fast_len(7), 8);
        assert_eq!(fast_len(1001), 1024);
        assert_eq!(fast_len(97), 100);
        assert_eq!(fast_len(0), 1);
    }

    #[test]
    fn unit_response_is_identity() {
        let x: Vec<f64> = (0..300).map(|i| ((i * 37) % 11) as f64 - 5.0).collect();
        let y = apply_frequency_response(&x, 50.0, 100, |_| Complex::new(1.0, 0.0));
        let err = x
            .iter()
            .zip(&y)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-12, "{err}");
    }

    #[test]
    fn a_pair_filters_like_two_single_records() {
        // Two records, two complex (causal, first-order low-pass)
        // responses: the shared transform against one transform per
        // record; agreement to round-off (1e-13 of the largest value).
        let x: Vec<f64> = (0..300).map(|i| ((i * 37) % 11) as f64 - 5.0).collect();
        let y: Vec<f64> = (0..300).map(|i| (0.3 * i as f64).sin() + 0.5).collect();
        let h1 = |f: f64| Complex::new(1.0, 0.0) / Complex::new(1.0, f / 3.0);
        let h2 = |f: f64| Complex::new(1.0, 0.0) / Complex::new(1.0, f / 7.0);
        let (px, py) = apply_frequency_responses(&x, &y, 50.0, 100, h1, h2);
        let sx = apply_frequency_response(&x, 50.0, 100, h1);
        let sy = apply_frequency_response(&y, 50.0, 100, h2);
        assert_eq!((px.len(), py.len()), (300, 300));
        // Records of different lengths: one at a time, the single values.
        let (_, short) = apply_frequency_responses(&x, &y[..257], 50.0, 100, h1, h2);
        assert_eq!(short, apply_frequency_response(&y[..257], 50.0, 100, h2));
        for (a, b) in [(&px, &sx), (&py, &sy)] {
            let scale = b.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            let err = a
                .iter()
                .zip(b)
                .map(|(u, v)| (u - v).abs())
                .fold(0.0, f64::max);
            assert!(err < 1e-13 * scale, "{err} of {scale}");
        }
    }

    #[test]
    fn a_zero_or_tiny_record_beside_a_signal_keeps_its_own_precision() {
        // An all-zero record stays exactly zero, and a record 1e-9 of the
        // other's size is filtered alone (bit-identical to a single call).
        let x: Vec<f64> = (0..300).map(|i| ((i * 37) % 11) as f64 - 5.0).collect();
        let tiny: Vec<f64> = x.iter().map(|v| 1e-9 * v.sin()).collect();
        let h = |f: f64| Complex::new(1.0, 0.0) / Complex::new(1.0, f / 3.0);
        let (_, zero) = apply_frequency_responses(&x, &[0.0; 300], 50.0, 100, h, h);
        assert!(zero.iter().all(|&v| v == 0.0));
        let (_, t) = apply_frequency_responses(&x, &tiny, 50.0, 100, h, h);
        assert_eq!(t, apply_frequency_response(&tiny, 50.0, 100, h));
    }

    #[test]
    fn a_cached_plan_gives_the_values_of_a_new_one() {
        // More lengths than the cache holds, then the first again: the
        // values are bit-identical to a freshly planned transform.
        let x: Vec<f64> = (0..120).map(|i| (0.7 * i as f64).cos()).collect();
        let fresh = |n: usize| {
            let mut b: Vec<Complex<f64>> = x[..n].iter().map(|&v| Complex::new(v, 0.0)).collect();
            FftPlanner::new().plan_fft_forward(n).process(&mut b);
            b
        };
        for n in [120, 100, 90, 81, 64, 120] {
            let mut b: Vec<Complex<f64>> = x[..n].iter().map(|&v| Complex::new(v, 0.0)).collect();
            forward_plan(n).process(&mut b);
            assert_eq!(b, fresh(n));
        }
    }

    #[test]
    fn errors_not_panics() {
        assert!(matches!(
            amplitude_spectrum(&[1.0], 10.0),
            Err(IndexError::TooShort { .. })
        ));
        assert!(matches!(
            amplitude_spectrum(&[1.0, f64::NAN], 10.0),
            Err(IndexError::NonFinite { index: 1, .. })
        ));
        assert!(matches!(
            amplitude_spectrum(&[1.0, 2.0], 0.0),
            Err(IndexError::SamplingRate { .. })
        ));
    }
}
