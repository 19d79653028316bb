//! # Flat-joint model (FJM): every intra-granular contact
//!
//! **Summary.** A straight interface of length 2R centred at the contact point, normal to n̂, split
//! into N elements; each element is bonded (carries tension, compression and shear up to its
//! strength) or unbonded (compression over its closed part and Coulomb friction). Broken elements
//! keep resisting rotation through compression, which fixes the parallel bond's too-low
//! compressive-to-tensile strength ratio.
//!
//! **Equations.** R = λ min(R1, R2) (radius multiplier λ); element length ℓ = 2R/N, area A_e = ℓt, centroid offset
//! s_e = −R + (e − ½)ℓ along t̂. Per step g_s += Δδ_n, θ_b += Δθ_b. The gap along the interface is
//! g(s) = g_s − θ_b s (ẑ×t̂ = −n̂). With J0 = ∫g ds and J1 = ∫g s ds over an interval:
//! * bonded element: F_n,e = k_n t J0(a_e, b_e) = k_n A_e (g_s − θ_b s_e), M_e = k_n t J1(a_e, b_e);
//! * unbonded element: the same integrals over the part where g(s) < 0 only (compression only);
//! * shear trial F_s,e* = F_s,e − k_s A_e Δδ_s.
//!
//! Sums F_n = ΣF_n,e, F_s = ΣF_s,e, M_c = ΣM_e; F_c = −F_n n̂ + F_s t̂ on piece 2. A pure bend of a
//! bonded joint gives M_c = −k_n I θ_b with I = (2/3)R³t.
//!
//! **Parameters.** k_n = E*/(R1 + R2) and k_s = k_n/κ* [Pa/m]; σ_c tensile strength [Pa]; c cohesion
//! [Pa]; φ friction angle [rad]; μ friction coefficient [-]; N elements (≤ [`MAX_ELEMENTS`]).
//!
//! **State.** g_s [m], θ_b [rad], and per element: bonded flag, F_s,e [N/m].
//!
//! **Installation** (PFC's three types, drawn per contact): *bonded* — every element bonded,
//! g_s = 0 (stress-free); *slit* — no element bonded, g_s = 0 (touching: compression and friction
//! at once, never tension); *gapped* — no element bonded, g_s = g_0 > 0, so nothing is carried
//! until the gap closes.
//!
//! **Breakage** (per bonded element, σ_e = F_n,e/A_e tension +, τ_e = |F_s,e*|/A_e):
//! tension first — σ_e ≥ σ_c breaks it (tension crack), its normal force is recomputed as unbonded
//! and F_s,e = 0; otherwise τ_e ≥ τ_c = c − σ_e tan φ breaks it in shear, the normal force is
//! recomputed as unbonded and the shear trial is capped at μ max(−F_n,e, 0).
//! Unbonded elements slip at μ max(−F_n,e, 0); an open element carries no shear.
//!
//! **Restrictions.** 2D (no twist); no residual cohesion. A flat joint never turns into another law:
//! with every element broken it stays a flat joint (compression, friction and rolling resistance
//! over its closed part) for as long as its pieces stay within detection range; the contact set
//! deletes it once they move apart beyond it ([`super::Law::persists`]).
//!
//! **References.** Potyondy (2012, 2015) flat-joint model; PFC 6/7 `cmflatjoint`; physics.md §2.

use super::{
    ContactLaw, ElementBreak, JointParams, Kinematics, Mode, Response, Stiffness, coulomb,
};
use crate::units::THICKNESS;

/// Largest number of elements per interface.
pub const MAX_ELEMENTS: usize = 4;

/// Flat joint: geometry, parameters and state.
#[derive(Debug, Clone, PartialEq)]
pub struct FlatJoint {
    /// Stiffness and strength.
    pub params: JointParams,
    /// Interface half-length R [m].
    pub half_length: f64,
    /// Number of elements N [-].
    pub elements: u8,
    /// Surface gap at the interface centre g_s [m].
    pub gap: f64,
    /// Accumulated relative rotation θ_b [rad].
    pub bend: f64,
    /// Bit e: element e is bonded.
    pub bonded: u8,
    /// Shear force per element [N/m].
    pub shear: [f64; MAX_ELEMENTS],
    /// Ablation only (never set by a study): with every element broken, act as a point contact
    /// at the interface centre — the normal force from the centre gap g_s alone and no moment,
    /// i.e. without the rolling resistance of the finite interface.
    pub point_when_broken: bool,
}

/// How a flat joint is installed.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Installation {
    /// Every element bonded, touching and stress-free.
    Bonded,
    /// No element bonded; the notional surfaces start apart by this gap g_0 [m]: > 0 for a
    /// gapped joint at installation; a contact formed during a test starts at its present
    /// surface gap, of either sign.
    Gapped(f64),
    /// No element bonded, touching (g_0 = 0).
    Slit,
}

impl FlatJoint {
    /// A stress-free joint between balls of radii r1, r2 [m] with interface half-length
    /// λ min(r1, r2) (λ = `radius_multiplier` [-]).
    pub fn new(
        params: JointParams,
        r1: f64,
        r2: f64,
        elements: u8,
        radius_multiplier: f64,
        installation: Installation,
    ) -> FlatJoint {
        let n = elements.clamp(1, MAX_ELEMENTS as u8);
        let (gap, bonded) = match installation {
            Installation::Bonded => (0.0, ((1u16 << n) - 1) as u8),
            Installation::Gapped(g0) => (g0, 0),
            Installation::Slit => (0.0, 0),
        };
        FlatJoint {
            params,
            half_length: radius_multiplier * r1.min(r2),
            elements: n,
            gap,
            bend: 0.0,
            bonded,
            shear: [0.0; MAX_ELEMENTS],
            point_when_broken: false,
        }
    }

    /// A fully bonded joint with λ = 1.
    pub fn bonded(params: JointParams, r1: f64, r2: f64, elements: u8) -> FlatJoint {
        FlatJoint::new(params, r1, r2, elements, 1.0, Installation::Bonded)
    }

    /// Element length ℓ [m].
    pub fn element_length(&self) -> f64 {
        2.0 * self.half_length / self.elements as f64
    }

    /// Centroid offset s_e of element `e` along t̂ [m].
    pub fn element_offset(&self, e: usize) -> f64 {
        self.offset(e, self.element_length())
    }

    /// s_e for a known element length `ell` [m], so the hot loop divides once per joint.
    #[inline]
    fn offset(&self, e: usize, ell: f64) -> f64 {
        -self.half_length + (e as f64 + 0.5) * ell
    }

    /// Whether element `e` is bonded.
    pub fn is_bonded(&self, e: usize) -> bool {
        self.bonded & (1 << e) != 0
    }

    /// Bending inertia of the interface I = (2/3)R³t [m⁴/m].
    pub fn bending_inertia(&self) -> f64 {
        2.0 / 3.0 * self.half_length.powi(3) * THICKNESS
    }

    /// ∫g ds and ∫g s ds over [s1, s2] for g(s) = g_s − θ_b s.
    #[inline]
    fn integrals(&self, s1: f64, s2: f64) -> (f64, f64) {
        let (g, th) = (self.gap, self.bend);
        let j0 = g * (s2 - s1) - th * (s2 * s2 - s1 * s1) * 0.5;
        let j1 = g * (s2 * s2 - s1 * s1) * 0.5 - th * (s2 * s2 * s2 - s1 * s1 * s1) / 3.0;
        (j0, j1)
    }

    /// The part of [a, b] that carries normal load: all of it when bonded, else where g(s) < 0.
    #[inline]
    fn loaded_interval(&self, a: f64, b: f64, bonded: bool) -> Option<(f64, f64)> {
        let (lo, hi) = if bonded {
            (a, b)
        } else if self.bend == 0.0 {
            if self.gap < 0.0 { (a, b) } else { return None }
        } else {
            let s_star = self.gap / self.bend;
            if self.bend > 0.0 {
                (a.max(s_star), b)
            } else {
                (a, b.min(s_star))
            }
        };
        (hi > lo).then_some((lo, hi))
    }

    /// Normal force and moment of an element over [a, b] (compression only when unbonded).
    #[inline]
    fn element_load(&self, a: f64, b: f64, bonded: bool) -> (f64, f64) {
        let kt = self.params.kn * THICKNESS;
        match self.loaded_interval(a, b, bonded) {
            Some((lo, hi)) => {
                let (j0, j1) = self.integrals(lo, hi);
                (kt * if bonded { j0 } else { j0.min(0.0) }, kt * j1)
            }
            None => (0.0, 0.0),
        }
    }
}

/// What one evaluation loads the interface with: gap g_s [m] and bend θ_b [rad] at the centre,
/// shear increment [m], element length [m] and element area [m²].
struct Loads {
    g: f64,
    th: f64,
    ds: f64,
    ell: f64,
    area: f64,
}

impl FlatJoint {
    /// The shear force sum when every element is bonded and holds under `l`, each element's new
    /// shear force stored; `None` (nothing stored) when an element is unbonded or would break.
    #[inline(always)]
    fn intact_shear(&mut self, l: &Loads, n: usize) -> Option<f64> {
        let p = self.params;
        if self.bonded != ((1u16 << n) - 1) as u8 {
            return None;
        }
        let ks_area = p.ks * l.area;
        let mut trials = [0.0; MAX_ELEMENTS];
        let mut fs_sum = 0.0;
        for (e, trial) in trials.iter_mut().enumerate().take(n) {
            let sigma = p.kn * (l.g - l.th * self.offset(e, l.ell));
            *trial = self.shear[e] - ks_area * l.ds;
            if sigma >= p.tensile
                || trial.abs() >= (p.cohesion - sigma * p.tan_friction_angle) * l.area
            {
                return None;
            }
            fs_sum += *trial;
        }
        // Elements beyond n stay at their initial 0.0, as `trials` holds them.
        self.shear = trials;
        Some(fs_sum)
    }

    /// Element by element under `l`: each bonded element checked for breakage, each element's
    /// normal force and moment integrated over its loaded part, shear forces updated. Returns
    /// (F_n, F_s, M, elements broken now, those of them in shear).
    #[inline(always)]
    fn element_sums(&mut self, l: &Loads, n: usize) -> (f64, f64, f64, u8, u8) {
        let p = self.params;
        let ks_area = p.ks * l.area;
        let (mut fn_sum, mut fs_sum, mut m_sum) = (0.0, 0.0, 0.0);
        let (mut broken, mut in_shear) = (0u8, 0u8);
        for e in 0..n {
            let a = -self.half_length + e as f64 * l.ell;
            let b = a + l.ell;
            let bit = 1u8 << e;
            let trial = self.shear[e] - ks_area * l.ds;
            let mut bonded = self.bonded & bit != 0;
            if bonded {
                let sigma = p.kn * (l.g - l.th * self.offset(e, l.ell));
                if sigma >= p.tensile {
                    bonded = false;
                    broken |= bit;
                } else if trial.abs() >= (p.cohesion - sigma * p.tan_friction_angle) * l.area {
                    bonded = false;
                    broken |= bit;
                    in_shear |= bit;
                }
                self.bonded &= !(broken & bit);
            }
            let (fne, me) = self.element_load(a, b, bonded);
            let fs = if bonded {
                trial
            } else if broken & bit != 0 && in_shear & bit == 0 {
                // A tension break leaves no shear force.
                0.0
            } else {
                coulomb(trial, p.friction * (-fne).max(0.0))
            };
            self.shear[e] = fs;
            fn_sum += fne;
            fs_sum += fs;
            m_sum += me;
        }
        (fn_sum, fs_sum, m_sum, broken, in_shear)
    }
}

impl ContactLaw for FlatJoint {
    #[inline(always)]
    fn respond(&mut self, k: &Kinematics) -> Response {
        self.gap += k.normal_increment();
        self.bend += k.bend_increment;
        // The point-contact ablation evaluates the interface as if unbent (the gap uniform at
        // g_s), keeping the accumulated bend for when nothing else reads it.
        let point = self.point_when_broken && self.bonded == 0;
        let bend = self.bend;
        if point {
            self.bend = 0.0;
        }
        let ds = k.shear_increment();
        let n = self.elements as usize;
        let ell = self.element_length();
        let area = ell * THICKNESS;
        let (g, th) = (self.gap, self.bend);
        let loads = Loads {
            g,
            th,
            ds,
            ell,
            area,
        };
        let (fn_sum, fs_sum, m_sum, broken, in_shear) = match self.intact_shear(&loads, n) {
            // An intact joint whose elements all hold: the element sums have the closed forms
            // F_n = k_n A g_s and M = −k_n I θ_b (A = 2Rt), so no interval integral is needed.
            Some(fs_sum) => (
                self.params.kn * THICKNESS * 2.0 * self.half_length * g,
                fs_sum,
                -self.params.kn * self.bending_inertia() * th,
                0,
                0,
            ),
            None => self.element_sums(&loads, n),
        };
        let m_sum = if point {
            self.bend = bend;
            0.0
        } else {
            m_sum
        };
        Response {
            force: [
                -fn_sum * k.normal[0] + fs_sum * k.tangent[0],
                -fn_sum * k.normal[1] + fs_sum * k.tangent[1],
            ],
            moment: m_sum,
            normal_force: fn_sum,
            shear_force: fs_sum,
            broken,
            broken_in_shear: in_shear,
        }
    }

    fn stiffness(&self) -> Stiffness {
        let area = 2.0 * self.half_length * THICKNESS;
        Stiffness {
            normal: self.params.kn * area,
            shear: self.params.ks * area,
            rotational: self.params.kn * self.bending_inertia(),
        }
    }

    fn strain_energy(&self) -> f64 {
        // Normal: ½ k_n t ∫ g² over the loaded parts; shear: Σ F_s,e² / (2 k_s A_e).
        let ell = self.element_length();
        let kt = self.params.kn * THICKNESS;
        let g2 = |s1: f64, s2: f64| {
            let (g, th) = (self.gap, self.bend);
            let f = |s: f64| g * g * s - g * th * s * s + th * th * s * s * s / 3.0;
            f(s2) - f(s1)
        };
        let mut e = 0.0;
        for el in 0..self.elements as usize {
            let a = -self.half_length + el as f64 * ell;
            let b = a + ell;
            if let Some((lo, hi)) = self.loaded_interval(a, b, self.is_bonded(el)) {
                e += 0.5 * kt * g2(lo, hi);
            }
            let ks_a = self.params.ks * ell * THICKNESS;
            if ks_a > 0.0 {
                e += 0.5 * self.shear[el] * self.shear[el] / ks_a;
            }
        }
        e
    }

    fn bonded_elements(&self) -> u32 {
        self.bonded.count_ones()
    }

    /// Each named element: its own centre and length along the interface.
    fn breaks(&self, broken: u8, in_shear: u8) -> Vec<ElementBreak> {
        (0..self.elements)
            .filter(|e| broken & (1 << e) != 0)
            .map(|e| ElementBreak {
                element: e,
                mode: if in_shear & (1 << e) != 0 {
                    Mode::Shear
                } else {
                    Mode::Tension
                },
                offset: self.element_offset(e as usize),
                length: self.element_length(),
                joint_normal: [0.0, 0.0],
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The intact joint's closed forms (F_n = k_n A g_s, M = −k_n I θ_b) against the element sums
    /// of the interval integrals the general path uses, over gaps and bends that load the interface
    /// from pure tension to pure bending; they agree to rounding (a few ulps of the largest term).
    #[test]
    fn an_intact_joint_gives_the_element_sums_of_its_interval_integrals() {
        let params = JointParams {
            kn: 1.5e14,
            ks: 1e14,
            tensile: f64::INFINITY,
            cohesion: f64::INFINITY,
            tan_friction_angle: 0.5,
            friction: 0.5,
        };
        for n in 1..=MAX_ELEMENTS as u8 {
            for (g, th) in [(1e-8, 0.0), (-3e-9, 2e-5), (0.0, -4e-5), (2e-9, 7e-6)] {
                let mut fj = FlatJoint::bonded(params, 2e-4, 3e-4, n);
                let k = Kinematics {
                    normal: [0.6, 0.8],
                    tangent: [-0.8, 0.6],
                    increment: [0.6 * g, 0.8 * g],
                    bend_increment: th,
                    ..Kinematics::default()
                };
                let r = fj.respond(&k);
                assert_eq!(fj.bonded_elements(), n as u32);
                let ell = fj.element_length();
                let (mut f, mut m) = (0.0, 0.0);
                for e in 0..n as usize {
                    let a = -fj.half_length + e as f64 * ell;
                    let (fe, me) = fj.element_load(a, a + ell, true);
                    f += fe;
                    m += me;
                }
                let scale_f = params.kn * THICKNESS * 2.0 * fj.half_length * g.abs().max(1e-12);
                let scale_m = params.kn * fj.bending_inertia() * th.abs().max(1e-12);
                assert!(
                    (r.normal_force - f).abs() <= 1e-12 * scale_f,
                    "n {n}: F {} vs {f}",
                    r.normal_force
                );
                assert!(
                    (r.moment - m).abs() <= 1e-12 * (scale_m + scale_f * fj.half_length),
                    "n {n}: M {} vs {m}",
                    r.moment
                );
            }
        }
    }
}
