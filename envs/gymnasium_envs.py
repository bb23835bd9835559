"""Single-agent configurations of SoccerZoo's environments as Gymnasium environments.

Importing :mod:`soccerzoo.envs` registers them in Gymnasium's registry, so that libraries
written for Gymnasium (Stable-Baselines3, CleanRL, ...) can train on them directly. In a
process that has not imported it (a ``SubprocVecEnv`` worker, a fresh script), give the id
with its module, ``"soccerzoo.envs:soccerzoo/VSSSAttacker-v0"``: Gymnasium imports
``soccerzoo.envs`` itself before it looks the id up (Gymnasium 1.x loads no plugins).

| Id | Wraps | Observation space | Action space |
|---|---|---|---|
| `soccerzoo/VSSSAttacker-v0` | `vsss_v0`, `controlled=("blue_0",)` | `Box(-1, 1, (21,))`[1] | `Box(-1, 1, (2,))` |
| `soccerzoo/FullMatchPlayer-v0` | `full_match_v0`, `controlled="left_9"` | `Box(-1, 1, (66,))`[2] | `Discrete(16)`[3] |
| `soccerzoo/SetplaySelection-v0` | `full_match_v0`, `control="setplay"` | `Box(-1, 1, (71,))` | `Discrete(48)`[4] |

* VSSSAttacker: the VSSS attacker (robot `blue_0`) against the built-in team, at the env's
  default `difficulty=1.0`; the action is the two wheel speeds. [1] `Box(-1.2, 1.2, (40,))`
  with `obs="rsoccer"`.
* FullMatchPlayer: the left team's centre forward (number 9, a forward, the kick-off taker)
  in an 11 v 11 match, its 21 team-mates and opponents built in. [2] 42 + 6 `k_nearest`
  floats (`k_nearest=4`). [3] `action_type="discrete"` (the skills); `Box(-1, 1, (6,))` with
  `action_type="continuous"`.
* SetplaySelection: the left team's `left_selector` picking clusters of the set-play library
  at each decision point. [4] `Discrete(C*)`, the cluster id: 48 for the shipped library.

``gymnasium.make_vec(id, num_envs=N)`` of the attacker and the player returns the batched
simulator as a Gymnasium vector env (:mod:`soccerzoo.envs.gymnasium_vector`: all ``N``
worlds in one call into the compiled kernels; ``vectorization_mode="sync"`` gives
Gymnasium's ``SyncVectorEnv`` over ``N`` single environments instead); set-play selection has
no batched simulator, so its ``make_vec`` is Gymnasium's ``SyncVectorEnv``.

Every keyword given to ``gymnasium.make`` goes to the wrapped environment (see
:mod:`soccerzoo.envs.vsss_v0` and :mod:`soccerzoo.envs.full_match_v0` for the arguments):
``difficulty``, ``obs``, ``max_cycles``, ... for the attacker; ``controlled`` (one player,
e.g. ``"right_9"``), ``action_type``, ``opponent``, ``team``, ``half_time_s``, ``shaping``, ...
for the player; ``setplays``, ``opponent``, ``half_time_s``, ``reward_dx_scale``, ... for the
selector (``self_play=True`` has two agents and is refused: use PettingZoo's
``full_match_v0.parallel_env(control="setplay", self_play=True)``).

Episodes end as the wrapped environment ends them; Gymnasium adds no ``TimeLimit``: the
attacker is *truncated* after ``max_cycles`` (1200) steps, a match *terminates* at full time
(2 x ``half_time_s``: 30,000 steps of the player, about 33 decisions of the selector, by
default). ``gymnasium.make(..., max_episode_steps=N)`` adds a limit of your own.

The selector's rewards (the seed's Equation 2, ``2^|dx|``) span many orders of magnitude;
``reward_dx_scale=0.2`` (a 30 m move gives 2^6) keeps them in a range that value networks learn.

``info`` is the agent's entry of the PettingZoo infos: numbers and fixed-shape arrays, the
same keys at ``reset`` and every step (so ``gymnasium.make_vec`` and TorchRL's ``GymEnv`` stack
them); ``env.unwrapped.details`` has the rest (outcomes by name, events, match statistics).
Where the wrapped environment gives
an ``action_mask`` (the player with discrete actions: the skills available; the selector:
the clusters with an applicable play, all zero at the end of the match), it stays in
``info["action_mask"]`` (``int8``, 1 = allowed), and :meth:`SingleAgentEnv.action_masks`
returns the latest one as booleans, the method ``sb3_contrib.MaskablePPO`` looks for.

The attacker's curriculum: ``env.unwrapped.set_difficulty(d)`` (or, through Gymnasium's
wrappers, ``env.get_wrapper_attr("set_difficulty")(d)``, in a vector env
``envs.call("set_difficulty", d)``) or ``env.reset(options={"difficulty": d})`` sets the
difficulty of the episodes that start from then on.

Usage::

    import gymnasium

    env = gymnasium.make("soccerzoo.envs:soccerzoo/VSSSAttacker-v0", difficulty=0.25)
    obs, info = env.reset(seed=0)
    for _ in range(1000):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        if terminated or truncated:
            obs, info = env.reset()
    env.close()

    # Stable-Baselines3:
    # from stable_baselines3 import SAC
    # SAC("MlpPolicy", "soccerzoo.envs:soccerzoo/VSSSAttacker-v0").learn(100_000)

Any other single-agent SoccerZoo ParallelEnv can be wrapped with :class:`SingleAgentEnv`.
"""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from . import full_match_v0, vsss_v0
from .engine.validation import check_seed
from .registration import GYMNASIUM_ENTRY_POINTS, register_gymnasium

__all__ = [
    "GYMNASIUM_IDS",
    "SingleAgentEnv",
    "make_full_match_player",
    "make_setplay_selection",
    "make_vsss_attacker",
    "register_gymnasium",
]

FULL_MATCH_PLAYER = "left_9"  # the left centre forward: number 9 (a forward), the kick-off taker


class SingleAgentEnv(gymnasium.Env):
    """A Gymnasium environment of a PettingZoo ParallelEnv with exactly one agent.

    ``observation_space`` and ``action_space`` are the agent's; ``reset`` and ``step`` return
    the agent's entries of the ParallelEnv's dicts (``info`` keeps ``action_mask`` where the
    environment gives one). ``render``, ``close`` and the ``render_mode`` are the wrapped
    environment's. :attr:`unwrapped_parallel` is the PettingZoo environment;
    ``set_difficulty`` and ``difficulty`` exist where it has them (the VSSS curriculum).

    Raises:
        TypeError: ``env`` is not a PettingZoo ParallelEnv.
        ValueError: it has no agent or more than one.
    """

    def __init__(self, env: ParallelEnv):
        if not isinstance(env, ParallelEnv):
            raise TypeError(f"SingleAgentEnv wraps a PettingZoo ParallelEnv, got {type(env).__name__}")
        agents = list(env.possible_agents)
        if len(agents) != 1:
            name = env.metadata.get("name", type(env).__name__)
            raise ValueError(
                f"SingleAgentEnv needs an environment with exactly one agent; {name} has {len(agents)}: {agents}"
            )
        self._env = env
        self.agent: str = agents[0]
        self.observation_space = env.observation_space(self.agent)
        self.action_space = env.action_space(self.agent)
        self.render_mode = env.render_mode
        self.metadata = {
            "render_modes": list(env.metadata.get("render_modes", [])),
            "render_fps": env.metadata.get("render_fps", 30),
            "name": env.metadata.get("name", type(env).__name__),
        }
        self._mask: np.ndarray | None = None

    @property
    def unwrapped_parallel(self) -> ParallelEnv:
        """The wrapped PettingZoo ParallelEnv."""
        return self._env

    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[Any, dict]:
        """The agent's ``(observation, info)``; ``seed`` is checked as every SoccerZoo seed is
        (:func:`~soccerzoo.envs.engine.validation.check_seed`: NumPy integers too) before
        Gymnasium's own seeding sees it."""
        seed = check_seed(seed)
        super().reset(seed=seed)
        observations, infos = self._env.reset(seed=seed, options=options)
        info = infos.get(self.agent, {})
        self._mask = _own_mask(info)
        return observations[self.agent], info

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict]:
        observations, rewards, terminations, truncations, infos = self._env.step({self.agent: action})
        a = self.agent
        info = infos.get(a, {})
        self._mask = _own_mask(info)
        return observations[a], float(rewards[a]), bool(terminations[a]), bool(truncations[a]), info

    @property
    def details(self) -> dict[str, Any]:
        """The agent's entry of the ParallelEnv's ``details`` after the latest ``reset`` or
        ``step``: outcomes by name, events, match statistics (``info`` keeps numbers only)."""
        return getattr(self._env, "details", {}).get(self.agent, {})

    def render(self) -> Any:
        return self._env.render()

    def close(self) -> None:
        self._env.close()
        super().close()

    def action_masks(self) -> np.ndarray:
        """The actions allowed now (bool, the latest ``info["action_mask"]``), for ``MaskablePPO``.

        All ``True`` for a discrete action space whose environment gives no mask (or before
        :meth:`reset`); a ``ValueError`` for other spaces.
        """
        if self._mask is not None:
            return self._mask.copy()
        if not isinstance(self.action_space, spaces.Discrete):
            raise ValueError(f"{self.metadata['name']} gives no action masks (action space {self.action_space})")
        return np.ones(int(self.action_space.n), dtype=bool)

    # -- the VSSS curriculum, where the wrapped environment has one ------------------------------
    @property
    def set_difficulty(self):
        """The wrapped environment's ``set_difficulty(d)`` (the difficulty of the next episodes).

        An ``AttributeError`` (``hasattr`` is ``False``) where the environment has no curriculum.
        """
        fn = getattr(self._env, "set_difficulty", None)
        if fn is None:
            raise AttributeError(f"{self.metadata['name']} has no curriculum difficulty (no set_difficulty)")
        return fn

    @property
    def difficulty(self) -> float:
        """The difficulty the next episode starts with (where the environment has a curriculum)."""
        if not hasattr(self._env, "difficulty"):
            raise AttributeError(f"{self.metadata['name']} has no curriculum difficulty")
        return self._env.difficulty


def _own_mask(info: dict) -> np.ndarray | None:
    """The info's action mask as a bool array of the wrapper's own: ``info`` goes to the user,
    who may write into it, and :meth:`SingleAgentEnv.action_masks` must still say what the
    environment allows."""
    mask = info.get("action_mask")
    return None if mask is None else np.array(mask, dtype=bool)


def _with_metadata(env_class: type):
    """Give an entry point the ``metadata`` of the environment it builds: ``gymnasium.make`` reads
    the render modes there (so that e.g. ``render_mode="rgb_array_list"`` gets Gymnasium's
    ``RenderCollection``)."""

    def decorate(fn):
        meta = env_class.metadata
        fn.metadata = {"render_modes": list(meta["render_modes"]), "render_fps": meta["render_fps"]}
        return fn

    return decorate


@_with_metadata(vsss_v0.VSSSParallelEnv)
def make_vsss_attacker(**kwargs: Any) -> SingleAgentEnv:
    """``soccerzoo/VSSSAttacker-v0``: ``vsss_v0.parallel_env(controlled=("blue_0",), **kwargs)``.

    ``controlled`` may name another single robot (e.g. ``"yellow_0"``).
    """
    kwargs.setdefault("controlled", ("blue_0",))
    return SingleAgentEnv(vsss_v0.parallel_env(**kwargs))


@_with_metadata(full_match_v0.FullMatchParallelEnv)
def make_full_match_player(**kwargs: Any) -> SingleAgentEnv:
    """``soccerzoo/FullMatchPlayer-v0``: ``full_match_v0.parallel_env(controlled=["left_9"], **kwargs)``.

    ``controlled`` may name another single player (``"left_0"`` ... ``"right_10"``).
    """
    control = kwargs.pop("control", "players")
    if control != "players":
        raise ValueError(
            f"soccerzoo/FullMatchPlayer-v0 controls a player (control='players'), got control={control!r}; "
            "set-play selection is soccerzoo/SetplaySelection-v0"
        )
    kwargs.setdefault("controlled", [FULL_MATCH_PLAYER])
    return SingleAgentEnv(full_match_v0.parallel_env(**kwargs))


@_with_metadata(full_match_v0.SetplaySelectionEnv)
def make_setplay_selection(**kwargs: Any) -> SingleAgentEnv:
    """``soccerzoo/SetplaySelection-v0``: ``full_match_v0.parallel_env(control="setplay", **kwargs)``,
    the ``left_selector`` agent (``self_play=True`` is refused: it has two agents)."""
    control = kwargs.pop("control", "setplay")
    if control != "setplay":
        raise ValueError(
            f"soccerzoo/SetplaySelection-v0 is set-play selection (control='setplay'), got control={control!r}; "
            "a player's control is soccerzoo/FullMatchPlayer-v0"
        )
    if kwargs.get("self_play", False) is not False:
        raise ValueError(
            "soccerzoo/SetplaySelection-v0 is single-agent; self_play=True has two agents (left_selector, "
            "right_selector): use PettingZoo's full_match_v0.parallel_env(control='setplay', self_play=True)"
        )
    return SingleAgentEnv(full_match_v0.parallel_env(control="setplay", **kwargs))


GYMNASIUM_IDS: tuple[str, ...] = tuple(GYMNASIUM_ENTRY_POINTS)
