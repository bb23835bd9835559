"""Plumbing every SoccerZoo batched environment shares: the array backend for a device,
handing simulation arrays out as torch tensors, and saving and restoring the worlds.

An environment on the compiled engine (``vsss_v0``) keeps its worlds in NumPy arrays on a CPU
and in torch tensors on CUDA, and checks actions with the matching backend. One on the
array vocabulary (``full_match_v0``) runs its simulation on NumPy float32 arrays on a CPU by
default and on torch on CUDA; ``backend="torch"`` forces torch on a CPU too. Either way the
tensors handed out share memory with the simulation's outputs.
"""

from __future__ import annotations

import abc
from typing import Any

import numpy as np

from .backend import ArrayOps, numpy_ops, torch_ops
from .validation import check_choice, check_int, excerpt

__all__ = [
    "BatchedEnvBase",
    "MAX_NUM_ENVS",
    "parse_device",
    "select_backend",
    "check_keywords",
    "import_torch",
    "STATE_FORMAT",
    "STATE_VERSION",
]

STATE_FORMAT = "soccerzoo-batched-state"  # the header of BatchedEnvBase.state_dict()
STATE_VERSION = 1


def check_keywords(env_name: str, kwargs: dict[str, Any], arguments: tuple[str, ...], extra: tuple[str, ...]) -> None:
    """``TypeError`` naming any keyword that is not one of an environment's ``arguments``.

    The message opens with Python's own wording ("got an unexpected keyword argument 'x'"):
    clients match on it, e.g. TorchRL's ``GymEnv`` retries without ``frameskip`` when it reads it.
    """
    unknown = [k for k in kwargs if k not in arguments]
    if unknown:
        others = f" (and {', '.join(map(repr, unknown[1:]))})" if len(unknown) > 1 else ""
        raise TypeError(
            f"{env_name}() got an unexpected keyword argument {unknown[0]!r}{others}; valid arguments are "
            f"{[*extra, *arguments]}"
        )


def import_torch() -> Any:
    """torch, or an ``ImportError`` that says to install ``soccerzoo[torch]`` (a core install has no torch)."""
    from .parallel import import_optional

    return import_optional("torch", "torch", "batched_env (the batched SoccerZoo simulators, on torch tensors)")


def parse_device(device: Any) -> Any:
    """``device`` as a ``torch.device``; ``ValueError`` naming it if it names none."""
    torch = import_torch()

    try:
        return torch.device(device)
    except (RuntimeError, TypeError) as err:
        raise ValueError(f"device must name a torch device such as 'cpu' or 'cuda:0', got {excerpt(device)}") from err


def select_backend(device: Any, backend: str) -> tuple[Any, str, ArrayOps]:
    """``(torch.device, backend name, ArrayOps)`` for a batched simulation on ``device``."""
    device = parse_device(device)
    check_choice("backend", backend, ("auto", "numpy", "torch"))
    if backend == "auto":
        backend = "numpy" if device.type == "cpu" else "torch"
    if backend == "numpy" and device.type != "cpu":
        raise ValueError(f"backend='numpy' runs on the CPU only, not on {device}")
    ops = numpy_ops(np.float32) if backend == "numpy" else torch_ops(device)
    return device, backend, ops


# A bound on the batch that keeps allocation sizes meaningful (2**64 worlds would overflow them);
# far above what fits in memory for the heaviest world (a full match) on today's machines.
MAX_NUM_ENVS = 2**24


class BatchedEnvBase(abc.ABC):
    """Base of the batched environments: backend selection and the tensor views they return."""

    num_envs: int

    def __init__(self, num_envs: int, device: Any, backend: str):
        torch = import_torch()

        self.num_envs = num_envs = check_int("num_envs", num_envs, 1, MAX_NUM_ENVS)
        self.device, self.backend, self._ops = select_backend(device, backend)
        self._torch = torch
        self._renderer = None

    def __getstate__(self) -> dict[str, Any]:
        # picklable within a session (worker processes); files use state_dict() instead.
        # The torch module and a window are not picklable.
        state = self.__dict__.copy()
        state["_torch"] = None
        state["_renderer"] = None
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        import torch

        self.__dict__.update(state)
        self._torch = torch

    # -- saving and restoring the worlds (resuming training) -------------------------------------
    @abc.abstractmethod
    def _state_fields(self) -> dict[str, tuple[Any, str]]:
        """Every piece of mutable state besides the random generator, by name: ``name ->
        (owner, attribute)`` (an attribute of an object, or a key of a dict), whose value is an
        array of the backend or a Python ``int``. Everything else is rebuilt from the
        constructor's arguments."""

    def state_dict(self) -> dict[str, Any]:
        """The worlds as plain data: a header (``format``, ``version``, ``env``, ``num_envs``,
        ``backend``), ``arrays`` (name -> a CPU torch tensor, a copy), ``counters`` (name ->
        int) and ``rng`` (``None`` before the first reset, else ``{"kind": "numpy", "state":
        the PCG64 state dict of ints}`` or ``{"kind": "torch", "state": uint8 tensor}``).

        It holds only tensors, numbers, strings and containers, so it saves with ``torch.save``
        and loads with ``torch.load(weights_only=True)``. :meth:`load_state_dict` on an
        environment built with the same arguments carries on bit-identically.
        """
        arrays, counters = {}, {}
        for name, (owner, key) in self._state_fields().items():
            value = _get(owner, key)
            if isinstance(value, int):
                counters[name] = value
            else:
                arrays[name] = self._cpu_tensor(value)
        return {
            "format": STATE_FORMAT,
            "version": STATE_VERSION,
            "env": self.metadata["name"],
            "num_envs": self.num_envs,
            "backend": self.backend,
            "arrays": arrays,
            "counters": counters,
            "rng": self._rng_state(),
        }

    def load_state_dict(self, state: Any) -> None:
        """Put back a :meth:`state_dict` of an environment built with the same arguments.

        Everything is checked before anything changes (header, the exact set of names, each
        array's shape and dtype, the counters' types, the generator's state), so a state that
        does not fit raises ``ValueError`` naming what is wrong and leaves the environment as
        it was. Arrays are copied in, never shared with ``state``.
        """
        self._check_state_header(state)
        fields = self._state_fields()
        arrays, counters = state.get("arrays"), state.get("counters")
        if not isinstance(arrays, dict) or not isinstance(counters, dict):
            raise ValueError("batched env state: 'arrays' and 'counters' must be dicts")
        expected_arrays = {n for n, (o, k) in fields.items() if not isinstance(_get(o, k), int)}
        _check_names("arrays", set(arrays), expected_arrays)
        _check_names("counters", set(counters), set(fields) - expected_arrays)
        restored = {name: self._checked_array(name, arrays[name], _get(*fields[name])) for name in expected_arrays}
        for name, value in counters.items():
            if isinstance(value, bool) or not isinstance(value, int) or value < 0:
                raise ValueError(
                    f"batched env state: counter {name!r} must be a non-negative int, got {excerpt(value)}"
                )
            restored[name] = value
        rng = self._checked_rng(state.get("rng"))
        for name, value in restored.items():
            _set(*fields[name], value)
        if hasattr(self, "_rng"):
            self._rng = rng

    def _check_state_header(self, state: Any) -> None:
        if not isinstance(state, dict) or state.get("format") != STATE_FORMAT:
            raise ValueError(f"not a batched env state (no {STATE_FORMAT!r} header): {excerpt(state)}")
        if state.get("version") != STATE_VERSION:
            raise ValueError(f"batched env state version {excerpt(state.get('version'))}; this SoccerZoo reads "
                             f"{STATE_VERSION}")  # fmt: skip
        mine = {"env": self.metadata["name"], "num_envs": self.num_envs, "backend": self.backend}
        for key, value in mine.items():
            if state.get(key) != value or type(state.get(key)) is not type(value):
                raise ValueError(f"batched env state is of {key} {excerpt(state.get(key))}, this env's is {value!r}")

    def _cpu_tensor(self, value: Any) -> Any:
        if isinstance(value, np.ndarray):
            return self._torch.from_numpy(np.array(value, copy=True))
        return value.detach().cpu().clone()

    def _checked_array(self, name: str, saved: Any, current: Any) -> Any:
        """``saved`` (a tensor of ``current``'s shape and kind of number) as a new array of
        this env's backend. The saved dtype is kept: some fields widen to float64 as the
        worlds run, and an exact resume needs them as they were."""
        torch = self._torch
        if not isinstance(saved, torch.Tensor):
            raise ValueError(f"batched env state: {name!r} must be a tensor, got {type(saved).__name__}")
        dtype = torch.from_numpy(np.empty(0, current.dtype)).dtype if isinstance(current, np.ndarray) else current.dtype
        allowed = _same_kind()[_kind(dtype)]
        if tuple(saved.shape) != tuple(current.shape) or saved.dtype not in allowed:
            raise ValueError(f"batched env state: {name!r} has shape {tuple(saved.shape)} and dtype {saved.dtype}, "
                             f"expected {tuple(current.shape)} and one of {[str(d) for d in allowed]}")  # fmt: skip
        if isinstance(current, np.ndarray):
            return saved.detach().cpu().numpy().copy()
        return saved.detach().to(device=self.device, copy=True)

    def _rng_state(self) -> dict[str, Any] | None:
        rng = getattr(self, "_rng", None)
        if rng is None:
            return None
        if isinstance(rng, np.random.Generator):
            return {"kind": "numpy", "state": rng.bit_generator.state}
        return {"kind": "torch", "state": rng.get_state()}

    def _checked_rng(self, saved: Any) -> Any:
        """A new generator in the ``saved`` state (``None`` for an env never reset, and for
        envs whose generators are arrays among their state fields)."""
        if not hasattr(self, "_rng"):
            if saved is not None:
                raise ValueError(f"batched env state: 'rng' must be None (this env's generators are arrays of "
                                 f"its state), got {excerpt(saved)}")  # fmt: skip
            return None
        if saved is None:
            return None
        kind = "numpy" if self.backend == "numpy" else "torch"
        if not isinstance(saved, dict) or saved.get("kind") != kind or set(saved) != {"kind", "state"}:
            raise ValueError(
                f"batched env state: 'rng' must be {{'kind': {kind!r}, 'state': ...}}, got {excerpt(saved)}"
            )
        rng = self._ops.make_rng(0)
        try:
            if kind == "numpy":
                rng.bit_generator.state = saved["state"]
            elif not isinstance(saved["state"], self._torch.Tensor) or saved["state"].dtype != self._torch.uint8:
                raise TypeError("a torch generator's state is a uint8 tensor")
            else:
                rng.set_state(saved["state"].cpu())
        except (TypeError, ValueError, KeyError, RuntimeError) as err:
            raise ValueError(
                f"batched env state: 'rng' is not a {kind} generator state ({excerpt(str(err))})"
            ) from None
        return rng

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
        world = self._check_world(world)
        if self._renderer is None:
            self._renderer = self._new_renderer()
        return self._renderer.frame(self._sim.state, world)

    def close(self) -> None:
        self._renderer = None

    def _check_world(self, world: Any) -> int:
        """``world`` as an ``int`` (NumPy integers included) if it indexes a world, else ``ValueError``."""
        return check_int("world", world, 0, self.num_envs - 1)

    def _batch_first(self, obs: Any) -> Any:
        """``(A, D, B)`` simulation layout to the API's ``(B, A, D)`` (a view: no copy)."""
        return self._tensor(obs).permute(2, 0, 1)

    def _tensor(self, x: Any) -> Any:
        """A torch tensor sharing ``x``'s memory (the simulation never writes into its outputs)."""
        return self._torch.from_numpy(x) if isinstance(x, np.ndarray) else x


def _get(owner: Any, key: str) -> Any:
    return owner[key] if isinstance(owner, dict) else getattr(owner, key)


def _set(owner: Any, key: str, value: Any) -> None:
    if isinstance(owner, dict):
        owner[key] = value
    else:
        setattr(owner, key, value)


def _check_names(group: str, got: set[str], expected: set[str]) -> None:
    if got != expected:
        missing, unknown = sorted(expected - got), sorted(got - expected)
        raise ValueError(f"batched env state: {group} missing {excerpt(missing)}, unknown {excerpt(unknown)}")


def _kind(dtype: Any) -> str:
    import torch

    if dtype == torch.bool:
        return "bool"
    return "float" if dtype.is_floating_point else "int"


def _same_kind() -> dict[str, tuple[Any, ...]]:
    import torch

    return {"float": (torch.float32, torch.float64), "int": (torch.int32, torch.int64), "bool": (torch.bool,)}
