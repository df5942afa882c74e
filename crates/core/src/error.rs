//! Top-level error of the core crate: one variant per layer.

use crate::case::CaseError;
use crate::sweep::SweepError;

/// Any error the engine reports. Bad input is always [`Error::Case`]; the CLI
/// maps it to exit status 2.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The input case (or vehicle, grid, CSV) is invalid.
    #[error(transparent)]
    Case(#[from] CaseError),
    /// The FE model cannot be built.
    #[error(transparent)]
    Fe(#[from] crate::fe::FeError),
    /// The modal analysis failed.
    #[error(transparent)]
    Modal(#[from] crate::modal::ModalError),
    /// The vehicle or train cannot be assembled.
    #[error(transparent)]
    Vehicle(#[from] crate::vehicle::VehicleError),
    /// The irregularity profile cannot be generated (a measured file that
    /// cannot be used is [`Error::Case`] instead).
    #[error(transparent)]
    Irregularity(crate::irregularity::IrregularityError),
    /// The time integration failed (divergence, singular step matrix).
    #[error(transparent)]
    Sim(#[from] crate::integrate::SimError),
    /// An index cannot be computed.
    #[error(transparent)]
    Index(#[from] crate::indices::IndexError),
    /// An output cannot be written.
    #[error(transparent)]
    Output(#[from] crate::io::OutputError),
    /// A sweep cannot run (grid, output directory).
    #[error(transparent)]
    Sweep(#[from] SweepError),
}

/// `e`'s message followed by its causes ([`std::error::Error::source`]),
/// joined by ": " as the CLI prints them (anyhow's `{:#}`): the text that
/// Python and the sweep's `error` column show. An error keeps its cause as a
/// source and does not repeat it in its own message, so this is how its
/// whole story is told in one line.
pub fn error_chain(e: &(dyn std::error::Error + 'static)) -> String {
    let mut text = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        text.push_str(": ");
        text.push_str(&c.to_string());
        cause = c.source();
    }
    text
}

/// How a failure ends the process: the one place that decides the exit
/// status of the front ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExitStatus {
    /// A computation or an output failed: 1.
    Failure,
    /// The user's input is bad (case, vehicle, grid, CSV, arguments): 2.
    BadInput,
    /// Stopped by a signal before the work was done: 130 (as for SIGINT).
    Interrupted,
    /// The run (or a case of the sweep) finished, but an index exceeds its
    /// code limit, and the user asked for it to count (`--fail-on-limit`): 3.
    LimitExceeded,
}

impl ExitStatus {
    /// The process exit code.
    pub fn code(self) -> u8 {
        match self {
            ExitStatus::Failure => 1,
            ExitStatus::BadInput => 2,
            ExitStatus::Interrupted => 130,
            ExitStatus::LimitExceeded => 3,
        }
    }
}

impl Error {
    /// The exit status this error ends the process with.
    pub fn exit_status(&self) -> ExitStatus {
        match self {
            Error::Case(_) => ExitStatus::BadInput,
            Error::Sweep(SweepError::Interrupted { .. }) => ExitStatus::Interrupted,
            Error::Sweep(e) if e.is_input_error() => ExitStatus::BadInput,
            _ => ExitStatus::Failure,
        }
    }

    /// Whether the error is the user's input (exit status 2) rather than a
    /// failure of the computation.
    pub fn is_input_error(&self) -> bool {
        self.exit_status() == ExitStatus::BadInput
    }
}

impl From<crate::irregularity::IrregularityError> for Error {
    /// A measured profile file is the user's input: a case error.
    fn from(e: crate::irregularity::IrregularityError) -> Self {
        use crate::irregularity::IrregularityError;
        match e {
            IrregularityError::Measured(m) => Error::Case(m.into()),
            other => Error::Irregularity(other),
        }
    }
}

/// Result with the core [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exit_status_is_2_for_input_130_for_a_stop_and_1_otherwise() {
        let case = Error::from(CaseError::invalid("c.toml", "train.speed_kmh", -1, "> 0"));
        assert_eq!(case.exit_status().code(), 2);
        let out_dir = Error::from(SweepError::OutDir {
            path: "out".into(),
            reason: "already holds a sweep".into(),
        });
        assert_eq!(out_dir.exit_status().code(), 2);
        let stopped = Error::from(SweepError::Interrupted {
            pending: 3,
            total: 12,
        });
        assert_eq!(stopped.exit_status(), ExitStatus::Interrupted);
        assert_eq!(stopped.exit_status().code(), 130);
        let diverged = Error::from(crate::integrate::SimError::Singular { t_s: 0.5 });
        assert_eq!(diverged.exit_status().code(), 1);
        assert!(case.is_input_error() && !stopped.is_input_error());
        // The verdict "a limit is exceeded" is none of the failures above.
        let codes = [
            ExitStatus::Failure,
            ExitStatus::BadInput,
            ExitStatus::Interrupted,
            ExitStatus::LimitExceeded,
        ]
        .map(ExitStatus::code);
        assert_eq!(codes, [1, 2, 130, 3]);
    }
}
