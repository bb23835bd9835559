"""Configuration of the corner kick: the scene, the action regions and the outcome codes.

Everything is expressed in the *canonical* frame: the attacked goal is at ``x = +15`` and the
corner is taken from ``y > 0``. Episodes taken from the other corner are mirrored in ``y``
on the way in (actions) and out (observations, ``infos``), so a policy only ever sees one
side; ``infos["side"]`` says which one was played.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from ..engine.ball import ROBOCUP_BALL, BallModel
from ..engine.geometry import ROBOCUP_3D, Box, Pitch
from ..engine.league import CYCLE, corner_spot
from ..engine.skills import CONTROLLED_KICK, NAO, SHORT_KICK, KickSpec, PlayerSpec, check_kick_speed
from ..engine.validation import check_choice, check_finite_number, check_in_range, check_int, excerpt

__all__ = [
    "AGENTS",
    "OUTCOMES",
    "MODES",
    "FINISHES",
    "Region",
    "Regions",
    "CornerKickConfig",
]

AGENTS = ("crosser", "kicker")
MODES = ("macro", "continuous")
FINISHES = ("kick", "tap_in")
# goal: in between the posts and under the bar; saved: an opponent touched the ball and it
# did not go in; wide / over: across the goal line beside the posts / above the bar (or, for
# wide, over a touch line after the kicker's action); short: at rest in the field after the
# kicker's action, or a cross that came to rest out of the kicker's reach; out: the cross left
# the field; fall: the crosser fell before its kick or the kicker before its action; foul: the
# crosser touched the ball a second time before anyone else; timeout.
OUTCOMES = ("goal", "saved", "wide", "over", "short", "out", "fall", "foul", "timeout")


def check_side(side: object) -> int | None:
    """``side`` if it is ``None``, ``1`` or ``-1`` (integers, not bools), else ``ValueError``."""
    if side is not None and (isinstance(side, bool) or not isinstance(side, int) or side not in (1, -1)):
        raise ValueError(f"side must be one of [None, 1, -1], got {side!r}")
    return side


# an axis-aligned rectangle; ``map`` sends [-1, 1]^2 onto it affinely (the shared geometry.Box)
Region = Box


def check_interval(name: str, value: Any) -> tuple[float, float]:
    """``value`` if it is a pair ``(low, high)`` of finite numbers with ``low <= high``."""
    if not isinstance(value, (tuple, list)) or len(value) != 2:
        raise ValueError(f"{name} must be a pair (low, high), got {excerpt(value)}")
    low, high = (check_finite_number(name, v) for v in value)
    if low > high:
        raise ValueError(f"{name} must be a pair (low, high) with low <= high, got {excerpt(value)}")
    return low, high


def check_region(name: str, value: Any) -> Box:
    """``value`` if it is a :class:`Box` of finite coordinates, each minimum at most its maximum."""
    if not isinstance(value, Box):
        raise ValueError(f"{name} must be a Region (geometry.Box), got {type(value).__name__}")
    check_interval(f"{name} x range", (value.x_min, value.x_max))
    check_interval(f"{name} y range", (value.y_min, value.y_max))
    return value


def nearest_to_origin(dx: tuple[float, float], dy: tuple[float, float]) -> float:
    """Distance from ``(0, 0)`` to the nearest point of the box ``dx`` x ``dy``."""
    return math.hypot(max(dx[0], 0.0, -dx[1]), max(dy[0], 0.0, -dy[1]))


@dataclass(frozen=True)
class Regions:
    """Where the macro actions send the players and the ball (canonical frame).

    Attributes:
        cross_y: the cross target's y range, between the posts (the seed). Its x range runs
            from the kicker's start to ``cross_x_max``, so it always lies between the kicker
            and the goal line.
        cross_x_max: nearest point to the goal line a cross may aim at.
        run: the kicker's run point: inside the penalty area, never beyond the goal line.
        kick: the kick (or tap-in) target: from the goal line to the back of the net, and
            across the goal mouth and as much again outside it, so that aiming inside the
            posts must be learned.
        crosser_start_dx, crosser_start_dy: the crosser starts this far from the ball (a
            few metres, on the corner's side).
        kicker_start: the kicker starts here, near the penalty area.

    Every range is a finite ``(low, high)`` pair and every region a finite box (checked at
    construction); :class:`CornerKickConfig` checks that they lie on its pitch.
    """

    cross_y: tuple[float, float] = (-1.05, 1.05)
    cross_x_max: float = 14.9
    run: Region = Region(13.2, 14.9, -3.0, 3.0)
    kick: Region = Region(15.0, 15.6, -3.0, 3.0)
    crosser_start_dx: tuple[float, float] = (-2.5, -0.5)
    crosser_start_dy: tuple[float, float] = (0.0, 2.0)
    kicker_start: Region = Region(10.5, 12.5, -3.0, 3.0)

    def __post_init__(self) -> None:
        for name in ("cross_y", "crosser_start_dx", "crosser_start_dy"):
            check_interval(f"Regions.{name}", getattr(self, name))
        check_finite_number("Regions.cross_x_max", self.cross_x_max)
        for name in ("run", "kick", "kicker_start"):
            check_region(f"Regions.{name}", getattr(self, name))
        if self.cross_x_max < self.kicker_start.x_max:
            raise ValueError(
                f"Regions.cross_x_max {self.cross_x_max:g} must not be short of the kicker's start "
                f"(x up to {self.kicker_start.x_max:g}): a cross aims between the kicker and the goal line"
            )

    def cross(self, kicker_start_x: float) -> Region:
        return Region(kicker_start_x, self.cross_x_max, *self.cross_y)


# Largest weight of a reward term (2000 times the seed's K = 0.5): a term's unweighted value
# stays within a few units (distances / 10, 0 or 1), so every return stays far from overflow.
MAX_REWARD_WEIGHT = 1e3
# Largest chance that a get-up attempt fails: a fallen player then lies get_up_time / (1 - 0.9), ten
# get-up times on average (15 s with the NAO's 1.5 s), the league's GroundMaxTime after which a player
# lying on the ground is moved off (FACTS A.6); at 1 it would never get up.
MAX_GET_UP_FAILURE = 0.9
# Longest episode, simulated seconds: 10 minutes, two of the league's halves.
MAX_TIME = 600.0
MAX_CYCLES = round(MAX_TIME / CYCLE)  # the same in continuous steps of one cycle


@dataclass(frozen=True)
class CornerKickConfig:
    """Validated parameters of ``corner_kick_v0`` (see the environment's docs).

    Valid ranges (checked at construction; ``ValueError`` naming the parameter):
    ``difficulty`` 0-1; ``post_reward`` (K, the seed's 0.5) and ``shaping`` 0-1000
    (:data:`MAX_REWARD_WEIGHT`); ``max_time`` ``None`` or 0.02-600 s (one 20 ms cycle to two
    of the league's 300 s halves); ``max_cycles`` ``None`` or 1-30,000 steps; ``kicker_reach``
    0.1-30 m (the seed's 1.5; 30 m is the pitch); ``physics_substeps`` 2-16; ``n_defenders``
    0-4; ``get_up_failure`` 0-0.9 (:data:`MAX_GET_UP_FAILURE`). ``ball``, ``player`` and the
    two kicks keep their own ranges (:class:`~soccerzoo.envs.engine.ball.BallModel`,
    :class:`~soccerzoo.envs.engine.skills.PlayerSpec`, :class:`~soccerzoo.envs.engine.skills.KickSpec`,
    from the league's figures), and together: the pitch is an open one with 3-D goals that
    the ball fits (diameter below the goal's width and height); both kicks launch the ball at
    most 30 m/s (:func:`~soccerzoo.envs.engine.skills.check_kick_speed`); the regions lie on the
    pitch (the kick target up to the back of the goal), and the crosser's start keeps it
    clear of the ball (its body's half diagonal plus the ball's radius).

    ``get_up_failure`` is the chance that a fallen player's attempt to get up fails, so that it
    lies another ``player.get_up_time`` (the humanoid rule book's get-up rule, which the full
    match applies with its team levels' chances: weak 0.3, medium 0.15, strong 0). The default 0
    is FC Portugal's, whose robots the corner kick models: their get-up "achieved good results"
    (the seed, §2.1.4), and the league's 1-2 s get-up times already include the cycles it takes
    to stand stably (FACTS A.8).
    """

    mode: str = "macro"
    finish: str = "kick"
    side: int | None = None
    n_defenders: int = 0
    goalkeeper: bool = False
    difficulty: float = 0.5
    post_reward: float = 0.5
    max_time: float | None = None
    max_cycles: int | None = None
    shaping: float = 0.0
    end_on_fall: bool | None = None
    kicker_reach: float = 1.5
    physics_substeps: int = 2
    get_up_failure: float = 0.0
    pitch: Pitch = ROBOCUP_3D
    ball: BallModel = ROBOCUP_BALL
    player: PlayerSpec = NAO
    cross_kick: KickSpec = SHORT_KICK
    shot: KickSpec = CONTROLLED_KICK
    regions: Regions = field(default_factory=Regions)

    def __post_init__(self) -> None:
        for name, kind in (("pitch", Pitch), ("ball", BallModel), ("player", PlayerSpec), ("cross_kick", KickSpec),
                           ("shot", KickSpec), ("regions", Regions)):  # fmt: skip
            if not isinstance(getattr(self, name), kind):
                raise ValueError(f"{name} must be a {kind.__name__}, got {type(getattr(self, name)).__name__}")
        check_choice("mode", self.mode, MODES)
        check_choice("finish", self.finish, FINISHES)
        check_side(self.side)
        check_int("n_defenders", self.n_defenders, 0, 4)
        if not isinstance(self.goalkeeper, bool):
            raise ValueError(f"goalkeeper must be True or False, got {self.goalkeeper!r}")
        check_in_range("difficulty", self.difficulty, 0.0, 1.0)
        if check_finite_number("post_reward", self.post_reward) < 0:
            raise ValueError(f"post_reward (K) must not be negative, got {excerpt(self.post_reward)}")
        check_in_range("post_reward", self.post_reward, 0.0, MAX_REWARD_WEIGHT)
        if self.max_time is not None:
            if not check_finite_number("max_time", self.max_time) > 0:
                raise ValueError(f"max_time must be positive seconds, got {excerpt(self.max_time)}")
            check_in_range("max_time", self.max_time, CYCLE, MAX_TIME)
        if self.max_cycles is not None:
            check_int("max_cycles", self.max_cycles, 1, MAX_CYCLES)
        if check_finite_number("shaping", self.shaping) < 0:
            raise ValueError(f"shaping must not be negative, got {excerpt(self.shaping)}")
        check_in_range("shaping", self.shaping, 0.0, MAX_REWARD_WEIGHT)
        if self.shaping and self.mode != "continuous":
            raise ValueError("shaping applies to mode='continuous' only (macro episodes have a single step)")
        if self.end_on_fall is not None and not isinstance(self.end_on_fall, bool):
            raise ValueError(f"end_on_fall must be None, True or False, got {excerpt(self.end_on_fall)}")
        if not check_finite_number("kicker_reach", self.kicker_reach) > 0:
            raise ValueError(f"kicker_reach must be positive, got {excerpt(self.kicker_reach)}")
        check_in_range("kicker_reach", self.kicker_reach, 0.1, 30.0)
        # one 20 ms step lets fast shots tunnel through the posts: at least two
        check_int("physics_substeps", self.physics_substeps, 2, 16)
        check_in_range("get_up_failure", self.get_up_failure, 0.0, MAX_GET_UP_FAILURE)
        if self.pitch.goal_height <= 0 or self.pitch.post_radius <= 0 or self.pitch.walled:
            raise ValueError("corner_kick needs an open pitch with 3-D goals (goal_height and post_radius > 0)")
        self._check_bodies()
        self._check_regions()

    def _check_bodies(self) -> None:
        """A ball that fits the goal and kicks that launch it at a plausible speed."""
        r = self.ball.radius
        if not (2 * r < self.pitch.goal_width and 2 * r < self.pitch.goal_height):
            raise ValueError(f"BallModel.radius {r:g} m: the ball must fit the goal")
        for kick in (self.cross_kick, self.shot):
            check_kick_speed(kick, self.ball)

    def _check_regions(self) -> None:
        """The regions lie on the pitch; the crosser starts clear of the ball."""
        reg, pitch = self.regions, self.pitch
        x_limits = {"run": pitch.half_length, "kicker_start": pitch.half_length,
                    "kick": pitch.half_length + pitch.goal_depth}  # fmt: skip
        for name, x_limit in x_limits.items():
            box = getattr(reg, name)
            if not (-x_limit <= box.x_min and box.x_max <= x_limit and -pitch.half_width <= box.y_min
                    and box.y_max <= pitch.half_width):  # fmt: skip
                raise ValueError(f"Regions.{name} {excerpt(box)} does not lie on the pitch")
        if not (abs(reg.cross_x_max) <= pitch.half_length and max(map(abs, reg.cross_y)) <= pitch.half_width):
            raise ValueError("Regions.cross_x_max and Regions.cross_y must lie on the pitch")
        clearance = math.hypot(self.player.width, self.player.depth) / 2 + self.ball.radius
        gap = nearest_to_origin(reg.crosser_start_dx, reg.crosser_start_dy)
        if gap < clearance:
            raise ValueError(
                f"the crosser may start {gap:.3g} m from the ball (Regions.crosser_start_dx, crosser_start_dy): "
                f"it must start at least {clearance:.3g} m away (half its body's diagonal plus the ball's radius)"
            )

    @property
    def time_limit(self) -> float:
        """Simulated seconds after which an episode is truncated (macro 20 s, continuous 10 s,
        or ``max_time``). ``max_cycles`` is PettingZoo's limit on steps: a continuous step is
        one 20 ms cycle, so it caps the limit at ``max_cycles`` cycles; a macro step is the
        whole set play, which any ``max_cycles`` lets finish."""
        limit = float(self.max_time) if self.max_time is not None else (20.0 if self.mode == "macro" else 10.0)
        if self.max_cycles is not None and self.mode == "continuous":
            limit = min(limit, self.max_cycles * CYCLE)
        return limit

    @property
    def ends_on_fall(self) -> bool:
        """The seed's resets: on by default in macro mode, off in continuous mode."""
        return self.mode == "macro" if self.end_on_fall is None else self.end_on_fall

    @property
    def n_opponents(self) -> int:
        return int(self.goalkeeper) + self.n_defenders

    @property
    def opponent_names(self) -> tuple[str, ...]:
        return (("goalkeeper",) if self.goalkeeper else ()) + tuple(f"defender_{i}" for i in range(self.n_defenders))

    @property
    def corner(self) -> tuple[float, float]:
        """The league's corner spot in the canonical frame (14.958, 5.483)."""
        return corner_spot(self.pitch, self.ball.radius, side=1.0)

    @property
    def cycle_substep(self) -> float:
        """Seconds per physics step."""
        return CYCLE / self.physics_substeps
