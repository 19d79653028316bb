//! The executor: a [`Runner`] holds a study's plan over a cache and is the one way in. It looks
//! instances up without computing ([`Runner::resolve`]), walks the plan level by level (every
//! instance of a level has all its upstream instances in earlier levels) computing the misses of
//! a level concurrently with rayon ([`Runner::run`], or only what one instance needs:
//! [`Runner::run_with_upstream`]; one instance alone for a Slurm task: [`Runner::run_instance`]),
//! reads cached artifacts ([`Runner::load`], [`Runner::compute_in_memory`]), and copies the
//! figures and report outputs into `figures/<study>/` and `paper/<study>/`.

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

impl Options {
    /// Quiet options over `cache_dir` for computing instances into the cache and reading them
    /// (nothing forced, no cost limit; exports, if any, go under the current directory).
    pub fn over(cache_dir: impl Into<PathBuf>) -> Options {
        Options {
            cache_dir: cache_dir.into(),
            out_root: PathBuf::from("."),
            force: Vec::new(),
            quiet: true,
            cost_limit_core_hours: None,
        }
    }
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

/// The `environment` of every key record.
fn environment() -> BTreeMap<String, String> {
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

/// What the cache holds of each instance of a plan, indexed as [`Plan::instances`].
#[derive(Debug, Clone)]
pub struct Resolved {
    /// (instance id, status) in plan order.
    pub statuses: Vec<(String, Status)>,
    /// The entry directory of every instance the cache holds.
    pub dirs: Vec<Option<PathBuf>>,
    /// The output digest of every instance the cache holds (what its dependants' keys hash).
    digests: Vec<Option<String>>,
}

/// What a walk over (part of) the plan found and computed.
struct Walk {
    statuses: Vec<Option<Status>>,
    digests: Vec<Option<String>>,
    dirs: Vec<Option<PathBuf>>,
    corrupt: Vec<String>,
}

/// A study's plan over a cache, with the options of a run: the executor's one way in.
pub struct Runner<'a> {
    study: &'a Study,
    opts: &'a Options,
    plan: Plan,
    cache: Cache,
}

impl<'a> Runner<'a> {
    /// The plan of `study` over the cache of `opts` (nothing is looked up yet).
    pub fn new(study: &'a Study, opts: &'a Options) -> Runner<'a> {
        Runner {
            study,
            opts,
            plan: Plan::new(study),
            cache: Cache::new(&opts.cache_dir),
        }
    }

    /// The study's plan.
    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    /// Index of the instance `id` (a usage error naming the study if it has none).
    fn find(&self, id: &str) -> Result<usize> {
        self.plan.find(id).ok_or_else(|| Error::Usage {
            what: format!("no instance {id:?} in study {}", self.study.name),
        })
    }

    /// Hit or miss (with reasons) for every instance, and the entry of every hit, without
    /// computing anything.
    pub fn resolve(&self) -> Result<Resolved> {
        let (plan, cache) = (&self.plan, &self.cache);
        let n = plan.instances.len();
        let mut dirs: Vec<Option<PathBuf>> = vec![None; n];
        let mut digests: Vec<Option<String>> = vec![None; n];
        let mut out: Vec<Option<Status>> = vec![None; n];
        for level in levels(plan) {
            for i in level {
                let inst = &plan.instances[i];
                if let Some(&d) = inst.deps.iter().find(|&&d| digests[d].is_none()) {
                    out[i] = Some(Status::Pending {
                        upstream: plan.instances[d].id.clone(),
                    });
                    continue;
                }
                let rec = record(plan, i, &digests);
                let key = rec.key();
                match cache.lookup(inst.stage.name(), &key) {
                    Ok(Some(e)) => {
                        digests[i] = Some(e.manifest.output_digest);
                        dirs[i] = Some(e.dir);
                        out[i] = Some(Status::Hit { key });
                    }
                    other => {
                        let mut reasons = match cache.last_record(
                            &self.study.name,
                            inst.stage.name(),
                            &inst.id,
                        ) {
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
        Ok(Resolved {
            statuses,
            dirs,
            digests,
        })
    }

    /// Compute every cache miss of the study, then export its figures and report.
    pub fn run(&self) -> Result<RunReport> {
        super::footprint::preflight(self.study)?;
        if let Some(limit) = self.opts.cost_limit_core_hours
            && super::cost::may_exceed(self.study, limit)
        {
            super::cost::guard(self.study, &self.plan, &self.resolve()?.statuses, limit)?;
        }
        // Found now, not after the whole study has computed.
        check_output_folders(self.study, &self.opts.out_root)?;
        self.cache.remove_orphans()?;
        let walk = self.walk(&vec![true; self.plan.instances.len()])?;
        let mut written = Vec::new();
        let mut removed = Vec::new();
        for (stage, folder) in EXPORTS {
            if let Some(i) = self.plan.instances.iter().position(|x| x.stage == stage)
                && let Some(dir) = &walk.dirs[i]
            {
                let dest = self.opts.out_root.join(folder).join(&self.study.name);
                export(dir, &dest, &mut written, &mut removed)?;
            }
        }
        Ok(RunReport {
            instances: self
                .plan
                .instances
                .iter()
                .map(|x| x.id.clone())
                .zip(walk.statuses.into_iter().map(|s| s.expect("visited")))
                .collect(),
            corrupt: walk.corrupt,
            written,
            removed,
        })
    }

    /// Compute one instance by id and, first, every instance it depends on (cached ones are
    /// left alone). Returns the instance's cache directory.
    pub fn run_with_upstream(&self, id: &str) -> Result<PathBuf> {
        super::footprint::preflight(self.study)?;
        let target = self.find(id)?;
        let mut needed = vec![false; self.plan.instances.len()];
        let mut todo = vec![target];
        while let Some(k) = todo.pop() {
            if !needed[k] {
                needed[k] = true;
                todo.extend(&self.plan.instances[k].deps);
            }
        }
        let walk = self.walk(&needed)?;
        for d in &walk.corrupt {
            super::cache::warn_discarded(d);
        }
        Ok(walk.dirs[target]
            .clone()
            .expect("a walked instance has an entry"))
    }

    /// Compute one instance by id (a Slurm array task): its upstream must be cached; a cached
    /// instance is left alone. Same lock and atomic publish as [`Runner::run`].
    pub fn run_instance(&self, id: &str) -> Result<Status> {
        super::footprint::preflight(self.study)?;
        let i = self.find(id)?;
        let resolved = self.resolve()?;
        if let Some(&d) = self.plan.instances[i]
            .deps
            .iter()
            .find(|&&d| resolved.dirs[d].is_none())
        {
            return Err(Error::Usage {
                what: format!(
                    "{id}: upstream {} is not cached ({})",
                    self.plan.instances[d].id, resolved.statuses[d].1
                ),
            });
        }
        let recorder = Recorder::start();
        let progress = self.progress();
        let (status, _, damaged) = self.compute(i, &resolved.digests, &resolved.dirs, &progress)?;
        recorder.finish(self, &[(i, &status)])?;
        if let Some(d) = damaged {
            super::cache::warn_discarded(&d);
        }
        Ok(status)
    }

    /// An artifact of the study's single instance of `stage`, from the cache (a usage error
    /// naming the instance if it is not cached yet).
    pub fn load<T: serde::de::DeserializeOwned>(
        &self,
        stage: StageKind,
        artifact: &super::artifact::Artifact<T>,
    ) -> Result<T> {
        let resolved = self.resolve()?;
        let i = self.plan.single(stage)?;
        let dir = resolved.dirs[i].as_ref().ok_or_else(|| Error::Usage {
            what: format!(
                "{} is not in the cache; run `gbm2d run` first",
                self.plan.instances[i].id
            ),
        })?;
        artifact.read_from(dir)
    }

    /// Compute the single instance of `stage` from cached upstream entries, in memory (nothing
    /// is published). Fails if an upstream instance is not cached yet.
    pub fn compute_in_memory(&self, stage: StageKind) -> Result<super::cache::Outputs> {
        let resolved = self.resolve()?;
        let i = self.plan.single(stage)?;
        let inst = &self.plan.instances[i];
        let mut inputs = Vec::new();
        for &d in &inst.deps {
            let dir = resolved.dirs[d].clone().ok_or_else(|| Error::Usage {
                what: format!(
                    "{} is not in the cache ({}); run `gbm2d run` first",
                    self.plan.instances[d].id,
                    match &resolved.statuses[d].1 {
                        Status::Miss { reasons, .. } => reasons.join("; "),
                        Status::Pending { upstream } => format!("waits for {upstream}"),
                        _ => "not computed".into(),
                    }
                ),
            })?;
            inputs.push(Input {
                instance: &self.plan.instances[d],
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

    /// The run's progress bars (hidden with `--quiet`).
    fn progress(&self) -> MultiProgress {
        if self.opts.quiet {
            MultiProgress::with_draw_target(ProgressDrawTarget::hidden())
        } else {
            MultiProgress::new()
        }
    }

    /// Look up, or compute, every `needed` instance level by level (the needed set must hold
    /// each needed instance's upstream), and add what was computed to the host's rates.
    fn walk(&self, needed: &[bool]) -> Result<Walk> {
        let recorder = Recorder::start();
        let n = self.plan.instances.len();
        let progress = self.progress();
        let overall = progress.add(ProgressBar::new(
            needed.iter().filter(|&&x| x).count() as u64
        ));
        overall.set_style(
            ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} instances {msg}")
                .expect("valid template")
                .progress_chars("=> "),
        );
        overall.set_prefix(format!("gbm2d run {}", self.study.name));
        let mut w = Walk {
            statuses: vec![None; n],
            digests: vec![None; n],
            dirs: vec![None; n],
            corrupt: Vec::new(),
        };
        // A level's instances go in groups of as many as there are threads. Rayon lets a thread
        // that waits inside one instance's parallel loop steal another instance, so a whole level
        // at once would start nearly all its instances nested in one another and finish them
        // together at the end (nothing cached until then, memory for all of them, an interrupt
        // losing all the work); in groups they finish, and are cached, a few at a time.
        let group = rayon::current_num_threads().max(1);
        let todo: Vec<Vec<usize>> = levels(&self.plan)
            .into_iter()
            .map(|l| l.into_iter().filter(|&i| needed[i]).collect())
            .collect();
        for batch in todo.iter().flat_map(|l| l.chunks(group)) {
            let results: Vec<(usize, Result<Outcome>)> = batch
                .par_iter()
                .map(|&i| (i, self.compute(i, &w.digests, &w.dirs, &progress)))
                .collect();
            for (i, r) in results {
                let (status, entry, damaged) = r?;
                w.corrupt.extend(damaged);
                if let Some(e) = entry {
                    w.digests[i] = Some(e.manifest.output_digest.clone());
                    w.dirs[i] = Some(e.dir);
                }
                w.statuses[i] = Some(status);
                overall.inc(1);
            }
        }
        overall.finish_and_clear();
        let walked: Vec<(usize, &Status)> = w
            .statuses
            .iter()
            .enumerate()
            .filter_map(|(i, s)| s.as_ref().map(|s| (i, s)))
            .collect();
        recorder.finish(self, &walked)?;
        Ok(w)
    }

    /// Look up instance `i` (its upstream's `digests` and `dirs` known) and compute it on a miss
    /// or when its stage is forced, under the entry's lock.
    fn compute(
        &self,
        i: usize,
        digests: &[Option<String>],
        dirs: &[Option<PathBuf>],
        progress: &MultiProgress,
    ) -> Result<Outcome> {
        let (plan, cache) = (&self.plan, &self.cache);
        let inst = &plan.instances[i];
        let rec = record(plan, i, digests);
        let key = rec.key();
        let stage = inst.stage.name();
        let forced = self.opts.force.contains(&inst.stage);
        let mut damaged = None;
        let mut check = |cache: &Cache| cache.lookup_or_discard(stage, &key, &mut damaged);
        if !forced && let Some(e) = check(cache)? {
            cache.set_last_record(&self.study.name, &rec)?;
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
            cache.set_last_record(&self.study.name, &rec)?;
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
        cache.set_last_record(&self.study.name, &rec)?;
        Ok((Status::Computed { key, seconds }, Some(entry), damaged))
    }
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

    /// Record the run of `runner` that gave these (instance index, status).
    fn finish(self, runner: &Runner, statuses: &[(usize, &Status)]) -> Result<()> {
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
        for &(i, status) in statuses {
            let Status::Computed { seconds, .. } = status else {
                continue;
            };
            let inst = &runner.plan.instances[i];
            let w = run.stages.entry(inst.stage.name().to_string()).or_default();
            w.instances += 1;
            w.modelled += cost::modelled_work(runner.study, inst).unwrap_or(0.0);
            w.wall_seconds += seconds;
            let a = cost::account(inst.stage);
            w.measured = meter[a] - self.meter[a];
        }
        if run.stages.is_empty() {
            return Ok(());
        }
        cost::Rates::add_run(runner.cache.root(), &run)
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
