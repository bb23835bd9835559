"""The VSSS simulation behind both APIs: B worlds in flat arrays, stepped by one kernel call.

:class:`VSSSSimulation` owns the world arrays (:mod:`soccerzoo.envs.vsss.kernels` lists
them) and calls the compiled kernels: one call per step advances every world (built-in
robots, physics, rewards, ends of episodes, automatic resets, observations). The PettingZoo
environment runs it with one world, the batched environment with thousands, threaded over
worlds; neither adds physics or rewards of its own, so the two cannot drift apart.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..engine.discs import BALL_FIELDS, ROBOT_FIELDS
from ..engine.launch import check_num_threads, run_over_worlds
from ..engine.rng import new_rng_state, random_seed, seeded_state
from . import kernels as K
from .config import N_ROBOTS, ROBOT_NAMES, VSSSConfig, team_sign
from .control import ROLE_SPEED, ROLES
from .observations import EGO, RSOCCER_SIZE, rsoccer_scales
from .world import FIXED_LAYOUT, MIN_START_GAP, START_REGION, VSSSState

__all__ = ["VSSSSimulation", "StepResult", "kernel_parameters"]


@dataclass
class StepResult:
    """What one step of B worlds produced, batch first: views into the three fresh arrays the
    kernel wrote (never written again)."""

    obs: np.ndarray  # (B, A, D) float32: after any automatic reset, the new episode's
    final_obs: np.ndarray | None  # (B, A, D) float32: the observation the step ended on (automatic resets only)
    reward: np.ndarray  # (B, A) float32
    terms: np.ndarray  # (B, A, 4) float32: weighted reward terms in TERMS order; they sum to reward
    goal: np.ndarray  # (B,) float32: +1 blue scored, -1 yellow scored, 0 none
    touched: np.ndarray  # (B, A) float32: 1 where the agent's robot touched the ball this episode (the finished one's)
    terminated: np.ndarray  # (B,) bool
    truncated: np.ndarray  # (B,) bool
    episode_return: np.ndarray  # (B, A) float32: the episode's return so far (the finished one's where done)
    episode_length: np.ndarray  # (B,) int64

    @classmethod
    def of(cls, out: np.ndarray, flags: np.ndarray, lengths: np.ndarray, obs_size: int, autoreset: bool) -> StepResult:
        c = obs_size * (2 if autoreset else 1)  # the reward column
        return cls(
            obs=out[..., :obs_size],
            final_obs=out[..., obs_size:c] if autoreset else None,
            reward=out[..., c + K.O_REWARD],
            terms=out[..., c + K.O_TERMS : c + K.O_TERMS + 4],
            goal=out[:, 0, c + K.O_GOAL],
            touched=out[..., c + K.O_TOUCHED],
            terminated=flags[:, K.TERMINATED],
            truncated=flags[:, K.TRUNCATED],
            episode_return=out[..., c + K.O_RETURN],
            episode_length=lengths,
        )


def kernel_parameters(cfg: VSSSConfig, autoreset: bool) -> tuple[np.ndarray, np.ndarray]:
    """The kernels' constant vectors ``(fp, ip)`` for a configuration (see :mod:`.kernels`)."""
    robot, ball, pitch = cfg.robot, cfg.ball, cfg.pitch
    pos, vel, ang = rsoccer_scales(cfg)
    fp = np.zeros(K.N_FLOAT_PARAMETERS)
    values = {
        K.F_DT: cfg.dt,
        K.F_CONTROL_DT: cfg.control_dt,
        K.F_DV: robot.acceleration * cfg.dt,
        K.F_DAMPING: math.exp(-ball.damping * cfg.dt),
        K.F_FRICTION: ball.rolling_friction * 9.81 * cfg.dt,
        K.F_STOP_SPEED: ball.stop_speed,
        K.F_CONTACT: robot.radius + ball.radius,
        K.F_BALL_SHARE: robot.mass / (robot.mass + ball.mass),
        K.F_RESTITUTION_ROBOT: ball.restitution_robot,
        K.F_RESTITUTION_WALL: ball.restitution_wall,
        K.F_ROBOT_RADIUS: robot.radius,
        K.F_BALL_RADIUS: ball.radius,
        K.F_AXLE: robot.axle_half_length,
        K.F_WHEEL_RADIUS: robot.wheel_radius,
        K.F_MAX_WHEEL_SPEED: robot.max_wheel_speed,
        K.F_DEAD_ZONE: robot.dead_zone,
        K.F_HALF_LENGTH: pitch.half_length,
        K.F_HALF_WIDTH: pitch.half_width,
        K.F_HALF_GOAL: pitch.half_goal,
        K.F_GOAL_DEPTH: pitch.goal_depth,
        K.F_CORNER_LEG: pitch.corner_leg,
        K.F_CORNER_LINE: pitch.corner_line,
        K.F_LENGTH: pitch.length,
        K.F_W_BALL_POTENTIAL: cfg.rewards.ball_potential,
        K.F_W_MOVE: cfg.rewards.move,
        K.F_W_ENERGY: cfg.rewards.energy,
        K.F_W_GOAL: cfg.rewards.goal,
        K.F_INV_DIAGONAL: 1.0 / pitch.diagonal,
        K.F_INV_BALL_SPEED: 1.0 / (2.0 * robot.max_wheel_speed),
        K.F_INV_SPEED: 1.0 / robot.max_wheel_speed,
        K.F_INV_SPIN: 1.0 / robot.max_angular_speed,
        K.F_RS_POSITION: pos,
        K.F_RS_VELOCITY: vel,
        K.F_RS_SPIN: ang,
        K.F_START_X: START_REGION[0],
        K.F_START_Y: START_REGION[1],
        K.F_START_GAP: MIN_START_GAP,
    }
    for index, value in values.items():
        fp[index] = value
    for role, name in enumerate(ROLES):
        fp[K.F_CHASER_SPEED + role] = ROLE_SPEED[name]
    for robot_index in range(N_ROBOTS):
        x, y, h = FIXED_LAYOUT[robot_index % len(FIXED_LAYOUT)]
        sign = team_sign(robot_index)  # yellow's frame is the world turned by pi
        fp[K.F_FIXED + 3 * robot_index : K.F_FIXED + 3 * robot_index + 3] = (sign * x, sign * y,
                                                                            h if sign > 0 else h + math.pi)  # fmt: skip
    ip = np.zeros(K.N_INT_PARAMETERS, dtype=np.int64)
    ip[K.I_SUBSTEPS] = cfg.substeps
    ip[K.I_CONTACT_ITERATIONS] = cfg.contact_iterations
    ip[K.I_MAX_CYCLES] = cfg.max_cycles
    ip[K.I_RSOCCER_OBS] = cfg.obs == "rsoccer"
    ip[K.I_AUTORESET] = autoreset
    obs_size = RSOCCER_SIZE if cfg.obs == "rsoccer" else EGO.size
    ip[K.I_OBS_SIZE] = obs_size
    ip[K.I_REWARD_COLUMN] = obs_size * (2 if autoreset else 1)
    agents = [ROBOT_NAMES.index(name) for name in cfg.controlled]
    ip[K.I_NUM_AGENTS] = len(agents)
    for a, robot_index in enumerate(agents):
        ip[K.I_AGENTS + a] = robot_index
    for robot_index in agents:
        ip[K.I_CONTROLLED + robot_index] = 1
    return fp, ip


class VSSSSimulation:
    """``num_worlds`` VSSS worlds with the learning robots of ``cfg.controlled``.

    ``autoreset``: a world whose episode ends starts the next one in the same step (the
    batched API); otherwise it stays as it ended (the PettingZoo API resets by hand).
    ``num_threads``: CPU threads that share the worlds of a step (1: the serial kernel).
    ``device``: ``"cpu"`` (NumPy arrays) or a CUDA device (torch tensors on it, the kernels of
    :mod:`.cuda`).
    """

    def __init__(self, cfg: VSSSConfig, num_worlds: int, *, autoreset: bool = False, num_threads: int = 1,
                 device: Any = "cpu"):  # fmt: skip
        if isinstance(num_worlds, bool) or not isinstance(num_worlds, int) or num_worlds < 1:
            raise ValueError(f"num_worlds must be a positive integer, got {num_worlds!r}")
        self.cfg = cfg
        self.num_worlds = num_worlds
        self.num_threads = check_num_threads(num_threads)
        self.autoreset = autoreset
        self.device = device
        self._gpu = None
        if str(device) != "cpu":
            from . import cuda

            self._gpu = cuda
        fp, ip = kernel_parameters(cfg, autoreset)
        self.num_agents = int(ip[K.I_NUM_AGENTS])
        self.observation_size = int(ip[K.I_OBS_SIZE])
        self.team_sign = [team_sign(int(i)) for i in ip[K.I_AGENTS : K.I_AGENTS + self.num_agents]]  # +1 blue
        self._host_fp = fp
        b = num_worlds
        robots = np.zeros((b, N_ROBOTS, len(ROBOT_FIELDS)))
        robots[..., ROBOT_FIELDS.index("hc")] = 1.0
        world = np.zeros((b, len(K.WORLD_FIELDS)))
        world[:, K.DIFFICULTY] = world[:, K.NEXT_DIFFICULTY] = cfg.difficulty
        arrays = {
            "fp": fp,
            "ip": ip,
            "robots": robots,
            "ball": np.zeros((b, len(BALL_FIELDS))),
            "world": world,
            "steps": np.zeros(b, dtype=np.int64),  # integer: exact at any max_cycles
            "returns": np.zeros((b, self.num_agents), dtype=np.float32),
            "rng": new_rng_state(b),
            "scratch": np.zeros((b, N_ROBOTS, K.SCRATCH_FIELDS)),
            "_all_worlds": np.arange(b, dtype=np.int64),
        }
        for name, values in arrays.items():
            setattr(self, name, self._device_array(values))
        self.state = VSSSState(self)
        self._out_columns = int(ip[K.I_REWARD_COLUMN]) + K.N_OUTPUT_COLUMNS

    # -- episodes ---------------------------------------------------------------------------
    def seed(self, seed: int | None, first_world: int = 0) -> int:
        """Seed the worlds' generators as worlds ``first_world, first_world + 1, ...`` of a batch
        seeded ``seed`` (``None``: a seed from the operating system). Returns the seed used."""
        seed = random_seed() if seed is None else seed
        self._assign(self.rng, seeded_state(seed, self.num_worlds, first_world))
        return seed

    def set_next_difficulty(self, difficulty: Any) -> None:
        """Difficulty the next episode of every world starts with (a number or ``(B,)``)."""
        self._assign(self.world[:, K.NEXT_DIFFICULTY], difficulty)

    @property
    def next_difficulty(self) -> Any:
        return self.world[:, K.NEXT_DIFFICULTY]

    def reset(self, worlds: np.ndarray | None = None) -> Any:
        """Start new episodes in ``worlds`` (an index array; ``None`` for all) at their next
        difficulty. Returns the observations of every world, ``(B, A, D)`` float32."""
        if worlds is None:
            worlds = self._all_worlds
        else:
            worlds = self._device_array(np.ascontiguousarray(worlds, dtype=np.int64))
        obs = self._observation_array()
        n = int(worlds.shape[0])
        if n < self.num_worlds:
            self._observe_into(obs)
        args = (self.robots, self.ball, self.world, self.steps, self.returns, self.rng, self.scratch, self.fp, self.ip,
                worlds, obs)  # fmt: skip
        if self._gpu is not None:
            self._gpu.launch_reset(n, *args)
        else:
            run_over_worlds(K.reset_range, K.reset_parallel, self.num_threads, n, *args)
        return obs

    def step(self, actions: Any) -> StepResult:
        """Advance every world one control step; ``actions`` ``(B, A, 2)`` are wheel fractions,
        checked and clipped to [-1, 1] (float32, C-contiguous, on the simulation's device)."""
        return StepResult.of(*self.step_arrays(actions), self.observation_size, self.autoreset)

    def step_arrays(self, actions: Any) -> tuple[Any, Any, Any]:
        """:meth:`step` returning the kernel's own arrays ``(out, flags, lengths)`` (see
        :mod:`.kernels`; :class:`StepResult` names their parts)."""
        b = self.num_worlds
        out = self._empty((b, self.num_agents, self._out_columns), np.float32)
        flags = self._empty((b, 2), np.bool_)
        lengths = self._empty((b,), np.int64)
        args = (self.robots, self.ball, self.world, self.steps, self.returns, self.rng, self.scratch, self.fp, self.ip,
                actions, out, flags, lengths)  # fmt: skip
        if self._gpu is not None:
            self._gpu.launch_step(b, *args)
        else:
            run_over_worlds(K.step_range, K.step_parallel, self.num_threads, b, *args)
        return out, flags, lengths

    def ball_potential(self, x: float, y: float) -> float:
        """rSoccer's ball potential of a ball at ``(x, y)`` in blue's frame (:func:`.kernels.ball_potential`)."""
        return K.ball_potential(float(x), float(y), self._host_fp)

    # -- views ------------------------------------------------------------------------------
    def observe(self) -> Any:
        """Observations of the learning robots in the current state, ``(B, A, D)`` float32."""
        obs = self._observation_array()
        self._observe_into(obs)
        return obs

    def global_state(self) -> Any:
        """World-frame state for centralised critics, ``(B, 47)`` float32."""
        out = self._empty((self.num_worlds, 1, K.STATE_SIZE), np.float32)
        args = (self.robots, self.ball, self.steps, self.fp, self.ip, out)
        if self._gpu is not None:
            self._gpu.launch_global_state(self.num_worlds, *args)
        else:
            K.global_state_all(*args)
        return out[:, 0]

    # -- arrays on the simulation's device ----------------------------------------------------
    def _observe_into(self, obs: Any) -> None:
        args = (self.robots, self.ball, self.fp, self.ip, obs)
        if self._gpu is not None:
            self._gpu.launch_observe(self.num_worlds, *args)
        else:
            K.observe_all(*args)

    def _observation_array(self) -> Any:
        return self._empty((self.num_worlds, self.num_agents, self.observation_size), np.float32)

    def _empty(self, shape: tuple[int, ...], dtype: Any) -> Any:
        if self._gpu is not None:
            return self._gpu.empty(shape, dtype, self.device)
        return np.empty(shape, dtype=dtype)

    def _device_array(self, values: np.ndarray) -> Any:
        return values if self._gpu is None else self._gpu.to_device(values, self.device)

    def _assign(self, target: Any, values: Any) -> None:
        """Write NumPy values (or a number) into an array of the simulation's device."""
        if isinstance(target, np.ndarray):
            target[...] = values
        else:
            import torch

            target.copy_(torch.as_tensor(np.asarray(values), dtype=target.dtype).expand(target.shape))

    # the world arrays, by name (saving and restoring, see BatchedEnvBase.state_dict)
    ARRAYS = ("robots", "ball", "world", "steps", "returns", "rng")
