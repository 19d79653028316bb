//! ASCII DXF (R12 layout) for import into PFC or CAD: `999` comment lines saying which grains
//! were dropped; a HEADER with `$INSUNITS` = 6 (metres); a LAYER table with one layer per mineral
//! (named by its short label, coloured by an AutoCAD colour index close to the figures' colour);
//! one closed POLYLINE per grain on its mineral's layer, carrying its grain id as XDATA of the
//! application `GBM2D` (group 1071, the ids of the specimen's balls).

use super::grains::GrainExport;
use std::fmt::Write;

/// Registered application name of the XDATA.
pub const APP: &str = "GBM2D";

/// AutoCAD colour index per mineral (salmon, blue-grey, pale grey, brown, then a cycle).
fn colour(k: usize) -> u8 {
    const ACI: [u8; 8] = [11, 151, 9, 34, 3, 6, 2, 8];
    ACI[k % ACI.len()]
}

/// Write the exported grains.
pub fn write(grains: &GrainExport, shorts: &[&str]) -> String {
    let mut s = String::new();
    for line in grains.header() {
        let _ = write!(s, "999\n{line}\n");
    }
    s.push_str("0\nSECTION\n2\nHEADER\n9\n$ACADVER\n1\nAC1009\n9\n$INSUNITS\n70\n6\n0\nENDSEC\n");
    s.push_str("0\nSECTION\n2\nTABLES\n");
    s.push_str("0\nTABLE\n2\nLTYPE\n70\n1\n0\nLTYPE\n2\nCONTINUOUS\n70\n0\n3\nSolid line\n72\n65\n73\n0\n40\n0.0\n0\nENDTAB\n");
    let _ = write!(s, "0\nTABLE\n2\nLAYER\n70\n{}\n", shorts.len());
    for (k, short) in shorts.iter().enumerate() {
        let _ = write!(
            s,
            "0\nLAYER\n2\n{short}\n70\n0\n62\n{}\n6\nCONTINUOUS\n",
            colour(k)
        );
    }
    s.push_str("0\nENDTAB\n");
    let _ = write!(
        s,
        "0\nTABLE\n2\nAPPID\n70\n1\n0\nAPPID\n2\n{APP}\n70\n0\n0\nENDTAB\n"
    );
    s.push_str("0\nENDSEC\n0\nSECTION\n2\nENTITIES\n");
    for g in &grains.kept {
        let layer = shorts[g.mineral as usize];
        let _ = write!(
            s,
            "0\nPOLYLINE\n8\n{layer}\n66\n1\n70\n1\n1001\n{APP}\n1071\n{}\n",
            g.id
        );
        for v in &g.polygon {
            let _ = write!(
                s,
                "0\nVERTEX\n8\n{layer}\n10\n{:e}\n20\n{:e}\n30\n0.0\n",
                v[0], v[1]
            );
        }
        s.push_str("0\nSEQEND\n");
    }
    s.push_str("0\nENDSEC\n0\nEOF\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::grains::ExportGrain;

    /// (group code, value) pairs, the way a DXF reader tokenises the file.
    fn pairs(s: &str) -> Vec<(i32, &str)> {
        let l: Vec<&str> = s.lines().collect();
        assert_eq!(l.len() % 2, 0, "a DXF file is code/value line pairs");
        l.chunks(2)
            .map(|c| (c[0].trim().parse().expect("group code"), c[1]))
            .collect()
    }

    #[test]
    fn every_grain_is_a_closed_polyline_on_its_mineral_layer_with_its_id() {
        let e = GrainExport::new(
            vec![
                ExportGrain {
                    id: 3,
                    mineral: 1,
                    polygon: vec![[0.0, 0.0], [1e-3, 0.0], [0.0, 1e-3]],
                },
                ExportGrain {
                    id: 8,
                    mineral: 0,
                    polygon: vec![[0.0, 0.0], [-1e-3, 0.0], [0.0, -1e-3]],
                },
            ],
            &[3, 8],
        );
        let text = write(&e, &["AF", "Pl"]);
        let p = pairs(&text);
        let at = |k: usize, code: i32| p[k..].iter().find(|x| x.0 == code).unwrap().1;
        let header = p.iter().position(|x| *x == (9, "$INSUNITS")).unwrap();
        assert_eq!(p[header + 1], (70, "6"));
        let layers: Vec<&str> = (0..p.len())
            .filter(|&k| p[k] == (0, "LAYER"))
            .map(|k| at(k, 2))
            .collect();
        assert_eq!(layers, ["AF", "Pl"]);
        let polylines: Vec<(&str, &str, &str)> = (0..p.len())
            .filter(|&k| p[k] == (0, "POLYLINE"))
            .map(|k| (at(k, 8), at(k, 70), at(k, 1071)))
            .collect();
        assert_eq!(polylines, [("Pl", "1", "3"), ("AF", "1", "8")]);
        assert_eq!(p.iter().filter(|x| **x == (0, "VERTEX")).count(), 6);
        assert_eq!(p.last(), Some(&(0, "EOF")));
    }
}
