//! Verification of the paper's published trends (study.md §3, T1–T14) against measured results.
//!
//! Each check states its measure and tolerance. With replicas, a difference counts only when it is
//! larger than twice the combined standard deviation of the two values compared; with a single
//! replica the scatter is unknown and every difference counts (the table says so).

use crate::analysis::fit::{LinearFit, linear};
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
    /// The largest aspect ratio's replica-0 tests by θ (T8–T13), when there are three or more.
    largest: Option<Vec<&'a CaseRow>>,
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
        let mut cases: Vec<_> = fit
            .cases
            .iter()
            .filter(|c| c.aspect_ratio == rmax && c.replica == 0)
            .collect();
        cases.sort_by(|a, b| a.orientation_deg.total_cmp(&b.orientation_deg));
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
            largest: (cases.len() >= 3).then_some(cases),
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
    let ok2 = large.iter().filter(|p| p.ucs_max.1 == 90.0).count();
    let verdict = if large.is_empty() {
        Verdict::NotTested
    } else if ok2 == large.len() {
        Verdict::Reproduced
    } else if ok2 > 0 {
        Verdict::Partly
    } else {
        Verdict::NotReproduced
    };
    row(
        "T2",
        "the maximum UCS is at θ = 90° for R = 1.75 and 2.0",
        "UCS_max at 90°",
        m2.join("; "),
        "argmax θ = 90°",
        verdict,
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
    let mut good = 0;
    let mut tested = 0;
    let mut m5 = Vec::new();
    for (t, l) in &i.fit.ucs_vs_r {
        if let Some(l) = l {
            let want = if *t < 30.0 {
                -1.0
            } else if *t > 60.0 {
                1.0
            } else {
                0.0
            };
            if want != 0.0 {
                tested += 1;
                good += (l.slope * want > 0.0) as usize;
                m5.push(format!("θ {t}°: {} MPa/R", mpa(l.slope)));
            }
        }
    }
    let verdict = if tested == 0 {
        Verdict::NotTested
    } else if good == tested {
        Verdict::Reproduced
    } else if good > 0 {
        Verdict::Partly
    } else {
        Verdict::NotReproduced
    };
    row(
        "T5",
        "θ < 30°: UCS declines with R; θ > 60°: UCS rises with R",
        "signs − / +",
        if m5.is_empty() {
            "needs two or more aspect ratios".into()
        } else {
            m5.join("; ")
        },
        "sign of the linear slope vs R",
        verdict,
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

/// T8: crack count vs θ (largest R).
fn t8(i: &Inputs) -> TrendRow {
    let Some(cases) = &i.largest else {
        return needs_orientations("T8", "crack count vs θ");
    };
    let total = |c: &&&crate::analysis::sweep::CaseRow| c.classification.at_stop.total();
    let lo = cases
        .iter()
        .min_by_key(total)
        .map(|c| c.orientation_deg)
        .unwrap_or(f64::NAN);
    let hi = cases
        .iter()
        .max_by_key(total)
        .map(|c| c.orientation_deg)
        .unwrap_or(f64::NAN);
    let near = i.crit_max.is_some_and(|c| (lo - c).abs() <= 10.0);
    let verdict = match (near, hi == 90.0) {
        (true, true) => Verdict::Reproduced,
        (false, false) => Verdict::NotReproduced,
        _ => Verdict::Partly,
    };
    row(
        "T8",
        "crack count lowest near the critical angle, highest at θ = 90°",
        "min near θc, max at 90°",
        format!(
            "fewest at {lo}°, most at {hi}° (θc {})",
            i.crit_max.map(|c| format!("{c:.1}°")).unwrap_or("–".into())
        ),
        "argmin within 10° of θc; argmax at 90°",
        verdict,
    )
}

/// T9: intra-granular share vs θ.
fn t9(i: &Inputs) -> TrendRow {
    let Some(cases) = &i.largest else {
        return needs_orientations("T9", "intra-granular share");
    };
    let shares: Vec<(f64, f64)> = cases
        .iter()
        .map(|c| (c.orientation_deg, c.classification.at_stop.intra_share()))
        .collect();
    let slope = linear(
        &shares.iter().map(|s| s.0).collect::<Vec<_>>(),
        &shares.iter().map(|s| s.1).collect::<Vec<_>>(),
    )
    .map(|l| l.slope)
    .unwrap_or(f64::NAN);
    let dominant = shares.iter().all(|s| s.1 > 0.5);
    let at90 = shares.iter().find(|s| s.0 == 90.0).map(|s| s.1);
    let parts = [dominant, slope > 0.0, at90.is_some_and(|v| v > 0.9)];
    let n = parts.iter().filter(|&&b| b).count();
    let verdict = match n {
        3 => Verdict::Reproduced,
        0 => Verdict::NotReproduced,
        _ => Verdict::Partly,
    };
    row(
        "T9",
        "intra-granular cracks dominate; their share rises with θ and exceeds 90 % at θ = 90°",
        "> 90 % at 90°",
        format!(
            "intra share {}; slope {:+.2} %/°",
            shares
                .iter()
                .map(|s| format!("{}°: {:.0} %", s.0, 100.0 * s.1))
                .collect::<Vec<_>>()
                .join(", "),
            100.0 * slope
        ),
        "share > 50 % everywhere, linear slope > 0, > 90 % at 90°",
        verdict,
    )
}

/// T10: intra-granular share of the shear cracks vs θ.
fn t10(i: &Inputs) -> TrendRow {
    let Some(cases) = &i.largest else {
        return needs_orientations("T10", "intra share of shear");
    };
    let shear: usize = cases.iter().map(|c| c.classification.at_stop.shear()).sum();
    let (measured, verdict) = if shear < 10 * cases.len() {
        (
            format!("{shear} shear cracks in all: too few to form shares"),
            Verdict::NotTested,
        )
    } else {
        let pts: Vec<(f64, f64)> = cases
            .iter()
            .map(|c| {
                (
                    c.orientation_deg,
                    c.classification.at_stop.intra_share_of_shear(),
                )
            })
            .filter(|p| p.1.is_finite())
            .collect();
        let l = linear(
            &pts.iter().map(|p| p.0).collect::<Vec<_>>(),
            &pts.iter().map(|p| p.1).collect::<Vec<_>>(),
        );
        let s = l.map(|l| l.slope).unwrap_or(f64::NAN);
        (
            format!("slope {:+.3} %/°", 100.0 * s),
            if s > 0.0 {
                Verdict::Reproduced
            } else {
                Verdict::NotReproduced
            },
        )
    };
    row(
        "T10",
        "the intra-granular share of shear cracks rises with θ",
        "rising",
        measured,
        "linear slope of the share vs θ > 0 (needs ≥ 10 shear cracks per case)",
        verdict,
    )
}

/// T11: crack orientation.
fn t11(i: &Inputs) -> TrendRow {
    let Some(cases) = &i.largest else {
        return needs_orientations("T11", "crack orientation");
    };
    let paper_dom = [
        (0.0, 45.0),
        (10.0, 65.0),
        (45.0, 55.0),
        (60.0, 55.0),
        (90.0, 35.0),
    ];
    let doms: Vec<(f64, Option<f64>)> = cases
        .iter()
        .map(|c| (c.orientation_deg, c.classification.dominant_deg))
        .collect();
    let aligned = doms
        .iter()
        .filter(|d| d.1.is_some_and(|v| (v - 90.0).abs() <= 20.0))
        .count();
    let matched = paper_dom
        .iter()
        .filter(|(t, p)| {
            doms.iter()
                .any(|d| d.0 == *t && d.1.is_some_and(|v| (v - p).abs() <= 10.0))
        })
        .count();
    let verdict = if aligned == doms.len() && matched >= 3 {
        Verdict::Reproduced
    } else if aligned == doms.len() || matched > 0 {
        Verdict::Partly
    } else {
        Verdict::NotReproduced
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
                    d.1.map(|v| format!("{v:.0}°")).unwrap_or("–".into())
                )
            })
            .collect::<Vec<_>>()
            .join(", "),
        "peak within 20° of 90° for alignment; the paper's dominant directions within 10°",
        verdict,
    )
}

/// T12: failure mode.
fn t12(i: &Inputs) -> TrendRow {
    let Some(cases) = &i.largest else {
        return needs_orientations("T12", "failure mode");
    };
    let axial: Vec<f64> = cases
        .iter()
        .map(|c| {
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
        })
        .collect();
    let splitting = axial.iter().all(|&s| s > 0.4);
    row(
        "T12",
        "failure by axial splitting; for θ > 60° an X-shaped crack pattern",
        "axial splitting; X pattern",
        format!(
            "share of cracks within 60–120°: {} (uniform: 33 %); X pattern not measured",
            axial
                .iter()
                .map(|s| format!("{:.0} %", 100.0 * s))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        "> 40 % of cracks within 30° of the loading axis",
        if splitting {
            Verdict::Partly
        } else {
            Verdict::NotReproduced
        },
    )
}

/// T13: stress–strain shape.
fn t13(i: &Inputs) -> TrendRow {
    let Some(cases) = &i.largest else {
        return needs_orientations("T13", "stress–strain shape");
    };
    let post = cases
        .iter()
        .all(|c| c.ucs.stop == crate::protocol::StopReason::PostPeak);
    let strains: Vec<f64> = cases.iter().map(|c| c.ucs.peak_strain).collect();
    let (smin, smax) = strains
        .iter()
        .fold((f64::INFINITY, 0.0f64), |a, &s| (a.0.min(s), a.1.max(s)));
    let varies = smax / smin > 1.1;
    row(
        "T13",
        "stress–strain rises almost linearly to a peak, then softens; peak strain varies with θ",
        "peak strain varies with θ",
        format!(
            "post-peak softening in {} of {} tests; peak strain {:.3}–{:.3} %",
            cases
                .iter()
                .filter(|c| c.ucs.stop == crate::protocol::StopReason::PostPeak)
                .count(),
            cases.len(),
            100.0 * smin,
            100.0 * smax
        ),
        "every test reaches the 70 % post-peak stop; max/min peak strain > 1.1",
        match (post, varies) {
            (true, true) => Verdict::Reproduced,
            (false, false) => Verdict::NotReproduced,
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
