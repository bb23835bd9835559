"""No noise: no TorchRL warning on a default training config, no pybullet build banner, plurals."""

from __future__ import annotations

import subprocess
import sys
import warnings

import pytest

from soccerzoo.baselines.common.text import plural
from soccerzoo.cli import main

BANNER = "pybullet build time"


def test_pybullet_banner_is_silenced_where_soccerzoo_imports_it(tmp_path):
    pytest.importorskip("pybullet")
    plain = subprocess.run([sys.executable, "-c", "import pybullet"], capture_output=True, text=True, cwd=tmp_path)
    if BANNER not in plain.stdout + plain.stderr:
        # a pybullet build without the banner leaves nothing to silence; the pybullet the test
        # extra installs (3.2.7) prints it, so in CI this test always runs
        pytest.skip("this pybullet build prints no banner")
    code = (
        "import sys\n"
        "print('before', flush=True); print('before-err', file=sys.stderr, flush=True)\n"
        "from soccerzoo.envs import corner_kick_v0\n"
        "env = corner_kick_v0.parallel_env()\n"
        "env.reset(seed=0)\n"
        "env.close()\n"
        "print('after'); print('after-err', file=sys.stderr)\n"
    )
    for pipe in (True, False):  # stdout a pipe (C buffers the banner) and a file
        if pipe:
            done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path)
            out, err = done.stdout, done.stderr
        else:
            with open(tmp_path / "out", "w") as o, open(tmp_path / "err", "w") as e:
                done = subprocess.run([sys.executable, "-c", code], stdout=o, stderr=e, cwd=tmp_path)
            out, err = (tmp_path / "out").read_text(), (tmp_path / "err").read_text()
        assert done.returncode == 0, err
        assert BANNER not in out and BANNER not in err
        assert out.split() == ["before", "after"] and err.split() == ["before-err", "after-err"]


def test_demo_imports_pybullet_through_the_quiet_path(tmp_path):
    pytest.importorskip("pybullet")
    pytest.importorskip("torch")
    done = subprocess.run([sys.executable, "-m", "soccerzoo", "demo", "--worlds", "1", "--difficulties", "0"],
                          capture_output=True, text=True, cwd=tmp_path, timeout=600)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert "corner_kick_v0 (macro mode)" in done.stdout
    assert BANNER not in done.stdout + done.stderr


@pytest.mark.parametrize("env, algo", [("vsss", "sac"), ("vsss", "td3"), ("corner_kick", "sac"),
                                       ("full_match", "dqn")])  # fmt: skip
def test_shipped_configs_give_torchrl_whole_batches_of_random_frames(env, algo, tmp_path, monkeypatch):
    """TorchRL warns "init_random_frames is not exactly a multiple of frames_per_batch" (it
    collects random actions by whole batches anyway): the run rounds up, as it does the budget."""
    pytest.importorskip("torchrl")
    import soccerzoo.baselines.common.run as run_module
    from soccerzoo.baselines.common.config import load_config

    given = {}
    monkeypatch.setattr(run_module, "Collector", lambda env, policy, **kwargs: given.update(kwargs))
    config = load_config(env=env, algo=algo)
    train = config.train
    assert train.init_random_frames % train.frames_per_batch, "pick a config whose numbers do not divide"
    run = run_module.Run(config, tmp_path / "run", progress=False)
    try:
        run.collector(policy=None)
    finally:
        run.log.close()
    init = given["init_random_frames"]
    assert init % given["frames_per_batch"] == 0
    assert train.init_random_frames <= init < train.init_random_frames + train.frames_per_batch


def test_plural():
    assert plural(1, "run") == "1 run" and plural(42, "run") == "42 runs" and plural(0, "track") == "0 tracks"
    assert plural(2, "policy", "policies") == "2 policies"


def test_leaderboard_header_counts_in_words(monkeypatch, tmp_path, capsys):
    pytest.importorskip("torchrl")
    import soccerzoo.leaderboards.runner as runner

    monkeypatch.setattr(runner, "run_suite", lambda specs, **kwargs: None)  # plan and print, run nothing
    main(["leaderboard", "--tracks", "full_match/setplay", "--algos", "sac", "--out", str(tmp_path),
          "--no-progress"])  # fmt: skip
    out = capsys.readouterr().out
    assert "3 runs on 1 track into" in out and "(local, 1 worker)" in out


def test_a_tiny_train_prints_its_summary_and_nothing_else(tmp_path, capfd, monkeypatch):
    pytest.importorskip("torchrl")
    monkeypatch.delenv("RL_LOGGING_LEVEL", raising=False)
    argv = ["train", "--env", "vsss", "--algo", "sac", "--steps", "128", "--set", "train.num_envs=4", "--set",
            "train.frames_per_batch=64", "--set", "train.init_random_frames=100", "--set", "train.eval_episodes=1",
            "--set", "sac.buffer_size=1000", "--set", "sac.batch_size=16", "--set", "network.hidden=[16, 16]",
            "--env-arg", "max_cycles=20", "--out", str(tmp_path / "run"), "--no-progress"]  # fmt: skip
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert main(argv) == 0
    out, err = capfd.readouterr()
    assert out.startswith("sac on vsss, 128 steps") and "Initialized" not in out, out
    assert err == "", err
    assert not [str(w.message) for w in caught if "multiple of frames_per_batch" in str(w.message)]
