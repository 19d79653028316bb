//! Figures of the laboratory tests: the specimens and their loading (Fig 9) and the
//! stress–strain curves (Figs 11 and 13).

use super::{Files, Inputs};
use crate::error::Result;
use crate::geometry::Point;
use crate::geometry::polygon::{disc, rectangle};
use crate::plot::curves::{Chart, Series, figure, ordered};
use crate::plot::maps::{self, Legend, Panel};
use crate::units::to_mpa;
use plotters::style::{BLACK, RGBColor};

/// Fig 9: the UCS specimen and the Brazilian disc between their platens.
pub fn fig09_specimens_and_loading(inp: &Inputs, out: &mut Files) -> Result<()> {
    let study = &inp.params;
    // Fig 9: specimen geometry and loading.
    let sp = &study.specimen;
    let (w, h, d) = (sp.ucs_width, sp.ucs_height, sp.brazilian_diameter);
    let rect = rectangle(w, h);
    let circle = disc(0.5 * d, 128);
    let arrow = |x: f64, y: f64, dy: f64| -> Vec<(Point, Point, bool)> {
        vec![
            ([x, y], [x, y + dy], false),
            ([x, y + dy], [x - 0.03 * dy.abs(), y + 0.7 * dy], false),
            ([x, y + dy], [x + 0.03 * dy.abs(), y + 0.7 * dy], false),
        ]
    };
    let platens = |half: f64, y: f64| {
        vec![
            ([-half, y], [half, y], true),
            ([-half, -y], [half, -y], true),
        ]
    };
    let mut ucs_segs = platens(0.75 * w, 0.5 * h);
    ucs_segs.extend(arrow(0.0, 0.5 * h + 0.15 * h, -0.12 * h));
    ucs_segs.extend(arrow(0.0, -0.5 * h - 0.15 * h, 0.12 * h));
    let mut br_segs = platens(0.6 * d, 0.5 * d);
    br_segs.extend(arrow(0.0, 0.5 * d + 0.25 * d, -0.2 * d));
    br_segs.extend(arrow(0.0, -0.5 * d - 0.25 * d, 0.2 * d));
    let m = 0.35 * h;
    let panels = [
        Panel {
            title: format!(
                "(a) UCS {:.0} × {:.0} mm, platens ±{} m/s",
                w * 1e3,
                h * 1e3,
                study.platen_velocity_m_s
            ),
            window: (-0.5 * h, 0.5 * h, -0.5 * h - m, 0.5 * h + m),
            polygons: vec![(2, rect.as_slice())],
            segments: ucs_segs,
            ..Panel::default()
        },
        Panel {
            title: format!("(b) Brazilian disc D = {:.0} mm", d * 1e3),
            window: (-0.5 * h, 0.5 * h, -0.5 * h - m, 0.5 * h + m),
            polygons: vec![(2, circle.as_slice())],
            segments: br_segs,
            ..Panel::default()
        },
    ];
    let names: Vec<String> = vec![];
    out.insert(
        "fig09_specimens_and_loading.svg".into(),
        maps::figure(
            "Fig 9: specimens and loading (frictionless rigid platens, red)",
            &panels,
            2,
            &Legend {
                minerals: &names,
                contacts: false,
                shading: None,
            },
        )?
        .into_bytes(),
    );
    Ok(())
}

/// Fig 11: axial and lateral stress–strain curves at the largest R, with the R = 1 calibration.
pub fn fig11_stress_strain(inp: &Inputs, out: &mut Files) -> Result<()> {
    let study = &inp.params;
    // Fig 11: stress–strain curves for the largest aspect ratio, every orientation, plus the
    // calibrated isotropic model.
    let rmax = study.sweep.largest_aspect_ratio();
    let mut axial = Vec::new();
    let mut lateral = Vec::new();
    let iso = &inp.calibration_history;
    // The calibration is the reference, dashed black; the orientations take one colour each
    // (the sequential scale beyond the palette's eight), so none repeats.
    let mut push = |label: String, hist: &[(f64, f64, f64)], colour: Option<RGBColor>| {
        let curve = |strain: &dyn Fn(&(f64, f64, f64)) -> f64| -> Vec<(f64, f64)> {
            hist.iter()
                .map(|p| (100.0 * strain(p), to_mpa(p.2)))
                .collect()
        };
        let series = |label: String, points| match colour {
            Some(c) => Series::line(label, points, c),
            None => Series::dashed(label, points, BLACK),
        };
        axial.push(series(label.clone(), curve(&|p| p.0)));
        lateral.push(series(label, curve(&|p| p.1)));
    };
    push("R = 1 (calibration)".into(), iso, None);
    let thetas = &study.sweep.orientations_deg;
    for (k, &theta) in thetas.iter().enumerate() {
        if let Some(u) = inp.ucs(rmax, theta) {
            push(
                format!("θ = {theta}°"),
                &u.history,
                Some(ordered(k, thetas.len())),
            );
        }
    }
    let charts = vec![
        Chart {
            title: format!("axial, R = {rmax}"),
            x_label: "axial strain (%)".into(),
            y_label: "axial stress (MPa)".into(),
            series: axial,
            band: None,
            ..Chart::default()
        },
        Chart {
            title: format!("lateral, R = {rmax}"),
            x_label: "lateral strain (%)".into(),
            y_label: "axial stress (MPa)".into(),
            series: lateral,
            band: None,
            ..Chart::default()
        },
    ];
    out.insert(
        "fig11_stress_strain.svg".into(),
        figure("Fig 11: stress–strain curves", &charts, 2, 560, 420)?.into_bytes(),
    );
    Ok(())
}

/// Fig 13: stress–strain curves, one panel per aspect ratio.
pub fn fig13_stress_strain_per_aspect_ratio(inp: &Inputs, out: &mut Files) -> Result<()> {
    let study = &inp.params;
    // Fig 13: stress–strain curves, one panel per aspect ratio.
    let mut panels = Vec::new();
    for &r in &study.sweep.aspect_ratios {
        let mut series = Vec::new();
        let thetas = &study.sweep.orientations_deg;
        for (k, &t) in thetas.iter().enumerate() {
            if let Some(u) = inp.ucs(r, t) {
                let h = &u.history;
                series.push(Series::line(
                    format!("θ = {t}°"),
                    h.iter().map(|p| (100.0 * p.0, to_mpa(p.2))).collect(),
                    ordered(k, thetas.len()),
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
    // One aspect ratio fills the figure rather than half of a two-column grid.
    let (cols, width) = if panels.len() > 1 { (2, 520) } else { (1, 760) };
    out.insert(
        "fig13_stress_strain_per_aspect_ratio.svg".into(),
        figure(
            &format!(
                "Fig 13: stress–strain curves for every aspect ratio{}",
                inp.one_replica()
            ),
            &panels,
            cols,
            width,
            400,
        )?
        .into_bytes(),
    );
    Ok(())
}
