"""Organising a set-play library: the seed's two-level fuzzy clustering (its section 3.2 and 4.1).

:func:`organise` takes a list of set plays and returns the :class:`~.artefact.SetplayClustering`
the selection environment loads:

1. **Level 1**, on the features (i) our players number, (ii) their players number, (iii) the
   abort condition and (iv) the number of steps (:func:`~.distances.level1_matrix`): relational
   fuzzy c-means (:func:`~.fuzzy.nerfcm`, fuzzifier ``m``) for every
   ``C in floor(sqrt(n) / 2) .. floor(2 sqrt(n))``, ``restarts`` random starts each, the best run
   per C by the Fuzzy Silhouette (Campello & Hruschka, exponent ``alpha``), and C(1) the C of the
   best silhouette (the seed's Figure 4a; for n = 382 it searched 9 .. 38).
2. **Level 2**, inside each level-1 cluster (its crisp members), on the list of steps
   (:func:`~.distances.level2_matrix`: an alignment of the step sequences over the nine step
   features), the same search over ``floor(sqrt(n_c) / 2) .. floor(2 sqrt(n_c))`` (at least 2,
   at most ``n_c - 1``; a cluster too small for two sub-clusters stays whole). The seed's
   Figure 5.
3. The final clusters, ``0 .. C* - 1``, number the level-2 clusters in level-1 order: the
   selector's actions (the seed's Equation 1).

Why relational: trees, point sets and step lists have no centroids, so FCM's centre update has
no meaning for them; relational FCM works on the dissimilarity matrix alone and is exactly FCM
when the dissimilarities are Euclidean (tested). Set plays are compared up to FCPortugal's
inversion (``DistanceParams(mirror=True)``), because the executor mirrors an invertible play to
the side of the ball: a corner from the left and the same corner from the right are one play.

Every step is seeded (the restarts draw from ``(seed, C, restart)``), so the same library and
parameters give the same artefact bit for bit. When the set plays carry labels (``idea``, as
the generated demonstrations do) the adjusted Rand index and the purity of the final and the
level-1 clusters against them are reported in ``agreement``.

:func:`write_figures` draws the seed's Figures 4 and 5 as PNG (needs matplotlib: ``pip install
'soccerzoo[plots]'``) and always writes their data as CSV.
"""

from __future__ import annotations

import csv
import io
import math
import os
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ...engine.atomic import atomic_write_bytes, atomic_write_text
from .artefact import SetplayClustering
from .distances import DistanceParams, level1_matrix, level2_matrix
from .fuzzy import adjusted_rand_index, search_clusters
from .language import Setplay

__all__ = [
    "OrganiseConfig",
    "organise",
    "c_range",
    "search_range",
    "distinct_count",
    "purity",
    "write_figures",
    "summary",
]


@dataclass(frozen=True)
class OrganiseConfig:
    """Parameters of :func:`organise` (the seed's: ``m`` 2, 10 restarts, ``alpha`` 1)."""

    m: float = 2.0
    restarts: int = 10
    seed: int = 0
    alpha: float = 1.0
    tol: float = 1e-5
    max_iter: int = 500
    distances: DistanceParams = field(default_factory=lambda: DistanceParams(mirror=True))

    def __post_init__(self) -> None:
        if isinstance(self.m, bool) or not isinstance(self.m, (int, float)) or not 1.0 < self.m <= 10.0:
            raise ValueError(f"m must be a number in (1, 10], got {self.m!r}")
        for name, low, high in (("restarts", 1, 1000), ("seed", 0, 2**63 - 1), ("max_iter", 1, 100_000)):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or not low <= v <= high:
                raise ValueError(f"{name} must be an integer in {low}..{high}, got {v!r}")
        if isinstance(self.alpha, bool) or not isinstance(self.alpha, (int, float)) or not 0 <= self.alpha <= 100:
            raise ValueError(f"alpha must be a number in [0, 100], got {self.alpha!r}")
        if isinstance(self.tol, bool) or not isinstance(self.tol, (int, float)) or not 0 < self.tol < 1:
            raise ValueError(f"tol must be a number in (0, 1), got {self.tol!r}")
        if not isinstance(self.distances, DistanceParams):
            raise ValueError(f"distances must be a DistanceParams, got {type(self.distances).__name__}")

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)


def c_range(n: int) -> range:
    """The numbers of clusters the seed searches for ``n`` set plays: ``floor(sqrt(n)/2) ..
    floor(2 sqrt(n))``, within ``2 .. n - 1`` (empty when ``n < 3``)."""
    if n < 3:
        return range(2, 2)
    low = max(2, math.floor(math.sqrt(n) / 2))
    high = min(n - 1, math.floor(2 * math.sqrt(n)))
    return range(low, high + 1)


def distinct_count(d: np.ndarray) -> int:
    """How many distinct objects a dissimilarity matrix holds (objects at distance 0 are one)."""
    zero = d <= 1e-12
    seen = np.zeros(d.shape[0], dtype=bool)
    count = 0
    for i in range(d.shape[0]):
        if not seen[i]:
            count += 1
            seen |= zero[i]
    return count


def search_range(d: np.ndarray) -> range:
    """:func:`c_range` of the matrix's size, at most its number of distinct objects minus one:
    with more clusters than distinct objects, identical objects would be split between identical
    clusters and the Fuzzy Silhouette, which weights each object by the gap between its two
    largest memberships, would ignore them."""
    cs = c_range(d.shape[0])
    return range(cs.start, min(cs.stop, distinct_count(d)))


def purity(labels: Sequence[int], truth: Sequence[Any]) -> float:
    """Share of items whose cluster's most common true label is their own."""
    labels, truth = list(labels), list(truth)
    total = 0
    for c in set(labels):
        members = [t for lab, t in zip(labels, truth) if lab == c]
        total += max(members.count(t) for t in set(members))
    return total / len(labels)


SearchProgress = Callable[[str, int], Callable[[], None]]  # (label, runs) -> called after each run


def organise(
    setplays: Sequence[Setplay],
    config: OrganiseConfig | None = None,
    progress: Callable[[str], None] | None = None,
    searches: SearchProgress | None = None,
) -> SetplayClustering:
    """The two-level clustering of ``setplays`` (see the module docs).

    ``progress`` receives a line of text after each level. ``searches(label, runs)``, if given,
    is called as each search over C starts (the level-1 search, then one per level-1 cluster)
    with the number of NERFCM runs it makes, and returns what to call after each run: the
    ``soccerzoo setplays cluster`` command draws a progress bar with it."""
    config = config or OrganiseConfig()
    setplays = list(setplays)
    n = len(setplays)
    if n < 3:
        raise ValueError(f"organising needs at least 3 set plays, got {n}")
    say = progress or (lambda _: None)
    started = time.perf_counter()
    search = dict(restarts=config.restarts, m=config.m, seed=config.seed, alpha=config.alpha, tol=config.tol,
                  max_iter=config.max_iter)  # fmt: skip
    d1 = level1_matrix(setplays, config.distances)
    if len(search_range(d1)) == 0:
        raise ValueError(
            f"organising needs at least 3 distinct set plays at the level-1 features, got {distinct_count(d1)} "
            f"distinct among {n}"
        )
    cs1 = search_range(d1)
    level1 = search_clusters(d1, cs1, **search, on_run=_runs(searches, f"level 1, C in {cs1[0]}..{cs1[-1]}",
                                                            len(cs1) * config.restarts))  # fmt: skip
    say(f"level 1: C(1) = {level1.best_c} (fuzzy silhouette {float(np.nanmax(level1.fs)):.3f}) of C in "
        f"{level1.c_values[0]}..{level1.c_values[-1]}")  # fmt: skip
    labels1 = level1.labels
    final = np.zeros(n, dtype=int)
    level2 = []
    offset = 0
    for c1 in range(level1.best_c):
        members = np.flatnonzero(labels1 == c1)
        if members.size == 0:  # an argmax cluster with no members: no ids for it
            level2.append({"cluster": c1, "members": [], "c_values": [], "silhouette": [], "c_best": 0,
                           "best_silhouette": None, "labels": []})  # fmt: skip
            continue
        d2 = level2_matrix([setplays[i] for i in members], config.distances)
        cs = search_range(d2)
        if len(cs) == 0:
            labels2, c_best, curve, best_fs = np.zeros(members.size, dtype=int), 1, ([], []), None
        else:
            label = f"level 2, cluster {c1 + 1} of {level1.best_c}"
            found = search_clusters(d2, cs, **search, on_run=_runs(searches, label, len(cs) * config.restarts))
            labels2 = found.labels
            # argmax labels may skip an id: renumber the ones used, in order
            used = sorted(set(int(v) for v in labels2))
            labels2 = np.asarray([used.index(int(v)) for v in labels2])
            c_best, curve, best_fs = len(used), (list(found.c_values), _listed(found.fs)), float(np.nanmax(found.fs))
        final[members] = offset + labels2
        level2.append({
            "cluster": c1,
            "members": members.tolist(),
            "c_values": curve[0],
            "silhouette": curve[1],
            "c_best": int(c_best),
            "best_silhouette": best_fs,
            "labels": labels2.tolist(),
        })  # fmt: skip
        offset += c_best
    say(f"level 2: C* = {offset} clusters in all")
    agreement = None
    truth = [sp.idea for sp in setplays]
    if all(truth):
        agreement = {
            "labels": "idea",
            "adjusted_rand_index": adjusted_rand_index(final, truth),
            "purity": purity(final, truth),
            "level1_adjusted_rand_index": adjusted_rand_index(labels1, truth),
            "level1_purity": purity(labels1, truth),
            "num_labels": len(set(truth)),
        }
    parameters = config.as_dict()
    parameters["n"] = n
    level1_doc = {
        "c_values": list(level1.c_values),
        "silhouette": _listed(level1.fs),
        "all_silhouettes": [_listed(row) for row in level1.fs_all],
        "c_best": int(level1.best_c),
        "labels": labels1.tolist(),
        "memberships": np.round(level1.u, 6).tolist(),
    }
    clustering = SetplayClustering(setplays, final.tolist(), int(offset), level1_doc, level2, agreement, parameters)
    clustering.elapsed_s = time.perf_counter() - started  # reported, not saved: the artefact is reproducible
    return clustering


def _runs(searches: SearchProgress | None, label: str, runs: int) -> Callable[[], None] | None:
    """The per-run callback of one search (``None`` without ``searches``)."""
    return None if searches is None else searches(label, runs)


def _listed(values: np.ndarray) -> list[float | None]:
    """Silhouettes for JSON: NaN (no run of that C gave C non-empty clusters) as null."""
    return [None if np.isnan(v) else float(v) for v in values]


def _level1_results(clustering: SetplayClustering) -> dict[str, Any]:
    """The clustering's level-1 results; ``ValueError`` naming those it lacks (a hand-made
    clustering, or a file that left them out, may have none)."""
    l1 = clustering.level1
    missing = [key for key in _LEVEL1_RESULTS if key not in l1]
    if missing:
        raise ValueError(f"the clustering has no level-1 {', '.join(missing)} (organise writes them)")
    if not l1["c_values"]:
        raise ValueError("the clustering's level 1 searched no number of clusters (c_values is empty)")
    return l1


_LEVEL1_RESULTS = ("c_values", "silhouette", "c_best", "labels")
_AGREEMENT_FIGURES = ("num_labels", "adjusted_rand_index", "purity", "level1_adjusted_rand_index", "level1_purity")


def summary(clustering: SetplayClustering) -> str:
    """The figures ``soccerzoo setplays cluster`` prints; ``ValueError`` if the clustering
    lacks the level-1 results."""
    l1 = _level1_results(clustering)
    curve = [v for v in l1["silhouette"] if v is not None]
    best = f"{max(curve):.3f}" if curve else "n/a"  # n/a: no run of any C gave C clusters
    restarts = clustering.parameters.get("restarts")
    lines = [
        f"set plays: {len(clustering.setplays)}",
        f"level 1: C(1) = {l1['c_best']}, fuzzy silhouette {best} "
        f"(C searched {l1['c_values'][0]}..{l1['c_values'][-1]}, {restarts} restarts each)",
        "level 2: " + ", ".join(f"{g['cluster']}: {g['c_best']}" for g in clustering.level2 if g["c_best"]),
        f"C* = {clustering.num_clusters}",
    ]
    a = clustering.agreement
    if a and all(a.get(key) is not None for key in _AGREEMENT_FIGURES):
        lines.append(
            f"agreement with the {a['num_labels']} play ideas: adjusted Rand index {a['adjusted_rand_index']:.3f}, "
            f"purity {a['purity']:.3f} (level 1: {a['level1_adjusted_rand_index']:.3f}, {a['level1_purity']:.3f})"
        )
    if clustering.elapsed_s is not None:
        lines.append(f"time: {clustering.elapsed_s:.1f} s")
    return "\n".join(lines)


def _csv(rows: list[list[Any]]) -> str:
    out = io.StringIO()
    csv.writer(out, lineterminator="\n").writerows(rows)
    return out.getvalue()


def write_figures(clustering: SetplayClustering, folder: str | os.PathLike) -> list[Path]:
    """The seed's Figures 4 (level-1 silhouette curve, cluster sizes) and 5 (level-2 cluster
    counts, best silhouettes) as CSV data, and as PNG when matplotlib is installed. Returns the
    files written; ``ValueError`` if the clustering lacks the level-1 results."""
    folder = Path(folder)
    l1, l2 = _level1_results(clustering), clustering.level2
    counts = np.bincount(np.asarray(l1["labels"], dtype=np.int64), minlength=l1["c_best"])
    sizes = counts[: l1["c_best"]].tolist()
    data = {
        "figure4a_level1_silhouette.csv": [["C1", "fuzzy_silhouette"]]
        + [[c, "" if f is None else f] for c, f in zip(l1["c_values"], l1["silhouette"])],
        "figure4b_level1_sizes.csv": [["cluster", "set_plays"]] + [[c + 1, s] for c, s in enumerate(sizes)],
        "figure5a_level2_clusters.csv": [["cluster", "C2"]] + [[g["cluster"] + 1, g["c_best"]] for g in l2],
        "figure5b_level2_silhouette.csv": [["cluster", "best_fuzzy_silhouette", "C2_values", "silhouettes"]]
        + [[g["cluster"] + 1, g["best_silhouette"], " ".join(map(str, g["c_values"])),
            " ".join("nan" if v is None else f"{v:.6f}" for v in g["silhouette"])] for g in l2],
    }  # fmt: skip
    written = []
    for name, rows in data.items():
        atomic_write_text(folder / name, _csv(rows))
        written.append(folder / name)
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return written
    figures = [
        ("figure4a_level1_silhouette.png", "Level 1: fuzzy silhouette per C(1)", "C(1)", "fuzzy silhouette",
         l1["c_values"], l1["silhouette"], "line"),
        ("figure4b_level1_sizes.png", f"Level 1: set plays per cluster (C(1) = {l1['c_best']})", "cluster",
         "set plays", list(range(1, len(sizes) + 1)), sizes, "bar"),
        ("figure5a_level2_clusters.png", f"Level 2: C(2) per level-1 cluster (C* = {clustering.num_clusters})",
         "level-1 cluster", "C(2)", [g["cluster"] + 1 for g in l2], [g["c_best"] for g in l2], "bar"),
        ("figure5b_level2_silhouette.png", "Level 2: best fuzzy silhouette per level-1 cluster", "level-1 cluster",
         "fuzzy silhouette", [g["cluster"] + 1 for g in l2], [g["best_silhouette"] or 0.0 for g in l2], "bar"),
    ]  # fmt: skip
    for name, title, xlabel, ylabel, xs, ys, kind in figures:
        fig, ax = plt.subplots(figsize=(6.4, 3.6), dpi=100)
        if kind == "line":
            ys = [np.nan if v is None else v for v in ys]  # a C with no valid run leaves a gap
            ax.plot(xs, ys, marker="o", markersize=3)
            if not np.all(np.isnan(ys)):  # mark the best C, where there is one
                best = int(np.nanargmax(ys))
                ax.plot([xs[best]], [ys[best]], marker="o", color="crimson")
        else:
            ax.bar(xs, ys)
        ax.set_title(title)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        buffer = io.BytesIO()
        fig.savefig(buffer, format="png", metadata={"Software": None})  # no timestamp: the same bytes each run
        plt.close(fig)
        atomic_write_bytes(folder / name, buffer.getvalue())
        written.append(folder / name)
    return written
