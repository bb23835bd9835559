"""The batched simulators as Gymnasium vector environments: ``gymnasium.make_vec``'s fast path.

``gymnasium.make_vec("soccerzoo/VSSSAttacker-v0", num_envs=N)`` (and ``FullMatchPlayer-v0``)
returns a :class:`BatchedVectorEnv` over the environment's batched API: all ``N`` worlds are
stepped by one call into the compiled kernels, instead of ``N`` Python environments in a
``SyncVectorEnv``. ``vectorization_mode="sync"`` (or ``"async"``) still gives Gymnasium's own
vector env over ``N`` single environments; both follow the same episodes for a seed only in
distribution (the batched worlds have generators of their own, see ``batched_env``).

Gymnasium's conventions hold: NumPy arrays in and out, observations ``(N, D)``, actions
``(N, *action_shape)``, rewards ``(N,)`` (float32, as the kernels compute them),
``terminated`` and ``truncated`` ``(N,)`` bool, and ``metadata["autoreset_mode"]`` is
``AutoresetMode.SAME_STEP``: a world that ends is reset in the same step, its last
observation is in ``info["final_obs"]`` (rows where ``info["_final_obs"]`` is True). The rest
of ``info`` is the batched API's, as arrays with the world first (the single agent's axis
dropped): e.g. ``reward_terms``, ``episode_return``, ``episode_length`` and, for the player
with discrete actions, ``action_mask`` ``(N, 16)``.

Keywords other than ``num_envs`` go to the batched API (``difficulty``, ``obs``, ``max_cycles``,
... for the attacker; ``controlled`` (one player), ``action_type``, ``opponent``, ... for the
player; ``num_threads`` and ``device="cpu"`` for both). The batched API needs torch
(``pip install 'soccerzoo[torch]'``).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from .engine.validation import check_seed

__all__ = ["BatchedVectorEnv", "make_vsss_attacker_vector", "make_full_match_player_vector"]


class BatchedVectorEnv(VectorEnv):
    """A Gymnasium ``VectorEnv`` over a SoccerZoo batched environment with one learning agent.

    Args:
        batched: a ``VSSSBatchedEnv`` or ``FullMatchBatchedEnv`` whose ``agents`` is one name.
        observation_space, action_space: the single agent's spaces.
        name: the Gymnasium id, for messages and ``spec``-less ``repr``.
    """

    def __init__(self, batched: Any, observation_space: spaces.Space, action_space: spaces.Space, name: str):
        agents = list(batched.agents)
        if len(agents) != 1:
            raise ValueError(f"{name} as a vector env needs exactly one learning agent, got {agents}")
        self._batched = batched
        self.agent = agents[0]
        self.num_envs = int(batched.num_envs)
        self.single_observation_space = observation_space
        self.single_action_space = action_space
        self.observation_space = batch_space(observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.metadata = {"autoreset_mode": AutoresetMode.SAME_STEP, "name": name}
        self.render_mode = None

    @property
    def batched(self) -> Any:
        """The batched environment behind this vector env (torch tensors, every agent axis)."""
        return self._batched

    def reset(self, *, seed: int | list[int] | None = None, options: dict | None = None) -> tuple[np.ndarray, dict]:
        """Reset every world. ``seed``: one integer for the whole batch (each world derives a stream
        of its own from it) or ``None``; per-world seed lists are refused (the batch has one key)."""
        if isinstance(seed, (list, tuple)):
            raise ValueError(
                f"{self.metadata['name']}: reset takes one seed for all {self.num_envs} worlds (each derives its own "
                f"stream from it), not a list of {len(seed)}"
            )
        seed = check_seed(seed)
        obs, info = self._batched.reset(seed=seed, options=options)
        return _agent_rows(obs), _numpy_info(info)

    def step(self, actions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict]:
        """Step every world with ``actions`` ``(num_envs, *action_shape)``."""
        actions = np.asarray(actions)
        expected = (self.num_envs, *self.single_action_space.shape)
        if actions.shape != expected:
            raise ValueError(
                f"{self.metadata['name']}: actions must have shape {expected} (num_envs, *action_shape), "
                f"got {actions.shape}"
            )
        obs, reward, terminated, truncated, info = self._batched.step(actions[:, None])
        out = _numpy_info(info)
        done = np.asarray(terminated.cpu()) | np.asarray(truncated.cpu())
        if "final_obs" in out:
            out["_final_obs"] = done
        return (
            _agent_rows(obs),
            _agent_rows(reward),
            np.asarray(terminated.cpu(), dtype=bool),
            np.asarray(truncated.cpu(), dtype=bool),
            out,
        )

    def render(self) -> Any:
        return self._batched.render()

    def close_extras(self, **kwargs: Any) -> None:
        self._batched.close()


def _agent_rows(tensor: Any) -> np.ndarray:
    """``(N, 1, ...)`` tensor -> ``(N, ...)`` array (the single agent's axis dropped)."""
    return np.asarray(tensor.cpu())[:, 0]


def _numpy_info(info: Mapping[str, Any]) -> dict[str, Any]:
    """The batched info as NumPy arrays, world first; a single agent's axis 1 is dropped."""
    out: dict[str, Any] = {}
    for key, value in info.items():
        if isinstance(value, Mapping):
            out[key] = _numpy_info(value)
            continue
        array = np.asarray(value.cpu()) if hasattr(value, "cpu") else np.asarray(value)
        out[key] = array[:, 0] if array.ndim >= 2 and array.shape[1] == 1 else array
    return out


def make_vsss_attacker_vector(num_envs: int = 1, **kwargs: Any) -> BatchedVectorEnv:
    """The vector entry point of ``soccerzoo/VSSSAttacker-v0``: ``vsss_v0.batched_env(num_envs,
    controlled=("blue_0",), **kwargs)`` as a Gymnasium vector env."""
    from . import vsss_v0

    kwargs.setdefault("controlled", ("blue_0",))
    batched = vsss_v0.batched_env(num_envs, **kwargs)
    wheels = spaces.Box(-1.0, 1.0, (2,), np.float32)
    return BatchedVectorEnv(batched, batched.single_observation_space, wheels, "soccerzoo/VSSSAttacker-v0")


def make_full_match_player_vector(num_envs: int = 1, **kwargs: Any) -> BatchedVectorEnv:
    """The vector entry point of ``soccerzoo/FullMatchPlayer-v0``: ``full_match_v0.batched_env(num_envs,
    controlled=["left_9"], **kwargs)`` as a Gymnasium vector env."""
    from . import full_match_v0
    from .gymnasium_envs import FULL_MATCH_PLAYER

    kwargs.setdefault("controlled", [FULL_MATCH_PLAYER])
    batched = full_match_v0.batched_env(num_envs, **kwargs)
    box = spaces.Box(-1.0, 1.0, (batched.observation_size,), np.float32)
    return BatchedVectorEnv(batched, box, batched.single_action_space, "soccerzoo/FullMatchPlayer-v0")
