//! transform: the MTM stretch and rotation of every cell, clipped views of the specimens, shape
//! statistics and the mineral balance inside both specimen outlines. (The grain files for PFC users
//! are written by the figures stage, which knows which grains hold balls.)

use crate::config::{Specimen, Study};
use crate::error::Result;
use crate::geometry::balance::{BALANCE_TOLERANCE, Targets, balance};
use crate::geometry::mtm::{Grain, Mtm, TransformStats, clip_all, transform_cells};
use crate::geometry::polygon::{area, disc, rectangle};
use crate::geometry::stats::summarize;
use crate::geometry::voronoi::Tessellation;
use crate::pipeline::artifact::{GRAINS, TESSELLATION, TRANSFORM_STATS};
use crate::pipeline::cache::Outputs;
use crate::pipeline::stage::{Context, Stage, StageKind};
use crate::pipeline::{Case, Instance};
use serde::{Deserialize, Serialize};

/// The stage.
pub struct Transform;

/// What the stage reads of the study.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Params {
    /// The case.
    pub case: Case,
    /// Specimen outlines the grains are clipped to and balanced in.
    pub specimen: Specimen,
    /// Per mineral: target area fraction [-].
    pub area_fractions: Vec<f64>,
    /// Per mineral: seed-diameter range (min, max) [m].
    pub seed_diameters_m: Vec<(f64, f64)>,
}

/// Sides of the polygon standing in for the Brazilian disc when clipping.
const DISC_SIDES: usize = 512;

/// Area of every grain inside a clipped outline [m²] (0 outside).
fn areas_inside(grains: &[Grain], clipped: &[(usize, Vec<[f64; 2]>)]) -> Vec<f64> {
    let mut a = vec![0.0; grains.len()];
    for (k, p) in clipped {
        a[*k] = area(p);
    }
    a
}

impl Stage for Transform {
    const NAME: &'static str = "transform";
    const VERSION: u32 = 3;

    type Params = Params;

    fn params(study: &Study, at: &Instance) -> Params {
        Params {
            case: at.case.expect("transform instances have a case"),
            specimen: study.specimen,
            area_fractions: study.area_fractions(),
            seed_diameters_m: study.seed_diameters(),
        }
    }

    fn run(p: &Params, ctx: &Context) -> Result<Outputs> {
        let case = p.case;
        let t: Tessellation = ctx.load(ctx.input(StageKind::Tessellate)?, &TESSELLATION)?;
        let map = Mtm::new(case.aspect_ratio, case.orientation_deg.to_radians());
        let mut minerals: Vec<u8> = t.seeds.iter().map(|s| s.mineral).collect();
        let mut grains = transform_cells(&t.cells, &minerals, &map);
        let max_area_change = t
            .cells
            .iter()
            .zip(&grains)
            .map(|(c, g)| (area(&g.polygon) / area(&c.vertices) - 1.0).abs())
            .fold(0.0, f64::max);
        let sp = &p.specimen;
        let rect = rectangle(sp.ucs_width, sp.ucs_height);
        let ucs = clip_all(&grains, &rect);
        let braz = clip_all(&grains, &disc(0.5 * sp.brazilian_diameter, DISC_SIDES));
        let diameters: Vec<f64> = t.seeds.iter().map(|s| 2.0 * s.radius).collect();
        let balanced = balance(
            &mut minerals,
            &diameters,
            &[areas_inside(&grains, &ucs), areas_inside(&grains, &braz)],
            &Targets {
                fractions: &p.area_fractions,
                diameter_ranges: &p.seed_diameters_m,
                tolerance: BALANCE_TOLERANCE,
            },
        );
        for (g, &k) in grains.iter_mut().zip(&minerals) {
            g.mineral = k;
        }
        let [before_ucs, before_braz] =
            <[Vec<f64>; 2]>::try_from(balanced.before).expect("two outlines were balanced");
        let [ucs_fractions, brazilian_fractions] =
            <[Vec<f64>; 2]>::try_from(balanced.after).expect("two outlines were balanced");
        let inside: Vec<&[[f64; 2]]> = ucs
            .iter()
            .filter(|(k, p)| (area(p) - area(&grains[*k].polygon)).abs() <= 1e-12 * area(p).abs())
            .map(|(k, _)| grains[*k].polygon.as_slice())
            .collect();
        let stats = TransformStats {
            aspect_ratio: case.aspect_ratio,
            orientation_deg: case.orientation_deg,
            shape: summarize(inside),
            max_area_change,
            ucs_fractions,
            brazilian_fractions,
            unbalanced_fractions: [before_ucs, before_braz],
            relabelled_grains: balanced.relabelled,
            ucs_grains: ucs.len(),
        };
        Ok(Outputs::from([
            GRAINS.output(&grains)?,
            TRANSFORM_STATS.output(&stats)?,
        ]))
    }
}
