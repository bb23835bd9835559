"""The leaderboard's tables and plots from synthetic result files, checked against hand-computed values.

The synthetic results follow their suite's protocol, as the tables rank nothing else; so that
each run can have two matches, the smoke suite here plays two evaluation matches per run
(its own plays one).
"""

from __future__ import annotations

import dataclasses
import functools
import math
import random
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from soccerzoo.baselines.metrics import iqm, stratified_bootstrap_ci
from soccerzoo.leaderboards.plots import heatmaps, learning_curves, wdl_bars, write_plots
from soccerzoo.leaderboards.results import validate_result
from soccerzoo.leaderboards.suites import SUITES
from soccerzoo.leaderboards.tables import (
    CORNER_CROSSER,
    CORNER_KICKER_KICK,
    curve_on_grid,
    format_number,
    rank,
    summarise,
    write_seeds_table,
    write_tables,
)
from soccerzoo.leaderboards.tracks import EVAL_SEED, TRACKS

PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(autouse=True)
def two_matches_per_smoke_run(monkeypatch):
    smoke = SUITES["smoke"]
    monkeypatch.setitem(SUITES, "smoke", dataclasses.replace(smoke, eval_episodes={**smoke.eval_episodes, "match": 2}))


def make_result(
    track_name: str,
    method: str,
    seed: int = 0,
    *,
    score: float = 0.0,
    spread: float = 1.0,
    suite: str = "smoke",
    matches: list[tuple[int, int]] | None = None,
    curve: list[tuple[int, float]] | None = None,
    heatmap: list[list[float]] | None = None,
    metrics: dict[str, Any] | None = None,
    wall_time_s: float = 10.0,
    per_opponent: dict[str, list[tuple[int, int]]] | None = None,
) -> dict[str, Any]:
    """A result that passes validate_result: episode returns ``score -/+ spread`` (so return_mean is ``score``
    and return_std ``spread``) or, for a match track, one episode per ``(goals for, goals against)``; repeated
    to the suite's number of evaluation episodes (which keeps the mean and the std), 2 for an external one.
    On a track of several opponents, ``per_opponent`` gives each opponent's matches instead (each repeated to
    its share of the episodes, played in rotation order), and ``heatmap`` is every opponent's too."""
    track = TRACKS[track_name]
    kind = "reference" if method in track.references else "baseline" if method in track.algos else "external"
    if kind == "external":
        suite = "external"
    env_args = track.env_args_for(method, evaluation=True)
    episodes = 2
    if suite in SUITES:
        env_args = SUITES[suite].env_args(track, method, evaluation=True)
        episodes = SUITES[suite].episodes(track)
    m: dict[str, Any] = {}
    rows = None
    if track.opponents:
        assert per_opponent is not None and sorted(per_opponent) == sorted(track.opponents)
        share = episodes // len(track.opponents)
        filled = {level: per_opponent[level] * (share // len(per_opponent[level])) for level in track.opponents}
        matches = [filled[level][i] for i in range(share) for level in track.opponents]
        rows = {}
        for level, played in filled.items():
            gf, ga = [g for g, _ in played], [g for _, g in played]
            rows[level] = {"episodes": share, "wins": sum(a > b for a, b in played),
                           "draws": sum(a == b for a, b in played), "losses": sum(a < b for a, b in played),
                           "goals_for": gf, "goals_against": ga, "goals_for_mean": sum(gf) / share,
                           "goals_against_mean": sum(ga) / share, "goal_difference": (sum(gf) - sum(ga)) / share,
                           "ball_heatmap": heatmap}  # fmt: skip
    if track.kind == "match":
        assert matches and episodes % len(matches) == 0, "a match track needs matches that fill the protocol's"
        matches = matches * (episodes // len(matches))
        returns = [float(gf - ga) for gf, ga in matches]
        gf = sum(g for g, _ in matches) / len(matches)
        ga = sum(g for _, g in matches) / len(matches)
        m.update(
            wins=sum(a > b for a, b in matches),
            draws=sum(a == b for a, b in matches),
            losses=sum(a < b for a, b in matches),
            goals_for_mean=gf,
            goals_against_mean=ga,
            goal_difference=gf - ga,
            success_rate=None,
        )
    else:
        returns = [score - spread, score + spread] * (episodes // 2)
    mean = sum(returns) / len(returns)
    m.update(
        episodes=len(returns),
        return_mean=mean,
        return_std=math.sqrt(sum((r - mean) ** 2 for r in returns) / len(returns)),
    )
    m.update(metrics or {})
    m["score"] = m["goal_difference"] if track.score == "goal_difference" else m["return_mean"]
    if kind == "reference":
        learning_curve, env_steps = [], 0
    else:
        points = curve if curve is not None else [(0, score - 2.0), (100, score)]
        learning_curve = [{"step": s, "return_mean": v} for s, v in points]
        env_steps = max([s for s, _ in points], default=0)
    data = {
        "format": "soccerzoo-leaderboard-result",
        "version": 1,
        "track": track_name,
        "suite": suite,
        "method": method,
        "kind": kind,
        "seed": seed,
        "config": {"policy": method} if kind == "reference" else {"algo": method},
        "protocol": {"env": track.env, "env_args": env_args, "episodes": len(returns), "eval_seed": EVAL_SEED},
        "metrics": m,
        "episode_returns": returns,
        "ball_heatmap": heatmap,
        **({"per_opponent": rows} if rows is not None else {}),
        "learning_curve": learning_curve,
        "env_steps": env_steps,
        "wall_time_s": wall_time_s,
        "hardware": {"machine": "x86_64", "cpus": 2, "device": "cpu"},
        "versions": {"soccerzoo": "0.1.0"},
        "commit": None,
        "created": "2026-12-15T02:00:00Z",
    }
    return validate_result(data)


def _heat(attack: float) -> list[list[float]]:
    """A 15 x 10 heat map with weight growing towards x = +15 m as ``attack`` grows."""
    x = np.linspace(0.0, 1.0, 15)[:, None] * np.ones((1, 10))
    w = np.exp(attack * x)
    return (w / w.sum()).tolist()


VSSS_SAC = [1.0, 2.0, 3.0, 10.0]  # IQM: drop one from each end -> (2 + 3) / 2 = 2.5; mean 4


def synthetic_results(*, seeds_ddpg: int = 2, suite: str = "smoke") -> list[dict[str, Any]]:
    make = functools.partial(make_result, suite=suite)
    results = []
    # vsss/attacker: random 0, scripted 2 -> normalised = score / 2
    for s in (0, 1):
        results.append(make("vsss/attacker", "random", s, score=0.0))
        results.append(make("vsss/attacker", "scripted", s, score=2.0))
    for s, v in enumerate(VSSS_SAC):
        curve = [(0, 0.0), (50, v / 2), (100, v)]
        results.append(
            make(
                "vsss/attacker",
                "sac",
                s,
                score=v,
                curve=curve,
                metrics={"success_rate": 0.25, "final_difficulty": 0.55},
            )
        )
    ddpg_scores = [1.0, 1.5][:seeds_ddpg]
    for s, v in enumerate(ddpg_scores):
        curve = [(0, 0.0), (40, 3.0), (100, v)]  # peaks, then falls while the difficulty rises
        results.append(make("vsss/attacker", "ddpg", s, score=v, curve=curve, metrics={"final_difficulty": 1.0}))
    # the difficulty along ddpg's curve
    for r in results:
        if r["method"] == "ddpg":
            for p, d in zip(r["learning_curve"], (0.1, 0.25, 1.0)):
                p["final_difficulty"] = d
    # corner_kick/macro: td3 and sac tie on IQM (2.5), sac has the higher mean (3.75 > 2.5)
    for s, (a, b) in enumerate(zip([1.0, 2.0, 3.0, 4.0], [0.0, 2.0, 3.0, 10.0])):
        agents = {"return_kicker_mean": 1.25, "return_crosser_mean": -2.5}
        results.append(make("corner_kick/macro", "td3", s, score=a, metrics=agents))
        results.append(make("corner_kick/macro", "sac", s, score=b, metrics=agents))
    results.append(make("corner_kick/macro", "random", 0, score=-1.0, metrics={"return_kicker_mean": -0.5}))
    # full_match/setplay: dqn two seeds, two matches against each opponent a run
    for method, seed, heat, weak, medium, strong in SETPLAY_MATCHES:
        per_opponent = {"weak": weak, "medium": medium, "strong": strong}
        results.append(make(SETPLAY, method, seed, per_opponent=per_opponent, heatmap=_heat(heat)))
    return results


SETPLAY = "full_match/setplay"
# (method, seed, heat map's attack, weak, medium and strong matches): against weak DQN wins more with no
# interval-clear change in goal difference, against medium it is worse, against strong clearly better
SETPLAY_MATCHES = (
    ("dqn", 0, 3.0, [(2, 0), (1, 1)], [(0, 1), (0, 1)], [(0, 3), (0, 2)]),
    ("dqn", 1, 2.0, [(0, 1), (3, 0)], [(0, 1), (0, 1)], [(0, 3), (0, 2)]),
    ("scripted", 0, 0.0, [(1, 1), (0, 0)], [(1, 0), (1, 0)], [(0, 5), (0, 5)]),
    ("random", 0, -1.0, [(0, 2), (0, 1)], [(0, 1), (0, 2)], [(0, 6), (0, 6)]),
)


def _table_rows(text: str, header_start: str) -> list[list[str]]:
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith(f"| {header_start}"))
    rows = []
    for line in lines[start + 2 :]:
        if not line.startswith("|"):
            break
        rows.append([c.strip() for c in line.strip("|").split(" | ")])
    return rows


def _files(root: Path) -> dict[str, bytes]:
    return {str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()}


# ---------------------------------------------------------------------------------------------------------------------


def test_summary_matches_hand_computed_values() -> None:
    summary = summarise(synthetic_results())
    sac = summary["vsss/attacker"]["sac"]
    assert sac.seeds == 4 and sac.scores == tuple(VSSS_SAC)
    assert sac.iqm.point == pytest.approx(2.5)
    assert sac.iqm == stratified_bootstrap_ci(VSSS_SAC, iqm)  # the CI is the metrics module's
    assert sac.score_mean == pytest.approx(4.0)
    assert sac.score_std == pytest.approx(math.sqrt((9 + 4 + 1 + 36) / 4))
    assert sac.return_mean == pytest.approx(4.0) and sac.return_std == pytest.approx(1.0)
    assert sac.success_rate == pytest.approx(0.25) and sac.final_difficulty == pytest.approx(0.55)
    assert sac.env_steps == 100 and sac.wall_time_s == 10.0
    # normalised: lo = random's mean 0, hi = scripted's mean 2
    assert sac.normalised_scores == pytest.approx((0.5, 1.0, 1.5, 5.0))
    assert sac.normalised_iqm.point == pytest.approx(1.25)
    assert summary["vsss/attacker"]["scripted"].normalised_iqm.point == pytest.approx(1.0)
    ddpg = summary["vsss/attacker"]["ddpg"]
    assert ddpg.iqm.point == pytest.approx(1.25) and ddpg.success_rate is None
    one = summarise([make_result("vsss/attacker", "sac", 0, score=3.0)])["vsss/attacker"]["sac"]
    assert (one.iqm.point, one.iqm.low, one.iqm.high) == (3.0, 3.0, 3.0)  # one seed: the point
    assert one.normalised_iqm is None  # no references


def test_match_sums_and_per_agent_returns() -> None:
    summary = summarise(synthetic_results())
    dqn = summary[SETPLAY]["dqn"]
    # 6 matches a seed (2 against each opponent): seed 0 W1 D1 L4, seed 1 W1 D0 L5; 3 goals for, 8 against each
    assert (dqn.matches, dqn.wins, dqn.draws, dqn.losses) == (12, 2, 1, 9)
    assert dqn.goals_for_mean == pytest.approx(0.5) and dqn.goals_against_mean == pytest.approx(8 / 6)
    assert dqn.scores == pytest.approx((-5 / 6, -5 / 6)) and dqn.success_rate is None
    # random scores -3, scripted -8 / 6: dqn normalised (-5 / 6 + 3) / (3 - 8 / 6) = 1.3
    assert dqn.normalised_scores == pytest.approx((1.3, 1.3))
    td3 = summary["corner_kick/macro"]["td3"]
    assert td3.agent_returns == {"crosser": pytest.approx(-2.5), "kicker": pytest.approx(1.25)}
    # hi == lo: no normalisation
    same = [make_result("vsss/attacker-hard", m, 0, score=1.0) for m in ("random", "scripted", "sac")]
    assert summarise(same)["vsss/attacker-hard"]["sac"].normalised_iqm is None


def test_rank_breaks_iqm_ties_by_mean() -> None:
    methods = summarise(synthetic_results())["corner_kick/macro"]
    assert methods["td3"].iqm.point == pytest.approx(methods["sac"].iqm.point)
    assert [s.method for s in rank(methods)] == ["sac", "td3", "random"]


def test_readme_track_pages_and_formatting(tmp_path: Path) -> None:
    paths = write_tables(synthetic_results(), tmp_path, suite_name="smoke", wall_time_s=192.0, hardware="2 CPUs")
    names = sorted(str(p.relative_to(tmp_path)) for p in paths)
    assert names == [
        "README.md",
        "corner_kick/macro.md",
        "full_match/setplay.md",
        "seeds.md",
        "vsss/attacker.md",
    ]
    readme = (tmp_path / "README.md").read_text()
    assert "Produced by the `smoke` suite" in readme and "This is a smoke suite" in readme
    assert "say nothing about the methods" in readme
    assert "Hardware: 2 CPUs." in readme and "3 min 12 s" in readme
    rows = {r[0]: r for r in _table_rows(readme, "track")}
    assert rows["`vsss/attacker`"][1] == "sac"
    assert rows["`vsss/attacker`"][2].startswith("2.50 [") and rows["`vsss/attacker`"][3].startswith("1.25 [")
    assert rows["`corner_kick/macro`"][1] == "sac"  # the IQM tie goes to the higher mean
    assert rows["`corner_kick/macro`"][3] == "–"  # no scripted reference: not normalised
    assert rows["`full_match/setplay`"][1] == "dqn"
    assert rows["`vsss/attacker`"][4:] == ["4", "2–4", "[vsss/attacker](vsss/attacker.md)"]
    assert "No results for: " in readme and "`full_match/players`" in readme
    # across tracks: sac on vsss/attacker only; P(sac > ddpg) = (0.5 + 0 + 6) / 8
    assert re.search(r"\| sac \| 1: `vsss/attacker` \| 4 \| 1\.25 \[", readme)
    assert re.search(r"\| sac \| td3 \| 1: `corner_kick/macro` \| 4 / 4 \| ", readme)
    assert "| ddpg | sac | 1: `vsss/attacker` | 2 / 4 | 0.188 [" in readme  # 1 - 0.8125

    page = (tmp_path / "vsss" / "attacker.md").read_text()
    assert TRACKS["vsss/attacker"].description in page and '"difficulty": 1.0' in page and '"max_cycles": 100' in page
    assert "held-out seeds 1000000 to 1000001" in page
    table = _table_rows(page, "method")
    assert [r[0] for r in table] == ["sac", "scripted", "ddpg", "random"]  # IQM 2.5, 2, 1.25, 0
    sac = table[0]
    assert sac[2] == "4" and sac[5] == f"4.00 ± {format_number(math.sqrt(12.5))}" and sac[6] == "4.00 ± 1.00"
    assert sac[7] == "0.250" and sac[8] == "0.550" and sac[9] == "100" and sac[10] == "10.0"
    assert table[3][4].startswith("0 [0, 0]") and table[3][7] == "–"  # random: normalised 0; no success rate
    not_run = [m for m in TRACKS["vsss/attacker"].methods if m not in ("random", "scripted", "sac", "ddpg")]
    assert f"Not run: {', '.join(not_run)}." in page

    match_page = (tmp_path / "full_match" / "setplay.md").read_text()
    header = next(line for line in match_page.splitlines() if line.startswith("| method"))
    assert "W / D / L" in header and "final difficulty" not in header
    dqn = _table_rows(match_page, "method")[0]
    assert dqn[0] == "dqn" and dqn[7] == "–" and dqn[8] == "2 / 1 / 9" and dqn[9:11] == ["0.500", "1.33"]
    # a row per method and opponent, goals per match with 95% intervals over the matches of all seeds
    per = {(r[0], r[1]): r[2:] for r in _table_rows(match_page, "method | opponent")}
    assert per["dqn", "weak"] == ["4", "2 / 1 / 1", "1.50 [0.23, 2.77]", "0.50 [0.00, 1.07]", "1.00 [-0.79, 2.79]"]
    assert per["scripted", "strong"] == ["2", "0 / 0 / 2", "0.00 [0.00, 0.00]", "5.00 [5.00, 5.00]",
                                         "-5.00 [-5.00, -5.00]"]  # fmt: skip
    assert len(per) == 9 and "Not run: casebased." in match_page


def test_too_few_seeds_sentence_and_standard_suite(tmp_path: Path) -> None:
    results = [r for r in synthetic_results(seeds_ddpg=1, suite="standard") if r["seed"] == 0]
    write_tables(results, tmp_path, suite_name="standard")
    readme = (tmp_path / "README.md").read_text()
    assert "Produced by the `standard` suite: budgets that separate the methods" in readme
    assert "smoke" not in readme
    assert "Too few seeds for the probability of improvement" in readme
    assert "Smoke suite" not in (tmp_path / "seeds.md").read_text()


def test_deterministic_and_atomic(tmp_path: Path) -> None:
    results = synthetic_results()
    write_plots(results, tmp_path / "a")
    write_tables(results, tmp_path / "a", suite_name="smoke")
    shuffled = list(results)
    random.Random(3).shuffle(shuffled)
    write_plots(shuffled, tmp_path / "b")
    write_tables(shuffled, tmp_path / "b", suite_name="smoke")
    a, b = _files(tmp_path / "a"), _files(tmp_path / "b")
    md = {k: v for k, v in a.items() if k.endswith(".md")}
    assert md and md == {k: v for k, v in b.items() if k.endswith(".md")}
    assert sorted(a) == sorted(b)
    write_tables(results, tmp_path / "a", suite_name="smoke")  # again over the old files
    assert {k: v for k, v in _files(tmp_path / "a").items() if k.endswith(".md")} == md
    assert not list(tmp_path.rglob("*.tmp")) and not [p for p in tmp_path.rglob(".*") if p.is_file()]


def test_plots_are_png_and_linked(tmp_path: Path) -> None:
    results = synthetic_results()
    write_tables(results, tmp_path, suite_name="smoke")  # the commands write the tables first, then the plots
    paths = write_plots(results, tmp_path)
    names = sorted(p.name for p in paths)
    assert names == [
        "corner_kick-macro-curves.png",
        "full_match-setplay-curves.png",
        "full_match-setplay-heatmap.png",
        "full_match-setplay-wdl.png",
        "vsss-attacker-curves.png",
    ]
    for p in paths:
        assert p.parent == tmp_path / "plots" and p.read_bytes()[:8] == PNG
    page = (tmp_path / "full_match" / "setplay.md").read_text()
    for kind in ("curves", "wdl", "heatmap"):
        assert f"](../plots/full_match-setplay-{kind}.png)" in page
    assert "](../plots/vsss-attacker-curves.png)" in (tmp_path / "vsss" / "attacker.md").read_text()
    links = set(re.findall(r"\]\(\.\./plots/([^)]+)\)", "".join(p.read_text() for p in tmp_path.rglob("*.md"))))
    assert links == set(names)  # every plot linked, every link a plot
    # each function on its own; one seed gives a band of zero width
    one = [r for r in results if r["track"] == "vsss/attacker" and r["seed"] == 0]
    assert learning_curves(one, tmp_path / "one.png").read_bytes()[:8] == PNG
    setplay = [r for r in results if r["track"] == SETPLAY]
    assert wdl_bars(setplay, tmp_path / "w.png").read_bytes()[:8] == PNG
    assert heatmaps(setplay, tmp_path / "h.png").read_bytes()[:8] == PNG
    with pytest.raises(ValueError, match="not a match track"):
        wdl_bars(one, tmp_path / "x.png")
    with pytest.raises(ValueError, match="one track"):
        learning_curves(results, tmp_path / "x.png")
    assert not list(tmp_path.rglob("*.tmp"))


def test_curve_on_grid_interpolates_within_the_common_range() -> None:
    a = make_result("vsss/attacker", "sac", 0, curve=[(0, 0.0), (100, 10.0)])
    b = make_result("vsss/attacker", "sac", 1, curve=[(20, 2.0), (60, 6.0), (120, 0.0)])
    steps, values = curve_on_grid([a, b])
    assert steps.tolist() == [20.0, 60.0, 100.0]
    assert values.tolist() == [[2.0, 6.0, 10.0], [2.0, 6.0, 2.0]]


def test_seeds_table(tmp_path: Path) -> None:
    path = write_seeds_table(synthetic_results(), tmp_path / "seeds.md")
    text = path.read_text()
    # the seeds' constants with their sources
    for constant in ("000_d18919ae769b2d43.txt", "001_057721502ba603a0.txt", "003_54e0f95a499ec3e4.txt"):
        assert constant in text
    assert "| weak (seed: WITS-FC) | seed, before learning (Table 1) | 100 | 59 | 41 | 0 | 0.87 | 0.00 |" in text
    assert "| weak (seed: WITS-FC) | seed, after learning (Table 2) | 100 | 67 | 33 | 0 | 1.03 | 0.00 |" in text
    assert "| medium (seed: ITAndroids) | seed, before learning (Table 1) | 100 | 16 | 58 | 26 | 0.31 | 0.41 |" in text
    assert "| strong (seed: magmaOffenburg) | seed, after learning (Table 2) | 100 | 0 | 0 | 100 | 0.01 | 5.14 |" in (
        text
    )
    assert f"| {format_number(CORNER_KICKER_KICK)} |" in text and "1.16" in text and "about -3.30" in text
    assert CORNER_KICKER_KICK == 1.42 and CORNER_CROSSER == -3.3
    # SoccerZoo's numbers from the results
    # per opponent, W/D/L summed over seeds, goals per match with 95% intervals over matches (clipped at 0)
    assert ("| weak (SoccerZoo) | SoccerZoo, after learning: `dqn`, 2 seeds | 4 | 2 | 1 | 1 | 1.50 [0.23, 2.77] | "
            "0.50 [0.00, 1.07] |") in text  # fmt: skip
    assert ("| weak (SoccerZoo) | SoccerZoo, before learning: `scripted`, the plain team, 1 seed | 2 | 0 | 2 | 0 | "
            "0.50 [0.00, 1.48] | 0.50 [0.00, 1.48] |") in text  # fmt: skip
    assert ("| strong (SoccerZoo) | SoccerZoo, after learning: `dqn`, 2 seeds | 4 | 0 | 0 | 4 | 0.00 [0.00, 0.00] | "
            "2.50 [1.93, 3.07] |") in text  # fmt: skip
    assert "| `corner_kick/macro` | td3 | 4 | 1.25 | -2.50 | 2.50 | – |" in text
    assert "| `corner_kick/macro-defended` | td3 | not run |" in text
    assert "| `vsss/attacker` | sac | 4 | 2.50 [" in text and "| `vsss/attacker-hard` | sac | not run |" in text
    # the generated comparison says what the numbers show
    # the verdict per opponent: the change in goal difference with its 95% interval, wins, the seed's direction
    assert "SoccerZoo (4 matches of `dqn` over 2 seeds, 2 of `scripted`)" in text
    # weak: gd 0 -> 1, var 10/3 over 4 matches and 0 over 2: 1 +- 1.96 sqrt(10/12)
    assert (
        "goal difference per match 0.00 → 1.00, a change of 1.00 [-0.79, 2.79]: no change told apart from none, "
        "where the seed's improves; wins 0% → 50.0% of the matches, as in the seed (more wins)"
    ) in text
    assert ("goal difference per match 1.00 → -1.00, a change of -2.00 [-2.00, -2.00]: learning worsens it, unlike "
            "the seed; wins 100% → 0% of the matches (fewer wins, where the seed's team after learning has more "
            "wins)") in text  # fmt: skip
    assert ("goal difference per match -5.00 → -2.50, a change of 2.50 [1.93, 3.07]: learning improves it, as in "
            "the seed; wins 0% → 0% of the matches, as in the seed (no change)") in text  # fmt: skip
    assert "Seed: wins 16 → 26 of 100, goal difference per match -0.10 → 0.17: learning improves" in text
    without = write_seeds_table([r for r in synthetic_results() if r["method"] != "dqn"], tmp_path / "b.md")
    assert "| medium (SoccerZoo) | SoccerZoo, after learning: `dqn` | not run |" in without.read_text()
    assert "SoccerZoo: `dqn` not run against medium, so there is nothing to compare." in without.read_text()
    assert "kicker 1.25 (below the seed's 1.42; positive, as in the seed; above `random`'s -0.500)" in text
    assert "crosser -2.50 (above the seed's -3.30; negative, as in the seed)" in text
    assert "IQM return of SAC 2.50, of DDPG 1.25: SAC is ahead, as in the seed" in text
    assert "neither scored in every evaluation episode" not in text  # ddpg has no success rate
    assert "SAC did not score in every evaluation episode, as in the seed" in text
    assert "it falls while the difficulty rises, as in the seed" in text
    assert "peaks at 3.00 (step 40, curriculum difficulty 0.250) and ends at 1.25 (step 100, difficulty 1.00)" in text
    assert "Smoke suite" in text and "Smoke budgets cannot test the seed's claims" in text


def test_bad_input(tmp_path: Path) -> None:
    results = synthetic_results()
    with pytest.raises(ValueError, match="no results"):
        summarise([])
    with pytest.raises(ValueError, match="no results"):
        write_tables([], tmp_path, suite_name="smoke")
    with pytest.raises(ValueError, match="no results"):
        write_plots([], tmp_path)
    bad = dict(results[0], track="vsss/nowhere")
    with pytest.raises(ValueError, match="unknown track"):
        write_tables([bad], tmp_path, suite_name="smoke")
    with pytest.raises(ValueError, match="both vsss/attacker / random / seed 0"):
        summarise([results[0], dict(results[0])])
    with pytest.raises(ValueError, match="unknown suite"):
        write_tables(results, tmp_path, suite_name="tiny")
    with pytest.raises(ValueError, match="some results come from"):
        write_tables(results, tmp_path, suite_name="standard")
    with pytest.raises(ValueError, match="list of result dicts"):
        summarise(results[0])
    assert not list(tmp_path.rglob("*"))  # nothing written


def test_format_number() -> None:
    cases = [(0.5, "0.500"), (12.345, "12.3"), (9.996, "10.0"), (123.4, "123"), (1234.6, "1,235"), (0.0, "0"),
             (-0.0, "0"), (-4.0, "-4.00"), (0.0001234, "1.23e-04"), (None, "–")]  # fmt: skip
    for value, text in cases:
        assert format_number(value) == text, value


def test_the_readme_names_the_commit_of_its_results():
    from soccerzoo.leaderboards.tables import code_line

    assert code_line([{"commit": "abc"}, {"commit": "abc"}]) == "Code: every result comes from SoccerZoo commit `abc`."
    mixed = code_line([{"commit": "abc"}, {"commit": "def"}, {"commit": None}])
    assert "3 different commits" in mixed and "`abc` (1 result)" in mixed and "`unknown` (1 result)" in mixed


def _training_run(points: list[tuple[int, float, float]]) -> dict[str, Any]:
    return {"training_curve": [{"step": s, "difficulty": d, "return_window_mean": r} for s, d, r in points]}


def test_the_seeds_difficulty_claims_read_the_training_curves() -> None:
    """Figures 5-6: per difficulty the mean of the moving average; the verdict from the change
    between the last level and the best before it, with a 95% interval over seeds."""
    from soccerzoo.leaderboards.tables import _difficulty_claim, training_return_by_level

    run = _training_run([(10, 0.1, 50.0), (20, 0.1, 150.0), (30, 1.0, 20.0)])
    assert training_return_by_level(run) == {0.1: 100.0, 1.0: 20.0}
    falling = [_training_run([(10, 0.1, 100.0 + k), (20, 1.0, 20.0 + k)]) for k in range(3)]
    text = _difficulty_claim("ddpg", falling, "decline")
    assert "3 seeds of 3 climbed" in text and "-80.0 [-80.0, -80.0]" in text
    assert text.endswith("So it falls as the difficulty rises, as the seed's DDPG does.")
    assert _difficulty_claim("sac", falling, "stabilise").endswith("unlike the seed's SAC.")
    holding = [_training_run([(10, 0.1, 100.0), (20, 1.0, 110.0 + 10 * k)]) for k in range(3)]
    assert _difficulty_claim("sac", holding, "stabilise").endswith("as the seed's SAC stabilises.")
    assert _difficulty_claim("ddpg", holding, "decline").endswith("unlike the seed's DDPG.")
    mixed = [_training_run([(10, 0.1, 100.0), (20, 1.0, 100.0 + d)]) for d in (-50.0, 40.0)]
    assert "does not settle whether it falls" in _difficulty_claim("ddpg", mixed, "decline")
    stuck = [_training_run([(10, 0.1, -30.0)])]
    assert "No seed left the first level" in _difficulty_claim("ddpg", stuck, "decline")
    assert "no training curve" in _difficulty_claim("ddpg", [{}], "decline")
