//! Tracking a configuration along the segment between two goals
//! ([`Tracker::track`]): a local solve of the far goal, verified as
//! [`super::edges`] verifies a sub-step, the segment halved where that fails.

use super::edges::{largest_change, Edge, Inserted, Segment, Tracker};
use super::result::BreakReason;
use crate::error::Result;
use crate::kinematics::Goal;

/// Most halvings of the segment when tracking (each half then verified
/// with the remaining depth).
pub const TRACK_DEPTH: usize = 3;

impl Tracker<'_> {
    /// Tracks `qa` (at goal `ga`) to goal `gb`: a local solve of `gb` from
    /// `qa`, verified; where that fails, the segment is halved and each half
    /// tracked in turn (up to `max_depth` halvings). The configuration
    /// reached and the edge, or why tracking failed.
    pub fn track(
        &mut self,
        qa: &[f64],
        ga: &Goal,
        gb: &Goal,
    ) -> Result<std::result::Result<(Vec<f64>, Edge), BreakReason>> {
        let seg = Segment { ga, gb };
        let mut inserted = Vec::new();
        let mut cost = 0.0;
        match self.track_span(&seg, qa, 0.0, 1.0, 0, &mut inserted, &mut cost)? {
            Ok(q) => Ok(Ok((q, Edge { inserted, cost }))),
            Err(reason) => Ok(Err(reason)),
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn track_span(
        &mut self,
        seg: &Segment<'_>,
        qa: &[f64],
        ta: f64,
        tb: f64,
        depth: usize,
        inserted: &mut Inserted,
        cost: &mut f64,
    ) -> Result<std::result::Result<Vec<f64>, BreakReason>> {
        let goal = seg.at(tb);
        let attempt = self.solve_local(&goal, qa)?;
        let mut why = BreakReason::TrackingLost;
        let near = |qb: &Vec<f64>| largest_change(qa, qb) <= 2.0 * self.path.max_step;
        if attempt.as_ref().is_ok_and(|qb| !near(qb)) {
            why = BreakReason::Deviation;
        } else if let Ok(qb) = &attempt {
            let mark = (inserted.len(), *cost);
            match self.verify_span(seg, qa, ta, qb, tb, depth, inserted, cost)? {
                Ok(()) => return Ok(attempt),
                Err(reason) => {
                    inserted.truncate(mark.0);
                    *cost = mark.1;
                    why = reason;
                }
            }
        } else if let Err(reason) = attempt {
            why = reason;
        }
        if depth >= self.path.max_depth.min(TRACK_DEPTH) {
            return Ok(Err(why));
        }
        let tm = 0.5 * (ta + tb);
        let qm = match self.track_span(seg, qa, ta, tm, depth + 1, inserted, cost)? {
            Ok(q) => q,
            Err(reason) => return Ok(Err(reason)),
        };
        inserted.push((tm, qm.clone()));
        self.track_span(seg, &qm, tm, tb, depth + 1, inserted, cost)
    }
}
