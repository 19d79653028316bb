//! tessellate: mineral seed discs → Voronoi cells labelled with their seed's mineral.

use crate::config::Study;
use crate::error::Result;
use crate::geometry::polygon::area;
use crate::geometry::voronoi::{Tessellation, TessellationStats};
use crate::geometry::{seeds, voronoi};
use crate::pipeline::Instance;
use crate::pipeline::artifact::{TESSELLATION, TESSELLATION_STATS};
use crate::pipeline::cache::Outputs;
use crate::pipeline::plan::tessellation_domain;
use crate::pipeline::stage::{Context, Stage};
use serde::{Deserialize, Serialize};

/// The stage.
pub struct Tessellate;

/// What the stage reads of the study.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Params {
    /// Master seed.
    pub seed: u64,
    /// Replica.
    pub replica: u32,
    /// Per mineral: target area fraction [-].
    pub area_fractions: Vec<f64>,
    /// Per mineral: seed-diameter range (min, max) [m].
    pub seed_diameters_m: Vec<(f64, f64)>,
    /// Domain half-width [m].
    pub domain_half_width_m: f64,
    /// Domain half-height [m].
    pub domain_half_height_m: f64,
}

/// Iterations of the seed-share correction.
const SHARE_ITERATIONS: usize = 8;
/// Stop when every cell area fraction is this close to its target [-].
const SHARE_TOLERANCE: f64 = 0.005;

fn cell_fractions(seeds: &[seeds::Seed], cells: &[voronoi::Cell], n: usize) -> Vec<f64> {
    let mut a = vec![0.0; n];
    for (s, c) in seeds.iter().zip(cells) {
        a[s.mineral as usize] += area(&c.vertices);
    }
    let total: f64 = a.iter().sum();
    a.iter().map(|v| v / total).collect()
}

impl Stage for Tessellate {
    const NAME: &'static str = "tessellate";
    const VERSION: u32 = 2;

    type Params = Params;

    fn params(study: &Study, at: &Instance) -> Params {
        let (hx, hy) = tessellation_domain(study);
        Params {
            seed: study.seed,
            replica: at.replica.unwrap_or(0),
            area_fractions: study.area_fractions(),
            seed_diameters_m: study.seed_diameters(),
            domain_half_width_m: hx,
            domain_half_height_m: hy,
        }
    }

    fn run(p: &Params, _: &Context) -> Result<Outputs> {
        let (hx, hy) = (p.domain_half_width_m, p.domain_half_height_m);
        let mut rng = crate::rng::stream(p.seed, Self::NAME, "", p.replica);
        let targets = &p.area_fractions;
        let n = targets.len();
        // Voronoi cells do not inherit the seed-disc area fractions (small seeds are numerous and
        // each gets a cell sized by its spacing, not its disc), so the seed-area shares are
        // corrected until the *cell* area fractions match the targets.
        let mut shares = targets.clone();
        let mut best: Option<(f64, Vec<seeds::Seed>, Vec<voronoi::Cell>)> = None;
        for _ in 0..SHARE_ITERATIONS {
            let seeds = seeds::generate(&p.seed_diameters_m, &shares, hx, hy, &mut rng)?;
            let sites: Vec<_> = seeds.iter().map(|s| s.centre).collect();
            let cells = voronoi::cells(&sites, hx, hy)?;
            let fr = cell_fractions(&seeds, &cells, n);
            let err = fr
                .iter()
                .zip(targets)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            let better = best.as_ref().is_none_or(|b| err < b.0);
            for ((s, t), f) in shares.iter_mut().zip(targets).zip(&fr) {
                *s *= if *f > 0.0 { t / f } else { 2.0 };
            }
            let total: f64 = shares.iter().sum();
            shares.iter_mut().for_each(|s| *s /= total);
            if better {
                best = Some((err, seeds, cells));
            }
            if err < SHARE_TOLERANCE {
                break;
            }
        }
        let (_, seeds, cells) = best.expect("at least one iteration");
        let mut seed_area = vec![0.0; n];
        let mut cell_area = vec![0.0; n];
        for (s, c) in seeds.iter().zip(&cells) {
            seed_area[s.mineral as usize] += std::f64::consts::PI * s.radius * s.radius;
            cell_area[s.mineral as usize] += area(&c.vertices);
        }
        let total_seed: f64 = seed_area.iter().sum();
        let total_cell: f64 = cell_area.iter().sum();
        let stats = TessellationStats {
            cells: cells.len(),
            tiling_error: total_cell / (4.0 * hx * hy) - 1.0,
            seed_fractions: seed_area.iter().map(|a| a / total_seed).collect(),
            cell_fractions: cell_area.iter().map(|a| a / total_cell).collect(),
        };
        let t = Tessellation {
            half_width: hx,
            half_height: hy,
            seeds,
            cells,
        };
        Ok(Outputs::from([
            TESSELLATION.output(&t)?,
            TESSELLATION_STATS.output(&stats)?,
        ]))
    }
}
