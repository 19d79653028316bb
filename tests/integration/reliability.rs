//! Inputs that used to get through (issue 35), the exit status of every failure class, and a
//! study-file fuzzer: whatever a study file holds, the answer is exit 2 with one line or a valid
//! plan with a finite predicted cost — never a panic, a hang or a write.

use crate::common::{TINY, gbm2d, ok, project};
use gbm2d::config::Study;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::Path;
use std::time::{Duration, Instant};

/// Every file below `dir` (relative paths), sorted.
fn files(dir: &Path) -> Vec<String> {
    crate::common::tree(dir)
        .into_iter()
        .map(|(p, _)| p.display().to_string())
        .collect()
}

/// `edit` of the test study: exit 2 from `run` and `status`, one line naming `expect`, nothing
/// written.
fn refused(d: &Path, edit: (&str, &str), expect: &str) {
    let (from, to) = edit;
    assert!(TINY.contains(from), "{from}");
    std::fs::write(d.join("bad.toml"), TINY.replacen(from, to, 1)).unwrap();
    let before = files(d);
    for cmd in ["run", "status"] {
        let o = gbm2d(d, &[cmd, "bad.toml"]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{cmd} {to}: {err}");
        assert!(err.contains(expect), "{to}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
    }
    assert_eq!(files(d), before, "{to}: bad input wrote something");
}

#[test]
fn values_that_made_a_run_take_forever_or_blow_up_are_refused_naming_their_field() {
    let d = project();
    let cases: &[((&str, &str), &str)] = &[
        (
            ("platen_velocity_m_s = 0.1", "platen_velocity_m_s = 1e-9"),
            "loading.platen_velocity_m_s = 1e-9: must be >= 0.00001 m/s",
        ),
        (
            ("fj_emod_gpa = 53.0", "fj_emod_gpa = 1e9"),
            "minerals[0].fj_emod_gpa = 1e9: must be in [0.1, 2000]",
        ),
        (
            ("alpha_emod = 0.65", "alpha_emod = 1e9"),
            "grain_boundary.alpha_emod = 1e9: must be in [0.01, 10]",
        ),
        (
            ("\nkratio = 1.5", "\nkratio = 1e-300"),
            "default_contact.kratio = 1e-300: must be in [0.1, 20]",
        ),
        (
            ("fj_kratio = 1.5", "fj_kratio = 0.0001"),
            "minerals[0].fj_kratio = 0.0001",
        ),
        (
            ("alpha_cohesion = 0.35", "alpha_cohesion = 1e12"),
            "grain_boundary.alpha_cohesion = 1e12",
        ),
        // The field that sets the tessellation's size is the margin, not the seed diameter.
        (
            ("domain_margin_mm = 4.0", "domain_margin_mm = 1e6"),
            "tessellation.domain_margin_mm",
        ),
        // A short label names a DXF layer and CSV columns: no path separator, no line break.
        (
            ("short = \"Pl\"", "short = \"P/l\""),
            "minerals[1].short = \"P/l\": must be 1 to 8 ASCII letters or digits",
        ),
        (
            ("short = \"Pl\"", "short = \"P\\nl\""),
            "minerals[1].short = \"P\\nl\"",
        ),
        (
            ("name = \"plagioclase\"", "name = \"plagio,clase\\n\""),
            "minerals[1].name",
        ),
    ];
    for (edit, expect) in cases {
        refused(d.path(), *edit, expect);
    }
    // A study file is read with a size cap: /dev/zero is refused at once.
    let t0 = Instant::now();
    let o = gbm2d(d.path(), &["status", "/dev/zero"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("larger than 1024 KiB"), "{err}");
    assert!(t0.elapsed() < Duration::from_secs(10));
}

/// A valid study whose predicted cost is far beyond the limit is refused by `run` and `sbatch`
/// (exit 2, naming the field that drives it) unless `--allow-cost`; `status --cost` still
/// answers.
#[test]
fn a_run_predicted_to_cost_thousands_of_core_hours_needs_allow_cost() {
    let d = project();
    let slow = TINY
        .replacen("platen_velocity_m_s = 0.1", "platen_velocity_m_s = 1e-5", 1)
        .replacen("radius_min_mm = 0.8", "radius_min_mm = 0.1", 1);
    std::fs::write(d.path().join("slow.toml"), slow).unwrap();
    for args in [&["run", "slow.toml"][..], &["sbatch", "slow.toml"]] {
        let o = gbm2d(d.path(), args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains("loading.platen_velocity_m_s: the missing instances would take about")
                && err.contains("--allow-cost"),
            "{err}"
        );
    }
    assert!(!d.path().join("pipeline/.cache").exists());
    assert!(!d.path().join("figures").exists());
    ok(d.path(), &["status", "--cost", "slow.toml"]);
    // With the flag the check is skipped (sbatch only writes scripts, so it shows that cheaply).
    let o = gbm2d(d.path(), &["--allow-cost", "sbatch", "slow.toml"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// A stage that computes NaN fails with the value's path and the likely field, publishes
/// nothing, and a later run fails the same way instead of reading a poisoned entry.
#[test]
fn a_non_finite_result_is_never_cached() {
    let d = project();
    let s = TINY.replacen("max_axial_strain = 0.02", "max_axial_strain = 1e-12", 1);
    assert_ne!(s, TINY);
    std::fs::write(d.path().join("s.toml"), s).unwrap();
    for _ in 0..2 {
        let o = gbm2d(d.path(), &["--quiet", "run", "s.toml"]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert!(
            err.contains("young_modulus = NaN is not a finite number; nothing was cached")
                && err.contains("loading.max_axial_strain"),
            "{err}"
        );
    }
    let status = ok(d.path(), &["status", "s.toml"]);
    assert!(status.contains("calibrate: miss"), "{status}");
}

#[test]
fn bad_command_lines_exit_2_with_a_message_and_never_panic() {
    let d = project();
    std::fs::write(d.path().join("a-file"), "").unwrap();
    let cases: &[(&[&str], &str)] = &[
        (
            &["--cache-dir", "a-file/below", "run", "tiny.toml"],
            "a-file is a file, not a directory",
        ),
        (
            &["--cache-dir", "/proc/no-such-dir/cache", "run", "tiny.toml"],
            "not writable",
        ),
        (
            &["sbatch", "tiny.toml", "--cpus-per-task", "0"],
            "0 is not in 1..=1024",
        ),
        (&["sbatch", "tiny.toml", "--throttle", "0"], "--throttle"),
        (
            &["sbatch", "tiny.toml", "--partition", "a\n#SBATCH --mem=1T"],
            "--partition",
        ),
        (
            &["sbatch", "tiny.toml", "--out-dir", "a-file"],
            "a-file/figures/tiny is not writable",
        ),
        (&["bench", "--balls", "0"], "--balls"),
        (&["bench", "--balls", "1000000000000"], "--balls"),
        (&["bench", "--steps", "0"], "--steps"),
        (&["bench", "--final-strain", "0"], "--final-strain"),
        (
            &["run-one", "tiny.toml", "--instance", "nosuch/r0"],
            "no instance \"nosuch/r0\"",
        ),
        // An instance whose upstream is missing says so in words, not in Rust Debug text.
        (
            &["run-one", "tiny.toml", "--instance", "calibrate"],
            "upstream",
        ),
    ];
    for (args, expect) in cases {
        let t0 = Instant::now();
        let o = gbm2d(d.path(), args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(expect), "{args:?}: {err}");
        assert!(!err.contains("{ ") && !err.contains("panicked"), "{err}");
        assert!(t0.elapsed() < Duration::from_secs(20), "{args:?} took long");
    }
    assert!(!d.path().join("figures").exists());
    // A reader that closes the pipe early ends the output, not the program with a panic.
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_gbm2d"))
        .current_dir(d.path())
        .args(["status", "--json", "tiny.toml"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// One random edit of a study file: a value, a type, a missing or extra key, unicode, or a cut.
fn mutate(rng: &mut ChaCha8Rng, text: &str) -> String {
    if rng.random_bool(0.15) {
        // Text-level damage: a cut, or a character inserted anywhere.
        let chars: Vec<char> = text.chars().collect();
        let at = rng.random_range(0..chars.len());
        let pool = ['\n', '"', '[', ']', '=', '\u{0}', 'é', '名', '#', ',', '{'];
        let mut out: String = chars[..at].iter().collect();
        if rng.random_bool(0.5) {
            out.push(pool[rng.random_range(0..pool.len())]);
            out.extend(&chars[at..]);
        }
        return out;
    }
    let mut doc: toml::Table = toml::from_str(text).expect("the seed study parses");
    for _ in 0..rng.random_range(1..=3) {
        mutate_table(rng, &mut doc, 0);
    }
    toml::to_string(&doc).expect("a table serializes")
}

fn mutate_table(rng: &mut ChaCha8Rng, t: &mut toml::Table, depth: usize) {
    let keys: Vec<String> = t.keys().cloned().collect();
    if keys.is_empty() || rng.random_bool(0.05) {
        t.insert(
            format!("bogus{}", rng.random_range(0..10)),
            toml::Value::Integer(1),
        );
        return;
    }
    let key = &keys[rng.random_range(0..keys.len())];
    if rng.random_bool(0.05) {
        t.remove(key);
        return;
    }
    let v = t.get_mut(key).unwrap();
    mutate_value(rng, v, depth);
}

fn mutate_value(rng: &mut ChaCha8Rng, v: &mut toml::Value, depth: usize) {
    use toml::Value as V;
    match v {
        V::Table(t) if depth < 4 => return mutate_table(rng, t, depth + 1),
        V::Array(a) if !a.is_empty() && rng.random_bool(0.7) => {
            let n = a.len();
            match rng.random_range(0..4) {
                0 => a.clear(),
                1 => {
                    let e = a[rng.random_range(0..n)].clone();
                    a.push(e);
                }
                _ => {
                    let i = rng.random_range(0..n);
                    mutate_value(rng, &mut a[i], depth + 1);
                }
            }
            return;
        }
        _ => {}
    }
    let numbers = [
        0.0,
        -1.0,
        1e-300,
        1e300,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        1e9,
        0.5,
        1.0,
        90.0,
        180.0,
    ];
    let old = v.clone();
    *v = match rng.random_range(0..8) {
        0 => V::Float(numbers[rng.random_range(0..numbers.len())]),
        1 => match old {
            V::Float(x) => V::Float(x * 10f64.powi(rng.random_range(-12..=12))),
            V::Integer(i) => V::Integer(i.saturating_mul(10i64.pow(rng.random_range(0..12)))),
            _ => V::Integer(0),
        },
        2 => V::Integer([0, -1, 1, i64::MAX, i64::MIN, 1 << 40][rng.random_range(0..6)]),
        3 => V::String(
            [
                "", "x", "P/l", "名前", "a\nb", "flat", "slit", "bonded", "\u{202e}",
            ][rng.random_range(0..9)]
            .to_string(),
        ),
        4 => V::Boolean(rng.random_bool(0.5)),
        5 => V::Array(vec![]),
        6 => V::Table(toml::Table::new()),
        _ => match old {
            V::Float(x) => V::Float(-x),
            V::Integer(i) => V::Integer(i.wrapping_neg()),
            other => other,
        },
    };
}

/// In process: parse, validate, plan and cost. A refusal is a user error of one line; an
/// acceptance has a plan whose modelled work and footprint are finite and non-negative.
fn judge(text: &str) -> Result<(), String> {
    match Study::parse(text, "fuzz.toml") {
        Err(e) => {
            let msg = e.to_string();
            assert!(e.is_user_error(), "not a user error: {msg}\n---\n{text}");
            assert!(!msg.contains('\n'), "more than one line: {msg:?}");
            Err(msg)
        }
        Ok(study) => {
            let plan = gbm2d::pipeline::Plan::new(&study);
            for inst in &plan.instances {
                if let Some(w) = gbm2d::pipeline::cost::modelled_work(&study, inst) {
                    assert!(
                        w.is_finite() && w >= 0.0,
                        "{}: work {w}\n---\n{text}",
                        inst.id
                    );
                }
            }
            let f = gbm2d::pipeline::footprint::Footprint::of(&study);
            assert!(
                f.balls.is_finite() && f.seeds.is_finite(),
                "{f:?}\n---\n{text}"
            );
            Ok(())
        }
    }
}

/// `GBM2D_FUZZ_CASES` cases (3000 by default; CI runs the default, a longer run is documented in
/// the README) from the test study and the quick study; every 100th also through the binary,
/// `status --cost` and, when refused, `run`, which must write nothing.
#[test]
fn fuzzed_study_files_get_exit_2_and_one_line_or_a_finite_plan() {
    let cases: usize = std::env::var("GBM2D_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3000);
    let seeds = [TINY, gbm2d::config::QUICK_STUDY];
    let mut rng = ChaCha8Rng::seed_from_u64(35);
    let d = project();
    let (mut accepted, mut refused) = (0, 0);
    for case in 0..cases {
        let text = mutate(&mut rng, seeds[case % 2]);
        let t0 = Instant::now();
        let verdict = std::panic::catch_unwind(|| judge(&text))
            .unwrap_or_else(|_| panic!("case {case} panicked\n---\n{text}"));
        assert!(
            t0.elapsed() < Duration::from_secs(5),
            "case {case} is slow\n{text}"
        );
        match verdict {
            Ok(()) => accepted += 1,
            Err(_) => refused += 1,
        }
        if case % 100 == 0 {
            std::fs::write(d.path().join("f.toml"), &text).unwrap();
            let before = files(d.path());
            let o = gbm2d(d.path(), &["status", "--cost", "f.toml"]);
            let err = String::from_utf8_lossy(&o.stderr);
            let code = o.status.code();
            assert!(
                code == Some(0) || code == Some(2),
                "case {case}: {code:?} {err}\n{text}"
            );
            if verdict.is_err() {
                assert_eq!(code, Some(2), "case {case}");
                assert_eq!(err.trim().lines().count(), 1, "case {case}: {err}");
                let o = gbm2d(d.path(), &["--quiet", "run", "f.toml"]);
                assert_eq!(o.status.code(), Some(2), "case {case}");
            }
            assert_eq!(files(d.path()), before, "case {case} wrote something");
        }
    }
    // The mutations reach both sides: a fuzzer that only ever hit parse errors would test little.
    assert!(
        accepted > cases / 50 && refused > cases / 2,
        "{accepted} accepted, {refused} refused"
    );
}
