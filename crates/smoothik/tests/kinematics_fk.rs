//! Forward kinematics: against the DH product of thesis section 2.2, the
//! model's invariants, and known poses.

mod common;

use nalgebra::Vector3;
use proptest::prelude::*;
use smoothik::kinematics::task::rotation_angle;
use smoothik::kinematics::{fk, fk_frames};
use smoothik::model::dh::{self, Convention, DhRow};
use smoothik::model::robots;
use smoothik::model::transform::{rot_x, translation};
use smoothik::{Error, Transform};

#[test]
fn wam_tool_at_zero_is_at_0_91_m() {
    let t = fk(&robots::wam(), &[0.0; 7]).unwrap();
    assert!((t.translation.vector - Vector3::new(0.0, 0.0, 0.91)).norm() < 1e-12);
}

#[test]
fn planar4r_at_zero_is_stretched_along_x() {
    let t = fk(&robots::planar4r(), &[0.0; 4]).unwrap();
    assert!((t.translation.vector - Vector3::new(1.0, 0.0, 0.0)).norm() < 1e-12);
    let t = fk(
        &robots::planar4r(),
        &[std::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0],
    )
    .unwrap();
    assert!((t.translation.vector - Vector3::new(0.0, 1.0, 0.0)).norm() < 1e-12);
}

#[test]
fn ur5_at_zero_matches_its_published_home_pose() {
    // With the CB3 DH table the tool at q = 0 sits at
    // x = a2 + a3, y = -(d4 + d6), z = d1 - d5.
    let t = fk(&robots::ur5(), &[0.0; 6]).unwrap();
    let expected = Vector3::new(-0.425 - 0.39225, -(0.10915 + 0.0823), 0.089159 - 0.09465);
    assert!((t.translation.vector - expected).norm() < 1e-12);
}

#[test]
fn panda_at_zero_matches_franka_home_geometry() {
    // q = 0: x = a4 + a5... = 0.0825 - 0.0825 + 0.088, z = 0.333 + 0.316 + 0.384 - 0.107.
    let t = fk(&robots::panda(), &[0.0; 7]).unwrap();
    let expected = Vector3::new(0.088, 0.0, 0.333 + 0.316 + 0.384 - 0.107);
    assert!(
        (t.translation.vector - expected).norm() < 1e-12,
        "{}",
        t.translation.vector
    );
}

/// Rebuilds each built-in DH robot's FK as the literal product of link transforms.
fn dh_product(convention: Convention, rows: &[DhRow], q: &[f64]) -> Transform {
    rows.iter()
        .zip(q)
        .fold(Transform::identity(), |t, (row, &qi)| {
            t * dh::link_transform(convention, row, qi)
        })
}

fn random_rows(seed: &[f64]) -> Vec<DhRow> {
    seed.chunks(5)
        .map(|c| {
            let prismatic = c[4] > 0.5;
            let row = DhRow::revolute(c[0], c[1], c[2], c[3], -1.0, 1.0);
            if prismatic {
                DhRow::prismatic(c[0], c[1], c[2], c[3], -1.0, 1.0)
            } else {
                row
            }
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Every frame's rotation stays orthonormal with determinant 1 to 1e-12.
    #[test]
    fn frames_stay_orthonormal((model, q) in common::robot_and_config()) {
        for f in fk_frames(&model, &q).unwrap().iter().chain([fk(&model, &q).unwrap()].iter()) {
            let r = f.rotation.matrix();
            let err = (r.transpose() * r - nalgebra::Matrix3::identity()).abs().max();
            prop_assert!(err < 1e-12, "orthonormality error {err}");
            prop_assert!((r.determinant() - 1.0).abs() < 1e-12);
        }
    }

    /// The model built from a DH table equals the product of the thesis's link
    /// transforms, in both conventions, for random tables with R and P joints.
    #[test]
    fn model_equals_dh_product(
        table in proptest::collection::vec(-1.5f64..1.5, 5 * 6),
        q in proptest::collection::vec(-1.0f64..1.0, 6),
    ) {
        let rows = random_rows(&table);
        for convention in [Convention::Standard, Convention::Modified] {
            let model = dh::from_dh("r", convention, &rows, &[], Transform::identity(), Transform::identity()).unwrap();
            let t = fk(&model, &q).unwrap();
            let expected = dh_product(convention, &rows, &q);
            prop_assert!((t.to_homogeneous() - expected.to_homogeneous()).abs().max() < 1e-12);
        }
    }

    /// A standard table and the modified table of the same arm (twists and
    /// lengths shifted one row down, the last row's `Tx(a_n) Rx(alpha_n)` as
    /// tool) give the same FK.
    #[test]
    fn standard_and_modified_tables_agree(
        table in proptest::collection::vec(-1.5f64..1.5, 5 * 6),
        q in proptest::collection::vec(-1.0f64..1.0, 6),
    ) {
        let std_rows = random_rows(&table);
        let n = std_rows.len();
        let mut mod_rows = std_rows.clone();
        for i in 0..n {
            mod_rows[i].a = if i == 0 { 0.0 } else { std_rows[i - 1].a };
            mod_rows[i].alpha = if i == 0 { 0.0 } else { std_rows[i - 1].alpha };
        }
        let last = &std_rows[n - 1];
        let tool = translation(last.a, 0.0, 0.0) * rot_x(last.alpha);
        let a = dh::from_dh("s", Convention::Standard, &std_rows, &[], Transform::identity(), Transform::identity()).unwrap();
        let b = dh::from_dh("m", Convention::Modified, &mod_rows, &[], Transform::identity(), tool).unwrap();
        let (ta, tb) = (fk(&a, &q).unwrap(), fk(&b, &q).unwrap());
        prop_assert!((ta.to_homogeneous() - tb.to_homogeneous()).abs().max() < 1e-12);
    }

    /// A prismatic joint moves the tool along its world axis by exactly its value.
    #[test]
    fn prismatic_joint_moves_tool_along_its_axis(q in common::config_within_limits(&robots::laparoscopic()), dq in -0.1f64..0.1) {
        let model = robots::laparoscopic();
        let frames = fk_frames(&model, &q).unwrap();
        let axis = frames[1].rotation * model.joints()[0].axis.into_inner();
        let mut q2 = q.clone();
        q2[0] += dq;
        let (t1, t2) = (fk(&model, &q).unwrap(), fk(&model, &q2).unwrap());
        let moved = t2.translation.vector - t1.translation.vector;
        prop_assert!((moved - axis * dq).norm() < 1e-12);
        prop_assert!(rotation_angle(t1.rotation.matrix(), t2.rotation.matrix()) < 1e-12);
    }

    /// The FK (its joint steps and final flange/tool step written out)
    /// equals the model's defining product
    /// `base * (origin_1 * motion_1) * ... * flange * tool`, formed with
    /// nalgebra's general products, to 1e-12 on every built-in robot with a
    /// moved base and tool; the last of `fk_frames` is the frame it starts
    /// the flange from.
    #[test]
    fn fk_equals_the_defining_product((model, q) in common::robot_and_config()) {
        let base = translation(0.3, -0.1, 0.2) * rot_x(-0.7);
        let tool = translation(0.02, 0.01, 0.1) * rot_x(0.5);
        for m in [model.clone(), model.with_base(base).with_tool(tool)] {
            let mut product = *m.base();
            for joint in m.joints() {
                product = product * joint.origin * joint.motion(joint.value(&q));
            }
            let frames = fk_frames(&m, &q).unwrap();
            let last = frames.last().unwrap();
            prop_assert!((last.to_homogeneous() - product.to_homogeneous()).abs().max() < 1e-12);
            let expected = product * m.flange() * m.tool();
            let got = fk(&m, &q).unwrap();
            let diff = (got.to_homogeneous() - expected.to_homogeneous()).abs().max();
            prop_assert!(diff < 1e-12, "{}: {diff:e}", m.name());
        }
    }

    /// Base and tool transforms compose on either side of the chain.
    #[test]
    fn base_and_tool_compose((model, q) in common::robot_and_config()) {
        let base = translation(0.1, -0.2, 0.3) * rot_x(0.4);
        let tool = translation(0.0, 0.0, 0.05) * rot_x(-0.2);
        let moved = model.with_base(base).with_tool(tool);
        let expected = base * fk(&model, &q).unwrap() * tool;
        let got = fk(&moved, &q).unwrap();
        prop_assert!((got.to_homogeneous() - expected.to_homogeneous()).abs().max() < 1e-12);
    }
}

#[test]
fn fk_rejects_bad_q() {
    let wam = robots::wam();
    assert!(matches!(
        fk(&wam, &[0.0; 6]),
        Err(Error::WrongLength {
            expected: 7,
            got: 6,
            ..
        })
    ));
    let mut q = [0.0; 7];
    q[3] = f64::NAN;
    match fk(&wam, &q) {
        Err(Error::NonFinite { what, .. }) => assert_eq!(what, "q[3]"),
        other => panic!("expected NonFinite, got {other:?}"),
    }
    q[3] = f64::INFINITY;
    assert!(matches!(fk_frames(&wam, &q), Err(Error::NonFinite { .. })));
}
