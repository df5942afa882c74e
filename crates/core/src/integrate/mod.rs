//! Time integration: Newmark and HHT-α schemes for the coupled system, and
//! vehicles on a rigid track.

pub mod coupled;
pub mod lti;
pub mod rigid_track;
pub mod scheme;

/// A simulation that failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// The response became non-finite or exceeded the divergence bound.
    #[error("the simulation diverged at t = {t_s} s (step {step}): {what} = {value}")]
    Diverged {
        /// Simulation time.
        t_s: f64,
        /// Step index.
        step: usize,
        /// Which quantity.
        what: String,
        /// Its value.
        value: f64,
    },
    /// The system cannot be set up (inconsistent dimensions, singular
    /// constant blocks).
    #[error("cannot set up the simulation: {0}")]
    Setup(String),
    /// The step matrix is singular.
    #[error("the step matrix is singular at t = {t_s} s")]
    Singular {
        /// Simulation time.
        t_s: f64,
    },
    /// The vehicle cannot be run (no static equilibrium on a rigid track).
    #[error(transparent)]
    Vehicle(#[from] crate::vehicle::VehicleError),
}
