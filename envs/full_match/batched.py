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
``episode_return`` ``(num_envs, A)``, ``events`` (each rule event's count this step,
``(num_envs,)``), and ``final``: the statistics of the matches that ended this step
(``goals_left``, ``goals_right``, ``shots_*``, ``passes_*``, ``possession_left`` (share),
``events_<name>``; each ``(num_envs,)``, zero for worlds still playing).

The simulation is :class:`~.simulation.FullMatchSimulation`, the code the PettingZoo
environment runs. On a CPU it runs on NumPy float32 arrays by default (measured faster
than torch eager for this workload) and hands out tensors that share their memory; on CUDA
it runs on torch. ``backend="torch"`` forces torch on a CPU too.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..core.batched import BatchedEnvBase
from ..core.validation import check_seed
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
        self._sim = FullMatchSimulation(self._ops, self.config, self.num_envs)
        self.agents = list(self.config.controlled)
        self.num_agents = len(self.agents)
        self.observation_size = self._sim.observer.size
        self.state_size = STATE_SIZE
        self.single_action_space = action_space(self.config)
        self._discrete = self.config.action_type == "discrete"
        self._rng = None
        self._episode_return = self._ops.zeros((self.num_agents, num_envs))

    # -- Gymnasium-style vector API ---------------------------------------------------------
    def reset(self, seed: int | None = None) -> tuple[Any, dict[str, Any]]:
        """Start new matches in every world; returns ``(obs, info)``."""
        seed = check_seed(seed)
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
        final = final_statistics(ops, sim.state, done)  # before the finished worlds restart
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
            "events": {k: self._tensor(v) for k, v in res.events.items()},
            "final": {k: self._tensor(v) for k, v in final.items()},
        }
        if self._discrete:
            info["action_mask"] = self._tensor(sim.masks()).permute(2, 0, 1)
        terminated = self._tensor(done > 0)
        return self._batch_first(obs), self._tensor(res.reward).T, terminated, self._torch.zeros_like(terminated), info

    def action_mask(self) -> Any:
        """The current action masks, ``(num_envs, A, 16)`` (discrete actions only; 1 = allowed)."""
        if not self._discrete:
            raise ValueError("action masks exist for action_type='discrete' only")
        if self._rng is None:
            raise RuntimeError("action_mask() called before reset()")
        return self._tensor(self._sim.masks()).permute(2, 0, 1)

    def _check_actions(self, actions: Any) -> Any:
        """The actions as the simulation's arrays, or a ``ValueError`` that names the problem.

        Everything is checked on a NumPy copy (kind of the values, shape, range, finiteness
        in float64, so that huge finite values are clipped rather than overflowing), then
        handed to the backend.
        """
        ops, torch = self._ops, self._torch
        shape = (self.num_envs, self.num_agents) + (() if self._discrete else (CONTINUOUS_SIZE,))
        if isinstance(actions, torch.Tensor):
            if actions.is_complex() or actions.dtype == torch.bool:
                raise ValueError(f"actions must be real numbers, got a tensor of {actions.dtype}")
            actions = actions.detach()
            wide = torch.int64 if not actions.is_floating_point() else torch.float64
            actions = actions.to(wide).cpu().numpy()
        else:
            try:
                actions = np.asarray(actions)
            except (TypeError, ValueError, OverflowError) as err:
                raise ValueError(f"actions must be an array of numbers, got {type(actions).__name__}") from err
        if tuple(actions.shape) != shape:
            raise ValueError(f"actions have shape {tuple(actions.shape)}, expected {shape} (num_envs, agents"
                             f"{'' if self._discrete else ', 6'})")  # fmt: skip
        if self._discrete:
            if actions.dtype.kind not in "iu":
                raise ValueError(f"discrete actions must be integers in [0, {NUM_SKILLS}), got dtype {actions.dtype}")
            if bool((actions < 0).any()) or bool((actions >= NUM_SKILLS).any()):
                raise ValueError(f"discrete actions must lie in [0, {NUM_SKILLS})")
            checked = actions.T.astype(np.int64)
            return checked if self.backend == "numpy" else torch.as_tensor(checked, device=self.device)
        if actions.dtype.kind not in "fiu":
            raise ValueError(f"continuous actions must be real numbers, got dtype {actions.dtype}")
        actions = actions.astype(np.float64)
        finite = np.isfinite(actions)
        if not finite.all():
            bad = sorted({self.agents[j] for j in range(self.num_agents) if not finite[:, j].all()})
            raise ValueError(f"actions for agents {bad} contain NaN or infinite values")
        checked = np.clip(actions, -1.0, 1.0).transpose(1, 2, 0).astype(np.float32)
        return checked if self.backend == "numpy" else torch.as_tensor(checked, device=self.device, dtype=ops.dtype)

    def state(self) -> Any:
        """Global state of every world, ``(num_envs, 185)`` (see the full_match_v0 docs)."""
        return self._tensor(self._sim.global_state()).T

    def statistics(self, world: int) -> dict[str, Any]:
        """Match statistics of world ``world`` so far (goals, possession, shots, passes, events)."""
        self._check_world(world)
        return self._sim.statistics(world)

    def _new_renderer(self) -> Any:
        from .rendering import MatchRenderer

        return MatchRenderer(self.config)

    def _state_fields(self) -> dict[str, tuple[Any, str]]:
        """The matches' mutable state for :meth:`state_dict`: every array of the match state
        (each rule event's counts too), the players' intents, the running returns and the
        cycle counter that phases the built-in teams' decisions. Not saved: the ball position
        before the referee (an output of each cycle, rewritten before it is read) and the
        ball trace (which the batched env does not keep)."""
        from dataclasses import fields

        sim = self._sim
        named = {f"state.{f.name}": (sim.state, f.name) for f in fields(sim.state) if f.name != "events"}
        named.update({f"state.events.{e}": (sim.state.events, e) for e in sim.state.events})
        named.update({f"intents.{f.name}": (sim.intents, f.name) for f in fields(sim.intents)})
        return {**named, "episode_return": (self, "_episode_return"), "cycle": (sim, "cycle")}


def final_statistics(ops: Any, s: Any, done: Any) -> dict[str, Any]:
    """Match statistics ``(B,)`` of the worlds whose match ended (``done`` 1; 0 elsewhere)."""
    possession = s.possession_left + s.possession_right
    share = s.possession_left / ops.clamp_min(possession, 1e-9) + 0.5 * ops.to_float(possession <= 0.0)
    stats = {
        "goals_left": s.score_left,
        "goals_right": s.score_right,
        "shots_left": s.shots_left,
        "shots_right": s.shots_right,
        "passes_left": s.passes_left,
        "passes_right": s.passes_right,
        "possession_left": share,
    }
    stats.update({f"events_{e}": v for e, v in s.events.items()})
    return {k: v * done for k, v in stats.items()}


def batched_env(num_envs: int, device: Any = "cpu", **kwargs: Any) -> FullMatchBatchedEnv:
    """``num_envs`` full matches on ``device`` (takes ``backend`` and the full_match_v0 arguments)."""
    return FullMatchBatchedEnv(num_envs, device, **kwargs)
