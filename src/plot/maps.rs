//! Map figures (grains, balls, contacts in specimen coordinates, mm): Figs 4, 5, 6, 7 and 10.

use super::style::{
    BOUNDARY, FONT, INTER, INTRA, LABEL_SIZE, PANEL_WIDTH, TITLE_SIZE, mineral_colour,
};
use crate::error::{Error, Result};
use crate::geometry::Point;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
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
    /// Specimen outline [m], drawn as a thin grey closed line (empty: none).
    pub outline: Vec<Point>,
}

/// A legend entry list for minerals.
pub struct Legend<'a> {
    /// Mineral names in index order.
    pub minerals: &'a [String],
    /// Show contact-type entries.
    pub contacts: bool,
    /// A colour bar for shaded cells: the count the darkest shade stands for, and what is counted.
    pub shading: Option<(f64, &'a str)>,
}

fn err(e: impl std::fmt::Display) -> Error {
    Error::Output {
        file: "svg".into(),
        what: e.to_string(),
    }
}

/// The chart layout of a panel on `area`, over the window [mm].
fn layout<'a, 'b>(
    area: &'a DrawingArea<SVGBackend<'b>, Shift>,
    title: &str,
    x: (f64, f64),
    y: (f64, f64),
) -> Result<ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>> {
    ChartBuilder::on(area)
        .caption(title, (FONT, TITLE_SIZE))
        .margin(8)
        .x_label_area_size(42)
        .y_label_area_size(44)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(err)
}

/// The window [mm] widened along one axis so that a millimetre is as long across as up: the
/// plotting area the panel's layout leaves on an area of `dim` pixels is measured on a scratch
/// canvas first (building a chart draws its caption).
fn equal_scale(
    dim: (u32, u32),
    title: &str,
    w: (f64, f64, f64, f64),
) -> Result<(f64, f64, f64, f64)> {
    let mut scratch = String::new();
    let (pw, ph) = {
        let area = SVGBackend::with_string(&mut scratch, dim).into_drawing_area();
        layout(&area, title, (w.0, w.1), (w.2, w.3))?
            .plotting_area()
            .dim_in_pixel()
    };
    let (dx, dy) = (w.1 - w.0, w.3 - w.2);
    let (cx, cy) = (0.5 * (w.0 + w.1), 0.5 * (w.2 + w.3));
    let pixel_aspect = ph.max(1) as f64 / pw.max(1) as f64;
    Ok(if pixel_aspect > dy / dx {
        let h = 0.5 * dx * pixel_aspect;
        (w.0, w.1, cy - h, cy + h)
    } else {
        let h = 0.5 * dy / pixel_aspect;
        (cx - h, cx + h, w.2, w.3)
    })
}

/// The shading of intensity `v` ∈ [0, 1]: white → dark red.
fn shade(v: f64) -> RGBColor {
    let v = v.clamp(0.0, 1.0);
    RGBColor(
        255,
        (255.0 * (1.0 - 0.85 * v)) as u8,
        (255.0 * (1.0 - v)) as u8,
    )
}

/// The chart a map panel draws on, in mm.
type MapChart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A panel's shaded cells and its grains (filled by mineral unless outlines only).
fn draw_regions(chart: &mut MapChart, p: &Panel) -> Result<()> {
    let mm = |v: f64| v * 1e3;
    for (cell, v) in &p.shaded {
        let colour = shade(*v);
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
    Ok(())
}

/// A panel's discs (true size on a window `width_mm` wide), the specimen outline and the crack
/// or contact segments.
fn draw_marks(chart: &mut MapChart, p: &Panel, width_mm: f64) -> Result<()> {
    let mm = |v: f64| v * 1e3;
    let xr = chart.plotting_area().get_pixel_range().0;
    let (px0, px1) = (xr.start, xr.end);
    let px_per_mm = (px1 - px0) as f64 / width_mm;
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
    if let Some(&first) = p.outline.first() {
        let closed: Vec<(f64, f64)> = p
            .outline
            .iter()
            .chain([&first])
            .map(|q| (mm(q[0]), mm(q[1])))
            .collect();
        chart
            .draw_series(std::iter::once(PathElement::new(
                closed,
                RGBColor(150, 150, 150).stroke_width(1),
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

fn draw_panel(area: &DrawingArea<SVGBackend, Shift>, p: &Panel) -> Result<()> {
    let mm = |v: f64| v * 1e3;
    let (x0, x1, y0, y1) = equal_scale(
        area.dim_in_pixel(),
        &p.title,
        (
            mm(p.window.0),
            mm(p.window.1),
            mm(p.window.2),
            mm(p.window.3),
        ),
    )?;
    let mut chart = layout(area, &p.title, (x0, x1), (y0, y1))?;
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
    draw_regions(&mut chart, p)?;
    draw_marks(&mut chart, p, x1 - x0)?;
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
    let ph = ((pw - 52) as f64 * aspect) as u32 + 82;
    let w = pw * cols as u32;
    // Legend entries flow left to right and wrap at the figure's edge: place them first, so the
    // foot is as tall as its rows.
    let (placed, y) = place_legend(legend, w);
    let bar_y = if placed.is_empty() { 8 } else { y + 24 };
    let foot_height = (if legend.shading.is_some() {
        bar_y + 22
    } else {
        y
    } + 30) as u32;
    let h = ph * rows as u32 + 40 + foot_height;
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
        if let Some((max, what)) = legend.shading {
            draw_shading_bar(&foot, bar_y, max, what)?;
        }
        draw_legend(&foot, placed)?;
        root.present().map_err(err)?;
    }
    Ok(svg)
}

/// A legend entry placed in the figure's foot: top-left corner [px], label, fill swatch, line
/// swatch.
type Placed = ((i32, i32), String, Option<RGBColor>, Option<RGBColor>);

/// The legend's entries (minerals, then the contact kinds when shown) flowed left to right in a
/// figure `w` px wide, and the top of their last row [px].
fn place_legend(legend: &Legend, w: u32) -> (Vec<Placed>, i32) {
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
    let limit = w as i32 - 10;
    let mut placed = Vec::new();
    let (mut x, mut y) = (10, 8);
    for (label, fill, line) in entries {
        let len = 40 + 8 * label.chars().count() as i32;
        if x + len > limit && x > 10 {
            x = 10;
            y += 22;
        }
        placed.push(((x, y), label, fill, line));
        x += len;
    }
    (placed, y)
}

/// The shading scale at height `bar_y` [px] of the foot: ten steps from 0 to `max` `what`.
fn draw_shading_bar(
    foot: &DrawingArea<SVGBackend, Shift>,
    bar_y: i32,
    max: f64,
    what: &str,
) -> Result<()> {
    // Ten steps of the panels' shading, 0 → max, labelled at both ends.
    for k in 0..10 {
        let v = (k as f64 + 0.5) / 10.0;
        let x = 10 + 18 * k;
        foot.draw(&Rectangle::new(
            [(x, bar_y), (x + 18, bar_y + 14)],
            shade(v).filled(),
        ))
        .map_err(err)?;
    }
    foot.draw(&Rectangle::new(
        [(10, bar_y), (190, bar_y + 14)],
        RGBColor(120, 120, 120),
    ))
    .map_err(err)?;
    foot.draw(&Text::new(
        format!("0 … {max:.0} {what} (same scale in every panel)"),
        (200, bar_y),
        (FONT, LABEL_SIZE),
    ))
    .map_err(err)?;
    Ok(())
}

/// The placed legend entries: swatch or line, then the label.
fn draw_legend(foot: &DrawingArea<SVGBackend, Shift>, placed: Vec<Placed>) -> Result<()> {
    for ((x, y), label, fill, line) in placed {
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
    }
    Ok(())
}
