//! An equal-aspect chart of the plane with the few primitives the paper's figures need, and its
//! key beside it.

use super::legend::{self, Entry};
use anyhow::{anyhow, Result};
use gvdeploy::geometry::{ConvexPolygon, Vec2};
use plotters::element::DashedPathElement;
use plotters::prelude::*;

#[derive(Clone)]
enum Item {
    Fill(Vec<(f64, f64)>, RGBColor, f64),
    Outline(Vec<(f64, f64)>, RGBColor, u32),
    Dashed(Vec<(f64, f64)>, RGBColor),
    Dots(Vec<(f64, f64)>, RGBColor),
    Ring((f64, f64), RGBColor),
    Circle((f64, f64), f64, RGBColor),
    Marker((f64, f64), RGBColor),
    Breach((f64, f64), RGBColor),
    Label((f64, f64), String, RGBColor),
}

/// A figure of a region of the plane, drawn when finished.
#[derive(Clone)]
pub struct Figure {
    title: String,
    lo: Vec2,
    hi: Vec2,
    items: Vec<Item>,
    legend: Vec<Entry>,
    units: (String, String),
    /// Whether it is drawn on a raster ([`super::thick_line`]).
    raster: bool,
    /// The key in columns under the plot (a wide frame), not beside it.
    key_below: bool,
}

/// Figures drawn side by side on one SVG canvas of `w × h` pixels.
pub fn side_by_side(figs: Vec<Figure>, size: (u32, u32)) -> Result<String> {
    super::svg(size, |root| {
        let err = |e| anyhow!("cannot draw the figure: {e}");
        root.fill(&WHITE).map_err(err)?;
        let areas = root.split_evenly((1, figs.len().max(1)));
        for (fig, area) in figs.into_iter().zip(areas) {
            fig.draw_into(&area)?;
        }
        root.present().map_err(err)
    })
}

fn xy(v: &Vec2) -> (f64, f64) {
    (v.x, v.y)
}

fn closed(p: &ConvexPolygon) -> Vec<(f64, f64)> {
    let mut pts: Vec<(f64, f64)> = p.vertices().iter().map(xy).collect();
    if let Some(first) = p.vertices().first() {
        pts.push(xy(first));
    }
    pts
}

/// The pixels around the plotting area (label areas, margins; the caption above), across and
/// along.
const PLOT_MARGINS: (u32, u32) = (72, 94);

impl Figure {
    /// A figure framing `frame` with a margin.
    pub fn new(frame: &ConvexPolygon, title: &str) -> Self {
        let (lo, hi) = frame
            .bounding_box()
            .unwrap_or((Vec2::new(-1.0, -1.0), Vec2::new(1.0, 1.0)));
        let mut fig = Self {
            title: title.into(),
            lo,
            hi,
            items: Vec::new(),
            legend: Vec::new(),
            units: ("x [m]".into(), "y [m]".into()),
            raster: false,
            key_below: false,
        };
        fig.frame(lo, hi);
        fig
    }

    pub fn polygon_filled(&mut self, p: &ConvexPolygon, c: &RGBColor, alpha: f64) {
        if !p.is_empty() {
            self.items
                .push(Item::Fill(p.vertices().iter().map(xy).collect(), *c, alpha));
            self.polygon_outline(p, c, 1);
        }
    }

    /// Sets filled opaque in their colours' tints, the largest first, then outlined in their
    /// colours: where sets nest, each region shows the colour of its set's key (translucent fills
    /// would blend into colours no key shows), and every edge stays visible where they do not.
    pub fn sets_tinted(&mut self, sets: &[(&ConvexPolygon, &RGBColor)]) {
        let mut by_area: Vec<_> = sets.iter().filter(|(p, _)| !p.is_empty()).collect();
        by_area.sort_by(|a, b| b.0.area().total_cmp(&a.0.area()));
        for (p, c) in &by_area {
            let fill = super::palette::tint(c, super::palette::SET_TINT);
            let pts = p.vertices().iter().map(xy).collect();
            self.items.push(Item::Fill(pts, fill, 1.0));
        }
        for (p, c) in by_area {
            self.polygon_outline(p, c, 1);
        }
    }

    /// A square `[lo, hi]` filled in `c` at `alpha`, without an edge (a heat map's pixel).
    pub fn square_filled(&mut self, lo: Vec2, hi: Vec2, c: &RGBColor, alpha: f64) {
        let pts = vec![(lo.x, lo.y), (hi.x, lo.y), (hi.x, hi.y), (lo.x, hi.y)];
        self.items.push(Item::Fill(pts, *c, alpha));
    }

    pub fn polygon_outline(&mut self, p: &ConvexPolygon, c: &RGBColor, width: u32) {
        if !p.is_empty() {
            self.items.push(Item::Outline(closed(p), *c, width));
        }
    }

    pub fn polygon_dashed(&mut self, p: &ConvexPolygon, c: &RGBColor) {
        if !p.is_empty() {
            self.items.push(Item::Dashed(closed(p), *c));
        }
    }

    /// A polyline, solid.
    pub fn line(&mut self, pts: &[Vec2], c: &RGBColor, width: u32) {
        self.items
            .push(Item::Outline(pts.iter().map(xy).collect(), *c, width));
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

    /// The runs of a polyline's points that `keep` accepts, dashed.
    pub fn dashed_where(&mut self, pts: &[Vec2], keep: impl Fn(Vec2) -> bool, c: &RGBColor) {
        let mut run: Vec<(f64, f64)> = Vec::new();
        for p in pts {
            if keep(*p) {
                run.push(xy(p));
            } else if run.len() > 1 {
                self.items.push(Item::Dashed(std::mem::take(&mut run), *c));
            } else {
                run.clear();
            }
        }
        if run.len() > 1 {
            self.items.push(Item::Dashed(run, *c));
        }
    }

    /// The axes' descriptions (default `x [m]`, `y [m]`).
    pub fn units(&mut self, x: &str, y: &str) {
        self.units = (x.into(), y.into());
    }

    /// A key entry, drawn beside the plot.
    pub fn legend(&mut self, entry: Entry) {
        self.legend.push(entry);
    }

    /// Frames the figure on `lo..hi` (with a margin) instead of the polygon given at creation.
    pub fn frame(&mut self, lo: Vec2, hi: Vec2) {
        let pad = 0.05 * (hi - lo).max();
        self.lo = lo.add_scalar(-pad);
        self.hi = hi.add_scalar(pad);
    }

    /// Widens the frame to hold `pts` (a path that left the workspace stays in view).
    pub fn include(&mut self, pts: &[Vec2]) {
        let pad = 0.05 * (self.hi - self.lo).max();
        for p in pts.iter().filter(|p| p.iter().all(|v| v.is_finite())) {
            self.lo = self.lo.inf(&p.add_scalar(-pad));
            self.hi = self.hi.sup(&p.add_scalar(pad));
        }
    }

    pub fn circle(&mut self, centre: Vec2, r: f64, c: &RGBColor) {
        self.items.push(Item::Circle(xy(&centre), r, *c));
    }

    pub fn marker(&mut self, at: Vec2, c: &RGBColor) {
        self.items.push(Item::Marker(xy(&at), *c));
    }

    /// A breach of the guarantee: a bold cross in a circle, and what happened beside it.
    pub fn breach(&mut self, at: Vec2, c: &RGBColor, text: &str) {
        self.items.push(Item::Breach(xy(&at), *c));
        self.label(at, text, c);
    }

    /// Text beside a point.
    pub fn label(&mut self, at: Vec2, text: &str, c: &RGBColor) {
        self.items.push(Item::Label(xy(&at), text.into(), *c));
    }

    /// The figure as a PNG file.
    pub fn finish_png(mut self, path: &std::path::Path) -> Result<()> {
        let size = self.canvas(1000);
        crate::figures::raster::write_png(path, size, |root| self.for_raster().draw_on(root))
    }

    /// The figure to draw on a raster (a PNG, an animation's frame).
    pub(crate) fn for_raster(mut self) -> Self {
        self.raster = true;
        self
    }

    /// The figure as an SVG document.
    pub fn finish(mut self) -> Result<String> {
        let size = self.canvas(720);
        super::svg(size, |root| self.draw_on(root))
    }

    /// The canvas for a plot `plot_width` pixels wide and its key: as tall as the frame needs at
    /// equal aspect, at most square; the key beside the plot, or, where the plot is too low for
    /// it (a 40 × 4 m corridor), in columns under it, so that a strip of a workspace gets a strip
    /// of a figure, not a square of blank paper. Sets where the key goes.
    fn canvas(&mut self, plot_width: u32) -> (u32, u32) {
        let span = self.hi - self.lo;
        let inner = f64::from(plot_width.saturating_sub(PLOT_MARGINS.0));
        let plot = inner * span.y / span.x + f64::from(PLOT_MARGINS.1);
        let plot = match plot.is_finite() {
            true => (plot.ceil() as u32).clamp(plot_width / 8, plot_width),
            false => plot_width,
        };
        let column = legend::width(plot_width);
        let beside = legend::height(column, self.legend.len());
        self.key_below = beside > plot;
        if self.key_below {
            (plot_width, plot + self.key_under_height(plot_width))
        } else {
            (plot_width + self.key_width(plot_width), plot)
        }
    }

    fn key_width(&self, plot_width: u32) -> u32 {
        if self.legend.is_empty() {
            0
        } else {
            legend::width(plot_width)
        }
    }

    /// The plot's area and the key's: the key beside the plot (a quarter of the plot's width,
    /// clamped), or under it in columns of that width ([`Figure::canvas`]).
    fn split<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, plotters::coord::Shift>,
    ) -> (
        DrawingArea<DB, plotters::coord::Shift>,
        DrawingArea<DB, plotters::coord::Shift>,
    ) {
        let (w, h) = root.dim_in_pixel();
        if self.legend.is_empty() {
            return root.split_horizontally(w);
        }
        if self.key_below {
            return root.split_vertically(h - self.key_under_height(w));
        }
        root.split_horizontally(w - legend::width(w * 4 / 5))
    }

    /// The height of the key in columns under a plot `width` pixels wide.
    fn key_under_height(&self, width: u32) -> u32 {
        let column = legend::width(width);
        legend::height(column, legend::rows(&self.legend, width / column))
    }

    /// The frame widened on one axis so that a metre is as long on both (`w × h` pixels).
    fn equal_aspect(&self, (w, h): (u32, u32)) -> (Vec2, Vec2) {
        let (span, centre) = (self.hi - self.lo, (self.hi + self.lo) / 2.0);
        let per_m = (f64::from(w) / span.x).min(f64::from(h) / span.y);
        let half = Vec2::new(f64::from(w), f64::from(h)) / (2.0 * per_m);
        (centre - half, centre + half)
    }

    /// Draws the figure on `root` (a file's, or an animation's next frame), the key on its
    /// right, and presents it.
    pub(crate) fn draw_on<DB: DrawingBackend>(
        self,
        root: DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        self.draw_into(&root)?;
        root.present()
            .map_err(|e| anyhow!("cannot draw the figure: {e}"))
    }

    /// Draws the figure on `root` without presenting it (a part of a larger canvas).
    fn draw_into<DB: DrawingBackend>(
        self,
        root: &DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("cannot draw the figure: {e}");
        root.fill(&WHITE).map_err(err)?;
        let (plot_area, key_area) = self.split(root);
        let (pw, ph) = plot_area.dim_in_pixel();
        // the caption, margins and label areas around the plotting area
        let (lo, hi) = self.equal_aspect((
            pw.saturating_sub(PLOT_MARGINS.0).max(1),
            ph.saturating_sub(PLOT_MARGINS.1).max(1),
        ));
        let mut chart = ChartBuilder::on(&plot_area)
            .caption(&self.title, ("sans-serif", 22))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(48)
            .build_cartesian_2d(lo.x..hi.x, lo.y..hi.y)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(self.units.0.as_str())
            .y_desc(self.units.1.as_str())
            .x_label_formatter(&|v| super::tick(*v))
            .y_label_formatter(&|v| super::tick(*v))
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
        let font = ("sans-serif", (f64::from(pw) / 55.0).clamp(10.0, 18.0)).into_font();
        for item in self.items {
            draw_item(&mut chart, item, (scale, self.raster), &font).map_err(err)?;
        }
        match self.key_below {
            true => legend::draw_columns(&key_area, &self.legend, legend::width(pw)),
            false => legend::draw(&key_area, &self.legend),
        }
    }
}

type Chart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

fn draw_item<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    item: Item,
    (scale, raster): (f64, bool),
    font: &FontDesc<'_>,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    match item {
        Item::Fill(pts, c, a) => {
            chart.draw_series(std::iter::once(Polygon::new(pts, c.mix(a).filled())))?;
        }
        Item::Outline(pts, c, w) => {
            chart.draw_series(super::thick_line(pts, c.stroke_width(w), raster))?;
        }
        Item::Dashed(pts, c) => {
            chart.draw_series(std::iter::once(DashedPathElement::new(
                pts,
                6,
                4,
                c.stroke_width(1),
            )))?;
        }
        Item::Dots(pts, c) => {
            chart.draw_series(pts.into_iter().map(|p| Circle::new(p, 1, c.filled())))?;
        }
        Item::Ring(p, c) => {
            chart.draw_series(std::iter::once(Circle::new(p, 5, c.stroke_width(2))))?;
        }
        Item::Circle(p, r, c) => {
            let radius = (r * scale).round() as i32;
            chart.draw_series(std::iter::once(Circle::new(p, radius, c.stroke_width(1))))?;
        }
        Item::Marker(p, c) => {
            chart.draw_series(std::iter::once(Cross::new(p, 5, c.stroke_width(2))))?;
        }
        Item::Breach(p, c) => {
            chart.draw_series(std::iter::once(Circle::new(p, 9, c.stroke_width(3))))?;
            chart.draw_series(std::iter::once(Cross::new(p, 6, c.stroke_width(3))))?;
        }
        Item::Label(p, text, c) => {
            let style = font.color(&c);
            chart.draw_series(std::iter::once(
                EmptyElement::at(p) + Text::new(text, (7, -16), style),
            ))?;
        }
    }
    Ok(())
}
