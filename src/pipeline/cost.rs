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
//! take their mean recorded wall time. A stage never recorded on this host borrows the ratio 1
//! and says so; with no record at all there is no prediction.

use super::instance::{Instance, SpecimenKind};
use super::stage::StageKind;
use crate::config::Study;
use crate::error::{IoContext, Result};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

/// Modelled ball-steps of one instance, `None` for stages that do not run the engine.
pub fn modelled_work(study: &Study, at: &Instance) -> Option<f64> {
    let p = &study.particles;
    let (a, b) = (p.radius_min, p.radius_max());
    let mean_ball_area = PI * (a * a + a * b + b * b) / 3.0;
    let balls = |area: f64| (1.0 - p.porosity) * area / mean_ball_area;
    let s = &study.specimen;
    let ucs_balls = balls(s.ucs_width * s.ucs_height);
    let braz_balls = balls(0.25 * PI * s.brazilian_diameter.powi(2));
    let emod: f64 = study
        .minerals
        .iter()
        .map(|m| m.area_fraction * m.fj_emod)
        .sum();
    let l = &study.loading;
    let dt = l.timestep_safety * p.radius_min * (p.density / emod).sqrt();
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
        StageKind::RateCheck => {
            Some(ucs_balls * steps(s.ucs_height, 0.5 * l.platen_velocity, 2 * l.ramp_steps))
        }
        StageKind::Ucs | StageKind::Biaxial => Some(ucs),
        _ => None,
    }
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

    /// CPU seconds of engine work: the process CPU time less the wall time of the other stages.
    fn engine_cpu_seconds(&self) -> f64 {
        let other: f64 = self
            .stages
            .values()
            .filter(|w| w.measured == 0)
            .map(|w| w.wall_seconds)
            .sum();
        (self.cpu_seconds - other).max(0.0)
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
                    core_seconds: w.wall_seconds / w.instances as f64,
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

/// The predicted cost of every instance of `study` that is not in the cache, on `threads` threads
/// of this host, with the rates used.
pub fn missing(
    study: &Study,
    cache: &super::Cache,
    threads: usize,
) -> Result<(Vec<Estimate>, Rates)> {
    let rates = Rates::load(cache.root());
    let (plan, statuses, _) = super::executor::resolve(study, cache)?;
    let eff = rates.efficiency();
    let estimates = plan
        .instances
        .iter()
        .zip(&statuses)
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
        .collect();
    Ok((estimates, rates))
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

    #[test]
    fn an_engine_stage_is_predicted_from_the_hosts_rate_and_its_own_ratio() {
        let mut r = Rates {
            host: "h".into(),
            runs: 1,
            cpu_seconds: 110.0,
            thread_seconds: 200.0,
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
                wall_seconds: 10.0,
            },
        );
        // 2e9 ball-steps in 100 engine CPU seconds; ratio 0.5: 4e9 modelled → 100 s.
        let p = r.predict(StageKind::Ucs, Some(4e9)).unwrap();
        assert!((p.core_seconds - 100.0).abs() < 1e-9 && !p.borrowed);
        let b = r.predict(StageKind::Biaxial, Some(4e9)).unwrap();
        assert!((b.core_seconds - 200.0).abs() < 1e-9 && b.borrowed);
        let f = r.predict(StageKind::Figures, None).unwrap();
        assert_eq!(f.core_seconds, 10.0);
        assert!(r.predict(StageKind::Report, None).is_none());
        assert!((p.wall_seconds(2, r.efficiency()) - 100.0 / (2.0 * 0.55)).abs() < 1e-9);
    }
}
