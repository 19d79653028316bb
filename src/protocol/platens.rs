//! The shared platen machine: a bottom and a top platen approach each other at ±v (ramped up over
//! the first steps), the mean platen reaction is recorded, and the test stops when the load falls
//! below a fraction of its peak after the peak with bonds broken since the peak, or at a hard
//! axial-strain limit. The damage condition keeps elastic ringing at small loads (a slow platen
//! has pushed little by the end of its ramp) from passing for post-peak softening.

use super::rig::{Approach, Rig};
use crate::config::Loading;
use crate::contact::{Body, ContactLaw, LawKind, cross, kinematics};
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

/// The state of the specimen at one moment (for snapshots).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Snapshot {
    /// Step.
    pub step: u64,
    /// Model time [s].
    pub time: f64,
    /// Ball centres [m].
    pub centres: Vec<Point>,
    /// Ball velocities (half a step behind the centres) [m/s].
    pub velocities: Vec<Point>,
    /// Every ball–ball contact present that is a joint or touches, in contact order.
    pub contacts: Vec<ContactState>,
    /// Cracks at that moment (a prefix of the catalog).
    pub cracks: usize,
    /// Mean of the two platen reactions, + compression [N/m].
    pub platen_force: f64,
    /// Each ball's average stress [σ_xx, σ_yy, σ_xy], tension positive
    /// ([`Solver::ball_stresses`]) [Pa].
    pub ball_stresses: Vec<[f64; 3]>,
    /// The walls (platens, Brazilian jaws) as they stood, with their velocity and the balls'
    /// force on them.
    pub walls: Vec<Wall>,
}

/// One ball–ball contact at a snapshot.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactState {
    /// Piece 1 (lower ball id).
    pub i: u32,
    /// Piece 2.
    pub j: u32,
    /// Its law.
    pub law: LawKind,
    /// Bonded elements now (a smooth joint has one) [-].
    pub bonded_elements: u32,
    /// Force on piece 2 [N/m].
    pub force: Point,
    /// Contact moment on piece 2 about the contact point [N·m/m].
    pub moment: f64,
    /// Surface gap d − R1 − R2 (− overlap) [m].
    pub gap: f64,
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
    /// States in between, evenly spaced in samples, in step order, none at the peak's or the
    /// stop's step (empty unless asked for; [`Series`]).
    pub series: Vec<Snapshot>,
    /// Timestep used at the end [s].
    pub timestep: f64,
    /// Step count at the sample that ended a faster first phase (none: no fast phase, or it
    /// never ended) [-].
    pub fast_end: Option<u64>,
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
        time: s.time,
        centres: (0..s.balls.len()).map(|i| s.balls.position(i)).collect(),
        velocities: (0..s.balls.len())
            .map(|i| [s.balls.vx[i], s.balls.vy[i]])
            .collect(),
        contacts: s
            .contacts
            .iter()
            .enumerate()
            .filter_map(|(k, c)| {
                let b = |i: u32| {
                    let i = i as usize;
                    Body {
                        position: s.balls.position(i),
                        radius: s.balls.radius[i],
                        ..Body::default()
                    }
                };
                let (b1, b2) = (b(c.i), b(c.j));
                let frame = kinematics(&b1, &b2, 0.0);
                let law = c.law.kind();
                if law == LawKind::Linear && frame.gap > 0.0 {
                    return None; // a detection candidate, not touching
                }
                let (force, m2) = (s.contact_force(k), s.contact_moment(k));
                let arm2 = [
                    frame.point[0] - b2.position[0],
                    frame.point[1] - b2.position[1],
                ];
                Some(ContactState {
                    i: c.i,
                    j: c.j,
                    law,
                    bonded_elements: c.law.bonded_elements(),
                    force,
                    moment: m2 - cross(arm2, force),
                    gap: frame.gap,
                })
            })
            .collect(),
        cracks: s.breaks.len(),
        platen_force: 0.5 * (s.walls[TOP].force[1] - s.walls[BOTTOM].force[1]),
        ball_stresses: s.ball_stresses(),
        walls: s.walls.clone(),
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

/// Running means of the per-step measurements over one sampling window: a sample is the mean over
/// its window, not one instantaneous value, so a one-step dip or ringing spike neither makes a
/// peak nor fires the stop rule.
#[derive(Debug, Clone, Copy, Default)]
pub struct Window {
    steps: u32,
    axial_strain: f64,
    force: f64,
    lateral_strain: f64,
}

impl Window {
    /// Add one step's values.
    pub fn add(&mut self, axial_strain: f64, force: f64, lateral_strain: f64) {
        self.steps += 1;
        self.axial_strain += axial_strain;
        self.force += force;
        self.lateral_strain += lateral_strain;
    }

    /// The window's mean as a sample ending at `step`, `time`, and start a new window.
    pub fn take(&mut self, step: u64, time: f64, cracks: usize) -> Sample {
        let n = f64::from(self.steps.max(1));
        let s = Sample {
            step,
            time,
            axial_strain: self.axial_strain / n,
            force: self.force / n,
            lateral_strain: self.lateral_strain / n,
            cracks,
        };
        *self = Window::default();
        s
    }
}

/// The peak and the stop rule over window-mean samples: stop when a sample after the ramp falls
/// below `stop_fraction` of the peak with cracks formed since the peak, or at the strain limit.
#[derive(Debug, Clone)]
pub struct PeakWatch {
    stop_fraction: f64,
    max_axial_strain: f64,
    /// Samples so far.
    pub samples: Vec<Sample>,
    /// Index of the peak sample.
    pub peak: usize,
}

impl PeakWatch {
    /// A watch with the loading's stop fraction and strain limit.
    pub fn new(loading: &Loading) -> PeakWatch {
        PeakWatch {
            stop_fraction: loading.stop_fraction,
            max_axial_strain: loading.max_axial_strain,
            samples: Vec::new(),
            peak: 0,
        }
    }

    /// Record a sample; `ramped` says the platen ramp is over. Returns whether it is a new peak
    /// and, if the test must stop, why.
    pub fn observe(&mut self, sample: Sample, ramped: bool) -> (bool, Option<StopReason>) {
        self.samples.push(sample);
        let last = self.samples.len() - 1;
        let new_peak = last == 0 || sample.force > self.samples[self.peak].force;
        if new_peak {
            self.peak = last;
        }
        let p = self.samples[self.peak];
        let stop =
            if ramped && sample.force < self.stop_fraction * p.force && sample.cracks > p.cracks {
                Some(StopReason::PostPeak)
            } else if sample.axial_strain >= self.max_axial_strain {
                Some(StopReason::StrainLimit)
            } else {
                None
            };
        (new_peak, stop)
    }
}

/// States taken every `stride`-th sample for a time series whose length is unknown in advance:
/// when more than twice the wanted count are held, the stride doubles and every other state is
/// dropped, so between `wanted` and `2 wanted` evenly spaced states remain whenever the test stops.
#[derive(Debug, Clone)]
pub struct Series<T> {
    wanted: usize,
    stride: usize,
    /// (sample index, state), in sample order.
    kept: Vec<(usize, T)>,
}

impl<T> Series<T> {
    /// A series of at least `wanted` states (0: none is ever taken).
    pub fn new(wanted: usize) -> Series<T> {
        Series {
            wanted,
            stride: 1,
            kept: Vec::new(),
        }
    }

    /// Offer sample `index` (0, 1, 2, … in order); `take` makes its state only if it is kept.
    pub fn offer(&mut self, index: usize, take: impl FnOnce() -> T) {
        if self.wanted == 0 || !index.is_multiple_of(self.stride) {
            return;
        }
        self.kept.push((index, take()));
        if self.kept.len() > 2 * self.wanted {
            self.stride *= 2;
            let stride = self.stride;
            self.kept.retain(|(i, _)| i.is_multiple_of(stride));
        }
    }

    /// The kept states with their sample indices.
    pub fn into_states(self) -> Vec<(usize, T)> {
        self.kept
    }
}

/// Steps per sampling window: a twentieth of the ramp, at least 10.
pub fn window_steps(loading: &Loading) -> u64 {
    (loading.ramp_steps / 20).max(10)
}

/// Speed of each platen in step `k` + 1 [m/s]: ramped up linearly over the first `ramp_steps` to
/// the loading's platen velocity or, with a faster first phase, to its velocity `fast`; once that
/// phase has ended with step `fast_end`, down linearly from the speed it had to the platen
/// velocity over another `ramp_steps`, so neither change of speed sends a step-like wave through
/// the specimen.
pub(super) fn platen_speed(
    loading: &Loading,
    fast: Option<f64>,
    k: u64,
    fast_end: Option<u64>,
) -> f64 {
    let ramp = |k: u64| {
        if loading.ramp_steps == 0 {
            1.0
        } else {
            ((k + 1) as f64 / loading.ramp_steps as f64).min(1.0)
        }
    };
    match (fast, fast_end) {
        (None, _) => loading.platen_velocity * ramp(k),
        (Some(fast), None) => fast * ramp(k),
        (Some(fast), Some(end)) => {
            let slow = loading.platen_velocity;
            slow + (fast * ramp(end - 1) - slow) * (1.0 - ramp(k - end))
        }
    }
}

/// What ends a faster first phase.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Until {
    /// The window-mean platen reaction first reaches this force [N/m] (bench approach).
    Force(f64),
    /// The specimen's cracks first reach this count (the study's fast phase) [-].
    Cracks(usize),
}

/// The platens' speed schedule of one test: the ramp, an optional faster first phase (the study's
/// [`FastPhase`](crate::config::FastPhase) or a bench [`Approach`],
/// which wins) and the step that ended it.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct PlatenControl {
    loading: Loading,
    fast: Option<(f64, Until)>,
    /// The step count at the sample that ended the fast phase.
    pub fast_end: Option<u64>,
}

impl PlatenControl {
    /// The schedule of `loading` (or of a bench `approach`, which wins over its fast phase) for a
    /// test starting now with `bond_elements` intact bond elements and `cracks` cracks already in
    /// the catalog.
    pub fn new(
        loading: &Loading,
        approach: Option<Approach>,
        bond_elements: u64,
        cracks: usize,
    ) -> PlatenControl {
        let fast = match (approach, loading.fast_phase) {
            (Some(a), _) => Some((a.velocity, Until::Force(a.until_force))),
            (None, Some(f)) => {
                // At least one crack: a fraction 0 ends the phase at the first one.
                let n = (f.until_crack_fraction * bond_elements as f64)
                    .ceil()
                    .max(1.0) as usize;
                Some((
                    f.velocity_factor * loading.platen_velocity,
                    Until::Cracks(cracks + n),
                ))
            }
            (None, None) => None,
        };
        PlatenControl {
            loading: *loading,
            fast,
            fast_end: None,
        }
    }

    /// Speed of each platen in step `k` + 1 [m/s].
    pub fn speed(&self, k: u64) -> f64 {
        platen_speed(&self.loading, self.fast.map(|f| f.0), k, self.fast_end)
    }

    /// After step `k`, the window's sample: ends the fast phase when it reaches its trigger.
    pub fn observe(&mut self, k: u64, sample: &Sample) {
        let reached = match self.fast {
            Some((_, Until::Force(f))) => sample.force >= f,
            Some((_, Until::Cracks(n))) => sample.cracks >= n,
            None => false,
        };
        if reached && self.fast_end.is_none() {
            self.fast_end = Some(k);
        }
    }
}

/// Intact bond elements of a solver's contacts [-].
pub(super) fn bond_elements(s: &Solver) -> u64 {
    s.contacts
        .iter()
        .map(|c| u64::from(c.law.bonded_elements()))
        .sum()
}

/// The progress line of a test: strain, load over the peak so far, cracks.
pub(super) fn show_progress(bar: &indicatif::ProgressBar, watch: &PeakWatch, sample: &Sample) {
    bar.set_message(format!(
        "ε = {:.3e}, F/F_peak = {:.2}, cracks {}",
        sample.axial_strain,
        sample.force / watch.samples[watch.peak].force.max(f64::MIN_POSITIVE),
        sample.cracks
    ));
}

/// Drive the platens until the stop rule fires. `length0` is the initial platen separation [m].
/// Every step's platen force, axial and lateral strain enter the sampling window's mean.
/// `series_states`: how many states in between to keep at least ([`PlatenRun::series`]).
pub fn run(
    s: &mut Solver,
    rig: &Rig,
    length0: f64,
    sides: &mut dyn Sides,
    series_states: usize,
) -> Result<PlatenRun> {
    let (loading, bar) = (rig.loading, rig.progress);
    let every = window_steps(loading);
    let mut watch = PeakWatch::new(loading);
    let mut window = Window::default();
    let mut series = Series::new(series_states);
    let mut at_peak = snapshot(s);
    let mut k: u64 = 0;
    let mut control = PlatenControl::new(loading, rig.approach, bond_elements(s), s.breaks.len());
    let stop = loop {
        let v = control.speed(k);
        s.walls[BOTTOM].velocity = [0.0, v];
        s.walls[TOP].velocity = [0.0, -v];
        sides.control(s);
        s.cycle()?;
        k += 1;
        let length = s.walls[TOP].a[1] - s.walls[BOTTOM].a[1];
        window.add(
            (length0 - length) / length0,
            0.5 * (s.walls[TOP].force[1] - s.walls[BOTTOM].force[1]) - sides.confining_force(s),
            sides.lateral_strain(s),
        );
        if !k.is_multiple_of(every) {
            continue;
        }
        let sample = window.take(s.step, s.time, s.breaks.len());
        control.observe(k, &sample);
        let (new_peak, stop) = watch.observe(sample, k > loading.ramp_steps);
        if new_peak {
            at_peak = snapshot(s);
        }
        series.offer(watch.samples.len() - 1, || snapshot(s));
        show_progress(bar, &watch, &sample);
        if let Some(reason) = stop {
            break reason;
        }
    };
    // The stop state before the catalog is moved out: its crack prefix is the whole catalog.
    let at_stop = snapshot(s);
    let series = series
        .into_states()
        .into_iter()
        .map(|(_, state)| state)
        .filter(|state| state.step != at_peak.step && state.step != at_stop.step)
        .collect();
    Ok(PlatenRun {
        samples: watch.samples,
        peak: watch.peak,
        stop,
        cracks: std::mem::take(&mut s.breaks),
        at_peak,
        at_stop,
        series,
        timestep: s.dt,
        fast_end: control.fast_end,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Per-step force history: a linear rise to 100 at step 4000, a plateau, and optionally one
    /// step at zero force (a ringing dip) or a sustained drop to 50 from step 6000; cracks grow
    /// by one per step after the peak.
    fn feed(dip_at: Option<u64>, drop_from: Option<u64>) -> Option<(StopReason, u64)> {
        let loading = crate::config::Study::quick().loading;
        let mut watch = PeakWatch::new(&loading);
        let mut w = Window::default();
        let every = 400;
        for step in 1..=10_000u64 {
            let mut f = (step as f64 / 40.0).min(100.0);
            if dip_at == Some(step) {
                f = 0.0;
            }
            if drop_from.is_some_and(|d| step >= d) {
                f = 50.0;
            }
            w.add(1e-6 * step as f64, f, 0.0);
            if step % every == 0 {
                let cracks = step.saturating_sub(4000) as usize;
                if let (_, Some(r)) = watch.observe(w.take(step, 0.0, cracks), step > 2000) {
                    return Some((r, step));
                }
            }
        }
        None
    }

    #[test]
    fn a_drop_without_new_cracks_is_not_taken_for_the_post_peak() {
        // Elastic ringing at a small load: window means fall far below 70 % of an early peak,
        // but no bond has broken since it; the test runs on to the strain limit.
        let loading = crate::config::Study::quick().loading;
        let mut watch = PeakWatch::new(&loading);
        let sample = |step: u64, force: f64| Sample {
            step,
            time: 0.0,
            axial_strain: 1e-6 * step as f64,
            force,
            lateral_strain: 0.0,
            cracks: 0,
        };
        assert_eq!(watch.observe(sample(400, 1.0), true), (true, None));
        assert_eq!(watch.observe(sample(800, 0.2), true), (false, None));
        let (_, stop) = watch.observe(sample(20_000, 0.3), true);
        assert_eq!(stop, Some(StopReason::StrainLimit));
    }

    #[test]
    fn a_one_step_dip_does_not_stop_the_test_but_a_sustained_drop_does() {
        // One instantaneous sample at 0 would be far below 70 % of the peak; its window's mean is
        // 99.75 % of it.
        assert_eq!(feed(Some(7001), None), None);
        // A drop to 50 % from step 6000 fires at the end of the first window wholly inside it.
        assert_eq!(feed(None, Some(6000)), Some((StopReason::PostPeak, 6400)));
    }

    #[test]
    fn a_series_keeps_between_wanted_and_twice_wanted_evenly_spaced_states_to_the_end() {
        for wanted in 1..6usize {
            for samples in 1..300usize {
                let mut series = Series::new(wanted);
                for k in 0..samples {
                    series.offer(k, || 10 * k);
                }
                let kept = series.into_states();
                assert!(kept.iter().all(|&(i, state)| state == 10 * i));
                // Every multiple of one stride from the first sample up to the last one.
                let stride = kept.get(1).map_or(samples, |&(second, _)| second);
                assert!(
                    kept.iter().enumerate().all(|(n, &(i, _))| i == n * stride),
                    "{kept:?}"
                );
                assert!(samples - 1 - kept.last().unwrap().0 < stride, "{kept:?}");
                assert!(kept.len() <= 2 * wanted, "{wanted} {samples}: {kept:?}");
                assert!(
                    kept.len() >= wanted.min(samples),
                    "{wanted} {samples}: {kept:?}"
                );
            }
        }
        let mut none = Series::<u8>::new(0);
        none.offer(0, || unreachable!("no state is taken when none is wanted"));
        assert!(none.into_states().is_empty());
    }

    #[test]
    fn an_approach_ramps_up_to_its_speed_then_down_to_the_platen_velocity_without_a_jump() {
        let mut loading = crate::config::Study::quick().loading;
        let (slow, fast, r) = (loading.platen_velocity, 8.0 * loading.platen_velocity, 100);
        loading.ramp_steps = r;
        // Without a fast phase: the plain ramp to the platen velocity.
        assert_eq!(
            platen_speed(&loading, None, 0, None),
            slow * (1.0 / r as f64)
        );
        assert_eq!(platen_speed(&loading, None, r - 1, None), slow);
        assert_eq!(platen_speed(&loading, None, 10 * r, Some(5)), slow);
        let (fast, top) = (Some(fast), fast);
        assert_eq!(platen_speed(&loading, fast, r - 1, None), top);
        assert_eq!(platen_speed(&loading, fast, 10 * r, None), top);
        // Ended after step 3r: from the speed of that step down to `slow` in r steps, no faster
        // than the ramp's own rate of change, then constant.
        let end = 3 * r;
        let speeds: Vec<f64> = (end..end + 3 * r)
            .map(|k| platen_speed(&loading, fast, k, Some(end)))
            .collect();
        let step = (top - slow) / r as f64;
        let mut previous = platen_speed(&loading, fast, end - 1, None);
        for &v in &speeds {
            assert!(
                v <= previous && previous - v <= step * (1.0 + 1e-12),
                "{v} {previous}"
            );
            previous = v;
        }
        assert!((speeds[(r - 1) as usize] - slow).abs() <= 1e-15 * top);
        assert!(
            speeds[r as usize..]
                .iter()
                .all(|&v| v == speeds[r as usize])
        );
        // Ended during the first ramp, at a quarter of the fast speed: down from there.
        let early = platen_speed(&loading, fast, r / 4, Some(r / 4));
        assert!(early < top / 4.0 && early > slow, "{early}");
    }

    /// The study's fast phase on a synthetic break history: no crack for 40 windows, then one per
    /// window. It never exceeds factor × v, ends at the first window holding its crack count, and
    /// is at the platen velocity within the ramp steps after it; a fraction 0 ends it at the first
    /// crack, and cracks present before the test do not count.
    #[test]
    fn the_fast_phase_slows_to_the_platen_velocity_within_its_ramp_after_the_cracks_begin() {
        let mut loading = crate::config::Study::quick().loading;
        loading.ramp_steps = 1000;
        let (v, factor) = (loading.platen_velocity, 4.0);
        let every = window_steps(&loading);
        let sample = |k: u64, cracks: usize| Sample {
            step: k,
            time: 0.0,
            axial_strain: 0.0,
            force: 0.0,
            lateral_strain: 0.0,
            cracks,
        };
        let history = |first_crack_window: u64, before: usize| {
            move |k: u64| before + (k / every).saturating_sub(first_crack_window) as usize
        };
        for (fraction, bonds, before, wanted_cracks) in
            [(0.0, 5000, 0, 1), (0.001, 5000, 0, 5), (0.001, 5000, 7, 5)]
        {
            loading.fast_phase = Some(crate::config::FastPhase {
                velocity_factor: factor,
                until_crack_fraction: fraction,
            });
            let cracks = history(40, before);
            let mut c = PlatenControl::new(&loading, None, bonds, before);
            let mut speeds = Vec::new();
            for k in 0..200 * every {
                speeds.push(c.speed(k));
                if (k + 1).is_multiple_of(every) {
                    c.observe(k + 1, &sample(k + 1, cracks(k + 1)));
                }
            }
            let end = c.fast_end.expect("the cracks end the fast phase");
            assert_eq!(
                cracks(end) - before,
                wanted_cracks,
                "fraction {fraction}: ended at the first window with enough cracks"
            );
            assert!(cracks(end - every) - before < wanted_cracks);
            assert!(
                speeds.iter().all(|&s| s <= factor * v),
                "never above its maximum"
            );
            assert_eq!(
                speeds[(end - 1) as usize],
                factor * v,
                "fast until the trigger"
            );
            let ramp = loading.ramp_steps as usize;
            let slow_from = end as usize + ramp - 1;
            assert!(
                (speeds[slow_from] - v).abs() <= 1e-12 * v,
                "slow within the ramp"
            );
            assert!(speeds[slow_from..].iter().all(|&s| s == speeds[slow_from]));
        }
    }
}
