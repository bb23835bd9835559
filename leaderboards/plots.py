"""The leaderboard's PNG plots, made from validated result files.

:func:`write_plots` writes, under ``out_dir/plots/``, for each track with results:

* ``<track slug>-curves.png`` (:func:`learning_curves`), where a method has a learning curve:
  per trained method, the mean over seeds of the evaluation return against environment
  steps, with a 95% band (mean ± 1.96 standard errors over seeds; the min-max range with
  fewer than 3 seeds), the table's return of each method (its final evaluation on the
  protocol's episodes) as a cross at the curve's end, and the ``random`` and ``scripted``
  references' table returns as dashed lines; a note says that the curves' evaluations use
  fewer episodes than the table's (:func:`curve_data` holds the numbers);
* ``<track slug>-training.png`` (:func:`training_curves`), where a run has a training curve: per
  trained method, the mean over seeds (min-max band) against environment steps of the moving
  average of its training returns at the difficulty of the moment (the VSSS seed's Figures 5
  and 6), and, where recorded, of the curriculum's difficulty and SAC's temperature alpha;
* ``<track slug>-wdl.png`` (:func:`wdl_bars`), on match tracks: each method's wins, draws and
  losses as stacked fractions of its matches;
* ``<track slug>-heatmap.png`` (:func:`heatmaps`), on match tracks with ball heat maps: the
  ball's position before learning (the ``random`` reference, else ``scripted``) beside after
  learning (the best baseline by IQM), each averaged over seeds, attack to the right: the
  full-match seed's Figure 6. On a track of several opponents in turn (``full_match/setplay``)
  a row per opponent, from the results' ``per_opponent`` heat maps, before learning being the
  ``scripted`` reference (the team before training, as the seed's BahiaRT'old).

Which plots a track gets is :func:`soccerzoo.leaderboards.tables.planned_plots`, which the
track pages of :mod:`soccerzoo.leaderboards.tables` link. matplotlib is
imported only when a plot is drawn (``pip install 'soccerzoo[plots]'``), and every file is
written atomically.
"""

from __future__ import annotations

import io
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from soccerzoo.envs.engine.atomic import atomic_write_bytes

from .tables import curve_on_grid, planned_plots, plot_path, rank, summarise
from .tracks import TRACKS, Track

__all__ = ["curve_data", "learning_curves", "training_curves", "wdl_bars", "heatmaps", "write_plots"]

# the training curve's panels: (key in training_curve points, axis label)
TRAINING_PANELS = (
    ("return_window_mean", "training return\n(moving average)"),
    ("difficulty", "curriculum difficulty"),
    ("alpha", "SAC temperature alpha"),
)

_REFERENCE_STYLE = {"random": "0.45", "scripted": "black"}


def _figure(width: float, height: float) -> Any:
    """A figure on the Agg canvas, outside pyplot's global state (so plotting leaves no open figures)."""
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError as err:  # pragma: no cover - depends on the install
        raise ImportError("the leaderboard's plots need matplotlib: pip install 'soccerzoo[plots]'") from err
    fig = Figure(figsize=(width, height))
    FigureCanvasAgg(fig)
    return fig


def _save(fig: Any, path: str | os.PathLike[str]) -> Path:
    data = io.BytesIO()
    fig.savefig(data, format="png", dpi=110)
    path = Path(path)
    atomic_write_bytes(path, data.getvalue())
    return path


def _one_track(results_of_track: Sequence[dict[str, Any]]) -> Track:
    tracks = sorted({r["track"] for r in results_of_track}) if results_of_track else []
    if len(tracks) != 1:
        raise ValueError(f"expected the results of one track, got {len(results_of_track)} results of tracks {tracks}")
    return TRACKS[tracks[0]]


def _by_method(results_of_track: Sequence[dict[str, Any]]) -> dict[str, list[dict[str, Any]]]:
    grouped: dict[str, list[dict[str, Any]]] = {}
    for r in sorted(results_of_track, key=lambda d: (d["method"], d["seed"])):
        grouped.setdefault(r["method"], []).append(r)
    return grouped


def _has_curve(runs: Sequence[dict[str, Any]]) -> bool:
    return any(r["learning_curve"] for r in runs)


def _average_heatmap(runs: Sequence[dict[str, Any]]) -> np.ndarray | None:
    maps = [np.asarray(r["ball_heatmap"], dtype=np.float64) for r in runs if r.get("ball_heatmap") is not None]
    if not maps:
        return None
    if len({m.shape for m in maps}) != 1:
        raise ValueError(f"{runs[0]['track']} / {runs[0]['method']}: heat maps of different shapes")
    return np.mean(maps, axis=0)


def curve_data(results_of_track: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """The numbers :func:`learning_curves` draws, for one track's results.

    ``{"track", "methods": {method: {"steps", "mean", "low", "high", "seeds", "curve_episodes",
    "table_return"}}, "references": {ref: return}, "note"}``: per trained method the curve (mean
    over seeds and its band, on :func:`~soccerzoo.leaderboards.tables.curve_on_grid`'s grid) and
    the table's number (``table_return``: the mean over seeds of the final protocol
    evaluation's ``return_mean``, the track table's "return" column), drawn as a marker at the
    curve's last step; the references' table returns (the dashed lines). The curve's points are
    training-time evaluations on fewer episodes (``curve_episodes``) than the protocol's, so its
    last point need not be the table's number: ``note`` says so on the plot.

    ``ValueError`` if the results are not of one track or no method has a learning curve.
    """
    track = _one_track(results_of_track)
    summaries = summarise(results_of_track)[track.name]  # validates them
    methods = _by_method(results_of_track)
    trained = {m: runs for m, runs in methods.items() if _has_curve(runs)}
    if not trained:
        raise ValueError(f"{track.name}: no method has a learning curve")
    out: dict[str, Any] = {"track": track.name, "methods": {}, "references": {}}
    protocol_episodes = sorted({int(r["protocol"]["episodes"]) for r in results_of_track})
    curve_episodes: set[int] = set()
    for method, runs in trained.items():
        grid = curve_on_grid(runs, "return_mean")
        assert grid is not None
        steps, values = grid
        n = values.shape[0]
        mean = values.mean(axis=0)
        if n >= 3:  # a normal-approximation 95% band of the mean over seeds
            half = 1.96 * values.std(axis=0, ddof=1) / np.sqrt(n)
            low, high = mean - half, mean + half
        else:  # too few seeds for a standard error: show their range
            low, high = values.min(axis=0), values.max(axis=0)
        episodes = sorted({int(p["episodes"]) for r in runs for p in r["learning_curve"]
                           if isinstance(p.get("episodes"), int)})  # fmt: skip
        curve_episodes.update(episodes)
        out["methods"][method] = {
            "steps": steps.tolist(),
            "mean": mean.tolist(),
            "low": low.tolist(),
            "high": high.tolist(),
            "seeds": n,
            "curve_episodes": episodes,
            "table_return": float(summaries[method].return_mean),
        }
    for ref in ("random", "scripted"):
        if ref in methods:
            out["references"][ref] = float(summaries[ref].return_mean)
    shown = ", ".join(map(str, sorted(curve_episodes))) or "?"
    out["note"] = (f"curves: evaluations during training ({shown} episode{'s' if shown != '1' else ''} each); "
                   f"x and dashed lines: the table's final evaluation ({', '.join(map(str, protocol_episodes))} "
                   "held-out episodes)")  # fmt: skip
    return out


def learning_curves(results_of_track: Sequence[dict[str, Any]], path: str | os.PathLike[str]) -> Path:
    """Plot the track's learning curves (see the module docstring and :func:`curve_data`) to the PNG ``path``.

    ``ValueError`` if the results are not of one track or no method has a learning curve.
    """
    data = curve_data(results_of_track)
    fig = _figure(6.4, 4.2)
    ax = fig.subplots()
    for method, curve in data["methods"].items():
        steps, n = curve["steps"], curve["seeds"]
        (line,) = ax.plot(steps, curve["mean"], label=f"{method} ({n} seed{'s' if n != 1 else ''})",
                          marker="." if len(steps) < 3 else None)  # fmt: skip
        ax.fill_between(steps, curve["low"], curve["high"], color=line.get_color(), alpha=0.2, linewidth=0)
        ax.plot([steps[-1]], [curve["table_return"]], marker="x", linestyle="none", color=line.get_color(),
                markersize=8)  # fmt: skip
    for ref, value in data["references"].items():
        ax.axhline(value, linestyle="--", color=_REFERENCE_STYLE[ref], linewidth=1.0, label=ref)
    ax.set_xlabel("environment steps")
    ax.set_ylabel("evaluation return (mean over seeds)")
    band = "95% band: mean ± 1.96 SE over seeds (min–max with fewer than 3 seeds)"
    ax.set_title(f"{data['track']}\n{band}\n{data['note']}", fontsize=7)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return _save(fig, path)


def training_curves(results_of_track: Sequence[dict[str, Any]], path: str | os.PathLike[str]) -> Path:
    """Plot the track's training curves (see the module docstring) to the PNG ``path``: one panel
    per recorded quantity, one line per trained method (mean over seeds, min-max band).

    ``ValueError`` if the results are not of one track or no run has a training curve.
    """
    track = _one_track(results_of_track)
    methods = {m: runs for m, runs in _by_method(results_of_track).items()
               if any(r.get("training_curve") for r in runs)}  # fmt: skip
    panels = [(key, label) for key, label in TRAINING_PANELS
              if any(curve_on_grid(runs, key, "training_curve") is not None for runs in methods.values())]  # fmt: skip
    if not panels:
        raise ValueError(f"{track.name}: no run has a training curve")
    fig = _figure(6.4, 1.2 + 2.0 * len(panels))
    axes = np.atleast_1d(fig.subplots(len(panels), 1, sharex=True))
    for ax, (key, label) in zip(axes, panels):
        for method, runs in methods.items():
            grid = curve_on_grid(runs, key, "training_curve")
            if grid is None:
                continue
            steps, values = grid
            n = values.shape[0]
            (line,) = ax.plot(steps, values.mean(axis=0), label=f"{method} ({n} seed{'s' if n != 1 else ''})")
            ax.fill_between(steps, values.min(axis=0), values.max(axis=0), color=line.get_color(), alpha=0.2,
                            linewidth=0)  # fmt: skip
        if key == "alpha":
            ax.set_yscale("log")
        ax.set_ylabel(label, fontsize=8)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[0].set_title(f"{track.name}: training (mean over seeds, band min-max)", fontsize=9)
    axes[-1].set_xlabel("environment steps")
    fig.tight_layout()
    return _save(fig, path)


def wdl_bars(results_of_track: Sequence[dict[str, Any]], path: str | os.PathLike[str]) -> Path:
    """Plot each method's wins, draws and losses as stacked fractions of its matches (a match track) to ``path``.

    Methods are in the track table's order, best at the top. ``ValueError`` for a track that is not a match.
    """
    track = _one_track(results_of_track)
    if track.kind != "match":
        raise ValueError(f"{track.name} is not a match track: no wins, draws and losses")
    ordered = rank(summarise(results_of_track)[track.name])
    fig = _figure(6.4, 1.2 + 0.45 * len(ordered))
    ax = fig.subplots()
    labels = [f"{s.method} ({s.matches} matches)" for s in ordered]
    y = np.arange(len(ordered))[::-1]  # best at the top
    left = np.zeros(len(ordered))
    for name, colour in (("wins", "tab:green"), ("draws", "0.7"), ("losses", "tab:red")):
        share = np.array([getattr(s, name) / s.matches for s in ordered])
        ax.barh(y, share, left=left, color=colour, label=name, height=0.6)
        left += share
    ax.set_yticks(y, labels)
    ax.set_xlim(0, 1)
    ax.set_xlabel("fraction of matches (summed over seeds)")
    ax.set_title(track.name, fontsize=10)
    ax.legend(fontsize=8, loc="center left", bbox_to_anchor=(1.01, 0.5), frameon=False)
    fig.tight_layout()
    return _save(fig, path)


def _opponent_heatmaps(runs: Sequence[dict[str, Any]], level: str) -> list[dict[str, Any]]:
    """The runs' ``per_opponent[level]`` heat maps as runs of one heat map (for :func:`_average_heatmap`)."""
    rows = [(r, (r.get("per_opponent") or {}).get(level)) for r in runs]
    return [{"track": r["track"], "method": r["method"], "ball_heatmap": row["ball_heatmap"]}
            for r, row in rows if row is not None]  # fmt: skip


def _heatmap_pair(results_of_track: Sequence[dict[str, Any]]) -> dict[str, np.ndarray] | None:
    """``{"before learning: <ref>": map, "after learning: <baseline>": map}``, or None if either is missing;
    on a track of several opponents a pair per opponent (``"<level>: before learning: ..."``), in rotation order."""
    track = _one_track(results_of_track)
    methods = _by_method(results_of_track)
    before = None
    # the seed's team before learning is the team before training: the scripted reference (the plain team)
    order = ("scripted", "random") if track.env_args.get("control") == "setplay" else ("random", "scripted")
    for ref in order:
        if ref in methods and _average_heatmap(methods[ref]) is not None:
            before = ref
            break
    after = None
    for s in rank(summarise(results_of_track)[track.name]):
        if s.kind == "baseline" and _average_heatmap(methods[s.method]) is not None:
            after = s.method
            break
    if before is None or after is None:
        return None
    plain = " (the plain team)" if track.env_args.get("control") == "setplay" and before == "scripted" else ""
    labels = (f"before learning: {before}{plain}", f"after learning: {after} (best baseline)")
    if not track.opponents:
        return {labels[0]: _average_heatmap(methods[before]), labels[1]: _average_heatmap(methods[after])}
    panels = {}
    for level in track.opponents:
        pair = [_average_heatmap(_opponent_heatmaps(methods[m], level)) for m in (before, after)]
        if all(m is not None for m in pair):
            panels |= {f"{level}: {labels[0]}": pair[0], f"{level}: {labels[1]}": pair[1]}
    return panels or None


def heatmaps(results_of_track: Sequence[dict[str, Any]], path: str | os.PathLike[str]) -> Path:
    """Draw the ball's position before and after learning side by side (a match track) to ``path``.

    ``ValueError`` if the track is not a match or lacks a reference or a baseline with heat maps.
    """
    from soccerzoo.envs.engine.geometry import ROBOCUP_3D
    from soccerzoo.envs.engine.heatmap import save_heatmaps

    track = _one_track(results_of_track)
    if track.kind != "match":
        raise ValueError(f"{track.name} is not a match track: no ball heat maps")
    pair = _heatmap_pair(results_of_track)
    if pair is None:
        raise ValueError(f"{track.name}: heat maps need a reference and a baseline with ball_heatmap data")
    per = " per opponent" if track.opponents else ""
    return save_heatmaps(pair, ROBOCUP_3D, path, title=f"{track.name}: ball position{per} (attack to the right)",
                         columns=2)  # fmt: skip


def write_plots(results: Sequence[dict[str, Any]], out_dir: str | os.PathLike[str]) -> list[Path]:
    """Write every applicable plot of every track under ``out_dir/plots/``; returns their paths, sorted.

    ``ValueError`` for no results or an invalid one.
    """
    summarise(results)  # validates, and rejects an empty list
    grouped: dict[str, list[dict[str, Any]]] = {}
    for r in results:
        grouped.setdefault(r["track"], []).append(r)
    written = []
    draw = {"curves": learning_curves, "training": training_curves, "wdl": wdl_bars, "heatmap": heatmaps}
    for name in sorted(grouped):
        runs = grouped[name]
        for kind in planned_plots(runs):  # the plots the track pages link
            written.append(draw[kind](runs, plot_path(out_dir, name, kind)))
    return sorted(written)
