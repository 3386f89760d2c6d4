//! The fewest reconfigurations that any within-limits path through a
//! sequence of pose goals needs, established from an analytic family's
//! continuity check ([`ClosedForm::continuity`]) rather than from sampled
//! candidates (the question of the thesis's WAM trajectory, section 6.2).
//!
//! A continuous motion that covers waypoints `a..=b` also covers every
//! `a'..=b` inside it, so the fewest pieces that cover the path are found
//! greedily: from the start, follow every configuration as far as it goes;
//! the piece ends at the last waypoint `R(a)` that some configuration
//! reaches; the next piece starts anywhere at `R(a) + 1`. The number of
//! reconfigurations is the number of pieces less one, and each piece's end
//! is a break no path with fewer breaks avoids.
//!
//! "Every configuration" of a waypoint: its within-limits solutions at
//! `samples` samples per turn of each redundant parameter, on every branch
//! ([`ClosedForm::candidates`]); each is followed waypoint by waypoint by the
//! continuity check, which explores everything joined to it (on the WAM,
//! all swivel angles of its band, through the singularities) and either
//! returns a continuous path to the next pose or proves, at its resolution,
//! that the band holding it vanishes. Followed configurations closer than
//! [`MERGE`] are merged.
//!
//! Resolution, honestly: a proof by sampling, as the continuity check's own
//! (see [`crate::analytic::wam_continuity`]): a within-limits window
//! narrower than the sample spacing can be missed at a piece's start, and
//! where a band splits between two waypoints each followed configuration
//! goes one way, so a branch of the split that none of them takes is not
//! followed.

use crate::analytic::{ClosedForm, Continuity, Resolution, Solution};
use crate::error::Result;
use crate::kinematics::Goal;

/// Followed configurations closer than this (largest joint change) are one
/// [rad or m].
pub const MERGE: f64 = 0.02;

/// The fewest reconfigurations of a path and where they fall.
#[derive(Debug, Clone, PartialEq)]
pub struct Minimum {
    /// The fewest reconfigurations any within-limits path needs.
    pub breaks: usize,
    /// The pieces: `(first, last)` waypoints each continuous motion covers,
    /// the first from the start when one is given.
    pub pieces: Vec<(usize, usize)>,
}

impl Minimum {
    /// Whether a path with its breaks arriving at `waypoints` (sorted) is
    /// minimal: as many breaks as [`Minimum::breaks`] and the `i`-th of them
    /// no later than the end of piece `i` plus one (any path's `i`-th break
    /// arrives at or before it).
    pub fn proves(&self, waypoints: &[usize]) -> bool {
        waypoints.len() == self.breaks
            && waypoints
                .iter()
                .zip(&self.pieces)
                .all(|(w, piece)| *w <= piece.1 + 1)
    }
}

/// The fewest reconfigurations through `goals` (pose goals of the family's
/// model) from `start` when given (the first step continuous from it), at
/// `samples` per turn and the continuity `resolution`; `None` when the
/// family cannot decide a step (a goal it does not solve).
///
/// Errors: those of the family's checks (a start outside the limits, bad
/// resolution).
pub fn fewest_reconfigurations(
    family: &dyn ClosedForm,
    goals: &[Goal],
    start: Option<&[f64]>,
    samples: usize,
    resolution: Resolution,
) -> Result<Option<Minimum>> {
    if goals.iter().any(|g| !family.solves(g)) {
        return Ok(None);
    }
    let hint = family.model().middle();
    let mut pieces = Vec::new();
    let mut first = 0;
    let mut set: Vec<Vec<f64>> = match start {
        Some(q) => {
            let Some(next) = follow(family, &[q.to_vec()], &goals[0], resolution)? else {
                return Ok(None);
            };
            next
        }
        None => all_solutions(family, &goals[0], &hint, samples)?,
    };
    loop {
        let mut last = first;
        while !set.is_empty() && last + 1 < goals.len() {
            let Some(next) = follow(family, &set, &goals[last + 1], resolution)? else {
                return Ok(None);
            };
            if next.is_empty() {
                break;
            }
            set = next;
            last += 1;
        }
        if set.is_empty() {
            // No configuration at all at `first` (an unreachable waypoint):
            // it is skipped, no break counted.
            last = first;
        } else {
            pieces.push((first, last));
        }
        if last + 1 >= goals.len() {
            break;
        }
        first = last + 1;
        set = all_solutions(family, &goals[first], &hint, samples)?;
    }
    Ok(Some(Minimum {
        breaks: pieces.len().saturating_sub(1),
        pieces,
    }))
}

/// Every within-limits solution of `goal` at `samples` per turn.
fn all_solutions(
    family: &dyn ClosedForm,
    goal: &Goal,
    hint: &[f64],
    samples: usize,
) -> Result<Vec<Vec<f64>>> {
    let mut out: Vec<Solution> = Vec::new();
    family.candidates(goal, hint, samples, &mut out)?;
    let mut set = Vec::with_capacity(out.len());
    for s in out {
        super::candidates::push_distinct(&mut set, s.q, MERGE);
    }
    Ok(set)
}

/// Each of `set` followed to `goal` by the continuity check: the ends of the
/// continuous paths (merged within [`MERGE`]); `None` when the family
/// cannot decide.
fn follow(
    family: &dyn ClosedForm,
    set: &[Vec<f64>],
    goal: &Goal,
    resolution: Resolution,
) -> Result<Option<Vec<Vec<f64>>>> {
    let mut next = Vec::new();
    for q in set {
        match family.continuity(q, goal, resolution)? {
            None => return Ok(None),
            Some(Continuity::Vanishes { .. }) => {}
            Some(Continuity::Path(p)) => {
                if let Some(end) = p.last() {
                    super::candidates::push_distinct(&mut next, end.clone(), MERGE);
                }
            }
        }
    }
    Ok(Some(next))
}
