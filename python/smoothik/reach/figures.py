"""Figures of a map (matplotlib, Agg): slices of the reachability index through
the sphere's centre and a 3-D view of the reachable voxels (cut away at the
centre's y, so the inside shows).

Axes are world-frame metres; colour is the index in [0, 1]. Written into
``out/figures/`` as ``index_xy.png``, ``index_xz.png``, ``index_yz.png`` and
``view3d.png`` (a planar map gets ``index_xy.png`` only).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np


def _slice(mp, axes: str) -> tuple[np.ndarray, tuple[float, float, float, float]]:
    """The index on the plane through the centre spanned by ``axes`` (e.g. ``"xz"``),
    as an image ``(n, n)`` (rows: second axis) and its extent [m]."""
    g = mp.grid
    n = 2 * g.half + 1
    off = g.resolution * (np.arange(n) - g.half)
    a, b = ("xyz".index(axes[0]), "xyz".index(axes[1]))
    A, B = np.meshgrid(off, off)
    pts = np.tile(np.asarray(g.centre), (n * n, 1))
    pts[:, a] += A.ravel()
    pts[:, b] += B.ravel()
    img = mp.index(pts).reshape(n, n)
    c = g.centre
    h = g.resolution * (g.half + 0.5)
    return img, (c[a] - h, c[a] + h, c[b] - h, c[b] + h)


def _planes(planar: bool) -> list[str]:
    return ["xy"] if planar else ["xy", "xz", "yz"]


def figure_files(planar: bool) -> list[str]:
    """The figures a map writes (:func:`draw_figures`), relative to its folder."""
    view = [] if planar else ["figures/view3d.png"]
    return [f"figures/index_{axes}.png" for axes in _planes(planar)] + view


def draw_figures(out: Path) -> list[str]:
    """Draw the figures of the map in ``out``; returns their paths relative to ``out``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from smoothik.reach.map import load

    out = Path(out)
    mp = load(out)
    (out / "figures").mkdir(exist_ok=True)
    written = []
    for axes in _planes(mp.grid.planar):
        img, extent = _slice(mp, axes)
        fig, ax = plt.subplots(figsize=(5, 4.2))
        im = ax.imshow(img, origin="lower", extent=extent, vmin=0, vmax=1, cmap="viridis")
        fig.colorbar(im, ax=ax, label="reachability index")
        ax.set_xlabel(f"{axes[0]} [m]")
        ax.set_ylabel(f"{axes[1]} [m]")
        source = mp.params.robot or ("mjcf" if mp.params.mjcf else "urdf")
        ax.set_title(f"{source}: index, {axes} slice through the centre")
        name = f"figures/index_{axes}.png"
        fig.savefig(out / name, dpi=110, bbox_inches="tight", metadata={"Software": None})
        plt.close(fig)
        written.append(name)
    if not mp.grid.planar:
        v = mp.voxels
        keep = (v["index"] > 0) & (v["y"] <= mp.grid.centre[1] + 1e-9)  # cutaway: y <= centre
        fig = plt.figure(figsize=(5.5, 4.5))
        ax = fig.add_subplot(projection="3d")
        sc = ax.scatter(
            v["x"][keep], v["y"][keep], v["z"][keep], c=v["index"][keep], s=4, vmin=0, vmax=1
        )
        fig.colorbar(sc, ax=ax, label="reachability index", shrink=0.7, pad=0.12)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_zlabel("z [m]")
        ax.set_title("reachable voxels, cut at the centre's y")
        fig.savefig(out / "figures/view3d.png", dpi=110, metadata={"Software": None})
        plt.close(fig)
        written.append("figures/view3d.png")
    return written
