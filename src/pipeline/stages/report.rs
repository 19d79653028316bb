//! report: `report.md` and a self-contained `report.html` rendered from this run's results, plus
//! `timings.csv` and `timings.md` (wall times and git revision, per instance and per stage, kept
//! out of the report so that its bytes depend on the results only and `gbm2d report --check` can
//! compare them).

use crate::analysis::sweep::FitResult;
use crate::analysis::trends::{Evidence, evaluate};
use crate::calibration::Calibrated;
use crate::config::Study;
use crate::error::Result;
use crate::geometry::balance::BALANCE_TOLERANCE;
use crate::geometry::mtm::TransformStats;
use crate::pipeline::artifact::{CALIBRATED, FIT, MANIFEST, RATE_CHECK, TRANSFORM_STATS, files};
use crate::pipeline::cache::{Manifest, Outputs};
use crate::pipeline::key::hex_digest;
use crate::pipeline::stage::{Context, Stage, StageKind};
use crate::pipeline::{Instance, SpecimenKind};
use crate::protocol::rate::RateCheckResult;
use serde::{Deserialize, Serialize};
use serde_json::json;
use std::collections::BTreeMap;

/// The stage.
pub struct Report;

fn f(v: f64, d: usize) -> String {
    if v.is_finite() {
        format!("{v:.d$}")
    } else {
        "–".into()
    }
}

/// `v` with at most `d` decimals and no trailing zeros ("69", "5.8", "1.04").
fn short(v: f64, d: usize) -> String {
    let s = f(v, d);
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Table 2 as rows: property, target ± tolerance, the paper's PFC value, ours, verdict.
fn table2_rows(
    t: &crate::config::Calibration,
    cal: &crate::calibration::Calibrated,
) -> Vec<serde_json::Value> {
    let rows = [
        (
            "E (GPa)",
            1e-9,
            t.young_modulus,
            t.young_modulus_tolerance,
            "69.84",
            cal.ucs.young_modulus,
            2,
        ),
        (
            "ν (-)",
            1.0,
            t.poisson_ratio,
            t.poisson_ratio_tolerance,
            "0.25",
            cal.ucs.poisson_ratio,
            3,
        ),
        (
            "UCS (MPa)",
            1e-6,
            t.ucs,
            t.ucs_tolerance,
            "199.08",
            cal.ucs.peak_stress,
            1,
        ),
        (
            "σt (MPa)",
            1e-6,
            t.tensile_strength,
            t.tensile_strength_tolerance,
            "7.43",
            cal.brazilian.tensile_strength,
            2,
        ),
    ];
    rows.iter()
        .map(|&(name, scale, target, tol, paper, ours, digits)| {
            json!({
                "name": name,
                "target": format!("{} ± {}", short(target * scale, 3), short(tol * scale, 3)),
                "paper": paper,
                "ours": f(ours * scale, digits),
                "verdict": if (ours - target).abs() <= tol { "within ±" } else { "outside ±" },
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

/// The wall times of the instances the report lists, per stage, as Markdown: what the run cost and
/// with which build (kept beside the report, not in it, so the report's bytes depend on the
/// results only).
fn timing_summary(
    study: &str,
    per_stage: &BTreeMap<StageKind, (usize, f64)>,
    revisions: &std::collections::BTreeSet<String>,
) -> String {
    let mut s = format!(
        "# Wall times of study `{study}`\n\nEach instance's wall time when it was computed \
         (a cached instance keeps the time of the run that computed it), summed per stage; \
         computed by {}.\n\n| stage | instances | wall time (s) |\n|---|---|---|\n",
        revisions.iter().cloned().collect::<Vec<_>>().join("; ")
    );
    for (stage, (n, t)) in per_stage {
        s.push_str(&format!("| {} | {n} | {t:.1} |\n", stage.name()));
    }
    let (n, t) = per_stage
        .values()
        .fold((0, 0.0), |a, &(n, t)| (a.0 + n, a.1 + t));
    s.push_str(&format!(
        "| all | {n} | {t:.1} |\n\nStages of one level of the plan run side by side, so the \
         run's elapsed time is shorter than the sum; the per-instance times are in `timings.csv`.\n"
    ));
    s
}

/// Digest of the study as validated (SI values, canonical JSON).
pub fn study_digest(study: &Study) -> String {
    hex_digest(
        &serde_json::to_vec(&serde_json::to_value(study).expect("studies serialize"))
            .expect("values serialize"),
    )
}

/// What the stage reads: the whole study (it prints the study's digest) and its template.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Params {
    /// The study as validated.
    pub study: Study,
    /// sha256 of the report template.
    pub template_sha256: String,
    /// The tool version the report prints (so a new version re-renders it; no other stage's key
    /// holds the tool version, see the cache doc).
    pub tool_version: String,
}

impl Stage for Report {
    const NAME: &'static str = "report";
    const VERSION: u32 = 16;

    type Params = Params;

    fn params(study: &Study, _: &Instance) -> Params {
        Params {
            study: study.clone(),
            template_sha256: hex_digest(crate::report::TEMPLATE.as_bytes()),
            tool_version: env!("CARGO_PKG_VERSION").to_string(),
        }
    }

    fn run(p: &Params, ctx: &Context) -> Result<Outputs> {
        let s = &p.study;
        let cal: Calibrated = ctx.load(ctx.input(StageKind::Calibrate)?, &CALIBRATED)?;
        let rate: RateCheckResult = ctx.load(ctx.input(StageKind::RateCheck)?, &RATE_CHECK)?;
        let fit: FitResult = ctx.load(ctx.input(StageKind::Fit)?, &FIT)?;
        let figures = figures_section(s, ctx)?;
        let runs = runs_section(s, ctx)?;
        let trends: Vec<serde_json::Value> = evaluate(&fit, &Evidence::of(&cal))
            .into_iter()
            .map(|t| json!({"id": t.id, "claim": t.claim, "paper": t.paper, "measured": t.measured, "tolerance": t.tolerance, "verdict": t.verdict.label()}))
            .collect();
        let context = json!({
            "study": study_section(s, ctx)?,
            "balance": balance_section(s, ctx)?,
            "calibration": calibration_section(s, &cal),
            "rate": rate_section(s, &rate),
            "results": results_section(&fit),
            "trends": trends,
            "figures": figures.paths,
            "provenance": {
                "tool_version": p.tool_version, "study_digest": study_digest(s),
                "figures": figures.rows, "instances": runs.instances,
            },
        });
        let md = crate::report::markdown(crate::report::TEMPLATE, &context)?;
        let html = crate::report::html(&format!("gbm2d report: {}", s.name), &md, &figures.svgs);
        Ok(Outputs::from([
            (files::REPORT_MD.to_string(), md.into_bytes()),
            (files::REPORT_HTML.to_string(), html.into_bytes()),
            (files::TIMINGS_CSV.to_string(), runs.timings.into_bytes()),
            (files::TIMINGS_MD.to_string(), runs.timings_md.into_bytes()),
        ]))
    }
}

/// The figures stage's SVGs: their paths from the report, their text (inlined in the HTML) and
/// their digests (the provenance table).
struct FigureSection {
    paths: BTreeMap<String, String>,
    svgs: BTreeMap<String, String>,
    rows: Vec<serde_json::Value>,
}

fn figures_section(s: &Study, ctx: &Context) -> Result<FigureSection> {
    let figures = ctx.input(StageKind::Figures)?;
    let manifest: Manifest = ctx.load(figures, &MANIFEST)?;
    let rel = format!("../../figures/{}", s.name);
    let mut section = FigureSection {
        paths: BTreeMap::new(),
        svgs: BTreeMap::new(),
        rows: Vec::new(),
    };
    for (name, digest) in &manifest.outputs {
        if let Some(stem) = name.strip_suffix(".svg") {
            section
                .paths
                .insert(stem.to_string(), format!("{rel}/{name}"));
            section.svgs.insert(
                name.clone(),
                String::from_utf8_lossy(&ctx.read(figures, name)?).into_owned(),
            );
            section.rows.push(json!({"name": name, "sha256": digest}));
        }
    }
    Ok(section)
}

/// Every upstream instance's key (provenance) and wall time (the timing files).
struct RunsSection {
    instances: Vec<serde_json::Value>,
    timings: String,
    timings_md: String,
}

fn runs_section(s: &Study, ctx: &Context) -> Result<RunsSection> {
    let mut instances = Vec::new();
    let mut timings = String::from("instance,key,wall_seconds,tool_version,git_revision\n");
    let mut per_stage: BTreeMap<StageKind, (usize, f64)> = BTreeMap::new();
    let mut revisions = std::collections::BTreeSet::new();
    for i in &ctx.inputs {
        let m: Manifest = ctx.load(i, &MANIFEST)?;
        instances.push(json!({"id": i.instance.id, "key": m.key}));
        let t = per_stage.entry(i.instance.stage).or_default();
        *t = (t.0 + 1, t.1 + m.wall_seconds);
        revisions.insert(format!(
            "gbm2d {} at git revision {}",
            m.tool_version,
            m.git_revision.as_deref().unwrap_or("unknown")
        ));
        timings.push_str(&format!(
            "{},{},{:.3},{},{}\n",
            i.instance.id,
            m.key,
            m.wall_seconds,
            m.tool_version,
            m.git_revision.as_deref().unwrap_or("unknown")
        ));
    }
    Ok(RunsSection {
        instances,
        timings,
        timings_md: timing_summary(&s.name, &per_stage, &revisions),
    })
}

/// The study's specimens and the resolution of its calibration specimen (balls per grain, the
/// flat-joint share of bonds).
fn study_section(s: &Study, ctx: &Context) -> Result<serde_json::Value> {
    let iso = ctx.calibration_specimen(SpecimenKind::Ucs)?;
    let grains = iso
        .grain
        .iter()
        .collect::<std::collections::BTreeSet<_>>()
        .len();
    let bonds = iso.stats.flat_joints + iso.stats.smooth_joints;
    Ok(json!({
        "name": s.name, "replicas": s.replicas,
        "ucs_width_mm": f(s.specimen.ucs_width * 1e3, 0), "ucs_height_mm": f(s.specimen.ucs_height * 1e3, 0),
        "brazilian_diameter_mm": f(s.specimen.brazilian_diameter * 1e3, 0),
        "minerals": s.minerals.iter().map(|m| format!("{} {:.0} %", m.name, 100.0 * m.area_fraction)).collect::<Vec<_>>().join(", "),
        "radius_min_mm": f(s.particles.radius_min * 1e3, 3), "radius_max_mm": f(s.particles.radius_max() * 1e3, 3),
        "porosity": s.particles.porosity, "gap_ratio": s.particles.installation_gap_ratio,
        "window_steps": crate::protocol::platens::window_steps(&s.loading),
        "balls": iso.stats.balls, "grains": grains,
        "balls_per_grain": f(iso.stats.balls as f64 / grains.max(1) as f64, 1),
        "flat_joint_percent": f(100.0 * iso.stats.flat_joints as f64 / bonds.max(1) as f64, 0),
        "resolution_limited": s.particles.resolution_limited,
    }))
}

/// Mineral balance over the study's own specimens (replicas past them exist only for the rate
/// check's pairs): most grains relabelled, worst relative deviation of a mineral fraction inside
/// either outline before and after.
fn balance_section(s: &Study, ctx: &Context) -> Result<serde_json::Value> {
    let targets: Vec<f64> = s.minerals.iter().map(|m| m.area_fraction).collect();
    let worst = |f: &[f64]| {
        f.iter()
            .zip(&targets)
            .map(|(x, t)| (x / t - 1.0).abs())
            .fold(0.0, f64::max)
    };
    let (mut relabelled, mut before, mut after) = (0usize, 0.0f64, 0.0f64);
    let own = ctx
        .inputs_of(StageKind::Transform)
        .filter(|i| i.instance.replica.is_none_or(|r| r < s.replicas));
    for i in own {
        let st: TransformStats = ctx.load(i, &TRANSFORM_STATS)?;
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
    Ok(json!({
        "tolerance_percent": f(100.0 * BALANCE_TOLERANCE, 0), "max_relabelled": relabelled,
        "before_percent": f(100.0 * before, 1), "after_percent": f(100.0 * after, 1),
    }))
}

/// The calibration: its verdict, multipliers, strength ratio and Table 2.
fn calibration_section(s: &Study, cal: &Calibrated) -> serde_json::Value {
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
        "table2": table2_rows(&s.calibration, cal),
    })
}

/// The paired rate check and what its verdict means for the strengths.
fn rate_section(s: &Study, rate: &RateCheckResult) -> serde_json::Value {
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
fn results_section(fit: &FitResult) -> serde_json::Value {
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
