//! Mineral seed discs (paper §2.3 step 1): one group of discs per mineral with the mineral's seed
//! diameter range, disc-area fractions equal to the mineral area fractions, placed at random in the
//! tessellation domain and relaxed until no two discs overlap. Their centres seed the Voronoi cells.

use super::Point;
use crate::error::{Error, Result};
use crate::rng::uniform;
use rand_chacha::ChaCha8Rng;

/// Disc area over domain area before relaxation [-]: dense enough that cells scale with disc size,
/// loose enough (2D random close packing is ≈ 0.84) that the relaxation always succeeds.
pub const SEED_PACKING_FRACTION: f64 = 0.70;

/// One mineral seed disc.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Seed {
    /// Centre [m].
    pub centre: Point,
    /// Radius [m].
    pub radius: f64,
    /// Mineral index.
    pub mineral: u8,
}

/// Draw and relax the seeds over the rectangle `[-hx, hx] × [-hy, hy]` [m]; mineral m draws its
/// diameters uniformly from `diameters[m]` = (min, max) [m] and gets the share `shares[m]` of the
/// total seed-disc area.
pub fn generate(
    diameters: &[(f64, f64)],
    shares: &[f64],
    hx: f64,
    hy: f64,
    rng: &mut ChaCha8Rng,
) -> Result<Vec<Seed>> {
    let domain_area = 4.0 * hx * hy;
    let target_total = SEED_PACKING_FRACTION * domain_area;
    let mut placed = vec![0.0; diameters.len()];
    let mut seeds = Vec::new();
    let mut total = 0.0;
    while total < target_total {
        // The mineral furthest below its share gets the next disc: fractions hold at any count.
        let m = (0..diameters.len())
            .max_by(|&a, &b| {
                let da = shares[a] - placed[a] / target_total;
                let db = shares[b] - placed[b] / target_total;
                da.total_cmp(&db).then(b.cmp(&a))
            })
            .unwrap_or(0);
        let (lo, hi) = diameters[m];
        let d = uniform(rng, lo, hi.max(lo));
        let r = 0.5 * d;
        let centre = [uniform(rng, -hx + r, hx - r), uniform(rng, -hy + r, hy - r)];
        let a = std::f64::consts::PI * r * r;
        placed[m] += a;
        total += a;
        seeds.push(Seed {
            centre,
            radius: r,
            mineral: m as u8,
        });
        if seeds.len() > 2_000_000 {
            return Err(Error::Geometry {
                stage: "tessellate",
                what: "more than 2e6 mineral seeds: the domain is far larger than the seed sizes"
                    .into(),
            });
        }
    }
    relax(&mut seeds, hx, hy)?;
    Ok(seeds)
}

/// Push overlapping discs apart (Jacobi sweeps over a cell grid, so the result does not depend on
/// visiting order) until the largest overlap is below 1e-4 of the smallest radius.
fn relax(seeds: &mut [Seed], hx: f64, hy: f64) -> Result<()> {
    let rmax = seeds.iter().map(|s| s.radius).fold(0.0, f64::max);
    let rmin = seeds.iter().map(|s| s.radius).fold(f64::INFINITY, f64::min);
    let cell = 2.0 * rmax;
    let nx = ((2.0 * hx / cell).ceil() as usize).max(1);
    let ny = ((2.0 * hy / cell).ceil() as usize).max(1);
    let mut shift = vec![[0.0f64; 2]; seeds.len()];
    for _sweep in 0..5000 {
        let mut heads = vec![Vec::<u32>::new(); nx * ny];
        let cell_of = |p: Point| {
            let cx = (((p[0] + hx) / cell) as usize).min(nx - 1);
            let cy = (((p[1] + hy) / cell) as usize).min(ny - 1);
            (cx, cy)
        };
        for (k, s) in seeds.iter().enumerate() {
            let (cx, cy) = cell_of(s.centre);
            heads[cy * nx + cx].push(k as u32);
        }
        shift.iter_mut().for_each(|v| *v = [0.0, 0.0]);
        let mut worst = 0.0f64;
        for (k, s) in seeds.iter().enumerate() {
            let (cx, cy) = cell_of(s.centre);
            for gy in cy.saturating_sub(1)..=(cy + 1).min(ny - 1) {
                for gx in cx.saturating_sub(1)..=(cx + 1).min(nx - 1) {
                    for &j in &heads[gy * nx + gx] {
                        let j = j as usize;
                        if j == k {
                            continue;
                        }
                        let o = &seeds[j];
                        let dx = s.centre[0] - o.centre[0];
                        let dy = s.centre[1] - o.centre[1];
                        let d = (dx * dx + dy * dy).sqrt();
                        let overlap = s.radius + o.radius - d;
                        if overlap > 0.0 {
                            worst = worst.max(overlap);
                            let (ux, uy) = if d > 0.0 {
                                (dx / d, dy / d)
                            } else {
                                (1.0, 0.0)
                            };
                            // Each disc of the pair moves half the overlap (slightly more to converge).
                            shift[k][0] += 0.55 * overlap * ux;
                            shift[k][1] += 0.55 * overlap * uy;
                        }
                    }
                }
            }
        }
        if worst < 1e-4 * rmin {
            return Ok(());
        }
        for (s, d) in seeds.iter_mut().zip(&shift) {
            s.centre[0] = (s.centre[0] + d[0]).clamp(-hx + s.radius, hx - s.radius);
            s.centre[1] = (s.centre[1] + d[1]).clamp(-hy + s.radius, hy - s.radius);
        }
    }
    Err(Error::Geometry {
        stage: "tessellate",
        what: "mineral seed discs did not relax to a non-overlapping arrangement in 5000 sweeps"
            .into(),
    })
}
