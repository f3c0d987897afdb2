//! Points from Python: a complex scalar, a complex ndarray of any shape, or a real array of
//! shape (..., 2) (x, y in the last axis); and answers returned in the same form.
//!
//! ```text
//! input                               points            an answer per point comes back as
//! complex / float / int scalar        1                 a Python complex (or float)
//! complex64/complex128 array, shape S  prod(S)          complex128 array, shape S
//! real/integer array, shape S + (2,)   prod(S)          float64 array, shape S + (2,)
//! anything else array-like            converted by numpy.asarray, then as above
//! ```
//!
//! Every input is copied into Rust memory before the GIL is released, so another Python thread
//! writing the array meanwhile cannot race with the evaluation (one memcpy, also for real
//! (..., 2) arrays: a few % of an evaluation). Answers are handed to numpy without a copy (a real
//! (..., 2) answer reuses the complex vector's memory). Bad dtypes raise `TypeError`, bad
//! shapes `ValueError`.

use num_complex::Complex64 as C64;
use numpy::{
    PyArray1, PyArrayDescrMethods, PyArrayDyn, PyArrayMethods, PyUntypedArray,
    PyUntypedArrayMethods, dtype as np_dtype,
};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyBool, PyComplex, PyFloat, PyInt};

/// How the points were given, and so how answers go back.
#[derive(Clone, Debug, PartialEq)]
pub enum Form {
    /// A Python number.
    Scalar,
    /// A complex array of this shape.
    Complex(Vec<usize>),
    /// A real array of this shape followed by an axis of length 2.
    Pairs(Vec<usize>),
}

/// Points read from Python, flattened in C order.
pub struct Points {
    pub zs: Vec<C64>,
    pub form: Form,
}

impl Points {
    /// The shape of the points (without the trailing axis of 2 of a real array).
    pub fn shape(&self) -> &[usize] {
        match &self.form {
            Form::Scalar => &[],
            Form::Complex(s) | Form::Pairs(s) => s,
        }
    }

    /// "points[i, j]" for the flat index `k`, for messages.
    pub fn describe(&self, what: &str, k: usize) -> String {
        let shape = self.shape();
        if shape.is_empty() {
            return what.to_string();
        }
        let mut index = vec![0; shape.len()];
        let mut rest = k;
        for (axis, &n) in shape.iter().enumerate().rev() {
            index[axis] = rest % n.max(1);
            rest /= n.max(1);
        }
        let parts: Vec<String> = index.iter().map(|i| i.to_string()).collect();
        format!("{what}[{}]", parts.join(", "))
    }
}

fn numpy_function<'py>(
    py: Python<'py>,
    cell: &'static PyOnceLock<Py<PyAny>>,
    name: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let f = cell.get_or_try_init(py, || -> PyResult<_> {
        Ok(py.import("numpy")?.getattr(name)?.unbind())
    })?;
    Ok(f.bind(py).clone())
}

fn asarray<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    static F: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
    numpy_function(obj.py(), &F, "asarray")?.call1((obj,))
}

/// `numpy.require(obj, dtype, "CA")`: C-contiguous and aligned (what a Rust slice needs), a
/// copy only when needed.
fn contiguous<'py>(
    obj: &Bound<'py, PyAny>,
    dtype: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    static F: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
    numpy_function(obj.py(), &F, "require")?.call1((obj, dtype, "CA"))
}

/// Reads points from `obj` (see the module documentation); `what` names the argument.
pub fn read(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Points> {
    let py = obj.py();
    if obj.is_instance_of::<PyComplex>()
        || obj.is_instance_of::<PyFloat>()
        || (obj.is_instance_of::<PyInt>() && !obj.is_instance_of::<PyBool>())
    {
        let z: C64 = obj.extract()?;
        return Ok(Points {
            zs: vec![z],
            form: Form::Scalar,
        });
    }
    // Fast paths: contiguous float64 and complex128 arrays are read without calling numpy.
    if let Ok(a) = obj.cast::<PyArrayDyn<C64>>()
        && a.is_c_contiguous()
        && a.is_aligned()
    {
        // SAFETY: the GIL is held and the slice is copied at once, so no Python code can
        // write the array meanwhile; this crate never borrows numpy arrays mutably.
        let zs = unsafe { a.as_slice() }
            .map_err(|e| PyValueError::new_err(e.to_string()))?
            .to_vec();
        return Ok(Points {
            zs,
            form: Form::Complex(a.shape().to_vec()),
        });
    }
    if let Ok(a) = obj.cast::<PyArrayDyn<f64>>()
        && a.is_c_contiguous()
        && a.is_aligned()
    {
        let shape = pair_shape(a.shape(), what)?;
        // SAFETY: as above (GIL held, copied at once).
        let xy = unsafe { a.as_slice() }.map_err(|e| PyValueError::new_err(e.to_string()))?;
        return Ok(Points {
            zs: pairs_to_complex(xy),
            form: Form::Pairs(shape),
        });
    }
    let array = if obj.is_instance_of::<PyUntypedArray>() {
        obj.clone()
    } else {
        asarray(obj).map_err(|e| {
            PyTypeError::new_err(format!(
                "{what} must be a complex number, a complex array or a real array of shape (..., 2); numpy could not convert it: {e}"
            ))
        })?
    };
    let untyped = array.cast::<PyUntypedArray>()?;
    let kind = untyped.dtype().kind();
    match kind {
        b'c' => {
            let a = contiguous(&array, np_dtype::<C64>(py).as_any())?;
            read(&a, what)
        }
        b'f' | b'i' | b'u' => {
            pair_shape(untyped.shape(), what)?;
            let a = contiguous(&array, np_dtype::<f64>(py).as_any())?;
            read(&a, what)
        }
        _ => Err(PyTypeError::new_err(format!(
            "{what} must be complex or real numbers, got an array of dtype {}",
            untyped.dtype()
        ))),
    }
}

/// The point shape of a real array: all axes but the last, which must have length 2.
fn pair_shape(shape: &[usize], what: &str) -> PyResult<Vec<usize>> {
    match shape.split_last() {
        Some((2, rest)) => Ok(rest.to_vec()),
        _ => Err(PyValueError::new_err(format!(
            "{what}: a real array must have shape (..., 2) (x, y in the last axis), got shape {shape:?}; use a complex array for points x + iy"
        ))),
    }
}

/// Answers (one complex number per point) in the form the points came in: a Python complex,
/// a complex array of the points' shape, or a real array with a trailing axis of 2.
pub fn complex_out<'py>(
    py: Python<'py>,
    form: &Form,
    values: Vec<C64>,
) -> PyResult<Bound<'py, PyAny>> {
    match form {
        Form::Scalar => Ok(PyComplex::from_doubles(py, values[0].re, values[0].im).into_any()),
        Form::Complex(shape) => shaped(PyArray1::from_vec(py, values), shape),
        Form::Pairs(shape) => {
            let mut full = shape.clone();
            full.push(2);
            shaped(PyArray1::from_vec(py, complex_to_pairs(values)), &full)
        }
    }
}

/// (x, y) rows as complex numbers: one copy of the memory (Complex64 is `repr(C)` {re, im},
/// two f64 with the alignment of f64), where an element-wise conversion was measured at 5 % of
/// an evaluation of 10⁶ points.
fn pairs_to_complex(xy: &[f64]) -> Vec<C64> {
    debug_assert!(xy.len().is_multiple_of(2));
    // SAFETY: Complex<f64> is #[repr(C)] with fields re, im: the layout of [f64; 2], with the
    // same alignment as f64; `xy` holds len/2 such pairs.
    unsafe { std::slice::from_raw_parts(xy.as_ptr().cast::<C64>(), xy.len() / 2) }.to_vec()
}

/// Complex numbers as (x, y) rows without copying: the vector's allocation is reused.
fn complex_to_pairs(values: Vec<C64>) -> Vec<f64> {
    let mut values = std::mem::ManuallyDrop::new(values);
    let (ptr, len, cap) = (values.as_mut_ptr(), values.len(), values.capacity());
    // SAFETY: the allocation was made for `cap` Complex<f64> (16 bytes, align 8 each), which is
    // exactly the size and alignment of 2·cap f64; its first 2·len f64 are initialised (the
    // re, im of each value, #[repr(C)]); the original vector is never dropped.
    unsafe { Vec::from_raw_parts(ptr.cast::<f64>(), 2 * len, 2 * cap) }
}

/// A flat array given `shape` (no reshape call for a 1-D shape: it costs more than a single
/// control command).
fn shaped<'py, T: numpy::Element>(
    flat: Bound<'py, PyArray1<T>>,
    shape: &[usize],
) -> PyResult<Bound<'py, PyAny>> {
    if shape.len() == 1 {
        Ok(flat.into_any())
    } else {
        Ok(flat.reshape(shape.to_vec())?.into_any())
    }
}

/// Real answers (one per point): a Python float or a float64 array of the points' shape.
pub fn real_out<'py>(
    py: Python<'py>,
    form: &Form,
    values: Vec<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    match form {
        Form::Scalar => Ok(PyFloat::new(py, values[0]).into_any()),
        Form::Complex(shape) | Form::Pairs(shape) => shaped(PyArray1::from_vec(py, values), shape),
    }
}

/// Answers with `tail` extra axes per point (e.g. (2, 2) Hessians) as a float64 array of
/// shape points' shape + tail; `values` holds prod(tail) numbers per point.
pub fn block_out<'py>(
    py: Python<'py>,
    form: &Form,
    values: Vec<f64>,
    tail: &[usize],
) -> PyResult<Bound<'py, PyAny>> {
    let mut full = match form {
        Form::Scalar => Vec::new(),
        Form::Complex(shape) | Form::Pairs(shape) => shape.clone(),
    };
    full.extend_from_slice(tail);
    Ok(PyArray1::from_vec(py, values).reshape(full)?.into_any())
}

/// Integer answers (one per point) as an int64 array of the points' shape (or a Python int).
pub fn int_out<'py>(py: Python<'py>, form: &Form, values: Vec<i64>) -> PyResult<Bound<'py, PyAny>> {
    match form {
        Form::Scalar => Ok(values[0].into_pyobject(py)?.into_any()),
        Form::Complex(shape) | Form::Pairs(shape) => Ok(PyArray1::from_vec(py, values)
            .reshape(shape.clone())?
            .into_any()),
    }
}

/// What to do with a point that cannot be evaluated (outside the workspace, not finite).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OnError {
    /// Raise the error of the first such point in C order (the default).
    Raise,
    /// Give NaN answers at that point and go on.
    Nan,
}

impl OnError {
    pub fn parse(text: &str) -> PyResult<OnError> {
        match text {
            "raise" => Ok(OnError::Raise),
            "nan" => Ok(OnError::Nan),
            other => Err(PyValueError::new_err(format!(
                "errors must be \"raise\" or \"nan\", got {other:?}"
            ))),
        }
    }
}

/// The complex NaN of failed points with `errors="nan"`.
pub const NAN: C64 = C64::new(f64::NAN, f64::NAN);

/// Unicycle poses read from Python: (position, heading) pairs in C order, and the shape of the
/// answers (`None` for a single pose, answered with Python floats).
pub struct Poses {
    pub poses: Vec<(C64, f64)>,
    pub shape: Option<Vec<usize>>,
}

impl Poses {
    /// "pose" or "pose[i, j]" for the flat index `k`, for messages.
    pub fn describe(&self, what: &str, k: usize) -> String {
        match &self.shape {
            None => what.to_string(),
            Some(shape) => Points {
                zs: Vec::new(),
                form: Form::Complex(shape.clone()),
            }
            .describe(what, k),
        }
    }
}

/// Reads poses: a single pose as a tuple `(x, y, theta)` or `(position, theta)` with a
/// complex position, a sequence or array of shape (3,), or many as a real array of shape
/// (..., 3) (x, y, θ in the last axis). `what` names the argument.
pub fn read_poses(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Poses> {
    // Fast paths for one pose (a real-time loop's call).
    if let Ok(t) = obj.cast::<pyo3::types::PyTuple>() {
        if t.len() == 3
            && let Ok((x, y, theta)) = t.extract::<(f64, f64, f64)>()
        {
            return Ok(Poses {
                poses: vec![(C64::new(x, y), theta)],
                shape: None,
            });
        }
        if t.len() == 2 && t.get_item(0)?.is_instance_of::<PyComplex>() {
            let (z, theta) = t.extract::<(C64, f64)>().map_err(|_| {
                PyTypeError::new_err(format!(
                    "{what}: a (position, heading) pose needs a complex position and a real heading"
                ))
            })?;
            return Ok(Poses {
                poses: vec![(z, theta)],
                shape: None,
            });
        }
    }
    let py = obj.py();
    let array = if obj.is_instance_of::<PyUntypedArray>() {
        obj.clone()
    } else {
        asarray(obj).map_err(|e| {
            PyTypeError::new_err(format!(
                "{what} must be a pose (x, y, theta) or a real array of shape (..., 3); numpy could not convert it: {e}"
            ))
        })?
    };
    let untyped = array.cast::<PyUntypedArray>()?;
    if !matches!(untyped.dtype().kind(), b'f' | b'i' | b'u') {
        return Err(PyTypeError::new_err(format!(
            "{what} must be real numbers (x, y, theta), got an array of dtype {}",
            untyped.dtype()
        )));
    }
    let shape = match untyped.shape().split_last() {
        Some((3, rest)) => rest.to_vec(),
        _ => {
            return Err(PyValueError::new_err(format!(
                "{what}: poses must have shape (3,) or (..., 3) (x, y, theta in the last axis), got shape {:?}",
                untyped.shape()
            )));
        }
    };
    let a = contiguous(&array, np_dtype::<f64>(py).as_any())?;
    let a = a.cast::<PyArrayDyn<f64>>()?;
    // SAFETY: the GIL is held and the slice is copied at once (as in `read`).
    let flat = unsafe { a.as_slice() }.map_err(|e| PyValueError::new_err(e.to_string()))?;
    let poses = flat
        .chunks_exact(3)
        .map(|p| (C64::new(p[0], p[1]), p[2]))
        .collect();
    Ok(Poses {
        poses,
        shape: if shape.is_empty() { None } else { Some(shape) },
    })
}

/// Real answers per pose: a Python float for a single pose, else a float64 array of the poses'
/// shape.
pub fn pose_out<'py>(
    py: Python<'py>,
    shape: &Option<Vec<usize>>,
    values: Vec<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    match shape {
        None => Ok(PyFloat::new(py, values[0]).into_any()),
        Some(shape) => shaped(PyArray1::from_vec(py, values), shape),
    }
}

/// A real argument given once or per pose: a float (every pose) or an array of the poses'
/// shape; `what` names it. Non-finite values raise `ValueError`.
pub fn per_pose(obj: &Bound<'_, PyAny>, poses: &Poses, what: &str) -> PyResult<Vec<f64>> {
    let n = poses.poses.len();
    let values = if let Ok(x) = obj.extract::<f64>() {
        vec![x; n]
    } else {
        let py = obj.py();
        let a = contiguous(&asarray(obj)?, np_dtype::<f64>(py).as_any()).map_err(|e| {
            PyTypeError::new_err(format!("{what} must be a float or an array of floats: {e}"))
        })?;
        let a = a.cast::<PyArrayDyn<f64>>()?;
        let expected = poses.shape.clone().unwrap_or_default();
        if a.shape() != expected.as_slice() {
            return Err(PyValueError::new_err(format!(
                "{what} must be a float or have the poses' shape {expected:?}, got shape {:?}",
                a.shape()
            )));
        }
        // SAFETY: as in `read`.
        unsafe { a.as_slice() }
            .map_err(|e| PyValueError::new_err(e.to_string()))?
            .to_vec()
    };
    if let Some(k) = values.iter().position(|v| !v.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "{} = {} is not finite",
            poses.describe(what, k),
            values[k]
        )));
    }
    Ok(values)
}
