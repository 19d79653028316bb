//! `gbm2d run` and `gbm2d run-one`.

use super::{Globals, Outcome, load};
use crate::config::Study;
use crate::error::Result;
use crate::pipeline::{self, Options, Runner, StageKind, Status};
use std::path::{Path, PathBuf};

/// Compute what the cache lacks and export `figures/` and `paper/` under `out_dir`.
pub fn run(
    g: &Globals,
    study: Option<&Path>,
    force: &[String],
    out_dir: PathBuf,
) -> Result<Outcome> {
    let study = load(study)?;
    let force = force
        .iter()
        .map(|f| StageKind::from_name(f))
        .collect::<Result<Vec<_>>>()?;
    let opts = Options {
        cache_dir: g.cache_dir.clone(),
        out_root: out_dir,
        force,
        quiet: g.quiet,
        cost_limit_core_hours: g.cost_limit(),
    };
    let report = Runner::new(&study, &opts).run()?;
    for c in &report.corrupt {
        pipeline::cache::warn_discarded(c);
    }
    let count = |f: fn(&Status) -> bool| report.instances.iter().filter(|(_, s)| f(s)).count();
    let computed = count(|s| matches!(s, Status::Computed { .. }));
    let hits = count(|s| matches!(s, Status::Hit { .. }));
    let mut out = Outcome::default();
    if !g.quiet {
        for (id, s) in &report.instances {
            if matches!(s, Status::Computed { .. }) {
                out.line(format!("{id}: {s}"));
            }
        }
    }
    // figures/<study>/ and paper/<study>/ hold what the study produces and nothing else.
    for p in &report.removed {
        out.line(format!(
            "removed {} (not an output of this study)",
            p.display()
        ));
    }
    out.line(format!(
        "study {}: {computed} computed, {hits} cached; {} files written, {} removed",
        study.name,
        report.written.len(),
        report.removed.len()
    ));
    Ok(out)
}

/// Compute one planned instance (what a Slurm array task runs).
pub fn run_one(g: &Globals, study: &Path, instance: &str) -> Result<Outcome> {
    let study = Study::load(study)?;
    let s = Runner::new(&study, &g.upstream_options()).run_instance(instance)?;
    let mut out = Outcome::default();
    out.line(format!("{instance}: {s}"));
    Ok(out)
}
