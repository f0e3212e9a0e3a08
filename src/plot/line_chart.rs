//! [`LineChart`]: curves y(x) with linear or logarithmic axes, a legend and labels.

use plotters::coord::Shift;
use plotters::coord::combinators::IntoLogRange;
use plotters::prelude::*;

use super::{FONT_FAMILY, Figure};

/// How an axis maps values.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    /// Linear.
    Linear,
    /// Base-10 logarithmic (only positive values are drawn).
    Log,
}

/// One curve of a chart.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// The legend entry.
    pub label: String,
    /// The points, in drawing order.
    pub points: Vec<(f64, f64)>,
    /// Draw a dashed guide line instead of a solid curve with markers.
    pub dashed: bool,
}

impl Series {
    /// A solid curve with markers.
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series { label: label.into(), points, dashed: false }
    }

    /// A dashed guide line (e.g. a reference slope or a bound).
    pub fn guide(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series { label: label.into(), points, dashed: true }
    }
}

/// A chart of several curves.
///
/// ```
/// use brdfkit::plot::{self, LineChart, Series};
/// let chart = LineChart::new("albedo", "θo (degrees)", "ρ")
///     .series(Series::new("red", vec![(0.0, 1.0), (90.0, 0.2)]));
/// let dir = tempfile::tempdir().unwrap();
/// plot::render(&dir.path().join("albedo.svg"), (800, 500), &chart).unwrap();
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct LineChart {
    /// The caption.
    pub title: String,
    /// The x axis' label.
    pub x_label: String,
    /// The y axis' label.
    pub y_label: String,
    /// The x axis' scale.
    pub x_scale: Scale,
    /// The y axis' scale.
    pub y_scale: Scale,
    /// The curves.
    pub series: Vec<Series>,
    /// Lines of text drawn in the top-left corner of the plot (e.g. fitted slopes).
    pub notes: Vec<String>,
}

/// A tick value in at most four significant digits: plain between 10⁻³ and 10⁵, `1.5e-10`
/// outside (plotters' default prints log-axis ticks as `1.0000000000000002e-10`).
fn tick_label(v: f64) -> String {
    let trim = |m: String| {
        if m.contains('.') { m.trim_end_matches('0').trim_end_matches('.').to_string() } else { m }
    };
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    if (1e-3..1e5).contains(&v.abs()) {
        let decimals = (3 - v.abs().log10().floor() as i32).clamp(0, 6) as usize;
        return trim(format!("{v:.decimals$}"));
    }
    let s = format!("{v:.3e}");
    match s.split_once('e') {
        Some((mantissa, exponent)) => format!("{}e{exponent}", trim(mantissa.to_string())),
        None => s,
    }
}

impl LineChart {
    /// An empty chart with linear axes.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        LineChart {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x_scale: Scale::Linear,
            y_scale: Scale::Linear,
            series: Vec::new(),
            notes: Vec::new(),
        }
    }

    /// Sets the scales of both axes.
    pub fn scales(mut self, x: Scale, y: Scale) -> Self {
        self.x_scale = x;
        self.y_scale = y;
        self
    }

    /// Adds a curve.
    pub fn series(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }

    /// Adds a line of text in the plot's corner.
    pub fn note(mut self, text: impl Into<String>) -> Self {
        self.notes.push(text.into());
        self
    }

    /// The range of the drawable values along one axis, padded a little.
    fn range(&self, pick: impl Fn(&(f64, f64)) -> f64, scale: Scale) -> (f64, f64) {
        let values = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(&pick))
            .filter(|v| v.is_finite() && (scale == Scale::Linear || *v > 0.0));
        let (lo, hi) =
            values.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
        if !lo.is_finite() {
            return if scale == Scale::Log { (0.1, 10.0) } else { (0.0, 1.0) };
        }
        match scale {
            Scale::Linear => {
                let pad = if hi > lo { 0.05 * (hi - lo) } else { lo.abs().max(1.0) * 0.1 };
                (lo - pad, hi + pad)
            }
            Scale::Log => {
                let (l, h) = if hi > lo { (lo, hi) } else { (lo / 2.0, hi * 2.0) };
                (l / 1.5, h * 1.5)
            }
        }
    }

    fn draw_with<DB, X, Y>(
        &self,
        area: &DrawingArea<DB, Shift>,
        x_spec: X,
        y_spec: Y,
    ) -> Result<(), String>
    where
        DB: DrawingBackend,
        X: plotters::coord::ranged1d::AsRangedCoord<Value = f64>,
        Y: plotters::coord::ranged1d::AsRangedCoord<Value = f64>,
        X::CoordDescType: plotters::coord::ranged1d::ValueFormatter<f64>,
        Y::CoordDescType: plotters::coord::ranged1d::ValueFormatter<f64>,
    {
        let err = |e: &dyn std::fmt::Display| e.to_string();
        let mut chart = ChartBuilder::on(area)
            .caption(&self.title, (FONT_FAMILY, 22))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(x_spec, y_spec)
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .label_style((FONT_FAMILY, 14))
            .axis_desc_style((FONT_FAMILY, 16))
            .x_label_formatter(&|v| tick_label(*v))
            .y_label_formatter(&|v| tick_label(*v))
            .draw()
            .map_err(|e| err(&e))?;
        let keep = |p: &&(f64, f64)| {
            p.0.is_finite()
                && p.1.is_finite()
                && (self.x_scale == Scale::Linear || p.0 > 0.0)
                && (self.y_scale == Scale::Linear || p.1 > 0.0)
        };
        for (i, s) in self.series.iter().enumerate() {
            let colour = Palette99::pick(i).to_rgba();
            let pts: Vec<(f64, f64)> = s.points.iter().filter(keep).copied().collect();
            if s.dashed {
                let style = ShapeStyle::from(colour).stroke_width(2);
                chart
                    .draw_series(DashedLineSeries::new(pts, 8, 6, style))
                    .map_err(|e| err(&e))?
                    .label(s.label.as_str())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour));
            } else {
                let style = ShapeStyle::from(colour).stroke_width(2);
                chart
                    .draw_series(LineSeries::new(pts.iter().copied(), style))
                    .map_err(|e| err(&e))?
                    .label(s.label.as_str())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour));
                if pts.len() <= 64 {
                    chart
                        .draw_series(pts.iter().map(|&p| Circle::new(p, 3, colour.filled())))
                        .map_err(|e| err(&e))?;
                }
            }
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font((FONT_FAMILY, 14))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(|e| err(&e))?;
        let plot_area = chart.plotting_area();
        let (px, py) = plot_area.get_base_pixel();
        for (i, line) in self.notes.iter().enumerate() {
            area.draw(&Text::new(
                line.as_str(),
                (px + 10, py + 8 + 18 * i as i32),
                (FONT_FAMILY, 14).into_font().color(&BLACK),
            ))
            .map_err(|e| err(&e))?;
        }
        Ok(())
    }
}

impl Figure for LineChart {
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let (x0, x1) = self.range(|p| p.0, self.x_scale);
        let (y0, y1) = self.range(|p| p.1, self.y_scale);
        match (self.x_scale, self.y_scale) {
            (Scale::Linear, Scale::Linear) => self.draw_with(area, x0..x1, y0..y1),
            (Scale::Log, Scale::Linear) => self.draw_with(area, (x0..x1).log_scale(), y0..y1),
            (Scale::Linear, Scale::Log) => self.draw_with(area, x0..x1, (y0..y1).log_scale()),
            (Scale::Log, Scale::Log) => {
                self.draw_with(area, (x0..x1).log_scale(), (y0..y1).log_scale())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_are_short() {
        assert_eq!(tick_label(1.000_000_000_000_000_2e-10), "1e-10");
        assert_eq!(tick_label(2.5e-14), "2.5e-14");
        assert_eq!(tick_label(1e5), "1e5");
        assert_eq!(tick_label(10000.0), "10000");
        assert_eq!(tick_label(0.5), "0.5");
        assert_eq!(tick_label(0.001_25), "0.00125");
        assert_eq!(tick_label(-3.0), "-3");
        assert_eq!(tick_label(0.0), "0");
    }

    fn chart() -> LineChart {
        LineChart::new("RMSE versus N", "N", "RMSE")
            .scales(Scale::Log, Scale::Log)
            .series(Series::new(
                "uniform",
                (0..10).map(|i| (2f64.powi(i), 0.5 / 2f64.powi(i).sqrt())).collect(),
            ))
            .series(Series::guide("N^-1/2", vec![(1.0, 0.5), (512.0, 0.5 / 512f64.sqrt())]))
            .note("fitted slope −0.50")
    }

    #[test]
    fn charts_render_to_png_and_svg_with_text() {
        let dir = tempfile::tempdir().unwrap();
        let png = dir.path().join("c.png");
        let svg = dir.path().join("c.svg");
        super::super::render(&png, (640, 400), &chart()).unwrap();
        super::super::render(&svg, (640, 400), &chart()).unwrap();
        let img = image::open(&png).unwrap().to_rgb8();
        assert_eq!(img.dimensions(), (640, 400));
        // Something other than white was drawn.
        assert!(img.pixels().any(|p| p.0 != [255, 255, 255]));
        let text = std::fs::read_to_string(&svg).unwrap();
        assert!(text.contains("RMSE versus N") && text.contains("fitted slope"));
    }

    #[test]
    fn unknown_extension_is_an_error_and_writes_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("c.jpg");
        assert!(super::super::render(&path, (100, 100), &chart()).is_err());
        assert!(!path.exists());
    }
}
