"""A SoccerZoo batched environment as an rsl-rl-lib ``VecEnv``: PPO with one shared policy.

:class:`RslRlVecEnv` presents ``vsss_v0.batched_env`` or ``full_match_v0.batched_env``
(``action_type="continuous"``) to rsl-rl-lib 5.x's ``OnPolicyRunner``. rsl-rl trains one
single-agent policy on ``num_envs`` rows, so the A learning agents of each of the B worlds
are folded into the batch: ``num_envs = B * A`` and row ``b * A + a`` is agent ``a``
(in ``batched.agents`` order) of world ``b``. Every agent runs the same actor and critic
(parameter sharing) on its own observation.

* ``get_observations()`` and ``step()`` return a ``TensorDict`` (batch size ``B * A``) with the
  groups ``"policy"`` ``(B * A, D)`` (the agent's observation) and ``"critic"``: the same
  observation, or with ``critic_state=True`` the observation followed by the world's global
  ``state()`` ``(S,)`` repeated for each of its agents (a centralised critic). All float32,
  contiguous, copies (the batched envs hand out views of arrays they reuse).
* ``step(actions)`` takes ``(B * A, num_actions)``. rsl-rl's Gaussian policy samples are
  unbounded while the environments take actions in [-1, 1], so the adapter clips them (PPO
  keeps the unclipped samples and their log-probabilities; ``BetaDistribution`` is the
  bounded alternative). Actions that are not finite or not of that shape raise ``ValueError``.
* It returns ``(obs, rewards (B * A,) float32, dones (B * A,) int64, extras)``. ``dones`` is 1
  for every agent of a world whose episode ended this step; the world has already started
  its next episode (same-step autoreset) and ``obs`` is the new episode's first observation,
  which is what rsl-rl expects. ``extras["time_outs"]`` (bool) marks the worlds that were
  truncated and not terminated, for PPO's bootstrap ``r += gamma * V(s) * time_out``: VSSS
  episodes truncated after ``max_cycles`` steps. A full match never times out: it ends at
  full time, which its observation shows (match time is an observed feature), so the end is
  a true terminal state and the environment reports it as ``terminated``.
* ``extras["log"]`` (only in steps where some world finished): averages over the episodes that
  finished this step, keys starting with ``"/"`` so that rsl-rl's logger writes them as they
  are: ``/episode/return_mean`` (per agent), ``/episode/length_mean`` (steps), and for VSSS
  ``/episode/goal_rate`` and ``/episode/concede_rate`` (share of episodes ending with a goal
  for / against the agent's team), for full matches ``/episode/goals_for``,
  ``/episode/goals_against`` (per match) and ``/episode/win_rate``. rsl-rl 5.5.1's logger
  averages these per-step means over an iteration (unweighted by how many episodes finished
  in each step). ``extras["episode"]`` is not set: that logger reads ``"episode"`` *instead
  of* ``"log"`` when both are present.

Episode lengths: ``episode_length_buf`` ``(B * A,)`` is each agent's world's step count in
the current episode, read from the environment (VSSS reports it; the adapter counts steps of
full matches). The batched environments keep their own clocks and cannot start an episode
part-way, so assigning other values to ``episode_length_buf`` raises ``ValueError``: call
``OnPolicyRunner.learn(..., init_at_random_ep_len=False)`` (its default). All worlds start
together; VSSS worlds drift apart as soon as some episodes end early with goals.

``make_train_cfg()`` builds a complete ``train_cfg`` for PPO in rsl-rl-lib 5.5.1 (the key names
are those of that release's ``OnPolicyRunner``, ``PPO``, ``MLPModel`` and distributions).

Typical use::

    from soccerzoo.envs import vsss_v0
    from rsl_rl.runners import OnPolicyRunner

    env = RslRlVecEnv(vsss_v0.batched_env(512, "cuda", controlled=("blue_0", "blue_1")), seed=0)
    runner = OnPolicyRunner(env, make_train_cfg(), log_dir="runs/vsss_ppo", device="cuda")
    runner.learn(1500)
"""

from __future__ import annotations

import copy
import inspect
import math
from dataclasses import asdict, dataclass, field, is_dataclass
from typing import Any

import torch
from rsl_rl.env import VecEnv
from tensordict import TensorDict

__all__ = ["RslRlVecEnv", "RslRlEnvCfg", "make_train_cfg", "TRAIN_CFG_KEYS"]


@dataclass(frozen=True)
class RslRlEnvCfg:
    """What the adapter presents, as ``env.cfg`` (rsl-rl's logger hands it to W&B or Neptune,
    whose writers call ``to_dict()`` and fall back to ``dataclasses.asdict``: a plain ``dict``
    would fail there)."""

    env_name: str
    num_worlds: int
    agents: tuple[str, ...]
    num_envs: int
    num_actions: int
    observation_size: int
    state_size: int
    critic_state: bool
    max_episode_length: int
    env_config: dict = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


class RslRlVecEnv(VecEnv):
    """Present ``batched`` (a SoccerZoo batched environment) to rsl-rl; see the module docs.

    Args:
        batched: ``vsss_v0.batched_env(...)`` or ``full_match_v0.batched_env(...,
            action_type="continuous")``.
        critic_state: append the world's global state to the critic's observation.
        seed: seed of the first ``reset`` (the adapter resets the environment on creation,
            since rsl-rl never calls ``reset``).
        restore: a :meth:`snapshot` of an adapter over the same worlds (restored with their
            ``load_state_dict``): carry on without resetting them (resuming a run).
    """

    def __init__(self, batched: Any, *, critic_state: bool = False, seed: int | None = None,
                 restore: dict[str, Any] | None = None) -> None:  # fmt: skip
        from soccerzoo.envs.full_match.batched import FullMatchBatchedEnv
        from soccerzoo.envs.vsss.batched import VSSSBatchedEnv

        if isinstance(batched, VSSSBatchedEnv):
            self._kind = "vsss"
            num_actions = 2
            max_episode_length = int(batched.config.max_cycles)
            teams = [1.0 if name.startswith("blue") else -1.0 for name in batched.agents]
        elif isinstance(batched, FullMatchBatchedEnv):
            if batched.config.action_type != "continuous":
                raise ValueError(
                    "RslRlVecEnv needs continuous actions: rsl-rl-lib 5.x ships only continuous action distributions "
                    "(GaussianDistribution, HeteroscedasticGaussianDistribution, BetaDistribution), so PPO through "
                    "rsl-rl cannot drive the discrete skills; create the environment with action_type='continuous'"
                )
            self._kind = "full_match"
            num_actions = int(batched.single_action_space.shape[0])
            cfg = batched.config
            # a match is 2 halves of the clock plus the BeforeKickOff cycle, in steps of cycles_per_step
            max_episode_length = math.ceil((2 * cfg.half_cycles + 1) / cfg.cycles_per_step)
            teams = [1.0 if name.startswith("left") else -1.0 for name in batched.agents]
        else:
            raise TypeError(
                f"RslRlVecEnv takes vsss_v0.batched_env or full_match_v0.batched_env, got {type(batched).__name__}"
            )
        if not isinstance(critic_state, bool):
            raise TypeError(f"critic_state must be a bool, got {critic_state!r}")
        self.batched = batched
        self.critic_state = critic_state
        self.num_worlds = int(batched.num_envs)
        self.num_agents = int(batched.num_agents)
        self.agents = list(batched.agents)
        self.num_envs = self.num_worlds * self.num_agents
        self.num_actions = num_actions
        self.max_episode_length = max_episode_length
        self.device = batched.device
        self.observation_size = int(batched.observation_size)
        self.state_size = int(batched.state_size)
        self._team = torch.tensor(teams, dtype=torch.float32, device=self.device)  # +1 blue/left, -1 yellow/right
        config = batched.config
        self.cfg = RslRlEnvCfg(
            env_name=batched.metadata["name"],
            num_worlds=self.num_worlds,
            agents=tuple(self.agents),
            num_envs=self.num_envs,
            num_actions=num_actions,
            observation_size=self.observation_size,
            state_size=self.state_size,
            critic_state=critic_state,
            max_episode_length=max_episode_length,
            env_config=_plain(config) if is_dataclass(config) else {},
        )
        self._world_length = torch.zeros(self.num_worlds, dtype=torch.long, device=self.device)
        self._obs: TensorDict | None = None
        if restore is None:
            self.reset(seed)
        else:  # carry on a saved run: the worlds are mid-episode, do not reset them
            self._restore(restore)

    def snapshot(self) -> dict[str, Any]:
        """What ``restore=`` takes to carry on exactly (with the batched env's ``state_dict``):
        the current observations and episode lengths, as tensors."""
        return {
            "policy": self._obs["policy"].clone(),
            "critic": self._obs["critic"].clone(),
            "world_length": self._world_length.clone(),
        }

    def _restore(self, snapshot: Any) -> None:
        """Put back a :meth:`snapshot`; ``ValueError`` naming what does not fit this adapter."""
        critic_size = self.observation_size + (self.state_size if self.critic_state else 0)
        expected = {
            "policy": ((self.num_envs, self.observation_size), torch.float32),
            "critic": ((self.num_envs, critic_size), torch.float32),
            "world_length": ((self.num_worlds,), torch.long),
        }
        if not isinstance(snapshot, dict) or set(snapshot) != set(expected):
            raise ValueError(f"an RslRlVecEnv snapshot must hold {sorted(expected)}")
        for key, (shape, dtype) in expected.items():
            value = snapshot[key]
            if not isinstance(value, torch.Tensor) or tuple(value.shape) != shape or value.dtype != dtype:
                found = (
                    f"{tuple(value.shape)} {value.dtype}" if isinstance(value, torch.Tensor) else type(value).__name__
                )
                raise ValueError(f"RslRlVecEnv snapshot: {key!r} must be {shape} {dtype}, found {found}")
        obs = {key: snapshot[key].to(self.device) for key in ("policy", "critic")}
        self._obs = TensorDict(obs, batch_size=[self.num_envs], device=self.device)
        self._world_length = snapshot["world_length"].to(self.device)

    # -- rsl-rl's VecEnv ------------------------------------------------------------------------
    @property
    def episode_length_buf(self) -> torch.Tensor:
        """Steps of the current episode, ``(B * A,)`` int64 (a copy: writing into it changes nothing)."""
        return self._world_length.repeat_interleave(self.num_agents)

    @episode_length_buf.setter
    def episode_length_buf(self, value: torch.Tensor) -> None:
        value = torch.as_tensor(value, device=self.device)
        if value.shape == (self.num_envs,) and bool((value.long() == self.episode_length_buf).all()):
            return
        raise ValueError(
            "SoccerZoo's batched environments keep their own episode clocks and cannot start episodes part-way, so "
            "episode_length_buf cannot be set; call OnPolicyRunner.learn(..., init_at_random_ep_len=False)"
        )

    def get_observations(self) -> TensorDict:
        """Observations of the current step (``"policy"``, ``"critic"``), ``(B * A, ...)``."""
        return self._obs  # type: ignore[return-value]

    def step(self, actions: torch.Tensor) -> tuple[TensorDict, torch.Tensor, torch.Tensor, dict]:
        """Step every world with ``actions`` ``(B * A, num_actions)``; see the module docs."""
        actions = self._check_actions(actions)
        B, A = self.num_worlds, self.num_agents
        obs, reward, terminated, truncated, info = self.batched.step(actions.reshape(B, A, self.num_actions))
        terminated = terminated.to(device=self.device, dtype=torch.bool)
        truncated = truncated.to(device=self.device, dtype=torch.bool)
        done = terminated | truncated
        if self._kind == "vsss":
            lengths = info["episode_length"].to(device=self.device).round().long()
        else:
            lengths = self._world_length + 1
        self._world_length = torch.where(done, torch.zeros_like(lengths), lengths)
        self._obs = self._observations(obs)
        extras: dict[str, Any] = {"time_outs": (truncated & ~terminated).repeat_interleave(A)}
        if bool(done.any()):
            extras["log"] = self._episode_log(done, lengths, info)
        rewards = self._fold(reward)
        dones = done.repeat_interleave(A).long()
        return self._obs, rewards, dones, extras

    # -- extras ---------------------------------------------------------------------------------
    def reset(self, seed: int | None = None) -> TensorDict:
        """Start new episodes in every world (rsl-rl never calls this; the adapter does on creation)."""
        obs, _ = self.batched.reset(seed=seed)
        self._world_length = torch.zeros(self.num_worlds, dtype=torch.long, device=self.device)
        self._obs = self._observations(obs)
        return self._obs

    def close(self) -> None:
        self.batched.close()

    # -- helpers --------------------------------------------------------------------------------
    def _check_actions(self, actions: Any) -> torch.Tensor:
        if not isinstance(actions, torch.Tensor):
            actions = torch.as_tensor(actions)
        if actions.is_complex() or actions.dtype == torch.bool:
            raise ValueError(f"actions must be real numbers, got a tensor of {actions.dtype}")
        expected = (self.num_envs, self.num_actions)
        if tuple(actions.shape) != expected:
            raise ValueError(
                f"actions have shape {tuple(actions.shape)}, expected {expected} "
                f"(num_envs = {self.num_worlds} worlds x {self.num_agents} agents, num_actions)"
            )
        actions = actions.to(device=self.device, dtype=torch.float32)
        finite = torch.isfinite(actions).all(dim=-1)
        if not bool(finite.all()):
            rows = (~finite).nonzero().flatten()[:5].tolist()
            where = [f"row {r} (world {r // self.num_agents}, {self.agents[r % self.num_agents]})" for r in rows]
            raise ValueError(f"actions contain NaN or infinite values at {', '.join(where)}")
        # Gaussian samples are unbounded; the environments take [-1, 1]
        return actions.clamp(-1.0, 1.0)

    def _fold(self, x: torch.Tensor) -> torch.Tensor:
        """``(B, A, ...)`` to a contiguous float32 copy ``(B * A, ...)`` (row ``b * A + a``)."""
        B, A = self.num_worlds, self.num_agents
        tail = tuple(x.shape[2:])
        out = torch.empty((B * A, *tail), dtype=torch.float32, device=self.device)
        out.view(B, A, *tail).copy_(x)
        return out

    def _observations(self, obs: torch.Tensor) -> TensorDict:
        policy = self._fold(obs)
        critic = policy
        if self.critic_state:
            state = self.batched.state().to(device=self.device, dtype=torch.float32)
            critic = torch.cat([policy, state.repeat_interleave(self.num_agents, dim=0)], dim=-1)
        return TensorDict({"policy": policy, "critic": critic}, batch_size=[self.num_envs], device=self.device)

    def _episode_log(self, done: torch.Tensor, lengths: torch.Tensor, info: dict) -> dict[str, torch.Tensor]:
        """Averages over the episodes that ended this step (keys for rsl-rl's logger)."""
        returns = info["episode_return"].to(device=self.device, dtype=torch.float32)[done]  # (F, A)
        log = {
            "/episode/return_mean": returns.mean(),
            "/episode/length_mean": lengths[done].float().mean(),
        }
        if self._kind == "vsss":
            goal = info["goal"].to(device=self.device, dtype=torch.float32)[done]  # +1 blue scored, -1 yellow
            signed = goal[:, None] * self._team[None, :]  # (F, A): + the agent's team scored
            log["/episode/goal_rate"] = (signed > 0).float().mean()
            log["/episode/concede_rate"] = (signed < 0).float().mean()
        else:
            final = info["final"]
            left = final["goals_left"].to(device=self.device, dtype=torch.float32)[done][:, None]
            right = final["goals_right"].to(device=self.device, dtype=torch.float32)[done][:, None]
            is_left = self._team[None, :] > 0
            goals_for = torch.where(is_left, left, right)  # (F, A)
            goals_against = torch.where(is_left, right, left)
            log["/episode/goals_for"] = goals_for.mean()
            log["/episode/goals_against"] = goals_against.mean()
            log["/episode/win_rate"] = (goals_for > goals_against).float().mean()
        return log


def _plain(config: Any) -> dict:
    """A dataclass config as a dict of plain values (strings for anything exotic)."""

    def convert(value: Any) -> Any:
        if isinstance(value, (bool, int, float, str)) or value is None:
            return value
        if isinstance(value, dict):
            return {str(k): convert(v) for k, v in value.items()}
        if isinstance(value, (list, tuple)):
            return [convert(v) for v in value]
        return repr(value)

    try:
        return convert(asdict(config))
    except Exception:  # a field that cannot be deep-copied: keep the description only
        return {"repr": repr(config)}


# -- training configuration -----------------------------------------------------------------------

# Top-level keys OnPolicyRunner 5.5.1 reads (required ones first); anything else is a typo.
TRAIN_CFG_KEYS = (
    "num_steps_per_env",
    "save_interval",
    "obs_groups",
    "algorithm",
    "actor",
    "critic",
    "check_for_nan",
    "logger",
    "run_name",
    "torch_compile_mode",
    "wandb_project",
    "neptune_project",
)


def _default_train_cfg() -> dict[str, Any]:
    # rsl-rl-lib 5.5.1's own defaults (PPO.__init__, MLPModel.__init__, GaussianDistribution.__init__),
    # written out so that a run's configuration is complete in its logs.
    return {
        "num_steps_per_env": 24,  # rollout length per env and iteration (Isaac Lab's usual value)
        "save_interval": 50,  # checkpoint model_<it>.pt every 50 iterations (and after the last one)
        "check_for_nan": True,  # the runner raises if observations, rewards or dones contain NaN
        "logger": "tensorboard",
        "obs_groups": {"actor": ["policy"], "critic": ["critic"]},
        "algorithm": {
            "class_name": "PPO",
            "num_learning_epochs": 5,
            "num_mini_batches": 4,
            "clip_param": 0.2,
            "gamma": 0.99,
            "lam": 0.95,
            "value_loss_coef": 1.0,
            "entropy_coef": 0.01,
            "learning_rate": 1.0e-3,
            "max_grad_norm": 1.0,
            "optimizer": "adam",
            "use_clipped_value_loss": True,
            "schedule": "adaptive",  # learning rate adapted to keep the KL near desired_kl
            "desired_kl": 0.01,
            "normalize_advantage_per_mini_batch": False,
            "use_mixed_precision": False,
            "rnd_cfg": None,
            "symmetry_cfg": None,
        },
        "actor": {
            "class_name": "MLPModel",
            "hidden_dims": [256, 256, 256],
            "activation": "elu",
            # off: the envs already scale every feature into [-1, 1], and many are rarely-set one-hots
            # (play modes) that an empirical normaliser would blow up when they do appear
            "obs_normalization": False,
            "distribution_cfg": {
                "class_name": "GaussianDistribution",
                "init_std": 1.0,
                "std_type": "scalar",
                "learn_std": True,
            },
        },
        "critic": {
            "class_name": "MLPModel",
            "hidden_dims": [256, 256, 256],
            "activation": "elu",
            "obs_normalization": False,
        },
    }


def make_train_cfg(**overrides: Any) -> dict[str, Any]:
    """A complete ``train_cfg`` for ``OnPolicyRunner`` (rsl-rl-lib 5.5.1) with PPO.

    Values are rsl-rl's defaults (see the source for the list) with ``num_steps_per_env`` 24,
    ``save_interval`` 50 and ``obs_groups`` ``{"actor": ["policy"], "critic": ["critic"]}``.
    ``overrides`` replace top-level keys; a dict value is merged into the default dict of
    that key (``algorithm={"learning_rate": 3e-4}``), except where it names a different
    ``class_name``, which replaces the dict (``actor={"distribution_cfg": {"class_name":
    "BetaDistribution"}}``). Keys are checked against the runner's keys and the signatures of
    the classes they configure, so a misspelt key raises ``ValueError`` here rather than
    being ignored or failing inside the runner.

    Returns a new dict every call. The runner writes into its ``train_cfg`` (``multi_gpu``,
    the resolved ``obs_groups``), so pass ``copy.deepcopy(cfg)`` where one dict is reused.
    """
    cfg = _default_train_cfg()
    unknown = [k for k in overrides if k not in TRAIN_CFG_KEYS]
    if unknown:
        raise ValueError(f"unknown train_cfg key(s) {unknown}; OnPolicyRunner reads {list(TRAIN_CFG_KEYS)}")
    cfg = _merge(cfg, copy.deepcopy(overrides))
    for key in ("algorithm", "actor", "critic"):
        _check_class_cfg(key, cfg[key], skip={"actor", "critic", "storage", "device", "multi_gpu_cfg"})
    for key in ("actor", "critic"):
        dist = cfg[key].get("distribution_cfg")
        if dist is not None:
            _check_class_cfg(f"{key}.distribution_cfg", dist, skip={"output_dim"})
    return cfg


def _merge(base: dict, new: dict) -> dict:
    """``base`` updated by ``new``: nested dicts merged unless ``new`` names another ``class_name``."""
    out = dict(base)
    for key, value in new.items():
        old = out.get(key)
        if (
            isinstance(old, dict)
            and isinstance(value, dict)
            and key != "obs_groups"
            and value.get("class_name", old.get("class_name")) == old.get("class_name")
        ):
            out[key] = _merge(old, value)
        else:
            out[key] = value
    return out


def _check_class_cfg(name: str, cfg: Any, skip: set[str]) -> None:
    """``ValueError`` for keys that the class named by ``cfg["class_name"]`` does not take."""
    from rsl_rl.utils import resolve_callable

    if not isinstance(cfg, dict) or "class_name" not in cfg:
        raise ValueError(f"train_cfg[{name!r}] must be a dict with a 'class_name' key")
    cls = resolve_callable(cfg["class_name"])
    params = inspect.signature(cls.__init__).parameters
    if any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params.values()):
        return
    # the model classes take the observations and the output size from the runner
    accepted = set(params) - {"self", "obs", "obs_groups", "obs_set"} - skip
    unknown = sorted(k for k in cfg if k != "class_name" and k not in accepted)
    if unknown:
        raise ValueError(
            f"train_cfg[{name!r}]: {cls.__name__} takes no argument(s) {unknown}; it takes {sorted(accepted)}"
        )
