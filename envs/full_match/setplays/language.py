"""Set plays as data: the vocabulary of the FCPortugal Setplay Framework and BahiaRT's toolkit.

A :class:`Setplay` is a coordinated plan for a few players of one team, written in the
team's frame (the league's coordinates in metres, the team attacking ``+x``, ``y`` to its
left). It carries exactly the features the seed clusters on:

* first level: our players number (``len(our_players)``), their players number
  (``len(their_players)``), the abort condition (a boolean expression tree) and the number
  of steps;
* per :class:`Step`: our and their players in the step, wait time, abort time, our and
  their players' positions (lists of Cartesian pairs), the next step, the transition
  condition (a tree) and the behaviours of our participants (a list of strings).

It also records the play mode it starts from (:data:`PLAY_MODES`), whether it is
offensive or defensive, and the ball's position in the scene it was demonstrated from
(case-based reasoning matches on it).

Conditions (:class:`Condition`) are trees of ``and`` / ``or`` / ``not`` over the leaves of
:data:`CONDITION_LEAVES` (FCPortugal's ``bpos``, ``bowner``, ``ppos``, ``canShoot``,
``canPassPl``, ``CondTime``, ``playm``). Behaviours (:class:`Behaviour`) are the actions of
:data:`ACTIONS` (FCPortugal's ``pos``, ``bto``, ``dribble``, ``shoot``, ``hold``, ``mark``,
``intercept``, and waiting). Players are named by *roles* (``playerRole`` in FCPortugal):
names of our participants and of the opponents they play against, bound to concrete
players when the set play starts.

:func:`check_setplay` enforces everything a well-formed set play needs (known vocabulary,
roles that exist, steps that form a chain without cycles, sizes within :data:`LIMITS`) and
raises :class:`SetplayError` naming the place (``steps[2].behaviours[0].action``).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from typing import Any

from ...engine.geometry import Box
from ...engine.validation import excerpt

__all__ = [
    "PLAY_MODES",
    "KINDS",
    "ACTIONS",
    "CONDITION_LEAVES",
    "CONDITION_OPS",
    "HORIZONTAL_ZONES",
    "AREAS",
    "VERTICAL_ZONES",
    "LIMITS",
    "Region",
    "Condition",
    "Behaviour",
    "Placement",
    "Step",
    "Setplay",
    "SetplayError",
    "check_setplay",
    "field_zone",
    "TRUE",
    "ROLE_PATTERN",
    "check_text",
    "UNPRINTABLE",
    "UNPRINTABLE_IN_TEXT",
]

# the play modes a set play starts from (the team's own restart for an offensive play, the
# opponent's for a defensive one; "play_on" starts from open play)
PLAY_MODES = ("kick_off", "kick_in", "corner", "goal_kick", "free_kick", "play_on")
KINDS = ("offensive", "defensive")

# Behaviours: what each argument means is in Behaviour's docs.
ACTIONS = {
    "move_to": ("point",),  # FCPortugal pos: go to a point
    "pass_to": ("target|point",),  # bto :players (a teammate's role) or bto :region (a point)
    "dribble": ("point",),  # dribble :region
    "shoot": (),  # shoot
    "hold": (),  # hold: keep the ball, facing the goal
    "mark": ("target",),  # mark :players (an opponent's role): between it and our goal
    "intercept": (),  # intercept: go for the ball
    "wait": (),  # stand where the step placed the player
}

# Condition leaves and the fields each needs.
CONDITION_LEAVES = {
    "true": (),
    "false": (),
    "ball_in": ("region",),  # bpos :region
    "ball_owner": ("target",),  # bowner: "us", "them", or one of our roles
    "player_in": ("role", "region"),  # ppos: a role (ours or theirs) in a region
    "can_shoot": ("role",),  # canShoot: the role has the ball and the goal within shooting range
    "can_pass": ("role", "target"),  # canPassPl :from role :to target (our roles)
    "time_after": ("value",),  # CondTime: at least value seconds since the step began
    "play_mode": ("mode",),  # playm: the current play mode, in PLAY_MODES (ours or theirs by kind)
}
CONDITION_OPS = ("and", "or", "not")

# BahiaRT toolkit's ball regions: horizontal bands of the pitch (5 m each on the league's
# 30 m pitch) and vertical bands (a sixth of the width each), in the team's frame
HORIZONTAL_ZONES = ("our_back", "our_middle", "our_front", "their_front", "their_middle", "their_back")
VERTICAL_ZONES = ("far_right", "middle_right", "center_right", "center_left", "middle_left", "far_left")
HALF_LENGTH, HALF_WIDTH = 15.0, 10.0  # the league's pitch (geometry.ROBOCUP_3D)
# fixed areas of the pitch (the league's penalty areas 1.8 m x 6 m, the mouths of the goals,
# the halves), named so that a play moved to the ball's position leaves them where they are
AREAS = {
    "our_area": (-HALF_LENGTH - 1, -HALF_LENGTH + 1.8, -3.0, 3.0),
    "their_area": (HALF_LENGTH - 1.8, HALF_LENGTH + 1, -3.0, 3.0),
    "our_goal_mouth": (-HALF_LENGTH - 1, -HALF_LENGTH + 0.8, -1.6, 1.6),
    "their_goal_mouth": (HALF_LENGTH - 0.8, HALF_LENGTH + 1, -1.6, 1.6),
    "our_half": (-HALF_LENGTH - 1, 0.0, -HALF_WIDTH - 1, HALF_WIDTH + 1),
    "their_half": (0.0, HALF_LENGTH + 1, -HALF_WIDTH - 1, HALF_WIDTH + 1),
}

# Sizes a set play may not exceed (a hostile or broken file stops here, not deep inside).
LIMITS = {
    "players": 11,  # per team
    "steps": 32,
    "condition_depth": 16,
    "condition_nodes": 256,
    "name_length": 64,  # names, idea, author; roles at most 32 (ROLE_PATTERN)
    "comment_length": 4096,
    "time": 600.0,  # s: wait and abort times, time_after
    "coordinate": 16.0,  # m: |x| and |y| of any point (the pitch plus a margin)
}
ROLE_PATTERN = re.compile(r"^[A-Za-z_][A-Za-z0-9_]{0,31}$")  # a role name (match it with fullmatch: $ allows "\n")
# control characters (Unicode category Cc: U+0000-U+001F, U+007F-U+009F) and the line and
# paragraph separators: a name is one line of printable text; free text (a comment) may also
# hold tabs and line breaks
# (character-class bodies, for regular expressions here and the JSON Schema's patterns)
UNPRINTABLE = "\x00-\x1f\x7f-\x9f\u2028\u2029"
UNPRINTABLE_IN_TEXT = "\x00-\x08\x0b\x0c\x0e-\x1f\x7f-\x9f"
_UNPRINTABLE = re.compile(f"[{UNPRINTABLE}]")
_UNPRINTABLE_IN_TEXT = re.compile(f"[{UNPRINTABLE_IN_TEXT}]")


class SetplayError(ValueError):
    """A malformed set play; ``where`` names the place (``steps[1].condition.children[0]``)."""

    def __init__(self, where: str, message: str, source: str | None = None):
        self.where, self.message, self.source = where, message, source
        place = f"{_file_name(source)}: " if source else ""
        super().__init__(f"{place}{where}: {message}" if where else f"{place}{message}")


def _file_name(source: str) -> str:
    """``source`` as a message shows it: as it is, unless it is huge or holds control characters
    (a path with a NUL or a newline), then as an excerpt of its repr."""
    printable = len(source) <= 4096 and not _UNPRINTABLE.search(source)
    return source if printable else excerpt(source)


@dataclass(frozen=True)
class Region(Box):
    """An axis-aligned box of the pitch in the team's frame, m (:class:`~...engine.geometry.Box`);
    ``zone`` names it when it is a named region (:meth:`named`)."""

    zone: str | None = None

    @classmethod
    def named(cls, zone: str) -> Region:
        """A named region: ``"field"``, a fixed area of :data:`AREAS` (``"our_area"``, the
        penalty area), a horizontal band of the toolkit (``"their_back"``), a vertical band
        (``"far_left"``), or both bands joined by ``/`` (``"their_back/center_left"``)."""
        if not isinstance(zone, str):
            raise SetplayError("", f"a zone must be a string, got {excerpt(zone)}")
        if zone in AREAS:
            return cls(*AREAS[zone], zone)
        x0, x1, y0, y1 = -HALF_LENGTH - 1, HALF_LENGTH + 1, -HALF_WIDTH - 1, HALF_WIDTH + 1
        across = along = False  # a zone names at most one band of each direction
        if zone != "field":
            for part in zone.split("/"):
                if part in HORIZONTAL_ZONES and not across:
                    across = True
                    i = HORIZONTAL_ZONES.index(part)
                    band = 2 * HALF_LENGTH / len(HORIZONTAL_ZONES)
                    x0, x1 = -HALF_LENGTH + i * band, -HALF_LENGTH + (i + 1) * band
                    x0, x1 = (x0 - 1 if i == 0 else x0), (x1 + 1 if i == len(HORIZONTAL_ZONES) - 1 else x1)
                elif part in VERTICAL_ZONES and not along:
                    along = True
                    i = VERTICAL_ZONES.index(part)
                    band = 2 * HALF_WIDTH / len(VERTICAL_ZONES)
                    y0, y1 = -HALF_WIDTH + i * band, -HALF_WIDTH + (i + 1) * band
                    y0, y1 = (y0 - 1 if i == 0 else y0), (y1 + 1 if i == len(VERTICAL_ZONES) - 1 else y1)
                else:
                    raise SetplayError(
                        "",
                        f"unknown zone {excerpt(zone)}: use 'field', an area of {list(AREAS)}, one of "
                        f"{list(HORIZONTAL_ZONES)}, one of {list(VERTICAL_ZONES)}, or 'horizontal/vertical'",
                    )
        return cls(x0, x1, y0, y1, zone)

    @classmethod
    def around(cls, x: float, y: float, radius: float) -> Region:
        """The square of half-side ``radius`` around a point (FCPortugal's point regions)."""
        return cls(x - radius, x + radius, y - radius, y + radius)

    def mirrored(self) -> Region:
        """The region reflected across the x axis (an inverted set play)."""
        zone = self.zone
        if zone:
            parts = [
                VERTICAL_ZONES[len(VERTICAL_ZONES) - 1 - VERTICAL_ZONES.index(p)] if p in VERTICAL_ZONES else p
                for p in zone.split("/")
            ]
            return Region.named("/".join(parts))
        return Region(self.x_min, self.x_max, 0.0 - self.y_max, 0.0 - self.y_min)  # 0.0 - y: never -0.0


def field_zone(x: float, y: float) -> tuple[int, int]:
    """``(horizontal, vertical)`` indices of the toolkit zone holding the point (team frame)."""
    h = int(min(max((x + HALF_LENGTH) / (2 * HALF_LENGTH) * len(HORIZONTAL_ZONES), 0), len(HORIZONTAL_ZONES) - 1))
    v = int(min(max((y + HALF_WIDTH) / (2 * HALF_WIDTH) * len(VERTICAL_ZONES), 0), len(VERTICAL_ZONES) - 1))
    return h, v


@dataclass(frozen=True)
class Condition:
    """A node of a boolean expression tree.

    ``op`` is ``"and"`` / ``"or"`` (two or more ``children``), ``"not"`` (one child), or a
    leaf of :data:`CONDITION_LEAVES` with its fields: ``role`` (a role, ours or theirs),
    ``target`` (``"us"``, ``"them"`` or one of our roles), ``region``, ``value`` (seconds)
    or ``mode`` (one of :data:`PLAY_MODES`).
    """

    op: str
    children: tuple[Condition, ...] = ()
    role: str | None = None
    target: str | None = None
    region: Region | None = None
    value: float | None = None
    mode: str | None = None

    @property
    def label(self) -> str:
        """The node's label for tree distances: the op and its fields, without children."""
        parts = [self.op]
        if self.role is not None:
            parts.append(self.role)
        if self.target is not None:
            parts.append(self.target)
        if self.region is not None:
            r = self.region
            parts.append(r.zone or f"[{r.x_min:g},{r.x_max:g},{r.y_min:g},{r.y_max:g}]")
        if self.value is not None:
            parts.append(f"{self.value:g}")
        if self.mode is not None:
            parts.append(self.mode)
        return ":".join(parts)

    def size(self) -> int:
        return 1 + sum(c.size() for c in self.children)

    def depth(self) -> int:
        return 1 + max((c.depth() for c in self.children), default=0)

    def nodes(self) -> list[Condition]:
        """The nodes in pre-order."""
        out = [self]
        for c in self.children:
            out.extend(c.nodes())
        return out

    def mirrored(self) -> Condition:
        return Condition(
            self.op,
            tuple(c.mirrored() for c in self.children),
            self.role,
            self.target,
            self.region.mirrored() if self.region is not None else None,
            self.value,
            self.mode,
        )


TRUE = Condition("true")


@dataclass(frozen=True)
class Behaviour:
    """What one of our participants does in a step.

    ``action`` is one of :data:`ACTIONS`. ``point`` is a team-frame position (``move_to``,
    ``dribble``, ``pass_to`` a place); ``target`` a teammate's role (``pass_to``) or an
    opponent's role (``mark``).
    """

    role: str
    action: str
    point: tuple[float, float] | None = None
    target: str | None = None

    def mirrored(self) -> Behaviour:
        p = self.point
        return Behaviour(self.role, self.action, (p[0], 0.0 - p[1]) if p is not None else None, self.target)


@dataclass(frozen=True)
class Placement:
    """Where a participant stands in a step (team frame, m)."""

    role: str
    x: float
    y: float


@dataclass(frozen=True)
class Step:
    """One step of a set play.

    Participants first walk to their positions (``ours``; ``theirs`` are where the
    opponents are expected); ``wait_time`` s after the step began the behaviours start.
    When ``condition`` holds the set play moves on to ``next_step`` (``None``: it finishes,
    a success). More than ``abort_time`` s in the step (0: no limit) aborts it, a failure.
    """

    id: int
    wait_time: float
    abort_time: float
    ours: tuple[Placement, ...]
    theirs: tuple[Placement, ...]
    behaviours: tuple[Behaviour, ...]
    next_step: int | None
    condition: Condition = TRUE

    def mirrored(self) -> Step:
        flip = lambda ps: tuple(Placement(p.role, p.x, 0.0 - p.y) for p in ps)  # noqa: E731
        return Step(
            self.id,
            self.wait_time,
            self.abort_time,
            flip(self.ours),
            flip(self.theirs),
            tuple(b.mirrored() for b in self.behaviours),
            self.next_step,
            self.condition.mirrored(),
        )


@dataclass(frozen=True)
class Setplay:
    """A set play (see the module docs). ``steps[0]`` is the first step.

    Attributes:
        name: a short identifier.
        play_mode: the restart it starts from, one of :data:`PLAY_MODES`.
        kind: ``"offensive"`` (our restart or our ball) or ``"defensive"`` (theirs).
        ball: the ball's position in the demonstrated scene (team frame, m).
        our_players, their_players: the roles of the participants.
        abort: aborts the whole play when it holds (checked every cycle).
        steps: the steps, chained by ``next_step``.
        invertible: may be mirrored across the x axis when the ball is on the other side.
        idea: a label of the play (the generator's play idea); never used by the clustering.
        author, comment: free text.
    """

    name: str
    play_mode: str
    kind: str
    ball: tuple[float, float]
    our_players: tuple[str, ...]
    their_players: tuple[str, ...]
    abort: Condition
    steps: tuple[Step, ...]
    invertible: bool = True
    idea: str = ""
    author: str = ""
    comment: str = ""
    _index: dict = field(default_factory=dict, init=False, compare=False, repr=False)

    def step(self, step_id: int) -> Step:
        """The step with id ``step_id``."""
        if not self._index:
            self._index.update({s.id: s for s in self.steps})
        return self._index[step_id]

    def mirrored(self) -> Setplay:
        """The set play reflected across the x axis (for a ball on the other side)."""
        return Setplay(
            self.name,
            self.play_mode,
            self.kind,
            (self.ball[0], 0.0 - self.ball[1]),
            self.our_players,
            self.their_players,
            self.abort.mirrored(),
            tuple(s.mirrored() for s in self.steps),
            self.invertible,
            self.idea,
            self.author,
            self.comment,
        )


# -- checks --------------------------------------------------------------------------------------
def check_text(where: str, value: Any, limit: int, *, empty: bool = True, lines: bool = False) -> str:
    """``value`` if it is a string of at most ``limit`` characters without control characters
    (``lines``: tabs and line breaks allowed, for free text), non-empty unless ``empty``; else
    :class:`SetplayError` at ``where`` quoting an excerpt of it."""
    if not isinstance(value, str):
        raise SetplayError(where, f"must be a string, got {excerpt(value)}")
    if len(value) > limit:
        raise SetplayError(where, f"is {len(value)} characters long, more than the limit of {limit}")
    if not empty and not value:
        raise SetplayError(where, "must not be empty")
    bad = (_UNPRINTABLE_IN_TEXT if lines else _UNPRINTABLE).search(value)
    if bad:
        code = f"U+{ord(bad.group()):04X}"
        raise SetplayError(where, f"holds a control character ({code}) at position {bad.start()}: {excerpt(value)}")
    return value


def _number(where: str, value: Any, low: float, high: float) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise SetplayError(where, f"must be a number, got {excerpt(value)}")
    if not math.isfinite(value) or not low <= value <= high:
        raise SetplayError(where, f"must be a finite number in [{low:g}, {high:g}], got {excerpt(value)}")
    return float(value)


def _point(where: str, p: Any) -> None:
    if not isinstance(p, tuple) or len(p) != 2:
        raise SetplayError(where, f"must be an (x, y) pair, got {excerpt(p)}")
    c = LIMITS["coordinate"]
    _number(f"{where}[0]", p[0], -c, c)
    _number(f"{where}[1]", p[1], -c, c)


def _region(where: str, r: Any) -> None:
    if not isinstance(r, Region):
        raise SetplayError(where, f"must be a region, got {excerpt(r)}")
    c = LIMITS["coordinate"]
    for name in ("x_min", "x_max", "y_min", "y_max"):
        _number(f"{where}.{name}", getattr(r, name), -c, c)
    if r.x_min > r.x_max or r.y_min > r.y_max:
        raise SetplayError(where, "x_min must not exceed x_max, nor y_min y_max")
    if r.zone is not None:
        try:
            named = Region.named(r.zone)
        except SetplayError as err:
            raise SetplayError(f"{where}.zone", err.message) from None
        if (named.x_min, named.x_max, named.y_min, named.y_max) != (r.x_min, r.x_max, r.y_min, r.y_max):
            raise SetplayError(where, f"the box does not match zone {r.zone!r}")


def _condition(where: str, c: Any, ours: tuple[str, ...], theirs: tuple[str, ...], depth: int = 1) -> None:
    if not isinstance(c, Condition):
        raise SetplayError(where, f"must be a condition, got {type(c).__name__}")
    if depth > LIMITS["condition_depth"]:
        raise SetplayError(where, f"condition nested deeper than {LIMITS['condition_depth']} levels")
    if c.op in CONDITION_OPS:
        n = len(c.children)
        if (c.op == "not" and n != 1) or (c.op != "not" and n < 2):
            need = "exactly one operand" if c.op == "not" else "at least two operands"
            raise SetplayError(where, f"'{c.op}' needs {need}, got {n}")
        for i, child in enumerate(c.children):
            _condition(f"{where}.children[{i}]", child, ours, theirs, depth + 1)
        return
    if c.op not in CONDITION_LEAVES:
        raise SetplayError(where, f"unknown condition {c.op!r}; known: {list(CONDITION_OPS) + list(CONDITION_LEAVES)}")
    if c.children:
        raise SetplayError(where, f"'{c.op}' takes no operands")
    needs = CONDITION_LEAVES[c.op]
    for name in ("role", "target", "region", "value", "mode"):
        present = getattr(c, name) is not None
        if present != (name in needs):
            raise SetplayError(where, f"'{c.op}' {'needs' if name in needs else 'takes no'} field {name!r}")
    if c.role is not None and c.role not in ours + theirs:
        raise SetplayError(
            f"{where}.role", f"unknown role {excerpt(c.role)}; the set play's roles are {list(ours + theirs)}"
        )
    if c.target is not None:
        allowed = ours if c.op == "can_pass" else ("us", "them") + ours
        if c.target not in allowed:
            raise SetplayError(f"{where}.target", f"{excerpt(c.target)} is not one of {list(allowed)}")
    if c.op == "can_pass" and c.role not in ours:
        raise SetplayError(f"{where}.role", f"can_pass needs one of our roles, got {excerpt(c.role)}")
    if c.op == "can_pass" and c.role == c.target:
        raise SetplayError(f"{where}.target", f"can_pass from {excerpt(c.role)} to itself")
    if c.op == "can_shoot" and c.role not in ours:
        raise SetplayError(f"{where}.role", f"can_shoot needs one of our roles, got {excerpt(c.role)}")
    if c.region is not None:
        _region(f"{where}.region", c.region)
    if c.value is not None:
        _number(f"{where}.value", c.value, 0.0, LIMITS["time"])
    if c.mode is not None and c.mode not in PLAY_MODES:
        raise SetplayError(f"{where}.mode", f"unknown play mode {excerpt(c.mode)}; known: {list(PLAY_MODES)}")


def _roles(where: str, roles: Any, other: tuple[str, ...] = ()) -> None:
    if not isinstance(roles, tuple):
        raise SetplayError(where, "must be a list of role names")
    if len(roles) > LIMITS["players"]:
        raise SetplayError(where, f"at most {LIMITS['players']} players, got {len(roles)}")
    for i, r in enumerate(roles):
        if not isinstance(r, str) or not ROLE_PATTERN.fullmatch(r):
            raise SetplayError(
                f"{where}[{i}]", f"a role name is a short identifier (letters, digits, _), got {excerpt(r)}"
            )
        if r in ("us", "them"):
            raise SetplayError(f"{where}[{i}]", f"{excerpt(r)} is reserved")
        if r in other:
            raise SetplayError(f"{where}[{i}]", f"role {excerpt(r)} is both ours and theirs")
    if len(set(roles)) != len(roles):
        raise SetplayError(where, f"a role is named twice: {list(roles)}")


def _step(where: str, s: Any, sp: Setplay) -> None:
    if not isinstance(s, Step):
        raise SetplayError(where, f"must be a step, got {type(s).__name__}")
    if isinstance(s.id, bool) or not isinstance(s.id, int) or not 0 <= s.id < 10_000:
        raise SetplayError(f"{where}.id", f"must be an integer in 0..9999, got {excerpt(s.id)}")
    _number(f"{where}.wait_time", s.wait_time, 0.0, LIMITS["time"])
    _number(f"{where}.abort_time", s.abort_time, 0.0, LIMITS["time"])
    if 0.0 < s.abort_time < s.wait_time:
        raise SetplayError(f"{where}.abort_time", f"{s.abort_time:g} s would abort the step before its wait time "
                           f"({s.wait_time:g} s) is over; use 0 for no limit")  # fmt: skip
    for side, roles in (("ours", sp.our_players), ("theirs", sp.their_players)):
        places = getattr(s, side)
        if not isinstance(places, tuple):
            raise SetplayError(f"{where}.{side}", "must be a list of placements")
        seen = set()
        for i, p in enumerate(places):
            w = f"{where}.{side}[{i}]"
            if not isinstance(p, Placement):
                raise SetplayError(w, "must be a placement {role, x, y}")
            if p.role not in roles:
                raise SetplayError(f"{w}.role", f"unknown role {excerpt(p.role)}; {side} are {list(roles)}")
            if p.role in seen:
                raise SetplayError(f"{w}.role", f"role {excerpt(p.role)} is placed twice in the step")
            seen.add(p.role)
            _number(f"{w}.x", p.x, -LIMITS["coordinate"], LIMITS["coordinate"])
            _number(f"{w}.y", p.y, -LIMITS["coordinate"], LIMITS["coordinate"])
    if not s.ours:
        raise SetplayError(f"{where}.ours", "a step needs at least one of our players")
    if not isinstance(s.behaviours, tuple):
        raise SetplayError(f"{where}.behaviours", "must be a list of behaviours")
    in_step = {p.role for p in s.ours}
    acting = set()
    for i, b in enumerate(s.behaviours):
        w = f"{where}.behaviours[{i}]"
        if not isinstance(b, Behaviour):
            raise SetplayError(w, "must be a behaviour {role, action, ...}")
        if b.role not in in_step:
            raise SetplayError(
                f"{w}.role", f"{excerpt(b.role)} is not one of our players in this step ({sorted(in_step)})"
            )
        if b.role in acting:
            raise SetplayError(f"{w}.role", f"{excerpt(b.role)} has two behaviours in one step")
        acting.add(b.role)
        if b.action not in ACTIONS:
            raise SetplayError(f"{w}.action", f"unknown behaviour {excerpt(b.action)}; known: {list(ACTIONS)}")
        needs = ACTIONS[b.action]
        wants_point = any("point" in n for n in needs)
        wants_target = any("target" in n for n in needs)
        either = any("|" in n for n in needs)
        if either:
            if (b.point is None) == (b.target is None):
                raise SetplayError(w, f"'{b.action}' needs exactly one of 'target' (a role) and 'point'")
        else:
            if (b.point is not None) != wants_point:
                raise SetplayError(w, f"'{b.action}' {'needs' if wants_point else 'takes no'} 'point'")
            if (b.target is not None) != wants_target:
                raise SetplayError(w, f"'{b.action}' {'needs' if wants_target else 'takes no'} 'target'")
        if b.point is not None:
            _point(f"{w}.point", b.point)
        if b.target is not None:
            allowed = sp.their_players if b.action == "mark" else tuple(r for r in sp.our_players if r != b.role)
            if b.target not in allowed:
                who = "an opponent's role" if b.action == "mark" else "another of our roles"
                message = f"'{b.action}' needs {who} ({list(allowed)}), got {excerpt(b.target)}"
                raise SetplayError(f"{w}.target", message)
    if s.next_step is not None and (isinstance(s.next_step, bool) or not isinstance(s.next_step, int)):
        raise SetplayError(f"{where}.next_step", f"must be a step id or null, got {excerpt(s.next_step)}")
    _condition(f"{where}.condition", s.condition, sp.our_players, sp.their_players)


def check_setplay(sp: Any, source: str | None = None) -> Setplay:
    """``sp`` if it is a well-formed set play, else :class:`SetplayError` naming the place.

    Names, roles and the other strings hold no control characters (:func:`check_text`)."""
    try:
        if not isinstance(sp, Setplay):
            raise SetplayError("", f"not a set play: {type(sp).__name__}")
        check_text("name", sp.name, LIMITS["name_length"], empty=False)
        for name in ("idea", "author"):
            check_text(name, getattr(sp, name), LIMITS["name_length"])
        check_text("comment", sp.comment, LIMITS["comment_length"], lines=True)
        if sp.play_mode not in PLAY_MODES:
            raise SetplayError("play_mode", f"unknown play mode {excerpt(sp.play_mode)}; known: {list(PLAY_MODES)}")
        if sp.kind not in KINDS:
            raise SetplayError("kind", f"must be one of {list(KINDS)}, got {excerpt(sp.kind)}")
        if not isinstance(sp.invertible, bool):
            raise SetplayError("invertible", f"must be true or false, got {excerpt(sp.invertible)}")
        _point("ball", sp.ball)
        _roles("our_players", sp.our_players)
        _roles("their_players", sp.their_players, sp.our_players)
        if not sp.our_players:
            raise SetplayError("our_players", "a set play needs at least one of our players")
        _condition("abort", sp.abort, sp.our_players, sp.their_players)
        if not isinstance(sp.steps, tuple) or not sp.steps:
            raise SetplayError("steps", "a set play needs at least one step")
        if len(sp.steps) > LIMITS["steps"]:
            raise SetplayError("steps", f"at most {LIMITS['steps']} steps, got {len(sp.steps)}")
        for i, s in enumerate(sp.steps):
            _step(f"steps[{i}]", s, sp)
        # counted once every tree is known to be a shallow Condition
        nodes = sp.abort.size() + sum(s.condition.size() for s in sp.steps)
        if nodes > LIMITS["condition_nodes"]:
            raise SetplayError("", f"conditions have {nodes} nodes in all, more than {LIMITS['condition_nodes']}")
        ids = [s.id for s in sp.steps]
        if len(set(ids)) != len(ids):
            raise SetplayError("steps", f"step ids repeat: {ids}")
        # the steps form one chain from steps[0] to a finishing step, every step on it
        by_id = {s.id: (i, s) for i, s in enumerate(sp.steps)}
        seen, current = [], sp.steps[0]
        while True:
            seen.append(current.id)
            if current.next_step is None:
                break
            if current.next_step not in by_id:
                i = by_id[current.id][0]
                raise SetplayError(f"steps[{i}].next_step", f"no step has id {current.next_step}")
            if current.next_step in seen:
                i = by_id[current.id][0]
                raise SetplayError(f"steps[{i}].next_step", f"the steps form a cycle: {seen + [current.next_step]}")
            current = by_id[current.next_step][1]
        unreachable = [i for i in ids if i not in seen]
        if unreachable:
            raise SetplayError("steps", f"steps {unreachable} are never reached from the first step")
        # a role is bound to a player by where it first stands: every role must stand somewhere
        for side, roles in (("our_players", sp.our_players), ("their_players", sp.their_players)):
            placed = {p.role for st in sp.steps for p in (st.ours if side == "our_players" else st.theirs)}
            missing = [r for r in roles if r not in placed]
            if missing:
                raise SetplayError(side, f"roles {missing} are never placed in a step, so no player can take them")
    except SetplayError as err:
        if source is not None and err.source is None:
            raise SetplayError(err.where, err.message, source) from None
        raise
    return sp
