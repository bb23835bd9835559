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

:func:`validate_result` checks all of it: every field's type, names over their whole length
(a method is ``[a-z0-9][a-z0-9_.+-]{0,63}``), seeds within ``0..2**63-1``, every number
finite and every integer within 64 bits, nesting and size bounded; the evaluation protocol
(a suite's run must record its suite's protocol exactly; an external submission must follow
the protocol of some suite: the same environment arguments, episodes and held-out seeds, so
that rows are comparable); consistency (``episodes`` equals the number of episode returns,
``return_mean`` their mean, wins + draws + losses the number of matches, ``score`` the
track's metric, learning-curve steps increasing and within ``env_steps``). It raises
:class:`ResultError` naming the file and the field. :func:`load_result` reads at most
``MAX_FILE_BYTES`` of a regular file and refuses NaN, infinities and numbers that overflow a
float. Files are written atomically (:func:`write_result`), so a crash leaves the old file or
the new one.

A result is *ranked* on a suite's tables only if :func:`protocol_problems` finds nothing: it
is that suite's (or an external submission) and its protocol is that suite's for the track.
"""

from __future__ import annotations

import json
import math
import os
import re
import stat
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from soccerzoo.envs.engine.atomic import atomic_write_text
from soccerzoo.envs.engine.validation import SEED_MAX, excerpt

from .suites import SUITES, Suite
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
    "read_json_file",
    "track_score",
    "protocol_differences",
    "ranking_protocols",
    "protocol_problems",
    "matching_suites",
    "split_by_protocol",
    "SEED_MAX",
    "MAX_FILE_BYTES",
    "MAX_DEPTH",
]

FORMAT = "soccerzoo-leaderboard-result"
VERSION = 1
KINDS = ("reference", "baseline", "external")
SUITE_NAMES = ("smoke", "standard", "full", "external")
METHOD_NAME = re.compile(r"[a-z0-9][a-z0-9_.+-]{0,63}")  # always fullmatch: "$" would let "abc\n" through
METRIC_NAME = re.compile(r"[a-z][a-z0-9_]{0,63}")
INT_LIMIT = 2**63  # every integer of a result fits an int64, as JSON readers elsewhere store it
MAX_FILE_BYTES = 4 * 2**20  # a standard result is tens of kilobytes
MAX_DEPTH = 32  # levels of nesting; a result has five at most
MAX_VALUES = 200_000  # values in a result, all levels together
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

    ``protocol``, when given, is the expected ``{"env", "env_args", "episodes", "eval_seed"}``.
    Without it, a suite's run must record its suite's protocol (:meth:`Suite.protocol`) and an
    external submission the protocol of some suite (:func:`ranking_protocols`); the error
    names each difference from the nearest one.
    """

    def fail(field: str, problem: str) -> ResultError:
        return ResultError(f"{source}: {field}: {problem}")

    if not isinstance(data, dict):
        raise ResultError(f"{source}: a result must be a JSON object, got {type(data).__name__}")
    _check_values(data, fail)  # first: everything below may then recurse and compare safely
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
        raise fail("format", f"must be {FORMAT!r}, got {excerpt(data['format'])}")
    if data["version"] != VERSION:
        raise fail("version", f"this SoccerZoo reads version {VERSION}, got {excerpt(data['version'])}")
    if data["track"] not in TRACKS:
        raise fail("track", f"unknown track {excerpt(data['track'])}; tracks are {sorted(TRACKS)}")
    track = TRACKS[data["track"]]
    if data["suite"] not in SUITE_NAMES:
        raise fail("suite", f"must be one of {list(SUITE_NAMES)}, got {excerpt(data['suite'])}")
    if data["kind"] not in KINDS:
        raise fail("kind", f"must be one of {list(KINDS)}, got {excerpt(data['kind'])}")
    method, kind = data["method"], data["kind"]
    if not METHOD_NAME.fullmatch(method):
        raise fail("method", f"{excerpt(method)} is not a method name (lower case letters, digits, _ . + -; up to 64)")
    if kind == "reference" and method not in ("random", "scripted"):
        raise fail("method", f"a reference is 'random' or 'scripted', got {method!r}")
    if kind == "baseline" and method not in track.algos:
        raise fail("method", f"baseline {method!r} does not run on track {track.name!r} (its baselines: "
                   f"{list(track.algos)})")  # fmt: skip
    if kind == "external" and (method in track.methods):
        raise fail("method", f"an external method may not take a built-in method's name ({method!r})")
    if (kind == "external") != (data["suite"] == "external"):
        raise fail("suite", "external submissions have suite 'external', and only they do")
    if not 0 <= data["seed"] <= SEED_MAX:
        raise fail("seed", f"must be within 0..{SEED_MAX} (2**63 - 1), got {excerpt(data['seed'])}")
    if data["env_steps"] < 0:
        raise fail("env_steps", f"must not be negative, got {data['env_steps']}")
    if not math.isfinite(data["wall_time_s"]) or data["wall_time_s"] < 0:
        raise fail("wall_time_s", f"must be a finite non-negative number, got {data['wall_time_s']}")
    if "commit" in data and data["commit"] is not None and not isinstance(data["commit"], str):
        raise fail("commit", "must be a string or null")

    _check_protocol(data, track, protocol, fail)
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


def _check_protocol(data: dict[str, Any], track: Track, expected: dict[str, Any] | None, fail) -> None:
    given = data["protocol"]
    for key, kind in (("env", str), ("env_args", dict), ("episodes", int), ("eval_seed", int)):
        if key not in given or not isinstance(given[key], kind) or isinstance(given[key], bool):
            raise fail(f"protocol.{key}", f"missing or not {kind.__name__}")
    unknown = sorted(set(given) - {"env", "env_args", "episodes", "eval_seed"})
    if unknown:
        raise fail("protocol", f"unknown field(s) {excerpt(unknown)}")
    if given["env"] != track.env:
        raise fail("protocol.env", f"track {track.name!r} is played on {track.env!r}, not {excerpt(given['env'])}")
    if given["episodes"] < 1:
        raise fail("protocol.episodes", "must be at least 1")
    if expected is not None:
        candidates = [("the expected", expected)]
    elif data["kind"] == "external":  # any suite's protocol; the board it is added to checks its own
        candidates = [(f"the {s.name} suite's", p) for s in SUITES.values()
                      for p in ranking_protocols(s, track, data["method"], "external")]  # fmt: skip
    else:  # a suite's own run records that suite's protocol, exactly
        suite = SUITES[data["suite"]]
        candidates = [(f"the {suite.name} suite's", suite.protocol(track, data["method"]))]
    name, differences = _nearest(given, candidates)
    if differences:
        raise fail("protocol", f"not {name} protocol of track {track.name!r}: " + "; ".join(differences))


def _same(a: Any, b: Any) -> bool:
    """JSON equality where a bool is not a number (``True != 1``) and ``1 == 1.0``."""
    if isinstance(a, bool) or isinstance(b, bool):
        return type(a) is type(b) and a == b
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return a == b
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    return type(a) is type(b) and a == b


def _field(path: str, key: str) -> str:
    """``path.key`` for error messages, with an odd key quoted (short) so that it cannot garble the message."""
    name = key if re.fullmatch(r"[A-Za-z0-9_]{1,64}", key) else excerpt(key)
    return f"{path}.{name}" if path else name


def protocol_differences(given: dict[str, Any], expected: dict[str, Any]) -> list[str]:
    """Each way the protocol ``given`` differs from ``expected``, one sentence each naming the field; [] if none.

    Both are ``{"env", "env_args", "episodes", "eval_seed"}``; an environment argument that
    ``expected`` does not have is a difference like any other (it would change the task).
    """
    found = []
    for key in ("env", "episodes", "eval_seed"):
        if not _same(given.get(key), expected[key]):
            found.append(f"protocol.{key} is {excerpt(given.get(key))}, the protocol's {excerpt(expected[key])}")
    args, wanted = given.get("env_args", {}), expected["env_args"]
    for key in sorted(set(args) | set(wanted)):
        field = _field("protocol.env_args", key)
        if key not in wanted:
            found.append(f"{field} = {excerpt(args[key])} is not part of the protocol")
        elif key not in args:
            found.append(f"{field} is missing (the protocol's is {excerpt(wanted[key])})")
        elif not _same(args[key], wanted[key]):
            found.append(f"{field} is {excerpt(args[key])}, the protocol's {excerpt(wanted[key])}")
    return found


def _nearest(given: dict[str, Any], candidates: list[tuple[str, dict[str, Any]]]) -> tuple[str, list[str]]:
    """The candidate protocol ``given`` is closest to (fewest differences, first on ties) and those differences."""
    scored = [(name, protocol_differences(given, p)) for name, p in candidates]
    return min(scored, key=lambda item: len(item[1]))


def ranking_protocols(suite: Suite, track: Track, method: str, kind: str) -> list[dict[str, Any]]:
    """The protocols under which ``method`` is ranked on ``track`` in ``suite``.

    A suite's own method has exactly one (:meth:`Suite.protocol`). An external method has its
    own and those of every action interface the track offers (on ``full_match/players`` the
    discrete skills as well as the continuous commands): the method picks its interface, the
    task stays the same.
    """
    own = suite.protocol(track, method)
    if kind != "external":
        return [own]
    found = [own]
    for other in track.methods:
        protocol = suite.protocol(track, other)
        if not any(_same(protocol, p) for p in found):
            found.append(protocol)
    return found


def protocol_problems(data: dict[str, Any], suite: Suite) -> list[str]:
    """Why the valid result ``data`` is not ranked on ``suite``'s tables: [] if it is.

    It is ranked only if it comes from ``suite`` (or is an external submission) and its
    protocol (environment arguments, evaluation episodes, held-out seeds) is one of
    :func:`ranking_protocols`; anything else is listed apart from the ranking.
    """
    if data["suite"] not in (suite.name, "external"):
        return [f"it comes from the {data['suite']} suite, not the {suite.name} suite"]
    track = TRACKS[data["track"]]
    candidates = [("", p) for p in ranking_protocols(suite, track, data["method"], data["kind"])]
    return _nearest(data["protocol"], candidates)[1]


def matching_suites(data: dict[str, Any]) -> list[str]:
    """The suites whose tables would rank the valid result ``data`` (:func:`protocol_problems` finds nothing)."""
    return [name for name, suite in SUITES.items() if not protocol_problems(data, suite)]


def _check_values(data: Any, fail) -> None:
    """Every value is plain JSON (string keys, finite floats, integers within 64 bits), nested at most
    ``MAX_DEPTH`` deep and at most ``MAX_VALUES`` in all. Iterative, so a deeply nested value is
    refused with a message rather than a RecursionError."""
    stack: list[tuple[Any, str, int]] = [(data, "", 1)]
    count = 0
    while stack:
        value, path, depth = stack.pop()
        if depth > MAX_DEPTH:
            raise fail(path, f"nested deeper than {MAX_DEPTH} levels")
        if isinstance(value, (dict, list, tuple)) and count + len(value) > MAX_VALUES:
            raise fail(path or "result", f"more than {MAX_VALUES} values: not a result file")
        if isinstance(value, dict):
            children = []
            for key, item in value.items():
                if not isinstance(key, str):
                    raise fail(path or "result", f"keys must be strings, got {excerpt(key)}")
                children.append((item, _field(path, key), depth + 1))
        elif isinstance(value, (list, tuple)):
            children = [(item, f"{path}[{i}]", depth + 1) for i, item in enumerate(value)]
        else:
            children = []
            _check_leaf(value, path, fail)
        count += len(children)
        stack.extend(children)


def _check_leaf(value: Any, path: str, fail) -> None:
    if value is None or isinstance(value, (str, bool)):
        return
    if isinstance(value, int):
        if not -INT_LIMIT <= value < INT_LIMIT:
            raise fail(path, f"{excerpt(value)} is outside the 64-bit integer range")
    elif isinstance(value, float):
        if not math.isfinite(value):
            raise fail(path, f"must be a finite number, got {value}")
    else:
        raise fail(path, f"a {type(value).__name__} is not a JSON value")


def _check_metrics(metrics: dict[str, Any], track: Track, returns: list[float], fail) -> None:
    for key in ("episodes", "return_mean", "return_std", "score"):
        if key not in metrics:
            raise fail(f"metrics.{key}", "missing")
    for key in metrics:
        if not METRIC_NAME.fullmatch(key):
            raise fail("metrics", f"{excerpt(key)} is not a metric name (lower case letters, digits and _; up to 64)")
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
    return validate_result(read_json_file(path, "result file"), str(path), protocol=protocol)


def read_json_file(path: str | os.PathLike[str], what: str = "file") -> Any:
    """The JSON value in the regular file ``path``, read safely; :class:`ResultError` naming the file otherwise.

    At most ``MAX_FILE_BYTES`` are read (a FIFO or a device is refused, not waited on); NaN,
    infinities and numbers that overflow a float (``1e400``) are refused, and so is nesting
    too deep to parse.
    """
    path = Path(path)
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))  # a FIFO must not block the open
    except FileNotFoundError:
        raise ResultError(f"{path}: no such {what}") from None
    except OSError as err:
        raise ResultError(f"{path}: cannot read: {err.strerror or err}") from None
    with os.fdopen(fd, "rb") as f:
        if not stat.S_ISREG(os.fstat(f.fileno()).st_mode):
            raise ResultError(f"{path}: not a regular file")
        raw = f.read(MAX_FILE_BYTES + 1)
    if len(raw) > MAX_FILE_BYTES:
        raise ResultError(f"{path}: larger than {MAX_FILE_BYTES} bytes: not a {what}")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as err:
        raise ResultError(f"{path}: not UTF-8 text: {err}") from None
    try:
        return json.loads(text, parse_constant=_no_constant, parse_float=_finite_float)
    except json.JSONDecodeError as err:
        raise ResultError(f"{path}: not valid JSON: {err}") from None
    except RecursionError:
        raise ResultError(f"{path}: nested too deeply (a result has {MAX_DEPTH} levels at most)") from None
    except ValueError as err:  # from the hooks below, or an integer of thousands of digits
        raise ResultError(f"{path}: not valid JSON: {err}") from None


def _no_constant(name: str) -> None:
    raise ValueError(f"{name} is not allowed in a result file")


def _finite_float(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(f"the number {excerpt(text)} is too large for a float (it would be stored as infinity)")
    return value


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
        home = result_path(out, data["track"], data["method"], data["seed"])
        if path != home:  # a copied or hand-made file: it would count twice, or as another run
            raise ResultError(f"{path}: holds {data['track']} / {data['method']} / seed {data['seed']}, whose file "
                              f"is {home}")  # fmt: skip
        if wanted is None or data["track"] in wanted:
            found.append(data)
    return found


def split_by_protocol(
    results: Iterable[dict[str, Any]], suite: Suite
) -> tuple[list[dict[str, Any]], list[tuple[dict[str, Any], list[str]]]]:
    """``(ranked, apart)``: the valid results ranked on ``suite``'s tables, and the others each with
    :func:`protocol_problems`' reasons, both in the order given."""
    ranked, apart = [], []
    for data in results:
        problems = protocol_problems(data, suite)
        if problems:
            apart.append((data, problems))
        else:
            ranked.append(data)
    return ranked, apart
