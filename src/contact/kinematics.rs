//! The contact frame: the relative motion of two pieces over one step (ball–ball and ball–wall),
//! which every law reads, and the moments its response puts on the pieces (physics.md §0).

use super::{Response, cross, dot};
use crate::geometry::Point;
use crate::geometry::polygon::segment_distance;

/// Relative motion of the two pieces over one step, in the contact frame.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Kinematics {
    /// Unit normal from piece 1 to piece 2 [-].
    pub normal: Point,
    /// Unit tangent ẑ×n̂ [-].
    pub tangent: Point,
    /// Contact gap g_c = d − R1 − R2 (ball–wall: |p − x1| − R1) [m].
    pub gap: f64,
    /// Contact point x_c [m].
    pub point: Point,
    /// Relative contact-point displacement increment Δδ = (u2 − u1)Δt [m].
    pub increment: Point,
    /// Relative rotation increment Δθ_b = (ω2 − ω1)Δt [rad].
    pub bend_increment: f64,
}

impl Kinematics {
    /// Δδ·n̂ (+ = opening) [m].
    pub fn normal_increment(&self) -> f64 {
        dot(self.increment, self.normal)
    }
    /// Δδ·t̂ [m].
    pub fn shear_increment(&self) -> f64 {
        dot(self.increment, self.tangent)
    }
}

/// One body's state as seen by a contact.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Body {
    /// Centre [m].
    pub position: Point,
    /// Velocity [m/s].
    pub velocity: Point,
    /// Spin, counter-clockwise + [rad/s].
    pub spin: f64,
    /// Radius [m].
    pub radius: f64,
}

/// Ball–ball kinematics over a step of length `dt` [s] (physics.md §0).
#[inline]
pub fn kinematics(b1: &Body, b2: &Body, dt: f64) -> Kinematics {
    let dx = b2.position[0] - b1.position[0];
    let dy = b2.position[1] - b1.position[1];
    let d = (dx * dx + dy * dy).sqrt();
    let normal = if d > 0.0 {
        [dx / d, dy / d]
    } else {
        [1.0, 0.0]
    };
    let gap = d - b1.radius - b2.radius;
    let point = contact_point(b1, normal, gap);
    let u1 = point_velocity(b1, point);
    let u2 = point_velocity(b2, point);
    Kinematics {
        normal,
        tangent: [-normal[1], normal[0]],
        gap,
        point,
        increment: [(u2[0] - u1[0]) * dt, (u2[1] - u1[1]) * dt],
        bend_increment: (b2.spin - b1.spin) * dt,
    }
}

/// Whether two balls are apart by more than any rounding of [`kinematics`]' gap could hide:
/// d² > (R1 + R2)² (1 + 10⁻⁹), decided without the square root. A linear contact between them
/// responds exactly as [`Linear::separate`], so the hot loop can skip its kinematics.
#[inline]
pub fn clearly_apart(b1: &Body, b2: &Body) -> bool {
    let dx = b2.position[0] - b1.position[0];
    let dy = b2.position[1] - b1.position[1];
    let s = b1.radius + b2.radius;
    dx * dx + dy * dy > s * s * (1.0 + 1e-9)
}

/// Velocity of the material point of `b` at `p`: v + ω ẑ×(p − x) [m/s].
#[inline]
pub fn point_velocity(b: &Body, p: Point) -> Point {
    let rx = p[0] - b.position[0];
    let ry = p[1] - b.position[1];
    [b.velocity[0] - b.spin * ry, b.velocity[1] + b.spin * rx]
}

/// The contact point: halfway across the gap `gap` [m] from the surface of `b` (piece 1) along
/// the unit normal `normal` (physics.md §0).
#[inline]
fn contact_point(b: &Body, normal: Point, gap: f64) -> Point {
    let arm = b.radius + 0.5 * gap;
    [
        b.position[0] + arm * normal[0],
        b.position[1] + arm * normal[1],
    ]
}

/// Ball–facet kinematics (ball = piece 1, wall = piece 2).
pub fn wall_kinematics(b: &Body, a: Point, e: Point, wall_velocity: Point, dt: f64) -> Kinematics {
    let (dist, t) = segment_distance(a, e, b.position);
    let p = [a[0] + t * (e[0] - a[0]), a[1] + t * (e[1] - a[1])];
    let normal = if dist > 0.0 {
        [(p[0] - b.position[0]) / dist, (p[1] - b.position[1]) / dist]
    } else {
        [0.0, 1.0]
    };
    let gap = dist - b.radius;
    let point = contact_point(b, normal, gap);
    let u1 = point_velocity(b, point);
    Kinematics {
        normal,
        tangent: [-normal[1], normal[0]],
        gap,
        point,
        increment: [
            (wall_velocity[0] - u1[0]) * dt,
            (wall_velocity[1] - u1[1]) * dt,
        ],
        bend_increment: -b.spin * dt,
    }
}

/// Moments on piece 1 and piece 2 about their centres, lever arms included (physics.md §0).
#[inline]
pub fn moments_about_centres(r: &Response, point: Point, x1: Point, x2: Point) -> (f64, f64) {
    let arm2 = [point[0] - x2[0], point[1] - x2[1]];
    let arm1 = [point[0] - x1[0], point[1] - x1[1]];
    let m2 = r.moment + cross(arm2, r.force);
    let m1 = -r.moment - cross(arm1, r.force);
    (m1, m2)
}
