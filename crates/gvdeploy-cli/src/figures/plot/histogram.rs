//! A histogram of one number over a sweep's runs, with whole-number counts and the zero of its
//! axis in view.

use super::palette;
use anyhow::{anyhow, Result};
use plotters::prelude::*;

/// A histogram of `values` in `bins` equal bins over a range that holds 0, titled, with
/// `x_label` under its axis.
pub fn histogram(values: &[f64], bins: usize, title: &str, x_label: &str) -> Histogram {
    let finite = values.iter().copied().filter(|v| v.is_finite());
    let lo = finite.clone().fold(0.0, f64::min);
    let hi = finite.fold(0.0, f64::max);
    let hi = if hi > lo { hi } else { lo + 1.0 };
    let width = (hi - lo) / bins.max(1) as f64;
    let mut counts = vec![0u32; bins.max(1)];
    for &v in values.iter().filter(|v| v.is_finite()) {
        let i = (((v - lo) / width) as usize).min(counts.len() - 1);
        counts[i] += 1;
    }
    Histogram {
        title: title.into(),
        x_label: x_label.into(),
        lo,
        width,
        counts,
    }
}

/// Counts in equal bins, drawn as bars.
pub struct Histogram {
    title: String,
    x_label: String,
    lo: f64,
    width: f64,
    counts: Vec<u32>,
}

impl Histogram {
    /// As SVG text.
    pub fn finish(&self) -> Result<String> {
        super::svg((800, 500), |root| self.draw_on(root))
    }

    /// As a PNG file.
    pub fn finish_png(&self, path: &std::path::Path) -> Result<()> {
        crate::figures::raster::write_png(path, (1200, 750), |root| self.draw_on(root))
    }

    /// The count axis' top: a whole number above the tallest bar.
    fn top(&self) -> u32 {
        let tallest = self.counts.iter().copied().max().unwrap_or(0).max(1);
        tallest + tallest.div_ceil(10)
    }

    fn draw_on<DB: DrawingBackend>(
        &self,
        root: DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("cannot draw the figure: {e}");
        root.fill(&WHITE).map_err(err)?;
        let hi = self.lo + self.width * self.counts.len() as f64;
        let top = self.top();
        let mut chart = ChartBuilder::on(&root)
            .caption(&self.title, ("sans-serif", 22))
            .margin(16)
            .x_label_area_size(40)
            .y_label_area_size(56)
            .build_cartesian_2d(self.lo..hi, 0u32..top)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(self.x_label.as_str())
            .y_desc("runs")
            .x_label_formatter(&|v| super::tick(*v))
            .y_labels(top.min(10) as usize + 1)
            .draw()
            .map_err(err)?;
        let bars = self.counts.iter().enumerate().map(|(i, &c)| {
            let x0 = self.lo + self.width * i as f64;
            Rectangle::new(
                [(x0, 0), (x0 + self.width, c)],
                palette::palette(0).mix(0.7).filled(),
            )
        });
        chart.draw_series(bars).map_err(err)?;
        // the zero of the axis: for a margin, the cell's boundary
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(0.0, 0), (0.0, top)],
                BLACK.stroke_width(1),
            )))
            .map_err(err)?;
        root.present().map_err(err)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_range_holds_zero_and_every_value_is_counted() {
        let h = histogram(&[0.5, 0.6, 0.61, f64::NAN], 10, "t", "x");
        assert_eq!(h.lo, 0.0);
        assert_eq!(h.counts.iter().sum::<u32>(), 3);
        let h = histogram(&[-0.3, 0.2], 5, "t", "x");
        assert!(h.lo <= -0.3 && h.lo + h.width * 5.0 >= 0.2);
        assert!(h.top() >= 2);
    }
}
