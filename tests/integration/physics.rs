//! Physics checks of the contact laws and the engine (issue 4). Tolerances come from the equations:
//! forces are linear in the displacements, so exact comparisons hold to rounding (1e-9 relative).

use gbm2d::contact::JointParams;
use gbm2d::contact::assignment::NewContacts;
use gbm2d::contact::flat_joint::Installation;
use gbm2d::contact::smooth_joint::SmoothJointParams;
use gbm2d::contact::{Body, ContactLaw, FlatJoint, Law, Linear, SmoothJoint, kinematics, single};
use gbm2d::model::Balls;
use gbm2d::solver::{Contact, Settings, Solver};

const R: f64 = 1e-3;

fn body(x: f64, y: f64) -> Body {
    Body {
        position: [x, y],
        velocity: [0.0, 0.0],
        spin: 0.0,
        radius: R,
    }
}

fn fj_params() -> JointParams {
    let kn = 60e9 / (2.0 * R);
    JointParams {
        kn,
        ks: kn / 1.5,
        tensile: 20e6,
        cohesion: 200e6,
        tan_friction_angle: 0.3,
        friction: 0.5,
    }
}

#[test]
fn linear_contact_stiffness_and_coulomb_limit() {
    let l = Linear::ball_ball(R, R, 60e9, 1.5, 0.5);
    assert!((l.kn - 60e9).abs() < 1.0, "equal discs: kn = E* t");
    let (b1, mut b2) = (body(0.0, 0.0), body(2.0 * R - 1e-6, 0.0));
    let (r, _, _) = single(&mut Law::Linear(l), &b1, &b2, 0.0);
    assert!((r.normal_force + 60e9 * 1e-6).abs() < 1e-3 * 60e9 * 1e-6 * 1e-6);
    assert!(r.force[0] > 0.0, "compression pushes piece 2 away");
    // Shear: move piece 2 along +y; the force opposes the motion until the Coulomb limit.
    b2.velocity = [0.0, 1.0];
    let mut law = Law::Linear(l);
    for _ in 0..1000 {
        single(&mut law, &b1, &b2, 1e-9);
    }
    let Law::Linear(after) = &law else {
        unreachable!()
    };
    assert!((after.shear_force.abs() - 0.5 * 60e9 * 1e-6).abs() < 1e-9 * 60e9 * 1e-6);
    assert!(after.shear_force < 0.0);
}

#[test]
fn bonded_flat_joint_breaks_in_tension_exactly_at_its_strength() {
    let p = fj_params();
    let mut fj = FlatJoint::bonded(p, R, R, 4);
    let (b1, mut b2) = (body(0.0, 0.0), body(2.0 * R, 0.0));
    b2.velocity = [1.0, 0.0];
    let dt = 1e-9; // opening 1e-9 m per step: σ grows by k_n·1e-9 = 3e4 Pa per step
    let mut last_sigma = 0.0;
    for step in 0..100_000 {
        let k = kinematics(&b1, &b2, dt);
        let r = fj.respond(&k);
        if r.broken != 0 {
            assert_eq!(
                r.broken, 0b1111,
                "uniform tension breaks all elements at once"
            );
            let sigma_now = p.kn * fj.gap;
            assert!(
                last_sigma < p.tensile && sigma_now >= p.tensile,
                "step {step}"
            );
            assert!(sigma_now - p.tensile <= p.kn * 1e-9 * 1.0001);
            assert_eq!(r.normal_force, 0.0, "a broken, open joint carries nothing");
            return;
        }
        last_sigma = r.normal_force / (2.0 * R);
    }
    panic!("never broke");
}

#[test]
fn bonded_flat_joint_breaks_in_shear_at_c_minus_sigma_tan_phi() {
    let p = fj_params();
    let mut fj = FlatJoint::bonded(p, R, R, 4);
    let (b1, mut b2) = (body(0.0, 0.0), body(2.0 * R, 0.0));
    // Pre-compress: σ = −50 MPa, so τ_c = c + 50 MPa·tanφ = 215 MPa.
    b2.velocity = [-1.0, 0.0];
    let gap = -50e6 / p.kn;
    fj.respond(&kinematics(&b1, &b2, -gap));
    b2.velocity = [0.0, 10.0];
    let tau_c = p.cohesion + 50e6 * p.tan_friction_angle;
    let ell = 0.5 * R;
    for _ in 0..1_000_000 {
        let before = fj.shear[0] / ell;
        let r = fj.respond(&kinematics(&b1, &b2, 1e-9));
        if r.broken != 0 {
            let trial = before.abs() + p.ks * 1e-8;
            assert!(before.abs() < tau_c && trial >= tau_c * (1.0 - 1e-9));
            assert_eq!(r.broken_in_shear, r.broken);
            // Broken under compression: friction caps the shear at μ·|F_n|.
            let cap = p.friction * 50e6 * ell;
            assert!((fj.shear[0].abs() - cap).abs() < 1e-6 * cap);
            return;
        }
    }
    panic!("never broke");
}

#[test]
fn a_flat_joint_with_a_broken_element_still_carries_compression_and_bending() {
    let p = fj_params();
    let mut fj = FlatJoint::bonded(p, R, R, 4);
    fj.bonded = 0b1110; // element 0 broken
    fj.gap = -1e-7;
    fj.bend = 0.0;
    let k = kinematics(&body(0.0, 0.0), &body(2.0 * R, 0.0), 0.0);
    let r = fj.respond(&k);
    // Uniform compression: all four elements carry k_n A_e g.
    assert!((r.normal_force - p.kn * 2.0 * R * -1e-7).abs() < 1e-9 * (p.kn * 2.0 * R * 1e-7));
    // Pure bend on the intact joint: M = −k_n I θ_b; with element 0 open in tension part of it is lost,
    // but the joint still resists rotation.
    let mut intact = FlatJoint::bonded(p, R, R, 4);
    intact.bend = 1e-6;
    let m_intact = intact.respond(&k).moment;
    assert!((m_intact + p.kn * intact.bending_inertia() * 1e-6).abs() < 1e-9 * m_intact.abs());
    let mut broken = FlatJoint::bonded(p, R, R, 4);
    broken.bonded = 0b1110;
    broken.bend = 1e-6;
    let m_broken = broken.respond(&k).moment;
    assert!(
        m_broken < 0.0 && m_broken.abs() < m_intact.abs() && m_broken.abs() > 0.5 * m_intact.abs()
    );
}

#[test]
fn a_slit_flat_joint_carries_compression_and_friction_but_never_tension() {
    let p = fj_params();
    let mut fj = FlatJoint::new(p, R, R, 4, 1.0, Installation::Slit);
    let (b1, mut b2) = (body(0.0, 0.0), body(2.0 * R, 0.0));
    // Open by 1e-6 m: a bonded joint would carry k_n A · 1e-6 of tension; a slit one nothing.
    b2.velocity = [1.0, 0.0];
    let r = fj.respond(&kinematics(&b1, &b2, 1e-6));
    assert_eq!((r.normal_force, r.shear_force, r.broken), (0.0, 0.0, 0));
    // Close to a 1e-7 m overlap: compression k_n A g over the whole interface.
    b2.velocity = [-1.0, 0.0];
    let r = fj.respond(&kinematics(&b1, &b2, 1.1e-6));
    let expected = p.kn * 2.0 * R * -1e-7;
    assert!((r.normal_force - expected).abs() < 1e-9 * expected.abs());
    // Shear far beyond the strength of a bond: slip at μ|F_n|, and no element ever breaks.
    b2.velocity = [0.0, 1.0];
    for _ in 0..1000 {
        let r = fj.respond(&kinematics(&b1, &b2, 1e-9));
        assert_eq!(r.broken, 0);
    }
    let total: f64 = fj.shear.iter().sum();
    assert!((total.abs() - p.friction * expected.abs()).abs() < 1e-6 * expected.abs());
}

#[test]
fn a_gapped_flat_joint_carries_nothing_until_its_gap_closes() {
    let p = fj_params();
    let g0 = 2e-6;
    let mut fj = FlatJoint::new(p, R, R, 4, 1.0, Installation::Gapped(g0));
    let (b1, mut b2) = (body(0.0, 0.0), body(2.0 * R, 0.0));
    b2.velocity = [-1.0, 0.0];
    // Approach by 1.9e-6 m (< g0) in steps: no force at any step.
    for _ in 0..19 {
        let r = fj.respond(&kinematics(&b1, &b2, 1e-7));
        assert_eq!((r.normal_force, r.moment), (0.0, 0.0));
    }
    // Another 0.6e-6 m: 0.5e-6 m past closure.
    let r = fj.respond(&kinematics(&b1, &b2, 6e-7));
    let expected = p.kn * 2.0 * R * -5e-7;
    assert!((r.normal_force - expected).abs() < 1e-6 * expected.abs());
}

/// A solver without walls; `settings` = (local damping, timestep safety, Verlet skin [m]).
fn solver(balls: Balls, contacts: Vec<Contact>, settings: (f64, f64, f64)) -> Solver {
    let new = NewContacts::linear(60e9, 1.5, 0.5);
    let (damping, timestep_safety, skin) = settings;
    let settings = Settings {
        damping,
        timestep_safety,
        skin,
        max_speed: 1e3,
        fixed_timestep: None,
    };
    Solver::new(balls, Vec::new(), contacts, new, settings)
}

/// Two balls joined by a flat joint with every element broken, compressed by `overlap` [m].
fn broken_pair(overlap: f64) -> Solver {
    let balls = Balls::new(&[[0.0, 0.0], [2.0 * R, 0.0]], &[R, R], 2650.0);
    let mut fj = FlatJoint::new(fj_params(), R, R, 4, 1.0, Installation::Slit);
    fj.gap = -overlap;
    let contacts = vec![Contact {
        i: 0,
        j: 1,
        law: Law::FlatJoint(fj),
    }];
    solver(balls, contacts, (0.0, 0.8, 0.2 * R))
}

/// The moment M_c of contact 0 of `s` (a copy of it) when ball 2 turns by 1e-4 rad.
fn moment_under_rotation(s: &Solver) -> f64 {
    let mut law = s.contacts[0].law.clone();
    let b1 = body(s.balls.x[0], s.balls.y[0]);
    let mut b2 = body(s.balls.x[1], s.balls.y[1]);
    b2.spin = 1.0;
    single(&mut law, &b1, &b2, 1e-4).0.moment
}

#[test]
fn a_fully_broken_flat_joint_resists_rotation_while_its_pieces_stay_within_detection_range() {
    let mut s = broken_pair(2e-6);
    // The whole interface stays closed (2e-6 m ≫ θ R = 1e-7 m): M_c = −k_n I θ_b exactly.
    let Law::FlatJoint(fj) = &s.contacts[0].law else {
        unreachable!()
    };
    let expected = -fj.params.kn * fj.bending_inertia() * 1e-4;
    let m0 = moment_under_rotation(&s);
    assert!(
        (m0 - expected).abs() < 1e-9 * expected.abs(),
        "{m0} vs {expected}"
    );
    // Slide ball 2 along the interface by a quarter of the skin (friction caps the shear): still a
    // flat joint after detection, still closed, still resisting rotation as before.
    s.balls.vy[1] = 0.05 * R / 1e-3;
    s.compute_forces(1e-3);
    s.balls.y[1] += 0.05 * R;
    s.balls.vy[1] = 0.0;
    s.rebuild();
    assert!(
        matches!(s.contacts[0].law, Law::FlatJoint(_)),
        "{:?}",
        s.contacts
    );
    let m1 = moment_under_rotation(&s);
    assert!(
        (m1 - expected).abs() < 1e-9 * expected.abs(),
        "{m1} vs {expected}"
    );
    // Beyond the detection range the contact is deleted (a later touch gets a linear contact).
    s.balls.x[1] += 0.5 * R;
    s.rebuild();
    assert!(s.contacts.is_empty(), "{:?}", s.contacts);
}

#[test]
fn the_timestep_counts_a_tilted_smooth_joint_normal_spring_against_rotation() {
    // Joint normal 80° off the line of centres: its normal spring acts almost tangentially.
    let beta = 80f64.to_radians();
    let joint = sj([beta.cos(), beta.sin()]);
    let (kn, ks) = (
        joint.params.joint.kn * joint.area,
        joint.params.joint.ks * joint.area,
    );
    let balls = Balls::new(&[[0.0, 0.0], [2.0 * R, 0.0]], &[R, R], 2650.0);
    let (m, inertia) = (balls.mass[0], balls.inertia[0]);
    let contacts = vec![Contact {
        i: 0,
        j: 1,
        law: Law::SmoothJoint(joint),
    }];
    let mut s = solver(balls, contacts, (0.0, 0.8, 0.2 * R));
    let kr = (kn * beta.sin().powi(2) + ks * beta.cos().powi(2)) * R * R;
    let expected = 0.8 * (m / (kn + ks)).sqrt().min((inertia / kr).sqrt());
    assert!(
        (s.dt - expected).abs() < 1e-12 * expected,
        "{} vs {expected}",
        s.dt
    );
    // At that step the pair's (shadow) energy stays within 1 % (no damping; the rest is the
    // contact point moving with the rotation); at twice that step the rocking mode the tilted
    // normal spring stiffens (ω ≈ √2·√(K_r/I), so ωΔt ≈ 2.3 > 2) blows up.
    let run = |s: &mut Solver| {
        s.balls.spin[1] = 100.0;
        let e0 = energy_step(s);
        (0..20_000)
            .map(|_| (energy_step(s) / e0 - 1.0).abs())
            .fold(0.0f64, f64::max)
    };
    let mut stable = s.clone();
    let drift = run(&mut stable);
    assert!(drift < 1e-2, "{drift}");
    s.settings.fixed_timestep = Some(2.0 * expected);
    s.rebuild();
    let growth = run(&mut s);
    assert!(growth > 1.0, "{growth}");
}

fn sj(normal: [f64; 2]) -> SmoothJoint {
    let kn = 40e9 / (2.0 * R);
    let p = SmoothJointParams {
        joint: JointParams {
            kn,
            ks: kn / 3.75,
            tensile: 5e6,
            cohesion: 50e6,
            tan_friction_angle: 0.2,
            friction: 0.5,
        },
        tan_dilation: 0.0,
    };
    SmoothJoint::bonded(p, R, R, normal)
}

#[test]
fn an_unbonded_smooth_joint_slides_at_the_coulomb_limit_and_lets_balls_pass() {
    // Joint at 45° to the line of centres; pre-compress along the joint normal, then slide.
    let n = [
        std::f64::consts::FRAC_1_SQRT_2,
        std::f64::consts::FRAC_1_SQRT_2,
    ];
    let mut j = sj(n);
    j.bonded = false;
    let b1 = body(0.0, 0.0);
    let mut b2 = body(2.0 * R, 0.0);
    b2.velocity = [-n[0], -n[1]];
    j.respond(&kinematics(&b1, &b2, 1e-8));
    let fn_ = j.normal_force;
    assert!(fn_ < 0.0);
    b2.velocity = [-n[1] * 10.0, n[0] * 10.0]; // along t̂_j
    for _ in 0..20_000 {
        let r = j.respond(&kinematics(&b1, &b2, 1e-7));
        assert!(r.shear_force.abs() <= -0.5 * fn_ * (1.0 + 1e-12));
        b2.position[0] += b2.velocity[0] * 1e-7;
        b2.position[1] += b2.velocity[1] * 1e-7;
    }
    assert!(
        (j.shear_force.abs() + 0.5 * fn_).abs() < 1e-9 * fn_.abs(),
        "slides at μ|F_n|"
    );
    assert!(
        (j.normal_force - fn_).abs() < 1e-9 * fn_.abs(),
        "no centre-line repulsion as balls pass"
    );
    // Piece 2 has moved 20 mm along the joint: far past piece 1, still no extra normal force.
    assert!(b2.position[0] < -R);
}

#[test]
fn smooth_joint_tension_break_at_strength() {
    let mut j = sj([1.0, 0.0]);
    let (b1, mut b2) = (body(0.0, 0.0), body(2.0 * R, 0.0));
    b2.velocity = [1.0, 0.0];
    for _ in 0..1_000_000 {
        let before = j.normal_force / j.area;
        let r = j.respond(&kinematics(&b1, &b2, 1e-9));
        if r.broken != 0 {
            assert!(before < 5e6 && before + j.params.joint.kn * 1e-9 >= 5e6 * (1.0 - 1e-9));
            assert_eq!(r.broken_in_shear, 0);
            return;
        }
    }
    panic!("never broke");
}

/// A small bonded lattice: hexagonal packing of `nx × ny` equal balls, flat joints everywhere but a
/// smooth-joint column in the middle.
fn lattice(nx: usize, ny: usize, damping: f64, safety: f64) -> Solver {
    let mut centres = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let x = (2 * i + j % 2) as f64 * R;
            centres.push([x, j as f64 * R * 3f64.sqrt()]);
        }
    }
    let radii = vec![R; centres.len()];
    let balls = Balls::new(&centres, &radii, 2650.0);
    let mut contacts = Vec::new();
    for a in 0..centres.len() {
        for b in a + 1..centres.len() {
            let d = ((centres[a][0] - centres[b][0]).powi(2)
                + (centres[a][1] - centres[b][1]).powi(2))
            .sqrt();
            if d < 2.0 * R * 1.001 {
                let boundary = (centres[a][0] < nx as f64 * R) != (centres[b][0] < nx as f64 * R);
                let law = if boundary {
                    let n = [
                        (centres[b][0] - centres[a][0]) / d,
                        (centres[b][1] - centres[a][1]) / d,
                    ];
                    Law::SmoothJoint(sj(n))
                } else {
                    Law::FlatJoint(FlatJoint::bonded(fj_params(), R, R, 4))
                };
                contacts.push(Contact {
                    i: a as u32,
                    j: b as u32,
                    law,
                });
            }
        }
    }
    solver(balls, contacts, (damping, safety, 0.1 * R))
}

fn kick(s: &mut Solver, amplitude: f64) {
    let mut rng = gbm2d::rng::stream(5, "test", "kick", 0);
    for i in 0..s.balls.len() {
        s.balls.vx[i] = gbm2d::rng::uniform(&mut rng, -amplitude, amplitude);
        s.balls.vy[i] = gbm2d::rng::uniform(&mut rng, -amplitude, amplitude);
        s.balls.spin[i] = gbm2d::rng::uniform(&mut rng, -amplitude, amplitude) / R;
    }
}

/// Leapfrog's conserved energy for a linear system: ½ m v₋·v₊ + strain energy at the full step.
fn energy_step(s: &mut Solver) -> f64 {
    let b = &s.balls;
    let (vx, vy, w) = (b.vx.clone(), b.vy.clone(), b.spin.clone());
    let strain = s.strain_energy();
    s.cycle().unwrap();
    let b = &s.balls;
    let mut k = 0.0;
    for i in 0..b.len() {
        k += 0.5 * b.mass[i] * (vx[i] * b.vx[i] + vy[i] * b.vy[i])
            + 0.5 * b.inertia[i] * w[i] * b.spin[i];
    }
    k + strain
}

#[test]
fn energy_is_conserved_without_damping_and_never_grows_with_it() {
    // Small amplitude (no breakage, geometric nonlinearity ~ strain 1e-6): leapfrog conserves the
    // shadow energy of a linear system exactly; what remains is O(strain) nonlinearity and rounding.
    let mut s = lattice(8, 8, 0.0, 0.3);
    kick(&mut s, 1e-3);
    let e0 = energy_step(&mut s);
    let mut worst: f64 = 0.0;
    for _ in 0..10_000 {
        let e = energy_step(&mut s);
        worst = worst.max((e / e0 - 1.0).abs());
    }
    assert!(worst < 1e-3, "relative energy error {worst}");
    let mut d = lattice(8, 8, 0.7, 0.3);
    kick(&mut d, 1e-3);
    let mut prev = energy_step(&mut d);
    for _ in 0..2_000 {
        let e = energy_step(&mut d);
        assert!(
            e <= prev * (1.0 + 1e-9),
            "damped energy grew: {prev} -> {e}"
        );
        prev = e;
    }
}

#[test]
fn the_computed_timestep_is_stable_and_a_few_times_it_is_not() {
    let mut s = lattice(6, 6, 0.0, 0.8);
    kick(&mut s, 1e-3);
    let dt = s.dt;
    let e0 = energy_step(&mut s);
    s.run(5_000).unwrap();
    let e1 = energy_step(&mut s);
    assert!(
        (e1 / e0 - 1.0).abs() < 0.05,
        "stable at the computed Δt: {e0} -> {e1}"
    );
    let mut u = lattice(6, 6, 0.0, 0.8);
    u.settings.fixed_timestep = Some(4.0 * dt);
    u.rebuild();
    kick(&mut u, 1e-3);
    let blew_up = (0..5_000).any(|_| u.cycle().is_err() || u.strain_energy() > 1e6 * e0);
    assert!(blew_up, "4 × Δt should be unstable");
}

#[test]
fn forces_are_equal_and_opposite_and_rigid_motion_leaves_them_unchanged() {
    let mut s = lattice(6, 6, 0.0, 0.5);
    kick(&mut s, 1e-2);
    s.run(200).unwrap();
    let b = &s.balls;
    let scale: f64 = (0..b.len())
        .map(|i| b.fx[i].abs() + b.fy[i].abs())
        .sum::<f64>();
    let (sx, sy): (f64, f64) = (b.fx.iter().sum(), b.fy.iter().sum());
    assert!(
        sx.abs() < 1e-12 * scale && sy.abs() < 1e-12 * scale,
        "net force {sx}, {sy}"
    );
    // Net moment about the origin: Σ (M_i + x_i × F_i) = 0.
    let m: f64 = (0..b.len())
        .map(|i| b.moment[i] + b.x[i] * b.fy[i] - b.y[i] * b.fx[i])
        .sum();
    let mscale: f64 = (0..b.len())
        .map(|i| b.moment[i].abs() + (b.x[i] * b.fy[i]).abs())
        .sum();
    assert!(m.abs() < 1e-10 * mscale, "net moment {m}");
    // Rigid motion: every ball moves as v + ω ẑ×x with the same ω ⇒ Δδ = 0 at every contact.
    let mut r = lattice(6, 6, 0.0, 0.5);
    kick(&mut r, 1e-2);
    r.run(50).unwrap();
    let snapshot: Vec<(f64, f64)> = r
        .contacts
        .iter()
        .map(|c| match &c.law {
            Law::FlatJoint(f) => (f.gap, f.shear.iter().sum()),
            Law::SmoothJoint(j) => (j.opening, j.shear_force),
            Law::Linear(l) => (l.normal_force, l.shear_force),
        })
        .collect();
    for i in 0..r.balls.len() {
        r.balls.vx[i] = 0.3 - 50.0 * r.balls.y[i];
        r.balls.vy[i] = -0.2 + 50.0 * r.balls.x[i];
        r.balls.spin[i] = 50.0;
    }
    r.compute_forces(r.dt);
    for (c, (a, b)) in r.contacts.iter().zip(&snapshot) {
        let (x, y) = match &c.law {
            Law::FlatJoint(f) => (f.gap, f.shear.iter().sum()),
            Law::SmoothJoint(j) => (j.opening, j.shear_force),
            Law::Linear(l) => (l.normal_force, l.shear_force),
        };
        assert!(
            (x - a).abs() <= 1e-9 * a.abs().max(1e-12) && (y - b).abs() <= 1e-9 * b.abs().max(1e-6),
            "{a} {b} -> {x} {y}"
        );
    }
}

/// `f` on a fresh solver over the bench specimen of 3000 balls of `study` (built into `scratch`
/// by the first call, read back by later ones), in a pool of `threads` threads.
fn in_pool<T: Send>(
    threads: usize,
    study: &gbm2d::config::Study,
    scratch: &crate::common::Scratch,
    f: impl FnOnce(gbm2d::solver::Solver) -> T + Send,
) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(|| {
            f(gbm2d::bench::specimen(study, 3000, &scratch.opts)
                .unwrap()
                .solver)
        })
}

#[test]
fn a_breaking_specimen_is_bit_identical_for_1_2_and_4_threads() {
    let study = gbm2d::config::Study::quick();
    let scratch = crate::common::scratch();
    let run = |threads: usize| {
        in_pool(threads, &study, &scratch, |mut s| {
            // Fast platens so bonds break within the test.
            s.walls[0].velocity = [0.0, 0.5];
            s.walls[1].velocity = [0.0, -0.5];
            s.run(4000).unwrap();
            let bits: Vec<u64> = s
                .balls
                .x
                .iter()
                .chain(&s.balls.y)
                .chain(&s.balls.spin)
                .map(|v| v.to_bits())
                .collect();
            (bits, s.breaks.len(), s.walls[1].force[1].to_bits())
        })
    };
    let one = run(1);
    assert!(
        one.1 > 0,
        "no bond broke: the test would not exercise breakage"
    );
    assert_eq!(one, run(2));
    assert_eq!(one, run(4));
}

/// The activity-controlled platen (`[loading.fast_phase]`) on a breaking specimen: the same bits
/// for 1 and 2 threads, and it did switch to the slow phase (so the switch itself was compared).
#[test]
fn the_fast_phase_is_bit_identical_for_1_and_2_threads() {
    use gbm2d::protocol::platens::{BOTTOM, FreeSides, TOP, run, window_steps};
    let mut study = gbm2d::config::Study::quick();
    study.loading.platen_velocity = 0.1;
    study.loading.ramp_steps = 400;
    study.loading.max_axial_strain = 6e-4;
    study.loading.fast_phase = Some(gbm2d::config::FastPhase {
        velocity_factor: 4.0,
        until_crack_fraction: 0.0,
    });
    let scratch = crate::common::scratch();
    let test = |threads: usize| {
        in_pool(threads, &study, &scratch, |mut s| {
            let length0 = s.walls[TOP].a[1] - s.walls[BOTTOM].a[1];
            let bar = indicatif::ProgressBar::hidden();
            let table = gbm2d::contact::assignment::MaterialTable::new(
                &gbm2d::contact::assignment::Materials::of(&study),
                &gbm2d::contact::assignment::Multipliers::default(),
            );
            let rig = gbm2d::protocol::Rig::of(&study, &table, &bar);
            let r = run(&mut s, &rig, length0, &mut FreeSides, 0).unwrap();
            let bits: Vec<u64> = r
                .samples
                .iter()
                .flat_map(|x| [x.force, x.axial_strain])
                .chain(s.balls.x.iter().chain(&s.balls.y).copied())
                .map(f64::to_bits)
                .collect();
            // Steps of this test (the loop's count, the fast phase's end is in it).
            let steps = r.samples.len() as u64 * window_steps(&study.loading);
            (bits, r.cracks.len(), r.fast_end, steps)
        })
    };
    let one = test(1);
    let (end, steps) = (one.2.expect("the first crack ended the fast phase"), one.3);
    assert!(
        end + study.loading.ramp_steps < steps,
        "the slow phase ran: fast phase ended at step {end} of {steps}"
    );
    assert_eq!(one, test(2));
}
