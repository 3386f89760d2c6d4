//! `smooth_filter` (section 5.4.1): convergence; the step is `α Ĵ^† e` with
//! `Ĵ = U h(Σ) V^T`; gains are bounded by `1/σ0`, so it leaves an exactly
//! singular start where `pinv` cannot.

mod methods_common;

use methods_common::*;
use nalgebra::{DMatrix, DVector, Vector2};
use smoothik::kinematics::{Goal, TaskSpace};
use smoothik::linalg::smooth_filter;
use smoothik::model::robots;
use smoothik::solve::Options;

#[test]
fn converges_on_nearby_goals() {
    let o = Options::default();
    assert_all_converge(
        &robots::planar4r(),
        TaskSpace::PlanarPosition,
        "smooth_filter",
        20,
        0.2,
        &o,
    );
    assert_all_converge(
        &robots::wam(),
        TaskSpace::Pose,
        "smooth_filter",
        20,
        0.1,
        &o,
    );
}

/// The step is the pseudoinverse of the filtered Jacobian
/// `Ĵ = Σ h(σ_i) u_i v_i^T` (built here with nalgebra's SVD) applied to `e`.
#[test]
fn step_is_filtered_pseudoinverse() {
    let wam = robots::wam();
    for (nu, sigma0) in [(10.0, 0.005), (2.0, 0.1)] {
        for (q0, goal) in nearby_cases(&wam, TaskSpace::Pose, 3, 0.1, 17) {
            let (dq, _) = one_step(
                &wam,
                &goal,
                "smooth_filter",
                &q0,
                &[("nu", nu), ("sigma0", sigma0)],
            );
            let j = task_jacobian(&wam, TaskSpace::Pose, &q0);
            let svd = j.svd(true, true);
            let hs =
                DMatrix::from_diagonal(&svd.singular_values.map(|s| smooth_filter(s, nu, sigma0)));
            let jhat = svd.u.unwrap() * hs * svd.v_t.unwrap();
            let e = DVector::from_vec(error_at(&wam, &goal, &q0));
            let want = jhat.clone().pseudo_inverse(1e-12).unwrap() * e;
            assert_close(&dq, want.as_slice(), 1e-8, "filtered step");
        }
    }
}

/// Every gain is at most `1/σ0`: `|Δθ| <= α |e| / σ0`, also at the exact
/// singularity `q = 0` of the 4R, where the step is not zero (Figure 38).
#[test]
fn bounded_gain_leaves_singular_start() {
    let arm = robots::planar4r();
    for goal in [(0.5, 0.0), (0.7, 0.0), (0.0, 1.0), (0.3, 0.3)] {
        let goal = Goal::PlanarPosition(Vector2::new(goal.0, goal.1));
        let (dq, _) = one_step(
            &arm,
            &goal,
            "smooth_filter",
            &[0.0; 4],
            &[("sigma0", 0.005)],
        );
        let e = error_at(&arm, &goal, &[0.0; 4]);
        let en = e.iter().map(|x| x * x).sum::<f64>().sqrt();
        let size = dq.iter().map(|x| x * x).sum::<f64>().sqrt();
        assert!(size <= en / 0.005 + 1e-9);
        assert!(size > 0.0);
    }
}
