//! Figures with plotters: an equal-aspect chart of the plane, with the few primitives the
//! paper's figures need.

use anyhow::{anyhow, Result};
use gvdeploy::geometry::{ConvexPolygon, Vec2};
use plotters::element::DashedPathElement;
use plotters::prelude::*;
pub use plotters::style::colors::BLACK;

/// A colour per agent, cycling.
pub fn palette(i: usize) -> &'static RGBColor {
    const COLORS: [RGBColor; 8] = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(148, 103, 189),
        RGBColor(255, 127, 14),
        RGBColor(23, 190, 207),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
    ];
    &COLORS[i % COLORS.len()]
}

#[derive(Clone)]
enum Item {
    Fill(Vec<(f64, f64)>, RGBColor, f64),
    Outline(Vec<(f64, f64)>, RGBColor, u32),
    Dashed(Vec<(f64, f64)>, RGBColor),
    Line(Vec<(f64, f64)>, RGBColor, u32),
    Dots(Vec<(f64, f64)>, RGBColor),
    Ring((f64, f64), RGBColor),
    Circle((f64, f64), f64, RGBColor),
    Marker((f64, f64), RGBColor),
}

/// A figure of a region of the plane, drawn when finished.
#[derive(Clone)]
pub struct Figure {
    title: String,
    lo: Vec2,
    hi: Vec2,
    items: Vec<Item>,
    legend: Vec<(String, RGBColor)>,
}

fn xy(v: &Vec2) -> (f64, f64) {
    (v.x, v.y)
}

impl Figure {
    /// A figure framing `frame` with a margin.
    pub fn new(frame: &ConvexPolygon, title: &str) -> Self {
        let (lo, hi) = frame
            .bounding_box()
            .unwrap_or((Vec2::new(-1.0, -1.0), Vec2::new(1.0, 1.0)));
        let pad = 0.05 * (hi - lo).max();
        Self {
            title: title.into(),
            lo: lo.add_scalar(-pad),
            hi: hi.add_scalar(pad),
            items: Vec::new(),
            legend: Vec::new(),
        }
    }

    pub fn polygon_filled(&mut self, p: &ConvexPolygon, c: &RGBColor, alpha: f64) {
        if !p.is_empty() {
            self.items
                .push(Item::Fill(p.vertices().iter().map(xy).collect(), *c, alpha));
            self.polygon_outline(p, c, 1);
        }
    }

    pub fn polygon_outline(&mut self, p: &ConvexPolygon, c: &RGBColor, width: u32) {
        if let Some(first) = p.vertices().first() {
            let mut pts: Vec<(f64, f64)> = p.vertices().iter().map(xy).collect();
            pts.push(xy(first));
            self.items.push(Item::Outline(pts, *c, width));
        }
    }

    pub fn polygon_dashed(&mut self, p: &ConvexPolygon, c: &RGBColor) {
        if let Some(first) = p.vertices().first() {
            let mut pts: Vec<(f64, f64)> = p.vertices().iter().map(xy).collect();
            pts.push(xy(first));
            self.items.push(Item::Dashed(pts, *c));
        }
    }

    /// A polyline, solid.
    pub fn line(&mut self, pts: &[Vec2], c: &RGBColor, width: u32) {
        self.items
            .push(Item::Line(pts.iter().map(xy).collect(), *c, width));
    }

    /// A polyline, dashed.
    pub fn dashed_line(&mut self, pts: &[Vec2], c: &RGBColor) {
        self.items
            .push(Item::Dashed(pts.iter().map(xy).collect(), *c));
    }

    /// Small dots at the points.
    pub fn dotted(&mut self, pts: &[Vec2], c: &RGBColor) {
        self.items
            .push(Item::Dots(pts.iter().map(xy).collect(), *c));
    }

    /// An open circle marker.
    pub fn circle_marker(&mut self, at: Vec2, c: &RGBColor) {
        self.items.push(Item::Ring(xy(&at), *c));
    }

    /// The parts of a polyline that lie inside `clip`, dashed.
    pub fn dashed_inside(&mut self, pts: &[Vec2], clip: &ConvexPolygon, c: &RGBColor) {
        let mut run: Vec<(f64, f64)> = Vec::new();
        for p in pts {
            if clip.contains(*p) {
                run.push(xy(p));
            } else if !run.is_empty() {
                self.items.push(Item::Dashed(std::mem::take(&mut run), *c));
            }
        }
        if run.len() > 1 {
            self.items.push(Item::Dashed(run, *c));
        }
    }

    /// A legend entry.
    pub fn legend(&mut self, label: &str, c: &RGBColor) {
        self.legend.push((label.into(), *c));
    }

    /// Frames the figure on `lo..hi` (with a margin) instead of the polygon given at creation.
    pub fn frame(&mut self, lo: Vec2, hi: Vec2) {
        let pad = 0.05 * (hi - lo).max();
        self.lo = lo.add_scalar(-pad);
        self.hi = hi.add_scalar(pad);
    }

    pub fn circle(&mut self, centre: Vec2, r: f64, c: &RGBColor) {
        self.items.push(Item::Circle(xy(&centre), r, *c));
    }

    pub fn marker(&mut self, at: Vec2, c: &RGBColor) {
        self.items.push(Item::Marker(xy(&at), *c));
    }

    /// The figure as a PNG file.
    pub fn finish_png(self, path: &std::path::Path) -> Result<()> {
        crate::raster::write_png(path, (1000, 1000), |root| self.draw_on(root))
    }

    /// The figure as an SVG document.
    pub fn finish(self) -> Result<String> {
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (720, 720)).into_drawing_area();
            self.draw_on(root)?;
        }
        Ok(svg)
    }

    /// Draws the figure on `root` (a file's, or an animation's next frame).
    pub(crate) fn draw_on<DB: DrawingBackend>(
        self,
        root: DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("cannot draw the figure: {e}");
        root.fill(&WHITE).map_err(err)?;
        let (lo, hi) = (self.lo, self.hi);
        let mut chart = ChartBuilder::on(&root)
            .caption(&self.title, ("sans-serif", 22))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(48)
            .build_cartesian_2d(lo.x..hi.x, lo.y..hi.y)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("x [m]")
            .y_desc("y [m]")
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(err)?;
        // pixels per metre, for circles
        let scale = {
            let (a, b) = (
                chart.backend_coord(&(lo.x, lo.y)),
                chart.backend_coord(&(hi.x, lo.y)),
            );
            f64::from(b.0 - a.0) / (hi.x - lo.x)
        };
        for item in self.items {
            match item {
                Item::Fill(pts, c, a) => chart
                    .draw_series(std::iter::once(Polygon::new(pts, c.mix(a).filled())))
                    .map(|_| ()),
                Item::Outline(pts, c, w) | Item::Line(pts, c, w) => chart
                    .draw_series(std::iter::once(PathElement::new(pts, c.stroke_width(w))))
                    .map(|_| ()),
                Item::Dashed(pts, c) => chart
                    .draw_series(std::iter::once(DashedPathElement::new(
                        pts,
                        6,
                        4,
                        c.stroke_width(1),
                    )))
                    .map(|_| ()),
                Item::Dots(pts, c) => chart
                    .draw_series(pts.into_iter().map(|p| Circle::new(p, 1, c.filled())))
                    .map(|_| ()),
                Item::Ring(p, c) => chart
                    .draw_series(std::iter::once(Circle::new(p, 5, c.stroke_width(2))))
                    .map(|_| ()),
                Item::Circle(p, r, c) => chart
                    .draw_series(std::iter::once(Circle::new(
                        p,
                        (r * scale).round() as i32,
                        c.stroke_width(1),
                    )))
                    .map(|_| ()),
                Item::Marker(p, c) => chart
                    .draw_series(std::iter::once(Cross::new(p, 5, c.stroke_width(2))))
                    .map(|_| ()),
            }
            .map_err(err)?;
        }
        if !self.legend.is_empty() {
            for (label, c) in self.legend {
                chart
                    .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
                    .map_err(err)?
                    .label(label)
                    .legend(move |(x, y)| {
                        Rectangle::new([(x, y - 5), (x + 16, y + 5)], c.mix(0.6).filled())
                    });
            }
            legend_box(&mut chart).map_err(err)?;
        }
        root.present().map_err(err)?;
        Ok(())
    }
}

/// Stacked time-series panels sharing the time axis.
#[derive(Clone)]
pub struct TimeSeries {
    title: String,
    panels: Vec<Panel>,
}

/// One labelled curve: (label, colour, points).
type Series = (String, RGBColor, Vec<(f64, f64)>);

#[derive(Clone)]
struct Panel {
    y_label: String,
    series: Vec<Series>,
}

impl TimeSeries {
    pub fn new(title: &str, panels: usize) -> Self {
        Self {
            title: title.into(),
            panels: (0..panels)
                .map(|_| Panel {
                    y_label: String::new(),
                    series: Vec::new(),
                })
                .collect(),
        }
    }

    pub fn y_label(&mut self, panel: usize, label: &str) {
        self.panels[panel].y_label = label.into();
    }

    pub fn series(&mut self, panel: usize, label: &str, c: &RGBColor, pts: Vec<(f64, f64)>) {
        self.panels[panel].series.push((label.into(), *c, pts));
    }

    pub fn finish(self) -> Result<String> {
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (900, 700)).into_drawing_area();
            self.draw_on(root)?;
        }
        Ok(svg)
    }

    pub fn finish_png(self, path: &std::path::Path) -> Result<()> {
        crate::raster::write_png(path, (1200, 930), |root| self.draw_on(root))
    }

    fn draw_on<DB: DrawingBackend>(
        self,
        root: DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("cannot draw the figure: {e}");
        root.fill(&WHITE).map_err(err)?;
        let root = root.titled(&self.title, ("sans-serif", 22)).map_err(err)?;
        let areas = root.split_evenly((self.panels.len().max(1), 1));
        let t_max = self
            .panels
            .iter()
            .flat_map(|p| p.series.iter().flat_map(|s| s.2.iter().map(|q| q.0)))
            .fold(1e-9, f64::max);
        for (panel, area) in self.panels.into_iter().zip(areas) {
            let y_max = panel
                .series
                .iter()
                .flat_map(|s| s.2.iter().map(|q| q.1))
                .fold(1e-6, f64::max)
                * 1.08;
            let mut chart = ChartBuilder::on(&area)
                .margin(12)
                .x_label_area_size(36)
                .y_label_area_size(60)
                .build_cartesian_2d(0.0..t_max, 0.0..y_max)
                .map_err(err)?;
            chart
                .configure_mesh()
                .x_desc("t [s]")
                .y_desc(panel.y_label.as_str())
                .draw()
                .map_err(err)?;
            for (label, c, pts) in panel.series {
                chart
                    .draw_series(LineSeries::new(pts, c.stroke_width(2)))
                    .map_err(err)?
                    .label(label)
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2))
                    });
            }
            legend_box(&mut chart).map_err(err)?;
        }
        root.present().map_err(err)?;
        Ok(())
    }
}

/// The series labels of a chart, boxed in its upper right corner.
fn legend_box<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<
        'a,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
}

/// A histogram of `values` in `bins` equal bins, titled, with `x_label` under its axis.
pub fn histogram(values: &[f64], bins: usize, title: &str, x_label: &str) -> Histogram {
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let (lo, hi) = if lo.is_finite() && hi > lo {
        (lo, hi)
    } else {
        (lo.min(0.0), lo.max(0.0) + 1.0)
    };
    let width = (hi - lo) / bins.max(1) as f64;
    let mut counts = vec![0usize; bins.max(1)];
    for &v in values.iter().filter(|v| v.is_finite()) {
        let i = (((v - lo) / width) as usize).min(counts.len() - 1);
        counts[i] += 1;
    }
    Histogram {
        title: title.into(),
        x_label: x_label.into(),
        lo,
        width,
        counts,
    }
}

/// Counts in equal bins, drawn as bars.
pub struct Histogram {
    title: String,
    x_label: String,
    lo: f64,
    width: f64,
    counts: Vec<usize>,
}

impl Histogram {
    /// As SVG text.
    pub fn finish(&self) -> Result<String> {
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (800, 500)).into_drawing_area();
            self.draw_on(root)?;
        }
        Ok(svg)
    }

    /// As a PNG file.
    pub fn finish_png(&self, path: &std::path::Path) -> Result<()> {
        crate::raster::write_png(path, (1200, 750), |root| self.draw_on(root))
    }

    fn draw_on<DB: DrawingBackend>(
        &self,
        root: DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("cannot draw the figure: {e}");
        root.fill(&WHITE).map_err(err)?;
        let hi = self.lo + self.width * self.counts.len() as f64;
        let top = self.counts.iter().copied().max().unwrap_or(1).max(1) as f64 * 1.1;
        let mut chart = ChartBuilder::on(&root)
            .caption(&self.title, ("sans-serif", 22))
            .margin(16)
            .x_label_area_size(40)
            .y_label_area_size(56)
            .build_cartesian_2d(self.lo..hi, 0.0..top)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(self.x_label.as_str())
            .y_desc("runs")
            .draw()
            .map_err(err)?;
        let bars = self.counts.iter().enumerate().map(|(i, &c)| {
            let x0 = self.lo + self.width * i as f64;
            Rectangle::new(
                [(x0, 0.0), (x0 + self.width, c as f64)],
                palette(0).mix(0.7).filled(),
            )
        });
        chart.draw_series(bars).map_err(err)?;
        root.present().map_err(err)?;
        Ok(())
    }
}
