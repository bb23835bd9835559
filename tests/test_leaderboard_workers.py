"""Leaderboard processes: pool workers die with their leaderboard, and a run or an output folder is
locked by the process working in it, so that a second leaderboard is refused instead of working
in the same folders."""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from soccerzoo.leaderboards.locks import FolderLockedError, folder_lock
from soccerzoo.leaderboards.runner import RunSpec, execute, output_lock

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc; workers die by prctl")

REPO = Path(__file__).resolve().parents[1]


# -- processes, from /proc --------------------------------------------------------------------------------------------
def _stat(pid: int) -> list[str] | None:
    """The fields of /proc/PID/stat after the command name (state, ppid, ...), or None if it is gone."""
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    return text.rsplit(")", 1)[1].split()


def _alive(pid: int) -> bool:
    fields = _stat(pid)
    return fields is not None and fields[0] not in ("Z", "X")  # a zombie has finished: nobody reaps it here


def _descendants(pid: int) -> set[int]:
    parents = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit() and (fields := _stat(int(entry))) is not None:
            parents[int(entry)] = int(fields[1])
    found, frontier = set(), {pid}
    while frontier:
        frontier = {child for child, parent in parents.items() if parent in frontier} - found
        found |= frontier
    return found


def _wait_until(condition, timeout_s: float, what: str):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if value := condition():
            return value
        time.sleep(0.1)
    raise AssertionError(f"timed out after {timeout_s} s waiting for {what}")


def _python(code: str, log: Path) -> subprocess.Popen:
    """``python -c code`` in its own session (process group), so that cleanup can kill all of it."""
    return subprocess.Popen([sys.executable, "-c", code], cwd=REPO, start_new_session=True, stdout=log.open("wb"),
                            stderr=subprocess.STDOUT, env={**os.environ, "PYTHONUNBUFFERED": "1"})  # fmt: skip


@contextlib.contextmanager
def _killed_at_the_end(process: subprocess.Popen):
    try:
        yield process
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(process.pid, signal.SIGKILL)  # whatever survived a failing test
        process.wait()


def _kill_and_check_everything_below_dies(leader: subprocess.Popen, below: set[int]) -> None:
    os.kill(leader.pid, signal.SIGKILL)
    leader.wait()
    _wait_until(lambda: not any(_alive(pid) for pid in below), 5.0, f"the processes {sorted(below)} to die")


# -- workers die with their leaderboard -----------------------------------------------------------------------------
def test_pool_workers_die_with_the_process_that_started_them(tmp_path):
    """The leaderboard's own pool (runner._worker_pool): kill -9 its process while both workers are busy."""
    code = (
        "import os, time\n"
        "from soccerzoo.leaderboards.runner import _worker_pool\n"
        "pool = _worker_pool(2)\n"
        "print(pool.submit(os.getpid).result(), flush=True)\n"  # one worker past its initializer
        "jobs = [pool.submit(time.sleep, 120) for _ in range(2)]\n"
        "time.sleep(120)\n"
    )
    log = tmp_path / "log.txt"
    with _killed_at_the_end(_python(code, log)) as leader:
        first = int(_wait_until(lambda: log.read_text().strip(), 60.0, f"a worker's pid ({log})"))

        def started() -> set[int] | None:
            below = _descendants(leader.pid)
            return below if len(below) >= 3 else None

        workers = _wait_until(started, 30.0, "two workers and the resource tracker")
        assert first in workers
        _kill_and_check_everything_below_dies(leader, workers)


@pytest.mark.slow  # about 40 s on a busy 2-core machine; the test above is its fast variant
def test_killed_leaderboard_leaves_no_worker_running_and_writes_no_more_results(tmp_path):
    """``soccerzoo leaderboard --workers 2`` killed with -9 during its baselines' runs (a few seconds each)."""
    out = tmp_path / "board"
    code = (
        "import sys\n"
        "from soccerzoo.cli import main\n"
        f"sys.exit(main(['leaderboard', '--suite', 'smoke', '--tracks', 'vsss/attacker-hard', '--algos', 'sac', "
        f"'td3', '--workers', '2', '--no-progress', '--out', {str(out)!r}]))\n"
    )

    def training() -> list[Path]:  # a baseline's lock, held (the file exists only while its run holds it)
        return [p for p in (out / "locks").glob("*.lock") if "-sac-" in p.name or "-td3-" in p.name]

    with _killed_at_the_end(_python(code, tmp_path / "log.txt")) as leader:
        locks = _wait_until(training, 120.0, "a baseline run to start")
        below = _descendants(leader.pid)
        holders = {int(text) for p in locks if (text := p.read_text().strip()).isdigit()}
        assert len(below) >= 2 and holders <= below  # the runs are held by the workers
        _kill_and_check_everything_below_dies(leader, below)
        results = sorted((out / "results").rglob("*.json"))
        time.sleep(2.0)
        assert sorted((out / "results").rglob("*.json")) == results  # nothing written after the kill


# -- locks ----------------------------------------------------------------------------------------------------------
def test_second_leaderboard_on_a_locked_output_folder_is_refused_naming_folder_and_pid(tmp_path, capsys):
    from soccerzoo.cli import main

    out = tmp_path / "board"
    args = ["leaderboard", "--suite", "smoke", "--tracks", "corner_kick/macro", "--out", str(out), "--no-progress"]
    with output_lock(out):  # as a leaderboard working in the folder holds it
        assert main(args) == 2
    err = capsys.readouterr().err
    assert f"{out} is in use by another soccerzoo leaderboard (pid {os.getpid()}" in err
    assert not (out / "results").exists()  # it did nothing


def test_a_run_locked_by_another_process_fails_without_writing(tmp_path):
    spec = RunSpec("smoke", "corner_kick/macro", "td3", 0, str(tmp_path))
    with folder_lock(spec.lock_file, spec.run_dir, "a test"):
        status = execute(spec)
    assert status["status"] == "failed"
    assert f"{spec.run_dir} is in use by another run of {spec.label} (pid {os.getpid()}" in status["error"]
    assert not spec.result_file.exists() and not spec.run_dir.exists()


def test_a_lock_dies_with_its_holder(tmp_path):
    lock = tmp_path / "x.lock"
    code = (
        "import time\n"
        "from soccerzoo.leaderboards.locks import folder_lock\n"
        f"with folder_lock({str(lock)!r}, 'the folder', 'a holder'):\n"
        "    print('held', flush=True)\n"
        "    time.sleep(120)\n"
    )
    log = tmp_path / "log.txt"
    with _killed_at_the_end(_python(code, log)) as holder:
        _wait_until(lambda: "held" in log.read_text(), 30.0, "the lock to be taken")
        refused = rf"the folder is in use by a holder \(pid {holder.pid};"
        with pytest.raises(FolderLockedError, match=refused), folder_lock(lock, "the folder", "a holder"):
            pass
        os.kill(holder.pid, signal.SIGKILL)
        holder.wait()
    with folder_lock(lock, "the folder", "a holder"):  # free again, although its file was left behind
        assert lock.read_text() == f"{os.getpid()}\n"
    assert not lock.exists()  # removed on release
