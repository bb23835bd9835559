"""Scripted control of VSSS robots: steering, the built-in team and the scripted attacker.

The decisions themselves are compiled functions of :mod:`soccerzoo.envs.vsss.kernels`
(``steer``, ``attack_target``, ``builtin_wheels``): the built-in team runs inside the step
kernel on the full world state (it drives the robots that are not learning agents); the
scripted attacker here is a function of a learning agent's egocentric observation only, so
it can stand in for a policy anywhere a policy goes.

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

import math
from typing import Any

import numpy as np
from numba import njit

from .config import VSSSConfig
from .kernels import EGO_SIZE, attack_target, steer

__all__ = ["ROLE_SPEED", "ROLES", "scripted_attacker"]

# Full-difficulty speed of each role, as a fraction of the robots' top speed.
ROLE_SPEED = {"chaser": 0.55, "goalkeeper": 0.8, "defender": 0.55}
ROLES = ("chaser", "goalkeeper", "defender")

_DEFAULT_CONFIG = VSSSConfig()


@njit(cache=True)
def _scripted_wheels(obs, diagonal, out):
    """The scripted attacker on egocentric observations ``(N, 21)`` into ``out`` ``(N, 2)``."""
    for k in range(obs.shape[0]):
        # where the ball and the goal it attacks are, relative to the agent (its own origin)
        ball_d = obs[k, 0] * diagonal
        ball_a = obs[k, 1] * math.pi
        goal_d = obs[k, 2] * diagonal
        goal_a = obs[k, 3] * math.pi
        tx, ty = attack_target(0.0, 0.0, ball_d * math.cos(ball_a), ball_d * math.sin(ball_a),
                               goal_d * math.cos(goal_a), goal_d * math.sin(goal_a))  # fmt: skip
        out[k, 0], out[k, 1] = steer(tx, ty, 1.0, 0.04)


def scripted_attacker(obs: Any, cfg: VSSSConfig | None = None) -> Any:
    """A hand-written attacker: a function of egocentric observations ``(..., 21)``.

    It decodes where the ball and the goal it attacks are, relative to itself, and steers
    to :func:`~soccerzoo.envs.vsss.kernels.attack_target`. Takes NumPy arrays or torch tensors
    of any batch shape and returns actions ``(..., 2)`` of the same kind (dtype and device).
    This is the sanity check that the task is solvable and the reference row of the
    leaderboards.
    """
    cfg = _DEFAULT_CONFIG if cfg is None else cfg
    if obs.shape[-1] != EGO_SIZE:
        raise ValueError(
            f"scripted_attacker needs egocentric observations with {EGO_SIZE} features, got shape {tuple(obs.shape)}"
        )
    is_numpy = isinstance(obs, np.ndarray)
    values = obs if is_numpy else obs.detach().cpu().numpy()
    flat = np.ascontiguousarray(values.reshape(-1, EGO_SIZE), dtype=np.float64)
    out = np.empty((flat.shape[0], 2))
    _scripted_wheels(flat, cfg.pitch.diagonal, out)
    out = out.reshape(*obs.shape[:-1], 2)
    if is_numpy:
        return out.astype(obs.dtype if obs.dtype.kind == "f" else np.float32)
    import torch

    dtype = obs.dtype if obs.is_floating_point() else torch.float32
    return torch.as_tensor(out, dtype=dtype, device=obs.device)
