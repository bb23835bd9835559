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
                  "team_goal_rate": ..., "time_to_goal_mean": ..., "score": ...,  # score: the track's ranking metric
                  "wins": ..., "draws": ..., "losses": ..., "goals_for_mean": ..., "goals_against_mean": ...,
                  "goal_difference": ..., "final_difficulty": ..., "return_<agent>_mean": ...},
      "episode_returns": [...],               # one per evaluation episode
      "ball_heatmap": [[...], ...] | null,    # match tracks: share of ball samples per 2 m cell (15 x 10)
      "per_opponent": {"weak": {...}, ...},   # tracks of several opponents in turn (full_match/setplay) only
      "learning_curve": [{"step": 0, "return_mean": ..., ...}, ...],   # [] for reference policies
      "training_curve": [{"step": 256, "return_window_mean": ..., "difficulty": ..., "alpha": ...}, ...],  # optional
      "env_steps": 200000,                    # environment steps of training (0 for references)
      "wall_time_s": 512.3,
      "hardware": {"machine": "x86_64", "processor": "...", "cpus": 2, "device": "cpu", "threads": 1},
      "versions": {"soccerzoo": "0.1.0", "torch": "...", ...},
      "commit": "0194c49..." | null,
      "created": "2026-12-15T02:00:00Z"
    }

The structure is published as a JSON Schema (Draft 2020-12), ``result.schema.json`` next to
this module, so that a submitter can check a file without SoccerZoo::

    import json, jsonschema
    schema = json.load(open("result.schema.json"))
    jsonschema.Draft202012Validator(schema).validate(json.load(open("seed0.json")))

:func:`result_schema` builds it from the constants below (formats, names, kinds, suites, the
tracks, integer and seed ranges); ``python -m soccerzoo.leaderboards.results --write-schema``
rewrites the file and a test asserts the file equals it. :func:`validate_result` checks a
result against that schema (with ``jsonschema``), after the JSON-level checks a schema cannot
make on parsed values, then in code what a schema cannot say.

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

On a track that plays several opponents in turn (``Track.opponents``: ``full_match/setplay``)
the result also holds ``per_opponent``, one entry per opponent level (the seed's Tables 1 and 2
and Figure 6): ``episodes``, ``wins``, ``draws``, ``losses``, each match's ``goals_for`` and
``goals_against`` (lists, for confidence intervals over matches), ``goals_for_mean``,
``goals_against_mean``, ``goal_difference`` and ``ball_heatmap``. The validator checks that the
entries are exactly the track's opponents, that their matches add up to the protocol's and
their wins, draws and losses to the metrics', and that counts and means agree with the lists;
other tracks' results have no ``per_opponent``.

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

import jsonschema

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
    "SCHEMA_PATH",
    "result_schema",
    "schema_text",
    "write_schema",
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
OPTIONAL = {"commit": (str, type(None)), "ball_heatmap": (list, type(None)), "per_opponent": dict,
            "training_curve": list}  # fmt: skip
OPPONENT_COUNTS = ("episodes", "wins", "draws", "losses")  # a per_opponent entry's integers
OPPONENT_MEANS = ("goals_for_mean", "goals_against_mean", "goal_difference")
LEVEL_NAME = re.compile(r"[a-z][a-z0-9_]{0,63}")
PROTOCOL = {"env": str, "env_args": dict, "episodes": int, "eval_seed": int}
SCHEMA_PATH = Path(__file__).with_name("result.schema.json")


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


# -- the JSON Schema: structure -----------------------------------------------------------------------------------
_JSON_TYPE = {str: "string", int: "integer", float: "number", dict: "object", list: "array", bool: "boolean",
              type(None): "null"}  # fmt: skip


def _typed(kind: type | tuple[type, ...]) -> dict[str, Any]:
    kinds = kind if isinstance(kind, tuple) else (kind,)
    names = ["number" if k is float else _JSON_TYPE[k] for k in kinds]
    if "number" in names and "integer" in names:
        names.remove("integer")
    return {"type": names[0] if len(names) == 1 else names}


def _whole(pattern: re.Pattern[str]) -> dict[str, Any]:
    """A name matching ``pattern`` over its whole length: Python's ``$`` also matches before a final
    newline, which no name may end with (``fullmatch`` refuses it; so does the schema)."""
    return {"pattern": f"^{pattern.pattern}$", "not": {"pattern": "\n"}}


def result_schema() -> dict[str, Any]:
    """The JSON Schema of a result file (``result.schema.json``), from this module's constants."""
    integer = lambda low=-INT_LIMIT: {"type": "integer", "minimum": low, "maximum": INT_LIMIT - 1}
    number = {"type": "number"}
    value = {"type": ["number", "null"]}
    heatmap = {
        "type": ["array", "null"],
        "minItems": 1,
        "items": {"type": "array", "minItems": 1, "items": {"type": "number", "minimum": 0}},
        "description": "match tracks: share of ball samples per 2 m cell; rectangular, summing to 1",
    }
    goals = {"type": "array", "minItems": 1, "items": integer(0), "description": "one per match"}
    opponent_row = {
        "type": "object",
        "required": [*OPPONENT_COUNTS, "goals_for", "goals_against", *OPPONENT_MEANS, "ball_heatmap"],
        "additionalProperties": False,
        "properties": {
            "episodes": integer(1),
            **{name: integer(0) for name in OPPONENT_COUNTS[1:]},
            "goals_for": goals,
            "goals_against": goals,
            **{name: number for name in OPPONENT_MEANS},
            "ball_heatmap": heatmap,
        },
    }
    fields: dict[str, Any] = {name: _typed(kind) for name, kind in REQUIRED.items()}
    fields |= {name: _typed(kind) for name, kind in OPTIONAL.items()}
    fields |= {
        "format": {"const": FORMAT},
        "version": {"const": VERSION},
        "track": {"type": "string", "enum": sorted(TRACKS), "description": "soccerzoo.leaderboards.tracks.TRACKS"},
        "suite": {"type": "string", "enum": list(SUITE_NAMES)},
        "method": {
            "type": "string",
            **_whole(METHOD_NAME),
            "description": "random | scripted | a baseline | an external method's name",
        },  # fmt: skip
        "kind": {"type": "string", "enum": list(KINDS)},
        "seed": {**integer(0), "maximum": SEED_MAX, "description": "the training seed (references: 0, 1, ...)"},
        "protocol": {
            "type": "object",
            "required": list(PROTOCOL),
            "additionalProperties": False,
            "properties": {
                **{name: _typed(kind) for name, kind in PROTOCOL.items()},
                "episodes": {**integer(1), "description": "evaluation episodes"},
                "eval_seed": {**integer(), "description": "the first held-out evaluation seed"},
            },
        },
        "metrics": {
            "type": "object",
            "required": ["episodes", "return_mean", "return_std", "score"],
            "propertyNames": _whole(METRIC_NAME),
            "properties": {
                "episodes": integer(1),
                "success_rate": {**value, "minimum": 0, "maximum": 1},
                "team_goal_rate": {**value, "minimum": 0, "maximum": 1},  # VSSS: the team scored, whoever did
            },
            "additionalProperties": value,
            "description": "score is the track's ranking metric; match tracks also have " + ", ".join(MATCH_METRICS),
        },
        "episode_returns": {"type": "array", "minItems": 1, "items": number, "description": "one per episode"},
        "ball_heatmap": heatmap,
        "per_opponent": {
            "type": "object",
            "minProperties": 1,
            "propertyNames": _whole(LEVEL_NAME),
            "additionalProperties": opponent_row,
            "description": "tracks of several opponents in turn: each opponent level's matches (Tables 1-2, Fig. 6)",
        },
        "learning_curve": {
            "type": "array",
            "items": {
                "type": "object",
                "required": ["step", "return_mean"],
                "propertyNames": {"type": "string"},
                "properties": {"step": {"type": "number", "minimum": 0}, "return_mean": number},
                "additionalProperties": value,
            },
            "description": "evaluations during training, steps in order within env_steps; [] for references",
        },
        "training_curve": {
            "type": "array",
            "items": {
                "type": "object",
                "required": ["step"],
                "propertyNames": {"type": "string"},
                "properties": {"step": {"type": "number", "minimum": 0}},
                "additionalProperties": number,
            },
            "description": "training's own trajectories (the moving average of training returns, the "
            "curriculum's difficulty, SAC's temperature), steps in order within env_steps; optional",
        },
        "env_steps": {**integer(0), "description": "environment steps of training (0 for references)"},
        "wall_time_s": {"type": "number", "minimum": 0},
        "commit": {"type": ["string", "null"]},
        "created": {"type": "string", "description": "UTC, ISO 8601"},
    }
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": f"urn:soccerzoo:leaderboard-result:{VERSION}",
        "title": "SoccerZoo leaderboard result",
        "description": (
            "One (track, method, seed) result (soccerzoo.leaderboards.results). SoccerZoo also checks "
            "what a schema cannot: numbers finite and integers within 64 bits anywhere, nesting at most "
            f"{MAX_DEPTH} levels; the method allowed for the kind and track; the suite's evaluation protocol; "
            "episodes = len(episode_returns), return_mean and return_std their mean and std, wins + draws + "
            "losses = episodes, goal_difference, score = the track's metric, the learning curve in order."
        ),
        "type": "object",
        "required": list(REQUIRED),
        "additionalProperties": False,
        "properties": fields,
    }


SCHEMA: dict[str, Any] = result_schema()


def schema_text() -> str:
    """The text of ``result.schema.json``."""
    return json.dumps(SCHEMA, indent=2) + "\n"


def write_schema(path: str | os.PathLike[str] = SCHEMA_PATH) -> Path:
    """(Re)write ``result.schema.json`` from :func:`result_schema`."""
    atomic_write_text(path, schema_text())
    return Path(path)


_VALIDATOR: list[Any] = []  # built once, at the first result checked


def _schema_problem(data: Any) -> tuple[str, str] | None:
    """``(field, problem)`` of the first place ``data`` breaks the schema, or ``None``."""
    if not _VALIDATOR:
        _VALIDATOR.append(jsonschema.Draft202012Validator(SCHEMA))
    err = next(iter(_VALIDATOR[0].iter_errors(data)), None)
    if err is None:
        return None
    path = ""
    for p in err.absolute_path:
        path = f"{path}[{p}]" if isinstance(p, int) else _field(path, p)
    k, s, v = err.validator, err.schema, err.instance
    names = lambda t: " or ".join({"string": "str", "integer": "int", "number": "int or float", "object": "dict",
                                   "array": "list", "boolean": "bool", "null": "None"}[x]
                                  for x in ([t] if isinstance(t, str) else t))  # fmt: skip
    if "propertyNames" in err.absolute_schema_path:
        if path == "per_opponent":
            return path, f"{excerpt(v)} is not a level name (lower case letters, digits and _; up to 64)"
        where = "metrics" if path == "metrics" else path
        return where, f"{excerpt(v)} is not a metric name (lower case letters, digits and _; up to 64)"
    if k == "required":
        missing = next(r for r in s["required"] if r not in v)
        return _field(path, missing), "missing"
    if k == "additionalProperties":
        unknown = sorted(key for key in v if key not in s.get("properties", {}))
        return ", ".join(_field(path, key) for key in unknown), "unknown field(s)"
    if k == "type":
        shown = "bool" if isinstance(v, bool) else type(v).__name__
        return path or "result", f"must be {names(s['type'])}, got {shown}"
    if path == "method":
        return path, f"{excerpt(v)} is not a method name (lower case letters, digits, _ . + -; up to 64)"
    if k == "const" and path == "version":
        return path, f"this SoccerZoo reads version {VERSION}, got {excerpt(v)}"
    if k == "const":
        return path, f"must be {s['const']!r}, got {excerpt(v)}"
    if k == "enum" and path == "track":
        return path, f"unknown track {excerpt(v)}; tracks are {sorted(TRACKS)}"
    if k == "enum":
        return path, f"must be one of {s['enum']}, got {excerpt(v)}"
    if k in ("minimum", "maximum"):
        low, high = s.get("minimum"), s.get("maximum")
        if path == "seed":
            return path, f"must be within 0..{SEED_MAX} (2**63 - 1), got {excerpt(v)}"
        if high is None or high == INT_LIMIT - 1:
            return path, f"must be at least {low}, got {excerpt(v)}"
        return path, f"must be within [{low}, {high}], got {excerpt(v)}"
    if k == "minItems":
        return path, f"must have at least {s['minItems']} item(s), got {len(v)}"
    return path or "result", err.message[:300]  # pragma: no cover - the keywords above are those the schema uses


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
    problem = _schema_problem(data)  # the structure: result.schema.json
    if problem is not None:
        raise fail(*problem)
    for where, name in ((data, "seed"), (data, "env_steps"), (data["protocol"], "episodes"),
                        (data["protocol"], "eval_seed")):  # fmt: skip
        where[name] = int(where[name])  # JSON Schema's integers include 1.0; a file name needs seed0, not seed0.0
    # what a schema cannot say: from here on, consistency
    track = TRACKS[data["track"]]
    method, kind = data["method"], data["kind"]
    if not METHOD_NAME.fullmatch(method):  # the schema's pattern says the same; kept for file names
        raise fail("method", f"{excerpt(method)} is not a method name (lower case letters, digits, _ . + -; up to 64)")
    if kind == "reference" and method not in track.references:
        raise fail("method", f"a reference on track {track.name!r} is one of {list(track.references)}, got {method!r}")
    if kind == "baseline" and method not in track.algos:
        raise fail("method", f"baseline {method!r} does not run on track {track.name!r} (its baselines: "
                   f"{list(track.algos)})")  # fmt: skip
    if kind == "external" and (method in track.methods):
        raise fail("method", f"an external method may not take a built-in method's name ({method!r})")
    if (kind == "external") != (data["suite"] == "external"):
        raise fail("suite", "external submissions have suite 'external', and only they do")

    _check_protocol(data, track, protocol, fail)
    episodes = data["protocol"]["episodes"]
    returns = data["episode_returns"]
    if len(returns) != episodes:
        raise fail("episode_returns", f"{len(returns)} returns for {episodes} episodes of the protocol")
    _check_metrics(data["metrics"], track, returns, fail)
    _check_curve(data["learning_curve"], data["env_steps"], kind, fail)
    _check_curve(data.get("training_curve", []), data["env_steps"], kind, fail, "training_curve")
    _check_heatmap(data.get("ball_heatmap"), "ball_heatmap", fail)
    _check_per_opponent(data, track, fail)
    return data


def _check_heatmap(heat: list[list[float]] | None, where: str, fail) -> None:
    if heat is not None:
        if len({len(row) for row in heat}) != 1:  # the schema: a list of lists of non-negative numbers
            raise fail(where, "must be rectangular: every row as long as the first")
        if not _close(sum(sum(row) for row in heat), 1.0) and any(v for row in heat for v in row):
            raise fail(where, "shares must sum to 1")


def _check_per_opponent(data: dict[str, Any], track: Track, fail) -> None:
    """``per_opponent`` (its structure is the schema's): present exactly on tracks of several
    opponents, with their levels, and consistent with the protocol, the metrics and itself."""
    rows = data.get("per_opponent")
    if not track.opponents:
        if rows is not None:
            raise fail("per_opponent", f"track {track.name!r} plays one opponent: no per_opponent")
        return
    if rows is None:
        raise fail("per_opponent", f"missing (track {track.name!r} plays {list(track.opponents)} in turn)")
    if sorted(rows) != sorted(track.opponents):
        raise fail("per_opponent", f"holds {sorted(rows)}, the track's opponents are {list(track.opponents)}")
    totals = {name: sum(row[name] for row in rows.values()) for name in OPPONENT_COUNTS}
    if totals["episodes"] != data["protocol"]["episodes"]:
        episodes = data["protocol"]["episodes"]
        raise fail("per_opponent", f"{totals['episodes']} matches in all, the protocol's {episodes}")
    for name in OPPONENT_COUNTS[1:]:
        if totals[name] != data["metrics"].get(name):
            raise fail("per_opponent", f"its {name} add up to {totals[name]}, metrics.{name} is "
                       f"{excerpt(data['metrics'].get(name))}")  # fmt: skip
    for level, row in rows.items():
        where = _field("per_opponent", level)
        gf, ga = row["goals_for"], row["goals_against"]
        if not len(gf) == len(ga) == row["episodes"]:
            raise fail(where, f"{len(gf)} goals_for and {len(ga)} goals_against for {row['episodes']} episodes")
        counted = {"wins": sum(f > a for f, a in zip(gf, ga)), "draws": sum(f == a for f, a in zip(gf, ga)),
                   "losses": sum(f < a for f, a in zip(gf, ga))}  # fmt: skip
        for name, count in counted.items():
            if row[name] != count:
                raise fail(f"{where}.{name}", f"{row[name]}, but the goals give {count}")
        means = {"goals_for_mean": sum(gf) / len(gf), "goals_against_mean": sum(ga) / len(ga),
                 "goal_difference": (sum(gf) - sum(ga)) / len(gf)}  # fmt: skip
        for name, mean in means.items():
            if not _close(row[name], mean):
                raise fail(f"{where}.{name}", f"{row[name]} is not the goals' mean ({mean})")
        _check_heatmap(row["ball_heatmap"], f"{where}.ball_heatmap", fail)


def _check_protocol(data: dict[str, Any], track: Track, expected: dict[str, Any] | None, fail) -> None:
    given = data["protocol"]  # its fields and their types: the schema's
    if given["env"] != track.env:
        raise fail("protocol.env", f"track {track.name!r} is played on {track.env!r}, not {excerpt(given['env'])}")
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
    # names, types and the required metrics: the schema's; here, what they must agree with
    if metrics["episodes"] != len(returns):
        raise fail("metrics.episodes", f"{metrics['episodes']} but {len(returns)} episode returns")
    mean = sum(returns) / len(returns)
    if not _close(metrics["return_mean"], mean):
        raise fail("metrics.return_mean", f"{metrics['return_mean']} is not the mean of episode_returns ({mean})")
    std = math.sqrt(sum((r - mean) ** 2 for r in returns) / len(returns))
    if not _close(metrics["return_std"], std):
        raise fail("metrics.return_std", f"{metrics['return_std']} is not the std of episode_returns ({std})")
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


def _check_curve(curve: list[Any], env_steps: int, kind: str, fail, name: str = "learning_curve") -> None:
    last = -1
    for i, point in enumerate(curve):  # each an object with a number step: the schema's
        if point["step"] < last or point["step"] > env_steps:
            raise fail(f"{name}[{i}].step", f"{point['step']} is not in order within 0..{env_steps}")
        last = point["step"]
    if kind == "reference" and (curve or env_steps):
        raise fail(name, "a reference policy is not trained: no curve, env_steps 0")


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


if __name__ == "__main__":  # python -m soccerzoo.leaderboards.results --write-schema
    import sys

    if sys.argv[1:] != ["--write-schema"]:
        sys.exit("usage: python -m soccerzoo.leaderboards.results --write-schema")
    print(f"wrote {write_schema()}")
