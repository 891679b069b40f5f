//! Incompressible Navier-Stokes on a uniform Cartesian grid (seed section 3.1.2,
//! eqs 3.7-3.9), with the volume-averaged forms of the unresolved coupling
//! (eqs 3.17-3.19) behind [`VolumeAveraging`].
//!
//! - Grid: [`Grid`], cubic cells of edge h; cell (i, j, k) index `i + nx (j + ny k)`.
//! - Staggered (MAC) velocities ([`StaggeredField`]): u-face (i, j, k) at
//!   x = origin_x + i h, y = origin_y + (j + 1/2) h, z = origin_z + (k + 1/2) h,
//!   i in 0..=nx (face i is the left face of cell i); v and w likewise along y and z.
//!   Pressure, void fraction and momentum source are cell-centred.
//! - Time step: fractional-step projection (see [`step`]), second order in space;
//!   explicit Adams-Bashforth 2 advection, viscous term explicit or Crank-Nicolson so
//!   that dt is CFL-limited (eq 3.9).
//! - Boundaries: per face ([`FaceBc`]): no-slip (moving) wall, slip, periodic, inlet
//!   (uniform / parabolic / field), zero-gradient outlet, fixed pressure; plus
//!   mean-velocity forcing; a solid-cell mask with no-slip on every solid face.
//! - Pressure: FFT + tridiagonal where it applies, otherwise multigrid-preconditioned
//!   CG ([`multigrid`], coarsest level by a direct sparse Cholesky solve,
//!   [`coarse_direct`]); tolerance [`Numerics::divergence_tolerance`].
//!
//! Layout: the solver's state in [`state`] ([`FluidSolver`]), its settings in
//! [`parameters`], the stages of a step in [`step`] (predictor, boundary forcing,
//! pressure, projection, time-step control), the discrete operators the stages share
//! in [`operators`], and the checkpoint beside the state in [`checkpoint`].
pub mod boundary;
pub mod checkpoint;
pub mod coarse_direct;
pub mod diagnostics;
pub mod fft_poisson;
pub mod field;
pub mod grid;
pub mod momentum;
pub mod multigrid;
pub mod operators;
pub mod parameters;
pub mod pressure;
pub mod sampling;
pub mod state;
pub mod step;

pub use boundary::{Boundaries, Face, FaceBc, InletProfile};
pub use field::StaggeredField;
pub use grid::Grid;
pub use parameters::{
    MeanVelocityForcing, Numerics, ViscousScheme, VolumeAveraging, EXPLICIT_VISCOUS_LIMIT,
};
pub use pressure::PressureSolverKind;
pub use state::FluidSolver;
pub use step::{ProjectionReport, StepReport};
