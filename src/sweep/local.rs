//! Running a sweep's cases on this machine: a pool of `proppant run` child processes (as
//! many as the cores hold at `threads_per_run` threads each), progress over the whole sweep
//! on stderr, and resume: a case whose `status.toml` says done is skipped, an unfinished one
//! restarts from its newest checkpoint, a failed one stays failed (unless `retry_failed`).

use super::layout::{self, Manifest, ManifestCase, State, Status};
use crate::{Error, Result};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

/// Options of a local sweep run.
#[derive(Debug, Clone)]
pub struct LocalOptions {
    /// The `proppant` executable the cases run with (`std::env::current_exe()`).
    pub exe: PathBuf,
    /// Threads of each run (`RAYON_NUM_THREADS` of the child), >= 1.
    pub threads_per_run: usize,
    /// Concurrent runs; default cores / `threads_per_run` (at least 1).
    pub jobs: Option<usize>,
    /// Run failed cases again instead of keeping their recorded failure.
    pub retry_failed: bool,
    /// Progress lines on stderr.
    pub progress: bool,
}

/// How a local sweep ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LocalSummary {
    /// Cases done (including those done before this invocation).
    pub done: usize,
    /// Cases failed (including failures recorded before).
    pub failed: usize,
    /// Cases whose run was killed by a signal (still unfinished: a new sweep resumes them).
    pub killed: usize,
    /// Cases skipped because an earlier invocation had finished them.
    pub skipped: usize,
}

/// What to do with a case.
pub(crate) enum Plan {
    /// Finished before (done, or failed without `retry_failed`).
    Skip(Status),
    /// Run it, from this checkpoint if any.
    Run(Option<PathBuf>),
}

/// Decide a case's plan from its directory.
pub(crate) fn plan(case_dir: &Path, retry_failed: bool) -> Plan {
    match Status::read(case_dir) {
        Some(s) if s.state() == State::Done => return Plan::Skip(s),
        Some(s) if !retry_failed => return Plan::Skip(s),
        _ => {}
    }
    let out = layout::out_dir(case_dir);
    Plan::Run(layout::newest_checkpoint(&out))
}

/// A started run.
pub(crate) struct Started {
    child: Child,
    started: Instant,
    restart: Option<PathBuf>,
    log_offset: u64,
}

/// Start `proppant run` on a case (`threads`: `RAYON_NUM_THREADS` of the child, or the
/// inherited environment). A fresh start clears the case's partial `out/`.
pub(crate) fn start(
    exe: &Path,
    case_dir: &Path,
    restart: Option<PathBuf>,
    threads: Option<usize>,
) -> Result<Started> {
    let out = layout::out_dir(case_dir);
    let io = |path: &Path, e: std::io::Error| Error::Io {
        path: path.display().to_string(),
        detail: e.to_string(),
    };
    if restart.is_none() && out.exists() {
        std::fs::remove_dir_all(&out).map_err(|e| io(&out, e))?;
    }
    let _ = std::fs::remove_file(layout::status_path(case_dir));
    let log = layout::log_path(case_dir);
    let mut file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&log)
        .map_err(|e| io(&log, e))?;
    let log_offset = file.seek(SeekFrom::End(0)).map_err(|e| io(&log, e))?;
    let scene = layout::scene_path(case_dir);
    let mut command = Command::new(exe);
    command.arg("run").arg(&scene).arg("--out").arg(&out);
    if let Some(ck) = &restart {
        command.arg("--restart").arg(ck);
    }
    if let Some(t) = threads {
        command.env("RAYON_NUM_THREADS", t.to_string());
    }
    writeln!(
        file,
        "== proppant sweep: {} run {} --out {}{}",
        exe.display(),
        scene.display(),
        out.display(),
        restart
            .as_ref()
            .map_or(String::new(), |c| format!(" --restart {}", c.display()))
    )
    .map_err(|e| io(&log, e))?;
    let stderr = file.try_clone().map_err(|e| io(&log, e))?;
    command
        .stdin(Stdio::null())
        .stdout(Stdio::from(file))
        .stderr(Stdio::from(stderr));
    die_with_parent(&mut command);
    let child = command.spawn().map_err(|e| Error::Io {
        path: exe.display().to_string(),
        detail: format!("could not start the case's run: {e}"),
    })?;
    Ok(Started {
        child,
        started: Instant::now(),
        restart,
        log_offset,
    })
}

/// How a run ended.
pub(crate) enum Ended {
    /// Exited (0 or not): the status written as the case's completion marker.
    Recorded(Status),
    /// Killed by a signal: no marker, the case stays unfinished.
    Killed(String),
}

/// Write the completion marker of an exited run (none for a run killed by a signal).
pub(crate) fn finish(case_dir: &Path, run: &Started, exit: ExitStatus) -> Result<Ended> {
    let wall = run.started.elapsed().as_secs_f64();
    let restarted_from = run
        .restart
        .as_ref()
        .and_then(|p| p.file_name())
        .map(|n| n.to_string_lossy().into_owned());
    let Some(code) = exit.code() else {
        return Ok(Ended::Killed(format!("killed by a signal ({exit})")));
    };
    let status = if code == 0 {
        Status::new(State::Done, wall, Some(0), restarted_from, None)
    } else {
        let error = last_error(&layout::log_path(case_dir), run.log_offset)
            .unwrap_or_else(|| format!("proppant run exited with status {code}"));
        Status::new(State::Failed, wall, Some(code), restarted_from, Some(error))
    };
    status.write(case_dir)?;
    Ok(Ended::Recorded(status))
}

/// The last `error: ...` line the run wrote to its log after `offset`.
fn last_error(log: &Path, offset: u64) -> Option<String> {
    let mut file = std::fs::File::open(log).ok()?;
    file.seek(SeekFrom::Start(offset)).ok()?;
    let mut text = String::new();
    file.take(1 << 20).read_to_string(&mut text).ok()?;
    text.lines()
        .rev()
        .find_map(|l| l.strip_prefix("error: "))
        .map(|s| s.trim().to_string())
}

/// Run one case to its end in this process (a Slurm array task): skip it if finished,
/// restart it from its newest checkpoint if unfinished.
pub(crate) fn run_one(exe: &Path, case_dir: &Path, retry_failed: bool) -> Result<Ended> {
    let restart = match plan(case_dir, retry_failed) {
        Plan::Skip(s) => return Ok(Ended::Recorded(s)),
        Plan::Run(restart) => restart,
    };
    let mut run = start(exe, case_dir, restart, None)?;
    let exit = run.child.wait().map_err(|e| Error::Io {
        path: case_dir.display().to_string(),
        detail: format!("waiting for the case's run: {e}"),
    })?;
    finish(case_dir, &run, exit)
}

/// The number of concurrent runs: `jobs`, or the cores over the threads per run.
pub fn pool_size(threads_per_run: usize, jobs: Option<usize>) -> Result<usize> {
    if threads_per_run == 0 {
        return Err(Error::invalid("--threads-per-run", 0, ">= 1"));
    }
    if jobs == Some(0) {
        return Err(Error::invalid("--jobs", 0, ">= 1"));
    }
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    Ok(jobs.unwrap_or((cores / threads_per_run).max(1)))
}

/// Run every unfinished case of the sweep laid out in `dir`, `pool` at a time, then write
/// `DIR/cases.csv`.
pub fn run(dir: &Path, manifest: &Manifest, options: &LocalOptions) -> Result<LocalSummary> {
    let pool = pool_size(options.threads_per_run, options.jobs)?;
    let _lock = Lock::take(dir)?;
    let total = manifest.cases().len();
    let mut queue: std::collections::VecDeque<(&ManifestCase, Option<PathBuf>)> =
        Default::default();
    let mut summary = LocalSummary {
        done: 0,
        failed: 0,
        killed: 0,
        skipped: 0,
    };
    for case in manifest.cases() {
        match plan(&dir.join(case.name()), options.retry_failed) {
            Plan::Skip(s) => {
                summary.skipped += 1;
                match s.state() {
                    State::Done => summary.done += 1,
                    State::Failed => summary.failed += 1,
                }
            }
            Plan::Run(restart) => queue.push_back((case, restart)),
        }
    }
    let say = |line: String| {
        if options.progress {
            eprintln!("{line}");
        }
    };
    say(format!(
        "sweep {}: {total} cases, {} finished before, {} to run, {pool} at a time with {} thread(s) each",
        manifest.name(),
        summary.skipped,
        queue.len(),
        options.threads_per_run
    ));
    let began = Instant::now();
    let mut walls: Vec<f64> = Vec::new();
    let mut running: Vec<(&ManifestCase, Started)> = Vec::new();
    let mut last_line = Instant::now();
    loop {
        while running.len() < pool {
            let Some((case, restart)) = queue.pop_front() else {
                break;
            };
            let case_dir = dir.join(case.name());
            if let Some(ck) = &restart {
                say(format!(
                    "case {}: restart from {}",
                    case.name(),
                    ck.display()
                ));
            }
            match start(
                &options.exe,
                &case_dir,
                restart,
                Some(options.threads_per_run),
            ) {
                Ok(run) => running.push((case, run)),
                Err(e) => {
                    let status = Status::new(State::Failed, 0.0, None, None, Some(e.to_string()));
                    status.write(&case_dir)?;
                    summary.failed += 1;
                    say(format!("case {}: failed to start: {e}", case.name()));
                }
            }
        }
        if running.is_empty() {
            break;
        }
        let mut changed = false;
        let mut k = 0;
        while k < running.len() {
            let exit = running[k].1.child.try_wait().map_err(|e| Error::Io {
                path: running[k].0.name().to_string(),
                detail: format!("waiting for the case's run: {e}"),
            })?;
            let Some(exit) = exit else {
                k += 1;
                continue;
            };
            let (case, run) = running.swap_remove(k);
            changed = true;
            walls.push(run.started.elapsed().as_secs_f64());
            match finish(&dir.join(case.name()), &run, exit)? {
                Ended::Recorded(s) if s.state() == State::Done => {
                    summary.done += 1;
                    say(format!("case {}: done in {:.1} s", case.name(), s.wall_s()));
                }
                Ended::Recorded(s) => {
                    summary.failed += 1;
                    say(format!(
                        "case {}: FAILED: {}",
                        case.name(),
                        s.error().unwrap_or("")
                    ));
                }
                Ended::Killed(why) => {
                    summary.killed += 1;
                    say(format!(
                        "case {}: {why}; unfinished (a new sweep restarts it from its newest checkpoint)",
                        case.name()
                    ));
                }
            }
        }
        if changed || last_line.elapsed() >= Duration::from_secs(10) {
            last_line = Instant::now();
            let eta = if walls.is_empty() {
                "?".to_string()
            } else {
                let mean = walls.iter().sum::<f64>() / walls.len() as f64;
                let left = (queue.len() + running.len()) as f64;
                format!("{:.0} s", mean * left / pool as f64)
            };
            say(format!(
                "sweep {}: {}/{total} done, {} running, {} failed, {} queued, {:.0} s elapsed, ETA {eta}",
                manifest.name(),
                summary.done,
                running.len(),
                summary.failed + summary.killed,
                queue.len(),
                began.elapsed().as_secs_f64()
            ));
        }
        if !changed {
            std::thread::sleep(Duration::from_millis(20));
        }
    }
    super::collect::collect(dir)?;
    Ok(summary)
}

/// Make the child die with the sweep (Linux: `PR_SET_PDEATHSIG`), so a killed sweep leaves
/// no run writing into a case directory that a new sweep resumes.
#[cfg(target_os = "linux")]
fn die_with_parent(command: &mut Command) {
    use std::os::unix::process::CommandExt;
    let parent = std::process::id() as libc::pid_t;
    // SAFETY: the closure runs in the forked child before exec and calls only prctl(2),
    // getppid(2) and _exit(2), which are async-signal-safe; it allocates nothing.
    unsafe {
        command.pre_exec(move || {
            if libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            // the sweep died before the prctl took effect
            if libc::getppid() != parent {
                libc::_exit(1);
            }
            Ok(())
        });
    }
}

#[cfg(not(target_os = "linux"))]
fn die_with_parent(_command: &mut Command) {}

/// `DIR/sweep.lock`: one local sweep per directory at a time. A lock left by a killed sweep
/// (its process gone) is taken over.
struct Lock {
    path: PathBuf,
}

impl Lock {
    fn take(dir: &Path) -> Result<Lock> {
        let path = dir.join("sweep.lock");
        if let Ok(text) = std::fs::read_to_string(&path) {
            if let Ok(pid) = text.trim().parse::<u32>() {
                if pid != std::process::id() && alive(pid) {
                    return Err(Error::invalid(
                        path.display().to_string(),
                        format!("held by process {pid}"),
                        "one sweep per directory at a time: wait for it or stop it",
                    ));
                }
            }
        }
        layout::write_atomic(&path, std::process::id().to_string().as_bytes())?;
        Ok(Lock { path })
    }
}

impl Drop for Lock {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

/// Whether process `pid` is alive (Linux: `/proc/<pid>`; elsewhere unknown, so a lock is
/// taken over rather than blocking every later sweep).
fn alive(pid: u32) -> bool {
    if cfg!(target_os = "linux") {
        let Ok(stat) = std::fs::read_to_string(format!("/proc/{pid}/stat")) else {
            return false;
        };
        // a zombie (state Z after the command name) is no longer running
        !stat
            .rsplit_once(')')
            .is_some_and(|(_, rest)| rest.trim_start().starts_with('Z'))
    } else {
        false
    }
}
