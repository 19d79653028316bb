//! ucs: one uniaxial compression test of one case with the calibrated micro-parameters. Outputs
//! the stress–strain–lateral-strain history, the summary, the crack catalog and VTK states of
//! balls and contacts at the peak and at the stop ([`crate::export::vtk::snapshot`]) with their
//! cracks and platens beside them (`peak_cracks.vtp`, [`crate::export::vtk::cracks`];
//! `peak_platens.vtp`, [`crate::export::vtk::platens`]); when the study asks
//! (`[export] ucs_series_states`), states in between (`series_NN.vtp` and the two beside it)
//! and the frame list of the whole series (`series.json`, [`SeriesFrame`]).

use crate::config::{Loading, Study};
use crate::error::Result;
use crate::export::vtk;
use crate::pipeline::Instance;
use crate::pipeline::artifact::{CRACKS, SERIES, SeriesFrame, UCS_SUMMARY, files};
use crate::pipeline::cache::Outputs;
use crate::pipeline::stage::{Context, Stage};
use crate::protocol::History;
use crate::protocol::uniaxial;
use serde::{Deserialize, Serialize};

/// The stage.
pub struct Ucs;

/// What a platen test of a calibrated specimen reads of the study (the ucs and rate-check stages).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Params {
    /// Loading protocol.
    pub loading: Loading,
    /// Ball density [kg/m³].
    pub density_kg_m3: f64,
    /// States in between to write at least (ucs only). Absent from the key while 0, so that
    /// studies without a series keep their keys (it only adds files).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub series_states: u32,
}

fn is_zero(n: &u32) -> bool {
    *n == 0
}

impl Params {
    /// The study's loading and density, no series.
    pub fn of(study: &Study) -> Params {
        Params {
            loading: study.loading,
            density_kg_m3: study.particles.density,
            series_states: 0,
        }
    }

    /// The rig of a test with these conditions and the calibrated `table`.
    pub fn rig<'a>(
        &'a self,
        table: &'a crate::contact::assignment::MaterialTable,
        progress: &'a indicatif::ProgressBar,
    ) -> crate::protocol::Rig<'a> {
        crate::protocol::Rig {
            table,
            loading: &self.loading,
            density: self.density_kg_m3,
            progress,
            approach: None,
        }
    }
}

impl Stage for Ucs {
    const NAME: &'static str = "ucs";
    const VERSION: u32 = 9;

    type Params = Params;

    fn params(study: &Study, _: &Instance) -> Params {
        Params {
            series_states: study.export.ucs_series_states,
            ..Params::of(study)
        }
    }

    fn run(p: &Params, ctx: &Context) -> Result<Outputs> {
        let (spec, cal) = ctx.tested_specimen()?;
        let bar = ctx.progress.add(indicatif::ProgressBar::new_spinner());
        bar.set_prefix(ctx.instance.id.clone());
        let (run, summary, _) =
            uniaxial::run(&spec, &p.rig(&cal.table, &bar), p.series_states as usize)?;
        bar.finish_and_clear();
        let width = uniaxial::spec_width(&spec);
        let meta = ctx.case_meta();
        let (csv, pq) =
            History::of(&run.samples, &run.cracks, width, None).tables("ucs history")?;
        let mut out = Outputs::new();
        if p.series_states > 0 {
            let mut frames = Vec::new();
            for (k, state) in run.series.iter().enumerate() {
                let file = format!("series_{k:02}.vtp");
                out.insert(
                    file.clone(),
                    vtk::snapshot(&spec, state, &run.cracks, &meta),
                );
                out.insert(
                    vtk::cracks_file(&file),
                    vtk::cracks(state, &run.cracks, &meta),
                );
                out.insert(vtk::platens_file(&file), vtk::platens(state, &meta));
                frames.push((file, state));
            }
            frames.extend([
                (files::STOP_VTP.to_string(), &run.at_stop),
                (files::PEAK_VTP.to_string(), &run.at_peak),
            ]);
            // A test stopped on the strain limit at its peak sample: one frame for both, the
            // stop (the sort is stable), so that the series always ends with the stop.
            frames.sort_by_key(|(_, state)| state.step);
            frames.dedup_by_key(|(_, state)| state.step);
            let frames: Vec<SeriesFrame> = frames
                .into_iter()
                .map(|(file, state)| SeriesFrame {
                    file,
                    step: state.step,
                    time_s: state.time,
                    cracks: state.cracks,
                })
                .collect();
            let (name, bytes) = SERIES.output(&frames)?;
            out.insert(name, bytes);
        }
        out.extend([
            UCS_SUMMARY.output(&summary)?,
            (files::HISTORY_CSV.to_string(), csv),
            (files::HISTORY_PARQUET.to_string(), pq),
            CRACKS.output(&run.cracks)?,
        ]);
        for (file, state) in [
            (files::PEAK_VTP, &run.at_peak),
            (files::STOP_VTP, &run.at_stop),
        ] {
            out.insert(
                file.to_string(),
                vtk::snapshot(&spec, state, &run.cracks, &meta),
            );
            out.insert(
                vtk::cracks_file(file),
                vtk::cracks(state, &run.cracks, &meta),
            );
            out.insert(vtk::platens_file(file), vtk::platens(state, &meta));
        }
        Ok(out)
    }
}
