//! Which contact gets which law, and with which parameters (physics.md §5, §8).
//!
//! | contact | law | parameters |
//! |---|---|---|
//! | ball–ball, same grain, at bonding | flat joint: bonded, gapped or slit by the bond's draw | the mineral's row |
//! | ball–ball, different grains, at bonding | smooth joint, bonded | α × mean of the two minerals |
//! | ball–ball created later | linear | E* = mean of the two minerals, default κ*, μ |
//! | ball–platen | linear | μ = 0, E* = area-weighted mean mineral modulus |
//!
//! Model options of the granite-ratio family (physics.md, Decisions; all off by default):
//! `particles.far_pairs` installs the pairs whose gap at installation exceeds the bonding gap
//! unbonded — slit (touching) or gapped (their real gap) — whatever their draw;
//! `grain_boundary.kinematics = "flat"` makes boundary contacts flat joints of the boundary's
//! values (bonded, the fewer elements of the two minerals, λ = 1), and `grain_boundary.kratio`
//! gives them their own κ; `default_contact.model = "flat_joint"` makes contacts created later
//! unbonded flat joints ([`NewContacts`]).
//!
//! The micro-parameters are Table 3 times the calibration [`Multipliers`], which keep the per-mineral
//! ratios and the grain-boundary attenuation factors.
//!
//! Installation type: each bond carries a uniform draw u ∈ [0, 1) from its specimen's random
//! stream; a flat joint is gapped when u < φ_G, slit when u ≥ 1 − φ_S, bonded otherwise. With the
//! draws fixed, raising φ_S turns bonded joints into slit ones and nothing else, so the calibration
//! sees a smooth response (common random numbers).

use super::JointParams;
use super::flat_joint::Installation;
use super::smooth_joint::SmoothJointParams;
use super::{FlatJoint, Law, Linear, SmoothJoint};
use crate::config::{
    BoundaryKinematics, DefaultContact, FarPairs, GrainBoundary, Microstructure, Mineral,
    NewContactModel, Study, boundary_pairs,
};
use crate::geometry::Point;

/// What the micro-parameters are made of: Table 3 (per mineral), the grain-boundary attenuation
/// rule and the linear model of contacts created during a test — the study sections a
/// [`MaterialTable`] reads.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Materials {
    /// Minerals, index = mineral id.
    pub minerals: Vec<Mineral>,
    /// Grain-boundary (smooth-joint) attenuation rule.
    pub grain_boundary: GrainBoundary,
    /// Linear model for contacts created during a test.
    pub default_contact: DefaultContact,
    /// Which installed pairs are bonded, by their gap (left out of serialisations while off, so
    /// that the stages' keys stay those of a study without it).
    #[serde(default, skip_serializing_if = "Microstructure::is_off")]
    pub microstructure: Microstructure,
}

impl Materials {
    /// The study's materials.
    pub fn of(study: &Study) -> Materials {
        Materials {
            minerals: study.minerals.clone(),
            grain_boundary: study.grain_boundary,
            default_contact: study.default_contact,
            microstructure: study.particles.microstructure,
        }
    }
}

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
    /// Added to every mineral's slit fraction φ_S (clamped to [0, 1 − φ_G]) [-].
    pub slit: f64,
    /// Multiplies the grain-boundary attenuation factors of strength, α_ten and α_coh [-].
    pub boundary_strength: f64,
}

impl Default for Multipliers {
    fn default() -> Self {
        Multipliers {
            modulus: 1.0,
            kratio: 1.0,
            tensile: 1.0,
            cohesion: 1.0,
            slit: 0.0,
            boundary_strength: 1.0,
        }
    }
}

/// How a mineral's flat joints are installed (physics.md §2.3).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct InstallationRule {
    /// Slit fraction φ_S [-].
    pub slit_fraction: f64,
    /// Gapped fraction φ_G [-].
    pub gapped_fraction: f64,
    /// Initial gap of gapped joints over min(R1, R2) [-].
    pub initial_gap_ratio: f64,
    /// Radius multiplier λ [-].
    pub radius_multiplier: f64,
}

impl InstallationRule {
    /// The type for a bond's draw u ∈ [0, 1) between balls of radii r1, r2 [m].
    pub fn installation(&self, draw: f64, r1: f64, r2: f64) -> Installation {
        if draw < self.gapped_fraction {
            Installation::Gapped(self.initial_gap_ratio * r1.min(r2))
        } else if draw >= 1.0 - self.slit_fraction {
            Installation::Slit
        } else {
            Installation::Bonded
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

impl GroupValues {
    /// The per-unit-area values of a contact between balls of radii `r1`, `r2` [m]:
    /// k_n = E*/(R1 + R2), k_s = k_n/κ*.
    pub fn joint_params(&self, r1: f64, r2: f64) -> JointParams {
        let kn = self.emod / (r1 + r2);
        JointParams {
            kn,
            ks: kn / self.kratio,
            tensile: self.tensile,
            cohesion: self.cohesion,
            tan_friction_angle: self.friction_angle.tan(),
            friction: self.friction,
        }
    }
}

/// Every contact group's values: n minerals and n(n+1)/2 mineral pairs (14 groups for n = 4).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MaterialTable {
    /// Intra-granular (flat-joint) groups, by mineral.
    pub minerals: Vec<GroupValues>,
    /// Flat-joint elements per mineral.
    pub elements: Vec<u8>,
    /// Flat-joint installation per mineral.
    pub installation: Vec<InstallationRule>,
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
    /// Ablation only (never set by a study): flat joints with every element broken act as point
    /// contacts, without the moment of their interface.
    #[serde(default)]
    pub point_contacts_when_broken: bool,
    /// Which installed pairs are bonded, by their gap. The three model options below are left
    /// out of serialisations at their defaults, so a table of today's model keeps its bytes.
    #[serde(default, skip_serializing_if = "Microstructure::is_off")]
    pub microstructure: Microstructure,
    /// The law of grain-boundary contacts.
    #[serde(default, skip_serializing_if = "BoundaryKinematics::is_smooth")]
    pub boundary_kinematics: BoundaryKinematics,
    /// The law of contacts created during a test.
    #[serde(default, skip_serializing_if = "NewContactModel::is_linear")]
    pub new_contacts: NewContactModel,
}

/// Index of the unordered mineral pair (a, b) among n(n+1)/2: rows before a hold
/// n + (n − 1) + … + (n − a + 1) = a·n − a(a − 1)/2 entries.
pub fn pair_index(a: usize, b: usize, n: usize) -> usize {
    let (a, b) = if a <= b { (a, b) } else { (b, a) };
    a * n - a * a.saturating_sub(1) / 2 + (b - a)
}

impl MaterialTable {
    /// Table 3 times the multipliers.
    pub fn new(study: &Materials, mult: &Multipliers) -> MaterialTable {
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
        let boundaries = boundary_pairs(study.minerals.len())
            .into_iter()
            .map(|(a, b)| {
                let (p, q) = (&minerals[a], &minerals[b]);
                let mean = |f: fn(&GroupValues) -> f64| 0.5 * (f(p) + f(q));
                GroupValues {
                    emod: g.alpha_emod * mean(|v| v.emod),
                    kratio: g.kratio.unwrap_or(g.alpha_kratio * mean(|v| v.kratio)),
                    tensile: mult.boundary_strength * g.alpha_tensile * mean(|v| v.tensile),
                    cohesion: mult.boundary_strength * g.alpha_cohesion * mean(|v| v.cohesion),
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
            installation: study
                .minerals
                .iter()
                .map(|m| InstallationRule {
                    slit_fraction: (m.fj_slit_fraction + mult.slit)
                        .clamp(0.0, 1.0 - m.fj_gapped_fraction),
                    gapped_fraction: m.fj_gapped_fraction,
                    initial_gap_ratio: m.fj_initial_gap_ratio,
                    radius_multiplier: m.fj_radius_multiplier,
                })
                .collect(),
            minerals,
            boundaries,
            dilation_angle: g.sj_dilation_angle,
            default_kratio: study.default_contact.kratio,
            default_friction: study.default_contact.friction,
            platen_emod,
            point_contacts_when_broken: false,
            microstructure: study.microstructure,
            boundary_kinematics: g.kinematics,
            new_contacts: study.default_contact.model,
        }
    }

    /// How a pair installed with surface gap `gap` [m] starts: `None` when it is near (within the
    /// bonding gap, or no distance rule), else its far installation.
    fn far_installation(&self, r1: f64, r2: f64, gap: f64) -> Option<Installation> {
        if !self.microstructure.is_far(gap, r1, r2) {
            return None;
        }
        Some(match self.microstructure.far_pairs {
            FarPairs::Gapped => Installation::Gapped(gap),
            FarPairs::Slit | FarPairs::Bonded => Installation::Slit,
        })
    }

    /// The law of a bond installed between balls of radii r1, r2 [m] with surface gap `gap` [m]:
    /// inside a grain of `mineral` (`boundary` = None) a flat joint of the mineral's row, installed
    /// by the bond's draw u ∈ [0, 1) when near; across a boundary between minerals a and b with
    /// joint normal n̂_j a bonded smooth joint, or a flat joint of the boundary's values when the
    /// boundaries are `flat`. A far pair (beyond the bonding gap) is installed unbonded.
    pub fn bond(
        &self,
        mineral: usize,
        boundary: Option<(usize, [f64; 2])>,
        r1: f64,
        r2: f64,
        gap: f64,
        draw: f64,
    ) -> Law {
        let far = self.far_installation(r1, r2, gap);
        match boundary {
            None => {
                let rule = &self.installation[mineral];
                Law::FlatJoint(self.flat_joint_of(
                    &self.minerals[mineral],
                    self.elements[mineral],
                    rule.radius_multiplier,
                    r1,
                    r2,
                    far.unwrap_or_else(|| rule.installation(draw, r1, r2)),
                ))
            }
            Some((other, normal)) => {
                let v = &self.boundaries[pair_index(mineral, other, self.minerals.len())];
                match self.boundary_kinematics {
                    BoundaryKinematics::Smooth => {
                        let mut joint = self.smooth_joint(mineral, other, r1, r2, normal);
                        if let Some(install) = far {
                            joint.unbond(match install {
                                Installation::Gapped(g) => g,
                                _ => 0.0,
                            });
                        }
                        Law::SmoothJoint(joint)
                    }
                    BoundaryKinematics::Flat => Law::FlatJoint(self.flat_joint_of(
                        v,
                        self.elements[mineral].min(self.elements[other]),
                        1.0,
                        r1,
                        r2,
                        far.unwrap_or(Installation::Bonded),
                    )),
                }
            }
        }
    }

    fn flat_joint_of(
        &self,
        v: &GroupValues,
        elements: u8,
        radius_multiplier: f64,
        r1: f64,
        r2: f64,
        installation: Installation,
    ) -> FlatJoint {
        let params = v.joint_params(r1, r2);
        let mut joint = FlatJoint::new(params, r1, r2, elements, radius_multiplier, installation);
        joint.point_when_broken = self.point_contacts_when_broken;
        joint
    }

    /// A bonded smooth joint between minerals `a` and `b` with joint normal `normal`.
    pub fn smooth_joint(&self, a: usize, b: usize, r1: f64, r2: f64, normal: Point) -> SmoothJoint {
        let v = &self.boundaries[pair_index(a, b, self.minerals.len())];
        let params = SmoothJointParams {
            joint: v.joint_params(r1, r2),
            tan_dilation: self.dilation_angle.tan(),
        };
        SmoothJoint::bonded(params, r1, r2, normal)
    }

    /// A frictionless ball–platen contact.
    pub fn platen_contact(&self, r: f64) -> Linear {
        Linear::ball_wall(r, self.platen_emod, self.default_kratio, 0.0)
    }
}

/// How contacts created by detection are made.
#[derive(Debug, Clone, PartialEq)]
pub struct NewContacts {
    /// Effective modulus per mineral; a new ball–ball contact uses the mean of its two balls' [Pa].
    pub emod: Vec<f64>,
    /// Normal-to-shear stiffness ratio [-].
    pub kratio: f64,
    /// Friction coefficient [-].
    pub friction: f64,
    /// Ball–wall effective modulus [Pa].
    pub wall_emod: f64,
    /// Ball–wall friction [-].
    pub wall_friction: f64,
    /// Law of new ball–ball contacts.
    pub model: NewContactModel,
    /// Flat-joint elements per mineral; a new flat joint takes the fewer of its two balls' [-].
    pub elements: Vec<u8>,
}

impl NewContacts {
    /// From a material table: default contacts and frictionless platens (physics.md §5).
    pub fn from_table(t: &MaterialTable) -> NewContacts {
        NewContacts {
            emod: t.minerals.iter().map(|m| m.emod).collect(),
            kratio: t.default_kratio,
            friction: t.default_friction,
            wall_emod: t.platen_emod,
            wall_friction: 0.0,
            model: t.new_contacts,
            elements: t.elements.clone(),
        }
    }

    /// Linear contacts of modulus `emod` [Pa] for one mineral, with frictionless walls of the same
    /// modulus (packing and engine tests).
    pub fn linear(emod: f64, kratio: f64, friction: f64) -> NewContacts {
        NewContacts {
            emod: vec![emod],
            kratio,
            friction,
            wall_emod: emod,
            wall_friction: 0.0,
            model: NewContactModel::Linear,
            elements: vec![super::flat_joint::MAX_ELEMENTS as u8],
        }
    }

    /// A contact that detection has just found between balls of minerals `minerals`, radii
    /// `radii` [m] and surface gap `gap` [m]: linear, or an unbonded flat joint whose notional
    /// surfaces start at that gap (so it pushes only once they touch, as the linear law does).
    pub fn ball_ball(&self, minerals: [usize; 2], radii: [f64; 2], gap: f64) -> Law {
        let [mi, mj] = minerals;
        let e = 0.5 * (self.emod[mi] + self.emod[mj]);
        let [r1, r2] = radii;
        match self.model {
            NewContactModel::Linear => {
                Law::Linear(Linear::ball_ball(r1, r2, e, self.kratio, self.friction))
            }
            NewContactModel::FlatJoint => {
                let kn = e / (r1 + r2);
                let params = JointParams {
                    kn,
                    ks: kn / self.kratio,
                    tensile: 0.0,
                    cohesion: 0.0,
                    tan_friction_angle: 0.0,
                    friction: self.friction,
                };
                Law::FlatJoint(FlatJoint::new(
                    params,
                    r1,
                    r2,
                    self.elements[mi].min(self.elements[mj]),
                    1.0,
                    Installation::Gapped(gap),
                ))
            }
        }
    }

    /// A ball–wall contact for a ball of radius `radius` [m].
    pub fn ball_wall(&self, radius: f64) -> Linear {
        Linear::ball_wall(radius, self.wall_emod, self.kratio, self.wall_friction)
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
        let t = MaterialTable::new(&Materials::of(&s), &Multipliers::default());
        // AF–Q: 0.65 × (53 + 73)/2 = 40.95 GPa, c = 0.35 × (235 + 475)/2 = 124.25 MPa (physics.md §8).
        let v = t.boundaries[pair_index(0, 2, 4)];
        assert!((v.emod - 40.95e9).abs() < 1e-3);
        assert!((v.cohesion - 124.25e6).abs() < 1e-6);
        assert!((v.kratio - 3.75).abs() < 1e-12);
    }

    use crate::contact::{Body, ContactLaw, single};

    /// The quick study's Table 3 with the far-pair rule `far` beyond a bonding gap of 0.
    fn table_with(
        far: FarPairs,
        boundary: BoundaryKinematics,
        kratio: Option<f64>,
    ) -> MaterialTable {
        let mut s = Study::quick();
        s.particles.microstructure = Microstructure {
            bonding_gap_ratio: 0.0,
            far_pairs: far,
        };
        s.grain_boundary.kinematics = boundary;
        s.grain_boundary.kratio = kratio;
        MaterialTable::new(&Materials::of(&s), &Multipliers::default())
    }

    /// Two 1 mm balls on the x axis, surfaces `gap` apart [m].
    fn pair(gap: f64) -> (Body, Body) {
        let r = 1e-3;
        let b = |x: f64| Body {
            position: [x, 0.0],
            radius: r,
            ..Body::default()
        };
        (b(0.0), b(2.0 * r + gap))
    }

    /// Moves piece 2 by (dx, dy) in one step of the law and returns the response.
    fn shift(
        law: &mut Law,
        pieces: &mut (Body, Body),
        dx: f64,
        dy: f64,
    ) -> crate::contact::Response {
        let dt = 1e-6;
        pieces.1.velocity = [dx / dt, dy / dt];
        let (r, _, _) = single(law, &pieces.0, &pieces.1, dt);
        pieces.1.position = [pieces.1.position[0] + dx, pieces.1.position[1] + dy];
        r
    }

    #[test]
    fn a_far_slit_pair_carries_compression_and_friction_but_never_tension() {
        let t = table_with(FarPairs::Slit, BoundaryKinematics::Smooth, None);
        let (r, gap) = (1e-3, 2e-5);
        let mut law = t.bond(0, None, r, r, gap, 0.5);
        assert_eq!(law.bonded_elements(), 0, "{law:?}");
        let mut p = pair(gap);
        // Pulled apart: no force at all, no break.
        for _ in 0..5 {
            let resp = shift(&mut law, &mut p, 1e-7, 0.0);
            assert_eq!((resp.normal_force, resp.broken), (0.0, 0), "{resp:?}");
        }
        // Pushed back by 5e-7 and on by 1e-7: touching at installation, so compressed by 1e-7
        // at once, K_n = k_n A = E*/(r1 + r2) · 2r · t.
        let resp = shift(&mut law, &mut p, -6e-7, 0.0);
        let kn = t.minerals[0].emod / (2.0 * r) * 2.0 * r;
        assert!(
            (resp.normal_force + kn * 1e-7).abs() <= 1e-9 * kn * 1e-7,
            "{resp:?}"
        );
        // Sliding: the shear force is capped at μ|F_n|.
        let mut last = resp;
        for _ in 0..20 {
            last = shift(&mut law, &mut p, 0.0, 1e-7);
        }
        let cap = t.minerals[0].friction * last.normal_force.abs();
        assert!(last.shear_force.abs() <= cap * (1.0 + 1e-12), "{last:?}");
        assert!(last.shear_force.abs() >= 0.99 * cap, "{last:?}");
        // A near pair (overlapping) of the same table is bonded and carries tension.
        let mut near = t.bond(0, None, r, r, -1e-6, 0.5);
        assert_eq!(near.bonded_elements(), 4);
        let mut q = pair(-1e-6);
        assert!(shift(&mut near, &mut q, 1e-8, 0.0).normal_force > 0.0);
    }

    #[test]
    fn a_far_gapped_pair_carries_nothing_until_its_real_gap_closes() {
        let t = table_with(FarPairs::Gapped, BoundaryKinematics::Smooth, None);
        let (r, gap) = (1e-3, 2e-6);
        for boundary in [None, Some((2, [1.0, 0.0]))] {
            let mut law = t.bond(0, boundary, r, r, gap, 0.5);
            assert_eq!(law.bonded_elements(), 0, "{law:?}");
            let mut p = pair(gap);
            for _ in 0..19 {
                let resp = shift(&mut law, &mut p, -1e-7, 0.0);
                assert_eq!(
                    (resp.normal_force, resp.shear_force),
                    (0.0, 0.0),
                    "{resp:?}"
                );
            }
            // 2e-6 closed after 20 steps of 1e-7; one more step compresses it by 1e-7.
            shift(&mut law, &mut p, -1e-7, 0.0);
            let resp = shift(&mut law, &mut p, -1e-7, 0.0);
            assert!(resp.normal_force < 0.0, "{boundary:?}: {resp:?}");
        }
    }

    #[test]
    fn boundary_contacts_take_the_boundary_values_in_the_chosen_law() {
        let (r1, r2) = (1e-3, 1.5e-3);
        let n = [0.0, 1.0];
        let flat = table_with(FarPairs::Bonded, BoundaryKinematics::Flat, None);
        let v = flat.boundaries[pair_index(0, 2, 4)];
        let Law::FlatJoint(j) = flat.bond(0, Some((2, n)), r1, r2, 0.0, 0.5) else {
            panic!("a flat boundary is a flat joint")
        };
        assert_eq!(j.params.kn, v.emod / (r1 + r2));
        assert_eq!(j.params.ks, j.params.kn / v.kratio);
        assert_eq!(
            (j.params.tensile, j.params.cohesion),
            (v.tensile, v.cohesion)
        );
        assert_eq!(j.params.friction, v.friction);
        assert_eq!(j.bonded_elements(), 4);
        // Smooth with its own κ: k_s = k_n / κ whatever α_k and the minerals' κ*.
        let own = table_with(FarPairs::Bonded, BoundaryKinematics::Smooth, Some(1.0));
        let Law::SmoothJoint(sj) = own.bond(0, Some((2, n)), r1, r2, 0.0, 0.5) else {
            panic!("a smooth boundary is a smooth joint")
        };
        assert_eq!(sj.params.joint.ks, sj.params.joint.kn);
        assert!(sj.bonded);
        let paper = table_with(FarPairs::Bonded, BoundaryKinematics::Smooth, None);
        let Law::SmoothJoint(sj) = paper.bond(0, Some((2, n)), r1, r2, 0.0, 0.5) else {
            panic!("a smooth boundary is a smooth joint")
        };
        assert!((sj.params.joint.kn / sj.params.joint.ks - 3.75).abs() < 1e-12);
    }

    #[test]
    fn raising_the_slit_fraction_turns_only_bonded_joints_into_slit_ones() {
        let rule = |slit| InstallationRule {
            slit_fraction: slit,
            gapped_fraction: 0.2,
            initial_gap_ratio: 0.1,
            radius_multiplier: 1.0,
        };
        let (lo, hi) = (rule(0.1), rule(0.3));
        let mut counts = [0usize; 3];
        for k in 0..1000 {
            let u = (k as f64 + 0.5) / 1000.0;
            let (a, b) = (lo.installation(u, 1.0, 2.0), hi.installation(u, 1.0, 2.0));
            match (a, b) {
                (Installation::Gapped(g), Installation::Gapped(h)) => {
                    assert_eq!((g, h), (0.1, 0.1));
                    counts[0] += 1;
                }
                (Installation::Slit, Installation::Slit) => counts[1] += 1,
                (Installation::Bonded, Installation::Bonded | Installation::Slit) => counts[2] += 1,
                other => panic!("draw {u}: {other:?}"),
            }
        }
        // 20 % gapped, 10 % slit in both, 70 % bonded at the lower slit fraction.
        assert_eq!(counts, [200, 100, 700]);
    }

    /// With `default_contact.model = "flat_joint"` a contact found during a test is an unbonded
    /// flat joint of the new-contact stiffness and friction whose surfaces start at the pair's
    /// present gap: nothing while apart, compression once they touch, never tension.
    #[test]
    fn a_new_flat_joint_contact_starts_unbonded_at_the_pairs_present_gap() {
        let (r, gap) = (1e-3, 3e-7);
        let new = NewContacts {
            model: NewContactModel::FlatJoint,
            ..NewContacts::linear(60e9, 1.5, 0.5)
        };
        let mut law = new.ball_ball([0, 0], [r, r], gap);
        let Law::FlatJoint(fj) = &law else {
            panic!("{law:?}")
        };
        assert_eq!(fj.bonded_elements(), 0);
        assert!((fj.gap - gap).abs() < 1e-18, "{}", fj.gap);
        assert_eq!(fj.params.kn, 60e9 / (2.0 * r));
        assert_eq!(
            (fj.params.ks, fj.params.friction),
            (fj.params.kn / 1.5, 0.5)
        );
        let dt = 1e-6;
        let b1 = Body {
            radius: r,
            ..Body::default()
        };
        let mut b2 = Body {
            position: [2.0 * r + gap, 0.0],
            velocity: [-1e-7 / dt, 0.0],
            radius: r,
            ..Body::default()
        };
        for k in 0..3 {
            let (resp, _, _) = single(&mut law, &b1, &b2, dt);
            // The third step closes the gap to within rounding.
            assert!(
                resp.normal_force.abs() <= if k < 2 { 0.0 } else { 1e-3 },
                "{resp:?}"
            );
            b2.position[0] -= 1e-7;
        }
        // 3e-7 closed; one more step of 1e-7 compresses by K_n = k_n · 2r · t over 1e-7.
        let (resp, _, _) = single(&mut law, &b1, &b2, dt);
        let k = 60e9 / (2.0 * r) * 2.0 * r;
        assert!(
            (resp.normal_force + k * 1e-7).abs() < 1e-6 * k * 1e-7,
            "{resp:?}"
        );
        b2.velocity = [1e-6 / dt, 0.0];
        let (resp, _, _) = single(&mut law, &b1, &b2, dt);
        assert_eq!((resp.normal_force, resp.broken), (0.0, 0));
        // The linear default is unchanged.
        assert!(matches!(
            NewContacts::linear(60e9, 1.5, 0.5).ball_ball([0, 0], [r, r], gap),
            Law::Linear(_)
        ));
    }
}
