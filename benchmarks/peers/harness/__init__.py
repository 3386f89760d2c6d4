"""The benchmark harness: URDF chain and FK, robots, goals and the check, worker, report."""
