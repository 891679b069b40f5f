//! The fluid solver's state: [`FluidSolver`] holds the grid, the fluid's properties,
//! the face velocities, pressure, void fractions and momentum source, the boundary
//! conditions and solid mask with the face masks derived from them, and the buffers
//! of the stages. The stages that advance it are in [`super::step`] (predictor,
//! pressure, projection, boundary forcing); the discrete operators they share are in
//! [`super::operators`]; the checkpoint in [`super::checkpoint`].
//!
//! Use: `FluidSolver::new(grid, boundaries, density, viscosity)?`, then set the
//! velocity, solid mask, forcing and numerics, then `step(dt)` or `step_adaptive()`.
//! The fields are private to `fluid`: the rest of the code reads them through
//! accessors (`grid()`, `velocity()`, `pressure()`, `numerics()`, `time()`, ...) and
//! changes them through validated setters (`set_gravity`, `set_numerics`, ...) or the
//! few in-place views a coupling needs (`velocity_data_mut`, `pressure_mut`, ...).

#![allow(clippy::needless_range_loop)] // stencil loops index several arrays by cell

use super::boundary::Boundaries;
use super::field::StaggeredField;
use super::momentum::{fill_ghosts, FaceMasks};
use super::multigrid::PoissonSystem;
use super::parameters::{MeanVelocityForcing, Numerics, VolumeAveraging};
use super::pressure::PressureBackend;
use super::Grid;
use crate::{Error, Result};

/// Incompressible Navier-Stokes on a uniform MAC grid (see the module docs of `fluid`).
#[derive(Debug)]
pub struct FluidSolver {
    pub(super) grid: Grid,
    /// Fluid density rho_f [kg/m^3].
    pub(super) density: f64,
    /// Dynamic viscosity mu [Pa s].
    pub(super) viscosity: f64,
    /// Gravity [m/s^2]; enters as rho_f alpha_f g (seed eqs 3.18-3.19).
    pub(super) gravity: [f64; 3],
    /// Face velocities [m/s]: `velocity[0]` = u on x faces, `[1]` = v, `[2]` = w.
    pub(super) velocity: [StaggeredField; 3],
    /// Cell-centred pressure [Pa] (kinematic p times rho: true pressure), index `grid.idx`.
    pub(super) p: Vec<f64>,
    /// Cell-centred fluid volume fraction alpha_f (default 1).
    pub(super) void_fraction: Vec<f64>,
    /// alpha_f of the previous step, for d(alpha_f)/dt in eq 3.17 (updated by `step`).
    pub(super) void_fraction_previous: Vec<f64>,
    /// Cell-centred force density [N/m^3] added to the momentum right-hand side
    /// (the coupling writes -F_p here).
    pub(super) momentum_source: [Vec<f64>; 3],
    /// Cell-centred momentum-exchange coefficient K [kg/(m^3 s)] of a semi-implicit drag
    /// exchange: the momentum equation gains -K u, taken at the new velocity (CFDEM's
    /// implicit Ksl term; zero unless a coupling writes it).
    pub(super) drag_coefficient: Vec<f64>,
    /// Which equations are solved (seed section 3.1.3).
    pub(super) volume_averaging: VolumeAveraging,
    pub(super) numerics: Numerics,
    /// Simulated time [s].
    pub(super) time: f64,
    /// Steps taken.
    pub(super) steps: u64,
    pub(super) boundaries: Boundaries,
    pub(super) solid: Vec<bool>,
    pub(super) masks: FaceMasks,
    /// Axes that carry derivatives (not periodic with a single cell).
    pub(super) active: [bool; 3],
    pub(super) forcing: Option<MeanVelocityForcing>,
    pub(super) forcing_acceleration: f64,
    /// Bulk velocity that a coupling removes after each step (see
    /// [`FluidSolver::set_mean_velocity_lead`]); the forcing's predictor target is raised by it.
    pub(super) forcing_lead: f64,
    /// alpha on faces (1 when volume averaging is off), padded like the velocity.
    pub(super) alpha_face: [Vec<f64>; 3],
    /// alpha on faces of the previous step (from `void_fraction_previous`).
    pub(super) alpha_face_previous: [Vec<f64>; 3],
    /// alpha_f u on the faces: the transporting field of the conservative advection.
    pub(super) transport: [StaggeredField; 3],
    pub(super) adv: [StaggeredField; 3],
    pub(super) adv_prev: [StaggeredField; 3],
    /// AB2 history: (dt of the previous step, whether it held the viscous term).
    pub(super) history: Option<(f64, bool)>,
    pub(super) star: [StaggeredField; 3],
    /// CG work vectors of the implicit viscous solve, per component.
    pub(super) cg: [[StaggeredField; 4]; 3],
    pub(super) poisson: PoissonSystem,
    pub(super) backend: Option<PressureBackend>,
    pub(super) phi: Vec<f64>,
    pub(super) rhs: Vec<f64>,
    pub(super) scratch: Vec<f64>,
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
            drag_coefficient: vec![0.0; n],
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

    /// The grid the fluid lives on.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// Gravity [m/s^2]; enters as rho_f alpha_f g (seed eqs 3.18-3.19).
    pub fn gravity(&self) -> [f64; 3] {
        self.gravity
    }

    /// Set gravity [m/s^2] (refused unless every component is finite).
    pub fn set_gravity(&mut self, gravity: [f64; 3]) -> Result<()> {
        if gravity.iter().any(|g| !g.is_finite()) {
            return Err(Error::invalid(
                "fluid.gravity",
                format!("{gravity:?}"),
                "finite components [m/s^2]",
            ));
        }
        self.gravity = gravity;
        Ok(())
    }

    /// Face velocities [m/s]: `velocity()[0]` = u on x faces, `[1]` = v, `[2]` = w
    /// (set them with [`FluidSolver::set_velocity`]).
    pub fn velocity(&self) -> &[StaggeredField; 3] {
        &self.velocity
    }

    /// The padded face values of u, v, w (laid out as `velocity()[d]`, ghosts included)
    /// for a coupling that writes them in place, e.g. the immersed-boundary forcing;
    /// boundary values are not re-imposed (the caller projects afterwards).
    pub fn velocity_data_mut(&mut self) -> [&mut [f64]; 3] {
        let [u, v, w] = &mut self.velocity;
        [&mut u.data[..], &mut v.data[..], &mut w.data[..]]
    }

    /// Cell-centred pressure [Pa] (kinematic p times rho: true pressure), index `grid.idx`.
    pub fn pressure(&self) -> &[f64] {
        &self.p
    }

    /// The pressure to be written in place, e.g. an initial field (one value per cell).
    pub fn pressure_mut(&mut self) -> &mut [f64] {
        &mut self.p
    }

    /// Which equations are solved (seed section 3.1.3).
    pub fn volume_averaging(&self) -> VolumeAveraging {
        self.volume_averaging
    }

    /// Choose the equations: plain Navier-Stokes or volume-averaged Model A / B.
    pub fn set_volume_averaging(&mut self, volume_averaging: VolumeAveraging) {
        self.volume_averaging = volume_averaging;
    }

    /// The numerical settings (replace them with [`FluidSolver::set_numerics`]).
    pub fn numerics(&self) -> &Numerics {
        &self.numerics
    }

    /// Replace the numerical settings (`Numerics { cfl: 0.3, ..*fluid.numerics() }`);
    /// refused unless cfl is in (0, 1] (eq 3.9), the tolerances finite and >= 0 and
    /// the pressure iteration cap >= 1.
    pub fn set_numerics(&mut self, numerics: Numerics) -> Result<()> {
        if !(numerics.cfl > 0.0 && numerics.cfl <= 1.0) {
            return Err(Error::invalid(
                "numerics.cfl",
                numerics.cfl,
                "(0, 1] (eq 3.9)",
            ));
        }
        for (name, value) in [
            (
                "numerics.divergence_tolerance",
                numerics.divergence_tolerance,
            ),
            (
                "numerics.pressure_relative_tolerance",
                numerics.pressure_relative_tolerance,
            ),
            ("numerics.viscous_tolerance", numerics.viscous_tolerance),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(Error::invalid(name, value, "a finite value >= 0"));
            }
        }
        if numerics.max_pressure_iterations == 0 {
            return Err(Error::invalid(
                "numerics.max_pressure_iterations",
                0,
                "an integer >= 1",
            ));
        }
        self.numerics = numerics;
        Ok(())
    }

    /// Simulated time [s].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// x-face velocity u [m/s] (`velocity()[0]`).
    pub fn u(&self) -> &StaggeredField {
        &self.velocity[0]
    }
    /// y-face velocity v [m/s] (`velocity()[1]`).
    pub fn v(&self) -> &StaggeredField {
        &self.velocity[1]
    }
    /// z-face velocity w [m/s] (`velocity()[2]`).
    pub fn w(&self) -> &StaggeredField {
        &self.velocity[2]
    }

    /// Fluid density rho_f [kg/m^3].
    pub fn density(&self) -> f64 {
        self.density
    }

    /// Dynamic viscosity mu [Pa s].
    pub fn viscosity(&self) -> f64 {
        self.viscosity
    }

    /// Cell-centred fluid volume fraction alpha_f, index `grid.idx` (default 1).
    pub fn void_fraction(&self) -> &[f64] {
        &self.void_fraction
    }

    /// alpha_f to be written in place by a coupling (one value per cell).
    pub fn void_fraction_mut(&mut self) -> &mut [f64] {
        &mut self.void_fraction
    }

    /// Set alpha_f from one value per cell (checked at the next step: (0, 1] with
    /// volume averaging).
    pub fn set_void_fraction(&mut self, alpha: &[f64]) -> Result<()> {
        if alpha.len() != self.void_fraction.len() {
            return Err(Error::invalid(
                "fluid.void_fraction length",
                alpha.len(),
                format!("one value per cell: {}", self.void_fraction.len()),
            ));
        }
        self.void_fraction.copy_from_slice(alpha);
        Ok(())
    }

    /// alpha_f of the previous step, from which the step takes d(alpha_f)/dt (eq 3.17).
    pub fn void_fraction_previous(&self) -> &[f64] {
        &self.void_fraction_previous
    }

    /// The previous step's alpha_f, to be written in place by a coupling.
    pub fn void_fraction_previous_mut(&mut self) -> &mut [f64] {
        &mut self.void_fraction_previous
    }

    /// Cell-centred force density [N/m^3] added to the momentum right-hand side, per
    /// component (the coupling writes -F_p here).
    pub fn momentum_source(&self) -> &[Vec<f64>; 3] {
        &self.momentum_source
    }

    /// The momentum source to be written in place by a coupling (keep one value per
    /// cell in each component).
    pub fn momentum_source_mut(&mut self) -> &mut [Vec<f64>; 3] {
        &mut self.momentum_source
    }

    /// The cell-centred implicit momentum-exchange coefficient K [kg/(m^3 s)]: the
    /// momentum equation gains -K u at the new velocity.
    pub fn drag_coefficient(&self) -> &[f64] {
        &self.drag_coefficient
    }

    /// K to be written in place by a coupling (one non-negative value per cell).
    pub fn drag_coefficient_mut(&mut self) -> &mut [f64] {
        &mut self.drag_coefficient
    }

    /// Bytes held by the main per-cell arrays (velocity, pressure, void fractions,
    /// momentum source).
    pub fn main_array_bytes(&self) -> usize {
        8 * (self
            .velocity
            .iter()
            .map(|v| v.data.capacity())
            .sum::<usize>()
            + self.p.capacity()
            + self.void_fraction.capacity()
            + self.void_fraction_previous.capacity()
            + self.drag_coefficient.capacity()
            + self
                .momentum_source
                .iter()
                .map(|v| v.capacity())
                .sum::<usize>())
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

    pub(super) fn update_active_axes(&mut self) {
        let n = [self.grid.nx, self.grid.ny, self.grid.nz];
        self.active = std::array::from_fn(|a| !(self.boundaries.periodic(a) && n[a] == 1));
    }

    pub(super) fn rebuild_masks(&mut self) {
        self.update_active_axes();
        self.masks = FaceMasks::new(&self.grid, &self.boundaries, &self.solid, &self.velocity);
        self.backend = None;
        self.history = None;
        self.apply_boundary_values();
    }

    /// Zero every solid face and refresh ghosts / prescribed boundary faces.
    pub(super) fn apply_boundary_values(&mut self) {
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

    /// Face masks (free / inside-solid / solid-touching flags per component).
    pub fn face_masks(&self) -> &FaceMasks {
        &self.masks
    }

    /// alpha on the faces of component `d` (padded like `velocity[d]`).
    pub fn alpha_face(&self, d: usize) -> &[f64] {
        &self.alpha_face[d]
    }
}
