//! Critical timestep: Δt = f_s · min_i min(√(m_i/K_t,i), √(I_i/K_r,i)) with K_t,i = Σ(K_n + K_s) and
//! K_r,i = Σ(K_θ + K_n (r_ic×n̂)² + K_s (r_ic×t̂)²) over the ball's contacts (physics.md §4), where
//! n̂, t̂ are the directions the law's springs act in. For laws acting along the line of centres
//! r_ic×n̂ = 0 and (r_ic×t̂)² = r²; a smooth joint's springs act in its fixed frame, so its normal
//! spring also resists rotation when n̂_j is off the centre line: (r×n̂_j)² = r² sin²β,
//! (r×t̂_j)² = r² cos²β with β the angle between n̂_j and the line of centres. Leapfrog is stable
//! for ω Δt < 2; the stiffest mode of a ball is at most √2 times √(K_t/m), so f_s ≤ 1 keeps
//! ωΔt ≤ 1.42.

use super::contact_set::BallLists;
use super::{Contact, MIN_LEN, WallContact};
use crate::contact::{ContactLaw, cross};
use crate::model::Balls;
use rayon::prelude::*;

/// One contact's share of its balls' sums: K_n + K_s, K_θ, and K_n sin²β + K_s cos²β (the factor
/// of r² in K_r).
#[derive(Debug, Clone, Copy)]
struct Share {
    translation: f64,
    rotation: f64,
    arm: f64,
}

/// The automatic timestep [s] (infinite when no ball has a contact). Each ball sums its contacts'
/// shares in contact order (`lists`), then its wall contacts', as a serial pass would.
pub fn critical(
    balls: &Balls,
    contacts: &[Contact],
    lists: &BallLists,
    walls: &[WallContact],
    safety: f64,
) -> f64 {
    let shares: Vec<Share> = contacts
        .par_iter()
        .with_min_len(MIN_LEN)
        .map(|c| {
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
            Share {
                translation: s.normal + s.shear,
                rotation: s.rotational,
                arm: s.normal * sin2 + s.shear * (1.0 - sin2),
            }
        })
        .collect();
    let (mut kt, mut kr): (Vec<f64>, Vec<f64>) = (0..balls.len())
        .into_par_iter()
        .with_min_len(MIN_LEN)
        .map(|b| {
            let r2 = balls.radius[b] * balls.radius[b];
            let (mut kt, mut kr) = (0.0f64, 0.0f64);
            for &e in lists.of(b) {
                let s = &shares[(e >> 1) as usize];
                kt += s.translation;
                kr += s.rotation + s.arm * r2;
            }
            (kt, kr)
        })
        .unzip();
    for c in walls {
        let s = c.law.stiffness();
        let b = c.ball as usize;
        let r = balls.radius[b];
        kt[b] += s.normal + s.shear;
        kr[b] += s.shear * r * r;
    }
    let dt = (0..balls.len())
        .into_par_iter()
        .with_min_len(MIN_LEN)
        .map(|b| {
            let mut dt = f64::INFINITY;
            if kt[b] > 0.0 {
                dt = dt.min((balls.mass[b] / kt[b]).sqrt());
            }
            if kr[b] > 0.0 {
                dt = dt.min((balls.inertia[b] / kr[b]).sqrt());
            }
            dt
        })
        .reduce(|| f64::INFINITY, f64::min);
    safety * dt
}
