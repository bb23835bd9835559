"""Dependency-free rendering: a small NumPy rasteriser for top-down pitch views.

Shapes are filled by testing pixel centres (with 2x2 supersampling along edges for a
smooth look), so no drawing library is imported for ``render_mode="rgb_array"``. A window
for ``render_mode="human"`` comes from :class:`Window`, which imports pygame only when it is
first shown.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

__all__ = ["Canvas", "Window", "DIGITS", "draw_pitch", "oriented_box"]

Color = tuple[int, int, int]

# 3 x 5 bitmap digits, row by row (1 = ink)
DIGITS = {
    "0": ("111", "101", "101", "101", "111"),
    "1": ("010", "110", "010", "010", "111"),
    "2": ("111", "001", "111", "100", "111"),
    "3": ("111", "001", "111", "001", "111"),
    "4": ("101", "101", "111", "001", "001"),
    "5": ("111", "100", "111", "001", "111"),
    "6": ("111", "100", "111", "101", "111"),
    "7": ("111", "001", "010", "010", "010"),
    "8": ("111", "101", "111", "101", "111"),
    "9": ("111", "101", "111", "001", "111"),
}


class Canvas:
    """An RGB image of a rectangle of the world, ``x`` to the right and ``y`` up.

    Args:
        width, height: image size in pixels.
        x_range, y_range: world coordinates shown (metres).
    """

    def __init__(self, width: int, height: int, x_range: tuple[float, float], y_range: tuple[float, float]):
        if width < 8 or height < 8:
            raise ValueError(f"canvas must be at least 8 x 8 pixels, got {width} x {height}")
        self.width = int(width)
        self.height = int(height)
        self.x0, x1 = x_range
        y0, self.y1 = y_range
        self.scale = min(self.width / (x1 - self.x0), self.height / (self.y1 - y0))
        self.image = np.zeros((self.height, self.width, 3), dtype=np.uint8)

    # -- coordinates ---------------------------------------------------------------------
    def to_pixel(self, x: float, y: float) -> tuple[float, float]:
        """World point to (column, row) in pixels (fractional)."""
        return (x - self.x0) * self.scale, (self.y1 - y) * self.scale

    def copy(self) -> Canvas:
        other = object.__new__(Canvas)
        other.__dict__.update(self.__dict__)
        other.image = self.image.copy()
        return other

    # -- primitives ------------------------------------------------------------------------
    def fill(self, color: Color) -> None:
        self.image[:] = color

    def _blend(self, r0: int, c0: int, coverage: np.ndarray, color: Color) -> None:
        if coverage.size == 0:
            return
        region = self.image[r0 : r0 + coverage.shape[0], c0 : c0 + coverage.shape[1]].astype(np.float32)
        alpha = coverage[..., None]
        region = region * (1.0 - alpha) + np.asarray(color, dtype=np.float32) * alpha
        self.image[r0 : r0 + coverage.shape[0], c0 : c0 + coverage.shape[1]] = region.astype(np.uint8)

    def _window(self, cols: np.ndarray, rows: np.ndarray, pad: float) -> tuple[int, int, int, int] | None:
        c0 = max(int(math.floor(cols.min() - pad)), 0)
        c1 = min(int(math.ceil(cols.max() + pad)) + 1, self.width)
        r0 = max(int(math.floor(rows.min() - pad)), 0)
        r1 = min(int(math.ceil(rows.max() + pad)) + 1, self.height)
        if c0 >= c1 or r0 >= r1:
            return None
        return c0, c1, r0, r1

    def polygon(self, points: Sequence[tuple[float, float]], color: Color) -> None:
        """Fill a convex polygon given in world coordinates (either winding)."""
        pix = np.array([self.to_pixel(x, y) for x, y in points], dtype=np.float64)
        box = self._window(pix[:, 0], pix[:, 1], 1.0)
        if box is None:
            return
        c0, c1, r0, r1 = box
        # 2 x 2 samples per pixel
        offs = np.array([0.25, 0.75])
        cc = (np.arange(c0, c1)[:, None] + offs[None, :]).reshape(-1)
        rr = (np.arange(r0, r1)[:, None] + offs[None, :]).reshape(-1)
        px, py = np.meshgrid(cc, rr)
        area = np.sum(pix[:, 0] * np.roll(pix[:, 1], -1) - np.roll(pix[:, 0], -1) * pix[:, 1])
        inside = np.ones(px.shape, dtype=bool)
        for (ax, ay), (bx, by) in zip(pix, np.roll(pix, -1, axis=0)):
            cross = (bx - ax) * (py - ay) - (by - ay) * (px - ax)
            inside &= cross * area >= 0
        cover = inside.reshape(r1 - r0, 2, c1 - c0, 2).mean(axis=(1, 3))
        self._blend(r0, c0, cover, color)

    def circle(self, x: float, y: float, radius: float, color: Color) -> None:
        """Fill a disc of ``radius`` metres, anti-aliased over one pixel."""
        cx, cy = self.to_pixel(x, y)
        rad = max(radius * self.scale, 0.5)
        box = self._window(np.array([cx - rad, cx + rad]), np.array([cy - rad, cy + rad]), 1.0)
        if box is None:
            return
        c0, c1, r0, r1 = box
        cols = np.arange(c0, c1) + 0.5
        rows = np.arange(r0, r1) + 0.5
        dist = np.sqrt((cols[None, :] - cx) ** 2 + (rows[:, None] - cy) ** 2)
        self._blend(r0, c0, np.clip(rad - dist + 0.5, 0.0, 1.0), color)

    def line(self, x0: float, y0: float, x1: float, y1: float, width: float, color: Color) -> None:
        """A straight stroke ``width`` metres wide."""
        dx, dy = x1 - x0, y1 - y0
        length = math.hypot(dx, dy)
        if length == 0:
            return
        nx, ny = -dy / length * width / 2, dx / length * width / 2
        self.polygon([(x0 + nx, y0 + ny), (x1 + nx, y1 + ny), (x1 - nx, y1 - ny), (x0 - nx, y0 - ny)], color)

    def ring(self, x: float, y: float, radius: float, width: float, color: Color, segments: int = 48) -> None:
        """A circle outline."""
        for k in range(segments):
            a0 = 2 * math.pi * k / segments
            a1 = 2 * math.pi * (k + 1) / segments
            self.line(
                x + radius * math.cos(a0), y + radius * math.sin(a0),
                x + radius * math.cos(a1), y + radius * math.sin(a1), width, color,
            )  # fmt: skip

    def text(self, x: float, y: float, label: str, height: float, color: Color) -> None:
        """Digits centred on ``(x, y)``, ``height`` metres tall (other characters are skipped)."""
        glyphs = [DIGITS[ch] for ch in label if ch in DIGITS]
        if not glyphs:
            return
        cell = height / 5
        total = len(glyphs) * 4 * cell - cell
        left = x - total / 2
        top = y + height / 2
        for g, glyph in enumerate(glyphs):
            for r, row in enumerate(glyph):
                for c, ink in enumerate(row):
                    if ink == "1":
                        gx = left + (g * 4 + c) * cell
                        gy = top - r * cell
                        self.polygon([(gx, gy), (gx + cell, gy), (gx + cell, gy - cell), (gx, gy - cell)], color)


def oriented_box(x: float, y: float, heading: float, length: float, width: float) -> list[tuple[float, float]]:
    """Corners of a ``length`` x ``width`` rectangle centred at ``(x, y)``, long side along ``heading``."""
    c, s = math.cos(heading), math.sin(heading)
    hl, hw = length / 2, width / 2
    return [(x + c * dx - s * dy, y + s * dx + c * dy) for dx, dy in ((hl, hw), (-hl, hw), (-hl, -hw), (hl, -hw))]


def draw_pitch(c: Canvas, pitch, line_width: float, field: Color, lines: Color, outside: Color) -> None:
    """Draw ``pitch`` (a :class:`~soccerzoo.envs.engine.geometry.Pitch`): its surface, goal boxes and lines.

    A walled pitch is outlined by its walls (corner triangles included), an open one by its
    touch and goal lines.
    """
    c.fill(outside)
    hl, hw, hg = pitch.half_length, pitch.half_width, pitch.half_goal
    outline = pitch.wall_outline() if pitch.walled else [(-hl, -hw), (hl, -hw), (hl, hw), (-hl, hw)]
    c.polygon(outline, field)
    for sign in (1.0, -1.0):
        gx = sign * (hl + pitch.goal_depth)
        c.polygon([(sign * hl, -hg), (gx, -hg), (gx, hg), (sign * hl, hg)], field)
    w = line_width
    for a, b in zip(outline, outline[1:] + outline[:1]):
        c.line(*a, *b, w, lines)
    c.line(0.0, -hw, 0.0, hw, w, lines)
    c.ring(0.0, 0.0, pitch.centre_radius, w, lines)
    for sign in (1.0, -1.0):
        gx = sign * (hl + pitch.goal_depth)
        c.line(sign * hl, hg, gx, hg, w, lines)
        c.line(gx, hg, gx, -hg, w, lines)
        c.line(gx, -hg, sign * hl, -hg, w, lines)
        px = sign * (hl - pitch.penalty_depth)
        pw = pitch.penalty_width / 2
        c.line(sign * hl, pw, px, pw, w, lines)
        c.line(px, pw, px, -pw, w, lines)
        c.line(px, -pw, sign * hl, -pw, w, lines)


class Window:
    """A desktop window showing RGB frames (pygame, imported on first use)."""

    def __init__(self, title: str, fps: float):
        self.title = title
        self.fps = fps
        self._pygame = None
        self._screen = None
        self._clock = None

    def show(self, frame: np.ndarray) -> None:
        if self._pygame is None:
            try:
                import pygame
            except ImportError as err:
                raise ImportError(
                    'render_mode="human" needs pygame: pip install "soccerzoo[render]" '
                    '(render_mode="rgb_array" needs nothing extra)'
                ) from err
            try:
                pygame.display.init()
                self._screen = pygame.display.set_mode((frame.shape[1], frame.shape[0]))
            except pygame.error as err:
                raise RuntimeError(
                    f'render_mode="human" could not open a window ({err}); on a machine without a '
                    'display use render_mode="rgb_array", or set SDL_VIDEODRIVER=dummy'
                ) from err
            pygame.display.set_caption(self.title)
            self._clock = pygame.time.Clock()
            self._pygame = pygame
        pygame = self._pygame
        pygame.event.pump()
        surface = pygame.surfarray.make_surface(np.ascontiguousarray(frame.transpose(1, 0, 2)))
        self._screen.blit(surface, (0, 0))
        pygame.display.flip()
        self._clock.tick(self.fps)

    def close(self) -> None:
        if self._pygame is not None:
            self._pygame.display.quit()
            self._pygame = None
            self._screen = None
