//! Ctrl-C in long Rust calls: the core's cancellation hook
//! ([`smoothik::solve::options::Cancel`]) wired to `Python::check_signals`.
//!
//! Two ways, both with the GIL released while the work runs:
//! - [`inline`]: the work runs on the calling thread; the hook, asked every
//!   few iterations, looks at the clock and every [`CHECK_PERIOD`] takes the
//!   GIL back for a moment to run the signal handlers (only on the calling
//!   thread; a solver thread only reads the flag). No thread is started, so a
//!   short solve costs nothing more.
//! - [`watched`]: the work (a batch on the thread pool) runs on a helper
//!   thread while the calling thread waits in slices of [`CHECK_PERIOD`] and
//!   runs the signal handlers between them.
//!
//! Either way a pending `KeyboardInterrupt` (or whatever a signal handler
//! raised) sets the flag, every solver stops at its next question, and the
//! call raises that exception.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::sync::{Arc, Mutex};
use std::thread::{self, ThreadId};
use std::time::{Duration, Instant};

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use smoothik::solve::options::Cancel;
use smoothik::Error;

use crate::errors::to_py;

/// How often signals are checked while Rust works (well inside the 0.1 s a
/// user waits for Ctrl-C).
pub const CHECK_PERIOD: Duration = Duration::from_millis(20);

/// The shared state of one call: the flag the solvers read and the exception
/// a signal handler raised.
struct Watch {
    cancelled: AtomicBool,
    caller: ThreadId,
    start: Instant,
    next_check_ns: AtomicU64,
    error: Mutex<Option<PyErr>>,
}

impl Watch {
    fn new() -> Arc<Watch> {
        Arc::new(Watch {
            cancelled: AtomicBool::new(false),
            caller: thread::current().id(),
            start: Instant::now(),
            next_check_ns: AtomicU64::new(CHECK_PERIOD.as_nanos() as u64),
            error: Mutex::new(None),
        })
    }

    fn stop(&self, err: PyErr) {
        let mut slot = self.error.lock().unwrap_or_else(|p| p.into_inner());
        slot.get_or_insert(err);
        self.cancelled.store(true, Ordering::Relaxed);
    }

    /// The hook of [`inline`]: the flag, and on the calling thread every
    /// [`CHECK_PERIOD`] the signal handlers (taking the GIL for a moment).
    fn poll(&self) -> bool {
        if self.cancelled.load(Ordering::Relaxed) {
            return true;
        }
        if thread::current().id() != self.caller {
            return false;
        }
        let now = self.start.elapsed().as_nanos() as u64;
        if now < self.next_check_ns.load(Ordering::Relaxed) {
            return false;
        }
        self.next_check_ns
            .store(now + CHECK_PERIOD.as_nanos() as u64, Ordering::Relaxed);
        if let Err(err) = Python::attach(|py| py.check_signals()) {
            self.stop(err);
        }
        self.cancelled.load(Ordering::Relaxed)
    }

    /// The result of the work: the signal's exception if one was raised.
    fn finish<T>(&self, result: Result<T, Error>) -> PyResult<T> {
        let pending = self.error.lock().unwrap_or_else(|p| p.into_inner()).take();
        match (pending, result) {
            (Some(err), _) => Err(err),
            (None, r) => r.map_err(to_py),
        }
    }
}

/// Runs `work` on the calling thread with the GIL released; `work` gets the
/// hook to put in its options. See the module documentation.
pub fn inline<T, F>(py: Python<'_>, work: F) -> PyResult<T>
where
    T: Send,
    F: FnOnce(Cancel) -> Result<T, Error> + Send,
{
    let watch = Watch::new();
    let hook = Arc::clone(&watch);
    let cancel = Cancel::new(move || hook.poll());
    let result = py.detach(move || work(cancel));
    watch.finish(result)
}

/// Runs `work` on a helper thread while the calling thread waits, GIL
/// released, and checks signals every [`CHECK_PERIOD`]. See the module
/// documentation.
pub fn watched<T, F>(py: Python<'_>, work: F) -> PyResult<T>
where
    T: Send,
    F: FnOnce(Cancel) -> Result<T, Error> + Send,
{
    let watch = Watch::new();
    let flag = Arc::clone(&watch);
    let cancel = Cancel::new(move || flag.cancelled.load(Ordering::Relaxed));
    thread::scope(|scope| {
        let (tx, rx) = mpsc::channel();
        let handle = scope.spawn(move || {
            // The receiver may be gone only if the caller panicked.
            let _ = tx.send(work(cancel));
        });
        let mut rx = Some(rx);
        let outcome = loop {
            let waiting = rx.take().expect("kept between slices");
            let (got, back) = py.detach(move || (waiting.recv_timeout(CHECK_PERIOD), waiting));
            rx = Some(back);
            match got {
                Ok(result) => break Some(result),
                Err(RecvTimeoutError::Disconnected) => break None,
                Err(RecvTimeoutError::Timeout) => {
                    if let Err(err) = py.check_signals() {
                        watch.stop(err);
                    }
                }
            }
        };
        let joined = py.detach(move || handle.join());
        match (outcome, joined) {
            (Some(result), Ok(())) => watch.finish(result),
            _ => Err(PyRuntimeError::new_err(
                "internal error: a smoothik worker thread failed (please report it)",
            )),
        }
    })
}
