"""Run configuration: one TOML file per (environment, algorithm) pair, overridable from the command line.

A config file holds every hyperparameter of a run in five tables (``configs/vsss_sac.toml``
is an example; ``soccerzoo train --print-config`` prints the resolved one)::

    env = "vsss"                 # vsss | corner_kick | full_match
    algo = "sac"                 # dqn | ddpg | td3 | sac | ppo

    [env_args]                   # keyword arguments of the environment's constructor
    difficulty = 0.0

    [train]                      # budget, collection, evaluation and checkpoints (TrainSettings)
    steps = 1_000_000
    ...

    [sac]                        # the algorithm's hyperparameters (its Config dataclass)
    lr = 2.5e-5
    ...

    [network]                    # hidden layers and activation (NetworkSettings)
    hidden = [256, 256]
    activation = "relu"

    [multiagent]                 # independent learners or centralised critics (MultiAgentSettings)
    critic = "independent"
    share_params = true

    [curriculum]                 # the VSSS curriculum (Eq. 5 of the VSSS seed), CurriculumSettings
    enabled = false

Every table is checked against its dataclass: an unknown key or a value of the wrong type
raises :class:`ConfigError` naming the file and the key; a key or table left out takes the
dataclass's default (the shipped configs write every one out). Overrides
(``--set train.steps=5000``, ``--set sac.lr=1e-4``, ``--env-arg difficulty=0.5``) take TOML values (``1e-4``,
``true``, ``[256, 256]``, ``"text"``); a bare word is read as a string.
"""

from __future__ import annotations

import copy
import dataclasses
import json
import math
import tomllib
import types
import typing
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

from soccerzoo.envs import catalog

from ..registry import ALGORITHMS

__all__ = [
    "ConfigError",
    "TrainSettings",
    "NetworkSettings",
    "MultiAgentSettings",
    "CurriculumSettings",
    "RunConfig",
    "load_config",
    "default_config_path",
    "parse_override",
    "parse_env_args",
    "check_dataclass_values",
    "to_toml",
]

ENVS = catalog.NAMES
ALGOS = ALGORITHMS


class ConfigError(ValueError):
    """A config file or override that cannot be used; the message names the key."""


@dataclass
class TrainSettings:
    """Budget, data collection, evaluation and checkpoints of a run.

    Environment steps count one per world and step (agents are not multiplied).
    """

    steps: int = 100_000  # environment steps of the whole run
    seed: int = 0
    device: str = "cpu"
    threads: int = 1  # torch threads; 1 is fastest and steadiest for small networks on few cores
    num_envs: int = 16  # worlds of a batched environment (1 for PettingZoo-only environments)
    frames_per_batch: int = 256  # environment steps per collector batch
    init_random_frames: int = 5_000  # uniformly random actions before learning starts
    updates_per_batch: int = 32  # gradient updates after each batch (update-to-data ratio x frames)
    eval_every: int = 50_000  # environment steps between evaluations (0: only at the end)
    eval_episodes: int = 10
    eval_seed: int = 1_000_000  # evaluation episodes use seeds eval_seed, eval_seed + 1, ...: held out
    checkpoint_every: int = 50_000  # environment steps between checkpoints (0: only at the end)
    log_every: int = 1  # collector batches between log lines


@dataclass
class NetworkSettings:
    """Hidden layers of every network of a run (actor, critic, Q-network)."""

    hidden: list[int] = field(default_factory=lambda: [256, 256])
    activation: str = "relu"  # relu | tanh | elu


@dataclass
class MultiAgentSettings:
    """How several learning agents share a network.

    ``critic="independent"``: each agent's critic sees its own observation and action (IQL,
    IDDPG, ITD3, ISAC); ``"centralised"``: every agent's critic sees all agents' observations
    and actions (MADDPG, MATD3, MASAC). ``share_params``: one set of weights for all agents
    (parameter sharing) or one per agent. With one agent both choices coincide.
    """

    critic: str = "independent"
    share_params: bool = True


@dataclass
class CurriculumSettings:
    """The VSSS seed's curriculum (Eq. 5): difficulty from the best windowed mean return
    (:mod:`soccerzoo.envs.vsss.curriculum` says how lambda and the window were calibrated)."""

    enabled: bool = False  # training starts at difficulty 0.1 and rises with Eq. 5
    lam: float = 180.0  # the return counted as full performance (the curriculum's DEFAULT_LAMBDA)
    window: int = 20  # episodes in the running mean (its DEFAULT_WINDOW; the seed's is 100)
    eval_difficulty: float = 1.0  # difficulty evaluation episodes are played at (the full task)


@dataclass
class RunConfig:
    """A whole run: what to train on, with what, for how long."""

    env: str
    algo: str
    env_args: dict[str, Any]
    train: TrainSettings
    algo_config: Any  # the algorithm's own Config dataclass instance (the file's [<algo>] table)
    network: NetworkSettings
    multiagent: MultiAgentSettings
    curriculum: CurriculumSettings
    source: str = "<built>"

    def to_dict(self) -> dict[str, Any]:
        """Plain data (the ``[algo]`` table under ``algo_config``), for checkpoints and results."""
        return {
            "env": self.env,
            "algo": self.algo,
            "env_args": copy.deepcopy(self.env_args),
            "train": dataclasses.asdict(self.train),
            "algo_config": dataclasses.asdict(self.algo_config),
            "network": dataclasses.asdict(self.network),
            "multiagent": dataclasses.asdict(self.multiagent),
            "curriculum": dataclasses.asdict(self.curriculum),
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any], source: str = "<dict>") -> RunConfig:
        """The inverse of :meth:`to_dict` (what a checkpoint stores), checked like a file."""
        tables = {name: data.get(name, {}) for name in SECTIONS}
        return _build(data.get("env"), data.get("algo"), data.get("env_args", {}), tables,
                      data.get("algo_config", {}), source)  # fmt: skip


def default_config_path(env: str, algo: str, env_args: dict[str, Any] | None = None) -> Path:
    """The shipped config of ``(env, algo)``: ``soccerzoo/baselines/configs/<stem>_<algo>.toml``, the stem
    the catalogue gives the environment's variant (``full_match_setplay_dqn.toml`` for full_match with
    ``control="setplay"``)."""
    name = f"{catalog.get(env).config_stem(env_args or {})}_{algo}"
    return Path(str(resources.files("soccerzoo.baselines") / "configs" / f"{name}.toml"))


def load_config(
    path: str | Path | None = None,
    *,
    env: str | None = None,
    algo: str | None = None,
    overrides: typing.Iterable[str] = (),
    env_args: typing.Iterable[str] = (),
) -> RunConfig:
    """Read a config file (or the shipped one of ``env`` and ``algo``) and apply overrides.

    ``overrides`` are ``section.key=value`` strings (``train.steps=5000``); ``env_args`` are
    ``key=value`` strings added to ``[env_args]``. ``env``/``algo`` given with a file must
    match the file's.
    """
    if path is None:
        if env is None or algo is None:
            raise ConfigError("give a config file, or both env and algo to use the shipped config")
        _check_choice("env", env, ENVS)
        _check_choice("algo", algo, ALGOS)
        given = dict(_split(item, "--env-arg") for item in env_args)
        path = default_config_path(env, algo, {k: parse_override(v) for k, v in given.items()})
        if not path.is_file():
            raise ConfigError(f"no shipped config for algo {algo!r} on env {env!r} ({path.name})")
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ConfigError(f"config file {str(path)!r} does not exist") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as err:
        raise ConfigError(f"{path}: not a valid TOML file: {err}") from None
    for name, given in (("env", env), ("algo", algo)):
        if given is not None and data.get(name) != given:
            raise ConfigError(f"{path}: the file is for {name} {data.get(name)!r}, not {given!r}")
    if not isinstance(data.get("env_args", {}), dict):
        raise ConfigError(f"{path}: env_args must be a table ([env_args] with key = value lines)")
    env_table = dict(data.get("env_args", {}))
    for item in env_args:
        key, value = _split(item, "--env-arg")
        env_table[key] = parse_override(value)
    algo_name = data.get("algo")
    known = {"env", "algo", "env_args", *SECTIONS, *([algo_name] if isinstance(algo_name, str) else [])}
    unknown = sorted(set(data) - known)
    if unknown:
        raise ConfigError(
            f"{path}: unknown top-level key(s) {unknown}; expected env, algo and the tables env_args, "
            f"{', '.join(SECTIONS)} and [{algo_name}] (the algorithm's hyperparameters)"
        )
    tables = {name: data.get(name, {}) for name in SECTIONS}
    algo_table = data.get(algo_name, {}) if isinstance(algo_name, str) else {}
    return _build(data.get("env"), algo_name, env_table, tables, algo_table, str(path), tuple(overrides))


def parse_override(text: str) -> Any:
    """A command-line value as TOML (``1e-4``, ``true``, ``[1, 2]``, ``"s"``); a bare word is a string."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def parse_env_args(items: typing.Iterable[str], flag: str = "--env-arg") -> dict[str, Any]:
    """``KEY=VALUE`` strings (``--env-arg difficulty=0.5``) as a dict of TOML-parsed values."""
    pairs = (_split(item, flag) for item in items)
    return {key: parse_override(value) for key, value in pairs}


def _split(item: str, flag: str) -> tuple[str, str]:
    key, sep, value = item.partition("=")
    if not sep or not key.strip():
        raise ConfigError(f"{flag} takes KEY=VALUE, got {item!r}")
    return key.strip(), value.strip()


SECTIONS = {
    "train": TrainSettings,
    "network": NetworkSettings,
    "multiagent": MultiAgentSettings,
    "curriculum": CurriculumSettings,
}


def _build(
    env: Any,
    algo: Any,
    env_args: Any,
    tables: dict[str, Any],
    algo_table: Any,
    source: str,
    overrides: tuple[str, ...] = (),
) -> RunConfig:
    from ..registry import algorithm_config_class  # the algorithms know their own hyperparameters

    _check_choice("env", env, ENVS, source)
    _check_choice("algo", algo, ALGOS, source)
    if not isinstance(env_args, dict):
        raise ConfigError(f"{source}: [env_args] must be a table")
    for name, table in [*tables.items(), (algo, algo_table)]:
        if not isinstance(table, dict):
            raise ConfigError(f"{source}: [{name}] must be a table of key = value")
    tables = {name: dict(table) for name, table in tables.items()}
    tables[algo] = dict(algo_table)
    env_args = dict(env_args)
    for item in overrides:
        key, value = _split(item, "--set")
        section, dot, name = key.partition(".")
        if not dot:
            raise ConfigError(f"--set takes SECTION.KEY=VALUE (e.g. train.steps=5000), got {item!r}")
        if section == "env_args":
            env_args[name] = parse_override(value)
            continue
        if section not in tables:
            raise ConfigError(f"--set {key}: unknown section {section!r}; sections are {sorted(tables)} and env_args")
        tables[section][name] = parse_override(value)
    built = {name: _make(cls, tables[name], f"{source} [{name}]") for name, cls in SECTIONS.items()}
    algo_config = _make(algorithm_config_class(algo), tables[algo], f"{source} [{algo}]")
    _check_train(built["train"], source)
    _check_choice("multiagent.critic", built["multiagent"].critic, ("independent", "centralised"), source)
    _check_choice("network.activation", built["network"].activation, ("relu", "tanh", "elu"), source)
    if not built["network"].hidden or any(h < 1 for h in built["network"].hidden):
        raise ConfigError(f"{source}: network.hidden must be a non-empty list of positive layer sizes")
    return RunConfig(env=env, algo=algo, env_args=env_args, algo_config=algo_config, source=source, **built)


def _make(cls: type, table: dict[str, Any], where: str) -> Any:
    if not isinstance(table, dict):
        raise ConfigError(f"{where}: must be a table of key = value")
    names = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(table) - names)
    if unknown:
        raise ConfigError(f"{where}: unknown key(s) {unknown}; valid keys are {sorted(names)}")
    check_dataclass_values(cls, table, where)
    return cls(**table)


def check_dataclass_values(cls: type, table: dict[str, Any], where: str) -> None:
    """``ConfigError`` for a value whose type does not match the dataclass field's annotation."""
    hints = typing.get_type_hints(cls)
    for name, value in table.items():
        if not _fits(hints[name], value):
            raise ConfigError(f"{where}: {name} = {value!r} is not of type {_describe(hints[name])}")


def _fits(hint: Any, value: Any) -> bool:
    origin = typing.get_origin(hint)
    if origin in (typing.Union, types.UnionType):
        return any(_fits(h, value) for h in typing.get_args(hint))
    if hint is type(None):
        return value is None
    if hint is Any:
        return True
    if origin is list:
        (item,) = typing.get_args(hint)
        return isinstance(value, list) and all(_fits(item, v) for v in value)
    if origin is dict:
        return isinstance(value, dict)
    if hint is bool:
        return isinstance(value, bool)
    if hint is int:
        return isinstance(value, int) and not isinstance(value, bool)
    if hint is float:
        return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    if hint is str:
        return isinstance(value, str)
    return isinstance(value, hint)


def _describe(hint: Any) -> str:
    if typing.get_origin(hint) is None and hasattr(hint, "__name__"):
        return hint.__name__
    return str(hint).replace("typing.", "")


def _check_train(train: TrainSettings, source: str) -> None:
    positive = ("steps", "threads", "num_envs", "frames_per_batch", "eval_episodes", "log_every")
    for name in positive:
        if getattr(train, name) < 1:
            raise ConfigError(f"{source}: train.{name} must be at least 1, got {getattr(train, name)}")
    for name in ("init_random_frames", "updates_per_batch", "eval_every", "checkpoint_every", "seed", "eval_seed"):
        if getattr(train, name) < 0:
            raise ConfigError(f"{source}: train.{name} must not be negative, got {getattr(train, name)}")
    if train.frames_per_batch % train.num_envs:
        raise ConfigError(
            f"{source}: train.frames_per_batch ({train.frames_per_batch}) must be a multiple of "
            f"train.num_envs ({train.num_envs})"
        )
    if train.device not in ("cpu", "cuda") and not train.device.startswith("cuda:"):
        raise ConfigError(f"{source}: train.device must be 'cpu' or 'cuda[:N]', got {train.device!r}")


def _check_choice(name: str, value: Any, choices: tuple[str, ...], source: str = "") -> None:
    if value not in choices:
        where = f"{source}: " if source else ""
        raise ConfigError(f"{where}{name} must be one of {list(choices)}, got {value!r}")


def to_toml(config: RunConfig) -> str:
    """The resolved config as a TOML file (what ``--print-config`` shows and a run saves)."""
    data = config.to_dict()
    lines = [f"env = {_toml_value(data['env'])}", f"algo = {_toml_value(data['algo'])}", ""]
    tables = [("env_args", data["env_args"]), ("train", data["train"]), (data["algo"], data["algo_config"])]
    tables += [(name, data[name]) for name in ("network", "multiagent", "curriculum")]
    for name, table in tables:
        lines.append(f"[{name}]")
        lines += [f"{_toml_key(key)} = {_toml_value(value)}" for key, value in table.items()]
        lines.append("")
    return "\n".join(lines)


def _toml_key(key: str) -> str:
    """A bare key where TOML allows one, else a quoted one."""
    bare = key and all(c.isascii() and (c.isalnum() or c in "_-") for c in key)
    return key if bare else _toml_value(key)


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, str):
        # a JSON string is a TOML basic string (same escapes), except that TOML also forbids a raw DEL
        return json.dumps(value, ensure_ascii=False).replace("\x7f", "\\u007F")
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{ " + ", ".join(f"{_toml_key(k)} = {_toml_value(v)}" for k, v in value.items()) + " }"
    if value is None:
        raise ConfigError("TOML has no null: leave the key out instead")
    raise ConfigError(f"cannot write {type(value).__name__} to TOML")
