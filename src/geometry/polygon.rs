//! Simple polygon operations on counter-clockwise vertex lists.

use super::Point;

/// Signed area (positive for counter-clockwise) [m²].
pub fn area(p: &[Point]) -> f64 {
    let n = p.len();
    let mut s = 0.0;
    for k in 0..n {
        let a = p[k];
        let b = p[(k + 1) % n];
        s += a[0] * b[1] - a[1] * b[0];
    }
    0.5 * s
}

/// Centroid [m] (of a polygon with non-zero area).
pub fn centroid(p: &[Point]) -> Point {
    let n = p.len();
    let (mut cx, mut cy, mut s) = (0.0, 0.0, 0.0);
    for k in 0..n {
        let a = p[k];
        let b = p[(k + 1) % n];
        let w = a[0] * b[1] - a[1] * b[0];
        s += w;
        cx += (a[0] + b[0]) * w;
        cy += (a[1] + b[1]) * w;
    }
    [cx / (3.0 * s), cy / (3.0 * s)]
}

/// Second moments of area about the centroid, (Jxx, Jyy, Jxy) = ∫(x−cx)², ∫(y−cy)², ∫(x−cx)(y−cy) [m⁴].
pub fn second_moments(p: &[Point]) -> [f64; 3] {
    let c = centroid(p);
    let n = p.len();
    let (mut ixx, mut iyy, mut ixy) = (0.0, 0.0, 0.0);
    for k in 0..n {
        let a = [p[k][0] - c[0], p[k][1] - c[1]];
        let b = [p[(k + 1) % n][0] - c[0], p[(k + 1) % n][1] - c[1]];
        let w = a[0] * b[1] - a[1] * b[0];
        ixx += (a[0] * a[0] + a[0] * b[0] + b[0] * b[0]) * w;
        iyy += (a[1] * a[1] + a[1] * b[1] + b[1] * b[1]) * w;
        ixy += (a[0] * b[1] + 2.0 * a[0] * a[1] + 2.0 * b[0] * b[1] + b[0] * a[1]) * w;
    }
    [ixx / 12.0, iyy / 12.0, ixy / 24.0]
}

/// Whether `q` lies inside the polygon (crossing rule; points on an edge may go either way).
pub fn contains(p: &[Point], q: Point) -> bool {
    let n = p.len();
    let mut inside = false;
    let mut j = n - 1;
    for i in 0..n {
        let (a, b) = (p[i], p[j]);
        if (a[1] > q[1]) != (b[1] > q[1]) {
            let x = a[0] + (q[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
            if q[0] < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

/// Clip a convex or concave polygon by the half-plane `n·x <= c` (Sutherland–Hodgman step).
pub fn clip_half_plane(p: &[Point], n: Point, c: f64) -> Vec<Point> {
    let mut out = Vec::with_capacity(p.len() + 2);
    let len = p.len();
    for k in 0..len {
        let a = p[k];
        let b = p[(k + 1) % len];
        let da = n[0] * a[0] + n[1] * a[1] - c;
        let db = n[0] * b[0] + n[1] * b[1] - c;
        if da <= 0.0 {
            out.push(a);
        }
        if (da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0) {
            let t = da / (da - db);
            out.push([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]);
        }
    }
    out
}

/// Clip a convex polygon by a convex clip region given as CCW vertices.
pub fn clip_convex(p: &[Point], region: &[Point]) -> Vec<Point> {
    let mut out = p.to_vec();
    let m = region.len();
    for k in 0..m {
        if out.len() < 3 {
            return Vec::new();
        }
        let a = region[k];
        let b = region[(k + 1) % m];
        // Outward normal of a CCW edge a→b is (dy, −dx).
        let n = [b[1] - a[1], -(b[0] - a[0])];
        out = clip_half_plane(&out, n, n[0] * a[0] + n[1] * a[1]);
    }
    if out.len() < 3 { Vec::new() } else { out }
}

/// Axis-aligned rectangle centred at the origin, CCW.
pub fn rectangle(width: f64, height: f64) -> Vec<Point> {
    let (w, h) = (0.5 * width, 0.5 * height);
    vec![[-w, -h], [w, -h], [w, h], [-w, h]]
}

/// Regular polygon inscribed in a circle of radius `r` centred at the origin (CCW). Used for the
/// Brazilian disc where a polygonal clip is needed; with 512 sides its area is within 2.5e-5 of πr².
pub fn disc(r: f64, sides: usize) -> Vec<Point> {
    (0..sides)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / sides as f64;
            [r * a.cos(), r * a.sin()]
        })
        .collect()
}

/// Distance from `q` to segment a–b and the parameter of the closest point in [0, 1].
pub fn segment_distance(a: Point, b: Point, q: Point) -> (f64, f64) {
    let d = [b[0] - a[0], b[1] - a[1]];
    let l2 = d[0] * d[0] + d[1] * d[1];
    let t = if l2 > 0.0 {
        (((q[0] - a[0]) * d[0] + (q[1] - a[1]) * d[1]) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let p = [a[0] + t * d[0], a[1] + t * d[1]];
    (((q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2)).sqrt(), t)
}

/// Whether segments p1–p2 and q1–q2 properly intersect.
pub fn segments_cross(p1: Point, p2: Point, q1: Point, q2: Point) -> bool {
    let orient = |a: Point, b: Point, c: Point| {
        (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    };
    let d1 = orient(q1, q2, p1);
    let d2 = orient(q1, q2, p2);
    let d3 = orient(p1, p2, q1);
    let d4 = orient(p1, p2, q2);
    (d1 > 0.0) != (d2 > 0.0)
        && (d3 > 0.0) != (d4 > 0.0)
        && d1 != 0.0
        && d2 != 0.0
        && d3 != 0.0
        && d4 != 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rectangle_moments_match_closed_form() {
        let r = rectangle(2.0, 4.0);
        assert!((area(&r) - 8.0).abs() < 1e-12);
        let [ixx, iyy, ixy] = second_moments(&r);
        // b h³/12 about the centroid: Jxx = ∫x² = h b³/12 = 4·8/12, Jyy = b h³/12 = 2·64/12.
        assert!((ixx - 32.0 / 12.0).abs() < 1e-12);
        assert!((iyy - 128.0 / 12.0).abs() < 1e-12);
        assert!(ixy.abs() < 1e-12);
        let shear = [[0.0, 0.0], [2.0, 0.0], [3.0, 1.0], [1.0, 1.0]];
        // A sheared unit-height parallelogram x = u + y: ∫(x−cx)(y−cy) = ∫(y−cy)² · 1 = A/12.
        let [_, _, ixy] = second_moments(&shear);
        assert!((ixy - 2.0 / 12.0).abs() < 1e-12, "{ixy}");
    }

    #[test]
    fn clipping_a_square_by_a_half_plane_halves_it() {
        let sq = rectangle(2.0, 2.0);
        let half = clip_half_plane(&sq, [1.0, 0.0], 0.0);
        assert!((area(&half) - 2.0).abs() < 1e-12);
        let clipped = clip_convex(&rectangle(4.0, 4.0), &rectangle(2.0, 1.0));
        assert!((area(&clipped) - 2.0).abs() < 1e-12);
        assert!(contains(&sq, [0.1, 0.2]) && !contains(&sq, [1.1, 0.0]));
    }
}
