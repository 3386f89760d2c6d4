//! A start far from the goal is pulled halfway toward the middle of the
//! ranges before the first local solve ([`pull_far_start`]).

use crate::kinematics::fk::tool_pose;
use crate::kinematics::task::goal_distance;
use crate::kinematics::Goal;
use crate::model::Model;

/// A start whose tool is farther than this from the goal (m) is pulled
/// halfway toward the middle of the ranges before the first local solve
/// (see the module documentation).
pub const FAR_POSITION: f64 = 0.1;
/// See [`FAR_POSITION`] (rad).
pub const FAR_ORIENTATION: f64 = 0.5;
/// The fraction of its offset from the middle of the ranges that a far start keeps.
pub const PULL: f64 = 0.5;

/// Moves `q` (the start) to `middle + PULL (q - middle)` on every variable
/// with a working range ([`Variable::has_working_range`](crate::model::Variable::has_working_range):
/// not a placeholder range such as ±999999, whose middle says nothing)
/// when its tool is far from the goal ([`FAR_POSITION`],
/// [`FAR_ORIENTATION`]); true when it did.
///
/// A far start says little about the solution but may lie next to the joint
/// limits, where a damped least-squares step with clamping stalls: from
/// uniform random starts about half of the first local solves fail on the
/// Panda, and pulling the start halfway to the middle cuts the median
/// solve time there by about a third (`examples/auto_benchmark.rs`). A near start
/// (tracking, a previous solution) is used as given. In mode `distance` the
/// unmodified start is the next seed.
pub(super) fn pull_far_start(model: &Model, goal: &Goal, q: &mut [f64]) -> bool {
    let (dp, dr) = goal_distance(goal, &tool_pose(model, q));
    if dp <= FAR_POSITION && dr <= FAR_ORIENTATION {
        return false;
    }
    for (x, v) in q.iter_mut().zip(model.variables()) {
        if v.has_working_range() {
            *x = v.middle() + PULL * (*x - v.middle());
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::{pull_far_start, PULL};
    use crate::kinematics::fk::tool_pose;
    use crate::kinematics::Goal;
    use crate::model::robots;

    #[test]
    fn only_a_far_start_is_pulled_toward_the_middle() {
        let panda = robots::load("panda").expect("built-in");
        let middle = panda.middle();
        let target: Vec<f64> = middle.iter().map(|m| m + 0.4).collect();
        let goal = Goal::Pose(tool_pose(&panda, &target));
        let mut near: Vec<f64> = target.iter().map(|x| x + 1e-3).collect();
        let before = near.clone();
        assert!(!pull_far_start(&panda, &goal, &mut near));
        assert_eq!(near, before);
        let mut far: Vec<f64> = panda.variables().iter().map(|v| v.lower + 0.01).collect();
        let start = far.clone();
        assert!(pull_far_start(&panda, &goal, &mut far));
        for ((x, s), m) in far.iter().zip(&start).zip(&middle) {
            assert!((x - (m + PULL * (s - m))).abs() < 1e-12);
        }
    }
}
