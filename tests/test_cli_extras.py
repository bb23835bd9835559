"""A core install (no torch) hears which extra to install, and bad environment arguments are
input errors (exit code 2, one line), not tracebacks."""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap

import pytest

from soccerzoo.cli import main, missing_extra

# Runs in a fresh interpreter where torch cannot be imported (as after `pip install soccerzoo`):
# each check's outcome as JSON on the last line.
WITHOUT_TORCH = textwrap.dedent(
    """
    import contextlib, io, json, sys

    class NoTorch:
        def find_spec(self, name, path=None, target=None):
            if name.split(".")[0] == "torch":
                raise ModuleNotFoundError(f"No module named {name!r}", name=name)

    sys.meta_path.insert(0, NoTorch())
    from soccerzoo.cli import main
    from soccerzoo.envs import full_match_v0, vsss_v0

    out = {}
    for name, make in (("vsss", vsss_v0.batched_env), ("full_match", full_match_v0.batched_env)):
        try:
            make(2)
            out[name] = "built"
        except ImportError as err:
            out[name] = f"{type(err).__name__}: {err}"
    for argv in (["demo", "--worlds", "1"], ["train", "--env", "vsss", "--algo", "sac"],
                 ["evaluate", "--policy", "scripted", "--env", "vsss"],
                 ["leaderboard", "--suite", "smoke", "--out", sys.argv[1]]):
        err, printed = io.StringIO(), io.StringIO()
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(printed):
            code = main(argv)
        out[argv[0]] = [code, err.getvalue(), printed.getvalue()]
    print(json.dumps(out))
    """
)


@pytest.fixture(scope="module")
def without_torch(tmp_path_factory):
    folder = tmp_path_factory.mktemp("no-torch")
    done = subprocess.run([sys.executable, "-c", WITHOUT_TORCH, str(folder / "board")], capture_output=True,
                          text=True, cwd=folder, timeout=300)  # fmt: skip
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1]), folder


@pytest.mark.parametrize("env", ["vsss", "full_match"])
def test_batched_env_without_torch_names_the_torch_extra(without_torch, env):
    outcome = without_torch[0][env]
    assert outcome.startswith("ImportError: batched_env")
    assert "pip install 'soccerzoo[torch]'" in outcome


@pytest.mark.parametrize(("command", "extra"), [("demo", "torch"), ("train", "rl"), ("evaluate", "rl"),
                                                ("leaderboard", "rl")])  # fmt: skip
def test_commands_without_torch_name_the_extra(without_torch, command, extra):
    code, err, printed = without_torch[0][command]
    assert code == 2
    assert err.startswith(f"soccerzoo {command}: error: ") and "Traceback" not in err
    assert f"pip install 'soccerzoo[{extra}]'" in err and "torch" in err
    assert len(err.strip().splitlines()) == 1
    if command == "leaderboard":  # refused before any run: no run folder, no runs failing one by one
        assert "runs on" not in printed
        assert not (without_torch[1] / "board").exists()


def test_missing_extra_leaves_other_import_errors_alone():
    bug = ModuleNotFoundError("No module named 'soccerzoo.nope'", name="soccerzoo.nope")
    assert missing_extra("train", bug) is None
    assert "soccerzoo[rl]" in missing_extra("train", ModuleNotFoundError("x", name="torchrl.envs"))
    assert "soccerzoo[torch]" in missing_extra("demo", ModuleNotFoundError("x", name="torch"))
    assert "soccerzoo[corner-kick]" in missing_extra("evaluate", ModuleNotFoundError("x", name="pybullet"))


def test_an_import_error_that_is_a_bug_still_raises(monkeypatch):
    import soccerzoo.benchmark.demo as demo

    def broken(*args, **kwargs):
        raise ModuleNotFoundError("No module named 'soccerzoo.nope'", name="soccerzoo.nope")

    monkeypatch.setattr(demo, "run_demo", broken)
    with pytest.raises(ModuleNotFoundError):
        main(["demo", "--worlds", "1"])


@pytest.mark.filterwarnings("ignore:PettingZoo in TorchRL is tested")
@pytest.mark.parametrize("command", ["train", "evaluate"])
def test_an_env_argument_out_of_range_is_an_input_error(command, tmp_path, capsys):
    pytest.importorskip("torchrl")
    if command == "train":
        argv = ["train", "--env", "vsss", "--algo", "sac", "--steps", "64", "--out", str(tmp_path / "run"),
                "--no-progress"]  # fmt: skip
    else:
        argv = ["evaluate", "--policy", "scripted", "--env", "vsss", "--episodes", "1"]
    assert main([*argv, "--env-arg", "difficulty=7"]) == 2
    err = capsys.readouterr().err
    assert err.strip() == f"soccerzoo {command}: error: vsss: difficulty must be in [0, 1], got 7"
    assert not (tmp_path / "run" / "result.json").exists()
