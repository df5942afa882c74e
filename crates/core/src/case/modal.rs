//! `[modal]`: how many modes the modal reduction keeps; and the modal
//! analysis' errors and notes in the file's terms.

use super::{CaseError, Validator};
use crate::modal::{ModalError, ModalNote, ModalOptions, ZERO_FREQUENCY_WARNING};
use serde::Deserialize;

/// How many modes the modal reduction keeps. With neither key, 20 modes;
/// with both, at most `n_modes`, none above `cutoff_hz`.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ModalSpec {
    /// Number of lowest modes to keep (≥ 1).
    #[serde(default)]
    pub n_modes: Option<usize>,
    /// Keep only modes up to this frequency, Hz (> 0; must lie above the
    /// first natural frequency).
    #[serde(default)]
    pub cutoff_hz: Option<f64>,
}

/// Checks `[modal]`.
pub fn validate(m: &ModalSpec, v: &Validator<'_>) -> Result<(), CaseError> {
    if let Some(n) = m.n_modes {
        v.check(
            (1..=10_000).contains(&n),
            "modal.n_modes",
            n,
            "must be a number of modes from 1 to 10000",
        )?;
    }
    v.opt_positive("modal.cutoff_hz", m.cutoff_hz, "a frequency in Hz")
}

impl ModalSpec {
    /// The options of the modal analysis.
    pub fn options(&self) -> ModalOptions {
        ModalOptions {
            n_modes: self.n_modes,
            cutoff_hz: self.cutoff_hz,
        }
    }
}

/// A note of the modal analysis, worded with the keys of `[modal]` and
/// `[damping]`.
pub fn describe(note: &ModalNote) -> String {
    match note {
        ModalNote::ModesExceedFreeDofs { requested, n_free } => format!(
            "modal.n_modes = {requested} exceeds the {n_free} free DOFs: all {n_free} modes kept"
        ),
        ModalNote::ModesAboveCutoff {
            dropped,
            requested,
            cutoff_hz,
        } => format!(
            "{dropped} of the {requested} requested modes lie above modal.cutoff_hz = {cutoff_hz} Hz and were dropped"
        ),
        ModalNote::ZeroFrequencyMode => ZERO_FREQUENCY_WARNING.to_string(),
        ModalNote::ShortRatioList {
            given,
            n_modes,
            last,
        } => format!(
            "damping.ratios lists {given} ratios for {n_modes} modes: modes {}..{n_modes} take the last value {last}",
            given + 1
        ),
    }
}

/// A modal-analysis error worded against the key that causes it, where
/// there is one (`[modal]` or `[damping]`); others unchanged. An eigen solve
/// that cannot find the modes asked for blames `modal.n_modes` (or
/// `modal.cutoff_hz` when only that is set) and says what to try.
pub fn explain(e: ModalError, spec: &ModalSpec, v: &Validator<'_>) -> crate::Error {
    let (key, value) = match (spec.n_modes, spec.cutoff_hz) {
        (None, Some(fc)) => ("modal.cutoff_hz", fc.to_string()),
        (n, _) => (
            "modal.n_modes",
            n.unwrap_or(crate::modal::DEFAULT_N_MODES).to_string(),
        ),
    };
    const TRY: &str = "ask for fewer modes (modal.n_modes) or a lower modal.cutoff_hz: \
                       the highest modes of a fine mesh are not resolved to the residual limit";
    match e {
        ModalError::TooManyModes {
            n_free, max_modes, ..
        } => v
            .error(
                key,
                value,
                format!(
                    "the model has {n_free} free DOFs, too many for the dense eigensolver \
                     (at most {}), and the sparse one finds at most {max_modes} modes: \
                     ask for at most {max_modes} modes (modal.n_modes) or a lower modal.cutoff_hz",
                    crate::modal::eigen::DENSE_FALLBACK_MAX_DOFS
                ),
            )
            .into(),
        e @ (ModalError::Inaccurate { .. } | ModalError::PartlyConverged { .. }) => {
            v.error(key, value, format!("{e}; {TRY}")).into()
        }
        ModalError::CutoffBelowFirstMode {
            cutoff_hz,
            first_hz,
        } => v
            .error(
                "modal.cutoff_hz",
                cutoff_hz,
                format!("must lie above the first natural frequency, {first_hz:.4} Hz"),
            )
            .into(),
        e => match super::damping::explain(&e, v) {
            Some(c) => c.into(),
            None => e.into(),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn notes_are_worded_with_the_keys() {
        let v = ModalNote::ModesAboveCutoff {
            dropped: 2,
            requested: 30,
            cutoff_hz: 6.0,
        };
        assert_eq!(
            describe(&v),
            "2 of the 30 requested modes lie above modal.cutoff_hz = 6 Hz and were dropped"
        );
        let e = explain(
            ModalError::CutoffBelowFirstMode {
                cutoff_hz: 0.5,
                first_hz: 3.123456,
            },
            &ModalSpec::default(),
            &Validator::new("c.toml"),
        );
        assert_eq!(
            e.to_string(),
            "c.toml: key `modal.cutoff_hz` = 0.5: must lie above the first natural frequency, 3.1235 Hz"
        );
        let spec = ModalSpec {
            n_modes: Some(800),
            cutoff_hz: None,
        };
        let e = explain(
            ModalError::Inaccurate {
                mode: 800,
                residual: 9.17e-3,
                limit: 1e-6,
            },
            &spec,
            &Validator::new("c.toml"),
        );
        assert!(e.is_input_error());
        let text = e.to_string();
        assert!(
            text.starts_with("c.toml: key `modal.n_modes` = 800: mode 800: relative residual")
                && text.contains("ask for fewer modes"),
            "{text}"
        );
        let spec = ModalSpec {
            n_modes: None,
            cutoff_hz: Some(400.0),
        };
        let e = explain(
            ModalError::TooManyModes {
                requested: 6000,
                n_free: 9000,
                max_modes: 4489,
            },
            &spec,
            &Validator::new("c.toml"),
        );
        assert!(e.is_input_error());
        let text = e.to_string();
        assert!(
            text.starts_with("c.toml: key `modal.cutoff_hz` = 400: the model has 9000 free DOFs")
                && text.contains("at most 4489 modes"),
            "{text}"
        );
    }
}
