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
    Ok((csv, pq))
}

fn json_string(s: &str) -> String {
    serde_json::to_string(s).expect("a string serialises")
}
