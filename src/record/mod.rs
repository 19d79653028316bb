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
}

impl BreakEvent {
    /// Crack orientation: the segment direction folded into [0°, 180°) from the x axis [deg].
    pub fn orientation_deg(&self) -> f64 {
        self.direction[1]
            .atan2(self.direction[0])
            .to_degrees()
            .rem_euclid(180.0)
    }
}
