//! The JSON files stages hand one another, each named once beside the type it holds (as cargo
//! names its fingerprint files in one place). A producer writes `ARTIFACT.output(&value)`, a
//! consumer reads `ctx.read(input, &ARTIFACT)`: the file name and the type cannot drift apart, and
//! a reader cannot pick another type for the same bytes.

use super::cache::Manifest;
use crate::analysis::classify::Classification;
use crate::analysis::sweep::FitResult;
use crate::calibration::Calibrated;
use crate::error::Error;
use crate::error::Result;
use crate::geometry::mtm::{Grain, TransformStats};
use crate::geometry::voronoi::{Tessellation, TessellationStats};
use crate::packing::assemble::AssemblyStats;
use crate::packing::pack::PackStats;
use crate::packing::{AssembledSpecimen, Packing};
use crate::protocol::biaxial::BiaxialSummary;
use crate::protocol::rate::RateCheckResult;
use crate::protocol::uniaxial::UcsSummary;
use crate::record::BreakEvent;
use serde::{Deserialize, Serialize};
use std::marker::PhantomData;

/// A stage output file holding a `T` as JSON.
pub struct Artifact<T> {
    /// File name inside the cache entry.
    pub file: &'static str,
    holds: PhantomData<fn() -> T>,
}

impl<T> Artifact<T> {
    const fn new(file: &'static str) -> Self {
        Artifact {
            file,
            holds: PhantomData,
        }
    }
}

impl<T: serde::de::DeserializeOwned> Artifact<T> {
    /// This artifact of the cache entry in `entry` (a damaged entry if it does not parse).
    pub fn read_from(&self, entry: &std::path::Path) -> Result<T> {
        use crate::error::IoContext;
        let path = entry.join(self.file);
        serde_json::from_slice(&std::fs::read(&path).at(&path)?).map_err(|e| Error::CorruptEntry {
            path,
            why: e.to_string(),
        })
    }
}

impl<T: serde::Serialize> Artifact<T> {
    /// The output entry (name, bytes) of `value`; refused if it holds a non-finite number.
    pub fn output(&self, value: &T) -> Result<(String, Vec<u8>)> {
        json(self.file, value)
    }
}

/// One frame of a UCS test's time series (`series.json`), in step order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SeriesFrame {
    /// The output file holding the state (`series_NN.vtp`, `peak.vtp` or `stop.vtp`).
    pub file: String,
    /// Step.
    pub step: u64,
    /// Model time [s].
    pub time_s: f64,
    /// Cracks at that state.
    pub cracks: usize,
}

/// The study field most likely behind a non-finite output value at `path`.
fn likely_cause(path: &str) -> String {
    let leaf = path.rsplit('.').next().unwrap_or(path);
    match leaf {
        "young_modulus" | "poisson_ratio" => "the test ended before its elastic range could be \
            measured: loading.max_axial_strain or loading.stop_fraction is probably too small"
            .into(),
        _ => "a study value probably leaves the test nothing to measure: check the loading and \
            material fields it depends on"
            .into(),
    }
}

/// A JSON output named `file` (deterministic bytes), refused if any number in it is not finite
/// (see [`super::finite`]).
pub fn json<T: serde::Serialize>(file: &str, v: &T) -> Result<(String, Vec<u8>)> {
    if let Some((path, value)) = super::finite::first_non_finite(v) {
        let likely = likely_cause(&path);
        return Err(Error::NonFinite {
            file: file.to_string(),
            path,
            value,
            likely,
        });
    }
    let mut b = serde_json::to_vec(v).expect("outputs serialize");
    b.push(b'\n');
    Ok((file.to_string(), b))
}

/// tessellate: the Voronoi cells of the mineral seeds.
pub const TESSELLATION: Artifact<Tessellation> = Artifact::new("tessellation.json");
/// tessellate: cell counts and areas.
pub const TESSELLATION_STATS: Artifact<TessellationStats> = Artifact::new("stats.json");
/// transform: the MTM grains clipped to the specimen.
pub const GRAINS: Artifact<Vec<Grain>> = Artifact::new("grains.json");
/// transform: measured aspect ratio, orientation and area fractions.
pub const TRANSFORM_STATS: Artifact<TransformStats> = Artifact::new("stats.json");
/// pack: the disc packing of a vessel.
pub const PACKING: Artifact<Packing> = Artifact::new("packing.json");
/// pack: its porosity and counts.
pub const PACK_STATS: Artifact<PackStats> = Artifact::new("stats.json");
/// assemble: balls, grains and the installed contact network.
pub const SPECIMEN: Artifact<AssembledSpecimen> = Artifact::new("specimen.json");
/// assemble: contact counts by kind.
pub const ASSEMBLY_STATS: Artifact<AssemblyStats> = Artifact::new("stats.json");
/// calibrate: the calibrated materials and the chosen evaluation.
pub const CALIBRATED: Artifact<Calibrated> = Artifact::new("calibrated.json");
/// rate_check: the paired rate rule on the calibrated isotropic specimens.
pub const RATE_CHECK: Artifact<RateCheckResult> = Artifact::new("rate_check.json");
/// ucs: peak, moduli, stop.
pub const UCS_SUMMARY: Artifact<UcsSummary> = Artifact::new("summary.json");
/// ucs: the test's states for the VTK time series (with `[export] ucs_series_states`).
pub const SERIES: Artifact<Vec<SeriesFrame>> = Artifact::new("series.json");
/// ucs: every bond break in order.
pub const CRACKS: Artifact<Vec<BreakEvent>> = Artifact::new("cracks.json");
/// biaxial: peak and residual under one confinement.
pub const BIAXIAL: Artifact<BiaxialSummary> = Artifact::new("biaxial.json");
/// classify: cracks by class, roses.
pub const CLASSIFICATION: Artifact<Classification> = Artifact::new("classification.json");
/// fit: the sweep's statistics, fits and critical angle.
pub const FIT: Artifact<FitResult> = Artifact::new("fit.json");
/// Every entry: its outputs and their digests.
pub const MANIFEST: Artifact<Manifest> = Artifact::new(super::cache::MANIFEST);

/// The output files that are not JSON artifacts (tables and VTK states), named once here: the
/// stage that writes one and the stages that read it or copy it under a user-facing name use
/// these.
pub mod files {
    /// ucs, biaxial: the load history (CSV with units in the header).
    pub const HISTORY_CSV: &str = "history.csv";
    /// ucs, biaxial: the same history as Parquet.
    pub const HISTORY_PARQUET: &str = "history.parquet";
    /// ucs: the state at the peak (its cracks beside it, `vtk::cracks_file`).
    pub const PEAK_VTP: &str = "peak.vtp";
    /// ucs: the state at the stop.
    pub const STOP_VTP: &str = "stop.vtp";
    /// assemble: the specimen before loading.
    pub const SPECIMEN_VTP: &str = "specimen.vtp";
    /// fit: one row per test of the sweep.
    pub const SWEEP_CSV: &str = "sweep.csv";
    /// fit: the same table as Parquet.
    pub const SWEEP_PARQUET: &str = "sweep.parquet";
    /// calibrate: one row per evaluation.
    pub const TRACE_CSV: &str = "trace.csv";
    /// calibrate: the measured sensitivities.
    pub const SENSITIVITY_CSV: &str = "sensitivity.csv";
    /// calibrate: the chosen evaluation's UCS history.
    pub const CALIBRATION_UCS_HISTORY_CSV: &str = "ucs_history.csv";
    /// calibrate: the same as Parquet.
    pub const CALIBRATION_UCS_HISTORY_PARQUET: &str = "ucs_history.parquet";
    /// calibrate: the chosen evaluation's Brazilian history.
    pub const CALIBRATION_BRAZILIAN_HISTORY_CSV: &str = "brazilian_history.csv";
    /// calibrate: the same as Parquet.
    pub const CALIBRATION_BRAZILIAN_HISTORY_PARQUET: &str = "brazilian_history.parquet";
    /// report: the report (Markdown).
    pub const REPORT_MD: &str = "report.md";
    /// report: the same as one HTML page with the figures inlined.
    pub const REPORT_HTML: &str = "report.html";
    /// report: wall times per stage (machine-dependent).
    pub const TIMINGS_CSV: &str = "timings.csv";
    /// report: the same as a Markdown table.
    pub const TIMINGS_MD: &str = "timings.md";
}

#[cfg(test)]
mod tests {
    use crate::rng::uniform;

    #[test]
    fn floats_come_back_from_a_json_output_with_the_same_bits() {
        // Stages read their inputs from these files, so a lossy parse would make a cached run
        // differ from an in-memory one (serde_json's default parser is off by one ulp for ~10 %).
        let mut rng = crate::rng::stream(1, "test", "json", 0);
        let v: Vec<f64> = (0..10_000)
            .map(|_| {
                uniform(&mut rng, 0.0, 1.0) * 10f64.powf(uniform(&mut rng, -12.0, 12.0).floor())
            })
            .collect();
        let back: Vec<f64> = serde_json::from_slice(&super::json("v.json", &v).unwrap().1).unwrap();
        let same = v
            .iter()
            .zip(&back)
            .filter(|(a, b)| a.to_bits() == b.to_bits())
            .count();
        assert_eq!(same, v.len());
        // A NaN is refused by its path, not written as `null`.
        let err = super::json("v.json", &[1.0, f64::NAN])
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with("v.json: [1] = NaN is not a finite number"),
            "{err}"
        );
    }
}
