//! The model's bodies: balls as structure-of-arrays, rigid walls as moving segments.

use crate::geometry::Point;
use crate::units::THICKNESS;

/// Balls as structure-of-arrays (the hot loop reads these sequentially).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Balls {
    /// x of centre [m].
    pub x: Vec<f64>,
    /// y of centre [m].
    pub y: Vec<f64>,
    /// x velocity (half step behind positions) [m/s].
    pub vx: Vec<f64>,
    /// y velocity [m/s].
    pub vy: Vec<f64>,
    /// Rotation angle, counter-clockwise + [rad].
    pub rotation: Vec<f64>,
    /// Spin [rad/s].
    pub spin: Vec<f64>,
    /// Radius [m].
    pub radius: Vec<f64>,
    /// Mass ρπR²t [kg].
    pub mass: Vec<f64>,
    /// Moment of inertia ½mR² [kg·m²].
    pub inertia: Vec<f64>,
    /// Unbalanced force x [N/m].
    pub fx: Vec<f64>,
    /// Unbalanced force y [N/m].
    pub fy: Vec<f64>,
    /// Unbalanced moment [N·m/m].
    pub moment: Vec<f64>,
    /// Grain id (u32::MAX when not assigned).
    pub grain: Vec<u32>,
    /// Mineral index.
    pub mineral: Vec<u8>,
}

impl Balls {
    /// Balls at rest with the given centres [m], radii [m] and density [kg/m³].
    pub fn new(centres: &[Point], radii: &[f64], density: f64) -> Balls {
        let n = centres.len();
        let mass: Vec<f64> = radii
            .iter()
            .map(|r| density * std::f64::consts::PI * r * r * THICKNESS)
            .collect();
        Balls {
            x: centres.iter().map(|p| p[0]).collect(),
            y: centres.iter().map(|p| p[1]).collect(),
            vx: vec![0.0; n],
            vy: vec![0.0; n],
            rotation: vec![0.0; n],
            spin: vec![0.0; n],
            inertia: mass
                .iter()
                .zip(radii)
                .map(|(m, r)| 0.5 * m * r * r)
                .collect(),
            mass,
            radius: radii.to_vec(),
            fx: vec![0.0; n],
            fy: vec![0.0; n],
            moment: vec![0.0; n],
            grain: vec![u32::MAX; n],
            mineral: vec![0; n],
        }
    }

    /// Number of balls.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// True when there are no balls.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Centre of ball `i` [m].
    pub fn position(&self, i: usize) -> Point {
        [self.x[i], self.y[i]]
    }

    /// Kinetic energy, translational plus rotational [J/m].
    pub fn kinetic_energy(&self) -> f64 {
        (0..self.len())
            .map(|i| {
                0.5 * self.mass[i] * (self.vx[i] * self.vx[i] + self.vy[i] * self.vy[i])
                    + 0.5 * self.inertia[i] * self.spin[i] * self.spin[i]
            })
            .sum()
    }

    /// Keep only the balls for which `keep` is true (order preserved).
    pub fn retain(&mut self, keep: &[bool]) {
        fn f<T: Copy>(v: &mut Vec<T>, keep: &[bool]) {
            let mut k = 0;
            v.retain(|_| {
                k += 1;
                keep[k - 1]
            });
        }
        f(&mut self.x, keep);
        f(&mut self.y, keep);
        f(&mut self.vx, keep);
        f(&mut self.vy, keep);
        f(&mut self.rotation, keep);
        f(&mut self.spin, keep);
        f(&mut self.radius, keep);
        f(&mut self.mass, keep);
        f(&mut self.inertia, keep);
        f(&mut self.fx, keep);
        f(&mut self.fy, keep);
        f(&mut self.moment, keep);
        f(&mut self.grain, keep);
        f(&mut self.mineral, keep);
    }
}

/// A rigid wall: a segment moving at a prescribed velocity. Balls touch it from either side.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Wall {
    /// First end [m].
    pub a: Point,
    /// Second end [m].
    pub b: Point,
    /// Prescribed velocity [m/s].
    pub velocity: Point,
    /// Sum of the contact forces the balls exert on the wall [N/m].
    pub force: Point,
}

impl Wall {
    /// A wall at rest.
    pub fn new(a: Point, b: Point) -> Wall {
        Wall {
            a,
            b,
            velocity: [0.0, 0.0],
            force: [0.0, 0.0],
        }
    }
}
