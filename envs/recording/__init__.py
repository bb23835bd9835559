"""Recording and replaying SoccerZoo episodes with rerun (``pip install 'soccerzoo[viz]'``).

Researchers judge a policy by watching it. Wrap any SoccerZoo ParallelEnv (or one world of
a batched env) and every episode is logged to rerun: the field in 3-D, the players, the ball
and its trail, the agents' targets, rewards and their terms as time series, the play mode,
the score and the referee's events. Recording is off unless you ask for it, and nothing
imports rerun until you do.

Usage::

    from soccerzoo.envs import full_match_v0
    from soccerzoo.envs.recording import RecordingWrapper

    env = RecordingWrapper(full_match_v0.parallel_env(), "match.rrd")  # or RecordingConfig(spawn=True)
    obs, infos = env.reset(seed=0)
    while env.agents:
        obs, rewards, terminations, truncations, infos = env.step(policy(obs, infos))
    env.close()  # writes match.rrd; `soccerzoo replay match.rrd` (or `rerun match.rrd`) opens it

    # one world of a batched env
    from soccerzoo.envs import vsss_v0
    from soccerzoo.envs.recording import BatchedWorldRecorder

    batch = BatchedWorldRecorder(vsss_v0.batched_env(1024), "world3.rrd", world=3)

From the command line: ``soccerzoo watch --env ENV [--checkpoint FILE | --policy
random|scripted] [--episodes N] [--save FILE.rrd]`` and ``soccerzoo replay FILE.rrd``
(:mod:`soccerzoo.benchmark.watch`, which also has ``record_episodes`` for the leaderboard
and ``soccerzoo heatmap``).

Outputs (:class:`RecordingConfig`): an ``.rrd`` file (``path``; headless, needs no display and
no network: written to part files next to it and put together on ``close()``, replacing the
target in one rename), a viewer spawned by the recorder (``spawn=True``) or one already
running at an address (``connect="rerun+http://HOST:9876/proxy"``), or a file and a viewer
at once. Every episode is a rerun recording of its own (named ``"<env> episode <i> (seed
<s>)"``), so a file of ten episodes shows ten recordings in the viewer, all laid out by the
default blueprint (:func:`default_blueprint`: the field, then tabs of time series, the status
and the event log; the time panel on ``sim_time``).

Bad outputs fail before anything runs: a path that does not end in ``.rrd`` or is a folder
(``ValueError``), a path through a file (``NotADirectoryError``), a folder that cannot be
written (``PermissionError``), a viewer address that is not a rerun URL (``ValueError``),
``spawn=True`` without a display (``RuntimeError``); each message names the path.

### Entities

The one timeline is ``sim_time``: simulated seconds since the episode started (a duration
timeline; wall-clock ``log_time`` is switched off). Positions are metres in the world frame
(x along the pitch, z up), as ``render()`` shows it: the full match's teams change ends at
half time; the corner kick is mirrored onto the side it is taken from.

| Entity | Type | What |
|---|---|---|
| `field/pitch` | LineStrips3D, static | lines (walls of the VSSS arena), centre circle, penalty areas, goal boxes |
| `field/goals` | LineStrips3D, static | posts, crossbars and net frames (corner kick, full match) |
| `field/players/<team>` | Boxes3D | a box per player: position, heading, lying when fallen; label, colour static |
| `field/players/<team>/heading` | Arrows3D | where each player faces |
| `field/ball` | Points3D | the ball, in 3-D (height for lofted balls) |
| `field/ball_trail` | LineStrips3D | the ball's last 2 s, a point every 0.1 s |
| `field/targets` | Points3D | the corner kick's macro targets: cross target, run point, kick (tap) target |
| `rewards/<agent>` | Scalars | each agent's reward per step (a step line: logged where it changes) |
| `reward_terms/<agent>/<term>` | Scalars | the reward's terms from the infos (`ball_potential`, `goal`, `posts`, ...) |
| `markers/<event>` | Scalars (points) | a marker per rule event (goal, kick_in, corner_kick, kick, fall, ...) |
| `events` | TextLog | the event log: rule events, set plays chosen and ended, the outcome |
| `match/status` | TextDocument | play mode, score and half (full match); outcome (corner kick) |
| `match/attack_direction` | Scalars | +1 while the home team (blue, left, attackers) attacks +x, else -1 |
| `match/info` | TextDocument, static | JSON: environment, pitch, world |

Envs: ``vsss_v0`` teams ``blue``, ``yellow`` (one frame per 25 ms step); ``full_match_v0``
teams ``left``, ``right`` (one frame per 20 ms cycle, also inside the steps of set-play
selection); ``corner_kick_v0`` teams ``attack`` (crosser, kicker), ``defence`` (one frame per
cycle, also inside the macro mode's single step).

### Cost, measured

A 10-minute full match (2 x 300 s, 30,001 steps of 20 ms; ``full_match_v0`` defaults, the
scripted reference driving the left team against the medium built-in team, seed 1), drawn at
25 Hz (15,001 frames), measured with ``python -m soccerzoo.benchmark.watch --measure`` on a
shared 2-core Intel Xeon VM (one process, load average about 2.5 from other work; two runs,
2026-12-15):

| | wall time | .rrd size |
|---|---|---|
| not recorded | 24.9 s, 25.2 s | |
| recorded in columns (the default) | 27.5 s, 28.3 s (+11%: about 0.2 ms a frame) | 13,354,279 B (13.4 MB) |
| recorded row by row (``columnar=False``) | 39.7 s, 40.7 s (+60%: about 1 ms a frame) | 15,300,243 B (15.3 MB) |

Columns pay in time (``rr.send_columns`` every 1,000 frames instead of about five ``rr.log``
calls a frame) more than in size: the bulk is the players' boxes and heading arrows (22 x 52
bytes a frame), which no encoding shrinks much (``rerun rrd optimize`` gains under 1%).
Rewards and reward terms are logged only where they change (drawn as step lines, so the plot
is exact), which keeps 33 series of a match nearly free. Drawing every cycle
(``match_frame_cycles=1``, 50 Hz) makes the file about 1.8 times larger. A ``vsss_v0``
episode of 1,200 steps takes about 585 KB, a macro corner kick (about 440 cycles) about
180 KB; about 100 KB of each small file is per-episode overhead (static entities, styles,
the blueprint).
"""

from __future__ import annotations

from .blueprint import default_blueprint
from .reading import EpisodeRecording, ball_positions, read_recording
from .recorder import EpisodeLog, Recorder, RecordingConfig
from .scenes import ENTITIES, CornerKickScene, FullMatchScene, Scene, VSSSScene, scene_for
from .wrappers import BatchedWorldRecorder, RecordingWrapper, record_env

__all__ = [
    "RecordingConfig",
    "Recorder",
    "EpisodeLog",
    "RecordingWrapper",
    "BatchedWorldRecorder",
    "record_env",
    "default_blueprint",
    "read_recording",
    "ball_positions",
    "EpisodeRecording",
    "Scene",
    "VSSSScene",
    "FullMatchScene",
    "CornerKickScene",
    "scene_for",
    "ENTITIES",
]
