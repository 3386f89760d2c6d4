//! [`to_urdf`]: a [`Model`] written as a URDF document.

use std::collections::HashSet;
use std::fmt::Write;

use nalgebra::{Matrix3, Rotation3, Vector3};

use crate::model::{Joint, JointKind, Model, Transform};

/// Writes `model` as a URDF document whose import with the default base and
/// tip has the same forward kinematics, Jacobian, variables and limits.
///
/// Layout: links `world`, `base_link`, `link1` ... `linkN`, `flange` and
/// `tool`, joined by a fixed joint `base_joint` (the model's base transform),
/// the model's joints (by their names, made unique with a `_2`, `_3` ...
/// suffix where needed, `jointI` when empty), and fixed joints `flange_joint`
/// and `tool_joint` (the flange and tool transforms). Each joint's constant
/// offset is folded into its origin (a rotation about, or a translation along,
/// its axis), so that the URDF joint value equals the model variable.
///
/// Joint types: bounded revolute variables are `revolute` joints with their
/// limits, unbounded ones `continuous`; bounded prismatic variables are
/// `prismatic` joints with limits, unbounded ones `prismatic` with a bare
/// `<limit>` in a document marked `version="1.2"` (where omitted bounds mean
/// infinity). A joint that follows another variable is written as a
/// `<mimic>` of that variable's joint, with limits mapped from the leader's.
/// `velocity` is the variable's speed limit ([`Model::velocity_limits`],
/// times `|multiplier|` for a mimic joint), 0 (URDF for "not given") where
/// it has none; `effort` is 0: the model has no dynamics.
/// Lengths in metres, angles in radians, numbers in Rust's shortest
/// round-trip notation.
pub fn to_urdf(model: &Model) -> String {
    let names = joint_names(model);
    let owners = variable_owners(model);
    let needs_1_2 = model.joints().iter().enumerate().any(|(i, j)| {
        j.kind == JointKind::Prismatic && mapped_limits(model, j, owners[j.variable] == i).is_none()
    });
    let mut out = String::new();
    let version = if needs_1_2 { " version=\"1.2\"" } else { "" };
    let _ = writeln!(out, "<?xml version=\"1.0\"?>");
    let _ = writeln!(out, "<robot name=\"{}\"{version}>", escape(model.name()));
    let _ = writeln!(out, "  <link name=\"world\"/>");
    let _ = writeln!(out, "  <link name=\"base_link\"/>");
    fixed_joint(&mut out, &names.base, "world", "base_link", model.base());
    let mut parent = "base_link".to_string();
    for (i, joint) in model.joints().iter().enumerate() {
        let child = format!("link{}", i + 1);
        let _ = writeln!(out, "  <link name=\"{child}\"/>");
        let leader = owners[joint.variable];
        let spec = ExportedJoint {
            name: &names.joints[i],
            parent: &parent,
            child: &child,
            leader: (leader != i).then(|| names.joints[leader].as_str()),
        };
        moving_joint(&mut out, model, joint, &spec);
        parent = child;
    }
    let _ = writeln!(out, "  <link name=\"flange\"/>");
    fixed_joint(&mut out, &names.flange, &parent, "flange", model.flange());
    let _ = writeln!(out, "  <link name=\"tool\"/>");
    fixed_joint(&mut out, &names.tool, "flange", "tool", model.tool());
    let _ = writeln!(out, "</robot>");
    out
}

/// Unique joint names of the exported document.
struct JointNames {
    joints: Vec<String>,
    base: String,
    flange: String,
    tool: String,
}

fn joint_names(model: &Model) -> JointNames {
    let mut taken = HashSet::new();
    let mut unique = |wanted: String| {
        let mut name = wanted.clone();
        let mut k = 2;
        while !taken.insert(name.clone()) {
            name = format!("{wanted}_{k}");
            k += 1;
        }
        name
    };
    let joints = model
        .joints()
        .iter()
        .enumerate()
        .map(|(i, j)| match j.name.as_str() {
            "" => unique(format!("joint{}", i + 1)),
            name => unique(name.to_string()),
        })
        .collect();
    JointNames {
        joints,
        base: unique("base_joint".into()),
        flange: unique("flange_joint".into()),
        tool: unique("tool_joint".into()),
    }
}

/// For each variable, the joint that owns it: the joint of the variable's
/// name with multiplier 1 (the model's non-mimic joint), else the first
/// joint with multiplier 1 on that variable.
fn variable_owners(model: &Model) -> Vec<usize> {
    let joints = model.joints();
    model
        .variables()
        .iter()
        .enumerate()
        .map(|(v, var)| {
            let on_v = |j: &&Joint| j.variable == v && j.multiplier == 1.0;
            let by_name = joints.iter().position(|j| on_v(&j) && j.name == var.name);
            by_name
                .or_else(|| joints.iter().position(|j| on_v(&j)))
                .or_else(|| joints.iter().position(|j| j.variable == v))
                .unwrap_or(0)
        })
        .collect()
}

/// Where a moving joint sits in the exported tree.
struct ExportedJoint<'a> {
    name: &'a str,
    parent: &'a str,
    child: &'a str,
    /// Name of the joint it mimics, `None` for the owner of its variable.
    leader: Option<&'a str>,
}

fn moving_joint(out: &mut String, model: &Model, joint: &Joint, spec: &ExportedJoint<'_>) {
    let limits = mapped_limits(model, joint, spec.leader.is_none());
    let kind = match (joint.kind, limits) {
        (JointKind::Revolute, Some(_)) => "revolute",
        (JointKind::Revolute, None) => "continuous",
        (JointKind::Prismatic, _) => "prismatic",
    };
    // The owner's value is q + offset: fold the offset into the origin.
    let origin = match spec.leader {
        None => joint.origin * joint.motion(joint.offset),
        Some(_) => joint.origin,
    };
    let _ = writeln!(
        out,
        "  <joint name=\"{}\" type=\"{kind}\">",
        escape(spec.name)
    );
    let _ = writeln!(out, "    <parent link=\"{}\"/>", spec.parent);
    let _ = writeln!(out, "    <child link=\"{}\"/>", spec.child);
    write_origin(out, &origin);
    let _ = writeln!(
        out,
        "    <axis xyz=\"{}\"/>",
        triple(&joint.axis.into_inner())
    );
    let speed = model.variables()[joint.variable]
        .velocity
        .map_or(0.0, |v| v * joint.multiplier.abs());
    match (limits, joint.kind) {
        (Some((lo, hi)), _) => {
            let _ = writeln!(
                out,
                "    <limit lower=\"{lo:?}\" upper=\"{hi:?}\" effort=\"0\" velocity=\"{speed:?}\"/>"
            );
        }
        (None, JointKind::Prismatic) => {
            let _ = writeln!(out, "    <limit effort=\"0\" velocity=\"{speed:?}\"/>");
        }
        (None, JointKind::Revolute) if speed > 0.0 => {
            let _ = writeln!(out, "    <limit effort=\"0\" velocity=\"{speed:?}\"/>");
        }
        (None, JointKind::Revolute) => {}
    }
    if let Some(leader) = spec.leader {
        let _ = writeln!(
            out,
            "    <mimic joint=\"{}\" multiplier=\"{:?}\" offset=\"{:?}\"/>",
            escape(leader),
            joint.multiplier,
            joint.offset
        );
    }
    let _ = writeln!(out, "  </joint>");
}

/// Limits of the joint's URDF value: the variable's limits, mapped through
/// `multiplier * q + offset` for a mimic joint; `None` when unbounded or
/// when the mapping collapses the range.
fn mapped_limits(model: &Model, joint: &Joint, owns: bool) -> Option<(f64, f64)> {
    let var = model.variables().get(joint.variable)?;
    if !var.is_bounded() {
        return None;
    }
    if owns {
        return Some((var.lower, var.upper));
    }
    let a = joint.multiplier * var.lower + joint.offset;
    let b = joint.multiplier * var.upper + joint.offset;
    let (lo, hi) = (a.min(b), a.max(b));
    (lo < hi && lo.is_finite() && hi.is_finite()).then_some((lo, hi))
}

fn fixed_joint(out: &mut String, name: &str, parent: &str, child: &str, t: &Transform) {
    let _ = writeln!(out, "  <joint name=\"{}\" type=\"fixed\">", escape(name));
    let _ = writeln!(out, "    <parent link=\"{parent}\"/>");
    let _ = writeln!(out, "    <child link=\"{child}\"/>");
    write_origin(out, t);
    let _ = writeln!(out, "  </joint>");
}

fn write_origin(out: &mut String, t: &Transform) {
    let [r, p, y] = rpy_of(&t.rotation);
    let _ = writeln!(
        out,
        "    <origin xyz=\"{}\" rpy=\"{r:?} {p:?} {y:?}\"/>",
        triple(&t.translation.vector)
    );
}

fn triple(v: &Vector3<f64>) -> String {
    format!("{:?} {:?} {:?}", v.x, v.y, v.z)
}

/// Roll, pitch, yaw with `R = Rz(yaw) Ry(pitch) Rx(roll)` (URDF convention).
///
/// Yaw is read first; pitch and roll are then read from the rotation with
/// the yaw (and then the pitch) removed, from entries of order one, so that
/// the angles rebuild `R` to rounding even next to the gimbal lock
/// (`pitch = ±pi/2`, where yaw is set to 0).
pub(super) fn rpy_of(r: &Rotation3<f64>) -> [f64; 3] {
    let m = r.matrix();
    let yaw = if m[(1, 0)].hypot(m[(0, 0)]) < 1e-12 {
        0.0
    } else {
        m[(1, 0)].atan2(m[(0, 0)])
    };
    let no_yaw: Matrix3<f64> = rot_z_matrix(-yaw) * m;
    let pitch = (-no_yaw[(2, 0)]).atan2(no_yaw[(0, 0)]);
    let no_pitch: Matrix3<f64> = rot_y_matrix(-pitch) * no_yaw;
    let roll = no_pitch[(2, 1)].atan2(no_pitch[(1, 1)]);
    [roll, pitch, yaw]
}

fn rot_z_matrix(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

fn rot_y_matrix(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

/// Escapes text for an XML attribute; characters XML 1.0 cannot hold become `_`.
fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\t' => out.push_str("&#9;"),
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            c if (c as u32) < 0x20 || c == '\u{fffe}' || c == '\u{ffff}' => out.push('_'),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::transform::rpy;

    #[test]
    fn rpy_rebuilds_rotations_next_to_the_gimbal_lock() {
        let half_pi = std::f64::consts::FRAC_PI_2;
        let pitches = [0.0, 0.3, half_pi - 1e-7, half_pi, -half_pi, -half_pi + 1e-9];
        for &pitch in &pitches {
            for &(roll, yaw) in &[(0.0, 0.0), (0.4, -1.2), (3.0, 2.5), (-2.0, 0.1)] {
                let r = rpy(roll, pitch, yaw);
                let [a, b, c] = rpy_of(&r);
                let back = rpy(a, b, c);
                let err = (back.matrix() - r.matrix()).abs().max();
                assert!(err < 1e-14, "pitch {pitch}: error {err:e}");
            }
        }
    }

    #[test]
    fn escape_keeps_attributes_well_formed() {
        assert_eq!(escape("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&apos;");
        assert_eq!(escape("x\u{1}y"), "x_y");
    }
}
