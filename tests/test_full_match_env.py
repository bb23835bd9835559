"""full_match_v0 as a PettingZoo environment and as a batched one: API, spaces, control, input
checks, determinism, rewards, infos, and a whole match of built-in teams."""

from __future__ import annotations

import numpy as np
import pettingzoo
import pytest
import torch
from pettingzoo.test import api_test, parallel_api_test, parallel_seed_test

import soccerzoo.envs  # noqa: F401  (registers the environments)
from soccerzoo.envs import full_match_v0
from soccerzoo.envs.full_match.config import AGENTS, SKILLS, FullMatchConfig, PlayMode
from soccerzoo.envs.full_match.full_match import MODE_NAMES
from soccerzoo.envs.full_match.observations import STATE_SIZE, observation_size
from soccerzoo.envs.full_match.simulation import FullMatchSimulation
from soccerzoo.envs.full_match.state import EVENTS

pytestmark = [
    pytest.mark.filterwarnings("ignore:.*ignores reset options"),
    pytest.mark.filterwarnings("ignore:We recommend agents to be named"),
]

SHORT = {"half_time_s": 6.0}  # 600 cycles per match: every phase of a match, quickly


def random_actions(env, rng):
    return {a: env.action_space(a).sample() for a in env.agents} if rng is None else {
        a: (int(rng.integers(len(SKILLS))) if env.config.action_type == "discrete" else
            rng.uniform(-1, 1, 6).astype(np.float32)) for a in env.agents}  # fmt: skip


def run(env, seed, steps, action_seed=0):
    rng = np.random.default_rng(action_seed)
    obs, _ = env.reset(seed=seed)
    trace = [np.stack([obs[a] for a in env.agents])]
    rewards = []
    for _ in range(steps):
        if not env.agents:
            break
        obs, rew, term, trunc, infos = env.step(random_actions(env, rng))
        trace.append(np.stack(list(obs.values())))
        rewards.append(list(rew.values()))
    return np.concatenate([t.ravel() for t in trace]), np.asarray(rewards)


@pytest.mark.parametrize("kwargs", [{}, {"action_type": "continuous"}, {"controlled": ["left_3", "right_9"]}])
def test_parallel_api(kwargs):
    parallel_api_test(full_match_v0.parallel_env(**SHORT, **kwargs), num_cycles=700)


def test_aec_api_and_seeds():
    api_test(full_match_v0.env(**SHORT), num_cycles=300)
    parallel_seed_test(lambda: full_match_v0.parallel_env(**SHORT))


def test_registry_and_spaces():
    env = pettingzoo.make("parallel", "soccerzoo/full-match-v0") if hasattr(pettingzoo, "make") else None
    env = env or full_match_v0.parallel_env()
    assert env.possible_agents == list(AGENTS[:11])
    assert env.observation_space("left_0").shape == (observation_size(4),) == (66,)
    assert env.action_space("left_0").n == len(SKILLS) == 16
    assert env.state_space.shape == (STATE_SIZE,) == (185,)
    cont = full_match_v0.parallel_env(action_type="continuous", controlled="all", k_nearest=2)
    assert cont.possible_agents == list(AGENTS) and cont.action_space("right_4").shape == (6,)
    assert cont.observation_space("right_4").shape == (42 + 12,)
    assert full_match_v0.parallel_env(controlled="right").possible_agents == list(AGENTS[11:])
    # the PettingZoo tables open the docs of both environments (per-player control, set-play selection)
    assert full_match_v0.__doc__.count("| Agents |") == 4
    assert full_match_v0.__doc__.count("# Full match (11 v 11)") == 1
    assert full_match_v0.__doc__.count("# Full match: set-play selection") == 1


def test_observations_and_state_in_bounds():
    env = full_match_v0.parallel_env(controlled="all", **SHORT)
    obs, infos = env.reset(seed=3)
    rng = np.random.default_rng(1)
    for _ in range(400):
        for a, o in obs.items():
            assert o.dtype == np.float32 and o.shape == (66,) and np.all(np.abs(o) <= 1.0), a
        state = env.state()
        assert state.shape == (185,) and np.all(np.abs(state) <= 1.0)
        obs, *_ = env.step(random_actions(env, rng))
    # the right team sees the world turned by 180 degrees: at the kick-off both goalkeepers are at x/15 ~ -0.95
    obs, _ = env.reset(seed=3)
    assert obs["left_0"][0] == pytest.approx(obs["right_0"][0]) and obs["left_0"][0] < -0.9


def test_same_seed_same_match_and_other_seed_differs():
    for kwargs in ({}, {"action_type": "continuous"}):
        a, ra = run(full_match_v0.parallel_env(half_time_s=20.0, **kwargs), seed=5, steps=2000)
        b, rb = run(full_match_v0.parallel_env(half_time_s=20.0, **kwargs), seed=5, steps=2000)
        c, _ = run(full_match_v0.parallel_env(half_time_s=20.0, **kwargs), seed=6, steps=2000)
        assert np.array_equal(a, b) and np.array_equal(ra, rb)
        assert a.shape != c.shape or not np.array_equal(a, c)


def test_bad_input_is_refused_with_a_clear_error():
    env = full_match_v0.parallel_env(**SHORT)
    env.reset(seed=0)
    good = {a: 0 for a in env.agents}
    for bad, match in (
        ({**good, "left_0": 16}, r"\[0, 16\)"),
        ({**good, "left_0": -1}, r"\[0, 16\)"),
        ({**good, "left_0": 1.5}, "integer"),
        ({**good, "left_0": True}, "integer"),
        ({**good, "left_0": "shoot"}, "integer"),
        ({**good, "right_0": 0}, "unknown"),
        ({a: 0 for a in env.agents[1:]}, "no action"),
        ([0] * 11, "dict"),
    ):
        with pytest.raises(ValueError, match=match):
            env.step(bad)
    env.step(good)  # the refused steps changed nothing: the environment still runs
    cont = full_match_v0.parallel_env(action_type="continuous", **SHORT)
    cont.reset(seed=0)
    zero = {a: np.zeros(6, np.float32) for a in cont.agents}
    for bad, match in (({**zero, "left_2": np.full(6, np.nan)}, "NaN"), ({**zero, "left_2": np.zeros(5)}, "shape")):
        with pytest.raises(ValueError, match=match):
            cont.step(bad)
    for kwargs, err in (
        ({"opponent": "champion"}, ValueError),
        ({"team": "x"}, ValueError),
        ({"half_time_s": -1.0}, ValueError),
        ({"half_time_s": float("nan")}, ValueError),
        ({"controlled": ["left_11"]}, ValueError),
        ({"controlled": ["left_1", "left_1"]}, ValueError),
        ({"controlled": []}, ValueError),
        ({"action_type": "joints"}, ValueError),
        ({"k_nearest": 0}, ValueError),
        ({"cycles_per_step": 0}, ValueError),
        ({"shaping": float("inf")}, ValueError),
        ({"speed": 2}, TypeError),
    ):
        with pytest.raises(err):
            full_match_v0.parallel_env(**kwargs)
    with pytest.raises(RuntimeError, match="reset"):
        full_match_v0.parallel_env().step({})


def test_continuous_actions_are_clipped():
    a, _ = run_fixed(np.full(6, 1.0, np.float32))
    b, _ = run_fixed(np.full(6, 7.5, np.float32))
    assert np.array_equal(a, b)


def run_fixed(action):
    env = full_match_v0.parallel_env(action_type="continuous", **SHORT)
    obs, _ = env.reset(seed=2)
    out = []
    for _ in range(100):
        obs, *_ = env.step({a: action for a in env.agents})
        out.append(np.stack(list(obs.values())))
    return np.stack(out), None


def test_infos_play_modes_masks_and_match_statistics():
    env = full_match_v0.parallel_env(**SHORT)
    obs, infos = env.reset(seed=1)
    assert env.details["left_0"]["play_mode"] == "BeforeKickOff"
    assert env.details["left_0"]["action_mask"].shape == (16,)
    seen_modes, seen_events = set(), set()
    rng = np.random.default_rng(0)
    last = None
    while env.agents:
        obs, rew, term, trunc, infos = env.step(random_actions(env, rng))
        info = env.details["left_0"]
        seen_modes.add(info["play_mode"])
        seen_events.update(info["events"])
        assert info["play_mode"] in MODE_NAMES and set(info["reward_terms"]) == {"goal", "ball_progress"}
        mask = info["action_mask"]
        assert mask.dtype == np.int8 and mask[SKILLS.index("idle")] == 1
        last = dict(env.details)
    assert {"KickOff_Left", "KickOff_Right"} & seen_modes and "PlayOn" in seen_modes and "GameOver" in seen_modes
    assert {"kick_off", "half_time", "game_over"} <= seen_events
    match = last["left_0"]["match"]
    assert set(match) >= {"goals", "possession", "shots", "passes", "events", "ball_positions"}
    assert match["ball_positions"].shape == (120, 2)  # every 0.1 s of 12 s
    assert match["possession"]["left"] + match["possession"]["right"] == pytest.approx(1.0)
    assert last["left_0"]["score"] == (match["goals"]["left"], match["goals"]["right"])


def test_goal_rewards_both_teams():
    env = full_match_v0.parallel_env(controlled="all", shaping=0.5, **SHORT)
    env.reset(seed=0)
    s = env.unwrapped._sim.state
    s.mode[:] = PlayMode.PLAY_ON
    s.bx[:], s.by[:], s.bz[:], s.bvx[:] = 15.02, 0.2, 0.042, 3.0  # rolling into the right team's goal
    obs, rew, *_, infos = env.step({a: 0 for a in env.agents})
    assert rew["left_3"] == pytest.approx(1.0 + env.details["left_3"]["reward_terms"]["ball_progress"])
    assert rew["right_3"] == pytest.approx(-1.0 + env.details["right_3"]["reward_terms"]["ball_progress"])
    progress = {a: env.details[a]["reward_terms"]["ball_progress"] for a in ("left_3", "right_3")}
    assert progress["left_3"] > 0 > progress["right_3"]
    assert env.details["left_0"]["events"] == ["goal"] and env.details["left_0"]["score"] == (1, 0)
    assert env.details["right_0"]["score"] == (0, 1)


def test_render_rgb_array():
    env = full_match_v0.parallel_env(render_mode="rgb_array", **SHORT)
    env.reset(seed=0)
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3
    assert len(np.unique(frame.reshape(-1, 3), axis=0)) > 4  # pitch, lines, two teams, ball


# A whole 10-minute match (30,000 cycles) takes a few seconds on the compiled kernels, so it runs
# by default; test_infos_play_modes_masks_and_match_statistics checks the same statistics on a
# short match through the ParallelEnv.
def test_a_whole_match_of_builtin_teams_has_consistent_statistics():
    """Goals in the statistics equal the score; every restart follows its rule event."""
    cfg = FullMatchConfig(controlled=(), half_time_s=300.0, team="medium", opponent="strong")
    sim = FullMatchSimulation(cfg, 1)
    sim.seed(11)
    sim.reset()
    restarts = {PlayMode.KICK_IN_LEFT: "kick_in", PlayMode.KICK_IN_RIGHT: "kick_in",
                PlayMode.CORNER_KICK_LEFT: "corner_kick", PlayMode.CORNER_KICK_RIGHT: "corner_kick",
                PlayMode.GOAL_KICK_LEFT: "goal_kick", PlayMode.GOAL_KICK_RIGHT: "goal_kick",
                PlayMode.FREE_KICK_LEFT: "free_kick", PlayMode.FREE_KICK_RIGHT: "free_kick",
                PlayMode.KICK_OFF_LEFT: "kick_off", PlayMode.KICK_OFF_RIGHT: "kick_off",
                PlayMode.GOAL_LEFT: "goal", PlayMode.GOAL_RIGHT: "goal"}  # fmt: skip
    mode = int(sim.state.mode[0])
    entered = {name: 0 for name in set(restarts.values())}
    goals = 0.0
    cycles = 0
    while True:
        res = sim.step()
        cycles += 1
        new = int(sim.state.mode[0])
        goals += abs(float(res.scored[0]))
        if new != mode and new in restarts:
            name = restarts[PlayMode(new)]
            assert res.events[0, EVENTS.index(name)] > 0, f"{PlayMode(new).name} entered without a {name} event"
            entered[name] += 1
        mode = new
        if res.done[0]:
            break
    stats = sim.statistics(0)
    assert cycles == 30000 + 1  # BeforeKickOff, then 600 s of play
    assert stats["time"] == pytest.approx(600.0)
    assert stats["goals"]["left"] + stats["goals"]["right"] == goals == stats["events"]["goal"]
    # the two halves and after each goal, but for goals within the 3 s pause of half time or the end
    assert 0 <= 2 + stats["events"]["goal"] - stats["events"]["kick_off"] <= 2
    assert entered["kick_off"] == stats["events"]["kick_off"]
    assert stats["events"]["half_time"] == 1 and stats["events"]["game_over"] == 1
    for name in ("kick_in", "corner_kick", "free_kick"):
        assert entered[name] == stats["events"][name]
    assert entered["goal_kick"] == stats["events"]["goal_kick"]
    assert stats["goals"]["right"] > stats["goals"]["left"]  # the strong team wins
    assert stats["shots"]["right"] >= stats["goals"]["right"]


# -- the batched API ------------------------------------------------------------------------


@pytest.mark.parametrize("action_type", ["discrete", "continuous"])
def test_batched_shapes_autoreset_and_final_obs(action_type):
    env = full_match_v0.batched_env(6, action_type=action_type, controlled="all", half_time_s=1.0)
    obs, _ = env.reset(seed=0)
    assert obs.shape == (6, 22, 66) and isinstance(obs, torch.Tensor)
    gen = torch.Generator().manual_seed(0)
    done_seen = False
    for _ in range(110):
        if action_type == "discrete":
            act = torch.randint(0, 16, (6, 22), generator=gen)
        else:
            act = torch.rand((6, 22, 6), generator=gen) * 2 - 1
        obs, rew, term, trunc, info = env.step(act)
        assert rew.shape == (6, 22) and term.shape == (6,) and not trunc.any()
        assert torch.all(obs.abs() <= 1.0)
        if term.any():
            done_seen = True
            w = int(term.nonzero()[0, 0])
            # the finished world restarted: BeforeKickOff observations differ from the final ones
            assert not torch.equal(obs[w], info["final_obs"][w])
            final = info["final"]
            assert final["events_game_over"][w] == 1 and final["events_half_time"][w] == 1
            assert final["goals_left"][w] + final["goals_right"][w] == final["events_goal"][w]
        if action_type == "discrete":
            assert info["action_mask"].shape == (6, 22, 16)
    assert done_seen  # 1 s halves: 101 cycles per match
    assert env.state().shape == (6, 185)
    frame = env.render(3)
    assert frame.ndim == 3


def test_batched_bad_input():
    env = full_match_v0.batched_env(4, controlled="left")
    env.reset(seed=0)
    with pytest.raises(ValueError, match="shape"):
        env.step(torch.zeros((4, 10), dtype=torch.long))
    with pytest.raises(ValueError, match="integers"):
        env.step(torch.zeros((4, 11)))
    with pytest.raises(ValueError, match=r"\[0, 16\)"):
        env.step(torch.full((4, 11), 16))
    cont = full_match_v0.batched_env(4, action_type="continuous")
    cont.reset(seed=0)
    bad = torch.zeros((4, 11, 6))
    bad[1, 3, 2] = float("nan")
    with pytest.raises(ValueError, match="left_3"):
        cont.step(bad)
    for kwargs in ({"num_envs": 0}, {"num_envs": 2, "backend": "jax"}, {"num_envs": 2, "backend": "torch"},
                   {"num_envs": 2, "opponent": "x"}):  # fmt: skip
        with pytest.raises(ValueError):
            full_match_v0.batched_env(**kwargs)
    with pytest.raises(ValueError, match="world"):
        env.render(4)


def test_batched_same_seed_same_trajectories():
    def trace(seed):
        env = full_match_v0.batched_env(8, controlled=["left_9"], half_time_s=30.0)
        obs, _ = env.reset(seed=seed)
        gen = torch.Generator().manual_seed(1)
        out = [obs.clone()]
        for _ in range(1500):
            obs, rew, *_ = env.step(torch.randint(0, 16, (8, 1), generator=gen))
            out.append(obs.clone())
        return torch.stack(out)

    a, b = trace(4), trace(4)
    assert torch.equal(a, b) and not torch.equal(a, trace(5))
    # worlds of one batch play different matches
    assert not torch.equal(a[:, 0], a[:, 1])


def test_batched_env_plays_the_rules_in_every_world():
    env = full_match_v0.batched_env(16, controlled=["left_0"], half_time_s=5.0)
    env.reset(seed=0)
    for _ in range(375):  # into the second half
        env.step(torch.zeros((16, 1), dtype=torch.long))
    totals = {e: sum(env.statistics(w)["events"][e] for w in range(16)) for e in EVENTS}
    assert totals["half_time"] == 16 and totals["game_over"] == 0
    for w in range(16):
        events = env.statistics(w)["events"]
        # a kick-off for each half and after each goal, unless its 3 s pause is still running
        # (or ran into half time, whose kick-off replaces it)
        assert 0 <= 2 + events["goal"] - events["kick_off"] <= 1
    assert all(env.statistics(w)["time"] == pytest.approx(7.48) for w in range(16))


# -- found in review ------------------------------------------------------------------------


def test_a_reused_environment_replays_a_seed_exactly():
    fresh, _ = run(full_match_v0.parallel_env(half_time_s=20.0), seed=0, steps=600)
    env = full_match_v0.parallel_env(half_time_s=20.0)
    run(env, seed=999, steps=7)  # an earlier episode of another length
    again, _ = run(env, seed=0, steps=600)
    assert np.array_equal(fresh, again)
    batch = full_match_v0.batched_env(3, half_time_s=20.0)
    first = [batch.reset(seed=4)[0]] + [batch.step(torch.full((3, 11), 9))[0] for _ in range(300)]
    batch.reset(seed=5)
    [batch.step(torch.zeros((3, 11), dtype=torch.long)) for _ in range(13)]
    second = [batch.reset(seed=4)[0]] + [batch.step(torch.full((3, 11), 9))[0] for _ in range(300)]
    assert all(torch.equal(a, b) for a, b in zip(first, second))


def test_a_goal_kick_whose_ball_stays_in_the_area_ends_by_a_drop_ball():
    env = full_match_v0.parallel_env(controlled="all", **{"half_time_s": 60.0})
    env.reset(seed=0)
    sim = env.unwrapped._sim
    s = sim.state
    s.mode[:], s.mode_time[:], s.taker[:] = PlayMode.GOAL_KICK_LEFT, 2.0, 1  # taken, ball still in the area
    s.bx[:], s.by[:], s.bz[:] = -14.0, 0.0, 0.042
    s.spot_x[:], s.spot_y[:] = -14.0, 0.0
    modes = []
    for _ in range(800):  # 16 s of everybody idle
        *_, infos = env.step({a: 0 for a in env.agents})
        modes.append(env.details["left_0"]["play_mode"])
    assert modes[0] == "goal_kick_left" and modes[-1] == "PlayOn"
    assert s.events["drop_ball"][0] == 1


def test_the_builtin_team_does_not_move_its_learning_players():
    env = full_match_v0.parallel_env(controlled=["left_0"], half_time_s=60.0)
    env.reset(seed=0)
    s = env.unwrapped._sim.state
    s.mode[:] = PlayMode.PLAY_ON
    s.x[:], s.y[:] = -3.0, 0.0  # everybody out of the way, the keeper on its line
    s.x[0], s.y[0], s.h[0] = -14.5, 0.0, 0.0
    s.bx[:], s.by[:], s.bvx[:], s.bvy[:] = -11.0, 0.0, -9.0, 0.25  # a shot passing beside the keeper
    for _ in range(4):
        env.step({"left_0": 0})
        assert s.down[0, 0] == 0.0 and abs(s.y[0, 0]) < 0.05  # idle: it neither dives nor falls


def test_players_stay_within_a_metre_of_the_pitch():
    env = full_match_v0.parallel_env(controlled=["left_9"], half_time_s=60.0)
    env.reset(seed=0)
    s = env.unwrapped._sim.state
    for _ in range(1500):  # 30 s walking north
        env.step({"left_9": SKILLS.index("move_n")})
    assert 10.0 < s.y[9, 0] <= 11.0 + 1e-9


def test_batched_clips_huge_finite_actions_and_refuses_odd_ones():
    env = full_match_v0.batched_env(2, action_type="continuous", half_time_s=20.0)
    env.reset(seed=0)
    a = env.step(np.full((2, 11, 6), 1e300))[0]
    env.reset(seed=0)
    b = env.step(np.ones((2, 11, 6)))[0]
    assert torch.equal(a, b)
    for bad in (np.full((2, 11, 6), "1"), np.zeros((2, 11, 6), complex), torch.zeros((2, 11, 6), dtype=torch.bool)):
        with pytest.raises(ValueError, match="real numbers"):
            env.step(bad)
    disc = full_match_v0.batched_env(np.int64(2), half_time_s=20.0)
    disc.reset(seed=np.int64(3))
    for bad in (torch.zeros((2, 11), dtype=torch.bool), np.full((2, 11), 2**63 + 3, dtype=np.uint64),
                np.array([[None] * 11] * 2)):  # fmt: skip
        with pytest.raises(ValueError):
            disc.step(bad)


def test_bad_seeds_options_and_huge_actions_are_refused_clearly():
    env = full_match_v0.parallel_env(**SHORT)
    for seed in (-1, True, 1.5, [1, 2], np.array(3)):
        with pytest.raises(ValueError, match="seed"):
            env.reset(seed=seed)
    for options in ("string", [1], 5):
        with pytest.raises(ValueError, match="options"):
            env.reset(seed=0, options=options)
    env.reset(seed=np.int64(2))
    for bad in (10**30, np.uint64(2**63 + 3)):
        with pytest.raises(ValueError, match=r"\[0, 16\)"):
            env.step({**{a: 0 for a in env.agents}, "left_4": bad})
    cont = full_match_v0.parallel_env(action_type="continuous", **SHORT)
    cont.reset(seed=0)
    with pytest.raises(ValueError, match="left_1"):
        cont.step({**{a: np.zeros(6) for a in cont.agents}, "left_1": [10**400, 0, 0, 0, 0, 0]})


def test_heat_map_samples_every_tenth_of_a_second_whatever_the_step():
    for cycles_per_step in (1, 3, 7):
        env = full_match_v0.parallel_env(cycles_per_step=cycles_per_step, half_time_s=2.0)
        env.reset(seed=0)
        infos = {}
        while env.agents:
            *_, infos = env.step({a: 0 for a in env.agents})
        positions = env.details["left_0"]["match"]["ball_positions"]
        assert positions.shape == (40, 2)  # 2 x 2 s
