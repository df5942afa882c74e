//! `[bridge]`: spans, track beams, bearings, piers, cross-beams, bracing,
//! mesh. The serde types are in [`spec`], the checks made when a case is
//! read in `validate`, the translation into the FE model's
//! [`BridgeInput`](crate::fe::BridgeInput) in `resolve`.
//!
//! Coordinates: x along the track, y lateral (left positive), z up.
//! `docs/case-format.md` lists every key with unit, default and allowed
//! range.

mod resolve;
pub mod spec;
mod validate;

pub(crate) use resolve::curve_alignment;
pub use resolve::{explain, resolve};
pub use spec::{
    ApproachSpec, BearingSpec, BracingSpec, BridgeSpec, CrossBeamSpec, DiaphragmSpec, PiersSpec,
};
pub(crate) use validate::curve as validate_curve;
pub use validate::validate;

/// A minimal valid bridge (one 22 m box beam on rigid bearings) as TOML,
/// for tests and examples of the other layers that need a case.
pub const MINIMAL_BRIDGE_TOML: &str = r#"
[materials.c60]
youngs_modulus_pa = 3.6e10
poisson_ratio = 0.2
density_kg_per_m3 = 2600.0

[sections.box]
kind = "box"
material = "c60"
outer_width_m = 0.85
outer_height_m = 1.5
web_thickness_m = 0.2
top_flange_thickness_m = 0.25
bottom_flange_thickness_m = 0.25

[bridge]
spans_m = [22.0]
track_beam_section = "box"
"#;
