"""The leaderboard's markdown tables, made from validated result files.

:func:`summarise` reduces the results to one :class:`MethodSummary` per (track, method): the
per-seed scores, their interquartile mean with a 95% stratified bootstrap interval, the
normalised scores (0 = the ``random`` reference, 1 = the ``scripted`` one), match statistics and
costs. Every statistic comes from :mod:`soccerzoo.baselines.metrics`.

:func:`write_tables` writes, under ``out_dir``:

* ``README.md``: which suite produced the tables (and on what hardware, in how long), one row
  per track with its best method, and the "Across tracks" section: each baseline's aggregate
  normalised score over its tracks and the probability of improvement between baselines.
* ``<track name>.md`` (``vsss/attacker.md`` and so on): the track's description and protocol
  and one row per method, best first, with links to the plots
  :func:`soccerzoo.leaderboards.plots.write_plots` draws for the track (:func:`planned_plots`).
* ``seeds.md`` (:func:`write_seeds_table`): the seed papers' experiments, their published
  numbers typed in here with their source, beside SoccerZoo's measurements, and a paragraph per
  experiment on where the two agree, generated from the numbers.

Numbers have 3 significant digits (integers of 1000 and more in full), missing values are
"–", and everything is sorted, so the same results always give the same bytes. Every file is
written atomically.
"""

from __future__ import annotations

import importlib.util
import json
import math
import os
import posixpath
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from soccerzoo.baselines.common.text import plural
from soccerzoo.baselines.metrics import (
    Interval,
    aggregate,
    normalise,
    probability_of_improvement,
    probability_of_improvement_ci,
)
from soccerzoo.envs.engine.atomic import atomic_write_text
from soccerzoo.envs.vsss.config import RewardWeights
from soccerzoo.envs.vsss.curriculum import DEFAULT_LAMBDA, DEFAULT_WINDOW

from .results import split_by_protocol, validate_result
from .suites import SUITES, get_suite
from .tracks import TRACKS, Track

__all__ = [
    "MethodSummary",
    "summarise",
    "rank",
    "write_tables",
    "write_seeds_table",
    "plot_path",
    "planned_plots",
    "PLOT_KINDS",
    "curve_on_grid",
    "format_number",
    "md_text",
]

MISSING = "–"
PLOT_KINDS = ("curves", "training", "wdl", "heatmap")
_AGENT_RETURN = re.compile(r"return_(.+)_mean")  # fullmatch
_MD_SPECIAL = re.compile(r"[\\`*_\[\]|<>&]")
_MD_ENTITIES = {"<": "&lt;", ">": "&gt;", "&": "&amp;"}


# --------------------------------------------------------------------------------------------------------------------
# Summaries
# --------------------------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class MethodSummary:
    """One method on one track, over its seeds.

    ``scores`` are the seeds' ``metrics["score"]`` in seed order; ``iqm`` is their interquartile
    mean with its 95% stratified bootstrap interval (the point itself with one seed);
    ``score_std`` is the population standard deviation over seeds (``ddof=0``, as ``return_std``
    over episodes). ``return_mean`` and ``return_std`` are means over seeds of each run's
    ``return_mean`` and ``return_std``. ``success_rate``, ``goals_*_mean`` and
    ``final_difficulty`` are means over the seeds that report them (``None`` if none does);
    ``matches``, ``wins``, ``draws`` and ``losses`` are sums over seeds (match tracks only).
    ``agent_returns`` maps an agent to the mean over seeds of ``metrics["return_<agent>_mean"]``.
    ``normalised_scores`` / ``normalised_iqm`` are ``None`` unless the track has both references
    and the scripted one's mean score differs from the random one's.
    """

    track: str
    method: str
    kind: str
    seeds: int
    seed_ids: tuple[int, ...]
    scores: tuple[float, ...]
    iqm: Interval
    score_mean: float
    score_std: float
    return_mean: float
    return_std: float
    success_rate: float | None
    matches: int | None
    wins: int | None
    draws: int | None
    losses: int | None
    goals_for_mean: float | None
    goals_against_mean: float | None
    final_difficulty: float | None
    env_steps: float
    wall_time_s: float
    agent_returns: Mapping[str, float]
    normalised_scores: tuple[float, ...] | None = None
    normalised_iqm: Interval | None = None
    team_goal_rate: float | None = None  # VSSS: the learner's team scored, touched or not (success needs a touch)


def _iqm_ci(scores: Sequence[float]) -> Interval:
    # aggregate()'s IQM equals stratified_bootstrap_ci(scores, iqm) with the same seed (same resamples, see
    # metrics.aggregate), but it is vectorised: one bootstrap per row instead of 2000 Python calls.
    return aggregate(np.asarray(scores, dtype=np.float64))["iqm"]


def _mean_of(values: list[Any]) -> float | None:
    present = [float(v) for v in values if v is not None]
    return float(np.mean(present)) if present else None


def _check_results(results: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    if isinstance(results, (str, bytes, Mapping)) or not isinstance(results, Sequence):
        raise ValueError(f"results must be a list of result dicts, got {type(results).__name__}")
    if not results:
        raise ValueError("no results: the tables need at least one result")
    seen: dict[tuple[str, str, int], int] = {}
    for i, data in enumerate(results):
        validate_result(data, f"results[{i}]")  # raises ResultError (a ValueError) naming the field
        key = (data["track"], data["method"], data["seed"])
        if key in seen:
            raise ValueError(f"results[{seen[key]}] and results[{i}] are both {key[0]} / {key[1]} / seed {key[2]}")
        seen[key] = i
    return sorted(results, key=lambda d: (d["track"], d["method"], d["seed"]))


def summarise(results: Sequence[dict[str, Any]]) -> dict[str, dict[str, MethodSummary]]:
    """``{track name: {method: MethodSummary}}``, tracks and methods in sorted order.

    Raises ``ValueError`` for no results, an invalid result (unknown track and so on) or two
    results of the same track, method and seed.
    """
    ordered = _check_results(results)
    grouped: dict[str, dict[str, list[dict[str, Any]]]] = {}
    for data in ordered:
        grouped.setdefault(data["track"], {}).setdefault(data["method"], []).append(data)
    summaries: dict[str, dict[str, MethodSummary]] = {}
    for track_name in sorted(grouped):
        track = TRACKS[track_name]
        methods = {m: _summarise_method(track, m, runs) for m, runs in sorted(grouped[track_name].items())}
        summaries[track_name] = _normalised(methods)
    return summaries


def _summarise_method(track: Track, method: str, runs: list[dict[str, Any]]) -> MethodSummary:
    kinds = sorted({r["kind"] for r in runs})
    if len(kinds) != 1:
        raise ValueError(f"{track.name} / {method}: results of different kinds {kinds}")
    metrics = [r["metrics"] for r in runs]
    scores = tuple(float(m["score"]) for m in metrics)
    match = track.kind == "match"
    agents = sorted({g.group(1) for m in metrics for k in m if (g := _AGENT_RETURN.fullmatch(k))})
    agent_returns = {a: v for a in agents if (v := _mean_of([m.get(f"return_{a}_mean") for m in metrics])) is not None}
    return MethodSummary(
        track=track.name,
        method=method,
        kind=kinds[0],
        seeds=len(runs),
        seed_ids=tuple(r["seed"] for r in runs),
        scores=scores,
        iqm=_iqm_ci(scores),
        score_mean=float(np.mean(scores)),
        score_std=float(np.std(scores)),
        return_mean=float(np.mean([m["return_mean"] for m in metrics])),
        return_std=float(np.mean([m["return_std"] for m in metrics])),
        success_rate=_mean_of([m.get("success_rate") for m in metrics]),
        matches=sum(int(m["episodes"]) for m in metrics) if match else None,
        wins=sum(int(m["wins"]) for m in metrics) if match else None,
        draws=sum(int(m["draws"]) for m in metrics) if match else None,
        losses=sum(int(m["losses"]) for m in metrics) if match else None,
        goals_for_mean=_mean_of([m.get("goals_for_mean") for m in metrics]) if match else None,
        goals_against_mean=_mean_of([m.get("goals_against_mean") for m in metrics]) if match else None,
        final_difficulty=_mean_of([m.get("final_difficulty") for m in metrics]),
        env_steps=float(np.mean([r["env_steps"] for r in runs])),
        wall_time_s=float(np.mean([r["wall_time_s"] for r in runs])),
        agent_returns=agent_returns,
        team_goal_rate=_mean_of([m.get("team_goal_rate") for m in metrics]),
    )


def _references(methods: Mapping[str, MethodSummary]) -> tuple[float, float] | None:
    """``(lo, hi)``: the random and the scripted reference's mean scores, if both were run."""
    if "random" not in methods or "scripted" not in methods:
        return None
    return methods["random"].score_mean, methods["scripted"].score_mean


def _normalised(methods: dict[str, MethodSummary]) -> dict[str, MethodSummary]:
    refs = _references(methods)
    if refs is None or refs[0] == refs[1]:  # hi == lo: normalise() would divide by zero
        return methods
    lo, hi = refs
    out = {}
    for name, s in methods.items():
        norm = tuple(float(v) for v in normalise(np.asarray(s.scores), lo, hi))
        out[name] = replace(s, normalised_scores=norm, normalised_iqm=_iqm_ci(norm))
    return out


def rank(methods: Mapping[str, MethodSummary]) -> list[MethodSummary]:
    """The methods best first: by IQM of the score, ties by mean score, then by name."""
    return sorted(methods.values(), key=lambda s: (-s.iqm.point, -s.score_mean, s.method))


# --------------------------------------------------------------------------------------------------------------------
# Learning curves on a common step grid (shared with plots.py and the seeds' VSSS comparison)
# --------------------------------------------------------------------------------------------------------------------


def curve_on_grid(
    runs: Sequence[dict[str, Any]], key: str = "return_mean", curve: str = "learning_curve"
) -> tuple[np.ndarray, np.ndarray] | None:
    """The runs' ``<curve>[*][key]`` (``curve``: ``learning_curve``, the evaluations, or
    ``training_curve``) interpolated on one step grid: ``(steps (G,), values (seeds, G))``.

    The grid is every step any run evaluated at, within the range all runs cover (no run is
    extrapolated). Points without a number for ``key`` are skipped, and so are runs without any;
    ``None`` if no run has a point.
    """
    curves = []
    for r in runs:
        points: dict[float, float] = {}
        for p in r.get(curve, []):
            value = p.get(key)
            if isinstance(value, (int, float)) and not isinstance(value, bool):
                points[float(p["step"])] = float(value)  # a repeated step keeps its last value
        if points:
            steps = np.array(sorted(points))
            curves.append((steps, np.array([points[s] for s in steps])))
    if not curves:
        return None
    start = max(float(s[0]) for s, _ in curves)
    end = min(float(s[-1]) for s, _ in curves)
    if start > end:  # the runs' step ranges do not overlap: compare them where each ends
        start = end
    grid = np.unique(np.concatenate([s[(s >= start) & (s <= end)] for s, _ in curves] + [np.array([start, end])]))
    return grid, np.stack([np.interp(grid, s, v) for s, v in curves])


def planned_plots(results_of_track: Sequence[dict[str, Any]]) -> tuple[str, ...]:
    """The plots :func:`soccerzoo.leaderboards.plots.write_plots` draws for one track's results, in PLOT_KINDS order.

    ``curves`` where a run has a learning curve; ``training`` where a run has a training curve
    (the moving average of training returns, the curriculum's difficulty, SAC's temperature);
    ``wdl`` on match tracks; ``heatmap`` on match
    tracks where a reference and a baseline have ball heat maps. The track pages link exactly
    these, so the links do not depend on whether the plots were written before or after the tables.
    """
    tracks = {r["track"] for r in results_of_track}
    if len(tracks) != 1:
        raise ValueError(f"expected the results of one track, got tracks {sorted(tracks)}")
    track = TRACKS[tracks.pop()]
    kinds = []
    if any(r["learning_curve"] for r in results_of_track):
        kinds.append("curves")
    if any(r.get("training_curve") for r in results_of_track):
        kinds.append("training")
    if track.kind == "match":
        kinds.append("wdl")
        heat = {r["kind"] for r in results_of_track if r.get("ball_heatmap") is not None}
        if "reference" in heat and "baseline" in heat:
            kinds.append("heatmap")
    return tuple(kinds)


def plot_path(out_dir: str | os.PathLike[str], track: Track | str, kind: str) -> Path:
    """``out_dir/plots/<track slug>-<kind>.png`` (kind: curves | training | wdl | heatmap)."""
    if kind not in PLOT_KINDS:
        raise ValueError(f"unknown plot kind {kind!r}; kinds are {list(PLOT_KINDS)}")
    track = TRACKS[track] if isinstance(track, str) else track
    return Path(out_dir) / "plots" / f"{track.slug}-{kind}.png"


# --------------------------------------------------------------------------------------------------------------------
# Formatting
# --------------------------------------------------------------------------------------------------------------------


def format_number(x: float | None, sig: int = 3) -> str:
    """``sig`` significant digits without an exponent (``0.500``, ``12.3``, ``-4.00``); whole numbers from 1000 on
    in full with thousands separators; below 0.001 in e-notation; ``None`` as "–"."""
    if x is None:
        return MISSING
    x = float(x)
    if not math.isfinite(x):
        return str(x)
    rounded = float(f"{x:.{sig}g}")
    if rounded == 0:
        return "0"
    if abs(rounded) >= 1000:
        return f"{x:,.0f}"
    if abs(rounded) < 0.001:
        return f"{x:.{sig - 1}e}"
    decimals = max(0, sig - 1 - math.floor(math.log10(abs(rounded))))
    return f"{rounded:.{decimals}f}"


_f = format_number


def _f2(x: float | None) -> str:
    """Two decimals (the seeds' tables print goals per match so)."""
    return MISSING if x is None else f"{float(x):.2f}".replace("-0.00", "0.00")


def _pair(a: float, b: float) -> tuple[str, str]:
    """``a`` and ``b`` formatted with enough digits that they read as different when they are."""
    for sig in (3, 6, 12):
        fa, fb = _f(a, sig), _f(b, sig)
        if fa != fb or math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12):
            return fa, fb
    return fa, fb


def _interval(i: Interval | None) -> str:
    return MISSING if i is None else f"{_f(i.point)} [{_f(i.low)}, {_f(i.high)}]"


def _pm(mean: float | None, std: float | None) -> str:
    return MISSING if mean is None else f"{_f(mean)} ± {_f(std)}"


def _int(x: int | None) -> str:
    return MISSING if x is None else str(int(x))


def _duration(seconds: float) -> str:
    if seconds < 60:
        return f"{_f(seconds)} s"
    if seconds < 3600:
        minutes, s = divmod(round(seconds), 60)
        return f"{minutes} min {s:02d} s"
    hours, rest = divmod(round(seconds), 3600)
    return f"{hours} h {rest // 60:02d} min"


def md_text(value: Any) -> str:
    """``value`` as markdown that shows it as it is, also inside a table cell.

    Every string that comes from a result file or the command line goes through here before it
    is written into markdown: control characters (newlines included) become visible escapes
    (``\\n``), so a row cannot be broken; ``\\ ` * _ [ ] |`` are backslash-escaped and ``< > &``
    written as entities, so no text can add markup, links, code spans or HTML.
    """
    text = "".join(c if c.isprintable() else repr(c)[1:-1] for c in str(value))
    return _MD_SPECIAL.sub(lambda m: _MD_ENTITIES.get(m.group(), "\\" + m.group()), text)


def _table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> list[str]:
    """A markdown table; its cells are markdown already (a string from a file has been through :func:`md_text`)."""
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return lines


def _seeds_text(methods: Sequence[MethodSummary]) -> str:
    counts = sorted({s.seeds for s in methods})
    return str(counts[0]) if len(counts) == 1 else f"{counts[0]}–{counts[-1]}"


def _sign(a: float, b: float) -> int:
    """+1 if a > b, -1 if a < b, 0 if they are equal (to rounding error)."""
    if math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12):
        return 0
    return 1 if a > b else -1


def _count(x: float) -> str:
    """A count or step: whole numbers in full (``40``, ``200,000``), others with 3 significant digits."""
    return f"{int(x):,}" if float(x).is_integer() else _f(x)


# --------------------------------------------------------------------------------------------------------------------
# write_tables
# --------------------------------------------------------------------------------------------------------------------


def write_tables(
    results: Sequence[dict[str, Any]],
    out_dir: str | os.PathLike[str],
    *,
    suite_name: str,
    wall_time_s: float | None = None,
    hardware: str | None = None,
) -> list[Path]:
    """Write ``README.md``, one page per track and ``seeds.md`` under ``out_dir``; returns their paths, sorted.

    ``suite_name`` is the suite that produced the (non-external) results; ``ValueError`` if a
    result says otherwise, if there are no results or one is invalid. Only the results that
    follow the suite's protocol are ranked (:func:`soccerzoo.leaderboards.results.protocol_problems`);
    the others (an external submission evaluated under another protocol) are listed apart, with
    the difference, and ``ValueError`` if none is left to rank. ``wall_time_s`` and
    ``hardware`` are printed in the README when given. The pages link the plots that
    :func:`soccerzoo.leaderboards.plots.write_plots` draws from the ranked results (before or after).
    """
    suite = get_suite(suite_name)
    if wall_time_s is not None and (not isinstance(wall_time_s, (int, float)) or not math.isfinite(wall_time_s)):
        raise ValueError(f"wall_time_s must be a finite number or None, got {wall_time_s!r}")
    _check_results(results)
    _check_suite(results, suite_name)
    ranked, apart = _ranked(results, suite)
    summaries = summarise(ranked)
    out = Path(out_dir)
    by_track: dict[str, list[dict[str, Any]]] = {}
    for data in ranked:
        by_track.setdefault(data["track"], []).append(data)
    written = []
    for name, methods in summaries.items():
        path = out / f"{name}.md"
        apart_here = [entry for entry in apart if entry[0]["track"] == name]
        atomic_write_text(path, _track_page(TRACKS[name], methods, by_track[name], suite_name, apart_here))
        written.append(path)
    readme = out / "README.md"
    completeness = _completeness(ranked, suite)
    text = _readme(summaries, suite_name, suite.description, wall_time_s, hardware, completeness, apart,
                   code=code_line(ranked))  # fmt: skip
    atomic_write_text(readme, text)
    written.append(readme)
    written.append(write_seeds_table(ranked, out / "seeds.md", suite_name=suite_name))
    return sorted(written)


def code_line(results: Sequence[dict[str, Any]]) -> str:
    """Which commit of SoccerZoo the results come from: one commit, or each commit with its count
    (a board that mixes commits says so, so that a reader does not take it for one experiment)."""
    counts: dict[str, int] = {}
    for data in results:
        key = data.get("commit") or "unknown"
        counts[key] = counts.get(key, 0) + 1
    if len(counts) == 1:
        (commit,) = counts
        return f"Code: every result comes from SoccerZoo commit `{md_text(commit)}`."
    listed = ", ".join(f"`{md_text(c)}` ({plural(n, 'result')})" for c, n in sorted(counts.items()))
    return f"Code: **the results come from {len(counts)} different commits** of SoccerZoo: {listed}."


def _ranked(
    results: Sequence[dict[str, Any]], suite: Any
) -> tuple[list[dict[str, Any]], list[tuple[dict[str, Any], list[str]]]]:
    """The results that follow ``suite``'s protocol, and the others with why, sorted; ValueError if none is ranked."""
    ranked, apart = split_by_protocol(sorted(results, key=_run_key), suite)
    if not ranked:
        first = apart[0]
        raise ValueError(
            f"no result of the {len(results)} given follows the {suite.name} suite's protocol, so there is nothing to "
            f"rank (for example {first[0]['track']} / {first[0]['method']}: {'; '.join(first[1])})"
        )
    return ranked, apart


def _run_key(data: dict[str, Any]) -> tuple[str, str, int]:
    return data["track"], data["method"], data["seed"]


def _apart_section(apart: Sequence[tuple[dict[str, Any], list[str]]]) -> list[str]:
    """The results left out of the ranking, each with the ways its protocol differs; nothing if there are none."""
    if not apart:
        return []
    rows = [[f"`{d['track']}`", md_text(d["method"]), d["kind"], str(d["seed"]), md_text("; ".join(why))]
            for d, why in apart]  # fmt: skip
    return [
        "## Not ranked",
        "",
        "Valid results that do not follow this suite's evaluation protocol (environment arguments, evaluation "
        "episodes, held-out seeds), so their scores do not compare with the ranked ones: listed here, not ranked.",
        "",
        *_table(["track", "method", "kind", "seed", "why it is not ranked"], rows),
        "",
    ]


def _check_suite(results: Sequence[dict[str, Any]], suite_name: str) -> None:
    others = sorted({d["suite"] for d in results} - {suite_name, "external"})
    if others:
        raise ValueError(f"the tables are of the {suite_name!r} suite, but some results come from {others}")


def _suite_line(suite_name: str, description: str) -> list[str]:
    lines = [f"Produced by the `{suite_name}` suite: {description}."]
    if suite_name == "smoke":
        lines.append("")
        lines.append(
            "**This is a smoke suite**: tiny budgets and shortened episodes. These numbers check the machinery "
            "and say nothing about the methods."
        )
    return lines


def _completeness(results: Sequence[dict[str, Any]], suite: Any) -> str:
    """Whether the results hold every run of the suite (references once, each baseline ``suite.seeds`` times)."""
    expected = sum(len(track.references) + len(track.algos) * suite.seeds for track in TRACKS.values())
    found = len({(r["track"], r["method"], r["seed"]) for r in results if r["kind"] != "external"})
    if found >= expected:
        return f"Complete: all {expected} runs of the suite."
    return (
        f"**Partial**: {found} of the suite's {expected} runs (references once, each baseline {suite.seeds} seeds "
        "on every track); the tables show how many seeds each method has and which tracks have no results."
    )


def _readme(
    summaries: dict[str, dict[str, MethodSummary]],
    suite_name: str,
    description: str,
    wall_time_s: float | None,
    hardware: str | None,
    completeness: str,
    apart: Sequence[tuple[dict[str, Any], list[str]]] = (),
    code: str = "",
) -> str:
    lines = ["# SoccerZoo leaderboard", "", *_suite_line(suite_name, description), "", completeness, ""]
    if code:
        lines += [code, ""]
    if hardware:
        lines.append(f"Hardware: {md_text(hardware)}.")
    if wall_time_s is not None:
        seconds = float(wall_time_s)
        exact = f" ({_f(seconds)} s)" if seconds >= 60 else ""  # a duration under a minute is already in seconds
        lines.append(f"Wall time of the suite: {_duration(seconds)}{exact}.")
    if hardware or wall_time_s is not None:
        lines.append("")
    lines += [
        "Scores are each track's ranking metric (the evaluation return, or the goal difference per match), one per "
        "seed; IQM is their interquartile mean with a 95% stratified bootstrap confidence interval (a single seed "
        "gives the point itself). Normalised scores put the `random` reference at 0 and the `scripted` one at 1.",
        "",
        "## Tracks",
        "",
    ]
    rows = []
    for name, methods in summaries.items():
        best = rank(methods)[0]
        rows.append([
            f"`{name}`",
            md_text(best.method),
            _interval(best.iqm),
            _interval(best.normalised_iqm),
            str(len(methods)),
            _seeds_text(list(methods.values())),
            f"[{name}]({name}.md)",
        ])  # fmt: skip
    lines += _table(
        ["track", "best method", "IQM score [95% CI]", "normalised IQM [95% CI]", "methods", "seeds", "page"], rows
    )
    missing = sorted(set(TRACKS) - set(summaries))
    if missing:
        lines += ["", "No results for: " + ", ".join(f"`{m}`" for m in missing) + "."]
    if apart:
        lines += ["", f"{plural(len(apart), 'result')} not ranked: see [Not ranked](#not-ranked)."]
    lines += [
        "",
        *_apart_section(apart),
        *_across_tracks(summaries),
        "",
        "The seeds' experiments beside SoccerZoo's: [seeds.md](seeds.md).",
        "",
        *VALIDATING_A_SUBMISSION,
    ]
    return "\n".join(lines)


# How an outside submitter checks a result file without SoccerZoo's code (the schema ships with
# the package, and lies in leaderboards/ of the source).
VALIDATING_A_SUBMISSION = (
    "## Validating a submission",
    "",
    "A result file's structure is published as a JSON Schema (Draft 2020-12), `leaderboards/result.schema.json` "
    "in SoccerZoo's source and in the installed package, so a submission can be checked without SoccerZoo:",
    "",
    "```python",
    "import json, jsonschema",
    'schema = json.load(open("leaderboards/result.schema.json"))',
    'jsonschema.Draft202012Validator(schema).validate(json.load(open("my-method/seed0.json")))',
    "```",
    "",
    "SoccerZoo's reader (`soccerzoo.leaderboards.results.load_result`) checks the same schema and then, in code, "
    "what a schema cannot say: means and counts that agree with the episode returns, the score, the suite's "
    "evaluation protocol.",
    "",
)


def _first_seeds(s: MethodSummary, k: int, normalised: bool) -> list[float]:
    values = s.normalised_scores if normalised else s.scores
    assert values is not None
    return list(values[:k])  # seed order


def _across_tracks(summaries: dict[str, dict[str, MethodSummary]]) -> list[str]:
    lines = ["## Across tracks", ""]
    algos = sorted({m for methods in summaries.values() for m, s in methods.items() if s.kind == "baseline"})
    if not algos:
        return [*lines, "No baseline was run, so there is nothing to aggregate."]
    # A track counts towards the normalised aggregate only where scripted scores above random: with hi < lo a
    # better method gets a lower normalised score, and the IQM and optimality gap would read backwards.
    usable, left_out = set(), []
    for name, methods in summaries.items():
        refs = _references(methods)
        if refs is None:
            left_out.append(f"`{name}` (the references were not both run)")
        elif refs[1] == refs[0]:
            left_out.append(f"`{name}` (scripted and random score the same, so normalisation is undefined)")
        elif refs[1] < refs[0]:
            left_out.append(f"`{name}` (scripted scores below random)")
        else:
            usable.add(name)
    lines += [
        "Each baseline's normalised scores over the tracks it runs on, pooled as a runs x tracks matrix (the "
        "first k seeds of each track, k the fewest any of them has): IQM, mean, median and optimality gap "
        "(the shortfall from the scripted reference's 1, lower is better) with 95% stratified bootstrap CIs.",
        "",
    ]
    rows = []
    for algo in algos:
        tracks = [t for t in summaries if t in usable and algo in summaries[t]]
        if not tracks:
            rows.append([md_text(algo), "none with both references", MISSING, MISSING, MISSING, MISSING, MISSING])
            continue
        k = min(summaries[t][algo].seeds for t in tracks)
        matrix = np.array([_first_seeds(summaries[t][algo], k, True) for t in tracks]).T  # (runs, tracks)
        agg = aggregate(matrix)
        rows.append([
            md_text(algo),
            f"{len(tracks)}: " + ", ".join(f"`{t}`" for t in tracks),
            str(k),
            _interval(agg["iqm"]),
            _interval(agg["mean"]),
            _interval(agg["median"]),
            _interval(agg["optimality_gap"]),
        ])  # fmt: skip
    lines += _table(["baseline", "tracks", "seeds", "IQM", "mean", "median", "optimality gap"], rows)
    if left_out:
        lines += ["", "Left out of the normalised aggregate: " + "; ".join(left_out) + "."]
    lines += ["", "### Probability of improvement", ""]
    pairs = []
    for i, x in enumerate(algos):
        for y in algos[i + 1 :]:
            shared = [t for t in summaries if x in summaries[t] and y in summaries[t]]
            if not shared:
                continue
            kx = min(summaries[t][x].seeds for t in shared)
            ky = min(summaries[t][y].seeds for t in shared)
            if kx < 2 or ky < 2:
                continue
            xs = np.array([_first_seeds(summaries[t][x], kx, False) for t in shared]).T
            ys = np.array([_first_seeds(summaries[t][y], ky, False) for t in shared]).T
            p = probability_of_improvement(xs, ys)
            ci = probability_of_improvement_ci(xs, ys)
            pairs.append([md_text(x), md_text(y), f"{len(shared)}: " + ", ".join(f"`{t}`" for t in shared),
                          f"{kx} / {ky}", f"{_f(p)} [{_f(ci.low)}, {_f(ci.high)}]"])  # fmt: skip
    if len(algos) < 2:
        lines.append(f"Only one baseline ({md_text(algos[0])}) was run, so there is no pair to compare.")
        return lines
    if not pairs:
        lines.append(
            "Too few seeds for the probability of improvement: it needs at least 2 seeds of both baselines on the "
            "tracks they share, and no pair of baselines has them."
        )
        return lines
    lines += [
        "P(X > Y): the chance that a run of X scores above a run of Y on a track they share, averaged over those "
        "tracks (Mann-Whitney, ties count 1/2; from the raw scores, as it depends only on their order within a "
        "track), with its 95% bootstrap CI. P(Y > X) is 1 - P(X > Y). Pairs with fewer than 2 seeds of either are "
        "left out.",
        "",
        *_table(["X", "Y", "shared tracks", "seeds (X / Y)", "P(X > Y) [95% CI]"], pairs),
    ]
    return lines


def _protocol_lines(runs: Sequence[dict[str, Any]]) -> list[str]:
    groups: dict[tuple[str, str, int, int], list[str]] = {}
    for r in runs:
        p = r["protocol"]
        key = (p["env"], json.dumps(p["env_args"], sort_keys=True), p["episodes"], p["eval_seed"])
        methods = groups.setdefault(key, [])
        if r["method"] not in methods:
            methods.append(r["method"])
    lines = []
    for (env, args, episodes, seed), methods in sorted(groups.items()):
        text = (f"environment `{env}` with arguments `{args}`; {plural(episodes, 'evaluation episode')} per run on "
                f"the held-out seeds {seed} to {seed + episodes - 1}")  # fmt: skip
        if len(groups) > 1:
            text = f"{', '.join(sorted(methods))}: {text}"
        lines.append(f"- {text}")
    return lines


def _opponent_section(track: Track, methods: dict[str, MethodSummary], runs: Sequence[dict[str, Any]]) -> list[str]:
    """A track of several opponents in turn: each method's matches against each, as the set-play seed's Tables 1-2."""
    by_method = _by_track_method(runs).get(track.name, {})
    rows = []
    for s in rank(methods):
        for level in track.opponents:
            m = opponent_matches(by_method.get(s.method, []), level)
            if m is None:
                continue
            wdl = f"{m.count('wins')} / {m.count('draws')} / {m.count('losses')}"
            rows.append([md_text(s.method), level, str(m.matches), wdl, *m.cells()])
    header = ["method", "opponent", "matches", "W / D / L", "goals for [95% CI]", "goals against [95% CI]",
              "goal difference [95% CI]"]  # fmt: skip
    about = ("Each method's matches against each opponent of the rotation, summed over seeds; goals per match with a "
             "95% interval over matches (mean ± 1.96 SE, seeds pooled; goals clipped at 0).")  # fmt: skip
    return ["", "## Per opponent", "", about, "", *_table(header, rows)]


def _track_page(
    track: Track,
    methods: dict[str, MethodSummary],
    runs: Sequence[dict[str, Any]],
    suite_name: str,
    apart: Sequence[tuple[dict[str, Any], list[str]]] = (),
) -> str:
    suite = SUITES[suite_name]
    score = "the mean evaluation return" if track.score == "return_mean" else "the goal difference per match"
    lines = [f"# `{track.name}`", "", track.description + ".", "", *_suite_line(suite_name, suite.description), ""]
    lines += ["## Protocol", "", *_protocol_lines(runs), f"- score: {score} (`{track.score}`), one per seed", ""]
    refs = _references(methods)
    if refs is None:
        lines += ["Normalised scores need both references (`random`, `scripted`); they were not both run.", ""]
    elif refs[0] == refs[1]:
        lines += ["The references score the same, so the scores cannot be normalised.", ""]
    elif refs[1] < refs[0]:
        lines += ["Scripted scores below random here, so a better method gets a *lower* normalised score.", ""]
    match, vsss = track.kind == "match", track.env == "vsss"
    header = ["method", "kind", "seeds", "IQM score [95% CI]", "normalised IQM [95% CI]", "score mean ± std",
              "return mean ± episode std", "success rate"]  # fmt: skip
    if match:
        header += ["W / D / L", "goals for", "goals against"]
    if vsss:
        header += ["final difficulty"]
    header += ["env steps", "wall time per run (s)"]
    rows = []
    for s in rank(methods):
        row = [md_text(s.method), s.kind, str(s.seeds), _interval(s.iqm), _interval(s.normalised_iqm),
               _pm(s.score_mean, s.score_std), _pm(s.return_mean, s.return_std), _f(s.success_rate)]  # fmt: skip
        if match:
            row += [f"{_int(s.wins)} / {_int(s.draws)} / {_int(s.losses)}", _f(s.goals_for_mean),
                    _f(s.goals_against_mean)]  # fmt: skip
        if vsss:
            row += [_f(s.final_difficulty)]
        row += [_count(s.env_steps), _f(s.wall_time_s)]
        rows.append(row)
    lines += ["## Methods", "", "Best first (by IQM of the score, ties by mean). The std of the score is over seeds "
              "(population); the return's is the mean over seeds of each run's std over episodes. W / D / L are "
              "summed over seeds.", "", *_table(header, rows)]  # fmt: skip
    if track.opponents:
        lines += _opponent_section(track, methods, runs)
    not_run = [m for m in track.methods if m not in methods]
    if not_run:
        lines += ["", "Not run: " + ", ".join(not_run) + "."]
    if apart:
        lines += ["", *_apart_section(apart)[:-1]]
    plots = []
    titles = {"curves": "Learning curves", "training": "Training: returns, difficulty, temperature",
              "wdl": "Wins, draws and losses", "heatmap": "Ball position heat maps"}  # fmt: skip
    # without matplotlib write_plots cannot draw anything, so link nothing rather than missing files
    drawable = importlib.util.find_spec("matplotlib") is not None
    for kind in planned_plots(runs) if drawable else ():
        link = posixpath.relpath(f"plots/{track.slug}-{kind}.png", posixpath.dirname(track.name))
        plots += [f"### {titles[kind]}", "", f"![{track.name}: {titles[kind].lower()}]({link})", ""]
    if plots:
        lines += ["", "## Plots", "", *plots[:-1]]
    lines.append("")
    return "\n".join(lines)


# --------------------------------------------------------------------------------------------------------------------
# seeds.md: the seeds' experiments beside SoccerZoo's
# --------------------------------------------------------------------------------------------------------------------

SETPLAY_SOURCE = "seed 000_d18919ae769b2d43.txt (Simões and Nogueira), section 4.2, Tables 1 and 2"
# level -> (the seed's opponent, Table 1 before learning, Table 2 after): wins, draws, losses, avg goals scored,
# avg goals conceded, over 100 matches each. The seed picked opponents better (magmaOffenburg), similar
# (ITAndroids) and worse (WITS-FC) than BahiaRT; SoccerZoo's strong, medium and weak teams stand in for them.
SETPLAY_SEED: dict[str, tuple[str, tuple[int, int, int, float, float], tuple[int, int, int, float, float]]] = {
    "weak": ("WITS-FC", (59, 41, 0, 0.87, 0.0), (67, 33, 0, 1.03, 0.0)),
    "medium": ("ITAndroids", (16, 58, 26, 0.31, 0.41), (26, 53, 21, 0.45, 0.28)),
    "strong": ("magmaOffenburg", (0, 0, 100, 0.01, 5.64), (0, 0, 100, 0.01, 5.14)),
}
SETPLAY_SEED_MATCHES = 100

CORNER_SOURCE = "seed 001_057721502ba603a0.txt (Pereira, MSc thesis FEUP 2020), sections 3.1.5.1 and 3.1.5.2"
# The trained models' rewards, as the thesis reports them (with TD3 and SAC; it does not say which gave each).
CORNER_KICKER_KICK = 1.42  # 3.1.5.1: "the average reward value was 1,42" (the kicker finishing with a kick)
CORNER_KICKER_TAP = 1.16  # 3.1.5.1: "the maximum reward as 1,16" (the walking / tap-in variation)
CORNER_CROSSER = -3.3  # 3.1.5.2: "the average reward ... having an average of -3.3" (reward: -distance to the kicker)

VSSS_SOURCE = "seed 003_54e0f95a499ec3e4.txt (SAC vs DDPG in a VSSS environment), section IV and the conclusion"
VSSS_CLAIMS = (
    ("SAC surpassed DDPG in rewards and in carrying out the task", "section IV; Figures 5 and 6"),
    (
        "DDPG's performance decreases as the curriculum's complexity increases (progressive improvement, then a "
        "decline)",
        "section IV on Figure 6; conclusion",
    ),  # fmt: skip
    ("SAC's performance stabilises as the difficulty D_a rises", "section IV on Figure 5"),
    ("neither algorithm achieved absolute success (scoring in every episode)", "conclusion"),
)


def _weights_text(w: RewardWeights) -> str:
    return f"goal {w.goal:g}, ball gradient {w.ball_potential:g}, energy {w.energy:g}, move {w.move:g}"


# Where SoccerZoo's experiments choose what the seeds do not say, or differ from what they say:
# (what, the seed, SoccerZoo, where it is documented)
SOCCERZOO_CHOICES = (
    (
        "set plays",
        "382 human demonstrations collected with RoboViz and SPlanner over four months (seed 000, 3.1)",
        "a synthetic library from a generator (situations, roles and steps drawn from rules), organised by the "
        "seed's two-level fuzzy clustering",
        "`soccerzoo.envs.full_match.setplays`",
    ),
    (
        "DQN for set-play selection",
        "no hyperparameters given (seed 000)",
        "learning rate 1e-3, batch 64, replay 10,000, discount 0 (one set play per episode), double DQN, "
        "128-128 network; Eq. 2's dx scaled by 0.2",
        "`configs/full_match_setplay_dqn.toml`",
    ),
    (
        "the opponents",
        "WITS-FC, ITAndroids and magmaOffenburg in the RoboCup 3D simulator",
        "SoccerZoo's weak, medium and strong built-in teams, calibrated to the seed's Table 1",
        "`benchmark/results/full_match_levels.json`",
    ),
    (
        "corner-kick posts bonus K",
        "a K, positive for a goal and negative otherwise, value not given (seed 001, 3.1.5.1)",
        "K = 0.5",
        "`soccerzoo.envs.corner_kick` (`post_reward`)",
    ),
    (
        "VSSS reward weights",
        "raised over rSoccer's for the goal, the ball gradient and the energy; values lost "
        "(seed 003, Table III is missing)",
        f"{_weights_text(RewardWeights())} (rSoccer {_weights_text(RewardWeights.rsoccer())})",
        "`soccerzoo.envs.vsss.config.RewardWeights`",
    ),
    (
        "VSSS curriculum constants",
        "lambda 450 (its reward's maximum), a 100-episode window (seed 003, Eq. 5)",
        f"lambda {DEFAULT_LAMBDA:g} (the scripted attacker's mean return at the first level), a "
        f"{DEFAULT_WINDOW}-episode window",
        "`soccerzoo.envs.vsss.curriculum`, `benchmark/results/vsss_curriculum.json`",
    ),
    (
        "SAC's temperature",
        "not given (seed 003, Table II gives one learning rate)",
        "alpha_init 1, alpha_lr 3e-4, target entropy minus the action size (SAC's standard values)",
        "`soccerzoo.baselines.sac`",
    ),
    (
        "VSSS learners' rates in the standard suite",
        "Table II: learning rate 2.5e-5, soft update 0.999 (seed 003); no network given",
        "learning rates 1e-3, soft update 0.995, 64-64 networks for SAC, DDPG and TD3 (the full suite keeps "
        "Table II): with Table II's, neither SAC nor DDPG climbs the curriculum within the budget",
        "`soccerzoo.leaderboards.suites`",
    ),
    (
        "training budgets",
        "not given (seed 003 plots its curves against training steps and prints no budget)",
        "the suite's budgets (`soccerzoo.leaderboards.suites`)",
        "`leaderboards/README.md`",
    ),
)


def _choices_section() -> list[str]:
    rows = [[what, seed, ours, where] for what, seed, ours, where in SOCCERZOO_CHOICES]
    return [
        "## SoccerZoo's choices where the seeds are silent or differ",
        "",
        *_table(["what", "the seed", "SoccerZoo", "where"], rows),
        "",
    ]


def _by_track_method(results: Sequence[dict[str, Any]]) -> dict[str, dict[str, list[dict[str, Any]]]]:
    grouped: dict[str, dict[str, list[dict[str, Any]]]] = {}
    for data in sorted(results, key=lambda d: (d["track"], d["method"], d["seed"])):
        grouped.setdefault(data["track"], {}).setdefault(data["method"], []).append(data)
    return grouped


def write_seeds_table(
    results: Sequence[dict[str, Any]], path: str | os.PathLike[str], *, suite_name: str | None = None
) -> Path:
    """Write ``seeds.md``: the seeds' set-play selection, corner-kick and VSSS experiments beside SoccerZoo's.

    ``suite_name`` defaults to the suite of the (non-external) results; ``ValueError`` if they
    come from several suites, or for no results or an invalid one. Under a suite, only the
    results that follow its protocol are shown (see :func:`write_tables`).
    """
    _check_results(results)
    if suite_name is None:
        suites = sorted({d["suite"] for d in results} - {"external"})
        if len(suites) > 1:
            raise ValueError(f"results of several suites {suites}: name the suite (suite_name)")
        suite_name = suites[0] if suites else "external"
    else:
        if suite_name != "external":
            get_suite(suite_name)
        _check_suite(results, suite_name)
    if suite_name != "external":
        results = _ranked(results, get_suite(suite_name))[0]
    summaries = summarise(results)
    runs = _by_track_method(results)
    smoke = suite_name == "smoke"
    lines = [
        "# The seeds' experiments beside SoccerZoo's",
        "",
        "Each section types in a seed paper's reported numbers (with their source) and sets SoccerZoo's "
        f"measurements from the `{suite_name}` suite beside them. SoccerZoo's environments model the seeds' "
        "settings rather than reproduce them (its own simulator, teams and budgets), so agreement means the same "
        "direction, not the same values.",
        "",
    ]
    if smoke:
        lines += [
            "**Smoke suite**: its budgets (a few hundred training steps, shortened episodes, "
            f"{plural(SUITES['smoke'].seeds, 'seed')}) cannot test the seeds' claims. The rows below show that "
            "the experiments run end to end, not what they find.",
            "",
        ]
    lines += _setplay_section(summaries, runs, smoke)
    lines += _corner_section(summaries, runs, smoke)
    lines += _vsss_section(summaries, runs, smoke)
    lines += _choices_section()
    path = Path(path)
    atomic_write_text(path, "\n".join(lines).rstrip("\n") + "\n")
    return path


def _agreement_header(smoke: bool) -> list[str]:
    lines = ["### Where SoccerZoo agrees and where it does not", ""]
    if smoke:
        lines += ["Smoke budgets cannot test the seed's claims; for the record, the numbers above show:", ""]
    return lines


def _poi_note(x: MethodSummary, y: MethodSummary, xname: str, yname: str) -> str:
    if x.seeds < 2 or y.seeds < 2:
        return ""
    p = probability_of_improvement(np.asarray(x.scores), np.asarray(y.scores))
    return f" Over seeds, P({xname} > {yname}) = {_f(p)}."


SETPLAY_TRACK = "full_match/setplay"


@dataclass(frozen=True)
class OpponentMatches:
    """One method's matches against one opponent of a rotation track, all seeds pooled: W/D/L
    summed, each match's goals (``per_opponent`` of the result files)."""

    seeds: int
    goals_for: tuple[int, ...]
    goals_against: tuple[int, ...]

    @property
    def matches(self) -> int:
        return len(self.goals_for)

    def count(self, outcome: str) -> int:
        sign = {"wins": 1, "draws": 0, "losses": -1}[outcome]
        return sum(_sign(f, a) == sign for f, a in zip(self.goals_for, self.goals_against))

    def goals_ci(self, goals: Sequence[int]) -> Interval:
        """Goals per match: the mean over matches with a 95% normal interval (mean ± 1.96 SE, clipped at 0:
        goals are not negative); the point alone for one match."""
        i = _mean_interval(np.asarray(goals, dtype=np.float64))
        return Interval(i.point, max(i.low, 0.0), i.high)

    def cells(self) -> list[str]:
        """Goals for, goals against and the goal difference per match, each with its 95% interval."""
        shown = (self.goals_ci(self.goals_for), self.goals_ci(self.goals_against), _mean_interval(self.goal_difference))
        return [_ci2(i, self.matches) for i in shown]

    @property
    def goal_difference(self) -> np.ndarray:
        return np.asarray(self.goals_for, dtype=np.float64) - np.asarray(self.goals_against, dtype=np.float64)


def _mean_interval(x: np.ndarray) -> Interval:
    mean = float(x.mean())
    if x.size < 2:
        return Interval(mean, mean, mean)
    half = 1.96 * float(x.std(ddof=1)) / math.sqrt(x.size)
    return Interval(mean, mean - half, mean + half)


def opponent_matches(runs: Sequence[dict[str, Any]], level: str) -> OpponentMatches | None:
    """A method's matches against ``level``, its seeds' ``per_opponent[level]`` pooled; None if it has none."""
    rows = [r["per_opponent"][level] for r in runs if level in (r.get("per_opponent") or {})]
    if not rows:
        return None
    return OpponentMatches(len(rows), tuple(g for row in rows for g in row["goals_for"]),
                           tuple(g for row in rows for g in row["goals_against"]))  # fmt: skip


def _ci2(i: Interval, matches: int) -> str:
    """Goals per match with two decimals (as the seed) and the 95% interval (none for a single match)."""
    return _f2(i.point) if matches < 2 else f"{_f2(i.point)} [{_f2(i.low)}, {_f2(i.high)}]"


def _setplay_section(
    summaries: dict[str, dict[str, MethodSummary]], runs: dict[str, dict[str, list[dict[str, Any]]]], smoke: bool
) -> list[str]:
    methods = runs.get(SETPLAY_TRACK, {})
    lines = [
        "## Set-play selection",
        "",
        f"Source: {SETPLAY_SOURCE}: BahiaRT's Q-network trained on 100 matches against each of three opponents, "
        "alternating them, then 100 matches against each before learning (Table 1: the original team before "
        "training, BahiaRT'old) and after (Table 2: the network picks a cluster of set plays, case-based reasoning "
        f"the play within it). SoccerZoo: `{SETPLAY_TRACK}`, one DQN trained against the weak, medium and strong "
        "teams in turn. Before learning is its `scripted` reference, the medium built-in team without learned "
        "set-play selection (the plain team, whose strength was calibrated on Table 1); after learning is `dqn`. "
        "Per opponent: wins, draws and losses summed over seeds; goals per match with a 95% confidence interval over "
        "matches (mean ± 1.96 standard errors, clipped at 0; the matches of all seeds pooled, so it leaves out the "
        "spread between training seeds).",
        "",
    ]
    header = ["opponent", "team", "matches", "wins", "draws", "losses", "avg goals scored [95% CI]",
              "avg goals conceded [95% CI]"]  # fmt: skip
    rows = []
    for level, (opponent, before, after) in SETPLAY_SEED.items():
        for label, row in (("seed, before learning (Table 1)", before), ("seed, after learning (Table 2)", after)):
            w, d, losses, gs, gc = row
            rows.append([f"{level} (seed: {opponent})", label, str(SETPLAY_SEED_MATCHES), str(w), str(d), str(losses),
                         _f2(gs), _f2(gc)])  # fmt: skip
        for method, label in (("scripted", "before learning: `scripted`, the plain team"),
                              ("dqn", "after learning: `dqn`")):  # fmt: skip
            m = opponent_matches(methods.get(method, []), level)
            team = f"SoccerZoo, {label}"
            if m is None:
                rows.append([f"{level} (SoccerZoo)", team, "not run", *[MISSING] * 5])
                continue
            rows.append([f"{level} (SoccerZoo)", f"{team}, {plural(m.seeds, 'seed')}", str(m.matches),
                         str(m.count("wins")), str(m.count("draws")), str(m.count("losses")),
                         *m.cells()[:2]])  # fmt: skip
    lines += [*_table(header, rows), "", *_agreement_header(smoke)]
    lines += [
        "Per opponent: does learning improve wins and the goal difference per match? SoccerZoo's change in goal "
        "difference (after minus before) comes with its 95% interval (over matches, normal approximation); a change "
        "whose interval holds 0 is not told apart from none.",
        "",
    ]
    for level, (opponent, before, after) in SETPLAY_SEED.items():
        lines.append(_setplay_verdict(level, opponent, before, after, methods))
    return [*lines, ""]


def _setplay_verdict(level: str, opponent: str, before: tuple, after: tuple,
                     methods: dict[str, list[dict[str, Any]]]) -> str:  # fmt: skip
    gd_before, gd_after = before[3] - before[4], after[3] - after[4]
    seed_gd, seed_wins = _sign(gd_after, gd_before), _sign(after[0], before[0])
    seed_says = {1: "improves", -1: "worsens", 0: "does not change"}
    text = (f"- **{level}** (the seed's {opponent}). Seed: wins {before[0]} → {after[0]} of {SETPLAY_SEED_MATCHES}, "
            f"goal difference per match {_f2(gd_before)} → {_f2(gd_after)}: learning {seed_says[seed_gd]} the goal "
            "difference. ")  # fmt: skip
    s = opponent_matches(methods.get("scripted", []), level)
    q = opponent_matches(methods.get("dqn", []), level)
    if s is None or q is None:
        missing = " and ".join(m for m, v in (("`scripted`", s), ("`dqn`", q)) if v is None)
        return text + f"SoccerZoo: {missing} not run against {level}, so there is nothing to compare."
    gd_s, gd_q = s.goal_difference, q.goal_difference
    change = float(gd_q.mean() - gd_s.mean())
    fq, fs = _f2(float(gd_q.mean())), _f2(float(gd_s.mean()))
    text += (f"SoccerZoo ({plural(q.matches, 'match')} of `dqn` over {plural(q.seeds, 'seed')}, {s.matches} of "
             f"`scripted`): goal difference per match {fs} → {fq}, ")  # fmt: skip
    if q.matches < 2 or s.matches < 2:
        text += f"a change of {_f2(change)} (too few matches for an interval)"
        ours = None
    else:
        half = 1.96 * math.sqrt(gd_q.var(ddof=1) / q.matches + gd_s.var(ddof=1) / s.matches)
        low, high = change - half, change + half
        ours = 1 if low > 0 else -1 if high < 0 else 0
        said = {1: "learning improves it", -1: "learning worsens it", 0: "no change told apart from none"}[ours]
        text += f"a change of {_f2(change)} [{_f2(low)}, {_f2(high)}]: {said}"
        if ours == seed_gd:
            text += ", as in the seed"
        elif ours == 0:
            text += f", where the seed's {'improves' if seed_gd > 0 else 'worsens'}"
        else:
            text += ", unlike the seed"
    share_q, share_s = q.count("wins") / q.matches, s.count("wins") / s.matches
    wq, ws = _pair(100 * share_q, 100 * share_s)
    win = _sign(share_q, share_s)
    text += f"; wins {ws}% → {wq}% of the matches"
    if win == seed_wins:
        text += ", as in the seed (" + ("more wins" if win > 0 else "fewer wins" if win < 0 else "no change") + ")"
    else:
        what = "more" if win > 0 else "fewer" if win < 0 else "as many"
        seed_what = "more" if seed_wins > 0 else "fewer" if seed_wins < 0 else "the same number of"
        text += f" ({what} wins, where the seed's team after learning has {seed_what} wins)"
    return text + "."


def _corner_section(
    summaries: dict[str, dict[str, MethodSummary]], runs: dict[str, dict[str, list[dict[str, Any]]]], smoke: bool
) -> list[str]:
    lines = [
        "## Corner kick",
        "",
        f"Source: {CORNER_SOURCE}. The seed's crosser is rewarded with minus the distance from the ball to the "
        "kicker, the kicker with goalLine + posts; the seed plays without defenders.",
        "",
        *_table(
            ["agent", "variant", "seed's reward", "as the seed reports it"],
            [
                ["kicker", "kick", _f(CORNER_KICKER_KICK), "average reward of the trained model (3.1.5.1)"],
                ["kicker", "tap-in (walk into the ball)", _f(CORNER_KICKER_TAP), "maximum reward (3.1.5.1)"],
                ["crosser", "–", f"about {_f(CORNER_CROSSER)}", "average reward (3.1.5.2)"],
            ],
        ),
        "",
        "SoccerZoo: per method, the mean over seeds of each run's mean kicker and crosser return "
        "(`return_kicker_mean`, `return_crosser_mean`) and of the track's score (their team return).",
        "",
    ]
    rows = []
    tracks = ("corner_kick/macro", "corner_kick/macro-defended")
    for name in tracks:
        methods = summaries.get(name, {})
        for method in sorted(set(TRACKS[name].methods) | set(methods)):
            s = methods.get(method)
            if s is None:
                rows.append([f"`{name}`", method, "not run", MISSING, MISSING, MISSING, MISSING])
                continue
            rows.append([f"`{name}`", method, str(s.seeds), _f(s.agent_returns.get("kicker")),
                         _f(s.agent_returns.get("crosser")), _f(s.score_mean), _f(s.success_rate)])  # fmt: skip
    lines += [*_table(["track", "method", "seeds", "kicker return", "crosser return", "score", "success rate"], rows)]
    lines += ["", *_agreement_header(smoke)]
    name = "corner_kick/macro"
    methods = summaries.get(name, {})
    finishes = sorted({r["protocol"]["env_args"].get("finish", "kick") for m in runs.get(name, {}).values() for r in m})
    trained = [s for s in methods.values() if s.kind != "reference"]
    if not trained:
        lines += [f"No trained method was run on `{name}` (the seed's setting), so there is nothing to compare.", ""]
        return lines
    if finishes == ["tap"]:
        seed_kicker, variant = CORNER_KICKER_TAP, "tap-in"
    else:
        seed_kicker, variant = CORNER_KICKER_KICK, "kick"
    lines.append(
        f"On `{name}` (no defence, as in the seed; the kicker finishes with a {variant}, so its return is set "
        f"against the seed's {_f(seed_kicker)}; the crosser's against about {_f(CORNER_CROSSER)}):"
    )
    lines.append("")
    random = methods.get("random")
    for s in sorted(trained, key=lambda t: t.method):
        parts = []
        for agent, seed_value in (("kicker", seed_kicker), ("crosser", CORNER_CROSSER)):
            value = s.agent_returns.get(agent)
            if value is None:
                parts.append(f"no {agent} return recorded")
                continue
            ours, theirs = _pair(value, seed_value)
            order = _sign(value, seed_value)
            rel = "above" if order > 0 else "below" if order < 0 else "equal to"
            part = f"{agent} {ours} ({rel} the seed's {theirs}"
            if (value > 0) == (seed_value > 0) and value != 0:
                part += f"; {'positive' if value > 0 else 'negative'}, as in the seed"
            else:
                part += f"; {'zero' if value == 0 else 'positive' if value > 0 else 'negative'}, unlike the seed"
            if random is not None and agent in random.agent_returns:
                _, rand = _pair(value, random.agent_returns[agent])
                vs = _sign(value, random.agent_returns[agent])
                part += f"; {'above' if vs > 0 else 'below' if vs < 0 else 'equal to'} `random`'s {rand}"
            parts.append(part + ")")
        lines.append(f"- `{s.method}` ({plural(s.seeds, 'seed')}): " + "; ".join(parts) + ".")
    lines.append("")
    if "corner_kick/macro-defended" in summaries:
        lines += ["`corner_kick/macro-defended` adds a goalkeeper and two defenders, which the seed did not have; its "
                  "rows are for comparison with the undefended corner only.", ""]  # fmt: skip
    return lines


def _curve_trend(runs: Sequence[dict[str, Any]]) -> str | None:
    """What a method's mean learning curve does around its peak, with the curriculum difficulty; None if no curve."""
    returns = curve_on_grid(runs, "return_mean")
    if returns is None:
        return None
    steps, values = returns
    mean = values.mean(axis=0)
    if len(steps) < 2:
        return f"its learning curve has a single point ({_f(float(mean[0]))} at step {_count(float(steps[0]))})"
    peak = int(np.argmax(mean))
    difficulty = curve_on_grid(runs, "final_difficulty")
    d_peak = d_end = None
    if difficulty is not None:
        d_steps, d_values = difficulty
        d_mean = d_values.mean(axis=0)
        d_peak = float(np.interp(steps[peak], d_steps, d_mean))
        d_end = float(np.interp(steps[-1], d_steps, d_mean))
    p, e = _pair(float(mean[peak]), float(mean[-1]))
    text = f"its mean evaluation return peaks at {p} (step {_count(float(steps[peak]))}"
    text += f", curriculum difficulty {_f(d_peak)})" if d_peak is not None else ")"
    text += f" and ends at {e} (step {_count(float(steps[-1]))}"
    text += f", difficulty {_f(d_end)})" if d_end is not None else ")"
    if _sign(float(mean[-1]), float(mean[peak])) == 0:
        return text + ": it does not fall after its peak, unlike the seed's DDPG"
    if d_peak is None or d_end is None:
        return (
            text + ": it falls after its peak, but without a recorded difficulty this cannot be tied to the curriculum"
        )
    if _sign(d_end, d_peak) > 0:
        return text + ": it falls while the difficulty rises, as in the seed"
    return (
        text + ": it falls after its peak, but the difficulty did not rise after it, so this is not the seed's decline"
    )


def _vsss_section(
    summaries: dict[str, dict[str, MethodSummary]], runs: dict[str, dict[str, list[dict[str, Any]]]], smoke: bool
) -> list[str]:
    lines = [
        "## VSSS attacker with a curriculum",
        "",
        f"Source: {VSSS_SOURCE}. The seed reports its results as curves (Figures 5 and 6: the moving average of "
        "the last 100 training episodes' rewards, at the difficulty of the moment) and prints no result numbers; "
        "its claims:",
        "",
        *_table(["the seed's claim", "where"], [list(c) for c in VSSS_CLAIMS]),
        "",
        "SoccerZoo: `sac` and `ddpg` on `vsss/attacker` (the seed's curriculum, Eq. 5, evaluated at difficulty 1) "
        "and `vsss/attacker-hard` (difficulty 1 throughout). Evaluation episodes are always played at difficulty "
        "1; final difficulty is where the curriculum ended. Success is a goal of the learner's team after the "
        "learner touched the ball; the team goal rate counts its team's goals, touched or not.",
        "",
    ]
    rows = []
    for name in ("vsss/attacker", "vsss/attacker-hard"):
        methods = summaries.get(name, {})
        for method in ("sac", "ddpg"):
            s = methods.get(method)
            if s is None:
                rows.append([f"`{name}`", method, "not run", *[MISSING] * 6])
                continue
            rows.append([f"`{name}`", method, str(s.seeds), _interval(s.iqm), _pm(s.score_mean, s.score_std),
                         _f(s.success_rate), _f(s.team_goal_rate), _f(s.final_difficulty),
                         _count(s.env_steps)])  # fmt: skip
    header = ["track", "method", "seeds", "IQM return [95% CI]", "return mean ± std over seeds", "success rate",
              "team goal rate", "final difficulty", "env steps"]  # fmt: skip
    lines += [*_table(header, rows), "", *_agreement_header(smoke)]
    for name in ("vsss/attacker", "vsss/attacker-hard"):
        methods = summaries.get(name, {})
        sac, ddpg = methods.get("sac"), methods.get("ddpg")
        if sac is None or ddpg is None:
            missing = " and ".join(m for m, v in (("`sac`", sac), ("`ddpg`", ddpg)) if v is None)
            lines.append(f"- `{name}`: {missing} not run, so SAC and DDPG cannot be compared.")
            continue
        a, b = _pair(sac.iqm.point, ddpg.iqm.point)
        order = _sign(sac.iqm.point, ddpg.iqm.point)
        verdict = ("SAC is ahead, as in the seed" if order > 0 else "DDPG is ahead, unlike the seed" if order < 0
                   else "they are level, where the seed has SAC ahead")  # fmt: skip
        text = f"- `{name}`: IQM return of SAC {a}, of DDPG {b}: {verdict}."
        mean_order = _sign(sac.score_mean, ddpg.score_mean)
        if mean_order != order:
            ma, mb = _pair(sac.score_mean, ddpg.score_mean)
            text += f" (Their mean returns, {ma} and {mb}, order them differently.)"
        text += _poi_note(sac, ddpg, "sac", "ddpg")
        rates = [(m, s.success_rate) for m, s in (("SAC", sac), ("DDPG", ddpg)) if s.success_rate is not None]
        if rates:
            full = [m for m, r in rates if r >= 1.0]
            shown = ", ".join(f"{m} {_f(r)}" for m, r in rates)
            if full:
                who = " and ".join(full)
                text += f" Success rates: {shown}; {who} scored in every evaluation episode, unlike the seed."
            else:
                who = "neither scored" if len(rates) == 2 else f"{rates[0][0]} did not score"
                text += f" Success rates: {shown}; {who} in every evaluation episode, as in the seed."
        lines.append(text)
    curriculum_runs = runs.get("vsss/attacker", {})
    for method, claim in (("ddpg", "decline"), ("sac", "stabilise")):
        lines.append(_difficulty_claim(method, curriculum_runs.get(method, []), claim))
    trend = _curve_trend(curriculum_runs.get("ddpg", []))
    if trend is not None:
        lines.append(
            f"- DDPG's evaluations during training (`vsss/attacker`, at difficulty 1), mean over seeds: {trend}."
        )
    return [*lines, ""]


def training_return_by_level(run: dict[str, Any]) -> dict[float, float]:
    """One run's training curve as the seed's Figures 5-6 read: per curriculum difficulty, the
    mean of the moving average of training returns over the points spent at it."""
    by_level: dict[float, list[float]] = {}
    for point in run.get("training_curve", []):
        if "difficulty" in point and "return_window_mean" in point:
            by_level.setdefault(float(point["difficulty"]), []).append(float(point["return_window_mean"]))
    return {level: float(np.mean(values)) for level, values in sorted(by_level.items())}


def _difficulty_claim(method: str, runs: Sequence[dict[str, Any]], claim: str) -> str:
    """The seed's claim about ``method``'s training return as the curriculum's difficulty rises
    (``decline``: DDPG's falls; ``stabilise``: SAC's does not), from the runs' training curves:
    per seed, the moving average at the last level reached minus its best at the levels before."""
    name = method.upper()
    seed_claim = ("DDPG's training return falls as the difficulty rises" if claim == "decline"
                  else "SAC's training return stabilises as the difficulty rises")  # fmt: skip
    levels = [training_return_by_level(r) for r in runs]
    levels = [lv for lv in levels if lv]
    if not levels:
        return (f"- {name} under the curriculum (`vsss/attacker`): no training curve, so the seed's claim "
                f"({seed_claim}) cannot be tested.")  # fmt: skip
    climbed = [lv for lv in levels if len(lv) > 1]
    per_level: dict[float, list[float]] = {}
    for lv in levels:
        for level, value in lv.items():
            per_level.setdefault(level, []).append(value)
    shown = "; ".join(f"at {_f(level)}: {_interval(_mean_interval(np.asarray(v)))} ({plural(len(v), 'seed')})"
                      for level, v in sorted(per_level.items()))  # fmt: skip
    text = (f"- {name} under the curriculum (`vsss/attacker`), the moving average of training returns "
            f"(over the curriculum's window; the seed's Figures 5-6) per difficulty reached, mean [95% CI] over "
            f"seeds: {shown}.")  # fmt: skip
    if not climbed:
        return text + f" No seed left the first level, so the seed's claim ({seed_claim}) cannot be tested."
    changes = np.asarray([list(lv.values())[-1] - max(list(lv.values())[:-1]) for lv in climbed])
    change = _mean_interval(changes)
    text += (f" {plural(len(climbed), 'seed')} of {len(levels)} climbed; at its last level a climbing seed's average "
             f"is {_interval(change)} from its best before.")  # fmt: skip
    falls = changes.size > 1 and change.high < 0  # one seed gives no interval: no verdict
    rises_or_holds = changes.size > 1 and change.low >= 0
    if claim == "decline":
        verdict = ("it falls as the difficulty rises, as the seed's DDPG does" if falls
                   else "it does not fall, unlike the seed's DDPG" if rises_or_holds
                   else "the interval does not settle whether it falls (the seed's DDPG falls)")  # fmt: skip
    else:
        verdict = ("it falls as the difficulty rises, unlike the seed's SAC" if falls
                   else "it does not fall, as the seed's SAC stabilises" if rises_or_holds
                   else "the interval does not settle whether it falls (the seed's SAC stabilises)")  # fmt: skip
    return f"{text} So {verdict}."
