//! Progress bars on a terminal for the map build (an observer of the Koebe iteration).

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use conav::conformal::Progress;
use indicatif::{ProgressBar, ProgressStyle};

/// Shows a spinner with the current sweep and change once a build has run for a second, and
/// only when stderr is a terminal (so logs and pipes stay clean).
pub struct BuildProgress {
    started: Instant,
    bar: Option<ProgressBar>,
    enabled: bool,
}

impl BuildProgress {
    pub fn new() -> Self {
        BuildProgress {
            started: Instant::now(),
            bar: None,
            enabled: std::io::stderr().is_terminal(),
        }
    }

    pub fn observe(&mut self, event: Progress<'_>) {
        if !self.enabled {
            return;
        }
        if self.bar.is_none() && self.started.elapsed() > Duration::from_secs(1) {
            let bar = ProgressBar::new_spinner();
            bar.set_style(
                ProgressStyle::with_template("{spinner} building map: {msg} [{elapsed}]")
                    .expect("valid template"),
            );
            bar.enable_steady_tick(Duration::from_millis(120));
            self.bar = Some(bar);
        }
        if let (Some(bar), Progress::Sweep { sweep, change }) = (&self.bar, event) {
            bar.set_message(format!("sweep {sweep}, change {change:.2e}"));
        }
    }

    pub fn finish(&mut self) {
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
        }
    }
}

/// A bar over the named steps of a longer job (the demo), drawn only on a terminal and only
/// once the job has run for a second.
pub struct StepProgress {
    started: Instant,
    bar: Option<ProgressBar>,
    enabled: bool,
    total: u64,
    done: u64,
}

impl StepProgress {
    pub fn new(total: u64) -> Self {
        StepProgress {
            started: Instant::now(),
            bar: None,
            enabled: std::io::stderr().is_terminal(),
            total,
            done: 0,
        }
    }

    /// Marks the previous step done and names the next one.
    pub fn step(&mut self, next: &str) {
        if !self.enabled {
            return;
        }
        if self.bar.is_none() && self.started.elapsed() > Duration::from_secs(1) {
            let bar = ProgressBar::new(self.total);
            bar.set_style(
                ProgressStyle::with_template("{bar:30} {pos}/{len} {msg} [{elapsed}]")
                    .expect("valid template"),
            );
            bar.set_position(self.done);
            self.bar = Some(bar);
        }
        if let Some(bar) = &self.bar {
            bar.set_position(self.done);
            bar.set_message(next.to_string());
        }
        self.done += 1;
    }

    pub fn finish(&mut self) {
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
        }
    }
}
