//! Progress reporting: the driver calls an observer after every accepted step.

use super::record::Sample;

/// What the observer sees after an accepted step.
#[derive(Clone, Copy, Debug)]
pub struct Progress<'r> {
    pub sample: &'r Sample,
    pub distance_to_goal: f64,
    pub accepted_steps: usize,
    pub rejected_steps: usize,
    pub unsafe_steps: usize,
    pub t_max: f64,
}

/// Whether the run should go on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Flow {
    Continue,
    /// End the run with `StopReason::Cancelled`.
    Stop,
}

/// Receives progress; closures `FnMut(&Progress) -> Flow` are observers.
pub trait Observer {
    fn observe(&mut self, progress: &Progress<'_>) -> Flow;
}

impl<F: FnMut(&Progress<'_>) -> Flow> Observer for F {
    fn observe(&mut self, progress: &Progress<'_>) -> Flow {
        self(progress)
    }
}

/// Observes nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoObserver;

impl Observer for NoObserver {
    fn observe(&mut self, _: &Progress<'_>) -> Flow {
        Flow::Continue
    }
}
