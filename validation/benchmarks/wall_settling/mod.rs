//! `wall-settling` (seed section 4.3.3, Fig 4.10, Tables 4.5-4.6): a 0.5 mm sphere midway
//! between two parallel no-slip walls (gap a along y).
//!
//! - `stokes d/a=<v>[ linear]`: the Stokes limit, a prescribed velocity at a frozen position
//!   run to steady in a periodic (x, z) box with zero net flux whose aspect cancels the 2-D
//!   dipole images ([`IMAGE_FREE_ASPECT`], half gap meshed); v_w/v_t = 3 pi mu d U / F
//!   against Faxen's mid-plane series at the realised d/a ([`stokes_ratio`]), gated at 3 %
//!   for d/a <= 0.4;
//! - `re7 d/a=<v>` (full tier): the seed's free settling in the seed's closed box, against
//!   Novotny's f_w for context.
//!
//! Set-up, references, bars, cost and the box and forcing studies:
//! `validation/benchmarks/wall_settling/README.md`.

use crate::{
    Benchmark, Figure, Measurement, Progress, Reference, Resolution, Row, RunOutput, Series,
    SeriesStyle, Tier,
};
use proppant::correlations::{
    faxen_midplane_factor, novotny_wall_factor, terminal_velocity, SettlingSphere, SingleSphereDrag,
};
use proppant::coupling::resolved::{
    run_to_steady, step_free_spheres, ForcingScheme, FreeSphere, FreeSphereBuffers, IbCoupling,
    ParticleView, SteadyOptions,
};
use proppant::fluid::{Boundaries, FaceBc, FluidSolver, Grid, MeanVelocityForcing, ViscousScheme};
use proppant::Result;
use std::f64::consts::PI;

const DIAMETER: f64 = 5.0e-4;
const TOLERANCE_PCT: f64 = 3.0;
/// Lx / a of the Stokes box (Lz = IMAGE_FREE_ASPECT Lx = 1.1a), both tiers: within 0.1 % of
/// Lx = 4.2-4.9a at 8 and 9.6 cells per diameter (box study in the README).
pub const LATERAL_OVER_GAP: f64 = 2.1;
/// run_to_steady tolerance of the Stokes runs (measured: 1e-4 against 2e-5 changes
/// v_w/v_t by 0.03 % at d/a = 0.4, 8 cells per diameter, 0.05 % with the centre off-node).
pub const STEADY_TOLERANCE: f64 = 1e-4;
const QUICK_NOTE: &str = "Quick tier: Stokes limit, default quadratic and optional linear forcing, at d/a = 0.4 (gated) and 0.5 (reported: Faxen's \
     series is ~3 % off the exact value there; the gap rounds up to 9 and 10 half-gap cells at 8.8 \
     and 9.6 cells per diameter, so d/a = 0.489 and 0.48 there, compared at the realised value), \
     at 8, 8.8 and 9.6 cells per diameter (half gap 10, 11, 12 cells at d/a = 0.4: exactly 0.4), \
     box Lx = 2.1a, Lz = 1.1a (within 0.1 % of Lx = 4.2-4.9a; see validation/benchmarks/wall_settling/README.md \
     for the box study), half gap meshed. \
     Mesh-independence proxy (not gated; the seed's x/d = 0.1 vs 0.05 is in the full tier): compare \
     the x/d = 0.125 and 0.1042 rows. Full tier: d/a = 0.3-0.9 at x/d = 0.125, 0.1, 0.05 in \
     the same box, and the Re_p ~ 7 free-settling rows.";

pub struct WallSettling;

/// The slit box: gap `gap` along y (no-slip walls), `lx` along x, `lz` along z (slip or
/// periodic). With `half`, only the lower half of the gap, `gap / 2` high, is meshed and its
/// top face is a slip plane (the mid-plane symmetry of a sphere centred on it).
fn slit_fluid(
    cells: f64,
    gap: f64,
    lx: f64,
    lz: f64,
    viscosity: f64,
    periodic: bool,
    half: bool,
) -> Result<FluidSolver> {
    let h = DIAMETER / cells;
    let n = |l: f64| ((l / h).round() as usize).max(1);
    // The gap is rounded up to whole cells (to an even number with `half`), so the realised
    // d/a never exceeds the nominal one.
    let up = |l: f64| ((l / h - 1e-9).ceil() as usize).max(1);
    let ny = if half { up(0.5 * gap) } else { up(gap) };
    let grid = Grid::new(n(lx), ny, n(lz), h, [0.0; 3])?;
    let side = if periodic {
        FaceBc::Periodic
    } else {
        FaceBc::Slip
    };
    let mut faces: [FaceBc; 6] = std::array::from_fn(|_| side.clone());
    faces[2] = FaceBc::NO_SLIP;
    faces[3] = if half { FaceBc::Slip } else { FaceBc::NO_SLIP };
    let mut fluid = FluidSolver::new(grid, Boundaries { faces }, 1000.0, viscosity)?;
    fluid.numerics.viscous_scheme = ViscousScheme::Explicit;
    fluid.numerics.check_direct_solve = false;
    Ok(fluid)
}

/// Lz / Lx of the periodic (x, z) box for which the leading image error cancels (see
/// [`stokes_ratio`]): the root of sum_{n >= 1} csch^2(pi n rho) = 1/6.
pub const IMAGE_FREE_ASPECT: f64 = 0.523_521_7;

/// The image flow of the 2-D pressure dipoles at the sphere in a periodic Lx x (rho Lx) box,
/// relative to the square box: the zz lattice sum of (2 z^2 / r^2 - 1) / (2 pi r^2), rows
/// along x summed first (the order zero net flux fixes), is
/// (pi / Lx^2) (sum_{n >= 1} csch^2(pi n rho) - 1/6), and -1 / (2 Lx^2) for rho = 1
/// (sum_{n >= 1} csch^2(pi n) = 1/6 - 1/(2 pi)). Returns that sum over the square box's.
pub fn dipole_image_sum(aspect: f64) -> f64 {
    let rows: f64 = (1..=40)
        .map(|n| 1.0 / (PI * n as f64 * aspect).sinh().powi(2))
        .sum();
    PI * (rows - 1.0 / 6.0) / -0.5
}

/// One Stokes-limit run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StokesSetup {
    /// Nominal d/a (the gap is rounded up to whole cells: the realised d/a is not larger).
    pub d_over_a: f64,
    /// Cells per diameter.
    pub cells: f64,
    /// Periodic box side along x (across the motion) over the realised gap, Lx/a.
    pub lateral_over_gap: f64,
    /// Lz / Lx (z: the motion); [`IMAGE_FREE_ASPECT`] cancels the leading image error. The
    /// even cell counts are chosen (nx from Lx/a up to 20 % more) to come closest to it.
    pub aspect: f64,
    /// Mesh only the half gap below the mid-plane (slip plane there; the force is doubled).
    pub half: bool,
    /// Shift of the sphere centre from a grid node along x and z, in cells (0 in the benchmark).
    pub node_offset: [f64; 2],
    /// run_to_steady tolerance: largest force change over one 50-step window, relative.
    pub tolerance: f64,
    pub max_steps: usize,
    /// The IB forcing (the benchmark: both, the default [`ForcingScheme::QuadraticInterpolated`]
    /// and [`ForcingScheme::Interpolated`]).
    pub forcing: ForcingScheme,
}

/// What one Stokes-limit run measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StokesRun {
    /// Realised d/a, Lx/a and Lz/Lx (whole cells).
    pub d_over_a: f64,
    pub lx_over_gap: f64,
    pub aspect: f64,
    /// 3 pi mu d U / F with F the whole force the fluid exerts on the sphere in the box.
    pub raw: f64,
    /// v_w/v_t = 3 pi mu d U / (F - rho G V_p): without the mean pressure gradient that the
    /// zero-flux forcing needs in a periodic box (G = its acceleration; an unbounded slit
    /// has none). This is the benchmark's value.
    pub ratio: f64,
    /// rho G V_p / F.
    pub pressure_gradient_share: f64,
    pub steps: usize,
    pub converged: bool,
    pub last_change: f64,
    pub cells_total: usize,
}

/// Stokes-limit v_w / v_t of a sphere translating along z midway between the walls.
///
/// Box: periodic Lx x Lz in (x, z) with zero net flux along z (sphere and fluid together, as
/// through any plane of an unbounded slit far from the sphere). Periodic-image error: far
/// from the sphere the slit flow is Hele-Shaw flow whose only long-range part is a 2-D
/// pressure dipole ~ 1/r^2 (Liron & Mochon 1976; every other term decays like
/// exp(-pi r / a)). Its lattice sum at the sphere is [`dipole_image_sum`] x (-1 / 2 Lx^2):
/// in a square box it is a back-flow that lowers v_w/v_t by ~ (a/L)^2, and it vanishes for
/// Lz / Lx = [`IMAGE_FREE_ASPECT`]. The other periodic term, the mean pressure gradient on
/// the sphere's volume, is removed exactly (`ratio`).
pub fn stokes_ratio(setup: StokesSetup) -> Result<StokesRun> {
    let viscosity = 1.0;
    let h = DIAMETER / setup.cells;
    let gap = DIAMETER / setup.d_over_a;
    // The realised gap (as slit_fluid rounds it), which the lateral box is scaled to.
    let gap_cells = if setup.half {
        2.0 * (0.5 * gap / h - 1e-9).ceil()
    } else {
        (gap / h - 1e-9).ceil()
    };
    // Even cell counts along x and z: the sphere centre sits on a grid node in every box
    // (the IB drag depends on where the centre sits within a cell by ~ +-1-2 % at 8 cells
    // per diameter, which would otherwise mix into the box study).
    let nx_min = 2 * (0.5 * setup.lateral_over_gap * gap_cells).round().max(1.0) as usize;
    let aspect_error = |(x, z): (usize, usize)| (z as f64 / x as f64 - setup.aspect).abs();
    let (nx, nz) = (nx_min..=nx_min + nx_min / 5)
        .step_by(2)
        .map(|nx| {
            let nz = 2 * (0.5 * setup.aspect * nx as f64).round().max(1.0) as usize;
            (nx, nz)
        })
        .min_by(|a, b| aspect_error(*a).total_cmp(&aspect_error(*b)))
        .unwrap_or((nx_min, nx_min));
    let mut fluid = slit_fluid(
        setup.cells,
        gap,
        nx as f64 * h,
        nz as f64 * h,
        viscosity,
        true,
        setup.half,
    )?;
    let e = fluid.grid.extent();
    let gap_realised = if setup.half { 2.0 * e[1] } else { e[1] };
    let speed = 1.0e-3;
    let mut ib = IbCoupling::new(&fluid);
    ib.forcing = setup.forcing;
    let centre_y = if setup.half { e[1] } else { 0.5 * e[1] };
    let position = [[
        0.5 * e[0] + setup.node_offset[0] * h,
        centre_y,
        0.5 * e[2] + setup.node_offset[1] * h,
    ]];
    let velocity = [[0.0, 0.0, -speed]];
    let zero = [[0.0; 3]];
    let radius = [0.5 * DIAMETER];
    let particles = ParticleView {
        position: &position,
        velocity: &velocity,
        angular_velocity: &zero,
        radius: &radius,
    };
    // Zero net flux along z (sphere and fluid together).
    fluid.set_mean_velocity_forcing(Some(MeanVelocityForcing {
        axis: 2,
        target: 0.0,
    }))?;
    fluid.set_velocity(|_, _| 0.0);
    let dt = 0.95 * fluid.stable_dt(0.5);
    let result = run_to_steady(
        &mut fluid,
        &mut ib,
        particles,
        SteadyOptions {
            dt,
            window: 50,
            tolerance: setup.tolerance,
            min_steps: 200,
            max_steps: setup.max_steps,
        },
        &mut |_| {},
    )?;
    // The sphere moves along -z: the drag on it points along +z; the half mesh holds half
    // of the sphere (mirror symmetry about the mid-plane).
    let share = if setup.half { 2.0 } else { 1.0 };
    let force = share * result.diagnostics[0].force[2];
    // The mean pressure gradient -rho G on the sphere's volume (the form of eq 3.34).
    let volume = PI / 6.0 * DIAMETER.powi(3);
    let gradient_force = fluid.density() * fluid.forcing_acceleration() * volume;
    // Stokes drag 3 pi mu d U over the measured drag.
    let stokes = 3.0 * PI * viscosity * DIAMETER * speed;
    Ok(StokesRun {
        d_over_a: DIAMETER / gap_realised,
        lx_over_gap: e[0] / gap_realised,
        aspect: e[2] / e[0],
        raw: stokes / force,
        ratio: stokes / (force - gradient_force),
        pressure_gradient_share: gradient_force / force,
        steps: result.steps,
        converged: result.converged,
        last_change: result.last_change,
        cells_total: fluid.grid.nx * fluid.grid.ny * fluid.grid.nz,
    })
}

/// Free settling from rest at the seed's Table 4.5 properties; returns (v_w, Re_p, steps).
pub fn re7_velocity(d_over_a: f64, cells: f64, settle_time: f64) -> Result<(f64, f64, usize)> {
    let viscosity = 0.003;
    let gap = DIAMETER / d_over_a;
    // The seed's closed box (Table 4.6: slip on the x and z faces).
    let mut fluid = slit_fluid(cells, gap, 5.0e-3, 6.0e-3, viscosity, false, false)?;
    let e = fluid.grid.extent();
    let mut ib = IbCoupling::new(&fluid);
    ib.gravity = [0.0, 0.0, -9.81];
    let mut spheres = [FreeSphere {
        position: [0.5 * e[0], 0.5 * e[1], e[2] - DIAMETER * 1.5],
        velocity: [0.0; 3],
        angular_velocity: [0.0; 3],
        radius: 0.5 * DIAMETER,
        density: 2600.0,
    }];
    let mut buffers = FreeSphereBuffers::default();
    let mut time = 0.0;
    let mut steps = 0;
    while time < settle_time {
        let u = spheres[0].velocity[2].abs().max(1e-3);
        let dt = (0.3 * fluid.grid.h / u).min(0.95 * fluid.stable_dt(0.5));
        step_free_spheres(&mut fluid, &mut ib, &mut spheres, &mut buffers, dt)?;
        time += dt;
        steps += 1;
        if spheres[0].position[2] < 2.0 * DIAMETER {
            break;
        }
    }
    let v = -spheres[0].velocity[2];
    Ok((v, 1000.0 * v * DIAMETER / viscosity, steps))
}

impl Benchmark for WallSettling {
    fn name(&self) -> &'static str {
        "wall-settling"
    }
    fn seed_section(&self) -> &'static str {
        "4.3.3, Fig 4.10, Tables 4.5-4.6"
    }
    fn description(&self) -> &'static str {
        "A 0.5 mm sphere midway between two no-slip walls (gap a). Stokes limit: prescribed \
         velocity at a frozen position, run to steady in a periodic (x, z) box with zero net \
         flux whose aspect Lz/Lx = 0.5235 cancels the 2-D dipole images (half gap meshed), \
         v_w/v_t = 3 pi mu d U / F against Faxen's mid-plane series (gated at 3 % for d/a <= \
         0.4). Full tier: also free settling at the seed's properties (Re_p ~ 7) in the seed's \
         closed box against Novotny's f_w for context."
    }
    fn references(&self) -> Vec<Reference> {
        vec![
            Reference::new(
                "Faxen (1923) mid-plane series",
                "reference-data/faxen_midplane_series_computed.csv (computed; valid for d/a <= ~0.5)",
            ),
            Reference::new(
                "Liron & Mochon (1976): far field in a slit is a 2-D pressure dipole",
                "sets the periodic box aspect Lz/Lx = 0.5235 (dipole lattice sum zero)",
            ),
            Reference::new(
                "Novotny (1977) wall factor f_w, seed eqs 2.5-2.6 (context only)",
                "proppant::correlations::novotny_wall_factor; Tachibana & Kitasho (1976) not available",
            ),
        ]
    }
    fn resolutions(&self, tier: Tier) -> Vec<Resolution> {
        // Quick: d/a = 0.4 with the half gap a whole number of cells (10, 11, 12), so every
        // resolution has exactly d/a = 0.4. Full: the seed's x/d = 0.1 and 0.05 plus 0.125.
        let cells: &[f64] = match tier {
            Tier::Quick => &[8.0, 8.8, 9.6],
            Tier::Full => &[8.0, 10.0, 20.0],
        };
        cells
            .iter()
            .map(|&n| Resolution::new(format!("x/d={}", trim(1.0 / n)), 1.0 / n))
            .collect()
    }
    fn run(&self, tier: Tier, res: &Resolution, progress: &dyn Progress) -> Result<RunOutput> {
        let cells = 1.0 / res.size;
        let mut out = RunOutput::default();
        // d/a = 0.1 and 0.2 are left out of the full tier: a Stokes steady state costs
        // ~ 5 (a/h)^5 cell steps (box 2.1a x 1.1a x a/2, ~4 (a/h)^2 steps), 5e10 at d/a = 0.2
        // and 20 cells per diameter (d/a = 0.3: 6e9).
        let ratios: &[f64] = match tier {
            Tier::Quick => &[0.4, 0.5],
            Tier::Full => &[0.3, 0.4, 0.5, 0.7, 0.9],
        };
        for (k, (forcing, suffix, r)) in super::ib_forcing_cases(ratios).enumerate() {
            let case = format!("stokes d/a={r}{suffix}");
            progress.update(&case, k as f64 / (2 * ratios.len()) as f64);
            let start = std::time::Instant::now();
            let run = stokes_ratio(StokesSetup {
                d_over_a: r,
                cells,
                lateral_over_gap: LATERAL_OVER_GAP,
                aspect: IMAGE_FREE_ASPECT,
                half: true,
                node_offset: [0.0; 2],
                tolerance: STEADY_TOLERANCE,
                max_steps: 400_000,
                forcing,
            })?;
            // Against Faxen's series at the realised d/a (the gap is whole cells).
            let reference = faxen_midplane_factor(run.d_over_a.min(0.5))?;
            let tolerance = if run.d_over_a <= 0.4 + 1e-12 {
                TOLERANCE_PCT
            } else {
                f64::INFINITY
            };
            out.measurements.push(
                Measurement::relative(&case, "vw/vt", run.ratio, reference, tolerance)
                    .with_wall_s(start.elapsed().as_secs_f64()),
            );
            out.notes.push(format!(
                "{case} {}: v_w/v_t = {:.4} vs Faxen {reference:.4} at the realised d/a = {:.4}{}; \
                 box Lx = {:.2} a, Lz/Lx = {:.4} (image sum {:+.3} of a square box's), half gap \
                 {} cells, {} cells in all; raw 3 pi mu d U / F = {:.4} (mean pressure \
                 gradient {:.2} % of F, removed); {} steps ({}, last change {:.1e})",
                res.label,
                run.ratio,
                run.d_over_a,
                if run.d_over_a > 0.5 {
                    " (series evaluated at 0.5: outside its range)"
                } else {
                    ""
                },
                run.lx_over_gap,
                run.aspect,
                dipole_image_sum(run.aspect),
                (0.5 / run.d_over_a * cells).round(),
                run.cells_total,
                run.raw,
                100.0 * run.pressure_gradient_share,
                run.steps,
                if run.converged {
                    "steady"
                } else {
                    "NOT converged: step cap"
                },
                run.last_change,
            ));
        }
        if tier == Tier::Full {
            let sphere = SettlingSphere::new(DIAMETER, 2600.0, 1000.0, 0.003);
            let v_t = terminal_velocity(&sphere, SingleSphereDrag::CliftGraceWeber)?;
            for r in [0.1, 0.3, 0.5, 0.7, 0.9] {
                let case = format!("re7 d/a={r}");
                progress.update(&case, 0.5);
                let start = std::time::Instant::now();
                let (v, re, steps) = re7_velocity(r, cells, 0.15)?;
                let f_w = novotny_wall_factor(r, re)?;
                out.measurements.push(
                    Measurement::reported(&case, "vw/vt", v / v_t, f_w)
                        .with_wall_s(start.elapsed().as_secs_f64()),
                );
                out.notes.push(format!(
                    "{case} {}: v_w = {v:.5} m/s (Re_p = {re:.2}), v_t(CGW) = {v_t:.5}, Novotny f_w = \
                     {f_w:.4}, {steps} steps",
                    res.label
                ));
            }
        } else {
            out.notes.push(QUICK_NOTE.to_string());
        }
        Ok(out)
    }
    fn summary_figures(&self, rows: &[Row]) -> Vec<Figure> {
        let mut fig = Figure::new(
            "wall-settling",
            "Wall-attenuated settling: v_w/v_t against d/a",
            "d/a",
            "v_w / v_t",
        );
        let faxen: Vec<(f64, f64)> = (1..=10)
            .filter_map(|i| {
                let r = 0.05 * i as f64;
                Some((r, faxen_midplane_factor(r).ok()?))
            })
            .collect();
        fig.series.push(Series::new(
            "Faxen mid-plane series",
            faxen,
            SeriesStyle::Dashed,
        ));
        let mut labels: Vec<&str> = rows.iter().map(|r| r.resolution.as_str()).collect();
        labels.sort();
        labels.dedup();
        // Case `<kind> d/a=<v>[ linear]`: one series per kind, forcing and resolution.
        let d_over_a = |case: &str| -> Option<f64> {
            case.split("d/a=")
                .nth(1)?
                .split_whitespace()
                .next()?
                .parse()
                .ok()
        };
        for label in labels {
            for (kind, forcing) in [("stokes", ""), ("stokes", " linear"), ("re7", "")] {
                let mut pts: Vec<(f64, f64)> = rows
                    .iter()
                    .filter(|r| {
                        r.resolution == label
                            && r.case.starts_with(kind)
                            && r.case.ends_with(" linear") != forcing.is_empty()
                    })
                    .filter_map(|r| Some((d_over_a(&r.case)?, r.value)))
                    .collect();
                pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                if !pts.is_empty() {
                    fig.series.push(Series::new(
                        format!("IB {kind}{forcing} {label}"),
                        pts,
                        SeriesStyle::LineMarkers,
                    ));
                }
            }
        }
        vec![fig]
    }
}

fn trim(x: f64) -> String {
    let s = format!("{x:.4}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}
