//! Many robots in one call: [`Controller::step_batch`], one robot per row,
//! on the kept thread pool of [`crate::solve::batch`] (the pool
//! `ik_batch` and path mode use, rebuilt in a child process after `fork`),
//! with the calling thread working too.
//!
//! The rows go in chunks of [`CHUNK_ROWS`] to whichever thread is free: the
//! calling thread and up to `threads - 1` of the pool's (none for a batch of
//! one chunk, so that a small batch wakes no thread). The cancellation hook
//! is asked before every row, on every thread; the calling thread's asks are
//! the ones a Python binding can answer (signals are checked there only).

use std::sync::Mutex;

use crate::error::{check_finite, check_length, Error, Result};
use crate::solve::batch::pool;
use crate::solve::options::Cancel;

use super::controller::Controller;
use super::task::Target;

/// Rows one thread takes at a time (a chunk is tens of microseconds of work).
pub const CHUNK_ROWS: usize = 16;

/// The inputs of [`Controller::step_batch_with`]: configurations `qs`
/// (`rows x dof`, row-major), the tick `dt` \[s\], optional per-row targets
/// and previous commands (as [`Controller::step_batch`]).
#[derive(Debug, Clone, Copy)]
pub struct StepBatch<'a> {
    /// Configurations, `rows x dof` row-major.
    pub qs: &'a [f64],
    /// The tick \[s\].
    pub dt: f64,
    /// One row of [`Controller::targeted`] targets per robot.
    pub targets: Option<&'a [Vec<Target>]>,
    /// The last commands, `rows x dof` \[rad/s or m/s\] (zero when `None`).
    pub previous: Option<&'a [f64]>,
}

impl StepBatch<'_> {
    /// The number of rows for `dof` columns and an output of `out`
    /// entries, every row checked as [`Controller::step_into`] checks one
    /// (so that the first bad row is the one reported).
    fn check(&self, ctl: &Controller, out: usize) -> Result<usize> {
        let n = ctl.model().dof();
        if self.qs.len() % n != 0 || out != self.qs.len() {
            return Err(Error::WrongLength {
                what: "qs".into(),
                expected: out,
                got: self.qs.len(),
            });
        }
        let rows = self.qs.len() / n;
        if let Some(t) = self.targets {
            if t.len() != rows {
                return Err(Error::WrongLength {
                    what: "targets".into(),
                    expected: rows,
                    got: t.len(),
                });
            }
        }
        if let Some(p) = self.previous {
            check_length("previous", p, self.qs.len())?;
        }
        for r in 0..rows {
            let row = r * n..(r + 1) * n;
            if let Some(p) = self.previous {
                check_finite("previous", &p[row.clone()]).map_err(|e| row_error(e, r))?;
            }
            let t = self.targets.map(|t| t[r].as_slice());
            ctl.check_tick(&self.qs[row], self.dt, t)
                .map_err(|e| row_error(e, r))?;
        }
        Ok(rows)
    }
}

impl Controller {
    /// Steps many robots at once, in parallel: `qs` is `rows x dof`
    /// row-major, `out` the same shape. `targets`, when given, has one row of
    /// [`Controller::targeted`] targets per robot; `previous` (`rows x dof`)
    /// the last commands for the acceleration limit (zero, at rest, when not
    /// given). Row `r` equals [`Controller::step_into`] with a workspace whose
    /// previous command is `previous`'s row `r`. Errors as
    /// [`Controller::step_into`], for the first bad row (`row r: ...`), and
    /// [`Error::NonFinite`] for `previous`. See the module documentation.
    pub fn step_batch(
        &self,
        qs: &[f64],
        dt: f64,
        targets: Option<&[Vec<Target>]>,
        previous: Option<&[f64]>,
        out: &mut [f64],
    ) -> Result<()> {
        let batch = StepBatch {
            qs,
            dt,
            targets,
            previous,
        };
        self.step_batch_with(&batch, out, &Cancel::default())
    }

    /// [`Controller::step_batch`] with a cancellation hook, asked before
    /// every row ([`Error::Cancelled`] once it asks to stop).
    pub fn step_batch_with(
        &self,
        batch: &StepBatch<'_>,
        out: &mut [f64],
        cancel: &Cancel,
    ) -> Result<()> {
        let n = self.model().dof();
        let rows = batch.check(self, out.len())?;
        if rows == 0 {
            return Ok(());
        }
        let chunks: Vec<(usize, &mut [f64])> = out.chunks_mut(CHUNK_ROWS * n).enumerate().collect();
        let count = chunks.len();
        let queue = Mutex::new(chunks.into_iter());
        if count == 1 {
            // No other thread to wake (nor the pool to look up).
            return self.drain(&queue, batch, cancel);
        }
        let pool = pool(None)?;
        let helpers = (pool.current_num_threads() - 1).min(count - 1);
        let failed: Mutex<Option<Error>> = Mutex::new(None);
        let work = || {
            if let Err(e) = self.drain(&queue, batch, cancel) {
                let mut slot = failed.lock().unwrap_or_else(|p| p.into_inner());
                slot.get_or_insert(e);
            }
        };
        pool.in_place_scope(|scope| {
            for _ in 0..helpers {
                scope.spawn(|_| work());
            }
            work();
        });
        match failed.into_inner().unwrap_or_else(|p| p.into_inner()) {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// Steps the chunks of `queue` until it is empty (or the hook cancels).
    fn drain<'o, I>(&self, queue: &Mutex<I>, batch: &StepBatch<'_>, cancel: &Cancel) -> Result<()>
    where
        I: Iterator<Item = (usize, &'o mut [f64])>,
    {
        let n = self.model().dof();
        let mut ws = self.new_workspace();
        loop {
            let next = queue.lock().unwrap_or_else(|p| p.into_inner()).next();
            let Some((k, chunk)) = next else {
                return Ok(());
            };
            for (j, o) in chunk.chunks_mut(n).enumerate() {
                cancel.check()?;
                let r = k * CHUNK_ROWS + j;
                let row = r * n..(r + 1) * n;
                match batch.previous {
                    Some(p) => ws.set_previous(&p[row.clone()])?,
                    None => ws.reset(),
                }
                let t = batch.targets.map(|t| t[r].as_slice());
                self.step_into(&mut ws, &batch.qs[row], batch.dt, t, o)
                    .map_err(|e| row_error(e, r))?;
            }
        }
    }
}

/// Prefixes a batch error's field with its row.
fn row_error(e: Error, row: usize) -> Error {
    match e {
        Error::NonFinite { what, value } => Error::NonFinite {
            what: format!("row {row}: {what}"),
            value,
        },
        Error::WrongLength {
            what,
            expected,
            got,
        } => Error::WrongLength {
            what: format!("row {row}: {what}"),
            expected,
            got,
        },
        other => other,
    }
}
