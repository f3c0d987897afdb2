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
