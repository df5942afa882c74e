//! Discrete Fourier transforms of sampled records (rustfft): the
//! single-sided amplitude spectrum used by the Sperling index, and the
//! frequency-domain application of a filter's frequency response used by
//! the ISO 2631-1 weightings and the bridge low-pass filter.
//!
//! Every record is real. A real record x of even length N is transformed
//! as the complex record z_n = x_{2n} + i x_{2n+1} of M = N/2 (half the
//! work and memory of a complex transform of N), whose transform Z gives
//! the non-negative frequencies of x (the negative ones are their
//! conjugates) as
//!
//! X_k = E_k + W^k O_k, E_k = (Z_k + conj Z_{M−k}) / 2,
//! O_k = (Z_k − conj Z_{M−k}) / 2i, W = e^{−2πi/N}, k = 0..M (Z_M = Z_0),
//!
//! E and O being the transforms of the even and odd samples (the
//! decimation in time of the radix-2 FFT). The inverse of a Hermitian
//! spectrum Y runs the same steps backwards: Z'_k = (Y_k + conj Y_{M−k}) +
//! i (Y_k − conj Y_{M−k}) W^{−k}, then N y_{2n} + i N y_{2n+1} is the
//! unscaled inverse transform of Z', taken with the forward plan as
//! conj(F(conj Z')). So one length needs one plan, of M (a plan's twiddle
//! factors cost as much as a transform), and the table W^k. A run filters
//! many records of one length (two per deck point, two per car), so the
//! plans of the last few lengths are kept per thread (`real_plan`), and so
//! are the work arrays (`with_work`). Records of odd length (the Sperling
//! spectrum takes a record as it is) get a complex transform of N.

use super::{IndexError, check_fs, check_signal};
use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};
use std::cell::RefCell;
use std::sync::Arc;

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

/// How many lengths a thread keeps the plans of.
const CACHED_PLANS: usize = 4;

/// The transform of real records of one length N: for even N the forward
/// complex plan of N/2 and the twiddles W^k = e^{−2πik/N}, k = 0..=N/2;
/// for odd N the complex plan of N (no twiddles).
#[derive(Clone)]
struct RealPlan {
    len: usize,
    fft: Arc<dyn Fft<f64>>,
    twiddles: Arc<[Complex<f64>]>,
}

thread_local! {
    /// The plans of the last lengths used on this thread, most recent
    /// last. A plan depends on its length only, so a cached plan gives the
    /// values a new one would (bit-identical, whatever the thread).
    static PLANS: RefCell<Vec<RealPlan>> = const { RefCell::new(Vec::new()) };
}

/// The plan of real records of length `len`, from this thread's cache.
fn real_plan(len: usize) -> RealPlan {
    PLANS.with(|cache| {
        let mut cache = cache.borrow_mut();
        if let Some(i) = cache.iter().position(|p| p.len == len) {
            let entry = cache.remove(i);
            cache.push(entry.clone());
            return entry;
        }
        let plan = if len.is_multiple_of(2) {
            let m = len / 2;
            RealPlan {
                len,
                fft: FftPlanner::new().plan_fft_forward(m),
                twiddles: twiddles(len).into(),
            }
        } else {
            RealPlan {
                len,
                fft: FftPlanner::new().plan_fft_forward(len),
                twiddles: Arc::from([]),
            }
        };
        if cache.len() >= CACHED_PLANS {
            cache.remove(0);
        }
        cache.push(plan.clone());
        plan
    })
}

/// W^k = e^{−2πik/N} for k = 0..=N/2 (N even). The angles of the first
/// eighth of the circle (k ≤ N/8) come from `sin_cos` of their own exact
/// argument (no error growth with k); the rest are their images under the
/// exact symmetries W^{M−k} = −conj W^k and, for even M = N/2,
/// W^{M/2−k} = −i conj W^k (a swap and sign changes of the components),
/// a quarter of the `sin_cos` calls, which were a plan's largest cost.
fn twiddles(len: usize) -> Vec<Complex<f64>> {
    let m = len / 2;
    let mut w = vec![Complex::new(0.0, 0.0); m + 1];
    let exact = |k: usize| {
        let (s, c) = (-2.0 * std::f64::consts::PI * k as f64 / len as f64).sin_cos();
        Complex::new(c, s)
    };
    let half = m / 2;
    if m.is_multiple_of(2) {
        for (k, v) in w.iter_mut().enumerate().take(half / 2 + 1) {
            *v = exact(k);
        }
        for k in half / 2 + 1..=half {
            let v = w[half - k];
            w[k] = Complex::new(-v.im, -v.re);
        }
    } else {
        for (k, v) in w.iter_mut().enumerate().take(half + 1) {
            *v = exact(k);
        }
    }
    for k in half + 1..=m {
        w[k] = -w[m - k].conj();
    }
    w
}

/// Largest work array (complex values) a thread keeps between transforms,
/// 32 MiB; larger ones are freed after use.
const KEPT_WORK_LEN: usize = 1 << 21;

/// A packed record and rustfft's scratch.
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

/// Packs the real record `x` into `z` (z_n = x_{2n} + i x_{2n+1}; the rest
/// of `z` stays zero: the zero padding) and transforms it.
fn forward_packed(
    plan: &RealPlan,
    x: &[f64],
    z: &mut [Complex<f64>],
    scratch: &mut Vec<Complex<f64>>,
) {
    for (c, pair) in z.iter_mut().zip(x.chunks(2)) {
        *c = Complex::new(pair[0], pair.get(1).copied().unwrap_or(0.0));
    }
    transform(plan.fft.as_ref(), z, scratch);
}

/// X_k and X_{M−k} of the real record from its packed transform's Z_k and
/// Z_{M−k} (module docs), 0 < k < M.
fn unpack(
    z_k: Complex<f64>,
    z_j: Complex<f64>,
    w_k: Complex<f64>,
    w_j: Complex<f64>,
) -> [Complex<f64>; 2] {
    let half_i = Complex::new(0.0, -0.5);
    let (e_k, o_k) = ((z_k + z_j.conj()) * 0.5, (z_k - z_j.conj()) * half_i);
    let (e_j, o_j) = ((z_j + z_k.conj()) * 0.5, (z_j - z_k.conj()) * half_i);
    [e_k + w_k * o_k, e_j + w_j * o_j]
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
    let plan = real_plan(n);
    let centred: Vec<f64> = x.iter().map(|&v| v - mean).collect();
    let mut amplitude: Vec<f64> = if n.is_multiple_of(2) {
        with_work(half, |z, scratch| {
            forward_packed(&plan, &centred, z, scratch);
            let w = &plan.twiddles;
            let mut a = vec![0.0; half + 1];
            a[half] = (z[0].re - z[0].im).abs() * scale;
            for k in 1..=half / 2 {
                let j = half - k;
                let [x_k, x_j] = unpack(z[k], z[j], w[k], w[j]);
                a[k] = x_k.norm() * scale;
                a[j] = x_j.norm() * scale;
            }
            a
        })
    } else {
        with_work(n, |buf, scratch| {
            for (b, &v) in buf.iter_mut().zip(&centred) {
                b.re = v;
            }
            transform(plan.fft.as_ref(), buf, scratch);
            buf[..=half].iter().map(|c| c.norm() * scale).collect()
        })
    };
    amplitude[0] = 0.0;
    if n.is_multiple_of(2) {
        amplitude[half] *= 0.5;
    }
    Ok(AmplitudeSpectrum {
        df_hz: fs_hz / n as f64,
        amplitude,
    })
}

/// [`amplitude_spectrum`] of the bins at or below `f_max_hz` only (bins
/// k with k·df ≤ f_max, as [`AmplitudeSpectrum::bins`] gives their
/// frequencies), the Sperling index's band. When those bins are few
/// against the record's length (at most 4 log₂ N of them: a short band
/// of a finely sampled record) they are summed directly,
/// X_k = Σ_n x_n e^{-2πi kn/N} over a table of the N roots of unity
/// (exact angles 2π m/N, m = kn mod N), which costs K·N operations
/// against a transform of N and its plan (a Bluestein one when N has a
/// large prime factor); otherwise the transform is taken and cut. The two
/// agree to round-off (`tests::a_short_band_equals_the_cut_transform`).
pub fn amplitude_spectrum_up_to(
    x: &[f64],
    fs_hz: f64,
    f_max_hz: f64,
) -> Result<AmplitudeSpectrum, IndexError> {
    check_fs(fs_hz)?;
    check_signal("signal", x, 2)?;
    let n = x.len();
    let half = n / 2;
    let df_hz = fs_hz / n as f64;
    let bins = (0..=half)
        .take_while(|&k| k as f64 * df_hz <= f_max_hz)
        .count();
    let direct = (bins as f64) <= 4.0 * (n as f64).log2();
    if !direct {
        let mut spec = amplitude_spectrum(x, fs_hz)?;
        spec.amplitude.truncate(bins);
        return Ok(spec);
    }
    let mean = x.iter().sum::<f64>() / n as f64;
    let mut amplitude = vec![0.0; bins];
    if x.iter().all(|&v| v - mean == 0.0) {
        return Ok(AmplitudeSpectrum { df_hz, amplitude });
    }
    let centred: Vec<f64> = x.iter().map(|&v| v - mean).collect();
    // e^{-2πi m/N}, m = 0..N: every angle the sums use, each from its own
    // exact argument (no recurrence, no error growth along the record) up
    // to N/2, the rest their conjugates (e^{-2πi (N−m)/N} = conj e^{-2πi m/N}).
    let mut roots: Vec<(f64, f64)> = (0..=half)
        .map(|m| {
            let (s, c) = (-2.0 * std::f64::consts::PI * m as f64 / n as f64).sin_cos();
            (c, s)
        })
        .collect();
    for m in half + 1..n {
        let (c, s) = roots[n - m];
        roots.push((c, -s));
    }
    let scale = 2.0 / n as f64;
    // Bin 0 is the mean, removed: it stays zero.
    for (k, a) in amplitude.iter_mut().enumerate().skip(1) {
        let (mut re, mut im) = (0.0, 0.0);
        let mut m = 0;
        for &v in &centred {
            let (c, s) = roots[m];
            re += v * c;
            im += v * s;
            m += k;
            if m >= n {
                m -= n;
            }
        }
        *a = re.hypot(im) * scale;
        if 2 * k == n {
            *a *= 0.5;
        }
    }
    Ok(AmplitudeSpectrum { df_hz, amplitude })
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

/// Smallest even length >= `n` whose prime factors are 2, 3 and 5: a real
/// transform of even length is a complex one of half the length (an odd
/// one is a complex one of its full length).
pub(crate) fn fast_even_len(n: usize) -> usize {
    2 * fast_len(n.div_ceil(2))
}

/// Applies the frequency response `h(f_hz)` of a real linear filter to `x`
/// in the frequency domain, on a record zero-padded by at least `pad`
/// samples, and returns the first `x.len()` output samples.
///
/// With a causal `h` this is the response of the analogue filter started
/// from rest at the first sample, exact at every DFT bin (no bilinear
/// frequency warping), as long as the impulse response has decayed within
/// the padding (otherwise its tail wraps onto the start). The transform
/// keeps the non-negative frequencies only (the negative ones are their
/// conjugates for a real record, and stay so with h(−f) = conj h(f)); at
/// bin 0 and the Nyquist bin the real part of h is used so that the output
/// stays real.
pub(crate) fn apply_frequency_response(
    x: &[f64],
    fs_hz: f64,
    pad: usize,
    h: impl Fn(f64) -> Complex<f64>,
) -> Vec<f64> {
    apply_frequency_response_bins(x, fs_hz, pad, |f, _| h(f))
}

/// [`apply_frequency_response`] with a response `h(f_hz, w)` that is also
/// given the bin's root of unity w = e^{−2πi f/fs} (1 at bin 0, −1 at the
/// Nyquist bin), from the plan's table: a discrete-time filter's response
/// at the bin, e.g. tan(πf/fs) = −Im w / (1 + Re w) of a bilinear
/// transform, costs no trigonometric call.
pub(crate) fn apply_frequency_response_bins(
    x: &[f64],
    fs_hz: f64,
    pad: usize,
    h: impl Fn(f64, Complex<f64>) -> Complex<f64>,
) -> Vec<f64> {
    let n = x.len();
    if x.iter().all(|&v| v == 0.0) {
        // A linear filter's response to zeros (a lateral record of a car
        // without lateral DOFs): no transform needed.
        return vec![0.0; n];
    }
    let len = fast_even_len(n + pad);
    let m = len / 2;
    let plan = real_plan(len);
    with_work(m, |z, scratch| {
        forward_packed(&plan, x, z, scratch);
        let w = &plan.twiddles;
        let df = fs_hz / len as f64;
        let i = Complex::new(0.0, 1.0);
        // Bins 0 and N/2 (both from Z_0, real): the real parts of h keep
        // the output real. Z'_0 = (Y_0 + Y_M) + i (Y_0 − Y_M).
        let y_0 = (z[0].re + z[0].im) * h(0.0, w[0]).re;
        let y_m = (z[0].re - z[0].im) * h(m as f64 * df, w[m]).re;
        z[0] = Complex::new(y_0 + y_m, y_0 - y_m);
        // Bins k and M − k together: both Z values are read before either
        // is overwritten (k = M/2 pairs with itself).
        for k in 1..=m / 2 {
            let j = m - k;
            let [x_k, x_j] = unpack(z[k], z[j], w[k], w[j]);
            let (y_k, y_j) = (x_k * h(k as f64 * df, w[k]), x_j * h(j as f64 * df, w[j]));
            z[k] = (y_k + y_j.conj()) + i * (y_k - y_j.conj()) * w[k].conj();
            z[j] = (y_j + y_k.conj()) + i * (y_j - y_k.conj()) * w[j].conj();
        }
        // The unscaled inverse conj(F(conj Z')): its real parts are
        // N y_{2n}, its imaginary parts N y_{2n+1}.
        for c in z.iter_mut() {
            *c = c.conj();
        }
        transform(plan.fft.as_ref(), z, scratch);
        let scale = 1.0 / len as f64;
        let mut out = Vec::with_capacity(n);
        for c in z.iter().take(n.div_ceil(2)) {
            out.push(c.re * scale);
            out.push(-c.im * scale);
        }
        out.truncate(n);
        out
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

    /// The filtered record by a direct DFT of the padded record (O(N²),
    /// every bin, negative frequencies from h(−f) = conj h(f)): the
    /// independent reference of the real-input transforms.
    fn direct_filter(x: &[f64], fs: f64, len: usize, h: impl Fn(f64) -> Complex<f64>) -> Vec<f64> {
        let w = |k: usize, n: usize| -2.0 * PI * ((k * n) % len) as f64 / len as f64;
        let spectrum: Vec<Complex<f64>> = (0..len)
            .map(|k| {
                let xk: Complex<f64> = x
                    .iter()
                    .enumerate()
                    .map(|(n, &v)| Complex::from_polar(v, w(k, n)))
                    .sum();
                let f = if 2 * k <= len { k } else { len - k } as f64 * fs / len as f64;
                let hk = if k == 0 || 2 * k == len {
                    Complex::new(h(f).re, 0.0)
                } else if 2 * k < len {
                    h(f)
                } else {
                    h(f).conj()
                };
                hk * xk
            })
            .collect();
        (0..x.len())
            .map(|n| {
                spectrum
                    .iter()
                    .enumerate()
                    .map(|(k, c)| (c * Complex::from_polar(1.0, -w(k, n))).re)
                    .sum::<f64>()
                    / len as f64
            })
            .collect()
    }

    #[test]
    fn real_transforms_filter_as_a_direct_dft() {
        // A complex (causal, second-order) response on an even and an odd
        // record length, each padded to an even 5-smooth length: the
        // real-input transforms against the direct DFT, to 1e-12 of the
        // peak (round-off of sums over 400 terms).
        let h = |f: f64| Complex::new(1.0, 0.0) / Complex::new(1.0 - (f / 9.0).powi(2), f / 6.0);
        for n in [300, 257] {
            let x: Vec<f64> = (0..n)
                .map(|i| ((i * 37) % 11) as f64 - 5.0 + (0.3 * i as f64).sin())
                .collect();
            let y = apply_frequency_response(&x, 50.0, 100, h);
            let len = fast_even_len(n + 100);
            let reference = direct_filter(&x, 50.0, len, h);
            let peak = reference.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            let err = y
                .iter()
                .zip(&reference)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert_eq!(y.len(), n);
            assert!(err < 1e-12 * peak, "n = {n}: {err:e} of {peak}");
        }
    }

    #[test]
    fn fast_even_len_is_even_5_smooth_and_minimal() {
        assert_eq!(fast_even_len(7), 8);
        assert_eq!(fast_even_len(1001), 1024);
        // 225 = 3² 5² is 5-smooth but odd: 2 · 120 = 240 is the next even one.
        assert_eq!(fast_even_len(225), 240);
        assert_eq!(fast_even_len(1), 2);
    }

    #[test]
    fn odd_record_spectrum_has_its_amplitude_in_one_bin() {
        // The odd-length real transform: 999 samples, a bin-centred tone.
        let (fs, n) = (100.0, 999);
        let x: Vec<f64> = (0..n)
            .map(|i| 1.0 + 0.4 * (2.0 * PI * 30.0 * (fs / n as f64) * i as f64 / fs).cos())
            .collect();
        let s = amplitude_spectrum(&x, fs).unwrap();
        assert_eq!(s.amplitude.len(), n / 2 + 1);
        assert!((s.amplitude[30] - 0.4).abs() < 1e-12);
        let rest: f64 = s.amplitude.iter().sum::<f64>() - s.amplitude[30];
        assert!(rest < 1e-10, "leakage {rest}");
    }

    #[test]
    fn a_zero_record_is_exactly_zero() {
        let h = |f: f64| Complex::new(1.0, 0.0) / Complex::new(1.0, f / 3.0);
        let y = apply_frequency_response(&[0.0; 300], 50.0, 100, h);
        assert!(y.iter().all(|&v| v == 0.0));
    }

    #[test]
    fn a_cached_plan_gives_the_values_of_a_new_one() {
        // More lengths than the cache holds, then the first again: the
        // values are bit-identical to a freshly planned transform.
        let x: Vec<f64> = (0..120).map(|i| (0.7 * i as f64).cos()).collect();
        let input = |m: usize| -> Vec<Complex<f64>> {
            x[..m].iter().map(|&v| Complex::new(v, 0.0)).collect()
        };
        for n in [120, 100, 90, 81, 64, 120] {
            let plan = real_plan(n);
            // The complex plan's length: half of an even n, else n.
            let m = if n.is_multiple_of(2) { n / 2 } else { n };
            let (mut b, mut fresh) = (input(m), input(m));
            plan.fft.process(&mut b);
            FftPlanner::new().plan_fft_forward(m).process(&mut fresh);
            assert_eq!(b, fresh);
            assert_eq!(plan.twiddles.len(), if n % 2 == 0 { n / 2 + 1 } else { 0 });
        }
    }

    #[test]
    fn a_short_band_equals_the_cut_transform() {
        // The directly summed bins (few bins, long record) and the cut
        // transform (a band too wide for the direct sum) against the full
        // transform, on an odd (prime) and an even length, to 1e-12 of the
        // largest amplitude.
        for (n, f_max, direct) in [(2003, 10.0, true), (2000, 10.0, true), (2000, 400.0, false)] {
            let fs = 1000.0;
            let x: Vec<f64> = (0..n)
                .map(|i| {
                    let t = i as f64 / fs;
                    0.3 + (2.0 * PI * 3.3 * t).sin() + 0.2 * ((i * 37) % 11) as f64
                })
                .collect();
            let full = amplitude_spectrum(&x, fs).unwrap();
            let band = amplitude_spectrum_up_to(&x, fs, f_max).unwrap();
            let bins = full.bins().filter(|&(f, _)| f <= f_max).count();
            assert_eq!(band.amplitude.len(), bins);
            assert_eq!(band.df_hz, full.df_hz);
            assert_eq!(direct, (bins as f64) <= 4.0 * (n as f64).log2());
            let peak = full.amplitude.iter().fold(0.0_f64, |m, &v| m.max(v));
            for (a, b) in band.amplitude.iter().zip(&full.amplitude) {
                assert!((a - b).abs() < 1e-12 * peak, "n = {n}: {a} vs {b}");
            }
        }
        // The Nyquist bin inside the band is not doubled.
        let alt: Vec<f64> = (0..64)
            .map(|i| if i % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let band = amplitude_spectrum_up_to(&alt, 2.0, 1.0).unwrap();
        assert!((band.amplitude[32] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn twiddles_by_symmetry_are_the_exact_roots() {
        // Every W^k from the symmetries against sin_cos of its own angle,
        // to 1e-15 (a few ulp: the rounding of the angles themselves, up to
        // π), for lengths with M even, odd and small.
        for len in [2, 4, 6, 10, 12, 250, 256, 1000, 4374] {
            let w = twiddles(len);
            assert_eq!(w.len(), len / 2 + 1);
            for (k, v) in w.iter().enumerate() {
                let (s, c) = (-2.0 * PI * k as f64 / len as f64).sin_cos();
                assert!(
                    (v.re - c).abs() < 1e-15 && (v.im - s).abs() < 1e-15,
                    "{len} {k}"
                );
            }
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
