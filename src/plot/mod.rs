//! PNG plots for reports (plotters), drawn with a font the program ships (DejaVu Sans), so
//! no system font is looked up.

use crate::{Error, Result};
use std::path::Path;

/// One named line of a chart.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text.
    pub name: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates (same length as `x`).
    pub y: Vec<f64>,
}

/// A line chart: title, axis labels and any number of series.
#[derive(Debug, Clone, Default)]
pub struct Chart {
    /// Title above the plot.
    pub title: String,
    /// Label of the horizontal axis (with units).
    pub x_label: String,
    /// Label of the vertical axis (with units).
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
}

/// Draw `chart` into the PNG file `path` (written whole: temporary file, then rename).
pub fn line_chart(path: &Path, chart: &Chart) -> Result<()> {
    let _ = (path, chart);
    Err(Error::input("plot: not built yet"))
}
