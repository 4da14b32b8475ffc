//! A figure's key, drawn beside the plot (never over the data): a colour per agent and a glyph
//! per line style.

use anyhow::{anyhow, Result};
use plotters::element::DashedPathElement;
use plotters::prelude::*;

/// How an entry is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Glyph {
    /// A filled square (a cell's colour).
    Swatch,
    /// A solid line.
    Solid,
    /// A dashed line.
    Dashed,
    /// A row of dots.
    Dots,
    /// An open circle.
    Ring,
    /// A cross (×).
    Cross,
    /// A dashed square (a tightened set).
    DashedBox,
    /// A square filled and outlined as a cell is drawn (light, its edge solid).
    Cell,
    /// A square filled and outlined as an obstacle is drawn (dark).
    Obstacle,
    /// A bold cross in a circle (a breach).
    Breach,
    /// Nothing: a blank line between groups.
    Blank,
}

/// One line of a key.
#[derive(Clone, Debug)]
pub struct Entry {
    pub label: String,
    pub colour: RGBColor,
    pub glyph: Glyph,
}

impl Entry {
    pub fn new(label: impl Into<String>, colour: RGBColor, glyph: Glyph) -> Self {
        Self {
            label: label.into(),
            colour,
            glyph,
        }
    }
}

/// The key's width for a canvas `width` pixels wide.
pub fn width(canvas_width: u32) -> u32 {
    (canvas_width / 4).clamp(120, 300)
}

/// Draws `entries` top-down in `area` (pixel coordinates), each a glyph and its label.
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    entries: &[Entry],
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("cannot draw the key: {e}");
    let (w, h) = area.dim_in_pixel();
    let size = (w as f64 / 16.0).clamp(11.0, 16.0);
    let line = (size * 1.6) as i32;
    let font = ("sans-serif", size).into_font();
    let top = (h as i32 / 12).max(line);
    for (k, e) in entries.iter().enumerate() {
        let y = top + k as i32 * line;
        if y + line > h as i32 {
            break;
        }
        glyph(area, e, (6, y), (size * 1.6) as i32).map_err(err)?;
        area.draw(&Text::new(
            e.label.as_str(),
            (12 + (size * 1.6) as i32, y - (size * 0.55) as i32),
            font.color(&BLACK),
        ))
        .map_err(err)?;
    }
    Ok(())
}

fn glyph<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    e: &Entry,
    (x, y): (i32, i32),
    len: i32,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let c = e.colour;
    let half = len / 3;
    let mid = x + len / 2;
    match e.glyph {
        Glyph::Swatch => area.draw(&Rectangle::new(
            [(x + 2, y - half), (x + len - 2, y + half)],
            c.mix(0.5).filled(),
        )),
        Glyph::Solid => area.draw(&PathElement::new(
            vec![(x, y), (x + len, y)],
            c.stroke_width(2),
        )),
        Glyph::Dashed => area.draw(&DashedPathElement::new(
            vec![(x, y), (x + len, y)],
            6,
            4,
            c.stroke_width(1),
        )),
        Glyph::Dots => {
            for k in 0..4 {
                area.draw(&Circle::new((x + 2 + k * len / 4, y), 1, c.filled()))?;
            }
            Ok(())
        }
        Glyph::Ring => area.draw(&Circle::new((mid, y), 5, c.stroke_width(2))),
        Glyph::Cross => area.draw(&Cross::new((mid, y), 5, c.stroke_width(2))),
        Glyph::DashedBox => area.draw(&DashedPathElement::new(
            vec![
                (x + 2, y - half),
                (x + len - 2, y - half),
                (x + len - 2, y + half),
                (x + 2, y + half),
                (x + 2, y - half),
            ],
            4,
            3,
            c.stroke_width(1),
        )),
        Glyph::Cell | Glyph::Obstacle => {
            let fill = if e.glyph == Glyph::Cell { 0.12 } else { 0.45 };
            let corners = [(x + 2, y - half), (x + len - 2, y + half)];
            area.draw(&Rectangle::new(corners, c.mix(fill).filled()))?;
            area.draw(&Rectangle::new(corners, c.stroke_width(1)))
        }
        Glyph::Blank => Ok(()),
        Glyph::Breach => {
            area.draw(&Circle::new((mid, y), 7, c.stroke_width(2)))?;
            area.draw(&Cross::new((mid, y), 5, c.stroke_width(3)))
        }
    }
}
