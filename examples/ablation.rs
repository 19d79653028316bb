//! Ablation of the calibrated isotropic model: from the study's calibrated state, one ingredient
//! changed at a time, each row run on several replicas (independent tessellation, packing and
//! installation draws), reporting UCS, σt, UCS/σt, E, ν and the crack mix at the UCS stop.
//! Needs the study's calibrate entry in the cache (`gbm2d --cache-dir CACHE run STUDY` first);
//! the replicas' specimens are computed into the same cache.
//!
//! `cargo run --release --example ablation -- CACHE_DIR [STUDY_FILE] [REPLICAS] [ROW ...]`
//!
//! Prints one CSV line per (row, replica), then a Markdown table of means ± sd over replicas
//! (sample sd, n − 1), and writes both plus a figure (per row: UCS/σt and the shear-crack share,
//! bars with ± 1 sd whiskers) to `ablation.csv`, `ablation.md` and `ablation.svg` in the
//! folder named by `GBM2D_ABLATION_OUT` (default: the working directory). With
//! `GBM2D_ABLATION_BIAXIAL=1` each row also runs the study's biaxial tests on replica 0 and reports
//! the friction angle of their envelope (post-peak tests only). With `GBM2D_ABLATION_RESUME=FILE`
//! (an `ablation.csv` of an earlier, interrupted run) the (row, replica) pairs it holds are read
//! back instead of recomputed.

#[path = "common/assembled.rs"]
mod assembled;

use anyhow::Context as _;
use assembled::specimen;
use gbm2d::calibration::Calibrated;
use gbm2d::config::Study;
use gbm2d::contact::assignment::MaterialTable;
use gbm2d::contact::{LawKind, Mode};
use gbm2d::packing::AssembledSpecimen;
use gbm2d::pipeline::{Options, Runner};
use gbm2d::protocol::{Rig, biaxial, brazilian, uniaxial};

/// One ingredient changed from the calibrated state.
#[derive(Clone, Copy)]
enum Row {
    Calibrated,
    Slit(f64),
    CohesionTimes(f64),
    BoundaryTimes(f64),
    Gapped(f64, f64),
    InstallationGap(f64),
    RadiusMultiplier(f64),
    PointContacts,
    Damping(f64),
    RadiusMin(f64),
}

impl Row {
    fn name(self) -> String {
        match self {
            Row::Calibrated => "calibrated".into(),
            Row::Slit(v) => format!("slit fraction {v}"),
            Row::CohesionTimes(v) => format!("c/σc ×{v} (FJ and SJ)"),
            Row::BoundaryTimes(v) => format!("grain-boundary σc and c ×{v}"),
            Row::Gapped(f, g) => format!("gapped fraction {f} (g0 = {g}·R)"),
            Row::InstallationGap(v) => format!("installation gap ratio {v}"),
            Row::RadiusMultiplier(v) => format!("λ = {v}"),
            Row::PointContacts => "broken FJ = point contact".into(),
            Row::Damping(v) => format!("local damping {v}"),
            Row::RadiusMin(v) => format!("R_min = {v} mm"),
        }
    }

    fn parse(s: &str) -> anyhow::Result<Row> {
        let (k, v) = s.split_once('=').unwrap_or((s, ""));
        let num = |x: &str| {
            x.parse::<f64>()
                .with_context(|| format!("row {s:?}: bad number"))
        };
        Ok(match k {
            "calibrated" => Row::Calibrated,
            "slit" => Row::Slit(num(v)?),
            "cohesion" => Row::CohesionTimes(num(v)?),
            "boundary" => Row::BoundaryTimes(num(v)?),
            "gapped" => {
                let (f, g) = v.split_once(',').context("gapped=FRACTION,GAP_RATIO")?;
                Row::Gapped(num(f)?, num(g)?)
            }
            "gap" => Row::InstallationGap(num(v)?),
            "lambda" => Row::RadiusMultiplier(num(v)?),
            "point" => Row::PointContacts,
            "damping" => Row::Damping(num(v)?),
            "rmin" => Row::RadiusMin(num(v)?),
            _ => anyhow::bail!("unknown row {s:?}"),
        })
    }

    /// The study whose specimens the row uses (assembly-level ingredients change it).
    fn study(self, base: &Study) -> Study {
        let mut s = base.clone();
        match self {
            Row::InstallationGap(v) => s.particles.installation_gap_ratio = v,
            Row::RadiusMin(v) => s.particles.radius_min = v * 1e-3,
            _ => {}
        }
        s
    }

    fn table(self, t: &mut MaterialTable) {
        match self {
            Row::Slit(v) => t.installation.iter_mut().for_each(|i| {
                i.slit_fraction = v;
            }),
            Row::CohesionTimes(v) => {
                for g in t.minerals.iter_mut().chain(t.boundaries.iter_mut()) {
                    g.cohesion *= v;
                }
            }
            Row::BoundaryTimes(v) => {
                for g in t.boundaries.iter_mut() {
                    g.tensile *= v;
                    g.cohesion *= v;
                }
            }
            Row::Gapped(f, g) => t.installation.iter_mut().for_each(|i| {
                i.gapped_fraction = f;
                i.initial_gap_ratio = g;
                i.slit_fraction = i.slit_fraction.min(1.0 - f);
            }),
            Row::RadiusMultiplier(v) => t
                .installation
                .iter_mut()
                .for_each(|i| i.radius_multiplier = v),
            Row::PointContacts => t.point_contacts_when_broken = true,
            _ => {}
        }
    }
}

struct Measured {
    ucs: f64,
    tensile: f64,
    young: f64,
    poisson: f64,
    shear_share: f64,
    intra_share: f64,
    balls: usize,
    flat_joint_share: f64,
    balls_per_grain: f64,
    wall: f64,
}

/// φ [deg] of the biaxial envelope of replica 0, or why there is none.
fn friction_angle(
    spec: &AssembledSpecimen,
    table: &MaterialTable,
    loading: &gbm2d::config::Loading,
    study: &Study,
) -> anyhow::Result<String> {
    let bar = indicatif::ProgressBar::hidden();
    let mut tests = Vec::new();
    for &s3 in &study.confining_stresses {
        let rig = Rig::of(study, table, &bar).with_loading(loading);
        let (_, t) = biaxial::run(spec, &rig, s3)?;
        tests.push(t);
    }
    let peaked = tests
        .iter()
        .filter(|t| t.stop == gbm2d::protocol::StopReason::PostPeak)
        .count();
    Ok(match biaxial::envelope(&tests) {
        Some((phi, _, fit)) => format!(
            "{:.1}° ({peaked} of {} tests post-peak, r² {:.3})",
            phi.to_degrees(),
            tests.len(),
            fit.r2
        ),
        None => format!("none ({peaked} of {} tests post-peak)", tests.len()),
    })
}

/// One bar panel: its axis title, per row (label, (mean, sd)), and an optional reference line.
type Panel<'a> = (&'a str, &'a [(String, (f64, f64))], Option<f64>);

/// Two horizontal bar panels sharing the row labels: per row a bar at the mean, a ± sd whisker,
/// and a dashed reference line.
fn bars(title: &str, panels: [Panel; 2]) -> String {
    let esc = |t: &str| t.replace('&', "&amp;").replace('<', "&lt;");
    let rows = panels[0].1.len();
    let (label_w, panel_w, row_h, top) = (300.0, 330.0, 24.0, 70.0);
    let width = label_w + 2.0 * (panel_w + 40.0);
    let bottom = top + row_h * rows as f64;
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width:.0}\" height=\"{:.0}\" font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"10\" y=\"24\" font-size=\"15\">{}</text>\n",
        bottom + 40.0,
        esc(title)
    );
    for (k, (name, _)) in panels[0].1.iter().enumerate() {
        s.push_str(&format!(
            "<text x=\"{:.0}\" y=\"{:.1}\" font-size=\"12\" text-anchor=\"end\">{}</text>\n",
            label_w - 8.0,
            top + row_h * (k as f64 + 0.7),
            esc(name)
        ));
    }
    for (p, (axis, data, reference)) in panels.iter().enumerate() {
        let x0 = label_w + p as f64 * (panel_w + 40.0);
        let max = data
            .iter()
            .map(|(_, (m, sd))| m + sd)
            .chain(*reference)
            .fold(1e-9, f64::max)
            * 1.05;
        let x = |v: f64| x0 + panel_w * (v / max).clamp(0.0, 1.0);
        s.push_str(&format!(
            "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"12\" text-anchor=\"middle\">{}</text>\n<line x1=\"{x0:.1}\" y1=\"{:.1}\" x2=\"{x0:.1}\" y2=\"{bottom:.1}\" stroke=\"black\"/>\n",
            x0 + 0.5 * panel_w,
            top - 14.0,
            esc(axis),
            top - 4.0
        ));
        for (k, (_, (mean, sd))) in data.iter().enumerate() {
            let y = top + row_h * k as f64;
            let mid = y + 0.5 * row_h;
            s.push_str(&format!(
                "<rect x=\"{x0:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"#0072b2\" opacity=\"0.75\"/>\n<line x1=\"{:.1}\" y1=\"{mid:.1}\" x2=\"{:.1}\" y2=\"{mid:.1}\" stroke=\"black\"/>\n<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"11\">{mean:.1}</text>\n",
                y + 4.0,
                x(*mean) - x0,
                row_h - 8.0,
                x(mean - sd),
                x(mean + sd),
                x(mean + sd) + 4.0,
                y + 0.7 * row_h
            ));
        }
        for t in 0..=5 {
            let v = max * f64::from(t) / 5.0;
            s.push_str(&format!(
                "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"10\" text-anchor=\"middle\">{v:.0}</text>\n",
                x(v),
                bottom + 16.0
            ));
        }
        if let Some(r) = reference {
            s.push_str(&format!(
                "<line x1=\"{0:.1}\" y1=\"{1:.1}\" x2=\"{0:.1}\" y2=\"{bottom:.1}\" stroke=\"#d55e00\" stroke-dasharray=\"5,4\"/>\n",
                x(*r),
                top - 4.0
            ));
        }
    }
    s.push_str("</svg>\n");
    s
}

/// A `Measured` back from one CSV line of an earlier run.
fn parse_line(line: &str) -> anyhow::Result<Measured> {
    let f: Vec<&str> = line.trim_end().rsplitn(12, ',').collect();
    anyhow::ensure!(f.len() == 12, "resume: bad line {line:?}");
    // rsplitn gives the fields from the last: wall, balls per grain, FJ share, balls, intra,
    // shear, ν, E, UCS/σt, σt, UCS, then "row,replica".
    let num = |k: usize| -> anyhow::Result<f64> { Ok(f[k].parse::<f64>()?) };
    Ok(Measured {
        ucs: num(10)?,
        tensile: num(9)?,
        young: num(7)?,
        poisson: num(6)?,
        shear_share: num(5)?,
        intra_share: num(4)?,
        balls: f[3].parse()?,
        flat_joint_share: num(2)?,
        balls_per_grain: num(1)?,
        wall: num(0)?,
    })
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: ablation CACHE_DIR [STUDY] [REPLICAS] [ROW ...]";
    let cache_dir = std::path::PathBuf::from(args.first().context(usage)?);
    let study = match args.get(1) {
        Some(p) => Study::load(std::path::Path::new(p))?,
        None => Study::quick(),
    };
    let replicas: u32 = args.get(2).map(|r| r.parse()).transpose()?.unwrap_or(3);
    let rows: Vec<Row> = if args.len() > 3 {
        args[3..]
            .iter()
            .map(|a| Row::parse(a))
            .collect::<anyhow::Result<_>>()?
    } else {
        [
            "calibrated",
            "slit=0",
            "slit=0.2",
            "slit=0.4",
            "cohesion=0.5",
            "cohesion=2",
            "gapped=0.2,0.05",
            "gap=0.3",
            "lambda=0.7",
            "point",
            "damping=0.7",
        ]
        .iter()
        .map(|a| Row::parse(a))
        .collect::<anyhow::Result<_>>()?
    };
    let opts = Options {
        cache_dir: cache_dir.clone(),
        out_root: cache_dir.join("ablation-out"),
        force: vec![],
        quiet: true,
        cost_limit_core_hours: None,
    };
    // (row name, replica, CSV line) of an earlier run.
    let resumed: Vec<(String, u32, String)> = match std::env::var("GBM2D_ABLATION_RESUME") {
        Ok(path) => std::fs::read_to_string(&path)
            .with_context(|| format!("cannot read {path}"))?
            .lines()
            .skip(1)
            .filter_map(|l| {
                let f: Vec<&str> = l.rsplitn(13, ',').collect();
                (f.len() == 13)
                    .then(|| Some((f[12].to_string(), f[11].parse().ok()?, format!("{l}\n"))))
                    .flatten()
            })
            .collect(),
        Err(_) => Vec::new(),
    };
    let cal_dir = Runner::new(&study, &opts).run_with_upstream("calibrate")?;
    let calibrated: Calibrated =
        serde_json::from_slice(&std::fs::read(cal_dir.join("calibrated.json"))?)?;
    let mut csv = String::from(
        "row,replica,ucs_mpa,tensile_mpa,ucs_over_tensile,young_gpa,poisson,shear_share,intra_share,balls,flat_joint_share,balls_per_grain,wall_s\n",
    );
    print!("{csv}");
    let mut summary = Vec::new();
    for row in rows {
        let mut s = row.study(&study);
        s.replicas = replicas;
        let mut loading = s.loading;
        if let Row::Damping(v) = row {
            loading.local_damping = v;
        }
        let mut table = calibrated.table.clone();
        row.table(&mut table);
        let mut results = Vec::new();
        for r in 0..replicas {
            if let Some(m) = resumed.iter().find(|(n, k, _)| *n == row.name() && *k == r) {
                let line = &m.2;
                print!("{line}");
                csv.push_str(line);
                results.push(parse_line(line)?);
                continue;
            }
            let (ucs_spec, braz_spec) = (
                specimen(&s, &opts, "ucs", r)?,
                specimen(&s, &opts, "brazilian", r)?,
            );
            let t = std::time::Instant::now();
            let bar = indicatif::ProgressBar::hidden();
            let rig = Rig::of(&s, &table, &bar).with_loading(&loading);
            let (run, u, _) = uniaxial::run(&ucs_spec, &rig, 0)?;
            let (_, b) = brazilian::run(&braz_spec, &rig)?;
            let cracks = &run.cracks[..u.cracks_at_stop.min(run.cracks.len())];
            let share = |f: &dyn Fn(&gbm2d::record::BreakEvent) -> bool| {
                cracks.iter().filter(|c| f(c)).count() as f64 / cracks.len().max(1) as f64
            };
            let m = Measured {
                ucs: u.peak_stress * 1e-6,
                tensile: b.tensile_strength * 1e-6,
                young: u.young_modulus * 1e-9,
                poisson: u.poisson_ratio,
                shear_share: share(&|c| c.mode == Mode::Shear),
                intra_share: share(&|c| c.law == LawKind::FlatJoint),
                balls: ucs_spec.stats.balls,
                flat_joint_share: ucs_spec.stats.flat_joints as f64
                    / (ucs_spec.stats.flat_joints + ucs_spec.stats.smooth_joints).max(1) as f64,
                balls_per_grain: {
                    let mut g = ucs_spec.grain.clone();
                    g.sort_unstable();
                    g.dedup();
                    ucs_spec.stats.balls as f64 / g.len().max(1) as f64
                },
                wall: t.elapsed().as_secs_f64(),
            };
            let line = format!(
                "{},{r},{:.2},{:.3},{:.2},{:.2},{:.3},{:.3},{:.3},{},{:.3},{:.1},{:.0}\n",
                row.name(),
                m.ucs,
                m.tensile,
                m.ucs / m.tensile,
                m.young,
                m.poisson,
                m.shear_share,
                m.intra_share,
                m.balls,
                m.flat_joint_share,
                m.balls_per_grain,
                m.wall
            );
            print!("{line}");
            csv.push_str(&line);
            results.push(m);
        }
        let phi = if std::env::var("GBM2D_ABLATION_BIAXIAL").is_ok_and(|v| v == "1") {
            let spec = specimen(&s, &opts, "ucs", 0)?;
            let phi = friction_angle(&spec, &table, &loading, &s)?;
            println!("{},biaxial friction angle,{phi}", row.name());
            phi
        } else {
            "not run".to_string()
        };
        summary.push((row.name(), results, phi));
    }
    let mut md = String::from(
        "| ingredient changed | UCS (MPa) | σt (MPa) | UCS/σt | E (GPa) | ν | shear cracks (%) | intra-granular (%) | FJ bonds (%) | balls per grain | wall (s) | biaxial φ (replica 0) |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    let (mut ratio_bars, mut shear_bars) = (Vec::new(), Vec::new());
    for (name, rs, phi) in &summary {
        let stat = |f: &dyn Fn(&Measured) -> f64| {
            let v: Vec<f64> = rs.iter().map(f).collect();
            let n = v.len() as f64;
            let mean = v.iter().sum::<f64>() / n;
            let sd =
                (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0)).sqrt();
            (mean, sd)
        };
        let cell = |f: &dyn Fn(&Measured) -> f64, digits: usize| {
            let (mean, sd) = stat(f);
            format!("{mean:.digits$} ± {sd:.digits$}")
        };
        md.push_str(&format!(
            "| {name} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {phi} |\n",
            cell(&|m| m.ucs, 1),
            cell(&|m| m.tensile, 2),
            cell(&|m| m.ucs / m.tensile, 1),
            cell(&|m| m.young, 1),
            cell(&|m| m.poisson, 3),
            cell(&|m| 100.0 * m.shear_share, 1),
            cell(&|m| 100.0 * m.intra_share, 1),
            cell(&|m| 100.0 * m.flat_joint_share, 1),
            cell(&|m| m.balls_per_grain, 1),
            cell(&|m| m.wall, 0),
        ));
        ratio_bars.push((name.clone(), stat(&|m| m.ucs / m.tensile)));
        shear_bars.push((name.clone(), stat(&|m| 100.0 * m.shear_share)));
    }
    println!("\n{md}");
    let svg = bars(
        &format!(
            "Ablation of the calibrated {} model: one ingredient changed at a time, {replicas} replicas (mean ± 1 sd)",
            study.name
        ),
        [
            ("UCS/σt (-); dashed: Table 2, 27", &ratio_bars, Some(27.0)),
            (
                "shear cracks at the UCS stop (%); dashed: 10 %",
                &shear_bars,
                Some(10.0),
            ),
        ],
    );
    let out = std::path::PathBuf::from(
        std::env::var("GBM2D_ABLATION_OUT").unwrap_or_else(|_| ".".into()),
    );
    std::fs::create_dir_all(&out)?;
    std::fs::write(out.join("ablation.csv"), csv)?;
    std::fs::write(out.join("ablation.md"), md)?;
    std::fs::write(out.join("ablation.svg"), svg)?;
    Ok(())
}
