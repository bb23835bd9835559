"""``soccerzoo train --logger``: the scalars through TorchRL's loggers, one TensorBoard folder per run."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest

pytest.importorskip("torchrl")

from soccerzoo.cli import main  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore:PettingZoo in TorchRL is tested")

TINY = ["--steps", "128", "--set", "train.num_envs=4", "--set", "train.frames_per_batch=64", "--set",
        "train.init_random_frames=64", "--set", "train.updates_per_batch=1", "--set", "train.eval_episodes=1",
        "--set", "train.eval_every=64", "--set", "train.checkpoint_every=0", "--set", "network.hidden=[16, 16]",
        "--set", "td3.buffer_size=500", "--set", "td3.batch_size=16", "--env-arg", "max_cycles=20",
        "--no-progress"]  # fmt: skip
PPO = ["--steps", "96", "--set", "train.num_envs=4", "--set", "train.frames_per_batch=48", "--set",
       "ppo.num_steps_per_env=12", "--set", "train.eval_episodes=1", "--set", "train.eval_every=48", "--set",
       "train.checkpoint_every=0", "--set", "network.hidden=[16, 16]", "--env-arg", "max_cycles=20",
       "--no-progress"]  # fmt: skip


def event_folders(out: Path) -> list[Path]:
    return sorted({p.parent for p in out.rglob("events.out.tfevents.*")})


def tensorboard_scalars(folder: Path) -> dict[str, list[tuple[int, float]]]:
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    acc = EventAccumulator(str(folder))
    acc.Reload()
    return {tag: [(e.step, e.value) for e in acc.Scalars(tag)] for tag in acc.Tags()["scalars"]}


def csv_logger_rows(out: Path, key: str) -> list[tuple[int, float]]:
    lines = (out / "csv" / "scalars" / f"{key}.csv").read_text().splitlines()
    return [(int(a), float(b)) for a, b in (line.split(",") for line in lines)]


def test_default_loggers_are_csv_and_tensorboard(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["train", "--env", "vsss", "--algo", "td3", *TINY, "--out", str(out)]) == 0
    curve = json.loads((out / "result.json").read_text())["learning_curve"]
    expected = [(point["step"], pytest.approx(point["return_mean"])) for point in curve]
    assert len(expected) == 2  # step 64 and the final evaluation at 128
    assert csv_logger_rows(out, "eval/return_mean") == expected
    assert event_folders(out) == [out / "tensorboard"]
    assert tensorboard_scalars(out / "tensorboard")["eval/return_mean"] == expected
    assert (out / "scalars.csv").is_file() and (out / "log.jsonl").is_file()  # the run's own files, always


def test_one_logger_only(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["train", "--env", "vsss", "--algo", "td3", *TINY, "--out", str(out), "--logger", "csv"]) == 0
    assert not (out / "tensorboard").exists() and event_folders(out) == []
    assert csv_logger_rows(out, "eval/return_mean")


def test_ppo_writes_one_tensorboard_folder_with_rsl_rl_numbers(tmp_path, capsys):
    pytest.importorskip("rsl_rl")
    out = tmp_path / "run"
    assert main(["train", "--env", "vsss", "--algo", "ppo", *PPO, "--out", str(out), "--logger", "tensorboard",
                 "--logger", "csv"]) == 0  # fmt: skip
    assert event_folders(out) == [out / "tensorboard"]  # rsl-rl's own writer (OUT/rsl_rl) is gone
    assert not (out / "rsl_rl").exists()
    tags = tensorboard_scalars(out / "tensorboard")
    assert {"loss/surrogate", "loss/value", "train/learning_rate", "eval/return_mean"} <= set(tags)
    assert [step for step, _ in tags["loss/surrogate"]] == [48, 96]  # by environment step, not iteration


@pytest.mark.parametrize("logger", ["wandb", "mlflow"])
def test_a_logger_whose_package_is_missing_is_refused_before_the_run(logger, tmp_path, capsys, monkeypatch):
    # the package is made to look missing (installed or not), so the test runs everywhere
    find_spec = importlib.util.find_spec
    monkeypatch.setattr(
        importlib.util, "find_spec", lambda name, *a, **k: None if name == logger else find_spec(name, *a, **k)
    )
    out = tmp_path / "run"
    assert main(["train", "--env", "vsss", "--algo", "td3", *TINY, "--out", str(out), "--logger", logger]) == 2
    err = capsys.readouterr().err
    assert f"pip install {logger}" in err and "Traceback" not in err
    assert not out.exists()


def test_an_unknown_logger_is_a_usage_error(capsys):
    with pytest.raises(SystemExit):
        main(["train", "--env", "vsss", "--algo", "td3", "--logger", "neptune"])
    assert "invalid choice" in capsys.readouterr().err
