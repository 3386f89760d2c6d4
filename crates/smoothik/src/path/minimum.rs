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

use super::edges::largest_change;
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
    /// Whether the first step, from the start, already breaks (counted in
    /// `breaks`).
    pub breaks_at_start: bool,
    /// A path with these breaks: per waypoint, the configuration one
    /// followed configuration reached there (an empty vector where no
    /// configuration exists).
    pub path: Vec<Vec<f64>>,
}

impl Minimum {
    /// Whether a path with breaks arriving at `waypoints` is minimal: no
    /// more breaks than [`Minimum::breaks`].
    pub fn proves(&self, waypoints: &[usize]) -> bool {
        waypoints.len() <= self.breaks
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
    let mut path = vec![Vec::new(); goals.len()];
    let mut first = 0;
    let mut set: Followed = match start {
        Some(q) => match follow(family, &[q.to_vec()], &goals[0], resolution)? {
            Some(next) => next,
            None => return Ok(None),
        },
        None => fresh(all_solutions(family, &goals[0], &hint, samples)?),
    };
    let breaks_at_start = start.is_some() && set.is_empty();
    if breaks_at_start {
        set = fresh(all_solutions(family, &goals[0], &hint, samples)?);
    }
    loop {
        // `layers[i]`: the followed configurations at waypoint `first + i`
        // with the index of the one each came from.
        let mut layers = vec![set];
        while !layers.last().is_some_and(Vec::is_empty) && first + layers.len() < goals.len() {
            let from: Vec<Vec<f64>> = layers[layers.len() - 1]
                .iter()
                .map(|x| x.0.clone())
                .collect();
            let goal = &goals[first + layers.len()];
            let Some(next) = follow(family, &from, goal, resolution)? else {
                return Ok(None);
            };
            if next.is_empty() {
                break;
            }
            layers.push(next);
        }
        let last = first + layers.len() - 1;
        if layers[0].is_empty() {
            // No configuration at `first` (an unreachable waypoint): skipped,
            // no break counted.
        } else {
            pieces.push((first, last));
            let mut at = 0;
            for (i, layer) in layers.iter().enumerate().rev() {
                path[first + i] = layer[at].0.clone();
                at = layer[at].1;
            }
        }
        if last + 1 >= goals.len() {
            break;
        }
        first = last + 1;
        set = fresh(all_solutions(family, &goals[first], &hint, samples)?);
    }
    Ok(Some(Minimum {
        breaks: pieces.len().saturating_sub(1) + usize::from(breaks_at_start),
        pieces,
        breaks_at_start,
        path,
    }))
}

/// Followed configurations with the index of the one each came from.
type Followed = Vec<(Vec<f64>, usize)>;

fn fresh(set: Vec<Vec<f64>>) -> Followed {
    set.into_iter().map(|q| (q, 0)).collect()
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
/// continuous paths (merged within [`MERGE`]) with the index of their start
/// in `set`; `None` when the family cannot decide.
fn follow(
    family: &dyn ClosedForm,
    set: &[Vec<f64>],
    goal: &Goal,
    resolution: Resolution,
) -> Result<Option<Followed>> {
    let mut next: Followed = Vec::new();
    for (i, q) in set.iter().enumerate() {
        match family.continuity(q, goal, resolution)? {
            None => return Ok(None),
            Some(Continuity::Vanishes { .. }) => {}
            Some(Continuity::Path(p)) => {
                if let Some(end) = p.last() {
                    if !next.iter().any(|(x, _)| largest_change(x, end) <= MERGE) {
                        next.push((end.clone(), i));
                    }
                }
            }
        }
    }
    Ok(Some(next))
}
