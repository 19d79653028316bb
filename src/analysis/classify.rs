//! Crack classification: intra-granular (flat joint) or inter-granular (smooth joint) × tension or
//! shear, counted per bond element (one crack per broken flat-joint element or smooth joint).

use crate::contact::{LawKind, Mode};
use crate::record::BreakEvent;
use serde::{Deserialize, Serialize};

/// Crack counts by class.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct CrackCounts {
    /// Intra-granular tension.
    pub intra_tension: usize,
    /// Intra-granular shear.
    pub intra_shear: usize,
    /// Inter-granular tension.
    pub inter_tension: usize,
    /// Inter-granular shear.
    pub inter_shear: usize,
}

impl CrackCounts {
    /// Count the given cracks.
    pub fn of(cracks: &[BreakEvent]) -> CrackCounts {
        let mut c = CrackCounts::default();
        for e in cracks {
            match (e.law, e.mode) {
                (LawKind::FlatJoint, Mode::Tension) => c.intra_tension += 1,
                (LawKind::FlatJoint, Mode::Shear) => c.intra_shear += 1,
                (LawKind::SmoothJoint, Mode::Tension) => c.inter_tension += 1,
                (LawKind::SmoothJoint, Mode::Shear) => c.inter_shear += 1,
                (LawKind::Linear, _) => {}
            }
        }
        c
    }
    /// All cracks.
    pub fn total(&self) -> usize {
        self.intra_tension + self.intra_shear + self.inter_tension + self.inter_shear
    }
    /// Tension cracks.
    pub fn tension(&self) -> usize {
        self.intra_tension + self.inter_tension
    }
    /// Shear cracks.
    pub fn shear(&self) -> usize {
        self.intra_shear + self.inter_shear
    }
    /// Intra-granular cracks.
    pub fn intra(&self) -> usize {
        self.intra_tension + self.intra_shear
    }
    /// Intra-granular share of all cracks [-].
    pub fn intra_share(&self) -> f64 {
        ratio(self.intra(), self.total())
    }
    /// Intra-granular share of the shear cracks [-].
    pub fn intra_share_of_shear(&self) -> f64 {
        ratio(self.intra_shear, self.shear())
    }
    /// Intra-granular share of the tension cracks [-].
    pub fn intra_share_of_tension(&self) -> f64 {
        ratio(self.intra_tension, self.tension())
    }
}

fn ratio(a: usize, b: usize) -> f64 {
    if b == 0 {
        f64::NAN
    } else {
        a as f64 / b as f64
    }
}

/// Crack density on a regular grid over the specimen: counts per cell, row-major from the bottom.
pub fn density(cracks: &[BreakEvent], width: f64, height: f64, nx: usize, ny: usize) -> Vec<u32> {
    let mut g = vec![0u32; nx * ny];
    for c in cracks {
        let fx = (c.position[0] / width + 0.5).clamp(0.0, 1.0 - 1e-12);
        let fy = (c.position[1] / height + 0.5).clamp(0.0, 1.0 - 1e-12);
        g[(fy * ny as f64) as usize * nx + (fx * nx as f64) as usize] += 1;
    }
    g
}
