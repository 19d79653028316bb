//! Contact-kernel micro-benchmarks (`cargo bench`): evaluations per second of each law through the
//! same `single()` entry point the tests use, on loaded but unbroken contacts. Two figures per law:
//! *latency* — one contact evaluated again and again (each evaluation waits for the state the last
//! one wrote), and *throughput* — 4096 independent contacts evaluated in turn, as the engine's
//! force loop does.

use gbm2d::contact::smooth_joint::SmoothJointParams;
use gbm2d::contact::{Body, FlatJoint, JointParams, Law, Linear, SmoothJoint, single};
use std::hint::black_box;
use std::time::Instant;

const R: f64 = 2e-4;

/// Piece 2 of contact `k` of a set: slightly overlapping piece 1 at the origin, in a direction
/// that varies with k (so the frames differ, as in a specimen).
fn partner(k: usize) -> Body {
    let a = 0.37 * k as f64;
    let d = 2.0 * R - 1e-8;
    Body {
        position: [d * a.cos(), d * a.sin()],
        velocity: [-1e-4, 1e-4],
        spin: 1e-3,
        radius: R,
    }
}

fn time(name: &str, law: Law) {
    let b1 = Body {
        position: [0.0, 0.0],
        velocity: [0.0, 0.0],
        spin: 0.0,
        radius: R,
    };
    let n = 5_000_000u64;
    let mut acc = 0.0;
    // Latency: one contact; alternate the direction so it stays loaded and intact.
    let (mut one, mut b2) = (law.clone(), partner(0));
    let t = Instant::now();
    for k in 0..n {
        b2.velocity[0] = if k % 2000 < 1000 { -1e-4 } else { 1e-4 };
        let (resp, m1, m2) = single(black_box(&mut one), black_box(&b1), black_box(&b2), 1e-8);
        acc += resp.force[0] + m1 + m2;
    }
    let latency = t.elapsed().as_secs_f64() / n as f64;
    // Throughput: many independent contacts.
    let mut set: Vec<(Law, Body)> = (0..4096).map(|k| (law.clone(), partner(k))).collect();
    let rounds = n / set.len() as u64;
    let t = Instant::now();
    for round in 0..rounds {
        let v = if round % 400 < 200 { -1e-4 } else { 1e-4 };
        for (l, b2) in set.iter_mut() {
            b2.velocity[0] = v;
            let (resp, m1, m2) = single(black_box(l), black_box(&b1), black_box(b2), 1e-8);
            acc += resp.force[0] + m1 + m2;
        }
    }
    let throughput = t.elapsed().as_secs_f64() / (rounds * set.len() as u64) as f64;
    println!(
        "{name:>12}: latency {:5.1} ns, throughput {:5.1} ns per evaluation ({:.1} M/s) [{}]",
        latency * 1e9,
        throughput * 1e9,
        1e-6 / throughput,
        black_box(acc).is_finite()
    );
}

fn main() {
    let kn = 60e9 / 4e-4;
    time(
        "linear",
        Law::Linear(Linear::ball_ball(2e-4, 2e-4, 60e9, 1.5, 0.5)),
    );
    let fj = JointParams {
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
        joint: JointParams {
            ks: kn / 3.75,
            ..fj
        },
        tan_dilation: 0.0,
    };
    time(
        "smooth joint",
        Law::SmoothJoint(SmoothJoint::bonded(sj, 2e-4, 2e-4, [1.0, 0.0])),
    );
}
