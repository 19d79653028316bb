//! Which contact gets which law, and with which parameters (physics.md §5, §8).
//!
//! | contact | law | parameters |
//! |---|---|---|
//! | ball–ball, same grain, at bonding | flat joint, fully bonded | the mineral's row |
//! | ball–ball, different grains, at bonding | smooth joint, bonded | α × mean of the two minerals |
//! | ball–ball created later | linear | E* = mean of the two minerals, default κ*, μ |
//! | ball–platen | linear | μ = 0, E* = area-weighted mean mineral modulus |
//!
//! The micro-parameters are Table 3 times the calibration [`Multipliers`], which keep the per-mineral
//! ratios and the grain-boundary attenuation factors.

use super::flat_joint::FlatJointParams;
use super::smooth_joint::SmoothJointParams;
use super::{FlatJoint, Linear, SmoothJoint};
use crate::config::Study;
use crate::geometry::Point;

/// Global multipliers adjusted by calibration (all 1 = Table 3 as printed).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Multipliers {
    /// Multiplies every effective modulus E* [-].
    pub modulus: f64,
    /// Multiplies every normal-to-shear stiffness ratio κ* [-].
    pub kratio: f64,
    /// Multiplies every flat-joint tensile strength (and so the boundaries') [-].
    pub tensile: f64,
    /// Multiplies every cohesion [-].
    pub cohesion: f64,
}

impl Default for Multipliers {
    fn default() -> Self {
        Multipliers {
            modulus: 1.0,
            kratio: 1.0,
            tensile: 1.0,
            cohesion: 1.0,
        }
    }
}

/// Constitutive values of one contact group before the per-contact geometry is applied.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GroupValues {
    /// Effective modulus E* [Pa].
    pub emod: f64,
    /// Normal-to-shear stiffness ratio κ* [-].
    pub kratio: f64,
    /// Tensile strength [Pa].
    pub tensile: f64,
    /// Cohesion [Pa].
    pub cohesion: f64,
    /// Friction angle [rad].
    pub friction_angle: f64,
    /// Friction coefficient [-].
    pub friction: f64,
}

/// Every contact group's values: n minerals and n(n+1)/2 mineral pairs (14 groups for n = 4).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MaterialTable {
    /// Intra-granular (flat-joint) groups, by mineral.
    pub minerals: Vec<GroupValues>,
    /// Flat-joint elements per mineral.
    pub elements: Vec<u8>,
    /// Inter-granular (smooth-joint) groups, by mineral pair (a ≤ b, row-major).
    pub boundaries: Vec<GroupValues>,
    /// Smooth-joint dilation angle ψ [rad].
    pub dilation_angle: f64,
    /// Stiffness ratio of contacts created later [-].
    pub default_kratio: f64,
    /// Friction of contacts created later [-].
    pub default_friction: f64,
    /// Platen effective modulus [Pa].
    pub platen_emod: f64,
}

/// Index of the unordered mineral pair (a, b) among n(n+1)/2: rows before a hold
/// n + (n − 1) + … + (n − a + 1) = a·n − a(a − 1)/2 entries.
pub fn pair_index(a: usize, b: usize, n: usize) -> usize {
    let (a, b) = if a <= b { (a, b) } else { (b, a) };
    a * n - a * a.saturating_sub(1) / 2 + (b - a)
}

impl MaterialTable {
    /// Table 3 times the multipliers.
    pub fn new(study: &Study, mult: &Multipliers) -> MaterialTable {
        let minerals: Vec<GroupValues> = study
            .minerals
            .iter()
            .map(|m| GroupValues {
                emod: m.fj_emod * mult.modulus,
                kratio: m.fj_kratio * mult.kratio,
                tensile: m.fj_tensile * mult.tensile,
                cohesion: m.fj_cohesion * mult.cohesion,
                friction_angle: m.fj_friction_angle,
                friction: m.fj_friction,
            })
            .collect();
        let g = &study.grain_boundary;
        let boundaries = study
            .boundary_pairs()
            .into_iter()
            .map(|(a, b)| {
                let (p, q) = (&minerals[a], &minerals[b]);
                let mean = |f: fn(&GroupValues) -> f64| 0.5 * (f(p) + f(q));
                GroupValues {
                    emod: g.alpha_emod * mean(|v| v.emod),
                    kratio: g.alpha_kratio * mean(|v| v.kratio),
                    tensile: g.alpha_tensile * mean(|v| v.tensile),
                    cohesion: g.alpha_cohesion * mean(|v| v.cohesion),
                    friction_angle: g.alpha_friction_angle * mean(|v| v.friction_angle),
                    friction: g.sj_friction,
                }
            })
            .collect();
        let platen_emod = study
            .minerals
            .iter()
            .zip(&minerals)
            .map(|(m, v)| m.area_fraction * v.emod)
            .sum();
        MaterialTable {
            elements: study.minerals.iter().map(|m| m.fj_elements as u8).collect(),
            minerals,
            boundaries,
            dilation_angle: g.sj_dilation_angle,
            default_kratio: study.default_contact.kratio,
            default_friction: study.default_contact.friction,
            platen_emod,
        }
    }

    /// A bonded flat joint inside a grain of `mineral`.
    pub fn flat_joint(&self, mineral: usize, r1: f64, r2: f64) -> FlatJoint {
        let v = &self.minerals[mineral];
        let kn = v.emod / (r1 + r2);
        let params = FlatJointParams {
            kn,
            ks: kn / v.kratio,
            tensile: v.tensile,
            cohesion: v.cohesion,
            tan_friction_angle: v.friction_angle.tan(),
            friction: v.friction,
        };
        FlatJoint::bonded(params, r1, r2, self.elements[mineral])
    }

    /// A bonded smooth joint between minerals `a` and `b` with joint normal `normal`.
    pub fn smooth_joint(&self, a: usize, b: usize, r1: f64, r2: f64, normal: Point) -> SmoothJoint {
        let v = &self.boundaries[pair_index(a, b, self.minerals.len())];
        let kn = v.emod / (r1 + r2);
        let params = SmoothJointParams {
            kn,
            ks: kn / v.kratio,
            tensile: v.tensile,
            cohesion: v.cohesion,
            tan_friction_angle: v.friction_angle.tan(),
            friction: v.friction,
            tan_dilation: self.dilation_angle.tan(),
        };
        SmoothJoint::bonded(params, r1, r2, normal)
    }

    /// A contact created during a test between balls of minerals a and b.
    pub fn default_contact(&self, a: usize, b: usize, r1: f64, r2: f64) -> Linear {
        let emod = 0.5 * (self.minerals[a].emod + self.minerals[b].emod);
        Linear::ball_ball(r1, r2, emod, self.default_kratio, self.default_friction)
    }

    /// A frictionless ball–platen contact.
    pub fn platen_contact(&self, r: f64) -> Linear {
        Linear::ball_wall(r, self.platen_emod, self.default_kratio, 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pair_index_enumerates_the_upper_triangle_in_order() {
        let n = 4;
        let mut k = 0;
        for a in 0..n {
            for b in a..n {
                assert_eq!(pair_index(a, b, n), k);
                assert_eq!(pair_index(b, a, n), k);
                k += 1;
            }
        }
    }

    #[test]
    fn boundary_values_follow_the_attenuation_rule() {
        let s = Study::quick();
        let t = MaterialTable::new(&s, &Multipliers::default());
        // AF–Q: 0.65 × (53 + 73)/2 = 40.95 GPa, c = 0.35 × (235 + 475)/2 = 124.25 MPa (physics.md §8).
        let v = t.boundaries[pair_index(0, 2, 4)];
        assert!((v.emod - 40.95e9).abs() < 1e-3);
        assert!((v.cohesion - 124.25e6).abs() < 1e-6);
        assert!((v.kratio - 3.75).abs() < 1e-12);
    }
}
