"""The VSSS simulation behind both APIs: B worlds on one array backend.

:class:`VSSSSimulation` holds the state of ``num_worlds`` worlds and does everything an
environment step needs (built-in robots, physics, rewards, ends of episodes,
observations, resets of chosen worlds). The PettingZoo environment runs it on NumPy with
one world; the batched environment runs it on torch with thousands. Neither adds physics
or rewards of its own, so the two cannot drift apart.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..engine.backend import ArrayOps
from ..engine.physics2d import pair_difference_matrix
from .config import N_ROBOTS, ROBOT_NAMES, VSSSConfig
from .control import BuiltinTeam
from .observations import Observer, global_state
from .rewards import reward_terms
from .world import VSSSState, ball_potential, start_layout, wheel_command, world_step

__all__ = ["VSSSSimulation", "StepResult"]

Array = Any


@dataclass
class StepResult:
    """What one step of B worlds produced (arrays batch last)."""

    reward: Array  # (A, B)
    terms: dict[str, Array]  # weighted reward terms, each (A, B); they sum to reward
    goal: Array  # (B,) +1 blue scored, -1 yellow scored, 0 none
    terminated: Array  # (B,) bool
    truncated: Array  # (B,) bool


class VSSSSimulation:
    """``num_worlds`` VSSS worlds with the learning robots of ``cfg.controlled``."""

    def __init__(self, ops: ArrayOps, cfg: VSSSConfig, num_worlds: int):
        if isinstance(num_worlds, bool) or not isinstance(num_worlds, int) or num_worlds < 1:
            raise ValueError(f"num_worlds must be a positive integer, got {num_worlds!r}")
        self.ops = ops
        self.cfg = cfg
        self.num_worlds = num_worlds
        idx = [ROBOT_NAMES.index(name) for name in cfg.controlled]
        self.observer = Observer(ops, cfg, idx)
        self.agent_index = self.observer.idx  # (A,) robot index of each learning agent
        self.team_sign = self.observer.sign  # (A, 1): +1 blue, -1 yellow
        self.controlled_mask = ops.asarray([1.0 if i in idx else 0.0 for i in range(N_ROBOTS)])[:, None]
        others = [i for i in range(N_ROBOTS) if i not in idx]
        self.builtin = BuiltinTeam(ops, cfg, others) if others else None
        self.pairs = pair_difference_matrix(ops, N_ROBOTS)
        self.state = VSSSState.zeros(ops, num_worlds)

    # -- episodes ---------------------------------------------------------------------------
    def reset(self, rng: Any, worlds: Array | None, difficulty: Array | float) -> None:
        """Start new episodes in ``worlds`` (an index array; ``None`` for all) at ``difficulty``."""
        ops, s = self.ops, self.state
        num = self.num_worlds if worlds is None else int(worlds.shape[0])
        if num == 0:
            return
        diff = ops.asarray(difficulty) + ops.zeros((num,))
        rx, ry, hc, hs, bx, by = start_layout(ops, rng, num, diff, self.controlled_mask, self.cfg)
        values = {"rx": rx, "ry": ry, "hc": hc, "hs": hs, "bx": bx, "by": by, "difficulty": diff}
        for name in ("rvx", "rvy", "spin", "wl", "wr"):
            values[name] = ops.zeros((N_ROBOTS, num))  # distinct arrays: tests and users may write into them
        for name in ("bvx", "bvy"):
            values[name] = ops.zeros((num,))
        values["steps"] = ops.zeros((num,), dtype=ops.xp.int64)  # integer: exact at any max_cycles
        values["potential"] = ball_potential(ops, bx, by, self.cfg)
        for name, value in values.items():
            if worlds is None:
                setattr(s, name, value)
            else:
                getattr(s, name)[..., worlds] = value

    def step(self, action_l: Array, action_r: Array) -> StepResult:
        """Advance every world one control step; ``action_*`` are ``(A, B)`` fractions in [-1, 1]."""
        ops, cfg, s = self.ops, self.cfg, self.state
        frac_l = ops.zeros((N_ROBOTS, self.num_worlds))
        frac_r = ops.zeros((N_ROBOTS, self.num_worlds))
        if self.builtin is not None and ops.any_positive(s.difficulty):
            # at difficulty 0 the built-in robots stand still: NumPy skips computing zeros
            frac_l[self.builtin.index], frac_r[self.builtin.index] = self.builtin.wheels(ops, s)
        frac_l[self.agent_index] = action_l
        frac_r[self.agent_index] = action_r
        cmd_l = wheel_command(ops, frac_l, cfg)
        cmd_r = wheel_command(ops, frac_r, cfg)

        potential_before = s.potential
        goal = world_step(ops, s, cmd_l, cmd_r, cfg, self.pairs)
        s.potential = ball_potential(ops, s.bx, s.by, cfg)
        s.steps = s.steps + 1

        terms = reward_terms(
            ops, cfg, s, self.agent_index, self.team_sign, potential_before,
            cmd_l[self.agent_index], cmd_r[self.agent_index], goal,
        )  # fmt: skip
        reward = terms["ball_potential"] + terms["move"] + terms["energy"] + terms["goal"]
        terminated = goal != 0
        truncated = (s.steps >= cfg.max_cycles) & ~terminated
        return StepResult(reward, terms, goal, terminated, truncated)

    # -- views ------------------------------------------------------------------------------
    def observe(self, worlds: Array | None = None) -> Array:
        """Observations of the learning robots, ``(A, D, B)`` (``(A, D, len(worlds))`` for some worlds)."""
        s = self.state if worlds is None else self.state.take(worlds)
        if self.cfg.obs == "egocentric":
            return self.observer.egocentric(s)
        return self.observer.rsoccer(s)

    def global_state(self) -> Array:
        """World-frame state for centralised critics, ``(47, B)``."""
        return global_state(self.ops, self.state, self.cfg)
