"""Shared fixtures and helpers for the pytest suite."""

from __future__ import annotations

import os

import numpy as np
import pytest
from hypothesis import settings

import smoothik as sik

# Reproducible by default (as the cargo property tests): derandomized examples
# unless SMOOTHIK_RANDOM_SEEDS is set.
settings.register_profile("reproducible", derandomize=True)
settings.register_profile("random", derandomize=False)
settings.load_profile("random" if os.environ.get("SMOOTHIK_RANDOM_SEEDS") else "reproducible")


def random_config(robot: sik.Robot, rng: np.random.Generator) -> np.ndarray:
    """A configuration drawn uniformly within the robot's limits (shape (dof,))."""
    lo, hi = robot.limits[:, 0], robot.limits[:, 1]
    return rng.uniform(lo, hi)


@pytest.fixture(params=sik.robots.names())
def robot(request: pytest.FixtureRequest) -> sik.Robot:
    """Every built-in robot in turn."""
    return sik.robots.load(request.param)


@pytest.fixture
def rng() -> np.random.Generator:
    """A seeded random generator."""
    return np.random.default_rng(12345)
