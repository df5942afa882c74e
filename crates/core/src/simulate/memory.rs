//! The memory a run will take, estimated before it starts, against the
//! budget `solver.memory_budget_mb` (issue 16: `dt_s = 1e-6`,
//! `max_steps = 1e8` grew to 2.7 GB and aborted on an allocation failure).
//!
//! What grows with the run is counted: the trajectory (position and speed
//! per step, once in the window and once per integrated system), every
//! recorded channel per recorded sample (time, position, speed; eight per
//! observation point; per car two per DOF, two per car-body point, one per
//! tyre), the bridge history of a decoupled run (q, q̇, q̈ per step), the
//! irregularity profiles, and the MCAP writer's chunk buffers. The model
//! itself (modes, matrices) is not: it is the same for any number of steps
//! and bounded by the mesh limits. Every channel is counted, although a
//! run that keeps `Histories::ForIndices` (`run`, `sweep`) leaves the
//! point velocities and car DOF histories out: for those the estimate is
//! an upper bound. docs/performance.md compares the estimate with the
//! peak RSS measured.

use crate::vehicle::Train;

/// Default of `solver.memory_budget_mb`.
pub const DEFAULT_BUDGET_MB: f64 = 4096.0;

/// What the MCAP writer holds at once, bytes: a chunk being filled and its
/// compressed copy, with margin (four 1 MiB chunks).
const MCAP_BUFFER_BYTES: u64 = 4 << 20;

/// Margin on the counted bytes: 1.25. The summary's filtered copies of
/// some records and the allocator's slack come on top of the records;
/// measured on Chongqing (467 channels) the peak RSS grew by 4.25 kB per
/// step against 3.77 kB counted (docs/performance.md).
pub const MARGIN: f64 = 1.25;

/// The sizes a run's memory grows with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSize {
    /// Integration steps.
    pub steps: u64,
    /// Every `decimate`-th step is recorded.
    pub decimate: u64,
    /// Recorded channels per sample.
    pub channels: u64,
    /// Retained bridge modes (the history of a decoupled run).
    pub n_modes: u64,
    /// Whether the run is decoupled (two integrations, a bridge history).
    pub decoupled: bool,
    /// Samples of the irregularity profiles, all paths together.
    pub profile_samples: u64,
}

impl RunSize {
    /// Recorded channels of `points` observation points and the cars of
    /// `train` (with the moving-force model no car is recorded).
    pub fn channels(points: usize, train: &Train, cars_recorded: bool) -> u64 {
        let mut n = 3 + 8 * points as u64;
        if cars_recorded {
            for car in &train.cars {
                let m = &car.model;
                n += 2 * m.n_dofs() as u64 + 2 * m.bodies.len() as u64 + m.tyres.len() as u64;
            }
        }
        n
    }

    /// Estimated peak bytes of what grows with the run, with a margin of
    /// [`MARGIN`].
    pub fn bytes(&self) -> u64 {
        let b = self.counted_bytes();
        b.saturating_add(b / 4)
    }

    /// What is counted, without the margin.
    fn counted_bytes(&self) -> u64 {
        // Saturating: an absurd step count must give "too much", not wrap.
        let mul = |a: u64, b: u64| a.saturating_mul(b);
        let f = 8u64;
        let systems = if self.decoupled { 2 } else { 1 };
        let trajectory = mul(mul(2 * f, self.steps), 1 + systems);
        let samples = self.steps / self.decimate.max(1) + 1;
        let recorded = mul(mul(f, samples), mul(self.channels, systems));
        let history = if self.decoupled {
            mul(mul(3 * f, self.n_modes), self.steps.saturating_add(1))
        } else {
            0
        };
        trajectory
            .saturating_add(recorded)
            .saturating_add(history)
            .saturating_add(mul(f, self.profile_samples))
            .saturating_add(MCAP_BUFFER_BYTES)
    }
}

/// Whether `size` fits `budget_mb`; the error text says what it needs and
/// which keys bring it down.
pub fn check(size: &RunSize, budget_mb: f64) -> Result<(), String> {
    let bytes = size.bytes();
    let mb = bytes as f64 / 1e6;
    if mb <= budget_mb {
        return Ok(());
    }
    Err(format!(
        "the run would need about {mb:.0} MB ({} steps, {} recorded channels every {} step(s)), more than this budget: use a larger solver.dt_s, a shorter run (solver.approach_m, solver.tail_s, solver.max_steps), record fewer samples (output.decimate), or raise solver.memory_budget_mb",
        size.steps, size.channels, size.decimate
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_estimate_grows_with_steps_and_channels_and_shrinks_with_decimation() {
        let s = RunSize {
            steps: 1_000_000,
            decimate: 1,
            channels: 100,
            n_modes: 20,
            decoupled: false,
            profile_samples: 0,
        };
        // 1e6 steps: 32 MB of trajectory, 800 MB of records, 4 MiB of MCAP,
        // and a quarter more.
        let counted: u64 = 32_000_000 + 800_000_800 + (4 << 20);
        assert_eq!(s.bytes(), counted + counted / 4);
        let d = RunSize { decimate: 10, ..s };
        assert!(d.bytes() < s.bytes() / 5);
        assert!(check(&s, 1100.0).is_ok());
        let e = check(&s, 1000.0).unwrap_err();
        assert!(
            e.contains("1045 MB") && e.contains("output.decimate"),
            "{e}"
        );
        let huge = RunSize {
            steps: u64::MAX / 4,
            ..s
        };
        assert!(check(&huge, 1e9).is_err());
    }
}
