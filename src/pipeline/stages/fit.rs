//! fit: the sweep's statistics and fits ([`crate::analysis::sweep`]) over every UCS test and its
//! classification, and the biaxial tests; the sweep table as CSV and Parquet.

use crate::analysis::sweep::{CaseRow, fit, sweep_table};
use crate::config::Study;
use crate::error::Result;
use crate::pipeline::Instance;
use crate::pipeline::artifact::{BIAXIAL, CLASSIFICATION, FIT, UCS_SUMMARY, files};
use crate::pipeline::cache::Outputs;
use crate::pipeline::stage::{Context, Stage, StageKind};

/// The stage.
pub struct Fit;

impl Stage for Fit {
    const NAME: &'static str = "fit";
    const VERSION: u32 = 4;

    /// The fit reads nothing of the study: its cases are its upstream instances.
    type Params = ();

    fn params(_: &Study, _: &Instance) {}

    fn run(_: &(), ctx: &Context) -> Result<Outputs> {
        let mut cases = Vec::new();
        for u in ctx.inputs_of(StageKind::Ucs) {
            let at = u.instance;
            let case = at.case.expect("ucs instances have a case");
            let cl = ctx.require(StageKind::Classify, Some(case), None, at.replica)?;
            cases.push(CaseRow {
                aspect_ratio: case.aspect_ratio,
                orientation_deg: case.orientation_deg,
                replica: at.replica.unwrap_or(0),
                ucs: ctx.load(u, &UCS_SUMMARY)?,
                classification: ctx.load(cl, &CLASSIFICATION)?,
            });
        }
        let mut biaxial = Vec::new();
        for b in ctx.inputs_of(StageKind::Biaxial) {
            biaxial.push(ctx.load(b, &BIAXIAL)?);
        }
        let result = fit(cases, biaxial);
        let (csv, pq) = sweep_table(&result.cases)?;
        Ok(Outputs::from([
            FIT.output(&result)?,
            (files::SWEEP_CSV.to_string(), csv),
            (files::SWEEP_PARQUET.to_string(), pq),
        ]))
    }
}
