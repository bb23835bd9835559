"""The synthetic set-play demonstrations of ``envs/full_match/setplays/generator.py``.

The dataset stands in for the thesis's 382 crowdsourced demonstrations (not public): these
tests check that it is deterministic, sized and shared among the play ideas as documented,
well formed (``check_setplay``), varied within an idea and sensible on the pitch.
"""

from __future__ import annotations

import math
from collections import Counter

import pytest

from soccerzoo.envs.full_match.setplays.generator import (
    MAX_DEMONSTRATIONS,
    PLAY_IDEAS,
    generate_demonstrations,
    idea_labels,
)
from soccerzoo.envs.full_match.setplays.language import KINDS, PLAY_MODES, Setplay, check_setplay

IDEAS = {i.name: i for i in PLAY_IDEAS}
BALL_ACTIONS = {"pass_to", "shoot", "dribble", "hold"}
DEFENSIVE_ACTIONS = {"mark", "intercept", "move_to", "wait"}
CORNER_SPOT = (14.958, 5.483)


@pytest.fixture(scope="module")
def dataset() -> list[Setplay]:
    return generate_demonstrations(382, seed=0)


def by_idea(setplays: list[Setplay]) -> dict[str, list[Setplay]]:
    out: dict[str, list[Setplay]] = {name: [] for name in IDEAS}
    for sp in setplays:
        out[sp.idea].append(sp)
    return out


def points(sp: Setplay):
    """Every position of a set play: the ball, placements and behaviour points."""
    yield sp.ball
    for st in sp.steps:
        yield from ((p.x, p.y) for p in st.ours + st.theirs)
        yield from (b.point for b in st.behaviours if b.point is not None)


def expected_counts(n: int) -> dict[str, int]:
    """Largest-remainder shares by weight, written independently of the generator."""
    total = sum(i.weight for i in PLAY_IDEAS)
    quotas = {i.name: n * i.weight / total for i in PLAY_IDEAS}
    counts = {k: math.floor(q) for k, q in quotas.items()}
    left = n - sum(counts.values())
    for k in sorted(quotas, key=lambda k: quotas[k] - counts[k], reverse=True)[:left]:
        counts[k] += 1
    return counts


# -- the ideas -----------------------------------------------------------------------------------
def test_ideas_cover_the_language():
    names = [i.name for i in PLAY_IDEAS]
    assert len(set(names)) == len(names)
    for required in (
        "short_corner",
        "near_post_cross",
        "far_post_cross",
        "wing_wall_pass",
        "overlap",
        "switch_of_play",
        "through_ball",
        "pressing",
        "zonal_block",
        "man_marking",
    ):
        assert required in IDEAS
    assert {i.play_mode for i in PLAY_IDEAS} == set(PLAY_MODES)
    assert {i.kind for i in PLAY_IDEAS} == set(KINDS)
    assert math.isclose(sum(i.weight for i in PLAY_IDEAS), 1.0)
    assert all(i.weight > 0 and i.description for i in PLAY_IDEAS)
    assert IDEAS["pressing"].play_mode == "play_on" and IDEAS["pressing"].kind == "defensive"
    assert IDEAS["zonal_block"].play_mode == "corner" and IDEAS["zonal_block"].kind == "defensive"


def test_docs_say_synthetic_and_list_every_idea():
    from soccerzoo.envs.full_match.setplays import generator

    doc = generator.__doc__
    assert "synthetic" in doc.lower() and "not public" in doc.lower()
    for i in PLAY_IDEAS:
        assert f"| {i.name} | {i.play_mode} | {i.kind} |" in doc


# -- determinism and size ------------------------------------------------------------------------
def test_deterministic(dataset):
    assert generate_demonstrations(382, seed=0) == dataset
    other = generate_demonstrations(382, seed=1)
    assert other != dataset
    assert [sp.name for sp in other] != [sp.name for sp in dataset]


@pytest.mark.parametrize("n", [1, 2, 13, 382, 1000])
def test_exact_n_and_counts_by_weight(n):
    sps = generate_demonstrations(n, seed=3)
    assert len(sps) == n
    counts = Counter(idea_labels(sps))
    assert {k: counts.get(k, 0) for k in IDEAS} == expected_counts(n)
    for i in PLAY_IDEAS:  # proportional: within one of the exact share
        assert abs(counts.get(i.name, 0) - n * i.weight) < 1.0


def test_counts_at_382(dataset):
    counts = Counter(idea_labels(dataset))
    assert sum(counts.values()) == 382
    assert set(counts) == set(IDEAS)
    assert counts == Counter(expected_counts(382))


def test_names_unique_and_labelled(dataset):
    names = [sp.name for sp in dataset]
    assert len(set(names)) == len(names)
    for idea, sps in by_idea(dataset).items():
        assert sorted(sp.name for sp in sps) == [f"{idea}_{k:03d}" for k in range(len(sps))]
        assert all(sp.play_mode == IDEAS[idea].play_mode and sp.kind == IDEAS[idea].kind for sp in sps)
    assert idea_labels(dataset) == [sp.idea for sp in dataset]


def test_order_is_shuffled(dataset):
    labels = idea_labels(dataset)
    changes = sum(a != b for a, b in zip(labels, labels[1:]))
    assert changes > len(labels) // 2  # not grouped by idea
    assert labels != sorted(labels)


@pytest.mark.parametrize("n", [0, -1, MAX_DEMONSTRATIONS + 1, 1.5, "382", None, True])
def test_bad_n(n):
    with pytest.raises(ValueError, match=r"\bn\b"):
        generate_demonstrations(n)


@pytest.mark.parametrize("seed", [-1, 0.5, "0", None, False])
def test_bad_seed(seed):
    with pytest.raises(ValueError, match="seed"):
        generate_demonstrations(5, seed=seed)


# -- well formed and sensible --------------------------------------------------------------------
def test_every_setplay_passes_check(dataset):
    for sp in dataset + generate_demonstrations(200, seed=7):
        assert check_setplay(sp) is sp


def test_positions_on_the_pitch(dataset):
    for sp in dataset:
        for x, y in points(sp):
            assert abs(x) <= 15.5 and abs(y) <= 10.5, sp.name


def test_ball_of_the_scene(dataset):
    for sp in dataset:
        bx, by = sp.ball
        if sp.play_mode == "corner":
            sign = 1.0 if sp.kind == "offensive" else -1.0
            assert bx == pytest.approx(sign * CORNER_SPOT[0]) and abs(by) == pytest.approx(CORNER_SPOT[1])
        elif sp.play_mode == "kick_in":
            assert abs(by) == pytest.approx(9.958)
        elif sp.play_mode == "kick_off":
            assert sp.ball == (0.0, 0.0)
        elif sp.play_mode == "goal_kick":
            assert sp.ball == (-14.0, 0.0)


def test_both_sides(dataset):
    groups = by_idea(dataset)
    for idea in ("short_corner", "near_post_cross", "far_post_cross", "zonal_block", "wing_wall_pass"):
        sides = {math.copysign(1.0, sp.ball[1]) for sp in groups[idea]}
        assert sides == {-1.0, 1.0}, idea
    corners = [sp for sp in dataset if sp.play_mode == "corner" and sp.kind == "offensive"]
    assert {sp.ball[1] > 0 for sp in corners} == {True, False}


def test_behaviours_fit_the_kind(dataset):
    for sp in dataset:
        actions = {b.action for st in sp.steps for b in st.behaviours}
        if sp.kind == "defensive":
            assert actions <= DEFENSIVE_ACTIONS, (sp.name, actions)
            finishing = [st for st in sp.steps if st.next_step is None]
            assert len(finishing) == 1
            labels = {n.label for n in finishing[0].condition.nodes()}
            assert "ball_owner:us" in labels  # succeeds when we win the ball
        else:
            assert actions & BALL_ACTIONS, (sp.name, actions)
            assert "ball_owner:them" in {n.label for n in sp.abort.nodes()}  # fails when the ball is lost


def test_passes_within_kicking_range(dataset):
    # the longest kick is 14 m: to a place, or to a teammate where he is (or runs to) in the step
    for sp in dataset:
        for st in sp.steps:
            where = {p.role: (p.x, p.y) for p in st.ours}
            runs = {b.role: b.point for b in st.behaviours if b.action == "move_to"}
            for b in st.behaviours:
                if b.action == "pass_to":
                    to = b.point if b.point is not None else runs.get(b.target, where[b.target])
                    assert math.dist(where[b.role], to) <= 14.0, sp.name


def test_timings_leave_time_to_act(dataset):
    for sp in dataset:
        for st in sp.steps:
            assert 0.0 <= st.wait_time <= 6.0
            assert st.abort_time > st.wait_time + 1.0, sp.name


# -- variation -----------------------------------------------------------------------------------
def test_variation_within_each_idea(dataset):
    varied = 0
    for idea, sps in by_idea(dataset).items():
        first = {tuple((p.x, p.y) for p in sp.steps[0].ours) for sp in sps}
        assert len(first) == len(sps), idea  # no two demonstrations place the players alike
        timings = {(st.wait_time, st.abort_time) for sp in sps for st in sp.steps}
        assert len(timings) > 1, idea
        participants = {(len(sp.our_players), len(sp.their_players)) for sp in sps}
        varied += len(participants) >= 2  # sometimes one more or one fewer
    assert varied >= 10  # in most ideas (spectators rarely change who takes part)


def test_structure_varies_but_ideas_keep_their_shape(dataset):
    groups = by_idea(dataset)
    steps = {idea: Counter(len(sp.steps) for sp in sps) for idea, sps in groups.items()}
    assert sum(len(c) > 1 for c in steps.values()) >= 4  # optional steps in several ideas
    for idea, c in steps.items():
        usual, n = c.most_common(1)[0]
        assert n >= 0.6 * sum(c.values()), idea  # but one structure dominates each idea
    # conditions are written in more than one way by the spectators
    shapes = {st.condition.op for sp in groups["near_post_cross"] for st in sp.steps}
    assert len(shapes) >= 2
    aborts = {sp.abort.label for sp in groups["short_corner"]}
    assert len(aborts) >= 2


def test_many_spectators(dataset):
    authors = Counter(sp.author for sp in dataset)
    assert all(a.startswith("spectator_") and len(a) == len("spectator_00") for a in authors)
    assert 25 <= len(authors) <= 40
    assert max(authors.values()) > 2 * min(authors.values())  # some are more prolific
