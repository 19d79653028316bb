//! What a study will still cost, before it runs: predicted core-hours and wall time of every
//! missing instance, from a model of its work and the rates this machine achieved before.
//!
//! **Model of the work** ([`modelled_work`], ball-steps): balls of the specimen a stage loads times
//! the steps of its tests. Balls = (1 − porosity) × specimen area / mean ball area (radii uniform
//! in [R_min, R_max]); the timestep scales as Δt ∝ f_s R_min √(ρ/E) (E the area-weighted mean of the
//! minerals' flat-joint moduli); a test takes its ramp plus the steps to close the platens by the
//! strain limit, ε_max L / (2 v Δt). Calibration counts `max_iterations` rounds of a UCS and a
//! Brazilian test, the rate check one UCS test at half the velocity (twice the ramp), a biaxial
//! test one UCS-sized test, packing its vessel's balls times its height over R_min (settling
//! scales with the wave transits). Only how the work scales between studies matters: the
//! absolute factor of each stage is measured.
//!
//! **Rates** ([`Rates`], one file per host, `<cache>/rates/<host>.json`): every `gbm2d run` and
//! `run-one` that computes something adds the process's CPU seconds, its wall time and threads, the
//! engine's ball-steps counted by [`crate::solver::meter`] per stage, the modelled ball-steps of
//! the same instances, and the wall time of the stages that do not run the engine.
//!
//! **Prediction** for a missing instance of an engine stage s:
//! core-seconds = modelled × (measured_s / modelled_s) / (ball-steps per CPU second of the host);
//! wall time on J threads = core-seconds / (J × the recorded parallel efficiency). Other stages
//! take their mean recorded wall time times that efficiency (the CPU share per thread: beside
//! other work a wall time overstates the CPU behind it), and the host's engine CPU seconds are the
//! process's less those. A stage never recorded on this host borrows the ratio 1
//! and says so; with no record at all there is no prediction.

use super::instance::SpecimenKind;
use super::stage::{Instance, StageKind};
use crate::config::Study;
use crate::error::{IoContext, Result};
use crate::protocol::rate::MAX_PAIRS;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

/// Modelled ball-steps of one instance, `None` for stages that do not run the engine.
pub fn modelled_work(study: &Study, at: &Instance) -> Option<f64> {
    let p = &study.particles;
    let balls = |area: f64| p.balls_in(area);
    let s = &study.specimen;
    let ucs_balls = balls(s.ucs_width * s.ucs_height);
    let braz_balls = balls(0.25 * PI * s.brazilian_diameter.powi(2));
    let l = &study.loading;
    let dt = l.timestep_safety * p.radius_min * (p.density / stiffest_modulus(study)).sqrt();
    let steps = |length: f64, velocity: f64, ramp: u64| {
        ramp as f64 + l.max_axial_strain * length / (2.0 * velocity * dt)
    };
    let ucs = ucs_balls * steps(s.ucs_height, l.platen_velocity, l.ramp_steps);
    let brazilian = braz_balls * steps(s.brazilian_diameter, l.platen_velocity, l.ramp_steps);
    match at.stage {
        StageKind::Pack => Some(match at.specimen {
            Some(SpecimenKind::Brazilian) => braz_balls * s.brazilian_diameter / p.radius_min,
            _ => ucs_balls * s.ucs_height / p.radius_min,
        }),
        StageKind::Calibrate => Some(study.calibration.max_iterations as f64 * (ucs + brazilian)),
        // At most MAX_PAIRS tests at v/2 and all but one (replica 0's is the calibrated run) at v.
        StageKind::RateCheck => Some(
            MAX_PAIRS as f64
                * ucs_balls
                * steps(s.ucs_height, 0.5 * l.platen_velocity, 2 * l.ramp_steps)
                + (MAX_PAIRS - 1) as f64 * ucs,
        ),
        StageKind::Ucs | StageKind::Biaxial => Some(ucs),
        _ => None,
    }
}

/// The stiffest contact kind's modulus times (1 + 1/κ) [Pa]: the critical time step goes as
/// 1/√Σ(k_n + k_s) over a ball's contacts (`solver::timestep`) with k_s = k_n/κ, and the stiffest
/// ball sets it. A flat joint's stiffness grows with its radius multiplier λ (k_n = E·2λr/L); a
/// grain boundary takes α_emod × the mean of its minerals' moduli (`contact::assignment`).
fn stiffest_modulus(study: &Study) -> f64 {
    let spring = |emod: f64, kratio: f64| emod * (1.0 + 1.0 / kratio);
    let minerals = &study.minerals;
    let grains = minerals
        .iter()
        .map(|m| spring(m.fj_emod, m.fj_kratio) * m.fj_radius_multiplier);
    let g = &study.grain_boundary;
    let boundaries = study.boundary_pairs().into_iter().map(|(a, b)| {
        let (ma, mb) = (&minerals[a], &minerals[b]);
        let kratio = g
            .kratio
            .unwrap_or(g.alpha_kratio * 0.5 * (ma.fj_kratio + mb.fj_kratio));
        spring(g.alpha_emod * 0.5 * (ma.fj_emod + mb.fj_emod), kratio)
    });
    grains.chain(boundaries).fold(0.0, f64::max)
}

/// Modelled ball-steps per core-second assumed by [`guard`] [1/s]. The model counts every test to
/// its strain limit, most stop at their post-peak drop well before: the cold quick study models
/// 1.7 core-hours at 1e7 ball-steps/s and took ≈ 0.33 (10 min on 2 cores of an EPYC VM,
/// 2026-12-22), so 5e7 — independent of the host, so the guard decides the same everywhere.
pub const REFERENCE_BALL_STEPS_PER_CORE_SECOND: f64 = 5e7;

/// Predicted core-hours above which a run is refused without `--allow-cost` [h].
pub const COST_LIMIT_CORE_HOURS: f64 = 2000.0;

/// Study fields the modelled work depends on, each with how to put the embedded quick study's
/// value in its place: the driver of an excessive cost is the one whose own value multiplies the
/// work most.
type Substitute = fn(&mut Study, &Study);
const COST_FIELDS: &[(&str, Substitute)] = &[
    ("loading.platen_velocity_m_s", |s, q| {
        s.loading.platen_velocity = q.loading.platen_velocity
    }),
    ("particles.radius_min_mm", |s, q| {
        s.particles.radius_min = q.particles.radius_min
    }),
    ("particles.radius_ratio", |s, q| {
        s.particles.radius_ratio = q.particles.radius_ratio
    }),
    ("particles.density_kg_m3", |s, q| {
        s.particles.density = q.particles.density
    }),
    ("loading.timestep_safety", |s, q| {
        s.loading.timestep_safety = q.loading.timestep_safety
    }),
    ("loading.max_axial_strain", |s, q| {
        s.loading.max_axial_strain = q.loading.max_axial_strain
    }),
    ("loading.ramp_steps", |s, q| {
        s.loading.ramp_steps = q.loading.ramp_steps
    }),
    ("calibration.max_iterations", |s, q| {
        s.calibration.max_iterations = q.calibration.max_iterations
    }),
    ("minerals[*].fj_emod_gpa", |s, q| {
        let e = q.minerals.iter().map(|m| m.fj_emod).fold(0.0, f64::max);
        s.minerals
            .iter_mut()
            .for_each(|m| m.fj_emod = m.fj_emod.min(e));
    }),
    ("minerals[*].fj_kratio", |s, q| {
        let k = q
            .minerals
            .iter()
            .map(|m| m.fj_kratio)
            .fold(f64::MAX, f64::min);
        s.minerals
            .iter_mut()
            .for_each(|m| m.fj_kratio = m.fj_kratio.max(k));
    }),
    ("minerals[*].fj_radius_multiplier", |s, _| {
        s.minerals
            .iter_mut()
            .for_each(|m| m.fj_radius_multiplier = m.fj_radius_multiplier.min(1.0));
    }),
    ("grain_boundary.alpha_emod", |s, q| {
        s.grain_boundary.alpha_emod = q.grain_boundary.alpha_emod
    }),
    ("grain_boundary.kratio", |s, q| {
        s.grain_boundary.kratio = q.grain_boundary.kratio;
        s.grain_boundary.alpha_kratio = q.grain_boundary.alpha_kratio;
    }),
    ("specimen.ucs_height_mm", |s, q| {
        s.specimen.ucs_width = q.specimen.ucs_width;
        s.specimen.ucs_height = q.specimen.ucs_height;
        s.specimen.brazilian_diameter = q.specimen.brazilian_diameter;
    }),
    ("replicas", |s, q| s.replicas = q.replicas),
    ("sweep.orientations_deg", |s, q| s.sweep = q.sweep.clone()),
];

/// Modelled ball-steps of every engine instance of a study, missing or not [-].
fn planned_work(study: &Study) -> f64 {
    super::Plan::new(study)
        .instances
        .iter()
        .filter_map(|i| modelled_work(study, i))
        .sum()
}

/// Whether the whole plan, cached or not, models more than `limit_core_hours`: a study below it
/// cannot fail [`guard`], so the callers skip resolving the cache (which hashes every entry).
pub fn may_exceed(study: &Study, limit_core_hours: f64) -> bool {
    planned_work(study) / REFERENCE_BALL_STEPS_PER_CORE_SECOND / 3600.0 > limit_core_hours
}

/// Refuse, before anything runs, a study whose missing instances would take more than
/// `limit_core_hours` at [`REFERENCE_BALL_STEPS_PER_CORE_SECOND`], naming the field whose value
/// multiplies the work most (against the quick study's). The modelled work and a fixed rate, not
/// this host's record, so the same study is accepted or refused on every machine.
///
/// `statuses` are the plan's, in plan order, as [`super::Runner::resolve`] gives them.
pub fn guard(
    study: &Study,
    plan: &super::Plan,
    statuses: &[(String, super::Status)],
    limit_core_hours: f64,
) -> Result<()> {
    let work: f64 = plan
        .instances
        .iter()
        .zip(statuses)
        .filter(|(_, (_, st))| !matches!(st, super::Status::Hit { .. }))
        .filter_map(|(inst, _)| modelled_work(study, inst))
        .sum();
    let core_hours = work / REFERENCE_BALL_STEPS_PER_CORE_SECOND / 3600.0;
    if core_hours <= limit_core_hours {
        return Ok(());
    }
    let quick = Study::quick();
    let total = planned_work(study);
    let (field, factor) = COST_FIELDS
        .iter()
        .map(|(field, substitute)| {
            let mut s = study.clone();
            substitute(&mut s, &quick);
            (*field, total / planned_work(&s))
        })
        .fold(("particles.radius_min_mm", 0.0), |best, x| {
            if x.1 > best.1 { x } else { best }
        });
    Err(crate::Error::config(
        &study.name,
        field,
        None,
        format!(
            "the missing instances would take about {core_hours:.3e} core-hours (this field's \
             value multiplies the work {factor:.3e}-fold against the quick study's); the limit is \
             {limit_core_hours} core-hours: change the field, or pass --allow-cost to run it anyway"
        ),
    ))
}

/// What one stage did in the recorded runs of a host.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct StageWork {
    /// Instances computed.
    pub instances: u64,
    /// Their modelled ball-steps [-].
    pub modelled: f64,
    /// Ball-steps the engine counted for them [-].
    pub measured: u64,
    /// Sum of their wall times [s] (read for stages without engine work only: engine stages of
    /// one level share the cores, so their walls overlap).
    pub wall_seconds: f64,
}

/// Everything the recorded runs of one host add up to.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Rates {
    /// Host name.
    pub host: String,
    /// Runs recorded.
    pub runs: u64,
    /// Process CPU time of those runs [s].
    pub cpu_seconds: f64,
    /// Their wall time × threads [s].
    pub thread_seconds: f64,
    /// Per stage name.
    pub stages: BTreeMap<String, StageWork>,
}

impl Rates {
    /// The file of `host` in `cache_root`.
    pub fn path(cache_root: &Path, host: &str) -> PathBuf {
        cache_root.join("rates").join(format!("{host}.json"))
    }

    /// This host's record (empty when none, or unreadable: a prediction is advice, never a
    /// reason to fail a run).
    pub fn load(cache_root: &Path) -> Rates {
        let host = host();
        std::fs::read(Rates::path(cache_root, &host))
            .ok()
            .and_then(|b| serde_json::from_slice(&b).ok())
            .unwrap_or(Rates {
                host,
                ..Rates::default()
            })
    }

    /// Add one run and write the file (temporary file, then rename).
    pub fn add_run(cache_root: &Path, run: &RunWork) -> Result<()> {
        let mut r = Rates::load(cache_root);
        r.runs += 1;
        r.cpu_seconds += run.cpu_seconds;
        r.thread_seconds += run.wall_seconds * run.threads as f64;
        for (stage, w) in &run.stages {
            let e = r.stages.entry(stage.clone()).or_default();
            e.instances += w.instances;
            e.modelled += w.modelled;
            e.measured += w.measured;
            e.wall_seconds += w.wall_seconds;
        }
        let path = Rates::path(cache_root, &r.host);
        let dir = path.parent().expect("rates folder");
        std::fs::create_dir_all(dir).at(dir)?;
        let tmp = dir.join(format!(".{}.{}.tmp", r.host, super::cache::unique()));
        let bytes = serde_json::to_vec_pretty(&r).expect("rates serialise");
        std::fs::write(&tmp, bytes).at(&tmp)?;
        std::fs::rename(&tmp, &path).at(&path)
    }

    fn engine_ball_steps(&self) -> u64 {
        self.stages.values().map(|w| w.measured).sum()
    }

    /// CPU seconds of the stages without engine work, from their wall times at the runs' CPU
    /// share per thread ([`Rates::efficiency`]): a run beside other work stretches a stage's wall
    /// time beyond its CPU time, and taken as CPU time the walls could exceed the whole run's.
    fn other_cpu_seconds(&self) -> f64 {
        let wall: f64 = self
            .stages
            .values()
            .filter(|w| w.measured == 0)
            .map(|w| w.wall_seconds)
            .sum();
        wall * self.efficiency()
    }

    /// CPU seconds of engine work: the process CPU time less the other stages'.
    fn engine_cpu_seconds(&self) -> f64 {
        (self.cpu_seconds - self.other_cpu_seconds()).max(0.0)
    }

    /// Recorded CPU time over wall time × threads, in (0, 1].
    pub fn efficiency(&self) -> f64 {
        if self.thread_seconds > 0.0 && self.cpu_seconds > 0.0 {
            (self.cpu_seconds / self.thread_seconds).min(1.0)
        } else {
            1.0
        }
    }

    /// Predicted cost of one instance of `stage` with modelled work `work`.
    pub fn predict(&self, stage: StageKind, work: Option<f64>) -> Option<Prediction> {
        let recorded = self.stages.get(stage.name());
        match work {
            None => {
                let w = recorded.filter(|w| w.instances > 0)?;
                Some(Prediction {
                    core_seconds: w.wall_seconds * self.efficiency() / w.instances as f64,
                    borrowed: false,
                })
            }
            Some(work) => {
                let (steps, cpu) = (self.engine_ball_steps(), self.engine_cpu_seconds());
                if steps == 0 || cpu <= 0.0 {
                    return None;
                }
                let per_cpu_second = steps as f64 / cpu;
                let (ratio, borrowed) = match recorded {
                    Some(w) if w.modelled > 0.0 && w.measured > 0 => {
                        (w.measured as f64 / w.modelled, false)
                    }
                    _ => (1.0, true),
                };
                Some(Prediction {
                    core_seconds: work * ratio / per_cpu_second,
                    borrowed,
                })
            }
        }
    }
}

/// A predicted cost.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Prediction {
    /// CPU time [s].
    pub core_seconds: f64,
    /// The stage was never recorded on this host: its work ratio is assumed to be 1.
    pub borrowed: bool,
}

impl Prediction {
    /// Wall time on `threads` threads at the recorded efficiency [s].
    pub fn wall_seconds(&self, threads: usize, efficiency: f64) -> f64 {
        self.core_seconds / (threads.max(1) as f64 * efficiency)
    }
}

/// What one run did, to be added to the host's rates.
#[derive(Debug, Clone, Default)]
pub struct RunWork {
    /// Process CPU seconds during the run [s].
    pub cpu_seconds: f64,
    /// Wall time of the run [s].
    pub wall_seconds: f64,
    /// Rayon threads.
    pub threads: usize,
    /// Per stage name.
    pub stages: BTreeMap<String, StageWork>,
}

/// The meter account of a stage (account 0 is work outside any stage).
pub fn account(stage: StageKind) -> usize {
    1 + StageKind::ALL
        .iter()
        .position(|&s| s == stage)
        .expect("a stage")
}

/// This process's CPU time (user + system) [s], from `/proc/self/stat` (clock ticks of 1/100 s,
/// Linux's USER_HZ); `None` elsewhere.
pub fn process_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name, which is in parentheses and may hold spaces.
    let rest = &stat[stat.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

/// This machine's host name (`unknown` when it cannot be read).
pub fn host() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .or_else(|| std::env::var("HOSTNAME").ok())
        .map(|h| h.trim().to_string())
        .filter(|h| {
            !h.is_empty()
                && h.chars()
                    .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c))
        })
        .unwrap_or_else(|| "unknown".into())
}

/// One missing instance and what it is predicted to cost.
#[derive(Debug, Clone, Serialize)]
pub struct Estimate {
    /// Instance id.
    pub instance: String,
    /// Modelled ball-steps (engine stages) [-].
    pub modelled_ball_steps: Option<f64>,
    /// CPU time [s], when predictable.
    pub core_seconds: Option<f64>,
    /// Wall time on the given threads at the recorded efficiency [s], when predictable.
    pub wall_seconds: Option<f64>,
    /// The stage was never recorded on this host (its work ratio assumed 1).
    pub borrowed: bool,
}

/// The predicted cost of every instance of the plan that is not cached (`statuses` in plan order,
/// as [`super::Runner::resolve`] gives them), on `threads` threads of the host whose `rates` these are.
pub fn missing(
    study: &Study,
    plan: &super::Plan,
    statuses: &[(String, super::Status)],
    rates: &Rates,
    threads: usize,
) -> Vec<Estimate> {
    let eff = rates.efficiency();
    plan.instances
        .iter()
        .zip(statuses)
        .filter(|(_, (_, st))| !matches!(st, super::Status::Hit { .. }))
        .map(|(inst, _)| {
            let work = modelled_work(study, inst);
            let p = rates.predict(inst.stage, work);
            Estimate {
                instance: inst.id.clone(),
                modelled_ball_steps: work,
                core_seconds: p.map(|p| p.core_seconds),
                wall_seconds: p.map(|p| p.wall_seconds(threads, eff)),
                borrowed: p.is_some_and(|p| p.borrowed),
            }
        })
        .collect()
}

/// The estimates as a table for people.
pub fn describe(study: &Study, estimates: &[Estimate], rates: &Rates, threads: usize) -> String {
    let mut s = format!(
        "cost of the {} missing instances of study {} on host {} ({} threads; rates from {} recorded runs, parallel efficiency {:.2})\n",
        estimates.len(),
        study.name,
        rates.host,
        threads,
        rates.runs,
        rates.efficiency()
    );
    let width = estimates
        .iter()
        .map(|e| e.instance.len())
        .max()
        .unwrap_or(0);
    let (mut core, mut wall, mut unknown) = (0.0, 0.0, 0);
    for e in estimates {
        let what = match (e.core_seconds, e.wall_seconds) {
            (Some(c), Some(w)) => {
                core += c;
                wall += w;
                format!(
                    "{:>12} wall, {:.3} core-h{}",
                    human(w),
                    c / 3600.0,
                    if e.borrowed {
                        " (stage never run on this host: engine rate of the others)"
                    } else {
                        ""
                    }
                )
            }
            _ => {
                unknown += 1;
                "no recorded rate on this host".to_string()
            }
        };
        s.push_str(&format!("  {:<width$}  {what}\n", e.instance));
    }
    s.push_str(&format!(
        "total: {:.2} core-h, about {} on {threads} threads",
        core / 3600.0,
        human(wall)
    ));
    if unknown > 0 {
        s.push_str(&format!(
            " plus {unknown} instances without a prediction (run any study once on this host to record its rates)"
        ));
    }
    s.push('\n');
    s
}

/// `1 h 05 min`, `4.2 min`, `12 s`.
pub fn human(seconds: f64) -> String {
    if seconds >= 3600.0 {
        let m = (seconds / 60.0).round() as u64;
        format!("{} h {:02} min", m / 60, m % 60)
    } else if seconds >= 60.0 {
        format!("{:.1} min", seconds / 60.0)
    } else {
        format!("{seconds:.0} s")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::plan::Plan;

    fn work_of(study: &Study, stage: StageKind) -> f64 {
        let plan = Plan::new(study);
        let at = plan.instances.iter().find(|i| i.stage == stage).unwrap();
        modelled_work(study, at).unwrap()
    }

    /// Halving R_min quadruples the balls and halves the timestep: a UCS test costs 8× (once the
    /// ramp, a fixed step count, is small against the loading steps).
    #[test]
    fn a_finer_resolution_costs_the_cube_of_the_refinement() {
        let mut coarse = Study::quick();
        coarse.loading.ramp_steps = 0;
        let mut fine = coarse.clone();
        fine.particles.radius_min *= 0.5;
        let ratio = work_of(&fine, StageKind::Ucs) / work_of(&coarse, StageKind::Ucs);
        assert!((ratio - 8.0).abs() < 1e-9, "{ratio}");
    }

    fn core_hours(study: &Study) -> f64 {
        planned_work(study) / REFERENCE_BALL_STEPS_PER_CORE_SECOND / 3600.0
    }

    /// The time step follows the stiffest contact: a boundary 1e3× stiffer than its grains, or a
    /// κ of 0.01, costs √ of that in steps, which the mineral-mean modulus alone did not see.
    #[test]
    fn the_modelled_work_follows_every_stiffness_that_sets_the_time_step() {
        let quick = Study::quick();
        let base = work_of(&quick, StageKind::Ucs);
        let mut stiff = quick.clone();
        stiff.grain_boundary.alpha_emod = 1e3;
        assert!(work_of(&stiff, StageKind::Ucs) > 10.0 * base);
        let mut soft_shear = quick.clone();
        soft_shear.minerals[0].fj_kratio = 0.01;
        assert!(work_of(&soft_shear, StageKind::Ucs) > 3.0 * base);
        let mut wide = quick.clone();
        wide.minerals[1].fj_radius_multiplier = 2.0;
        assert!(work_of(&wide, StageKind::Ucs) > base);
    }

    /// The shipped studies pass the guard (the paper's full design at 0.15 mm, a Slurm study, is
    /// ≈ 600 core-hours); design35 slowed 1000-fold is refused naming the velocity.
    #[test]
    fn the_cost_guard_passes_the_shipped_studies_and_names_the_driving_field() {
        let dir = tempfile::tempdir().unwrap();
        let opts = crate::pipeline::Options::over(dir.path());
        let resolved = |s: &Study| {
            let runner = crate::pipeline::Runner::new(s, &opts);
            (runner.plan().clone(), runner.resolve().unwrap().statuses)
        };
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("pipeline");
        for name in ["quick", "design", "design35", "paper"] {
            let s = Study::load(&root.join(format!("{name}.toml"))).unwrap();
            assert!(
                core_hours(&s) < 0.5 * COST_LIMIT_CORE_HOURS,
                "{name}: {}",
                core_hours(&s)
            );
            let (plan, statuses) = resolved(&s);
            guard(&s, &plan, &statuses, COST_LIMIT_CORE_HOURS).unwrap();
        }
        assert!(!may_exceed(&Study::quick(), COST_LIMIT_CORE_HOURS));
        let mut slow = Study::load(&root.join("design35.toml")).unwrap();
        slow.loading.platen_velocity = 3e-6;
        assert!(may_exceed(&slow, COST_LIMIT_CORE_HOURS));
        let refused = |s: &Study| {
            let (plan, statuses) = resolved(s);
            guard(s, &plan, &statuses, COST_LIMIT_CORE_HOURS)
                .unwrap_err()
                .to_string()
        };
        let err = refused(&slow);
        assert!(
            err.contains("loading.platen_velocity_m_s: the missing instances would take about"),
            "{err}"
        );
        assert!(err.contains("--allow-cost"), "{err}");
        let mut fine = Study::quick();
        fine.particles.radius_min *= 0.05;
        let err = refused(&fine);
        assert!(err.contains("particles.radius_min_mm:"), "{err}");
    }

    fn recorded(cpu_seconds: f64, thread_seconds: f64, figures_wall: f64) -> Rates {
        let mut r = Rates {
            host: "h".into(),
            runs: 1,
            cpu_seconds,
            thread_seconds,
            ..Rates::default()
        };
        r.stages.insert(
            "ucs".into(),
            StageWork {
                instances: 2,
                modelled: 4e9,
                measured: 2e9 as u64,
                wall_seconds: 90.0,
            },
        );
        r.stages.insert(
            "figures".into(),
            StageWork {
                instances: 1,
                modelled: 0.0,
                measured: 0,
                wall_seconds: figures_wall,
            },
        );
        r
    }

    #[test]
    fn an_engine_stage_is_predicted_from_the_hosts_rate_and_its_own_ratio() {
        // CPU share 0.5 per thread: the figures' 10 s of wall are 5 CPU seconds, so 2e9
        // ball-steps took 100 engine CPU seconds; ratio 0.5: 4e9 modelled → 100 s.
        let r = recorded(105.0, 210.0, 10.0);
        let p = r.predict(StageKind::Ucs, Some(4e9)).unwrap();
        assert!((p.core_seconds - 100.0).abs() < 1e-9 && !p.borrowed);
        let b = r.predict(StageKind::Biaxial, Some(4e9)).unwrap();
        assert!((b.core_seconds - 200.0).abs() < 1e-9 && b.borrowed);
        let f = r.predict(StageKind::Figures, None).unwrap();
        assert_eq!(f.core_seconds, 5.0);
        assert!(r.predict(StageKind::Report, None).is_none());
        assert!((p.wall_seconds(2, r.efficiency()) - 100.0).abs() < 1e-9);
    }

    #[test]
    fn a_run_beside_other_work_still_predicts_its_engine_stages() {
        // 20 CPU seconds in 100 s of wall on 2 threads, 150 s of it in the figures stage: taken
        // as CPU time, that wall would leave the engine no time at all.
        let r = recorded(20.0, 200.0, 150.0);
        let p = r.predict(StageKind::Ucs, Some(4e9)).expect("a prediction");
        // The figures' CPU at the share 0.1: 15 s, so the engine's 2e9 ball-steps took 5 s.
        assert!((p.core_seconds - 5.0).abs() < 1e-9, "{p:?}");
        let f = r.predict(StageKind::Figures, None).unwrap();
        assert!((p.core_seconds + f.core_seconds - r.cpu_seconds).abs() < 1e-9);
    }
}
