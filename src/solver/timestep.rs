//! Critical timestep: Δt = f_s · min_i min(√(m_i/K_t,i), √(I_i/K_r,i)) with K_t,i = Σ(K_n + K_s) and
//! K_r,i = Σ(K_θ + K_s r_ic²) over the ball's contacts (physics.md §4). Leapfrog is stable for
//! ω Δt < 2; the stiffest mode of a ball is at most √2 times √(K_t/m), so f_s ≤ 1 keeps ωΔt ≤ 1.42.

use super::{Contact, WallContact};
use crate::contact::ContactLaw;
use crate::model::Balls;

/// The automatic timestep [s] (infinite when no ball has a contact).
pub fn critical(balls: &Balls, contacts: &[Contact], walls: &[WallContact], safety: f64) -> f64 {
    let n = balls.len();
    let mut kt = vec![0.0f64; n];
    let mut kr = vec![0.0f64; n];
    for c in contacts {
        let s = c.law.stiffness();
        for b in [c.i as usize, c.j as usize] {
            let r = balls.radius[b];
            kt[b] += s.normal + s.shear;
            kr[b] += s.rotational + s.shear * r * r;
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
