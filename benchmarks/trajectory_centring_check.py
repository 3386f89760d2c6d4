"""Issue 14 investigation: why ik_trajectory(method="auto") jumps more than a
plain loop of ik(method="auto", q0=previous) on the Panda.

Counts jumps > 0.25 rad over the test bed's traces (benchmarks/path_bench.py)
for the loop, ik_trajectory as is (centring 0.1 by default) and
ik_trajectory with params={"centring": 0.0}.

    python benchmarks/trajectory_centring_check.py
"""

import numpy as np
from path_bench import TRACES, jumps, reachable_start

import smoothik as sik


def main() -> None:
    robot = sik.robots.panda()
    rng = np.random.default_rng(1)
    counts = {"loop": 0, "trajectory": 0, "trajectory centring=0": 0}
    first = 0
    for _ in range(4):
        for kind in TRACES:
            q0, poses = reachable_start(robot, kind, 200, rng)
            prev, loop = q0, []
            for pose in poses:
                prev = robot.ik(pose, q0=prev, method="auto").q
                loop.append(prev)
            counts["loop"] += jumps(q0, np.asarray(loop))
            g = robot.ik_trajectory(poses, q0=q0)
            counts["trajectory"] += jumps(q0, g.q)
            first += int(np.abs(g.q[1] - g.q[0]).max() > 0.25)
            g0 = robot.ik_trajectory(poses, q0=q0, params={"centring": 0.0})
            counts["trajectory centring=0"] += jumps(q0, g0.q)
    print("Panda, 20 paths of 200 waypoints, jumps > 0.25 rad:", counts)
    print("trajectory jumps at the first step after the start pose:", first)


if __name__ == "__main__":
    main()
