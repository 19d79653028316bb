//! Brazilian disc test: a disc of diameter D between flat frictionless platens; the tensile
//! strength is σ_t = 2 P_peak/(π D t), with P the mean platen reaction per metre of thickness t.

use super::platens::{self, PlatenRun, StopReason};
use super::rig::Rig;
use super::uniaxial::spec_width;
use crate::error::Result;
use crate::packing::AssembledSpecimen;
use crate::units::THICKNESS;
use serde::{Deserialize, Serialize};

/// Summary of a Brazilian test.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BrazilianSummary {
    /// Peak platen load [N/m].
    pub peak_load: f64,
    /// σ_t = 2P/(πDt) [Pa].
    pub tensile_strength: f64,
    /// Why the test stopped.
    pub stop: StopReason,
    /// Cracks at the peak.
    pub cracks_at_peak: usize,
    /// Steps run.
    pub steps: u64,
}

/// σ_t = 2P/(πDt) [Pa] for a load P [N/m] on a disc of diameter D [m].
pub fn tensile_strength(load: f64, diameter: f64) -> f64 {
    2.0 * load / (std::f64::consts::PI * diameter * THICKNESS)
}

/// Run a Brazilian test on an assembled disc.
pub fn run(spec: &AssembledSpecimen, rig: &Rig) -> Result<(PlatenRun, BrazilianSummary)> {
    let mut s = rig.solver(spec);
    let d = spec_width(spec);
    let length0 = platens::add_platens(&mut s, 0.1 * d);
    let run = platens::run(&mut s, rig, length0, &mut platens::FreeSides, 0)?;
    let p = run.samples[run.peak];
    let summary = BrazilianSummary {
        peak_load: p.force,
        tensile_strength: tensile_strength(p.force, d),
        stop: run.stop,
        cracks_at_peak: p.cracks,
        steps: run.samples.last().map(|x| x.step).unwrap_or(0),
    };
    Ok((run, summary))
}

#[cfg(test)]
mod tests {
    #[test]
    fn brazilian_formula_in_si_units() {
        // 1 MN/m on a 50 mm disc: σ_t = 2e6/(π·0.05·1) = 12.73 MPa.
        let s = super::tensile_strength(1e6, 0.05);
        assert!((s - 12.732_395e6).abs() < 10.0, "{s}");
    }
}
