//! `gbm2d bench`: a bonded GBM specimen of about N balls — the calibration case's assembled UCS
//! specimen of the quick study resized to hold them ([`sized`]), or with `--study` that of a
//! study — loaded in uniaxial compression through the peak; times S steps after a warm-up. The
//! specimen is an ordinary plan instance: the stages build and cache it as they build any
//! study's. The platen velocity is set so that the peak falls inside the timed window, which makes
//! the loading 10–30 times faster than the quick study's (the specimen is still several wave
//! transits from start to peak): the window covers bond breakage at and after the peak.
//! With `--ucs` ([`ucs`]) it times instead one whole UCS test of the study's specimen at the
//! study's own loading, to its stop: the cost of one UCS instance of that study at its resolution.

use crate::config::Study;
use crate::contact::assignment::{MaterialTable, Materials, Multipliers};
use crate::error::{Error, Result};
use crate::packing::AssembledSpecimen;
use crate::pipeline::artifact::SPECIMEN;
use crate::pipeline::{Options, Runner, SpecimenKind};
use crate::protocol::platens::{BOTTOM, StopReason, TOP, add_platens};
use crate::protocol::rig::Approach;
use crate::protocol::{Rig, uniaxial};
use crate::solver::{PhaseTimes, Solver};
use crate::units::THICKNESS;
use indicatif::ProgressBar;
use std::collections::BTreeMap;
use std::time::Instant;

/// One benchmark measurement.
#[derive(Debug, Clone, serde::Serialize)]
pub struct BenchResult {
    /// Balls in the specimen.
    pub balls: usize,
    /// Ball–ball contacts at the end (the rate uses the count of every timed step).
    pub contacts: usize,
    /// Ball–ball contacts at the end by law: flat joints, smooth joints, linear contacts whose
    /// balls touch, linear candidates whose balls are apart (the force loop skips their frame).
    pub contacts_by_law: [usize; 4],
    /// Timed steps.
    pub steps: u64,
    /// Rayon threads.
    pub threads: usize,
    /// Wall time of the timed steps [s].
    pub wall_s: f64,
    /// Balls × steps / s.
    pub particle_steps_per_s: f64,
    /// Contacts × steps / s.
    pub contact_steps_per_s: f64,
    /// Bond elements broken during the timed steps.
    pub breaks: usize,
    /// Contact-detection rebuilds during the timed steps.
    pub rebuilds: u64,
    /// Timestep at the end [s].
    pub timestep_s: f64,
    /// Share of time per phase [-].
    pub phase_share: BTreeMap<String, f64>,
    /// Speed of each platen after the ramp [m/s].
    pub platen_velocity_m_s: f64,
    /// Axial strain at the end [-].
    pub final_axial_strain: f64,
    /// Peak axial stress [MPa].
    pub peak_stress_mpa: f64,
    /// Axial stress at the end [MPa].
    pub final_stress_mpa: f64,
    /// Step of the peak counted from the start of the timed window (negative: during warm-up).
    pub peak_step: i64,
    /// The peak lies inside the timed window and the stress has dropped below 90 % of it by the end.
    pub through_peak: bool,
    /// Bytes the force phase moves per contact-step ([`crate::solver::FORCE_BYTES_PER_CONTACT`]).
    pub force_bytes_per_contact_step: usize,
    /// Those bytes × contact-steps / the force phase's wall time [B/s].
    pub force_bytes_per_s: f64,
}

/// How the benchmark loads the specimen.
#[derive(Debug, Clone, Copy)]
pub struct Loading {
    /// Untimed steps, over which the platen velocity is ramped up from 0.
    pub warmup: u64,
    /// Timed steps.
    pub steps: u64,
    /// Axial strain reached at the end [-]: the platen velocity follows from it. At the default
    /// 1.5 % over 22k steps the uncalibrated quick-study parameters peak at 0.5–0.8 % (a fast,
    /// partly dynamic test; the peak strain grows with the specimen), inside the timed window.
    pub final_axial_strain: f64,
}

/// The bench's study of about `balls` balls: `study` under its own name with its UCS specimen a
/// 1:2 rectangle holding that many. Its specimen is an ordinary instance of that study's plan
/// (the calibration case's assembly, R = 1), keyed and cached as every study's are.
pub fn sized(study: &Study, balls: usize) -> Study {
    let p = &study.particles;
    let area = balls as f64 * p.mean_ball_area() / (1.0 - p.porosity);
    let width = (area / 2.0).sqrt();
    let mut s = study.clone();
    s.name = format!("{}-bench-{balls}", study.name);
    s.specimen.ucs_width = width;
    s.specimen.ucs_height = 2.0 * width;
    s
}

/// The assembled UCS specimen of `study`'s calibration case, computed through the cache with
/// everything upstream of it if missing (packing 40k balls takes minutes, the benchmark a
/// fraction of that).
pub fn calibration_specimen(study: &Study, opts: &Options) -> Result<AssembledSpecimen> {
    let runner = Runner::new(study, opts);
    let plan = runner.plan();
    let dir = runner
        .run_with_upstream(&plan.instances[plan.calibration_specimen(SpecimenKind::Ucs)?].id)?;
    SPECIMEN.read_from(&dir)
}

/// The bench specimen of about `balls` balls of `study` between platens (not timed).
pub fn specimen(study: &Study, balls: usize, opts: &Options) -> Result<Bench> {
    let study = sized(study, balls);
    Ok(loaded(&study, &calibration_specimen(&study, opts)?))
}

/// The study's materials at its starting parameters (every calibration multiplier 1).
fn uncalibrated(study: &Study) -> MaterialTable {
    MaterialTable::new(&Materials::of(study), &Multipliers::default())
}

/// An assembled specimen between platens with the study's uncalibrated materials (not timed).
pub fn loaded(study: &Study, spec: &AssembledSpecimen) -> Bench {
    let table = uncalibrated(study);
    let mut s = Rig::of(study, &table, &ProgressBar::hidden()).solver(spec);
    let width = uniaxial::spec_width(spec);
    let length0 = add_platens(&mut s, 0.25 * width);
    Bench {
        solver: s,
        length0,
        width,
    }
}

/// What the loading loop watches.
struct Track {
    peak: f64,
    peak_step: i64,
    contact_steps: u64,
}

/// A specimen between platens, ready to load.
pub struct Bench {
    /// The engine.
    pub solver: Solver,
    /// Initial platen separation [m].
    pub length0: f64,
    /// Specimen width [m].
    pub width: f64,
}

/// Load through the peak: ramp over `warmup` untimed steps, then time `steps` steps at constant
/// platen velocity.
pub fn run(b: &mut Bench, loading: &Loading) -> Result<BenchResult> {
    let e = loading.final_axial_strain;
    if !(e > 0.0 && e <= 0.05) || loading.steps == 0 {
        return Err(crate::error::Error::Usage {
            what: format!(
                "bench: --final-strain must be in (0, 0.05] and --steps > 0 (got {e} and {})",
                loading.steps
            ),
        });
    }
    let s = &mut b.solver;
    // Platen travel is v·dt·(warmup/2 + steps) each; the timestep barely moves while loading.
    let travel = 0.5 * loading.final_axial_strain * b.length0;
    let v = travel / (s.dt * (0.5 * loading.warmup as f64 + loading.steps as f64));
    let area = b.width * THICKNESS;
    let stress = |s: &Solver| 0.5 * (s.walls[TOP].force[1] - s.walls[BOTTOM].force[1]) / area;
    let mut track = Track {
        peak: f64::MIN,
        peak_step: 0,
        contact_steps: 0,
    };
    let step = |s: &mut Solver, t: &mut Track, k: i64, ramp: f64| -> Result<()> {
        s.walls[BOTTOM].velocity = [0.0, v * ramp];
        s.walls[TOP].velocity = [0.0, -v * ramp];
        s.cycle()?;
        t.contact_steps += s.contacts.len() as u64;
        let x = stress(s);
        if x > t.peak {
            (t.peak, t.peak_step) = (x, k);
        }
        Ok(())
    };
    let warmup = loading.warmup as i64;
    for k in 0..warmup {
        step(s, &mut track, k - warmup, (k + 1) as f64 / warmup as f64)?;
    }
    s.breaks.clear();
    s.times = Default::default();
    track.contact_steps = 0;
    let rebuilds0 = s.rebuilds;
    let t0 = Instant::now();
    for k in 0..loading.steps as i64 {
        step(s, &mut track, k, 1.0)?;
    }
    let wall = t0.elapsed().as_secs_f64();
    let steps = loading.steps;
    let length = s.walls[TOP].a[1] - s.walls[BOTTOM].a[1];
    let last = stress(s);
    Ok(BenchResult {
        balls: s.balls.len(),
        contacts: s.contacts.len(),
        contacts_by_law: s.contacts_by_law(),
        steps,
        threads: rayon::current_num_threads(),
        wall_s: wall,
        particle_steps_per_s: s.balls.len() as f64 * steps as f64 / wall,
        contact_steps_per_s: track.contact_steps as f64 / wall,
        breaks: s.breaks.len(),
        rebuilds: s.rebuilds - rebuilds0,
        timestep_s: s.dt,
        phase_share: phase_shares(&s.times),
        platen_velocity_m_s: v,
        final_axial_strain: (b.length0 - length) / b.length0,
        peak_stress_mpa: track.peak * 1e-6,
        final_stress_mpa: last * 1e-6,
        peak_step: track.peak_step,
        through_peak: track.peak_step >= 0 && last < 0.9 * track.peak,
        force_bytes_per_contact_step: crate::solver::FORCE_BYTES_PER_CONTACT,
        force_bytes_per_s: (crate::solver::FORCE_BYTES_PER_CONTACT as f64
            * track.contact_steps as f64)
            / s.times.forces.as_secs_f64(),
    })
}

/// This machine's memory bandwidth on the current rayon threads [B/s]: the best of five STREAM
/// triads a = b + 3c over three 128 MiB arrays (far beyond any cache), counted as STREAM counts
/// it, 24 bytes per element.
pub fn triad_bandwidth() -> f64 {
    use rayon::prelude::*;
    const N: usize = 1 << 24;
    const CHUNK: usize = 1 << 16;
    let (b, c) = (vec![1.0f64; N], vec![2.0f64; N]);
    let mut a = vec![0.0f64; N];
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let t0 = Instant::now();
        a.par_chunks_mut(CHUNK)
            .zip(b.par_chunks(CHUNK).zip(c.par_chunks(CHUNK)))
            .for_each(|(a, (b, c))| {
                for ((a, b), c) in a.iter_mut().zip(b).zip(c) {
                    *a = b + 3.0 * c;
                }
            });
        best = best.min(t0.elapsed().as_secs_f64());
        std::hint::black_box(&a);
    }
    24.0 * N as f64 / best
}

/// Share of the cycle's wall time per phase [-].
fn phase_shares(t: &PhaseTimes) -> BTreeMap<String, f64> {
    let phases = [
        ("motion", t.motion),
        ("detection", t.detection),
        ("forces", t.forces),
        ("accumulation", t.accumulation),
        ("events", t.events),
    ];
    let total: f64 = phases
        .iter()
        .map(|p| p.1.as_secs_f64())
        .sum::<f64>()
        .max(1e-12);
    phases
        .iter()
        .map(|(k, d)| (k.to_string(), d.as_secs_f64() / total))
        .collect()
}

/// One whole UCS test, timed: what a study's UCS instance costs at its resolution and loading.
#[derive(Debug, Clone, serde::Serialize)]
pub struct UcsBench {
    /// Balls in the specimen.
    pub balls: usize,
    /// Ball–ball contacts at the stop (bonded joints and detection candidates).
    pub contacts: usize,
    /// Rayon threads.
    pub threads: usize,
    /// Steps from the first to the stop, ramp included.
    pub steps: u64,
    /// Wall time of the test, from the specimen between platens to the stop [s].
    pub wall_s: f64,
    /// Wall time per step [ms].
    pub ms_per_step: f64,
    /// Balls × steps / s.
    pub particle_steps_per_s: f64,
    /// Contact-detection rebuilds.
    pub rebuilds: u64,
    /// Timestep at the stop [s].
    pub timestep_s: f64,
    /// Share of time per phase of the cycle [-].
    pub phase_share: BTreeMap<String, f64>,
    /// Speed of each platen after the ramp [m/s].
    pub platen_velocity_m_s: f64,
    /// Local damping coefficient [-].
    pub local_damping: f64,
    /// Peak axial stress [MPa].
    pub peak_stress_mpa: f64,
    /// Axial strain at the peak [-].
    pub peak_strain: f64,
    /// Young's modulus [GPa].
    pub young_modulus_gpa: f64,
    /// Why the test stopped.
    pub stop: StopReason,
    /// Bond elements broken by the stop.
    pub breaks: usize,
    /// The faster first phase, if the loading had one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub approach: Option<ApproachReport>,
}

/// Where a UCS test's faster first phase ended.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ApproachReport {
    /// Speed of each platen in the first phase [m/s].
    pub velocity_m_s: f64,
    /// Axial stress that ended it [MPa].
    pub until_mpa: f64,
    /// Step of the sample that ended it (none: the stress never got there).
    pub end_step: Option<u64>,
    /// Axial strain of that sample [-].
    pub end_strain: Option<f64>,
}

/// The faster first phase of `--approach-velocity V --approach-until-mpa S` for a UCS test of
/// `spec`, checked: a platen speed in (0, 1] m/s and a positive stress.
pub fn approach(velocity: f64, until_mpa: f64, spec: &AssembledSpecimen) -> Result<Approach> {
    if !(velocity.is_finite() && velocity > 0.0 && velocity <= 1.0) {
        return Err(Error::Usage {
            what: format!("bench: --approach-velocity {velocity}: must be in (0, 1] m/s"),
        });
    }
    if !(until_mpa.is_finite() && until_mpa > 0.0) {
        return Err(Error::Usage {
            what: format!("bench: --approach-until-mpa {until_mpa}: must be a positive stress"),
        });
    }
    Ok(Approach {
        velocity,
        until_force: until_mpa * 1e6 * uniaxial::spec_width(spec) * THICKNESS,
    })
}

/// Run the study's UCS test on `spec` with the study's uncalibrated materials, loaded as its
/// `[loading]` says (platen velocity, ramp, damping, stop rule) after an optional faster
/// `approach`, and time it.
pub fn ucs(
    study: &Study,
    spec: &AssembledSpecimen,
    approach: Option<Approach>,
    bar: &ProgressBar,
) -> Result<UcsBench> {
    let table = uncalibrated(study);
    let t0 = Instant::now();
    let rig = Rig {
        approach,
        ..Rig::of(study, &table, bar)
    };
    let (run, summary, s) = uniaxial::run(spec, &rig, 0)?;
    let wall = t0.elapsed().as_secs_f64();
    Ok(UcsBench {
        balls: s.balls.len(),
        contacts: s.contacts.len(),
        threads: rayon::current_num_threads(),
        steps: summary.steps,
        wall_s: wall,
        ms_per_step: wall * 1e3 / summary.steps.max(1) as f64,
        particle_steps_per_s: s.balls.len() as f64 * summary.steps as f64 / wall,
        rebuilds: s.rebuilds,
        timestep_s: summary.timestep,
        phase_share: phase_shares(&s.times),
        platen_velocity_m_s: study.loading.platen_velocity,
        local_damping: study.loading.local_damping,
        peak_stress_mpa: summary.peak_stress * 1e-6,
        peak_strain: summary.peak_strain,
        young_modulus_gpa: summary.young_modulus * 1e-9,
        stop: summary.stop,
        breaks: run.cracks.len(),
        approach: approach.map(|a| {
            let end = run.samples.iter().find(|x| x.force >= a.until_force);
            ApproachReport {
                velocity_m_s: a.velocity,
                until_mpa: a.until_force / (uniaxial::spec_width(spec) * THICKNESS) * 1e-6,
                end_step: end.map(|x| x.step),
                end_strain: end.map(|x| x.axial_strain),
            }
        }),
    })
}
