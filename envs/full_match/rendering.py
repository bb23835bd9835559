"""Top-down frames of a full match (NumPy only; see :mod:`soccerzoo.envs.engine.render`).

Drawn in the physical frame: in the second half the teams have changed ends, so the
simulation frame (left team always attacking ``+x``) is turned back by 180 degrees. Players
are boxes in their team's colour (goalkeepers lighter) with a mark at the front, lying
players long and flat; the ball grows with its height; the score is written above the pitch.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..engine.render import Canvas, draw_pitch, oriented_box
from .config import TEAM_SIZE, FullMatchConfig

__all__ = ["MatchRenderer"]

FIELD = (34, 110, 48)
LINES = (235, 235, 235)
OUTSIDE = (28, 80, 38)
LEFT, LEFT_KEEPER = (40, 110, 255), (120, 190, 255)
RIGHT, RIGHT_KEEPER = (230, 60, 50), (255, 160, 80)
BALL = (255, 255, 255)
FRONT = (15, 15, 15)


class MatchRenderer:
    """Draws one world of a full match (:attr:`.simulation.FullMatchSimulation.state`) as an RGB image."""

    def __init__(self, cfg: FullMatchConfig, pixels_per_metre: int = 24):
        self.cfg = cfg
        p = cfg.pitch
        x0, x1 = -p.half_length - p.goal_depth - 0.5, p.half_length + p.goal_depth + 0.5
        y0, y1 = -p.half_width - 0.7, p.half_width + 2.0
        self._background = Canvas(int((x1 - x0) * pixels_per_metre), int((y1 - y0) * pixels_per_metre), (x0, x1),
                                  (y0, y1))  # fmt: skip
        draw_pitch(self._background, p, 0.08, FIELD, LINES, OUTSIDE)

    def frame(self, state: Any, world: int) -> np.ndarray:
        """An ``(H, W, 3)`` uint8 image of world ``world``."""
        w = state.world(world)
        turn = -1.0 if w["second_half"] > 0 else 1.0
        c = self._background.copy()
        spec = self.cfg.player
        for i in range(2 * TEAM_SIZE):
            left = i < TEAM_SIZE
            colour = (LEFT_KEEPER if i == 0 else LEFT) if left else (RIGHT_KEEPER if i == TEAM_SIZE else RIGHT)
            x, y = turn * float(w["x"][i]), turn * float(w["y"][i])
            h = float(w["h"][i]) + (math.pi if turn < 0 else 0.0)
            if w["down"][i] > 0:
                c.polygon(oriented_box(x, y, h, spec.height, spec.width), colour)
            else:
                c.polygon(oriented_box(x, y, h, spec.depth * 1.5, spec.width * 1.5), colour)
                c.circle(x + math.cos(h) * spec.depth * 0.6, y + math.sin(h) * spec.depth * 0.6, 0.06, FRONT)
        r = self.cfg.ball.radius
        bz = float(w["bz"])
        c.circle(turn * float(w["bx"]), turn * float(w["by"]), r * 2.5 * (1.0 + 0.5 * min(bz, 3.0)), BALL)
        top = self.cfg.pitch.half_width + 1.1
        # the score of the team playing on the left of the picture first
        first, second = (w["score_left"], w["score_right"]) if turn > 0 else (w["score_right"], w["score_left"])
        c.text(-2.0, top, str(int(first)), 1.2, LEFT if turn > 0 else RIGHT)
        c.text(2.0, top, str(int(second)), 1.2, RIGHT if turn > 0 else LEFT)
        return c.image
