//! Monolithic implicit integration of the coupled train–bridge system.
//!
//! Unknowns: the bridge modal coordinates q (mass-normalised modes, so the
//! modal block is diag(1), diag(2ξω), diag(ω²)) and the DOFs x_k of every
//! car k (small dense constant blocks M_k, C_k, K_k of the suspension). Each
//! tyre contact c couples them: with ψ_c(x) the modal participation of the
//! contact point along the tyre normal (see [`crate::coupling::track`]) and
//! g_c the tyre's generalized direction on its car, the compression is
//!
//! Δ_c = ψ_cᵀ q − g_cᵀ x + r_c,  Δ̇_c = ψ_cᵀ q̇ + v ψ_c′ᵀ q − g_cᵀ ẋ + v r_c′,
//!
//! and the tyre force P_c + k_c Δ_c + c_c Δ̇_c pushes the car along +normal
//! and the beam along −normal. The convective term v ψ′ᵀq (the beam's
//! displacement rate under a *moving* point is ∂w/∂t + v ∂w/∂x) is kept by
//! default; [`CoupledSystem::convective`] drops it for comparison with codes
//! that omit it.
//!
//! Every step solves the effective system K̂ Δu = R of Newmark / HHT-α
//! (total-displacement form with the matrices at t₁) by a Schur complement
//! on the modal block:
//!
//! - per car, V_k = c₀M_k + (1+α)(c₁C_k + K_k) + Σ_c w_c g_c g_cᵀ is constant
//!   (w_c = (1+α)(k_c + c₁c_c)), so V_k⁻¹, h_c = V_k⁻¹g_c and the contact
//!   matrix E_k\[c,d\] = w_c g_cᵀ h_d are computed once;
//! - the modal Schur complement is S = A_b + Σ_k Ψ_k (I − E_k) B_kᵀ with
//!   A_b diagonal, Ψ_k = \[ψ_c\] and B_k = \[w_c ψ_c + (1+α) v c_c ψ_c′\] over
//!   the car's contacts *on the bridge*, so forming it costs
//!   O(n_modes² · n_contacts) and factoring it O(n_modes³) — linear in the
//!   number of cars and contacts;
//! - Δq = S⁻¹(R_b + Σ_c w_c ψ_c g_cᵀ V⁻¹R_v), then each car's increment is
//!   Δx_k = V_k⁻¹R_k + Σ_c (b_cᵀΔq) h_c.
//!
//! All work arrays are sized once; a step allocates nothing (with
//! unilateral tyres, a step in which a tyre lifts off or touches down
//! rebuilds its car's blocks, V_k without the lifted tyres, and allocates).
//!
//! The code follows those seams: `system.rs` defines what is integrated,
//! `contact.rs` the tyre kinematics and the unilateral active set,
//! `forces.rs` the force assembly, `linear.rs` the reduced linear solve and
//! `stepper.rs` the time stepper with its observer view.

mod contact;
#[cfg(test)]
mod fixtures;
mod forces;
mod linear;
mod stepper;
mod system;

pub use stepper::{CoupledStepper, StepView};
pub use system::{
    BridgeHistory, CarBlock, ContactSpec, CoupledSystem, CurveLoading, Elimination, ModalBlock,
    MovingForce,
};
