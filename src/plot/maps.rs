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
        .label_style((FONT, LABEL_SIZE))
        .draw()
        .map_err(err)?;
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
        let mut x = 10;
        for (k, name) in legend.minerals.iter().enumerate() {
            foot.draw(&Rectangle::new(
                [(x, 8), (x + 14, 22)],
                mineral_colour(k).filled(),
            ))
            .map_err(err)?;
            foot.draw(&Text::new(name.clone(), (x + 18, 8), (FONT, LABEL_SIZE)))
                .map_err(err)?;
            x += 30 + 8 * name.len() as i32;
        }
        if legend.contacts {
            for (label, c) in [
                ("flat joint (intra-granular)", INTRA),
                ("smooth joint (grain boundary)", INTER),
            ] {
                foot.draw(&PathElement::new(
                    vec![(x, 15), (x + 20, 15)],
                    c.stroke_width(2),
                ))
                .map_err(err)?;
                foot.draw(&Text::new(label, (x + 24, 8), (FONT, LABEL_SIZE)))
                    .map_err(err)?;
                x += 40 + 7 * label.len() as i32;
            }
        }
        root.present().map_err(err)?;
    }
    Ok(svg)
}
