//! Every figure and table of the study, one function per figure, drawn from typed results
//! ([`Inputs`]) — no pipeline, no cache: the figures stage loads the inputs and calls [`draw`].
//!
//! * [`grains`]: Figs 4, 5, 6, 7 and 10 (Voronoi generation, MTM, GBM generation, contact types,
//!   grain maps) and the geometry table;
//! * [`calibration`]: Fig 8, Fig 8b, Tables 2 and 3, the rate-check table;
//! * [`lab`]: Figs 9, 11 and 13 (specimens and loading, stress–strain curves);
//! * [`sweep`]: Figs 12, 14, 15, 16, 17, 23 and 24 (UCS and cracks against θ and R, fits);
//! * [`failure`]: Figs 18, 19 and 20 (cracks, crack density, crystal-scale close-ups);
//! * [`mohr`]: Fig 22 (Mohr–Coulomb failure plane).

pub mod calibration;
pub mod failure;
pub mod grains;
pub mod lab;
pub mod mohr;
pub mod sweep;

use crate::analysis::classify::Classification;
use crate::analysis::sweep::FitResult;
use crate::calibration::Calibrated;
use crate::config::{Calibration, Specimen, Sweep};
use crate::error::Result;
use crate::geometry::Point;
use crate::geometry::mtm::{Grain, TransformStats, clip_all};
use crate::geometry::polygon::rectangle;
use crate::geometry::voronoi::Tessellation;
use crate::packing::{AssembledSpecimen, Packing};
use crate::protocol::rate::RateCheckResult;
use crate::record::BreakEvent;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Output files: name → bytes.
pub type Files = BTreeMap<String, Vec<u8>>;

/// A mineral's names.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct MineralName {
    /// Full name.
    pub name: String,
    /// Short label.
    pub short: String,
}

/// What the figures read of the study (their titles, axes, windows and target bands).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Params {
    /// Specimen dimensions.
    pub specimen: Specimen,
    /// Mineral names, index = mineral id.
    pub minerals: Vec<MineralName>,
    /// The sweep.
    pub sweep: Sweep,
    /// Table 2 targets and tolerances.
    pub calibration: Calibration,
    /// Platen velocity [m/s].
    pub platen_velocity_m_s: f64,
}

/// One UCS test of replica 0.
#[derive(Debug, Clone)]
pub struct UcsData {
    /// Load history (ε_a, ε_l, σ [Pa]) per sample.
    pub history: Vec<(f64, f64, f64)>,
    /// Crack catalog to the stop.
    pub cracks: Vec<BreakEvent>,
}

/// One case (aspect ratio × orientation) of replica 0.
#[derive(Debug, Clone)]
pub struct CaseData {
    /// Aspect ratio R [-].
    pub aspect_ratio: f64,
    /// Orientation θ [deg].
    pub orientation_deg: f64,
    /// Transformed grains.
    pub grains: Vec<Grain>,
    /// Their statistics.
    pub stats: TransformStats,
    /// The assembled UCS specimen.
    pub specimen: AssembledSpecimen,
    /// Its UCS test, when the study ran it.
    pub ucs: Option<UcsData>,
}

/// Everything the figures draw.
#[derive(Debug, Clone)]
pub struct Inputs {
    /// The study's fields the figures read.
    pub params: Params,
    /// The tessellation.
    pub tessellation: Tessellation,
    /// Grains of the isotropic case (R = 1), replica 0.
    pub isotropic_grains: Vec<Grain>,
    /// The UCS packing of replica 0.
    pub packing: Packing,
    /// The calibration's UCS specimen.
    pub calibration_ucs: AssembledSpecimen,
    /// The calibration's Brazilian disc.
    pub calibration_brazilian: AssembledSpecimen,
    /// The calibration result.
    pub calibrated: Calibrated,
    /// Load history of the calibration's UCS test (ε_a, ε_l, σ [Pa]).
    pub calibration_history: Vec<(f64, f64, f64)>,
    /// The loading-rate check.
    pub rate_check: RateCheckResult,
    /// Sweep table, fits and the biaxial envelope.
    pub fit: FitResult,
    /// Every case of the sweep, aspect ratios outer, orientations inner.
    pub cases: Vec<CaseData>,
}

/// A figure (or table): adds its files.
pub type Figure = fn(&Inputs, &mut Files) -> Result<()>;

/// Every figure and table, in the paper's order.
pub const FIGURES: [Figure; 26] = [
    grains::fig04_voronoi_generation,
    grains::fig05_mtm_transform,
    grains::fig06_gbm_generation,
    grains::fig07_ldb_granite_model,
    calibration::fig08_calibration,
    calibration::fig08b_sensitivity,
    lab::fig09_specimens_and_loading,
    grains::fig10_grain_maps,
    grains::table_geometry,
    lab::fig11_stress_strain,
    sweep::fig12_ucs_vs_orientation_and_aspect_ratio,
    lab::fig13_stress_strain_per_aspect_ratio,
    sweep::fig14_ucs_0_to_30_deg,
    sweep::fig15_crack_counts,
    sweep::fig16_intra_inter_shares,
    sweep::fig17_crack_rose_diagrams,
    failure::fig18_failure_patterns,
    failure::fig19_crack_density,
    failure::fig20_crystal_scale_failure,
    mohr::fig22_mohr_coulomb,
    sweep::fig23_critical_angle_vs_aspect_ratio,
    sweep::fig24_ucs_extremes_vs_aspect_ratio,
    calibration::table2_macro_properties,
    calibration::table3_micro_parameters,
    calibration::table_rate_check,
    calibration::fig_rate_check,
];

/// Draw every figure and table.
pub fn draw(inputs: &Inputs) -> Result<Files> {
    let mut out = Files::new();
    for f in FIGURES {
        f(inputs, &mut out)?;
    }
    Ok(out)
}

impl Inputs {
    /// A case of replica 0.
    pub fn case(&self, aspect_ratio: f64, orientation_deg: f64) -> Option<&CaseData> {
        self.cases
            .iter()
            .find(|c| c.aspect_ratio == aspect_ratio && c.orientation_deg == orientation_deg)
    }

    /// The UCS test of a case of replica 0.
    pub fn ucs(&self, aspect_ratio: f64, orientation_deg: f64) -> Option<&UcsData> {
        self.case(aspect_ratio, orientation_deg)?.ucs.as_ref()
    }

    /// The UCS specimen's window (x0, x1, y0, y1) [m].
    pub fn window(&self) -> (f64, f64, f64, f64) {
        let s = &self.params.specimen;
        (
            -0.5 * s.ucs_width,
            0.5 * s.ucs_width,
            -0.5 * s.ucs_height,
            0.5 * s.ucs_height,
        )
    }

    /// Grains clipped to the UCS specimen: (mineral, polygon).
    pub fn clipped(&self, grains: &[Grain]) -> MineralPolygons {
        let s = &self.params.specimen;
        clip_all(grains, &rectangle(s.ucs_width, s.ucs_height))
            .into_iter()
            .map(|(k, p)| (grains[k].mineral, p))
            .collect()
    }

    /// Mineral names, index = mineral id.
    pub fn mineral_names(&self) -> Vec<String> {
        self.params
            .minerals
            .iter()
            .map(|m| m.name.clone())
            .collect()
    }

    /// Replicas behind each mean.
    pub fn replicas(&self) -> u32 {
        self.fit
            .cases
            .iter()
            .map(|c| c.replica + 1)
            .max()
            .unwrap_or(1)
    }

    /// What the error bars of a figure of means show, for its title.
    pub fn spread(&self) -> String {
        match self.replicas() {
            1 => " (1 replica, no error bars)".into(),
            n => format!(" (mean ± 1 sd, {n} replicas)"),
        }
    }

    /// ", replica 0" for the title of a figure of one specimen per case when there are more.
    pub fn one_replica(&self) -> &'static str {
        if self.replicas() > 1 {
            ", replica 0"
        } else {
            ""
        }
    }

    /// The tested orientations, ascending [deg].
    pub fn tested_orientations(&self) -> Vec<f64> {
        let mut thetas: Vec<f64> = self.fit.cases.iter().map(|c| c.orientation_deg).collect();
        thetas.sort_by(f64::total_cmp);
        thetas.dedup();
        thetas
    }

    /// Crack classifications per orientation at the largest aspect ratio, by θ, each with every
    /// replica's (by replica).
    pub fn largest_r_replicas(&self) -> Vec<(f64, Vec<&Classification>)> {
        let rmax = self.params.sweep.largest_aspect_ratio();
        crate::analysis::sweep::by_orientation(&self.fit.cases, rmax)
            .into_iter()
            .map(|(t, cs)| (t, cs.into_iter().map(|c| &c.classification).collect()))
            .collect()
    }

    /// Crack classification per orientation at the largest aspect ratio, replica 0, by θ.
    pub fn largest_r_classifications(&self) -> Vec<(f64, &Classification)> {
        self.largest_r_replicas()
            .into_iter()
            .map(|(t, cs)| (t, cs[0]))
            .collect()
    }
}

/// A figure of one 640 × 440 px chart under `title`, added to `out` as `file`.
pub fn single(
    out: &mut Files,
    file: &str,
    title: &str,
    chart: crate::plot::curves::Chart,
) -> Result<()> {
    out.insert(
        file.into(),
        crate::plot::curves::figure(title, &[chart], 1, 640, 440)?.into_bytes(),
    );
    Ok(())
}

/// Clipped grain polygons with their minerals.
pub type MineralPolygons = Vec<(u8, Vec<Point>)>;

/// (mineral, polygon) pairs as the borrowed form the map panels take.
pub fn polys(c: &[(u8, Vec<Point>)]) -> Vec<(u8, &[Point])> {
    c.iter().map(|(m, p)| (*m, p.as_slice())).collect()
}
