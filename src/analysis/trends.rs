//! Verification of the paper's published trends (study.md §3, T1–T14) against measured results.
//!
//! Each check states its measure and tolerance. With replicas, a difference counts only when it is
//! larger than twice the combined standard deviation of the two values compared; with a single
//! replica the scatter is unknown and every difference counts (the table says so).

use crate::analysis::fit::{LinearFit, linear, mean_sd};
use crate::analysis::rose::Rose;
use crate::analysis::sweep::{CaseRow, FitResult};
use serde::{Deserialize, Serialize};

/// Verdict of one trend.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Verdict {
    /// The measured values show the trend.
    Reproduced,
    /// Part of the trend is shown.
    Partly,
    /// The measured values contradict it.
    NotReproduced,
    /// The study does not contain what the check needs.
    NotTested,
}

impl Verdict {
    /// Label for tables.
    pub fn label(self) -> &'static str {
        match self {
            Verdict::Reproduced => "reproduced",
            Verdict::Partly => "partly",
            Verdict::NotReproduced => "not reproduced",
            Verdict::NotTested => "not tested",
        }
    }
}

/// One row of the verification table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrendRow {
    /// T1 … T14.
    pub id: String,
    /// The paper's claim.
    pub claim: String,
    /// What the paper reports.
    pub paper: String,
    /// What was measured here.
    pub measured: String,
    /// Measure and tolerance used.
    pub tolerance: String,
    /// Verdict.
    pub verdict: Verdict,
}

/// Other evidence the trends need besides the fit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Evidence {
    /// Calibration reached every Table 2 tolerance.
    pub calibration_converged: bool,
    /// Calibrated E, ν, UCS, σt [Pa, -, Pa, Pa].
    pub calibrated: [f64; 4],
}

fn significant(d: f64, sd_a: f64, sd_b: f64) -> bool {
    d.abs() > 2.0 * (sd_a * sd_a + sd_b * sd_b).sqrt()
}

fn row(
    id: &str,
    claim: &str,
    paper: &str,
    measured: String,
    tolerance: &str,
    verdict: Verdict,
) -> TrendRow {
    TrendRow {
        id: id.into(),
        claim: claim.into(),
        paper: paper.into(),
        measured,
        tolerance: tolerance.into(),
        verdict,
    }
}

impl Evidence {
    /// The evidence of a calibrate stage's result.
    pub fn of(cal: &crate::calibration::Calibrated) -> Evidence {
        Evidence {
            calibration_converged: cal.converged,
            calibrated: [
                cal.ucs.young_modulus,
                cal.ucs.poisson_ratio,
                cal.ucs.peak_stress,
                cal.brazilian.tensile_strength,
            ],
        }
    }
}

/// What the checks read: the fit and calibration evidence, and what several checks share.
struct Inputs<'a> {
    fit: &'a FitResult,
    ev: &'a Evidence,
    /// How differences are judged, for the tolerance column.
    scatter_note: String,
    /// (R, critical angle, sd of the replicas' critical angles (0 for one replica)) of every
    /// aspect ratio that has one [-, deg, deg].
    crit: Vec<(f64, f64, f64)>,
    /// The largest aspect ratio's tests by θ, every replica (T8–T13), when it has three or more
    /// orientations.
    largest: Option<Vec<Orientation<'a>>>,
    /// Its critical angle [deg].
    crit_max: Option<f64>,
}

impl<'a> Inputs<'a> {
    fn new(fit: &'a FitResult, ev: &'a Evidence) -> Inputs<'a> {
        let per = &fit.per_aspect_ratio;
        let replicas = fit
            .cases
            .iter()
            .map(|c| c.replica)
            .max()
            .map(|m| m + 1)
            .unwrap_or(0);
        let rmax = per.iter().map(|p| p.aspect_ratio).fold(f64::NAN, f64::max);
        let largest: Vec<Orientation> = crate::analysis::sweep::by_orientation(&fit.cases, rmax)
            .into_iter()
            .map(|(theta, cases)| Orientation { theta, cases })
            .collect();
        Inputs {
            fit,
            ev,
            scatter_note: if replicas > 1 {
                format!("{replicas} replicas, 2 sd")
            } else {
                "1 replica: scatter unknown".into()
            },
            crit: per
                .iter()
                .filter_map(|p| {
                    p.critical_angle_deg
                        .map(|c| (p.aspect_ratio, c, p.critical_angle_sd_deg.unwrap_or(0.0)))
                })
                .collect(),
            largest: (largest.len() >= 3).then_some(largest),
            crit_max: per
                .iter()
                .find(|p| p.aspect_ratio == rmax)
                .and_then(|p| p.critical_angle_deg),
        }
    }
}

fn mpa(v: f64) -> String {
    format!("{:.1}", v * 1e-6)
}

/// The row of a T8–T13 check when the largest aspect ratio has fewer than three orientations.
fn needs_orientations(id: &str, claim: &str) -> TrendRow {
    row(
        id,
        claim,
        "–",
        "needs three or more orientations".into(),
        "–",
        Verdict::NotTested,
    )
}

/// One check per trend, in table order.
const CHECKS: [fn(&Inputs) -> TrendRow; 14] =
    [t1, t2, t3, t4, t5, t6, t7, t8, t9, t10, t11, t12, t13, t14];

/// Evaluate T1–T14.
pub fn evaluate(fit: &FitResult, ev: &Evidence) -> Vec<TrendRow> {
    let inputs = Inputs::new(fit, ev);
    CHECKS.iter().map(|check| check(&inputs)).collect()
}

/// T1: V shape with the minimum in 20–35°.
fn t1(i: &Inputs) -> TrendRow {
    let per = &i.fit.per_aspect_ratio;
    let mut t1 = Vec::new();
    let mut v_shape = 0;
    let mut in_window = 0;
    for p in per {
        let n = p.orientations_deg.len();
        let k = p
            .orientations_deg
            .iter()
            .position(|&t| t == p.ucs_min.1)
            .unwrap_or(0);
        let ends_higher = n >= 3
            && k > 0
            && k + 1 < n
            && significant(p.ucs_mean[0] - p.ucs_min.0, p.ucs_sd[0], p.ucs_sd[k])
            && significant(
                p.ucs_mean[n - 1] - p.ucs_min.0,
                p.ucs_sd[n - 1],
                p.ucs_sd[k],
            );
        v_shape += ends_higher as usize;
        in_window += (ends_higher && (20.0..=35.0).contains(&p.ucs_min.1)) as usize;
        t1.push(format!(
            "R {}: min {} MPa at {}°",
            p.aspect_ratio,
            mpa(p.ucs_min.0),
            p.ucs_min.1
        ));
    }
    let verdict = if per.is_empty() {
        Verdict::NotTested
    } else if in_window == per.len() {
        Verdict::Reproduced
    } else if v_shape > 0 {
        Verdict::Partly
    } else {
        Verdict::NotReproduced
    };
    row(
        "T1",
        "UCS falls from θ = 0° to a minimum near 30°, then rises to 90° (V/U shape)",
        "minimum near 20–30°",
        t1.join("; "),
        &format!(
            "interior argmin in 20–35°, both ends above it ({})",
            i.scatter_note
        ),
        verdict,
    )
}

/// T2: maximum at 90° for the larger aspect ratios.
fn t2(i: &Inputs) -> TrendRow {
    let per = &i.fit.per_aspect_ratio;
    let large: Vec<_> = per.iter().filter(|p| p.aspect_ratio >= 1.75).collect();
    let m2: Vec<String> = large
        .iter()
        .map(|p| format!("R {}: max at {}°", p.aspect_ratio, p.ucs_max.1))
        .collect();
    let sides: Vec<Side> = large
        .iter()
        .map(|p| {
            let stats: Vec<(f64, f64, f64)> = p
                .orientations_deg
                .iter()
                .zip(&p.ucs_mean)
                .zip(&p.ucs_sd)
                .map(|((t, m), sd)| (*t, *m, *sd))
                .collect();
            extreme_at(&stats, 90.0, 1.0)
        })
        .collect();
    row(
        "T2",
        "the maximum UCS is at θ = 90° for R = 1.75 and 2.0",
        "UCS_max at 90°",
        m2.join("; "),
        &format!(
            "argmax θ = 90° (elsewhere counts only beyond 2 combined sd of the two means: {})",
            tally(&sides)
        ),
        verdict_of(&sides),
    )
}

/// T3, T4: the sign (and linearity) of a linear fit vs R.
fn slope_trend(id: &str, claim: &str, fit_: &Option<LinearFit>, sign: f64) -> TrendRow {
    let (measured, verdict) = match fit_ {
        Some(l) => (
            match l.slope_se {
                Some(se) => format!(
                    "slope {} ± {} MPa per unit R, r² {:.2}",
                    mpa(l.slope),
                    mpa(se),
                    l.r2
                ),
                None => format!(
                    "slope {} MPa per unit R (two aspect ratios: no error), r² {:.2}",
                    mpa(l.slope),
                    l.r2
                ),
            },
            // The sign counts only beyond twice the slope's standard error.
            if l.slope_beyond_error(sign) && l.r2 >= 0.7 {
                Verdict::Reproduced
            } else if l.slope * sign > 0.0 {
                Verdict::Partly
            } else {
                Verdict::NotReproduced
            },
        ),
        None => ("needs two or more aspect ratios".into(), Verdict::NotTested),
    };
    row(
        id,
        claim,
        if sign < 0.0 {
            "negative slope"
        } else {
            "positive slope"
        },
        measured,
        "sign of the slope beyond 2 standard errors; r² ≥ 0.7 for a linear relation",
        verdict,
    )
}

/// T3: UCS_min vs R.
fn t3(i: &Inputs) -> TrendRow {
    slope_trend(
        "T3",
        "larger R → lower minimum UCS (UCS_min linear in R, negative slope)",
        &i.fit.ucs_min_vs_r,
        -1.0,
    )
}

/// T4: UCS_max vs R.
fn t4(i: &Inputs) -> TrendRow {
    slope_trend(
        "T4",
        "UCS_max (θ = 90°) grows with R (linear, positive slope)",
        &i.fit.ucs_max_vs_r,
        1.0,
    )
}

/// T5: sign of dUCS/dR per orientation.
fn t5(i: &Inputs) -> TrendRow {
    let mut sides = Vec::new();
    let mut m5 = Vec::new();
    for (t, l) in &i.fit.ucs_vs_r {
        let want = if *t < 30.0 {
            -1.0
        } else if *t > 60.0 {
            1.0
        } else {
            continue;
        };
        if let Some(l) = l {
            sides.push(slope_side(Some(*l), want));
            m5.push(format!(
                "θ {t}°: {}{} MPa/R",
                mpa(l.slope),
                l.slope_se
                    .map_or(String::new(), |se| format!(" ± {}", mpa(se)))
            ));
        }
    }
    row(
        "T5",
        "θ < 30°: UCS declines with R; θ > 60°: UCS rises with R",
        "signs − / +",
        if m5.is_empty() {
            "needs two or more aspect ratios".into()
        } else {
            m5.join("; ")
        },
        &if sides.is_empty() {
            "sign of the linear slope vs R beyond 2 standard errors".to_string()
        } else {
            format!(
                "sign of the linear slope vs R beyond 2 standard errors (a two-point fit never counts): {}",
                tally(&sides)
            )
        },
        verdict_of(&sides),
    )
}

/// T6: critical angle 20–27°, decreasing with R, quadratic.
fn t6(i: &Inputs) -> TrendRow {
    // Outside 20–27° counts only beyond twice the replicas' sd of that critical angle.
    let sides: Vec<Side> = i
        .crit
        .iter()
        .map(|c| judge((20.0 - c.1).max(c.1 - 27.0).max(0.0), 0.0, c.2))
        .collect();
    let slope = linear(
        &i.crit.iter().map(|c| c.0).collect::<Vec<_>>(),
        &i.crit.iter().map(|c| c.1).collect::<Vec<_>>(),
    );
    let decreasing =
        slope.map(|l| l.slope_beyond_error(-1.0) || (l.slope_se.is_none() && l.slope < 0.0));
    let m6 = angles(i)
        + &slope
            .map(|l| {
                format!(
                    "; slope {:.1}{}°/R",
                    l.slope,
                    l.slope_se.map_or(String::new(), |se| format!(" ± {se:.1}"))
                )
            })
            .unwrap_or_default()
        + &i.fit
            .critical_angle_vs_r
            .map(|q| format!("; quadratic r² {:.2}", q.r2))
            .unwrap_or_default();
    let verdict = if i.crit.is_empty() {
        Verdict::NotTested
    } else if sides.iter().all(|s| *s == Side::Agrees)
        && decreasing.unwrap_or(true)
        && i.crit.len() >= 3
    {
        Verdict::Reproduced
    } else if sides.iter().any(|s| *s != Side::Differs) || decreasing == Some(true) {
        Verdict::Partly
    } else {
        Verdict::NotReproduced
    };
    row(
        "T6",
        "critical angle 20–27° for R 1.25–2.0, decreasing with R, quadratic, flattening near 2.0",
        "20–27°",
        m6,
        &format!(
            "local quadratic around each minimum; in 20–27° (outside only beyond 2 sd of the replicas' critical angles: {}); slope vs R < 0 beyond 2 standard errors",
            tally(&sides)
        ),
        verdict,
    )
}

/// How one measured value stands against a claimed value or range, given its scatter.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Side {
    /// Inside the claim's tolerance.
    Agrees,
    /// Outside the tolerance by more than twice its sd.
    Differs,
    /// Outside the tolerance, but not beyond twice its sd.
    Unresolved,
}

/// `excess`: how far the value lies outside the claim [same unit]; `tolerance`: what the claim
/// allows; `sd`: the value's replica sd.
fn judge(excess: f64, tolerance: f64, sd: f64) -> Side {
    if excess <= tolerance {
        Side::Agrees
    } else if excess - tolerance > 2.0 * sd {
        Side::Differs
    } else {
        Side::Unresolved
    }
}

fn tally(sides: &[Side]) -> String {
    let n = |k: Side| sides.iter().filter(|s| **s == k).count();
    format!(
        "{} agree, {} differ, {} within the scatter",
        n(Side::Agrees),
        n(Side::Differs),
        n(Side::Unresolved)
    )
}

/// "R 1.25: 20.0 ± 9.8°; …" (no ± for one replica).
fn angles(i: &Inputs) -> String {
    i.crit
        .iter()
        .map(|c| {
            if c.2 > 0.0 {
                format!("R {}: {:.1} ± {:.1}°", c.0, c.1, c.2)
            } else {
                format!("R {}: {:.1}°", c.0, c.1)
            }
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// T7: against the model's own friction angle (biaxial tests).
fn t7(i: &Inputs) -> TrendRow {
    let mut tolerance =
        "abs(θc − (45° − φ/2)) ≤ 5° with φ from the model's biaxial envelope".to_string();
    let (measured, verdict) = match i.fit.friction_angle_deg {
        Some(phi) if !i.crit.is_empty() => {
            let plane = 45.0 - 0.5 * phi;
            let sides: Vec<Side> = i
                .crit
                .iter()
                .map(|c| judge((c.1 - plane).abs(), 5.0, c.2))
                .collect();
            tolerance += &format!(
                " (beyond it only by more than 2 sd of the replicas' critical angles: {})",
                tally(&sides)
            );
            (
                format!(
                    "φ = {phi:.1}°, 45° − φ/2 = {plane:.1}°; θc − that: {}",
                    i.crit
                        .iter()
                        .map(|c| format!("R {}: {:+.1}°", c.0, c.1 - plane))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
                if sides.iter().all(|s| *s == Side::Agrees) {
                    Verdict::Reproduced
                } else if sides.iter().any(|s| *s != Side::Differs) {
                    Verdict::Partly
                } else {
                    Verdict::NotReproduced
                },
            )
        }
        Some(phi) => (
            format!("φ = {phi:.1}°; no critical angle"),
            Verdict::NotTested,
        ),
        None => (
            "no friction angle: the biaxial envelope has slope ≤ 1 or fewer than two tests".into(),
            Verdict::NotTested,
        ),
    };
    row(
        "T7",
        "critical angle within 5° of 45° − φ/2 (Mohr–Coulomb)",
        "deviation < 5°",
        measured,
        &tolerance,
        verdict,
    )
}

/// The tests of one orientation of the largest aspect ratio, every replica.
struct Orientation<'a> {
    /// θ [deg].
    theta: f64,
    /// Its tests, by replica.
    cases: Vec<&'a CaseRow>,
}

impl Orientation<'_> {
    /// Mean and sample sd over the replicas of `f` (undefined values, NaN, left out).
    fn stat(&self, f: impl Fn(&CaseRow) -> f64) -> (f64, f64) {
        let v: Vec<f64> = self
            .cases
            .iter()
            .map(|c| f(c))
            .filter(|x| x.is_finite())
            .collect();
        if v.is_empty() {
            (f64::NAN, 0.0)
        } else {
            mean_sd(&v)
        }
    }
}

/// (θ, mean, sd) of `f` per orientation.
fn per_orientation(
    groups: &[Orientation],
    f: impl Fn(&CaseRow) -> f64 + Copy,
) -> Vec<(f64, f64, f64)> {
    groups
        .iter()
        .map(|g| {
            let (m, sd) = g.stat(f);
            (g.theta, m, sd)
        })
        .collect()
}

/// "m" or "m ± sd" (no ± for one replica) with `digits` decimals, scaled by `scale`.
fn pm(m: f64, sd: f64, scale: f64, digits: usize) -> String {
    if sd > 0.0 {
        format!("{:.digits$} ± {:.digits$}", m * scale, sd * scale)
    } else {
        format!("{:.digits$}", m * scale)
    }
}

/// "0°: 812 ± 40, 5°: …" of per-orientation statistics.
fn listing(stats: &[(f64, f64, f64)], scale: f64, digits: usize, unit: &str) -> String {
    stats
        .iter()
        .map(|s| format!("{}°: {}{unit}", s.0, pm(s.1, s.2, scale, digits)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Whether the largest (`sign` = 1) or smallest (−1) of per-orientation means (θ, mean, sd) is
/// the one at `at`: it agrees when it is, and differs when another orientation's mean lies beyond
/// twice the combined sd on the far side of the one at `at`.
fn extreme_at(stats: &[(f64, f64, f64)], at: f64, sign: f64) -> Side {
    let Some(&(_, m_at, sd_at)) = stats.iter().find(|s| s.0 == at) else {
        return Side::Unresolved;
    };
    let best = stats
        .iter()
        .filter(|s| s.1.is_finite())
        .max_by(|a, b| (sign * a.1).total_cmp(&(sign * b.1)));
    if best.is_some_and(|b| b.0 == at || b.1 == m_at) {
        Side::Agrees
    } else if stats
        .iter()
        .any(|s| sign * (s.1 - m_at) > 2.0 * (s.2 * s.2 + sd_at * sd_at).sqrt())
    {
        Side::Differs
    } else {
        Side::Unresolved
    }
}

/// The sign of a fitted slope: agrees when it has the sign `sign` beyond twice its standard
/// error, differs when twice the error does not reach that sign (a flat or opposite slope),
/// unresolved otherwise and without an error (two points).
fn slope_side(l: Option<LinearFit>, sign: f64) -> Side {
    match l {
        Some(l) if l.slope_beyond_error(sign) => Side::Agrees,
        Some(LinearFit {
            slope,
            slope_se: Some(se),
            ..
        }) if slope * sign + 2.0 * se <= 0.0 => Side::Differs,
        _ => Side::Unresolved,
    }
}

/// All sides together: differs if one differs, agrees if all agree.
fn overall(sides: &[Side]) -> Side {
    if sides.contains(&Side::Differs) {
        Side::Differs
    } else if sides.iter().all(|s| *s == Side::Agrees) {
        Side::Agrees
    } else {
        Side::Unresolved
    }
}

/// Reproduced when every part agrees, not reproduced when every part differs, partly otherwise.
fn verdict_of(parts: &[Side]) -> Verdict {
    if parts.is_empty() {
        Verdict::NotTested
    } else if parts.iter().all(|s| *s == Side::Agrees) {
        Verdict::Reproduced
    } else if parts.iter().all(|s| *s == Side::Differs) {
        Verdict::NotReproduced
    } else {
        Verdict::Partly
    }
}

/// A linear fit of `f` against θ over every test (each replica a point), NaN left out.
fn fit_vs_theta(groups: &[Orientation], f: impl Fn(&CaseRow) -> f64) -> Option<LinearFit> {
    let (x, y): (Vec<f64>, Vec<f64>) = groups
        .iter()
        .flat_map(|g| g.cases.iter().map(|c| (g.theta, f(c))))
        .filter(|p| p.1.is_finite())
        .unzip();
    linear(&x, &y)
}

/// "+0.40 ± 0.05 %/°" of a slope of a share.
fn share_slope(l: Option<LinearFit>) -> String {
    match l {
        Some(l) => format!(
            "{:+.2}{} %/°",
            100.0 * l.slope,
            l.slope_se
                .map_or(String::new(), |se| format!(" ± {:.2}", 100.0 * se))
        ),
        None => "–".into(),
    }
}

/// T8: crack count vs θ (largest R).
fn t8(i: &Inputs) -> TrendRow {
    let Some(groups) = &i.largest else {
        return needs_orientations("T8", "crack count vs θ");
    };
    let counts = per_orientation(groups, |c| c.classification.at_stop.total() as f64);
    let arg = |sign: f64| {
        counts
            .iter()
            .max_by(|a, b| (sign * a.1).total_cmp(&(sign * b.1)))
            .map_or(f64::NAN, |s| s.0)
    };
    let (lo, hi) = (arg(-1.0), arg(1.0));
    // The fewest near θc: agrees when the argmin lies within 10° of it; differs when every
    // orientation within 10° of it has significantly more cracks than the argmin.
    let near = match i.crit_max {
        Some(c) if (lo - c).abs() <= 10.0 => Side::Agrees,
        Some(c) => {
            let min = counts.iter().find(|s| s.0 == lo).copied();
            let near: Vec<_> = counts.iter().filter(|s| (s.0 - c).abs() <= 10.0).collect();
            match min {
                Some((_, m, sd))
                    if near
                        .iter()
                        .all(|s| s.1 - m > 2.0 * (s.2 * s.2 + sd * sd).sqrt()) =>
                {
                    Side::Differs
                }
                _ => Side::Unresolved,
            }
        }
        None => Side::Unresolved,
    };
    let most = extreme_at(&counts, 90.0, 1.0);
    // θc at an end of the swept range is the UCS curve's lowest end, not an interior minimum: an
    // agreement there says only that both curves fall toward the same end.
    let swept = (counts.first().map(|s| s.0), counts.last().map(|s| s.0));
    let boundary = match i.crit_max {
        Some(c) if Some(c) == swept.0 || Some(c) == swept.1 => {
            "; θc is an end of the swept range (no interior UCS minimum), so the comparison rests on a boundary minimum"
        }
        _ => "",
    };
    row(
        "T8",
        "crack count lowest near the critical angle, highest at θ = 90°",
        "min near θc, max at 90°",
        format!(
            "fewest at {lo}°, most at {hi}° (θc {}{boundary}); cracks at the stop {}",
            i.crit_max.map(|c| format!("{c:.1}°")).unwrap_or("–".into()),
            listing(&counts, 1.0, 0, "")
        ),
        &format!(
            "argmin within 10° of θc; argmax at 90° ({}; elsewhere counts only beyond 2 combined sd)",
            i.scatter_note
        ),
        verdict_of(&[near, most]),
    )
}

/// T9: intra-granular share vs θ.
fn t9(i: &Inputs) -> TrendRow {
    let Some(groups) = &i.largest else {
        return needs_orientations("T9", "intra-granular share");
    };
    let intra = |c: &CaseRow| c.classification.at_stop.intra_share();
    let shares = per_orientation(groups, intra);
    let slope = fit_vs_theta(groups, intra);
    let dominant = overall(
        &shares
            .iter()
            .map(|s| judge(0.5 - s.1, 0.0, s.2))
            .collect::<Vec<_>>(),
    );
    let at90 = shares
        .iter()
        .find(|s| s.0 == 90.0)
        .map_or(Side::Differs, |s| judge(0.9 - s.1, 0.0, s.2));
    row(
        "T9",
        "intra-granular cracks dominate; their share rises with θ and exceeds 90 % at θ = 90°",
        "> 90 % at 90°",
        format!(
            "intra share {}; slope {}",
            listing(&shares, 100.0, 0, " %"),
            share_slope(slope)
        ),
        &format!(
            "share > 50 % everywhere, linear slope > 0 beyond 2 standard errors, > 90 % at 90° ({})",
            i.scatter_note
        ),
        verdict_of(&[dominant, slope_side(slope, 1.0), at90]),
    )
}

/// Fewest cracks of one mode per test from which a share within that mode is read (T10, Fig 16):
/// below it one crack more or less moves the share by more than 10 points.
pub const MIN_CRACKS_OF_MODE: usize = 10;

/// T10: intra-granular share of the shear cracks vs θ.
fn t10(i: &Inputs) -> TrendRow {
    let Some(groups) = &i.largest else {
        return needs_orientations("T10", "intra share of shear");
    };
    let tests: usize = groups.iter().map(|g| g.cases.len()).sum();
    let shear: usize = groups
        .iter()
        .flat_map(|g| &g.cases)
        .map(|c| c.classification.at_stop.shear())
        .sum();
    let (measured, verdict) = if shear < MIN_CRACKS_OF_MODE * tests {
        (
            format!("{shear} shear cracks in {tests} tests: too few to form shares"),
            Verdict::NotTested,
        )
    } else {
        let l = fit_vs_theta(groups, |c| c.classification.at_stop.intra_share_of_shear());
        (
            format!("slope {}", share_slope(l)),
            match slope_side(l, 1.0) {
                Side::Agrees => Verdict::Reproduced,
                Side::Differs => Verdict::NotReproduced,
                Side::Unresolved => Verdict::Partly,
            },
        )
    };
    row(
        "T10",
        "the intra-granular share of shear cracks rises with θ",
        "rising",
        measured,
        "linear slope of the share vs θ > 0 beyond 2 standard errors (needs ≥ 10 shear cracks per test)",
        verdict,
    )
}

/// `a − b` of two axial directions, wrapped into [−90°, 90°) [deg].
fn axial_difference(a: f64, b: f64) -> f64 {
    (a - b + 90.0).rem_euclid(180.0) - 90.0
}

/// T11: crack orientation.
fn t11(i: &Inputs) -> TrendRow {
    let Some(groups) = &i.largest else {
        return needs_orientations("T11", "crack orientation");
    };
    let paper_dom = [
        (0.0, 45.0),
        (10.0, 65.0),
        (45.0, 55.0),
        (60.0, 55.0),
        (90.0, 35.0),
    ];
    // Per orientation: the dominant direction of the replicas' pooled rose, and the sd of the
    // replicas' own dominant directions about it.
    let doms: Vec<(f64, Option<f64>, f64)> = groups
        .iter()
        .map(|g| {
            let dom = Rose::pooled(g.cases.iter().map(|c| &c.classification.roses.all))
                .and_then(|r| r.dominant_deg());
            let devs: Vec<f64> = g
                .cases
                .iter()
                .filter_map(|c| Some(axial_difference(c.classification.dominant_deg?, dom?)))
                .collect();
            let sd = if devs.len() > 1 {
                mean_sd(&devs).1
            } else {
                0.0
            };
            (g.theta, dom, sd)
        })
        .collect();
    let aligned: Vec<Side> = doms
        .iter()
        .map(|d| {
            d.1.map_or(Side::Differs, |v| judge((v - 90.0).abs(), 20.0, d.2))
        })
        .collect();
    let matched: Vec<Side> = paper_dom
        .iter()
        .filter_map(|(t, p)| {
            let d = doms.iter().find(|d| d.0 == *t)?;
            Some(d.1.map_or(Side::Differs, |v| {
                judge(axial_difference(v, *p).abs(), 10.0, d.2)
            }))
        })
        .collect();
    let n_matched = matched.iter().filter(|s| **s == Side::Agrees).count();
    let verdict = if aligned.iter().all(|s| *s == Side::Agrees) && n_matched >= 3 {
        Verdict::Reproduced
    } else if aligned.iter().chain(&matched).all(|s| *s == Side::Differs) {
        Verdict::NotReproduced
    } else {
        Verdict::Partly
    };
    row(
        "T11",
        "cracks align with loading (rose peak near 90°); dominant direction ≈ 45, 65, 55, 55, 35° for θ = 0, 10, 45, 60, 90°",
        "45, 65, 55, 55, 35°",
        doms.iter()
            .map(|d| {
                format!(
                    "{}°: {}",
                    d.0,
                    d.1.map(|v| format!("{}°", pm(v, d.2, 1.0, 0)))
                        .unwrap_or("–".into())
                )
            })
            .collect::<Vec<_>>()
            .join(", "),
        &format!(
            "peak of the replicas' pooled rose within 20° of 90° for alignment ({}); the paper's dominant directions within 10° ({}); beyond these only by more than 2 sd of the replicas' own peaks",
            tally(&aligned),
            tally(&matched)
        ),
        verdict,
    )
}

/// T12: failure mode.
fn t12(i: &Inputs) -> TrendRow {
    let Some(groups) = &i.largest else {
        return needs_orientations("T12", "failure mode");
    };
    let axial = per_orientation(groups, |c| {
        let r = &c.classification.roses.all;
        let n: u32 = r.counts.iter().sum();
        let near: u32 = r
            .counts
            .iter()
            .enumerate()
            .filter(|(k, _)| {
                let m = (*k as f64 + 0.5) * r.bin_width_deg;
                (60.0..=120.0).contains(&m)
            })
            .map(|(_, c)| *c)
            .sum();
        near as f64 / n.max(1) as f64
    });
    let sides: Vec<Side> = axial.iter().map(|s| judge(0.4 - s.1, 0.0, s.2)).collect();
    row(
        "T12",
        "failure by axial splitting; for θ > 60° an X-shaped crack pattern",
        "axial splitting; X pattern",
        format!(
            "share of cracks within 60–120°: {} (uniform: 33 %); X pattern not measured",
            listing(&axial, 100.0, 0, " %")
        ),
        &format!(
            "> 40 % of cracks within 30° of the loading axis ({}; {})",
            i.scatter_note,
            tally(&sides)
        ),
        // Splitting alone is half the claim: the X pattern is not measured.
        if overall(&sides) == Side::Differs {
            Verdict::NotReproduced
        } else {
            Verdict::Partly
        },
    )
}

/// T13: stress–strain shape.
fn t13(i: &Inputs) -> TrendRow {
    let Some(groups) = &i.largest else {
        return needs_orientations("T13", "stress–strain shape");
    };
    let all: Vec<&CaseRow> = groups
        .iter()
        .flat_map(|g| g.cases.iter().copied())
        .collect();
    let post = all
        .iter()
        .filter(|c| c.ucs.stop == crate::protocol::StopReason::PostPeak)
        .count();
    let strains = per_orientation(groups, |c| c.ucs.peak_strain);
    let by = |sign: f64| {
        strains
            .iter()
            .max_by(|a, b| (sign * a.1).total_cmp(&(sign * b.1)))
            .copied()
            .unwrap_or((f64::NAN, f64::NAN, 0.0))
    };
    let (lo, hi) = (by(-1.0), by(1.0));
    // Varies: the largest mean peak strain over 1.1 times the smallest, and apart beyond 2 sd.
    let varies = if hi.1 / lo.1 <= 1.1 {
        Side::Differs
    } else if hi.1 - lo.1 > 2.0 * (hi.2 * hi.2 + lo.2 * lo.2).sqrt() {
        Side::Agrees
    } else {
        Side::Unresolved
    };
    row(
        "T13",
        "stress–strain rises almost linearly to a peak, then softens; peak strain varies with θ",
        "peak strain varies with θ",
        format!(
            "post-peak softening in {post} of {} tests; mean peak strain {} % at {}° to {} % at {}°",
            all.len(),
            pm(lo.1, lo.2, 100.0, 3),
            lo.0,
            pm(hi.1, hi.2, 100.0, 3),
            hi.0
        ),
        &format!(
            "every test reaches the 70 % post-peak stop; max/min of the mean peak strain > 1.1 ({})",
            i.scatter_note
        ),
        match (post == all.len(), varies) {
            (true, Side::Agrees) => Verdict::Reproduced,
            (false, Side::Differs) => Verdict::NotReproduced,
            _ => Verdict::Partly,
        },
    )
}

/// T14: the calibrated isotropic model against Table 2.
fn t14(i: &Inputs) -> TrendRow {
    let [e, nu, ucs, st] = i.ev.calibrated;
    row(
        "T14",
        "the calibrated isotropic model matches Table 2 within the experimental ±",
        "E 69 ± 5.8 GPa, ν 0.26 ± 0.04, UCS 200 ± 22 MPa, σt 7.4 ± 1.04 MPa",
        format!(
            "E {:.1} GPa, ν {nu:.3}, UCS {} MPa, σt {} MPa",
            e * 1e-9,
            mpa(ucs),
            mpa(st)
        ),
        "all four inside Table 2's ±",
        if i.ev.calibration_converged {
            Verdict::Reproduced
        } else {
            Verdict::NotReproduced
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::classify::classify;
    use crate::analysis::sweep::{CaseRow, fit};
    use crate::contact::{LawKind, Mode};
    use crate::protocol::StopReason;
    use crate::protocol::uniaxial::UcsSummary;
    use crate::record::BreakEvent;

    fn cracks(intra: usize, inter: usize, angle_deg: f64) -> Vec<BreakEvent> {
        let a = angle_deg.to_radians();
        let e = |law| BreakEvent {
            step: 0,
            time: 0.0,
            ball1: 0,
            ball2: 1,
            law,
            mode: Mode::Tension,
            element: 0,
            position: [0.0, 0.0],
            direction: [a.cos(), a.sin()],
            length: 1e-4,
            joint_normal: [1.0, 0.0],
            minerals: [0, 0],
            flat_boundary: false,
        };
        (0..intra)
            .map(|_| e(LawKind::FlatJoint))
            .chain((0..inter).map(|_| e(LawKind::SmoothJoint)))
            .collect()
    }

    fn case(r: f64, t: f64, ucs: f64, c: Vec<BreakEvent>, peak_strain: f64) -> CaseRow {
        CaseRow {
            aspect_ratio: r,
            orientation_deg: t,
            replica: 0,
            ucs: UcsSummary {
                peak_stress: ucs * 1e6,
                peak_strain,
                young_modulus: 69e9,
                poisson_ratio: 0.26,
                stop: StopReason::PostPeak,
                cracks_at_peak: c.len() / 2,
                cracks_at_stop: c.len(),
                steps: 1,
                timestep: 1e-8,
            },
            classification: classify(&c, c.len() / 2, 0.05, 0.1, 10.0),
        }
    }

    fn verdicts(rows: &[TrendRow]) -> std::collections::BTreeMap<String, Verdict> {
        rows.iter().map(|r| (r.id.clone(), r.verdict)).collect()
    }

    const THETA: [f64; 8] = [0.0, 10.0, 20.0, 25.0, 30.0, 45.0, 60.0, 90.0];

    #[test]
    fn a_synthetic_study_with_the_papers_trends_is_reproduced() {
        let mut rows = Vec::new();
        for r in [1.25, 1.5, 1.75, 2.0] {
            let crit = 26.5 - 8.0 * (r - 1.25) + 4.0 * (r - 1.25) * (r - 1.25);
            for t in THETA {
                // V shape: the minimum falls with R, the maximum at 90° rises with R.
                let ucs = 180.0 - 20.0 * r + 0.04 * (t - crit) * (t - crit) * (0.5 + r / 2.0);
                let n = 300 + (4.0 * (t - crit).abs()) as usize;
                let intra = (n as f64 * (0.6 + 0.35 * t / 90.0)) as usize;
                rows.push(case(
                    r,
                    t,
                    ucs,
                    cracks(intra, n - intra, 90.0),
                    0.002 + t * 1e-5,
                ));
            }
        }
        // Biaxial peaks of a model with φ = 42°: 45° − φ/2 = 24°, within 5° of every critical angle.
        let phi = 42f64.to_radians();
        let n = (1.0 + phi.sin()) / (1.0 - phi.sin());
        let biax = [5e6, 10e6, 20e6]
            .map(|s3| crate::protocol::biaxial::BiaxialSummary {
                confining_stress: s3,
                peak_axial_stress: 180e6 + n * s3,
                peak_strain: 0.003,
                stop: StopReason::PostPeak,
                steps: 1,
            })
            .to_vec();
        let v = verdicts(&evaluate(
            &fit(rows, biax),
            &Evidence {
                calibration_converged: true,
                calibrated: [69e9, 0.26, 200e6, 7.4e6],
            },
        ));
        for id in [
            "T1", "T2", "T3", "T4", "T5", "T6", "T7", "T8", "T9", "T13", "T14",
        ] {
            assert_eq!(v[id], Verdict::Reproduced, "{id}: {v:?}");
        }
    }

    #[test]
    fn an_extreme_elsewhere_counts_only_beyond_twice_the_combined_sd() {
        let near = [(0.0, 10.0, 1.0), (45.0, 12.0, 1.0), (90.0, 11.0, 1.0)];
        assert_eq!(extreme_at(&near, 90.0, 1.0), Side::Unresolved, "1 < 2√2");
        let far = [(0.0, 10.0, 1.0), (45.0, 15.0, 1.0), (90.0, 11.0, 1.0)];
        assert_eq!(extreme_at(&far, 90.0, 1.0), Side::Differs, "4 > 2√2");
        assert_eq!(extreme_at(&far, 45.0, 1.0), Side::Agrees);
        assert_eq!(extreme_at(&far, 0.0, -1.0), Side::Agrees);
        let one = [(0.0, 10.0, 0.0), (45.0, 11.0, 0.0), (90.0, 10.5, 0.0)];
        assert_eq!(
            extreme_at(&one, 90.0, 1.0),
            Side::Differs,
            "one replica: every difference counts"
        );
    }

    #[test]
    fn a_slope_counts_beyond_twice_its_error_and_a_flat_one_contradicts_a_rise() {
        let fit = |slope, slope_se| {
            Some(LinearFit {
                slope,
                intercept: 0.0,
                r2: 1.0,
                slope_se,
            })
        };
        assert_eq!(slope_side(fit(1.0, Some(0.4)), 1.0), Side::Agrees);
        assert_eq!(slope_side(fit(1.0, Some(0.6)), 1.0), Side::Unresolved);
        assert_eq!(slope_side(fit(0.0, Some(0.0)), 1.0), Side::Differs);
        assert_eq!(slope_side(fit(-1.0, Some(0.4)), 1.0), Side::Differs);
        assert_eq!(slope_side(fit(-1.0, Some(0.4)), -1.0), Side::Agrees);
        assert_eq!(slope_side(fit(1.0, None), 1.0), Side::Unresolved);
    }

    #[test]
    fn the_crack_trends_read_every_replica_of_the_largest_aspect_ratio() {
        // Three replicas at R = 2 with a V-shaped UCS (minimum at 25°); crack counts grow away
        // from it, highest at 90° on average; replica 0 alone has its most cracks at 45°.
        let mut rows = Vec::new();
        for k in 0..3u32 {
            for t in THETA {
                let ucs = 100.0 + 0.02 * (t - 25.0) * (t - 25.0) + f64::from(k);
                let extra = if k == 0 && t == 45.0 { 500 } else { 0 };
                let n = 300 + (4.0 * (t - 25.0).abs()) as usize + extra + 5 * k as usize;
                rows.push(CaseRow {
                    replica: k,
                    ..case(2.0, t, ucs, cracks(n / 2, n - n / 2, 90.0), 0.002)
                });
            }
        }
        let ev = Evidence {
            calibration_converged: true,
            calibrated: [69e9, 0.26, 200e6, 7.4e6],
        };
        let t8 = &evaluate(&fit(rows.clone(), Vec::new()), &ev)[7];
        assert_eq!(t8.id, "T8");
        assert_eq!(t8.verdict, Verdict::Reproduced, "{t8:?}");
        assert!(t8.measured.contains("90°: 565 ± 5"), "{}", t8.measured);
        assert!(!t8.measured.contains("boundary minimum"), "{}", t8.measured);
        let only0: Vec<CaseRow> = rows.into_iter().filter(|c| c.replica == 0).collect();
        let t8 = &evaluate(&fit(only0, Vec::new()), &ev)[7];
        assert_eq!(t8.verdict, Verdict::Partly, "replica 0 alone: {t8:?}");
    }

    #[test]
    fn t8_says_when_its_critical_angle_is_an_end_of_the_swept_range() {
        // UCS and crack counts both rise with θ: θc is 0°, the fewest cracks are at 0°, and the
        // agreement rests on that end rather than on an interior minimum.
        let mut rows = Vec::new();
        for k in 0..3u32 {
            for t in THETA {
                let n = 300 + (4.0 * t) as usize + 5 * k as usize;
                rows.push(CaseRow {
                    replica: k,
                    ..case(
                        2.0,
                        t,
                        60.0 + 0.4 * t,
                        cracks(n / 2, n - n / 2, 90.0),
                        0.002,
                    )
                });
            }
        }
        let ev = Evidence {
            calibration_converged: true,
            calibrated: [69e9, 0.26, 200e6, 7.4e6],
        };
        let t8 = &evaluate(&fit(rows, Vec::new()), &ev)[7];
        assert!(
            t8.measured
                .contains("(θc 0.0°; θc is an end of the swept range"),
            "{}",
            t8.measured
        );
    }

    #[test]
    fn a_synthetic_study_without_them_is_not_reproduced() {
        let mut rows = Vec::new();
        for r in [1.25, 1.5, 1.75, 2.0] {
            for t in THETA {
                // UCS falls monotonically with θ and with R everywhere; inter-granular cracks dominate.
                let ucs = 250.0 - t - 30.0 * r;
                rows.push(case(r, t, ucs, cracks(100, 300, 0.0), 0.002));
            }
        }
        let v = verdicts(&evaluate(
            &fit(rows, Vec::new()),
            &Evidence {
                calibration_converged: false,
                calibrated: [30e9, 0.5, 60e6, 11e6],
            },
        ));
        for id in ["T1", "T2", "T4", "T9", "T14"] {
            assert_eq!(v[id], Verdict::NotReproduced, "{id}: {v:?}");
        }
        assert_ne!(v["T11"], Verdict::Reproduced);
        assert_eq!(
            v["T7"],
            Verdict::NotTested,
            "no biaxial tests: no friction angle"
        );
    }
}
