//! Golden traces of the three contact laws (as LAMMPS's YAML force-style tests): each law is driven
//! through `contact::single` along one loading path — compress, bend, shear, pull apart, close,
//! slide, turn rigidly — and every step's response is compared **bit for bit** with
//! `tests/golden/<law>.json`. A change to a kernel's arithmetic, however small, shows up here with
//! the first step and field that moved. Re-bless on purpose, after checking that the change is
//! meant: `GBM2D_BLESS=1 cargo test --release --test integration golden`.
//!
//! The path is also checked to exercise what it claims (opening, closing, sliding at the Coulomb
//! limit, every element breaking, both break modes for the flat joint), so a re-blessed trace
//! cannot silently stop covering them.

use gbm2d::contact::JointParams;
use gbm2d::contact::smooth_joint::SmoothJointParams;
use gbm2d::contact::{Body, ContactLaw, FlatJoint, Law, Linear, SmoothJoint, single};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

const R1: f64 = 1.0e-3;
const R2: f64 = 0.8e-3;
/// Timestep [s]; with the segment speeds below a step moves piece 2 by 4–8 % of the tensile
/// failure displacement, short enough for the breaks to land on distinct steps.
const DT: f64 = 4e-7;

/// One segment of the loading path: `steps` steps with piece 2 at `velocity` [m/s] and the two
/// spins [rad/s]; a rigid turn (`rigid`) moves piece 2 on a circle about piece 1 at ω = spin 2.
struct Segment {
    name: &'static str,
    steps: usize,
    velocity: [f64; 2],
    spin1: f64,
    spin2: f64,
    rigid: bool,
}

const fn seg(name: &'static str, steps: usize, velocity: [f64; 2], spins: [f64; 2]) -> Segment {
    Segment {
        name,
        steps,
        velocity,
        spin1: spins[0],
        spin2: spins[1],
        rigid: false,
    }
}

/// The path every law follows. Speeds are 0.1–0.2 m/s (4–8·10⁻⁸ m per step against a tensile
/// failure displacement σ_c/k_n = 10⁻⁶ m); the bend turns piece 2 against piece 1 by 3.6·10⁻³ rad, enough to
/// break the outer elements of a compressed flat joint in tension; the slide is longer than a
/// smooth joint's elastic shear range μ k_n/k_s × the closing overlap.
const PATH: [Segment; 7] = [
    seg("compress", 8, [-0.1, 0.0], [0.0, 0.0]),
    seg("bend", 30, [0.0, 0.0], [-100.0, 200.0]),
    seg("shear", 40, [0.0, 0.15], [0.0, 0.0]),
    seg("pull apart", 48, [0.2, 0.0], [0.0, 0.0]),
    seg("close", 60, [-0.2, 0.0], [0.0, 0.0]),
    seg("slide", 60, [0.0, -0.2], [0.0, 0.0]),
    Segment {
        name: "rigid turn",
        steps: 25,
        velocity: [0.0, 0.0],
        spin1: 200.0,
        spin2: 200.0,
        rigid: true,
    },
];

/// One step's response, every field the solver uses (short keys: one line per step in the file;
/// `Trace::columns` spells them out with units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct Step {
    #[serde(rename = "seg")]
    segment: usize,
    #[serde(rename = "f")]
    force_n_m: [f64; 2],
    #[serde(rename = "m")]
    moment_nm_m: f64,
    #[serde(rename = "fn")]
    normal_force_n_m: f64,
    #[serde(rename = "fs")]
    shear_force_n_m: f64,
    #[serde(rename = "m1")]
    moment_1_nm_m: f64,
    #[serde(rename = "m2")]
    moment_2_nm_m: f64,
    #[serde(rename = "br")]
    broken: u8,
    #[serde(rename = "sh")]
    broken_in_shear: u8,
    #[serde(rename = "nb")]
    bonded_elements: u32,
    #[serde(rename = "e")]
    strain_energy_j_m: f64,
}

const COLUMNS: &str = "seg: segment index; f: force on piece 2 [N/m]; m: contact moment on \
    piece 2 [N·m/m]; fn: normal force, + tension [N/m]; fs: shear force [N/m]; m1, m2: moments \
    on pieces 1, 2 about their centres [N·m/m]; br, sh: bit e = element e broke / broke in shear; \
    nb: intact bond elements; e: strain energy [J/m]";

#[derive(Debug, Serialize, Deserialize)]
struct Trace {
    law: String,
    about: String,
    columns: String,
    dt_s: f64,
    radii_m: [f64; 2],
    segments: Vec<String>,
    steps: Vec<Step>,
}

/// Drive `law` along [`PATH`].
fn trace(name: &str, mut law: Law) -> Trace {
    let mut b1 = Body {
        radius: R1,
        ..Body::default()
    };
    let mut b2 = Body {
        position: [R1 + R2, 0.0],
        radius: R2,
        ..Body::default()
    };
    let mut steps = Vec::new();
    for (i, s) in PATH.iter().enumerate() {
        for _ in 0..s.steps {
            b1.spin = s.spin1;
            b2.spin = s.spin2;
            b2.velocity = if s.rigid {
                // v = ω ẑ × (x2 − x1): the pair turns as one body.
                [-s.spin2 * b2.position[1], s.spin2 * b2.position[0]]
            } else {
                s.velocity
            };
            let (r, m1, m2) = single(&mut law, &b1, &b2, DT);
            steps.push(Step {
                segment: i,
                force_n_m: r.force,
                moment_nm_m: r.moment,
                normal_force_n_m: r.normal_force,
                shear_force_n_m: r.shear_force,
                moment_1_nm_m: m1,
                moment_2_nm_m: m2,
                broken: r.broken,
                broken_in_shear: r.broken_in_shear,
                bonded_elements: law.bonded_elements(),
                strain_energy_j_m: law.strain_energy(),
            });
            b2.position[0] += b2.velocity[0] * DT;
            b2.position[1] += b2.velocity[1] * DT;
        }
    }
    Trace {
        law: name.to_string(),
        about: "contact::single along the path of tests/integration/golden.rs; compared bit for \
                bit; re-bless with GBM2D_BLESS=1"
            .to_string(),
        columns: COLUMNS.to_string(),
        dt_s: DT,
        radii_m: [R1, R2],
        segments: PATH.iter().map(|s| s.name.to_string()).collect(),
        steps,
    }
}

/// Compare with the blessed file (or write it when `GBM2D_BLESS` is set).
fn check_golden(t: &Trace) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(format!("{}.json", t.law));
    if std::env::var_os("GBM2D_BLESS").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, to_lines(t)).unwrap();
        return;
    }
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (bless with GBM2D_BLESS=1)", path.display()));
    let blessed: Trace = serde_json::from_str(&text).expect("golden trace parses");
    assert_eq!(blessed.steps.len(), t.steps.len(), "{}: step count", t.law);
    assert_eq!(blessed.dt_s.to_bits(), t.dt_s.to_bits());
    for (i, (a, b)) in blessed.steps.iter().zip(&t.steps).enumerate() {
        let bits = |s: &Step| {
            [
                s.force_n_m[0],
                s.force_n_m[1],
                s.moment_nm_m,
                s.normal_force_n_m,
                s.shear_force_n_m,
                s.moment_1_nm_m,
                s.moment_2_nm_m,
                s.strain_energy_j_m,
            ]
            .map(f64::to_bits)
        };
        let same = bits(a) == bits(b)
            && (a.segment, a.broken, a.broken_in_shear, a.bonded_elements)
                == (b.segment, b.broken, b.broken_in_shear, b.bonded_elements);
        assert!(
            same,
            "{}: step {i} ({}) differs from {}:\n blessed {a:?}\n now     {b:?}",
            t.law,
            PATH[b.segment].name,
            path.display()
        );
    }
}

/// The trace as JSON with one line per step, so a re-blessed file diffs step by step.
fn to_lines(t: &Trace) -> String {
    let head = Trace {
        steps: vec![],
        law: t.law.clone(),
        about: t.about.clone(),
        columns: t.columns.clone(),
        segments: t.segments.clone(),
        dt_s: t.dt_s,
        radii_m: t.radii_m,
    };
    let head = serde_json::to_string_pretty(&head).unwrap();
    let head = head.strip_suffix("[]\n}").expect("steps is the last field");
    let steps: Vec<String> = t
        .steps
        .iter()
        .map(|s| format!("    {}", serde_json::to_string(s).unwrap()))
        .collect();
    format!("{head}[\n{}\n  ]\n}}\n", steps.join(",\n"))
}

fn in_segment<'a>(t: &'a Trace, name: &str) -> impl Iterator<Item = &'a Step> {
    let i = PATH.iter().position(|s| s.name == name).unwrap();
    t.steps.iter().filter(move |s| s.segment == i)
}

/// Sliding at the Coulomb limit somewhere in `segment`: |F_s| = μ·|F_n| (to rounding) under
/// compression.
fn slides(t: &Trace, segment: &str, friction: f64) -> bool {
    in_segment(t, segment).any(|s| {
        s.normal_force_n_m < 0.0
            && (s.shear_force_n_m.abs() - friction * -s.normal_force_n_m).abs()
                <= 1e-12 * s.normal_force_n_m.abs()
    })
}

/// The path opens and closes the contact: tension or separation after the breaks, compression
/// again when it closes.
fn opens_and_closes(t: &Trace) {
    assert!(
        in_segment(t, "pull apart").any(|s| s.normal_force_n_m >= 0.0),
        "{}: pulling apart never opened the contact",
        t.law
    );
    assert!(
        in_segment(t, "close").last().unwrap().normal_force_n_m < 0.0,
        "{}: closing did not end in compression",
        t.law
    );
}

/// A rigid turn leaves the force magnitude of a closed contact unchanged to rounding over the
/// turn (the laws rotate their shear state with the pair or, for the smooth joint, keep a frame
/// fixed in space: then only the magnitude of the resultant is not conserved, so that law is
/// excluded by its caller).
fn rigid_turn_keeps_force(t: &Trace) {
    let turn: Vec<_> = in_segment(t, "rigid turn").collect();
    let norm = |s: &Step| s.force_n_m[0].hypot(s.force_n_m[1]);
    let (first, last) = (norm(turn[0]), norm(turn[turn.len() - 1]));
    assert!(
        (first - last).abs() <= 1e-3 * first,
        "{}: |F| {first} → {last} over a rigid turn of {} rad",
        t.law,
        PATH[6].spin2 * DT * turn.len() as f64
    );
}

const FRICTION: f64 = 0.5;

fn fj_params() -> JointParams {
    let kn = 1e13; // [Pa/m]: σ_c / k_n = 1e-6 m
    JointParams {
        kn,
        ks: kn / 1.5,
        tensile: 10e6,
        cohesion: 12e6,
        tan_friction_angle: 0.2,
        friction: FRICTION,
    }
}

#[test]
fn linear_contact_matches_its_golden_trace() {
    let l = Linear::ball_ball(R1, R2, 20e9, 1.5, FRICTION);
    let t = trace("linear", Law::Linear(l));
    assert!(
        t.steps
            .iter()
            .all(|s| s.broken == 0 && s.bonded_elements == 0),
        "a linear contact has nothing to break"
    );
    opens_and_closes(&t);
    assert!(slides(&t, "slide", FRICTION), "linear: never slid");
    rigid_turn_keeps_force(&t);
    check_golden(&t);
}

#[test]
fn flat_joint_matches_its_golden_trace() {
    let t = trace(
        "flat_joint",
        Law::FlatJoint(FlatJoint::bonded(fj_params(), R1, R2, 4)),
    );
    let broken = t.steps.iter().fold(0u8, |m, s| m | s.broken);
    let in_shear = t.steps.iter().fold(0u8, |m, s| m | s.broken_in_shear);
    assert_eq!(broken, 0b1111, "every element breaks along the path");
    assert!(
        in_shear != 0 && in_shear != broken,
        "both modes occur: shear bits {in_shear:04b} of {broken:04b}"
    );
    let first_breaks: Vec<usize> = (0..4)
        .map(|e| {
            t.steps
                .iter()
                .position(|s| s.broken & (1 << e) != 0)
                .unwrap()
        })
        .collect();
    let mut distinct = first_breaks.clone();
    distinct.sort();
    distinct.dedup();
    assert!(
        distinct.len() >= 2,
        "elements break progressively, not all at once: {first_breaks:?}"
    );
    assert_eq!(t.steps.last().unwrap().bonded_elements, 0);
    opens_and_closes(&t);
    assert!(slides(&t, "slide", FRICTION), "flat joint: never slid");
    rigid_turn_keeps_force(&t);
    check_golden(&t);
}

#[test]
fn smooth_joint_matches_its_golden_trace() {
    let kn = 1e13;
    let p = SmoothJointParams {
        joint: JointParams {
            kn,
            ks: kn / 5.0,
            tensile: 10e6,
            cohesion: 12e6,
            tan_friction_angle: 0.2,
            friction: FRICTION,
        },
        tan_dilation: 0.05,
    };
    let t = trace(
        "smooth_joint",
        Law::SmoothJoint(SmoothJoint::bonded(p, R1, R2, [1.0, 0.0])),
    );
    assert_eq!(
        t.steps.iter().filter(|s| s.broken != 0).count(),
        1,
        "the joint breaks once"
    );
    assert_eq!(t.steps.last().unwrap().bonded_elements, 0);
    assert!(
        t.steps.iter().all(|s| s.moment_nm_m == 0.0),
        "a smooth joint transmits no moment of its own"
    );
    opens_and_closes(&t);
    assert!(slides(&t, "slide", FRICTION), "smooth joint: never slid");
    check_golden(&t);
}
