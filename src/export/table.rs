//! Tables for users: one data frame written as CSV and as Parquet, the Parquet file carrying the
//! unit of every column in its key–value metadata (key `units`, a JSON object column → unit), so a
//! reader of either file gets the same columns and the same integer types. An exported Parquet
//! file ([`export_parquet`], [`exported`]) also carries each column's unit in its Arrow field
//! metadata (key `unit`), where pyarrow and pandas show it (`schema.field(c).metadata`); the
//! stages' cached tables keep the file-level key only, so that adding the field metadata changed
//! the exporting figures stage and no cached test.

use crate::error::{Error, Result};
use polars::prelude::*;
use std::collections::BTreeMap;

/// A column's name and unit (`"-"` for dimensionless, `"count"` for counts).
pub type Unit = (&'static str, &'static str);

/// CSV and Parquet bytes of `df` (the cached format, [`parquet`]); `file` names the table in
/// errors.
pub fn csv_and_parquet(
    df: &mut DataFrame,
    file: &str,
    units: &[Unit],
) -> Result<(Vec<u8>, Vec<u8>)> {
    let mut csv = Vec::new();
    CsvWriter::new(&mut csv)
        .finish(df)
        .map_err(|e| failure(file, e))?;
    Ok((csv, parquet(df, file, units)?))
}

/// Parquet bytes of `df` with the units of its columns in the key–value metadata (`units`).
pub fn parquet(df: &mut DataFrame, file: &str, units: &[(&str, &str)]) -> Result<Vec<u8>> {
    write(df, file, units, false)
}

/// Parquet bytes of `df` for users: [`parquet`]'s `units` key and each column's unit in its
/// Arrow field metadata.
pub fn export_parquet(df: &mut DataFrame, file: &str, units: &[(&str, &str)]) -> Result<Vec<u8>> {
    write(df, file, units, true)
}

/// A cached Parquet table (written by [`parquet`]) as an exported one: the same frame, written
/// by [`export_parquet`] with the units of its `units` key. A file without that key is an error
/// naming `file`.
pub fn exported(cached: &[u8], file: &str) -> Result<Vec<u8>> {
    let mut reader = ParquetReader::new(std::io::Cursor::new(cached.to_vec()));
    let units = reader
        .get_metadata()
        .map_err(|e| failure(file, e))?
        .key_value_metadata()
        .iter()
        .flatten()
        .find(|kv| kv.key == "units")
        .and_then(|kv| kv.value.clone())
        .ok_or_else(|| Error::Output {
            file: file.into(),
            what: "no `units` key in the Parquet metadata".into(),
        })?;
    let units: BTreeMap<String, String> =
        serde_json::from_str(&units).map_err(|e| Error::Output {
            file: file.into(),
            what: format!("the `units` key is not a JSON object of strings: {e}"),
        })?;
    let mut df = reader.finish().map_err(|e| failure(file, e))?;
    let units: Vec<(&str, &str)> = units
        .iter()
        .map(|(c, u)| (c.as_str(), u.as_str()))
        .collect();
    export_parquet(&mut df, file, &units)
}

fn failure(file: &str, e: PolarsError) -> Error {
    Error::Output {
        file: file.into(),
        what: e.to_string(),
    }
}

/// `df` as Parquet with the `units` key, and with each listed column's unit in its Arrow field
/// metadata when `field_units`. polars' writer derives the Arrow schema (the `ARROW:schema` key)
/// from the frame and has no field metadata; handed a key of that name, it writes it instead of
/// its own, so the schema is built here the way polars builds it, plus the units.
fn write(
    df: &mut DataFrame,
    file: &str,
    units: &[(&str, &str)],
    field_units: bool,
) -> Result<Vec<u8>> {
    let unit_map = units
        .iter()
        .map(|(c, u)| format!("{}:{}", json_string(c), json_string(u)))
        .collect::<Vec<_>>()
        .join(",");
    let mut metadata = vec![("units".to_string(), format!("{{{unit_map}}}"))];
    if field_units {
        let schema: ArrowSchema = df
            .schema()
            .iter_fields()
            .map(|f| {
                let mut field = f
                    .dtype()
                    .to_arrow_field(f.name().clone(), CompatLevel::newest());
                if let Some((_, u)) = units.iter().find(|(c, _)| *c == f.name().as_str()) {
                    field = field.with_metadata(BTreeMap::from([("unit".into(), (*u).into())]));
                }
                (field.name.clone(), field)
            })
            .collect();
        let key = polars_parquet::write::schema_to_metadata_key(&schema);
        let value = key.value.expect("the Arrow schema key has a value");
        metadata.insert(0, (key.key, value));
    }
    let mut pq = Vec::new();
    ParquetWriter::new(&mut pq)
        .with_key_value_metadata(Some(KeyValueMetadata::from_static(metadata)))
        .finish(df)
        .map_err(|e| failure(file, e))?;
    Ok(pq)
}

/// Units a table header may end in, in parentheses ("(paper)" is not one).
const UNITS: [&str; 9] = ["-", "GPa", "MPa", "Pa", "°", "%", "m", "s", "m/s"];

/// A text table as Parquet: a column whose every cell is a number is Float64, any other is
/// String; each column's unit is the `(…)` at the end of its header or its unit suffix (`_deg`,
/// `_mpa`, …), `-` without either (Table 2's value columns: each row's unit is in its first
/// cell). For the Parquet copies of the figure tables, whose CSV is
/// written as text; an exported file ([`export_parquet`]).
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
    let mut df = DataFrame::new(rows.len(), columns).map_err(|e| failure(file, e))?;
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
    export_parquet(&mut df, file, &borrowed)
}

fn json_string(s: &str) -> String {
    serde_json::to_string(s).expect("a string serialises")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame() -> DataFrame {
        let columns = vec![
            Column::new("stress_pa".into(), [1.5e6, -2.25e7]),
            Column::new("cracks".into(), [3u64, 7]),
        ];
        DataFrame::new(2, columns).unwrap()
    }

    #[test]
    fn an_exported_table_keeps_its_frame_and_gains_its_units_per_field() {
        let units = [("stress_pa", "Pa"), ("cracks", "count")];
        let cached = parquet(&mut frame(), "t", &units).unwrap();
        let out = exported(&cached, "t").unwrap();
        let mut reader = ParquetReader::new(std::io::Cursor::new(out));
        let schema = reader.schema().unwrap();
        for (column, unit) in units {
            let field = schema.get(column).unwrap();
            let md = field.metadata.as_ref().expect("field metadata");
            assert_eq!(md.get("unit").map(|u| u.as_str()), Some(unit), "{column}");
        }
        let back = reader.finish().unwrap();
        assert!(back.equals(&frame()));
        // The cached format has no field metadata: the figures stage adds it.
        let schema = ParquetReader::new(std::io::Cursor::new(cached))
            .schema()
            .unwrap();
        assert!(schema.iter_values().all(|f| f.metadata.is_none()));
    }

    #[test]
    fn a_cached_table_without_its_units_key_is_an_error_naming_it() {
        let mut pq = Vec::new();
        ParquetWriter::new(&mut pq).finish(&mut frame()).unwrap();
        let e = exported(&pq, "cache/ucs/x/history.parquet")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("cache/ucs/x/history.parquet") && e.contains("units"),
            "{e}"
        );
    }
}
