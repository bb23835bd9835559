"""The training benchmark's functions on tiny budgets: finite, positive figures and the printed table.

Speed is measured by ``python -m soccerzoo.benchmark.training``, never asserted here.
"""

from __future__ import annotations

import importlib.util
import json
import math

import pytest

pytest.importorskip("torchrl")
pytest.importorskip("rsl_rl")

from soccerzoo.benchmark import training  # noqa: E402

HAVE_SB3 = importlib.util.find_spec("stable_baselines3") is not None
TINY = {"steps": 256, "ppo_steps": 1536, "random_frames": 256}  # one timed SAC batch, one timed PPO iteration


def _positive(value: float) -> bool:
    return isinstance(value, float) and math.isfinite(value) and value > 0


def test_sb3_schedule_matches_updates_per_frame():
    assert training.sb3_schedule(0.25) == (4, 1)  # SoccerZoo's 64 updates per 256 frames
    assert training.sb3_schedule(0.25, num_envs=16) == (1, 4)
    assert training.sb3_schedule(1.0) == (1, 1)
    assert training.sb3_schedule(2.0) == (1, 2)
    with pytest.raises(ValueError):
        training.sb3_schedule(0.0)


def test_tiny_benchmark_gives_positive_figures_and_the_table(capsys):
    rows = ["soccerzoo-sac", "ppo", *(["sb3-sac"] if HAVE_SB3 else [])]
    report = training.run_benchmark(rows, isolate=False, **TINY)
    results = {r["name"]: r for r in report["results"]}
    assert list(results) == rows
    for name in rows:
        r = results[name]
        for key in ("frames_per_s", "updates_per_s", "updates_per_frame"):
            assert _positive(r[key]), (name, key, r[key])
        assert r["frames"] > 0 and r["updates"] > 0 and r["threads"] == 1
    assert results["soccerzoo-sac"]["frames"] == 256
    assert results["soccerzoo-sac"]["updates_per_frame"] == pytest.approx(0.25)
    assert _positive(results["soccerzoo-sac"]["ms_per_update"])
    assert results["ppo"]["frames"] == 1536 and results["ppo"]["updates"] == 20  # 5 epochs x 4 mini-batches

    table = training.format_table(report)
    lines = table.splitlines()
    assert lines[0].split()[:2] == ["row", "what"]
    for name in rows:
        assert any(line.startswith(name + " ") for line in lines), name
    if HAVE_SB3:
        sb3 = results["sb3-sac"]
        assert sb3["updates_per_frame"] == pytest.approx(0.25)  # whole rollouts: equal to SoccerZoo's
        assert _positive(sb3["ms_per_update"])
        ratio = report["comparison"]["soccerzoo-sac / sb3-sac"]
        assert _positive(ratio["frames_per_s"]) and ratio["equal_updates_per_frame"]
        assert isinstance(report["comparison"]["target_met"], bool)
        assert any(line.startswith("target: ") and ("met" in line) for line in lines)
    else:
        assert "not evaluated" in table


def test_missing_sb3_skips_its_rows(monkeypatch):
    real = importlib.util.find_spec
    monkeypatch.setattr(
        importlib.util, "find_spec", lambda name, *a: None if name == "stable_baselines3" else real(name, *a)
    )
    messages = []
    report = training.run_benchmark(["sb3-sac", "sb3-sac-vec16"], isolate=False, log=messages.append, **TINY)
    assert all(r["skipped"] == training.SB3_MISSING for r in report["results"])
    assert any("pip install 'soccerzoo[bench]'" in m for m in messages)
    table = training.format_table(report)
    assert "skipped" in table and "not evaluated" in table


def test_bad_arguments_are_refused():
    with pytest.raises(ValueError, match="unknown rows"):
        training.run_benchmark(["nope"], isolate=False)
    with pytest.raises(ValueError, match="multiple of 1/256"):
        training.run_benchmark(["soccerzoo-sac"], isolate=False, updates_per_frame=0.3)


def test_command_writes_json_and_prints_the_table(tmp_path, capsys):
    out = tmp_path / "training.json"
    assert training.main(["--rows", "ppo", "--ppo-steps", "1536", "--in-process", "--json", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "load average" in printed and any(line.startswith("ppo ") for line in printed.splitlines())
    report = json.loads(out.read_text())
    assert report["machine"]["cores"] >= 1
    assert [r["name"] for r in report["results"]] == ["ppo"]
    assert _positive(report["results"][0]["frames_per_s"])
