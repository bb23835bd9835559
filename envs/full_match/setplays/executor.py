"""Executing set plays in the full match: roles, steps, behaviours, transitions, outcomes.

A :class:`SetplayExecutor` runs one side's set plays in one world of a
:class:`~soccerzoo.envs.full_match.simulation.FullMatchSimulation`, the way BahiaRT runs the
FCPortugal framework's plays:

* **start** (:meth:`SetplayExecutor.start`): the play is *oriented* to the situation
  (:func:`orient`): mirrored across the x axis when it is invertible and the ball is on the
  other side from the demonstration, and shifted by the ball's offset from the demonstrated
  scene (every placement, point and box region; named zones stay where they are). Each of our
  roles is bound to the nearest standing player to the role's first position (the goalkeeper
  only for a position in its own area), each of their roles to the nearest opponent.
* **setting up** (our own restarts): the first step's participants first walk to their
  places; the step's wait and abort times count from when all stand within
  :data:`SETUP_RADIUS` of them (at most :data:`SETUP_LIMIT_S` after the start; the referee
  drops the ball after 15 s). In open play, and at the other team's restarts (they take them
  when they want), a play acts at once.
* **every cycle** (the simulation's intent hook, after the built-in team decided): the
  players of the current step walk to their positions; ``wait_time`` s after the step began
  they perform their behaviours (:data:`~.language.ACTIONS`; a kicker first walks round to
  the back of the ball, so that a pass backward does not run through its body); the teammate
  a pass was played to (for a pass into space, the step's teammate placed nearest the point)
  goes to meet the ball where it will be (FCPortugal's ActReceiveBall). Players of the play are never
  picked to chase by the built-in team; during an offensive play nobody else goes for the
  ball or takes the set piece while the play *has the ball* (``hands_off``: our restart not
  yet taken, a player of the play owning it or setting up a kick, a kick of the play on its
  way). Roles not in the current step are left to the built-in team.
  A goalkeeper in a play never leaves its penalty area, and at the team's own kick-off the
  players keep to their half (the referee would move them back).
* **passes** are played only when they are on (:meth:`SetplayExecutor._pass_on`; until then
  the passer waits behind the ball): to a teammate standing where the step sends it (within
  :data:`ARRIVE_RADIUS`), at its feet; to one still on its way, into its path (where it is
  going); into space, to the point. A pass into a path or into space needs its receiver
  within :data:`MEET_RADIUS` of the point and :data:`MEET_LEAD` nearer to it than any
  opponent; every pass needs its point free (no opponent within :data:`FREE_RADIUS`), a
  length the kicks can give (1.5-14 m), and along the ground (up to 8 m; lofted beyond, the
  built-in team's kick model) a lane no opponent stands within 1 m of.
* **after every cycle** (:meth:`SetplayExecutor.update`): once ``wait_time`` has passed and
  the step's condition holds, the play moves to the next step or *finishes*; and the play is
  abandoned when it stops making sense (below), handing its players back to the built-in team.

Outcomes (:class:`Outcome`, its ``reason`` in parentheses):

* **succeeded**: the last step's transition fired (``finished``), our team scored
  (``goal_scored``), or (defensive plays) our team was awarded a restart (``won_restart``);
* **failed**: the abort condition held (``abort_condition``), a step lasted longer than its
  ``abort_time`` (``abort_time``), the play ran longer than :data:`MAX_SETPLAY_S`
  (``too_long``), the other team scored (``goal_conceded``), or the other team was awarded a
  (new) restart (``their_restart``); an offensive play whose ball the other team won, or that
  has not had the ball for :data:`LOOSE_LIMIT_S` (``ball_lost``); a defensive play in open play
  once the ball has moved :data:`ESCAPE_MOVE` from where it was and is more than
  :data:`ESCAPE_DISTANCE` from all the step's players (``ball_escaped``);
* **interrupted** (neither): half time (``half_time``), the end of the match (``pause``), a
  restart of one's own during an offensive play (``own_restart``); a step's pass not on for
  :data:`PASS_PATIENCE_S` in open play in their half, :data:`OWN_HALF_PATIENCE_S` in our half
  or at a restart (``no_pass``); an offensive play in open play whose player on the ball, with
  no pass on and no shot to take, has an opponent within :data:`PRESSED_RADIUS` (the built-in
  team's pressure distance: it clears the ball) (``pressed``); the ball with a teammate outside
  the play for :data:`LOOSE_LIMIT_S` (``handed_back``). In these the team keeps the ball: it
  plays on without the play.

Conditions are evaluated on the world in the team's frame: the ball's *owner* is the
nearest standing player within :data:`OWNER_RADIUS` of a low ball; ``can_shoot`` needs the
role to own the ball within :data:`SHOOT_RANGE` of the goal; ``can_pass`` needs it to own the
ball, the receiver standing 2.5-14 m away and no opponent within 1 m of the line between
them; ``time_after`` counts from the step's start; ``play_mode`` names the restart from the
play's point of view (an offensive play's ``corner`` is ours, a defensive one's theirs).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..config import TEAM_SIZE, PlayMode
from ..state import B_VX, B_VY, B_X, B_Y, B_Z, M_MODE, P_DOWN, P_X, P_Y, PP_RUN, PP_WALK
from ..team import PASS_MAX, PRESSURE, SHORT_PASS_MAX
from .language import Behaviour, Condition, Placement, Region, Setplay, Step

__all__ = [
    "SetplayExecutor",
    "Situation",
    "Outcome",
    "orient",
    "Oriented",
    "situation",
    "mode_name",
    "bind_roles",
    "first_places",
    "ball_owner",
    "OWNER_RADIUS",
    "SHOOT_RANGE",
    "MAX_SETPLAY_S",
]

OWNER_RADIUS = 0.5  # m: the nearest standing player this close to a low ball owns it
SHOOT_RANGE = 9.0  # m: can_shoot within this distance of the goal's centre
MAX_SETPLAY_S = 30.0  # s: a play still running after this long has failed
KEEPER_AREA = (1.8, 3.0)  # m: depth and half width of the penalty area the goalkeeper stays in
PASS_MIN = 2.5
MARK_DISTANCE = 1.0  # m goal-side of the marked opponent
# competence of the execution (see the module docs)
SETUP_RADIUS = 1.0  # m: a participant this close to its first place is in place
SETUP_LIMIT_S = 8.0  # s: at a restart the first step waits at most this long for its participants
ARRIVE_RADIUS = 1.5  # m: a receiver this close to where the step sends it is ready for the pass
MEET_RADIUS = 6.0  # m: a pass into space (or a receiver's path) needs the receiver this close to the point
MEET_LEAD = 1.0  # m: ... and this much nearer to it than any opponent
FREE_RADIUS = 1.5  # m: a receiver (or a point) with no opponent this close is free
SHORTEST_PASS = 1.5  # m: a pass shorter than this is not played
PASS_PATIENCE_S = 3.0  # s: a step's pass not on for this long (once it may act) abandons the play
OWN_HALF_PATIENCE_S = 1.0  # s: ... with the ball in our half or at a restart (no dithering)
PRESSED_RADIUS = PRESSURE  # m: an opponent this close to the ball presses its carrier (as the team judges it)
LOOSE_LIMIT_S = 1.0  # s: an offensive play that has not controlled the ball for this long is over
TRAVEL_LIMIT_S = 4.0  # s: a kick of the play is on its way at most this long
ESCAPE_DISTANCE = 6.0  # m: a defensive play in open play is over once the ball is this far from all its players
ESCAPE_MOVE = 3.0  # m: ... and this far from where it was when the play started
X_LIMIT, Y_LIMIT = 14.8, 9.8  # positions are clipped into the pitch
CYCLE_S = 0.02

# play mode code -> (name in PLAY_MODES, team: +1 left, -1 right, 0 none)
_MODE = {
    PlayMode.KICK_OFF_LEFT: ("kick_off", 1),
    PlayMode.KICK_OFF_RIGHT: ("kick_off", -1),
    PlayMode.KICK_IN_LEFT: ("kick_in", 1),
    PlayMode.KICK_IN_RIGHT: ("kick_in", -1),
    PlayMode.CORNER_KICK_LEFT: ("corner", 1),
    PlayMode.CORNER_KICK_RIGHT: ("corner", -1),
    PlayMode.GOAL_KICK_LEFT: ("goal_kick", 1),
    PlayMode.GOAL_KICK_RIGHT: ("goal_kick", -1),
    PlayMode.FREE_KICK_LEFT: ("free_kick", 1),
    PlayMode.FREE_KICK_RIGHT: ("free_kick", -1),
    PlayMode.PLAY_ON: ("play_on", 0),
}
MODE_TABLE = {int(k): v for k, v in _MODE.items()}
_GOAL_LEFT, _GOAL_RIGHT = int(PlayMode.GOAL_LEFT), int(PlayMode.GOAL_RIGHT)
_PLAY_ON = int(PlayMode.PLAY_ON)


def mode_name(code: int) -> tuple[str | None, int]:
    """``(play mode name, team)`` of a simulation play-mode code (``None`` for pauses)."""
    return MODE_TABLE.get(int(code), (None, 0))


@dataclass
class Situation:
    """One world seen by one side, in the side's frame (attacking ``+x``)."""

    side: int  # +1 left, -1 right
    mode: str | None  # PLAY_MODES name of the current mode (None: a pause)
    mode_team: int  # +1 the mode is ours, -1 theirs, 0 play on / none
    ball: tuple[float, float]
    ball_z: float
    ours: np.ndarray  # (11, 2)
    theirs: np.ndarray  # (11, 2)
    ours_standing: np.ndarray  # (11,) bool
    theirs_standing: np.ndarray
    ball_velocity: tuple[float, float] = (0.0, 0.0)

    @property
    def kind(self) -> str:
        """The kind of play that fits: defensive at their restart, otherwise offensive."""
        return "defensive" if self.mode_team < 0 else "offensive"


def situation(state: Any, side: int, w: int = 0) -> Situation:
    """The :class:`Situation` of world ``w`` of a simulation's ``state`` for ``side``."""
    players, ball, match = state.arrays
    sg = float(side)
    us = slice(0, TEAM_SIZE) if side > 0 else slice(TEAM_SIZE, 2 * TEAM_SIZE)
    them = slice(TEAM_SIZE, 2 * TEAM_SIZE) if side > 0 else slice(0, TEAM_SIZE)
    position = players[w, :, P_X : P_Y + 1] * sg  # (22, 2): x and y are adjacent fields
    standing = players[w, :, P_DOWN] <= 0.0
    bx, by, bz, bvx, bvy = ball[w, B_X], ball[w, B_Y], ball[w, B_Z], ball[w, B_VX], ball[w, B_VY]
    name, team = mode_name(int(match[w, M_MODE]))
    return Situation(
        side=side,
        mode=name,
        mode_team=team * side,
        ball=(float(bx) * sg, float(by) * sg),
        ball_z=float(bz),
        ball_velocity=(float(bvx) * sg, float(bvy) * sg),
        ours=position[us],
        theirs=position[them],
        ours_standing=standing[us],
        theirs_standing=standing[them],
    )


@dataclass(frozen=True)
class Oriented:
    """A set play turned to a situation: ``setplay`` (mirrored if needed) shifted by ``offset``."""

    setplay: Setplay
    offset: tuple[float, float]
    mirrored: bool

    def point(self, p: tuple[float, float]) -> tuple[float, float]:
        return (
            min(max(p[0] + self.offset[0], -X_LIMIT), X_LIMIT),
            min(max(p[1] + self.offset[1], -Y_LIMIT), Y_LIMIT),
        )

    def region(self, r: Region) -> Region:
        if r.zone is not None:  # a named part of the pitch stays where it is
            return r
        # moved as its centre is (clipped into the pitch), so a region around a point stays
        # reachable where the point was clipped
        cx, cy = r.centre
        px, py = self.point((cx, cy))
        dx, dy = px - cx, py - cy
        return Region(r.x_min + dx, r.x_max + dx, r.y_min + dy, r.y_max + dy)


def orient(sp: Setplay, ball: tuple[float, float]) -> Oriented:
    """``sp`` turned to a ball at ``ball`` (team frame): mirrored when it is invertible and the
    ball is on the other side of the x axis (by more than 0.5 m), then shifted so that the
    demonstrated ball lies on the ball."""
    mirrored = sp.invertible and abs(ball[1]) > 0.5 and abs(sp.ball[1]) > 0.5 and (ball[1] > 0) != (sp.ball[1] > 0)
    if mirrored:
        sp = sp.mirrored()
    return Oriented(sp, (ball[0] - sp.ball[0], ball[1] - sp.ball[1]), mirrored)


@dataclass
class Outcome:
    """How a set play ended."""

    result: str  # "succeeded", "failed" or "interrupted"
    reason: str  # "finished", "goal_scored", "won_restart", "abort_condition", "abort_time", ...
    duration_s: float
    steps_done: int
    goal_scored: bool
    goal_conceded: bool

    @property
    def succeeded(self) -> bool:
        return self.result == "succeeded"

    @property
    def failed(self) -> bool:
        return self.result == "failed"


@dataclass
class _Run:
    oriented: Oriented
    roles: dict[str, int]  # our role -> team index (0..10)
    opponents: dict[str, int]  # their role -> index in the other team (0..10)
    step: Step
    step_began: int  # simulation cycle
    began: int
    score: tuple[int, int]  # ours, theirs at the start
    mode: int  # the play mode code at the last update
    half: int  # 1 in the second half
    ball: tuple[float, float] = (0.0, 0.0)  # where the ball was at the start (team frame)
    ready: bool = True  # the first step's participants are in place (restarts wait for them)
    steps_done: int = 0
    kicking: set[str] = field(default_factory=set)  # roles whose kick is being set up
    done: set[str] = field(default_factory=set)  # roles whose ball action of this step is over
    receiving: set[str] = field(default_factory=set)  # roles a pass of this step was played to
    passes_on: set[str] = field(default_factory=set)  # roles whose pass of this step may be played now
    blocked_since: int | None = None  # cycle since which the step's pass has not been on
    loose_since: int | None = None  # cycle since which the play has not controlled the ball
    kicked_at: int | None = None  # cycle of the play's last kick


class SetplayExecutor:
    """One side's set plays in world ``world`` of a simulation (see the module docs).

    Register it with the simulation (:meth:`attach`), :meth:`start` a play, and call
    :meth:`update` after every cycle: it returns the :class:`Outcome` when the play ends.
    """

    def __init__(self, sim: Any, side: int, world: int = 0):
        self.sim, self.side, self.world = sim, side, world
        self.team = sim.teams[0] if side > 0 else sim.teams[1]
        self.rows = range(0, TEAM_SIZE) if side > 0 else range(TEAM_SIZE, 2 * TEAM_SIZE)
        self.other = range(TEAM_SIZE, 2 * TEAM_SIZE) if side > 0 else range(0, TEAM_SIZE)
        self.sg = float(side)
        self.dh = 0.0 if side > 0 else math.pi
        self.run: _Run | None = None
        self._attached = False
        speeds = sim.params.pp[self.rows.start : self.rows.stop]
        self._walk = speeds[:, PP_WALK].astype(float)
        self._speed = speeds[:, PP_RUN].astype(float)

    # -- wiring --------------------------------------------------------------------------------
    def attach(self) -> SetplayExecutor:
        """Let the executor drive the players of its plays: from now on each play's intent hook is
        in the simulation's ``intent_hooks`` while the play runs (and only then, so that the
        simulation takes its compiled fast path between plays)."""
        self._attached = True
        if self.run is not None:
            self._hook_on()
        return self

    def _hook_on(self) -> None:
        if self._attached and self._hook not in self.sim.intent_hooks:
            self.sim.intent_hooks.append(self._hook)

    def _hook_off(self) -> None:
        if self._hook in self.sim.intent_hooks:
            self.sim.intent_hooks.remove(self._hook)

    @property
    def active(self) -> bool:
        return self.run is not None

    def clear(self) -> None:
        """Drop the running play (a new match)."""
        self.run = None
        self._hook_off()
        self.team.reserved[:, self.world] = 0.0
        self.team.hands_off[self.world] = 0.0

    # -- starting ------------------------------------------------------------------------------
    def start(self, oriented: Oriented) -> None:
        """Start ``oriented`` (from :func:`orient`) now: bind the roles (see the module docs)."""
        s = self.sim.state
        sit = situation(s, self.side, self.world)
        sp = oriented.setplay
        roles = bind_roles(first_places(oriented, ours=True), sit.ours, sit.ours_standing, keeper_only_in_area=True)
        opponents = bind_roles(first_places(oriented, ours=False), sit.theirs, sit.theirs_standing,
                               keeper_only_in_area=False)  # fmt: skip
        ours, theirs = self._score()
        self.run = _Run(oriented, roles, opponents, sp.steps[0], self.sim.cycle, self.sim.cycle, (ours, theirs),
                        int(s.mode[self.world]), int(s.second_half[self.world]))  # fmt: skip
        self.run.ball = sit.ball
        # only our own restart waits for its participants: the other team takes theirs when it wants
        self.run.ready = sit.mode == "play_on" or sp.kind == "defensive" or self._in_place(sit)
        self._reserve_step()
        self.team.hands_off[self.world] = 1.0 if sp.kind == "offensive" else 0.0
        self._hook_on()

    def _in_place(self, sit: Situation) -> bool:
        """Whether every participant of the current step stands within :data:`SETUP_RADIUS` of its place."""
        run = self.run
        for p in run.step.ours:
            x, y = sit.ours[run.roles[p.role]]
            px, py = self._place(p, sit)
            if math.hypot(px - x, py - y) > SETUP_RADIUS:
                return False
        return True

    def _place(self, p: Placement, sit: Situation) -> tuple[float, float]:
        """Where the step's placement ``p`` puts its role (a goalkeeper's place kept in its area, a
        place in the other half kept out of it at our own kick-off)."""
        x, y = self.run.oriented.point((p.x, p.y))
        if self.run.roles[p.role] == 0:
            x, y = min(max(x, -15.0), -15.0 + KEEPER_AREA[0]), min(max(y, -KEEPER_AREA[1]), KEEPER_AREA[1])
        if sit.mode == "kick_off" and sit.mode_team > 0:
            x = min(x, 0.0)
        return x, y

    def _score(self) -> tuple[int, int]:
        s, w = self.sim.state, self.world
        left, right = int(s.score_left[w]), int(s.score_right[w])
        return (left, right) if self.side > 0 else (right, left)

    # -- after each cycle ----------------------------------------------------------------------
    def update(self) -> Outcome | None:
        """Follow the running play one cycle on; its :class:`Outcome` when it ended, else ``None``."""
        run = self.run
        if run is None:
            return None
        ended = self._match_events()
        if ended is not None:
            return ended
        s, w = self.sim.state, self.world
        sp = run.oriented.setplay
        sit = situation(s, self.side, w)
        step_elapsed = (self.sim.cycle - run.step_began) * CYCLE_S
        if self._holds(sp.abort, sit, step_elapsed):
            return self._end("failed", "abort_condition", False, False)
        if not run.ready:
            return self._set_up(sit)
        if run.step.abort_time > 0.0 and step_elapsed > run.step.abort_time:
            return self._end("failed", "abort_time", False, False)
        self._track_kicks()
        follow = self._follow_ball if sp.kind == "offensive" else self._follow_escape
        ended = follow(sit) or self._check_passes(sit, step_elapsed)
        if ended is not None:
            return ended
        if step_elapsed >= run.step.wait_time and self._holds(run.step.condition, sit, step_elapsed):
            run.steps_done += 1
            if run.step.next_step is None:
                return self._end("succeeded", "finished", False, False)
            run.step = sp.step(run.step.next_step)
            run.step_began = self.sim.cycle
            run.kicking, run.done, run.receiving, run.passes_on = set(), set(), set(), set()
            run.blocked_since = None
            self._reserve_step()
        return None

    def _match_events(self) -> Outcome | None:
        """The ends the match imposes: goals, half time, pauses, new restarts, the longest play."""
        run = self.run
        s, w = self.sim.state, self.world
        ours, theirs = self._score()
        mode = int(s.mode[w])
        name, team = mode_name(mode)
        new_mode = mode != run.mode
        run.mode = mode
        if ours > run.score[0]:
            return self._end("succeeded", "goal_scored", True, False)
        if theirs > run.score[1]:
            return self._end("failed", "goal_conceded", False, True)
        if int(s.second_half[w]) != run.half:  # the referee went straight to the second half's kick-off
            return self._end("interrupted", "half_time", False, False)
        if name is None and mode not in (_GOAL_LEFT, _GOAL_RIGHT):  # before a kick-off, game over
            return self._end("interrupted", "pause", False, False)
        if new_mode and name is not None and name != "play_on":
            mine = team * self.side > 0
            if run.oriented.setplay.kind == "defensive":
                return (
                    self._end("succeeded", "won_restart", False, False)
                    if mine
                    else self._end("failed", "their_restart", False, False)
                )
            return (
                self._end("interrupted", "own_restart", False, False)
                if mine
                else self._end("failed", "their_restart", False, False)
            )
        if (self.sim.cycle - run.began) * CYCLE_S > MAX_SETPLAY_S:
            return self._end("failed", "too_long", False, False)
        return None

    def _set_up(self, sit: Situation) -> None:
        """At a restart the first step begins once its participants are in place (at most
        :data:`SETUP_LIMIT_S`): its wait and abort times count from then."""
        run = self.run
        if self._in_place(sit) or (self.sim.cycle - run.began) * CYCLE_S >= SETUP_LIMIT_S:
            run.ready = True
            run.step_began = self.sim.cycle
        return None

    def _reserve_step(self) -> None:
        """Only the current step's players stay reserved; the others return to the team."""
        run = self.run
        reserved = np.zeros(TEAM_SIZE)
        for p in run.step.ours:
            reserved[run.roles[p.role]] = 1.0
        self.team.reserved[:, self.world] = reserved

    def _track_kicks(self) -> None:
        """A ball action (pass, shot) is over once the kick it set up has fired (or failed)."""
        run, s, w = self.run, self.sim.state, self.world
        for role in list(run.roles):
            row = self.rows.start + run.roles[role]
            if float(s.kick_left[row, w]) > 0.0:
                run.kicking.add(role)
            elif role in run.kicking:
                run.kicking.discard(role)
                run.done.add(role)
                run.kicked_at = self.sim.cycle
                for b in run.step.behaviours:
                    if b.role == role and b.action == "pass_to":
                        receiver = b.target if b.target is not None else self._receiver(role, b.point)
                        if receiver != role:  # a pass into space with nobody to meet it
                            run.receiving.add(receiver)

    def _receiver(self, passer: str, point: tuple[float, float]) -> str:
        """Who meets a pass into space: the step's teammate placed nearest the point (or whose
        move_to target is nearest it)."""
        run = self.run
        px, py = point
        best, who = math.inf, passer
        targets = {b.role: b.point for b in run.step.behaviours if b.action in ("move_to", "dribble")}
        for p in run.step.ours:
            if p.role == passer:
                continue
            for q in (targets.get(p.role), (p.x, p.y)):
                if q is not None and math.hypot(q[0] - px, q[1] - py) < best:
                    best, who = math.hypot(q[0] - px, q[1] - py), p.role
        return who

    # -- competence: the ball, the passes ------------------------------------------------------
    def _in_control(self, sit: Situation) -> bool:
        """Whether the offensive play has the ball: our restart not yet taken, a player of the play
        owning it or setting up a kick, or a kick of the play on its way (our team's touch last,
        the ball still rolling or its receiver nearer to it than any opponent)."""
        run, s, w = self.run, self.sim.state, self.world
        if sit.mode not in (None, "play_on") and sit.mode_team > 0:
            return True
        if run.kicking:
            return True
        owner = ball_owner(sit)
        if owner is not None:
            return owner[0] == 1 and owner[1] in run.roles.values()
        if run.kicked_at is None or (self.sim.cycle - run.kicked_at) * CYCLE_S > TRAVEL_LIMIT_S:
            return False
        if float(s.last_team[w]) * self.sg <= 0.0:  # somebody of theirs touched it
            return False
        if math.hypot(*sit.ball_velocity) > 0.3:
            return True
        # a slow ball the pass's receiver is about to collect: nearer to it than any opponent
        bx, by = sit.ball
        theirs = float(np.hypot(sit.theirs[:, 0] - bx, sit.theirs[:, 1] - by).min())
        return any(math.hypot(*(sit.ours[run.roles[r]] - np.asarray(sit.ball))) < theirs for r in run.receiving)

    def _follow_ball(self, sit: Situation) -> Outcome | None:
        """Keep the rest of the team off the ball only while the play has it (``hands_off``); end
        the play when the other team wins the ball or the play has not had it for
        :data:`LOOSE_LIMIT_S` (failed, ``ball_lost``; ``handed_back`` when a teammate outside the
        play has it)."""
        run, w = self.run, self.world
        if self._in_control(sit):
            run.loose_since = None
            self.team.hands_off[w] = 1.0
            return None
        self.team.hands_off[w] = 0.0
        owner = ball_owner(sit)
        if owner is not None and owner[0] < 0:
            return self._end("failed", "ball_lost", False, False)
        if run.loose_since is None:
            run.loose_since = self.sim.cycle
        if (self.sim.cycle - run.loose_since) * CYCLE_S < LOOSE_LIMIT_S:
            return None
        if owner is not None:
            return self._end("interrupted", "handed_back", False, False)
        return self._end("failed", "ball_lost", False, False)

    def _follow_escape(self, sit: Situation) -> Outcome | None:
        """A defensive play in open play fails (``ball_escaped``) once the ball has moved more than
        :data:`ESCAPE_MOVE` from where it was at the start and is more than
        :data:`ESCAPE_DISTANCE` from every player of its current step: the other team has played
        its way out of it, and the team defends better without it."""
        run = self.run
        bx, by = sit.ball
        if sit.mode != "play_on" or math.hypot(bx - run.ball[0], by - run.ball[1]) <= ESCAPE_MOVE:
            return None
        players = sit.ours[[run.roles[p.role] for p in run.step.ours]]
        if float(np.hypot(players[:, 0] - sit.ball[0], players[:, 1] - sit.ball[1]).min()) > ESCAPE_DISTANCE:
            return self._end("failed", "ball_escaped", False, False)
        return None

    def _check_passes(self, sit: Situation, step_elapsed: float) -> Outcome | None:
        """Which of the step's passes may be played now (:meth:`_pass_on`); the play is abandoned
        (interrupted, handing the ball back to the team) when its pass has not been on for its
        :meth:`_patience` (``no_pass``), or, an offensive play in open play, when the ball's carrier
        is pressed with neither a pass on nor a shot to take (``pressed``)."""
        run = self.run
        if step_elapsed < run.step.wait_time:
            return None
        run.passes_on = set()
        waiting = False
        for b in run.step.behaviours:
            if b.action != "pass_to" or b.role in run.done or b.role in run.kicking:
                continue
            if self._pass_on(b, sit):
                run.passes_on.add(b.role)
            else:
                waiting = True
        if not waiting:
            run.blocked_since = None
        elif run.blocked_since is None:
            run.blocked_since = self.sim.cycle
        elif (self.sim.cycle - run.blocked_since) * CYCLE_S > self._patience(sit):
            return self._end("interrupted", "no_pass", False, False)
        if run.oriented.setplay.kind == "offensive" and sit.mode == "play_on" and self._carrier_pressed(sit):
            return self._end("interrupted", "pressed", False, False)
        return None

    def _patience(self, sit: Situation) -> float:
        """How long a step's pass may stay off before the play is abandoned: :data:`PASS_PATIENCE_S`
        in open play in their half; :data:`OWN_HALF_PATIENCE_S` in our half and at a restart, where
        the team's own play (a clearance, the taker's pass) does better than waiting."""
        return PASS_PATIENCE_S if sit.mode == "play_on" and sit.ball[0] >= 0.0 else OWN_HALF_PATIENCE_S

    def _carrier_pressed(self, sit: Situation) -> bool:
        """Whether the play's player on the ball, with no kick of its own under way or on, has an
        opponent within :data:`PRESSED_RADIUS` of the ball."""
        run = self.run
        owner = ball_owner(sit)
        if owner is None or owner[0] < 0:
            return False
        carrier = next((r for r, i in run.roles.items() if i == owner[1]), None)
        if carrier is None or carrier in run.kicking or carrier in run.passes_on:
            return False
        if any(b.role == carrier and b.action == "shoot" for b in run.step.behaviours):
            return False
        bx, by = sit.ball
        d = np.hypot(sit.theirs[:, 0] - bx, sit.theirs[:, 1] - by)
        return bool(np.any((d < PRESSED_RADIUS) & sit.theirs_standing))

    def _destination(self, role: str) -> tuple[float, float]:
        """Where the current step sends ``role``: its move_to or dribble point, else its place."""
        run = self.run
        for b in run.step.behaviours:
            if b.role == role and b.action in ("move_to", "dribble"):
                return run.oriented.point(b.point)
        p = next(p for p in run.step.ours if p.role == role)
        return run.oriented.point((p.x, p.y))

    def _pass_point(self, b: Behaviour, sit: Situation) -> tuple[tuple[float, float], int | None, bool]:
        """Where the pass ``b`` goes, who meets it (our team index, ``None``: nobody) and whether
        it is played into the receiver's path: to a teammate standing where the step sends it
        (within :data:`ARRIVE_RADIUS`) at its feet, to one still on its way ahead of it, to where it
        is going; a pass into space to its point, met by the teammate :meth:`_receiver` names."""
        run = self.run
        if b.target is None:
            who = self._receiver(b.role, b.point)
            return run.oriented.point(b.point), (run.roles[who] if who != b.role else None), True
        i = run.roles[b.target]
        rx, ry = float(sit.ours[i, 0]), float(sit.ours[i, 1])
        dx, dy = self._destination(b.target)
        if math.hypot(dx - rx, dy - ry) <= ARRIVE_RADIUS:
            return (rx, ry), i, False
        return (dx, dy), i, True

    def _pass_on(self, b: Behaviour, sit: Situation) -> bool:
        """Whether the pass ``b`` may be played now (see :meth:`_pass_point`): its receiver stands,
        and a pass into its path or into space needs it within :data:`MEET_RADIUS` of the point
        and :data:`MEET_LEAD` nearer to it than any opponent; the point is free (no opponent within
        :data:`FREE_RADIUS`) and within kicking range, and a pass along the ground (up to 8 m)
        needs a free lane."""
        bx, by = sit.ball
        point, i, ahead = self._pass_point(b, sit)
        if i is not None:
            meet = math.hypot(sit.ours[i, 0] - point[0], sit.ours[i, 1] - point[1])
            theirs = np.hypot(sit.theirs[:, 0] - point[0], sit.theirs[:, 1] - point[1])
            if not sit.ours_standing[i] or (ahead and (meet > MEET_RADIUS or meet + MEET_LEAD >= float(theirs.min()))):
                return False
        d = math.hypot(point[0] - bx, point[1] - by)
        if not SHORTEST_PASS <= d <= PASS_MAX:
            return False
        near = np.hypot(sit.theirs[:, 0] - point[0], sit.theirs[:, 1] - point[1])
        if bool(np.any((near < FREE_RADIUS) & sit.theirs_standing)):
            return False
        return d > SHORT_PASS_MAX or _lane_free((bx, by), point, sit.theirs)

    def _end(self, result: str, reason: str, scored: bool, conceded: bool) -> Outcome:
        run = self.run
        out = Outcome(result, reason, (self.sim.cycle - run.began) * CYCLE_S, run.steps_done, scored, conceded)
        self.clear()
        return out

    # -- conditions ----------------------------------------------------------------------------
    def owner(self, sit: Situation) -> tuple[int, int] | None:
        """``(team, index)`` of the ball's owner (team +1 ours, -1 theirs), or ``None``."""
        return ball_owner(sit)

    def _role_position(self, role: str, sit: Situation) -> tuple[float, float] | None:
        run = self.run
        if role in run.roles:
            return tuple(sit.ours[run.roles[role]])
        if role in run.opponents:
            return tuple(sit.theirs[run.opponents[role]])
        return None

    def _holds(self, c: Condition, sit: Situation, step_elapsed: float) -> bool:
        op = c.op
        if op == "and":
            return all(self._holds(k, sit, step_elapsed) for k in c.children)
        if op == "or":
            return any(self._holds(k, sit, step_elapsed) for k in c.children)
        if op == "not":
            return not self._holds(c.children[0], sit, step_elapsed)
        if op == "true":
            return True
        if op == "false":
            return False
        run = self.run
        if op == "time_after":
            return step_elapsed >= c.value
        if op == "play_mode":
            return sit.mode == c.mode and (c.mode == "play_on" or sit.kind == run.oriented.setplay.kind)
        if op == "ball_in":
            return run.oriented.region(c.region).contains(*sit.ball)
        if op == "player_in":
            pos = self._role_position(c.role, sit)
            return pos is not None and run.oriented.region(c.region).contains(*pos)
        owner = self.owner(sit)
        if op == "ball_owner":
            if owner is None:
                return False
            if c.target in ("us", "them"):
                return owner[0] == (1 if c.target == "us" else -1)
            return owner == (1, run.roles.get(c.target, -1))
        if op == "can_shoot":
            if owner != (1, run.roles.get(c.role, -1)):
                return False
            return math.hypot(15.0 - sit.ball[0], sit.ball[1]) <= SHOOT_RANGE
        if op == "can_pass":
            if owner != (1, run.roles.get(c.role, -1)) or c.target not in run.roles:
                return False
            i = run.roles[c.target]
            rx, ry = sit.ours[i]
            bx, by = sit.ball
            d = math.hypot(rx - bx, ry - by)
            if not (PASS_MIN <= d <= PASS_MAX) or not sit.ours_standing[i]:
                return False
            return _lane_free((bx, by), (rx, ry), sit.theirs)
        raise AssertionError(f"unchecked condition {op!r}")  # check_setplay admits only the ops above

    # -- intents (the simulation's hook) -------------------------------------------------------
    def _hook(self, sim: Any) -> None:
        run = self.run
        if run is None:
            return
        s, w, it = sim.state, self.world, sim.intents_view
        sit = situation(s, self.side, w)
        step = run.step
        acting = run.ready and (sim.cycle - run.step_began) * CYCLE_S >= step.wait_time
        behaviours = {b.role: b for b in step.behaviours} if acting else {}
        own_kick_off = sit.mode == "kick_off" and sit.mode_team > 0
        for p in step.ours:
            i = run.roles[p.role]
            target = run.oriented.point((p.x, p.y))
            b = behaviours.get(p.role)
            if p.role in run.receiving:  # a pass is on its way: go and meet the ball
                b = Behaviour(p.role, "intercept")
            plan = self._plan(b, i, target, sit) if b is not None else _Plan(*target, *self._face_ball(i, sit))
            if i == 0:  # the goalkeeper never leaves its penalty area for a play
                plan.x = min(max(plan.x, -15.0), -15.0 + KEEPER_AREA[0])
                plan.y = min(max(plan.y, -KEEPER_AREA[1]), KEEPER_AREA[1])
            if own_kick_off:  # the kicking team keeps to its own half until the ball is played
                plan.x = min(plan.x, 0.0)
            row = self.rows.start + i
            it.tx[row, w] = plan.x * self.sg
            it.ty[row, w] = plan.y * self.sg
            it.th[row, w] = plan.heading - self.dh
            near = math.hypot(plan.x - sit.ours[i, 0], plan.y - sit.ours[i, 1]) < 1.0
            it.speed[row, w] = float(self._walk[i] if (plan.walk or near) else self._speed[i])
            it.direct[row, w] = 0.0
            it.dribble[row, w] = 1.0 if plan.dribble else 0.0
            it.kick[row, w] = float(plan.kick)
            it.kick_dir[row, w] = plan.kick_dir + self.dh
            it.kick_dist[row, w] = plan.kick_dist

    def _face_ball(self, i: int, sit: Situation) -> tuple[float]:
        x, y = sit.ours[i]
        return (math.atan2(sit.ball[1] - y, sit.ball[0] - x),)

    def _plan(self, b: Behaviour, i: int, place: tuple[float, float], sit: Situation) -> _Plan:
        """Team-frame intents of our player ``i`` doing behaviour ``b`` (``place``: its position)."""
        run = self.run
        bx, by = sit.ball
        x, y = sit.ours[i]
        a = b.action
        if a in ("pass_to", "shoot"):
            if b.role in run.done:  # the ball has gone: stay and watch
                return _Plan(x, y, *self._face_ball(i, sit), walk=True)
            if a == "shoot":
                keeper_y = sit.theirs[0, 1]
                tx, ty = 15.0, -math.copysign(1.0, keeper_y if keeper_y != 0 else 1.0) * (1.05 - 0.45)
                kind = 3
            else:
                (tx, ty), _, _ = self._pass_point(b, sit)  # every role is placed (check_setplay), so bound
                kind = 1 if math.hypot(tx - bx, ty - by) <= SHORT_PASS_MAX else 2
            direction = math.atan2(ty - by, tx - bx)
            dist = min(math.hypot(tx - bx, ty - by), PASS_MAX)
            ux, uy = math.cos(direction), math.sin(direction)
            if not _behind(x, y, bx, by, ux, uy):
                return _Plan(*_around(x, y, bx, by, ux, uy), direction)  # get behind the ball first
            if a == "pass_to" and not self._pass_on(b, sit):  # wait behind the ball until the pass is on
                return _Plan(bx - 0.2 * ux, by - 0.2 * uy, direction, walk=True)
            return _Plan(bx - 0.2 * ux, by - 0.2 * uy, direction, kick=kind, kick_dir=direction, kick_dist=dist)
        if a == "dribble":
            px, py = run.oriented.point(b.point)
            direction = math.atan2(py - by, px - bx)
            if math.hypot(bx - x, by - y) <= 0.35:
                return _Plan(px, py, direction, walk=True, dribble=True)
            return _Plan(bx - 0.2 * math.cos(direction), by - 0.2 * math.sin(direction), direction)
        if a == "hold":
            direction = math.atan2(-by, 15.0 - bx)
            return _Plan(bx - 0.2 * math.cos(direction), by - 0.2 * math.sin(direction), direction, walk=True)
        if a == "move_to":
            px, py = run.oriented.point(b.point)
            return _Plan(px, py, math.atan2(by - py, bx - px))
        if a == "mark":
            j = run.opponents.get(b.target)
            if j is None:
                return _Plan(*place, *self._face_ball(i, sit))
            ox, oy = sit.theirs[j]
            gx, gy = -15.0 - ox, -oy
            g = max(math.hypot(gx, gy), 1e-6)
            return _Plan(ox + MARK_DISTANCE * gx / g, oy + MARK_DISTANCE * gy / g, math.atan2(oy - y, ox - x))
        if a == "intercept":  # meet the ball where it will be (PositionBallGoal's lead)
            lead = min(math.hypot(bx - x, by - y) / max(float(self._speed[i]), 0.3), 1.5)
            vx, vy = sit.ball_velocity
            px = min(max(bx + vx * lead, -X_LIMIT), X_LIMIT)
            py = min(max(by + vy * lead, -Y_LIMIT), Y_LIMIT)
            direction = math.atan2(-py, 15.0 - px)
            return _Plan(px - 0.2 * math.cos(direction), py - 0.2 * math.sin(direction), direction)
        # wait: hold the step's position, facing the ball
        return _Plan(*place, *self._face_ball(i, sit), walk=True)


def _behind(x: float, y: float, bx: float, by: float, ux: float, uy: float) -> bool:
    """Whether a player at ``(x, y)`` stands behind the ball for a kick along ``(ux, uy)``:
    within 0.6 m and within 35 degrees of the kick's line (a kick from elsewhere would send the
    ball back through the kicker's body)."""
    dx, dy = bx - x, by - y
    d = math.hypot(dx, dy)
    return d < 0.6 and (dx * ux + dy * uy) > math.cos(math.radians(35.0)) * d


def _around(x: float, y: float, bx: float, by: float, ux: float, uy: float) -> tuple[float, float]:
    """Where to walk to get behind the ball for a kick along ``(ux, uy)``: 0.4 m behind it, by
    way of its side (0.5 m off the line) when the player is in front of the ball."""
    back_x, back_y = bx - 0.4 * ux, by - 0.4 * uy
    if (bx - x) * ux + (by - y) * uy < 0.0:  # in front: pass the ball on the nearer side
        side = 1.0 if (x - bx) * -uy + (y - by) * ux > 0.0 else -1.0
        return back_x - 0.5 * side * uy, back_y + 0.5 * side * ux
    return back_x, back_y


@dataclass
class _Plan:
    x: float
    y: float
    heading: float
    walk: bool = False
    dribble: bool = False
    kick: int = 0
    kick_dir: float = 0.0
    kick_dist: float = 0.0


def first_places(oriented: Oriented, ours: bool) -> dict[str, tuple[float, float]]:
    """Each role's first position in the oriented play (our roles, or with ``ours`` False theirs)."""
    places: dict[str, tuple[float, float]] = {}
    for step in oriented.setplay.steps:
        for p in step.ours if ours else step.theirs:
            places.setdefault(p.role, oriented.point((p.x, p.y)))
    return places


def ball_owner(sit: Situation) -> tuple[int, int] | None:
    """``(team, index)`` of the ball's owner in ``sit`` (team +1 the situation's side, -1 the
    other), or ``None``: the nearest standing player within :data:`OWNER_RADIUS` of a low ball."""
    if sit.ball_z > 0.3:
        return None
    bx, by = sit.ball
    best, who = OWNER_RADIUS, None
    for team, pos, standing in ((1, sit.ours, sit.ours_standing), (-1, sit.theirs, sit.theirs_standing)):
        d = np.hypot(pos[:, 0] - bx, pos[:, 1] - by)
        d[~standing] = np.inf
        i = int(d.argmin())
        if d[i] <= best:
            best, who = float(d[i]), (team, i)
    return who


def _lane_free(a: tuple[float, float], b: tuple[float, float], opponents: np.ndarray, width: float = 1.0) -> bool:
    """Whether no opponent stands within ``width`` of the segment from ``a`` to ``b``."""
    ax, ay = a
    dx, dy = b[0] - ax, b[1] - ay
    length2 = max(dx * dx + dy * dy, 1e-9)
    t = np.clip(((opponents[:, 0] - ax) * dx + (opponents[:, 1] - ay) * dy) / length2, 0.0, 1.0)
    px, py = ax + t * dx, ay + t * dy
    return bool(np.all(np.hypot(opponents[:, 0] - px, opponents[:, 1] - py) > width))


def bind_roles(
    places: dict[str, tuple[float, float]], players: np.ndarray, standing: np.ndarray, keeper_only_in_area: bool
) -> dict[str, int]:
    """Roles to the nearest players, greedily by distance (a fallen player costs 5 m more; the
    goalkeeper, index 0, takes only a position inside its own penalty area when asked, unless
    every field player is taken)."""
    if not places:
        return {}
    roles = list(places)
    target = np.asarray([places[r] for r in roles], dtype=float).reshape(len(roles), 2)
    d = np.hypot(target[:, None, 0] - players[None, :, 0], target[:, None, 1] - players[None, :, 1])
    d = d + 5.0 * (~standing)[None, :]
    if keeper_only_in_area:
        in_area = (target[:, 0] < -15.0 + 1.8 + 0.5) & (np.abs(target[:, 1]) < 3.0 + 0.5)
        d[~in_area, 0] += 1e6  # last resort only
    taken = np.zeros(d.shape, dtype=bool)
    out: dict[str, int] = {}
    for _ in roles:
        k = int(np.argmin(np.where(taken, np.inf, d)))
        r, p = divmod(k, d.shape[1])
        out[roles[r]] = p
        taken[r, :] = True
        taken[:, p] = True
    return out
