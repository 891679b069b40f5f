//! The `proppant` command line: `proppant run SCENE.toml` runs a scene,
//! `proppant sweep SWEEP.toml --out DIR` runs a parameter sweep (`proppant::sweep`),
//! `proppant check SCENE.toml` validates it and prints derived quantities,
//! `proppant vv` runs the V&V suite (the `proppant-vv` program of the `proppant-validation`
//! crate in `validation/`, which this command hands over to).

use clap::{Parser, Subcommand};
use proppant::scene;
use std::ffi::OsString;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "proppant",
    version,
    about = "CFD-DEM for proppant slurries in smooth and rough fractures"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scene file: VTK every `output.every` steps, series.csv, run.toml, checkpoints.
    Run {
        /// The scene (TOML; see examples/README.md).
        scene: PathBuf,
        /// Output directory (default out/<scene file stem>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Continue from a checkpoint written by an earlier run of the same scene.
        #[arg(long)]
        restart: Option<PathBuf>,
    },
    /// Validate a scene without running it; print particle count, cells, Re_||, Re_p, St
    /// and the time steps with the limit that set each.
    Check {
        /// The scene (TOML).
        scene: PathBuf,
    },
    /// Run a parameter sweep over a base scene: every case validated first, then run with a
    /// pool of concurrent runs (resumable after a kill), or written as a Slurm job array
    /// (--slurm); `proppant sweep collect DIR` gathers DIR/cases.csv.
    Sweep(proppant::sweep::cli::SweepArgs),
    /// Run the verification-and-validation suite and write the report (`proppant vv --help`
    /// for its options: --tier, --only, --out, --list, --regate, --resume).
    #[command(disable_help_flag = true)]
    Vv {
        /// The arguments of `proppant-vv`.
        #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
        args: Vec<OsString>,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Run {
            scene,
            out,
            restart,
        } => run(&scene, out, restart),
        Command::Check { scene } => check(&scene),
        Command::Sweep(args) => proppant::sweep::cli::main(args),
        Command::Vv { args } => vv(&args),
    }
}

fn run(scene: &Path, out: Option<PathBuf>, restart: Option<PathBuf>) -> ExitCode {
    let stem = scene
        .file_stem()
        .map_or("scene".into(), |s| s.to_string_lossy().into_owned());
    let out = out.unwrap_or_else(|| PathBuf::from("out").join(stem));
    let options = scene::RunOptions {
        out: out.clone(),
        restart,
    };
    let terminal = std::io::stderr().is_terminal();
    let bar = if terminal {
        let bar = indicatif::ProgressBar::new(1000);
        bar.set_style(
            indicatif::ProgressStyle::with_template("[{elapsed_precise}] {bar:30} {msg}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Some(bar)
    } else {
        None
    };
    let mut last_line = std::time::Instant::now();
    let mut show = |p: &scene::Progress| {
        let eta = p
            .eta_seconds
            .map_or("?".to_string(), |s| format!("{s:.0} s"));
        let line = format!(
            "t = {:.4e} / {:.4e} s, step {}, {:.0} steps/s, ETA {eta}",
            p.time, p.end, p.steps, p.steps_per_second
        );
        match &bar {
            Some(bar) => {
                bar.set_position((1000.0 * (p.time / p.end).clamp(0.0, 1.0)) as u64);
                bar.set_message(line);
            }
            None => {
                // not a terminal: a plain line every 5 s
                if last_line.elapsed().as_secs_f64() >= 5.0 || p.finished {
                    last_line = std::time::Instant::now();
                    eprintln!("{line}");
                }
            }
        }
    };
    let result = scene::run_scene(scene, &options, &mut show);
    if let Some(bar) = &bar {
        bar.finish();
    }
    match result {
        Ok(summary) => {
            println!(
                "{}: {} steps to t = {:.4e} s in {:.1} s; {} VTK files, series.csv and run.toml in {}; checkpoint {}",
                scene.display(),
                summary.steps,
                summary.time,
                summary.wall_seconds,
                summary.vtk_files.len(),
                out.display(),
                summary.checkpoint.display()
            );
            let total: f64 = summary.stages.iter().map(|s| s.seconds).sum();
            if total > 0.0 {
                let parts: Vec<String> = summary
                    .stages
                    .iter()
                    .map(|s| format!("{} {:.0} %", s.name, 100.0 * s.seconds / total))
                    .collect();
                let builds = summary
                    .neighbour_builds
                    .map_or(String::new(), |n| format!("; {n} neighbour-list builds"));
                let sorts = summary
                    .spatial_sorts
                    .filter(|&n| n > 0)
                    .map_or(String::new(), |n| format!(", {n} spatial sorts"));
                println!(
                    "time per stage (stages.csv): {}{builds}{sorts}",
                    parts.join(", ")
                );
            }
            if let Some((n, worst)) = summary.guard_overshoots.filter(|g| g.0 > 0) {
                println!(
                    "DEM time-step guard: {n} checks inside a CFD step found the auto step above the limit \
                     (worst {worst:.3} x, allowed up to {} x); each next CFD step was re-fixed under it",
                    proppant::dem::COUPLED_OVERSHOOT_LIMIT
                );
            }
            if let Some((n, worst)) = summary.damping_exceedances.filter(|g| g.0 > 0) {
                println!(
                    "warning: DEM time-step guard: {n} checks found the fixed dem_dt above the contact-damping \
                     bound of the grains' contacts (worst {worst:.3} x; a conservative bound, not refused: \
                     dem_dt = \"auto\" keeps under it; a dense packing of strongly damped grains can blow up above it)"
                );
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}

fn check(path: &Path) -> ExitCode {
    let file = path.display().to_string();
    let result = scene::Scene::load(path).and_then(|s| {
        let report = scene::check(&s, &file)?;
        Ok(report.to_text(&s, &file))
    });
    match result {
        Ok(text) => {
            print!("{text}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}

/// Hand `proppant vv ARGS` over to `proppant-vv ARGS`: under `cargo run`, through cargo
/// (which builds it in the same profile if needed); otherwise the `proppant-vv` installed
/// beside this executable.
fn vv(args: &[OsString]) -> ExitCode {
    let status = match std::env::var_os("CARGO") {
        Some(cargo) => {
            let manifest = Path::new(env!("CARGO_MANIFEST_DIR")).join("Cargo.toml");
            let mut command = std::process::Command::new(cargo);
            command.arg("run").arg("--quiet");
            if !cfg!(debug_assertions) {
                command.arg("--release");
            }
            command
                .arg("--manifest-path")
                .arg(manifest)
                .args(["-p", "proppant-validation", "--bin", "proppant-vv", "--"])
                .args(args)
                .status()
        }
        None => {
            let sibling = std::env::current_exe()
                .ok()
                .and_then(|exe| exe.parent().map(|dir| dir.join("proppant-vv")))
                .filter(|path| path.exists());
            match sibling {
                Some(path) => std::process::Command::new(path).args(args).status(),
                None => {
                    eprintln!(
                        "error: `proppant vv` runs the V&V suite of the proppant-validation crate, \
                         which is not installed beside this program: run it from the repository \
                         with `cargo run --release -- vv`, or install it with \
                         `cargo install --path validation`"
                    );
                    return ExitCode::from(2);
                }
            }
        }
    };
    match status {
        Ok(status) => match status.code() {
            Some(0) => ExitCode::SUCCESS,
            Some(code) => ExitCode::from(u8::try_from(code).unwrap_or(1)),
            None => ExitCode::from(1),
        },
        Err(e) => {
            eprintln!("error: could not start proppant-vv: {e}");
            ExitCode::from(1)
        }
    }
}
