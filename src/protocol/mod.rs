//! Laboratory tests between rigid frictionless platens: uniaxial compression (UCS) and the
//! Brazilian disc test, with their stop rule and measurements; and direct tension between grips.

pub mod biaxial;
pub mod brazilian;
pub mod direct_tension;
pub mod platens;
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

/// A test history as CSV and Parquet (SI units; [`HISTORY_COLUMNS`]): per sample the window means
/// of strain and stress (platen force over `area` [m]), and the cracks so far, in all and by class
/// (intra-granular = flat joint, inter-granular = smooth joint; tension or shear).
pub fn history_tables(
    samples: &[Sample],
    catalog: &[crate::record::BreakEvent],
    area: f64,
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
    let mut df = DataFrame::new_infer_height(columns).map_err(|e| crate::error::Error::Output {
        file: file.into(),
        what: e.to_string(),
    })?;
    crate::export::table::csv_and_parquet(&mut df, file, &HISTORY_COLUMNS)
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
