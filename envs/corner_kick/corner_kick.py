"""
# Corner kick

(The full documentation, with measured figures, is filled in below by the version history.)
"""

from __future__ import annotations

import math
from dataclasses import fields
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv
from pettingzoo.utils.conversions import parallel_to_aec_wrapper
from pettingzoo.utils.wrappers import OrderEnforcingWrapper

from ..core.backend import scalar_ops
from ..core.league import FREE_KICK_DISTANCE
from ..core.validation import check_choice, named_actions
from .config import AGENTS, CornerKickConfig
from .controllers import CrosserSkill, KickerSkill
from .observations import OBS_BOUND, global_state, obs_size, observe
from .opponents import GOALKEEPER_START, ZONES, OpponentTeam
from .simulation import Command, CornerKickSimulation

__all__ = [
    "CornerKickParallelEnv",
    "parallel_env",
    "raw_env",
    "env",
    "make_config",
    "macro_targets",
    "continuous_command",
    "RENDER_FPS",
]

RENDER_FPS = 50  # one frame per 20 ms cycle
_RENDER_MODES = (None, "human", "rgb_array")
ARGUMENTS = tuple(f.name for f in fields(CornerKickConfig))
ACTION_SIZE = {"macro": {"crosser": 2, "kicker": 5}, "continuous": {"crosser": 5, "kicker": 5}}
KICK_ANGLE = math.pi / 4  # continuous mode: kick directions within 45 degrees of the heading


def make_config(**kwargs: Any) -> CornerKickConfig:
    """Validated :class:`CornerKickConfig`; ``TypeError`` naming any unknown keyword."""
    unknown = [k for k in kwargs if k not in ARGUMENTS]
    if unknown:
        raise TypeError(f"unknown argument(s) {unknown} for corner_kick_v0; valid arguments are {list(ARGUMENTS)}")
    return CornerKickConfig(**kwargs)


def macro_targets(cfg: CornerKickConfig, agent: str, action: np.ndarray, kicker_start_x: float) -> dict[str, Any]:
    """Where a macro action sends its agent and the ball (canonical frame)."""
    reg = cfg.regions
    if agent == "crosser":
        return {"cross_target": reg.cross(kicker_start_x).map(float(action[0]), float(action[1]))}
    return {
        "run_point": reg.run.map(float(action[0]), float(action[1])),
        "orientation": math.pi * float(action[2]),
        ("kick_target" if cfg.finish == "kick" else "tap_target"): reg.kick.map(float(action[3]), float(action[4])),
    }


def continuous_command(cfg: CornerKickConfig, agent: str, heading: float, action: np.ndarray) -> Command:
    """A continuous-mode action as a :class:`Command`: forward, side, turn, kick direction, kick power."""
    spec = cfg.player
    a0, a1, a2, a3, a4 = (float(v) for v in action)
    forward = a0 * (spec.run_speed if a0 >= 0 else spec.back_speed)
    kick = None
    if a4 > 0:
        kick_spec = cfg.cross_kick if agent == "crosser" else cfg.shot
        kick = (heading + a3 * KICK_ANGLE, a4 * kick_spec.max_distance - kick_spec.overshoot, kick_spec)
    return Command(forward, a1 * spec.side_speed, a2 * spec.turn_rate, kick)


def sample_starts(cfg: CornerKickConfig, rng: np.random.Generator) -> dict[str, tuple[float, float, float]]:
    """Start positions and headings (canonical frame) for an episode."""
    reg, (bx, by) = cfg.regions, cfg.corner
    u = rng.random(8)
    cx = bx + reg.crosser_start_dx[0] + u[0] * (reg.crosser_start_dx[1] - reg.crosser_start_dx[0])
    cy = by + reg.crosser_start_dy[0] + u[1] * (reg.crosser_start_dy[1] - reg.crosser_start_dy[0])
    cy = min(cy, cfg.pitch.half_width - 0.3)
    kx, ky = reg.kicker_start.map(2 * u[2] - 1, 2 * u[3] - 1)
    starts = {
        "crosser": (cx, cy, math.atan2(by - cy, bx - cx)),
        "kicker": (kx, ky, math.atan2(by - ky, bx - kx)),
    }
    if cfg.goalkeeper:
        gx, gy = GOALKEEPER_START
        starts["goalkeeper"] = (gx, gy + 0.4 * (u[4] - 0.5), math.pi)
    for i in range(cfg.n_defenders):
        j = rng.random(2) - 0.5
        if i == 0:  # the marker starts goal-side of the kicker
            gx, gy = cfg.pitch.half_length - kx, -ky
            d = math.hypot(gx, gy) or 1.0
            x, y = kx + 0.8 * gx / d, ky + 0.8 * gy / d
        else:
            x, y = ZONES[i - 1][0] + 0.6 * j[0], ZONES[i - 1][1] + 0.6 * j[1]
        if math.hypot(x - bx, y - by) < FREE_KICK_DISTANCE + 0.5:  # the league's set-play clearance
            raise AssertionError("defender start inside the set-play clearance")  # pragma: no cover
        starts[f"defender_{i}"] = (x, y, math.atan2(by - y, bx - x))
    return starts


class CornerKickParallelEnv(ParallelEnv):
    """The two-agent corner kick (PettingZoo Parallel API); see the module docs."""

    metadata = {
        "name": "corner_kick_v0",
        "render_modes": ["human", "rgb_array"],
        "render_fps": RENDER_FPS,
        "is_parallelizable": True,
    }

    def __init__(self, render_mode: str | None = None, **kwargs: Any):
        check_choice("render_mode", render_mode, _RENDER_MODES)
        self.config = cfg = make_config(**kwargs)
        self.render_mode = render_mode
        self._sim = CornerKickSimulation(cfg)
        self._rng: np.random.Generator | None = None
        self.possible_agents = list(AGENTS)
        self.agents: list[str] = []
        box = spaces.Box(-OBS_BOUND, OBS_BOUND, (obs_size(cfg),), np.float32)
        self.observation_spaces = dict.fromkeys(AGENTS, box)
        self.action_spaces = {
            a: spaces.Box(-1.0, 1.0, (ACTION_SIZE[cfg.mode][a],), np.float32) for a in self.possible_agents
        }
        self.state_space = box
        self._side = 1
        self._team: OpponentTeam | None = None
        self._potential = (0.0, 0.0)
        self._renderer = None
        self._window = None
        self._ops = scalar_ops()

    # -- PettingZoo API -----------------------------------------------------------------------
    def observation_space(self, agent: str) -> spaces.Box:
        return self.observation_spaces[agent]

    def action_space(self, agent: str) -> spaces.Box:
        return self.action_spaces[agent]

    def reset(self, seed: int | None = None, options: dict | None = None):
        if options:
            unknown = [k for k in options if k != "side"]
            if unknown:  # PettingZoo's API test passes arbitrary options: warn, do not fail
                gymnasium.logger.warn(f"corner_kick_v0 ignores reset options {unknown}; its only option is 'side'")
        if seed is not None or self._rng is None:
            self._rng = np.random.Generator(np.random.PCG64(seed))
        cfg, rng = self.config, self._rng
        side = options.get("side", cfg.side) if options else cfg.side
        check_choice("side", side, (None, 1, -1))
        self._side = int(side) if side is not None else (1 if rng.random() < 0.5 else -1)
        self._sim.reset(rng, sample_starts(cfg, rng))
        self._team = OpponentTeam(self._sim, cfg.difficulty)
        self._potential = self._potentials()
        self.agents = list(self.possible_agents)
        obs = observe(self._sim)
        infos = {a: {"side": self._side, "mode": cfg.mode} for a in self.agents}
        if self.render_mode == "human":
            self.render()
        return dict(zip(self.agents, obs)), infos

    def step(self, actions: dict[str, Any]):
        if not self.agents:
            raise RuntimeError("step() called on a finished episode (or before reset()); call reset() first")
        cfg, sim = self.config, self._sim
        act = named_actions(actions, self.agents, {a: self.action_spaces[a].shape for a in self.agents})
        if cfg.mode == "macro":
            targets = self._run_macro(act)
        else:
            targets = {}
            commands = [continuous_command(cfg, a, p.h, act[a]) for a, p in zip(AGENTS, sim.players[:2])]
            sim.cycle(commands + self._team.commands())
        done = sim.done
        rewards = dict.fromkeys(AGENTS, 0.0)
        if cfg.shaping:
            new = self._potentials()
            rewards = {a: cfg.shaping * (n - o) for a, n, o in zip(AGENTS, new, self._potential)}
            self._potential = new
        infos: dict[str, dict[str, Any]] = {a: {"side": self._side, "mode": cfg.mode} for a in AGENTS}
        if done:
            terms = self._final_rewards()
            for a in AGENTS:
                rewards[a] += sum(terms[a].values())
            summary = self._summary()
            for a in AGENTS:
                infos[a].update(summary)
                infos[a]["reward_terms"] = terms[a]
                if a in targets:
                    infos[a]["action"] = targets[a]
        obs = dict(zip(AGENTS, observe(sim)))
        truncated = done and sim.referee.outcome == "timeout"
        terminations = dict.fromkeys(AGENTS, done and not truncated)
        truncations = dict.fromkeys(AGENTS, truncated)
        if done:
            self.agents = []
        if self.render_mode == "human":
            self.render()
        return obs, rewards, terminations, truncations, infos

    def state(self) -> np.ndarray:
        return global_state(self._sim)

    # -- internals ------------------------------------------------------------------------------
    def _run_macro(self, act: dict[str, np.ndarray]) -> dict[str, dict[str, Any]]:
        cfg, sim = self.config, self._sim
        kicker_x = sim.kicker_start[0]
        targets = {a: macro_targets(cfg, a, act[a], kicker_x) for a in AGENTS}
        crosser = CrosserSkill(sim, targets["crosser"]["cross_target"])
        kt = targets["kicker"]
        kicker = KickerSkill(sim, kt["run_point"], kt["orientation"], kt.get("kick_target", kt.get("tap_target")),
                             cfg.finish)  # fmt: skip
        team = self._team
        c, k = sim.crosser, sim.kicker
        while not sim.done:
            sim.cycle([crosser.command(c), kicker.command(k), *team.commands()])
        return targets

    def _potentials(self) -> tuple[float, float]:
        sim = self._sim
        s, k = sim.ball, sim.kicker
        ref = sim.referee
        if ref.cross_end is not None:
            crosser = -ref.cross_end["distance_to_kicker"]
        else:
            crosser = -math.hypot(s[0] - k.x, s[1] - k.y)
        kicker = -math.hypot(s[0] - self.config.pitch.half_length, s[1])
        return crosser / 10.0, kicker / 10.0

    def _final_rewards(self) -> dict[str, dict[str, float]]:
        ref, K = self._sim.referee, self.config.post_reward
        # the seed's goalLine rewards the kicker's ball crossing the line, not a cross that went out
        goal_line = 1.0 if ref.crossed_goal_line and (ref.kicker_acted or ref.outcome == "goal") else 0.0
        posts = K if ref.outcome == "goal" else -K
        return {
            "crosser": {"cross_distance": -ref.cross_end["distance_to_kicker"]},
            "kicker": {"goal_line": goal_line, "posts": posts},
        }

    def _summary(self) -> dict[str, Any]:
        sim = self._sim
        ref = sim.referee
        s = sim.ball
        return {
            "outcome": ref.outcome,
            "time": round(sim.t, 4),
            "cross": dict(ref.cross_end) if ref.cross_end else None,
            "ball": {
                "final": (s[0], s[1], s[2]),
                "max_height": ref.max_height,
                "path_length": ref.path_length,
                "goal_line_crossing": ref.goal_line_crossing,
                "last_touch": ref.last_touch,
            },
            "kicks": [dict(k) for k in ref.kicks],
            "events": [dict(e) for e in ref.events],
            "falls": {p.name: p.falls for p in sim.players if p.falls},
        }

    # -- rendering ------------------------------------------------------------------------------
    def render(self):
        if self.render_mode is None:
            gymnasium.logger.warn("render() called without a render_mode; pass render_mode='rgb_array' or 'human'")
            return None
        if self._renderer is None:
            from .rendering import CornerRenderer

            self._renderer = CornerRenderer(self.config)
        frame = self._renderer.frame(self._sim, self._side)
        if self.render_mode == "rgb_array":
            return frame
        if self._window is None:
            from ..core.render import Window

            self._window = Window("SoccerZoo corner_kick_v0", RENDER_FPS)
        self._window.show(frame)
        return None

    def close(self) -> None:
        if self._window is not None:
            self._window.close()
            self._window = None
        self._sim.close()


def parallel_env(**kwargs: Any) -> CornerKickParallelEnv:
    """The PettingZoo Parallel environment (see the module docs for the arguments)."""
    return CornerKickParallelEnv(**kwargs)


def raw_env(**kwargs: Any):
    """The AEC environment without the order-enforcing wrapper."""
    return parallel_to_aec_wrapper(parallel_env(**kwargs))


def env(**kwargs: Any):
    """The AEC environment (PettingZoo's conversion of the Parallel one)."""
    return OrderEnforcingWrapper(raw_env(**kwargs))
