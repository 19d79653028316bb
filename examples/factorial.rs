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
//! `sweep.svg`.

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
use gbm2d::pipeline::{Options, run_with_upstream};
use gbm2d::protocol::{biaxial, brazilian, direct_tension, uniaxial};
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
            let (run, u, _) =
                uniaxial::run(&ucs_spec, &table, &s.loading, s.particles.density, 0, &bar)?;
            let (_, b) = brazilian::run(&braz_spec, &table, &s.loading, s.particles.density, &bar)?;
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
    let (_, dt, _) = direct_tension::run(&ucs_spec, &table, &s.loading, s.particles.density, &bar)?;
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
    let cal_dir = run_with_upstream(&start, &opts, "calibrate")?;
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
        let (_, at_v, _) = uniaxial::run(&spec, &table, &s.loading, s.particles.density, 0, &bar)?;
        let mut half = s.loading;
        half.platen_velocity *= 0.5;
        half.ramp_steps *= 2;
        let (_, at_half, _) = uniaxial::run(&spec, &table, &half, s.particles.density, 0, &bar)?;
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
            let (run, u, _) =
                uniaxial::run(&spec, &table, &s.loading, s.particles.density, 0, &bar)?;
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
            let (_, b) = biaxial::run(
                &spec,
                &table,
                &s.loading,
                s.particles.density,
                s3 * 1e6,
                &bar,
            )?;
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

/// A two-panel SVG of the sweep: UCS and the shear-crack share against θ, each replica's value
/// as a small dot and the replica mean ± 1 sd as a line with bars.
fn sweep_figure(title: &str, by_theta: &[(f64, Vec<(f64, f64)>)]) -> String {
    let (w, left, pw, ph, gap) = (760.0, 80.0, 600.0, 260.0, 90.0);
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{:.0}\" font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"10\" y=\"24\" font-size=\"14\">{}</text>\n",
        60.0 + 2.0 * ph + gap + 50.0,
        title.replace('&', "&amp;").replace('<', "&lt;")
    );
    let tmax = by_theta.iter().map(|t| t.0).fold(1.0, f64::max);
    let x = |t: f64| left + pw * t / tmax;
    for (panel, (label, pick)) in [("UCS (MPa)", 0usize), ("shear cracks at the stop (%)", 1)]
        .iter()
        .enumerate()
    {
        let top = 50.0 + panel as f64 * (ph + gap);
        let vals = |v: &(f64, f64)| if *pick == 0 { v.0 } else { 100.0 * v.1 };
        let top_value = by_theta
            .iter()
            .flat_map(|(_, r)| r.iter().map(vals))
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
        for (t, _) in by_theta {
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
        let mut line = String::new();
        for (t, reps) in by_theta {
            let v: Vec<f64> = reps.iter().map(vals).collect();
            let (m, sd) = gbm2d::analysis::fit::mean_sd(&v);
            // Beside the bar, inside the frame.
            let dx = if *t < tmax { 6.0 } else { -6.0 };
            for r in &v {
                s.push_str(&format!(
                    "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"2.5\" fill=\"#999999\"/>\n",
                    x(*t) + dx,
                    y(*r)
                ));
            }
            s.push_str(&format!(
                "<line x1=\"{0:.1}\" y1=\"{1:.1}\" x2=\"{0:.1}\" y2=\"{2:.1}\" stroke=\"#0072b2\"/>\n",
                x(*t),
                y(m - sd),
                y(m + sd)
            ));
            line.push_str(&format!("{:.1},{:.1} ", x(*t), y(m)));
        }
        s.push_str(&format!(
            "<polyline points=\"{line}\" fill=\"none\" stroke=\"#0072b2\" stroke-width=\"2\"/>\n"
        ));
    }
    s.push_str(&format!(
        "<text x=\"{left}\" y=\"{:.1}\" font-size=\"11\">blue: replica mean ± 1 sd; grey dots: each replica (its own recalibration)</text>\n</svg>\n",
        60.0 + 2.0 * ph + gap + 40.0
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
    let rows = csv_rows(&args[2])?;
    let num = |f: &[String], k: usize| -> anyhow::Result<f64> {
        f[k].parse::<f64>()
            .with_context(|| format!("{}: bad number {:?}", args[2], f[k]))
    };
    // (θ, rows) in ascending θ; columns: 1 replica, 3 θ, 4 UCS, 5 E, 6 ν, 7 cracks, 8 shear,
    // 9 inter, 10 inter shear.
    let mut thetas: Vec<f64> = rows
        .iter()
        .map(|f| num(f, 3))
        .collect::<anyhow::Result<_>>()?;
    thetas.sort_by(f64::total_cmp);
    thetas.dedup();
    let mut md = String::from(
        "| θ (°) | n | UCS (MPa) | UCS per replica (MPa) | E (GPa) | ν | cracks at the stop | shear (%) | inter-granular (%) | inter-granular shear (%) |\n|---|---|---|---|---|---|---|---|---|---|\n",
    );
    let mut by_theta = Vec::new();
    let mut means = Vec::new();
    let replicas: Vec<u32> = {
        let mut r: Vec<u32> = rows.iter().map(|f| f[1].parse().unwrap_or(0)).collect();
        r.sort_unstable();
        r.dedup();
        r
    };
    for &t in &thetas {
        let at: Vec<&Vec<String>> = rows
            .iter()
            .filter(|f| f[3].parse::<f64>().ok() == Some(t))
            .collect();
        let col = |k: usize| -> Vec<f64> { at.iter().filter_map(|f| f[k].parse().ok()).collect() };
        let ms = |k: usize, scale: f64, d: usize| {
            let (m, sd) = gbm2d::analysis::fit::mean_sd(&col(k));
            format!("{:.d$} ± {:.d$}", scale * m, scale * sd)
        };
        let ucs = col(4);
        means.push(gbm2d::analysis::fit::mean_sd(&ucs));
        md.push_str(&format!(
            "| {t} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
            at.len(),
            ms(4, 1.0, 1),
            ucs.iter()
                .map(|v| format!("{v:.1}"))
                .collect::<Vec<_>>()
                .join(", "),
            ms(5, 1.0, 1),
            ms(6, 1.0, 3),
            ms(7, 1.0, 0),
            ms(8, 100.0, 2),
            ms(9, 100.0, 1),
            ms(10, 100.0, 2),
        ));
        by_theta.push((t, col(4).into_iter().zip(col(8)).collect::<Vec<_>>()));
    }
    let crit = gbm2d::analysis::fit::critical_angle(
        &thetas,
        &means.iter().map(|m| m.0).collect::<Vec<_>>(),
    );
    let per_replica: Vec<String> = replicas
        .iter()
        .map(|r| {
            let mut pts: Vec<(f64, f64)> = rows
                .iter()
                .filter(|f| f[1].parse::<u32>().ok() == Some(*r))
                .filter_map(|f| Some((f[3].parse().ok()?, f[4].parse().ok()?)))
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            let (t, u): (Vec<f64>, Vec<f64>) = pts.into_iter().unzip();
            let c = gbm2d::analysis::fit::critical_angle(&t, &u);
            format!("r{r}: {}", c.map_or("—".into(), |c| format!("{c:.1}°")))
        })
        .collect();
    let (kmin, &(mmin, sdmin)) = means
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.0.total_cmp(&b.1.0))
        .context("empty sweep")?;
    let n = replicas.len().max(1) as f64;
    let ends = [0, means.len() - 1];
    let lower_end = *ends
        .iter()
        .min_by(|&&a, &&b| means[a].0.total_cmp(&means[b].0))
        .unwrap_or(&0);
    let (me, sde) = means[lower_end];
    let se = ((sdmin * sdmin + sde * sde) / n).sqrt();
    md.push_str(&format!(
        "\nMean curve: lowest mean UCS {mmin:.1} MPa at θ = {}°; critical angle (local quadratic through the minimum of the means) {}; per replica: {}.\n",
        thetas[kmin],
        crit.map_or("—".into(), |c| format!("{c:.1}°")),
        per_replica.join(", ")
    ));
    if kmin != 0 && kmin + 1 != means.len() {
        md.push_str(&format!(
            "Interior minimum: {mmin:.1} MPa against {me:.1} MPa at θ = {}° (the lower end): difference {:.1} MPa, standard error of the difference {se:.1} MPa ({:.1} SE).\n",
            thetas[lower_end],
            me - mmin,
            (me - mmin) / se.max(1e-12)
        ));
    } else {
        md.push_str("The lowest mean is at an end of the swept range: no interior minimum.\n");
    }
    if let Some(path) = args.get(3) {
        let b = csv_rows(path)?;
        for r in &replicas {
            let tests: Vec<gbm2d::protocol::biaxial::BiaxialSummary> = b
                .iter()
                .filter(|f| f[1].parse::<u32>().ok() == Some(*r))
                .filter_map(|f| {
                    Some(gbm2d::protocol::biaxial::BiaxialSummary {
                        confining_stress: f[2].parse::<f64>().ok()? * 1e6,
                        peak_axial_stress: f[3].parse::<f64>().ok()? * 1e6,
                        peak_strain: f[5].parse().ok()?,
                        stop: if f[4] == "true" {
                            gbm2d::protocol::platens::StopReason::PostPeak
                        } else {
                            gbm2d::protocol::platens::StopReason::StrainLimit
                        },
                        steps: f[6].parse().ok()?,
                    })
                })
                .collect();
            if tests.is_empty() {
                continue;
            }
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
    std::fs::write(out.join("sweep.svg"), sweep_figure(&args[1], &by_theta))?;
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
        _ => anyhow::bail!("usage: factorial run … | factorial summarize … (see the file's doc)"),
    }
}
