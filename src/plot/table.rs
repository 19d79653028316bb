//! Tables as SVG (for the report) and CSV (for analysis), from one row-major description.

use super::style::{FONT, LABEL_SIZE, TITLE_SIZE};

/// A table: header and rows of already formatted cells.
pub struct Table {
    /// Title.
    pub title: String,
    /// Column headers.
    pub header: Vec<String>,
    /// Rows.
    pub rows: Vec<Vec<String>>,
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

impl Table {
    /// Column headers from string slices.
    pub fn header(cells: &[&str]) -> Vec<String> {
        cells.iter().map(|s| s.to_string()).collect()
    }

    /// Add the table to `out` as `<stem>.svg`, `<stem>.csv` and `<stem>.parquet` (numeric
    /// columns as numbers, units from the headers: [`crate::export::table::text_table`]).
    pub fn insert_into(
        &self,
        out: &mut std::collections::BTreeMap<String, Vec<u8>>,
        stem: &str,
    ) -> crate::error::Result<()> {
        out.insert(format!("{stem}.svg"), self.svg().into_bytes());
        out.insert(format!("{stem}.csv"), self.csv().into_bytes());
        let file = format!("{stem}.parquet");
        let pq = crate::export::table::text_table(&file, &self.header, &self.rows)?;
        out.insert(file, pq);
        Ok(())
    }

    /// CSV text (cells containing a comma or quote are quoted).
    pub fn csv(&self) -> String {
        let cell = |c: &str| {
            if c.contains(',') || c.contains('"') {
                format!("\"{}\"", c.replace('"', "\"\""))
            } else {
                c.to_string()
            }
        };
        let mut s = String::new();
        for r in std::iter::once(&self.header).chain(&self.rows) {
            s.push_str(&r.iter().map(|c| cell(c)).collect::<Vec<_>>().join(","));
            s.push('\n');
        }
        s
    }

    /// SVG text: fixed row height, column widths from the longest cell (≈ 0.6 em per character),
    /// the whole at least as wide as the title.
    pub fn svg(&self) -> String {
        let char_w = 0.62 * LABEL_SIZE as f64;
        let ncol = self.header.len();
        let widths: Vec<f64> = (0..ncol)
            .map(|c| {
                std::iter::once(&self.header)
                    .chain(&self.rows)
                    .map(|r| r.get(c).map(|s| s.chars().count()).unwrap_or(0))
                    .max()
                    .unwrap_or(1) as f64
                    * char_w
                    + 16.0
            })
            .collect();
        let row_h = LABEL_SIZE as f64 * 1.8;
        // Wide enough for the title too (≈ 0.62 em per character, as for the cells).
        let title_w = self.title.chars().count() as f64 * 0.62 * TITLE_SIZE as f64 + 20.0;
        let width = (widths.iter().sum::<f64>() + 20.0).max(title_w);
        let height = row_h * (self.rows.len() + 1) as f64 + 50.0;
        let mut s = format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width:.0}\" height=\"{height:.0}\" viewBox=\"0 0 {width:.0} {height:.0}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
        );
        s.push_str(&format!(
            "<text x=\"10\" y=\"24\" font-family=\"{FONT}\" font-size=\"{TITLE_SIZE}\">{}</text>\n",
            escape(&self.title)
        ));
        for (k, r) in std::iter::once(&self.header).chain(&self.rows).enumerate() {
            let y = 40.0 + row_h * k as f64;
            if k == 0 {
                s.push_str(&format!("<rect x=\"10\" y=\"{y:.1}\" width=\"{:.1}\" height=\"{row_h:.1}\" fill=\"#e8eef6\"/>\n", width - 20.0));
            } else if k % 2 == 0 {
                s.push_str(&format!("<rect x=\"10\" y=\"{y:.1}\" width=\"{:.1}\" height=\"{row_h:.1}\" fill=\"#f7f7f7\"/>\n", width - 20.0));
            }
            let mut x = 18.0;
            for (c, cell) in r.iter().enumerate() {
                let weight = if k == 0 { " font-weight=\"bold\"" } else { "" };
                s.push_str(&format!(
                    "<text x=\"{x:.1}\" y=\"{:.1}\" font-family=\"{FONT}\" font-size=\"{LABEL_SIZE}\"{weight}>{}</text>\n",
                    y + row_h * 0.68,
                    escape(cell)
                ));
                x += widths[c];
            }
        }
        s.push_str("</svg>\n");
        s
    }
}
