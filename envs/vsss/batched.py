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
``touched`` ``(num_envs, A)`` float32 (1 where the agent's robot has touched the ball in the
episode, as of the end of the step: of the finished episode where a world is done, the new
episode's from its first step on; SoccerZoo's evaluation counts a goal for an agent only where
it is 1),
``reward_terms`` (each term ``(num_envs, A)``, as in the PettingZoo infos), and
``episode_return`` ``(num_envs, A)`` and ``episode_length`` ``(num_envs,)`` (int64) of the
episode so far (of the finished episode where a world is done).
Everything returned is a torch tensor on ``device``; tensors may be non-contiguous views
(call ``.contiguous()`` where a kernel needs it) and are never written to afterwards.

The simulation is :class:`~soccerzoo.envs.vsss.simulation.VSSSSimulation`, the same code the
PettingZoo environment runs: one call into the compiled kernels per step for every world,
shared out over ``num_threads`` CPU threads (default: every core, 1 inside pytest-xdist
workers). The tensors it returns share memory with the kernels' output arrays
(``torch.from_numpy``, no copies). After ``reset(seed=s)`` every world has a random stream of
its own; world ``i`` follows the trajectory of a ``vsss_v0`` ParallelEnv reset with
``seed=s, options={"world": i}`` and given the same actions (reset without a seed after each
episode).
"""

from __future__ import annotations

import numbers
from typing import Any

import numpy as np

from ..engine.batched import BatchedEnvBase, parse_device
from ..engine.gpu import check_kernel_device
from ..engine.launch import check_num_threads
from ..engine.validation import (
    batched_actions,
    check_choice,
    check_reset_options,
    check_seed,
    check_started,
    excerpt,
    real_values,
)
from .config import check_difficulty
from .observations import STATE_SIZE
from .rewards import TERMS
from .simulation import VSSSSimulation
from .vsss import check_arguments, make_config, observation_box

__all__ = ["VSSSBatchedEnv", "batched_env"]


class VSSSBatchedEnv(BatchedEnvBase):
    """``num_envs`` VSSS worlds stepped together (see the module docs)."""

    metadata = {"name": "vsss_v0", "render_modes": ["rgb_array"], "autoreset_mode": "same_step"}

    def __init__(self, num_envs: int, device: Any = "cpu", *, backend: str = "auto", num_threads: int | None = None,
                 **kwargs: Any):  # fmt: skip
        check_arguments(kwargs, extra=("backend", "num_threads"))
        self.config = make_config(**kwargs)
        check_choice("backend", backend, ("auto", "numba"))
        check_kernel_device(parse_device(device))
        super().__init__(num_envs, device, "auto")  # actions are checked on NumPy on a CPU, on torch on a GPU
        self.backend = "numba"
        self.num_threads = check_num_threads(num_threads)
        self._sim = VSSSSimulation(self.config, self.num_envs, autoreset=True, num_threads=self.num_threads,
                                   device="cpu" if self.device.type == "cpu" else self.device)  # fmt: skip
        self.agents = list(self.config.controlled)
        self.num_agents = len(self.agents)
        self.single_observation_space = observation_box(self.config)
        self.observation_size = self.single_observation_space.shape[0]
        self.state_size = STATE_SIZE
        self._started = 0  # 1 once reset: a counter of the saved state

    # -- Gymnasium-style vector API ---------------------------------------------------------
    def reset(self, seed: int | None = None, options: dict | None = None) -> tuple[Any, dict[str, Any]]:
        """Start new episodes in every world; returns ``(obs, info)``.

        ``seed``: see :func:`~soccerzoo.envs.engine.validation.check_seed`; every world gets a
        stream of its own (:mod:`soccerzoo.envs.engine.rng`); without a seed every world
        continues its stream (fresh ones from the operating system's entropy at the first
        reset). ``options``: ``None`` or ``{"difficulty": d}`` (a number or one per world, as
        :meth:`set_difficulty`, kept for later episodes too); other keys raise ``ValueError``.
        Nothing changes when an argument is refused.
        """
        seed = check_seed(seed)
        options = check_reset_options("vsss_v0 batched_env", options, ("difficulty",))
        if "difficulty" in options:
            self.set_difficulty(options["difficulty"])
        if seed is not None or not self._started:
            self._sim.seed(seed)
        self._started = 1
        return self._tensor(self._sim.reset()), {}

    def step(self, actions: Any) -> tuple[Any, Any, Any, Any, dict[str, Any]]:
        """Step every world; finished worlds start their next episode (see module docs)."""
        check_started(self._started, "step")
        act = batched_actions(self._ops, actions, (self.num_envs, self.num_agents, 2), self.agents)
        res = self._sim.step(act.contiguous() if self.device.type != "cpu" else np.ascontiguousarray(act))
        tensor = self._tensor
        info = {
            "final_obs": tensor(res.final_obs),
            "goal": tensor(res.goal),
            "touched": tensor(res.touched),
            "reward_terms": {name: tensor(res.terms[..., k]) for k, name in enumerate(TERMS)},
            "episode_return": tensor(res.episode_return),
            "episode_length": tensor(res.episode_length),
        }
        return tensor(res.obs), tensor(res.reward), tensor(res.terminated), tensor(res.truncated), info

    def state(self) -> Any:
        """Global state of every world, ``(num_envs, 47)`` (see the vsss_v0 docs)."""
        check_started(self._started, "state")
        return self._tensor(self._sim.global_state())

    def _new_renderer(self) -> Any:
        from .rendering import FieldRenderer

        return FieldRenderer(self.config)

    def _state_fields(self) -> dict[str, tuple[Any, str]]:
        """The worlds' mutable state for :meth:`state_dict`: every world array of the
        simulation (generators included) and whether the env was reset."""
        named = {f"sim.{name}": (self._sim, name) for name in VSSSSimulation.ARRAYS}
        return {**named, "started": (self, "_started")}

    # -- curriculum -------------------------------------------------------------------------
    @property
    def difficulty(self) -> Any:
        """Difficulty each world's next episode starts with, ``(num_envs,)``: a copy (writing
        into it changes nothing; :meth:`set_difficulty` does)."""
        return self._tensor(self._sim.next_difficulty.copy())

    def set_difficulty(self, difficulty: Any) -> None:
        """Difficulty for episodes that start from now on: a number (also a 0-d array or
        tensor), or one per world (``(num_envs,)``, a sequence, NumPy array or tensor), each
        finite and in [0, 1].

        ``ValueError`` for anything else (a bool, a wrong shape, NaN, a value outside [0, 1]),
        and the old difficulty stays.
        """
        if isinstance(difficulty, numbers.Real) and not isinstance(difficulty, bool):
            self._sim.set_next_difficulty(check_difficulty(difficulty))
            return
        values = real_values("difficulty", difficulty).astype(np.float64)
        if values.shape == ():
            self._sim.set_next_difficulty(check_difficulty(float(values)))
            return
        if values.shape != (self.num_envs,):
            raise ValueError(f"difficulty must be a number or have shape ({self.num_envs},), got {values.shape}")
        if not np.isfinite(values).all() or values.min() < 0 or values.max() > 1:
            raise ValueError(f"difficulty must be finite and in [0, 1] for every world, got {excerpt(values)}")
        self._sim.set_next_difficulty(values)


def batched_env(num_envs: int, device: Any = "cpu", **kwargs: Any) -> VSSSBatchedEnv:
    """``num_envs`` VSSS worlds on ``device`` (takes ``num_threads`` and the vsss_v0 arguments)."""
    return VSSSBatchedEnv(num_envs, device, **kwargs)
