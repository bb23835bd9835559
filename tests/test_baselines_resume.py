"""Resuming a killed run (soccerzoo.baselines.common.run): where it ends, what it logged, its weights."""

from __future__ import annotations

import json

import pytest

torch = pytest.importorskip("torch")
pytest.importorskip("torchrl")

from soccerzoo.baselines.common.config import ConfigError, load_config  # noqa: E402
from soccerzoo.baselines.common.run import Interrupted  # noqa: E402
from soccerzoo.baselines.common.run_log import read_log  # noqa: E402
from soccerzoo.baselines.train import train  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore:PettingZoo in TorchRL is tested")


def overrides(algo: str, *, steps: int, num_envs: int, frames: int, checkpoint: int, evaluate: int) -> list[str]:
    out = [
        f"train.steps={steps}",
        f"train.num_envs={num_envs}",
        f"train.frames_per_batch={frames}",
        f"train.init_random_frames={frames}",
        "train.updates_per_batch=2",
        "train.eval_episodes=1",
        f"train.eval_every={evaluate}",
        f"train.checkpoint_every={checkpoint}",
        "network.hidden=[16, 16]",
    ]
    if algo == "ppo":
        out += [f"ppo.num_steps_per_env={frames // num_envs}", "ppo.num_learning_epochs=2", "ppo.num_mini_batches=2"]
    else:
        out += [f"{algo}.buffer_size=2000", f"{algo}.batch_size=32"]
    return out


def weights(path) -> dict:
    return torch.load(path, weights_only=True)["state"]["policy"]


def same_weights(a, b) -> bool:
    wa, wb = weights(a), weights(b)
    return wa.keys() == wb.keys() and all(torch.equal(wa[k], wb[k]) for k in wa)


def csv_steps(out) -> list[str]:
    lines = (out / "scalars.csv").read_text().splitlines()
    return sorted(line.split(",", 2)[0] + "," + line.split(",", 2)[1] for line in lines[1:])


def interrupted_and_resumed(config, out, stop_after: int) -> dict:
    with pytest.raises(Interrupted):
        train(config, out, progress=False, stop_after=stop_after)
    assert (out / "resume.pt").is_file() and not (out / "result.json").exists()
    return train(config, out, progress=False, resume=True)


# (id, env, algo, env_args, steps, num_envs, frames, checkpoint_every, eval_every, stop_after)
EXACT = [
    ("vsss-sac", "vsss", "sac", ["max_cycles=50"], 2048, 4, 64, 512, 1024, 768),  # with the shipped curriculum
    ("vsss-td3", "vsss", "td3", ["max_cycles=50"], 1024, 4, 64, 256, 512, 448),
    ("vsss-ppo", "vsss", "ppo", ["max_cycles=50"], 2048, 4, 32, 512, 256, 768),
    ("full_match-dqn", "full_match", "dqn", ["half_time_s=2.0"], 1024, 2, 64, 256, 512, 384),
]


@pytest.mark.parametrize("case", EXACT, ids=[c[0] for c in EXACT])
def test_batched_resume_is_exact(tmp_path, case):
    _, env, algo, args, steps, num_envs, frames, checkpoint, evaluate, stop = case
    config = load_config(
        env=env,
        algo=algo,
        env_args=args,
        overrides=overrides(
            algo, steps=steps, num_envs=num_envs, frames=frames, checkpoint=checkpoint, evaluate=evaluate
        ),
    )
    a, b = tmp_path / "a", tmp_path / "b"
    result_a = train(config, a, progress=False)
    result_b = interrupted_and_resumed(config, b, stop)
    assert result_b["steps"] == result_a["steps"] == steps
    assert result_b["updates"] == result_a["updates"]
    assert same_weights(a / "checkpoints" / "final.pt", b / "checkpoints" / "final.pt")
    # every periodic checkpoint, before and after the interruption
    names = sorted(p.name for p in (a / "checkpoints").glob("step_*.pt"))
    assert names == sorted(p.name for p in (b / "checkpoints").glob("step_*.pt")) and len(names) >= 2
    for name in names:
        assert same_weights(a / "checkpoints" / name, b / "checkpoints" / name), name
    # the logs: the same records, nothing the killed run logged after its checkpoint counted twice
    log_a, log_b = read_log(a), read_log(b)
    assert [r["step"] for r in log_a] == [r["step"] for r in log_b]
    assert [sorted(r) for r in log_a] == [sorted(r) for r in log_b]
    evals = [k for k in log_a[-1] if k.startswith("eval/")]
    assert evals and all(log_a[-1][k] == log_b[-1][k] for k in evals)
    assert csv_steps(a) == csv_steps(b)
    assert [e["step"] for e in result_a["learning_curve"]] == [e["step"] for e in result_b["learning_curve"]]
    assert result_a["metrics"] == result_b["metrics"]
    # the training curve goes on where it was saved: the same points, the windowed returns of the same episodes
    assert result_a["training_curve"] == result_b["training_curve"] and result_a["training_curve"]
    assert json.loads((b / "result.json").read_text())["steps"] == steps


def test_pettingzoo_resume_keeps_the_schedule(tmp_path):
    """TD3 on the macro corner kick: not the same samples after a resume (by design), same schedule."""
    config = load_config(
        env="corner_kick",
        algo="td3",
        env_args=["mode=macro"],
        overrides=overrides("td3", steps=64, num_envs=1, frames=8, checkpoint=16, evaluate=32),
    )
    a, b = tmp_path / "a", tmp_path / "b"
    result_a = train(config, a, progress=False)
    result_b = interrupted_and_resumed(config, b, 24)
    assert result_b["steps"] == result_a["steps"] == 64
    assert result_b["updates"] == result_a["updates"]
    log_a, log_b = read_log(a), read_log(b)
    assert [r["step"] for r in log_a] == [r["step"] for r in log_b]
    evals = lambda log: [r["step"] for r in log if "eval/return_mean" in r]  # noqa: E731
    assert evals(log_a) == evals(log_b) == [32, 64]
    assert len(result_a["learning_curve"]) == len(result_b["learning_curve"]) == 2
    assert csv_steps(a) and [s.split(",")[0] for s in csv_steps(a)] == [s.split(",")[0] for s in csv_steps(b)]
    assert sorted(p.name for p in (a / "checkpoints").iterdir()) == sorted(
        p.name for p in (b / "checkpoints").iterdir()
    )


def small(**extra) -> object:
    over = overrides("td3", steps=256, num_envs=4, frames=64, checkpoint=128, evaluate=0)
    return load_config(
        env="vsss", algo="td3", env_args=["max_cycles=50"], overrides=over + [f"{k}={v}" for k, v in extra.items()]
    )


def test_resume_with_nothing_to_resume(tmp_path):
    with pytest.raises(ConfigError, match="nothing to resume"):
        train(small(), tmp_path / "empty", progress=False, resume=True)
    assert not (tmp_path / "empty" / "log.jsonl").exists()


def test_a_fresh_run_will_not_overwrite_one(tmp_path):
    out = tmp_path / "run"
    train(small(), out, progress=False)
    before = (out / "result.json").read_text()
    with pytest.raises(ConfigError, match="--resume"):
        train(small(), out, progress=False)
    assert (out / "result.json").read_text() == before
    # an interrupted run (resume.pt, no result.json) is protected too
    with pytest.raises(Interrupted):
        train(small(), tmp_path / "killed", progress=False, stop_after=128)
    with pytest.raises(ConfigError, match="already holds a run"):
        train(small(), tmp_path / "killed", progress=False)


def test_resume_with_another_config_is_refused(tmp_path):
    out = tmp_path / "run"
    with pytest.raises(Interrupted):
        train(small(), out, progress=False, stop_after=128)
    log = (out / "log.jsonl").read_text()
    for other in (small(**{"td3.actor_lr": 1e-3}), small(**{"train.seed": 1}), small(**{"train.steps": 512})):
        with pytest.raises(ConfigError, match="another config"):
            train(other, out, progress=False, resume=True)
    assert (out / "log.jsonl").read_text() == log  # a refused resume touches nothing
    result = train(small(), out, progress=False, resume=True)  # the right config still resumes
    assert result["steps"] == 256


def test_a_finished_run_is_not_resumed(tmp_path):
    out = tmp_path / "run"
    train(small(), out, progress=False)
    before = (out / "result.json").read_text()
    with pytest.raises(ConfigError, match="has finished"):
        train(small(), out, progress=False, resume=True)
    assert (out / "result.json").read_text() == before


def test_intervals_shorter_than_a_batch_act_once_per_batch(tmp_path):
    # eval_every and checkpoint_every of 16 steps with 64-step batches: one of each per batch, not four
    config = small(**{"train.eval_every": 16, "train.checkpoint_every": 16})
    result = train(config, tmp_path / "run", progress=False)
    assert [e["step"] for e in result["learning_curve"]] == [64, 128, 192, 256]  # the last is the final one
    assert sorted(p.name for p in (tmp_path / "run" / "checkpoints").iterdir()) == [
        "final.pt", "step_000000064.pt", "step_000000128.pt", "step_000000192.pt",
    ]  # fmt: skip
