//! `filtered` (section 5.3.3, eq. (18)): convergence, the step outside the
//! singular region is the pseudoinverse step, inside it the closed form
//! `J^T (J J^T + λ² u_n u_n^T)^{-1} e`.

mod methods_common;

use methods_common::*;
use nalgebra::DVector;
use smoothik::kinematics::TaskSpace;
use smoothik::linalg::filter_damping;
use smoothik::model::robots;
use smoothik::solve::Options;

#[test]
fn converges_on_nearby_goals() {
    let o = Options::default();
    assert_all_converge(
        &robots::planar4r(),
        TaskSpace::PlanarPosition,
        "filtered",
        20,
        0.2,
        &o,
    );
    assert_all_converge(&robots::wam(), TaskSpace::Pose, "filtered", 20, 0.1, &o);
}

/// Outside the singular region (`σ_n >= ε`) the step is `J^† e`; inside, it
/// is damped along `u_n` only, with `λ²` of eq. (18).
#[test]
fn step_matches_eq_18() {
    let wam = robots::wam();
    for (q0, goal) in nearby_cases(&wam, TaskSpace::Pose, 4, 0.2, 6) {
        let j = task_jacobian(&wam, TaskSpace::Pose, &q0);
        let svd = j.clone().svd(true, false);
        let (k, sn) = svd.singular_values.argmin();
        let e = DVector::from_vec(error_at(&wam, &goal, &q0));
        // ε below σ_n: the plain pseudoinverse.
        let (dq, _) = one_step(&wam, &goal, "filtered", &q0, &[("epsilon", 0.5 * sn)]);
        assert_close(
            &dq,
            &pinv_step(&wam, &goal, &q0),
            1e-9,
            "outside the region",
        );
        // ε above σ_n: damping along u_n.
        let (eps, lmax) = (2.0 * sn, 0.01);
        let (dq, _) = one_step(
            &wam,
            &goal,
            "filtered",
            &q0,
            &[("epsilon", eps), ("lambda_max", lmax)],
        );
        let un = svd.u.as_ref().unwrap().column(k).into_owned();
        let l2 = filter_damping(sn, eps, lmax);
        let gram = &j * j.transpose() + &un * un.transpose() * l2;
        let want = j.transpose() * gram.try_inverse().unwrap() * e;
        assert_close(&dq, want.as_slice(), 1e-9, "inside the region");
    }
}
