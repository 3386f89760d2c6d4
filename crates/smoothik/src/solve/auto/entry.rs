//! `auto`'s registry entry ([`INFO`], its parameters, and [`solve`]): the
//! solver to pick first. On a full-pose goal for an arm whose analytic
//! family has finitely many, all known solutions (the 6R families), the
//! closed form answers first: the within-limits solution nearest `q0`
//! (squared joint distance, revolute joints turned into the limits nearest
//! `q0`), confirmed by FK against the tolerances, with `iterations = 0`
//! (parameter `analytic = "seeds"` turns this off). On the 7R families (the
//! iiwa, the Panda), for a start far from the goal, the same from the
//! closed form at a few free values near the start's
//! ([`crate::solve::auto`]'s `seven_first`). Otherwise, or when it
//! cannot answer (a singular pose, no solution within limits, a tolerance
//! missed), a fast local step (damped least
//! squares by Cholesky of the `m x m` matrix `J J^T + λ² I`, Sugihara's
//! adaptive damping, an error-decrease check, joint limits respected at every
//! step, full-turn revolute joints wrapped by `2π` rather than clamped) from
//! `q0` (pulled halfway to the middle of the ranges when its tool is far from
//! the goal), then restarts inside a budget: the WAM's analytic
//! solutions (for full-pose goals on a WAM), the middle of the ranges, then
//! deterministic random seeds (as TRAC-IK does). Beyond the thesis, which
//! stops at one local solve from one start. The search itself is in
//! [`super`] ([`crate::solve::auto`]).
//!
//! Converged means independent FK confirms both tolerances of [`Options`]
//! (`tol_position` \[m\], `tol_orientation` \[rad\]: exactly the values
//! passed, 1e-5 m and 1e-4 rad by default, as for every method) and `q` is
//! within limits. A goal not reached returns the best state found,
//! `converged = false`, status [`Status::Unreachable`] when the closed form
//! of the model's family proves the pose out of reach
//! ([`ClosedForm::out_of_reach`](crate::analytic::ClosedForm::out_of_reach),
//! [`ClosedForm::proves_unreachable`](crate::analytic::ClosedForm::proves_unreachable):
//! proofs, never a failed search), else [`Status::Budget`].
//!
//! Determinism: the budget is `max_restarts` and `local_iter` (capped by
//! `options.max_iter`; 0 returns the start, judged), so the same inputs and
//! `seed` give bit-identical answers on any machine, load and thread count.
//! The optional wall-clock cap `time_budget` (default 0: none) depends on
//! the load. `stall_window`, `min_step` and `trace` are not used (no trace).
//!
//! [`Status::Unreachable`]: crate::solve::Status::Unreachable
//! [`Status::Budget`]: crate::solve::Status::Budget

use crate::error::Result;
use crate::kinematics::Goal;
use crate::methods::{MethodInfo, ParamSpec, Params};
use crate::model::Model;
use crate::solve::{IkResult, Options};

/// Registry entry of `auto`.
pub const INFO: MethodInfo = MethodInfo {
    id: "auto",
    description: "the nearest within-limits closed-form solution for 6R family arms; else \
                  damped least squares by Cholesky, limits at every step, restarts from \
                  analytic, mid-range and random seeds within a budget (first or closest valid)",
    handles_limits: true,
    iterative: false,
    section: "beyond the thesis (its section 7 outlook); TRAC-IK's restarts",
    params: &[
        ParamSpec::choice(
            "mode",
            0,
            &["speed", "distance"],
            "speed: the first valid solution; distance: the valid solution closest to q0 \
             found within the budget (TRAC-IK's modes)",
        ),
        ParamSpec::real(
            "time_budget",
            0.0,
            0.0,
            false,
            3600.0,
            "optional wall-clock cap [s] (0: none), checked after each seed; it depends on the \
             machine's load, and so may the answer (the default budget is deterministic)",
        ),
        ParamSpec::real(
            "max_restarts",
            200.0,
            0.0,
            false,
            1e6,
            "seeds tried after q0 (deterministic budget; 0: one local solve from q0)",
        )
        .integer(),
        ParamSpec::real(
            "local_iter",
            30.0,
            1.0,
            false,
            1e4,
            "iterations (Jacobian evaluations) per local solve",
        )
        .integer(),
        ParamSpec::real(
            "seed",
            0.0,
            0.0,
            false,
            9007199254740992.0,
            "seed of the random restarts (an integer; same seed, same answer)",
        )
        .integer(),
        ParamSpec::real(
            "centring",
            0.0,
            0.0,
            false,
            1.0,
            "gain of a joint-centring step in the task's kernel, keeping joints away from \
             their limits (0: none, fastest; solve_trajectory uses 0.1 unless set)",
        ),
        ParamSpec::choice(
            "analytic",
            0,
            &["first", "seeds"],
            "first: a family with finitely many known solutions (6R: UR, spherical wrist) \
             answers with the within-limits solution nearest q0 in closed form (iterations 0), \
             the numeric search only as fallback; seeds: its solutions only seed the restarts",
        ),
        ParamSpec::real(
            "influence",
            0.05,
            0.0,
            true,
            1.0,
            "with collision checks: distance beyond the margin [m] within which a pair \
             constrains the local step (a velocity damper; Kanehiro et al. 2008)",
        ),
    ],
};

/// The direct solver of `auto` (inputs checked by the caller).
pub fn solve(
    model: &Model,
    goal: &Goal,
    q0: &[f64],
    options: &Options,
    params: &Params,
) -> Result<IkResult> {
    super::run(model, goal, q0, options, params)
}
