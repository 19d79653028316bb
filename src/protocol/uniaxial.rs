//! Uniaxial compression (UCS) between frictionless platens, no side walls (physics.md §7).
//!
//! * σ_a = ½(|F_top| + |F_bottom|)/(W t) with W the specimen width; ε_a = (H0 − H)/H0 from the
//!   platen separation (so platen-contact compliance is included, as in PFC).
//! * ε_l from the mean x of balls within 2R_max of each side over the middle half of the height.
//! * **E and ν are secants between the points where the loading branch first reaches 30 % and 60 %
//!   of the peak stress** (linear interpolation between samples): E = Δσ/Δε_a and ν = Δε_l/Δε_a,
//!   with ε_a + in shortening and ε_l + in extension.

use super::platens::{self, LateralGauge, PlatenRun, StopReason};
use super::rig::Rig;
use crate::error::Result;
use crate::packing::AssembledSpecimen;
use crate::solver::Solver;
use crate::units::THICKNESS;
use serde::{Deserialize, Serialize};

/// Lower end of the modulus window, as a fraction of the peak [-].
pub const MODULUS_FROM: f64 = 0.3;
/// Upper end [-].
pub const MODULUS_TO: f64 = 0.6;

/// Summary of a UCS test.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct UcsSummary {
    /// Peak axial stress (UCS) [Pa].
    pub peak_stress: f64,
    /// Axial strain at the peak [-].
    pub peak_strain: f64,
    /// Secant Young's modulus between 30 % and 60 % of the peak [Pa].
    pub young_modulus: f64,
    /// Secant Poisson's ratio over the same window [-].
    pub poisson_ratio: f64,
    /// Why the test stopped.
    pub stop: StopReason,
    /// Cracks at the peak.
    pub cracks_at_peak: usize,
    /// Cracks at the stop.
    pub cracks_at_stop: usize,
    /// Steps run.
    pub steps: u64,
    /// Timestep at the end [s].
    pub timestep: f64,
}

/// Point where `value(sample)` first reaches `level` on the loading branch, interpolated.
fn crossing(run: &PlatenRun, level: f64) -> Option<(f64, f64, f64)> {
    let s = &run.samples[..=run.peak];
    for w in s.windows(2) {
        if w[0].force < level && w[1].force >= level {
            let t = (level - w[0].force) / (w[1].force - w[0].force);
            let lerp = |a: f64, b: f64| a + t * (b - a);
            return Some((
                level,
                lerp(w[0].axial_strain, w[1].axial_strain),
                lerp(w[0].lateral_strain, w[1].lateral_strain),
            ));
        }
    }
    None
}

/// Summarize a UCS run over width `width` [m].
pub fn summarize(run: &PlatenRun, width: f64) -> UcsSummary {
    let area = width * THICKNESS;
    let p = run.samples[run.peak];
    let (mut e, mut nu) = (f64::NAN, f64::NAN);
    if let (Some(a), Some(b)) = (
        crossing(run, MODULUS_FROM * p.force),
        crossing(run, MODULUS_TO * p.force),
    ) {
        let de = b.1 - a.1;
        if de > 0.0 {
            e = (b.0 - a.0) / area / de;
            nu = (b.2 - a.2) / de;
        }
    }
    let last = run.samples.last().copied().unwrap_or(p);
    UcsSummary {
        peak_stress: p.force / area,
        peak_strain: p.axial_strain,
        young_modulus: e,
        poisson_ratio: nu,
        stop: run.stop,
        cracks_at_peak: p.cracks,
        cracks_at_stop: last.cracks,
        steps: last.step,
        timestep: run.timestep,
    }
}

/// Run a UCS test on an assembled rectangular specimen, keeping at least `series_states` states
/// between its start and its stop ([`PlatenRun::series`]).
pub fn run(
    spec: &AssembledSpecimen,
    rig: &Rig,
    series_states: usize,
) -> Result<(PlatenRun, UcsSummary, Solver)> {
    let mut s = rig.solver(spec);
    let rmax = spec.radii.iter().copied().fold(0.0, f64::max);
    let length0 = platens::add_platens(&mut s, 0.25 * spec_width(spec));
    let gauge = LateralGauge::new(&s, 2.0 * rmax);
    let mut gauge = gauge;
    let run = platens::run(&mut s, rig, length0, &mut gauge, series_states)?;
    let summary = summarize(&run, spec_width(spec));
    Ok((run, summary, s))
}

/// Specimen width from its outline [m].
pub fn spec_width(spec: &AssembledSpecimen) -> f64 {
    match spec.outline {
        crate::packing::assemble::Outline::Rectangle(w, _) => w,
        crate::packing::assemble::Outline::Disc(d) => d,
    }
}

#[cfg(test)]
mod far_pair_tests {
    use super::*;
    use crate::config::{FarPairs, Microstructure, Study};
    use crate::contact::ContactLaw;
    use crate::contact::assignment::{MaterialTable, Materials, Multipliers};
    use crate::packing::assemble::{AssemblyStats, BondKind, BondSpec, Outline};

    /// A far pair installed slit with a gap well beyond the default skin (0.2 R_min) is still a
    /// contact after the solver's first rebuild, unbonded; without the far-pair rule the same
    /// pair is a bonded flat joint.
    #[test]
    fn a_far_slit_pair_beyond_the_default_skin_survives_the_first_rebuild() {
        let r = 1e-3;
        let spec = AssembledSpecimen {
            outline: Outline::Rectangle(1.0, 1.0),
            centres: vec![[0.0, 0.0], [2.4 * r, 0.0]],
            radii: vec![r, r],
            grain: vec![0, 0],
            mineral: vec![0, 0],
            bonds: vec![BondSpec {
                i: 0,
                j: 1,
                kind: BondKind::FlatJoint,
                draw: 0.5,
            }],
            stats: AssemblyStats::default(),
        };
        let mut study = Study::quick();
        let loading = study.loading;
        let paper = MaterialTable::new(&Materials::of(&study), &Multipliers::default());
        study.particles.microstructure = Microstructure {
            bonding_gap_ratio: 0.0,
            far_pairs: FarPairs::Slit,
        };
        let far = MaterialTable::new(&Materials::of(&study), &Multipliers::default());
        let bar = indicatif::ProgressBar::hidden();
        let rig = |table| Rig {
            table,
            loading: &loading,
            density: 2650.0,
            progress: &bar,
            approach: None,
        };
        let s = rig(&far).solver(&spec);
        assert_eq!(s.contacts.len(), 1, "the slit far pair was dropped");
        assert_eq!(s.contacts[0].law.bonded_elements(), 0);
        let s = rig(&paper).solver(&spec);
        assert_eq!(s.contacts[0].law.bonded_elements(), 4);
        assert_eq!(s.settings.skin, 0.2 * r);
    }
}
