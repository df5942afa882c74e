//! Running-surface irregularity input: `[irregularity]` with
//! `kind = "none" | "iso8608" | "aar" | "lee-kim" | "measured"`.
//!
//! The serde types are in [`spec`], the checks in `validate`, the
//! translation into the [`ProfileRequest`](crate::irregularity::ProfileRequest)
//! that [`crate::irregularity::generate`] samples in `resolve`. The spectra,
//! their units and how each tyre path is generated are described in
//! `crate::irregularity` and in `docs/model.md`; every key is listed in
//! `docs/case-format.md`.

mod resolve;
pub mod spec;
#[cfg(test)]
mod tests;
mod validate;

pub use crate::irregularity::iso8608::IsoClass;
pub use crate::irregularity::lee_kim::FrequencyUnit;
pub use crate::irregularity::{LeftRight, SamplingMethod};
pub use spec::{
    AarSpec, DEFAULT_N_FREQUENCIES, DEFAULT_WAVELENGTH_MAX_M, DEFAULT_WAVELENGTH_MIN_M,
    Iso8608Spec, LeeKimCoefficientsSpec, LeeKimSpec, MAX_N_FREQUENCIES, MeasuredSpec, NoneSpec,
};

crate::tagged_enum! {
    /// Irregularity model of the running, guide and stabilizing surfaces
    /// (default: `none`).
    pub enum IrregularitySpec (tag = "kind") {
        /// A perfectly smooth track (every profile is zero).
        None(NoneSpec) = "none",
        /// ISO 8608 / GB/T 7031 road-roughness classes A–H (seed 001 eq 3).
        Iso8608(Iso8608Spec) = "iso8608",
        /// AAR/FRA track classes 1–6 with the running-surface conversion of
        /// seed 001 eq 5.
        Aar(AarSpec) = "aar",
        /// The Lee–Kim measured monorail spectrum (seed 001 eq 6, seed 003 §2.4).
        LeeKim(LeeKimSpec) = "lee-kim",
        /// A measured profile read from a CSV file.
        Measured(MeasuredSpec) = "measured",
    }
}

impl Default for IrregularitySpec {
    fn default() -> Self {
        IrregularitySpec::None(NoneSpec {})
    }
}
