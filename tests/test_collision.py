"""The collision API from Python: shapes, scenes and their files, the robot's
queries (boolean, distance with gradient, batches, per-row bases, certified
edges), the ACM, URDF collision elements, and typed errors."""

import numpy as np
import pytest

import smoothik as sik
from smoothik.collision import Box, Capsule, CollisionModel, Cylinder, HalfSpace, PointCloud, Sphere


def pose(x=0.0, y=0.0, z=0.0):
    T = np.eye(4)
    T[:3, 3] = [x, y, z]
    return T


def cluttered(n=20, seed=0, floor=True):
    """`n` boxes 0.35-0.8 m from the base axis, 0-0.9 m high, and a floor at z = 0."""
    rng = np.random.default_rng(seed)
    scene = sik.Scene()
    for i in range(n):
        r, a = rng.uniform(0.35, 0.8), rng.uniform(-np.pi, np.pi)
        centre = (r * np.cos(a), r * np.sin(a), rng.uniform(0.0, 0.9))
        scene.add(f"box{i}", Box(rng.uniform(0.05, 0.25, 3)), pose(*centre))
    if floor:
        scene.add("floor", HalfSpace([0, 0, 1], 0.0))
        # The base stands on the floor: a cover of its flat-bottomed mesh reaches below it.
        scene.allow("panda_link0", "floor")
    return scene


def test_every_builtin_has_a_collision_model():
    """Built-in robots carry proxies and an ACM with their adjacent pairs."""
    for name in sik.robots.names():
        robot = sik.robots.load(name)
        model = robot.collision
        assert model is not None, name
        assert model.n_proxies > 0
        reasons = {r for *_, r, _, _ in [(a, b, reason, s, c) for a, b, reason, s, c in model.acm]}
        assert "Adjacent" in reasons


def test_scene_add_move_remove_and_names():
    """Objects are added, moved and removed by name; errors are typed."""
    scene = sik.Scene()
    scene.add("ball", Sphere(0.1), pose(1, 0, 0))
    scene.add("rod", Capsule(0.02, 0.3))
    scene.add("can", Cylinder(0.04, 0.1), pose(0, 1, 0))
    scene.add("cloud", PointCloud(np.zeros((3, 3)), 0.01))
    assert scene.names == ["ball", "rod", "can", "cloud"] and len(scene) == 4 and "rod" in scene
    scene.move("ball", pose(2, 0, 0))
    assert scene.pose("ball")[0, 3] == 2.0
    assert isinstance(scene.shape("ball"), Sphere)
    scene.remove("rod")
    assert "rod" not in scene
    with pytest.raises(sik.UnknownObjectError):
        scene.move("rod", np.eye(4))
    with pytest.raises(sik.UnknownObjectError):
        scene.add("ball", Sphere(0.1))
    with pytest.raises(sik.InvalidShapeError):
        Sphere(-1.0)
    with pytest.raises(sik.InvalidShapeError):
        Box([1.0, 0.0, 1.0])
    with pytest.raises(sik.NonFiniteError):
        Cylinder(float("nan"), 1.0)
    bad = np.eye(4)
    bad[0, 1] = 0.3
    with pytest.raises(sik.NotRigidTransformError):
        scene.add("x", Sphere(0.1), bad)
    with pytest.raises(TypeError):
        scene.add("x", "sphere")


def test_in_collision_agrees_with_distance_and_batches():
    """in_collision(q, margin) is distance(q) < margin; the batch matches single calls."""
    robot = sik.robots.panda()
    scene = cluttered()
    lo, hi = robot.limits.T
    Q = np.random.default_rng(1).uniform(lo, hi, (300, robot.dof))
    batch = robot.in_collision_batch(Q, scene)
    d_batch, g_batch = robot.distance_batch(Q, scene)
    for k, q in enumerate(Q):
        d, pair, g = robot.distance(q, scene)
        assert robot.in_collision(q, scene) == (d < 0) == batch[k]
        assert robot.in_collision(q, scene, margin=0.05) == (d < 0.05)
        assert d == pytest.approx(d_batch[k], abs=1e-12)
        np.testing.assert_allclose(g, g_batch[k], atol=1e-12)
        assert pair is not None and pair[0] in robot.collision.links
    assert batch.any() and not batch.all()


def test_distance_gradient_matches_finite_differences():
    """d distance / d q against central differences where the nearest pair stays the same."""
    robot = sik.robots.ur5()
    scene = sik.Scene()
    scene.add("post", Cylinder(0.05, 1.0), pose(0.5, 0.2, 0.3))
    rng = np.random.default_rng(2)
    checked = 0
    for _ in range(100):
        q = rng.uniform(-2.5, 2.5, robot.dof)
        res = robot.distance(q, scene)
        if res.distance < -0.03:
            continue
        fd = np.zeros(robot.dof)
        same = True
        for k in range(robot.dof):
            e = np.zeros(robot.dof)
            e[k] = 1e-6
            plus, minus = robot.distance(q + e, scene), robot.distance(q - e, scene)
            same &= plus.pair == res.pair == minus.pair
            fd[k] = (plus.distance - minus.distance) / 2e-6
        if same:
            np.testing.assert_allclose(res.gradient, fd, atol=1e-5)
            checked += 1
    assert checked > 50


def test_per_row_bases_match_moved_robots():
    """bases (N, 4, 4) place the robot's root per row, as with_base does."""
    robot = sik.robots.iiwa14()
    scene = cluttered(10, seed=3)
    Q = np.random.default_rng(4).uniform(*robot.limits.T, (50, robot.dof))
    bases = np.stack([pose(0.1 * (i % 4), 0.0, 0.05 * (i % 3)) for i in range(50)])
    hits = robot.in_collision_batch(Q, scene, bases=bases)
    for i in range(50):
        assert hits[i] == robot.with_base(bases[i]).in_collision(Q[i], scene)
    with pytest.raises(sik.WrongShapeError):
        robot.in_collision_batch(Q, scene, bases=np.eye(4))


def test_scene_allowed_pairs_and_moveit_yaml(tmp_path):
    """A MoveIt scene's allowed_collision_matrix is read and honoured; allowed is settable."""
    robot = sik.robots.panda()
    text = """world:
  collision_objects:
    - id: block
      pose: {position: {x: -0.15, y: 0.0, z: 0.05}, orientation: {x: 0, y: 0, z: 0, w: 1}}
      primitives: [{type: box, dimensions: [0.1, 0.1, 0.1]}]
      primitive_poses: [{position: {x: 0, y: 0, z: 0}, orientation: {x: 0, y: 0, z: 0, w: 1}}]
allowed_collision_matrix:
  entry_names: [block, panda_link0]
  entry_values: [[false, true], [true, false]]
"""
    path = tmp_path / "scene0001.yaml"
    path.write_text(text)
    scene = sik.Scene.from_yaml(path)
    assert scene.allowed == [("block", "panda_link0")]
    q = robot.middle()
    assert not robot.in_collision(q, scene)
    scene.allowed = []
    assert robot.in_collision(q, scene)
    scene.allow("panda_link0", "block")
    assert not robot.in_collision(q, scene)
    back = sik.Scene.from_yaml(scene.to_yaml())
    assert back.names == scene.names and back.allowed == scene.allowed
    with pytest.raises(sik.UnknownShapeTypeError):
        sik.Scene.from_yaml(text.replace("type: box", "type: cone"))
    with pytest.raises(sik.NonFiniteError):
        sik.Scene.from_yaml(text.replace("z: 0.05", "z: .nan"))


def test_collision_model_files_and_acm():
    """Proxy YAML and ACM files round-trip; the sampled ACM is deterministic for a seed."""
    robot = sik.robots.panda()
    model = robot.collision
    back = CollisionModel.from_yaml(robot, model.to_yaml())
    assert back.links == model.links and back.n_proxies == model.n_proxies
    mine = model.with_spheres("panda_link7", [([0.0, 0.0, 0.05], 0.06)])
    assert mine.proxies("panda_link7") == [("sphere", [0.0, 0.0, 0.05], [0.0, 0.0, 0.05], 0.06)]
    assert robot.with_collision(mine).collision.proxies("panda_link7")[0][0] == "sphere"
    a = model.sample_acm(robot, samples=500, seed=3, never=True)
    b = model.sample_acm(robot, samples=500, seed=3, never=True)
    assert a.acm == b.acm
    assert any(r == "Never" and s == 500 and c == 0 for *_, r, s, c in a.acm)
    assert CollisionModel.from_yaml(robot, model.to_yaml()).with_acm(a.acm_text()).acm == a.acm
    srdf = a.acm_text(srdf=True)
    assert "<disable_collisions" in srdf
    with pytest.raises(sik.UnknownLinkError):
        model.with_acm(
            '<robot name="x"><disable_collisions link1="nope" link2="panda_link1"/></robot>'
        )
    with pytest.raises(sik.CollisionModelMismatchError):
        sik.robots.ur5().with_collision(model)
    bare = robot.with_collision(None)
    assert bare.collision is None
    with pytest.raises(sik.CollisionModelMismatchError):
        bare.in_collision(robot.middle())


URDF = """<robot name="two">
  <link name="base"><collision><geometry><box size="0.2 0.2 0.1"/></geometry></collision></link>
  <link name="arm"><collision><origin xyz="0 0 0.2"/>
    <geometry><capsule radius="0.03" length="0.3"/></geometry></collision>
    <collision><geometry><mesh filename="meshes/arm.stl"/></geometry></collision></link>
  <link name="tip"><collision><geometry><sphere radius="0.04"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="0 0 0.05"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3"/></joint>
  <joint name="j2" type="revolute"><parent link="arm"/><child link="tip"/><origin xyz="0 0 0.4"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2"/></joint>
</robot>"""


def test_urdf_collision_elements_and_the_mesh_fallback_warning():
    """URDF primitives become proxies; a mesh gets a stated fallback and a warning."""
    with pytest.warns(UserWarning, match="arm.stl.*instead"):
        robot = sik.Robot.from_urdf(URDF)
    model = robot.collision
    assert model.links == ["base", "arm", "tip"]
    assert ("arm", "base", "Adjacent", 0, 0) in model.acm
    assert robot.in_collision([0.0, 2.0]) in (True, False)
    plain = sik.Robot.from_urdf(URDF, collision=False)
    assert plain.collision is None


def test_certified_edges_are_free_when_sampled():
    """certify_edge's 'certified' edges have no colliding sample."""
    robot = sik.robots.panda()
    scene = cluttered(8, seed=5, floor=False)
    rng = np.random.default_rng(6)
    certified = 0
    for _ in range(40):
        a = rng.uniform(*robot.limits.T)
        b = a + 0.2 * (rng.uniform(*robot.limits.T) - a)
        verdict, _ = robot.certify_edge(a, b, scene)
        if verdict == "certified":
            certified += 1
            ts = np.linspace(0, 1, 200)[:, None]
            assert not robot.in_collision_batch(a + ts * (b - a), scene).any()
    assert certified > 3
