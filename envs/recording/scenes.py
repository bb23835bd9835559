"""What each environment looks like in a recording: one small scene class per environment.

A scene reads the environment's simulation (through its read-only ``simulation`` property),
turns it into the recording's entities (see the package docs for the paths) and logs them
through an :class:`~.recorder.EpisodeLog`. Scenes only read: they never step the simulation,
write into it or draw random numbers, so a recorded episode is the episode it would have been.

* :class:`VSSSScene`: ``vsss_v0`` (a ParallelEnv, or one world of the batched env). One frame
  per 25 ms control step.
* :class:`FullMatchScene`: ``full_match_v0`` with per-player control, the set-play selection
  environment, or one world of the batched env. One frame per 20 ms cycle: where a step spans
  several cycles (set-play selection, ``cycles_per_step > 1``) the scene samples every cycle
  through the simulation's ``intent_hooks``.
* :class:`CornerKickScene`: ``corner_kick_v0`` in both modes. One frame per 20 ms cycle (the
  macro mode's single step is the whole set play), through the simulation's ``cycle_hooks``.

Everything is drawn in the world frame, as ``render()`` draws it: the full match's teams
change ends at half time, the corner kick is mirrored onto the side it is taken from.
"""

from __future__ import annotations

import abc
import json
import math
from collections import deque
from collections.abc import Callable, Mapping
from dataclasses import asdict
from typing import Any

import numpy as np

from ..engine.geometry import Pitch
from .recorder import BodySpec, EpisodeLog, RecordingConfig

__all__ = ["Scene", "VSSSScene", "FullMatchScene", "CornerKickScene", "scene_for", "pitch_strips", "ENTITIES"]

# the recording's entity paths (the package docs describe them)
ENTITIES = {
    "pitch": "field/pitch",
    "goals": "field/goals",
    "players": "field/players",
    "ball": "field/ball",
    "trail": "field/ball_trail",
    "targets": "field/targets",
    "rewards": "rewards",
    "terms": "reward_terms",
    "markers": "markers",
    "events": "events",
    "status": "match/status",
    "info": "match/info",
    "attack": "match/attack_direction",
}
LINE_COLOUR = (235, 235, 235)
GOAL_COLOUR = (255, 255, 255)
EVENT_LEVEL = {"goal": "WARN", "game_over": "WARN", "half_time": "WARN"}


def _np(a: Any) -> np.ndarray:
    """NumPy values of an array or a torch tensor (any device)."""
    return a if isinstance(a, np.ndarray) else a.detach().cpu().numpy()


def pitch_strips(pitch: Pitch) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """The pitch's lines on the ground and its goals, as line strips ``(k, 3)``: ``(lines, goals)``.

    Lines: the touch and goal lines (the walls, corner triangles included, of a walled arena),
    the halfway line, the centre circle, the penalty areas and the goal boxes' outlines. Goals:
    posts, crossbar and the net's frame where the goals have a height.
    """
    hl, hw, hg, d = pitch.half_length, pitch.half_width, pitch.half_goal, pitch.goal_depth
    outline = pitch.wall_outline() if pitch.walled else [(-hl, -hw), (hl, -hw), (hl, hw), (-hl, hw)]
    flat = [list(outline) + [outline[0]], [(0.0, -hw), (0.0, hw)]]
    angle = np.linspace(0.0, 2 * np.pi, 65)
    flat.append(list(zip(pitch.centre_radius * np.cos(angle), pitch.centre_radius * np.sin(angle))))
    pw = pitch.penalty_width / 2
    for s in (1.0, -1.0):
        px = s * (hl - pitch.penalty_depth)
        flat.append([(s * hl, pw), (px, pw), (px, -pw), (s * hl, -pw)])
        flat.append([(s * hl, hg), (s * (hl + d), hg), (s * (hl + d), -hg), (s * hl, -hg)])
    lines = [np.array([(x, y, 0.0) for x, y in strip], dtype=np.float32) for strip in flat]
    goals = []
    h = pitch.goal_height
    if h > 0:
        for s in (1.0, -1.0):
            x0, x1 = s * hl, s * (hl + d)
            goals.append(np.array([(x0, -hg, 0), (x0, -hg, h), (x0, hg, h), (x0, hg, 0)], dtype=np.float32))
            goals.append(np.array([(x0, -hg, h), (x1, -hg, h), (x1, hg, h), (x0, hg, h)], dtype=np.float32))
            goals.append(np.array([(x1, -hg, 0), (x1, -hg, h)], dtype=np.float32))
            goals.append(np.array([(x1, hg, 0), (x1, hg, h)], dtype=np.float32))
    return lines, goals


class Scene(abc.ABC):
    """Base of the scenes: the pitch, bodies, ball and trail, rewards, events and status.

    Subclasses set :attr:`env_name`, :attr:`pitch`, :attr:`ball_radius`, :attr:`teams` and
    implement :meth:`_snapshot` (and where they have more to show, the step methods).
    """

    env_name = ""
    pitch: Pitch
    ball_radius: float
    step_seconds: float  # simulated seconds per environment step (a batched world's clock)
    teams: dict[str, BodySpec]

    def __init__(self, env: Any, world: int, config: RecordingConfig):
        self.env, self.world, self.config = env, world, config
        self.log: EpisodeLog | None = None
        self._last_t = -math.inf
        self._trail: deque[np.ndarray] = deque()
        self._next_trail = 0.0
        self._last_values: dict[str, tuple[float, float]] = {}
        self._status: str | None = None
        self._attack: float | None = None
        self._styled: set[str] = set()

    # -- the wrapper's calls --------------------------------------------------------------------
    def start(self, log: EpisodeLog, infos: Mapping[str, Any]) -> None:
        """:meth:`open` and :meth:`begin` at once (an episode that has been reset already)."""
        self.open(log)
        self.begin(infos)

    def open(self, log: EpisodeLog) -> None:
        """A new episode is about to be reset: log the static scene. Frames the simulation's
        hooks draw during the reset (set-play selection runs to its first decision there) go to ``log``."""
        self.log = log
        self._last_t = -math.inf
        self._trail.clear()
        self._next_trail = 0.0
        self._last_values.clear()
        self._status, self._attack = None, None
        self._styled.clear()
        info = {"env": self.env_name, "pitch": asdict(self.pitch), "world": self.world}
        rr = log.rerun
        log.static(ENTITIES["info"], rr.TextDocument(json.dumps(info)))
        log.static("field", rr.ViewCoordinates.RIGHT_HAND_Z_UP)  # the 3-D view's up is +z
        lines, goals = pitch_strips(self.pitch)
        log.static(ENTITIES["pitch"], rr.LineStrips3D(lines, colors=LINE_COLOUR, radii=self._line_radius()))
        if goals:
            log.static(ENTITIES["goals"], rr.LineStrips3D(goals, colors=GOAL_COLOUR, radii=self.pitch.post_radius))
        log.static(ENTITIES["attack"], rr.SeriesLines(names="home team attacks +x (1) or -x (-1)",
                                                      interpolation_mode="StepAfter"))  # fmt: skip
        for team, spec in self.teams.items():
            log.add_bodies(f"{ENTITIES['players']}/{team}", spec)
        self._open()

    def begin(self, infos: Mapping[str, Any]) -> None:
        """The episode has been reset (``infos`` are the reset's): log the frame it starts from."""
        self._begin(infos)
        self.frame(force=True)

    def before_step(self, actions: Mapping[str, Any]) -> None:  # noqa: B027 (a hook: a scene overrides it if it needs it)
        """Called with the actions just before the environment steps."""

    def after_step(self, rewards: Mapping[str, float], terms: Mapping[str, Mapping[str, float]],
                   events: list[str], done: bool) -> None:  # fmt: skip
        """The step's rewards, reward terms (per agent) and rule events; logs the frame it ended on."""
        self.frame(force=done)
        t = self.time()
        self._rewards(t, rewards, terms)
        for event in events:
            self.event(t, event)
        if done:
            self.finish(t)

    def finish(self, t: float) -> None:
        """The episode is over: carry every series on to its end."""
        for entity, (value, last) in list(self._last_values.items()):
            if last < t:
                self._series(entity, t, value, force=True)

    def finish_unseen(self, rewards: Mapping[str, float], terms: Mapping[str, Mapping[str, float]],
                      events: list[str]) -> None:  # fmt: skip
        """The episode ended in a step whose final state is gone (a batched world restarts in the
        same step): its rewards and events go one step after the last frame."""
        t = self._last_t + self.step_seconds
        self._rewards(t, rewards, terms)
        for event in events:
            self.event(t, event)
        self.finish(t)

    def end(self) -> None:
        """The episode's log is closed: hooks draw nothing until the next :meth:`open`."""
        self.log = None

    def detach(self) -> None:  # noqa: B027 (a hook: a scene overrides it if it needs it)
        """Remove any hook the scene put into the simulation."""

    def parallel_step_data(self, infos: Mapping[str, Any]) -> tuple[dict[str, dict[str, float]], list[str]]:
        """Reward terms per agent and the rule events of a ParallelEnv step, from its infos."""
        terms = {a: dict(i.get("reward_terms", {})) for a, i in infos.items() if isinstance(i, Mapping)}
        return terms, []

    def batched_step_data(self, agents: list[str], info: Mapping[str, Any]) -> tuple[dict, list[str]]:
        """Reward terms per agent and the rule events of world ``world`` of a batched step."""
        w = self.world
        terms = {a: {k: float(v[w, i]) for k, v in info.get("reward_terms", {}).items()} for i, a in enumerate(agents)}
        return terms, []

    # -- frames ---------------------------------------------------------------------------------
    @abc.abstractmethod
    def time(self) -> float:
        """Simulated seconds since the episode started."""

    frame_seconds = 0.0  # at least this long between two frames (0: every call draws one)

    def frame(self, force: bool = False) -> None:
        """Log the current state: once per simulated time (a second call at the same time is
        skipped), and at most every :attr:`frame_seconds` unless ``force`` (the last frame)."""
        t = self.time()
        if t <= self._last_t + 1e-9 or (not force and t < self._last_t + self.frame_seconds - 1e-9):
            return
        self._last_t = t
        log = self.log
        bodies, ball = self._snapshot()
        for team, (x, y, yaw, lying) in bodies.items():
            log.bodies(f"{ENTITIES['players']}/{team}", t, x, y, yaw, lying)
        log.point(ENTITIES["ball"], t, ball, radius=self.ball_radius)
        cfg = self.config
        if cfg.trail_seconds > 0 and t >= self._next_trail - 1e-9:
            self._next_trail = t + cfg.trail_every
            self._trail.append(np.asarray(ball, dtype=np.float32))
            while len(self._trail) > round(cfg.trail_seconds / cfg.trail_every) + 1:
                self._trail.popleft()
            if len(self._trail) > 1:
                log.strip(ENTITIES["trail"], t, np.stack(self._trail))
        self._extras(t)

    @abc.abstractmethod
    def _snapshot(self) -> tuple[dict[str, tuple], np.ndarray]:
        """``({team: (x, y, yaw, lying)}, ball (3,))`` of the current state, world frame."""

    def _open(self) -> None:  # noqa: B027 (a hook: a scene overrides it if it needs it)
        """Per-episode set-up before the reset."""

    def _begin(self, infos: Mapping[str, Any]) -> None:  # noqa: B027 (a hook: a scene overrides it if it needs it)
        """Per-episode set-up from the reset infos."""

    def _extras(self, t: float) -> None:  # noqa: B027 (a hook: a scene overrides it if it needs it)
        """Per-frame extras: status, attack direction, events from the state."""

    # -- helpers --------------------------------------------------------------------------------
    def _line_radius(self) -> float:
        return 0.003 if self.pitch.walled else 0.04

    def _rewards(self, t: float, rewards: Mapping[str, float], terms: Mapping[str, Mapping[str, float]]) -> None:
        for agent, value in rewards.items():
            self._series(f"{ENTITIES['rewards']}/{agent}", t, float(value))
        for agent, parts in terms.items():
            for term, value in parts.items():
                self._series(f"{ENTITIES['terms']}/{agent}/{term}", t, float(value))

    def _series(self, entity: str, t: float, value: float, force: bool = False) -> None:
        """A step series logged where its value changes (and at the end): exact with step lines."""
        last = self._last_values.get(entity)
        if last is None:
            self.log.add_series(entity, entity.rsplit("/", 1)[-1])
        if force or last is None or last[0] != value:
            self.log.scalar(entity, t, value)
            self._last_values[entity] = (value, t)

    def event(self, t: float, name: str, detail: str = "") -> None:
        """A rule event: a line of the event log and a marker on its own row of the rule-events plot."""
        log = self.log
        entity = f"{ENTITIES['markers']}/{name}"
        if entity not in self._styled:
            self._styled.add(entity)
            log.add_series(entity, name, points=True)
        log.scalar(entity, t, float(_event_row(name)))
        log.text(ENTITIES["events"], t, f"{name}{': ' + detail if detail else ''}", EVENT_LEVEL.get(name, "INFO"))

    def status(self, t: float, text: str) -> None:
        if text != self._status:
            self._status = text
            self.log.document(ENTITIES["status"], t, text)

    def attack(self, t: float, direction: float) -> None:
        if direction != self._attack:
            self._attack = direction
            self.log.scalar(ENTITIES["attack"], t, direction)


_EVENT_ROWS: dict[str, int] = {}


def _event_row(name: str) -> int:
    """A fixed row per event name in the rule-events plot (the full match's events first)."""
    if not _EVENT_ROWS:
        from ..full_match.state import EVENTS

        for i, e in enumerate(EVENTS):
            _EVENT_ROWS[e] = i
    return _EVENT_ROWS.setdefault(name, len(_EVENT_ROWS))


def _team_colours(n: int, colour: tuple[int, int, int], first: tuple[int, int, int] | None = None) -> np.ndarray:
    colours = np.tile(np.asarray(colour, dtype=np.uint8), (n, 1))
    if first is not None and n:
        colours[0] = first
    return colours


# -- VSSS ------------------------------------------------------------------------------------------
class VSSSScene(Scene):
    """``vsss_v0``: six cube robots (blue attacks +x), the golf ball on the floor."""

    env_name = "vsss_v0"

    def __init__(self, env: Any, world: int, config: RecordingConfig):
        super().__init__(env, world, config)
        from ..vsss.config import ROBOT_NAMES

        cfg = env.config
        self.cfg = cfg
        self.pitch, self.ball_radius, self.step_seconds = cfg.pitch, cfg.ball.radius, cfg.control_dt
        r = cfg.robot.radius
        half = np.full((3, 3), r, dtype=np.float32)
        self.teams = {
            team: BodySpec(half, _team_colours(3, colour), tuple(ROBOT_NAMES[3 * k : 3 * k + 3]), 2.2 * r)
            for k, (team, colour) in enumerate((("blue", (40, 110, 255)), ("yellow", (245, 215, 40))))
        }
        self._signs = {name: (1.0 if name.startswith("blue") else -1.0) for name in ROBOT_NAMES}

    def time(self) -> float:
        return float(_np(self.env.simulation.state.steps)[self.world]) * self.step_seconds

    def _snapshot(self) -> tuple[dict[str, tuple], np.ndarray]:
        s, w = self.env.simulation.state, self.world
        rx, ry, hc, hs = (_np(a)[:, w] for a in (s.rx, s.ry, s.hc, s.hs))
        yaw = np.arctan2(hs, hc)
        flat = np.zeros(3, dtype=np.float32)
        ball = np.array([float(_np(s.bx)[w]), float(_np(s.by)[w]), self.ball_radius], dtype=np.float32)
        return {"blue": (rx[:3], ry[:3], yaw[:3], flat), "yellow": (rx[3:], ry[3:], yaw[3:], flat)}, ball

    def _begin(self, infos: Mapping[str, Any]) -> None:
        self._difficulty = float(_np(self.env.simulation.state.difficulty)[self.world])

    def _extras(self, t: float) -> None:
        if t == 0.0:
            self.attack(t, 1.0)
            self.status(t, f"vsss_v0, difficulty {self._difficulty:g}, up to {self.cfg.max_cycles} steps")

    def parallel_step_data(self, infos: Mapping[str, Any]) -> tuple[dict[str, dict[str, float]], list[str]]:
        from ..vsss.rewards import TERMS

        terms = {a: {k: float(i[k]) for k in TERMS if k in i} for a, i in infos.items()}
        events = []
        for agent, info in infos.items():
            scored = float(info.get("scored", 0.0)) * self._signs[agent]  # + blue scored
            if scored:
                events = ["goal"]
                self._scorer = "blue" if scored > 0 else "yellow"
                break
        return terms, events

    def batched_step_data(self, agents: list[str], info: Mapping[str, Any]) -> tuple[dict, list[str]]:
        terms, _ = super().batched_step_data(agents, info)
        goal = float(info["goal"][self.world])
        if goal:
            self._scorer = "blue" if goal > 0 else "yellow"
            return terms, ["goal"]
        return terms, []

    def event(self, t: float, name: str, detail: str = "") -> None:
        if name == "goal" and not detail:
            detail = f"{self._scorer} scored"
            self.status(t, f"goal: {self._scorer} scored at {t:.3f} s")
        super().event(t, name, detail)


# -- full match ------------------------------------------------------------------------------------
class FullMatchScene(Scene):
    """``full_match_v0``: 22 humanoids (goalkeepers lighter), the 3-D ball, the referee."""

    env_name = "full_match_v0"

    def __init__(self, env: Any, world: int, config: RecordingConfig):
        super().__init__(env, world, config)
        from ..engine.league import CYCLE
        from ..full_match.config import TEAM_SIZE
        from ..full_match.full_match import MODE_NAMES
        from ..full_match.state import EVENTS

        cfg = env.config
        self.cfg, self._modes, self._event_names = cfg, MODE_NAMES, EVENTS
        self.cycle_seconds = CYCLE
        self.pitch, self.ball_radius = cfg.pitch, cfg.ball.radius
        self.setplay = hasattr(env, "num_clusters")
        self.step_seconds = CYCLE * cfg.cycles_per_step
        self.frame_seconds = CYCLE * config.match_frame_cycles
        p = cfg.player
        half = np.tile(np.array([p.depth / 2, p.width / 2, p.height / 2], dtype=np.float32), (TEAM_SIZE, 1))
        labels = [str(i) for i in range(TEAM_SIZE)]
        self.teams = {
            "left": BodySpec(half, _team_colours(TEAM_SIZE, (40, 110, 255), (120, 190, 255)),
                             tuple(f"L{n}" for n in labels), 0.45),
            "right": BodySpec(half, _team_colours(TEAM_SIZE, (230, 60, 50), (255, 160, 80)),
                              tuple(f"R{n}" for n in labels), 0.45),
        }  # fmt: skip
        self._n = TEAM_SIZE
        self._counts: dict[str, float] = {}
        self._hook: Callable[[Any], None] | None = None
        # a ParallelEnv step that spans several cycles is sampled every cycle, from inside the step
        if world == 0 and not hasattr(env, "num_envs") and (self.setplay or cfg.cycles_per_step > 1):
            self._hook = lambda sim: self.frame() if self.log is not None else None
            env.simulation.intent_hooks.append(self._hook)

    def detach(self) -> None:
        if self._hook is not None and self._hook in self.env.simulation.intent_hooks:
            self.env.simulation.intent_hooks.remove(self._hook)
        self._hook = None

    def time(self) -> float:
        return float(_np(self.env.simulation.state.cycles)[self.world]) * self.cycle_seconds

    def _snapshot(self) -> tuple[dict[str, tuple], np.ndarray]:
        s, w, n = self.env.simulation.state, self.world, self._n
        turn = -1.0 if float(_np(s.second_half)[w]) > 0 else 1.0
        x, y, h, down = (_np(a)[:, w] for a in (s.x, s.y, s.h, s.down))
        x, y = x * turn, y * turn
        if turn < 0:
            h = h + math.pi
        lying = (down > 0).astype(np.float32)
        ball = np.array([turn * float(_np(s.bx)[w]), turn * float(_np(s.by)[w]), float(_np(s.bz)[w])], np.float32)
        bodies = {"left": (x[:n], y[:n], h[:n], lying[:n]), "right": (x[n:], y[n:], h[n:], lying[n:])}
        return bodies, ball

    def _open(self) -> None:
        self._counts = {e: 0.0 for e in self._event_names}

    def _extras(self, t: float) -> None:
        s, w = self.env.simulation.state, self.world
        for e in self._event_names:
            count = float(_np(s.events[e])[w])
            if count > self._counts[e]:
                self._counts[e] = count
                self.event(t, e)
        second = float(_np(s.second_half)[w]) > 0
        self.attack(t, -1.0 if second else 1.0)
        mode = self._modes[int(_np(s.mode)[w])]
        left, right = int(_np(s.score_left)[w]), int(_np(s.score_right)[w])
        self.status(t, f"{mode}\nleft {left} : {right} right\n{'second' if second else 'first'} half"
                       f" (left attacks {'-x' if second else '+x'})")  # fmt: skip

    def event(self, t: float, name: str, detail: str = "") -> None:
        if not detail and name == "goal":
            s, w = self.env.simulation.state, self.world
            detail = f"left {int(_np(s.score_left)[w])} : {int(_np(s.score_right)[w])} right"
        super().event(t, name, detail)

    def parallel_step_data(self, infos: Mapping[str, Any]) -> tuple[dict[str, dict[str, float]], list[str]]:
        terms, _ = super().parallel_step_data(infos)  # rule events come from the state's counters
        if self.setplay:
            t = self.time()
            for agent, info in infos.items():
                for play in info.get("setplays", ()):
                    text = (f"{agent}: set play {play.get('name')!r} (cluster {play.get('cluster')}) "
                            f"{play.get('outcome')}, reward {play.get('reward', 0.0):.4g}")  # fmt: skip
                    self.log.text(ENTITIES["events"], t, text)
                decision = info.get("decision")
                if info.get("deciding") and decision is not None:
                    self.log.text(ENTITIES["events"], t, f"{agent} decides: {decision}")
        return terms, []

    def before_step(self, actions: Mapping[str, Any]) -> None:
        if self.setplay:
            t = self.time()
            for agent, action in actions.items():
                self.log.text(ENTITIES["events"], t, f"{agent} picks cluster {int(np.asarray(action))}", "DEBUG")


# -- corner kick -----------------------------------------------------------------------------------
class CornerKickScene(Scene):
    """``corner_kick_v0``: crosser and kicker, the opponents, the ball in 3-D, the action targets."""

    env_name = "corner_kick_v0"

    def __init__(self, env: Any, world: int, config: RecordingConfig):
        super().__init__(env, world, config)
        from ..engine.league import CYCLE

        cfg = env.config
        self.cfg = cfg
        self.pitch, self.ball_radius, self.step_seconds = cfg.pitch, cfg.ball.radius, CYCLE
        p = cfg.player
        half = np.array([p.depth / 2, p.width / 2, p.height / 2], dtype=np.float32)
        self.teams = {"attack": BodySpec(np.tile(half, (2, 1)), _team_colours(2, (40, 110, 255)),
                                         ("crosser", "kicker"), 0.35)}  # fmt: skip
        opponents = cfg.opponent_names
        if opponents:
            colours = _team_colours(len(opponents), (230, 60, 50),
                                    (250, 200, 40) if cfg.goalkeeper else None)  # fmt: skip
            self.teams["defence"] = BodySpec(np.tile(half, (len(opponents), 1)), colours, tuple(opponents), 0.35)
        self._side = 1.0
        self._seen_events = 0
        self._pending: tuple[float, Mapping[str, Any]] | None = None
        self._hook = lambda sim: self.frame() if self.log is not None else None
        env.simulation.cycle_hooks.append(self._hook)

    def detach(self) -> None:
        hooks = self.env.simulation.cycle_hooks
        if self._hook in hooks:
            hooks.remove(self._hook)

    def time(self) -> float:
        return float(self.env.simulation.t)

    def _begin(self, infos: Mapping[str, Any]) -> None:
        first = next(iter(infos.values()), {})
        self._side = float(first.get("side", 1))
        self._seen_events = 0
        self._pending = None
        self.attack(0.0, 1.0)
        self.status(0.0, f"corner kick from the {'left' if self._side > 0 else 'right'} side ({self.cfg.mode} mode)")

    def _snapshot(self) -> tuple[dict[str, tuple], np.ndarray]:
        sim, side = self.env.simulation, self._side
        players = sim.players
        x = np.array([p.x for p in players], dtype=np.float32)
        y = np.array([p.y for p in players], dtype=np.float32) * side
        yaw = np.array([p.fall_dir if p.fallen else p.h for p in players], dtype=np.float32) * side
        lying = np.array([1.0 if p.fallen else 0.0 for p in players], dtype=np.float32)
        b = sim.ball
        ball = np.array([b[0], side * b[1], b[2]], dtype=np.float32)
        bodies = {"attack": (x[:2], y[:2], yaw[:2], lying[:2])}
        if "defence" in self.teams:
            bodies["defence"] = (x[2:], y[2:], yaw[2:], lying[2:])
        return bodies, ball

    def _extras(self, t: float) -> None:
        events = self.env.simulation.referee.events
        while self._seen_events < len(events):
            e = events[self._seen_events]
            self._seen_events += 1
            who = e.get("player")
            detail = ", ".join(f"{k} {v}" for k, v in e.items() if k not in ("time", "event", "player"))
            self.event(t, str(e["event"]), f"{who or ''}{' ' if who and detail else ''}{detail}")

    def before_step(self, actions: Mapping[str, Any]) -> None:
        if self.cfg.mode == "macro":
            self._pending = (self.time(), actions)

    def after_step(self, rewards: Mapping[str, float], terms: Mapping[str, Mapping[str, float]],
                   events: list[str], done: bool) -> None:  # fmt: skip
        if self._pending is not None:
            self._targets(*self._pending)
            self._pending = None
        super().after_step(rewards, terms, events, done)
        if done:
            outcome = self.env.simulation.referee.outcome
            self.status(self.time(), f"corner kick from the {'left' if self._side > 0 else 'right'} side: {outcome}")

    def _targets(self, t: float, actions: Mapping[str, Any]) -> None:
        """Where the macro actions sent the agents and the ball (the env's own mapping)."""
        from ..corner_kick.corner_kick import macro_targets

        sim, side = self.env.simulation, self._side
        points, labels = [], []
        for agent in ("crosser", "kicker"):
            if agent not in actions:
                continue
            action = np.clip(np.asarray(actions[agent], dtype=np.float64), -1.0, 1.0)
            for name, value in macro_targets(self.cfg, agent, action, sim.kicker_start[0]).items():
                if isinstance(value, tuple):
                    points.append((value[0], side * value[1], 0.0))
                    labels.append(name.replace("_", " "))
        if points:
            colours = [(255, 0, 255) if lab.startswith("cross") else (0, 230, 230) for lab in labels]
            self.log.points(ENTITIES["targets"], t, np.asarray(points), labels, colours)


def scene_for(env: Any, config: RecordingConfig, world: int = 0) -> Scene:
    """The scene of a SoccerZoo environment (an unwrapped ParallelEnv, or world ``world`` of a batched env)."""
    name = getattr(env, "metadata", {}).get("name", "")
    if name.startswith("vsss"):
        return VSSSScene(env, world, config)
    if name.startswith("full_match"):
        return FullMatchScene(env, world, config)
    if name.startswith("corner_kick"):
        return CornerKickScene(env, world, config)
    raise ValueError(f"no recording scene for environment {name or type(env).__name__!r}; "
                     "recording supports vsss_v0, corner_kick_v0 and full_match_v0")  # fmt: skip
