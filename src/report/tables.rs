//! A figure table's CSV as a Markdown table (an HTML table in `report.html`), so the report shows
//! the cells the figures stage wrote to the CSV and the SVG, not a second rendering of its data.

use crate::error::{Error, Result};

/// The cells of one CSV line as `plot::table::Table::csv` writes it: a cell holding a comma or a
/// quote is quoted, its quotes doubled; no cell holds a line break.
fn cells(line: &str) -> Option<Vec<String>> {
    let mut out = Vec::new();
    let mut chars = line.chars().peekable();
    loop {
        let mut cell = String::new();
        if chars.peek() == Some(&'"') {
            chars.next();
            loop {
                match chars.next()? {
                    '"' if chars.peek() == Some(&'"') => {
                        chars.next();
                        cell.push('"');
                    }
                    '"' => break,
                    c => cell.push(c),
                }
            }
            if !matches!(chars.peek(), None | Some(',')) {
                return None;
            }
        } else {
            while let Some(&c) = chars.peek() {
                if c == ',' {
                    break;
                }
                cell.push(c);
                chars.next();
            }
        }
        out.push(cell);
        if chars.next().is_none() {
            return Some(out);
        }
    }
}

/// `csv` (header line first) as a Markdown table; `file` names it in errors. A `|` in a cell is
/// escaped so it cannot split the cell.
pub fn markdown_table(csv: &str, file: &str) -> Result<String> {
    let bad = |what: String| Error::Output {
        file: file.into(),
        what,
    };
    let mut lines = csv.lines();
    let header = lines
        .next()
        .and_then(cells)
        .ok_or_else(|| bad("no header line".into()))?;
    let row = |r: &[String]| {
        let r: Vec<String> = r.iter().map(|c| c.replace('|', "\\|")).collect();
        format!("| {} |\n", r.join(" | "))
    };
    let mut md = row(&header);
    md.push_str(&format!("|{}\n", "---|".repeat(header.len())));
    for (n, line) in lines.enumerate() {
        let r = cells(line).ok_or_else(|| bad(format!("line {}: unbalanced quotes", n + 2)))?;
        if r.len() != header.len() {
            return Err(bad(format!(
                "line {}: {} cells, the header has {}",
                n + 2,
                r.len(),
                header.len()
            )));
        }
        md.push_str(&row(&r));
    }
    Ok(md)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::table::Table;

    #[test]
    fn a_table_written_as_csv_reads_back_cell_for_cell() {
        let t = Table {
            title: "t".into(),
            header: Table::header(&["group", "c (MPa)", "note"]),
            rows: vec![
                vec!["AF–Pl (SJM)".into(), "99.3".into(), "a, b".into()],
                vec!["Q".into(), "–".into(), "say \"x\" | y".into()],
            ],
        };
        let md = markdown_table(&t.csv(), "t.csv").unwrap();
        assert_eq!(
            md,
            "| group | c (MPa) | note |\n|---|---|---|\n| AF–Pl (SJM) | 99.3 | a, b |\n\
             | Q | – | say \"x\" \\| y |\n"
        );
    }

    #[test]
    fn a_ragged_or_unbalanced_csv_is_refused_with_its_line() {
        let e = markdown_table("a,b\n1,2,3\n", "x.csv").unwrap_err();
        assert!(
            e.to_string().contains("x.csv") && e.to_string().contains("line 2"),
            "{e}"
        );
        let e = markdown_table("a,b\n\"1,2\n", "x.csv").unwrap_err();
        assert!(e.to_string().contains("unbalanced"), "{e}");
    }
}
