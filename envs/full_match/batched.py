"""Many full matches at once, on torch tensors: the fast path for massively parallel training.

:class:`FullMatchBatchedEnv` steps ``num_envs`` matches with one call, following Gymnasium's
vector-environment conventions: ``reset(seed=None, options=None) -> (obs, info)`` (there are
no options), ``step(actions) -> (obs, reward, terminated, truncated, info)``, and finished
matches start again in the same step (``info["final_obs"]`` keeps the observation they ended
on). Actions are checked as in the ParallelEnv: continuous ones clipped, however large,
discrete ones integers in [0, 16) (:mod:`soccerzoo.envs.engine.validation`).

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

from ..engine.batched import BatchedEnvBase
from ..engine.validation import (
    batched_actions,
    batched_discrete_actions,
    check_reset_options,
    check_seed,
    check_started,
)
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
    def reset(self, seed: int | None = None, options: dict | None = None) -> tuple[Any, dict[str, Any]]:
        """Start new matches in every world; returns ``(obs, info)``.

        ``seed``: see :func:`~soccerzoo.envs.engine.validation.check_seed`. ``options``: ``None``
        or ``{}``; the full match has no reset options, so any key raises ``ValueError``.
        """
        seed = check_seed(seed)
        check_reset_options("full_match_v0 batched_env", options, ())
        if seed is not None or self._rng is None:
            self._rng = self._ops.make_rng(seed)
        self._sim.reset(self._rng)
        self._episode_return = self._ops.zeros((self.num_agents, self.num_envs))
        return self._batch_first(self._sim.observe()), {}

    def step(self, actions: Any) -> tuple[Any, Any, Any, Any, dict[str, Any]]:
        """Step every world; finished matches start again (see module docs)."""
        check_started(self._rng is not None, "step")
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
        check_started(self._rng is not None, "action_mask")
        return self._tensor(self._sim.masks()).permute(2, 0, 1)

    def _check_actions(self, actions: Any) -> Any:
        """The actions in the simulation's layout (``(A, B)`` skills or ``(A, 6, B)``), checked
        by :func:`~soccerzoo.envs.engine.validation.batched_discrete_actions` or
        :func:`~soccerzoo.envs.engine.validation.batched_actions` (a ``ValueError`` naming the problem)."""
        if self._discrete:
            shape = (self.num_envs, self.num_agents)
            return batched_discrete_actions(self._ops, actions, shape, self.agents, NUM_SKILLS).T
        shape = (self.num_envs, self.num_agents, CONTINUOUS_SIZE)
        checked = batched_actions(self._ops, actions, shape, self.agents)
        return checked.permute(1, 2, 0) if self.backend == "torch" else checked.transpose(1, 2, 0)  # a new array

    def state(self) -> Any:
        """Global state of every world, ``(num_envs, 185)`` (see the full_match_v0 docs)."""
        check_started(self._rng is not None, "state")
        return self._tensor(self._sim.global_state()).T

    def statistics(self, world: int) -> dict[str, Any]:
        """Match statistics of world ``world`` so far (goals, possession, shots, passes, events)."""
        world = self._check_world(world)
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
