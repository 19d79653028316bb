//! Contact-kernel micro-benchmarks (`cargo bench`): evaluations per second of each law through the
//! same `single()` entry point the tests use, on a loaded but unbroken contact.

use gbm2d::contact::flat_joint::FlatJointParams;
use gbm2d::contact::smooth_joint::SmoothJointParams;
use gbm2d::contact::{Body, FlatJoint, Law, Linear, SmoothJoint, single};
use std::hint::black_box;
use std::time::Instant;

fn time(name: &str, mut law: Law) {
    let r = 2e-4;
    let b1 = Body {
        position: [0.0, 0.0],
        velocity: [0.0, 0.0],
        spin: 0.0,
        radius: r,
    };
    let mut b2 = Body {
        position: [2.0 * r - 1e-8, 1e-9],
        velocity: [-1e-4, 1e-4],
        spin: 1e-3,
        radius: r,
    };
    let n = 5_000_000u64;
    let t = Instant::now();
    let mut acc = 0.0;
    for k in 0..n {
        // Alternate the direction so the contact stays loaded and intact.
        b2.velocity[0] = if k % 2000 < 1000 { -1e-4 } else { 1e-4 };
        let (resp, m1, m2) = single(black_box(&mut law), black_box(&b1), black_box(&b2), 1e-8);
        acc += resp.force[0] + m1 + m2;
    }
    let s = t.elapsed().as_secs_f64();
    println!(
        "{name:>12}: {:7.1} M evaluations/s ({:.1} ns each) [{}]",
        n as f64 / s * 1e-6,
        s / n as f64 * 1e9,
        black_box(acc).is_finite()
    );
}

fn main() {
    let kn = 60e9 / 4e-4;
    time(
        "linear",
        Law::Linear(Linear::ball_ball(2e-4, 2e-4, 60e9, 1.5, 0.5)),
    );
    let fj = FlatJointParams {
        kn,
        ks: kn / 1.5,
        tensile: 1e12,
        cohesion: 1e12,
        tan_friction_angle: 0.2,
        friction: 0.5,
    };
    time(
        "flat joint",
        Law::FlatJoint(FlatJoint::bonded(fj, 2e-4, 2e-4, 4)),
    );
    let sj = SmoothJointParams {
        kn,
        ks: kn / 3.75,
        tensile: 1e12,
        cohesion: 1e12,
        tan_friction_angle: 0.2,
        friction: 0.5,
        tan_dilation: 0.0,
    };
    time(
        "smooth joint",
        Law::SmoothJoint(SmoothJoint::bonded(sj, 2e-4, 2e-4, [1.0, 0.0])),
    );
}
