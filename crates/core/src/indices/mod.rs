//! Ride-comfort, running-safety and bridge-performance indices (Sperling,
//! ISO 2631-1, wheel-load reduction, deflection, acceleration, impact), and
//! the limits they are judged against.
//!
//! Every function works on plain sampled arrays (SI units, uniform sampling
//! at `fs_hz`), so the same code serves simulated histories, the `comfort`
//! command on measured rides and the Python wheel. Bad signals (too short,
//! non-finite, non-positive sampling rate) are [`IndexError`]s, never panics.
//!
//! | family | module | source |
//! |---|---|---|
//! | Sperling ride index W | [`sperling`] | GB 5599-85 / UIC; seed 001 eq 9, Tables 6–7; seed 003 Tables 4–5; seed 004 eq 7 |
//! | ISO 2631-1 a_w, crest factor, VDV, MTVV, a_v | [`iso2631`] | ISO 2631-1:1997 §6, Annex A; seed 004 eq 8 |
//! | amplitude spectra | [`spectrum`] | single-sided DFT amplitudes (rustfft) |
//! | max, min, peak-to-peak, r.m.s. | [`stats`] | — |
//! | low-pass filter for bridge accelerations | [`filter`] | EN 1990 A2.4.4.2.1(4) cut-off |
//! | wheel-load reduction ΔP/P, lift-off | [`safety`] | GB 5599-85; seed 001 eq 8 |
//! | impact coefficient μ | [`bridge`] | seed 003 §3.4 |
//! | limits, grades, pass/fail | [`limits`] | seed 001 §3.1, Tables 5, 7; seed 003 Table 5 |
//!
//! ```
//! use monorail_vbi_core::internals::indices::{iso2631, sperling, Direction, Weighting};
//! let fs = 200.0;
//! let acc: Vec<f64> = (0..4000)
//!     .map(|i| 0.3 * (2.0 * std::f64::consts::PI * 2.0 * i as f64 / fs).sin())
//!     .collect();
//! let w = sperling::sperling(&acc, fs, Direction::Vertical).unwrap();
//! let iso = iso2631::iso2631(&acc, fs, Weighting::Wk).unwrap();
//! assert!(w.w > 1.0 && iso.a_w_mps2 > 0.0);
//! ```

mod band_limit;
pub mod bridge;
pub mod comfort;
pub mod curving;
pub mod filter;
pub mod iso2631;
pub mod limits;
pub mod report;
pub mod safety;
pub mod spectrum;
pub mod sperling;
pub mod stats;

pub use comfort::{ComfortSummary, comfort_summary, sampling_rate_from_times};
pub use iso2631::{Iso2631Result, Weighting};
pub use limits::{IndexKind, IndexValue, Limits};
pub use sperling::SperlingIndex;

/// Direction of a car-body acceleration, which selects the Sperling
/// frequency correction F(f) and the ISO 2631-1 weighting.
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
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// Vertical (z): Sperling vertical F(f), ISO 2631-1 W_k.
    Vertical,
    /// Lateral (y): Sperling horizontal F(f), ISO 2631-1 W_d.
    Lateral,
}

impl Direction {
    /// The ISO 2631-1 weighting for comfort of a seated or standing person
    /// (ISO 2631-1:1997 Table 1): W_k vertical, W_d horizontal.
    pub fn iso_weighting(self) -> Weighting {
        match self {
            Direction::Vertical => Weighting::Wk,
            Direction::Lateral => Weighting::Wd,
        }
    }

    /// Lower-case name (`vertical`, `lateral`).
    pub fn name(self) -> &'static str {
        match self {
            Direction::Vertical => "vertical",
            Direction::Lateral => "lateral",
        }
    }
}

/// Errors of an index calculation. Each names the offending number.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum IndexError {
    /// The signal is unsuitable for another reason.
    #[error("cannot compute the index: {0}")]
    Signal(String),
    /// Fewer samples than the index needs.
    #[error("{what}: {len} samples given, at least {min} needed")]
    TooShort {
        /// Which signal.
        what: &'static str,
        /// Samples given.
        len: usize,
        /// Samples needed.
        min: usize,
    },
    /// A NaN or infinite sample.
    #[error("{what}: sample {index} is {value}, not a finite number")]
    NonFinite {
        /// Which signal.
        what: &'static str,
        /// Sample index (0-based).
        index: usize,
        /// The value.
        value: f64,
    },
    /// The sampling rate is not a finite positive number.
    #[error("sampling rate {fs_hz} Hz: must be a finite number greater than 0")]
    SamplingRate {
        /// The rate given.
        fs_hz: f64,
    },
    /// Two signals that must be sampled together have different lengths.
    #[error("{what}: lengths {a} and {b} differ")]
    LengthMismatch {
        /// Which pair.
        what: &'static str,
        /// First length.
        a: usize,
        /// Second length.
        b: usize,
    },
    /// Time stamps that are not uniformly spaced.
    #[error(
        "time sample {index} ({t_s} s): step {dt_s} s differs from the typical step {expected_dt_s} s; uniform sampling is required"
    )]
    NonUniformTime {
        /// Index of the later sample of the bad step.
        index: usize,
        /// Its time.
        t_s: f64,
        /// The step found.
        dt_s: f64,
        /// The typical (median) step.
        expected_dt_s: f64,
    },
    /// A reference that must be non-zero is zero (e.g. the static response
    /// of an impact coefficient).
    #[error("{what} is zero: the ratio is undefined")]
    ZeroReference {
        /// Which reference.
        what: &'static str,
    },
    /// A parameter outside its allowed range.
    #[error("{name} = {value}: {allowed}")]
    Parameter {
        /// Parameter name.
        name: &'static str,
        /// The value.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
}

/// Checks a sampled signal: at least `min` samples, all finite.
pub(crate) fn check_signal(what: &'static str, x: &[f64], min: usize) -> Result<(), IndexError> {
    if x.len() < min {
        return Err(IndexError::TooShort {
            what,
            len: x.len(),
            min,
        });
    }
    if let Some((index, &value)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(IndexError::NonFinite { what, index, value });
    }
    Ok(())
}

/// Checks a sampling rate.
pub(crate) fn check_fs(fs_hz: f64) -> Result<(), IndexError> {
    if fs_hz.is_finite() && fs_hz > 0.0 {
        Ok(())
    } else {
        Err(IndexError::SamplingRate { fs_hz })
    }
}

/// Checks a parameter that must be a finite number greater than 0.
pub(crate) fn check_positive(name: &'static str, value: f64) -> Result<(), IndexError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(IndexError::Parameter {
            name,
            value,
            allowed: "must be a finite number greater than 0",
        })
    }
}
