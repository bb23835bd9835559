"""Tracks: an environment configuration plus an evaluation protocol.

A track fixes what every method on it is judged by: the environment and its arguments,
how many evaluation episodes, on which held-out seeds, against which opponent, and which
metric is the score. Methods are the reference policies (``random``, ``scripted``), the
baselines that fit the track's actions, and external submissions.

| track | trains on | evaluated on | score | baselines |
|---|---|---|---|---|
| `vsss/attacker` | the seed's curriculum (Eq. 5), from difficulty 0 | difficulty 1 | return | sac ddpg td3 |
| `vsss/attacker-hard` | difficulty 1 | difficulty 1 | return | sac ddpg td3 ppo |
| `corner_kick/macro` | one-decision set play, no defence | same | return (both agents) | td3 sac ddpg |
| `corner_kick/macro-defended` | same, goalkeeper and two defenders | same | return | td3 sac ddpg |
| `corner_kick/continuous` | cycle-by-cycle control, no defence | same | return | td3 sac ddpg |
| `full_match/setplay` | set plays against weak, medium, strong in turn | N matches each | goal difference | dqn |
| `full_match/players` | the left team's 11 players, medium opponent | same | goal difference | all five |

The reference policies: ``random`` acts uniformly (over the allowed actions where there is
an action mask); ``scripted`` is the environment's hand-written reference (the scripted
attacker, the scripted corner set play, the team before learning, the skill heuristic).
On ``full_match/players`` both references and DQN play with the discrete skills and the
other baselines with continuous commands: the method picks its action interface, the
match and its opponent are the same.

``full_match/setplay`` is the set-play seed's experiment (000_d18919ae769b2d43, section 4.2):
one Q-network trained against the three opponents in turn (``opponent=["weak", "medium",
"strong"]``, alternating match by match), evaluated on the same number of matches against
each, with W/D/L, goals per match and the ball heat map per opponent (the result files'
``per_opponent``: the seed's Tables 1 and 2, Figure 6). Its ``scripted`` reference is the
seed's "before learning" row, the original team before training: the medium built-in team
without learned set-play selection (``selection="builtin"``, the plain team calibrated on
Table 1); ``casebased`` is case-based choice over the whole set-play library
(``selection="case_based"``), a third reference.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

__all__ = ["Track", "TRACKS", "get_track", "REFERENCES", "SETPLAY_OPPONENTS"]

REFERENCES = ("random", "scripted")  # every track's references
SETPLAY_OPPONENTS = ("weak", "medium", "strong")  # full_match/setplay's rotation: one match against each in turn
EVAL_SEED = 1_000_000  # evaluation episodes use seeds EVAL_SEED, EVAL_SEED + 1, ...: never trained on


@dataclass(frozen=True)
class Track:
    """One leaderboard track.

    ``env_args`` are the environment's arguments for every method; ``method_env_args`` adds
    arguments per method (the action interface on ``full_match/players``; ``"*"`` for any
    method not named). ``train_overrides`` are config overrides every baseline run of the
    track gets (``--set`` strings: the curriculum switch of the VSSS tracks). ``references``
    are the reference policies run on the track (``random`` and ``scripted`` first).
    """

    name: str
    env: str  # vsss | corner_kick | full_match
    kind: str  # attacker | corner | match: which metrics the tables show
    description: str
    env_args: dict[str, Any]
    algos: tuple[str, ...]
    score: str = "return_mean"  # the metric the tables rank by: return_mean | goal_difference
    eval_env_args: dict[str, Any] = field(default_factory=dict)  # evaluation only (the curriculum track's difficulty)
    method_env_args: dict[str, dict[str, Any]] = field(default_factory=dict)
    train_overrides: tuple[str, ...] = ()
    references: tuple[str, ...] = REFERENCES

    @property
    def methods(self) -> tuple[str, ...]:
        return (*self.references, *self.algos)

    @property
    def opponents(self) -> tuple[str, ...]:
        """The opponent levels of a track that plays several in turn (its results hold a row per
        opponent, ``per_opponent``), each once in rotation order; ``()`` for one opponent."""
        value = self.env_args.get("opponent")
        return tuple(dict.fromkeys(value)) if isinstance(value, (list, tuple)) else ()

    def env_args_for(self, method: str, *, evaluation: bool = False) -> dict[str, Any]:
        """The environment's arguments for ``method`` (training, or evaluation with ``evaluation=True``)."""
        extra = self.method_env_args.get(method, self.method_env_args.get("*", {}))
        args = {**self.env_args, **extra}
        if evaluation:
            args.update(self.eval_env_args)
        return args

    @property
    def slug(self) -> str:
        """The track's name as one path component (``vsss/attacker`` -> ``vsss-attacker``)."""
        return self.name.replace("/", "-")


_CONTINUOUS_MATCH = {"action_type": "continuous"}
_DISCRETE_MATCH = {"action_type": "discrete"}

TRACKS: dict[str, Track] = {
    t.name: t
    for t in (
        Track(
            "vsss/attacker",
            "vsss",
            "attacker",
            "VSSS attacker trained with the seed's curriculum (Eq. 5) from difficulty 0, evaluated at difficulty 1",
            {"difficulty": 0.0},
            ("sac", "ddpg", "td3"),  # PPO runs through rsl-rl's own loop, which does not drive the curriculum
            eval_env_args={"difficulty": 1.0},
            train_overrides=("curriculum.enabled=true", "curriculum.eval_difficulty=1.0"),
        ),
        Track(
            "vsss/attacker-hard",
            "vsss",
            "attacker",
            "VSSS attacker at fixed difficulty 1 (goalkeeper and defender at full strength)",
            {"difficulty": 1.0},
            ("sac", "ddpg", "td3", "ppo"),
            train_overrides=("curriculum.enabled=false",),
        ),
        Track(
            "corner_kick/macro",
            "corner_kick",
            "corner",
            "The seed's one-decision corner kick (a cross point; a run point and a kick), no defence",
            {"mode": "macro"},
            ("td3", "sac", "ddpg"),
        ),
        Track(
            "corner_kick/macro-defended",
            "corner_kick",
            "corner",
            "The one-decision corner kick against a goalkeeper and two scripted defenders",
            {"mode": "macro", "goalkeeper": True, "n_defenders": 2},
            ("td3", "sac", "ddpg"),
        ),
        Track(
            "corner_kick/continuous",
            "corner_kick",
            "corner",
            "The corner kick controlled cycle by cycle (continuous movement and kicks), no defence",
            {"mode": "continuous"},
            ("td3", "sac", "ddpg"),
        ),
        Track(
            "full_match/setplay",
            "full_match",
            "match",
            "Set-play selection (the seed's Eq. 1 and 2) for the medium team: one network trained against the weak, "
            "medium and strong teams in turn, evaluated on as many matches against each",
            {"control": "setplay", "opponent": list(SETPLAY_OPPONENTS)},  # a list: as JSON and TOML give it back
            ("dqn",),
            score="goal_difference",
            references=(*REFERENCES, "casebased"),
        ),
        Track(
            "full_match/players",
            "full_match",
            "match",
            "Control of the left team's 11 players against the medium team (skills for DQN and the references, "
            "continuous commands for the others)",
            {"controlled": "left", "opponent": "medium", "shaping": 1.0},
            ("dqn", "ddpg", "td3", "sac", "ppo"),
            score="goal_difference",
            method_env_args={
                "dqn": _DISCRETE_MATCH,
                "random": _DISCRETE_MATCH,
                "scripted": _DISCRETE_MATCH,
                "*": _CONTINUOUS_MATCH,
            },  # fmt: skip
        ),
    )
}


def get_track(name: str) -> Track:
    """The track called ``name``; ``ValueError`` listing the tracks otherwise."""
    try:
        return TRACKS[name]
    except KeyError:
        raise ValueError(f"unknown track {name!r}; tracks are {sorted(TRACKS)}") from None
