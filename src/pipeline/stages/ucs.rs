//! ucs: one uniaxial compression test of one case with the calibrated micro-parameters. Outputs
//! the stress–strain–lateral-strain history, the summary, the crack catalog and VTK states of
//! balls, joints and cracks at the peak and at the stop ([`crate::export::vtk::snapshot`]).

use crate::config::{Loading, Study};
use crate::error::Result;
use crate::export::vtk;
use crate::pipeline::Instance;
use crate::pipeline::cache::Outputs;
use crate::pipeline::stage::{Context, Stage, json};
use crate::protocol::history_tables;
use crate::protocol::uniaxial;
use serde::{Deserialize, Serialize};

/// The stage.
pub struct Ucs;

/// What a platen test of a calibrated specimen reads of the study (the ucs and rate-check stages).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Params {
    /// Loading protocol.
    pub loading: Loading,
    /// Ball density [kg/m³].
    pub density_kg_m3: f64,
}

impl Params {
    /// The study's loading and density.
    pub fn of(study: &Study) -> Params {
        Params {
            loading: study.loading,
            density_kg_m3: study.particles.density,
        }
    }
}

impl Stage for Ucs {
    const NAME: &'static str = "ucs";
    const VERSION: u32 = 4;

    type Params = Params;

    fn params(study: &Study, _: &Instance) -> Params {
        Params::of(study)
    }

    fn run(p: &Params, ctx: &Context) -> Result<Outputs> {
        let (spec, cal) = ctx.tested_specimen()?;
        let bar = ctx.progress.add(indicatif::ProgressBar::new_spinner());
        bar.set_prefix(ctx.instance.id.clone());
        let (run, summary, _) =
            uniaxial::run(&spec, &cal.table, &p.loading, p.density_kg_m3, &bar)?;
        bar.finish_and_clear();
        let width = uniaxial::spec_width(&spec);
        let meta = ctx.case_meta();
        let (csv, pq) = history_tables(&run.samples, &run.cracks, width, "ucs history")?;
        Ok(Outputs::from([
            ("summary.json".to_string(), json(&summary)),
            ("history.csv".to_string(), csv),
            ("history.parquet".to_string(), pq),
            ("cracks.json".to_string(), json(&run.cracks)),
            (
                "peak.vtp".to_string(),
                vtk::snapshot(&spec, &run.at_peak, &run.cracks, &meta).into_bytes(),
            ),
            (
                "stop.vtp".to_string(),
                vtk::snapshot(&spec, &run.at_stop, &run.cracks, &meta).into_bytes(),
            ),
        ]))
    }
}
