"""Configuration of the VSSS environment: physical constants, reward weights, options.

Every number that shapes the simulation lives here, with its source. Constants from rSim
(robocin/rSim ``vssconfig.h``) and rSoccer (robocin/rSoccer ``vss_gym.py``) are kept so
that results can be set beside rSoccer's.

Every parameter has a valid range, checked at construction (``ValueError`` naming the
parameter, the range and the value): each dataclass lists its own in ``BOUNDS`` and says
where they come from; :class:`VSSSConfig` adds the checks that involve several of them
(bodies that fit the arena and do not start overlapping, a ball that fits the goal, no
body passing through another within a physics sub-step).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from typing import Any, ClassVar

from numba.extending import register_jitable

from ..engine.geometry import VSSS_3V3, Pitch
from ..engine.validation import check_bounds as check_ranges
from ..engine.validation import check_choice, check_fields, check_finite_number, check_in_range, check_int, excerpt

__all__ = [
    "ROBOT_NAMES",
    "RobotSpec",
    "BallSpec",
    "RewardWeights",
    "VSSSConfig",
]

# Robot order in every array: blue 0..2 (attacking +x), then yellow 0..2 (attacking -x).
ROBOT_NAMES: tuple[str, ...] = ("blue_0", "blue_1", "blue_2", "yellow_0", "yellow_1", "yellow_2")
N_ROBOTS = len(ROBOT_NAMES)


@register_jitable  # the kernels call it too
def team_sign(robot: int) -> float:
    """+1 for a blue robot (index 0-2), -1 for a yellow one: multiplying world coordinates by
    it gives the team's frame (the world turned by pi for yellow), where the team attacks +x."""
    return 1.0 if robot < N_ROBOTS // 2 else -1.0


Bounds = dict[str, tuple[float, float]]


def check_bounds(spec: Any) -> None:
    """``ValueError`` unless every field of ``spec`` is a finite number, not negative, in its
    ``BOUNDS`` range (the sign first, so that a negative value is named as such)."""
    names = [f.name for f in fields(spec)]
    check_fields(spec, non_negative=names)
    check_ranges(spec)


# Fastest rim speed a robot may be given: three times rSoccer's 1.198 m/s cap (FACTS C.4).
MAX_WHEEL_SPEED = 3.0 * 1.198


@dataclass(frozen=True)
class RobotSpec:
    """A VSSS differential-drive robot (rSim ``VSSConfig::Robot``, rSoccer's speed cap).

    Valid ranges (:attr:`BOUNDS`, checked by :meth:`check` when a :class:`VSSSConfig` is built):
    sizes from a quarter of rSim's robot up to the largest that never overlaps another body
    at the start (bodies start 0.1 m apart, rSoccer's gap, FACTS C.7): radius 0.01-0.05 m,
    axle half-length 0.01-0.05 m, wheel radius 0.005-0.05 m; 10-4400 rpm (rSoccer's cap is
    440), with a rim speed (:attr:`max_wheel_speed`) of at most :data:`MAX_WHEEL_SPEED`
    (3.59 m/s, three times rSoccer's); a dead zone of 0-0.5 m/s, below the rim speed;
    acceleration 0.5-80 m/s^2 (about 10 times the default, traction-limited by rSim's wheel
    friction); mass 0.015-1.5 kg (10 times rSim's 0.15).
    """

    BOUNDS: ClassVar[Bounds] = {
        "radius": (0.01, 0.05),
        "axle_half_length": (0.01, 0.05),
        "wheel_radius": (0.005, 0.05),
        "max_rpm": (10.0, 4400.0),
        "dead_zone": (0.0, 0.5),
        "acceleration": (0.5, 80.0),
        "mass": (0.015, 1.5),
    }

    radius: float = 0.0375  # collision disc: half the 0.075 m body (rSim Robot::Radius)
    axle_half_length: float = 0.0375  # wheels on the sides of the body (rSim wheels at +-90 deg)
    wheel_radius: float = 0.026
    max_rpm: float = 440.0  # rSoccer's cap, giving 1.198 m/s rim speed
    dead_zone: float = 0.05  # m/s: slower wheel commands are zeroed (rSoccer)
    # Wheel rim speeds follow their commands at most this fast: traction-limited,
    # mu g with rSim's wheel tangent friction 0.8 (the 0.0725 N m motors could give more).
    acceleration: float = 0.8 * 9.81
    mass: float = 0.15  # body 0.120 + two 0.015 wheels

    def check(self) -> None:
        """``ValueError`` naming the first field out of its range (:class:`VSSSConfig` calls it)."""
        check_bounds(self)
        if not self.max_wheel_speed <= MAX_WHEEL_SPEED:
            raise ValueError(
                f"RobotSpec: max_rpm {self.max_rpm:g} on wheels of radius {self.wheel_radius:g} m gives a rim "
                f"speed of {self.max_wheel_speed:.3g} m/s, more than {MAX_WHEEL_SPEED:.3g} m/s"
            )
        if not self.dead_zone < self.max_wheel_speed:
            raise ValueError(
                f"RobotSpec.dead_zone {self.dead_zone:g} m/s must be below the rim speed "
                f"{self.max_wheel_speed:.3g} m/s, or the robot never moves"
            )

    @property
    def max_wheel_speed(self) -> float:
        """Rim speed at the rpm cap, m/s (1.198 for the defaults)."""
        return self.max_rpm / 60.0 * 2.0 * math.pi * self.wheel_radius

    @property
    def max_angular_speed(self) -> float:
        """Spinning in place with both wheels at full speed, rad/s."""
        return self.max_wheel_speed / self.axle_half_length

    @property
    def max_wheel_angular_speed(self) -> float:
        """Wheel shaft speed at the cap, rad/s (46.08 for the defaults)."""
        return self.max_wheel_speed / self.wheel_radius


@dataclass(frozen=True)
class BallSpec:
    """The orange golf ball (rSim ``VSSConfig::World``).

    Valid ranges (:attr:`BOUNDS`, checked by :meth:`check` when a :class:`VSSSConfig` is built):
    radius 0.005-0.05 m (rSim's 0.0215; with a robot it must fit in the 0.1 m start gap, and
    it must fit the goal, see :class:`VSSSConfig`); mass
    0.0043-0.43 kg (a tenth to 10 times rSim's); damping 0-8 /s (10 times rSim's 0.8);
    rolling friction 0-1 (times m g); stop speed 0-0.1 m/s (10 times rSim's); restitutions
    0-1.
    """

    BOUNDS: ClassVar[Bounds] = {
        "radius": (0.005, 0.05),
        "mass": (0.0043, 0.43),
        "damping": (0.0, 8.0),
        "rolling_friction": (0.0, 1.0),
        "stop_speed": (0.0, 0.1),
        "restitution_wall": (0.0, 1.0),
        "restitution_robot": (0.0, 1.0),
    }

    radius: float = 0.0215
    mass: float = 0.043
    # ODE linear damping 0.004 per 5 ms step = exp(-0.8 t)
    damping: float = -math.log(1.0 - 0.004) / 0.005
    rolling_friction: float = 0.01  # force 0.01 m g
    stop_speed: float = 0.01  # m/s: slower and the ball stops
    restitution_wall: float = 0.5  # rSim BallBounce
    restitution_robot: float = 0.5

    def check(self) -> None:
        """``ValueError`` naming the first field out of its range (:class:`VSSSConfig` calls it)."""
        check_bounds(self)


# Largest reward weight: 100 times rSoccer's goal reward 10.
MAX_REWARD_WEIGHT = 1e3


@dataclass(frozen=True)
class RewardWeights:
    """Weights of the reward terms (the seed's Eq. 4).

    The defaults are SoccerZoo's choice, in the seed's direction: the seed raised the goal,
    ball-gradient and energy weights over rSoccer's (0.8, 0.2, 2e-4, 10) and does not give its
    values. With rSoccer's, the shaping outweighs the goal: the scripted attacker's return is
    half ball gradient, a third move-to-ball and a tenth goal, about the same at every
    difficulty, and a policy that chases the ball collects the move term without scoring.
    SoccerZoo raises the goal tenfold (100), the ball gradient by a quarter (1.0) and the
    energy penalty twofold (4e-4), and keeps the move weight (0.2): a goal is then the largest
    term of the scripted attacker's return, and its return falls as the opponents strengthen,
    which gives the curriculum something to measure (the terms per policy and difficulty:
    ``python -m soccerzoo.benchmark.curriculum_calibration``, committed output
    ``benchmark/results/vsss_curriculum.json``). :meth:`rsoccer` gives rSoccer's weights.

    Each weight lies in [0, 1000] (:data:`MAX_REWARD_WEIGHT`, 100 times rSoccer's goal
    reward). The unweighted terms are bounded (gradient and move clipped to +-5, energy at
    most twice the wheel shaft speed, 2 * 2 pi * 4400 / 60 = 922 rad/s; the goal +-1), so a
    step's reward stays within +-1e6 and the return of the longest episode
    (:data:`MAX_CYCLES` steps) within +-3e15: finite in float32.
    """

    BOUNDS: ClassVar[Bounds] = dict.fromkeys(("ball_potential", "move", "energy", "goal"), (0.0, MAX_REWARD_WEIGHT))

    ball_potential: float = 1.0  # W_b (rSoccer 0.8)
    move: float = 0.2  # W_m (rSoccer's)
    energy: float = 4e-4  # W_e (rSoccer 2e-4)
    goal: float = 100.0  # G_p (rSoccer 10)

    @classmethod
    def rsoccer(cls) -> RewardWeights:
        """rSoccer VSS-v0's weights (0.8, 0.2, 2e-4, 10), the seed's starting point."""
        return cls(ball_potential=0.8, move=0.2, energy=2e-4, goal=10.0)

    def check(self) -> None:
        """``ValueError`` naming the first field out of its range (:class:`VSSSConfig` calls it)."""
        check_bounds(self)


_OBS_MODES = ("egocentric", "rsoccer")
# Longest episode, steps: 2**31 - 1 (1.7 years at 40 Hz), what a step counter of any
# backend holds.
MAX_CYCLES = 2**31 - 1
# a ball struck by a robot leaves at up to about twice the robot's speed: a robot and a ball
# close on each other at up to three times a robot's top speed
_CLOSING_SPEEDS = 3.0


@dataclass(frozen=True)
class VSSSConfig:
    """Everything a ``vsss_v0`` environment is built from (see the module docs).

    Raises ``ValueError`` with the offending name for any invalid value. Ranges:
    ``difficulty`` in [0, 1]; ``max_cycles`` 1 to :data:`MAX_CYCLES`; ``control_dt``
    0.001-0.1 s (rSoccer's 0.025), ``substeps`` 1-100, ``contact_iterations`` 1-20; the
    dataclasses' own ranges (:class:`RobotSpec`, :class:`BallSpec`, :class:`RewardWeights`);
    and, together: every robot and the ball fit inside the walled ``pitch`` at every start
    position (rSoccer's start box |x| <= 0.65, |y| <= 0.55 and the goalkeepers' spot at
    |x| = 0.68); a robot and the ball fit in the 0.1 m gap bodies start apart (robot
    radius + ball radius <= 0.1 m, two robot radii <= 0.1 m), so nothing overlaps at the
    start; the ball fits the goal mouth and box (diameter below the goal width, radius below
    the goal depth); and within one physics sub-step a robot at top speed and a ball struck
    at twice that close by no more than their contact distance, and two robots by no more
    than theirs, so that no body passes through another.
    """

    controlled: tuple[str, ...] = ("blue_0",)
    difficulty: float = 1.0
    obs: str = "egocentric"
    max_cycles: int = 1200
    rewards: RewardWeights = field(default_factory=RewardWeights)
    robot: RobotSpec = field(default_factory=RobotSpec)
    ball: BallSpec = field(default_factory=BallSpec)
    pitch: Pitch = VSSS_3V3
    control_dt: float = 0.025  # 40 Hz, as rSoccer
    substeps: int = 2  # 12.5 ms physics steps: no ball-robot pass-through below 4.7 m/s
    contact_iterations: int = 2  # Jacobi passes over robot contacts per sub-step

    def __post_init__(self) -> None:
        controlled = tuple(self.controlled)
        object.__setattr__(self, "controlled", controlled)
        if not controlled:
            raise ValueError("controlled must name at least one robot")
        for name in controlled:
            if name not in ROBOT_NAMES:
                raise ValueError(f"unknown robot {name!r} in controlled; robots are {list(ROBOT_NAMES)}")
        if len(set(controlled)) != len(controlled):
            raise ValueError(f"controlled names a robot twice: {list(controlled)}")
        check_difficulty(self.difficulty)
        check_choice("obs", self.obs, _OBS_MODES)
        cycles = self.max_cycles
        if isinstance(cycles, bool) or not isinstance(cycles, int) or not 1 <= cycles <= MAX_CYCLES:
            raise ValueError(f"max_cycles must be a positive integer (at most 2**31 - 1), got {excerpt(cycles)}")
        for name, kind in (("rewards", RewardWeights), ("robot", RobotSpec), ("ball", BallSpec), ("pitch", Pitch)):
            if not isinstance(getattr(self, name), kind):
                raise ValueError(f"{name} must be a {kind.__name__}, got {type(getattr(self, name)).__name__}")
        for spec in (self.rewards, self.robot, self.ball):
            spec.check()
        check_in_range("control_dt", self.control_dt, 0.001, 0.1)
        check_int("substeps", self.substeps, 1, 100)
        check_int("contact_iterations", self.contact_iterations, 1, 20)
        if not self.pitch.walled:
            raise ValueError("the VSSS simulation needs a walled pitch")
        check_bodies_fit(self)
        check_no_pass_through(self)

    @property
    def dt(self) -> float:
        """Physics sub-step, s."""
        return self.control_dt / self.substeps


def check_bodies_fit(cfg: VSSSConfig) -> None:
    """``ValueError`` unless the robots and the ball fit the arena at their start positions
    and the ball fits the goal (see :class:`VSSSConfig`)."""
    from .world import FIXED_LAYOUT, START_REGION  # world imports this module

    # (no gap check: the radius ranges keep any two bodies within the 0.1 m start gap)
    r, rb, pitch = cfg.robot.radius, cfg.ball.radius, cfg.pitch
    reach_x = max(max(abs(x) for x, _, _ in FIXED_LAYOUT), START_REGION[0]) + max(r, rb)
    reach_y = START_REGION[1] + max(r, rb)
    corner = START_REGION[0] + START_REGION[1] + max(r, rb) * math.sqrt(2.0)
    if reach_x > pitch.half_length or reach_y > pitch.half_width or corner > pitch.corner_line:
        raise ValueError(
            f"robots of radius {r:g} m and a ball of radius {rb:g} m do not fit the pitch at their start "
            f"positions (|x| <= {START_REGION[0]:g}, goalkeepers at 0.68, |y| <= {START_REGION[1]:g})"
        )
    if not (2 * rb < pitch.goal_width and rb < pitch.goal_depth):
        raise ValueError(
            f"BallSpec.radius {rb:g} m: the ball must fit the goal ({pitch.goal_width:g} m wide, "
            f"{pitch.goal_depth:g} m deep)"
        )


def check_no_pass_through(cfg: VSSSConfig) -> None:
    """``ValueError`` if bodies could pass through each other within one physics sub-step."""
    r, rb, v, dt = cfg.robot.radius, cfg.ball.radius, cfg.robot.max_wheel_speed, cfg.dt
    if _CLOSING_SPEEDS * v * dt > r + rb or 2.0 * v * dt > 2.0 * r:
        raise ValueError(
            f"physics sub-step {dt:g} s (control_dt / substeps) is too long for robots of radius {r:g} m at "
            f"{v:.3g} m/s and a ball of radius {rb:g} m: bodies would pass through each other; raise substeps"
        )


def check_difficulty(value: float) -> float:
    """Validate a curriculum difficulty: a finite number in [0, 1]."""
    check_finite_number("difficulty", value)
    if not 0.0 <= value <= 1.0:
        raise ValueError(f"difficulty must be in [0, 1], got {value!r}")
    return float(value)
