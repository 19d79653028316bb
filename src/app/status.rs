//! `gbm2d status`: hit or miss per instance, or the predicted cost of the missing ones.

use super::{Globals, Outcome, load};
use crate::error::Result;
use crate::pipeline::{self, Runner};
use std::path::Path;

/// The status table (or JSON); with `cost`, the predicted cost of every missing instance.
pub fn status(g: &Globals, study: Option<&Path>, json: bool, cost: bool) -> Result<Outcome> {
    let study = load(study)?;
    let opts = g.upstream_options();
    let runner = Runner::new(&study, &opts);
    let st = runner.resolve()?.statuses;
    let mut out = Outcome::default();
    if cost {
        let threads = rayon::current_num_threads();
        let rates = pipeline::cost::Rates::load(&g.cache_dir);
        let estimates = pipeline::cost::missing(&study, runner.plan(), &st, &rates, threads);
        out.line(if json {
            serde_json::to_string_pretty(&estimates).expect("estimates serialize")
        } else {
            pipeline::cost::describe(&study, &estimates, &rates, threads)
                .trim_end()
                .to_string()
        });
        return Ok(out);
    }
    if json {
        let v: Vec<_> = st
            .iter()
            .map(|(id, s)| serde_json::json!({"instance": id, "status": s}))
            .collect();
        out.line(serde_json::to_string_pretty(&v).expect("statuses serialize"));
    } else {
        for (id, s) in &st {
            out.line(format!("{id}: {s}"));
        }
    }
    Ok(out)
}
