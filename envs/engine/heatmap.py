"""Ball-position heat maps, like the full-match seed's Figure 6 (attack to the right).

One implementation for the leaderboard's plots and for ``soccerzoo heatmap``:
:func:`ball_heatmap` turns ball positions into the fraction of samples per cell of a grid
over the pitch, and :func:`save_heatmaps` draws one or more of them side by side (a before
and after comparison is two) as a PNG, with the pitch lines on top.

Positions are in the attacking team's frame (x towards the goal it attacks), as the
environments report them (``env.details[agent]["match"]["ball_positions"]`` of ``full_match_v0``).
Samples outside the pitch (a ball out for a throw-in) are clipped into the edge cells, so
every sample is counted.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from .geometry import Pitch

__all__ = ["DEFAULT_BINS", "ball_heatmap", "save_heatmaps"]

DEFAULT_BINS = (15, 10)  # cells along the length and the width (2 m squares on the 30 x 20 m league pitch)


def ball_heatmap(positions: np.ndarray, pitch: Pitch, bins: tuple[int, int] = DEFAULT_BINS) -> np.ndarray:
    """The fraction of ``positions`` (shape ``(n, 2)``, metres) in each cell; shape ``(bins[0], bins[1])``,
    index ``[i, j]`` = ``i``-th cell from our goal line, ``j``-th from the right touch line (y = -width/2).

    The fractions sum to 1 (all zeros when ``positions`` is empty).
    """
    positions = np.asarray(positions, dtype=np.float64)
    if positions.ndim != 2 or positions.shape[1] != 2:
        raise ValueError(f"positions must have shape (n, 2), got {positions.shape}")
    if not np.all(np.isfinite(positions)):
        raise ValueError("positions contain NaN or infinite values")
    nx, ny = (int(b) for b in bins)
    if nx < 1 or ny < 1:
        raise ValueError(f"bins must be two positive integers, got {bins!r}")
    if len(positions) == 0:
        return np.zeros((nx, ny))
    half_l, half_w = pitch.length / 2, pitch.width / 2
    x = np.clip(positions[:, 0], -half_l, half_l)
    y = np.clip(positions[:, 1], -half_w, half_w)
    counts, _, _ = np.histogram2d(x, y, bins=(nx, ny), range=((-half_l, half_l), (-half_w, half_w)))
    return counts / len(positions)


def save_heatmaps(
    maps: Mapping[str, np.ndarray],
    pitch: Pitch,
    path: str | os.PathLike[str],
    *,
    title: str | None = None,
    columns: int | None = None,
) -> Path:
    """Draw each ``{panel title: heat map}`` side by side on one colour scale and write a PNG;
    ``columns`` panels a row (default all in one row), filled row by row.

    Needs matplotlib (``pip install soccerzoo[plots]``); the file is written atomically.
    """
    if not maps:
        raise ValueError("save_heatmaps needs at least one heat map")
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as err:  # pragma: no cover - depends on the install
        raise ImportError("heat-map PNGs need matplotlib: pip install 'soccerzoo[plots]'") from err
    from .atomic import atomic_write_bytes

    arrays = {name: np.asarray(m, dtype=np.float64) for name, m in maps.items()}
    for name, m in arrays.items():
        if m.ndim != 2 or not np.all(np.isfinite(m)):
            raise ValueError(f"heat map {name!r} must be a finite 2-D array, got shape {m.shape}")
    if columns is not None and (isinstance(columns, bool) or not isinstance(columns, int) or columns < 1):
        raise ValueError(f"columns must be a positive integer or None, got {columns!r}")
    vmax = max(float(m.max()) for m in arrays.values()) or 1.0
    half_l, half_w = pitch.length / 2, pitch.width / 2
    cols = min(columns or len(arrays), len(arrays))
    rows = -(-len(arrays) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.6 * cols, 3.4 * rows), squeeze=False)
    for ax in axes.ravel()[len(arrays) :]:
        ax.set_visible(False)
    for ax, (name, m) in zip(axes.ravel(), arrays.items()):
        image = ax.imshow(m.T, origin="lower", extent=(-half_l, half_l, -half_w, half_w), cmap="hot_r",
                          vmin=0.0, vmax=vmax, aspect="equal")  # fmt: skip
        _pitch_lines(ax, pitch)
        ax.set_title(name, fontsize=10)
        ax.set_xticks([])
        ax.set_yticks([])
    fig.colorbar(image, ax=axes.ravel().tolist(), fraction=0.025, label="share of samples")
    fig.suptitle(title or "ball position (attack to the right)", fontsize=11)
    import io

    data = io.BytesIO()
    fig.savefig(data, format="png", dpi=110)
    plt.close(fig)
    path = Path(path)
    atomic_write_bytes(path, data.getvalue())
    return path


def _pitch_lines(ax, pitch: Pitch) -> None:
    half_l, half_w = pitch.length / 2, pitch.width / 2
    style = dict(color="0.35", linewidth=0.8)
    ax.plot([-half_l, half_l, half_l, -half_l, -half_l], [-half_w, -half_w, half_w, half_w, -half_w], **style)
    ax.plot([0, 0], [-half_w, half_w], **style)
    t = np.linspace(0, 2 * np.pi, 64)
    ax.plot(pitch.centre_radius * np.cos(t), pitch.centre_radius * np.sin(t), **style)
    for side in (-1, 1):
        x0, x1 = side * half_l, side * (half_l - pitch.penalty_depth)
        w = pitch.penalty_width / 2
        ax.plot([x0, x1, x1, x0], [-w, -w, w, w], **style)
