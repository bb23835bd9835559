"""Where recordings go, and how an episode's data is logged: the part of the recording
package that talks to rerun.

:class:`Recorder` owns the outputs (an ``.rrd`` file, a viewer it spawned, a viewer at an
address) and gives every episode its own rerun recording (:class:`EpisodeLog`). An episode
written to a file goes to a part file first; :meth:`Recorder.close` puts the parts together
into the one ``.rrd`` asked for (``rerun rrd merge``, which keeps each episode a recording of
its own) and replaces the target in one rename, so a crash never leaves half a file there.

:class:`EpisodeLog` logs one episode. Per-frame data (bodies, the ball, scalars, trails) is
either logged row by row (``rr.log`` for every frame) or buffered and sent in columns
(``rr.send_columns`` every ``batch_frames`` frames and at the end), which is what keeps a
10-minute match small and fast (see the package docs for the figures).

rerun is imported here, lazily: nothing imports it until a :class:`Recorder` is made.
"""

from __future__ import annotations

import math
import os
import shutil
import subprocess
import sys
import tempfile
import uuid
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["RecordingConfig", "Recorder", "EpisodeLog", "TIMELINE", "import_rerun"]

TIMELINE = "sim_time"  # simulated seconds since the episode started (a rerun duration timeline)
_URL_SCHEMES = ("rerun://", "rerun+http://", "rerun+https://")


def import_rerun() -> Any:
    """The ``rerun`` module, or an ``ImportError`` that says which extra installs it."""
    from ..engine.parallel import import_optional

    return import_optional("rerun", "viz", "recording episodes")


@dataclass(frozen=True)
class RecordingConfig:
    """Where to record and how.

    Attributes:
        path: an ``.rrd`` file to write (headless: needs no display and no network). Missing
            folders are created; an existing file is replaced when the recording is closed.
        spawn: also spawn a rerun viewer (on ``port``) and stream to it (needs a display).
        connect: also stream to a viewer already running at this address
            (``rerun+http://HOST:PORT/proxy``).
        port: the port of a spawned viewer.
        application_id: rerun's application id (the default blueprint belongs to it).
        columnar: buffer per-frame data and send it in columns (``rr.send_columns``);
            ``False`` logs every frame with ``rr.log`` (larger and slower, see the package docs).
        batch_frames: frames buffered per columnar send (a viewer sees data that often).
        trail_seconds: length of the ball's trail (0: no trail).
        trail_every: seconds between two points of the trail (and between two trail updates).
        match_frame_cycles: the full match is drawn every this many 20 ms cycles (2: 25 Hz, the
            league monitor's rate; 1: every cycle, twice the size). The other environments are
            drawn every step (VSSS) or cycle (corner kick).
    """

    path: str | os.PathLike[str] | None = None
    spawn: bool = False
    connect: str | None = None
    port: int = 9876
    application_id: str = "soccerzoo"
    columnar: bool = True
    batch_frames: int = 1000
    trail_seconds: float = 2.0
    trail_every: float = 0.1
    match_frame_cycles: int = 2

    def __post_init__(self) -> None:
        if self.path is None and not self.spawn and self.connect is None:
            raise ValueError("a recording needs somewhere to go: a path to an .rrd file, spawn=True or connect=URL")
        if self.path is not None:
            if not isinstance(self.path, (str, os.PathLike)) or not str(self.path).strip():
                raise ValueError(f"the recording path must be a file name ending in .rrd, got {self.path!r}")
            if Path(self.path).suffix != ".rrd":
                raise ValueError(f"the recording path must end in .rrd (rerun's file format), got {str(self.path)!r}")
        if self.connect is not None and (
            not isinstance(self.connect, str) or not self.connect.startswith(_URL_SCHEMES)
        ):
            raise ValueError(
                "connect must be a rerun viewer address such as rerun+http://127.0.0.1:9876/proxy, "
                f"got {self.connect!r}"
            )
        if isinstance(self.port, bool) or not isinstance(self.port, int) or not 0 < self.port < 65536:
            raise ValueError(f"port must be an integer in [1, 65535], got {self.port!r}")
        if isinstance(self.batch_frames, bool) or not isinstance(self.batch_frames, int) or self.batch_frames < 1:
            raise ValueError(f"batch_frames must be a positive integer, got {self.batch_frames!r}")
        if (
            isinstance(self.match_frame_cycles, bool)
            or not isinstance(self.match_frame_cycles, int)
            or self.match_frame_cycles < 1
        ):
            raise ValueError(f"match_frame_cycles must be a positive integer, got {self.match_frame_cycles!r}")
        for name in ("trail_seconds", "trail_every"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value < 0:
                raise ValueError(f"{name} must be a non-negative number of seconds, got {value!r}")
        if self.trail_seconds > 0 and self.trail_every <= 0:
            raise ValueError("trail_every must be positive when the ball has a trail")
        if not isinstance(self.application_id, str) or not self.application_id:
            raise ValueError(f"application_id must be a non-empty string, got {self.application_id!r}")


class Recorder:
    """The outputs of a recording session; one rerun recording per episode.

    Args:
        config: a :class:`RecordingConfig`, or ``None`` to build one from ``kwargs``.
        **kwargs: the fields of :class:`RecordingConfig` (``path=``, ``spawn=``, ``connect=``, ...).

    Raises:
        ValueError: a path that does not end in ``.rrd``, or names a folder.
        NotADirectoryError: a part of the path is a file.
        PermissionError: the folder cannot be written to.
        RuntimeError: ``spawn=True`` where there is no display, or rerun is disabled
            (``RERUN=off``).

    Use it as a context manager, or call :meth:`close`: that writes the ``.rrd`` file.
    """

    def __init__(self, config: RecordingConfig | None = None, **kwargs: Any):
        if config is None:
            config = RecordingConfig(**kwargs)
        elif kwargs:
            raise TypeError("pass a RecordingConfig or its fields as keywords, not both")
        self.config = config
        self._rr = rr = import_rerun()
        if config.spawn:
            _check_display("spawn a rerun viewer")
        self.path: Path | None = None
        self._parts_dir: Path | None = None
        if config.path is not None:
            self.path, self._parts_dir = _prepare_path(Path(config.path))
        self._viewer_url = config.connect
        if config.spawn:
            rr.spawn(port=config.port, connect=False)
            self._viewer_url = f"rerun+http://127.0.0.1:{config.port}/proxy"
        self._parts: list[Path] = []
        self._current: EpisodeLog | None = None
        self._closed = False
        self.episodes = 0

    @property
    def rerun(self) -> Any:
        """The rerun module."""
        return self._rr

    def episode(self, name: str, blueprint: Any = None) -> EpisodeLog:
        """Start the recording of a new episode (ending the one before, if any)."""
        if self._closed:
            raise RuntimeError("the recorder is closed")
        self.end_episode()
        rr, cfg = self._rr, self.config
        stream = rr.RecordingStream(cfg.application_id, recording_id=uuid.uuid4())
        if not stream.is_enabled():
            raise RuntimeError("rerun is disabled in this process (the RERUN environment variable is off)")
        sinks = []
        if self._parts_dir is not None:
            part = self._parts_dir / f"{len(self._parts):05d}.rrd"
            self._parts.append(part)
            sinks.append(rr.FileSink(str(part)))
        if self._viewer_url is not None:
            sinks.append(rr.GrpcSink(self._viewer_url))
        # the default blueprint goes with the first episode: they all share the application id
        stream.set_sinks(*sinks, default_blueprint=blueprint if self.episodes == 0 else None)
        stream.set_log_time_enabled(False)  # wall-clock times of logging mean nothing in a replay
        stream.set_log_tick_enabled(False)
        stream.send_recording_name(name)
        self._current = EpisodeLog(rr, stream, columnar=cfg.columnar, batch_frames=cfg.batch_frames)
        self.episodes += 1
        return self._current

    def end_episode(self) -> None:
        """Send what the current episode still buffers and close its recording."""
        if self._current is not None:
            self._current.close()
            self._current = None

    def close(self) -> Path | None:
        """End the last episode and write the ``.rrd`` file; returns its path (``None`` without one)."""
        if self._closed:
            return self.path
        self._closed = True
        self.end_episode()
        if self._parts_dir is None:
            return None
        try:
            if not self._parts:
                return None
            if len(self._parts) == 1:
                os.replace(self._parts[0], self.path)
            else:
                merged = self._parts_dir / "merged.rrd"
                _merge_rrd(self._parts, merged)
                os.replace(merged, self.path)
            return self.path
        finally:
            shutil.rmtree(self._parts_dir, ignore_errors=True)

    def abort(self) -> None:
        """Stop without writing the file: an existing one keeps its old contents, the parts go."""
        if self._closed:
            return
        self._closed = True
        try:
            self.end_episode()
        finally:
            if self._parts_dir is not None:
                shutil.rmtree(self._parts_dir, ignore_errors=True)

    def __enter__(self) -> Recorder:
        return self

    def __exit__(self, *exc: Any) -> None:
        if exc[0] is None:
            self.close()
        else:
            self.abort()


def _prepare_path(path: Path) -> tuple[Path, Path]:
    """The absolute target and a fresh folder for its parts next to it, or a clear error."""
    path = path.expanduser().absolute()
    if path.is_dir():
        raise ValueError(f"the recording path {str(path)!r} is a folder; give a file name ending in .rrd")
    folder = path.parent
    for parent in (folder, *folder.parents):
        if parent.exists():
            if not parent.is_dir():
                raise NotADirectoryError(f"cannot write the recording {str(path)!r}: {str(parent)!r} is a file")
            break
    try:
        folder.mkdir(parents=True, exist_ok=True)
        parts = Path(tempfile.mkdtemp(prefix=f".{path.name}.", suffix=".parts", dir=folder))
    except PermissionError as err:
        raise PermissionError(
            f"cannot write the recording {str(path)!r}: no permission to write in {str(folder)!r}"
        ) from err
    except OSError as err:
        raise OSError(f"cannot write the recording {str(path)!r} in {str(folder)!r}: {err.strerror or err}") from err
    return path, parts


def _merge_rrd(parts: list[Path], out: Path) -> None:
    """``rerun rrd merge``: one file holding every part's recordings (each stays its own)."""
    cmd = [sys.executable, "-m", "rerun_cli", "rrd", "merge", *map(str, parts), "-o", str(out)]
    env = {**os.environ, "RUST_LOG": "warn"}
    result = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if result.returncode != 0 or not out.exists():
        tail = (result.stderr or result.stdout).strip()[-2000:]
        raise RuntimeError(f"rerun rrd merge failed ({result.returncode}) writing {str(out)!r}: {tail}")


def _nanoseconds(t: Any) -> Any:
    """Seconds as whole nanoseconds (rerun's duration unit): 5.98 s stays 5.98 s, not 5.979999999."""
    if np.ndim(t) == 0:
        return np.timedelta64(round(float(t) * 1e9), "ns")
    return np.round(np.asarray(t, dtype=np.float64) * 1e9).astype(np.int64).astype("timedelta64[ns]")


_NO_DISPLAY_HINT = (
    "record to a file (an .rrd path, soccerzoo watch --save FILE.rrd) and open it where there is one, "
    "or stream to a viewer elsewhere (connect=URL, --connect URL)"
)


def _check_display(action: str, hint: str = _NO_DISPLAY_HINT) -> None:
    """``RuntimeError`` on Linux without a display: a viewer could not open a window."""
    if sys.platform.startswith("linux") and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        raise RuntimeError(f"cannot {action}: there is no display (DISPLAY and WAYLAND_DISPLAY are unset); {hint}")


# -- one episode -------------------------------------------------------------------------------
class _Channel:
    """Buffered per-frame data of one entity: times and one array per field."""

    __slots__ = ("kind", "times", "data", "spec")

    def __init__(self, kind: str, spec: Any = None):
        self.kind, self.spec = kind, spec
        self.times: list[float] = []
        self.data: list[Any] = []


@dataclass(frozen=True)
class BodySpec:
    """What stays the same about a group of bodies drawn as boxes: their half sizes (body frame:
    x forward, z up), colours and labels, and the length of their heading arrows."""

    half_sizes: np.ndarray  # (n, 3)
    colors: np.ndarray  # (n, 3) uint8
    labels: tuple[str, ...]
    arrow: float


class EpisodeLog:
    """The rerun recording of one episode: static geometry, per-frame data, events.

    Every method takes the simulated time ``t`` (seconds since the episode started) it logs
    at, on the ``sim_time`` timeline. Per-frame methods (:meth:`bodies`, :meth:`point`,
    :meth:`strip`, :meth:`scalar`) are buffered in columnar mode; text is logged at once.
    """

    def __init__(self, rr: Any, stream: Any, *, columnar: bool, batch_frames: int):
        self._rr, self.stream = rr, stream
        self.columnar, self.batch_frames = columnar, batch_frames
        self._channels: dict[str, _Channel] = {}
        self._closed = False

    @property
    def rerun(self) -> Any:
        """The rerun module."""
        return self._rr

    # -- static ----------------------------------------------------------------------------------
    def static(self, entity: str, archetype: Any) -> None:
        """Log ``archetype`` at ``entity`` for all times (the pitch, styles, descriptions)."""
        self.stream.log(entity, archetype, static=True)

    def add_bodies(self, entity: str, spec: BodySpec) -> None:
        """Declare a group of bodies (boxes with heading arrows at ``entity/heading``)."""
        rr = self._rr
        self.static(entity, rr.Boxes3D.from_fields(half_sizes=spec.half_sizes, colors=spec.colors,
                                                   labels=list(spec.labels), show_labels=True))  # fmt: skip
        self.static(f"{entity}/heading", rr.Arrows3D.from_fields(colors=spec.colors))
        self._channels[entity] = _Channel("bodies", spec)

    def add_series(self, entity: str, name: str, color: Any = None, *, points: bool = False) -> None:
        """Style of a scalar series: a step line (the value holds until the next one) or markers."""
        rr = self._rr
        if points:
            style = rr.SeriesPoints(names=name, colors=color, markers="circle", marker_sizes=4.0)
        else:
            style = rr.SeriesLines(names=name, colors=color, interpolation_mode="StepAfter")
        self.static(entity, style)

    # -- per frame -------------------------------------------------------------------------------
    def bodies(self, entity: str, t: float, x: np.ndarray, y: np.ndarray, yaw: np.ndarray, lying: np.ndarray) -> None:
        """Positions ``(n,)``, headings (rad) and whether each body lies (fallen) of a group."""
        ch = self._channels[entity]
        frame = np.stack([x, y, yaw, lying]).astype(np.float32)
        if self.columnar:
            self._buffer(entity, ch, t, frame)
        else:
            self._set_time(t)
            self._send_bodies(entity, ch.spec, [t], [frame], rows=True)

    def point(self, entity: str, t: float, position: Any, radius: float | None = None) -> None:
        """One point (the ball) at ``position`` ``(3,)``; ``radius`` is static (set it once)."""
        ch = self._channels.get(entity)
        if ch is None:
            ch = self._channels[entity] = _Channel("point")
            if radius is not None:
                self.static(entity, self._rr.Points3D.from_fields(radii=[radius], colors=[(255, 255, 255)]))
        position = np.asarray(position, dtype=np.float32).reshape(3)
        if self.columnar:
            self._buffer(entity, ch, t, position)
        else:
            self._set_time(t)
            self.stream.log(entity, self._rr.Points3D.from_fields(positions=position[None]))

    def strip(self, entity: str, t: float, points: np.ndarray) -> None:
        """A line strip ``(k, 3)`` (the ball's trail)."""
        ch = self._channels.get(entity)
        if ch is None:
            ch = self._channels[entity] = _Channel("strip")
        points = np.asarray(points, dtype=np.float32).reshape(-1, 3)
        if self.columnar:
            self._buffer(entity, ch, t, points)
        else:
            self._set_time(t)
            self.stream.log(entity, self._rr.LineStrips3D.from_fields(strips=[points]))

    def scalar(self, entity: str, t: float, value: float) -> None:
        """One value of a time series."""
        ch = self._channels.get(entity)
        if ch is None:
            ch = self._channels[entity] = _Channel("scalar")
        if self.columnar:
            self._buffer(entity, ch, t, float(value))
        else:
            self._set_time(t)
            self.stream.log(entity, self._rr.Scalars(float(value)))

    # -- text ------------------------------------------------------------------------------------
    def text(self, entity: str, t: float, text: str, level: str = "INFO") -> None:
        """A line of the event log."""
        self._set_time(t)
        self.stream.log(entity, self._rr.TextLog(text, level=level))

    def document(self, entity: str, t: float, text: str) -> None:
        """A text shown from ``t`` on (the match status)."""
        self._set_time(t)
        self.stream.log(entity, self._rr.TextDocument(text))

    def points(self, entity: str, t: float, positions: np.ndarray, labels: list[str], colors: Any) -> None:
        """A few labelled points shown from ``t`` on (action targets); logged at once."""
        self._set_time(t)
        self.stream.log(entity, self._rr.Points3D(np.asarray(positions, dtype=np.float32), labels=labels,
                                                  colors=colors, radii=0.12, show_labels=True))  # fmt: skip

    # -- sending ---------------------------------------------------------------------------------
    def flush(self) -> None:
        """Send everything buffered."""
        for entity, ch in self._channels.items():
            if ch.times:
                self._send(entity, ch)

    def close(self) -> None:
        """Flush, write the recording out and detach it from its sinks."""
        if self._closed:
            return
        self._closed = True
        self.flush()
        self.stream.flush()
        self.stream.disconnect()  # finalises the file sink (footer) now rather than at garbage collection

    def _set_time(self, t: float) -> None:
        self.stream.set_time(TIMELINE, duration=_nanoseconds(t))

    def _buffer(self, entity: str, ch: _Channel, t: float, value: Any) -> None:
        ch.times.append(float(t))
        ch.data.append(value)
        if len(ch.times) >= self.batch_frames:
            self._send(entity, ch)

    def _send(self, entity: str, ch: _Channel) -> None:
        rr = self._rr
        times, data = ch.times, ch.data
        ch.times, ch.data = [], []
        index = [rr.TimeColumn(TIMELINE, duration=_nanoseconds(times))]
        if ch.kind == "bodies":
            self._send_bodies(entity, ch.spec, times, data, rows=False)
        elif ch.kind == "point":
            columns = rr.Points3D.columns(positions=np.stack(data))
            self.stream.send_columns(entity, indexes=index, columns=columns)
        elif ch.kind == "strip":
            lengths = [len(p) for p in data]
            columns = rr.LineStrips3D.columns(strips=data).partition([1] * len(lengths))
            self.stream.send_columns(entity, indexes=index, columns=columns)
        else:
            self.stream.send_columns(entity, indexes=index, columns=rr.Scalars.columns(scalars=np.asarray(data)))

    def _send_bodies(
        self, entity: str, spec: BodySpec, times: list[float], frames: list[np.ndarray], rows: bool
    ) -> None:
        rr = self._rr
        f = np.stack(frames)  # (k, 4, n): x, y, yaw, lying
        k, _, n = f.shape
        x, y, yaw, lying = (f[:, i].reshape(-1) for i in range(4))
        half = np.tile(spec.half_sizes, (k, 1))
        down = lying > 0.5
        centers = np.stack([x, y, np.where(down, half[:, 0], half[:, 2])], axis=1)
        # yaw about z; a lying body is also pitched forward by 90 degrees (its top along its heading)
        cz, sz = np.cos(yaw / 2), np.sin(yaw / 2)
        c45 = np.float32(math.sqrt(0.5))
        pitch_c = np.where(down, c45, 1.0)
        pitch_s = np.where(down, c45, 0.0)
        quats = np.stack([-sz * pitch_s, cz * pitch_s, sz * pitch_c, cz * pitch_c], axis=1)  # xyzw: q_yaw * q_pitch
        heading = np.stack([np.cos(yaw), np.sin(yaw), np.zeros_like(yaw)], axis=1) * spec.arrow
        origins = centers.copy()
        origins[:, 2] = np.where(down, half[:, 0], 2 * half[:, 2]) + 0.01
        if rows:
            self.stream.log(entity, rr.Boxes3D.from_fields(centers=centers, quaternions=quats))
            self.stream.log(f"{entity}/heading", rr.Arrows3D.from_fields(origins=origins, vectors=heading))
            return
        index = [rr.TimeColumn(TIMELINE, duration=_nanoseconds(times))]
        lengths = [n] * k
        self.stream.send_columns(
            entity, indexes=index, columns=rr.Boxes3D.columns(centers=centers, quaternions=quats).partition(lengths)
        )
        self.stream.send_columns(
            f"{entity}/heading",
            indexes=index,
            columns=rr.Arrows3D.columns(origins=origins, vectors=heading).partition(lengths),
        )
