"""The report's teleop stream (smoothik.bench.teleop) beside pink and mink.

The same WAM (exported by ``Robot.to_urdf``, speed limits 2 rad/s written into
its ``<limit velocity>``; for MuJoCo, unit inertias and ``fusestatic="false"``
so that the ``tool`` body survives), the same 100 Hz targets, the same gain
(5 1/s) and the same limits (joint ranges, 2 rad/s): each controller
integrates its own command and is measured by smoothik's FK as in the report
(tracking error, largest speed and jerk, ticks outside the limits, stopped
and saturated ticks, median time per step). A peer that is not installed is
reported as unavailable. Not run in CI.

    bash benchmarks/peers/control_setup.sh
    PYTHONPATH=python benchmarks/peers/.venv/bin/python benchmarks/peers/control_teleop.py
"""

from __future__ import annotations

import re
import time

import numpy as np

import smoothik as sik
from smoothik.bench import teleop

SPEED = teleop.SPEED
GAIN = teleop.GAIN
DT = teleop.DT


def urdf_text(mujoco: bool = False) -> str:
    wam = sik.robots.wam()
    text = wam.with_velocity_limits([SPEED] * wam.dof).to_urdf()
    if mujoco:
        inertial = (
            '<inertial><mass value="1"/>'
            '<inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>'
        )
        text = re.sub(r'<link name="([^"]+)"/>', rf'<link name="\1">{inertial}</link>', text)
        text = text.replace(
            '<robot name="wam">',
            '<robot name="wam"><mujoco>'
            '<compiler fusestatic="false" discardvisual="true"/></mujoco>',
        )
    return text


def pink_controller():
    import pink
    import pinocchio as pin
    from pink.limits import ConfigurationLimit, VelocityLimit
    from pink.tasks import FrameTask

    model = pin.buildModelFromXML(urdf_text())
    data = model.createData()
    task = FrameTask("tool", position_cost=1.0, orientation_cost=1.0, gain=GAIN * DT)
    limits = [ConfigurationLimit(model), VelocityLimit(model)]

    def step(q, target, dt):
        configuration = pink.Configuration(model, data, q)
        task.set_target(pin.SE3(target[:3, :3], target[:3, 3]))
        return pink.solve_ik(configuration, [task], dt, solver="daqp", limits=limits)

    return step


def mink_controller():
    import mink
    import mujoco

    model = mujoco.MjModel.from_xml_string(urdf_text(mujoco=True))
    configuration = mink.Configuration(model)
    task = mink.FrameTask("tool", "body", position_cost=1.0, orientation_cost=1.0, gain=GAIN * DT)
    names = [f"j{i}" for i in range(1, 8)]
    limits = [
        mink.ConfigurationLimit(model),
        mink.VelocityLimit(model, dict.fromkeys(names, SPEED)),
    ]

    def step(q, target, dt):
        configuration.update(q)
        task.set_target(mink.SE3.from_matrix(target))
        return mink.solve_ik(configuration, [task], dt, solver="daqp", limits=limits)

    return step


def run(name: str, make, targets) -> dict | str:
    try:
        step = make()
    except Exception as err:  # a peer that is missing or fails to load
        return f"unavailable ({type(err).__name__}: {err})"
    wam = sik.robots.wam()
    lim = wam.limits
    q = teleop.QA.copy()
    dqs, errs, times = [], [], []
    outside = 0
    for target in targets:
        t0 = time.perf_counter()
        dq = np.asarray(step(q, target, DT), dtype=float)
        times.append(time.perf_counter() - t0)
        errs.append(np.linalg.norm(target[:3, 3] - wam.fk(q)[:3, 3]))
        q = q + dq * DT
        outside += bool(np.any((q < lim[:, 0] - 1e-9) | (q > lim[:, 1] + 1e-9)))
        dqs.append(dq)
    dqs, errs = np.array(dqs), np.array(errs)
    half = len(targets) // 2
    return {
        "name": name,
        "error_reachable_mean_m": float(errs[:half].mean()),
        "error_mean_m": float(errs.mean()),
        "max_speed": float(np.abs(dqs).max()),
        "max_jerk": float(np.abs(np.diff(dqs, n=2, axis=0)).max() / DT**2),
        "limit_violations": int(outside),
        "stopped": int(((np.abs(dqs).max(axis=1) < 1e-6) & (errs > 1e-3)).sum()),
        "saturated": int((np.abs(dqs).max(axis=1) >= SPEED * (1 - 1e-9)).sum()),
        "step_us": float(np.median(times) * 1e6),
    }


def main() -> None:
    targets = teleop.stream(600)

    def smoothik_controller():
        return teleop._controller()[0]

    print(
        "| controller | mean error, reachable half (m) | mean error (m) | max speed | max jerk "
        "| outside limits | stopped | at the speed limit | step (µs) |"
    )
    print("|---|--:|--:|--:|--:|--:|--:|--:|--:|")
    for name, make in (
        ("smoothik", smoothik_controller),
        ("pink", pink_controller),
        ("mink", mink_controller),
    ):
        r = run(name, make, targets)
        if isinstance(r, str):
            print(f"| {name} | {r} |||||||")
            continue
        print(
            f"| {name} | {r['error_reachable_mean_m']:.2e} | {r['error_mean_m']:.3f} "
            f"| {r['max_speed']:.3g} | {r['max_jerk']:.3g} | {r['limit_violations']} "
            f"| {r['stopped']} | {r['saturated']} | {r['step_us']:.0f} |"
        )


if __name__ == "__main__":
    main()
