//! Figures with plotters: the plane ([`Figure`]), time series ([`TimeSeries`]), histograms, one
//! palette for all of them and the replay page, and keys drawn beside the data.

mod figure;
mod histogram;
pub mod legend;
pub mod palette;
mod series;

pub use figure::{side_by_side, Figure};
pub use histogram::histogram;
pub use legend::{Entry, Glyph};
pub use palette::palette;
pub use plotters::style::colors::BLACK;
pub use series::TimeSeries;

/// The colour of a breach.
pub const BREACH: plotters::style::RGBColor = plotters::style::RGBColor(204, 0, 0);

/// A tick's label: the shortest decimal of the value to a millionth, never `-0`.
pub fn tick(v: f64) -> String {
    let r = (v * 1e6).round() / 1e6;
    if r == 0.0 {
        "0".into()
    } else {
        r.to_string()
    }
}

/// An SVG document of `size` pixels, drawn by `draw` on its root area.
pub fn svg(
    size: (u32, u32),
    draw: impl FnOnce(
        plotters::drawing::DrawingArea<plotters::prelude::SVGBackend<'_>, plotters::coord::Shift>,
    ) -> anyhow::Result<()>,
) -> anyhow::Result<String> {
    use plotters::prelude::IntoDrawingArea;
    let mut text = String::new();
    draw(plotters::prelude::SVGBackend::with_string(&mut text, size).into_drawing_area())?;
    Ok(text)
}
