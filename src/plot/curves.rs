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

/// The legend corner that covers the fewest data: points along every curve (segments sampled) are
/// counted inside a box of the legend's rough size at each corner of a plot of `plot` pixels; ties
/// go to the first of upper right, upper left, lower right, lower left.
fn legend_corner(c: &Chart, x: (f64, f64), y: (f64, f64), plot: (u32, u32)) -> SeriesLabelPosition {
    let entries = c.series.len() + usize::from(c.band.is_some());
    let chars = c
        .series
        .iter()
        .map(|s| s.label.chars().count())
        .chain(c.band.iter().map(|b| b.2.chars().count()))
        .max()
        .unwrap_or(0);
    // Legend rows are ~18 px and its characters ~7 px at LABEL_SIZE, plus padding and the offset
    // from the corner.
    let w = ((50 + 7 * chars) as f64 / plot.0.max(1) as f64).min(1.0);
    let h = ((30 + 18 * entries) as f64 / plot.1.max(1) as f64).min(1.0);
    let corners = [
        (SeriesLabelPosition::UpperRight, 1.0 - w, 1.0 - h),
        (SeriesLabelPosition::UpperLeft, 0.0, 1.0 - h),
        (SeriesLabelPosition::LowerRight, 1.0 - w, 0.0),
        (SeriesLabelPosition::LowerLeft, 0.0, 0.0),
    ];
    let mut counts = [0usize; 4];
    for s in &c.series {
        for pair in s.points.windows(2) {
            for k in 0..8 {
                let t = k as f64 / 8.0;
                let px = ((pair[0].0 + t * (pair[1].0 - pair[0].0)) - x.0) / (x.1 - x.0);
                let py = ((pair[0].1 + t * (pair[1].1 - pair[0].1)) - y.0) / (y.1 - y.0);
                for (n, &(_, cx, cy)) in counts.iter_mut().zip(&corners) {
                    *n += usize::from(px >= cx && px <= cx + w && py >= cy && py <= cy + h);
                }
            }
        }
    }
    let best = (0..4).min_by_key(|&k| (counts[k], k)).unwrap_or(0);
    corners[best].0.clone()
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
    let corner = legend_corner(c, (x0, x1), (y0, y1), chart.plotting_area().dim_in_pixel());
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(180, 180, 180))
        .label_font((FONT, LABEL_SIZE))
        .position(corner)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_legend_avoids_a_rising_curve() {
        let chart = Chart {
            title: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            series: vec![Series::line(
                "rising",
                (0..=50).map(|k| (k as f64, k as f64)).collect(),
                palette(0),
            )],
            band: None,
        };
        // The diagonal crosses the upper-right corner; the upper-left one is empty.
        let corner = legend_corner(&chart, (0.0, 50.0), (0.0, 50.0), (400, 300));
        assert!(matches!(corner, SeriesLabelPosition::UpperLeft));
    }
}
