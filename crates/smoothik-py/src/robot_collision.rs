//! The robot's collision queries: `robot.collision`, `with_collision`,
//! `in_collision`, `distance`, `contacts`, the batches (GIL released,
//! rayon) and `certify_edge`. A robot keeps its compiled checker for the
//! last scene it saw (recompiled when the scene changes) and spare
//! workspaces, so a single query costs no allocation.

use std::sync::{Arc, Mutex};

use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use smoothik::collision::mesh_hook::MeshOptions;
use smoothik::collision::urdf::collision_from_urdf;
use smoothik::collision::{Checker, CollisionModel, CollisionWorkspace, EdgeCheck, PairContact};
use smoothik::model::urdf::{self, import_urdf_links, LinkOptions, UrdfOptions};
use smoothik::solve::CollisionCheck;
use smoothik::Error;

use crate::collision::{PyCollisionModel, PyScene};
use crate::convert::{self, ArrayLike};
use crate::errors::IntoPyResult;
use crate::robot::Robot;

/// A robot's compiled checkers: one without a scene, one for the last
/// scene (by its id and generation), and spare workspaces.
#[derive(Default)]
pub struct CheckerCache {
    state: Mutex<CacheState>,
}

#[derive(Default)]
struct CacheState {
    bare: Option<Arc<Checker>>,
    scene: Option<(u64, u64, Arc<Checker>)>,
    spare: Vec<CollisionWorkspace>,
}

/// The collision model of a URDF, with the warnings beyond the first
/// `known` (those of the kinematic import, already reported); a collision
/// element that cannot be read becomes a warning, never an error.
pub fn urdf_collision(
    source: &str,
    options: &UrdfOptions,
    joint_values: Vec<(String, f64)>,
    meshes: &MeshOptions,
    known: usize,
) -> (Option<Arc<CollisionModel>>, Vec<String>) {
    let read = || -> smoothik::Result<(Option<CollisionModel>, Vec<String>)> {
        let text = urdf::urdf_text(source)?;
        if !text.contains("<collision") {
            return Ok((None, Vec::new()));
        }
        let links = import_urdf_links(&text, options, &LinkOptions { joint_values })?;
        let mut warnings = links.import.warnings.clone();
        let model = collision_from_urdf(&links, meshes, &mut warnings)?;
        Ok((model, warnings.split_off(known.min(warnings.len()))))
    };
    match read() {
        Ok((model, warnings)) => (model.map(Arc::new), warnings),
        Err(e) => (
            None,
            vec![format!(
                "collision geometry not read ({e}); robot.collision is None"
            )],
        ),
    }
}

/// `(distance, (name, name), gradient)` of the nearest pair, with its
/// witness points and normal (world frame, [m]).
#[pyclass(frozen, module = "smoothik._core", name = "Distance")]
pub struct PyDistance {
    /// Least signed distance [m] (> 0 apart, < 0 overlapping; inf when nothing is checked).
    #[pyo3(get)]
    distance: f64,
    /// The nearest pair's names: (link, link or scene object); None when nothing is checked.
    #[pyo3(get)]
    pair: Option<(String, String)>,
    gradient: Vec<f64>,
    witness: Option<([f64; 3], [f64; 3], [f64; 3])>,
}

#[pymethods]
impl PyDistance {
    /// d distance / d q, shape (n,) [m/rad or 1].
    #[getter]
    fn gradient<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::array1(py, &self.gradient)
    }
    /// Witness point on the link, (3,) world [m]; None when nothing is checked.
    #[getter]
    fn point_a<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.witness.map(|w| convert::array1(py, &w.0))
    }
    /// Witness point on the other link or object, (3,) world [m].
    #[getter]
    fn point_b<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.witness.map(|w| convert::array1(py, &w.1))
    }
    /// Unit normal from b to a, (3,).
    #[getter]
    fn normal<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.witness.map(|w| convert::array1(py, &w.2))
    }
    /// Unpacks as `distance, pair, gradient = robot.distance(q)`.
    fn __iter__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyIterator>> {
        let t = (self.distance, self.pair.clone(), self.gradient(py)).into_pyobject(py)?;
        t.try_iter()
    }
    fn __repr__(&self) -> String {
        format!("Distance({:.6} m, {:?})", self.distance, self.pair)
    }
}

fn point3(p: &nalgebra::Point3<f64>) -> [f64; 3] {
    [p.x, p.y, p.z]
}

impl Robot {
    pub(crate) fn collision_model(&self) -> PyResult<&Arc<CollisionModel>> {
        self.collision
            .as_ref()
            .ok_or_else(|| Error::CollisionModelMismatch {
                robot: self.model.name().into(),
                reason: "the robot has no collision model (robot.collision is None): give one \
                         with robot.with_collision(model)"
                    .into(),
            })
            .py()
    }

    /// The compiled checker for `scene` (cached), and a workspace.
    fn checker(&self, scene: Option<&PyScene>) -> PyResult<(Arc<Checker>, CollisionWorkspace)> {
        let collision = self.collision_model()?;
        let mut state = self.checkers.state.lock().map_err(|_| poisoned())?;
        let bare = match &state.bare {
            Some(c) => c.clone(),
            None => {
                let c = Arc::new(Checker::new(&self.model, collision, None).py()?);
                state.bare = Some(c.clone());
                c
            }
        };
        let checker = match scene {
            None => bare,
            Some(s) => match &state.scene {
                Some((uid, generation, c))
                    if *uid == s.uid && *generation == s.scene.generation() =>
                {
                    c.clone()
                }
                _ => {
                    let c = Arc::new(bare.with_scene(Some(&s.scene)));
                    state.scene = Some((s.uid, s.scene.generation(), c.clone()));
                    c
                }
            },
        };
        let ws = state.spare.pop().unwrap_or_else(|| checker.workspace());
        Ok((checker, ws))
    }

    /// The collision check of a solve (`scene=`, `self_collision=`,
    /// `margin=` of `ik`, `ik_batch`, `ik_trajectory`, `analytic.solve`),
    /// by issue 29's rule: `self_collision` None is on whenever the robot
    /// has a collision model (scene or not; the built-ins all have one);
    /// None when nothing is to be checked (no scene and self-collision off
    /// or no model). The robot's cached checker is shared (no copy, no
    /// compilation per call); only self-collision off with a scene
    /// compiles a checker of its own.
    ///
    /// Errors: a margin that is not finite; a scene or self_collision=True
    /// on a robot without a collision model (CollisionModelMismatchError).
    pub(crate) fn solve_check(
        &self,
        scene: Option<&PyScene>,
        self_collision: Option<bool>,
        margin: f64,
    ) -> PyResult<Option<CollisionCheck>> {
        let self_on = self_collision.unwrap_or(self.collision.is_some());
        if scene.is_none() && !self_on {
            if !margin.is_finite() {
                // The same refusal as with checks.
                return Err(CollisionCheck::margin_error(margin)).py();
            }
            return Ok(None);
        }
        let collision = self.collision_model()?;
        if !self_on {
            let scene = scene.map(|s| &s.scene);
            return CollisionCheck::build(&self.model, collision, scene, false, margin).py();
        }
        let (checker, ws) = self.checker(scene)?;
        self.give_back(ws);
        CollisionCheck::new(checker, margin).map(Some).py()
    }

    fn give_back(&self, ws: CollisionWorkspace) {
        if let Ok(mut state) = self.checkers.state.lock() {
            if state.spare.len() < 8 {
                state.spare.push(ws);
            }
        }
    }
}

fn poisoned() -> PyErr {
    pyo3::exceptions::PyRuntimeError::new_err("the collision cache was poisoned by a panic")
}

/// The rows of an (N, n) array, checked.
fn rows(what: &str, a: &ArrayLike<'_>, n: usize) -> PyResult<Vec<f64>> {
    if a.ndim() != 2 || a.shape()[1] != n {
        return Err(Error::WrongShape {
            what: what.into(),
            expected: format!("(N, {n})"),
            got: format!("{:?}", a.shape()),
        })
        .py();
    }
    Ok(a.as_array().iter().copied().collect())
}

#[pymethods]
impl Robot {
    /// The robot's CollisionModel (links, proxies, ACM), or None.
    #[getter]
    fn collision(&self) -> Option<PyCollisionModel> {
        self.collision
            .as_ref()
            .map(|m| PyCollisionModel { model: m.clone() })
    }

    /// A copy of the robot with `model` as its collision model (None for
    /// none). Errors: CollisionModelMismatchError when it was made for
    /// another number of kinematic frames.
    fn with_collision(&self, model: Option<PyRef<'_, PyCollisionModel>>) -> PyResult<Robot> {
        let collision = match model {
            Some(m) => {
                m.model.check_fits(&self.model).py()?;
                Some(m.model.clone())
            }
            None => None,
        };
        Ok(Robot::with_parts((*self.model).clone(), collision))
    }

    /// Whether the robot at q (n,) collides with itself or `scene`: some
    /// checked pair (not disabled by the ACM or allowed by the scene) is
    /// closer than `margin` [m]. Errors: no collision model, a bad q.
    #[pyo3(signature = (q, scene=None, margin=0.0))]
    fn in_collision(
        &self,
        q: ArrayLike<'_>,
        scene: Option<PyRef<'_, PyScene>>,
        margin: f64,
    ) -> PyResult<bool> {
        let q = self.q_of(&q)?;
        let (checker, mut ws) = self.checker(scene.as_deref())?;
        let hit = checker.in_collision(&mut ws, &q, margin).py();
        self.give_back(ws);
        hit
    }

    /// The least signed distance at q (n,) over every checked pair, the
    /// pair's names, and its gradient (n,): a Distance, which unpacks as
    /// `distance, pair, gradient`.
    #[pyo3(signature = (q, scene=None))]
    fn distance(
        &self,
        q: ArrayLike<'_>,
        scene: Option<PyRef<'_, PyScene>>,
    ) -> PyResult<PyDistance> {
        let q = self.q_of(&q)?;
        let (checker, mut ws) = self.checker(scene.as_deref())?;
        let nearest = checker.distance(&mut ws, &q);
        let out = nearest.map(|n| distance_of(&checker, n, ws.gradient.clone()));
        self.give_back(ws);
        out.py()
    }

    /// Every checked pair closer than `influence` [m] at q: a list of
    /// (distance, (name, name), gradient (n,)) Distance objects, nearest first.
    #[pyo3(signature = (q, scene=None, influence=0.05))]
    fn contacts(
        &self,
        q: ArrayLike<'_>,
        scene: Option<PyRef<'_, PyScene>>,
        influence: f64,
    ) -> PyResult<Vec<PyDistance>> {
        let q = self.q_of(&q)?;
        let (checker, mut ws) = self.checker(scene.as_deref())?;
        let mut pairs = Vec::new();
        let result = checker.contacts(&mut ws, &q, influence, &mut pairs).py();
        let mut out = Vec::new();
        if result.is_ok() {
            pairs.sort_by(|a, b| a.contact.distance.total_cmp(&b.contact.distance));
            for p in &pairs {
                let mut g = vec![0.0; q.len()];
                checker.contact_gradient(&ws, p, &mut g).py()?;
                out.push(distance_of(&checker, Some(*p), g));
            }
        }
        self.give_back(ws);
        result.map(|_| out)
    }

    /// in_collision for each row of Q (N, n), in parallel with the GIL
    /// released; bases: optional (N, 4, 4) world poses of the robot's root
    /// per row. Returns a bool array (N,).
    #[pyo3(signature = (Q, scene=None, margin=0.0, bases=None))]
    #[allow(non_snake_case)]
    fn in_collision_batch<'py>(
        &self,
        py: Python<'py>,
        Q: ArrayLike<'_>,
        scene: Option<PyRef<'_, PyScene>>,
        margin: f64,
        bases: Option<ArrayLike<'_>>,
    ) -> PyResult<Bound<'py, PyArray1<bool>>> {
        let qs = rows("Q", &Q, self.model.dof())?;
        let bases = bases_of(bases)?;
        let (checker, ws) = self.checker(scene.as_deref())?;
        self.give_back(ws);
        let mut out = vec![false; qs.len() / self.model.dof().max(1)];
        py.detach(|| checker.in_collision_batch(&qs, &bases, margin, &mut out))
            .py()?;
        Ok(PyArray1::from_vec(py, out))
    }

    /// distance for each row of Q (N, n), in parallel with the GIL
    /// released: (distances (N,), gradients (N, n)); bases as in_collision_batch.
    #[pyo3(signature = (Q, scene=None, bases=None))]
    #[allow(non_snake_case, clippy::type_complexity)]
    fn distance_batch<'py>(
        &self,
        py: Python<'py>,
        Q: ArrayLike<'_>,
        scene: Option<PyRef<'_, PyScene>>,
        bases: Option<ArrayLike<'_>>,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray2<f64>>)> {
        let dof = self.model.dof();
        let qs = rows("Q", &Q, dof)?;
        let bases = bases_of(bases)?;
        let (checker, ws) = self.checker(scene.as_deref())?;
        self.give_back(ws);
        let n = qs.len() / dof.max(1);
        let mut d = vec![0.0; n];
        let mut g = vec![0.0; n * dof];
        py.detach(|| checker.distance_batch(&qs, &bases, &mut d, &mut g))
            .py()?;
        Ok((
            PyArray1::from_vec(py, d),
            convert::array2(py, n, dof, |r, c| g[r * dof + c]),
        ))
    }

    /// Certifies the joint-space segment q0 -> q1 collision-free with
    /// clearance `margin` [m] by a swept-displacement bound, halving it at
    /// most max_depth times: ("certified", pieces), ("colliding", s) or
    /// ("uncertified", s), with s in [0, 1] along the segment.
    #[pyo3(signature = (q0, q1, scene=None, margin=0.0, max_depth=12))]
    fn certify_edge(
        &self,
        q0: ArrayLike<'_>,
        q1: ArrayLike<'_>,
        scene: Option<PyRef<'_, PyScene>>,
        margin: f64,
        max_depth: u32,
    ) -> PyResult<(String, f64)> {
        let (a, b) = (self.q_of(&q0)?, self.q_of(&q1)?);
        let (checker, mut ws) = self.checker(scene.as_deref())?;
        let verdict = checker.certify_edge(&mut ws, &a, &b, margin, max_depth);
        self.give_back(ws);
        Ok(match verdict.py()? {
            EdgeCheck::Certified { pieces } => ("certified".into(), pieces as f64),
            EdgeCheck::Colliding { at } => ("colliding".into(), at),
            EdgeCheck::Uncertified { at } => ("uncertified".into(), at),
        })
    }
}

impl Robot {
    fn q_of(&self, q: &ArrayLike<'_>) -> PyResult<Vec<f64>> {
        convert::config("q", q, self.model.dof())
    }
}

pub(crate) fn bases_of(bases: Option<ArrayLike<'_>>) -> PyResult<Vec<smoothik::Transform>> {
    let Some(b) = bases else {
        return Ok(Vec::new());
    };
    if b.ndim() != 3 || b.shape()[1] != 4 || b.shape()[2] != 4 {
        return Err(Error::WrongShape {
            what: "bases".into(),
            expected: "(N, 4, 4)".into(),
            got: format!("{:?}", b.shape()),
        })
        .py();
    }
    let view = b.as_array();
    (0..b.shape()[0])
        .map(|i| {
            let m = nalgebra::Matrix4::from_fn(|r, c| view[[i, r, c]]);
            smoothik::model::transform_from_matrix(&format!("bases[{i}]"), &m).py()
        })
        .collect()
}

fn distance_of(checker: &Checker, nearest: Option<PairContact>, gradient: Vec<f64>) -> PyDistance {
    match nearest {
        None => PyDistance {
            distance: f64::INFINITY,
            pair: None,
            gradient,
            witness: None,
        },
        Some(p) => PyDistance {
            distance: p.contact.distance,
            pair: Some((
                checker
                    .name(smoothik::collision::PairEnd::Link(p.link))
                    .to_string(),
                checker.name(p.other).to_string(),
            )),
            gradient,
            witness: Some((
                point3(&p.contact.point_a),
                point3(&p.contact.point_b),
                [p.contact.normal.x, p.contact.normal.y, p.contact.normal.z],
            )),
        },
    }
}

/// Adds the result class to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyDistance>()?;
    Ok(())
}
