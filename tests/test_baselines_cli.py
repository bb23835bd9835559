"""``soccerzoo train`` and ``soccerzoo evaluate`` through the command's ``main(argv)``."""

from __future__ import annotations

import json
import math

import pytest

pytest.importorskip("torch")
pytest.importorskip("torchrl")

from soccerzoo.baselines.common.config import load_config  # noqa: E402
from soccerzoo.cli import main  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore:PettingZoo in TorchRL is tested")

TINY = [
    "--steps",
    "128",
    "--set",
    "train.num_envs=4",
    "--set",
    "train.frames_per_batch=64",
    "--set",
    "train.init_random_frames=64",
    "--set",
    "train.updates_per_batch=1",
    "--set",
    "train.eval_episodes=1",
    "--set",
    "train.eval_every=0",
    "--set",
    "train.checkpoint_every=0",
    "--set",
    "network.hidden=[16, 16]",
    "--set",
    "td3.buffer_size=500",
    "--set",
    "td3.batch_size=16",
    "--env-arg",
    "max_cycles=30",
]


def json_out(text: str) -> dict:
    return json.loads(text[text.index("{") : text.rindex("}") + 1])


def test_train_refuses_an_algorithm_that_does_not_fit(capsys):
    assert main(["train", "--env", "vsss", "--algo", "dqn"]) == 2
    err = capsys.readouterr().err
    assert "dqn" in err
    for algo in ("ddpg", "td3", "sac", "ppo"):
        assert algo in err
    assert main(["train", "--env", "full_match", "--algo", "td3", "--env-arg", "action_type=discrete"]) == 2
    assert "dqn" in capsys.readouterr().err


def test_print_config_is_a_loadable_file(tmp_path, capsys):
    argv = [
        "train",
        "--env",
        "vsss",
        "--algo",
        "sac",
        "--print-config",
        "--steps",
        "5000",
        "--seed",
        "3",
        "--device",
        "cpu",
        "--set",
        "sac.lr=1e-4",
        "--env-arg",
        "difficulty=0.5",
    ]
    assert main(argv) == 0
    path = tmp_path / "printed.toml"
    path.write_text(capsys.readouterr().out)
    printed = load_config(path)
    expected = load_config(
        env="vsss",
        algo="sac",
        overrides=["train.steps=5000", "train.seed=3", "sac.lr=1e-4"],
        env_args=["difficulty=0.5"],
    )
    assert printed.to_dict() == expected.to_dict()
    assert not (tmp_path / "runs").exists()


def test_print_config_of_setplay(capsys):
    argv = ["train", "--env", "full_match", "--algo", "dqn", "--env-arg", "control=setplay", "--print-config"]
    assert main(argv) == 0
    assert 'control = "setplay"' in capsys.readouterr().out


@pytest.mark.parametrize("algo", ["sac", "ppo"])
def test_train_full_match_with_a_continuous_shipped_config(capsys, algo):
    assert main(["train", "--env", "full_match", "--algo", algo, "--print-config"]) == 0
    assert 'action_type = "continuous"' in capsys.readouterr().out


def test_train_then_evaluate_the_checkpoint(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["train", "--env", "vsss", "--algo", "td3", *TINY, "--out", str(out), "--no-progress"]) == 0
    summary = capsys.readouterr().out
    assert "td3 on vsss, 128 steps" in summary and "return_mean" in summary
    assert (out / "result.json").is_file()
    checkpoint = str(out / "checkpoints" / "final.pt")
    assert main(["evaluate", checkpoint, "--episodes", "2", "--json"]) == 0
    metrics = json_out(capsys.readouterr().out)
    assert metrics["episodes"] == 2 and math.isfinite(metrics["return_mean"])
    assert 0.0 <= metrics["success_rate"] <= 1.0
    # the checkpoint's env args apply (episodes of at most 30 steps), --env-arg overrides them
    assert metrics["length_mean"] <= 30
    assert main(["evaluate", checkpoint, "--episodes", "1", "--json", "--env-arg", "max_cycles=10"]) == 0
    assert json_out(capsys.readouterr().out)["length_mean"] <= 10
    # a second train into the same folder is refused
    assert main(["train", "--env", "vsss", "--algo", "td3", *TINY, "--out", str(out), "--no-progress"]) == 2
    assert "already holds a run" in capsys.readouterr().err


def test_resume_with_nothing_to_resume(tmp_path, capsys):
    argv = ["train", "--env", "vsss", "--algo", "td3", *TINY, "--out", str(tmp_path / "x"), "--resume", "--no-progress"]
    assert main(argv) == 2
    assert "nothing to resume" in capsys.readouterr().err


def test_evaluate_random_on_vsss(capsys):
    argv = ["evaluate", "--policy", "random", "--env", "vsss", "--episodes", "2", "--env-arg", "max_cycles=50"]
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert "random policy on vsss" in text and "episodes" in text
    assert main([*argv, "--json"]) == 0
    metrics = json_out(capsys.readouterr().out)
    assert metrics["episodes"] == 2 and metrics["length_mean"] <= 50


def test_evaluate_scripted_corner_kick_scores(capsys):
    assert main(["evaluate", "--policy", "scripted", "--env", "corner_kick", "--episodes", "3", "--json"]) == 0
    metrics = json_out(capsys.readouterr().out)
    assert metrics["episodes"] == 3 and metrics["success_rate"] > 0.5


def test_evaluate_scripted_full_match(capsys):
    argv = [
        "evaluate",
        "--policy",
        "scripted",
        "--env",
        "full_match",
        "--env-arg",
        "half_time_s=5.0",
        "--episodes",
        "1",
        "--json",
    ]
    assert main(argv) == 0
    metrics = json_out(capsys.readouterr().out)
    assert metrics["episodes"] == 1
    assert metrics["wins"] + metrics["draws"] + metrics["losses"] == 1


def test_evaluate_with_an_opponent_on_full_match(capsys):
    argv = [
        "evaluate",
        "--policy",
        "random",
        "--env",
        "full_match",
        "--env-arg",
        "half_time_s=1.0",
        "--episodes",
        "1",
        "--opponent",
        "weak",
        "--json",
    ]
    assert main(argv) == 0
    assert json_out(capsys.readouterr().out)["episodes"] == 1


def test_evaluate_scripted_continuous_full_match_is_an_error(capsys):
    argv = [
        "evaluate",
        "--policy",
        "scripted",
        "--env",
        "full_match",
        "--env-arg",
        "action_type=continuous",
        "--env-arg",
        "half_time_s=1.0",
        "--episodes",
        "1",
    ]
    assert main(argv) == 2
    assert "continuous" in capsys.readouterr().err


@pytest.mark.parametrize(
    "argv",
    [
        ["evaluate"],  # neither a checkpoint nor --policy
        ["evaluate", "ckpt.pt", "--policy", "random"],  # both
        ["evaluate", "--policy", "random"],  # --policy without --env
        ["evaluate", "--policy", "random", "--env", "vsss", "--opponent", "weak"],  # --opponent on vsss
        ["evaluate", "--policy", "random", "--env", "vsss", "--episodes", "0"],
        ["evaluate", "--policy", "greedy", "--env", "vsss"],
        ["train"],  # neither --env/--algo nor --config
        ["train", "--env", "vsss"],
        ["train", "--env", "pong", "--algo", "sac"],
    ],
    ids=[
        "nothing",
        "both",
        "no-env",
        "opponent-on-vsss",
        "zero-episodes",
        "unknown-policy",
        "train-bare",
        "train-no-algo",
        "unknown-env",
    ],
)
def test_usage_errors(argv, capsys):
    with pytest.raises(SystemExit) as exit_:
        main(argv)
    assert exit_.value.code == 2
    assert "error" in capsys.readouterr().err


def test_evaluate_a_missing_checkpoint(tmp_path, capsys):
    assert main(["evaluate", str(tmp_path / "nope.pt")]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_bad_overrides_are_reported(capsys):
    assert main(["train", "--env", "vsss", "--algo", "sac", "--set", "train.bogus=1", "--print-config"]) == 2
    assert "bogus" in capsys.readouterr().err
    assert main(["train", "--env", "vsss", "--algo", "sac", "--env-arg", "difficulty", "--print-config"]) == 2
    assert "KEY=VALUE" in capsys.readouterr().err


def test_evaluate_a_checkpoint_on_observations_it_was_not_trained_for(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["train", "--env", "vsss", "--algo", "td3", *TINY, "--out", str(out), "--no-progress"]) == 0
    capsys.readouterr()
    checkpoint = str(out / "checkpoints" / "final.pt")
    assert main(["evaluate", checkpoint, "--episodes", "1", "--env-arg", "obs=rsoccer"]) == 2
    assert "21" in capsys.readouterr().err


def test_evaluate_a_checkpoint_on_another_env_is_refused(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["train", "--env", "vsss", "--algo", "td3", *TINY, "--out", str(out), "--no-progress"]) == 0
    capsys.readouterr()
    checkpoint = str(out / "checkpoints" / "final.pt")
    assert main(["evaluate", checkpoint, "--env", "corner_kick", "--episodes", "1"]) == 2
    assert "trained on 'vsss'" in capsys.readouterr().err


def test_a_curriculum_checkpoint_evaluates_where_its_run_evaluated_and_says_so(tmp_path, capsys):
    """Training starts at difficulty 0 and evaluates at the curriculum's evaluation difficulty:
    ``evaluate`` plays the latter by default, ``--track`` the track's, and names the arguments."""
    out = tmp_path / "run"
    argv = ["train", "--env", "vsss", "--algo", "td3", *TINY, "--set", "curriculum.enabled=true",
            "--set", "curriculum.eval_difficulty=0.55", "--env-arg", "difficulty=0.0",
            "--out", str(out), "--no-progress"]  # fmt: skip
    assert main(argv) == 0
    capsys.readouterr()
    from soccerzoo.baselines.common.checkpoint import load_checkpoint

    # the training curve: the windowed mean of finished episodes' returns (30-step episodes) and the difficulty
    training = json.loads((out / "result.json").read_text())["training_curve"]
    assert any("return_window_mean" in p for p in training) and all(p["difficulty"] == 0.1 for p in training)
    checkpoint = str(out / "checkpoints" / "final.pt")
    meta = load_checkpoint(checkpoint)["metadata"]
    assert meta["env_args"]["difficulty"] == 0.0 and meta["eval_env_args"]["difficulty"] == 0.55
    assert main(["evaluate", checkpoint, "--episodes", "1", "--json"]) == 0
    captured = capsys.readouterr()
    assert '"difficulty": 0.55' in captured.err and '"max_cycles": 30' in captured.err
    assert json_out(captured.out)["episodes"] == 1
    # a track: its evaluation arguments (difficulty 1, full-length episodes) and the standard suite's episodes,
    # --env-arg on top
    argv = ["evaluate", checkpoint, "--track", "vsss/attacker", "--env-arg", "max_cycles=5", "--json"]
    assert main(argv) == 0
    captured = capsys.readouterr()
    assert '"difficulty": 1.0' in captured.err and '"max_cycles": 5' in captured.err
    assert json_out(captured.out)["episodes"] == 50
    # a track of another environment
    assert main(["evaluate", checkpoint, "--track", "corner_kick/macro"]) == 2
    assert "was trained on 'vsss', not 'corner_kick'" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["evaluate", "--policy", "random", "--env", "vsss", "--track", "corner_kick/macro"])
    assert "is a corner_kick track" in capsys.readouterr().err


def test_a_budget_that_makes_no_update_is_warned_about(tmp_path, capsys):
    argv = ["train", "--env", "vsss", "--algo", "td3", *TINY, "--set", "train.init_random_frames=1000",
            "--out", str(tmp_path / "run"), "--no-progress"]  # fmt: skip
    with pytest.warns(UserWarning, match=r"budget of 128 steps makes no gradient update"):
        assert main(argv) == 0
    result = json.loads((tmp_path / "run" / "result.json").read_text())
    assert result["updates"] == 0
