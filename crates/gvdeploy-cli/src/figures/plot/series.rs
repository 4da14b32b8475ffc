//! Stacked time-series panels sharing the time axis, their key beside them.

use super::legend::{self, Entry, Glyph};
use anyhow::{anyhow, Result};
use plotters::prelude::*;

/// Stacked time-series panels sharing the time axis.
#[derive(Clone)]
pub struct TimeSeries {
    title: String,
    panels: Vec<Panel>,
    legend: Vec<Entry>,
}

#[derive(Clone)]
struct Panel {
    y_label: String,
    series: Vec<(RGBColor, Vec<(f64, f64)>)>,
}

impl TimeSeries {
    pub fn new(title: &str, panels: usize) -> Self {
        Self {
            title: title.into(),
            panels: (0..panels)
                .map(|_| Panel {
                    y_label: String::new(),
                    series: Vec::new(),
                })
                .collect(),
            legend: Vec::new(),
        }
    }

    pub fn y_label(&mut self, panel: usize, label: &str) {
        self.panels[panel].y_label = label.into();
    }

    /// A curve on `panel`, drawn solid in `c`.
    pub fn series(&mut self, panel: usize, c: &RGBColor, pts: Vec<(f64, f64)>) {
        self.panels[panel].series.push((*c, pts));
    }

    /// A key entry (a solid line in `c`), one for all panels.
    pub fn legend(&mut self, label: &str, c: &RGBColor) {
        self.legend.push(Entry::new(label, *c, Glyph::Solid));
    }

    pub fn finish(self) -> Result<String> {
        super::svg((900 + legend::width(900), 700), |root| {
            self.draw_on(root, false)
        })
    }

    pub fn finish_png(self, path: &std::path::Path) -> Result<()> {
        let w = 1200 + legend::width(1200);
        crate::figures::raster::write_png(path, (w, 930), |root| self.draw_on(root, true))
    }

    fn draw_on<DB: DrawingBackend>(
        self,
        root: DrawingArea<DB, plotters::coord::Shift>,
        raster: bool,
    ) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("cannot draw the figure: {e}");
        root.fill(&WHITE).map_err(err)?;
        let root = root.titled(&self.title, ("sans-serif", 22)).map_err(err)?;
        let (w, _) = root.dim_in_pixel();
        let (plots, key_area) = root.split_horizontally(w - legend::width(w * 4 / 5));
        let areas = plots.split_evenly((self.panels.len().max(1), 1));
        let t_max = self
            .panels
            .iter()
            .flat_map(|p| p.series.iter().flat_map(|s| s.1.iter().map(|q| q.0)))
            .fold(1e-9, f64::max);
        for (panel, area) in self.panels.into_iter().zip(areas) {
            let y_max = panel
                .series
                .iter()
                .flat_map(|s| s.1.iter().map(|q| q.1))
                .fold(1e-6, f64::max)
                * 1.08;
            let mut chart = ChartBuilder::on(&area)
                .margin(12)
                .x_label_area_size(36)
                .y_label_area_size(60)
                .build_cartesian_2d(0.0..t_max, 0.0..y_max)
                .map_err(err)?;
            chart
                .configure_mesh()
                .x_desc("t [s]")
                .y_desc(panel.y_label.as_str())
                .x_label_formatter(&|v| super::tick(*v))
                .y_label_formatter(&|v| super::tick(*v))
                .draw()
                .map_err(err)?;
            for (c, pts) in panel.series {
                chart
                    .draw_series(super::thick_line(pts, c.stroke_width(2), raster))
                    .map_err(err)?;
            }
        }
        legend::draw(&key_area, &self.legend)?;
        root.present().map_err(err)?;
        Ok(())
    }
}
