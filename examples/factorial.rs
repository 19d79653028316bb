//! The granite-ratio factorial (issue 31): model variants of the isotropic specimen (R = 1),
//! each brought back to the calibrated model's E and σ_t by the variant calibration
//! ([`gbm2d::calibration::variant`]) so that they are compared at equal E and σ_t, then reported
//! with UCS, σ_t, UCS/σ_t, E, ν, the shear-crack share at the UCS stop, the coordination numbers
//! and the cost.
//!
//! A cell is `gap=G,far=F,boundary=B[,new=N]`: installation gap ratio G; far pairs F = `bonded`
//! (every installed pair bonded, today's model) or `slit` / `gapped` (pairs with a positive
//! surface gap at installation installed unbonded: Potyondy's bonding gap 0); boundaries
//! B = `smooth` (the paper), `smooth1` (smooth joints with k_s = k_n) or `flat`; new contacts
//! N = `linear` (default) or `flat` (unbonded flat joints).
//!
//! ```text
//! cargo run --release --example factorial -- run CACHE_DIR STUDY OUT.csv REPLICAS|FIRST..END BUDGET CELL ...
//! cargo run --release --example factorial -- summarize OUT_DIR TITLE IN.csv ...
//! cargo run --release --example factorial -- pairs CACHE_DIR STUDY FACTORIAL.csv OUT.csv CELL
//! cargo run --release --example factorial -- sweep CACHE_DIR STUDY FACTORIAL.csv OUT.csv CELL REPLICAS R THETA_DEG ...
//! cargo run --release --example factorial -- biaxial CACHE_DIR STUDY FACTORIAL.csv OUT.csv CELL REPLICAS SIGMA3_MPA ...
//! cargo run --release --example factorial -- sweep-summary OUT_DIR TITLE SWEEP.csv [BIAXIAL.csv]
//! cargo run --release --example factorial -- side-by-side OUT_DIR TITLE R (LABEL SWEEP.csv RUN.csv|- CELL BIAXIAL.csv|-)...
//! ```
//!
//! `run` needs nothing in the cache beforehand: it computes the study's calibrate entry (the
//! starting multipliers and the starting Jacobian; the targets are the study's Table 2) — or that
//! of the study file named by `GBM2D_FACTORIAL_START`, e.g. a coarser study's — and each cell's
//! specimens into CACHE_DIR, and appends one CSV line per (cell, replica) to OUT.csv, skipping the pairs the
//! file already holds (so several processes, one per core, can share the cells and an
//! interrupted run resumes). `summarize` reads such files and writes `factorial.csv`,
//! `factorial.md` (means ± sample sd over replicas) and `factorial.svg` into OUT_DIR.
//!
//! `pairs` is the paired rate rule (physics.md, Decisions) on a cell's recalibrated replicas: each
//! replica's specimen, with the multipliers its `run` line in FACTORIAL.csv reached, loaded at the
//! study's platen velocity v and at v/2; one CSV line per replica to OUT.csv (peak, E, ν and the
//! cracks at the stop at both velocities), resumable like `run`. `sweep` loads the same
//! recalibrated replicas as UCS specimens at aspect ratio R and each θ (the orientation sweep of a
//! variant: peak, E, ν and the crack mix at the stop), `biaxial` their isotropic specimens at each
//! σ3 (the variant's own φ), and `sweep-summary` turns those files into `sweep.md` and
//! `sweep.svg`. `side-by-side` sets models beside the paper: each a sweep file (of `sweep`, or a
//! study's `table_sweep.csv`), optionally the cell's `run` rows (R = 1) and a `biaxial` file;
//! it writes `side_by_side.md` and `side_by_side.svg`.

#[path = "common/assembled.rs"]
mod assembled;

use anyhow::Context as _;
use assembled::{specimen, specimen_at};
use gbm2d::calibration::variant::{VariantOutcome, calibrate_modulus_and_tensile, start_jacobian};
use gbm2d::calibration::{Calibrated, Measured};
use gbm2d::config::{BoundaryKinematics, FarPairs, Microstructure, NewContactModel, Study};
use gbm2d::contact::LawKind;
use gbm2d::contact::assignment::{MaterialTable, Materials, Multipliers};
use gbm2d::contact::{ContactLaw, Mode};
use gbm2d::pipeline::{Options, Runner};
use gbm2d::protocol::{Rig, biaxial, brazilian, direct_tension, uniaxial};
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// One cell of the factorial.
#[derive(Clone, Copy, Debug)]
struct Cell {
    gap: f64,
    far: FarPairs,
    boundary: BoundaryKinematics,
    boundary_kratio: Option<f64>,
    new: NewContactModel,
}

impl Cell {
    fn parse(s: &str) -> anyhow::Result<Cell> {
        let mut c = Cell {
            gap: 0.1,
            far: FarPairs::Bonded,
            boundary: BoundaryKinematics::Smooth,
            boundary_kratio: None,
            new: NewContactModel::Linear,
        };
        for part in s.split(',') {
            let (k, v) = part
                .split_once('=')
                .with_context(|| format!("cell {s:?}: {part:?} is not key=value"))?;
            match (k, v) {
                ("gap", v) => c.gap = v.parse().with_context(|| format!("cell {s:?}: gap"))?,
                ("far", "bonded") => c.far = FarPairs::Bonded,
                ("far", "slit") => c.far = FarPairs::Slit,
                ("far", "gapped") => c.far = FarPairs::Gapped,
                ("boundary", "smooth") => {}
                ("boundary", "smooth1") => c.boundary_kratio = Some(1.0),
                ("boundary", "flat") => c.boundary = BoundaryKinematics::Flat,
                ("new", "linear") => {}
                ("new", "flat") => c.new = NewContactModel::FlatJoint,
                _ => anyhow::bail!("cell {s:?}: unknown {part:?}"),
            }
        }
        Ok(c)
    }

    /// The cell's name in the tables (also its key in the CSV files).
    fn name(&self) -> String {
        let far = match self.far {
            FarPairs::Bonded => "bonded",
            FarPairs::Slit => "slit",
            FarPairs::Gapped => "gapped",
        };
        let boundary = match (self.boundary, self.boundary_kratio) {
            (BoundaryKinematics::Flat, _) => "flat",
            (_, Some(_)) => "smooth1",
            _ => "smooth",
        };
        let new = match self.new {
            NewContactModel::Linear => "",
            NewContactModel::FlatJoint => " new=flat",
        };
        format!("gap={} far={far} boundary={boundary}{new}", self.gap)
    }

    fn study(&self, base: &Study, replicas: u32) -> Study {
        let mut s = base.clone();
        s.replicas = replicas;
        s.particles.installation_gap_ratio = self.gap;
        s.particles.microstructure = Microstructure {
            bonding_gap_ratio: 0.0,
            far_pairs: self.far,
        };
        s.grain_boundary.kinematics = self.boundary;
        s.grain_boundary.kratio = self.boundary_kratio;
        s.default_contact.model = self.new;
        s
    }
}

const HEADER: &str = "cell,replica,ucs_mpa,tensile_mpa,ucs_over_tensile,young_gpa,poisson,shear_share,intra_share,coordination_installed,coordination_bonded,modulus_multiplier,tensile_multiplier,evaluations,converged,steps,wall_s,direct_tension_mpa,ucs_over_direct_tension";

/// One evaluation's extra results: the UCS test's crack mix and both tests' steps.
struct Extra {
    shear_share: f64,
    intra_share: f64,
    steps: u64,
}

fn run_cell(
    cell: &Cell,
    replica: u32,
    base: &Study,
    opts: &Options,
    calibrated: &Calibrated,
    budget: u32,
) -> anyhow::Result<String> {
    let s = cell.study(base, replica + 1);
    let ucs_spec = specimen(&s, opts, "ucs", replica)?;
    let braz_spec = specimen(&s, opts, "brazilian", replica)?;
    let materials = Materials::of(&s);
    let bar = indicatif::ProgressBar::hidden();
    let t = std::time::Instant::now();
    let (outcome, extras): (VariantOutcome, Vec<Extra>) = calibrate_modulus_and_tensile(
        &s.calibration,
        calibrated.multipliers,
        start_jacobian(&calibrated.sensitivities),
        budget,
        |m| {
            let table = MaterialTable::new(&materials, m);
            let (run, u, _) = uniaxial::run(&ucs_spec, &Rig::of(&s, &table, &bar), 0)?;
            let (_, b) = brazilian::run(&braz_spec, &Rig::of(&s, &table, &bar))?;
            let cracks = &run.cracks[..u.cracks_at_stop.min(run.cracks.len())];
            let share = |f: &dyn Fn(&gbm2d::record::BreakEvent) -> bool| {
                cracks.iter().filter(|c| f(c)).count() as f64 / cracks.len().max(1) as f64
            };
            eprintln!(
                "{} r{replica}: modulus ×{:.3} tensile ×{:.3}: E {:.1} GPa, σt {:.2} MPa, UCS {:.1} MPa",
                cell.name(),
                m.modulus,
                m.tensile,
                u.young_modulus * 1e-9,
                b.tensile_strength * 1e-6,
                u.peak_stress * 1e-6
            );
            Ok((
                Measured {
                    young_modulus: u.young_modulus,
                    poisson_ratio: u.poisson_ratio,
                    ucs: u.peak_stress,
                    tensile_strength: b.tensile_strength,
                },
                Extra {
                    shear_share: share(&|c| c.mode == Mode::Shear),
                    intra_share: share(&|c| {
                        ucs_spec.grain[c.ball1 as usize] == ucs_spec.grain[c.ball2 as usize]
                    }),
                    steps: u.steps + b.steps,
                },
            ))
        },
    )?;
    let chosen = outcome.trace[outcome.chosen];
    let m = chosen.measured;
    let x = &extras[outcome.chosen];
    let table = MaterialTable::new(&materials, &chosen.multipliers);
    let (_, dt, _) = direct_tension::run(&ucs_spec, &Rig::of(&s, &table, &bar))?;
    let bonded = ucs_spec
        .contacts(&table)
        .iter()
        .filter(|c| c.law.bonded_elements() > 0)
        .count();
    Ok(format!(
        "{},{replica},{:.2},{:.3},{:.2},{:.2},{:.3},{:.4},{:.4},{:.3},{:.3},{:.4},{:.4},{},{},{},{:.0},{:.3},{:.2}\n",
        cell.name(),
        m.ucs * 1e-6,
        m.tensile_strength * 1e-6,
        m.ucs / m.tensile_strength,
        m.young_modulus * 1e-9,
        m.poisson_ratio,
        x.shear_share,
        x.intra_share,
        ucs_spec.stats.mean_coordination,
        2.0 * bonded as f64 / ucs_spec.stats.balls.max(1) as f64,
        chosen.multipliers.modulus,
        chosen.multipliers.tensile,
        outcome.trace.len(),
        outcome.converged,
        extras.iter().map(|e| e.steps).sum::<u64>() + dt.steps,
        t.elapsed().as_secs_f64(),
        dt.tensile_strength * 1e-6,
        m.ucs / dt.tensile_strength
    ))
}

/// Quiet options over `cache_dir` and the starting calibration: `base`'s, or another study's (a
/// coarser one whose calibrate entry is at hand) named by GBM2D_FACTORIAL_START.
fn setup(cache_dir: &Path, base: &Study) -> anyhow::Result<(Options, Calibrated)> {
    let opts = Options {
        cache_dir: cache_dir.to_path_buf(),
        out_root: cache_dir.join("factorial-out"),
        force: vec![],
        quiet: true,
        cost_limit_core_hours: None,
    };
    let start = match std::env::var("GBM2D_FACTORIAL_START") {
        Ok(path) => Study::load(Path::new(&path))?,
        Err(_) => base.clone(),
    };
    let cal_dir = Runner::new(&start, &opts).run_with_upstream("calibrate")?;
    let calibrated = serde_json::from_slice(&std::fs::read(
        cal_dir.join(gbm2d::pipeline::artifact::CALIBRATED.file),
    )?)?;
    Ok((opts, calibrated))
}

/// Whether `out` already holds the line of (cell, replica): runs resume and share cells.
fn done(out: &Path, cell: &Cell, replica: u32) -> bool {
    holds(out, &format!("{},{replica},", cell.name()))
}

/// Whether `out` already holds a line starting with `prefix`.
fn holds(out: &Path, prefix: &str) -> bool {
    std::fs::read_to_string(out)
        .unwrap_or_default()
        .lines()
        .any(|l| l.starts_with(prefix))
}

/// Print `line` and append it to `out`, writing `header` first into a new file.
fn append(out: &Path, header: &str, line: &str) -> anyhow::Result<()> {
    print!("{line}");
    let mut f = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(out)?;
    if f.metadata()?.len() == 0 {
        writeln!(f, "{header}")?;
    }
    f.write_all(line.as_bytes())?;
    Ok(())
}

fn run(args: &[String]) -> anyhow::Result<()> {
    let usage = "usage: factorial run CACHE_DIR STUDY OUT.csv REPLICAS|FIRST..END BUDGET CELL ...";
    anyhow::ensure!(args.len() >= 6, "{usage}");
    let cache_dir = PathBuf::from(&args[0]);
    let base = Study::load(Path::new(&args[1]))?;
    let out = PathBuf::from(&args[2]);
    // REPLICAS: N (replicas 0 … N − 1) or FIRST..END (FIRST … END − 1, to split replicas over
    // processes).
    let replicas: std::ops::Range<u32> = match args[3].split_once("..") {
        Some((a, b)) => a.parse().context(usage)?..b.parse().context(usage)?,
        None => 0..args[3].parse().context(usage)?,
    };
    let budget: u32 = args[4].parse().context(usage)?;
    let cells: Vec<Cell> = args[5..]
        .iter()
        .map(|a| Cell::parse(a))
        .collect::<anyhow::Result<_>>()?;
    let (opts, calibrated) = setup(&cache_dir, &base)?;
    for cell in &cells {
        for r in replicas.clone() {
            if done(&out, cell, r) {
                continue;
            }
            append(
                &out,
                HEADER,
                &run_cell(cell, r, &base, &opts, &calibrated, budget)?,
            )?;
        }
    }
    Ok(())
}

/// (mean, sample sd) of a column over a cell's rows.
fn stat(rows: &[Vec<f64>], k: usize) -> (f64, f64) {
    let n = rows.len() as f64;
    let mean = rows.iter().map(|r| r[k]).sum::<f64>() / n;
    let var = rows.iter().map(|r| (r[k] - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    (mean, var.sqrt())
}

/// A scatter of UCS/σ_t against the shear-crack share, one labelled point per cell with ± sd bars.
fn figure(title: &str, cells: &[(String, Vec<Vec<f64>>)]) -> String {
    let esc = |t: &str| t.replace('&', "&amp;").replace('<', "&lt;");
    let (w, h, left, top, pw, ph) = (900.0, 640.0, 80.0, 60.0, 520.0, 480.0);
    let xmax = cells
        .iter()
        .map(|(_, r)| {
            let (m, s) = stat(r, 5);
            100.0 * (m + s)
        })
        .fold(10.0, f64::max)
        * 1.1;
    let ymax = cells
        .iter()
        .map(|(_, r)| {
            let (m, s) = stat(r, 2);
            m + s
        })
        .fold(27.0, f64::max)
        * 1.1;
    let x = |v: f64| left + pw * (v / xmax).clamp(0.0, 1.0);
    let y = |v: f64| top + ph * (1.0 - (v / ymax).clamp(0.0, 1.0));
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"10\" y=\"24\" font-size=\"14\">{}</text>\n<rect x=\"{left}\" y=\"{top}\" width=\"{pw}\" height=\"{ph}\" fill=\"none\" stroke=\"black\"/>\n",
        esc(title)
    );
    for t in 0..=5 {
        let (vx, vy) = (xmax * f64::from(t) / 5.0, ymax * f64::from(t) / 5.0);
        s.push_str(&format!(
            "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"11\" text-anchor=\"middle\">{vx:.1}</text>\n<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"11\" text-anchor=\"end\">{vy:.0}</text>\n",
            x(vx),
            top + ph + 16.0,
            left - 6.0,
            y(vy) + 4.0
        ));
    }
    s.push_str(&format!(
        "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"12\" text-anchor=\"middle\">shear cracks at the UCS stop (%)</text>\n<text x=\"20\" y=\"{:.1}\" font-size=\"12\" transform=\"rotate(-90 20 {:.1})\" text-anchor=\"middle\">UCS / σt (Brazilian)</text>\n",
        left + 0.5 * pw,
        top + ph + 36.0,
        top + 0.5 * ph,
        top + 0.5 * ph
    ));
    for (v, label) in [(27.0, "Table 2: 27"), (20.0, "target: 20")] {
        s.push_str(&format!(
            "<line x1=\"{left}\" y1=\"{0:.1}\" x2=\"{1:.1}\" y2=\"{0:.1}\" stroke=\"#d55e00\" stroke-dasharray=\"5,4\"/>\n<text x=\"{2:.1}\" y=\"{3:.1}\" font-size=\"11\" fill=\"#d55e00\">{label}</text>\n",
            y(v),
            left + pw,
            left + 4.0,
            y(v) - 4.0
        ));
    }
    let colours = [
        "#0072b2", "#e69f00", "#009e73", "#cc79a7", "#56b4e9", "#d55e00",
    ];
    for (k, (name, rows)) in cells.iter().enumerate() {
        let ((mx, sx), (my, sy)) = (stat(rows, 5), stat(rows, 2));
        let (mx, sx) = (100.0 * mx, 100.0 * sx);
        let c = colours[k % colours.len()];
        s.push_str(&format!(
            "<line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"{c}\"/>\n<line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"{c}\"/>\n",
            x(mx - sx),
            y(my),
            x(mx + sx),
            y(my),
            x(mx),
            y(my + sy),
            x(mx),
            y(my - sy)
        ));
        s.push_str(&format!(
            "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"4\" fill=\"{c}\"/>\n<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"11\">{}</text>\n",
            x(mx),
            y(my),
            left + pw + 20.0,
            top + 14.0 + 17.0 * k as f64,
            esc(&format!("{} {name}", k + 1))
        ));
        s.push_str(&format!(
            "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"10\" fill=\"{c}\">{}</text>\n",
            x(mx) + 5.0,
            y(my) - 5.0,
            k + 1
        ));
    }
    s.push_str("</svg>\n");
    s
}

fn summarize(args: &[String]) -> anyhow::Result<()> {
    anyhow::ensure!(
        args.len() >= 3,
        "usage: factorial summarize OUT_DIR TITLE IN.csv ..."
    );
    let out = PathBuf::from(&args[0]);
    let mut lines = Vec::new();
    for path in &args[2..] {
        let text = std::fs::read_to_string(path).with_context(|| format!("cannot read {path}"))?;
        lines.extend(
            text.lines()
                .filter(|l| !l.starts_with("cell,"))
                .map(str::to_string),
        );
    }
    // Cells in first-seen order, each with its numeric columns (from ucs_mpa on).
    let mut cells: Vec<(String, Vec<Vec<f64>>)> = Vec::new();
    let columns = HEADER.split(',').count();
    for l in &lines {
        let f: Vec<&str> = l.split(',').collect();
        anyhow::ensure!(f.len() == columns, "bad line {l:?}");
        let nums: Vec<f64> = f[2..]
            .iter()
            .map(|v| match *v {
                "true" => Ok(1.0),
                "false" => Ok(0.0),
                v => v.parse::<f64>(),
            })
            .collect::<Result<_, _>>()
            .with_context(|| format!("bad number in {l:?}"))?;
        match cells.iter_mut().find(|(n, _)| n == f[0]) {
            Some((_, rows)) => rows.push(nums),
            None => cells.push((f[0].to_string(), vec![nums])),
        }
    }
    // Columns of `nums`: 0 ucs, 1 σt, 2 ratio, 3 E, 4 ν, 5 shear, 6 intra, 7 CN installed,
    // 8 CN bonded, 9 modulus ×, 10 tensile ×, 11 evaluations, 12 converged, 13 steps, 14 wall,
    // 15 DTS, 16 UCS/DTS.
    let mut md = String::from(
        "| # | cell | n | UCS (MPa) | σt Brazilian (MPa) | UCS/σt | DTS (MPa) | UCS/DTS | E (GPa) | ν | shear cracks (%) | intra-granular (%) | CN installed | CN bonded | modulus × | FJ tensile × | E, σt reached | evaluations | wall per replica (s) |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for (k, (name, rows)) in cells.iter().enumerate() {
        let c = |col: usize, digits: usize, scale: f64| {
            let (m, s) = stat(rows, col);
            if rows.len() > 1 {
                format!("{:.digits$} ± {:.digits$}", scale * m, scale * s)
            } else {
                format!("{:.digits$}", scale * m)
            }
        };
        let reached = rows.iter().filter(|r| r[12] == 1.0).count();
        md.push_str(&format!(
            "| {} | {name} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {reached} of {} | {} | {} |\n",
            k + 1,
            rows.len(),
            c(0, 1, 1.0),
            c(1, 2, 1.0),
            c(2, 1, 1.0),
            c(15, 2, 1.0),
            c(16, 1, 1.0),
            c(3, 1, 1.0),
            c(4, 3, 1.0),
            c(5, 1, 100.0),
            c(6, 1, 100.0),
            c(7, 2, 1.0),
            c(8, 2, 1.0),
            c(9, 3, 1.0),
            c(10, 3, 1.0),
            rows.len(),
            c(11, 0, 1.0),
            c(14, 0, 1.0),
        ));
    }
    std::fs::create_dir_all(&out)?;
    let mut csv = format!("{HEADER}\n");
    for l in &lines {
        csv.push_str(l);
        csv.push('\n');
    }
    std::fs::write(out.join("factorial.csv"), csv)?;
    std::fs::write(out.join("factorial.md"), &md)?;
    std::fs::write(out.join("factorial.svg"), figure(&args[1], &cells))?;
    println!("{md}");
    Ok(())
}

/// The multipliers each replica of `cell` reached in a `run` file (`name` names it in errors), as
/// printed there (4 decimals): `pairs`, `sweep` and `biaxial` load the specimens with them.
fn reached(
    calibrated: &Calibrated,
    factorial: &str,
    name: &str,
    cell: &Cell,
) -> anyhow::Result<Vec<(u32, Multipliers)>> {
    let column = |c: &str| HEADER.split(',').position(|h| h == c).unwrap();
    let rows: Vec<(u32, Multipliers)> = factorial
        .lines()
        .map(|l| l.split(',').collect::<Vec<_>>())
        .filter(|f| f[0] == cell.name())
        .map(|f| {
            let mut m = calibrated.multipliers;
            m.modulus = f[column("modulus_multiplier")].parse()?;
            m.tensile = f[column("tensile_multiplier")].parse()?;
            Ok((f[1].parse()?, m))
        })
        .collect::<anyhow::Result<_>>()?;
    anyhow::ensure!(!rows.is_empty(), "{name} has no line of {}", cell.name());
    Ok(rows)
}

const PAIRS_HEADER: &str = "cell,replica,velocity_m_s,ucs_mpa,ucs_half_mpa,relative_change,young_gpa,young_half_gpa,poisson,poisson_half,cracks_at_stop,cracks_at_stop_half,steps,steps_half,wall_s";

fn pairs(args: &[String]) -> anyhow::Result<()> {
    let usage = "usage: factorial pairs CACHE_DIR STUDY FACTORIAL.csv OUT.csv CELL";
    anyhow::ensure!(args.len() == 5, "{usage}");
    let cache_dir = PathBuf::from(&args[0]);
    let base = Study::load(Path::new(&args[1]))?;
    let factorial =
        std::fs::read_to_string(&args[2]).with_context(|| format!("cannot read {}", args[2]))?;
    let out = PathBuf::from(&args[3]);
    let cell = Cell::parse(&args[4])?;
    let (opts, calibrated) = setup(&cache_dir, &base)?;
    for (replica, m) in reached(&calibrated, &factorial, &args[2], &cell)? {
        if done(&out, &cell, replica) {
            continue;
        }
        let s = cell.study(&base, replica + 1);
        let spec = specimen(&s, &opts, "ucs", replica)?;
        let table = MaterialTable::new(&Materials::of(&s), &m);
        let bar = indicatif::ProgressBar::hidden();
        let t = std::time::Instant::now();
        let (_, at_v, _) = uniaxial::run(&spec, &Rig::of(&s, &table, &bar), 0)?;
        let mut half = s.loading;
        half.platen_velocity *= 0.5;
        half.ramp_steps *= 2;
        let (_, at_half, _) =
            uniaxial::run(&spec, &Rig::of(&s, &table, &bar).with_loading(&half), 0)?;
        let line = format!(
            "{},{replica},{},{:.3},{:.3},{:.5},{:.2},{:.2},{:.4},{:.4},{},{},{},{},{:.0}\n",
            cell.name(),
            s.loading.platen_velocity,
            at_v.peak_stress * 1e-6,
            at_half.peak_stress * 1e-6,
            at_v.peak_stress / at_half.peak_stress - 1.0,
            at_v.young_modulus * 1e-9,
            at_half.young_modulus * 1e-9,
            at_v.poisson_ratio,
            at_half.poisson_ratio,
            at_v.cracks_at_stop,
            at_half.cracks_at_stop,
            at_v.steps,
            at_half.steps,
            t.elapsed().as_secs_f64()
        );
        append(&out, PAIRS_HEADER, &line)?;
    }
    Ok(())
}

/// What `sweep` and `biaxial` read: CACHE_DIR STUDY FACTORIAL.csv OUT.csv CELL REPLICAS, then
/// numbers; the runs are the first REPLICAS recalibrated replicas of the cell.
struct Recalibrated {
    base: Study,
    out: PathBuf,
    cell: Cell,
    opts: Options,
    runs: Vec<(u32, Multipliers)>,
    numbers: Vec<f64>,
}

impl Recalibrated {
    fn load(args: &[String], usage: &str) -> anyhow::Result<Recalibrated> {
        anyhow::ensure!(args.len() >= 7, "{usage}");
        let base = Study::load(Path::new(&args[1]))?;
        let factorial = std::fs::read_to_string(&args[2])
            .with_context(|| format!("cannot read {}", args[2]))?;
        let cell = Cell::parse(&args[4])?;
        let replicas: u32 = args[5].parse().context(usage.to_string())?;
        let numbers = args[6..]
            .iter()
            .map(|a| a.parse().context(usage.to_string()))
            .collect::<anyhow::Result<_>>()?;
        let (opts, calibrated) = setup(Path::new(&args[0]), &base)?;
        let mut runs = reached(&calibrated, &factorial, &args[2], &cell)?;
        runs.retain(|(r, _)| *r < replicas);
        Ok(Recalibrated {
            base,
            out: PathBuf::from(&args[3]),
            cell,
            opts,
            runs,
            numbers,
        })
    }
}

const SWEEP_HEADER: &str = "cell,replica,aspect_ratio,orientation_deg,ucs_mpa,young_gpa,poisson,cracks_at_stop,shear_share,inter_share,inter_shear_share,steps,wall_s";

/// The orientation sweep of a cell: each replica's specimen at aspect ratio R and each θ, loaded
/// with the multipliers its replica reached (its own variant calibration), one CSV line per
/// (replica, θ): peak, E, ν and the crack mix at the 70 % stop.
fn sweep(args: &[String]) -> anyhow::Result<()> {
    let usage = "usage: factorial sweep CACHE_DIR STUDY FACTORIAL.csv OUT.csv CELL REPLICAS R THETA_DEG ...";
    let l = Recalibrated::load(args, usage)?;
    anyhow::ensure!(l.numbers.len() >= 2, "{usage}");
    let (ar, thetas) = (l.numbers[0], &l.numbers[1..]);
    let (cell, base, opts, out) = (&l.cell, &l.base, &l.opts, &l.out);
    for &theta in thetas {
        for &(replica, m) in &l.runs {
            let prefix = format!("{},{replica},{ar},{theta},", cell.name());
            if holds(out, &prefix) {
                continue;
            }
            let s = cell.study(base, replica + 1);
            let spec = specimen_at(&s, opts, "ucs", (ar, theta), replica)?;
            let table = MaterialTable::new(&Materials::of(&s), &m);
            let bar = indicatif::ProgressBar::hidden();
            let t = std::time::Instant::now();
            let (run, u, _) = uniaxial::run(&spec, &Rig::of(&s, &table, &bar), 0)?;
            let cracks = &run.cracks[..u.cracks_at_stop.min(run.cracks.len())];
            let share = |f: &dyn Fn(&gbm2d::record::BreakEvent) -> bool| {
                cracks.iter().filter(|c| f(c)).count() as f64 / cracks.len().max(1) as f64
            };
            let inter = |c: &gbm2d::record::BreakEvent| c.law == LawKind::SmoothJoint;
            let line = format!(
                "{prefix}{:.3},{:.2},{:.4},{},{:.5},{:.5},{:.5},{},{:.0}\n",
                u.peak_stress * 1e-6,
                u.young_modulus * 1e-9,
                u.poisson_ratio,
                u.cracks_at_stop,
                share(&|c| c.mode == Mode::Shear),
                share(&inter),
                share(&|c| inter(c) && c.mode == Mode::Shear),
                u.steps,
                t.elapsed().as_secs_f64()
            );
            append(out, SWEEP_HEADER, &line)?;
        }
    }
    Ok(())
}

const BIAXIAL_HEADER: &str =
    "cell,replica,confining_mpa,peak_axial_mpa,post_peak,peak_strain,steps,wall_s";

/// Biaxial tests of a cell's isotropic specimens (R = 1, θ = 0) at each σ3, with the multipliers
/// each replica reached: the model's own friction angle for the critical angle 45° − φ/2.
fn biaxial_tests(args: &[String]) -> anyhow::Result<()> {
    let usage = "usage: factorial biaxial CACHE_DIR STUDY FACTORIAL.csv OUT.csv CELL REPLICAS SIGMA3_MPA ...";
    let l = Recalibrated::load(args, usage)?;
    let (cell, base, opts, out, sigma3) = (&l.cell, &l.base, &l.opts, &l.out, &l.numbers);
    for &(replica, m) in &l.runs {
        for &s3 in sigma3 {
            let prefix = format!("{},{replica},{s3},", cell.name());
            if holds(out, &prefix) {
                continue;
            }
            let s = cell.study(base, replica + 1);
            let spec = specimen(&s, opts, "ucs", replica)?;
            let table = MaterialTable::new(&Materials::of(&s), &m);
            let bar = indicatif::ProgressBar::hidden();
            let t = std::time::Instant::now();
            let (_, b) = biaxial::run(&spec, &Rig::of(&s, &table, &bar), s3 * 1e6)?;
            let line = format!(
                "{prefix}{:.3},{},{:.6},{},{:.0}\n",
                b.peak_axial_stress * 1e-6,
                b.stop == gbm2d::protocol::platens::StopReason::PostPeak,
                b.peak_strain,
                b.steps,
                t.elapsed().as_secs_f64()
            );
            append(out, BIAXIAL_HEADER, &line)?;
        }
    }
    Ok(())
}

/// Rows of a CSV written by this example, split into fields, header dropped.
fn csv_rows(path: &str) -> anyhow::Result<Vec<Vec<String>>> {
    let text = std::fs::read_to_string(path).with_context(|| format!("cannot read {path}"))?;
    Ok(text
        .lines()
        .skip(1)
        .filter(|l| !l.is_empty())
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect())
}

/// One UCS test of an orientation sweep: peak [MPa], E [GPa], ν [-], cracks at the stop and
/// their mix (shares [-]).
struct SweepTest {
    replica: u32,
    theta: f64,
    ucs: f64,
    young: f64,
    poisson: f64,
    cracks: f64,
    shear: f64,
    inter: f64,
    inter_shear: f64,
}

/// The tests at aspect ratio `r` of a `sweep` file of this example, or of a study's
/// `table_sweep.csv` (its four crack counts at the stop turned into the same mix).
fn sweep_tests(path: &str, r: f64) -> anyhow::Result<Vec<SweepTest>> {
    let text = std::fs::read_to_string(path).with_context(|| format!("cannot read {path}"))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let study = header.first() == Some(&"aspect_ratio");
    let mut tests = Vec::new();
    for l in lines.filter(|l| !l.is_empty()) {
        let f: Vec<&str> = l.split(',').collect();
        let num = |name: &str| -> anyhow::Result<f64> {
            let k = header
                .iter()
                .position(|h| *h == name)
                .with_context(|| format!("{path}: no column {name}"))?;
            f.get(k)
                .and_then(|v| v.parse().ok())
                .with_context(|| format!("{path}: bad {name} in {l:?}"))
        };
        if num("aspect_ratio")? != r {
            continue;
        }
        let (cracks, shear, inter, inter_shear) = if study {
            let [it, is, et, es] = [
                "intra_tension_at_stop",
                "intra_shear_at_stop",
                "inter_tension_at_stop",
                "inter_shear_at_stop",
            ]
            .map(num);
            let (it, is, et, es) = (it?, is?, et?, es?);
            let n = (it + is + et + es).max(1.0);
            (it + is + et + es, (is + es) / n, (et + es) / n, es / n)
        } else {
            (
                num("cracks_at_stop")?,
                num("shear_share")?,
                num("inter_share")?,
                num("inter_shear_share")?,
            )
        };
        tests.push(SweepTest {
            replica: num("replica")? as u32,
            theta: num("orientation_deg")?,
            ucs: num("ucs_mpa")?,
            young: num(if study {
                "young_modulus_gpa"
            } else {
                "young_gpa"
            })?,
            poisson: num(if study { "poisson_ratio" } else { "poisson" })?,
            cracks,
            shear,
            inter,
            inter_shear,
        });
    }
    anyhow::ensure!(!tests.is_empty(), "{path}: no test at R = {r}");
    Ok(tests)
}

/// The tests grouped by θ, ascending.
fn by_theta(tests: &[SweepTest]) -> Vec<(f64, Vec<&SweepTest>)> {
    let mut thetas: Vec<f64> = tests.iter().map(|t| t.theta).collect();
    thetas.sort_by(f64::total_cmp);
    thetas.dedup();
    thetas
        .into_iter()
        .map(|th| (th, tests.iter().filter(|t| t.theta == th).collect()))
        .collect()
}

/// "mean ± sd" of a field over tests, scaled.
fn mean_sd_text(
    tests: &[&SweepTest],
    field: fn(&SweepTest) -> f64,
    scale: f64,
    d: usize,
) -> String {
    let v: Vec<f64> = tests.iter().map(|t| scale * field(t)).collect();
    let (m, sd) = gbm2d::analysis::fit::mean_sd(&v);
    format!("{m:.d$} ± {sd:.d$}")
}

/// Where a sweep's UCS is lowest: the mean curve's lowest θ and critical angle, each replica's
/// critical angle, and whether the minimum is interior and by how many standard errors.
struct Minimum {
    theta: f64,
    ucs: f64,
    critical: Option<f64>,
    per_replica: Vec<(u32, Option<f64>)>,
    /// (UCS at the lower end [MPa], its θ, standard error of the difference [MPa]) when the
    /// minimum is interior.
    interior: Option<(f64, f64, f64)>,
}

fn minimum(tests: &[SweepTest]) -> Minimum {
    let groups = by_theta(tests);
    let thetas: Vec<f64> = groups.iter().map(|g| g.0).collect();
    let means: Vec<(f64, f64)> = groups
        .iter()
        .map(|(_, g)| gbm2d::analysis::fit::mean_sd(&g.iter().map(|t| t.ucs).collect::<Vec<_>>()))
        .collect();
    let mut replicas: Vec<u32> = tests.iter().map(|t| t.replica).collect();
    replicas.sort_unstable();
    replicas.dedup();
    let per_replica = replicas
        .iter()
        .map(|&r| {
            let (t, u): (Vec<f64>, Vec<f64>) = groups
                .iter()
                .filter_map(|(th, g)| Some((*th, g.iter().find(|t| t.replica == r)?.ucs)))
                .unzip();
            (r, gbm2d::analysis::fit::critical_angle(&t, &u))
        })
        .collect();
    let k = (0..means.len())
        .min_by(|&a, &b| means[a].0.total_cmp(&means[b].0))
        .unwrap_or(0);
    let last = means.len() - 1;
    let end = if means[0].0 <= means[last].0 { 0 } else { last };
    let n = replicas.len().max(1) as f64;
    let se = ((means[k].1.powi(2) + means[end].1.powi(2)) / n).sqrt();
    Minimum {
        theta: thetas[k],
        ucs: means[k].0,
        critical: gbm2d::analysis::fit::critical_angle(
            &thetas,
            &means.iter().map(|m| m.0).collect::<Vec<_>>(),
        ),
        per_replica,
        interior: (k != 0 && k != last).then_some((means[end].0, thetas[end], se)),
    }
}

fn angle_text(a: Option<f64>) -> String {
    a.map_or("—".into(), |c| format!("{c:.1}°"))
}

/// The biaxial tests of a `biaxial` file of this example, per replica.
fn biaxial_by_replica(
    path: &str,
) -> anyhow::Result<Vec<(u32, Vec<gbm2d::protocol::biaxial::BiaxialSummary>)>> {
    let mut out: Vec<(u32, Vec<_>)> = Vec::new();
    for f in csv_rows(path)? {
        let num = |k: usize| -> anyhow::Result<f64> {
            f.get(k)
                .and_then(|v| v.parse().ok())
                .with_context(|| format!("{path}: bad field {k} in {f:?}"))
        };
        let test = gbm2d::protocol::biaxial::BiaxialSummary {
            confining_stress: num(2)? * 1e6,
            peak_axial_stress: num(3)? * 1e6,
            peak_strain: num(5)?,
            stop: if f[4] == "true" {
                gbm2d::protocol::platens::StopReason::PostPeak
            } else {
                gbm2d::protocol::platens::StopReason::StrainLimit
            },
            steps: num(6)? as u64,
        };
        let r = num(1)? as u32;
        match out.iter_mut().find(|(k, _)| *k == r) {
            Some((_, v)) => v.push(test),
            None => out.push((r, vec![test])),
        }
    }
    Ok(out)
}

/// A series of a sweep figure: its legend label, colour and, per θ, each replica's (UCS [MPa],
/// shear share [-]).
struct Series<'a> {
    label: &'a str,
    colour: &'a str,
    by_theta: Vec<(f64, Vec<(f64, f64)>)>,
}

impl<'a> Series<'a> {
    fn of(label: &'a str, colour: &'a str, tests: &[SweepTest]) -> Self {
        let by_theta = by_theta(tests)
            .into_iter()
            .map(|(th, g)| (th, g.iter().map(|t| (t.ucs, t.shear)).collect()))
            .collect();
        Series {
            label,
            colour,
            by_theta,
        }
    }
}

/// A two-panel SVG of one or more sweeps: UCS and the shear-crack share against θ, each
/// replica's value as a small dot and the replica mean ± 1 sd as a line with bars.
fn sweep_figure(title: &str, series: &[Series]) -> String {
    let (w, left, pw, ph, gap) = (760.0, 80.0, 600.0, 260.0, 90.0);
    let legend = 18.0 * series.len() as f64;
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{:.0}\" font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"10\" y=\"24\" font-size=\"14\">{}</text>\n",
        60.0 + 2.0 * ph + gap + 40.0 + legend,
        title.replace('&', "&amp;").replace('<', "&lt;")
    );
    let mut thetas: Vec<f64> = series
        .iter()
        .flat_map(|s| s.by_theta.iter().map(|t| t.0))
        .collect();
    thetas.sort_by(f64::total_cmp);
    thetas.dedup();
    let tmax = thetas.iter().copied().fold(1.0, f64::max);
    let x = |t: f64| left + pw * t / tmax;
    for (panel, (label, pick)) in [("UCS (MPa)", 0usize), ("shear cracks at the stop (%)", 1)]
        .iter()
        .enumerate()
    {
        let top = 50.0 + panel as f64 * (ph + gap);
        let vals = |v: &(f64, f64)| if *pick == 0 { v.0 } else { 100.0 * v.1 };
        let top_value = series
            .iter()
            .flat_map(|s| s.by_theta.iter().flat_map(|(_, r)| r.iter().map(vals)))
            .fold(if *pick == 0 { 10.0 } else { 1.0 }, f64::max)
            * 1.1;
        // At most six ticks on a round step (1, 2 or 5 × 10^k).
        let raw = top_value / 6.0;
        let mag = 10f64.powf(raw.log10().floor());
        let step = [1.0, 2.0, 5.0, 10.0]
            .iter()
            .map(|m| m * mag)
            .find(|s| *s >= raw)
            .unwrap_or(10.0 * mag);
        let ticks = (top_value / step).ceil() as u32;
        let ymax = f64::from(ticks) * step;
        let y = |v: f64| top + ph * (1.0 - v / ymax);
        s.push_str(&format!(
            "<rect x=\"{left}\" y=\"{top}\" width=\"{pw}\" height=\"{ph}\" fill=\"none\" stroke=\"black\"/>\n<text x=\"20\" y=\"{:.1}\" font-size=\"12\" transform=\"rotate(-90 20 {:.1})\" text-anchor=\"middle\">{label}</text>\n",
            top + 0.5 * ph,
            top + 0.5 * ph
        ));
        for k in 0..=ticks {
            let v = step * f64::from(k);
            s.push_str(&format!(
                "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"11\" text-anchor=\"end\">{}</text>\n",
                left - 6.0,
                y(v) + 4.0,
                if step >= 1.0 {
                    format!("{v:.0}")
                } else {
                    format!("{v:.1}")
                }
            ));
        }
        for t in &thetas {
            s.push_str(&format!(
                "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"11\" text-anchor=\"middle\">{t}</text>\n",
                x(*t),
                top + ph + 16.0
            ));
        }
        s.push_str(&format!(
            "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"12\" text-anchor=\"middle\">θ (°)</text>\n",
            left + 0.5 * pw,
            top + ph + 34.0
        ));
        for (k, ser) in series.iter().enumerate() {
            // Series side by side at each θ (inside the frame at its ends), the replicas' dots
            // beside their bar.
            let n = series.len() as f64;
            let mut line = String::new();
            for (t, reps) in &ser.by_theta {
                let v: Vec<f64> = reps.iter().map(vals).collect();
                let (m, sd) = gbm2d::analysis::fit::mean_sd(&v);
                let slot = if *t <= 0.0 {
                    k as f64
                } else if *t >= tmax {
                    k as f64 - (n - 1.0)
                } else {
                    k as f64 - 0.5 * (n - 1.0)
                };
                let xt = x(*t) + 8.0 * slot;
                let dx = if *t < tmax { 4.0 } else { -4.0 };
                for r in &v {
                    s.push_str(&format!(
                        "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"2.5\" fill=\"{}\" fill-opacity=\"0.45\"/>\n",
                        xt + dx,
                        y(*r),
                        ser.colour
                    ));
                }
                s.push_str(&format!(
                    "<line x1=\"{0:.1}\" y1=\"{1:.1}\" x2=\"{0:.1}\" y2=\"{2:.1}\" stroke=\"{3}\"/>\n",
                    xt,
                    y(m - sd),
                    y(m + sd),
                    ser.colour
                ));
                line.push_str(&format!("{xt:.1},{:.1} ", y(m)));
            }
            s.push_str(&format!(
                "<polyline points=\"{line}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\"/>\n",
                ser.colour
            ));
        }
    }
    let base = 60.0 + 2.0 * ph + gap + 30.0;
    for (k, ser) in series.iter().enumerate() {
        let yl = base + 18.0 * k as f64;
        s.push_str(&format!(
            "<line x1=\"{left}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"{}\" stroke-width=\"2\"/>\n<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"11\">{}</text>\n",
            yl - 4.0,
            left + 24.0,
            yl - 4.0,
            ser.colour,
            left + 30.0,
            yl,
            ser.label.replace('&', "&amp;").replace('<', "&lt;")
        ));
    }
    s.push_str(&format!(
        "<text x=\"{left}\" y=\"{:.1}\" font-size=\"11\">lines: replica mean ± 1 sd; dots: each replica</text>\n</svg>\n",
        base + legend
    ));
    s
}

/// Summary of a `sweep` file (and optionally a `biaxial` file): per θ the replica mean ± sd of
/// UCS, E and the crack mix, each replica's critical angle (local quadratic through the minimum)
/// and the mean curve's, the interior minimum against the lower end, and φ from the biaxial peaks.
fn sweep_summary(args: &[String]) -> anyhow::Result<()> {
    let usage = "usage: factorial sweep-summary OUT_DIR TITLE SWEEP.csv [BIAXIAL.csv]";
    anyhow::ensure!(args.len() == 3 || args.len() == 4, "{usage}");
    let out = PathBuf::from(&args[0]);
    let tests = sweep_tests(&args[2], 2.0)?;
    let mut md = String::from(
        "| θ (°) | n | UCS (MPa) | UCS per replica (MPa) | E (GPa) | ν | cracks at the stop | shear (%) | inter-granular (%) | inter-granular shear (%) |\n|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for (t, at) in by_theta(&tests) {
        md.push_str(&format!(
            "| {t} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
            at.len(),
            mean_sd_text(&at, |t| t.ucs, 1.0, 1),
            at.iter()
                .map(|t| format!("{:.1}", t.ucs))
                .collect::<Vec<_>>()
                .join(", "),
            mean_sd_text(&at, |t| t.young, 1.0, 1),
            mean_sd_text(&at, |t| t.poisson, 1.0, 3),
            mean_sd_text(&at, |t| t.cracks, 1.0, 0),
            mean_sd_text(&at, |t| t.shear, 100.0, 2),
            mean_sd_text(&at, |t| t.inter, 100.0, 1),
            mean_sd_text(&at, |t| t.inter_shear, 100.0, 2),
        ));
    }
    let m = minimum(&tests);
    md.push_str(&format!(
        "\nMean curve: lowest mean UCS {:.1} MPa at θ = {}°; critical angle (local quadratic through the minimum of the means) {}; per replica: {}.\n",
        m.ucs,
        m.theta,
        angle_text(m.critical),
        m.per_replica
            .iter()
            .map(|(r, c)| format!("r{r}: {}", angle_text(*c)))
            .collect::<Vec<_>>()
            .join(", ")
    ));
    match m.interior {
        Some((end, at, se)) => md.push_str(&format!(
            "Interior minimum: {:.1} MPa against {end:.1} MPa at θ = {at}° (the lower end): difference {:.1} MPa, standard error of the difference {se:.1} MPa ({:.1} SE).\n",
            m.ucs,
            end - m.ucs,
            (end - m.ucs) / se.max(1e-12)
        )),
        None => {
            md.push_str("The lowest mean is at an end of the swept range: no interior minimum.\n")
        }
    }
    if let Some(path) = args.get(3) {
        for (r, tests) in biaxial_by_replica(path)? {
            let peaks: Vec<String> = tests
                .iter()
                .map(|t| {
                    format!(
                        "σ3 {:.0} → σ1 {:.1} MPa",
                        t.confining_stress * 1e-6,
                        t.peak_axial_stress * 1e-6
                    )
                })
                .collect();
            match biaxial::envelope(&tests) {
                Some((phi, c, l)) => md.push_str(&format!(
                    "Biaxial, replica {r}: {}; φ = {:.1}°, c = {:.1} MPa (r² {:.3}); 45° − φ/2 = {:.1}°.\n",
                    peaks.join(", "),
                    phi.to_degrees(),
                    c * 1e-6,
                    l.r2,
                    45.0 - 0.5 * phi.to_degrees()
                )),
                None => md.push_str(&format!(
                    "Biaxial, replica {r}: {}; fewer than two post-peak tests, no envelope.\n",
                    peaks.join(", ")
                )),
            }
        }
    }
    std::fs::create_dir_all(&out)?;
    std::fs::write(out.join("sweep.md"), &md)?;
    let series = [Series::of("the sweep", "#0072b2", &tests)];
    std::fs::write(out.join("sweep.svg"), sweep_figure(&args[1], &series))?;
    println!("{md}");
    Ok(())
}

/// One model of a side-by-side comparison.
struct Model {
    label: String,
    /// R = 1 specimens of a `run` file: the cell's rows.
    isotropic: Vec<Vec<(String, f64)>>,
    sweep: Vec<SweepTest>,
    /// φ [°] from the first replica's biaxial envelope.
    phi: Option<f64>,
}

impl Model {
    /// `LABEL SWEEP.csv RUN.csv|- CELL BIAXIAL.csv|-` at aspect ratio `r`.
    fn load(a: &[String], r: f64) -> anyhow::Result<Self> {
        let isotropic = if a[2] == "-" {
            Vec::new()
        } else {
            let text =
                std::fs::read_to_string(&a[2]).with_context(|| format!("cannot read {}", a[2]))?;
            let header: Vec<&str> = text.lines().next().unwrap_or_default().split(',').collect();
            text.lines()
                .skip(1)
                .filter(|l| l.split(',').next() == Some(a[3].as_str()))
                .map(|l| {
                    header
                        .iter()
                        .zip(l.split(','))
                        .filter_map(|(h, v)| Some((h.to_string(), v.parse().ok()?)))
                        .collect()
                })
                .collect()
        };
        anyhow::ensure!(
            a[2] == "-" || !isotropic.is_empty(),
            "{}: no row of cell {:?}",
            a[2],
            a[3]
        );
        let phi = if a[4] == "-" {
            None
        } else {
            biaxial_by_replica(&a[4])?
                .first()
                .and_then(|(_, t)| biaxial::envelope(t))
                .map(|(phi, _, _)| phi.to_degrees())
        };
        Ok(Model {
            label: a[0].clone(),
            isotropic,
            sweep: sweep_tests(&a[1], r)?,
            phi,
        })
    }

    /// "mean ± sd" of a column of the R = 1 rows, "—" without them.
    fn isotropic_text(&self, column: &str, scale: f64, d: usize) -> String {
        let v: Vec<f64> = self
            .isotropic
            .iter()
            .filter_map(|row| row.iter().find(|(h, _)| h == column).map(|c| scale * c.1))
            .collect();
        if v.is_empty() {
            return "—".into();
        }
        let (m, sd) = gbm2d::analysis::fit::mean_sd(&v);
        format!("{m:.d$} ± {sd:.d$}")
    }
}

/// Models side by side with the paper: their R = 1 properties (Table 2's targets beside them),
/// φ and 45° − φ/2, UCS(θ) and the shear share per θ, and where UCS is lowest; a figure of the
/// sweeps on one set of axes.
fn side_by_side(args: &[String]) -> anyhow::Result<()> {
    let usage = "usage: factorial side-by-side OUT_DIR TITLE R (LABEL SWEEP.csv RUN.csv|- CELL BIAXIAL.csv|-)...";
    anyhow::ensure!(
        args.len() > 3 && (args.len() - 3).is_multiple_of(5),
        "{usage}"
    );
    let out = PathBuf::from(&args[0]);
    let r: f64 = args[2].parse().context(usage)?;
    let models: Vec<Model> = args[3..]
        .chunks(5)
        .map(|a| Model::load(a, r))
        .collect::<anyhow::Result<_>>()?;
    let t2 = Study::quick().calibration;
    let cols = models.len() + 1;
    let mut md = format!(
        "# {}\n\nMade by `cargo run --release --example factorial -- side-by-side {}` (columns: models; \
         rows: the R = 1 specimens' properties where a run file is given, φ from replica 0's \
         biaxial envelope where a biaxial file is given, the R = {r} sweep's replica mean ± sample sd \
         per θ, where UCS is lowest).\n\n![the sweeps side by side](side_by_side.svg)\n\n\
         | | paper |{}\n|---|{}\n",
        args[1],
        args.iter()
            .map(|a| if a.contains(' ') {
                format!("{a:?}")
            } else {
                a.clone()
            })
            .collect::<Vec<_>>()
            .join(" "),
        models
            .iter()
            .map(|m| format!(" {} |", m.label))
            .collect::<String>(),
        "---|".repeat(cols)
    );
    let mut row = |name: &str, paper: String, cells: Vec<String>| {
        md.push_str(&format!("| {name} | {paper} | {} |\n", cells.join(" | ")));
    };
    let iso =
        |c: &str, s: f64, d: usize| models.iter().map(|m| m.isotropic_text(c, s, d)).collect();
    row(
        "R = 1 specimens (replicas)",
        "—".into(),
        models
            .iter()
            .map(|m| match m.isotropic.len() {
                0 => "— (its own calibration: its report)".into(),
                n => n.to_string(),
            })
            .collect(),
    );
    let pm = |v: f64, tol: f64, d: usize| format!("{v:.d$} ± {tol:.d$}");
    let (e, nu) = (t2.young_modulus * 1e-9, t2.poisson_ratio);
    let (ucs, st) = (t2.ucs * 1e-6, t2.tensile_strength * 1e-6);
    // (row, the paper's value, run-file column, scale, decimals)
    for (name, paper, column, scale, d) in [
        (
            "E (GPa)",
            pm(e, t2.young_modulus_tolerance * 1e-9, 1),
            "young_gpa",
            1.0,
            1,
        ),
        (
            "ν",
            pm(nu, t2.poisson_ratio_tolerance, 2),
            "poisson",
            1.0,
            3,
        ),
        (
            "UCS (MPa)",
            pm(ucs, t2.ucs_tolerance * 1e-6, 0),
            "ucs_mpa",
            1.0,
            1,
        ),
        (
            "Brazilian σt (MPa)",
            pm(st, t2.tensile_strength_tolerance * 1e-6, 2),
            "tensile_mpa",
            1.0,
            2,
        ),
        (
            "UCS/σt",
            format!("{:.1}", ucs / st),
            "ucs_over_tensile",
            1.0,
            1,
        ),
        (
            "direct tension (MPa)",
            "—".into(),
            "direct_tension_mpa",
            1.0,
            2,
        ),
        (
            "shear cracks at the UCS stop, R = 1 (%)",
            "—".into(),
            "shear_share",
            100.0,
            2,
        ),
    ] {
        row(name, paper, iso(column, scale, d));
    }
    row(
        "φ, biaxial envelope of replica 0 (°)",
        "40–50 (assumed)".into(),
        models
            .iter()
            .map(|m| m.phi.map_or("—".into(), |p| format!("{p:.1}")))
            .collect(),
    );
    row(
        "45° − φ/2 (°)",
        "20–25".into(),
        models
            .iter()
            .map(|m| {
                m.phi
                    .map_or("—".into(), |p| format!("{:.1}", 45.0 - 0.5 * p))
            })
            .collect(),
    );
    let mut thetas: Vec<f64> = models
        .iter()
        .flat_map(|m| m.sweep.iter().map(|t| t.theta))
        .collect();
    thetas.sort_by(f64::total_cmp);
    thetas.dedup();
    for (name, field, scale, d) in [
        (
            "UCS",
            (|t: &SweepTest| t.ucs) as fn(&SweepTest) -> f64,
            1.0,
            1,
        ),
        ("shear cracks (%)", |t: &SweepTest| t.shear, 100.0, 2),
    ] {
        for &th in &thetas {
            let cells = models
                .iter()
                .map(|m| {
                    let at: Vec<&SweepTest> = m.sweep.iter().filter(|t| t.theta == th).collect();
                    if at.is_empty() {
                        "—".into()
                    } else {
                        format!("{} (n {})", mean_sd_text(&at, field, scale, d), at.len())
                    }
                })
                .collect();
            row(&format!("R = {r}, θ = {th}°: {name}"), String::new(), cells);
        }
    }
    let minima: Vec<Minimum> = models.iter().map(|m| minimum(&m.sweep)).collect();
    row(
        "lowest mean UCS at θ (°)",
        "20–30 (T1)".into(),
        minima.iter().map(|m| format!("{}", m.theta)).collect(),
    );
    row(
        "critical angle, mean curve (per replica)",
        "20–27° (T6)".into(),
        minima
            .iter()
            .map(|m| {
                format!(
                    "{} ({})",
                    angle_text(m.critical),
                    m.per_replica
                        .iter()
                        .map(|(_, c)| angle_text(*c))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            })
            .collect(),
    );
    row(
        "interior minimum below the lower end",
        "yes".into(),
        minima
            .iter()
            .map(|m| match m.interior {
                Some((end, at, se)) => format!(
                    "by {:.1} MPa against θ = {at}° ({:.1} standard errors)",
                    end - m.ucs,
                    (end - m.ucs) / se.max(1e-12)
                ),
                None => "no: lowest at an end".into(),
            })
            .collect(),
    );
    std::fs::create_dir_all(&out)?;
    std::fs::write(out.join("side_by_side.md"), &md)?;
    let colours = ["#0072b2", "#d55e00", "#009e73", "#cc79a7"];
    let series: Vec<Series> = models
        .iter()
        .zip(colours.iter().cycle())
        .map(|(m, c)| Series::of(&m.label, c, &m.sweep))
        .collect();
    std::fs::write(
        out.join("side_by_side.svg"),
        sweep_figure(&args[1], &series),
    )?;
    println!("{md}");
    Ok(())
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("run") => run(&args[1..]),
        Some("summarize") => summarize(&args[1..]),
        Some("pairs") => pairs(&args[1..]),
        Some("sweep") => sweep(&args[1..]),
        Some("biaxial") => biaxial_tests(&args[1..]),
        Some("sweep-summary") => sweep_summary(&args[1..]),
        Some("side-by-side") => side_by_side(&args[1..]),
        _ => anyhow::bail!("usage: factorial run … | factorial summarize … (see the file's doc)"),
    }
}
