//! Loading-rate ladder by the paired rule ([`gbm2d::protocol::rate`]): for each candidate
//! platen velocity v (at the study's local damping, or at the one given), the calibrated
//! isotropic specimens of replicas 0, 1, … loaded at v and at v/2 — three pairs, more while the
//! standard error exceeds 1.5 % — exactly as the study's rate_check stage does for the study's
//! own velocity. The cheapest candidate that passes is the study's velocity. Needs the study's
//! calibrate entry and its rate-check specimens in the cache, so run `gbm2d run` first:
//!
//! `cargo run --release --example rate_ladder -- CACHE_DIR STUDY_FILE DAMPING VELOCITY_M_S ...`
//!
//! Prints one line per pair and one verdict per velocity (CSV).

mod common;

use anyhow::Context as _;
use gbm2d::config::Study;
use gbm2d::protocol::rate::{RateCheckResult, RatePair, needs_another};

fn main() -> anyhow::Result<()> {
    let usage = "usage: rate_ladder CACHE_DIR STUDY_FILE DAMPING VELOCITY_M_S ...";
    let args: Vec<String> = std::env::args().skip(1).collect();
    anyhow::ensure!(args.len() >= 4, "{usage}");
    let study = Study::load(std::path::Path::new(&args[1]))?;
    let damping: f64 = args[2].parse().context(usage)?;
    let velocities: Vec<f64> = args[3..]
        .iter()
        .map(|v| v.parse().context(usage))
        .collect::<anyhow::Result<_>>()?;
    let inputs = common::RateInputs::of(&study, std::path::Path::new(&args[0]))?;
    let calibrated = &inputs.calibrated;
    println!(
        "damping,velocity_m_s,replica,ucs_mpa,ucs_half_mpa,change_percent,steps,steps_half,wall_s"
    );
    for v in velocities {
        let mut loading = study.loading;
        loading.local_damping = damping;
        let scale = study.loading.platen_velocity / v;
        loading.platen_velocity = v;
        // Same platen travel during the ramp at every velocity.
        loading.ramp_steps = (loading.ramp_steps as f64 * scale).round() as u64;
        let mut half = loading;
        half.platen_velocity *= 0.5;
        half.ramp_steps *= 2;
        let mut pairs = Vec::new();
        for (replica, file) in &inputs.specimens {
            if !needs_another(&pairs) {
                break;
            }
            let t = std::time::Instant::now();
            let (at_v, at_half) = common::two_tests(&study, calibrated, file, &loading, &half)?;
            let p = RatePair {
                replica: *replica,
                at_velocity: at_v,
                at_half,
            };
            println!(
                "{damping},{v},{},{:.2},{:.2},{:+.2},{},{},{:.0}",
                p.replica,
                p.at_velocity.peak_stress * 1e-6,
                p.at_half.peak_stress * 1e-6,
                100.0 * p.relative_change(),
                p.at_velocity.steps,
                p.at_half.steps,
                t.elapsed().as_secs_f64()
            );
            pairs.push(p);
        }
        let r = RateCheckResult::of(v, pairs);
        println!("# damping {damping}, {v} m/s: {r}");
    }
    Ok(())
}
