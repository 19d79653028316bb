//! Biaxial (confined) compression: the UCS specimen between the platens and two side walls that a
//! servo holds at the confining stress σ3 (as PFC's biaxial test). The specimen is first brought to
//! the isotropic stress σ3 (platens servo-controlled too), then loaded axially at the platen
//! velocity while the side walls keep σ3. The peak σ1 at several σ3 gives the model's own
//! Mohr–Coulomb envelope: σ1 = σ_c + N σ3 with N = (1 + sin φ)/(1 − sin φ).
//!
//! Servo: each wall moves at v = α (σ_measured − σ_target) A / (k_wall Δt) (inward when the stress
//! is too low), with α = 0.5 of the error closed per step, A the loaded side area and k_wall the sum
//! of the wall's active contact stiffnesses, capped at `MAX_SERVO_SPEED`.

use super::platens::{self, BOTTOM, PlatenRun, Sides, StopReason, TOP};
use super::rig::Rig;
use crate::contact::ContactLaw;
use crate::error::Result;
use crate::model::Wall;
use crate::packing::AssembledSpecimen;
use crate::solver::Solver;
use crate::units::THICKNESS;
use serde::{Deserialize, Serialize};

/// Index of the left side wall.
pub const LEFT: usize = 2;
/// Index of the right side wall.
pub const RIGHT: usize = 3;
/// Fraction of the stress error a servo step closes [-].
pub const SERVO_GAIN: f64 = 0.5;
/// Fastest a servo-controlled wall may move [m/s].
pub const MAX_SERVO_SPEED: f64 = 0.5;
/// Confinement phase: stresses within this fraction of σ3 count as reached [-].
pub const CONFINEMENT_TOLERANCE: f64 = 0.01;

/// Summary of one biaxial test.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BiaxialSummary {
    /// Confining stress σ3 [Pa].
    pub confining_stress: f64,
    /// Peak axial stress σ1 [Pa].
    pub peak_axial_stress: f64,
    /// Axial strain at the peak [-].
    pub peak_strain: f64,
    /// Why the test stopped.
    pub stop: StopReason,
    /// Steps run, confinement included.
    pub steps: u64,
}

fn wall_stiffness(s: &Solver, wall: usize) -> f64 {
    s.wall_contacts
        .iter()
        .filter(|c| c.wall as usize == wall && c.law.normal_force < 0.0)
        .map(|c| c.law.stiffness().normal)
        .sum::<f64>()
        .max(1.0)
}

fn servo_speed(s: &Solver, wall: usize, measured: f64, target: f64, area: f64) -> f64 {
    let v = SERVO_GAIN * (measured - target) * area / (wall_stiffness(s, wall) * s.dt);
    v.clamp(-MAX_SERVO_SPEED, MAX_SERVO_SPEED)
}

/// Side walls servo-controlled to σ3.
pub struct Confinement {
    /// σ3 [Pa].
    pub stress: f64,
    /// Width between the side walls when axial loading starts [m].
    pub width0: f64,
}

impl Confinement {
    fn height(s: &Solver) -> f64 {
        s.walls[TOP].a[1] - s.walls[BOTTOM].a[1]
    }
    fn width(s: &Solver) -> f64 {
        s.walls[RIGHT].a[0] - s.walls[LEFT].a[0]
    }
    /// Lateral stresses on the left and right walls, compression + [Pa].
    fn lateral(s: &Solver) -> (f64, f64) {
        let area = Self::height(s) * THICKNESS;
        (
            -s.walls[LEFT].force[0] / area,
            s.walls[RIGHT].force[0] / area,
        )
    }
}

impl Sides for Confinement {
    fn control(&mut self, s: &mut Solver) {
        let area = Self::height(s) * THICKNESS;
        let (l, r) = Self::lateral(s);
        // Too little stress: move inward (left wall +x, right wall −x).
        let vl = -servo_speed(s, LEFT, l, self.stress, area);
        let vr = servo_speed(s, RIGHT, r, self.stress, area);
        s.walls[LEFT].velocity = [vl, 0.0];
        s.walls[RIGHT].velocity = [vr, 0.0];
    }
    fn lateral_strain(&self, s: &Solver) -> f64 {
        Self::width(s) / self.width0 - 1.0
    }
    fn confining_force(&self, s: &Solver) -> f64 {
        self.stress * Self::width(s) * THICKNESS
    }
}

/// Run one biaxial test at confining stress `sigma3` [Pa].
pub fn run(
    spec: &AssembledSpecimen,
    rig: &Rig,
    sigma3: f64,
) -> Result<(PlatenRun, BiaxialSummary)> {
    let mut s = rig.solver(spec);
    platens::add_platens(&mut s, 0.0);
    let b = &s.balls;
    let n = b.len();
    let x0 = (0..n)
        .map(|i| b.x[i] - b.radius[i])
        .fold(f64::MAX, f64::min);
    let x1 = (0..n)
        .map(|i| b.x[i] + b.radius[i])
        .fold(f64::MIN, f64::max);
    let (y0, y1) = (s.walls[BOTTOM].a[1], s.walls[TOP].a[1]);
    let extra = 0.1 * (y1 - y0);
    // The platens overhang the side walls by a quarter of the width on each side, so they cover
    // the specimen however far it widens before the strain limit; the side walls overhang the
    // platens' height range so that corner balls always meet one.
    let overhang = 0.25 * (x1 - x0);
    s.walls[BOTTOM] = Wall::new([x0 - overhang, y0], [x1 + overhang, y0]);
    s.walls[TOP] = Wall::new([x1 + overhang, y1], [x0 - overhang, y1]);
    s.walls.push(Wall::new([x0, y1 + extra], [x0, y0 - extra]));
    s.walls.push(Wall::new([x1, y0 - extra], [x1, y1 + extra]));
    s.rebuild();
    s.compute_forces(0.0);
    // Isotropic confinement: all four walls servo-controlled to σ3.
    let mut conf = Confinement {
        stress: sigma3,
        width0: x1 - x0,
    };
    let mut settled = 0;
    for _ in 0..200_000 {
        conf.control(&mut s);
        let w = Confinement::width(&s) * THICKNESS;
        let axial = 0.5 * (s.walls[TOP].force[1] - s.walls[BOTTOM].force[1]) / w;
        let vb = -servo_speed(&s, BOTTOM, axial, sigma3, w);
        s.walls[BOTTOM].velocity = [0.0, vb];
        s.walls[TOP].velocity = [0.0, -vb];
        s.cycle()?;
        let (l, r) = Confinement::lateral(&s);
        let ok = [l, r, axial]
            .iter()
            .all(|v| (v / sigma3 - 1.0).abs() < CONFINEMENT_TOLERANCE);
        settled = if ok { settled + 1 } else { 0 };
        if settled >= 200 {
            break;
        }
    }
    let steps_confining = s.step;
    conf.width0 = Confinement::width(&s);
    let h = Confinement::height(&s);
    let run = platens::run(&mut s, rig, h, &mut conf, 0)?;
    let p = run.samples[run.peak];
    let width = conf.width0 * (1.0 + p.lateral_strain);
    let summary = BiaxialSummary {
        confining_stress: sigma3,
        peak_axial_stress: sigma3 + p.force / (width * THICKNESS),
        peak_strain: p.axial_strain,
        stop: run.stop,
        steps: run
            .samples
            .last()
            .map(|x| x.step)
            .unwrap_or(steps_confining),
    };
    Ok((run, summary))
}

/// Mohr–Coulomb envelope from biaxial peaks: σ1 = σ_c + N σ3, φ = asin((N − 1)/(N + 1)),
/// c = σ_c (1 − sin φ)/(2 cos φ). Only tests that went post-peak count: one that ended on the
/// strain limit has no peak, just its largest stress so far. Returns (φ [rad], c [Pa], fit), or
/// `None` with fewer than two post-peak tests.
pub fn envelope(tests: &[BiaxialSummary]) -> Option<(f64, f64, crate::analysis::fit::LinearFit)> {
    let peaked: Vec<&BiaxialSummary> = tests
        .iter()
        .filter(|t| t.stop == StopReason::PostPeak)
        .collect();
    if peaked.len() < 2 {
        return None;
    }
    let x: Vec<f64> = peaked.iter().map(|t| t.confining_stress).collect();
    let y: Vec<f64> = peaked.iter().map(|t| t.peak_axial_stress).collect();
    let l = crate::analysis::fit::linear(&x, &y)?;
    let n = l.slope;
    if n <= 1.0 {
        return None;
    }
    let phi = ((n - 1.0) / (n + 1.0)).asin();
    Some((phi, l.intercept * (1.0 - phi.sin()) / (2.0 * phi.cos()), l))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn envelope_recovers_a_known_friction_angle() {
        let phi = 40f64.to_radians();
        let n = (1.0 + phi.sin()) / (1.0 - phi.sin());
        let tests: Vec<BiaxialSummary> = [5e6, 10e6, 20e6]
            .iter()
            .map(|&s3| BiaxialSummary {
                confining_stress: s3,
                peak_axial_stress: 100e6 + n * s3,
                peak_strain: 0.0,
                stop: StopReason::PostPeak,
                steps: 0,
            })
            .collect();
        let (p, c, _) = envelope(&tests).unwrap();
        assert!((p - phi).abs() < 1e-12);
        // A run that ended on the strain limit is left out, whatever its largest stress.
        let mut with_unpeaked = tests.clone();
        with_unpeaked.push(BiaxialSummary {
            confining_stress: 30e6,
            peak_axial_stress: 1.0,
            stop: StopReason::StrainLimit,
            ..tests[0]
        });
        assert_eq!(envelope(&with_unpeaked).unwrap().0, p);
        assert!(envelope(&with_unpeaked[2..]).is_none());
        // σ_c = 2c cos φ / (1 − sin φ).
        assert!((2.0 * c * phi.cos() / (1.0 - phi.sin()) - 100e6).abs() < 1e-3);
    }
}
