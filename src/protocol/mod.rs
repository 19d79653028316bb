//! Laboratory tests between rigid frictionless platens: uniaxial compression (UCS) and the
//! Brazilian disc test, with their stop rule and measurements; and direct tension between grips.

pub mod biaxial;
pub mod brazilian;
pub mod direct_tension;
pub mod platens;
pub mod rate;
pub mod uniaxial;

pub use platens::{PlatenRun, Sample, StopReason};

use crate::error::Result;

/// Columns of a test history and their units.
pub const HISTORY_COLUMNS: [crate::export::table::Unit; 10] = [
    ("step", "count"),
    ("time_s", "s"),
    ("axial_strain", "-"),
    ("lateral_strain", "-"),
    ("stress_pa", "Pa"),
    ("cracks", "count"),
    ("intra_tension", "count"),
    ("intra_shear", "count"),
    ("inter_tension", "count"),
    ("inter_shear", "count"),
];

/// Columns a biaxial history adds after [`HISTORY_COLUMNS`] (whose `stress_pa` is then the
/// deviator σ1 − σ3, the platen force over the area).
pub const BIAXIAL_COLUMNS: [crate::export::table::Unit; 2] =
    [("axial_stress_pa", "Pa"), ("confining_stress_pa", "Pa")];

/// A test history as CSV and Parquet (SI units; [`HISTORY_COLUMNS`]): per sample the window means
/// of strain and stress (platen force over `area` [m]), and the cracks so far, in all and by class
/// (intra-granular = flat joint, inter-granular = smooth joint; tension or shear). With a
/// confining stress σ3 [Pa] (a biaxial test) also σ1 = σ3 + the platen stress and σ3, the
/// servo's target ([`BIAXIAL_COLUMNS`]).
pub fn history_tables(
    samples: &[Sample],
    catalog: &[crate::record::BreakEvent],
    area: f64,
    confining_stress: Option<f64>,
    file: &str,
) -> Result<(Vec<u8>, Vec<u8>)> {
    use crate::contact::Mode;
    use polars::prelude::{Column, DataFrame};
    let mut classes = vec![[0u64; 4]; samples.len()];
    let (mut seen, mut count) = (0, [0u64; 4]);
    for (x, c) in samples.iter().zip(&mut classes) {
        for e in &catalog[seen..x.cracks.min(catalog.len())] {
            let inter = usize::from(e.inter_granular());
            count[2 * inter + usize::from(e.mode == Mode::Shear)] += 1;
        }
        seen = seen.max(x.cracks.min(catalog.len()));
        *c = count;
    }
    let f = |g: &dyn Fn(&Sample) -> f64| samples.iter().map(g).collect::<Vec<f64>>();
    let n = HISTORY_COLUMNS.map(|c| polars::prelude::PlSmallStr::from(c.0));
    let mut columns = vec![
        Column::new(
            n[0].clone(),
            samples.iter().map(|x| x.step).collect::<Vec<u64>>(),
        ),
        Column::new(n[1].clone(), f(&|x| x.time)),
        Column::new(n[2].clone(), f(&|x| x.axial_strain)),
        Column::new(n[3].clone(), f(&|x| x.lateral_strain)),
        Column::new(n[4].clone(), f(&|x| x.force / area)),
        Column::new(
            n[5].clone(),
            samples
                .iter()
                .map(|x| x.cracks as u64)
                .collect::<Vec<u64>>(),
        ),
    ];
    for k in 0..4 {
        columns.push(Column::new(
            n[6 + k].clone(),
            classes.iter().map(|c| c[k]).collect::<Vec<u64>>(),
        ));
    }
    let mut units = HISTORY_COLUMNS.to_vec();
    if let Some(s3) = confining_stress {
        units.extend(BIAXIAL_COLUMNS);
        columns.push(Column::new(
            BIAXIAL_COLUMNS[0].0.into(),
            f(&|x| s3 + x.force / area),
        ));
        columns.push(Column::new(
            BIAXIAL_COLUMNS[1].0.into(),
            vec![s3; samples.len()],
        ));
    }
    let mut df = DataFrame::new_infer_height(columns).map_err(|e| crate::error::Error::Output {
        file: file.into(),
        what: e.to_string(),
    })?;
    crate::export::table::csv_and_parquet(&mut df, file, &units)
}

/// Parse a history CSV written by [`history_csv`]: (ε_a, ε_l, σ [Pa]) rows.
pub fn parse_history(bytes: &[u8]) -> Vec<(f64, f64, f64)> {
    String::from_utf8_lossy(bytes)
        .lines()
        .skip(1)
        .filter_map(|l| {
            let f: Vec<f64> = l.split(',').filter_map(|x| x.parse().ok()).collect();
            (f.len() >= 5).then(|| (f[2], f[3], f[4]))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A biaxial history names its platen stress as what it is and adds σ1 = σ3 + it and σ3; a
    /// UCS history has neither.
    #[test]
    fn a_biaxial_history_has_sigma1_and_sigma3_columns() {
        let sample = |force| Sample {
            step: 1,
            time: 0.0,
            axial_strain: 0.0,
            force,
            lateral_strain: 0.0,
            cracks: 0,
        };
        let samples = [sample(2.0e6), sample(5.0e6)];
        let (csv, _) = history_tables(&samples, &[], 0.05, Some(10e6), "t").unwrap();
        let text = String::from_utf8(csv).unwrap();
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let at = |name| header.iter().position(|h| *h == name).unwrap();
        let last: Vec<f64> = lines
            .last()
            .unwrap()
            .split(',')
            .map(|x| x.parse().unwrap())
            .collect();
        // 5 MN/m over 0.05 m = 100 MPa of deviator; σ1 = 110 MPa.
        assert_eq!(last[at("stress_pa")], 100e6);
        assert_eq!(last[at("axial_stress_pa")], 110e6);
        assert_eq!(last[at("confining_stress_pa")], 10e6);
        let (ucs, _) = history_tables(&samples, &[], 0.05, None, "t").unwrap();
        assert!(!String::from_utf8(ucs).unwrap().contains("axial_stress_pa"));
    }
}
