//! The agents' colours (`gvdeploy_scenario::palette`) for the figures (PNG, SVG, GIF) and the
//! replay page.

use plotters::style::RGBColor;

/// [`gvdeploy_scenario::palette::PALETTE`] as plotters' colours.
pub const PALETTE: [RGBColor; 20] = {
    let p = gvdeploy_scenario::palette::PALETTE;
    let mut out = [RGBColor(0, 0, 0); 20];
    let mut i = 0;
    while i < 20 {
        out[i] = RGBColor(p[i][0], p[i][1], p[i][2]);
        i += 1;
    }
    out
};

/// How much of a set's colour its opaque fill takes ([`tint`]).
pub const SET_TINT: f64 = 0.35;

/// `c` mixed with white, `share` of it `c`: the opaque colour a fill of `c` at that opacity shows
/// on white, so that nested sets drawn opaque, largest first, each show the colour of their key.
pub fn tint(c: &RGBColor, share: f64) -> RGBColor {
    let mix = |v: u8| (255.0 - share * (255.0 - f64::from(v))).round() as u8;
    RGBColor(mix(c.0), mix(c.1), mix(c.2))
}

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
