//! rate_check: the calibrated isotropic UCS test rerun at half the platen velocity; the relative
//! change of the peak stress says whether the study's loading is quasi-static (target: < 2 %).

use super::calibrate::Calibrated;
use crate::error::Result;
use crate::packing::AssembledSpecimen;
use crate::pipeline::cache::Outputs;
use crate::pipeline::stage::{Context, Stage, StageKind, json};
use crate::protocol::uniaxial::{self, UcsSummary};
use serde::{Deserialize, Serialize};

/// The stage.
pub struct RateCheck;

/// Largest relative change of the peak stress accepted as quasi-static [-].
pub const QUASI_STATIC: f64 = 0.02;

/// The result.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RateCheckResult {
    /// The study's platen velocity [m/s].
    pub velocity: f64,
    /// UCS test at that velocity (the calibrated run).
    pub at_velocity: UcsSummary,
    /// UCS test at half of it.
    pub at_half: UcsSummary,
    /// (peak at v − peak at v/2) / peak at v/2 [-].
    pub relative_change: f64,
    /// |relative change| < 2 %.
    pub quasi_static: bool,
}

impl Stage for RateCheck {
    const NAME: &'static str = "rate_check";
    const VERSION: u32 = 2;

    fn run(ctx: &Context) -> Result<Outputs> {
        let spec: AssembledSpecimen =
            ctx.read_json(ctx.input(StageKind::Assemble)?, "specimen.json")?;
        let cal: Calibrated = ctx.read_json(ctx.input(StageKind::Calibrate)?, "calibrated.json")?;
        let mut loading = ctx.study.loading;
        loading.platen_velocity *= 0.5;
        // Same platen travel during the ramp: twice the steps at half the speed.
        loading.ramp_steps *= 2;
        let bar = ctx.progress.add(indicatif::ProgressBar::new_spinner());
        bar.set_prefix("rate check");
        let (_, half, _) = uniaxial::run(
            &spec,
            &cal.table,
            &loading,
            ctx.study.particles.density,
            &bar,
        )?;
        bar.finish_and_clear();
        let change = cal.ucs.peak_stress / half.peak_stress - 1.0;
        let r = RateCheckResult {
            velocity: ctx.study.loading.platen_velocity,
            at_velocity: cal.ucs,
            at_half: half,
            relative_change: change,
            quasi_static: change.abs() < QUASI_STATIC,
        };
        Ok(Outputs::from([("rate_check.json".to_string(), json(&r))]))
    }
}
