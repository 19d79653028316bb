//! The shared platen machine: a bottom and a top platen approach each other at ±v (ramped up over
//! the first steps), the mean platen reaction is recorded, and the test stops when the load falls
//! below a fraction of its peak after the peak with bonds broken since the peak, or at a hard
//! axial-strain limit. The damage condition keeps elastic ringing at small loads (a slow platen
//! has pushed little by the end of its ramp) from passing for post-peak softening.

use crate::config::Loading;
use crate::error::Result;
use crate::geometry::Point;
use crate::model::Wall;
use crate::record::BreakEvent;
use crate::solver::Solver;
use serde::{Deserialize, Serialize};

/// Index of the bottom platen in `Solver::walls`.
pub const BOTTOM: usize = 0;
/// Index of the top platen.
pub const TOP: usize = 1;

/// One recorded point of a test.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Step.
    pub step: u64,
    /// Model time [s].
    pub time: f64,
    /// Axial strain from platen separation, + shortening [-].
    pub axial_strain: f64,
    /// Mean of the two platen reactions, + compression [N/m].
    pub force: f64,
    /// Lateral strain, + extension (UCS only; 0 otherwise) [-].
    pub lateral_strain: f64,
    /// Cracks so far.
    pub cracks: usize,
}

/// Why a test stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum StopReason {
    /// The load fell below the stop fraction of its peak after the peak, with cracks formed since
    /// the peak.
    PostPeak,
    /// The hard axial-strain limit was reached without a post-peak drop.
    StrainLimit,
}

/// Ball positions at one moment (for snapshots).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Snapshot {
    /// Step.
    pub step: u64,
    /// Ball centres [m].
    pub centres: Vec<Point>,
    /// Cracks at that moment (a prefix of the catalog).
    pub cracks: usize,
}

/// The result of a platen test.
#[derive(Debug, Clone, PartialEq)]
pub struct PlatenRun {
    /// History.
    pub samples: Vec<Sample>,
    /// Index of the peak sample.
    pub peak: usize,
    /// Why it stopped.
    pub stop: StopReason,
    /// Every break event, in order.
    pub cracks: Vec<BreakEvent>,
    /// State at the peak.
    pub at_peak: Snapshot,
    /// State at the stop.
    pub at_stop: Snapshot,
    /// Timestep used at the end [s].
    pub timestep: f64,
}

/// Put frictionless platens just touching the top and bottom of the balls; they are wider than
/// the specimen by `overhang` on each side so that bulging balls stay on them.
pub fn add_platens(s: &mut Solver, overhang: f64) -> f64 {
    let b = &s.balls;
    let n = b.len();
    let top = (0..n)
        .map(|i| b.y[i] + b.radius[i])
        .fold(f64::MIN, f64::max);
    let bottom = (0..n)
        .map(|i| b.y[i] - b.radius[i])
        .fold(f64::MAX, f64::min);
    let left = (0..n)
        .map(|i| b.x[i] - b.radius[i])
        .fold(f64::MAX, f64::min)
        - overhang;
    let right = (0..n)
        .map(|i| b.x[i] + b.radius[i])
        .fold(f64::MIN, f64::max)
        + overhang;
    // Bottom platen faces up, top faces down; the order of the ends does not matter for contacts.
    s.walls = vec![
        Wall::new([left, bottom], [right, bottom]),
        Wall::new([right, top], [left, top]),
    ];
    s.rebuild();
    s.compute_forces(0.0);
    top - bottom
}

fn snapshot(s: &Solver) -> Snapshot {
    Snapshot {
        step: s.step,
        centres: (0..s.balls.len()).map(|i| s.balls.position(i)).collect(),
        cracks: s.breaks.len(),
    }
}

/// What acts on or is measured at the specimen's sides during a platen test.
pub trait Sides {
    /// Called before every cycle (servo control of side walls).
    fn control(&mut self, _s: &mut Solver) {}
    /// Lateral strain, + extension [-].
    fn lateral_strain(&self, _s: &Solver) -> f64 {
        0.0
    }
    /// Axial force carried by the confining stress; subtracted from the platen force so that the
    /// recorded force and the stop rule act on the deviator [N/m].
    fn confining_force(&self, _s: &Solver) -> f64 {
        0.0
    }
}

/// Free sides, nothing measured (Brazilian test).
pub struct FreeSides;

impl Sides for FreeSides {}

impl Sides for LateralGauge {
    fn lateral_strain(&self, s: &Solver) -> f64 {
        self.strain(s)
    }
}

/// Lateral-strain gauge: mean x of balls near the left and right sides.
#[derive(Debug, Clone)]
pub struct LateralGauge {
    left: Vec<u32>,
    right: Vec<u32>,
    width0: f64,
}

impl LateralGauge {
    /// Balls within `band` of each side, over the middle half of the height.
    pub fn new(s: &Solver, band: f64) -> LateralGauge {
        let b = &s.balls;
        let n = b.len();
        let (x0, x1) = (
            (0..n)
                .map(|i| b.x[i] - b.radius[i])
                .fold(f64::MAX, f64::min),
            (0..n)
                .map(|i| b.x[i] + b.radius[i])
                .fold(f64::MIN, f64::max),
        );
        let (y0, y1) = (
            (0..n).map(|i| b.y[i]).fold(f64::MAX, f64::min),
            (0..n).map(|i| b.y[i]).fold(f64::MIN, f64::max),
        );
        let (ylo, yhi) = (y0 + 0.25 * (y1 - y0), y1 - 0.25 * (y1 - y0));
        let mid = |i: usize| b.y[i] >= ylo && b.y[i] <= yhi;
        let left: Vec<u32> = (0..n)
            .filter(|&i| mid(i) && b.x[i] - x0 < band)
            .map(|i| i as u32)
            .collect();
        let right: Vec<u32> = (0..n)
            .filter(|&i| mid(i) && x1 - b.x[i] < band)
            .map(|i| i as u32)
            .collect();
        let mut g = LateralGauge {
            left,
            right,
            width0: 1.0,
        };
        g.width0 = g.width(s);
        g
    }

    fn width(&self, s: &Solver) -> f64 {
        let mean = |v: &[u32]| {
            v.iter().map(|&i| s.balls.x[i as usize]).sum::<f64>() / v.len().max(1) as f64
        };
        mean(&self.right) - mean(&self.left)
    }

    /// Lateral strain, + extension [-].
    pub fn strain(&self, s: &Solver) -> f64 {
        self.width(s) / self.width0 - 1.0
    }
}

/// Drive the platens until the stop rule fires. `length0` is the initial platen separation [m].
pub fn run(
    s: &mut Solver,
    loading: &Loading,
    length0: f64,
    sides: &mut dyn Sides,
    bar: &indicatif::ProgressBar,
) -> Result<PlatenRun> {
    let every = (loading.ramp_steps / 20).max(10);
    let mut samples = Vec::new();
    let mut peak = 0usize;
    let mut at_peak = snapshot(s);
    let stop;
    let mut k: u64 = 0;
    loop {
        let ramp = if loading.ramp_steps == 0 {
            1.0
        } else {
            ((k + 1) as f64 / loading.ramp_steps as f64).min(1.0)
        };
        let v = loading.platen_velocity * ramp;
        s.walls[BOTTOM].velocity = [0.0, v];
        s.walls[TOP].velocity = [0.0, -v];
        sides.control(s);
        s.cycle()?;
        k += 1;
        if !k.is_multiple_of(every) {
            continue;
        }
        let length = s.walls[TOP].a[1] - s.walls[BOTTOM].a[1];
        let sample = Sample {
            step: s.step,
            time: s.time,
            axial_strain: (length0 - length) / length0,
            force: 0.5 * (s.walls[TOP].force[1] - s.walls[BOTTOM].force[1])
                - sides.confining_force(s),
            lateral_strain: sides.lateral_strain(s),
            cracks: s.breaks.len(),
        };
        samples.push(sample);
        let last = samples.len() - 1;
        if sample.force > samples[peak].force {
            peak = last;
            at_peak = snapshot(s);
        }
        bar.set_message(format!(
            "ε = {:.3e}, F/F_peak = {:.2}, cracks {}",
            sample.axial_strain,
            sample.force / samples[peak].force.max(f64::MIN_POSITIVE),
            sample.cracks
        ));
        if k > loading.ramp_steps
            && sample.force < loading.stop_fraction * samples[peak].force
            && sample.cracks > samples[peak].cracks
        {
            stop = StopReason::PostPeak;
            break;
        }
        if sample.axial_strain >= loading.max_axial_strain {
            stop = StopReason::StrainLimit;
            break;
        }
    }
    Ok(PlatenRun {
        samples,
        peak,
        stop,
        cracks: std::mem::take(&mut s.breaks),
        at_peak,
        at_stop: snapshot(s),
        timestep: s.dt,
    })
}
