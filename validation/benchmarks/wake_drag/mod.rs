//! `wake-drag` (seed section 4.3.4, Figs 4.11-4.12, Table 4.7): two fixed 0.4 mm spheres
//! in line in a uniform stream at Re_p = 54 (mu = 0.003, rho = 1000), slip-walled square
//! cross-section, uniform inlet, lead sphere upstream, trailing sphere at centre distance L.
//! Output: trailing-sphere drag over the isolated-sphere drag from the same solver, domain
//! and resolution (`L/d=<v>`, metric `drag-ratio`), against the independent finite-element
//! solution at Re = 54 (`reference-data/tandem_spheres_drag_ratio_Re54_computed.csv`, a
//! COMPUTED reference); beside it the absolute drag coefficients of the isolated, leading and
//! trailing spheres against the FEM (`cd-isolated`, `cd-lead`, `cd-trail`), and the seed's
//! normalisation by the Dalla Valle drag (eqs 1.2-1.4), metric `drag-ratio-dallavalle`; and
//! the box study of the isolated sphere (`box W=<w>d isolated`, a diagnostic). Each run is
//! the scene `isolated.toml` or `tandem.toml` varied by [`drags_in`] and stepped through the
//! scene driver ([`crate::setups::resolved_scene`]). Set-up, references, bars, cost and the
//! measurements:
//! `validation/benchmarks/wake_drag/README.md`.

use crate::setups::resolved_scene::{self, Lateral, SteadyStop};
use crate::{
    Benchmark, Figure, Measurement, Progress, Reference, Resolution, Row, RunOutput, Series,
    SeriesStyle, Tier,
};
use proppant::correlations::SingleSphereDrag;
use proppant::Result;
use std::f64::consts::PI;

const CSV: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../reference-data/tandem_spheres_drag_ratio_Re54_computed.csv"
));
const DIAMETER: f64 = 4.0e-4;
const REYNOLDS: f64 = 54.0;
const VISCOSITY: f64 = 0.003;
const DENSITY: f64 = 1000.0;
/// Bars of issue 7 at x/d = 0.125 (per cent): every row below 8, the mean below 5.
const MAX_TOLERANCE_PCT: f64 = 8.0;

pub struct WakeDrag;

/// (L/d, ratio_trail) of the FEM table.
pub fn references() -> Vec<(f64, f64)> {
    CSV.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("Re") && !l.trim().is_empty())
        .filter_map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            Some((f[1].parse().ok()?, f[6].parse().ok()?))
        })
        .collect()
}

/// The FEM table's absolute drag coefficients per spacing: (L/d, Cd_lead, Cd_trail,
/// Cd_isolated), `reference-data/tandem_spheres_drag_ratio_Re54_computed.csv`.
pub fn absolute_references() -> Vec<(f64, f64, f64, f64)> {
    CSV.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("Re") && !l.trim().is_empty())
        .filter_map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            Some((
                f[1].parse().ok()?,
                f[2].parse().ok()?,
                f[3].parse().ok()?,
                f[4].parse().ok()?,
            ))
        })
        .collect()
}

/// The spacings L/d of the quick tier (two of the table's, issue 17).
const QUICK_SPACINGS: [f64; 2] = [2.0, 3.0];
/// The spacings L/d of the full tier (issue 17: the table's 1.5, 2, 3, 5).
const FULL_SPACINGS: [f64; 4] = [1.5, 2.0, 3.0, 5.0];
/// Box-study widths (in d) beside the tier's own box, at the quick box's lengths and 8
/// cells/d (issue 17: 3, 4, 5, 8, 12.5 d; the wide ones in the full tier only).
const QUICK_BOX_STUDY: [f64; 2] = [3.0, 4.0];
const FULL_BOX_STUDY: [f64; 5] = [3.0, 4.0, 5.0, 8.0, 12.5];

/// Bar on the isolated sphere's absolute Cd against the unbounded FEM value [%] (issue 17).
const ISOLATED_CD_TOLERANCE_PCT: f64 = 3.0;
/// Bar on the leading and trailing spheres' absolute Cd against the FEM table [%] (issue 17).
const PAIR_CD_TOLERANCE_PCT: f64 = 5.0;

/// The benchmark's folder: its scene files `isolated.toml` and `tandem.toml`.
const FOLDER: &str = "wake_drag";

/// A box (lengths in diameters): the cross-section side, inlet to the lead sphere's
/// centre, last sphere's centre to the outlet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WakeBox {
    pub width: f64,
    pub upstream: f64,
    pub downstream: f64,
}

/// The quick box (the scene files'): 5 d wide (blockage 3.1 %), 3 d up- and downstream.
/// Measured at 8 cells/d, L/d = 2: the trailing ratio is 0.558 / 0.521 / 0.493 at
/// 3 d / 4 d / 5 d (FEM 0.480, unbounded): the slip walls confine the wake, so a narrower
/// quick box tests the walls, not the wake. The box study is in the README.
pub const QUICK_BOX: WakeBox = WakeBox {
    width: 5.0,
    upstream: 3.0,
    downstream: 3.0,
};

/// The seed's box (section 4.3.4): 12.5 d (5 mm) wide, 5 d upstream, 10 d downstream.
pub const SEED_BOX: WakeBox = WakeBox {
    width: 12.5,
    upstream: 5.0,
    downstream: 10.0,
};

/// Box of a tier.
fn geometry(tier: Tier) -> WakeBox {
    match tier {
        Tier::Quick => QUICK_BOX,
        Tier::Full => SEED_BOX,
    }
}

/// Steady drag [N] on each sphere at the given centre offsets along x (from the first),
/// in the slip-walled box computed with periodic sides: with both spheres on the box axis
/// the mid-planes between periodic images are mirror planes, so the flow is the slip-walled
/// one (test `tandem_periodic_sides_match_slip_walls`), and the pressure solve is the FFT
/// line solver instead of multigrid.
pub fn drags(tier: Tier, cells: f64, spacing: Option<f64>, flow_throughs: f64) -> Result<Vec<f64>> {
    drags_with(
        tier,
        cells,
        spacing,
        flow_throughs,
        Lateral::Periodic,
        usize::MAX,
    )
}

/// As [`drags`] with the lateral faces given and at most `max_steps` steps.
pub fn drags_with(
    tier: Tier,
    cells: f64,
    spacing: Option<f64>,
    flow_throughs: f64,
    lateral: Lateral,
    max_steps: usize,
) -> Result<Vec<f64>> {
    drags_in(
        geometry(tier),
        cells,
        spacing,
        flow_throughs,
        lateral,
        max_steps,
    )
}

/// As [`drags_with`] in the box given: the scene `isolated.toml` (no spacing) or
/// `tandem.toml` varied to the box, cells per diameter and spacing, built and stepped
/// through the scene driver to a steady state.
pub fn drags_in(
    wake_box: WakeBox,
    cells: f64,
    spacing: Option<f64>,
    flow_throughs: f64,
    lateral: Lateral,
    max_steps: usize,
) -> Result<Vec<f64>> {
    let file = if spacing.is_some() {
        "tandem.toml"
    } else {
        "isolated.toml"
    };
    let (mut scene, path) = resolved_scene::load(FOLDER, file)?;
    let h = DIAMETER / cells;
    let speed = REYNOLDS * VISCOSITY / (DENSITY * DIAMETER);
    let length = (wake_box.upstream + spacing.unwrap_or(0.0) + wake_box.downstream) * DIAMETER;
    let n = |l: f64| ((l / h).round() as usize).max(1);
    let cells_across = n(wake_box.width * DIAMETER);
    let e = [
        n(length) as f64 * h,
        cells_across as f64 * h,
        cells_across as f64 * h,
    ];
    scene.domain.size = e;
    if let Some(f) = scene.fluid.as_mut() {
        f.density = DENSITY;
        f.viscosity = VISCOSITY;
    }
    resolved_scene::uniform_stream(&mut scene, h, speed, lateral);
    let mut position = vec![[wake_box.upstream * DIAMETER, 0.5 * e[1], 0.5 * e[2]]];
    if let Some(s) = spacing {
        position.push([(wake_box.upstream + s) * DIAMETER, 0.5 * e[1], 0.5 * e[2]]);
    }
    scene.particles[0].diameter = Some(DIAMETER);
    scene.particles[0].positions = position;
    // Half the initial CFL bound (the flow speeds up around the spheres) or of the
    // explicit viscous bound h^2 / (16 nu), whichever is smaller.
    let nu = VISCOSITY / DENSITY;
    let dt = 0.45 * (0.5 * h / speed).min(proppant::fluid::EXPLICIT_VISCOUS_LIMIT * h * h / nu);
    let max_steps = ((flow_throughs * e[0] / speed / dt).ceil() as usize).min(max_steps);
    resolved_scene::set_cfd_step(&mut scene, dt)?;
    scene.time.end = max_steps as f64 * dt;
    let mut sim = resolved_scene::build_varied(&scene, &path)?;
    let result = resolved_scene::run_to_steady(
        &mut sim,
        SteadyStop {
            window: 25,
            tolerance: 1e-4,
            min_steps: max_steps / 2,
            max_steps,
        },
    )?;
    Ok(result.forces.iter().map(|f| f[0]).collect())
}

impl Benchmark for WakeDrag {
    fn name(&self) -> &'static str {
        "wake-drag"
    }
    fn seed_section(&self) -> &'static str {
        "4.3.4, Figs 4.11-4.12, Table 4.7"
    }
    fn description(&self) -> &'static str {
        "Two fixed 0.4 mm spheres in line in a uniform stream at Re_p = 54: trailing-sphere drag \
         over the isolated-sphere drag of the same solver and box, against an independent \
         axisymmetric FEM solution (computed reference; the seed's Zhu, Liang & Fan 1994 data \
         were not found as numbers), and the absolute drag coefficients beside the ratio. \
         Bars at every resolution: the ratio within 8 % (issue 7), the isolated Cd within 3 % of \
         the unbounded FEM, the leading and trailing Cd within 5 % (issue 17)."
    }
    fn references(&self) -> Vec<Reference> {
        vec![Reference::new(
            "tandem fixed spheres, Re = 54, independent steady axisymmetric FEM (computed)",
            "reference-data/tandem_spheres_drag_ratio_Re54_computed.csv; Zhu, Liang & Fan (1994) \
             IJMF 20:117 not available as numbers",
        )]
    }
    fn resolutions(&self, tier: Tier) -> Vec<Resolution> {
        let cells: &[f64] = match tier {
            // The seed's box is 1.2-1.6 million cells at 8 cells per diameter (4-7 min a run
            // on 2 cores), ~2.4 x that at 10 and ~40 x at 16: the full tier runs 8 only
            // (README, Cost); quick gates 8 and 10 in its own box.
            Tier::Quick => &[8.0, 10.0],
            Tier::Full => &[8.0],
        };
        cells
            .iter()
            .map(|&n| Resolution::new(format!("x/d={}", 1.0 / n), 1.0 / n))
            .collect()
    }
    fn run(&self, tier: Tier, res: &Resolution, progress: &dyn Progress) -> Result<RunOutput> {
        let cells = 1.0 / res.size;
        let mut out = RunOutput::default();
        let flow_throughs = match tier {
            Tier::Quick => 1.5,
            Tier::Full => 3.0,
        };
        let spacings: Vec<(f64, f64)> = match tier {
            Tier::Quick => references()
                .into_iter()
                .filter(|r| QUICK_SPACINGS.contains(&r.0))
                .collect(),
            Tier::Full => references()
                .into_iter()
                .filter(|r| FULL_SPACINGS.contains(&r.0))
                .collect(),
        };
        progress.update("isolated", 0.0);
        let start = std::time::Instant::now();
        let isolated = drags(tier, cells, None, flow_throughs)?[0];
        let speed = REYNOLDS * VISCOSITY / (DENSITY * DIAMETER);
        let area = PI / 4.0 * DIAMETER * DIAMETER;
        let dynamic_force = 0.5 * DENSITY * speed * speed * area;
        let cd_isolated = isolated / dynamic_force;
        let absolute = absolute_references();
        let fem_isolated = absolute.first().map_or(f64::NAN, |r| r.3);
        out.measurements.push(
            Measurement::relative(
                "isolated",
                "cd-isolated",
                cd_isolated,
                fem_isolated,
                ISOLATED_CD_TOLERANCE_PCT,
            )
            .with_wall_s(start.elapsed().as_secs_f64()),
        );
        out.notes.push(format!(
            "{}: isolated sphere Cd = {cd_isolated:.4} in the same box ({:.1} s); FEM 1.5105, CGW 1.5080",
            res.label,
            start.elapsed().as_secs_f64()
        ));
        // Seed eqs 1.2-1.4: the single-particle drag from Dalla Valle's C_D.
        let dalla_valle = SingleSphereDrag::DallaValle.drag_coefficient(REYNOLDS)?
            * 0.5
            * DENSITY
            * speed
            * speed
            * area;
        for (k, &(spacing, reference)) in spacings.iter().enumerate() {
            let case = format!("L/d={spacing}");
            progress.update(&case, (k + 1) as f64 / (spacings.len() + 1) as f64);
            let start = std::time::Instant::now();
            let pair = drags(tier, cells, Some(spacing), flow_throughs)?;
            let wall = start.elapsed().as_secs_f64();
            let ratio = pair[1] / isolated;
            out.measurements.push(
                Measurement::relative(&case, "drag-ratio", ratio, reference, MAX_TOLERANCE_PCT)
                    .with_wall_s(wall),
            );
            // The FEM's absolute drags at this spacing (the ratio alone hides a box that
            // raises both drags alike).
            let (fem_lead, fem_trail) = absolute
                .iter()
                .find(|r| (r.0 - spacing).abs() < 1e-9)
                .map_or((f64::NAN, f64::NAN), |r| (r.1, r.2));
            out.measurements.push(
                Measurement::relative(
                    &case,
                    "cd-lead",
                    pair[0] / dynamic_force,
                    fem_lead,
                    PAIR_CD_TOLERANCE_PCT,
                )
                .with_wall_s(wall),
            );
            out.measurements.push(
                Measurement::relative(
                    &case,
                    "cd-trail",
                    pair[1] / dynamic_force,
                    fem_trail,
                    PAIR_CD_TOLERANCE_PCT,
                )
                .with_wall_s(wall),
            );
            // Trailing drag over the Dalla Valle single-sphere drag (seed eq 1.3), against
            // the FEM's trailing Cd over the same Dalla Valle Cd.
            let dalla_valle_cd = dalla_valle / dynamic_force;
            out.measurements.push(
                Measurement::relative(
                    &case,
                    "drag-ratio-dallavalle",
                    pair[1] / dalla_valle,
                    fem_trail / dalla_valle_cd,
                    PAIR_CD_TOLERANCE_PCT,
                )
                .with_wall_s(wall),
            );
            out.notes.push(format!(
                "{case} {}: lead {:.4}, trailing {:.4} of the isolated drag (FEM trailing {reference})",
                res.label,
                pair[0] / isolated,
                ratio
            ));
        }
        // The box study (issue 17): the isolated sphere's Cd in the quick box's lengths
        // (3 d up- and downstream) at other widths, 8 cells/d only; a diagnostic (the
        // isolated row above is the gated one), the box effect in the README.
        if (cells - 8.0).abs() < 1e-9 {
            let widths: &[f64] = match tier {
                Tier::Quick => &QUICK_BOX_STUDY,
                Tier::Full => &FULL_BOX_STUDY,
            };
            for &width in widths {
                let case = format!("box W={width}d isolated");
                progress.update(&case, 0.95);
                let start = std::time::Instant::now();
                let wake_box = WakeBox { width, ..QUICK_BOX };
                let drag = drags_in(
                    wake_box,
                    cells,
                    None,
                    flow_throughs,
                    Lateral::Periodic,
                    usize::MAX,
                )?[0];
                out.measurements.push(
                    Measurement::reported(
                        &case,
                        "diagnostic: cd-isolated box study",
                        drag / dynamic_force,
                        fem_isolated,
                    )
                    .with_wall_s(start.elapsed().as_secs_f64()),
                );
            }
        }
        if tier == Tier::Quick {
            out.notes.push(
                "Quick tier: two spacings (L/d = 2 and 3) at the coarsest allowed mesh (8 cells \
                 per diameter) and at 10, all gated, a 5 d x 5 d cross-section (blockage 3.1 %, \
                 shared by the isolated run), 3 d up- and downstream, 1.5 flow-through times; \
                 the box study (isolated Cd at widths 3 and 4 d here, 8 and 12.5 d in the full \
                 tier) is a diagnostic; the seed's 5 mm section and L/d = 1.5, 2, 3, 5 at 8 cells \
                 per diameter are the full tier."
                    .to_string(),
            );
        }
        Ok(out)
    }
    fn summary_figures(&self, rows: &[Row]) -> Vec<Figure> {
        let mut fig = Figure::new(
            "wake-drag",
            "Trailing-sphere drag ratio against spacing, Re = 54",
            "L/d",
            "F_trail / F_isolated",
        );
        fig.series.push(Series::new(
            "FEM (computed reference)",
            references(),
            SeriesStyle::Dashed,
        ));
        let mut labels: Vec<&str> = rows.iter().map(|r| r.resolution.as_str()).collect();
        labels.sort();
        labels.dedup();
        for label in labels {
            let mut pts: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| r.resolution == label && r.metric == "drag-ratio")
                .filter_map(|r| Some((r.case.strip_prefix("L/d=")?.parse().ok()?, r.value)))
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            if !pts.is_empty() {
                fig.series.push(Series::new(
                    format!("IB {label}"),
                    pts,
                    SeriesStyle::LineMarkers,
                ));
            }
        }
        vec![fig]
    }
}
