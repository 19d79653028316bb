//! Map figures (grains, balls, contacts in specimen coordinates, mm): Figs 4, 5, 6, 7 and 10.

use super::style::{
    BOUNDARY, FONT, INTER, INTRA, LABEL_SIZE, PANEL_WIDTH, TITLE_SIZE, mineral_colour,
};
use crate::error::{Error, Result};
use crate::geometry::Point;
use plotters::coord::Shift;
use plotters::prelude::*;

/// What one panel shows.
#[derive(Default)]
pub struct Panel<'a> {
    /// Panel title.
    pub title: String,
    /// Window: (x0, x1, y0, y1) [m].
    pub window: (f64, f64, f64, f64),
    /// Filled polygons: (mineral, vertices [m]).
    pub polygons: Vec<(u8, &'a [Point])>,
    /// Draw polygon outlines only (no fill).
    pub outline_only: bool,
    /// Discs: (centre [m], radius [m], colour index or None for grey).
    pub discs: Vec<(Point, f64, Option<u8>)>,
    /// Line segments [m] with "is inter-granular" flag.
    pub segments: Vec<(Point, Point, bool)>,
    /// Shaded cells [m] with an intensity in [0, 1] (white → dark red).
    pub shaded: Vec<(Vec<Point>, f64)>,
}

/// A legend entry list for minerals.
pub struct Legend<'a> {
    /// Mineral names in index order.
    pub minerals: &'a [String],
    /// Show contact-type entries.
    pub contacts: bool,
}

fn err(e: impl std::fmt::Display) -> Error {
    Error::Output {
        file: "svg".into(),
        what: e.to_string(),
    }
}

fn draw_panel(area: &DrawingArea<SVGBackend, Shift>, p: &Panel) -> Result<()> {
    let (x0, x1, y0, y1) = p.window;
    let mm = |v: f64| v * 1e3;
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, (FONT, TITLE_SIZE))
        .margin(8)
        .x_label_area_size(30)
        .y_label_area_size(40)
        .build_cartesian_2d(mm(x0)..mm(x1), mm(y0)..mm(y1))
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x (mm)")
        .y_desc("y (mm)")
        .x_labels(5)
        .y_labels(7)
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v:.0}"))
        .label_style((FONT, LABEL_SIZE))
        .draw()
        .map_err(err)?;
    for (cell, v) in &p.shaded {
        let v = v.clamp(0.0, 1.0);
        let colour = RGBColor(
            255,
            (255.0 * (1.0 - 0.85 * v)) as u8,
            (255.0 * (1.0 - v)) as u8,
        );
        let pts: Vec<(f64, f64)> = cell.iter().map(|q| (mm(q[0]), mm(q[1]))).collect();
        chart
            .draw_series(std::iter::once(Polygon::new(pts, colour.filled())))
            .map_err(err)?;
    }
    for (m, poly) in &p.polygons {
        let pts: Vec<(f64, f64)> = poly.iter().map(|q| (mm(q[0]), mm(q[1]))).collect();
        if !p.outline_only {
            chart
                .draw_series(std::iter::once(Polygon::new(
                    pts.clone(),
                    mineral_colour(*m as usize).filled(),
                )))
                .map_err(err)?;
        }
        let mut closed = pts;
        closed.push(closed[0]);
        chart
            .draw_series(std::iter::once(PathElement::new(
                closed,
                BOUNDARY.stroke_width(1),
            )))
            .map_err(err)?;
    }
    let xr = chart.plotting_area().get_pixel_range().0;
    let (px0, px1) = (xr.start, xr.end);
    let px_per_mm = (px1 - px0) as f64 / (mm(x1) - mm(x0));
    for (c, r, m) in &p.discs {
        let colour = m
            .map(|m| mineral_colour(m as usize))
            .unwrap_or(RGBColor(170, 170, 170));
        let rp = (mm(*r) * px_per_mm).max(0.5);
        chart
            .draw_series(std::iter::once(Circle::new(
                (mm(c[0]), mm(c[1])),
                rp,
                colour.filled(),
            )))
            .map_err(err)?;
    }
    for (a, b, inter) in &p.segments {
        let style = if *inter {
            INTER.stroke_width(1)
        } else {
            INTRA.stroke_width(1)
        };
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(mm(a[0]), mm(a[1])), (mm(b[0]), mm(b[1]))],
                style,
            )))
            .map_err(err)?;
    }
    Ok(())
}

/// Draw panels in a grid of `cols` columns with a title and legend; returns the SVG text.
pub fn figure(title: &str, panels: &[Panel], cols: usize, legend: &Legend) -> Result<String> {
    let cols = cols.max(1);
    let rows = panels.len().div_ceil(cols);
    // Panel height follows the first window's aspect ratio.
    let (x0, x1, y0, y1) = panels
        .first()
        .map(|p| p.window)
        .unwrap_or((0.0, 1.0, 0.0, 1.0));
    let aspect = ((y1 - y0) / (x1 - x0)).clamp(0.3, 3.0);
    let pw = PANEL_WIDTH;
    let ph = ((pw - 48) as f64 * aspect) as u32 + 70;
    let (w, h) = (pw * cols as u32, ph * rows as u32 + 70);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let (head, body) = root.split_vertically(40);
        head.titled(title, (FONT, TITLE_SIZE + 2)).map_err(err)?;
        let (grid, foot) = body.split_vertically(ph * rows as u32);
        let areas = grid.split_evenly((rows, cols));
        for (a, p) in areas.iter().zip(panels) {
            draw_panel(a, p)?;
        }
        // Legend entries flow left to right and wrap to a new line at the figure's edge.
        let (mut x, mut y) = (10, 8);
        let limit = w as i32 - 10;
        let mut entries: Vec<(String, Option<RGBColor>, Option<RGBColor>)> = legend
            .minerals
            .iter()
            .enumerate()
            .map(|(k, n)| (n.clone(), Some(mineral_colour(k)), None))
            .collect();
        if legend.contacts {
            entries.push(("flat joint (intra-granular)".into(), None, Some(INTRA)));
            entries.push(("smooth joint (grain boundary)".into(), None, Some(INTER)));
        }
        for (label, fill, line) in entries {
            let len = 40 + 8 * label.len() as i32;
            if x + len > limit && x > 10 {
                x = 10;
                y += 22;
            }
            if let Some(c) = fill {
                foot.draw(&Rectangle::new([(x, y), (x + 14, y + 14)], c.filled()))
                    .map_err(err)?;
            }
            if let Some(c) = line {
                foot.draw(&PathElement::new(
                    vec![(x, y + 7), (x + 20, y + 7)],
                    c.stroke_width(2),
                ))
                .map_err(err)?;
            }
            foot.draw(&Text::new(label, (x + 24, y), (FONT, LABEL_SIZE)))
                .map_err(err)?;
            x += len;
        }
        root.present().map_err(err)?;
    }
    Ok(svg)
}
