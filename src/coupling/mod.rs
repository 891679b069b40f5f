//! CFD-DEM coupling: unresolved (volume-averaged) and resolved (immersed boundary).
pub mod named;
pub mod resolved;
pub mod unresolved;
