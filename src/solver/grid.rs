//! Cell-grid neighbour search: balls are counting-sorted into square cells at least as wide as the
//! largest possible candidate distance, so every candidate pair lies in adjacent cells.

use crate::model::Balls;
use rayon::prelude::*;

/// Balls per task of the search: each task fills one flat list, so a search allocates once per
/// task instead of once per ball.
const CHUNK: usize = 512;

/// Candidate pairs (i < j) in compressed rows: the partners of ball i are `js[start[i]..start[i + 1]]`,
/// in increasing j.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Candidates {
    start: Vec<u32>,
    js: Vec<u32>,
}

impl Candidates {
    /// Number of balls (rows).
    pub fn len(&self) -> usize {
        self.start.len().saturating_sub(1)
    }

    /// Whether there are no balls.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Number of pairs.
    pub fn pairs(&self) -> usize {
        self.js.len()
    }

    /// The partners j > i of ball `i`, increasing.
    pub fn of(&self, i: usize) -> &[u32] {
        &self.js[self.start[i] as usize..self.start[i + 1] as usize]
    }

    /// (i, partners of i) for every ball in increasing i.
    pub fn iter(&self) -> impl Iterator<Item = (usize, &[u32])> {
        (0..self.len()).map(|i| (i, self.of(i)))
    }
}

/// All pairs (i < j) whose surface gap is below `skin`, grouped by i in increasing i and j.
pub fn candidate_pairs(balls: &Balls, skin: f64) -> Candidates {
    let n = balls.len();
    if n == 0 {
        return Candidates::default();
    }
    let grid = CellGrid::of(balls, skin);
    // Each task scans its balls into one list; concatenated in task order, the lists keep i order.
    let parts: Vec<(Vec<u32>, Vec<u32>)> = (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map(|task| {
            let balls_of_task = task * CHUNK..(n.min((task + 1) * CHUNK));
            let mut lens = Vec::with_capacity(balls_of_task.len());
            let mut js = Vec::with_capacity(4 * balls_of_task.len());
            for i in balls_of_task {
                let first = js.len();
                grid.push_neighbours(balls, i, skin, &mut js);
                js[first..].sort_unstable();
                lens.push((js.len() - first) as u32);
            }
            (lens, js)
        })
        .collect();
    let mut out = Candidates {
        start: Vec::with_capacity(n + 1),
        js: Vec::with_capacity(parts.iter().map(|p| p.1.len()).sum()),
    };
    out.start.push(0);
    for (lens, js) in &parts {
        for &l in lens {
            out.start.push(out.start.last().expect("pushed") + l);
        }
        out.js.extend_from_slice(js);
    }
    out
}

/// Balls binned into square cells of side 2 R_max + skin, so that every pair within reach lies in
/// the same or neighbouring cells: the members of cell (cx, cy) are
/// `members[start[cy·nx + cx]..start[cy·nx + cx + 1]]`, in ball order.
struct CellGrid {
    nx: usize,
    ny: usize,
    /// Cell of each ball.
    cells: Vec<(usize, usize)>,
    start: Vec<u32>,
    members: Vec<u32>,
}

impl CellGrid {
    fn of(balls: &Balls, skin: f64) -> CellGrid {
        let n = balls.len();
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
        CellGrid {
            nx,
            ny,
            cells,
            start,
            members,
        }
    }

    /// Appends to `js` every ball j > i within reach of ball i (surface gap below `skin`), in
    /// cell-row order.
    #[inline]
    fn push_neighbours(&self, balls: &Balls, i: usize, skin: f64, js: &mut Vec<u32>) {
        let (nx, ny) = (self.nx, self.ny);
        let (cx, cy) = self.cells[i];
        let (x, y, r) = (balls.x[i], balls.y[i], balls.radius[i]);
        let (gx0, gx1) = (cx.saturating_sub(1), (cx + 1).min(nx - 1));
        for gy in cy.saturating_sub(1)..=(cy + 1).min(ny - 1) {
            // A row's three cells are consecutive, so their members are one run. Every member is
            // written and kept only if it qualifies: no branch to mispredict.
            let run = &self.members
                [self.start[gy * nx + gx0] as usize..self.start[gy * nx + gx1 + 1] as usize];
            let at = js.len();
            js.resize(at + run.len(), 0);
            let mut kept = at;
            for &j in run {
                let k = j as usize;
                let dx = balls.x[k] - x;
                let dy = balls.y[k] - y;
                let reach = r + balls.radius[k] + skin;
                js[kept] = j;
                kept += ((k > i) & (dx * dx + dy * dy < reach * reach)) as usize;
            }
            js.truncate(kept);
        }
    }
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::rng::{stream, uniform};

    /// `n` balls of radii 0.3–0.5 mm at random in a 40 × 20 mm box, from the stream `name`: with
    /// a 0.2 mm skin most balls have several candidates.
    pub(in crate::solver) fn random_balls(
        name: &str,
        n: usize,
    ) -> (Vec<[f64; 2]>, Vec<f64>, Balls) {
        let mut rng = stream(7, "test", name, 0);
        let centres: Vec<[f64; 2]> = (0..n)
            .map(|_| [uniform(&mut rng, 0.0, 0.04), uniform(&mut rng, 0.0, 0.02)])
            .collect();
        let radii: Vec<f64> = (0..n).map(|_| uniform(&mut rng, 3e-4, 5e-4)).collect();
        let balls = Balls::new(&centres, &radii, 2650.0);
        (centres, radii, balls)
    }

    /// The grid finds exactly the pairs a brute-force scan finds, each once (i < j, increasing),
    /// over several search tasks; the balls are random, so many pairs straddle cell boundaries.
    #[test]
    fn candidate_pairs_are_the_brute_force_pairs() {
        let n = 3 * CHUNK + 17;
        let (centres, radii, balls) = random_balls("grid", n);
        let skin = 2e-4;
        let found = candidate_pairs(&balls, skin);
        assert_eq!(found.len(), n);
        let mut pairs = 0;
        for i in 0..n {
            let expected: Vec<u32> = (i + 1..n)
                .filter(|&j| {
                    let (dx, dy) = (centres[j][0] - centres[i][0], centres[j][1] - centres[i][1]);
                    let reach = radii[i] + radii[j] + skin;
                    dx * dx + dy * dy < reach * reach
                })
                .map(|j| j as u32)
                .collect();
            assert_eq!(found.of(i), expected.as_slice(), "ball {i}");
            pairs += expected.len();
        }
        // Dense enough that most balls have partners, so the comparison was not vacuous.
        assert!(pairs > n, "{pairs} pairs for {n} balls");
    }
}
