"""Recording episodes to rerun (soccerzoo.envs.recording): what a recording holds read back with
rerun's own loader, episodes unchanged by recording, clear errors for bad outputs, rerun left
unimported unless asked for, and rgb_array frames through Gymnasium's video tools."""

from __future__ import annotations

import os
import subprocess
import sys

import gymnasium
import numpy as np
import pytest

from soccerzoo.baselines.common.evaluation import random_policy, scripted_policy
from soccerzoo.envs import corner_kick_v0, full_match_v0, vsss_v0
from soccerzoo.envs.recording import (
    BatchedWorldRecorder,
    Recorder,
    RecordingConfig,
    RecordingWrapper,
    ball_positions,
    read_recording,
    record_env,
)

CYCLE = 0.02


def play(env, policy_factory, seeds):
    """Play one episode per seed; per episode the observations, rewards and steps."""
    policy = policy_factory(env)
    out = []
    for seed in seeds:
        obs, infos = env.reset(seed=seed)
        trace = {"obs": [np.concatenate([np.ravel(obs[a]) for a in sorted(obs)])], "rewards": [], "infos": infos}
        while env.agents:
            obs, rewards, _te, _tr, infos = env.step(policy(obs, infos))
            trace["obs"].append(np.concatenate([np.ravel(obs[a]) for a in sorted(obs)]))
            trace["rewards"].append([rewards[a] for a in sorted(rewards)])
        trace["infos"] = dict(env.details)  # the last step's details: outcomes, statistics
        out.append(trace)
    return out


def ball_track(path):
    """``[(times in ns, positions (n, 3))]`` of ``field/ball`` per episode, in recording order."""
    from rerun.chunk import RrdReader

    reader = RrdReader(path)
    tracks = []
    for store in reader.recordings():
        start, times, points = 0, [], []
        for chunk in reader.stream(store=store):
            if chunk.entity_path == "/__properties":
                row = chunk.to_record_batch().to_pylist()[0]
                start = row.get("RecordingInfo:start_time", [start])[0] or start
            if chunk.entity_path == "/field/ball" and not chunk.is_static:
                batch = chunk.to_record_batch()
                times.extend(batch.column(batch.schema.names.index("sim_time")).cast("int64").to_pylist())
                col = batch.column(batch.schema.names.index("Points3D:positions"))
                points.extend(p[0] for p in col.to_pylist())
        order = np.argsort(times, kind="stable")
        tracks.append((start, np.asarray(times)[order], np.asarray(points)[order]))
    return [(t, p) for _, t, p in sorted(tracks, key=lambda x: x[0])]


# -- read-back ---------------------------------------------------------------------------------
def test_vsss_episodes_read_back_with_their_entities_and_frames(tmp_path):
    path = tmp_path / "vsss.rrd"
    env = RecordingWrapper(vsss_v0.parallel_env(max_cycles=50), path)
    traces = play(env, scripted_policy, seeds=[3, 4])
    env.close()
    episodes = read_recording(path)
    assert len(episodes) == 2
    for i, (episode, trace) in enumerate(zip(episodes, traces)):
        steps = len(trace["rewards"])
        assert episode.name == f"vsss_v0 episode {i} (seed {3 + i})" and episode.env == "vsss_v0"
        assert episode.pitch == vsss_v0.parallel_env().config.pitch
        assert episode.frames == steps + 1  # the reset and every step
        assert episode.duration == pytest.approx(steps * 0.025)
        for team in ("blue", "yellow"):
            assert episode.rows[f"field/players/{team}"] == steps + 1
            assert episode.rows[f"field/players/{team}/heading"] == steps + 1
        assert {"field/pitch", "match/info", "field/players/blue"} <= episode.static
        for series in ("rewards/blue_0", "reward_terms/blue_0/move", "reward_terms/blue_0/ball_potential"):
            # a range, not a count: these series are logged only where their value changes (step lines), so a
            # series has at least its first value and at most one per step; missing or per-cycle logging fails
            assert 1 <= episode.rows[series] <= steps + 1
        assert episode.rows["field/ball_trail"] >= 1
    verify = subprocess.run([sys.executable, "-m", "rerun_cli", "rrd", "verify", str(path)], capture_output=True)
    assert verify.returncode == 0, verify.stderr[-2000:]
    from rerun.chunk import RrdReader

    (blueprint,) = RrdReader(path).blueprints()  # the default layout travels with the file
    assert blueprint.application_id == "soccerzoo"
    assert "field" in episodes[0].static  # its 3-D view's coordinates (z up)


def test_full_match_frames_events_and_the_teams_changing_ends(tmp_path):
    path = tmp_path / "match.rrd"
    env = RecordingWrapper(
        full_match_v0.parallel_env(half_time_s=2.0), RecordingConfig(path=path, match_frame_cycles=1)
    )
    (trace,) = play(env, scripted_policy, seeds=[0])
    env.close()
    (episode,) = read_recording(path)
    steps = len(trace["rewards"])
    assert episode.frames == steps + 1 and episode.duration == pytest.approx(steps * CYCLE)
    assert episode.rows["field/players/left"] == episode.rows["field/players/right"] == steps + 1
    assert {"markers/kick_off", "markers/half_time", "markers/game_over"} <= set(episode.rows)
    assert episode.rows["events"] >= 3 and episode.rows["match/status"] >= 3
    assert episode.rows["match/attack_direction"] == 2  # +1, then -1 at half time
    # the ball, turned back into the left team's attacking frame, is where the environment's own
    # heat-map samples put it: sample j (every 5 cycles, before cycle 5j runs) is the frame at 5j - 1
    positions, pitch = ball_positions(path)
    trace_env = trace["infos"]["left_0"]["match"]["ball_positions"]
    frames = np.arange(len(trace_env)) * 5 + 4
    assert frames[-1] < len(positions)
    np.testing.assert_allclose(positions[frames], trace_env, atol=1e-4)
    assert pitch == full_match_v0.parallel_env().config.pitch


def test_full_match_is_drawn_at_the_league_monitors_25_hz_by_default(tmp_path):
    path = tmp_path / "match.rrd"
    env = RecordingWrapper(full_match_v0.parallel_env(half_time_s=2.0), path)
    (trace,) = play(env, random_policy, seeds=[1])
    env.close()
    (episode,) = read_recording(path)
    cycles = len(trace["rewards"])
    expected = cycles // 2 + 1 + cycles % 2  # every other cycle, and the last one
    assert episode.frames == expected and episode.duration == pytest.approx(cycles * CYCLE)


def test_corner_kick_macro_is_recorded_cycle_by_cycle_in_the_world_frame(tmp_path):
    path = tmp_path / "corner.rrd"
    env = RecordingWrapper(corner_kick_v0.parallel_env(side=-1, goalkeeper=True, n_defenders=1), path)
    (trace,) = play(env, scripted_policy, seeds=[2])
    env.close()
    (episode,) = read_recording(path)
    assert len(trace["rewards"]) == 1  # the whole set play is one step...
    end = trace["infos"]["kicker"]["time"]
    assert episode.frames == round(end / CYCLE) + 1  # ...recorded every 20 ms cycle
    assert episode.rows["field/targets"] == 1 and episode.rows["field/players/defence"] == episode.frames
    assert episode.rows["markers/end"] == 1 and episode.rows["markers/kick"] >= 1
    ((times, balls),) = ball_track(path)
    assert times[0] == 0 and np.all(np.diff(times) == round(CYCLE * 1e9))
    # side -1: the corner is taken from y < 0 in the world (the canonical frame has it at y > 0)
    assert balls[0][1] == pytest.approx(-env.unwrapped.config.corner[1], abs=1e-5)
    assert balls[:, 2].max() == pytest.approx(trace["infos"]["kicker"]["ball"]["max_height"], abs=1e-5)


def test_corner_kick_ball_is_recorded_in_3d(tmp_path):
    path = tmp_path / "shot.rrd"
    env = RecordingWrapper(corner_kick_v0.parallel_env(side=1), path)
    (trace,) = play(env, scripted_policy, seeds=[5])  # a shot lifted 11 degrees
    env.close()
    ((_times, balls),) = ball_track(path)
    highest = trace["infos"]["kicker"]["ball"]["max_height"]
    assert highest > 2 * env.unwrapped.config.ball.radius  # the shot leaves the ground...
    assert balls[:, 2].max() == pytest.approx(highest, abs=1e-5)  # ...and the recording has its height


def test_set_play_selection_is_drawn_inside_its_long_steps(tmp_path):
    path = tmp_path / "setplay.rrd"
    env = RecordingWrapper(
        full_match_v0.parallel_env(control="setplay", selection="case_based", half_time_s=2.0),
        RecordingConfig(path=path, match_frame_cycles=1),
    )
    (trace,) = play(env, scripted_policy, seeds=[0])
    env.close()
    (episode,) = read_recording(path)
    cycles = round(episode.duration / CYCLE)
    assert cycles >= 200  # two halves of 2 s
    assert episode.frames == cycles + 1  # every cycle, also those run inside reset() and step()
    assert episode.frames > 10 * (len(trace["rewards"]) + 1)


def test_one_world_of_a_batched_env_is_recorded_episode_by_episode(tmp_path):
    torch = pytest.importorskip("torch")
    env = BatchedWorldRecorder(vsss_v0.batched_env(3, max_cycles=20), tmp_path / "world.rrd", world=2)
    env.reset(seed=0)
    for _ in range(45):
        env.step(torch.zeros(3, 1, 2))
    path = env.close()
    episodes = read_recording(path)
    # worlds restart in the step that ends them: 19 + 1 frames, twice, then the 5 steps of the third
    assert [e.frames for e in episodes] == [20, 20, 6]
    assert episodes[0].name == "vsss_v0 world 2 episode 0 (seed 0)"
    assert [e.rows["rewards/blue_0"] >= 1 for e in episodes] == [True] * 3


def test_row_logging_records_the_same_as_columns(tmp_path):
    paths = {}
    for columnar in (True, False):
        paths[columnar] = tmp_path / f"{columnar}.rrd"
        env = record_env(vsss_v0.parallel_env(max_cycles=40), paths[columnar], columnar=columnar)
        play(env, random_policy, seeds=[9])
        env.close()
    (a,), (b,) = read_recording(paths[True]), read_recording(paths[False])
    assert a.rows == b.rows and a.frames == b.frames == 41 and a.static == b.static
    (ta, pa), (tb, pb) = ball_track(paths[True])[0], ball_track(paths[False])[0]
    np.testing.assert_array_equal(ta, tb)
    np.testing.assert_array_equal(pa, pb)


# -- recording changes nothing -----------------------------------------------------------------
CASES = {
    "vsss": (lambda: vsss_v0.parallel_env(max_cycles=150), random_policy),
    "full_match": (lambda: full_match_v0.parallel_env(half_time_s=2.0), random_policy),
    "full_match_continuous": (
        lambda: full_match_v0.parallel_env(half_time_s=1.0, action_type="continuous", controlled="all"),
        random_policy,
    ),
    "setplay": (lambda: full_match_v0.parallel_env(control="setplay", half_time_s=2.0), random_policy),
    "corner_kick": (lambda: corner_kick_v0.parallel_env(goalkeeper=True, n_defenders=2), random_policy),
    "corner_kick_continuous": (lambda: corner_kick_v0.parallel_env(mode="continuous"), random_policy),
}


@pytest.mark.parametrize("case", list(CASES))
def test_recording_does_not_change_the_episodes(tmp_path, case):
    make, policy = CASES[case]
    plain = play(make(), policy, seeds=[11, 12])
    env = RecordingWrapper(make(), tmp_path / "r.rrd")
    recorded = play(env, policy, seeds=[11, 12])
    env.close()
    assert sum(len(t["rewards"]) for t in plain) >= 2
    for a, b in zip(plain, recorded):
        assert len(a["obs"]) == len(b["obs"])
        np.testing.assert_array_equal(np.stack(a["obs"]), np.stack(b["obs"]))
        np.testing.assert_array_equal(np.asarray(a["rewards"]), np.asarray(b["rewards"]))
    assert [e.frames > 1 for e in read_recording(tmp_path / "r.rrd")] == [True, True]


# -- damaged and special files ------------------------------------------------------------------
@pytest.fixture(scope="module")
def two_episodes(tmp_path_factory):
    """The bytes of a finished two-episode recording (its footer included)."""
    path = tmp_path_factory.mktemp("rrd") / "two.rrd"
    env = RecordingWrapper(vsss_v0.parallel_env(max_cycles=10), path)
    play(env, random_policy, seeds=[0, 1])
    env.close()
    return path.read_bytes()


@pytest.mark.parametrize(
    "cut",
    [16, 29, -32, -1],
    ids=["inside-the-first-message-header", "inside-the-first-message", "footer-gone", "inside-the-footer"],
)
def test_truncated_rrd_is_reported_damaged(two_episodes, tmp_path, cut):
    """16 bytes once read as a valid file with no episode; every cut is an error naming the file."""
    assert len(read_recording(_write(tmp_path / "whole.rrd", two_episodes))) == 2
    path = _write(tmp_path / "cut.rrd", two_episodes[:cut])
    with pytest.raises(ValueError, match=r"cut\.rrd.* is damaged: it was cut short"):
        read_recording(path)
    with pytest.raises(ValueError, match=r"cut\.rrd.* is damaged"):
        ball_positions(path)


def test_rrd_stream_without_a_recording_is_reported_empty(tmp_path):
    """A whole file with no recording in it (rerun lists none): refused, not "0 episodes"."""
    import rerun as rr

    path = tmp_path / "nothing.rrd"
    stream = rr.RecordingStream("soccerzoo-test", make_default=False, make_thread_default=False,
                                send_properties=False)  # fmt: skip
    stream.save(path)
    stream.disconnect()
    with pytest.raises(ValueError, match=r"nothing\.rrd.* holds no recording"):
        read_recording(path)


@pytest.mark.filterwarnings("ignore:RRD file has no footer")
def test_rrd_stream_without_a_footer_still_reads(tmp_path):
    """What a viewer's --save writes has no footer: it is complete where its last message ends."""
    import rerun as rr

    path = tmp_path / "stream.rrd"
    stream = rr.RecordingStream("soccerzoo-test", make_default=False, make_thread_default=False)
    stream.save(path, write_footer=False)
    stream.set_time("sim_time", duration=0.5)
    stream.log("field/ball", rr.Points3D([[0.1, 0.2, 0.0]]))
    stream.disconnect()
    (episode,) = read_recording(path)
    assert episode.frames == 1 and episode.duration == pytest.approx(0.5)


@pytest.mark.skipif(not os.path.exists("/dev/null"), reason="needs /dev/null")
def test_a_device_is_refused(tmp_path):
    with pytest.raises(ValueError, match=r"/dev/null.* is not a regular file \(a character device\)"):
        read_recording("/dev/null")


def test_a_folder_or_nothing_is_refused_naming_the_path(tmp_path):
    (tmp_path / "folder.rrd").mkdir()
    with pytest.raises(IsADirectoryError, match=r"folder\.rrd.* is a folder"):
        read_recording(tmp_path / "folder.rrd")
    with pytest.raises(FileNotFoundError, match=r"missing\.rrd"):
        read_recording(tmp_path / "missing.rrd")
    with pytest.raises(ValueError, match="not a usable path"):
        read_recording(str(tmp_path / "nul\x00.rrd"))


def _write(path, data):
    path.write_bytes(data)
    return path


# -- bad outputs -------------------------------------------------------------------------------
def test_bad_paths_name_the_path(tmp_path):
    with pytest.raises(ValueError, match=r"end in \.rrd.*notes\.txt"):
        RecordingConfig(path=tmp_path / "notes.txt")
    folder = tmp_path / "folder.rrd"
    folder.mkdir()
    with pytest.raises(ValueError, match="folder.rrd.*is a folder"):
        Recorder(path=folder)
    (tmp_path / "afile").write_text("x")
    with pytest.raises(NotADirectoryError, match="afile"):
        Recorder(path=tmp_path / "afile" / "sub" / "x.rrd")
    with pytest.raises(ValueError, match="somewhere to go"):
        RecordingConfig()
    with pytest.raises(ValueError, match="rerun viewer address.*localhost:9876"):
        RecordingConfig(connect="localhost:9876")
    with pytest.raises(ValueError, match="path"):
        RecordingConfig(path="")
    # a missing folder is made, as for the project's other outputs
    target = tmp_path / "new" / "deeper" / "x.rrd"
    env = RecordingWrapper(vsss_v0.parallel_env(max_cycles=5), target)
    play(env, random_policy, seeds=[0])
    env.close()
    assert target.is_file() and [p.name for p in target.parent.iterdir()] == ["x.rrd"]  # no parts left


@pytest.mark.skipif(not os.path.isdir("/sys"), reason="needs /sys")
def test_a_folder_nobody_may_write_gives_a_permission_error():
    # /sys refuses new files even to root (chmod alone does not stop root)
    with pytest.raises(PermissionError, match=r"/sys/soccerzoo-test\.rrd.*no permission to write in '/sys'"):
        Recorder(path="/sys/soccerzoo-test.rrd")


@pytest.mark.skipif(hasattr(os, "geteuid") and os.geteuid() == 0, reason="root writes into read-only folders")
def test_a_read_only_folder_gives_a_permission_error(tmp_path):
    folder = tmp_path / "ro"
    folder.mkdir()
    folder.chmod(0o500)
    try:
        with pytest.raises(PermissionError, match="ro"):
            Recorder(path=folder / "x.rrd")
    finally:
        folder.chmod(0o700)


def test_spawning_a_viewer_without_a_display_says_so(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    if not sys.platform.startswith("linux"):
        # macOS and Windows always have a display server, so no-display is only a Linux (headless) condition
        pytest.skip("the display check is Linux's")
    with pytest.raises(RuntimeError, match="no display"):
        Recorder(spawn=True)


def test_a_failed_recording_leaves_the_old_file_as_it_was(tmp_path):
    path = tmp_path / "keep.rrd"
    env = RecordingWrapper(vsss_v0.parallel_env(max_cycles=5), path)
    play(env, random_policy, seeds=[0])
    env.close()
    before = path.read_bytes()

    def broken(env):
        def act(obs, infos):
            raise KeyError("policy failure")

        return act

    from soccerzoo.benchmark.watch import record_episodes

    with pytest.raises(KeyError):
        record_episodes("vsss", {"max_cycles": 5}, broken, episodes=1, seed=0, path=path)
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["keep.rrd"]


# -- rerun only when asked ---------------------------------------------------------------------
def test_rerun_is_not_imported_unless_recording():
    code = (
        "import sys\n"
        "from soccerzoo.envs import full_match_v0, vsss_v0\n"
        "import soccerzoo.envs.recording, soccerzoo.benchmark.watch\n"
        "env = vsss_v0.parallel_env(render_mode='rgb_array')\n"
        "env.reset(seed=0)\n"
        "for _ in range(20): env.step({'blue_0': [1.0, 0.5]})\n"
        "env.render()\n"
        "m = full_match_v0.parallel_env(half_time_s=1.0)\n"
        "m.reset(seed=0)\n"
        "while m.agents: m.step({a: 0 for a in m.agents})\n"
        "bad = [n for n in sys.modules if n == 'rerun' or n.startswith(('rerun.', 'rerun_bindings'))]\n"
        "assert not bad, bad\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


# -- rgb_array frames and video tools ----------------------------------------------------------
def _decode(path):
    """``(number of frames, (width, height), first frame)`` of a video, decoded by ffmpeg."""
    import imageio_ffmpeg

    reader = imageio_ffmpeg.read_frames(str(path))
    meta = next(reader)
    width, height = meta["size"]
    first = np.frombuffer(next(reader), dtype=np.uint8).reshape(height, width, 3)
    return 1 + sum(1 for _ in reader), (width, height), first


@pytest.mark.parametrize("name", ["vsss", "full_match", "corner_kick"])
def test_rgb_array_frames_make_a_video_with_gymnasiums_save_video(tmp_path, name):
    from gymnasium.utils.save_video import save_video

    make = {
        "vsss": lambda: vsss_v0.parallel_env(render_mode="rgb_array", max_cycles=12),
        "full_match": lambda: full_match_v0.parallel_env(render_mode="rgb_array", half_time_s=1.0),
        "corner_kick": lambda: corner_kick_v0.parallel_env(render_mode="rgb_array", mode="continuous", max_time=0.2),
    }[name]
    env = make()
    policy = random_policy(env)
    obs, infos = env.reset(seed=0)
    frames = [env.render()]
    while env.agents and len(frames) < 12:
        obs, *_rest, infos = env.step(policy(obs, infos))
        frames.append(env.render())
    env.close()
    fps = env.metadata["render_fps"]
    save_video(frames, str(tmp_path), fps=fps, episode_trigger=lambda i: True, name_prefix=name)
    video = tmp_path / f"{name}-episode-0.mp4"
    assert video.stat().st_size > 1000
    count, (width, height), first = _decode(video)
    assert (height, width) == frames[0].shape[:2]
    # moviepy may leave out the last frame (its clip duration, n / fps, is rounded)
    assert len(frames) - 1 <= count <= len(frames)
    assert np.abs(first.astype(int) - frames[0].astype(int)).mean() < 8  # the field, through a lossy codec


def test_gymnasiums_record_video_wrapper_films_a_soccerzoo_env(tmp_path):
    env = gymnasium.make("soccerzoo/VSSSAttacker-v0", render_mode="rgb_array", max_cycles=10)
    folder = tmp_path / "videos"
    env = gymnasium.wrappers.RecordVideo(env, str(folder), episode_trigger=lambda i: True, disable_logger=True)
    env.reset(seed=0)
    shape = env.render().shape[:2]
    done = False
    while not done:
        _obs, _r, terminated, truncated, _info = env.step(env.action_space.sample())
        done = terminated or truncated
    env.close()
    (video,) = folder.glob("*.mp4")
    count, (width, height), _first = _decode(video)
    assert 10 <= count <= 11  # the reset and ten steps (moviepy may leave out the last)
    assert (height, width) == shape and video.stat().st_size > 1000
