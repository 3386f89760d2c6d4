//! Helpers of the MJCF import tests: importing small documents written in
//! the tests, comparing poses, and a reference forward kinematics written
//! the way MuJoCo's `mj_kinematics` computes it (unit quaternions, body by
//! body), independent of the crate's rotation-matrix chain.

#![allow(dead_code)]

use std::fs;
use std::path::PathBuf;

use nalgebra::{Quaternion, Rotation3, Unit, UnitQuaternion, Vector3};
use smoothik::model::mjcf::{self, MjcfImport, MjcfOptions};
use smoothik::{Error, Transform};

/// Imports `xml` from the world (or `base`) to `tip`.
pub fn import(xml: &str, base: Option<&str>, tip: Option<&str>) -> MjcfImport {
    mjcf::import_mjcf_str(xml, &MjcfOptions::chain(base, tip))
        .unwrap_or_else(|e| panic!("the document imports: {e}"))
}

/// The error of importing `xml` from the world (or `base`) to `tip`.
pub fn error(xml: &str, base: Option<&str>, tip: Option<&str>) -> Error {
    match mjcf::import_mjcf_str(xml, &MjcfOptions::chain(base, tip)) {
        Ok(_) => panic!("the document must not import"),
        Err(e) => e,
    }
}

/// The error's message.
pub fn message(xml: &str, base: Option<&str>, tip: Option<&str>) -> String {
    error(xml, base, tip).to_string()
}

/// Largest entry of `|a - b|` over the 4x4 matrices.
pub fn pose_error(a: &Transform, b: &Transform) -> f64 {
    (a.to_homogeneous() - b.to_homogeneous()).abs().max()
}

/// A pose from a position and a MuJoCo quaternion `w x y z` (normalised).
pub fn pose(pos: [f64; 3], quat: [f64; 4]) -> Transform {
    let q = UnitQuaternion::new_normalize(Quaternion::new(quat[0], quat[1], quat[2], quat[3]));
    Transform::from_parts(pos.into(), q.to_rotation_matrix())
}

/// The rotation by `angle` \[rad\] about `axis` (normalised).
pub fn axis_angle(axis: Vector3<f64>, angle: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Unit::new_normalize(axis), angle)
}

/// A MuJoCo joint of the reference FK.
#[derive(Debug, Clone, Copy)]
pub enum RefJoint {
    /// Hinge with anchor and axis in the body frame, and `ref`.
    Hinge {
        pos: [f64; 3],
        axis: [f64; 3],
        reference: f64,
    },
    /// Slide along an axis, with `ref`.
    Slide { axis: [f64; 3], reference: f64 },
}

/// A body of the reference FK: its pose in the parent and its joints.
#[derive(Debug, Clone)]
pub struct RefBody {
    /// `pos` in the parent frame.
    pub pos: [f64; 3],
    /// `quat` (w x y z) in the parent frame.
    pub quat: [f64; 4],
    /// Its joints, in order.
    pub joints: Vec<RefJoint>,
}

/// MuJoCo's `mj_kinematics` along a chain of bodies from the world: each
/// body at `xpos + xquat * pos`, `xquat * quat`, then each joint as MuJoCo
/// applies it (hinge: rotate about the world anchor; slide: translate along
/// the world axis), with qpos values from `q` in joint order.
pub fn reference_fk(bodies: &[RefBody], q: &[f64]) -> Transform {
    let mut xpos = Vector3::zeros();
    let mut xquat = UnitQuaternion::identity();
    let mut k = 0;
    for body in bodies {
        let quat = UnitQuaternion::new_normalize(Quaternion::new(
            body.quat[0],
            body.quat[1],
            body.quat[2],
            body.quat[3],
        ));
        xpos += xquat * Vector3::from(body.pos);
        xquat *= quat;
        for joint in &body.joints {
            match *joint {
                RefJoint::Hinge {
                    pos,
                    axis,
                    reference,
                } => {
                    let anchor = xpos + xquat * Vector3::from(pos);
                    let axis = nalgebra::Unit::new_normalize(Vector3::from(axis));
                    xquat *= UnitQuaternion::from_axis_angle(&axis, q[k] - reference);
                    xpos = anchor - xquat * Vector3::from(pos);
                }
                RefJoint::Slide { axis, reference } => {
                    let axis = Vector3::from(axis).normalize();
                    xpos += xquat * axis * (q[k] - reference);
                }
            }
            k += 1;
        }
    }
    Transform::from_parts(xpos.into(), xquat.to_rotation_matrix())
}

/// A fresh folder for one test's files (removed by [`Folder::drop`]).
pub struct Folder(pub PathBuf);

impl Folder {
    pub fn new(test: &str) -> Folder {
        let dir = std::env::temp_dir().join(format!("smoothik-mjcf-{}-{test}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        Folder(dir)
    }

    /// Writes `text` to `name` (folders created) and returns its path.
    pub fn write(&self, name: &str, text: &str) -> PathBuf {
        let path = self.0.join(name);
        fs::create_dir_all(path.parent().unwrap()).unwrap();
        fs::write(&path, text).unwrap();
        path
    }
}

impl Drop for Folder {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}
