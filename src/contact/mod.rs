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
mod kinematics;
pub mod linear;
pub mod smooth_joint;

use crate::geometry::Point;
pub use flat_joint::FlatJoint;
pub use kinematics::{
    Body, Kinematics, clearly_apart, kinematics, moments_about_centres, point_velocity,
    wall_kinematics,
};
pub use linear::Linear;
pub use smooth_joint::SmoothJoint;

/// Stiffness and strength per unit area of a bonded interface: a flat joint's, and a smooth
/// joint's before its dilation.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct JointParams {
    /// Normal stiffness per unit area k_n [Pa/m].
    pub kn: f64,
    /// Shear stiffness per unit area k_s [Pa/m].
    pub ks: f64,
    /// Tensile strength σ_c [Pa].
    pub tensile: f64,
    /// Cohesion c [Pa].
    pub cohesion: f64,
    /// tan φ of the friction angle [-].
    pub tan_friction_angle: f64,
    /// Friction coefficient μ [-].
    pub friction: f64,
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
    /// The bond elements a response's masks name (`broken`, `in_shear`: bit e = element e, as in
    /// [`Response`]), in element order, described by the law that broke them.
    fn breaks(&self, broken: u8, in_shear: u8) -> Vec<ElementBreak>;
}

/// One bond element that a force update broke, as its law describes it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElementBreak {
    /// Element index (0 for a smooth joint).
    pub element: u8,
    /// Failure mode.
    pub mode: Mode,
    /// The element centre's offset from the contact point along the tangent [m].
    pub offset: f64,
    /// Length of the broken interface [m].
    pub length: f64,
    /// The joint's fixed normal; [0, 0] for a law acting along the line of centres [-].
    pub joint_normal: Point,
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
    fn breaks(&self, broken: u8, in_shear: u8) -> Vec<ElementBreak> {
        match self {
            Law::Linear(l) => l.breaks(broken, in_shear),
            Law::FlatJoint(l) => l.breaks(broken, in_shear),
            Law::SmoothJoint(l) => l.breaks(broken, in_shear),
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

/// Evaluate one contact between two bodies outside the solver (tests, figures, golden files).
/// Returns the law's response plus the moments on piece 1 and piece 2 about their own centres.
pub fn single(law: &mut Law, b1: &Body, b2: &Body, dt: f64) -> (Response, f64, f64) {
    let k = kinematics(b1, b2, dt);
    let r = law.respond(&k);
    let (m1, m2) = moments_about_centres(&r, k.point, b1.position, b2.position);
    (r, m1, m2)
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
