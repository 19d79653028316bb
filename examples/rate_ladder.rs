//! Loading-rate ladder: the calibrated isotropic UCS test of a study rerun at its platen velocity
//! divided by 1, 2, 4, … (the README's rate table). Needs the study's calibrate and assemble entries
//! in the cache, so run `gbm2d run` first:
//!
//! `cargo run --release --example rate_ladder -- CACHE_DIR [STUDY_FILE] [RUNGS]`

use anyhow::Context as _;
use gbm2d::calibration::Calibrated;
use gbm2d::config::Study;
use gbm2d::pipeline::SpecimenKind;
use gbm2d::pipeline::{Cache, StageKind, resolve};

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let cache = Cache::new(
        args.first()
            .context("usage: rate_ladder CACHE_DIR [STUDY] [RUNGS]")?,
    );
    let study = match args.get(1) {
        Some(p) => Study::load(std::path::Path::new(p))?,
        None => Study::quick(),
    };
    let rungs: u32 = args.get(2).map(|r| r.parse()).transpose()?.unwrap_or(5);
    let (plan, _, dirs) = resolve(&study, &cache)?;
    let cal = plan
        .instances
        .iter()
        .position(|i| i.stage == StageKind::Calibrate)
        .context("the study has no calibrate instance")?;
    let spec = *plan.instances[cal]
        .deps
        .iter()
        .find(|&&d| plan.instances[d].specimen == Some(SpecimenKind::Ucs))
        .context("calibrate has no UCS specimen")?;
    let read = |i: usize, name: &str| -> anyhow::Result<Vec<u8>> {
        let dir = dirs[i].as_ref().with_context(|| {
            format!(
                "{} is not cached: run `gbm2d run` first",
                plan.instances[i].id
            )
        })?;
        Ok(std::fs::read(dir.join(name))?)
    };
    let calibrated: Calibrated =
        serde_json::from_slice(&read(cal, gbm2d::pipeline::artifact::CALIBRATED.file)?)?;
    let specimen = serde_json::from_slice(&read(spec, gbm2d::pipeline::artifact::SPECIMEN.file)?)?;
    println!("platen velocity (m/s),UCS (MPa),peak strain (%),steps,wall (s)");
    for k in 0..rungs {
        let mut loading = study.loading;
        loading.platen_velocity /= f64::from(1u32 << k);
        // Same platen travel during the ramp at every rung.
        loading.ramp_steps <<= k;
        let t = std::time::Instant::now();
        let (_, s, _) = gbm2d::protocol::uniaxial::run(
            &specimen,
            &calibrated.table,
            &loading,
            study.particles.density,
            0,
            &indicatif::ProgressBar::hidden(),
        )?;
        println!(
            "{},{:.1},{:.3},{},{:.0}",
            loading.platen_velocity,
            s.peak_stress * 1e-6,
            100.0 * s.peak_strain,
            s.steps,
            t.elapsed().as_secs_f64()
        );
    }
    Ok(())
}
