//! One coupled CFD-DEM step as the seed's Figure 3.1 (and CFDEMcoupling's loop):
//! CFD solve -> void fraction -> coupling forces -> DEM sub-steps.
//!
//! The coupling interval is the number of DEM steps per CFD step (seed: 100); the
//! fluid force on each particle is computed once per CFD step and held over the
//! interval through the DEM's `external_force` hook, and its reaction is written
//! into the fluid's momentum source for the next CFD solve. So each CFD step's
//! impulse on the fluid, `-F dt_cfd`, equals the impulse the particles received over
//! the preceding interval (`F * steps * dt_dem`, `dt_cfd = steps * dt_dem` exactly);
//! [`UnresolvedCoupling::pending_fluid_impulse`] is the impulse still in flight.
//!
//! The coupling sees the two phases only through [`FluidPhase`] and
//! [`ParticlePhase`]: what it reads and writes, nothing else.

use super::forces::{particle_force, CouplingModel, FluidAtParticle, FluidProperties};
use super::kernel::{CouplingDomain, ParticleStencils, VoidFractionScheme};
use super::SuspensionDragLaw;
use crate::{Error, Result};
use std::time::Instant;

/// What the coupling needs from a fluid solver.
pub trait FluidPhase {
    /// The grid and its periodic axes.
    fn domain(&self) -> CouplingDomain;
    /// Density, viscosity and gravity.
    fn properties(&self) -> FluidProperties;
    /// One CFD step of `dt` [s] with the current void fraction and momentum source.
    fn advance(&mut self, dt: f64) -> Result<()>;
    /// Interstitial velocity at cell centre `cell` [m/s].
    fn cell_velocity(&self, cell: usize) -> [f64; 3];
    /// Interstitial velocity interpolated to the point `x` [m/s].
    fn velocity_at(&self, x: [f64; 3]) -> [f64; 3];
    /// grad p at cell centre `cell` [Pa/m].
    fn pressure_gradient(&self, cell: usize) -> [f64; 3];
    /// div tau = mu laplacian(u) at cell centre `cell` [N/m^3].
    fn viscous_term(&self, cell: usize) -> [f64; 3];
    /// The cell-centred void fraction the fluid uses (length = cells).
    fn void_fraction_mut(&mut self) -> &mut [f64];
    /// The cell-centred momentum source [N/m^3] added to the momentum equation.
    fn momentum_source_mut(&mut self) -> &mut [Vec<f64>; 3];
    /// The void fraction of the last CFD step, from which the next step takes
    /// d(alpha_f)/dt (eqs 3.17/3.19). `None` (the default): the fluid keeps its own and
    /// particles removed by a destroy boundary count as a change of alpha_f.
    fn previous_void_fraction_mut(&mut self) -> Option<&mut [f64]> {
        None
    }
    /// The cell-centred implicit momentum-exchange coefficient K [kg/(m^3 s)] the next
    /// CFD step takes at the new velocity (-K u, [`DragExchange::SemiImplicit`]). `None`
    /// (the default): the fluid has no implicit exchange term.
    fn drag_coefficient_mut(&mut self) -> Option<&mut [f64]> {
        None
    }
}

/// What the coupling needs from a DEM system.
pub trait ParticlePhase {
    fn positions(&self) -> &[[f64; 3]];
    fn radii(&self) -> &[f64];
    fn velocities(&self) -> &[[f64; 3]];
    /// Particle masses [kg].
    fn masses(&self) -> &[f64];
    /// Which particles are held fixed (they take no force). `None` (the default): none.
    fn fixed(&self) -> Option<&[bool]> {
        None
    }
    /// The force added at every DEM step (held by the coupling over its interval) [N].
    fn external_force_mut(&mut self) -> &mut [[f64; 3]];
    /// The linear drag coefficient beta [kg/s] per particle whose force -beta v (v the
    /// particle's velocity at each DEM step) the DEM adds at every step. `None` (the
    /// default): the particle phase has no such hook and only the explicit exchange runs.
    fn external_drag_mut(&mut self) -> Option<&mut [f64]> {
        None
    }
    /// The DEM time step [s].
    fn dt(&self) -> f64;
    /// One DEM step (may remove particles; the external force array follows them).
    fn advance(&mut self) -> Result<()>;
    /// Stable particle identities, in array order (removal keeps the order of the
    /// rest). `None` (the default): removed particles cannot be told apart.
    fn ids(&self) -> Option<&[u64]> {
        None
    }
}

/// How the fluid velocity at a particle is obtained for the drag.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum VelocitySampling {
    /// The void-fraction kernel's weighted average of the cell velocities (the adjoint
    /// of the force distribution; CFDEM with interpolation off for the centre scheme).
    Kernel,
    /// The fluid's own interpolation to the particle centre (CFDEM's `interpolation on`).
    Interpolated,
    /// Self-induced velocity correction by filtering: the drag reads the fluid velocity
    /// and alpha_f averaged with a cell-integrated Gaussian of standard deviation
    /// `width_per_diameter * d` (the smoothed scheme's kernel,
    /// [`VoidFractionScheme::Smoothed`]), whatever scheme gives alpha_f and distributes the
    /// force. Why: with the divided scheme and cells larger than the particle, the force
    /// lands in the 1-8 cells holding the 29 satellite points, and sampling those same
    /// cells reads the velocity the particle's own reaction gave them (it grows while the
    /// particle stays in a cell and resets when it crosses a face), not the undisturbed
    /// velocity the drag closures are written for; likewise the particle's own volume in a
    /// small cell lowers alpha_f and raises the Di Felice / Koch-Hill voidage factor of an
    /// isolated particle. The self-induced velocity at the particle falls as the combined
    /// width of the force-projection and sampling kernels grows (regularised Stokeslet:
    /// Balachandar, Liu & Lakhote 2019, JCP 376, 160-185; the undisturbed-velocity problem
    /// of volume-filtered Euler-Lagrange simulations: Evrard, Chandran, Cortez & van Wachem
    /// 2024, arXiv:2405.08188), so a filter of a few diameters recovers nearly the
    /// undisturbed state. Only the sampling
    /// changes: the force goes back with the void-fraction scheme's weights, and Model A's
    /// grad p and div tau keep the scheme's weights (their reaction enters the fluid
    /// through alpha_f), so action = reaction and momentum conservation are untouched.
    /// The width is not fitted here: [`VelocitySampling::smoothed`] reuses the smoothed
    /// scheme's default (see [`super::kernel::DEFAULT_SMOOTHING_WIDTH_PER_DIAMETER`]).
    /// Deviation from CFDEM, which samples the cell value (`interpolation off`) or the
    /// interpolated value at the centre (`interpolation on`), without correction.
    Smoothed { width_per_diameter: f64 },
    /// The cell value: the fluid velocity and alpha_f of the cell holding the particle's
    /// centre (alpha_f as the void-fraction scheme gave it), as CFDEM's drag models read
    /// them with `interpolation off` (the seed's set-up: divided void fraction, cell
    /// values). Like the smoothed sampling, only what the drag reads changes.
    Cell,
}

/// How the drag's reaction enters the fluid's momentum equation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum DragExchange {
    /// The reaction -f_drag of the last evaluation as an explicit source (the seed's and
    /// CFDEM's explicit coupling). The particle-fluid relative velocity then decays in one
    /// CFD step by the factor 1 - dt (beta/m_p + K/(rho_f alpha_f)) (explicit Euler on both
    /// phases, K = sum beta / V_c of the particle's cells), so the step is refused above
    /// that exchange time (the factor would turn negative: overshoot, then divergence
    /// past twice it).
    Explicit,
    /// The drag coefficient treated implicitly on both sides, as CFDEM's implicit
    /// momentum exchange (Ksl in its UEqn) and LIGGGHTS' `fix cfd/coupling/force/implicit`:
    /// the fluid receives sum beta (v_p - u_f^(n+1)) / V_c, i.e. K = sum beta / V_c taken
    /// at the new fluid velocity; each particle receives beta (u_s - v) at every DEM step
    /// with its velocity of that step (the held force carries beta u_s and the non-drag
    /// forces, [`ParticlePhase::external_drag_mut`] beta), and after the DEM sub-steps the
    /// fluid's explicit part is moved to the particles' end velocities. For one particle in
    /// its cells the slip then decays over a CFD step by exp(-dt/tau_p) / (1 + dt K /
    /// (rho_f alpha_f)), below 1 at any CFD step, so the CFD step is not limited by the
    /// exchange; the DEM
    /// step is refused above the particle response time m_p / beta (velocity Verlet with
    /// the drag at the drift velocity shrinks the slip by 1 - dt beta / m_p per step).
    /// Unlike the explicit exchange the two impulses differ (the fluid sees v_p and u_f of
    /// the evaluation and the new u_f, the particle its own velocity during the interval),
    /// by an amount that vanishes in a steady state.
    SemiImplicit,
}

impl DragExchange {
    /// The scene-language name.
    pub fn label(&self) -> &'static str {
        match self {
            DragExchange::Explicit => "explicit",
            DragExchange::SemiImplicit => "semi-implicit",
        }
    }
}

impl VelocitySampling {
    /// The smoothed sampling with the smoothed scheme's default width.
    pub fn smoothed() -> Self {
        VelocitySampling::Smoothed {
            width_per_diameter: super::kernel::DEFAULT_SMOOTHING_WIDTH_PER_DIAMETER,
        }
    }

    /// Refuse a non-positive or non-finite sampling width.
    pub fn validate(&self) -> Result<()> {
        if let VelocitySampling::Smoothed { width_per_diameter } = self {
            crate::error::require_positive(
                "coupling.velocity_sampling.width_per_diameter",
                *width_per_diameter,
            )?;
        }
        Ok(())
    }
}

/// The numerical knobs of the unresolved coupling.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CouplingSettings {
    pub model: CouplingModel,
    pub drag: SuspensionDragLaw,
    pub scheme: VoidFractionScheme,
    /// DEM steps per CFD step (seed: 100).
    pub dem_steps_per_cfd_step: usize,
    /// Fluid velocity (and, for [`VelocitySampling::Smoothed`], alpha_f) for the drag. The
    /// pressure gradient and viscous term of Model A always use the kernel (their
    /// reaction enters the fluid through alpha_f).
    pub velocity_sampling: VelocitySampling,
    /// How the drag's reaction enters the fluid (explicit by default).
    pub drag_exchange: DragExchange,
}

impl CouplingSettings {
    /// The seed's defaults: Model A, Di Felice, divided void fraction, interval 100.
    pub fn seed_default() -> Self {
        Self {
            model: CouplingModel::ModelA,
            drag: SuspensionDragLaw::DiFelice,
            scheme: VoidFractionScheme::Divided,
            dem_steps_per_cfd_step: 100,
            velocity_sampling: VelocitySampling::Kernel,
            drag_exchange: DragExchange::Explicit,
        }
    }

    pub fn validate(&self) -> Result<()> {
        self.scheme.validate()?;
        self.velocity_sampling.validate()?;
        if self.dem_steps_per_cfd_step == 0 {
            return Err(Error::invalid(
                "coupling.dem_steps_per_cfd_step",
                0,
                "an integer >= 1",
            ));
        }
        Ok(())
    }
}

/// Wall seconds spent in each stage of the coupled step (for the report).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StageTimes {
    pub fluid: f64,
    pub void_fraction: f64,
    pub coupling_forces: f64,
    pub dem: f64,
}

impl StageTimes {
    pub fn as_list(&self) -> Vec<(String, f64)> {
        vec![
            ("fluid solve".to_string(), self.fluid),
            ("void fraction".to_string(), self.void_fraction),
            ("coupling forces".to_string(), self.coupling_forces),
            ("DEM sub-steps".to_string(), self.dem),
        ]
    }
}

/// The coupling state: settings, the per-step particle stencils and scratch arrays.
#[derive(Debug, Clone)]
pub struct UnresolvedCoupling {
    pub settings: CouplingSettings,
    stencils: ParticleStencils,
    /// beta [kg/s] of each particle at the last evaluation.
    drag_coefficients: Vec<f64>,
    /// K = sum beta w / V_c [kg/(m^3 s)] per cell at the last evaluation.
    cell_drag_coefficient: Vec<f64>,
    /// The shortest exchange time at the last evaluation [s]: the explicit exchange time
    /// (explicit), the particle response time m_p / beta (semi-implicit); see
    /// [`DragExchange`].
    exchange_time: f64,
    /// Gaussian stencils of [`VelocitySampling::Smoothed`] (empty otherwise).
    sampling_stencils: ParticleStencils,
    cell_velocity: [Vec<f64>; 3],
    cell_pressure_gradient: [Vec<f64>; 3],
    cell_viscous_term: [Vec<f64>; 3],
    reactions: Vec<[f64; 3]>,
    on_particles: Vec<[f64; 3]>,
    /// The semi-implicit exchange's held force f + beta v_p per particle (scratch).
    held_forces: Vec<[f64; 3]>,
    /// The particles' velocities at the last evaluation (semi-implicit exchange).
    velocities_at_evaluation: Vec<[f64; 3]>,
    /// beta (v_end - v_eval) per particle of the last evaluation (scratch).
    velocity_changes: Vec<[f64; 3]>,
    sampled_velocity: Vec<[f64; 3]>,
    /// alpha_f at each particle from the sampling stencils ([`VelocitySampling::Smoothed`]).
    sampled_void_fraction: Vec<f64>,
    /// Particle identities at the last evaluation (to find the ones a DEM destroy
    /// boundary removed during the sub-steps).
    ids_at_evaluation: Vec<u64>,
    radii_at_evaluation: Vec<f64>,
    /// Total force on all particles from the last coupling evaluation [N].
    pub total_particle_force: [f64; 3],
    pub times: StageTimes,
    /// Completed coupled (CFD) steps.
    pub steps: usize,
}

impl UnresolvedCoupling {
    pub fn new(settings: CouplingSettings) -> Result<Self> {
        settings.validate()?;
        Ok(Self {
            settings,
            stencils: ParticleStencils::new(),
            sampling_stencils: ParticleStencils::new(),
            drag_coefficients: Vec::new(),
            cell_drag_coefficient: Vec::new(),
            exchange_time: f64::INFINITY,
            cell_velocity: Default::default(),
            cell_pressure_gradient: Default::default(),
            cell_viscous_term: Default::default(),
            reactions: Vec::new(),
            on_particles: Vec::new(),
            held_forces: Vec::new(),
            velocities_at_evaluation: Vec::new(),
            velocity_changes: Vec::new(),
            sampled_velocity: Vec::new(),
            sampled_void_fraction: Vec::new(),
            ids_at_evaluation: Vec::new(),
            radii_at_evaluation: Vec::new(),
            total_particle_force: [0.0; 3],
            times: StageTimes::default(),
            steps: 0,
        })
    }

    /// CFD time step = DEM steps per CFD step x DEM dt [s].
    pub fn cfd_dt(&self, dem: &impl ParticlePhase) -> f64 {
        self.settings.dem_steps_per_cfd_step as f64 * dem.dt()
    }

    /// The stencils of the last coupling evaluation (for diagnostics and tests).
    pub fn stencils(&self) -> &ParticleStencils {
        &self.stencils
    }

    /// The shortest drag-exchange time of the last evaluation [s]: the explicit exchange's
    /// CFD step, the semi-implicit exchange's DEM step must not exceed it (see
    /// [`DragExchange`]).
    pub fn exchange_time(&self) -> f64 {
        self.exchange_time
    }

    /// The fluid velocity each particle's drag used at the last evaluation [m/s].
    pub fn sampled_velocities(&self) -> &[[f64; 3]] {
        &self.sampled_velocity
    }

    /// Void fraction and coupling forces from the current state (stages 2-3 of
    /// Figure 3.1): writes alpha_f and the momentum source into the fluid and the
    /// held force into the particles' external force.
    pub fn evaluate(
        &mut self,
        fluid: &mut impl FluidPhase,
        dem: &mut impl ParticlePhase,
    ) -> Result<()> {
        let t0 = Instant::now();
        self.discount_removed_particles(fluid, dem);
        let domain = fluid.domain();
        self.stencils
            .build(&domain, &self.settings.scheme, dem.positions(), dem.radii())?;
        self.stencils
            .void_fraction(&domain.grid, dem.radii(), fluid.void_fraction_mut());
        let t1 = Instant::now();
        self.times.void_fraction += (t1 - t0).as_secs_f64();

        self.sample_cells(fluid, domain.grid.cells());
        let props = fluid.properties();
        let model = self.settings.model;
        let law = self.settings.drag;
        let n = dem.positions().len();
        self.reactions.resize(n, [0.0; 3]);
        self.on_particles.resize(n, [0.0; 3]);
        self.sampled_velocity.resize(n, [0.0; 3]);
        self.drag_coefficients.resize(n, 0.0);
        match self.settings.velocity_sampling {
            VelocitySampling::Kernel => {}
            VelocitySampling::Interpolated => {
                for (u, x) in self.sampled_velocity.iter_mut().zip(dem.positions()) {
                    *u = fluid.velocity_at(*x);
                }
            }
            VelocitySampling::Smoothed { .. } | VelocitySampling::Cell => {
                let sampling_scheme = match self.settings.velocity_sampling {
                    VelocitySampling::Smoothed { width_per_diameter } => {
                        VoidFractionScheme::Smoothed { width_per_diameter }
                    }
                    _ => VoidFractionScheme::Centre,
                };
                self.sampling_stencils.build(
                    &domain,
                    &sampling_scheme,
                    dem.positions(),
                    dem.radii(),
                )?;
                let u = view(&self.cell_velocity);
                let alpha: &[f64] = fluid.void_fraction_mut();
                self.sampled_void_fraction.resize(n, 1.0);
                for p in 0..n {
                    self.sampled_velocity[p] = self.sampling_stencils.interpolate_vector(u, p);
                    self.sampled_void_fraction[p] = self.sampling_stencils.interpolate(alpha, p);
                }
            }
        }
        let mut total = [0.0; 3];
        {
            let alpha: &[f64] = fluid.void_fraction_mut();
            let st = &self.stencils;
            let u = view(&self.cell_velocity);
            let gp = view(&self.cell_pressure_gradient);
            let visc = view(&self.cell_viscous_term);
            let (radii, velocities) = (dem.radii(), dem.velocities());
            for p in 0..n {
                let velocity = match self.settings.velocity_sampling {
                    VelocitySampling::Kernel => st.interpolate_vector(u, p),
                    _ => self.sampled_velocity[p],
                };
                self.sampled_velocity[p] = velocity;
                let void_fraction = match self.settings.velocity_sampling {
                    VelocitySampling::Smoothed { .. } | VelocitySampling::Cell => {
                        self.sampled_void_fraction[p]
                    }
                    _ => st.interpolate(alpha, p),
                };
                let mut at = FluidAtParticle {
                    velocity,
                    void_fraction,
                    ..Default::default()
                };
                if model == CouplingModel::ModelA {
                    at.pressure_gradient = st.interpolate_vector(gp, p);
                    at.viscous_term = st.interpolate_vector(visc, p);
                }
                let f = particle_force(model, law, &props, radii[p], velocities[p], &at);
                self.reactions[p] = f.explicit_reaction;
                self.on_particles[p] = f.on_particle;
                self.drag_coefficients[p] = f.drag_coefficient;
                for d in 0..3 {
                    total[d] += f.on_particle[d];
                }
            }
        }
        self.total_particle_force = total;
        self.ids_at_evaluation.clear();
        self.radii_at_evaluation.clear();
        if let Some(ids) = dem.ids() {
            self.ids_at_evaluation.extend_from_slice(ids);
            self.radii_at_evaluation.extend_from_slice(dem.radii());
        }
        self.check_exchange_time(fluid, dem, &props)?;
        let semi_implicit = self.settings.drag_exchange == DragExchange::SemiImplicit;
        if semi_implicit {
            // the particle's drag beta (u_s - v) at every DEM step: beta v_p (the drag's
            // particle-velocity part at this evaluation) moves from the held force to the
            // DEM's drag hook
            let velocities = dem.velocities();
            self.velocities_at_evaluation.clear();
            self.velocities_at_evaluation
                .extend_from_slice(&velocities[..n]);
            self.held_forces.clear();
            self.held_forces.extend((0..n).map(|p| {
                let (f, beta, v) = (
                    self.on_particles[p],
                    self.drag_coefficients[p],
                    velocities[p],
                );
                [f[0] + beta * v[0], f[1] + beta * v[1], f[2] + beta * v[2]]
            }));
            dem.external_force_mut().copy_from_slice(&self.held_forces);
            let Some(drag) = dem.external_drag_mut() else {
                return Err(Error::invalid(
                    "coupling.drag_exchange",
                    "semi-implicit",
                    "\"explicit\" for this particle phase (it has no implicit drag hook)",
                ));
            };
            drag.copy_from_slice(&self.drag_coefficients[..n]);
        } else {
            dem.external_force_mut()
                .copy_from_slice(&self.on_particles[..n]);
            if let Some(drag) = dem.external_drag_mut() {
                drag.fill(0.0);
            }
        }
        if semi_implicit {
            // the fluid takes sum beta (v_p - u_f^(n+1)): the explicit part is
            // -(reaction - beta u_s) = beta v_p - (the reaction's non-drag part)
            for p in 0..n {
                let beta = self.drag_coefficients[p];
                for d in 0..3 {
                    self.reactions[p][d] -= beta * self.sampled_velocity[p][d];
                }
            }
            let Some(k) = fluid.drag_coefficient_mut() else {
                return Err(Error::invalid(
                    "coupling.drag_exchange",
                    "semi-implicit",
                    "\"explicit\" for this fluid (it has no implicit exchange term)",
                ));
            };
            k.copy_from_slice(&self.cell_drag_coefficient);
        }
        let source = fluid.momentum_source_mut();
        for s in source.iter_mut() {
            s.fill(0.0);
        }
        self.stencils
            .distribute(&domain.grid, &self.reactions[..n], -1.0, source);
        self.times.coupling_forces += t1.elapsed().as_secs_f64();
        Ok(())
    }

    /// K per cell from the particles' beta, then the shortest exchange time over the
    /// particles; refuses the CFD step when it is longer (see [`DragExchange`]).
    fn check_exchange_time(
        &mut self,
        fluid: &mut impl FluidPhase,
        dem: &impl ParticlePhase,
        props: &FluidProperties,
    ) -> Result<()> {
        let grid = fluid.domain().grid;
        let inv_cell = 1.0 / grid.cell_volume();
        let n = self.drag_coefficients.len();
        self.cell_drag_coefficient.clear();
        self.cell_drag_coefficient.resize(grid.cells(), 0.0);
        for p in 0..n {
            let beta = self.drag_coefficients[p];
            for (c, w) in self.stencils.of(p) {
                self.cell_drag_coefficient[c] += beta * w * inv_cell; // K = sum beta / V_c
            }
        }
        let explicit = self.settings.drag_exchange == DragExchange::Explicit;
        let alpha: &[f64] = fluid.void_fraction_mut();
        let masses = dem.masses();
        let fixed = dem.fixed();
        // (rate, particle, particle response time, fluid response time)
        let mut worst = (0.0, usize::MAX, f64::INFINITY, f64::INFINITY);
        for p in 0..n {
            let beta = self.drag_coefficients[p];
            if beta <= 0.0 || masses[p] <= 0.0 {
                continue;
            }
            let held = fixed.is_some_and(|f| f[p]);
            // tau_p = m_p / beta (a fixed particle does not respond)
            let particle_time = if held {
                f64::INFINITY
            } else {
                masses[p] / beta
            };
            let mut fluid_time = f64::INFINITY;
            if explicit {
                let (mut k, mut a) = (0.0, 0.0);
                for (c, w) in self.stencils.of(p) {
                    k += w * self.cell_drag_coefficient[c];
                    a += w * alpha[c];
                }
                if k > 0.0 {
                    fluid_time = props.density * a / k; // tau_f = rho_f alpha_f / K
                }
            }
            let rate = 1.0 / particle_time + 1.0 / fluid_time;
            if rate > worst.0 {
                worst = (rate, p, particle_time, fluid_time);
            }
        }
        self.exchange_time = 1.0 / worst.0;
        let (_, p, particle_time, fluid_time) = worst;
        if explicit {
            let dt = self.settings.dem_steps_per_cfd_step as f64 * dem.dt();
            if dt > self.exchange_time {
                return Err(Error::invalid(
                    "coupling CFD step (time.dem_dt x coupling.interval)",
                    format!("{dt:.4e} s"),
                    format!(
                        "<= the explicit drag exchange time 1 / (beta/m_p + K/(rho_f alpha_f)) = \
                         {:.4e} s at particle {p} (particle response time m_p/beta = \
                         {particle_time:.4e} s, fluid response time rho_f alpha_f/K = \
                         {fluid_time:.4e} s): lower time.dem_dt or coupling.interval, or set \
                         coupling.drag_exchange = \"semi-implicit\"",
                        self.exchange_time
                    ),
                ));
            }
        } else if dem.dt() > self.exchange_time {
            return Err(Error::invalid(
                "time.dem_dt",
                format!("{:.4e} s", dem.dt()),
                format!(
                    "<= the particle response time m_p/beta = {particle_time:.4e} s at particle \
                     {p} (the semi-implicit exchange applies the drag at every DEM step, \
                     explicitly in the step's velocity)"
                ),
            ));
        }
        Ok(())
    }

    /// Cell-centred fluid fields the forces read (grad p and div tau only for Model A).
    fn sample_cells(&mut self, fluid: &impl FluidPhase, n_cells: usize) {
        let model_a = self.settings.model == CouplingModel::ModelA;
        for d in 0..3 {
            self.cell_velocity[d].resize(n_cells, 0.0);
            self.cell_pressure_gradient[d].resize(n_cells, 0.0);
            self.cell_viscous_term[d].resize(n_cells, 0.0);
        }
        for c in 0..n_cells {
            let u = fluid.cell_velocity(c);
            for d in 0..3 {
                self.cell_velocity[d][c] = u[d];
            }
            if model_a {
                let gp = fluid.pressure_gradient(c);
                let visc = fluid.viscous_term(c);
                for d in 0..3 {
                    self.cell_pressure_gradient[d][c] = gp[d];
                    self.cell_viscous_term[d][c] = visc[d];
                }
            }
        }
    }

    /// One coupled step (Figure 3.1): CFD solve with the current void fraction and
    /// momentum source -> void fraction -> coupling forces -> DEM sub-steps with the
    /// force held. Call [`evaluate`](Self::evaluate) once before the first step so the
    /// first CFD solve already sees the particles.
    pub fn step(
        &mut self,
        fluid: &mut impl FluidPhase,
        dem: &mut impl ParticlePhase,
    ) -> Result<()> {
        let dt = self.cfd_dt(dem);
        let t0 = Instant::now();
        fluid.advance(dt)?;
        self.times.fluid += t0.elapsed().as_secs_f64();
        self.evaluate(fluid, dem)?;
        let t1 = Instant::now();
        for _ in 0..self.settings.dem_steps_per_cfd_step {
            dem.advance()?;
        }
        self.times.dem += t1.elapsed().as_secs_f64();
        if self.settings.drag_exchange == DragExchange::SemiImplicit {
            self.refresh_implicit_source(fluid, dem);
        }
        self.steps += 1;
        Ok(())
    }

    /// The semi-implicit exchange's explicit part beta v_p, moved to the particles'
    /// velocities at the end of the DEM sub-steps: the next CFD solve then meets the
    /// particles as they are (CFDEM likewise hands the fluid the particles' state after the
    /// DEM run). Without it the fluid would see velocities one CFD step old, which at a CFD
    /// step of several particle response times reverses the slip. Adds beta (v_end -
    /// v_eval) with the stencils of the evaluation; a particle the DEM removed in between
    /// keeps its evaluation velocity.
    fn refresh_implicit_source(&mut self, fluid: &mut impl FluidPhase, dem: &impl ParticlePhase) {
        let n_eval = self.velocities_at_evaluation.len();
        self.velocity_changes.clear();
        self.velocity_changes.resize(n_eval, [0.0; 3]);
        let now = dem.velocities();
        let mut record = |e: usize, k: usize| {
            let (beta, held) = (self.drag_coefficients[e], self.velocities_at_evaluation[e]);
            for d in 0..3 {
                self.velocity_changes[e][d] = beta * (now[k][d] - held[d]);
            }
        };
        if now.len() == n_eval {
            for e in 0..n_eval {
                record(e, e);
            }
        } else if let Some(ids) = dem.ids() {
            // removal keeps the order of the rest: walk both id lists
            let mut k = 0;
            for (e, id) in self.ids_at_evaluation.iter().enumerate() {
                if k < ids.len() && ids[k] == *id {
                    record(e, k);
                    k += 1;
                }
            }
        }
        let grid = fluid.domain().grid;
        self.stencils.distribute(
            &grid,
            &self.velocity_changes,
            1.0,
            fluid.momentum_source_mut(),
        );
    }

    /// Particles a DEM destroy boundary removed during the sub-steps leave the domain
    /// through a side the fluid sees as a wall (the seed's sludge-line box is closed:
    /// no-slip top and bottom, section 4.2.2.3), so no fluid can flow in to take their
    /// volume. Their disappearance is bookkeeping, not transport: it must not enter
    /// d(alpha_f)/dt of the volume-averaged continuity (eqs 3.17/3.19), or the closed
    /// box's pressure equation has no solution (int d(alpha_f)/dt dV != 0 with no net
    /// flux) and its mean-removed solve spreads the lost volume over every cell as a
    /// spurious sink-driven flow towards the removal side. So the removed particles'
    /// volume is returned to alpha_f of the previous step with the stencils it was
    /// counted with: the vacated volume becomes fluid in place. Called at the start of
    /// [`evaluate`](Self::evaluate), when the fluid's previous alpha_f is the one of the
    /// last evaluation (the CFD step in between has just used it). Deviation from CFDEM
    /// (not checked how it treats deleted particles in d(voidfraction)/dt).
    fn discount_removed_particles(
        &mut self,
        fluid: &mut impl FluidPhase,
        dem: &mut impl ParticlePhase,
    ) {
        let before = self.ids_at_evaluation.len();
        let Some(after) = dem.ids() else { return };
        if after.len() >= before || self.stencils.particles() != before {
            return;
        }
        let inv_cell = 1.0 / fluid.domain().grid.cell_volume();
        let Some(previous) = fluid.previous_void_fraction_mut() else {
            return;
        };
        // removal keeps the order of the survivors: one merge walk finds the removed
        let mut j = 0;
        for (p, id) in self.ids_at_evaluation.iter().enumerate() {
            if j < after.len() && after[j] == *id {
                j += 1;
                continue;
            }
            let volume = crate::correlations::sphere_volume(self.radii_at_evaluation[p]);
            for (c, w) in self.stencils.of(p) {
                previous[c] += volume * w * inv_cell; // alpha_f = 1 - V_solid / V_c
            }
        }
    }

    /// The impulse the fluid will receive in its next CFD solve [N s]:
    /// dt_cfd times the momentum source summed over the cells times V_c.
    pub fn pending_fluid_impulse(&self, fluid: &mut impl FluidPhase, dt_cfd: f64) -> [f64; 3] {
        let vc = fluid.domain().grid.cell_volume();
        let source = fluid.momentum_source_mut();
        let mut out = [0.0; 3];
        for d in 0..3 {
            out[d] = dt_cfd * vc * source[d].iter().sum::<f64>();
        }
        out
    }
}

/// The three components of a cell vector field as slices.
fn view(f: &[Vec<f64>; 3]) -> [&[f64]; 3] {
    [&f[0][..], &f[1][..], &f[2][..]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fluid::Grid;

    /// A well-mixed fluid: one velocity for all cells, moved by the total source.
    struct MixedFluid {
        domain: CouplingDomain,
        velocity: [f64; 3],
        alpha: Vec<f64>,
        source: [Vec<f64>; 3],
    }

    impl FluidPhase for MixedFluid {
        fn domain(&self) -> CouplingDomain {
            self.domain
        }
        fn properties(&self) -> FluidProperties {
            FluidProperties {
                density: 1000.0,
                viscosity: 3e-3,
                gravity: [0.0; 3],
            }
        }
        fn advance(&mut self, dt: f64) -> Result<()> {
            let g = self.domain.grid;
            let mass = 1000.0 * g.cell_volume() * g.cells() as f64;
            for d in 0..3 {
                let impulse: f64 = self.source[d].iter().sum::<f64>() * g.cell_volume() * dt;
                self.velocity[d] += impulse / mass;
            }
            Ok(())
        }
        fn cell_velocity(&self, _cell: usize) -> [f64; 3] {
            self.velocity
        }
        fn velocity_at(&self, _x: [f64; 3]) -> [f64; 3] {
            self.velocity
        }
        fn pressure_gradient(&self, _cell: usize) -> [f64; 3] {
            [0.0; 3]
        }
        fn viscous_term(&self, _cell: usize) -> [f64; 3] {
            [0.0; 3]
        }
        fn void_fraction_mut(&mut self) -> &mut [f64] {
            &mut self.alpha
        }
        fn momentum_source_mut(&mut self) -> &mut [Vec<f64>; 3] {
            &mut self.source
        }
    }

    /// Free particles (no contacts, no gravity) moved by the external force.
    struct FreeParticles {
        x: Vec<[f64; 3]>,
        v: Vec<[f64; 3]>,
        r: Vec<f64>,
        m: Vec<f64>,
        f: Vec<[f64; 3]>,
        dt: f64,
    }

    impl ParticlePhase for FreeParticles {
        fn positions(&self) -> &[[f64; 3]] {
            &self.x
        }
        fn radii(&self) -> &[f64] {
            &self.r
        }
        fn velocities(&self) -> &[[f64; 3]] {
            &self.v
        }
        fn masses(&self) -> &[f64] {
            &self.m
        }
        fn external_force_mut(&mut self) -> &mut [[f64; 3]] {
            &mut self.f
        }
        fn dt(&self) -> f64 {
            self.dt
        }
        fn advance(&mut self) -> Result<()> {
            for i in 0..self.x.len() {
                for d in 0..3 {
                    self.v[i][d] += self.f[i][d] / self.m[i] * self.dt;
                    self.x[i][d] += self.v[i][d] * self.dt;
                }
            }
            Ok(())
        }
    }

    /// A fluid at rest but for a velocity that labels each cell (u_x = its index).
    struct LabelledCells {
        inner: MixedFluid,
    }

    impl FluidPhase for LabelledCells {
        fn domain(&self) -> CouplingDomain {
            self.inner.domain()
        }
        fn properties(&self) -> FluidProperties {
            self.inner.properties()
        }
        fn advance(&mut self, _dt: f64) -> Result<()> {
            Ok(())
        }
        fn cell_velocity(&self, cell: usize) -> [f64; 3] {
            [cell as f64, 0.0, 0.0]
        }
        fn velocity_at(&self, _x: [f64; 3]) -> [f64; 3] {
            [0.0; 3]
        }
        fn pressure_gradient(&self, _cell: usize) -> [f64; 3] {
            [0.0; 3]
        }
        fn viscous_term(&self, _cell: usize) -> [f64; 3] {
            [0.0; 3]
        }
        fn void_fraction_mut(&mut self) -> &mut [f64] {
            self.inner.void_fraction_mut()
        }
        fn momentum_source_mut(&mut self) -> &mut [Vec<f64>; 3] {
            self.inner.momentum_source_mut()
        }
    }

    #[test]
    fn the_cell_sampling_reads_the_centre_cell_and_the_kernel_sampling_a_mean() {
        let grid = Grid::new(4, 4, 4, 1e-3, [0.0; 3]).unwrap();
        let n_cells = grid.cells();
        let mut fluid = LabelledCells {
            inner: MixedFluid {
                domain: CouplingDomain::new(grid, [false; 3]),
                velocity: [0.0; 3],
                alpha: vec![1.0; n_cells],
                source: [vec![0.0; n_cells], vec![0.0; n_cells], vec![0.0; n_cells]],
            },
        };
        // a 0.5 mm particle 0.1 mm from the x face between cells 1 and 2: the divided
        // scheme's satellite points reach both cells
        let centre = [1.9e-3, 1.5e-3, 1.5e-3];
        let centre_cell = grid.idx(1, 1, 1) as f64;
        let sampled = |sampling: VelocitySampling, fluid: &mut LabelledCells| {
            let mut dem = FreeParticles {
                x: vec![centre],
                v: vec![[0.0; 3]],
                r: vec![2.5e-4],
                m: vec![1e-7],
                f: vec![[0.0; 3]],
                // (the labelled velocities, up to 63 m/s, give a response time of ~4e-5 s:
                // a CFD step of 100 x 1e-9 s stays within it)
                dt: 1e-9,
            };
            let mut c = UnresolvedCoupling::new(CouplingSettings {
                velocity_sampling: sampling,
                ..CouplingSettings::seed_default()
            })
            .unwrap();
            c.evaluate(fluid, &mut dem).unwrap();
            c.sampled_velocities()[0][0]
        };
        assert_eq!(sampled(VelocitySampling::Cell, &mut fluid), centre_cell);
        let kernel = sampled(VelocitySampling::Kernel, &mut fluid);
        assert!(
            kernel > centre_cell && kernel < centre_cell + 1.0,
            "the divided weights mix cells 1 and 2 along x: {kernel}"
        );
    }

    #[test]
    fn a_bad_sampling_width_is_refused_naming_the_field() {
        for w in [0.0, -1.0, f64::NAN] {
            let settings = CouplingSettings {
                velocity_sampling: VelocitySampling::Smoothed {
                    width_per_diameter: w,
                },
                ..CouplingSettings::seed_default()
            };
            let e = UnresolvedCoupling::new(settings).unwrap_err().to_string();
            assert!(e.contains("velocity_sampling.width_per_diameter"), "{e}");
        }
    }

    #[test]
    fn held_force_conserves_momentum_with_the_pending_impulse() {
        let grid = Grid::new(6, 6, 6, 1e-3, [0.0; 3]).unwrap();
        let n_cells = grid.cells();
        for model in [CouplingModel::ModelA, CouplingModel::ModelB] {
            let mut fluid = MixedFluid {
                domain: CouplingDomain::new(grid, [true; 3]),
                velocity: [0.0; 3],
                alpha: vec![1.0; n_cells],
                source: [vec![0.0; n_cells], vec![0.0; n_cells], vec![0.0; n_cells]],
            };
            let r = 2.5e-4;
            let m = 2600.0 * crate::correlations::sphere_volume(r);
            let mut dem = FreeParticles {
                x: vec![[1.2e-3, 2.5e-3, 3.3e-3], [4.1e-3, 0.2e-3, 5.9e-3]],
                v: vec![[0.05, -0.02, 0.01], [-0.03, 0.0, 0.04]],
                r: vec![r; 2],
                m: vec![m; 2],
                f: vec![[0.0; 3]; 2],
                dt: 1e-6,
            };
            let mut c = UnresolvedCoupling::new(CouplingSettings {
                model,
                scheme: VoidFractionScheme::smoothed(),
                dem_steps_per_cfd_step: 20,
                ..CouplingSettings::seed_default()
            })
            .unwrap();
            let dt_cfd = c.cfd_dt(&dem);
            let total = |fl: &mut MixedFluid, dm: &FreeParticles, c: &UnresolvedCoupling| {
                let fm = 1000.0 * grid.cell_volume() * n_cells as f64;
                let pend = c.pending_fluid_impulse(fl, dt_cfd);
                let mut p = [0.0; 3];
                for d in 0..3 {
                    p[d] = fm * fl.velocity[d] + pend[d];
                    for i in 0..2 {
                        p[d] += dm.m[i] * dm.v[i][d];
                    }
                }
                p
            };
            c.evaluate(&mut fluid, &mut dem).unwrap();
            let p0 = total(&mut fluid, &dem, &c);
            for _ in 0..200 {
                c.step(&mut fluid, &mut dem).unwrap();
            }
            let p1 = total(&mut fluid, &dem, &c);
            let scale = m * 0.05;
            for d in 0..3 {
                assert!(
                    (p1[d] - p0[d]).abs() < 1e-12 * scale,
                    "{model:?} {p0:?} {p1:?}"
                );
            }
            // the particles slowed towards the fluid: drag acted
            assert!(dem.v[0][0] < 0.05 * 0.9, "{:?}", dem.v[0]);
            assert_eq!(c.steps, 200);
        }
    }

    /// The well-mixed fluid with the implicit exchange term: M u^(n+1) = M u^n + dt V_c
    /// sum (S - K u^(n+1)).
    struct MixedImplicitFluid {
        inner: MixedFluid,
        k: Vec<f64>,
    }

    impl FluidPhase for MixedImplicitFluid {
        fn domain(&self) -> CouplingDomain {
            self.inner.domain()
        }
        fn properties(&self) -> FluidProperties {
            self.inner.properties()
        }
        fn advance(&mut self, dt: f64) -> Result<()> {
            let g = self.inner.domain.grid;
            let mass = 1000.0 * g.cell_volume() * g.cells() as f64;
            let k_total: f64 = self.k.iter().sum::<f64>() * g.cell_volume();
            for d in 0..3 {
                let s: f64 = self.inner.source[d].iter().sum::<f64>() * g.cell_volume();
                let u = &mut self.inner.velocity[d];
                *u = (mass * *u + dt * s) / (mass + dt * k_total);
            }
            Ok(())
        }
        fn cell_velocity(&self, cell: usize) -> [f64; 3] {
            self.inner.cell_velocity(cell)
        }
        fn velocity_at(&self, x: [f64; 3]) -> [f64; 3] {
            self.inner.velocity_at(x)
        }
        fn pressure_gradient(&self, cell: usize) -> [f64; 3] {
            self.inner.pressure_gradient(cell)
        }
        fn viscous_term(&self, cell: usize) -> [f64; 3] {
            self.inner.viscous_term(cell)
        }
        fn void_fraction_mut(&mut self) -> &mut [f64] {
            self.inner.void_fraction_mut()
        }
        fn momentum_source_mut(&mut self) -> &mut [Vec<f64>; 3] {
            self.inner.momentum_source_mut()
        }
        fn drag_coefficient_mut(&mut self) -> Option<&mut [f64]> {
            Some(&mut self.k)
        }
    }

    /// Free particles with the DEM's drag hook: v += dt (f - beta v) / m per step.
    struct DraggedParticles {
        inner: FreeParticles,
        beta: Vec<f64>,
    }

    impl ParticlePhase for DraggedParticles {
        fn positions(&self) -> &[[f64; 3]] {
            &self.inner.x
        }
        fn radii(&self) -> &[f64] {
            &self.inner.r
        }
        fn velocities(&self) -> &[[f64; 3]] {
            &self.inner.v
        }
        fn masses(&self) -> &[f64] {
            &self.inner.m
        }
        fn external_force_mut(&mut self) -> &mut [[f64; 3]] {
            &mut self.inner.f
        }
        fn external_drag_mut(&mut self) -> Option<&mut [f64]> {
            Some(&mut self.beta)
        }
        fn dt(&self) -> f64 {
            self.inner.dt
        }
        fn advance(&mut self) -> Result<()> {
            let p = &mut self.inner;
            for i in 0..p.x.len() {
                for d in 0..3 {
                    p.v[i][d] += (p.f[i][d] - self.beta[i] * p.v[i][d]) / p.m[i] * p.dt;
                    p.x[i][d] += p.v[i][d] * p.dt;
                }
            }
            Ok(())
        }
    }

    #[test]
    fn the_semi_implicit_exchange_relaxes_the_slip_at_ten_response_times_and_refuses_a_dem_step_above_one(
    ) {
        let grid = Grid::new(6, 6, 6, 1e-3, [0.0; 3]).unwrap();
        let n_cells = grid.cells();
        let r = 2.5e-4;
        let m = 2600.0 * crate::correlations::sphere_volume(r);
        let fresh = |dt: f64| {
            let fluid = MixedImplicitFluid {
                inner: MixedFluid {
                    domain: CouplingDomain::new(grid, [true; 3]),
                    velocity: [0.05, 0.0, 0.0],
                    alpha: vec![1.0; n_cells],
                    source: [vec![0.0; n_cells], vec![0.0; n_cells], vec![0.0; n_cells]],
                },
                k: vec![0.0; n_cells],
            };
            let dem = DraggedParticles {
                inner: FreeParticles {
                    x: vec![[3.1e-3, 2.9e-3, 3.0e-3]],
                    v: vec![[0.0; 3]],
                    r: vec![r],
                    m: vec![m],
                    f: vec![[0.0; 3]],
                    dt,
                },
                beta: vec![0.0],
            };
            (fluid, dem)
        };
        let settings = |interval: usize| CouplingSettings {
            model: CouplingModel::ModelB,
            scheme: VoidFractionScheme::smoothed(),
            dem_steps_per_cfd_step: interval,
            drag_exchange: DragExchange::SemiImplicit,
            ..CouplingSettings::seed_default()
        };
        // the particle response time m_p / beta of the grain at rest in the 0.05 m/s stream
        let (mut fluid, mut dem) = fresh(1e-6);
        let mut c = UnresolvedCoupling::new(settings(1)).unwrap();
        c.evaluate(&mut fluid, &mut dem).unwrap();
        let tau = c.exchange_time();
        assert!(tau > 1e-4 && tau < 1.0, "tau_p {tau:e} s");
        assert_eq!(dem.beta[0], m / tau);

        // CFD step 10 tau_p (500 DEM steps of tau_p / 50): the slip shrinks at every CFD step
        // and never changes sign (the explicit exchange refuses any step above ~tau_p)
        let (mut fluid, mut dem) = fresh(tau / 50.0);
        let mut c = UnresolvedCoupling::new(settings(500)).unwrap();
        c.evaluate(&mut fluid, &mut dem).unwrap();
        let mut slip = fluid.inner.velocity[0] - dem.inner.v[0][0];
        for _ in 0..8 {
            c.step(&mut fluid, &mut dem).unwrap();
            let now = fluid.inner.velocity[0] - dem.inner.v[0][0];
            // (down to round-off: 1e-13 of the 0.05 m/s stream)
            let floor = 1e-13 * 0.05;
            assert!(
                now.is_finite() && now > -floor,
                "the slip reversed: {slip} -> {now}"
            );
            assert!(now < 0.5 * slip || now < floor, "{slip} -> {now}");
            slip = now;
        }
        assert!(slip.abs() < 1e-13 * 0.05, "slip {slip} m/s left");

        // a DEM step above tau_p: refused naming time.dem_dt and the particle response time
        let (mut fluid, mut dem) = fresh(1.5 * tau);
        let mut c = UnresolvedCoupling::new(settings(1)).unwrap();
        let err = c.evaluate(&mut fluid, &mut dem).unwrap_err().to_string();
        for words in ["time.dem_dt", "particle response time"] {
            assert!(err.contains(words), "{words:?} missing from: {err}");
        }
    }
}
