"""MJCF model composition (``<replicate>``, ``<attach>``) against MuJoCo itself
(the pytest mirror of crates/smoothik/tests/model_mjcf_compose.rs).

The models are tests/data/mjcf/compose/*.xml: replicates nested with rotations,
frames and couplings; a scene attaching one arm twice (a body in a frame, the
whole world body), the arm in radians with its own classes and attaching a hand
written in degrees; replicas of that attached arm; a self-attachment. For every body and every
site of each model that has a joint above it, the chain from the world imports
under MuJoCo's name and its FK is MuJoCo's ``mj_kinematics`` to 1e-12 on 100
random configurations; the composed names are MuJoCo's, and keyframes are
MuJoCo's ``key_qpos``.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

import mjcf_oracle as oracle
import smoothik as sik

DATA = Path(__file__).parent / "data" / "mjcf" / "compose"
MODELS = [
    "replicate.xml",
    "attach_scene.xml",
    "replicate_attach.xml",
    "self_attach.xml",
    "keys_scene.xml",
    "keys_nested.xml",
]
CONFIGS = 100
FK_TOLERANCE = 1e-12


@pytest.fixture(scope="module")
def mujoco():
    module = oracle.mujoco_module()
    if module is None:
        pytest.skip("mujoco is not installed (see scripts/setup-venv.sh)")
    return module


def tips(mujoco, model) -> list[oracle.Chain]:
    """Every named body and site with at least one joint above it."""
    found = []
    for body in range(1, model.nbody):
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, body)
        if oracle.scalar_joints_above(model, body) >= 1:
            found.append(oracle.Chain(name, body))
    for site in range(model.nsite):
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_SITE, site)
        body = int(model.site_bodyid[site])
        if oracle.scalar_joints_above(model, body) >= 1:
            found.append(oracle.Chain(name, body, site))
    return found


def import_quietly(path: Path, tip: str) -> sik.Robot:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return sik.Robot.from_mjcf(path, tip=tip)


@pytest.mark.parametrize("name", MODELS)
def test_every_body_and_site_moves_as_mujoco_moves_it(mujoco, name):
    path = DATA / name
    model = mujoco.MjModel.from_xml_path(str(path))
    rng = np.random.default_rng(30)
    chains = tips(mujoco, model)
    assert len(chains) >= 5
    for chain in chains:
        robot = import_quietly(path, chain.request)
        worst = max(oracle.fk_errors(path, model, chain, robot, CONFIGS, rng))
        assert worst <= FK_TOLERANCE, f"{name} -> {chain.request}: {worst:.2e}"


def test_replicas_have_mujocos_names_and_joints(mujoco):
    path = DATA / "replicate.xml"
    model = mujoco.MjModel.from_xml_path(str(path))
    for i in range(3):
        robot = import_quietly(path, f"site:pad-1_{i}")
        assert robot.joint_names == [f"j1_{i}", f"j2_{i}", f"f-1_{i}"]
        for joint in robot.joint_names:
            assert mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, joint) >= 0
    # j3_i follows j2_i in every replica (MuJoCo's copies of the coupling).
    assert import_quietly(path, "site:tcp_2").joint_names == ["j1_2", "j2_2"]


def test_keyframes_are_mujocos_key_qpos(mujoco):
    for name, tip in [("replicate.xml", "site:tcp_1"), ("attach_scene.xml", "site:left/tcp")]:
        path = DATA / name
        model = mujoco.MjModel.from_xml_path(str(path))
        robot = import_quietly(path, tip)
        name, q = next(iter(robot.keyframes.items()))
        key = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, name)
        adr = [model.jnt_qposadr[oracle.joint_id(model, j)] for j in robot.joint_names]
        np.testing.assert_array_equal(q, model.key_qpos[key][adr])


def mujoco_key_name(ours: str, theirs: str, prefixes: list[str]) -> bool:
    """Whether our key name stands for MuJoCo's: the same, or one of the two
    documented differences: an unnamed key is ours ``key<i>`` (MuJoCo's
    "", or the attach's prefix alone), and a key brought by a model attached
    by an attached model carries both prefixes (MuJoCo's the inner one)."""
    if ours == theirs:
        return True
    tail = ours[len(theirs) :]
    if (
        ours.startswith(theirs)
        and theirs in ["", *prefixes]
        and tail[:3] == "key"
        and tail[3:].isdigit()
    ):
        return True
    return any(
        ours.startswith(p) and mujoco_key_name(ours[len(p) :], theirs, prefixes) for p in prefixes
    )


@pytest.mark.parametrize(
    "name, tips, prefixes",
    [
        (
            "keys_scene.xml",
            ["site:x_tcp", "site:y_tcp", "site:z_tcp0", "site:z_tcp1"],
            ["x_", "y_", "z_"],
        ),
        ("keys_nested.xml", ["site:o_a_tcp"], ["o_", "a_"]),
        ("attach_scene.xml", ["site:left/tcp", "site:right/tcp"], ["left/", "right/"]),
    ],
)
def test_attached_keyframes_are_mujocos(mujoco, name, tips, prefixes):
    """Every key, the attached models' included, in MuJoCo's order, with
    MuJoCo's key_qpos on the chain's joints (a ball joint ahead of them, a
    replicated attach, a model attached by an attached one)."""
    path = DATA / name
    model = mujoco.MjModel.from_xml_path(str(path))
    for tip in tips:
        robot = import_quietly(path, tip)
        keys = list(robot.keyframes.items())
        assert len(keys) == model.nkey
        adr = [model.jnt_qposadr[oracle.joint_id(model, j)] for j in robot.joint_names]
        for k, (ours, q) in enumerate(keys):
            theirs = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_KEY, k) or ""
            assert mujoco_key_name(ours, theirs, prefixes), (ours, theirs)
            np.testing.assert_allclose(q, model.key_qpos[k][adr], rtol=0, atol=1e-12)


def test_attached_names_limits_and_warnings(mujoco):
    path = DATA / "attach_scene.xml"
    model = mujoco.MjModel.from_xml_path(str(path))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        robot = sik.Robot.from_mjcf(path, tip="site:right/hand_pad")
    assert robot.joint_names == ["lift", "right/s", "right/e", "right/hand_slide"]
    for k, joint in enumerate(robot.joint_names):
        j = oracle.joint_id(model, joint)
        np.testing.assert_allclose(robot.limits[k], model.jnt_range[j], rtol=0, atol=1e-15)
    assert not any("keyframes" in str(w.message) for w in caught)
