//! `gbm2d verify`: the trend table; a failure when a required trend is not reproduced.

use super::{Globals, Outcome, load};
use crate::analysis::trends::{Evidence, Verdict, evaluate};
use crate::error::Result;
use crate::pipeline::{Runner, StageKind, artifact};
use std::path::Path;

/// One block per trend T1–T14 from the cached fit and calibration.
pub fn verify(g: &Globals, study: Option<&Path>) -> Result<Outcome> {
    let study = load(study)?;
    let opts = g.upstream_options();
    let runner = Runner::new(&study, &opts);
    let fit = runner.load(StageKind::Fit, &artifact::FIT)?;
    let cal = runner.load(StageKind::Calibrate, &artifact::CALIBRATED)?;
    let mut out = Outcome::default();
    let mut failed = Vec::new();
    for r in &evaluate(&fit, &Evidence::of(&cal)) {
        let required = study.required_trends.contains(&r.id);
        out.line(format!(
            "{:>4} {:<15} {}{}\n     paper: {}\n     measured: {}\n     measure: {}",
            r.id,
            r.verdict.label(),
            r.claim,
            if required { " [required]" } else { "" },
            r.paper,
            r.measured,
            r.tolerance
        ));
        if required && r.verdict != Verdict::Reproduced {
            failed.push(r.id.clone());
        }
    }
    if !failed.is_empty() {
        out.failure = Some(format!(
            "required trends not reproduced: {}",
            failed.join(", ")
        ));
    }
    Ok(out)
}
