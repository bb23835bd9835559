"""Checks of user input with errors that name the problem.

Actions: a wrong shape, NaN or infinity, or an unknown agent raises ``ValueError`` naming
the agent; finite values outside the action box are clipped, as Gymnasium users expect.
Parameters: a wrong type or value raises at construction, naming the parameter.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np

__all__ = [
    "excerpt",
    "check_finite_number",
    "check_int",
    "check_fields",
    "check_seed",
    "check_choice",
    "box_action",
    "dict_actions",
    "check_action_keys",
    "named_actions",
    "batched_actions",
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
    if not math.isfinite(value):
        raise ValueError(f"{name} must be finite, got {excerpt(value)}")
    return float(value)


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


def check_seed(seed: Any) -> int | None:
    """``seed`` as an ``int`` if it is ``None`` or a non-negative integer (not a bool), else ``ValueError``."""
    if seed is None:
        return None
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or seed < 0:
        raise ValueError(f"seed must be None or a non-negative integer, got {excerpt(seed)}")
    return int(seed)


def check_choice(name: str, value: Any, choices: Iterable[Any]) -> Any:
    """``value`` if it is one of ``choices``, else ``ValueError`` listing them."""
    choices = tuple(choices)
    if value not in choices:
        raise ValueError(f"{name} must be one of {list(choices)}, got {excerpt(value)}")
    return value


def box_action(agent: str, action: Any, shape: tuple[int, ...], low: float = -1.0, high: float = 1.0) -> np.ndarray:
    """One agent's action as a float32 array clipped into ``[low, high]``."""
    try:
        arr = np.asarray(action, dtype=np.float64)  # float64 first: huge finite values clip, not overflow
    except (TypeError, ValueError, OverflowError) as err:
        raise ValueError(f"action for agent {agent!r} is not numeric: {excerpt(action)}") from err
    if arr.shape != shape:
        raise ValueError(f"action for agent {agent!r} has shape {arr.shape}, expected {shape}")
    if not np.isfinite(arr).all():
        raise ValueError(f"action for agent {agent!r} contains NaN or infinite values: {arr.tolist()}")
    return np.minimum(np.maximum(arr, low), high).astype(np.float32)


def check_action_keys(actions: Any, agents: list[str]) -> None:
    """``ValueError`` unless ``actions`` is a dict with an entry for every live agent and no other."""
    if not isinstance(actions, Mapping):
        raise ValueError(f"actions must be a dict from agent name to action, got {type(actions).__name__}")
    if len(actions) != len(agents) or any(a not in actions for a in agents):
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
    """Stack a PettingZoo action dict into ``(len(agents), *shape)``, in ``agents`` order."""
    checked = named_actions(actions, agents, dict.fromkeys(agents, shape))
    out = np.empty((len(agents), *shape), dtype=np.float32)
    for i, agent in enumerate(agents):
        out[i] = checked[agent]
    return out


def batched_actions(ops: Any, actions: Any, shape: tuple[int, ...], agents: list[str]) -> Any:
    """Check a batched action array of ``shape`` and clip it into ``[-1, 1]``.

    ``ops`` is the :class:`ArrayOps` of the simulation: its type and device are enforced.
    """
    xp = ops.xp
    if ops.name == "torch":
        if not isinstance(actions, xp.Tensor):
            actions = xp.as_tensor(np.asarray(actions), dtype=ops.dtype, device=ops.device)
        elif actions.device != ops.device or actions.dtype != ops.dtype:
            actions = actions.to(device=ops.device, dtype=ops.dtype)
    else:
        actions = np.asarray(actions, dtype=ops.dtype)
    if tuple(actions.shape) != shape:
        raise ValueError(
            f"actions have shape {tuple(actions.shape)}, expected {shape} (num_envs, agents {agents}, wheels)"
        )
    finite = xp.isfinite(actions)
    if not bool(finite.all()):
        bad = finite.reshape(shape[0], shape[1], -1).all(-1)
        bad_agents = sorted({agents[j] for j in range(shape[1]) if not bool(bad[:, j].all())})
        raise ValueError(f"actions for agents {bad_agents} contain NaN or infinite values")
    return ops.clip(actions, -1.0, 1.0)


def check_in_range(name: str, value: Any, low: float, high: float) -> float:
    """``value`` as a float if it is a finite real number in ``[low, high]``, else ``ValueError``.

    The message names the parameter, the range and an excerpt of the value:
    ``"RewardWeights.energy must lie in [0, 1000], got 1e+308"``.
    """
    number = check_finite_number(name, value)
    if not low <= number <= high:
        raise ValueError(f"{name} must lie in [{low:g}, {high:g}], got {excerpt(value)}")
    return number
