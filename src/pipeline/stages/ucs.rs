//! ucs: one uniaxial compression test of one case with the calibrated micro-parameters. Outputs
//! the stress–strain–lateral-strain history, the summary, the crack catalog and VTK snapshots of
//! balls and cracks at the peak and at the stop.

use super::calibrate::{Calibrated, history_csv};
use crate::error::Result;
use crate::export::vtk;
use crate::packing::AssembledSpecimen;
use crate::pipeline::cache::Outputs;
use crate::pipeline::stage::{Context, Stage, StageKind, json};
use crate::protocol::uniaxial;

/// The stage.
pub struct Ucs;

impl Stage for Ucs {
    const NAME: &'static str = "ucs";
    const VERSION: u32 = 2;

    fn run(ctx: &Context) -> Result<Outputs> {
        let spec: AssembledSpecimen =
            ctx.read_json(ctx.input(StageKind::Assemble)?, "specimen.json")?;
        let cal: Calibrated = ctx.read_json(ctx.input(StageKind::Calibrate)?, "calibrated.json")?;
        let bar = ctx.progress.add(indicatif::ProgressBar::new_spinner());
        bar.set_prefix(ctx.instance.id.clone());
        let (run, summary, _) = uniaxial::run(
            &spec,
            &cal.table,
            &ctx.study.loading,
            ctx.study.particles.density,
            &bar,
        )?;
        bar.finish_and_clear();
        let width = uniaxial::spec_width(&spec);
        Ok(Outputs::from([
            ("summary.json".to_string(), json(&summary)),
            ("history.csv".to_string(), history_csv(&run.samples, width)),
            ("cracks.json".to_string(), json(&run.cracks)),
            (
                "peak.vtp".to_string(),
                vtk::snapshot(&spec, &run.at_peak, &run.cracks).into_bytes(),
            ),
            (
                "stop.vtp".to_string(),
                vtk::snapshot(&spec, &run.at_stop, &run.cracks).into_bytes(),
            ),
        ]))
    }
}
