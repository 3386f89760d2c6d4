//! What path mode returns: the joint path with its inserted points, and per
//! waypoint and per step what was reached and verified.

/// Why the chosen path breaks continuity at a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BreakReason {
    /// Tracking from the previous configuration left the joint limits.
    JointLimit,
    /// Tracking from the previous configuration lost the goal (a local solve
    /// did not converge: a singularity or the boundary of the workspace).
    TrackingLost,
    /// The joint motion could not be made to follow the Cartesian segment
    /// within the precision by inserting midpoints (the joints would have to
    /// move too fast: a branch change or a singularity).
    Deviation,
    /// In a scene (`super::collision`): the motion could not be certified
    /// collision-free (a configuration on it collides, or the certificate
    /// ran out of samples, or the call's time budget ran out before it was
    /// certified), also with midpoints inserted.
    Collision,
}

impl BreakReason {
    /// The name used by the bindings: `joint_limit`, `tracking_lost`,
    /// `deviation`, `collision`.
    pub fn name(self) -> &'static str {
        match self {
            BreakReason::JointLimit => "joint_limit",
            BreakReason::TrackingLost => "tracking_lost",
            BreakReason::Deviation => "deviation",
            BreakReason::Collision => "collision",
        }
    }
}

/// How a reconfiguration was established.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Established {
    /// The dynamic programme over all sampled candidates found no path with
    /// fewer breaks: exhaustive over the candidates, not a proof about the
    /// whole solution set.
    Exhaustive,
    /// An analytic continuity check (a recognised family's, [`crate::analytic::ClosedForm::continuity`])
    /// found that the solutions joined to the previous configuration vanish
    /// along the segment, or (with [`super::PathOptions::prove_minimum`])
    /// that no within-limits path has fewer reconfigurations
    /// ([`super::minimum`]).
    Analytic,
}

impl Established {
    /// The name used by the bindings: `exhaustive`, `analytic`.
    pub fn name(self) -> &'static str {
        match self {
            Established::Exhaustive => "exhaustive",
            Established::Analytic => "analytic",
        }
    }
}

/// A step of the chosen path where it is not continuous.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reconfiguration {
    /// The row of [`PathResult::q`] the jump arrives at.
    pub row: usize,
    /// The input waypoint it arrives at.
    pub waypoint: usize,
    /// Why tracking from the previous configuration failed.
    pub reason: BreakReason,
    /// How it was established.
    pub established: Established,
    /// Whether it was established with self-motion considered: the path
    /// may hold a waypoint's pose while moving along its self-motion
    /// ([`super::PathOptions::self_motion`]), and no verified self-motion
    /// edge tried at this break removed it.
    pub self_motion: bool,
}

/// One step of the joint path, from the previous row (from `q0` for row 0,
/// or nothing when no `q0` was given) to this one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    /// Verified continuous (see [`super::edges`]): every sub-step's joint
    /// interpolation follows the Cartesian segment within the precision.
    /// `true` for row 0 without `q0`.
    pub continuous: bool,
    /// The largest absolute joint change [rad or m].
    pub largest_step: f64,
    /// Position deviation of the joint midpoint's tool from the Cartesian
    /// segment's midpoint \[m\].
    pub position_deviation: f64,
    /// Orientation deviation, as `position_deviation` \[rad\].
    pub orientation_deviation: f64,
    /// A self-motion step: the pose of the waypoint this row maps to is
    /// held while the joints move along its self-motion (a row inserted
    /// after the waypoint's own row, its `source` the waypoint's index;
    /// [`super::self_motion`]).
    pub self_motion: bool,
}

/// Per row of a path solved in a scene ([`super::solve_path_avoiding`]): the
/// collision certificate of the step into it (`super::collision`).
#[derive(Debug, Clone, PartialEq)]
pub struct Clearances {
    /// Per row: the joint interpolation of the step into it (from the
    /// previous row, from `q0` for row 0) is certified collision-free, a
    /// reconfiguration's jump included; row 0 without `q0`: its
    /// configuration is free. Every continuous step is certified.
    pub certified: Vec<bool>,
    /// Per row: a lower bound on the signed distance of every checked pair
    /// along the step \[m\] (`>= margin` when certified, `-inf` when not).
    pub clearance: Vec<f64>,
    /// Per row: the signed distance of the row's configuration \[m\] (the
    /// nearest checked pair; `inf` when nothing is checked).
    pub distance: Vec<f64>,
    /// Per row: the samples (collision queries) of the step's certificate.
    pub samples: Vec<usize>,
    /// The clearance every certificate holds \[m\].
    pub margin: f64,
}

/// A joint path through a sequence of goals ([`super::solve_path`]).
#[derive(Debug, Clone, PartialEq)]
pub struct PathResult {
    /// The joint path, `M >= N` rows of `dof` values [rad or m]: the input
    /// waypoints and the midpoints inserted between them.
    pub q: Vec<Vec<f64>>,
    /// Per row, where it lies along the input: `k` for waypoint `k` and for
    /// the self-motion rows that hold its pose after it
    /// ([`Step::self_motion`]), `k + t` (`0 < t < 1`) for a point inserted
    /// between waypoints `k` and `k + 1`, `t - 1` for one inserted between
    /// `q0` and waypoint 0.
    pub source: Vec<f64>,
    /// Per input waypoint, its row in `q`.
    pub rows: Vec<usize>,
    /// Per input waypoint: reached within tolerance by independent FK and within limits.
    pub reached: Vec<bool>,
    /// Per input waypoint: position error by FK \[m\].
    pub position_errors: Vec<f64>,
    /// Per input waypoint: orientation error by FK \[rad\].
    pub orientation_errors: Vec<f64>,
    /// Per row: the step into it.
    pub steps: Vec<Step>,
    /// The steps where the path is not continuous, in order (unreachable
    /// waypoints are listed in `unreachable`, not here).
    pub reconfigurations: Vec<Reconfiguration>,
    /// Input waypoints with no solution within tolerance and limits; the
    /// path holds the best attempt there and resumes after.
    pub unreachable: Vec<usize>,
    /// Sum over the steps of the Euclidean joint change [rad or m].
    pub path_length: f64,
    /// `false` when a time or candidate budget ran out: the best path over
    /// the candidates found so far.
    pub complete: bool,
    /// Per input waypoint: the number of candidates in the ladder.
    pub candidates: Vec<usize>,
    /// With [`super::PathOptions::prove_minimum`] and an analytic family:
    /// the fewest reconfigurations any within-limits path needs, from the
    /// family's continuity check over every piece of the solution set
    /// reached ([`super::minimum`], on its sampled graph); else `None`. A
    /// path counted there may hold a pose while it moves along the
    /// self-motion; this path does so only where
    /// [`super::PathOptions::self_motion`]'s search finds it at a break, so
    /// `reconfigurations` can be more (the thesis's WAM trajectory: 0 and
    /// 0; with `self_motion` off, 0 and 1).
    pub minimum_reconfigurations: Option<usize>,
    /// In a scene ([`super::solve_path_avoiding`]): per row, the collision
    /// certificate of the step into it; `None` without collision checking.
    pub collision: Option<Clearances>,
}
