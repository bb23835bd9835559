"""Top-down frames of the corner kick (NumPy only; see :mod:`soccerzoo.envs.engine.render`).

The view shows the attacking third in the world frame (the corner on the side it was
played). Players are boxes in their team's colour with a mark at the front, lying players
are drawn long and flat; the ball has a shadow on the ground and grows with its height, so
that lofted balls read at a glance.
"""

from __future__ import annotations

import math

import numpy as np

from ..engine.render import Canvas, draw_pitch, oriented_box
from .config import CornerKickConfig
from .simulation import CornerKickSimulation

__all__ = ["CornerRenderer"]

FIELD = (34, 110, 48)
LINES = (235, 235, 235)
OUTSIDE = (28, 80, 38)
TEAM = {"attack": (40, 110, 255), "defence": (230, 60, 50), "goalkeeper": (250, 200, 40)}
BALL = (255, 255, 255)
SHADOW = (20, 60, 28)
FRONT = (15, 15, 15)


class CornerRenderer:
    """Draws a :class:`~.simulation.CornerKickSimulation` as an RGB image."""

    def __init__(self, cfg: CornerKickConfig, pixels_per_metre: int = 40):
        self.cfg = cfg
        p = cfg.pitch
        x0, x1 = p.half_length - 9.0, p.half_length + p.goal_depth + 0.6
        y0, y1 = -p.half_width + 2.5, p.half_width - 2.5
        self._background = Canvas(int((x1 - x0) * pixels_per_metre), int((y1 - y0) * pixels_per_metre), (x0, x1),
                                  (y0, y1))  # fmt: skip
        draw_pitch(self._background, p, 0.08, FIELD, LINES, OUTSIDE)
        for sign in (1.0, -1.0):  # posts, seen from above
            self._background.circle(p.half_length, sign * p.half_goal, p.post_radius * 2, LINES)

    @property
    def canvas(self) -> Canvas:
        return self._background

    def frame(self, sim: CornerKickSimulation, side: int) -> np.ndarray:
        """An ``(H, W, 3)`` uint8 image; ``side`` mirrors the canonical frame into the world."""
        c = self._background.copy()
        spec = self.cfg.player
        for p in sim.players:
            colour = TEAM["attack"] if p.attacker else TEAM["goalkeeper" if p.role == "goalkeeper" else "defence"]
            y, h = side * p.y, side * p.h
            if p.fallen:
                fall = side * p.fall_dir
                cx = p.x + math.cos(fall) * (spec.height / 2 - spec.depth / 2)
                cy = y + math.sin(fall) * (spec.height / 2 - spec.depth / 2)
                c.polygon(oriented_box(cx, cy, fall, spec.height, spec.width), colour)
            else:
                c.polygon(oriented_box(p.x, y, h, spec.depth, spec.width), colour)
                c.circle(p.x + math.cos(h) * spec.depth * 0.4, y + math.sin(h) * spec.depth * 0.4, 0.04, FRONT)
        s = sim.ball
        r = self.cfg.ball.radius
        bx, by = s[0], side * s[1]
        if s[2] > 2 * r:
            c.circle(bx + 0.3 * s[2], by - 0.3 * s[2], r * 1.5, SHADOW)
        c.circle(bx, by, r * 1.8 * (1.0 + 0.5 * min(s[2], 3.0)), BALL)
        return c.image
