//! What a study will need before any stage runs: the balls of its largest specimen, the seeds of a
//! tessellation, and the memory of the simulations that may run at once, checked against what
//! this machine has. A study too large for the machine is refused up front with the estimate and
//! the field that sets it, instead of growing until the machine runs out of memory.

use crate::config::Study;
use crate::error::{Error, Result};
use crate::pipeline::plan::tessellation_domain;
use std::f64::consts::PI;

/// Peak resident bytes per ball of one running test, contacts, grid, histories and the specimen
/// file included. Measured: the cold quick study peaks at 56 MB of resident memory while its
/// calibration runs four tests of ~3,000-ball specimens at once, 4.6 kB per ball with the fixed
/// cost of the process; 4 kB keeps the estimate on the side of not refusing a study that fits.
pub const BYTES_PER_BALL: f64 = 4096.0;
/// Resident bytes per Voronoi cell of a tessellation (seeds, cells, clipped grains, JSON); an
/// estimate of the same order, not measured separately.
pub const BYTES_PER_SEED: f64 = 4096.0;
/// Simulations that may be in memory at once per job: calibration runs a UCS and a Brazilian test
/// of two probes side by side.
const SIMULATIONS_PER_JOB: f64 = 4.0;

/// Estimated sizes of a study.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Footprint {
    /// Balls in the largest packing vessel [-].
    pub balls: f64,
    /// Mineral seeds (Voronoi cells) of one tessellation [-].
    pub seeds: f64,
    /// The tessellation domain is more margin than specimen: the margin, not the seed size,
    /// is what to change when the seeds do not fit.
    pub margin_dominates: bool,
}

impl Footprint {
    /// Estimate from the study alone.
    pub fn of(study: &Study) -> Footprint {
        let s = &study.specimen;
        let vessel = (s.ucs_width * s.ucs_height).max(s.brazilian_diameter.powi(2));
        let (hx, hy) = tessellation_domain(study);
        let seed_area = crate::geometry::seeds::SEED_PACKING_FRACTION * 4.0 * hx * hy;
        let seeds = study
            .minerals
            .iter()
            .map(|m| {
                let (lo, hi) = (m.seed_diameter_min, m.seed_diameter_max);
                m.area_fraction * seed_area / (PI * (lo * lo + lo * hi + hi * hi) / 12.0)
            })
            .sum();
        Footprint {
            balls: study.particles.balls_in(vessel),
            seeds,
            margin_dominates: study.domain_margin > hy - study.domain_margin,
        }
    }

    /// Peak resident bytes when `jobs` instances run at once [B].
    pub fn bytes(&self, jobs: usize) -> f64 {
        let per_job =
            (SIMULATIONS_PER_JOB * self.balls * BYTES_PER_BALL).max(self.seeds * BYTES_PER_SEED);
        per_job * jobs as f64
    }

    /// Refuse a study whose runs would not fit in `available` bytes of memory.
    pub fn check(&self, source_name: &str, jobs: usize, available: f64) -> Result<()> {
        let need = self.bytes(jobs);
        if need <= available {
            return Ok(());
        }
        let gib = |b: f64| b / (1u64 << 30) as f64;
        let (field, what) =
            if SIMULATIONS_PER_JOB * self.balls * BYTES_PER_BALL >= self.seeds * BYTES_PER_SEED {
                (
                    "particles.radius_min_mm",
                    format!("{:.3e} balls in the largest specimen", self.balls),
                )
            } else {
                (
                    if self.margin_dominates {
                        "tessellation.domain_margin_mm"
                    } else {
                        "minerals[*].seed_diameter_min_mm"
                    },
                    format!("{:.3e} mineral seeds per tessellation", self.seeds),
                )
            };
        Err(Error::config(
            source_name,
            field,
            None,
            format!(
                "the study needs about {:.1} GiB with {jobs} job(s) ({what}); this machine has \
                 {:.1} GiB available: use coarser values or fewer --jobs",
                gib(need),
                gib(available)
            ),
        ))
    }
}

/// Refuse, before anything runs, a study that would not fit in this machine's memory with the
/// current worker threads.
pub fn preflight(study: &Study) -> Result<()> {
    Footprint::of(study).check(
        &study.name,
        rayon::current_num_threads(),
        available_memory().unwrap_or(f64::INFINITY),
    )
}

/// Memory this machine can give a run now [B] (Linux `MemAvailable`; `None` where unknown).
pub fn available_memory() -> Option<f64> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ball_estimate_matches_the_quick_studys_packing_and_scales_with_one_over_r_squared() {
        let mut s = Study::quick();
        let f = Footprint::of(&s);
        // The quick study's UCS packing holds 3,022 balls (figures/quick/table_geometry.csv):
        // the estimate counts the same vessel with the mean ball area of the size law.
        assert!((2_500.0..3_600.0).contains(&f.balls), "{f:?}");
        s.particles.radius_min *= 0.1;
        let g = Footprint::of(&s);
        assert!((g.balls / f.balls - 100.0).abs() < 1e-9, "{g:?}");
        assert!(g.check("q", 1, f64::INFINITY).is_ok());
        let e = g.check("q", 2, 1e6).unwrap_err().to_string();
        assert!(
            e.contains("particles.radius_min_mm") && e.contains("GiB"),
            "{e}"
        );
    }
}
