//! biaxial: one confined compression test of the calibrated isotropic model at one confining
//! stress; the fit stage turns the set into the model's own friction angle.

use crate::config::Study;
use crate::error::Result;
use crate::pipeline::Instance;
use crate::pipeline::artifact::{BIAXIAL, files};
use crate::pipeline::cache::Outputs;
use crate::pipeline::stage::{Context, Stage};
use crate::protocol::History;
use crate::protocol::biaxial;
use serde::{Deserialize, Serialize};

/// The stage.
pub struct Biaxial;

/// What the stage reads of the study.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Params {
    /// Confining stress σ3 [Pa].
    pub confining_stress_pa: f64,
    /// Loading and density, as every platen test.
    #[serde(flatten)]
    pub test: super::ucs::Params,
}

impl Stage for Biaxial {
    const NAME: &'static str = "biaxial";
    const VERSION: u32 = 5;

    type Params = Params;

    fn params(study: &Study, at: &Instance) -> Params {
        Params {
            confining_stress_pa: at
                .confining_stress
                .expect("biaxial instances have a confining stress"),
            test: super::ucs::Params::of(study),
        }
    }

    fn run(p: &Params, ctx: &Context) -> Result<Outputs> {
        let (spec, cal) = ctx.tested_specimen()?;
        let bar = ctx.progress.add(indicatif::ProgressBar::new_spinner());
        bar.set_prefix(ctx.instance.id.clone());
        let (run, summary) =
            biaxial::run(&spec, &p.test.rig(&cal.table, &bar), p.confining_stress_pa)?;
        bar.finish_and_clear();
        let width = crate::protocol::uniaxial::spec_width(&spec);
        let (csv, pq) = History::of(
            &run.samples,
            &run.cracks,
            width,
            Some(p.confining_stress_pa),
        )
        .tables("biaxial history")?;
        Ok(Outputs::from([
            BIAXIAL.output(&summary)?,
            (files::HISTORY_CSV.to_string(), csv),
            (files::HISTORY_PARQUET.to_string(), pq),
        ]))
    }
}
