//! Cell-grid neighbour search: balls are counting-sorted into square cells at least as wide as the
//! largest possible candidate distance, so every candidate pair lies in adjacent cells.

use crate::model::Balls;
use rayon::prelude::*;

/// All pairs (i < j) whose surface gap is below `skin`, grouped by i in increasing i and j.
pub fn candidate_pairs(balls: &Balls, skin: f64) -> Vec<Vec<u32>> {
    let n = balls.len();
    if n == 0 {
        return Vec::new();
    }
    let rmax = balls.radius.iter().copied().fold(0.0, f64::max);
    let (mut x0, mut y0, mut x1, mut y1) = (
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    );
    for i in 0..n {
        x0 = x0.min(balls.x[i]);
        y0 = y0.min(balls.y[i]);
        x1 = x1.max(balls.x[i]);
        y1 = y1.max(balls.y[i]);
    }
    let cell = (2.0 * rmax + skin).max(1e-12);
    let nx = (((x1 - x0) / cell) as usize + 1).min(1 << 15);
    let ny = (((y1 - y0) / cell) as usize + 1).min(1 << 15);
    let cell_of = |i: usize| {
        let cx = (((balls.x[i] - x0) / cell) as usize).min(nx - 1);
        let cy = (((balls.y[i] - y0) / cell) as usize).min(ny - 1);
        (cx, cy)
    };
    let mut start = vec![0u32; nx * ny + 1];
    let cells: Vec<(usize, usize)> = (0..n).map(cell_of).collect();
    for &(cx, cy) in &cells {
        start[cy * nx + cx + 1] += 1;
    }
    for k in 0..nx * ny {
        start[k + 1] += start[k];
    }
    let mut fill = start.clone();
    let mut members = vec![0u32; n];
    for (i, &(cx, cy)) in cells.iter().enumerate() {
        let slot = &mut fill[cy * nx + cx];
        members[*slot as usize] = i as u32;
        *slot += 1;
    }
    (0..n)
        .into_par_iter()
        .with_min_len(256)
        .map(|i| {
            let (cx, cy) = cells[i];
            let mut out = Vec::new();
            for gy in cy.saturating_sub(1)..=(cy + 1).min(ny - 1) {
                for gx in cx.saturating_sub(1)..=(cx + 1).min(nx - 1) {
                    let c = gy * nx + gx;
                    for &j in &members[start[c] as usize..start[c + 1] as usize] {
                        let j = j as usize;
                        if j <= i {
                            continue;
                        }
                        let dx = balls.x[j] - balls.x[i];
                        let dy = balls.y[j] - balls.y[i];
                        let reach = balls.radius[i] + balls.radius[j] + skin;
                        if dx * dx + dy * dy < reach * reach {
                            out.push(j as u32);
                        }
                    }
                }
            }
            out.sort_unstable();
            out
        })
        .collect()
}
