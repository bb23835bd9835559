"""Skill controllers: the behaviours that turn one macro action into a command per cycle.

The crosser walks to the ball, places itself behind it facing the cross target and plays a
short kick there (the seed's crossing agent). The kicker runs to its run point with the
chosen orientation, waits for the cross to settle, walks to the ball and either shoots at
the kick target with a controlled kick or walks through the ball toward the tap-in target
(the seed's kicking and tap-in agents). The scripted opponents live in :mod:`.opponents`.
"""

from __future__ import annotations

import math

from ..engine.humanoid import FACE_DISTANCE, FOOT_OFFSET, walk_to_command_compiled
from .simulation import STAND_STILL, Command, CornerKickSimulation, Player

__all__ = ["KICK_OFFSET", "approach_target", "walk", "CrosserSkill", "KickerSkill"]

KICK_OFFSET = FOOT_OFFSET  # m from the body's centre to the ball's centre when a kick is placed (0.22)
ARRIVED = 0.05  # m and rad: close enough to the kick position to start the kick
TAP_BEHIND = 0.4  # m behind the ball from where a tap-in walk starts


def approach_target(p: Player, bx: float, by: float, direction: float, offset: float) -> tuple[float, float, bool]:
    """Next point on the way to ``offset`` m behind the ball along ``direction``.

    A player in front of the ball first walks around it (to a point beside and behind it) so
    that it does not push the ball on its way. Returns the point and whether it is the final one.
    """
    c, s = math.cos(direction), math.sin(direction)
    kx, ky = bx - c * offset, by - s * offset
    rx, ry = p.x - bx, p.y - by
    ahead = rx * c + ry * s  # > 0: the player is on the wrong side of the ball
    lateral = -rx * s + ry * c
    if ahead > -0.5 * offset and abs(lateral) < 0.45:
        side = 1.0 if lateral >= 0 else -1.0
        return bx - c * 0.5 - s * 0.5 * side, by - s * 0.5 + c * 0.5 * side, False
    return kx, ky, True


def _arrived(p: Player, x: float, y: float, heading: float) -> bool:
    off = heading - p.h
    return (
        math.hypot(p.x - x, p.y - y) < ARRIVED
        and abs(math.atan2(math.sin(off), math.cos(off))) < ARRIVED * 2
        and math.hypot(p.vx, p.vy) < 0.1
    )


def walk(sim: CornerKickSimulation, p: Player, x: float, y: float, heading: float, speed: float,
         hold: float = 0.0) -> Command:  # fmt: skip
    """Walk ``p`` to ``(x, y)`` facing ``heading``; stop once within ``hold`` (m, and ``hold``
    rad) of it, so that a player waiting on its spot does not creep and jitter on it."""
    if hold > 0.0 and abs(p.x - x) < hold and abs(p.y - y) < hold:
        off = heading - p.h
        if abs(math.atan2(math.sin(off), math.cos(off))) < hold:
            return STAND_STILL
    gait = sim.gait
    return Command(*walk_to_command_compiled(p.x, p.y, p.h, float(x), float(y), float(heading), float(speed), gait[3],
                                             gait[4], FACE_DISTANCE))  # fmt: skip


class CrosserSkill:
    """Cross the ball to ``target`` with the configured short kick."""

    def __init__(self, sim: CornerKickSimulation, target: tuple[float, float]):
        self.sim, self.target = sim, target

    def command(self, p: Player) -> Command:
        sim = self.sim
        if sim.referee.crossed or p.fallen or p.kicking:
            # it plays the ball once: with its kick, or (about one approach in a hundred with
            # random crosses, one in a thousand scripted) a touch of its body on the way to it
            return STAND_STILL
        s = sim.ball
        tx, ty = self.target
        direction = math.atan2(ty - s[1], tx - s[0])
        x, y, final = approach_target(p, s[0], s[1], direction, KICK_OFFSET)
        if final and _arrived(p, x, y, direction):
            return Command(kick=(direction, math.hypot(tx - s[0], ty - s[1]), sim.cfg.cross_kick))
        spec = sim.cfg.player
        return walk(sim, p, x, y, direction, spec.run_speed)


class KickerSkill:
    """Run to ``run_point`` facing ``orientation``; then shoot at (or tap the ball toward) ``target``."""

    def __init__(self, sim: CornerKickSimulation, run_point: tuple[float, float], orientation: float,
                 target: tuple[float, float], finish: str):  # fmt: skip
        self.sim, self.run_point, self.orientation = sim, run_point, orientation
        self.target, self.finish = target, finish
        self.tapping = False

    def command(self, p: Player) -> Command:
        sim = self.sim
        spec = sim.cfg.player
        ref = sim.referee
        if p.fallen or p.kicking or (ref.kicker_acted and self.finish == "kick"):
            return STAND_STILL
        if not self.tapping and (not ref.cross_over or not sim.ball_settled()):
            rx, ry = self.run_point
            return walk(sim, p, rx, ry, self.orientation, spec.run_speed, hold=0.02)
        s = sim.ball
        tx, ty = self.target
        direction = math.atan2(ty - s[1], tx - s[0])
        if self.tapping:  # walk on through the ball toward the target, following it as it rolls
            c, si = math.cos(direction), math.sin(direction)
            gx = min(s[0] + 0.3 * c, sim.cfg.pitch.half_length - spec.depth)  # players stay on the pitch
            cmd = walk_to_command_compiled(p.x, p.y, p.h, float(gx), s[1] + 0.3 * si, direction, float(spec.walk_speed),
                                           sim.gait[3], sim.gait[4], 0.0)  # fmt: skip
            return Command(*cmd)
        if self.finish == "kick":
            x, y, final = approach_target(p, s[0], s[1], direction, KICK_OFFSET)
            if final and _arrived(p, x, y, direction):
                return Command(kick=(direction, math.hypot(tx - s[0], ty - s[1]), sim.cfg.shot))
            return walk(sim, p, x, y, direction, spec.walk_speed)
        x, y, final = approach_target(p, s[0], s[1], direction, TAP_BEHIND)
        if final and math.hypot(p.x - x, p.y - y) < 0.1:
            self.tapping = True
        return walk(sim, p, x, y, direction, spec.walk_speed)
