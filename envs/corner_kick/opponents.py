"""Scripted defenders and goalkeeper, with a ``difficulty`` in [0, 1] for speed and reaction.

At difficulty ``d`` the opponents move at up to ``(0.4 + 0.6 d)`` times the run speed and react
to a kick ``0.7 - 0.6 d`` seconds after it. They start at least 2 m from the ball (the
league's set-play clearance).

* Goalkeeper: stands 0.4 m in front of its goal line on the line from the ball to the goal's
  centre (at most 0.8 m off centre), facing the ball. Once it has reacted to a kick that will
  cross its line within its reach (0.6 m), it dives: it falls sideways, its body stretched
  toward where the ball will pass. A ball that settles within 2.5 m of it, nearer to it than
  to any attacker, it walks to and clears.
* Defenders, in order: the first marks the kicker (0.8 m goal-side of it); the others hold
  zones at the near post, the penalty spot and the far post. A defender that has reacted to
  the cross, and is the player nearest the ball, runs to where the ball will stop if that is
  within 3 m of its zone, and clears the ball (a short kick toward the nearer touch line) once
  the ball is slower than 2 m/s and the kick may start (the humanoid rule book's test, which
  the simulation applies: within the kick's reach, in front of it, low).
"""

from __future__ import annotations

import math

from ..engine.humanoid import MAX_KICKABLE_SPEED
from .controllers import walk
from .simulation import STAND_STILL, Command, CornerKickSimulation, Player

__all__ = ["ZONES", "GOALKEEPER_START", "opponent_speed", "reaction_time", "OpponentTeam"]

ZONES = ((14.4, 1.6), (13.0, 0.0), (14.4, -1.6))  # near post, penalty spot, far post (canonical)
GOALKEEPER_START = (14.6, 0.4)
KEEPER_LINE = 0.4  # m in front of the goal line
DIVE_REACH = 0.6
CLEAR_DISTANCE = 10.0
DEFENDER_RANGE = 3.0
KEEPER_RANGE = 2.5
HOLD = 0.1  # m and rad


def opponent_speed(difficulty: float, run_speed: float) -> float:
    return (0.4 + 0.6 * difficulty) * run_speed


def reaction_time(difficulty: float) -> float:
    return 0.7 - 0.6 * difficulty


class OpponentTeam:
    """Commands for every opponent of a :class:`~.simulation.CornerKickSimulation`."""

    def __init__(self, sim: CornerKickSimulation, difficulty: float):
        self.sim = sim
        self.speed = opponent_speed(difficulty, sim.cfg.player.run_speed)
        self.reaction = reaction_time(difficulty)
        # worked out once per cycle, when first needed: every player's distance to the ball, and
        # where the ball will come to rest (nothing moves while the commands are decided)
        self._distances: list[tuple[Player, float]] | None = None
        self._rest: tuple[float, float] | None = None

    def _reacted(self) -> bool:
        ref = self.sim.referee
        return ref.last_kick_time >= 0 and self.sim.t >= ref.last_kick_time + self.reaction

    def commands(self) -> list[Command]:
        self._distances = self._rest = None
        out = []
        defender = 0
        for p in self.sim.opponents:
            if p.fallen or p.kicking:
                out.append(STAND_STILL)
            elif p.role == "goalkeeper":
                out.append(self._goalkeeper(p))
            else:
                out.append(self._defender(p, defender))
            if p.role == "defender":
                defender += 1
        return out

    def _walk(self, p: Player, x: float, y: float, heading: float, speed: float | None = None) -> Command:
        # within 10 cm and 0.1 rad of its spot an opponent stands still rather than shuffle
        return walk(self.sim, p, x, y, heading, speed or self.speed, hold=HOLD)

    def _face_ball(self, p: Player) -> float:
        s = self.sim.ball
        return math.atan2(s[1] - p.y, s[0] - p.x)

    def _clear(self, p: Player) -> Command:
        """Walk to the ball and kick it toward the nearer touch line, away from the goal."""
        sim, s = self.sim, self.sim.ball
        away = math.atan2(math.copysign(1.0, s[1] if s[1] != 0 else 1.0), -1.0)
        if sim.may_kick(p, sim.cfg.cross_kick):
            return Command(kick=(away, CLEAR_DISTANCE, sim.cfg.cross_kick))
        return self._walk(p, s[0] - 0.2 * math.cos(away), s[1] - 0.2 * math.sin(away), away)

    def _nearest_to_ball(self, p: Player, limit: float) -> bool:
        distances = self._distances
        if distances is None:
            s = self.sim.ball
            distances = self._distances = [(q, math.hypot(q.x - s[0], q.y - s[1])) for q in self.sim.players]
        mine = next(d for q, d in distances if q is p)
        if mine > limit:
            return False
        return all(q is p or q.fallen or d >= mine for q, d in distances)

    def _goalkeeper(self, p: Player) -> Command:
        sim, s = self.sim, self.sim.ball
        pitch = sim.cfg.pitch
        line_x = pitch.half_length - KEEPER_LINE
        if self._reacted() and s[3] > 1.0 and s[0] < line_x:
            # a ball coming at the goal: dive if it will pass within reach
            t_cross = (line_x - s[0]) / s[3]
            y_cross = s[1] + s[4] * t_cross
            if t_cross < 0.8 and abs(y_cross - p.y) <= DIVE_REACH and abs(y_cross) < pitch.half_goal + 0.3:
                sim.dive(p, math.atan2(y_cross - p.y, 0.0) if y_cross != p.y else p.h)
                return STAND_STILL
        if sim.referee.crossed and sim.ball_settled() and self._nearest_to_ball(p, KEEPER_RANGE):
            return self._clear(p)
        gx, gy = pitch.half_length, 0.0
        dx, dy = s[0] - gx, s[1] - gy
        y = gy + dy * (-KEEPER_LINE / dx) if dx < -1e-6 else 0.0
        y = max(-0.8, min(0.8, y))
        return self._walk(p, line_x, y, self._face_ball(p))

    def _defender(self, p: Player, index: int) -> Command:
        sim, s = self.sim, self.sim.ball
        if index == 0:
            k = sim.kicker
            gx = sim.cfg.pitch.half_length
            dx, dy = gx - k.x, -k.y
            d = math.hypot(dx, dy) or 1.0
            zone = (k.x + 0.8 * dx / d, k.y + 0.8 * dy / d)
        else:
            zone = ZONES[index - 1]
        if self._reacted() and sim.referee.crossed:
            if self._rest is None:
                self._rest = sim.cfg.ball.rest_point(s[0], s[1], s[3], s[4])
            rx, ry = self._rest
            if math.hypot(rx - zone[0], ry - zone[1]) < DEFENDER_RANGE and self._nearest_to_ball(p, 2 * DEFENDER_RANGE):
                if sim.ball_speed() < MAX_KICKABLE_SPEED:
                    return self._clear(p)
                return self._walk(p, rx, ry, self._face_ball(p))
        return self._walk(p, zone[0], zone[1], self._face_ball(p))
