"""The leaderboard: tracks and suites, result files and their validator, the runner (skips, resumes,
never counts a run twice or half), ``soccerzoo leaderboard`` and the smoke suite end to end, locally
and on Ray."""

from __future__ import annotations

import copy
import json
import os
import re
from pathlib import Path

import pytest

pytest.importorskip("torchrl")

from soccerzoo.cli import main  # noqa: E402
from soccerzoo.leaderboards.results import (  # noqa: E402
    ResultError,
    load_result,
    load_results,
    result_path,
    validate_result,
    write_result,
)
from soccerzoo.leaderboards.runner import RunSpec, execute, plan, protocol_of, run_suite  # noqa: E402
from soccerzoo.leaderboards.suites import SUITES, get_suite  # noqa: E402
from soccerzoo.leaderboards.tracks import REFERENCES, TRACKS, get_track  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore:PettingZoo in TorchRL is tested", "ignore::UserWarning")

SMOKE = get_suite("smoke")
FAST_TRACK = "corner_kick/macro"  # its smoke runs take well under a second each


# -- tracks and suites ---------------------------------------------------------------------------------------------
def test_tracks_are_the_issue_s_and_each_has_references_and_baselines():
    assert set(TRACKS) == {
        "vsss/attacker", "vsss/attacker-hard", "corner_kick/macro", "corner_kick/macro-defended",
        "corner_kick/continuous", "full_match/setplay", "full_match/players",
    }  # fmt: skip
    for track in TRACKS.values():
        assert track.methods[:2] == REFERENCES and track.algos
    assert TRACKS["corner_kick/macro-defended"].env_args == {"mode": "macro", "goalkeeper": True, "n_defenders": 2}
    assert TRACKS["vsss/attacker-hard"].env_args["difficulty"] == 1.0
    players = TRACKS["full_match/players"]
    assert players.env_args_for("dqn")["action_type"] == "discrete"
    assert players.env_args_for("sac")["action_type"] == "continuous"
    assert TRACKS["vsss/attacker"].env_args_for("sac", evaluation=True)["difficulty"] == 1.0
    with pytest.raises(ValueError, match="unknown track 'vsss/defender'"):
        get_track("vsss/defender")


def test_every_shipped_config_accepts_every_suite_s_overrides():
    """A suite's budgets are config overrides: each must name a real key of the algorithm's config."""
    from soccerzoo.baselines.common.config import load_config

    for suite in SUITES.values():
        for track in TRACKS.values():
            for algo in track.algos:
                overrides = [f"env_args.{k}={json.dumps(v)}" for k, v in suite.env_args(track, algo).items()]
                picks = [f"{k}={json.dumps(v)}" for k, v in track.env_args_for(algo).items()]
                config = load_config(env=track.env, algo=algo, env_args=picks,
                                     overrides=overrides + suite.train_overrides(track, algo))  # fmt: skip
                assert config.env_args.items() >= suite.env_args(track, algo).items()
            assert suite.episodes(track) >= 1
    setplay = TRACKS["full_match/setplay"]
    assert "train.steps=8" in SMOKE.train_overrides(setplay, "dqn")  # set-play selection's own budget
    assert SMOKE.env_args(setplay, "dqn")["half_time_s"] == 20.0
    with pytest.raises(ValueError, match="unknown suite 'huge'"):
        get_suite("huge")


def test_plan_includes_references_and_filters_algorithms(tmp_path):
    specs = plan(get_suite("standard"), tmp_path, tracks=["vsss/attacker", FAST_TRACK], algos=["sac"])
    methods = [(s.track, s.method, s.seed) for s in specs]
    assert methods == [
        ("vsss/attacker", "random", 0), ("vsss/attacker", "scripted", 0),
        *[("vsss/attacker", "sac", seed) for seed in range(5)],
        (FAST_TRACK, "random", 0), (FAST_TRACK, "scripted", 0), *[(FAST_TRACK, "sac", seed) for seed in range(5)],
    ]  # fmt: skip
    assert all(Path(s.out).is_absolute() for s in specs)
    assert len(plan(SMOKE, tmp_path)) == sum(len(t.references) + len(t.algos) for t in TRACKS.values())
    assert {s.seed for s in plan(SMOKE, tmp_path, tracks=[FAST_TRACK], seeds=3) if s.method == "td3"} == {0, 1, 2}
    with pytest.raises(ValueError, match=r"unknown algorithm\(s\) \['a2c'\]"):
        plan(SMOKE, tmp_path, algos=["a2c"])
    with pytest.raises(ValueError, match=r"seeds must be within 1\.\.1000, got 0"):
        plan(SMOKE, tmp_path, seeds=0)


# -- result files ----------------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def smoke_fast(tmp_path_factory):
    """The smoke suite's runs on the fast corner-kick track, run once for the module."""
    out = tmp_path_factory.mktemp("board")
    specs = plan(SMOKE, out, tracks=[FAST_TRACK])
    statuses = run_suite(specs)
    return out, specs, statuses


@pytest.fixture
def good(smoke_fast):
    out, specs, _ = smoke_fast
    return json.loads(specs[-1].result_file.read_text())  # a baseline's result


def test_runs_write_valid_results(smoke_fast):
    out, specs, statuses = smoke_fast
    assert [s["status"] for s in statuses] == ["done"] * len(specs)
    results = load_results(out)
    by_run = {(r["track"], r["method"], r["seed"]): r for r in results}
    assert sorted(by_run) == sorted((s.track, s.method, s.seed) for s in specs)
    for spec in specs:
        data = by_run[spec.track, spec.method, spec.seed]
        assert data["protocol"] == protocol_of(SMOKE, get_track(spec.track), spec.method)
        assert data["metrics"]["episodes"] == len(data["episode_returns"]) == SMOKE.episodes(get_track(FAST_TRACK))
        assert {"return_crosser_mean", "return_kicker_mean"} <= set(data["metrics"])  # the seed's per-agent rewards
        if spec.kind == "baseline":
            assert data["env_steps"] == 16 and data["learning_curve"] and data["config"]["algo"] == spec.method
        else:
            assert data["env_steps"] == 0 and data["learning_curve"] == []
    scripted = next(r for r in results if r["method"] == "scripted")
    random = next(r for r in results if r["method"] == "random")
    assert scripted["metrics"]["score"] > random["metrics"]["score"]  # the references are what they claim


@pytest.mark.parametrize(
    "change, field",
    [
        (lambda d: d.pop("metrics"), "metrics: missing"),
        (lambda d: d.update(format="other"), "format"),
        (lambda d: d.update(version=2), "version"),
        (lambda d: d.update(track="vsss/keeper"), "unknown track"),
        (lambda d: d.update(seed=-1), "seed"),
        (lambda d: d.update(seed=True), "seed: must be int"),
        (lambda d: d.update(method="Sac Plus"), "method"),
        (lambda d: d.update(method="dqn"), "does not run on track"),
        (lambda d: d.update(kind="external"), "external"),
        (lambda d: d.update(extra_field=1), "unknown field"),
        (lambda d: d["protocol"].update(env="vsss"), "protocol.env"),
        (lambda d: d["protocol"]["env_args"].update(mode="continuous"), "protocol.env_args.mode"),
        (lambda d: d["metrics"].update(return_mean=d["metrics"]["return_mean"] + 1), "metrics.return_mean"),
        (lambda d: d["metrics"].update(return_std=d["metrics"]["return_std"] + 1), "metrics.return_std"),
        (lambda d: d["metrics"].update(score=99.0), "metrics.score"),
        (lambda d: d["metrics"].update(success_rate=1.5), "metrics.success_rate"),
        (lambda d: d["episode_returns"].append(0.0), "episode_returns"),
        (lambda d: d["learning_curve"].append({"step": 10**9, "return_mean": 0.0}), "learning_curve"),
        (lambda d: d.update(wall_time_s=-1.0), "wall_time_s"),
        (lambda d: d.update(ball_heatmap=[[0.5, -0.5]]), "ball_heatmap"),
    ],
)
def test_validator_names_the_bad_field(good, change, field):
    validate_result(copy.deepcopy(good))
    bad = copy.deepcopy(good)
    change(bad)
    with pytest.raises(ResultError, match=field):
        validate_result(bad, "sub.json")


def test_validator_checks_match_consistency(good):
    match = copy.deepcopy(good)
    match.update(track="full_match/players", method="dqn")
    match["protocol"] = protocol_of(SMOKE, get_track("full_match/players"), "dqn")  # one match
    match["episode_returns"] = [1.0]
    metrics = {"episodes": 1, "return_mean": 1.0, "return_std": 0.0, "wins": 1, "draws": 0, "losses": 0,
               "goals_for_mean": 1.5, "goals_against_mean": 0.5, "goal_difference": 1.0, "score": 1.0}  # fmt: skip
    match["metrics"] = metrics
    validate_result(match)
    for key, value, field in (
        ("wins", 2, "wins"),
        ("goal_difference", 2.0, "goal_difference"),
        ("score", 1.0 + 1, "score"),
    ):
        bad = copy.deepcopy(match)
        bad["metrics"][key] = value
        with pytest.raises(ResultError, match=f"metrics.{field}"):
            validate_result(bad)
    bad = copy.deepcopy(match)
    del bad["metrics"]["losses"]
    with pytest.raises(ResultError, match="metrics.losses: missing"):
        validate_result(bad)


def test_load_result_rejects_broken_files(tmp_path, good):
    with pytest.raises(ResultError, match="no such result file"):
        load_result(tmp_path / "none.json")
    (tmp_path / "cut.json").write_text(json.dumps(good)[:-20])
    with pytest.raises(ResultError, match="not valid JSON"):
        load_result(tmp_path / "cut.json")
    (tmp_path / "nan.json").write_text(json.dumps(good).replace('"wall_time_s": ', '"wall_time_s": NaN, "x": '))
    with pytest.raises(ResultError, match="NaN is not allowed"):
        load_result(tmp_path / "nan.json")
    (tmp_path / "list.json").write_text("[]")
    with pytest.raises(ResultError, match="must be a JSON object"):
        load_result(tmp_path / "list.json")


def test_write_result_is_atomic_and_refuses_invalid_data(tmp_path, good):
    path = tmp_path / "r" / "seed0.json"
    write_result(path, good)
    before = path.read_bytes()
    bad = copy.deepcopy(good)
    bad["metrics"]["return_mean"] = float("nan")
    with pytest.raises(ResultError):
        write_result(path, bad)
    assert path.read_bytes() == before  # the old file stands
    assert sorted(os.listdir(path.parent)) == ["seed0.json"]  # no temporary file left behind


# -- the runner: skip, redo, resume ----------------------------------------------------------------------------------
def test_rerun_skips_finished_runs_and_redoes_broken_ones(smoke_fast):
    out, specs, _ = smoke_fast
    before = {s.result_file: s.result_file.read_bytes() for s in specs}
    assert {execute(s)["status"] for s in specs} == {"skipped"}
    assert {s.result_file: s.result_file.read_bytes() for s in specs} == before
    broken = specs[2].result_file
    broken.write_text(broken.read_text()[:100])  # a file cut short (not by us: ours are atomic)
    assert execute(specs[2])["status"] == "done"
    assert load_result(broken)["method"] == specs[2].method
    other = RunSpec("standard", specs[0].track, specs[0].method, 0, specs[0].out)
    assert execute(other)["status"] == "done"  # another suite's protocol: redone under the new one
    assert load_result(other.result_file)["protocol"]["episodes"] == get_suite("standard").episodes(
        get_track(FAST_TRACK)
    )
    assert execute(specs[0])["status"] == "done"  # and back


def test_a_run_killed_midway_resumes_and_ends_as_an_uninterrupted_one(tmp_path, monkeypatch):
    """Kill a baseline after its first checkpoint: the runner carries on from it, and the result is
    the same as that of a run never interrupted (exact resume on the batched VSSS env)."""
    import dataclasses

    from soccerzoo.baselines.common.run import Interrupted
    from soccerzoo.baselines.train import train
    from soccerzoo.leaderboards import suites
    from soccerzoo.leaderboards.runner import baseline_config

    track = get_track("vsss/attacker-hard")
    budgets = {**SMOKE.budgets, "vsss/sac": (*SMOKE.budgets["vsss/sac"], "train.checkpoint_every=64")}
    monkeypatch.setitem(suites.SUITES, "smoke", dataclasses.replace(SMOKE, budgets=budgets))
    whole = RunSpec("smoke", track.name, "sac", 0, str(tmp_path / "a"))
    killed = RunSpec("smoke", track.name, "sac", 0, str(tmp_path / "b"))
    assert execute(whole)["status"] == "done"
    with pytest.raises(Interrupted):
        train(baseline_config(killed), killed.run_dir, progress=False, stop_after=128)
    assert (killed.run_dir / "resume.pt").exists() and not killed.result_file.exists()
    import torch

    piece = torch.load(killed.run_dir / "resume.pt", weights_only=True)["wall"]
    assert piece > 0  # the checkpoint keeps the training time of the piece it ends
    assert execute(killed)["status"] == "done"
    a, b = load_result(whole.result_file), load_result(killed.result_file)
    assert b["env_steps"] == a["env_steps"] == 256
    assert b["episode_returns"] == a["episode_returns"]
    assert b["metrics"] == a["metrics"]
    assert [p["step"] for p in b["learning_curve"]] == [p["step"] for p in a["learning_curve"]]
    trained = json.loads((killed.run_dir / "result.json").read_text())
    assert trained["wall_time_s"] > piece and b["wall_time_s"] >= trained["wall_time_s"]  # both pieces counted


def test_a_run_killed_before_its_first_checkpoint_starts_again(tmp_path):
    spec = RunSpec("smoke", FAST_TRACK, "td3", 0, str(tmp_path))
    spec.run_dir.mkdir(parents=True)
    (spec.run_dir / "log.jsonl").write_text('{"step": 8}\n')  # what a killed run leaves: logs, no checkpoint
    assert execute(spec)["status"] == "done"
    assert load_result(spec.result_file)["env_steps"] == 16
    assert '"step": 16' in (spec.run_dir / "log.jsonl").read_text()


def test_a_failed_run_writes_nothing_and_is_reported(tmp_path, monkeypatch):
    import soccerzoo.leaderboards.runner as runner

    def broken(spec, progress):
        raise RuntimeError("simulated crash")

    monkeypatch.setattr(runner, "_run_baseline", broken)
    spec = RunSpec("smoke", FAST_TRACK, "td3", 0, str(tmp_path))
    status = execute(spec)
    assert status["status"] == "failed" and "simulated crash" in status["error"]
    assert not spec.result_file.exists()


# -- the command --------------------------------------------------------------------------------------------------
def test_leaderboard_command_writes_tables_and_reruns_nothing(tmp_path, capsys):
    out = tmp_path / "board"
    args = ["leaderboard", "--suite", "smoke", "--tracks", FAST_TRACK, "--out", str(out), "--no-progress"]
    assert main(args) == 0
    printed = capsys.readouterr().out
    assert "5 runs done, 0 already finished, 0 failed" in printed
    readme = (out / "README.md").read_text()
    assert "smoke" in readme and "`corner_kick/macro`" in readme
    assert f"**Partial**: 5 of the suite's {len(plan(SMOKE, out))} runs" in readme
    page = (out / "corner_kick" / "macro.md").read_text()
    for method in ("random", "scripted", "td3", "sac", "ddpg"):
        assert f"| {method} |" in page
    summary = json.loads((out / "leaderboard.json").read_text())
    assert summary["runs"] == summary["done"] == 5 and summary["failed"] == 0
    assert main(args) == 0
    assert "0 runs done, 5 already finished" in capsys.readouterr().out
    assert json.loads((out / "leaderboard.json").read_text()) == summary  # a run of nothing leaves the record


def test_leaderboard_add_validate_and_tables(tmp_path, capsys, good):
    out = tmp_path / "board"
    assert main(["leaderboard", "--suite", "smoke", "--tracks", FAST_TRACK, "--out", str(out), "--no-progress"]) == 0
    capsys.readouterr()
    sub = copy.deepcopy(good)
    sub.update(method="my-method", kind="external", suite="external", config={"paper": "ours"})
    sub["protocol"] = protocol_of(SMOKE, get_track(FAST_TRACK), "my-method")
    path = tmp_path / "mine.json"
    path.write_text(json.dumps(sub))
    assert main(["leaderboard", "validate", str(path)]) == 0
    assert main(["leaderboard", "add", str(path), "--out", str(out)]) == 0
    assert result_path(out, FAST_TRACK, "my-method", sub["seed"]).exists()
    assert main(["leaderboard", "add", str(path), "--out", str(out)]) == 2
    assert "exists" in capsys.readouterr().err
    assert main(["leaderboard", "tables", "--suite", "smoke", "--out", str(out)]) == 0
    assert "| my-method |" in (out / "corner_kick" / "macro.md").read_text()
    builtin = tmp_path / "builtin.json"
    builtin.write_text(json.dumps(good))
    assert main(["leaderboard", "add", str(builtin), "--out", str(out)]) == 2
    assert "must be 'external'" in capsys.readouterr().err
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({**sub, "seed": "zero"}))
    assert main(["leaderboard", "validate", str(path), str(bad)]) == 1
    assert "seed: must be int" in capsys.readouterr().out


def test_leaderboard_records_a_run_s_evaluation_episodes(smoke_fast, capsys):
    pytest.importorskip("rerun")
    from soccerzoo.envs.recording import read_recording

    out, specs, _ = smoke_fast
    args = ["leaderboard", "record", FAST_TRACK, "td3", "--suite", "smoke", "--out", str(out)]
    assert main(args) == 0
    path = out / "recordings" / "corner_kick-macro-td3-seed0.rrd"
    assert str(path) in capsys.readouterr().out
    episodes = read_recording(path)
    assert len(episodes) == SMOKE.episodes(get_track(FAST_TRACK)) and episodes[0].frames > 10
    assert main(["leaderboard", "record", FAST_TRACK, "scripted", "--episodes", "1", "--save", str(out / "s.rrd"),
                 "--out", str(out)]) == 0  # fmt: skip
    assert len(read_recording(out / "s.rrd")) == 1
    assert main(["leaderboard", "record", FAST_TRACK, "sac", "--seed", "7", "--out", str(out)]) == 2
    assert "does not exist: run the suite first" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["leaderboard", "record", FAST_TRACK, "dqn", "--out", str(out)])
    assert "does not run on corner_kick/macro" in capsys.readouterr().err


def test_leaderboard_command_errors(tmp_path, capsys):
    with pytest.raises(SystemExit):
        main(["leaderboard", "--suite", "huge"])
    assert "unknown suite 'huge'" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["leaderboard", "--tracks", "vsss/keeper", "--out", str(tmp_path)])
    assert "unknown track" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["leaderboard", "--address", "1.2.3.4:6379", "--out", str(tmp_path)])
    assert "--address needs --backend ray" in capsys.readouterr().err
    assert main(["leaderboard", "tables", "--out", str(tmp_path / "empty")]) == 1
    assert "nothing to tabulate" in capsys.readouterr().err


# -- the whole smoke suite, locally and on Ray -------------------------------------------------------------------------
def comparable(out: Path) -> dict:
    """Every result's numbers, without what depends on the machine and the clock."""
    found = {}
    for data in load_results(out):
        key = (data["track"], data["method"], data["seed"])
        found[key] = {k: data[k] for k in ("metrics", "episode_returns", "learning_curve", "env_steps", "ball_heatmap")}
    return found


@pytest.fixture(scope="module")
def smoke_local(tmp_path_factory):
    out = tmp_path_factory.mktemp("smoke-local")
    assert main(["leaderboard", "--suite", "smoke", "--workers", "2", "--out", str(out), "--no-progress"]) == 0
    return out


def test_smoke_suite_produces_well_formed_tables(smoke_local):
    out = smoke_local
    results = load_results(out)
    assert len(results) == len(plan(SMOKE, out))
    readme = (out / "README.md").read_text()
    assert f"Complete: all {len(results)} runs of the suite." in readme
    rows = [line for line in readme.splitlines() if line.startswith("| `")]
    assert sorted(row.split("`")[1] for row in rows) == sorted(TRACKS)
    header = next(line for line in readme.splitlines() if line.startswith("| track |"))
    assert all(row.count("|") == header.count("|") for row in rows)  # every row fills every column
    for track in TRACKS.values():
        page = (out / f"{track.name}.md").read_text()
        tables = [t.splitlines() for t in re.findall(r"^\|.*(?:\n\|.*)*", page, flags=re.M)]  # runs of table lines
        assert {line.split("|")[1].strip() for line in tables[0][2:]} >= set(track.methods)
        for table in tables:  # the methods' table, and a track of several opponents' per-opponent table
            assert all(line.count("|") == table[0].count("|") for line in table)
        assert len(tables) == (2 if track.opponents else 1)
        curves = out / "plots" / f"{track.slug}-curves.png"
        assert curves.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        if track.kind == "match":
            assert (out / "plots" / f"{track.slug}-wdl.png").exists()
            assert (out / "plots" / f"{track.slug}-heatmap.png").exists()
    assert "smoke" in (out / "seeds.md").read_text()
    curriculum = [r for r in results if r["track"] == "vsss/attacker" and r["kind"] == "baseline"]
    assert curriculum and all(r["metrics"]["final_difficulty"] in (0.1, 0.25, 0.55, 1.0) for r in curriculum)


RAY_TRACKS = ("vsss/attacker", "corner_kick/macro")  # the cheapest tracks: a few seconds of runs


# Ray's start-up makes this a 50 s test: slow, to keep the default run under its 10 minutes (the
# local backend runs the whole smoke suite in the default run; Ray is an optional extra)
@pytest.mark.slow
def test_smoke_tracks_on_ray_give_the_local_results(tmp_path):
    # two tracks, local and on Ray (the Ray start-up and a task per run are what this checks);
    # the whole suite on Ray is the other slow test below
    pytest.importorskip("ray")
    outs = {backend: tmp_path / backend for backend in ("local", "ray")}
    for backend, out in outs.items():
        args = ["leaderboard", "--suite", "smoke", "--backend", backend, "--workers", "2", "--out", str(out),
                "--no-progress", "--tracks", *RAY_TRACKS]  # fmt: skip
        assert main(args) == 0
    local = comparable(outs["local"])
    assert comparable(outs["ray"]) == local and {track for track, _, _ in local} == set(RAY_TRACKS)
    page = "corner_kick/macro.md"
    pages = {b: [line for line in (out / page).read_text().splitlines() if "wall" not in line.lower()]
             for b, out in outs.items()}  # fmt: skip
    assert _without_wall_columns(pages["ray"]) == _without_wall_columns(pages["local"])


@pytest.mark.slow
def test_smoke_suite_on_ray_gives_the_local_results(smoke_local, tmp_path):
    pytest.importorskip("ray")
    out = tmp_path / "smoke-ray"
    args = ["leaderboard", "--suite", "smoke", "--backend", "ray", "--workers", "2", "--out", str(out), "--no-progress"]
    assert main(args) == 0
    assert comparable(out) == comparable(smoke_local)
    for page in ("README.md", "corner_kick/macro.md", "full_match/players.md"):
        local = [line for line in (smoke_local / page).read_text().splitlines() if "wall" not in line.lower()]
        ray = [line for line in (out / page).read_text().splitlines() if "wall" not in line.lower()]
        assert _without_wall_columns(ray) == _without_wall_columns(local), page


def _without_wall_columns(lines: list[str]) -> list[str]:
    """Table rows without their last column (wall time per run) and the hardware line."""
    kept = []
    for line in lines:
        if line.startswith("Hardware"):
            continue
        kept.append(line.rsplit("|", 2)[0] if line.startswith("|") else line)
    return kept
