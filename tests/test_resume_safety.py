"""Resume files never run code, and a damaged or foreign one is named: ``soccerzoo train --resume``,
the leaderboard's resume of killed runs, and the batched environments' ``state_dict`` they rely on."""

from __future__ import annotations

import copy
import io
import os
import pathlib

import numpy as np
import pytest

torch = pytest.importorskip("torch")
pytest.importorskip("torchrl")

from soccerzoo.baselines.common.config import load_config, to_toml  # noqa: E402
from soccerzoo.baselines.common.resume import RESUME_FORMAT, RESUME_VERSION, ResumeError, write_resume  # noqa: E402
from soccerzoo.baselines.common.run import Interrupted  # noqa: E402
from soccerzoo.baselines.train import train  # noqa: E402
from soccerzoo.cli import main  # noqa: E402
from soccerzoo.envs import full_match_v0, vsss_v0  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore:PettingZoo in TorchRL is tested", "ignore::UserWarning")

LEADERBOARD_TRACK = "corner_kick/macro"  # its smoke runs take well under a second each


class TouchOnLoad:
    """Unpickling this creates ``marker``: a stand-in for any code a crafted file could run."""

    def __init__(self, marker: pathlib.Path):
        self.marker = marker

    def __reduce__(self):
        return (pathlib.Path.touch, (self.marker,))


def plant_code(path: pathlib.Path, marker: pathlib.Path) -> None:
    """A resume.pt with our header whose config, when unpickled, creates ``marker``."""
    path.parent.mkdir(parents=True, exist_ok=True)
    payload = {"format": RESUME_FORMAT, "version": RESUME_VERSION, "config": TouchOnLoad(marker)}
    torch.save(payload, path, pickle_protocol=4)  # protocol 4 pickles a method by its qualified name


def test_the_planted_file_would_run_code_if_unpickled(tmp_path):
    """The payload the next tests plant is live: loading it the old way creates its marker."""
    probe = tmp_path / "probe"
    plant_code(tmp_path / "probe.pt", probe)
    torch.load(tmp_path / "probe.pt", weights_only=False)
    assert probe.exists()


def small_config(**extra):
    overrides = [
        "train.steps=256", "train.num_envs=4", "train.frames_per_batch=64", "train.init_random_frames=64",
        "train.updates_per_batch=2", "train.eval_episodes=1", "train.eval_every=0", "train.checkpoint_every=128",
        "network.hidden=[16, 16]", "td3.buffer_size=2000", "td3.batch_size=32",
    ]  # fmt: skip
    return load_config(env="vsss", algo="td3", env_args=["max_cycles=50"],
                       overrides=overrides + [f"{k}={v}" for k, v in extra.items()])  # fmt: skip


def train_resume_cli(out: pathlib.Path) -> list[str]:
    """``soccerzoo train --resume`` on ``out`` with the small config's values."""
    return ["train", "--env", "vsss", "--algo", "td3", "--out", str(out), "--resume", "--no-progress",
            "--env-arg", "max_cycles=50"] + [f"--set={s}" for s in (
                "train.steps=256", "train.num_envs=4", "train.frames_per_batch=64", "train.init_random_frames=64",
                "train.updates_per_batch=2", "train.eval_episodes=1", "train.eval_every=0",
                "train.checkpoint_every=128", "network.hidden=[16, 16]", "td3.buffer_size=2000",
                "td3.batch_size=32")]  # fmt: skip


@pytest.fixture(scope="module")
def killed_run(tmp_path_factory):
    """A tiny VSSS TD3 run stopped after its first checkpoint: its folder and resume.pt's bytes."""
    out = tmp_path_factory.mktemp("killed") / "run"
    with pytest.raises(Interrupted):
        train(small_config(), out, progress=False, stop_after=128)
    return out, (out / "resume.pt").read_bytes()


def copy_run(killed_run, to: pathlib.Path) -> pathlib.Path:
    """A copy of the killed run's folder (each test damages its own)."""
    import shutil

    shutil.copytree(killed_run[0], to)
    return to


# -- code in a resume.pt ---------------------------------------------------------------------------
def test_resume_pt_with_code_is_not_executed_by_train_resume(tmp_path, capsys):
    out, marker = tmp_path / "run", tmp_path / "marker"
    plant_code(out / "resume.pt", marker)
    assert main(train_resume_cli(out)) == 2
    err = capsys.readouterr().err
    assert not marker.exists()
    assert str(out / "resume.pt") in err and "refused rather than unpickled" in err
    assert "Traceback" not in err


def test_resume_pt_with_code_is_not_executed_by_the_leaderboard(tmp_path, capsys):
    from soccerzoo.leaderboards.runner import RunSpec, baseline_config

    out, marker = tmp_path / "board", tmp_path / "marker"
    spec = RunSpec("smoke", LEADERBOARD_TRACK, "td3", 0, str(out))
    spec.run_dir.mkdir(parents=True)
    (spec.run_dir / "config.toml").write_text(to_toml(baseline_config(spec)))  # a killed run of this very config
    plant_code(spec.run_dir / "resume.pt", marker)
    argv = ["leaderboard", "--suite", "smoke", "--tracks", LEADERBOARD_TRACK, "--algos", "td3", "--out", str(out),
            "--no-progress"]  # fmt: skip
    assert main(argv) == 1  # the run failed, the others ran
    printed = capsys.readouterr().out
    assert not marker.exists()
    failed = [line for line in printed.splitlines() if line.startswith("failed")]
    assert len(failed) == 1 and str(spec.run_dir / "resume.pt") in failed[0] and "ResumeError" in failed[0]
    assert not spec.result_file.exists()


# -- damaged and foreign resume.pt -----------------------------------------------------------------
DAMAGE = {
    "empty": lambda data: b"",
    "truncated": lambda data: data[: len(data) - 1000],
    "half": lambda data: data[: len(data) // 2],
    "garbage": lambda data: os.urandom(4096),
    "text": lambda data: b"resume here\n",
}


@pytest.mark.parametrize("kind", sorted(DAMAGE))
def test_damaged_resume_pt_names_the_file(tmp_path, killed_run, capsys, kind):
    out = copy_run(killed_run, tmp_path / "run")
    path = out / "resume.pt"
    path.write_bytes(DAMAGE[kind](killed_run[1]))
    log = (out / "log.jsonl").read_text()
    assert main(train_resume_cli(out)) == 2
    err = capsys.readouterr().err
    assert str(path) in err and "cannot be read as a resume file" in err and "Traceback" not in err
    assert (out / "log.jsonl").read_text() == log  # a refused resume touches nothing


def test_damaged_resume_pt_names_the_file_in_the_leaderboard(tmp_path):
    from soccerzoo.leaderboards.runner import RunSpec, baseline_config, execute

    spec = RunSpec("smoke", LEADERBOARD_TRACK, "td3", 0, str(tmp_path))
    spec.run_dir.mkdir(parents=True)
    (spec.run_dir / "config.toml").write_text(to_toml(baseline_config(spec)))
    (spec.run_dir / "resume.pt").write_bytes(os.urandom(2048))
    status = execute(spec)
    assert status["status"] == "failed"
    assert status["error"].startswith("ResumeError: ") and str(spec.run_dir / "resume.pt") in status["error"]
    assert not spec.result_file.exists()


def saved_state(killed_run) -> dict:
    return torch.load(io.BytesIO(killed_run[1]), weights_only=True)


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda s: s.update(format="other"), "not a SoccerZoo resume file"),
        (lambda s: s.update(version=1), "resume version 1"),
        (lambda s: s["progress"].update(steps="many"), "'progress' must hold the counts"),
        (lambda s: s["progress"].pop("updates"), "'progress' must hold the counts"),
        (lambda s: s["progress"].update(steps=10**9), "at step 1000000000, beyond the run's 256"),
        (lambda s: s.update(wall=-1.0), "'wall' must be a finite number"),
        (lambda s: s.update(curve="steep"), "'curve' must be a list"),
        (lambda s: s.update(config=[1]), "'config' must be a dict"),
        (lambda s: s.update(training_curve=[{"step": -1}]), "'training_curve' must be a list of tables with a step"),
        (lambda s: s.update(recent_returns=[1.0, float("nan")]), "'recent_returns' must be a list of finite"),
    ],
    ids=["format", "version", "progress-type", "progress-key", "progress-beyond", "wall", "curve", "config",
         "training-curve", "recent-returns"],  # fmt: skip
)
def test_resume_pt_with_bad_run_fields_names_the_file(tmp_path, killed_run, edit, message):
    out = copy_run(killed_run, tmp_path / "run")
    state = saved_state(killed_run)
    edit(state)
    torch.save(state, out / "resume.pt")
    with pytest.raises(ResumeError, match=message) as err:
        train(small_config(), out, progress=False, resume=True)
    assert str(out / "resume.pt") in str(err.value)


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda s: s["env"]["batched"]["arrays"].update({"sim.robots": torch.zeros(6, 5)}), "'sim.robots' has shape"),
        (lambda s: s["env"]["batched"]["arrays"].pop("sim.ball"), "missing \\['sim.ball'\\]"),
        (lambda s: s["env"]["batched"].update(rng={"kind": "numpy", "state": {}}), "'rng' must be None"),
        (lambda s: s.update(carrier={"x": torch.zeros(3)}), "cannot restore the environment"),
        (lambda s: s["buffer"].update(cursor=10**9), "buffer's cursor must be an int in"),
        (lambda s: s["modules"]["loss"].pop(next(iter(s["modules"]["loss"]))), "cannot restore 'loss'"),
        (lambda s: s["rng"].update(python=(3, (1, 2), None)), "cannot restore the random generators"),
    ],
    ids=["env-array-shape", "env-array-missing", "env-rng", "carrier", "buffer-cursor", "module-key", "rng"],
)
def test_resume_pt_whose_parts_do_not_fit_names_the_file(tmp_path, killed_run, edit, message):
    out = copy_run(killed_run, tmp_path / "run")
    state = saved_state(killed_run)
    edit(state)
    write_resume(out / "resume.pt", {k: v for k, v in state.items() if k not in ("format", "version")})
    with pytest.raises(ResumeError, match=message) as err:
        train(small_config(), out, progress=False, resume=True)
    assert str(out / "resume.pt") in str(err.value)


def test_resume_pt_loads_with_weights_only(killed_run):
    state = saved_state(killed_run)  # would raise for anything but plain data
    assert state["format"] == RESUME_FORMAT and state["version"] == RESUME_VERSION
    assert state["env"]["batched"]["env"] == "vsss_v0" and isinstance(state["buffer"]["data"], dict)


def test_writing_a_resume_file_refuses_objects(tmp_path):
    with pytest.raises(TypeError, match="state/curve\\[0\\]: a float32 cannot be saved"):
        write_resume(tmp_path / "resume.pt", {"curve": [np.float32(1.0)]})
    assert not (tmp_path / "resume.pt").exists()


# -- the batched environments' state ---------------------------------------------------------------
def every_value(obj, path="env", seen=None, out=None) -> dict:
    """Every array and number reachable from a SoccerZoo object's attributes, by path."""
    seen = set() if seen is None else seen
    out = {} if out is None else out
    if id(obj) in seen:
        return out
    seen.add(id(obj))
    if isinstance(obj, (np.ndarray, torch.Tensor, int, float, str, bool)) or obj is None:
        out[path] = obj
        return out
    if isinstance(obj, dict):
        items = obj.items()
    elif isinstance(obj, (list, tuple)):
        items = enumerate(obj)
    elif type(obj).__module__.startswith("soccerzoo") and hasattr(obj, "__dict__"):
        items = vars(obj).items()
    else:
        return out
    for key, value in items:
        every_value(value, f"{path}.{key}", seen, out)
    return out


def same_value(a, b) -> bool:
    if isinstance(a, np.ndarray):
        return isinstance(b, np.ndarray) and a.dtype == b.dtype and np.array_equal(a, b)
    if isinstance(a, torch.Tensor):
        return isinstance(b, torch.Tensor) and a.dtype == b.dtype and torch.equal(a, b)
    return type(a) is type(b) and a == b


def random_steps(env, steps: int, seed: int) -> list:
    rng = np.random.default_rng(seed)
    discrete = hasattr(getattr(env, "single_action_space", None), "n")
    out = []
    for _ in range(steps):
        if discrete:
            mask = env.action_mask().numpy()
            actions = np.argmax(mask * rng.random(mask.shape), axis=-1)  # a random allowed skill
        else:
            size = env.single_action_space.shape[0] if hasattr(env, "single_action_space") else 2
            actions = rng.uniform(-1, 1, (env.num_envs, env.num_agents, size)).astype(np.float32)
        obs, reward, terminated, truncated, _ = env.step(actions)
        out.append([t.clone() for t in (obs, reward, terminated, truncated)])
    return out


# each batched env has one backend, its compiled kernels
ENVS = {
    "vsss": lambda: vsss_v0.batched_env(3, max_cycles=20, difficulty=0.5),
    "full_match": lambda: full_match_v0.batched_env(2, half_time_s=1.0),
    "full_match-continuous": lambda: full_match_v0.batched_env(2, half_time_s=1.0, action_type="continuous"),
}
# work space of each cycle, rewritten before it is read: not state (see _state_fields); the ball
# before the referee is in the saved match array now
NOT_STATE = ("env._sim.scratch", "env._sim.draws")


@pytest.mark.parametrize("name", list(ENVS))
def test_batched_env_state_dict_restores_every_value_and_continues_exactly(name):
    torch.set_num_threads(1)
    played = ENVS[name]()
    before, after = 70, 60  # past the first restarts (a 1 s-half match lasts 101 steps)
    played.reset(seed=4)
    random_steps(played, before, seed=1)
    data = io.BytesIO()
    torch.save(played.state_dict(), data)
    rebuilt = ENVS[name]()
    rebuilt.load_state_dict(torch.load(io.BytesIO(data.getvalue()), weights_only=True))
    a, b = every_value(played), every_value(rebuilt)
    differ = [k for k in a if not k.startswith(NOT_STATE) and not (k in b and same_value(a[k], b[k]))]
    assert differ == []
    for x, y in zip(random_steps(played, after, seed=2), random_steps(rebuilt, after, seed=2)):
        assert all(torch.equal(u, v) for u, v in zip(x, y))


def test_batched_env_state_dict_before_reset_restores_a_fresh_env():
    env = vsss_v0.batched_env(2)
    state = env.state_dict()
    assert state["counters"]["started"] == 0
    other = vsss_v0.batched_env(2)
    other.reset(seed=0)
    other.load_state_dict(state)
    with pytest.raises(RuntimeError, match="reset"):
        other.step(np.zeros((2, 1, 2), np.float32))


STATE_EDITS = {
    "not-a-state": (lambda s: s.clear(), "not a batched env state"),
    "version": (lambda s: s.update(version=9), "version 9"),
    "other-env": (lambda s: s.update(env="full_match_v0"), "env 'full_match_v0'"),
    "num-envs": (lambda s: s.update(num_envs=4), "num_envs 4"),
    "backend": (lambda s: s.update(backend="torch"), "backend 'torch'"),
    "missing-array": (lambda s: s["arrays"].pop("sim.robots"), "missing \\['sim.robots'\\]"),
    "unknown-array": (lambda s: s["arrays"].update(extra=torch.zeros(3)), "unknown \\['extra'\\]"),
    "shape": (lambda s: s["arrays"].update({"sim.ball": torch.zeros(5)}), "'sim.ball' has shape \\(5,\\)"),
    "dtype-kind": (lambda s: s["arrays"].update({"sim.ball": torch.zeros(3, 4, dtype=torch.int64)}), "torch.int64"),
    "not-a-tensor": (lambda s: s["arrays"].update({"sim.ball": [0.0, 0.0, 0.0]}), "must be a tensor"),
    "rng-kind": (lambda s: s.update(rng={"kind": "torch", "state": torch.zeros(5, dtype=torch.uint8)}), "'rng'"),
    "rng-words": (lambda s: s["arrays"].update({"sim.rng": torch.zeros(3, 3)}), "'sim.rng' has shape"),
}


@pytest.mark.parametrize("case", sorted(STATE_EDITS))
def test_batched_env_state_that_does_not_fit_is_refused_and_changes_nothing(case):
    edit, message = STATE_EDITS[case]
    source = vsss_v0.batched_env(3, max_cycles=20)
    source.reset(seed=1)
    random_steps(source, 5, seed=0)
    state = copy.deepcopy(source.state_dict())
    edit(state)
    target = vsss_v0.batched_env(3, max_cycles=20)
    target.reset(seed=2)
    before = every_value(target)
    with pytest.raises(ValueError, match=message):
        target.load_state_dict(state)
    after = every_value(target)
    assert before.keys() == after.keys() and all(same_value(before[k], after[k]) for k in before)


def test_batched_env_counters_must_be_non_negative_ints():
    env = full_match_v0.batched_env(1, half_time_s=1.0)
    env.reset(seed=0)
    for bad in (-1, True, 2.0):
        state = env.state_dict()
        state["counters"]["started"] = bad
        with pytest.raises(ValueError, match="counter 'started' must be a non-negative int"):
            env.load_state_dict(state)
