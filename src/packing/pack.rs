//! Disc packing inside a rectangular vessel (physics.md §6.2): radii uniform in [R_min, R_max],
//! balls added until their area reaches (1 − n) of the vessel, placed at random at reduced radii,
//! then grown in stages (PFC4-style radius expansion) and cycled with frictionless linear contacts
//! and local damping until the mean unbalanced-force ratio is ≤ 1e-4.

use crate::config::Particles;
use crate::contact::assignment::NewContacts;
use crate::error::{Error, Result};
use crate::geometry::Point;
use crate::model::{Balls, Wall};
use crate::rng::uniform;
use crate::solver::{Settings, Solver};
use rand_chacha::ChaCha8Rng;

/// Radius factors of the expansion stages.
const STAGES: [f64; 4] = [0.6, 0.8, 0.93, 1.0];
/// Equilibrium criterion of the final stage (PFC `model solve ratio-average 1e-4`).
pub const RATIO_TARGET: f64 = 1e-4;
/// A packing is accepted when its final ratio is at most this [-].
const RATIO_ACCEPTED: f64 = 10.0 * RATIO_TARGET;

/// How long the expansion stages may cycle.
#[derive(Debug, Clone, Copy)]
struct Limits {
    /// Cycle limit of each stage.
    per_stage: u64,
    /// Cycles the final stage may add past `per_stage` while its ratio is above
    /// [`RATIO_ACCEPTED`]: a large packing relaxes over more cycles than a small one, as a wave
    /// crosses more balls (one R_min 0.15 mm UCS vessel of 33.6k balls stood at 1.35e-3 after
    /// the stage limit). A packing accepted within `per_stage` never enters the extension, so its
    /// bytes do not depend on it.
    extra_final: u64,
}

const LIMITS: Limits = Limits {
    per_stage: 40_000,
    extra_final: 160_000,
};
/// Packing stiffness: soft enough for large steps, stiff enough that final overlaps are tiny [Pa].
const PACKING_EMOD: f64 = 1.0e9;

/// A packing: ball centres and radii inside a vessel centred at the origin.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Packing {
    /// Vessel width [m].
    pub width: f64,
    /// Vessel height [m].
    pub height: f64,
    /// Ball centres [m].
    pub centres: Vec<Point>,
    /// Ball radii [m].
    pub radii: Vec<f64>,
    /// Measured properties.
    pub stats: PackStats,
}

/// Measured packing properties.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PackStats {
    /// Number of balls.
    pub balls: usize,
    /// 1 − (ball area inside the vessel, overlaps counted once per ball)/(vessel area) [-].
    pub porosity: f64,
    /// Final mean unbalanced-force ratio [-].
    pub unbalanced_ratio: f64,
    /// Cycles used.
    pub cycles: u64,
    /// Mean number of touching neighbours per ball [-].
    pub mean_coordination: f64,
    /// Largest ball–ball overlap over the smaller radius [-].
    pub max_overlap_ratio: f64,
    /// Balls with fewer than 2 touching neighbours [-].
    pub floaters: usize,
}

/// What packing reads of the study's particles.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SizeLaw {
    /// Minimum ball radius [m].
    pub radius_min_m: f64,
    /// Maximum ball radius [m].
    pub radius_max_m: f64,
    /// Target 2D porosity [-].
    pub porosity: f64,
    /// Ball density [kg/m³].
    pub density_kg_m3: f64,
}

impl From<&Particles> for SizeLaw {
    fn from(p: &Particles) -> SizeLaw {
        SizeLaw {
            radius_min_m: p.radius_min,
            radius_max_m: p.radius_max(),
            porosity: p.porosity,
            density_kg_m3: p.density,
        }
    }
}

/// Radii drawn until the discs cover the solid fraction of the vessel, and their first centres
/// (uniform, inside the vessel at the first stage's scaled radius).
fn seed(width: f64, height: f64, p: &SizeLaw, rng: &mut ChaCha8Rng) -> (Vec<f64>, Vec<Point>) {
    let target = (1.0 - p.porosity) * width * height;
    let mut radii = Vec::new();
    let mut area = 0.0;
    while area < target {
        let r = uniform(rng, p.radius_min_m, p.radius_max_m);
        area += std::f64::consts::PI * r * r;
        radii.push(r);
    }
    let (hx, hy) = (0.5 * width, 0.5 * height);
    let centres: Vec<Point> = radii
        .iter()
        .map(|&r| {
            let s = STAGES[0] * r;
            [uniform(rng, -hx + s, hx - s), uniform(rng, -hy + s, hy - s)]
        })
        .collect();
    (radii, centres)
}

/// Grow the discs through [`STAGES`] to their radii `radii`, each stage cycled to its unbalanced
/// ratio within `limits`; returns the cycles run and the last ratio.
fn grow(s: &mut Solver, radii: &[f64], density: f64, limits: Limits) -> Result<(u64, f64)> {
    let mut cycles = 0;
    let mut ratio = f64::INFINITY;
    for (k, &f) in STAGES.iter().enumerate() {
        for (r, r0) in s.balls.radius.iter_mut().zip(radii) {
            *r = r0 * f;
        }
        let n = s.balls.len();
        for i in 0..n {
            let r = s.balls.radius[i];
            s.balls.mass[i] = density * std::f64::consts::PI * r * r;
            s.balls.inertia[i] = 0.5 * s.balls.mass[i] * r * r;
        }
        s.rebuild();
        s.compute_forces(0.0);
        let last = k + 1 == STAGES.len();
        let goal = if last { RATIO_TARGET } else { 1e-2 };
        let mut steps = 0;
        loop {
            s.run(50)?;
            steps += 50;
            ratio = s.unbalanced_ratio();
            let limit = if last && ratio > RATIO_ACCEPTED {
                limits.per_stage + limits.extra_final
            } else {
                limits.per_stage
            };
            if ratio <= goal || steps >= limit {
                break;
            }
        }
        cycles += steps;
    }
    Ok((cycles, ratio))
}

/// Pack a `width` × `height` vessel [m].
pub fn pack(width: f64, height: f64, p: &SizeLaw, rng: &mut ChaCha8Rng) -> Result<Packing> {
    pack_within(width, height, p, rng, LIMITS)
}

/// [`pack`] with the stages' cycle `limits`.
fn pack_within(
    width: f64,
    height: f64,
    p: &SizeLaw,
    rng: &mut ChaCha8Rng,
    limits: Limits,
) -> Result<Packing> {
    let (rmin, rmax) = (p.radius_min_m, p.radius_max_m);
    let (radii, centres) = seed(width, height, p, rng);
    let (hx, hy) = (0.5 * width, 0.5 * height);
    let walls = vec![
        Wall::new([-hx, -hy], [hx, -hy]),
        Wall::new([hx, -hy], [hx, hy]),
        Wall::new([hx, hy], [-hx, hy]),
        Wall::new([-hx, hy], [-hx, -hy]),
    ];
    let settings = Settings {
        damping: 0.7,
        timestep_safety: 0.8,
        skin: 0.2 * rmin,
        max_speed: 1e4,
        fixed_timestep: None,
    };
    let new = NewContacts::linear(PACKING_EMOD, 1.0, 0.0);
    let scaled: Vec<f64> = radii.iter().map(|r| r * STAGES[0]).collect();
    // Density is irrelevant to the equilibrium reached; use the real one for honest timesteps.
    let mut s = Solver::new(
        Balls::new(&centres, &scaled, p.density_kg_m3),
        walls,
        Vec::new(),
        new,
        settings,
    );
    let (cycles, ratio) = grow(&mut s, &radii, p.density_kg_m3, limits)?;
    if ratio > RATIO_ACCEPTED {
        return Err(Error::Geometry {
            stage: "pack",
            what: format!(
                "packing did not reach equilibrium: unbalanced ratio {ratio:.2e} after {cycles} cycles"
            ),
        });
    }
    let centres: Vec<Point> = (0..s.balls.len()).map(|i| s.balls.position(i)).collect();
    let (centres, radii) = spatial_order(centres, radii, 2.0 * rmax);
    let stats = measure(&centres, &radii, width, height, ratio, cycles);
    Ok(Packing {
        width,
        height,
        centres,
        radii,
        stats,
    })
}

/// Renumber balls row by row of square cells of side `cell` (alternating direction), so that
/// neighbours have nearby indices: the engine's per-ball and per-contact sweeps then stay in cache.
fn spatial_order(centres: Vec<Point>, radii: Vec<f64>, cell: f64) -> (Vec<Point>, Vec<f64>) {
    let y0 = centres.iter().map(|c| c[1]).fold(f64::INFINITY, f64::min);
    let x0 = centres.iter().map(|c| c[0]).fold(f64::INFINITY, f64::min);
    let key = |c: &Point| {
        let row = ((c[1] - y0) / cell) as i64;
        let col = ((c[0] - x0) / cell) as i64;
        (row, if row % 2 == 0 { col } else { -col })
    };
    let mut order: Vec<usize> = (0..centres.len()).collect();
    order.sort_by_key(|&i| (key(&centres[i]), i));
    (
        order.iter().map(|&i| centres[i]).collect(),
        order.iter().map(|&i| radii[i]).collect(),
    )
}

fn measure(centres: &[Point], radii: &[f64], w: f64, h: f64, ratio: f64, cycles: u64) -> PackStats {
    let n = centres.len();
    let solid: f64 = radii.iter().map(|r| std::f64::consts::PI * r * r).sum();
    let mut touching = vec![0usize; n];
    let mut max_overlap: f64 = 0.0;
    let balls = Balls::new(centres, radii, 1.0);
    for (i, js) in crate::solver::candidate_pairs(&balls, 0.0).iter() {
        for &j in js {
            let j = j as usize;
            let d = ((centres[j][0] - centres[i][0]).powi(2)
                + (centres[j][1] - centres[i][1]).powi(2))
            .sqrt();
            let ov = radii[i] + radii[j] - d;
            if ov > 0.0 {
                touching[i] += 1;
                touching[j] += 1;
                max_overlap = max_overlap.max(ov / radii[i].min(radii[j]));
            }
        }
    }
    PackStats {
        balls: n,
        porosity: 1.0 - solid / (w * h),
        unbalanced_ratio: ratio,
        cycles,
        mean_coordination: touching.iter().sum::<usize>() as f64 / n.max(1) as f64,
        max_overlap_ratio: max_overlap,
        floaters: touching.iter().filter(|&&t| t < 2).count(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A packing whose final stage has not settled at the stage limit keeps cycling, and only
    /// until it is accepted: with no extension the same vessel is refused.
    #[test]
    fn an_unsettled_final_stage_cycles_past_the_stage_limit_until_accepted() {
        let law = SizeLaw {
            radius_min_m: 5e-4,
            radius_max_m: 8.3e-4,
            porosity: 0.14,
            density_kg_m3: 2650.0,
        };
        let at = |limits: Limits| {
            let mut rng = crate::rng::stream(1, "test", "pack", 0);
            pack_within(0.02, 0.04, &law, &mut rng, limits)
        };
        let short = Limits {
            per_stage: 100,
            extra_final: 0,
        };
        assert!(at(short).is_err(), "100 cycles a stage settled the vessel");
        let p = at(Limits {
            extra_final: 200_000,
            ..short
        })
        .unwrap();
        assert!(p.stats.unbalanced_ratio <= RATIO_ACCEPTED, "{:?}", p.stats);
        assert!(p.stats.cycles > 4 * 100, "{:?}", p.stats);
    }
}
