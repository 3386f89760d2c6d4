//! A candidate source whose answers are collision-free (path mode in a
//! scene, `super::collision`): the inner source's
//! [`CandidateSource::candidates_where`] with [`PathCollision::free`] as
//! its filter.

use super::candidates::CandidateSource;
use super::collision::PathCollision;
use crate::collision::CertificateWorkspace;
use crate::error::Result;
use crate::kinematics::Goal;

/// A candidate source whose answers are collision-free: the inner source's
/// [`CandidateSource::candidates_where`] with the check as its filter.
pub struct FreeSource<'a> {
    inner: Box<dyn CandidateSource + 'a>,
    guard: &'a PathCollision,
    ws: CertificateWorkspace,
}

impl<'a> FreeSource<'a> {
    /// `inner`'s candidates that `guard` finds free.
    pub fn new(inner: Box<dyn CandidateSource + 'a>, guard: &'a PathCollision) -> FreeSource<'a> {
        FreeSource {
            inner,
            ws: guard.workspace(),
            guard,
        }
    }
}

impl CandidateSource for FreeSource<'_> {
    fn candidates(&mut self, goal: &Goal, count: usize) -> Result<Vec<Vec<f64>>> {
        let (guard, ws) = (self.guard, &mut self.ws);
        self.inner
            .candidates_where(goal, count, &mut |q| guard.free(ws, q))
    }

    fn proves_break(&mut self, from: &[f64], goal: &Goal) -> Result<Option<bool>> {
        self.inner.proves_break(from, goal)
    }
}
