//! Holding a pose while the joints move along its self-motion
//! ([`Tracker::hold`], [`Tracker::hold_step`]; path mode's
//! [`super::self_motion`] edges): projected steps, each sub-step verified
//! as [`super::edges`] verifies one, its segment the held goal.

use super::edges::{largest_change, Edge, Segment, Tracker};
use super::result::BreakReason;
use crate::error::Result;
use crate::kinematics::Goal;

/// Most projected steps of one self-motion ([`Tracker::hold`]).
pub const MAX_HOLD_STEPS: usize = 200;

impl Tracker<'_> {
    /// Verifies a self-motion from `qa` to `qb`, two solutions of `goal`
    /// within limits, holding `goal` ([`super::self_motion`]): from `qa`,
    /// repeatedly a joint step of at most `max_step` straight towards `qb`
    /// projected back onto `goal` by the projecting local solve (the
    /// shortest way onto the solution set, so that the march follows the
    /// self-motion where the straight line leaves it), each projected point
    /// strictly nearer `qb` (else the march is stuck and fails), until `qb`
    /// is within one step; every sub-step between consecutive points (the
    /// last one to `qb`) verified as [`Self::verify`] verifies one, its
    /// segment the held goal. The edge (every projected and inserted point,
    /// in order, `t` its sub-step's fraction of the march) or why it fails.
    pub fn hold(
        &mut self,
        qa: &[f64],
        qb: &[f64],
        goal: &Goal,
    ) -> Result<std::result::Result<Edge, BreakReason>> {
        let seg = Segment { ga: goal, gb: goal };
        let dist = |a: &[f64]| -> f64 {
            a.iter()
                .zip(qb)
                .map(|(x, y)| (x - y).powi(2))
                .sum::<f64>()
                .sqrt()
        };
        let most = MAX_HOLD_STEPS;
        let (mut points, mut cost) = (Vec::new(), 0.0);
        let mut cur = qa.to_vec();
        let mut sub = Vec::new();
        for _ in 0..most {
            let gap = largest_change(&cur, qb);
            let last = gap <= self.path.max_step;
            let next = if last {
                qb.to_vec()
            } else {
                let f = self.path.max_step / gap;
                let seed: Vec<f64> = cur.iter().zip(qb).map(|(c, b)| c + f * (b - c)).collect();
                match self.solve_projection(goal, &seed)? {
                    Ok(q) if dist(&q) < dist(&cur) - 1e-9 => q,
                    Ok(_) => return Ok(Err(BreakReason::Deviation)),
                    Err(r) => return Ok(Err(r)),
                }
            };
            sub.clear();
            if let Err(r) = self.verify_span(&seg, &cur, 0.0, &next, 1.0, 0, &mut sub, &mut cost)? {
                return Ok(Err(r));
            }
            points.append(&mut sub);
            if last {
                let n = points.len() + 1;
                let inserted = points
                    .into_iter()
                    .enumerate()
                    .map(|(i, (_, q))| ((i + 1) as f64 / n as f64, q))
                    .collect();
                return Ok(Ok(Edge { inserted, cost }));
            }
            points.push((0.0, next.clone()));
            cur = next;
        }
        Ok(Err(BreakReason::Deviation))
    }

    /// One step along the self-motion of `goal` from `cur`: `seed`
    /// projected onto `goal` by the projecting local solve, and the
    /// sub-step from `cur` verified holding `goal` (as [`Self::hold`]).
    pub fn hold_step(
        &mut self,
        cur: &[f64],
        seed: &[f64],
        goal: &Goal,
    ) -> Result<std::result::Result<(Vec<f64>, Edge), BreakReason>> {
        let q = match self.solve_projection(goal, seed)? {
            Ok(q) => q,
            Err(r) => return Ok(Err(r)),
        };
        let seg = Segment { ga: goal, gb: goal };
        let (mut inserted, mut cost) = (Vec::new(), 0.0);
        Ok(
            match self.verify_span(&seg, cur, 0.0, &q, 1.0, 0, &mut inserted, &mut cost)? {
                Ok(()) => Ok((q, Edge { inserted, cost })),
                Err(r) => Err(r),
            },
        )
    }
}
