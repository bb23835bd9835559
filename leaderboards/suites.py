"""Suites: which tracks, how many seeds and what budget each baseline run gets.

| suite | seeds | baseline budget | evaluation | purpose |
|---|---|---|---|---|
| `smoke` | 1 | a few batches, tiny networks, short episodes | 1-2 episodes | the machinery runs (CI) |
| `standard` | 5 | 150k steps VSSS, 200k match; 20k corners; 300 set plays | 50-100 episodes, 4-300 matches | results |
| `full` | 10 | the shipped configs' budgets (the seeds' experiment sizes) | 100 episodes, 10-300 matches | the seeds |

A baseline run takes its shipped config (``soccerzoo/baselines/configs/<env>_<algo>.toml``),
then the track's overrides, then the suite's. The smoke suite also shortens episodes
(``env_overrides``: 100-cycle VSSS episodes, 2 x 2 s and 2 x 20 s matches), so its numbers
check the machinery and say nothing about the methods; its tables say so. On VSSS the standard
suite gives SAC, DDPG and TD3 the same settings that learn within its budget, SoccerZoo's choice
(learning rates 1e-3, soft update 0.995, 64-64 networks; ``_VSSS_FAST`` says why); the full
suite keeps the shipped configs, the seed's Table II.

Set-play selection (``full_match/setplay``) follows the seed's protocol: one network trained
against the three opponents in turn, then ``eval_episodes["full_match/setplay"]`` matches
*per opponent* (:meth:`Suite.episodes`). The standard suite trains 7,600 steps, about 100
matches against each opponent as the seed did: a match of 2 x 300 s is 25.2 steps in the
rotation with random choices (18.3 against weak, 23.5 medium, 33.8 strong; 78 matches) and
27.0 with DQN exploring (28 training matches), so 280-300 matches (the standard run below
played 299). On a 2-core AMD EPYC shared with other jobs, DQN trained at 1.67 s a match (load
2.4) and 3.3 s (load 6-9). The standard run of the track with one seed (at a5a112f, two runs
at once, load 6-9): ``scripted`` 190 s, ``random`` 1,257 s, ``casebased`` 1,605 s (300
matches each), ``dqn`` 1,637 s (299 training matches, two 75-match curve evaluations, the 300
evaluation matches); with 5 seeds the track is about 3 CPU-hours, so it keeps the seed's 100
evaluation matches per opponent.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from .tracks import EVAL_SEED, Track

__all__ = ["Suite", "SUITES", "get_suite"]


@dataclass(frozen=True)
class Suite:
    """A suite: seeds, per-environment budgets (config overrides) and evaluation episodes."""

    name: str
    seeds: int
    description: str
    budgets: dict[str, tuple[str, ...]]  # key: env name, "full_match/setplay" or "<env>/<algo>"; --set strings
    eval_episodes: dict[str, int]  # key: track kind (attacker | corner | match) or "full_match/setplay"
    env_overrides: dict[str, dict[str, Any]] = field(default_factory=dict)  # key: env or "full_match/setplay"
    expected_wall_time: str = ""

    def _lookup(self, table: dict[str, Any], track: Track, algo: str | None = None) -> Any:
        setplay = track.env_args.get("control") == "setplay"
        keys = ["full_match/setplay"] if setplay else []  # set-play selection is a task of its own
        keys += [f"{track.env}/{algo}"] if algo else []
        keys += [track.env, track.kind]
        for key in keys:
            if key in table:
                return table[key]
        return None

    def train_overrides(self, track: Track, algo: str) -> list[str]:
        """``--set`` overrides of one baseline run: the track's, then the suite's budget."""
        budget = self._lookup(self.budgets, track, algo) or ()
        return [*track.train_overrides, *budget]

    def episodes(self, track: Track) -> int:
        """Evaluation episodes per run on ``track``: on a track of several opponents in turn
        (``track.opponents``), the suite's number is per opponent and the run plays that many
        rounds of the rotation (consecutive seeds alternate the opponents)."""
        found = self._lookup(self.eval_episodes, track)
        if found is None:
            raise ValueError(f"suite {self.name!r} gives no evaluation episodes for track {track.name!r}")
        rotation = track.env_args.get("opponent") if track.opponents else None
        return int(found) * (len(rotation) if rotation else 1)

    def env_args(self, track: Track, method: str, *, evaluation: bool = False) -> dict[str, Any]:
        """The track's environment arguments for ``method`` with the suite's overrides on top."""
        return {**track.env_args_for(method, evaluation=evaluation), **(self._lookup(self.env_overrides, track) or {})}

    def protocol(self, track: Track, method: str) -> dict[str, Any]:
        """The evaluation protocol of ``method`` on ``track`` in this suite (what result files record):
        ``{"env", "env_args", "episodes", "eval_seed"}``."""
        return {
            "env": track.env,
            "env_args": self.env_args(track, method, evaluation=True),
            "episodes": self.episodes(track),
            "eval_seed": EVAL_SEED,
        }


def _tiny(steps: int, num_envs: int, frames: int) -> tuple[str, ...]:
    """A run of seconds: a few batches, two updates each, a 16-16 network; an evaluation half-way
    (at least a batch in) besides the final one, so that each learning curve has two points."""
    return (
        f"train.steps={steps}",
        f"train.num_envs={num_envs}",
        f"train.frames_per_batch={frames}",
        f"train.init_random_frames={frames}",
        "train.updates_per_batch=2",
        f"train.eval_every={max(frames, steps // 2)}",
        "train.checkpoint_every=0",
        "network.hidden=[16, 16]",
    )


def _ppo(steps: int, num_envs: int, frames: int, epochs: int = 1, minibatches: int = 1) -> tuple[str, ...]:
    return (
        f"train.steps={steps}",
        f"train.eval_every={max(frames, steps // 2)}",  # a learning curve of two points, as _tiny
        f"train.num_envs={num_envs}",
        f"train.frames_per_batch={frames}",
        f"ppo.num_steps_per_env={frames // num_envs}",
        f"ppo.num_learning_epochs={epochs}",
        f"ppo.num_mini_batches={minibatches}",
    )


def _small_buffer(algo: str) -> tuple[str, ...]:
    return (f"{algo}.buffer_size=1000", f"{algo}.batch_size=16")


_SMOKE_BUDGETS: dict[str, tuple[str, ...]] = {
    **{f"vsss/{a}": (*_tiny(256, 4, 64), *_small_buffer(a)) for a in ("sac", "ddpg", "td3")},
    "vsss/ppo": (*_ppo(256, 4, 32), "network.hidden=[16, 16]"),
    **{f"corner_kick/{a}": (*_tiny(16, 1, 8), *_small_buffer(a)) for a in ("sac", "ddpg", "td3")},
    **{f"full_match/{a}": (*_tiny(128, 2, 32), *_small_buffer(a)) for a in ("dqn", "sac", "ddpg", "td3")},
    "full_match/ppo": (*_ppo(128, 2, 32), "network.hidden=[16, 16]"),
    "full_match/setplay": (*_tiny(8, 1, 4), *_small_buffer("dqn")),
}

# The VSSS off-policy learners in the standard suite: the seed's Table II rates (2.5e-5, soft
# update 0.999, 256-256 networks) do not learn within a budget of this size (SAC, seed 0, 150k
# frames: training returns never reach the curriculum's first threshold, evaluation return -54
# at difficulty 1), so the standard suite gives all three the same faster settings, SoccerZoo's
# choice: learning rates 1e-3, soft update 0.995, 64-64 networks (SAC with them climbs from
# difficulty 0.1 to 1 between 81k and 85k frames). The full suite keeps the shipped configs.
_VSSS_BUDGET = ("train.steps=150000", "train.eval_every=50000", "train.checkpoint_every=50000",
                "network.hidden=[64, 64]")  # fmt: skip
_VSSS_FAST = {
    "sac": ("sac.lr=1e-3", "sac.target_update=0.995"),
    "ddpg": ("ddpg.actor_lr=1e-3", "ddpg.critic_lr=1e-3", "ddpg.target_update=0.995"),
    "td3": ("td3.actor_lr=1e-3", "td3.critic_lr=1e-3", "td3.target_update=0.995"),
}
SETPLAY_STEPS = 7_600  # about 100 matches against each opponent of the rotation (see the module docs)

_STANDARD_BUDGETS: dict[str, tuple[str, ...]] = {
    **{f"vsss/{algo}": (*_VSSS_BUDGET, *fast) for algo, fast in _VSSS_FAST.items()},
    "vsss/ppo": ("train.steps=1000000", "train.eval_every=250000", "train.checkpoint_every=250000"),
    "corner_kick": ("train.steps=20000", "train.eval_every=5000", "train.checkpoint_every=5000"),
    "full_match": ("train.steps=200000", "train.eval_every=50000", "train.checkpoint_every=50000"),
    "full_match/ppo": ("train.steps=1000000", "train.eval_every=250000", "train.checkpoint_every=250000"),
    "full_match/setplay": (
        f"train.steps={SETPLAY_STEPS}",
        f"train.eval_every={SETPLAY_STEPS // 2}",
        "train.checkpoint_every=500",
    ),
}

SUITES: dict[str, Suite] = {
    "smoke": Suite(
        "smoke",
        seeds=1,
        description="every track and method with tiny budgets and shortened episodes: a check of the machinery, "
        "not a result",
        budgets=_SMOKE_BUDGETS,
        eval_episodes={"attacker": 2, "corner": 2, "match": 1},  # full_match/setplay: 1 per opponent
        env_overrides={
            "vsss": {"max_cycles": 100},
            "full_match": {"half_time_s": 2.0},
            "full_match/setplay": {"half_time_s": 20.0},
        },  # fmt: skip
        expected_wall_time="about 30 s with 2 workers on a 2-core Intel Xeon (measured: leaderboards/README.md)",
    ),
    "standard": Suite(
        "standard",
        seeds=5,
        description="budgets that separate the methods: 150k environment steps on VSSS (1M for PPO), 200k on "
        "full-match control, 20k corner kicks, set-play selection on about 100 matches against each opponent "
        "(evaluated on 100 each); 5 seeds",
        budgets=_STANDARD_BUDGETS,
        eval_episodes={"attacker": 50, "corner": 100, "full_match/setplay": 100, "match": 4},  # set plays: per opponent
        expected_wall_time="not measured as a whole. Per run: corner-kick TD3 11 min, SAC 17 min (2-core Intel "
        "Xeon, two runs at once, 2026-12-15, older code); VSSS at these budgets SAC 23 min (load 5-7), DDPG 7 min "
        "(load 3-4) on a 2-core AMD EPYC shared with other jobs (2026-12-22), set-play selection about 27 min a "
        "DQN seed and 50 min for the references (same machine); full-match control not measured: spread it with "
        "--backend ray",
    ),
    "full": Suite(
        "full",
        seeds=10,
        description="the shipped configs' budgets (the seeds' experiment sizes); 10 seeds",
        budgets={},
        eval_episodes={"attacker": 100, "corner": 100, "full_match/setplay": 100, "match": 10},  # set plays: each
        expected_wall_time="not measured: the configs' budgets are 10 times the standard suite's and more (2M "
        "steps on VSSS), weeks of CPU time; meant for a cluster",
    ),
}


def get_suite(name: str) -> Suite:
    """The suite called ``name``; ``ValueError`` listing the suites otherwise."""
    try:
        return SUITES[name]
    except KeyError:
        raise ValueError(f"unknown suite {name!r}; suites are {sorted(SUITES)}") from None
