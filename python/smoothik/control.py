"""Online control: the thesis's smooth method as a differential-IK controller.

``Controller(robot, tasks, limits)`` returns one joint velocity per control
tick, ``dq = ctl.step(q, dt)`` [rad/s or m/s], from priority levels of tasks
(a list of lists; tasks within one level are weighted, a bare task is a
level of its own):

- ``Frame(frame, target)``: pose of ``"tool"`` or of a joint's frame, (4, 4)
  world target, position/orientation weights, ``gain`` [1/s];
- ``Position(frame, target)``: position (3,) ((2,) on planar robots);
- ``Posture(target)``: a reference configuration;
- ``Manipulability()``: gradient ascent on Yoshikawa's ``w(q)`` (section 3.3.1);
- ``JointCentring()``: descent of the eq. (6) joint-limit potential;
- ``Damping()``: zero velocity for what the level leaves free.

Frame and Position tasks have a task Jacobian; the joint-space tasks have
``J = I``. Any mix of tasks may share a level: the level is their weighted
least-squares stack, each task's rows scaled by ``sqrt(weight / w_max)``
(``w_max`` the level's largest weight, so only ratios matter), e.g.
``[[Frame("tool", T), Posture(q_ref, weight=0.01)], [Damping()]]``; alone
in a lower level, joint-space tasks act in the null space above. Priorities
use the thesis's continuous task priority (activation matrices and the
continuous inverse, section 5.4.2) on the smoothly filtered Jacobian with
selective damping (``inverse="smooth"``; ``"smooth_filter"``,
``"continuous"``, ``"pinv"``, ``"dls"``, ``"filtered"`` by option).

Limits are guarantees: ``PositionLimit()`` (``q + dq * dt`` never leaves the
range; a start outside moves back, with no error), ``VelocityLimit(v)`` and
``AccelerationLimit(a)`` (``|dq - dq_prev| <= a dt``, the first tick from
rest; a number for every joint or one per joint). With ticks of one length
all three hold together on every tick (the command brakes in time for the
limits); where they cannot (a start outside the range, ``previous`` too fast
to stop), the velocity limit holds, then the acceleration limit, and the
position limit yields with the least overshoot (docs/control.md);
``VelocityLimit()`` uses the robot's own ``Robot.velocity_limits`` (the
URDF's ``<limit velocity>``, 0 there meaning "not given"; built-in data for
the Panda and the UR5). ``velocity_limits_from_urdf(robot, xml)`` reads them
from another document (for a robot built from DH).
``CollisionLimit(scene, margin=0.0, influence=0.05, gain=0.5)`` keeps every
pair closer than ``influence`` (self and world, the robot's ACM and the
scene's allowed pairs honoured) under the velocity damper
``d_dot >= -gain (d - margin) / (influence - margin)`` as a constraint of the
same projection as the joint box, so the distance stays ``>= margin`` on
every tick and a start closer moves out (the robot needs ``robot.collision``;
the scene is copied when the limit is made).
Targets change between ticks with ``task.set_target(...)``;
``ctl.step(q, dt, out=buf)`` writes into a reused array (``out=q`` too).
``ctl.step_batch(Q, dt, targets=[...], previous=dQ)`` steps one robot per
row of ``Q`` in parallel with the GIL released, on the pool ``ik_batch`` uses
(rebuilt in a forked child); Ctrl-C stops it. Threads may share a
controller: its calls take turns.

>>> import numpy as np
>>> import smoothik as sik
>>> from smoothik.control import Controller, Frame, Posture, PositionLimit, VelocityLimit
>>> wam = sik.robots.wam()
>>> q = np.full(7, 0.3)
>>> goal = Frame("tool", wam.fk(np.full(7, 0.4)), gain=5.0)
>>> ctl = Controller(wam, [[goal], [Posture(q)]], [PositionLimit(), VelocityLimit(2.0)])
>>> for _ in range(300):
...     q = q + ctl.step(q, 0.01) * 0.01
>>> bool(np.linalg.norm(wam.fk(q)[:3, 3] - goal.target[:3, 3]) < 1e-4)
True
"""

from smoothik._core import (
    AccelerationLimit,
    CollisionLimit,
    Controller,
    Damping,
    Frame,
    JointCentring,
    Limit,
    Manipulability,
    Position,
    PositionLimit,
    Posture,
    Task,
    VelocityLimit,
)
from smoothik._core import velocity_limits_from_urdf_text as velocity_limits_from_urdf

__all__ = [
    "AccelerationLimit",
    "CollisionLimit",
    "Controller",
    "Damping",
    "Frame",
    "JointCentring",
    "Limit",
    "Manipulability",
    "Position",
    "PositionLimit",
    "Posture",
    "Task",
    "VelocityLimit",
    "velocity_limits_from_urdf",
]
