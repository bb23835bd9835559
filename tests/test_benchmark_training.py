"""The training benchmark's functions on tiny budgets: finite, positive figures, the printed table
and the report's JSON (every row end to end), and the committed report.

Speed is measured by ``python -m soccerzoo.benchmark.training``, never asserted here.
"""

from __future__ import annotations

import copy
import dataclasses
import importlib.util
import json
import math
from pathlib import Path

import pytest

pytest.importorskip("torchrl")
pytest.importorskip("rsl_rl")

from soccerzoo.baselines.common.config import load_config  # noqa: E402
from soccerzoo.benchmark import training  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
HAVE_SB3 = importlib.util.find_spec("stable_baselines3") is not None
TINY = {"steps": 256, "ppo_steps": 1536, "random_frames": 256}  # one timed off-policy batch, one timed PPO iteration
# every baseline and scale (SB3's rows are the first test's), each scaling pair side by side
SCALE_ROWS = ["dqn", "dqn-256worlds", "ddpg", "ddpg-256worlds", "td3", "td3-256worlds", "sac", "sac-256worlds", "ppo",
              "ppo-4096worlds"]  # fmt: skip
PPO_TEST_WORLDS = 128  # ppo-4096worlds runs at this scale here: an iteration of 4096 worlds takes tens of seconds


def _positive(value: float) -> bool:
    return isinstance(value, float) and math.isfinite(value) and value > 0


def test_every_soccerzoo_row_has_a_spec_and_every_baseline_a_row():
    assert set(training.SPECS) | set(training.SB3_ROWS) == set(training.ROWS)
    assert {s.algo for s in training.SPECS.values()} == {"dqn", "ddpg", "td3", "sac", "ppo"}
    assert training.SPECS["dqn"].env == "full_match"
    for large, small in training.SCALING:
        assert training.SPECS[large].algo == training.SPECS[small].algo
        assert training.SPECS[large].worlds > load_config(env=training.SPECS[small].env,
                                                          algo=training.SPECS[small].algo).train.num_envs  # fmt: skip


def test_training_envs_step_on_the_runs_threads_unless_the_benchmark_says_default():
    from soccerzoo.baselines.common.envs import make_train_env
    from soccerzoo.envs.engine import launch

    def threads() -> int:
        return make_train_env("vsss", {}, num_envs=4, device="cpu", seed=0, threads=1).batched.num_threads

    assert threads() == 1  # soccerzoo train's: train.threads
    with training._env_threads(None):
        assert threads() == launch.default_num_threads()  # the environment's own default
    assert threads() == 1  # put back
    assert training._kernel_threads(16, None) == 1  # below PARALLEL_MIN_WORLDS: one thread whatever the setting
    assert training._kernel_threads(256, 1) == 1
    assert training._kernel_threads(256, None) == launch.default_num_threads()


def test_sb3_schedule_matches_updates_per_frame():
    assert training.sb3_schedule(0.25) == (4, 1)  # SoccerZoo's 64 updates per 256 frames
    assert training.sb3_schedule(0.25, num_envs=16) == (1, 4)
    assert training.sb3_schedule(1.0) == (1, 1)
    assert training.sb3_schedule(2.0) == (1, 2)
    with pytest.raises(ValueError):
        training.sb3_schedule(0.0)


def test_tiny_benchmark_gives_positive_figures_and_the_table(capsys):
    rows = ["sac", "ppo", *(["sb3-sac"] if HAVE_SB3 else [])]
    report = training.run_benchmark(rows, isolate=False, **TINY)
    results = {r["name"]: r for r in report["results"]}
    assert list(results) == rows
    for name in rows:
        r = results[name]
        for key in ("frames_per_s", "updates_per_s", "updates_per_frame", "ms_per_update", "collect_frames_per_s"):
            assert _positive(r[key]), (name, key, r[key])
        assert r["frames"] > 0 and r["updates"] > 0 and r["threads"] == 1
    assert results["sac"]["frames"] == 256
    assert results["sac"]["updates_per_frame"] == pytest.approx(0.25)
    assert results["ppo"]["frames"] == 1536 and results["ppo"]["updates"] == 20  # 5 epochs x 4 mini-batches
    assert results["ppo"]["config"]["num_envs"] == 64 and results["ppo"]["config"]["env_threads"] == 1

    table = training.format_table(report)
    lines = table.splitlines()
    assert lines[0].split()[:2] == ["row", "what"]
    for name in rows:
        assert any(line.startswith(name + " ") for line in lines), name
    if HAVE_SB3:
        sb3 = results["sb3-sac"]
        assert sb3["updates_per_frame"] == pytest.approx(0.25)  # whole rollouts: equal to SoccerZoo's
        ratio = report["comparison"]["sac / sb3-sac"]
        assert _positive(ratio["frames_per_s"]) and ratio["equal_updates_per_frame"]
        assert isinstance(report["comparison"]["target_met"], bool)
        assert any(line.startswith("target: ") and ("met" in line) for line in lines)
    else:
        assert "not evaluated" in table


def test_every_baseline_and_scale_runs_and_its_json_validates(tmp_path, monkeypatch, capsys):
    spec = training.SPECS["ppo-4096worlds"]
    monkeypatch.setitem(training.SPECS, "ppo-4096worlds", dataclasses.replace(spec, worlds=PPO_TEST_WORLDS))
    out = tmp_path / "results" / "training.json"  # a folder that does not exist yet
    argv = ["--rows", *SCALE_ROWS, "--steps", "256", "--ppo-steps", "1536", "--random-frames", "256", "--in-process",
            "--json", str(out)]  # fmt: skip
    assert training.main(argv) == 0
    printed = capsys.readouterr().out
    report = json.loads(out.read_text())
    training.check_report(report)
    assert report["command"] == "python -m soccerzoo.benchmark.training " + " ".join(argv)
    assert report["machine"]["cores"] >= 1 and len(report["machine"]["load_average"]) == 3
    results = {r["name"]: r for r in report["results"]}
    assert list(results) == SCALE_ROWS
    for name, r in results.items():
        spec = training.SPECS[name]
        base = load_config(env=spec.env, algo=spec.algo)
        assert r["config"]["num_envs"] == (spec.worlds or base.train.num_envs), name
        assert r["config"]["env_threads"] == 1 and r["threads"] == 1, name  # the env on the row's one thread
        if spec.algo == "ppo":
            per_iteration = r["config"]["num_envs"] * base.algo_config.num_steps_per_env
            assert r["frames"] == per_iteration and r["updates"] == 20, name
        else:  # the config's batch and updates per frame at every scale
            assert r["frames"] == 256, name
            assert r["updates_per_frame"] == pytest.approx(base.train.updates_per_batch / base.train.frames_per_batch)
        assert any(line.startswith(name + " ") for line in printed.splitlines()), name
    assert results["dqn"]["updates_per_frame"] == pytest.approx(16 / 256)
    for large, small in training.SCALING:
        ratio = report["scaling"][f"{large} / {small}"]
        assert _positive(ratio["frames_per_s"]) and _positive(ratio["updates_per_s"]), large
        assert ratio["equal_updates_per_frame"] == (training.SPECS[small].algo != "ppo"), large
        assert f"{large} / {small} (" in printed


def test_check_report_refuses_what_is_not_a_whole_report():
    report = json.loads((ROOT / "benchmark" / "results" / "training.json").read_text())
    training.check_report(report)
    for damage in (
        lambda r: r.pop("commit"),
        lambda r: r["machine"].pop("load_average"),
        lambda r: r["results"].clear(),
        lambda r: r["results"][0].update(name="nope"),
        lambda r: r["results"][0].update(frames_per_s=float("nan")),
        lambda r: r["results"][0].update(frames=0),
        lambda r: r["results"][0]["config"].pop("num_envs"),
    ):
        bad = copy.deepcopy(report)
        damage(bad)
        with pytest.raises(ValueError, match="training report"):
            training.check_report(bad)


def test_the_committed_reports_validate_and_the_main_one_has_every_row():
    files = sorted((ROOT / "benchmark" / "results").glob("training*.json"))
    for file in files:
        training.check_report(json.loads(file.read_text()))
    report = json.loads((ROOT / "benchmark" / "results" / "training.json").read_text())
    assert [r["name"] for r in report["results"]] == list(training.ROWS)
    assert set(report["scaling"]) == {f"{large} / {small}" for large, small in training.SCALING}
    assert {r["config"]["env_threads"] for r in report["results"] if r["name"] in training.SPECS} == {1}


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
        training.run_benchmark(["sac"], isolate=False, updates_per_frame=0.3)
    with pytest.raises(ValueError, match="multiple of 1/256"):
        training.run_benchmark(["dqn"], isolate=False, updates_per_frame=0.001)
    with pytest.raises(ValueError, match="env_threads"):
        training.run_benchmark(["sac"], isolate=False, env_threads="all")


def test_command_writes_json_and_prints_the_table(tmp_path, capsys):
    out = tmp_path / "training.json"
    assert training.main(["--rows", "ppo", "--ppo-steps", "1536", "--in-process", "--json", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "load average" in printed and any(line.startswith("ppo ") for line in printed.splitlines())
    report = json.loads(out.read_text())
    training.check_report(report)
    assert [r["name"] for r in report["results"]] == ["ppo"]
    assert _positive(report["results"][0]["frames_per_s"])
