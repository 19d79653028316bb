//! `gbm2d bench`: a bonded GBM specimen of about N balls (FJM inside grains, SJM on boundaries, as
//! the study assembles it) loaded in uniaxial compression; times S steps after a warm-up.

use crate::config::Study;
use crate::contact::assignment::{MaterialTable, Multipliers};
use crate::error::Result;
use crate::geometry::mtm::{Mtm, transform_cells};
use crate::geometry::{seeds, voronoi};
use crate::model::Wall;
use crate::packing::assemble::{Outline, assemble};
use crate::solver::{NewContacts, Settings, Solver};
use std::time::Instant;

/// One benchmark measurement.
#[derive(Debug, Clone, serde::Serialize)]
pub struct BenchResult {
    /// Balls in the specimen.
    pub balls: usize,
    /// Ball–ball contacts at the end.
    pub contacts: usize,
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
    /// Share of time per phase [-].
    pub phase_share: std::collections::BTreeMap<String, f64>,
}

/// Build the specimen (not timed).
pub fn specimen(study: &Study, balls: usize) -> Result<Solver> {
    let p = &study.particles;
    let (a, b) = (p.radius_min, p.radius_max());
    let mean_area = std::f64::consts::PI * (a * a + a * b + b * b) / 3.0;
    // A 1:2 specimen holding about `balls` balls.
    let area = balls as f64 * mean_area / (1.0 - p.porosity);
    let w = (area / 2.0).sqrt();
    let h = 2.0 * w;
    let mut rng = crate::rng::stream(study.seed, "bench", "pack", 0);
    let packing = crate::packing::pack::pack(w, h, p, &mut rng)?;
    let (hx, hy) = (0.5 * w + 5e-3, 0.5 * h + 5e-3);
    let mut rng = crate::rng::stream(study.seed, "bench", "tessellate", 0);
    let shares: Vec<f64> = study.minerals.iter().map(|m| m.area_fraction).collect();
    let sd = seeds::generate(&study.minerals, &shares, hx, hy, &mut rng)?;
    let cells = voronoi::cells(&sd.iter().map(|s| s.centre).collect::<Vec<_>>(), hx, hy)?;
    let grains = transform_cells(
        &cells,
        &sd.iter().map(|s| s.mineral).collect::<Vec<_>>(),
        &Mtm::new(1.0, 0.0),
    );
    let spec = assemble(
        &grains,
        &packing,
        Outline::Rectangle(w, h),
        p.installation_gap_ratio,
    )?;
    let table = MaterialTable::new(study, &Multipliers::default());
    let rmax = spec.radii.iter().copied().fold(0.0, f64::max);
    let top = 0.5 * h + rmax;
    let mut walls = vec![
        Wall::new([-w, -top], [w, -top]),
        Wall::new([w, top], [-w, top]),
    ];
    let v = study.loading.platen_velocity;
    walls[0].velocity = [0.0, v];
    walls[1].velocity = [0.0, -v];
    let mut s = Solver::new(
        spec.balls(p.density),
        walls,
        spec.contacts(&table),
        NewContacts::from_table(&table),
        Settings {
            damping: study.loading.local_damping,
            timestep_safety: study.loading.timestep_safety,
            skin: 0.2 * p.radius_min,
            max_speed: 100.0,
            fixed_timestep: None,
        },
    );
    // Start with the platens touching the specimen.
    let ymax = (0..s.balls.len())
        .map(|i| s.balls.y[i] + s.balls.radius[i])
        .fold(f64::MIN, f64::max);
    let ymin = (0..s.balls.len())
        .map(|i| s.balls.y[i] - s.balls.radius[i])
        .fold(f64::MAX, f64::min);
    s.walls[0].a[1] = ymin;
    s.walls[0].b[1] = ymin;
    s.walls[1].a[1] = ymax;
    s.walls[1].b[1] = ymax;
    s.rebuild();
    s.compute_forces(0.0);
    Ok(s)
}

/// Time `steps` steps after `warmup` steps.
pub fn run(s: &mut Solver, warmup: u64, steps: u64) -> Result<BenchResult> {
    s.run(warmup)?;
    s.breaks.clear();
    s.times = Default::default();
    let t0 = Instant::now();
    s.run(steps)?;
    let wall = t0.elapsed().as_secs_f64();
    let t = s.times;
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
    Ok(BenchResult {
        balls: s.balls.len(),
        contacts: s.contacts.len(),
        steps,
        threads: rayon::current_num_threads(),
        wall_s: wall,
        particle_steps_per_s: s.balls.len() as f64 * steps as f64 / wall,
        contact_steps_per_s: s.contacts.len() as f64 * steps as f64 / wall,
        breaks: s.breaks.len(),
        phase_share: phases
            .iter()
            .map(|(k, d)| (k.to_string(), d.as_secs_f64() / total))
            .collect(),
    })
}
