//! Automatic calibration of the isotropic model (R = 1) to the paper's Table 2.
//!
//! Four global multipliers of Table 3 are adjusted, keeping the per-mineral ratios and the
//! grain-boundary attenuation factors: the modulus scale, the stiffness-ratio scale, the flat-joint
//! tensile strength scale and the cohesion scale. Each iteration runs one UCS and one Brazilian test
//! and updates every multiplier from the dependence it controls:
//!
//! * E ∝ E* exactly for a linear-elastic bonded assembly: modulus ← modulus · E_target/E;
//! * ν rises with κ*: a secant in ln κ over the last two iterations (a default slope of 0.15 per unit
//!   of ln κ until two points exist), the step capped at a factor 2;
//! * σ_t rises with σ_c, and UCS with c: log–log secants (default exponent 1), steps capped at ×3.
//!
//! It stops when all four values are inside Table 2's ±, or after the iteration limit, and then
//! reports which targets were not reached. Multipliers stay inside [`BOUNDS`]. The chosen set is
//! the last one inside all tolerances, or otherwise the one meeting the most targets (ties: the
//! smallest tolerance-weighted error), so that one unreachable target cannot pull the others out.

use crate::config::Calibration as Targets;
use crate::contact::assignment::Multipliers;
use serde::{Deserialize, Serialize};

/// Range of each multiplier: Table 3 times these stays inside the broad 2D literature ranges of
/// physics.md §8 (E* 20–80 GPa scaled from 53–100 GPa, κ* 0.4–6, σ_c 2–200 MPa, c 20–4750 MPa).
pub struct Bounds {
    /// Modulus multiplier range.
    pub modulus: (f64, f64),
    /// Stiffness-ratio multiplier range.
    pub kratio: (f64, f64),
    /// Tensile multiplier range.
    pub tensile: (f64, f64),
    /// Cohesion multiplier range.
    pub cohesion: (f64, f64),
}

/// The bounds used.
pub const BOUNDS: Bounds = Bounds {
    modulus: (0.2, 5.0),
    kratio: (0.25, 4.0),
    tensile: (0.1, 10.0),
    cohesion: (0.1, 10.0),
};

/// Macro properties measured in one iteration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Measured {
    /// Young's modulus [Pa].
    pub young_modulus: f64,
    /// Poisson's ratio [-].
    pub poisson_ratio: f64,
    /// UCS [Pa].
    pub ucs: f64,
    /// Brazilian tensile strength [Pa].
    pub tensile_strength: f64,
}

/// One iteration of the trace.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Step {
    /// Iteration, from 0.
    pub iteration: u32,
    /// Multipliers used.
    pub multipliers: Multipliers,
    /// What they gave.
    pub measured: Measured,
}

/// Deviation of each property from its target in units of its tolerance: (E, ν, UCS, σ_t).
pub fn deviations(m: &Measured, t: &Targets) -> [f64; 4] {
    [
        (m.young_modulus - t.young_modulus) / t.young_modulus_tolerance,
        (m.poisson_ratio - t.poisson_ratio) / t.poisson_ratio_tolerance,
        (m.ucs - t.ucs) / t.ucs_tolerance,
        (m.tensile_strength - t.tensile_strength) / t.tensile_strength_tolerance,
    ]
}

/// Whether a deviation from [`deviations`] lies inside its tolerance.
pub fn inside_tolerance(d: f64) -> bool {
    d.is_finite() && d.abs() <= 1.0
}

/// Whether every property lies inside its tolerance.
pub fn within(m: &Measured, t: &Targets) -> bool {
    deviations(m, t).iter().all(|&d| inside_tolerance(d))
}

/// Names of the properties outside their tolerance.
pub fn unmet(m: &Measured, t: &Targets) -> Vec<String> {
    let names = [
        "Young's modulus",
        "Poisson's ratio",
        "UCS",
        "tensile strength",
    ];
    deviations(m, t)
        .iter()
        .zip(names)
        .filter(|(d, _)| !inside_tolerance(**d))
        .map(|(d, n)| format!("{n} ({d:+.2} tolerances from the target)"))
        .collect()
}

fn log_secant(x0: f64, y0: f64, x1: f64, y1: f64, default: f64, lo: f64, hi: f64) -> f64 {
    let (dx, dy) = (x1.ln() - x0.ln(), y1.ln() - y0.ln());
    if dx.abs() > 1e-3 && dy.is_finite() {
        let b = dy / dx;
        if (lo..=hi).contains(&b) {
            return b;
        }
    }
    default
}

/// The multipliers for the next iteration.
pub fn next(history: &[Step], t: &Targets) -> Multipliers {
    let last = history.last().expect("at least one iteration");
    let (m, v) = (last.multipliers, last.measured);
    let prev = history.len().checked_sub(2).map(|k| history[k]);
    let cap = |f: f64, c: f64| f.clamp(1.0 / c, c);
    let modulus = if v.young_modulus.is_finite() && v.young_modulus > 0.0 {
        m.modulus * cap(t.young_modulus / v.young_modulus, 3.0)
    } else {
        m.modulus
    };
    let slope = prev
        .and_then(|p| {
            let dx = m.kratio.ln() - p.multipliers.kratio.ln();
            let dy = v.poisson_ratio - p.measured.poisson_ratio;
            (dx.abs() > 1e-3 && dy.is_finite() && dy / dx > 0.01).then_some(dy / dx)
        })
        .unwrap_or(0.15);
    let kratio = if v.poisson_ratio.is_finite() {
        m.kratio * cap(((t.poisson_ratio - v.poisson_ratio) / slope).exp(), 2.0)
    } else {
        m.kratio
    };
    let power = |x: f64, xp: Option<f64>, y: f64, yp: Option<f64>, target: f64| {
        let b = match (xp, yp) {
            (Some(xp), Some(yp)) => log_secant(xp, yp, x, y, 1.0, 0.2, 3.0),
            _ => 1.0,
        };
        if y.is_finite() && y > 0.0 {
            x * cap((target / y).powf(1.0 / b), 3.0)
        } else {
            x
        }
    };
    let tensile = power(
        m.tensile,
        prev.map(|p| p.multipliers.tensile),
        v.tensile_strength,
        prev.map(|p| p.measured.tensile_strength),
        t.tensile_strength,
    );
    let cohesion = power(
        m.cohesion,
        prev.map(|p| p.multipliers.cohesion),
        v.ucs,
        prev.map(|p| p.measured.ucs),
        t.ucs,
    );
    Multipliers {
        modulus: modulus.clamp(BOUNDS.modulus.0, BOUNDS.modulus.1),
        kratio: kratio.clamp(BOUNDS.kratio.0, BOUNDS.kratio.1),
        tensile: tensile.clamp(BOUNDS.tensile.0, BOUNDS.tensile.1),
        cohesion: cohesion.clamp(BOUNDS.cohesion.0, BOUNDS.cohesion.1),
    }
}

/// The iteration to use: the last one inside every tolerance, else the one meeting the most
/// targets, ties broken by the smallest tolerance-weighted squared error.
pub fn choose(history: &[Step], t: &Targets) -> usize {
    if let Some(k) = history.iter().rposition(|s| within(&s.measured, t)) {
        return k;
    }
    let met = |s: &Step| {
        deviations(&s.measured, t)
            .iter()
            .filter(|&&d| inside_tolerance(d))
            .count()
    };
    let err = |s: &Step| {
        deviations(&s.measured, t)
            .iter()
            .map(|d| if d.is_finite() { d * d } else { 1e12 })
            .sum::<f64>()
    };
    (0..history.len())
        .min_by(|&a, &b| {
            met(&history[b])
                .cmp(&met(&history[a]))
                .then(err(&history[a]).total_cmp(&err(&history[b])))
        })
        .unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A synthetic model with the right monotone dependences and cross-coupling.
    fn model(m: &Multipliers) -> Measured {
        Measured {
            young_modulus: 40e9 * m.modulus * (1.0 - 0.1 * m.kratio.ln()),
            poisson_ratio: 0.12 + 0.2 * m.kratio.ln(),
            ucs: 60e6 * m.cohesion.powf(0.6) * m.tensile.powf(0.3),
            tensile_strength: 4e6 * m.tensile.powf(0.9),
        }
    }

    #[test]
    fn converges_on_a_synthetic_monotone_model() {
        let t = crate::config::Study::quick().calibration;
        let mut history = vec![];
        let mut m = Multipliers::default();
        for k in 0..t.max_iterations {
            let measured = model(&m);
            history.push(Step {
                iteration: k,
                multipliers: m,
                measured,
            });
            if within(&measured, &t) {
                break;
            }
            m = next(&history, &t);
        }
        let last = history.last().unwrap();
        assert!(within(&last.measured, &t), "{history:#?}");
        assert_eq!(choose(&history, &t), history.len() - 1);
    }

    #[test]
    fn an_unreachable_target_does_not_pull_the_others_out() {
        let t = crate::config::Study::quick().calibration;
        let step = |iteration, e: f64, ucs: f64| Step {
            iteration,
            multipliers: Multipliers::default(),
            measured: Measured {
                young_modulus: e,
                poisson_ratio: t.poisson_ratio,
                ucs,
                tensile_strength: t.tensile_strength,
            },
        };
        // Iteration 0 is nearer in UCS (the far-off target dominates the squared error), iteration
        // 1 meets three targets of four.
        let history = [
            step(0, 0.8 * t.young_modulus, 0.5 * t.ucs),
            step(1, t.young_modulus, 0.3 * t.ucs),
        ];
        assert_eq!(choose(&history, &t), 1);
    }
}
