//! pack: the disc packing of one replica's vessel (shared by every case of the replica).

use crate::error::Result;
use crate::packing::pack::pack;
use crate::pipeline::cache::Outputs;
use crate::pipeline::stage::{Context, Stage, json};

/// The stage.
pub struct Pack;

impl Stage for Pack {
    const NAME: &'static str = "pack";
    const VERSION: u32 = 3;

    fn run(ctx: &Context) -> Result<Outputs> {
        let kind = ctx
            .instance
            .specimen
            .expect("pack instances have a specimen");
        let sp = &ctx.study.specimen;
        let (w, h) = match kind {
            crate::pipeline::plan::SpecimenKind::Ucs => (sp.ucs_width, sp.ucs_height),
            crate::pipeline::plan::SpecimenKind::Brazilian => {
                (sp.brazilian_diameter, sp.brazilian_diameter)
            }
        };
        let replica = ctx.instance.replica.unwrap_or(0);
        let mut rng = crate::rng::stream(ctx.study.seed, Self::NAME, kind.label(), replica);
        let packing = pack(w, h, &ctx.study.particles, &mut rng)?;
        Ok(Outputs::from([
            ("stats.json".to_string(), json(&packing.stats)),
            ("packing.json".to_string(), json(&packing)),
        ]))
    }
}
