//! Mineral balance inside each specimen outline: relabel whole grains until the mineral area
//! fractions inside every outline are within a tolerance of the targets.
//!
//! Why: the tessellation holds the target fractions over its whole domain (which is larger than any
//! specimen, so that the stretched and rotated cells still cover it), but a specimen sees a sample
//! of a few hundred grains, and which grains fall inside changes with R and θ. In the quick study
//! that sampling put quartz 3.3 points (11 % relative) below its target at θ = 90°. Relabelling a
//! few whole grains, leaving the geometry alone, is the phase-fraction matching that microstructure
//! generators do; the number of relabelled grains is reported.
//!
//! The moves are greedy and deterministic: each step relabels the one grain whose new mineral most
//! reduces J = Σ_outlines Σ_minerals ((f − f_target)/f_target)², ties to the lowest grain index and
//! mineral. A grain only takes a mineral whose seed-diameter range holds its own seed's diameter,
//! so the minerals keep their grain sizes; when no such move improves J, any improving move is
//! taken. It stops once every relative deviation is within the tolerance or no move improves J.

/// Relative deviation of a mineral fraction the balance aims at [-]: inside the ±3 % that the
/// geometry checks require, with a margin.
pub const BALANCE_TOLERANCE: f64 = 0.02;

/// The outcome of [`balance`].
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Balanced {
    /// Grains whose mineral changed.
    pub relabelled: usize,
    /// Mineral area fractions per outline before relabelling [-].
    pub before: Vec<Vec<f64>>,
    /// Mineral area fractions per outline after relabelling [-].
    pub after: Vec<Vec<f64>>,
}

/// What the grains are balanced against.
pub struct Targets<'a> {
    /// Target area fraction per mineral [-].
    pub fractions: &'a [f64],
    /// Seed-diameter range per mineral [m].
    pub diameter_ranges: &'a [(f64, f64)],
    /// Largest accepted |f − f_target|/f_target [-].
    pub tolerance: f64,
}

/// The fixed data of one balancing: the grains' areas per outline and seed diameters, the
/// targets, each outline's total area.
struct Problem<'a> {
    diameters: &'a [f64],
    areas: &'a [Vec<f64>],
    targets: &'a Targets<'a>,
    totals: Vec<f64>,
}

impl Problem<'_> {
    /// Outline o's term of J for mineral k holding area a.
    fn term(&self, o: usize, k: usize, a: f64) -> f64 {
        let t = self.targets.fractions[k];
        ((a / self.totals[o] - t) / t).powi(2)
    }

    /// Whether grain g's seed size fits mineral k's seed-diameter range.
    fn fits(&self, g: usize, k: usize) -> bool {
        let (lo, hi) = self.targets.diameter_ranges[k];
        // Seed diameters are drawn inside the range; allow for rounding at its ends.
        self.diameters[g] >= lo * (1.0 - 1e-9) && self.diameters[g] <= hi * (1.0 + 1e-9)
    }

    /// Every mineral fraction of every outline within tolerance.
    fn within(&self, per_mineral: &[Vec<f64>]) -> bool {
        per_mineral.iter().enumerate().all(|(o, m)| {
            m.iter().enumerate().all(|(k, &a)| {
                let t = self.targets.fractions[k];
                ((a / self.totals[o] - t) / t).abs() <= self.targets.tolerance
            })
        })
    }

    /// The relabelling (grain, mineral) that lowers J most, preferring size-compatible ones.
    fn best_move(&self, minerals: &[u8], per_mineral: &[Vec<f64>]) -> Option<(usize, usize)> {
        let n = self.targets.fractions.len();
        // Best (ΔJ, grain, mineral) among size-compatible moves and among all moves.
        let mut best: [Option<(f64, usize, usize)>; 2] = [None, None];
        for g in 0..minerals.len() {
            let from = minerals[g] as usize;
            if self.areas.iter().all(|a| a[g] == 0.0) {
                continue;
            }
            for to in (0..n).filter(|&k| k != from) {
                let dj: f64 = (0..self.areas.len())
                    .map(|o| {
                        let (a, pm) = (self.areas[o][g], &per_mineral[o]);
                        self.term(o, from, pm[from] - a) + self.term(o, to, pm[to] + a)
                            - self.term(o, from, pm[from])
                            - self.term(o, to, pm[to])
                    })
                    .sum();
                if dj >= 0.0 {
                    continue;
                }
                for (slot, ok) in best.iter_mut().zip([self.fits(g, to), true]) {
                    if ok && slot.is_none_or(|(b, _, _)| dj < b) {
                        *slot = Some((dj, g, to));
                    }
                }
            }
        }
        best[0].or(best[1]).map(|(_, g, to)| (g, to))
    }
}

/// Relabel grains in place. `areas[o][g]` is the area of grain g inside outline o [m²];
/// `diameters[g]` is the diameter of grain g's seed [m].
pub fn balance(
    minerals: &mut [u8],
    diameters: &[f64],
    areas: &[Vec<f64>],
    targets: &Targets,
) -> Balanced {
    let n = targets.fractions.len();
    let problem = Problem {
        diameters,
        areas,
        targets,
        totals: areas.iter().map(|a| a.iter().sum()).collect(),
    };
    let mut per_mineral: Vec<Vec<f64>> = areas
        .iter()
        .map(|a| {
            let mut m = vec![0.0; n];
            for (g, &x) in a.iter().enumerate() {
                m[minerals[g] as usize] += x;
            }
            m
        })
        .collect();
    let fractions = |pm: &[Vec<f64>]| -> Vec<Vec<f64>> {
        pm.iter()
            .zip(&problem.totals)
            .map(|(m, t)| m.iter().map(|x| x / t).collect())
            .collect()
    };
    let before = fractions(&per_mineral);
    let mut relabelled = vec![false; minerals.len()];
    // Each accepted move lowers J strictly, so this terminates; the bound is a guard.
    for _ in 0..minerals.len() {
        if problem.within(&per_mineral) {
            break;
        }
        let Some((g, to)) = problem.best_move(minerals, &per_mineral) else {
            break;
        };
        let from = minerals[g] as usize;
        for (o, pm) in per_mineral.iter_mut().enumerate() {
            pm[from] -= areas[o][g];
            pm[to] += areas[o][g];
        }
        minerals[g] = to as u8;
        relabelled[g] = true;
    }
    Balanced {
        relabelled: relabelled.iter().filter(|&&r| r).count(),
        after: fractions(&per_mineral),
        before,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relabels_the_fewest_grains_that_bring_each_outline_within_tolerance() {
        // Ten unit grains, targets 0.5/0.5, all of mineral 0: five moves are needed, and a grain
        // outside the outline (area 0) is never touched.
        let mut m = vec![0u8; 11];
        let mut areas = vec![vec![1.0; 11]];
        areas[0][10] = 0.0;
        let d = vec![1e-3; 11];
        let t = Targets {
            fractions: &[0.5, 0.5],
            diameter_ranges: &[(1e-3, 1e-3), (1e-3, 1e-3)],
            tolerance: 0.01,
        };
        let b = balance(&mut m, &d, &areas, &t);
        assert_eq!(b.relabelled, 5);
        assert_eq!(b.before, vec![vec![1.0, 0.0]]);
        assert_eq!(b.after, vec![vec![0.5, 0.5]]);
        assert_eq!(m[10], 0);
    }

    #[test]
    fn prefers_grains_whose_seed_size_fits_the_new_mineral() {
        // Mineral 1 has small seeds only: the small grain is relabelled, not the large one.
        let mut m = vec![0u8, 0, 0, 1];
        let areas = vec![vec![1.0, 1.0, 1.0, 1.0]];
        let d = vec![4e-3, 4e-3, 2e-3, 2e-3];
        let t = Targets {
            fractions: &[0.5, 0.5],
            diameter_ranges: &[(3e-3, 4e-3), (2e-3, 2e-3)],
            tolerance: 0.01,
        };
        let b = balance(&mut m, &d, &areas, &t);
        assert_eq!((b.relabelled, m), (1, vec![0, 0, 1, 1]));
    }

    #[test]
    fn does_nothing_when_already_within_tolerance() {
        let mut m = vec![0u8, 1, 0, 1];
        let areas = vec![vec![1.0, 1.0, 1.05, 1.0]];
        let t = Targets {
            fractions: &[0.5, 0.5],
            diameter_ranges: &[(0.0, 1.0), (0.0, 1.0)],
            tolerance: 0.03,
        };
        let b = balance(&mut m, &[1e-3; 4], &areas, &t);
        assert_eq!(b.relabelled, 0);
        assert_eq!(m, vec![0, 1, 0, 1]);
    }
}
