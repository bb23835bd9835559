"""Scripted control of VSSS robots: steering, the built-in team and the scripted attacker.

Everything here is a batched function over NumPy or torch arrays. The built-in team runs
on the full world state (it drives the robots that are not learning agents); the
scripted attacker is a function of a learning agent's egocentric observation only, so it
can stand in for a policy anywhere a policy goes.

Built-in roles, by team index (the same for both teams):

* 0, *chaser*: goes behind the ball on the line to the goal it attacks and pushes;
* 1, *goalkeeper*: holds its goal line, following where the ball is heading, between
  the posts; clears a ball that comes within 0.12 m in front of it;
* 2, *defender*: in its own half (with a 0.1 m margin) it goes for the ball and pushes it
  toward the other goal; otherwise it waits at the edge of its half, shadowing the ball.

Each role's speed is its full speed times the episode's difficulty (see
:data:`ROLE_SPEED`), so at difficulty 0 every built-in robot stands still.
"""

from __future__ import annotations

from typing import Any

from ..engine.backend import ArrayOps, ops_for
from .config import VSSSConfig, team_sign
from .observations import EGO, decode_egocentric

__all__ = ["ROLE_SPEED", "ROLES", "BuiltinTeam", "steer", "attack_target", "scripted_attacker"]

Array = Any

# Full-difficulty speed of each role, as a fraction of the robots' top speed.
ROLE_SPEED = {"chaser": 0.55, "goalkeeper": 0.8, "defender": 0.55}
ROLES = ("chaser", "goalkeeper", "defender")

_DEFAULT_CONFIG = VSSSConfig()
_BEHIND = 0.09  # how far behind the ball the approach point lies, m
_AROUND = 0.10  # sideways clearance when going around the ball, m
_THROUGH = 0.20  # how far past the ball a push aims, m


def steer(ops: ArrayOps, fwd: Array, left: Array, speed: Array | float, arrive: float = 0.04) -> tuple[Array, Array]:
    """Wheel fractions that drive a differential robot to a point in its own frame.

    ``(fwd, left)`` is the target relative to the robot, with x along its heading. The robot
    drives whichever face (front or back) points closer to the target, turns toward it in
    proportion to the sine of the heading error, and slows within ``arrive`` metres.
    Returns ``(left_wheel, right_wheel)`` in [-1, 1].
    """
    dist = ops.sqrt(fwd * fwd + left * left)
    inv = 1.0 / ops.clamp_min(dist, 1e-6)
    cos_e = fwd * inv
    sin_e = left * inv
    approach = ops.clamp_max(dist * (1.0 / arrive), 1.0)
    v = speed * cos_e * approach
    w = speed * sin_e * ops.unit_sign(cos_e)
    l_wheel = v - w
    r_wheel = v + w
    scale = 1.0 / ops.clamp_min(ops.maximum(ops.abs(l_wheel), ops.abs(r_wheel)), 1.0)
    return l_wheel * scale, r_wheel * scale


def attack_target(ops: ArrayOps, px: Array, py: Array, bx: Array, by: Array, gx: Array | float, gy: Array | float):
    """Where a robot at ``(px, py)`` should drive to push the ball at ``(bx, by)`` toward ``(gx, gy)``.

    Behind the ball and lined up: a point past the ball on the line to the goal. Behind
    but off the line: the approach point behind the ball. In front of or beside the ball:
    the approach point moved sideways, so the robot goes around the ball instead of
    pushing it the wrong way. Any frame works, as long as all points share it.
    """
    ux = gx - bx
    uy = gy - by
    inv = 1.0 / ops.clamp_min(ops.sqrt(ux * ux + uy * uy), 1e-6)
    ux = ux * inv
    uy = uy * inv
    rx = px - bx
    ry = py - by
    along = rx * ux + ry * uy  # negative: the robot is behind the ball
    across = ry * ux - rx * uy
    in_front = ops.positive(along + 0.05)
    lined_up = ops.positive(-0.02 - along) * ops.positive(0.035 - ops.abs(across))
    side = ops.unit_sign(across) * (_AROUND * in_front)
    approach_x = bx - ux * _BEHIND - uy * side
    approach_y = by - uy * _BEHIND + ux * side
    push_x = bx + ux * _THROUGH
    push_y = by + uy * _THROUGH
    return approach_x + lined_up * (push_x - approach_x), approach_y + lined_up * (push_y - approach_y)


class BuiltinTeam:
    """The built-in robots of a simulation: every robot that is not a learning agent.

    All of them are driven in one batched pass (roles differ only in per-robot constants),
    which keeps the cost of a step independent of how many roles are in play.
    """

    def __init__(self, ops: ArrayOps, cfg: VSSSConfig, members: list[int]):
        self.cfg = cfg
        self.index = ops.asarray(members, dtype=ops.xp.int64)
        roles = [ROLES[i % 3] for i in members]
        col = lambda values: ops.asarray(values)[:, None]  # noqa: E731
        self.sign = col([team_sign(i) for i in members])  # world <-> team frame
        self.keeper = col([1.0 if r == "goalkeeper" else 0.0 for r in roles])
        self.defender = col([1.0 if r == "defender" else 0.0 for r in roles])
        self.speed = col([ROLE_SPEED[r] for r in roles])

    def wheels(self, ops: ArrayOps, s: Any) -> tuple[Array, Array]:
        """Wheel fractions ``(k, B)`` of the built-in robots, in the order of ``index``."""
        cfg, pitch, sign = self.cfg, self.cfg.pitch, self.sign
        px, py = s.rx[self.index], s.ry[self.index]
        hc, hs = s.hc[self.index], s.hs[self.index]
        # the team frame: each robot's team attacks +x
        qx, qy = px * sign, py * sign
        cx, cy = s.bx * sign, s.by * sign
        # chasers, and defenders with the ball in their half (0.1 m margin): push it forward;
        ax, ay = attack_target(ops, qx, qy, cx, cy, pitch.half_length, 0.0)
        # defenders with the ball in the other half wait at the edge of their own, shadowing it
        wait = self.defender * ops.positive(cx - 0.1)
        tx = ax + wait * (-0.1 - cfg.robot.radius - ax)
        ty = ay + wait * (ops.clip(cy * 0.5, -0.3, 0.3) - ay)
        # goalkeepers: on their goal line where the ball is heading; a ball within 0.12 m
        # that the keeper has between itself and the other goal is cleared like a chaser would
        reach = pitch.half_goal - 0.02
        line_x = -pitch.half_length + cfg.robot.radius + 0.02
        ky = ops.clip(cy + s.bvy * sign * 0.3, -reach, reach)
        dxb, dyb = cx - qx, cy - qy
        clear = ops.positive(0.12**2 - (dxb * dxb + dyb * dyb)) * ops.positive(dxb - 0.01)
        kx = line_x + clear * (ax - line_x)
        ky = ky + clear * (ay - ky)
        tx = tx + self.keeper * (kx - tx)
        ty = ty + self.keeper * (ky - ty)
        # back to the world frame, then into each robot's own frame
        dx, dy = tx * sign - px, ty * sign - py
        return steer(ops, dx * hc + dy * hs, dy * hc - dx * hs, s.difficulty * self.speed)


def scripted_attacker(obs: Any, cfg: VSSSConfig | None = None) -> Any:
    """A hand-written attacker: a function of egocentric observations ``(..., 21)``.

    It decodes where the ball and the goal it attacks are, relative to itself, and steers
    to :func:`attack_target`. Works on NumPy arrays and torch tensors of any batch shape
    and returns actions ``(..., 2)`` of the same kind. This is the sanity check that the
    task is solvable and the reference row of the leaderboards.
    """
    cfg = _DEFAULT_CONFIG if cfg is None else cfg
    ops = ops_for(obs)
    if obs.shape[-1] != EGO.size:
        raise ValueError(
            f"scripted_attacker needs egocentric observations with {EGO.size} features, got shape {tuple(obs.shape)}"
        )
    ball_f, ball_l, goal_f, goal_l = decode_egocentric(ops, obs, cfg)
    tx, ty = attack_target(ops, 0.0, 0.0, ball_f, ball_l, goal_f, goal_l)  # the agent is its own origin
    l_wheel, r_wheel = steer(ops, tx, ty, 1.0)
    return ops.stack([l_wheel, r_wheel], -1)
