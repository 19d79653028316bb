//! Pipeline and cache behaviour through the CLI (issue 2).

use super::common::{TINY, computed, gbm2d, ok, project, tree};
use std::time::Instant;

#[test]
fn sweep_change_reruns_exactly_the_affected_instances_and_a_noop_rerun_nothing() {
    let d = project();
    let first = ok(d.path(), &["run", "tiny.toml"]);
    assert!(computed(&first).len() > 5, "{first}");
    let t = Instant::now();
    let again = ok(d.path(), &["run", "tiny.toml"]);
    assert!(
        t.elapsed().as_secs_f64() < 2.0,
        "no-op rerun took {:?}",
        t.elapsed()
    );
    assert!(computed(&again).is_empty(), "{again}");
    assert!(again.contains("0 files written"), "{again}");

    std::fs::write(
        d.path().join("tiny.toml"),
        TINY.replace("[0.0, 30.0]", "[0.0, 30.0, 75.0]"),
    )
    .unwrap();
    let status = ok(d.path(), &["status", "tiny.toml"]);
    assert!(
        status.contains("transform/R2.00-th075/r0: miss: never computed"),
        "{status}"
    );
    assert!(status.contains("figures: pending"), "{status}");
    let changed = ok(d.path(), &["run", "tiny.toml"]);
    assert_eq!(
        computed(&changed),
        vec![
            "assemble/ucs-R2.00-th075/r0",
            "classify/R2.00-th075/r0",
            "figures",
            "fit",
            "report",
            "transform/R2.00-th075/r0",
            "ucs/R2.00-th075/r0",
        ],
        "{changed}"
    );
    std::fs::write(
        d.path().join("tiny.toml"),
        TINY.replace(
            "installation_gap_ratio = 0.1",
            "installation_gap_ratio = 0.12",
        ),
    )
    .unwrap();
    let status = ok(d.path(), &["status", "tiny.toml"]);
    assert!(
        status.contains("assemble/ucs-R2.00-th030/r0: miss: installation_gap_ratio 0.1->0.12"),
        "{status}"
    );
}

#[test]
fn a_damaged_cache_entry_is_detected_discarded_and_recomputed() {
    let d = project();
    ok(d.path(), &["--quiet", "run", "tiny.toml"]);
    let before = tree(&d.path().join("figures"));
    let cache = d.path().join("pipeline/.cache/pack");
    let entry = std::fs::read_dir(&cache)
        .unwrap()
        .flat_map(|s| std::fs::read_dir(s.unwrap().path()).unwrap())
        .map(|e| e.unwrap().path())
        .find(|p| p.join("packing.json").exists())
        .expect("a pack entry");
    let file = entry.join("packing.json");
    let bytes = std::fs::read(&file).unwrap();
    std::fs::write(&file, &bytes[..bytes.len() / 2]).unwrap();
    let o = gbm2d(d.path(), &["run", "tiny.toml"]);
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("discarded damaged cache entry") && err.contains("packing.json"),
        "{err}"
    );
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        computed(&out).iter().any(|c| c.starts_with("pack/")),
        "{out}"
    );
    assert_eq!(
        std::fs::read(&file).unwrap(),
        bytes,
        "recomputed entry differs from the original"
    );
    assert_eq!(tree(&d.path().join("figures")), before);
}

#[test]
fn two_concurrent_runs_on_one_cache_both_succeed_with_identical_outputs() {
    let d = project();
    let spawn = |out: &str| {
        std::process::Command::new(env!("CARGO_BIN_EXE_gbm2d"))
            .current_dir(d.path())
            .args(["--quiet", "run", "tiny.toml", "--out-dir", out])
            .stdout(std::process::Stdio::null())
            .spawn()
            .unwrap()
    };
    std::fs::create_dir_all(d.path().join("a")).unwrap();
    std::fs::create_dir_all(d.path().join("b")).unwrap();
    let (mut a, mut b) = (spawn("a"), spawn("b"));
    assert!(a.wait().unwrap().success());
    assert!(b.wait().unwrap().success());
    let (ta, tb) = (tree(&d.path().join("a")), tree(&d.path().join("b")));
    assert!(!ta.is_empty());
    assert_eq!(ta, tb);
}

#[test]
fn concurrent_runs_exporting_into_one_out_dir_all_succeed_with_the_same_files() {
    let d = project();
    ok(
        d.path(),
        &["--quiet", "run", "tiny.toml", "--out-dir", "reference"],
    );
    let reference = tree(&d.path().join("reference"));
    // Everything is cached, so the runs reach the export at the same moment.
    for round in 0..3 {
        let shared = d.path().join("shared");
        let _ = std::fs::remove_dir_all(&shared);
        let runs: Vec<_> = (0..4)
            .map(|_| {
                std::process::Command::new(env!("CARGO_BIN_EXE_gbm2d"))
                    .current_dir(d.path())
                    .args(["--quiet", "run", "tiny.toml", "--out-dir", "shared"])
                    .stdout(std::process::Stdio::null())
                    .stderr(std::process::Stdio::piped())
                    .spawn()
                    .unwrap()
            })
            .collect();
        for r in runs {
            let o = r.wait_with_output().unwrap();
            assert!(
                o.status.success(),
                "round {round}: {}",
                String::from_utf8_lossy(&o.stderr)
            );
        }
        assert_eq!(tree(&shared), reference, "round {round}");
    }
}

#[test]
fn a_run_removes_temporaries_of_dead_writers_and_keeps_those_of_live_ones() {
    let d = project();
    ok(d.path(), &["--quiet", "run", "tiny.toml"]);
    let tmp = d.path().join("pipeline/.cache/tmp");
    std::fs::create_dir_all(&tmp).unwrap();
    // Linux pids stay below 2^22, so this writer cannot be running; the test process is.
    let dead = tmp.join("ucs-0123abcd-999999999-1700000000000000000-0");
    let live = tmp.join(format!(
        "ucs-0123abcd-{}-1700000000000000000-0",
        std::process::id()
    ));
    for dir in [&dead, &live] {
        std::fs::create_dir_all(dir).unwrap();
        std::fs::write(dir.join("summary.json"), "{}").unwrap();
    }
    ok(d.path(), &["--quiet", "run", "tiny.toml"]);
    assert!(
        !dead.exists(),
        "an orphan of a dead writer survived the run"
    );
    assert!(live.exists(), "a live writer's temporary was removed");
    // `gbm2d gc` spares it too.
    std::fs::create_dir_all(&dead).unwrap();
    ok(d.path(), &["gc"]);
    assert!(
        !dead.exists() && live.exists(),
        "gc: dead {dead:?}, live {live:?}"
    );
    // An export killed between writing its temporary and the rename (or stopped by a full disk)
    // leaves `.<file>-<pid>-<nanos>-<n>.tmp` in figures/ or paper/: the next run and gc remove it.
    for folder in ["figures/tiny", "paper/tiny"] {
        let dir = d.path().join(folder);
        let dead = dir.join(".fig09_rose.svg-999999999-1700000000000000000-0.tmp");
        let live = dir.join(format!(
            ".report.md-{}-1700000000000000000-0.tmp",
            std::process::id()
        ));
        for f in [&dead, &live] {
            std::fs::write(f, "partial").unwrap();
        }
        ok(d.path(), &["--quiet", "run", "tiny.toml"]);
        assert!(!dead.exists() && live.exists(), "run, {folder}");
        std::fs::write(&dead, "partial").unwrap();
        ok(d.path(), &["gc"]);
        assert!(!dead.exists() && live.exists(), "gc, {folder}");
        std::fs::remove_file(&live).unwrap();
    }
    // These folders hold the study's outputs only: a file put there is removed, and the run says so.
    std::fs::write(d.path().join("figures/tiny/notes.txt"), "mine").unwrap();
    let out = ok(d.path(), &["--quiet", "run", "tiny.toml"]);
    assert!(
        out.contains("figures/tiny/notes.txt (not an output of this study)"),
        "{out}"
    );
}

#[test]
fn a_run_killed_mid_stage_leaves_nothing_a_later_run_accepts() {
    let clean = project();
    ok(clean.path(), &["--quiet", "run", "tiny.toml"]);
    let reference = tree(&clean.path().join("figures"));
    let report = std::fs::read(clean.path().join("paper/tiny/report.md")).unwrap();
    let d = project();
    // Interrupted by SIGKILL and by Ctrl-C (SIGINT), at different points of the run; the same
    // command then continues from the cache and ends with the same bytes.
    for (delay_ms, signal) in [
        (150u64, "KILL"),
        (600, "INT"),
        (1200, "KILL"),
        (2500, "INT"),
    ] {
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_gbm2d"))
            .current_dir(d.path())
            .args(["--quiet", "run", "tiny.toml"])
            .stdout(std::process::Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(std::time::Duration::from_millis(delay_ms));
        let sent = std::process::Command::new("kill")
            .args([format!("-{signal}"), child.id().to_string()])
            .status()
            .unwrap();
        assert!(sent.success());
        child.wait().unwrap();
    }
    let o = gbm2d(d.path(), &["run", "tiny.toml"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        !String::from_utf8_lossy(&o.stderr).contains("damaged"),
        "a killed run left a damaged entry"
    );
    assert_eq!(tree(&d.path().join("figures")), reference);
    assert_eq!(
        std::fs::read(d.path().join("paper/tiny/report.md")).unwrap(),
        report
    );
}

#[test]
fn keys_do_not_depend_on_the_directory_or_thread_count() {
    let (a, b) = (project(), project());
    ok(a.path(), &["--quiet", "--jobs", "1", "run", "tiny.toml"]);
    ok(b.path(), &["--quiet", "--jobs", "2", "run", "tiny.toml"]);
    let sa = ok(a.path(), &["status", "tiny.toml", "--json"]);
    let sb = ok(b.path(), &["status", "tiny.toml", "--json"]);
    assert_eq!(sa, sb);
    assert!(sa.contains("\"hit\""));
    assert_eq!(
        tree(&a.path().join("figures")),
        tree(&b.path().join("figures"))
    );
    // No absolute path, host name or thread count in any key record.
    for (path, bytes) in tree(&a.path().join("pipeline/.cache")) {
        if path.ends_with("manifest.json") {
            let m: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
            let rec = m["record"].to_string();
            assert!(!rec.contains(a.path().to_str().unwrap()), "{rec}");
            assert!(
                !rec.contains("thread") && !rec.contains("mtime") && !rec.contains("/tmp"),
                "{rec}"
            );
        }
    }
}

#[test]
fn every_class_of_bad_study_file_gets_exit_2_and_names_the_field() {
    let d = project();
    let cases: &[(&str, &str, &str)] = &[
        ("area_fraction = 0.48", "area_fraction = 0.40", "sum to 1"),
        (
            "area_fraction = 0.48",
            "area_fraction = -0.1",
            "minerals[0].area_fraction = -0.1",
        ),
        (
            "seed_diameter_max_mm = 4.0",
            "seed_diameter_max_mm = 2.5",
            "minerals[0].seed_diameter_max_mm",
        ),
        (
            "[0.0, 30.0]",
            "[0.0, 200.0]",
            "sweep.orientations_deg[1] = 200",
        ),
        (
            "aspect_ratios = [2.0]",
            "aspect_ratios = [0.9]",
            "sweep.aspect_ratios[0] = 0.9",
        ),
        (
            "porosity = 0.14",
            "porosity = 0.14\nbogus_key = 1",
            "bogus_key",
        ),
        (
            "radius_ratio = 1.66",
            "radius_ratio = 0.5",
            "particles.radius_ratio = 0.5",
        ),
        (
            "porosity = 0.14",
            "porosity = \"a lot\"",
            "particles.porosity",
        ),
        ("replicas = 1", "replicas = 0", "replicas = 0"),
        // TOML errors name where they are, and a duplicate key names the key.
        (
            "porosity = 0.14",
            "porosity = 0.14\nporosity = 0.15",
            "(`porosity`): duplicate key",
        ),
        ("porosity = 0.14", "porosity = [0.14", ", column "),
        (
            "name = \"plagioclase\"",
            "name = \"alkali feldspar\"",
            "minerals[1].name = alkali feldspar: must be unique",
        ),
        (
            "short = \"Pl\"",
            "short = \"AF\"",
            "minerals[1].short = AF: must be unique",
        ),
        ("short = \"Pl\"", "short = \"\"", "minerals[1].short"),
        (
            "density_kg_m3 = 2650.0",
            "density_kg_m3 = 1e-3",
            "particles.density_kg_m3 = 0.001: must be in [500, 25000]",
        ),
        (
            "ramp_steps = 2000",
            "ramp_steps = 9000000000000000000",
            "loading.ramp_steps = 9000000000000000000: must be <= 10000000",
        ),
        (
            "seed_diameter_max_mm = 4.0",
            "seed_diameter_max_mm = 4.0e6",
            "minerals[0].seed_diameter_max_mm = 4000000: larger than the specimen",
        ),
        (
            "[0.0, 30.0]",
            "[30.0, 30.0]",
            "sweep.orientations_deg[1] = 30: duplicate value",
        ),
        (
            "[5.0, 10.0, 20.0]",
            "[5.0, 10.0, 5.0]",
            "biaxial.confining_stresses_mpa[2] = 5: duplicate value",
        ),
        (
            "[5.0, 10.0, 20.0]",
            "[5.0]",
            "needs at least two confining stresses",
        ),
        ("[0.0, 30.0]", "[]", "sweep.orientations_deg = []"),
        ("[0.0, 30.0]", "[0.0, \"30\"]", "sweep.orientations_deg"),
        ("seed = 20240001", "seed = -1", "seed"),
        ("name = \"tiny\"", "name = \"a/b\"", "name = \"a/b\""),
        ("replicas = 1", "replicas = 5000", "replicas = 5000"),
        (
            "local_damping = 0.7",
            "local_damping = 1.0",
            "loading.local_damping = 1: must be in [0, 1)",
        ),
        (
            "stop_fraction = 0.7",
            "stop_fraction = 1.5",
            "loading.stop_fraction = 1.5",
        ),
        (
            "platen_velocity_m_s = 0.1",
            "platen_velocity_m_s = 5.0",
            "loading.platen_velocity_m_s = 5: must be <= 1 m/s",
        ),
        (
            "fj_elements = 4 ",
            "fj_elements = 9 ",
            "minerals[0].fj_elements = 9",
        ),
        (
            "fj_friction_angle_deg = 10.0  #",
            "fj_friction_angle_deg = 95.0  #",
            "minerals[0].fj_friction_angle_deg = 95",
        ),
        ("[analysis]", "[analysis]\nbogus = 1", "bogus"),
        ("[biaxial]", "[bogus_section]\n[biaxial]", "bogus_section"),
        ("ucs_mpa = 200.0\n", "", "missing field `ucs_mpa`"),
        (
            "radius_min_mm = 0.8",
            "radius_min_mm = 5.0",
            "particles.radius_min_mm = 5: too coarse",
        ),
        (
            "rose_bin_width_deg = 10.0",
            "rose_bin_width_deg = 7.0",
            "analysis.rose_bin_width_deg = 7: must divide 180",
        ),
        (
            "required = []",
            "required = [\"T99\"]",
            "verification.required[0] = T99",
        ),
        (
            "max_iterations = 6",
            "max_iterations = 0",
            "calibration.max_iterations = 0",
        ),
        (
            "young_modulus_tolerance_gpa = 5.8",
            "young_modulus_tolerance_gpa = -5.8",
            "calibration.young_modulus_tolerance_gpa = -5.8",
        ),
    ];
    assert!(cases.len() >= 30, "{} classes", cases.len());
    for (from, to, expect) in cases {
        assert!(TINY.contains(from), "{from}");
        std::fs::write(d.path().join("bad.toml"), TINY.replacen(from, to, 1)).unwrap();
        for cmd in ["run", "status"] {
            let o = gbm2d(d.path(), &[cmd, "bad.toml"]);
            let err = String::from_utf8_lossy(&o.stderr);
            assert_eq!(o.status.code(), Some(2), "{cmd} {to}: {err}");
            assert!(err.contains(expect), "{to}: {err}");
            assert_eq!(err.trim().lines().count(), 1, "{err}");
        }
    }
    assert!(
        !d.path().join("pipeline/.cache").exists(),
        "bad input wrote to the cache"
    );
    assert!(
        !d.path().join("figures").exists(),
        "bad input wrote outputs"
    );
    let o = gbm2d(d.path(), &["run", "tiny.toml", "--force", "nosuchstage"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("unknown stage \"nosuchstage\""));
    let o = gbm2d(d.path(), &["run", "missing.toml"]);
    assert_eq!(o.status.code(), Some(2));
    // Valid but larger than this machine can hold (~2e8 balls): refused before anything runs,
    // naming the field and the estimate.
    std::fs::write(
        d.path().join("huge.toml"),
        TINY.replacen("radius_min_mm = 0.8", "radius_min_mm = 0.002", 1),
    )
    .unwrap();
    let o = gbm2d(d.path(), &["run", "huge.toml"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("particles.radius_min_mm") && err.contains("balls in the largest specimen"),
        "{err}"
    );
    assert!(!d.path().join("pipeline/.cache").exists());
    // An out-dir that cannot take files is found before anything is computed.
    std::fs::write(d.path().join("not-a-dir"), "").unwrap();
    let o = gbm2d(d.path(), &["run", "tiny.toml", "--out-dir", "not-a-dir"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("not-a-dir/figures/tiny is not writable"),
        "{err}"
    );
    assert!(!d.path().join("pipeline/.cache").exists());
    // Bad command lines: a worker count of 0 or one the machine cannot hold, a cache "directory"
    // that is a file.
    for jobs in ["0", "100000"] {
        let o = gbm2d(d.path(), &["--jobs", jobs, "status", "tiny.toml"]);
        assert_eq!(o.status.code(), Some(2), "--jobs {jobs}");
        assert!(String::from_utf8_lossy(&o.stderr).contains(&format!("--jobs {jobs}: give 1 to")));
    }
    std::fs::write(d.path().join("a-file"), "").unwrap();
    let o = gbm2d(d.path(), &["--cache-dir", "a-file", "status", "tiny.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("a-file: exists and is not a directory"));
}

#[test]
fn status_after_a_run_is_all_hits_and_force_recomputes_one_stage() {
    let d = project();
    ok(d.path(), &["--quiet", "run", "tiny.toml"]);
    let s = ok(d.path(), &["status", "tiny.toml"]);
    assert!(
        s.contains("calibrate: hit") && s.contains("rate_check: hit"),
        "{s}"
    );
    assert!(
        s.contains("classify/R2.00-th030/r0: hit") && s.contains("fit: hit"),
        "{s}"
    );
    assert!(s.lines().all(|l| l.ends_with(": hit")), "{s}");
    // Every figure the study makes is shown in the report, every link in it resolves, and the
    // raw test data and the timing summary sit beside figures and report.
    let report = std::fs::read_to_string(d.path().join("paper/tiny/report.md")).unwrap();
    let paper = d.path().join("paper/tiny");
    let mut svgs = 0;
    for e in std::fs::read_dir(d.path().join("figures/tiny")).unwrap() {
        let name = e.unwrap().file_name().into_string().unwrap();
        if name.ends_with(".svg") {
            svgs += 1;
            assert!(
                report.contains(&format!("](../../figures/tiny/{name})")),
                "{name} is not shown in the report"
            );
        }
    }
    assert!(svgs >= 20, "{svgs} figures");
    let links: Vec<&str> = report
        .split("](")
        .skip(1)
        .map(|r| r.split(')').next().unwrap())
        .collect();
    assert!(links.len() > svgs, "{links:?}");
    for l in links {
        assert!(paper.join(l).is_file(), "broken link {l:?} in report.md");
    }
    for f in [
        "figures/tiny/history_ucs_R2.00-th030.csv",
        "figures/tiny/ucs_R2.00-th030_peak.vtp",
        "figures/tiny/ucs_R2.00-th030_stop.vtp",
        "figures/tiny/history_calibration_brazilian.csv",
        "figures/tiny/history_biaxial_s20.0MPa.csv",
        "figures/tiny/history_biaxial_s20.0MPa.parquet",
        "figures/tiny/vtk_codes.json",
        "paper/tiny/timings.md",
    ] {
        assert!(d.path().join(f).is_file(), "{f}");
    }
    crate::formats::check_exports(d.path(), "R2.00-th030");
    crate::formats::check_svgs_inside_canvas(&d.path().join("figures/tiny"));
    // And the committed figures of the quick study (CI checks they are current) and of the
    // design and variant studies (consistent with their reports, checked in formats).
    for study in ["quick", "design", "design35", "variant25"] {
        crate::formats::check_svgs_inside_canvas(
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("figures")
                .join(study),
        );
    }
    let forced = ok(d.path(), &["run", "tiny.toml", "--force", "pack"]);
    // Replica 0's two packings and the UCS packing of each further rate-check replica.
    let mut packs = vec!["pack/brazilian/r0".to_string()];
    packs.extend((0..gbm2d::protocol::rate::MAX_PAIRS).map(|r| format!("pack/ucs/r{r}")));
    assert_eq!(computed(&forced), packs, "{forced}");
}

#[test]
fn removing_an_orientation_reruns_only_fit_figures_and_report() {
    let d = project();
    std::fs::write(
        d.path().join("tiny.toml"),
        TINY.replace("[0.0, 30.0]", "[0.0, 15.0, 30.0]"),
    )
    .unwrap();
    ok(d.path(), &["--quiet", "run", "tiny.toml"]);
    std::fs::write(d.path().join("tiny.toml"), TINY).unwrap();
    let out = ok(d.path(), &["run", "tiny.toml"]);
    assert_eq!(computed(&out), vec!["figures", "fit", "report"], "{out}");
}

#[test]
fn verify_exits_1_on_a_required_trend_and_report_check_detects_a_stale_report() {
    let d = project();
    ok(d.path(), &["--quiet", "run", "tiny.toml"]);
    let html = std::fs::read_to_string(d.path().join("paper/tiny/report.html")).unwrap();
    assert!(
        html.contains("<figure><svg") && html.contains("T14"),
        "report.html lacks figures or the verification table"
    );
    let table = ok(d.path(), &["verify", "tiny.toml"]);
    assert!(table.contains("T1 ") && table.contains("T14"), "{table}");
    // T7 needs biaxial tests, so it is never reproduced yet: requiring it must fail.
    std::fs::write(
        d.path().join("strict.toml"),
        TINY.replace("required = []", "required = [\"T7\"]"),
    )
    .unwrap();
    let o = gbm2d(d.path(), &["verify", "strict.toml"]);
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(String::from_utf8_lossy(&o.stderr).contains("required trends not reproduced: T7"));
    ok(d.path(), &["report", "tiny.toml", "--check"]);
    let md = d.path().join("paper/tiny/report.md");
    let text = std::fs::read_to_string(&md).unwrap();
    std::fs::write(&md, text.replacen("reproduced", "REPRODUCED", 1)).unwrap();
    let o = gbm2d(d.path(), &["report", "tiny.toml", "--check"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("stale report"));
}

#[test]
fn sbatch_writes_one_array_per_level_of_cache_misses_and_none_once_cached() {
    let d = project();
    let out = ok(
        d.path(),
        &[
            "sbatch",
            "tiny.toml",
            "--cpus-per-task",
            "2",
            "--throttle",
            "3",
        ],
    );
    assert!(out.contains("array job(s)"), "{out}");
    let dir = d.path().join("pipeline/slurm/tiny");
    let wave0 = std::fs::read_to_string(dir.join("wave0.sbatch")).unwrap();
    // Replica 0's tessellation and two packings, and for each further replica the rate check's
    // pairs need (the tiny study has one of its own) a tessellation and a UCS packing.
    let extra = gbm2d::protocol::rate::MAX_PAIRS - 1;
    assert!(
        wave0.contains(&format!("#SBATCH --array=0-{}%3", 2 + 2 * extra)),
        "{wave0}"
    );
    assert!(
        wave0.contains("#SBATCH --cpus-per-task=2")
            && wave0.contains("RAYON_NUM_THREADS=\"${SLURM_CPUS_PER_TASK:-1}\"")
    );
    assert!(wave0.contains("run-one") && wave0.contains("--instance \"$id\""));
    let list = std::fs::read_to_string(dir.join("wave0.txt")).unwrap();
    let mut expected = String::from("tessellate/r0\npack/ucs/r0\npack/brazilian/r0\n");
    for r in 1..=extra {
        expected.push_str(&format!("tessellate/r{r}\npack/ucs/r{r}\n"));
    }
    assert_eq!(list, expected);
    assert!(
        std::fs::read_to_string(dir.join("gather.sbatch"))
            .unwrap()
            .contains(" run '")
    );
    // An array task's command computes its instance once; a second call finds it cached.
    let study = dir.join("study.toml");
    let first = ok(
        d.path(),
        &[
            "run-one",
            study.to_str().unwrap(),
            "--instance",
            "tessellate/r0",
        ],
    );
    assert!(first.contains("computed"), "{first}");
    let again = ok(
        d.path(),
        &[
            "run-one",
            study.to_str().unwrap(),
            "--instance",
            "tessellate/r0",
        ],
    );
    assert!(again.contains("hit"), "{again}");
    let o = gbm2d(
        d.path(),
        &[
            "run-one",
            study.to_str().unwrap(),
            "--instance",
            "transform/R2.00-th000/r0",
        ],
    );
    assert!(
        o.status.success(),
        "upstream tessellate is cached: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let o = gbm2d(
        d.path(),
        &[
            "run-one",
            study.to_str().unwrap(),
            "--instance",
            "assemble/ucs-R2.00-th000/r0",
        ],
    );
    assert_eq!(o.status.code(), Some(2), "pack is not cached yet");
    ok(d.path(), &["--quiet", "run", "tiny.toml"]);
    let out = ok(d.path(), &["sbatch", "tiny.toml"]);
    assert!(out.contains("in 0 array job(s)"), "{out}");
}

#[test]
fn bench_study_loads_the_calibration_specimen_the_pipeline_assembles() {
    let d = project();
    let line = ok(
        d.path(),
        &[
            "--quiet",
            "bench",
            "--study",
            "tiny.toml",
            "--steps",
            "300",
            "--warmup",
            "100",
        ],
    );
    // The bench computed the calibration case's assembly through the cache; a run reuses it.
    let s = ok(d.path(), &["status", "tiny.toml"]);
    assert!(s.contains("assemble/ucs-R1.00-th000/r0: hit"), "{s}");
    let entries = tree(&d.path().join("pipeline/.cache/assemble"));
    let (_, bytes) = entries
        .iter()
        .find(|(p, _)| p.ends_with(gbm2d::pipeline::artifact::SPECIMEN.file))
        .expect("an assembled specimen in the cache");
    let spec: serde_json::Value = serde_json::from_slice(bytes).unwrap();
    let balls = spec["centres"].as_array().unwrap().len();
    assert!(
        line.starts_with(&format!("{balls} balls, ")),
        "bench line {line:?} vs {balls} balls in the specimen"
    );
    assert!(
        line.contains("M contact-steps/s") && line.contains("forces"),
        "{line}"
    );
}

/// `bench --balls N` builds its specimen as the calibration case of the study `quick-bench-N`
/// through the ordinary stages (packing is most of a 40k-ball bench's wall time): a second run
/// reads it back and loads it to the same bits, a damaged entry is discarded with a warning and
/// rebuilt to the same bits, and `gc --keep` removes it, as no kept study uses it.
#[test]
fn bench_reuses_its_cached_specimen_bit_for_bit() {
    let d = project();
    let args = [
        "--quiet", "bench", "--balls", "300", "--steps", "300", "--warmup", "100", "--json",
    ];
    let numbers = |out: &str| -> Vec<serde_json::Value> {
        let v: serde_json::Value = serde_json::from_str(out).expect("bench JSON");
        [
            "balls",
            "contacts",
            "breaks",
            "timestep_s",
            "peak_stress_mpa",
            "final_stress_mpa",
        ]
        .iter()
        .map(|k| v[*k].clone())
        .collect()
    };
    let first = numbers(&ok(d.path(), &args));
    let store = d.path().join("pipeline/.cache/assemble");
    let specimens: Vec<_> = tree(&store)
        .into_iter()
        .filter(|(p, _)| p.ends_with(gbm2d::pipeline::artifact::SPECIMEN.file))
        .collect();
    assert_eq!(specimens.len(), 1, "one cached specimen");
    let balls = serde_json::from_slice::<serde_json::Value>(&specimens[0].1).unwrap()["centres"]
        .as_array()
        .unwrap()
        .len();
    assert_eq!(first[0], balls, "the bench loads the cached specimen");
    let file = &store.join(&specimens[0].0);
    assert_eq!(
        numbers(&ok(d.path(), &args)),
        first,
        "a hit loads other bits"
    );
    // The run after this damage reads the entry (and finds the damage).
    std::fs::write(file, b"{}").unwrap();
    let o = gbm2d(d.path(), &args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("discarded damaged cache entry"), "{err}");
    assert_eq!(numbers(&String::from_utf8_lossy(&o.stdout)), first);
    assert_eq!(
        std::fs::read(file).unwrap(),
        specimens[0].1,
        "rebuilt to other bytes"
    );
    ok(d.path(), &["gc", "--keep", "tiny.toml"]);
    assert!(!file.exists(), "gc --keep left a bench specimen");
}

/// `bench --ucs` runs the study's own UCS protocol to its stop: at the study's platen velocity, past
/// the ramp, the same test on 1 and 2 threads (same steps, same peak to the bit), and it needs a
/// study to say what the loading is.
#[test]
fn bench_ucs_times_the_studys_own_test_to_its_stop_whatever_the_thread_count() {
    let d = project();
    let o = gbm2d(d.path(), &["--quiet", "bench", "--ucs"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("--ucs needs --study"), "{err}");
    let run = |jobs: &str| -> serde_json::Value {
        let out = ok(
            d.path(),
            &[
                "--quiet",
                "--jobs",
                jobs,
                "bench",
                "--study",
                "tiny.toml",
                "--ucs",
                "--json",
            ],
        );
        serde_json::from_str(&out).unwrap()
    };
    let (one, two) = (run("1"), run("2"));
    for key in ["steps", "peak_stress_mpa", "peak_strain", "breaks", "stop"] {
        assert_eq!(one[key], two[key], "{key}: {one} vs {two}");
    }
    assert_eq!(one["platen_velocity_m_s"].as_f64(), Some(0.1), "{one}");
    assert!(
        one["steps"].as_u64().unwrap() > 2000,
        "past the ramp: {one}"
    );
    assert!(one["peak_stress_mpa"].as_f64().unwrap() > 0.0, "{one}");
    // A first phase at four times the speed up to half the peak: fewer steps, ended before the
    // peak at a stress of at least the one asked for; bad values and a missing --ucs: exit 2.
    let half = 0.5 * one["peak_stress_mpa"].as_f64().unwrap();
    let arg = half.to_string();
    let base = [
        "--quiet",
        "bench",
        "--study",
        "tiny.toml",
        "--ucs",
        "--json",
    ];
    let fast = ok(
        d.path(),
        &[
            &base[..],
            &["--approach-velocity", "0.4", "--approach-until-mpa", &arg],
        ]
        .concat(),
    );
    let fast: serde_json::Value = serde_json::from_str(&fast).unwrap();
    let a = &fast["approach"];
    assert!(fast["steps"].as_u64() < one["steps"].as_u64(), "{fast}");
    assert!(
        a["end_step"].as_u64().unwrap() < fast["steps"].as_u64().unwrap(),
        "{fast}"
    );
    assert!(
        a["end_strain"].as_f64() < fast["peak_strain"].as_f64(),
        "{fast}"
    );
    assert!(
        (a["until_mpa"].as_f64().unwrap() - half).abs() < 1e-9 * half,
        "{fast}"
    );
    for bad in [
        &["--approach-velocity", "0", "--approach-until-mpa", "1"][..],
        &["--approach-velocity", "0.4", "--approach-until-mpa", "0"][..],
    ] {
        let o = gbm2d(d.path(), &[&base[..], bad].concat());
        assert_eq!(o.status.code(), Some(2), "{bad:?}");
        assert!(
            String::from_utf8_lossy(&o.stderr).contains("--approach-"),
            "{bad:?}"
        );
    }
    let o = gbm2d(
        d.path(),
        &[
            "--quiet",
            "bench",
            "--approach-velocity",
            "0.4",
            "--approach-until-mpa",
            "1",
        ],
    );
    assert_eq!(o.status.code(), Some(2));
}

/// `status --cost` has nothing to scale from before any run on this host; after one, a study of
/// the same size with another seed (every instance misses, the same work) is predicted to cost
/// what the run measured, and `sbatch` sets every array's `--time` from those predictions.
#[test]
fn status_cost_predicts_a_study_from_the_rates_a_run_recorded_and_sbatch_sets_time_limits() {
    let d = project();
    let before = ok(d.path(), &["status", "tiny.toml", "--cost"]);
    assert!(before.contains("no recorded rate on this host"), "{before}");
    ok(d.path(), &["run", "tiny.toml"]);
    let rates_dir = d.path().join("pipeline/.cache/rates");
    let file = std::fs::read_dir(&rates_dir)
        .unwrap()
        .next()
        .unwrap()
        .unwrap()
        .path();
    let rates: serde_json::Value = serde_json::from_slice(&std::fs::read(&file).unwrap()).unwrap();
    let cpu = rates["cpu_seconds"].as_f64().unwrap();
    assert!(
        rates["stages"]["ucs"]["measured"].as_u64().unwrap() > 0,
        "{rates}"
    );
    assert!(
        rates["stages"]["calibrate"]["measured"].as_u64().unwrap() > 0,
        "{rates}"
    );

    std::fs::write(
        d.path().join("tiny.toml"),
        TINY.replace("seed = 20240001", "seed = 20240002"),
    )
    .unwrap();
    let json = ok(d.path(), &["status", "tiny.toml", "--cost", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let estimates = v.as_array().unwrap();
    assert!(estimates.len() > 10, "{json}");
    let mut core = 0.0;
    for e in estimates {
        assert!(!e["borrowed"].as_bool().unwrap(), "{e}");
        core += e["core_seconds"]
            .as_f64()
            .unwrap_or_else(|| panic!("no prediction: {e}"));
    }
    // The same work: the prediction is the recorded CPU time up to the stages without engine work
    // (predicted from their wall times) and the parallel runs' sharing of cores.
    assert!(
        core > 0.5 * cpu && core < 1.5 * cpu,
        "predicted {core} s, run used {cpu} s"
    );
    let text = ok(d.path(), &["status", "tiny.toml", "--cost"]);
    assert!(text.contains("total:") && text.contains("core-h"), "{text}");

    let out = ok(d.path(), &["sbatch", "tiny.toml"]);
    assert!(out.contains("--time per array"), "{out}");
    let dir = d.path().join("pipeline/slurm/tiny");
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "sbatch") && p.to_string_lossy().contains("wave") {
            let s = std::fs::read_to_string(&p).unwrap();
            assert!(s.contains("#SBATCH --time=0-00:"), "{}: {s}", p.display());
        }
    }
}
