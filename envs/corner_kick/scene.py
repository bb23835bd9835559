"""The pybullet scene of the corner kick: ground, one goal, the ball and the players.

pybullet runs headless (``DIRECT``), one physics client per environment. Gravity is applied
to the ball by :meth:`BulletScene.substep` together with the league's rolling model
(:class:`~soccerzoo.envs.engine.ball.BallModel`), so that the players, which are driven
kinematically, need no support: each player is a dynamic box of the player's mass whose
position and velocity are set before every physics step while it is near the ball, and
parked under the ground otherwise. The ball therefore meets a moving body with the right
relative velocity (a player walking into it pushes it on; a ball flying into a standing one
bounces off with the ball's restitution), while the players themselves take no part in
contacts with the ground, the goal or each other.

Collision groups: the ball collides with everything; the static world (ground, posts,
crossbar, nets) and the players collide only with the ball. The posts and crossbar are
cylinders; the nets are thin boxes with no bounce, so a ball that enters the goal stays in.
"""

from __future__ import annotations

import contextlib
import ctypes
import math
import os
import sys
from typing import Any

from ..engine.ball import BallModel
from ..engine.geometry import Pitch
from ..engine.parallel import import_optional
from ..engine.skills import PlayerSpec

__all__ = ["BulletScene", "import_pybullet"]

_BALL, _STATIC, _PLAYER = 1, 2, 4
PARK_DEPTH = -20.0  # z of parked players, far below the ground plane
# Half-thicknesses of the nets. The back net is thick (it reaches backward, where nothing else
# is) so that no shot tunnels through it in one step; the side nets and the roof stay thin, so
# that a ball passing beside or over the goal is not stopped by them.
BACK_NET_THICKNESS = 0.25
NET_THICKNESS = 0.03


def import_pybullet() -> Any:
    """pybullet (the ``ImportError`` of a missing one names the extra), without the "pybullet
    build time: ..." line its C code prints when it is imported (to file descriptor 2 in
    pybullet 3.2.7, to 1 in some builds: both are sent to /dev/null for the import)."""
    if sys.modules.get("pybullet") is not None:  # imported already: nothing to silence
        return sys.modules["pybullet"]
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(AttributeError, OSError, ValueError):
            stream.flush()
    saved = {fd: os.dup(fd) for fd in (1, 2)}
    try:
        with open(os.devnull, "wb") as devnull:
            for fd in saved:
                os.dup2(devnull.fileno(), fd)
        return import_optional("pybullet", "corner-kick", "corner_kick_v0")
    finally:
        _flush_c_stdio()  # the banner may sit in C's buffer (not a terminal): out to /dev/null with it
        for fd, copy in saved.items():
            os.dup2(copy, fd)
            os.close(copy)


def _flush_c_stdio() -> None:
    with contextlib.suppress(OSError, AttributeError, TypeError):
        ctypes.CDLL(None).fflush(None)


class BulletScene:
    """The static world, the ball and ``n_players`` player bodies in one pybullet client.

    Args:
        pitch: the pitch (needs ``goal_height`` and ``post_radius``).
        ball: the ball's constants and rolling model.
        player: the players' body size and mass.
        n_players: number of player bodies.
        physics_dt: seconds per physics step.
        solver_iterations: pybullet's constraint-solver iterations per step.
    """

    def __init__(
        self,
        pitch: Pitch,
        ball: BallModel,
        player: PlayerSpec,
        n_players: int,
        physics_dt: float,
        solver_iterations: int = 10,
    ):
        self.pb = pb = import_pybullet()
        self.pitch, self.model, self.player_spec = pitch, ball, player
        self.dt = float(physics_dt)
        self.cid = cid = pb.connect(pb.DIRECT)
        pb.setGravity(0.0, 0.0, 0.0, physicsClientId=cid)
        pb.setPhysicsEngineParameter(
            fixedTimeStep=self.dt,
            numSubSteps=0,
            numSolverIterations=int(solver_iterations),
            deterministicOverlappingPairs=1,
            physicsClientId=cid,
        )
        self.static_bodies: dict[str, int] = {}
        self._build_static()
        self.ball = self._build_ball()
        self.players = [self._build_player(i) for i in range(n_players)]
        self.parked = [True] * n_players
        # the state right after construction: every episode restarts from it, so that no
        # contact cache or solver warm start carries over from one episode to the next
        self._initial_state = pb.saveState(physicsClientId=cid)
        # ball state cache, refreshed after every physics step: x, y, z, vx, vy, vz, wx, wy, wz
        self.ball_state = [0.0, 0.0, ball.radius, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
        self._roll_growth = math.exp(ball.roll_linear * self.dt)
        self._roll_ratio = ball.roll_quadratic / ball.roll_linear
        self._air = ball.air_factor(self.dt)
        self._dvz = -ball.gravity * self.dt
        self._ball_synced = True  # whether pybullet holds the ball state of ``ball_state``

    # -- construction -----------------------------------------------------------------------
    def _static(self, name: str, shape: int, position: tuple, restitution: float, friction: float,
                orientation: tuple = (0.0, 0.0, 0.0, 1.0)) -> int:  # fmt: skip
        pb, cid = self.pb, self.cid
        body = pb.createMultiBody(0.0, shape, basePosition=position, baseOrientation=orientation, physicsClientId=cid)
        pb.changeDynamics(body, -1, restitution=restitution, lateralFriction=friction, physicsClientId=cid)
        pb.setCollisionFilterGroupMask(body, -1, _STATIC, _BALL, physicsClientId=cid)
        self.static_bodies[name] = body
        return body

    def _build_static(self) -> None:
        pb, cid, p = self.pb, self.cid, self.pitch
        ground = pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=cid)
        # no bounce in Bullet: :meth:`substep` bounces the ball off the ground itself (Bullet
        # resolves an impact a step late and returns up to 40% more height at 10 ms steps)
        self._static("ground", ground, (0.0, 0.0, 0.0), restitution=0.0, friction=1.0)
        gx, hg, gh, r = p.half_length, p.half_goal, p.goal_height, p.post_radius
        post = pb.createCollisionShape(pb.GEOM_CYLINDER, radius=r, height=gh + r, physicsClientId=cid)
        for side, y in (("left", hg), ("right", -hg)):
            self._static(f"post_{side}", post, (gx, y, (gh + r) / 2), restitution=1.0, friction=0.5)
        bar = pb.createCollisionShape(pb.GEOM_CYLINDER, radius=r, height=2 * hg, physicsClientId=cid)
        along_y = pb.getQuaternionFromEuler((math.pi / 2, 0.0, 0.0))
        self._static("crossbar", bar, (gx, 0.0, gh), restitution=1.0, friction=0.5, orientation=along_y)
        t, tb, depth = NET_THICKNESS, BACK_NET_THICKNESS, p.goal_depth
        back = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=(tb, hg + r + 2 * t, gh / 2), physicsClientId=cid)
        self._static("net_back", back, (gx + depth + tb, 0.0, gh / 2), restitution=0.0, friction=1.0)
        side_net = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=(depth / 2, t, gh / 2), physicsClientId=cid)
        for side, y in (("left", hg + r + t), ("right", -hg - r - t)):
            self._static(f"net_{side}", side_net, (gx + depth / 2, y, gh / 2), restitution=0.0, friction=1.0)
        roof = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=(depth / 2, hg + r, t), physicsClientId=cid)
        self._static("net_roof", roof, (gx + depth / 2, 0.0, gh + r + t), restitution=0.0, friction=1.0)

    def _build_ball(self) -> int:
        pb, cid, m = self.pb, self.cid, self.model
        shape = pb.createCollisionShape(pb.GEOM_SPHERE, radius=m.radius, physicsClientId=cid)
        body = pb.createMultiBody(m.mass, shape, basePosition=(0.0, 0.0, m.radius), physicsClientId=cid)
        pb.changeDynamics(
            body,
            -1,
            restitution=m.restitution,
            lateralFriction=0.5,
            rollingFriction=0.0,
            spinningFriction=0.0,
            linearDamping=0.0,
            angularDamping=0.0,
            ccdSweptSphereRadius=0.9 * m.radius,  # no tunnelling through posts at shot speeds
            maxJointVelocity=1000.0,  # Bullet clamps spin at 100 rad/s: 4.2 m/s of rolling for this ball
            activationState=pb.ACTIVATION_STATE_DISABLE_SLEEPING,
            physicsClientId=cid,
        )
        pb.setCollisionFilterGroupMask(body, -1, _BALL, _STATIC | _PLAYER, physicsClientId=cid)
        return body

    def _build_player(self, index: int) -> int:
        pb, cid, s = self.pb, self.cid, self.player_spec
        half = (s.depth / 2, s.width / 2, s.height / 2)
        shape = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=half, physicsClientId=cid)
        body = pb.createMultiBody(s.mass, shape, basePosition=(3.0 * index, 0.0, PARK_DEPTH), physicsClientId=cid)
        pb.changeDynamics(
            body,
            -1,
            restitution=1.0,
            lateralFriction=0.5,
            linearDamping=0.0,
            angularDamping=0.0,
            activationState=pb.ACTIVATION_STATE_DISABLE_SLEEPING,
            physicsClientId=cid,
        )
        pb.setCollisionFilterGroupMask(body, -1, _PLAYER, _BALL, physicsClientId=cid)
        return body

    # -- episode ------------------------------------------------------------------------------
    def reset(self, ball_xyz: tuple[float, float, float]) -> None:
        """Back to the state right after construction, with the ball at rest at ``ball_xyz``."""
        pb, cid = self.pb, self.cid
        pb.restoreState(self._initial_state, physicsClientId=cid)
        self.parked = [True] * len(self.players)
        self.set_ball(ball_xyz, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))

    def set_ball(self, position: tuple, velocity: tuple, angular: tuple) -> None:
        pb, cid = self.pb, self.cid
        pb.resetBasePositionAndOrientation(self.ball, position, (0.0, 0.0, 0.0, 1.0), physicsClientId=cid)
        pb.resetBaseVelocity(self.ball, velocity, angular, physicsClientId=cid)
        self.ball_state = [*map(float, position), *map(float, velocity), *map(float, angular)]
        self._ball_synced = True

    def kick_ball(self, velocity: tuple[float, float, float]) -> None:
        """Give the ball ``velocity``: a ground kick spins it as if it rolled (no skid phase), a
        lofted one leaves without spin, so that it skids, and slows, where it lands."""
        r = self.model.radius
        vx, vy, vz = velocity
        spin = 0.0 if vz > 0.0 else 1.0
        self.ball_state[3:9] = [vx, vy, vz, -spin * vy / r, spin * vx / r, 0.0]
        self._ball_synced = False

    def _sync_ball(self) -> None:
        s = self.ball_state
        pb, cid = self.pb, self.cid
        pb.resetBasePositionAndOrientation(self.ball, s[0:3], (0.0, 0.0, 0.0, 1.0), physicsClientId=cid)
        pb.resetBaseVelocity(self.ball, s[3:6], s[6:9], physicsClientId=cid)
        self._ball_synced = True

    def place_player(self, index: int, x: float, y: float, z: float, orientation: tuple, vx: float, vy: float,
                     wz: float) -> None:  # fmt: skip
        pb, cid, body = self.pb, self.cid, self.players[index]
        pb.resetBasePositionAndOrientation(body, (x, y, z), orientation, physicsClientId=cid)
        pb.resetBaseVelocity(body, (vx, vy, 0.0), (0.0, 0.0, wz), physicsClientId=cid)
        self.parked[index] = False

    def park_player(self, index: int) -> None:
        """Move a player far under the ground, where it cannot touch the ball."""
        if not self.parked[index]:
            pb, cid, body = self.pb, self.cid, self.players[index]
            pb.resetBasePositionAndOrientation(body, (3.0 * index, 0.0, PARK_DEPTH), (0, 0, 0, 1), physicsClientId=cid)
            pb.resetBaseVelocity(body, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), physicsClientId=cid)
            self.parked[index] = True

    # -- physics ------------------------------------------------------------------------------
    def ball_grounded(self) -> bool:
        s = self.ball_state
        return s[2] < self.model.radius + 2e-3 and abs(s[5]) < 0.5

    def rolls_freely(self, reach: float) -> bool:
        """Whether the ball rolls on open ground, more than ``reach`` from the goal frame.

        The caller answers for the players (none may be within reach of the ball).
        """
        s, p = self.ball_state, self.pitch
        if s[2] > self.model.radius + 1e-3 or abs(s[5]) > 1e-2:
            return False
        frame_x = p.half_length - p.post_radius - self.model.radius
        frame_y = p.half_goal + p.post_radius + 2 * NET_THICKNESS + self.model.radius
        return s[0] < frame_x - reach or abs(s[1]) > frame_y + reach

    def roll(self, steps: int = 1) -> None:
        """``steps`` physics steps of a ball rolling freely (see :meth:`rolls_freely`), without pybullet.

        On open, flat ground a pybullet step does nothing but apply :meth:`substep`'s rolling
        model and move the ball by ``v dt``; this does the same in a few float operations.
        The ball's state is handed back to pybullet before its next step.
        """
        s, r, dt = self.ball_state, self.model.radius, self.dt
        rest, growth, ratio = self.model.rest_speed, self._roll_growth, self._roll_ratio
        x, y, vx, vy = s[0], s[1], s[3], s[4]
        for _ in range(steps):
            speed = math.sqrt(vx * vx + vy * vy)
            f = 1.0 / (growth + (growth - 1.0) * ratio * speed)
            if speed * f < rest:
                f = 0.0
            vx, vy = vx * f, vy * f
            x += vx * dt
            y += vy * dt
        s[0:2] = x, y
        s[3:9] = [vx, vy, 0.0, -vy / r, vx / r, 0.0]
        self._ball_synced = False

    def substep(self) -> None:
        """One physics step: rolling resistance or air drag and gravity on the ball, then pybullet."""
        pb, cid, s, m = self.pb, self.cid, self.ball_state, self.model
        if not self._ball_synced:
            self._sync_ball()
        # the ball model's own step (rolling law or drag, gravity, a landing solved at the moment
        # of contact: Bullet would resolve it a step late and return up to 40% more height at
        # 10 ms steps, its ground has no bounce); pybullet then moves the ball by vz_move dt
        vx, vy, landed_vz, wx, wy, wz, _, vz = m.step(s[2], *s[3:9], self.dt)
        if vz == landed_vz:
            landed_vz = None
        pb.resetBaseVelocity(self.ball, (vx, vy, vz), (wx, wy, wz), physicsClientId=cid)
        pb.stepSimulation(physicsClientId=cid)
        pos, _ = pb.getBasePositionAndOrientation(self.ball, physicsClientId=cid)
        lin, ang = pb.getBaseVelocity(self.ball, physicsClientId=cid)
        if landed_vz is not None:
            lin = (lin[0], lin[1], landed_vz)  # the true vertical speed at the end of the step
        if pos[2] < m.radius - 1e-3:
            # pressed into the ground (a player fell on it): the ground never lets it through
            pos, lin = (pos[0], pos[1], m.radius), (lin[0], lin[1], max(lin[2], 0.0))
            self._ball_synced = False
        s[0:3] = pos
        s[3:6] = lin
        s[6:9] = ang

    def ball_touches(self, index: int) -> bool:
        """Whether the ball is in contact with player ``index`` after the last physics step."""
        if self.parked[index]:
            return False
        return bool(self.pb.getContactPoints(self.ball, self.players[index], physicsClientId=self.cid))

    def ball_touches_static(self, name: str) -> bool:
        return bool(self.pb.getContactPoints(self.ball, self.static_bodies[name], physicsClientId=self.cid))

    def close(self) -> None:
        if self.cid is not None:
            with contextlib.suppress(Exception):  # already disconnected
                self.pb.disconnect(physicsClientId=self.cid)
            self.cid = None

    def __del__(self) -> None:  # pragma: no cover - interpreter shutdown order
        with contextlib.suppress(Exception):
            self.close()
