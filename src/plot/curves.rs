//! Line charts (stress–strain curves, calibration traces) and small multiples of them.

use super::style::{FONT, LABEL_SIZE, TITLE_SIZE};
use crate::error::{Error, Result};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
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
    /// Dashed line (references and markers that are not data).
    pub dashed: bool,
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
            dashed: false,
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
            dashed: false,
        }
    }
}

impl Series {
    /// A dashed line without markers.
    pub fn dashed(label: impl Into<String>, points: Vec<(f64, f64)>, colour: RGBColor) -> Series {
        Series {
            dashed: true,
            ..Series::line(label, points, colour)
        }
    }
}

/// One chart panel.
#[derive(Default)]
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
    /// x ticks at these values (e.g. the tested angles) instead of evenly spaced ones.
    pub x_ticks: Option<Vec<f64>>,
    /// One unit as long across as up (Mohr circles, sketches).
    pub equal_axes: bool,
    /// Values y cannot leave (0–100 for a share in %): error bars stop there.
    pub y_bounds: Option<(f64, f64)>,
}

fn err(e: impl std::fmt::Display) -> Error {
    Error::Output {
        file: "svg".into(),
        what: e.to_string(),
    }
}

/// Colour of member `k` of `n` ordered series (e.g. increasing θ): a sequential scale from
/// dark violet through blue and green to olive yellow (the viridis ramp without its palest end,
/// which vanishes on white), so that more series than the categorical palette holds stay
/// distinct and their order reads from the colour.
pub fn sequential(k: usize, n: usize) -> RGBColor {
    const RAMP: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (189.0, 223.0, 38.0),
    ];
    let t = if n > 1 {
        k as f64 / (n - 1) as f64
    } else {
        0.0
    } * (RAMP.len() - 1) as f64;
    let i = (t.floor() as usize).min(RAMP.len() - 2);
    let f = t - i as f64;
    let mix = |a: f64, b: f64| (a + f * (b - a)).round() as u8;
    let (a, b) = (RAMP[i], RAMP[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Colour of member `k` of `n` ordered series: the categorical palette while it has a colour
/// for each, the sequential scale beyond.
pub fn ordered(k: usize, n: usize) -> RGBColor {
    if n <= 8 { palette(k) } else { sequential(k, n) }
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
fn legend_corner(c: &Chart, x: (f64, f64), y: (f64, f64), plot: (u32, u32)) -> Legend {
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
    let mut count = |px: f64, py: f64| {
        for (n, &(_, cx, cy)) in counts.iter_mut().zip(&corners) {
            *n += usize::from(px >= cx && px <= cx + w && py >= cy && py <= cy + h);
        }
    };
    // A reference band is data for the eye too: a legend over it hides what the points are
    // judged against.
    if let Some((lo, hi, _)) = &c.band {
        for k in 0..=8 {
            let px = k as f64 / 8.0;
            for v in [*lo, 0.5 * (lo + hi), *hi] {
                count(px, (v - y.0) / (y.1 - y.0));
            }
        }
    }
    for s in &c.series {
        // Each point itself (a lone marker is data too), then samples along each segment.
        for p in &s.points {
            count((p.0 - x.0) / (x.1 - x.0), (p.1 - y.0) / (y.1 - y.0));
        }
        for pair in s.points.windows(2) {
            for k in 0..8 {
                let t = k as f64 / 8.0;
                let px = ((pair[0].0 + t * (pair[1].0 - pair[0].0)) - x.0) / (x.1 - x.0);
                let py = ((pair[0].1 + t * (pair[1].1 - pair[0].1)) - y.0) / (y.1 - y.0);
                count(px, py);
            }
        }
    }
    let best = (0..4).min_by_key(|&k| (counts[k], k)).unwrap_or(0);
    Legend {
        corner: corners[best].0.clone(),
        covers: counts[best],
        height: h,
    }
}

/// Characters of a legend label that fit a plot `plot_width` pixels wide: plotters lays the
/// legend box out from its widest label, and a box wider than the plot is clamped to the plot's
/// left edge, where every swatch lands on its text. Same estimate as [`legend_corner`].
fn legend_chars(plot_width: u32) -> usize {
    (plot_width.saturating_sub(50) / 7).max(8) as usize
}

/// `label`, cut to `chars` characters with an ellipsis when it is longer.
fn fitted(label: &str, chars: usize) -> String {
    if label.chars().count() <= chars {
        label.to_string()
    } else {
        let mut s: String = label.chars().take(chars - 1).collect();
        s.push('…');
        s
    }
}

/// Where a chart's legend goes.
struct Legend {
    /// The corner.
    corner: SeriesLabelPosition,
    /// Data samples it still covers there.
    covers: usize,
    /// Its height as a fraction of the plot's [-].
    height: f64,
}

/// The round step (1, 2 or 5 × 10^k) giving at most about `n` ticks over [lo, hi].
fn tick_step(lo: f64, hi: f64, n: usize) -> f64 {
    let raw = (hi - lo) / n.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag)
}

/// The largest round step (1, 2 or 5 × 10^k) that divides every value of `t` (to 1e-6).
fn dividing_step(t: &[f64]) -> f64 {
    // v is a multiple of s up to round-off (an absolute test on v/s would let a step far larger
    // than every tick "divide" them, v/s ≈ 0).
    let divides = |s: f64| {
        t.iter()
            .all(|v| (v - (v / s).round() * s).abs() <= 1e-9 * v.abs().max(s))
    };
    (-6..=6)
        .rev()
        .flat_map(|e| [5.0, 2.0, 1.0].map(|m| m * 10f64.powi(e)))
        .find(|&s| divides(s))
        .unwrap_or(1e-6)
}

/// A tick label with as many decimals as the tick spacing needs and no trailing zeros
/// ("100", "0.5", "2.5e-5" for tiny values).
fn tick_label(v: f64, step: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let decimals = (1.0 - step.abs().log10().floor()).clamp(0.0, 12.0) as usize;
    if decimals > 6 {
        return format!("{v:.1e}");
    }
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Runs of consecutive finite points: an undefined value (0/0 share, NaN) breaks the line
/// instead of being drawn as some number.
fn finite_runs(points: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
    let mut runs = vec![Vec::new()];
    for &p in points {
        if p.0.is_finite() && p.1.is_finite() {
            runs.last_mut().expect("one run at least").push(p);
        } else if !runs.last().expect("one run at least").is_empty() {
            runs.push(Vec::new());
        }
    }
    runs.retain(|r| !r.is_empty());
    runs
}

/// Marker `k` of a chart as pixel offsets of a filled polygon: circle, triangle, square, diamond,
/// then again (so overlapping series stay distinguishable).
fn marker_shape(k: usize) -> Vec<(i32, i32)> {
    match k % 4 {
        0 => (0..12)
            .map(|j| {
                let a = std::f64::consts::TAU * j as f64 / 12.0;
                (
                    (4.0 * a.cos()).round() as i32,
                    (4.0 * a.sin()).round() as i32,
                )
            })
            .collect(),
        1 => vec![(0, -5), (5, 4), (-5, 4)],
        2 => vec![(-4, -4), (4, -4), (4, 4), (-4, 4)],
        _ => vec![(0, -5), (5, 0), (0, 5), (-5, 0)],
    }
}

/// The chart layout every panel uses, over the given ranges.
fn build<'a, 'b>(
    area: &'a DrawingArea<SVGBackend<'b>, Shift>,
    title: &str,
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
) -> Result<ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>> {
    ChartBuilder::on(area)
        .caption(title, (FONT, TITLE_SIZE))
        .margin(10)
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d(x, y)
        .map_err(err)
}

/// `y` within the chart's `y_bounds`.
fn bounded(c: &Chart, y: f64) -> f64 {
    c.y_bounds.map_or(y, |(lo, hi)| y.clamp(lo, hi))
}

/// The chart type every panel draws on.
type Panel<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Where a panel's data and legend go: its x and y ranges, the legend's place, and the plotting
/// area's size in pixels.
struct Frame {
    x: (f64, f64),
    y: (f64, f64),
    legend: Legend,
    plot_px: (u32, u32),
}

fn draw(area: &DrawingArea<SVGBackend, Shift>, c: &Chart) -> Result<()> {
    let f = frame(area, c)?;
    let ((x0, x1), (y0, y1)) = (f.x, f.y);
    let mut chart = build(area, &c.title, x0..x1, y0..y1)?;
    mesh(&mut chart, c, f.x, f.y)?;
    if let Some(band) = &c.band {
        draw_band(&mut chart, band, f.x, f.plot_px)?;
    }
    let mut marked = 0;
    for s in &c.series {
        let shape = marked;
        marked += usize::from(s.markers);
        draw_series(&mut chart, c, s, shape, f.plot_px)?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(180, 180, 180))
        .label_font((FONT, LABEL_SIZE))
        .position(f.legend.corner)
        .draw()
        .map_err(err)?;
    Ok(())
}

/// The ranges of a panel's data (error bars and band included, within `y_bounds`), raised above
/// the data when the legend would hide some in every corner, and widened for equal axes.
fn frame(area: &DrawingArea<SVGBackend, Shift>, c: &Chart) -> Result<Frame> {
    let (mut x0, mut x1) = range(c.series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
    let ys = c.series.iter().flat_map(|s| {
        s.points.iter().enumerate().flat_map(move |(k, p)| {
            let e = s
                .errors
                .as_ref()
                .and_then(|e| e.get(k))
                .copied()
                .unwrap_or(0.0);
            [bounded(c, p.1 - e), bounded(c, p.1 + e)]
        })
    });
    let (mut y0, mut y1) = match &c.band {
        Some((lo, hi, _)) => range(ys.chain([*lo, *hi])),
        None => range(ys),
    };
    // When every corner's legend would hide data, raise the top of the y range by the legend's
    // height and put it there, above the data.
    let (aw, ah) = area.dim_in_pixel();
    let caption = if c.title.is_empty() {
        0
    } else {
        TITLE_SIZE + 10
    };
    let plot_px = (aw.saturating_sub(84), ah.saturating_sub(64 + caption));
    let mut legend = legend_corner(c, (x0, x1), (y0, y1), plot_px);
    if legend.covers > 0 && !c.equal_axes && legend.height < 0.6 {
        y1 += (y1 - y0) * legend.height / (1.0 - legend.height);
        legend.corner = SeriesLabelPosition::UpperRight;
    }
    if c.equal_axes {
        // Measure the plotting area on a scratch canvas (building draws the caption), then widen
        // one range so that a unit is as long across as up.
        let mut scratch = String::new();
        let (pw, ph) = {
            let a = SVGBackend::with_string(&mut scratch, area.dim_in_pixel()).into_drawing_area();
            build(&a, &c.title, x0..x1, y0..y1)?
                .plotting_area()
                .dim_in_pixel()
        };
        let aspect = ph.max(1) as f64 / pw.max(1) as f64;
        if aspect > (y1 - y0) / (x1 - x0) {
            let h = 0.5 * (x1 - x0) * aspect;
            (y0, y1) = (0.5 * (y0 + y1) - h, 0.5 * (y0 + y1) + h);
        } else {
            let h = 0.5 * (y1 - y0) / aspect;
            (x0, x1) = (0.5 * (x0 + x1) - h, 0.5 * (x0 + x1) + h);
        }
    }
    Ok(Frame {
        x: (x0, x1),
        y: (y0, y1),
        legend,
        plot_px,
    })
}

/// Axes, ticks and grid of a panel over the ranges `x`, `y`.
fn mesh(chart: &mut Panel, c: &Chart, (x0, x1): (f64, f64), (y0, y1): (f64, f64)) -> Result<()> {
    // Tick steps are round (1, 2, 5 × 10^k); requested x ticks are labelled on a round step that
    // divides them all, and the other ticks of that step stay unlabelled.
    let (x_step, x_count) = match c.x_ticks.as_deref() {
        Some(t) if t.len() > 1 => {
            let s = dividing_step(t);
            (s, ((x1 - x0) / s).ceil() as usize + 1)
        }
        _ => (tick_step(x0, x1, 6), 6),
    };
    let y_step = tick_step(y0, y1, 6);
    let labelled = |v: f64| {
        c.x_ticks.as_deref().is_none_or(|t| {
            t.len() < 2 || t.iter().any(|x| (x - v).abs() <= 1e-9 * (1.0 + x.abs()))
        })
    };
    chart
        .configure_mesh()
        .x_desc(&c.x_label)
        .y_desc(&c.y_label)
        .x_labels(x_count)
        .y_labels(6)
        .x_label_formatter(&|v| {
            if labelled(*v) {
                tick_label(*v, x_step)
            } else {
                String::new()
            }
        })
        // No labels beyond the values y can take (a share's axis raised to make room for the
        // legend above the data does not read "150 %").
        .y_label_formatter(&|v| {
            if c.y_bounds
                .is_some_and(|(lo, hi)| *v > hi + 1e-9 * hi.abs() || *v < lo - 1e-9 * lo.abs())
            {
                String::new()
            } else {
                tick_label(*v, y_step)
            }
        })
        .label_style((FONT, LABEL_SIZE))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(err)?;
    Ok(())
}

/// A reference band (e.g. a target ± tolerance) across the whole x range, with its legend entry.
fn draw_band<'a, 'b: 'a>(
    chart: &mut Panel<'a, 'b>,
    (lo, hi, label): &(f64, f64, String),
    (x0, x1): (f64, f64),
    plot_px: (u32, u32),
) -> Result<()> {
    chart
        .draw_series(std::iter::once(Rectangle::new(
            [(x0, *lo), (x1, *hi)],
            RGBColor(220, 220, 220).mix(0.6).filled(),
        )))
        .map_err(err)?
        .label(fitted(label, legend_chars(plot_px.0)))
        .legend(|(x, y)| {
            Rectangle::new(
                [(x, y - 5), (x + 15, y + 5)],
                RGBColor(220, 220, 220).filled(),
            )
        });
    Ok(())
}

/// One series: its line (broken at non-finite points), its legend entry, error bars and markers
/// of shape number `shape`.
fn draw_series<'a, 'b: 'a>(
    chart: &mut Panel<'a, 'b>,
    c: &Chart,
    s: &Series,
    shape: usize,
    plot_px: (u32, u32),
) -> Result<()> {
    let colour = s.colour;
    let runs = finite_runs(&s.points);
    for (k, run) in runs.iter().enumerate() {
        let drawn = if s.dashed {
            chart.draw_series(DashedLineSeries::new(
                run.iter().copied(),
                6,
                4,
                colour.stroke_width(2),
            ))
        } else {
            chart.draw_series(LineSeries::new(run.iter().copied(), colour.stroke_width(2)))
        }
        .map_err(err)?;
        // One legend entry per labelled series, on its first run.
        if k == 0 && !s.label.is_empty() {
            let (dashed, markers) = (s.dashed, s.markers);
            drawn
                .label(fitted(&s.label, legend_chars(plot_px.0)))
                .legend(move |(x, y)| {
                    // A solid line is two touching pieces, a dashed one two apart.
                    let gap = if dashed { 4 } else { 0 };
                    let mark = if markers {
                        marker_shape(shape)
                    } else {
                        vec![(0, 0)]
                    };
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (8 - gap / 2, 0)], colour.stroke_width(2))
                        + PathElement::new(vec![(8 + gap / 2, 0), (16, 0)], colour.stroke_width(2))
                        + Polygon::new(
                            mark.into_iter()
                                .map(|(a, b)| (a + 8, b))
                                .collect::<Vec<_>>(),
                            colour.filled(),
                        )
                });
        }
    }
    if let Some(errors) = &s.errors {
        for (p, e) in s.points.iter().zip(errors) {
            if *e > 0.0 && p.1.is_finite() {
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(p.0, bounded(c, p.1 - e)), (p.0, bounded(c, p.1 + e))],
                        colour.stroke_width(1),
                    )))
                    .map_err(err)?;
            }
        }
    }
    if s.markers {
        chart
            .draw_series(
                runs.iter().flatten().map(|&p| {
                    EmptyElement::at(p) + Polygon::new(marker_shape(shape), colour.filled())
                }),
            )
            .map_err(err)?;
    }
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

    /// A label far wider than its plot is cut so that the legend box fits: its text starts to
    /// the right of the swatch column (plotters clamps a too-wide box to the plot's left edge,
    /// text and swatches together, when it does not fit).
    #[test]
    fn a_legend_wider_than_its_plot_is_cut_and_keeps_its_swatches_off_the_text() {
        let long = "a very long legend label ".repeat(8);
        let chart = Chart {
            series: vec![Series::marked(
                &long,
                vec![(0.0, 0.0), (1.0, 1.0)],
                palette(0),
            )],
            ..Chart::default()
        };
        let svg = figure("", &[chart], 1, 640, 440).unwrap();
        let attr = |line: &str, name: &str| -> f64 {
            let at = line.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
            line[at..].split('"').next().unwrap().parse().unwrap()
        };
        let lines: Vec<&str> = svg.lines().collect();
        let boxed = lines
            .iter()
            .find(|l| l.starts_with("<rect") && l.contains("opacity=\"0.85\""))
            .unwrap();
        let k = lines
            .iter()
            .position(|l| l.starts_with("a very long"))
            .unwrap();
        let (box_x, text_x) = (attr(boxed, "x"), attr(lines[k - 1], "x"));
        assert!(text_x >= box_x + 30.0, "text at {text_x}, box at {box_x}");
        assert!(lines[k].ends_with('…') && lines[k].chars().count() < long.len());
    }

    #[test]
    fn requested_ticks_get_the_largest_round_step_that_divides_them() {
        assert_eq!(dividing_step(&[1.0, 1.25, 1.5, 1.75, 2.0]), 0.05);
        assert_eq!(dividing_step(&[0.0, 5.0, 10.0, 45.0, 90.0]), 5.0);
        assert_eq!(dividing_step(&[0.0, 15.0, 30.0, 60.0, 90.0]), 5.0);
        assert_eq!(dividing_step(&[1.0, 2.0]), 1.0);
    }

    #[test]
    fn the_sequential_scale_runs_from_its_first_to_its_last_colour() {
        assert_eq!(sequential(0, 10), RGBColor(68, 1, 84));
        assert_eq!(sequential(9, 10), RGBColor(189, 223, 38));
        assert_eq!(sequential(2, 5), RGBColor(33, 145, 140));
        let all: Vec<RGBColor> = (0..10).map(|k| sequential(k, 10)).collect();
        for w in all.windows(2) {
            assert_ne!(w[0], w[1]);
        }
        assert_eq!(ordered(3, 6), palette(3), "the palette while it lasts");
        assert_eq!(ordered(3, 10), sequential(3, 10));
    }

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
            ..Chart::default()
        };
        // The diagonal crosses the upper-right corner; the upper-left one is empty.
        let legend = legend_corner(&chart, (0.0, 50.0), (0.0, 50.0), (400, 300));
        assert!(matches!(legend.corner, SeriesLabelPosition::UpperLeft));
        assert_eq!(legend.covers, 0);
    }

    #[test]
    fn the_legend_avoids_a_lone_marker() {
        let chart = Chart {
            series: vec![Series::marked("one point", vec![(48.0, 48.0)], palette(0))],
            ..Chart::default()
        };
        let legend = legend_corner(&chart, (0.0, 50.0), (0.0, 50.0), (400, 300));
        assert!(matches!(legend.corner, SeriesLabelPosition::UpperLeft));
        assert_eq!(legend.covers, 0);
    }
}
