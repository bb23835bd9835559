"""Folder locks: the process working in a folder holds an exclusive lock on a lock file there.

A lock is ``fcntl.flock`` on the lock file: the kernel drops it when its holder exits, however
it exits (``kill -9`` included), so a lock never outlives its process and a crash leaves
nothing to clean up. The file holds the holder's pid, for the message that another process
gets. Locks are not waited for: a second process is refused at once, with
:class:`FolderLockedError` naming the folder and the holder.

Where ``fcntl`` does not exist (Windows) folders are not locked.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator
from pathlib import Path

__all__ = ["FolderLockedError", "folder_lock"]


class FolderLockedError(RuntimeError):
    """A folder is in use by another process; the message names the folder and the holder's pid."""


@contextlib.contextmanager
def folder_lock(lock_file: str | os.PathLike[str], folder: str | os.PathLike[str], holder: str) -> Iterator[None]:
    """Hold the lock ``lock_file`` (created if missing) for the ``with`` block; the lock stands for ``folder``.

    ``holder`` says what else would hold this lock, for the refusal: ``"another soccerzoo
    leaderboard"`` gives ``"OUT is in use by another soccerzoo leaderboard (pid 123; ...)"``. Raises
    :class:`FolderLockedError` if another process (or another ``folder_lock`` in this one)
    holds it. The lock file is removed when the block ends.
    """
    try:
        import fcntl
    except ImportError:  # pragma: no cover - Windows
        yield
        return
    fd = _acquire(Path(lock_file), Path(folder), holder, fcntl)
    try:
        os.ftruncate(fd, 0)
        os.write(fd, f"{os.getpid()}\n".encode())
        yield
    finally:
        # unlink before unlocking: whoever opens the name afterwards gets a new file, never one about to vanish
        with contextlib.suppress(OSError):
            os.unlink(lock_file)
        os.close(fd)


def _acquire(lock_file: Path, folder: Path, holder: str, fcntl) -> int:
    """An open descriptor of ``lock_file``, locked; :class:`FolderLockedError` if someone holds it."""
    lock_file.parent.mkdir(parents=True, exist_ok=True)
    while True:
        fd = os.open(lock_file, os.O_RDWR | os.O_CREAT | getattr(os, "O_CLOEXEC", 0), 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            pid = _pid_in(fd)
            os.close(fd)
            who = f"pid {pid}" if pid else "pid not written yet: it is starting"
            raise FolderLockedError(
                f"{folder} is in use by {holder} ({who}; lock file {lock_file}): wait until it finishes, or stop it"
            ) from None
        # The holder before us may have removed the file between our open and our lock: then lock the new one.
        with contextlib.suppress(FileNotFoundError):
            if os.path.samestat(os.fstat(fd), os.stat(lock_file)):
                return fd
        os.close(fd)


def _pid_in(fd: int) -> int | None:
    try:
        text = os.pread(fd, 32, 0).decode("ascii").strip()
    except (OSError, UnicodeDecodeError):
        return None
    return int(text) if text.isdigit() else None
