"""The full-match kernels on NVIDIA GPUs: the same per-world functions, one CUDA thread per world.

:func:`~.cycle.step_world`, :func:`~.cycle.start_world`, :func:`~.cycle.write_views` and
:func:`~.agents.global_state` are compiled here with ``numba.cuda.jit`` (the ``numba-cuda``
package, ``pip install 'soccerzoo[cuda]'``): the code of the CPU loops at the bottom of
:mod:`.cycle`, one thread per world instead of one loop iteration. The world arrays are torch
CUDA tensors, handed to the kernels through ``__cuda_array_interface__`` without copies; the
parameter arrays are copied to the GPU once. Under Numba's CUDA simulator
(``NUMBA_ENABLE_CUDASIM=1``) the same kernels run as Python threads on NumPy arrays: that is
how the path is tested without a GPU. The arrays and launch grids are
:mod:`soccerzoo.envs.engine.gpu`'s, shared with the VSSS kernels.

The set plays' intent hooks (Python callables between a cycle's decisions and its physics)
have no GPU path: :class:`~.simulation.FullMatchSimulation` refuses them on a GPU.
"""

from __future__ import annotations

from typing import Any

from numba import cuda

from ..engine.gpu import empty, grid, simulated, to_device, to_host, zeros
from .agents import global_state
from .cycle import start_world, step_world, write_views

__all__ = ["simulated", "empty", "zeros", "to_device", "to_host", "launch_step", "launch_start", "launch_views",
           "launch_global_state"]  # fmt: skip


@cuda.jit(cache=True)
def _step(players, intents, ball, match, rng, draws, scratch, fp, ip, pp, kt, lv, actions, trace, obs, final_obs,
          rewards, flags, events, masks, final):  # fmt: skip
    w = cuda.grid(1)
    if w < players.shape[0]:
        step_world(players, intents, ball, match, rng, draws, scratch, fp, ip, pp, kt, lv, actions, trace, obs,
                   final_obs, rewards, flags, events, masks, final, w)  # fmt: skip


@cuda.jit(cache=True)
def _start(players, intents, ball, match, rng, fp, ip, trace, obs, masks, worlds):
    k = cuda.grid(1)
    if k < worlds.shape[0]:
        start_world(players, intents, ball, match, rng, fp, ip, trace, obs, masks, worlds[k])


@cuda.jit(cache=True)
def _views(players, ball, match, fp, ip, obs, masks):
    w = cuda.grid(1)
    if w < players.shape[0]:
        write_views(players, ball, match, fp, ip, w, obs, masks)


@cuda.jit(cache=True)
def _global_state(players, ball, match, fp, out):
    w = cuda.grid(1)
    if w < players.shape[0]:
        global_state(players, ball, match, fp, w, out)


def launch_step(n: int, *args: Any) -> None:
    """:func:`.cycle.step_range`'s arguments without ``first, last``: one step of ``n`` worlds."""
    _step[grid(n)](*args)


def launch_start(n: int, *args: Any) -> None:
    """:func:`.cycle.start_range`'s arguments without ``first, last``: new matches in the ``n``
    worlds of the index array ``worlds``."""
    _start[grid(n)](*args)


def launch_views(n: int, *args: Any) -> None:
    """:func:`.cycle.views_range`'s arguments without ``first, last``: every world's views."""
    _views[grid(n)](*args)


def launch_global_state(n: int, *args: Any) -> None:
    """``(players, ball, match, fp, out)``: the global state of ``n`` worlds into ``out`` ``(n, STATE_SIZE)``."""
    _global_state[grid(n)](*args)
