//! Safe adaptive simulation of robots under their feedback laws.
//!
//! * [`dopri`] — one Dormand–Prince 5(4) step with its error estimate.
//! * [`params`] — run settings with documented defaults.
//! * [`record`] — the run record, samples, stop reasons and errors.
//! * [`observer`] — progress callbacks.
//! * [`run`] — the driver: step control, safety test, stop criteria.

pub mod dopri;
pub mod observer;
pub mod params;
pub mod record;
pub mod run;

pub use observer::{Flow, NoObserver, Observer, Progress};
pub use params::SimParams;
pub use record::{PoseSample, RunRecord, Sample, SimError, Start, StopReason};
pub use run::Simulator;
