"""Configuration of the VSSS environment: physical constants, reward weights, options.

Every number that shapes the simulation lives here, with its source. Constants from rSim
(robocin/rSim ``vssconfig.h``) and rSoccer (robocin/rSoccer ``vss_gym.py``) are kept so
that results can be set beside rSoccer's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields

from ..core.geometry import VSSS_3V3, Pitch
from ..core.validation import check_choice, check_finite_number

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


def team_sign(robot: int) -> float:
    """+1 for a blue robot (index 0-2), -1 for a yellow one: multiplying world coordinates by
    it gives the team's frame (the world turned by pi for yellow), where the team attacks +x."""
    return 1.0 if robot < N_ROBOTS // 2 else -1.0


@dataclass(frozen=True)
class RobotSpec:
    """A VSSS differential-drive robot (rSim ``VSSConfig::Robot``, rSoccer's speed cap)."""

    radius: float = 0.0375  # collision disc: half the 0.075 m body (rSim Robot::Radius)
    axle_half_length: float = 0.0375  # wheels on the sides of the body (rSim wheels at +-90 deg)
    wheel_radius: float = 0.026
    max_rpm: float = 440.0  # rSoccer's cap, giving 1.198 m/s rim speed
    dead_zone: float = 0.05  # m/s: slower wheel commands are zeroed (rSoccer)
    # Wheel rim speeds follow their commands at most this fast: traction-limited,
    # mu g with rSim's wheel tangent friction 0.8 (the 0.0725 N m motors could give more).
    acceleration: float = 0.8 * 9.81
    mass: float = 0.15  # body 0.120 + two 0.015 wheels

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
    """The orange golf ball (rSim ``VSSConfig::World``)."""

    radius: float = 0.0215
    mass: float = 0.043
    # ODE linear damping 0.004 per 5 ms step = exp(-0.8 t)
    damping: float = -math.log(1.0 - 0.004) / 0.005
    rolling_friction: float = 0.01  # force 0.01 m g
    stop_speed: float = 0.01  # m/s: slower and the ball stops
    restitution_wall: float = 0.5  # rSim BallBounce
    restitution_robot: float = 0.5


@dataclass(frozen=True)
class RewardWeights:
    """Weights of the reward terms (the seed's Eq. 4; defaults are rSoccer's)."""

    ball_potential: float = 0.8  # W_b
    move: float = 0.2  # W_m
    energy: float = 2e-4  # W_e
    goal: float = 10.0  # G_p


_OBS_MODES = ("egocentric", "rsoccer")


@dataclass(frozen=True)
class VSSSConfig:
    """Everything a ``vsss_v0`` environment is built from (see the module docs).

    Raises ``ValueError`` with the offending name for any invalid value.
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
        if isinstance(self.max_cycles, bool) or not isinstance(self.max_cycles, int) or self.max_cycles < 1:
            raise ValueError(f"max_cycles must be a positive integer, got {self.max_cycles!r}")
        for spec in (self.rewards, self.robot, self.ball):
            for f in fields(spec):
                value = getattr(spec, f.name)
                check_finite_number(f"{type(spec).__name__}.{f.name}", value)
                if value < 0:
                    raise ValueError(f"{type(spec).__name__}.{f.name} must not be negative, got {value!r}")
        for name in ("radius", "axle_half_length", "wheel_radius", "max_rpm", "acceleration", "mass"):
            if not getattr(self.robot, name) > 0:
                raise ValueError(f"RobotSpec.{name} must be positive")
        if not self.ball.radius > 0 or not self.ball.mass > 0:
            raise ValueError("BallSpec.radius and BallSpec.mass must be positive")
        for name in ("restitution_wall", "restitution_robot"):
            if getattr(self.ball, name) > 1:
                raise ValueError(f"BallSpec.{name} must be in [0, 1]")
        check_finite_number("control_dt", self.control_dt)
        if not self.control_dt > 0:
            raise ValueError(f"control_dt must be positive, got {self.control_dt!r}")
        if isinstance(self.substeps, bool) or not isinstance(self.substeps, int) or not 1 <= self.substeps <= 100:
            raise ValueError(f"substeps must be an integer in [1, 100], got {self.substeps!r}")
        if (
            isinstance(self.contact_iterations, bool)
            or not isinstance(self.contact_iterations, int)
            or not 1 <= self.contact_iterations <= 20
        ):
            raise ValueError(f"contact_iterations must be an integer in [1, 20], got {self.contact_iterations!r}")
        if not self.pitch.walled:
            raise ValueError("the VSSS simulation needs a walled pitch")

    @property
    def dt(self) -> float:
        """Physics sub-step, s."""
        return self.control_dt / self.substeps


def check_difficulty(value: float) -> float:
    """Validate a curriculum difficulty: a finite number in [0, 1]."""
    check_finite_number("difficulty", value)
    if not 0.0 <= value <= 1.0:
        raise ValueError(f"difficulty must be in [0, 1], got {value!r}")
    return float(value)
