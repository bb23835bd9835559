"""The VSSS kernels on NVIDIA GPUs: the same per-world functions, one CUDA thread per world.

:func:`~.kernels.step_world` and :func:`~.kernels.reset_world` are compiled here with
``numba.cuda.jit`` (the ``numba-cuda`` package, ``pip install 'soccerzoo[cuda]'``). The world
arrays are torch CUDA tensors, handed to the kernels through ``__cuda_array_interface__``
without copies. Under Numba's CUDA simulator (``NUMBA_ENABLE_CUDASIM=1``) the same kernels
run as Python threads on NumPy arrays: that is how the path is tested without a GPU.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import config, cuda

from .kernels import global_state_of, observe_world, reset_world, step_world

__all__ = ["simulated", "empty", "to_device", "launch_step", "launch_reset", "launch_observe", "launch_global_state"]

THREADS_PER_BLOCK = 128


def simulated() -> bool:
    """Whether Numba's CUDA simulator stands in for a GPU (arrays are then NumPy arrays)."""
    return bool(config.ENABLE_CUDASIM)


def empty(shape: tuple[int, ...], dtype: Any, device: Any) -> Any:
    """An uninitialised array on the GPU (a torch tensor; a NumPy array under the simulator)."""
    if simulated():
        return np.empty(shape, dtype=dtype)
    import torch

    return torch.empty(shape, dtype=torch.from_numpy(np.empty(0, dtype)).dtype, device=device)


def to_device(values: np.ndarray, device: Any) -> Any:
    """A copy of a NumPy array on the GPU (a torch tensor; a NumPy copy under the simulator)."""
    if simulated():
        return np.array(values, copy=True)
    import torch

    return torch.from_numpy(np.ascontiguousarray(values)).to(device)


def _grid(n: int) -> tuple[int, int]:
    """Blocks and threads per block for ``n`` worlds (the simulator runs each thread as a
    Python thread: no more of them than there are worlds)."""
    threads = min(THREADS_PER_BLOCK, n) if simulated() else THREADS_PER_BLOCK
    return (n + threads - 1) // threads, threads


@cuda.jit(cache=True)
def _step(robots, ball, world, steps, returns, rng, scratch, fp, ip, actions, out, flags, lengths):
    w = cuda.grid(1)
    if w < robots.shape[0]:
        step_world(robots, ball, world, steps, returns, rng, scratch, fp, ip, actions, out, flags, lengths, w)


@cuda.jit(cache=True)
def _reset(robots, ball, world, steps, returns, rng, scratch, fp, ip, worlds, obs):
    k = cuda.grid(1)
    if k < worlds.shape[0]:
        reset_world(robots, ball, world, steps, returns, rng, scratch, fp, ip, worlds[k])
        observe_world(robots, ball, fp, ip, worlds[k], obs, 0)


@cuda.jit(cache=True)
def _observe(robots, ball, fp, ip, obs):
    w = cuda.grid(1)
    if w < robots.shape[0]:
        observe_world(robots, ball, fp, ip, w, obs, 0)


@cuda.jit(cache=True)
def _global_state(robots, ball, steps, fp, ip, out):
    w = cuda.grid(1)
    if w < robots.shape[0]:
        global_state_of(robots, ball, steps, fp, ip, w, out)


def launch_step(n: int, *args: Any) -> None:
    _step[_grid(n)](*args)


def launch_reset(n: int, *args: Any) -> None:
    _reset[_grid(n)](*args)


def launch_observe(n: int, *args: Any) -> None:
    _observe[_grid(n)](*args)


def launch_global_state(n: int, *args: Any) -> None:
    _global_state[_grid(n)](*args)
