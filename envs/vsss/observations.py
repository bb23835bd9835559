"""Observations of the VSSS environment: egocentric (the seed's Table I), rSoccer's, global.

Their layouts and scales. The kernels that write them are in
:mod:`soccerzoo.envs.vsss.kernels` (``observe_egocentric``, ``observe_rsoccer``,
``global_state_of``). All observations are in the observing team's frame: yellow sees the
world turned by pi, so every agent attacks +x and one policy can play either side.
"""

from __future__ import annotations

from dataclasses import dataclass

from .config import N_ROBOTS, VSSSConfig

__all__ = ["EGO", "RSOCCER_SIZE", "RSOCCER_BOUND", "STATE_SIZE", "ObservationLayout", "rsoccer_scales"]


@dataclass(frozen=True)
class ObservationLayout:
    """Feature names of the egocentric observation, in order."""

    names: tuple[str, ...]

    @property
    def size(self) -> int:
        return len(self.names)

    def index(self, name: str) -> int:
        return self.names.index(name)


EGO = ObservationLayout(
    (
        "ball_distance",
        "ball_angle",
        "goal_distance",
        "goal_angle",
        *(
            f"{kind}_{i}_{what}"
            for kind, n in (("teammate", 2), ("opponent", 3))
            for i in range(n)
            for what in ("distance", "angle")
        ),
        "heading_sin",
        "heading_cos",
        "ball_vx",
        "ball_vy",
        "vx",
        "vy",
        "angular_velocity",
    )
)
RSOCCER_SIZE = 40
STATE_SIZE = 4 + 7 * N_ROBOTS + 1
RSOCCER_BOUND = 1.2  # rSoccer's NORM_BOUNDS
_RSOCCER_HALF_TRACK = 0.04  # rSoccer normalises angular speed by rad2deg(max_v / 0.04) = 1716 deg/s


def rsoccer_scales(cfg: VSSSConfig) -> tuple[float, float, float]:
    """rSoccer's normalisation factors for positions, velocities and angular velocities.

    Positions by max(W/2, L/2 + penalty depth) (0.9 m), velocities by the wheel speed cap
    (1.198 m/s), angular velocities by max_v / 0.04 rad/s (1716 deg/s).
    """
    p, v = cfg.pitch, cfg.robot.max_wheel_speed
    return 1.0 / max(p.half_width, p.half_length + p.penalty_depth), 1.0 / v, _RSOCCER_HALF_TRACK / v
