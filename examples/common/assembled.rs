//! What the research examples (`factorial`, `ablation`) read of a study's specimens: the cached
//! assembled specimen of one case and replica, computed with its upstream when missing.

use gbm2d::config::Study;
use gbm2d::packing::AssembledSpecimen;
use gbm2d::pipeline::artifact::SPECIMEN;
use gbm2d::pipeline::{Options, Runner};

/// The specimen of `kind` (`ucs` or `brazilian`) at aspect ratio `ar`, orientation `theta` [deg]
/// and replica `r`.
pub fn specimen_at(
    study: &Study,
    opts: &Options,
    kind: &str,
    (ar, theta): (f64, f64),
    r: u32,
) -> anyhow::Result<AssembledSpecimen> {
    let id = format!("assemble/{kind}-R{ar:.2}-th{theta:03.0}/r{r}");
    let dir = Runner::new(study, opts).run_with_upstream(&id)?;
    Ok(serde_json::from_slice(&std::fs::read(
        dir.join(SPECIMEN.file),
    )?)?)
}

/// The isotropic specimen (R = 1, θ = 0) of a replica.
pub fn specimen(
    study: &Study,
    opts: &Options,
    kind: &str,
    r: u32,
) -> anyhow::Result<AssembledSpecimen> {
    specimen_at(study, opts, kind, (1.0, 0.0), r)
}
