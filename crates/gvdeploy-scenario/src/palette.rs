//! The agents' colours: one palette for every output (figures, GIF, the replay page, MCAP
//! markers, the ROS 2 agents' markers).

/// Twenty colours, pairwise at least ΔE*ab 21 apart (CIE76; the figure test checks it), the
/// first ten Tableau's. A fleet of more than twenty agents repeats them, and its figures label
/// the agents with their numbers instead.
pub const PALETTE: [[u8; 3]; 20] = [
    [31, 119, 180],
    [214, 39, 40],
    [44, 160, 44],
    [148, 103, 189],
    [255, 127, 14],
    [23, 190, 207],
    [140, 86, 75],
    [227, 119, 194],
    [127, 127, 127],
    [188, 189, 34],
    [0, 0, 128],
    [128, 0, 0],
    [0, 128, 128],
    [128, 128, 0],
    [240, 50, 230],
    [154, 205, 50],
    [255, 215, 0],
    [0, 90, 50],
    [176, 48, 96],
    [0, 255, 127],
];

/// Agent `i`'s colour (0-based), cycling after [`PALETTE`]'s twenty.
pub fn rgb(i: usize) -> [u8; 3] {
    PALETTE[i % PALETTE.len()]
}

/// Agent `i`'s colour with components in `0..=1` (ROS 2's `ColorRGBA`).
pub fn unit_rgb(i: usize) -> [f32; 3] {
    rgb(i).map(|c| f32::from(c) / 255.0)
}
