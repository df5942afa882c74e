//! Small systems for the unit tests of the coupled solver: mode tables in
//! closed form and contacts, with no case file or FE model.

use super::system::{CarBlock, ContactSpec};
use crate::coupling::{SectionPoint, SpanTable, TrackModes};
use crate::irregularity::TrackPath;
use nalgebra::{DMatrix, DVector};

/// One beam on [0, `length`] with `ne` elements whose modes have the given
/// nodal fields [u_y, θ_z, u_z, θ_y, θ_x] at x (`fields(m, x)` for mode m).
fn beam_modes(
    n_modes: usize,
    length: f64,
    ne: usize,
    fields: impl Fn(usize, f64) -> [f64; 5],
) -> TrackModes {
    let x_m: Vec<f64> = (0..=ne).map(|i| length * i as f64 / ne as f64).collect();
    let mut values = Vec::new();
    for &x in &x_m {
        for comp in 0..5 {
            values.extend((0..n_modes).map(|m| fields(m, x)[comp]));
        }
    }
    TrackModes::new(
        n_modes,
        vec![vec![SpanTable {
            x_m,
            values,
            nodes: vec![],
        }]],
    )
    .unwrap()
}

/// Modes whose vertical displacement is linear, u_z,m(x) = a_m + b_m x
/// (θ_y = −b_m, the other fields zero): the Hermite interpolation
/// reproduces them exactly, so a vertical contact at x has ψ_m = a_m + b_m x
/// and ψ′_m = b_m.
pub(super) fn linear_modes(length: f64, ab: &[(f64, f64)]) -> TrackModes {
    beam_modes(ab.len(), length, 2, |m, x| {
        let (a, b) = ab[m];
        [0.0, 0.0, a + b * x, -b, 0.0]
    })
}

/// Sine modes of a simply supported beam with lateral and torsional parts
/// (u_z = sin kx, u_y = 0.3 sin kx, θ_x = 0.01 sin kx, k = (m+1)π/L), for
/// contacts with generic ψ and ψ′.
pub(super) fn sine_modes(n_modes: usize, length: f64) -> TrackModes {
    beam_modes(n_modes, length, 60, |m, x| {
        let k = (m + 1) as f64 * std::f64::consts::PI / length;
        let (s, c) = (k * x).sin_cos();
        [0.3 * s, 0.3 * k * c, s, -k * c, 0.01 * s]
    })
}

/// A car of `n` DOFs with a banded SPD suspension (stiffness 4e6 on the
/// diagonal, −1e6 beside it, damping 1 % of it) and masses 1000 + 100 i.
pub(super) fn banded_car(n: usize) -> CarBlock {
    let mut k = DMatrix::zeros(n, n);
    for i in 0..n {
        k[(i, i)] = 4e6;
        if i + 1 < n {
            k[(i, i + 1)] = -1e6;
            k[(i + 1, i)] = -1e6;
        }
    }
    CarBlock {
        mass: DMatrix::from_diagonal(&DVector::from_fn(n, |i, _| 1000.0 + 100.0 * i as f64)),
        damping: &k * 0.01,
        stiffness: k,
        load: DVector::from_element(n, -1e4),
    }
}

/// A tyre of `car` on beam 0 at `offset_m` with direction `g`.
pub(super) fn tyre(
    car: usize,
    offset_m: f64,
    g: &[(usize, f64)],
    point: SectionPoint,
) -> ContactSpec {
    ContactSpec {
        car,
        g: g.to_vec(),
        stiffness_n_per_m: 1e6,
        damping_n_s_per_m: 2e4,
        preload_n: 5e3,
        beam: 0,
        offset_m,
        point,
        path: if point.normal_y == 0.0 {
            TrackPath::RunningLeft
        } else {
            TrackPath::GuideLeft
        },
    }
}

/// |a − b| ≤ tol · max(|b|, floor).
pub(super) fn assert_close(what: &str, a: f64, b: f64, tol: f64, floor: f64) {
    assert!(
        (a - b).abs() <= tol * b.abs().max(floor),
        "{what}: {a} vs {b} (difference {:e})",
        a - b
    );
}
