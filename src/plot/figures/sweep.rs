//! Figures of the sweep: UCS against θ and R (Figs 12, 14, 23, 24) and the cracks at the
//! largest aspect ratio against θ (Figs 15, 16, 17).

use super::{Files, Inputs, single};
use crate::analysis::classify::Classification;
use crate::analysis::fit::mean_sd;
use crate::analysis::rose::Rose;
use crate::analysis::trends::MIN_CRACKS_OF_MODE;
use crate::error::Result;
use crate::plot::curves::{Chart, Series, figure, ordered, palette};
use crate::plot::rose::{self, RosePanel};
use crate::units::to_mpa;

/// Fig 12: (a) UCS vs θ per R, (b) UCS vs R per θ, with the R = 1 reference.
pub fn fig12_ucs_vs_orientation_and_aspect_ratio(inp: &Inputs, out: &mut Files) -> Result<()> {
    let fit = &inp.fit;
    // Fig 12: (a) UCS vs θ per R, (b) UCS vs R per θ; error bars ± 1 sd over replicas.
    let a = ucs_vs_orientation(fit);
    let thetas = inp.tested_orientations();
    let b = ucs_vs_aspect_ratio(fit, &thetas);
    // The isotropic reference: the calibrated R = 1 specimen's UCS (replica 0).
    let iso = &inp.calibrated;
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
            &format!("Fig 12: UCS{}", inp.spread()),
            &charts,
            2,
            560,
            420,
        )?
        .into_bytes(),
    );
    Ok(())
}

/// Fig 12a's series: per R, the mean UCS against θ with ± 1 sd [MPa].
fn ucs_vs_orientation(fit: &crate::analysis::sweep::FitResult) -> Vec<Series> {
    fit.per_aspect_ratio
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
        .collect()
}

/// Fig 12b's series: per tested θ, the mean UCS against R with ± 1 sd [MPa].
fn ucs_vs_aspect_ratio(fit: &crate::analysis::sweep::FitResult, thetas: &[f64]) -> Vec<Series> {
    thetas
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
                    ordered(k, thetas.len()),
                )
            }
        })
        .collect()
}

/// Fig 14: UCS for θ in 0–30° with the critical angle of each R.
pub fn fig14_ucs_0_to_30_deg(inp: &Inputs, out: &mut Files) -> Result<()> {
    let fit = &inp.fit;
    let thetas = inp.tested_orientations();
    // Fig 14: UCS vs θ over 0–30° with the critical angle marked.
    let mut series = Vec::new();
    for (k, p) in fit.per_aspect_ratio.iter().enumerate() {
        let kept: Vec<usize> = (0..p.orientations_deg.len())
            .filter(|&j| p.orientations_deg[j] <= 30.0)
            .collect();
        let pts: Vec<(f64, f64)> = kept
            .iter()
            .map(|&j| (p.orientations_deg[j], to_mpa(p.ucs_mean[j])))
            .collect();
        let (lo, hi) = pts.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
            (a.0.min(p.1), a.1.max(p.1))
        });
        series.push(Series {
            errors: Some(kept.iter().map(|&j| to_mpa(p.ucs_sd[j])).collect()),
            ..Series::marked(format!("R = {}", p.aspect_ratio), pts, palette(k))
        });
        if let Some(c) = p.critical_angle_deg.filter(|c| *c <= 30.0) {
            // Where the sampled minimum sits says how far the quadratic had to reach.
            let (t_min, _) = p.orientations_deg.iter().zip(&p.ucs_mean).fold(
                (f64::NAN, f64::INFINITY),
                |m, (t, u)| {
                    if *u < m.1 { (*t, *u) } else { m }
                },
            );
            let first = p.orientations_deg.first() == Some(&t_min);
            let last = p.orientations_deg.last() == Some(&t_min);
            let edge = if first || last { ", range end" } else { "" };
            series.push(Series::dashed(
                format!(
                    "R = {}: quadratic minimum {c:.1}° (data minimum θ = {t_min}°{edge})",
                    p.aspect_ratio
                ),
                vec![(c, lo), (c, hi)],
                palette(k),
            ));
        }
    }
    single(
        out,
        "fig14_ucs_0_to_30_deg.svg",
        &format!("Fig 14: UCS for θ = 0–30°, critical angle{}", inp.spread()),
        Chart {
            title: "".into(),
            x_label: "θ (°)".into(),
            y_label: "UCS (MPa)".into(),
            x_ticks: Some(thetas.iter().copied().filter(|t| *t <= 30.0).collect()),
            series,
            ..Chart::default()
        },
    )?;
    Ok(())
}

/// A chart of crack measures (within `y_bounds`) against θ at the largest aspect ratio (at the
/// stop).
fn against_theta(
    inp: &Inputs,
    title: String,
    y_label: &str,
    y_bounds: (f64, f64),
    series: Vec<Series>,
) -> Chart {
    Chart {
        title,
        x_label: "θ (°)".into(),
        x_ticks: Some(inp.tested_orientations()),
        y_label: y_label.into(),
        y_bounds: Some(y_bounds),
        series,
        ..Chart::default()
    }
}

/// A marked series of f(classification) against θ at the largest aspect ratio: the mean over
/// the replicas with ± 1 sd bars; orientations where f is undefined (NaN, a 0/0 share) in every
/// replica are left out, and a replica where it is undefined does not count in the mean.
fn per_theta(
    inp: &Inputs,
    label: &str,
    colour: plotters::style::RGBColor,
    f: &dyn Fn(&Classification) -> f64,
) -> Series {
    let stats: Vec<(f64, f64, f64)> = inp
        .largest_r_replicas()
        .iter()
        .filter_map(|(t, cs)| {
            let v: Vec<f64> = cs.iter().map(|c| f(c)).filter(|x| x.is_finite()).collect();
            (!v.is_empty()).then(|| {
                let (m, sd) = mean_sd(&v);
                (*t, m, sd)
            })
        })
        .collect();
    Series {
        errors: (inp.replicas() > 1).then(|| stats.iter().map(|s| s.2).collect()),
        ..Series::marked(label, stats.iter().map(|s| (s.0, s.1)).collect(), colour)
    }
}

/// Fig 15: crack counts at the stop vs θ (largest R, mean ± sd over replicas).
pub fn fig15_crack_counts(inp: &Inputs, out: &mut Files) -> Result<()> {
    let rmax = inp.params.sweep.largest_aspect_ratio();
    let chart = against_theta(
        inp,
        format!("R = {rmax}"),
        "cracks at the stop (-)",
        (0.0, f64::INFINITY),
        vec![
            per_theta(inp, "tension", palette(0), &|c| c.at_stop.tension() as f64),
            per_theta(inp, "shear", palette(1), &|c| c.at_stop.shear() as f64),
            per_theta(inp, "total", palette(6), &|c| c.at_stop.total() as f64),
        ],
    );
    single(
        out,
        "fig15_crack_counts.svg",
        &format!("Fig 15: crack counts vs grain orientation{}", inp.spread()),
        chart,
    )
}

/// Fig 16: intra- and inter-granular shares vs θ (largest R, mean ± sd over replicas).
pub fn fig16_intra_inter_shares(inp: &Inputs, out: &mut Files) -> Result<()> {
    let rmax = inp.params.sweep.largest_aspect_ratio();
    // Shares within one mode are dashed: with almost every crack tensile, the tension share lies
    // on top of the overall one.
    let dashed = |s: Series| Series { dashed: true, ..s };
    // A share within one mode [%], undefined (not drawn) below the cracks it needs.
    let of_mode = |n: usize, share: f64| {
        if n >= MIN_CRACKS_OF_MODE {
            100.0 * share
        } else {
            f64::NAN
        }
    };
    let chart = against_theta(
        inp,
        format!(
            "R = {rmax} (shares within a mode: tests with ≥ {MIN_CRACKS_OF_MODE} cracks of it)"
        ),
        "share (%)",
        (0.0, 100.0),
        vec![
            per_theta(inp, "intra-granular / all", palette(0), &|c| {
                100.0 * c.at_stop.intra_share()
            }),
            per_theta(inp, "inter-granular / all", palette(1), &|c| {
                100.0 * (1.0 - c.at_stop.intra_share())
            }),
            dashed(per_theta(
                inp,
                "intra-granular shear / all shear",
                palette(2),
                &|c| of_mode(c.at_stop.shear(), c.at_stop.intra_share_of_shear()),
            )),
            dashed(per_theta(
                inp,
                "intra-granular tension / all tension",
                palette(3),
                &|c| of_mode(c.at_stop.tension(), c.at_stop.intra_share_of_tension()),
            )),
        ],
    );
    single(
        out,
        "fig16_intra_inter_shares.svg",
        &format!("Fig 16: intra- vs inter-granular cracks{}", inp.spread()),
        chart,
    )
}

/// Fig 17: rose diagrams of the cracks at the stop, every tested θ.
pub fn fig17_crack_rose_diagrams(inp: &Inputs, out: &mut Files) -> Result<()> {
    let rmax = inp.params.sweep.largest_aspect_ratio();
    // Every replica's cracks in one rose per orientation and class.
    let pool = |cs: &[&Classification], class: &dyn Fn(&Classification) -> &Rose| {
        Rose::pooled(cs.iter().map(|c| class(c))).expect("every orientation has a test")
    };
    let pooled: Vec<(f64, [Rose; 5])> = inp
        .largest_r_replicas()
        .iter()
        .map(|(t, cs)| {
            (
                *t,
                [
                    pool(cs, &|c| &c.roses.intra_tension),
                    pool(cs, &|c| &c.roses.intra_shear),
                    pool(cs, &|c| &c.roses.inter_tension),
                    pool(cs, &|c| &c.roses.inter_shear),
                    pool(cs, &|c| &c.roses.all),
                ],
            )
        })
        .collect();
    // Every tested orientation (the paper shows 0, 10, 45, 60 and 90°).
    let rose_panels: Vec<RosePanel> = pooled
        .iter()
        .map(|(t, r)| RosePanel {
            title: format!(
                "θ = {t}°{}",
                r[4].dominant_deg()
                    .map(|d| format!(", dominant {d:.0}°"))
                    .unwrap_or_default()
            ),
            roses: vec![
                ("intra tension", &r[0], palette(0)),
                ("intra shear", &r[1], palette(2)),
                ("inter tension", &r[2], palette(1)),
                ("inter shear", &r[3], palette(3)),
            ],
        })
        .collect();
    let replicas = match inp.replicas() {
        1 => String::new(),
        n => format!(", {n} replicas pooled"),
    };
    let title = format!(
        "Fig 17: crack orientation (R = {rmax}, at the stop{replicas}; 0° = x axis, 90° = loading axis)"
    );
    let svg = rose::figure(&title, &rose_panels, rose_panels.len().min(5), 320)?;
    out.insert("fig17_crack_rose_diagrams.svg".into(), svg.into_bytes());
    Ok(())
}

/// The quadratic fit of the critical angle against R over the fitted points' range, kept within
/// the swept θ range `bounds` [deg].
fn fit_curve(
    q: &crate::analysis::fit::QuadraticFit,
    crit: &[(f64, f64)],
    bounds: (f64, f64),
) -> Series {
    let (lo, hi) = (
        crit.first().map(|p| p.0).unwrap_or(1.0),
        crit.last().map(|p| p.0).unwrap_or(2.0),
    );
    Series::line(
        format!(
            "quadratic fit, r² = {:.3} ({} points, 3 parameters)",
            q.r2,
            crit.len()
        ),
        (0..=40)
            .map(|k| {
                let x = lo + (hi - lo) * k as f64 / 40.0;
                (x, q.eval(x).clamp(bounds.0, bounds.1))
            })
            .collect(),
        palette(1),
    )
}

/// Fig 23: critical angle vs R with its quadratic fit, the paper's and the model's 45° − φ/2.
pub fn fig23_critical_angle_vs_aspect_ratio(inp: &Inputs, out: &mut Files) -> Result<()> {
    let fit = &inp.fit;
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
        ..Series::marked(
            if inp.replicas() > 1 {
                "critical angle (local quadratic), ± 1 sd over replicas"
            } else {
                "critical angle (local quadratic)"
            },
            crit.clone(),
            palette(0),
        )
    }];
    // The critical angle is an orientation of the sweep: neither its replica spread nor the
    // fitted curve can leave the swept θ range, so both stop at its ends.
    let swept = inp.tested_orientations();
    let bounds = (
        swept.iter().copied().fold(f64::INFINITY, f64::min),
        swept.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    );
    if let Some(q) = &fit.critical_angle_vs_r {
        s23.push(fit_curve(q, &crit, bounds));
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
    single(
        out,
        "fig23_critical_angle_vs_aspect_ratio.svg",
        "Fig 23: critical angle vs aspect ratio",
        Chart {
            title: if fit.critical_angle_vs_r.is_none() {
                "(a quadratic fit needs three aspect ratios)".into()
            } else {
                "".into()
            },
            x_label: "aspect ratio R (-)".into(),
            y_label: "critical angle (°)".into(),
            series: s23,
            y_bounds: (bounds.0 <= bounds.1).then_some(bounds),
            band: Some((20.0, 25.0, "paper: 45° − φ/2 for φ = 40–50°".into())),
            ..Chart::default()
        },
    )?;
    Ok(())
}

/// Fig 24: maximum and minimum UCS vs R with linear fits.
pub fn fig24_ucs_extremes_vs_aspect_ratio(inp: &Inputs, out: &mut Files) -> Result<()> {
    let fit = &inp.fit;
    // Fig 24: UCS extremes vs aspect ratio.
    let ext = |f: &dyn Fn(&crate::analysis::sweep::PerAspectRatio) -> f64| {
        fit.per_aspect_ratio
            .iter()
            .map(|p| (p.aspect_ratio, to_mpa(f(p))))
            .collect::<Vec<_>>()
    };
    // ± 1 sd over replicas of the orientation where the mean is largest (smallest).
    let sd_at = |p: &crate::analysis::sweep::PerAspectRatio, theta: f64| {
        p.orientations_deg
            .iter()
            .position(|&t| t == theta)
            .map_or(0.0, |j| to_mpa(p.ucs_sd[j]))
    };
    let errors = |f: &dyn Fn(&crate::analysis::sweep::PerAspectRatio) -> f64| {
        Some(
            fit.per_aspect_ratio
                .iter()
                .map(|p| sd_at(p, f(p)))
                .collect(),
        )
    };
    let mut s24 = vec![
        Series {
            errors: errors(&|p| p.ucs_max.1),
            ..Series::marked("max UCS", ext(&|p| p.ucs_max.0), palette(0))
        },
        Series {
            errors: errors(&|p| p.ucs_min.1),
            ..Series::marked("min UCS", ext(&|p| p.ucs_min.0), palette(1))
        },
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
                    "{label} fit: slope {:.1}{} MPa per unit R, r² = {:.2}",
                    to_mpa(l.slope),
                    l.slope_se
                        .map_or(String::new(), |se| format!(" ± {:.1}", to_mpa(se))),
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
    single(
        out,
        "fig24_ucs_extremes_vs_aspect_ratio.svg",
        &format!("Fig 24: max and min UCS vs aspect ratio{}", inp.spread()),
        Chart {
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
        },
    )?;
    Ok(())
}
