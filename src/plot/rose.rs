//! Rose diagrams drawn as wedges (plotters has no polar charts). Axial data: each bin is drawn at
//! θ and θ + 180°, radius ∝ √count (equal-area wedges, the rings labelled with the counts they
//! stand for), so the diagram is symmetric like the paper's Fig 17.

use super::style::{FONT, LABEL_SIZE, TITLE_SIZE};
use crate::analysis::rose::Rose;
use crate::error::{Error, Result};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

fn err(e: impl std::fmt::Display) -> Error {
    Error::Output {
        file: "svg".into(),
        what: e.to_string(),
    }
}

/// One rose panel: overlaid roses (label, rose, colour), normalised to the largest bin of all.
pub struct RosePanel<'a> {
    /// Title.
    pub title: String,
    /// Roses to overlay.
    pub roses: Vec<(&'a str, &'a Rose, RGBColor)>,
}

/// Legend entries, each a label and the swatch's colour layers (none: text only): the classes
/// that occur in some panel, with their crack count so that a class too rare to see says so; the
/// mix where the two commonest overlap (the wedges are translucent); the scale's reading.
fn legend_entries(panels: &[RosePanel]) -> Vec<(String, Vec<RGBColor>)> {
    let total = |k: usize| -> u64 {
        panels
            .iter()
            .filter_map(|q| q.roses.get(k))
            .flat_map(|r| r.1.counts.iter())
            .map(|&c| u64::from(c))
            .sum()
    };
    let classes: Vec<(&str, RGBColor, u64)> = panels
        .first()
        .map(|p| {
            p.roses
                .iter()
                .enumerate()
                .map(|(k, (label, _, colour))| (*label, *colour, total(k)))
                .filter(|c| c.2 > 0)
                .collect()
        })
        .unwrap_or_default();
    let mut entries: Vec<(String, Vec<RGBColor>)> = classes
        .iter()
        .map(|(label, colour, n)| (format!("{label} ({n})"), vec![*colour]))
        .collect();
    let mut commonest: Vec<usize> = (0..classes.len()).collect();
    commonest.sort_by_key(|&k| (std::cmp::Reverse(classes[k].2), k));
    if let [a, b, ..] = commonest[..] {
        let (a, b) = (a.min(b), a.max(b)); // drawing order
        entries.push((
            format!("{} over {}", classes[b].0, classes[a].0),
            vec![classes[a].1, classes[b].1],
        ));
    }
    entries.push((
        "wedge area ∝ count; ring labels: cracks per bin; (n) cracks in all panels".into(),
        vec![],
    ));
    entries
}

/// The square chart a rose panel draws on, ±1.15 radii across.
type Polar<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// One panel: the polar grid, its angle labels and radial scale, and each rose's wedges.
fn panel(area: &DrawingArea<SVGBackend, Shift>, p: &RosePanel) -> Result<()> {
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, (FONT, TITLE_SIZE))
        .margin(12)
        .build_cartesian_2d(-1.15f64..1.15, -1.15f64..1.15)
        .map_err(err)?;
    polar_grid(&mut chart)?;
    let max = p
        .roses
        .iter()
        .flat_map(|r| r.1.counts.iter())
        .copied()
        .max()
        .unwrap_or(0)
        .max(1) as f64;
    // Radial scale: ring r stands for r² × the largest bin (equal-area wedges).
    for r in [0.5f64, 1.0] {
        let a = (-20f64).to_radians();
        chart
            .draw_series(std::iter::once(Text::new(
                format!("{:.0}", r * r * max),
                (r * a.cos(), r * a.sin()),
                (FONT, LABEL_SIZE - 2)
                    .into_font()
                    .color(&RGBColor(110, 110, 110)),
            )))
            .map_err(err)?;
    }
    for (_, rose, colour) in &p.roses {
        let w = rose.bin_width_deg.to_radians();
        for (k, &c) in rose.counts.iter().enumerate() {
            if c == 0 {
                continue;
            }
            let r = (c as f64 / max).sqrt(); // equal-area wedges
            for half in [0.0, std::f64::consts::PI] {
                // Bin k is centred on k·w.
                let a0 = (k as f64 - 0.5) * w + half;
                let mut pts = vec![(0.0, 0.0)];
                for s in 0..=6 {
                    let a = a0 + w * s as f64 / 6.0;
                    pts.push((r * a.cos(), r * a.sin()));
                }
                chart
                    .draw_series(std::iter::once(Polygon::new(
                        pts,
                        colour.mix(0.55).filled(),
                    )))
                    .map_err(err)?;
            }
        }
    }
    Ok(())
}

/// Rings at a quarter, half, three quarters and all of the radius, diameters every 45°, and
/// their angle labels.
fn polar_grid(chart: &mut Polar) -> Result<()> {
    for r in [0.25, 0.5, 0.75, 1.0] {
        let ring: Vec<(f64, f64)> = (0..=72)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 72.0;
                (r * a.cos(), r * a.sin())
            })
            .collect();
        chart
            .draw_series(std::iter::once(PathElement::new(
                ring,
                RGBColor(210, 210, 210),
            )))
            .map_err(err)?;
    }
    for a in [0.0f64, 45.0, 90.0, 135.0] {
        let (c, s) = (a.to_radians().cos(), a.to_radians().sin());
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(-c, -s), (c, s)],
                RGBColor(210, 210, 210),
            )))
            .map_err(err)?;
    }
    for (t, (x, y)) in [
        ("0°", (1.02, 0.0)),
        ("90°", (-0.08, 1.08)),
        ("45°", (0.74, 0.74)),
        ("135°", (-0.95, 0.74)),
    ] {
        chart
            .draw_series(std::iter::once(Text::new(t, (x, y), (FONT, LABEL_SIZE))))
            .map_err(err)?;
    }
    Ok(())
}

/// Panels in one row or grid.
pub fn figure(title: &str, panels: &[RosePanel], cols: usize, size: u32) -> Result<String> {
    let cols = cols.max(1);
    let rows = panels.len().div_ceil(cols).max(1);
    let width = size * cols as u32;
    // The legend flows left to right and wraps at the figure's edge; it is placed first so
    // that the foot is as tall as its rows.
    let entries = legend_entries(panels);
    let (mut x, mut y) = (10, 10);
    let mut placed = Vec::new();
    for (label, layers) in entries {
        let len = 40 + 8 * label.chars().count() as i32;
        if x + len > width as i32 - 10 && x > 10 {
            x = 10;
            y += 22;
        }
        placed.push(((x, y), label, layers));
        x += len;
    }
    let foot = (y + 30) as u32;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, size * rows as u32 + 40 + foot))
            .into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let (head, rest) = root.split_vertically(40);
        head.titled(title, (FONT, TITLE_SIZE + 2)).map_err(err)?;
        let (body, foot) = rest.split_vertically(size * rows as u32);
        for (area, p) in body.split_evenly((rows, cols)).iter().zip(panels) {
            panel(area, p)?;
        }
        for ((x, y), label, layers) in placed {
            for c in &layers {
                foot.draw(&Rectangle::new(
                    [(x, y), (x + 14, y + 14)],
                    c.mix(0.55).filled(),
                ))
                .map_err(err)?;
            }
            let text_x = if layers.is_empty() { x } else { x + 18 };
            foot.draw(&Text::new(label, (text_x, y), (FONT, LABEL_SIZE)))
                .map_err(err)?;
        }
        root.present().map_err(err)?;
    }
    Ok(svg)
}
