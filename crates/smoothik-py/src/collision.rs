//! `smoothik.collision`: `Scene` and `CollisionModel` (the shape classes
//! are in `collision_shapes.rs`).

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

use nalgebra::Point3;
use numpy::PyArray2;
use pyo3::prelude::*;
use smoothik::collision::acm_sample::{sample_acm, SampleOptions};
use smoothik::collision::io::{self, acm_file, curobo_world, moveit_scene, spheres};
use smoothik::collision::{CollisionModel, Geometry, Proxy, Scene};
use smoothik::{Error, Transform};

use crate::collision_shapes::{geometry_of, shape_object};
use crate::convert::{self, ArrayLike};
use crate::errors::IntoPyResult;
use crate::robot::Robot;

/// Scene ids, so that a robot's cached checker knows its scene.
static NEXT_SCENE: AtomicU64 = AtomicU64::new(1);

/// The world a robot moves in: named objects (shapes or point clouds) at
/// (4, 4) poses in the world frame, and the pairs of names (link-link or
/// link-object) the scene allows to touch (`allowed`). Every query
/// honours the robot's ACM and `allowed` together.
#[pyclass(module = "smoothik._core", name = "Scene")]
pub struct PyScene {
    pub(crate) scene: Scene,
    pub(crate) uid: u64,
}

impl PyScene {
    fn wrap(scene: Scene) -> PyScene {
        PyScene {
            scene,
            uid: NEXT_SCENE.fetch_add(1, Ordering::Relaxed),
        }
    }
}

#[pymethods]
impl PyScene {
    /// An empty scene.
    #[new]
    fn new() -> Self {
        PyScene::wrap(Scene::new())
    }

    /// Reads a scene file (or its text): a MoveIt planning scene (a
    /// `world:` key, MotionBenchMaker's scene*.yaml) or a cuRobo world
    /// (`cuboid`, `sphere`, `capsule`, `cylinder`). Files are read up to
    /// 64 MiB. Errors: CollisionFileError, UnknownShapeTypeError,
    /// NonFiniteError, InvalidShapeError.
    #[staticmethod]
    fn from_yaml(py: Python<'_>, path: &Bound<'_, PyAny>) -> PyResult<Self> {
        let path: String = match path.extract::<std::path::PathBuf>() {
            Ok(p) => p.display().to_string(),
            Err(_) => path.extract()?,
        };
        let scene = py
            .detach(|| -> smoothik::Result<Scene> {
                let (file, text) = io::text_or_file(&path)?;
                if text.lines().any(|l| l.starts_with("world:")) {
                    moveit_scene::read_moveit_scene(&file, &text)
                } else {
                    curobo_world::read_curobo_world(&file, &text)
                }
            })
            .py()?;
        Ok(PyScene::wrap(scene))
    }

    /// The scene as cuRobo world YAML (with smoothik's keys for half-spaces,
    /// point clouds, several-shape objects and allowed pairs), read back by
    /// `from_yaml`.
    fn to_yaml(&self) -> String {
        curobo_world::write_curobo_world(&self.scene)
    }

    /// Adds object `name` (a name the scene does not hold: UnknownObjectError
    /// otherwise) of `shape` at `pose` (4, 4); pose defaults to the identity.
    #[pyo3(signature = (name, shape, pose=None))]
    fn add(
        &mut self,
        name: &str,
        shape: &Bound<'_, PyAny>,
        pose: Option<ArrayLike<'_>>,
    ) -> PyResult<()> {
        let geometry = geometry_of(shape)?;
        let pose = pose
            .map(|p| convert::transform("pose", &p))
            .transpose()?
            .unwrap_or_else(Transform::identity);
        self.scene.add(name, geometry, pose).py()
    }

    /// Moves object `name` to `pose` (4, 4); UnknownObjectError when absent.
    #[pyo3(name = "move")]
    fn move_object(&mut self, name: &str, pose: ArrayLike<'_>) -> PyResult<()> {
        let pose = convert::transform("pose", &pose)?;
        self.scene.move_object(name, pose).py()
    }

    /// Removes object `name`; UnknownObjectError when absent.
    fn remove(&mut self, name: &str) -> PyResult<()> {
        self.scene.remove(name).map(|_| ()).py()
    }

    /// The objects' names, in order.
    #[getter]
    fn names(&self) -> Vec<String> {
        self.scene.names().into_iter().map(String::from).collect()
    }

    /// The (4, 4) pose of object `name`.
    fn pose<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let object = self.object(name)?;
        Ok(convert::matrix(py, &object.pose))
    }

    /// The shape of object `name` (a shape object; for several shapes, a
    /// list of (pose (4, 4), shape); for a point cloud, its (k, 3) points).
    fn shape(&self, py: Python<'_>, name: &str) -> PyResult<Py<PyAny>> {
        let object = self.object(name)?;
        Ok(match &object.geometry {
            Geometry::Shape(s) => shape_object(py, *s)?,
            Geometry::Shapes(parts) => {
                let items: Vec<(Bound<'_, PyArray2<f64>>, Py<PyAny>)> = parts
                    .iter()
                    .map(|(p, s)| Ok((convert::matrix(py, p), shape_object(py, *s)?)))
                    .collect::<PyResult<_>>()?;
                items.into_pyobject(py)?.into_any().unbind()
            }
            Geometry::Spheres { centers, .. } => {
                convert::array2(py, centers.len(), 3, |r, c| centers[r][c])
                    .into_any()
                    .unbind()
            }
        })
    }

    /// The pairs of names allowed to touch, sorted; set it with a list of pairs.
    #[getter]
    fn get_allowed(&self) -> Vec<(String, String)> {
        self.scene.allowed().iter().cloned().collect()
    }

    #[setter]
    fn set_allowed(&mut self, pairs: Vec<(String, String)>) {
        self.scene.set_allowed_pairs(pairs);
    }

    /// Allows (allowed=True) or stops allowing the pair (a, b) of link or object names.
    #[pyo3(signature = (a, b, allowed=true))]
    fn allow(&mut self, a: &str, b: &str, allowed: bool) {
        self.scene.set_allowed(a, b, allowed);
    }

    fn __len__(&self) -> usize {
        self.scene.len()
    }

    fn __contains__(&self, name: &str) -> bool {
        self.scene.get(name).is_some()
    }

    fn __repr__(&self) -> String {
        format!(
            "Scene({} objects, {} allowed pairs)",
            self.scene.len(),
            self.scene.allowed().len()
        )
    }
}

impl PyScene {
    fn object(&self, name: &str) -> PyResult<&smoothik::collision::SceneObject> {
        self.scene
            .get(name)
            .ok_or_else(|| Error::UnknownObject {
                name: name.into(),
                reason: format!("not in the scene (objects: {:?})", self.scene.names()),
            })
            .py()
    }
}

/// A proxy as Python sees it: (kind, a (3,), b (3,), radius).
type ProxyTuple = (String, Vec<f64>, Vec<f64>, f64);

/// A robot's collision geometry: its links (each on a kinematic frame,
/// with spheres and capsules in the link frame [m]) and its
/// allowed-collision matrix.
#[pyclass(frozen, module = "smoothik._core", name = "CollisionModel")]
pub struct PyCollisionModel {
    pub(crate) model: Arc<CollisionModel>,
}

#[pymethods]
impl PyCollisionModel {
    /// Capsules of `radius` [m] along the link segments of `robot` (links
    /// link0 ... linkN), the fallback for a robot without geometry.
    #[staticmethod]
    fn from_segments(robot: &Robot, radius: f64) -> PyResult<Self> {
        let model = CollisionModel::from_segments(&robot.model, radius).py()?;
        Ok(PyCollisionModel {
            model: Arc::new(model),
        })
    }

    /// Reads a proxy YAML (path or text) for `robot`: cuRobo's
    /// collision_spheres (top level or under robot_cfg.kinematics) with
    /// self_collision_ignore, and smoothik's collision_capsules and links.
    /// Without `links` in the file, the links are those of robot.collision
    /// (or the robot's segments). Errors: CollisionFileError,
    /// UnknownLinkError, NonFiniteError, InvalidShapeError.
    #[staticmethod]
    fn from_yaml(robot: &Robot, path: &str) -> PyResult<Self> {
        let (file, text) = io::text_or_file(path).py()?;
        let structure = robot.collision.as_deref();
        let model = spheres::read_proxies(&file, &text, &robot.model, structure).py()?;
        Ok(PyCollisionModel {
            model: Arc::new(model),
        })
    }

    /// The model as proxy YAML (read back by `from_yaml`).
    fn to_yaml(&self) -> String {
        spheres::write_proxies(&self.model)
    }

    /// The link names, in order.
    #[getter]
    fn links(&self) -> Vec<String> {
        self.model.links().iter().map(|l| l.name.clone()).collect()
    }

    /// Number of proxies over all links.
    #[getter]
    fn n_proxies(&self) -> usize {
        self.model.n_proxies()
    }

    /// Whether some link keeps its exact collision geometry (its meshes as
    /// triangle meshes, its primitives): then a pair the proxies call
    /// colliding is decided on it (the proxies stay the broad phase). True
    /// by default for models imported with meshes.
    #[getter]
    fn has_exact(&self) -> bool {
        self.model.has_exact()
    }

    /// The links with exact geometry and their triangle counts (0 for a
    /// link of primitives only), in link order.
    #[getter]
    fn exact_links(&self) -> Vec<(String, usize)> {
        self.model
            .links()
            .iter()
            .enumerate()
            .filter_map(|(i, l)| Some((l.name.clone(), self.model.exact(i)?.n_triangles())))
            .collect()
    }

    /// A copy without exact geometry: every verdict is the proxies' alone
    /// (conservative: no false negatives of a cover, but its false positives).
    fn without_exact(&self) -> Self {
        PyCollisionModel {
            model: Arc::new(self.model.without_exact()),
        }
    }

    /// The proxies of link `name`, in its frame: ("sphere", center, center,
    /// radius) or ("capsule", a, b, radius) tuples, points (3,) [m].
    fn proxies(&self, name: &str) -> PyResult<Vec<ProxyTuple>> {
        let i = self.model.link_index(name).py()?;
        Ok(self.model.links()[i]
            .proxies
            .iter()
            .map(|p| {
                let (a, b) = p.ends();
                let kind = match p {
                    Proxy::Sphere { .. } => "sphere",
                    Proxy::Capsule { .. } => "capsule",
                };
                (
                    kind.to_string(),
                    a.coords.as_slice().to_vec(),
                    b.coords.as_slice().to_vec(),
                    p.radius(),
                )
            })
            .collect())
    }

    /// The kinematic frame link `name` rides on (index into `fk_frames`)
    /// and its (4, 4) offset in that frame.
    fn link_frame<'py>(
        &self,
        py: Python<'py>,
        name: &str,
    ) -> PyResult<(usize, Bound<'py, PyArray2<f64>>)> {
        let link = &self.model.links()[self.model.link_index(name).py()?];
        Ok((link.frame, convert::matrix(py, &link.offset)))
    }

    /// A copy where link `name` has `spheres`: a list of (center (3,), radius).
    fn with_spheres(&self, name: &str, spheres: Vec<(Vec<f64>, f64)>) -> PyResult<Self> {
        let proxies = spheres
            .into_iter()
            .map(|(c, radius)| {
                if c.len() != 3 {
                    return Err(Error::WrongLength {
                        what: "center".into(),
                        expected: 3,
                        got: c.len(),
                    });
                }
                Ok(Proxy::Sphere {
                    center: Point3::new(c[0], c[1], c[2]),
                    radius,
                })
            })
            .collect::<Result<Vec<_>, _>>()
            .py()?;
        let model = self.model.with_link_proxies(name, proxies).py()?;
        Ok(PyCollisionModel {
            model: Arc::new(model),
        })
    }

    /// The disabled pairs: (link, link, reason, samples, colliding) tuples.
    #[getter]
    fn acm(&self) -> Vec<(String, String, String, u32, u32)> {
        self.model
            .acm()
            .iter()
            .map(|(a, b, p)| {
                (
                    a.into(),
                    b.into(),
                    p.reason.name().into(),
                    p.samples,
                    p.colliding,
                )
            })
            .collect()
    }

    /// A copy with the ACM of a file (path or text): an SRDF (its
    /// <disable_collisions>) or smoothik's ACM YAML, added to the adjacent
    /// and rigid pairs. Errors: UnknownLinkError, CollisionFileError.
    fn with_acm(&self, path: &str) -> PyResult<Self> {
        let (file, text) = io::text_or_file(path).py()?;
        let links = self.model.link_names();
        let acm = if text.trim_start().starts_with('<') {
            acm_file::read_srdf(&file, &text, &links)
        } else {
            acm_file::read_acm(&file, &text, &links)
        }
        .py()?;
        let model = self.model.with_acm(&acm).py()?;
        Ok(PyCollisionModel {
            model: Arc::new(model),
        })
    }

    /// The ACM as smoothik's YAML (reasons and sample counts) or, with
    /// srdf=True, as an SRDF document.
    #[pyo3(signature = (srdf=false))]
    fn acm_text(&self, srdf: bool) -> String {
        if srdf {
            acm_file::write_srdf(self.model.acm(), self.model.robot())
        } else {
            acm_file::write_acm(self.model.acm(), self.model.robot())
        }
    }

    /// A copy with MoveIt's sampled ACM added: `samples` seeded random
    /// configurations of `robot` within its limits; pairs in collision in
    /// all are disabled as "Always", at the default configuration as
    /// "Default" (default=True), in none as "Never" (never=True; off by
    /// default, unsafe for unseen states). Deterministic for a seed at any
    /// thread count; runs in parallel with the GIL released.
    #[pyo3(signature = (robot, samples=10_000, seed=0, never=false, default=true, margin=0.0))]
    #[allow(clippy::too_many_arguments)]
    fn sample_acm(
        &self,
        py: Python<'_>,
        robot: &Robot,
        samples: u32,
        seed: u64,
        never: bool,
        default: bool,
        margin: f64,
    ) -> PyResult<Self> {
        let options = SampleOptions {
            samples,
            seed,
            never,
            default,
            margin,
        };
        let model = py
            .detach(|| {
                sample_acm(&robot.model, &self.model, &options)
                    .and_then(|a| self.model.with_acm(&a))
            })
            .py()?;
        Ok(PyCollisionModel {
            model: Arc::new(model),
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "CollisionModel({:?}: {} links, {} proxies, {} disabled pairs{})",
            self.model.robot(),
            self.model.links().len(),
            self.model.n_proxies(),
            self.model.acm().len(),
            if self.model.has_exact() {
                ", exact meshes"
            } else {
                ""
            }
        )
    }
}

/// Adds the classes to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    crate::collision_shapes::register(m)?;
    m.add_class::<PyScene>()?;
    m.add_class::<PyCollisionModel>()?;
    Ok(())
}
