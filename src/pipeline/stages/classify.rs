//! classify: the crack catalog of one UCS test by class (intra/inter-granular × tension/shear) at
//! the peak and at the stop, rose histograms per class (smooth joints also by the joint's own
//! direction), dominant directions, and the crack density over the specimen.

use crate::analysis::classify::{CrackCounts, density};
use crate::analysis::rose::Rose;
use crate::contact::{LawKind, Mode};
use crate::error::Result;
use crate::pipeline::cache::Outputs;
use crate::pipeline::stage::{Context, Stage, StageKind, json};
use crate::protocol::uniaxial::UcsSummary;
use crate::record::BreakEvent;
use serde::{Deserialize, Serialize};

/// The stage.
pub struct Classify;

/// Density grid columns across the width (rows follow the specimen's aspect).
pub const DENSITY_COLUMNS: usize = 10;

/// Roses of one set of cracks.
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
    /// Inter-granular cracks by the joint's direction ẑ×n̂_j instead of the contact's.
    pub inter_by_joint: Rose,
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
    let pick = |law: LawKind, mode: Mode| {
        Rose::of(
            cracks
                .iter()
                .filter(|c| c.law == law && c.mode == mode)
                .map(BreakEvent::orientation_deg),
            w,
        )
    };
    Roses {
        all: Rose::of(cracks.iter().map(BreakEvent::orientation_deg), w),
        intra_tension: pick(LawKind::FlatJoint, Mode::Tension),
        intra_shear: pick(LawKind::FlatJoint, Mode::Shear),
        inter_tension: pick(LawKind::SmoothJoint, Mode::Tension),
        inter_shear: pick(LawKind::SmoothJoint, Mode::Shear),
        inter_by_joint: Rose::of(
            cracks
                .iter()
                .filter(|c| c.law == LawKind::SmoothJoint)
                .map(|c| (-c.joint_normal[0]).atan2(c.joint_normal[1]).to_degrees() + 180.0),
            w,
        ),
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

impl Stage for Classify {
    const NAME: &'static str = "classify";
    const VERSION: u32 = 1;

    fn run(ctx: &Context) -> Result<Outputs> {
        let ucs = ctx.input(StageKind::Ucs)?;
        let cracks: Vec<BreakEvent> = ctx.read_json(ucs, "cracks.json")?;
        let summary: UcsSummary = ctx.read_json(ucs, "summary.json")?;
        let sp = &ctx.study.specimen;
        let c = classify(
            &cracks,
            summary.cracks_at_peak,
            sp.ucs_width,
            sp.ucs_height,
            ctx.study.analysis.rose_bin_width_deg,
        );
        Ok(Outputs::from([(
            "classification.json".to_string(),
            json(&c),
        )]))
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
