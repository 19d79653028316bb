//! Line charts (stress–strain curves, calibration traces) and small multiples of them.

use super::style::{FONT, LABEL_SIZE, TITLE_SIZE};
use crate::error::{Error, Result};
use plotters::coord::Shift;
use plotters::prelude::*;

/// One curve.
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Points (x, y) in plot units.
    pub points: Vec<(f64, f64)>,
    /// Colour.
    pub colour: RGBColor,
    /// Draw markers at the points.
    pub markers: bool,
    /// ± error per point (drawn as bars), e.g. one standard deviation over replicas.
    pub errors: Option<Vec<f64>>,
}

impl Series {
    /// A plain line.
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>, colour: RGBColor) -> Series {
        Series {
            label: label.into(),
            points,
            colour,
            markers: false,
            errors: None,
        }
    }
    /// A line with markers.
    pub fn marked(label: impl Into<String>, points: Vec<(f64, f64)>, colour: RGBColor) -> Series {
        Series {
            label: label.into(),
            points,
            colour,
            markers: true,
            errors: None,
        }
    }
}

/// One chart panel.
pub struct Chart {
    /// Title.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Curves.
    pub series: Vec<Series>,
    /// Horizontal reference band (lo, hi) and its label, e.g. a target ± tolerance.
    pub band: Option<(f64, f64, String)>,
}

fn err(e: impl std::fmt::Display) -> Error {
    Error::Output {
        file: "svg".into(),
        what: e.to_string(),
    }
}

/// Colour `k` of a categorical palette (colour-blind friendly, Okabe–Ito).
pub fn palette(k: usize) -> RGBColor {
    const C: [RGBColor; 8] = [
        RGBColor(0, 114, 178),
        RGBColor(213, 94, 0),
        RGBColor(0, 158, 115),
        RGBColor(204, 121, 167),
        RGBColor(230, 159, 0),
        RGBColor(86, 180, 233),
        RGBColor(0, 0, 0),
        RGBColor(240, 228, 66),
    ];
    C[k % C.len()]
}

fn range(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for x in v.filter(|x| x.is_finite()) {
        lo = lo.min(x);
        hi = hi.max(x);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 * (hi.abs() + 1.0) {
        return (lo - 0.5 * (lo.abs() + 1.0), hi + 0.5 * (hi.abs() + 1.0));
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

fn draw(area: &DrawingArea<SVGBackend, Shift>, c: &Chart) -> Result<()> {
    let (x0, x1) = range(c.series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
    let ys = c.series.iter().flat_map(|s| {
        s.points.iter().enumerate().flat_map(move |(k, p)| {
            let e = s
                .errors
                .as_ref()
                .and_then(|e| e.get(k))
                .copied()
                .unwrap_or(0.0);
            [p.1 - e, p.1 + e]
        })
    });
    let (y0, y1) = match &c.band {
        Some((lo, hi, _)) => range(ys.chain([*lo, *hi])),
        None => range(ys),
    };
    let mut chart = ChartBuilder::on(area)
        .caption(&c.title, (FONT, TITLE_SIZE))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(&c.x_label)
        .y_desc(&c.y_label)
        .x_labels(6)
        .y_labels(6)
        .label_style((FONT, LABEL_SIZE))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(err)?;
    if let Some((lo, hi, label)) = &c.band {
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(x0, *lo), (x1, *hi)],
                RGBColor(220, 220, 220).mix(0.6).filled(),
            )))
            .map_err(err)?
            .label(label.clone())
            .legend(|(x, y)| {
                Rectangle::new(
                    [(x, y - 5), (x + 15, y + 5)],
                    RGBColor(220, 220, 220).filled(),
                )
            });
    }
    for s in &c.series {
        let colour = s.colour;
        chart
            .draw_series(LineSeries::new(
                s.points.iter().copied(),
                colour.stroke_width(2),
            ))
            .map_err(err)?
            .label(s.label.clone())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 15, y)], colour.stroke_width(2))
            });
        if let Some(errors) = &s.errors {
            for (p, e) in s.points.iter().zip(errors) {
                if *e > 0.0 {
                    chart
                        .draw_series(std::iter::once(PathElement::new(
                            vec![(p.0, p.1 - e), (p.0, p.1 + e)],
                            colour.stroke_width(1),
                        )))
                        .map_err(err)?;
                }
            }
        }
        if s.markers {
            chart
                .draw_series(s.points.iter().map(|&p| Circle::new(p, 3, colour.filled())))
                .map_err(err)?;
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(180, 180, 180))
        .label_font((FONT, LABEL_SIZE))
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(err)?;
    Ok(())
}

/// Charts in a grid of `cols` columns, each `w` × `h` pixels, under a title.
pub fn figure(title: &str, charts: &[Chart], cols: usize, w: u32, h: u32) -> Result<String> {
    let cols = cols.max(1);
    let rows = charts.len().div_ceil(cols).max(1);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w * cols as u32, h * rows as u32 + 40))
            .into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let (head, body) = root.split_vertically(40);
        head.titled(title, (FONT, TITLE_SIZE + 2)).map_err(err)?;
        for (a, c) in body.split_evenly((rows, cols)).iter().zip(charts) {
            draw(a, c)?;
        }
        root.present().map_err(err)?;
    }
    Ok(svg)
}
