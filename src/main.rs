//! Thin binary over the library: parse → run → exit status (0 ok, 1 failure, 2 bad input).

mod cli;

use anyhow::Context as _;
use clap::Parser;
use gbm2d::analysis::trends::{Evidence, evaluate};
use gbm2d::config::Study;
use gbm2d::packing::AssembledSpecimen;
use gbm2d::pipeline::{self, Cache, Options, StageKind, Status};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

fn load(study: Option<&Path>) -> gbm2d::Result<Study> {
    match study {
        Some(p) => Study::load(p),
        None => Ok(Study::quick()),
    }
}

/// Print a line on stdout; a closed pipe (`gbm2d status --json | head -1`) ends the program
/// quietly instead of panicking.
macro_rules! say {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let mut out = std::io::stdout().lock();
        if let Err(e) = writeln!(out, $($t)*).and_then(|()| out.flush()) {
            if e.kind() == std::io::ErrorKind::BrokenPipe {
                std::process::exit(0);
            }
            return Err(anyhow::Error::new(e).context("writing to stdout"));
        }
    }};
}

/// The cost limit of `run` and `sbatch`: none with `--allow-cost`.
fn cost_limit(allow_cost: bool) -> Option<f64> {
    (!allow_cost).then_some(pipeline::cost::COST_LIMIT_CORE_HOURS)
}

/// Options for computing single instances into the cache (nothing is exported).
fn upstream_options(cache_dir: PathBuf, quiet: bool) -> Options {
    Options {
        cache_dir,
        out_root: PathBuf::from("."),
        force: Vec::new(),
        quiet,
        cost_limit_core_hours: None,
    }
}

/// A usage error (exit status 2) unless the cache folder can be used: it (or the folder it would
/// be made in) must be a directory, and with `write` it must take a new file.
fn check_cache_dir(dir: &Path, write: bool) -> gbm2d::Result<()> {
    let bad = |why: String| gbm2d::Error::Usage {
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

fn real_main(cli: cli::Cli) -> anyhow::Result<()> {
    if let Some(j) = cli.jobs {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        // More workers than this only oversubscribes the machine (and a huge count takes minutes
        // to spawn); results do not depend on the count.
        let most = 16 * cores;
        if !(1..=most).contains(&j) {
            return Err(gbm2d::Error::Usage {
                what: format!("--jobs {j}: give 1 to {most} worker threads ({cores} cores here)"),
            }
            .into());
        }
        rayon::ThreadPoolBuilder::new()
            .num_threads(j)
            .build_global()
            .context("thread pool")?;
    }
    // Run on a pool worker: a parallel loop started from outside the pool parks and wakes the
    // calling thread each time, which cost ~10 % of a solver step (three or four loops per step).
    rayon::scope(|_| run_command(cli))
}

fn run_command(cli: cli::Cli) -> anyhow::Result<()> {
    let cache_dir = cli
        .cache_dir
        .clone()
        .unwrap_or_else(|| PathBuf::from("pipeline/.cache"));
    // Commands that compute or remove need a cache they can write; the others only read it.
    let writes = matches!(
        cli.command,
        cli::Command::Run { .. }
            | cli::Command::RunOne { .. }
            | cli::Command::Gc { .. }
            | cli::Command::Bench { .. }
    );
    check_cache_dir(&cache_dir, writes)?;
    match cli.command {
        cli::Command::Run {
            study,
            force,
            out_dir,
        } => {
            let study = load(study.as_deref())?;
            let force = force
                .iter()
                .map(|f| StageKind::from_name(f))
                .collect::<gbm2d::Result<Vec<_>>>()?;
            let opts = Options {
                cache_dir,
                out_root: out_dir,
                force,
                quiet: cli.quiet,
                cost_limit_core_hours: cost_limit(cli.allow_cost),
            };
            let report = pipeline::run(&study, &opts)?;
            for c in &report.corrupt {
                pipeline::cache::warn_discarded(c);
            }
            let computed = report
                .instances
                .iter()
                .filter(|(_, s)| matches!(s, Status::Computed { .. }))
                .count();
            let hits = report
                .instances
                .iter()
                .filter(|(_, s)| matches!(s, Status::Hit { .. }))
                .count();
            if !cli.quiet {
                for (id, s) in &report.instances {
                    if matches!(s, Status::Computed { .. }) {
                        say!("{id}: {s}");
                    }
                }
            }
            // figures/<study>/ and paper/<study>/ hold what the study produces and nothing else.
            for p in &report.removed {
                say!("removed {} (not an output of this study)", p.display());
            }
            say!(
                "study {}: {computed} computed, {hits} cached; {} files written, {} removed",
                study.name,
                report.written.len(),
                report.removed.len()
            );
        }
        cli::Command::Status {
            study,
            json,
            cost: true,
        } => {
            let study = load(study.as_deref())?;
            let threads = rayon::current_num_threads();
            let (estimates, rates) =
                pipeline::cost::missing(&study, &Cache::new(&cache_dir), threads)?;
            if json {
                say!("{}", serde_json::to_string_pretty(&estimates)?);
            } else {
                say!(
                    "{}",
                    pipeline::cost::describe(&study, &estimates, &rates, threads).trim_end()
                );
            }
        }
        cli::Command::Status { study, json, .. } => {
            let study = load(study.as_deref())?;
            let st = pipeline::status(&study, &Cache::new(&cache_dir))?;
            if json {
                let v: Vec<_> = st
                    .iter()
                    .map(|(id, s)| serde_json::json!({"instance": id, "status": s}))
                    .collect();
                say!("{}", serde_json::to_string_pretty(&v)?);
            } else {
                for (id, s) in &st {
                    say!("{id}: {s}");
                }
            }
        }
        cli::Command::Gc {
            keep,
            keep_quick,
            out_dir,
        } => {
            let cache = Cache::new(&cache_dir);
            let keep_set = if keep.is_empty() && !keep_quick {
                None
            } else {
                let mut studies = keep
                    .iter()
                    .map(|p| Study::load(p))
                    .collect::<gbm2d::Result<Vec<_>>>()?;
                if keep_quick {
                    studies.push(Study::quick());
                }
                let mut set = std::collections::BTreeSet::new();
                for s in &studies {
                    for (_, st) in pipeline::status(s, &cache)? {
                        if let Status::Hit { key } = st {
                            set.insert(key);
                        }
                    }
                }
                Some(set)
            };
            let (entries, mut tmp) = cache.gc(keep_set.as_ref())?;
            for folder in ["figures", "paper"] {
                let Ok(studies) = std::fs::read_dir(out_dir.join(folder)) else {
                    continue;
                };
                for d in studies.flatten() {
                    tmp += pipeline::cache::remove_dead_export_temporaries(&d.path())?;
                }
            }
            say!("removed {entries} cache entries and {tmp} temporary files or stale locks");
        }
        cli::Command::Verify { study } => {
            let study = load(study.as_deref())?;
            let cache = Cache::new(&cache_dir);
            let fit: gbm2d::analysis::sweep::FitResult =
                pipeline::cached_json(&study, &cache, StageKind::Fit, "fit.json")?;
            let cal: gbm2d::calibration::Calibrated =
                pipeline::cached_json(&study, &cache, StageKind::Calibrate, "calibrated.json")?;
            let rows = evaluate(&fit, &Evidence::of(&cal));
            let mut failed = Vec::new();
            for r in &rows {
                let required = study.required_trends.contains(&r.id);
                say!(
                    "{:>4} {:<15} {}{}\n     paper: {}\n     measured: {}\n     measure: {}",
                    r.id,
                    r.verdict.label(),
                    r.claim,
                    if required { " [required]" } else { "" },
                    r.paper,
                    r.measured,
                    r.tolerance
                );
                if required && r.verdict != gbm2d::analysis::trends::Verdict::Reproduced {
                    failed.push(r.id.clone());
                }
            }
            if !failed.is_empty() {
                eprintln!(
                    "error: required trends not reproduced: {}",
                    failed.join(", ")
                );
                return Err(anyhow::anyhow!(Failure));
            }
        }
        cli::Command::Report {
            study,
            check,
            out_dir,
        } => {
            let study = load(study.as_deref())?;
            let outputs =
                pipeline::compute_in_memory(&study, &Cache::new(&cache_dir), StageKind::Report)?;
            let dir = out_dir.join("paper").join(&study.name);
            let mut stale = Vec::new();
            for name in ["report.md", "report.html"] {
                let fresh = &outputs[name];
                let path = dir.join(name);
                if check {
                    if std::fs::read(&path).ok().as_deref() != Some(fresh.as_slice()) {
                        stale.push(path.display().to_string());
                    }
                } else {
                    std::fs::create_dir_all(&dir)?;
                    std::fs::write(&path, fresh)?;
                    say!("wrote {}", path.display());
                }
            }
            if !stale.is_empty() {
                eprintln!(
                    "error: stale report (differs from the results): {}",
                    stale.join(", ")
                );
                return Err(anyhow::anyhow!(Failure));
            }
            if check {
                say!("report of study {} is current", study.name);
            }
        }
        cli::Command::Sbatch {
            study,
            partition,
            cpus_per_task,
            throttle,
            submit,
            out_dir,
        } => {
            let text = match &study {
                Some(p) => std::fs::read_to_string(p)
                    .with_context(|| format!("reading {}", p.display()))?,
                None => gbm2d::config::QUICK_STUDY.to_string(),
            };
            let study = load(study.as_deref())?;
            if let Some(limit) = cost_limit(cli.allow_cost) {
                pipeline::cost::guard(&study, &Cache::new(&cache_dir), limit)?;
            }
            // Found now, not by the gather job after the whole study has computed.
            pipeline::check_output_folders(&study, &out_dir)?;
            let opts = pipeline::slurm::SbatchOptions {
                partition,
                cpus_per_task,
                throttle,
                out_dir,
                cache_dir,
            };
            let scripts = pipeline::slurm::write(&study, &text, &opts, Path::new("."))?;
            say!(
                "{}: {}",
                scripts.dir.display(),
                pipeline::slurm::describe(&gbm2d::pipeline::Plan::new(&study), &scripts)
            );
            if submit {
                let ids = pipeline::slurm::submit(&scripts)?;
                say!("submitted jobs {}", ids.join(" "));
            }
        }
        cli::Command::RunOne { study, instance } => {
            let study = Study::load(&study)?;
            let opts = upstream_options(cache_dir, cli.quiet);
            let s = pipeline::run_instance(&study, &opts, &instance)?;
            say!("{instance}: {s}");
        }
        cli::Command::Bench {
            balls,
            steps,
            warmup,
            final_strain,
            json,
            study,
            ucs,
            approach_velocity,
            approach_until_mpa,
        } => {
            if approach_velocity.is_some() && !ucs {
                return Err(gbm2d::Error::Usage {
                    what: "bench: --approach-velocity needs --ucs".into(),
                }
                .into());
            }
            let studied = match study {
                None => None,
                Some(path) => {
                    let study = Study::load(&path)?;
                    let opts = upstream_options(cache_dir.clone(), cli.quiet);
                    let id = "assemble/ucs-R1.00-th000/r0";
                    let dir = pipeline::run_with_upstream(&study, &opts, id)?;
                    let file = dir.join("specimen.json");
                    let spec: AssembledSpecimen = serde_json::from_slice(
                        &std::fs::read(&file).with_context(|| file.display().to_string())?,
                    )
                    .with_context(|| format!("{}: not an assembled specimen", file.display()))?;
                    Some((study, spec))
                }
            };
            if ucs {
                let Some((mut study, spec)) = studied else {
                    return Err(gbm2d::Error::Usage {
                        what: "bench: --ucs needs --study FILE".into(),
                    }
                    .into());
                };
                if let (Some(v), Some(mpa)) = (approach_velocity, approach_until_mpa) {
                    study.loading.approach = Some(gbm2d::bench::approach(v, mpa, &spec)?);
                }
                let bar = if cli.quiet {
                    indicatif::ProgressBar::hidden()
                } else {
                    indicatif::ProgressBar::new_spinner()
                };
                let r = gbm2d::bench::ucs(&study, &spec, &bar)?;
                bar.finish_and_clear();
                if json {
                    say!("{}", serde_json::to_string(&r)?);
                } else {
                    say!(
                        "UCS test, {} balls, {} threads: {} steps in {:.1} s ({:.3} ms/step, {} rebuilds), peak {:.2} MPa at strain {:.5}, stop {:?}",
                        r.balls,
                        r.threads,
                        r.steps,
                        r.wall_s,
                        r.ms_per_step,
                        r.rebuilds,
                        r.peak_stress_mpa,
                        r.peak_strain,
                        r.stop
                    );
                }
                return Ok(());
            }
            let mut b = match studied {
                None => {
                    let balls = usize::try_from(balls).expect("--balls is at most 1e6");
                    gbm2d::bench::specimen_cached(&Study::quick(), balls, &Cache::new(&cache_dir))?
                }
                Some((study, spec)) => gbm2d::bench::loaded(&study, &spec),
            };
            let loading = gbm2d::bench::Loading {
                warmup,
                steps,
                final_axial_strain: final_strain,
            };
            let r = gbm2d::bench::run(&mut b, &loading)?;
            if !r.through_peak {
                eprintln!(
                    "warning: the timed window did not go through the peak (peak at step {}, final/peak stress {:.2}); raise --final-strain",
                    r.peak_step,
                    r.final_stress_mpa / r.peak_stress_mpa
                );
            }
            if json {
                say!("{}", serde_json::to_string(&r)?);
            } else {
                let shares: Vec<String> = r
                    .phase_share
                    .iter()
                    .map(|(k, v)| format!("{k} {:.0}%", v * 100.0))
                    .collect();
                say!(
                    "{} balls, {} contacts (FJ {}, SJ {}, linear {} touching + {} apart), {} threads: {:.1} M contact-steps/s ({} steps in {:.1} s, {} rebuilds; {})",
                    r.balls,
                    r.contacts,
                    r.contacts_by_law[0],
                    r.contacts_by_law[1],
                    r.contacts_by_law[2],
                    r.contacts_by_law[3],
                    r.threads,
                    r.contact_steps_per_s * 1e-6,
                    r.steps,
                    r.wall_s,
                    r.rebuilds,
                    shares.join(", ")
                );
            }
        }
    }
    Ok(())
}

/// A failure already reported on stderr (exit status 1, no further message).
#[derive(Debug)]
struct Failure;

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("failed")
    }
}

impl std::error::Error for Failure {}

fn main() -> ExitCode {
    let cli = cli::Cli::parse();
    match real_main(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if e.is::<Failure>() => ExitCode::from(1),
        Err(e) => {
            let user = e
                .downcast_ref::<gbm2d::Error>()
                .is_some_and(gbm2d::Error::is_user_error);
            eprintln!("error: {e}");
            ExitCode::from(if user { 2 } else { 1 })
        }
    }
}
