//! The executor: walks the plan level by level (every instance of a level has all its upstream
//! instances in earlier levels), runs the instances of a level concurrently with rayon, and copies
//! the figures and report outputs into `figures/<study>/` and `paper/<study>/`.

use super::cache::{Cache, Entry};
use super::cost;
use super::key::{FORMAT, KeyRecord, explain};
use super::plan::Plan;
use super::stage::{Context, Input, StageKind, Status};
use crate::config::Study;
use crate::error::{Error, IoContext, Result};
use crate::solver::meter;
use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// How to run.
#[derive(Debug, Clone)]
pub struct Options {
    /// Cache root.
    pub cache_dir: PathBuf,
    /// Where `figures/` and `paper/` live.
    pub out_root: PathBuf,
    /// Stages to recompute even when cached.
    pub force: Vec<StageKind>,
    /// No progress bars.
    pub quiet: bool,
    /// Refuse a run whose missing instances are predicted to take more core-hours than this
    /// ([`super::cost::guard`]); `None` runs whatever it costs (`--allow-cost`).
    pub cost_limit_core_hours: Option<f64>,
}

/// What a run did.
#[derive(Debug, Clone, serde::Serialize)]
pub struct RunReport {
    /// (instance id, status) in plan order.
    pub instances: Vec<(String, Status)>,
    /// Damaged entries found, discarded and recomputed.
    pub corrupt: Vec<String>,
    /// Files written into figures/ or paper/.
    pub written: Vec<PathBuf>,
    /// Files removed from figures/ or paper/ (no longer produced).
    pub removed: Vec<PathBuf>,
}

/// How cached JSON numbers are read back: exactly (serde_json's `float_roundtrip`; its default
/// parser is off by one ulp for ~10 % of the numbers in a specimen file).
const JSON_FLOATS: &str = "serde_json float_roundtrip";

/// The `environment` of every key record (the bench's synthetic specimens' too).
pub(crate) fn environment() -> BTreeMap<String, String> {
    BTreeMap::from([
        ("rng".to_string(), crate::rng::RNG_CRATES.to_string()),
        ("json_floats".to_string(), JSON_FLOATS.to_string()),
    ])
}

fn record(plan: &Plan, i: usize, digests: &[Option<String>]) -> KeyRecord {
    let inst = &plan.instances[i];
    KeyRecord {
        format: FORMAT,
        stage: inst.stage.name().to_string(),
        stage_version: inst.stage.version(),
        instance: inst.id.clone(),
        params: inst.params.clone(),
        upstream: inst
            .deps
            .iter()
            .map(|&d| {
                (
                    plan.instances[d].id.clone(),
                    digests[d].clone().unwrap_or_default(),
                )
            })
            .collect(),
        environment: environment(),
    }
}

/// What running one instance gave: its status, its entry, and a damaged entry it replaced.
type Outcome = (Status, Option<Entry>, Option<String>);

/// Instance indices grouped by depth: every instance's upstream lies in earlier groups.
pub fn levels(plan: &Plan) -> Vec<Vec<usize>> {
    let mut depth = vec![0usize; plan.instances.len()];
    for (i, inst) in plan.instances.iter().enumerate() {
        depth[i] = inst.deps.iter().map(|&d| depth[d] + 1).max().unwrap_or(0);
    }
    let max = depth.iter().copied().max().unwrap_or(0);
    (0..=max)
        .map(|l| (0..depth.len()).filter(|&i| depth[i] == l).collect())
        .collect()
}

/// Hit or miss (with reasons) for every instance, without computing anything.
pub fn status(study: &Study, cache: &Cache) -> Result<Vec<(String, Status)>> {
    Ok(resolve(study, cache)?.1)
}

/// The plan, each instance's status, and the entry directory of every hit.
#[allow(clippy::type_complexity)]
pub fn resolve(
    study: &Study,
    cache: &Cache,
) -> Result<(Plan, Vec<(String, Status)>, Vec<Option<PathBuf>>)> {
    let plan = Plan::new(study);
    let n = plan.instances.len();
    let mut dirs: Vec<Option<PathBuf>> = vec![None; n];
    let mut digests: Vec<Option<String>> = vec![None; n];
    let mut out: Vec<Option<Status>> = vec![None; n];
    for level in levels(&plan) {
        for i in level {
            let inst = &plan.instances[i];
            if let Some(&d) = inst.deps.iter().find(|&&d| digests[d].is_none()) {
                out[i] = Some(Status::Pending {
                    upstream: plan.instances[d].id.clone(),
                });
                continue;
            }
            let rec = record(&plan, i, &digests);
            let key = rec.key();
            match cache.lookup(inst.stage.name(), &key) {
                Ok(Some(e)) => {
                    digests[i] = Some(e.manifest.output_digest);
                    dirs[i] = Some(e.dir);
                    out[i] = Some(Status::Hit { key });
                }
                other => {
                    let mut reasons =
                        match cache.last_record(&study.name, inst.stage.name(), &inst.id) {
                            Some(old) if old.key() != key => explain(&old, &rec),
                            Some(_) => vec!["entry missing from the cache".into()],
                            None => vec!["never computed".into()],
                        };
                    if let Err(e) = other {
                        reasons.insert(0, format!("damaged entry ({e})"));
                    }
                    out[i] = Some(Status::Miss { key, reasons });
                }
            }
        }
    }
    let statuses = plan
        .instances
        .iter()
        .map(|i| i.id.clone())
        .zip(out.into_iter().map(|s| s.expect("every instance visited")))
        .collect();
    Ok((plan, statuses, dirs))
}

/// The run's progress bars (hidden with `--quiet`) and its overall bar over `n` instances.
fn run_progress(study: &Study, opts: &Options, n: usize) -> (MultiProgress, ProgressBar) {
    let progress = if opts.quiet {
        MultiProgress::with_draw_target(ProgressDrawTarget::hidden())
    } else {
        MultiProgress::new()
    };
    let overall = progress.add(ProgressBar::new(n as u64));
    overall.set_style(
        ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} instances {msg}")
            .expect("valid template")
            .progress_chars("=> "),
    );
    overall.set_prefix(format!("gbm2d run {}", study.name));
    (progress, overall)
}

/// Run a study: compute every cache miss of the implemented stages, then export outputs.
pub fn run(study: &Study, opts: &Options) -> Result<RunReport> {
    super::footprint::preflight(study)?;
    let plan = Plan::new(study);
    let cache = Cache::new(&opts.cache_dir);
    if let Some(limit) = opts.cost_limit_core_hours
        && super::cost::may_exceed(study, limit)
    {
        let (plan, statuses, _) = resolve(study, &cache)?;
        super::cost::guard(study, &plan, &statuses, limit)?;
    }
    // Found now, not after the whole study has computed.
    check_output_folders(study, &opts.out_root)?;
    cache.remove_orphans()?;
    let recorder = Recorder::start();
    let n = plan.instances.len();
    let (progress, overall) = run_progress(study, opts, n);
    let mut digests: Vec<Option<String>> = vec![None; n];
    let mut dirs: Vec<Option<PathBuf>> = vec![None; n];
    let mut statuses: Vec<Option<Status>> = vec![None; n];
    let mut corrupt = Vec::new();
    // A level's instances go in groups of as many as there are threads. Rayon lets a thread that
    // waits inside one instance's parallel loop steal another instance, so a whole level at once
    // would start nearly all its instances nested in one another and finish them together at the
    // end (nothing cached until then, memory for all of them, an interrupt losing all the work);
    // in groups they finish, and are cached, a few at a time.
    let group = rayon::current_num_threads().max(1);
    for batch in levels(&plan).iter().flat_map(|l| l.chunks(group)) {
        let results: Vec<(usize, Result<Outcome>)> = batch
            .par_iter()
            .map(|&i| {
                (
                    i,
                    run_one(study, &plan, i, &cache, &digests, &dirs, opts, &progress),
                )
            })
            .collect();
        for (i, r) in results {
            let (status, entry, damaged) = r?;
            if let Some(d) = damaged {
                corrupt.push(d);
            }
            if let Some(e) = entry {
                digests[i] = Some(e.manifest.output_digest.clone());
                dirs[i] = Some(e.dir);
            }
            statuses[i] = Some(status);
            overall.inc(1);
        }
    }
    overall.finish_and_clear();
    let statuses: Vec<Status> = statuses.into_iter().map(|s| s.expect("visited")).collect();
    recorder.finish(study, &plan, &statuses, &cache)?;
    let mut written = Vec::new();
    let mut removed = Vec::new();
    for (stage, folder) in EXPORTS {
        if let Some(i) = plan.instances.iter().position(|x| x.stage == stage)
            && let Some(dir) = &dirs[i]
        {
            let dest = opts.out_root.join(folder).join(&study.name);
            export(dir, &dest, &mut written, &mut removed)?;
        }
    }
    Ok(RunReport {
        instances: plan
            .instances
            .iter()
            .map(|x| x.id.clone())
            .zip(statuses)
            .collect(),
        corrupt,
        written,
        removed,
    })
}

#[allow(clippy::too_many_arguments)]
fn run_one(
    study: &Study,
    plan: &Plan,
    i: usize,
    cache: &Cache,
    digests: &[Option<String>],
    dirs: &[Option<PathBuf>],
    opts: &Options,
    progress: &MultiProgress,
) -> Result<Outcome> {
    let inst = &plan.instances[i];
    let rec = record(plan, i, digests);
    let key = rec.key();
    let stage = inst.stage.name();
    let forced = opts.force.contains(&inst.stage);
    let mut damaged = None;
    let mut check = |cache: &Cache| cache.lookup_or_discard(stage, &key, &mut damaged);
    if !forced && let Some(e) = check(cache)? {
        cache.set_last_record(&study.name, &rec)?;
        return Ok((Status::Hit { key }, Some(e), damaged));
    }
    let _lock = cache.lock(&key, |path| {
        progress.suspend(|| {
            eprintln!(
                "{}: waiting for another gbm2d process computing the same entry (holds {})",
                inst.id,
                path.display()
            )
        })
    })?;
    if !forced && let Some(e) = check(cache)? {
        cache.set_last_record(&study.name, &rec)?;
        return Ok((Status::Hit { key }, Some(e), damaged));
    }
    let inputs: Vec<Input> = inst
        .deps
        .iter()
        .map(|&d| Input {
            instance: &plan.instances[d],
            dir: dirs[d].clone().expect("upstream has an entry"),
        })
        .collect();
    let bar = progress.add(ProgressBar::new_spinner());
    bar.set_message(inst.id.clone());
    bar.enable_steady_tick(std::time::Duration::from_millis(250));
    let ctx = Context {
        instance: inst,
        inputs,
        progress,
    };
    let t0 = Instant::now();
    let outputs = meter::charged(cost::account(inst.stage), || inst.stage.run(&ctx))?;
    let seconds = t0.elapsed().as_secs_f64();
    bar.finish_and_clear();
    let entry = match check(cache)? {
        // Forced recompute of an existing entry: keep it, but say if the bytes differ.
        Some(existing) => {
            let fresh: BTreeMap<String, String> = outputs
                .iter()
                .map(|(k, v)| (k.clone(), super::key::hex_digest(v)))
                .collect();
            if fresh != existing.manifest.outputs {
                return Err(Error::Output {
                    file: existing.dir.display().to_string(),
                    what: format!(
                        "{} recomputed different bytes for the same key: the stage is not deterministic",
                        inst.id
                    ),
                });
            }
            existing
        }
        None => cache.publish(&rec, &outputs, seconds)?,
    };
    cache.set_last_record(&study.name, &rec)?;
    Ok((Status::Computed { key, seconds }, Some(entry), damaged))
}

/// Adds what a run computed to the host's rates ([`cost::Rates`]): CPU time, wall time, and per
/// stage the modelled and metered work of the instances it computed.
struct Recorder {
    started: Instant,
    cpu: Option<f64>,
    meter: [u64; meter::ACCOUNTS],
}

impl Recorder {
    fn start() -> Recorder {
        Recorder {
            started: Instant::now(),
            cpu: cost::process_cpu_seconds(),
            meter: meter::totals(),
        }
    }

    fn finish(self, study: &Study, plan: &Plan, statuses: &[Status], cache: &Cache) -> Result<()> {
        let wall_seconds = self.started.elapsed().as_secs_f64();
        let threads = rayon::current_num_threads();
        let meter = meter::totals();
        let mut run = cost::RunWork {
            cpu_seconds: match (self.cpu, cost::process_cpu_seconds()) {
                (Some(a), Some(b)) => b - a,
                _ => wall_seconds * threads as f64,
            },
            wall_seconds,
            threads,
            stages: BTreeMap::new(),
        };
        for (inst, status) in plan.instances.iter().zip(statuses) {
            let Status::Computed { seconds, .. } = status else {
                continue;
            };
            let w = run.stages.entry(inst.stage.name().to_string()).or_default();
            w.instances += 1;
            w.modelled += cost::modelled_work(study, inst).unwrap_or(0.0);
            w.wall_seconds += seconds;
            let a = cost::account(inst.stage);
            w.measured = meter[a] - self.meter[a];
        }
        if run.stages.is_empty() {
            return Ok(());
        }
        cost::Rates::add_run(cache.root(), &run)
    }
}

/// Which stage's outputs are exported into which folder of the out-dir.
const EXPORTS: [(StageKind, &str); 2] = [
    (StageKind::Figures, "figures"),
    (StageKind::Report, "paper"),
];

/// Make sure `figures/<study>/` and `paper/<study>/` under `out_root` exist and take new files (a
/// usage error naming the folder if not).
pub fn check_output_folders(study: &Study, out_root: &Path) -> Result<()> {
    for folder in EXPORTS.map(|e| e.1) {
        writable(&out_root.join(folder).join(&study.name))?;
    }
    Ok(())
}

/// Make sure `dest` exists and takes a new file (a usage error naming it if not).
fn writable(dest: &Path) -> Result<()> {
    let probe = dest.join(format!(".probe-{}.tmp", super::cache::unique()));
    std::fs::create_dir_all(dest)
        .and_then(|()| std::fs::write(&probe, b""))
        .and_then(|()| std::fs::remove_file(&probe))
        .map_err(|e| Error::Usage {
            what: format!("output folder {} is not writable: {e}", dest.display()),
        })
}

/// Copy an entry's outputs into `dest`, writing only files whose bytes differ and removing files
/// that the entry no longer produces (these folders hold generated files only).
fn export(
    entry: &Path,
    dest: &Path,
    written: &mut Vec<PathBuf>,
    removed: &mut Vec<PathBuf>,
) -> Result<()> {
    std::fs::create_dir_all(dest).at(dest)?;
    // What a killed or failed export left (a full disk, a file-size limit).
    super::cache::remove_dead_export_temporaries(dest)?;
    let manifest: super::cache::Manifest =
        serde_json::from_slice(&std::fs::read(entry.join(super::cache::MANIFEST)).at(entry)?)
            .map_err(|e| Error::CorruptEntry {
                path: entry.to_path_buf(),
                why: e.to_string(),
            })?;
    for name in manifest.outputs.keys() {
        let bytes = std::fs::read(entry.join(name)).at(entry.join(name))?;
        let target = dest.join(name);
        if std::fs::read(&target).ok().as_deref() != Some(bytes.as_slice()) {
            // A temporary name of this process alone: runs sharing an out-dir never write or
            // rename one another's temporaries.
            let tmp = dest.join(format!(".{name}-{}.tmp", super::cache::unique()));
            std::fs::write(&tmp, &bytes).at(&tmp)?;
            std::fs::rename(&tmp, &target).at(&target)?;
            written.push(target);
        }
    }
    let mut stale = Vec::new();
    for e in std::fs::read_dir(dest).at(dest)? {
        let p = e.at(dest)?.path();
        let name = p
            .file_name()
            .and_then(|s| s.to_str())
            .unwrap_or_default()
            .to_string();
        // Hidden files are other runs' temporaries (or not ours): never stale.
        if p.is_file() && !name.starts_with('.') && !manifest.outputs.contains_key(&name) {
            stale.push(p);
        }
    }
    stale.sort();
    for p in stale {
        match std::fs::remove_file(&p) {
            Ok(()) => removed.push(p),
            // A concurrent run removed it first.
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(e).at(&p),
        }
    }
    Ok(())
}

/// An artifact of the study's single instance of `stage`, from the cache (a usage error naming
/// the instance if it is not cached yet).
pub fn cached<T: serde::de::DeserializeOwned>(
    study: &Study,
    cache: &Cache,
    stage: StageKind,
    artifact: &super::artifact::Artifact<T>,
) -> Result<T> {
    let (plan, _, dirs) = resolve(study, cache)?;
    let i = plan.single(stage)?;
    let dir = dirs[i].as_ref().ok_or_else(|| Error::Usage {
        what: format!(
            "{} is not in the cache; run `gbm2d run` first",
            plan.instances[i].id
        ),
    })?;
    let path = dir.join(artifact.file);
    serde_json::from_slice(&std::fs::read(&path).at(&path)?).map_err(|e| Error::CorruptEntry {
        path,
        why: e.to_string(),
    })
}

/// Compute the single instance of `stage` from cached upstream entries, in memory (nothing is
/// published). Fails if an upstream instance is not cached yet.
pub fn compute_in_memory(
    study: &Study,
    cache: &Cache,
    stage: StageKind,
) -> Result<super::cache::Outputs> {
    let (plan, statuses, dirs) = resolve(study, cache)?;
    let i = plan.single(stage)?;
    let inst = &plan.instances[i];
    let mut inputs = Vec::new();
    for &d in &inst.deps {
        let dir = dirs[d].clone().ok_or_else(|| Error::Usage {
            what: format!(
                "{} is not in the cache ({}); run `gbm2d run` first",
                plan.instances[d].id,
                match &statuses[d].1 {
                    Status::Miss { reasons, .. } => reasons.join("; "),
                    Status::Pending { upstream } => format!("waits for {upstream}"),
                    _ => "not computed".into(),
                }
            ),
        })?;
        inputs.push(Input {
            instance: &plan.instances[d],
            dir,
        });
    }
    let progress = MultiProgress::with_draw_target(ProgressDrawTarget::hidden());
    let ctx = Context {
        instance: inst,
        inputs,
        progress: &progress,
    };
    inst.stage.run(&ctx)
}

/// Compute one instance by id (a Slurm array task): its upstream must be cached; a cached instance
/// is left alone. Same lock and atomic publish as `run`.
pub fn run_instance(study: &Study, opts: &Options, id: &str) -> Result<Status> {
    super::footprint::preflight(study)?;
    let cache = Cache::new(&opts.cache_dir);
    let (plan, statuses, dirs) = resolve(study, &cache)?;
    let i = plan.find(id).ok_or_else(|| Error::Usage {
        what: format!("no instance {id:?} in study {}", study.name),
    })?;
    let mut digests: Vec<Option<String>> = vec![None; plan.instances.len()];
    for &d in &plan.instances[i].deps {
        let dir = dirs[d].as_ref().ok_or_else(|| Error::Usage {
            what: format!(
                "{id}: upstream {} is not cached ({})",
                plan.instances[d].id, statuses[d].1
            ),
        })?;
        let m: super::cache::Manifest =
            serde_json::from_slice(&std::fs::read(dir.join(super::cache::MANIFEST)).at(dir)?)
                .map_err(|e| Error::CorruptEntry {
                    path: dir.clone(),
                    why: e.to_string(),
                })?;
        digests[d] = Some(m.output_digest);
    }
    let progress = if opts.quiet {
        MultiProgress::with_draw_target(ProgressDrawTarget::hidden())
    } else {
        MultiProgress::new()
    };
    let recorder = Recorder::start();
    let (status, _, damaged) = run_one(study, &plan, i, &cache, &digests, &dirs, opts, &progress)?;
    let mut statuses: Vec<Status> = statuses.into_iter().map(|(_, s)| s).collect();
    statuses[i] = status.clone();
    recorder.finish(study, &plan, &statuses, &cache)?;
    if let Some(d) = damaged {
        super::cache::warn_discarded(&d);
    }
    Ok(status)
}

/// Compute one instance by id and, first, every instance it depends on (cached ones are left
/// alone). Returns the instance's cache directory.
pub fn run_with_upstream(study: &Study, opts: &Options, id: &str) -> Result<PathBuf> {
    let plan = Plan::new(study);
    let target = plan.find(id).ok_or_else(|| Error::Usage {
        what: format!("no instance {id:?} in study {}", study.name),
    })?;
    let mut needed = vec![false; plan.instances.len()];
    let mut todo = vec![target];
    while let Some(k) = todo.pop() {
        if !needed[k] {
            needed[k] = true;
            todo.extend(&plan.instances[k].deps);
        }
    }
    // Dependencies come before their dependants in the plan.
    for (inst, _) in plan.instances.iter().zip(&needed).filter(|(_, n)| **n) {
        run_instance(study, opts, &inst.id)?;
    }
    let (_, _, dirs) = resolve(study, &Cache::new(&opts.cache_dir))?;
    dirs[target].clone().ok_or_else(|| Error::Usage {
        what: format!("{id} was computed but is not in the cache"),
    })
}
