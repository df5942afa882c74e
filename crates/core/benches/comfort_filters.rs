//! The frequency-domain work of a run's summary (`indices::spectrum`, real-input
//! transforms): a deck point's two low-passed accelerations (`low_pass_two`),
//! a car body's ISO 2631-1 weighting (`iso2631::weighted`, the longest transform:
//! 7.9 s of padding) and its Sperling index (`sperling`, the bins up to 40 Hz).
//! Records of the lengths of the moving sprung mass of issue 13 item 2
//! (23 077 samples at 25.6 kHz) and of a shipped Chongqing run (15 280 samples
//! at 1.6 kHz).

use criterion::{Criterion, criterion_group, criterion_main};
use monorail_vbi_core::internals::indices::Direction;
use monorail_vbi_core::internals::indices::filter::{DEFAULT_ORDER, low_pass_two};
use monorail_vbi_core::internals::indices::iso2631::{Weighting, weighted};
use monorail_vbi_core::internals::indices::sperling::sperling;
use std::f64::consts::PI;
use std::hint::black_box;

fn record(n: usize, fs: f64, f_hz: f64, scale: f64) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            scale * ((2.0 * PI * f_hz * t).sin() + 0.3 * (2.0 * PI * 7.3 * f_hz * t).cos())
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("summary_filters");
    g.sample_size(10);
    for (name, n, fs) in [
        ("sprung_mass", 23_077, 1.0 / 3.9e-5),
        ("chongqing", 15_280, 1600.0),
    ] {
        let (v, l) = (record(n, fs, 1.1, 1.0), record(n, fs, 0.7, 0.3));
        let cutoff = 30.0;
        g.bench_function(format!("{name}/low_pass_two"), |b| {
            b.iter(|| low_pass_two(black_box(&v), black_box(&l), fs, cutoff, DEFAULT_ORDER))
        });
        g.bench_function(format!("{name}/iso2631_weighted_wk"), |b| {
            b.iter(|| weighted(black_box(&v), fs, Weighting::Wk))
        });
        g.bench_function(format!("{name}/sperling_vertical"), |b| {
            b.iter(|| sperling(black_box(&v), fs, Direction::Vertical))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
