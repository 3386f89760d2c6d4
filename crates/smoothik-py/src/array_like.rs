//! [`ArrayLike`]: an array argument of real numbers, read once into row-major
//! `f64` data and its shape.
//!
//! The fast paths matter for calls that take microseconds (`Robot.fk`,
//! `Robot.ik` on a closed-form family): a float64 numpy array is copied out
//! without numpy's borrow tracking (the data is read once, with the GIL
//! held, and never referenced after), and a list or tuple of floats and
//! ints is read item by item without building a numpy array. Everything
//! else goes through `numpy.asarray`, as numpy would convert it.

use std::marker::PhantomData;

use numpy::ndarray::{ArrayViewD, IxDyn};
use numpy::{
    PyArrayDescrMethods, PyArrayDyn, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyBool, PyComplex, PyFloat, PyInt, PyList, PyString, PyTuple};
use smallvec::SmallVec;

/// numpy dtype kinds that are not real numbers: bool, complex, bytes,
/// str, void, datetime, timedelta.
const NOT_REAL: &[u8] = b"bcSUVMm";

/// Nesting depth of lists read without numpy (a batch of poses is 3).
const MAX_LIST_DEPTH: usize = 4;

/// A shape, inline up to the deepest nest read without numpy (no
/// allocation for the shape of any argument of the microsecond calls).
type Shape = SmallVec<[usize; MAX_LIST_DEPTH]>;

/// Any array-like of real numbers: float64 arrays as they are; lists,
/// tuples, integer and other float arrays converted to float64. Bools,
/// complex values, strings, bytes and dates are rejected with a `TypeError`
/// naming what was given (numpy would read `True` as 1.0, drop an imaginary
/// part or parse a string silently).
pub struct ArrayLike<'py> {
    shape: Shape,
    data: Vec<f64>,
    _py: PhantomData<Python<'py>>,
}

impl<'py> ArrayLike<'py> {
    fn new(shape: Shape, data: Vec<f64>) -> ArrayLike<'py> {
        ArrayLike {
            shape,
            data,
            _py: PhantomData,
        }
    }

    /// The shape, numpy's.
    pub fn shape(&self) -> &[usize] {
        &self.shape
    }

    /// Number of entries (the product of the shape).
    pub fn len(&self) -> usize {
        self.data.len()
    }

    /// Number of dimensions.
    pub fn ndim(&self) -> usize {
        self.shape.len()
    }

    /// The entries in row-major (C) order.
    pub fn data(&self) -> &[f64] {
        &self.data
    }

    /// A view with the array's shape.
    pub fn as_array(&self) -> ArrayViewD<'_, f64> {
        ArrayViewD::from_shape(IxDyn(&self.shape), &self.data)
            .expect("the data holds product(shape) entries")
    }
}

impl<'a, 'py> FromPyObject<'a, 'py> for ArrayLike<'py> {
    type Error = PyErr;

    fn extract(ob: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        if let Ok(array) = ob.cast::<PyArrayDyn<f64>>() {
            return Ok(from_f64_array(&array));
        }
        if let Ok(untyped) = ob.cast::<PyUntypedArray>() {
            check_dtype(&untyped)?;
            return float64_of(&ob);
        }
        if ob.is_instance_of::<PyList>() || ob.is_instance_of::<PyTuple>() {
            let mut read = Nested::default();
            if read.items(&ob, 0)? {
                return Ok(ArrayLike::new(read.shape, read.data));
            }
        }
        if ob.is_instance_of::<PyBool>() {
            return Err(not_real("a bool"));
        }
        if ob.is_instance_of::<PyComplex>() || ob.is_instance_of::<PyString>() {
            return Err(not_real(&ob.get_type().name()?.to_string()));
        }
        let array = asarray(ob.py())?.call1((ob,))?;
        if let Ok(untyped) = array.cast::<PyUntypedArray>() {
            check_dtype(untyped)?;
        }
        float64_of(&array.as_borrowed())
    }
}

/// A float64 array's shape and entries in row-major order (a copy: nothing
/// keeps a reference into the array after this call).
fn from_f64_array(array: &Bound<'_, PyArrayDyn<f64>>) -> ArrayLike<'static> {
    let shape = Shape::from_slice(array.shape());
    if array.is_c_contiguous() {
        if let Ok(data) = array.to_vec() {
            return ArrayLike::new(shape, data);
        }
    }
    // Strided, Fortran-ordered or unaligned: in logical (row-major) order.
    let data = array.to_owned_array().iter().copied().collect();
    ArrayLike::new(shape, data)
}

/// `numpy.asarray(ob, float64)` read as a float64 array.
fn float64_of<'py>(ob: &Borrowed<'_, 'py, PyAny>) -> PyResult<ArrayLike<'py>> {
    let py = ob.py();
    let array = asarray(py)?.call1((ob, float64(py)?))?;
    Ok(from_f64_array(array.cast::<PyArrayDyn<f64>>()?))
}

/// Refuses an array whose dtype is not a real number (bool included).
fn check_dtype(array: &Bound<'_, PyUntypedArray>) -> PyResult<()> {
    let dtype = array.dtype();
    if NOT_REAL.contains(&dtype.kind()) {
        return Err(not_real(&format!("an array of dtype {}", dtype.str()?)));
    }
    Ok(())
}

fn not_real(got: &str) -> PyErr {
    PyTypeError::new_err(format!(
        "expected real numbers (float or int), got {got}; bools, complex values and strings are not accepted"
    ))
}

/// `numpy.asarray`, looked up once.
fn asarray(py: Python<'_>) -> PyResult<&Bound<'_, PyAny>> {
    static ASARRAY: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
    ASARRAY.import(py, "numpy", "asarray")
}

/// `numpy.float64`, looked up once.
fn float64(py: Python<'_>) -> PyResult<&Bound<'_, PyAny>> {
    static FLOAT64: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
    FLOAT64.import(py, "numpy", "float64")
}

/// Nested lists and tuples of floats and ints read without numpy: the
/// shape from the first item at each depth, every sibling checked against
/// it.
#[derive(Default)]
struct Nested {
    shape: Shape,
    /// Depth of the numbers, once the first is seen.
    leaf: Option<usize>,
    data: Vec<f64>,
}

impl Nested {
    /// Reads the list or tuple `ob` at `depth`. `Ok(false)`: not a
    /// rectangular nest of real numbers that this reader takes (ragged,
    /// too deep, numpy scalars other than float64, objects): numpy reads
    /// it instead, with its own errors. A bool is refused here.
    fn items(&mut self, ob: &Bound<'_, PyAny>, depth: usize) -> PyResult<bool> {
        if depth >= MAX_LIST_DEPTH {
            return Ok(false);
        }
        if let Ok(list) = ob.cast::<PyList>() {
            return self.sequence(list.len(), list.iter(), depth);
        }
        if let Ok(tuple) = ob.cast::<PyTuple>() {
            return self.sequence(tuple.len(), tuple.iter(), depth);
        }
        Ok(false)
    }

    /// The `n` items of one list or tuple at `depth`.
    fn sequence<'py>(
        &mut self,
        n: usize,
        items: impl Iterator<Item = Bound<'py, PyAny>>,
        depth: usize,
    ) -> PyResult<bool> {
        match self.shape.get(depth) {
            Some(&m) if m != n => return Ok(false),
            Some(_) => {}
            None if self.leaf.is_some_and(|l| l <= depth) => return Ok(false),
            None => self.shape.push(n),
        }
        if n == 0 {
            return Ok(self.leaf_at(depth + 1));
        }
        for item in items {
            if item.is_instance_of::<PyList>() || item.is_instance_of::<PyTuple>() {
                if !self.items(&item, depth + 1)? {
                    return Ok(false);
                }
                continue;
            }
            let Some(value) = number(&item)? else {
                return Ok(false);
            };
            if !self.leaf_at(depth + 1) {
                return Ok(false);
            }
            self.data.push(value);
        }
        Ok(true)
    }

    /// Whether numbers (or an empty list's end) at `depth` agree with those seen.
    fn leaf_at(&mut self, depth: usize) -> bool {
        match self.leaf {
            Some(l) => l == depth && self.shape.len() == depth,
            None => {
                self.leaf = Some(depth);
                self.shape.len() == depth
            }
        }
    }
}

/// A Python float (numpy float64 included) or int as `f64`; `None` for
/// anything else; a bool is refused.
fn number(item: &Bound<'_, PyAny>) -> PyResult<Option<f64>> {
    if let Ok(f) = item.cast::<PyFloat>() {
        return Ok(Some(f.value()));
    }
    if item.is_instance_of::<PyBool>() {
        return Err(not_real("a bool in a list"));
    }
    if item.is_instance_of::<PyInt>() {
        return item.extract::<f64>().map(Some);
    }
    Ok(None)
}
