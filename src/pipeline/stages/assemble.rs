//! assemble: grain assignment and the bonded contact network of one case's specimen.

use crate::config::Study;
use crate::error::Result;
use crate::export::vtk;
use crate::geometry::mtm::Grain;
use crate::packing::Packing;
use crate::packing::assemble::{Outline, assemble};
use crate::pipeline::artifact::{ASSEMBLY_STATS, GRAINS, PACKING, SPECIMEN, files};
use crate::pipeline::cache::Outputs;
use crate::pipeline::stage::{Context, Stage, StageKind};
use crate::pipeline::{Instance, SpecimenKind};
use serde::{Deserialize, Serialize};

/// The stage.
pub struct Assemble;

/// What the stage reads of the study.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Params {
    /// Master seed.
    pub seed: u64,
    /// Replica.
    pub replica: u32,
    /// Names the random stream: `<specimen>-<case>`.
    pub stream: String,
    /// The specimen outline the packing is trimmed to.
    pub outline: Outline,
    /// Installation gap g_i as a fraction of min(R1, R2) [-].
    pub installation_gap_ratio: f64,
}

impl Stage for Assemble {
    const NAME: &'static str = "assemble";
    const VERSION: u32 = 7;
    type Params = Params;

    fn params(study: &Study, at: &Instance) -> Params {
        let sp = &study.specimen;
        let kind = at.specimen.expect("assemble instances have a specimen");
        Params {
            seed: study.seed,
            replica: at.replica.unwrap_or(0),
            stream: format!(
                "{}-{}",
                kind.label(),
                at.case.map(|c| c.label()).unwrap_or_default()
            ),
            outline: match kind {
                SpecimenKind::Ucs => Outline::Rectangle(sp.ucs_width, sp.ucs_height),
                SpecimenKind::Brazilian => Outline::Disc(sp.brazilian_diameter),
            },
            installation_gap_ratio: study.particles.installation_gap_ratio,
        }
    }

    fn run(p: &Params, ctx: &Context) -> Result<Outputs> {
        let grains: Vec<Grain> = ctx.load(ctx.input(StageKind::Transform)?, &GRAINS)?;
        let packing: Packing = ctx.load(ctx.input(StageKind::Pack)?, &PACKING)?;
        let mut rng = crate::rng::stream(p.seed, Self::NAME, &p.stream, p.replica);
        let s = assemble(
            &grains,
            &packing,
            p.outline,
            p.installation_gap_ratio,
            &mut rng,
        )?;
        Ok(Outputs::from([
            ASSEMBLY_STATS.output(&s.stats)?,
            (
                files::SPECIMEN_VTP.to_string(),
                vtk::specimen(&s, &ctx.case_meta()),
            ),
            SPECIMEN.output(&s)?,
        ]))
    }
}
