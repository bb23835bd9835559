"""Throughput of SoccerZoo's environments, on one thread.

    python -m soccerzoo.benchmark.throughput vsss [--seconds 3] [--batch-sizes 64 1024 4096]
                                                  [--backends numpy torch] [--json FILE]

Prints steps per second of

* ``api-floor``: a ParallelEnv with the same agents and spaces whose step only builds its
  dicts: what the PettingZoo API itself costs in Python;
* ``parallel_env``: vsss_v0's PettingZoo environment with uniformly random actions (drawn
  beforehand, so sampling is not timed), episodes reset as they end;
* ``batched_env``: environment steps per second (worlds x steps) of the batched API at each
  batch size and backend, random actions, automatic resets.

Speed is measured here, never asserted in tests. One thread: BLAS and torch are held to a
single thread before they load, as a training loop on a 2-core machine would.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import json  # noqa: E402
import platform  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

import numpy as np  # noqa: E402
from gymnasium import spaces  # noqa: E402
from pettingzoo import ParallelEnv  # noqa: E402

__all__ = ["FloorEnv", "bench_parallel", "bench_batched", "main"]


class FloorEnv(ParallelEnv):
    """The cheapest ParallelEnv with a given set of agents and spaces: the API's floor."""

    metadata = {"name": "api_floor"}

    def __init__(self, agents: list[str], obs_size: int):
        self.possible_agents = list(agents)
        self.agents = []
        self._obs = np.zeros(obs_size, dtype=np.float32)
        box = spaces.Box(-1.0, 1.0, (obs_size,), np.float32)
        self.observation_spaces = {a: box for a in agents}
        self.action_spaces = {a: spaces.Box(-1.0, 1.0, (2,), np.float32) for a in agents}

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
    """Steps per second of a ParallelEnv under random actions."""
    rng = np.random.default_rng(seed)
    table = rng.uniform(-1.0, 1.0, (4096, len(env.possible_agents), 2)).astype(np.float32)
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


def bench_batched(make: Any, num_envs: int, seconds: float, seed: int = 0) -> float:
    """Environment steps per second (worlds x steps) of a batched environment."""
    import torch

    env = make(num_envs)
    env.reset(seed=seed)
    gen = torch.Generator().manual_seed(seed)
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
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    info = {"cpu": cpu, "cores": os.cpu_count(), "python": platform.python_version(), "numpy": np.__version__}
    try:
        import torch

        torch.set_num_threads(1)
        info["torch"] = torch.__version__
        info["torch_threads"] = torch.get_num_threads()
    except ImportError:
        pass
    return info


def run_vsss(seconds: float, batch_sizes: list[int], backends: list[str]) -> list[dict[str, Any]]:
    from soccerzoo.envs import vsss_v0

    rows = []
    env = vsss_v0.parallel_env()
    floor = FloorEnv(env.possible_agents, env.observation_space(env.possible_agents[0]).shape[0])
    rows.append({"name": "api-floor (dicts only)", "batch": 1, "steps_per_s": bench_parallel(floor, seconds)})
    rows.append({"name": "parallel_env", "batch": 1, "steps_per_s": bench_parallel(env, seconds)})
    rows.append({"name": "parallel_env difficulty=0", "batch": 1,
                 "steps_per_s": bench_parallel(vsss_v0.parallel_env(difficulty=0.0), seconds)})  # fmt: skip
    try:
        import torch  # noqa: F401
    except ImportError:
        print("torch is not installed: skipping the batched API")
        return rows
    for backend in backends:
        for n in batch_sizes:
            rate = bench_batched(lambda k, b=backend: vsss_v0.batched_env(k, backend=b), n, seconds)
            rows.append({"name": f"batched_env backend={backend}", "batch": n, "steps_per_s": rate})
    return rows


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m soccerzoo.benchmark.throughput", description=__doc__.splitlines()[0]
    )
    parser.add_argument("env", choices=["vsss"], help="environment to measure")
    parser.add_argument("--seconds", type=float, default=3.0, help="time per measurement (default 3)")
    parser.add_argument("--batch-sizes", type=int, nargs="+", default=[1, 64, 1024, 4096, 16384])
    parser.add_argument("--backends", nargs="+", default=["numpy", "torch"], choices=["numpy", "torch"])
    parser.add_argument("--json", type=Path, help="also write the results to this JSON file")
    args = parser.parse_args(argv)
    if args.seconds <= 0 or any(n < 1 for n in args.batch_sizes):
        parser.error("--seconds and --batch-sizes must be positive")

    machine = _machine()
    print(f"machine: {machine}")
    rows = run_vsss(args.seconds, args.batch_sizes, args.backends)
    width = max(len(r["name"]) for r in rows)
    print(f"{'what':<{width}}  {'batch':>6}  {'steps/s':>12}")
    for r in rows:
        print(f"{r['name']:<{width}}  {r['batch']:>6}  {r['steps_per_s']:>12,.0f}")
    if args.json:
        tmp = args.json.with_suffix(args.json.suffix + ".tmp")
        tmp.write_text(json.dumps({"machine": machine, "env": args.env, "results": rows}, indent=2))
        tmp.replace(args.json)  # atomic: a crash never leaves half a file
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
