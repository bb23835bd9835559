"""The same input rules in every environment and both APIs (issue 15, "the same rules
everywhere" and "internal state exposed writable").

Seeds, calls before ``reset()``, batched actions, batched reset options, integer step
counters, and properties that hand out copies rather than the environment's own storage.
"""

from __future__ import annotations

import dataclasses
import warnings

import gymnasium
import numpy as np
import pytest
import torch

import soccerzoo.envs  # noqa: F401  (registers the Gymnasium ids)
from soccerzoo.envs import corner_kick_v0, full_match_v0, vsss_v0
from soccerzoo.envs.engine.validation import SEED_MAX

torch.set_num_threads(1)

# every way to build an environment that takes reset(seed=...): ParallelEnv, AEC, batched
# (each on its one backend, the compiled kernels), Gymnasium
FACTORIES = {
    "vsss-parallel": lambda: vsss_v0.parallel_env(),
    "vsss-aec": lambda: vsss_v0.env(),
    "full_match-parallel": lambda: full_match_v0.parallel_env(),
    "full_match-aec": lambda: full_match_v0.env(),
    "setplay-parallel": lambda: full_match_v0.parallel_env(control="setplay"),
    "setplay-aec": lambda: full_match_v0.env(control="setplay"),
    "corner_kick-parallel": lambda: corner_kick_v0.parallel_env(),
    "corner_kick-aec": lambda: corner_kick_v0.env(),
    "vsss-batched": lambda: vsss_v0.batched_env(2),
    "full_match-batched": lambda: full_match_v0.batched_env(2),
    "gymnasium-vsss": lambda: gymnasium.make("soccerzoo/VSSSAttacker-v0"),
    "gymnasium-full_match": lambda: gymnasium.make("soccerzoo/FullMatchPlayer-v0"),
    "gymnasium-setplay": lambda: gymnasium.make("soccerzoo/SetplaySelection-v0"),
}
# the ones whose reset is cheap enough to run twice in a test (the set-play selector's first
# reset plays up to the first decision)
QUICK = [name for name in FACTORIES if "setplay" not in name]
BATCHED = [name for name in FACTORIES if "batched" in name]


@pytest.fixture(scope="module")
def built():
    """One environment per factory, shared: refused calls must not change them anyway."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        envs = {name: make() for name, make in FACTORIES.items()}
    yield envs
    for env in envs.values():
        env.close()


def first_observation(env, seed):
    out = env.reset(seed=seed)
    obs = out[0] if isinstance(out, tuple) else None
    if obs is None:  # AEC: reset returns nothing
        obs = env.observe(env.agent_selection)
    if isinstance(obs, dict):
        return {k: np.asarray(v) for k, v in obs.items()}
    return np.asarray(obs)


def same(a, b) -> bool:
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)
    return np.array_equal(a, b)


# -- seeds -------------------------------------------------------------------------------------
@pytest.mark.parametrize("seed", [True, [1, 2], 1.5, "7", -1, np.float64(3.0)], ids=repr)
@pytest.mark.parametrize("name", FACTORIES)
def test_bad_seed_types_and_negative_seeds_are_refused(built, name, seed):
    with pytest.raises(ValueError, match=r"seed must"):
        built[name].reset(seed=seed)


@pytest.mark.parametrize("name", FACTORIES)
def test_seed_beyond_the_documented_range_is_refused_with_a_clear_message(built, name):
    with pytest.raises(ValueError, match=r"seed must lie in 0\.\.2\*\*63-1") as err:
        built[name].reset(seed=2**64)
    assert "Overflow" not in str(err.value)
    with pytest.raises(ValueError, match=r"seed must lie in"):
        built[name].reset(seed=SEED_MAX + 1)


@pytest.mark.parametrize("name", QUICK)
def test_numpy_integer_seeds_give_the_same_episode_as_python_integers(name):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        env = FACTORIES[name]()
        expected = first_observation(env, 3)
        assert same(first_observation(env, np.int64(3)), expected)
        assert same(first_observation(env, np.uint32(3)), expected)
        first_observation(env, SEED_MAX)  # the largest seed works on every generator
        env.close()


# -- calls before reset() ----------------------------------------------------------------------
STATEFUL = {
    "vsss-parallel": lambda: vsss_v0.parallel_env(),
    "vsss-aec": lambda: vsss_v0.env(),
    "full_match-parallel": lambda: full_match_v0.parallel_env(),
    "setplay-parallel": lambda: full_match_v0.parallel_env(control="setplay"),
    "corner_kick-parallel": lambda: corner_kick_v0.parallel_env(),
    "vsss-batched": lambda: vsss_v0.batched_env(2),
    "full_match-batched": lambda: full_match_v0.batched_env(2),
}


def raised(call, *args):
    try:
        call(*args)
    except Exception as err:  # noqa: BLE001 - the test compares what each call raises
        return err
    raise AssertionError(f"{call} did not raise before reset()")


def any_action(name: str, env):
    if "batched" in name:
        return np.zeros((2, env.num_agents, 2))
    if "aec" in name:
        return np.zeros(2, dtype=np.float32)
    return {}


@pytest.mark.parametrize("name", STATEFUL)
def test_state_before_reset_raises_as_step_does(name):
    env = STATEFUL[name]()
    state_error, step_error = raised(env.state), raised(env.step, any_action(name, env))
    assert type(state_error) is type(step_error)
    if "aec" not in name:  # PettingZoo's order-enforcing wrapper words the AEC errors itself
        assert isinstance(state_error, RuntimeError)
        assert str(state_error) == "state() called before reset(); call reset() first"
        assert "before reset()" in str(step_error) and str(step_error).endswith("call reset() first")
    env.close()


def test_action_mask_before_reset_raises_as_step_does():
    env = full_match_v0.batched_env(2)
    with pytest.raises(RuntimeError, match=r"^action_mask\(\) called before reset\(\); call reset\(\) first$"):
        env.action_mask()


# -- the corner kick after close() -------------------------------------------------------------
GOOD_CORNER = {"crosser": np.zeros(2, dtype=np.float32), "kicker": np.zeros(5, dtype=np.float32)}


def test_corner_kick_refuses_step_after_close():
    env = corner_kick_v0.parallel_env()
    env.reset(seed=0)
    env.close()
    with pytest.raises(RuntimeError, match="corner_kick_v0 was closed; create a new environment"):
        env.step(GOOD_CORNER)
    env.close()  # closing twice is harmless


def test_corner_kick_refuses_reset_after_close_before_checking_anything_else():
    env = corner_kick_v0.parallel_env()
    env.close()
    with pytest.raises(RuntimeError, match="was closed"):
        env.reset(seed=0)
    with pytest.raises(RuntimeError, match="was closed"):
        env.reset(seed=True)  # the closed client is the problem to report, not the seed


def test_corner_kick_state_after_close_is_the_last_state():
    env = corner_kick_v0.parallel_env()
    env.reset(seed=0)
    before = env.state()
    env.close()
    assert np.array_equal(env.state(), before)  # no pybullet call is needed


def test_corner_kick_aec_refuses_step_after_close():
    env = corner_kick_v0.env()
    env.reset(seed=0)
    env.close()
    env.step(GOOD_CORNER["crosser"])  # the AEC wrapper only buffers the first agent's action
    with pytest.raises(RuntimeError, match="was closed"):
        env.step(GOOD_CORNER["kicker"])


# -- ParallelEnv actions ---------------------------------------------------------------------
@pytest.mark.parametrize(
    "bad, message",
    [
        (np.array([True, False]), "'blue_0' must be real numbers"),
        (np.array([1 + 2j, 0.0]), "'blue_0' must be real numbers"),
        ([True, None], "'blue_0' must be real numbers"),
        (torch.tensor([True, False]), "'blue_0' must be real numbers"),
        (torch.tensor([0.5j, 0.0]), "'blue_0' must be real numbers"),
        (np.array(["0.5", "1"]), "'blue_0' is not numeric"),
    ],
    ids=["numpy-bool", "numpy-complex", "list-bool", "torch-bool", "torch-complex", "strings"],
)
def test_parallel_env_refuses_bool_complex_and_string_actions(bad, message):
    env = vsss_v0.parallel_env()
    env.reset(seed=0)
    with pytest.raises(ValueError, match=message):
        env.step({"blue_0": bad})


@pytest.mark.parametrize(
    "action",
    [np.array([1e39, -1e39]), torch.tensor([1e39, -1e39], dtype=torch.float64), [10**30, -(10**30)]],
    ids=["float64", "torch-float64", "python-int"],
)
def test_parallel_env_clips_huge_finite_actions(action):
    a, b = vsss_v0.parallel_env(), vsss_v0.parallel_env()
    a.reset(seed=2)
    b.reset(seed=2)
    out_a = a.step({"blue_0": action})
    out_b = b.step({"blue_0": np.array([1.0, -1.0])})
    assert np.array_equal(out_a[0]["blue_0"], out_b[0]["blue_0"]) and out_a[1] == out_b[1]


def test_parallel_env_accepts_bfloat16_tensors():
    a, b = vsss_v0.parallel_env(), vsss_v0.parallel_env()
    a.reset(seed=2)
    b.reset(seed=2)
    out_a = a.step({"blue_0": torch.tensor([0.5, -0.25], dtype=torch.bfloat16)})
    out_b = b.step({"blue_0": np.array([0.5, -0.25])})
    assert np.array_equal(out_a[0]["blue_0"], out_b[0]["blue_0"])


# -- batched actions ---------------------------------------------------------------------------
def batched(kind: str, **kwargs):
    if kind == "vsss":  # each batched env has one backend: the compiled kernels
        return vsss_v0.batched_env(3, **kwargs)
    return full_match_v0.batched_env(3, action_type="continuous", controlled=["left_9"], **kwargs)


ACTION_SIZE = {"vsss": 2, "full_match": 6}
KINDS = ["vsss", "full_match"]


def step_both(kind, action, reference):
    """One step of twin environments with ``action`` and ``reference``: both outputs."""
    a, b = batched(kind), batched(kind)
    a.reset(seed=5)
    b.reset(seed=5)
    return a.step(action), b.step(reference)


def assert_same_step(out_a, out_b):
    for x, y in zip(out_a[:4], out_b[:4]):
        assert torch.equal(x, y)


@pytest.mark.parametrize("container", ["numpy", "torch", "list"])
@pytest.mark.parametrize("kind", KINDS)
def test_batched_huge_finite_actions_are_clipped_not_called_infinite(kind, container):
    huge = np.full((3, 1, ACTION_SIZE[kind]), 1e39)
    huge[:, :, 1] = -1e39
    action = {"numpy": huge, "torch": torch.from_numpy(huge), "list": huge.tolist()}[container]
    assert_same_step(*step_both(kind, action, np.clip(huge, -1, 1).astype(np.float32)))


NOT_REAL = {
    "numpy-bool": (np.ones((3, 1, 2), dtype=bool), "must be real numbers"),
    "torch-bool": (torch.ones((3, 1, 2), dtype=torch.bool), "must be real numbers"),
    "numpy-complex": (np.ones((3, 1, 2), dtype=complex), "must be real numbers"),
    "torch-complex": (torch.ones((3, 1, 2), dtype=torch.complex64), "must be real numbers"),
    "strings": (np.full((3, 1, 2), "0.5"), "is not numeric"),
    "ragged": ([[[0.0, 0.0]], [[0.0]], [[0.0, 0.0]]], "is not numeric"),
}


@pytest.mark.parametrize("case", NOT_REAL)
def test_batched_bool_complex_and_string_actions_are_refused(case):
    env = batched("vsss")
    env.reset(seed=0)
    bad, message = NOT_REAL[case]
    with pytest.raises(ValueError, match=message):
        env.step(bad)


@pytest.mark.parametrize("kind", KINDS)
def test_batched_bfloat16_actions_are_accepted_on_every_backend(kind):
    values = torch.tensor([0.5, -0.25, 1.0, 0.0, -1.0, 0.75])[: ACTION_SIZE[kind]].expand(3, 1, -1)
    out = step_both(kind, values.to(torch.bfloat16), values.clone())
    assert_same_step(*out)


def test_batched_nan_actions_name_the_agent():
    env = full_match_v0.batched_env(2, action_type="continuous", controlled=["left_9", "left_3"])
    env.reset(seed=0)
    bad = torch.zeros(2, 2, 6, dtype=torch.float64)
    bad[1, 1, 4] = float("inf")
    with pytest.raises(ValueError, match=r"agents \['left_3'\] contain NaN or infinite"):
        env.step(bad)


DISCRETE_BAD = {
    "numpy-float": (np.full((2, 1), 3.0), r"must be integers in \[0, 16\), got dtype float64"),
    "torch-float": (torch.full((2, 1), 3.0), r"must be integers in \[0, 16\), got dtype float32"),
    "numpy-bool": (np.ones((2, 1), dtype=bool), "must be real numbers"),
    "torch-bool": (torch.ones((2, 1), dtype=torch.bool), "must be real numbers .* got dtype bool"),
    "negative": (np.array([[0], [-1]]), r"must lie in \[0, 16\); agents \['left_9'\] gave values in -1..0"),
    "too-large": (torch.tensor([[16], [2]]), r"must lie in \[0, 16\); agents \['left_9'\] gave values in 2..16"),
    "strings": (np.array([["1"], ["2"]]), "is not numeric"),
    "wrong-shape": (np.zeros((2, 2), dtype=int), r"shape \(2, 2\), expected \(2, 1\)"),
}


@pytest.mark.parametrize("case", DISCRETE_BAD)
def test_full_match_batched_discrete_actions_refuse_floats_bools_and_out_of_range(case):
    env = full_match_v0.batched_env(2, controlled=["left_9"])
    env.reset(seed=0)
    bad, message = DISCRETE_BAD[case]
    with pytest.raises(ValueError, match=message):
        env.step(bad)


def test_full_match_batched_discrete_actions_take_any_integer_dtype():
    outs = []
    for action in (np.array([[3], [9]], dtype=np.uint8), torch.tensor([[3], [9]], dtype=torch.int16), [[3], [9]]):
        env = full_match_v0.batched_env(2, controlled=["left_9"])
        env.reset(seed=0)
        for _ in range(3):
            out = env.step(action)
        outs.append(out[0])
    assert all(torch.equal(o, outs[0]) for o in outs)


# -- batched reset options -----------------------------------------------------------------------
def test_vsss_batched_reset_takes_the_difficulty_option():
    env = vsss_v0.batched_env(2)
    env.reset(seed=0, options={"difficulty": 0.25})
    assert torch.equal(env.difficulty, torch.full((2,), 0.25))
    env.reset(seed=0, options={"difficulty": [0.0, 1.0]})
    assert torch.equal(env.difficulty, torch.tensor([0.0, 1.0]))
    reference = vsss_v0.batched_env(2, difficulty=0.0)
    a, b = env.reset(seed=1, options={"difficulty": 0.0})[0], reference.reset(seed=1)[0]
    assert torch.equal(a, b)


@pytest.mark.parametrize(
    "make, options, message",
    [
        (lambda: vsss_v0.batched_env(2), {"level": 1}, r"vsss_v0 batched_env has no reset option\(s\) \['level'\]"),
        (lambda: vsss_v0.batched_env(2), {"difficulty": 2.0}, r"difficulty must (be|lie) in \[0, 1\]"),
        (lambda: vsss_v0.batched_env(2), [("difficulty", 0.5)], "options must be a dict or None, got list"),
        (lambda: full_match_v0.batched_env(2), {"side": 1}, r"no reset option\(s\) \['side'\]; its options are \[\]"),
    ],
    ids=["vsss-unknown", "vsss-bad-difficulty", "vsss-not-a-dict", "full_match-unknown"],
)
def test_batched_reset_refuses_unknown_or_bad_options_and_changes_nothing(make, options, message):
    env = make()
    env.reset(seed=0)
    before = env.state().clone()
    with pytest.raises(ValueError, match=message):
        env.reset(seed=1, options=options)
    assert torch.equal(env.state(), before)


def test_full_match_batched_reset_takes_empty_options():
    a, b = full_match_v0.batched_env(2), full_match_v0.batched_env(2)
    assert torch.equal(a.reset(seed=4, options={})[0], b.reset(seed=4, options=None)[0])


# -- step counters -------------------------------------------------------------------------------
LIMIT = 2**24 + 3  # a float32 counter stops at 2**24 and would never reach it


def set_steps(env, value):
    steps = env.simulation.state.steps
    steps[...] = value
    assert int(steps.reshape(-1)[0]) == value  # the counter holds it exactly (an integer array)


def test_vsss_batched_truncates_at_max_cycles_beyond_2_24():
    env = vsss_v0.batched_env(2, max_cycles=LIMIT, difficulty=0.0)
    env.reset(seed=0)
    set_steps(env, LIMIT - 2)
    assert not env.step(torch.zeros(2, 1, 2))[3].any()
    _, _, terminated, truncated, info = env.step(torch.zeros(2, 1, 2))
    assert (truncated | terminated).all() and truncated.any()
    assert info["episode_length"].dtype == torch.int64
    assert int(info["episode_length"][truncated][0]) == LIMIT


def test_vsss_parallel_env_truncates_at_max_cycles_beyond_2_24():
    env = vsss_v0.parallel_env(max_cycles=np.int64(LIMIT), difficulty=0.0)
    env.reset(seed=0)
    set_steps(env, LIMIT - 2)
    still = np.zeros(2, dtype=np.float32)
    assert not env.step({"blue_0": still})[3]["blue_0"]
    assert env.step({"blue_0": still})[3]["blue_0"]
    assert env.agents == []


def test_vsss_state_reports_the_elapsed_fraction_from_the_integer_counter():
    env = vsss_v0.parallel_env(max_cycles=LIMIT)
    env.reset(seed=0)
    set_steps(env, LIMIT - 1)
    assert env.state()[-1] == np.float32((LIMIT - 1) / LIMIT)


def test_full_match_clock_counters_are_integers():
    # the world arrays are float64 (one layout for the kernels), which holds every integer up to
    # 2**53 exactly: the counters count on beyond 2**24, where a float32 counter would stop
    env = full_match_v0.batched_env(2)
    env.reset(seed=0)
    s = env.simulation.state
    names = ("cycles", "play_cycles", "mode")
    assert all(np.asarray(getattr(s, name)).dtype in (np.float64, np.int64) for name in names)
    env.step(torch.zeros(2, 11, dtype=torch.int64))  # kicked off: the match clock runs
    for name in names:
        values = np.asarray(getattr(s, name))
        assert np.array_equal(values, np.round(values)), name  # whole numbers
    s.cycles[...] = LIMIT - 2
    env.step(torch.zeros(2, 11, dtype=torch.int64))
    assert s.cycles.tolist() == [LIMIT - 1] * 2  # exactly one more
    # the match clock that far ends the match, which the batched env restarts at once: in the
    # ParallelEnv (the same simulation, one world, no automatic restart) it stays to be read
    single = full_match_v0.parallel_env(controlled=["left_9"])
    single.reset(seed=0)
    single.step({"left_9": 0})
    clock = single.simulation.state.play_cycles
    clock[...] = LIMIT - 2
    single.step({"left_9": 0})
    assert clock.tolist() == [LIMIT - 1]


# -- internal state exposed writable -------------------------------------------------------------
def test_batched_difficulty_property_is_a_copy():
    env = vsss_v0.batched_env(4)
    env.difficulty.fill_(float("nan"))
    assert torch.equal(env.difficulty, torch.ones(4))
    obs, _ = env.reset(seed=0)
    assert torch.isfinite(obs).all()


@pytest.mark.parametrize(
    "bad, message",
    [
        (torch.full((4,), float("nan")), "finite and in"),
        (np.array([0.5, 0.5, 0.5, 1.5]), "finite and in"),
        (np.zeros(3), r"shape \(4,\), got \(3,\)"),
        (np.zeros((4, 1)), r"shape \(4,\), got \(4, 1\)"),
        (True, "difficulty must be"),
        (np.ones(4, dtype=bool), "must be real numbers"),
        ("hard", "is not numeric"),
        (float("inf"), "difficulty must be finite"),
    ],
    ids=["nan", "above-1", "short", "2d", "bool", "bool-array", "string", "inf"],
)
def test_batched_set_difficulty_validates_and_keeps_the_old_value(bad, message):
    env = vsss_v0.batched_env(4, difficulty=0.5)
    with pytest.raises(ValueError, match=message):
        env.set_difficulty(bad)
    assert torch.equal(env.difficulty, torch.full((4,), 0.5))


def test_batched_set_difficulty_takes_numpy_scalars_0d_tensors_and_bfloat16():
    env = vsss_v0.batched_env(4)
    env.set_difficulty(np.float32(0.25))
    assert torch.equal(env.difficulty, torch.full((4,), 0.25))
    env.set_difficulty(torch.tensor([0.0, 0.5, 0.75, 1.0], dtype=torch.bfloat16))
    assert torch.equal(env.difficulty, torch.tensor([0.0, 0.5, 0.75, 1.0]))
    env.set_difficulty(torch.tensor(0.75))  # a 0-d tensor is a number
    assert torch.equal(env.difficulty, torch.full((4,), 0.75))
    with pytest.raises(ValueError, match="difficulty must"):
        env.set_difficulty(np.array(1.5))


def spoil(x):
    """Overwrite every tensor in an output (tensors, dicts of them) with NaN, in place."""
    if isinstance(x, dict):
        for v in x.values():
            spoil(v)
    elif isinstance(x, torch.Tensor):
        if x.is_floating_point():
            x.fill_(float("nan"))
        else:
            x.fill_(1)


@pytest.mark.parametrize("kind", KINDS)
def test_batched_outputs_do_not_alias_the_worlds(kind):
    """Writing into everything an environment returned (reset, step, state, difficulty)
    changes nothing: the next steps equal an untouched twin's."""
    a, b = batched(kind), batched(kind)
    action = torch.full((3, 1, ACTION_SIZE[kind]), 0.5)
    outputs = a.reset(seed=7)
    b.reset(seed=7)
    for _ in range(3):
        for part in outputs:
            spoil(part)
        spoil(a.state())
        if kind == "vsss":
            spoil(a.difficulty)
        outputs = a.step(action)
        assert_same_step(outputs, b.step(action))
    assert torch.equal(a.state(), b.state())


def test_full_match_batched_action_masks_are_copies():
    env = full_match_v0.batched_env(2)
    env.reset(seed=0)
    mask = env.action_mask()
    expected = mask.clone()
    mask.fill_(0)
    env.step(torch.zeros(2, 11, dtype=torch.int64))[4]["action_mask"].fill_(0)
    fresh = full_match_v0.batched_env(2)
    fresh.reset(seed=0)
    fresh.step(torch.zeros(2, 11, dtype=torch.int64))
    assert torch.equal(env.action_mask(), fresh.action_mask()) and expected.any()


def test_selection_infos_hand_out_copies_of_the_selector_mask():
    env = full_match_v0.parallel_env(control="setplay")
    selector = env._selectors[0]
    selector.mask = np.zeros(env.num_clusters, dtype=np.int8)
    selector.mask[:3] = 1
    info = env._infos(done=False)["left_selector"]
    info["action_mask"][:] = 1  # a user "allowing" every cluster must not change what the env allows
    assert selector.mask.sum() == 3


# -- NumPy integers wherever Python integers are accepted -------------------------------------------
@pytest.mark.parametrize(
    "make",
    [
        lambda: vsss_v0.parallel_env(max_cycles=np.int64(5), substeps=np.int32(2)),
        lambda: vsss_v0.batched_env(np.int64(2), max_cycles=np.uint16(5)),
        lambda: full_match_v0.parallel_env(k_nearest=np.int64(3), cycles_per_step=np.uint8(2)),
        lambda: full_match_v0.batched_env(np.uint32(2), k_nearest=np.int8(3)),
        lambda: corner_kick_v0.parallel_env(n_defenders=np.int64(2), goalkeeper=True, side=np.int64(-1)),
    ],
    ids=["vsss-parallel", "vsss-batched", "full_match-parallel", "full_match-batched", "corner_kick"],
)
def test_numpy_integers_are_accepted_as_integer_arguments(make):
    env = make()
    for f in dataclasses.fields(env.config):  # stored as Python ints: configs are saved as TOML
        assert not isinstance(getattr(env.config, f.name), np.integer), f.name
    env.reset(seed=np.int64(1))


def test_numpy_integer_discrete_actions_are_accepted_by_the_parallel_envs():
    env = full_match_v0.parallel_env(controlled=["left_9"])
    env.reset(seed=0)
    env.step({"left_9": np.int64(3)})
    env.step({"left_9": np.uint32(3)})
    with pytest.raises(ValueError, match="must be an integer skill index"):
        env.step({"left_9": np.float64(3.0)})
    with pytest.raises(ValueError, match="must be an integer skill index"):
        env.step({"left_9": np.bool_(True)})


def test_gymnasium_action_masks_do_not_follow_writes_into_the_info():
    env = gymnasium.make("soccerzoo/FullMatchPlayer-v0", half_time_s=10.0)
    _, info = env.reset(seed=0)
    expected = env.unwrapped.action_masks()
    info["action_mask"][:] = 1 - info["action_mask"]
    assert np.array_equal(env.unwrapped.action_masks(), expected)
    env.unwrapped.action_masks()[:] = False  # the returned array is a copy too
    assert np.array_equal(env.unwrapped.action_masks(), expected)


def test_numpy_integer_world_indices_are_accepted():
    batch = full_match_v0.batched_env(2)
    batch.reset(seed=0)
    assert batch.statistics(np.int64(1)) == batch.statistics(1)
    with pytest.raises(ValueError, match=r"world must be an integer in 0\.\.1, got np\.int64\(2\)"):
        batch.statistics(np.int64(2))
    with pytest.raises(ValueError, match=r"world must be an integer in 0\.\.1, got True"):
        batch.statistics(True)


@pytest.mark.parametrize(
    "make, backend",
    [(vsss_v0.batched_env, "auto"), (full_match_v0.batched_env, "auto"), (full_match_v0.batched_env, "numba")],
    ids=["vsss", "full_match-auto", "full_match-numba"],
)
@pytest.mark.parametrize("num_envs", [10**12, 2**64])
def test_a_batch_too_large_to_allocate_is_refused_naming_num_envs(make, backend, num_envs):
    # refused before anything is allocated: no MemoryError, no torch allocator or overflow error
    with pytest.raises(ValueError, match=r"num_envs must be an integer in 1\.\.16777216"):
        make(num_envs, backend=backend)


@pytest.mark.parametrize("make", [vsss_v0.batched_env, full_match_v0.batched_env], ids=["vsss", "full_match"])
@pytest.mark.parametrize("device", ["gpu", "cpu\x00", "cpu\n", 1.5])
def test_a_bad_device_is_refused_naming_the_device(make, device):
    with pytest.raises(ValueError, match=r"device must name a torch device"):
        make(2, device=device)


def test_unknown_reward_weights_list_only_the_weights():
    with pytest.raises(ValueError, match=r"unknown reward weights \['BOUNDS'\]; weights are \['[a-z_]+'") as err:
        vsss_v0.parallel_env(reward_weights={"BOUNDS": 1.0})
    assert "BOUNDS'," not in str(err.value).split("weights are")[1]
