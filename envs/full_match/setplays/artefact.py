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
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ...core.atomic import atomic_write_text
from .files import setplay_from_dict, setplay_to_dict
from .language import Setplay, SetplayError

__all__ = ["SetplayClustering", "load_clustering", "save_clustering", "DEFAULT_CLUSTERING", "FORMAT"]

FORMAT = "soccerzoo-setplay-clusters"
MAX_BYTES = 64 * 1024 * 1024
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
        if len(self.clusters) != len(self.setplays):
            raise ValueError(f"{len(self.clusters)} cluster labels for {len(self.setplays)} set plays")
        if isinstance(self.num_clusters, bool) or not isinstance(self.num_clusters, int) or self.num_clusters < 1:
            raise ValueError(f"num_clusters must be a positive integer, got {self.num_clusters!r}")
        for i, c in enumerate(self.clusters):
            if isinstance(c, bool) or not isinstance(c, (int, np.integer)) or not 0 <= c < self.num_clusters:
                raise ValueError(f"clusters[{i}] = {c!r} is not a cluster id in 0..{self.num_clusters - 1}")
        empty = sorted(set(range(self.num_clusters)) - set(int(c) for c in self.clusters))
        if empty:
            raise ValueError(f"clusters {empty} have no set plays")
        self.clusters = [int(c) for c in self.clusters]

    def members(self, cluster: int) -> list[int]:
        """Library indices of the set plays in ``cluster``."""
        return [i for i, c in enumerate(self.clusters) if c == cluster]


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
    and the place when it is malformed."""
    path = Path(DEFAULT_CLUSTERING if path is None else path)
    source = str(path)
    try:
        size = path.stat().st_size
        if not path.is_file():
            raise SetplayError("", "not a file (a clustering is one JSON file)", source)
        if size > MAX_BYTES:
            raise SetplayError("", f"file is {size} bytes, more than the {MAX_BYTES} a clustering may have", source)
        text = path.read_text(encoding="utf-8")
    except OSError as err:
        raise SetplayError("", f"cannot read the clustering file: {err.strerror or err}", source) from None
    except UnicodeDecodeError:
        raise SetplayError("", "not UTF-8 text", source) from None
    try:
        doc = json.loads(text, parse_constant=_no_constant)
    except json.JSONDecodeError as err:
        raise SetplayError("", f"invalid JSON at line {err.lineno} column {err.colno}: {err.msg}", source) from None
    except (RecursionError, ValueError) as err:
        raise SetplayError("", f"not a clustering file: {err}", source) from None
    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        raise SetplayError("format", f"not a set-play clustering (format must be {FORMAT!r})", source)
    version = doc.get("version")
    if isinstance(version, bool) or not isinstance(version, int) or version != 1:
        raise SetplayError("version", f"unsupported version {version!r} (this SoccerZoo reads 1)", source)
    for key, kind, word in (
        ("setplays", list, "a list"),
        ("clusters", list, "a list"),
        ("num_clusters", int, "an integer"),
    ):
        if not isinstance(doc.get(key), kind) or isinstance(doc.get(key), bool):
            raise SetplayError(key, f"must be {word}", source)
    setplays = [setplay_from_dict(d, f"{source}: setplays[{i}]") for i, d in enumerate(doc["setplays"])]
    try:
        return SetplayClustering(
            setplays,
            doc["clusters"],
            doc["num_clusters"],
            doc.get("level1") or {},
            doc.get("level2") or [],
            doc.get("agreement"),
            doc.get("parameters") or {},
        )
    except ValueError as err:
        raise SetplayError("clusters", str(err), source) from None


def _no_constant(name: str) -> None:
    raise ValueError(f"{name} is not a number JSON allows")
