"""Configuration of the full match: play modes, team strength levels, formations, arguments.

Coordinates are in the *simulation frame*: the left team attacks ``+x`` in both halves.
At half time the teams swap ends, which on the league's symmetric pitch is the same as
turning the whole world by 180 degrees; the simulation does exactly that and keeps a flag
(``second_half``), so rules, the built-in team and observations never mirror anything
except the right team's view (it sees the world turned by 180 degrees, attacking ``+x``
too). Rendering and the ball positions of the heat map are turned back where the physical
ends matter.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from enum import IntEnum
from typing import ClassVar

from ..engine.ball import ROBOCUP_BALL, BallModel
from ..engine.geometry import ROBOCUP_3D, Pitch
from ..engine.skills import CONTROLLED_KICK, NAO, SHORT_KICK, KickSpec, PlayerSpec, check_kick_speed, check_label
from ..engine.validation import check_bounds, check_choice, check_fields, check_int, excerpt

__all__ = [
    "PlayMode",
    "SET_PLAY_MODES",
    "TEAM_SIZE",
    "AGENTS",
    "ROLES",
    "SKILLS",
    "LEVELS",
    "TeamLevel",
    "LONG_KICK",
    "KICKS",
    "FORMATION",
    "KICK_OFF_FORMATION",
    "FullMatchConfig",
]

TEAM_SIZE = 11
AGENTS = tuple(f"left_{i}" for i in range(TEAM_SIZE)) + tuple(f"right_{i}" for i in range(TEAM_SIZE))
# player index -> role (the seed's Tactical Intelligence Center: goalkeeper, defenders,
# midfielders, forwards); the same for both teams
ROLES = ("goalkeeper",) + ("defender",) * 4 + ("midfielder",) * 3 + ("forward",) * 3


class PlayMode(IntEnum):
    """The league's play modes, numbered as rcssserver3d's ``TPlayMode`` (``soccertypes.h``)."""

    BEFORE_KICK_OFF = 0
    KICK_OFF_LEFT = 1
    KICK_OFF_RIGHT = 2
    PLAY_ON = 3
    KICK_IN_LEFT = 4
    KICK_IN_RIGHT = 5
    CORNER_KICK_LEFT = 6
    CORNER_KICK_RIGHT = 7
    GOAL_KICK_LEFT = 8
    GOAL_KICK_RIGHT = 9
    OFFSIDE_LEFT = 10  # the league disables offside (UseOffside false): never entered
    OFFSIDE_RIGHT = 11
    GAME_OVER = 12
    GOAL_LEFT = 13
    GOAL_RIGHT = 14
    FREE_KICK_LEFT = 15
    FREE_KICK_RIGHT = 16
    DIRECT_FREE_KICK_LEFT = 17  # awarded only by a human referee in the league: never entered
    DIRECT_FREE_KICK_RIGHT = 18
    PASS_LEFT = 19  # an optional mode a team asks for: not modelled
    PASS_RIGHT = 20


NUM_MODES = 21
# which team a mode belongs to: +1 left, -1 right, 0 neither
MODE_TEAM = tuple(1 if m.name.endswith("LEFT") else (-1 if m.name.endswith("RIGHT") else 0) for m in sorted(PlayMode))
# the set plays a team takes with the ball pinned and opponents kept 2 m away
SET_PLAY_MODES = (
    PlayMode.KICK_OFF_LEFT,
    PlayMode.KICK_OFF_RIGHT,
    PlayMode.KICK_IN_LEFT,
    PlayMode.KICK_IN_RIGHT,
    PlayMode.CORNER_KICK_LEFT,
    PlayMode.CORNER_KICK_RIGHT,
    PlayMode.GOAL_KICK_LEFT,
    PlayMode.GOAL_KICK_RIGHT,
    PlayMode.FREE_KICK_LEFT,
    PlayMode.FREE_KICK_RIGHT,
)
# indirect set plays: the ball must touch another player before a goal counts
INDIRECT_MODES = (
    PlayMode.KICK_OFF_LEFT,
    PlayMode.KICK_OFF_RIGHT,
    PlayMode.KICK_IN_LEFT,
    PlayMode.KICK_IN_RIGHT,
    PlayMode.FREE_KICK_LEFT,
    PlayMode.FREE_KICK_RIGHT,
)
# set plays whose ball is held at the spot for the first second
PINNED_MODES = tuple(m for m in SET_PLAY_MODES if m not in (PlayMode.KICK_OFF_LEFT, PlayMode.KICK_OFF_RIGHT))

# A lofted pass: the ball leaves at 10 degrees, so that it clears legs and lands skidding.
LONG_KICK = KickSpec(
    name="long",
    setup_time=0.8,
    max_distance=14.0,
    overshoot=0.0,
    direction_sigma=math.radians(4.0),
    distance_sigma=0.10,
    elevation=math.radians(10.0),
    elevation_sigma=math.radians(3.0),
    fall_probability=0.08,
)
# kick kinds by code (0 is no kick): short pass, long pass, shot; the continuous action's free
# kick uses the short pass's errors with any distance
KICKS = (SHORT_KICK, LONG_KICK, CONTROLLED_KICK)

# Discrete skills (action_type="discrete"), in action-index order.
SKILLS = (
    "idle",
    "move_e",
    "move_ne",
    "move_n",
    "move_nw",
    "move_w",
    "move_sw",
    "move_s",
    "move_se",
    "chase_ball",
    "dribble",
    "short_pass",
    "long_pass",
    "shoot",
    "mark",
    "formation",
)

# Team-frame formation (attacking +x): a 1-4-3-3, as (x, y) per player index. Home
# positions in play shift with the ball (see team.py); kick-off positions are all in the
# own half and outside the centre circle.
FORMATION = (
    (-14.2, 0.0),
    (-10.0, -6.0),
    (-11.0, -2.0),
    (-11.0, 2.0),
    (-10.0, 6.0),
    (-6.0, -4.0),
    (-6.5, 0.0),
    (-6.0, 4.0),
    (-2.0, -6.0),
    (-1.0, 0.0),
    (-2.0, 6.0),
)
# at the kick-off the forwards stand back, the centre forward (the taker) at the ball
KICK_OFF_FORMATION = FORMATION[:8] + ((-3.0, -6.0), (-0.35, 0.0), (-3.0, 6.0))


@dataclass(frozen=True)
class TeamLevel:
    """Strength of a built-in team: the parameters of its players and of its decisions.

    Attributes:
        name: ``"weak"``, ``"medium"`` or ``"strong"``.
        speed: multiplies the walk and run speeds and the acceleration of :data:`NAO`.
        kick_error: multiplies the direction and distance errors of every kick.
        kick_setup: multiplies the setup time of every kick.
        reaction_cycles: the team decides every this many 20 ms cycles (the league's agents
            see every 3 cycles).
        fall: multiplies the fall probabilities of kicks, runs and collisions.
        get_up_failure: chance that an attempt to get up fails (the player stays down for
            another get-up time).
        shoot_range: shoots when the ball is at most this far from the goal, m.
        passes: whether the ball carrier passes to a better-placed teammate.
        supporters: players besides the nearest that go for the ball (0 or 1).
        marks: whether defenders mark the opponents in their sector.
        dive_reach: how far to the side the goalkeeper can dive, m (0: it does not dive).

    Valid ranges (:attr:`BOUNDS`, checked at construction; ``ValueError`` naming the level and
    the field): multipliers of the NAO's speeds 0.1-3 (the calibrated levels span 0.5-1.4;
    the resulting speeds must also lie in :class:`~soccerzoo.envs.engine.skills.PlayerSpec`'s
    ranges, checked by :class:`FullMatchConfig`), of kick errors 0-10, of kick setup times
    0.1-10 and of fall probabilities 0-10 (the levels span 0.6-3, 0.6-3.6, 0.3-2.5);
    ``get_up_failure`` in [0, 1) (at 1 a player never gets up); ``shoot_range`` 0.5-30 m (the
    pitch's length); ``dive_reach`` 0-3 m (the goal is 2.1 m wide); ``reaction_cycles``
    1-50 (1 s); ``supporters`` 0 or 1; ``passes`` and ``marks`` bools; ``name`` 1-64
    printable characters.
    """

    BOUNDS: ClassVar[dict[str, tuple[float, float]]] = {
        "speed": (0.1, 3.0),
        "kick_error": (0.0, 10.0),
        "kick_setup": (0.1, 10.0),
        "fall": (0.0, 10.0),
        "get_up_failure": (0.0, 1.0),
        "shoot_range": (0.5, 30.0),
        "dive_reach": (0.0, 3.0),
    }

    name: str
    speed: float
    kick_error: float
    kick_setup: float
    reaction_cycles: int
    fall: float
    get_up_failure: float
    shoot_range: float
    passes: bool
    supporters: int
    marks: bool
    dive_reach: float

    def __post_init__(self) -> None:
        check_label("TeamLevel.name", self.name)
        check_fields(self, positive=("speed", "kick_setup", "shoot_range"),
                     non_negative=("kick_error", "fall", "dive_reach"))  # fmt: skip
        check_bounds(self, f"TeamLevel {self.name!r} ")
        if not self.get_up_failure < 1:
            raise ValueError(f"TeamLevel {self.name!r}: get_up_failure must lie in [0, 1)")
        check_int(f"TeamLevel {self.name!r} reaction_cycles", self.reaction_cycles, 1, 50)
        check_int(f"TeamLevel {self.name!r} supporters", self.supporters, 0, 1)
        for name in ("passes", "marks"):
            if not isinstance(getattr(self, name), bool):
                value = excerpt(getattr(self, name))
                raise ValueError(f"TeamLevel {self.name!r} {name} must be True or False, got {value}")

    def player_spec(self, base: PlayerSpec = NAO) -> PlayerSpec:
        """The player parameters of this level."""
        return replace(
            base,
            walk_speed=base.walk_speed * self.speed,
            run_speed=base.run_speed * self.speed,
            side_speed=base.side_speed * self.speed,
            back_speed=base.back_speed * self.speed,
            acceleration=base.acceleration * self.speed,
        )


# Calibrated on the seed's Table 1 (see the environment docs for the measured table).
LEVELS = {
    "weak": TeamLevel("weak", speed=0.5, kick_error=3.0, kick_setup=3.6, reaction_cycles=10, fall=2.5,
                      get_up_failure=0.3, shoot_range=5.0, passes=False, supporters=1, marks=True,
                      dive_reach=0.8),
    "medium": TeamLevel("medium", speed=0.6, kick_error=3.0, kick_setup=1.5, reaction_cycles=4, fall=1.5,
                        get_up_failure=0.15, shoot_range=5.0, passes=False, supporters=1, marks=True,
                        dive_reach=1.0),
    "strong": TeamLevel("strong", speed=1.4, kick_error=0.6, kick_setup=0.6, reaction_cycles=1, fall=0.3,
                        get_up_failure=0.0, shoot_range=9.0, passes=True, supporters=1, marks=True,
                        dive_reach=1.0),
}  # fmt: skip


@dataclass(frozen=True)
class FullMatchConfig:
    """Everything a match depends on (built by ``full_match.make_config``).

    Attributes:
        half_time_s: length of each half, s (league: 300).
        opponent: level of the right team (its built-in players' decisions and everybody's
            body parameters).
        team: level of the left team (the seed's team before learning is ``"medium"``); the
            learning players take their side's body parameters and make their own decisions.
        controlled: names of the learning players (empty: a match of built-in teams).
        action_type: ``"discrete"`` (skills) or ``"continuous"`` (velocity, turn, kick).
        k_nearest: teammates and opponents each agent observes.
        shaping: weight of the ball-progress reward (0: goals only).
        goal_reward: reward per goal (scored +, conceded -).
        cycles_per_step: simulation cycles per environment step (actions are repeated).
        player: base NAO parameters; ``ball``: the ball model; ``pitch``: the league's pitch.

    Valid ranges (checked at construction; ``ValueError`` naming the parameter): ``half_time_s``
    1-3600 s (the league's 300); ``k_nearest`` 1-10; ``cycles_per_step`` 1-50 (1 s);
    ``shaping`` and ``goal_reward`` 0-1000 (a goal is worth 1, a pitch of ball progress 1
    times ``shaping``: a step pays at most about 1000 times the goals it holds, and a match
    of 3600 s halves stays far from any overflow); the rule times, league values in brackets
    (FACTS A.3-A.6): ``goal_pause_s`` 0-30 [3], ``set_play_pin_s`` 0-10 [1], ``drop_ball_s``
    1-150 [15], ``fallen_foul_s`` 1-150 [15], ``goalie_fallen_foul_s`` 1-300 [30];
    ``max_in_own_area`` 1-11 [3]; footprints ``body_radius`` 0.05-0.35 m and ``lying_radius``
    from ``body_radius`` to 0.35 m (at the kick-off the nearest players stand 0.7 m apart:
    nobody starts overlapping), with the kick-off taker, 0.35 m from the ball, not touching
    it (``body_radius`` + ball radius <= 0.35 m); ``dribble_speed`` 0.05-1 (a fraction of the
    walk speed); ``collision_fall`` 0-1 (a chance per cycle). ``player`` and ``ball`` keep
    their own ranges (:class:`~soccerzoo.envs.engine.skills.PlayerSpec`,
    :class:`~soccerzoo.envs.engine.ball.BallModel`), and so does every level's player (the
    NAO's speeds times the level's ``speed``, for the two levels playing); the ball must fit
    the goal (diameter below its width and height) and launch at most 30 m/s on the longest
    kick (:func:`~soccerzoo.envs.engine.skills.check_kick_speed`). ``levels`` maps 1 to 16
    labels to :class:`TeamLevel` objects.
    """

    BOUNDS: ClassVar[dict[str, tuple[float, float]]] = {
        "half_time_s": (1.0, 3600.0),
        "shaping": (0.0, 1e3),
        "goal_reward": (0.0, 1e3),
        "goal_pause_s": (0.0, 30.0),
        "set_play_pin_s": (0.0, 10.0),
        "drop_ball_s": (1.0, 150.0),
        "fallen_foul_s": (1.0, 150.0),
        "goalie_fallen_foul_s": (1.0, 300.0),
        "body_radius": (0.05, 0.35),
        "lying_radius": (0.05, 0.35),
        "dribble_speed": (0.05, 1.0),
        "collision_fall": (0.0, 1.0),
    }

    half_time_s: float = 300.0
    opponent: str = "medium"
    team: str = "medium"
    controlled: tuple[str, ...] = AGENTS[:TEAM_SIZE]
    action_type: str = "discrete"
    k_nearest: int = 4
    shaping: float = 0.0
    goal_reward: float = 1.0
    cycles_per_step: int = 1
    player: PlayerSpec = NAO
    ball: BallModel = ROBOCUP_BALL
    pitch: Pitch = ROBOCUP_3D
    # rule constants (rcssserver3d 0.7.3; FACTS A.3-A.6)
    goal_pause_s: float = 3.0
    set_play_pin_s: float = 1.0
    drop_ball_s: float = 15.0
    fallen_foul_s: float = 15.0
    goalie_fallen_foul_s: float = 30.0
    max_in_own_area: int = 3
    body_radius: float = 0.12  # a standing player's footprint against the ball and other players
    lying_radius: float = 0.25  # a fallen one's
    dribble_speed: float = 0.6  # fraction of the walk speed while dribbling
    collision_fall: float = 0.01  # chance per cycle of a hard contact (>= 0.5 m/s) that a player falls
    levels: dict = field(default_factory=lambda: dict(LEVELS))

    def __post_init__(self) -> None:
        check_bounds(self, "")
        for name, kind in (("player", PlayerSpec), ("ball", BallModel), ("pitch", Pitch)):
            if not isinstance(getattr(self, name), kind):
                raise ValueError(f"{name} must be a {kind.__name__}, got {type(getattr(self, name)).__name__}")
        self._check_levels()
        check_choice("action_type", self.action_type, ("discrete", "continuous"))
        check_int("k_nearest", self.k_nearest, 1, TEAM_SIZE - 1)
        check_int("cycles_per_step", self.cycles_per_step, 1, 50)
        check_int("max_in_own_area", self.max_in_own_area, 1, TEAM_SIZE)
        self._check_bodies()
        if isinstance(self.controlled, str) or not isinstance(self.controlled, (tuple, list)):
            raise ValueError(f"controlled must be a tuple of player names, got {excerpt(self.controlled)}")
        unknown = [a for a in self.controlled if a not in AGENTS]
        if unknown:
            raise ValueError(
                f"controlled names unknown players {unknown}; players are left_0..left_10, right_0..right_10"
            )
        if len(set(self.controlled)) != len(self.controlled):
            raise ValueError(f"controlled names a player twice: {list(self.controlled)}")

    def _check_levels(self) -> None:
        """``levels`` maps labels to :class:`TeamLevel`; ``team`` and ``opponent`` name two of
        them, whose players keep :class:`PlayerSpec`'s ranges (``ValueError`` naming the level)."""
        if not isinstance(self.levels, dict) or not 1 <= len(self.levels) <= 16:
            raise ValueError(f"levels must be a dict of 1 to 16 TeamLevel objects, got {excerpt(self.levels)}")
        for key, level in self.levels.items():
            check_label("levels key", key)
            if not isinstance(level, TeamLevel):
                raise ValueError(f"levels[{key!r}] must be a TeamLevel, got {type(level).__name__}")
        check_choice("opponent", self.opponent, tuple(self.levels))
        check_choice("team", self.team, tuple(self.levels))
        for key in dict.fromkeys((self.team, self.opponent)):
            level = self.levels[key]
            try:
                level.player_spec(self.player)
            except ValueError as err:
                raise ValueError(f"level {key!r} (speed x {level.speed:g}) gives players out of range: {err}") from None

    def _check_bodies(self) -> None:
        """Footprints that do not overlap at the kick-off, a ball that fits the goal, kicks
        that launch the ball at a plausible speed (see the class docs)."""
        if self.lying_radius < self.body_radius:
            raise ValueError(
                f"lying_radius {self.lying_radius:g} m must not be below body_radius {self.body_radius:g} m"
            )
        taker_gap = -KICK_OFF_FORMATION[9][0]  # the taker stands this far from the ball
        if self.body_radius + self.ball.radius > taker_gap:
            raise ValueError(
                f"body_radius {self.body_radius:g} m plus the ball's radius {self.ball.radius:g} m must not exceed "
                f"{taker_gap:g} m: the kick-off taker would start touching the ball"
            )
        if not (2 * self.ball.radius < self.pitch.goal_width and 2 * self.ball.radius < self.pitch.goal_height):
            raise ValueError(f"BallModel.radius {self.ball.radius:g} m: the ball must fit the goal")
        for kick in KICKS:
            check_kick_speed(kick, self.ball)

    @property
    def half_cycles(self) -> int:
        """Cycles in one half."""
        return round(self.half_time_s / 0.02)

    def level_of(self, player: int) -> TeamLevel:
        """Level of player ``player`` (0..21): ``team`` for the left side, ``opponent`` for the right."""
        return self.levels[self.team if player < TEAM_SIZE else self.opponent]
