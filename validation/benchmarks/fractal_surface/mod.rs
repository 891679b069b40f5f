//! `fractal-surface` (seed section 4.4, Table 4.8): Brown (1995) spectral
//! surfaces with D = 2.1, 2.25, 2.5; every row and column profile measured with
//! the 1-D Welch-PSD and roughness-length estimators of `fractal-profile`.
//!
//! Set-up, references, bars and cost: `validation/benchmarks/fractal_surface/README.md`.

use crate::figure::Heatmap;
use crate::{
    Benchmark, Figure, Measurement, Progress, Reference, Resolution, Row, RunOutput, Series,
    SeriesStyle, Tier,
};
use proppant::scene::schema::Wall;
use proppant::scene::Scene;
use proppant::surface::{
    roughness_length_dimension, HeightField, PsdEstimator, PsdOptions, RoughnessLengthOptions,
};
use std::time::Instant;

/// Prescribed surface dimensions (seed Table 4.8, as generated in SynFrac).
pub const DIMENSIONS: [f64; 3] = [2.1, 2.25, 2.5];
/// Seed Table 4.8 means: (prescribed surface D, 1-D PSD, roughness-length).
pub const SEED_TABLE_4_8: [(f64, f64, f64); 3] =
    [(2.1, 1.08, 1.13), (2.25, 1.22, 1.26), (2.5, 1.46, 1.49)];
/// Issue bars on |mean - prescribed profile dimension|.
pub const PSD_BAR: f64 = 0.02;
pub const RL_BAR: f64 = 0.04;
/// Surface sample spacing [m] (seed: 0.1 mm elements) and RMS height [m] (seed: 0.25 mm).
pub const SPACING: f64 = 1e-4;
pub const RMS: f64 = 2.5e-4;
/// The smallest grid size gated at [`PSD_BAR`] / [`RL_BAR`] (as `fractal-profile` gates at
/// 512 points); smaller surfaces (the seed's own are about 100 points across) are gated at
/// the seed's own error, [`seed_bars`].
pub const BAR_SIZE: usize = 512;

/// The seed's own error on its SynFrac surfaces (Table 4.8): the largest |mean - (D-1)|
/// over the three prescribed D, for the 1-D PSD and for roughness-length (0.04 and 0.03).
pub fn seed_bars() -> (f64, f64) {
    SEED_TABLE_4_8
        .iter()
        .fold((0.0f64, 0.0f64), |(psd, rl), &(d, seed_psd, seed_rl)| {
            (
                psd.max((seed_psd - (d - 1.0)).abs()),
                rl.max((seed_rl - (d - 1.0)).abs()),
            )
        })
}

/// Surfaces (seeds) per dimension and tier (the issue asks for at least 5).
pub fn seeds(tier: Tier) -> usize {
    match tier {
        Tier::Quick => 5,
        Tier::Full => 10,
    }
}

/// One estimator's statistics over every row and column of every seed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfileStats {
    pub mean: f64,
    pub min: f64,
    pub max: f64,
    pub profiles: usize,
    pub wall_s: f64,
}

/// Per surface dimension: (D, PSD stats, roughness-length stats).
pub type SurfaceCase = (f64, ProfileStats, ProfileStats);

/// The base scene: a rough fracture of 128 x 128 elements, `scene.toml` beside this file.
pub const SCENE: &str = include_str!("scene.toml");

fn scene_file() -> String {
    crate::repository_root()
        .join("validation/benchmarks/fractal_surface/scene.toml")
        .display()
        .to_string()
}

/// The lower wall of the base scene's rough fracture with `n x n` elements, surface
/// dimension `d` and generator seed `seed`, as `scene::build` makes it (through
/// `scene::build::rough_fracture`, the translation that also gives the DEM meshes and the
/// fluid mask): zero mean, RMS [`RMS`], spacing [`SPACING`].
pub fn fracture_wall(n: usize, d: f64, seed: u64) -> proppant::Result<HeightField> {
    let file = scene_file();
    let mut scene = Scene::from_toml_str(SCENE, &file)?;
    scene.domain.size[0] = n as f64 * SPACING;
    scene.domain.size[2] = n as f64 * SPACING;
    match scene.walls.first_mut() {
        Some(Wall::RoughFracture {
            fractal_dimension,
            seed: wall_seed,
            ..
        }) => {
            *fractal_dimension = d;
            *wall_seed = seed;
        }
        _ => {
            return Err(proppant::Error::invalid(
                format!("{file}: walls[0].type"),
                "not a rough fracture",
                "\"rough-fracture\"",
            ))
        }
    }
    proppant::scene::validate::validate(&scene, &file)?;
    let (fracture, _) = proppant::scene::build::rough_fracture(&scene, 0, &file)?;
    Ok(fracture.lower)
}

fn surface_seed(n: usize, case: usize, s: usize) -> u64 {
    0x5afe_0000_0000_0000 ^ ((n as u64) << 24) ^ ((case as u64) << 16) ^ s as u64
}

/// Measure every row and column of `seeds` surfaces of `n x n` per dimension.
pub fn measure(
    n: usize,
    seeds: usize,
    progress: &dyn Progress,
) -> proppant::Result<Vec<SurfaceCase>> {
    // the library's estimator defaults, as fractal-profile runs them
    let mut psd = PsdEstimator::new(n, PsdOptions::default())?;
    let rl = RoughnessLengthOptions::default();
    let mut column = vec![0.0; n];
    let mut out = Vec::new();
    for (c, &d) in DIMENSIONS.iter().enumerate() {
        let (mut psd_sum, mut rl_sum) = (0.0, 0.0);
        let (mut psd_min, mut psd_max) = (f64::INFINITY, f64::NEG_INFINITY);
        let (mut rl_min, mut rl_max) = (f64::INFINITY, f64::NEG_INFINITY);
        let (mut t_gen, mut t_psd, mut t_rl) = (0.0, 0.0, 0.0);
        let mut count = 0usize;
        for s in 0..seeds {
            let t0 = Instant::now();
            let field = fracture_wall(n, d, surface_seed(n, c, s))?;
            t_gen += t0.elapsed().as_secs_f64();
            for k in 0..2 * n {
                let profile: &[f64] = if k < n {
                    field.row(k)
                } else {
                    field.column_into(k - n, &mut column);
                    &column
                };
                let t1 = Instant::now();
                let dp = psd.dimension(profile, SPACING)?.dimension;
                let t2 = Instant::now();
                let dr = roughness_length_dimension(profile, SPACING, &rl)?.dimension;
                t_psd += (t2 - t1).as_secs_f64();
                t_rl += t2.elapsed().as_secs_f64();
                psd_sum += dp;
                rl_sum += dr;
                psd_min = psd_min.min(dp);
                psd_max = psd_max.max(dp);
                rl_min = rl_min.min(dr);
                rl_max = rl_max.max(dr);
                count += 1;
            }
            progress.update(
                &case_name(d),
                (c * seeds + s + 1) as f64 / (DIMENSIONS.len() * seeds) as f64,
            );
        }
        let n_prof = count as f64;
        out.push((
            d,
            ProfileStats {
                mean: psd_sum / n_prof,
                min: psd_min,
                max: psd_max,
                profiles: count,
                wall_s: t_gen + t_psd,
            },
            ProfileStats {
                mean: rl_sum / n_prof,
                min: rl_min,
                max: rl_max,
                profiles: count,
                wall_s: t_gen + t_rl,
            },
        ));
    }
    Ok(out)
}

/// The `case` column: `D=2.25`.
pub fn case_name(d: f64) -> String {
    format!("D={d}")
}

pub const PSD_METRIC: &str = "psd D_prof mean of rows+columns";
pub const RL_METRIC: &str = "roughness-length D_prof mean of rows+columns";

/// A block-averaged copy of a field for display (at most `max_cells` per side).
fn display_heatmap(field: &HeightField, max_cells: usize) -> Heatmap {
    let bx = field.nx.div_ceil(max_cells);
    let by = field.ny.div_ceil(max_cells);
    let (mx, my) = (field.nx / bx, field.ny / by);
    let mut values = vec![0.0; mx * my];
    for j in 0..my {
        for i in 0..mx {
            let mut s = 0.0;
            for jj in 0..by {
                for ii in 0..bx {
                    s += field.at(i * bx + ii, j * by + jj);
                }
            }
            values[i + mx * j] = 1e3 * s / (bx * by) as f64; // mm
        }
    }
    Heatmap {
        nx: mx,
        ny: my,
        values,
        extent: (
            1e3 * (mx * bx) as f64 * field.spacing,
            1e3 * (my * by) as f64 * field.spacing,
        ),
    }
}

pub struct FractalSurface;

impl Benchmark for FractalSurface {
    fn name(&self) -> &'static str {
        "fractal-surface"
    }

    fn seed_section(&self) -> &'static str {
        "4.4, Table 4.8"
    }

    fn description(&self) -> &'static str {
        "Isotropic self-affine surfaces by 2-D spectral synthesis (Brown 1995: amplitude q^-(1+H), \
         H = 3 - D, uniform random phases from a ChaCha8 seed, Hermitian spectrum, zero mean, RMS \
         scaled exactly to 0.25 mm, 0.1 mm spacing) for D = 2.1, 2.25, 2.5, five seeds each (ten in \
         the full tier). Every row and every column profile is measured with the estimators of \
         fractal-profile (Welch PSD slope and roughness-length, same settings), and the mean profile \
         dimension over all profiles and seeds is compared with the prescribed D - 1 (seed eq 2.9), \
         with the (+max / -min) spread, as Table 4.8 of the seed reports for SynFrac surfaces. \
         Bars: 0.02 (PSD) and 0.04 (roughness-length) at 512^2 and larger; the seed's own largest \
         Table 4.8 errors (0.04 and 0.03) below."
    }

    fn references(&self) -> Vec<Reference> {
        vec![
            Reference::new(
                "prescribed profile dimension D - 1 (exact by construction)",
                "Brown (1995) J. Geophys. Res. 100(B4):5941; seed eq 2.9; exponents as in \
                 reference-data/fractal_exponent_relations_computed.csv (computed)",
            ),
            Reference::new(
                "seed Table 4.8 (SynFrac surfaces): PSD 1.08 / 1.22 / 1.46, roughness-length 1.13 / 1.26 / 1.49",
                "Yamashiro (2021) section 4.4, Table 4.8 (printed)",
            ),
        ]
    }

    fn resolutions(&self, tier: Tier) -> Vec<Resolution> {
        let sizes: &[usize] = match tier {
            Tier::Quick => &[128, 256, 512],
            Tier::Full => &[128, 256, 512, 1024],
        };
        sizes
            .iter()
            .map(|&n| Resolution::new(format!("{n}x{n}"), 1.0 / n as f64))
            .collect()
    }

    fn run(
        &self,
        tier: Tier,
        resolution: &Resolution,
        progress: &dyn Progress,
    ) -> proppant::Result<RunOutput> {
        let n: usize = resolution
            .label
            .split('x')
            .next()
            .and_then(|s| s.parse().ok())
            .ok_or_else(|| {
                proppant::Error::invalid("fractal-surface resolution", &resolution.label, "NxN")
            })?;
        let n_seeds = seeds(tier);
        let cases = measure(n, n_seeds, progress)?;
        let gated = n >= BAR_SIZE;
        let mut out = RunOutput::default();
        for (d, p, r) in &cases {
            let reference = d - 1.0;
            // The absolute bars |mean - reference| <= 0.02 (PSD) / 0.04 (RL),
            // expressed as the equivalent relative tolerance 100 * bar / reference.
            let (psd_bar, rl_bar) = if gated {
                (PSD_BAR, RL_BAR)
            } else {
                seed_bars()
            };
            let (pt, rt) = (100.0 * psd_bar / reference, 100.0 * rl_bar / reference);
            out.measurements.push(
                Measurement::relative(case_name(*d), PSD_METRIC, p.mean, reference, pt)
                    .with_wall_s(p.wall_s),
            );
            out.measurements.push(
                Measurement::relative(case_name(*d), RL_METRIC, r.mean, reference, rt)
                    .with_wall_s(r.wall_s),
            );
        }
        let mut table = format!(
            "{n}x{n}, {n_seeds} seeds x {} profiles: | prescribed D | 1-D PSD mean (+max / -min) | roughness-length mean (+max / -min) | seed PSD | seed RL |",
            2 * n
        );
        for ((d, p, r), (_, seed_psd, seed_rl)) in cases.iter().zip(SEED_TABLE_4_8) {
            table.push_str(&format!(
                " {d} ({:.2} profile): {:.3} (+{:.2} / -{:.2}), {:.3} (+{:.2} / -{:.2}), seed {seed_psd:.2} / {seed_rl:.2};",
                d - 1.0,
                p.mean,
                p.max - p.mean,
                p.mean - p.min,
                r.mean,
                r.max - r.mean,
                r.mean - r.min
            ));
        }
        out.notes.push(table);
        out.notes.push(
            "Why profiles of a Brown surface read low with the PSD: a row's 1-D spectrum is the \
             sum of the 2-D spectrum over the perpendicular wavenumbers, which the grid truncates \
             at Nyquist, so it falls below k^-(1+2H) by ~ (k/k_Nyquist)^(1+2H); fitted over the \
             whole band this costs 0.04-0.06 in D (the seed's SynFrac surfaces read 0.02-0.04 \
             low). The fit band stops at 0.35 Nyquist for that reason. The wide PSD spread \
             (+max/-min) is that of one Hann periodogram per profile over a narrow band; the \
             means average 5-10 surfaces x 2N profiles."
                .to_string(),
        );
        if gated {
            out.notes.push(format!(
                "Rows at {BAR_SIZE}x{BAR_SIZE} and larger are gated at the issue's bars |mean - (D-1)| <= {PSD_BAR} (PSD) and \
                 <= {RL_BAR} (roughness-length), written as relative tolerances 100 * bar / (D-1)."
            ));
        } else {
            let (psd_bar, rl_bar) = seed_bars();
            out.notes.push(format!(
                "Rows below {BAR_SIZE}x{BAR_SIZE} (the seed's surfaces are about 100 points across) are gated at the seed's own \
                 error in Table 4.8, the largest |mean - (D-1)| of its three surfaces: {psd_bar:.2} (PSD) and {rl_bar:.2} \
                 (roughness-length), written as relative tolerances 100 * bar / (D-1)."
            ));
        }
        let mut fig = Figure::new(
            "table-4.8-measured-vs-prescribed",
            &format!(
                "Table 4.8 analogue, {n}x{n}: mean and (max/min) over all rows+columns (x offset)"
            ),
            "prescribed D_prof = D - 1",
            "measured D_prof",
        );
        type Points = Vec<(f64, f64)>;
        let pts = |sel: fn(&SurfaceCase) -> ProfileStats, dx: f64| -> (Points, Points) {
            cases
                .iter()
                .map(|c| {
                    let s = sel(c);
                    ((c.0 - 1.0 + dx, s.mean), (s.mean - s.min, s.max - s.mean))
                })
                .unzip()
        };
        // x offsets keep the four markers of a case apart.
        let (pp, pe) = pts(|c| c.1, -0.012);
        let (rp, re) = pts(|c| c.2, -0.004);
        fig = fig
            .with_series(Series::new("1-D PSD (Welch)", pp, SeriesStyle::Markers).with_errors(pe))
            .with_series(Series::new("roughness-length", rp, SeriesStyle::Markers).with_errors(re))
            .with_series(Series::new(
                "seed Table 4.8 PSD (SynFrac)",
                SEED_TABLE_4_8
                    .iter()
                    .map(|t| (t.0 - 1.0 + 0.004, t.1))
                    .collect(),
                SeriesStyle::Markers,
            ))
            .with_series(Series::new(
                "seed Table 4.8 RL (SynFrac)",
                SEED_TABLE_4_8
                    .iter()
                    .map(|t| (t.0 - 1.0 + 0.012, t.2))
                    .collect(),
                SeriesStyle::Markers,
            ))
            .with_series(Series::new(
                "perfect agreement",
                vec![(1.0, 1.0), (1.6, 1.6)],
                SeriesStyle::Dashed,
            ));
        out.figures.push(fig);
        if n == 128 {
            // The seed's Fig 6.1 analogue: a 10 mm x 4.5 mm window of each wall, RMS 0.25 mm.
            for (c, &d) in DIMENSIONS.iter().enumerate() {
                let field = fracture_wall(n, d, surface_seed(n, c, 0))?;
                let mut window = field.window(0.0, 0.0, 10e-3, 4.5e-3)?;
                window.scale_to_rms(RMS)?;
                let (lo, hi) = window
                    .heights
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &z| {
                        (a.min(z), b.max(z))
                    });
                let mut f = Figure::new(
                    &format!("height-map-D{d}"),
                    &format!(
                        "wall, D = {d}, RMS 0.25 mm, 10 x 4.5 mm: height {:.2} (dark) .. {:.2} mm (light)",
                        1e3 * lo,
                        1e3 * hi
                    ),
                    "x [mm]",
                    "y [mm]",
                );
                f.heatmap = Some(display_heatmap(&window, 100));
                out.figures.push(f);
            }
        }
        Ok(out)
    }

    /// The deviation of the seed's average measured D_prof from the prescribed one, per
    /// surface and estimator (section 4.4, Table 4.8: 1-D PSD 1.08 / 1.22 / 1.46 and
    /// roughness-length 1.13 / 1.26 / 1.49 for D_prof 1.1 / 1.25 / 1.5), as the rows' relative
    /// error 100 |average - (D-1)| / (D-1).
    fn seed_errors(&self) -> Vec<crate::SeedError> {
        let mut out = Vec::new();
        // (D, seed's PSD average, seed's roughness-length average), Table 4.8.
        for (d, psd, rl) in [(2.1, 1.08, 1.13), (2.25, 1.22, 1.26), (2.5, 1.46, 1.49)] {
            let target: f64 = d - 1.0;
            for (metric, name, avg) in [
                (PSD_METRIC, "PSD", psd),
                (RL_METRIC, "roughness-length", rl),
            ] {
                let what = format!("{name}, Table 4.8 average {avg} for D_prof {target}");
                let text = format!(
                    "seed 4.4, Table 4.8: D = {d} ({target} profile), 1-D {name} {avg} average"
                );
                // Relative deviation of the printed average from the prescribed D_prof.
                let e = 100.0 * (avg - target).abs() / target;
                out.push(crate::SeedError::new(
                    &case_name(d),
                    metric,
                    &what,
                    e,
                    &text,
                ));
            }
        }
        out
    }
    fn summary_figures(&self, rows: &[Row]) -> Vec<Figure> {
        let mut fig = Figure::new(
            "table-4.8-all-sizes",
            "Table 4.8 analogue: mean measured vs prescribed profile dimension at every surface size",
            "prescribed D_prof = D - 1",
            "measured D_prof (mean of rows+columns)",
        );
        let mut labels: Vec<String> = Vec::new();
        for r in rows {
            if !labels.contains(&r.resolution) {
                labels.push(r.resolution.clone());
            }
        }
        for (metric, name) in [(PSD_METRIC, "PSD"), (RL_METRIC, "RL")] {
            for label in &labels {
                let pts: Vec<(f64, f64)> = rows
                    .iter()
                    .filter(|r| r.metric == metric && &r.resolution == label)
                    .map(|r| (r.reference, r.value))
                    .collect();
                if !pts.is_empty() {
                    fig = fig.with_series(Series::new(
                        format!("{name} {label}"),
                        pts,
                        SeriesStyle::LineMarkers,
                    ));
                }
            }
        }
        vec![fig.with_series(Series::new(
            "perfect agreement",
            vec![(1.0, 1.0), (1.6, 1.6)],
            SeriesStyle::Dashed,
        ))]
    }
}
