"""Ball-position heat maps: shares per cell, clipping at the pitch edge, bad input, the PNG."""

from __future__ import annotations

import numpy as np
import pytest

from soccerzoo.envs.engine.geometry import ROBOCUP_3D
from soccerzoo.envs.engine.heatmap import ball_heatmap, save_heatmaps


def test_shares_land_in_the_right_cells():
    # 30 x 20 m pitch, 15 x 10 cells of 2 m: (-15, -10) is cell [0, 0], (14.9, 9.9) cell [14, 9]
    positions = np.array([[-15.0, -10.0], [-14.0, -9.0], [14.9, 9.9], [0.5, 0.5]])
    heat = ball_heatmap(positions, ROBOCUP_3D)
    assert heat.shape == (15, 10)
    assert heat[0, 0] == pytest.approx(0.5) and heat[14, 9] == pytest.approx(0.25) and heat[7, 5] == pytest.approx(0.25)
    assert heat.sum() == pytest.approx(1.0)


def test_balls_off_the_pitch_count_in_the_edge_cells():
    heat = ball_heatmap(np.array([[20.0, 0.5], [-3.0, -30.0]]), ROBOCUP_3D, bins=(3, 2))
    assert heat[2, 1] == pytest.approx(0.5)  # beyond our attacking goal line: the last column
    assert heat[1, 0] == pytest.approx(0.5)  # far over the right touch line: the first row
    assert ball_heatmap(np.zeros((0, 2)), ROBOCUP_3D).sum() == 0.0


@pytest.mark.parametrize(
    "positions, bins, message",
    [
        (np.zeros((3, 3)), (15, 10), r"shape \(n, 2\)"),
        (np.array([[np.nan, 0.0]]), (15, 10), "NaN"),
        (np.zeros((1, 2)), (0, 10), "bins"),
    ],
)
def test_bad_input_is_refused(positions, bins, message):
    with pytest.raises(ValueError, match=message):
        ball_heatmap(positions, ROBOCUP_3D, bins)


def test_before_and_after_side_by_side_png(tmp_path):
    pytest.importorskip("matplotlib")
    rng = np.random.default_rng(0)
    before = ball_heatmap(rng.normal(-5, 3, (500, 2)), ROBOCUP_3D)
    after = ball_heatmap(rng.normal(5, 3, (500, 2)), ROBOCUP_3D)
    path = save_heatmaps({"before": before, "after": after}, ROBOCUP_3D, tmp_path / "sub" / "heat.png")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert [p.name for p in path.parent.iterdir()] == ["heat.png"]  # written atomically, nothing left over
    with pytest.raises(ValueError, match="at least one"):
        save_heatmaps({}, ROBOCUP_3D, tmp_path / "none.png")
    with pytest.raises(ValueError, match="finite 2-D"):
        save_heatmaps({"bad": np.array([1.0, np.inf])}, ROBOCUP_3D, tmp_path / "bad.png")
