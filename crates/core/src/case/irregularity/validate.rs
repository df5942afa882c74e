//! Checks of `[irregularity]`: classes, ranges, the band, path names.

use super::IrregularitySpec;
use super::spec::MAX_N_FREQUENCIES;
use crate::case::suggest::closest;
use crate::case::{CaseError, Validator};
use crate::irregularity::{Sampling, TrackPath};

impl IrregularitySpec {
    /// Semantic checks below `path`.
    pub fn validate(&self, v: &Validator<'_>, path: &str) -> Result<(), CaseError> {
        match self {
            IrregularitySpec::None(_) => Ok(()),
            IrregularitySpec::Iso8608(s) => {
                validate_sampling(&s.sampling(), &s.paths, v, path)?;
                let key = |k: &str| format!("{path}.{k}");
                match (s.class, s.gd_n0_m3) {
                    (Some(_), Some(g)) => {
                        return Err(v.error(
                            &key("gd_n0_m3"),
                            g,
                            "give either `class` or `gd_n0_m3`, not both",
                        ));
                    }
                    (None, None) => {
                        return Err(v.error(
                            &key("class"),
                            "(missing)",
                            "give a road class \"A\" … \"H\" or an explicit `gd_n0_m3`",
                        ));
                    }
                    (None, Some(g)) => v.positive(&key("gd_n0_m3"), g, "a PSD level in m³")?,
                    (Some(_), None) => {}
                }
                v.in_range(
                    &key("waviness"),
                    s.waviness,
                    0.5,
                    5.0,
                    "a waviness exponent",
                )
            }
            IrregularitySpec::Aar(s) => {
                validate_sampling(&s.sampling(), &s.paths, v, path)?;
                let key = |k: &str| format!("{path}.{k}");
                v.check(
                    (1..=6).contains(&s.class),
                    &key("class"),
                    s.class,
                    "must be an FRA track class 1, 2, 3, 4, 5 or 6",
                )?;
                let optional = [
                    (
                        "a_v_cm2_rad_per_m",
                        s.a_v_cm2_rad_per_m,
                        "a roughness constant in cm²·rad/m",
                    ),
                    (
                        "a_a_cm2_rad_per_m",
                        s.a_a_cm2_rad_per_m,
                        "a roughness constant in cm²·rad/m",
                    ),
                    (
                        "omega_s_rad_per_m",
                        s.omega_s_rad_per_m,
                        "a cut-off frequency in rad/m",
                    ),
                    (
                        "omega_c_rad_per_m",
                        s.omega_c_rad_per_m,
                        "a cut-off frequency in rad/m",
                    ),
                ];
                for (k, x, what) in optional {
                    if let Some(x) = x {
                        v.positive(&key(k), x, what)?;
                    }
                }
                v.positive(&key("safety_factor"), s.safety_factor, "a factor")
            }
            IrregularitySpec::LeeKim(s) => {
                validate_sampling(&s.sampling(), &s.paths, v, path)?;
                for (family, c) in [
                    ("running", &s.running),
                    ("guide", &s.guide),
                    ("stabilizing", &s.stabilizing),
                ] {
                    let key = |k: &str| format!("{path}.{family}.{k}");
                    if let Some(a) = c.alpha_cm2 {
                        v.positive(&key("alpha_cm2"), a, "a PSD coefficient in cm²")?;
                    }
                    if let Some(b) = c.beta {
                        v.positive(&key("beta"), b, "a spatial frequency")?;
                    }
                    if let Some(n) = c.exponent {
                        v.in_range(&key("exponent"), n, 0.5, 10.0, "an exponent")?;
                    }
                }
                Ok(())
            }
            IrregularitySpec::Measured(s) => {
                let key = |k: &str| format!("{path}.{k}");
                v.check(
                    !s.file.trim().is_empty(),
                    &key("file"),
                    "\"\"",
                    "must name a CSV file with columns x_m and one or more path names",
                )?;
                v.non_negative(&key("amplitude_scale"), s.amplitude_scale, "a factor")?;
                v.magnitude_at_most(
                    &key("x_offset_m"),
                    s.x_offset_m,
                    crate::case::bounds::MAX_TRACK_COORDINATE_M,
                    "a track position in metres",
                )
            }
        }
    }
}

/// Checks the shared sampling keys (`paths`: the path names as written).
fn validate_sampling(
    s: &Sampling,
    paths: &[String],
    v: &Validator<'_>,
    path: &str,
) -> Result<(), CaseError> {
    let key = |k: &str| format!("{path}.{k}");
    v.non_negative(&key("amplitude_scale"), s.amplitude_scale, "a factor")?;
    v.positive(
        &key("wavelength_min_m"),
        s.wavelength_min_m,
        "a wavelength in metres",
    )?;
    v.positive(
        &key("wavelength_max_m"),
        s.wavelength_max_m,
        "a wavelength in metres",
    )?;
    v.check(
        s.wavelength_max_m > s.wavelength_min_m,
        &key("wavelength_max_m"),
        s.wavelength_max_m,
        format!(
            "must be greater than wavelength_min_m = {}",
            s.wavelength_min_m
        ),
    )?;
    v.check(
        (1..=MAX_N_FREQUENCIES).contains(&s.n_frequencies),
        &key("n_frequencies"),
        s.n_frequencies,
        format!("must be between 1 and {MAX_N_FREQUENCIES}"),
    )?;
    let names: Vec<&str> = TrackPath::ALL.iter().map(|p| p.name()).collect();
    for (i, p) in paths.iter().enumerate() {
        let k = format!("{path}.paths[{i}]");
        if TrackPath::from_name(p).is_none() {
            let hint = closest(p, names.iter().copied())
                .map(|c| format!(" (did you mean \"{c}\"?)"))
                .unwrap_or_default();
            return Err(v.error(
                &k,
                format!("\"{p}\""),
                format!("must name a tyre path{hint}; allowed: {}", names.join(", ")),
            ));
        }
        v.check(
            !paths[..i].contains(p),
            &k,
            format!("\"{p}\""),
            "each path may be listed once",
        )?;
    }
    Ok(())
}
