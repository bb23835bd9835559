"""The set-play seed's experiment on the leaderboard (``full_match/setplay``): one DQN against the
weak, medium and strong teams in turn, evaluated on as many matches against each; the team before
learning (``scripted``: the plain team) and case-based choice (``casebased``) as references; result
files with a row per opponent; the smoke suite's run of the track end to end."""

from __future__ import annotations

import copy

import pytest

pytest.importorskip("torchrl")

from soccerzoo.cli import main  # noqa: E402
from soccerzoo.leaderboards.results import ResultError, load_results, validate_result  # noqa: E402
from soccerzoo.leaderboards.runner import plan, protocol_of  # noqa: E402
from soccerzoo.leaderboards.suites import SETPLAY_STEPS, SUITES, get_suite  # noqa: E402
from soccerzoo.leaderboards.tracks import REFERENCES, SETPLAY_OPPONENTS, TRACKS, get_track  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore:PettingZoo in TorchRL is tested", "ignore::UserWarning")

TRACK = get_track("full_match/setplay")
SMOKE = get_suite("smoke")


def test_one_track_plays_the_three_opponents_in_turn():
    assert not [name for name in TRACKS if name.startswith("full_match/setplay-")]  # the per-opponent tracks are gone
    assert TRACK.env_args == {"control": "setplay", "opponent": ["weak", "medium", "strong"]}
    assert TRACK.opponents == SETPLAY_OPPONENTS == ("weak", "medium", "strong")
    assert TRACK.references == (*REFERENCES, "casebased")
    assert TRACK.methods == ("random", "scripted", "casebased", "dqn")
    assert TRACK.algos == ("dqn",) and TRACK.score == "goal_difference"
    assert all(not t.opponents for t in TRACKS.values() if t is not TRACK)


@pytest.mark.parametrize("suite, per_opponent", [("smoke", 1), ("standard", 100), ("full", 100)])
def test_the_protocol_evaluates_as_many_matches_against_each_opponent(suite, per_opponent):
    protocol = protocol_of(SUITES[suite], TRACK, "dqn")
    assert protocol["episodes"] == 3 * per_opponent  # rounds of the rotation: consecutive seeds alternate
    assert protocol["env_args"]["opponent"] == list(SETPLAY_OPPONENTS)
    # every method is judged on the same matches: the references' own arguments are not part of the protocol
    assert all(protocol_of(SUITES[suite], TRACK, m) == protocol for m in TRACK.methods)


def test_the_standard_budget_trains_about_100_matches_against_each_opponent():
    overrides = get_suite("standard").train_overrides(TRACK, "dqn")
    assert f"train.steps={SETPLAY_STEPS}" in overrides and SETPLAY_STEPS == 7_600  # 25.3 steps a match, measured
    assert "train.steps=8" in SMOKE.train_overrides(TRACK, "dqn")  # the smoke run stays tiny
    from soccerzoo.baselines.common.config import load_config

    shipped = load_config(env="full_match", algo="dqn", env_args=["control=setplay"])
    assert shipped.env_args["opponent"] == ["weak", "medium", "strong"] and shipped.train.steps == SETPLAY_STEPS


def test_the_plan_runs_the_three_references_once_and_dqn_per_seed(tmp_path):
    specs = plan(get_suite("standard"), tmp_path, tracks=[TRACK.name])
    assert [(s.method, s.seed, s.kind) for s in specs] == [
        ("random", 0, "reference"), ("scripted", 0, "reference"), ("casebased", 0, "reference"),
        *[("dqn", seed, "baseline") for seed in range(5)],
    ]  # fmt: skip


# -- the smoke suite's run of the track, end to end ----------------------------------------------------------------
@pytest.fixture(scope="module")
def smoke_board(tmp_path_factory):
    out = tmp_path_factory.mktemp("setplay-board")
    assert main(["leaderboard", "--suite", "smoke", "--tracks", TRACK.name, "--out", str(out), "--no-progress"]) == 0
    return out, {r["method"]: r for r in load_results(out)}


def test_the_smoke_run_writes_per_opponent_results(smoke_board):
    out, results = smoke_board
    assert sorted(results) == ["casebased", "dqn", "random", "scripted"]
    for data in results.values():
        rows = data["per_opponent"]
        assert list(rows) == list(SETPLAY_OPPONENTS) and data["protocol"]["episodes"] == 3
        assert all(row["episodes"] == 1 and len(row["goals_for"]) == 1 for row in rows.values())
        assert sum(row["wins"] for row in rows.values()) == data["metrics"]["wins"]
        assert all(row["ball_heatmap"] is not None for row in rows.values())
    # the team before learning is the plain team; case-based choice is the third reference
    assert results["scripted"]["config"]["env_args"]["selection"] == "builtin"
    assert results["casebased"]["config"]["env_args"]["selection"] == "case_based"
    assert "selection" not in results["random"]["config"]["env_args"]
    assert results["dqn"]["config"]["env_args"]["opponent"] == ["weak", "medium", "strong"]
    assert results["dqn"]["env_steps"] == 8
    seeds = (out / "seeds.md").read_text()
    for level in SETPLAY_OPPONENTS:
        assert f"| {level} (SoccerZoo) | SoccerZoo, before learning: `scripted`, the plain team, 1 seed | 1 |" in seeds
        assert f"| {level} (SoccerZoo) | SoccerZoo, after learning: `dqn`, 1 seed | 1 |" in seeds
        assert f"- **{level}** (the seed's " in seeds
    assert "(too few matches for an interval)" in seeds
    page = (out / "full_match" / "setplay.md").read_text()
    assert "## Per opponent" in page and "| casebased | strong | 1 |" in page
    for kind in ("curves", "wdl", "heatmap"):
        assert (out / "plots" / f"full_match-setplay-{kind}.png").read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize(
    "change, message",
    [
        (lambda d: d.pop("per_opponent"), r"per_opponent: missing \(track 'full_match/setplay' plays"),
        (lambda d: d["per_opponent"].pop("strong"), "per_opponent: holds \\['medium', 'weak'\\]"),
        (lambda d: d["per_opponent"].update(hard=d["per_opponent"]["weak"]), "per_opponent: holds"),
        (lambda d: d["per_opponent"]["weak"].update(episodes=2), "per_opponent: 4 matches in all, the protocol.s 3"),
        (lambda d: d["per_opponent"]["weak"]["goals_for"].append(0), "per_opponent.weak: 2 goals_for"),
        (lambda d: d["per_opponent"]["weak"]["goals_for"].__setitem__(0, 9), "per_opponent.weak.wins"),
        (lambda d: d["per_opponent"]["weak"].update(goals_for_mean=7.0), "per_opponent.weak.goals_for_mean"),
        (lambda d: d["per_opponent"]["weak"].update(ball_heatmap=[[0.5, 0.1]]), "weak.ball_heatmap: shares"),
        (lambda d: d["per_opponent"]["weak"].pop("draws"), r"per_opponent.weak.draws: missing"),
        (lambda d: d["per_opponent"]["weak"]["goals_against"].__setitem__(0, -1), "goals_against"),
        (lambda d: d["per_opponent"].update({"Weak!": {}}), "not a level name"),
    ],
)
def test_the_validator_checks_the_per_opponent_rows(smoke_board, change, message):
    _, results = smoke_board
    good = results["scripted"]
    validate_result(copy.deepcopy(good))
    bad = copy.deepcopy(good)
    change(bad)
    with pytest.raises(ResultError, match=message):
        validate_result(bad, "sub.json")


def test_other_tracks_hold_no_per_opponent_rows_and_no_casebased_reference(smoke_board):
    _, results = smoke_board
    players = get_track("full_match/players")
    protocol = {**protocol_of(SMOKE, players, "dqn"), "episodes": 3}
    other = copy.deepcopy(results["dqn"])
    other.update(track=players.name, protocol=protocol)
    with pytest.raises(ResultError, match="plays one opponent: no per_opponent"):
        validate_result(other, "sub.json", protocol=protocol)
    ref = copy.deepcopy(results["casebased"])
    ref.update(track=players.name, protocol=protocol)
    del ref["per_opponent"]
    refused = r"a reference on track 'full_match/players' is one of \['random', 'scripted'\]"
    with pytest.raises(ResultError, match=refused):
        validate_result(ref, "sub.json", protocol=protocol)


def test_an_evaluation_that_misses_an_opponent_of_the_rotation_is_refused():
    from soccerzoo.baselines.common.evaluation import reference_policy
    from soccerzoo.leaderboards.runner import _evaluate

    protocol = {**protocol_of(SMOKE, TRACK, "scripted"), "episodes": 2}  # seeds 1e6, 1e6 + 1: medium, strong
    protocol["env_args"] = {**protocol["env_args"], "selection": "builtin"}
    with pytest.raises(ValueError, match="no evaluation match was against 'weak'"):
        _evaluate(TRACK, protocol, reference_policy("scripted"))
