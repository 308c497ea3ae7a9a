//! Plots for reports (plotters), PNG or SVG by the file's extension, drawn with a font the
//! program ships (DejaVu Sans), so no system font is looked up (an SVG names the family
//! `sans-serif` and its viewer supplies the glyphs).
//!
//! A [`Chart`] holds any number of [`Series`], each drawn as a line (histories, deflection
//! lines) or as points (one value per cable, per mode); [`line_chart`] draws it into a file
//! and [`figure`] stacks several as panels on one x axis.

mod lines;
mod ticks;

use crate::{output, Error, Result};
use lines::{clip_line, clip_segment, decimate};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::register_font;
use std::borrow::Cow;
use std::path::Path;
use std::sync::OnceLock;
pub(crate) use ticks::significant;
use ticks::{log_tick_label, tick_label};

/// How a series is drawn.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Style {
    /// A polyline through the points in the order given.
    #[default]
    Line,
    /// A marker at each point, unconnected (e.g. stay tension against cable index).
    Points,
    /// Disconnected line segments, the points taken in pairs (0–1, 2–3, …): the members of
    /// a structure drawn in one colour.
    Segments,
}

/// One named series of a chart.
#[derive(Debug, Clone, Default)]
pub struct Series {
    /// Legend text (an empty name is shown as `series N` when a legend is drawn).
    pub name: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates (same length as `x`).
    pub y: Vec<f64>,
    /// Line or points.
    pub style: Style,
    /// Colour (red, green, blue); `None` takes the palette's colour for its place.
    pub colour: Option<(u8, u8, u8)>,
}

impl Series {
    /// A series drawn as a line.
    pub fn line(name: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Series {
            name: name.into(),
            x,
            y,
            style: Style::Line,
            colour: None,
        }
    }

    /// A series drawn as unconnected points.
    pub fn points(name: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Series {
            name: name.into(),
            x,
            y,
            style: Style::Points,
            colour: None,
        }
    }
}

/// A chart: title, axis labels, size and any number of series.
#[derive(Debug, Clone)]
pub struct Chart {
    /// Title above the plot.
    pub title: String,
    /// Label of the horizontal axis (with units).
    pub x_label: String,
    /// Label of the vertical axis (with units).
    pub y_label: String,
    /// The series, drawn in order (later ones on top).
    pub series: Vec<Series>,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Same scale on both axes (drawings of a structure); charts leave it off.
    pub equal_aspect: bool,
    /// Resolution the file records, dots per inch, so that a report places the figure at
    /// its intended size (width / dpi inches): a PNG's pHYs chunk, an SVG's width and
    /// height in millimetres. `None` records none (viewers then assume 96).
    pub dpi: Option<u32>,
    /// The x axis's range (low, high); `None` spans the data, padded. What lies outside is
    /// cut off at the axes.
    pub x_range: Option<(f64, f64)>,
    /// The y axis's range, as `x_range`.
    pub y_range: Option<(f64, f64)>,
    /// A logarithmic x axis (every x value and range bound must be positive).
    pub log_x: bool,
    /// A logarithmic y axis (a PSD), as `log_x`.
    pub log_y: bool,
    /// Width of lines, pixels of an 800-pixel image (scaled with the image as text is).
    pub line_width: f64,
}

impl Default for Chart {
    fn default() -> Self {
        Chart {
            title: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            series: Vec::new(),
            width: DEFAULT_SIZE.0,
            height: DEFAULT_SIZE.1,
            equal_aspect: false,
            dpi: None,
            x_range: None,
            y_range: None,
            log_x: false,
            log_y: false,
            line_width: DEFAULT_LINE_WIDTH,
        }
    }
}

/// Default image size, pixels (width, height).
pub const DEFAULT_SIZE: (u32, u32) = (1200, 800);

/// Accepted image sizes, pixels, in either direction.
pub const SIZE_RANGE: std::ops::RangeInclusive<u32> = 200..=8000;

/// Default width of lines, pixels of an 800-pixel image.
pub const DEFAULT_LINE_WIDTH: f64 = 3.0;

/// Accepted widths of lines.
pub const LINE_WIDTH_RANGE: std::ops::RangeInclusive<f64> = 0.25..=40.0;

/// Accepted resolutions, dots per inch.
pub const DPI_RANGE: std::ops::RangeInclusive<u32> = 10..=2400;

/// The file formats a chart is written in, chosen by the file name's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Format {
    Png,
    Svg,
}

impl Format {
    /// The format `path`'s extension names (either case); any other is an error.
    fn of(path: &Path) -> std::result::Result<Format, String> {
        let ext = path.extension().and_then(|e| e.to_str());
        match ext.map(str::to_ascii_lowercase).as_deref() {
            Some("png") => Ok(Format::Png),
            Some("svg") => Ok(Format::Svg),
            Some(e) => Err(format!(
                "'.{e}' is not an image format plot writes; end the file name in .png or .svg"
            )),
            None => Err("the file name has no extension; end it in .png or .svg".into()),
        }
    }
}

/// Colour-blind-friendly palette (Okabe–Ito, without yellow, which is unreadable on white).
const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(230, 159, 0),
    RGBColor(0, 0, 0),
];

/// Register the shipped font as `sans-serif`, once per process.
fn ensure_font() -> Result<()> {
    static FONT: OnceLock<std::result::Result<(), String>> = OnceLock::new();
    FONT.get_or_init(|| {
        let bad = |_| "plot: the shipped DejaVu Sans font could not be loaded".to_string();
        register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular()).map_err(bad)?;
        register_font("sans-serif", FontStyle::Bold, dejavu::sans::bold()).map_err(bad)
    })
    .clone()
    .map_err(Error::input)
}

/// Draw `chart` into the file `path`, a PNG or an SVG by its extension (written whole:
/// temporary file, then rename).
///
/// Every series must be non-empty, have as many `x` as `y` values and only finite values;
/// a chart needs at least one series. A legend is drawn when there is more than one series
/// or a series has a name. A line with more points than the plot has pixel columns is
/// drawn from the points each column shows (see [`decimate`]).
pub fn line_chart(path: &Path, chart: &Chart) -> Result<()> {
    render(path, "", &[chart], (chart.width, chart.height), chart.dpi)
}

/// Charts stacked as panels on one x axis in one image (deck acceleration, stay tension
/// and wheel forces over one time axis).
#[derive(Debug, Clone, Default)]
pub struct Figure {
    /// Title above the panels.
    pub title: String,
    /// The panels, top to bottom. Each keeps its title, y label, series, y range and log
    /// y axis; the x range is the first panel's `x_range` or spans every panel's data,
    /// the first panel's `log_x` and `line_width` hold for all, and only the bottom
    /// panel's x label is drawn.
    pub panels: Vec<Chart>,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Resolution the file records, as [`Chart::dpi`].
    pub dpi: Option<u32>,
}

/// Draw `fig` into the file `path`, as [`line_chart`] draws a chart.
pub fn figure(path: &Path, fig: &Figure) -> Result<()> {
    let panels: Vec<&Chart> = fig.panels.iter().collect();
    render(path, &fig.title, &panels, (fig.width, fig.height), fig.dpi)
}

/// Draw `panels` under `title` into the file `path` of `size` pixels.
fn render(
    path: &Path,
    title: &str,
    panels: &[&Chart],
    (w, h): (u32, u32),
    dpi: Option<u32>,
) -> Result<()> {
    let file = path.display();
    let fail = |msg: String| Error::input(format!("plot {file}: {msg}"));
    let format = Format::of(path).map_err(fail)?;
    check_image(w, h, dpi).map_err(fail)?;
    let n = panels.len();
    if n == 0 {
        return Err(fail("no panels to draw".into()));
    }
    let in_panel = |k: usize, msg: String| {
        if n > 1 {
            fail(format!("panel {k}: {msg}"))
        } else {
            fail(msg)
        }
    };
    for (k, c) in panels.iter().enumerate() {
        check(c).map_err(|m| in_panel(k, m))?;
    }
    ensure_font()?;
    // Text scales with the image so that small and large charts look alike; a panel
    // counts as half its height.
    let u = f64::from(w)
        .min(2.0 * f64::from(h) / n as f64)
        .min(f64::from(w.min(h)))
        / 800.0;
    // every panel takes the figure's x axis and line width, the first panel's
    let first = panels[0];
    let mut logged = Vec::with_capacity(n);
    for (k, &c) in panels.iter().enumerate() {
        let figures = c.x_range == first.x_range
            && c.log_x == first.log_x
            && c.line_width == first.line_width;
        let mut p = if figures {
            Cow::Borrowed(c)
        } else {
            Cow::Owned(Chart {
                x_range: first.x_range,
                log_x: first.log_x,
                line_width: first.line_width,
                ..c.clone()
            })
        };
        if p.log_x || p.log_y {
            p = Cow::Owned(log_axes(&p).map_err(|m| in_panel(k, m))?);
        }
        logged.push(p);
    }
    // the panels' common x range
    let shared = (n > 1).then(|| match logged[0].x_range {
        Some((lo, hi)) => lo..hi,
        None => padded_range(
            logged
                .iter()
                .flat_map(|c| c.series.iter().flat_map(|s| s.x.iter().copied())),
        ),
    });
    let mut framed = Vec::with_capacity(n);
    for (k, c) in logged.iter().enumerate() {
        let (xr, yr, legend) = frame(c, shared.clone(), u).map_err(|m| in_panel(k, m))?;
        framed.push(Panel {
            chart: c,
            xr,
            yr,
            legend,
            bottom: k + 1 == n,
            right: 0,
        });
    }
    // stacked plots line up: each keeps room for the widest legend beside a plot
    let right = framed
        .iter()
        .map(|p| match p.legend {
            Legend::Outside(w) => w,
            _ => 0,
        })
        .max()
        .unwrap_or(0);
    framed.iter_mut().for_each(|p| p.right = right);
    let failed = |e: String| fail(format!("drawing failed: {e}"));
    let bytes = match format {
        Format::Png => {
            let mut rgb = vec![255u8; w as usize * h as usize * 3];
            {
                let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
                draw_panels(&root, title, framed, Joins::Apart, u)
                    .map_err(|e| failed(e.to_string()))?;
                root.present().map_err(|e| failed(e.to_string()))?;
            }
            encode_png(&rgb, w, h, dpi).map_err(fail)?
        }
        Format::Svg => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
                draw_panels(&root, title, framed, Joins::Joined, u)
                    .map_err(|e| failed(e.to_string()))?;
                root.present().map_err(|e| failed(e.to_string()))?;
            }
            svg_physical_size(svg, w, h, dpi).into_bytes()
        }
    };
    output::write_atomic(path, &bytes)
}

/// A chart ready to draw: on its axes' scales, with its ranges and its legend's place.
struct Panel<'a> {
    chart: &'a Chart,
    xr: std::ops::Range<f64>,
    yr: std::ops::Range<f64>,
    legend: Legend,
    /// The bottom panel (or the only chart), which carries the x axis's label.
    bottom: bool,
    /// Pixels kept right of the plot for legends there (the same in every panel).
    right: u32,
}

/// The ranges of `chart` (x `shared` by panels, if given) and its legend's place.
fn frame(
    chart: &Chart,
    shared: Option<std::ops::Range<f64>>,
    u: f64,
) -> std::result::Result<(std::ops::Range<f64>, std::ops::Range<f64>, Legend), String> {
    let range = |given: Option<(f64, f64)>, values: &dyn Fn(&Series) -> &[f64]| match given {
        Some((lo, hi)) => lo..hi,
        None => padded_range(chart.series.iter().flat_map(|s| values(s).iter().copied())),
    };
    let x0 = shared.unwrap_or_else(|| range(chart.x_range, &|s| &s.x));
    let y0 = range(chart.y_range, &|s| &s.y);
    let (mut xr, mut yr) = (x0.clone(), y0.clone());
    if chart.equal_aspect {
        equalise(&mut xr, &mut yr, chart, 0);
    }
    // The legend goes in the corner with the fewest points, or, when every corner has
    // some, to the right of the plot (which then narrows).
    let legend = if chart.series.len() > 1 || chart.series.iter().any(|s| !s.name.is_empty()) {
        match legend_corner(chart, &xr, &yr) {
            (corner, 0) => Legend::Inside(corner),
            _ => {
                let width = legend_width(chart, u);
                if chart.equal_aspect {
                    (xr, yr) = (x0, y0);
                    equalise(&mut xr, &mut yr, chart, width);
                }
                Legend::Outside(width)
            }
        }
    } else {
        Legend::Off
    };
    for (axis, r) in [("x", &xr), ("y", &yr)] {
        if !(r.end - r.start).is_finite() {
            return Err(format!("the {axis} values span too wide a range to plot"));
        }
    }
    Ok((xr, yr, legend))
}

/// Draw the title and the panels, stacked, on `root`.
fn draw_panels<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    panels: Vec<Panel>,
    joins: Joins,
    u: f64,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let area = if title.is_empty() {
        root.clone()
    } else {
        let size = (34.0 * u).round() as i32;
        root.titled(title, ("sans-serif", size, FontStyle::Bold))?
    };
    let n = panels.len();
    for (p, a) in panels.into_iter().zip(area.split_evenly((n, 1))) {
        draw(&a, p, joins, u, n > 1)?;
    }
    Ok(())
}

/// `svg` with its width and height in millimetres at `dpi` (the view box stays in pixels),
/// or as drawn without a resolution.
fn svg_physical_size(svg: String, w: u32, h: u32, dpi: Option<u32>) -> String {
    let Some(dpi) = dpi else { return svg };
    let mm = |px: u32| f64::from(px) / f64::from(dpi) * 25.4;
    // plotters opens the document with exactly this, the view box following
    let drawn = format!("<svg width=\"{w}\" height=\"{h}\"");
    let sized = format!("<svg width=\"{:.2}mm\" height=\"{:.2}mm\"", mm(w), mm(h));
    svg.replacen(&drawn, &sized, 1)
}

/// `chart` with the values and ranges of its logarithmic axes replaced by their base-10
/// logarithms (drawn on linear axes whose ticks read 10^v); a value or bound that is not
/// positive is an error naming it.
fn log_axes(chart: &Chart) -> std::result::Result<Chart, String> {
    let mut c = chart.clone();
    let log = |v: &mut [f64], axis: &str, name: &str| {
        if let Some(k) = v.iter().position(|&a| a <= 0.0) {
            return Err(format!(
                "series '{name}' has {axis}[{k}] = {}, which the logarithmic {axis} axis cannot show",
                v[k]
            ));
        }
        v.iter_mut().for_each(|a| *a = a.log10());
        Ok(())
    };
    for (i, s) in c.series.iter_mut().enumerate() {
        let name = label(s, i);
        if chart.log_x {
            log(&mut s.x, "x", &name)?;
        }
        if chart.log_y {
            log(&mut s.y, "y", &name)?;
        }
    }
    for (on, axis, r) in [
        (c.log_x, "x", &mut c.x_range),
        (c.log_y, "y", &mut c.y_range),
    ] {
        if let (true, Some((lo, hi))) = (on, *r) {
            if lo <= 0.0 {
                return Err(format!(
                    "{axis}_range [{lo}, {hi}] must be positive on a logarithmic axis"
                ));
            }
            *r = Some((lo.log10(), hi.log10()));
        }
    }
    Ok(c)
}

/// Widen the narrower range so that one unit spans as many pixels on both axes (the plot
/// area is the image less the margins and label areas `draw` reserves, and less
/// `legend` pixels on the right for a legend outside).
fn equalise(
    xr: &mut std::ops::Range<f64>,
    yr: &mut std::ops::Range<f64>,
    chart: &Chart,
    legend: u32,
) {
    let u = f64::from(chart.height.min(chart.width)) / 800.0;
    let title = if chart.title.is_empty() { 0.0 } else { 50.0 };
    let w = f64::from(chart.width) - u * (48.0 + 120.0) - f64::from(legend);
    let h = f64::from(chart.height) - u * (48.0 + 70.0 + title);
    let (sx, sy) = ((xr.end - xr.start) / w, (yr.end - yr.start) / h);
    let widen = |r: &mut std::ops::Range<f64>, len: f64| {
        let c = 0.5 * (r.start + r.end);
        *r = (c - 0.5 * len)..(c + 0.5 * len);
    };
    if sx > sy {
        widen(yr, sx * h);
    } else {
        widen(xr, sy * w);
    }
}

/// Validate an image's size and resolution.
fn check_image(w: u32, h: u32, dpi: Option<u32>) -> std::result::Result<(), String> {
    if let Some(dpi) = dpi.filter(|d| !DPI_RANGE.contains(d)) {
        return Err(format!(
            "dpi {dpi} is out of range; it must be {} to {}",
            DPI_RANGE.start(),
            DPI_RANGE.end()
        ));
    }
    if !SIZE_RANGE.contains(&w) || !SIZE_RANGE.contains(&h) {
        return Err(format!(
            "size {w}x{h} is out of range; width and height must be {} to {} pixels",
            SIZE_RANGE.start(),
            SIZE_RANGE.end()
        ));
    }
    Ok(())
}

/// Validate a chart before drawing; the message names the offending series.
fn check(chart: &Chart) -> std::result::Result<(), String> {
    for (axis, r) in [("x", chart.x_range), ("y", chart.y_range)] {
        if let Some((lo, hi)) = r {
            if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                return Err(format!(
                    "{axis}_range [{lo}, {hi}] must be two finite values, the low one first"
                ));
            }
        }
    }
    if !LINE_WIDTH_RANGE.contains(&chart.line_width) {
        return Err(format!(
            "line width {} is out of range; it must be {} to {} pixels",
            chart.line_width,
            LINE_WIDTH_RANGE.start(),
            LINE_WIDTH_RANGE.end()
        ));
    }
    if chart.series.is_empty() {
        return Err("no series to draw".into());
    }
    for (i, s) in chart.series.iter().enumerate() {
        let name = label(s, i);
        if s.x.len() != s.y.len() {
            return Err(format!(
                "series '{name}' has {} x values but {} y values",
                s.x.len(),
                s.y.len()
            ));
        }
        if s.x.is_empty() {
            return Err(format!("series '{name}' is empty"));
        }
        if s.style == Style::Segments && s.x.len() % 2 == 1 {
            return Err(format!(
                "series '{name}' draws segments from pairs of points but has {} points",
                s.x.len()
            ));
        }
        for (axis, v) in [("x", &s.x), ("y", &s.y)] {
            if let Some(k) = v.iter().position(|a| !a.is_finite()) {
                return Err(format!("series '{name}' has {axis}[{k}] = {}", v[k]));
            }
        }
    }
    Ok(())
}

/// The name shown for series `i`.
fn label(s: &Series, i: usize) -> String {
    if s.name.is_empty() {
        format!("series {}", i + 1)
    } else {
        s.name.clone()
    }
}

/// A padded axis range covering `values` (finite, at least one): 4% of the span each side,
/// or ±10% of the value (±1 about zero) when all values are equal.
fn padded_range(values: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    let span = hi - lo;
    let pad = if span > 0.0 && span.is_finite() {
        0.04 * span
    } else if lo == 0.0 {
        1.0
    } else {
        0.1 * lo.abs()
    };
    // Values near f64::MAX would overflow to infinity when padded: keep them finite.
    (lo - pad).max(f64::MIN)..(hi + pad).min(f64::MAX)
}

/// How a line's segments are drawn.
#[derive(Debug, Clone, Copy)]
enum Joins {
    /// As one polyline (SVG: the viewer joins the segments, its miter limit capping sharp
    /// turns).
    Joined,
    /// Each segment on its own (bitmaps: plotters outlines a wide polyline with unlimited
    /// miters, so a sharp reversal, which a dense history has at every column, shoots a
    /// spike far past the data and leaves gaps in its band).
    Apart,
}

/// Where the legend goes.
enum Legend {
    /// No legend (one unnamed series).
    Off,
    /// In a corner of the plot.
    Inside(SeriesLabelPosition),
    /// Right of the plot, in a margin this many pixels wide.
    Outside(u32),
}

/// The width of the legend box, pixels: its widest label, the marker and the margins
/// `draw` gives it.
fn legend_width(chart: &Chart, u: f64) -> u32 {
    let font = ("sans-serif", (20.0 * u).round()).into_font();
    let text = chart
        .series
        .iter()
        .enumerate()
        .map(|(i, s)| font.box_size(&label(s, i)).map_or(0, |b| b.0))
        .max()
        .unwrap_or(0);
    // marker 28, the gap after it, the box's margins of 12 each side and a gap of 16 from
    // the plot, at an 800-pixel image
    text + (u * (28.0 + 10.0 + 24.0 + 16.0)).round() as u32
}

/// Draw one chart (a panel of a figure if `stacked`) on `root`, text scaled by `u`.
fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    panel: Panel,
    joins: Joins,
    u: f64,
    stacked: bool,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let Panel {
        chart,
        xr,
        yr,
        legend,
        bottom,
        right,
    } = panel;
    let px = |p: f64| (p * u).round() as i32;
    let mut builder = ChartBuilder::on(root);
    if !chart.title.is_empty() {
        // Without a title no space is reserved for one; a panel's is smaller.
        let size = if stacked { px(24.0) } else { px(34.0) };
        builder.caption(
            &chart.title,
            // (plotters' `.style()` keeps the regular face; a (family, size, style) tuple
            // loads the bold one.)
            ("sans-serif", size, FontStyle::Bold),
        );
    }
    let right = px(24.0) + right as i32;
    // panels above the bottom one show the x axis's ticks only
    let x_area = if bottom { px(70.0) } else { px(40.0) };
    let x_desc = if bottom { chart.x_label.as_str() } else { "" };
    let mut cc = builder
        .margin(if stacked { px(12.0) } else { px(24.0) })
        .margin_right(right)
        .x_label_area_size(x_area)
        .y_label_area_size(px(120.0))
        .build_cartesian_2d(xr.clone(), yr.clone())?;

    let (xstep, ystep) = ((xr.end - xr.start) / 10.0, (yr.end - yr.start) / 10.0);
    let (log_x, log_y) = (chart.log_x, chart.log_y);
    let xfmt = move |v: &f64| {
        if log_x {
            log_tick_label(*v)
        } else {
            tick_label(*v, xstep)
        }
    };
    let yfmt = move |v: &f64| {
        if log_y {
            log_tick_label(*v)
        } else {
            tick_label(*v, ystep)
        }
    };
    // on a logarithmic axis, about one label a decade
    let labels = |on: bool, r: &std::ops::Range<f64>| {
        if on {
            ((r.end - r.start).ceil() as usize + 1).clamp(3, 12)
        } else {
            10
        }
    };
    cc.configure_mesh()
        .x_labels(labels(log_x, &xr))
        .y_labels(labels(log_y, &yr))
        .x_desc(x_desc)
        .y_desc(&chart.y_label)
        .axis_desc_style(("sans-serif", px(24.0)))
        .label_style(("sans-serif", px(19.0)))
        .x_label_formatter(&xfmt)
        .y_label_formatter(&yfmt)
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(205, 205, 205))
        .draw()?;

    let stroke = (chart.line_width * u).round().max(1.0) as u32;
    let radius = px(5.0).max(2);
    let columns = cc.plotting_area().dim_in_pixel().0;
    for (i, s) in chart.series.iter().enumerate() {
        let colour = colour_of(s, i);
        let pts = s.x.iter().copied().zip(s.y.iter().copied());
        let drawn = match s.style {
            Style::Line => {
                let runs = clip_line(&decimate(&s.x, &s.y, &xr, columns), &xr, &yr);
                let style = colour.stroke_width(stroke);
                match joins {
                    Joins::Joined => {
                        cc.draw_series(runs.into_iter().map(|run| PathElement::new(run, style)))?
                    }
                    Joins::Apart => cc.draw_series(
                        runs.iter()
                            .flat_map(|run| run.windows(2))
                            .map(|w| PathElement::new(w.to_vec(), style)),
                    )?,
                }
            }
            Style::Points => cc.draw_series(
                pts.filter(|p| clip_segment(*p, *p, &xr, &yr).is_some())
                    .map(|p| Circle::new(p, radius, colour.filled())),
            )?,
            Style::Segments => {
                let p: Vec<(f64, f64)> = pts.collect();
                let thin = (stroke / 2).max(1);
                cc.draw_series(
                    p.chunks(2)
                        .filter_map(|c| clip_segment(c[0], c[1], &xr, &yr))
                        .map(|(a, b)| PathElement::new(vec![a, b], colour.stroke_width(thin))),
                )?
            }
        };
        drawn
            .label(label(s, i))
            .legend(move |(x, y)| match s.style {
                Style::Line | Style::Segments => {
                    PathElement::new(vec![(x, y), (x + px(28.0), y)], colour.stroke_width(stroke))
                        .into_dyn()
                }
                Style::Points => Circle::new((x + px(14.0), y), radius, colour.filled()).into_dyn(),
            });
    }
    let position = match legend {
        Legend::Off => return Ok(()),
        Legend::Inside(corner) => corner,
        Legend::Outside(width) => {
            // plotters clips a legend to the plot, so this one is drawn on the image
            // (the plot's pixel range is the image's; `root` may be a panel of it)
            let (xs, ys) = cc.plotting_area().get_pixel_range();
            let base = root.get_base_pixel();
            let (x0, y0) = (xs.end - base.0 + px(16.0), ys.start - base.1);
            let (pad, row) = (px(12.0), px(30.0));
            let x1 = x0 + width as i32 - px(16.0);
            let y1 = y0 + 2 * pad + row * chart.series.len() as i32;
            root.draw(&Rectangle::new([(x0, y0), (x1, y1)], WHITE.filled()))?;
            root.draw(&Rectangle::new([(x0, y0), (x1, y1)], BLACK.stroke_width(1)))?;
            for (i, s) in chart.series.iter().enumerate() {
                let colour = colour_of(s, i);
                let y = y0 + pad + row * i as i32 + row / 2;
                let x = x0 + pad;
                match s.style {
                    Style::Points => {
                        root.draw(&Circle::new((x + px(14.0), y), radius, colour.filled()))?
                    }
                    Style::Line | Style::Segments => root.draw(&PathElement::new(
                        vec![(x, y), (x + px(28.0), y)],
                        colour.stroke_width(stroke),
                    ))?,
                }
                root.draw(&Text::new(
                    label(s, i),
                    (x + px(38.0), y - px(11.0)),
                    ("sans-serif", px(20.0)).into_font(),
                ))?;
            }
            return Ok(());
        }
    };
    cc.configure_series_labels()
        .position(position)
        .label_font(("sans-serif", px(20.0)))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .margin(px(12.0))
        .draw()?;
    Ok(())
}

/// The colour series `i` is drawn in: its own, or the palette's for its place.
fn colour_of(s: &Series, i: usize) -> RGBColor {
    s.colour
        .map_or(PALETTE[i % PALETTE.len()], |(r, g, b)| RGBColor(r, g, b))
}

/// The corner of the plot where the legend hides the fewest data points, and their count:
/// count the points in a box of a quarter of each range at every corner (upper right wins
/// ties).
fn legend_corner(
    chart: &Chart,
    xr: &std::ops::Range<f64>,
    yr: &std::ops::Range<f64>,
) -> (SeriesLabelPosition, usize) {
    let quarter = |r: &std::ops::Range<f64>, v: f64| {
        let t = (v - r.start) / (r.end - r.start);
        ((0.0..0.25).contains(&t), t > 0.75 && t <= 1.0)
    };
    // Upper right, upper left, lower right, lower left.
    let mut n = [0usize; 4];
    for s in &chart.series {
        for (&x, &y) in s.x.iter().zip(&s.y) {
            let ((left, right), (low, high)) = (quarter(xr, x), quarter(yr, y));
            for (k, hit) in [high && right, high && left, low && right, low && left]
                .into_iter()
                .enumerate()
            {
                n[k] += usize::from(hit);
            }
        }
    }
    let best = (0..4).min_by_key(|&k| n[k]).unwrap_or(0);
    let corner = match best {
        1 => SeriesLabelPosition::UpperLeft,
        2 => SeriesLabelPosition::LowerRight,
        3 => SeriesLabelPosition::LowerLeft,
        _ => SeriesLabelPosition::UpperRight,
    };
    (corner, n[best])
}

/// Encode an RGB8 buffer as PNG bytes, recording `dpi` (as pixels per metre) if given.
fn encode_png(
    rgb: &[u8],
    w: u32,
    h: u32,
    dpi: Option<u32>,
) -> std::result::Result<Vec<u8>, String> {
    let mut bytes = Vec::new();
    let mut enc = png::Encoder::new(&mut bytes, w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    if let Some(dpi) = dpi {
        let per_metre = (f64::from(dpi) / 0.0254).round() as u32;
        enc.set_pixel_dims(Some(png::PixelDimensions {
            xppu: per_metre,
            yppu: per_metre,
            unit: png::Unit::Meter,
        }));
    }
    // Charts are mostly flat colour: adaptive filtering with strong compression makes
    // the files several times smaller for a few milliseconds more.
    enc.set_compression(png::Compression::Best);
    enc.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
    let err = |e: png::EncodingError| format!("PNG encoding failed: {e}");
    let mut writer = enc.write_header().map_err(err)?;
    writer.write_image_data(rgb).map_err(err)?;
    writer.finish().map_err(err)?;
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    fn tmp_dir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("stayrail-plot-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// Width and height from the IHDR chunk of a PNG file.
    fn png_size(bytes: &[u8]) -> (u32, u32) {
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "not a PNG");
        let be = |b: &[u8]| u32::from_be_bytes(b.try_into().unwrap());
        (be(&bytes[16..20]), be(&bytes[20..24]))
    }

    /// Count the pixels of each distinct colour in a decoded RGB8 PNG.
    fn colours(bytes: &[u8]) -> std::collections::HashMap<[u8; 3], usize> {
        let mut n = std::collections::HashMap::new();
        for p in rgb_of(bytes).chunks(3) {
            *n.entry([p[0], p[1], p[2]]).or_insert(0) += 1;
        }
        n
    }

    /// The RGB8 pixels of a PNG file's bytes, row by row.
    fn rgb_of(bytes: &[u8]) -> Vec<u8> {
        let mut dec = png::Decoder::new(std::io::Cursor::new(bytes))
            .read_info()
            .unwrap();
        let mut buf = vec![0; dec.output_buffer_size()];
        let info = dec.next_frame(&mut buf).unwrap();
        assert_eq!(info.color_type, png::ColorType::Rgb);
        buf.truncate(info.buffer_size());
        buf
    }

    fn sample() -> Chart {
        let x: Vec<f64> = (0..=100).map(|i| i as f64 * 3.0).collect();
        Chart {
            title: "Deck vertical displacement".into(),
            x_label: "x (m)".into(),
            y_label: "uz (m)".into(),
            series: vec![
                Series::line(
                    "left plane",
                    x.clone(),
                    x.iter().map(|v| -0.3 * (v / 95.0).sin().abs()).collect(),
                ),
                Series::line(
                    "right plane",
                    x.clone(),
                    x.iter().map(|v| -0.25 * (v / 95.0).sin().abs()).collect(),
                ),
                Series::points("anchors", vec![30.0, 150.0, 270.0], vec![-0.1, 0.0, -0.1]),
            ],
            ..Chart::default()
        }
    }

    #[test]
    fn draws_a_png_of_the_requested_size_with_every_series() {
        let dir = tmp_dir("draw");
        let f = dir.join("sub/deck.png");
        line_chart(&f, &sample()).unwrap();
        let bytes = std::fs::read(&f).unwrap();
        assert_eq!(png_size(&bytes), (1200, 800));
        assert!(!output::tmp_path(&f).exists());
        let n = colours(&bytes);
        // Mostly white background, but each series' colour is really drawn.
        assert!(n[&[255, 255, 255]] < 1200 * 800 * 95 / 100);
        for c in &PALETTE[..3] {
            let k = n.get(&[c.0, c.1, c.2]).copied().unwrap_or(0);
            assert!(k > 100, "colour {c:?} drawn on only {k} pixels");
        }
        let small = Chart {
            width: 600,
            height: 400,
            ..sample()
        };
        line_chart(&f, &small).unwrap();
        assert_eq!(png_size(&std::fs::read(&f).unwrap()), (600, 400));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn constant_and_single_point_series_are_drawn() {
        let dir = tmp_dir("const");
        let f = dir.join("c.png");
        for y in [0.0, 5.0e6] {
            let c = Chart {
                series: vec![Series::points("", vec![1.0, 2.0, 3.0], vec![y; 3])],
                ..Chart::default()
            };
            line_chart(&f, &c).unwrap();
            let c = Chart {
                series: vec![Series::line("", vec![2.0], vec![y])],
                ..Chart::default()
            };
            line_chart(&f, &c).unwrap();
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn bad_charts_are_errors_naming_the_series() {
        let f = Path::new("out/bad.png");
        let err = |c: &Chart| line_chart(f, c).unwrap_err().to_string();
        let with = |s: Series| Chart {
            series: vec![Series::line("ok", vec![0.0], vec![0.0]), s],
            ..Chart::default()
        };
        assert_eq!(
            err(&Chart::default()),
            "plot out/bad.png: no series to draw"
        );
        assert_eq!(
            err(&with(Series::line("tension", vec![], vec![]))),
            "plot out/bad.png: series 'tension' is empty"
        );
        assert_eq!(
            err(&with(Series::line("", vec![1.0, 2.0], vec![1.0]))),
            "plot out/bad.png: series 'series 2' has 2 x values but 1 y values"
        );
        assert_eq!(
            err(&with(Series::line(
                "uz",
                vec![0.0, 1.0],
                vec![0.0, f64::NAN]
            ))),
            "plot out/bad.png: series 'uz' has y[1] = NaN"
        );
        assert_eq!(
            err(&with(Series::points(
                "uz",
                vec![f64::NEG_INFINITY],
                vec![0.0]
            ))),
            "plot out/bad.png: series 'uz' has x[0] = -inf"
        );
        assert_eq!(
            err(&Chart {
                width: 10,
                ..sample()
            }),
            "plot out/bad.png: size 10x800 is out of range; width and height must be 200 to 8000 pixels"
        );
        assert!(!f.exists());
    }

    #[test]
    fn ranges_are_padded_and_never_empty() {
        let r = padded_range([0.0, 10.0].into_iter());
        assert!((r.start + 0.4).abs() < 1e-12 && (r.end - 10.4).abs() < 1e-12);
        assert_eq!(padded_range([0.0].into_iter()), -1.0..1.0);
        assert_eq!(padded_range([-5.0, -5.0].into_iter()), -5.5..-4.5);
        let r = padded_range([f64::MAX, -f64::MAX].into_iter());
        assert!(r.start.is_finite() && r.end.is_finite() && r.start < r.end);
    }

    #[test]
    fn the_legend_goes_where_the_data_is_not() {
        let chart = |x: Vec<f64>, y: Vec<f64>| Chart {
            series: vec![Series::line("a", x, y)],
            ..Chart::default()
        };
        let corner = |c: &Chart| {
            let xr = padded_range(c.series[0].x.iter().copied());
            let yr = padded_range(c.series[0].y.iter().copied());
            legend_corner(c, &xr, &yr).0
        };
        let rising: Vec<f64> = (0..=10).map(f64::from).collect();
        let falling: Vec<f64> = rising.iter().map(|v| 10.0 - v).collect();
        assert!(matches!(
            corner(&chart(rising.clone(), rising.clone())),
            SeriesLabelPosition::UpperLeft
        ));
        assert!(matches!(
            corner(&chart(rising.clone(), falling)),
            SeriesLabelPosition::UpperRight
        ));
        // A sagging deck line: the top corners are taken, the bottom ones are free.
        let sag: Vec<f64> = rising.iter().map(|v| -(v * (10.0 - v))).collect();
        assert!(matches!(
            corner(&chart(rising, sag)),
            SeriesLabelPosition::LowerRight
        ));
    }

    /// Requirement: segment series draw pairs of points (a structure), an odd count is an
    /// error naming the series, and equal aspect keeps a square square.
    #[test]
    fn segments_and_equal_aspect() {
        let dir = tmp_dir("segments");
        let square = Series {
            name: "frame".into(),
            x: vec![0.0, 10.0, 10.0, 10.0, 10.0, 0.0, 0.0, 0.0],
            y: vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 0.0],
            style: Style::Segments,
            colour: None,
        };
        let chart = Chart {
            series: vec![square.clone()],
            equal_aspect: true,
            ..Chart::default()
        };
        let f = dir.join("frame.png");
        line_chart(&f, &chart).unwrap();
        let n = colours(&std::fs::read(&f).unwrap());
        assert!(
            n.get(&[PALETTE[0].0, PALETTE[0].1, PALETTE[0].2])
                .copied()
                .unwrap_or(0)
                > 100
        );
        let (mut xr, mut yr) = (0.0..10.0, 0.0..1.0);
        equalise(&mut xr, &mut yr, &chart, 0);
        let u = 1.0;
        let w = 1200.0 - u * 168.0;
        let h = 800.0 - u * 118.0;
        assert!(((xr.end - xr.start) / w - (yr.end - yr.start) / h).abs() < 1e-12);
        let odd = Chart {
            series: vec![Series {
                x: vec![0.0, 1.0, 2.0],
                y: vec![0.0, 1.0, 2.0],
                ..square
            }],
            ..Chart::default()
        };
        assert_eq!(
            line_chart(&dir.join("odd.png"), &odd)
                .unwrap_err()
                .to_string(),
            format!(
                "plot {}: series 'frame' draws segments from pairs of points but has 3 points",
                dir.join("odd.png").display()
            )
        );
    }

    /// Requirement (issue 15 §3): the format follows the file's extension, PNG or SVG (in
    /// either case); an SVG holds its series' names as text; any other extension, or none,
    /// is refused naming it, and nothing is written.
    #[test]
    fn the_format_follows_the_extension() {
        let dir = tmp_dir("format");
        let png = dir.join("deck.PNG");
        line_chart(&png, &sample()).unwrap();
        assert_eq!(png_size(&std::fs::read(&png).unwrap()), (1200, 800));
        let svg = dir.join("deck.svg");
        let smaller = Chart {
            width: 900,
            height: 600,
            ..sample()
        };
        line_chart(&svg, &smaller).unwrap();
        let text = std::fs::read_to_string(&svg).unwrap();
        assert!(
            text.starts_with("<svg width=\"900\" height=\"600\" viewBox=\"0 0 900 600\""),
            "{}",
            &text[..text.len().min(120)]
        );
        for name in ["left plane", "right plane", "anchors"] {
            assert!(text.contains(name), "the SVG lacks the series name {name}");
        }
        for (file, msg) in [
            (
                "a.jpg",
                "'.jpg' is not an image format plot writes; end the file name in .png or .svg",
            ),
            (
                "a",
                "the file name has no extension; end it in .png or .svg",
            ),
        ] {
            let f = dir.join(file);
            assert_eq!(
                line_chart(&f, &sample()).unwrap_err().to_string(),
                format!("plot {}: {msg}", f.display())
            );
            assert!(!f.exists());
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Requirement (§3): a chart's dpi is recorded, as pixels per metre in a PNG's pHYs
    /// chunk and as a width and height in millimetres in an SVG; without one neither is.
    #[test]
    fn the_resolution_is_recorded() {
        let dir = tmp_dir("dpi");
        let at300 = Chart {
            dpi: Some(300),
            ..sample()
        };
        let png = dir.join("a.png");
        let phys = |f: &Path| {
            let b = std::fs::read(f).unwrap();
            let be = |b: &[u8]| u32::from_be_bytes(b.try_into().unwrap());
            b.windows(4)
                .position(|w| w == b"pHYs")
                .map(|k| (be(&b[k + 4..k + 8]), be(&b[k + 8..k + 12]), b[k + 12]))
        };
        line_chart(&png, &at300).unwrap();
        // 300 dots an inch of 25.4 mm; unit 1 is the metre
        let per_metre = (300.0_f64 / 0.0254).round() as u32;
        assert_eq!(phys(&png), Some((per_metre, per_metre, 1)));
        line_chart(&png, &sample()).unwrap();
        assert_eq!(phys(&png), None);
        let svg = dir.join("a.svg");
        line_chart(&svg, &at300).unwrap();
        let mm = |px: f64| px / 300.0 * 25.4;
        let head = format!(
            "<svg width=\"{:.2}mm\" height=\"{:.2}mm\" viewBox=\"0 0 1200 800\"",
            mm(1200.0),
            mm(800.0)
        );
        let text = std::fs::read_to_string(&svg).unwrap();
        assert!(text.starts_with(&head), "{}", &text[..120]);
        let f = dir.join("b.png");
        assert_eq!(
            line_chart(
                &f,
                &Chart {
                    dpi: Some(5),
                    ..sample()
                }
            )
            .unwrap_err()
            .to_string(),
            format!(
                "plot {}: dpi 5 is out of range; it must be 10 to 2400",
                f.display()
            )
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Requirement (§3): a dense history (a minute at 1 ms) is drawn in a PNG as its band:
    /// nothing outside the plot area, and each pixel column filled between its lowest and
    /// highest drawn pixel.
    #[test]
    fn a_dense_history_is_drawn_as_its_band() {
        let dir = tmp_dir("dense");
        let x: Vec<f64> = (0..60_000).map(|i| f64::from(i) * 1e-3).collect();
        let y: Vec<f64> = x
            .iter()
            .map(|t| (1.0 + t / 20.0) * (2.0 * std::f64::consts::PI * 9.7 * t).sin())
            .collect();
        let (w, h) = (900, 500);
        let chart = Chart {
            series: vec![Series::line("", x, y)],
            width: w,
            height: h,
            ..Chart::default()
        };
        let f = dir.join("dense.png");
        line_chart(&f, &chart).unwrap();
        let bytes = std::fs::read(&f).unwrap();
        let rgb = rgb_of(&bytes);
        let c = PALETTE[0];
        let drawn = |col: usize, row: usize| {
            let k = 3 * (row * w as usize + col);
            rgb[k..k + 3] == [c.0, c.1, c.2]
        };
        // the margins (24 px at 800, scaled by 500 / 800) hold no series pixel
        let margin = 12;
        let (w, h) = (w as usize, h as usize);
        for row in (0..margin).chain(h - margin..h) {
            assert!(
                (0..w).all(|col| !drawn(col, row)),
                "series drawn in row {row}"
            );
        }
        let mut gappy = 0;
        for col in 0..w {
            let rows: Vec<usize> = (0..h).filter(|&r| drawn(col, r)).collect();
            if let (Some(&top), Some(&bottom)) = (rows.first(), rows.last()) {
                if (rows.len() as f64) < 0.95 * (bottom - top + 1) as f64 {
                    gappy += 1;
                }
            }
        }
        assert_eq!(gappy, 0, "{gappy} pixel columns with gaps in the band");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Requirement (§3): axis ranges, a logarithmic axis, line width and a series' own
    /// colour: a y range cuts the line off at the axis (nothing drawn in the margins), a
    /// wider line covers more pixels, a given colour is drawn as given, and a log axis
    /// refuses a value it cannot show.
    #[test]
    fn ranges_log_axes_widths_and_colours() {
        let dir = tmp_dir("layout");
        let f = dir.join("r.png");
        let x: Vec<f64> = (0..=100).map(f64::from).collect();
        let y: Vec<f64> = x.iter().map(|v| v * v).collect();
        let red = (230, 20, 20);
        let base = Chart {
            series: vec![Series {
                colour: Some(red),
                ..Series::line("", x.clone(), y.clone())
            }],
            width: 800,
            height: 800,
            ..Chart::default()
        };
        let pixels = |c: &Chart| {
            line_chart(&f, c).unwrap();
            let bytes = std::fs::read(&f).unwrap();
            let rgb = rgb_of(&bytes);
            rgb.chunks(3)
                .enumerate()
                .filter(|(_, p)| *p == [red.0, red.1, red.2])
                .map(|(k, _)| (k % 800, k / 800))
                .collect::<Vec<(usize, usize)>>()
        };
        let full = pixels(&base);
        assert!(full.len() > 500, "the given colour is drawn");
        // y up to 2500 of 10000: the line leaves the plot at the top, at x = 50
        let cut = pixels(&Chart {
            y_range: Some((0.0, 2500.0)),
            ..base.clone()
        });
        assert!(!cut.is_empty());
        assert!(
            cut.iter().all(|&(_, row)| row >= 24),
            "drawn in the top margin"
        );
        let right = cut.iter().map(|p| p.0).max().unwrap();
        let left = cut.iter().map(|p| p.0).min().unwrap();
        // the plot spans 800 − 24 − 24 − 120 px over x from −4 to 104 (the data padded by
        // 4 %): x = 50 is 50 / 108 of it right of x = 0, the line's first column
        let at = left as f64 + 50.0 / 108.0 * (800.0 - 48.0 - 120.0);
        assert!(
            (right as f64 - at).abs() < 4.0,
            "cut at column {right}, expected about {at}"
        );
        let thin = pixels(&Chart {
            line_width: 1.0,
            ..base.clone()
        });
        assert!(
            thin.len() * 2 < full.len(),
            "{} vs {}",
            thin.len(),
            full.len()
        );
        let log = Chart {
            log_y: true,
            x_range: Some((1.0, 100.0)),
            ..base.clone()
        };
        assert_eq!(
            line_chart(&f, &log).unwrap_err().to_string(),
            format!(
                "plot {}: series 'series 1' has y[0] = 0, which the logarithmic y axis cannot show",
                f.display()
            )
        );
        let positive = Chart {
            series: vec![Series::line("", x[1..].to_vec(), y[1..].to_vec())],
            ..log
        };
        line_chart(&f, &positive).unwrap();
        assert_eq!(
            line_chart(
                &f,
                &Chart {
                    x_range: Some((5.0, 1.0)),
                    ..base.clone()
                }
            )
            .unwrap_err()
            .to_string(),
            format!(
                "plot {}: x_range [5, 1] must be two finite values, the low one first",
                f.display()
            )
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Requirement (§3): when data fill every corner of the plot (a dense band), the legend
    /// goes right of the plot and hides none of it; otherwise it stays in the emptiest
    /// corner.
    #[test]
    fn the_legend_moves_out_of_the_data() {
        let dir = tmp_dir("legend");
        let x: Vec<f64> = (0..20_000).map(|i| f64::from(i) * 5e-4).collect();
        let band: Vec<f64> = x
            .iter()
            .map(|t| (2.0 * std::f64::consts::PI * 50.0 * t).sin())
            .collect();
        let chart = Chart {
            series: vec![Series::line("deck acceleration", x, band)],
            width: 900,
            height: 500,
            ..Chart::default()
        };
        let f = dir.join("band.png");
        line_chart(&f, &chart).unwrap();
        let bytes = std::fs::read(&f).unwrap();
        let rgb = rgb_of(&bytes);
        let columns = |c: [u8; 3]| {
            rgb.chunks(3)
                .enumerate()
                .filter(|(_, p)| *p == c)
                .map(|(k, _)| k % 900)
                .collect::<Vec<usize>>()
        };
        let c = PALETTE[0];
        let mut coloured = columns([c.0, c.1, c.2]);
        coloured.sort_unstable();
        coloured.dedup();
        // the band's columns, a gap, then the legend's marker right of the plot
        let gap = coloured
            .windows(2)
            .find(|w| w[1] - w[0] > 10)
            .expect("no legend marker apart from the data");
        let (data_right, marker_left) = (gap[0], gap[1]);
        let boxed = columns([0, 0, 0])
            .into_iter()
            .filter(|&k| k > data_right)
            .count();
        assert!(
            boxed > 100,
            "no legend box right of the data (last data column {data_right})"
        );
        assert!(marker_left > data_right + 10);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Requirement (§3): the panels of a figure share one x axis: a panel whose data end
    /// halfway is drawn from the same column to halfway across.
    #[test]
    fn panels_share_one_x_axis() {
        let dir = tmp_dir("panels");
        let x: Vec<f64> = (0..=100).map(|i| f64::from(i) * 0.1).collect();
        let top = Chart {
            series: vec![Series::line(
                "",
                x.clone(),
                x.iter().map(|v| v.sin()).collect(),
            )],
            ..Chart::default()
        };
        let red = (230, 20, 20);
        let bottom = Chart {
            x_label: "time (s)".into(),
            series: vec![Series {
                colour: Some(red),
                ..Series::line("", x[..=50].to_vec(), vec![1.0; 51])
            }],
            ..Chart::default()
        };
        let fig = Figure {
            title: "two panels".into(),
            panels: vec![top, bottom],
            width: 900,
            height: 900,
            dpi: None,
        };
        let f = dir.join("fig.png");
        figure(&f, &fig).unwrap();
        let bytes = std::fs::read(&f).unwrap();
        assert_eq!(png_size(&bytes), (900, 900));
        let rgb = rgb_of(&bytes);
        let span = |c: [u8; 3]| {
            let cols: Vec<usize> = rgb
                .chunks(3)
                .enumerate()
                .filter(|(_, p)| *p == c)
                .map(|(k, _)| k % 900)
                .collect();
            (*cols.iter().min().unwrap(), *cols.iter().max().unwrap())
        };
        let c = PALETTE[0];
        let (l1, r1) = span([c.0, c.1, c.2]);
        let (l2, r2) = span([red.0, red.1, red.2]);
        assert!(
            l1.abs_diff(l2) <= 2,
            "panels start at columns {l1} and {l2}"
        );
        let half = (l1 + r1) / 2;
        assert!(
            r2.abs_diff(half) <= 3,
            "x = 5 at column {r2}, expected {half}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
