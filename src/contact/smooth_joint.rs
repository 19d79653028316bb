//! # Smooth-joint model (SJM): every inter-granular contact
//!
//! **Summary.** A planar joint with a normal n̂_j fixed in global axes (the grain-boundary edge the
//! contact straddles). Relative motion is resolved in the joint's frame, not along the line of
//! centres, so balls on either side slide past one another along the joint without interlocking.
//!
//! **Equations.** Δδ_n = Δδ·n̂_j, Δδ_s = Δδ·t̂_j with t̂_j = ẑ×n̂_j; u_n += Δδ_n.
//! Bonded: F_n = K_n u_n (tension allowed). Unbonded: F_n = K_n min(u_n − u_dil, 0).
//! Shear trial F_s* = F_s − K_s Δδ_s. F_c = −F_n n̂_j + F_s t̂_j on piece 2; M_c = 0 (the force still
//! acts at the contact point, so the balls receive lever-arm torques).
//!
//! **Parameters.** k_n, k_s per unit area [Pa/m]; K_n = k_n A, K_s = k_s A with A = 2Rt,
//! R = λ min(R1, R2), λ = 1; σ_c tensile strength [Pa]; c cohesion [Pa]; φ friction angle [rad];
//! μ friction coefficient [-]; ψ dilation angle [rad].
//!
//! **State.** u_n [m] (opening +), F_s [N/m], bonded flag, u_dil [m].
//!
//! **Breakage.** Bonded: σ = F_n/A ≥ σ_c → tension break, F_n → unbonded value, F_s = 0; else
//! |F_s*|/A ≥ c − σ tan φ → shear break, then the unbonded rule. Unbonded: F_n ≥ 0 (open) ⇒ F_s = 0;
//! else |F_s*| > −μF_n ⇒ slip Δs = (|F_s*| − F^μ)/K_s, F_s = F^μ sign(F_s*), u_dil += tanψ Δs and F_n
//! is updated with the new u_dil.
//!
//! **Restrictions.** Small-strain mode (`sj_large = false`): the contact never expires and its frame
//! never turns.
//!
//! **References.** Mas Ivars et al. (2011); PFC 7 `cmsmoothjoint`; physics.md §3.

use super::{
    ContactLaw, ElementBreak, JointParams, Kinematics, Mode, Response, Stiffness, coulomb, dot,
};
use crate::geometry::Point;
use crate::units::THICKNESS;

/// Strength and stiffness of a smooth joint.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SmoothJointParams {
    /// k_n, k_s, tensile strength, cohesion, tan φ and μ, as a flat joint's (flattened in files).
    #[serde(flatten)]
    pub joint: JointParams,
    /// tan ψ of the dilation angle [-].
    pub tan_dilation: f64,
}

/// Smooth joint: geometry, parameters and state.
#[derive(Debug, Clone, PartialEq)]
pub struct SmoothJoint {
    /// Stiffness and strength.
    pub params: SmoothJointParams,
    /// Joint normal n̂_j, fixed in global axes, pointing into piece 2 [-].
    pub normal: Point,
    /// Joint area A = 2Rt [m²/m].
    pub area: f64,
    /// Normal displacement since installation u_n [m].
    pub opening: f64,
    /// Shear force F_s [N/m].
    pub shear_force: f64,
    /// Last normal force (+ tension) [N/m].
    pub normal_force: f64,
    /// Dilation offset u_dil [m].
    pub dilation: f64,
    /// Still bonded.
    pub bonded: bool,
}

impl SmoothJoint {
    /// A bonded, stress-free joint between balls of radii r1, r2 [m] with joint normal `normal`
    /// (unit, oriented into piece 2).
    pub fn bonded(params: SmoothJointParams, r1: f64, r2: f64, normal: Point) -> SmoothJoint {
        SmoothJoint {
            params,
            normal,
            area: 2.0 * r1.min(r2) * THICKNESS,
            opening: 0.0,
            shear_force: 0.0,
            normal_force: 0.0,
            dilation: 0.0,
            bonded: true,
        }
    }

    /// Make an installed joint unbonded with its surfaces `gap` apart along the joint normal
    /// (0: touching): it carries compression and friction once closed, never tension [m].
    pub fn unbond(&mut self, gap: f64) {
        self.bonded = false;
        self.opening = gap;
    }

    /// Joint tangent t̂_j = ẑ×n̂_j.
    pub fn tangent(&self) -> Point {
        [-self.normal[1], self.normal[0]]
    }

    fn unbonded_normal(&self) -> f64 {
        self.params.joint.kn * self.area * (self.opening - self.dilation).min(0.0)
    }

    /// Coulomb rule with dilation for an unbonded joint; returns (F_n, F_s).
    fn slide(&mut self, trial: f64) -> (f64, f64) {
        let ks = self.params.joint.ks * self.area;
        let fn_ = self.unbonded_normal();
        if fn_ >= 0.0 {
            return (fn_, 0.0);
        }
        let limit = -self.params.joint.friction * fn_;
        if trial.abs() > limit {
            let slip = if ks > 0.0 {
                (trial.abs() - limit) / ks
            } else {
                0.0
            };
            self.dilation += self.params.tan_dilation * slip;
            (self.unbonded_normal(), coulomb(trial, limit))
        } else {
            (fn_, trial)
        }
    }
}

impl ContactLaw for SmoothJoint {
    fn respond(&mut self, k: &Kinematics) -> Response {
        let t = self.tangent();
        self.opening += dot(k.increment, self.normal);
        let ks = self.params.joint.ks * self.area;
        let trial = self.shear_force - ks * dot(k.increment, t);
        let (mut broken, mut in_shear) = (0u8, 0u8);
        let (fn_, fs) = if self.bonded {
            let f = self.params.joint.kn * self.area * self.opening;
            let sigma = f / self.area;
            if sigma >= self.params.joint.tensile {
                self.bonded = false;
                broken = 1;
                (self.unbonded_normal(), 0.0)
            } else if trial.abs() / self.area
                >= self.params.joint.cohesion - sigma * self.params.joint.tan_friction_angle
            {
                self.bonded = false;
                broken = 1;
                in_shear = 1;
                self.slide(trial)
            } else {
                (f, trial)
            }
        } else {
            self.slide(trial)
        };
        self.normal_force = fn_;
        self.shear_force = fs;
        Response {
            force: [
                -fn_ * self.normal[0] + fs * t[0],
                -fn_ * self.normal[1] + fs * t[1],
            ],
            moment: 0.0,
            normal_force: fn_,
            shear_force: fs,
            broken,
            broken_in_shear: in_shear,
        }
    }

    fn stiffness(&self) -> Stiffness {
        Stiffness {
            normal: self.params.joint.kn * self.area,
            shear: self.params.joint.ks * self.area,
            rotational: 0.0,
        }
    }

    fn strain_energy(&self) -> f64 {
        let kn = self.params.joint.kn * self.area;
        let ks = self.params.joint.ks * self.area;
        let mut e = 0.0;
        if kn > 0.0 {
            e += 0.5 * self.normal_force * self.normal_force / kn;
        }
        if ks > 0.0 {
            e += 0.5 * self.shear_force * self.shear_force / ks;
        }
        e
    }

    fn bonded_elements(&self) -> u32 {
        self.bonded as u32
    }

    /// The joint breaks whole: one break over its length, at the contact point, with its normal.
    fn breaks(&self, broken: u8, in_shear: u8) -> Vec<ElementBreak> {
        if broken == 0 {
            return Vec::new();
        }
        vec![ElementBreak {
            element: 0,
            mode: if in_shear != 0 {
                Mode::Shear
            } else {
                Mode::Tension
            },
            offset: 0.0,
            length: self.area / THICKNESS,
            joint_normal: self.normal,
        }]
    }
}
