//! Tables for users: one data frame written as CSV and as Parquet, the Parquet file carrying the
//! unit of every column in its key–value metadata (key `units`, a JSON object column → unit), so a
//! reader of either file gets the same columns and the same integer types.

use crate::error::{Error, Result};
use polars::prelude::*;

/// A column's name and unit (`"-"` for dimensionless, `"count"` for counts).
pub type Unit = (&'static str, &'static str);

/// CSV and Parquet bytes of `df`; `file` names the table in errors.
pub fn csv_and_parquet(
    df: &mut DataFrame,
    file: &str,
    units: &[Unit],
) -> Result<(Vec<u8>, Vec<u8>)> {
    let fail = |e: PolarsError| Error::Output {
        file: file.into(),
        what: e.to_string(),
    };
    let mut csv = Vec::new();
    CsvWriter::new(&mut csv).finish(df).map_err(fail)?;
    Ok((csv, parquet(df, file, units)?))
}

/// Parquet bytes of `df` with the units of its columns in the key–value metadata (`units`).
pub fn parquet(df: &mut DataFrame, file: &str, units: &[(&str, &str)]) -> Result<Vec<u8>> {
    let fail = |e: PolarsError| Error::Output {
        file: file.into(),
        what: e.to_string(),
    };
    let units = units
        .iter()
        .map(|(c, u)| format!("{}:{}", json_string(c), json_string(u)))
        .collect::<Vec<_>>()
        .join(",");
    let mut pq = Vec::new();
    ParquetWriter::new(&mut pq)
        .with_key_value_metadata(Some(KeyValueMetadata::from_static(vec![(
            "units".into(),
            format!("{{{units}}}"),
        )])))
        .finish(df)
        .map_err(fail)?;
    Ok(pq)
}

/// Units a table header may end in, in parentheses ("(paper)" is not one).
const UNITS: [&str; 9] = ["-", "GPa", "MPa", "Pa", "°", "%", "m", "s", "m/s"];

/// A text table as Parquet: a column whose every cell is a number is Float64, any other is
/// String; each column's unit is the `(…)` at the end of its header or its unit suffix (`_deg`,
/// `_mpa`, …), `-` without either (Table 2's value columns: each row's unit is in its first
/// cell). For the Parquet copies of the figure tables, whose CSV is
/// written as text.
pub fn text_table(file: &str, header: &[String], rows: &[Vec<String>]) -> Result<Vec<u8>> {
    let columns: Vec<Column> = header
        .iter()
        .enumerate()
        .map(|(c, name)| {
            let cells: Vec<&str> = rows.iter().map(|r| r[c].as_str()).collect();
            let numbers: Option<Vec<f64>> = cells.iter().map(|x| x.parse().ok()).collect();
            match numbers {
                Some(v) if !v.is_empty() => Column::new(name.as_str().into(), v),
                _ => Column::new(name.as_str().into(), cells),
            }
        })
        .collect();
    let mut df = DataFrame::new(rows.len(), columns).map_err(|e| Error::Output {
        file: file.into(),
        what: e.to_string(),
    })?;
    let units: Vec<(String, String)> = header
        .iter()
        .map(|h| {
            let suffix = [
                ("_deg", "deg"),
                ("_mpa", "MPa"),
                ("_gpa", "GPa"),
                ("_pa", "Pa"),
                ("_m", "m"),
                ("_s", "s"),
            ]
            .into_iter()
            .find(|(s, _)| h.ends_with(s))
            .map(|(_, u)| u);
            let unit = h
                .strip_suffix(')')
                .and_then(|x| x.rsplit_once('('))
                .map(|(_, u)| u)
                .filter(|u| UNITS.contains(u))
                .or(suffix)
                .unwrap_or("-");
            (h.clone(), unit.to_string())
        })
        .collect();
    let borrowed: Vec<(&str, &str)> = units
        .iter()
        .map(|(c, u)| (c.as_str(), u.as_str()))
        .collect();
    parquet(&mut df, file, &borrowed)
}

fn json_string(s: &str) -> String {
    serde_json::to_string(s).expect("a string serialises")
}
