//! Direct tension of the rectangular specimen between two grips: the balls whose centres lie
//! within [`GRIP_FRACTION`] of the height from either end are the grips and move rigidly apart
//! at ±v (the loading's platen velocity, ramped like the platens); everything between is free.
//! The tensile strength is the peak of the window-mean grip force over the width, so a direct
//! tensile strength (DTS) stands beside the Brazilian one (what Itasca's UCS/σt ratios quote;
//! LdB lab: DTS ≈ 6.9 MPa against BTS ≈ 8.8 MPa).
//!
//! The grips move at the platens' speed, ramped alike ([`super::platens`]).
//!
//! A grip ball is made kinematic by giving it infinite mass and moment of inertia: the leapfrog
//! update then leaves its velocity as set (F/m = 0, the damping term too) and its spin at 0,
//! its timestep bound drops out of the minimum, and the engine needs no special case. The grip
//! force is the sum of the contact forces on the top grip's balls (their unbalanced force, which
//! nothing else acts on), + tension; the bottom grip's is its mirror up to the inertia of the
//! free part.

use super::platens::{
    PeakWatch, PlatenControl, Window, bond_elements, show_progress, window_steps,
};
use super::rig::Rig;
use super::{Sample, StopReason};
use crate::config::Loading;
use crate::error::Result;
use crate::packing::AssembledSpecimen;
use crate::record::BreakEvent;
use crate::solver::Solver;
use crate::units::THICKNESS;
use serde::{Deserialize, Serialize};

/// Each grip is the balls within this fraction of the specimen height from its end [-].
pub const GRIP_FRACTION: f64 = 0.1;

/// Summary of a direct-tension test.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DirectTensionSummary {
    /// Peak tensile stress: peak grip force over the width (DTS) [Pa].
    pub tensile_strength: f64,
    /// Axial strain at the peak, + extension, over the initial grip-to-grip length [-].
    pub peak_strain: f64,
    /// Why the test stopped.
    pub stop: StopReason,
    /// Cracks at the peak.
    pub cracks_at_peak: usize,
    /// Steps run.
    pub steps: u64,
}

/// Balls of the two grips: (bottom, top), ball indices in increasing order.
pub fn grips(s: &Solver, fraction: f64) -> (Vec<usize>, Vec<usize>) {
    let b = &s.balls;
    let (lo, hi) = (0..b.len()).fold((f64::MAX, f64::MIN), |(lo, hi), i| {
        (lo.min(b.y[i] - b.radius[i]), hi.max(b.y[i] + b.radius[i]))
    });
    let band = fraction * (hi - lo);
    let bottom = (0..b.len()).filter(|&i| b.y[i] < lo + band).collect();
    let top = (0..b.len()).filter(|&i| b.y[i] > hi - band).collect();
    (bottom, top)
}

/// Pull `bottom` and `top` apart until the stop rule fires; `width` is the specimen width [m].
/// Returns the window-mean history (force + tension [N/m], axial strain + extension), the
/// summary and the break events.
pub fn pull(
    s: &mut Solver,
    bottom: &[usize],
    top: &[usize],
    loading: &Loading,
    width: f64,
    bar: &indicatif::ProgressBar,
) -> Result<(Vec<Sample>, DirectTensionSummary, Vec<BreakEvent>)> {
    for &i in bottom.iter().chain(top) {
        s.balls.mass[i] = f64::INFINITY;
        s.balls.inertia[i] = f64::INFINITY;
        s.balls.spin[i] = 0.0;
    }
    let mean_y = |s: &Solver, set: &[usize]| {
        set.iter().map(|&i| s.balls.y[i]).sum::<f64>() / set.len().max(1) as f64
    };
    let length0 = mean_y(s, top) - mean_y(s, bottom);
    let every = window_steps(loading);
    let mut watch = PeakWatch::new(loading);
    let mut window = Window::default();
    let mut k: u64 = 0;
    let mut control = PlatenControl::new(loading, None, bond_elements(s), s.breaks.len());
    let stop = loop {
        let v = control.speed(k);
        for (set, vy) in [(bottom, -v), (top, v)] {
            for &i in set {
                s.balls.vx[i] = 0.0;
                s.balls.vy[i] = vy;
            }
        }
        s.cycle()?;
        k += 1;
        let force = -top.iter().map(|&i| s.balls.fy[i]).sum::<f64>();
        let strain = (mean_y(s, top) - mean_y(s, bottom) - length0) / length0;
        window.add(strain, force, 0.0);
        if !k.is_multiple_of(every) {
            continue;
        }
        let sample = window.take(s.step, s.time, s.breaks.len());
        control.observe(k, &sample);
        let (_, stop) = watch.observe(sample, k > loading.ramp_steps);
        show_progress(bar, &watch, &sample);
        if let Some(reason) = stop {
            break reason;
        }
    };
    let p = watch.samples[watch.peak];
    let summary = DirectTensionSummary {
        tensile_strength: p.force / (width * THICKNESS),
        peak_strain: p.axial_strain,
        stop,
        cracks_at_peak: p.cracks,
        steps: k,
    };
    Ok((watch.samples, summary, std::mem::take(&mut s.breaks)))
}

/// Run a direct-tension test on an assembled rectangular specimen.
pub fn run(
    spec: &AssembledSpecimen,
    rig: &Rig,
) -> Result<(Vec<Sample>, DirectTensionSummary, Vec<BreakEvent>)> {
    let mut s = rig.solver(spec);
    let (bottom, top) = grips(&s, GRIP_FRACTION);
    let width = super::uniaxial::spec_width(spec);
    pull(&mut s, &bottom, &top, rig.loading, width, rig.progress)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::JointParams;
    use crate::contact::assignment::NewContacts;
    use crate::contact::flat_joint::FlatJoint;
    use crate::contact::{Law, Mode};
    use crate::model::Balls;
    use crate::solver::{Contact, Settings};

    /// A vertical chain of four touching 1 mm balls bonded by flat joints, the end balls gripped,
    /// the middle joint the weakest (σ_c; the others 2σ_c): in pure tension every element carries
    /// F/A, so the chain breaks there, in tension, when the grip force reaches σ_c · 2R · t.
    #[test]
    fn a_bonded_chain_breaks_in_tension_at_the_analytic_force() {
        let (r, sigma_c) = (1e-3, 10e6);
        let centres: Vec<[f64; 2]> = (0..4).map(|k| [0.0, 2.0 * r * k as f64]).collect();
        let balls = Balls::new(&centres, &[r; 4], 2650.0);
        let params = JointParams {
            kn: 60e9 / (2.0 * r),
            ks: 60e9 / (2.0 * r) / 1.5,
            tensile: sigma_c,
            cohesion: 1e9,
            tan_friction_angle: 0.0,
            friction: 0.5,
        };
        let contacts = (0..3)
            .map(|k| {
                let tensile = if k == 1 { sigma_c } else { 2.0 * sigma_c };
                Contact {
                    i: k,
                    j: k + 1,
                    law: Law::FlatJoint(FlatJoint::bonded(
                        JointParams { tensile, ..params },
                        r,
                        r,
                        4,
                    )),
                }
            })
            .collect();
        let settings = Settings {
            damping: 0.7,
            timestep_safety: 0.8,
            skin: 0.2 * r,
            max_speed: 200.0,
            fixed_timestep: None,
        };
        let mut s = Solver::new(
            balls,
            Vec::new(),
            contacts,
            NewContacts::linear(60e9, 1.5, 0.5),
            settings,
        );
        let loading = Loading {
            platen_velocity: 1e-3,
            ramp_steps: 100,
            ..crate::config::Study::quick().loading
        };
        let bar = indicatif::ProgressBar::hidden();
        let (_, t, breaks) = pull(&mut s, &[0], &[3], &loading, 2.0 * r, &bar).unwrap();
        let analytic = sigma_c * 2.0 * r * THICKNESS;
        let peak = t.tensile_strength * 2.0 * r * THICKNESS;
        assert!(
            (peak / analytic - 1.0).abs() < 0.03,
            "peak grip force {peak} N/m against σ_c·2R·t = {analytic} N/m"
        );
        assert_eq!(t.stop, StopReason::PostPeak);
        // The middle joint broke, all four elements at once, in tension.
        assert_eq!(breaks.len(), 4, "{breaks:?}");
        assert!(breaks.iter().all(|b| b.mode == Mode::Tension));
        assert!(breaks.iter().all(|b| (b.ball1, b.ball2) == (1, 2)));
    }
}
