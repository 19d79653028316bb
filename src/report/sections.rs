//! The values of each section of the report template, from typed results (no cache access: the
//! report stage gathers what these read). Numbers are formatted here, once, with the digits the
//! report prints.

use crate::analysis::sweep::FitResult;
use crate::analysis::trends::{Evidence, evaluate};
use crate::calibration::{Calibrated, Measured, table2};
use crate::config::{Calibration as Targets, Study};
use crate::export::{names, vtk};
use crate::geometry::balance::BALANCE_TOLERANCE;
use crate::geometry::mtm::TransformStats;
use crate::packing::assemble::AssemblyStats;
use crate::protocol::rate::RateCheckResult;
use serde_json::json;
use std::collections::{BTreeMap, BTreeSet};

fn f(v: f64, d: usize) -> String {
    if v.is_finite() {
        format!("{v:.d$}")
    } else {
        "–".into()
    }
}

/// Table 2 as rows: property, target ± tolerance, the paper's PFC value, ours, verdict.
fn table2(m: &Measured, t: &Targets) -> Vec<serde_json::Value> {
    table2::rows(m, t)
        .iter()
        .map(|r| {
            json!({
                "name": r.property,
                "target": format!("{} ± {}", f(r.target, r.target_digits.0), f(r.tolerance, r.target_digits.1)),
                "paper": r.paper,
                "ours": f(r.ours, r.our_digits),
                "verdict": r.verdict(),
            })
        })
        .collect()
}

/// "a–b" over the calibration iterations with a finite UCS/σt.
fn strength_ratio_range(trace: &[crate::calibration::Step]) -> String {
    let r: Vec<f64> = trace
        .iter()
        .map(|s| s.measured.ucs / s.measured.tensile_strength)
        .filter(|r| r.is_finite())
        .collect();
    let (lo, hi) = r
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    if r.is_empty() {
        "not measured".into()
    } else {
        format!("{lo:.1}–{hi:.1}")
    }
}

/// Which probed parameters the calibration froze, as a sentence.
fn frozen_text(cal: &Calibrated) -> String {
    let frozen: Vec<&str> = cal
        .sensitivities
        .iter()
        .filter(|x| x.frozen)
        .map(|x| x.parameter.name())
        .collect();
    if frozen.is_empty() {
        "No probed parameter was frozen.".to_string()
    } else {
        format!(
            "Frozen (no measured effect beyond twice the scatter): {}.",
            frozen.join(", ")
        )
    }
}

/// The study's specimens and the resolution of its calibration specimen (`iso`, holding `grains`
/// grains): balls per grain, the flat-joint share of bonds.
pub fn study(s: &Study, iso: &AssemblyStats, grains: usize) -> serde_json::Value {
    let bonds = iso.flat_joints + iso.smooth_joints;
    json!({
        "name": s.name, "replicas": s.replicas,
        "ucs_width_mm": f(s.specimen.ucs_width * 1e3, 0), "ucs_height_mm": f(s.specimen.ucs_height * 1e3, 0),
        "brazilian_diameter_mm": f(s.specimen.brazilian_diameter * 1e3, 0),
        "minerals": s.minerals.iter().map(|m| format!("{} {:.0} %", m.name, 100.0 * m.area_fraction)).collect::<Vec<_>>().join(", "),
        "radius_min_mm": f(s.particles.radius_min * 1e3, 3), "radius_max_mm": f(s.particles.radius_max() * 1e3, 3),
        "porosity": s.particles.porosity, "gap_ratio": s.particles.installation_gap_ratio,
        "window_steps": crate::protocol::platens::window_steps(&s.loading),
        "balls": iso.balls, "grains": grains,
        "balls_per_grain": f(iso.balls as f64 / grains.max(1) as f64, 1),
        "flat_joint_percent": f(100.0 * iso.flat_joints as f64 / bonds.max(1) as f64, 0),
        "resolution_limited": s.particles.resolution_limited,
    })
}

/// Mineral balance over the study's own specimens (`own`: their transform stats): most grains
/// relabelled, worst relative deviation of a mineral fraction inside either outline before and
/// after.
pub fn balance<'a>(
    s: &Study,
    own: impl IntoIterator<Item = &'a TransformStats>,
) -> serde_json::Value {
    let targets: Vec<f64> = s.minerals.iter().map(|m| m.area_fraction).collect();
    let worst = |f: &[f64]| {
        f.iter()
            .zip(&targets)
            .map(|(x, t)| (x / t - 1.0).abs())
            .fold(0.0, f64::max)
    };
    let (mut relabelled, mut before, mut after) = (0usize, 0.0f64, 0.0f64);
    for st in own {
        relabelled = relabelled.max(st.relabelled_grains);
        before = st
            .unbalanced_fractions
            .iter()
            .map(|f| worst(f))
            .fold(before, f64::max);
        after = [&st.ucs_fractions, &st.brazilian_fractions]
            .into_iter()
            .map(|f| worst(f))
            .fold(after, f64::max);
    }
    json!({
        "tolerance_percent": f(100.0 * BALANCE_TOLERANCE, 0), "max_relabelled": relabelled,
        "before_percent": f(100.0 * before, 1), "after_percent": f(100.0 * after, 1),
    })
}

/// The calibration: its verdict, multipliers, strength ratio and Table 2.
pub fn calibration(s: &Study, cal: &Calibrated) -> serde_json::Value {
    let m = cal.multipliers;
    json!({
        "verdict": if cal.converged { "The calibration reached every Table 2 tolerance.".to_string() } else { format!("The calibration did not reach: {}.", cal.unmet.join("; ")) },
        "chosen": cal.chosen, "max_iterations": s.calibration.max_iterations, "evaluations": cal.trace.len(),
        "modulus": f(m.modulus, 3), "kratio": f(m.kratio, 3), "tensile": f(m.tensile, 3), "cohesion": f(m.cohesion, 3),
        "slit": f(m.slit, 3), "boundary_strength": f(m.boundary_strength, 3),
        "frozen": frozen_text(cal),
        "explanation": cal.explanation,
        "ratio_range": strength_ratio_range(&cal.trace),
        "ratio_target": f(s.calibration.ucs / s.calibration.tensile_strength, 1),
        "ratio": f(cal.ucs.peak_stress / cal.brazilian.tensile_strength, 1),
        "e_gpa": f(cal.ucs.young_modulus * 1e-9, 2), "nu": f(cal.ucs.poisson_ratio, 3),
        "ucs_mpa": f(cal.ucs.peak_stress * 1e-6, 1), "st_mpa": f(cal.brazilian.tensile_strength * 1e-6, 2),
        "table2": table2(&cal.measured(), &s.calibration),
    })
}

/// The verification table: one row per published trend.
pub fn trends(fit: &FitResult, cal: &Calibrated) -> Vec<serde_json::Value> {
    evaluate(fit, &Evidence::of(cal))
        .into_iter()
        .map(|t| json!({"id": t.id, "claim": t.claim, "paper": t.paper, "measured": t.measured, "tolerance": t.tolerance, "verdict": t.verdict.label()}))
        .collect()
}

/// The paired rate check and what its verdict means for the strengths.
pub fn rate(s: &Study, rate: &RateCheckResult) -> serde_json::Value {
    json!({
        "velocity": rate.velocity, "damping": s.loading.local_damping, "n": rate.pairs.len(),
        "mean_percent": format!("{:+.1}", 100.0 * rate.mean_change),
        "se_percent": f(100.0 * rate.standard_error, 1),
        "verdict": if rate.quasi_static { "quasi-static: below 2 %" } else { "not quasi-static: 2 % or more" },
        "caveat": match (rate.quasi_static, rate.decided, rate.mean_change > 0.0) {
            (true, true, _) => "",
            (true, false, _) => " The standard error is still above 1.5 % after the last pair, so the rule cannot decide: compare the strengths below only with tests run at the same velocity and resolution.",
            (false, _, true) => " The faster tests were the stronger ones on average, so the strengths below include a loading-rate effect: they exceed the quasi-static strengths of this model and compare only with tests run at the same velocity and resolution.",
            (false, _, false) => " The slower tests were the stronger ones on average, so the study's velocity does not overstate the strengths below; compare them only with tests run at the same velocity and resolution.",
        },
    })
}

/// The sweep's extremes and critical angle per aspect ratio, and the biaxial envelope.
pub fn results(fit: &FitResult) -> serde_json::Value {
    let per_r: Vec<serde_json::Value> = fit
        .per_aspect_ratio
        .iter()
        .map(|p| json!({
            "aspect_ratio": p.aspect_ratio,
            "ucs_min_mpa": f(p.ucs_min.0 * 1e-6, 1), "ucs_min_deg": p.ucs_min.1,
            "ucs_max_mpa": f(p.ucs_max.0 * 1e-6, 1), "ucs_max_deg": p.ucs_max.1,
            "critical_deg": p.critical_angle_deg.map(|c| format!("{c:.1}°")).unwrap_or("–".into()),
        }))
        .collect();
    json!({
        "per_r": per_r,
        "envelope": match (fit.friction_angle_deg, fit.cohesion, &fit.envelope) {
            (Some(phi), Some(c), Some(l)) => format!(
                "φ = {phi:.1}°, c = {:.1} MPa (σc = {:.1} MPa, N = {:.2}, r² = {:.3}), so 45° − φ/2 = {:.1}°.",
                c * 1e-6, l.intercept * 1e-6, l.slope, l.r2, 45.0 - 0.5 * phi
            ),
            _ => "the envelope gives no friction angle (slope N ≤ 1, or fewer than two tests went past their peak).".to_string(),
        },
        "biaxial": fit.biaxial.iter().map(|b| {
            let peaked = b.stop == crate::protocol::StopReason::PostPeak;
            json!({
                "s3": f(b.confining_stress * 1e-6, 1), "s1": f(b.peak_axial_stress * 1e-6, 1), "strain": f(100.0 * b.peak_strain, 3),
                "stop": if peaked { "past the peak" } else { "on the strain limit (no peak)" },
                "fitted": if peaked { "yes" } else { "no" },
            })
        }).collect::<Vec<_>>(),
    })
}

/// Markdown links to those of the given files that exist in one folder, joined by " · ".
struct Links<'a> {
    dir: &'a str,
    files: BTreeSet<&'a str>,
}

impl Links<'_> {
    /// "–" when none of them exists.
    fn join(&self, pairs: &[(&str, String)]) -> String {
        let links: Vec<String> = pairs
            .iter()
            .filter(|(_, name)| self.files.contains(name.as_str()))
            .map(|(label, name)| format!("[{label}]({}/{name})", self.dir))
            .collect();
        if links.is_empty() {
            "–".to_string()
        } else {
            links.join(" · ")
        }
    }
}

/// Links to the figures stage's data files (`files`: its output names; `dir`: their folder as
/// the report sees it; `states`: the names of a UCS test's exported states, e.g. `peak.vtp`): one
/// row per UCS case with its load history, its VTK states, its time series and its grains, and
/// one row per other table or history.
pub fn raw_data<'a>(
    dir: &'a str,
    files: impl IntoIterator<Item = &'a str>,
    states: [&str; 2],
) -> serde_json::Value {
    let links = Links {
        dir,
        files: files.into_iter().filter(|n| !n.ends_with(".svg")).collect(),
    };
    let labels: Vec<&str> = links
        .files
        .iter()
        .filter_map(|n| names::label_of_history_csv(n))
        .collect();
    let mut used: BTreeSet<String> = BTreeSet::new();
    let cases: Vec<serde_json::Value> = labels
        .iter()
        .map(|c| case_row(&links, c, states, &mut used))
        .collect();
    // A series' states are reached through its .pvd files.
    let series_states = |n: &str| {
        labels
            .iter()
            .any(|c| n.starts_with(&names::ucs_file(c, "series_")))
    };
    let rest = links
        .files
        .iter()
        .filter(|n| !used.contains(**n) && !series_states(n));
    json!({"cases": cases, "others": other_rows(&links, rest)})
}

/// One UCS case's links; every file it links is added to `used`.
fn case_row(
    links: &Links,
    c: &str,
    states: [&str; 2],
    used: &mut BTreeSet<String>,
) -> serde_json::Value {
    let three = |label: &str, what: [String; 3]| {
        ["balls, joints", "cracks", "platens"]
            .into_iter()
            .zip(what)
            .map(|(part, file)| (part, names::ucs_file(label, &file)))
            .collect::<Vec<_>>()
    };
    let state = |s: &str| three(c, vtk::state_files(s));
    let cells = [
        vec![
            ("CSV", names::history_csv(c)),
            ("Parquet", names::history_parquet(c)),
        ],
        vec![("VTK", names::specimen_vtp(c))],
        state(states[0]),
        state(states[1]),
        three(c, names::SERIES_PVDS.map(String::from)),
        vec![
            ("DXF", names::grains_dxf(c)),
            ("text", names::grains_txt(c)),
        ],
    ];
    used.extend(cells.iter().flatten().map(|(_, n)| n.clone()));
    json!({
        "case": c, "history": links.join(&cells[0]), "initial": links.join(&cells[1]),
        "peak": links.join(&cells[2]), "stop": links.join(&cells[3]),
        "series": links.join(&cells[4]), "grains": links.join(&cells[5]),
    })
}

/// Every other file, one row per stem: the calibration's and the biaxial tests' histories, the
/// tables, the VTK codes.
fn other_rows<'a>(
    links: &Links,
    files: impl Iterator<Item = &'a &'a str>,
) -> Vec<serde_json::Value> {
    let mut by_stem: BTreeMap<&str, Vec<(&str, String)>> = BTreeMap::new();
    for n in files {
        let (stem, ext) = n.rsplit_once('.').unwrap_or((n, ""));
        let label = match ext {
            "csv" => "CSV",
            "parquet" => "Parquet",
            "json" => "JSON",
            "vtp" | "pvd" => "VTK",
            "dxf" => "DXF",
            _ => "text",
        };
        by_stem
            .entry(stem)
            .or_default()
            .push((label, n.to_string()));
    }
    by_stem
        .into_iter()
        .map(|(stem, v)| json!({"name": stem, "links": links.join(&v)}))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn raw_data_links_each_case_and_every_other_file_once_and_only_files_that_exist() {
        let files = [
            "history_ucs_R2.00-th000.csv",
            "history_ucs_R2.00-th000.parquet",
            "ucs_R2.00-th000_peak.vtp",
            "ucs_R2.00-th000_peak_cracks.vtp",
            "ucs_R2.00-th000_series.pvd",
            "ucs_R2.00-th000_series_00.vtp",
            "table_sweep.csv",
            "table_sweep.parquet",
            "fig12_ucs.svg",
        ];
        let v = raw_data("../f", files, ["peak.vtp", "stop.vtp"]);
        let case = &v["cases"][0];
        assert_eq!(v["cases"].as_array().unwrap().len(), 1);
        assert_eq!(
            case["history"],
            "[CSV](../f/history_ucs_R2.00-th000.csv) · [Parquet](../f/history_ucs_R2.00-th000.parquet)"
        );
        assert_eq!(
            case["peak"],
            "[balls, joints](../f/ucs_R2.00-th000_peak.vtp) · [cracks](../f/ucs_R2.00-th000_peak_cracks.vtp)"
        );
        assert_eq!(case["stop"], "–");
        assert_eq!(
            case["series"],
            "[balls, joints](../f/ucs_R2.00-th000_series.pvd)"
        );
        let others = v["others"].as_array().unwrap();
        assert_eq!(others.len(), 1, "{others:?}");
        assert_eq!(others[0]["name"], "table_sweep");
    }
}
