//! Comfort, bridge and running-safety indices.

mod bridge_safety;
mod iso2631;
mod sperling;
