"""Evaluation: a policy plays whole episodes of the PettingZoo environment on held-out seeds.

One code path for trained policies and the reference policies (``random``, ``scripted``),
for training's periodic evaluations, ``soccerzoo evaluate`` and the leaderboard. Episode
``i`` is ``env.reset(seed=seed + i)``; training never uses these seeds (its environments
are seeded from ``train.seed``, evaluation from ``train.eval_seed``, one million apart by
default).

What an episode's record holds (:class:`~soccerzoo.baselines.metrics.EpisodeRecord`):

| env | return | success | team goal | time to goal | goals |
|---|---|---|---|---|---|
| vsss | mean over learning robots | their team scored, one of them touched the ball | their team scored | s to it | |
| corner_kick | kicker + crosser (each also in `extra`) | a goal | | s from the start | |
| full_match players | mean over learning players | won the match | | s to the first goal for | for, against |
| full_match setplay | the selector's | won the match | | | for, against |

A VSSS goal is a success only where a learning robot of the scoring team touched the ball in
the episode (``infos[agent]["touched"]``): built-in teammates score on their own, so a policy
that does nothing would otherwise "succeed" on some seeds. The team's goals, whoever scored
them, are ``team_goal`` (summarised as ``team_goal_rate``); ``time_to_goal`` is kept for the
successes only, so that ``time_to_goal_mean`` describes the learners' goals.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ...progress import tick
from ..metrics import EpisodeRecord, summarise_episodes
from .config import ENVS
from .envs import env_info, make_parallel_env

__all__ = [
    "Policy",
    "PolicySource",
    "run_episodes",
    "evaluate",
    "random_policy",
    "scripted_policy",
    "reference_policy",
    "resolve_policy",
]

Policy = Callable[[dict[str, np.ndarray], dict[str, dict]], dict[str, Any]]


def run_episodes(
    env_name: str,
    env_args: dict[str, Any],
    make_policy: Callable[[Any], Policy],
    *,
    episodes: int,
    seed: int,
    keep_ball_positions: bool = False,
    progress: str | None = None,
    leave: bool = True,
) -> list[EpisodeRecord]:
    """Play ``episodes`` episodes with seeds ``seed, seed + 1, ...``; one record each.

    ``make_policy(env)`` builds the policy for the environment instance (reference policies
    need its spaces or configuration). ``progress``: a progress bar over the episodes with this
    label (``leave=False``: it disappears when done).
    """
    from ...progress import progress_bar

    info = env_info(env_name, env_args)
    env = make_parallel_env(env_name, env_args)
    bar = progress_bar(episodes, progress, unit="episode", enabled=progress is not None, leave=leave)
    try:
        policy = make_policy(env)
        records = []
        for i in range(episodes):
            records.append(_episode(env, info.kind, policy, seed + i, keep_ball_positions, bar, (i, episodes)))
            bar.update(1)
        return records
    finally:
        bar.close()
        env.close()


def evaluate(
    env_name: str,
    env_args: dict[str, Any],
    make_policy: Callable[[Any], Policy],
    *,
    episodes: int,
    seed: int,
    final_difficulty: float | None = None,
    progress: str | None = None,
    leave: bool = True,
) -> dict[str, Any]:
    """The standard per-run metrics (:func:`~soccerzoo.baselines.metrics.summarise_episodes`);
    ``progress``, ``leave``: a labelled progress bar, as :func:`run_episodes`."""
    records = run_episodes(env_name, env_args, make_policy, episodes=episodes, seed=seed, progress=progress,
                           leave=leave)  # fmt: skip
    return summarise_episodes(records, final_difficulty=final_difficulty)


def _episode(env: Any, kind: str, policy: Policy, seed: int, keep_ball_positions: bool, bar: Any = None,
             which: tuple[int, int] = (0, 1)) -> EpisodeRecord:  # fmt: skip
    obs, infos = env.reset(seed=seed)
    agents = list(env.agents)
    returns = dict.fromkeys(agents, 0.0)
    # infos hold numbers only: outcomes, scores and match statistics are in env.details
    steps, goal_time, last_infos = 0, None, dict(_details(env, infos))
    dt = _step_seconds(env, kind)
    while env.agents:
        actions = policy(obs, infos)
        obs, rewards, terminations, truncations, infos = env.step(actions)
        steps += 1
        if bar is not None:
            tick(bar, steps, *which)
        for agent, reward in rewards.items():
            returns[agent] += float(reward)
        details = _details(env, infos)
        if details:
            last_infos = dict(details)
        if goal_time is None:
            goal_time = _goal_time(kind, details, steps, dt)
        if all(terminations.get(a, False) or truncations.get(a, False) for a in agents):
            break
    return _record(kind, agents, returns, steps, goal_time, last_infos, keep_ball_positions)


def _details(env: Any, infos: dict[str, dict]) -> dict[str, dict]:
    """The environment's ``details`` (SoccerZoo's envs), else its infos (any other ParallelEnv)."""
    return getattr(env, "details", infos)


def _step_seconds(env: Any, kind: str) -> float | None:
    if kind == "attacker":
        return env.unwrapped.config.control_dt
    if kind == "match":
        return 0.02 * env.unwrapped.config.cycles_per_step
    return None


def _goal_time(kind: str, infos: dict[str, dict], steps: int, dt: float | None) -> float | None:
    first = next(iter(infos.values()), {})
    if kind == "attacker" and first.get("scored", 0) > 0:
        return steps * dt
    if kind == "corner" and first.get("outcome") == "goal":
        return float(first["time"])
    if kind == "match" and first.get("score", (0, 0))[0] > 0:
        return steps * dt
    return None


def _record(
    kind: str,
    agents: list[str],
    returns: dict[str, float],
    steps: int,
    goal_time: float | None,
    infos: dict[str, dict],
    keep_ball_positions: bool,
) -> EpisodeRecord:
    first = infos.get(agents[0], {}) if infos else {}
    extra = {f"return_{a}": r for a, r in returns.items()} if len(agents) > 1 else {}
    if kind == "corner":
        return EpisodeRecord(
            ret=sum(returns.values()),
            length=steps,
            success=first.get("outcome") == "goal",
            time_to_goal=goal_time,
            extra=extra,
        )
    mean_return = float(np.mean([returns[a] for a in agents]))
    if kind == "attacker":
        team_goal = goal_time is not None
        # the goal ended the episode, so the last infos are the goal's: the scoring team's learners
        # have "scored" > 0, and "touched" covers the whole episode
        success = team_goal and any(infos[a]["scored"] > 0 and infos[a]["touched"] > 0 for a in agents)
        return EpisodeRecord(ret=mean_return, length=steps, success=success, team_goal=team_goal,
                             time_to_goal=goal_time if success else None)  # fmt: skip
    ours, theirs = first.get("score", (0, 0))
    if keep_ball_positions and "match" in first:
        extra["ball_positions"] = first["match"]["ball_positions"]
    if "opponent" in first:  # set-play selection: which level of a rotation the match was against
        extra["opponent"] = first["opponent"]
    return EpisodeRecord(
        ret=mean_return,
        length=steps,
        success=ours > theirs,
        time_to_goal=goal_time,
        goals_for=int(ours),
        goals_against=int(theirs),
        extra=extra,
    )


# -- reference policies --------------------------------------------------------------------
def random_policy(env: Any, seed: int = 0) -> Policy:
    """Uniform actions; for discrete actions uniform over the ones the action mask allows."""
    rng = np.random.default_rng(seed)

    def act(obs: dict[str, np.ndarray], infos: dict[str, dict]) -> dict[str, Any]:
        out = {}
        for agent in obs:
            space = env.action_space(agent)
            if hasattr(space, "n"):
                mask = infos.get(agent, {}).get("action_mask")
                allowed = np.flatnonzero(mask) if mask is not None and np.any(mask) else np.arange(space.n)
                out[agent] = int(rng.choice(allowed))
            else:
                out[agent] = rng.uniform(space.low, space.high).astype(np.float32)
        return out

    return act


def scripted_policy(env: Any) -> Policy:
    """The environment's hand-written reference (see each environment's docs)."""
    from . import scripted

    return scripted.for_env(env)


def reference_policy(name: str) -> Callable[[Any], Policy]:
    """``make_policy`` for ``"random"``, ``"scripted"`` or ``"casebased"`` (set-play selection's
    case-based choice over the whole library: an environment option, the actions are ignored)."""
    if name == "random":
        return random_policy
    if name in ("scripted", "casebased"):
        return scripted_policy
    raise ValueError(f"reference policy must be 'random', 'scripted' or 'casebased', got {name!r}")


@dataclass(frozen=True)
class PolicySource:
    """A policy to play with: the environment (a baselines name), its arguments, ``make_policy``,
    and the method it is (a checkpoint's algorithm or the reference policy's name)."""

    env: str
    env_args: dict[str, Any]
    make_policy: Callable[[Any], Any]
    label: str
    method: str


def resolve_policy(
    env: str | None, *, checkpoint: str | None = None, policy: str | None = None, env_args: dict | None = None
) -> PolicySource:
    """The policy of a checkpoint or a reference policy (``"random"``, ``"scripted"``) on ``env``,
    as ``soccerzoo evaluate`` builds them. A checkpoint plays the environment arguments its run
    evaluated on (``eval_env_args`` in its metadata: training's, with the curriculum's
    evaluation difficulty; checkpoints from before that record, training's), ``env_args`` on top.

    Raises ``ValueError`` naming what is missing or contradictory (and the baselines'
    ``CheckpointError`` for a checkpoint that cannot be loaded).
    """
    from .scripted import reference_env_args

    env_args = dict(env_args or {})
    if checkpoint is not None and policy is not None:
        raise ValueError("give a checkpoint or a reference policy, not both")
    if checkpoint is not None:
        from .policy import load_policy

        loaded, meta = load_policy(checkpoint, env=env)  # env, if given, must be the checkpoint's
        played = meta.get("eval_env_args", meta["env_args"])
        return PolicySource(meta["env"], {**played, **env_args}, lambda e: loaded,
                            f"{Path(checkpoint).name} ({meta['config']['algo']} on {meta['env']})",
                            meta["config"]["algo"])  # fmt: skip
    policy = policy or "scripted"
    if env is None:
        raise ValueError(f"the {policy} policy needs an environment (--env {'|'.join(ENVS)})")
    if env not in ENVS:
        raise ValueError(f"env must be one of {list(ENVS)}, got {env!r}")
    if policy != "random":
        env_args = reference_env_args(env, policy, env_args)
    return PolicySource(env, env_args, reference_policy(policy), f"{policy} policy on {env}", policy)
