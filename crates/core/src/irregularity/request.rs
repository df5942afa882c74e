//! What [`generate`](super::generate) is asked for: a spectrum with its
//! parameters and how to sample it, or a measured file, resolved (every
//! default applied, path names parsed).

use super::TrackPath;
use super::aar::AarParams;
use super::iso8608::Iso8608;
use super::lee_kim::LeeKim;
use serde::Deserialize;
use std::path::PathBuf;

/// How random samples are drawn from a spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum SamplingMethod {
    /// Trigonometric series with random phases (seed 003 §2.4): a continuous
    /// function of x, independent of the range and spacing requested.
    #[default]
    TrigSeries,
    /// Inverse FFT on the output grid: fast for long tracks, but a different
    /// range or spacing gives another (statistically equivalent) sample.
    Fft,
}

impl SamplingMethod {
    /// The name used in case files.
    pub fn name(self) -> &'static str {
        match self {
            SamplingMethod::TrigSeries => "trig-series",
            SamplingMethod::Fft => "fft",
        }
    }
}

/// Whether the left and right paths of a family are independent samples or
/// the same sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum LeftRight {
    /// Independent samples of the same spectrum on the left and right paths.
    #[default]
    Independent,
    /// The same sample on both sides: no cross-level (running paths) and no
    /// width change (lateral paths).
    Identical,
}

/// How a random spectrum is sampled.
#[derive(Debug, Clone, PartialEq)]
pub struct Sampling {
    /// Random seed: the same seed gives the same profile bit for bit.
    pub seed: u64,
    /// Factor on every generated profile (≥ 0).
    pub amplitude_scale: f64,
    /// Shortest wavelength generated, m.
    pub wavelength_min_m: f64,
    /// Longest wavelength generated, m (> the shortest).
    pub wavelength_max_m: f64,
    /// Sampling method.
    pub method: SamplingMethod,
    /// Number of frequencies of the trigonometric series (≥ 1).
    pub n_frequencies: u32,
    /// Paths that receive a profile (the others are zero), each once.
    pub paths: Vec<TrackPath>,
}

/// A measured profile file and how to place it on the track.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredRequest {
    /// The CSV file (columns `x_m` and path names, metres).
    pub file: PathBuf,
    /// Factor on the values.
    pub amplitude_scale: f64,
    /// Track x of the file's x = 0, m.
    pub x_offset_m: f64,
}

/// The irregularity of the running, guide and stabilizing surfaces.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum ProfileRequest {
    /// A perfectly smooth track (every profile is zero).
    #[default]
    None,
    /// ISO 8608 on every path.
    Iso8608 {
        /// The spectrum.
        spectrum: Iso8608,
        /// Left and right paths independent or identical.
        left_right: LeftRight,
        /// Sampling.
        sampling: Sampling,
    },
    /// AAR/FRA track quantities combined into the six paths (seed 001 eq 5).
    Aar {
        /// The class parameters.
        params: AarParams,
        /// Sampling.
        sampling: Sampling,
    },
    /// Lee–Kim, one coefficient set per tyre family.
    LeeKim {
        /// Running paths.
        running: LeeKim,
        /// Guide paths.
        guide: LeeKim,
        /// Stabilizing paths.
        stabilizing: LeeKim,
        /// Left and right paths independent or identical.
        left_right: LeftRight,
        /// Sampling.
        sampling: Sampling,
    },
    /// A measured file, read when the profiles are generated.
    Measured(MeasuredRequest),
}

impl ProfileRequest {
    /// The model's name (`none`, `iso8608`, `aar`, `lee-kim`, `measured`), as
    /// reported in [`GenerationInfo::kind`](super::GenerationInfo::kind).
    pub fn kind(&self) -> &'static str {
        match self {
            ProfileRequest::None => "none",
            ProfileRequest::Iso8608 { .. } => "iso8608",
            ProfileRequest::Aar { .. } => "aar",
            ProfileRequest::LeeKim { .. } => "lee-kim",
            ProfileRequest::Measured(_) => "measured",
        }
    }

    /// How a random spectrum is sampled (`None` for `None` and measured).
    pub fn sampling(&self) -> Option<&Sampling> {
        match self {
            ProfileRequest::Iso8608 { sampling, .. }
            | ProfileRequest::Aar { sampling, .. }
            | ProfileRequest::LeeKim { sampling, .. } => Some(sampling),
            ProfileRequest::None | ProfileRequest::Measured(_) => None,
        }
    }
}
