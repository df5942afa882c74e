//! The ISO 2631-1 band-limiting high-pass (Annex A, f₁ = 0.4 Hz, a
//! second-order Butterworth) as a discrete-time filter: the bilinear
//! (Tustin) transform of H_h(s) = s² / (s² + √2 ω₁′ s + ω₁′²), its corner
//! prewarped, ω₁′ = (2/Δt) tan(ω₁Δt/2), run as the trapezoidal rule on
//! its state-space form, started from rest.
//!
//! Why: the weighting is applied in the frequency domain on a zero-padded
//! record, and the padding must let the impulse response decay (module
//! docs of `spectrum`). The 0.4 Hz high-pass is by far its slowest part
//! (decay ω₁/√2 = 1.78 s⁻¹: 7.9 s of padding for e^{−14}, 200 000 samples
//! at the sprung-mass benchmark's 25.6 kHz), the other factors decay in
//! ≤ 1.4 s. [`iso2631::weighted`](super::iso2631::weighted) therefore
//! applies H(f) / H_d(f) in the frequency domain, padded for the fast
//! factors only, and this filter's H_d in the time domain, causally; the
//! product is H(f) at every bin, so the result is that of the long-padded
//! transform (to the padding's e^{−14}, `iso2631::tests`). This filter has
//! no wrap-around: it is run over the record only, from rest.

use rustfft::num_complex::Complex;
use std::f64::consts::SQRT_2;

/// The discrete-time high-pass H_d at one sampling rate.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BandLimitHighPass {
    /// 2/Δt, 1/s (the bilinear transform s = (2/Δt)(z − 1)/(z + 1)).
    k: f64,
    /// Analogue corner ω₁ = 2π f₁, rad/s.
    w1: f64,
    /// Prewarped corner ω₁′, rad/s.
    w: f64,
    /// Trapezoidal step x⁺ = M x + n (u + u⁺) of the state-space form
    /// x₁′ = x₂, x₂′ = −ω₁′² x₁ − √2 ω₁′ x₂ + u, y = u − (ω₁′² x₁ + √2 ω₁′ x₂).
    m: [[f64; 2]; 2],
    n: [f64; 2],
}

impl BandLimitHighPass {
    /// The high-pass with corner `f1_hz` at the sampling rate `fs_hz`.
    pub(crate) fn new(f1_hz: f64, fs_hz: f64) -> Self {
        let h = 1.0 / fs_hz;
        let k = 2.0 * fs_hz;
        let w = k * (std::f64::consts::PI * f1_hz * h).tan();
        // A = [[0, 1], [−w², −√2 w]], B = [0, 1]; P = I − A h/2, Q = I + A h/2.
        let (a21, a22) = (-w * w, -SQRT_2 * w);
        let p = [[1.0, -h / 2.0], [-a21 * h / 2.0, 1.0 - a22 * h / 2.0]];
        let q = [[1.0, h / 2.0], [a21 * h / 2.0, 1.0 + a22 * h / 2.0]];
        let det = p[0][0] * p[1][1] - p[0][1] * p[1][0];
        let inv = [
            [p[1][1] / det, -p[0][1] / det],
            [-p[1][0] / det, p[0][0] / det],
        ];
        let mul = |r: [f64; 2], c: usize| r[0] * q[0][c] + r[1] * q[1][c];
        let m = [
            [mul(inv[0], 0), mul(inv[0], 1)],
            [mul(inv[1], 0), mul(inv[1], 1)],
        ];
        let n = [inv[0][1] * h / 2.0, inv[1][1] * h / 2.0];
        let w1 = 2.0 * std::f64::consts::PI * f1_hz;
        BandLimitHighPass { k, w1, w, m, n }
    }

    /// H_d at the bin whose root of unity is `z_inv` = e^{−iθ}, θ = 2πf/fs:
    /// H_h at s = iΩ, Ω = (2/Δt) tan(θ/2) = (2/Δt) (−Im z_inv)/(1 + Re z_inv);
    /// 1 at the Nyquist bin (Ω = ∞).
    pub(crate) fn response(&self, z_inv: Complex<f64>) -> Complex<f64> {
        let c = 1.0 + z_inv.re;
        if c <= 0.0 {
            return Complex::new(1.0, 0.0);
        }
        let om = self.k * (-z_inv.im) / c;
        let om2 = om * om;
        // (iΩ)² / ((iΩ)² + √2 ω′ iΩ + ω′²)
        Complex::new(-om2, 0.0) / Complex::new(self.w * self.w - om2, SQRT_2 * self.w * om)
    }

    /// lim_{f→0} H_h(f) / H_d(f) = (ω₁′/ω₁)²: the frequency-domain factor
    /// H/H_d at bin 0, where both vanish.
    pub(crate) fn dc_ratio(&self) -> f64 {
        (self.w / self.w1).powi(2)
    }

    /// Filters `x` in place, from rest before its first sample.
    pub(crate) fn filter_in_place(&self, x: &mut [f64]) {
        let (m, n) = (self.m, self.n);
        let (c1, c2) = (self.w * self.w, SQRT_2 * self.w);
        let (mut s1, mut s2, mut u_prev) = (0.0_f64, 0.0_f64, 0.0_f64);
        for v in x.iter_mut() {
            let u = *v;
            let sum = u_prev + u;
            let t1 = m[0][0] * s1 + m[0][1] * s2 + n[0] * sum;
            let t2 = m[1][0] * s1 + m[1][1] * s2 + n[1] * sum;
            s1 = t1;
            s2 = t2;
            u_prev = u;
            *v = u - (c1 * s1 + c2 * s2);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn recursion_has_the_bilinear_response() {
        // The impulse response's DTFT at a few frequencies equals the
        // closed form `response` (reference: the bilinear transform of
        // H_h); the response decays by e^{-30} within 17 s, so the
        // truncated sum is exact to round-off. Tolerance 1e-11 absolute.
        for fs in [50.0, 1923.0] {
            let hp = BandLimitHighPass::new(0.4, fs);
            let n = (17.0 * fs) as usize;
            let mut h = vec![0.0; n];
            h[0] = 1.0;
            hp.filter_in_place(&mut h);
            for f in [0.05, 0.4, 1.3, 7.0, fs / 3.0] {
                let th = 2.0 * PI * f / fs;
                let dtft: Complex<f64> = h
                    .iter()
                    .enumerate()
                    .map(|(j, &v)| v * Complex::from_polar(1.0, -th * j as f64))
                    .sum();
                let z_inv = Complex::from_polar(1.0, -th);
                let err = (dtft - hp.response(z_inv)).norm();
                assert!(
                    err < 1e-11,
                    "fs {fs} f {f}: {dtft} vs {}",
                    hp.response(z_inv)
                );
            }
        }
    }

    #[test]
    fn prewarped_corner_is_the_analogue_corner() {
        // At f₁ itself the bilinear response equals the analogue H_h(iω₁)
        // = −1 / (i√2) (Butterworth: |H| = 1/√2, phase +90°), at any rate.
        for fs in [10.0, 200.0, 25_600.0] {
            let hp = BandLimitHighPass::new(0.4, fs);
            let z_inv = Complex::from_polar(1.0, -2.0 * PI * 0.4 / fs);
            let exact = Complex::new(-1.0, 0.0) / Complex::new(0.0, SQRT_2);
            assert!((hp.response(z_inv) - exact).norm() < 1e-12, "fs {fs}");
        }
    }
}
