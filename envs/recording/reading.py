"""Reading SoccerZoo recordings back with rerun's own loader (``rerun.chunk.RrdReader``).

:func:`read_recording` lists the episodes of an ``.rrd`` file (one rerun recording each) with
their entities, how many rows each has and how many frames the field was drawn in;
:func:`ball_positions` collects the ball's positions of every episode for heat maps, turned
so that the home team (blue, left, the attackers) attacks to the right.
"""

from __future__ import annotations

import json
import os
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..core.geometry import Pitch
from .recorder import TIMELINE, import_rerun
from .scenes import ENTITIES

__all__ = ["EpisodeRecording", "read_recording", "ball_positions", "open_recording"]


@dataclass(frozen=True)
class EpisodeRecording:
    """One episode of a recording file.

    Attributes:
        recording_id: rerun's recording id.
        name: the recording's name (``"<env> episode <i> (seed <s>)"``).
        env: the environment's name (``vsss_v0``, ...).
        pitch: its pitch.
        static: entity paths logged for all times (the pitch, styles, the description).
        rows: rows logged per entity path on the ``sim_time`` timeline.
        frames: time points the field was drawn at (rows of ``field/ball``).
        duration: simulated seconds of the last frame.
    """

    recording_id: str
    name: str | None
    env: str | None
    pitch: Pitch | None
    static: frozenset[str]
    rows: dict[str, int] = field(default_factory=dict)
    frames: int = 0
    duration: float = 0.0


def open_recording(path: str | os.PathLike[str]) -> Any:
    """A ``rerun.chunk.RrdReader`` of ``path``, or a clear error for a missing or foreign file."""
    p = Path(path)
    if not p.exists():
        raise FileNotFoundError(f"no recording at {str(p)!r}")
    if p.is_dir():
        raise IsADirectoryError(f"{str(p)!r} is a folder, not a recording (.rrd)")
    import_rerun()
    from rerun.chunk import RrdReader

    try:
        reader = RrdReader(p)
        reader.recordings()
    except (RuntimeError, ValueError, OSError) as err:
        raise ValueError(f"{str(p)!r} is not a readable rerun recording (.rrd): {err}") from None
    return reader


def _episodes(reader: Any):
    for store in reader.recordings():
        yield store, reader.stream(store=store)


def read_recording(path: str | os.PathLike[str]) -> list[EpisodeRecording]:
    """The episodes of a recording file, in the order they were recorded (by their start time)."""
    reader = open_recording(path)
    out = []
    for store, chunks in _episodes(reader):
        rows: Counter[str] = Counter()
        static: set[str] = set()
        name = env = pitch = None
        start = 0
        times: set[int] = set()
        for chunk in chunks:
            entity = chunk.entity_path.lstrip("/")
            if chunk.is_static:
                static.add(entity)
                batch = chunk.to_record_batch()
                if entity == "__properties":
                    name = _first_text(batch, "RecordingInfo:name") or name
                    start = _first_text(batch, "RecordingInfo:start_time") or start
                elif entity == ENTITIES["info"]:
                    info = json.loads(_first_text(batch, "TextDocument:text") or "{}")
                    env = info.get("env")
                    pitch = Pitch(**info["pitch"]) if "pitch" in info else None
                continue
            rows[entity] += chunk.num_rows
            if entity == ENTITIES["ball"]:
                times.update(_times(chunk.to_record_batch()).tolist())
        duration = max(times) / 1e9 if times else 0.0
        episode = EpisodeRecording(store.recording_id, name, env, pitch, frozenset(static), dict(rows),
                                   len(times), duration)  # fmt: skip
        out.append((start, episode))
    out.sort(key=lambda item: item[0])  # a merged file lists its recordings in any order
    return [episode for _, episode in out]


def ball_positions(path: str | os.PathLike[str]) -> tuple[np.ndarray, Pitch | None]:
    """``(positions (n, 2), pitch)``: the ball at every frame of every episode, in the frame in
    which the home team attacks +x (the second half of a match is turned back)."""
    reader = open_recording(path)
    samples, pitch = [], None
    for _store, chunks in _episodes(reader):
        ball_t, ball_xy, attack_t, attack_v = [], [], [], []
        for chunk in chunks:
            entity = chunk.entity_path.lstrip("/")
            if chunk.is_static:
                if entity == ENTITIES["info"] and pitch is None:
                    info = json.loads(_first_text(chunk.to_record_batch(), "TextDocument:text") or "{}")
                    pitch = Pitch(**info["pitch"]) if "pitch" in info else None
                continue
            if entity == ENTITIES["ball"]:
                batch = chunk.to_record_batch()
                ball_t.append(_times(batch))
                ball_xy.append(_points(batch, "Points3D:positions")[:, :2])
            elif entity == ENTITIES["attack"]:
                batch = chunk.to_record_batch()
                attack_t.append(_times(batch))
                attack_v.append(_scalars(batch))
        if not ball_t:
            continue
        t, xy = np.concatenate(ball_t), np.concatenate(ball_xy)
        order = np.argsort(t, kind="stable")
        t, xy = t[order], xy[order]
        if attack_t:
            at, av = np.concatenate(attack_t), np.concatenate(attack_v)
            o = np.argsort(at, kind="stable")
            at, av = at[o], av[o]
            idx = np.searchsorted(at, t, side="right") - 1
            sign = np.where(idx >= 0, av[np.clip(idx, 0, None)], 1.0)
            xy = xy * sign[:, None]
        samples.append(xy)
    positions = np.concatenate(samples) if samples else np.zeros((0, 2))
    return positions.astype(np.float64), pitch


def _column(batch: Any, name: str) -> Any:
    names = batch.schema.names
    return batch.column(names.index(name)) if name in names else None


def _first_text(batch: Any, name: str) -> str | None:
    col = _column(batch, name)
    if col is None:
        return None
    for row in col.to_pylist():
        if row:
            return row[0] if isinstance(row, list) else row
    return None


def _times(batch: Any) -> np.ndarray:
    import pyarrow as pa

    col = _column(batch, TIMELINE)
    return np.asarray(col.cast(pa.int64()).to_numpy(zero_copy_only=False), dtype=np.int64)


def _points(batch: Any, name: str) -> np.ndarray:
    col = _column(batch, name)
    values = col.flatten().flatten().to_numpy(zero_copy_only=False)  # rows -> points -> coordinates
    return np.asarray(values, dtype=np.float64).reshape(-1, 3)


def _scalars(batch: Any) -> np.ndarray:
    col = _column(batch, "Scalars:scalars")
    return np.asarray(col.flatten().to_numpy(zero_copy_only=False), dtype=np.float64)
