//! transform: the MTM stretch and rotation of every cell, clipped views of the specimens, shape
//! mineral balance inside both specimen outlines, statistics, and the grain geometry as plain
//! polygon text and DXF for PFC users.

use super::tessellate::Tessellation;
use crate::error::Result;
use crate::export::{dxf, polygon_text};
use crate::geometry::balance::{Targets, balance};
use crate::geometry::mtm::{Grain, Mtm, transform_cells};
use crate::geometry::polygon::{area, clip_convex, disc, rectangle};
use crate::geometry::stats::{ShapeSummary, summarize};
use crate::pipeline::cache::Outputs;
use crate::pipeline::stage::{Context, Stage, StageKind, json};
use serde::{Deserialize, Serialize};

/// The stage.
pub struct Transform;

/// Measured properties of one case.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct TransformStats {
    /// Target aspect ratio [-].
    pub aspect_ratio: f64,
    /// Target orientation [deg].
    pub orientation_deg: f64,
    /// Shape statistics of the grains lying wholly inside the UCS specimen.
    pub shape: ShapeSummary,
    /// Largest relative change of a cell's area under the map [-].
    pub max_area_change: f64,
    /// Mineral area fractions inside the UCS specimen [-].
    pub ucs_fractions: Vec<f64>,
    /// Mineral area fractions inside the Brazilian disc [-].
    pub brazilian_fractions: Vec<f64>,
    /// The same two before the mineral balance [-].
    pub unbalanced_fractions: [Vec<f64>; 2],
    /// Grains relabelled by the mineral balance.
    pub relabelled_grains: usize,
    /// Grains intersecting the UCS specimen.
    pub ucs_grains: usize,
}

/// Sides of the polygon standing in for the Brazilian disc when clipping.
const DISC_SIDES: usize = 512;

/// Relative deviation of a mineral fraction the balance aims at [-]: inside the ±3 % that the
/// geometry checks require, with a margin.
pub const BALANCE_TOLERANCE: f64 = 0.02;

/// Clip every grain to a convex region; returns (grain index, clipped polygon) for non-empty ones.
pub fn clip_all(grains: &[Grain], region: &[[f64; 2]]) -> Vec<(usize, Vec<[f64; 2]>)> {
    grains
        .iter()
        .enumerate()
        .filter_map(|(k, g)| {
            let c = clip_convex(&g.polygon, region);
            (c.len() >= 3).then_some((k, c))
        })
        .collect()
}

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
    const VERSION: u32 = 2;

    fn run(ctx: &Context) -> Result<Outputs> {
        let case = ctx.instance.case.expect("transform instances have a case");
        let t: Tessellation =
            ctx.read_json(ctx.input(StageKind::Tessellate)?, "tessellation.json")?;
        let map = Mtm::new(case.aspect_ratio, case.orientation_deg.to_radians());
        let mut minerals: Vec<u8> = t.seeds.iter().map(|s| s.mineral).collect();
        let mut grains = transform_cells(&t.cells, &minerals, &map);
        let max_area_change = t
            .cells
            .iter()
            .zip(&grains)
            .map(|(c, g)| (area(&g.polygon) / area(&c.vertices) - 1.0).abs())
            .fold(0.0, f64::max);
        let sp = &ctx.study.specimen;
        let rect = rectangle(sp.ucs_width, sp.ucs_height);
        let ucs = clip_all(&grains, &rect);
        let braz = clip_all(&grains, &disc(0.5 * sp.brazilian_diameter, DISC_SIDES));
        let m = &ctx.study.minerals;
        let targets: Vec<f64> = m.iter().map(|x| x.area_fraction).collect();
        let ranges: Vec<(f64, f64)> = m
            .iter()
            .map(|x| (x.seed_diameter_min, x.seed_diameter_max))
            .collect();
        let diameters: Vec<f64> = t.seeds.iter().map(|s| 2.0 * s.radius).collect();
        let balanced = balance(
            &mut minerals,
            &diameters,
            &[areas_inside(&grains, &ucs), areas_inside(&grains, &braz)],
            &Targets {
                fractions: &targets,
                diameter_ranges: &ranges,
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
        let shorts: Vec<&str> = ctx
            .study
            .minerals
            .iter()
            .map(|m| m.short.as_str())
            .collect();
        let clipped: Vec<(u8, Vec<[f64; 2]>)> = ucs
            .iter()
            .map(|(k, p)| (grains[*k].mineral, p.clone()))
            .collect();
        Ok(Outputs::from([
            ("grains.json".to_string(), json(&grains)),
            ("stats.json".to_string(), json(&stats)),
            (
                "ucs_grains.txt".to_string(),
                polygon_text::write(&clipped, &shorts).into_bytes(),
            ),
            (
                "ucs_grains.dxf".to_string(),
                dxf::write(&clipped, &shorts).into_bytes(),
            ),
        ]))
    }
}
