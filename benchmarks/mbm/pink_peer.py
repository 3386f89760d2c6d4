"""The differential peer with collision constraints: pink (Pinocchio) with its
``SelfCollisionBarrier``.

Why pink: of the three the issue names (pink with its barriers, placo, mink
with MuJoCo), pink installs here from binary wheels (``pin``, ``pin-pink``,
``daqp``), reads the same spherized URDF smoothik reads (Pinocchio's
geometry model, one coal sphere per ``<collision>``), and its barrier takes
any geometry pair of that model, so the scene's boxes and cylinders join as
geometry objects on the universe joint: the same proxies and the same scene,
with no second robot description (mink would need an MJCF of each arm).

The loop: a ``FrameTask`` on the tip (position and orientation cost 1),
``solve_ik`` with DAQP, the barrier on the closest ``n_pairs`` of every
checked pair (the robot's sphere pairs the ACM leaves, and every sphere
against every object not allowed), configuration and velocity limits as pink
sets them, ``dt`` 1 s (a full Gauss-Newton step), from the start state until
the pose meets the tolerance, the budget runs out, or ``max_iter``.

Settings tried on the first box problems: with ``dt`` 1 s DAQP finds the QP
infeasible at the first step (the limits' constraints), and with the barrier's
safe-displacement term (gain 1) the tip stalls 0.8 m from the goal; with
``dt`` 0.1 s and no such term it converges in about 40 steps. Each step
computes the distance of every checked pair (about 1,100 sphere pairs on the
Panda in a box scene), some 3-15 ms here: pink runs with its own, longer
budget (run.py's ``--pink-budget-ms``) on fewer problems (``--pink-problems``).
"""

from __future__ import annotations

import time

import numpy as np
from cases import ORIENTATION_TOL, POSITION_TOL, Case
from harness.urdf_chain import pose_error
from robots import RobotData
from solvers import BUDGET_S, Answer


class PinkBarriers:
    name = "pink + barriers"

    def __init__(
        self,
        data: RobotData,
        allowed_extra: set[frozenset[str]] = frozenset(),
        budget_s: float = BUDGET_S,
        d_min: float = 0.0,
        n_pairs: int = 16,
        gain: float = 0.5,
        dt: float = 0.1,
        max_iter: int = 400,
    ):
        import pink  # noqa: F401  (fails here when pink is not installed)
        import pinocchio as pin

        self.pin = pin
        self.data = data
        self.model = pin.buildModelFromUrdf(str(data.spheres_path))
        names = list(self.model.names)[1:]
        if names != list(data.spec.arm):
            raise ValueError(f"pinocchio's joints {names} are not the arm's {data.spec.arm}")
        self.robot_geom = pin.buildGeomFromUrdf(
            self.model, str(data.spheres_path), pin.GeometryType.COLLISION
        )
        self.links = [
            self.model.frames[o.parentFrame].name for o in self.robot_geom.geometryObjects
        ]
        self.allowed_extra = set(allowed_extra)
        self.budget_s, self.d_min, self.n_pairs = budget_s, d_min, n_pairs
        self.gain, self.dt, self.max_iter = gain, dt, max_iter
        self.settings = (
            f"FrameTask (cost 1, 1), SelfCollisionBarrier on the closest {n_pairs} pairs "
            f"(d_min {d_min:g} m, gain {gain:g}, no safe-displacement term), DAQP, dt {dt:g}, "
            f"at most {max_iter} steps, "
            f"budget {budget_s * 1e3:g} ms"
        )

    def _geometry(self, case: Case):
        import coal

        pin = self.pin
        geom = self.robot_geom.copy()
        n_robot = len(self.links)
        objects = []
        for name, prims in case.scene_data.objects.items():
            for p in prims:
                if p.kind == "box":
                    shape = coal.Box(*p.size)
                elif p.kind == "cylinder":
                    shape = coal.Cylinder(p.size[0], p.size[1])
                else:
                    shape = coal.Sphere(p.size[0])
                placement = pin.SE3(p.pose[:3, :3].copy(), p.pose[:3, 3].copy())
                geom.addGeometryObject(pin.GeometryObject(name, 0, 0, placement, shape))
                objects.append(name)
        ok = self.data.srdf | case.scene_data.allowed | self.allowed_extra
        joint = [o.parentJoint for o in self.robot_geom.geometryObjects]
        for i in range(n_robot):
            for j in range(i + 1, n_robot):
                a, b = self.links[i], self.links[j]
                if a != b and joint[i] != joint[j] and frozenset((a, b)) not in ok:
                    geom.addCollisionPair(pin.CollisionPair(i, j))
            for k, name in enumerate(objects):
                if frozenset((self.links[i], name)) not in ok:
                    geom.addCollisionPair(pin.CollisionPair(i, n_robot + k))
        return geom

    def prepare(self, case: Case) -> None:
        import pink
        from pink.barriers import SelfCollisionBarrier

        pin = self.pin
        self.geom = self._geometry(case)
        self.gdata = pin.GeometryData(self.geom)
        self.mdata = self.model.createData()
        self.barrier = SelfCollisionBarrier(
            n_collision_pairs=min(self.n_pairs, len(self.geom.collisionPairs)),
            gain=self.gain,
            safe_displacement_gain=0.0,
            d_min=self.d_min,
        )
        self.task = pink.tasks.FrameTask(
            self.data.spec.tip, position_cost=1.0, orientation_cost=1.0
        )
        self.task.set_target(pin.SE3(case.goal[:3, :3].copy(), case.goal[:3, 3].copy()))

    def solve(self, case: Case) -> Answer:
        import pink

        t0 = time.perf_counter()
        conf = pink.Configuration(
            self.model,
            self.mdata,
            np.asarray(case.start, dtype=float),
            collision_model=self.geom,
            collision_data=self.gdata,
        )
        for it in range(self.max_iter):
            pose = conf.get_transform_frame_to_world(self.data.spec.tip).homogeneous
            p_err, o_err = pose_error(pose, case.goal)
            if p_err <= POSITION_TOL and o_err <= ORIENTATION_TOL:
                return Answer(np.array(conf.q), calls=it + 1)
            if time.perf_counter() - t0 > self.budget_s:
                return Answer(None, calls=it + 1, reason="budget")
            try:
                v = pink.solve_ik(
                    conf,
                    [self.task],
                    self.dt,
                    solver="daqp",
                    barriers=[self.barrier],
                    safety_break=False,
                )
            except pink.exceptions.NoSolutionFound:
                return Answer(None, calls=it + 1, reason="QP infeasible")
            conf.integrate_inplace(v, self.dt)
        return Answer(None, calls=self.max_iter, reason="max_iter")
