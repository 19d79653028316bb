//! What a run records: break events (the crack catalog) and histories.

use crate::contact::{LawKind, Mode};
use crate::geometry::Point;

/// One broken bond element: one crack (physics.md §7; counts are per element).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BreakEvent {
    /// Step at which it broke.
    pub step: u64,
    /// Model time [s].
    pub time: f64,
    /// Piece 1 (lower ball id).
    pub ball1: u32,
    /// Piece 2.
    pub ball2: u32,
    /// Flat joint (intra-granular) or smooth joint (inter-granular).
    pub law: LawKind,
    /// Tension or shear.
    pub mode: Mode,
    /// Element index (0 for smooth joints).
    pub element: u8,
    /// Crack centre [m].
    pub position: Point,
    /// Unit direction of the crack segment, in the contact plane (ẑ×n̂_c) [-].
    pub direction: Point,
    /// Crack length [m].
    pub length: f64,
    /// Smooth joints: the joint normal n̂_j [-] (zero for flat joints).
    pub joint_normal: Point,
    /// Minerals of the two balls.
    pub minerals: [u8; 2],
    /// A flat joint on a grain boundary (boundary kinematics `flat`): inter-granular although
    /// its law is a flat joint. Left out of serialisations while false, so catalogs of the
    /// paper's model keep their bytes.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub flat_boundary: bool,
}

/// A direction folded into [0°, 180°) from the x axis [deg].
fn folded_deg(d: Point) -> f64 {
    d[1].atan2(d[0]).to_degrees().rem_euclid(180.0)
}

impl BreakEvent {
    /// Whether the crack lies on a grain boundary: a smooth joint, or a flat boundary joint.
    pub fn inter_granular(&self) -> bool {
        self.law == LawKind::SmoothJoint || self.flat_boundary
    }

    /// Crack orientation: the contact-plane direction folded into [0°, 180°) from the x axis [deg].
    pub fn orientation_deg(&self) -> f64 {
        folded_deg(self.direction)
    }

    /// Direction of the crack as drawn: a smooth joint's crack lies in its joint plane (ẑ×n̂_j;
    /// PFC's smooth-joint contact plane is the joint's, so the crack follows the grain edge), a
    /// flat-joint element's in the contact plane [-].
    pub fn segment_direction(&self) -> Point {
        match self.law {
            LawKind::SmoothJoint => [-self.joint_normal[1], self.joint_normal[0]],
            LawKind::FlatJoint | LawKind::Linear => self.direction,
        }
    }

    /// Orientation of the drawn segment, folded into [0°, 180°) [deg].
    pub fn segment_orientation_deg(&self) -> f64 {
        folded_deg(self.segment_direction())
    }

    /// The two ends of the drawn crack segment, centred at `position`, `length` long [m].
    pub fn segment(&self) -> (Point, Point) {
        let d = self.segment_direction();
        let h = 0.5 * self.length;
        let p = self.position;
        (
            [p[0] - h * d[0], p[1] - h * d[1]],
            [p[0] + h * d[0], p[1] + h * d[1]],
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_smooth_joint_crack_lies_in_its_joint_plane_and_a_flat_joint_crack_in_the_contact_plane() {
        let n = [30f64.to_radians().cos(), 30f64.to_radians().sin()];
        let mut e = BreakEvent {
            step: 1,
            time: 0.0,
            ball1: 0,
            ball2: 1,
            law: LawKind::SmoothJoint,
            mode: Mode::Tension,
            element: 0,
            position: [1e-3, 2e-3],
            direction: [0.0, 1.0],
            length: 2e-4,
            joint_normal: n,
            minerals: [0, 1],
            flat_boundary: false,
        };
        let (a, b) = e.segment();
        let d = [b[0] - a[0], b[1] - a[1]];
        assert!(
            (d[0] * n[0] + d[1] * n[1]).abs() < 1e-18,
            "segment ⟂ joint normal"
        );
        assert!(((d[0].hypot(d[1])) - 2e-4).abs() < 1e-15);
        assert!((e.segment_orientation_deg() - 120.0).abs() < 1e-9);
        assert!((e.orientation_deg() - 90.0).abs() < 1e-9);
        e.law = LawKind::FlatJoint;
        assert!((e.segment_orientation_deg() - 90.0).abs() < 1e-9);
        assert_eq!(e.segment().0, [1e-3, 2e-3 - 1e-4]);
    }
}
