//! A test's load history: one row per sampled window, with named columns ([`COLUMNS`], and
//! [`BIAXIAL_COLUMNS`] for a biaxial test), written for users as CSV and Parquet (units in the
//! Parquet metadata) and read back by column name, not position.

use super::Sample;
use crate::contact::Mode;
use crate::error::{Error, Result};
use crate::export::table::Unit;
use crate::record::BreakEvent;

/// Columns of a test history and their units.
pub const COLUMNS: [Unit; 10] = [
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

/// Columns a biaxial history adds after [`COLUMNS`] (whose `stress_pa` is then the deviator
/// σ1 − σ3, the platen force over the area).
pub const BIAXIAL_COLUMNS: [Unit; 2] = [("axial_stress_pa", "Pa"), ("confining_stress_pa", "Pa")];

/// One sampled window of a test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    /// Step at the end of the window [-].
    pub step: u64,
    /// Model time [s].
    pub time: f64,
    /// Window-mean axial strain, compression positive [-].
    pub axial_strain: f64,
    /// Window-mean lateral strain [-].
    pub lateral_strain: f64,
    /// Window-mean platen force over the area [Pa].
    pub stress: f64,
    /// Cracks so far [-].
    pub cracks: u64,
    /// Cracks so far by class: intra-granular tension, shear, inter-granular tension, shear [-].
    pub classes: [u64; 4],
}

/// A test's history.
#[derive(Debug, Clone, PartialEq)]
pub struct History {
    /// The rows, in time order.
    pub rows: Vec<Row>,
    /// σ3 of a biaxial test, the servo's target [Pa].
    pub confining_stress: Option<f64>,
}

/// One curve point read back: (axial strain, lateral strain, stress [Pa]).
pub type CurvePoint = (f64, f64, f64);

impl History {
    /// The history of a test's samples: stress = platen force over `area` [m], cracks so far in
    /// all and by class (intra-granular = same grain; tension or shear) from the crack
    /// `catalog`; with a confining stress σ3 [Pa] a biaxial test's.
    pub fn of(
        samples: &[Sample],
        catalog: &[BreakEvent],
        area: f64,
        confining_stress: Option<f64>,
    ) -> History {
        let (mut seen, mut count) = (0, [0u64; 4]);
        let rows = samples
            .iter()
            .map(|x| {
                for e in &catalog[seen..x.cracks.min(catalog.len())] {
                    let inter = usize::from(e.inter_granular());
                    count[2 * inter + usize::from(e.mode == Mode::Shear)] += 1;
                }
                seen = seen.max(x.cracks.min(catalog.len()));
                Row {
                    step: x.step,
                    time: x.time,
                    axial_strain: x.axial_strain,
                    lateral_strain: x.lateral_strain,
                    stress: x.force / area,
                    cracks: x.cracks as u64,
                    classes: count,
                }
            })
            .collect();
        History {
            rows,
            confining_stress,
        }
    }

    /// The history as CSV and Parquet (SI units); `file` names it in errors. A biaxial history
    /// adds σ1 = σ3 + the platen stress and σ3 ([`BIAXIAL_COLUMNS`]).
    pub fn tables(&self, file: &str) -> Result<(Vec<u8>, Vec<u8>)> {
        use polars::prelude::{Column, DataFrame};
        let n = COLUMNS.map(|c| polars::prelude::PlSmallStr::from(c.0));
        let f = |g: &dyn Fn(&Row) -> f64| self.rows.iter().map(g).collect::<Vec<f64>>();
        let u = |g: &dyn Fn(&Row) -> u64| self.rows.iter().map(g).collect::<Vec<u64>>();
        let mut columns = vec![
            Column::new(n[0].clone(), u(&|x| x.step)),
            Column::new(n[1].clone(), f(&|x| x.time)),
            Column::new(n[2].clone(), f(&|x| x.axial_strain)),
            Column::new(n[3].clone(), f(&|x| x.lateral_strain)),
            Column::new(n[4].clone(), f(&|x| x.stress)),
            Column::new(n[5].clone(), u(&|x| x.cracks)),
        ];
        for k in 0..4 {
            columns.push(Column::new(n[6 + k].clone(), u(&|x| x.classes[k])));
        }
        let mut units = COLUMNS.to_vec();
        if let Some(s3) = self.confining_stress {
            units.extend(BIAXIAL_COLUMNS);
            columns.push(Column::new(
                BIAXIAL_COLUMNS[0].0.into(),
                f(&|x| s3 + x.stress),
            ));
            columns.push(Column::new(
                BIAXIAL_COLUMNS[1].0.into(),
                vec![s3; self.rows.len()],
            ));
        }
        let mut df = DataFrame::new_infer_height(columns).map_err(|e| Error::Output {
            file: file.into(),
            what: e.to_string(),
        })?;
        crate::export::table::csv_and_parquet(&mut df, file, &units)
    }

    /// The stress–strain curve of a history CSV written by [`History::tables`], read by column
    /// name; `file` names it in errors.
    pub fn curve_from_csv(bytes: &[u8], file: &str) -> Result<Vec<CurvePoint>> {
        let bad = |what: String| Error::Upstream {
            stage: "history reader",
            file: file.into(),
            what,
        };
        let text = std::str::from_utf8(bytes).map_err(|e| bad(e.to_string()))?;
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
        let column = |name: &str| {
            header
                .iter()
                .position(|h| *h == name)
                .ok_or_else(|| bad(format!("no column {name}")))
        };
        let at = [
            column(COLUMNS[2].0)?,
            column(COLUMNS[3].0)?,
            column(COLUMNS[4].0)?,
        ];
        lines
            .enumerate()
            .map(|(k, line)| {
                let cells: Vec<&str> = line.split(',').collect();
                let value = |c: usize| {
                    cells
                        .get(c)
                        .and_then(|x| x.parse::<f64>().ok())
                        .ok_or_else(|| {
                            bad(format!(
                                "line {}: column {} is not a number",
                                k + 2,
                                header[c]
                            ))
                        })
                };
                Ok((value(at[0])?, value(at[1])?, value(at[2])?))
            })
            .collect()
    }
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
        let (csv, _) = History::of(&samples, &[], 0.05, Some(10e6))
            .tables("t")
            .unwrap();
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
        let (ucs, _) = History::of(&samples, &[], 0.05, None).tables("t").unwrap();
        assert!(!String::from_utf8(ucs).unwrap().contains("axial_stress_pa"));
    }

    /// The curve read back from the CSV is the one written, bit for bit, found by column name.
    #[test]
    fn the_curve_reads_back_from_the_csv_by_column_name() {
        let samples: Vec<Sample> = (1..=5)
            .map(|k| Sample {
                step: 100 * k,
                time: 1e-6 * k as f64,
                axial_strain: 1.234_567_891e-4 * k as f64,
                force: 3.3e5 * (k as f64).sqrt(),
                lateral_strain: -2.1e-5 * k as f64,
                cracks: k as usize,
            })
            .collect();
        let h = History::of(&samples, &[], 0.05, None);
        let (csv, _) = h.tables("t").unwrap();
        let curve = History::curve_from_csv(&csv, "t").unwrap();
        let written: Vec<CurvePoint> = h
            .rows
            .iter()
            .map(|r| (r.axial_strain, r.lateral_strain, r.stress))
            .collect();
        assert_eq!(curve, written);
        let e = History::curve_from_csv(b"step,time_s\n1,0\n", "h.csv").unwrap_err();
        assert!(
            e.to_string().contains("h.csv") && e.to_string().contains("axial_strain"),
            "{e}"
        );
    }
}
