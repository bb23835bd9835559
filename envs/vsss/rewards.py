"""The attacker reward of the seed (Eqs. 1-4) with rSoccer's constants.

    R = W_b * R_p + W_m * M_r + W_e * E_r  (+ G_p on a goal, - G_p on a goal conceded)

* ``R_p``, the ball-potential gradient (Eq. 1): ``clip(3 * (phi_t - phi_{t-1}) / dt, +-5)``
  with rSoccer's potential ``phi`` (:func:`~soccerzoo.envs.vsss.world.ball_potential`),
  taken in the agent's team frame;
* ``M_r``, move to ball (Eq. 2, rSoccer's form): ``clip(unit(ball - robot) . v_robot / 0.4, +-5)``;
* ``E_r``, energy (Eq. 3): ``-(|w_left| + |w_right|)``, the commanded wheel shaft speeds in
  rad/s.

Unlike rSoccer, which pays only +-10 on the step of a goal, the goal step also carries the
shaping terms, as Eq. 4 writes it; and the first step's gradient is measured from the start
position instead of being 0.
"""

from __future__ import annotations

from typing import Any

from ..engine.backend import ArrayOps
from .config import VSSSConfig

__all__ = ["TERMS", "reward_terms"]

Array = Any

TERMS = ("ball_potential", "move", "energy", "goal")


def reward_terms(
    ops: ArrayOps,
    cfg: VSSSConfig,
    s: Any,
    idx: Array,
    team_sign: Array,
    potential_before: Array,
    cmd_l: Array,
    cmd_r: Array,
    goal: Array,
) -> dict[str, Array]:
    """Weighted reward terms ``(A, B)`` of learning robots ``idx`` after a step.

    ``cmd_l``/``cmd_r`` are their wheel commands in m/s ``(A, B)``, ``goal`` the world step's
    goal signal ``(B,)`` (+1 blue scored, -1 yellow scored), ``team_sign`` ``(A, 1)`` +1 for
    blue agents and -1 for yellow ones. The reward is the sum of the four terms.
    """
    w = cfg.rewards
    gradient = ops.clip((s.potential - potential_before) * (3.0 / cfg.control_dt), -5.0, 5.0)
    dx = s.bx - s.rx[idx]
    dy = s.by - s.ry[idx]
    towards = (dx * s.rvx[idx] + dy * s.rvy[idx]) / ops.clamp_min(ops.sqrt(dx * dx + dy * dy), 1e-9)
    move = ops.clip(towards * (1.0 / 0.4), -5.0, 5.0)
    energy = (ops.abs(cmd_l) + ops.abs(cmd_r)) * (-1.0 / cfg.robot.wheel_radius)
    return {
        "ball_potential": gradient * team_sign * w.ball_potential,
        "move": move * w.move,
        "energy": energy * w.energy,
        "goal": goal * team_sign * w.goal,
    }
