"""The catalogue of SoccerZoo's environments: the one list every registry, table and command reads.

Each environment is one :class:`Environment`: its short name (``soccerzoo train --env``), its
module, its PettingZoo id, its Gymnasium configurations, the pip extra it needs and the facts
the baselines go by (:class:`TrainingVariant`: which algorithms fit which ``env_args``).
PettingZoo's and Gymnasium's registrations (:mod:`soccerzoo.envs.registration`), the baselines'
environment table (:mod:`soccerzoo.baselines.common.envs`) and every ``--env`` choice derive
from :data:`ENVIRONMENTS`.

Importing this module imports only the standard library (no environment, no torch), so that
commands can list the environments at start-up.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

__all__ = ["Environment", "GymnasiumEntry", "TrainingVariant", "ENVIRONMENTS", "NAMES", "get"]

CONTINUOUS_ALGORITHMS = ("ddpg", "td3", "sac", "ppo")


def _frozen(mapping: Mapping[str, Any] | None = None) -> Mapping[str, Any]:
    """A read-only mapping (a frozen dataclass's fields must not change behind it)."""
    return MappingProxyType(dict(mapping or {}))


@dataclass(frozen=True)
class GymnasiumEntry:
    """One single-agent configuration of an environment in Gymnasium's registry."""

    id: str  # e.g. "soccerzoo/VSSSAttacker-v0"
    entry_point: str  # "module:function"
    vector_entry_point: str = ""  # "module:function" of the batched vector env ("": none)


@dataclass(frozen=True)
class TrainingVariant:
    """One way the baselines train on an environment, chosen by its ``env_args``.

    ``when`` holds the ``env_args`` values that select it (after the environment's
    :attr:`Environment.arg_defaults`); an environment's first matching variant applies.
    """

    kind: str  # what the episodes are: "attacker", "corner", "match", "setplay" (evaluation's records)
    discrete: bool  # discrete actions
    batched: bool  # trained through the batched API (the fast TorchRL path and rsl-rl)
    algorithms: tuple[str, ...]
    when: Mapping[str, Any] = field(default_factory=_frozen)
    config_stem: str = ""  # shipped config files are configs/<config_stem>_<algo>.toml ("": the env's name)
    switch: str = ""  # the --env-arg that makes the other algorithms apply, for error messages
    scripted_env_args: Mapping[str, Any] = field(default_factory=_frozen)  # what the scripted reference needs

    def matches(self, env_args: Mapping[str, Any]) -> bool:
        """Whether ``env_args`` (defaults filled in) select this variant."""
        return all(env_args.get(key) == value for key, value in self.when.items())


@dataclass(frozen=True)
class Environment:
    """One SoccerZoo environment: where it lives, how it is registered, what the baselines know of it."""

    name: str  # short name: soccerzoo train --env, config files' env key
    module: str  # providing parallel_env, env, raw_env (and batched_env where batched)
    pettingzoo_id: str
    summary: str
    variants: tuple[TrainingVariant, ...]
    gymnasium: tuple[GymnasiumEntry, ...] = ()
    extra: str | None = None  # the pip extra it needs (pip install 'soccerzoo[extra]')
    batched: bool = False  # has a batched torch API (batched_env)
    curriculum: bool = False  # has the VSSS curriculum (set_difficulty), training's curriculum table
    opponent_levels: tuple[str, ...] = ()  # values of its "opponent" argument (soccerzoo evaluate --opponent)
    arg_defaults: Mapping[str, Any] = field(default_factory=_frozen)  # the env_args the variants are chosen by
    episode_limits: Mapping[str, float] = field(default_factory=_frozen)  # longest episodes a checkpoint may ask

    def variant(self, env_args: Mapping[str, Any]) -> TrainingVariant:
        """The :class:`TrainingVariant` that ``env_args`` select."""
        given = {**self.arg_defaults, **env_args}
        return next(v for v in self.variants if v.matches(given))

    def config_stem(self, env_args: Mapping[str, Any]) -> str:
        """The stem of the shipped config files for ``env_args`` (``<stem>_<algo>.toml``)."""
        return self.variant(env_args).config_stem or self.name


ENVIRONMENTS: tuple[Environment, ...] = (
    Environment(
        name="vsss",
        module="soccerzoo.envs.vsss_v0",
        pettingzoo_id="soccerzoo/vsss-v0",
        summary="IEEE Very Small Size Soccer attacker with curriculum difficulty",
        variants=(TrainingVariant("attacker", discrete=False, batched=True, algorithms=CONTINUOUS_ALGORITHMS),),
        gymnasium=(
            GymnasiumEntry(
                "soccerzoo/VSSSAttacker-v0",
                "soccerzoo.envs.gymnasium_envs:make_vsss_attacker",
                "soccerzoo.envs.gymnasium_vector:make_vsss_attacker_vector",
            ),
        ),
        batched=True,
        curriculum=True,
        episode_limits=_frozen({"max_cycles": 100_000}),  # control steps (default 1200, 30 s of play)
    ),
    Environment(
        name="corner_kick",
        module="soccerzoo.envs.corner_kick_v0",
        pettingzoo_id="soccerzoo/corner-kick-v0",
        summary="two-agent corner kick (crosser and kicker), 3-D ball in pybullet",
        variants=(TrainingVariant("corner", discrete=False, batched=False, algorithms=("ddpg", "td3", "sac")),),
        extra="corner-kick",
        episode_limits=_frozen({"max_time": 600.0}),  # simulated s (default 20 macro, 10 continuous)
    ),
    Environment(
        name="full_match",
        module="soccerzoo.envs.full_match_v0",
        pettingzoo_id="soccerzoo/full-match-v0",
        summary="11 v 11 matches in the style of the RoboCup 3D Soccer Simulation league",
        variants=(
            TrainingVariant(
                "setplay",
                discrete=True,
                batched=False,
                algorithms=("dqn",),
                when=_frozen({"control": "setplay"}),
                config_stem="full_match_setplay",
                scripted_env_args=_frozen({"selection": "builtin"}),  # the team before learning
            ),
            TrainingVariant(
                "match",
                discrete=True,
                batched=True,
                algorithms=("dqn",),
                when=_frozen({"action_type": "discrete"}),
                switch="action_type=continuous",
            ),
            TrainingVariant(
                "match", discrete=False, batched=True, algorithms=CONTINUOUS_ALGORITHMS, switch="action_type=discrete"
            ),
        ),  # fmt: skip
        gymnasium=(
            GymnasiumEntry(
                "soccerzoo/FullMatchPlayer-v0",
                "soccerzoo.envs.gymnasium_envs:make_full_match_player",
                "soccerzoo.envs.gymnasium_vector:make_full_match_player_vector",
            ),
            GymnasiumEntry("soccerzoo/SetplaySelection-v0", "soccerzoo.envs.gymnasium_envs:make_setplay_selection"),
        ),
        batched=True,
        opponent_levels=("weak", "medium", "strong"),
        arg_defaults=_frozen({"control": "players", "action_type": "discrete"}),
        episode_limits=_frozen({"half_time_s": 3600.0}),  # s per half (the league's 300; the environment's maximum)
    ),
)

NAMES: tuple[str, ...] = tuple(e.name for e in ENVIRONMENTS)
_BY_NAME = {e.name: e for e in ENVIRONMENTS}


def get(name: str) -> Environment:
    """The environment called ``name`` (``KeyError`` naming the known ones otherwise)."""
    try:
        return _BY_NAME[name]
    except (KeyError, TypeError):
        raise KeyError(f"no SoccerZoo environment {name!r}; the environments are {list(NAMES)}") from None
