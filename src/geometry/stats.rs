//! Grain shape statistics from second moments of area.
//!
//! A cell's shape tensor is its second-moment tensor about the centroid divided by its area squared
//! (dimensionless). Under the MTM map T (det T = 1) it transforms exactly as T·S·Tᵀ, so the mean shape
//! tensor of a statistically isotropic tessellation becomes c·T·Tᵀ, whose eigenvalue ratio is R²:
//! the **aspect ratio of the mean shape tensor** recovers R, and its major axis recovers θ. The mean
//! of the per-cell aspect ratios is reported too; it is larger than R because Voronoi cells are not
//! round to begin with.

use super::Point;
use super::polygon::{area, second_moments};

/// Summary of a set of grain polygons.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ShapeSummary {
    /// Number of polygons measured.
    pub cells: usize,
    /// Aspect ratio of the mean shape tensor [-].
    pub aspect_ratio: f64,
    /// Angle of its major axis from the y axis, in [0°, 180°) [deg].
    pub orientation_deg: f64,
    /// Mean of the per-cell aspect ratios [-].
    pub mean_cell_aspect_ratio: f64,
}

/// Eigen-decomposition of the symmetric tensor [[a, c], [c, b]]: (λ_max, λ_min, major-axis angle from x [rad]).
pub fn principal(a: f64, b: f64, c: f64) -> (f64, f64, f64) {
    let mean = 0.5 * (a + b);
    let rad = (0.25 * (a - b) * (a - b) + c * c).sqrt();
    (mean + rad, mean - rad, 0.5 * (2.0 * c).atan2(a - b))
}

/// Shape statistics of the given polygons.
pub fn summarize<'a>(polys: impl IntoIterator<Item = &'a [Point]>) -> ShapeSummary {
    let (mut sxx, mut syy, mut sxy, mut n, mut per_cell) = (0.0, 0.0, 0.0, 0usize, 0.0);
    for p in polys {
        let a = area(p);
        if a <= 0.0 {
            continue;
        }
        let [jxx, jyy, jxy] = second_moments(p);
        let (xx, yy, xy) = (jxx / (a * a), jyy / (a * a), jxy / (a * a));
        sxx += xx;
        syy += yy;
        sxy += xy;
        let (l1, l2, _) = principal(xx, yy, xy);
        per_cell += (l1 / l2).sqrt();
        n += 1;
    }
    let (l1, l2, ang) = principal(sxx, syy, sxy);
    // Major axis angle from x → angle from y, folded into [0, 180).
    let from_y = (ang.to_degrees() - 90.0).rem_euclid(180.0);
    ShapeSummary {
        cells: n,
        aspect_ratio: (l1 / l2).sqrt(),
        orientation_deg: from_y,
        mean_cell_aspect_ratio: if n > 0 { per_cell / n as f64 } else { f64::NAN },
    }
}

/// Signed smallest difference between two axial angles in degrees (period 180°).
pub fn axial_difference_deg(a: f64, b: f64) -> f64 {
    (a - b + 90.0).rem_euclid(180.0) - 90.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::mtm::Mtm;
    use crate::geometry::polygon::rectangle;

    #[test]
    fn a_stretched_rotated_square_has_aspect_r_and_orientation_theta() {
        let t = Mtm::new(1.5, 60f64.to_radians());
        let p: Vec<Point> = rectangle(1.0, 1.0)
            .into_iter()
            .map(|q| t.apply(q))
            .collect();
        let s = summarize([p.as_slice()]);
        assert!((s.aspect_ratio - 1.5).abs() < 1e-12, "{s:?}");
        assert!(
            axial_difference_deg(s.orientation_deg, 60.0).abs() < 1e-9,
            "{s:?}"
        );
    }
}
