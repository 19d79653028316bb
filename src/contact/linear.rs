//! # Linear contact model (unbonded ball–ball and ball–wall contacts)
//!
//! **Summary.** Linear springs in normal and shear with a Coulomb slider; no tension, no moment.
//!
//! **Equations.** Surface gap g_s = g_c (reference gap g_r = 0, PFC's default). Active when g_s < 0:
//! F_n = k_n g_s (negative = compression). Shear trial F_s* = F_s − k_s Δδ_s; limit F^μ = −μ F_n;
//! |F_s*| > F^μ ⇒ F_s = F^μ sign(F_s*) (slip), else F_s = F_s*. Inactive (g_s ≥ 0): F_n = F_s = 0.
//!
//! **Parameters.** k_n normal stiffness [N/m /m]; k_s shear stiffness [N/m /m]; μ friction [-].
//! Deformability method (PFC `deform emod E* kratio κ*`): k_n = A E*/L with A = 2 r t;
//! ball–ball r = min(R1, R2), L = R1 + R2; ball–facet r = R1, L = R1; k_s = k_n/κ*.
//!
//! **State.** F_s [N/m], stored as a scalar in the current (n̂, t̂) frame, which turns with the line
//! of centres.
//!
//! **Breakage.** None.
//!
//! **Restrictions.** No dashpots, no rolling resistance.
//!
//! **References.** PFC 7 linear model (`def_linear_property`), physics.md §1.

use super::{ContactLaw, ElementBreak, Kinematics, Response, Stiffness, coulomb};
use crate::units::THICKNESS;

/// Linear contact: parameters and state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Linear {
    /// Normal stiffness k_n [N/m /m].
    pub kn: f64,
    /// Shear stiffness k_s [N/m /m].
    pub ks: f64,
    /// Friction coefficient μ [-].
    pub friction: f64,
    /// Shear force F_s [N/m].
    pub shear_force: f64,
    /// Last normal force (+ tension) [N/m].
    pub normal_force: f64,
}

impl Linear {
    /// Ball–ball contact by the deformability method: `emod` E* [Pa], `kratio` κ* [-].
    pub fn ball_ball(r1: f64, r2: f64, emod: f64, kratio: f64, friction: f64) -> Linear {
        let kn = 2.0 * r1.min(r2) * THICKNESS * emod / (r1 + r2);
        Linear::new(kn, kn / kratio, friction)
    }

    /// Ball–facet contact by the deformability method (k_n = 2 E* t).
    pub fn ball_wall(r: f64, emod: f64, kratio: f64, friction: f64) -> Linear {
        let kn = 2.0 * r * THICKNESS * emod / r;
        Linear::new(kn, kn / kratio, friction)
    }

    /// From explicit stiffnesses [N/m /m].
    pub fn new(kn: f64, ks: f64, friction: f64) -> Linear {
        Linear {
            kn,
            ks,
            friction,
            shear_force: 0.0,
            normal_force: 0.0,
        }
    }

    /// The response of a contact whose pieces do not touch: no force, and the shear history is
    /// forgotten.
    #[inline]
    pub fn separate(&mut self) -> Response {
        self.shear_force = 0.0;
        self.normal_force = 0.0;
        Response::default()
    }
}

impl ContactLaw for Linear {
    #[inline]
    fn respond(&mut self, k: &Kinematics) -> Response {
        let gap = k.gap;
        if gap >= 0.0 {
            return self.separate();
        }
        let fn_ = self.kn * gap;
        let trial = self.shear_force - self.ks * k.shear_increment();
        let fs = coulomb(trial, -self.friction * fn_);
        self.shear_force = fs;
        self.normal_force = fn_;
        Response {
            force: [
                -fn_ * k.normal[0] + fs * k.tangent[0],
                -fn_ * k.normal[1] + fs * k.tangent[1],
            ],
            normal_force: fn_,
            shear_force: fs,
            ..Response::default()
        }
    }

    fn stiffness(&self) -> Stiffness {
        Stiffness {
            normal: self.kn,
            shear: self.ks,
            rotational: 0.0,
        }
    }

    fn strain_energy(&self) -> f64 {
        let mut e = 0.0;
        if self.kn > 0.0 {
            e += 0.5 * self.normal_force * self.normal_force / self.kn;
        }
        if self.ks > 0.0 {
            e += 0.5 * self.shear_force * self.shear_force / self.ks;
        }
        e
    }

    fn bonded_elements(&self) -> u32 {
        0
    }

    fn breaks(&self, _: u8, _: u8) -> Vec<ElementBreak> {
        Vec::new()
    }
}
