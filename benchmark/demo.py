"""The README's demo: goal rates of the scripted attacker and of random play on vsss_v0."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from soccerzoo.envs import vsss_v0
from soccerzoo.envs.vsss import scripted_attacker

__all__ = ["EpisodeStats", "play_episodes", "play_episodes_detailed", "run_demo"]


@dataclass
class EpisodeStats:
    """Outcomes of one episode per world."""

    scored: float  # fraction of episodes the attacker's team scored
    conceded: float  # fraction it conceded
    timed_out: float  # fraction truncated at max_cycles
    mean_return: float
    mean_length: float
    env_steps: int


def play_episodes_detailed(policy: str, difficulty: float, worlds: int, seed: int = 0):
    """One episode in each of ``worlds`` batched worlds with ``"scripted"`` or ``"random"`` play.

    Returns ``(goal, returns, lengths, truncated, env_steps)``: per episode the goal signal
    (+1 blue scored, -1 conceded, 0 none), the return, the length and whether it timed out.
    """
    import torch

    if policy not in ("scripted", "random"):
        raise ValueError(f"policy must be 'scripted' or 'random', got {policy!r}")
    env = vsss_v0.batched_env(worlds, difficulty=difficulty)
    obs, _ = env.reset(seed=seed)
    gen = torch.Generator().manual_seed(seed)
    over = torch.zeros(worlds, dtype=torch.bool)
    goal = torch.zeros(worlds)
    returns = torch.zeros(worlds)
    lengths = torch.zeros(worlds, dtype=torch.long)
    truncated = torch.zeros(worlds, dtype=torch.bool)
    steps = 0
    while not over.all():
        if policy == "scripted":
            actions = scripted_attacker(obs)
        else:
            actions = torch.rand(worlds, 1, 2, generator=gen) * 2 - 1
        obs, _, term, trunc, info = env.step(actions)
        steps += worlds
        new = (term | trunc) & ~over
        goal[new] = info["goal"][new]
        returns[new] = info["episode_return"][new, 0]
        lengths[new] = info["episode_length"][new]
        truncated[new] = trunc[new]
        over |= new
    return goal.numpy(), returns.numpy(), lengths.numpy(), truncated.numpy(), steps


def play_episodes(policy: str, difficulty: float, worlds: int, seed: int = 0) -> EpisodeStats:
    """Summary of :func:`play_episodes_detailed`."""
    goal, returns, lengths, truncated, steps = play_episodes_detailed(policy, difficulty, worlds, seed)
    return EpisodeStats(
        scored=float(np.mean(goal > 0)),
        conceded=float(np.mean(goal < 0)),
        timed_out=float(np.mean(truncated)),
        mean_return=float(returns.mean()),
        mean_length=float(lengths.mean()),
        env_steps=steps,
    )


def run_demo(worlds: int, difficulties: list[float], seed: int = 0) -> None:
    from soccerzoo.envs.engine.batched import import_torch

    import_torch()  # the batched API needs torch: say which extra installs it before anything runs
    for d in difficulties:
        vsss_v0.parallel_env(difficulty=d)  # validates d with a clear message before anything runs
    print(f"vsss_v0: one episode in each of {worlds} worlds per row (blue_0 attacks; 1200-step limit)\n")
    header = (
        f"{'policy':<9} {'difficulty':>10} {'scored':>7} {'conceded':>8} {'timeout':>7} {'return':>8} {'length':>7}"
    )
    print(header)
    print("-" * len(header))
    start = time.perf_counter()
    total = 0
    for policy in ("scripted", "random"):
        for d in difficulties:
            st = play_episodes(policy, d, worlds, seed)
            total += st.env_steps
            print(
                f"{policy:<9} {d:>10.2f} {st.scored:>7.1%} {st.conceded:>8.1%} {st.timed_out:>7.1%} "
                f"{st.mean_return:>8.1f} {st.mean_length:>7.0f}"
            )
    elapsed = time.perf_counter() - start
    print(f"\n{total:,} environment steps in {elapsed:.1f} s ({total / elapsed:,.0f} steps/s, batched API)")
    # the same task through the PettingZoo API, one episode
    env = vsss_v0.parallel_env(difficulty=difficulties[0])
    obs, _ = env.reset(seed=seed)
    length = 0
    while env.agents:
        obs, _, _, _, infos = env.step({"blue_0": scripted_attacker(obs["blue_0"])})
        length += 1
    outcome = {1.0: "scored", -1.0: "conceded", 0.0: "no goal"}[infos["blue_0"]["scored"]]
    print(f"PettingZoo ParallelEnv, scripted attacker, difficulty {difficulties[0]:g}: {outcome} after {length} steps")
    run_corner_kick_demo(worlds, seed)


def run_corner_kick_demo(episodes: int, seed: int = 0) -> None:
    """Scripted set play and random actions on corner_kick_v0 (macro mode), if pybullet is installed."""
    from soccerzoo.envs.corner_kick.scene import import_pybullet

    try:
        import_pybullet()  # the one place pybullet is imported (without its build banner)
    except ImportError:
        print("\ncorner_kick_v0: skipped (needs pybullet: pip install 'soccerzoo[corner-kick]')")
        return
    from .corner_kick_reference import evaluate

    print(f"\ncorner_kick_v0 (macro mode): {episodes} set plays per row")
    header = f"{'policy':<9} {'defence':<24} {'goals':>6} {'kicker':>7} {'crosser':>8}"
    print(header)
    print("-" * len(header))
    start = time.perf_counter()
    for name, kwargs in (("none", {}), ("goalkeeper + 2 defenders", {"goalkeeper": True, "n_defenders": 2})):
        for policy in ("scripted", "random"):
            res = evaluate(kwargs, policy, episodes, seed)
            print(
                f"{policy:<9} {name:<24} {res['goal_rate']:>6.1%} {res['mean_reward']['kicker']:>7.2f} "
                f"{res['mean_reward']['crosser']:>8.2f}"
            )
    elapsed = time.perf_counter() - start
    print(f"\n{4 * episodes} set plays in {elapsed:.1f} s ({4 * episodes / elapsed:.0f} episodes/s)")
