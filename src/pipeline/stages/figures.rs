//! figures: loads the typed results every figure reads ([`Inputs`]) and draws them
//! ([`crate::plot::figures`], one function per figure); while loading, exports per case of
//! replica 0 the grain polygons (text, DXF: the grains that hold balls, with the balls' grain
//! ids), the specimen and its UCS test states (VTK; with the study's `[export]
//! ucs_series_states`, the test's time series as a ParaView `.pvd`), and every test's load history
//! (CSV, Parquet).

use crate::error::Result;
use crate::export::grains::{ExportGrain, GrainExport};
use crate::export::{dxf, names, polygon_text, vtk};
use crate::geometry::mtm::{Grain, clip_all};
use crate::geometry::polygon::rectangle;
use crate::pipeline::artifact::{
    CALIBRATED, CRACKS, FIT, GRAINS, PACKING, RATE_CHECK, SERIES, SPECIMEN, SeriesFrame,
    TESSELLATION, TRANSFORM_STATS, files,
};
use crate::pipeline::cache::Outputs;
use crate::pipeline::instance::confining_label;
use crate::pipeline::stage::{Context, Input, Stage, StageKind};
use crate::pipeline::{Case, Instance, SpecimenKind};
use crate::plot::figures::{CaseData, Inputs, MineralName, UcsData, draw};
use crate::protocol::History;

pub use crate::plot::figures::Params;

/// The stage.
pub struct Figures;

/// Everything the figures draw, read from the upstream outputs, and the per-case files exported
/// as they are read (grain polygons, specimen and UCS states, UCS histories), so that every
/// upstream instance is looked up once.
fn inputs(p: &Params, ctx: &Context, out: &mut Outputs) -> Result<Inputs> {
    let cal = ctx.input(StageKind::Calibrate)?;
    let mut cases = Vec::new();
    for &r in &p.sweep.aspect_ratios {
        for &t in &p.sweep.orientations_deg {
            let c = Case {
                aspect_ratio: r,
                orientation_deg: t,
            };
            let label = c.label();
            let tr = ctx.require(StageKind::Transform, Some(c), None, Some(0))?;
            let asm = ctx.require(
                StageKind::Assemble,
                Some(c),
                Some(SpecimenKind::Ucs),
                Some(0),
            )?;
            out.insert(
                names::specimen_vtp(&label),
                ctx.read(asm, files::SPECIMEN_VTP)?,
            );
            let ucs = match ctx.select(StageKind::Ucs, Some(c), Some(SpecimenKind::Ucs), Some(0)) {
                Some(u) => Some(ucs_exports(ctx, u, &label, out)?),
                None => None,
            };
            let case = CaseData {
                aspect_ratio: r,
                orientation_deg: t,
                grains: ctx.load(tr, &GRAINS)?,
                stats: ctx.load(tr, &TRANSFORM_STATS)?,
                specimen: ctx.load(asm, &SPECIMEN)?,
                ucs,
            };
            let (text, dxf) = grain_files(p, &case.grains, &case.specimen.grain);
            out.insert(names::grains_txt(&label), text);
            out.insert(names::grains_dxf(&label), dxf);
            cases.push(case);
        }
    }
    Ok(Inputs {
        params: p.clone(),
        tessellation: ctx.load(ctx.input(StageKind::Tessellate)?, &TESSELLATION)?,
        isotropic_grains: ctx.load(
            ctx.require(StageKind::Transform, Some(Case::ISOTROPIC), None, Some(0))?,
            &GRAINS,
        )?,
        packing: ctx.load(
            ctx.require(StageKind::Pack, None, Some(SpecimenKind::Ucs), Some(0))?,
            &PACKING,
        )?,
        calibration_ucs: ctx.calibration_specimen(SpecimenKind::Ucs)?,
        calibration_brazilian: ctx.calibration_specimen(SpecimenKind::Brazilian)?,
        calibrated: ctx.load(cal, &CALIBRATED)?,
        calibration_history: History::curve_from_csv(
            &ctx.read(cal, files::CALIBRATION_UCS_HISTORY_CSV)?,
            files::CALIBRATION_UCS_HISTORY_CSV,
        )?,
        rate_check: ctx.load(ctx.input(StageKind::RateCheck)?, &RATE_CHECK)?,
        fit: ctx.load(ctx.input(StageKind::Fit)?, &FIT)?,
        cases,
    })
}

/// The exported files of one case's UCS test, each named `ucs_<case>_<file>` (its states at the
/// peak and at the stop with their cracks and platens) and its load history, so that any curve
/// can be replotted and thresholds computed; and what the figures read of it.
fn ucs_exports(ctx: &Context, u: &Input, label: &str, out: &mut Outputs) -> Result<UcsData> {
    for state in [files::PEAK_VTP, files::STOP_VTP] {
        for file in vtk::state_files(state) {
            out.insert(names::ucs_file(label, &file), ctx.read(u, &file)?);
        }
    }
    for (file, name) in [
        (files::HISTORY_CSV, names::history_csv(label)),
        (files::HISTORY_PARQUET, names::history_parquet(label)),
    ] {
        out.insert(name, exported_table(ctx, u, file)?);
    }
    // Its time series, when the study asked for one: every state and a .pvd.
    if u.dir.join(SERIES.file).is_file() {
        series_exports(ctx, u, label, out)?;
    }
    Ok(UcsData {
        history: History::curve_from_csv(&ctx.read(u, files::HISTORY_CSV)?, files::HISTORY_CSV)?,
        cracks: ctx.load(u, &CRACKS)?,
    })
}

/// A cached table as exported: a Parquet file gains its columns' units in its Arrow field
/// metadata ([`crate::export::table::exported`]); a CSV file is copied.
fn exported_table(ctx: &Context, u: &Input, file: &str) -> Result<Vec<u8>> {
    let bytes = ctx.read(u, file)?;
    if file.ends_with(".parquet") {
        crate::export::table::exported(&bytes, &u.dir.join(file).display().to_string())
    } else {
        Ok(bytes)
    }
}

/// A UCS test's time series: every state it wrote (the peak and the stop are exported already)
/// and one .pvd each for the balls, the cracks and the platens.
fn series_exports(ctx: &Context, u: &Input, label: &str, out: &mut Outputs) -> Result<()> {
    let frames: Vec<SeriesFrame> = ctx.load(u, &SERIES)?;
    let mut pvds: [Vec<(f64, String)>; 3] = Default::default();
    for f in &frames {
        for (file, pvd) in vtk::state_files(&f.file).into_iter().zip(&mut pvds) {
            let name = names::ucs_file(label, &file);
            if f.file.starts_with("series_") {
                out.insert(name.clone(), ctx.read(u, &file)?);
            }
            pvd.push((f.time_s, name));
        }
    }
    for (file, pvd) in names::SERIES_PVDS.into_iter().zip(&pvds) {
        out.insert(names::ucs_file(label, file), vtk::pvd(pvd).into_bytes());
    }
    Ok(())
}

/// The grains clipped to the UCS outline that hold a ball of `case`'s specimen, as text and DXF.
fn grain_files(p: &Params, grains: &[Grain], ball_grains: &[u32]) -> (Vec<u8>, Vec<u8>) {
    let region = rectangle(p.specimen.ucs_width, p.specimen.ucs_height);
    let export = GrainExport::new(
        clip_all(grains, &region)
            .into_iter()
            .map(|(k, polygon)| ExportGrain {
                id: k,
                mineral: grains[k].mineral,
                polygon,
            })
            .collect(),
        ball_grains,
    );
    let shorts: Vec<&str> = p.minerals.iter().map(|m| m.short.as_str()).collect();
    (
        polygon_text::write(&export, &shorts).into_bytes(),
        dxf::write(&export, &shorts).into_bytes(),
    )
}

impl Stage for Figures {
    const NAME: &'static str = "figures";
    const VERSION: u32 = 30;

    type Params = Params;

    fn params(study: &crate::config::Study, _: &Instance) -> Params {
        Params {
            specimen: study.specimen,
            minerals: study
                .minerals
                .iter()
                .map(|m| MineralName {
                    name: m.name.clone(),
                    short: m.short.clone(),
                })
                .collect(),
            sweep: study.sweep.clone(),
            calibration: study.calibration,
            platen_velocity_m_s: study.loading.platen_velocity,
        }
    }

    fn run(p: &Params, ctx: &Context) -> Result<Outputs> {
        let mut out = Outputs::new();
        let inp = inputs(p, ctx, &mut out)?;
        out.extend(draw(&inp)?);
        let fit = ctx.input(StageKind::Fit)?;
        for (file, name) in [
            (files::SWEEP_CSV, names::SWEEP_CSV),
            (files::SWEEP_PARQUET, names::SWEEP_PARQUET),
        ] {
            out.insert(name.into(), exported_table(ctx, fit, file)?);
        }
        let cal = ctx.input(StageKind::Calibrate)?;
        let calibration_files = [
            files::CALIBRATION_UCS_HISTORY_CSV,
            files::CALIBRATION_UCS_HISTORY_PARQUET,
            files::CALIBRATION_BRAZILIAN_HISTORY_CSV,
            files::CALIBRATION_BRAZILIAN_HISTORY_PARQUET,
        ];
        for (file, name) in calibration_files
            .into_iter()
            .zip(names::CALIBRATION_HISTORIES)
        {
            out.insert(name.into(), exported_table(ctx, cal, file)?);
        }
        for b in ctx.inputs_of(StageKind::Biaxial) {
            let s3 = b
                .instance
                .confining_stress
                .expect("biaxial instances have one");
            for (file, ext) in [
                (files::HISTORY_CSV, "csv"),
                (files::HISTORY_PARQUET, "parquet"),
            ] {
                out.insert(
                    names::biaxial_history(&confining_label(s3), ext),
                    exported_table(ctx, b, file)?,
                );
            }
        }
        let minerals: Vec<(String, String)> = p
            .minerals
            .iter()
            .map(|m| (m.name.clone(), m.short.clone()))
            .collect();
        out.insert(
            names::VTK_CODES.into(),
            crate::export::vtk::codes_json(&minerals).into_bytes(),
        );
        Ok(out)
    }
}
