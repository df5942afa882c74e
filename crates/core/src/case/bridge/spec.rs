//! The serde types of `[bridge]`: spans, track beams, bearings, piers,
//! cross-beams, diaphragms, bracing.

use crate::fe::{
    BracingPattern, Continuity, ExpansionJoints, FixedEnd, MassMatrix, PierBase, Restraint,
    SupportKind,
};
use serde::Deserialize;

/// The bearings under every track-beam end: six components in global axes
/// between a point below the beam's shear centre and the seat (pier cap or
/// ground).
#[derive(Debug, Clone, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BearingSpec {
    /// Longitudinal (x) at the fixed bearing, N/m (default `"rigid"`).
    #[serde(default = "rigid")]
    pub longitudinal_fixed_n_per_m: Restraint,
    /// Longitudinal (x) at the free (expansion) bearing, N/m (default `"free"`).
    #[serde(default = "free")]
    pub longitudinal_free_n_per_m: Restraint,
    /// Lateral (y), N/m (default `"rigid"`).
    #[serde(default = "rigid")]
    pub lateral_n_per_m: Restraint,
    /// Vertical (z), N/m (default `"rigid"`).
    #[serde(default = "rigid")]
    pub vertical_n_per_m: Restraint,
    /// Torsion (rotation about x), N·m/rad (default `"rigid"`: the pair of
    /// bearings at a beam end acts as a torsional fork).
    #[serde(default = "rigid")]
    pub torsion_n_m_per_rad: Restraint,
    /// Rotation about the lateral axis y (vertical bending), N·m/rad
    /// (default `"free"`).
    #[serde(default = "free")]
    pub rotation_y_n_m_per_rad: Restraint,
    /// Rotation about the vertical axis z, N·m/rad (default `"free"`).
    #[serde(default = "free")]
    pub rotation_z_n_m_per_rad: Restraint,
    /// Which end of each simply supported span is longitudinally fixed
    /// (default `"start"`).
    #[serde(default)]
    pub fixed_end: FixedEnd,
    /// Continuous girders: index of the support with the fixed bearing
    /// (default 0).
    #[serde(default)]
    pub fixed_support: usize,
    /// Distance of the bearing point below the track beam's axis (shear
    /// centre), m; a rigid offset. Default: the beam's soffit (the part of
    /// the section height below the axis), 0 for sections without height.
    #[serde(default)]
    pub offset_below_axis_m: Option<f64>,
}

fn rigid() -> Restraint {
    Restraint::Rigid
}
fn free() -> Restraint {
    Restraint::Free
}

impl Default for BearingSpec {
    fn default() -> Self {
        BearingSpec {
            longitudinal_fixed_n_per_m: Restraint::Rigid,
            longitudinal_free_n_per_m: Restraint::Free,
            lateral_n_per_m: Restraint::Rigid,
            vertical_n_per_m: Restraint::Rigid,
            torsion_n_m_per_rad: Restraint::Rigid,
            rotation_y_n_m_per_rad: Restraint::Free,
            rotation_z_n_m_per_rad: Restraint::Free,
            fixed_end: FixedEnd::Start,
            fixed_support: 0,
            offset_below_axis_m: None,
        }
    }
}

impl BearingSpec {
    /// The six components in the order (x, y, z, rx, ry, rz) for a fixed
    /// (`true`) or free bearing, with their key names.
    pub fn components(&self, fixed: bool) -> [(Restraint, &'static str); 6] {
        [
            if fixed {
                (
                    self.longitudinal_fixed_n_per_m,
                    "longitudinal_fixed_n_per_m",
                )
            } else {
                (self.longitudinal_free_n_per_m, "longitudinal_free_n_per_m")
            },
            (self.lateral_n_per_m, "lateral_n_per_m"),
            (self.vertical_n_per_m, "vertical_n_per_m"),
            (self.torsion_n_m_per_rad, "torsion_n_m_per_rad"),
            (self.rotation_y_n_m_per_rad, "rotation_y_n_m_per_rad"),
            (self.rotation_z_n_m_per_rad, "rotation_z_n_m_per_rad"),
        ]
    }
}

/// Piers: one vertical column per pier support line, on the bridge centre
/// line (y = 0), carrying a rigid cap on which the bearings sit.
#[derive(Debug, Clone, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PiersSpec {
    /// Column height in m (base to the underside of the cap): one value for
    /// every pier, or one per pier support in x order.
    pub heights_m: Vec<f64>,
    /// Column section; its `width_m` is lateral (y), its `height_m`
    /// longitudinal (x).
    pub section: String,
    /// Height of the rigid cap from the column top to the bearing seats, m
    /// (default 0).
    #[serde(default)]
    pub cap_height_m: f64,
    /// Mass of the cap in kg, lumped at half the cap height (default 0).
    #[serde(default)]
    pub cap_mass_kg: f64,
    /// Mass moments of inertia of the cap about global x, y, z through its
    /// centroid, kg·m² (default zeros).
    #[serde(default)]
    pub cap_inertia_kg_m2: [f64; 3],
    /// Foot of the column: `"fixed"` (default) or `"pinned"`.
    #[serde(default)]
    pub base: PierBase,
}

/// Cross-beams connecting the two track beams at given positions of every
/// span (or of the listed spans).
#[derive(Debug, Clone, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CrossBeamSpec {
    /// Section of the cross-beam (its local z is vertical, its width_m
    /// along x).
    pub section: String,
    /// Positions as fractions of the span length, each in [0, 1].
    pub span_fractions: Vec<f64>,
    /// Height of the cross-beam axis above the track-beam axes, m
    /// (default 0), from the soffit to the running surface: the axis meets
    /// the beams' inner faces, which its rigid arms tie it to.
    #[serde(default)]
    pub z_offset_m: f64,
    /// Spans (0-based) that have these cross-beams (default all).
    #[serde(default)]
    pub spans: Option<Vec<usize>>,
}

/// Diaphragms (inner cross-beams) of the track beams at given positions of
/// every span (or of the listed spans): either a rigid point mass on the
/// beam axis (`mass_kg`: the beam element keeps its section undistorted,
/// which is what a diaphragm ensures, so only its mass is added), or a
/// segment of the beam `thickness_m` long with its own `section` (the solid
/// section where the diaphragm fills a hollow beam: stiffness and mass).
#[derive(Debug, Clone, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DiaphragmSpec {
    /// Positions as fractions of the span length, each in [0, 1].
    pub span_fractions: Vec<f64>,
    /// Mass of one diaphragm as a point mass, kg (> 0; not with `section`).
    #[serde(default)]
    pub mass_kg: Option<f64>,
    /// Its moments of inertia about global x, y, z, kg·m² (default zeros;
    /// with `mass_kg`).
    #[serde(default)]
    pub inertia_kg_m2: Option<[f64; 3]>,
    /// Section of the track beam over the diaphragm (with `thickness_m`).
    #[serde(default)]
    pub section: Option<String>,
    /// Length of the diaphragm along the beam, m (with `section`).
    #[serde(default)]
    pub thickness_m: Option<f64>,
    /// Spans (0-based) that have these diaphragms (default all).
    #[serde(default)]
    pub spans: Option<Vec<usize>>,
}

/// Plan bracing between the two track beams: diagonals over equal panels.
#[derive(Debug, Clone, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BracingSpec {
    /// Section of the diagonals (and struts).
    pub section: String,
    /// Number of equal panels per span (≥ 1).
    pub panels_per_span: usize,
    /// `"x"` (default) or `"warren"`.
    #[serde(default)]
    pub pattern: BracingPattern,
    /// Height of the bracing plane above the track-beam axes, m (default 0;
    /// negative is below).
    #[serde(default)]
    pub z_offset_m: f64,
    /// Add transverse struts at the panel points (default false).
    #[serde(default)]
    pub struts: bool,
}

/// Approach spans: neighbouring spans of the viaduct modelled beyond the
/// judged ones, so that the train arrives on and leaves onto what the real
/// line has (`[bridge.approach]`). They repeat the adjacent end span (length,
/// section, bearings, piers, cross-beams, diaphragms, bracing, expansion
/// joints) and stand on the same end piers; indices judge only the spans of
/// `spans_m`.
#[derive(Debug, Clone, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ApproachSpec {
    /// Modelled spans at each end (0 to 10; 0 = none).
    pub spans_per_end: usize,
    /// What carries the outer end of the outermost approach span:
    /// `"abutment"` (default) or `"pier"`.
    #[serde(default = "abutment")]
    pub outer_support: SupportKind,
}

fn abutment() -> SupportKind {
    SupportKind::Abutment
}

/// The bridge: spans, track beams and what supports them.
#[derive(Debug, Clone, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BridgeSpec {
    /// Span lengths in m, bearing to bearing, in x order (≥ 1 span).
    pub spans_m: Vec<f64>,
    /// `"simply-supported"` (default) or `"continuous"`.
    #[serde(default)]
    pub continuity: Continuity,
    /// Section of the track beams.
    pub track_beam_section: String,
    /// Number of parallel track beams, 1 or 2 (default 1).
    #[serde(default = "one")]
    pub track_beams: usize,
    /// Centre distance of two track beams, m (required for 2 beams).
    #[serde(default)]
    pub beam_spacing_m: Option<f64>,
    /// Target element length, m (default 0.5). Nodes are also placed at span
    /// ends, quarter points, cross-beam and bracing positions.
    #[serde(default = "default_element_length")]
    pub element_length_m: f64,
    /// Timoshenko shear deformation (default true); false gives
    /// Euler–Bernoulli elements.
    #[serde(default = "yes")]
    pub shear_deformation: bool,
    /// `"consistent"` (default) or `"lumped"`.
    #[serde(default)]
    pub mass_matrix: MassMatrix,
    /// Rotary inertia ρI of the bending rotations (default true; false
    /// gives the classical beams without it, for checks against closed
    /// forms). Torsional inertia is always included.
    #[serde(default = "yes")]
    pub rotary_inertia: bool,
    /// Height of the running surface above the track-beam axis, m (default:
    /// the part of the section height above the axis).
    #[serde(default)]
    pub running_surface_height_m: Option<f64>,
    /// Half-width of the track beam (axis to side face), m (default: half
    /// the section width).
    #[serde(default)]
    pub half_width_m: Option<f64>,
    /// What each support line (span ends, `spans_m.len() + 1` of them) sits
    /// on: `"abutment"` or `"pier"`. Default: all piers if `[bridge.piers]`
    /// is given, else all abutments.
    #[serde(default)]
    pub supports: Option<Vec<SupportKind>>,
    /// Bearings under every beam end.
    #[serde(default)]
    pub bearings: BearingSpec,
    /// Piers (optional).
    #[serde(default)]
    pub piers: Option<PiersSpec>,
    /// Cross-beams between two track beams (optional, repeatable).
    #[serde(default)]
    pub cross_beams: Vec<CrossBeamSpec>,
    /// Diaphragms inside the track beams (optional, repeatable).
    #[serde(default)]
    pub diaphragms: Vec<DiaphragmSpec>,
    /// Plan bracing between two track beams (optional).
    #[serde(default)]
    pub bracing: Option<BracingSpec>,
    /// Adjacent span ends over a pier: `"independent"` (default) or
    /// `"lateral-coupled"`.
    #[serde(default)]
    pub expansion_joints: ExpansionJoints,
    /// Modelled approach spans beyond the judged ones (optional).
    #[serde(default)]
    pub approach: Option<ApproachSpec>,
    /// A plan curve of the centre line (optional; absent = straight).
    #[serde(default)]
    pub curve: Option<CurveSpec>,
}

/// `[bridge.curve]`: one symmetric plan curve of the bridge centre line —
/// `start_m` of tangent from the first judged support line, a clothoid of
/// `transition_m`, a circular arc of `arc_m` with `radius_m` and
/// `cant_deg`, the mirror clothoid, then straight again. Cant ramps
/// linearly along the clothoids. Stations are arc lengths along the centre
/// line; approach spans before the first judged support are straight.
#[derive(Debug, Clone, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CurveSpec {
    /// Radius of the arc, m; > 0 turns left, < 0 right (|R| ≥ 10 m).
    pub radius_m: f64,
    /// Length of each clothoid transition, m (default 0: none).
    #[serde(default)]
    pub transition_m: f64,
    /// Length of the arc, m (default: the rest of the judged bridge after
    /// `start_m` and both transitions).
    #[serde(default)]
    pub arc_m: Option<f64>,
    /// Tangent before the first transition, from the first judged support
    /// line, m (default 0).
    #[serde(default)]
    pub start_m: f64,
    /// Cant (bank angle) of the arc, degrees; > 0 raises the right side
    /// (the outer side of a left curve); at most 15° in magnitude (default
    /// 0).
    #[serde(default)]
    pub cant_deg: f64,
}

fn one() -> usize {
    1
}
fn yes() -> bool {
    true
}
fn default_element_length() -> f64 {
    0.5
}

impl BridgeSpec {
    /// Sum of the span lengths, m.
    pub fn total_length_m(&self) -> f64 {
        self.spans_m.iter().sum()
    }

    /// Approach spans at each end (0 without `[bridge.approach]`).
    pub fn approach_spans_per_end(&self) -> usize {
        self.approach.as_ref().map_or(0, |a| a.spans_per_end)
    }

    /// The judged spans as indices of the modelled spans (approach spans
    /// first): `n..n + spans_m.len()` with n approach spans per end.
    pub fn judged_spans(&self) -> std::ops::Range<usize> {
        let n = self.approach_spans_per_end();
        n..n + self.spans_m.len()
    }

    /// The support kinds of the judged spans, resolved against the defaults.
    pub fn support_kinds(&self) -> Vec<SupportKind> {
        match &self.supports {
            Some(s) => s.clone(),
            None => {
                let k = if self.piers.is_some() {
                    SupportKind::Pier
                } else {
                    SupportKind::Abutment
                };
                vec![k; self.spans_m.len() + 1]
            }
        }
    }
}
