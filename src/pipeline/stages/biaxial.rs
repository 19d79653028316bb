//! biaxial: one confined compression test of the calibrated isotropic model at one confining
//! stress; the fit stage turns the set into the model's own friction angle.

use super::calibrate::{Calibrated, history_csv};
use crate::error::Result;
use crate::packing::AssembledSpecimen;
use crate::pipeline::cache::Outputs;
use crate::pipeline::stage::{Context, Stage, StageKind, json};
use crate::protocol::biaxial;

/// The stage.
pub struct Biaxial;

impl Stage for Biaxial {
    const NAME: &'static str = "biaxial";
    const VERSION: u32 = 2;

    fn run(ctx: &Context) -> Result<Outputs> {
        let spec: AssembledSpecimen =
            ctx.read_json(ctx.input(StageKind::Assemble)?, "specimen.json")?;
        let cal: Calibrated = ctx.read_json(ctx.input(StageKind::Calibrate)?, "calibrated.json")?;
        let sigma3 = ctx.instance.params["confining_stress_pa"]
            .as_f64()
            .unwrap_or(0.0);
        let bar = ctx.progress.add(indicatif::ProgressBar::new_spinner());
        bar.set_prefix(ctx.instance.id.clone());
        let (run, summary) = biaxial::run(
            &spec,
            &cal.table,
            &ctx.study.loading,
            ctx.study.particles.density,
            sigma3,
            &bar,
        )?;
        bar.finish_and_clear();
        let width = crate::protocol::uniaxial::spec_width(&spec);
        Ok(Outputs::from([
            ("biaxial.json".to_string(), json(&summary)),
            ("history.csv".to_string(), history_csv(&run.samples, width)),
        ]))
    }
}
