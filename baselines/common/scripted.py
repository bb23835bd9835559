"""The scripted reference policy of each environment: the top of the leaderboards' score scale.

| env | scripted reference |
|---|---|
| vsss | `vsss_v0`'s `scripted_attacker` (egocentric observations) for every learning robot |
| corner_kick macro | `corner_kick_v0.scripted_actions`: the FC Portugal set play |
| corner_kick continuous | `corner_kick_v0.scripted_continuous_actions`, the same plan cycle by cycle |
| full_match players, discrete | :func:`skill_policy` below, from the observations and action masks |
| full_match setplay | the team before learning: the medium built-in team without set plays (`selection="builtin"`) |

On set-play selection a third reference, `casebased`, chooses by case-based reasoning over
the whole library (`selection="case_based"`); both ignore the selector's actions.

Continuous full-match control has no scripted reference (the built-in team decides in terms
of intents, not of the continuous action box); asking for one is an error.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from soccerzoo.envs import catalog

__all__ = ["for_env", "skill_policy", "scripted_env_args", "reference_env_args"]


def scripted_env_args(env_name: str, env_args: dict[str, Any]) -> dict[str, Any]:
    """Environment arguments the scripted reference needs (the catalogue's: set-play selection plays the
    built-in team)."""
    return {**env_args, **catalog.get(env_name).variant(env_args).scripted_env_args}


def reference_env_args(env_name: str, method: str, env_args: dict[str, Any]) -> dict[str, Any]:
    """Environment arguments the reference ``method`` plays with: ``scripted``'s (:func:`scripted_env_args`),
    ``casebased``'s (set-play selection only: ``selection="case_based"``), ``random``'s (``env_args``)."""
    if method == "random":
        return dict(env_args)
    if method == "scripted":
        return scripted_env_args(env_name, env_args)
    if method == "casebased":
        if env_name != "full_match" or env_args.get("control") != "setplay":
            raise ValueError("the casebased reference is set-play selection's (full_match with control='setplay')")
        return {**env_args, "selection": "case_based"}
    raise ValueError(f"reference policy must be 'random', 'scripted' or 'casebased', got {method!r}")


def for_env(env: Any) -> Any:
    """The scripted policy ``(obs, infos) -> actions`` of ``env`` (a SoccerZoo ParallelEnv)."""
    name = env.metadata.get("name", "")
    base = env.unwrapped
    if name.startswith("vsss"):
        from soccerzoo.envs.vsss.control import scripted_attacker

        config = base.config
        if config.obs != "egocentric":
            raise ValueError("the scripted VSSS attacker needs obs='egocentric'")
        return lambda obs, infos: {a: scripted_attacker(o, config) for a, o in obs.items()}
    if name.startswith("corner_kick"):
        from soccerzoo.envs.corner_kick.scripted import scripted_actions, scripted_continuous_actions

        config = base.config
        if config.mode == "macro":
            return lambda obs, infos: scripted_actions(obs, config)
        return lambda obs, infos: scripted_continuous_actions(obs, config)
    if name.startswith("full_match") and hasattr(base, "num_clusters"):
        if getattr(base, "selection", None) not in ("builtin", "case_based"):
            raise ValueError("the set-play references run with selection='builtin' (scripted) or 'case_based' "
                             "(casebased): reference_env_args")  # fmt: skip
        return lambda obs, infos: {a: int(np.argmax(infos[a]["action_mask"])) for a in obs}  # ignored by the env
    if name.startswith("full_match"):
        if base.config.action_type != "discrete":
            raise ValueError("continuous full-match control has no scripted reference; use action_type='discrete'")
        return lambda obs, infos: {a: skill_policy(o, infos[a]["action_mask"]) for a, o in obs.items()}
    raise ValueError(f"no scripted reference for environment {name!r}")


# full-match observation layout (soccerzoo.envs.full_match.observations)
_BALL_REL = slice(8, 10)  # relative x / 30, y / 20
_BALL_X = 10  # ball x / 15 in the team frame
_TEAMMATES = 16  # k nearest teammates: (relative x / 30, y / 20, standing) each
SKILL = {
    name: i
    for i, name in enumerate(
        ("idle", "move_e", "move_ne", "move_n", "move_nw", "move_w", "move_sw", "move_s", "move_se")
        + ("chase_ball", "dribble", "short_pass", "long_pass", "shoot", "mark", "formation")
    )
}


_SHOOT, _LONG_PASS, _DRIBBLE = SKILL["shoot"], SKILL["long_pass"], SKILL["dribble"]
_FORMATION, _CHASE = SKILL["formation"], SKILL["chase_ball"]


def skill_policy(obs: np.ndarray, mask: np.ndarray, k_nearest: int = 4) -> int:
    """A hand-written player: the nearest of its teammates to the ball chases it, the others
    keep their formation places; with the ball it shoots within 10 m of goal, else passes long
    when its own half, else dribbles forward. (Plain floats: it runs for every player every step.)"""
    if mask[_SHOOT] > 0:  # the ball is kickable
        ball_x = float(obs[_BALL_X]) * 15.0
        if ball_x > 5.0:
            return _SHOOT
        return _LONG_PASS if ball_x < 0.0 else _DRIBBLE
    values = obs[_BALL_REL.start : _TEAMMATES + 3 * k_nearest].tolist()
    bx, by = values[0] * 30.0, values[1] * 20.0
    mine = bx * bx + by * by  # squared distances: the same order as the distances
    for n in range(k_nearest):
        rx, ry, standing = values[_TEAMMATES - 8 + 3 * n : _TEAMMATES - 5 + 3 * n]
        dx, dy = bx - rx * 30.0, by - ry * 20.0
        if standing > 0.5 and dx * dx + dy * dy < mine:
            return _FORMATION
    return _CHASE
