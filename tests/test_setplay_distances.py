"""The set-play distance norms: each a metric in [0, 1], hand-computed values, fast paths = slow paths."""

from __future__ import annotations

import math
from itertools import permutations

import numpy as np
import pytest

from soccerzoo.envs.full_match.setplays import distances as dist
from soccerzoo.envs.full_match.setplays.language import (
    HORIZONTAL_ZONES,
    PLAY_MODES,
    TRUE,
    Behaviour,
    Condition,
    Placement,
    Region,
    Setplay,
    Step,
    check_setplay,
)

TOL = 1e-12


# -- random objects --------------------------------------------------------------------------------
def random_condition(rng: np.random.Generator, ours: tuple[str, ...], theirs: tuple[str, ...], depth: int = 0):
    r = rng.random()
    if depth < 2 and r < 0.3:
        op = "and" if rng.random() < 0.5 else "or"
        k = int(rng.integers(2, 4))
        return Condition(op, tuple(random_condition(rng, ours, theirs, depth + 1) for _ in range(k)))
    if depth < 2 and r < 0.4:
        return Condition("not", (random_condition(rng, ours, theirs, depth + 1),))
    leaf = int(rng.integers(0, 7))
    zone = (
        Region.named(str(rng.choice(HORIZONTAL_ZONES[3:])))
        if rng.random() < 0.5
        else Region.around(float(rng.uniform(-10, 10)), float(rng.uniform(-6, 6)), 1.5)
    )
    role = str(rng.choice(ours))
    if leaf == 0:
        return TRUE
    if leaf == 1:
        return Condition("ball_in", region=zone)
    if leaf == 2:
        return Condition("ball_owner", target=str(rng.choice(("us", "them") + ours)))
    if leaf == 3:
        return Condition("player_in", role=str(rng.choice(ours + theirs)), region=zone)
    if leaf == 4:
        return Condition("can_shoot", role=role)
    if leaf == 5:
        return Condition("time_after", value=float(rng.choice((1.0, 1.5, 2.0, 4.0))))
    return Condition("play_mode", mode=str(rng.choice(PLAY_MODES)))


def random_setplay(rng: np.random.Generator, name: str = "sp") -> Setplay:
    ours = tuple(f"p{i}" for i in range(int(rng.integers(1, 5))))
    theirs = tuple(f"o{i}" for i in range(int(rng.integers(0, 4))))
    n_steps = int(rng.integers(1, 5))
    steps = []
    for k in range(n_steps):
        # the first step places every role (a role must stand somewhere to be bound to a player)
        chosen = list(ours) if k == 0 else [r for r in ours if rng.random() < 0.7] or [ours[0]]
        placed = tuple(Placement(r, float(rng.uniform(-14, 14)), float(rng.uniform(-9, 9))) for r in chosen)
        them = tuple(
            Placement(r, float(rng.uniform(-14, 14)), float(rng.uniform(-9, 9)))
            for r in theirs
            if k == 0 or rng.random() < 0.6
        )
        acts = []
        for p in placed:
            a = str(rng.choice(("move_to", "shoot", "hold", "wait", "intercept", "none")))
            if a == "move_to":
                acts.append(Behaviour(p.role, a, point=(float(rng.uniform(-14, 14)), 0.0)))
            elif a != "none":
                acts.append(Behaviour(p.role, a))
        steps.append(
            Step(
                id=k,
                wait_time=float(rng.choice((0.0, 0.5, 1.0, 3.0))),
                abort_time=float(rng.choice((0.0, 10.0, 20.0))),
                ours=placed,
                theirs=them,
                behaviours=tuple(acts),
                next_step=k + 1 if k + 1 < n_steps else None,
                condition=random_condition(rng, ours, theirs),
            )
        )
    sp = Setplay(
        name=name,
        play_mode=str(rng.choice(PLAY_MODES)),
        kind="offensive",
        ball=(0.0, 0.0),
        our_players=ours,
        their_players=theirs,
        abort=random_condition(rng, ours, theirs) if rng.random() < 0.6 else Condition("false"),
        steps=tuple(steps),
    )
    return check_setplay(sp)


def assert_metric(d: np.ndarray, bounded: bool = True) -> None:
    """Identity, symmetry, non-negativity, [0, 1] and every triangle inequality of a matrix."""
    assert np.all(np.diag(d) == 0)
    assert np.array_equal(d, d.T)
    assert np.all(d >= 0)
    if bounded:
        assert np.all(d <= 1 + TOL)
    # d[i, k] <= d[i, j] + d[j, k] for all i, j, k
    assert np.all(d[:, None, :] <= d[:, :, None] + d[None, :, :] + 1e-9)


@pytest.fixture(scope="module")
def setplays() -> list[Setplay]:
    rng = np.random.default_rng(7)
    return [random_setplay(rng, f"sp{i}") for i in range(28)]


# -- scalars ---------------------------------------------------------------------------------------
def test_scalar_distance_is_a_bounded_metric():
    v = np.random.default_rng(0).uniform(-10, 10, 40)
    d = dist.distance_matrix(list(v), lambda a, b: dist.scalar_distance(a, b, 4.0))
    assert_metric(d)
    assert dist.scalar_distance(1.0, 3.0, 4.0) == 0.5
    assert dist.scalar_distance(0.0, 30.0, 4.0) == 1.0
    with pytest.raises(ValueError):
        dist.scalar_distance(0.0, 1.0, 0.0)


# -- trees -----------------------------------------------------------------------------------------
def t(label: str, *children: Condition) -> Condition:
    return Condition(label, tuple(children))


def test_tree_distance_hand_values():
    # Zhang & Shasha's example: f(d(a, c(b)), e) -> f(c(d(a, b)), e): delete c under d, insert c above d
    a = t("f", t("d", t("a"), t("c", t("b"))), t("e"))
    b = t("f", t("c", t("d", t("a"), t("b"))), t("e"))
    assert dist.tree_distance(a, b) == 2
    assert dist.condition_distance(a, b) == pytest.approx(2 * 2 / (6 + 6 + 2))
    # and(x, y) -> or(x, not(y)): one rename, one insertion
    assert dist.tree_distance(t("and", t("x"), t("y")), t("or", t("x"), t("not", t("y")))) == 2
    # and(x, y) -> x: delete two nodes
    assert dist.tree_distance(t("and", t("x"), t("y")), t("x")) == 2
    # true -> false: one rename; 2*1 / (1 + 1 + 1)
    assert dist.tree_distance(TRUE, Condition("false")) == 1
    assert dist.condition_distance(TRUE, Condition("false")) == pytest.approx(2 / 3)
    # nothing in common: and(x, y) vs z: rename a leaf, delete two -> 3 = |a| + |b| - 1
    assert dist.tree_distance(t("and", t("x"), t("y")), t("z")) == 3
    assert dist.condition_distance(a, a) == 0.0
    # order matters (ordered trees): swapping two different children costs two renames
    assert dist.tree_distance(t("and", t("x"), t("y")), t("and", t("y"), t("x"))) == 2


def test_tree_labels_include_fields():
    a = Condition("ball_in", region=Region.named("their_back"))
    b = Condition("ball_in", region=Region.named("their_front"))
    assert dist.tree_distance(a, b) == 1
    assert dist.tree_distance(a, Condition("ball_in", region=Region.named("their_back"))) == 0


def test_tree_distances_are_metrics():
    rng = np.random.default_rng(3)
    trees = [random_condition(rng, ("p0", "p1"), ("o0",)) for _ in range(30)]
    trees += [t("and", t("x"), t("y")), t("x"), t("or", t("x"), t("not", t("y")))]
    raw = dist.distance_matrix(trees, dist.tree_distance)
    assert_metric(raw, bounded=False)
    assert_metric(dist.distance_matrix(trees, dist.condition_distance))
    # with 0/1 renames on labels (tiny scales) the distance counts edit operations
    unit = dist.DistanceParams(region_scale=1e-9, value_scale=1e-9)
    counted = dist.distance_matrix(trees, lambda a, b: dist.tree_distance(a, b, unit))
    assert_metric(counted, bounded=False)
    assert np.all(counted == np.round(counted)) and np.all(counted >= raw)


def test_label_distance():
    after = lambda v: Condition("time_after", value=v)  # noqa: E731
    assert dist.tree_distance(after(1.0), after(1.5)) == pytest.approx(0.25)
    assert dist.tree_distance(after(1.0), after(9.0)) == 1.0
    near = Condition("player_in", role="p0", region=Region(10.0, 12.0, 1.0, 3.0))
    moved = Condition("player_in", role="p0", region=Region(11.0, 13.0, 1.5, 3.5))
    other = Condition("player_in", role="p1", region=Region(10.0, 12.0, 1.0, 3.0))
    assert dist.tree_distance(near, moved) == pytest.approx(1.0 / 5.0)
    assert dist.tree_distance(near, other) == 1.0  # another kind (role)
    assert dist.tree_distance(t("and", near, after(1.0)), t("and", moved, after(1.5))) == pytest.approx(0.45)
    # -0.0 and 0.0 are the same bound
    a = Condition("ball_in", region=Region(1.0, 2.0, -2.0, 0.0)).mirrored()
    assert dist.tree_distance(a, Condition("ball_in", region=Region(1.0, 2.0, 0.0, 2.0))) == 0.0
    rng = np.random.default_rng(4)
    labels = [
        dist.node_label(
            Condition("player_in", role=str(rng.choice(["a", "b"])), region=Region.around(*rng.uniform(-8, 8, 2), 1.5))
        )
        for _ in range(25)
    ] + [dist.node_label(after(float(v))) for v in rng.uniform(0, 5, 10)]
    d = dist.distance_matrix(labels, lambda x, y: dist.label_distance(x, y, 5.0, 2.0))
    assert_metric(d)


# -- assignments and point sets --------------------------------------------------------------------
def brute_force(cost: np.ndarray) -> float:
    m, n = cost.shape
    if m > n:
        cost, (m, n) = cost.T, (n, m)
    return min(sum(cost[i, p[i]] for i in range(m)) for p in permutations(range(n), m))


@pytest.mark.parametrize("shape", [(1, 1), (2, 3), (3, 2), (4, 4), (5, 7), (6, 6), (7, 5), (7, 7)])
def test_assignment_matches_brute_force(shape):
    rng = np.random.default_rng(sum(shape))
    for _ in range(8):
        cost = rng.uniform(0, 10, shape)
        total, pairs = dist.min_cost_assignment(cost)
        assert total == pytest.approx(brute_force(cost), abs=1e-9)
        assert len(pairs) == min(shape)
        assert len(set(pairs[:, 0])) == len(set(pairs[:, 1])) == min(shape)
        assert cost[pairs[:, 0], pairs[:, 1]].sum() == pytest.approx(total)


def test_hungarian_itself_matches_brute_force():
    rng = np.random.default_rng(11)
    for m, n in [(2, 2), (3, 5), (6, 6), (7, 8)]:
        for _ in range(5):
            cost = rng.integers(0, 5, (m, n)).astype(float)  # integer costs: many ties
            cols = dist._hungarian(cost.tolist())
            assert len(set(cols)) == m
            assert cost[np.arange(m), cols].sum() == brute_force(cost)


def test_ospa_hand_values():
    c = 10.0
    assert dist.points_distance([(0, 0)], [(3, 4)], c) == pytest.approx(0.5)
    # one pair at 1 m, one point unmatched: (1 + 10) / 2 / 10
    assert dist.points_distance([(1, 0)], [(0, 0), (10, 0)], c) == pytest.approx(0.55)
    assert dist.points_distance([(0, 0), (10, 0)], [(1, 0)], c) == pytest.approx(0.55)
    # the cut-off caps a far pair
    assert dist.points_distance([(0, 0)], [(20, 0)], c) == 1.0
    # order is irrelevant; the best matching, not the listed one
    assert dist.points_distance([(0, 0), (1, 0)], [(1, 0), (0, 0)], c) == 0.0
    assert dist.points_distance([(0, 0), (2, 0)], [(3, 0), (1, 0)], c) == pytest.approx(0.1)
    assert dist.points_distance([], [], c) == 0.0
    assert dist.points_distance([], [(1, 1)], c) == 1.0
    assert dist.points_distance(np.asarray([]), [(1, 1)], c) == 1.0
    with pytest.raises(ValueError):
        dist.points_distance([(0, 0, 0)], [(1, 1)])


def test_ospa_is_a_metric_and_the_batch_path_agrees():
    rng = np.random.default_rng(5)
    sets = [rng.uniform(-15, 15, (int(k), 2)) for k in rng.integers(0, 8, 36)]
    sets.append(np.zeros((0, 2)))
    slow = dist.distance_matrix(sets, dist.points_distance)
    assert_metric(slow)
    fast = dist._points_matrix(sets, dist.CUTOFF)
    assert np.allclose(fast, slow, atol=1e-12)
    assert np.array_equal(fast, fast.T)


def test_batch_assignment_matches_exact():
    rng = np.random.default_rng(9)
    for s, t_ in [(1, 4), (2, 2), (3, 5), (4, 7), (6, 6), (5, 9)]:
        cost = rng.uniform(0, 10, (6, s, t_))
        assert np.allclose(dist._batch_assignment(cost), [dist.min_cost_assignment(x)[0] for x in cost])


# -- strings ---------------------------------------------------------------------------------------
def test_strings_distance_hand_values():
    assert dist.levenshtein(["pass_to", "move_to"], ["pass_to", "shoot", "move_to"]) == 1
    assert dist.strings_distance(["pass_to", "move_to"], ["pass_to", "shoot", "move_to"]) == pytest.approx(2 / 6)
    assert dist.strings_distance([], []) == 0.0
    assert dist.strings_distance([], ["shoot"]) == 1.0
    assert dist.strings_distance(["hold"], ["shoot"]) == pytest.approx(2 / 3)


def test_strings_distance_is_a_metric():
    rng = np.random.default_rng(2)
    words = ("move_to", "shoot", "hold", "wait")
    lists = [tuple(rng.choice(words, int(rng.integers(0, 5)))) for _ in range(40)]
    assert_metric(dist.distance_matrix(lists, dist.strings_distance))


# -- steps and set plays ---------------------------------------------------------------------------
def test_step_features():
    s = Step(
        id=2,
        wait_time=1.0,
        abort_time=0.0,
        ours=(Placement("a", 1.0, 2.0), Placement("b", 3.0, 4.0)),
        theirs=(),
        behaviours=(Behaviour("b", "shoot"),),
        next_step=5,
    )
    f = dist.step_features(s)
    assert f.behaviours == ("wait", "shoot")
    assert f.abort_time == dist.NO_LIMIT
    assert f.next_offset == 3
    assert f.our_positions == ((1.0, 2.0), (3.0, 4.0))
    assert f.our_count == 2 and f.their_count == 0


def test_step_distance_is_a_metric(setplays):
    steps = [s for sp in setplays for s in sp.steps][:40]
    d = dist.distance_matrix(steps, dist.step_distance)
    assert_metric(d)
    fast = dist._step_matrix([dist.step_features(s) for s in steps], dist.DEFAULT_PARAMS)
    assert np.allclose(fast, d, atol=1e-12)


def test_step_distance_weights_select_a_feature(setplays):
    a, b = setplays[0].steps[0], setplays[1].steps[0]
    only_positions = dist.DistanceParams(step_weights=dist.StepWeights(*([0.0] * 4 + [1.0] + [0.0] * 4)))
    expect = dist.points_distance(dist.step_features(a).our_positions, dist.step_features(b).our_positions)
    assert dist.step_distance(a, b, only_positions) == pytest.approx(expect)


def test_set_play_distances_are_metrics_and_fast_paths_agree(setplays):
    slow1 = dist.distance_matrix(setplays, dist.level1_distance)
    slow2 = dist.distance_matrix(setplays, dist.steps_distance)
    assert_metric(slow1)
    assert_metric(slow2)
    assert np.allclose(dist.level1_matrix(setplays), slow1, atol=1e-12)
    fast2 = dist.level2_matrix(setplays)
    assert np.allclose(fast2, slow2, atol=1e-12)
    assert np.array_equal(fast2, fast2.T) and np.all(np.diag(fast2) == 0)
    assert slow2.max() > 0.3  # the random plays are not all alike


def test_mirror_invariant_distances(setplays):
    params = dist.DistanceParams(mirror=True)
    sps = setplays[:16] + [setplays[0].mirrored(), setplays[1].mirrored()]
    for metric, fast in ((dist.level1_distance, dist.level1_matrix), (dist.steps_distance, dist.level2_matrix)):
        slow = dist.distance_matrix(sps, lambda a, b, f=metric: f(a, b, params))
        assert_metric(slow)
        assert np.allclose(fast(sps, params), slow, atol=1e-12)
        assert slow[0, 16] == 0.0 and slow[1, 17] == 0.0  # a play and its mirror coincide
        plain = dist.distance_matrix(sps, metric)
        assert np.all(slow <= plain + 1e-12)
    assert dist.steps_distance(setplays[2], setplays[2].mirrored()) > 0  # without the option they differ
    with pytest.raises(ValueError, match="Setplay"):
        dist.steps_distance(dist.setplay_features(setplays[0]), dist.setplay_features(setplays[1]), params)


def test_steps_distance_hand_values(setplays):
    one = [sp for sp in setplays if len(sp.steps) == 1][:2]
    assert len(one) == 2
    s = dist.step_distance(one[0].steps[0], one[1].steps[0])
    # one substitution (cost s <= 1 < 2 for a deletion plus an insertion): 2s / (1 + 1 + s)
    assert dist.steps_distance(one[0], one[1]) == pytest.approx(2 * s / (2 + s))
    # a play against itself with its last steps cut: G counts the missing steps at most
    sp = next(p for p in setplays if len(p.steps) >= 3)
    assert dist.steps_distance(sp, sp) == 0.0
    assert 0 < dist.steps_distance(sp, setplays[0] if setplays[0] is not sp else setplays[1]) <= 1


def test_level1_hand_value():
    rng = np.random.default_rng(0)
    a, b = random_setplay(rng), random_setplay(rng)
    fa, fb = dist.setplay_features(a), dist.setplay_features(b)
    p = dist.DEFAULT_PARAMS
    expect = 0.25 * (
        min(abs(fa.our_players - fb.our_players) / p.players_scale, 1)
        + min(abs(fa.their_players - fb.their_players) / p.players_scale, 1)
        + dist.condition_distance(a.abort, b.abort)
        + min(abs(fa.n_steps - fb.n_steps) / p.steps_scale, 1)
    )
    assert dist.level1_distance(a, b) == pytest.approx(expect)


def test_chain_order_follows_next_step(setplays):
    sp = next(p for p in setplays if len(p.steps) >= 3)
    shuffled = Setplay(
        sp.name,
        sp.play_mode,
        sp.kind,
        sp.ball,
        sp.our_players,
        sp.their_players,
        sp.abort,
        (sp.steps[0],) + tuple(reversed(sp.steps[1:])),
    )
    assert [s.id for s in dist.chain(shuffled)] == [s.id for s in sp.steps]
    assert dist.steps_distance(sp, shuffled) == 0.0


def test_params_validation():
    with pytest.raises(ValueError, match="cutoff"):
        dist.DistanceParams(cutoff=0.0)
    with pytest.raises(ValueError, match="StepWeights"):
        dist.StepWeights(our_count=-1.0)
    with pytest.raises(ValueError, match="Level1Weights"):
        dist.Level1Weights(0.0, 0.0, 0.0, 0.0)
    assert math.isclose(sum(dist.StepWeights().normalised()), 1.0)


def test_small_matrices():
    assert dist.level2_matrix([]).shape == (0, 0)
    rng = np.random.default_rng(1)
    one = [random_setplay(rng)]
    assert dist.level1_matrix(one).shape == (1, 1)
    assert dist.level2_matrix(one).shape == (1, 1)
