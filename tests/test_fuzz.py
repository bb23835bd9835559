"""Seeded fuzz tests of every environment through every API it has (issue 15, "Tests").

Environments: ``vsss_v0``, ``full_match_v0`` (players, and ``control="setplay"``) and
``corner_kick_v0`` (macro and continuous); APIs: PettingZoo's ParallelEnv, the batched torch
API (``vsss_v0`` and ``full_match_v0``) and the Gymnasium ids of ``envs/gymnasium_envs.py``.

Each case draws, from its own fixed seed, the environment's arguments (at random within their
documented ranges), reset seeds and options, and a sequence of actions in which valid ones
alternate with adversarial ones (NaN, infinities, huge finite values, wrong shapes and dtypes,
strings, missing, extra and unknown agents, NumPy scalars, lists, out-of-range and masked
discrete actions), plus invalid seeds and options, and calls out of order. It asserts:

* nothing raises but the documented errors: :data:`DOCUMENTED_ERRORS` for bad input (with a
  short message), :data:`ORDER_ERRORS` for calls out of order; what the documentation accepts
  is accepted, what it refuses is refused (:data:`ACCEPT`, :data:`REFUSE`, :data:`EITHER`);
* nothing non-finite in observations, rewards, states or infos; every observation inside its
  space; action masks binary, of the right shape and consistent with the infos;
* identical trajectories for identical seeds, and refused input changes nothing: a second,
  fresh environment sent only what the first one accepted gives the same hash of
  observations, rewards and ends.

A failing case names its test id, its seed and the event (``-k`` reruns it). The default suite
runs :data:`FAST` (a few cases per environment and API, short episodes: well under a minute);
``pytest -m slow tests/test_fuzz.py`` runs :data:`SLOW` (many more cases, longer episodes).
:func:`test_invalid_constructor_arguments_are_refused` fuzzes the constructors with invalid
arguments (wrong types, out of range, NaN, huge numbers, strings with control characters).
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import math
import numbers
import warnings
from collections.abc import Callable, Mapping
from typing import Any, NamedTuple

import gymnasium
import numpy as np
import pytest
import torch

from soccerzoo.envs import corner_kick_v0, full_match_v0, vsss_v0
from soccerzoo.envs.engine.validation import excerpt
from soccerzoo.envs.gymnasium_envs import register_gymnasium

torch.set_num_threads(1)

# -- the contract ---------------------------------------------------------------------------------
# The errors SoccerZoo documents for bad input (actions, arguments, seeds, options): anything
# else escaping an environment is a crash.
DOCUMENTED_ERRORS: tuple[type[BaseException], ...] = (ValueError, TypeError)
# ... and for calls out of order (step() or state() before reset(), step() after close()).
ORDER_ERRORS: tuple[type[BaseException], ...] = (RuntimeError,)
MAX_MESSAGE_CHARS = 1000  # messages quote short excerpts of what they refuse, never all of it
GYMNASIUM_SUFFIX = " was raised from the environment creator for "  # what Gymnasium's make adds

ACCEPT, REFUSE, EITHER = "accept", "refuse", "either"  # EITHER: refused, or accepted and then sound


class Input(NamedTuple):
    """Something sent to an environment: what it is, the value, what the docs expect, and the
    names a refusal must mention (the agent, the argument)."""

    label: str
    value: Any
    expect: str
    names: tuple[str, ...] = ()


@dataclasses.dataclass(frozen=True)
class Budget:
    """How much one fuzz case does."""

    cases: int  # cases (seeds) per environment and API
    steps: int  # environment steps per case (set-play selection: decisions)
    decisions: int  # steps of the set-play selection env (each is a few seconds of play)
    adversarial: float  # share of steps whose action is adversarial
    constructor_cases: int  # invalid constructor arguments tried per environment and seed


FAST = Budget(cases=2, steps=20, decisions=3, adversarial=0.35, constructor_cases=10)
SLOW = Budget(cases=12, steps=300, decisions=10, adversarial=0.25, constructor_cases=150)
SEEDS = (20261221, 7, 1999, 31337)  # the first FAST.cases of them in the default suite


def case_seeds(budget: Budget) -> list[int]:
    return list(SEEDS[: budget.cases]) if budget is FAST else [1000 + i for i in range(budget.cases)]


class Failures:
    """The contract breaches of one case, each once (by its kind), each with its event."""

    def __init__(self, case: str):
        self.case = case
        self.found: dict[str, str] = {}

    def add(self, kind: str, detail: str) -> None:
        self.found.setdefault(kind, detail)

    def check(self) -> None:
        if self.found:
            lines = "\n".join(f"  - {kind}: {detail}" for kind, detail in self.found.items())
            pytest.fail(f"{self.case}: {len(self.found)} contract breach(es):\n{lines}", pytrace=False)


def attempt(failures: Failures, label: str, expect: str, fn: Callable[[], Any], where: str = "",
            names: tuple[str, ...] = ()) -> tuple[bool, Any]:  # fmt: skip
    """``(accepted, result)`` of ``fn()``; a breach of ``expect`` or an undocumented error is
    recorded under ``label`` (what was sent), with ``where`` (when) in its detail. A refusal
    must name the problem: one of ``names`` (the argument, the agent), where given."""
    at = f"{where}: " if where else ""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # ignored reset options and the like warn, as documented
            result = fn()
    except DOCUMENTED_ERRORS as err:
        # Gymnasium appends " was raised from the environment creator for ID with kwargs (...)",
        # every keyword repeated: the length limit is on SoccerZoo's own message before that
        message = str(err).split(GYMNASIUM_SUFFIX)[0]
        if expect == ACCEPT:
            failures.add(f"refused valid input: {label}", f"{at}{type(err).__name__}: {excerpt(message, 300)}")
        elif not message.strip():
            failures.add(f"error without a message: {label}", f"{at}{type(err).__name__}")
        elif len(message) > MAX_MESSAGE_CHARS:
            failures.add(f"error message too long: {label}", f"{at}{len(message)} characters")
        elif names and not any(n in message for n in names):
            failures.add(f"error does not name {' or '.join(names)}: {label}", f"{at}{excerpt(message, 300)}")
        return False, None
    except Exception as err:  # noqa: BLE001 - anything else is what the fuzz looks for
        failures.add(f"undocumented {type(err).__name__}: {label}", f"{at}{excerpt(str(err), 300)}")
        return False, None
    if expect == REFUSE:
        failures.add(f"accepted invalid input: {label}", f"{at}no error")
    return True, result


def expect_order_error(failures: Failures, label: str, fn: Callable[[], Any]) -> None:
    try:
        fn()
    except ORDER_ERRORS as err:
        if not str(err).strip():
            failures.add(f"order error without a message: {label}", type(err).__name__)
        return
    except Exception as err:  # noqa: BLE001
        failures.add(f"{label} raised {type(err).__name__}, not {ORDER_ERRORS[0].__name__}", excerpt(str(err), 300))
        return
    failures.add(f"{label} did not raise", f"expected {ORDER_ERRORS[0].__name__}")


# -- checks of outputs ------------------------------------------------------------------------------
def non_finite(value: Any, path: str = "") -> list[str]:
    """Paths of the non-finite numbers in a nest of dicts, sequences, arrays and tensors."""
    if isinstance(value, torch.Tensor):
        if value.is_floating_point() or value.is_complex():
            return [] if bool(torch.isfinite(value).all()) else [path or "."]
        return []
    if isinstance(value, np.ndarray):
        if value.dtype.kind in "fc":
            return [] if bool(np.isfinite(value).all()) else [path or "."]
        if value.dtype == object:
            return [p for i, v in enumerate(value.ravel()) for p in non_finite(v, f"{path}[{i}]")]
        return []
    if isinstance(value, (bool, np.bool_, str, bytes)) or value is None:
        return []
    if isinstance(value, numbers.Number):
        return [] if math.isfinite(abs(complex(value))) else [path or "."]
    if isinstance(value, Mapping):
        return [p for k, v in value.items() for p in non_finite(v, f"{path}.{k}")]
    if isinstance(value, (list, tuple)):
        return [p for i, v in enumerate(value) for p in non_finite(v, f"{path}[{i}]")]
    return []


def check_finite(failures: Failures, what: str, value: Any, label: str) -> None:
    bad = non_finite(value)
    if bad:
        failures.add(f"non-finite {what}", f"{label}: at {bad[:3]}")


def check_in_space(failures: Failures, what: str, space: gymnasium.Space, value: Any, label: str) -> None:
    if not space.contains(value):
        shape = getattr(value, "shape", None)
        failures.add(f"{what} outside its space", f"{label}: {space} does not contain {excerpt(value)} (shape {shape})")


def check_mask(failures: Failures, mask: Any, n: int, label: str, *, some_allowed: bool | None) -> None:
    """A mask is int8 of shape (n,), 0 or 1; ``some_allowed`` says whether some action must be allowed."""
    ok = isinstance(mask, np.ndarray) and mask.shape == (n,) and mask.dtype == np.int8 and np.isin(mask, (0, 1)).all()
    if not ok:
        failures.add("malformed action mask", f"{label}: {excerpt(mask)}")
    elif some_allowed is not None and bool(mask.any()) != some_allowed:
        failures.add("action mask inconsistent", f"{label}: mask {mask.tolist()}, some action expected: {some_allowed}")


class Digest:
    """A running SHA-256 of a trajectory's outputs."""

    def __init__(self):
        self._h = hashlib.sha256()

    def add(self, *parts: Any) -> None:
        for part in parts:
            if isinstance(part, torch.Tensor):
                part = part.detach().cpu().contiguous().numpy()
            if isinstance(part, np.ndarray):
                self._h.update(f"{part.dtype}{part.shape}".encode())
                self._h.update(np.ascontiguousarray(part).tobytes())
            else:
                self._h.update(repr(part).encode())

    def hexdigest(self) -> str:
        return self._h.hexdigest()


# -- adversarial values ---------------------------------------------------------------------------
NAN, INF = float("nan"), float("inf")


def box_actions(rng: np.random.Generator, shape: tuple[int, ...]) -> list[tuple[str, Any, str]]:
    """Valid and adversarial actions for a ``Box(-1, 1, shape)``: ``(label, action, expectation)``."""
    v = rng.uniform(-1.2, 1.2, shape)  # a little outside [-1, 1]: clipped, as documented
    i = int(rng.integers(v.size))

    def with_value(x: float) -> np.ndarray:
        out = v.copy()
        out.flat[i] = x
        return out

    return [
        ("float64 array", v, ACCEPT),
        ("float32 array", v.astype(np.float32), ACCEPT),
        ("float16 array", v.astype(np.float16), ACCEPT),
        ("list", v.tolist(), ACCEPT),
        ("tuple", tuple(v.tolist()), ACCEPT),
        ("int array", np.round(v).astype(np.int64), ACCEPT),
        ("int list", [int(x) for x in np.round(v)], ACCEPT),
        ("non-contiguous view", np.repeat(v, 2)[::2], ACCEPT),
        ("huge finite 1e39", with_value(1e39), ACCEPT),
        ("huge finite -1e308", with_value(-1e308), ACCEPT),
        ("huge Python int 10**400 in a list", [10**400, *v.tolist()[1:]], EITHER),  # clipped, or refused: no crash
        ("torch tensor", torch.as_tensor(v), EITHER),
        ("datetime array", np.array(["2026-12-21"] * v.size, dtype="datetime64[D]").reshape(v.shape), REFUSE),
        ("NaN", with_value(NAN), REFUSE),
        ("+inf", with_value(INF), REFUSE),
        ("-inf", with_value(-INF), REFUSE),
        ("bool array", v > 0, REFUSE),
        ("complex array", v + 1j, REFUSE),
        ("complex list", [complex(x, 1.0) for x in v], REFUSE),
        ("string array", v.astype(str), REFUSE),
        ("list of strings", [str(x) for x in v], REFUSE),
        ("string", "0.5", REFUSE),
        ("object array with a non-number", np.array([*v.tolist()[:-1], object()], dtype=object), REFUSE),
        ("object array of floats", np.array(v.tolist(), dtype=object), EITHER),
        ("numpy scalar", np.float32(0.5), REFUSE),
        ("python float", 0.5, REFUSE),
        ("too short", v[:-1], REFUSE),
        ("too long", np.append(v, 0.0), REFUSE),
        ("2-D", v[None], REFUSE),
        ("empty", np.zeros(0), REFUSE),
        ("ragged list", [[0.1], [0.2, 0.3]], REFUSE),
        ("None", None, REFUSE),
        ("dict", {"x": 0.1}, REFUSE),
    ]


def _nested_with(nested: list, index: tuple, value: Any) -> list:
    """Nested lists with ``value`` at ``index``."""
    inner = nested
    for i in index[:-1]:
        inner = inner[i]
    inner[index[-1]] = value
    return nested


def discrete_actions(rng: np.random.Generator, n: int, mask: np.ndarray | None) -> list[tuple[str, Any, str]]:
    """Valid and adversarial actions for a ``Discrete(n)`` with the current ``mask`` (masked ones are valid)."""
    k = int(rng.integers(n))
    masked = [int(j) for j in np.flatnonzero(mask == 0)] if mask is not None else []
    out = [
        ("python int", k, ACCEPT),
        ("numpy int64", np.int64(k), ACCEPT),
        ("numpy int32", np.int32(k), ACCEPT),
        ("numpy uint8", np.uint8(k % 256), ACCEPT if k < 256 else REFUSE),
        ("0-d array", np.array(k), ACCEPT),
        ("-1", -1, REFUSE),
        ("n (one past the end)", n, REFUSE),
        ("numpy n", np.int64(n), REFUSE),
        ("2**70", 2**70, REFUSE),
        ("float", float(k), REFUSE),
        ("numpy float", np.float64(k), REFUSE),
        ("NaN", NAN, REFUSE),
        ("True", True, REFUSE),
        ("numpy bool", np.bool_(False), REFUSE),
        ("complex", complex(k, 0), REFUSE),
        ("string", str(k), REFUSE),
        ("list", [k], REFUSE),
        ("1-element array", np.array([k]), REFUSE),
        ("None", None, REFUSE),
    ]
    if masked:
        out.append(("masked action", masked[int(rng.integers(len(masked)))], ACCEPT))
    return out


BAD_SEEDS: list[tuple[str, Any]] = [
    ("True", True),
    ("False", False),
    ("list", [1, 2]),
    ("float", 1.5),
    ("integral float", 3.0),
    ("numpy float", np.float64(3)),
    ("NaN", NAN),
    ("string", "7"),
    ("empty string", ""),
    ("bytes", b"1"),
    ("-1", -1),
    ("2**64", 2**64),
    ("10**30", 10**30),
    ("object", object()),
]


def good_seed(rng: np.random.Generator, *, first: bool) -> tuple[str, Any]:
    """A valid seed; ``None`` (go on with the environment's generator) only after the ``first``
    reset, which must be seeded for the run to be reproducible."""
    x = int(rng.integers(2**31))
    seeds = [("int", x), ("numpy int64", np.int64(x)), ("numpy uint32", np.uint32(x)), ("None", None)]
    return seeds[int(rng.choice(3 if first else 4, p=[0.6, 0.25, 0.15] if first else [0.55, 0.2, 0.15, 0.1]))]


def _uniform(rng: np.random.Generator, low: float, high: float) -> float:
    return float(rng.uniform(low, high))


def _choice(rng: np.random.Generator, options: Any) -> Any:
    options = list(options)
    return options[int(rng.integers(len(options)))]


# -- drivers: one per API ---------------------------------------------------------------------------
class ParallelDriver:
    """PettingZoo ParallelEnv: dict actions, per-agent spaces, ``state()`` where there is one."""

    api = "parallel"

    def __init__(self, env: Any, *, reset_options: Callable[[np.random.Generator], list] | None = None,
                 mask_some_allowed: Callable[[dict], bool | None] | None = None, close_refuses_step=False):  # fmt: skip
        self.env = env
        self.reset_options = reset_options or (lambda rng: [])
        self.mask_some_allowed = mask_some_allowed or (lambda info: None)
        self.close_refuses_step = close_refuses_step
        self.masks: dict[str, np.ndarray] = {}

    @property
    def live(self) -> bool:
        return bool(self.env.agents)

    def reset(self, seed: Any, options: Any) -> Any:
        return self.env.reset(seed=seed, options=options)

    def step(self, actions: Any) -> Any:
        return self.env.step(actions)

    def state(self) -> Any:
        return self.env.state()

    def has_state(self) -> bool:
        return hasattr(self.env, "state_space")

    def close(self) -> None:
        self.env.close()

    def every_action(self, rng: np.random.Generator) -> dict:
        """Valid actions of every possible agent (for calls out of order)."""
        return {a: self.valid_action(rng, a) for a in self.env.possible_agents}

    def before_reset(self, failures: Failures, rng: np.random.Generator) -> None:
        expect_order_error(failures, "step() before reset()", lambda: self.env.step(self.every_action(rng)))
        if self.has_state():
            expect_order_error(failures, "state() before reset()", self.env.state)

    def valid_action(self, rng: np.random.Generator, agent: str) -> Any:
        space = self.env.action_space(agent)
        if isinstance(space, gymnasium.spaces.Discrete):
            return int(rng.integers(space.n))  # masked ones included: documented as valid
        return rng.uniform(-1.0, 1.0, space.shape).astype(np.float32)

    def actions(self, rng: np.random.Generator, adversarial: bool) -> tuple[str, Any, str]:
        agents = list(self.env.agents)
        valid = {a: self.valid_action(rng, a) for a in agents}
        if not adversarial:
            return "valid", valid, ACCEPT
        if rng.random() < 0.25:
            return self._dict_level(rng, valid)
        agent = _choice(rng, agents)
        space = self.env.action_space(agent)
        if isinstance(space, gymnasium.spaces.Discrete):
            options = discrete_actions(rng, int(space.n), self.masks.get(agent))
        else:
            options = box_actions(rng, space.shape)
        label, value, expect = _choice(rng, options)
        return Input(f"{label} for {agent}", {**valid, agent: value}, expect, (agent,))

    def _dict_level(self, rng: np.random.Generator, valid: dict) -> Input:
        agents = list(valid)
        some = _choice(rng, agents)
        others = {a: x for a, x in valid.items() if a != some}
        options = [
            Input("an agent missing", others, REFUSE, (some,)),
            Input("an unknown agent", {**valid, "nobody": valid[some]}, REFUSE, ("nobody",)),
            Input("an agent name with a NUL byte", {**others, some + "\x00": valid[some]}, REFUSE, (some,)),
            Input("a non-string key", {**valid, 0: valid[some]}, REFUSE),
            Input("no actions (empty dict)", {}, REFUSE),
            Input("a list instead of a dict", list(valid.values()), REFUSE),
            Input("None instead of a dict", None, REFUSE),
        ]
        finished = [a for a in self.env.possible_agents if a not in agents]
        if finished:
            options.append(Input("a finished agent", {**valid, finished[0]: valid[some]}, REFUSE, (finished[0],)))
        return _choice(rng, options)

    def check(self, failures: Failures, out: Any, label: str, *, after_reset: bool) -> None:
        env = self.env
        if after_reset:
            obs, infos = out
            rewards = terms = truncs = None
        else:
            obs, rewards, terms, truncs, infos = out
        for a, o in obs.items():
            check_finite(failures, "observation", o, f"{label} {a}")
            check_in_space(failures, "observation", env.observation_space(a), o, f"{label} {a}")
        for name, values in (("rewards", rewards), ("terminations", terms), ("truncations", truncs)):
            if values is None:
                continue
            if set(values) != set(obs):
                failures.add(f"{name} keys differ from the observations'", f"{label}: {sorted(values)} vs {sorted(obs)}")
            for a, x in values.items():
                if name == "rewards" and (isinstance(x, (bool, np.bool_)) or not isinstance(x, numbers.Real)):
                    failures.add("reward not a real number", f"{label} {a}: {excerpt(x)}")
                if name != "rewards" and not isinstance(x, (bool, np.bool_)):
                    failures.add(f"{name} not booleans", f"{label} {a}: {excerpt(x)}")
        check_finite(failures, "reward", rewards, label)
        check_finite(failures, "info value", infos, label)
        self.masks = {}
        for a, info in infos.items():
            if "action_mask" in info:
                check_mask(failures, info["action_mask"], int(env.action_space(a).n), f"{label} {a}",
                           some_allowed=self.mask_some_allowed(info))  # fmt: skip
                self.masks[a] = np.asarray(info["action_mask"])
        if self.has_state() and self.live:
            state = env.state()
            check_finite(failures, "state", state, label)
            check_in_space(failures, "state", env.state_space, state, label)

    def digest(self, digest: Digest, out: Any, *, after_reset: bool) -> None:
        obs = out[0]
        for a in sorted(obs):
            digest.add(a, np.asarray(obs[a]))
        if not after_reset:
            _, rewards, terms, truncs, _ = out
            digest.add([(a, float(rewards[a]), bool(terms[a]), bool(truncs[a])) for a in sorted(rewards)])


class GymDriver:
    """A Gymnasium id (``gymnasium.make``): one agent, a bare action."""

    api = "gymnasium"

    def __init__(self, env: Any, *, reset_options: Callable[[np.random.Generator], list] | None = None,
                 mask_some_allowed: Callable[[dict], bool | None] | None = None):  # fmt: skip
        self.env = env
        self.reset_options = reset_options or (lambda rng: [])
        self.mask_some_allowed = mask_some_allowed or (lambda info: None)
        self.close_refuses_step = False
        self.done = True
        self.mask: np.ndarray | None = None

    @property
    def live(self) -> bool:
        return not self.done

    def reset(self, seed: Any, options: Any) -> Any:
        out = self.env.reset(seed=seed, options=options)
        self.done = False
        return out

    def step(self, action: Any) -> Any:
        out = self.env.step(action)
        self.done = bool(out[2] or out[3])
        return out

    def has_state(self) -> bool:
        return False

    def before_reset(self, failures: Failures, rng: np.random.Generator) -> None:
        """Nothing: Gymnasium's OrderEnforcing wrapper refuses a step before reset itself."""

    def close(self) -> None:
        self.env.close()

    def actions(self, rng: np.random.Generator, adversarial: bool) -> tuple[str, Any, str]:
        space = self.env.action_space
        if isinstance(space, gymnasium.spaces.Discrete):
            options = discrete_actions(rng, int(space.n), self.mask)
            valid = int(rng.integers(space.n))
        else:
            options = box_actions(rng, space.shape)
            valid = rng.uniform(-1.0, 1.0, space.shape).astype(np.float32)
        if not adversarial:
            return "valid", valid, ACCEPT
        return _choice(rng, options)

    def check(self, failures: Failures, out: Any, label: str, *, after_reset: bool) -> None:
        obs, info = (out[0], out[1]) if after_reset else (out[0], out[4])
        check_finite(failures, "observation", obs, label)
        check_in_space(failures, "observation", self.env.observation_space, obs, label)
        if not after_reset:
            reward, terminated, truncated = out[1], out[2], out[3]
            if not isinstance(reward, float):
                failures.add("gymnasium reward not a float", f"{label}: {excerpt(reward)}")
            if not isinstance(terminated, bool) or not isinstance(truncated, bool):
                failures.add("gymnasium terminated/truncated not bools", f"{label}: {terminated!r}, {truncated!r}")
            check_finite(failures, "reward", reward, label)
        check_finite(failures, "info value", info, label)
        self.mask = None
        if "action_mask" in info:
            check_mask(failures, info["action_mask"], int(self.env.action_space.n), label,
                       some_allowed=self.mask_some_allowed(info))  # fmt: skip
            self.mask = np.asarray(info["action_mask"])
            from_method = self.env.unwrapped.action_masks()
            if not np.array_equal(from_method, self.mask.astype(bool)):
                failures.add("action_masks() differs from info['action_mask']", label)

    def digest(self, digest: Digest, out: Any, *, after_reset: bool) -> None:
        digest.add(np.asarray(out[0]))
        if not after_reset:
            digest.add(float(out[1]), bool(out[2]), bool(out[3]))


class BatchedDriver:
    """The batched torch API: ``(num_envs, agents, ...)`` actions, worlds restart by themselves."""

    api = "batched"

    def __init__(self, env: Any, *, discrete: bool, action_size: int, obs_bound: float, state_bound: float,
                 reset_options: Callable[[np.random.Generator], list]):  # fmt: skip
        self.env = env
        self.discrete, self.action_size = discrete, action_size
        self.obs_bound, self.state_bound = obs_bound, state_bound
        self.reset_options = reset_options
        self.close_refuses_step = False
        self.started = False

    @property
    def live(self) -> bool:
        return self.started

    @property
    def shape(self) -> tuple[int, ...]:
        base = (self.env.num_envs, self.env.num_agents)
        return base if self.discrete else (*base, self.action_size)

    def reset(self, seed: Any, options: Any) -> Any:
        out = self.env.reset(seed=seed, options=options)
        self.started = True
        return out

    def step(self, actions: Any) -> Any:
        return self.env.step(actions)

    def state(self) -> Any:
        return self.env.state()

    def has_state(self) -> bool:
        return True

    def before_reset(self, failures: Failures, rng: np.random.Generator) -> None:
        valid = self.actions(rng, adversarial=False)[1]
        expect_order_error(failures, "step() before reset()", lambda: self.env.step(valid))
        expect_order_error(failures, "state() before reset()", self.env.state)

    def close(self) -> None:
        self.env.close()

    def actions(self, rng: np.random.Generator, adversarial: bool) -> tuple[str, Any, str]:
        shape = self.shape
        if self.discrete:
            valid = torch.as_tensor(rng.integers(0, 16, shape), dtype=torch.int64)
            options = self._discrete_options(rng, valid)
        else:
            valid = torch.as_tensor(rng.uniform(-1.2, 1.2, shape), dtype=torch.float32)
            options = self._continuous_options(rng, valid)
        if not adversarial:
            return "valid", valid, ACCEPT
        return _choice(rng, options)

    @staticmethod
    def _at(valid: torch.Tensor, index: tuple, value: Any) -> torch.Tensor:
        out = valid.clone().to(torch.float64)
        out[index] = value
        return out

    def _continuous_options(self, rng: np.random.Generator, v: torch.Tensor) -> list[tuple[str, Any, str]]:
        index = tuple(int(rng.integers(n)) for n in v.shape)
        return [
            ("float64 tensor", v.to(torch.float64), ACCEPT),
            ("float16 tensor", v.to(torch.float16), ACCEPT),
            ("int64 tensor", v.round().to(torch.int64), ACCEPT),
            ("numpy float64", v.numpy().astype(np.float64), ACCEPT),
            ("nested lists", v.tolist(), ACCEPT),
            ("non-contiguous tensor", v.transpose(0, 1).contiguous().transpose(0, 1), ACCEPT),
            ("tensor that requires grad", v.clone().requires_grad_(True), ACCEPT),
            ("huge finite 1e39", self._at(v, index, 1e39), ACCEPT),
            ("huge finite -1e39 in a float64 numpy array", self._at(v, index, -1e39).numpy(), ACCEPT),
            ("huge Python int 10**400 in nested lists", _nested_with(v.tolist(), index, 10**400), EITHER),
            ("datetime array", np.zeros(v.shape, dtype="datetime64[s]"), REFUSE),
            ("bfloat16 tensor", v.to(torch.bfloat16), EITHER),
            ("NaN", self._at(v, index, NAN), REFUSE),
            ("+inf", self._at(v, index, INF), REFUSE),
            ("bool tensor", v > 0, REFUSE),
            ("bool numpy", v.numpy() > 0, REFUSE),
            ("complex tensor", v.to(torch.complex64), REFUSE),
            ("complex numpy", v.numpy() + 1j, REFUSE),
            ("numpy strings", v.numpy().astype(str), REFUSE),
            ("object array with a string", np.array(v.tolist(), dtype=object).reshape(-1)[:-1].tolist() + ["x"], REFUSE),
            ("missing world axis", v[0], REFUSE),
            ("extra axis", v[None], REFUSE),
            ("too few agents", v[:, :-1], REFUSE),
            ("a float", 0.5, REFUSE),
            ("None", None, REFUSE),
        ]

    def _discrete_options(self, rng: np.random.Generator, v: torch.Tensor) -> list[tuple[str, Any, str]]:
        index = tuple(int(rng.integers(n)) for n in v.shape)

        def at(value: int) -> torch.Tensor:
            out = v.clone()
            out[index] = value
            return out

        masked = torch.nonzero(self.env.action_mask() == 0) if self.started else torch.zeros((0, 3))
        options = [
            ("int32 tensor", v.to(torch.int32), ACCEPT),
            ("uint8 tensor", v.to(torch.uint8), ACCEPT),
            ("numpy int64", v.numpy(), ACCEPT),
            ("nested lists", v.tolist(), ACCEPT),
            ("-1", at(-1), REFUSE),
            ("16 (one past the end)", at(16), REFUSE),
            ("2**40", at(2**40), REFUSE),
            ("float tensor", v.to(torch.float32), REFUSE),
            ("bool tensor", v > 7, REFUSE),
            ("complex tensor", v.to(torch.complex64), REFUSE),
            ("numpy strings", v.numpy().astype(str), REFUSE),
            ("missing world axis", v[0], REFUSE),
            ("extra axis", v[..., None], REFUSE),
            ("an int", 3, REFUSE),
            ("None", None, REFUSE),
        ]
        if len(masked):
            w, a, k = (int(x) for x in masked[int(rng.integers(len(masked)))])
            out = v.clone()
            out[w, a] = k
            options.append(("masked action", out, ACCEPT))
        return options

    def check(self, failures: Failures, out: Any, label: str, *, after_reset: bool) -> None:
        env, b, n = self.env, self.env.num_envs, self.env.num_agents
        obs = out[0]
        self._check_obs(failures, obs, label, "observations")
        check_finite(failures, "info value", out[1] if after_reset else out[4], label)
        if not after_reset:
            _, reward, terminated, truncated, info = out
            if tuple(reward.shape) != (b, n):
                failures.add("batched rewards of the wrong shape", f"{label}: {tuple(reward.shape)}")
            check_finite(failures, "reward", reward, label)
            for name, t in (("terminated", terminated), ("truncated", truncated)):
                if t.dtype != torch.bool or tuple(t.shape) != (b,):
                    failures.add(f"batched {name} not a (num_envs,) bool tensor", f"{label}: {t.dtype} {tuple(t.shape)}")
            self._check_obs(failures, info["final_obs"], label, "final observations")
            if self.discrete:
                mask = info["action_mask"]
                ok = tuple(mask.shape) == (b, n, 16) and bool(((mask == 0) | (mask == 1)).all())
                if not ok or not bool((mask.sum(-1) > 0).all()):
                    failures.add("malformed batched action mask", f"{label}: shape {tuple(mask.shape)}")
                elif not torch.equal(mask, env.action_mask()):
                    failures.add("info['action_mask'] differs from action_mask()", label)
        state = env.state()
        if tuple(state.shape) != (b, env.state_size):
            failures.add("batched state of the wrong shape", f"{label}: {tuple(state.shape)}")
        check_finite(failures, "state", state, label)
        if bool((state.abs() > self.state_bound).any()):
            failures.add("batched state outside its bounds", f"{label}: max |x| {float(state.abs().max())}")

    def _check_obs(self, failures: Failures, obs: Any, label: str, what: str) -> None:
        env = self.env
        if not isinstance(obs, torch.Tensor) or tuple(obs.shape) != (env.num_envs, env.num_agents, env.observation_size):
            failures.add(f"batched {what} of the wrong type or shape", f"{label}: {excerpt(getattr(obs, 'shape', obs))}")
            return
        check_finite(failures, f"batched {what}", obs, label)
        if bool((obs.abs() > self.obs_bound).any()):
            failures.add(f"batched {what} outside their space", f"{label}: max |x| {float(obs.abs().max())}")

    def digest(self, digest: Digest, out: Any, *, after_reset: bool) -> None:
        digest.add(out[0])
        if not after_reset:
            digest.add(out[1], out[2], out[3])
        digest.add(self.env.state())


# -- the targets: an environment through one API, with its valid arguments --------------------------
@dataclasses.dataclass(frozen=True)
class Target:
    """One environment through one API: how to draw valid arguments and build a driver."""

    name: str
    draw: Callable[[np.random.Generator, Budget], dict]  # valid constructor arguments
    build: Callable[[dict], Any]  # arguments -> driver
    steps: Callable[[Budget], int] = lambda b: b.steps
    invalid: tuple[str, ...] = ()  # the tables of INVALID_ARGUMENTS that apply to its arguments


VSSS_ROBOTS = ("blue_0", "blue_1", "blue_2", "yellow_0", "yellow_1", "yellow_2")
WEIGHTS = ("ball_potential", "move", "energy", "goal")
LEVELS = ("weak", "medium", "strong")


def vsss_args(rng: np.random.Generator, budget: Budget, *, single: bool = False) -> dict:
    """Valid vsss_v0 arguments within their documented ranges (short episodes in the fast budget)."""
    n = 1 if single else int(rng.integers(1, 7))
    controlled = [VSSS_ROBOTS[i] for i in rng.permutation(6)[:n]]
    args: dict[str, Any] = {
        "controlled": controlled if rng.random() < 0.5 else tuple(controlled),
        "difficulty": _uniform(rng, 0.0, 1.0),
        "obs": _choice(rng, ("egocentric", "rsoccer")),
        "max_cycles": int(rng.integers(1, 40 if budget is FAST else 600)),
        "substeps": int(rng.integers(2, 5)),
    }
    if rng.random() < 0.5:
        args["reward_weights"] = {k: _uniform(rng, 0.0, 10.0) for k in WEIGHTS if rng.random() < 0.6}
    if rng.random() < 0.2:
        args["difficulty"] = _choice(rng, (0.0, 1.0, np.float64(0.5), 1))  # the bounds, a NumPy float, an int
    if rng.random() < 0.2:
        args["max_cycles"] = np.int64(args["max_cycles"])  # NumPy integers wherever Python ones are
    if rng.random() < 0.3:
        from soccerzoo.envs.vsss.config import BallSpec, RobotSpec

        args["robot"], args["ball"] = jittered(rng, RobotSpec()), jittered(rng, BallSpec())
    return args


def jittered(rng: np.random.Generator, spec: Any) -> Any:
    """``spec`` with every float field scaled by 0.9-1.1: physical constants near their defaults,
    well inside their documented ranges."""
    changes = {f.name: getattr(spec, f.name) * _uniform(rng, 0.9, 1.1) for f in dataclasses.fields(spec)
               if isinstance(getattr(spec, f.name), float)}  # fmt: skip
    return dataclasses.replace(spec, **changes)


def vsss_options(rng: np.random.Generator) -> list[tuple[str, Any, str]]:
    return [
        ("no options", None, ACCEPT),
        ("difficulty", {"difficulty": _uniform(rng, 0.0, 1.0)}, ACCEPT),
        ("difficulty as a NumPy float", {"difficulty": np.float32(_uniform(rng, 0.0, 1.0))}, ACCEPT),
        ("an unknown option (warns)", {"bogus": 1}, ACCEPT),
        ("difficulty NaN", {"difficulty": NAN}, REFUSE),
        ("difficulty 1.5", {"difficulty": 1.5}, REFUSE),
        ("difficulty as a string", {"difficulty": "0.5"}, REFUSE),
        ("options not a dict", "difficulty=0.5", REFUSE),
    ]


def full_match_args(rng: np.random.Generator, budget: Budget, *, single: bool = False) -> dict:
    """Valid full_match_v0 (control="players") arguments; short halves in the fast budget."""
    if single:
        controlled: Any = [f"{_choice(rng, ('left', 'right'))}_{int(rng.integers(11))}"]
    else:
        pick = rng.random()
        names = [f"{s}_{i}" for s in ("left", "right") for i in range(11)]
        subset = [names[i] for i in rng.permutation(22)[: int(rng.integers(1, 23))]]
        controlled = _choice(rng, ("left", "right", "all")) if pick < 0.5 else subset
    args = {
        "controlled": controlled,
        "action_type": _choice(rng, ("discrete", "continuous")),
        "opponent": _choice(rng, LEVELS),
        "team": _choice(rng, LEVELS),
        "half_time_s": _uniform(rng, 1.0, 2.0 if budget is FAST else 30.0),
        "k_nearest": int(rng.integers(1, 11)),
        "shaping": _uniform(rng, 0.0, 1.0),
        "goal_reward": _uniform(rng, 0.0, 2.0),
        "cycles_per_step": int(rng.integers(1, 3 if budget is FAST else 11)),
    }
    if rng.random() < 0.2:
        args["k_nearest"] = np.int64(args["k_nearest"])
    return args


def setplay_args(rng: np.random.Generator, budget: Budget, *, single: bool = False) -> dict:
    """Valid ``control="setplay"`` arguments (the shipped library, loaded once)."""
    return {
        "control": "setplay",
        "setplays": shipped_library(),
        "opponent": _choice(rng, LEVELS),
        "team": _choice(rng, LEVELS),
        "half_time_s": _uniform(rng, 1.0, 2.0 if budget is FAST else 30.0),
        "selection": _choice(rng, ("policy", "case_based")),
        "self_play": False if single else bool(rng.random() < 0.5),
        "min_decision_interval_s": _uniform(rng, 0.0, 5.0),
        "reward_dx_scale": _uniform(rng, 0.05, 1.0),
        "keep_case_history": bool(rng.random() < 0.5),
    }


@functools.lru_cache(maxsize=1)
def shipped_library() -> Any:
    from soccerzoo.envs.full_match.setplays.artefact import load_clustering

    return load_clustering(None)


def corner_kick_args(rng: np.random.Generator, budget: Budget, *, mode: str) -> dict:
    """Valid corner_kick_v0 arguments in ``mode`` (a short time limit in continuous mode)."""
    args: dict[str, Any] = {
        "mode": mode,
        "finish": _choice(rng, ("kick", "tap_in")),
        "side": _choice(rng, (None, 1, -1)),
        "n_defenders": int(rng.integers(0, 5)),
        "goalkeeper": bool(rng.random() < 0.5),
        "difficulty": _uniform(rng, 0.0, 1.0),
        "post_reward": _uniform(rng, 0.0, 1.0),
        "end_on_fall": _choice(rng, (None, True, False)),
        "kicker_reach": _uniform(rng, 0.5, 3.0),
        "physics_substeps": int(rng.integers(2, 5)),
    }
    if mode == "continuous":
        args["max_time"] = _uniform(rng, 0.1, 0.6 if budget is FAST else 10.0)
        args["shaping"] = _uniform(rng, 0.0, 1.0)
    elif rng.random() < 0.3:
        args["max_time"] = _uniform(rng, 2.0, 20.0)
    if rng.random() < 0.3:
        from soccerzoo.envs.engine.ball import ROBOCUP_BALL
        from soccerzoo.envs.engine.skills import NAO

        args["player"], args["ball"] = jittered(rng, NAO), jittered(rng, ROBOCUP_BALL)
    return args


def corner_kick_options(rng: np.random.Generator) -> list[tuple[str, Any, str]]:
    return [
        ("no options", None, ACCEPT),
        ("side", {"side": _choice(rng, (1, -1, None))}, ACCEPT),
        ("side 0", {"side": 0}, REFUSE),
        ("side as a string", {"side": "1"}, REFUSE),
        ("side True", {"side": True}, REFUSE),
        ("options not a dict", ["side", 1], REFUSE),
    ]


def generic_options(rng: np.random.Generator) -> list[tuple[str, Any, str]]:
    return [
        ("no options", None, ACCEPT),
        ("empty options", {}, ACCEPT),
        ("an unknown option (warns)", {"bogus": 1}, ACCEPT),
        ("options not a dict", 5, REFUSE),
    ]


def players_mask(info: dict) -> bool:
    return True  # moving is always possible: only the kick skills are ever masked


def selector_mask(info: dict) -> bool:
    return bool(info.get("deciding"))  # a selector may choose exactly when it is at a decision point


def _gym(env_id: str, args: dict) -> Any:
    """``gymnasium.make`` without Gymnasium's PassiveEnvChecker: in Gymnasium 1.4 a first reset that
    raises (a refused seed) leaves the checker without the data it compares the first step with,
    and every later step raises its own TypeError."""
    register_gymnasium()
    return gymnasium.make(env_id, disable_env_checker=True, **args)


def _vsss_gym_args(rng, budget):
    args = vsss_args(rng, budget, single=True)
    args["controlled"] = args["controlled"][0]
    return args


def _player_gym_args(rng, budget):
    args = full_match_args(rng, budget, single=True)
    args.pop("control", None)
    return args


def _selector_gym_args(rng, budget):
    args = setplay_args(rng, budget, single=True)
    del args["control"], args["self_play"]
    return args


def batched_options(known: dict[str, Callable[[np.random.Generator], Any]]) -> Callable:
    """Reset options of a batched env: ``None``, ``{}`` and its ``known`` ones; unknown keys are refused."""

    def options(rng: np.random.Generator) -> list[tuple[str, Any, str]]:
        out = [("no options", None, ACCEPT), ("empty options", {}, ACCEPT), ("an unknown option", {"bogus": 1}, REFUSE),
               ("options not a dict", [("bogus", 1)], REFUSE)]  # fmt: skip
        out += [(name, {name: draw(rng)}, ACCEPT) for name, draw in known.items()]
        return out

    return options


def _batched_vsss(args: dict) -> BatchedDriver:
    env = vsss_v0.batched_env(**args)
    difficulty = {"difficulty": lambda rng: _choice(rng, [_uniform(rng, 0, 1), rng.uniform(0, 1, env.num_envs)])}
    return BatchedDriver(env, discrete=False, action_size=2, obs_bound=float(env.single_observation_space.high.max()),
                         state_bound=1.2, reset_options=batched_options(difficulty))  # fmt: skip


def _batched_full_match(args: dict) -> BatchedDriver:
    env = full_match_v0.batched_env(**args)
    return BatchedDriver(env, discrete=env.single_action_space.shape == (), action_size=6, obs_bound=1.0,
                         state_bound=1.0, reset_options=batched_options({}))  # fmt: skip


def _batched_args(draw: Callable, backends: tuple[str, ...]) -> Callable:
    def args(rng, budget):
        out = draw(rng, budget)
        out["num_envs"] = int(rng.integers(1, 4 if budget is FAST else 17))
        out["backend"] = _choice(rng, backends)
        return out

    return args


TARGETS = [
    Target("vsss-parallel", vsss_args,
           lambda a: ParallelDriver(vsss_v0.parallel_env(**a), reset_options=vsss_options),
           invalid=("vsss", "render_mode")),
    Target("vsss-batched", _batched_args(vsss_args, ("auto", "numba")), _batched_vsss, invalid=("vsss", "batched")),
    Target("vsss-gymnasium", _vsss_gym_args,
           lambda a: GymDriver(_gym("soccerzoo/VSSSAttacker-v0", a), reset_options=vsss_options),
           invalid=("vsss", "vsss_gymnasium")),
    Target("full_match-parallel", full_match_args,
           lambda a: ParallelDriver(full_match_v0.parallel_env(**a), reset_options=generic_options,
                                    mask_some_allowed=players_mask), invalid=("full_match", "render_mode")),
    Target("full_match-batched", _batched_args(full_match_args, ("auto", "numba")), _batched_full_match,
           steps=lambda b: b.steps // 2, invalid=("full_match", "batched")),
    Target("full_match-gymnasium", _player_gym_args,
           lambda a: GymDriver(_gym("soccerzoo/FullMatchPlayer-v0", a), mask_some_allowed=players_mask),
           invalid=("full_match", "player_gymnasium")),
    Target("setplay-parallel", setplay_args,
           lambda a: ParallelDriver(full_match_v0.parallel_env(**a), reset_options=generic_options,
                                    mask_some_allowed=selector_mask), steps=lambda b: b.decisions,
           invalid=("setplay", "render_mode")),
    Target("setplay-gymnasium", _selector_gym_args,
           lambda a: GymDriver(_gym("soccerzoo/SetplaySelection-v0", a), mask_some_allowed=selector_mask),
           steps=lambda b: b.decisions, invalid=("setplay", "selector_gymnasium")),
    Target("corner_kick_macro-parallel", functools.partial(corner_kick_args, mode="macro"),
           lambda a: ParallelDriver(corner_kick_v0.parallel_env(**a), reset_options=corner_kick_options,
                                    close_refuses_step=True), steps=lambda b: max(4, b.steps // 4),
           invalid=("corner_kick", "render_mode")),
    Target("corner_kick_continuous-parallel", functools.partial(corner_kick_args, mode="continuous"),
           lambda a: ParallelDriver(corner_kick_v0.parallel_env(**a), reset_options=corner_kick_options,
                                    close_refuses_step=True), invalid=("corner_kick", "corner_kick_continuous")),
]  # fmt: skip


# -- one case ---------------------------------------------------------------------------------------
@dataclasses.dataclass
class Trajectory:
    digest: str
    accepted: list  # the events the environment accepted, in order: ("reset", seed, options) / ("step", actions)


def fuzz(target: Target, driver: Any, seed: int, budget: Budget, failures: Failures) -> Trajectory:
    """Drive a fresh environment (its ``driver``) with valid and adversarial input drawn from ``seed``."""
    rng = np.random.default_rng(seed)
    digest, accepted = Digest(), []
    try:
        driver.before_reset(failures, rng)
        for i in range(target.steps(budget)):
            if not driver.live:
                _fuzz_reset(driver, rng, digest, accepted, failures, f"before step {i}")
                if not driver.live:
                    continue
            adversarial = rng.random() < budget.adversarial
            label, actions, expect, names = Input(*driver.actions(rng, adversarial))
            ok, out = attempt(failures, f"step({label})", expect, lambda: driver.step(actions), f"step {i}", names)
            if ok:
                accepted.append(("step", actions))
                driver.check(failures, out, f"step {i} ({label})", after_reset=False)
                driver.digest(digest, out, after_reset=False)
        if driver.close_refuses_step and not driver.live:  # closed in mid-episode below
            attempt(failures, "reset before close()", ACCEPT, lambda: driver.reset(None, None))
    finally:
        driver.close()
    if driver.close_refuses_step:
        expect_order_error(failures, "step() after close()", lambda: driver.step(driver.every_action(rng)))
    return Trajectory(digest.hexdigest(), accepted)


def _fuzz_reset(driver: Any, rng: np.random.Generator, digest: Digest, accepted: list, failures: Failures,
                when: str) -> None:  # fmt: skip
    """Maybe a refused reset (a bad seed or bad options) first, then a valid one."""
    options = driver.reset_options(rng) or [("no options", None, ACCEPT)]
    good_options = [o for o in options if o[2] == ACCEPT]
    bad_options = [o for o in options if o[2] == REFUSE]
    if rng.random() < 0.4:
        if rng.random() < 0.6 or not bad_options:
            name, bad = BAD_SEEDS[int(rng.integers(len(BAD_SEEDS)))]
            label, call = f"reset(seed: {name})", functools.partial(driver.reset, bad, None)
        else:
            name, bad, _ = _choice(rng, bad_options)
            label, call = f"reset(options: {name})", functools.partial(driver.reset, 0, bad)
        attempt(failures, label, REFUSE, call, when)
    seed_name, seed = good_seed(rng, first=not accepted)
    option_name, opts, _ = _choice(rng, good_options)
    label = f"reset(seed: {seed_name}, options: {option_name})"
    ok, out = attempt(failures, label, ACCEPT, lambda: driver.reset(seed, opts), f"{when}, seed {seed!r}")
    label = f"{label} {when}"
    if ok:
        accepted.append(("reset", seed, opts))
        driver.check(failures, out, label, after_reset=True)
        driver.digest(digest, out, after_reset=True)


def replay(target: Target, args: dict, events: list, failures: Failures) -> str:
    """The hash of a fresh environment sent only ``events`` (all of which it must accept)."""
    driver = target.build(args)
    digest = Digest()
    try:
        for i, event in enumerate(events):
            label, where = f"replayed {event[0]}", f"event {i}"
            if event[0] == "reset":
                ok, out = attempt(failures, label, ACCEPT, lambda: driver.reset(event[1], event[2]), where)
            else:
                ok, out = attempt(failures, label, ACCEPT, lambda: driver.step(event[1]), where)
            if not ok:
                break
            driver.digest(digest, out, after_reset=event[0] == "reset")
    finally:
        driver.close()
    return digest.hexdigest()


def run_case(target: Target, seed: int, budget: Budget) -> None:
    rng = np.random.default_rng([seed, 1])
    args = target.draw(rng, budget)
    failures = Failures(f"{target.name} seed {seed} with {excerpt(args, 400)}")
    ok, driver = attempt(failures, "construction with valid arguments", ACCEPT, lambda: target.build(args))
    if ok:
        first = fuzz(target, driver, seed, budget, failures)
        if first.accepted and replay(target, args, first.accepted, failures) != first.digest:
            failures.add("trajectory differs", "the same seed and accepted input gave a different hash in a fresh "
                         "environment (a refused input changed the state, or the run is not deterministic)")  # fmt: skip
    failures.check()


def _cases(budget: Budget) -> list:
    return [pytest.param(t, s, id=f"{t.name}-{s}") for t in TARGETS for s in case_seeds(budget)]


@pytest.mark.parametrize(("target", "seed"), _cases(FAST))
def test_fuzz_actions_and_resets(target, seed):
    run_case(target, seed, FAST)


@pytest.mark.slow
@pytest.mark.parametrize(("target", "seed"), _cases(SLOW))
def test_fuzz_actions_and_resets_long(target, seed):
    run_case(target, seed, SLOW)


# -- invalid constructor arguments ------------------------------------------------------------------
class Lazy:
    """A value built when the case runs (a spec whose own constructor may refuse it)."""

    def __init__(self, label: str, make: Callable[[], Any]):
        self.label, self.make = label, make

    def __repr__(self) -> str:
        return self.label


def _spec(module: str, name: str, **fields: Any) -> Lazy:
    def make() -> Any:
        import importlib

        return getattr(importlib.import_module(f"soccerzoo.envs.{module}"), name)(**fields)

    lazy = Lazy(f"{name}({', '.join(f'{k}={v!r}' for k, v in fields.items())})", make)
    lazy.fields = tuple(fields)  # a refused spec is named by its field: "RobotSpec.radius must ..."
    return lazy


NOT_A_NUMBER = [NAN, INF, -INF, "1", None, [1.0], True, complex(1, 0)]  # refused wherever a number is asked for
NOT_AN_INT = [1.5, NAN, "2", None, True, [2], np.float64(2.0)]  # refused wherever an integer is asked for
NOT_A_BOOL = [1, 0, "True", None, np.float64(1.0)]
CONTROL_CHARACTERS = ["\x00", "\n", "\x1b[31m", "\t"]  # appended to a valid string: refused


def control_strings(valid: str) -> list[str]:
    return [valid + c for c in CONTROL_CHARACTERS] + ["", valid.upper(), valid + " "]


# Per table: argument -> [(value, expectation[, names])]. EITHER: the documentation sets no bound,
# so the value may be accepted, but then the environment must stay sound (finite, in its spaces).
# A refusal names the argument, the value, a key of a dict value or a field of a spec, or one of
# the entry's own ``names``.
INVALID_ARGUMENTS: dict[str, dict[str, list[tuple[Any, str]]]] = {
    "render_mode": {"render_mode": [(v, REFUSE) for v in ["rgb", "human\x00", 1, "rgb_array "]]},
    "vsss": {
        "controlled": [(v, REFUSE) for v in [(), [], "blue_9", ["blue_0", "blue_0"], [1], 5, None, ["blue_0\x00"],
                                              "blue_0\n", ["BLUE_0"]]],  # fmt: skip
        "difficulty": [(v, REFUSE) for v in [*NOT_A_NUMBER, -0.1, 1.1, 1e308, -1e-300]],
        "obs": [(v, REFUSE) for v in [*control_strings("egocentric"), None, 1]],
        "max_cycles": [(v, REFUSE) for v in [*NOT_AN_INT, 0, -1, 2**64, 10**30]],
        "reward_weights": [(v, REFUSE) for v in [{"goal": -1.0}, {"goal": NAN}, {"goal": INF}, {"energy": 1e308},
                                                  {"goal": 1e308}, {"bogus": 1.0}, {"goal\x00": 1.0}, "goal=1",
                                                  [1.0], {"goal": "1"}, {"goal": True}, {"goal": None},
                                                  {"BOUNDS": 1.0}]],  # fmt: skip
        "substeps": [(v, REFUSE) for v in [*NOT_AN_INT, 0, -1, 10**9]],
        "robot": [(v, REFUSE) for v in ["big", 1.0, _spec("vsss.config", "RobotSpec", radius=0.5),
                                         _spec("vsss.config", "RobotSpec", max_rpm=1e300),
                                         _spec("vsss.config", "RobotSpec", mass=NAN),
                                         _spec("vsss.config", "RobotSpec", acceleration=-1.0)]],  # fmt: skip
        "ball": [(v, REFUSE) for v in ["small", _spec("vsss.config", "BallSpec", radius=1.0),
                                        _spec("vsss.config", "BallSpec", mass=1e300),
                                        _spec("vsss.config", "BallSpec", restitution_wall=2.0)]],  # fmt: skip
        "bogus_keyword": [(1, REFUSE)],
    },
    "full_match": {
        "controlled": [(v, REFUSE) for v in ["", "middle", ["left_11"], ["left_0", "left_0"], [1], None, 5,
                                              "left\x00", ["left_0\n"], []]],  # fmt: skip
        "action_type": [(v, REFUSE) for v in [*control_strings("discrete"), None, 0]],
        "opponent": [(v, REFUSE) for v in [*control_strings("medium"), "hard", None, 1]],
        "team": [(v, REFUSE) for v in [*control_strings("weak"), None]],
        "half_time_s": [(v, REFUSE) for v in [*NOT_A_NUMBER, 0.0, 0.5, 3601.0, 1e308, -300.0]],
        "k_nearest": [(v, REFUSE) for v in [*NOT_AN_INT, 0, 11, -1, 2**64]],
        "shaping": [*((v, REFUSE) for v in NOT_A_NUMBER), (1e308, EITHER), (-1e308, EITHER)],
        "goal_reward": [*((v, REFUSE) for v in NOT_A_NUMBER), (1e308, EITHER)],
        "cycles_per_step": [(v, REFUSE) for v in [*NOT_AN_INT, 0, 51, -1, 10**9]],
        "bogus_keyword": [(1, REFUSE)],
    },
    "setplay": {
        "setplays": [(v, REFUSE) for v in ["/nonexistent/clusters.json", "clusters\x00.json", 5, [], b"\x00"]],
        "opponent": [(v, REFUSE) for v in [*control_strings("medium"), None, [], (), ["weak", "hard"], ("weak", 1),
                                           ["medium\x00"], {"weak": 1}]],  # fmt: skip
        "team": [(v, REFUSE) for v in [*control_strings("strong"), 2]],
        "half_time_s": [(v, REFUSE) for v in [*NOT_A_NUMBER, 0.0, 3601.0, 1e308]],
        "selection": [(v, REFUSE) for v in [*control_strings("policy"), "random", None]],
        "self_play": [(v, REFUSE) for v in NOT_A_BOOL],
        "keep_case_history": [(v, REFUSE) for v in NOT_A_BOOL],
        "min_decision_interval_s": [(v, REFUSE) for v in [*NOT_A_NUMBER, -1.0, 601.0, 1e308]],
        "reward_dx_scale": [(v, REFUSE) for v in [*NOT_A_NUMBER, 0.0, -1.0, 11.0, 1e308]],
        "control": [(v, REFUSE) for v in [*control_strings("setplay"), None]],
        "bogus_keyword": [(1, REFUSE)],
    },
    "corner_kick": {
        "mode": [(v, REFUSE) for v in [*control_strings("macro"), None, 1]],
        "finish": [(v, REFUSE) for v in [*control_strings("kick"), "shoot", None]],
        "side": [(v, REFUSE) for v in [0, 2, -2, 1.0, "1", True, np.float64(1.0), [1]]],
        "n_defenders": [(v, REFUSE) for v in [*NOT_AN_INT, -1, 5, 2**64]],
        "goalkeeper": [(v, REFUSE) for v in NOT_A_BOOL],
        "difficulty": [(v, REFUSE) for v in [*NOT_A_NUMBER, -0.1, 1.1, 1e308]],
        "post_reward": [*((v, REFUSE) for v in [*NOT_A_NUMBER, -0.5]), (1e308, EITHER)],
        "max_time": [(v, REFUSE) for v in [NAN, INF, "10", [1.0], True, 0.0, -1.0]],
        "end_on_fall": [(v, REFUSE) for v in NOT_A_BOOL if v is not None],  # None: the mode's default
        "kicker_reach": [*((v, REFUSE) for v in [*NOT_A_NUMBER, 0.0, -1.0]), (1e308, EITHER)],
        "physics_substeps": [(v, REFUSE) for v in [*NOT_AN_INT, 1, 17, 10**9]],
        "pitch": [(v, REFUSE) for v in ["robocup", None, 30.0]],
        "player": [(v, REFUSE) for v in ["nao", _spec("engine.skills", "PlayerSpec", run_speed=1e300),
                                          _spec("engine.skills", "PlayerSpec", height=1.0e3),
                                          _spec("engine.skills", "PlayerSpec", mass=NAN)]],  # fmt: skip
        "ball": [(v, REFUSE) for v in ["ball", _spec("engine.ball", "BallModel", radius=-1.0),
                                        _spec("engine.ball", "BallModel", mass=1e300)]],  # fmt: skip
        "bogus_keyword": [(1, REFUSE)],
    },
    "corner_kick_continuous": {"max_time": [(1e300, EITHER), (1e9, EITHER)], "shaping": [(-1.0, REFUSE), (NAN, REFUSE)]},
    "batched": {
        "num_envs": [(v, REFUSE) for v in [*NOT_AN_INT, 0, -1, 10**12, 2**64]],
        "backend": [(v, REFUSE) for v in [*control_strings("numpy"), "jax", None]],
        "device": [(v, REFUSE) for v in ["gpu", "cpu\x00", 5.5, "cpu\n", [0]]],
    },
    "vsss_gymnasium": {"controlled": [(v, REFUSE, ("exactly one agent",)) for v in [["blue_0", "blue_1"], "all"]]},
    "player_gymnasium": {"controlled": [(v, REFUSE, ("exactly one agent",)) for v in [["left_0", "left_1"], "left"]],
                         "control": [("setplay", REFUSE)]},  # fmt: skip
    "selector_gymnasium": {"self_play": [(True, REFUSE)], "control": [("players", REFUSE)]},
}


def constructor_cases(target: Target, rng: np.random.Generator, n: int) -> list[tuple[str, Any, str]]:
    """``n`` (argument, invalid value, expectation) drawn from the target's tables."""
    table = [(name, *entry) for key in target.invalid for name, entries in INVALID_ARGUMENTS[key].items()
             for entry in entries]  # fmt: skip
    return [table[int(i)] for i in rng.choice(len(table), size=min(n, len(table)), replace=False)]


def naming(name: str, value: Any, own: tuple[str, ...] = ()) -> tuple[str, ...]:
    """What a refusal of ``name=value`` may name to name the problem."""
    keys = tuple(text for k in value for text in (str(k), excerpt(k)[1:-1])) if isinstance(value, Mapping) else ()
    fields = getattr(value, "fields", ()) if isinstance(value, Lazy) else ()
    plain = (value,) if isinstance(value, str) and value else ()  # a path quoted as it is
    return (name, excerpt(value), *plain, *keys, *fields, *own)


def run_constructor_case(target: Target, seed: int, budget: Budget) -> None:
    rng = np.random.default_rng([seed, 2])
    failures = Failures(f"{target.name} constructor, seed {seed}")
    for name, value, expect, *own in constructor_cases(target, rng, budget.constructor_cases):
        args = target.draw(rng, budget)
        label = f"{name}={excerpt(value)}"

        def build(name=name, value=value, args=args):
            return target.build({**args, name: value.make() if isinstance(value, Lazy) else value})

        ok, driver = attempt(failures, label, expect, build, names=naming(name, value, *own))
        if ok:  # accepted (EITHER, or a breach already recorded): the environment must stay sound
            fuzz(target, driver, seed, Budget(1, 6, 1, 0.0, 0), failures)
    failures.check()


@pytest.mark.parametrize(("target", "seed"), _cases(FAST))
def test_invalid_constructor_arguments_are_refused(target, seed):
    run_constructor_case(target, seed, FAST)


@pytest.mark.slow
@pytest.mark.parametrize(("target", "seed"), _cases(SLOW))
def test_invalid_constructor_arguments_are_refused_long(target, seed):
    run_constructor_case(target, seed, SLOW)
