//! The bridge as [`BridgeModel::build`](super::BridgeModel::build) takes it:
//! plain, resolved, SI (every default applied, every reference replaced by
//! what it names). The case format produces one from `[bridge]`,
//! `[sections]` and `[materials]`; a test or another front end can write
//! one directly.

use super::beam::MassMatrix;
use super::restraint::Restraint;
use super::section::Section;
use crate::alignment::Alignment;
use serde::Deserialize;

/// Largest number of nodes a bridge may generate (guards against a tiny
/// element length exhausting memory).
pub const MAX_NODES: usize = 200_000;

/// How spans are connected.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum Continuity {
    /// Each span is a separate simply supported girder (default).
    #[default]
    SimplySupported,
    /// One girder continuous over all supports.
    Continuous,
}

/// What carries a support line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum SupportKind {
    /// Rigid ground under the bearings.
    Abutment,
    /// A pier ([`Piers`]).
    Pier,
}

/// Which end of a simply supported span carries the longitudinally fixed
/// bearing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum FixedEnd {
    /// The span start (smaller x; default).
    #[default]
    Start,
    /// The span end.
    End,
}

/// Boundary condition at the foot of a pier.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum PierBase {
    /// All six DOFs fixed (default).
    #[default]
    Fixed,
    /// Translations fixed, rotations free.
    Pinned,
}

/// Plan-bracing pattern.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum BracingPattern {
    /// Two crossing diagonals per panel (not connected where they cross;
    /// default).
    #[default]
    X,
    /// One diagonal per panel, alternating direction.
    Warren,
}

/// Coupling of the adjacent ends of two simply supported spans of the same
/// track beam.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum ExpansionJoints {
    /// The ends are independent (default).
    #[default]
    Independent,
    /// Lateral displacements of the two ends are equal (finger joints;
    /// seed 001 §2.2).
    LateralCoupled,
}

/// The bearings under every track-beam end: six components (x, y, z, rx,
/// ry, rz) in global axes between a point below the beam's shear centre and
/// the seat (pier cap or ground).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bearings {
    /// Components of the longitudinally fixed bearing.
    pub fixed: [Restraint; 6],
    /// Components of the free (expansion) bearing.
    pub free: [Restraint; 6],
    /// Which end of each simply supported span is fixed.
    pub fixed_end: FixedEnd,
    /// Continuous girders: index of the support with the fixed bearing.
    pub fixed_support: usize,
    /// Distance of the bearing point below the track beam's axis, m (a
    /// rigid offset).
    pub offset_below_axis_m: f64,
}

/// Piers: one vertical column per pier support line, on the bridge centre
/// line (y = 0), carrying a rigid cap on which the bearings sit.
#[derive(Debug, Clone, PartialEq)]
pub struct Piers {
    /// Column height of each pier support, in x order, m (base to the
    /// underside of the cap).
    pub heights_m: Vec<f64>,
    /// Column section; its local y is global y, its local z global x.
    pub section: Section,
    /// Height of the rigid cap from the column top to the bearing seats, m.
    pub cap_height_m: f64,
    /// Mass of the cap, kg, lumped at half the cap height.
    pub cap_mass_kg: f64,
    /// Mass moments of inertia of the cap about global x, y, z through its
    /// centroid, kg·m².
    pub cap_inertia_kg_m2: [f64; 3],
    /// Foot of the column.
    pub base: PierBase,
}

/// Cross-beams connecting the two track beams at given positions of every
/// span (or of the listed spans).
#[derive(Debug, Clone, PartialEq)]
pub struct CrossBeams {
    /// Section (its local z vertical).
    pub section: Section,
    /// Positions as fractions of the span length, each in [0, 1].
    pub span_fractions: Vec<f64>,
    /// Height of the cross-beam axis above the track-beam axes, m.
    pub z_offset_m: f64,
    /// Spans (0-based) that have these cross-beams (`None`: all).
    pub spans: Option<Vec<usize>>,
}

/// What a diaphragm adds to the track beam.
#[derive(Debug, Clone, PartialEq)]
pub enum DiaphragmKind {
    /// A rigid point mass on the beam axis: the beam element keeps its
    /// section undistorted, which is what a diaphragm ensures, so only its
    /// mass is added.
    Mass {
        /// Mass of one diaphragm, kg.
        mass_kg: f64,
        /// Its moments of inertia about global x, y, z, kg·m².
        inertia_kg_m2: [f64; 3],
    },
    /// A segment of the track beam `thickness_m` long with its own section
    /// (the solid section of a hollow beam where the diaphragm fills it):
    /// stiffness and mass both come from that section.
    Segment {
        /// Section of the track beam over the diaphragm.
        section: Section,
        /// Length of the segment along the beam, m (centred on the position
        /// and shifted inside the span where it would stick out).
        thickness_m: f64,
    },
}

/// Diaphragms ("inner cross-beams") of the track beams at given positions
/// of every span (or of the listed spans).
#[derive(Debug, Clone, PartialEq)]
pub struct Diaphragms {
    /// Positions as fractions of the span length, each in [0, 1].
    pub span_fractions: Vec<f64>,
    /// Point mass or stiff segment.
    pub kind: DiaphragmKind,
    /// Spans (0-based) that have these diaphragms (`None`: all).
    pub spans: Option<Vec<usize>>,
}

/// Plan bracing between two track beams: diagonals over equal panels.
#[derive(Debug, Clone, PartialEq)]
pub struct Bracing {
    /// Section of the diagonals (and struts).
    pub section: Section,
    /// Number of equal panels per span (≥ 1).
    pub panels_per_span: usize,
    /// Diagonal pattern.
    pub pattern: BracingPattern,
    /// Height of the bracing plane above the track-beam axes, m.
    pub z_offset_m: f64,
    /// Transverse struts at the panel points.
    pub struts: bool,
}

/// A whole bridge, resolved: spans, track beams and what supports them.
#[derive(Debug, Clone, PartialEq)]
pub struct BridgeInput {
    /// Span lengths, bearing to bearing, in x order, m (≥ 1 span).
    pub spans_m: Vec<f64>,
    /// x of the first support line, m (0 unless spans are modelled before
    /// the judged ones).
    pub first_support_x_m: f64,
    /// How the spans are connected.
    pub continuity: Continuity,
    /// Section of the track beams.
    pub track_beam: Section,
    /// `None`: one track beam on y = 0; `Some(s)`: two at y = ±s/2 (left
    /// first), s the centre distance in m.
    pub beam_spacing_m: Option<f64>,
    /// Target element length, m. Nodes are also placed at span ends,
    /// quarter points, cross-beam, diaphragm and bracing positions.
    pub element_length_m: f64,
    /// Timoshenko shear deformation (false: Euler–Bernoulli).
    pub shear_deformation: bool,
    /// Consistent or lumped element masses.
    pub mass_matrix: MassMatrix,
    /// Rotary inertia ρI of the bending rotations (false: the classical
    /// beams without it). Torsional inertia is always included.
    pub rotary_inertia: bool,
    /// Height of the running surface above the track-beam axis, m.
    pub running_surface_height_m: f64,
    /// Half-width of the track beam (axis to side face), m.
    pub half_width_m: f64,
    /// What each support line (`spans_m.len() + 1` of them) sits on.
    pub supports: Vec<SupportKind>,
    /// Bearings under every beam end.
    pub bearings: Bearings,
    /// Piers, if any support is a pier.
    pub piers: Option<Piers>,
    /// Cross-beams between two track beams.
    pub cross_beams: Vec<CrossBeams>,
    /// Diaphragms inside the track beams.
    pub diaphragms: Vec<Diaphragms>,
    /// Plan bracing between two track beams.
    pub bracing: Option<Bracing>,
    /// Adjacent span ends of simply supported spans.
    pub expansion_joints: ExpansionJoints,
    /// Plan alignment of the bridge centre line, its arc length the x of
    /// the support lines; `None`: straight along x (see `fe::bridge`).
    pub alignment: Option<Alignment>,
}

impl BridgeInput {
    /// One simply supported span of `span_m` with one track beam of
    /// `track_beam`: bearings on the beam axis, rigid except longitudinally
    /// at the end (expansion bearing) and in bending rotation (a torsional
    /// fork at both ends); Timoshenko elements of at most
    /// `element_length_m` with consistent mass and rotary inertia.
    pub fn simple_span(
        span_m: f64,
        track_beam: Section,
        half_width_m: f64,
        running_surface_height_m: f64,
        element_length_m: f64,
    ) -> Self {
        use Restraint::{Free, Rigid};
        BridgeInput {
            spans_m: vec![span_m],
            first_support_x_m: 0.0,
            continuity: Continuity::SimplySupported,
            track_beam,
            beam_spacing_m: None,
            element_length_m,
            shear_deformation: true,
            mass_matrix: MassMatrix::Consistent,
            rotary_inertia: true,
            running_surface_height_m,
            half_width_m,
            supports: vec![SupportKind::Abutment; 2],
            bearings: Bearings {
                fixed: [Rigid, Rigid, Rigid, Rigid, Free, Free],
                free: [Free, Rigid, Rigid, Rigid, Free, Free],
                fixed_end: FixedEnd::Start,
                fixed_support: 0,
                offset_below_axis_m: 0.0,
            },
            piers: None,
            cross_beams: Vec::new(),
            diaphragms: Vec::new(),
            bracing: None,
            expansion_joints: ExpansionJoints::Independent,
            alignment: None,
        }
    }

    /// Number of support lines.
    pub fn n_supports(&self) -> usize {
        self.spans_m.len() + 1
    }

    /// Support indices that are piers, in x order.
    pub fn pier_supports(&self) -> Vec<usize> {
        (0..self.n_supports())
            .filter(|j| self.supports.get(*j) == Some(&SupportKind::Pier))
            .collect()
    }
}

/// The shortest of `spans_m` among the spans `spans` (0-based; `None`:
/// every span), m: what a diaphragm segment of those spans must be thinner
/// than. Infinite when no span is selected.
pub fn shortest_span_m(spans_m: &[f64], spans: Option<&[usize]>) -> f64 {
    spans_m
        .iter()
        .enumerate()
        .filter(|(i, _)| spans.is_none_or(|s| s.contains(i)))
        .map(|(_, l)| *l)
        .fold(f64::INFINITY, f64::min)
}
