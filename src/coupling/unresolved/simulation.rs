//! A coupled unresolved CFD-DEM simulation built from a [`DemSystem`] and a
//! [`FluidSolver`]: the two parts as a scene made them, plus the coupling state.

use super::coupled::{CouplingSettings, FluidPhase, ParticlePhase, UnresolvedCoupling};
use super::forces::{CouplingModel, FluidProperties};
use super::kernel::CouplingDomain;
use crate::dem::DemSystem;
use crate::fluid::{FluidSolver, VolumeAveraging};
use crate::{Error, Result};

impl FluidPhase for FluidSolver {
    fn domain(&self) -> CouplingDomain {
        let b = self.boundaries();
        CouplingDomain::new(*self.grid(), [b.periodic(0), b.periodic(1), b.periodic(2)])
    }
    fn properties(&self) -> FluidProperties {
        FluidProperties {
            density: self.density(),
            viscosity: self.viscosity(),
            gravity: self.gravity(),
        }
    }
    fn advance(&mut self, dt: f64) -> Result<()> {
        self.step(dt).map(|_| ())
    }
    fn cell_velocity(&self, cell: usize) -> [f64; 3] {
        FluidSolver::cell_velocity(self, cell)
    }
    fn velocity_at(&self, x: [f64; 3]) -> [f64; 3] {
        FluidSolver::velocity_at(self, x)
    }
    fn pressure_gradient(&self, cell: usize) -> [f64; 3] {
        FluidSolver::pressure_gradient(self, cell)
    }
    fn viscous_term(&self, cell: usize) -> [f64; 3] {
        FluidSolver::viscous_term(self, cell)
    }
    fn void_fraction_mut(&mut self) -> &mut [f64] {
        FluidSolver::void_fraction_mut(self)
    }
    fn momentum_source_mut(&mut self) -> &mut [Vec<f64>; 3] {
        FluidSolver::momentum_source_mut(self)
    }
    fn previous_void_fraction_mut(&mut self) -> Option<&mut [f64]> {
        Some(FluidSolver::void_fraction_previous_mut(self))
    }
    fn drag_coefficient_mut(&mut self) -> Option<&mut [f64]> {
        Some(FluidSolver::drag_coefficient_mut(self))
    }
}

impl ParticlePhase for DemSystem {
    fn positions(&self) -> &[[f64; 3]] {
        &self.particles().position
    }
    fn radii(&self) -> &[f64] {
        &self.particles().radius
    }
    fn velocities(&self) -> &[[f64; 3]] {
        &self.particles().velocity
    }
    fn masses(&self) -> &[f64] {
        &self.particles().mass
    }
    fn fixed(&self) -> Option<&[bool]> {
        Some(&self.particles().fixed)
    }
    fn external_force_mut(&mut self) -> &mut [[f64; 3]] {
        &mut self.particles_mut().external_force
    }
    fn external_drag_mut(&mut self) -> Option<&mut [f64]> {
        Some(&mut self.particles_mut().external_drag)
    }
    fn dt(&self) -> f64 {
        DemSystem::dt(self)
    }
    fn advance(&mut self) -> Result<()> {
        self.step()
    }
    fn ids(&self) -> Option<&[u64]> {
        Some(&self.particles().id)
    }
}

/// A fluid whose pressure is still identically zero gets the hydrostatic pressure
/// p = rho_f g . x (cell centres), so the first coupling interval already sees Model A's
/// buoyancy -V_p grad p; skipped when gravity has a component along a periodic axis
/// (no periodic hydrostatic field exists). The fluid's first projection fixes the constant.
fn initialise_hydrostatic_pressure(fluid: &mut FluidSolver) {
    let g = fluid.gravity();
    let b = fluid.boundaries();
    if fluid.pressure().iter().any(|&p| p != 0.0) || (0..3).any(|d| g[d] != 0.0 && b.periodic(d)) {
        return;
    }
    let grid = *fluid.grid();
    let top = grid.extent();
    for k in 0..grid.nz {
        for j in 0..grid.ny {
            for i in 0..grid.nx {
                let x = grid.cell_centre(i, j, k);
                let mut p = 0.0;
                for d in 0..3 {
                    // measured from the far corner, so p >= 0 for gravity along -axis
                    p += fluid.density() * g[d] * (x[d] - grid.origin[d] - top[d]);
                }
                fluid.pressure_mut()[grid.idx(i, j, k)] = p;
            }
        }
    }
}

/// The fluid, the particles and the coupling between them.
#[derive(Debug)]
pub struct CoupledSimulation {
    fluid: FluidSolver,
    dem: DemSystem,
    coupling: UnresolvedCoupling,
}

impl CoupledSimulation {
    /// The parts of a restored run, as the checkpoint left them (nothing is evaluated).
    pub(crate) fn from_restored_parts(
        fluid: FluidSolver,
        dem: DemSystem,
        coupling: UnresolvedCoupling,
    ) -> Self {
        Self {
            fluid,
            dem,
            coupling,
        }
    }

    /// The fluid phase.
    pub fn fluid(&self) -> &FluidSolver {
        &self.fluid
    }

    /// The fluid phase, mutable.
    pub fn fluid_mut(&mut self) -> &mut FluidSolver {
        &mut self.fluid
    }

    /// The particles.
    pub fn dem(&self) -> &DemSystem {
        &self.dem
    }

    /// The particles, mutable.
    pub fn dem_mut(&mut self) -> &mut DemSystem {
        &mut self.dem
    }

    /// The coupling state (settings, stage times, the last evaluation's force sums).
    pub fn coupling(&self) -> &UnresolvedCoupling {
        &self.coupling
    }

    /// Couple `fluid` and `dem` with `settings`. The DEM needs a fixed time step
    /// (`TimeStep::Fixed`): the CFD step is `dem_steps_per_cfd_step * dem.dt()`. The
    /// fluid's volume averaging is set from the coupling model and its gravity from
    /// the DEM's (one gravity for both phases). The void fraction and coupling forces
    /// are evaluated once here, so the first CFD solve already sees the particles.
    pub fn new(
        mut fluid: FluidSolver,
        mut dem: DemSystem,
        settings: CouplingSettings,
    ) -> Result<Self> {
        if !(dem.dt().is_finite() && dem.dt() > 0.0) {
            return Err(Error::invalid(
                "dem.time_step (coupled run)",
                dem.dt(),
                "a fixed DEM time step > 0 s (TimeStep::Fixed)",
            ));
        }
        fluid.set_volume_averaging(match settings.model {
            CouplingModel::ModelA => VolumeAveraging::ModelA,
            CouplingModel::ModelB => VolumeAveraging::ModelB,
        });
        fluid.set_gravity(dem.params().gravity())?;
        initialise_hydrostatic_pressure(&mut fluid);
        let mut coupling = UnresolvedCoupling::new(settings)?;
        coupling.evaluate(&mut fluid, &mut dem)?;
        fluid.reset_void_fraction_history();
        Ok(Self {
            fluid,
            dem,
            coupling,
        })
    }

    /// The CFD time step [s].
    pub fn cfd_dt(&self) -> f64 {
        self.coupling.cfd_dt(&self.dem)
    }

    /// One coupled step (seed Figure 3.1).
    pub fn step(&mut self) -> Result<()> {
        self.coupling.step(&mut self.fluid, &mut self.dem)
    }

    /// Simulated time [s] (of the DEM, which has completed every sub-step).
    pub fn time(&self) -> f64 {
        self.dem.time()
    }

    /// Total momentum of fluid and particles plus the impulses in flight [kg m/s]:
    /// sum of rho_f alpha_f u over the faces (Model A/B momentum per unit volume),
    /// the particles' momentum at the half step, sum (m v + F dt_dem / 2), and the
    /// impulse the next CFD solve will apply as the reaction of the held coupling force:
    /// dt_cfd times the summed momentum source, plus (Model A) the implicit reaction of
    /// the pressure-gradient and viscous forces (eq 3.18 through alpha_f).
    ///
    /// The half step: velocity Verlet kicks each particle by F dt/2 with the force F of
    /// the end of the last DEM step (contacts, gravity and the held coupling force) before
    /// the next drift, so m v(t_n) lags the impulse received by that half kick; the
    /// leapfrog velocity v(t_n + dt/2) = v + F dt / (2m) is the one that changes by exactly
    /// F dt per step (Hairer, Lubich & Wanner 2003, Geometric Numerical Integration,
    /// section I.1.4), so with it the coupling's exchange balances the fluid's to round-off.
    pub fn total_momentum(&mut self) -> [f64; 3] {
        let dt = self.cfd_dt();
        let mut pending = self.coupling.pending_fluid_impulse(&mut self.fluid, dt);
        if self.coupling.settings.model == CouplingModel::ModelA {
            // Model A's implicit reaction, (1 - alpha_f)(grad p - div tau) per volume
            // (eq 3.18 through alpha_f), which the next CFD step applies
            let vc = self.fluid.grid().cell_volume();
            for c in 0..self.fluid.grid().cells() {
                let r = super::forces::model_a_implicit_reaction(
                    self.fluid.void_fraction()[c],
                    self.fluid.pressure_gradient(c),
                    self.fluid.viscous_term(c),
                );
                for d in 0..3 {
                    pending[d] += dt * vc * r[d];
                }
            }
        }
        let particles = self.dem.particles().linear_momentum();
        let half_kick = 0.5 * self.dem.dt();
        let p = self.dem.particles();
        let g = self.dem.params().gravity();
        let mut owed = [0.0; 3];
        if self.dem.step_count() == 0 {
            // before its first step the DEM has not computed F yet: its set-up will take
            // the held coupling force and gravity (contacts sum to zero)
            for (f, m) in p.external_force.iter().zip(&p.mass) {
                for d in 0..3 {
                    owed[d] += half_kick * (f[d] + m * g[d]);
                }
            }
        } else {
            for f in &p.force {
                for d in 0..3 {
                    owed[d] += half_kick * f[d];
                }
            }
        }
        let fluid = self.fluid_momentum();
        std::array::from_fn(|d| fluid[d] + particles[d] + owed[d] + pending[d])
    }

    /// Fluid momentum sum over faces of rho_f alpha_face u h^3 [kg m/s] (interior and
    /// periodic faces counted once).
    pub fn fluid_momentum(&self) -> [f64; 3] {
        let g = *self.fluid.grid();
        let vol = g.cell_volume() * self.fluid.density();
        let n = [g.nx, g.ny, g.nz];
        std::array::from_fn(|d| {
            let f = &self.fluid.velocity()[d];
            let alpha = self.fluid.alpha_face(d);
            let periodic = self.fluid.boundaries().periodic(d);
            let mut sum = 0.0;
            let mut m = n;
            m[d] += 1;
            for k in 0..m[2] {
                for j in 0..m[1] {
                    for i in 0..m[0] {
                        let l = [i, j, k];
                        if periodic && l[d] == n[d] {
                            continue; // the periodic image of face 0
                        }
                        let c = f.at(i as isize, j as isize, k as isize);
                        sum += alpha[c] * f.data()[c];
                    }
                }
            }
            sum * vol
        })
    }
}
