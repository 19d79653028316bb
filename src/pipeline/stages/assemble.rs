//! assemble: grain assignment and the bonded contact network of one case's specimen.

use crate::error::Result;
use crate::export::vtk;
use crate::geometry::mtm::Grain;
use crate::packing::Packing;
use crate::packing::assemble::{Outline, assemble};
use crate::pipeline::cache::Outputs;
use crate::pipeline::plan::SpecimenKind;
use crate::pipeline::stage::{Context, Stage, StageKind, json};

/// The stage.
pub struct Assemble;

impl Stage for Assemble {
    const NAME: &'static str = "assemble";
    const VERSION: u32 = 2;

    fn run(ctx: &Context) -> Result<Outputs> {
        let grains: Vec<Grain> = ctx.read_json(ctx.input(StageKind::Transform)?, "grains.json")?;
        let packing: Packing = ctx.read_json(ctx.input(StageKind::Pack)?, "packing.json")?;
        let sp = &ctx.study.specimen;
        let outline = match ctx
            .instance
            .specimen
            .expect("assemble instances have a specimen")
        {
            SpecimenKind::Ucs => Outline::Rectangle(sp.ucs_width, sp.ucs_height),
            SpecimenKind::Brazilian => Outline::Disc(sp.brazilian_diameter),
        };
        let inst = ctx.instance;
        let label = format!(
            "{}-{}",
            inst.specimen.map_or("", |k| k.label()),
            inst.case.map(|c| c.label()).unwrap_or_default()
        );
        let mut rng = crate::rng::stream(
            ctx.study.seed,
            Self::NAME,
            &label,
            inst.replica.unwrap_or(0),
        );
        let s = assemble(
            &grains,
            &packing,
            outline,
            ctx.study.particles.installation_gap_ratio,
            &mut rng,
        )?;
        Ok(Outputs::from([
            ("stats.json".to_string(), json(&s.stats)),
            ("specimen.vtp".to_string(), vtk::specimen(&s).into_bytes()),
            ("specimen.json".to_string(), json(&s)),
        ]))
    }
}
