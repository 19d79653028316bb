//! classify: the crack catalog of one UCS test by class (intra/inter-granular × tension/shear) at
//! the peak and at the stop, rose histograms per class (smooth joints also by the joint's own
//! direction), dominant directions, and the crack density over the specimen.

use crate::analysis::classify::classify;
use crate::config::Study;
use crate::error::Result;
use crate::pipeline::Instance;
use crate::pipeline::artifact::{CLASSIFICATION, CRACKS, UCS_SUMMARY};
use crate::pipeline::cache::Outputs;
use crate::pipeline::stage::{Context, Stage, StageKind};
use crate::protocol::uniaxial::UcsSummary;
use crate::record::BreakEvent;
use serde::{Deserialize, Serialize};

/// The stage.
pub struct Classify;

/// What the stage reads of the study.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Params {
    /// UCS specimen width [m].
    pub ucs_width_m: f64,
    /// UCS specimen height [m].
    pub ucs_height_m: f64,
    /// Rose-diagram bin width [deg].
    pub rose_bin_width_deg: f64,
}

impl Stage for Classify {
    const NAME: &'static str = "classify";
    const VERSION: u32 = 2;

    type Params = Params;

    fn params(study: &Study, _: &Instance) -> Params {
        Params {
            ucs_width_m: study.specimen.ucs_width,
            ucs_height_m: study.specimen.ucs_height,
            rose_bin_width_deg: study.analysis.rose_bin_width_deg,
        }
    }

    fn run(p: &Params, ctx: &Context) -> Result<Outputs> {
        let ucs = ctx.input(StageKind::Ucs)?;
        let cracks: Vec<BreakEvent> = ctx.load(ucs, &CRACKS)?;
        let summary: UcsSummary = ctx.load(ucs, &UCS_SUMMARY)?;
        let c = classify(
            &cracks,
            summary.cracks_at_peak,
            p.ucs_width_m,
            p.ucs_height_m,
            p.rose_bin_width_deg,
        );
        Ok(Outputs::from([CLASSIFICATION.output(&c)?]))
    }
}
