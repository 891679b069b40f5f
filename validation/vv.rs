//! `proppant-vv`: run the V&V suite and write the report. `proppant vv ARGS` hands over to
//! this program with the same arguments, so `cargo run --release -- vv` and
//! `cargo run --release -p proppant-validation -- ARGS` are the same run.

use clap::Parser;
use proppant_validation::{benchmarks, gate, report, runner, Tier};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "proppant-vv",
    version,
    about = "Run the verification-and-validation suite of proppant and write the report"
)]
struct Cli {
    /// Tier: quick (minutes, what CI runs) or full (the seed's resolutions).
    #[arg(long, default_value = "quick")]
    tier: String,
    /// Run only these benchmarks (repeatable).
    #[arg(long, num_args = 1..)]
    only: Vec<String>,
    /// Output directory (default reports/<tier>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// List the benchmarks and exit.
    #[arg(long)]
    list: bool,
    /// Run nothing: apply the gate (with today's KNOWN_FAILURES) to the results stored in
    /// the output directory and rewrite its report; exit 0 iff the gate passes.
    #[arg(long)]
    regate: bool,
    /// Continue a run that was killed: a selected benchmark whose result is stored in the
    /// output directory for this tier, this commit (`git rev-parse --short HEAD`, `-dirty`
    /// included: uncommitted edits are not compared) and its current resolutions is loaded
    /// and gated, not rerun; the others run. The report is written from all of them.
    #[arg(long, conflicts_with = "regate")]
    resume: bool,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let tier: Tier = match cli.tier.parse() {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let all = benchmarks::all();
    if cli.list {
        for b in &all {
            println!("{:<22} seed {}", b.name(), b.seed_section());
        }
        return ExitCode::SUCCESS;
    }
    for name in &cli.only {
        if !all.iter().any(|b| b.name() == name) {
            let names: Vec<&str> = all.iter().map(|b| b.name()).collect();
            eprintln!(
                "error: unknown benchmark '{name}': allowed {}",
                names.join(", ")
            );
            return ExitCode::from(2);
        }
    }
    let out = cli
        .out
        .unwrap_or_else(|| PathBuf::from("reports").join(tier.as_str()));
    let selected = |name: &str| cli.only.is_empty() || cli.only.iter().any(|n| n == name);
    let stored = match report::load_results(&out) {
        Ok(r) => r,
        Err(e) => {
            eprintln!(
                "error: reading the stored results in {}: {e}",
                out.display()
            );
            return ExitCode::from(1);
        }
    };
    if cli.regate {
        return regate(&stored, &out, tier, &selected);
    }
    // with --resume: the selected benchmarks whose stored result stands in for a run
    let commit = runner::git_commit();
    let mut loaded = Vec::new();
    if cli.resume {
        for bench in all.iter().filter(|b| selected(b.name())) {
            let Some(r) = stored.iter().find(|r| r.name == bench.name()) else {
                eprintln!(
                    "[{}] no stored result in {}: runs",
                    bench.name(),
                    out.join("results").display()
                );
                continue;
            };
            match runner::resumable(r, bench.as_ref(), tier, &commit) {
                Ok(()) => loaded.push(r),
                Err(why) => eprintln!("[{}] not resumed ({why}): runs again", bench.name()),
            }
        }
        if commit.ends_with("-dirty") && !loaded.is_empty() {
            eprintln!(
                "[vv] warning: the working tree has uncommitted changes ({commit}); stored results of the same HEAD are reused without comparing those changes"
            );
        }
    }
    let to_run = |name: &str| selected(name) && !loaded.iter().any(|r| r.name == name);
    // the expected time: what the same benchmarks took in the last run stored in `out`, or
    // (no stored results: a fresh clone, results/ is not committed) in its committed
    // summary.csv (each resolution's longest row wall time)
    let summary = out.join("summary.csv");
    let committed = if stored.iter().any(|r| r.tier == tier) || !summary.exists() {
        Vec::new()
    } else {
        report::results_from_summary(&summary, tier).unwrap_or_default()
    };
    let (earlier, source): (Vec<_>, String) = if committed.is_empty() {
        let runs = stored
            .iter()
            .filter(|r| r.tier == tier && to_run(&r.name))
            .collect();
        (runs, format!("the last run stored in {}", out.display()))
    } else {
        let runs = committed.iter().filter(|r| to_run(&r.name)).collect();
        (runs, format!("{}", summary.display()))
    };
    let expected: f64 = earlier
        .iter()
        .flat_map(|r| r.resolutions.iter().map(|x| x.2))
        .sum();
    let count = all.iter().filter(|b| to_run(b.name())).count();
    let resumed = if loaded.is_empty() {
        String::new()
    } else {
        format!(
            " ({} loaded from the stored results, not rerun)",
            loaded.len()
        )
    };
    if earlier.is_empty() {
        eprintln!(
            "[vv] tier {}: {count} benchmark(s) to run{resumed}; no earlier run in {}, so no expected time",
            tier.as_str(),
            out.display()
        );
    } else {
        eprintln!(
            "[vv] tier {}: {count} benchmark(s) to run{resumed}; expected about {:.1} min ({} of them took {:.0} s in {source})",
            tier.as_str(),
            expected / 60.0,
            earlier.len(),
            expected,
        );
    }
    let mut all_passed = true;
    for result in &loaded {
        let verdict = gate::check(result, gate::KNOWN_FAILURES);
        eprintln!(
            "[{}] resumed: loaded {} (tier {}, commit {}, {} rows, {:.0} s when it ran), not rerun; gate {}",
            result.name,
            out.join("results")
                .join(format!("{}.json", result.name))
                .display(),
            result.tier.as_str(),
            result.commit,
            result.rows.len(),
            result.resolutions.iter().map(|x| x.2).sum::<f64>(),
            if verdict.is_ok() { "passed" } else { "FAILED" }
        );
        if let Err(violations) = &verdict {
            eprintln!("{violations}");
        }
        all_passed &= verdict.is_ok();
    }
    for bench in all.iter().filter(|b| to_run(b.name())) {
        let result = runner::run_benchmark(bench.as_ref(), tier);
        let failed = report::failed_rows(&result).len();
        let verdict = gate::check(&result, gate::KNOWN_FAILURES);
        eprintln!(
            "[{}] {} rows, {} failed; gate {}",
            result.name,
            result.rows.len(),
            failed,
            if verdict.is_ok() { "passed" } else { "FAILED" }
        );
        if let Err(violations) = &verdict {
            eprintln!("{violations}");
        }
        all_passed &= verdict.is_ok();
        if let Err(e) = report::record_and_rebuild(&result, &out) {
            eprintln!("error: writing the report: {e}");
            return ExitCode::from(1);
        }
    }
    // the report of every stored result (written after each run above; again here when
    // everything was loaded)
    if count == 0 {
        if let Err(e) = report::rebuild(&out) {
            eprintln!("error: writing the report: {e}");
            return ExitCode::from(1);
        }
    }
    println!("report written to {}", out.join("REPORT.md").display());
    if all_passed {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}

/// Apply the gate to the stored results of the selected benchmarks and rewrite the report.
fn regate(
    stored: &[proppant_validation::BenchmarkResult],
    out: &std::path::Path,
    tier: Tier,
    selected: &dyn Fn(&str) -> bool,
) -> ExitCode {
    let chosen: Vec<_> = stored
        .iter()
        .filter(|r| r.tier == tier && selected(&r.name))
        .collect();
    if chosen.is_empty() {
        eprintln!(
            "error: no stored {} results to gate in {}",
            tier.as_str(),
            out.join("results").display()
        );
        return ExitCode::from(2);
    }
    let mut all_passed = true;
    for result in chosen {
        let verdict = gate::check(result, gate::KNOWN_FAILURES);
        eprintln!(
            "[{}] {} rows (results of commit {}); gate {}",
            result.name,
            result.rows.len(),
            if result.commit.is_empty() {
                "not recorded"
            } else {
                &result.commit
            },
            if verdict.is_ok() { "passed" } else { "FAILED" }
        );
        if let Err(violations) = &verdict {
            eprintln!("{violations}");
        }
        all_passed &= verdict.is_ok();
    }
    if let Err(e) = report::rebuild(out) {
        eprintln!("error: writing the report: {e}");
        return ExitCode::from(1);
    }
    println!("report rewritten in {}", out.join("REPORT.md").display());
    if all_passed {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}
