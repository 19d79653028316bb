//! pack: the disc packing of one replica's vessel (shared by every case of the replica).

use crate::config::Study;
use crate::error::Result;
use crate::packing::pack::{SizeLaw, pack};
use crate::pipeline::artifact::{PACK_STATS, PACKING};
use crate::pipeline::cache::Outputs;
use crate::pipeline::stage::{Context, Stage};
use crate::pipeline::{Instance, SpecimenKind};
use serde::{Deserialize, Serialize};

/// The stage.
pub struct Pack;

/// What the stage reads of the study.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Params {
    /// Master seed.
    pub seed: u64,
    /// Replica.
    pub replica: u32,
    /// Which specimen's vessel (names the random stream).
    pub specimen: SpecimenKind,
    /// Vessel width [m].
    pub vessel_width_m: f64,
    /// Vessel height [m].
    pub vessel_height_m: f64,
    /// Radii, porosity and density.
    pub size_law: SizeLaw,
}

impl Stage for Pack {
    const NAME: &'static str = "pack";
    const VERSION: u32 = 3;
    type Params = Params;

    fn params(study: &Study, at: &Instance) -> Params {
        let kind = at.specimen.expect("pack instances have a specimen");
        let sp = &study.specimen;
        let (w, h) = match kind {
            SpecimenKind::Ucs => (sp.ucs_width, sp.ucs_height),
            SpecimenKind::Brazilian => (sp.brazilian_diameter, sp.brazilian_diameter),
        };
        Params {
            seed: study.seed,
            replica: at.replica.unwrap_or(0),
            specimen: kind,
            vessel_width_m: w,
            vessel_height_m: h,
            size_law: (&study.particles).into(),
        }
    }

    fn run(p: &Params, _: &Context) -> Result<Outputs> {
        let mut rng = crate::rng::stream(p.seed, Self::NAME, p.specimen.label(), p.replica);
        let packing = pack(p.vessel_width_m, p.vessel_height_m, &p.size_law, &mut rng)?;
        Ok(Outputs::from([
            PACK_STATS.output(&packing.stats)?,
            PACKING.output(&packing)?,
        ]))
    }
}
