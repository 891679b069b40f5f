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
    let mut all_passed = true;
    for bench in all
        .iter()
        .filter(|b| cli.only.is_empty() || cli.only.iter().any(|n| n == b.name()))
    {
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
    println!("report written to {}", out.join("REPORT.md").display());
    if all_passed {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}
