//! Vehicles on their own: matrices, modes, a rigid track.

mod modes;
mod rigid_track;
mod seed003_matrices;
