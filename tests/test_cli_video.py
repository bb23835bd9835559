"""``soccerzoo watch --video FILE.mp4``: an MP4 of the environment's rgb_array frames."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("torch")
imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")

from soccerzoo.benchmark.watch import record_episodes  # noqa: E402
from soccerzoo.cli import main  # noqa: E402
from soccerzoo.envs.recording.video import VideoWriter  # noqa: E402


def read_video(path):
    frames = imageio_ffmpeg.read_frames(str(path))
    meta = next(frames)
    return meta, [np.frombuffer(f, np.uint8) for f in frames]


def test_watch_writes_a_video_of_a_short_vsss_episode(tmp_path, capsys):
    video = tmp_path / "out.mp4"
    argv = ["watch", "--env", "vsss", "--env-arg", "max_cycles=20", "--video", str(video), "--no-progress"]
    assert main(argv) == 0  # no viewer, no rerun recording: the video alone
    assert f"{video} (" in capsys.readouterr().out
    assert video.stat().st_size > 1000
    meta, frames = read_video(video)
    assert len(frames) == 21  # the reset's frame and one per step
    assert meta["fps"] == 40.0  # vsss's render_fps
    width, height = meta["size"]
    assert frames[0].size == width * height * 3
    assert np.ptp(frames[0]) > 50  # a picture, not a blank
    assert [p.name for p in tmp_path.iterdir()] == ["out.mp4"]  # no part file left


def test_watch_writes_a_video_and_a_recording_at_once(tmp_path, capsys):
    pytest.importorskip("rerun")
    video, rrd = tmp_path / "v.mp4", tmp_path / "r.rrd"
    argv = ["watch", "--env", "vsss", "--env-arg", "max_cycles=10", "--video", str(video), "--save", str(rrd),
            "--episodes", "2", "--no-progress"]  # fmt: skip
    assert main(argv) == 0
    assert rrd.stat().st_size > 0
    assert len(read_video(video)[1]) == 2 * 11


@pytest.mark.parametrize("name, message", [("out.avi", "must be an .mp4"), ("nope/out.mp4", "does not exist")])
def test_a_bad_video_path_is_refused_before_anything_runs(tmp_path, capsys, name, message):
    argv = ["watch", "--env", "vsss", "--env-arg", "max_cycles=10", "--video", str(tmp_path / name)]
    assert main(argv) == 2
    assert message in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_a_failed_episode_leaves_an_older_video_alone(tmp_path):
    video = tmp_path / "old.mp4"
    video.write_bytes(b"old video")

    def make_policy(env):
        steps = []

        def act(obs, infos):
            steps.append(1)
            if len(steps) > 3:
                raise RuntimeError("policy broke")
            return {a: env.action_space(a).sample() for a in obs}

        return act

    with pytest.raises(RuntimeError, match="policy broke"):
        record_episodes("vsss", {"max_cycles": 20}, make_policy, episodes=1, seed=0, path=None, video=video)
    assert video.read_bytes() == b"old video"
    assert [p.name for p in tmp_path.iterdir()] == ["old.mp4"]


def test_odd_frames_are_padded_and_sizes_must_agree(tmp_path):
    writer = VideoWriter(tmp_path / "odd.mp4", fps=10)
    writer.append(np.full((5, 7, 3), 200, np.uint8))
    with pytest.raises(ValueError, match="must all be"):
        writer.append(np.zeros((6, 7, 3), np.uint8))
    writer.append(np.full((5, 7, 3), 100, np.uint8))
    writer.close()
    meta, frames = read_video(tmp_path / "odd.mp4")
    assert tuple(meta["size"]) == (8, 6) and len(frames) == 2
    with pytest.raises(ValueError, match="no frames"):
        VideoWriter(tmp_path / "empty.mp4", fps=10).close()
