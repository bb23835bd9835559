"""The command-line tools run and print what they promise (speed is never asserted)."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from soccerzoo import cli
from soccerzoo.benchmark import corner_kick_reference, curriculum_calibration, full_match_levels, throughput


def test_demo_prints_goal_rates(capsys):
    assert cli.main(["demo", "--worlds", "8", "--difficulties", "0", "1"]) == 0
    out = capsys.readouterr().out
    assert "scripted" in out and "random" in out and "scored" in out
    assert out.count("%") >= 12
    assert "corner_kick_v0 (macro mode): 8 set plays per row" in out and "goalkeeper + 2 defenders" in out


def test_demo_rejects_a_bad_difficulty(capsys):
    with pytest.raises(SystemExit):
        cli.main(["demo", "--difficulties", "1.5"])
    assert "difficulty must be in [0, 1]" in capsys.readouterr().err


def test_throughput_benchmark_writes_its_results(tmp_path, capsys):
    out = tmp_path / "speed.json"
    argv = ["vsss", "--seconds", "0.05", "--batch-sizes", "1", "80", "--threads", "1", "2", "--no-starts"]
    assert throughput.main([*argv, "--json", str(out)]) == 0
    data = json.loads(out.read_text())
    rows = {(row["name"], row["batch"]): row for row in data["results"]}
    for name in ("api-floor (dicts only)", "parallel_env", "parallel_env difficulty=0"):
        assert rows[name, 1]["rate"] > 0 and rows[name, 1]["unit"] == "steps/s"
    for threads in (1, 2):
        for batch in (1, 80):
            assert rows[f"batched_env num_threads={threads}", batch]["rate"] > 0
    shares = [row["rate"] for (name, _), row in rows.items() if name.startswith("parallel_env step share")]
    assert len(shares) == 3 and all(0 <= v <= 1 for v in shares) and sum(shares) == pytest.approx(1.0, abs=0.2)
    assert "steps/s" in capsys.readouterr().out


def test_full_match_throughput_reports_rates_the_match_and_the_kernel_share(tmp_path, capsys):
    out = tmp_path / "full.json"
    argv = ["full_match", "--seconds", "0.05", "--batch-sizes", "4", "--threads", "1", "--half-time-s", "2",
            "--json", str(out)]  # fmt: skip
    assert throughput.main(argv) == 0
    report = json.loads(out.read_text())
    assert report["settings"]["threads"] == [1] and report["settings"]["batch_sizes"] == [4]
    rows = {row["name"]: row for row in report["results"]}
    assert rows["parallel_env, 22 agents, random skills"]["rate"] > 0
    assert 0 < rows["parallel_env, 22 agents, random skills: fraction of the api-floor"]["rate"] < 1
    assert rows["batched_env 11 agents v medium, num_threads=1"]["unit"] == "env-steps/s"
    match = [r for n, r in rows.items() if n.startswith("one match of two 2 s halves")]
    assert len(match) == 1 and match[0]["unit"] == "s" and match[0]["rate"] > 0
    assert 0 < rows["22 agents, time in the simulation step"]["rate"] < 1


def test_corner_kick_throughput_reports_episodes_and_where_the_time_goes(tmp_path, capsys):
    out = tmp_path / "corner.json"
    assert throughput.main(["corner_kick", "--seconds", "0.05", "--json", str(out)]) == 0
    rows = {row["name"]: row for row in json.loads(out.read_text())["results"]}
    macro = rows["macro, random actions"]
    assert macro["unit"] == "episodes/s" and macro["rate"] > 0
    assert macro["cycles"] > 0 and macro["bullet_steps"] + macro["rolled_steps"] > 0
    assert rows["continuous, random actions"]["unit"] == "steps/s"
    assert 0 < rows["macro, random: share in pybullet.stepSimulation"]["rate"] < 1


def test_corner_kick_reference_rates(tmp_path, capsys):
    out = tmp_path / "ref.json"
    assert corner_kick_reference.main(["--episodes", "20", "--json", str(out)]) == 0
    rows = json.loads(out.read_text())["results"]
    assert {r["policy"] for r in rows} == {"scripted", "random"}
    for r in rows:
        lo, hi = r["goal_rate_ci95"]
        assert 0 <= lo <= r["goal_rate"] <= hi <= 1
        assert sum(r["outcomes"].values()) == pytest.approx(1.0)


def test_curriculum_calibration_prints_levels_and_climbs(capsys, tmp_path):
    argv = ["--episodes", "8", "--difficulties", "0", "1", "--climb-episodes", "4", "--worlds", "4",
            "--json", str(tmp_path / "c.json")]  # fmt: skip
    assert curriculum_calibration.main(argv) == 0
    out = capsys.readouterr().out
    rows = [line for line in out.splitlines() if line.split()[:1] in (["scripted"], ["random"], ["still"])]
    assert len(rows) == 3 * 2 + 3  # a row per policy and difficulty, then a climb per policy
    doc = json.loads((tmp_path / "c.json").read_text())
    assert {c["policy"] for c in doc["climbs"]} == set(curriculum_calibration.POLICIES)
    assert all(c["episodes"] >= 4 for c in doc["climbs"])


def test_console_script_is_installed():
    out = subprocess.run([sys.executable, "-m", "soccerzoo", "--help"], capture_output=True, text=True)
    assert out.returncode == 0 and "demo" in out.stdout


def test_contact_overlap_measurement_runs(capsys):
    from soccerzoo.benchmark import contact_overlap

    assert contact_overlap.main(["--worlds", "4", "--steps", "20"]) == 0
    out = capsys.readouterr().out
    assert out.count("robot-robot") == 3 and "ramming" in out


def test_full_match_levels_prints_the_table_and_writes_consistent_results(tmp_path, capsys):
    out = tmp_path / "levels.json"
    argv = ["--matches", "3", "--half-time-s", "3", "--opponents", "weak", "strong", "--json", str(out)]
    assert full_match_levels.main(argv) == 0
    rows = json.loads(out.read_text())["results"]
    assert [r["opponent"] for r in rows] == ["weak", "strong"]
    for r in rows:
        assert r["wins"] + r["draws"] + r["losses"] == 3
        assert r["events"]["half_time"] == 1.0 and r["events"]["game_over"] == 1.0
    printed = capsys.readouterr().out
    assert "| weak |" in printed and "magmaOffenburg: W0 D0 L100" in printed
