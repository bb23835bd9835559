"""soccerzoo.baselines.metrics: every metric against hand-computed values, the bootstrap's properties, bad input."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import scipy.stats

from soccerzoo.baselines import metrics as m
from soccerzoo.baselines.metrics import EpisodeRecord, Interval

# --------------------------------------------------------------------------------------------------------------------
# summarise_episodes
# --------------------------------------------------------------------------------------------------------------------

MATCHES = [
    EpisodeRecord(ret=1.0, length=10, success=True, time_to_goal=2.0, goals_for=2, goals_against=1),  # win
    EpisodeRecord(ret=3.0, length=20, success=False, time_to_goal=None, goals_for=0, goals_against=0),  # draw
    EpisodeRecord(ret=-1.0, length=30, success=True, time_to_goal=4.0, goals_for=1, goals_against=3),  # loss
    EpisodeRecord(ret=5.0, length=40, success=None, time_to_goal=None, goals_for=1, goals_against=0),  # win
]


def test_summarise_matches_by_hand():
    s = m.summarise_episodes(MATCHES, final_difficulty=0.75)
    assert s["episodes"] == 4
    # returns 1, 3, -1, 5: mean 8/4 = 2
    assert s["return_mean"] == pytest.approx(2.0)
    # deviations -1, 1, -3, 3 -> squares 1, 1, 9, 9 -> mean 5 (ddof=0) -> sqrt(5); ddof=1 would be sqrt(20/3)
    assert s["return_std"] == pytest.approx(math.sqrt(5.0))
    assert s["return_min"] == -1.0 and s["return_max"] == 5.0
    assert s["length_mean"] == pytest.approx(25.0)  # (10 + 20 + 30 + 40) / 4
    # success defined on 3 records (True, False, True); the None one is left out -> 2/3
    assert s["success_rate"] == pytest.approx(2 / 3)
    # time to goal over the two scoring episodes only: (2 + 4) / 2 = 3
    assert s["time_to_goal_mean"] == pytest.approx(3.0)
    # 2-1 win, 0-0 draw, 1-3 loss, 1-0 win
    assert (s["wins"], s["draws"], s["losses"]) == (2, 1, 1)
    assert s["goals_for_mean"] == pytest.approx(1.0)  # (2 + 0 + 1 + 1) / 4
    assert s["goals_against_mean"] == pytest.approx(1.0)  # (1 + 0 + 3 + 0) / 4
    assert s["final_difficulty"] == 0.75
    # plain Python types only, so it serialises as is
    assert all(v is None or type(v) in (int, float) for v in s.values())
    assert json.loads(json.dumps(s)) == s


def test_summarise_without_goals_or_success():
    records = [EpisodeRecord(ret=2.0, length=5), EpisodeRecord(ret=4.0, length=7, extra={"energy": 1.5})]
    s = m.summarise_episodes(records)
    assert s["success_rate"] is None and s["team_goal_rate"] is None and s["time_to_goal_mean"] is None
    assert s["return_std"] == pytest.approx(1.0)  # deviations -1, 1 -> population variance 1
    assert s["length_mean"] == pytest.approx(6.0)
    assert not {"wins", "draws", "losses", "goals_for_mean", "goals_against_mean", "final_difficulty"} & set(s)


def test_team_goal_rate_over_the_records_that_define_it():
    records = [
        EpisodeRecord(ret=0.0, length=1, success=True, team_goal=True, time_to_goal=1.0),
        EpisodeRecord(ret=0.0, length=1, success=False, team_goal=True),  # teammates scored alone
        EpisodeRecord(ret=0.0, length=1, success=False, team_goal=False),
        EpisodeRecord(ret=0.0, length=1, success=False),  # no team goal defined: left out
    ]
    s = m.summarise_episodes(records)
    assert s["team_goal_rate"] == pytest.approx(2 / 3) and s["success_rate"] == pytest.approx(1 / 4)
    assert m.summarise_episodes(MATCHES)["team_goal_rate"] is None


def test_summarise_single_episode_and_generator():
    s = m.summarise_episodes(r for r in [EpisodeRecord(ret=7.0, length=3, success=False)])
    assert s["return_std"] == 0.0 and s["success_rate"] == 0.0 and s["episodes"] == 1


# --------------------------------------------------------------------------------------------------------------------
# Aggregate point metrics
# --------------------------------------------------------------------------------------------------------------------


def test_normalise_per_task_and_scalar():
    scores = np.array([[0.0, 5.0], [10.0, 15.0]])
    # task 0: (s - 0) / 10 -> 0, 1; task 1: (s - 5) / 20 -> 0, 0.5
    np.testing.assert_allclose(m.normalise(scores, [0.0, 5.0], [10.0, 25.0]), [[0.0, 0.0], [1.0, 0.5]])
    # 1-D is one task and stays 1-D: (2 - 0) / 4, (4 - 0) / 4
    np.testing.assert_allclose(m.normalise([2.0, 4.0], 0.0, 4.0), [0.5, 1.0])
    # hi < lo (lower is better) is allowed: (1 - 3) / (1 - 3) = 1
    np.testing.assert_allclose(m.normalise([[1.0]], [3.0], [1.0]), [[1.0]])


def test_iqm():
    # [1..8]: trim int(0.25 * 8) = 2 from each end -> mean(3, 4, 5, 6) = 4.5
    assert m.iqm(np.arange(1.0, 9.0)) == pytest.approx(4.5)
    # the same numbers as (runs=4, tasks=2) are pooled: still 4.5
    assert m.iqm(np.arange(1.0, 9.0).reshape(4, 2)) == pytest.approx(4.5)
    # 6 scores: trim int(1.5) = 1 from each end -> mean(2, 3, 4, 5) = 3.5 (the outlier 100 is dropped)
    assert m.iqm([[1.0, 2.0, 3.0], [4.0, 5.0, 100.0]]) == pytest.approx(3.5)
    assert m.iqm(np.arange(1.0, 9.0)) == pytest.approx(scipy.stats.trim_mean(np.arange(1.0, 9.0), 0.25))


def test_mean_and_median_of_task_means():
    s = np.array([[1.0, 10.0, 100.0], [3.0, 20.0, 0.0]])
    # task means: (1+3)/2 = 2, (10+20)/2 = 15, (100+0)/2 = 50
    assert m.mean_score(s) == pytest.approx((2 + 15 + 50) / 3)
    assert m.median_score(s) == pytest.approx(15.0)
    # two tasks: median of task means 2 and 15 is their average 8.5
    assert m.median_score(s[:, :2]) == pytest.approx(8.5)


def test_optimality_gap():
    s = [[0.5, 1.2], [0.9, 0.1]]
    # clip at 1: 0.5, 1, 0.9, 0.1 -> mean 2.5 / 4 = 0.625 -> gap 1 - 0.625 = 0.375
    assert m.optimality_gap(s) == pytest.approx(0.375)
    # clip at 0.5: 0.5, 0.5, 0.5, 0.1 -> mean 0.4 -> gap 0.5 - 0.4 = 0.1
    assert m.optimality_gap(s, gamma=0.5) == pytest.approx(0.1)
    assert m.optimality_gap([[2.0, 3.0]]) == 0.0  # everything above gamma: no gap


def test_probability_of_improvement_by_hand():
    # one task, x = [3, 1], y = [2, 2]: pairs 3>2, 3>2, 1<2, 1<2 -> U = 2 -> 2 / (2 * 2) = 0.5
    assert m.probability_of_improvement([3.0, 1.0], [2.0, 2.0]) == pytest.approx(0.5)
    # x = [3, 2], y = [2, 2]: 3>2, 3>2 count 1, 2==2, 2==2 count 1/2 -> U = 3 -> 3/4
    assert m.probability_of_improvement([3.0, 2.0], [2.0, 2.0]) == pytest.approx(0.75)
    # two tasks: task 0 as above 0.5; task 1 x = [5, 5], y = [5, 4]: 1/2 + 1 + 1/2 + 1 = 3 -> 3/4; mean 0.625
    x = [[3.0, 5.0], [1.0, 5.0]]
    y = [[2.0, 5.0], [2.0, 4.0]]
    assert m.probability_of_improvement(x, y) == pytest.approx(0.625)
    assert m.probability_of_improvement(y, x) == pytest.approx(1 - 0.625)  # P(X>Y) + P(Y>X) = 1 with ties halved
    # different numbers of runs: x = [1, 2, 3], y = [2, 0]
    # 1: (<2: 0, >0: 1); 2: (==2: 1/2, >0: 1); 3: (>2: 1, >0: 1) -> U = 4.5 -> 4.5 / 6 = 0.75
    assert m.probability_of_improvement([[1.0], [2.0], [3.0]], [[2.0], [0.0]]) == pytest.approx(0.75)
    # identical samples (rliable's special case) and all-equal scores give exactly 1/2
    assert m.probability_of_improvement([[1.0, 4.0], [2.0, 4.0]], [[2.0, 4.0], [1.0, 4.0]]) == 0.5


def test_probability_of_improvement_matches_mannwhitneyu():
    rng = np.random.default_rng(3)
    x = rng.integers(0, 5, size=(7, 3)).astype(float)  # small integers: plenty of ties
    y = rng.integers(0, 5, size=(4, 3)).astype(float)
    expected = np.mean([scipy.stats.mannwhitneyu(x[:, t], y[:, t]).statistic / (7 * 4) for t in range(3)])
    assert m.probability_of_improvement(x, y) == pytest.approx(expected)


def test_performance_profile():
    s = [[0.1, 0.5], [0.9, 0.5]]
    # strictly greater: >0: 4/4; >0.1: 3/4 (0.1 itself does not count); >0.5: 1/4; >0.6: 1/4; >1: 0
    np.testing.assert_allclose(m.performance_profile(s, [0.0, 0.1, 0.5, 0.6, 1.0]), [1.0, 0.75, 0.25, 0.25, 0.0])
    assert m.performance_profile(s, 0.3).shape == (1,)  # a scalar tau gives one value
    np.testing.assert_allclose(m.performance_profile([1.0, 2.0, 3.0], [2.5, 1.5]), [1 / 3, 2 / 3])  # any tau order


# --------------------------------------------------------------------------------------------------------------------
# Bootstrap confidence intervals
# --------------------------------------------------------------------------------------------------------------------


@pytest.fixture
def scores() -> np.ndarray:
    return np.random.default_rng(0).normal(0.5, 0.2, size=(10, 4))


def test_bootstrap_deterministic_given_seed(scores):
    a = m.stratified_bootstrap_ci(scores, m.iqm, reps=300, seed=7)
    assert a == m.stratified_bootstrap_ci(scores, m.iqm, reps=300, seed=7)
    assert a != m.stratified_bootstrap_ci(scores, m.iqm, reps=300, seed=8)
    assert m.aggregate(scores, reps=300, seed=1) == m.aggregate(scores, reps=300, seed=1)
    x, y = scores, scores[:6] + 0.1
    assert m.probability_of_improvement_ci(x, y, reps=300, seed=2) == m.probability_of_improvement_ci(
        x, y, reps=300, seed=2
    )
    p1 = m.performance_profile_ci(scores, [0.3, 0.5], reps=300, seed=3)
    p2 = m.performance_profile_ci(scores, [0.3, 0.5], reps=300, seed=3)
    for a1, a2 in zip(p1, p2):
        np.testing.assert_array_equal(a1, a2)


def test_ci_contains_point_and_lies_within_data(scores):
    for name, ci in m.aggregate(scores, reps=500).items():
        assert ci.low <= ci.point <= ci.high, name
        if name != "optimality_gap":  # the gap is 1 - (a clipped mean): not a value of the data
            assert scores.min() <= ci.low and ci.high <= scores.max(), name
    ci = m.stratified_bootstrap_ci(scores, m.mean_score, reps=500)
    assert ci.low < ci.point < ci.high  # a real interval, not a collapsed one
    assert ci.to_dict() == {"point": ci.point, "low": ci.low, "high": ci.high}
    assert all(type(v) is float for v in ci.to_dict().values())


def test_bootstrap_is_stratified_by_task():
    rng = np.random.default_rng(1)
    # task 0 constant, task 1 on a scale 1000x larger: the tasks' values never mix
    s = np.stack([np.full(6, 7.0), rng.uniform(1000.0, 2000.0, 6)], axis=1)
    seen = []

    def record(sample: np.ndarray) -> float:
        seen.append(sample.shape)
        assert set(sample[:, 0]) == {7.0}  # task 0 drew only task 0's runs
        assert set(sample[:, 1]) <= set(s[:, 1])  # task 1 drew only task 1's runs
        return float(sample.mean())

    m.stratified_bootstrap_ci(s, record, reps=50)
    assert seen == [(6, 2)] * 51  # the point estimate + 50 resamples, all with 6 runs of both tasks
    # a task-0 mean is degenerate; a task-1 mean is not
    ci0 = m.stratified_bootstrap_ci(s, lambda a: a[:, 0].mean(), reps=200)
    assert ci0.low == ci0.high == ci0.point == 7.0
    ci1 = m.stratified_bootstrap_ci(s, lambda a: a[:, 1].mean(), reps=200)
    assert ci1.low < ci1.high


def test_one_run_per_task_collapses_to_point():
    s = np.array([[0.2, 0.9, 0.4]])
    ci = m.stratified_bootstrap_ci(s, m.mean_score, reps=100)
    assert ci.low == ci.high == ci.point == pytest.approx(0.5)
    for ci in m.aggregate(s, reps=100).values():
        assert ci.low == ci.high == ci.point
    poi = m.probability_of_improvement_ci(s, s * 0.5, reps=100)
    assert poi.low == poi.high == poi.point == 1.0
    point, low, high = m.performance_profile_ci(s, [0.3, 0.5], reps=100)
    np.testing.assert_array_equal(point, [2 / 3, 1 / 3])
    np.testing.assert_array_equal(low, point)
    np.testing.assert_array_equal(high, point)


def test_larger_sample_gives_narrower_ci():
    rng = np.random.default_rng(5)
    small = rng.normal(0.0, 1.0, size=(5, 2))
    large = rng.normal(0.0, 1.0, size=(200, 2))
    w_small = m.stratified_bootstrap_ci(small, m.mean_score, reps=500)
    w_large = m.stratified_bootstrap_ci(large, m.mean_score, reps=500)
    assert (w_large.high - w_large.low) < 0.5 * (w_small.high - w_small.low)


def test_single_task_matches_scipy_bootstrap():
    data = np.random.default_rng(11).exponential(1.0, size=60)
    ours = m.stratified_bootstrap_ci(data, m.mean_score, reps=5000, confidence=0.9, seed=0)
    ref = scipy.stats.bootstrap(
        (data,), np.mean, n_resamples=5000, confidence_level=0.9, method="percentile", random_state=0
    ).confidence_interval
    width = ref.high - ref.low
    assert ours.point == pytest.approx(data.mean())
    # different random streams: agree to Monte Carlo error, well under a tenth of the width
    assert ours.low == pytest.approx(ref.low, abs=0.1 * width)
    assert ours.high == pytest.approx(ref.high, abs=0.1 * width)


def test_aggregate_matches_per_metric_bootstrap(scores):
    agg = m.aggregate(scores, reps=200, seed=4)
    assert set(agg) == {"iqm", "mean", "median", "optimality_gap"}
    for name, fn in [("iqm", m.iqm), ("mean", m.mean_score), ("median", m.median_score), ("optimality_gap", None)]:
        fn = fn or m.optimality_gap
        one = m.stratified_bootstrap_ci(scores, fn, reps=200, seed=4)
        assert agg[name].point == pytest.approx(fn(scores))
        assert agg[name].low == pytest.approx(one.low) and agg[name].high == pytest.approx(one.high)


def test_vectorised_statistic_matches_looped(scores):
    looped = m.stratified_bootstrap_ci(scores, lambda a: a.mean(), reps=200, seed=9)
    vectorised = m.stratified_bootstrap_ci(scores, lambda b: b.mean(axis=(1, 2)), reps=200, seed=9, vectorised=True)
    assert vectorised.point == pytest.approx(looped.point)
    assert vectorised.low == pytest.approx(looped.low) and vectorised.high == pytest.approx(looped.high)


def test_probability_of_improvement_ci():
    rng = np.random.default_rng(6)
    x = rng.normal(1.0, 1.0, size=(12, 3))
    y = rng.normal(0.0, 1.0, size=(8, 3))
    ci = m.probability_of_improvement_ci(x, y, reps=500)
    assert ci.point == pytest.approx(m.probability_of_improvement(x, y))
    assert 0.0 <= ci.low <= ci.point <= ci.high <= 1.0 and ci.low < ci.high
    assert ci.point > 0.6  # x is better by one standard deviation


def test_bootstrap_matches_a_reference_loop(scores):
    # The definition spelled out: per rep, per task, draw runs with replacement; percentile interval of the values.
    reps, runs, tasks = 200, *scores.shape
    rng = np.random.default_rng(13)
    rows = rng.integers(0, runs, size=(reps, runs, tasks))
    values = [m.iqm(np.stack([scores[rows[r, :, t], t] for t in range(tasks)], axis=1)) for r in range(reps)]
    ci = m.stratified_bootstrap_ci(scores, m.iqm, reps=reps, confidence=0.8, seed=13)
    assert ci.low == pytest.approx(np.percentile(values, 10)) and ci.high == pytest.approx(np.percentile(values, 90))


def test_probability_of_improvement_ci_matches_pairwise_loop():
    # x's and y's runs are resampled independently per task (x's draw first), then P(X > Y) by pairwise counting.
    rng = np.random.default_rng(8)
    x = rng.integers(0, 4, size=(5, 2)).astype(float)  # small integers: ties in most resamples
    y = rng.integers(0, 4, size=(3, 2)).astype(float)
    reps = 100
    draw = np.random.default_rng(21)
    ix = draw.integers(0, 5, size=(reps, 5, 2))
    iy = draw.integers(0, 3, size=(reps, 3, 2))
    values = []
    for r in range(reps):
        per_task = []
        for t in range(2):
            a, b = x[ix[r, :, t], t][:, None], y[iy[r, :, t], t][None, :]
            per_task.append(((a > b).sum() + 0.5 * (a == b).sum()) / (5 * 3))
        values.append(np.mean(per_task))
    ci = m.probability_of_improvement_ci(x, y, reps=reps, seed=21)
    assert ci.low == pytest.approx(np.percentile(values, 2.5)) and ci.high == pytest.approx(np.percentile(values, 97.5))


def test_performance_profile_ci(scores):
    taus = np.linspace(0.0, 1.0, 11)
    point, low, high = m.performance_profile_ci(scores, taus, reps=300)
    np.testing.assert_array_equal(point, m.performance_profile(scores, taus))
    assert point.shape == low.shape == high.shape == (11,)
    assert np.all(low <= point) and np.all(point <= high) and np.all((low >= 0) & (high <= 1))
    assert np.all(np.diff(point) <= 0)  # a survival function never increases


# --------------------------------------------------------------------------------------------------------------------
# Bad input
# --------------------------------------------------------------------------------------------------------------------

BAD_SCORES = [
    ([], "empty"),
    (np.zeros((0, 3)), "empty"),
    (np.zeros((3, 0)), "empty"),
    ([[1.0, np.nan]], "NaN or inf"),
    ([1.0, np.inf], "NaN or inf"),
    (np.zeros((2, 2, 2)), "3-D"),
    (1.0, "0-D"),
    (["a", "b"], "numeric"),
]


@pytest.mark.parametrize("bad, message", BAD_SCORES)
@pytest.mark.parametrize(
    "fn",
    [
        m.iqm,
        m.mean_score,
        m.median_score,
        m.optimality_gap,
        lambda s: m.normalise(s, 0.0, 1.0),
        lambda s: m.performance_profile(s, [0.5]),
        lambda s: m.performance_profile_ci(s, [0.5], reps=10),
        lambda s: m.aggregate(s, reps=10),
        lambda s: m.stratified_bootstrap_ci(s, m.iqm, reps=10),
        lambda s: m.probability_of_improvement(s, [[1.0]]),
        lambda s: m.probability_of_improvement_ci([[1.0]], s, reps=10),
    ],
)
def test_bad_scores(fn, bad, message):
    with pytest.raises(ValueError, match=message):
        fn(bad)


def test_probability_of_improvement_task_mismatch():
    with pytest.raises(ValueError, match=r"same number of tasks.*\(2, 3\).*\(2, 2\)"):
        m.probability_of_improvement(np.zeros((2, 3)), np.zeros((2, 2)))
    with pytest.raises(ValueError, match="same number of tasks"):
        m.probability_of_improvement_ci(np.zeros((2, 3)), np.zeros((4, 1)))


@pytest.mark.parametrize("confidence", [0.0, 1.0, 1.5, -0.1, float("nan"), "0.9", True])
def test_bad_confidence(confidence):
    s = np.ones((3, 2))
    with pytest.raises(ValueError, match="confidence must be"):
        m.stratified_bootstrap_ci(s, m.iqm, confidence=confidence)
    with pytest.raises(ValueError, match="confidence must be"):
        m.aggregate(s, confidence=confidence)
    with pytest.raises(ValueError, match="confidence must be"):
        m.probability_of_improvement_ci(s, s, confidence=confidence)
    with pytest.raises(ValueError, match="confidence must be"):
        m.performance_profile_ci(s, [0.5], confidence=confidence)


@pytest.mark.parametrize("reps", [0, -3, 2.5, True, None])
def test_bad_reps(reps):
    s = np.ones((3, 2))
    with pytest.raises(ValueError, match="reps must be an int >= 1"):
        m.stratified_bootstrap_ci(s, m.iqm, reps=reps)
    with pytest.raises(ValueError, match="reps must be an int >= 1"):
        m.aggregate(s, reps=reps)
    with pytest.raises(ValueError, match="reps must be an int >= 1"):
        m.probability_of_improvement_ci(s, s, reps=reps)
    with pytest.raises(ValueError, match="reps must be an int >= 1"):
        m.performance_profile_ci(s, [0.5], reps=reps)


def test_normalise_bad_references():
    s = np.ones((2, 3))
    with pytest.raises(ValueError, match=r"hi == lo for task\(s\) \[1\]"):
        m.normalise(s, [0.0, 1.0, 0.0], [1.0, 1.0, 2.0])
    with pytest.raises(ValueError, match=r"hi == lo for task\(s\) \[0, 1, 2\]"):
        m.normalise(s, 0.5, 0.5)
    with pytest.raises(ValueError, match=r"lo must be a scalar or have shape \(3,\)"):
        m.normalise(s, [0.0, 1.0], 2.0)
    with pytest.raises(ValueError, match=r"hi must be a scalar or have shape \(3,\)"):
        m.normalise(s, 0.0, np.ones((3, 1)))
    with pytest.raises(ValueError, match="lo contains NaN or inf"):
        m.normalise(s, [0.0, np.nan, 0.0], 2.0)


def test_bad_taus():
    with pytest.raises(ValueError, match="taus is empty"):
        m.performance_profile([1.0], [])
    with pytest.raises(ValueError, match="taus must be 1-D"):
        m.performance_profile([1.0], [[0.5]])
    with pytest.raises(ValueError, match="taus contains NaN"):
        m.performance_profile_ci([1.0, 2.0], [np.nan], reps=10)


def test_bad_gamma():
    with pytest.raises(ValueError, match="gamma must be a finite number"):
        m.optimality_gap([1.0], gamma=np.inf)
    with pytest.raises(ValueError, match="gamma must be a finite number"):
        m.aggregate([1.0, 2.0], gamma=float("nan"), reps=10)


def test_bad_statistic():
    s = np.ones((3, 2))
    with pytest.raises(ValueError, match="statistic must be callable"):
        m.stratified_bootstrap_ci(s, 3.0)
    with pytest.raises(ValueError, match=r"must return a scalar, got an array of shape \(2,\)"):
        m.stratified_bootstrap_ci(s, lambda a: a.mean(axis=0), reps=10)
    with pytest.raises(ValueError, match=r"must return shape \(1,\)"):
        m.stratified_bootstrap_ci(s, lambda b: b.mean(), reps=10, vectorised=True)
    with pytest.raises(ValueError, match="statistic returned NaN or inf"):
        m.stratified_bootstrap_ci(s, lambda a: float("nan"), reps=10)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"ret": float("nan"), "length": 1}, "ret must be a finite number"),
        ({"ret": "1", "length": 1}, "ret must be a finite number"),
        ({"ret": 0.0, "length": -1}, "length must be a non-negative int"),
        ({"ret": 0.0, "length": 1.5}, "length must be a non-negative int"),
        ({"ret": 0.0, "length": 1, "success": 1}, "success must be a bool or None"),
        ({"ret": 0.0, "length": 1, "team_goal": 1.0}, "team_goal must be a bool or None"),
        ({"ret": 0.0, "length": 1, "time_to_goal": -1.0}, "time_to_goal must be a finite number >= 0"),
        ({"ret": 0.0, "length": 1, "time_to_goal": float("inf")}, "time_to_goal must be a finite number >= 0"),
        ({"ret": 0.0, "length": 1, "goals_for": 1}, "must both be set"),
        ({"ret": 0.0, "length": 1, "goals_against": 1}, "must both be set"),
        ({"ret": 0.0, "length": 1, "goals_for": -1, "goals_against": 0}, "goals_for must be a non-negative int"),
        ({"ret": 0.0, "length": 1, "goals_for": 0, "goals_against": 0.5}, "goals_against must be a non-negative int"),
        ({"ret": 0.0, "length": 1, "extra": [1.0]}, "extra must be a dict"),
    ],
)
def test_bad_episode_record(kwargs, message):
    with pytest.raises(ValueError, match=message):
        EpisodeRecord(**kwargs)


def test_summarise_bad_input():
    with pytest.raises(ValueError, match="at least one EpisodeRecord"):
        m.summarise_episodes([])
    with pytest.raises(ValueError, match=r"records\[1\] is a dict"):
        m.summarise_episodes([EpisodeRecord(ret=0.0, length=1), {"ret": 0.0}])
    with pytest.raises(ValueError, match="final_difficulty must be a finite number"):
        m.summarise_episodes(MATCHES, final_difficulty=float("nan"))


def test_interval_stores_plain_floats():
    ci = Interval(np.float32(0.5), np.float64(0.25), 1)
    assert all(type(v) is float for v in (ci.point, ci.low, ci.high))
    with pytest.raises(AttributeError):
        ci.point = 2.0  # frozen
