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

/// A figure's rendering, run by a [`Painters`] thread.
type Job = Box<dyn FnOnce() + Send>;

/// Threads that render figures, each of which loads the figures' font (fontconfig's
/// configuration, the font file) as soon as it starts, while the scenario is validated and
/// run: plotters keeps its fonts per thread, so a fresh thread for each figure loaded the font
/// again for each (docs/benchmarks.md: font loading was the larger part of the figures' time).
pub struct Painters {
    queues: Vec<std::sync::mpsc::Sender<Job>>,
}

/// What a [`Painters`] thread hands back.
pub type Painted<T> = std::sync::mpsc::Receiver<Result<T>>;

impl Painters {
    /// Starts `n` threads (at least one), each loading the font at once: loading them one after
    /// the other spares the second fontconfig's configuration but made the run slower (the
    /// second is still loading when the figures start).
    pub fn start(n: usize) -> Result<Self> {
        let queues = (0..n.max(1))
            .map(|k| {
                let (tx, rx) = std::sync::mpsc::channel::<Job>();
                let thread = std::thread::Builder::new().name(format!("gvdeploy-painter-{k}"));
                thread
                    .spawn(move || {
                        let _ = ("sans-serif", 22).into_font().box_size("0.5 m");
                        for job in rx {
                            job();
                        }
                    })
                    .map_err(|e| anyhow!("cannot start a figure's renderer: {e}"))?;
                Ok(tx)
            })
            .collect::<Result<_>>()?;
        Ok(Self { queues })
    }

    /// Queues `job` on thread `i` (modulo their number), behind what it was given before.
    pub fn paint<T: Send + 'static>(
        &self,
        i: usize,
        job: impl FnOnce() -> Result<T> + Send + 'static,
    ) -> Painted<T> {
        let (tx, rx) = std::sync::mpsc::channel();
        let job: Job = Box::new(move || {
            let _ = tx.send(job());
        });
        // a thread that stopped drops the job, and its receiver reports it
        let _ = self.queues[i % self.queues.len()].send(job);
        rx
    }

    /// What a job handed back, once it is done.
    pub fn wait<T>(painted: Painted<T>) -> Result<T> {
        painted
            .recv()
            .unwrap_or_else(|_| Err(anyhow!("a figure's renderer stopped")))
    }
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
