"""A SoccerZoo batched environment as a native TorchRL ``EnvBase``: the fast path for training.

The batched environments (``vsss_v0.batched_env``, ``full_match_v0.batched_env``) step many
worlds with one call and return torch tensors; :class:`BatchedTorchRLEnv` hands them to
TorchRL without per-step Python dictionaries. It uses the layout of TorchRL's
``PettingZooWrapper`` with one group, so the same losses and modules work on both adapters:

* ``("agents", "observation")`` ``(B, A, D)``; ``("agents", "action_mask")`` ``(B, A, n)`` for
  discrete actions; ``"state"`` ``(B, S)`` with ``return_state=True`` (centralised critics);
* ``("agents", "action")`` ``(B, A, act)`` in [-1, 1], or ``(B, A)`` integers (categorical);
* ``("agents", "reward")`` ``(B, A, 1)``; ``("agents", "episode_reward")`` ``(B, A, 1)``, the
  return of the episode so far (TorchRL's ``RewardSum`` key), kept by the batched env itself;
* ``done``, ``terminated``, ``truncated`` at the root ``(B, 1)`` and per agent ``(B, A, 1)``.

The batched environments reset a finished world in the same step. TorchRL resets it in a
separate call instead, so ``_step`` returns the observation the world ended on (what a
bootstrap needs) and keeps the new episode's first observation for the ``_reset`` that the
collector sends next.
"""

from __future__ import annotations

from typing import Any

import torch
from tensordict import TensorDict, TensorDictBase
from torchrl.data import Bounded, Categorical, Composite, Unbounded
from torchrl.envs import EnvBase

__all__ = ["BatchedTorchRLEnv", "GROUP", "group_keys"]

GROUP = "agents"  # the one agent group, as PettingZooWrapper names an all-in-one group


def group_keys(*names: str) -> dict[str, tuple[str, str]]:
    """``{name: ("agents", name)}``: a TorchRL loss's ``set_keys`` for per-agent data."""
    return {name: (GROUP, name) for name in names}


class BatchedTorchRLEnv(EnvBase):
    """Present ``batched`` (a SoccerZoo batched environment) to TorchRL; see the module docs."""

    def __init__(self, batched: Any, *, return_state: bool = False):
        num_envs, num_agents = batched.num_envs, batched.num_agents
        super().__init__(device=batched.device, batch_size=torch.Size([num_envs]))
        self.batched = batched
        self.return_state = return_state
        self.agent_names = list(batched.agents)
        self.n_agents = num_agents
        action_space = getattr(batched, "single_action_space", None)
        self.discrete = action_space is not None and hasattr(action_space, "n")
        group_shape = (num_envs, num_agents)
        observation = {
            "observation": Unbounded((*group_shape, batched.observation_size), device=self.device),
            "episode_reward": Unbounded((*group_shape, 1), device=self.device),
        }
        if self.discrete:
            self.num_actions = int(action_space.n)
            action = Categorical(self.num_actions, group_shape, device=self.device)
            observation["action_mask"] = Categorical(2, (*group_shape, self.num_actions), dtype=torch.bool)
        else:
            size = action_space.shape[0] if action_space is not None else 2
            action = Bounded(-1.0, 1.0, (*group_shape, size), device=self.device)
        spec = Composite({GROUP: Composite(observation, shape=group_shape)}, shape=(num_envs,))
        if return_state:
            spec["state"] = Unbounded((num_envs, batched.state_size), device=self.device)
        self.observation_spec = spec
        self.action_spec = Composite({GROUP: Composite({"action": action}, shape=group_shape)}, shape=(num_envs,))
        self.reward_spec = Composite(
            {GROUP: Composite({"reward": Unbounded((*group_shape, 1))}, shape=group_shape)}, shape=(num_envs,)
        )
        flag = Categorical(2, (num_envs, 1), dtype=torch.bool)
        agent_flag = Categorical(2, (*group_shape, 1), dtype=torch.bool)
        self.done_spec = Composite(
            {
                "done": flag,
                "terminated": flag.clone(),
                "truncated": flag.clone(),
                GROUP: Composite(
                    {"done": agent_flag, "terminated": agent_flag.clone(), "truncated": agent_flag.clone()},
                    shape=group_shape,
                ),
            },
            shape=(num_envs,),
        )
        self._seed: int | None = None
        self._next_start: TensorDict | None = None  # first observations of the episodes the last step began
        self._restored: TensorDictBase | None = None

    # -- TorchRL's hooks ----------------------------------------------------------------------
    def _set_seed(self, seed: int | None) -> None:
        self._seed = seed

    def _reset(self, tensordict: TensorDictBase | None = None, **kwargs: Any) -> TensorDictBase:
        if self._restored is not None:  # the first reset after restore(): carry on where the run was saved
            restored, self._restored = self._restored, None
            return restored
        partial = tensordict is not None and "_reset" in tensordict
        if partial and self._next_start is not None:
            # the worlds were already reset by the batched env in the last step
            return self._next_start.clone()
        obs, info = self.batched.reset(seed=self._seed)
        self._seed = None  # a seed starts one sequence of episodes; later full resets continue it
        mask = self.batched.action_mask() if self.discrete else None
        return self._observation(obs, mask)

    def _step(self, tensordict: TensorDictBase) -> TensorDictBase:
        action = tensordict.get((GROUP, "action"))
        obs, reward, terminated, truncated, info = self.batched.step(action)
        mask = info.get("action_mask") if self.discrete else None
        out = self._observation(info["final_obs"], mask)
        out.set((GROUP, "episode_reward"), info["episode_return"].reshape(*out.batch_size, self.n_agents, 1).clone())
        self._next_start = self._observation(obs, mask)
        shape = (self.batch_size[0], 1)
        term = terminated.reshape(shape).to(torch.bool)
        trunc = truncated.reshape(shape).to(torch.bool)
        done = term | trunc
        agents = (self.batch_size[0], self.n_agents, 1)
        out.set("done", done)
        out.set("terminated", term)
        out.set("truncated", trunc)
        group = out.get(GROUP)
        group.set("reward", reward.reshape(agents).to(torch.float32).clone())
        group.set("done", done.unsqueeze(1).expand(agents).clone())
        group.set("terminated", term.unsqueeze(1).expand(agents).clone())
        group.set("truncated", trunc.unsqueeze(1).expand(agents).clone())
        return out

    # -- saving and restoring a run ---------------------------------------------------------
    def snapshot(self) -> dict[str, Any]:
        """Everything needed to carry on exactly, as plain data (tensors, numbers, strings): the
        worlds' :meth:`~soccerzoo.envs.engine.batched.BatchedEnvBase.state_dict` and the pending
        first observations (a TensorDict's ``state_dict``)."""
        from .resume import tensordict_state

        return {"batched": self.batched.state_dict(), "next_start": tensordict_state(self._next_start)}

    def restore(self, snapshot: dict[str, Any], current: dict[str, Any]) -> None:
        """Put back a :meth:`snapshot` into these worlds (built with the same arguments); the
        next full reset returns ``current`` (the ``state_dict`` of the collector's observation
        when the run was saved) instead of starting new episodes. ``ValueError`` naming the
        problem for a snapshot that does not fit, before anything changes."""
        from .resume import tensordict_from_state

        if not isinstance(snapshot, dict) or set(snapshot) != {"batched", "next_start"}:
            got = sorted(snapshot) if isinstance(snapshot, dict) else type(snapshot).__name__
            raise ValueError(f"an environment snapshot must be {{'batched': ..., 'next_start': ...}}, got {got}")
        next_start = self._checked_observation("next_start", tensordict_from_state(snapshot["next_start"]))
        restored = self._checked_observation("the collector's observation", tensordict_from_state(current))
        if restored is None:
            raise ValueError("the collector's observation is missing")
        self.batched.load_state_dict(snapshot["batched"])
        self._next_start = next_start
        self._restored = restored

    def _checked_observation(self, what: str, td: TensorDictBase | None) -> TensorDictBase | None:
        """``td`` if it has this env's batch size and its observations' keys, shapes and dtypes."""
        if td is None:
            return None
        if tuple(td.batch_size) != tuple(self.batch_size):
            raise ValueError(f"{what} has batch size {tuple(td.batch_size)}, expected {tuple(self.batch_size)}")
        spec = self.full_observation_spec
        for key in spec.keys(True, True):
            value = td.get(key, None)
            if value is None or value.shape != spec[key].shape or value.dtype != spec[key].dtype:
                found = "nothing" if value is None else f"{tuple(value.shape)} {value.dtype}"
                raise ValueError(f"{what}: {key} must be {tuple(spec[key].shape)} {spec[key].dtype}, found {found}")
        return td.to(self.device)

    # -- helpers ------------------------------------------------------------------------------
    def _observation(self, obs: torch.Tensor, mask: torch.Tensor | None) -> TensorDict:
        group_shape = (self.batch_size[0], self.n_agents)
        group = TensorDict(
            {
                "observation": obs.to(torch.float32).contiguous().clone(),
                "episode_reward": torch.zeros((*group_shape, 1), device=self.device),
            },
            batch_size=group_shape,
        )
        if mask is not None:
            group.set("action_mask", mask.to(torch.bool).contiguous().clone())
        td = TensorDict({GROUP: group}, batch_size=self.batch_size, device=self.device)
        if self.return_state:
            td.set("state", self.batched.state().to(torch.float32).contiguous().clone())
        return td

    def set_difficulty(self, difficulty: Any) -> None:
        """The VSSS curriculum's difficulty for episodes that start from now on."""
        self.batched.set_difficulty(difficulty)
