"""Checks of user input with errors that name the problem: one implementation of each rule,
used by every environment and both APIs.

Actions: a wrong shape, NaN or infinity, a value that is not a real number (a bool, a complex
number, a string), or an unknown agent raises ``ValueError`` naming the agent; finite values
outside the action box are clipped, however large (they are compared before any narrowing
cast, so ``1e39`` is clipped to 1 rather than overflowing float32 to infinity), as Gymnasium
users expect. NumPy and torch inputs follow the same rules; torch ``bfloat16`` and
``float16`` are accepted and converted.
Parameters: a wrong type or value raises at construction, naming the parameter. NumPy
integers count as integers wherever Python integers are accepted.
Seeds: see :func:`check_seed`. Calls before ``reset()``: see :func:`check_started`.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np
from numba import njit

__all__ = [
    "excerpt",
    "check_finite_number",
    "check_in_range",
    "check_bounds",
    "check_int",
    "check_max_cycles",
    "MAX_CYCLES",
    "check_fields",
    "check_seed",
    "SEED_MAX",
    "plain_int",
    "check_started",
    "check_reset_options",
    "check_choice",
    "real_values",
    "box_action",
    "dict_actions",
    "check_action_keys",
    "named_actions",
    "batched_actions",
    "batched_discrete_actions",
]


EXCERPT_CHARS = 80


def excerpt(value: Any, limit: int = EXCERPT_CHARS) -> str:
    """``repr(value)`` cut to about ``limit`` characters, for error messages.

    A message quotes the offending value so the user can find it, but never the whole of a
    huge one (a 10 MB string or a million-element list): it shows the start, the end and
    how much was left out. Large arrays and containers are not converted whole to text.
    """
    if isinstance(value, np.ndarray) and value.size > limit:
        return f"<array of shape {value.shape} and dtype {value.dtype}>"
    if isinstance(value, (list, tuple, dict, set, frozenset)) and len(value) > limit:
        return f"<{type(value).__name__} of {len(value)} items>"
    try:
        text = repr(value)
    except Exception:  # a broken __repr__ must not hide the real error
        return f"<{type(value).__name__} object>"
    if len(text) <= limit:
        return text
    head = max(1, limit * 2 // 3)
    tail = max(1, limit - head - 5)
    return f"{text[:head]}...{text[-tail:]} ({len(text)} characters)"


def check_finite_number(name: str, value: Any) -> float:
    """``value`` as a float; ``ValueError`` unless it is a finite real number (not a bool)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name} must be a number, got {excerpt(value)}")
    try:
        as_float = float(value)  # an int beyond float's range raises OverflowError here
    except OverflowError:
        as_float = math.inf
    if not math.isfinite(as_float):
        raise ValueError(f"{name} must be finite, got {excerpt(value)}")
    return as_float


def check_fields(obj: Any, positive: Iterable[str] = (), non_negative: Iterable[str] = ()) -> None:
    """``ValueError`` unless the named fields of a dataclass are finite and positive (or >= 0).

    The error names the class and the field: ``"BallModel.radius must be positive, got -1"``.
    """
    owner = type(obj).__name__
    for names, ok, word in ((positive, lambda v: v > 0, "positive"), (non_negative, lambda v: v >= 0, "non-negative")):
        for name in names:
            value = check_finite_number(f"{owner}.{name}", getattr(obj, name))
            if not ok(value):
                qualifier = "be positive" if word == "positive" else "not be negative"
                raise ValueError(f"{owner}.{name} must {qualifier}, got {excerpt(getattr(obj, name))}")


def check_int(name: str, value: Any, low: int, high: int) -> int:
    """``value`` if it is an integer (not a bool or a float) in ``[low, high]``, else ``ValueError``."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or not low <= value <= high:
        raise ValueError(f"{name} must be an integer in {low}..{high}, got {excerpt(value)}")
    return int(value)


# The longest a max_cycles may ask: 10 million steps, far beyond any episode's natural end.
MAX_CYCLES = 10_000_000


def check_max_cycles(value: Any) -> int | None:
    """PettingZoo's ``max_cycles``: ``None`` (the environment's own end) or an integer in
    1..:data:`MAX_CYCLES`, the steps after which an episode is truncated; else ``ValueError``."""
    return None if value is None else check_int("max_cycles", value, 1, MAX_CYCLES)


# The largest seed: every generator a SoccerZoo environment builds takes 0..2**63-1 (NumPy's
# PCG64 takes any non-negative integer, torch.Generator.manual_seed at most 2**64-1), and a
# seed of this range fits an int64 wherever one is stored (tensors, checkpoints, JSON readers
# that parse into int64).
SEED_MAX = 2**63 - 1


def check_seed(seed: Any) -> int | None:
    """``seed`` as an ``int`` (or ``None``), else ``ValueError``.

    A seed is ``None`` or an integer in ``0..SEED_MAX`` (``2**63 - 1``): a Python or NumPy
    integer, not a bool, a float (even ``7.0``), a string or a sequence. Every environment's
    ``reset(seed=...)`` (ParallelEnv, AEC, batched, Gymnasium) checks its seed here.
    """
    if seed is None:
        return None
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral):
        raise ValueError(f"seed must be None or an integer in 0..2**63-1, got {excerpt(seed)}")
    if not 0 <= seed <= SEED_MAX:
        raise ValueError(f"seed must lie in 0..2**63-1 ({SEED_MAX}), got {excerpt(seed)}")
    return int(seed)


def plain_int(value: Any) -> Any:
    """A NumPy integer as a Python ``int``; anything else unchanged, for the caller's own check.

    Configuration dataclasses check ``isinstance(value, int)`` and are saved as TOML or JSON:
    ``np.int64(3)`` must arrive there as ``3``.
    """
    if isinstance(value, np.integer):
        return int(value)
    return value


def check_started(started: bool, method: str) -> None:
    """``RuntimeError`` for ``method`` called before the first ``reset()``.

    One message for every environment: ``"state() called before reset(); call reset() first"``.
    """
    if not started:
        raise RuntimeError(f"{method}() called before reset(); call reset() first")


def check_reset_options(env_name: str, options: Any, known: Iterable[str], *, strict: bool = True) -> dict[str, Any]:
    """The known options a ``reset(seed=None, options=None)`` was given, as a dict.

    ``options`` is ``None`` or a dict; anything else is a ``ValueError``. Keys outside
    ``known`` are a ``ValueError`` naming them and listing the known ones when ``strict`` (the
    batched environments: no test harness passes them arbitrary options, so a typo is an
    error), and a warning otherwise (the ParallelEnvs: PettingZoo's API test passes arbitrary
    options).
    """
    if options is None:
        return {}
    if not isinstance(options, Mapping):
        raise ValueError(f"options must be a dict or None, got {type(options).__name__}")
    known = tuple(known)
    unknown = [k for k in options if k not in known]
    if unknown and strict:
        raise ValueError(f"{env_name} has no reset option(s) {excerpt(unknown)}; its options are {list(known)}")
    if unknown:
        import gymnasium

        gymnasium.logger.warn(f"{env_name} ignores reset options {excerpt(unknown)}; its options are {list(known)}")
    return {k: options[k] for k in known if k in options}


def check_choice(name: str, value: Any, choices: Iterable[Any]) -> Any:
    """``value`` if it is one of ``choices``, else ``ValueError`` listing them."""
    choices = tuple(choices)
    if value not in choices:
        raise ValueError(f"{name} must be one of {list(choices)}, got {excerpt(value)}")
    return value


def _dtype_name(dtype: Any) -> str:
    """``float32`` for both ``np.float32`` and ``torch.float32``: one message on every backend."""
    return str(dtype).removeprefix("torch.")


def _real_kind_error(what: str, dtype: Any) -> ValueError:
    return ValueError(f"{what} must be real numbers (integers or floats), got dtype {_dtype_name(dtype)}")


def _torch_real(what: str, tensor: Any) -> Any:
    """A torch tensor of real numbers, detached; ``ValueError`` for bool and complex ones."""
    import torch

    if tensor.dtype == torch.bool or tensor.is_complex():
        raise _real_kind_error(what, tensor.dtype)
    return tensor.detach()


def _is_tensor(value: Any) -> bool:
    # without importing torch, which the one-world environments do not need
    return type(value).__module__.startswith("torch") and hasattr(value, "is_complex")


def real_values(what: str, value: Any) -> np.ndarray:
    """``value`` (a number, a nested sequence, a NumPy array or a torch tensor) as a NumPy
    array of real numbers, never narrowed: integers stay integers, floats keep their width.

    ``ValueError`` naming ``what`` for bools, complex numbers, strings and anything that is
    not numeric. ``None`` inside a sequence becomes NaN (so the finiteness check reports it).
    torch ``bfloat16`` (which NumPy lacks) becomes float32, which holds it exactly.
    """
    if _is_tensor(value):
        value = _torch_real(what, value)
        import torch

        if value.dtype == torch.bfloat16:
            value = value.to(torch.float32)
        return value.cpu().numpy()
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError, OverflowError) as err:
        raise ValueError(f"{what} is not numeric (it must be real numbers): {excerpt(value)}") from err
    if arr.dtype.kind in "fiu":
        return arr
    if arr.dtype.kind == "O":  # e.g. [None, 1.0]; real Python numbers convert, others do not
        if any(isinstance(v, (bool, complex, str, bytes)) for v in arr.flat):
            raise ValueError(f"{what} must be real numbers, got {excerpt(value)}")
        try:
            return arr.astype(np.float64)
        except (TypeError, ValueError, OverflowError) as err:
            raise ValueError(f"{what} is not numeric (it must be real numbers): {excerpt(value)}") from err
    if arr.dtype.kind in "US":
        raise ValueError(f"{what} is not numeric (it must be real numbers): {excerpt(value)}")
    raise _real_kind_error(what, arr.dtype)


def _clip_finite_numpy(what: str, arr: np.ndarray, low: float, high: float, dtype: Any) -> np.ndarray:
    """``arr`` clipped into ``[low, high]`` in its own precision, then cast to ``dtype``."""
    if arr.dtype.kind == "f" and not np.isfinite(arr).all():
        raise ValueError(f"{what} contains NaN or infinite values: {excerpt(arr.tolist())}")
    return np.minimum(np.maximum(arr, low), high).astype(dtype)


def box_action(agent: str, action: Any, shape: tuple[int, ...], low: float = -1.0, high: float = 1.0) -> np.ndarray:
    """One agent's action as a float32 array clipped into ``[low, high]``."""
    what = f"action for agent {agent!r}"
    arr = real_values(what, action)
    if arr.shape != shape:
        raise ValueError(f"{what} has shape {arr.shape}, expected {shape}")
    return _clip_finite_numpy(what, arr, low, high, np.float32)


def check_action_keys(actions: Any, agents: list[str]) -> None:
    """``ValueError`` unless ``actions`` is a dict with an entry for every live agent and no other."""
    if not isinstance(actions, Mapping):
        raise ValueError(f"actions must be a dict from agent name to action, got {type(actions).__name__}")
    if len(actions) != len(agents) or not all(a in actions for a in agents):
        unknown = [a for a in actions if a not in agents]
        if unknown:
            raise ValueError(f"actions given for unknown or finished agents {unknown}; live agents are {agents}")
        missing = [a for a in agents if a not in actions]
        raise ValueError(f"no action given for agents {missing}")


def named_actions(actions: Any, agents: list[str], shapes: Mapping[str, tuple[int, ...]]) -> dict[str, np.ndarray]:
    """Check a PettingZoo action dict whose agents may have different action shapes.

    Every live agent must have an action and no other key may appear.
    """
    check_action_keys(actions, agents)
    return {agent: box_action(agent, actions[agent], shapes[agent]) for agent in agents}


def dict_actions(actions: Any, agents: list[str], shape: tuple[int, ...]) -> np.ndarray:
    """Stack a PettingZoo action dict into ``(len(agents), *shape)`` float32, in ``agents``
    order, clipped into [-1, 1].

    The common case (float NumPy arrays of the right shape, all finite) takes one compiled
    check; anything else, or any value that fails it, goes through :func:`named_actions`,
    which checks each action and names what is wrong.
    """
    check_action_keys(actions, agents)
    stacked = np.empty((len(agents), *shape))
    for i, agent in enumerate(agents):
        action = actions[agent]
        if type(action) is not np.ndarray or action.dtype.kind != "f" or action.shape != shape:
            break
        stacked[i] = action
    else:
        out = np.empty(stacked.shape, dtype=np.float32)
        if _clip_if_finite(stacked.reshape(len(agents), -1), out.reshape(len(agents), -1)):
            return out
    checked = named_actions(actions, agents, dict.fromkeys(agents, shape))
    out = np.empty((len(agents), *shape), dtype=np.float32)
    for i, agent in enumerate(agents):
        out[i] = checked[agent]
    return out


@njit(cache=True)
def _clip_if_finite(values, out):
    """``out`` = ``values`` clipped into [-1, 1] if every value is finite; returns whether they were."""
    for i in range(values.shape[0]):
        for k in range(values.shape[1]):
            if not math.isfinite(values[i, k]):
                return False
            out[i, k] = min(max(values[i, k], -1.0), 1.0)
    return True


def _checked_input(ops: Any, what: str, actions: Any) -> tuple[Any, Any]:
    """``(values, xp)``: ``actions`` as real numbers of the library ``xp`` they are checked in.

    A torch tensor stays a tensor (on the simulation's device) when the simulation runs on
    torch, so that nothing leaves the GPU; everything else, and tensors of the unsigned types
    torch can barely compute with (``uint16`` and wider), is checked as a NumPy array
    (:func:`real_values`). Nothing is narrowed yet.
    """
    if ops.name == "torch" and _is_tensor(actions):
        tensor = _torch_real(what, actions)
        torch = ops.xp
        if tensor.dtype not in (torch.uint16, torch.uint32, torch.uint64):
            return tensor.to(device=ops.device), torch
    return real_values(what, actions), np


def _check_shape(actions: Any, shape: tuple[int, ...], axes: str) -> None:
    if tuple(actions.shape) != shape:
        raise ValueError(f"actions have shape {tuple(actions.shape)}, expected {shape} ({axes})")


def _is_float(xp: Any, values: Any) -> bool:
    return values.is_floating_point() if xp is not np else values.dtype.kind == "f"


def _agents_where_not(ok: Any, shape: tuple[int, ...], agents: list[str]) -> list[str]:
    """The agents (axis 1 of a ``(B, A, ...)`` mask) with a ``False`` anywhere."""
    per_agent = ok.reshape(shape[0], shape[1], -1).all(-1).all(0)
    return [agents[j] for j in range(shape[1]) if not bool(per_agent[j])]


def batched_actions(ops: Any, actions: Any, shape: tuple[int, ...], agents: list[str]) -> Any:
    """Check a batched action array of ``shape`` ``(num_envs, A, size)`` and clip it into ``[-1, 1]``.

    ``ops`` is the :class:`ArrayOps` of the simulation: the result is a new array of its
    library, dtype and device, whatever ``actions`` was (a torch tensor, a NumPy array, nested
    lists; integers or floats of any width, torch ``bfloat16`` included). Bools, complex
    numbers and strings are refused; NaN and infinities are refused naming the agents; finite
    values are clipped in their own precision before the cast, so ``1e39`` becomes 1, as in
    the ParallelEnvs.
    """
    values, xp = _checked_input(ops, "actions", actions)
    _check_shape(values, shape, f"num_envs, agents {agents}, action size")
    if not _is_float(xp, values):
        return ops.clip(ops.asarray(values), -1.0, 1.0)  # integers: finite in any float dtype
    finite = xp.isfinite(values)
    if not bool(finite.all()):
        bad = _agents_where_not(finite, shape, agents)
        raise ValueError(f"actions for agents {bad} contain NaN or infinite values")
    # the simulation's own clip where the library is its own (NumPy's ufunc is the fast one)
    clip = ops.clip if (xp is np) == (ops.name == "numpy") else xp.clip
    clipped = clip(values, -1.0, 1.0)
    return clipped if clipped.dtype == ops.dtype else ops.asarray(clipped)


def batched_discrete_actions(ops: Any, actions: Any, shape: tuple[int, ...], agents: list[str], n: int) -> Any:
    """Check batched discrete actions of ``shape`` ``(num_envs, A)``: integers in ``[0, n)``.

    Returns them as int64 in the simulation's library and device. Floats (even ``3.0``),
    bools, complex numbers and strings are refused, and so are out-of-range values, naming
    the agents that gave them.
    """
    values, xp = _checked_input(ops, "discrete actions", actions)
    _check_shape(values, shape, f"num_envs, agents {agents}")
    if _is_float(xp, values):
        raise ValueError(f"discrete actions must be integers in [0, {n}), got dtype {_dtype_name(values.dtype)}")
    in_range = (values >= 0) & (values < n)
    if not bool(in_range.all()):
        bad = _agents_where_not(in_range, shape, agents)
        low, high = int(values.min()), int(values.max())
        raise ValueError(f"discrete actions must lie in [0, {n}); agents {bad} gave values in {low}..{high}")
    return ops.asarray(values, dtype=ops.xp.int64)


def check_in_range(name: str, value: Any, low: float, high: float) -> float:
    """``value`` as a float if it is a finite real number in ``[low, high]``, else ``ValueError``.

    The message names the parameter, the range and an excerpt of the value:
    ``"RewardWeights.energy must lie in [0, 1000], got 1e+308"``.
    """
    number = check_finite_number(name, value)
    if not low <= number <= high:
        raise ValueError(f"{name} must lie in [{low:g}, {high:g}], got {excerpt(value)}")
    return number


def check_bounds(obj: Any, prefix: str | None = None) -> None:
    """``check_in_range`` for every field named in ``obj.BOUNDS`` (``{field: (low, high)}``),
    naming each as ``prefix + field`` (default ``"ClassName."``)."""
    prefix = f"{type(obj).__name__}." if prefix is None else prefix
    for name, (low, high) in obj.BOUNDS.items():
        check_in_range(f"{prefix}{name}", getattr(obj, name), low, high)
