"""One 20 ms cycle of the full match's physics, over many worlds at once.

Players move by the shared humanoid skills (:mod:`soccerzoo.envs.engine.skills`: the walk with
its speed ellipse, acceleration and turn limits, run falls, kicks with setup times and
errors); the ball is 2.5-D: it rolls on the ground by the league's rolling law and flies,
lands and bounces by the shared :class:`~soccerzoo.envs.engine.ball.BallModel` (the same
functions the pybullet corner kick calls), and bounces off players, posts and crossbars.
Everything is branch-free array arithmetic over an :class:`~soccerzoo.envs.engine.backend.ArrayOps`;
blocks that do nothing in every world (no airborne ball, no ball near a goal, no kick) are
skipped where the backend can tell cheaply.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import SimpleNamespace
from typing import Any

from ..engine.backend import ArrayOps
from ..engine.skills import advance_player, launch_velocity, run_fall_probability, walk_to_command
from .config import KICKS, FullMatchConfig
from .state import NUM_PLAYERS, Intents, MatchState

__all__ = [
    "PlayerParams",
    "KickTable",
    "player_params",
    "kick_table",
    "move_players",
    "move_ball",
    "CycleDraws",
    "Indices",
]

Array = Any
DT = 0.02
LOW_BALL_CLEARANCE = 0.15  # m: a kick meets a ball whose centre is at most this above rolling height
PITCH_MARGIN = 1.0  # m players may stand beyond the touch and goal lines
KICK_DONE = 1e-4  # s: a setup counted down to this is over (float32 steps of 20 ms do not reach 0 exactly)


@dataclass
class PlayerParams:
    """Per-player skill parameters, ``(22, 1)`` arrays (each side plays at its own level).

    The fields named as :class:`~soccerzoo.envs.engine.skills.PlayerSpec`'s make this usable
    as a spec by the shared walk functions.
    """

    walk_speed: Array
    run_speed: Array
    side_speed: Array
    back_speed: Array
    acceleration: Array
    turn_rate: Array
    run_fall_rate: Array
    get_up_time: Array
    kick_error: Array
    kick_setup: Array
    fall: Array
    get_up_failure: Array
    is_goalie: Array  # 1 for players 0 and 11


@dataclass
class KickTable:
    """Kick parameters by kind code (index 0 unused, 1 short, 2 long, 3 shot), ``(4,)`` arrays."""

    setup_time: Array
    max_distance: Array
    overshoot: Array
    direction_sigma: Array
    distance_sigma: Array
    elevation: Array
    elevation_sigma: Array
    fall_probability: Array
    reach: float


@dataclass
class Indices:
    """Index arrays the cycle uses: ``cols`` ``(B,)`` the worlds, ``players`` ``(22, 1)``, and
    the pairs of players that can touch."""

    cols: Array
    players: Array
    pairs: tuple[Array, Array]  # (231,) each: the player pairs i < j

    @classmethod
    def build(cls, ops: ArrayOps, num_worlds: int) -> Indices:
        xp = ops.xp
        cols = xp.arange(num_worlds) if ops.name == "numpy" else xp.arange(num_worlds, device=ops.device)
        players = xp.arange(NUM_PLAYERS) if ops.name == "numpy" else xp.arange(NUM_PLAYERS, device=ops.device)
        pairs = [(i, j) for i in range(NUM_PLAYERS) for j in range(i + 1, NUM_PLAYERS)]
        first = ops.asarray([i for i, _ in pairs], dtype=xp.int64)
        second = ops.asarray([j for _, j in pairs], dtype=xp.int64)
        return cls(cols, players.reshape(NUM_PLAYERS, 1), (first, second))


@dataclass
class CycleDraws:
    """The random numbers of one cycle: a uniform per player, three normals per world (the kick)."""

    uniform: Array  # (22, B)
    normals: tuple[Array, Array, Array]  # (B,) each


def player_params(ops: ArrayOps, cfg: FullMatchConfig) -> PlayerParams:
    values: dict[str, list[float]] = {name: [] for name in PlayerParams.__dataclass_fields__}
    for p in range(NUM_PLAYERS):
        level = cfg.level_of(p)
        spec = level.player_spec(cfg.player)
        for name in ("walk_speed", "run_speed", "side_speed", "back_speed", "acceleration", "turn_rate"):
            values[name].append(getattr(spec, name))
        values["run_fall_rate"].append(spec.run_fall_rate * level.fall)
        values["get_up_time"].append(spec.get_up_time)
        values["kick_error"].append(level.kick_error)
        values["kick_setup"].append(level.kick_setup)
        values["fall"].append(level.fall)
        values["get_up_failure"].append(level.get_up_failure)
        values["is_goalie"].append(1.0 if p % 11 == 0 else 0.0)
    return PlayerParams(**{k: ops.asarray(v).reshape(NUM_PLAYERS, 1) for k, v in values.items()})


def kick_table(ops: ArrayOps) -> KickTable:
    def column(name: str) -> Array:
        return ops.asarray([0.0] + [float(getattr(k, name)) for k in KICKS])

    names = [n for n in KickTable.__dataclass_fields__ if n != "reach"]
    return KickTable(**{n: column(n) for n in names}, reach=max(k.reach for k in KICKS))


def _kind_index(ops: ArrayOps, kind: Array) -> Array:
    """Kick kind codes (stored as floats) as integer indices into a :class:`KickTable`."""
    return kind.long() if ops.name == "torch" else kind.astype("int64")


def _pick(ops: ArrayOps, score: Array, cols: Array) -> tuple[Array, Array]:
    """Per world, the player with the smallest ``score`` ``(22, B)``, and that score."""
    idx = score.argmin(0)
    return idx, score[idx, cols]


def move_players(
    ops: ArrayOps,
    s: MatchState,
    it: Intents,
    pp: PlayerParams,
    kt: KickTable,
    draws: CycleDraws,
    ball_free: Array,
    may_kick: Array,
    k: Indices,
    cfg: FullMatchConfig,
) -> tuple[Array, tuple, Array, Array]:
    """Walk, kick setup and falls of every player, then player-player contacts.

    ``ball_free`` ``(B,)`` is 1 where the ball may be played (not pinned at a set play);
    ``may_kick`` ``(22, B)`` is 1 where the referee lets a player start a kick.
    Returns ``(kicker, kick_velocity, kick_fired, kick_kind)``: per world the player whose kick
    meets the ball this cycle (``-1`` none), the ball's new velocity ``(vx, vy, vz)``, a 0/1
    mask and the kick's kind code.
    """
    cols = k.cols
    standing = ops.to_float(s.down <= 0.0)
    kicking = ops.to_float(s.kick_left > 0.0)
    dbx, dby = s.bx - s.x, s.by - s.y
    dist = ops.sqrt(dbx * dbx + dby * dby)
    reach = kt.reach
    low_ball = ops.to_float(s.bz < cfg.ball.radius + LOW_BALL_CLEARANCE)
    in_front = ops.to_float(dbx * ops.cos(s.h) + dby * ops.sin(s.h) > 0.0)  # KickSpec.reach: in front of the body

    # a new kick starts where asked, allowed, the player is free and the ball within reach
    ready = standing * (1.0 - kicking) * may_kick * low_ball * in_front
    start = ops.positive(it.kick) * ready * ops.to_float(dist <= reach)
    if ops.any_positive(start):
        s.kick_left = s.kick_left + start * kt.setup_time[_kind_index(ops, it.kick)] * pp.kick_setup
        s.kick_kind = s.kick_kind * (1.0 - start) + start * it.kick
        s.kick_dir = s.kick_dir * (1.0 - start) + start * it.kick_dir
        s.kick_dist = s.kick_dist * (1.0 - start) + start * it.kick_dist
        kicking = ops.to_float(s.kick_left > 0.0)

    # kicks whose setup ends this cycle meet the ball if it is still within reach (one per world)
    kicker = cols * 0 - 1
    vel = (None, None, None)
    fired_world = ops.zeros(s.bx.shape)
    fired_kind = fired_world
    fell_kick = 0.0
    if ops.any_positive(kicking):
        left = s.kick_left - DT * kicking
        fires = kicking * ops.to_float(left <= KICK_DONE)
        s.kick_left = ops.clamp_min(left, 0.0) * (1.0 - fires)
        hit = fires * ops.to_float(dist <= 1.5 * reach) * low_ball * ball_free
        if ops.any_positive(hit):
            idx, best = _pick(ops, dist + (1.0 - hit) * 1e6, cols)
            fired_world = ops.to_float(best < 1e5)
            kind = s.kick_kind[idx, cols]
            fired_kind = kind * fired_world
            kind_i = _kind_index(ops, kind)
            err = pp.kick_error[idx, 0]
            spec = SimpleNamespace(  # the KickSpec fields launch_velocity reads, per world
                overshoot=kt.overshoot[kind_i],
                max_distance=kt.max_distance[kind_i],
                direction_sigma=kt.direction_sigma[kind_i] * err,
                distance_sigma=kt.distance_sigma[kind_i] * err,
                elevation=kt.elevation[kind_i],
                elevation_sigma=kt.elevation_sigma[kind_i] * err,
            )
            vx, vy, vz, _, _ = launch_velocity(ops, s.kick_dir[idx, cols], s.kick_dist[idx, cols], draws.normals,
                                               spec, cfg.ball)  # fmt: skip
            vel = (vx, vy, vz)
            kicker = ops.where(fired_world > 0, idx, kicker)
            # the kick motion may make the kicker fall
            onehot = ops.to_float(k.players == idx) * fired_world
            fell_kick = onehot * kt.fall_probability[kind_i] * pp.fall
            it.kick = it.kick * (1.0 - onehot)  # the kick is done: no new setup on the leaving ball
        s.kick_kind = s.kick_kind * kicking * (1.0 - fires)

    # walking: to the target (built-in players, discrete skills) or by a direct command
    # a dribbler walks at most dribble_speed times its walk speed
    speed = it.speed - it.dribble * ops.clamp_min(it.speed - cfg.dribble_speed * pp.walk_speed, 0.0)
    fwd, side, turn = walk_to_command(ops, s.x, s.y, s.h, it.tx, it.ty, it.th, pp, speed)
    direct = it.direct
    if ops.any_positive(direct):
        keep = 1.0 - direct
        fwd = fwd * keep + it.forward * direct
        side = side * keep + it.side * direct
        turn = turn * keep + it.turn * direct
    active = standing * (1.0 - kicking)
    fwd, side, turn = fwd * active, side * active, turn * active
    s.x, s.y, s.h, s.vx, s.vy = advance_player(ops, s.x, s.y, s.h, s.vx, s.vy, fwd, side, turn, pp, DT)
    # players stay within a metre of the pitch (the league's field is bounded just beyond the lines)
    s.x = ops.clip(s.x, -cfg.pitch.half_length - PITCH_MARGIN, cfg.pitch.half_length + PITCH_MARGIN)
    s.y = ops.clip(s.y, -cfg.pitch.half_width - PITCH_MARGIN, cfg.pitch.half_width + PITCH_MARGIN)

    fell_contact = _player_contacts(ops, s, standing, pp, k, cfg)

    # falls: running too fast, the kick motion, hard contacts (one uniform draw per player)
    speed = ops.sqrt(s.vx * s.vx + s.vy * s.vy)
    p_fall = run_fall_probability(speed, pp, DT, ops) + fell_kick + fell_contact
    falls = standing * ops.to_float(draws.uniform < p_fall)
    # getting up: the timer runs down; a failed attempt (same draw, for the lying) starts it again
    down = ops.clamp_min(s.down - DT, 0.0)
    got_up = (1.0 - standing) * ops.to_float(down <= 0.0)
    retry = got_up * ops.to_float(draws.uniform < pp.get_up_failure)
    s.down = down + (falls + retry) * pp.get_up_time
    lying = ops.to_float(s.down > 0.0)
    s.down_time = (s.down_time + DT) * lying
    still = 1.0 - lying
    s.vx, s.vy = s.vx * still, s.vy * still
    s.kick_left = s.kick_left * still  # a fall ends a kick setup
    return kicker, vel, fired_world, fired_kind


def _player_contacts(
    ops: ArrayOps, s: MatchState, standing: Array, pp: PlayerParams, k: Indices, cfg: FullMatchConfig
) -> Array:
    """Overlapping players are pushed apart, half each; returns ``(22, B)`` fall chances from
    hard contacts (closing at 0.5 m/s or more). Only the few pairs within reach of each other
    are worked on (found from all pairwise distances, then gathered), so the cost is the
    distance test over the 231 pairs plus a little per contact."""
    first, second = k.pairs  # the 231 pairs i < j
    ddx = s.x[first] - s.x[second]
    ddy = s.y[first] - s.y[second]
    near = ddx * ddx + ddy * ddy < (2.0 * max(cfg.body_radius, cfg.lying_radius)) ** 2
    if not ops.any_positive(ops.to_float(near)):
        return 0.0
    p, w = ops.nonzero(near)
    i, j = first[p], second[p]
    radius = standing * cfg.body_radius + (1.0 - standing) * cfg.lying_radius
    dx, dy = s.x[i, w] - s.x[j, w], s.y[i, w] - s.y[j, w]
    d = ops.sqrt(ops.clamp_min(dx * dx + dy * dy, 1e-12))
    reach = radius[i, w] + radius[j, w]
    push = ops.clamp_min(reach - d, 0.0) * 0.5 / d
    nx, ny = s.x * 1.0, s.y * 1.0  # new arrays: the state's are never written in place
    ops.scatter_add(nx, (i, w), push * dx)
    ops.scatter_add(nx, (j, w), -push * dx)
    ops.scatter_add(ny, (i, w), push * dy)
    ops.scatter_add(ny, (j, w), -push * dy)
    dvx, dvy = s.vx[i, w] - s.vx[j, w], s.vy[i, w] - s.vy[j, w]
    hard = ops.to_float(push > 0.0) * ops.to_float(dvx * dvx + dvy * dvy >= 0.25)
    count = s.x * 0.0
    ops.scatter_add(count, (i, w), hard)
    ops.scatter_add(count, (j, w), hard)
    s.x, s.y = nx, ny
    return ops.clamp_max(count, 1.0) * (cfg.collision_fall * pp.fall) * standing


def move_ball(
    ops: ArrayOps,
    s: MatchState,
    it: Intents,
    kicker: Array,
    kick_vel: tuple,
    fired: Array,
    ball_free: Array,
    k: Indices,
    cfg: FullMatchConfig,
) -> Array:
    """The ball's cycle: a kick or a dribble sets its velocity, then it rolls or flies, then it
    bounces off players, posts and crossbars. Returns the toucher per world (``-1`` none)."""
    ball = cfg.ball
    r = ball.radius
    cols = k.cols
    toucher = kicker
    if kick_vel[0] is not None:
        keep = 1.0 - fired
        s.bvx = s.bvx * keep + kick_vel[0] * fired
        s.bvy = s.bvy * keep + kick_vel[1] * fired
        s.bvz = s.bvz * keep + kick_vel[2] * fired
        s.bwx, s.bwy = s.bwx * keep, s.bwy * keep  # a kick leaves without spin: a lofted ball skids

    standing = ops.to_float(s.down <= 0.0)
    # dribbling: the nearest dribbler within reach carries a ball on the ground
    dribblers = it.dribble * standing * ops.to_float(s.kick_left <= 0.0)
    if ops.any_positive(dribblers):
        dbx, dby = s.bx - s.x, s.by - s.y
        dist = ops.sqrt(dbx * dbx + dby * dby)
        idx, best = _pick(ops, dist + (1.0 - dribblers) * 1e6, cols)
        carry = ops.to_float(best < 0.4) * ops.to_float(s.bz < r + 0.05) * ball_free * (1.0 - fired)
        if ops.any_positive(carry):
            h = s.h[idx, cols]
            fx = s.x[idx, cols] + ops.cos(h) * 0.22
            fy = s.y[idx, cols] + ops.sin(h) * 0.22
            cvx = s.vx[idx, cols] + ops.clip((fx - s.bx) * 5.0, -1.5, 1.5)
            cvy = s.vy[idx, cols] + ops.clip((fy - s.by) * 5.0, -1.5, 1.5)
            keep = 1.0 - carry
            s.bvx, s.bvy = s.bvx * keep + cvx * carry, s.bvy * keep + cvy * carry
            toucher = ops.where(carry > 0, idx, toucher)

    x0, y0, z0 = s.bx, s.by, s.bz
    _fly_and_roll(ops, s, ball)

    # the first player's body on the ball's path this cycle (standing: a cylinder to its height;
    # lying: low), tested along the path so that a fast ball cannot pass through a player
    radius = standing * cfg.body_radius + (1.0 - standing) * cfg.lying_radius
    height = standing * cfg.player.height + (1.0 - standing) * 0.15
    dx, dy = s.bx - x0, s.by - y0
    hits, t_hit = _swept_contact(ops, x0, y0, dx, dy, s.x, s.y, radius + r)
    t_hit = t_hit + (1.0 - hits * ops.to_float(s.bz < height)) * 1e6
    idx, first = _pick(ops, t_hit, cols)
    hit = ops.to_float(first < 2.0) * ball_free * ops.to_float(toucher < 0)
    if ops.any_positive(hit):
        # the ball stops at the contact point and bounces off the body's surface there
        t = ops.clip(first, 0.0, 1.0)
        cx, cy = x0 + t * dx, y0 + t * dy
        nx, ny = cx - s.x[idx, cols], cy - s.y[idx, cols]
        d = ops.clamp_min(ops.sqrt(nx * nx + ny * ny), 1e-9)
        nx, ny = nx / d, ny / d
        ux, uy = s.bvx - s.vx[idx, cols], s.bvy - s.vy[idx, cols]
        un = ux * nx + uy * ny
        hit = hit * ops.positive(-un)  # only a ball moving into the body bounces (not one leaving it)
        j = (1.0 + ball.restitution) * un * hit
        s.bvx, s.bvy = s.bvx - j * nx, s.bvy - j * ny
        reach = radius[idx, cols] + r
        keep = 1.0 - hit
        s.bx = s.bx * keep + (s.x[idx, cols] + nx * ops.clamp_min(d, reach)) * hit
        s.by = s.by * keep + (s.y[idx, cols] + ny * ops.clamp_min(d, reach)) * hit
        toucher = ops.where(hit > 0, idx, toucher)

    if ops.any_positive(ops.abs(s.bx) - (cfg.pitch.half_length - 0.5)):
        _goal_frames(ops, s, x0, y0, z0, cfg)
    return toucher


def _swept_contact(
    ops: ArrayOps, x0: Array, y0: Array, dx: Array, dy: Array, cx: Array, cy: Array, reach: Array | float
) -> tuple[Array, Array]:
    """Whether a point moving from ``(x0, y0)`` by ``(dx, dy)`` comes within ``reach`` of ``(cx, cy)``
    during the move, and the fraction of the move at which it first does (0 if it starts within).

    Returns ``(hit, t)`` (0/1 mask, fraction in [0, 1]); broadcasts over its arguments.
    """
    fx, fy = x0 - cx, y0 - cy
    a = ops.clamp_min(dx * dx + dy * dy, 1e-12)
    b = fx * dx + fy * dy
    c = fx * fx + fy * fy - reach * reach
    t_near = ops.clip(-b / a, 0.0, 1.0)  # the closest approach along the move
    nx, ny = fx + t_near * dx, fy + t_near * dy
    hit = ops.to_float(nx * nx + ny * ny < reach * reach)
    t_first = (-b - ops.sqrt(ops.clamp_min(b * b - a * c, 0.0))) / a
    return hit, ops.clip(t_first, 0.0, 1.0)


BALL_SUBSTEPS = 2  # the ball moves in 10 ms steps, as in the pybullet corner kick


def _fly_and_roll(ops: ArrayOps, s: MatchState, ball: Any) -> None:
    """The ball's own motion over a cycle, in :data:`BALL_SUBSTEPS` steps of the shared
    :meth:`~soccerzoo.envs.engine.ball.BallModel.step` (positions by the semi-implicit step a
    rigid-body engine takes). Where no ball in any world is in the air, only the rolling law
    runs (the same law :meth:`BallModel.step` applies on the ground)."""
    dt = DT / BALL_SUBSTEPS
    r = ball.radius
    for _ in range(BALL_SUBSTEPS):
        if ops.any_positive(1.0 - ball.grounded(s.bz, s.bvz, ops)):
            vx, vy, vz, wx, wy, _, z_end, _ = ball.step(s.bz, s.bvx, s.bvy, s.bvz, s.bwx, s.bwy, 0.0, dt, ops)
            s.bvx, s.bvy, s.bvz, s.bwx, s.bwy = vx, vy, vz, wx, wy
            s.bz = ops.clamp_min(z_end, r)
        else:
            speed = ops.sqrt(s.bvx * s.bvx + s.bvy * s.bvy)
            f = ball.roll_factor(speed, dt)
            f = f * ops.positive(speed * f - ball.rest_speed + 1e-15)
            s.bvx, s.bvy = s.bvx * f, s.bvy * f
            s.bwx, s.bwy = -s.bvy * (1.0 / r), s.bvx * (1.0 / r)  # rolling without slip
            s.bz, s.bvz = s.bz * 0.0 + r, s.bvz * 0.0  # on the ground (a last low hop settles)
        s.bx = s.bx + s.bvx * dt
        s.by = s.by + s.bvy * dt


def _goal_frames(ops: ArrayOps, s: MatchState, x0: Array, y0: Array, z0: Array, cfg: FullMatchConfig) -> None:
    """Bounces off the four posts (vertical cylinders) and two crossbars (along y), tested along
    the ball's path from ``(x0, y0, z0)`` this cycle so that a fast ball cannot pass through."""
    pitch, ball = cfg.pitch, cfg.ball
    reach = pitch.post_radius + ball.radius
    for gx in (pitch.half_length, -pitch.half_length):
        for gy in (pitch.half_goal, -pitch.half_goal):  # a post: a circle in the (x, y) plane
            hit, t = _swept_contact(ops, x0, y0, s.bx - x0, s.by - y0, gx, gy, reach)
            hit = hit * ops.to_float(s.bz < pitch.goal_height)
            if ops.any_positive(hit):
                s.bx, s.by, s.bvx, s.bvy = _bounce(ops, hit, t, x0, y0, s.bx, s.by, s.bvx, s.bvy, gx, gy, reach,
                                                   ball.restitution)  # fmt: skip
        # the crossbar: a circle in the (x, z) plane
        hit, t = _swept_contact(ops, x0, z0, s.bx - x0, s.bz - z0, gx, pitch.goal_height, reach)
        hit = hit * ops.to_float(ops.abs(s.by) < pitch.half_goal)
        if ops.any_positive(hit):
            s.bx, s.bz, s.bvx, s.bvz = _bounce(ops, hit, t, x0, z0, s.bx, s.bz, s.bvx, s.bvz, gx, pitch.goal_height,
                                               reach, ball.restitution)  # fmt: skip


def _bounce(
    ops: ArrayOps, hit: Array, t: Array, a0: Array, b0: Array, a1: Array, b1: Array, va: Array, vb: Array,
    ca: float, cb: float, reach: float, restitution: float,
) -> tuple[Array, Array, Array, Array]:  # fmt: skip
    """A ball moving from ``(a0, b0)`` to ``(a1, b1)`` in a plane that meets a fixed circle
    (centre ``(ca, cb)``, radius ``reach``) at fraction ``t`` of the move, where ``hit`` is 1:
    it is put at the contact point and its velocity reflected off the circle with
    ``restitution`` (only if it moves into the circle). Returns the new ``(a, b, va, vb)``."""
    pa, pb = a0 + t * (a1 - a0) - ca, b0 + t * (b1 - b0) - cb
    d = ops.clamp_min(ops.sqrt(pa * pa + pb * pb), 1e-9)
    na, nb = pa / d, pb / d
    vn = va * na + vb * nb
    hit = hit * ops.positive(-vn)
    j = (1.0 + restitution) * vn * hit
    keep = 1.0 - hit
    a = a1 * keep + (ca + na * ops.clamp_min(d, reach)) * hit
    b = b1 * keep + (cb + nb * ops.clamp_min(d, reach)) * hit
    return a, b, va - j * na, vb - j * nb
