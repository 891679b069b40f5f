//! `proppant check`: the quantities a user wants to see before a run — particle
//! count, cells, Re_||, Re_p, St, and the time steps with the limit that set each.

use super::build::{build_dem, build_fluid};
use super::derived::{aperture, fluid_speed, terminal};
use super::schema::{Coupling, Scene, TimeStep};
use crate::correlations::{self, SettlingSphere};
use crate::Result;
use std::fmt::Write as _;

/// A derived quantity, or why it does not apply.
#[derive(Debug, Clone, PartialEq)]
pub enum Derived {
    Value(f64),
    NotApplicable(String),
}

impl Derived {
    pub fn value(&self) -> Option<f64> {
        match self {
            Derived::Value(v) => Some(*v),
            Derived::NotApplicable(_) => None,
        }
    }
    fn show(&self, unit: &str) -> String {
        match self {
            Derived::Value(v) => format!("{v:.4e}{unit}"),
            Derived::NotApplicable(why) => format!("n/a ({why})"),
        }
    }
}

/// A time step and the limit that set it.
#[derive(Debug, Clone, PartialEq)]
pub struct ChosenStep {
    /// The step [s] (infinite when nothing limits it).
    pub dt: f64,
    /// Which limit set it, in words.
    pub limited_by: String,
}

/// Everything `proppant check` prints.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckReport {
    pub particle_count: usize,
    /// Fluid cells (0 without `[fluid]`) and the grid dimensions.
    pub cells: usize,
    pub grid: Option<[usize; 3]>,
    /// Terminal settling of the largest particle in quiescent fluid (Dalla Valle
    /// drag, seed eqs 1.1-1.3) [m/s].
    pub settling_velocity: Derived,
    /// Particle Reynolds number at terminal settling, Re_p = rho_f d v_t / mu (eq 1.2).
    pub particle_reynolds: Derived,
    /// Stokes number St = (rho_s/rho_f) Re_p / 9 (eq 5.1).
    pub stokes: Derived,
    /// Parallel-plate Reynolds number Re_|| = 2 rho_f u a / mu (eq 2.7).
    pub channel_reynolds: Derived,
    /// Rayleigh time T_R (eq 3.6) of the smallest particle [s].
    pub rayleigh_time: Derived,
    /// Hertz contact time T_H (eq 3.5) at the characteristic impact speed [s].
    pub hertz_time: Derived,
    pub impact_speed: Derived,
    pub dem_step: Option<ChosenStep>,
    pub cfd_step: Option<ChosenStep>,
    /// Estimated steps to the end time.
    pub steps_to_end: Option<f64>,
}

/// The first automatic step of a fluid-only scene, as the run takes it: the built fluid's
/// `FluidSolver::adaptive_dt` (CFL eq 3.9 on its initial velocities, moving walls and
/// inflow, the body-force bound and the viscous limit), which changes as the flow develops.
fn fluid_auto_step(scene: &Scene, file: &str) -> Result<ChosenStep> {
    let dt = build_fluid(scene, file)?.map_or(f64::INFINITY, |f| f.adaptive_dt());
    Ok(if dt.is_finite() && dt > 0.0 {
        ChosenStep {
            dt,
            limited_by: format!(
                "auto; the fluid's first step (CFL {} on the initial flow, moving walls, inflow and body force; viscous limit), recomputed every step",
                scene.time.cfl
            ),
        }
    } else {
        ChosenStep {
            dt,
            limited_by: "auto; NO velocity scale (fluid at rest, no moving wall, inflow or body force): the run will refuse it; give time.cfd_dt in seconds".to_string(),
        }
    })
}

fn not_applicable(why: &str) -> Derived {
    Derived::NotApplicable(why.to_string())
}

/// Derive the check quantities of a validated scene read from `file`.
pub fn check(scene: &Scene, file: &str) -> Result<CheckReport> {
    super::build::check_available(scene, file)?;
    let scene_dir = std::path::Path::new(file)
        .parent()
        .unwrap_or(std::path::Path::new(""));
    let mut dem = build_dem(scene, file, scene_dir)?;
    if let Some(sys) = &mut dem {
        // the first neighbour build, as the run's first step does it: refuses what the run
        // would refuse there (e.g. a periodic axis shorter than 3 neighbour cells)
        sys.rebuild_neighbors()?;
    }
    let particle_count = dem.as_ref().map_or(0, |d| d.particles().len());
    let grid = match &scene.fluid {
        Some(fl) => Some(crate::fluid::Grid::covering(
            scene.domain.size,
            fl.cell_size,
            scene.domain.origin,
        )?),
        None => None,
    };
    let g_norm = scene.gravity.iter().map(|g| g * g).sum::<f64>().sqrt();

    // the largest particle settles fastest
    let largest = scene
        .particles
        .iter()
        .map(|p| {
            let d = p.diameter.or(p.diameter_range.map(|r| r[1])).unwrap_or(0.0);
            let rho = scene
                .materials
                .iter()
                .find(|m| m.name == p.material)
                .map_or(0.0, |m| m.density);
            (d, rho)
        })
        .fold((0.0, 0.0), |a: (f64, f64), b| if b.0 > a.0 { b } else { a });

    let (settling_velocity, particle_reynolds, stokes) = match (&scene.fluid, particle_count) {
        (None, _) => (
            not_applicable("no [fluid]"),
            not_applicable("no [fluid]"),
            not_applicable("no [fluid]"),
        ),
        (Some(_), 0) => (
            not_applicable("no particles"),
            not_applicable("no particles"),
            not_applicable("no particles"),
        ),
        (Some(fl), _) => {
            let sphere = SettlingSphere {
                particle_diameter: largest.0,
                particle_density: largest.1,
                fluid_density: fl.density,
                fluid_viscosity: fl.viscosity,
                gravity: g_norm,
            };
            match terminal(&sphere) {
                Ok(t) => {
                    let st = correlations::stokes_number(largest.1, fl.density, t.reynolds)?;
                    (
                        Derived::Value(t.velocity),
                        Derived::Value(t.reynolds),
                        Derived::Value(st),
                    )
                }
                Err(why) => (
                    not_applicable(&why),
                    not_applicable(&why),
                    not_applicable(&why),
                ),
            }
        }
    };

    let channel_reynolds = match (&scene.fluid, aperture(scene)) {
        (None, _) => not_applicable("no [fluid]"),
        (Some(_), None) => not_applicable("no aperture: no rough fracture or parallel plane walls"),
        (Some(fl), Some(a)) => Derived::Value(correlations::parallel_plate_reynolds(
            fl.density,
            fluid_speed(scene),
            a,
            fl.viscosity,
        )?),
    };

    let mut report = CheckReport {
        particle_count,
        cells: grid.map_or(0, |g| g.cells()),
        grid: grid.map(|g| [g.nx, g.ny, g.nz]),
        settling_velocity,
        particle_reynolds,
        stokes,
        channel_reynolds,
        rayleigh_time: not_applicable("no particles"),
        hertz_time: not_applicable("no particles"),
        impact_speed: not_applicable("no particles"),
        dem_step: None,
        cfd_step: None,
        steps_to_end: None,
    };

    if let Some(sys) = &dem {
        // the guard of crate::dem: Rayleigh (eq 3.6) and Hertz (eq 3.5) limits
        let limits = sys.time_step_limits();
        let rf = sys.params().rayleigh_fraction();
        let hf = sys.params().hertz_fraction();
        report.rayleigh_time = Derived::Value(limits.rayleigh);
        report.impact_speed = Derived::Value(limits.impact_speed);
        report.hertz_time = if limits.hertz.is_finite() {
            Derived::Value(limits.hertz)
        } else {
            not_applicable("nothing moves and gravity is off")
        };
        let (limit_dt, which) = if limits.damping < (rf * limits.rayleigh).min(hf * limits.hertz) {
            (
                limits.damping,
                format!(
                    "the contact damping of the grains' present contacts: {:.4e} s (sets the auto \
                     step; a fixed step above it is warned of, not refused)",
                    limits.damping
                ),
            )
        } else if rf * limits.rayleigh <= hf * limits.hertz {
            (
                rf * limits.rayleigh,
                format!("Rayleigh: {rf} x T_R = {rf} x {:.4e} s", limits.rayleigh),
            )
        } else {
            (
                hf * limits.hertz,
                format!(
                    "Hertz: {hf} x T_H = {hf} x {:.4e} s at impact speed {:.3e} m/s",
                    limits.hertz, limits.impact_speed
                ),
            )
        };
        report.dem_step = Some(match scene.time.dem_dt {
            TimeStep::Auto(_) => ChosenStep {
                dt: limit_dt,
                limited_by: format!("auto; limited by {which}"),
            },
            TimeStep::Fixed(dt) => ChosenStep {
                dt,
                limited_by: if dt <= limit_dt {
                    format!("fixed in the scene; within the limit {limit_dt:.4e} s set by {which}")
                } else if dt <= limits.max_dt {
                    format!("fixed in the scene; above the bound {limit_dt:.4e} s set by {which}, within the refused limit {:.4e} s: the run warns", limits.max_dt)
                } else {
                    format!("fixed in the scene; ABOVE the limit {limit_dt:.4e} s set by {which}: the run will refuse it")
                },
            },
        });
    }

    if let (Some(_), Some(g)) = (&scene.fluid, grid) {
        let mut u = fluid_speed(scene);
        if let Some(vt) = report.settling_velocity.value() {
            u = u.max(vt);
        }
        let cfl = scene.time.cfl;
        let velocity_dt = if u > 0.0 {
            cfl * g.h / u
        } else {
            f64::INFINITY
        };
        // the solver's bound for a body acceleration a, sqrt(CFL h / a) (stable_dt in
        // fluid/step/time_step.rs), at a = |g| (the coupling's sources add to it in a run)
        let acceleration_dt = if g_norm > 0.0 {
            (cfl * g.h / g_norm).sqrt()
        } else {
            f64::INFINITY
        };
        let cfl_dt = velocity_dt.min(acceleration_dt);
        let cfl_text = if acceleration_dt < velocity_dt {
            format!(
                "CFL (eq 3.9) acceleration bound: sqrt({cfl} x h / |g|) = sqrt({cfl} x {:e} m / \
                 {g_norm:.4} m/s^2)",
                g.h
            )
        } else if u > 0.0 {
            format!(
                "CFL (eq 3.9): {cfl} x h / u = {cfl} x {:e} m / {u:.3e} m/s",
                g.h
            )
        } else {
            "CFL: no velocity scale (fluid at rest, no settling)".to_string()
        };
        let interval = match scene.coupling {
            Coupling::Unresolved { interval, .. } | Coupling::Resolved { interval, .. } => {
                Some(interval)
            }
            Coupling::None => None,
        };
        report.cfd_step = Some(match (interval, &report.dem_step, scene.time.cfd_dt) {
            (Some(n), Some(dem_step), _) => {
                let dt = n as f64 * dem_step.dt;
                ChosenStep {
                    dt,
                    limited_by: if dt <= cfl_dt {
                        format!("coupling interval x DEM dt = {n} x DEM dt; within the {cfl_text} = {cfl_dt:.4e} s")
                    } else {
                        format!("coupling interval x DEM dt = {n} x DEM dt; ABOVE the {cfl_text} = {cfl_dt:.4e} s")
                    },
                }
            }
            (_, _, TimeStep::Fixed(dt)) => ChosenStep {
                dt,
                limited_by: if dt <= cfl_dt {
                    format!("fixed in the scene; within the {cfl_text} = {cfl_dt:.4e} s")
                } else {
                    format!("fixed in the scene; ABOVE the {cfl_text} = {cfl_dt:.4e} s")
                },
            },
            (None, _, TimeStep::Auto(_)) => fluid_auto_step(scene, file)?,
            _ => ChosenStep {
                dt: cfl_dt,
                limited_by: format!("auto; limited by {cfl_text}"),
            },
        });
    }

    let smallest = report
        .dem_step
        .as_ref()
        .or(report.cfd_step.as_ref())
        .map(|s| s.dt);
    report.steps_to_end = smallest
        .filter(|dt| dt.is_finite() && *dt > 0.0)
        .map(|dt| (scene.time.end / dt).ceil());
    Ok(report)
}

impl CheckReport {
    /// The text `proppant check` prints.
    pub fn to_text(&self, scene: &Scene, file: &str) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "scene          {file} ({})", scene.name);
        let _ = writeln!(s, "particles      {}", self.particle_count);
        match self.grid {
            Some([nx, ny, nz]) => {
                let _ = writeln!(s, "cells          {} ({nx} x {ny} x {nz})", self.cells);
            }
            None => {
                let _ = writeln!(s, "cells          0 (no [fluid]: no grid)");
            }
        }
        let _ = writeln!(
            s,
            "v_t            {}  (terminal settling, Dalla Valle drag, eqs 1.1-1.3)",
            self.settling_velocity.show(" m/s")
        );
        let _ = writeln!(
            s,
            "Re_p           {}  (rho_f d v_t / mu, eq 1.2)",
            self.particle_reynolds.show("")
        );
        let _ = writeln!(
            s,
            "St             {}  ((rho_s/rho_f) Re_p / 9, eq 5.1)",
            self.stokes.show("")
        );
        let _ = writeln!(
            s,
            "Re_||          {}  (2 rho_f u a / mu, eq 2.7)",
            self.channel_reynolds.show("")
        );
        let _ = writeln!(
            s,
            "T_Rayleigh     {}  (eq 3.6)",
            self.rayleigh_time.show(" s")
        );
        let _ = writeln!(
            s,
            "T_Hertz        {}  (eq 3.5, at impact speed {})",
            self.hertz_time.show(" s"),
            self.impact_speed.show(" m/s")
        );
        match &self.dem_step {
            Some(st) => {
                let _ = writeln!(s, "DEM dt         {:.4e} s  ({})", st.dt, st.limited_by);
            }
            None => {
                let _ = writeln!(s, "DEM dt         n/a (no particles)");
            }
        }
        match &self.cfd_step {
            Some(st) => {
                let _ = writeln!(s, "CFD dt         {:.4e} s  ({})", st.dt, st.limited_by);
            }
            None => {
                let _ = writeln!(s, "CFD dt         n/a (no [fluid])");
            }
        }
        if let Some(n) = self.steps_to_end {
            let _ = writeln!(s, "steps to end   {n:.0} (end = {} s)", scene.time.end);
        }
        s
    }
}
