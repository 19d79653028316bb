//! Slurm job arrays: the plan's cache misses, level by level, as successive array jobs chained
//! with `--dependency=afterok`, then a gather job that runs `gbm2d run` to produce figures and
//! report from the filled cache. Each array task runs `gbm2d run-one` on one instance and writes
//! into the shared cache with the atomic publish of `cache.rs`, so a resubmission after a partial
//! failure runs only what is still missing, and a task whose entry already exists does nothing.

use super::cost::{self, Rates};
use super::executor::{Options, Runner, levels};
use super::plan::Plan;
use super::stage::{StageKind, Status};
use crate::config::Study;
use crate::error::{Error, IoContext, Result};
use std::path::{Path, PathBuf};

/// How to write the job scripts.
#[derive(Debug, Clone)]
pub struct SbatchOptions {
    /// Slurm partition (`--partition`), if any.
    pub partition: Option<String>,
    /// CPUs per array task (`--cpus-per-task`, also `RAYON_NUM_THREADS`).
    pub cpus_per_task: u32,
    /// At most this many tasks of an array at once (`--array=…%K`).
    pub throttle: Option<u32>,
    /// Folder holding figures/ and paper/ for the gather job.
    pub out_dir: PathBuf,
    /// Shared cache directory.
    pub cache_dir: PathBuf,
}

/// The written scripts.
#[derive(Debug, Clone)]
pub struct Scripts {
    /// Folder of scripts, lists and logs.
    pub dir: PathBuf,
    /// (array script, number of tasks) per wave, in submission order.
    pub waves: Vec<(PathBuf, usize)>,
    /// Each wave's `--time` limit [min], `None` where a task has no prediction on this host.
    pub time_limits: Vec<Option<u64>>,
    /// The gather job.
    pub gather: PathBuf,
}

/// A wave's time limit is its slowest task's predicted wall time on `--cpus-per-task` threads
/// times this factor, plus [`TIME_EXTRA_MIN`]: the prediction scales from earlier runs on the
/// submitting host, which a cluster node may not match.
pub const TIME_FACTOR: f64 = 2.0;
/// Added to every wave's time limit [min] (start-up, cache verification, a slow node).
pub const TIME_EXTRA_MIN: u64 = 10;

/// `--time` value of `minutes`: `D-HH:MM:00`.
fn slurm_time(minutes: u64) -> String {
    format!(
        "{}-{:02}:{:02}:00",
        minutes / 1440,
        minutes / 60 % 24,
        minutes % 60
    )
}

fn absolute(p: &Path) -> Result<PathBuf> {
    std::path::absolute(p).at(p)
}

/// Write the array and gather scripts for the study's current cache misses.
pub fn write(
    study: &Study,
    study_text: &str,
    opts: &SbatchOptions,
    root: &Path,
) -> Result<Scripts> {
    let over = Options::over(&opts.cache_dir);
    let runner = Runner::new(study, &over);
    let (plan, statuses) = (runner.plan(), runner.resolve()?.statuses);
    let dir = absolute(&root.join("pipeline").join("slurm").join(&study.name))?;
    std::fs::create_dir_all(dir.join("logs")).at(&dir)?;
    let study_file = dir.join("study.toml");
    std::fs::write(&study_file, study_text).at(&study_file)?;
    let exe = std::env::current_exe().map_err(|e| Error::Usage {
        what: format!("cannot locate the gbm2d binary: {e}"),
    })?;
    let cache_dir = absolute(&opts.cache_dir)?;
    let out_dir = absolute(&opts.out_dir)?;
    let header = |name: &str, extra: &str| header(&study.name, opts, name, extra);
    let rates = Rates::load(&opts.cache_dir);
    let efficiency = rates.efficiency();
    let mut waves = Vec::new();
    let mut time_limits = Vec::new();
    for (k, level) in levels(plan).iter().enumerate() {
        let tasks: Vec<usize> = level
            .iter()
            .copied()
            .filter(|&i| {
                !matches!(
                    plan.instances[i].stage,
                    StageKind::Figures | StageKind::Report
                )
            })
            .filter(|&i| !matches!(statuses[i].1, Status::Hit { .. }))
            .collect();
        if tasks.is_empty() {
            continue;
        }
        let todo: Vec<&str> = tasks
            .iter()
            .map(|&i| plan.instances[i].id.as_str())
            .collect();
        let slowest = tasks
            .iter()
            .map(|&i| {
                let inst = &plan.instances[i];
                rates
                    .predict(inst.stage, cost::modelled_work(study, inst))
                    .map(|p| p.wall_seconds(opts.cpus_per_task as usize, efficiency))
            })
            .try_fold(0.0f64, |m, w| w.map(|w| m.max(w)));
        // Unknown while some stage of the wave has no measured rate yet.
        let limit = slowest.map(|w| (TIME_FACTOR * w / 60.0).ceil() as u64 + TIME_EXTRA_MIN);
        time_limits.push(limit);
        let time = limit
            .map(|m| format!("#SBATCH --time={}\n", slurm_time(m)))
            .unwrap_or_default();
        let list = dir.join(format!("wave{k}.txt"));
        std::fs::write(&list, todo.join("\n") + "\n").at(&list)?;
        let throttle = opts.throttle.map(|t| format!("%{t}")).unwrap_or_default();
        let mut s = header(
            &format!("wave{k}"),
            &format!(
                "#SBATCH --array=0-{}{throttle}\n{time}#SBATCH --output={}/logs/wave{k}-%A_%a.out\n",
                todo.len() - 1,
                dir.display()
            ),
        );
        s.push_str(&run_one_line(&list, &exe, &cache_dir, &study_file));
        let script = dir.join(format!("wave{k}.sbatch"));
        std::fs::write(&script, s).at(&script)?;
        waves.push((script, todo.len()));
    }
    let gather = write_gather(&dir, &exe, &cache_dir, &study_file, &out_dir, &header)?;
    Ok(Scripts {
        dir,
        waves,
        time_limits,
        gather,
    })
}

/// The gather job: the ordinary `run` over the filled cache, writing the outputs.
fn write_gather(
    dir: &Path,
    exe: &Path,
    cache_dir: &Path,
    study_file: &Path,
    out_dir: &Path,
    header: &dyn Fn(&str, &str) -> String,
) -> Result<PathBuf> {
    let mut g = header(
        "gather",
        &format!("#SBATCH --output={}/logs/gather-%j.out\n", dir.display()),
    );
    g.push_str(&format!(
        "exec '{}' --quiet --cache-dir '{}' run '{}' --out-dir '{}'\n",
        exe.display(),
        cache_dir.display(),
        study_file.display(),
        out_dir.display()
    ));
    let gather = dir.join("gather.sbatch");
    std::fs::write(&gather, g).at(&gather)?;
    Ok(gather)
}

/// An array task's body: the instance id on line `SLURM_ARRAY_TASK_ID + 1` of the wave's list,
/// run by `run-one`.
fn run_one_line(list: &Path, exe: &Path, cache_dir: &Path, study_file: &Path) -> String {
    format!(
        "id=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" '{}')\nexec '{}' --quiet --cache-dir '{}' run-one '{}' --instance \"$id\"\n",
        list.display(),
        exe.display(),
        cache_dir.display(),
        study_file.display()
    )
}

/// The head of every script: job name, CPUs, partition, the job's own `extra` directives, and a
/// strict shell whose rayon pool is the job's CPUs.
fn header(study: &str, opts: &SbatchOptions, name: &str, extra: &str) -> String {
    let mut h = format!(
        "#!/bin/bash\n#SBATCH --job-name=gbm2d-{study}-{name}\n#SBATCH --cpus-per-task={}\n",
        opts.cpus_per_task
    );
    if let Some(p) = &opts.partition {
        h.push_str(&format!("#SBATCH --partition={p}\n"));
    }
    h.push_str(extra);
    h.push_str("set -euo pipefail\nexport RAYON_NUM_THREADS=\"${SLURM_CPUS_PER_TASK:-1}\"\n");
    h
}

/// Submit the waves and the gather job with `sbatch --parsable`, each after the previous one
/// (`afterok`). Returns the job ids in order.
pub fn submit(s: &Scripts) -> Result<Vec<String>> {
    let mut ids: Vec<String> = Vec::new();
    for script in s
        .waves
        .iter()
        .map(|w| &w.0)
        .chain(std::iter::once(&s.gather))
    {
        let mut cmd = std::process::Command::new("sbatch");
        cmd.arg("--parsable");
        if let Some(prev) = ids.last() {
            cmd.arg(format!("--dependency=afterok:{prev}"));
        }
        let out = cmd.arg(script).output().map_err(|e| Error::Usage {
            what: format!("cannot run sbatch: {e}"),
        })?;
        if !out.status.success() {
            return Err(Error::Usage {
                what: format!(
                    "sbatch {} failed: {}",
                    script.display(),
                    String::from_utf8_lossy(&out.stderr).trim()
                ),
            });
        }
        let id = String::from_utf8_lossy(&out.stdout)
            .trim()
            .split(';')
            .next()
            .unwrap_or_default()
            .to_string();
        ids.push(id);
    }
    Ok(ids)
}

/// The plan's instance count per wave, for messages.
pub fn describe(plan: &Plan, s: &Scripts) -> String {
    let total: usize = s.waves.iter().map(|w| w.1).sum();
    let limits: Vec<String> = s
        .time_limits
        .iter()
        .map(|l| l.map_or("cluster default".to_string(), slurm_time))
        .collect();
    let mut out = format!(
        "{} of {} instances to compute in {} array job(s), then a gather job",
        total,
        plan.instances.len(),
        s.waves.len()
    );
    if !limits.is_empty() {
        out.push_str(&format!(
            "; --time per array: {} ({TIME_FACTOR}× the slowest task's predicted wall time + {TIME_EXTRA_MIN} min; `gbm2d status --cost` shows the predictions)",
            limits.join(", ")
        ));
    }
    if s.time_limits.iter().any(Option::is_none) {
        out.push_str(
            "; arrays without a prediction (no rates recorded on this host) keep the cluster's default time limit",
        );
    }
    out
}
