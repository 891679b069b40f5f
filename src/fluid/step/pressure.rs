//! The pressure stage of the projection (seed eq 3.8): the Poisson system
//! `A phi = -(rho/dt) [div(alpha u*) + d(alpha)/dt]`, `A = -div(beta grad)`, its
//! solver chosen and (re)built when the boundaries or the mask change (FFT +
//! tridiagonal where it applies, multigrid-preconditioned CG otherwise, see
//! [`crate::fluid::pressure`]), and the solve to the tolerance of
//! [`crate::fluid::Numerics`].

use crate::fluid::fft_poisson::FftPoisson;
use crate::fluid::multigrid::{MultigridSolver, SolveReport, Tolerance};
use crate::fluid::pressure::{PressureBackend, PressureSolverKind};
use crate::fluid::FluidSolver;
use crate::Result;

/// What the pressure solve returned, with the velocity scale its tolerance used.
pub(super) struct PressureSolve {
    pub report: SolveReport,
    pub solver: &'static str,
    /// U_ref of the divergence tolerance [m/s].
    pub u_ref: f64,
}

impl FluidSolver {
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

    /// (Re)build the pressure backend if the wanted kind changed (or none is built).
    pub(super) fn prepare_pressure_backend(&mut self) -> Result<()> {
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
                PressureBackend::Fft(Box::new(FftPoisson::new(self.poisson.n, h, line)))
            } else {
                PressureBackend::Multigrid(Box::new(MultigridSolver::new(&self.poisson)?))
            });
        } else if coefficients_vary {
            if let Some(PressureBackend::Multigrid(mg)) = &mut self.backend {
                mg.set_coefficients(&self.poisson.beta)?;
            }
        }
        Ok(())
    }

    /// The right-hand side of the pressure equation into `rhs` from the current u*.
    pub(super) fn pressure_rhs(&mut self, dt: f64, with_dalpha: bool) {
        let va = self.volume_averaging != crate::fluid::VolumeAveraging::Off;
        let rho = self.density;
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
    }

    /// Solve for the pressure increment phi (zero start) to the step's tolerance.
    pub(super) fn solve_pressure(&mut self, dt: f64) -> Result<PressureSolve> {
        let rho = self.density;
        let h = self.grid.h;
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
        Ok(PressureSolve {
            report,
            solver,
            u_ref,
        })
    }
}
