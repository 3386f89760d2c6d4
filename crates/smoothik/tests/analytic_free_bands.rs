//! The feasible bands of a 7R arm's free parameter (`SevenR::feasible_bands`,
//! `analytic.free_bands` in Python; issue 26 E15): a band is solvable
//! wherever it says so, to a stated resolution. On the WAM (through the 7R
//! `q7` form), the iiwa (SRS swivel) and the Panda (`q7`), random poses
//! within limits, coarse sampling (72 and 24 samples a domain, where holes
//! narrower than the spacing hide; the issue saw holes up to 0.24 rad):
//! inside every reported band, free values at a spacing of 2e-3 rad (and
//! the points 1e-6 rad inside each edge) have a within-limits solution of
//! the band's branch, except single samples in holes narrower than the
//! bands' stated resolution, `HOLE_RESOLUTION` = 1e-3 rad: no two
//! neighbouring samples without one ([`MAX_HOLE`]). The case kept in the
//! proptest regressions is the Panda's, where two roots touch near a fold
//! of the free parameter (a hole of about 4e-3 rad near `q7 = 2.857` that
//! the refinement alone left inside a band).

mod analytic_support;

use analytic_support::within_limits;
use proptest::prelude::*;
use smoothik::analytic::{FreeBand, SevenR};
use smoothik::kinematics::fk::tool_pose;
use smoothik::model::{robots, Model, Transform};

/// Spacing of the dense check inside a band \[rad\].
const DENSE: f64 = 2e-3;

/// The widest run of free values without a solution that a band may hold
/// \[rad\]: one sample (`widest_run` of one sample is [`DENSE`]); two
/// neighbouring ones would mean a hole wider than `HOLE_RESOLUTION`.
const MAX_HOLE: f64 = DENSE;

/// How far inside a band's edges the check starts \[rad\] (the edges are
/// refined by bisection to well below this).
const EDGE_TOLERANCE: f64 = 1e-6;

/// The free values of `band` that have no within-limits solution of its
/// branch, checked at [`DENSE`] spacing and next to both edges.
fn holes(solver: &SevenR, goal: &Transform, band: &FreeBand) -> Vec<f64> {
    let (lo, hi) = (band.lo + EDGE_TOLERANCE, band.hi - EDGE_TOLERANCE);
    if lo > hi {
        return Vec::new();
    }
    let n = ((hi - lo) / DENSE).ceil() as usize;
    (0..=n)
        .map(|i| lo + (hi - lo) * i as f64 / n.max(1) as f64)
        .filter(|&f| {
            let found = solver.solve(goal, Some(f), None).unwrap();
            !found
                .solutions
                .iter()
                .any(|s| s.branch == band.branch && s.within_limits)
        })
        .collect()
}

/// The widest span covered by consecutive entries of `bad` (sorted free
/// values at most [`DENSE`] apart count as one run), plus one spacing.
fn widest_run(bad: &[f64]) -> f64 {
    let (mut widest, mut start) = (0.0f64, None::<f64>);
    for (i, &f) in bad.iter().enumerate() {
        let s = match start {
            Some(s) if f - bad[i - 1] <= 1.5 * DENSE => s,
            _ => f,
        };
        start = Some(s);
        widest = widest.max(f - s + DENSE);
    }
    widest
}

fn check(model: &Model, u: &[f64], samples: usize) -> std::result::Result<(), TestCaseError> {
    let solver = SevenR::new(model).unwrap();
    let q = within_limits(model, u, 0.05);
    let goal = tool_pose(model, &q);
    let bands = solver.feasible_bands(&goal, samples).unwrap();
    // The generator's own free value lies in a band.
    let f = solver.free_of(&q);
    let wraps = |b: &FreeBand| {
        (b.lo..=b.hi).contains(&f) || (b.lo..=b.hi).contains(&(f + 2.0 * std::f64::consts::PI))
    };
    prop_assert!(bands.iter().any(wraps), "{}: {f} in no band", model.name());
    for b in &bands {
        prop_assert!(b.lo <= b.hi, "{b:?}");
        let bad = holes(&solver, &goal, b);
        let widest = widest_run(&bad);
        prop_assert!(
            widest <= MAX_HOLE,
            "{} at {samples} samples: band {b:?} has a hole {widest} rad wide, {} free values without a solution, first {:?}",
            model.name(),
            bad.len(),
            &bad[..bad.len().min(4)]
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn every_band_is_solvable_wherever_it_says(
        u in proptest::collection::vec(0.0..=1.0f64, 7),
        which in 0usize..3,
        coarse in any::<bool>(),
    ) {
        let model = [robots::wam(), robots::iiwa14(), robots::panda()][which].clone();
        check(&model, &u, if coarse { 24 } else { 72 })?;
    }
}
