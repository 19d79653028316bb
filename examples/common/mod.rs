//! What the loading examples (`rate_ladder`, `fast_phase`) read of a study that has been run:
//! its calibration and the isotropic specimens of its rate check, from the cache.

use anyhow::Context as _;
use gbm2d::calibration::Calibrated;
use gbm2d::config::Study;
use gbm2d::packing::AssembledSpecimen;
use gbm2d::pipeline::artifact::{CALIBRATED, SPECIMEN};
use gbm2d::pipeline::{Options, Runner, StageKind};
use gbm2d::protocol::uniaxial::{self, UcsSummary};
use std::path::PathBuf;

/// The study's calibration and its rate-check specimens, replica 0 first.
pub struct RateInputs {
    /// The calibrate stage's output.
    pub calibrated: Calibrated,
    /// (replica, cached specimen file), in replica order.
    pub specimens: Vec<(u32, PathBuf)>,
}

impl RateInputs {
    /// Read them from the cache at `cache_dir`; a missing entry asks for `gbm2d run` first.
    pub fn of(study: &Study, cache_dir: &std::path::Path) -> anyhow::Result<RateInputs> {
        let opts = Options::over(cache_dir);
        let runner = Runner::new(study, &opts);
        let (plan, dirs) = (runner.plan(), runner.resolve()?.dirs);
        let dir = |i: usize| {
            dirs[i].clone().with_context(|| {
                format!(
                    "{} is not cached: run `gbm2d run` first",
                    plan.instances[i].id
                )
            })
        };
        let cal = plan.single(StageKind::Calibrate)?;
        let calibrated = serde_json::from_slice(&std::fs::read(dir(cal)?.join(CALIBRATED.file))?)?;
        let rate = plan.single(StageKind::RateCheck)?;
        let mut specimens = plan.instances[rate]
            .deps
            .iter()
            .copied()
            .filter(|&d| plan.instances[d].stage == StageKind::Assemble)
            .map(|d| {
                let replica = plan.instances[d].replica.unwrap_or(0);
                Ok((replica, dir(d)?.join(SPECIMEN.file)))
            })
            .collect::<anyhow::Result<Vec<_>>>()?;
        specimens.sort_by_key(|s| s.0);
        Ok(RateInputs {
            calibrated,
            specimens,
        })
    }
}

/// A cached specimen file.
pub fn specimen(file: &std::path::Path) -> anyhow::Result<AssembledSpecimen> {
    Ok(serde_json::from_slice(&std::fs::read(file)?)?)
}

/// The cached specimen `file` loaded under `a` and under `b`, side by side (each test is
/// deterministic whatever the thread count, so running them together changes no result).
pub fn two_tests(
    study: &Study,
    calibrated: &Calibrated,
    file: &std::path::Path,
    a: &gbm2d::config::Loading,
    b: &gbm2d::config::Loading,
) -> anyhow::Result<(UcsSummary, UcsSummary)> {
    let spec = specimen(file)?;
    let bar = indicatif::ProgressBar::hidden();
    let run = |loading| {
        let rig = gbm2d::protocol::Rig {
            table: &calibrated.table,
            loading,
            density: study.particles.density,
            progress: &bar,
            approach: None,
        };
        uniaxial::run(&spec, &rig, 0).map(|(_, s, _)| s)
    };
    let (x, y) = rayon::join(|| run(a), || run(b));
    Ok((x?, y?))
}
