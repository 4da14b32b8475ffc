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

/// A polyline of `style` as the elements to draw: one path, or for a raster (`raster`) of a line
/// wider than a pixel one path per segment. plotters fills a wide path as one polygon whose
/// inner corner at a sharp turn is the meeting point of two nearly parallel offsets, which can
/// lie far off the path (a phantom line across the figure); a segment alone has no corner. The
/// SVG renderers join paths themselves, and rightly.
pub fn thick_line<C: Clone>(
    pts: Vec<C>,
    style: plotters::style::ShapeStyle,
    raster: bool,
) -> Vec<plotters::element::PathElement<C>> {
    use plotters::element::PathElement;
    if !raster || style.stroke_width <= 1 {
        return vec![PathElement::new(pts, style)];
    }
    (pts.windows(2))
        .map(|s| PathElement::new(s.to_vec(), style))
        .collect()
}

/// The colour of a breach.
pub const BREACH: plotters::style::RGBColor = plotters::style::RGBColor(204, 0, 0);
/// The importance density's heat map (its darkest, at the density's largest value).
pub const DENSITY: plotters::style::RGBColor = plotters::style::RGBColor(214, 120, 20);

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

#[cfg(test)]
mod tests {
    use super::thick_line;
    use plotters::prelude::*;

    /// The pixels of colour `c` drawn outside the box `[lo, hi]` grown by `pad` pixels.
    fn outside(
        pixels: &[u8],
        w: u32,
        c: RGBColor,
        (lo, hi): ((i32, i32), (i32, i32)),
        pad: i32,
    ) -> usize {
        (pixels.chunks(3).enumerate())
            .filter(|(_, p)| p[0] == c.0 && p[1] == c.1 && p[2] == c.2)
            .filter(|(i, _)| {
                let (x, y) = ((*i as u32 % w) as i32, (*i as u32 / w) as i32);
                x < lo.0 - pad || x > hi.0 + pad || y < lo.1 - pad || y > hi.1 + pad
            })
            .count()
    }

    /// A zig-zag that turns back on itself (a noisy or worst-case error's path), drawn 2 and 4
    /// pixels wide on a raster: no pixel of it may lie beyond its bounding box grown by the
    /// width. Drawn as one path (what the figures did), it does.
    #[test]
    fn a_wide_zig_zag_on_a_raster_stays_within_its_box() {
        let (w, h) = (400u32, 400u32);
        let pts: Vec<(i32, i32)> = (0..40)
            .map(|i| (150 + (i % 2) * 60 + i / 3, 100 + (i * 37) % 11 + i))
            .collect();
        let lo = pts
            .iter()
            .fold((i32::MAX, i32::MAX), |m, p| (m.0.min(p.0), m.1.min(p.1)));
        let hi = pts
            .iter()
            .fold((i32::MIN, i32::MIN), |m, p| (m.0.max(p.0), m.1.max(p.1)));
        let c = RGBColor(10, 120, 200);
        let draw = |raster: bool, width: u32| {
            let mut pixels = vec![255u8; (w * h * 3) as usize];
            {
                let root = BitMapBackend::with_buffer(&mut pixels, (w, h)).into_drawing_area();
                for e in thick_line(pts.clone(), c.stroke_width(width), raster) {
                    root.draw(&e).unwrap();
                }
                root.present().unwrap();
            }
            outside(&pixels, w, c, (lo, hi), width as i32)
        };
        for width in [2, 4] {
            assert_eq!(draw(true, width), 0, "width {width}");
        }
        assert!(
            draw(false, 4) > 0,
            "one wide path no longer overshoots: the test shows nothing"
        );
    }
}
