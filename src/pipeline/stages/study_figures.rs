//! Figures of the orientation study (issue 6): Figs 12–20 and 22–24 from the fit, the UCS
//! histories, the crack catalogs and the classifications.

use super::figures::Params;
use crate::analysis::classify::Classification;
use crate::analysis::sweep::FitResult;
use crate::calibration::Calibrated;
use crate::error::Result;
use crate::geometry::Point;
use crate::geometry::mtm::Grain;
use crate::geometry::polygon::rectangle;
use crate::pipeline::cache::Outputs;
use crate::pipeline::stage::{Context, StageKind};
use crate::pipeline::{Case, SpecimenKind};
use crate::plot::curves::{Chart, Series, figure, palette};
use crate::plot::maps::{self, Legend, Panel};
use crate::plot::rose::{self, RosePanel};
use crate::protocol::parse_history;
use crate::record::BreakEvent;
use crate::units::to_mpa;

/// Clipped grain polygons with their minerals.
type MineralPolygons = Vec<(u8, Vec<Point>)>;

/// Add the study figures to `out`.
pub fn add(study: &Params, ctx: &Context, out: &mut Outputs) -> Result<()> {
    let fit: FitResult = ctx.read_json(ctx.input(StageKind::Fit)?, "fit.json")?;
    out.insert(
        "table_sweep.csv".into(),
        ctx.read(ctx.input(StageKind::Fit)?, "sweep.csv")?,
    );
    out.insert(
        "table_sweep.parquet".into(),
        ctx.read(ctx.input(StageKind::Fit)?, "sweep.parquet")?,
    );
    let rmax = study.sweep.largest_aspect_ratio();

    // Fig 12: (a) UCS vs θ per R, (b) UCS vs R per θ; error bars ± 1 sd over replicas.
    let a: Vec<Series> = fit
        .per_aspect_ratio
        .iter()
        .enumerate()
        .map(|(k, p)| Series {
            errors: Some(p.ucs_sd.iter().map(|v| to_mpa(*v)).collect()),
            ..Series::marked(
                format!("R = {}", p.aspect_ratio),
                p.orientations_deg
                    .iter()
                    .zip(&p.ucs_mean)
                    .map(|(t, u)| (*t, to_mpa(*u)))
                    .collect(),
                palette(k),
            )
        })
        .collect();
    let mut thetas: Vec<f64> = fit.cases.iter().map(|c| c.orientation_deg).collect();
    thetas.sort_by(f64::total_cmp);
    thetas.dedup();
    let b: Vec<Series> = thetas
        .iter()
        .enumerate()
        .map(|(k, &t)| {
            let pts: Vec<(f64, f64, f64)> = fit
                .per_aspect_ratio
                .iter()
                .filter_map(|p| {
                    p.orientations_deg
                        .iter()
                        .position(|&x| x == t)
                        .map(|i| (p.aspect_ratio, to_mpa(p.ucs_mean[i]), to_mpa(p.ucs_sd[i])))
                })
                .collect();
            Series {
                errors: Some(pts.iter().map(|p| p.2).collect()),
                ..Series::marked(
                    format!("θ = {t}°"),
                    pts.iter().map(|p| (p.0, p.1)).collect(),
                    palette(k),
                )
            }
        })
        .collect();
    // The isotropic reference: the calibrated R = 1 specimen's UCS (replica 0).
    let iso: Calibrated = ctx.read_json(ctx.input(StageKind::Calibrate)?, "calibrated.json")?;
    let iso_ucs = to_mpa(iso.ucs.peak_stress);
    let reference = |x: (f64, f64)| {
        Series::dashed(
            format!("R = 1 (isotropic, calibration): {iso_ucs:.1} MPa"),
            vec![(x.0, iso_ucs), (x.1, iso_ucs)],
            palette(6),
        )
    };
    let mut a = a;
    a.push(reference((
        thetas.first().copied().unwrap_or(0.0),
        thetas.last().copied().unwrap_or(90.0),
    )));
    let mut aspect_ratios: Vec<f64> = fit
        .per_aspect_ratio
        .iter()
        .map(|p| p.aspect_ratio)
        .collect();
    aspect_ratios.insert(0, 1.0);
    let mut b = b;
    for s in &mut b {
        s.points.insert(0, (1.0, iso_ucs));
        if let Some(e) = &mut s.errors {
            e.insert(0, 0.0);
        }
    }
    let charts = vec![
        Chart {
            title: "(a) UCS vs grain orientation".into(),
            x_label: "θ (°)".into(),
            y_label: "UCS (MPa)".into(),
            series: a,
            x_ticks: Some(thetas.clone()),
            ..Chart::default()
        },
        Chart {
            title: "(b) UCS vs aspect ratio (R = 1: the calibration specimen)".into(),
            x_label: "aspect ratio R (-)".into(),
            y_label: "UCS (MPa)".into(),
            series: b,
            x_ticks: Some(aspect_ratios),
            ..Chart::default()
        },
    ];
    out.insert(
        "fig12_ucs_vs_orientation_and_aspect_ratio.svg".into(),
        figure(
            &match fit.cases.iter().map(|c| c.replica + 1).max().unwrap_or(1) {
                1 => "Fig 12: UCS (one replica: no error bars)".to_string(),
                n => format!("Fig 12: UCS (mean ± 1 sd over {n} replicas)"),
            },
            &charts,
            2,
            560,
            420,
        )?
        .into_bytes(),
    );

    // Fig 13: stress–strain curves, one panel per aspect ratio.
    let mut panels = Vec::new();
    for &r in &study.sweep.aspect_ratios {
        let mut series = Vec::new();
        for (k, &t) in study.sweep.orientations_deg.iter().enumerate() {
            let c = Case {
                aspect_ratio: r,
                orientation_deg: t,
            };
            if let Some(i) = ctx.select(StageKind::Ucs, Some(c), Some(SpecimenKind::Ucs), Some(0)) {
                let h = parse_history(&ctx.read(i, "history.csv")?);
                series.push(Series::line(
                    format!("θ = {t}°"),
                    h.iter().map(|p| (100.0 * p.0, to_mpa(p.2))).collect(),
                    palette(k),
                ));
            }
        }
        panels.push(Chart {
            title: format!("R = {r}"),
            x_label: "axial strain (%)".into(),
            y_label: "axial stress (MPa)".into(),
            series,
            band: None,
            ..Chart::default()
        });
    }
    out.insert(
        "fig13_stress_strain_per_aspect_ratio.svg".into(),
        figure(
            "Fig 13: stress–strain curves for every aspect ratio",
            &panels,
            2,
            520,
            400,
        )?
        .into_bytes(),
    );

    // Fig 14: UCS vs θ over 0–30° with the critical angle marked.
    let mut series = Vec::new();
    for (k, p) in fit.per_aspect_ratio.iter().enumerate() {
        let pts: Vec<(f64, f64)> = p
            .orientations_deg
            .iter()
            .zip(&p.ucs_mean)
            .filter(|(t, _)| **t <= 30.0)
            .map(|(t, u)| (*t, to_mpa(*u)))
            .collect();
        let (lo, hi) = pts.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
            (a.0.min(p.1), a.1.max(p.1))
        });
        series.push(Series::marked(
            format!("R = {}", p.aspect_ratio),
            pts,
            palette(k),
        ));
        if let Some(c) = p.critical_angle_deg.filter(|c| *c <= 30.0) {
            // Where the sampled minimum sits says how far the quadratic had to reach.
            let (t_min, _) = p
                .orientations_deg
                .iter()
                .zip(&p.ucs_mean)
                .fold((f64::NAN, f64::INFINITY), |m, (t, u)| {
                    if *u < m.1 { (*t, *u) } else { m }
                });
            let first = p.orientations_deg.first() == Some(&t_min);
            let last = p.orientations_deg.last() == Some(&t_min);
            let edge = if first || last {
                ", at the end of the sampled range"
            } else {
                ""
            };
            series.push(Series::dashed(
                format!(
                    "R = {}: quadratic minimum {c:.1}° (sampled minimum θ = {t_min}°{edge})",
                    p.aspect_ratio
                ),
                vec![(c, lo), (c, hi)],
                palette(k),
            ));
        }
    }
    out.insert(
        "fig14_ucs_0_to_30_deg.svg".into(),
        figure(
            "Fig 14: UCS for θ in 0–30° and the critical angle",
            &[Chart {
                title: "".into(),
                x_label: "θ (°)".into(),
                y_label: "UCS (MPa)".into(),
                x_ticks: Some(thetas.iter().copied().filter(|t| *t <= 30.0).collect()),
                series,
                ..Chart::default()
            }],
            1,
            640,
            440,
        )?
        .into_bytes(),
    );

    // Figs 15 and 16: crack counts and shares vs θ (replica 0, largest R, at the stop).
    let rows: Vec<(f64, &Classification)> = {
        let mut v: Vec<(f64, &Classification)> = fit
            .cases
            .iter()
            .filter(|c| c.aspect_ratio == rmax && c.replica == 0)
            .map(|c| (c.orientation_deg, &c.classification))
            .collect();
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        v
    };
    let pts = |f: &dyn Fn(&Classification) -> f64| {
        rows.iter().map(|(t, c)| (*t, f(c))).collect::<Vec<_>>()
    };
    let counts = Chart {
        title: format!("R = {rmax}"),
        x_label: "θ (°)".into(),
        x_ticks: Some(thetas.clone()),
        y_label: "cracks at the stop (-)".into(),
        band: None,
        series: vec![
            Series::marked("tension", pts(&|c| c.at_stop.tension() as f64), palette(0)),
            Series::marked("shear", pts(&|c| c.at_stop.shear() as f64), palette(1)),
            Series::marked("total", pts(&|c| c.at_stop.total() as f64), palette(6)),
        ],
        ..Chart::default()
    };
    out.insert(
        "fig15_crack_counts.svg".into(),
        figure(
            "Fig 15: crack counts vs grain orientation",
            &[counts],
            1,
            640,
            440,
        )?
        .into_bytes(),
    );
    let shares = Chart {
        title: format!("R = {rmax} (no point where a share is 0/0)"),
        x_label: "θ (°)".into(),
        x_ticks: Some(thetas.clone()),
        y_label: "share (%)".into(),
        band: None,
        series: vec![
            Series::marked(
                "intra-granular / all",
                pts(&|c| 100.0 * c.at_stop.intra_share()),
                palette(0),
            ),
            Series::marked(
                "inter-granular / all",
                pts(&|c| 100.0 * (1.0 - c.at_stop.intra_share())),
                palette(1),
            ),
            Series::marked(
                "intra-granular shear / all shear",
                pts(&|c| 100.0 * c.at_stop.intra_share_of_shear()),
                palette(2),
            ),
            Series::marked(
                "intra-granular tension / all tension",
                pts(&|c| 100.0 * c.at_stop.intra_share_of_tension()),
                palette(3),
            ),
        ],
        ..Chart::default()
    };
    out.insert(
        "fig16_intra_inter_shares.svg".into(),
        figure(
            "Fig 16: intra- vs inter-granular cracks",
            &[shares],
            1,
            640,
            440,
        )?
        .into_bytes(),
    );

    // Fig 17: rose diagrams.
    let mut rose_panels = Vec::new();
    // Every tested orientation (the paper shows 0, 10, 45, 60 and 90°).
    for (t, c) in &rows {
        let dom = c
            .dominant_deg
            .map(|d| format!(", dominant {d:.0}°"))
            .unwrap_or_default();
        rose_panels.push(RosePanel {
            title: format!("θ = {t}°{dom}"),
            roses: vec![
                ("intra tension", &c.roses.intra_tension, palette(0)),
                ("intra shear", &c.roses.intra_shear, palette(2)),
                ("inter tension", &c.roses.inter_tension, palette(1)),
                ("inter shear", &c.roses.inter_shear, palette(3)),
            ],
        });
    }
    out.insert("fig17_crack_rose_diagrams.svg".into(), rose::figure(&format!("Fig 17: crack orientation (R = {rmax}, at the stop; 0° = x axis, 90° = loading axis)"), &rose_panels, rose_panels.len().min(5), 320)?.into_bytes());

    // Figs 18–20: failure pattern, crack density and crystal-scale close-ups (replica 0, largest R).
    let sp = &study.specimen;
    let window = (
        -0.5 * sp.ucs_width,
        0.5 * sp.ucs_width,
        -0.5 * sp.ucs_height,
        0.5 * sp.ucs_height,
    );
    let names: Vec<String> = study.minerals.iter().map(|m| m.name.clone()).collect();
    let mut fig18 = Vec::new();
    let mut fig19 = Vec::new();
    let mut fig20 = Vec::new();
    let region = rectangle(sp.ucs_width, sp.ucs_height);
    let mut grain_sets: Vec<(f64, MineralPolygons)> = Vec::new();
    // One shading scale for every panel of Fig 19: the densest cell of any case.
    let density_max = rows
        .iter()
        .flat_map(|(_, c)| c.density.2.iter().copied())
        .max()
        .unwrap_or(0)
        .max(1) as f64;
    for &t in &study.sweep.orientations_deg {
        let c = Case {
            aspect_ratio: rmax,
            orientation_deg: t,
        };
        let Some(u) = ctx.select(StageKind::Ucs, Some(c), Some(SpecimenKind::Ucs), Some(0)) else {
            continue;
        };
        let cracks: Vec<BreakEvent> = ctx.read_json(u, "cracks.json")?;
        let segs: Vec<(Point, Point, bool)> = cracks
            .iter()
            .map(|k| {
                let (a, b) = k.segment();
                (a, b, k.law == crate::contact::LawKind::SmoothJoint)
            })
            .collect();
        fig18.push(Panel {
            title: format!("θ = {t}°: {} cracks", cracks.len()),
            window,
            segments: segs.clone(),
            outline: region.clone(),
            ..Panel::default()
        });
        if let Some(cl) = rows.iter().find(|(x, _)| *x == t).map(|r| r.1) {
            let (nx, ny, grid) = &cl.density;
            let (dx, dy) = (sp.ucs_width / *nx as f64, sp.ucs_height / *ny as f64);
            let shaded = (0..*ny)
                .flat_map(|j| (0..*nx).map(move |i| (i, j)))
                .map(|(i, j)| {
                    let (x0, y0) = (window.0 + i as f64 * dx, window.2 + j as f64 * dy);
                    (
                        vec![[x0, y0], [x0 + dx, y0], [x0 + dx, y0 + dy], [x0, y0 + dy]],
                        grid[j * nx + i] as f64 / density_max,
                    )
                })
                .collect();
            let most = grid.iter().copied().max().unwrap_or(0);
            fig19.push(Panel {
                title: format!("θ = {t}° (max {most} per cell)"),
                window,
                shaded,
                outline: region.clone(),
                ..Panel::default()
            });
        }
        if t == 30.0 || t == 60.0 {
            let tr = ctx.select(StageKind::Transform, Some(c), None, Some(0));
            if let Some(tr) = tr {
                let g: Vec<Grain> = ctx.read_json(tr, "grains.json")?;
                let clipped = crate::geometry::mtm::clip_all(&g, &region)
                    .into_iter()
                    .map(|(k, p)| (g[k].mineral, p))
                    .collect();
                grain_sets.push((t, clipped));
                fig20.push((t, segs));
            }
        }
    }
    let legend = Legend {
        minerals: &[],
        contacts: true,
        shading: None,
    };
    out.insert(
        "fig18_failure_patterns.svg".into(),
        maps::figure(
            &format!("Fig 18: cracks at the stop (R = {rmax}; black intra-, red inter-granular)"),
            &fig18,
            fig18.len().clamp(1, 3),
            &legend,
        )?
        .into_bytes(),
    );
    out.insert(
        "fig19_crack_density.svg".into(),
        maps::figure(
            &format!("Fig 19: crack density at the stop (R = {rmax})"),
            &fig19,
            fig19.len().clamp(1, 3),
            &Legend {
                minerals: &[],
                contacts: false,
                shading: Some((density_max, "cracks per cell")),
            },
        )?
        .into_bytes(),
    );
    let zoom = (
        -0.2 * sp.ucs_width,
        0.2 * sp.ucs_width,
        -0.2 * sp.ucs_width,
        0.2 * sp.ucs_width,
    );
    let fig20_panels: Vec<Panel> = fig20
        .iter()
        .zip(&grain_sets)
        .map(|((t, segs), (_, grains))| Panel {
            title: format!("θ = {t}°, central {:.0} mm", 0.4 * sp.ucs_width * 1e3),
            window: zoom,
            polygons: grains.iter().map(|(m, p)| (*m, p.as_slice())).collect(),
            segments: segs
                .iter()
                .filter(|s| s.0[0].abs() < zoom.1 && s.0[1].abs() < zoom.3)
                .copied()
                .collect(),
            ..Panel::default()
        })
        .collect();
    if !fig20_panels.is_empty() {
        out.insert(
            "fig20_crystal_scale_failure.svg".into(),
            maps::figure(
                &format!("Fig 20: crystal-scale failure (R = {rmax})"),
                &fig20_panels,
                2,
                &Legend {
                    minerals: &names,
                    contacts: true,
                    shading: None,
                },
            )?
            .into_bytes(),
        );
    }

    // Fig 22: Mohr–Coulomb schematic with the failure plane at 45° − φ/2 from σ1.
    // The model's own φ from its biaxial envelope; the middle of the paper's 40–50° otherwise.
    let (phi_deg, source) = match fit.friction_angle_deg {
        Some(p) => (p, "model's φ (biaxial tests)"),
        None => (45.0, "φ = 45°, the paper's 40–50° (no biaxial tests)"),
    };
    let phi = phi_deg.to_radians();
    let (s1, s3) = (1.0, 0.0);
    let (c0, r0) = (0.5 * (s1 + s3), 0.5 * (s1 - s3));
    let circle: Vec<(f64, f64)> = (0..=90)
        .map(|k| {
            let a = std::f64::consts::PI * k as f64 / 90.0;
            (c0 + r0 * a.cos(), r0 * a.sin())
        })
        .collect();
    let tangent = (c0 - r0 * phi.sin(), r0 * phi.cos());
    let cohesion = tangent.1 - tangent.0 * phi.tan();
    let envelope = vec![
        (-0.2, cohesion - 0.2 * phi.tan()),
        (1.1, cohesion + 1.1 * phi.tan()),
    ];
    let mc = Chart {
        title: format!("{source}: φ = {phi_deg:.1}°"),
        x_label: "normal stress σ / σ1 (-)".into(),
        y_label: "shear stress τ / σ1 (-)".into(),
        band: None,
        equal_axes: true,
        series: vec![
            Series::line("Mohr circle, uniaxial compression", circle, palette(0)),
            Series::line(
                "Mohr–Coulomb envelope τ = c + σ tan φ",
                envelope,
                palette(1),
            ),
            Series::marked("failure point: 2α = 90° + φ", vec![tangent], palette(6)),
        ],
        ..Chart::default()
    };
    // (b) the specimen (width 1, height 2) under σ1 with the failure plane through its centre,
    // at α = 45° − φ/2 from the σ1 axis.
    let alpha = (45.0 - 0.5 * phi_deg).to_radians();
    let (px, py) = (0.9 * alpha.sin(), 0.9 * alpha.cos());
    let arrow = |y0: f64, dir: f64| {
        vec![
            (0.0, y0 + 0.45 * dir),
            (0.0, y0),
            (-0.08, y0 + 0.12 * dir),
            (0.0, y0),
            (0.08, y0 + 0.12 * dir),
        ]
    };
    let sketch = Chart {
        title: format!(
            "(b) failure plane at 45° − φ/2 = {:.1}° from σ1",
            45.0 - 0.5 * phi_deg
        ),
        x_label: "x / width (-)".into(),
        y_label: "y / width (-)".into(),
        series: vec![
            Series::line(
                "specimen",
                vec![
                    (-0.5, -1.0),
                    (0.5, -1.0),
                    (0.5, 1.0),
                    (-0.5, 1.0),
                    (-0.5, -1.0),
                ],
                palette(6),
            ),
            Series::line("failure plane", vec![(-px, -py), (px, py)], palette(1)),
            Series::line("σ1", arrow(1.0, 1.0), palette(0)),
            Series::line("", arrow(-1.0, -1.0), palette(0)),
        ],
        equal_axes: true,
        ..Chart::default()
    };
    let mc = Chart {
        title: format!("(a) {}", mc.title),
        ..mc
    };
    out.insert(
        "fig22_mohr_coulomb.svg".into(),
        figure(
            "Fig 22: Mohr–Coulomb failure plane under uniaxial compression",
            &[mc, sketch],
            2,
            600,
            460,
        )?
        .into_bytes(),
    );

    // Figs 23 and 24: critical angle and UCS extremes vs aspect ratio, with fits.
    let crit: Vec<(f64, f64)> = fit
        .per_aspect_ratio
        .iter()
        .filter_map(|p| p.critical_angle_deg.map(|c| (p.aspect_ratio, c)))
        .collect();
    let mut s23 = vec![Series {
        errors: Some(
            fit.per_aspect_ratio
                .iter()
                .filter(|p| p.critical_angle_deg.is_some())
                .map(|p| p.critical_angle_sd_deg.unwrap_or(0.0))
                .collect(),
        ),
        ..Series::marked("critical angle (local quadratic)", crit.clone(), palette(0))
    }];
    if let Some(q) = &fit.critical_angle_vs_r {
        let (lo, hi) = (
            crit.first().map(|p| p.0).unwrap_or(1.0),
            crit.last().map(|p| p.0).unwrap_or(2.0),
        );
        s23.push(Series::line(
            format!("quadratic fit, r² = {:.3}", q.r2),
            (0..=40)
                .map(|k| {
                    let x = lo + (hi - lo) * k as f64 / 40.0;
                    (x, q.eval(x))
                })
                .collect(),
            palette(1),
        ));
    }
    if let Some(phi) = fit.friction_angle_deg {
        // The model's own 45° − φ/2, which T7 compares against.
        let xs: Vec<f64> = fit
            .per_aspect_ratio
            .iter()
            .map(|p| p.aspect_ratio)
            .collect();
        let (lo, hi) = (
            xs.first().copied().unwrap_or(1.0),
            xs.last().copied().unwrap_or(2.0),
        );
        // A single aspect ratio still gets a visible line.
        let (lo, hi) = if hi - lo < 0.5 {
            (lo - 0.25, hi + 0.25)
        } else {
            (lo, hi)
        };
        let line = 45.0 - 0.5 * phi;
        s23.push(Series::dashed(
            format!("model: 45° − φ/2 = {line:.1}° (φ = {phi:.1}° from its biaxial tests)"),
            vec![(lo, line), (hi, line)],
            palette(2),
        ));
    }
    out.insert(
        "fig23_critical_angle_vs_aspect_ratio.svg".into(),
        figure(
            "Fig 23: critical angle vs aspect ratio",
            &[Chart {
                title: if fit.critical_angle_vs_r.is_none() {
                    "(a quadratic fit needs three aspect ratios)".into()
                } else {
                    "".into()
                },
                x_label: "aspect ratio R (-)".into(),
                y_label: "critical angle (°)".into(),
                series: s23,
                band: Some((20.0, 25.0, "paper: 45° − φ/2 for φ = 40–50°".into())),
                ..Chart::default()
            }],
            1,
            640,
            440,
        )?
        .into_bytes(),
    );
    let ext = |f: &dyn Fn(&crate::analysis::sweep::PerAspectRatio) -> f64| {
        fit.per_aspect_ratio
            .iter()
            .map(|p| (p.aspect_ratio, to_mpa(f(p))))
            .collect::<Vec<_>>()
    };
    let mut s24 = vec![
        Series::marked("max UCS", ext(&|p| p.ucs_max.0), palette(0)),
        Series::marked("min UCS", ext(&|p| p.ucs_min.0), palette(1)),
    ];
    for (label, f, k) in [
        ("max UCS", &fit.ucs_max_vs_r, 0),
        ("min UCS", &fit.ucs_min_vs_r, 1),
    ] {
        if let Some(l) = f {
            let xs = ext(&|p| p.aspect_ratio);
            let (lo, hi) = (
                xs.first().map(|p| p.0).unwrap_or(1.0),
                xs.last().map(|p| p.0).unwrap_or(2.0),
            );
            s24.push(Series::line(
                format!(
                    "{label} fit: slope {:.1} MPa per unit R, r² = {:.2}",
                    to_mpa(l.slope),
                    l.r2
                ),
                vec![
                    (lo, to_mpa(l.intercept + l.slope * lo)),
                    (hi, to_mpa(l.intercept + l.slope * hi)),
                ],
                palette(k),
            ));
        }
    }
    out.insert(
        "fig24_ucs_extremes_vs_aspect_ratio.svg".into(),
        figure(
            "Fig 24: maximum and minimum UCS vs aspect ratio",
            &[Chart {
                title: if fit.ucs_max_vs_r.is_none() {
                    "(a linear fit needs two aspect ratios)".into()
                } else {
                    "".into()
                },
                x_label: "aspect ratio R (-)".into(),
                y_label: "UCS (MPa)".into(),
                series: s24,
                band: None,
                ..Chart::default()
            }],
            1,
            640,
            440,
        )?
        .into_bytes(),
    );
    Ok(())
}
