"""The attacker reward of the seed (Eqs. 1-4) in rSoccer's form, weighted by
:class:`~soccerzoo.envs.vsss.config.RewardWeights` (SoccerZoo's weights, in the seed's direction).

    R = W_b * R_p + W_m * M_r + W_e * E_r  (+ G_p on a goal, - G_p on a goal conceded)

* ``R_p``, the ball-potential gradient (Eq. 1): ``clip(3 * (phi_t - phi_{t-1}) / dt, +-5)``
  with rSoccer's potential ``phi`` (:func:`~soccerzoo.envs.vsss.world.ball_potential`),
  taken in the agent's team frame;
* ``M_r``, move to ball (Eq. 2, rSoccer's form): ``clip(unit(ball - robot) . v_robot / 0.4, +-5)``;
* ``E_r``, energy (Eq. 3): ``-(|w_left| + |w_right|)``, the commanded wheel shaft speeds in
  rad/s.

The step kernel computes them (:func:`soccerzoo.envs.vsss.kernels.step_world`); this module
names them. Unlike rSoccer, which pays only +-G_p on the step of a goal, the goal step also carries the
shaping terms, as Eq. 4 writes it; and the first step's gradient is measured from the start
position instead of being 0.
"""

from __future__ import annotations

__all__ = ["TERMS"]

TERMS = ("ball_potential", "move", "energy", "goal")  # the order of the kernels' reward terms
