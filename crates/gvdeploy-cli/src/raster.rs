//! Raster output of the figures: plotters' bitmap backend into a buffer, encoded here.

use anyhow::{anyhow, Result};
use plotters::prelude::*;

/// A figure drawn into an RGB buffer and saved as a PNG with fast compression: the same pixels
/// as plotters' own PNG output, in a third of the time (its encoder compresses at the default
/// level, the larger part of a figure's cost).
pub fn write_png(
    path: &std::path::Path,
    (w, h): (u32, u32),
    draw: impl FnOnce(DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>) -> Result<()>,
) -> Result<()> {
    let mut pixels = vec![0u8; w as usize * h as usize * 3];
    draw(BitMapBackend::with_buffer(&mut pixels, (w, h)).into_drawing_area())?;
    let file =
        std::fs::File::create(path).map_err(|e| anyhow!("cannot write {}: {e}", path.display()))?;
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), w, h);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(png::Compression::Fast);
    let saved = encoder
        .write_header()
        .and_then(|mut writer| writer.write_image_data(&pixels));
    saved.map_err(|e| anyhow!("cannot write {}: {e}", path.display()))
}

/// Loads the figures' font (fontconfig's configuration, the font file) on a thread of its own,
/// while the scenario is validated and run on the others: the first text a figure draws would
/// otherwise wait for it (about 10 ms).
pub fn warm_fonts() {
    std::thread::spawn(|| {
        let _ = ("sans-serif", 22).into_font().box_size("0.5 m");
    });
}

/// `frames` frames drawn by `draw(area, k)` as an animated GIF of `size` pixels, `delay_ms`
/// apart, written to a temporary sibling of `path` and renamed into place (no half-written
/// animation is left behind).
pub fn write_gif(
    path: &std::path::Path,
    (size, delay_ms, frames): ((u32, u32), u32, usize),
    mut draw: impl FnMut(&DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>, usize) -> Result<()>,
) -> Result<()> {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned());
    let tmp = path.with_file_name(format!(
        ".{}.tmp-{}",
        name.unwrap_or_default(),
        std::process::id()
    ));
    let drawn = (|| -> Result<()> {
        let backend = BitMapBackend::gif(&tmp, size, delay_ms)
            .map_err(|e| anyhow!("cannot write {}: {e}", path.display()))?;
        let root = backend.into_drawing_area();
        for k in 0..frames {
            draw(&root, k)?;
        }
        Ok(())
    })();
    match drawn.and_then(|()| {
        std::fs::rename(&tmp, path).map_err(|e| anyhow!("cannot write {}: {e}", path.display()))
    }) {
        Ok(()) => Ok(()),
        Err(e) => {
            let _ = std::fs::remove_file(&tmp);
            Err(e)
        }
    }
}
