"""Running the compiled kernels on CPU threads: how many threads, and which loop to call.

Every simulator compiles two loops over its worlds from one per-world function: a serial one
(one world, small batches, one thread) and a ``prange`` one that Numba's thread pool shares
out. The number of threads is a parameter of each batched environment; the default is every
core Numba sees, except inside pytest-xdist workers (1), where the workers already fill the
machine and more threads would only oversubscribe it.
"""

from __future__ import annotations

import os
from typing import Any

import numba

from .validation import check_int

__all__ = ["default_num_threads", "check_num_threads", "run_over_worlds", "PARALLEL_MIN_WORLDS"]

# Below this many worlds a step is a few microseconds: handing it to threads costs more than it saves.
PARALLEL_MIN_WORLDS = 64


def default_num_threads() -> int:
    """Threads a batched environment uses by default: Numba's (the machine's cores, or
    ``NUMBA_NUM_THREADS``), or 1 inside a pytest-xdist worker."""
    if os.environ.get("PYTEST_XDIST_WORKER"):
        return 1
    return numba.config.NUMBA_NUM_THREADS


def check_num_threads(num_threads: Any) -> int:
    """``num_threads`` as an int in 1..``NUMBA_NUM_THREADS`` (``None``: the default), else ``ValueError``."""
    if num_threads is None:
        return default_num_threads()
    return check_int("num_threads", num_threads, 1, numba.config.NUMBA_NUM_THREADS)


def run_over_worlds(serial: Any, parallel: Any, num_threads: int, num_worlds: int, *args: Any) -> None:
    """Call the serial loop, or the threaded one with ``num_threads`` threads for large batches."""
    if num_threads == 1 or num_worlds < PARALLEL_MIN_WORLDS:
        serial(*args)
        return
    if numba.get_num_threads() != num_threads:
        numba.set_num_threads(num_threads)
    parallel(*args)
