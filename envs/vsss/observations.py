"""Observations of the VSSS environment: egocentric (the seed's Table I), rSoccer's, global.

Every builder takes the batched state and returns ``(A, D, B)`` (agents, features,
worlds). All observations are in the observing team's frame: yellow sees the world turned
by pi, so every agent attacks +x and one policy can play either side.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from ..engine.backend import ArrayOps
from .config import N_ROBOTS, VSSSConfig, team_sign

__all__ = ["EGO", "RSOCCER_SIZE", "STATE_SIZE", "ObservationLayout", "decode_egocentric"]

Array = Any


@dataclass(frozen=True)
class ObservationLayout:
    """Feature names of the egocentric observation, in order."""

    names: tuple[str, ...]

    @property
    def size(self) -> int:
        return len(self.names)

    def index(self, name: str) -> int:
        return self.names.index(name)


EGO = ObservationLayout(
    (
        "ball_distance",
        "ball_angle",
        "goal_distance",
        "goal_angle",
        *(
            f"{kind}_{i}_{what}"
            for kind, n in (("teammate", 2), ("opponent", 3))
            for i in range(n)
            for what in ("distance", "angle")
        ),
        "heading_sin",
        "heading_cos",
        "ball_vx",
        "ball_vy",
        "vx",
        "vy",
        "angular_velocity",
    )
)
RSOCCER_SIZE = 40
STATE_SIZE = 4 + 7 * N_ROBOTS + 1
RSOCCER_BOUND = 1.2  # rSoccer's NORM_BOUNDS
_RSOCCER_HALF_TRACK = 0.04  # rSoccer normalises angular speed by rad2deg(max_v / 0.04) = 1716 deg/s


def rsoccer_scales(cfg: VSSSConfig) -> tuple[float, float, float]:
    """rSoccer's normalisation factors for positions, velocities and angular velocities.

    Positions by max(W/2, L/2 + penalty depth) (0.9 m), velocities by the wheel speed cap
    (1.198 m/s), angular velocities by max_v / 0.04 rad/s (1716 deg/s).
    """
    p, v = cfg.pitch, cfg.robot.max_wheel_speed
    return 1.0 / max(p.half_width, p.half_length + p.penalty_depth), 1.0 / v, _RSOCCER_HALF_TRACK / v


class Observer:
    """Builds the observations of a fixed set of learning robots (precomputed indices)."""

    def __init__(self, ops: ArrayOps, cfg: VSSSConfig, controlled: list[int]):
        self.ops = ops
        self.cfg = cfg
        n = len(controlled)
        blue = [0, 1, 2]
        yellow = [3, 4, 5]
        own, others, opponents = [], [], []
        for i in controlled:
            team, opp = (blue, yellow) if i < 3 else (yellow, blue)
            mates = [j for j in team if j != i]
            own.append([i, *mates])
            others.append([*mates, *opp])
            opponents.append(list(opp))
        index = ops.xp.int64
        self.idx = ops.asarray(controlled, dtype=index)  # (A,) robot index of each agent
        self.others = ops.asarray(others, dtype=index)  # (A, 5): teammates, then opponents
        self.own = ops.asarray(own, dtype=index)  # (A, 3): the agent first
        self.opponents = ops.asarray(opponents, dtype=index)  # (A, 3)
        self.sign = ops.asarray([team_sign(i) for i in controlled])[:, None]  # (A, 1)
        self.goal_x = self.sign * cfg.pitch.half_length  # goal each agent attacks, world x
        r = cfg.robot
        self.inv_dist = 1.0 / cfg.pitch.diagonal
        self.inv_ball_v = 1.0 / (2.0 * r.max_wheel_speed)
        self.inv_v = 1.0 / r.max_wheel_speed
        self.inv_w = 1.0 / r.max_angular_speed
        self.n = n

    # -- the seed's Table I -------------------------------------------------------------
    def egocentric(self, s: Any) -> Array:
        ops, sign = self.ops, self.sign
        ax = s.rx[self.idx]  # (A, B)
        ay = s.ry[self.idx]
        hc = s.hc[self.idx][:, None]
        hs = s.hs[self.idx][:, None]
        relx = ops.concat([(s.bx - ax)[:, None], (self.goal_x - ax)[:, None], s.rx[self.others] - ax[:, None]], 1)
        rely = ops.concat([(s.by - ay)[:, None], (0.0 - ay)[:, None], s.ry[self.others] - ay[:, None]], 1)
        fwd = relx * hc + rely * hs  # (A, 7, B) in the agent's frame
        left = rely * hc - relx * hs
        out = ops.zeros((self.n, EGO.size, fwd.shape[-1]))
        out[:, 0:14:2] = ops.sqrt(fwd * fwd + left * left) * self.inv_dist  # distance, angle per target
        out[:, 1:14:2] = ops.atan2(left, fwd) * (1.0 / math.pi)
        out[:, 14] = s.hs[self.idx] * sign
        out[:, 15] = s.hc[self.idx] * sign
        out[:, 16] = s.bvx * sign * self.inv_ball_v
        out[:, 17] = s.bvy * sign * self.inv_ball_v
        out[:, 18] = s.rvx[self.idx] * sign * self.inv_v
        out[:, 19] = s.rvy[self.idx] * sign * self.inv_v
        out[:, 20] = s.spin[self.idx] * self.inv_w
        return ops.clip(out, -1.0, 1.0)

    # -- rSoccer VSS-v0's 40 floats -------------------------------------------------------
    def rsoccer(self, s: Any) -> Array:
        ops, sign = self.ops, self.sign[:, :, None]
        pos, vel, ang = rsoccer_scales(self.cfg)
        s1 = self.sign
        ball = ops.stack([s.bx * s1 * pos, s.by * s1 * pos, s.bvx * s1 * vel, s.bvy * s1 * vel], 1)  # (A, 4, B)
        o, p = self.own, self.opponents
        mine = ops.stack(
            [
                s.rx[o] * sign * pos,
                s.ry[o] * sign * pos,
                s.hs[o] * sign,
                s.hc[o] * sign,
                s.rvx[o] * sign * vel,
                s.rvy[o] * sign * vel,
                s.spin[o] * ang,
            ],
            2,
        )  # (A, 3, 7, B)
        theirs = ops.stack(
            [s.rx[p] * sign * pos, s.ry[p] * sign * pos, s.rvx[p] * sign * vel, s.rvy[p] * sign * vel, s.spin[p] * ang],
            2,
        )  # (A, 3, 5, B)
        b = ball.shape[-1]
        out = ops.concat([ball, mine.reshape(self.n, 21, b), theirs.reshape(self.n, 15, b)], 1)
        return ops.clip(out, -RSOCCER_BOUND, RSOCCER_BOUND)


def global_state(ops: ArrayOps, s: Any, cfg: VSSSConfig) -> Array:
    """World-frame state for centralised critics, ``(47, B)``.

    Ball x, y, vx, vy; then per robot (blue 0..2, yellow 0..2) x, y, sin, cos, vx, vy,
    angular velocity; then the fraction of ``max_cycles`` elapsed. Scaled as ``rsoccer``.
    """
    pos, vel, ang = rsoccer_scales(cfg)
    ball = ops.stack([s.bx * pos, s.by * pos, s.bvx * vel, s.bvy * vel], 0)
    robots = ops.stack([s.rx * pos, s.ry * pos, s.hs, s.hc, s.rvx * vel, s.rvy * vel, s.spin * ang], 1)  # (6, 7, B)
    b = ball.shape[-1]
    time = (ops.to_float(s.steps) * (1.0 / cfg.max_cycles))[None]
    return ops.clip(ops.concat([ball, robots.reshape(7 * N_ROBOTS, b), time], 0), -RSOCCER_BOUND, RSOCCER_BOUND)


def decode_egocentric(ops: ArrayOps, obs: Array, cfg: VSSSConfig) -> tuple[Array, Array, Array, Array]:
    """Ball and attacked goal relative to the agent, ``(ball_fwd, ball_left, goal_fwd, goal_left)``,
    in metres, from egocentric observations ``(..., 21)``."""
    scale = cfg.pitch.diagonal
    bd = obs[..., 0] * scale
    ba = obs[..., 1] * math.pi
    gd = obs[..., 2] * scale
    ga = obs[..., 3] * math.pi
    return bd * ops.cos(ba), bd * ops.sin(ba), gd * ops.cos(ga), gd * ops.sin(ga)
