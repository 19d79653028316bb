//! Assembly (physics.md §6.2–6.3): each ball takes the grain of the transformed cell containing its
//! centre; balls outside the specimen are deleted; every pair within the installation gap becomes a
//! bond — a flat joint inside a grain, a smooth joint across a grain boundary with its normal from
//! the boundary edge the contact crosses.

use crate::error::{Error, Result};
use crate::geometry::Point;
use crate::geometry::mtm::Grain;
use crate::geometry::polygon::{contains, segment_distance, segments_cross};
use crate::model::Balls;
use crate::packing::Packing;

/// Specimen outline.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Outline {
    /// Rectangle centred at the origin: width, height [m].
    Rectangle(f64, f64),
    /// Disc centred at the origin: diameter [m].
    Disc(f64),
}

impl Outline {
    /// Whether a point lies inside.
    pub fn contains(&self, p: Point) -> bool {
        match *self {
            Outline::Rectangle(w, h) => p[0].abs() <= 0.5 * w && p[1].abs() <= 0.5 * h,
            Outline::Disc(d) => p[0] * p[0] + p[1] * p[1] <= 0.25 * d * d,
        }
    }
}

/// Which bond a contact gets at installation.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum BondKind {
    /// Same grain: flat joint.
    FlatJoint,
    /// Different grains: smooth joint with this joint normal (unit, n̂_j·(x2 − x1) > 0).
    SmoothJoint([f64; 2]),
}

/// One bond to install between balls i < j.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BondSpec {
    /// Piece 1.
    pub i: u32,
    /// Piece 2.
    pub j: u32,
    /// Kind.
    pub kind: BondKind,
    /// Uniform draw u ∈ [0, 1) that picks a flat joint's installation type
    /// ([`crate::contact::assignment::InstallationRule`]).
    pub draw: f64,
}

/// Counts reported for an assembled specimen.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AssemblyStats {
    /// Balls kept.
    pub balls: usize,
    /// Flat-joint bonds.
    pub flat_joints: usize,
    /// Smooth-joint bonds.
    pub smooth_joints: usize,
    /// Bonds per ball ×2 / balls [-].
    pub mean_coordination: f64,
    /// Balls whose centre lay in no cell (assigned to the nearest cell).
    pub unassigned_balls: usize,
    /// Smooth joints whose normal came from the shared edge the centre line crosses.
    pub normal_from_crossed_edge: usize,
    /// Fallback 1: nearest shared edge to the contact point.
    pub normal_from_nearest_shared_edge: usize,
    /// Fallback 2: nearest edge of the cell containing the contact point.
    pub normal_from_nearest_edge: usize,
    /// Balls with fewer than 2 bonds.
    pub weakly_bonded_balls: usize,
}

/// A bonded specimen's topology (parameters are bound at test time).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AssembledSpecimen {
    /// Outline.
    pub outline: Outline,
    /// Ball centres [m].
    pub centres: Vec<Point>,
    /// Ball radii [m].
    pub radii: Vec<f64>,
    /// Grain per ball.
    pub grain: Vec<u32>,
    /// Mineral per ball.
    pub mineral: Vec<u8>,
    /// Bonds, sorted by (i, j).
    pub bonds: Vec<BondSpec>,
    /// Counts.
    pub stats: AssemblyStats,
}

struct GrainIndex<'a> {
    grains: &'a [Grain],
    origin: Point,
    cell: f64,
    nx: usize,
    ny: usize,
    buckets: Vec<Vec<u32>>,
}

impl<'a> GrainIndex<'a> {
    fn new(grains: &'a [Grain]) -> GrainIndex<'a> {
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        let mut size = 0.0;
        for g in grains {
            let (a, b) = bbox(&g.polygon);
            lo = [lo[0].min(a[0]), lo[1].min(a[1])];
            hi = [hi[0].max(b[0]), hi[1].max(b[1])];
            size += (b[0] - a[0]).max(b[1] - a[1]);
        }
        let cell = (size / grains.len().max(1) as f64).max(1e-9);
        let nx = (((hi[0] - lo[0]) / cell) as usize + 1).min(4096);
        let ny = (((hi[1] - lo[1]) / cell) as usize + 1).min(4096);
        let mut buckets = vec![Vec::new(); nx * ny];
        for (k, g) in grains.iter().enumerate() {
            let (a, b) = bbox(&g.polygon);
            let (x0, y0) = Self::bucket_of(lo, cell, nx, ny, a);
            let (x1, y1) = Self::bucket_of(lo, cell, nx, ny, b);
            for y in y0..=y1 {
                for x in x0..=x1 {
                    buckets[y * nx + x].push(k as u32);
                }
            }
        }
        GrainIndex {
            grains,
            origin: lo,
            cell,
            nx,
            ny,
            buckets,
        }
    }

    fn bucket_of(lo: Point, cell: f64, nx: usize, ny: usize, p: Point) -> (usize, usize) {
        let x = ((p[0] - lo[0]) / cell).max(0.0) as usize;
        let y = ((p[1] - lo[1]) / cell).max(0.0) as usize;
        (x.min(nx - 1), y.min(ny - 1))
    }

    /// Grain containing p, or None.
    fn locate(&self, p: Point) -> Option<u32> {
        let (x, y) = Self::bucket_of(self.origin, self.cell, self.nx, self.ny, p);
        self.buckets[y * self.nx + x]
            .iter()
            .copied()
            .find(|&g| contains(&self.grains[g as usize].polygon, p))
    }

    /// Grain whose boundary is nearest to p (for points on an edge within rounding).
    fn nearest(&self, p: Point) -> Option<u32> {
        let mut best = (f64::INFINITY, None);
        for (k, g) in self.grains.iter().enumerate() {
            let n = g.polygon.len();
            for e in 0..n {
                let (d, _) = segment_distance(g.polygon[e], g.polygon[(e + 1) % n], p);
                if d < best.0 {
                    best = (d, Some(k as u32));
                }
            }
        }
        best.1
    }
}

fn bbox(p: &[Point]) -> (Point, Point) {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for q in p {
        lo = [lo[0].min(q[0]), lo[1].min(q[1])];
        hi = [hi[0].max(q[0]), hi[1].max(q[1])];
    }
    (lo, hi)
}

/// Build the bonded specimen; `rng` gives each bond its installation draw, in bond order.
pub fn assemble(
    grains: &[Grain],
    packing: &Packing,
    outline: Outline,
    gap_ratio: f64,
    rng: &mut rand_chacha::ChaCha8Rng,
) -> Result<AssembledSpecimen> {
    let index = GrainIndex::new(grains);
    let mut stats = AssemblyStats::default();
    let mut centres = Vec::new();
    let mut radii = Vec::new();
    let mut grain = Vec::new();
    for (c, &r) in packing.centres.iter().zip(&packing.radii) {
        if !outline.contains(*c) {
            continue;
        }
        let g = match index.locate(*c) {
            Some(g) => g,
            None => {
                stats.unassigned_balls += 1;
                index.nearest(*c).ok_or_else(|| Error::Geometry {
                    stage: "assemble",
                    what: "no grains to assign balls to".into(),
                })?
            }
        };
        centres.push(*c);
        radii.push(r);
        grain.push(g);
    }
    let mineral: Vec<u8> = grain.iter().map(|&g| grains[g as usize].mineral).collect();
    let rmax = radii.iter().copied().fold(0.0, f64::max);
    let balls = Balls::new(&centres, &radii, 1.0);
    let mut bonds = Vec::new();
    for (i, js) in crate::solver::candidate_pairs(&balls, gap_ratio * rmax).iter() {
        for &j in js {
            let j = j as usize;
            let (a, b) = (centres[i], centres[j]);
            let d = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
            if d - radii[i] - radii[j] > gap_ratio * radii[i].min(radii[j]) {
                continue;
            }
            let kind = if grain[i] == grain[j] {
                stats.flat_joints += 1;
                BondKind::FlatJoint
            } else {
                stats.smooth_joints += 1;
                let gap = d - radii[i] - radii[j];
                let t = (radii[i] + 0.5 * gap) / d;
                let xc = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
                BondKind::SmoothJoint(joint_normal(
                    grains, &index, grain[i], grain[j], a, b, xc, &mut stats,
                ))
            };
            bonds.push(BondSpec {
                i: i as u32,
                j: j as u32,
                kind,
                draw: crate::rng::uniform(rng, 0.0, 1.0),
            });
        }
    }
    let mut degree = vec![0usize; centres.len()];
    for b in &bonds {
        degree[b.i as usize] += 1;
        degree[b.j as usize] += 1;
    }
    stats.balls = centres.len();
    stats.mean_coordination = 2.0 * bonds.len() as f64 / centres.len().max(1) as f64;
    stats.weakly_bonded_balls = degree.iter().filter(|&&d| d < 2).count();
    Ok(AssembledSpecimen {
        outline,
        centres,
        radii,
        grain,
        mineral,
        bonds,
        stats,
    })
}

/// Joint normal for a contact between grains ga ≠ gb (physics.md §6.3), oriented from x1 to x2.
#[allow(clippy::too_many_arguments)]
fn joint_normal(
    grains: &[Grain],
    index: &GrainIndex,
    ga: u32,
    gb: u32,
    x1: Point,
    x2: Point,
    xc: Point,
    stats: &mut AssemblyStats,
) -> Point {
    let edges = |g: u32| {
        let p = &grains[g as usize];
        let n = p.polygon.len();
        (0..n).map(move |k| (p.polygon[k], p.polygon[(k + 1) % n], p.neighbours[k]))
    };
    let shared: Vec<(Point, Point)> = edges(ga)
        .filter(|e| e.2 == Some(gb))
        .map(|e| (e.0, e.1))
        .collect();
    let edge = if let Some(&(a, b)) = shared.iter().find(|(a, b)| segments_cross(x1, x2, *a, *b)) {
        stats.normal_from_crossed_edge += 1;
        (a, b)
    } else if let Some(&(a, b)) = shared.iter().min_by(|p, q| {
        segment_distance(p.0, p.1, xc)
            .0
            .total_cmp(&segment_distance(q.0, q.1, xc).0)
    }) {
        stats.normal_from_nearest_shared_edge += 1;
        (a, b)
    } else {
        stats.normal_from_nearest_edge += 1;
        let g = index.locate(xc).unwrap_or(ga);
        let (a, b, _) = edges(g)
            .min_by(|p, q| {
                segment_distance(p.0, p.1, xc)
                    .0
                    .total_cmp(&segment_distance(q.0, q.1, xc).0)
            })
            .expect("grains have edges");
        (a, b)
    };
    let (dx, dy) = (edge.1[0] - edge.0[0], edge.1[1] - edge.0[1]);
    let l = (dx * dx + dy * dy).sqrt().max(f64::MIN_POSITIVE);
    let mut n = [-dy / l, dx / l];
    if n[0] * (x2[0] - x1[0]) + n[1] * (x2[1] - x1[1]) < 0.0 {
        n = [-n[0], -n[1]];
    }
    n
}

impl AssembledSpecimen {
    /// Balls (at rest) with grain and mineral set.
    pub fn balls(&self, density: f64) -> Balls {
        let mut b = Balls::new(&self.centres, &self.radii, density);
        b.grain.clone_from(&self.grain);
        b.mineral.clone_from(&self.mineral);
        b
    }

    /// Surface gap of bond `k`'s pair at assembly [m].
    pub fn bond_gap(&self, k: usize) -> f64 {
        let b = &self.bonds[k];
        let (a, c) = (self.centres[b.i as usize], self.centres[b.j as usize]);
        (c[0] - a[0]).hypot(c[1] - a[1]) - self.radii[b.i as usize] - self.radii[b.j as usize]
    }

    /// Solver contacts: the bonds with the material table's laws and parameters, each installed
    /// with the surface gap its pair had at assembly.
    pub fn contacts(
        &self,
        table: &crate::contact::assignment::MaterialTable,
    ) -> Vec<crate::solver::Contact> {
        self.bonds
            .iter()
            .enumerate()
            .map(|(k, b)| {
                let (i, j) = (b.i as usize, b.j as usize);
                let (r1, r2) = (self.radii[i], self.radii[j]);
                let gap = self.bond_gap(k);
                let boundary = match b.kind {
                    BondKind::FlatJoint => None,
                    BondKind::SmoothJoint(n) => Some((self.mineral[j] as usize, n)),
                };
                crate::solver::Contact {
                    i: b.i,
                    j: b.j,
                    law: table.bond(self.mineral[i] as usize, boundary, r1, r2, gap, b.draw),
                }
            })
            .collect()
    }
}
