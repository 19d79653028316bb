//! The activity-controlled platen against the constant velocity, by the paired rule (issue 32):
//! the calibrated isotropic specimens of the study's rate check (replicas 0 … n − 1), each loaded
//! at the study's loading and at the same loading with `[loading.fast_phase]` (the platens at
//! FACTOR × v until the cracks reach FRACTION of the bond elements, then down to v over the ramp
//! steps). For the peak, E, ν and the crack count at the stop: the mean paired change ± its
//! standard error; and the steps saved. Needs the study's calibrate entry and its rate-check
//! specimens in the cache, so run `gbm2d run` first:
//!
//! `cargo run --release --example fast_phase -- CACHE_DIR STUDY_FILE FACTOR FRACTION [N | A..B]`
//!
//! (the first N specimens, 6 by default, or those from index A to B − 1, to add pairs to a run).
//!
//! Prints one CSV line per specimen, then one line per quantity.

mod common;

use anyhow::Context as _;
use gbm2d::config::{FastPhase, Study};
use gbm2d::protocol::rate::{QUASI_STATIC, STANDARD_ERROR_LIMIT, paired_change};
use gbm2d::protocol::uniaxial::UcsSummary;

/// One measured quantity of a test.
type Measure = fn(&UcsSummary) -> f64;

fn main() -> anyhow::Result<()> {
    let usage = "usage: fast_phase CACHE_DIR STUDY_FILE FACTOR FRACTION [N | A..B]";
    let args: Vec<String> = std::env::args().skip(1).collect();
    anyhow::ensure!((4..=5).contains(&args.len()), "{usage}");
    let study = Study::load(std::path::Path::new(&args[1]))?;
    let fast = FastPhase {
        velocity_factor: args[2].parse().context(usage)?,
        until_crack_fraction: args[3].parse().context(usage)?,
    };
    let (from, to): (usize, usize) = match args.get(4).map(|a| a.split_once("..")) {
        None => (0, 6),
        Some(None) => (0, args[4].parse().context(usage)?),
        Some(Some((a, b))) => (a.parse().context(usage)?, b.parse().context(usage)?),
    };
    let inputs = common::RateInputs::of(&study, std::path::Path::new(&args[0]))?;
    let calibrated = &inputs.calibrated;
    let mut with_fast = study.loading;
    with_fast.fast_phase = Some(fast);
    println!(
        "replica,ucs_mpa,ucs_fast_mpa,e_gpa,e_fast_gpa,nu,nu_fast,cracks_at_stop,cracks_at_stop_fast,steps,steps_fast,wall_s"
    );
    let mut pairs: Vec<(UcsSummary, UcsSummary)> = Vec::new();
    for (replica, file) in inputs.specimens.iter().take(to).skip(from) {
        let t = std::time::Instant::now();
        let (c, f) = common::two_tests(&study, calibrated, file, &study.loading, &with_fast)?;
        println!(
            "{},{:.2},{:.2},{:.2},{:.2},{:.3},{:.3},{},{},{},{},{:.0}",
            replica,
            c.peak_stress * 1e-6,
            f.peak_stress * 1e-6,
            c.young_modulus * 1e-9,
            f.young_modulus * 1e-9,
            c.poisson_ratio,
            f.poisson_ratio,
            c.cracks_at_stop,
            f.cracks_at_stop,
            c.steps,
            f.steps,
            t.elapsed().as_secs_f64()
        );
        pairs.push((c, f));
    }
    let quantities: [(&str, Measure); 5] = [
        ("peak", |s| s.peak_stress),
        ("young modulus", |s| s.young_modulus),
        ("poisson ratio", |s| s.poisson_ratio),
        ("cracks at the stop", |s| s.cracks_at_stop as f64),
        ("steps", |s| s.steps as f64),
    ];
    for (name, of) in quantities {
        let fast: Vec<f64> = pairs.iter().map(|p| of(&p.1)).collect();
        let constant: Vec<f64> = pairs.iter().map(|p| of(&p.0)).collect();
        let (mean, se) = paired_change(&fast, &constant);
        println!(
            "# {name}: fast phase − constant = {:+.2} % ± {:.2} % (SE, n = {}){}",
            100.0 * mean,
            100.0 * se,
            pairs.len(),
            if name == "steps" {
                String::new()
            } else {
                format!(
                    ": {}{}",
                    if mean.abs() < QUASI_STATIC {
                        "within 2 %"
                    } else {
                        "NOT within 2 %"
                    },
                    if se <= STANDARD_ERROR_LIMIT {
                        ""
                    } else {
                        ", undecided (SE > 1.5 %)"
                    }
                )
            }
        );
    }
    Ok(())
}
