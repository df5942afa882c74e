//! `[solver]`: vehicle fidelity, time integration and the simulation window.

use super::bounds::MAX_DISTANCE_M;
use super::{CaseError, Validator};
use serde::Deserialize;

/// How the train is represented.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum Fidelity {
    /// Moving constant forces (the cars' static tyre loads); no interaction.
    Force,
    /// One sprung mass per axle (simplified; see docs/model.md).
    SprungMass,
    /// The full multibody cars coupled with the bridge.
    #[default]
    Multibody,
    /// Bridge under moving forces first, then the multibody cars driven by
    /// the resulting beam motion (no feedback).
    Decoupled,
}

impl Fidelity {
    /// The kebab-case name.
    pub fn name(self) -> &'static str {
        match self {
            Fidelity::Force => "force",
            Fidelity::SprungMass => "sprung-mass",
            Fidelity::Multibody => "multibody",
            Fidelity::Decoupled => "decoupled",
        }
    }
}

/// Time-integration scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum SchemeKind {
    /// Newmark average acceleration (β = ¼, γ = ½).
    #[default]
    Newmark,
    /// HHT-α with `hht_alpha`.
    Hht,
}

fn default_approach() -> f64 {
    20.0
}
fn default_tail() -> f64 {
    1.0
}
fn default_true() -> bool {
    true
}
fn default_fade() -> f64 {
    10.0
}
fn default_max_steps() -> u64 {
    5_000_000
}
fn default_divergence() -> f64 {
    10.0
}
fn default_static_step() -> f64 {
    0.25
}

/// Solver settings.
#[derive(Debug, Clone, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SolverSpec {
    /// Vehicle fidelity: "force", "sprung-mass", "multibody" (default) or
    /// "decoupled".
    #[serde(default)]
    pub fidelity: Fidelity,
    /// "newmark" (default, average acceleration) or "hht".
    #[serde(default)]
    pub scheme: SchemeKind,
    /// HHT α in [−1/3, 0] (default −0.05; only with `scheme = "hht"`).
    pub hht_alpha: Option<f64>,
    /// Time step, s (default: chosen from the highest retained bridge mode
    /// and vehicle frequency, Δt = 1/(20 f_max) clamped to [1e-4, 2e-3] s).
    pub dt_s: Option<f64>,
    /// Distance from the front tyre to the bridge start at t = 0, m
    /// (default 20).
    #[serde(default = "default_approach")]
    pub approach_m: f64,
    /// Free vibration after the last tyre leaves the bridge, s (default 1).
    #[serde(default = "default_tail")]
    pub tail_s: f64,
    /// Keep the convective term v·∂w/∂x in the contact rate (default true;
    /// false reproduces codes that drop it).
    #[serde(default = "default_true")]
    pub convective_terms: bool,
    /// Irregularity fade-in length from the start of the run, m (default 10).
    #[serde(default = "default_fade")]
    pub irregularity_fade_in_m: f64,
    /// Upper bound on the number of steps (default 5 000 000).
    #[serde(default = "default_max_steps")]
    pub max_steps: u64,
    /// A displacement beyond this bound (m or rad) is reported as divergence
    /// (default 10).
    #[serde(default = "default_divergence")]
    pub divergence_bound_m: f64,
    /// Spacing of the standing positions of the static reference, m
    /// (default 0.25).
    #[serde(default = "default_static_step")]
    pub static_step_m: f64,
    /// How each step's coupled system is reduced: "auto" (default, the
    /// cheaper), "modes" (Schur complement on the modes) or "contacts"
    /// (Woodbury on the contacts). Both are exact.
    #[serde(default)]
    pub elimination: EliminationKind,
    /// Length of the tyre contact patch, m (default 0.2; 0 = point
    /// contact as in the seed papers). The beam motion and the surface
    /// profile are averaged over the patch, so a tyre crossing a node or a
    /// span joint does not receive an artificial kick, and roughness much
    /// shorter than the patch is enveloped.
    #[serde(default = "default_patch")]
    pub tyre_patch_length_m: f64,
    /// Tyre contact law: "linear" (default: tyres stay attached, a tensile
    /// force is reported as lift-off, as in the seed papers) or
    /// "unilateral" (a tyre whose force would be tensile lifts off with
    /// zero force and touches down again when it is compressed).
    #[serde(default)]
    pub tyre_contact: TyreContactKind,
    /// Memory a run may take, MB (default 4096): a run whose estimate
    /// (steps × recorded channels, trajectory, profiles, MCAP buffers;
    /// `simulate::memory`) exceeds it is refused before it starts.
    #[serde(default = "default_memory_budget")]
    pub memory_budget_mb: f64,
}

fn default_memory_budget() -> f64 {
    4096.0
}

fn default_patch() -> f64 {
    0.2
}

/// See [`SolverSpec::tyre_contact`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum TyreContactKind {
    /// Linear springs and dampers that never separate.
    #[default]
    Linear,
    /// Compression only: lift-off and touch-down.
    Unilateral,
}

/// See [`SolverSpec::elimination`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum EliminationKind {
    /// The cheaper of the two.
    #[default]
    Auto,
    /// Schur complement on the modes.
    Modes,
    /// Woodbury identity on the contacts.
    Contacts,
}

impl Default for SolverSpec {
    fn default() -> Self {
        SolverSpec {
            fidelity: Fidelity::default(),
            scheme: SchemeKind::default(),
            hht_alpha: None,
            dt_s: None,
            approach_m: default_approach(),
            tail_s: default_tail(),
            convective_terms: true,
            irregularity_fade_in_m: default_fade(),
            max_steps: default_max_steps(),
            divergence_bound_m: default_divergence(),
            static_step_m: default_static_step(),
            elimination: EliminationKind::Auto,
            tyre_patch_length_m: default_patch(),
            tyre_contact: TyreContactKind::Linear,
            memory_budget_mb: default_memory_budget(),
        }
    }
}

impl SolverSpec {
    /// Range checks below `path`.
    pub fn validate(&self, v: &Validator<'_>, path: &str) -> Result<(), CaseError> {
        if let Some(a) = self.hht_alpha {
            v.check(
                self.scheme == SchemeKind::Hht,
                &format!("{path}.hht_alpha"),
                a,
                "is only used with scheme = \"hht\"",
            )?;
            v.in_range(&format!("{path}.hht_alpha"), a, -1.0 / 3.0, 0.0, "HHT α")?;
        }
        if let Some(dt) = self.dt_s {
            v.in_range(
                &format!("{path}.dt_s"),
                dt,
                1e-6,
                0.1,
                "a time step in seconds",
            )?;
        }
        v.non_negative_at_most(
            &format!("{path}.approach_m"),
            self.approach_m,
            MAX_DISTANCE_M,
            "a distance in metres",
        )?;
        v.non_negative(
            &format!("{path}.tail_s"),
            self.tail_s,
            "a duration in seconds",
        )?;
        v.non_negative_at_most(
            &format!("{path}.irregularity_fade_in_m"),
            self.irregularity_fade_in_m,
            MAX_DISTANCE_M,
            "a distance in metres",
        )?;
        v.check(
            self.max_steps >= 1,
            &format!("{path}.max_steps"),
            self.max_steps,
            "must be at least 1",
        )?;
        v.positive(
            &format!("{path}.divergence_bound_m"),
            self.divergence_bound_m,
            "a displacement in metres",
        )?;
        v.in_range(
            &format!("{path}.tyre_patch_length_m"),
            self.tyre_patch_length_m,
            0.0,
            2.0,
            "a length in metres",
        )?;
        v.positive_at_most(
            &format!("{path}.memory_budget_mb"),
            self.memory_budget_mb,
            1e7,
            "a memory size in MB",
        )?;
        v.in_range(
            &format!("{path}.static_step_m"),
            self.static_step_m,
            1e-3,
            10.0,
            "a spacing in metres",
        )?;
        Ok(())
    }

    /// The integration scheme.
    pub fn scheme(&self) -> crate::integrate::scheme::Scheme {
        match self.scheme {
            SchemeKind::Newmark => crate::integrate::scheme::Scheme::average_acceleration(),
            SchemeKind::Hht => crate::integrate::scheme::Scheme::Hht {
                alpha: self.hht_alpha.unwrap_or(-0.05),
            },
        }
    }
}
