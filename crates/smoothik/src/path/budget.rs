//! The time budget of one path-mode call ([`super::PathOptions::time_budget`])
//! and the caller's cancellation ([`Options::cancel`]) as one hook, asked by
//! every solve of the call (at its start, every restart and every
//! [`crate::solve::options::CANCEL_INTERVAL`] iterations) and by the
//! family's continuity checks (every few dozen nodes of the WAM's graph):
//! once the budget has run out, every piece of work still running ends with
//! [`Error::Cancelled`], which path mode takes as "stop here and keep what
//! was found" ([`Budget::settle`]), while the caller's own cancellation
//! stays an error.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

use crate::error::{Error, Result};
use crate::solve::options::Cancel;
use crate::solve::Options;

/// One call's budget (see the module); cheap to ask from any thread.
#[derive(Clone)]
pub struct Budget(Arc<State>);

struct State {
    began: Instant,
    /// Seconds; infinite for none.
    limit: f64,
    caller: Cancel,
    ran_out: AtomicBool,
    cancelled: AtomicBool,
}

impl Budget {
    /// A budget of `limit` seconds from now (infinite: none) over the
    /// caller's cancellation hook `caller`.
    pub fn new(limit: f64, caller: Cancel) -> Budget {
        Budget(Arc::new(State {
            began: Instant::now(),
            limit,
            caller,
            ran_out: AtomicBool::new(false),
            cancelled: AtomicBool::new(false),
        }))
    }

    /// Whether work should stop: the caller cancelled, or the budget ran
    /// out. The caller's hook is asked every time (so that it sees every
    /// question, and can count them).
    pub fn spent(&self) -> bool {
        let s = &self.0;
        if s.caller.requested() {
            s.cancelled.store(true, Ordering::Relaxed);
            return true;
        }
        if s.cancelled.load(Ordering::Relaxed) || s.ran_out.load(Ordering::Relaxed) {
            return true;
        }
        if s.limit.is_finite() && s.began.elapsed().as_secs_f64() > s.limit {
            s.ran_out.store(true, Ordering::Relaxed);
            return true;
        }
        false
    }

    /// Whether the time budget ran out (rather than the caller cancelling).
    pub fn ran_out(&self) -> bool {
        self.0.ran_out.load(Ordering::Relaxed) && !self.0.cancelled.load(Ordering::Relaxed)
    }

    /// `options` with its cancellation hook replaced by [`Budget::spent`].
    pub fn options(&self, options: &Options) -> Options {
        let me = self.clone();
        Options {
            cancel: Cancel::new(move || me.spent()),
            ..options.clone()
        }
    }

    /// `Ok(Some(value))` for a result; `Ok(None)` for work stopped because
    /// the budget ran out; the caller's cancellation and any other error as
    /// an error.
    pub fn settle<T>(&self, result: Result<T>) -> Result<Option<T>> {
        match result {
            Ok(v) => Ok(Some(v)),
            Err(Error::Cancelled) if self.ran_out() => Ok(None),
            Err(e) => Err(e),
        }
    }
}
