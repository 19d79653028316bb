//! Crack classification: intra-granular (flat joint) or inter-granular (smooth joint) × tension or
//! shear, counted per bond element (one crack per broken flat-joint element or smooth joint).

use super::rose::Rose;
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
        for e in cracks.iter().filter(|e| e.law != LawKind::Linear) {
            match (e.inter_granular(), e.mode) {
                (false, Mode::Tension) => c.intra_tension += 1,
                (false, Mode::Shear) => c.intra_shear += 1,
                (true, Mode::Tension) => c.inter_tension += 1,
                (true, Mode::Shear) => c.inter_shear += 1,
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

/// Density grid columns across the width (rows follow the specimen's aspect).
pub const DENSITY_COLUMNS: usize = 10;

/// Roses of one set of cracks, by the drawn segment (inter-granular cracks along their joint:
/// [`BreakEvent::segment_orientation_deg`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Roses {
    /// All cracks.
    pub all: Rose,
    /// Intra-granular tension.
    pub intra_tension: Rose,
    /// Intra-granular shear.
    pub intra_shear: Rose,
    /// Inter-granular tension.
    pub inter_tension: Rose,
    /// Inter-granular shear.
    pub inter_shear: Rose,
}

/// The classification of one case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Classification {
    /// Counts at the peak.
    pub at_peak: CrackCounts,
    /// Counts at the stop.
    pub at_stop: CrackCounts,
    /// Roses at the stop.
    pub roses: Roses,
    /// Dominant direction of all cracks at the stop [deg].
    pub dominant_deg: Option<f64>,
    /// Density grid at the stop: (columns, rows, counts row-major from the bottom).
    pub density: (usize, usize, Vec<u32>),
}

fn roses(cracks: &[BreakEvent], w: f64) -> Roses {
    let pick = |inter: bool, mode: Mode| {
        Rose::of(
            cracks
                .iter()
                .filter(|c| c.inter_granular() == inter && c.mode == mode)
                .map(BreakEvent::segment_orientation_deg),
            w,
        )
    };
    Roses {
        all: Rose::of(cracks.iter().map(BreakEvent::segment_orientation_deg), w),
        intra_tension: pick(false, Mode::Tension),
        intra_shear: pick(false, Mode::Shear),
        inter_tension: pick(true, Mode::Tension),
        inter_shear: pick(true, Mode::Shear),
    }
}

/// Classify a catalog; `peak` cracks happened up to the peak.
pub fn classify(
    cracks: &[BreakEvent],
    peak: usize,
    width: f64,
    height: f64,
    bin_deg: f64,
) -> Classification {
    let r = roses(cracks, bin_deg);
    let ny = ((DENSITY_COLUMNS as f64 * height / width).round() as usize).max(1);
    Classification {
        at_peak: CrackCounts::of(&cracks[..peak.min(cracks.len())]),
        at_stop: CrackCounts::of(cracks),
        dominant_deg: r.all.dominant_deg(),
        roses: r,
        density: (
            DENSITY_COLUMNS,
            ny,
            density(cracks, width, height, DENSITY_COLUMNS, ny),
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn class_counts_add_up_to_the_break_events_and_roses_hold_them_all() {
        let mk = |law, mode, angle: f64| BreakEvent {
            step: 0,
            time: 0.0,
            ball1: 0,
            ball2: 1,
            law,
            mode,
            element: 0,
            position: [0.01, -0.02],
            direction: [angle.to_radians().cos(), angle.to_radians().sin()],
            length: 1e-4,
            joint_normal: [0.0, 1.0],
            minerals: [0, 1],
            flat_boundary: false,
        };
        let mut cracks = Vec::new();
        for k in 0..37 {
            let law = if k % 3 == 0 {
                LawKind::SmoothJoint
            } else {
                LawKind::FlatJoint
            };
            let mode = if k % 5 == 0 {
                Mode::Shear
            } else {
                Mode::Tension
            };
            cracks.push(mk(law, mode, 7.0 * k as f64));
        }
        let c = classify(&cracks, 20, 0.05, 0.1, 10.0);
        assert_eq!(c.at_stop.total(), cracks.len());
        assert_eq!(c.at_peak.total(), 20);
        assert_eq!(
            c.at_stop.intra() + c.at_stop.inter_tension + c.at_stop.inter_shear,
            cracks.len()
        );
        let r = &c.roses;
        let sum = |x: &Rose| x.counts.iter().sum::<u32>() as usize;
        assert_eq!(sum(&r.all), cracks.len());
        assert_eq!(
            sum(&r.intra_tension)
                + sum(&r.intra_shear)
                + sum(&r.inter_tension)
                + sum(&r.inter_shear),
            cracks.len()
        );
        assert_eq!(c.density.2.iter().sum::<u32>() as usize, cracks.len());
    }
}
