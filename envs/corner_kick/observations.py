"""Observation and state vectors of the corner kick (canonical frame, normalised).

Per agent: its own block, its teammate's block, the ball, each opponent (goalkeeper first,
then the defenders in order) and the elapsed fraction of the time limit.

* player block (8): x / 15, y / 10, cos and sin of the heading, vx and vy / run speed,
  fallen (0 or 1), has acted (crosser: has crossed; kicker: has kicked or tapped the ball);
* ball (6): x / 15, y / 10, z / 0.8 (crossbar height), vx, vy, vz / 15 m/s;
* opponent (5): x / 15, y / 10, cos and sin of the heading, fallen.

Values are clipped to [-2, 2] (a lofted ball can fly higher than 1.6 m).
"""

from __future__ import annotations

import math

import numpy as np

from .config import CornerKickConfig
from .simulation import CornerKickSimulation, Player

__all__ = ["PLAYER_SIZE", "BALL_SIZE", "OPPONENT_SIZE", "OBS_BOUND", "obs_size", "observe", "global_state"]

PLAYER_SIZE, BALL_SIZE, OPPONENT_SIZE = 8, 6, 5
OBS_BOUND = 2.0
BALL_SPEED_SCALE = 15.0


def obs_size(cfg: CornerKickConfig) -> int:
    return 2 * PLAYER_SIZE + BALL_SIZE + OPPONENT_SIZE * cfg.n_opponents + 1


def _player(sim: CornerKickSimulation, p: Player, acted: bool) -> list[float]:
    pitch, v = sim.cfg.pitch, sim.cfg.player.run_speed
    return [p.x / pitch.half_length, p.y / pitch.half_width, math.cos(p.h), math.sin(p.h), p.vx / v, p.vy / v,
            float(p.fallen), float(acted)]  # fmt: skip


def _rows(sim: CornerKickSimulation) -> tuple[list[float], list[float], list[float]]:
    pitch, s, ref = sim.cfg.pitch, sim.ball, sim.referee
    crosser = _player(sim, sim.crosser, ref.crossed)
    kicker = _player(sim, sim.kicker, ref.kicker_acted)
    rest = [s[0] / pitch.half_length, s[1] / pitch.half_width, s[2] / pitch.goal_height,
            s[3] / BALL_SPEED_SCALE, s[4] / BALL_SPEED_SCALE, s[5] / BALL_SPEED_SCALE]  # fmt: skip
    for p in sim.opponents:
        rest += [p.x / pitch.half_length, p.y / pitch.half_width, math.cos(p.h), math.sin(p.h), float(p.fallen)]
    rest.append(min(sim.t / sim.cfg.time_limit, 1.0))
    return crosser, kicker, rest


def observe(sim: CornerKickSimulation) -> tuple[np.ndarray, np.ndarray]:
    """Observations of the crosser and of the kicker, as float32 arrays."""
    crosser, kicker, rest = _rows(sim)
    out = np.array([crosser + kicker + rest, kicker + crosser + rest], dtype=np.float32)
    np.clip(out, -OBS_BOUND, OBS_BOUND, out=out)
    return out[0], out[1]


def global_state(sim: CornerKickSimulation) -> np.ndarray:
    """The world for centralised critics: crosser, kicker, ball, opponents, time (the crosser's view)."""
    crosser, kicker, rest = _rows(sim)
    return np.clip(np.array(crosser + kicker + rest, dtype=np.float32), -OBS_BOUND, OBS_BOUND)
