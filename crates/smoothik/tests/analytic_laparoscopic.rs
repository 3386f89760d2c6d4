//! The laparoscopic arm (thesis section 4.4.2): the position IK through the
//! trocar reaches the tool tip with the instrument through the trocar and
//! finds the generator again; eq. (10) holds; the passive joints; eq. (11)
//! puts theta7 at pi/2 or as close as it gets; unreachable goals and other
//! robots.

mod analytic_support;

use analytic_support::*;
use nalgebra::Vector3;
use proptest::prelude::*;
use smoothik::analytic::{self, Laparoscopic};
use smoothik::kinematics::fk_frames;
use smoothik::kinematics::task::wrap_angle;
use smoothik::model::robots;
use smoothik::model::transform::{rot_x, rot_z, translation};
use smoothik::{Error, Model};

/// `(C, tip)`: the point where the passive joints meet and the tool tip.
fn shaft(model: &Model, q: &[f64]) -> (Vector3<f64>, Vector3<f64>) {
    let f = fk_frames(model, q).unwrap();
    (f[7].translation.vector, f[8].translation.vector)
}

/// Distance of `p` from the segment `[a, b]` [m].
fn segment_distance(p: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    let ab = b - a;
    let t = ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
    (a + ab * t - p).norm()
}

fn mounted(pick: bool) -> Model {
    let model = robots::laparoscopic();
    if pick {
        model
            .with_base(translation(0.2, -0.1, 0.8) * rot_x(0.3) * rot_z(1.1))
            .with_tool(rot_z(0.4))
    } else {
        model
    }
}

fn angle_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| wrap_angle(x - y).abs())
        .fold(0.0, f64::max)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1500))]

    /// Every solution puts the tool tip at the goal with the instrument
    /// through the trocar, satisfies eq. (10), and one is the generator.
    #[test]
    fn position_through_trocar(u in unit_vector(10), t in 0.05..0.95f64, pick in any::<bool>()) {
        let model = mounted(pick);
        let q = within_limits(&model, &u, 0.0);
        let (c, tip) = shaft(&model, &q);
        let trocar = c + (tip - c) * t;
        let sols = analytic::laparoscopic(&model, &trocar, &tip, &q).unwrap();
        prop_assert!(!sols.is_empty());
        let offsets: Vec<f64> = model.joints().iter().map(|j| j.offset).collect();
        for s in &sols {
            let (c2, tip2) = shaft(&model, &s.q);
            prop_assert!((tip2 - tip).norm() < POSE_TOLERANCE, "tip missed by {:.3e}", (tip2 - tip).norm());
            prop_assert!(segment_distance(&trocar, &c2, &tip2) < POSE_TOLERANCE);
            prop_assert!((s.q[0] - q[0]).abs() < 1e-12 && (s.q[3] - q[3]).abs() < 1e-12);
            // Eq. (10) in the chain frame: (Cx c2 + Cy s2) s3 - (Cz - h) c3 = 0.
            let cb = model.base().inverse() * nalgebra::Point3::from(c2);
            let th: Vec<f64> = s.q.iter().zip(&offsets).map(|(x, o)| x + o).collect();
            let e10 = (cb.x * th[1].cos() + cb.y * th[1].sin()) * th[2].sin() - (cb.z - th[0]) * th[2].cos();
            prop_assert!(e10.abs() < 1e-9, "eq. (10) residual {e10:.3e}");
        }
        let best = sols.iter().map(|s| angle_diff(&s.q[1..], &q[1..])).fold(f64::INFINITY, f64::min);
        prop_assert!(best < 1e-6, "generator not found: {best:.3e}");
    }

    /// The passive joints through the trocar: one of the two is the generator's.
    #[test]
    fn passive_joints_follow_the_trocar(u in unit_vector(10), t in 0.05..0.95f64) {
        let model = robots::laparoscopic();
        let q = within_limits(&model, &u, 0.0);
        let (c, tip) = shaft(&model, &q);
        let trocar = c + (tip - c) * t;
        let passive = analytic::laparoscopic_passive(&model, &q, &trocar).unwrap();
        prop_assert_eq!(passive.len(), 2);
        let best = passive.iter().map(|p| angle_diff(p, &q[5..7])).fold(f64::INFINITY, f64::min);
        prop_assert!(best < 1e-9, "passive joints not recovered: {best:.3e}");
    }

    /// Eq. (11): theta7 = pi/2 exactly when possible, else no theta5 on a
    /// fine grid does better; the instrument through the trocar either way.
    #[test]
    fn theta5_puts_theta7_at_right_angle(u in unit_vector(10), t in 0.05..0.95f64) {
        let model = robots::laparoscopic();
        let q = within_limits(&model, &u, 0.0);
        let (c, tip) = shaft(&model, &q);
        let trocar = c + (tip - c) * t;
        let sols = analytic::laparoscopic_theta5(&model, &q, &trocar).unwrap();
        prop_assert!(!sols.is_empty());
        let half_pi = std::f64::consts::FRAC_PI_2;
        for s in &sols {
            let (c2, tip2) = shaft(&model, &s.q);
            let line = (tip2 - c2).normalize();
            let off = (trocar - c2) - line * (trocar - c2).dot(&line);
            prop_assert!(off.norm() < 1e-9, "instrument misses the trocar by {:.3e}", off.norm());
            prop_assert!(max_diff(&s.q[..4], &q[..4]) < 1e-12);
            prop_assert!((s.cost - (s.q[6] - half_pi).abs()).abs() < 1e-12);
            if s.exact {
                prop_assert!(s.cost < 1e-9);
            }
        }
        if !sols[0].exact {
            let lap = Laparoscopic::new(&model).unwrap();
            let mut grid_best = f64::INFINITY;
            for k in 0..720 {
                let mut qk = q.clone();
                qk[4] = -std::f64::consts::PI + k as f64 * std::f64::consts::PI / 360.0;
                for p in lap.passive(&qk, &trocar).unwrap() {
                    if p[1] >= 0.0 {
                        grid_best = grid_best.min((p[1] - half_pi).abs());
                    }
                }
            }
            prop_assert!(sols[0].cost <= grid_best + 1e-9, "{} > grid {}", sols[0].cost, grid_best);
        }
    }
}

/// Unreachable tips, a tip at the trocar or a trocar beyond the instrument:
/// empty answers. Other robots and a tool offset from the wrist: refused.
#[test]
fn unreachable_degenerate_and_refused() {
    let model = robots::laparoscopic();
    let q = vec![0.0; 10];
    let (c, tip) = shaft(&model, &q);
    let trocar = 0.5 * (c + tip);
    let far = tip + Vector3::new(3.0, 0.0, 0.0);
    assert!(
        analytic::laparoscopic(&model, &(far + (trocar - tip)), &far, &q)
            .unwrap()
            .is_empty()
    );
    assert!(analytic::laparoscopic(&model, &tip, &tip, &q)
        .unwrap()
        .is_empty());
    let beyond = tip + (c - tip) * 1.5;
    assert!(analytic::laparoscopic(&model, &beyond, &tip, &q)
        .unwrap()
        .is_empty());
    let sols = analytic::laparoscopic(&model, &trocar, &tip, &q).unwrap();
    assert!(sols.iter().all(|s| s.q.iter().all(|x| x.is_finite())));
    assert!(analytic::laparoscopic_passive(&model, &q, &c)
        .unwrap()
        .is_empty());
    assert!(matches!(
        Laparoscopic::new(&robots::wam()),
        Err(Error::AnalyticNotApplicable { .. })
    ));
    let offset_tool = model.with_tool(translation(0.0, 0.0, 0.05));
    assert!(matches!(
        Laparoscopic::new(&offset_tool),
        Err(Error::AnalyticNotApplicable { .. })
    ));
    let dims = Laparoscopic::new(&model).unwrap().dims();
    assert_eq!(dims, robots::LAPAROSCOPIC);
}
