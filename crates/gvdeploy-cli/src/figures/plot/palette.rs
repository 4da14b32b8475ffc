//! The agents' colours: one palette for every figure (PNG, SVG, GIF) and the replay page.

use plotters::style::RGBColor;

/// Twenty colours, pairwise at least ΔE*ab 21 apart (CIE76; the figure test checks it), the
/// first ten Tableau's. A fleet of more than twenty agents repeats them, and its figures label
/// the agents with their numbers instead.
pub const PALETTE: [RGBColor; 20] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(0, 0, 128),
    RGBColor(128, 0, 0),
    RGBColor(0, 128, 128),
    RGBColor(128, 128, 0),
    RGBColor(240, 50, 230),
    RGBColor(154, 205, 50),
    RGBColor(255, 215, 0),
    RGBColor(0, 90, 50),
    RGBColor(176, 48, 96),
    RGBColor(0, 255, 127),
];

/// Agent `i`'s colour (0-based), cycling after [`PALETTE`]'s twenty.
pub fn palette(i: usize) -> &'static RGBColor {
    &PALETTE[i % PALETTE.len()]
}

/// Agent `i`'s colour as `#rrggbb`.
pub fn hex(i: usize) -> String {
    let RGBColor(r, g, b) = *palette(i);
    format!("#{r:02x}{g:02x}{b:02x}")
}

/// The palette as a JavaScript array literal, for the replay page.
pub fn js_array() -> String {
    let items: Vec<String> = (0..PALETTE.len())
        .map(|i| format!("\"{}\"", hex(i)))
        .collect();
    format!("[{}]", items.join(", "))
}

/// More agents than colours: the figures number them.
pub fn needs_labels(agents: usize) -> bool {
    agents > PALETTE.len()
}
