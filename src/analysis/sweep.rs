//! The orientation study's statistics: UCS(θ) per aspect ratio (mean ± sd over replicas), critical
//! angles from a local quadratic around each minimum (sd from the per-replica estimates), a
//! quadratic fit of critical angle vs R, linear fits of UCS_max and UCS_min vs R and of UCS vs R per
//! θ, the biaxial envelope; and the sweep table as CSV and Parquet (written here, read by users).

use super::classify::Classification;
use super::fit::{LinearFit, QuadraticFit, critical_angle, linear, mean_sd, quadratic};
use crate::error::{Error, Result};
use crate::protocol::uniaxial::UcsSummary;
use serde::{Deserialize, Serialize};

/// One UCS test of the sweep.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CaseRow {
    /// Aspect ratio [-].
    pub aspect_ratio: f64,
    /// Orientation [deg].
    pub orientation_deg: f64,
    /// Replica.
    pub replica: u32,
    /// Test summary.
    pub ucs: UcsSummary,
    /// Cracks.
    pub classification: Classification,
}

/// Statistics of one aspect ratio.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PerAspectRatio {
    /// Aspect ratio [-].
    pub aspect_ratio: f64,
    /// Orientations, ascending [deg].
    pub orientations_deg: Vec<f64>,
    /// Mean UCS per orientation [Pa].
    pub ucs_mean: Vec<f64>,
    /// Sample sd of the UCS per orientation (0 for one replica) [Pa].
    pub ucs_sd: Vec<f64>,
    /// Critical angle of the mean curve [deg].
    pub critical_angle_deg: Option<f64>,
    /// Sd of the per-replica critical angles [deg].
    pub critical_angle_sd_deg: Option<f64>,
    /// Largest mean UCS [Pa] and its orientation [deg].
    pub ucs_max: (f64, f64),
    /// Smallest mean UCS [Pa] and its orientation [deg].
    pub ucs_min: (f64, f64),
}

/// The fit stage's result.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FitResult {
    /// Every test.
    pub cases: Vec<CaseRow>,
    /// Per aspect ratio, ascending.
    pub per_aspect_ratio: Vec<PerAspectRatio>,
    /// Critical angle vs R (needs 3 aspect ratios).
    pub critical_angle_vs_r: Option<QuadraticFit>,
    /// UCS_max vs R (needs 2).
    pub ucs_max_vs_r: Option<LinearFit>,
    /// UCS_min vs R.
    pub ucs_min_vs_r: Option<LinearFit>,
    /// Per orientation: UCS (mean over replicas) vs R.
    pub ucs_vs_r: Vec<(f64, Option<LinearFit>)>,
    /// Biaxial tests of the calibrated isotropic model.
    pub biaxial: Vec<crate::protocol::biaxial::BiaxialSummary>,
    /// The model's friction angle from their envelope [deg].
    pub friction_angle_deg: Option<f64>,
    /// The model's cohesion from their envelope [Pa].
    pub cohesion: Option<f64>,
    /// σ1 vs σ3 fit.
    pub envelope: Option<LinearFit>,
}

/// The tests of aspect ratio `r` by orientation (ascending), each orientation's by replica.
pub fn by_orientation(cases: &[CaseRow], r: f64) -> Vec<(f64, Vec<&CaseRow>)> {
    let mut of_r: Vec<&CaseRow> = cases.iter().filter(|c| c.aspect_ratio == r).collect();
    of_r.sort_by(|a, b| {
        (a.orientation_deg.total_cmp(&b.orientation_deg)).then(a.replica.cmp(&b.replica))
    });
    let mut groups: Vec<(f64, Vec<&CaseRow>)> = Vec::new();
    for c in of_r {
        match groups.last_mut() {
            Some((t, g)) if *t == c.orientation_deg => g.push(c),
            _ => groups.push((c.orientation_deg, vec![c])),
        }
    }
    groups
}

fn sorted(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

/// The peaks of a sweep's cases, looked up by (R, θ, replica).
struct Peaks<'a>(&'a [CaseRow]);

impl Peaks<'_> {
    /// The peak stresses of the cases at (r, t) and, when given, of replica `rep` only [Pa].
    fn of(&self, r: f64, t: f64, rep: Option<u32>) -> Vec<f64> {
        self.0
            .iter()
            .filter(|c| {
                c.aspect_ratio == r && c.orientation_deg == t && rep.is_none_or(|k| c.replica == k)
            })
            .map(|c| c.ucs.peak_stress)
            .collect()
    }

    /// One aspect ratio's UCS(θ) over the orientations it has, its extremes and its critical
    /// angle (from the replica means, and its scatter over the replicas' own fits).
    fn per_aspect_ratio(&self, r: f64, ths: &[f64], replicas: &[f64]) -> PerAspectRatio {
        let t: Vec<f64> = ths
            .iter()
            .copied()
            .filter(|&t| !self.of(r, t, None).is_empty())
            .collect();
        let stats: Vec<(f64, f64)> = t.iter().map(|&t| mean_sd(&self.of(r, t, None))).collect();
        let mean: Vec<f64> = stats.iter().map(|s| s.0).collect();
        let per_rep: Vec<f64> = replicas
            .iter()
            .filter_map(|&k| {
                let u: Vec<f64> = t
                    .iter()
                    .map(|&t| {
                        self.of(r, t, Some(k as u32))
                            .first()
                            .copied()
                            .unwrap_or(f64::NAN)
                    })
                    .collect();
                critical_angle(&t, &u)
            })
            .collect();
        let arg = |better: fn(f64, f64) -> bool| {
            let mut k = 0;
            for i in 1..mean.len() {
                if better(mean[i], mean[k]) {
                    k = i;
                }
            }
            (
                mean.get(k).copied().unwrap_or(f64::NAN),
                t.get(k).copied().unwrap_or(f64::NAN),
            )
        };
        PerAspectRatio {
            aspect_ratio: r,
            critical_angle_deg: critical_angle(&t, &mean),
            critical_angle_sd_deg: (per_rep.len() > 1).then(|| mean_sd(&per_rep).1),
            ucs_max: arg(|a, b| a > b),
            ucs_min: arg(|a, b| a < b),
            ucs_sd: stats.iter().map(|s| s.1).collect(),
            ucs_mean: mean,
            orientations_deg: t,
        }
    }

    /// Per orientation: the linear fit of the mean UCS against R.
    fn ucs_vs_r(&self, rs: &[f64], ths: &[f64]) -> Vec<(f64, Option<LinearFit>)> {
        ths.iter()
            .map(|&t| {
                let pts: Vec<(f64, f64)> = rs
                    .iter()
                    .filter_map(|&r| {
                        let u = self.of(r, t, None);
                        (!u.is_empty()).then(|| (r, mean_sd(&u).0))
                    })
                    .collect();
                (
                    t,
                    linear(
                        &pts.iter().map(|p| p.0).collect::<Vec<_>>(),
                        &pts.iter().map(|p| p.1).collect::<Vec<_>>(),
                    ),
                )
            })
            .collect()
    }
}

/// Fit a set of case rows and biaxial tests.
pub fn fit(
    cases: Vec<CaseRow>,
    biaxial: Vec<crate::protocol::biaxial::BiaxialSummary>,
) -> FitResult {
    let env = crate::protocol::biaxial::envelope(&biaxial);
    let rs = sorted(cases.iter().map(|c| c.aspect_ratio).collect());
    let ths = sorted(cases.iter().map(|c| c.orientation_deg).collect());
    let replicas = sorted(cases.iter().map(|c| c.replica as f64).collect());
    let peaks = Peaks(&cases);
    let per: Vec<PerAspectRatio> = rs
        .iter()
        .map(|&r| peaks.per_aspect_ratio(r, &ths, &replicas))
        .collect();
    let ucs_vs_r = peaks.ucs_vs_r(&rs, &ths);
    let crit: Vec<(f64, f64)> = per
        .iter()
        .filter_map(|p| p.critical_angle_deg.map(|c| (p.aspect_ratio, c)))
        .collect();
    let xs: Vec<f64> = per.iter().map(|p| p.aspect_ratio).collect();
    FitResult {
        critical_angle_vs_r: quadratic(
            &crit.iter().map(|p| p.0).collect::<Vec<_>>(),
            &crit.iter().map(|p| p.1).collect::<Vec<_>>(),
        ),
        ucs_max_vs_r: linear(&xs, &per.iter().map(|p| p.ucs_max.0).collect::<Vec<_>>()),
        ucs_min_vs_r: linear(&xs, &per.iter().map(|p| p.ucs_min.0).collect::<Vec<_>>()),
        ucs_vs_r,
        per_aspect_ratio: per,
        cases,
        friction_angle_deg: env.map(|e| e.0.to_degrees()),
        cohesion: env.map(|e| e.1),
        envelope: env.map(|e| e.2),
        biaxial,
    }
}

/// Columns of the sweep table and their units (crack counts are those at the stop).
pub const SWEEP_COLUMNS: [crate::export::table::Unit; 13] = [
    ("aspect_ratio", "-"),
    ("orientation_deg", "deg"),
    ("replica", "-"),
    ("ucs_mpa", "MPa"),
    ("young_modulus_gpa", "GPa"),
    ("poisson_ratio", "-"),
    ("peak_strain_percent", "%"),
    ("intra_tension_at_stop", "count"),
    ("intra_shear_at_stop", "count"),
    ("inter_tension_at_stop", "count"),
    ("inter_shear_at_stop", "count"),
    ("cracks_at_peak", "count"),
    ("dominant_direction_deg", "deg"),
];

/// The sweep table (one row per case and replica, [`SWEEP_COLUMNS`]) as CSV and Parquet bytes.
pub fn sweep_table(cases: &[CaseRow]) -> Result<(Vec<u8>, Vec<u8>)> {
    use polars::prelude::*;
    let col = |f: &dyn Fn(&CaseRow) -> f64| cases.iter().map(f).collect::<Vec<f64>>();
    let cnt =
        |f: &dyn Fn(&CaseRow) -> usize| cases.iter().map(|c| f(c) as u64).collect::<Vec<u64>>();
    let n = SWEEP_COLUMNS.map(|c| PlSmallStr::from(c.0));
    let mut df = DataFrame::new_infer_height(vec![
        Column::new(n[0].clone(), col(&|c| c.aspect_ratio)),
        Column::new(n[1].clone(), col(&|c| c.orientation_deg)),
        Column::new(
            n[2].clone(),
            cases.iter().map(|c| c.replica).collect::<Vec<u32>>(),
        ),
        Column::new(n[3].clone(), col(&|c| c.ucs.peak_stress * 1e-6)),
        Column::new(n[4].clone(), col(&|c| c.ucs.young_modulus * 1e-9)),
        Column::new(n[5].clone(), col(&|c| c.ucs.poisson_ratio)),
        Column::new(n[6].clone(), col(&|c| 100.0 * c.ucs.peak_strain)),
        Column::new(
            n[7].clone(),
            cnt(&|c| c.classification.at_stop.intra_tension),
        ),
        Column::new(n[8].clone(), cnt(&|c| c.classification.at_stop.intra_shear)),
        Column::new(
            n[9].clone(),
            cnt(&|c| c.classification.at_stop.inter_tension),
        ),
        Column::new(
            n[10].clone(),
            cnt(&|c| c.classification.at_stop.inter_shear),
        ),
        Column::new(n[11].clone(), cnt(&|c| c.classification.at_peak.total())),
        Column::new(
            n[12].clone(),
            col(&|c| c.classification.dominant_deg.unwrap_or(f64::NAN)),
        ),
    ])
    .map_err(|e| Error::Output {
        file: "sweep table".into(),
        what: e.to_string(),
    })?;
    crate::export::table::csv_and_parquet(&mut df, "sweep table", &SWEEP_COLUMNS)
}
