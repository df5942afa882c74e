//! The serde types of `[irregularity]`: one struct per `kind`, the random
//! spectra sharing their sampling keys.

use crate::irregularity::iso8608::IsoClass;
use crate::irregularity::lee_kim::FrequencyUnit;
use crate::irregularity::{LeftRight, Sampling, SamplingMethod, TrackPath};
use serde::Deserialize;

/// `kind = "none"`: no keys.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct NoneSpec {}

fn default_seed() -> u64 {
    1
}
fn default_one() -> f64 {
    1.0
}
fn default_wavelength_min_m() -> f64 {
    DEFAULT_WAVELENGTH_MIN_M
}
fn default_wavelength_max_m() -> f64 {
    DEFAULT_WAVELENGTH_MAX_M
}
fn default_n_frequencies() -> u32 {
    DEFAULT_N_FREQUENCIES
}
fn default_paths() -> Vec<String> {
    TrackPath::ALL
        .iter()
        .map(|p| p.name().to_string())
        .collect()
}

/// Default shortest wavelength, m: the tyre contact patch (about 0.2–0.3 m
/// long) filters shorter waves, and ISO 8608 stops at 2.83 cycle/m (0.35 m).
pub const DEFAULT_WAVELENGTH_MIN_M: f64 = 0.5;
/// Default longest wavelength, m: ISO 8608 starts at 0.011 cycle/m (91 m);
/// at 80 km/h a 100 m wave excites 0.22 Hz, below the car-body modes.
pub const DEFAULT_WAVELENGTH_MAX_M: f64 = 100.0;
/// Default number of frequencies of the trigonometric series.
pub const DEFAULT_N_FREQUENCIES: u32 = 1000;
/// Largest accepted number of frequencies of the trigonometric series:
/// 100 times the default. The synthesis costs one sine per frequency and
/// profile sample, so 10⁶ took a minute on a 22 m bridge and would take
/// hours on the longest track allowed; 10⁵ resolve any spectrum finer
/// than its sampling needs.
pub const MAX_N_FREQUENCIES: u32 = 100_000;

/// Declares the spec struct of a random spectrum with the shared sampling
/// keys appended, and its [`Sampling`] accessor.
macro_rules! random_spec {
    (
        $(#[$meta:meta])*
        pub struct $name:ident { $( $(#[$fmeta:meta])* pub $field:ident : $ty:ty, )* }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, PartialEq, Deserialize, schemars::JsonSchema)]
        #[serde(deny_unknown_fields)]
        pub struct $name {
            $( $(#[$fmeta])* pub $field: $ty, )*
            /// Random seed (default 1). The same seed gives the same profile
            /// bit for bit.
            #[serde(default = "default_seed")]
            pub seed: u64,
            /// Factor on the generated profiles, ≥ 0 (default 1; seed 002
            /// studies 0–2).
            #[serde(default = "default_one")]
            pub amplitude_scale: f64,
            /// Shortest wavelength generated, m (default 0.5).
            #[serde(default = "default_wavelength_min_m")]
            pub wavelength_min_m: f64,
            /// Longest wavelength generated, m (default 100).
            #[serde(default = "default_wavelength_max_m")]
            pub wavelength_max_m: f64,
            /// `"trig-series"` (default) or `"fft"`.
            #[serde(default)]
            pub method: SamplingMethod,
            /// Number of frequencies of the trigonometric series (default
            /// 1000; ignored by `"fft"`).
            #[serde(default = "default_n_frequencies")]
            pub n_frequencies: u32,
            /// Paths that receive a profile, by name (default all six); the
            /// others are zero.
            #[serde(default = "default_paths")]
            pub paths: Vec<String>,
        }

        impl $name {
            /// How the spectrum is sampled (path names parsed; unknown
            /// names, which the checks reject, are left out).
            pub fn sampling(&self) -> Sampling {
                Sampling {
                    seed: self.seed,
                    amplitude_scale: self.amplitude_scale,
                    wavelength_min_m: self.wavelength_min_m,
                    wavelength_max_m: self.wavelength_max_m,
                    method: self.method,
                    n_frequencies: self.n_frequencies,
                    paths: self.paths.iter().filter_map(|p| TrackPath::from_name(p)).collect(),
                }
            }
        }
    };
}

random_spec! {
    /// `kind = "iso8608"`: G_d(n) = G_d(n0) (n/n0)^(−w), n0 = 0.1 cycle/m.
    pub struct Iso8608Spec {
        /// Road class `"A"` … `"H"` (seed 001 Table 4); exclusive with
        /// `gd_n0_m3`.
        #[serde(default)]
        pub class: Option<IsoClass>,
        /// Explicit G_d(n0) in m³ (= m²/(cycle/m)); exclusive with `class`.
        #[serde(default)]
        pub gd_n0_m3: Option<f64>,
        /// Waviness w (default 2, ISO 8608 and seed 001).
        #[serde(default = "default_waviness")]
        pub waviness: f64,
        /// `"independent"` (default) or `"identical"` left and right paths.
        #[serde(default)]
        pub left_right: LeftRight,
    }
}

fn default_waviness() -> f64 {
    2.0
}

random_spec! {
    /// `kind = "aar"`: FRA/AAR track classes 1–6 (seed 001 eq 4, Garg &
    /// Dukkipati 1984); keys given explicitly override the class's values.
    pub struct AarSpec {
        /// FRA track class 1 … 6 (required).
        pub class: u32,
        /// Roughness constant A_v, cm²·rad/m (default: the class's).
        #[serde(default)]
        pub a_v_cm2_rad_per_m: Option<f64>,
        /// Roughness constant A_a, cm²·rad/m (default: the class's).
        #[serde(default)]
        pub a_a_cm2_rad_per_m: Option<f64>,
        /// Cut-off Ω_s, rad/m (default: the class's).
        #[serde(default)]
        pub omega_s_rad_per_m: Option<f64>,
        /// Cut-off Ω_c, rad/m (default 0.8245).
        #[serde(default)]
        pub omega_c_rad_per_m: Option<f64>,
        /// Factor k (default 0.25, seed 001).
        #[serde(default = "default_aar_k")]
        pub safety_factor: f64,
    }
}

fn default_aar_k() -> f64 {
    0.25
}

/// Lee–Kim coefficients of one tyre family; omitted keys take the seed's
/// value for that family.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LeeKimCoefficientsSpec {
    /// α, cm²·(unit of Ω)^(n−1).
    #[serde(default)]
    pub alpha_cm2: Option<f64>,
    /// β, in the unit of Ω (`frequency_unit`).
    #[serde(default)]
    pub beta: Option<f64>,
    /// The exponent n.
    #[serde(default)]
    pub exponent: Option<f64>,
}

random_spec! {
    /// `kind = "lee-kim"`: S(Ω) = α / (Ωⁿ + βⁿ) per tyre family.
    pub struct LeeKimSpec {
        /// Unit of Ω: `"cycle/m"` (default) or `"rad/m"`.
        #[serde(default)]
        pub frequency_unit: FrequencyUnit,
        /// Running-tyre coefficients (default α 0.0005, β 0.35, n 3.00).
        #[serde(default)]
        pub running: LeeKimCoefficientsSpec,
        /// Guide-tyre coefficients (default α 0.0006, β 0.50, n 2.80).
        #[serde(default)]
        pub guide: LeeKimCoefficientsSpec,
        /// Stabilizing-tyre coefficients (default α 0.0006, β 0.50, n 2.60).
        #[serde(default)]
        pub stabilizing: LeeKimCoefficientsSpec,
        /// `"independent"` (default) or `"identical"` left and right paths.
        #[serde(default)]
        pub left_right: LeftRight,
    }
}

/// `kind = "measured"`: a profile read from CSV (columns `x_m` and one or
/// more path names, values in metres).
#[derive(Debug, Clone, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MeasuredSpec {
    /// CSV file, relative to the case file (made absolute by the loader).
    pub file: String,
    /// Factor on the values (default 1; 0.001 reads a file written in mm).
    #[serde(default = "default_one")]
    pub amplitude_scale: f64,
    /// Track x of the file's x = 0, m (default 0).
    #[serde(default)]
    pub x_offset_m: f64,
}
