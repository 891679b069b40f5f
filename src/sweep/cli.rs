//! The `proppant sweep` command line: `proppant sweep FILE --out DIR [--slurm]`,
//! `proppant sweep collect DIR`, and the array task `proppant sweep task DIR --index K`.

use super::{collect, local, slurm, Sweep};
use crate::{Error, Result};
use clap::{Args, Subcommand};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Arguments of `proppant sweep`.
#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct SweepArgs {
    #[command(subcommand)]
    action: Option<Action>,
    /// The sweep file (TOML: a base scene and the parameters to vary; see examples/README.md).
    #[arg(required = true)]
    file: Option<PathBuf>,
    /// The sweep directory: DIR/<case>/scene.toml and out/, DIR/cases.csv.
    #[arg(long, required = true)]
    out: Option<PathBuf>,
    /// Threads of each run (RAYON_NUM_THREADS of the runs; Slurm --cpus-per-task).
    #[arg(long, default_value_t = 1)]
    threads_per_run: usize,
    /// Concurrent runs (default: the cores over --threads-per-run).
    #[arg(long)]
    jobs: Option<usize>,
    /// Run cases recorded as failed again (default: keep their failure).
    #[arg(long)]
    retry_failed: bool,
    /// Write DIR/sweep.sbatch (a Slurm job array, one task per case) instead of running.
    #[arg(long)]
    slurm: bool,
    /// Slurm: time limit per task.
    #[arg(long, default_value = "01:00:00")]
    time: String,
    /// Slurm: memory per task (e.g. 4G).
    #[arg(long)]
    mem: Option<String>,
    /// Slurm: partition.
    #[arg(long)]
    partition: Option<String>,
    /// Slurm: account.
    #[arg(long)]
    account: Option<String>,
    /// Slurm: at most this many array tasks at once.
    #[arg(long)]
    max_concurrent: Option<usize>,
}

#[derive(Debug, Subcommand)]
enum Action {
    /// Gather DIR/cases.csv from what the cases of a sweep directory wrote.
    Collect {
        /// The sweep directory.
        dir: PathBuf,
    },
    /// Run one case of a sweep directory (what each Slurm array task does).
    #[command(hide = true)]
    Task {
        /// The sweep directory.
        dir: PathBuf,
        /// The case's index (default: $SLURM_ARRAY_TASK_ID).
        #[arg(long)]
        index: Option<usize>,
    },
}

/// Run `proppant sweep` with its arguments; exit status 0 when every case is done (or the
/// script was written), 1 otherwise, with the message on stderr.
pub fn main(args: SweepArgs) -> ExitCode {
    match dispatch(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}

fn exe() -> Result<PathBuf> {
    std::env::current_exe().map_err(|e| Error::Io {
        path: "the proppant executable".into(),
        detail: e.to_string(),
    })
}

fn dispatch(args: SweepArgs) -> Result<()> {
    match &args.action {
        Some(Action::Collect { dir }) => {
            let s = collect::collect(dir)?;
            println!(
                "{}: {} cases, {} done, {} failed, {} not finished",
                s.table.display(),
                s.cases,
                s.done,
                s.failed,
                s.unfinished
            );
            Ok(())
        }
        Some(Action::Task { dir, index }) => {
            let index = match index {
                Some(i) => *i,
                None => {
                    let raw = std::env::var("SLURM_ARRAY_TASK_ID").unwrap_or_default();
                    raw.parse().map_err(|_| {
                        Error::invalid(
                            "SLURM_ARRAY_TASK_ID",
                            format!("{raw:?}"),
                            "a case index (run as an array task of sweep.sbatch, or give --index)",
                        )
                    })?
                }
            };
            slurm::run_task(dir, index, &exe()?)
        }
        None => {
            let (Some(file), Some(out)) = (args.file.clone(), args.out.clone()) else {
                return Err(Error::invalid(
                    "proppant sweep",
                    "no sweep file or --out",
                    "proppant sweep FILE --out DIR",
                ));
            };
            sweep(&file, &out, &args)
        }
    }
}

fn sweep(file: &Path, out: &Path, args: &SweepArgs) -> Result<()> {
    // every case is expanded and validated before anything is written or run
    let sweep = Sweep::load(file)?;
    let manifest = sweep.write(out)?;
    eprintln!(
        "sweep {}: {} cases validated and written to {}",
        sweep.name(),
        sweep.cases().len(),
        out.display()
    );
    if args.slurm {
        let script = slurm::write_script(
            out,
            &manifest,
            &slurm::SlurmOptions {
                exe: exe()?,
                threads_per_run: args.threads_per_run,
                time: args.time.clone(),
                mem: args.mem.clone(),
                partition: args.partition.clone(),
                account: args.account.clone(),
                max_concurrent: args.max_concurrent,
            },
        )?;
        println!(
            "{}: {} array tasks; submit with `sbatch {}`, then `proppant sweep collect {}`",
            script.display(),
            manifest.cases().len(),
            script.display(),
            out.display()
        );
        return Ok(());
    }
    let summary = local::run(
        out,
        &manifest,
        &local::LocalOptions {
            exe: exe()?,
            threads_per_run: args.threads_per_run,
            jobs: args.jobs,
            retry_failed: args.retry_failed,
            progress: true,
        },
    )?;
    let total = manifest.cases().len();
    println!(
        "{}: {total} cases, {} done, {} failed, {} killed ({} finished before this run)",
        out.join(collect::TABLE).display(),
        summary.done,
        summary.failed,
        summary.killed,
        summary.skipped
    );
    if summary.done == total {
        Ok(())
    } else {
        Err(Error::Fault(format!(
            "{} of {total} cases not done (see the status and error columns of {})",
            total - summary.done,
            out.join(collect::TABLE).display()
        )))
    }
}
