//! Minimal ASCII DXF (R12 entities section): one closed POLYLINE per grain on a layer named after
//! its mineral. Coordinates in metres.

/// Write grains (mineral index, polygon [m]).
pub fn write(grains: &[(u8, Vec<[f64; 2]>)], shorts: &[&str]) -> String {
    let mut s = String::from("0\nSECTION\n2\nENTITIES\n");
    for (m, p) in grains {
        s.push_str(&format!(
            "0\nPOLYLINE\n8\n{}\n66\n1\n70\n1\n",
            shorts[*m as usize]
        ));
        for v in p {
            s.push_str(&format!(
                "0\nVERTEX\n8\n{}\n10\n{:e}\n20\n{:e}\n30\n0.0\n",
                shorts[*m as usize], v[0], v[1]
            ));
        }
        s.push_str("0\nSEQEND\n");
    }
    s.push_str("0\nENDSEC\n0\nEOF\n");
    s
}
