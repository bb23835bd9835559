"""Videos of episodes: ``rgb_array`` frames streamed to an MP4 file through ffmpeg.

:class:`VideoWriter` takes the frames ``render()`` returns (``(H, W, 3)`` ``uint8``) one at a
time and hands them to ffmpeg (the binary ``imageio-ffmpeg`` ships, ``pip install
'soccerzoo[viz]'``) as they come, so a 30,000-step full match never sits in memory. The video
is H.264 in ``yuv420p`` (what players and browsers open), at the environment's
``render_fps``; frames of odd width or height are padded by one black row or column.

As the ``.rrd`` recordings, the file is written next to its target (``.NAME.part.mp4``) and
renamed onto it by :meth:`~VideoWriter.close`: an interrupted or failed run leaves an older
video at the path untouched (:meth:`~VideoWriter.abort` removes the part file). Bad paths
fail before anything runs: one not ending in ``.mp4`` or that is a folder (``ValueError``), a
folder that does not exist (``FileNotFoundError``) or cannot be written (``PermissionError``).
"""

from __future__ import annotations

import contextlib
import os
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["VideoWriter", "check_video_path"]

SUFFIX = ".mp4"


def check_video_path(path: str | os.PathLike[str]) -> Path:
    """``path`` as a ``Path`` if a video can be written there (see the module docs)."""
    path = Path(path)
    if path.suffix.lower() != SUFFIX:
        raise ValueError(f"a video must be an {SUFFIX} file, got {str(path)!r}")
    if path.is_dir():
        raise ValueError(f"video path {str(path)!r} is a folder")
    folder = path.parent
    if not folder.is_dir():
        raise FileNotFoundError(f"cannot write the video {str(path)!r}: folder {str(folder)!r} does not exist")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise PermissionError(f"cannot write the video {str(path)!r}: folder {str(folder)!r} is not writable")
    return path


def _import_ffmpeg() -> Any:
    from ..engine.parallel import import_optional

    return import_optional("imageio_ffmpeg", "viz", "writing videos (soccerzoo watch --video)")


class VideoWriter:
    """An MP4 video at ``path`` of the frames given to :meth:`append`, at ``fps`` frames per second."""

    def __init__(self, path: str | os.PathLike[str], fps: float):
        self.path = check_video_path(path)
        if not (isinstance(fps, (int, float)) and not isinstance(fps, bool) and 0 < fps <= 1000):
            raise ValueError(f"fps must be a number in (0, 1000], got {fps!r}")
        self.fps = float(fps)
        self._ffmpeg = _import_ffmpeg()
        self.part = self.path.with_name(f".{self.path.stem}.part{SUFFIX}")
        self._writer: Any = None
        self._shape: tuple[int, ...] | None = None
        self.frames = 0

    def append(self, frame: Any) -> None:
        """Add one ``(H, W, 3)`` ``uint8`` frame (every frame of a video has the same size)."""
        frame = np.asarray(frame)
        if frame.ndim != 3 or frame.shape[2] != 3 or frame.dtype != np.uint8:
            raise ValueError(f"a video frame must be an (H, W, 3) uint8 array, got {frame.dtype} {frame.shape}")
        if self._shape is None:
            self._shape = frame.shape
            height, width = frame.shape[0] + frame.shape[0] % 2, frame.shape[1] + frame.shape[1] % 2
            self._writer = self._ffmpeg.write_frames(str(self.part), (width, height), fps=self.fps, codec="libx264",
                                                     macro_block_size=1, ffmpeg_log_level="error",
                                                     output_params=["-f", "mp4"])  # fmt: skip
            self._writer.send(None)  # start ffmpeg
        elif frame.shape != self._shape:
            raise ValueError(f"video frames must all be {self._shape}, got {frame.shape}")
        pad_h, pad_w = frame.shape[0] % 2, frame.shape[1] % 2
        if pad_h or pad_w:
            frame = np.pad(frame, ((0, pad_h), (0, pad_w), (0, 0)))
        self._writer.send(np.ascontiguousarray(frame))
        self.frames += 1

    def close(self) -> Path:
        """Finish the video and put it at :attr:`path`; ``ValueError`` if no frame was given."""
        if self._writer is None:
            raise ValueError(f"no frames to write to {str(self.path)!r}")
        self._writer.close()
        self._writer = None
        os.replace(self.part, self.path)
        return self.path

    def abort(self) -> None:
        """Stop without a video: the part file goes, an older file at :attr:`path` stays."""
        if self._writer is not None:
            with contextlib.suppress(Exception):  # ffmpeg may be gone already
                self._writer.close()
            self._writer = None
        self.part.unlink(missing_ok=True)
