//! The JSON files stages hand one another, each named once beside the type it holds (as cargo
//! names its fingerprint files in one place). A producer writes `ARTIFACT.output(&value)`, a
//! consumer reads `ctx.read(input, &ARTIFACT)`: the file name and the type cannot drift apart, and
//! a reader cannot pick another type for the same bytes.

use super::cache::Manifest;
use super::stages::ucs::SeriesFrame;
use crate::analysis::classify::Classification;
use crate::analysis::sweep::FitResult;
use crate::calibration::Calibrated;
use crate::error::Result;
use crate::geometry::mtm::{Grain, TransformStats};
use crate::geometry::voronoi::{Tessellation, TessellationStats};
use crate::packing::assemble::AssemblyStats;
use crate::packing::pack::PackStats;
use crate::packing::{AssembledSpecimen, Packing};
use crate::protocol::biaxial::BiaxialSummary;
use crate::protocol::uniaxial::{RateCheckResult, UcsSummary};
use crate::record::BreakEvent;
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

impl<T: serde::Serialize> Artifact<T> {
    /// The output entry (name, bytes) of `value`; refused if it holds a non-finite number.
    pub fn output(&self, value: &T) -> Result<(String, Vec<u8>)> {
        super::stage::json(self.file, value)
    }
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
/// rate_check: the calibrated test at half the velocity.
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
