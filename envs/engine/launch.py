"""Running the compiled kernels on CPU threads: how many threads, and which loop to call.

Every simulator compiles its per-world function once, into a loop over a range of worlds (one
world, small batches, one thread), and a ``prange`` loop that shares a batch's chunks out to
Numba's thread pool. The number of threads is a parameter of each batched environment; the default is every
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
CHUNKS_PER_THREAD = 4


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
    """Run a kernel over ``num_worlds`` worlds: ``serial(*args, 0, num_worlds)``, or for large
    batches ``parallel(*args, chunks)`` on ``num_threads`` threads, the worlds cut into a few
    chunks per thread (threads that finish early take the next chunk)."""
    if num_threads == 1 or num_worlds < PARALLEL_MIN_WORLDS:
        serial(*args, 0, num_worlds)
        return
    if numba.get_num_threads() != num_threads:
        numba.set_num_threads(num_threads)
    parallel(*args, min(num_threads * CHUNKS_PER_THREAD, num_worlds))
