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

A play also has to be *within reach* when the case base is given ``reach`` (metres per play
mode; the selection environment gives :data:`REACH`): every one of our players it would take
stands at most that far from its role's first position, so that the play can be set up before
the situation it was chosen for has gone (at a restart the referee gives the participants time
to walk to their places; in open play they have to be nearly there), and an offensive play in
open play needs the ball free (no opponent within :data:`FREE_CARRIER`: a carrier under
pressure does better with the team's own play, which clears the ball). When no applicable
play is within reach, none is chosen and the team plays on without one.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from .distances import points_distance
from .executor import Oriented, Situation, bind_roles, first_places, orient
from .language import Setplay, field_zone

__all__ = ["CaseBase", "CaseWeights", "CaseRecord", "Choice", "Decision", "REACH", "FREE_CARRIER"]

# m: how far a player may stand from its role's first position for a play of each mode to be
# chosen (restarts: the walk the executor waits for, about 8 s at the medium team's run speed;
# open play: the play has to start nearly at once)
REACH = {"kick_off": 6.0, "kick_in": 6.0, "corner": 6.0, "goal_kick": 6.0, "free_kick": 6.0, "play_on": 3.0}
# m: an offensive play in open play starts only with no opponent this close to the ball (a
# carrier under pressure does better with the team's own play: it clears the ball)
FREE_CARRIER = 2.0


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

    def __init__(self, library: Sequence[Setplay], weights: CaseWeights = CaseWeights(),
                 reach: Mapping[str, float] | None = None):  # fmt: skip
        self.library = list(library)
        self.weights = weights
        self.reach = dict(reach) if reach is not None else None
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

    def available(self, decision: Decision, sit: Situation) -> np.ndarray:
        """``(len(library),)`` bool: the applicable plays within reach in ``sit``."""
        ok = self.applicable(decision)
        for i in np.flatnonzero(ok):
            ok[i] = self.within_reach(orient(self.library[i], sit.ball), sit)
        return ok

    def within_reach(self, oriented: Oriented, sit: Situation) -> bool:
        """Whether every one of our players the play would take stands within the case base's
        ``reach`` of its role's first position, and for an offensive play in open play the ball
        has no opponent within :data:`FREE_CARRIER` (always, without a ``reach``)."""
        sp = oriented.setplay
        limit = None if self.reach is None else self.reach.get(sp.play_mode)
        if limit is None:
            return True
        if sp.kind == "offensive" and sp.play_mode == "play_on":
            d = np.hypot(sit.theirs[:, 0] - sit.ball[0], sit.theirs[:, 1] - sit.ball[1])
            if bool(np.any((d < FREE_CARRIER) & sit.theirs_standing)):
                return False
        places = first_places(oriented, ours=True)
        bound = bind_roles(places, sit.ours, sit.ours_standing, keeper_only_in_area=True)
        return all(float(np.hypot(*(sit.ours[bound[r]] - np.asarray(p)))) <= limit for r, p in places.items())

    def choose(self, decision: Decision, sit: Situation, members: Sequence[int] | None = None) -> Choice | None:
        """The best applicable play within reach among ``members`` (library indices; ``None``:
        all), or ``None`` when none applies."""
        ok = self.applicable(decision)
        candidates = range(len(self.library)) if members is None else sorted(members)  # ties: library order
        best: Choice | None = None
        for i in candidates:
            if not ok[i]:
                continue
            oriented = orient(self.library[i], sit.ball)
            if not self.within_reach(oriented, sit):
                continue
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
