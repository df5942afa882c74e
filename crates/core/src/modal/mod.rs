//! Modal reduction: generalized eigenproblem K φ = ω² M φ, mode
//! classification, effective masses, modal damping.
//!
//! [`analyse`] keeps the lowest modes of a model as [`ModalOptions`] asks
//! (count and/or cut-off frequency), mass-normalised (ΦᵀMΦ = I) and
//! expanded to the full DOFs, with one damping ratio per mode from a
//! [`Damping`] model (classical damping assumed).
//!
//! ```
//! use monorail_vbi_core::internals::fe::{BridgeInput, BridgeModel, HollowBox, Material, Section, SectionShape};
//! use monorail_vbi_core::internals::modal::{self, Damping, ModalOptions};
//!
//! // One 22 m C60 box beam (0.85 m × 1.5 m) on rigid bearings.
//! let c60 = Material { youngs_modulus_pa: 3.6e10, shear_modulus_pa: 1.5e10, density_kg_per_m3: 2600.0 };
//! let shape = SectionShape::HollowBox(HollowBox {
//!     outer_width_m: 0.85, outer_height_m: 1.5, web_thickness_m: 0.2,
//!     top_flange_thickness_m: 0.25, bottom_flange_thickness_m: 0.25,
//! });
//! let input = BridgeInput::simple_span(22.0, Section::new(shape, c60), 0.425, 0.75, 0.5);
//! let bridge = BridgeModel::build(&input)?;
//! let modes = modal::analyse_bridge(&bridge, &ModalOptions::default(), &Damping::default())?;
//! // The first mode of the beam: lateral bending.
//! assert_eq!(modes.modes[0].class.kind, modal::ModeKind::LateralBending);
//! assert!((modes.frequencies_hz[0] - 3.5).abs() < 0.05);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod classify;
pub mod damping;
pub mod eigen;
pub mod report;

pub use classify::{BeamPhase, Classification, Component, Direction, ModeKind};
pub use damping::{DEFAULT_DAMPING_RATIO, Damping, ModalDamping};
pub use eigen::{DEFAULT_SHIFT, EigenPairs};
pub use report::{ModelSummary, modes_json};

use crate::fe::{BridgeModel, Model};
use faer::Mat;
use std::f64::consts::TAU;
use std::fmt;

/// Modes kept when neither a count nor a cut-off is given.
pub const DEFAULT_N_MODES: usize = 20;

/// How many modes the reduction keeps. With neither, [`DEFAULT_N_MODES`];
/// with both, at most `n_modes`, none above `cutoff_hz`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ModalOptions {
    /// Number of lowest modes to keep (≥ 1).
    pub n_modes: Option<usize>,
    /// Keep only modes up to this frequency, Hz (> 0); with no count, as
    /// many modes as lie below it.
    pub cutoff_hz: Option<f64>,
}

/// Which reference frequency of a damping model defaulted to a mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DampingReference {
    /// The first Rayleigh frequency (default: mode 1).
    RayleighFirst,
    /// The second Rayleigh frequency (default: mode 2).
    RayleighSecond,
    /// The reference of stiffness-proportional damping (default: mode 1).
    StiffnessProportional,
}

impl DampingReference {
    /// The mode (1-based) whose frequency the reference defaults to.
    pub fn default_mode(self) -> usize {
        match self {
            DampingReference::RayleighSecond => 2,
            _ => 1,
        }
    }
}

/// Errors of the modal analysis.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ModalError {
    /// The eigensolver did not converge.
    #[error("the eigensolver did not converge: {0}")]
    NotConverged(String),
    /// More modes asked for than the sparse solver can find on a model too
    /// large for the dense one.
    #[error(
        "{requested} modes asked for on {n_free} free DOFs: the sparse eigensolver finds at most {max_modes} on a model of this size"
    )]
    TooManyModes {
        /// Modes asked for.
        requested: usize,
        /// Free DOFs of the model.
        n_free: usize,
        /// The most the solver can find.
        max_modes: usize,
    },
    /// The Krylov–Schur iteration stopped with fewer converged pairs than
    /// asked for.
    #[error("the eigensolver converged {converged} of {wanted} eigenpairs")]
    PartlyConverged {
        /// Pairs converged.
        converged: usize,
        /// Pairs asked for.
        wanted: usize,
    },
    /// An eigenpair is not accurate enough.
    #[error("mode {mode}: relative residual {residual:.2e} exceeds {limit:.0e}")]
    Inaccurate {
        /// Mode (1-based).
        mode: usize,
        /// ‖Kφ − λMφ‖ / ‖Kφ‖.
        residual: f64,
        /// Accepted limit.
        limit: f64,
    },
    /// The cut-off lies below the first natural frequency: no mode is kept.
    #[error("the cut-off {cutoff_hz} Hz lies below the first natural frequency, {first_hz:.4} Hz")]
    CutoffBelowFirstMode {
        /// The cut-off, Hz.
        cutoff_hz: f64,
        /// The first natural frequency, Hz.
        first_hz: f64,
    },
    /// A damping reference frequency left to the model needs a mode the
    /// model does not have with a positive frequency.
    #[error(
        "the damping model needs the frequency of mode {mode}, which the model does not have with a positive frequency"
    )]
    NoModeForDamping {
        /// Which reference frequency.
        reference: DampingReference,
        /// The mode it defaults to (1-based).
        mode: usize,
    },
    /// The two Rayleigh frequencies coincide.
    #[error("the second Rayleigh frequency {frequency_2_hz} Hz equals the first")]
    CoincidentRayleighFrequencies {
        /// The second frequency, Hz.
        frequency_2_hz: f64,
    },
}

/// A soft event of the analysis (kept in [`ModalBasis::notes`]).
#[derive(Debug, Clone, PartialEq)]
pub enum ModalNote {
    /// More modes were asked for than the model has free DOFs: all kept.
    ModesExceedFreeDofs {
        /// Modes asked for.
        requested: usize,
        /// Free DOFs of the model.
        n_free: usize,
    },
    /// Some of the modes asked for lie above the cut-off and were dropped.
    ModesAboveCutoff {
        /// Modes dropped.
        dropped: usize,
        /// Modes asked for.
        requested: usize,
        /// The cut-off, Hz.
        cutoff_hz: f64,
    },
    /// A mode at ≈ 0 Hz: the structure is a mechanism.
    ZeroFrequencyMode,
    /// A per-mode damping list shorter than the modes: the rest take its
    /// last value.
    ShortRatioList {
        /// Ratios given.
        given: usize,
        /// Modes kept.
        n_modes: usize,
        /// The value the rest take.
        last: f64,
    },
}

impl fmt::Display for ModalNote {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModalNote::ModesExceedFreeDofs { requested, n_free } => write!(
                f,
                "{requested} modes asked for exceed the {n_free} free DOFs: all {n_free} modes kept"
            ),
            ModalNote::ModesAboveCutoff {
                dropped,
                requested,
                cutoff_hz,
            } => write!(
                f,
                "{dropped} of the {requested} requested modes lie above the cut-off {cutoff_hz} Hz and were dropped"
            ),
            ModalNote::ZeroFrequencyMode => f.write_str(ZERO_FREQUENCY_WARNING),
            ModalNote::ShortRatioList {
                given,
                n_modes,
                last,
            } => write!(
                f,
                "{given} damping ratios for {n_modes} modes: modes {}..{n_modes} take the last value {last}",
                given + 1
            ),
        }
    }
}

/// The text of [`ModalNote::ZeroFrequencyMode`].
pub const ZERO_FREQUENCY_WARNING: &str =
    "a mode at ≈ 0 Hz: the structure is a mechanism (check bearings set to \"free\")";

/// Residual above which a mode is rejected (an error, not a warning).
pub const RESIDUAL_LIMIT: f64 = 1e-6;

/// One retained mode.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeInfo {
    /// 1-based index.
    pub index: usize,
    /// Natural frequency, Hz.
    pub frequency_hz: f64,
    /// Damping ratio.
    pub damping_ratio: f64,
    /// What it is.
    pub class: Classification,
    /// Participation factors Γ along x, y, z, kg^½.
    pub participation: [f64; 3],
    /// Effective modal mass Γ² over the total mass, along x, y, z.
    pub effective_mass_fraction: [f64; 3],
    /// Sum of the effective mass fractions up to this mode.
    pub cumulative_mass_fraction: [f64; 3],
    /// ‖Kφ − λMφ‖ / ‖Kφ‖ (see [`eigen::RIGID_FLOOR`] for rigid-body modes).
    pub residual: f64,
}

/// The retained modes of a model.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct ModalBasis {
    /// Natural frequencies, Hz, ascending.
    pub frequencies_hz: Vec<f64>,
    /// Circular frequencies ω, rad/s.
    pub omega_rad_s: Vec<f64>,
    /// Modal damping ratios.
    pub damping_ratios: Vec<f64>,
    /// C = a₀M + a₁K coefficients where the damping model has them.
    pub rayleigh: Option<(f64, f64)>,
    /// Mass-normalised shapes on the full DOFs (n_full × n_modes).
    pub shapes: Mat<f64>,
    /// Per mode: classification, effective masses, residual.
    pub modes: Vec<ModeInfo>,
    /// Mass a rigid translation carries (Σ over all elements), kg.
    pub total_mass_kg: f64,
    /// Soft events: modes cut by the frequency limit, short damping lists…
    pub notes: Vec<ModalNote>,
    /// The notes as text for the user (the case layer words them in the
    /// file's keys).
    pub warnings: Vec<String>,
}

impl ModalBasis {
    /// Number of retained modes.
    pub fn n_modes(&self) -> usize {
        self.frequencies_hz.len()
    }

    /// Shape of mode `j` (0-based) on the full DOFs.
    pub fn shape(&self, j: usize) -> Vec<f64> {
        (0..self.shapes.nrows())
            .map(|i| self.shapes[(i, j)])
            .collect()
    }

    /// Largest |φᵢⱼ| over the full DOFs of each mode j (m or rad per unit
    /// modal coordinate): a mass-normalised coordinate qⱼ is in m·kg^½, so
    /// qⱼ times this is the mode's largest physical displacement.
    pub fn peak_amplitudes(&self) -> Vec<f64> {
        (0..self.n_modes())
            .map(|j| {
                (0..self.shapes.nrows())
                    .map(|i| self.shapes[(i, j)].abs())
                    .fold(0.0, f64::max)
            })
            .collect()
    }
}

/// Solves for the lowest `n` modes (free DOFs), using the dense solver for
/// very small models.
fn solve(model: &Model, n: usize) -> Result<EigenPairs, ModalError> {
    let n_free = model.dofs.n_free();
    if n_free <= 60 {
        return eigen::dense_shift_invert(&model.k, &model.m, n, DEFAULT_SHIFT);
    }
    eigen::lowest_modes(&model.k, &model.m, n, DEFAULT_SHIFT)
}

/// The modes of a bridge model, as `options` and `damping` ask (the
/// in-phase / anti-phase label compares its two track beams node by node).
pub fn analyse_bridge(
    bridge: &BridgeModel,
    options: &ModalOptions,
    damping: &Damping,
) -> Result<ModalBasis, ModalError> {
    let beam_nodes: Vec<Vec<usize>> = bridge
        .track_beams
        .iter()
        .map(|g| {
            g.spans
                .iter()
                .flat_map(|s| s.nodes.iter().copied())
                .collect()
        })
        .collect();
    analyse(&bridge.model, options, damping, &beam_nodes)
}

/// Modal analysis of `model` as `options` and `damping` ask. `beam_nodes`:
/// for two track beams, their axis nodes in matching order (for the
/// in-phase / anti-phase label; may be empty). A cut-off below the first
/// mode and damping defaults that need missing modes are errors.
pub fn analyse(
    model: &Model,
    options: &ModalOptions,
    damping: &Damping,
    beam_nodes: &[Vec<usize>],
) -> Result<ModalBasis, ModalError> {
    let n_free = model.dofs.n_free();
    let mut notes = Vec::new();
    let requested = options.n_modes.unwrap_or(DEFAULT_N_MODES);
    if requested > n_free {
        notes.push(ModalNote::ModesExceedFreeDofs { requested, n_free });
    }
    let mut n = requested.min(n_free);
    let mut pairs = solve(model, n)?;
    if let Some(fc) = options.cutoff_hz {
        let lc = (TAU * fc).powi(2);
        // Cut-off only: widen until a mode above the cut-off is found.
        while options.n_modes.is_none()
            && n < n_free
            && pairs.eigenvalues.last().is_some_and(|l| *l <= lc)
        {
            n = (2 * n).min(n_free);
            pairs = solve(model, n)?;
        }
        let keep = pairs.eigenvalues.iter().take_while(|l| **l <= lc).count();
        if keep == 0 {
            let f1 = pairs
                .eigenvalues
                .first()
                .map_or(0.0, |l| l.max(0.0).sqrt() / TAU);
            return Err(ModalError::CutoffBelowFirstMode {
                cutoff_hz: fc,
                first_hz: f1,
            });
        }
        if keep < pairs.eigenvalues.len() && options.n_modes.is_some() {
            notes.push(ModalNote::ModesAboveCutoff {
                dropped: pairs.eigenvalues.len() - keep,
                requested: pairs.eigenvalues.len(),
                cutoff_hz: fc,
            });
        }
        pairs.eigenvalues.truncate(keep);
        pairs.residuals.truncate(keep);
        pairs.vectors = pairs.vectors.subcols(0, keep).to_owned();
    }
    for (j, r) in pairs.residuals.iter().enumerate() {
        if r.is_nan() || *r > RESIDUAL_LIMIT {
            return Err(ModalError::Inaccurate {
                mode: j + 1,
                residual: *r,
                limit: RESIDUAL_LIMIT,
            });
        }
    }
    let n_modes = pairs.eigenvalues.len();
    let omega: Vec<f64> = pairs
        .eigenvalues
        .iter()
        .map(|l| l.max(0.0).sqrt())
        .collect();
    if omega.iter().any(|w| *w < 1e-3) {
        notes.push(ModalNote::ZeroFrequencyMode);
    }
    let damp = damping::modal_damping(damping, &omega)?;
    notes.extend(damp.notes.iter().cloned());

    let n_full = model.dofs.n_full();
    let mut shapes = Mat::<f64>::zeros(n_full, n_modes);
    let mut free = vec![0.0; n_free];
    let mut full = vec![0.0; n_full];
    let rigid = [0, 1, 2].map(|d| model.rigid_translation(d));
    let total = model.mass_inner(&rigid[2], &rigid[2]);
    let mut modes = Vec::with_capacity(n_modes);
    let mut cumulative = [0.0; 3];
    for j in 0..n_modes {
        for (i, f) in free.iter_mut().enumerate() {
            *f = pairs.vectors[(i, j)];
        }
        model.dofs.expand(&free, &mut full);
        for (i, x) in full.iter().enumerate() {
            shapes[(i, j)] = *x;
        }
        let gamma = classify::participation(model, &full, &rigid);
        let fraction = gamma.map(|g| if total > 0.0 { g * g / total } else { 0.0 });
        for d in 0..3 {
            cumulative[d] += fraction[d];
        }
        modes.push(ModeInfo {
            index: j + 1,
            frequency_hz: omega[j] / TAU,
            damping_ratio: damp.ratios[j],
            class: classify::classify(model, &full, beam_nodes),
            participation: gamma,
            effective_mass_fraction: fraction,
            cumulative_mass_fraction: cumulative,
            residual: pairs.residuals[j],
        });
    }
    Ok(ModalBasis {
        frequencies_hz: omega.iter().map(|w| w / TAU).collect(),
        omega_rad_s: omega,
        damping_ratios: damp.ratios,
        rayleigh: damp.rayleigh,
        shapes,
        modes,
        total_mass_kg: total,
        warnings: notes.iter().map(ToString::to_string).collect(),
        notes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fe::section::rectangle_torsion_constant;
    use crate::fe::{BridgeInput, Material, Rectangle, Section, SectionShape};
    use std::f64::consts::PI;

    /// A 20 m simple span of a solid 0.6 m × 1.2 m C30 beam, classical
    /// (Euler–Bernoulli, no rotary inertia), analysed without any case file.
    /// References (Clough & Penzien §18-2): bending f₁ = (π/L)² √(EI/m̄)/2π
    /// about each axis; torsion between two forks f₁ = (π/L) √(GJ/J_m)/2π,
    /// J_m = ρ(I_y + I_z); first-mode effective mass 8/π² of the total.
    /// Tolerances: 10⁻⁶ for bending (cubic elements, error ∝ (πh/L)⁴),
    /// 10⁻³ for torsion (linear elements, error ≈ (πh/L)²/24 = 2.6·10⁻⁴).
    #[test]
    fn simple_span_input_has_the_classical_frequencies() {
        let (l, w, h) = (20.0f64, 0.6f64, 1.2f64);
        let c30 = Material {
            youngs_modulus_pa: 3.0e10,
            shear_modulus_pa: 3.0e10 / 2.4,
            density_kg_per_m3: 2500.0,
        };
        let section = Section::new(
            SectionShape::Rectangle(Rectangle {
                width_m: w,
                height_m: h,
            }),
            c30,
        );
        let mut input = BridgeInput::simple_span(l, section, w / 2.0, h / 2.0, 0.5);
        input.shear_deformation = false;
        input.rotary_inertia = false;
        let bridge = crate::fe::BridgeModel::build(&input).unwrap();
        let options = ModalOptions {
            n_modes: Some(12),
            cutoff_hz: None,
        };
        let basis = analyse_bridge(&bridge, &options, &Damping::Constant { ratio: 0.03 }).unwrap();
        assert!(basis.notes.is_empty(), "{:?}", basis.notes);
        assert!(basis.damping_ratios.iter().all(|r| *r == 0.03));

        let (e, g, rho) = (3.0e10, 3.0e10 / 2.4, 2500.0);
        let (iy, iz) = (w * h.powi(3) / 12.0, h * w.powi(3) / 12.0);
        let m = rho * w * h;
        let bending = |i: f64| (PI / l).powi(2) * (e * i / m).sqrt() / TAU;
        let j = rectangle_torsion_constant(w, h);
        let torsion = (PI / l) * (g * j / (rho * (iy + iz))).sqrt() / TAU;
        let first = |kind: ModeKind| {
            basis
                .modes
                .iter()
                .find(|m| m.class.kind == kind)
                .unwrap_or_else(|| panic!("no {kind:?} mode"))
        };
        for (kind, exact, tol) in [
            (ModeKind::VerticalBending, bending(iy), 1e-6),
            (ModeKind::LateralBending, bending(iz), 1e-6),
            (ModeKind::Torsion, torsion, 1e-3),
        ] {
            let f = first(kind).frequency_hz;
            assert!((f / exact - 1.0).abs() < tol, "{kind:?}: {f} vs {exact} Hz");
        }
        let vertical = first(ModeKind::VerticalBending);
        let fraction = vertical.effective_mass_fraction[2];
        assert!(
            (fraction / (8.0 / (PI * PI)) - 1.0).abs() < 1e-5,
            "{fraction}"
        );
        // Mass-normalised shapes: φᵀ M φ = 1.
        let phi = basis.shape(vertical.index - 1);
        assert!((bridge.model.mass_inner(&phi, &phi) - 1.0).abs() < 1e-9);
        // The batched Gram matrix is the same element sums as mass_inner.
        let fields: Vec<Vec<f64>> = (0..basis.n_modes().min(6))
            .map(|j| basis.shape(j))
            .collect();
        let gram = bridge.model.mass_gram(&fields);
        for (i, vi) in fields.iter().enumerate() {
            for (j, vj) in fields.iter().enumerate() {
                let one = bridge.model.mass_inner(vi, vj);
                assert!(
                    (gram[(i, j)] - one).abs() < 1e-12,
                    "({i}, {j}): {} vs {one}",
                    gram[(i, j)]
                );
            }
        }
        // A cut-off below the first mode keeps nothing: an error with both
        // frequencies.
        let low = ModalOptions {
            n_modes: None,
            cutoff_hz: Some(1.0),
        };
        assert!(matches!(
            analyse_bridge(&bridge, &low, &Damping::default()),
            Err(ModalError::CutoffBelowFirstMode { cutoff_hz, first_hz })
                if cutoff_hz == 1.0 && (first_hz / bending(iz) - 1.0).abs() < 1e-6
        ));
    }
}
