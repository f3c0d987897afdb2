//! Python bindings of conav: the `conav._conav` extension module behind the `conav` package
//! (`conav-py/python/conav`), built by maturin.
//!
//! * [`errors`] — `conav.Error` and its subclasses, carrying the library's messages.
//! * [`points`] — points from Python (complex or (..., 2) real arrays, scalars) and answers
//!   in the same form; the `errors="raise"|"nan"` policy.
//! * [`scene`] — `Scene`: files, TOML text, in-memory occupancy grids.
//! * [`map`] — `Map`: build/load/save, batch T, T′, T⁻¹ and point location.
//! * [`atlas`] — `Atlas`: a building covered by conformal charts — build/load/save, eval with
//!   the chart of every point, routes, the scene's robots run through it.
//! * [`atlas_simulate`] — `atlas.simulate()`: `AtlasRun`s (a `Run` with the chart of every
//!   sample, the route and the hand-over times) and the summary of `conav simulate`.
//! * [`atlas_controller`] — `AtlasController`: a robot's real-time controller on an atlas (one
//!   state → command and chart, hand-overs between charts).
//! * [`report`] — `map.report` / `map.timing()` as the dicts of `conav map --json`.
//! * [`navigation`] — `Navigation` (φ∘T with its Hessian) and `SphereNavigation` (φ), for the
//!   Koditschek–Rimon and the harmonic navigation functions.
//! * [`control`] — `Kinematic` and `Dynamic` laws: `command` on arrays of states.
//! * [`unicycle`] — `Unicycle`: the differential-drive law, (v, ω) on arrays of poses.
//! * [`controller`] — the real-time `Controller`: one state → one command, limits applied.
//! * [`simulate`] — `simulate(scene)`: runs as numpy arrays (with θ, v, ω for unicycles) and
//!   the summary.
//! * [`bench`] — private timing helpers for `conav-py/bench` (the Rust side of each number).

pub mod atlas;
pub mod atlas_controller;
pub mod atlas_simulate;
pub mod bench;
pub mod control;
pub mod controller;
pub mod errors;
pub mod map;
pub mod navigation;
pub mod points;
pub mod report;
pub mod scene;
pub mod simulate;
pub mod unicycle;

use pyo3::prelude::*;

#[pymodule]
fn _conav(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add_class::<scene::Scene>()?;
    m.add_class::<map::Map>()?;
    m.add_class::<atlas::Atlas>()?;
    m.add_class::<atlas_controller::AtlasController>()?;
    m.add_class::<navigation::Navigation>()?;
    m.add_class::<navigation::SphereNavigation>()?;
    m.add_class::<control::Kinematic>()?;
    m.add_class::<control::Dynamic>()?;
    m.add_class::<unicycle::Unicycle>()?;
    m.add_class::<controller::Controller>()?;
    m.add_class::<simulate::Run>()?;
    m.add_class::<simulate::Simulation>()?;
    m.add_class::<atlas_simulate::AtlasRun>()?;
    m.add_class::<atlas_simulate::AtlasSimulation>()?;
    m.add_function(wrap_pyfunction!(simulate::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(bench::rust_eval_seconds, m)?)?;
    m.add_function(wrap_pyfunction!(bench::rust_command_seconds, m)?)?;
    m.add_function(wrap_pyfunction!(bench::rust_controller_seconds, m)?)?;
    m.add_function(wrap_pyfunction!(bench::convert_seconds, m)?)?;
    m.add("INSIDE", map::INSIDE)?;
    m.add("ON_BOUNDARY", map::ON_BOUNDARY)?;
    m.add("OUTSIDE", map::OUTSIDE)?;
    m.add("MAX_EXPONENT", conav::navigation::MAX_EXPONENT)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
