"""The seed's curriculum (Eq. 5): difficulty from the best windowed mean return.

    r_m = max over training of (mean return of the last ``window`` episodes) / lambda

    D_a = 0.1 if r_m <= 0.6;  0.25 if r_m <= 0.7;  0.55 if r_m <= 0.8;  1 otherwise

Because ``r_m`` is a running maximum, the difficulty never goes down. Eq. 5's form is the
seed's; its constants are SoccerZoo's, calibrated on SoccerZoo's reward
(``python -m soccerzoo.benchmark.curriculum_calibration``, committed output in
``benchmark/results/vsss_curriculum.json``):

* ``lambda`` stands for full performance. The seed's 450 belonged to its own reward weights;
  :data:`DEFAULT_LAMBDA` is the scripted attacker's mean return at the first level (0.1)
  with the default weights, rounded to 10. A learner reaches the top level once its windowed
  mean is 80% of the scripted attacker's, which it cannot do without scoring in most
  episodes (a goal is worth 100 of the scripted attacker's 180).
* ``window``: the seed averages 100 episodes. With 16 worlds, a learner's early episodes
  last the full 1,200 steps, so a 100-episode window would first close after some 120k
  frames, most of a 200k-frame budget, and always hold the learning ramp. SoccerZoo's
  :data:`DEFAULT_WINDOW` of 20 episodes closes after about 25k frames at worst.

With these, the scripted attacker reaches the top level when its first window closes (episode
20) and a random or standing policy never leaves the first level (``tests/test_curriculum.py``
and the calibration benchmark).

Usage from any training loop::

    curriculum = Curriculum()
    env.set_difficulty(curriculum.difficulty)
    ...  # at the end of every episode:
    env.set_difficulty(curriculum.update(episode_return))

and with the batched API, after each step::

    done = terminated | truncated
    env.set_difficulty(curriculum.update_many(info["episode_return"][done, 0]))
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

from ..engine.validation import check_finite_number

__all__ = ["Curriculum", "difficulty_for", "DEFAULT_LAMBDA", "DEFAULT_WINDOW", "LEVELS", "THRESHOLDS"]

LEVELS = (0.1, 0.25, 0.55, 1.0)
THRESHOLDS = (0.6, 0.7, 0.8)
DEFAULT_LAMBDA = 180.0  # the scripted attacker's mean return at difficulty 0.1, rounded (see the module docs)
DEFAULT_WINDOW = 20  # episodes (the seed's 100 cannot close early enough in a 200k-frame budget)


def difficulty_for(r_m: float, levels: tuple[float, ...] = LEVELS, thresholds: tuple[float, ...] = THRESHOLDS) -> float:
    """Eq. 5: the level of the first threshold ``r_m`` does not exceed (the last level above all)."""
    for level, threshold in zip(levels, thresholds):
        if r_m <= threshold:
            return level
    return levels[-1]


@dataclass
class Curriculum:
    """Eq. 5 as a scheduler; call :meth:`update` with each finished episode's return.

    Args:
        lam: lambda, the return that counts as full performance (> 0).
        window: number of episodes averaged (the seed's 100; SoccerZoo's 20, see the module docs).
        levels, thresholds: Eq. 5's difficulties and the r_m bounds between them
            (``len(levels) == len(thresholds) + 1``, both increasing, levels in [0, 1]).
        initial: difficulty until the first full window; the seed's minimum level by default.
    """

    lam: float = DEFAULT_LAMBDA
    window: int = DEFAULT_WINDOW
    levels: tuple[float, ...] = LEVELS
    thresholds: tuple[float, ...] = THRESHOLDS
    initial: float | None = None
    _returns: deque = field(init=False, repr=False)
    _best: float = field(init=False, repr=False, default=-math.inf)
    _episodes: int = field(init=False, repr=False, default=0)

    def __post_init__(self) -> None:
        check_finite_number("lam", self.lam)
        if not self.lam > 0:
            raise ValueError(f"lam must be positive, got {self.lam!r}")
        if isinstance(self.window, bool) or not isinstance(self.window, int) or self.window < 1:
            raise ValueError(f"window must be a positive integer, got {self.window!r}")
        self.levels = tuple(check_finite_number("levels", v) for v in self.levels)
        self.thresholds = tuple(check_finite_number("thresholds", v) for v in self.thresholds)
        if len(self.levels) != len(self.thresholds) + 1:
            raise ValueError("levels must have exactly one more entry than thresholds")
        if any(not 0.0 <= v <= 1.0 for v in self.levels) or list(self.levels) != sorted(self.levels):
            raise ValueError(f"levels must be increasing difficulties in [0, 1], got {self.levels}")
        if list(self.thresholds) != sorted(self.thresholds):
            raise ValueError(f"thresholds must be increasing, got {self.thresholds}")
        if self.initial is not None:
            check_finite_number("initial", self.initial)
            if not 0.0 <= self.initial <= 1.0:
                raise ValueError(f"initial must be in [0, 1], got {self.initial!r}")
        self._returns = deque(maxlen=self.window)

    @property
    def r_m(self) -> float:
        """Best full-window mean return over lambda so far (-inf before the first window)."""
        return self._best / self.lam

    @property
    def best_mean(self) -> float:
        """Best mean return over a full window so far (-inf before the first window)."""
        return self._best

    @property
    def episodes(self) -> int:
        return self._episodes

    @property
    def difficulty(self) -> float:
        """The difficulty Eq. 5 gives now."""
        if self._best == -math.inf:
            return self.levels[0] if self.initial is None else float(self.initial)
        return difficulty_for(self.r_m, self.levels, self.thresholds)

    def update(self, episode_return: float) -> float:
        """Record one finished episode's return; returns the difficulty for the next one."""
        value = check_finite_number("episode_return", float(episode_return))
        self._returns.append(value)
        self._episodes += 1
        if len(self._returns) == self.window:
            self._best = max(self._best, math.fsum(self._returns) / self.window)
        return self.difficulty

    def update_many(self, episode_returns: Iterable[Any]) -> float:
        """Record several finished episodes in order (for batched environments)."""
        for value in episode_returns:
            self.update(float(value))
        return self.difficulty

    def state_dict(self) -> dict[str, Any]:
        """Everything needed to resume the schedule (checkpointing)."""
        return {"returns": list(self._returns), "best": self._best, "episodes": self._episodes}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        returns = [check_finite_number("returns", float(v)) for v in state["returns"]]
        if len(returns) > self.window:
            raise ValueError(f"state holds {len(returns)} returns, more than the window of {self.window}")
        self._returns = deque(returns, maxlen=self.window)
        self._best = float(state["best"])
        self._episodes = int(state["episodes"])
