//! The fractional-step solver (Kim & Moin 1985 style, incremental pressure):
//!
//! 1. predictor: `u* = u^n + dt [ -AB2(div(uu)) + nu/gamma lap(u) (explicit AB2 or
//!    theta-implicit) - grad p^n / (rho gamma) + g + S / (rho alpha) + G e_forcing ]`,
//! 2. mean-velocity forcing: a uniform correction holding the bulk velocity (OpenFOAM's
//!    meanVelocityForce), accumulated into the forcing acceleration G,
//! 3. projection: `div(beta grad phi) = (rho/dt) [div(alpha u*) + d(alpha)/dt]` with
//!    `beta = alpha / gamma` on faces, `u = u* - dt grad(phi) / (rho gamma)`, `p += phi`.
//!
//! Volume averaging (seed eqs 3.17-3.19): with continuity eq 3.17 the conservative
//! momentum equation divided by `rho alpha` is the advective form
//! `du/dt + u.grad u = ...`; Model A (eq 3.18): `gamma = 1`, so pressure and viscous
//! terms are plain and the source is `S/(rho alpha)`; Model B (eq 3.19): `gamma = alpha`,
//! i.e. `-grad p/(rho alpha) + nu lap(u)/alpha + S/(rho alpha)`. Gravity `rho alpha g`
//! becomes `g` in both. `Off` is eqs 3.7-3.8 (alpha ignored). Advection uses
//! `div(uu) - u div(u)` (the advective form) when volume averaging is on.

#![allow(clippy::needless_range_loop)] // stencil loops index several arrays by cell

use super::boundary::{Boundaries, FaceBc};
use super::field::StaggeredField;
use super::momentum::{
    advection, advection_by, fill_ghosts, fill_ghosts_axes, laplacian_at, FaceMasks, FreeFace,
    NO_CELL,
};
use super::multigrid::{MultigridSolver, PoissonSystem, Tolerance};
use super::pressure::{PressureBackend, PressureSolverKind};
use super::Grid;
use crate::{Error, Result};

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
    /// Courant number used by [`FluidSolver::step_adaptive`] and the bar a fixed dt must
    /// meet (eq 3.9), in (0, 1]. Default 0.5.
    pub cfl: f64,
    /// Pressure tolerance: the solve stops when the residual left, as a divergence,
    /// satisfies `max|div u| h / U_ref <= divergence_tolerance` (default 1e-10), U_ref the
    /// largest velocity in the domain or on its boundaries ...
    pub divergence_tolerance: f64,
    /// ... or when the max-norm residual fell by this factor (default 1e-12).
    pub pressure_relative_tolerance: f64,
    pub max_pressure_iterations: usize,
    pub viscous_scheme: ViscousScheme,
    /// Relative tolerance (max norm) of the implicit viscous CG solve for the increment
    /// over the explicit predictor (default 1e-7).
    pub viscous_tolerance: f64,
    pub pressure_solver: PressureSolverKind,
    /// Compute the true residual after a direct (FFT) solve (one extra stencil pass).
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
    pub axis: usize,
    pub target: f64,
}

/// What one projection did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ProjectionReport {
    pub iterations: usize,
    /// Max-norm residual of the pressure equation.
    pub residual: f64,
    /// max |div(alpha u) + d alpha/dt| over fluid cells after the projection [1/s].
    pub max_divergence: f64,
    /// The same times h / U_ref (dimensionless).
    pub max_divergence_normalised: f64,
    pub solver: &'static str,
}

/// What one time step did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepReport {
    pub dt: f64,
    /// Courant number of the step (sum of the max velocity components x dt / h).
    pub cfl: f64,
    pub projection: ProjectionReport,
    /// CG iterations of the implicit viscous solve (summed over components; 0 if explicit).
    pub viscous_iterations: usize,
    /// Mean-velocity forcing acceleration after the step [m/s^2].
    pub forcing_acceleration: f64,
}

/// Checkpoint / restart of this state (the file is kept with the I/O code).
#[path = "../io/fluid_state.rs"]
mod checkpoint;

/// Incompressible Navier-Stokes on a uniform MAC grid (see the module docs of `fluid`).
#[derive(Debug)]
pub struct FluidSolver {
    pub grid: Grid,
    /// Fluid density rho_f [kg/m^3].
    pub density: f64,
    /// Dynamic viscosity mu [Pa s].
    pub viscosity: f64,
    /// Gravity [m/s^2]; enters as rho_f alpha_f g (seed eqs 3.18-3.19).
    pub gravity: [f64; 3],
    /// Face velocities [m/s]: `velocity[0]` = u on x faces, `[1]` = v, `[2]` = w.
    pub velocity: [StaggeredField; 3],
    /// Cell-centred pressure [Pa] (kinematic p times rho: true pressure), index `grid.idx`.
    pub p: Vec<f64>,
    /// Cell-centred fluid volume fraction alpha_f (default 1).
    pub void_fraction: Vec<f64>,
    /// alpha_f of the previous step, for d(alpha_f)/dt in eq 3.17 (updated by `step`).
    pub void_fraction_previous: Vec<f64>,
    /// Cell-centred force density [N/m^3] added to the momentum right-hand side
    /// (the coupling writes -F_p here).
    pub momentum_source: [Vec<f64>; 3],
    pub volume_averaging: VolumeAveraging,
    pub numerics: Numerics,
    /// Simulated time [s].
    pub time: f64,
    pub steps: u64,
    boundaries: Boundaries,
    solid: Vec<bool>,
    masks: FaceMasks,
    /// Axes that carry derivatives (not periodic with a single cell).
    active: [bool; 3],
    forcing: Option<MeanVelocityForcing>,
    forcing_acceleration: f64,
    /// Bulk velocity that a coupling removes after each step (see
    /// [`FluidSolver::set_mean_velocity_lead`]); the forcing's predictor target is raised by it.
    forcing_lead: f64,
    /// alpha on faces (1 when volume averaging is off), padded like the velocity.
    alpha_face: [Vec<f64>; 3],
    /// alpha on faces of the previous step (from `void_fraction_previous`).
    alpha_face_previous: [Vec<f64>; 3],
    /// alpha_f u on the faces: the transporting field of the conservative advection.
    transport: [StaggeredField; 3],
    adv: [StaggeredField; 3],
    adv_prev: [StaggeredField; 3],
    /// AB2 history: (dt of the previous step, whether it held the viscous term).
    history: Option<(f64, bool)>,
    star: [StaggeredField; 3],
    /// CG work vectors of the implicit viscous solve, per component.
    cg: [[StaggeredField; 4]; 3],
    poisson: PoissonSystem,
    backend: Option<PressureBackend>,
    phi: Vec<f64>,
    rhs: Vec<f64>,
    scratch: Vec<f64>,
}

impl FluidSolver {
    /// A fluid at rest on `grid` with the given boundaries, density [kg/m^3] and
    /// dynamic viscosity [Pa s].
    pub fn new(grid: Grid, boundaries: Boundaries, density: f64, viscosity: f64) -> Result<Self> {
        boundaries.validate(&grid)?;
        crate::error::require_positive("fluid.density", density)?;
        if !(viscosity.is_finite() && viscosity >= 0.0) {
            return Err(Error::invalid(
                "fluid.viscosity",
                viscosity,
                "a finite value >= 0 Pa s",
            ));
        }
        let cells = [grid.nx, grid.ny, grid.nz];
        let n = grid.cells();
        let velocity: [StaggeredField; 3] =
            std::array::from_fn(|d| StaggeredField::zeros(cells, d));
        let solid = vec![false; n];
        let masks = FaceMasks::new(&grid, &boundaries, &solid, &velocity);
        let alpha_face = std::array::from_fn(|d| vec![1.0; velocity[d].data.len()]);
        let poisson = PoissonSystem {
            n: cells,
            h: grid.h,
            periodic: std::array::from_fn(|a| boundaries.periodic(a)),
            beta: std::array::from_fn(|a| vec![0.0; PoissonSystem::face_count(cells, a)]),
        };
        let mut s = Self {
            grid,
            density,
            viscosity,
            gravity: [0.0; 3],
            adv: velocity.clone(),
            adv_prev: velocity.clone(),
            transport: velocity.clone(),
            alpha_face_previous: alpha_face.clone(),
            star: velocity.clone(),
            cg: std::array::from_fn(|d| std::array::from_fn(|_| StaggeredField::zeros(cells, d))),
            velocity,
            p: vec![0.0; n],
            void_fraction: vec![1.0; n],
            void_fraction_previous: vec![1.0; n],
            momentum_source: std::array::from_fn(|_| vec![0.0; n]),
            volume_averaging: VolumeAveraging::Off,
            numerics: Numerics::default(),
            time: 0.0,
            steps: 0,
            boundaries,
            solid,
            masks,
            active: [true; 3],
            forcing: None,
            forcing_acceleration: 0.0,
            forcing_lead: 0.0,
            alpha_face,
            history: None,
            poisson,
            backend: None,
            phi: vec![0.0; n],
            rhs: vec![0.0; n],
            scratch: Vec::with_capacity(n),
        };
        s.update_active_axes();
        s.apply_boundary_values();
        Ok(s)
    }

    /// x-face velocity u [m/s] (`velocity[0]`).
    pub fn u(&self) -> &StaggeredField {
        &self.velocity[0]
    }
    /// y-face velocity v [m/s] (`velocity[1]`).
    pub fn v(&self) -> &StaggeredField {
        &self.velocity[1]
    }
    /// z-face velocity w [m/s] (`velocity[2]`).
    pub fn w(&self) -> &StaggeredField {
        &self.velocity[2]
    }

    /// Copy alpha_f into the previous-step copy (d alpha/dt = 0 on the next step), e.g.
    /// after the coupling first fills `void_fraction`.
    pub fn reset_void_fraction_history(&mut self) {
        self.void_fraction_previous
            .copy_from_slice(&self.void_fraction);
    }

    pub fn boundaries(&self) -> &Boundaries {
        &self.boundaries
    }

    /// Replace the boundary conditions (e.g. a new inlet field); keeps the flow.
    pub fn set_boundaries(&mut self, boundaries: Boundaries) -> Result<()> {
        boundaries.validate(&self.grid)?;
        let periodic_changed =
            (0..3).any(|a| boundaries.periodic(a) != self.boundaries.periodic(a));
        self.boundaries = boundaries;
        if periodic_changed {
            self.poisson.periodic = std::array::from_fn(|a| self.boundaries.periodic(a));
        }
        self.rebuild_masks();
        Ok(())
    }

    /// The solid-cell mask (true = solid), index `grid.idx`.
    pub fn solid(&self) -> &[bool] {
        &self.solid
    }

    /// Set the solid-cell mask (true = solid): no-slip on every solid face.
    pub fn set_solid(&mut self, solid: Vec<bool>) -> Result<()> {
        if solid.len() != self.grid.cells() {
            return Err(Error::invalid(
                "fluid.solid length",
                solid.len(),
                format!("one flag per cell: {}", self.grid.cells()),
            ));
        }
        if solid.iter().all(|&s| s) {
            return Err(Error::invalid(
                "fluid.solid",
                "every cell solid",
                "at least one fluid cell",
            ));
        }
        self.solid = solid;
        self.rebuild_masks();
        Ok(())
    }

    /// Hold the bulk velocity along `axis` at `target` [m/s], or `None` to stop.
    pub fn set_mean_velocity_forcing(
        &mut self,
        forcing: Option<MeanVelocityForcing>,
    ) -> Result<()> {
        if let Some(f) = forcing {
            if f.axis > 2 {
                return Err(Error::invalid(
                    "mean_velocity_forcing.axis",
                    f.axis,
                    "0, 1 or 2",
                ));
            }
            if !f.target.is_finite() {
                return Err(Error::invalid(
                    "mean_velocity_forcing.target",
                    f.target,
                    "a finite speed",
                ));
            }
        }
        self.forcing = forcing;
        Ok(())
    }

    /// Bulk velocity along the forcing axis that the caller removes from the field after
    /// each step (e.g. the immersed-boundary imposition, which runs after the fluid step).
    /// The forcing then makes the predictor's bulk velocity `target + lead`, so the field at
    /// the end of the whole coupled step holds the target: the flow whose drag is measured
    /// is the one at the target flux. 0 (the default) for a field nothing else changes.
    pub fn set_mean_velocity_lead(&mut self, lead: f64) -> Result<()> {
        if !lead.is_finite() {
            return Err(Error::invalid("mean_velocity_lead", lead, "a finite speed"));
        }
        self.forcing_lead = lead;
        Ok(())
    }

    /// Axis of the mean-velocity forcing, if any.
    pub fn forcing_axis(&self) -> Option<usize> {
        self.forcing.map(|f| f.axis)
    }

    /// Current mean-velocity forcing acceleration G [m/s^2] (a pressure gradient -rho G).
    pub fn forcing_acceleration(&self) -> f64 {
        self.forcing_acceleration
    }

    /// Set the velocity from a function of position: `f(component, x) -> value` sampled
    /// at each face centre; boundary values are then re-imposed and ghosts refreshed.
    /// (The field is not projected: call `project` if it is not divergence-free.)
    pub fn set_velocity(&mut self, f: impl Fn(usize, [f64; 3]) -> f64) {
        for d in 0..3 {
            let idx: Vec<usize> = self.velocity[d].interior_indices().collect();
            for c in idx {
                let l = self.velocity[d].logical(c);
                let mut x = [0.0; 3];
                for a in 0..3 {
                    let off = if a == d { 0.0 } else { 0.5 };
                    x[a] = self.grid.origin[a] + (l[a] as f64 + off) * self.grid.h;
                }
                self.velocity[d].data[c] = f(d, x);
            }
        }
        self.apply_boundary_values();
        self.history = None;
    }

    fn update_active_axes(&mut self) {
        let n = [self.grid.nx, self.grid.ny, self.grid.nz];
        self.active = std::array::from_fn(|a| !(self.boundaries.periodic(a) && n[a] == 1));
    }

    fn rebuild_masks(&mut self) {
        self.update_active_axes();
        self.masks = FaceMasks::new(&self.grid, &self.boundaries, &self.solid, &self.velocity);
        self.backend = None;
        self.history = None;
        self.apply_boundary_values();
    }

    /// Zero every solid face and refresh ghosts / prescribed boundary faces.
    fn apply_boundary_values(&mut self) {
        for d in 0..3 {
            for (v, touch) in self.velocity[d]
                .data
                .iter_mut()
                .zip(&self.masks.solid_face[d])
            {
                if *touch {
                    *v = 0.0;
                }
            }
            fill_ghosts(&mut self.velocity[d], &self.grid, &self.boundaries, false);
        }
    }

    /// Largest velocity magnitude scale: sum over components of max |u_d|, including
    /// boundary speeds and the forcing target [m/s].
    pub fn velocity_scale(&self) -> f64 {
        let mut u = 0.0;
        for d in 0..3 {
            let f = &self.velocity[d];
            u += f
                .interior_indices()
                .fold(0.0f64, |m, c| m.max(f.data[c].abs()));
        }
        let mut boundary: f64 = self.forcing.map(|f| f.target.abs()).unwrap_or(0.0);
        for (fi, bc) in self.boundaries.faces.iter().enumerate() {
            match bc {
                FaceBc::Wall { velocity } => {
                    boundary = boundary.max(velocity.iter().map(|v| v.abs()).sum::<f64>())
                }
                FaceBc::Inlet(_) => {
                    let axis = fi / 2;
                    let f = &self.velocity[axis];
                    let at = if fi % 2 == 0 { 0 } else { f.n[axis] - 1 };
                    let mut m: f64 = 0.0;
                    for c in f.interior_indices() {
                        if f.logical(c)[axis] == at as isize {
                            m = m.max(f.data[c].abs());
                        }
                    }
                    boundary = boundary.max(m);
                }
                _ => {}
            }
        }
        u.max(boundary)
    }

    fn max_acceleration(&self) -> f64 {
        let g = self.gravity.iter().map(|v| v * v).sum::<f64>().sqrt();
        let mut s: f64 = 0.0;
        for c in 0..self.grid.cells() {
            let a = if self.volume_averaging == VolumeAveraging::Off {
                1.0
            } else {
                self.void_fraction[c]
            };
            let m = (0..3)
                .map(|d| self.momentum_source[d][c].powi(2))
                .sum::<f64>()
                .sqrt();
            s = s.max(m / (self.density * a));
        }
        g + s + self.forcing_acceleration.abs()
    }

    fn min_gamma(&self) -> f64 {
        if self.volume_averaging == VolumeAveraging::ModelB {
            self.void_fraction.iter().copied().fold(1.0, f64::min)
        } else {
            1.0
        }
    }

    /// Largest stable dt [s] at Courant number `cfl` (eq 3.9 with the summed velocity
    /// components), also bounded by `sqrt(cfl h / a)` for body accelerations a and, for a
    /// forced explicit viscous scheme, by `h^2 / (16 nu)`. Infinite for a fluid at rest
    /// with no forcing.
    pub fn stable_dt(&self, cfl: f64) -> f64 {
        let h = self.grid.h;
        let u = self.velocity_scale();
        let mut dt = if u > 0.0 { cfl * h / u } else { f64::INFINITY };
        let a = self.max_acceleration();
        if a > 0.0 {
            dt = dt.min((cfl * h / a).sqrt());
        }
        let nu = self.viscosity / self.density;
        if self.numerics.viscous_scheme == ViscousScheme::Explicit && nu > 0.0 {
            dt = dt.min(EXPLICIT_VISCOUS_LIMIT * h * h * self.min_gamma() / nu);
        }
        dt
    }

    /// One step at `stable_dt(numerics.cfl)`; with the `Auto` viscous scheme the step is
    /// shortened to the explicit viscous limit if that is at least half the CFL step
    /// (an explicit step costs far less than an implicit one).
    pub fn step_adaptive(&mut self) -> Result<StepReport> {
        let mut dt = self.stable_dt(self.numerics.cfl);
        let nu = self.viscosity / self.density;
        if self.numerics.viscous_scheme == ViscousScheme::Auto && nu > 0.0 {
            let h = self.grid.h;
            let dt_visc = EXPLICIT_VISCOUS_LIMIT * h * h * self.min_gamma() / nu;
            if dt_visc < dt && dt_visc >= 0.5 * dt {
                dt = dt_visc;
            }
        }
        if !dt.is_finite() {
            return Err(Error::invalid(
                "dt (adaptive)",
                dt,
                "a finite step: the fluid is at rest with no forcing; give a fixed dt",
            ));
        }
        self.step(dt)
    }

    fn validate_state(&self, dt: f64) -> Result<()> {
        crate::error::require_positive("fluid.density", self.density)?;
        if !(self.viscosity.is_finite() && self.viscosity >= 0.0) {
            return Err(Error::invalid(
                "fluid.viscosity",
                self.viscosity,
                "a finite value >= 0 Pa s",
            ));
        }
        if self.gravity.iter().any(|g| !g.is_finite()) {
            return Err(Error::invalid(
                "fluid.gravity",
                format!("{:?}", self.gravity),
                "finite",
            ));
        }
        if !(self.numerics.cfl > 0.0 && self.numerics.cfl <= 1.0) {
            return Err(Error::invalid(
                "numerics.cfl",
                self.numerics.cfl,
                "(0, 1] (eq 3.9)",
            ));
        }
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::invalid("dt", dt, "a finite value > 0 s"));
        }
        let n = self.grid.cells();
        if self.void_fraction.len() != n
            || self.void_fraction_previous.len() != n
            || self.momentum_source.iter().any(|m| m.len() != n)
        {
            return Err(Error::invalid(
                "fluid coupling fields length",
                "mismatch",
                format!("{n} cells"),
            ));
        }
        if self.volume_averaging != VolumeAveraging::Off {
            if let Some(a) = self
                .void_fraction
                .iter()
                .chain(&self.void_fraction_previous)
                .find(|a| !(**a > 0.0 && **a <= 1.0))
            {
                return Err(Error::invalid("fluid.void_fraction", a, "(0, 1]"));
            }
        }
        if self
            .momentum_source
            .iter()
            .flatten()
            .any(|v| !v.is_finite())
        {
            return Err(Error::invalid(
                "fluid.momentum_source",
                "non-finite",
                "finite [N/m^3]",
            ));
        }
        Ok(())
    }

    fn update_alpha_faces(&mut self) {
        let mut af = std::mem::take(&mut self.alpha_face);
        self.face_average(&self.void_fraction, &mut af);
        self.alpha_face = af;
    }

    /// alpha on the faces of the previous step (for the conservative momentum update).
    fn update_previous_alpha_faces(&mut self) {
        let mut af = std::mem::take(&mut self.alpha_face_previous);
        self.face_average(&self.void_fraction_previous, &mut af);
        self.alpha_face_previous = af;
    }

    /// Face values of the cell field `alpha` (mean of the two cells; the one cell on a
    /// non-periodic side; 1 when volume averaging is off).
    fn face_average(&self, alpha: &[f64], out: &mut [Vec<f64>; 3]) {
        let va = self.volume_averaging != VolumeAveraging::Off;
        let n = [self.grid.nx, self.grid.ny, self.grid.nz];
        for d in 0..3 {
            let f = &self.velocity[d];
            let af = &mut out[d];
            if !va {
                af.iter_mut().for_each(|a| *a = 1.0);
                continue;
            }
            for c in f.interior_indices() {
                let l = f.logical(c);
                let mut left = l;
                left[d] -= 1;
                let periodic = self.boundaries.periodic(d);
                let cell = |mut x: [isize; 3]| -> Option<usize> {
                    if periodic {
                        x[d] = x[d].rem_euclid(n[d] as isize);
                    }
                    if x[d] < 0 || x[d] >= n[d] as isize {
                        None
                    } else {
                        Some(self.grid.idx(x[0] as usize, x[1] as usize, x[2] as usize))
                    }
                };
                af[c] = match (cell(left), cell(l)) {
                    (Some(a), Some(b)) => 0.5 * (alpha[a] + alpha[b]),
                    (Some(a), None) | (None, Some(a)) => alpha[a],
                    (None, None) => 1.0,
                };
            }
        }
    }

    /// gamma of the projection's correction u -= dt grad(phi) / (rho gamma): alpha with
    /// volume averaging (both models), 1 otherwise. For Model B it is eq 3.19 divided by
    /// alpha. For Model A the predictor keeps eq 3.18's -alpha grad p^n, but the pressure
    /// increment phi acts on the fluid as -grad phi (not -alpha grad phi): the particles
    /// receive their share -V_p grad phi through the next coupling interval's
    /// -V_p grad p^(n+1), so the fluid's pressure impulse, -alpha grad p^n - grad phi, is
    /// exactly minus the particles' held -V_p grad p^n (their cell sum is (1 - alpha)
    /// grad p^n) plus a zero-sum gradient: momentum exchange exact in a periodic box,
    /// the same equation to O(dt).
    #[inline]
    fn projection_gamma(&self, d: usize, c: usize) -> f64 {
        if self.volume_averaging == VolumeAveraging::Off {
            1.0
        } else {
            self.alpha_face[d][c]
        }
    }

    /// gamma on a face: alpha for Model B (eq 3.19 divided by alpha), 1 otherwise.
    #[inline]
    fn gamma(&self, d: usize, c: usize) -> f64 {
        if self.volume_averaging == VolumeAveraging::ModelB {
            self.alpha_face[d][c]
        } else {
            1.0
        }
    }

    /// Cells on either side of face `l` of component `d` (None outside a non-periodic box).
    #[inline]
    fn face_cells(&self, d: usize, l: [isize; 3]) -> (Option<usize>, Option<usize>) {
        let n = [self.grid.nx, self.grid.ny, self.grid.nz];
        if l[d] > 0 && l[d] < n[d] as isize {
            let right = l[0] as usize + n[0] * (l[1] as usize + n[1] * l[2] as usize);
            let stride = [1, n[0], n[0] * n[1]][d];
            return (Some(right - stride), Some(right));
        }
        let periodic = self.boundaries.periodic(d);
        let cell = |mut x: [isize; 3]| -> Option<usize> {
            if periodic {
                x[d] = x[d].rem_euclid(n[d] as isize);
            }
            if x[d] < 0 || x[d] >= n[d] as isize {
                None
            } else {
                Some(self.grid.idx(x[0] as usize, x[1] as usize, x[2] as usize))
            }
        };
        let mut left = l;
        left[d] -= 1;
        (cell(left), cell(l))
    }

    /// d(field)/dx_d on face `l` of component `d` from a cell-centred field, with
    /// `boundary` values on fixed-pressure faces (zero gradient elsewhere).
    #[inline]
    fn face_gradient(&self, d: usize, l: [isize; 3], field: &[f64], homogeneous: bool) -> f64 {
        let h = self.grid.h;
        match self.face_cells(d, l) {
            (Some(a), Some(b)) => (field[b] - field[a]) / h,
            (Some(a), None) => {
                let bc = self.boundaries.face(d, 1);
                if bc.fixes_pressure() {
                    let pb = if homogeneous {
                        0.0
                    } else {
                        bc.pressure_value()
                    };
                    (pb - field[a]) / (0.5 * h)
                } else {
                    0.0
                }
            }
            (None, Some(b)) => {
                let bc = self.boundaries.face(d, 0);
                if bc.fixes_pressure() {
                    let pb = if homogeneous {
                        0.0
                    } else {
                        bc.pressure_value()
                    };
                    (field[b] - pb) / (0.5 * h)
                } else {
                    0.0
                }
            }
            (None, None) => 0.0,
        }
    }

    /// d(field)/dx_d on a free face (fast path between two cells).
    #[inline]
    fn free_face_gradient(&self, d: usize, ff: &FreeFace, field: &[f64], homogeneous: bool) -> f64 {
        let h = self.grid.h;
        let boundary = |side: usize| {
            let bc = self.boundaries.face(d, side);
            if bc.fixes_pressure() {
                Some(if homogeneous {
                    0.0
                } else {
                    bc.pressure_value()
                })
            } else {
                None
            }
        };
        match (ff.left, ff.right) {
            (NO_CELL, NO_CELL) => 0.0,
            (a, NO_CELL) => boundary(1).map_or(0.0, |pb| (pb - field[a]) / (0.5 * h)),
            (NO_CELL, b) => boundary(0).map_or(0.0, |pb| (field[b] - pb) / (0.5 * h)),
            (a, b) => (field[b] - field[a]) / h,
        }
    }

    /// One fractional step of `dt` [s]; refused if dt breaks the CFL bar `numerics.cfl`.
    pub fn step(&mut self, dt: f64) -> Result<StepReport> {
        self.validate_state(dt)?;
        let limit = self.stable_dt(self.numerics.cfl);
        if dt > limit * (1.0 + 1e-9) {
            return Err(Error::invalid(
                "dt",
                dt,
                format!(
                    "<= {limit:.6e} s: the CFL bound u dt / h <= {} (eq 3.9) at the current velocity",
                    self.numerics.cfl
                ),
            ));
        }
        let h = self.grid.h;
        let inv_h2 = 1.0 / (h * h);
        let rho = self.density;
        let nu = self.viscosity / rho;
        let va = self.volume_averaging != VolumeAveraging::Off;
        for d in 0..3 {
            fill_ghosts(&mut self.velocity[d], &self.grid, &self.boundaries, false);
        }
        self.update_alpha_faces();
        // viscous scheme: explicit while stable and cheap, implicit otherwise
        let r_visc = nu * dt * inv_h2 / self.min_gamma();
        let theta = match self.numerics.viscous_scheme {
            ViscousScheme::Auto => {
                if r_visc <= EXPLICIT_VISCOUS_LIMIT * (1.0 + 1e-9) {
                    0.0
                } else {
                    0.5
                }
            }
            ViscousScheme::Explicit => 0.0,
            ViscousScheme::CrankNicolson => 0.5,
            ViscousScheme::BackwardEuler => 1.0,
        };
        let explicit_visc = theta == 0.0;
        // With volume averaging the momentum update is conservative (eqs 3.18-3.19 as
        // written, d(alpha_f u)/dt + div(alpha_f u u) = ...): the face momentum
        // alpha_f u goes from alpha_f^n u^n to alpha_f^(n+1) u^(n+1) and the advective
        // flux div(alpha_f u u) telescopes, so sum rho_f alpha_f u h^3 changes only by
        // the sources (the coupling's reaction, gravity) and the pressure and viscous
        // terms (which sum to zero in a periodic box for Model B). N then holds
        // alpha_f-weighted terms: N = div(alpha_f u u) [- alpha_f nu/gamma lap u].
        if va {
            self.update_previous_alpha_faces();
            for d in 0..3 {
                let t = &mut self.transport[d];
                for (tc, (u, a)) in t
                    .data
                    .iter_mut()
                    .zip(self.velocity[d].data.iter().zip(&self.alpha_face[d]))
                {
                    *tc = a * u;
                }
                fill_ghosts(t, &self.grid, &self.boundaries, false);
            }
        }
        // N = div(uu) [- nu/gamma lap u when explicit], alpha_f-weighted with averaging
        for d in 0..3 {
            let mut out = std::mem::replace(&mut self.adv[d], StaggeredField::zeros([1, 1, 1], 0));
            if va {
                advection_by(
                    &self.transport,
                    &self.velocity,
                    d,
                    &self.masks,
                    h,
                    self.active,
                    &mut out,
                );
            } else {
                advection(&self.velocity, d, &self.masks, h, self.active, &mut out);
            }
            // explicit viscous term: in N (AB2) without volume averaging; with it, forward
            // Euler from u^n below, the same field the coupling's viscous force on the
            // particles was sampled from (so its Model A reaction balances exactly)
            if explicit_visc && !va {
                let f = &self.velocity[d];
                for ff in &self.masks.free_faces[d] {
                    let c = ff.c;
                    let lap = laplacian_at(f, &self.masks.inside_solid[d], c, inv_h2, self.active);
                    out.data[c] -= nu / self.gamma(d, c) * lap;
                }
            }
            self.adv[d] = out;
        }
        // AB2 weights (variable step); Euler on the first step or after a scheme change
        let (w_now, w_prev) = match self.history {
            Some((dt_prev, held_visc)) if held_visc == explicit_visc => {
                let r = dt / dt_prev;
                (1.0 + 0.5 * r, -0.5 * r)
            }
            _ => (1.0, 0.0),
        };
        let forcing_axis = self.forcing.map(|f| f.axis);
        let g_force = self.forcing_acceleration;
        let has_source = self.momentum_source.iter().flatten().any(|v| *v != 0.0);
        // predictor right-hand side into star
        for d in 0..3 {
            let f = &self.velocity[d];
            let mut star =
                std::mem::replace(&mut self.star[d], StaggeredField::zeros([1, 1, 1], 0));
            star.data.copy_from_slice(&f.data);
            let inside = &self.masks.inside_solid[d];
            let body = self.gravity[d]
                + if forcing_axis == Some(d) {
                    g_force
                } else {
                    0.0
                };
            for ff in &self.masks.free_faces[d] {
                let c = ff.c;
                let gamma = self.gamma(d, c);
                let alpha_now = self.alpha_face[d][c];
                // (alpha_f-weighted) N extrapolated, divided back by alpha_f^(n+1)
                let mut e =
                    -(w_now * self.adv[d].data[c] + w_prev * self.adv_prev[d].data[c]) / alpha_now;
                if (!explicit_visc && theta < 1.0) || (explicit_visc && va) {
                    let lap = laplacian_at(f, inside, c, inv_h2, self.active);
                    e += (1.0 - theta) * nu / gamma * lap;
                }
                e -= self.free_face_gradient(d, ff, &self.p, false) / (rho * gamma);
                // body terms: g (eqs 3.18/3.19 divided by rho alpha), source S / (rho alpha)
                e += body;
                if has_source {
                    let src = &self.momentum_source[d];
                    let s = match (ff.left, ff.right) {
                        (NO_CELL, NO_CELL) => 0.0,
                        (a, NO_CELL) | (NO_CELL, a) => src[a],
                        (a, b) => 0.5 * (src[a] + src[b]),
                    };
                    e += s / (rho * self.alpha_face[d][c]);
                }
                if va {
                    // alpha^(n+1) u* = alpha^n u^n + dt alpha^(n+1) e
                    star.data[c] *= self.alpha_face_previous[d][c] / alpha_now;
                }
                star.data[c] += dt * e;
            }
            self.star[d] = star;
        }
        // implicit viscous solve
        let mut viscous_iterations = 0;
        if !explicit_visc && nu > 0.0 {
            for d in 0..3 {
                viscous_iterations += self.helmholtz(d, theta * dt * nu)?;
            }
        }
        // mean-velocity forcing: make the bulk velocity exact before projecting
        if let Some(fc) = self.forcing {
            let a = fc.axis;
            let faces = &self.masks.free_faces[a];
            if !faces.is_empty() {
                let sum: f64 = faces.iter().map(|ff| self.star[a].data[ff.c]).sum();
                // (target + lead): what a later coupling stage removes is put back here.
                let correction = fc.target + self.forcing_lead - sum / faces.len() as f64;
                let star = &mut self.star[a];
                for ff in faces {
                    star.data[ff.c] += correction;
                }
                self.forcing_acceleration += correction / dt;
            }
        }
        for d in 0..3 {
            std::mem::swap(&mut self.velocity[d], &mut self.star[d]);
            fill_ghosts(&mut self.velocity[d], &self.grid, &self.boundaries, false);
        }
        let projection = self.project_inner(dt, true)?;
        std::mem::swap(&mut self.adv, &mut self.adv_prev);
        self.history = Some((dt, explicit_visc));
        self.void_fraction_previous
            .copy_from_slice(&self.void_fraction);
        self.time += dt;
        self.steps += 1;
        let cfl = dt * self.velocity_scale() / h;
        Ok(StepReport {
            dt,
            cfl,
            projection,
            viscous_iterations,
            forcing_acceleration: self.forcing_acceleration,
        })
    }

    /// Solve `(I - kappa/gamma lap) u* = star` for component d in place (CG, Jacobi).
    fn helmholtz(&mut self, d: usize, kappa: f64) -> Result<usize> {
        let h = self.grid.h;
        let inv_h2 = 1.0 / (h * h);
        for v in self.cg[d].iter_mut() {
            v.data.iter_mut().for_each(|x| *x = 0.0);
        }
        fill_ghosts(&mut self.star[d], &self.grid, &self.boundaries, false);
        let active = self.active;
        let n_active = active.iter().filter(|&&a| a).count() as f64;
        let [x, r, p, q] = &mut self.cg[d];
        let inside = &self.masks.inside_solid[d];
        let star = &self.star[d];
        let kap = |c: usize| -> f64 {
            if self.volume_averaging == VolumeAveraging::ModelB {
                kappa / self.alpha_face[d][c]
            } else {
                kappa
            }
        };
        // (1/kappa - lap) delta = lap(star)   (symmetric positive definite)
        let mut r0: f64 = 0.0;
        let idx = &self.masks.free_faces[d];
        for &FreeFace { c, .. } in idx {
            r.data[c] = laplacian_at(star, inside, c, inv_h2, active);
            r0 = r0.max(r.data[c].abs());
        }
        let mut iterations = 0;
        if r0 > 0.0 {
            let precond = |c: usize| 1.0 / (1.0 / kap(c) + 2.0 * n_active * inv_h2);
            let mut rz = 0.0;
            for &FreeFace { c, .. } in idx {
                p.data[c] = precond(c) * r.data[c];
                rz += r.data[c] * p.data[c];
            }
            let target = self.numerics.viscous_tolerance * r0;
            loop {
                iterations += 1;
                fill_ghosts_axes(p, &self.grid, &self.boundaries, true, active);
                let mut pq = 0.0;
                for &FreeFace { c, .. } in idx {
                    q.data[c] = p.data[c] / kap(c) - laplacian_at(p, inside, c, inv_h2, active);
                    pq += p.data[c] * q.data[c];
                }
                let alpha = rz / pq;
                let mut res: f64 = 0.0;
                for &FreeFace { c, .. } in idx {
                    x.data[c] += alpha * p.data[c];
                    r.data[c] -= alpha * q.data[c];
                    res = res.max(r.data[c].abs());
                }
                if res <= target {
                    break;
                }
                if iterations >= 500 {
                    return Err(Error::Numerical {
                        context: "implicit viscous solve".into(),
                        detail: format!("no convergence in 500 iterations ({res:e} > {target:e})"),
                    });
                }
                let mut rz_new = 0.0;
                for &FreeFace { c, .. } in idx {
                    rz_new += r.data[c] * r.data[c] * precond(c);
                }
                let beta = rz_new / rz;
                rz = rz_new;
                for &FreeFace { c, .. } in idx {
                    p.data[c] = precond(c) * r.data[c] + beta * p.data[c];
                }
            }
        }
        let star = &mut self.star[d];
        for &FreeFace { c, .. } in idx {
            star.data[c] += x.data[c];
        }
        Ok(iterations)
    }

    /// Cell divergence into `scratch`: of `alpha u` if `weighted`, else of `u` [1/s].
    fn cell_divergence_into_scratch(&mut self, weighted: bool) {
        let n = [self.grid.nx, self.grid.ny, self.grid.nz];
        let inv_h = 1.0 / self.grid.h;
        self.scratch.clear();
        self.scratch.resize(self.grid.cells(), 0.0);
        for k in 0..n[2] {
            for j in 0..n[1] {
                for i in 0..n[0] {
                    let c = self.grid.idx(i, j, k);
                    if self.solid[c] {
                        continue;
                    }
                    let mut s = 0.0;
                    for d in 0..3 {
                        let f = &self.velocity[d];
                        let mut l = [i as isize, j as isize, k as isize];
                        let lo = f.at(l[0], l[1], l[2]);
                        l[d] += 1;
                        let hi = f.at(l[0], l[1], l[2]);
                        let (wl, wh) = if weighted {
                            (self.alpha_face[d][lo], self.alpha_face[d][hi])
                        } else {
                            (1.0, 1.0)
                        };
                        s += wh * f.data[hi] - wl * f.data[lo];
                    }
                    self.scratch[c] = s * inv_h;
                }
            }
        }
    }

    /// Project the current velocity onto the (volume-averaged) divergence-free space,
    /// updating the pressure (`p += phi`). For the immersed-boundary coupling: impose the
    /// particle velocities, then call this (seed 3.1.4 steps 1-3). d(alpha)/dt is not
    /// included (it belongs to the step).
    pub fn project(&mut self, dt: f64) -> Result<ProjectionReport> {
        self.validate_state(dt)?;
        self.apply_boundary_values();
        self.update_alpha_faces();
        self.project_inner(dt, false)
    }

    fn pressure_backend_wanted(&self) -> bool {
        // true = FFT applies
        self.numerics.pressure_solver == PressureSolverKind::Auto
            && !self.solid.iter().any(|&s| s)
            && PressureBackend::fft_line(&self.boundaries).is_some()
    }

    fn update_poisson_coefficients(&mut self) {
        let n = [self.grid.nx, self.grid.ny, self.grid.nz];
        for d in 0..3 {
            let f = &self.velocity[d];
            let periodic = self.boundaries.periodic(d);
            let mut m = n;
            m[d] += 1;
            for c in f.interior_indices() {
                let l = f.logical(c);
                let fi = l[0] as usize + m[0] * (l[1] as usize + m[1] * l[2] as usize);
                let along = l[d] as usize;
                let boundary = !periodic && (along == 0 || along == n[d]);
                let open = if self.masks.solid_face[d][c] {
                    false
                } else if boundary {
                    self.boundaries
                        .face(d, if along == 0 { 0 } else { 1 })
                        .fixes_pressure()
                } else {
                    true
                };
                self.poisson.beta[d][fi] = if open {
                    // beta = alpha / gamma with the projection's gamma: 1 in every model
                    1.0
                } else {
                    0.0
                };
            }
        }
    }

    fn project_inner(&mut self, dt: f64, with_dalpha: bool) -> Result<ProjectionReport> {
        let va = self.volume_averaging != VolumeAveraging::Off;
        let rho = self.density;
        let h = self.grid.h;
        // (re)build the pressure backend
        let want_fft = self.pressure_backend_wanted();
        let rebuild = match &self.backend {
            None => true,
            Some(PressureBackend::Fft(_)) => !want_fft,
            Some(PressureBackend::Multigrid(_)) => want_fft,
        };
        let coefficients_vary = false; // beta = 1 in every model (see projection_gamma)
        if rebuild || coefficients_vary {
            self.update_poisson_coefficients();
        }
        if rebuild {
            self.backend = Some(if want_fft {
                let line = PressureBackend::fft_line(&self.boundaries).flatten();
                PressureBackend::Fft(Box::new(super::fft_poisson::FftPoisson::new(
                    self.poisson.n,
                    h,
                    line,
                )))
            } else {
                PressureBackend::Multigrid(Box::new(MultigridSolver::new(&self.poisson)?))
            });
        } else if coefficients_vary {
            if let Some(PressureBackend::Multigrid(mg)) = &mut self.backend {
                mg.set_coefficients(&self.poisson.beta)?;
            }
        }
        // right-hand side: A phi = -(rho/dt) [div(alpha u*) + d alpha/dt]
        self.cell_divergence_into_scratch(va);
        let ncell = self.grid.cells();
        for c in 0..ncell {
            let mut dv = self.scratch[c];
            if va && with_dalpha && !self.solid[c] {
                dv += (self.void_fraction[c] - self.void_fraction_previous[c]) / dt;
            }
            self.rhs[c] = if self.solid[c] { 0.0 } else { -rho / dt * dv };
        }
        let u_ref = self.velocity_scale().max(f64::MIN_POSITIVE);
        let tol = Tolerance {
            relative: self.numerics.pressure_relative_tolerance,
            absolute: self.numerics.divergence_tolerance * u_ref / h * rho / dt,
            max_iterations: self.numerics.max_pressure_iterations,
        };
        self.phi.iter_mut().for_each(|v| *v = 0.0);
        let backend = self.backend.as_mut().expect("built above");
        let solver = backend.name();
        let report = backend.solve(
            &self.poisson,
            &self.rhs,
            &mut self.phi,
            tol,
            &mut self.scratch,
            self.numerics.check_direct_solve,
        )?;
        // correction u -= dt/(rho gamma) grad phi on free faces
        let phi = std::mem::take(&mut self.phi);
        for d in 0..3 {
            let faces = std::mem::take(&mut self.masks.free_faces[d]);
            for ff in &faces {
                let g = self.free_face_gradient(d, ff, &phi, true);
                let gamma = self.projection_gamma(d, ff.c);
                self.velocity[d].data[ff.c] -= dt / (rho * gamma) * g;
            }
            self.masks.free_faces[d] = faces;
            fill_ghosts(&mut self.velocity[d], &self.grid, &self.boundaries, false);
        }
        for c in 0..ncell {
            if !self.solid[c] {
                self.p[c] += phi[c];
            }
        }
        self.phi = phi;
        // divergence left
        self.cell_divergence_into_scratch(va);
        let mut max_div: f64 = 0.0;
        for c in 0..ncell {
            if self.solid[c] {
                continue;
            }
            let mut dv = self.scratch[c];
            if va && with_dalpha {
                dv += (self.void_fraction[c] - self.void_fraction_previous[c]) / dt;
            }
            max_div = max_div.max(dv.abs());
        }
        Ok(ProjectionReport {
            iterations: report.iterations,
            residual: report.residual,
            max_divergence: max_div,
            max_divergence_normalised: max_div * h / u_ref,
            solver,
        })
    }

    /// Pressure gradient dp/dx_d [Pa/m] on face `l` of component `d` where one is
    /// defined: between two cells, or one-sided to a boundary that fixes the pressure;
    /// `None` on a wall-type domain side (no-slip, slip, inlet) and on faces touching
    /// a solid cell, where the momentum equation does not use a pressure gradient.
    pub(crate) fn open_face_pressure_gradient(&self, d: usize, l: [isize; 3]) -> Option<f64> {
        if self.masks.solid_face[d][self.velocity[d].at(l[0], l[1], l[2])] {
            return None;
        }
        match self.face_cells(d, l) {
            (Some(_), Some(_)) => Some(self.face_gradient(d, l, &self.p, false)),
            (Some(_), None) if self.boundaries.face(d, 1).fixes_pressure() => {
                Some(self.face_gradient(d, l, &self.p, false))
            }
            (None, Some(_)) if self.boundaries.face(d, 0).fixes_pressure() => {
                Some(self.face_gradient(d, l, &self.p, false))
            }
            _ => None,
        }
    }

    /// Face masks (free / inside-solid / solid-touching flags per component).
    pub fn face_masks(&self) -> &FaceMasks {
        &self.masks
    }

    /// alpha on the faces of component `d` (padded like `velocity[d]`).
    pub fn alpha_face(&self, d: usize) -> &[f64] {
        &self.alpha_face[d]
    }
}
