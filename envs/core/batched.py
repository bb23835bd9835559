"""Plumbing every SoccerZoo batched environment shares: the array backend for a device, and
handing simulation arrays out as torch tensors.

A batched environment runs its simulation on NumPy float32 arrays on a CPU by default
(measured faster there than torch eager for these workloads; the tensors it returns share
their memory) and on torch on CUDA; ``backend="torch"`` forces torch on a CPU too.
"""

from __future__ import annotations

import abc
import numbers
from typing import Any

import numpy as np

from .backend import ArrayOps, numpy_ops, torch_ops
from .validation import check_choice

__all__ = ["BatchedEnvBase", "select_backend", "check_keywords"]


def check_keywords(env_name: str, kwargs: dict[str, Any], arguments: tuple[str, ...], extra: tuple[str, ...]) -> None:
    """``TypeError`` naming any keyword that is not one of an environment's ``arguments``."""
    unknown = [k for k in kwargs if k not in arguments]
    if unknown:
        raise TypeError(f"unknown argument(s) {unknown} for {env_name}; valid arguments are {[*extra, *arguments]}")


def select_backend(device: Any, backend: str) -> tuple[Any, str, ArrayOps]:
    """``(torch.device, backend name, ArrayOps)`` for a batched simulation on ``device``."""
    import torch

    device = torch.device(device)
    check_choice("backend", backend, ("auto", "numpy", "torch"))
    if backend == "auto":
        backend = "numpy" if device.type == "cpu" else "torch"
    if backend == "numpy" and device.type != "cpu":
        raise ValueError(f"backend='numpy' runs on the CPU only, not on {device}")
    ops = numpy_ops(np.float32) if backend == "numpy" else torch_ops(device)
    return device, backend, ops


class BatchedEnvBase(abc.ABC):
    """Base of the batched environments: backend selection and the tensor views they return."""

    num_envs: int

    def __init__(self, num_envs: int, device: Any, backend: str):
        import torch

        if isinstance(num_envs, bool) or not isinstance(num_envs, numbers.Integral) or num_envs < 1:
            raise ValueError(f"num_envs must be a positive integer, got {num_envs!r}")
        self.num_envs = num_envs = int(num_envs)
        self.device, self.backend, self._ops = select_backend(device, backend)
        self._torch = torch
        self._renderer = None

    def __getstate__(self) -> dict[str, Any]:
        # picklable (to save a run for resuming): the torch module and a window are not
        state = self.__dict__.copy()
        state["_torch"] = None
        state["_renderer"] = None
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        import torch

        self.__dict__.update(state)
        self._torch = torch

    @property
    def simulation(self) -> Any:
        """The simulation of all worlds (its ``_sim``), for renderers and recorders
        (:mod:`soccerzoo.envs.recording`): read its state, never step it or write into it."""
        return self._sim

    @abc.abstractmethod
    def _new_renderer(self) -> Any:
        """The environment's renderer (an object with ``frame(state, world)``)."""

    def render(self, world: int = 0) -> np.ndarray:
        """An RGB image ``(H, W, 3)`` of world ``world``."""
        self._check_world(world)
        if self._renderer is None:
            self._renderer = self._new_renderer()
        return self._renderer.frame(self._sim.state, world)

    def close(self) -> None:
        self._renderer = None

    def _check_world(self, world: Any) -> None:
        if isinstance(world, bool) or not isinstance(world, int) or not 0 <= world < self.num_envs:
            raise ValueError(f"world must be an integer in [0, {self.num_envs}), got {world!r}")

    def _batch_first(self, obs: Any) -> Any:
        """``(A, D, B)`` simulation layout to the API's ``(B, A, D)`` (a view: no copy)."""
        return self._tensor(obs).permute(2, 0, 1)

    def _tensor(self, x: Any) -> Any:
        """A torch tensor sharing ``x``'s memory (the simulation never writes into its outputs)."""
        return self._torch.from_numpy(x) if isinstance(x, np.ndarray) else x
