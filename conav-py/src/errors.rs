//! The exception hierarchy: `conav.Error` and one subclass per library error type, each raised
//! with the library's own message (which names the field, boundary or point at fault).

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;

create_exception!(
    conav,
    Error,
    PyException,
    "Base class of every error conav raises (bad shapes and dtypes raise TypeError/ValueError)."
);
create_exception!(
    conav,
    SceneError,
    Error,
    "A scene (TOML text, file or occupancy grid) is malformed or invalid."
);
create_exception!(
    conav,
    MapError,
    Error,
    "The conformal map could not be built, loaded or saved."
);
create_exception!(
    conav,
    EvalError,
    Error,
    "A point is outside the workspace or not finite (map and navigation evaluation)."
);
create_exception!(
    conav,
    InverseError,
    Error,
    "T⁻¹ failed: the point is outside the sphere world or Newton's method did not converge."
);
create_exception!(
    conav,
    NavigationError,
    Error,
    "The navigation function could not be built: goal outside the free space, bad exponent."
);
create_exception!(
    conav,
    ControlError,
    Error,
    "An invalid controller parameter (gain, mass, damping, speed, unicycle limits, final heading, dt)."
);
create_exception!(
    conav,
    SimulationError,
    Error,
    "A mission could not be set up or a robot's run lost its guarantee."
);

/// Turns a library error into the exception class `E` with the error's full message: its
/// `Display` followed by each cause the message does not already contain (as anyhow's `{:#}`).
pub fn raise<E: pyo3::type_object::PyTypeInfo>(error: &dyn std::error::Error) -> PyErr {
    PyErr::new::<E, _>(message(error))
}

/// The message of `error` with its chain of causes.
pub fn message(error: &dyn std::error::Error) -> String {
    let mut text = error.to_string();
    let mut cause = error.source();
    while let Some(c) = cause {
        let part = c.to_string();
        if !text.contains(&part) {
            text.push_str(": ");
            text.push_str(&part);
        }
        cause = c.source();
    }
    text
}

/// Registers the exception classes on the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("Error", py.get_type::<Error>())?;
    m.add("SceneError", py.get_type::<SceneError>())?;
    m.add("MapError", py.get_type::<MapError>())?;
    m.add("EvalError", py.get_type::<EvalError>())?;
    m.add("InverseError", py.get_type::<InverseError>())?;
    m.add("NavigationError", py.get_type::<NavigationError>())?;
    m.add("ControlError", py.get_type::<ControlError>())?;
    m.add("SimulationError", py.get_type::<SimulationError>())?;
    Ok(())
}
