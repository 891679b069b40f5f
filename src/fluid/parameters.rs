//! The fluid solver's settings: which equations are solved ([`VolumeAveraging`]),
//! the viscous time scheme ([`ViscousScheme`]), the numerical tolerances and limits
//! ([`Numerics`], every field with its documented default) and the mean-velocity
//! forcing ([`MeanVelocityForcing`]).
//!
//! Use: `fluid.set_numerics(Numerics { cfl: 0.3, ..Numerics::default() })?` before stepping;
//! `fluid.set_mean_velocity_forcing(Some(MeanVelocityForcing { axis: 0, target: 0.1 }))`.

use super::pressure::PressureSolverKind;

/// Viscous number `nu dt / (gamma h^2)` up to which the viscous term is explicit
/// (AB2 is stable to 12 nu dt / h^2 <= 1 for the 3-D Laplacian; 1/16 keeps a margin
/// for the advective eigenvalues).
pub const EXPLICIT_VISCOUS_LIMIT: f64 = 1.0 / 16.0;

/// Which fluid equations are solved (seed section 3.1.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum VolumeAveraging {
    /// Plain incompressible Navier-Stokes, eqs 3.7-3.8.
    #[default]
    Off,
    /// CFDEM "Model A" (Set II), eqs 3.17 + 3.18.
    ModelA,
    /// CFDEM "Model B" (Set III), eqs 3.17 + 3.19.
    ModelB,
}

/// Time discretisation of the viscous term.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub enum ViscousScheme {
    /// Explicit (AB2) while `nu dt / h^2 <= 1/16`, Crank-Nicolson otherwise, so the
    /// step stays CFL-limited; `step_adaptive` shortens the CFL step to the explicit
    /// viscous limit when that costs at most a factor 2.
    #[default]
    Auto,
    /// Adams-Bashforth 2 with the advection term (limits dt to `h^2 / (16 nu)`).
    Explicit,
    /// Crank-Nicolson (theta = 1/2), second order.
    CrankNicolson,
    /// Backward Euler (theta = 1), first order, strongly damping.
    BackwardEuler,
}

/// Numerical settings with their documented defaults.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Numerics {
    /// Courant number used by [`crate::fluid::FluidSolver::step_adaptive`] and the bar a fixed dt must
    /// meet (eq 3.9), in (0, 1]. Default 0.5.
    pub cfl: f64,
    /// Pressure tolerance: the solve stops when the residual left, as a divergence,
    /// satisfies `max|div u| h / U_ref <= divergence_tolerance` (default 1e-10), U_ref the
    /// largest velocity in the domain or on its boundaries ...
    pub divergence_tolerance: f64,
    /// ... or when the max-norm residual fell by this factor (default 1e-12).
    pub pressure_relative_tolerance: f64,
    /// Iteration cap of the multigrid-preconditioned CG pressure solve (default 200).
    pub max_pressure_iterations: usize,
    /// Time discretisation of the viscous term (default [`ViscousScheme::Auto`]).
    pub viscous_scheme: ViscousScheme,
    /// Relative tolerance (max norm) of the implicit viscous CG solve for the increment
    /// over the explicit predictor (default 1e-7).
    pub viscous_tolerance: f64,
    /// Pressure solver (default [`PressureSolverKind::Auto`]: FFT where it applies).
    pub pressure_solver: PressureSolverKind,
    /// Compute the true residual after a direct (FFT) solve (one extra stencil pass;
    /// default true).
    pub check_direct_solve: bool,
}

impl Default for Numerics {
    fn default() -> Self {
        Self {
            cfl: 0.5,
            divergence_tolerance: 1e-10,
            pressure_relative_tolerance: 1e-12,
            max_pressure_iterations: 200,
            viscous_scheme: ViscousScheme::Auto,
            viscous_tolerance: 1e-7,
            pressure_solver: PressureSolverKind::Auto,
            check_direct_solve: true,
        }
    }
}

/// Hold the bulk velocity along `axis` at `target` [m/s] (meanVelocityForce).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MeanVelocityForcing {
    /// Axis of the held bulk velocity (0, 1 or 2).
    pub axis: usize,
    /// Bulk velocity to hold [m/s].
    pub target: f64,
}
