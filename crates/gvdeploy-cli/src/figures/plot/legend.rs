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
    /// A square filled opaque in the colour's tint and outlined in it (a set of nested sets drawn
    /// with [`super::Figure::sets_tinted`]).
    Tint,
    /// A bold cross in a circle (a breach).
    Breach,
    /// An unfilled square, its edge solid (a crowded fleet's cell).
    Outline,
    /// One dot (a crowded fleet's last real position).
    Dot,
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

/// The font size of a key `width` pixels wide.
fn font_size(width: u32) -> f64 {
    (f64::from(width) / 16.0).clamp(11.0, 16.0)
}

/// The height a key `width` pixels wide needs for `entries` lines (as [`draw`] lays them out).
pub fn height(width: u32, entries: usize) -> u32 {
    if entries == 0 {
        return 0;
    }
    let line = (font_size(width) * 1.6) as u32;
    // the top margin is at least a line and a twelfth of the height
    ((entries as u32 + 2) * line * 12).div_ceil(11)
}

/// The rows of a key in `columns` columns ([`draw_columns`]; its blank separators left out).
pub fn rows(entries: &[Entry], columns: u32) -> usize {
    let n = entries.iter().filter(|e| e.glyph != Glyph::Blank).count();
    n.div_ceil(columns.max(1) as usize)
}

/// Draws `entries` in columns `column` pixels wide across `area`, top-down in each, without
/// blank separators (a key under a wide plot).
pub fn draw_columns<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    entries: &[Entry],
    column: u32,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let (w, _) = area.dim_in_pixel();
    let columns = (w / column).max(1);
    let shown: Vec<Entry> = (entries.iter())
        .filter(|e| e.glyph != Glyph::Blank)
        .cloned()
        .collect();
    let rows = rows(entries, columns).max(1);
    let mut rest = area.clone();
    for chunk in shown.chunks(rows) {
        let (this, next) = rest.split_horizontally(column.min(rest.dim_in_pixel().0));
        draw(&this, chunk)?;
        rest = next;
    }
    Ok(())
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
    let size = font_size(w);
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
        Glyph::Tint => {
            let corners = [(x + 2, y - half), (x + len - 2, y + half)];
            let fill = super::palette::tint(&c, super::palette::SET_TINT);
            area.draw(&Rectangle::new(corners, fill.filled()))?;
            area.draw(&Rectangle::new(corners, c.stroke_width(1)))
        }
        Glyph::Outline => area.draw(&Rectangle::new(
            [(x + 2, y - half), (x + len - 2, y + half)],
            c.stroke_width(1),
        )),
        Glyph::Dot => area.draw(&Circle::new((mid, y), 1, c.filled())),
        Glyph::Blank => Ok(()),
        Glyph::Breach => {
            area.draw(&Circle::new((mid, y), 7, c.stroke_width(2)))?;
            area.draw(&Cross::new((mid, y), 5, c.stroke_width(3)))
        }
    }
}
