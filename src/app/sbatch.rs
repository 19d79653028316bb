//! `gbm2d sbatch`: Slurm array jobs for the cache misses, and a gather job.

use super::{Globals, Outcome, load};
use crate::error::{IoContext, Result};
use crate::pipeline::{self, Plan, Runner, slurm::SbatchOptions};
use std::path::Path;

/// Write the scripts (refused like `run` when the study costs more than the limit); with
/// `submit`, submit them chained.
pub fn sbatch(
    g: &Globals,
    study: Option<&Path>,
    opts: SbatchOptions,
    submit: bool,
) -> Result<Outcome> {
    let loaded = load(study)?;
    // The scripts carry the study's text, read after it validated.
    let text = match study {
        Some(p) => std::fs::read_to_string(p).at(p)?,
        None => crate::config::QUICK_STUDY.to_string(),
    };
    let study = loaded;
    if let Some(limit) = g.cost_limit()
        && pipeline::cost::may_exceed(&study, limit)
    {
        let opts = g.upstream_options();
        let runner = Runner::new(&study, &opts);
        pipeline::cost::guard(&study, runner.plan(), &runner.resolve()?.statuses, limit)?;
    }
    // Found now, not by the gather job after the whole study has computed.
    pipeline::check_output_folders(&study, &opts.out_dir)?;
    let scripts = pipeline::slurm::write(&study, &text, &opts, Path::new("."))?;
    let mut out = Outcome::default();
    out.line(format!(
        "{}: {}",
        scripts.dir.display(),
        pipeline::slurm::describe(&Plan::new(&study), &scripts)
    ));
    if submit {
        let ids = pipeline::slurm::submit(&scripts)?;
        out.line(format!("submitted jobs {}", ids.join(" ")));
    }
    Ok(out)
}
