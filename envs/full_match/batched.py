"""Many full matches at once, on torch tensors: the fast path for massively parallel training.

:class:`FullMatchBatchedEnv` steps ``num_envs`` matches with one call, following Gymnasium's
vector-environment conventions: ``reset(seed) -> (obs, info)``, ``step(actions) -> (obs,
reward, terminated, truncated, info)``, and finished matches start again in the same step
(``info["final_obs"]`` keeps the observation they ended on).

Shapes, with A learning players (``controlled``): observations ``(num_envs, A, D)``;
actions ``(num_envs, A)`` integer skills (discrete) or ``(num_envs, A, 6)`` (continuous);
rewards ``(num_envs, A)``; terminated/truncated ``(num_envs,)``. ``info`` holds
``final_obs``, ``reward_terms`` (each ``(num_envs, A)``), ``scored`` ``(num_envs,)`` (+1 the
left team scored this step, -1 the right), ``action_mask`` ``(num_envs, A, 16)`` (discrete),
``episode_return`` ``(num_envs, A)``, and for finished matches ``goals_left``,
``goals_right`` ``(num_envs,)`` (the final score; zero elsewhere).

The simulation is :class:`~.simulation.FullMatchSimulation`, the code the PettingZoo
environment runs. On a CPU it runs on NumPy float32 arrays by default (measured faster
than torch eager for this workload) and hands out tensors that share their memory; on CUDA
it runs on torch. ``backend="torch"`` forces torch on a CPU too.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..core.batched import BatchedEnvBase
from .actions import CONTINUOUS_SIZE, NUM_SKILLS
from .full_match import action_space, check_arguments, make_config
from .observations import STATE_SIZE
from .simulation import FullMatchSimulation

__all__ = ["FullMatchBatchedEnv", "batched_env"]


class FullMatchBatchedEnv(BatchedEnvBase):
    """``num_envs`` full matches stepped together (see the module docs)."""

    metadata = {"name": "full_match_v0", "render_modes": ["rgb_array"], "autoreset_mode": "same_step"}

    def __init__(self, num_envs: int, device: Any = "cpu", *, backend: str = "auto", **kwargs: Any):
        check_arguments(kwargs, extra=("backend",))
        self.config = make_config(**kwargs)
        super().__init__(num_envs, device, backend)
        self._sim = FullMatchSimulation(self._ops, self.config, num_envs)
        self.agents = list(self.config.controlled)
        self.num_agents = len(self.agents)
        self.observation_size = self._sim.observer.size
        self.state_size = STATE_SIZE
        self.single_action_space = action_space(self.config)
        self._discrete = self.config.action_type == "discrete"
        self._rng = None
        self._episode_return = self._ops.zeros((self.num_agents, num_envs))
        self._renderer = None

    # -- Gymnasium-style vector API ---------------------------------------------------------
    def reset(self, seed: int | None = None) -> tuple[Any, dict[str, Any]]:
        """Start new matches in every world; returns ``(obs, info)``."""
        if seed is not None or self._rng is None:
            self._rng = self._ops.make_rng(seed)
        self._sim.reset(self._rng)
        self._episode_return = self._ops.zeros((self.num_agents, self.num_envs))
        return self._batch_first(self._sim.observe()), {}

    def step(self, actions: Any) -> tuple[Any, Any, Any, Any, dict[str, Any]]:
        """Step every world; finished matches start again (see module docs)."""
        if self._rng is None:
            raise RuntimeError("step() called before reset()")
        ops, sim = self._ops, self._sim
        act = self._check_actions(actions)
        res = sim.step(self._rng, act)
        final_obs = sim.observe()  # (A, D, B)
        done = res.done
        returns = self._episode_return + res.reward
        s = sim.state
        goals_left, goals_right = s.score_left * done, s.score_right * done
        obs = final_obs
        if ops.any_positive(done):
            worlds = done.nonzero()[0] if ops.name == "numpy" else done.nonzero().flatten()
            if worlds.shape[0]:
                sim.reset(self._rng, worlds)
                obs = ops.copy(final_obs)
                obs[..., worlds] = sim.observe(worlds)
        self._episode_return = returns * (1.0 - done)
        info = {
            "final_obs": self._batch_first(final_obs),
            "reward_terms": {k: self._tensor(v).T for k, v in res.terms.items()},
            "scored": self._tensor(res.scored),
            "episode_return": self._tensor(returns).T,
            "goals_left": self._tensor(goals_left),
            "goals_right": self._tensor(goals_right),
        }
        if self._discrete:
            info["action_mask"] = self._tensor(sim.masks()).permute(2, 0, 1)
        terminated = self._tensor(done > 0)
        return self._batch_first(obs), self._tensor(res.reward).T, terminated, self._torch.zeros_like(terminated), info

    def _check_actions(self, actions: Any) -> Any:
        ops, torch = self._ops, self._torch
        shape = (self.num_envs, self.num_agents) + (() if self._discrete else (CONTINUOUS_SIZE,))
        if isinstance(actions, torch.Tensor):
            actions = actions.detach()
            if self.backend == "numpy":
                actions = actions.cpu().numpy()
            else:
                actions = actions.to(self.device)
        elif self.backend == "torch":
            actions = torch.as_tensor(np.asarray(actions), device=self.device)
        else:
            actions = np.asarray(actions)
        if tuple(actions.shape) != shape:
            raise ValueError(f"actions have shape {tuple(actions.shape)}, expected {shape} (num_envs, agents"
                             f"{'' if self._discrete else ', 6'})")  # fmt: skip
        if self._discrete:
            if actions.dtype.is_floating_point if self.backend == "torch" else actions.dtype.kind not in "iu":
                raise ValueError(f"discrete actions must be integers in [0, {NUM_SKILLS}), got dtype {actions.dtype}")
            if bool((actions < 0).any()) or bool((actions >= NUM_SKILLS).any()):
                raise ValueError(f"discrete actions must lie in [0, {NUM_SKILLS})")
            return actions.T.long() if self.backend == "torch" else actions.T.astype(np.int64)
        actions = actions.to(ops.dtype) if self.backend == "torch" else actions.astype(ops.dtype)
        finite = ops.xp.isfinite(actions)
        if not bool(finite.all()):
            bad = sorted({self.agents[j] for j in range(self.num_agents) if not bool(finite[:, j].all())})
            raise ValueError(f"actions for agents {bad} contain NaN or infinite values")
        return ops.clip(actions, -1.0, 1.0).permute(1, 2, 0) if self.backend == "torch" else \
            ops.clip(actions, -1.0, 1.0).transpose(1, 2, 0)  # fmt: skip

    def state(self) -> Any:
        """Global state of every world, ``(num_envs, 185)`` (see the full_match_v0 docs)."""
        return self._tensor(self._sim.global_state()).T

    def statistics(self, world: int) -> dict[str, Any]:
        """Match statistics of world ``world`` so far (goals, possession, shots, passes, events)."""
        self._check_world(world)
        return self._sim.statistics(world)

    def render(self, world: int = 0) -> np.ndarray:
        """An RGB image of world ``world``."""
        self._check_world(world)
        if self._renderer is None:
            from .rendering import MatchRenderer

            self._renderer = MatchRenderer(self.config)
        return self._renderer.frame(self._sim.state, world)

    def close(self) -> None:
        self._renderer = None


def batched_env(num_envs: int, device: Any = "cpu", **kwargs: Any) -> FullMatchBatchedEnv:
    """``num_envs`` full matches on ``device`` (takes ``backend`` and the full_match_v0 arguments)."""
    return FullMatchBatchedEnv(num_envs, device, **kwargs)
