//! Progress of long jobs on stderr: a spinner or bar on a terminal, one plain line per step
//! when stderr is a log or a pipe (the map build is an observer of the Koebe iteration).

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use conav::conformal::Progress;
use indicatif::{ProgressBar, ProgressStyle};

/// Progress shows only once a job has run this long (quick runs stay silent).
const QUIET_FOR: Duration = Duration::from_secs(1);

/// The map build: on a terminal a spinner with the node-count stage, the sweep and the change;
/// elsewhere a line per sweep. Either only once the build has run for a second.
pub struct BuildProgress {
    started: Instant,
    bar: Option<ProgressBar>,
    terminal: bool,
    /// Nodes per boundary (largest) of the current stage: refinement restarts the sweeps at a
    /// larger node count, so "sweep 1" follows "sweep 4" with a new stage.
    nodes: usize,
    stage: usize,
}

impl BuildProgress {
    pub fn new() -> Self {
        BuildProgress {
            started: Instant::now(),
            bar: None,
            terminal: std::io::stderr().is_terminal(),
            nodes: 0,
            stage: 0,
        }
    }

    pub fn observe(&mut self, event: Progress<'_>) {
        match event {
            Progress::Step { boundaries, .. } => {
                let nodes = boundaries.iter().map(Vec::len).max().unwrap_or(0);
                if nodes != self.nodes {
                    self.nodes = nodes;
                    self.stage += 1;
                }
            }
            Progress::Sweep { sweep, change } => {
                if self.started.elapsed() < QUIET_FOR {
                    return;
                }
                let msg = format!(
                    "stage {} ({} nodes per boundary): sweep {sweep}, change {change:.2e}",
                    self.stage.max(1),
                    self.nodes
                );
                if !self.terminal {
                    eprintln!(
                        "conav: building map: {msg} [{:.1} s]",
                        self.started.elapsed().as_secs_f64()
                    );
                    return;
                }
                let bar = self.bar.get_or_insert_with(|| {
                    let bar = ProgressBar::new_spinner();
                    bar.set_style(
                        ProgressStyle::with_template("{spinner} building map: {msg} [{elapsed}]")
                            .expect("valid template"),
                    );
                    bar.enable_steady_tick(Duration::from_millis(120));
                    bar
                });
                bar.set_message(msg);
            }
        }
    }

    pub fn finish(&mut self) {
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
        }
    }
}

/// A bar over the named steps of a longer job (demo, simulate): on a terminal once the job has
/// run for a second; elsewhere one line per step (every step when `always`, else once the job
/// has run for a second).
pub struct StepProgress {
    started: Instant,
    bar: Option<ProgressBar>,
    terminal: bool,
    always: bool,
    total: u64,
    done: u64,
}

impl StepProgress {
    pub fn new(total: u64, always: bool) -> Self {
        StepProgress {
            started: Instant::now(),
            bar: None,
            terminal: std::io::stderr().is_terminal(),
            always,
            total,
            done: 0,
        }
    }

    /// Marks the previous step done and names the next one.
    pub fn step(&mut self, next: &str) {
        self.done += 1;
        let elapsed = self.started.elapsed();
        if !self.terminal {
            if self.always || elapsed > QUIET_FOR {
                eprintln!(
                    "conav: step {}/{}: {next} [{:.1} s]",
                    self.done,
                    self.total,
                    elapsed.as_secs_f64()
                );
            }
            return;
        }
        if self.bar.is_none() && elapsed > QUIET_FOR {
            let bar = ProgressBar::new(self.total);
            bar.set_style(
                ProgressStyle::with_template("{bar:30} {pos}/{len} {msg} [{elapsed}]")
                    .expect("valid template"),
            );
            self.bar = Some(bar);
        }
        if let Some(bar) = &self.bar {
            bar.set_position(self.done - 1);
            bar.set_message(next.to_string());
        }
    }

    pub fn finish(&mut self) {
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
        }
    }
}
