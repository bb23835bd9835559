"""The VSSS kernels on NVIDIA GPUs: the same per-world functions, one CUDA thread per world.

:func:`~.kernels.step_world` and :func:`~.kernels.reset_world` are compiled here with
``numba.cuda.jit`` (the ``numba-cuda`` package, ``pip install 'soccerzoo[cuda]'``). The world
arrays are torch CUDA tensors, handed to the kernels through ``__cuda_array_interface__``
without copies. Under Numba's CUDA simulator (``NUMBA_ENABLE_CUDASIM=1``) the same kernels
run as Python threads on NumPy arrays: that is how the path is tested without a GPU. The
arrays and launch grids are :mod:`soccerzoo.envs.engine.gpu`'s, shared with the full match.
"""

from __future__ import annotations

from typing import Any

from numba import cuda

from ..engine.gpu import empty, grid, simulated, to_device
from .kernels import global_state_of, observe_world, reset_world, step_world

__all__ = ["simulated", "empty", "to_device", "launch_step", "launch_reset", "launch_observe", "launch_global_state"]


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
    _step[grid(n)](*args)


def launch_reset(n: int, *args: Any) -> None:
    _reset[grid(n)](*args)


def launch_observe(n: int, *args: Any) -> None:
    _observe[grid(n)](*args)


def launch_global_state(n: int, *args: Any) -> None:
    _global_state[grid(n)](*args)
