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

enum Item {
    Fill(Vec<(f64, f64)>, RGBColor, f64),
    Outline(Vec<(f64, f64)>, RGBColor, u32),
    Dashed(Vec<(f64, f64)>, RGBColor),
    Circle((f64, f64), f64, RGBColor),
    Marker((f64, f64), RGBColor),
}

/// A figure of a region of the plane, drawn when finished.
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

    /// The figure as an SVG document.
    pub fn finish(self) -> Result<String> {
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (720, 720)).into_drawing_area();
            self.draw_on(root)?;
        }
        Ok(svg)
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
                Item::Outline(pts, c, w) => chart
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
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .draw()
                .map_err(err)?;
        }
        root.present().map_err(err)?;
        Ok(())
    }
}
