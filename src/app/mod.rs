//! The commands behind the binary, one file per subcommand (ripgrep's layout): each takes its
//! validated arguments and returns an [`Outcome`] — the text for stdout and whether the command
//! failed after saying why — or a typed [`Error`] (exit status 2 for bad input, 1 otherwise).
//! `main.rs` only parses, calls [`execute`], prints and exits.

pub mod cli;

mod bench;
mod gc;
mod report;
mod run;
mod sbatch;
mod status;
mod verify;

use crate::config::Study;
use crate::error::{Error, Result};
use crate::pipeline::{self, Options};
use cli::{Cli, Command};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// What a command did.
#[derive(Debug, Default)]
pub struct Outcome {
    /// Text for stdout (ends with a newline when not empty).
    pub text: String,
    /// Set when the command failed after reporting its results (a required trend not
    /// reproduced, a stale report): the one-line reason for stderr; exit status 1.
    pub failure: Option<String>,
}

impl Outcome {
    /// Add one line of stdout text.
    fn line(&mut self, s: impl std::fmt::Display) {
        let _ = writeln!(self.text, "{s}");
    }

    /// 0, or 1 for a failure.
    pub fn exit_code(&self) -> u8 {
        u8::from(self.failure.is_some())
    }
}

impl std::fmt::Display for Outcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.text)
    }
}

/// Global options every command sees.
struct Globals {
    cache_dir: PathBuf,
    quiet: bool,
    allow_cost: bool,
}

impl Globals {
    /// The cost limit of `run` and `sbatch`: none with `--allow-cost`.
    fn cost_limit(&self) -> Option<f64> {
        (!self.allow_cost).then_some(pipeline::cost::COST_LIMIT_CORE_HOURS)
    }

    /// Options for computing single instances into the cache (nothing is exported).
    fn upstream_options(&self) -> Options {
        Options {
            quiet: self.quiet,
            ..Options::over(&self.cache_dir)
        }
    }
}

/// Run the parsed command line: the worker pool first, then the command on one of its threads.
pub fn execute(cli: Cli) -> Result<Outcome> {
    if let Some(j) = cli.jobs {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        // More workers than this only oversubscribes the machine (and a huge count takes minutes
        // to spawn); results do not depend on the count.
        let most = 16 * cores;
        if !(1..=most).contains(&j) {
            return Err(Error::Usage {
                what: format!("--jobs {j}: give 1 to {most} worker threads ({cores} cores here)"),
            });
        }
        rayon::ThreadPoolBuilder::new()
            .num_threads(j)
            .build_global()
            .map_err(|e| Error::Usage {
                what: format!("--jobs {j}: {e}"),
            })?;
    }
    // Run on a pool worker: a parallel loop started from outside the pool parks and wakes the
    // calling thread each time, which cost ~10 % of a solver step (three or four loops per step).
    rayon::scope(|_| dispatch(cli))
}

fn dispatch(cli: Cli) -> Result<Outcome> {
    let g = Globals {
        cache_dir: cli
            .cache_dir
            .unwrap_or_else(|| PathBuf::from("pipeline/.cache")),
        quiet: cli.quiet,
        allow_cost: cli.allow_cost,
    };
    // Commands that compute or remove need a cache they can write; the others only read it.
    let writes = matches!(
        cli.command,
        Command::Run { .. } | Command::RunOne { .. } | Command::Gc { .. } | Command::Bench { .. }
    );
    check_cache_dir(&g.cache_dir, writes)?;
    match cli.command {
        Command::Run {
            study,
            force,
            out_dir,
        } => run::run(&g, study.as_deref(), &force, out_dir),
        Command::RunOne { study, instance } => run::run_one(&g, &study, &instance),
        Command::Status { study, json, cost } => status::status(&g, study.as_deref(), json, cost),
        Command::Gc {
            keep,
            keep_quick,
            out_dir,
        } => gc::gc(&g, &keep, keep_quick, &out_dir),
        Command::Verify { study } => verify::verify(&g, study.as_deref()),
        Command::Report {
            study,
            check,
            out_dir,
        } => report::report(&g, study.as_deref(), check, &out_dir),
        Command::Sbatch {
            study,
            partition,
            cpus_per_task,
            throttle,
            submit,
            out_dir,
        } => sbatch::sbatch(
            &g,
            study.as_deref(),
            pipeline::slurm::SbatchOptions {
                partition,
                cpus_per_task,
                throttle,
                out_dir,
                cache_dir: g.cache_dir.clone(),
            },
            submit,
        ),
        Command::Bench(args) => bench::bench(&g, args),
    }
}

/// The study file, or the embedded quick study.
fn load(study: Option<&Path>) -> Result<Study> {
    match study {
        Some(p) => Study::load(p),
        None => Ok(Study::quick()),
    }
}

/// A usage error (exit status 2) unless the cache folder can be used: it (or the folder it would
/// be made in) must be a directory, and with `write` it must take a new file.
fn check_cache_dir(dir: &Path, write: bool) -> Result<()> {
    let bad = |why: String| Error::Usage {
        what: format!("--cache-dir {}: {why}", dir.display()),
    };
    if dir.exists() && !dir.is_dir() {
        return Err(bad("exists and is not a directory".into()));
    }
    if let Some(file) = dir.ancestors().skip(1).find(|a| a.is_file()) {
        return Err(bad(format!(
            "{} is a file, not a directory",
            file.display()
        )));
    }
    if write {
        // A probe file in the folder, or in the nearest one that exists (so that a command refused
        // later for a bad study leaves no empty cache behind).
        let base = dir
            .ancestors()
            .find(|a| a.as_os_str().is_empty() || a.is_dir())
            .filter(|a| !a.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let probe = base.join(format!(".gbm2d-probe-{}.tmp", std::process::id()));
        std::fs::write(&probe, b"")
            .and_then(|()| std::fs::remove_file(&probe))
            .map_err(|e| bad(format!("not writable: {e}")))?;
    }
    Ok(())
}
