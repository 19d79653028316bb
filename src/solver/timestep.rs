//! Critical timestep: Δt = f_s · min_i min(√(m_i/K_t,i), √(I_i/K_r,i)) with K_t,i = Σ(K_n + K_s) and
//! K_r,i = Σ(K_θ + K_n (r_ic×n̂)² + K_s (r_ic×t̂)²) over the ball's contacts (physics.md §4), where
//! n̂, t̂ are the directions the law's springs act in. For laws acting along the line of centres
//! r_ic×n̂ = 0 and (r_ic×t̂)² = r²; a smooth joint's springs act in its fixed frame, so its normal
//! spring also resists rotation when n̂_j is off the centre line: (r×n̂_j)² = r² sin²β,
//! (r×t̂_j)² = r² cos²β with β the angle between n̂_j and the line of centres. Leapfrog is stable
//! for ω Δt < 2; the stiffest mode of a ball is at most √2 times √(K_t/m), so f_s ≤ 1 keeps
//! ωΔt ≤ 1.42.

use super::{Contact, WallContact};
use crate::contact::{ContactLaw, cross};
use crate::model::Balls;

/// The automatic timestep [s] (infinite when no ball has a contact).
pub fn critical(balls: &Balls, contacts: &[Contact], walls: &[WallContact], safety: f64) -> f64 {
    let n = balls.len();
    let mut kt = vec![0.0f64; n];
    let mut kr = vec![0.0f64; n];
    for c in contacts {
        let s = c.law.stiffness();
        // sin²β between the springs' normal and the line of centres (0 unless a fixed frame).
        let sin2 = c.law.fixed_normal().map_or(0.0, |n| {
            let (i, j) = (c.i as usize, c.j as usize);
            let d = [balls.x[j] - balls.x[i], balls.y[j] - balls.y[i]];
            let l2 = d[0] * d[0] + d[1] * d[1];
            if l2 > 0.0 {
                cross(d, n).powi(2) / l2
            } else {
                0.0
            }
        });
        for b in [c.i as usize, c.j as usize] {
            let r2 = balls.radius[b] * balls.radius[b];
            kt[b] += s.normal + s.shear;
            kr[b] += s.rotational + (s.normal * sin2 + s.shear * (1.0 - sin2)) * r2;
        }
    }
    for c in walls {
        let s = c.law.stiffness();
        let b = c.ball as usize;
        let r = balls.radius[b];
        kt[b] += s.normal + s.shear;
        kr[b] += s.shear * r * r;
    }
    let mut dt = f64::INFINITY;
    for b in 0..n {
        if kt[b] > 0.0 {
            dt = dt.min((balls.mass[b] / kt[b]).sqrt());
        }
        if kr[b] > 0.0 {
            dt = dt.min((balls.inertia[b] / kr[b]).sqrt());
        }
    }
    safety * dt
}
