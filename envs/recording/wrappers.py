"""Recording wrappers: a PettingZoo ParallelEnv, or one world of a batched environment.

:class:`RecordingWrapper` is a ``pettingzoo.utils.BaseParallelWrapper``: it steps the
environment unchanged and logs every episode (from one ``reset`` to the step that ends it)
as a rerun recording of its own. :class:`BatchedWorldRecorder` does the same for one world
of ``vsss_v0.batched_env`` or ``full_match_v0.batched_env``, whose finished worlds restart
in the same step: each of that world's episodes becomes a recording (the last frame of a
finished episode is the one before its final step, which the batched API does not keep).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np
from pettingzoo import ParallelEnv
from pettingzoo.utils.wrappers import BaseParallelWrapper

from .recorder import Recorder, RecordingConfig
from .scenes import Scene, scene_for

__all__ = ["RecordingWrapper", "BatchedWorldRecorder", "record_env"]

RecorderLike = Recorder | RecordingConfig | str | os.PathLike


def _recorder(target: RecorderLike) -> tuple[Recorder, bool]:
    """A recorder and whether the caller owns (and so closes) it."""
    if isinstance(target, Recorder):
        return target, False
    if isinstance(target, RecordingConfig):
        return Recorder(target), True
    if isinstance(target, (str, os.PathLike)):
        return Recorder(path=target), True
    raise TypeError(f"record to a Recorder, a RecordingConfig or an .rrd path, got {type(target).__name__}")


class RecordingWrapper(BaseParallelWrapper):
    """Record every episode of a SoccerZoo ParallelEnv to rerun.

    Args:
        env: ``vsss_v0``, ``corner_kick_v0`` or ``full_match_v0`` (any control), possibly wrapped.
        recorder: where to record: a :class:`~.recorder.Recorder` (shared, closed by its owner),
            a :class:`~.recorder.RecordingConfig` or an ``.rrd`` path (closed with the wrapper).
        name: the recordings' names (``"<name> episode <i> (seed <s>)"``); default the env's name.

    ``close()`` writes the file (when the wrapper made the recorder) and closes the env;
    :attr:`path` is the ``.rrd`` file. Observations, rewards and infos pass through unchanged,
    and the environment's random numbers are untouched: a seed gives the same episode with
    and without recording.
    """

    def __init__(self, env: ParallelEnv, recorder: RecorderLike, *, name: str | None = None):
        super().__init__(env)
        base = env.unwrapped
        self.recorder, self._owns = _recorder(recorder)
        try:
            self.scene: Scene = scene_for(base, self.recorder.config)
        except Exception:
            if self._owns:
                self.recorder.close()
            raise
        self.recording_name = name or base.metadata.get("name", type(base).__name__)
        self.episode_index = 0
        self._recording = False
        self._blueprint = None

    @property
    def path(self) -> Path | None:
        return self.recorder.path

    def reset(self, seed: int | None = None, options: dict | None = None):
        if self._blueprint is None:
            from .blueprint import default_blueprint

            self._blueprint = default_blueprint(self.recording_name)
        label = f"{self.recording_name} episode {self.episode_index}" + (f" (seed {seed})" if seed is not None else "")
        self._recording = False
        self.scene.open(self.recorder.episode(label, self._blueprint))  # before: a reset may run cycles
        try:
            observations, infos = self.env.reset(seed=seed, options=options)
        except Exception:
            self.recorder.end_episode()
            self.scene.end()
            raise
        self.episode_index += 1
        self._recording = True
        self.scene.begin(infos)
        return observations, infos

    def step(self, actions: dict[str, Any]):
        recording = self._recording
        if recording:
            self.scene.before_step(actions)
        observations, rewards, terminations, truncations, infos = self.env.step(actions)
        if recording:
            terms, events = self.scene.parallel_step_data(self.env.details)  # infos keep numbers only
            done = not self.env.agents
            self.scene.after_step(rewards, terms, events, done)
            if done:
                self.recorder.end_episode()
                self.scene.end()
                self._recording = False
        return observations, rewards, terminations, truncations, infos

    def close(self) -> None:
        self.scene.detach()
        try:
            if self._owns:
                self.recorder.close()
            else:
                self.recorder.end_episode()
        finally:
            self.env.close()

    def abort(self) -> None:
        """Close without writing the file (after an error): an existing file keeps its contents."""
        self.scene.detach()
        try:
            if self._owns:
                self.recorder.abort()
            else:
                self.recorder.end_episode()
        finally:
            self.env.close()


class BatchedWorldRecorder:
    """Record world ``world`` of a batched SoccerZoo environment; everything else passes through.

    Args:
        env: ``vsss_v0.batched_env(...)`` or ``full_match_v0.batched_env(...)``.
        recorder: as for :class:`RecordingWrapper`.
        world: the world to record.
    """

    def __init__(self, env: Any, recorder: RecorderLike, *, world: int = 0, name: str | None = None):
        world = env._check_world(world)
        self.env = env
        self.world = world
        self.recorder, self._owns = _recorder(recorder)
        self.scene = scene_for(env, self.recorder.config, world=world)
        self.recording_name = name or f"{env.metadata.get('name', type(env).__name__)} world {world}"
        self.episode_index = 0
        self._blueprint = None

    @property
    def path(self) -> Path | None:
        return self.recorder.path

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_"):
            raise AttributeError(name)
        return getattr(self.env, name)

    def reset(self, seed: int | None = None) -> tuple[Any, dict[str, Any]]:
        out = self.env.reset(seed=seed)
        self._start(seed)
        return out

    def step(self, actions: Any) -> tuple[Any, Any, Any, Any, dict[str, Any]]:
        obs, reward, terminated, truncated, info = self.env.step(actions)
        w, scene = self.world, self.scene
        agents = list(self.env.agents)
        values = np.asarray(reward[w].detach().cpu().numpy() if hasattr(reward, "detach") else reward[w], float)
        rewards = {a: float(values[i]) for i, a in enumerate(agents)}
        terms, events = scene.batched_step_data(agents, info)
        done = bool(terminated[w]) or bool(truncated[w])
        if done:
            scene.finish_unseen(rewards, terms, events)
            self.recorder.end_episode()
            scene.end()
            self._start(None)
        else:
            scene.after_step(rewards, terms, events, False)
        return obs, reward, terminated, truncated, info

    def _start(self, seed: int | None) -> None:
        if self._blueprint is None:
            from .blueprint import default_blueprint

            self._blueprint = default_blueprint(self.recording_name)
        label = f"{self.recording_name} episode {self.episode_index}" + (f" (seed {seed})" if seed is not None else "")
        self.episode_index += 1
        self.scene.start(self.recorder.episode(label, self._blueprint), {})

    def close(self) -> Path | None:
        """End the recording (and write the file, if this recorder made it); the env stays open."""
        self.scene.detach()
        if self._owns:
            return self.recorder.close()
        self.recorder.end_episode()
        return self.recorder.path


def record_env(env: ParallelEnv, path: str | os.PathLike | None = None, **config: Any) -> RecordingWrapper:
    """``RecordingWrapper(env, RecordingConfig(path=path, **config))``: the shortest way to record."""
    return RecordingWrapper(env, RecordingConfig(path=path, **config))
