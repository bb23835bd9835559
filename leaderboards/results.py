"""Result files: one JSON file per (track, method, seed), with a versioned schema and a validator.

A result file (``<out>/results/<track-slug>/<method>/seed<N>.json``) holds::

    {
      "format": "soccerzoo-leaderboard-result",
      "version": 1,
      "track": "vsss/attacker",               # a name from soccerzoo.leaderboards.tracks.TRACKS
      "suite": "smoke",                       # smoke | standard | full | external
      "method": "sac",                        # random | scripted | a baseline | an external method's name
      "kind": "reference",                    # reference | baseline | external
      "seed": 0,                              # the training seed (references: 0, 1, ...)
      "config": {...},                        # baseline: the resolved run config; reference: {"policy": ...}
      "protocol": {"env": "vsss", "env_args": {...}, "episodes": 50, "eval_seed": 1000000},
      "metrics": {"episodes": 50, "return_mean": ..., "return_std": ..., "success_rate": ...,
                  "time_to_goal_mean": ..., "score": ...,         # score: the track's ranking metric
                  "wins": ..., "draws": ..., "losses": ..., "goals_for_mean": ..., "goals_against_mean": ...,
                  "goal_difference": ..., "final_difficulty": ..., "return_<agent>_mean": ...},
      "episode_returns": [...],               # one per evaluation episode
      "ball_heatmap": [[...], ...] | null,    # match tracks: share of ball samples per 2 m cell (15 x 10)
      "learning_curve": [{"step": 0, "return_mean": ..., ...}, ...],   # [] for reference policies
      "env_steps": 200000,                    # environment steps of training (0 for references)
      "wall_time_s": 512.3,
      "hardware": {"machine": "x86_64", "processor": "...", "cpus": 2, "device": "cpu", "threads": 1},
      "versions": {"soccerzoo": "0.1.0", "torch": "...", ...},
      "commit": "0194c49..." | null,
      "created": "2026-12-15T02:00:00Z"
    }

:func:`validate_result` checks all of it: every field's type, the track and its evaluation
protocol (the environment, its arguments and the number of episodes must be the track's, so
that rows are comparable), consistency (``episodes`` equals the number of episode returns,
``return_mean`` their mean, wins + draws + losses the number of matches, ``score`` the
track's metric, learning-curve steps increasing and within ``env_steps``), and finite
numbers. It raises :class:`ResultError` naming the file and the field. Files are written
atomically (:func:`write_result`), so a crash leaves the old file or the new one.
"""

from __future__ import annotations

import json
import math
import os
import re
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from soccerzoo.envs.core.atomic import atomic_write_text

from .tracks import TRACKS, Track

__all__ = [
    "FORMAT",
    "VERSION",
    "KINDS",
    "SUITE_NAMES",
    "ResultError",
    "validate_result",
    "load_result",
    "write_result",
    "result_path",
    "load_results",
    "track_score",
]

FORMAT = "soccerzoo-leaderboard-result"
VERSION = 1
KINDS = ("reference", "baseline", "external")
SUITE_NAMES = ("smoke", "standard", "full", "external")
METHOD_NAME = re.compile(r"^[a-z0-9][a-z0-9_.+-]{0,63}$")
REQUIRED = {
    "format": str,
    "version": int,
    "track": str,
    "suite": str,
    "method": str,
    "kind": str,
    "seed": int,
    "config": dict,
    "protocol": dict,
    "metrics": dict,
    "episode_returns": list,
    "learning_curve": list,
    "env_steps": int,
    "wall_time_s": (int, float),
    "hardware": dict,
    "versions": dict,
    "created": str,
}
MATCH_METRICS = ("wins", "draws", "losses", "goals_for_mean", "goals_against_mean", "goal_difference")


class ResultError(ValueError):
    """A malformed or inconsistent result file; the message names the file and the field."""


def track_score(track: Track, metrics: dict[str, Any]) -> float:
    """The track's ranking metric from a run's metrics (``goal_difference`` is computed if missing)."""
    if track.score == "goal_difference" and "goal_difference" not in metrics:
        return float(metrics["goals_for_mean"]) - float(metrics["goals_against_mean"])
    return float(metrics[track.score])


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _close(a: float, b: float) -> bool:
    return math.isclose(a, b, rel_tol=1e-6, abs_tol=1e-6)


def validate_result(data: Any, source: str = "<result>", *, protocol: dict[str, Any] | None = None) -> dict[str, Any]:
    """Check a result (parsed JSON) against the schema; returns it, or raises :class:`ResultError`.

    ``protocol``, when given, is the expected ``{"env", "env_args", "episodes", "eval_seed"}``
    of this track and suite; without it the protocol is checked against the track only
    (environment and arguments, not the suite's episode count).
    """

    def fail(field: str, problem: str) -> ResultError:
        return ResultError(f"{source}: {field}: {problem}")

    if not isinstance(data, dict):
        raise ResultError(f"{source}: a result must be a JSON object, got {type(data).__name__}")
    for name, kind in REQUIRED.items():
        if name not in data:
            raise fail(name, "missing")
        value = data[name]
        bad_bool = isinstance(value, bool) and kind is not bool
        if not isinstance(value, kind) or bad_bool:
            expected = kind.__name__ if isinstance(kind, type) else " or ".join(k.__name__ for k in kind)
            raise fail(name, f"must be {expected}, got {type(value).__name__}")
    unknown = sorted(set(data) - set(REQUIRED) - {"commit", "ball_heatmap"})
    if unknown:
        raise fail(", ".join(unknown), "unknown field(s)")
    if data["format"] != FORMAT:
        raise fail("format", f"must be {FORMAT!r}, got {data['format']!r}")
    if data["version"] != VERSION:
        raise fail("version", f"this SoccerZoo reads version {VERSION}, got {data['version']!r}")
    if data["track"] not in TRACKS:
        raise fail("track", f"unknown track {data['track']!r}; tracks are {sorted(TRACKS)}")
    track = TRACKS[data["track"]]
    if data["suite"] not in SUITE_NAMES:
        raise fail("suite", f"must be one of {list(SUITE_NAMES)}, got {data['suite']!r}")
    if data["kind"] not in KINDS:
        raise fail("kind", f"must be one of {list(KINDS)}, got {data['kind']!r}")
    method, kind = data["method"], data["kind"]
    if not METHOD_NAME.match(method):
        raise fail("method", f"{method!r} is not a method name (lower case letters, digits, _ . + -; up to 64)")
    if kind == "reference" and method not in ("random", "scripted"):
        raise fail("method", f"a reference is 'random' or 'scripted', got {method!r}")
    if kind == "baseline" and method not in track.algos:
        raise fail("method", f"baseline {method!r} does not run on track {track.name!r} (its baselines: "
                   f"{list(track.algos)})")  # fmt: skip
    if kind == "external" and (method in track.methods):
        raise fail("method", f"an external method may not take a built-in method's name ({method!r})")
    if (kind == "external") != (data["suite"] == "external"):
        raise fail("suite", "external submissions have suite 'external', and only they do")
    if data["seed"] < 0:
        raise fail("seed", f"must not be negative, got {data['seed']}")
    if data["env_steps"] < 0:
        raise fail("env_steps", f"must not be negative, got {data['env_steps']}")
    if not math.isfinite(data["wall_time_s"]) or data["wall_time_s"] < 0:
        raise fail("wall_time_s", f"must be a finite non-negative number, got {data['wall_time_s']}")
    if "commit" in data and data["commit"] is not None and not isinstance(data["commit"], str):
        raise fail("commit", "must be a string or null")

    _check_protocol(data["protocol"], track, method, protocol, fail)
    episodes = data["protocol"]["episodes"]
    returns = data["episode_returns"]
    if len(returns) != episodes:
        raise fail("episode_returns", f"{len(returns)} returns for {episodes} episodes of the protocol")
    if not all(_is_number(r) and math.isfinite(r) for r in returns):
        raise fail("episode_returns", "must be finite numbers")
    _check_metrics(data["metrics"], track, returns, fail)
    _check_curve(data["learning_curve"], data["env_steps"], kind, fail)
    heat = data.get("ball_heatmap")
    if heat is not None:
        ok = (isinstance(heat, list) and heat and all(isinstance(row, list) and row for row in heat)
              and len({len(row) for row in heat}) == 1
              and all(_is_number(v) and math.isfinite(v) and v >= 0 for row in heat for v in row))  # fmt: skip
        if not ok:
            raise fail("ball_heatmap", "must be a rectangular list of lists of non-negative numbers, or null")
        if not _close(sum(sum(row) for row in heat), 1.0) and any(v for row in heat for v in row):
            raise fail("ball_heatmap", "shares must sum to 1")
    return data


def _check_protocol(given: dict[str, Any], track: Track, method: str, expected: dict[str, Any] | None, fail) -> None:
    for key, kind in (("env", str), ("env_args", dict), ("episodes", int), ("eval_seed", int)):
        if key not in given or not isinstance(given[key], kind) or isinstance(given[key], bool):
            raise fail(f"protocol.{key}", f"missing or not {kind.__name__}")
    if given["env"] != track.env:
        raise fail("protocol.env", f"track {track.name!r} is played on {track.env!r}, not {given['env']!r}")
    if given["episodes"] < 1:
        raise fail("protocol.episodes", "must be at least 1")
    if expected is not None:
        for key in ("env_args", "episodes", "eval_seed"):
            if given[key] != expected[key]:
                raise fail(f"protocol.{key}", f"{given[key]!r} is not this track's protocol ({expected[key]!r})")
        return
    # without a suite, the track's own arguments must hold (the suite may only add to them)
    track_args = track.env_args_for(method, evaluation=True)
    for key, value in track_args.items():
        if key in given["env_args"] and given["env_args"][key] != value:
            raise fail(f"protocol.env_args.{key}", f"{given['env_args'][key]!r} differs from the track's {value!r}")
        if key not in given["env_args"]:
            raise fail(f"protocol.env_args.{key}", f"missing (the track sets {value!r})")


def _check_metrics(metrics: dict[str, Any], track: Track, returns: list[float], fail) -> None:
    for key in ("episodes", "return_mean", "return_std", "score"):
        if key not in metrics:
            raise fail(f"metrics.{key}", "missing")
    for key, value in metrics.items():
        if value is not None and not _is_number(value):
            raise fail(f"metrics.{key}", f"must be a number or null, got {type(value).__name__}")
        if _is_number(value) and not math.isfinite(value):
            raise fail(f"metrics.{key}", "is not finite")
    if metrics["episodes"] != len(returns):
        raise fail("metrics.episodes", f"{metrics['episodes']} but {len(returns)} episode returns")
    mean = sum(returns) / len(returns)
    if not _close(metrics["return_mean"], mean):
        raise fail("metrics.return_mean", f"{metrics['return_mean']} is not the mean of episode_returns ({mean})")
    std = math.sqrt(sum((r - mean) ** 2 for r in returns) / len(returns))
    if not _close(metrics["return_std"], std):
        raise fail("metrics.return_std", f"{metrics['return_std']} is not the std of episode_returns ({std})")
    rate = metrics.get("success_rate")
    if rate is not None and not 0 <= rate <= 1:
        raise fail("metrics.success_rate", f"must be within [0, 1], got {rate}")
    if track.kind == "match":
        for key in MATCH_METRICS:
            if metrics.get(key) is None:
                raise fail(f"metrics.{key}", f"missing (track {track.name!r} is a match track)")
        if metrics["wins"] + metrics["draws"] + metrics["losses"] != metrics["episodes"]:
            raise fail("metrics.wins", "wins + draws + losses must equal the number of episodes")
        gd = metrics["goals_for_mean"] - metrics["goals_against_mean"]
        if not _close(metrics["goal_difference"], gd):
            raise fail("metrics.goal_difference", f"must be goals_for_mean - goals_against_mean ({gd})")
    if not _close(metrics["score"], track_score(track, metrics)):
        raise fail("metrics.score", f"must be the track's {track.score} ({track_score(track, metrics)})")


def _check_curve(curve: list[Any], env_steps: int, kind: str, fail) -> None:
    last = -1
    for i, point in enumerate(curve):
        if not isinstance(point, dict) or not _is_number(point.get("step")) or not _is_number(point.get("return_mean")):
            raise fail(f"learning_curve[{i}]", "must be an object with numbers step and return_mean")
        if not all(v is None or (_is_number(v) and math.isfinite(v)) for v in point.values()):
            raise fail(f"learning_curve[{i}]", "values must be finite numbers or null")
        if point["step"] < last or point["step"] > env_steps:
            raise fail(f"learning_curve[{i}].step", f"{point['step']} is not in order within 0..{env_steps}")
        last = point["step"]
    if kind == "reference" and (curve or env_steps):
        raise fail("learning_curve", "a reference policy is not trained: no curve, env_steps 0")


def result_path(out: str | os.PathLike[str], track: str, method: str, seed: int) -> Path:
    """Where the result of ``(track, method, seed)`` lives under the output folder ``out``."""
    return Path(out) / "results" / track.replace("/", "-") / method / f"seed{seed}.json"


def load_result(path: str | os.PathLike[str], *, protocol: dict[str, Any] | None = None) -> dict[str, Any]:
    """Read and validate one result file; :class:`ResultError` if it is missing, not JSON or invalid."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ResultError(f"{path}: no such result file") from None
    except (OSError, UnicodeDecodeError) as err:
        raise ResultError(f"{path}: cannot read: {err}") from None
    try:
        data = json.loads(text, parse_constant=_no_constant)
    except (json.JSONDecodeError, ValueError) as err:
        raise ResultError(f"{path}: not valid JSON: {err}") from None
    return validate_result(data, str(path), protocol=protocol)


def _no_constant(name: str) -> None:
    raise ValueError(f"{name} is not allowed in a result file")


def write_result(path: str | os.PathLike[str], data: dict[str, Any]) -> Path:
    """Validate ``data`` and write it atomically (a crash leaves the old file or the new one)."""
    path = Path(path)
    validate_result(data, str(path))
    atomic_write_text(path, json.dumps(data, indent=1, allow_nan=False) + "\n")
    return path


def load_results(out: str | os.PathLike[str], tracks: Iterable[str] | None = None) -> list[dict[str, Any]]:
    """Every valid result under ``out/results`` (of ``tracks`` if given), sorted; raises on an invalid one."""
    root = Path(out) / "results"
    wanted = set(tracks) if tracks is not None else None
    found = []
    for path in sorted(root.glob("*/*/seed*.json")):
        data = load_result(path)
        if wanted is None or data["track"] in wanted:
            found.append(data)
    return found
