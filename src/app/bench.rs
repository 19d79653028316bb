//! `gbm2d bench`: the engine on a bonded GBM specimen in uniaxial compression — a timed window
//! through the peak, or with `--ucs` one whole UCS test at a study's own loading.

use super::cli::BenchArgs;
use super::{Globals, Outcome};
use crate::bench::{self, Loading};
use crate::config::Study;
use crate::error::{Error, Result};
use crate::packing::AssembledSpecimen;

/// Run the benchmark the arguments ask for.
pub fn bench(g: &Globals, a: BenchArgs) -> Result<Outcome> {
    let usage = |what: &str| Error::Usage { what: what.into() };
    if a.approach_velocity.is_some() && !a.ucs {
        return Err(usage("bench: --approach-velocity needs --ucs"));
    }
    let studied = a.study.as_deref().map(Study::load).transpose()?;
    if a.ucs {
        let study = studied.ok_or_else(|| usage("bench: --ucs needs --study FILE"))?;
        let spec = bench::calibration_specimen(&study, &g.upstream_options())?;
        return whole_ucs_test(g, &a, study, &spec);
    }
    let study = studied.unwrap_or_else(|| {
        let balls = usize::try_from(a.balls).expect("--balls is at most 1e6");
        bench::sized(&Study::quick(), balls)
    });
    let spec = bench::calibration_specimen(&study, &g.upstream_options())?;
    let mut b = bench::loaded(&study, &spec);
    let loading = Loading {
        warmup: a.warmup,
        steps: a.steps,
        final_axial_strain: a.final_strain,
    };
    let r = bench::run(&mut b, &loading)?;
    if !r.through_peak {
        eprintln!(
            "warning: the timed window did not go through the peak (peak at step {}, final/peak stress {:.2}); raise --final-strain",
            r.peak_step,
            r.final_stress_mpa / r.peak_stress_mpa
        );
    }
    let mut out = Outcome::default();
    let bandwidth = a.bandwidth.then(bench::triad_bandwidth);
    if a.json {
        let mut v = serde_json::to_value(&r).expect("bench results serialize");
        if let Some(bw) = bandwidth {
            v["memory_bytes_per_s"] = bw.into();
        }
        out.line(v);
        return Ok(out);
    }
    let shares: Vec<String> = r
        .phase_share
        .iter()
        .map(|(k, v)| format!("{k} {:.0}%", v * 100.0))
        .collect();
    out.line(format!(
        "{} balls, {} contacts (FJ {}, SJ {}, linear {} touching + {} apart), {} threads: {:.1} M contact-steps/s ({} steps in {:.1} s, {} rebuilds; {})",
        r.balls,
        r.contacts,
        r.contacts_by_law[0],
        r.contacts_by_law[1],
        r.contacts_by_law[2],
        r.contacts_by_law[3],
        r.threads,
        r.contact_steps_per_s * 1e-6,
        r.steps,
        r.wall_s,
        r.rebuilds,
        shares.join(", ")
    ));
    if let Some(bw) = bandwidth {
        out.line(format!(
            "memory bandwidth (STREAM triad, {} threads) {:.1} GB/s; the force phase moves {} B per contact-step, {:.1} GB/s: {:.0} % of it",
            r.threads,
            bw * 1e-9,
            r.force_bytes_per_contact_step,
            r.force_bytes_per_s * 1e-9,
            100.0 * r.force_bytes_per_s / bw
        ));
    }
    Ok(out)
}

/// One whole UCS test of `spec` at the study's loading, optionally with a fast first phase.
fn whole_ucs_test(
    g: &Globals,
    a: &BenchArgs,
    study: Study,
    spec: &AssembledSpecimen,
) -> Result<Outcome> {
    let approach = match (a.approach_velocity, a.approach_until_mpa) {
        (Some(v), Some(mpa)) => Some(bench::approach(v, mpa, spec)?),
        _ => None,
    };
    let bar = if g.quiet {
        indicatif::ProgressBar::hidden()
    } else {
        indicatif::ProgressBar::new_spinner()
    };
    let r = bench::ucs(&study, spec, approach, &bar)?;
    bar.finish_and_clear();
    let mut out = Outcome::default();
    out.line(if a.json {
        serde_json::to_string(&r).expect("bench results serialize")
    } else {
        format!(
            "UCS test, {} balls, {} threads: {} steps in {:.1} s ({:.3} ms/step, {} rebuilds), peak {:.2} MPa at strain {:.5}, stop {:?}",
            r.balls,
            r.threads,
            r.steps,
            r.wall_s,
            r.ms_per_step,
            r.rebuilds,
            r.peak_stress_mpa,
            r.peak_strain,
            r.stop
        )
    });
    Ok(out)
}
