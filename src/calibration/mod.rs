//! Automatic calibration of the isotropic model (R = 1) to the paper's Table 2, in the paper's two
//! levels: intra-granular parameters first, then the grain-boundary attenuation factors.
//!
//! **Parameters** ([`Parameter`]), each a global adjustment of Table 3 that keeps the per-mineral
//! ratios: level 1 — the modulus scale, the stiffness-ratio scale, the flat-joint tensile-strength
//! scale, the cohesion scale (with the tensile scale it sets c/σ_c) and the slit fraction φ_S added
//! to every mineral's; level 2 — the scale of the boundary strength factors α_ten and α_coh.
//! Multiplicative parameters are handled in ln space, the slit fraction as it is.
//!
//! **Targets** in z-space: z = (ln E, ν, ln UCS, ln σ_t), each measured against Table 2 in units of
//! its tolerance (relative tolerances for the logarithms).
//!
//! **Procedure.** One evaluation is a UCS and a Brazilian test.
//! 1. Evaluate the starting point (Table 3 as printed).
//! 2. For each level: probe each of its parameters once by a fixed step from the best point so far;
//!    the change of z per unit step is that parameter's column of the **sensitivity matrix**. A
//!    parameter whose probe moved no target by more than twice its single-specimen scatter
//!    ([`NOISE`]) is **frozen**: it keeps its value and is reported, never pushed to a bound.
//! 3. Damped Gauss–Newton (Levenberg–Marquardt) steps on the unfrozen parameters of the levels so
//!    far: minimise |r + J Δx|² + |Δx / Δx_max|² (J the sensitivity matrix over the tolerances), each
//!    step capped at Δx_max and kept inside the bounds; after each evaluation the matrix gets a
//!    Broyden update from the measured change. When the linearised model predicts that the targets
//!    cannot all be met, the steps give up one target (UCS first, then σ_t, then ν — the paper
//!    calibrates deformation first) whose removal lets the others be met, and say so: a target
//!    out of reach does not pull the reachable ones out by least squares.
//!
//! It stops when all four values are inside Table 2's ± or when the evaluation budget
//! (`max_iterations`) is spent. The chosen evaluation is the last one inside every tolerance, or
//! otherwise the one meeting the most targets (ties: the smallest tolerance-weighted error), so an
//! unreachable target cannot pull the others out. [`explain`] says, per target, whether it was
//! reached and, when not, what the sensitivities say about why.

pub mod table2;
pub mod variant;

use crate::config::Calibration as Targets;
use crate::contact::assignment::Multipliers;
use crate::error::Result;
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Macro properties measured in one evaluation.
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

/// Names of the four targets, in z order.
pub const TARGETS: [&str; 4] = [
    "Young's modulus",
    "Poisson's ratio",
    "UCS",
    "tensile strength",
];

/// Single-specimen scatter of each z component (ln E, ν, ln UCS, ln σ_t): one specimen rerun with
/// its platen ramp changed by ±10 steps moved UCS by ~2 %, ν by ±0.03 and E by < 1 % (README,
/// rate ladders); an effect below twice this is not told apart from chaos.
pub const NOISE: [f64; 4] = [0.01, 0.02, 0.03, 0.03];

/// A calibrated parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Parameter {
    /// Multiplies every effective modulus E*.
    Modulus,
    /// Multiplies every normal-to-shear stiffness ratio κ*.
    Kratio,
    /// Multiplies every flat-joint tensile strength (and so the boundaries').
    Tensile,
    /// Multiplies every cohesion.
    Cohesion,
    /// Added to every mineral's slit fraction.
    Slit,
    /// Multiplies the grain-boundary strength factors α_ten and α_coh.
    BoundaryStrength,
}

impl Parameter {
    /// Every parameter, level 1 first.
    pub const ALL: [Parameter; 6] = [
        Parameter::Modulus,
        Parameter::Kratio,
        Parameter::Tensile,
        Parameter::Cohesion,
        Parameter::Slit,
        Parameter::BoundaryStrength,
    ];

    /// 1: intra-granular; 2: grain boundary.
    pub fn level(self) -> u8 {
        match self {
            Parameter::BoundaryStrength => 2,
            _ => 1,
        }
    }

    /// Name in tables and figures.
    pub fn name(self) -> &'static str {
        match self {
            Parameter::Modulus => "modulus ×",
            Parameter::Kratio => "stiffness ratio ×",
            Parameter::Tensile => "FJ tensile ×",
            Parameter::Cohesion => "cohesion ×",
            Parameter::Slit => "slit fraction +",
            Parameter::BoundaryStrength => "boundary strength ×",
        }
    }

    fn multiplicative(self) -> bool {
        self != Parameter::Slit
    }

    /// The parameter's value in `m` (a multiplier, or the slit shift).
    pub fn value(self, m: &Multipliers) -> f64 {
        match self {
            Parameter::Modulus => m.modulus,
            Parameter::Kratio => m.kratio,
            Parameter::Tensile => m.tensile,
            Parameter::Cohesion => m.cohesion,
            Parameter::Slit => m.slit,
            Parameter::BoundaryStrength => m.boundary_strength,
        }
    }

    fn slot(self, m: &mut Multipliers) -> &mut f64 {
        match self {
            Parameter::Modulus => &mut m.modulus,
            Parameter::Kratio => &mut m.kratio,
            Parameter::Tensile => &mut m.tensile,
            Parameter::Cohesion => &mut m.cohesion,
            Parameter::Slit => &mut m.slit,
            Parameter::BoundaryStrength => &mut m.boundary_strength,
        }
    }

    /// The coordinate the solver moves: ln of a multiplier, the slit shift as it is.
    fn coordinate(self, m: &Multipliers) -> f64 {
        let v = self.value(m);
        if self.multiplicative() { v.ln() } else { v }
    }

    fn set_coordinate(self, m: &mut Multipliers, x: f64) {
        let (lo, hi) = self.bounds();
        let x = x.clamp(lo, hi);
        *self.slot(m) = if self.multiplicative() { x.exp() } else { x };
    }

    /// Range of the coordinate. Table 3 times the multipliers stays inside the broad 2D literature
    /// ranges of physics.md §8 (E* 20–80 GPa from 53–100 GPa, κ* 0.4–6, σ_c 2–200 MPa); slit
    /// fractions of Potyondy's hard-rock materials lie in 0–0.5.
    pub fn bounds(self) -> (f64, f64) {
        match self {
            Parameter::Modulus => (0.2f64.ln(), 5f64.ln()),
            Parameter::Kratio => (0.25f64.ln(), 4f64.ln()),
            Parameter::Tensile | Parameter::Cohesion | Parameter::BoundaryStrength => {
                (0.1f64.ln(), 10f64.ln())
            }
            Parameter::Slit => (0.0, 0.6),
        }
    }

    /// The probe step of the sensitivity measurement (coordinate units). Cohesion is probed
    /// downward, by a factor 3: Table 3's c (220–475 MPa) lies far above the shear stresses of a
    /// failure that tension controls, so raising it changes nothing, while a lower c/σ_c is what
    /// lets shear breakage in (measured: c ×0.1 turned 83 % of the UCS test's cracks to shear).
    pub fn probe(self) -> f64 {
        match self {
            Parameter::Slit => 0.2,
            Parameter::Cohesion => -(3f64.ln()),
            _ => 1.5f64.ln(),
        }
    }

    /// Largest step of one iteration (coordinate units).
    fn max_step(self) -> f64 {
        if self.multiplicative() {
            3f64.ln()
        } else {
            0.25
        }
    }
}

/// What an evaluation was for.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Role {
    /// The starting point.
    Start,
    /// The sensitivity probe of a parameter.
    Probe(Parameter),
    /// A Gauss–Newton step of the given level.
    Step(u8),
}

/// One evaluation of the trace.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Step {
    /// Evaluation, from 0.
    pub iteration: u32,
    /// What it was for.
    pub role: Role,
    /// Parameters used.
    pub multipliers: Multipliers,
    /// What they gave.
    pub measured: Measured,
}

/// One parameter's measured sensitivity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sensitivity {
    /// The parameter.
    pub parameter: Parameter,
    /// Its probe step (coordinate units: ln of the factor, or the slit shift).
    pub probe: f64,
    /// Change of z = (ln E, ν, ln UCS, ln σ_t) the probe caused (relative for E, UCS and σ_t).
    pub effect: [f64; 4],
    /// No effect beyond twice the scatter: left at its value.
    pub frozen: bool,
}

/// A target the steps stopped aiming at.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GivenUp {
    /// Target index in z order (E, ν, UCS, σ_t).
    pub target: usize,
    /// Evaluations done when it was dropped.
    pub at_evaluation: usize,
    /// Its deviation then [tolerances].
    pub deviation: f64,
    /// The deviation the linearised model predicted for the best step aiming at every target
    /// still active [tolerances].
    pub predicted: f64,
}

/// Order in which targets are given up when they cannot all be met (the paper calibrates
/// deformation first, then the tensile and then the compressive strength): UCS, σ_t, ν, E.
const GIVE_UP_ORDER: [usize; 4] = [2, 3, 1, 0];

/// What the calibration did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    /// Every evaluation.
    pub trace: Vec<Step>,
    /// The measured sensitivity of every probed parameter, in probe order.
    pub sensitivities: Vec<Sensitivity>,
    /// Targets dropped from the steps' objective, in the order they were dropped.
    pub given_up: Vec<GivenUp>,
    /// Index of the chosen evaluation in `trace`.
    pub chosen: usize,
}

fn z(m: &Measured) -> [f64; 4] {
    [
        m.young_modulus.ln(),
        m.poisson_ratio,
        m.ucs.ln(),
        m.tensile_strength.ln(),
    ]
}

fn z_target(t: &Targets) -> ([f64; 4], [f64; 4]) {
    (
        [
            t.young_modulus.ln(),
            t.poisson_ratio,
            t.ucs.ln(),
            t.tensile_strength.ln(),
        ],
        [
            t.young_modulus_tolerance / t.young_modulus,
            t.poisson_ratio_tolerance,
            t.ucs_tolerance / t.ucs,
            t.tensile_strength_tolerance / t.tensile_strength,
        ],
    )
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
    deviations(m, t)
        .iter()
        .zip(TARGETS)
        .filter(|(d, _)| !inside_tolerance(**d))
        .map(|(d, n)| format!("{n} ({d:+.2} tolerances from the target)"))
        .collect()
}

/// The evaluation to use: the last one inside every tolerance, else the one meeting the most
/// targets, ties broken by the smallest tolerance-weighted squared error.
pub fn choose(history: &[Step], t: &Targets) -> usize {
    let d: Vec<[f64; 4]> = history.iter().map(|s| deviations(&s.measured, t)).collect();
    best_by_deviations(&d)
}

/// Index of the row of deviations (in tolerances) to use: the last one with every deviation
/// inside its tolerance, else the one with the most inside, ties broken by the smallest sum of
/// squares (a non-finite deviation counts 10¹²); 0 when there is none.
pub(crate) fn best_by_deviations<const N: usize>(rows: &[[f64; N]]) -> usize {
    if let Some(k) = rows
        .iter()
        .rposition(|d| d.iter().all(|&x| inside_tolerance(x)))
    {
        return k;
    }
    let met = |d: &[f64; N]| d.iter().filter(|&&x| inside_tolerance(x)).count();
    let err = |d: &[f64; N]| {
        d.iter()
            .map(|x| if x.is_finite() { x * x } else { 1e12 })
            .sum::<f64>()
    };
    (0..rows.len())
        .min_by(|&a, &b| {
            met(&rows[b])
                .cmp(&met(&rows[a]))
                .then(err(&rows[a]).total_cmp(&err(&rows[b])))
        })
        .unwrap_or(0)
}

/// The state of one calibration run: the evaluations so far and what they taught.
struct Run<'a, T, E> {
    t: &'a Targets,
    evaluate: E,
    budget: usize,
    trace: Vec<Step>,
    kept: Vec<T>,
    sensitivities: Vec<Sensitivity>,
    /// Sensitivity columns dz/dx, by parameter (Broyden-updated).
    columns: Vec<(Parameter, [f64; 4])>,
    /// Targets the steps aim at; one the linearised model cannot meet with the others is dropped.
    active: [bool; 4],
    given_up: Vec<GivenUp>,
}

impl<T: Send, E: Fn(&Multipliers, Role) -> Result<(Measured, T)> + Sync> Run<'_, T, E> {
    fn record(&mut self, m: Multipliers, role: Role, (measured, extra): (Measured, T)) -> Measured {
        self.trace.push(Step {
            iteration: self.trace.len() as u32,
            role,
            multipliers: m,
            measured,
        });
        self.kept.push(extra);
        measured
    }

    fn best(&self) -> Step {
        self.trace[choose(&self.trace, self.t)]
    }

    /// Probe `level`'s parameters from the best point so far, side by side, and keep the
    /// sensitivity column of each one that moved a target.
    fn probe(&mut self, level: u8) -> Result<()> {
        let best = self.best();
        let probes = probes(
            level,
            &best.multipliers,
            self.budget.saturating_sub(self.trace.len()),
        );
        let account = crate::solver::meter::current();
        let evaluate = &self.evaluate;
        let results: Vec<Result<(Measured, T)>> = probes
            .par_iter()
            .map(|(p, _, m)| {
                crate::solver::meter::charged(account, || evaluate(m, Role::Probe(*p)))
            })
            .collect();
        for ((p, h, m), result) in probes.into_iter().zip(results) {
            let y = self.record(m, Role::Probe(p), result?);
            let s = sensitivity(p, h, &best.measured, &y);
            if !s.frozen {
                self.columns
                    .push((p, std::array::from_fn(|i| s.effect[i] / h)));
            }
            self.sensitivities.push(s);
        }
        Ok(())
    }

    /// Up to `steps` damped Gauss–Newton steps of `level` from the best point so far.
    fn step(&mut self, level: u8, steps: usize) -> Result<()> {
        let (zt, tol) = z_target(self.t);
        for _ in 0..steps {
            let best = self.best();
            if self.trace.len() >= self.budget
                || within(&best.measured, self.t)
                || self.columns.is_empty()
            {
                break;
            }
            let zb = z(&best.measured);
            let r: [f64; 4] = std::array::from_fn(|i| (zb[i] - zt[i]) / tol[i]);
            let dx = step(
                &self.columns,
                &r,
                &tol,
                &mut self.active,
                self.trace.len(),
                &mut self.given_up,
            );
            let (m, taken) = moved(&best.multipliers, &self.columns, &dx);
            if taken.iter().all(|d| d.abs() < 1e-9) {
                break;
            }
            let y = (self.evaluate)(&m, Role::Step(level))?;
            let y = self.record(m, Role::Step(level), y);
            if usable(&y) {
                broyden(&mut self.columns, &taken, &zb, &z(&y));
            }
        }
        Ok(())
    }
}

/// Run the calibration with `evaluate` (one UCS and one Brazilian test for a parameter set, and
/// whatever else the caller keeps of them, `T`). Returns the outcome and each evaluation's `T` in
/// trace order. The probes of a level are independent, so they are evaluated side by side; the
/// outcome does not depend on it (each evaluation is deterministic, and the results are taken in
/// the probes' order).
pub fn calibrate<T: Send>(
    t: &Targets,
    start: Multipliers,
    evaluate: impl Fn(&Multipliers, Role) -> Result<(Measured, T)> + Sync,
) -> Result<(Outcome, Vec<T>)> {
    let mut run = Run {
        t,
        budget: t.max_iterations as usize,
        trace: Vec::new(),
        kept: Vec::new(),
        sensitivities: Vec::new(),
        columns: Vec::new(),
        active: [true; 4],
        given_up: Vec::new(),
        evaluate,
    };
    let first = (run.evaluate)(&start, Role::Start)?;
    run.record(start, Role::Start, first);
    for level in [1u8, 2] {
        let best = run.best();
        if within(&best.measured, t) || !usable(&best.measured) {
            break;
        }
        run.probe(level)?;
        // Leave room for the next level's probes and at least one step there.
        let reserve = if level == 1 {
            Parameter::ALL.iter().filter(|p| p.level() == 2).count() + 1
        } else {
            0
        };
        let steps_here = run.budget.saturating_sub(run.trace.len() + reserve).max(1);
        run.step(level, steps_here)?;
    }
    let chosen = choose(&run.trace, t);
    Ok((
        Outcome {
            trace: run.trace,
            sensitivities: run.sensitivities,
            given_up: run.given_up,
            chosen,
        },
        run.kept,
    ))
}

/// Whether every measured value is finite (a test that broke down gives no direction).
fn usable(m: &Measured) -> bool {
    z(m).iter().all(|v| v.is_finite())
}

/// The probes of `level`'s parameters from `best`, at most `room` of them: each parameter moved by
/// its probe step, the other way when that would leave its range.
fn probes(level: u8, best: &Multipliers, room: usize) -> Vec<(Parameter, f64, Multipliers)> {
    Parameter::ALL
        .into_iter()
        .filter(|p| p.level() == level)
        .take(room)
        .map(|p| {
            let x = p.coordinate(best);
            let (lo, hi) = p.bounds();
            let h = if (lo..=hi).contains(&(x + p.probe())) {
                p.probe()
            } else {
                -p.probe()
            };
            let mut m = *best;
            p.set_coordinate(&mut m, x + h);
            (p, h, m)
        })
        .collect()
}

/// What probing `parameter` by `h` from the point that measured `base` did (measuring `probed`):
/// frozen when it broke a test down or moved no target beyond twice its noise.
fn sensitivity(parameter: Parameter, h: f64, base: &Measured, probed: &Measured) -> Sensitivity {
    let (z0, z1) = (z(base), z(probed));
    let effect: [f64; 4] = std::array::from_fn(|i| z1[i] - z0[i]);
    let frozen = !usable(probed) || effect.iter().zip(NOISE).all(|(e, n)| e.abs() <= 2.0 * n);
    Sensitivity {
        parameter,
        probe: h,
        effect,
        frozen,
    }
}

/// `from` moved by the step `dx` along the columns' parameters (each kept in its bounds), and the
/// step actually taken.
fn moved(
    from: &Multipliers,
    columns: &[(Parameter, [f64; 4])],
    dx: &[f64],
) -> (Multipliers, Vec<f64>) {
    let mut m = *from;
    for ((p, _), d) in columns.iter().zip(dx) {
        let x = p.coordinate(&m);
        p.set_coordinate(&mut m, x + d);
    }
    let taken = columns
        .iter()
        .map(|(p, _)| p.coordinate(&m) - p.coordinate(from))
        .collect();
    (m, taken)
}

/// The damped Gauss–Newton step: (JᵀJ + D) Δx = −Jᵀr with J_ik = S_ik / tol_i and
/// D = diag(1/Δx_max,k²), each component then capped at ±Δx_max,k.
fn levenberg_marquardt(
    columns: &[(Parameter, [f64; 4])],
    r: &[f64; 4],
    tol: &[f64; 4],
    active: &[bool; 4],
) -> Vec<f64> {
    let n = columns.len();
    let j = DMatrix::from_fn(4, n, |i, k| {
        if active[i] {
            columns[k].1[i] / tol[i]
        } else {
            0.0
        }
    });
    let mut a = j.transpose() * &j;
    for (k, (p, _)) in columns.iter().enumerate() {
        a[(k, k)] += 1.0 / p.max_step().powi(2);
    }
    let b = -(j.transpose() * DVector::from_column_slice(r));
    let dx = a
        .cholesky()
        .map(|c| c.solve(&b))
        .unwrap_or_else(|| DVector::zeros(n));
    dx.iter().copied().collect()
}

/// The step of one iteration: the damped Gauss–Newton step on the active targets. When the
/// linearised model predicts that some active target stays outside its tolerance, the first target
/// in [`GIVE_UP_ORDER`] whose removal lets every other active target be met (as predicted) is
/// dropped for good, and recorded. Each component is then capped at ±Δx_max.
fn step(
    columns: &[(Parameter, [f64; 4])],
    r: &[f64; 4],
    tol: &[f64; 4],
    active: &mut [bool; 4],
    evaluations: usize,
    given_up: &mut Vec<GivenUp>,
) -> Vec<f64> {
    let predict = |dx: &[f64]| -> [f64; 4] {
        std::array::from_fn(|i| {
            r[i] + columns
                .iter()
                .zip(dx)
                .map(|((_, c), d)| c[i] * d / tol[i])
                .sum::<f64>()
        })
    };
    let met = |dx: &[f64], a: &[bool; 4]| {
        let p = predict(dx);
        (0..4).all(|i| !a[i] || p[i].abs() <= 1.0)
    };
    let capped = |dx: Vec<f64>| -> Vec<f64> {
        columns
            .iter()
            .zip(dx)
            .map(|((p, _), d)| d.clamp(-p.max_step(), p.max_step()))
            .collect()
    };
    let dx = levenberg_marquardt(columns, r, tol, active);
    if met(&dx, active) || active.iter().filter(|&&a| a).count() <= 1 {
        return capped(dx);
    }
    for target in GIVE_UP_ORDER {
        if !active[target] {
            continue;
        }
        let mut fewer = *active;
        fewer[target] = false;
        let dx_fewer = levenberg_marquardt(columns, r, tol, &fewer);
        if met(&dx_fewer, &fewer) {
            given_up.push(GivenUp {
                target,
                at_evaluation: evaluations,
                deviation: r[target],
                predicted: predict(&dx)[target],
            });
            *active = fewer;
            return capped(dx_fewer);
        }
    }
    capped(dx)
}

/// Broyden's rank-one update S += (Δz − S Δx) Δxᵀ / |Δx|² over the free columns.
fn broyden(columns: &mut [(Parameter, [f64; 4])], dx: &[f64], z0: &[f64; 4], z1: &[f64; 4]) {
    let norm2: f64 = dx.iter().map(|d| d * d).sum();
    if norm2 <= 0.0 {
        return;
    }
    for i in 0..4 {
        let predicted: f64 = columns.iter().zip(dx).map(|((_, c), d)| c[i] * d).sum();
        let miss = (z1[i] - z0[i]) - predicted;
        for ((_, c), d) in columns.iter_mut().zip(dx) {
            c[i] += miss * d / norm2;
        }
    }
}

/// Per target: reached, or not and why, from the chosen evaluation and the sensitivities.
pub fn explain(o: &Outcome, t: &Targets) -> Vec<String> {
    let chosen = &o.trace[o.chosen];
    let d = deviations(&chosen.measured, t);
    (0..4)
        .map(|i| {
            let name = TARGETS[i];
            if inside_tolerance(d[i]) {
                return format!("{name}: reached ({:+.2} tolerances).", d[i]);
            }
            let movers: Vec<String> = o
                .sensitivities
                .iter()
                .filter(|s| s.effect[i].abs() > 2.0 * NOISE[i])
                .map(|s| format!("{} {}", s.parameter.name(), effect_text(s, i)))
                .collect();
            if movers.is_empty() {
                return format!(
                    "{name}: not reached ({:+.2} tolerances); no probed parameter moved it beyond \
                     twice its scatter.",
                    d[i]
                );
            }
            if let Some(g) = o.given_up.iter().find(|g| g.target == i) {
                return format!(
                    "{name}: not reached ({:+.2} tolerances): after {} evaluations the measured \
                     sensitivities predicted {:+.2} tolerances at best while meeting the other \
                     targets, so the calibration stopped aiming at it.",
                    d[i], g.at_evaluation, g.predicted
                );
            }
            format!(
                "{name}: not reached ({:+.2} tolerances) within {} evaluations; it is moved by {} \
                 per probe, but each of these also moves the other targets (sensitivity matrix).",
                d[i],
                o.trace.len(),
                movers.join(", ")
            )
        })
        .collect()
}

/// A probe's effect on target `i` as text: "+12 %" (ν: "+0.031"), with the probe step.
pub fn effect_text(s: &Sensitivity, i: usize) -> String {
    let step = if s.parameter == Parameter::Slit {
        format!("{:+.2}", s.probe)
    } else {
        format!("{:.2}", s.probe.exp())
    };
    if i == 1 {
        format!("({step}): {:+.3}", s.effect[i])
    } else {
        format!("({step}): {:+.1} %", 100.0 * s.effect[i].exp_m1())
    }
}

/// The calibration's result: what every later stage uses and how it was found.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Calibrated {
    /// Multipliers every later stage uses.
    pub multipliers: Multipliers,
    /// The micro-parameters they give.
    pub table: crate::contact::assignment::MaterialTable,
    /// Evaluation chosen.
    pub chosen: u32,
    /// All targets inside their tolerance.
    pub converged: bool,
    /// Targets not reached, with how far off they are.
    pub unmet: Vec<String>,
    /// Per target: reached, or why not (from the sensitivities).
    pub explanation: Vec<String>,
    /// Measured sensitivity of every probed parameter.
    pub sensitivities: Vec<Sensitivity>,
    /// The chosen evaluation's UCS test.
    pub ucs: crate::protocol::uniaxial::UcsSummary,
    /// The chosen evaluation's Brazilian test.
    pub brazilian: crate::protocol::brazilian::BrazilianSummary,
    /// Every evaluation.
    pub trace: Vec<Step>,
}

impl Calibrated {
    /// What the chosen evaluation measured.
    pub fn measured(&self) -> Measured {
        Measured {
            young_modulus: self.ucs.young_modulus,
            poisson_ratio: self.ucs.poisson_ratio,
            ucs: self.ucs.peak_stress,
            tensile_strength: self.brazilian.tensile_strength,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A synthetic model with monotone dependences and cross-coupling; the cohesion has no effect
    /// and the slit fraction raises UCS while lowering σ_t.
    fn model(m: &Multipliers) -> Measured {
        Measured {
            young_modulus: 40e9 * m.modulus * (1.0 - 0.1 * m.kratio.ln()),
            poisson_ratio: 0.12 + 0.2 * m.kratio.ln(),
            ucs: 60e6 * m.tensile.powf(0.9) * (1.0 + 4.0 * m.slit),
            tensile_strength: 4e6 * m.tensile.powf(0.9) * (1.0 - m.slit),
        }
    }

    #[test]
    fn freezes_a_parameter_without_effect_and_reaches_a_target_a_second_one_controls() {
        let t = crate::config::Study::quick().calibration;
        let t = Targets {
            max_iterations: 14,
            ..t
        };
        let o = calibrate(&t, Multipliers::default(), |m, _| Ok((model(m), ())))
            .unwrap()
            .0;
        let cohesion = o
            .sensitivities
            .iter()
            .find(|s| s.parameter == Parameter::Cohesion)
            .unwrap();
        assert!(cohesion.frozen, "{o:#?}");
        // Frozen: it keeps its starting value in every evaluation after its probe.
        let probe = o
            .trace
            .iter()
            .position(|s| s.role == Role::Probe(Parameter::Cohesion))
            .unwrap();
        assert!(
            o.trace[probe + 1..]
                .iter()
                .all(|s| s.multipliers.cohesion == 1.0)
        );
        // UCS/σt = 15 at slit 0 and 27 only with slit ≈ 0.14: the slit fraction reaches it.
        let chosen = &o.trace[o.chosen];
        assert!(within(&chosen.measured, &t), "{o:#?}");
        assert!(chosen.multipliers.slit > 0.1, "{:?}", chosen.multipliers);
        assert!(explain(&o, &t).iter().all(|l| l.contains("reached (")));
    }

    #[test]
    fn a_target_locked_to_another_is_given_up_and_the_other_three_are_met() {
        let t = crate::config::Study::quick().calibration;
        // UCS/σt is 8 whatever the parameters (Table 2: 27): UCS and σt cannot both be met.
        let locked = |m: &Multipliers| {
            let x = model(&Multipliers { slit: 0.0, ..*m });
            Measured {
                ucs: 8.0 * x.tensile_strength,
                ..x
            }
        };
        let o = calibrate(&t, Multipliers::default(), |m, _| Ok((locked(m), ())))
            .unwrap()
            .0;
        assert_eq!(o.given_up.first().map(|g| g.target), Some(2), "{o:#?}");
        let d = deviations(&o.trace[o.chosen].measured, &t);
        assert!(
            [0, 1, 3].iter().all(|&i| inside_tolerance(d[i])),
            "{d:?} {o:#?}"
        );
        assert!(explain(&o, &t)[2].contains("stopped aiming at it"));
    }

    #[test]
    fn an_unreachable_target_is_explained_and_does_not_pull_the_others_out() {
        let t = crate::config::Study::quick().calibration;
        // UCS never responds: every parameter's effect on it is zero.
        let flat = |m: &Multipliers| Measured {
            ucs: 60e6,
            ..model(m)
        };
        let o = calibrate(&t, Multipliers::default(), |m, _| Ok((flat(m), ())))
            .unwrap()
            .0;
        let why = explain(&o, &t);
        assert!(why[2].contains("no probed parameter moved it"), "{why:?}");
        let step = |iteration, e: f64, ucs: f64| Step {
            iteration,
            role: Role::Start,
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
