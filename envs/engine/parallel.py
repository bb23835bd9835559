"""PettingZoo plumbing every SoccerZoo ParallelEnv shares: spaces by agent, reset options,
rendering to an array or a window, closing, and the AEC constructors.

An environment subclasses :class:`SoccerParallelEnv`, sets ``metadata`` (``name``,
``render_fps``), the dicts ``observation_spaces`` and ``action_spaces``, and implements
:meth:`SoccerParallelEnv._frame` (an RGB image of the current world); it keeps its simulation in
``_sim``, which :attr:`SoccerParallelEnv.simulation` shows read-only, and puts the full
information of each reset and step in ``_details`` (:attr:`SoccerParallelEnv.details`), where
its ``infos`` keep numbers only.
"""

from __future__ import annotations

import abc
import importlib
from collections.abc import Callable, Iterable
from typing import Any

import gymnasium
import numpy as np
from pettingzoo import ParallelEnv
from pettingzoo.utils.conversions import parallel_to_aec_wrapper
from pettingzoo.utils.wrappers import OrderEnforcingWrapper

from .validation import check_choice, check_reset_options

__all__ = ["RENDER_MODES", "SoccerParallelEnv", "aec_constructors", "import_optional"]

RENDER_MODES = (None, "human", "rgb_array")


def import_optional(module: str, extra: str, needed_by: str) -> Any:
    """Import ``module``, or raise an ``ImportError`` that says which extra to install."""
    try:
        return importlib.import_module(module)
    except ImportError as err:  # pragma: no cover - depends on the installation
        raise ImportError(
            f"{needed_by} needs {module}, which is not installed; install it with: pip install 'soccerzoo[{extra}]'"
        ) from err


class SoccerParallelEnv(ParallelEnv, abc.ABC):
    """Base of SoccerZoo's ParallelEnvs (see the module docs)."""

    metadata: dict[str, Any] = {}
    observation_spaces: dict[str, gymnasium.Space]
    action_spaces: dict[str, gymnasium.Space]

    def __init__(self, render_mode: str | None = None):
        check_choice("render_mode", render_mode, RENDER_MODES)
        self.render_mode = render_mode
        self._window = None
        self._details: dict[str, dict[str, Any]] = {}

    @property
    def details(self) -> dict[str, dict[str, Any]]:
        """Everything the latest :meth:`reset` or :meth:`step` knows about each agent's episode,
        numbers or not (outcomes by name, events, statistics, nested records).

        ``infos`` hold numbers and fixed-shape arrays only, under the same keys at every step, so
        that clients which build specs from them (TorchRL's ``PettingZooWrapper``, Gymnasium's
        vector envs) work unmodified; the environment's docs say what each mapping holds."""
        return self._details

    def observation_space(self, agent: str) -> gymnasium.Space:
        return self.observation_spaces[agent]

    def action_space(self, agent: str) -> gymnasium.Space:
        return self.action_spaces[agent]

    @property
    def simulation(self) -> Any:
        """The simulation behind the environment (its ``_sim``), for renderers and recorders
        (:mod:`soccerzoo.envs.recording`): read its state, never step it or write into it."""
        return self._sim

    def _reset_options(self, options: dict | None, known: Iterable[str]) -> dict:
        """The known reset options; others warn (PettingZoo's API test passes arbitrary ones)."""
        name = self.metadata.get("name", type(self).__name__)
        return check_reset_options(name, options, known, strict=False)

    @abc.abstractmethod
    def _frame(self) -> np.ndarray:
        """An RGB image (``(H, W, 3)`` uint8) of the current world."""

    def render(self) -> np.ndarray | None:
        if self.render_mode is None:
            gymnasium.logger.warn("render() called without a render_mode; pass render_mode='rgb_array' or 'human'")
            return None
        frame = self._frame()
        if self.render_mode == "rgb_array":
            return frame
        if self._window is None:
            from .render import Window

            self._window = Window(f"SoccerZoo {self.metadata.get('name', '')}", self.metadata.get("render_fps", 30))
        self._window.show(frame)
        return None

    def close(self) -> None:
        if self._window is not None:
            self._window.close()
            self._window = None


def aec_constructors(parallel_env: Callable[..., ParallelEnv]) -> tuple[Callable[..., Any], Callable[..., Any]]:
    """``raw_env`` and ``env``: the AEC versions of ``parallel_env`` (PettingZoo's conversion)."""

    def raw_env(**kwargs: Any):
        """The AEC environment without the order-enforcing wrapper."""
        return parallel_to_aec_wrapper(parallel_env(**kwargs))

    def env(**kwargs: Any):
        """The AEC environment (PettingZoo's conversion of the Parallel one)."""
        return OrderEnforcingWrapper(raw_env(**kwargs))

    return raw_env, env
