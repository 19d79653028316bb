//! Voronoi ("Tyson") cells of the mineral seeds, built with spade's Delaunay triangulation.
//!
//! Outer Voronoi cells are unbounded. The seeds are mirrored across the four sides of the domain
//! rectangle; afterwards every original cell is bounded and equals its cell clipped to the domain
//! exactly (the mirror images make the domain sides perpendicular bisectors), so the cells tile the
//! domain. Cell vertices are ordered by angle around the site, not by spade's edge iteration order.

use super::Point;
use crate::error::{Error, Result};
use spade::{DelaunayTriangulation, Point2, Triangulation};

/// A bounded Voronoi cell.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Cell {
    /// Site (seed centre) [m].
    pub site: Point,
    /// Vertices, counter-clockwise [m].
    pub vertices: Vec<Point>,
    /// `neighbours[k]` is the cell across edge (vertices[k], vertices[k+1]); `None` on the domain edge.
    pub neighbours: Vec<Option<u32>>,
}

/// The Delaunay triangulation of `sites` and their mirror images across the four sides of
/// `[-hx, hx] × [-hy, hy]`; the first `sites.len()` vertices are the sites.
fn mirrored(sites: &[Point], hx: f64, hy: f64) -> Result<DelaunayTriangulation<Point2<f64>>> {
    let n = sites.len();
    let mut pts = Vec::with_capacity(5 * n);
    pts.extend(sites.iter().map(|p| Point2::new(p[0], p[1])));
    for p in sites {
        pts.push(Point2::new(2.0 * hx - p[0], p[1]));
        pts.push(Point2::new(-2.0 * hx - p[0], p[1]));
        pts.push(Point2::new(p[0], 2.0 * hy - p[1]));
        pts.push(Point2::new(p[0], -2.0 * hy - p[1]));
    }
    let dt = DelaunayTriangulation::<Point2<f64>>::bulk_load_stable(pts).map_err(|e| {
        Error::Geometry {
            stage: "tessellate",
            what: format!("Delaunay triangulation failed: {e:?}"),
        }
    })?;
    if dt.num_vertices() != 5 * n {
        return Err(Error::Geometry {
            stage: "tessellate",
            what: format!(
                "{} duplicate seed points were dropped by the triangulation",
                5 * n - dt.num_vertices()
            ),
        });
    }
    Ok(dt)
}

/// Mirrored seeds are cocircular in pairs, which creates zero-length edges. Dropping the start
/// vertex and the neighbour of each such edge keeps every remaining edge paired with its cell.
fn without_zero_edges(
    vertices: Vec<Point>,
    neighbours: Vec<Option<u32>>,
    scale: f64,
) -> (Vec<Point>, Vec<Option<u32>>) {
    let m = vertices.len();
    let keep: Vec<bool> = (0..m)
        .map(|k| {
            let (a, b) = (vertices[k], vertices[(k + 1) % m]);
            (a[0] - b[0]).abs() + (a[1] - b[1]).abs() >= 1e-12 * scale
        })
        .collect();
    (kept(vertices, &keep), kept(neighbours, &keep))
}

/// The items of `v` whose `keep` flag is set.
fn kept<T>(v: Vec<T>, keep: &[bool]) -> Vec<T> {
    v.into_iter()
        .zip(keep)
        .filter(|(_, k)| **k)
        .map(|(v, _)| v)
        .collect()
}

/// Voronoi cells of `sites` inside the rectangle `[-hx, hx] × [-hy, hy]`; sites must lie inside.
pub fn cells(sites: &[Point], hx: f64, hy: f64) -> Result<Vec<Cell>> {
    let n = sites.len();
    let dt = mirrored(sites, hx, hy)?;
    let scale = hx.max(hy);
    let mut out = Vec::with_capacity(n);
    for v in dt.vertices().take(n) {
        let idx = v.fix().index();
        debug_assert!(idx < n);
        let s = v.position();
        // (angle of neighbour direction, neighbour index, circumcentre of the face left of the edge)
        let mut fan: Vec<(f64, usize, Point)> = Vec::new();
        for e in v.out_edges() {
            let to = e.to();
            let tp = to.position();
            let face = e.face().as_inner().ok_or_else(|| Error::Geometry {
                stage: "tessellate",
                what: format!("cell of seed {idx} is unbounded after mirroring"),
            })?;
            let c = face.circumcenter();
            fan.push(((tp.y - s.y).atan2(tp.x - s.x), to.fix().index(), [c.x, c.y]));
        }
        fan.sort_by(|a, b| a.0.total_cmp(&b.0));
        // Vertex k is left of edge k; the cell edge from vertex k to k+1 is dual to Delaunay edge k+1.
        let m = fan.len();
        let mut vertices = Vec::with_capacity(m);
        let mut neighbours = Vec::with_capacity(m);
        for k in 0..m {
            let next = fan[(k + 1) % m].1;
            vertices.push(fan[k].2);
            neighbours.push(if next < n { Some(next as u32) } else { None });
        }
        let (vertices, neighbours) = without_zero_edges(vertices, neighbours, scale);
        out.push(Cell {
            site: [s.x, s.y],
            vertices,
            neighbours,
        });
    }
    Ok(out)
}

/// The tessellation of one replica.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Tessellation {
    /// Domain half-width [m].
    pub half_width: f64,
    /// Domain half-height [m].
    pub half_height: f64,
    /// Mineral seed discs.
    pub seeds: Vec<super::seeds::Seed>,
    /// Voronoi cells, index = seed index.
    pub cells: Vec<Cell>,
}

/// Measured properties.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct TessellationStats {
    /// Number of cells.
    pub cells: usize,
    /// Sum of cell areas over domain area − 1 [-].
    pub tiling_error: f64,
    /// Per mineral: seed-disc area fraction [-].
    pub seed_fractions: Vec<f64>,
    /// Per mineral: cell area fraction over the whole domain [-].
    pub cell_fractions: Vec<f64>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::polygon::area;

    #[test]
    fn cells_tile_the_domain_and_neighbours_are_mutual() {
        let mut rng = crate::rng::stream(3, "test", "voronoi", 0);
        let sites: Vec<Point> = (0..300)
            .map(|_| {
                [
                    crate::rng::uniform(&mut rng, -2.0, 2.0),
                    crate::rng::uniform(&mut rng, -1.0, 1.0),
                ]
            })
            .collect();
        let cells = cells(&sites, 2.0, 1.0).unwrap();
        let total: f64 = cells.iter().map(|c| area(&c.vertices)).sum();
        assert!((total - 8.0).abs() < 8.0 * 1e-9, "{total}");
        for (i, c) in cells.iter().enumerate() {
            for nb in c.neighbours.iter().flatten() {
                assert!(cells[*nb as usize].neighbours.contains(&Some(i as u32)));
            }
        }
    }
}
