//! A sweep's progress: runs done, runs/s and the time left, as a bar on a terminal and as a line
//! every 10 s elsewhere (a Slurm task's or a pod's log), unless `--quiet`.

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// How often a line is logged when standard error is not a terminal.
const EVERY: Duration = Duration::from_secs(10);

pub(super) struct Reporter {
    bar: ProgressBar,
    /// When not on a terminal: the label, the start and the last line's time.
    log: Option<(String, Instant, Instant)>,
    total: u64,
    done: u64,
}

impl Reporter {
    /// Progress over `total` runs, the lines labelled with `label` (`sweep`, `shard 1 of 4`).
    pub fn new(quiet: bool, total: u64, label: &str) -> Self {
        let terminal = std::io::stderr().is_terminal();
        let bar = if quiet || !terminal {
            ProgressBar::hidden()
        } else {
            let bar = ProgressBar::new(total);
            let template = format!("{{spinner}} {label} [{{bar:40}}] {{pos}}/{{len}} runs, {{per_sec}}, ETA {{eta}}, {{msg}}");
            if let Ok(style) = ProgressStyle::with_template(&template) {
                bar.set_style(style.progress_chars("=> "));
            }
            bar
        };
        let now = Instant::now();
        let log = (!quiet && !terminal).then(|| (label.to_string(), now, now));
        Self {
            bar,
            log,
            total,
            done: 0,
        }
    }

    /// One more run done; `unsafe_runs` so far.
    pub fn inc(&mut self, unsafe_runs: usize) {
        self.done += 1;
        self.bar.inc(1);
        self.bar.set_message(format!("{unsafe_runs} unsafe"));
        let Some((label, start, last)) = &mut self.log else {
            return;
        };
        let now = Instant::now();
        if now.duration_since(*last) < EVERY && self.done < self.total {
            return;
        }
        *last = now;
        let elapsed = now.duration_since(*start).as_secs_f64().max(1e-9);
        let rate = self.done as f64 / elapsed;
        let left = (self.total - self.done) as f64 / rate.max(1e-9);
        eprintln!(
            "gvdeploy: {label}: {}/{} runs, {rate:.1} runs/s, ETA {left:.0} s, {unsafe_runs} unsafe",
            self.done, self.total
        );
    }

    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
