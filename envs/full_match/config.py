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

from ..core.ball import ROBOCUP_BALL, BallModel
from ..core.geometry import ROBOCUP_3D, Pitch
from ..core.skills import CONTROLLED_KICK, NAO, SHORT_KICK, KickSpec, PlayerSpec
from ..core.validation import check_choice, check_fields, check_finite_number, check_int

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
    """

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
        check_fields(self, positive=("speed", "kick_setup", "shoot_range"),
                     non_negative=("kick_error", "fall", "dive_reach"))  # fmt: skip
        check_int(f"TeamLevel {self.name!r} reaction_cycles", self.reaction_cycles, 1, 50)
        check_int(f"TeamLevel {self.name!r} supporters", self.supporters, 0, 1)
        if not 0 <= self.get_up_failure < 1:
            raise ValueError(f"TeamLevel {self.name!r}: get_up_failure must lie in [0, 1)")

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
    """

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
        check_finite_number("half_time_s", self.half_time_s)
        if not 1.0 <= self.half_time_s <= 3600.0:
            raise ValueError(f"half_time_s must lie in [1, 3600] s, got {self.half_time_s!r}")
        check_choice("opponent", self.opponent, tuple(self.levels))
        check_choice("team", self.team, tuple(self.levels))
        check_choice("action_type", self.action_type, ("discrete", "continuous"))
        check_int("k_nearest", self.k_nearest, 1, TEAM_SIZE - 1)
        check_int("cycles_per_step", self.cycles_per_step, 1, 50)
        for name in ("shaping", "goal_reward"):
            check_finite_number(name, getattr(self, name))
        unknown = [a for a in self.controlled if a not in AGENTS]
        if unknown:
            raise ValueError(
                f"controlled names unknown players {unknown}; players are left_0..left_10, right_0..right_10"
            )
        if len(set(self.controlled)) != len(self.controlled):
            raise ValueError(f"controlled names a player twice: {list(self.controlled)}")

    @property
    def half_cycles(self) -> int:
        """Cycles in one half."""
        return round(self.half_time_s / 0.02)

    def level_of(self, player: int) -> TeamLevel:
        """Level of player ``player`` (0..21): ``team`` for the left side, ``opponent`` for the right."""
        return self.levels[self.team if player < TEAM_SIZE else self.opponent]
