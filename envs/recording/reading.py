"""Reading SoccerZoo recordings back with rerun's own loader (``rerun.chunk.RrdReader``).

:func:`read_recording` lists the episodes of an ``.rrd`` file (one rerun recording each) with
their entities, how many rows each has and how many frames the field was drawn in;
:func:`ball_positions` collects the ball's positions of every episode for heat maps, turned
so that the home team (blue, left, the attackers) attacks to the right. Both refuse, with an
error naming the file, what is not a regular file and a file that is damaged (see
:func:`open_recording`).
"""

from __future__ import annotations

import json
import os
import stat
import struct
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..engine.geometry import Pitch
from ..engine.validation import excerpt
from .recorder import TIMELINE, import_rerun
from .scenes import ENTITIES

__all__ = ["EpisodeRecording", "read_recording", "ball_positions", "open_recording", "refuse_special_file"]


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
    """A ``rerun.chunk.RrdReader`` of ``path``, or a clear error naming the file.

    Raises:
        FileNotFoundError: nothing is at ``path``.
        IsADirectoryError: it is a folder.
        ValueError: it is not a regular file (a FIFO, a device, a socket: reading one could
            block for ever), rerun cannot read it, it was cut short (truncated: it ends inside
            a message or lost its footer) or it holds no recording.

    A file cut exactly between two messages before its footer cannot be told from a stream
    that never had one (what a viewer's ``--save`` writes): it reads as the messages it kept,
    and rerun warns that it has no footer.
    """
    p = Path(path)
    with _open_regular(p) as f:
        _check_complete(f, p)
    import_rerun()
    from rerun.chunk import RrdReader

    try:
        reader = RrdReader(p)
        recordings = reader.recordings()
    except (RuntimeError, ValueError, OSError) as err:
        raise ValueError(f"{str(p)!r} is not a readable rerun recording (.rrd): {err}") from None
    if not recordings:
        raise ValueError(f"{str(p)!r} is damaged or empty: it holds no recording (an .rrd cut short?)")
    return reader


def _open_regular(p: Path) -> Any:
    """``p`` opened for reading if it is a regular file (``O_NONBLOCK``: opening a FIFO must not
    wait for a writer), else the error :func:`open_recording` documents."""
    try:
        fd = os.open(p, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except FileNotFoundError:
        raise FileNotFoundError(f"no recording at {str(p)!r}") from None
    except IsADirectoryError:
        raise IsADirectoryError(f"{str(p)!r} is a folder, not a recording (.rrd)") from None
    except ValueError as err:  # a NUL byte in the path
        raise ValueError(f"{excerpt(str(p))} is not a usable path: {err}") from None
    mode = os.fstat(fd).st_mode
    if stat.S_ISDIR(mode):  # Windows opens folders
        os.close(fd)
        raise IsADirectoryError(f"{str(p)!r} is a folder, not a recording (.rrd)")
    if not stat.S_ISREG(mode):
        os.close(fd)
        raise ValueError(f"{str(p)!r} is not a regular file ({_file_kind(mode)}), not a recording (.rrd)")
    return os.fdopen(fd, "rb")


def refuse_special_file(path: str | os.PathLike[str], what: str) -> None:
    """``ValueError`` (``IsADirectoryError`` for a folder) naming ``path`` if something other than
    a regular file is there: a FIFO, a device or a socket would block or never end when read.
    Nothing there, or a regular file, passes: the reader says what it finds."""
    try:
        mode = os.stat(path).st_mode
    except (OSError, ValueError):
        return
    if stat.S_ISDIR(mode):
        raise IsADirectoryError(f"{what} {str(path)!r} is a folder, not a file")
    if not stat.S_ISREG(mode):
        raise ValueError(f"{what} {str(path)!r} is not a regular file ({_file_kind(mode)})")


def _file_kind(mode: int) -> str:
    kinds = ((stat.S_ISFIFO, "a FIFO"), (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
             (stat.S_ISSOCK, "a socket"))  # fmt: skip
    return next((name for test, name in kinds if test(mode)), "not a plain file")


# The framing of an rrd stream (rerun 0.41, re_log_encoding): a 12-byte header (b"RRF2", version,
# encoding options), then messages, each a 16-byte header (kind, payload length: little-endian
# u64) and its payload. The End message carries the footer's manifest and is followed by a
# 32-byte stream footer ending in b"RRF2FOOT" and its version. Files can hold streams one after
# another. rerun's reader stops silently at a message header cut in two (a file cut at 16 bytes
# reads as a valid file with no recording), so the framing is checked here first.
STREAM_MAGIC = b"RRF2"
STREAM_HEADER_BYTES = 12
MESSAGE_HEADER_BYTES = 16
END_MESSAGE = 0
STREAM_FOOTER_BYTES = 32
STREAM_FOOTER_MAGIC = b"RRF2FOOT"


def _check_complete(f: Any, p: Path) -> None:
    """``ValueError`` if the rrd stream(s) in ``f`` end inside a message or a footer (a file cut
    short). A file that does not start like an rrd stream is left to rerun's reader to refuse."""
    size = os.fstat(f.fileno()).st_size
    pos = 0
    while pos < size:
        f.seek(pos)
        if f.read(len(STREAM_MAGIC)) != STREAM_MAGIC:
            if pos == 0:
                return  # not an rrd stream at all: rerun says what it is not
            raise ValueError(f"{str(p)!r} is damaged: bytes after its end at byte {pos} are not a recording")
        pos = _skip_messages(f, p, pos + STREAM_HEADER_BYTES, size)


def _skip_messages(f: Any, p: Path, pos: int, size: int) -> int:
    """The position after the messages (and footer) of the stream whose messages start at ``pos``."""
    while pos < size:
        f.seek(pos)
        header = f.read(MESSAGE_HEADER_BYTES)
        if len(header) < MESSAGE_HEADER_BYTES:
            raise _truncated(p, size, f"inside the header of a message at byte {pos}")
        kind, length = struct.unpack("<QQ", header)
        end = pos + MESSAGE_HEADER_BYTES + length
        if end > size:
            raise _truncated(p, size, f"inside a message of {length} bytes at byte {pos}")
        pos = end
        if kind == END_MESSAGE:
            f.seek(pos)
            footer = f.read(STREAM_FOOTER_BYTES)
            if len(footer) == STREAM_FOOTER_BYTES and footer[20:28] == STREAM_FOOTER_MAGIC:
                return pos + STREAM_FOOTER_BYTES
            if length:  # a manifest is always followed by its footer
                raise _truncated(p, size, f"inside the footer at byte {pos}")
            return pos
    return pos  # a stream without an End message (a viewer's --save): ends where its last message does


def _truncated(p: Path, size: int, where: str) -> ValueError:
    return ValueError(f"{str(p)!r} is damaged: it was cut short (truncated; {size} bytes, ending {where})")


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
