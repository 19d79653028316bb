//! The paper's microstructure transformation method (MTM, §2.3 steps 2–3): an area-preserving
//! stretch with the long axis along y, x' = x/√R, y' = y√R, then a rotation by θ,
//! x'' = x' cos θ − y' sin θ, y'' = x' sin θ + y' cos θ (the paper's Eq. 2 has y′ on its right-hand
//! side: a typo). θ = 0 leaves the long axes parallel to the loading axis y; the long axis after the
//! transform points along (−sin θ, cos θ).

use super::Point;

/// The MTM map for aspect ratio `r` [-] and orientation `theta` [rad].
#[derive(Debug, Clone, Copy)]
pub struct Mtm {
    m: [[f64; 2]; 2],
}

impl Mtm {
    /// Build the map.
    pub fn new(r: f64, theta: f64) -> Mtm {
        let (s, c) = theta.sin_cos();
        let (a, b) = (1.0 / r.sqrt(), r.sqrt());
        Mtm {
            m: [[c * a, -s * b], [s * a, c * b]],
        }
    }

    /// Apply to a point.
    pub fn apply(&self, p: Point) -> Point {
        [
            self.m[0][0] * p[0] + self.m[0][1] * p[1],
            self.m[1][0] * p[0] + self.m[1][1] * p[1],
        ]
    }

    /// Apply the inverse (the map has determinant 1).
    pub fn invert(&self, p: Point) -> Point {
        let m = &self.m;
        [
            m[1][1] * p[0] - m[0][1] * p[1],
            -m[1][0] * p[0] + m[0][0] * p[1],
        ]
    }

    /// Determinant (1 up to rounding: the stretch preserves area).
    pub fn determinant(&self) -> f64 {
        self.m[0][0] * self.m[1][1] - self.m[0][1] * self.m[1][0]
    }
}

/// Measured properties of one case.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct TransformStats {
    /// Target aspect ratio [-].
    pub aspect_ratio: f64,
    /// Target orientation [deg].
    pub orientation_deg: f64,
    /// Shape statistics of the grains lying wholly inside the UCS specimen.
    pub shape: super::stats::ShapeSummary,
    /// Largest relative change of a cell's area under the map [-].
    pub max_area_change: f64,
    /// Mineral area fractions inside the UCS specimen [-].
    pub ucs_fractions: Vec<f64>,
    /// Mineral area fractions inside the Brazilian disc [-].
    pub brazilian_fractions: Vec<f64>,
    /// The same two before the mineral balance [-].
    pub unbalanced_fractions: [Vec<f64>; 2],
    /// Grains relabelled by the mineral balance.
    pub relabelled_grains: usize,
    /// Grains intersecting the UCS specimen.
    pub ucs_grains: usize,
}

/// Clip every grain to a convex region; returns (grain index, clipped polygon) for non-empty ones.
pub fn clip_all(grains: &[Grain], region: &[Point]) -> Vec<(usize, Vec<Point>)> {
    grains
        .iter()
        .enumerate()
        .filter_map(|(k, g)| {
            let c = super::polygon::clip_convex(&g.polygon, region);
            (c.len() >= 3).then_some((k, c))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::polygon::{area, rectangle};

    #[test]
    fn stretch_preserves_area_and_rotates_long_axis_to_theta() {
        let t = Mtm::new(2.0, 30f64.to_radians());
        assert!((t.determinant() - 1.0).abs() < 1e-15);
        let sq: Vec<Point> = rectangle(1.0, 1.0)
            .into_iter()
            .map(|p| t.apply(p))
            .collect();
        assert!((area(&sq) - 1.0).abs() < 1e-14);
        let up = t.apply([0.0, 1.0]);
        assert!(
            (up[0] + 2f64.sqrt() * 0.5).abs() < 1e-14
                && (up[1] - 2f64.sqrt() * 3f64.sqrt() / 2.0).abs() < 1e-14
        );
        let back = t.invert(t.apply([0.3, -0.7]));
        assert!((back[0] - 0.3).abs() < 1e-15 && (back[1] + 0.7).abs() < 1e-15);
    }
}

/// A grain after the MTM: its mineral, transformed polygon and neighbours across each edge.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Grain {
    /// Mineral index.
    pub mineral: u8,
    /// Polygon vertices, counter-clockwise [m].
    pub polygon: Vec<Point>,
    /// Grain across edge k (None on the domain edge).
    pub neighbours: Vec<Option<u32>>,
}

/// Apply the MTM to every cell (the map preserves orientation, so CCW stays CCW).
pub fn transform_cells(cells: &[super::voronoi::Cell], minerals: &[u8], map: &Mtm) -> Vec<Grain> {
    cells
        .iter()
        .zip(minerals)
        .map(|(c, &m)| Grain {
            mineral: m,
            polygon: c.vertices.iter().map(|&p| map.apply(p)).collect(),
            neighbours: c.neighbours.clone(),
        })
        .collect()
}
