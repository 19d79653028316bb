//! `gbm2d report`: render the report from the cache; with `--check`, compare with the files.

use super::{Globals, Outcome, load};
use crate::error::{IoContext, Result};
use crate::pipeline::artifact::files;
use crate::pipeline::{Runner, StageKind};
use std::path::Path;

/// Write `paper/<study>/report.{md,html}` under `out_dir`, or with `check` fail if they differ.
pub fn report(g: &Globals, study: Option<&Path>, check: bool, out_dir: &Path) -> Result<Outcome> {
    let study = load(study)?;
    let outputs =
        Runner::new(&study, &g.upstream_options()).compute_in_memory(StageKind::Report)?;
    let dir = out_dir.join("paper").join(&study.name);
    let mut out = Outcome::default();
    let mut stale = Vec::new();
    for name in [files::REPORT_MD, files::REPORT_HTML] {
        let fresh = &outputs[name];
        let path = dir.join(name);
        if check {
            if std::fs::read(&path).ok().as_deref() != Some(fresh.as_slice()) {
                stale.push(path.display().to_string());
            }
        } else {
            std::fs::create_dir_all(&dir).at(&dir)?;
            std::fs::write(&path, fresh).at(&path)?;
            out.line(format!("wrote {}", path.display()));
        }
    }
    if !stale.is_empty() {
        out.failure = Some(format!(
            "stale report (differs from the results): {}",
            stale.join(", ")
        ));
    } else if check {
        out.line(format!("report of study {} is current", study.name));
    }
    Ok(out)
}
