//! rate_check: the calibrated isotropic UCS test rerun at half the platen velocity; the relative
//! change of the peak stress says whether the study's loading is quasi-static (target: < 2 %).

use super::ucs::Params;
use crate::config::Study;
use crate::error::Result;
use crate::pipeline::Instance;
use crate::pipeline::artifact::RATE_CHECK;
use crate::pipeline::cache::Outputs;
use crate::pipeline::stage::{Context, Stage};
use crate::protocol::uniaxial::{self, QUASI_STATIC, RateCheckResult};

/// The stage.
pub struct RateCheck;

impl Stage for RateCheck {
    const NAME: &'static str = "rate_check";
    const VERSION: u32 = 3;

    type Params = Params;

    fn params(study: &Study, _: &Instance) -> Params {
        Params::of(study)
    }

    fn run(p: &Params, ctx: &Context) -> Result<Outputs> {
        let (spec, cal) = ctx.tested_specimen()?;
        let mut loading = p.loading;
        loading.platen_velocity *= 0.5;
        // Same platen travel during the ramp: twice the steps at half the speed.
        loading.ramp_steps *= 2;
        let bar = ctx.progress.add(indicatif::ProgressBar::new_spinner());
        bar.set_prefix("rate check");
        let (_, half, _) = uniaxial::run(&spec, &cal.table, &loading, p.density_kg_m3, 0, &bar)?;
        bar.finish_and_clear();
        let change = cal.ucs.peak_stress / half.peak_stress - 1.0;
        let r = RateCheckResult {
            velocity: p.loading.platen_velocity,
            at_velocity: cal.ucs,
            at_half: half,
            relative_change: change,
            quasi_static: change.abs() < QUASI_STATIC,
        };
        Ok(Outputs::from([RATE_CHECK.output(&r)?]))
    }
}
