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
//! "Every configuration" of a waypoint: one within-limits solution per
//! connected piece of its sampled solution set
//! ([`ClosedForm::solution_pieces`]; on the WAM the self-motion at
//! `samples` swivel angles per turn, every branch, pieces joined along the
//! swivel). Each is followed waypoint by waypoint by the family's
//! continuity check, which explores everything joined to it (on the WAM,
//! all swivel angles of its band, through the singularities) and gives one
//! configuration per piece of the next pose's solution set that it reaches
//! ([`ClosedForm::reached_pieces`]): a band that splits between two
//! waypoints is followed on every side. Where every followed configuration
//! vanishes, the step is checked again at twice and four times the
//! resolution ([`REFINEMENTS`]); a break counts only when it is confirmed
//! at the finest ([`Minimum::confirmed`]).
//!
//! What is proven, precisely. The count is a lower bound on the breaks of
//! any within-limits path **on the sampled graph** of the continuity check
//! at the confirming resolution, and an upper bound is a path: the one
//! given in [`Minimum::path`] (and the path [`super::solve_path`] makes,
//! each step of which its own verifier confirms). A false "joined" on the
//! graph can only lower the count, so the lower bound is sound against
//! everything but a false "vanishes", which needs a continuous
//! within-limits motion the graph misses: a within-limits window of the
//! swivel angle narrower than the spacing `2 pi / samples` at a sub-pose,
//! or joint motion faster than the graph's step (0.1 rad) between two
//! sub-poses or two swivel samples that neither the halvings (16) nor the
//! damped-Newton continuation through a singularity resolves. Refining to
//! four times the resolution narrows both; it does not bound them (no
//! Lipschitz constant of the swivel-to-joint map holds through the
//! singularities), so the lower bound remains a statement at the finest
//! resolution, not a certificate over the continuum.

use super::edges::largest_change;
use crate::analytic::{ClosedForm, Resolution, Stop};
use crate::error::Result;
use crate::kinematics::Goal;

/// Followed configurations closer than this (largest joint change) are one
/// [rad or m].
pub const MERGE: f64 = 0.02;

/// Where every followed configuration vanishes, the step is checked again
/// at this many doublings of the resolution (sub-poses and samples).
pub const REFINEMENTS: usize = 2;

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
    /// Per break, in order (the start's first when
    /// [`Minimum::breaks_at_start`]): the waypoint it arrives at and the
    /// finest resolution at which the vanishing was confirmed.
    pub confirmed: Vec<(usize, Resolution)>,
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
/// family cannot decide a step (a goal it does not solve). Every
/// continuity check asks `stop` during its search
/// ([`ClosedForm::reached_pieces_until`]).
///
/// Errors: those of the family's checks (a start outside the limits, bad
/// resolution); [`crate::Error::Cancelled`] once `stop` answers true.
pub fn fewest_reconfigurations(
    family: &dyn ClosedForm,
    goals: &[Goal],
    start: Option<&[f64]>,
    samples: usize,
    resolution: Resolution,
    stop: Stop<'_>,
) -> Result<Option<Minimum>> {
    if goals.iter().any(|g| !family.solves(g)) {
        return Ok(None);
    }
    let hint = family.model().middle();
    let mut pieces = Vec::new();
    let mut confirmed = Vec::new();
    let mut path = vec![Vec::new(); goals.len()];
    let mut first = 0;
    let mut set: Followed = match start {
        Some(q) => match follow_refined(family, &[q.to_vec()], &goals[0], resolution, stop)? {
            Some((next, finest)) => {
                if next.is_empty() {
                    confirmed.push((0, finest));
                }
                next
            }
            None => return Ok(None),
        },
        None => fresh(family.solution_pieces(&goals[0], &hint, samples)?),
    };
    let breaks_at_start = start.is_some() && set.is_empty();
    if breaks_at_start {
        set = fresh(family.solution_pieces(&goals[0], &hint, samples)?);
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
            let at = first + layers.len();
            let Some((next, finest)) = follow_refined(family, &from, &goals[at], resolution, stop)?
            else {
                return Ok(None);
            };
            if next.is_empty() {
                confirmed.push((at, finest));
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
        set = fresh(family.solution_pieces(&goals[first], &hint, samples)?);
    }
    let breaks = pieces.len().saturating_sub(1) + usize::from(breaks_at_start);
    // A vanishing followed only by unreachable waypoints is no break.
    confirmed.truncate(breaks);
    Ok(Some(Minimum {
        breaks,
        pieces,
        breaks_at_start,
        path,
        confirmed,
    }))
}

/// Followed configurations with the index of the one each came from.
type Followed = Vec<(Vec<f64>, usize)>;

fn fresh(set: Vec<Vec<f64>>) -> Followed {
    set.into_iter().map(|q| (q, 0)).collect()
}

/// [`follow`] at `resolution`, and where every configuration vanishes
/// again at up to [`REFINEMENTS`] doublings of it: the followed set and the
/// resolution of the last check made.
fn follow_refined(
    family: &dyn ClosedForm,
    set: &[Vec<f64>],
    goal: &Goal,
    resolution: Resolution,
    stop: Stop<'_>,
) -> Result<Option<(Followed, Resolution)>> {
    let mut r = resolution;
    for level in 0..=REFINEMENTS {
        let Some(next) = follow(family, set, goal, r, stop)? else {
            return Ok(None);
        };
        if !next.is_empty() || level == REFINEMENTS {
            return Ok(Some((next, r)));
        }
        r = Resolution {
            sub_poses: (2 * r.sub_poses).min(10_000),
            samples: (2 * r.samples).min(100_000),
        };
    }
    unreachable!("the last level returns")
}

/// Each of `set` followed to `goal` by the continuity check: one
/// configuration per piece of `goal`'s solutions it reaches (merged within
/// [`MERGE`]) with the index of its start in `set`; `None` when the family
/// cannot decide.
fn follow(
    family: &dyn ClosedForm,
    set: &[Vec<f64>],
    goal: &Goal,
    resolution: Resolution,
    stop: Stop<'_>,
) -> Result<Option<Followed>> {
    let mut next: Followed = Vec::new();
    for (i, q) in set.iter().enumerate() {
        let Some(ends) = family.reached_pieces_until(q, goal, resolution, stop)? else {
            return Ok(None);
        };
        for end in ends {
            if !next.iter().any(|(x, _)| largest_change(x, &end) <= MERGE) {
                next.push((end, i));
            }
        }
    }
    Ok(Some(next))
}
