"""The corner kick's simulation: players at skill level, the ball in pybullet, the referee.

One 20 ms cycle (:meth:`CornerKickSimulation.cycle`) takes a :class:`Command` for every
player, moves the players, starts and executes kicks, makes them fall and get up (every one of
these by the humanoid rule book, :mod:`soccerzoo.envs.engine.humanoid`, which the full match
calls too), steps the physics and applies the rules. Macro mode drives the crosser and the kicker with the skill
controllers of :mod:`.controllers` until the set play is over; continuous mode turns the
agents' actions into commands, one cycle per environment step. Both run this class.

Physics is stepped only while it can change something: while the ball moves, or while a
player is close enough to touch it. A ball at rest with nobody near stays exactly where it
is, so those cycles cost no physics at all; a ball rolling on open ground with nobody near
and away from the goal frame is rolled by the scene's own step of the same model
(:meth:`~.scene.BulletScene.roll`), and pybullet takes over again for flight, bounces and
every contact.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, NamedTuple

from ..engine.humanoid import (
    advance_player_compiled,
    fall_probability,
    get_up_fails,
    kick_may_start,
    kick_meets_ball,
    load_compiled,
    timer_over,
)
from ..engine.league import CYCLE, crossed_goal_line, is_goal, over_touch_line
from ..engine.skills import KickSpec, kick_velocity
from .config import CornerKickConfig
from .scene import BulletScene

__all__ = ["Command", "Player", "CornerKickSimulation", "SETTLE_SPEED", "STAND_STILL"]

SETTLE_SPEED = 0.2  # m/s: a ball on the ground slower than this rolls at most 0.2 m more


class Command(NamedTuple):
    """What a player does this cycle: a body-frame velocity (m/s), a turn rate (rad/s) and
    optionally a kick ``(direction in the world frame, distance, KickSpec)``.

    A named tuple: one is built per player and cycle, and tuples are the cheapest to build.
    """

    forward: float = 0.0
    side: float = 0.0
    turn: float = 0.0
    kick: tuple[float, float, KickSpec] | None = None


STAND_STILL = Command()


@dataclass(slots=True)
class Player:
    """A player's skill-level state (canonical frame)."""

    name: str
    role: str  # "crosser", "kicker", "goalkeeper" or "defender"
    body: int  # index of its body in the scene
    x: float
    y: float
    h: float
    vx: float = 0.0
    vy: float = 0.0
    w: float = 0.0
    fallen_until: float = -1.0  # time it stands up again (-1: standing)
    fall_dir: float = 0.0
    kick_at: float = -1.0  # time of the contact of the kick being set up (-1: none)
    kick_dir: float = 0.0
    kick_dist: float = 0.0
    kick_spec: KickSpec | None = None
    kicks: int = 0
    touches: int = 0
    falls: int = 0
    in_contact: bool = False  # touching the ball after the last physics step

    @property
    def fallen(self) -> bool:
        return self.fallen_until >= 0.0

    @property
    def kicking(self) -> bool:
        return self.kick_at >= 0.0

    @property
    def attacker(self) -> bool:
        return self.role in ("crosser", "kicker")


@dataclass
class Referee:
    """What happened so far in an episode (canonical frame)."""

    outcome: str | None = None
    crossed: bool = False  # the crosser has played the ball
    cross_over: bool = False  # the cross has come to rest, reached the kicker, or been stopped
    cross_end: dict[str, float] | None = None
    kicker_acted: bool = False  # the kicker has kicked or tapped the ball
    opponent_touched: bool = False
    opponent_cleared: bool = False  # an opponent has kicked the ball away
    last_touch: str | None = None
    last_kick_time: float = -1.0
    crossed_goal_line: bool = False
    # (y, z) where the ball crossed the goal line after the kicker's action (or into the goal)
    goal_line_crossing: tuple[float, float] | None = None
    events: list[dict[str, Any]] = field(default_factory=list)
    kicks: list[dict[str, Any]] = field(default_factory=list)
    max_height: float = 0.0
    path_length: float = 0.0


class CornerKickSimulation:
    """One corner-kick world: the scene, the players and the referee."""

    def __init__(self, cfg: CornerKickConfig):
        self.cfg = cfg
        spec = cfg.player
        # the gait's limits as floats, as the rule book's compiled walk takes them
        self.gait = tuple(float(v) for v in (spec.run_speed, spec.back_speed, spec.side_speed, spec.acceleration,
                                             spec.turn_rate))  # fmt: skip
        load_compiled()  # the compiled walk loads with the environment, not in its first episode
        self._time_limit = cfg.time_limit - 1e-9  # a property of the (frozen) config: read once
        names = [("crosser", "crosser"), ("kicker", "kicker")]
        names += [(n, "goalkeeper" if n == "goalkeeper" else "defender") for n in cfg.opponent_names]
        self._roles = names
        self.scene = BulletScene(cfg.pitch, cfg.ball, cfg.player, len(names), cfg.cycle_substep)
        self.players: list[Player] = []
        self.t = 0.0
        self.referee = Referee()
        self.rng: Any = None
        self.kicker_start = (0.0, 0.0)
        # where the time goes (read by the throughput benchmark): cycles run, physics steps in
        # pybullet, physics steps rolled without it, cycles that needed no physics at all
        self._quiet = False
        self._settled = True
        self.counters = {"cycles": 0, "bullet_steps": 0, "rolled_steps": 0, "idle_cycles": 0}
        # called with the simulation at the end of every cycle: read-only observers (the recorder
        # of soccerzoo.envs.recording), which must not change the state or draw random numbers
        self.cycle_hooks: list[Callable[[CornerKickSimulation], None]] = []
        # the ball is surely on the pitch inside these bounds (a quick test before the rules')
        hl, hw = cfg.pitch.half_length, cfg.pitch.half_width
        self._inside_x = (-hl + 1e-6, hl)
        self._inside_y = hw
        self._half_diagonal = 0.5 * math.hypot(cfg.player.depth, cfg.player.width)
        # no part of a player, lying or turning, reaches further than this from its centre
        # within a cycle (plus the ball's radius): farther players are not even looked at
        self._touch_bound = cfg.player.height + cfg.ball.radius + 2 * cfg.player.run_speed * CYCLE + 0.1

    # -- episode ------------------------------------------------------------------------------
    def reset(self, rng: Any, starts: dict[str, tuple[float, float, float]]) -> None:
        """Start an episode with players at ``starts[name] = (x, y, heading)`` (canonical)."""
        self.rng = rng
        self.t = 0.0
        self._quiet = False  # the last cycle found the ball at rest and nobody near it
        self._settled = True  # the ball waits on the corner spot
        self.referee = Referee()
        self.players = []
        for body, (name, role) in enumerate(self._roles):
            x, y, h = starts[name]
            self.players.append(Player(name, role, body, x, y, h))
        self.kicker_start = starts["kicker"][:2]
        bx, by = self.cfg.corner
        self.scene.reset((bx, by, self.cfg.ball.radius))

    @property
    def crosser(self) -> Player:
        return self.players[0]

    @property
    def kicker(self) -> Player:
        return self.players[1]

    @property
    def opponents(self) -> list[Player]:
        return self.players[2:]

    @property
    def ball(self) -> list[float]:
        """``[x, y, z, vx, vy, vz, ...]`` of the ball (canonical frame, a live view)."""
        return self.scene.ball_state

    def ball_speed(self) -> float:
        s = self.scene.ball_state
        return math.sqrt(s[3] * s[3] + s[4] * s[4] + s[5] * s[5])

    def ball_settled(self) -> bool:
        """On the pitch, on the ground and slower than :data:`SETTLE_SPEED` (as of the last cycle's rules)."""
        return self._settled

    def ball_at_rest(self) -> bool:
        """On the ground and stopped by the rolling model (pybullet leaves ~1e-17 m/s of contact noise)."""
        return self.scene.ball_grounded() and self.ball_speed() < 1e-6

    @property
    def done(self) -> bool:
        return self.referee.outcome is not None

    # -- one cycle ----------------------------------------------------------------------------
    def cycle(self, commands: list[Command]) -> None:
        """Advance 20 ms: players, kicks, physics, rules."""
        if self.done:
            raise RuntimeError("the episode is over")
        cfg, t = self.cfg, self.t
        spec = cfg.player
        ref = self.referee
        walk2 = spec.walk_speed * spec.walk_speed
        run, back, side, acc, turn_rate = self.gait
        starts = []
        moved = False
        for p, cmd in zip(self.players, commands):
            starts.append((p.x, p.y))
            if p.fallen_until >= 0.0:
                if timer_over(p.fallen_until - t):  # the rule book's get-up time is over
                    self._get_up(p)
                    moved = moved or p.fallen_until < 0.0
                continue
            if p.kick_at >= 0.0:
                if timer_over(p.kick_at - t):  # the setup is over
                    self._strike(p)
                    moved = True
                continue
            if cmd.kick is not None and self.may_kick(p, cmd.kick[2]):
                p.kick_dir, p.kick_dist, p.kick_spec = cmd.kick
                p.kick_at = t + p.kick_spec.setup_time
                p.vx = p.vy = p.w = 0.0  # the rule book: the player stands still while it sets the kick up
                moved = True
                continue
            if cmd.forward == 0.0 and cmd.side == 0.0 and cmd.turn == 0.0 and p.vx == 0.0 and p.vy == 0.0:
                p.w = 0.0
                continue
            moved = True
            # the rule book's walk (its compiled twin: the same numbers, a third of the cost)
            p.x, p.y, p.h, p.vx, p.vy = advance_player_compiled(p.x, p.y, p.h, p.vx, p.vy, float(cmd.forward),
                                                                float(cmd.side), float(cmd.turn), run, back, side,
                                                                acc, turn_rate, CYCLE)  # fmt: skip
            p.w = max(-turn_rate, min(turn_rate, cmd.turn))
            speed2 = p.vx * p.vx + p.vy * p.vy
            # the rule book's fall chance of a run (none at walking speed, so no draw is needed there)
            if speed2 > walk2 and self.rng.random() < fall_probability(
                math.sqrt(speed2), spec.walk_speed, run, spec.run_fall_rate, CYCLE, 0.0, 0.0
            ):
                self._fall(p, p.h, "run")
        if not moved and self._quiet:
            # nothing moved and nothing could: the cycle only passes time (its rules, bar the
            # time limit, gave their answer in the cycle that went quiet)
            self.counters["cycles"] += 1
            self.counters["idle_cycles"] += 1
            self.t = t + CYCLE
            if self.t >= self._time_limit:
                self._end("timeout")
        else:
            self._physics(starts)
            self.t = t + CYCLE
            if ref.outcome is None:
                self._apply_rules()
        for hook in self.cycle_hooks:
            hook(self)

    # -- skills ---------------------------------------------------------------------------------
    def may_kick(self, p: Player, kick: KickSpec) -> bool:
        """Whether player ``p`` may start ``kick`` now: standing and setting up no other kick,
        the taker's single touch (the crosser kicks once: the seed's, and the league's
        double-touch rule) and the rule book's :func:`~soccerzoo.envs.engine.humanoid.kick_may_start`
        on the ball (within the kick's reach, in front, low, slower than 2 m/s). The scripted
        players ask this too."""
        if p.fallen_until >= 0.0 or p.kick_at >= 0.0 or (p.role == "crosser" and p.kicks > 0):
            return False
        s = self.scene.ball_state
        return kick_may_start(s[0] - p.x, s[1] - p.y, s[2], s[3], s[4], s[5], p.h, kick.reach, self.cfg.ball.radius)

    def _strike(self, p: Player) -> None:
        spec = p.kick_spec
        p.kick_at = -1.0
        s = self.scene.ball_state
        if not kick_meets_ball(s[0] - p.x, s[1] - p.y, s[2], p.h, spec.reach, self.cfg.ball.radius):
            self._event("kick_missed", p)  # the rule book: the ball left the kick's reach during the setup
            return
        velocity, summary = kick_velocity(p.kick_dir, p.kick_dist, spec, self.cfg.ball, self.rng)
        self.scene.kick_ball(velocity)
        p.kicks += 1
        ref = self.referee
        ref.last_kick_time = self.t
        record = {"player": p.name, "kick": spec.name, "time": self.t, "from": (s[0], s[1]), **summary}
        ref.kicks.append(record)
        self._touch(p, kick=True)
        if not p.attacker:
            ref.opponent_cleared = True
        ps = self.cfg.player
        speed = math.sqrt(p.vx * p.vx + p.vy * p.vy)  # 0: it stood still for the setup
        if self.rng.random() < fall_probability(speed, ps.walk_speed, ps.run_speed, ps.run_fall_rate, CYCLE,
                                                spec.fall_probability, 0.0):  # fmt: skip
            self._fall(p, p.h + math.pi, "kick")  # backward, away from the ball it just kicked

    def _get_up(self, p: Player) -> None:
        """A fallen player's get-up attempt (its get-up time is over): the rule book's
        :func:`~soccerzoo.envs.engine.humanoid.get_up_fails` with the configured
        ``get_up_failure``; a failed attempt lies another get-up time. With no chance of failure
        no number is drawn (the outcome is certain)."""
        failure = self.cfg.get_up_failure
        if failure > 0.0 and get_up_fails(self.rng.random(), failure):
            p.fallen_until = self.t + self.cfg.player.get_up_time
            self._event("get_up_failed", p)
            return
        p.fallen_until = -1.0
        self._event("get_up", p)

    def _fall(self, p: Player, direction: float, cause: str) -> None:
        self._quiet = False
        p.fallen_until = self.t + self.cfg.player.get_up_time
        p.fall_dir = direction
        p.vx = p.vy = p.w = 0.0
        p.kick_at = -1.0
        p.falls += 1
        self._event("fall", p, cause=cause)
        ref = self.referee
        before_action = (p.role == "crosser" and not ref.crossed) or (p.role == "kicker" and not ref.kicker_acted)
        if self.cfg.ends_on_fall and ref.outcome is None and before_action:
            self._end("fall")

    def dive(self, p: Player, direction: float) -> None:
        """Goalkeeper dive: a fall toward ``direction``, the body stretched along it."""
        self._fall(p, direction, "dive")

    # -- physics ----------------------------------------------------------------------------------
    def _body_pose(self, p: Player, x: float, y: float) -> tuple[float, float, float, tuple]:
        spec = self.cfg.player
        if p.fallen:
            c, s = math.cos(p.fall_dir), math.sin(p.fall_dir)
            reach = spec.height / 2 - spec.depth / 2
            orientation = self.scene.pb.getQuaternionFromEuler((0.0, math.pi / 2, p.fall_dir))
            return x + c * reach, y + s * reach, spec.depth / 2, orientation
        return x, y, spec.height / 2, (0.0, 0.0, math.sin(p.h / 2), math.cos(p.h / 2))

    def _could_touch(self, p: Player, bx: float, by: float, slack: float) -> bool:
        """Whether player ``p``'s body may touch a ball at ``(bx, by)`` within ``slack`` metres."""
        spec = self.cfg.player
        dx, dy = bx - p.x, by - p.y
        reach = self.cfg.ball.radius + slack + math.sqrt(p.vx * p.vx + p.vy * p.vy) * CYCLE
        d2 = dx * dx + dy * dy
        if p.fallen_until >= 0.0:
            return d2 < (spec.height + reach) ** 2
        half_diagonal = self._half_diagonal
        reach += abs(p.w) * CYCLE * half_diagonal
        if d2 > (half_diagonal + reach) ** 2:
            return False
        c, s = math.cos(p.h), math.sin(p.h)
        ex = abs(c * dx + s * dy) - 0.5 * spec.depth
        ey = abs(c * dy - s * dx) - 0.5 * spec.width
        ex, ey = (ex if ex > 0.0 else 0.0), (ey if ey > 0.0 else 0.0)
        return ex * ex + ey * ey < reach * reach

    def _physics(self, starts: list[tuple[float, float]]) -> None:
        scene, s = self.scene, self.scene.ball_state
        n = self.cfg.physics_substeps
        bx, by = s[0], s[1]
        ball_speed = math.sqrt(s[3] * s[3] + s[4] * s[4] + s[5] * s[5])
        slack = 0.03 + ball_speed * CYCLE
        near = []
        parked = scene.parked
        far2 = (self._touch_bound + slack) ** 2
        for p, (x0, y0) in zip(self.players, starts):
            dx, dy = p.x - bx, p.y - by
            if dx * dx + dy * dy < far2 and self._could_touch(p, bx, by, slack):
                near.append((p, x0, y0))
            elif not parked[p.body]:
                scene.park_player(p.body)
                p.in_contact = False
        counters = self.counters
        counters["cycles"] += 1
        self._quiet = False
        if not near:
            if ball_speed < 1e-6 and scene.ball_grounded():
                counters["idle_cycles"] += 1
                self._quiet = True
                return  # a ball at rest with nobody near stays where it is
            if scene.rolls_freely(slack + 0.1):
                counters["rolled_steps"] += n
                px, py, pz = s[0], s[1], s[2]
                scene.roll(n)  # open ground, nobody near: the rolling model without pybullet
                self._track_ball(px, py, pz)  # a rolling ball keeps its direction
                return
        counters["bullet_steps"] += n
        for k in range(1, n + 1):
            f = k / n
            for p, x0, y0 in near:
                x, y, z, q = self._body_pose(p, x0 + (p.x - x0) * f, y0 + (p.y - y0) * f)
                scene.place_player(p.body, x, y, z, q, p.vx, p.vy, p.w)
            px, py, pz = s[0], s[1], s[2]
            scene.substep()
            self._track_ball(px, py, pz)
            for p, _, _ in near:
                touching = scene.ball_touches(p.body)
                if touching and not p.in_contact:
                    self._touch(p, kick=False)  # a new contact
                p.in_contact = touching

    def _track_ball(self, px: float, py: float, pz: float) -> None:
        """Path summary after a physics step from ``(px, py, pz)``."""
        ref, s = self.referee, self.scene.ball_state
        ref.path_length += math.sqrt((s[0] - px) ** 2 + (s[1] - py) ** 2 + (s[2] - pz) ** 2)
        if s[2] > ref.max_height:
            ref.max_height = s[2]
        hl = self.cfg.pitch.half_length
        if ref.kicker_acted and not ref.crossed_goal_line and px <= hl < s[0]:
            self._cross_goal_line()

    def _cross_goal_line(self) -> None:
        """The seed's goalLine: the ball's centre passed x = 15 after the kicker's action."""
        s = self.scene.ball_state
        self.referee.crossed_goal_line = True
        self.referee.goal_line_crossing = (s[1], s[2])

    # -- rules ---------------------------------------------------------------------------------
    def _touch(self, p: Player, kick: bool) -> None:
        ref = self.referee
        p.touches += 1
        if p.role == "crosser" and not ref.crossed:
            ref.crossed = True  # its first touch is the cross, kicked or walked
        elif p.role == "crosser" and ref.last_touch == "crosser" and ref.outcome is None:
            self._event("touch", p)
            ref.last_touch = p.name
            self._end("foul")  # the taker touched the ball twice before anyone else
            return
        if p.role == "kicker" and ref.crossed:
            if not ref.cross_over:
                self._end_cross()
            if kick or self.cfg.finish == "tap_in":
                ref.kicker_acted = True
        if not p.attacker:
            ref.opponent_touched = True
            if not ref.cross_over and ref.crossed:
                self._end_cross()
        ref.last_touch = p.name
        self._event("kick" if kick else "touch", p)

    def _end_cross(self) -> None:
        s, k = self.scene.ball_state, self.kicker
        ref = self.referee
        ref.cross_over = True
        ref.cross_end = {
            "x": s[0],
            "y": s[1],
            "time": self.t,
            "distance_to_kicker": math.hypot(s[0] - k.x, s[1] - k.y),
        }

    def _apply_rules(self) -> None:
        cfg, ref, s = self.cfg, self.referee, self.scene.ball_state
        pitch, r = cfg.pitch, cfg.ball.radius
        x, y, z = s[0], s[1], s[2]
        inside = self._inside_x[0] < x < self._inside_x[1] and -self._inside_y < y < self._inside_y
        left = not inside and self._ball_left()
        settled = (
            not left
            and z < r + 2e-3
            and -0.5 < s[5] < 0.5
            and s[3] * s[3] + s[4] * s[4] + s[5] * s[5] < SETTLE_SPEED * SETTLE_SPEED
        )
        self._settled = settled
        if ref.crossed and not ref.cross_over and (settled or left):
            self._end_cross()
        if left:
            if is_goal(x, y, z, pitch, r):
                self._end("goal")
            elif not ref.kicker_acted and not ref.opponent_touched:
                self._end("out")
            elif ref.opponent_touched:
                self._end("saved")
            elif crossed_goal_line(x, pitch, r) and abs(y) < pitch.half_goal:
                self._end("over")
            else:
                self._end("wide")
        elif ref.opponent_cleared:
            self._end("saved")
        elif settled and ref.kicker_acted and self.ball_at_rest():
            self._end("saved" if ref.opponent_touched else "short")
        elif (
            settled
            and cfg.mode == "macro"
            and ref.cross_over
            and not ref.kicker_acted
            and math.hypot(x - self.kicker.x, y - self.kicker.y) > cfg.kicker_reach
        ):
            self._end("saved" if ref.opponent_touched else "short")  # the cross did not reach the kicker
        elif self.t >= self._time_limit:
            self._end("timeout")

    def _ball_left(self) -> bool:
        """Whether the whole ball is off the pitch (a goal included)."""
        s, pitch, r = self.scene.ball_state, self.cfg.pitch, self.cfg.ball.radius
        return crossed_goal_line(s[0], pitch, r) or over_touch_line(s[1], pitch, r) or s[0] < -pitch.half_length

    def _end(self, outcome: str) -> None:
        ref, s = self.referee, self.scene.ball_state
        ref.outcome = outcome
        beyond = s[0] > self.cfg.pitch.half_length
        if beyond and not ref.crossed_goal_line and (outcome == "goal" or (ref.kicker_acted and outcome != "short")):
            self._cross_goal_line()  # it went over the line (it may have lain on it before the shot)
        if not ref.cross_over:
            self._end_cross()
        self._event("end", None, outcome=outcome)

    def _event(self, kind: str, p: Player | None, **extra: Any) -> None:
        event = {"time": round(self.t, 4), "event": kind}
        if p is not None:
            event["player"] = p.name
        event.update(extra)
        self.referee.events.append(event)

    def close(self) -> None:
        self.scene.close()
