"""The viewer in a real browser (headless Chromium, software WebGL).

One browser and one WAM viewer serve the module (page loads are the slow
part). Checked: the robot is drawn (its colours appear in the middle of the
picture and go when it is hidden); a gizmo move delivered through viser's
message dispatch changes the joint state and the picture; the WAM's swivel
family appears as green (feasible) ghost arms; the exported HTML
renders the same robot from ``file://`` with no server. Screenshots go to
``test-artifacts/viewer/`` (printed; CI keeps the folder). Skipped locally
without chromium/chromedriver/selenium; under CI=true that is a failure.
"""

from __future__ import annotations

import numpy as np
import pytest

import smoothik as sik
from browser.chromium import (
    Chromium,
    artifact_dir,
    changed,
    coloured,
    require_browser,
    save,
    scene_region,
)
from browser.client import send_gizmo, wait_for
from smoothik.viewer.drawing import JOINT_COLOUR, LINK_COLOUR
from smoothik.viewer.server import FEASIBLE
from smoothik.viewer.session import wxyz_from_matrix

#: The WAM's start and the gizmo goal's configuration [rad].
Q_START = np.array([0.0, 0.6, 0.0, 1.6, 0.0, 0.5, 0.0])
Q_GOAL = np.array([1.2, -0.3, 0.4, 0.9, -0.8, 0.3, 0.2])
#: Fewest robot-coloured pixels that count as "the robot is drawn".
MIN_PIXELS = 300
#: Fewest green pixels of the (translucent, so paler) feasible ghost arms.
GHOST_PIXELS = 100


def robot_mask(image: np.ndarray) -> np.ndarray:
    """Pixels of the link or joint colour where the scene's middle shows."""
    middle = scene_region(image)
    return coloured(middle, LINK_COLOUR) | coloured(middle, JOINT_COLOUR)


@pytest.fixture(scope="module")
def browser():
    paths = require_browser()
    pytest.importorskip("viser")
    print(f"screenshots: {artifact_dir()}")
    with Chromium(*paths) as chromium:
        yield chromium


@pytest.fixture(scope="module")
def viewer():
    from smoothik.viewer.server import Viewer

    # software_gl: no environment map or shadows (4x faster under SwiftShader).
    with Viewer(sik.robots.wam(), q=Q_START, port=0, software_gl=True) as live:
        live.gizmo.visible = False  # its blue and orange handles would count as robot
        yield live


def on_live_page(browser, viewer) -> None:
    """Load the viewer's page unless the browser shows it (tests run alone too)."""
    if not browser.driver.current_url.startswith(viewer.url):
        browser.open(viewer.url)


def drawn(image: np.ndarray) -> bool:
    return int(robot_mask(image).sum()) >= MIN_PIXELS


def test_robot_is_drawn(browser, viewer):
    on_live_page(browser, viewer)
    shown = browser.settled(drawn)
    save(shown, "01-wam-live")
    viewer.drawing.set_visible(False)
    hidden = browser.settled(lambda im: not drawn(im))
    save(hidden, "02-wam-hidden")
    viewer.drawing.set_visible(True)
    assert robot_mask(shown).sum() >= MIN_PIXELS
    assert robot_mask(hidden).sum() < 0.1 * robot_mask(shown).sum()
    difference = changed(shown, hidden)  # the whole window
    assert scene_region(difference).sum() >= 0.9 * difference.sum() > 0


def test_gizmo_move_changes_joints_and_picture(browser, viewer):
    robot = viewer.robot
    on_live_page(browser, viewer)
    before = browser.settled(drawn)
    q_before = viewer.q
    goal = robot.fk(Q_GOAL)
    send_gizmo(viewer, wxyz_from_matrix(goal[:3, :3]), goal[:3, 3])
    assert wait_for(lambda: "**converged**" in viewer.panels.status.content)
    assert robot.goal_distance(goal, viewer.q)[0] <= 1e-5
    assert np.linalg.norm(viewer.q - q_before) > 0.5
    after = browser.settled(
        lambda im: drawn(im) and (robot_mask(im) ^ robot_mask(before)).sum() > MIN_PIXELS
    )
    save(after, "03-wam-after-gizmo")
    assert (robot_mask(after) ^ robot_mask(before)).sum() > MIN_PIXELS


def test_swivel_ghost_arms_are_drawn_by_feasibility(browser, viewer):
    """Ticking the WAM's swivel family draws ghost arms, green within limits."""
    on_live_page(browser, viewer)
    before = browser.settled(drawn)
    viewer.panels.swivel_samples.value = 12
    viewer.panels.swivel.value = True
    feasible = sum(viewer._ghost_feasible)
    ghosts = browser.settled(lambda im: coloured(scene_region(im), FEASIBLE).sum() > GHOST_PIXELS)
    save(ghosts, "04-wam-swivel-family")
    viewer.panels.swivel.value = False
    assert len(viewer.ghosts) == 0 and feasible > 0
    green = coloured(scene_region(ghosts), FEASIBLE).sum()
    assert green > GHOST_PIXELS > 10 * coloured(scene_region(before), FEASIBLE).sum()


def test_export_renders_the_same_scene_from_file(browser, viewer):
    on_live_page(browser, viewer)
    live = browser.settled(drawn)
    out = viewer.export_html(artifact_dir() / "wam-scene.html", force=True)  # an earlier run's
    print(f"exported: {out}")
    browser.open(out.resolve().as_uri())
    exported = browser.settled(drawn)
    save(exported, "05-wam-exported")
    a, b = robot_mask(live), robot_mask(exported)
    assert b.sum() >= MIN_PIXELS
    # The same arm in the same pose from the same camera: the robot's pixels overlap.
    assert (a & b).sum() / (a | b).sum() > 0.5
