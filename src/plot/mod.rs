//! PNG plots for reports (plotters), drawn with a font the program ships (DejaVu Sans), so
//! no system font is looked up.
//!
//! A [`Chart`] holds any number of [`Series`], each drawn as a line (histories, deflection
//! lines) or as points (one value per cable, per mode); [`line_chart`] draws it into a PNG.

use crate::{output, Error, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::register_font;
use std::path::Path;
use std::sync::OnceLock;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Style {
    /// A polyline through the points in the order given.
    #[default]
    Line,
    /// A marker at each point, unconnected (e.g. stay tension against cable index).
    Points,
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
}

impl Series {
    /// A series drawn as a line.
    pub fn line(name: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Series {
            name: name.into(),
            x,
            y,
            style: Style::Line,
        }
    }

    /// A series drawn as unconnected points.
    pub fn points(name: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Series {
            name: name.into(),
            x,
            y,
            style: Style::Points,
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
        }
    }
}

/// Default image size, pixels (width, height).
pub const DEFAULT_SIZE: (u32, u32) = (1200, 800);

/// Accepted image sizes, pixels, in either direction.
pub const SIZE_RANGE: std::ops::RangeInclusive<u32> = 200..=8000;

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

/// Draw `chart` into the PNG file `path` (written whole: temporary file, then rename).
///
/// Every series must be non-empty, have as many `x` as `y` values and only finite values;
/// a chart needs at least one series. A legend is drawn when there is more than one series
/// or a series has a name.
pub fn line_chart(path: &Path, chart: &Chart) -> Result<()> {
    let file = path.display();
    let fail = |msg: String| Error::input(format!("plot {file}: {msg}"));
    check(chart).map_err(fail)?;
    ensure_font()?;
    let xr = padded_range(chart.series.iter().flat_map(|s| s.x.iter().copied()));
    let yr = padded_range(chart.series.iter().flat_map(|s| s.y.iter().copied()));
    for (axis, r) in [("x", &xr), ("y", &yr)] {
        if !(r.end - r.start).is_finite() {
            return Err(fail(format!(
                "the {axis} values span too wide a range to plot"
            )));
        }
    }
    let (w, h) = (chart.width, chart.height);
    let mut rgb = vec![255u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        draw(&root, chart, xr, yr).map_err(|e| fail(format!("drawing failed: {e}")))?;
        root.present()
            .map_err(|e| fail(format!("drawing failed: {e}")))?;
    }
    output::write_atomic(path, &encode_png(&rgb, w, h).map_err(fail)?)
}

/// Validate a chart before drawing; the message names the offending series.
fn check(chart: &Chart) -> std::result::Result<(), String> {
    if !SIZE_RANGE.contains(&chart.width) || !SIZE_RANGE.contains(&chart.height) {
        return Err(format!(
            "size {}x{} is out of range; width and height must be {} to {} pixels",
            chart.width,
            chart.height,
            SIZE_RANGE.start(),
            SIZE_RANGE.end()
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

/// Tick label: plain decimals for moderate magnitudes, scientific notation otherwise, with
/// as many digits as ticks about `step` apart need to differ.
fn tick_label(v: f64, step: f64) -> String {
    let mag = v.abs().max(step.abs());
    // A tick that should be zero may carry rounding noise (1e-17): print it as 0.
    if v.abs() <= 1e-9 * step.abs() {
        "0".into()
    } else if !(1e-3..1e5).contains(&mag) {
        // Enough mantissa digits to tell ticks `step` apart (at least 3), then trailing
        // zeros dropped: 5.000e6 -> 5e6, 2.500e-4 -> 2.5e-4.
        let digits = (v.abs().log10().floor() - step.abs().log10().floor() + 1.0).clamp(3.0, 8.0);
        let digits = digits as usize;
        let s = format!("{v:.digits$e}");
        match s.split_once('e') {
            Some((m, e)) if m.contains('.') => {
                format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
            }
            _ => s,
        }
    } else {
        let decimals = (-step.abs().log10().floor()).clamp(0.0, 6.0) as usize;
        format!("{v:.decimals$}")
    }
}

/// Draw the whole chart on `root`.
fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &Chart,
    xr: std::ops::Range<f64>,
    yr: std::ops::Range<f64>,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    // Text scales with the image so that small and large charts look alike.
    let u = f64::from(chart.height.min(chart.width)) / 800.0;
    let px = |p: f64| (p * u).round() as i32;
    let mut builder = ChartBuilder::on(root);
    if !chart.title.is_empty() {
        // Without a title no space is reserved for one.
        builder.caption(
            &chart.title,
            // (plotters' `.style()` keeps the regular face; a (family, size, style) tuple
            // loads the bold one.)
            ("sans-serif", px(34.0), FontStyle::Bold),
        );
    }
    let mut cc = builder
        .margin(px(24.0))
        .x_label_area_size(px(70.0))
        .y_label_area_size(px(120.0))
        .build_cartesian_2d(xr.clone(), yr.clone())?;

    let (xstep, ystep) = ((xr.end - xr.start) / 10.0, (yr.end - yr.start) / 10.0);
    let xfmt = move |v: &f64| tick_label(*v, xstep);
    let yfmt = move |v: &f64| tick_label(*v, ystep);
    cc.configure_mesh()
        .x_desc(&chart.x_label)
        .y_desc(&chart.y_label)
        .axis_desc_style(("sans-serif", px(24.0)))
        .label_style(("sans-serif", px(19.0)))
        .x_label_formatter(&xfmt)
        .y_label_formatter(&yfmt)
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(205, 205, 205))
        .draw()?;

    let stroke = px(3.0).max(1) as u32;
    let radius = px(5.0).max(2);
    for (i, s) in chart.series.iter().enumerate() {
        let colour = PALETTE[i % PALETTE.len()];
        let pts = s.x.iter().copied().zip(s.y.iter().copied());
        let drawn = match s.style {
            Style::Line => cc.draw_series(LineSeries::new(pts, colour.stroke_width(stroke)))?,
            Style::Points => {
                cc.draw_series(pts.map(|p| Circle::new(p, radius, colour.filled())))?
            }
        };
        drawn
            .label(label(s, i))
            .legend(move |(x, y)| match s.style {
                Style::Line => {
                    PathElement::new(vec![(x, y), (x + px(28.0), y)], colour.stroke_width(stroke))
                        .into_dyn()
                }
                Style::Points => Circle::new((x + px(14.0), y), radius, colour.filled()).into_dyn(),
            });
    }
    if chart.series.len() > 1 || chart.series.iter().any(|s| !s.name.is_empty()) {
        cc.configure_series_labels()
            .position(legend_corner(chart, &xr, &yr))
            .label_font(("sans-serif", px(20.0)))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .margin(px(12.0))
            .draw()?;
    }
    Ok(())
}

/// The corner of the plot where the legend hides the fewest data points: count the points
/// in a box of a quarter of each range at every corner (upper right wins ties).
fn legend_corner(
    chart: &Chart,
    xr: &std::ops::Range<f64>,
    yr: &std::ops::Range<f64>,
) -> SeriesLabelPosition {
    let quarter = |r: &std::ops::Range<f64>, v: f64| {
        let t = (v - r.start) / (r.end - r.start);
        (t < 0.25, t > 0.75)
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
    match (0..4).min_by_key(|&k| n[k]) {
        Some(1) => SeriesLabelPosition::UpperLeft,
        Some(2) => SeriesLabelPosition::LowerRight,
        Some(3) => SeriesLabelPosition::LowerLeft,
        _ => SeriesLabelPosition::UpperRight,
    }
}

/// Encode an RGB8 buffer as PNG bytes.
fn encode_png(rgb: &[u8], w: u32, h: u32) -> std::result::Result<Vec<u8>, String> {
    let mut bytes = Vec::new();
    let mut enc = png::Encoder::new(&mut bytes, w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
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
        let mut dec = png::Decoder::new(std::io::Cursor::new(bytes))
            .read_info()
            .unwrap();
        let mut buf = vec![0; dec.output_buffer_size()];
        let info = dec.next_frame(&mut buf).unwrap();
        assert_eq!(info.color_type, png::ColorType::Rgb);
        let mut n = std::collections::HashMap::new();
        for p in buf[..info.buffer_size()].chunks(3) {
            *n.entry([p[0], p[1], p[2]]).or_insert(0) += 1;
        }
        n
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
            legend_corner(c, &xr, &yr)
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

    #[test]
    fn tick_labels_are_short() {
        assert_eq!(tick_label(0.0, 0.1), "0");
        assert_eq!(tick_label(0.25, 0.05), "0.25");
        assert_eq!(tick_label(120.0, 20.0), "120");
        assert_eq!(tick_label(5.0e6, 1.0e6), "5e6");
        assert_eq!(tick_label(2.5e-4, 1e-4), "2.5e-4");
        assert_eq!(tick_label(-4.8e6, 2e5), "-4.8e6");
        // A large offset with a fine spacing keeps the digits that differ.
        assert_eq!(tick_label(123_456.5, 0.02), "1.234565e5");
        assert_eq!(tick_label(123_456.6, 0.02), "1.234566e5");
    }
}
