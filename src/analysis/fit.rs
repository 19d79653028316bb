//! Least-squares fits: linear and quadratic (normal equations solved with nalgebra), and the critical
//! angle of a UCS(θ) curve from a local quadratic around its minimum.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// y = intercept + slope·x.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LinearFit {
    /// Slope.
    pub slope: f64,
    /// Intercept.
    pub intercept: f64,
    /// Coefficient of determination [-].
    pub r2: f64,
    /// Standard error of the slope, √(SS_res / (n − 2) / S_xx) (same unit as the slope); `None`
    /// for two points, which a line always fits exactly.
    pub slope_se: Option<f64>,
}

impl LinearFit {
    /// Whether the slope has sign `sign` (±1) beyond twice its standard error (a two-point fit,
    /// whose error is unknown, never counts).
    pub fn slope_beyond_error(&self, sign: f64) -> bool {
        self.slope_se.is_some_and(|se| self.slope * sign > 2.0 * se)
    }
}

/// y = c0 + c1·x + c2·x².
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct QuadraticFit {
    /// Coefficients c0, c1, c2.
    pub coefficients: [f64; 3],
    /// Coefficient of determination [-].
    pub r2: f64,
}

impl QuadraticFit {
    /// Value at x.
    pub fn eval(&self, x: f64) -> f64 {
        let c = self.coefficients;
        c[0] + c[1] * x + c[2] * x * x
    }
}

fn r2(y: &[f64], fitted: impl Iterator<Item = f64>) -> f64 {
    let mean = y.iter().sum::<f64>() / y.len() as f64;
    let ss_tot: f64 = y.iter().map(|v| (v - mean).powi(2)).sum();
    let ss_res: f64 = y.iter().zip(fitted).map(|(v, f)| (v - f).powi(2)).sum();
    if ss_tot == 0.0 {
        if ss_res == 0.0 { 1.0 } else { 0.0 }
    } else {
        1.0 - ss_res / ss_tot
    }
}

/// Linear least squares; None with fewer than 2 distinct x.
pub fn linear(x: &[f64], y: &[f64]) -> Option<LinearFit> {
    let n = x.len() as f64;
    if x.len() < 2 || x.len() != y.len() {
        return None;
    }
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxx: f64 = x.iter().map(|v| (v - mx).powi(2)).sum();
    if sxx == 0.0 {
        return None;
    }
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    let ss_res: f64 = x
        .iter()
        .zip(y)
        .map(|(a, b)| (b - intercept - slope * a).powi(2))
        .sum();
    Some(LinearFit {
        slope,
        intercept,
        r2: r2(y, x.iter().map(|v| intercept + slope * v)),
        slope_se: (x.len() > 2).then(|| (ss_res / (n - 2.0) / sxx).sqrt()),
    })
}

/// Quadratic least squares; None with fewer than 3 distinct x.
pub fn quadratic(x: &[f64], y: &[f64]) -> Option<QuadraticFit> {
    if x.len() < 3 || x.len() != y.len() {
        return None;
    }
    let mut a = Matrix3::<f64>::zeros();
    let mut b = Vector3::<f64>::zeros();
    for (&xi, &yi) in x.iter().zip(y) {
        let p = [1.0, xi, xi * xi];
        for r in 0..3 {
            for c in 0..3 {
                a[(r, c)] += p[r] * p[c];
            }
            b[r] += p[r] * yi;
        }
    }
    let sol = a.lu().solve(&b)?;
    let f = QuadraticFit {
        coefficients: [sol[0], sol[1], sol[2]],
        r2: 0.0,
    };
    Some(QuadraticFit {
        r2: r2(y, x.iter().map(|&v| f.eval(v))),
        ..f
    })
}

/// Critical angle: the vertex of the parabola through the minimum of UCS(θ) and its two
/// neighbours (θ sorted ascending); the grid minimum itself at an end of the range or where the
/// parabola does not open upwards.
pub fn critical_angle(theta: &[f64], ucs: &[f64]) -> Option<f64> {
    let k = (0..ucs.len())
        .filter(|&i| ucs[i].is_finite())
        .min_by(|&a, &b| ucs[a].total_cmp(&ucs[b]))?;
    if k == 0 || k + 1 == ucs.len() {
        return Some(theta[k]);
    }
    let q = quadratic(&theta[k - 1..=k + 1], &ucs[k - 1..=k + 1])?;
    let [_, c1, c2] = q.coefficients;
    if c2 <= 0.0 {
        return Some(theta[k]);
    }
    Some((-c1 / (2.0 * c2)).clamp(theta[k - 1], theta[k + 1]))
}

/// Mean and sample standard deviation (0 for one value).
pub fn mean_sd(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let sd = if v.len() > 1 {
        (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
    } else {
        0.0
    };
    (m, sd)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fits_recover_known_coefficients() {
        let x: Vec<f64> = (0..10).map(|i| 1.0 + 0.1 * i as f64).collect();
        let y: Vec<f64> = x.iter().map(|v| 3.0 - 2.0 * v).collect();
        let l = linear(&x, &y).unwrap();
        assert!(
            (l.slope + 2.0).abs() < 1e-12
                && (l.intercept - 3.0).abs() < 1e-12
                && (l.r2 - 1.0).abs() < 1e-12
        );
        let y: Vec<f64> = x.iter().map(|v| 60.0 - 40.0 * v + 9.0 * v * v).collect();
        let q = quadratic(&x, &y).unwrap();
        for (c, e) in q.coefficients.iter().zip([60.0, -40.0, 9.0]) {
            assert!((c - e).abs() < 1e-8, "{q:?}");
        }
    }

    /// The slope's standard error against its textbook value for residuals ±e alternating on
    /// four equally spaced points: SS_res = 4e² (the fit absorbs none of them only when they are
    /// orthogonal to 1 and x, as ±e, ∓e, ∓e, ±e is), so se = √(4e²/2/S_xx).
    #[test]
    fn the_slope_error_is_the_residual_scatter_over_the_spread_of_x() {
        let x = [1.25, 1.5, 1.75, 2.0];
        let e = 3.0;
        let y: Vec<f64> = x
            .iter()
            .zip([e, -e, -e, e])
            .map(|(v, r)| 100.0 + 40.0 * v + r)
            .collect();
        let l = linear(&x, &y).unwrap();
        let sxx: f64 = x.iter().map(|v| (v - 1.625f64).powi(2)).sum();
        let se = (4.0 * e * e / 2.0 / sxx).sqrt();
        assert!((l.slope - 40.0).abs() < 1e-9, "{l:?}");
        assert!((l.slope_se.unwrap() - se).abs() < 1e-9, "{l:?} vs {se}");
        assert_eq!(l.slope_beyond_error(1.0), 40.0 > 2.0 * se);
        assert!(linear(&x[..2], &y[..2]).unwrap().slope_se.is_none());
    }

    #[test]
    fn critical_angle_of_a_v_shape_is_exact_within_its_grid() {
        let theta = [0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 45.0, 60.0, 90.0];
        for true_min in [12.0, 17.5, 22.0, 26.0] {
            let ucs: Vec<f64> = theta
                .iter()
                .map(|t: &f64| 150.0 + 2.0 * (t - true_min).abs())
                .collect();
            let c = critical_angle(&theta, &ucs).unwrap();
            assert!((c - true_min).abs() <= 5.0, "{true_min} -> {c}");
        }
        // A parabola sampled on the grid is recovered exactly.
        let ucs: Vec<f64> = theta
            .iter()
            .map(|t: &f64| 150.0 + 0.1 * (t - 21.0).powi(2))
            .collect();
        assert!((critical_angle(&theta, &ucs).unwrap() - 21.0).abs() < 1e-9);
    }
}
