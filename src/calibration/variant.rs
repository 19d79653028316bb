//! The variant calibration: a model variant (another microstructure, boundary law or new-contact
//! law) brought back to the calibrated model's Young's modulus and tensile strength, so that
//! variants are compared at equal E and σ_t (issue 31). Only two multipliers move — the modulus
//! scale for E and the flat-joint tensile scale for σ_t (the boundaries' follow through α_ten) —
//! and every other multiplier keeps its starting value; the full four-target calibration
//! ([`super::calibrate`]) stays for the variant finally chosen.
//!
//! **Procedure.** In x = (ln modulus ×, ln tensile ×) and z = (ln E, ln σ_t) the response is
//! taken as linear, z ≈ z₀ + J Δx. J starts from the full calibration's measured sensitivities
//! ([`start_jacobian`]: raising the modulus also lowers σ_t in a Brazilian test of this model) and
//! gets a Broyden update from every evaluation. A step solves J Δx = r, where r is the distance to
//! the targets with a target already inside its tolerance set to 0 (it is held, not chased
//! through the single-specimen scatter); each component is capped at a factor [`MAX_STEP`]. A
//! singular J falls back to its diagonal. It stops when both are inside their tolerances or the
//! budget is spent. The chosen evaluation is the last one inside both tolerances, else the one
//! meeting more targets, ties broken by the smaller tolerance-weighted squared error.

use super::Measured;
use crate::config::Calibration as Targets;
use crate::contact::assignment::Multipliers;
use crate::error::Result;
use serde::{Deserialize, Serialize};

/// Largest factor by which one step changes a multiplier [-].
pub const MAX_STEP: f64 = 4.0;

/// One evaluation of the variant calibration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct VariantStep {
    /// The multipliers evaluated.
    pub multipliers: Multipliers,
    /// What they gave.
    pub measured: Measured,
}

/// What the variant calibration did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VariantOutcome {
    /// Every evaluation, in order.
    pub trace: Vec<VariantStep>,
    /// Index of the chosen evaluation.
    pub chosen: usize,
    /// Whether the chosen evaluation has E and σ_t inside their tolerances.
    pub converged: bool,
}

/// Deviations of E and σ_t from their targets in units of their tolerances.
pub fn deviations(m: &Measured, t: &Targets) -> [f64; 2] {
    [
        (m.young_modulus - t.young_modulus) / t.young_modulus_tolerance,
        (m.tensile_strength - t.tensile_strength) / t.tensile_strength_tolerance,
    ]
}

fn inside(m: &Measured, t: &Targets) -> [bool; 2] {
    deviations(m, t).map(super::inside_tolerance)
}

/// The Jacobian ∂(ln E, ln σ_t)/∂(ln modulus ×, ln tensile ×) of the full calibration's probes,
/// or the uncoupled power laws E ∝ modulus, σ_t ∝ tensile when a probe is missing.
pub fn start_jacobian(sensitivities: &[super::Sensitivity]) -> [[f64; 2]; 2] {
    let column = |p: super::Parameter, default: [f64; 2]| {
        sensitivities
            .iter()
            .find(|s| s.parameter == p && s.probe != 0.0)
            .map_or(default, |s| [s.effect[0] / s.probe, s.effect[3] / s.probe])
    };
    let m = column(super::Parameter::Modulus, [1.0, 0.0]);
    let t = column(super::Parameter::Tensile, [0.0, 1.0]);
    [[m[0], t[0]], [m[1], t[1]]]
}

fn x_of(m: &Multipliers) -> [f64; 2] {
    [m.modulus.ln(), m.tensile.ln()]
}

fn z_of(m: &Measured) -> [f64; 2] {
    [m.young_modulus.ln(), m.tensile_strength.ln()]
}

/// Δx with J Δx = r; the diagonal alone when J is (near) singular or gives a non-finite step.
fn solve(j: &[[f64; 2]; 2], r: [f64; 2]) -> [f64; 2] {
    let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
    let scale = j[0][0].abs().max(j[1][1].abs()).max(1e-12);
    let full = [
        (r[0] * j[1][1] - j[0][1] * r[1]) / det,
        (j[0][0] * r[1] - j[1][0] * r[0]) / det,
    ];
    if det.abs() > 1e-3 * scale * scale && full.iter().all(|v| v.is_finite()) {
        return full;
    }
    let diag = |a: f64, b: f64| if a.abs() > 1e-6 { b / a } else { 0.0 };
    [diag(j[0][0], r[0]), diag(j[1][1], r[1])]
}

/// Broyden's rank-one update of J from a step dx and the change dz it caused.
fn broyden(j: &mut [[f64; 2]; 2], dx: [f64; 2], dz: [f64; 2]) {
    let n = dx[0] * dx[0] + dx[1] * dx[1];
    if n < 1e-12 {
        return;
    }
    for row in 0..2 {
        let miss = dz[row] - (j[row][0] * dx[0] + j[row][1] * dx[1]);
        for col in 0..2 {
            j[row][col] += miss * dx[col] / n;
        }
    }
}

/// Bring E and σ_t of a variant to `targets` from `start` in at most `budget` evaluations, with
/// the starting Jacobian `jacobian` ([`start_jacobian`]); `evaluate` runs one evaluation (a UCS
/// and a Brazilian test) and returns what the caller keeps of it.
pub fn calibrate_modulus_and_tensile<T>(
    targets: &Targets,
    start: Multipliers,
    jacobian: [[f64; 2]; 2],
    budget: u32,
    mut evaluate: impl FnMut(&Multipliers) -> Result<(Measured, T)>,
) -> Result<(VariantOutcome, Vec<T>)> {
    let goal = [targets.young_modulus.ln(), targets.tensile_strength.ln()];
    let mut j = jacobian;
    let mut trace: Vec<VariantStep> = Vec::new();
    let mut kept = Vec::new();
    let mut m = start;
    for _ in 0..budget.max(1) {
        let (measured, extra) = evaluate(&m)?;
        if let Some(last) = trace.last() {
            let (x0, x1) = (x_of(&last.multipliers), x_of(&m));
            let (z0, z1) = (z_of(&last.measured), z_of(&measured));
            if z1.iter().chain(&z0).all(|v| v.is_finite()) {
                broyden(
                    &mut j,
                    [x1[0] - x0[0], x1[1] - x0[1]],
                    [z1[0] - z0[0], z1[1] - z0[1]],
                );
            }
        }
        trace.push(VariantStep {
            multipliers: m,
            measured,
        });
        kept.push(extra);
        let ok = inside(&measured, targets);
        if ok == [true, true] {
            break;
        }
        let z = z_of(&measured);
        let r = [0, 1].map(|k| {
            if ok[k] || !z[k].is_finite() {
                0.0
            } else {
                goal[k] - z[k]
            }
        });
        let dx = solve(&j, r).map(|d| d.clamp(-MAX_STEP.ln(), MAX_STEP.ln()));
        m.modulus *= dx[0].exp();
        m.tensile *= dx[1].exp();
    }
    let d: Vec<[f64; 2]> = trace
        .iter()
        .map(|s| deviations(&s.measured, targets))
        .collect();
    let chosen = super::best_by_deviations(&d);
    let converged = inside(&trace[chosen].measured, targets) == [true, true];
    Ok((
        VariantOutcome {
            trace,
            chosen,
            converged,
        },
        kept,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A synthetic variant: E ∝ modulus with a weak coupling to the tensile scale, σ_t ∝
    /// tensile^0.8 and lowered by a stiffer modulus (as measured in the quick model's
    /// Brazilian test), far from the targets at the start.
    fn model(m: &Multipliers) -> Measured {
        Measured {
            young_modulus: 130e9 * m.modulus * m.tensile.powf(-0.05),
            poisson_ratio: 0.2 + 0.1 * m.kratio.ln(),
            ucs: 180e6 * m.tensile.powf(0.7) * m.cohesion.powf(0.2),
            tensile_strength: 22e6 * m.tensile.powf(0.8) * m.modulus.powf(-0.5),
        }
    }

    #[test]
    fn reaches_synthetic_targets_for_e_and_tensile_strength_and_leaves_the_rest_alone() {
        let t = crate::config::Study::quick().calibration;
        let start = Multipliers {
            kratio: 1.3,
            cohesion: 0.7,
            slit: 0.05,
            boundary_strength: 1.2,
            ..Multipliers::default()
        };
        // A start Jacobian that ignores the coupling: the Broyden updates must learn it.
        let j = [[1.0, 0.0], [0.0, 1.0]];
        let (o, extra) =
            calibrate_modulus_and_tensile(&t, start, j, 6, |m| Ok((model(m), m.modulus))).unwrap();
        assert!(o.converged, "{o:#?}");
        assert!(o.trace.len() <= 5, "{} evaluations", o.trace.len());
        assert_eq!(extra.len(), o.trace.len());
        let chosen = o.trace[o.chosen];
        let d = deviations(&chosen.measured, &t);
        assert!(d.iter().all(|d| d.abs() <= 1.0), "{d:?}");
        for s in &o.trace {
            let m = s.multipliers;
            assert_eq!(
                (m.kratio, m.cohesion, m.slit, m.boundary_strength),
                (1.3, 0.7, 0.05, 1.2)
            );
        }
        // The far-off start needs more than one step, and each step is capped.
        assert!(o.trace.len() >= 2);
        for w in o.trace.windows(2) {
            let r = w[1].multipliers.tensile / w[0].multipliers.tensile;
            assert!((1.0 / MAX_STEP..=MAX_STEP).contains(&r), "{r}");
        }
    }

    #[test]
    fn an_unreachable_target_spends_the_budget_and_reports_no_convergence() {
        let t = crate::config::Study::quick().calibration;
        // σ_t does not respond to anything: the budget is spent, E still reached.
        let flat = |m: &Multipliers| Measured {
            tensile_strength: 30e6,
            ..model(m)
        };
        let j = [[1.0, 0.0], [0.0, 1.0]];
        let (o, _) =
            calibrate_modulus_and_tensile(&t, Multipliers::default(), j, 4, |m| Ok((flat(m), ())))
                .unwrap();
        assert_eq!(o.trace.len(), 4);
        assert!(!o.converged);
        let d = deviations(&o.trace[o.chosen].measured, &t);
        assert!(d[0].abs() <= 1.0, "{d:?}");
    }
}
