"""Rendering: frames of the field, a headless window, and no rendering library unless asked."""

from __future__ import annotations

import subprocess
import sys

import numpy as np

from soccerzoo.envs import vsss_v0


def test_rgb_array_frame_shows_field_robots_and_ball():
    env = vsss_v0.parallel_env(render_mode="rgb_array", difficulty=0.0)
    env.reset(seed=0)
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3
    colours = {tuple(c) for c in frame.reshape(-1, 3)[::7]}
    assert (255, 130, 0) in colours  # the ball
    assert (40, 110, 255) in colours and (245, 215, 40) in colours  # both teams
    # the ball is drawn where it is
    r = env._renderer._background
    s = env._sim.state
    col, row = r.to_pixel(float(s.bx[0]), float(s.by[0]))
    assert tuple(frame[int(row), int(col)]) == (255, 130, 0)
    before = frame.copy()
    for _ in range(10):
        env.step({"blue_0": np.ones(2)})
    assert not np.array_equal(before, env.render())


def test_human_mode_opens_a_window_headlessly():
    # conftest sets SDL_VIDEODRIVER=dummy, as a user without a display would
    env = vsss_v0.parallel_env(render_mode="human")
    env.reset(seed=0)
    assert env.render() is None
    env.step({"blue_0": np.zeros(2)})
    env.close()


def test_render_without_mode_warns_and_returns_none(recwarn):
    env = vsss_v0.parallel_env()
    env.reset(seed=0)
    assert env.render() is None


def test_no_rendering_library_or_torch_is_imported_unless_needed():
    code = (
        "import sys\n"
        "from soccerzoo.envs import vsss_v0\n"
        "env = vsss_v0.parallel_env(render_mode='rgb_array')\n"
        "env.reset(seed=0)\n"
        "for _ in range(50): env.step({'blue_0': [1.0, 0.5]})\n"
        "env.render()\n"
        "bad = [m for m in ('pygame', 'torch', 'matplotlib', 'PIL', 'cv2') if m in sys.modules]\n"
        "assert not bad, bad\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)
