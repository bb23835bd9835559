"""SoccerZoo's standard metrics: the one module that training, evaluation and the leaderboard all use.

Two levels of metric live here.

Per-run (episode-level) metrics
-------------------------------
An :class:`EpisodeRecord` holds what one episode produced; :func:`summarise_episodes` reduces a list of them to a
flat, JSON-serialisable ``dict``:

* ``return_mean``, ``return_std``, ``return_min``, ``return_max`` of the episode returns. ``return_std`` is the
  *population* standard deviation, ``sqrt(mean((r - mean(r))**2))`` (``ddof=0``): it describes the episodes that were
  run, it is defined for a single episode (0.0), and it matches ``numpy.std``'s default.
* ``length_mean``: mean episode length in steps.
* ``success_rate``: ``#success / #episodes that define success`` (``None`` if no record defines it).
* ``team_goal_rate``: ``#team_goal / #episodes that define team_goal`` (``None`` if no record defines it): how often
  the learner's team scored, whoever scored. Where built-in teammates score too (VSSS) it is at least
  ``success_rate``, and the gap is the goals that the learners had no part in.
* ``time_to_goal_mean``: mean ``time_to_goal`` (simulated seconds to the first goal; for VSSS to a goal that counts
  as success only), over the episodes that have one only (``None`` if none do). Episodes without one are left out
  rather than counted as the time limit, so read it next to ``success_rate``.
* For matches (records with ``goals_for``/``goals_against``): ``wins``, ``draws``, ``losses`` (goals for >, ==, <
  goals against) and ``goals_for_mean``, ``goals_against_mean``, over the match records only.

Across-run (aggregate) metrics
------------------------------
These follow Agarwal et al. (2021), "Deep Reinforcement Learning at the Edge of the Statistical Precipice"
(NeurIPS), with the definitions of its library rliable (``rliable.metrics`` and ``rliable.library``, 1.x). Scores are
a matrix ``s`` of shape ``(runs, tasks)`` -- ``s[n, m]`` is the (normalised) score of run (seed) ``n`` on task ``m`` --
or a 1-D array of shape ``(runs,)``, meaning one task. Let ``N`` be the number of runs and ``M`` of tasks.

* :func:`normalise`: ``(s - lo) / (hi - lo)``, with ``lo``/``hi`` scalars or per-task arrays (typically the random and
  the scripted policy's scores), so that 0 is "random" and 1 is "scripted" on every task.
* :func:`iqm` (interquartile mean): the 25 % trimmed mean of all ``N*M`` scores pooled,
  ``scipy.stats.trim_mean(s, 0.25, axis=None)``. It sorts the pooled scores and drops ``int(0.25 * N*M)`` from each
  end (rliable's ``aggregate_iqm``); when ``N*M`` is not a multiple of 4 it therefore keeps slightly more than the
  middle half rather than weighting the boundary scores fractionally.
* :func:`mean_score`: ``mean_m( mean_n s[n, m] )``, the mean of the per-task means (rliable's ``aggregate_mean``).
* :func:`median_score`: ``median_m( mean_n s[n, m] )``, the median of the per-task means (``aggregate_median``).
* :func:`optimality_gap`: ``gamma - mean_{n,m} min(s[n, m], gamma)``, how far the scores fall short of ``gamma``
  with scores above ``gamma`` not rewarded (``aggregate_optimality_gap``; lower is better).
* :func:`probability_of_improvement`: ``P(X > Y) = (1/M) sum_m U_m / (N_x N_y)`` where
  ``U_m = sum_{i,j} [x[i, m] > y[j, m]] + 1/2 [x[i, m] == y[j, m]]`` is the Mann-Whitney U statistic of X on task
  ``m`` (``scipy.stats.mannwhitneyu(x, y).statistic``), so ties count 1/2. X and Y may have different numbers of runs.
* :func:`performance_profile`: the run-score distribution ``F(tau) = mean_{n,m} [s[n, m] > tau]`` (strictly
  greater), i.e. rliable's ``create_performance_profile`` with ``use_score_distribution=True``.

Confidence intervals
--------------------
:func:`stratified_bootstrap_ci` gives percentile bootstrap CIs as rliable's ``get_interval_estimates`` with
``method='percentile'`` and ``task_bootstrap=False``: each of ``reps`` resamples draws, *independently for every
task*, ``N`` runs with replacement from that task's ``N`` runs (a stratified bootstrap, rliable's
``StratifiedBootstrap``), so every resample keeps the task set and the number of runs per task. The statistic is
evaluated on every resample and the interval is ``[q_{(1-c)/2}, q_{(1+c)/2}]`` of those values (``numpy.percentile``,
linear interpolation), ``c`` the confidence level; the point estimate is the statistic on the data. A percentile
interval need not contain the point estimate when the bootstrap distribution is skewed. For the probability of
improvement the runs of X and of Y are resampled independently per task (rliable's
``StratifiedIndependentBootstrap``).

With one run per task every resample *is* the data, so the interval collapses to the point (low == high == point):
a single seed gives no information about run-to-run variability. Use several seeds per task.

Everything random takes a ``seed`` and draws from ``numpy.random.default_rng(seed)`` only, so results are
reproducible (rliable's ``StratifiedBootstrap`` draws from the global ``numpy.random`` state instead).
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np
import scipy.stats

__all__ = [
    "EpisodeRecord",
    "Interval",
    "ProfileCI",
    "aggregate",
    "iqm",
    "mean_score",
    "median_score",
    "normalise",
    "optimality_gap",
    "performance_profile",
    "performance_profile_ci",
    "probability_of_improvement",
    "probability_of_improvement_ci",
    "stratified_bootstrap_ci",
    "summarise_episodes",
]

# Bootstrap resamples are built this many score elements at a time, so memory stays bounded (~16 MiB of float64 per
# chunk) however many reps, runs and tasks are asked for. The chunking is a fixed function of the shapes, so results
# stay deterministic given the seed.
_CHUNK_ELEMENTS = 1 << 21


# --------------------------------------------------------------------------------------------------------------------
# Per-run (episode-level) metrics
# --------------------------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class EpisodeRecord:
    """What one episode produced.

    ``success`` is whether the goal was scored / the task succeeded (``None`` where that is undefined, e.g. a full
    match). ``team_goal`` is whether the learners' team scored, whoever scored (``None`` where the environment does
    not tell it apart from ``success``). ``time_to_goal`` is simulated seconds to the first goal (``None`` if there
    was none, or where the record's environment counts only a successful goal). ``goals_for`` and ``goals_against``
    are set, both of them, for matches only. ``extra`` carries any further per-episode numbers.
    """

    ret: float
    length: int
    success: bool | None = None
    time_to_goal: float | None = None
    goals_for: int | None = None
    goals_against: int | None = None
    extra: dict[str, float] = field(default_factory=dict)
    team_goal: bool | None = None  # last, so that records made with positional arguments keep their meaning

    def __post_init__(self) -> None:
        # Validate here, once, so that a bad record fails where it is made rather than inside a summary later.
        if not _is_real(self.ret) or not math.isfinite(self.ret):
            raise ValueError(f"EpisodeRecord.ret must be a finite number, got {self.ret!r}")
        if not _is_int(self.length) or self.length < 0:
            raise ValueError(f"EpisodeRecord.length must be a non-negative int, got {self.length!r}")
        for name in ("success", "team_goal"):
            value = getattr(self, name)
            if value is not None and not isinstance(value, bool | np.bool_):
                raise ValueError(f"EpisodeRecord.{name} must be a bool or None, got {value!r}")
        if self.time_to_goal is not None and (
            not _is_real(self.time_to_goal) or not math.isfinite(self.time_to_goal) or self.time_to_goal < 0
        ):
            raise ValueError(
                f"EpisodeRecord.time_to_goal must be a finite number >= 0 or None, got {self.time_to_goal!r}"
            )
        if (self.goals_for is None) != (self.goals_against is None):
            raise ValueError(
                "EpisodeRecord.goals_for and goals_against must both be set (a match) or both be None, "
                f"got goals_for={self.goals_for!r}, goals_against={self.goals_against!r}"
            )
        for name in ("goals_for", "goals_against"):
            value = getattr(self, name)
            if value is not None and (not _is_int(value) or value < 0):
                raise ValueError(f"EpisodeRecord.{name} must be a non-negative int or None, got {value!r}")
        if not isinstance(self.extra, Mapping):
            raise ValueError(f"EpisodeRecord.extra must be a dict of str -> float, got {type(self.extra).__name__}")


def summarise_episodes(
    records: Iterable[EpisodeRecord], *, final_difficulty: float | None = None
) -> dict[str, float | int | None]:
    """Reduce episode records to a flat dict of plain Python numbers (see the module docstring for each key).

    Keys: ``episodes``, ``return_mean``, ``return_std`` (population, ddof=0), ``return_min``, ``return_max``,
    ``length_mean``, ``success_rate``, ``team_goal_rate``, ``time_to_goal_mean``; with any match record also
    ``wins``, ``draws``, ``losses``, ``goals_for_mean``, ``goals_against_mean``; and ``final_difficulty`` when given.
    """
    records = list(records)
    if not records:
        raise ValueError("summarise_episodes needs at least one EpisodeRecord, got none")
    for i, r in enumerate(records):
        if not isinstance(r, EpisodeRecord):
            raise ValueError(f"records[{i}] is a {type(r).__name__}, expected an EpisodeRecord")

    returns = np.array([r.ret for r in records], dtype=np.float64)
    lengths = np.array([r.length for r in records], dtype=np.float64)
    summary: dict[str, float | int | None] = {
        "episodes": len(records),
        "return_mean": float(returns.mean()),
        "return_std": float(returns.std(ddof=0)),  # population std: describes these episodes, 0.0 for one
        "return_min": float(returns.min()),
        "return_max": float(returns.max()),
        "length_mean": float(lengths.mean()),
    }

    # Success is averaged over the records that define it only; None means "not applicable", not "failed".
    defined = [bool(r.success) for r in records if r.success is not None]
    summary["success_rate"] = float(np.mean(defined)) if defined else None
    team_goals = [bool(r.team_goal) for r in records if r.team_goal is not None]
    summary["team_goal_rate"] = float(np.mean(team_goals)) if team_goals else None

    # Over the episodes with a time to goal only: one without has none (not the time limit).
    times = [float(r.time_to_goal) for r in records if r.time_to_goal is not None]
    summary["time_to_goal_mean"] = float(np.mean(times)) if times else None

    matches = [r for r in records if r.goals_for is not None]
    if matches:
        gf = np.array([r.goals_for for r in matches], dtype=np.int64)
        ga = np.array([r.goals_against for r in matches], dtype=np.int64)
        summary["wins"] = int(np.count_nonzero(gf > ga))
        summary["draws"] = int(np.count_nonzero(gf == ga))
        summary["losses"] = int(np.count_nonzero(gf < ga))
        summary["goals_for_mean"] = float(gf.mean())
        summary["goals_against_mean"] = float(ga.mean())

    if final_difficulty is not None:
        if not _is_real(final_difficulty) or not math.isfinite(final_difficulty):
            raise ValueError(f"final_difficulty must be a finite number or None, got {final_difficulty!r}")
        summary["final_difficulty"] = float(final_difficulty)
    return summary


# --------------------------------------------------------------------------------------------------------------------
# Results
# --------------------------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Interval:
    """A point estimate with its bootstrap confidence interval ``[low, high]``."""

    point: float
    low: float
    high: float

    def __post_init__(self) -> None:
        # Store plain floats, never numpy scalars, so results print and serialise cleanly.
        for name in ("point", "low", "high"):
            object.__setattr__(self, name, float(getattr(self, name)))

    def to_dict(self) -> dict[str, float]:
        """``{"point": ..., "low": ..., "high": ...}`` as plain Python floats (JSON-serialisable)."""
        return {"point": float(self.point), "low": float(self.low), "high": float(self.high)}


class ProfileCI(NamedTuple):
    """A performance profile at each tau with its pointwise bootstrap CI; unpacks as ``point, low, high``."""

    point: np.ndarray
    low: np.ndarray
    high: np.ndarray


# --------------------------------------------------------------------------------------------------------------------
# Aggregate metrics (point estimates)
# --------------------------------------------------------------------------------------------------------------------


def normalise(scores: Any, lo: float | Any, hi: float | Any) -> np.ndarray:
    """``(scores - lo) / (hi - lo)``; ``lo``/``hi`` scalars or per-task arrays of shape ``(tasks,)``.

    The result has the shape of ``scores`` (1-D stays 1-D).
    """
    raw = np.asarray(scores)
    s = _as_scores(scores, "scores")
    tasks = s.shape[1]
    lo_a = _reference(lo, "lo", tasks)
    hi_a = _reference(hi, "hi", tasks)
    same = np.flatnonzero(np.broadcast_to(hi_a == lo_a, (tasks,)))
    if same.size:
        raise ValueError(f"normalise: hi == lo for task(s) {same.tolist()}, so the scores cannot be normalised")
    return ((s - lo_a) / (hi_a - lo_a)).reshape(raw.shape)


def iqm(scores: Any) -> float:
    """Interquartile mean: ``scipy.stats.trim_mean(scores, 0.25, axis=None)`` over all runs x tasks pooled."""
    return float(_iqm_batch(_as_scores(scores, "scores")[None])[0])


def mean_score(scores: Any) -> float:
    """Mean over tasks of the per-task mean score."""
    return float(_mean_batch(_as_scores(scores, "scores")[None])[0])


def median_score(scores: Any) -> float:
    """Median over tasks of the per-task mean score."""
    return float(_median_batch(_as_scores(scores, "scores")[None])[0])


def optimality_gap(scores: Any, gamma: float = 1.0) -> float:
    """``gamma - mean(min(scores, gamma))`` over all runs x tasks (lower is better)."""
    gamma = _check_gamma(gamma)
    return float(_optimality_gap_batch(_as_scores(scores, "scores")[None], gamma)[0])


def probability_of_improvement(x: Any, y: Any) -> float:
    """``P(X > Y)``: per-task Mann-Whitney ``U / (n_x n_y)`` (ties count 1/2), averaged over tasks.

    ``x`` is ``(runs_x, tasks)`` and ``y`` is ``(runs_y, tasks)``: the same tasks, possibly different numbers of runs.
    """
    xs, ys = _as_pair(x, y)
    return float(_poi_indexed(xs, ys, *_identity_indices(xs, ys))[0])


def performance_profile(scores: Any, taus: Any) -> np.ndarray:
    """Fraction of all runs x tasks scores strictly above each tau; an array of shape ``(len(taus),)``."""
    s = _as_scores(scores, "scores")
    t = _as_taus(taus)
    return _profile_batch(s[None], t)[0]


# --------------------------------------------------------------------------------------------------------------------
# Confidence intervals (stratified bootstrap)
# --------------------------------------------------------------------------------------------------------------------


def stratified_bootstrap_ci(
    scores: Any,
    statistic: Callable[[np.ndarray], float],
    *,
    reps: int = 2000,
    confidence: float = 0.95,
    seed: int | None = 0,
    vectorised: bool = False,
) -> Interval:
    """Percentile bootstrap CI of ``statistic`` with runs resampled with replacement within each task.

    ``statistic`` maps a ``(runs, tasks)`` array to a number (the public metrics here all do). With
    ``vectorised=True`` it instead receives a ``(k, runs, tasks)`` stack of resamples and must return ``k`` values,
    which avoids a Python call per resample. 1-D ``scores`` are one task and reach ``statistic`` as ``(runs, 1)``.
    With one run per task the interval collapses to the point.
    """
    s = _as_scores(scores, "scores")
    reps = _check_reps(reps)
    confidence = _check_confidence(confidence)
    if not callable(statistic):
        raise ValueError(f"statistic must be callable, got {type(statistic).__name__}")
    batch = _vectorised_statistic(statistic) if vectorised else _looped_statistic(statistic)
    point = _scalar(batch(s[None]), "statistic")[0]
    if s.shape[0] == 1:
        return Interval(point, point, point)  # every resample is the data itself
    values = np.concatenate([_scalar(batch(chunk), "statistic") for chunk in _resamples(s, reps, seed)])
    low, high = _percentile_interval(values, confidence)
    return Interval(point, low, high)


def probability_of_improvement_ci(
    x: Any, y: Any, *, reps: int = 2000, confidence: float = 0.95, seed: int | None = 0
) -> Interval:
    """Percentile bootstrap CI of :func:`probability_of_improvement`, resampling x's and y's runs independently per
    task (rliable's ``StratifiedIndependentBootstrap``). Collapses to the point when both have one run per task."""
    xs, ys = _as_pair(x, y)
    reps = _check_reps(reps)
    confidence = _check_confidence(confidence)
    point = float(_poi_indexed(xs, ys, *_identity_indices(xs, ys))[0])
    if xs.shape[0] == 1 and ys.shape[0] == 1:
        return Interval(point, point, point)
    rng = np.random.default_rng(seed)
    per_chunk = max(1, _CHUNK_ELEMENTS // (xs.size + ys.size))
    values = []
    for start in range(0, reps, per_chunk):
        k = min(per_chunk, reps - start)
        ix = _draw_indices(xs.shape, k, rng)
        iy = _draw_indices(ys.shape, k, rng)
        values.append(_poi_indexed(xs, ys, ix, iy))
    low, high = _percentile_interval(np.concatenate(values), confidence)
    return Interval(point, low, high)


def aggregate(
    scores: Any, *, reps: int = 2000, confidence: float = 0.95, seed: int | None = 0, gamma: float = 1.0
) -> dict[str, Interval]:
    """IQM, mean, median and optimality gap (at ``gamma``) with stratified bootstrap CIs.

    All four share the same resamples, and each equals ``stratified_bootstrap_ci(scores, metric, ...)`` with the
    same seed.
    """
    s = _as_scores(scores, "scores")
    reps = _check_reps(reps)
    confidence = _check_confidence(confidence)
    gamma = _check_gamma(gamma)
    batches: dict[str, Callable[[np.ndarray], np.ndarray]] = {
        "iqm": _iqm_batch,
        "mean": _mean_batch,
        "median": _median_batch,
        "optimality_gap": lambda b: _optimality_gap_batch(b, gamma),
    }
    points = {name: float(f(s[None])[0]) for name, f in batches.items()}
    if s.shape[0] == 1:
        return {name: Interval(p, p, p) for name, p in points.items()}
    values: dict[str, list[np.ndarray]] = {name: [] for name in batches}
    for chunk in _resamples(s, reps, seed):
        for name, f in batches.items():
            values[name].append(f(chunk))
    result = {}
    for name in batches:
        low, high = _percentile_interval(np.concatenate(values[name]), confidence)
        result[name] = Interval(points[name], low, high)
    return result


def performance_profile_ci(
    scores: Any, taus: Any, reps: int = 2000, confidence: float = 0.95, seed: int | None = 0
) -> ProfileCI:
    """:func:`performance_profile` with pointwise stratified bootstrap CIs: ``(point, low, high)`` arrays, each of
    shape ``(len(taus),)``. Collapses to the point with one run per task."""
    s = _as_scores(scores, "scores")
    t = _as_taus(taus)
    reps = _check_reps(reps)
    confidence = _check_confidence(confidence)
    point = _profile_batch(s[None], t)[0]
    if s.shape[0] == 1:
        return ProfileCI(point, point.copy(), point.copy())
    values = np.concatenate([_profile_batch(chunk, t) for chunk in _resamples(s, reps, seed)])
    low, high = _percentile_interval(values, confidence)
    return ProfileCI(point, np.asarray(low), np.asarray(high))


# --------------------------------------------------------------------------------------------------------------------
# Batched statistics: each maps a (k, runs, tasks) stack to k values, so the bootstrap needs no Python loop per rep.
# The public point estimates call them on data[None], so points and resamples are computed the same way.
# --------------------------------------------------------------------------------------------------------------------


def _iqm_batch(b: np.ndarray) -> np.ndarray:
    return np.asarray(scipy.stats.trim_mean(b.reshape(b.shape[0], -1), 0.25, axis=1), dtype=np.float64)


def _mean_batch(b: np.ndarray) -> np.ndarray:
    return b.mean(axis=1).mean(axis=1)


def _median_batch(b: np.ndarray) -> np.ndarray:
    return np.median(b.mean(axis=1), axis=1)


def _optimality_gap_batch(b: np.ndarray, gamma: float) -> np.ndarray:
    return gamma - np.minimum(b, gamma).reshape(b.shape[0], -1).mean(axis=1)


def _poi_indexed(x: np.ndarray, y: np.ndarray, ix: np.ndarray, iy: np.ndarray) -> np.ndarray:
    """Probability of improvement of the ``k`` resamples ``x[ix[r, :, m], m]`` over ``y[iy[r, :, m], m]``.

    Works on run indices rather than resampled values: per task, sort y's runs once; in resample ``r`` the number of
    resampled y strictly below (at or below) an original x value is a cumulative sum of y's multiplicities up to its
    searchsorted position. ``U = sum over resampled x of (#y below + 1/2 #y equal)``, Mann-Whitney's U with ties as
    1/2, in O(k (n_x + n_y)) per task instead of a rank or pairwise pass per resample. All counts are integers or
    halves, so U is exact.
    """
    k, nx, tasks = ix.shape
    ny = y.shape[0]
    offsets = np.arange(k)[:, None] * ny  # lets one bincount give every resample's multiplicities
    total = np.zeros(k)
    for t in range(tasks):
        order = np.argsort(y[:, t], kind="stable")
        sorted_y = y[order, t]
        position = np.empty(ny, dtype=np.int64)
        position[order] = np.arange(ny)
        counts = np.bincount((offsets + position[iy[:, :, t]]).ravel(), minlength=k * ny).reshape(k, ny)
        cum = np.zeros((k, ny + 1), dtype=np.int64)
        np.cumsum(counts, axis=1, out=cum[:, 1:])
        below = cum[:, np.searchsorted(sorted_y, x[:, t], side="left")]  # (k, nx): resampled y < each x run
        at_or_below = cum[:, np.searchsorted(sorted_y, x[:, t], side="right")]  # resampled y <= each x run
        score = 0.5 * (below + at_or_below)  # #below + 1/2 #equal
        total += np.take_along_axis(score, ix[:, :, t], axis=1).sum(axis=1)
    return total / (nx * ny * tasks)


def _profile_batch(b: np.ndarray, taus: np.ndarray) -> np.ndarray:
    flat = b.reshape(b.shape[0], -1)
    n = flat.shape[1]
    # One comparison pass per tau keeps memory at O(k * n) rather than O(k * n * len(taus)).
    return np.stack([np.count_nonzero(flat > tau, axis=1) / n for tau in taus], axis=1)


def _looped_statistic(statistic: Callable[[np.ndarray], float]) -> Callable[[np.ndarray], np.ndarray]:
    def batch(b: np.ndarray) -> np.ndarray:
        out = []
        for sample in b:
            value = np.asarray(statistic(sample))
            if value.ndim != 0:
                raise ValueError(f"statistic must return a scalar, got an array of shape {value.shape}")
            out.append(float(value))
        return np.asarray(out, dtype=np.float64)

    return batch


def _vectorised_statistic(statistic: Callable[[np.ndarray], Any]) -> Callable[[np.ndarray], np.ndarray]:
    def batch(b: np.ndarray) -> np.ndarray:
        value = np.asarray(statistic(b), dtype=np.float64)
        if value.shape != (b.shape[0],):
            raise ValueError(
                f"a vectorised statistic must return shape ({b.shape[0]},) for a stack of {b.shape[0]} resamples, "
                f"got {value.shape}"
            )
        return value

    return batch


# --------------------------------------------------------------------------------------------------------------------
# Bootstrap machinery
# --------------------------------------------------------------------------------------------------------------------


def _draw(s: np.ndarray, k: int, rng: np.random.Generator) -> np.ndarray:
    """``k`` stratified resamples of ``s`` (runs, tasks): for each task, ``runs`` run indices drawn with replacement
    independently of the other tasks (rliable's ``StratifiedBootstrap``), giving shape ``(k, runs, tasks)``."""
    return s[_draw_indices(s.shape, k, rng), np.arange(s.shape[1])]


def _draw_indices(shape: tuple[int, ...], k: int, rng: np.random.Generator) -> np.ndarray:
    runs, tasks = shape
    return rng.integers(0, runs, size=(k, runs, tasks))


def _identity_indices(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    # The data itself as one "resample", so point estimates and resamples share one code path.
    ix = np.broadcast_to(np.arange(x.shape[0])[None, :, None], (1, *x.shape))
    iy = np.broadcast_to(np.arange(y.shape[0])[None, :, None], (1, *y.shape))
    return ix, iy


def _resamples(s: np.ndarray, reps: int, seed: int | None) -> Iterator[np.ndarray]:
    rng = np.random.default_rng(seed)
    per_chunk = max(1, _CHUNK_ELEMENTS // s.size)
    for start in range(0, reps, per_chunk):
        yield _draw(s, min(per_chunk, reps - start), rng)


def _percentile_interval(values: np.ndarray, confidence: float) -> tuple[Any, Any]:
    # Two-sided percentile interval as arch's conf_int(method='percentile') that rliable calls.
    alpha = (1.0 - confidence) / 2.0
    low, high = np.percentile(values, [100.0 * alpha, 100.0 * (1.0 - alpha)], axis=0)
    return low, high


# --------------------------------------------------------------------------------------------------------------------
# Input checks
# --------------------------------------------------------------------------------------------------------------------


def _is_real(v: Any) -> bool:
    return isinstance(v, numbers.Real) and not isinstance(v, bool | np.bool_)


def _is_int(v: Any) -> bool:
    return isinstance(v, numbers.Integral) and not isinstance(v, bool | np.bool_)


def _as_scores(scores: Any, name: str) -> np.ndarray:
    """A finite float64 ``(runs, tasks)`` matrix; 1-D input is one task."""
    try:
        a = np.asarray(scores, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a numeric array of shape (runs,) or (runs, tasks): {exc}") from None
    if a.ndim == 1:
        a = a[:, None]
    elif a.ndim != 2:
        raise ValueError(f"{name} must be 1-D (runs,) or 2-D (runs, tasks), got {a.ndim}-D with shape {a.shape}")
    if a.size == 0:
        raise ValueError(f"{name} is empty (shape {np.shape(scores)}); need at least one run and one task")
    if not np.isfinite(a).all():
        raise ValueError(f"{name} contains NaN or inf at (run, task) {np.argwhere(~np.isfinite(a))[0].tolist()}")
    return a


def _as_pair(x: Any, y: Any) -> tuple[np.ndarray, np.ndarray]:
    xs, ys = _as_scores(x, "x"), _as_scores(y, "y")
    if xs.shape[1] != ys.shape[1]:
        raise ValueError(f"x and y must have the same number of tasks, got x {xs.shape} and y {ys.shape}")
    return xs, ys


def _reference(v: Any, name: str, tasks: int) -> np.ndarray:
    try:
        a = np.asarray(v, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a number or a per-task array: {exc}") from None
    if a.ndim > 1 or (a.ndim == 1 and a.shape[0] != tasks):
        raise ValueError(f"{name} must be a scalar or have shape ({tasks},) (one per task), got shape {a.shape}")
    if not np.isfinite(a).all():
        raise ValueError(f"{name} contains NaN or inf")
    return a


def _as_taus(taus: Any) -> np.ndarray:
    try:
        t = np.atleast_1d(np.asarray(taus, dtype=np.float64))
    except (TypeError, ValueError) as exc:
        raise ValueError(f"taus must be a 1-D numeric array: {exc}") from None
    if t.ndim != 1:
        raise ValueError(f"taus must be 1-D, got shape {t.shape}")
    if t.size == 0:
        raise ValueError("taus is empty; need at least one threshold")
    if np.isnan(t).any():
        raise ValueError("taus contains NaN")
    return t


def _check_reps(reps: Any) -> int:
    if not _is_int(reps) or reps < 1:
        raise ValueError(f"reps must be an int >= 1, got {reps!r}")
    return int(reps)


def _check_confidence(confidence: Any) -> float:
    if not _is_real(confidence) or not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence must be a number strictly between 0 and 1, got {confidence!r}")
    return float(confidence)


def _check_gamma(gamma: Any) -> float:
    if not _is_real(gamma) or not math.isfinite(gamma):
        raise ValueError(f"gamma must be a finite number, got {gamma!r}")
    return float(gamma)


def _scalar(values: np.ndarray, name: str) -> np.ndarray:
    if not np.isfinite(values).all():
        raise ValueError(f"{name} returned NaN or inf")
    return values
