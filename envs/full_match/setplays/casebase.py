"""Case-based choice of a set play, as in the FCPortugal framework's set-play manager.

Inside the set plays a selector allows (one cluster, or the whole library), a
:class:`CaseBase` picks the one whose *start situation* best matches the current one,
weighted by how well it has done so far:

``score = similarity x (successes + 1) / (uses + 2)``

The second factor is the mean of a Beta(1, 1) prior updated by the play's history (0.5 for
a play never used), so a play that keeps failing gives way to its neighbours and a new one
gets a fair chance. :meth:`CaseBase.record` updates the history when a play ends.

``similarity = 1 - (w_zone d_zone + w_ball d_ball + w_ours d_ours + w_theirs d_theirs)``, each
distance in [0, 1] (weights :class:`CaseWeights`, summing to 1):

* ``d_zone``: the toolkit's field zones of the demonstrated and the current ball (6 x 6
  bands, :func:`~.language.field_zone`): ``(|dh| + |dv|) / 10``;
* ``d_ball``: the two ball positions, ``min(distance / 10 m, 1)``;
* ``d_ours`` / ``d_theirs``: the participants' first positions relative to the demonstrated
  ball against the bound players' positions relative to the ball (the OSPA distance of
  :func:`~.distances.points_distance`).

A play is *applicable* when its kind and play mode are the decision's (an offensive corner
play at our corner). Ties go to the earlier play in the library, so choices are
deterministic.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .distances import points_distance
from .executor import Oriented, Situation, bind_roles, orient
from .language import Setplay, field_zone

__all__ = ["CaseBase", "CaseWeights", "CaseRecord", "Choice", "Decision"]


@dataclass(frozen=True)
class Decision:
    """What a selector decides about: the kind of play and the play mode it starts from."""

    kind: str  # "offensive" or "defensive"
    mode: str  # one of language.PLAY_MODES


@dataclass(frozen=True)
class CaseWeights:
    zone: float = 0.25
    ball: float = 0.25
    ours: float = 0.35
    theirs: float = 0.15

    def __post_init__(self) -> None:
        values = (self.zone, self.ball, self.ours, self.theirs)
        if any(not np.isfinite(v) or v < 0 for v in values) or abs(sum(values) - 1.0) > 1e-9:
            raise ValueError(f"CaseWeights must be non-negative and sum to 1, got {values}")


@dataclass
class CaseRecord:
    uses: int = 0
    successes: int = 0
    failures: int = 0


@dataclass(frozen=True)
class Choice:
    index: int  # in the library
    oriented: Oriented
    similarity: float
    score: float


class CaseBase:
    """The library's set plays with their success histories (see the module docs)."""

    def __init__(self, library: Sequence[Setplay], weights: CaseWeights = CaseWeights()):
        self.library = list(library)
        self.weights = weights
        self.history = [CaseRecord() for _ in self.library]
        self._kind = np.asarray([sp.kind for sp in self.library])
        self._mode = np.asarray([sp.play_mode for sp in self.library])

    def reset_history(self) -> None:
        self.history = [CaseRecord() for _ in self.library]

    def applicable(self, decision: Decision) -> np.ndarray:
        """``(len(library),)`` bool: the plays of the decision's kind and play mode."""
        return (self._kind == decision.kind) & (self._mode == decision.mode)

    def similarity(self, oriented: Oriented, sit: Situation) -> float:
        """How well the oriented play's start situation matches ``sit`` (see the module docs)."""
        sp, w = oriented.setplay, self.weights
        bx, by = sit.ball
        dx, dy = sp.ball[0] - bx, sp.ball[1] - by
        d_ball = min(float(np.hypot(dx, dy)) / 10.0, 1.0)
        zh, zv = field_zone(*sp.ball)
        ch, cv = field_zone(bx, by)
        d_zone = (abs(zh - ch) + abs(zv - cv)) / 10.0
        d_ours = self._participants(oriented, sit, ours=True)
        d_theirs = self._participants(oriented, sit, ours=False)
        return 1.0 - (w.zone * d_zone + w.ball * d_ball + w.ours * d_ours + w.theirs * d_theirs)

    def _participants(self, oriented: Oriented, sit: Situation, ours: bool) -> float:
        sp = oriented.setplay
        first: dict[str, tuple[float, float]] = {}
        for step in sp.steps:
            for p in step.ours if ours else step.theirs:
                first.setdefault(p.role, (p.x, p.y))
        if not first:
            return 0.0
        players, standing = (sit.ours, sit.ours_standing) if ours else (sit.theirs, sit.theirs_standing)
        # where the roles would stand now (shifted to the ball), and who would take them
        shifted = {r: oriented.point(p) for r, p in first.items()}
        bound = bind_roles(shifted, players, standing, keeper_only_in_area=ours)
        planned = np.asarray([(p[0] - sp.ball[0], p[1] - sp.ball[1]) for p in first.values()])
        actual = np.asarray([players[bound[r]] - np.asarray(sit.ball) for r in first])
        return float(points_distance(planned, actual))

    def choose(self, decision: Decision, sit: Situation, members: Sequence[int] | None = None) -> Choice | None:
        """The best applicable play among ``members`` (library indices; ``None``: all), or
        ``None`` when none applies."""
        ok = self.applicable(decision)
        candidates = range(len(self.library)) if members is None else sorted(members)  # ties: library order
        best: Choice | None = None
        for i in candidates:
            if not ok[i]:
                continue
            oriented = orient(self.library[i], sit.ball)
            sim = self.similarity(oriented, sit)
            h = self.history[i]
            score = sim * (h.successes + 1) / (h.uses + 2)
            if best is None or score > best.score:
                best = Choice(int(i), oriented, sim, score)
        return best

    def record(self, index: int, succeeded: bool, failed: bool) -> None:
        """Update play ``index``'s history with how it ended."""
        h = self.history[index]
        h.uses += 1
        h.successes += int(succeeded)
        h.failures += int(failed)
