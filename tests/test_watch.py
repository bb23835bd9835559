"""``soccerzoo watch``, ``replay`` and ``heatmap`` (soccerzoo.benchmark.watch), and
``record_episodes``, the recording the leaderboard saves of evaluation episodes."""

from __future__ import annotations

import contextlib
import os
import subprocess
import sys

import numpy as np
import pytest

from soccerzoo.baselines.common.evaluation import reference_policy, run_episodes
from soccerzoo.cli import main
from soccerzoo.benchmark.watch import record_episodes
from soccerzoo.envs.recording import read_recording

PNG = b"\x89PNG\r\n\x1a\n"


def png_size(path):
    data = path.read_bytes()
    assert data[:8] == PNG
    return int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")


@pytest.fixture(scope="module")
def vsss_recording(tmp_path_factory):
    path = tmp_path_factory.mktemp("watch") / "vsss.rrd"
    code = main(["watch", "--env", "vsss", "--policy", "scripted", "--episodes", "2", "--env-arg", "max_cycles=30",
                 "--save", str(path)])  # fmt: skip
    assert code == 0
    return path


def test_watch_saves_the_evaluation_episodes_of_a_policy(vsss_recording, capsys):
    episodes = read_recording(vsss_recording)
    assert [e.name for e in episodes] == ["vsss episode 0 (seed 1000000)", "vsss episode 1 (seed 1000001)"]
    assert all(e.env == "vsss_v0" and 2 <= e.frames <= 31 for e in episodes)
    # the recorded episodes are the ones `soccerzoo evaluate` scores: same seeds, same lengths
    records = run_episodes("vsss", {"max_cycles": 30}, reference_policy("scripted"), episodes=2, seed=1_000_000)
    assert [e.frames for e in episodes] == [r.length + 1 for r in records]


def test_watch_reports_bad_outputs_and_arguments(tmp_path, capsys):
    assert main(["watch", "--env", "vsss", "--save", str(tmp_path / "out.txt")]) == 2
    assert "out.txt" in capsys.readouterr().err
    (tmp_path / "file").write_text("x")
    assert main(["watch", "--env", "vsss", "--save", str(tmp_path / "file" / "x.rrd")]) == 2
    assert "file" in capsys.readouterr().err and not (tmp_path / "file").is_dir()
    assert main(["watch", "--env", "vsss", "--connect", "localhost:9876"]) == 2
    assert "rerun viewer address" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["watch", "--policy", "random"])  # no --env
    assert "needs --env" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["watch", "--env", "vsss", "--episodes", "0", "--save", str(tmp_path / "x.rrd")])
    assert main(["watch", "--env", "full_match", "--env-arg", "action_type=continuous", "--save",
                 str(tmp_path / "c.rrd")]) == 2  # fmt: skip
    assert "no scripted reference" in capsys.readouterr().err
    assert not (tmp_path / "c.rrd").exists() and sorted(p.name for p in tmp_path.iterdir()) == ["file"]


def test_watch_without_a_file_spawns_a_viewer_which_needs_a_display(monkeypatch, capsys):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert main(["watch", "--env", "vsss"]) == 2
    assert "no display" in capsys.readouterr().err


def test_replay_summary_and_viewer(vsss_recording, tmp_path, monkeypatch, capsys):
    assert main(["replay", str(vsss_recording), "--summary"]) == 0
    out = capsys.readouterr().out
    assert "2 episodes" in out and "field/players/blue" in out and "rewards/blue_0" in out
    assert "field/pitch" in out  # static
    launched = []
    monkeypatch.setenv("DISPLAY", ":0")
    monkeypatch.setattr("soccerzoo.benchmark.watch.subprocess.call", lambda cmd: launched.append(cmd) or 0)
    assert main(["replay", str(vsss_recording)]) == 0
    assert launched and launched[0][-1] == str(vsss_recording) and launched[0][1:3] == ["-m", "rerun_cli"]
    monkeypatch.delenv("DISPLAY")
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert main(["replay", str(vsss_recording)]) == 2
    assert "no display" in capsys.readouterr().err and len(launched) == 1


def test_replay_errors_name_the_file(tmp_path, capsys):
    assert main(["replay", str(tmp_path / "missing.rrd"), "--summary"]) == 2
    assert "missing.rrd" in capsys.readouterr().err
    junk = tmp_path / "junk.rrd"
    junk.write_bytes(b"not a recording at all")
    assert main(["replay", str(junk), "--summary"]) == 2
    err = capsys.readouterr().err
    assert "junk.rrd" in err and "not a readable rerun recording" in err


def test_replay_of_a_truncated_rrd_exits_non_zero(vsss_recording, tmp_path, capsys):
    """A file cut at 16 bytes once printed "0 episode(s)" and exited 0."""
    cut = tmp_path / "cut.rrd"
    cut.write_bytes(vsss_recording.read_bytes()[:16])
    assert main(["replay", str(cut), "--summary"]) == 2
    captured = capsys.readouterr()
    assert "cut.rrd" in captured.err and "damaged" in captured.err and "episode" not in captured.out


@contextlib.contextmanager
def writer_comes_after(fifo, seconds=20.0):
    """Code that opens ``fifo`` waits for a writer for ever (rerun's reader holding the GIL);
    here one comes from another process after ``seconds`` and leaves at once (the reader sees
    the end of the file), so that such code fails the test instead of hanging the suite."""
    code = "import os, sys, time; time.sleep(float(sys.argv[2])); os.close(os.open(sys.argv[1], os.O_WRONLY))"
    writer = subprocess.Popen([sys.executable, "-c", code, str(fifo), str(seconds)])
    try:
        yield
    finally:
        writer.kill()
        writer.wait()


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
def test_replay_refuses_a_fifo(tmp_path, capsys):
    """replay once hung on a FIFO, waiting for a writer."""
    fifo = tmp_path / "pipe.rrd"
    os.mkfifo(fifo)
    for summary in (["--summary"], []):
        with writer_comes_after(fifo):
            assert main(["replay", str(fifo), *summary]) == 2
        err = capsys.readouterr().err
        assert "pipe.rrd" in err and "not a regular file (a FIFO)" in err


@pytest.mark.skipif(not os.path.exists("/dev/null"), reason="needs /dev/null")
def test_replay_refuses_a_folder_and_a_device(tmp_path, capsys):
    (tmp_path / "folder.rrd").mkdir()
    assert main(["replay", str(tmp_path / "folder.rrd")]) == 2
    assert "folder.rrd" in capsys.readouterr().err
    assert main(["replay", "/dev/null", "--summary"]) == 2
    assert "/dev/null" in capsys.readouterr().err


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
def test_heatmap_refuses_a_fifo_recording(tmp_path, capsys):
    fifo = tmp_path / "pipe.rrd"
    os.mkfifo(fifo)
    with writer_comes_after(fifo):
        assert main(["heatmap", str(fifo), "--out", str(tmp_path / "x.png")]) == 2
    assert "not a regular file (a FIFO)" in capsys.readouterr().err
    assert not (tmp_path / "x.png").exists()


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
def test_heatmap_and_watch_say_a_fifo_checkpoint_is_not_a_file(tmp_path, capsys):
    """Not "does not exist": the path is there, but it is no checkpoint."""
    fifo = tmp_path / "pipe.pt"
    os.mkfifo(fifo)
    assert main(["heatmap", str(fifo), "--env", "vsss", "--out", str(tmp_path / "x.png")]) == 2
    assert "heat-map source" in (err := capsys.readouterr().err) and "pipe.pt" in err and "a FIFO" in err
    assert main(["watch", "--checkpoint", str(fifo), "--save", str(tmp_path / "x.rrd")]) == 2
    assert "checkpoint" in (err := capsys.readouterr().err) and "pipe.pt" in err and "a FIFO" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["pipe.pt"]


def test_heatmap_of_evaluation_episodes_alone_and_side_by_side(tmp_path, capsys):
    one, two, rrd = tmp_path / "one.png", tmp_path / "two.png", tmp_path / "heat.rrd"
    common = ["--env", "full_match", "--env-arg", "half_time_s=2.0", "--episodes", "1"]
    assert main(["heatmap", "scripted", *common, "--out", str(one)]) == 0
    assert main(["heatmap", "random", "scripted", *common, "--labels", "before", "after", "--out", str(two),
                 "--save", str(rrd)]) == 0  # fmt: skip
    (w1, h1), (w2, h2) = png_size(one), png_size(two)
    assert w2 > 1.6 * w1 and h2 == h1  # two panels side by side
    (episode,) = read_recording(rrd)
    assert "heatmap" in episode.static and any(s.startswith("heatmap/before") for s in episode.static)
    assert "wrote" in capsys.readouterr().out


def test_heatmap_of_a_recording(vsss_recording, tmp_path):
    from soccerzoo.envs.engine.geometry import VSSS_3V3
    from soccerzoo.envs.engine.heatmap import ball_heatmap
    from soccerzoo.envs.recording import ball_positions

    out = tmp_path / "vsss.png"
    assert main(["heatmap", str(vsss_recording), "--out", str(out), "--bins", "6", "4"]) == 0
    assert png_size(out)[0] > 100
    positions, pitch = ball_positions(vsss_recording)
    assert pitch == VSSS_3V3 and len(positions) == sum(e.frames for e in read_recording(vsss_recording))
    heat = ball_heatmap(positions, pitch, (6, 4))
    assert heat.sum() == pytest.approx(1.0)
    # bins run along x first, -x to +x: the upper half of the bins holds the frames with the ball at x > 0
    assert heat[3:].sum() == pytest.approx(np.mean(positions[:, 0] > 0))
    assert heat[:, 2:].sum() == pytest.approx(np.mean(positions[:, 1] > 0))


def test_heatmap_errors(tmp_path, capsys):
    assert main(["heatmap", str(tmp_path / "nope.pt"), "--out", str(tmp_path / "x.png")]) == 2
    assert "nope.pt" in capsys.readouterr().err
    assert main(["heatmap", "random", "--out", str(tmp_path / "x.png")]) == 2
    assert "needs an environment" in capsys.readouterr().err
    assert main(["heatmap", "random", "--env", "vsss", "--out", str(tmp_path / "x.jpg")]) == 2
    assert ".png" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["heatmap", "random", "scripted", "random", "--env", "vsss"])


def test_record_episodes_for_the_leaderboard(tmp_path):
    path = record_episodes(
        "corner_kick", {}, reference_policy("scripted"), episodes=2, seed=5, path=tmp_path / "ck.rrd"
    )
    assert path == tmp_path / "ck.rrd" and path.is_file()
    episodes = read_recording(path)
    assert [e.name for e in episodes] == ["corner_kick episode 0 (seed 5)", "corner_kick episode 1 (seed 6)"]
    records = run_episodes("corner_kick", {}, reference_policy("scripted"), episodes=2, seed=5)
    assert [r.success for r in records] == [_outcome(path, e) == "goal" for e in episodes]  # the same set plays
    assert all(e.frames == round(e.duration / 0.02) + 1 for e in episodes)  # every cycle of them
    with pytest.raises(ValueError, match="episodes"):
        record_episodes("corner_kick", {}, reference_policy("random"), episodes=0, seed=0, path=tmp_path / "x.rrd")


def _outcome(path, episode):
    """The outcome a corner-kick recording's event log ends with."""
    from rerun.chunk import RrdReader

    reader = RrdReader(path)
    (store,) = [s for s in reader.recordings() if s.recording_id == episode.recording_id]
    texts = []
    for chunk in reader.stream(store=store):
        if chunk.entity_path == "/events":
            batch = chunk.to_record_batch()
            texts += [t[0] for t in batch.column(batch.schema.names.index("TextLog:text")).to_pylist()]
    ends = [t for t in texts if t.startswith("end")]
    return ends[-1].split("outcome ")[-1] if ends else None


@pytest.fixture(scope="module")
def checkpoint(tmp_path_factory):
    """A tiny SAC run on VSSS (as in test_baselines_checkpoint): its final checkpoint."""
    pytest.importorskip("torchrl")
    from soccerzoo.baselines.common.config import load_config
    from soccerzoo.baselines.train import train

    out = tmp_path_factory.mktemp("ckpt") / "run"
    config = load_config(
        env="vsss",
        algo="sac",
        overrides=["train.steps=64", "train.num_envs=2", "train.frames_per_batch=32", "train.init_random_frames=32",
                   "train.updates_per_batch=1", "train.eval_episodes=1", "train.eval_every=0",
                   "train.checkpoint_every=0", "network.hidden=[8, 8]", "sac.buffer_size=200", "sac.batch_size=8",
                   "train.seed=3"],
        env_args=["max_cycles=20"],
    )  # fmt: skip
    train(config, out, progress=False)
    return out / "checkpoints" / "final.pt"


def test_watch_and_heatmap_a_checkpoint(checkpoint, tmp_path, capsys):
    path = tmp_path / "trained.rrd"
    assert main(["watch", "--checkpoint", str(checkpoint), "--episodes", "1", "--save", str(path)]) == 0
    assert "sac on vsss" in capsys.readouterr().out
    (episode,) = read_recording(path)
    from soccerzoo.baselines.common.policy import load_policy

    policy, meta = load_policy(str(checkpoint))
    assert meta["env_args"]["max_cycles"] == 20  # the checkpoint's env args came with it
    (record,) = run_episodes("vsss", meta["env_args"], lambda env: policy, episodes=1, seed=1_000_000)
    assert episode.frames == record.length + 1 <= 21
    out = tmp_path / "cmp.png"
    assert main(["heatmap", str(checkpoint), "scripted", "--env", "vsss", "--env-arg", "max_cycles=20",
                 "--episodes", "1", "--out", str(out)]) == 0  # fmt: skip
    assert png_size(out)[0] > 600


@pytest.mark.filterwarnings("ignore:RRD file has no footer")  # a server's --save writes none
def test_watch_streams_to_a_viewer_at_an_address(tmp_path, capsys):
    """A headless rerun gRPC server stands in for the viewer; it saves what it receives."""
    import socket
    import time

    import rerun_cli

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    received = tmp_path / "received.rrd"
    binary = os.path.join(os.path.dirname(rerun_cli.__file__), "rerun")
    server = subprocess.Popen(
        [binary, "--serve-grpc", "--port", str(port), "--save", str(received)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        env={**os.environ, "RUST_LOG": "warn"},
    )
    records = run_episodes("vsss", {"max_cycles": 15}, reference_policy("scripted"), episodes=2, seed=1_000_000)
    expected = [r.length + 1 for r in records]
    try:
        deadline = time.monotonic() + 20
        while time.monotonic() < deadline:
            try:
                socket.create_connection(("127.0.0.1", port), timeout=0.2).close()
                break
            except OSError:
                time.sleep(0.1)
        url = f"rerun+http://127.0.0.1:{port}/proxy"
        assert main(["watch", "--env", "vsss", "--env-arg", "max_cycles=15", "--episodes", "2", "--connect", url]) == 0
        assert url in capsys.readouterr().out
        deadline, episodes = time.monotonic() + 20, []
        while time.monotonic() < deadline:  # the server writes what it receives as it comes
            try:
                episodes = read_recording(received)
            except (FileNotFoundError, ValueError):
                episodes = []
            if [e.frames for e in episodes] == expected:
                break
            time.sleep(0.2)
    finally:
        server.terminate()
        server.wait(timeout=20)
    assert [e.name for e in episodes] == ["vsss episode 0 (seed 1000000)", "vsss episode 1 (seed 1000001)"]
    assert [e.frames for e in episodes] == expected
