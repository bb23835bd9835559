"""Many VSSS worlds at once, on torch tensors: the fast path for massively parallel training.

:class:`VSSSBatchedEnv` steps ``num_envs`` worlds with one call. It follows Gymnasium's
vector-environment conventions: ``reset(seed=None, options=None) -> (obs, info)`` (the one
option is ``difficulty``), ``step(actions) -> (obs, reward, terminated, truncated, info)``, and
finished worlds reset automatically in the same step (``info["final_obs"]`` keeps the
observation they ended on, for bootstrapping). Actions may be tensors, arrays or lists of any
real dtype (torch ``bfloat16`` included); they are checked and clipped as in the ParallelEnv
(:func:`~soccerzoo.envs.engine.validation.batched_actions`).

Shapes, with A learning agents (``controlled``): observations ``(num_envs, A, D)``, actions
``(num_envs, A, 2)``, rewards ``(num_envs, A)``, terminated/truncated ``(num_envs,)``.
``info`` holds ``final_obs`` ``(num_envs, A, D)`` (the observation each world ended the step
in, before any reset), ``goal`` ``(num_envs,)`` (+1 blue scored, -1 yellow scored, 0),
``reward_terms`` (each term ``(num_envs, A)``, as in the PettingZoo infos), and
``episode_return`` ``(num_envs, A)`` and ``episode_length`` ``(num_envs,)`` (int64) of the
episode so far (of the finished episode where a world is done).
Everything returned is a torch tensor on ``device``; tensors may be non-contiguous views
(call ``.contiguous()`` where a kernel needs it) and are never written to afterwards.

The simulation is :class:`~soccerzoo.envs.vsss.simulation.VSSSSimulation`, the same code the
PettingZoo environment runs. On a CPU it runs on NumPy float32 arrays by default (measured
faster there than torch eager for this workload) and hands out tensors that share their
memory; on CUDA it runs on torch. ``backend="torch"`` forces torch on a CPU too.
"""

from __future__ import annotations

import numbers
from typing import Any

import numpy as np

from ..engine.batched import BatchedEnvBase
from ..engine.validation import batched_actions, check_reset_options, check_seed, check_started, excerpt, real_values
from .config import check_difficulty
from .observations import STATE_SIZE
from .simulation import VSSSSimulation
from .vsss import check_arguments, make_config, observation_box

__all__ = ["VSSSBatchedEnv", "batched_env"]


class VSSSBatchedEnv(BatchedEnvBase):
    """``num_envs`` VSSS worlds stepped together (see the module docs)."""

    metadata = {"name": "vsss_v0", "render_modes": ["rgb_array"], "autoreset_mode": "same_step"}

    def __init__(self, num_envs: int, device: Any = "cpu", *, backend: str = "auto", **kwargs: Any):
        check_arguments(kwargs, extra=("backend",))
        self.config = make_config(**kwargs)
        super().__init__(num_envs, device, backend)
        self._sim = VSSSSimulation(self._ops, self.config, self.num_envs)
        self.agents = list(self.config.controlled)
        self.num_agents = len(self.agents)
        self.single_observation_space = observation_box(self.config)
        self.observation_size = self.single_observation_space.shape[0]
        self.state_size = STATE_SIZE
        self._rng = None
        self._difficulty = self._ops.full((num_envs,), self.config.difficulty)
        self._episode_return = self._ops.zeros((self.num_agents, num_envs))

    # -- Gymnasium-style vector API ---------------------------------------------------------
    def reset(self, seed: int | None = None, options: dict | None = None) -> tuple[Any, dict[str, Any]]:
        """Start new episodes in every world; returns ``(obs, info)``.

        ``seed``: see :func:`~soccerzoo.envs.engine.validation.check_seed`. ``options``: ``None``
        or ``{"difficulty": d}`` (a number or one per world, as :meth:`set_difficulty`, kept
        for later episodes too); other keys raise ``ValueError``. Nothing changes when an
        argument is refused.
        """
        seed = check_seed(seed)
        options = check_reset_options("vsss_v0 batched_env", options, ("difficulty",))
        if "difficulty" in options:
            self.set_difficulty(options["difficulty"])
        if seed is not None or self._rng is None:
            self._rng = self._ops.make_rng(seed)
        self._sim.reset(self._rng, None, self._difficulty)
        self._episode_return = self._ops.zeros((self.num_agents, self.num_envs))
        return self._batch_first(self._sim.observe()), {}

    def step(self, actions: Any) -> tuple[Any, Any, Any, Any, dict[str, Any]]:
        """Step every world; finished worlds start their next episode (see module docs)."""
        check_started(self._rng is not None, "step")
        ops, sim = self._ops, self._sim
        act = batched_actions(ops, actions, (self.num_envs, self.num_agents, 2), self.agents)
        res = sim.step(act[..., 0].T, act[..., 1].T)
        final_obs = sim.observe()  # (A, D, B)
        done = res.terminated | res.truncated
        returns = self._episode_return + res.reward
        lengths = ops.copy(sim.state.steps)  # a reset below rewrites the state in place
        obs = final_obs
        if ops.any_positive(done):
            worlds = done.nonzero()[0] if ops.name == "numpy" else done.nonzero().flatten()
            if worlds.shape[0]:
                sim.reset(self._rng, worlds, self._difficulty[worlds])
                obs = ops.copy(final_obs)
                obs[..., worlds] = sim.observe(worlds)
        self._episode_return = returns * (1.0 - ops.to_float(done))
        info = {
            "final_obs": self._batch_first(final_obs),
            "goal": self._tensor(res.goal),
            "reward_terms": {k: self._tensor(v).T for k, v in res.terms.items()},
            "episode_return": self._tensor(returns).T,
            "episode_length": self._tensor(lengths),
        }
        return (
            self._batch_first(obs),
            self._tensor(res.reward).T,
            self._tensor(res.terminated),
            self._tensor(res.truncated),
            info,
        )

    def state(self) -> Any:
        """Global state of every world, ``(num_envs, 47)`` (see the vsss_v0 docs)."""
        check_started(self._rng is not None, "state")
        return self._tensor(self._sim.global_state()).T

    def _new_renderer(self) -> Any:
        from .rendering import FieldRenderer

        return FieldRenderer(self.config)

    def _state_fields(self) -> dict[str, tuple[Any, str]]:
        """The worlds' mutable state for :meth:`state_dict` (every array of the simulation's
        state, the per-world difficulty and the running returns)."""
        from dataclasses import fields

        state = self._sim.state
        named = {f"state.{f.name}": (state, f.name) for f in fields(state)}
        return {**named, "difficulty": (self, "_difficulty"), "episode_return": (self, "_episode_return")}

    # -- curriculum -------------------------------------------------------------------------
    @property
    def difficulty(self) -> Any:
        """Difficulty each world's next episode starts with, ``(num_envs,)``: a copy (writing
        into it changes nothing; :meth:`set_difficulty` does)."""
        return self._tensor(self._ops.copy(self._difficulty))

    def set_difficulty(self, difficulty: Any) -> None:
        """Difficulty for episodes that start from now on: a number (also a 0-d array or
        tensor), or one per world (``(num_envs,)``, a sequence, NumPy array or tensor), each
        finite and in [0, 1].

        ``ValueError`` for anything else (a bool, a wrong shape, NaN, a value outside [0, 1]),
        and the old difficulty stays.
        """
        if isinstance(difficulty, numbers.Real) and not isinstance(difficulty, bool):
            self._difficulty = self._ops.full((self.num_envs,), check_difficulty(difficulty))
            return
        values = real_values("difficulty", difficulty).astype(np.float64)
        if values.shape == ():
            self._difficulty = self._ops.full((self.num_envs,), check_difficulty(float(values)))
            return
        if values.shape != (self.num_envs,):
            raise ValueError(f"difficulty must be a number or have shape ({self.num_envs},), got {values.shape}")
        if not np.isfinite(values).all() or values.min() < 0 or values.max() > 1:
            raise ValueError(f"difficulty must be finite and in [0, 1] for every world, got {excerpt(values)}")
        self._difficulty = self._ops.asarray(values)


def batched_env(num_envs: int, device: Any = "cpu", **kwargs: Any) -> VSSSBatchedEnv:
    """``num_envs`` VSSS worlds on ``device`` (takes ``backend`` and the vsss_v0 arguments)."""
    return VSSSBatchedEnv(num_envs, device, **kwargs)
