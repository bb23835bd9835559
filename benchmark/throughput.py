"""Throughput of SoccerZoo's environments.

    python -m soccerzoo.benchmark.throughput vsss [--seconds 3] [--batch-sizes 64 1024 4096 16384]
                                                  [--threads 1 2] [--output FILE]
    python -m soccerzoo.benchmark.throughput corner_kick [--seconds 3] [--output FILE]
    python -m soccerzoo.benchmark.throughput full_match [--seconds 3] [--batch-sizes 64 1024 4096]
                                                        [--threads 1 2] [--output FILE]
    python -m soccerzoo.benchmark.throughput setplays [--seconds 3] [--half-time-s 300] [--output FILE]

``--output FILE`` (also ``--json``) writes the report as JSON as well: the machine (CPU, cores,
OS, versions, load average at the start), the date, the commit, the command, its settings and
every row. ``benchmark/results/`` holds committed reports, which the documentation's *Measured
performance* page renders.

For ``setplays``: how long generating the 382 synthetic demonstrations, organising them (the
seed's two-level fuzzy clustering with its search over C, 10 restarts each) and loading the
shipped artefact take; decisions per second of the set-play selection environment with
uniformly random valid clusters; and how long one match with set-play selection takes.

For ``full_match``: steps per second of the ParallelEnv with 22 and with 11 learning players
(random skills, and random continuous actions) and as a fraction of the API floor, the share
of a step spent in the simulation (the kernel call), how long one 10-minute match of two
built-in medium teams takes, and environment steps per second of the batched API (11 learning
players against the medium team) at each batch size and number of threads (``--threads``).

For ``corner_kick``: macro episodes per second (random and scripted actions, with and without
opponents, both finishes), continuous-mode steps per second, and where the time goes (cycles
per episode, physics steps in pybullet and rolled without it, pybullet's share of the time).

For ``vsss``:

* cold and warm start: seconds to import ``vsss_v0`` and take the first steps of every kernel
  in a fresh process, with an empty Numba cache (everything compiles) and with it filled;
* ``api-floor``: steps per second of a ParallelEnv with the same agents and spaces whose step
  only builds its dicts: what the PettingZoo API itself costs in Python;
* ``parallel_env``: steps per second of vsss_v0's PettingZoo environment with uniformly random
  actions (drawn beforehand, so sampling is not timed), episodes reset as they end, and as a
  fraction of the floor; where its step's time goes (action checks, the kernel call, the rest);
* ``batched_env``: environment steps per second (worlds x steps) of the batched API at each
  batch size and number of threads (``--threads``), random actions, automatic resets; on a
  machine with a CUDA GPU also with ``device="cuda"`` at 4,096 to 262,144 worlds.

Speed is measured here, never asserted in tests. BLAS and torch are held to a single thread
before they load, as a training loop on a 2-core machine would; the vsss kernels take the
threads they are given.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import contextlib  # noqa: E402
import datetime  # noqa: E402
import json  # noqa: E402
import platform  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

import numpy as np  # noqa: E402
from gymnasium import spaces  # noqa: E402
from pettingzoo import ParallelEnv  # noqa: E402

__all__ = [
    "FloorEnv",
    "bench_parallel",
    "bench_batched",
    "bench_macro",
    "pybullet_share",
    "full_match_kernel_share",
    "full_match_time",
    "main",
]


class FloorEnv(ParallelEnv):
    """The cheapest ParallelEnv with a given set of agents and spaces: the API's floor."""

    metadata = {"name": "api_floor"}

    def __init__(self, agents: list[str], obs_size: int, action_size: int = 2):
        self.possible_agents = list(agents)
        self.agents = []
        self._obs = np.zeros(obs_size, dtype=np.float32)
        box = spaces.Box(-1.0, 1.0, (obs_size,), np.float32)
        self.observation_spaces = {a: box for a in agents}
        self.action_spaces = {a: spaces.Box(-1.0, 1.0, (action_size,), np.float32) for a in agents}

    def observation_space(self, agent):
        return self.observation_spaces[agent]

    def action_space(self, agent):
        return self.action_spaces[agent]

    def reset(self, seed=None, options=None):
        self.agents = list(self.possible_agents)
        return {a: self._obs for a in self.agents}, {a: {} for a in self.agents}

    def step(self, actions):
        agents = self.agents
        return (
            {a: self._obs for a in agents},
            dict.fromkeys(agents, 0.0),
            dict.fromkeys(agents, False),
            dict.fromkeys(agents, False),
            {a: {} for a in agents},
        )


def bench_parallel(env: Any, seconds: float, seed: int = 0) -> float:
    """Steps per second of a ParallelEnv under random actions (every agent's action of one size,
    or one Discrete space)."""
    rng = np.random.default_rng(seed)
    space = env.action_space(env.possible_agents[0])
    if isinstance(space, spaces.Discrete):
        table = [[int(v) for v in row] for row in rng.integers(0, space.n, (4096, len(env.possible_agents)))]
    else:
        table = rng.uniform(-1.0, 1.0, (4096, len(env.possible_agents), space.shape[0])).astype(np.float32)
    env.reset(seed=seed)
    steps = 0
    start = time.perf_counter()
    deadline = start + seconds
    while time.perf_counter() < deadline:
        for _ in range(256):
            if not env.agents:
                env.reset()
            env.step(dict(zip(env.agents, table[steps % len(table)])))
            steps += 1
    return steps / (time.perf_counter() - start)


def bench_batched(make: Any, num_envs: int, seconds: float, seed: int = 0, skills: int = 0) -> float:
    """Environment steps per second (worlds x steps) of a batched environment (random wheel
    commands, or random integer skills in ``[0, skills)`` where ``skills`` > 0)."""
    import torch

    env = make(num_envs)
    env.reset(seed=seed)
    gen = torch.Generator().manual_seed(seed)
    if skills:
        actions = [torch.randint(0, skills, (num_envs, env.num_agents), generator=gen) for _ in range(16)]
    else:
        actions = [torch.rand(num_envs, env.num_agents, 2, generator=gen) * 2 - 1 for _ in range(16)]
    for a in actions[:3]:  # warm-up
        env.step(a)
    steps = 0
    start = time.perf_counter()
    deadline = start + seconds
    while time.perf_counter() < deadline or steps < 5:
        env.step(actions[steps % 16])
        steps += 1
    return steps * num_envs / (time.perf_counter() - start)


def _machine() -> dict[str, Any]:
    """What the measurement ran on: CPU model and cores, the OS, the versions that set the speed
    (Python, NumPy, Numba, torch and its threads, pybullet) and the load average before it started
    (the machine may be shared)."""
    from importlib import metadata

    from ..baselines.common.machine import cpu_model

    info: dict[str, Any] = {"cpu": cpu_model(), "cores": os.cpu_count(), "platform": platform.platform(),
                            "python": platform.python_version(), "numpy": np.__version__}  # fmt: skip
    for package in ("numba", "pybullet"):
        with contextlib.suppress(metadata.PackageNotFoundError):
            info[package] = metadata.version(package)
    try:
        import torch

        torch.set_num_threads(1)
        info["torch"] = torch.__version__
        info["torch_threads"] = torch.get_num_threads()
    except ImportError:
        pass
    if hasattr(os, "getloadavg"):
        info["load_average"] = [round(v, 2) for v in os.getloadavg()]  # 1, 5 and 15 minutes
    return info


def _commit() -> str:
    """The commit of the installed SoccerZoo (``+dirty`` if tracked files differ), or ``"unknown"``:
    provenance's one rule, never whatever repository surrounds the install."""
    from ..baselines.common.provenance import commit

    return commit()


def run_vsss(seconds: float, batch_sizes: list[int], threads: list[int], starts: bool = True) -> list[dict]:
    from soccerzoo.envs import vsss_v0

    rows = vsss_compile_times() if starts else []
    env = vsss_v0.parallel_env()
    floor_env = FloorEnv(env.possible_agents, env.observation_space(env.possible_agents[0]).shape[0])
    floor = bench_parallel(floor_env, seconds)
    rows.append({"name": "api-floor (dicts only)", "batch": 1, "rate": floor, "unit": "steps/s"})
    for name, kwargs in (("parallel_env", {}), ("parallel_env difficulty=0", {"difficulty": 0.0})):
        rate = bench_parallel(vsss_v0.parallel_env(**kwargs), seconds)
        rows.append({"name": name, "batch": 1, "rate": rate, "unit": "steps/s"})
        share = rate / floor
        rows.append({"name": f"{name}: fraction of the api-floor", "batch": 1, "rate": share, "unit": "fraction"})
    rows.extend(vsss_step_shares(seconds))
    try:
        import torch
    except ImportError:
        print("torch is not installed: skipping the batched API")
        return rows
    for n_threads in threads:
        for n in batch_sizes:
            rate = bench_batched(lambda k, t=n_threads: vsss_v0.batched_env(k, num_threads=t), n, seconds)
            rows.append({"name": f"batched_env num_threads={n_threads}", "batch": n, "rate": rate, "unit": "steps/s"})
    rows.extend(vsss_kernel_shares(4096, seconds))
    if torch.cuda.is_available():
        for n in (4096, 16384, 65536, 262144):
            rate = bench_batched(lambda k: vsss_v0.batched_env(k, device="cuda"), n, seconds)
            rows.append({"name": "batched_env device=cuda", "batch": n, "rate": rate, "unit": "steps/s"})
    return rows


_COMPILE_SCRIPT = """
import time
import numpy as np, torch
start = time.perf_counter()
from soccerzoo.envs import vsss_v0
from soccerzoo.envs.vsss import scripted_attacker
imported = time.perf_counter()
env = vsss_v0.parallel_env()
obs, _ = env.reset(seed=0)
env.step({"blue_0": scripted_attacker(obs["blue_0"])})
env.state()
batch = vsss_v0.batched_env(128, num_threads=2)
batch.reset(seed=0)
batch.step(torch.zeros(128, 1, 2))
batch.state()
print(imported - start, time.perf_counter() - start)
"""


def vsss_compile_times() -> list[dict[str, Any]]:
    """Seconds to import vsss_v0 (NumPy and torch already imported) and run its first steps
    (ParallelEnv, scripted attacker, a threaded batch): cold (an empty Numba cache, everything
    compiles) and warm (cached)."""
    import subprocess
    import sys
    import tempfile

    rows = []
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        for kind in ("cold", "warm"):
            out = subprocess.run([sys.executable, "-c", _COMPILE_SCRIPT], env=env, capture_output=True, text=True,
                                 check=True, timeout=600)  # fmt: skip
            imported, first_steps = (float(v) for v in out.stdout.split())
            rows.append({"name": f"{kind} start: import vsss_v0", "batch": 1, "rate": imported, "unit": "s"})
            rows.append({"name": f"{kind} start: import and first steps of every kernel", "batch": 1,
                         "rate": first_steps, "unit": "s"})  # fmt: skip
    return rows


def vsss_kernel_shares(num_worlds: int, seconds: float) -> list[dict[str, Any]]:
    """Where the step kernel's time goes, one thread, in a batch of ``num_worlds`` at difficulty 1:
    the built-in team's decisions, the physics, the observations and the rest (rewards, ends of
    episodes, resets), each part timed alone on the same worlds, as nanoseconds per world-step."""
    from numba import njit

    from soccerzoo.envs import vsss_v0
    from soccerzoo.envs.vsss import kernels

    @njit
    def decisions(robots, ball, world, fp, scratch):
        for w in range(robots.shape[0]):
            for i in range(1, 6):
                scratch[w, i, 7], scratch[w, i, 8] = kernels.builtin_wheels(robots, ball, world, fp, i, w)

    @njit
    def physics(robots, ball, world, scratch, fp, ip):
        for w in range(robots.shape[0]):
            kernels.world_physics(robots, ball, world, scratch, fp, ip, w)

    @njit
    def observations(robots, ball, fp, ip, out):
        for w in range(robots.shape[0]):
            kernels.observe_world(robots, ball, fp, ip, w, out, 0)

    env = vsss_v0.batched_env(num_worlds, num_threads=1)
    env.reset(seed=0)
    for _ in range(50):  # into play: robots moving, contacts happening
        env.step(np.zeros((num_worlds, 1, 2), np.float32))
    sim = env.unwrapped.simulation if hasattr(env, "unwrapped") else env.simulation
    out = np.empty((num_worlds, 1, sim.observation_size), np.float32)
    actions = np.zeros((num_worlds, 1, 2), np.float32)

    def ns_per_world(fn: Any, *args: Any) -> float:
        fn(*args)  # compiles
        calls, start = 0, time.perf_counter()
        while time.perf_counter() - start < seconds / 4 or calls < 3:
            fn(*args)
            calls += 1
        return (time.perf_counter() - start) / calls / num_worlds * 1e9

    whole = ns_per_world(sim.step_arrays, actions)
    parts = {
        "built-in team": ns_per_world(decisions, sim.robots, sim.ball, sim.world, sim.fp, sim.scratch),
        "physics (2 sub-steps)": ns_per_world(physics, sim.robots, sim.ball, sim.world, sim.scratch, sim.fp, sim.ip),
        "observations": ns_per_world(observations, sim.robots, sim.ball, sim.fp, sim.ip, out),
    }
    parts["rewards, episode ends, resets, call"] = max(whole - sum(parts.values()), 0.0)
    unit = "ns/world-step"
    rows = [{"name": "batched_env step kernel, one thread", "batch": num_worlds, "rate": whole, "unit": unit}]
    return rows + [{"name": f"  of which {k}", "batch": num_worlds, "rate": v, "unit": unit} for k, v in parts.items()]


def vsss_step_shares(seconds: float) -> list[dict[str, Any]]:
    """Where a ParallelEnv step's time goes: checking the action dict, the kernel call (with its
    output arrays), and the rest (building PettingZoo's dicts), as fractions of a step."""
    from soccerzoo.envs import vsss_v0
    from soccerzoo.envs.engine.validation import dict_actions

    env = vsss_v0.parallel_env(max_cycles=10**9)
    env.reset(seed=0)
    actions = {"blue_0": np.array([0.3, 0.8], dtype=np.float32)}
    checked = dict_actions(actions, env.agents, (2,))[None]
    sim = env.unwrapped.simulation

    def per_call(fn: Any) -> float:
        calls, start = 0, time.perf_counter()
        while time.perf_counter() - start < seconds / 3:
            for _ in range(256):
                fn()
            calls += 256
        return (time.perf_counter() - start) / calls

    step = per_call(lambda: env.step(actions) if env.agents else env.reset())  # a goal ends the episode
    check = per_call(lambda: dict_actions(actions, env.agents, (2,)))
    kernel = per_call(lambda: sim.step_arrays(checked))
    shares = {"action checks": check, "kernel call": kernel, "dicts and the rest": max(step - check - kernel, 0.0)}
    return [{"name": f"parallel_env step share: {k}", "batch": 1, "rate": v / step, "unit": "fraction"}
            for k, v in shares.items()]  # fmt: skip


def bench_macro(env: Any, seconds: float, policy: str, seed: int = 0) -> tuple[float, dict[str, float]]:
    """Macro episodes per second of a corner-kick env, and per-episode counters."""
    from soccerzoo.envs import corner_kick_v0

    rng = np.random.default_rng(seed)
    sim = env.unwrapped._sim if hasattr(env, "unwrapped") else env._sim
    before = dict(sim.counters)
    episodes, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        obs, _ = env.reset(seed=seed + episodes)
        if policy == "scripted":
            actions = corner_kick_v0.scripted_actions(obs, env.config)
        else:
            actions = corner_kick_v0.random_actions(env, rng)
        env.step(actions)
        episodes += 1
    rate = episodes / (time.perf_counter() - start)
    per_episode = {k: (sim.counters[k] - before[k]) / episodes for k in sim.counters}
    return rate, per_episode


def pybullet_share(env: Any, episodes: int = 100) -> float:
    """Fraction of a macro episode's time spent in ``pybullet.stepSimulation``."""
    from soccerzoo.envs import corner_kick_v0

    scene = env._sim.scene
    real = scene.pb
    spent = [0.0]

    class Timed:  # forwards everything to pybullet, timing stepSimulation
        def __getattr__(self, name: str) -> Any:
            return getattr(real, name)

        def stepSimulation(self, **kwargs: Any) -> Any:  # noqa: N802 (pybullet's name)
            t = time.perf_counter()
            out = real.stepSimulation(**kwargs)
            spent[0] += time.perf_counter() - t
            return out

    scene.pb = Timed()
    rng = np.random.default_rng(0)
    try:
        start = time.perf_counter()
        for i in range(episodes):
            env.reset(seed=i)
            env.step(corner_kick_v0.random_actions(env, rng))
        total = time.perf_counter() - start
    finally:
        scene.pb = real
    return spent[0] / total


FULL_DEFENCE = {"goalkeeper": True, "n_defenders": 4}


def run_corner_kick(seconds: float) -> list[dict[str, Any]]:
    from soccerzoo.envs import corner_kick_v0

    rows = []
    cases = [
        ("macro, random actions", {}, "random"),
        ("macro, scripted set play", {}, "scripted"),
        ("macro tap_in, scripted", {"finish": "tap_in"}, "scripted"),
        ("macro, keeper + 4 defenders, random", FULL_DEFENCE, "random"),
        ("macro, keeper + 4 defenders, scripted", FULL_DEFENCE, "scripted"),
    ]
    for name, kwargs, policy in cases:
        env = corner_kick_v0.parallel_env(**kwargs)
        rate, counts = bench_macro(env, seconds, policy)
        rows.append({"name": name, "batch": 1, "rate": rate, "unit": "episodes/s", **counts})
        env.close()
    continuous = (("continuous, random actions", {}), ("continuous, keeper + 4 defenders", FULL_DEFENCE))
    for name, kwargs in continuous:
        env = corner_kick_v0.parallel_env(mode="continuous", **kwargs)
        rows.append({"name": name, "batch": 1, "rate": bench_parallel(env, seconds), "unit": "steps/s"})
        env.close()
    floor_env = corner_kick_v0.parallel_env(mode="continuous")
    floor = FloorEnv(floor_env.possible_agents, floor_env.observation_space("crosser").shape[0], action_size=5)
    rows.append({"name": "api-floor (dicts only)", "batch": 1, "rate": bench_parallel(floor, seconds),
                 "unit": "steps/s"})  # fmt: skip
    env = corner_kick_v0.parallel_env()
    rows.append({"name": "macro, random: share in pybullet.stepSimulation", "batch": 1,
                 "rate": pybullet_share(env), "unit": "fraction"})  # fmt: skip
    return rows


def full_match_time(half_time_s: float = 300.0, seed: int = 0) -> tuple[float, dict[str, Any]]:
    """Seconds one match of two built-in medium teams takes (one world, a kernel call per cycle), and its statistics."""
    from soccerzoo.envs.full_match.config import FullMatchConfig
    from soccerzoo.envs.full_match.simulation import FullMatchSimulation

    sim = FullMatchSimulation(FullMatchConfig(controlled=(), half_time_s=half_time_s), 1)
    sim.seed(seed)
    sim.reset()
    sim.step()  # compiled (or loaded from the cache) before the clock starts
    sim.seed(seed)
    sim.reset()
    start = time.perf_counter()
    while not sim.step().done[0]:
        pass
    return time.perf_counter() - start, sim.statistics(0)


def full_match_kernel_share(seconds: float, **kwargs: Any) -> float:
    """Fraction of a ParallelEnv step's time spent in the simulation's step (the kernel call and
    its arrays); the rest is the PettingZoo API: action checks, dicts, infos."""
    from soccerzoo.envs import full_match_v0

    env = full_match_v0.parallel_env(**kwargs)
    sim = env._sim
    step, spent = sim.step, [0.0]

    def timed(*args: Any) -> Any:
        t = time.perf_counter()
        try:
            return step(*args)
        finally:
            spent[0] += time.perf_counter() - t

    sim.step = timed
    rng = np.random.default_rng(0)
    actions = [{a: int(rng.integers(16)) for a in env.possible_agents} for _ in range(64)]
    env.reset(seed=0)
    steps, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds or steps < 5:
        if not env.agents:
            env.reset()
        env.step(actions[steps % 64])
        steps += 1
    return spent[0] / (time.perf_counter() - start)


def run_full_match(
    seconds: float, batch_sizes: list[int], threads: list[int], half_time_s: float = 300.0
) -> list[dict[str, Any]]:
    from soccerzoo.envs import full_match_v0

    rows = []
    floor = bench_parallel(FloorEnv(full_match_v0.parallel_env(controlled="all").possible_agents, 66), seconds)
    rows.append({"name": "api-floor, 22 agents (dicts only)", "batch": 1, "rate": floor, "unit": "steps/s"})
    for name, kwargs in (
        ("parallel_env, 22 agents, random skills", {"controlled": "all"}),
        ("parallel_env, 22 agents, continuous", {"controlled": "all", "action_type": "continuous"}),
        ("parallel_env, 11 agents v medium, random skills", {}),
    ):
        env = full_match_v0.parallel_env(**kwargs)
        rate = bench_parallel(env, seconds)
        rows.append({"name": name, "batch": 1, "rate": rate, "unit": "steps/s"})
        if kwargs.get("controlled") == "all":
            rows.append({"name": f"{name}: fraction of the api-floor", "batch": 1, "rate": rate / floor,
                         "unit": "fraction"})  # fmt: skip
    share = full_match_kernel_share(seconds, controlled="all")
    rows.append({"name": "22 agents, time in the simulation step", "batch": 1, "rate": share, "unit": "fraction"})
    took, stats = full_match_time(half_time_s)
    score = f"{stats['goals']['left']}-{stats['goals']['right']}"
    name = f"one match of two {half_time_s:g} s halves, built-in medium v medium ({score})"
    rows.append({"name": name, "batch": 1, "rate": took, "unit": "s"})
    try:
        import torch
    except ImportError:
        print("torch is not installed: skipping the batched API")
        return rows
    for n_threads in threads:
        for n in batch_sizes:
            rate = bench_batched(lambda k, t=n_threads: full_match_v0.batched_env(k, num_threads=t), n, seconds,
                                 skills=16)  # fmt: skip
            rows.append({"name": f"batched_env 11 agents v medium, num_threads={n_threads}", "batch": n,
                         "rate": rate, "unit": "env-steps/s"})  # fmt: skip
    del torch
    return rows


def selection_rate(seconds: float, seed: int = 0, **kwargs: Any) -> tuple[float, float]:
    """``(decisions/s, cycles/s)`` of the set-play selection environment, random valid clusters."""
    from soccerzoo.envs import full_match_v0

    env = full_match_v0.parallel_env(control="setplay", **kwargs)
    rng = np.random.default_rng(seed)
    _, infos = env.reset(seed=seed)
    decisions, cycles, episode = 0, 0, 0
    start = time.perf_counter()
    while time.perf_counter() - start < seconds:
        if not env.agents:
            cycles += env._sim.cycle
            episode += 1
            _, infos = env.reset(seed=seed + episode)
        mask = infos["left_selector"]["action_mask"]
        action = int(rng.choice(np.flatnonzero(mask))) if mask.any() else 0
        _, _, _, _, infos = env.step({"left_selector": action})
        decisions += 1
    took = time.perf_counter() - start
    return decisions / took, (cycles + env._sim.cycle) / took


def run_setplays(seconds: float, half_time_s: float) -> list[dict[str, Any]]:
    from soccerzoo.envs import full_match_v0
    from soccerzoo.envs.full_match.setplays.artefact import load_clustering
    from soccerzoo.envs.full_match.setplays.generator import generate_demonstrations
    from soccerzoo.envs.full_match.setplays.organise import organise

    rows = []
    start = time.perf_counter()
    plays = generate_demonstrations(382, 0)
    rows.append({"name": "generate 382 demonstrations", "batch": 1, "rate": time.perf_counter() - start, "unit": "s"})
    plays.sort(key=lambda sp: sp.name)  # the order `soccerzoo setplays cluster` reads a folder in
    start = time.perf_counter()
    clustering = organise(plays)
    took = time.perf_counter() - start
    name = f"organise 382 set plays (two levels, C search, 10 restarts): C* = {clustering.num_clusters}"
    rows.append({"name": name, "batch": 1, "rate": took, "unit": "s"})
    start = time.perf_counter()
    load_clustering()
    rows.append({"name": "load the shipped artefact", "batch": 1, "rate": time.perf_counter() - start, "unit": "s"})
    decisions, cycles = selection_rate(seconds)
    name = "selection env, random clusters"
    rows.append({"name": f"{name}: decisions", "batch": 1, "rate": decisions, "unit": "steps/s"})
    rows.append({"name": f"{name}: match cycles", "batch": 1, "rate": cycles, "unit": "cycles/s"})
    env = full_match_v0.parallel_env(control="setplay", half_time_s=half_time_s)
    rng = np.random.default_rng(0)
    start = time.perf_counter()
    _, infos = env.reset(seed=0)
    steps = 0
    while env.agents:
        mask = infos["left_selector"]["action_mask"]
        _, _, _, _, infos = env.step({"left_selector": int(rng.choice(np.flatnonzero(mask))) if mask.any() else 0})
        steps += 1
    took = time.perf_counter() - start
    name = f"one match of two {half_time_s:g} s halves with set-play selection ({steps} decisions)"
    rows.append({"name": name, "batch": 1, "rate": took, "unit": "s"})
    return rows


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m soccerzoo.benchmark.throughput", description=__doc__.splitlines()[0]
    )
    parser.add_argument("env", choices=["vsss", "corner_kick", "full_match", "setplays"], help="what to measure")
    parser.add_argument("--seconds", type=float, default=3.0, help="time per measurement (default 3)")
    parser.add_argument("--batch-sizes", type=int, nargs="+", help="batch sizes (default: vsss 1 64 1024 4096 "
                        "16384, full_match 64 1024 4096)")  # fmt: skip
    parser.add_argument("--no-starts", action="store_true", help="vsss: skip the cold and warm start times")
    parser.add_argument("--threads", type=int, nargs="+", help="vsss, full_match: CPU threads of the batched API "
                        "(default: 1 and every core)")  # fmt: skip
    parser.add_argument("--half-time-s", type=float, default=300.0,
                        help="full_match, setplays: length of each half of the timed match (default 300)")  # fmt: skip
    parser.add_argument("--output", "--json", dest="output", type=Path, metavar="PATH",
                        help="also write the results to this JSON file (machine, date, commit, command, settings, "
                        "rows; the docs' Measured performance page renders benchmark/results/)")  # fmt: skip
    args = parser.parse_args(argv)
    if args.batch_sizes is None:
        args.batch_sizes = [64, 1024, 4096] if args.env == "full_match" else [64, 1024, 4096, 16384]
    if args.seconds <= 0 or any(n < 1 for n in args.batch_sizes):
        parser.error("--seconds and --batch-sizes must be positive")

    machine = _machine()
    started = datetime.datetime.now(datetime.UTC)
    print(f"machine: {machine}")
    threads = args.threads or sorted({1, os.cpu_count() or 1})
    if any(n < 1 for n in threads):
        parser.error("--threads must be positive")
    if args.env == "vsss":
        rows = run_vsss(args.seconds, args.batch_sizes, threads, starts=not args.no_starts)
    elif args.env == "full_match":
        if not args.half_time_s > 0:
            parser.error("--half-time-s must be positive")
        rows = run_full_match(args.seconds, args.batch_sizes, threads, args.half_time_s)
    elif args.env == "setplays":
        if not args.half_time_s > 0:
            parser.error("--half-time-s must be positive")
        rows = run_setplays(args.seconds, args.half_time_s)
    else:
        rows = run_corner_kick(args.seconds)
    width = max(len(r["name"]) for r in rows)
    print(f"{'what':<{width}}  {'batch':>6}  {'rate':>12}  unit")
    for r in rows:
        small = r["unit"] in ("fraction", "s") or r["rate"] < 100  # e.g. decisions/s: keep the decimals
        rate = f"{r['rate']:>12.3f}" if small else f"{r['rate']:>12,.0f}"
        extra = ""
        if "cycles" in r:
            extra = (f"   per episode: {r['cycles']:.0f} cycles, {r['bullet_steps']:.0f} pybullet steps, "
                     f"{r['rolled_steps']:.0f} rolled steps, {r['idle_cycles']:.0f} idle cycles")  # fmt: skip
        print(f"{r['name']:<{width}}  {r['batch']:>6}  {rate}  {r['unit']}{extra}")
    if args.output:
        settings = {"seconds": args.seconds}
        if args.env in ("vsss", "full_match"):
            settings["batch_sizes"] = args.batch_sizes
        if args.env in ("vsss", "full_match"):
            settings["threads"] = threads
        if args.env == "vsss":
            settings["starts"] = not args.no_starts
        if args.env in ("full_match", "setplays"):
            settings["half_time_s"] = args.half_time_s
        report = {
            "benchmark": "soccerzoo.benchmark.throughput",
            "env": args.env,
            "date": started.isoformat(timespec="seconds"),
            "took_s": round((datetime.datetime.now(datetime.UTC) - started).total_seconds(), 1),
            "commit": _commit(),
            "command": " ".join(
                ["python -m soccerzoo.benchmark.throughput", *(sys.argv[1:] if argv is None else argv)]
            ),
            "settings": settings,
            "machine": machine,
            "results": rows,
        }
        args.output.parent.mkdir(parents=True, exist_ok=True)
        tmp = args.output.with_suffix(args.output.suffix + ".tmp")
        tmp.write_text(json.dumps(report, indent=2) + "\n")
        tmp.replace(args.output)  # atomic: a crash never leaves half a file
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
