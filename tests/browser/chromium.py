"""Headless Chromium for the viewer's browser tests.

:class:`Chromium` drives Debian's ``chromium`` through ``chromedriver`` and
selenium, with software WebGL (SwiftShader), so the tests run on machines
without a GPU. :func:`require_browser` skips a test where the browser is
missing, except under CI (``CI=true``), where it fails: CI must not skip the
browser tests silently. Screenshots are RGB arrays (H, W, 3) uint8; the tests
save them to :func:`artifact_dir` (``test-artifacts/viewer/``, kept by CI).
"""

from __future__ import annotations

import io
import os
import shutil
import time
from pathlib import Path

import numpy as np

#: Browser window size in pixels (width, height).
WINDOW = (1280, 720)
#: Width [px] of viser's control panel (top right) and of its "software
#: WebGL" notice (top left), both kept out of :func:`scene_region`.
PANEL_WIDTH = 360
NOTICE_WIDTH = 330


def artifact_dir() -> Path:
    """``test-artifacts/viewer/`` at the repository root (created)."""
    path = Path(__file__).resolve().parents[2] / "test-artifacts" / "viewer"
    path.mkdir(parents=True, exist_ok=True)
    return path


def find_browser() -> tuple[str, str] | None:
    """Paths of chromium and chromedriver, or None if either is missing."""
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    driver = shutil.which("chromedriver")
    return (chromium, driver) if chromium and driver else None


def require_browser() -> tuple[str, str]:
    """The browser paths; skip (locally) or fail (CI) when missing."""
    import pytest

    found = find_browser()
    try:
        import selenium  # noqa: F401
    except ImportError:
        found = None
    if found is None:
        message = "chromium, chromedriver and selenium are needed for the browser tests"
        if os.environ.get("CI", "").lower() in ("1", "true", "yes"):
            pytest.fail(message + " (CI: install them; .ci/run does)")
        pytest.skip(message)
    return found


class Chromium:
    """One headless Chromium window (closed by :meth:`close` or ``with``)."""

    def __init__(self, chromium: str, driver: str):
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service

        options = webdriver.ChromeOptions()
        options.binary_location = chromium
        for arg in (
            "--headless=new",
            "--no-sandbox",
            "--disable-dev-shm-usage",
            "--use-gl=angle",
            "--use-angle=swiftshader",
            "--enable-unsafe-swiftshader",
            "--allow-file-access-from-files",
            f"--window-size={WINDOW[0]},{WINDOW[1]}",
        ):
            options.add_argument(arg)
        self.driver = webdriver.Chrome(service=Service(driver), options=options)
        self.driver.set_page_load_timeout(60)

    def __enter__(self) -> Chromium:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        """Quit the browser."""
        self.driver.quit()

    def open(self, url: str) -> None:
        """Load ``url``."""
        self.driver.get(url)

    def screenshot(self) -> np.ndarray:
        """The window as an RGB array (H, W, 3) uint8."""
        from PIL import Image

        png = self.driver.get_screenshot_as_png()
        return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))

    def settled(self, ready, timeout: float = 60.0, interval: float = 0.5) -> np.ndarray:
        """Screenshots until ``ready(image)`` holds on two in a row that are
        equal (rendering finished); the last one. Bounded by ``timeout`` [s]
        (then the last screenshot is returned as it is)."""
        start = time.monotonic()
        end = start + timeout
        previous = None
        image = self.screenshot()
        shots = 1
        while time.monotonic() < end:
            if ready(image) and previous is not None and np.array_equal(image, previous):
                print(f"settled after {shots} screenshots, {time.monotonic() - start:.1f} s")
                return image
            previous = image
            time.sleep(interval)
            image = self.screenshot()
            shots += 1
        print(f"not settled after {shots} screenshots, {time.monotonic() - start:.1f} s")
        return image


def save(image: np.ndarray, name: str) -> Path:
    """Write ``image`` as ``name``.png into :func:`artifact_dir`; print the path."""
    from PIL import Image

    path = artifact_dir() / f"{name}.png"
    Image.fromarray(image).save(path)
    print(f"screenshot: {path}")
    return path


def coloured(image: np.ndarray, rgb, cosine: float = 0.95) -> np.ndarray:
    """Mask (H, W) of pixels of the hue of ``rgb`` at any brightness: saturated
    (channel spread over 40) with a chroma (colour minus its grey) pointing
    the way of ``rgb``'s (cosine above ``cosine``)."""
    img = image.astype(float)
    ref = np.asarray(rgb, dtype=float)
    chroma = img - img.mean(axis=2, keepdims=True)
    ref_chroma = (ref - ref.mean()) / np.linalg.norm(ref - ref.mean())
    saturated = (img.max(axis=2) - img.min(axis=2)) > 40
    norm = np.maximum(np.linalg.norm(chroma, axis=2), 1e-9)
    return saturated & ((chroma @ ref_chroma) / norm > cosine)


def scene_region(image: np.ndarray) -> np.ndarray:
    """The part of a screenshot where the 3-D scene's middle shows: between
    the notice on the left and the control panel on the right, full height."""
    return image[:, NOTICE_WIDTH : image.shape[1] - PANEL_WIDTH]


def central(mask: np.ndarray, fraction: float = 0.6) -> np.ndarray:
    """The central ``fraction`` (per side) of a mask or image."""
    h, w = mask.shape[:2]
    dh, dw = int(h * (1 - fraction) / 2), int(w * (1 - fraction) / 2)
    return mask[dh : h - dh, dw : w - dw]


def changed(a: np.ndarray, b: np.ndarray, threshold: int = 30) -> np.ndarray:
    """Mask (H, W) of pixels that differ by more than ``threshold`` in a channel."""
    return np.abs(a.astype(int) - b.astype(int)).max(axis=2) > threshold
