//! Unresolved (volume-averaged) CFD-DEM coupling, seed section 3.1.3 (eqs 3.10-3.23),
//! as CFDEMcoupling implements it.
//!
//! - [`kernel`]: void fraction alpha_f per cell (centre, divided, smoothed schemes),
//!   interpolation of cell fields to particles and distribution of particle forces
//!   back to the cells with the same weights (action = reaction).
//! - [`drag`]: the suspension drag laws (Di Felice, Koch-Hill, Beetstra), one file each.
//! - [`forces`]: the Model A and Model B interaction forces.

// Component loops `for d in 0..3` over [f64; 3] vectors read as the physics does.
#![allow(clippy::needless_range_loop)]

pub mod coupled;
pub mod drag;
pub mod forces;
pub mod kernel;
pub mod simulation;

pub use coupled::{
    CouplingSettings, DragExchange, FluidPhase, ParticlePhase, StageTimes, UnresolvedCoupling,
    VelocitySampling,
};
pub use drag::{SuspensionDrag, SuspensionDragLaw};
pub use forces::{particle_force, CouplingModel, FluidAtParticle, FluidProperties, ParticleForce};
pub use kernel::{trilinear, CouplingDomain, ParticleStencils, VoidFractionScheme};
pub use simulation::CoupledSimulation;
