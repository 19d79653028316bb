//! report: `report.md` and a self-contained `report.html` rendered from this run's results, plus
//! `timings.csv` and `timings.md` (wall times and git revision, per instance and per stage, kept
//! out of the report so that its bytes depend on the results only and `gbm2d report --check` can
//! compare them).

use crate::analysis::sweep::FitResult;
use crate::calibration::Calibrated;
use crate::config::Study;
use crate::error::Result;
use crate::geometry::mtm::TransformStats;
use crate::pipeline::artifact::{CALIBRATED, FIT, MANIFEST, RATE_CHECK, TRANSFORM_STATS, files};
use crate::pipeline::cache::{Manifest, Outputs};
use crate::pipeline::key::hex_digest;
use crate::pipeline::stage::{Context, Stage, StageKind};
use crate::pipeline::{Instance, SpecimenKind};
use crate::plot::figures::calibration;
use crate::protocol::rate::RateCheckResult;
use crate::report::sections;
use serde::{Deserialize, Serialize};
use serde_json::json;
use std::collections::BTreeMap;

/// The stage.
pub struct Report;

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
    const VERSION: u32 = 17;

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
        let iso = ctx.calibration_specimen(SpecimenKind::Ucs)?;
        let grains = iso
            .grain
            .iter()
            .collect::<std::collections::BTreeSet<_>>()
            .len();
        // Replicas past the study's own exist only for the rate check's pairs.
        let own: Vec<TransformStats> = ctx
            .inputs_of(StageKind::Transform)
            .filter(|i| i.instance.replica.is_none_or(|r| r < s.replicas))
            .map(|i| ctx.load(i, &TRANSFORM_STATS))
            .collect::<Result<_>>()?;
        let context = json!({
            "study": sections::study(s, &iso.stats, grains),
            "balance": sections::balance(s, &own),
            "calibration": sections::calibration(s, &cal),
            "rate": sections::rate(s, &rate),
            "results": sections::results(&fit),
            "trends": sections::trends(&fit, &cal),
            "tables": figures.tables,
            "raw": sections::raw_data(
                &figures.dir,
                figures.files.iter().map(String::as_str),
                [files::PEAK_VTP, files::STOP_VTP],
            ),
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

/// The figures stage's outputs: the SVGs' paths from the report, their text (inlined in the HTML)
/// and digests (the provenance table); every file's name (the raw-data links); the tables the
/// report shows as Markdown, from the CSVs the figures stage wrote.
struct FigureSection {
    dir: String,
    paths: BTreeMap<String, String>,
    svgs: BTreeMap<String, String>,
    rows: Vec<serde_json::Value>,
    files: Vec<String>,
    tables: BTreeMap<String, String>,
}

/// The figure tables the report also prints as Markdown tables.
const MARKDOWN_TABLES: [&str; 2] = [calibration::TABLE3, calibration::RATE_TABLE];

fn figures_section(s: &Study, ctx: &Context) -> Result<FigureSection> {
    let figures = ctx.input(StageKind::Figures)?;
    let manifest: Manifest = ctx.load(figures, &MANIFEST)?;
    let dir = format!("../../figures/{}", s.name);
    let mut section = FigureSection {
        paths: BTreeMap::new(),
        svgs: BTreeMap::new(),
        rows: Vec::new(),
        files: manifest.outputs.keys().cloned().collect(),
        tables: BTreeMap::new(),
        dir,
    };
    for (name, digest) in &manifest.outputs {
        if let Some(stem) = name.strip_suffix(".svg") {
            section
                .paths
                .insert(stem.to_string(), format!("{}/{name}", section.dir));
            section.svgs.insert(
                name.clone(),
                String::from_utf8_lossy(&ctx.read(figures, name)?).into_owned(),
            );
            section.rows.push(json!({"name": name, "sha256": digest}));
        }
    }
    for stem in MARKDOWN_TABLES {
        let file = format!("{stem}.csv");
        let csv = String::from_utf8_lossy(&ctx.read(figures, &file)?).into_owned();
        section.tables.insert(
            stem.to_string(),
            crate::report::tables::markdown_table(&csv, &file)?,
        );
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
