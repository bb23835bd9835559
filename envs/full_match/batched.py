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
environment runs: one call into the compiled kernels per step for every world, shared out
over ``num_threads`` CPU threads (default: every core, 1 inside pytest-xdist workers). The
tensors it returns share memory with the kernels' fresh output arrays (no copies). After
``reset(seed=s)`` world ``i`` has the random stream of world ``i`` of a batch seeded ``s``
(:mod:`soccerzoo.envs.engine.rng`).

On ``device="cuda"`` (a GPU that torch finds) the worlds live in torch CUDA tensors and a step
is one launch of the CUDA kernels of :mod:`.cuda`, one thread per world; actions are checked
by torch on the device and everything returned is a tensor on it.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..engine.batched import BatchedEnvBase, parse_device
from ..engine.gpu import check_kernel_device
from ..engine.launch import check_num_threads
from ..engine.validation import (
    batched_actions,
    batched_discrete_actions,
    check_choice,
    check_reset_options,
    check_seed,
    check_started,
)
from .agents import STATE_SIZE
from .cycle import FINAL_FIELDS
from .full_match import action_space, check_arguments, make_config
from .simulation import CONTINUOUS_SIZE, NUM_SKILLS, FullMatchSimulation
from .state import EVENTS

__all__ = ["FullMatchBatchedEnv", "batched_env"]


def _copy(x: Any) -> Any:
    """A copy of an array or a tensor."""
    return x.copy() if isinstance(x, np.ndarray) else x.clone()


class _InPlace(dict):
    """The simulation's arrays by name; assigning a name copies into the array (views of it stay valid)."""

    def __setitem__(self, key: str, value: Any) -> None:
        target = dict.__getitem__(self, key)
        if isinstance(target, np.ndarray):
            target[...] = value
        else:  # a tensor of a GPU simulation
            target.copy_(value)


class FullMatchBatchedEnv(BatchedEnvBase):
    """``num_envs`` full matches stepped together (see the module docs)."""

    metadata = {"name": "full_match_v0", "render_modes": ["rgb_array"], "autoreset_mode": "same_step"}

    def __init__(self, num_envs: int, device: Any = "cpu", *, backend: str = "auto", num_threads: int | None = None,
                 **kwargs: Any):  # fmt: skip
        check_arguments(kwargs, extra=("backend", "num_threads"))
        self.config = make_config(**kwargs)
        check_choice("backend", backend, ("auto", "numba"))
        check_kernel_device(parse_device(device), "full_match_v0")
        super().__init__(num_envs, device, "auto")  # actions are checked on NumPy on a CPU, on torch on a GPU
        self.backend = "numba"
        self.num_threads = check_num_threads(num_threads)
        self._gpu = self.device.type != "cpu"
        self._sim = FullMatchSimulation(self.config, self.num_envs, autoreset=True, num_threads=self.num_threads,
                                        device=self.device if self._gpu else "cpu")  # fmt: skip
        self.agents = list(self.config.controlled)
        self.num_agents = len(self.agents)
        self.observation_size = self._sim.observation_size
        self.state_size = STATE_SIZE
        self.single_action_space = action_space(self.config)
        self._discrete = self.config.action_type == "discrete"
        self._episode_return = self._zero_returns()
        self._started = 0  # 1 once reset: a counter of the saved state

    # -- Gymnasium-style vector API ---------------------------------------------------------
    def reset(self, seed: int | None = None, options: dict | None = None) -> tuple[Any, dict[str, Any]]:
        """Start new matches in every world; returns ``(obs, info)``.

        ``seed``: see :func:`~soccerzoo.envs.engine.validation.check_seed`; without one every
        world continues its stream. ``options``: ``None`` or ``{}``; the full match has no
        reset options, so any key raises ``ValueError``.
        """
        seed = check_seed(seed)
        check_reset_options("full_match_v0 batched_env", options, ())
        if seed is not None or not self._started:
            self._sim.seed(seed)
        obs = self._sim.reset()
        self._started = 1
        self._episode_return = self._zero_returns()
        return self._tensor(obs), {}

    def step(self, actions: Any) -> tuple[Any, Any, Any, Any, dict[str, Any]]:
        """Step every world; finished matches start again (see module docs)."""
        check_started(self._started, "step")
        res = self._sim.step(self._check_actions(actions))
        returns = self._episode_return + res.reward
        done = res.done > 0.0
        if self._gpu:
            self._episode_return = self._torch.where(done[:, None], 0.0, returns)
        else:
            self._episode_return = np.where(done[:, None], 0.0, returns).astype(np.float32)
        tensor = self._tensor
        final = {name: tensor(res.final[:, k]) for k, name in enumerate(FINAL_FIELDS)}
        final.update({f"events_{e}": tensor(res.final[:, len(FINAL_FIELDS) + k]) for k, e in enumerate(EVENTS)})
        info = {
            "final_obs": tensor(res.final_obs),
            "reward_terms": {k: tensor(v) for k, v in res.terms.items()},
            "scored": tensor(res.scored),
            "episode_return": tensor(returns),
            "events": {e: tensor(res.events[:, k]) for k, e in enumerate(EVENTS)},
            "final": final,
        }
        if self._discrete:
            info["action_mask"] = tensor(_copy(res.masks))  # the env keeps its own: action_mask() reads it
        terminated = tensor(done)
        return tensor(res.obs), tensor(res.reward), terminated, self._torch.zeros_like(terminated), info

    def action_mask(self) -> Any:
        """The current action masks, ``(num_envs, A, 16)`` (discrete actions only; 1 = allowed)."""
        if not self._discrete:
            raise ValueError("action masks exist for action_type='discrete' only")
        check_started(self._started, "action_mask")
        return self._tensor(_copy(self._sim.last_masks))  # a copy: writing into it changes nothing

    def _check_actions(self, actions: Any) -> Any:
        """The actions as the kernels take them (``(B, A)`` int64 skills or ``(B, A, 6)``
        float64; on a GPU ``(B, A, k)`` float64 tensors on the device, skills as ``(B, A, 1)``),
        checked by :func:`~soccerzoo.envs.engine.validation.batched_discrete_actions` or
        :func:`~soccerzoo.envs.engine.validation.batched_actions` (a ``ValueError`` naming the problem)."""
        if self._discrete:
            shape = (self.num_envs, self.num_agents)
            checked = batched_discrete_actions(self._ops, actions, shape, self.agents, NUM_SKILLS)
            if self._gpu:
                return checked.to(self._torch.float64)[:, :, None].contiguous()
            return np.ascontiguousarray(checked, dtype=np.int64)
        shape = (self.num_envs, self.num_agents, CONTINUOUS_SIZE)
        checked = batched_actions(self._ops, actions, shape, self.agents)
        if self._gpu:
            return checked.to(self._torch.float64).contiguous()
        return np.ascontiguousarray(checked, dtype=np.float64)

    def _zero_returns(self) -> Any:
        """Zero running returns ``(num_envs, A)`` float32 (a tensor on the device on a GPU)."""
        if self._gpu:
            return self._torch.zeros((self.num_envs, self.num_agents), dtype=self._torch.float32, device=self.device)
        return np.zeros((self.num_envs, self.num_agents), dtype=np.float32)

    def state(self) -> Any:
        """Global state of every world, ``(num_envs, 185)`` (see the full_match_v0 docs)."""
        check_started(self._started, "state")
        return self._tensor(self._sim.global_state())

    def statistics(self, world: int) -> dict[str, Any]:
        """Match statistics of world ``world`` so far (goals, possession, shots, passes, events)."""
        world = self._check_world(world)
        return self._sim.statistics(world)

    def _new_renderer(self) -> Any:
        from .rendering import MatchRenderer

        return MatchRenderer(self.config)

    def load_state_dict(self, state: Any) -> None:
        """Put back a :meth:`state_dict` (see :class:`~soccerzoo.envs.engine.batched.BatchedEnvBase`);
        the action masks are recomputed from the restored worlds."""
        super().load_state_dict(state)
        self._sim.refresh_masks()

    def _state_fields(self) -> dict[str, tuple[Any, str]]:
        """The matches' mutable state for :meth:`state_dict`: every world array of the
        simulation (generators included), the running returns and whether the env was reset."""
        arrays = _InPlace({name: getattr(self._sim, name) for name in FullMatchSimulation.ARRAYS})
        named = {f"sim.{name}": (arrays, name) for name in FullMatchSimulation.ARRAYS}
        return {**named, "episode_return": (self, "_episode_return"), "started": (self, "_started")}


def batched_env(num_envs: int, device: Any = "cpu", **kwargs: Any) -> FullMatchBatchedEnv:
    """``num_envs`` full matches on ``device`` (takes ``num_threads`` and the full_match_v0 arguments)."""
    return FullMatchBatchedEnv(num_envs, device, **kwargs)
