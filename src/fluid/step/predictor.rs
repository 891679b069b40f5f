//! The predictor (seed eqs 3.7-3.8; 3.18-3.19 with volume averaging):
//! `u* = u^n + dt [ -AB2(div(uu)) + nu/gamma lap(u) (explicit AB2 or theta-implicit)
//! - grad p^n / (rho gamma) + g + S / (rho alpha) + G e_forcing ]`, the advection term
//! `N` with its Adams-Bashforth 2 history and the implicit viscous (Helmholtz) solve.
//! The result is left in the solver's `star` buffer for the boundary stage.

#![allow(clippy::needless_range_loop)] // stencil loops index several arrays by cell

use crate::fluid::field::StaggeredField;
use crate::fluid::momentum::{
    advection, advection_by, fill_ghosts, fill_ghosts_axes, laplacian_at, FreeFace, NO_CELL,
};
use crate::fluid::parameters::{ViscousScheme, VolumeAveraging, EXPLICIT_VISCOUS_LIMIT};
use crate::fluid::FluidSolver;
use crate::{Error, Result};

impl FluidSolver {
    /// Weight theta of the new time level in the viscous term for a step of `dt`:
    /// 0 explicit (AB2), 1/2 Crank-Nicolson, 1 backward Euler.
    pub(super) fn viscous_theta(&self, dt: f64) -> f64 {
        let h = self.grid.h;
        let inv_h2 = 1.0 / (h * h);
        let nu = self.viscosity / self.density;
        // viscous scheme: explicit while stable and cheap, implicit otherwise
        let r_visc = nu * dt * inv_h2 / self.min_gamma();
        match self.numerics.viscous_scheme {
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
        }
    }

    /// The advection term N of this step into `adv` (the explicit viscous term included
    /// without volume averaging), from the current velocity.
    pub(super) fn advection_terms(&mut self, explicit_visc: bool) {
        let h = self.grid.h;
        let inv_h2 = 1.0 / (h * h);
        let nu = self.viscosity / self.density;
        let va = self.volume_averaging != VolumeAveraging::Off;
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
    }

    /// The predictor's velocity u* into `star`: u^n plus dt times the AB2-extrapolated
    /// advection, the explicit part of the viscous term, the pressure gradient of p^n and
    /// the body terms.
    pub(super) fn predictor_rhs(&mut self, dt: f64, theta: f64) {
        let h = self.grid.h;
        let inv_h2 = 1.0 / (h * h);
        let rho = self.density;
        let nu = self.viscosity / rho;
        let va = self.volume_averaging != VolumeAveraging::Off;
        let explicit_visc = theta == 0.0;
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
        let has_implicit_drag = self.drag_coefficient.iter().any(|k| *k != 0.0);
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
                if has_implicit_drag {
                    // the exchange -K u* at the new velocity (CFDEM's implicit Ksl):
                    // u* (1 + dt K / (rho alpha_f)) = u^n + dt (e + S / (rho alpha_f))
                    let k = &self.drag_coefficient;
                    let k_face = match (ff.left, ff.right) {
                        (NO_CELL, NO_CELL) => 0.0,
                        (a, NO_CELL) | (NO_CELL, a) => k[a],
                        (a, b) => 0.5 * (k[a] + k[b]),
                    };
                    star.data[c] /= 1.0 + dt * k_face / (rho * alpha_now);
                }
            }
            self.star[d] = star;
        }
    }

    /// The implicit part of the viscous term (theta > 0): one Helmholtz solve per
    /// component on `star`; returns the summed CG iterations.
    pub(super) fn implicit_viscous(&mut self, dt: f64, theta: f64) -> Result<usize> {
        let nu = self.viscosity / self.density;
        let explicit_visc = theta == 0.0;
        // implicit viscous solve
        let mut viscous_iterations = 0;
        if !explicit_visc && nu > 0.0 {
            for d in 0..3 {
                viscous_iterations += self.helmholtz(d, theta * dt * nu)?;
            }
        }
        Ok(viscous_iterations)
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
}
