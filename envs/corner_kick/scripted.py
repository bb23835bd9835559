"""Reference policies for the corner kick: the scripted set play and uniform random actions.

The scripted set play (macro mode) is the sanity check and a leaderboard row: the kicker runs
to a spot 1.3 m out from the goal line on the near-post side, turned toward the far post; the
crosser plays the ball half a metre in front of that spot, so that the kicker finds it between
itself and the goal, and the kicker shoots (or walks the ball) just inside the far post. Both
work from their observation alone (the crosser needs the kicker's start to map its action,
which it sees).
"""

from __future__ import annotations

import math

import numpy as np

from ..engine.humanoid import FACE_DISTANCE, walk_to_command_compiled
from .config import CornerKickConfig, Regions
from .controllers import ARRIVED, KICK_OFFSET, approach_target
from .observations import BALL_SPEED_SCALE, PLAYER_SIZE
from .simulation import SETTLE_SPEED, Player

__all__ = ["RUN_POINT", "CROSS_POINT", "SHOT_POINT", "scripted_actions", "scripted_continuous_actions",
           "random_actions"]  # fmt: skip

RUN_POINT = (13.7, 0.5)  # near-post side of the goal mouth (the corner is on the +y side)
CROSS_POINT = (14.3, 0.4)  # just in front of the run point, toward the goal
SHOT_POINT = (15.3, -0.6)  # inside the far post


def scripted_actions(observations: dict[str, np.ndarray], cfg: CornerKickConfig | None = None) -> dict[str, np.ndarray]:
    """Macro actions of the scripted set play for the agents in ``observations``."""
    regions = cfg.regions if cfg is not None else Regions()
    half_length = cfg.pitch.half_length if cfg is not None else 15.0
    out = {}
    for agent, obs in observations.items():
        if agent == "crosser":
            kicker_x = float(obs[PLAYER_SIZE]) * half_length  # the teammate block starts with x / 15
            cross = regions.cross(kicker_x).unmap(*CROSS_POINT)
            out[agent] = np.clip(np.array(cross, dtype=np.float32), -1.0, 1.0)
        else:
            run = regions.run.unmap(*RUN_POINT)
            facing = math.atan2(SHOT_POINT[1] - RUN_POINT[1], SHOT_POINT[0] - RUN_POINT[0]) / math.pi
            shot = regions.kick.unmap(*SHOT_POINT)
            out[agent] = np.clip(np.array([*run, facing, *shot], dtype=np.float32), -1.0, 1.0)
    return out


def _decode_player(cfg: CornerKickConfig, block: np.ndarray, role: str) -> tuple[Player, bool]:
    p, v = cfg.pitch, cfg.player.run_speed
    x, y, c, s, vx, vy, fallen, acted = (float(u) for u in block)
    player = Player(role, role, 0, x * p.half_length, y * p.half_width, math.atan2(s, c), vx * v, vy * v)
    player.fallen_until = 1.0 if fallen > 0.5 else -1.0
    return player, acted > 0.5


def _to_action(cfg: CornerKickConfig, forward: float, side: float, turn: float, kick_dir: float = 0.0,
               power: float = -1.0) -> np.ndarray:  # fmt: skip
    """A body-frame command as a continuous-mode action (the inverse of ``continuous_command``)."""
    from .corner_kick import KICK_ANGLE

    spec = cfg.player
    a0 = forward / spec.run_speed if forward >= 0 else forward / spec.back_speed
    action = [a0, side / spec.side_speed, turn / spec.turn_rate, kick_dir / KICK_ANGLE, power]
    return np.clip(np.array(action, dtype=np.float32), -1.0, 1.0)


def _walk(cfg: CornerKickConfig, p: Player, x: float, y: float, heading: float, speed: float) -> np.ndarray:
    spec = cfg.player
    return _to_action(cfg, *walk_to_command_compiled(p.x, p.y, p.h, float(x), float(y), float(heading), float(speed),
                                                     float(spec.acceleration), float(spec.turn_rate),
                                                     FACE_DISTANCE))  # fmt: skip


def _kick_or_approach(cfg: CornerKickConfig, p: Player, bx: float, by: float, target: tuple[float, float],
                      kick, speed: float) -> np.ndarray:  # fmt: skip
    """Line up behind the ball toward ``target`` and kick it there once in place."""
    direction = math.atan2(target[1] - by, target[0] - bx)
    x, y, final = approach_target(p, bx, by, direction, KICK_OFFSET)
    off = math.atan2(math.sin(direction - p.h), math.cos(direction - p.h))
    if final and math.hypot(p.x - x, p.y - y) < ARRIVED and abs(off) < 2 * ARRIVED and math.hypot(p.vx, p.vy) < 0.1:
        # the kick rolls the ball power x max_distance metres (the shot aims past its target)
        power = (math.hypot(target[0] - bx, target[1] - by) + kick.overshoot) / kick.max_distance
        return _to_action(cfg, 0.0, 0.0, 0.0, off, max(power, 0.01))
    return _walk(cfg, p, x, y, direction, speed)


def scripted_continuous_actions(observations: dict[str, np.ndarray], cfg: CornerKickConfig) -> dict[str, np.ndarray]:
    """The scripted set play for ``mode="continuous"``, decided afresh every cycle from the observations.

    The same plan as :func:`scripted_actions`, played cycle by cycle: the crosser walks behind
    the ball and crosses to :data:`CROSS_POINT`; the kicker runs to :data:`RUN_POINT`, waits
    until the crosser has played the ball and it has settled, then lines up and shoots at
    :data:`SHOT_POINT`. The plan takes 7-10 s, so some episodes reach the 10 s time limit.
    """
    pitch = cfg.pitch
    out = {}
    for agent, obs in observations.items():
        me, acted = _decode_player(cfg, obs[:PLAYER_SIZE], agent)
        _, mate_acted = _decode_player(cfg, obs[PLAYER_SIZE : 2 * PLAYER_SIZE], "mate")
        ball = obs[2 * PLAYER_SIZE : 2 * PLAYER_SIZE + 6]
        bx, by, bz = float(ball[0]) * pitch.half_length, float(ball[1]) * pitch.half_width, float(ball[2])
        speed = float(np.linalg.norm(ball[3:6])) * BALL_SPEED_SCALE
        if acted or me.fallen:
            out[agent] = _to_action(cfg, 0.0, 0.0, 0.0)
        elif agent == "crosser":
            out[agent] = _kick_or_approach(cfg, me, bx, by, CROSS_POINT, cfg.cross_kick, cfg.player.run_speed)
        else:
            settled = mate_acted and bz * pitch.goal_height < 2 * cfg.ball.radius and speed < SETTLE_SPEED
            if not settled:
                facing = math.atan2(SHOT_POINT[1] - RUN_POINT[1], SHOT_POINT[0] - RUN_POINT[0])
                if math.hypot(me.x - RUN_POINT[0], me.y - RUN_POINT[1]) < 0.02:
                    out[agent] = _to_action(cfg, 0.0, 0.0, 0.0)
                else:
                    out[agent] = _walk(cfg, me, *RUN_POINT, facing, cfg.player.run_speed)
            else:
                out[agent] = _kick_or_approach(cfg, me, bx, by, SHOT_POINT, cfg.shot, cfg.player.walk_speed)
    return out


def random_actions(env, rng: np.random.Generator) -> dict[str, np.ndarray]:
    """Uniform actions in every live agent's action box."""
    return {a: rng.uniform(-1.0, 1.0, env.action_space(a).shape).astype(np.float32) for a in env.agents}
