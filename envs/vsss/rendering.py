"""Top-down frames of a VSSS world (NumPy only; see :mod:`soccerzoo.envs.engine.render`)."""

from __future__ import annotations

import numpy as np

from ..engine.render import Canvas, draw_pitch
from .config import N_ROBOTS, VSSSConfig

__all__ = ["FieldRenderer"]

FIELD = (24, 24, 24)
LINES = (225, 225, 225)
TEAM = {"blue": (40, 110, 255), "yellow": (245, 215, 40)}
BODY = (60, 60, 60)
BALL = (255, 130, 0)
ID_INK = (10, 10, 10)


class FieldRenderer:
    """Draws world ``b`` of a :class:`~soccerzoo.envs.vsss.world.VSSSState` as an RGB image."""

    def __init__(self, cfg: VSSSConfig, pixels_per_metre: int = 400):
        self.cfg = cfg
        p = cfg.pitch
        margin = p.goal_depth + 0.05
        width = int(round((p.length + 2 * margin) * pixels_per_metre))
        height = int(round((p.width + 0.1) * pixels_per_metre))
        self._background = Canvas(
            width,
            height,
            (-p.half_length - margin, p.half_length + margin),
            (-p.half_width - 0.05, p.half_width + 0.05),
        )
        self._draw_field(self._background)

    def _draw_field(self, c: Canvas) -> None:
        draw_pitch(c, self.cfg.pitch, 0.006, FIELD, LINES, (10, 10, 10))

    def frame(self, s, world: int = 0) -> np.ndarray:
        """An ``(H, W, 3)`` uint8 image of world ``world``."""
        c = self._background.copy()
        r = self.cfg.robot.radius
        rx, ry, hc, hs = (_to_numpy(a[:, world]) for a in (s.rx, s.ry, s.hc, s.hs))
        for i in range(N_ROBOTS):
            team = TEAM["blue" if i < 3 else "yellow"]
            x, y = float(rx[i]), float(ry[i])
            c.circle(x, y, r, BODY)
            c.circle(x, y, r * 0.72, team)
            c.circle(x + hc[i] * r * 0.8, y + hs[i] * r * 0.8, r * 0.18, LINES)  # the front
            c.text(x, y, str(i % 3), r * 0.9, ID_INK)
        c.circle(float(s.bx[world]), float(s.by[world]), self.cfg.ball.radius, BALL)
        return c.image


def _to_numpy(a) -> np.ndarray:
    """One world's values (a NumPy array or a torch tensor on any device) as NumPy."""
    return a if isinstance(a, np.ndarray) else a.detach().cpu().numpy()
