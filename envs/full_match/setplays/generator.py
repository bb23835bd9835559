"""A synthetic dataset of set-play demonstrations, authored the way a crowd of spectators would.

**The dataset is synthetic.** The seed's thesis collected 382 set plays from human spectators
who watched BahiaRT's games in RoboViz and drew plays in SPlanner (the BahiaRT Setplays
Collecting Toolkit), but those demonstrations are not public (the toolkit's repository ships
the tools, not the ``setplays/`` it exports). SoccerZoo therefore ships this generator:
a fixed set of football *play ideas* (below), each demonstrated many times by a simulated
population of spectators, so that the seed's pipeline (two-level fuzzy C-means on the set-play
features, then case-based choice and execution in the 11 v 11 match) has data of the same
kind to work on. Results on it measure how well a method recovers and uses *these* ideas; they
are not the thesis's numbers.

Every demonstration is a :class:`~.language.Setplay` in the team's frame (attacking ``+x``,
``y`` to the left; the league's 30 x 20 m pitch, FACTS.md part A.2) that passes
:func:`~.language.check_setplay`. Its ``idea`` is the play idea's name (the ground truth for
the clustering's adjusted Rand index; the clustering never reads it), ``name`` is
``f"{idea}_{k:03d}"``, ``author`` the spectator (``"spectator_07"``) and ``ball`` the ball of
the scene it was drawn from: the corner spot (14.958, +-5.483) at corners (our own or, for a
defensive play, the opponent's at -14.958), a point of the touch line (y = +-9.958) at
kick-ins, the centre at the kick-off, the goal-kick spot (-14, 0), the free kick's spot, or
where the ball was in open play.

Play ideas (numbers in parentheses are the less usual variants: an extra or a missing
supporting player or opponent, an extra or a skipped step; weights in :data:`PLAY_IDEAS`):

| idea | play mode | kind | ours / theirs | steps | what happens |
|---|---|---|---|---|---|
| short_corner | corner | offensive | 3 (4) / 2 (1, 3) | 4 (3) | short pass, dribble, pass, shot |
| near_post_cross | corner | offensive | 3 (4) / 2 (3) | 2 | low cross to a near-post runner, shot |
| far_post_cross | corner | offensive | 4 (3, 5) / 3 (2, 4) | 3 | near-post decoy, lofted far-post cross, shot |
| wing_wall_pass | kick_in | offensive | 2 (3) / 1 (2) | 3 | one-two down the line, dribble or cross |
| overlap | play_on | offensive | 3 (4) / 1 (2) | 3 | full-back overlaps the winger, crosses |
| switch_of_play | play_on | offensive | 3 (4) / 2 (3) | 2 (3) | via a central pivot to the far winger |
| through_ball | play_on | offensive | 2 (3) / 2 (1, 3) | 3 | run behind the defence, ball into space, shot |
| kick_off_long_ball | kick_off | offensive | 3 (4) / 0 (1) | 2 (3) | sideways pass, long ball down the flank |
| goal_kick_to_wing | goal_kick | offensive | 3 (4) / 1 (2) | 2 (3) | short to a wide full-back, up the line |
| free_kick_layoff | free_kick | offensive | 2 (3) / 3 (4) | 2 | lay-off sideways, shot past the wall |
| free_kick_cross | free_kick | offensive | 3 (4) / 3 (2) | 2 | wide free kick crossed to a runner, shot |
| pressing | play_on | defensive | 3 (2, 4) / 3 (4) | 2 | close the carrier down, mark his options |
| zonal_block | corner | defensive | 5 (4, 6) / 2 (3) | 1 (2) | hold zones at their corner, attack the ball |
| man_marking | free_kick | defensive | 4 (3, 5) / 3 (2, 4) | 2 | goal-side marking and a blocker |

In more words:

* **short_corner**: the taker plays it short to a teammate who checks toward the ball; he
  dribbles to the corner of the penalty area (some spectators leave the dribble out) and
  passes to the striker arriving at the near post, who shoots.
* **near_post_cross**: the taker waits for the runners, then drives a low cross to the near
  post, where the first runner arrives and shoots; a second runner follows up at the far post.
* **far_post_cross**: a decoy runs to the near post and takes a defender with him; the taker
  then lofts the ball over to the far post (beyond 8 m: in the air), where a runner shoots.
* **wing_wall_pass**: from a kick-in the taker plays to a teammate who comes short, runs down
  the line past the marker and gets the ball back (a one-two); he then dribbles toward the
  goal line, or crosses to a striker when the spectator put one in the box.
* **overlap**: the winger on the ball dribbles inside and draws the opposing full-back, our
  full-back overlaps outside him, gets the ball and crosses to the centre forward.
* **switch_of_play**: the carrier on a crowded wing passes to a central pivot, who lofts the
  ball to the free winger on the far side (who may then dribble on).
* **through_ball**: the passer holds the ball in midfield while a forward runs onto the
  shoulder of the last defenders; the ball goes into the space behind them and he shoots.
* **kick_off_long_ball**: the taker rolls the kick-off sideways to a midfielder beside him
  (at a kick-off the kicking team keeps to its own half, so a pass back is impossible), who
  lofts it to a winger running down the flank (who may then dribble in); the opponents are
  in their half.
* **goal_kick_to_wing**: the goalkeeper plays the goal kick short to a full-back who has
  dropped wide of the area; he passes up the line to the winger (who may carry it on).
* **free_kick_layoff**: a free kick in front of goal is laid off sideways (free kicks are
  indirect in the league: a direct shot would not count) and a teammate shoots past the
  wall; a runner may follow for the rebound.
* **free_kick_cross**: a free kick out wide is crossed into the box, where a runner arrives
  and shoots while a second attacks the far post.
* **pressing** (the opponents won the ball in their half): our nearest player closes the
  carrier down while the others mark his passing options; once close he goes for the ball.
* **zonal_block** (their corner): one of ours guards the near post, three hold zones along the
  front of our penalty area and another the edge (the league allows three of a team in its
  own area, the goalkeeper counted); the near-post players attack the ball when it comes in
  (some spectators first wait for the kick: ``play_mode(play_on)``).
* **man_marking** (their free kick in our half): every attacker near our box is marked
  goal-side and one player blocks the line from the ball to our goal; when the kick is taken
  (``play_mode(play_on)``) the marker nearest the ball goes for it.

Why each is distinct (seed Definition 1, *semantic equivalence*): an idea fixes the
participants and what they do (the behaviour sequence), the steps and how one leads to the
next (transition conditions), the abort condition's shape and where everybody stands. Two
demonstrations of the same idea differ the way two people drawing the same play would:

* **the scene**: the ball (the free kick's spot, where the ball is in open play, the
  kick-in's point on the touch line) and everybody's positions (ranges around the idea's
  spots), and the side: every idea is drawn on the left (``y > 0``) and mirrored across the
  x axis in half the demonstrations (:meth:`~.language.Setplay.mirrored`);
* **the spectator** (:class:`Spectator`, 40 of them, some far more prolific than others):
  how precisely they drop players (Gaussian error, some snap to a 0.5 m grid), their timings
  (wait times; abort times, never shorter than the robots need to walk and dribble the
  step), whether they add a supporting player or an opponent, or leave one out, add or skip
  an optional step, give idle players an explicit ``wait``, and how they write conditions
  (``ball_owner(r)`` or ``and(ball_owner(r), time_after(t))``, ``player_in`` with or
  without a ``time_after`` fallback or ``can_pass``, a shot ending on ``time_after`` or on
  ``not(ball_owner(r))``, the idea's abort condition or an equivalent one), passes to a
  teammate (``pass_to(role)``) or to a place (``pass_to(point)``).

Football sense, for execution by the built-in team (walk 0.7 m/s, dribble about 0.4 m/s,
passes along the ground up to 8 m, lofted beyond, at most 14 m): passes are at most 13.5 m,
free kicks and kick-offs (indirect in the league) are never shot directly, an offensive play
aborts when the opponents win the ball (at corners also when the ball is cleared out of their
back zone), a defensive play succeeds when we win the ball (``ball_owner("us")``) and uses only
``mark`` / ``intercept`` / ``move_to`` / ``wait``.

:func:`generate_demonstrations` is deterministic: the same ``(n, seed)`` gives the same list
(only ``numpy.random.default_rng(seed)`` draws; no clock, no set or hash order). Ideas get
shares of ``n`` by their weights (largest remainder, so the total is exactly ``n``) and the
list is shuffled, so that its order reveals nothing about the ideas.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable, Iterable
from dataclasses import dataclass, replace

import numpy as np

from .language import Behaviour, Condition, Placement, Region, Setplay, Step, check_setplay

__all__ = [
    "PlayIdea",
    "PLAY_IDEAS",
    "Spectator",
    "N_SPECTATORS",
    "MAX_DEMONSTRATIONS",
    "generate_demonstrations",
    "idea_labels",
]

N_SPECTATORS = 40
MAX_DEMONSTRATIONS = 100_000

# the league's pitch and spots in the team's frame (FACTS.md A.2)
HALF_LENGTH, HALF_WIDTH = 15.0, 10.0
CORNER_SPOT = (14.958, 5.483)
GOAL_KICK_SPOT = (-14.0, 0.0)
TOUCH_LINE_Y = 9.958
PENALTY_DEPTH, PENALTY_HALF_WIDTH = 1.8, 3.0
THEIR_GOAL, OUR_GOAL = (15.0, 0.0), (-15.0, 0.0)
FREE_KICK_DISTANCE = 2.5  # m: where the referee moves opponents to (FreeKickMoveDist)

# the built-in team's skills, to give every step time enough (full_match docs)
WALK_SPEED, DRIBBLE_SPEED = 0.7, 0.4  # m/s
KICK_ALLOWANCE = 2.5  # s: setup of a kick plus the ball's travel
SETUP_ALLOWANCE = 4.0  # s: the first step also waits for the players to reach their places
MAX_PASS = 13.5  # m: under the longest kick (14 m)

# regions the conditions use
THEIR_BACK = Region.named("their_back")
OUR_BACK = Region.named("our_back")
OUR_MIDDLE = Region.named("our_middle")
# fixed areas are named, so that they stay where they are when a play is moved to the ball
OUR_HALF = Region.named("our_half")
OUR_AREA = Region.named("our_area")
OUR_GOAL_MOUTH = Region.named("our_goal_mouth")
THEIR_HALF = Region.named("their_half")


@dataclass(frozen=True)
class PlayIdea:
    """A football idea the synthetic spectators demonstrate.

    Attributes:
        name: the label (``Setplay.idea``).
        play_mode: the restart (or open play) it starts from, one of the language's PLAY_MODES.
        kind: ``"offensive"`` or ``"defensive"``.
        weight: its share of the dataset (the weights sum to 1).
        description: one line.
    """

    name: str
    play_mode: str
    kind: str
    weight: float
    description: str


PLAY_IDEAS: tuple[PlayIdea, ...] = (
    PlayIdea("short_corner", "corner", "offensive", 0.09, "short corner, dribble to the area's corner, pass, shot"),
    PlayIdea("near_post_cross", "corner", "offensive", 0.08, "low cross to a runner at the near post who shoots"),
    PlayIdea("far_post_cross", "corner", "offensive", 0.08, "decoy to the near post, lofted cross to the far post"),
    PlayIdea("wing_wall_pass", "kick_in", "offensive", 0.08, "one-two on the wing from a kick-in"),
    PlayIdea("overlap", "play_on", "offensive", 0.07, "the full-back overlaps the winger and crosses"),
    PlayIdea("switch_of_play", "play_on", "offensive", 0.06, "via a central pivot to the free far winger"),
    PlayIdea("through_ball", "play_on", "offensive", 0.09, "ball into the space behind the defence, shot"),
    PlayIdea("kick_off_long_ball", "kick_off", "offensive", 0.05, "sideways pass, long ball to a winger"),
    PlayIdea(
        "goal_kick_to_wing", "goal_kick", "offensive", 0.05, "short to a wide full-back, up the line to the winger"
    ),
    PlayIdea("free_kick_layoff", "free_kick", "offensive", 0.06, "free kick laid off sideways and shot past the wall"),
    PlayIdea("free_kick_cross", "free_kick", "offensive", 0.05, "wide free kick crossed to a runner in the box"),
    PlayIdea("pressing", "play_on", "defensive", 0.10, "close down the carrier, mark his options, win it"),
    PlayIdea("zonal_block", "corner", "defensive", 0.08, "zones in front of our area at their corner"),
    PlayIdea("man_marking", "free_kick", "defensive", 0.06, "goal-side marking and a blocker at their free kick"),
)


# -- spectators ----------------------------------------------------------------------------------
@dataclass(frozen=True)
class Spectator:
    """The habits of one simulated spectator (probabilities are per demonstration or per choice).

    Attributes:
        name: ``"spectator_NN"``, the demonstrations' author.
        activity: relative number of demonstrations (a few people send many).
        precision: m, standard deviation of where they drop a player or a point.
        snap: drops points on a 0.5 m grid.
        tempo: multiplies wait times.
        patience: multiplies abort times (never below what the step needs).
        round_times: types times in half seconds rather than tenths.
        extra_player: chance of one more supporting player or opponent (per optional one).
        fewer_player: chance of leaving out an optional player or opponent.
        extra_step: chance of an optional extra step (ideas that have one).
        skip_step: chance of leaving out an optional step.
        compound: chance of ``and(ball_owner(r), time_after(t))`` for ``ball_owner(r)``.
        time_fallback: chance of ``or(player_in(...), time_after(t))`` for ``player_in(...)``.
        can_pass: chance of ``can_pass(a, b)`` for "the passer has reached his spot".
        arrive_radius: m, half-side of their ``player_in`` squares.
        shot_by_time: chance of ending a shot step on ``time_after`` (else ``not(ball_owner)``).
        point_passes: chance of a pass to a place rather than to the teammate.
        explicit_wait: chance that a demonstration gives idle players a ``wait`` behaviour.
        alt_abort: chance of writing the idea's alternative abort condition.
    """

    name: str
    activity: float
    precision: float
    snap: bool
    tempo: float
    patience: float
    round_times: bool
    extra_player: float
    fewer_player: float
    extra_step: float
    skip_step: float
    compound: float
    time_fallback: float
    can_pass: float
    arrive_radius: float
    shot_by_time: float
    point_passes: float
    explicit_wait: float
    alt_abort: float


def _spectators(rng: np.random.Generator, count: int = N_SPECTATORS) -> tuple[Spectator, ...]:
    """A population of spectators with their own habits, drawn in a fixed order."""
    out = []
    for i in range(count):
        out.append(
            Spectator(
                name=f"spectator_{i:02d}",
                activity=float(rng.lognormal(0.0, 0.9)),
                precision=float(rng.uniform(0.15, 0.7)),
                snap=bool(rng.random() < 0.25),
                tempo=float(rng.lognormal(0.0, 0.3)),
                patience=float(rng.lognormal(0.2, 0.2)),
                round_times=bool(rng.random() < 0.3),
                extra_player=float(rng.beta(1.0, 14.0)),
                fewer_player=float(rng.beta(1.0, 20.0)),
                extra_step=float(rng.beta(1.0, 10.0)),
                skip_step=float(rng.beta(1.0, 14.0)),
                compound=float(rng.beta(1.2, 3.0)),
                time_fallback=float(rng.beta(1.2, 3.0)),
                can_pass=float(rng.beta(1.0, 3.0)),
                arrive_radius=float(rng.uniform(0.8, 2.0)),
                shot_by_time=float(rng.beta(3.0, 2.0)),
                point_passes=float(rng.beta(1.0, 4.0)),
                explicit_wait=float(rng.beta(1.5, 1.5)),
                alt_abort=float(rng.beta(1.0, 9.0)),
            )
        )
    return tuple(out)


# -- small geometry and condition helpers --------------------------------------------------------
def _clip_point(x: float, y: float) -> tuple[float, float]:
    return (min(max(x, -HALF_LENGTH), HALF_LENGTH), min(max(y, -HALF_WIDTH), HALF_WIDTH))


def _unit(frm: tuple[float, float], to: tuple[float, float]) -> tuple[float, float]:
    dx, dy = to[0] - frm[0], to[1] - frm[1]
    d = math.hypot(dx, dy) or 1.0
    return (dx / d, dy / d)


def _reach(frm: tuple[float, float], to: tuple[float, float], limit: float = MAX_PASS) -> tuple[float, float]:
    """``to``, pulled toward ``frm`` if a kick there would be longer than ``limit``."""
    d = math.hypot(to[0] - frm[0], to[1] - frm[1])
    if d <= limit:
        return to
    k = limit / d
    return (round(frm[0] + k * (to[0] - frm[0]), 2), round(frm[1] + k * (to[1] - frm[1]), 2))


def _around(p: tuple[float, float], radius: float) -> Region:
    """FCPortugal's point region, kept inside the language's coordinate limit (16 m)."""
    c = 16.0
    r = Region.around(p[0], p[1], radius)
    return Region(max(r.x_min, -c), min(r.x_max, c), max(r.y_min, -c), min(r.y_max, c))


def _leaf(op: str, **fields: object) -> Condition:
    return Condition(op, **fields)


def _or(*children: Condition) -> Condition:
    return Condition("or", tuple(children))


def _and(*children: Condition) -> Condition:
    return Condition("and", tuple(children))


def _not(child: Condition) -> Condition:
    return Condition("not", (child,))


def _ball_owner(target: str) -> Condition:
    return _leaf("ball_owner", target=target)


def _ball_in(region: Region) -> Condition:
    return _leaf("ball_in", region=region)


def _move(role: str, p: tuple[float, float]) -> Behaviour:
    return Behaviour(role, "move_to", point=p)


def _dribble(role: str, p: tuple[float, float]) -> Behaviour:
    return Behaviour(role, "dribble", point=p)


def _shoot(role: str) -> Behaviour:
    return Behaviour(role, "shoot")


def _hold(role: str) -> Behaviour:
    return Behaviour(role, "hold")


def _mark(role: str, opponent: str) -> Behaviour:
    return Behaviour(role, "mark", target=opponent)


def _intercept(role: str) -> Behaviour:
    return Behaviour(role, "intercept")


# -- one demonstration being authored ------------------------------------------------------------
class _Demo:
    """One spectator drawing one set play: the participants' positions, step by step.

    Positions carry over from step to step (a ``move_to`` or ``dribble`` leaves the player at
    its point), as in SPlanner, where each step starts from the previous one's end.
    """

    def __init__(self, rng: np.random.Generator, spec: Spectator):
        self.rng, self.spec = rng, spec
        self.ball: tuple[float, float] = (0.0, 0.0)
        self.ours: dict[str, tuple[float, float]] = {}  # insertion order = role order
        self.theirs: dict[str, tuple[float, float]] = {}
        self.steps: list[Step] = []
        self.waits = self.chance(spec.explicit_wait)  # this demonstration lists idle players' waits

    # randomness -------------------------------------------------------------------------------
    def u(self, low: float, high: float) -> float:
        return float(self.rng.uniform(low, high))

    def chance(self, p: float) -> bool:
        return bool(self.rng.random() < p)

    def extra(self) -> bool:
        return self.chance(self.spec.extra_player)

    def fewer(self) -> bool:
        return self.chance(self.spec.fewer_player)

    # placing ---------------------------------------------------------------------------------
    def point(self, x: float, y: float, spread: float = 1.0) -> tuple[float, float]:
        """Where the spectator drops an intended point: their error, their grid, the pitch."""
        s = self.spec.precision * spread
        x, y = x + s * float(self.rng.normal()), y + s * float(self.rng.normal())
        if self.spec.snap:
            x, y = round(x * 2.0) / 2.0, round(y * 2.0) / 2.0
        x, y = _clip_point(x, y)
        return (round(x, 2), round(y, 2))

    def our(self, role: str, x: float, y: float, spread: float = 1.0) -> None:
        self.ours[role] = self.point(x, y, spread)

    def defender(self, role: str, x: float, y: float, spread: float = 1.0) -> None:
        """One of ours at our goal, kept out of our penalty area: the league allows three of a
        team in it, the goalkeeper counted (illegal defence), so a point dropped in it moves out."""
        px, py = self.point(x, y, spread)
        if px < -HALF_LENGTH + PENALTY_DEPTH and abs(py) <= PENALTY_HALF_WIDTH:
            px = -HALF_LENGTH + PENALTY_DEPTH + 0.2
        self.ours[role] = (round(px, 2), py)

    def their(self, role: str, x: float, y: float, spread: float = 1.0) -> None:
        self.theirs[role] = self.point(x, y, spread)

    # timing ----------------------------------------------------------------------------------
    def _round_time(self, t: float, up: bool = False) -> float:
        q = 0.5 if self.spec.round_times else 0.1
        k = math.ceil(t / q - 1e-9) if up else round(t / q)
        return round(k * q, 1)

    def wait(self, base: float) -> float:
        """A wait time around ``base`` s, at the spectator's tempo."""
        if base <= 0.0:
            return 0.0
        return self._round_time(min(base * self.spec.tempo * float(self.rng.lognormal(0.0, 0.2)), 6.0))

    def seconds(self, base: float) -> float:
        """A ``time_after`` value around ``base`` s."""
        return max(self._round_time(base * self.spec.tempo * float(self.rng.lognormal(0.0, 0.2))), 0.5)

    # conditions, as this spectator writes them -----------------------------------------------
    def owner(self, role: str) -> Condition:
        """``role`` has the ball."""
        c = _ball_owner(role)
        return _and(c, _leaf("time_after", value=self.seconds(1.0))) if self.chance(self.spec.compound) else c

    def won(self) -> Condition:
        """We won the ball (a defensive play's success)."""
        c = _ball_owner("us")
        return _and(c, _leaf("time_after", value=self.seconds(0.8))) if self.chance(self.spec.compound) else c

    def arrived(self, role: str, p: tuple[float, float]) -> Condition:
        """``role`` reached the point ``p``."""
        c = _leaf("player_in", role=role, region=_around(p, round(self.spec.arrive_radius, 1)))
        if self.chance(self.spec.time_fallback):
            # "or after a while anyway": the wait for a player who will not arrive ends
            c = _or(c, _leaf("time_after", value=self.seconds(self._travel(role, p) + 1.0)))
        return c

    def ready(self, passer: str, receiver: str, p: tuple[float, float]) -> Condition:
        """The passer, on his way to ``p``, is ready to pass to ``receiver``."""
        if self.chance(self.spec.can_pass):
            return _leaf("can_pass", role=passer, target=receiver)
        return self.arrived(passer, p)

    def shot(self, role: str) -> Condition:
        """The shot has gone."""
        if self.chance(self.spec.shot_by_time):
            return _leaf("time_after", value=self.seconds(2.0))
        return _not(_ball_owner(role))

    def kicked(self) -> Condition:
        """The opponents took their restart (defensive set-up steps)."""
        c = _leaf("play_mode", mode="play_on")
        return _or(c, _leaf("time_after", value=self.seconds(3.0))) if self.chance(self.spec.time_fallback) else c

    def abort(self, usual: Condition, alternative: Condition) -> Condition:
        return alternative if self.chance(self.spec.alt_abort) else usual

    # behaviours ------------------------------------------------------------------------------
    def pass_(self, role: str, target: str, p: tuple[float, float], cross: bool = False) -> Behaviour:
        """A pass to the teammate ``target`` who will be at ``p``; some spectators pass to the place."""
        chance = 0.5 + 0.5 * self.spec.point_passes if cross else self.spec.point_passes
        if self.chance(chance):
            return Behaviour(role, "pass_to", point=_reach(self.ours[role], p))
        return Behaviour(role, "pass_to", target=target)

    # steps -----------------------------------------------------------------------------------
    def _travel(self, role: str, p: tuple[float, float]) -> float:
        here = self.ours.get(role, p)
        return math.hypot(p[0] - here[0], p[1] - here[1]) / WALK_SPEED

    def step(
        self,
        wait: float,
        behaviours: Iterable[Behaviour],
        condition: Condition,
        ball_at: tuple[float, float] | None = None,
        at_least: float = 0.0,
    ) -> None:
        """Append a step: everybody at their current places, then ``behaviours`` after ``wait``.

        ``ball_at`` (where the ball is when the step starts) lets the opponents drift toward it
        (the spectator's guess of their reaction). The abort time covers the walks and dribbles
        of the step, a kick, the players' setting up in the first step and ``at_least``.
        """
        behaviours = list(behaviours)
        if ball_at is not None:
            for role, (x, y) in self.theirs.items():
                self.theirs[role] = self.point(x + 0.3 * (ball_at[0] - x), y + 0.3 * (ball_at[1] - y), 0.5)
        acting = {b.role for b in behaviours}
        if self.waits:
            behaviours += [Behaviour(r, "wait") for r in self.ours if r not in acting]
        need = wait + KICK_ALLOWANCE + (SETUP_ALLOWANCE if not self.steps else 0.0)
        moves = [0.0]
        for b in behaviours:
            if b.action in ("move_to", "dribble"):
                speed = WALK_SPEED if b.action == "move_to" else DRIBBLE_SPEED
                here = self.ours[b.role]
                moves.append(math.hypot(b.point[0] - here[0], b.point[1] - here[1]) / speed)
        need = max(need + max(moves), at_least)
        abort = self._round_time(need * max(1.0, self.spec.patience * float(self.rng.lognormal(0.0, 0.12))), up=True)
        sid = len(self.steps)
        self.steps.append(
            Step(
                id=sid,
                wait_time=wait,
                abort_time=abort,
                ours=tuple(Placement(r, x, y) for r, (x, y) in self.ours.items()),
                theirs=tuple(Placement(r, x, y) for r, (x, y) in self.theirs.items()),
                behaviours=tuple(behaviours),
                next_step=sid + 1,
                condition=condition,
            )
        )
        for b in behaviours:  # the next step starts where this one's moves end
            if b.action in ("move_to", "dribble"):
                self.ours[b.role] = b.point

    def finish(self, idea: PlayIdea, index: int, abort: Condition, mirror: bool) -> Setplay:
        steps = self.steps[:-1] + [replace(self.steps[-1], next_step=None)]
        sp = Setplay(
            name=f"{idea.name}_{index:03d}",
            play_mode=idea.play_mode,
            kind=idea.kind,
            ball=(float(self.ball[0]), float(self.ball[1])),
            our_players=tuple(self.ours),
            their_players=tuple(self.theirs),
            abort=abort,
            steps=tuple(steps),
            invertible=True,
            idea=idea.name,
            author=self.spec.name,
            comment="synthetic demonstration (soccerzoo set-play generator)",
        )
        return check_setplay(sp.mirrored() if mirror else sp)


# -- the play ideas, each drawn on the left (y > 0) ----------------------------------------------
# Each helper places the participants, appends the steps and returns the abort condition.

# at corners the play is over when the ball is lost or cleared out of their back zone
_CORNER_ABORT = _or(_ball_owner("them"), _not(_ball_in(THEIR_BACK)))
_LOST = _ball_owner("them")


def _short_corner(d: _Demo) -> Condition:
    d.ball = CORNER_SPOT
    d.our("taker", CORNER_SPOT[0], CORNER_SPOT[1] + 0.35, spread=0.2)
    d.our("short", d.u(12.2, 13.2), d.u(6.6, 7.8))
    d.our("striker", d.u(11.5, 12.5), d.u(0.0, 2.0))
    if d.extra():
        d.our("runner", d.u(10.5, 11.5), d.u(-2.5, -0.5))
    d.their("opp_near", d.u(13.2, 13.8), d.u(3.8, 4.6))
    if not d.fewer():
        d.their("opp_centre", d.u(13.6, 14.2), d.u(0.0, 1.2))
    if d.extra():
        d.their("opp_edge", d.u(11.5, 12.5), d.u(2.5, 3.5))
    sx, sy = d.ours["short"]
    check = d.point(sx + 0.5, sy - 0.4, 0.5)  # the short player comes toward the ball
    d.step(d.wait(1.0), [d.pass_("taker", "short", check), _move("short", check)], d.owner("short"))
    area_corner = d.point(d.u(12.6, 13.4), d.u(2.8, 3.8))
    near_post = d.point(d.u(13.6, 14.3), d.u(0.3, 1.3))
    rebound = d.point(d.u(12.6, 13.4), d.u(-1.5, -0.5))
    dribbles = not d.chance(d.spec.skip_step)  # some pass at once, without the dribble
    if dribbles:
        moves = [_dribble("short", area_corner), _move("striker", near_post), _move("taker", d.point(14.0, 4.4))]
        if "runner" in d.ours:
            moves.append(_move("runner", rebound))
        d.step(d.wait(0.3), moves, d.ready("short", "striker", area_corner), ball_at=check)
        d.step(0.0, [d.pass_("short", "striker", near_post)], d.owner("striker"), ball_at=area_corner)
    else:
        moves = [d.pass_("short", "striker", near_post), _move("striker", near_post)]
        if "runner" in d.ours:
            moves.append(_move("runner", rebound))
        d.step(d.wait(1.5), moves, d.owner("striker"), ball_at=check)
    d.step(0.0, [_shoot("striker")], d.shot("striker"), ball_at=near_post)
    return d.abort(_CORNER_ABORT, _LOST)


def _near_post_cross(d: _Demo) -> Condition:
    d.ball = CORNER_SPOT
    d.our("taker", CORNER_SPOT[0], CORNER_SPOT[1] + 0.35, spread=0.2)
    d.our("near_runner", d.u(11.8, 12.8), d.u(2.0, 3.5))
    d.our("far_runner", d.u(11.0, 12.0), d.u(-1.5, 0.5))
    if d.extra():
        d.our("edge", d.u(10.0, 11.0), d.u(0.5, 2.5))
    d.their("opp_keeper", d.u(14.3, 14.7), d.u(-0.3, 0.4), spread=0.3)
    d.their("opp_marker", d.u(13.0, 13.8), d.u(1.0, 2.2))
    if d.extra():
        d.their("opp_far", d.u(13.3, 14.0), d.u(-1.8, -0.8))
    near_post = d.point(d.u(13.8, 14.4), d.u(0.8, 1.6))
    moves = [
        d.pass_("taker", "near_runner", near_post, cross=True),
        _move("near_runner", d.point(*near_post, spread=0.3)),
        _move("far_runner", d.point(d.u(13.2, 13.8), d.u(-1.2, -0.2))),
    ]
    if "edge" in d.ours:
        moves.append(_move("edge", d.point(d.u(11.5, 12.2), d.u(0.5, 1.5))))
    d.step(d.wait(1.8), moves, d.owner("near_runner"))  # the taker waits for the runs
    d.step(0.0, [_shoot("near_runner"), _move("far_runner", d.point(14.0, -0.4))], d.shot("near_runner"), near_post)
    return d.abort(_CORNER_ABORT, _LOST)


def _far_post_cross(d: _Demo) -> Condition:
    d.ball = CORNER_SPOT
    d.our("taker", CORNER_SPOT[0], CORNER_SPOT[1] + 0.35, spread=0.2)
    d.our("decoy", d.u(11.8, 12.6), d.u(2.0, 3.2))
    d.our("far_runner", d.u(10.8, 11.8), d.u(-3.2, -1.8))
    if not d.fewer():
        d.our("edge", d.u(9.8, 10.8), d.u(0.0, 2.0))
    if d.extra():
        d.our("second", d.u(11.0, 12.0), d.u(-0.5, 0.5))
    d.their("opp_keeper", d.u(14.3, 14.7), d.u(-0.3, 0.4), spread=0.3)
    d.their("opp_near", d.u(13.2, 13.8), d.u(1.2, 2.2))
    if not d.fewer():
        d.their("opp_far", d.u(13.0, 13.8), d.u(-2.2, -1.2))
    if d.extra():
        d.their("opp_edge", d.u(11.0, 12.0), d.u(0.5, 1.5))
    near_post = d.point(d.u(13.6, 14.2), d.u(1.0, 1.8))
    d.step(d.wait(0.5), [_move("decoy", near_post)], d.arrived("decoy", near_post))
    far_post = d.point(d.u(12.3, 13.1), d.u(-3.4, -2.4))  # beyond 8 m from the spot: lofted
    moves = [d.pass_("taker", "far_runner", far_post, cross=True), _move("far_runner", d.point(*far_post, spread=0.3))]
    if "edge" in d.ours:
        moves.append(_move("edge", d.point(d.u(11.0, 11.8), d.u(-0.5, 0.5))))
    d.step(d.wait(0.6), moves, d.owner("far_runner"), ball_at=CORNER_SPOT)
    follow = [_move("second", d.point(13.9, -0.3))] if "second" in d.ours else []
    d.step(0.0, [_shoot("far_runner")] + follow, d.shot("far_runner"), ball_at=far_post)
    return d.abort(_CORNER_ABORT, _LOST)


def _wing_wall_pass(d: _Demo) -> Condition:
    bx = d.u(-3.0, 8.0)
    d.ball = (round(bx, 2), TOUCH_LINE_Y)
    d.our("taker", bx - 0.3, HALF_WIDTH, spread=0.2)
    d.our("wall", bx + d.u(2.0, 3.5), d.u(6.8, 7.8))
    if d.extra():
        d.our("striker", min(bx + d.u(8.0, 10.0), 12.5), d.u(0.5, 2.5))
    wx, wy = d.ours["wall"]
    d.their("opp_wall", wx + d.u(0.5, 1.2), wy - d.u(0.3, 1.0))
    if d.extra():
        d.their("opp_back", bx + d.u(5.0, 7.0), d.u(6.0, 8.0))
    check = d.point(wx - 0.5, wy + 0.5, 0.4)  # the wall comes short
    d.step(d.wait(1.0), [d.pass_("taker", "wall", check), _move("wall", check)], d.owner("wall"))
    run = d.point(min(bx + d.u(5.0, 7.0), 13.0), d.u(8.3, 9.3))  # down the line past the marker
    d.step(d.wait(0.8), [_move("taker", run), d.pass_("wall", "taker", run)], d.owner("taker"), ball_at=check)
    if "striker" in d.ours:
        box = _reach(run, d.point(d.u(12.8, 13.8), d.u(0.2, 1.5)))
        moves = [d.pass_("taker", "striker", box, cross=True), _move("striker", box)]
        d.step(d.wait(0.5), moves, d.owner("striker"), ball_at=run)
    else:
        goal_line = d.point(min(run[0] + d.u(2.0, 3.0), 13.8), d.u(5.0, 6.5))
        d.step(0.0, [_dribble("taker", goal_line)], d.arrived("taker", goal_line), ball_at=run)
    return d.abort(_LOST, _or(_LOST, _ball_in(OUR_BACK)))


def _overlap(d: _Demo) -> Condition:
    bx, by = d.u(-1.0, 7.0), d.u(5.5, 8.0)
    d.ball = (round(bx, 2), round(by, 2))
    d.our("winger", bx, by, spread=0.2)
    d.our("fullback", bx - d.u(4.0, 6.0), min(by + d.u(0.0, 1.5), 9.5))
    d.our("forward", min(bx + d.u(4.0, 6.0), 12.0), d.u(0.0, 2.5))
    if d.extra():
        d.our("midfielder", bx - d.u(1.0, 3.0), d.u(2.0, 4.0))
    d.their("opp_fullback", bx + d.u(1.5, 2.5), by - d.u(0.3, 1.2))
    if d.extra():
        d.their("opp_centreback", min(bx + d.u(5.0, 7.0), 13.0), d.u(1.0, 3.0))
    inside = d.point(bx + d.u(1.0, 2.0), by - d.u(1.5, 2.5))  # draws the full-back inside
    outside = d.point(bx + d.u(3.5, 5.0), d.u(8.5, 9.5))
    d.step(d.wait(0.3), [_dribble("winger", inside), _move("fullback", outside)], d.arrived("fullback", outside))
    d.step(0.0, [d.pass_("winger", "fullback", outside)], d.owner("fullback"), ball_at=inside)
    box = _reach(outside, d.point(d.u(12.5, 13.8), d.u(-0.5, 1.5)))  # a deep overlap crosses short of it
    moves = [d.pass_("fullback", "forward", box, cross=True), _move("forward", box)]
    if "midfielder" in d.ours:
        moves.append(_move("midfielder", d.point(d.u(9.5, 11.0), d.u(1.0, 3.0))))
    d.step(d.wait(0.5), moves, d.owner("forward"), ball_at=outside)
    return d.abort(_LOST, _or(_LOST, _ball_in(OUR_BACK)))


def _switch_of_play(d: _Demo) -> Condition:
    bx, by = d.u(-6.0, 3.0), d.u(4.5, 8.0)
    d.ball = (round(bx, 2), round(by, 2))
    d.our("carrier", bx, by, spread=0.2)
    d.our("pivot", bx + d.u(-1.0, 1.5), d.u(-0.5, 1.5))
    d.our("far_winger", bx + d.u(4.0, 7.0), -d.u(7.0, 8.5))
    if d.extra():
        d.our("far_fullback", bx + d.u(0.0, 2.0), -d.u(5.0, 6.5))
    d.their("opp_press", bx + d.u(1.0, 2.0), by - d.u(0.5, 1.5))
    px, py = d.ours["pivot"]
    d.their("opp_midfielder", px + d.u(1.5, 2.5), py + d.u(-1.0, 1.0))
    if d.extra():
        fx, fy = d.ours["far_winger"]
        d.their("opp_far", fx + d.u(1.5, 3.0), fy + d.u(0.5, 1.5))
    check = d.point(px - 0.4, py + 0.6, 0.4)
    d.step(d.wait(0.3), [d.pass_("carrier", "pivot", check), _move("pivot", check)], d.owner("pivot"))
    wing = _reach(check, d.point(bx + d.u(7.0, 10.0), -d.u(7.0, 8.8)))  # lofted, under 14 m
    moves = [d.pass_("pivot", "far_winger", wing), _move("far_winger", wing)]
    if "far_fullback" in d.ours:
        moves.append(_move("far_fullback", d.point(bx + d.u(3.0, 5.0), -d.u(5.0, 6.5))))
    d.step(d.wait(0.5), moves, d.owner("far_winger"), ball_at=check)
    if d.chance(d.spec.extra_step):  # and the winger carries it on
        on = d.point(min(wing[0] + d.u(2.0, 3.0), 13.0), -d.u(5.0, 6.5))
        d.step(0.0, [_dribble("far_winger", on)], d.arrived("far_winger", on), ball_at=wing)
    return d.abort(_LOST, _or(_LOST, _ball_in(OUR_BACK)))


def _through_ball(d: _Demo) -> Condition:
    bx, by = d.u(1.0, 5.0), d.u(-3.0, 3.0)
    d.ball = (round(bx, 2), round(by, 2))
    d.our("passer", bx, by, spread=0.2)
    d.our("runner", bx + d.u(4.0, 5.5), min(by + d.u(1.5, 3.0), 9.0))
    if d.extra():
        d.our("decoy", bx + d.u(4.0, 5.5), max(by - d.u(2.0, 3.0), -9.0))
    d.their("opp_centreback1", bx + d.u(5.5, 7.0), by + d.u(0.5, 1.5))
    if not d.fewer():
        d.their("opp_centreback2", bx + d.u(5.5, 7.0), by - d.u(1.0, 2.0))
    if d.extra():
        d.their("opp_midfielder", bx + d.u(1.5, 2.5), by + d.u(-0.5, 0.5))
    shoulder = d.point(bx + d.u(5.0, 6.0), by + d.u(0.5, 1.5))
    moves = [_hold("passer"), _move("runner", shoulder)]
    if "decoy" in d.ours:
        moves.append(_move("decoy", d.point(bx + d.u(6.0, 7.0), by - d.u(3.0, 4.0))))
    if d.chance(d.spec.can_pass):
        ready = _leaf("can_pass", role="passer", target="runner")
    else:
        ready = d.arrived("runner", shoulder)
    d.step(0.0, moves, ready)
    space = d.point(min(bx + d.u(7.0, 8.5), 13.2), by + d.u(-0.5, 0.5))  # behind the last defender
    moves = [d.pass_("passer", "runner", space, cross=True), _move("runner", space)]
    d.step(d.wait(0.2), moves, d.owner("runner"), ball_at=(bx, by))
    d.step(0.0, [_shoot("runner")], d.shot("runner"), ball_at=space)
    return d.abort(_LOST, _or(_LOST, _ball_in(OUR_BACK)))


def _kick_off_long_ball(d: _Demo) -> Condition:
    d.ball = (0.0, 0.0)
    d.our("taker", -0.35, 0.0, spread=0.1)
    # the pivot stands beside the taker: at a kick-off the kicking team keeps to its own half,
    # so the first pass goes sideways (a pass back would need the taker in the other half)
    d.our("pivot", d.u(-0.8, -0.3), d.u(2.0, 3.0))  # on the winger's side (half the plays are mirrored)
    d.our("winger", d.u(-3.5, -2.0), d.u(5.5, 7.0))
    if d.extra():
        d.our("far_winger", d.u(-3.5, -2.0), -d.u(5.5, 7.0))
    if d.extra():  # the opponents stand in their half, out of the centre circle
        d.their("opp_forward", d.u(2.2, 3.0), d.u(-1.0, 1.0), spread=0.3)
    pivot = d.ours["pivot"]
    d.step(d.wait(0.5), [d.pass_("taker", "pivot", pivot)], d.owner("pivot"))
    flank = _reach(pivot, d.point(d.u(5.5, 7.5), d.u(5.5, 7.0)))
    moves = [d.pass_("pivot", "winger", flank, cross=True), _move("winger", flank)]
    moves.append(_move("taker", d.point(d.u(6.0, 8.0), d.u(0.0, 2.0))))
    if "far_winger" in d.ours:
        moves.append(_move("far_winger", d.point(d.u(7.0, 9.0), -d.u(3.0, 5.0))))
    d.step(d.wait(0.6), moves, d.owner("winger"), ball_at=pivot)
    if d.chance(d.spec.extra_step):  # and the winger dribbles in
        on = d.point(min(flank[0] + d.u(2.0, 3.0), 12.5), d.u(3.5, 5.0))
        d.step(0.0, [_dribble("winger", on)], d.arrived("winger", on), ball_at=flank)
    return d.abort(_or(_LOST, _ball_in(OUR_BACK)), _LOST)


def _goal_kick_to_wing(d: _Demo) -> Condition:
    d.ball = GOAL_KICK_SPOT
    d.our("keeper", GOAL_KICK_SPOT[0] - 0.3, 0.0, spread=0.2)
    d.our("fullback", d.u(-12.5, -11.5), d.u(4.5, 6.0))
    d.our("winger", d.u(-7.0, -4.0), d.u(7.5, 9.0))
    if d.extra():
        d.our("midfielder", d.u(-9.0, -7.0), d.u(1.0, 3.0))
    d.their("opp_forward", d.u(-10.0, -8.0), d.u(2.0, 4.0))
    if d.extra():
        wx, wy = d.ours["winger"]
        d.their("opp_winger", wx + d.u(1.0, 2.0), wy - d.u(0.5, 1.5))
    fx, fy = d.ours["fullback"]
    wide = d.point(fx - 0.5, min(fy + 0.8, 9.5), 0.4)  # drops wide of the area
    d.step(d.wait(1.0), [d.pass_("keeper", "fullback", wide), _move("fullback", wide)], d.owner("fullback"))
    line = _reach(wide, d.point(d.u(-4.0, -1.0), d.u(8.0, 9.3)))
    moves = [d.pass_("fullback", "winger", line), _move("winger", line)]
    if "midfielder" in d.ours:
        moves.append(_move("midfielder", d.point(d.u(-5.0, -3.0), d.u(2.0, 4.0))))
    d.step(d.wait(0.3), moves, d.owner("winger"), ball_at=wide)
    if d.chance(d.spec.extra_step):  # and the winger carries it forward
        on = d.point(line[0] + d.u(2.0, 3.0), d.u(7.0, 8.5))
        d.step(0.0, [_dribble("winger", on)], d.arrived("winger", on), ball_at=line)
    return d.abort(_LOST, _or(_LOST, _leaf("player_in", role="opp_forward", region=OUR_AREA)))


def _free_kick_layoff(d: _Demo) -> Condition:
    bx, by = d.u(6.5, 10.5), d.u(-3.5, 3.5)
    d.ball = (round(bx, 2), round(by, 2))
    gx, gy = _unit(d.ball, THEIR_GOAL)
    px, py = -gy, gx  # to the left of the line to goal
    d.our("taker", bx - 0.5 * gx, by - 0.5 * gy, spread=0.2)
    side = d.u(1.5, 2.5)
    d.our("shooter", bx + side * px - 0.5 * gx, by + side * py - 0.5 * gy)
    if d.extra():
        d.our("runner", bx + 2.5 * gx - 2.0 * px, by + 2.5 * gy - 2.0 * py)
    d.their("opp_keeper", d.u(14.3, 14.7), 0.25 * by, spread=0.3)
    wx, wy = bx + FREE_KICK_DISTANCE * gx, by + FREE_KICK_DISTANCE * gy
    d.their("opp_wall1", wx + 0.45 * px, wy + 0.45 * py, spread=0.3)
    d.their("opp_wall2", wx - 0.45 * px, wy - 0.45 * py, spread=0.3)
    if d.extra():
        d.their("opp_wall3", wx + 1.35 * px, wy + 1.35 * py, spread=0.3)
    meet = d.point(bx + d.u(1.3, 2.0) * px + 0.3 * gx, by + d.u(1.3, 2.0) * py + 0.3 * gy, 0.4)
    d.step(d.wait(1.0), [d.pass_("taker", "shooter", meet), _move("shooter", meet)], d.owner("shooter"))
    follow = [_move("runner", d.point(d.u(13.3, 14.0), 0.3 * by))] if "runner" in d.ours else []
    d.step(0.0, [_shoot("shooter")] + follow, d.shot("shooter"), ball_at=meet)
    return d.abort(_LOST, _or(_LOST, _not(_ball_in(THEIR_HALF))))


def _free_kick_cross(d: _Demo) -> Condition:
    bx, by = d.u(5.0, 10.0), d.u(5.0, 8.5)
    d.ball = (round(bx, 2), round(by, 2))
    d.our("taker", bx - 0.4, by + 0.3, spread=0.2)
    d.our("target", d.u(10.5, 11.5), d.u(0.5, 2.5))
    d.our("far_runner", d.u(10.0, 11.0), d.u(-2.5, -0.5))
    if d.extra():
        d.our("edge", d.u(8.0, 9.5), d.u(0.0, 2.0))
    d.their("opp_keeper", d.u(14.2, 14.7), d.u(-0.2, 0.6), spread=0.3)
    d.their("opp_defender1", d.u(12.0, 13.0), d.u(0.8, 2.2))
    if not d.fewer():
        d.their("opp_defender2", d.u(12.0, 13.0), d.u(-1.8, -0.4))
    box = d.point(d.u(12.5, 13.5), d.u(0.0, 1.5))
    moves = [d.pass_("taker", "target", box, cross=True), _move("target", d.point(*box, spread=0.3))]
    moves.append(_move("far_runner", d.point(d.u(12.5, 13.5), d.u(-2.0, -1.0))))
    if "edge" in d.ours:
        moves.append(_move("edge", d.point(d.u(10.0, 11.0), d.u(0.0, 1.5))))
    d.step(d.wait(1.6), moves, d.owner("target"))  # the runners arrive as the ball does
    d.step(0.0, [_shoot("target")], d.shot("target"), ball_at=box)
    return d.abort(_LOST, _or(_LOST, _not(_ball_in(THEIR_HALF))))


def _pressing(d: _Demo) -> Condition:
    bx, by = d.u(1.0, 10.0), d.u(0.5, 6.0)  # they won the ball in their half
    d.ball = (round(bx, 2), round(by, 2))
    d.their("opp_carrier", bx, by, spread=0.2)
    d.their("opp_option1", bx - d.u(2.0, 4.0), min(by + d.u(3.0, 5.0), 9.5))
    d.their("opp_option2", min(bx + d.u(1.0, 3.0), 14.0), by - d.u(3.0, 5.0))
    if d.extra():
        d.their("opp_option3", bx - d.u(5.0, 7.0), by - d.u(0.0, 2.0))
    d.our("presser", bx - d.u(2.0, 3.5), by + d.u(-1.0, 1.0))
    d.our("cover1", bx - d.u(3.0, 5.0), min(by + d.u(2.5, 4.0), 9.5))
    if not d.fewer():
        d.our("cover2", bx - d.u(2.0, 4.0), by - d.u(2.5, 4.0))
    if d.extra():
        d.our("cover3", bx - d.u(6.0, 8.0), 0.3 * by)
    close = d.point(bx - d.u(0.8, 1.3), by + d.u(-0.3, 0.3), 0.3)

    def cover() -> list[Behaviour]:
        out = [_mark("cover1", "opp_option1")]
        if "cover2" in d.ours:
            out.append(_mark("cover2", "opp_option2"))
        if "cover3" in d.ours:
            out.append(
                _mark("cover3", "opp_option3") if "opp_option3" in d.theirs else _move("cover3", d.ours["cover3"])
            )
        return out

    d.step(0.0, [_move("presser", close)] + cover(), d.arrived("presser", close))
    d.step(0.0, [_intercept("presser")] + cover(), d.won(), ball_at=d.ball, at_least=d.u(4.0, 6.0))
    return d.abort(_or(_ball_in(OUR_MIDDLE), _ball_in(OUR_BACK)), _ball_in(OUR_HALF))


def _zonal_block(d: _Demo) -> Condition:
    # one zone player at the near post, the others hold a line just in front of the (1.8 m
    # deep) penalty area: with the goalkeeper that is as many as the league allows in it
    d.ball = (-CORNER_SPOT[0], CORNER_SPOT[1])  # their corner, at our goal
    d.our("near_post", -14.5, d.u(1.1, 1.6), spread=0.2)
    d.defender("zone_near", d.u(-12.9, -12.6), d.u(1.6, 2.4), spread=0.3)
    d.defender("zone_centre", d.u(-12.9, -12.6), d.u(-0.3, 0.5), spread=0.3)
    d.defender("zone_far", d.u(-12.9, -12.6), d.u(-2.2, -1.4), spread=0.3)
    if not d.fewer():
        d.defender("edge", d.u(-11.6, -10.8), d.u(0.0, 1.5))
    if d.extra():
        d.defender("front", d.u(-13.6, -13.0), d.u(3.3, 3.8), spread=0.3)  # blocks a short corner, 2 m off
    d.their("opp_target1", d.u(-12.2, -11.4), d.u(0.5, 2.0))
    d.their("opp_target2", d.u(-12.0, -11.0), d.u(-2.0, -0.5))
    if d.extra():
        d.their("opp_target3", d.u(-10.5, -9.5), d.u(-0.5, 0.5))
    if d.chance(d.spec.extra_step):  # set the zones, then react once the corner is taken
        d.step(0.0, [Behaviour(r, "wait") for r in d.ours], d.kicked())
    react = [_intercept("near_post"), _intercept("zone_near")]
    if "edge" in d.ours:
        ex, ey = d.ours["edge"]
        react.append(_move("edge", d.point(ex - 0.5, ey + 0.5, 0.3)))
    d.step(0.0, react, d.won(), at_least=d.u(8.0, 12.0))
    return d.abort(_ball_in(OUR_GOAL_MOUTH), _ball_in(OUR_AREA))


def _man_marking(d: _Demo) -> Condition:
    bx, by = d.u(-11.0, -5.5), d.u(0.5, 6.0)  # their free kick in our half
    d.ball = (round(bx, 2), round(by, 2))
    k = 3 + (1 if d.extra() else 0) - (1 if d.fewer() else 0)
    ys = np.linspace(-2.5, 2.5, k) + 0.15 * by
    for i in range(k):
        d.their(f"opp_{i + 1}", d.u(-12.0, -9.5), float(ys[i]) + d.u(-0.5, 0.5))
    for i in range(k):  # goal-side of each attacker
        ax, ay = d.theirs[f"opp_{i + 1}"]
        gx, gy = _unit((ax, ay), OUR_GOAL)
        d.defender(f"marker_{i + 1}", ax + 0.8 * gx, ay + 0.8 * gy, spread=0.3)
    gx, gy = _unit(d.ball, OUR_GOAL)
    if not d.fewer():  # a wall on the line from the ball to our goal
        d.defender("blocker", bx + FREE_KICK_DISTANCE * gx, by + FREE_KICK_DISTANCE * gy, spread=0.3)
    marks = [_mark(f"marker_{i + 1}", f"opp_{i + 1}") for i in range(k)]
    d.step(0.0, marks, d.kicked())
    # when the kick is taken the marker nearest the ball goes for it, the others stay on theirs
    near = min(range(k), key=lambda i: math.dist(d.ours[f"marker_{i + 1}"], d.ball))
    react = [_intercept(f"marker_{i + 1}") if i == near else marks[i] for i in range(k)]
    d.step(0.0, react, d.won(), at_least=d.u(5.0, 7.0))
    return d.abort(_ball_in(OUR_AREA), _or(_ball_in(OUR_AREA), _ball_in(OUR_GOAL_MOUTH)))


_BUILDERS: dict[str, Callable[[_Demo], Condition]] = {
    "short_corner": _short_corner,
    "near_post_cross": _near_post_cross,
    "far_post_cross": _far_post_cross,
    "wing_wall_pass": _wing_wall_pass,
    "overlap": _overlap,
    "switch_of_play": _switch_of_play,
    "through_ball": _through_ball,
    "kick_off_long_ball": _kick_off_long_ball,
    "goal_kick_to_wing": _goal_kick_to_wing,
    "free_kick_layoff": _free_kick_layoff,
    "free_kick_cross": _free_kick_cross,
    "pressing": _pressing,
    "zonal_block": _zonal_block,
    "man_marking": _man_marking,
}


# -- the dataset ---------------------------------------------------------------------------------
def _counts(n: int) -> list[int]:
    """Shares of ``n`` by weight, largest remainder first (ties: the earlier idea)."""
    total = sum(i.weight for i in PLAY_IDEAS)
    quotas = [n * i.weight / total for i in PLAY_IDEAS]
    counts = [math.floor(q) for q in quotas]
    order = sorted(range(len(quotas)), key=lambda j: (-(quotas[j] - counts[j]), j))
    for j in order[: n - sum(counts)]:
        counts[j] += 1
    return counts


def _integer(name: str, value: object, low: int, high: int | None = None) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ValueError(f"{name} must be an integer, got {value!r}")
    value = int(value)
    if value < low or (high is not None and value > high):
        bounds = f">= {low}" if high is None else f"in [{low}, {high}]"
        raise ValueError(f"{name} must be {bounds}, got {value}")
    return value


def generate_demonstrations(n: int = 382, seed: int = 0) -> list[Setplay]:
    """``n`` synthetic set-play demonstrations (the thesis had 382), in a shuffled order.

    Args:
        n: how many, 1 to :data:`MAX_DEMONSTRATIONS`; shared among :data:`PLAY_IDEAS` by weight.
        seed: seeds ``numpy.random.default_rng``; the same ``(n, seed)`` gives the same list.

    Returns:
        Set plays that pass :func:`~.language.check_setplay`, each with its ``idea``.
    """
    n = _integer("n", n, 1, MAX_DEMONSTRATIONS)
    seed = _integer("seed", seed, 0)
    rng = np.random.default_rng(seed)
    spectators = _spectators(rng)
    activity = np.array([s.activity for s in spectators])
    activity = activity / activity.sum()
    out: list[Setplay] = []
    for idea, count in zip(PLAY_IDEAS, _counts(n)):
        build = _BUILDERS[idea.name]
        for k in range(count):
            d = _Demo(rng, spectators[int(rng.choice(len(spectators), p=activity))])
            abort = build(d)
            out.append(d.finish(idea, k, abort, mirror=d.chance(0.5)))
    return [out[i] for i in rng.permutation(len(out))]


def idea_labels(setplays: Iterable[Setplay]) -> list[str]:
    """The play idea of each set play (the clustering's ground truth)."""
    return [sp.idea for sp in setplays]
