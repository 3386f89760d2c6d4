//! Goals between two goals of the same task: translation linearly, rotation
//! by slerp (pose), the planar angle along its shortest arc (planar pose).
//! These are the straight Cartesian segments that path mode follows and
//! measures its deviation from.

use crate::kinematics::task::wrap_angle;
use crate::kinematics::Goal;
use crate::model::Transform;

/// The goal at fraction `t` (0: `a`, 1: `b`) of the segment from `a` to `b`
/// (same task; `b` is returned when the tasks differ, which the callers rule out).
pub fn goal_between(a: &Goal, b: &Goal, t: f64) -> Goal {
    match (a, b) {
        (Goal::Pose(a), Goal::Pose(b)) => Goal::Pose(pose_between(a, b, t)),
        (Goal::Position(a), Goal::Position(b)) => Goal::Position(a.lerp(b, t)),
        (Goal::PlanarPosition(a), Goal::PlanarPosition(b)) => Goal::PlanarPosition(a.lerp(b, t)),
        (Goal::PlanarPose(a, pa), Goal::PlanarPose(b, pb)) => {
            Goal::PlanarPose(a.lerp(b, t), pa + t * wrap_angle(pb - pa))
        }
        _ => *b,
    }
}

/// The pose at fraction `t` of the segment from `a` to `b`: translation
/// interpolated linearly, rotation by slerp (world frame).
pub fn pose_between(a: &Transform, b: &Transform, t: f64) -> Transform {
    let p = a.translation.vector.lerp(&b.translation.vector, t);
    let r = a.rotation.slerp(&b.rotation, t);
    Transform::from_parts(p.into(), r)
}

/// The poses of a polyline of `waypoints`, each segment cut into equal
/// steps of at most `max_step` \[m\] of translation and `max_angle` \[rad\]
/// of rotation; the waypoints themselves are kept, in order. One waypoint
/// gives itself.
pub fn interpolate(waypoints: &[Transform], max_step: f64, max_angle: f64) -> Vec<Transform> {
    let mut out = Vec::new();
    for (k, b) in waypoints.iter().enumerate() {
        if k == 0 {
            out.push(*b);
            continue;
        }
        let a = &waypoints[k - 1];
        let dp = (b.translation.vector - a.translation.vector).norm();
        let dr = a.rotation.angle_to(&b.rotation);
        let steps = ((dp / max_step).ceil().max((dr / max_angle).ceil()) as usize).max(1);
        for s in 1..=steps {
            out.push(pose_between(a, b, s as f64 / steps as f64));
        }
    }
    out
}
