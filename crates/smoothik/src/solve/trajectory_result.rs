//! What [`solve_trajectory`](super::trajectory::solve_trajectory) returns:
//! the joint path, how well each waypoint was met, and why the path
//! switched where it did.

/// The joint path of a trajectory and how well each waypoint was met.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectoryResult {
    /// One configuration per waypoint (`dof` entries each) [rad or m].
    pub q: Vec<Vec<f64>>,
    /// Per waypoint: whether it was reached within tolerance and limits.
    pub converged: Vec<bool>,
    /// Per waypoint: position error by independent FK \[m\].
    pub position_errors: Vec<f64>,
    /// Per waypoint: orientation error by independent FK \[rad\].
    pub orientation_errors: Vec<f64>,
    /// Per waypoint: the largest joint change from the configuration it was
    /// solved from: the previous waypoint's, or where that one was not
    /// reached, the last reached one (`q0` before any) [rad or m].
    pub jumps: Vec<f64>,
    /// Per waypoint: iterations taken.
    pub iterations: Vec<usize>,
    /// Per waypoint, with collision checks ([`Options::collision`](super::Options::collision)): the
    /// least signed distance less the margin \[m\] (`< 0`: in collision,
    /// and the waypoint is not converged); NaN without checks.
    pub distances: Vec<f64>,
    /// Waypoints where no continuous path was followed: the jump exceeds the
    /// bound and no continuous path was found (`auto`: tracking [`SUBSTEPS`](super::track::SUBSTEPS)
    /// interpolated sub-goals from the previous solution failed and, on a
    /// model with a closed form (the WAM), so did the analytic
    /// continuation), or the family's check proved that none exists,
    /// whatever the jump: an assembly-mode switch or a jump that the budget
    /// could not avoid. A large jump along a continuous path (fast joint
    /// motion near a singularity) is in `jumps` but not here. With a closed
    /// form and goals it solves (the WAM: pose goals), a jump above
    /// [`CHECKED_FRACTION`](super::trajectory::CHECKED_FRACTION) of the bound that looked continuous is checked
    /// too ([`ClosedForm::continuous_between`](crate::analytic::ClosedForm::continuous_between)) and listed when it changes
    /// band (the thesis's WAM trajectory, waypoint 24: 0.33 rad); smaller
    /// jumps, and jumps within the bound on other robots, are not examined.
    pub switches: Vec<usize>,
    /// Per entry of `switches`: why it is there.
    pub switch_reasons: Vec<SwitchReason>,
    /// The bound used [rad or m].
    pub max_jump: f64,
}

/// Why a waypoint is in [`TrajectoryResult::switches`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SwitchReason {
    /// Unavoidable: the family's analytic check ([`ClosedForm::continuity`](crate::analytic::ClosedForm::continuity),
    /// at its default resolution) found that the within-limits solutions joined to
    /// the previous configuration vanish at `fraction` (0 to 1) of the
    /// segment from its pose to the waypoint; or the waypoint has no
    /// within-limits solution at all (the solve's status is
    /// [`Status::Unreachable`](super::Status::Unreachable), proven by the family), `fraction` 1 then
    /// (they have vanished by the waypoint), and no check is run.
    NoContinuousPath {
        /// Where along the segment they vanish.
        fraction: f64,
    },
    /// Avoidable: the check found a continuous path within limits, which
    /// this method (not `auto`) does not follow.
    Avoidable,
    /// Not checked: no closed form (not a WAM), a goal it does not solve
    /// (not a full pose), the previous configuration outside the limits,
    /// or the previous waypoint not reached (no segment to follow: the
    /// waypoint is solved once from the last reached configuration).
    Unchecked,
}

impl SwitchReason {
    /// The name used by the bindings: `no_continuous_path`, `avoidable`, `unchecked`.
    pub fn name(self) -> &'static str {
        match self {
            SwitchReason::NoContinuousPath { .. } => "no_continuous_path",
            SwitchReason::Avoidable => "avoidable",
            SwitchReason::Unchecked => "unchecked",
        }
    }
}
