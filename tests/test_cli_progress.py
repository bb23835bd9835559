"""Labelled progress bars of the long commands (tqdm; nothing where it is missing or off)."""

from __future__ import annotations

import sys

import pytest

pytest.importorskip("torch")
pytest.importorskip("tqdm")

import tqdm  # noqa: E402

from soccerzoo.cli import main  # noqa: E402
from soccerzoo.progress import NoBar, progress_bar  # noqa: E402

TINY = ["--steps", "128", "--set", "train.num_envs=4", "--set", "train.frames_per_batch=64", "--set",
        "train.init_random_frames=64", "--set", "train.updates_per_batch=1", "--set", "train.eval_every=0", "--set",
        "train.checkpoint_every=0", "--set", "network.hidden=[16, 16]", "--set", "td3.buffer_size=500", "--set",
        "td3.batch_size=16", "--env-arg", "max_cycles=30"]  # fmt: skip

pytestmark = pytest.mark.filterwarnings("ignore:PettingZoo in TorchRL is tested")


class FakeBar:
    """Stands in for ``tqdm.tqdm``: records every bar and what happened to it, in order."""

    events: list[tuple[str, str]] = []

    def __init__(self, *args, total=None, desc=None, initial=0, disable=False, **kwargs):
        self.total, self.desc, self.n, self.closed, self.disable = total, desc, initial, False, disable
        FakeBar.events.append(("open", desc))

    def update(self, n=1):
        self.n += n

    def set_postfix(self, *args, **kwargs):
        pass

    def set_postfix_str(self, *args, **kwargs):
        pass

    def write(self, text):
        pass

    def close(self):
        if not self.closed:
            FakeBar.events.append(("close", self.desc))
        self.closed = True


@pytest.fixture
def bars(monkeypatch):
    made: list[FakeBar] = []

    def make(*args, **kwargs):
        bar = FakeBar(*args, **kwargs)
        made.append(bar)
        return bar

    FakeBar.events = []
    monkeypatch.setattr(tqdm, "tqdm", make)
    return made


def test_evaluate_has_a_labelled_bar_over_its_episodes(bars, capsys):
    argv = ["evaluate", "--policy", "random", "--env", "vsss", "--episodes", "3", "--env-arg", "max_cycles=20"]
    assert main(argv) == 0
    (bar,) = bars
    assert bar.desc == "evaluate random policy on vsss"
    assert bar.total == bar.n == 3 and bar.closed
    assert bar.disable is None  # tqdm's own rule: no bar when stderr is not a terminal
    assert main([*argv, "--no-progress"]) == 0
    assert len(bars) == 1


def test_train_ends_its_bar_and_labels_the_final_evaluation(bars, tmp_path, capsys):
    out = tmp_path / "run"
    argv = ["train", "--env", "vsss", "--algo", "td3", *TINY, "--set", "train.eval_episodes=2", "--out", str(out)]
    assert main(argv) == 0
    by_label = {bar.desc: bar for bar in bars}
    training, final = by_label["train td3 on vsss"], by_label["final evaluation (2 held-out episodes)"]
    assert training.n == training.total == 128
    assert final.total == final.n == 2
    # training's bar is closed before the evaluation's opens: nothing sits at 100 % unlabelled
    events = FakeBar.events
    assert events.index(("close", training.desc)) < events.index(("open", final.desc))
    assert all(bar.closed for bar in bars)


def test_watch_and_heatmap_have_labelled_bars(bars, tmp_path, capsys):
    rrd = tmp_path / "w.rrd"
    assert main(["watch", "--env", "vsss", "--episodes", "2", "--env-arg", "max_cycles=20", "--save", str(rrd)]) == 0
    assert [(b.desc, b.total, b.n) for b in bars] == [("watch scripted policy on vsss", 2, 2)]
    png = tmp_path / "h.png"
    assert main(["heatmap", "scripted", "--env", "vsss", "--episodes", "1", "--env-arg", "max_cycles=20",
                 "--out", str(png)]) == 0  # fmt: skip
    assert [(b.desc, b.total, b.n) for b in bars[1:]] == [("heatmap scripted", 1, 1)]
    assert main(["heatmap", str(rrd), "--out", str(png)]) == 0  # a recording plays nothing: no bar
    assert len(bars) == 2


def test_no_tqdm_no_bar(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "tqdm", None)
    assert isinstance(progress_bar(3, "x"), NoBar)
    argv = ["evaluate", "--policy", "random", "--env", "vsss", "--episodes", "1", "--env-arg", "max_cycles=5"]
    assert main(argv) == 0
    assert "random policy on vsss" in capsys.readouterr().out


def test_a_real_bar_stays_silent_off_a_terminal(capsys):
    bar = progress_bar(2, "quiet")
    bar.update(2)
    bar.close()
    assert bar.disable and capsys.readouterr().err == ""


def test_setplays_cluster_has_a_bar_per_search_over_c(bars, tmp_path, capsys):
    plays = tmp_path / "plays"
    assert main(["setplays", "generate", "--n", "24", "--seed", "0", "--out", str(plays)]) == 0
    out = tmp_path / "clustering.json"
    assert main(["setplays", "cluster", str(plays), "--out", str(out), "--restarts", "2"]) == 0
    assert out.is_file()
    level1, *level2 = bars
    assert level1.desc.startswith("level 1, C in ") and level1.total == level1.n > 0
    assert level2 and all(b.desc.startswith("level 2, cluster ") and b.total == b.n for b in level2)
    assert level1.total % 2 == 0  # restarts per C
    assert all(bar.closed for bar in bars)
    assert "level 1: C(1) =" in capsys.readouterr().out  # the report's lines still print
    assert all(b.disable is None for b in bars)  # tqdm's own rule: shown on a terminal only
    shown = len(bars)
    assert main(["setplays", "cluster", str(plays), "--out", str(out), "--restarts", "2", "--no-progress"]) == 0
    assert len(bars) == shown  # --no-progress: no bar at all
