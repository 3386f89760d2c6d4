//! The `Robot` class: an immutable robot model with FK, Jacobians, task
//! errors and redundancy criteria on numpy arrays.

use std::sync::Arc;

use numpy::{PyArray1, PyArray2, PyArray3};
use pyo3::prelude::*;
use smoothik::kinematics::{self, criteria, task, TaskSpace, TaskWeights, Workspace};
use smoothik::model::dh::{self, Convention, DhRow};
use smoothik::model::{robots, JointKind};
use smoothik::{Error, Model, Transform};

use smoothik::collision::robots::builtin_collision;
use smoothik::collision::CollisionModel;

use crate::convert::{self, ArrayLike};
use crate::errors::IntoPyResult;
use crate::robot_collision::CheckerCache;

/// A serial robot: joints, limits, base and tool frames. Immutable and
/// thread-safe; every method takes a configuration `q` of shape `(dof,)` in
/// rad (revolute) or m (prismatic) and returns numpy arrays in the world frame.
#[pyclass(frozen, module = "smoothik._core")]
#[derive(Clone)]
pub struct Robot {
    /// The core model, shared.
    pub model: Arc<Model>,
    /// The collision model (`robot.collision`), if any.
    pub collision: Option<Arc<CollisionModel>>,
    /// Compiled checkers and spare workspaces (`robot_collision.rs`).
    pub(crate) checkers: Arc<CheckerCache>,
}

impl Robot {
    /// Wraps a core model, without collision geometry.
    pub fn new(model: Model) -> Robot {
        Robot::with_parts(model, None)
    }

    /// Wraps a core model and its collision model.
    pub fn with_parts(model: Model, collision: Option<Arc<CollisionModel>>) -> Robot {
        Robot {
            model: Arc::new(model),
            collision,
            checkers: Arc::default(),
        }
    }

    /// A derived robot (another tool, base, speeds) that keeps the
    /// collision model (its proxies are in link frames).
    pub fn derived(&self, model: Model) -> Robot {
        Robot::with_parts(model, self.collision.clone())
    }

    fn q<'a>(&self, q: &'a ArrayLike<'_>) -> PyResult<&'a [f64]> {
        convert::config_slice("q", q, self.model.dof())
    }

    fn workspace_at(&self, q: &[f64]) -> Workspace {
        let mut ws = Workspace::new(&self.model);
        kinematics::update_frames(&self.model, &mut ws, q);
        kinematics::compute_jacobian(&self.model, &mut ws);
        ws
    }

    fn task_or_default(&self, task: Option<&str>) -> PyResult<TaskSpace> {
        match task {
            Some(name) => TaskSpace::from_name(name).py(),
            None if self.model.is_planar() => Ok(TaskSpace::PlanarPosition),
            None => Ok(TaskSpace::Pose),
        }
    }
}

fn weights(position_weight: f64, orientation_weight: f64) -> PyResult<TaskWeights> {
    let w = TaskWeights {
        position: position_weight,
        orientation: orientation_weight,
    };
    w.check().py()?;
    Ok(w)
}

fn parse_joint_types(types: Option<&str>, n: usize) -> PyResult<Vec<JointKind>> {
    let Some(types) = types else {
        return Ok(vec![JointKind::Revolute; n]);
    };
    let kinds: Vec<JointKind> = types
        .chars()
        .enumerate()
        .map(|(index, c)| match c.to_ascii_uppercase() {
            'R' => Ok(JointKind::Revolute),
            'P' => Ok(JointKind::Prismatic),
            other => Err(Error::InvalidJointType {
                index,
                got: other.to_string(),
            }),
        })
        .collect::<Result<_, _>>()
        .py()?;
    if kinds.len() != n {
        return Err(Error::WrongLength {
            what: "joint_types".into(),
            expected: n,
            got: kinds.len(),
        })
        .py();
    }
    Ok(kinds)
}

fn dh_rows(
    rows: &[Vec<f64>],
    kinds: &[JointKind],
    limits: Option<Vec<Vec<f64>>>,
) -> PyResult<Vec<DhRow>> {
    if let Some(l) = &limits {
        if l.len() != rows.len() {
            return Err(Error::WrongLength {
                what: "limits".into(),
                expected: rows.len(),
                got: l.len(),
            })
            .py();
        }
    }
    let pi = std::f64::consts::PI;
    Ok(rows
        .iter()
        .zip(kinds)
        .enumerate()
        .map(|(i, (r, &kind))| {
            let (lower, upper) = match (&limits, kind) {
                (Some(l), _) => (l[i][0], l[i][1]),
                (None, JointKind::Revolute) => (-pi, pi),
                (None, JointKind::Prismatic) => (f64::NEG_INFINITY, f64::INFINITY),
            };
            DhRow {
                a: r[0],
                alpha: r[1],
                d: r[2],
                theta: r[3],
                kind,
                lower,
                upper,
            }
        })
        .collect())
}

#[pymethods]
impl Robot {
    /// Builds a robot from a Denavit-Hartenberg table (thesis section 2.2).
    ///
    /// rows: (n, 4) array of [a (m), alpha (rad), d (m), theta (rad)] per joint;
    /// theta is the offset of a revolute joint's variable, d of a prismatic one.
    /// convention: "standard" or "modified" (Craig). joint_types: a string of
    /// 'R'/'P', one per row (default all revolute). limits: (n, 2) array of
    /// [lower, upper] (default [-pi, pi] for revolute joints; required for
    /// prismatic ones). base: (4, 4) pose of frame 0 in the world; tool: (4, 4)
    /// tool frame in the last DH frame.
    #[staticmethod]
    #[pyo3(signature = (rows, convention="standard", joint_types=None, limits=None, base=None, tool=None, name="robot", joint_names=None))]
    #[allow(clippy::too_many_arguments)]
    fn from_dh(
        rows: ArrayLike<'_>,
        convention: &str,
        joint_types: Option<&str>,
        limits: Option<ArrayLike<'_>>,
        base: Option<ArrayLike<'_>>,
        tool: Option<ArrayLike<'_>>,
        name: &str,
        joint_names: Option<Vec<String>>,
    ) -> PyResult<Robot> {
        let convention = Convention::from_name(convention).py()?;
        let table = convert::table("rows", &rows, 4)?;
        let kinds = parse_joint_types(joint_types, table.len())?;
        let limits = limits
            .map(|l| convert::table("limits", &l, 2))
            .transpose()?;
        let rows = dh_rows(&table, &kinds, limits)?;
        let base = base
            .map(|b| convert::transform("base", &b))
            .transpose()?
            .unwrap_or_else(Transform::identity);
        let tool = tool
            .map(|t| convert::transform("tool", &t))
            .transpose()?
            .unwrap_or_else(Transform::identity);
        let names = joint_names.unwrap_or_default();
        dh::from_dh(name, convention, &rows, &names, base, tool)
            .map(Robot::new)
            .py()
    }

    /// Loads a built-in robot by name (see `smoothik.robots.names()`).
    #[staticmethod]
    fn builtin(name: &str) -> PyResult<Robot> {
        let model = robots::load(name).py()?;
        let collision = builtin_collision(&model).py()?.map(Arc::new);
        Ok(Robot::with_parts(model, collision))
    }

    /// Robot name.
    #[getter]
    fn name(&self) -> String {
        self.model.name().to_string()
    }

    /// Number of degrees of freedom n (length of every q).
    #[getter]
    fn dof(&self) -> usize {
        self.model.dof()
    }

    /// Joint limits as an (n, 2) array of [lower, upper] (rad or m; inf for continuous joints).
    #[getter]
    fn limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let v = self.model.variables();
        convert::array2(
            py,
            v.len(),
            2,
            |r, c| if c == 0 { v[r].lower } else { v[r].upper },
        )
    }

    /// Joint names, one per degree of freedom.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.model
            .variables()
            .iter()
            .map(|v| v.name.clone())
            .collect()
    }

    /// Joint types as a string of 'R' (revolute) and 'P' (prismatic), one per degree of freedom.
    #[getter]
    fn joint_types(&self) -> String {
        self.model
            .variables()
            .iter()
            .map(|v| v.kind.letter())
            .collect()
    }

    /// Whether the robot moves in the world xy plane (planar tasks are then the default).
    #[getter]
    fn is_planar(&self) -> bool {
        self.model.is_planar()
    }

    /// (4, 4) pose of the chain's root in the world.
    #[getter]
    fn base<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        convert::matrix(py, self.model.base())
    }

    /// (4, 4) tool frame in the flange frame.
    #[getter]
    fn tool<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        convert::matrix(py, self.model.tool())
    }

    /// A copy of the robot with another (4, 4) tool frame.
    fn with_tool(&self, tool: ArrayLike<'_>) -> PyResult<Robot> {
        Ok(self.derived(self.model.with_tool(convert::transform("tool", &tool)?)))
    }

    /// A copy of the robot with another (4, 4) base pose.
    fn with_base(&self, base: ArrayLike<'_>) -> PyResult<Robot> {
        Ok(self.derived(self.model.with_base(convert::transform("base", &base)?)))
    }

    /// Middle of each joint's range, shape (n,).
    fn middle<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::array1(py, &self.model.middle())
    }

    /// Whether q lies within the limits, with slack tol (rad or m, finite;
    /// a negative tol asks for a margin inside the limits); by default the
    /// slack of every result's within_limits flag (1e-9), so that
    /// robot.within_limits(result.q) == result.within_limits.
    #[pyo3(signature = (q, tol=None))]
    fn within_limits(&self, q: ArrayLike<'_>, tol: Option<f64>) -> PyResult<bool> {
        let q = self.q(&q)?;
        match tol {
            None => Ok(self.model.respects_limits(q)),
            Some(tol) if !tol.is_finite() => Err(Error::NonFinite {
                what: "tol".into(),
                value: tol,
            })
            .py(),
            Some(tol) => Ok(self.model.within_limits(q, tol)),
        }
    }

    /// (4, 4) world pose of the tool frame at q.
    fn fk<'py>(&self, py: Python<'py>, q: ArrayLike<'_>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        // `q` checks the length and finiteness that `kinematics::fk` would check again.
        let t = kinematics::fk::tool_pose(&self.model, self.q(&q)?);
        Ok(convert::matrix(py, &t))
    }

    /// (n + 1, 4, 4) world poses: the base, then each joint frame after its motion.
    fn fk_frames<'py>(
        &self,
        py: Python<'py>,
        q: ArrayLike<'_>,
    ) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let frames = kinematics::fk_frames(&self.model, self.q(&q)?).py()?;
        Ok(convert::matrices(py, &frames))
    }

    /// (6, n) geometric Jacobian at q (thesis section 3.1): rows [v; w] in
    /// world axes, linear part at the tool origin.
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        q: ArrayLike<'_>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let j = kinematics::jacobian(&self.model, self.q(&q)?).py()?;
        Ok(convert::array2(py, 6, j.ncols(), |r, c| j[(r, c)]))
    }

    /// (m, n) task Jacobian: the rows of the geometric Jacobian the task keeps
    /// ("planar_position": vx, vy; "planar_pose": vx, vy, wz; "position": v;
    /// "pose": all), position rows scaled by position_weight, orientation rows
    /// by orientation_weight.
    #[pyo3(signature = (q, task="pose", position_weight=1.0, orientation_weight=1.0))]
    fn task_jacobian<'py>(
        &self,
        py: Python<'py>,
        q: ArrayLike<'_>,
        task: &str,
        position_weight: f64,
        orientation_weight: f64,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let task = TaskSpace::from_name(task).py()?;
        let w = weights(position_weight, orientation_weight)?;
        let ws = self.workspace_at(self.q(&q)?);
        let mut j = nalgebra::DMatrix::zeros(task.dim(), self.model.dof());
        task::task_jacobian(task, &w, &ws.jacobian, &mut j);
        Ok(convert::array2(py, j.nrows(), j.ncols(), |r, c| j[(r, c)]))
    }

    /// Weighted task error at q for a goal: eq. (3) for position, eq. (2) for
    /// orientation, the wrapped heading difference for planar poses. goal: a
    /// (4, 4) pose, or 2/3 coordinates; task: inferred when None.
    #[pyo3(signature = (goal, q, task=None, position_weight=1.0, orientation_weight=1.0))]
    fn task_error<'py>(
        &self,
        py: Python<'py>,
        goal: ArrayLike<'_>,
        q: ArrayLike<'_>,
        task: Option<&str>,
        position_weight: f64,
        orientation_weight: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let goal = convert::goal(&self.model, &goal, task)?;
        let w = weights(position_weight, orientation_weight)?;
        let pose = kinematics::fk(&self.model, self.q(&q)?).py()?;
        let mut e = vec![0.0; goal.task().dim()];
        task::task_error(&goal, &pose, &w, &mut e);
        Ok(convert::array1(py, &e))
    }

    /// Independent FK check of q against a goal: (position error in m,
    /// orientation error in rad, the geodesic angle for poses).
    #[pyo3(signature = (goal, q, task=None))]
    fn goal_distance(
        &self,
        goal: ArrayLike<'_>,
        q: ArrayLike<'_>,
        task: Option<&str>,
    ) -> PyResult<(f64, f64)> {
        let goal = convert::goal(&self.model, &goal, task)?;
        let pose = kinematics::fk(&self.model, self.q(&q)?).py()?;
        Ok(task::goal_distance(&goal, &pose))
    }

    /// Yoshikawa manipulability sqrt(det(J J^T)) of the task Jacobian at q
    /// (thesis section 3.3.1); task defaults to planar_position on planar robots, else pose.
    #[pyo3(signature = (q, task=None))]
    fn manipulability(&self, q: ArrayLike<'_>, task: Option<&str>) -> PyResult<f64> {
        let task = self.task_or_default(task)?;
        let ws = self.workspace_at(self.q(&q)?);
        let mut j = nalgebra::DMatrix::zeros(task.dim(), self.model.dof());
        task::task_jacobian(task, &TaskWeights::default(), &ws.jacobian, &mut j);
        Ok(criteria::manipulability(&j))
    }

    /// Gradient of the manipulability with respect to q, shape (n,).
    #[pyo3(signature = (q, task=None))]
    fn manipulability_gradient<'py>(
        &self,
        py: Python<'py>,
        q: ArrayLike<'_>,
        task: Option<&str>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let task = self.task_or_default(task)?;
        let mut ws = self.workspace_at(self.q(&q)?);
        let mut g = vec![0.0; self.model.dof()];
        criteria::manipulability_gradient(
            &self.model,
            &mut ws,
            task,
            &TaskWeights::default(),
            &mut g,
        )
        .py()?;
        Ok(convert::array1(py, &g))
    }

    /// Joint-limit potential of eq. (6) at q (inf at or beyond a limit).
    fn joint_limit_potential(&self, q: ArrayLike<'_>) -> PyResult<f64> {
        Ok(criteria::joint_limit_potential(&self.model, self.q(&q)?))
    }

    /// Gradient of the joint-limit potential of eq. (6), shape (n,).
    fn joint_limit_potential_gradient<'py>(
        &self,
        py: Python<'py>,
        q: ArrayLike<'_>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let mut g = vec![0.0; self.model.dof()];
        criteria::joint_limit_potential_gradient(&self.model, self.q(&q)?, &mut g);
        Ok(convert::array1(py, &g))
    }

    /// Joint-centring cost 1/2 sum(((q - mid) / range)^2).
    fn joint_centring(&self, q: ArrayLike<'_>) -> PyResult<f64> {
        Ok(criteria::joint_centring(&self.model, self.q(&q)?))
    }

    /// Gradient of the joint-centring cost, shape (n,).
    fn joint_centring_gradient<'py>(
        &self,
        py: Python<'py>,
        q: ArrayLike<'_>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let mut g = vec![0.0; self.model.dof()];
        criteria::joint_centring_gradient(&self.model, self.q(&q)?, &mut g);
        Ok(convert::array1(py, &g))
    }

    fn __repr__(&self) -> String {
        format!(
            "Robot(name={:?}, dof={}, joint_types={:?})",
            self.model.name(),
            self.model.dof(),
            self.joint_types()
        )
    }
}
