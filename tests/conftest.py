"""Shared test setup: headless rendering, one torch thread, small helpers."""

from __future__ import annotations

import os

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")  # render_mode="human" without a display
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

try:
    import torch

    torch.set_num_threads(1)
except ImportError:  # the environment tests run without torch
    torch = None


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(1234)


def random_actions(rng: np.random.Generator, agents) -> dict:
    return {a: rng.uniform(-1, 1, 2).astype(np.float32) for a in agents}
