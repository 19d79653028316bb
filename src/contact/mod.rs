//! Contact laws and the router that evaluates them.
//!
//! Each law is a pure kernel in its own file with the same documentation template (summary,
//! equations, parameters with units, state, breakage, restrictions, references) and the same
//! interface, [`ContactLaw`]. The closed set of laws is the enum [`Law`]; the hot loop matches on it
//! (no boxing). [`kinematics`] turns two balls into the contact frame; [`evaluate`] is the router.
//!
//! Conventions (physics.md §0): piece 1 is the lower ball id (or the ball of a ball–wall contact),
//! piece 2 the other; n̂ points from 1 to 2; t̂ = ẑ×n̂ = (−n_y, n_x). Normal force F_n is positive in
//! **tension**. The force on piece 2 is F_c = −F_n n̂ + F_s t̂ (smooth joints use their own fixed
//! frame), and M_c is the moment on piece 2 about the contact point. Shear increments oppose the
//! motion of piece 2 relative to piece 1: ΔF_s = −K_s Δδ_s.

pub mod assignment;
pub mod flat_joint;
pub mod linear;
pub mod smooth_joint;

use crate::geometry::Point;
pub use flat_joint::FlatJoint;
pub use linear::Linear;
pub use smooth_joint::SmoothJoint;

/// Relative motion of the two pieces over one step, in the contact frame.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Kinematics {
    /// Unit normal from piece 1 to piece 2 [-].
    pub normal: Point,
    /// Unit tangent ẑ×n̂ [-].
    pub tangent: Point,
    /// Contact gap g_c = d − R1 − R2 (ball–wall: |p − x1| − R1) [m].
    pub gap: f64,
    /// Contact point x_c [m].
    pub point: Point,
    /// Relative contact-point displacement increment Δδ = (u2 − u1)Δt [m].
    pub increment: Point,
    /// Relative rotation increment Δθ_b = (ω2 − ω1)Δt [rad].
    pub bend_increment: f64,
}

impl Kinematics {
    /// Δδ·n̂ (+ = opening) [m].
    pub fn normal_increment(&self) -> f64 {
        dot(self.increment, self.normal)
    }
    /// Δδ·t̂ [m].
    pub fn shear_increment(&self) -> f64 {
        dot(self.increment, self.tangent)
    }
}

/// Breakage mode of a bond or bond element.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Mode {
    /// σ ≥ σ_c.
    Tension,
    /// τ ≥ c − σ tan φ.
    Shear,
}

/// What one evaluation produced.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Response {
    /// Force on piece 2, global axes [N/m].
    pub force: Point,
    /// Moment on piece 2 about the contact point [N·m/m].
    pub moment: f64,
    /// Normal force, + tension [N/m].
    pub normal_force: f64,
    /// Shear force along the law's tangent [N/m].
    pub shear_force: f64,
    /// Bit e set: element e broke this step.
    pub broken: u8,
    /// Bit e set: element e broke in shear (otherwise tension).
    pub broken_in_shear: u8,
}

/// Spring stiffnesses for the critical timestep.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Stiffness {
    /// Normal [N/m /m].
    pub normal: f64,
    /// Shear [N/m /m].
    pub shear: f64,
    /// Rotational (bending) [N·m/rad /m].
    pub rotational: f64,
}

/// The interface every contact law provides.
pub trait ContactLaw {
    /// Update the state by one step of relative motion and return forces and breaks.
    fn respond(&mut self, k: &Kinematics) -> Response;
    /// Stiffnesses bounding the timestep.
    fn stiffness(&self) -> Stiffness;
    /// Elastic strain energy stored in the contact [J/m].
    fn strain_energy(&self) -> f64;
    /// Number of intact bond elements (0 for unbonded laws).
    fn bonded_elements(&self) -> u32;
}

/// The closed set of laws, with inline state.
#[derive(Debug, Clone, PartialEq)]
pub enum Law {
    /// Unbonded frictional contact.
    Linear(Linear),
    /// Intra-granular flat joint.
    FlatJoint(FlatJoint),
    /// Inter-granular smooth joint.
    SmoothJoint(SmoothJoint),
}

impl ContactLaw for Law {
    #[inline]
    fn respond(&mut self, k: &Kinematics) -> Response {
        match self {
            Law::Linear(l) => l.respond(k),
            Law::FlatJoint(l) => l.respond(k),
            Law::SmoothJoint(l) => l.respond(k),
        }
    }
    fn stiffness(&self) -> Stiffness {
        match self {
            Law::Linear(l) => l.stiffness(),
            Law::FlatJoint(l) => l.stiffness(),
            Law::SmoothJoint(l) => l.stiffness(),
        }
    }
    fn strain_energy(&self) -> f64 {
        match self {
            Law::Linear(l) => l.strain_energy(),
            Law::FlatJoint(l) => l.strain_energy(),
            Law::SmoothJoint(l) => l.strain_energy(),
        }
    }
    fn bonded_elements(&self) -> u32 {
        match self {
            Law::Linear(l) => l.bonded_elements(),
            Law::FlatJoint(l) => l.bonded_elements(),
            Law::SmoothJoint(l) => l.bonded_elements(),
        }
    }
}

/// Which family a law belongs to (for crack classification and output).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub enum LawKind {
    /// Linear.
    Linear,
    /// Flat joint: intra-granular.
    FlatJoint,
    /// Smooth joint: inter-granular.
    SmoothJoint,
}

impl Law {
    /// Whether the contact is kept when its pieces leave detection range: bonded flat joints and
    /// smooth joints (small-strain mode) are; linear contacts and flat joints with no bonded
    /// element are deleted then (PFC deletes a contact when its pieces separate beyond detection).
    pub fn persists(&self) -> bool {
        match self {
            Law::Linear(_) => false,
            Law::FlatJoint(l) => l.bonded != 0,
            Law::SmoothJoint(_) => true,
        }
    }

    /// The fixed normal of a law that resolves forces in its own frame (smooth joints), else
    /// `None`: the law acts along the line of centres.
    pub fn fixed_normal(&self) -> Option<Point> {
        match self {
            Law::SmoothJoint(l) => Some(l.normal),
            Law::Linear(_) | Law::FlatJoint(_) => None,
        }
    }

    /// The law's family.
    pub fn kind(&self) -> LawKind {
        match self {
            Law::Linear(_) => LawKind::Linear,
            Law::FlatJoint(_) => LawKind::FlatJoint,
            Law::SmoothJoint(_) => LawKind::SmoothJoint,
        }
    }
}

#[inline]
pub(crate) fn dot(a: Point, b: Point) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// The Coulomb slider of every law: a trial shear force beyond `limit` (μ × the compressive
/// normal force, ≥ 0) [N] slides at ±`limit`, keeping the trial's sign.
#[inline]
pub(crate) fn coulomb(trial: f64, limit: f64) -> f64 {
    if trial.abs() > limit {
        limit.copysign(trial)
    } else {
        trial
    }
}

/// 2D cross product a×b (a scalar).
#[inline]
pub fn cross(a: Point, b: Point) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// One body's state as seen by a contact.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Body {
    /// Centre [m].
    pub position: Point,
    /// Velocity [m/s].
    pub velocity: Point,
    /// Spin, counter-clockwise + [rad/s].
    pub spin: f64,
    /// Radius [m].
    pub radius: f64,
}

/// Ball–ball kinematics over a step of length `dt` [s] (physics.md §0).
#[inline]
pub fn kinematics(b1: &Body, b2: &Body, dt: f64) -> Kinematics {
    let dx = b2.position[0] - b1.position[0];
    let dy = b2.position[1] - b1.position[1];
    let d = (dx * dx + dy * dy).sqrt();
    let normal = if d > 0.0 {
        [dx / d, dy / d]
    } else {
        [1.0, 0.0]
    };
    let gap = d - b1.radius - b2.radius;
    let a = b1.radius + 0.5 * gap;
    let point = [
        b1.position[0] + a * normal[0],
        b1.position[1] + a * normal[1],
    ];
    let u1 = point_velocity(b1, point);
    let u2 = point_velocity(b2, point);
    Kinematics {
        normal,
        tangent: [-normal[1], normal[0]],
        gap,
        point,
        increment: [(u2[0] - u1[0]) * dt, (u2[1] - u1[1]) * dt],
        bend_increment: (b2.spin - b1.spin) * dt,
    }
}

/// Whether two balls are apart by more than any rounding of [`kinematics`]' gap could hide:
/// d² > (R1 + R2)² (1 + 10⁻⁹), decided without the square root. A linear contact between them
/// responds exactly as [`Linear::separate`], so the hot loop can skip its kinematics.
#[inline]
pub fn clearly_apart(b1: &Body, b2: &Body) -> bool {
    let dx = b2.position[0] - b1.position[0];
    let dy = b2.position[1] - b1.position[1];
    let s = b1.radius + b2.radius;
    dx * dx + dy * dy > s * s * (1.0 + 1e-9)
}

/// Velocity of the material point of `b` at `p`: v + ω ẑ×(p − x) [m/s].
#[inline]
pub fn point_velocity(b: &Body, p: Point) -> Point {
    let rx = p[0] - b.position[0];
    let ry = p[1] - b.position[1];
    [b.velocity[0] - b.spin * ry, b.velocity[1] + b.spin * rx]
}

/// Evaluate one contact between two bodies outside the solver (tests, figures, golden files).
/// Returns the law's response plus the moments on piece 1 and piece 2 about their own centres.
pub fn single(law: &mut Law, b1: &Body, b2: &Body, dt: f64) -> (Response, f64, f64) {
    let k = kinematics(b1, b2, dt);
    let r = law.respond(&k);
    let (m1, m2) = moments_about_centres(&r, k.point, b1.position, b2.position);
    (r, m1, m2)
}

/// Moments on piece 1 and piece 2 about their centres, lever arms included (physics.md §0).
#[inline]
pub fn moments_about_centres(r: &Response, point: Point, x1: Point, x2: Point) -> (f64, f64) {
    let arm2 = [point[0] - x2[0], point[1] - x2[1]];
    let arm1 = [point[0] - x1[0], point[1] - x1[1]];
    let m2 = r.moment + cross(arm2, r.force);
    let m1 = -r.moment - cross(arm1, r.force);
    (m1, m2)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The skip test of the hot loop is only sound if "clearly apart" implies a non-negative gap
    /// as `kinematics` computes it; probe separations from just overlapping to just beyond the
    /// margin, at many radii and directions, where rounding decides.
    #[test]
    fn clearly_apart_balls_always_have_a_non_negative_gap() {
        let (mut apart, mut near) = (0, 0);
        for k in 0..2000 {
            let r1 = 1e-4 * (1.0 + 0.37 * (k % 7) as f64);
            let r2 = 1e-4 * (1.0 + 0.29 * (k % 11) as f64);
            let angle = 0.001 * k as f64;
            for rel in [-1e-12, 0.0, 1e-12, 4e-10, 5e-10, 5.1e-10, 6e-10, 1e-9] {
                let d = (r1 + r2) * (1.0 + rel);
                let b1 = Body {
                    position: [0.3 + 1e-3 * k as f64, -0.2],
                    radius: r1,
                    ..Body::default()
                };
                let b2 = Body {
                    position: [
                        b1.position[0] + d * angle.cos(),
                        b1.position[1] + d * angle.sin(),
                    ],
                    radius: r2,
                    ..Body::default()
                };
                if clearly_apart(&b1, &b2) {
                    apart += 1;
                    assert!(kinematics(&b1, &b2, 0.0).gap >= 0.0, "r {r1} {r2}, d {d}");
                } else {
                    near += 1;
                }
            }
        }
        // Both outcomes occur, so the assertion was exercised at the boundary.
        assert!(apart > 0 && near > 0, "apart {apart}, near {near}");
    }
}
