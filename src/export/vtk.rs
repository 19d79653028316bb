//! VTK XML PolyData (ASCII): balls as points with radius, grain and mineral; bonds as lines with
//! their kind (0 = flat joint, 1 = smooth joint).

use crate::packing::{AssembledSpecimen, BondKind};
use std::fmt::Write;

/// The assembled specimen as a .vtp document.
pub fn specimen(s: &AssembledSpecimen) -> String {
    let n = s.centres.len();
    let m = s.bonds.len();
    let mut o = String::new();
    let _ = writeln!(
        o,
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\">\n<PolyData>"
    );
    let _ = writeln!(
        o,
        "<Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{n}\" NumberOfLines=\"{m}\">"
    );
    o.push_str("<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
    for c in &s.centres {
        let _ = writeln!(o, "{:e} {:e} 0", c[0], c[1]);
    }
    o.push_str("</DataArray></Points>\n<PointData Scalars=\"radius\">\n");
    o.push_str("<DataArray type=\"Float64\" Name=\"radius\" format=\"ascii\">\n");
    for r in &s.radii {
        let _ = writeln!(o, "{r:e}");
    }
    o.push_str("</DataArray>\n<DataArray type=\"Int32\" Name=\"grain\" format=\"ascii\">\n");
    for g in &s.grain {
        let _ = writeln!(o, "{g}");
    }
    o.push_str("</DataArray>\n<DataArray type=\"Int32\" Name=\"mineral\" format=\"ascii\">\n");
    for g in &s.mineral {
        let _ = writeln!(o, "{g}");
    }
    o.push_str("</DataArray>\n</PointData>\n<CellData Scalars=\"kind\">\n<DataArray type=\"Int32\" Name=\"kind\" format=\"ascii\">\n");
    for _ in 0..n {
        o.push_str("-1\n");
    }
    for b in &s.bonds {
        o.push_str(if matches!(b.kind, BondKind::FlatJoint) {
            "0\n"
        } else {
            "1\n"
        });
    }
    o.push_str("</DataArray>\n</CellData>\n");
    topology(
        &mut o,
        n,
        s.bonds.iter().map(|b| (b.i as usize, b.j as usize)),
    );
    o
}

/// Balls at a snapshot (points with radius and mineral) and the cracks so far (line segments with
/// `law` 0 = flat joint / 1 = smooth joint and `mode` 0 = tension / 1 = shear), as one .vtp.
pub fn snapshot(
    spec: &AssembledSpecimen,
    snap: &crate::protocol::platens::Snapshot,
    cracks: &[crate::record::BreakEvent],
) -> String {
    use crate::contact::{LawKind, Mode};
    let n = snap.centres.len();
    let cracks = &cracks[..snap.cracks.min(cracks.len())];
    let m = cracks.len();
    let mut o = String::new();
    let _ = writeln!(
        o,
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\">\n<PolyData>"
    );
    let _ = writeln!(
        o,
        "<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{n}\" NumberOfLines=\"{m}\">",
        n + 2 * m
    );
    o.push_str("<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
    for c in &snap.centres {
        let _ = writeln!(o, "{:e} {:e} 0", c[0], c[1]);
    }
    for c in cracks {
        let h = 0.5 * c.length;
        let (dx, dy) = (h * c.direction[0], h * c.direction[1]);
        let _ = writeln!(
            o,
            "{:e} {:e} 0\n{:e} {:e} 0",
            c.position[0] - dx,
            c.position[1] - dy,
            c.position[0] + dx,
            c.position[1] + dy
        );
    }
    o.push_str("</DataArray></Points>\n<PointData Scalars=\"radius\">\n<DataArray type=\"Float64\" Name=\"radius\" format=\"ascii\">\n");
    for r in &spec.radii {
        let _ = writeln!(o, "{r:e}");
    }
    for _ in 0..2 * m {
        o.push_str("0\n");
    }
    o.push_str("</DataArray>\n<DataArray type=\"Int32\" Name=\"mineral\" format=\"ascii\">\n");
    for g in &spec.mineral {
        let _ = writeln!(o, "{g}");
    }
    for _ in 0..2 * m {
        o.push_str("-1\n");
    }
    o.push_str("</DataArray>\n</PointData>\n<CellData Scalars=\"law\">\n<DataArray type=\"Int32\" Name=\"law\" format=\"ascii\">\n");
    for _ in 0..n {
        o.push_str("-1\n");
    }
    for c in cracks {
        o.push_str(if c.law == LawKind::SmoothJoint {
            "1\n"
        } else {
            "0\n"
        });
    }
    o.push_str("</DataArray>\n<DataArray type=\"Int32\" Name=\"mode\" format=\"ascii\">\n");
    for _ in 0..n {
        o.push_str("-1\n");
    }
    for c in cracks {
        o.push_str(if c.mode == Mode::Shear { "1\n" } else { "0\n" });
    }
    o.push_str("</DataArray>\n</CellData>\n");
    topology(&mut o, n, (0..m).map(|k| (n + 2 * k, n + 2 * k + 1)));
    o
}

/// Vertex cells for the first `verts` points, line cells for `lines`, and the closing tags.
fn topology(o: &mut String, verts: usize, lines: impl Iterator<Item = (usize, usize)>) {
    o.push_str("<Verts><DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n");
    for k in 0..verts {
        let _ = writeln!(o, "{k}");
    }
    o.push_str("</DataArray><DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n");
    for k in 0..verts {
        let _ = writeln!(o, "{}", k + 1);
    }
    o.push_str("</DataArray></Verts>\n<Lines><DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n");
    let mut count = 0;
    for (a, b) in lines {
        let _ = writeln!(o, "{a} {b}");
        count += 1;
    }
    o.push_str("</DataArray><DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n");
    for k in 0..count {
        let _ = writeln!(o, "{}", 2 * (k + 1));
    }
    o.push_str("</DataArray></Lines>\n</Piece>\n</PolyData>\n</VTKFile>\n");
}
