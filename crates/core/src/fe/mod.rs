//! Finite-element model of the bridge: 3D Timoshenko beam elements, springs,
//! rigid offsets, exact constraints, sparse assembly of K and M, statics.
//!
//! [`BridgeModel::build`] turns a resolved [`BridgeInput`] (SI, defaults
//! applied; the case format builds one from `[bridge]`) into a [`Model`];
//! [`ModelBuilder`] builds any other frame (tests, benchmarks).

pub mod beam;
pub mod bridge;
pub mod constraint;
pub mod frame;
pub mod input;
pub mod model;
pub mod restraint;
pub mod section;
pub mod sparse;
pub mod statics;

pub use beam::MassMatrix;
pub use bridge::{BridgeModel, PierGeometry, SpanAxis, TrackBeamGeometry};
pub use constraint::DofMap;
pub use frame::Vec3;
pub use input::{
    Bearings, Bracing, BracingPattern, BridgeInput, Continuity, CrossBeams, DiaphragmKind,
    Diaphragms, ExpansionJoints, FixedEnd, MAX_NODES, PierBase, Piers, SupportKind,
};
pub use model::{
    BeamElement, DOFS_PER_NODE, Group, Model, ModelBuilder, NodeRef, PointMass, SpringElement,
};
pub use restraint::Restraint;
pub use section::{
    BeamProperties, HollowBox, Material, Rectangle, Section, SectionProperties, SectionShape,
};
pub use sparse::{SparseCholesky, SparseMatrix};
pub use statics::{StaticSolver, StaticWorkspace};

/// Errors while building or solving the FE model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FeError {
    /// The model cannot be built from its input.
    #[error("cannot build the FE model: {0}")]
    Build(String),
    /// The mesh would have more nodes than [`MAX_NODES`].
    #[error("the mesh would have {nodes} nodes; at most {limit} are allowed")]
    TooManyNodes {
        /// Nodes the mesh needs (an estimate made before meshing).
        nodes: usize,
        /// The limit.
        limit: usize,
    },
    /// The stiffness is singular (a mechanism).
    #[error("the structure is a mechanism: {0}")]
    Mechanism(String),
}
