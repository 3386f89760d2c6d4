//! The analytic solvers of the bindings, kept per thread for the model last
//! used, so that `smoothik.analytic.solve` does not recognise the family and
//! copy the model on every call.

use std::cell::RefCell;
use std::sync::Arc;

use pyo3::prelude::*;
use smoothik::analytic::{SevenR, SixR};
use smoothik::Model;

use crate::errors::IntoPyResult;

/// The solver of a family, kept per thread for the model last used
/// ([`Model::identity`]: a clone matches, nothing else does), so that a
/// call does not recognise the axes and clone the model again.
pub struct Cached<T> {
    model: u64,
    solver: Arc<T>,
}

thread_local! {
    /// The 6R families' solver.
    pub static SIX_R: RefCell<Option<Cached<SixR>>> = const { RefCell::new(None) };
    /// The 7R families' solver.
    pub static SEVEN_R: RefCell<Option<Cached<SevenR>>> = const { RefCell::new(None) };
}

/// The cached solver of `model` in `slot`, or a new one from `make` (an
/// error is not cached).
pub fn cached<T>(
    slot: &'static std::thread::LocalKey<RefCell<Option<Cached<T>>>>,
    model: &Model,
    make: impl FnOnce(&Model) -> smoothik::Result<T>,
) -> PyResult<Arc<T>> {
    slot.with(|cell| {
        if let Some(c) = cell
            .borrow()
            .as_ref()
            .filter(|c| c.model == model.identity())
        {
            return Ok(Arc::clone(&c.solver));
        }
        let solver = Arc::new(make(model).py()?);
        *cell.borrow_mut() = Some(Cached {
            model: model.identity(),
            solver: Arc::clone(&solver),
        });
        Ok(solver)
    })
}
