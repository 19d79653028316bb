//! rate_check: the paired rate rule ([`crate::protocol::rate`]) on the calibrated isotropic UCS
//! specimens of replicas 0, 1, …: each loaded at the study's platen velocity and at half of it,
//! three pairs at least, more while the standard error of the mean change exceeds 1.5 %.

use super::ucs::Params;
use crate::config::Study;
use crate::error::Result;
use crate::pipeline::Instance;
use crate::pipeline::artifact::{CALIBRATED, RATE_CHECK, SPECIMEN};
use crate::pipeline::cache::Outputs;
use crate::pipeline::stage::{Context, Stage, StageKind};
use crate::protocol::rate::{RateCheckResult, RatePair, needs_another};
use crate::protocol::uniaxial;

/// The stage.
pub struct RateCheck;

impl Stage for RateCheck {
    const NAME: &'static str = "rate_check";
    const VERSION: u32 = 4;

    type Params = Params;

    fn params(study: &Study, _: &Instance) -> Params {
        Params::of(study)
    }

    fn run(p: &Params, ctx: &Context) -> Result<Outputs> {
        let cal = ctx.load(ctx.input(StageKind::Calibrate)?, &CALIBRATED)?;
        let mut specimens: Vec<_> = ctx.inputs_of(StageKind::Assemble).collect();
        specimens.sort_by_key(|i| i.instance.replica);
        let mut half = p.loading;
        half.platen_velocity *= 0.5;
        // Same platen travel during the ramp: twice the steps at half the speed.
        half.ramp_steps *= 2;
        let bar = |label: String| {
            let b = ctx.progress.add(indicatif::ProgressBar::new_spinner());
            b.set_prefix(label);
            b
        };
        let mut pairs = Vec::new();
        for input in specimens {
            if !needs_another(&pairs) {
                break;
            }
            let replica = input.instance.replica.unwrap_or(0);
            let spec = ctx.load(input, &SPECIMEN)?;
            let run = |loading, label| -> Result<uniaxial::UcsSummary> {
                let b = bar(format!("rate check r{replica} {label}"));
                let rig = p.rig(&cal.table, &b).with_loading(loading);
                let (_, s, _) = uniaxial::run(&spec, &rig, 0)?;
                b.finish_and_clear();
                Ok(s)
            };
            // Replica 0's test at v is the calibrated run itself.
            let (at_velocity, at_half) = if replica == 0 {
                (Ok(cal.ucs), run(&half, "v/2"))
            } else {
                rayon::join(|| run(&p.loading, "v"), || run(&half, "v/2"))
            };
            pairs.push(RatePair {
                replica,
                at_velocity: at_velocity?,
                at_half: at_half?,
            });
        }
        let r = RateCheckResult::of(p.loading.platen_velocity, pairs);
        Ok(Outputs::from([RATE_CHECK.output(&r)?]))
    }
}
