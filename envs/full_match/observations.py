"""Egocentric observations of the learning players and the global state, over many worlds.

Every agent sees the match in its team's frame (attacking ``+x``; the right team's view is
the world turned by 180 degrees), scaled into [-1, 1]:

====================  ======  ====================================================================
block                 floats  contents
====================  ======  ====================================================================
self                  8       x / 15, y / 10, cos and sin of the heading, vx and vy / 1.5 m/s,
                              standing (1/0), setting up a kick (1/0)
ball                  8       relative x / 30 and y / 20, x / 15, y / 10, height / 2,
                              velocity x and y / 15 m/s, kickable (within reach, in front; 1/0)
teammates             3k      the k nearest: relative x / 30, y / 20, standing (1/0)
opponents             3k      the k nearest, as teammates
play mode             15      one-hot: before kick-off, play on, then ours/theirs for kick-off,
                              kick-in, corner kick, goal kick, free kick, goal (scored/conceded),
                              game over
time                  3       match time / full time, second half (1/0), time in the mode / 15 s
score                 3       ours / 5, theirs / 5, difference / 5 (clipped)
role                  5       one-hot goalkeeper/defender/midfielder/forward, number / 10
====================  ======  ====================================================================

``k = k_nearest`` (default 4): 42 + 6k floats, 66 by default.

The global state (``state()``) is in the simulation frame: ball x / 15, y / 10, height / 2,
velocity / 15 (3); per player (left 0-10, right 0-10) x / 15, y / 10, cos, sin, vx and vy / 1.5,
standing; the play mode one-hot (21 league codes); match time / full time, second half;
score left / 5, right / 5: 6 + 154 + 21 + 2 + 2 = 185 floats.
"""

from __future__ import annotations

import math
from typing import Any

from ..engine.backend import ArrayOps
from .config import NUM_MODES, ROLES, TEAM_SIZE, FullMatchConfig, PlayMode
from .state import NUM_PLAYERS, MatchState

__all__ = ["observation_size", "STATE_SIZE", "Observer", "global_state", "RELATIVE_MODES"]

Array = Any
STATE_SIZE = 6 + 7 * NUM_PLAYERS + NUM_MODES + 4
# team-relative play-mode categories: (name, mode for the left team's view) pairs built below
RELATIVE_MODES = (
    "before_kick_off",
    "play_on",
    "our_kick_off",
    "their_kick_off",
    "our_kick_in",
    "their_kick_in",
    "our_corner_kick",
    "their_corner_kick",
    "our_goal_kick",
    "their_goal_kick",
    "our_free_kick",
    "their_free_kick",
    "goal_scored",
    "goal_conceded",
    "game_over",
)
_PAIRS = (
    ("KICK_OFF", "kick_off"),
    ("KICK_IN", "kick_in"),
    ("CORNER_KICK", "corner_kick"),
    ("GOAL_KICK", "goal_kick"),
    ("FREE_KICK", "free_kick"),
)


def observation_size(k: int) -> int:
    return 8 + 8 + 6 * k + len(RELATIVE_MODES) + 3 + 3 + 5


def _relative_table(left_view: bool) -> list[int]:
    """League mode code -> team-relative category, for the left (True) or the right team."""
    table = [RELATIVE_MODES.index("play_on")] * NUM_MODES
    table[PlayMode.BEFORE_KICK_OFF] = RELATIVE_MODES.index("before_kick_off")
    table[PlayMode.GAME_OVER] = RELATIVE_MODES.index("game_over")
    for upper, lower in _PAIRS:
        ours, theirs = (f"{upper}_LEFT", f"{upper}_RIGHT") if left_view else (f"{upper}_RIGHT", f"{upper}_LEFT")
        table[PlayMode[ours]] = RELATIVE_MODES.index(f"our_{lower}")
        table[PlayMode[theirs]] = RELATIVE_MODES.index(f"their_{lower}")
    scored, conceded = ("GOAL_LEFT", "GOAL_RIGHT") if left_view else ("GOAL_RIGHT", "GOAL_LEFT")
    table[PlayMode[scored]] = RELATIVE_MODES.index("goal_scored")
    table[PlayMode[conceded]] = RELATIVE_MODES.index("goal_conceded")
    return table


class Observer:
    """Builds the observations of the learning players ``rows`` (precomputed index arrays)."""

    def __init__(self, ops: ArrayOps, rows: list[int], cfg: FullMatchConfig, reach: float):
        self.ops, self.rows, self.cfg, self.reach = ops, rows, cfg, reach
        n = len(rows)
        self.size = observation_size(cfg.k_nearest)
        self.sign = ops.asarray([1.0 if r < TEAM_SIZE else -1.0 for r in rows]).reshape(n, 1)
        eye = ops.zeros((len(RELATIVE_MODES), len(RELATIVE_MODES)))
        for i in range(len(RELATIVE_MODES)):
            eye[i, i] = 1.0
        self.mode_onehot = eye
        left, right = _relative_table(True), _relative_table(False)
        self.relative = ops.asarray([[float(v) for v in left], [float(v) for v in right]], dtype=ops.xp.int64)
        self.side_index = ops.asarray([0 if r < TEAM_SIZE else 1 for r in rows], dtype=ops.xp.int64)
        roles = ("goalkeeper", "defender", "midfielder", "forward")
        role = ops.zeros((n, 5, 1))
        for i, r in enumerate(rows):
            role[i, roles.index(ROLES[r % TEAM_SIZE]), 0] = 1.0
            role[i, 4, 0] = (r % TEAM_SIZE) / 10.0
        self.role = role
        # each agent's teammates other than itself, and its opponents, as player indices
        mates = [[p for p in (range(TEAM_SIZE) if r < TEAM_SIZE else range(TEAM_SIZE, 2 * TEAM_SIZE)) if p != r]
                 for r in rows]  # fmt: skip
        opps = [list(range(TEAM_SIZE, 2 * TEAM_SIZE)) if r < TEAM_SIZE else list(range(TEAM_SIZE)) for r in rows]
        self.mates = ops.asarray(mates, dtype=ops.xp.int64)  # (A, 10)
        self.opps = ops.asarray(opps, dtype=ops.xp.int64)  # (A, 11)

    def observe(self, s: MatchState, worlds: Array | None = None) -> Array:
        """``(A, D, B)`` observations (of ``worlds`` only, if given)."""
        ops, cfg, k = self.ops, self.cfg, self.cfg.k_nearest
        if worlds is not None:
            s = _Sub(s, worlds)
        rows, sg = self.rows, self.sign
        n, B = len(rows), s.bx.shape[0]
        px, py = s.x * 1.0, s.y * 1.0  # (22, B)
        x, y = px[rows] * sg, py[rows] * sg
        h = s.h[rows] + (1.0 - sg) * (math.pi / 2)  # the right team sees the world turned by pi
        vx, vy = s.vx[rows] * sg, s.vy[rows] * sg
        standing = ops.to_float(s.down <= 0.0)
        bx, by = s.bx * sg, s.by * sg
        rbx, rby = bx - x, by - y
        out = ops.zeros((n, self.size, B))  # filled block by block (cheaper than stacking)
        cos_h, sin_h = ops.cos(h), ops.sin(h)
        kicking = ops.to_float(s.kick_left[rows] > 0.0)
        own = (x / 15.0, y / 10.0, cos_h, sin_h, vx / 1.5, vy / 1.5, standing[rows], kicking)
        for i, v in enumerate(own):
            out[:, i] = v
        reach = ops.to_float(rbx * rbx + rby * rby <= self.reach * self.reach)
        reach = reach * ops.to_float(rbx * cos_h + rby * sin_h > 0.0)  # in front: kickable
        ball = (rbx / 30.0, rby / 20.0, bx / 15.0, by / 10.0, s.bz * 0.5, s.bvx * sg / 15.0, s.bvy * sg / 15.0, reach)
        for i, v in enumerate(ball):
            out[:, 8 + i] = v
        col = 16
        for group in (self.mates, self.opps):
            gx = px[group] * sg[:, :, None]  # (A, m, B)
            gy = py[group] * sg[:, :, None]
            dx, dy = gx - x[:, None], gy - y[:, None]
            order = (dx * dx + dy * dy).argsort(1)[:, :k]  # (A, k, B)
            out[:, col : col + 3 * k : 3] = ops.take_along(dx, order, 1) / 30.0
            out[:, col + 1 : col + 3 * k : 3] = ops.take_along(dy, order, 1) / 20.0
            out[:, col + 2 : col + 3 * k : 3] = ops.take_along(standing[group], order, 1)
            col += 3 * k
        rel = self.relative[self.side_index[:, None], s.mode[None, :]]  # (A, B)
        modes = len(RELATIVE_MODES)
        onehot = self.mode_onehot[rel]  # (A, B, modes)
        out[:, col : col + modes] = onehot.permute(0, 2, 1) if ops.name == "torch" else onehot.transpose(0, 2, 1)
        col += modes
        full = 2.0 * cfg.half_time_s
        ours = ops.where(sg > 0, s.score_left, s.score_right)
        theirs = ops.where(sg > 0, s.score_right, s.score_left)
        out[:, col] = s.time / full
        out[:, col + 1] = s.second_half
        out[:, col + 2] = ops.clamp_max(s.mode_time / 15.0, 1.0)
        out[:, col + 3] = ours / 5.0
        out[:, col + 4] = theirs / 5.0
        out[:, col + 5] = (ours - theirs) / 5.0
        out[:, col + 6 :] = self.role
        return ops.clip(out, -1.0, 1.0)


def global_state(ops: ArrayOps, s: MatchState, cfg: FullMatchConfig, mode_onehot: Array) -> Array:
    """``(STATE_SIZE, B)`` global state (see the module docs)."""
    standing = ops.to_float(s.down <= 0.0)
    parts = [s.bx[None] / 15.0, s.by[None] / 10.0, s.bz[None] * 0.5, s.bvx[None] / 15.0, s.bvy[None] / 15.0,
             s.bvz[None] / 15.0]  # fmt: skip
    players = ops.stack([s.x / 15.0, s.y / 10.0, ops.cos(s.h), ops.sin(s.h), s.vx / 1.5, s.vy / 1.5, standing], 1)
    parts.append(players.reshape(7 * NUM_PLAYERS, -1))
    parts.append(mode_onehot[s.mode].T)
    full = 2.0 * cfg.half_time_s
    parts += [s.time[None] / full, s.second_half[None], s.score_left[None] / 5.0, s.score_right[None] / 5.0]
    return ops.clip(ops.concat(parts, 0), -1.0, 1.0)


class _Sub:
    """A view of some worlds of a state (the attributes :meth:`Observer.observe` reads)."""

    def __init__(self, s: MatchState, worlds: Array):
        for name in ("x", "y", "h", "vx", "vy", "down", "kick_left"):
            setattr(self, name, getattr(s, name)[:, worlds])
        for name in ("bx", "by", "bz", "bvx", "bvy", "mode", "time", "second_half", "mode_time", "score_left",
                     "score_right"):  # fmt: skip
            setattr(self, name, getattr(s, name)[worlds])
