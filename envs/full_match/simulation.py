"""The full match behind both APIs: B matches in flat arrays, stepped by one kernel call.

:class:`FullMatchSimulation` owns the world arrays (:mod:`.layout`) and calls the compiled
kernels (:mod:`.cycle`): one call per step advances every world (the built-in teams, the
learning players' actions, physics, referee, rewards, automatic restarts, observations and
action masks). The PettingZoo environment runs it with one world, the batched environment
with thousands, threaded over worlds; neither adds rules of its own.

Set-play selection rewrites the intents of the players in a play between a cycle's decisions
and its physics (``intent_hooks``, Python callables taking the simulation): while any hook is
registered a step runs cycle by cycle through :func:`.cycle.decide_range` and
:func:`.cycle.move_range` and calls the hooks in between.

``state`` and ``intents_view`` are views player-major (a player quantity ``(22, B)``,
a ball or match quantity ``(B,)``, e.g. ``sim.state.x[p, w]``): reads and item assignments go
straight to the world arrays.

On a CUDA device (``device="cuda"``) the world arrays and every output are torch CUDA tensors
and a step, a reset or a view is one launch of the kernels of :mod:`.cuda` (under Numba's
CUDA simulator, ``NUMBA_ENABLE_CUDASIM=1``, NumPy arrays). The views above are then views of
the tensors; :meth:`StateView.world`, :meth:`FullMatchSimulation.statistics` and
:meth:`FullMatchSimulation.ball_trace` copy what they read to the host. Intent hooks run on the
CPU only: a GPU simulation refuses them (``ValueError``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..engine.gpu import to_host
from ..engine.launch import check_num_threads, run_over_worlds
from ..engine.rng import new_rng_state, random_seed, seeded_state
from . import cycle as C
from . import state as L
from .agents import STATE_SIZE, global_state, observation_size
from .config import NUM_MODES, FullMatchConfig

__all__ = ["FullMatchSimulation", "StepResult", "REWARD_TERMS"]

REWARD_TERMS = ("goal", "ball_progress")
NUM_SKILLS = 16
CONTINUOUS_SIZE = 6


@dataclass
class StepResult:
    """What one step of B worlds produced, batch first (views of the kernel's fresh arrays)."""

    obs: np.ndarray  # (B, A, D) float32, after any automatic restart
    final_obs: np.ndarray | None  # (B, A, D) float32: the observation the step ended on (automatic restarts only)
    reward: np.ndarray  # (B, A) float32
    terms: dict[str, np.ndarray]  # REWARD_TERMS -> (B, A) float32; they sum to reward
    scored: np.ndarray  # (B,) goals this step: + left, - right
    done: np.ndarray  # (B,) 1.0 where the match ended this step
    events: np.ndarray  # (B, 13) each rule event's count this step (layout.EVENTS order)
    masks: np.ndarray | None  # (B, A, 16) action masks (discrete actions), after any restart
    final: np.ndarray  # (B, N_FINAL) statistics of the matches that ended this step (cycle.FINAL_FIELDS, events)


class StateView:
    """The match state player-major, as views of the world arrays (see the module docs)."""

    def __init__(self, sim: FullMatchSimulation):
        views: dict[str, Any] = {}
        for f, name in enumerate(L.PLAYER_FIELDS):
            views[name] = sim.players[:, :, f].T
        for f, name in enumerate(L.BALL_FIELDS):
            views[name] = sim.ball[:, f]
        for f, name in enumerate(L.MATCH_FIELDS):
            views[name] = sim.match[:, f]
        views["events"] = {e: sim.match[:, L.M_EVENTS + k] for k, e in enumerate(L.EVENTS)}
        self.__dict__.update(views)
        self._fields = tuple(views)
        self.arrays = (sim.players, sim.ball, sim.match)  # the world arrays themselves, for fast readers

    def __setattr__(self, name: str, value: Any) -> None:
        if name in getattr(self, "_fields", ()):  # rebinding would detach the view: write into it
            view = self.__dict__[name]
            if isinstance(view, np.ndarray):
                view[...] = value
            else:  # a tensor of a GPU simulation
                _copy_into(view, value)
            return
        object.__setattr__(self, name, value)

    def world(self, w: int) -> dict[str, Any]:
        """World ``w`` as a dict of NumPy arrays and numbers (rendering, recording, tests)."""
        out: dict[str, Any] = {}
        for name in self._fields:
            v = self.__dict__[name]
            out[name] = {e: float(c[w]) for e, c in v.items()} if name == "events" else np.array(to_host(v[..., w]))
        return out


class IntentsView:
    """The players' intents player-major, ``(22, B)`` views (``sim.intents_view.tx[p, w]``)."""

    def __init__(self, intents: np.ndarray):
        for f, name in enumerate(L.INTENT_FIELDS):
            self.__dict__[name] = intents[:, :, f].T


class TeamView:
    """One side's set-play marks: ``reserved`` ``(11, B)`` (players a play owns) and ``hands_off``
    ``(B,)`` (a play of this side handles the ball), views of the world arrays."""

    def __init__(self, sim: FullMatchSimulation, side: int):
        self.side = 1 if side == 0 else -1
        self.rows = range(0, 11) if side == 0 else range(11, 22)
        self.reserved = sim.intents[:, self.rows.start : self.rows.stop, L.IT_RESERVED].T
        self.hands_off = sim.match[:, L.M_HANDS_OFF_LEFT if side == 0 else L.M_HANDS_OFF_RIGHT]


def _copy_into(target: Any, value: Any) -> None:
    """Write ``value`` (a number, a NumPy array or a tensor) into the tensor ``target``, broadcast."""
    import torch

    if not isinstance(value, torch.Tensor):
        value = torch.as_tensor(np.asarray(value))
    target.copy_(value.to(device=target.device, dtype=target.dtype))


def _no_hooks_on(device: Any) -> ValueError:
    return ValueError(f"set plays' intent hooks are Python callables that run on the CPU between a cycle's decisions "
                      f"and its physics; a FullMatchSimulation on {str(device)!r} steps in CUDA kernels and has no "
                      f"such path: run set plays on device='cpu'")  # fmt: skip


class _CpuOnlyHooks(list):
    """A GPU simulation's ``intent_hooks``: empty, and refusing any hook (``ValueError`` saying why)."""

    def __init__(self, device: Any):
        super().__init__()
        self._device = device

    def _refuse(self, *args: Any, **kwargs: Any) -> None:
        raise _no_hooks_on(self._device)

    append = extend = insert = __setitem__ = __iadd__ = _refuse


class FullMatchSimulation:
    """``num_worlds`` full matches with the learning players of ``cfg.controlled``.

    ``autoreset``: a finished match restarts in the same step (the batched API). ``num_threads``:
    CPU threads that share the worlds of a step. ``trace_every``: every this many cycles the
    ball's position is kept per world (heat maps), up to ``trace_capacity`` samples.
    ``device``: ``"cpu"`` (NumPy arrays, the compiled CPU loops) or a CUDA device (torch tensors
    on it, the kernels of :mod:`.cuda`; set plays' intent hooks are refused there).
    """

    ARRAYS = ("players", "intents", "ball", "match", "rng", "trace")

    def __init__(self, cfg: FullMatchConfig, num_worlds: int, *, autoreset: bool = False, num_threads: int = 1,
                 trace_every: int = 0, trace_capacity: int = 0, device: Any = "cpu"):  # fmt: skip
        if isinstance(num_worlds, bool) or not isinstance(num_worlds, int) or num_worlds < 1:
            raise ValueError(f"num_worlds must be a positive integer, got {num_worlds!r}")
        self.cfg, self.num_worlds, self.autoreset = cfg, num_worlds, autoreset
        self.num_threads = check_num_threads(num_threads)
        self.observation_size = observation_size(cfg.k_nearest)
        self.params = L.parameters(cfg, self.observation_size, autoreset)
        self.num_agents = int(self.params.ip[L.IP_NUM_AGENTS])
        self.discrete = cfg.action_type == "discrete"
        self.device = device
        self._gpu = None
        if str(device) != "cpu":
            from . import cuda

            self._gpu = cuda
        b = num_worlds
        for name, values in L.empty_worlds(b).items():
            setattr(self, name, values)
        self.rng = new_rng_state(b)
        self.draws = np.zeros((b, C.N_DRAWS))
        self.scratch = np.zeros((b, L.NUM_PLAYERS, 4))
        self.trace = np.zeros((b, trace_capacity + 1 if trace_every else 0, C.TRACE_FIELDS))
        if trace_every:
            self.trace[:, 0, 0] = trace_every
        self._all_worlds = np.arange(b, dtype=np.int64)
        self._no_actions = np.zeros((b, 0, 1))
        self._kernel_params = self.params.arrays()
        if self._gpu is not None:  # the world arrays and the parameters, copied to the GPU once
            for name in (*self.ARRAYS, "draws", "scratch", "_all_worlds", "_no_actions"):
                setattr(self, name, self._gpu.to_device(getattr(self, name), device))
            self._kernel_params = tuple(self._gpu.to_device(a, device) for a in self._kernel_params)
        self._events = np.zeros((b, L.N_EVENTS), dtype=np.float32)  # advance_cycle's, when the caller keeps none
        self._scored = np.zeros(b)
        rows = self.params.ip[L.IP_AGENTS : L.IP_AGENTS + self.num_agents]
        self._agent_sign = np.array([L.team_of(int(p)) for p in rows])  # +1 left, -1 right
        self.state = StateView(self)
        self.intents_view = IntentsView(self.intents)
        self.teams = (TeamView(self, 0), TeamView(self, 1))
        # called every cycle after the built-in teams decided, before the physics (set plays; CPU only)
        hooks: list[Callable[[FullMatchSimulation], None]] = [] if self._gpu is None else _CpuOnlyHooks(device)
        self.intent_hooks = hooks
        self._masks = self._mask_array()

    # -- episodes -------------------------------------------------------------------------------
    def seed(self, seed: int | None, first_world: int = 0) -> int:
        """Seed world ``i``'s generator as world ``first_world + i`` of a batch seeded ``seed``
        (``None``: from the operating system). Returns the seed used."""
        seed = random_seed() if seed is None else seed
        if self._gpu is None:
            self.rng[...] = seeded_state(seed, self.num_worlds, first_world)
        else:
            self.rng[...] = self._gpu.to_device(seeded_state(seed, self.num_worlds, first_world), self.device)
        return seed

    def reset(self, worlds: np.ndarray | None = None) -> np.ndarray:
        """New matches in ``worlds`` (an index array; ``None``: all): kick-off formation,
        BeforeKickOff, the kick-off team by coin toss. Returns every world's observations
        ``(B, A, D)`` float32 (the masks are in :meth:`masks`)."""
        if self._gpu is None:
            worlds = self._all_worlds if worlds is None else np.ascontiguousarray(worlds, dtype=np.int64)
        elif worlds is not None:
            worlds = self._gpu.to_device(np.ascontiguousarray(to_host(worlds), dtype=np.int64), self.device)
        else:
            worlds = self._all_worlds
        obs = self._obs_array()
        masks = self._mask_array()
        n = int(worlds.shape[0])
        if n < self.num_worlds:
            self._views_into(obs, masks)
        fp, ip = self._kernel_params[:2]
        args = (self.players, self.intents, self.ball, self.match, self.rng, fp, ip, self.trace, obs, masks, worlds)
        if self._gpu is not None:
            if n:
                self._gpu.launch_start(n, *args)
        else:
            run_over_worlds(C.start_range, C.start_parallel, self.num_threads, n, *args)
        self._masks = masks
        return obs

    def step(self, actions: np.ndarray | None = None) -> StepResult:
        """One step of every world. ``actions``: ``(B, A)`` int64 skills (discrete) or
        ``(B, A, 6)`` float64 in [-1, 1] (continuous), checked by the caller; ``None`` when
        nobody learns. On a GPU: NumPy arrays or tensors (any device), or ``(B, A, k)`` float64
        on the simulation's device as the kernels take them."""
        if actions is None:
            actions = self._no_actions
        elif self._gpu is not None:
            actions = self._device_actions(actions)
        elif actions.ndim == 2:  # skills: the kernels take every action as floats (B, A, k)
            actions = actions.astype(np.float64)[:, :, None]
        b, a = self.num_worlds, self.num_agents
        obs = self._obs_array()
        # a kernel launch takes no array twice (the CUDA simulator copies each argument in and out)
        final_obs = self._obs_array() if self.autoreset or self._gpu is not None else obs
        rewards = self._empty((b, a, 3), np.float32)
        flags = self._empty((b, 2), np.float32)
        events = self._zeros((b, L.N_EVENTS), np.float32)
        masks = self._mask_array()
        final = self._empty((b, C.N_FINAL), np.float32)
        if self.intent_hooks:
            self._step_with_hooks(actions, obs, rewards, flags, events, masks, final)
        else:
            fp, ip, pp, kt, lv = self._kernel_params
            args = (self.players, self.intents, self.ball, self.match, self.rng, self.draws, self.scratch, fp, ip, pp,
                    kt, lv, actions, self.trace, obs, final_obs, rewards, flags, events, masks, final)  # fmt: skip
            if self._gpu is not None:
                self._gpu.launch_step(b, *args)
            else:
                run_over_worlds(C.step_range, C.step_parallel, self.num_threads, b, *args)
        self._masks = masks
        terms = {"goal": rewards[..., C.R_GOAL], "ball_progress": rewards[..., C.R_PROGRESS]}
        return StepResult(obs, final_obs if self.autoreset else None, rewards[..., C.R_REWARD], terms,
                          flags[:, C.FLAG_SCORED], flags[:, C.FLAG_DONE], events, masks if self.discrete else None,
                          final)  # fmt: skip

    def advance_cycle(self, events: np.ndarray | None = None, scored: np.ndarray | None = None,
                      actions: np.ndarray | None = None) -> None:  # fmt: skip
        """One cycle of every world with the intent hooks between its decisions and its physics,
        nothing else (no rewards or views): set-play selection's inner loop. ``actions`` as the
        kernels take them (``(B, A, k)`` floats; ``None``: nobody acts). The cycle's rule events
        are added to ``events`` ``(B, 13)`` and its goals written to ``scored`` ``(B,)`` where given.
        CPU only: ``ValueError`` on a GPU simulation."""
        if self._gpu is not None:
            raise _no_hooks_on(self.device)
        fp, ip, pp, kt, lv = self.params.arrays()
        b = self.num_worlds
        actions = self._no_actions if actions is None else actions
        C.decide_range(self.players, self.intents, self.ball, self.match, fp, ip, pp, lv, 0, b)
        for hook in self.intent_hooks:
            hook(self)
        C.move_range(self.players, self.intents, self.ball, self.match, self.rng, self.draws, self.scratch,
                     self._events if events is None else events, fp, ip, pp, kt, actions, actions.shape[1] > 0,
                     self.trace, self._scored if scored is None else scored, 0, b)  # fmt: skip

    def _step_with_hooks(self, actions, obs, rewards, flags, events, masks, final) -> None:
        """A step cycle by cycle through :meth:`advance_cycle`, with the rewards of
        :func:`.cycle.step_world` (no automatic restarts: the batched API registers no hooks)."""
        if self._gpu is not None:  # hooks bound to intent_hooks by assignment
            raise _no_hooks_on(self.device)
        if self.autoreset:
            raise ValueError(
                "intent hooks need a simulation without automatic restarts (autoreset=False): a hook follows one "
                "match, and a restart inside a step would hand it the next match's players mid-play"
            )
        total = np.zeros(self.num_worlds)
        progress = np.zeros(self.num_worlds)
        for _ in range(self.cfg.cycles_per_step):
            ball_x = self.ball[:, L.B_X].copy()
            self.advance_cycle(events, self._scored, actions)
            total += self._scored
            moved = self.ball[:, L.B_X] - ball_x
            progress += np.where(np.abs(moved) < 1.0, moved, 0.0) / self.cfg.pitch.length
        sign = self._agent_sign[None, :]
        rewards[..., C.R_GOAL] = total[:, None] * sign * self.cfg.goal_reward
        rewards[..., C.R_PROGRESS] = progress[:, None] * sign * self.cfg.shaping
        rewards[..., C.R_REWARD] = rewards[..., C.R_GOAL] + rewards[..., C.R_PROGRESS]
        flags[:, C.FLAG_SCORED] = total
        flags[:, C.FLAG_DONE] = self.match[:, L.M_MODE] == L.GAME_OVER
        final[...] = 0.0
        for w in np.flatnonzero(flags[:, C.FLAG_DONE]):
            C.write_final(self.match, int(w), final)
        self._views_into(obs, masks)

    # -- views ----------------------------------------------------------------------------------
    def observe(self) -> np.ndarray:
        """The agents' observations now, ``(B, A, D)`` float32."""
        obs = self._obs_array()
        self._views_into(obs, self._mask_array())
        return obs

    def masks(self) -> np.ndarray:
        """The agents' action masks now, ``(B, A, 16)`` float32 (discrete actions)."""
        masks = self._mask_array()
        self._views_into(self._obs_array(), masks)
        return masks

    def global_state(self) -> np.ndarray:
        """The global state of every world, ``(B, STATE_SIZE)`` float32."""
        if self._gpu is not None:
            out = self._empty((self.num_worlds, STATE_SIZE), np.float32)
            self._gpu.launch_global_state(self.num_worlds, self.players, self.ball, self.match, self._kernel_params[0],
                                          out)  # fmt: skip
            return out
        out = np.empty((self.num_worlds, STATE_SIZE), dtype=np.float32)
        for w in range(self.num_worlds):
            global_state(self.players, self.ball, self.match, self.params.fp, w, out)
        return out

    def refresh_masks(self) -> None:
        """Recompute :attr:`last_masks` from the worlds as they are (after restoring saved arrays)."""
        self._masks = self.masks()

    @property
    def last_masks(self) -> np.ndarray:
        """The action masks the last reset or step wrote, ``(B, A, 16)`` float32 (discrete actions)."""
        return self._masks

    @property
    def cycle(self) -> int:
        """Cycles played in world 0 since its reset (the built-in teams decide on its multiples)."""
        return int(self.match[0, L.M_CYCLES])

    @property
    def ball_before_referee(self) -> tuple[np.ndarray, np.ndarray]:
        """``(bx, by)`` ``(B,)`` at the end of the last cycle's physics, before the referee placed the ball."""
        return self.match[:, L.M_BALL_X_BEFORE], self.match[:, L.M_BALL_Y_BEFORE]

    def ball_trace(self, w: int = 0) -> np.ndarray:
        """World ``w``'s ball positions sampled every ``trace_every`` cycles since its reset, ``(n, 2)`` float32."""
        if not self.trace.shape[1]:
            return np.zeros((0, 2), dtype=np.float32)
        n = int(self.trace[w, 0, 1])
        return to_host(self.trace[w, 1 : n + 1]).astype(np.float32)

    def statistics(self, w: int) -> dict[str, Any]:
        """Match statistics of world ``w`` (goals, possession, shots, passes, rule events)."""
        m = to_host(self.match[w])
        held = float(m[L.M_POSSESSION_LEFT] + m[L.M_POSSESSION_RIGHT])
        share = float(m[L.M_POSSESSION_LEFT]) / held if held > 0 else 0.5
        return {
            "goals": {"left": int(m[L.M_SCORE_LEFT]), "right": int(m[L.M_SCORE_RIGHT])},
            "possession": {"left": share, "right": 1.0 - share},
            "shots": {"left": int(m[L.M_SHOTS_LEFT]), "right": int(m[L.M_SHOTS_RIGHT])},
            "passes": {"left": int(m[L.M_PASSES_LEFT]), "right": int(m[L.M_PASSES_RIGHT])},
            "events": {e: int(m[L.M_EVENTS + k]) for k, e in enumerate(L.EVENTS)},
            "time": float(m[L.M_TIME]),
        }

    def _views_into(self, obs: np.ndarray, masks: np.ndarray) -> None:
        fp, ip = self._kernel_params[:2]
        if self._gpu is not None:
            self._gpu.launch_views(self.num_worlds, self.players, self.ball, self.match, fp, ip, obs, masks)
            return
        C.views_range(self.players, self.ball, self.match, fp, ip, obs, masks, 0, self.num_worlds)

    def _obs_array(self) -> np.ndarray:
        return self._empty((self.num_worlds, self.num_agents, self.observation_size), np.float32)

    def _mask_array(self) -> np.ndarray:
        width = NUM_SKILLS if self.discrete else 0
        return self._zeros((self.num_worlds, self.num_agents, width), np.float32)

    # -- arrays on the simulation's device ------------------------------------------------------
    def _empty(self, shape: tuple[int, ...], dtype: Any) -> Any:
        if self._gpu is not None:
            return self._gpu.empty(shape, dtype, self.device)
        return np.empty(shape, dtype=dtype)

    def _zeros(self, shape: tuple[int, ...], dtype: Any) -> Any:
        if self._gpu is not None:
            return self._gpu.zeros(shape, dtype, self.device)
        return np.zeros(shape, dtype=dtype)

    def _device_actions(self, actions: Any) -> Any:
        """A GPU simulation's actions as the kernels take them: ``(B, A, k)`` float64, C-contiguous,
        on its device (skills ``(B, A)`` as ``(B, A, 1)`` floats)."""
        if isinstance(actions, np.ndarray) or self._gpu.simulated():
            values = np.ascontiguousarray(to_host(actions), dtype=np.float64)
            values = values[:, :, None] if values.ndim == 2 else values
            return self._gpu.to_device(values, self.device)
        import torch

        values = actions.to(device=self.device, dtype=torch.float64)
        return (values[:, :, None] if values.ndim == 2 else values).contiguous()


assert NUM_MODES == L.NUM_MODES
