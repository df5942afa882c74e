//! The evaluation window of the car indices: which recorded samples a car's
//! Sperling, ISO 2631, ΔP/P, lift-off and maxima are judged over
//! (`output.car_window`, `docs/outputs.md`).
//!
//! With `"bridge"` (the default) a car is judged from the first recorded
//! sample at which its front-most tyre has reached the start of the judged
//! bridge to the last one at which its rear-most tyre has not yet passed its
//! end: the time at least one of its tyres is on the bridge. The rigid
//! approach, where the run settles, and the free-vibration tail after the car
//! has left are outside. Neither seed defines a window; both evaluate the
//! bridge passage (seed 001 §3.2, seed 003 Figs 5–6).

use crate::case::output::CarWindowKind;
use crate::vehicle::TrainCar;
use serde::Serialize;
use std::ops::Range;

/// The window of one car.
#[derive(Debug, Clone, PartialEq)]
pub struct CarWindow {
    /// Which rule chose it.
    pub kind: CarWindowKind,
    /// Recorded samples inside it (empty if the car never reached the
    /// bridge).
    pub samples: Range<usize>,
}

impl CarWindow {
    /// The window of `car` (positions of its tyres relative to the train
    /// front) over a record with train-front positions `position_m`, for a
    /// judged bridge from `bridge_x_m.0` to `bridge_x_m.1`.
    pub fn of_car(
        kind: CarWindowKind,
        car: &TrainCar,
        position_m: &[f64],
        bridge_x_m: (f64, f64),
    ) -> CarWindow {
        let samples = match kind {
            CarWindowKind::Record => 0..position_m.len(),
            CarWindowKind::Bridge => {
                let (rear, front) = car
                    .model
                    .tyres
                    .iter()
                    .map(|t| -car.offset_m + t.contact_m[0])
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(r, f), x| {
                        (r.min(x), f.max(x))
                    });
                // The train never moves backwards (speeds are ≥ 0), so the
                // samples with a tyre on the bridge are contiguous.
                let on = |s: f64| s + front >= bridge_x_m.0 && s + rear <= bridge_x_m.1;
                match position_m.iter().position(|&s| on(s)) {
                    None => 0..0,
                    Some(first) => {
                        let n = position_m[first..].iter().take_while(|&&s| on(s)).count();
                        first..first + n
                    }
                }
            }
        };
        CarWindow { kind, samples }
    }

    /// The part of a history (recorded like `position_m`) inside the window.
    pub fn slice<'a>(&self, x: &'a [f64]) -> &'a [f64] {
        x.get(self.samples.clone()).unwrap_or(&[])
    }

    /// What `summary.json` states about it, with the record's times.
    pub fn summary(&self, time_s: &[f64]) -> CarWindowSummary {
        let t = |i: usize| time_s.get(i).copied();
        let (t_start_s, t_end_s) = if self.samples.is_empty() {
            (None, None)
        } else {
            (t(self.samples.start), t(self.samples.end - 1))
        };
        CarWindowSummary {
            kind: self.kind.name(),
            t_start_s,
            t_end_s,
            samples: self.samples.len(),
        }
    }
}

/// The window a car was judged over, as `summary.json` gives it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CarWindowSummary {
    /// `"bridge"` or `"record"` (`output.car_window`).
    pub kind: &'static str,
    /// Time of its first sample, s (`null` for an empty window).
    pub t_start_s: Option<f64>,
    /// Time of its last sample, s.
    pub t_end_s: Option<f64>,
    /// Number of recorded samples in it.
    pub samples: usize,
}
