"""The clustering artefact: an organised set-play library, as the environment loads it.

``soccerzoo setplays cluster DIR --out FILE`` writes it; ``full_match_v0.parallel_env(
control="setplay", setplays=FILE)`` reads it. It is one JSON file holding the set plays
themselves (so it is self-contained), the final cluster of each (``0 .. C* - 1``, the
selector's actions), the two levels' results and the run's parameters::

    {"format": "soccerzoo-setplay-clusters", "version": 1,
     "num_clusters": 35,                       # C*
     "clusters": [3, 17, ...],                 # final cluster of each set play
     "level1": {"c_values": [9, ...], "silhouette": [0.41, ...],   # best FS per C (Figure 4a)
                "all_silhouettes": [[...10 restarts...], ...],
                "c_best": 10, "labels": [...], "memberships": [[...], ...]},   # (C, n)
     "level2": [{"cluster": 0, "members": [...], "c_values": [...], "silhouette": [...],
                 "c_best": 3, "best_silhouette": 0.52, "labels": [...]}, ...], # Figure 5
     "agreement": {"adjusted_rand_index": 0.83, "labels": "idea"},  # or null
     "parameters": {...}, "setplays": [ {set-play objects as in files.py}, ... ]}

A final cluster id is ``offset of the level-1 cluster + level-2 label``: level-1 clusters in
order, each contributing its ``c_best`` ids.

Reading checks every count, size and index against the file's own contents before anything is
built from it: at most :data:`MAX_BYTES` (64 MiB) and :data:`~.files.MAX_SETPLAYS` (10 000)
set plays; ``clusters`` one id per set play, ``num_clusters`` at most the number of set plays
(every cluster holds one), every id in ``0 .. num_clusters - 1`` used; in ``level1`` (any of its
keys may be left out) ``c_best`` and every searched C at most the number of set plays,
``labels`` one per set play below ``c_best``, ``memberships`` a ``(c_best, n)`` matrix in
``[0, 1]``, silhouettes in ``[-1, 1]`` or ``null``; ``level2`` one entry per level-1 cluster
(at most ``c_best``) whose members are distinct set plays, with one label each below its
``c_best``, agreeing with ``clusters`` (the ids above), the ``c_best`` summing to
``num_clusters``; ``agreement`` and ``parameters`` plain JSON (``parameters.n`` the number of
set plays). Numbers are finite (no NaN, Infinity or ``1e400``), strings short and free of
control characters, nesting at most :data:`~.files.MAX_DEPTH` levels. Any problem is a
:class:`~.language.SetplayError` naming the file and the place (``level2[3].members[0]``).
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ...engine.atomic import atomic_write_text
from ...engine.validation import excerpt
from .files import (
    MAX_SETPLAYS,
    _clip,
    _int,
    _is_folder,
    _join,
    _list,
    _num,
    _obj,
    _parse_json,
    _read_text,
    _resourced,
    _show,
    _str,
    setplay_from_dict,
    setplay_to_dict,
)
from .language import Setplay, SetplayError

__all__ = ["SetplayClustering", "load_clustering", "save_clustering", "DEFAULT_CLUSTERING", "FORMAT"]

FORMAT = "soccerzoo-setplay-clusters"
MAX_BYTES = 64 * 1024 * 1024  # a clustering of MAX_SETPLAYS set plays takes about 40 MB
_MAX_RESTARTS = 1000  # OrganiseConfig's limit: the runs of one C in level1.all_silhouettes
# the shipped artefact: the generated default dataset (n = 382, seed 0), organised
DEFAULT_CLUSTERING = Path(__file__).with_name("data") / "default_clusters.json"


@dataclass
class SetplayClustering:
    """An organised library (see the module docs)."""

    setplays: list[Setplay]
    clusters: list[int]  # final cluster of each set play, 0 .. num_clusters - 1
    num_clusters: int
    level1: dict[str, Any] = field(default_factory=dict)
    level2: list[dict[str, Any]] = field(default_factory=list)
    agreement: dict[str, Any] | None = None
    parameters: dict[str, Any] = field(default_factory=dict)
    elapsed_s: float | None = field(default=None, compare=False)  # how long organising took (not saved)

    def __post_init__(self) -> None:
        self.clusters = check_cluster_ids(self.clusters, self.num_clusters, len(self.setplays))

    def __repr__(self) -> str:
        # short: error messages (Gymnasium's among them) quote arguments' reprs, and the
        # dataclass repr would hold the whole library
        return f"SetplayClustering({len(self.setplays)} set plays in {self.num_clusters} clusters)"

    def members(self, cluster: int) -> list[int]:
        """Library indices of the set plays in ``cluster``."""
        return [i for i, c in enumerate(self.clusters) if c == cluster]

    def all_members(self) -> list[list[int]]:
        """``members(c)`` of every cluster ``c`` in order, in one pass over the set plays."""
        groups: list[list[int]] = [[] for _ in range(self.num_clusters)]
        for i, c in enumerate(self.clusters):
            groups[c].append(i)
        return groups


def check_cluster_ids(clusters: Any, num_clusters: Any, n: int) -> list[int]:
    """``clusters`` as a list of ints if it gives each of ``n`` set plays a cluster id in
    ``0 .. num_clusters - 1`` and uses every id; else ``ValueError``. ``num_clusters`` is checked
    against ``n`` (every cluster holds a set play) before anything of its size is built."""
    listed = isinstance(clusters, Sequence) and not isinstance(clusters, (str, bytes))
    if not listed and not (isinstance(clusters, np.ndarray) and clusters.ndim == 1):
        raise ValueError(f"clusters must be a list of cluster ids, got {excerpt(clusters)}")
    if len(clusters) != n:
        raise ValueError(f"{len(clusters)} cluster labels for {n} set plays")
    if isinstance(num_clusters, bool) or not isinstance(num_clusters, (int, np.integer)) or num_clusters < 1:
        raise ValueError(f"num_clusters must be a positive integer, got {excerpt(num_clusters)}")
    if num_clusters > n:
        message = f"num_clusters is {excerpt(num_clusters)}, more than the {n} set plays (each cluster holds one)"
        raise ValueError(message)
    for i, c in enumerate(clusters):
        if isinstance(c, bool) or not isinstance(c, (int, np.integer)) or not 0 <= c < num_clusters:
            raise ValueError(f"clusters[{i}] = {excerpt(c)} is not a cluster id in 0..{num_clusters - 1}")
    ids = [int(c) for c in clusters]
    empty = sorted(set(range(int(num_clusters))) - set(ids))
    if empty:
        raise ValueError(f"clusters {excerpt(empty)} have no set plays")
    return ids


def save_clustering(clustering: SetplayClustering, path: str | os.PathLike) -> None:
    """Write the artefact atomically."""
    doc = {
        "format": FORMAT,
        "version": 1,
        "num_clusters": clustering.num_clusters,
        "clusters": clustering.clusters,
        "level1": clustering.level1,
        "level2": clustering.level2,
        "agreement": clustering.agreement,
        "parameters": clustering.parameters,
        "setplays": [setplay_to_dict(sp) for sp in clustering.setplays],
    }
    atomic_write_text(path, json.dumps(doc, indent=None, separators=(",", ":"), allow_nan=False) + "\n")


def load_clustering(path: str | os.PathLike | None = None) -> SetplayClustering:
    """Read an artefact (``None``: the shipped default); :class:`SetplayError` naming the file
    and the place when it is malformed or inconsistent (the checks are in the module docs),
    ``TypeError`` when ``path`` is not a path."""
    if path is not None and not isinstance(path, (str, os.PathLike)):
        raise TypeError(f"a clustering file is a path (str or os.PathLike), got {excerpt(path)}")
    path = Path(DEFAULT_CLUSTERING if path is None else path)
    source = str(path)
    if _is_folder(path):
        raise SetplayError("", "not a file (a clustering is one JSON file)", source)
    doc = _parse_json(_read_text(path, MAX_BYTES), source, limit=MAX_BYTES)
    try:
        return _clustering(doc)
    except SetplayError as err:
        raise _resourced(err, source) from None


# -- reading: every count and index checked against the document's own contents ----------------------
_TOP_REQUIRED = ("format", "version", "num_clusters", "clusters", "setplays")
_TOP_OPTIONAL = ("level1", "level2", "agreement", "parameters")
_LEVEL1_KEYS = ("c_values", "silhouette", "all_silhouettes", "c_best", "labels", "memberships")
_LEVEL2_KEYS = ("cluster", "members", "c_values", "silhouette", "c_best", "best_silhouette", "labels")
_AGREEMENT_KEYS = ("labels", "adjusted_rand_index", "purity", "level1_adjusted_rand_index", "level1_purity",
                   "num_labels")  # fmt: skip


def _clustering(doc: Any) -> SetplayClustering:
    """The clustering a parsed document describes, checked (:class:`SetplayError` naming the place)."""
    if not isinstance(doc, Mapping) or doc.get("format") != FORMAT:
        raise SetplayError("format", f"not a set-play clustering (format must be {FORMAT!r})")
    version = doc.get("version")
    if isinstance(version, bool) or not isinstance(version, int) or version != 1:
        raise SetplayError("version", f"unsupported version {_show(version)} (this SoccerZoo reads 1)")
    _obj("", doc, _TOP_REQUIRED, _TOP_OPTIONAL, "a set-play clustering")
    entries = _list("setplays", doc["setplays"], MAX_SETPLAYS, "set plays")
    n = len(entries)
    if not isinstance(doc["clusters"], list):
        raise SetplayError("clusters", f"must be a list of cluster ids, got {_show(doc['clusters'])}")
    if isinstance(doc["num_clusters"], bool) or not isinstance(doc["num_clusters"], int):
        raise SetplayError("num_clusters", f"must be an integer, got {_show(doc['num_clusters'])}")
    try:  # before the set plays are read: cheap, and it bounds num_clusters by n
        clusters = check_cluster_ids(doc["clusters"], doc["num_clusters"], n)
    except ValueError as err:
        raise SetplayError("", str(err)) from None
    setplays = [_entry(i, d) for i, d in enumerate(entries)]
    given = lambda key, empty: empty if doc.get(key) is None else doc[key]  # absent or null: empty
    level1 = _level1(given("level1", {}), n)
    level2 = _level2(given("level2", []), n, level1.get("c_best", n), clusters, doc["num_clusters"])
    agreement = None if doc.get("agreement") is None else _agreement(doc["agreement"], n)
    parameters = _parameters(given("parameters", {}), n)
    return SetplayClustering(setplays, clusters, doc["num_clusters"], level1, level2, agreement, parameters)


def _entry(i: int, value: Any) -> Setplay:
    try:
        return setplay_from_dict(value)
    except SetplayError as err:
        raise _resourced(err, None, f"setplays[{i}]") from None


def _count(where: str, value: Any, low: int, high: int) -> int:
    """An integer in ``low .. high``."""
    value = _int(where, value)
    if not low <= value <= high:
        raise SetplayError(where, f"must be an integer in {low}..{high}, got {_show(value)}")
    return value


def _ids(where: str, value: Any, size: int | None, high: int) -> list[int]:
    """A list of integers in ``0 .. high - 1``, of exactly ``size`` items (``None``: at most ``high``)."""
    items = _list(where, value, high if size is None else size, "integers")
    if size is not None and len(items) != size:
        raise SetplayError(where, f"has {len(items)} items where {size} are needed")
    return [_count(f"{where}[{i}]", v, 0, high - 1) for i, v in enumerate(items)]


def _counts(where: str, value: Any, n: int) -> list[int]:
    """A list of at most ``n`` numbers of clusters, each in ``1 .. n``."""
    items = _list(where, value, n, "integers")
    return [_count(f"{where}[{i}]", c, 1, n) for i, c in enumerate(items)]


def _score(where: str, value: Any, low: float, high: float, null: bool = True) -> float | None:
    """A finite number in ``[low, high]``, or ``None`` (JSON null) where ``null``."""
    if value is None and null:
        return None
    value = _num(where, value)
    if not low <= value <= high:
        allowed = f"[{low:g}, {high:g}]" + (" or null" if null else "")
        raise SetplayError(where, f"must be a number in {allowed}, got {_show(value)}")
    return value


def _scores(where: str, value: Any, size: int, low: float = -1.0, high: float = 1.0) -> list[float | None]:
    """A list of at most ``size`` scores."""
    items = _list(where, value, size, "numbers")
    return [_score(f"{where}[{i}]", v, low, high) for i, v in enumerate(items)]


def _same_length(where: str, a: Sequence, b: Sequence, other: str) -> None:
    if len(a) != len(b):
        raise SetplayError(where, f"has {len(a)} items, but {other} has {len(b)}")


def _level1(value: Any, n: int) -> dict[str, Any]:
    d = _obj("level1", value, (), _LEVEL1_KEYS, "the level-1 results")
    out: dict[str, Any] = {}
    if "c_best" in d:
        out["c_best"] = _count("level1.c_best", d["c_best"], 1, n)
    if "c_values" in d:
        out["c_values"] = _counts("level1.c_values", d["c_values"], n)
    for key in ("silhouette", "all_silhouettes"):
        if key in d:
            w = f"level1.{key}"
            if key == "silhouette":
                out[key] = _scores(w, d[key], n)
            else:
                rows = _list(w, d[key], n, "lists of silhouettes")
                out[key] = [_scores(f"{w}[{i}]", r, _MAX_RESTARTS) for i, r in enumerate(rows)]
            if "c_values" in out:
                _same_length(w, out[key], out["c_values"], "level1.c_values")
    c_best = out.get("c_best", n)
    if "labels" in d:
        out["labels"] = _ids("level1.labels", d["labels"], n, c_best)
    if "memberships" in d:
        if "c_best" not in out:
            raise SetplayError("level1.memberships", "needs level1.c_best (its number of rows)")
        out["memberships"] = _matrix("level1.memberships", d["memberships"], c_best, n)
    return {key: out[key] for key in d}  # the file's key order


def _matrix(where: str, value: Any, rows: int, columns: int) -> list[list[float]]:
    """A ``(rows, columns)`` list of lists of numbers in [0, 1], each length checked before it is read."""
    items = _list(where, value, rows, "rows")
    if len(items) != rows:
        raise SetplayError(where, f"has {len(items)} rows where {rows} (c_best) are needed")
    out = []
    for i, row in enumerate(items):
        w = f"{where}[{i}]"
        row = _list(w, row, columns, "memberships")
        if len(row) != columns:
            raise SetplayError(w, f"has {len(row)} items where {columns} (one per set play) are needed")
        out.append([_score(f"{w}[{j}]", v, 0.0, 1.0, null=False) for j, v in enumerate(row)])
    return out


def _level2(value: Any, n: int, groups: int, clusters: list[int], num_clusters: int) -> list[dict[str, Any]]:
    """The level-2 entries, at most ``groups`` (level-1 clusters); when there are any, their
    labels must give ``clusters`` (offset of the entry + label) and their ``c_best`` sum to
    ``num_clusters``."""
    items = _list("level2", value, groups, "level-2 results")
    out, offset, seen = [], 0, set()
    for k, entry in enumerate(items):
        w = f"level2[{k}]"
        d = _obj(w, entry, _LEVEL2_KEYS, (), "a level-2 result")
        members = _ids(_join(w, "members"), d["members"], None, n)
        if len(set(members)) != len(members) or seen.intersection(members):
            raise SetplayError(_join(w, "members"), "a set play is a member of one level-1 cluster, once")
        seen.update(members)
        c_values = _counts(_join(w, "c_values"), d["c_values"], n)
        silhouette = _scores(_join(w, "silhouette"), d["silhouette"], n)
        _same_length(_join(w, "silhouette"), silhouette, c_values, f"{w}.c_values")
        c_best = _count(_join(w, "c_best"), d["c_best"], 0, len(members))
        labels = _ids(_join(w, "labels"), d["labels"], len(members), max(c_best, 1))
        for i, label in zip(members, labels):
            if clusters[i] != offset + label:
                raise SetplayError(_join(w, "labels"), f"set play {i} is in cluster {clusters[i]} of clusters, "
                                   f"not {offset + label} (offset {offset} + label {label})")  # fmt: skip
        offset += c_best
        out.append({
            "cluster": _count(_join(w, "cluster"), d["cluster"], 0, max(groups - 1, 0)),
            "members": members,
            "c_values": c_values,
            "silhouette": silhouette,
            "c_best": c_best,
            "best_silhouette": _score(_join(w, "best_silhouette"), d["best_silhouette"], -1.0, 1.0),
            "labels": labels,
        })  # fmt: skip
    if items and offset != num_clusters:
        raise SetplayError("level2", f"the level-2 c_best sum to {offset}, not num_clusters = {num_clusters}")
    return out


def _agreement(value: Any, n: int) -> dict[str, Any]:
    d = _obj("agreement", value, (), _AGREEMENT_KEYS, "the agreement with the labels")
    out: dict[str, Any] = {}
    for key in d:
        w = f"agreement.{key}"
        if key == "labels":
            out[key] = _str(w, d[key])
        elif key == "num_labels":
            out[key] = _count(w, d[key], 1, n)
        else:
            low = -1.0 if "rand" in key else 0.0  # the adjusted Rand index may be negative
            out[key] = _score(w, d[key], low, 1.0)
    return out


def _parameters(value: Any, n: int) -> dict[str, Any]:
    if not isinstance(value, Mapping):
        raise SetplayError("parameters", f"must be an object {{...}}, got {_show(value)}")
    out = _plain("parameters", value)
    if "n" in out and (isinstance(out["n"], bool) or out["n"] != n):
        raise SetplayError("parameters.n", f"is {_show(out['n'])}, but the file holds {n} set plays")
    return out


def _plain(where: str, value: Any) -> Any:
    """A JSON value of finite numbers, short strings free of control characters, lists, and
    objects with such keys given once (the parser has already bounded its nesting and refused
    integers of more than 20 digits, which stay :class:`~.files._Invalid` here)."""
    if value is None or isinstance(value, (bool, int)):
        return value
    if isinstance(value, str):
        return _str(where, value, 4096)
    if isinstance(value, list):
        return [_plain(f"{where}[{i}]", v) for i, v in enumerate(value)]
    if isinstance(value, Mapping):
        if getattr(value, "duplicates", ()):
            raise SetplayError(_join(where, _clip(value.duplicates[0])), "key given twice in one object")
        return {_str(f"{where} (a key)", k): _plain(_join(where, k), v) for k, v in value.items()}
    return _num(where, value)  # a float (finite) or what JSON cannot hold (NaN, ...): refused
