"""Leaderboard files from outside: a result is ranked only under its suite's protocol, and the
validator refuses hostile files (names, numbers, nesting, seeds, sizes) with a message; what
reaches the markdown tables is escaped."""

from __future__ import annotations

import copy
import json
import math
import os
import re
from pathlib import Path
from typing import Any

import pytest
from test_leaderboard_tables import make_result

from soccerzoo.cli import main
from soccerzoo.leaderboards.results import (
    MAX_DEPTH,
    MAX_FILE_BYTES,
    ResultError,
    load_result,
    load_results,
    result_path,
    validate_result,
    write_result,
)
from soccerzoo.leaderboards.tables import md_text, write_tables

TRACK = "corner_kick/macro"  # the smoke suite plays it unchanged: {"mode": "macro"}, 2 episodes


def _with_returns(data: dict[str, Any], returns: list[float]) -> dict[str, Any]:
    """``data`` with these episode returns and the metrics and episode count that go with them."""
    data = copy.deepcopy(data)
    mean = sum(returns) / len(returns)
    std = math.sqrt(sum((r - mean) ** 2 for r in returns) / len(returns))
    data["episode_returns"] = returns
    data["protocol"]["episodes"] = len(returns)
    data["metrics"].update(episodes=len(returns), return_mean=mean, return_std=std, score=mean)
    return data


def _gamed(method: str = "my-method") -> dict[str, Any]:
    """The submission from the fuzzing report: its own reward weights and 1 episode, scoring 5,000."""
    data = _with_returns(make_result(TRACK, method, score=0.0), [5000.0])
    data["protocol"]["env_args"]["reward_weights"] = {"goal": 1000}
    return data


def _board(tmp_path: Path) -> Path:
    """An output folder with the smoke suite's references on TRACK (scripted above random)."""
    out = tmp_path / "board"
    for method, score in (("random", -1.0), ("scripted", 2.0)):
        write_result(result_path(out, TRACK, method, 0), make_result(TRACK, method, score=score))
    return out


def _file(tmp_path: Path, data: Any, name: str = "sub.json") -> Path:
    path = tmp_path / name
    path.write_text(data if isinstance(data, str) else json.dumps(data))
    return path


# -- gaming the ranking ---------------------------------------------------------------------------------------------
def test_add_refuses_a_submission_with_its_own_env_args_and_episodes(tmp_path, capsys):
    out = _board(tmp_path)
    assert main(["leaderboard", "add", str(_file(tmp_path, _gamed())), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "protocol.env_args.reward_weights = {'goal': 1000} is not part of the protocol" in err
    assert "protocol.episodes is 1, the protocol's 2" in err
    assert not (out / "results" / "corner_kick-macro" / "my-method").exists()


def test_add_refuses_another_suite_s_protocol_and_names_that_suite(tmp_path, capsys):
    out = _board(tmp_path)
    standard = make_result(TRACK, "my-method", score=9.0)
    standard = _with_returns(standard, [8.0, 10.0] * 50)  # the standard suite's 100 corner kicks
    path = _file(tmp_path, standard)
    assert main(["leaderboard", "add", str(path), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "not the smoke suite's protocol" in err and "protocol.episodes is 100, the protocol's 2" in err
    assert "add it with --suite standard" in err
    assert main(["leaderboard", "add", str(path), "--suite", "standard", "--out", str(out)]) == 0


def test_tables_list_a_result_of_another_protocol_apart_and_do_not_rank_it(tmp_path):
    results = [make_result(TRACK, "random", score=-1.0), make_result(TRACK, "scripted", score=2.0)]
    results.append(_with_returns(make_result(TRACK, "my-method"), [4999.0, 5001.0] * 50))  # standard's protocol
    write_tables(results, tmp_path, suite_name="smoke")
    readme, page = (tmp_path / "README.md").read_text(), (tmp_path / "corner_kick" / "macro.md").read_text()
    assert "| `corner_kick/macro` | scripted |" in readme  # the best of the ranked methods
    assert "1 result not ranked" in readme
    for text in (readme, page):
        rows = [line for line in text.split("## Not ranked")[1].splitlines() if line.startswith("| `")]
        why = "protocol.episodes is 100, the protocol's 2"
        assert rows == [f"| `corner_kick/macro` | my-method | external | 0 | {why} |"]
    methods = page.split("## Methods")[1].split("## Not ranked")[0]
    assert "my-method" not in methods
    with pytest.raises(ValueError, match="no result of the 1 given follows the smoke suite's protocol"):
        write_tables(results[2:], tmp_path / "none", suite_name="smoke")


def test_tables_refuse_a_hand_edited_result_file_in_the_results_folder(tmp_path, capsys):
    out = _board(tmp_path)
    scripted = result_path(out, TRACK, "scripted", 0)
    original = scripted.read_bytes()
    for path, data in ((scripted, _gamed("scripted")), (result_path(out, TRACK, "my-method", 0), _gamed())):
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(data))  # by hand, past `leaderboard add`
        assert main(["leaderboard", "tables", "--suite", "smoke", "--out", str(out)]) == 2
        err = capsys.readouterr().err
        assert str(path) in err and "protocol.env_args.reward_weights = {'goal': 1000} is not part of" in err
        assert not (out / "README.md").exists()
        scripted.write_bytes(original)


# -- hostile files --------------------------------------------------------------------------------------------------
def test_method_names_must_match_over_the_whole_string(tmp_path, capsys):
    good = make_result(TRACK, "my-method")
    for name in ("abc\n", "abc\nx", "../up", "a" * 65, ""):
        with pytest.raises(ResultError, match="method"):
            validate_result({**good, "method": name})
    out = _board(tmp_path)
    assert main(["leaderboard", "add", str(_file(tmp_path, {**good, "method": "abc\n"})), "--out", str(out)]) == 2
    assert "is not a method name" in capsys.readouterr().err
    assert sorted(p.name for p in (out / "results" / "corner_kick-macro").iterdir()) == ["random", "scripted"]


def test_metric_names_must_match_over_the_whole_string():
    good = make_result(TRACK, "my-method")
    bad = copy.deepcopy(good)
    bad["metrics"]["return_kicker_mean\n"] = 1.0
    with pytest.raises(ResultError, match=r"metrics: 'return_kicker_mean\\n' is not a metric name"):
        validate_result(bad)


@pytest.mark.parametrize("number", ["1e400", "-1e400", "1E309"])
def test_numbers_that_overflow_a_float_are_refused(tmp_path, number):
    text = json.dumps(make_result(TRACK, "my-method")).replace('"wall_time_s": 10.0', f'"wall_time_s": {number}')
    assert number in text
    with pytest.raises(ResultError, match=f"the number '{number}' is too large for a float"):
        load_result(_file(tmp_path, text))


def test_non_finite_numbers_in_memory_are_refused_anywhere():
    for where in ("config", "hardware", "versions"):
        bad = make_result(TRACK, "my-method")
        bad[where] = {"x": [1.0, float("inf")]}
        with pytest.raises(ResultError, match=rf"{where}\.x\[1\]: must be a finite number, got inf"):
            validate_result(bad)


def test_deeply_nested_values_are_refused_with_a_message(tmp_path):
    good = make_result(TRACK, "my-method")
    deep_file = json.dumps({**good, "config": "HOLE"}).replace('"HOLE"', "[" * 100_000 + "]" * 100_000)
    with pytest.raises(ResultError, match="nested too deeply"):
        load_result(_file(tmp_path, deep_file))
    nested: Any = 0
    for _ in range(MAX_DEPTH):
        nested = [nested]
    with pytest.raises(ResultError, match=f"config(\\[0\\])+: nested deeper than {MAX_DEPTH} levels"):
        load_result(_file(tmp_path, {**good, "config": nested}))
    very: Any = 0
    for _ in range(100_000):  # in memory, deeper than the interpreter could recurse
        very = {"a": very}
    with pytest.raises(ResultError, match=f"nested deeper than {MAX_DEPTH} levels"):
        validate_result({**good, "config": very})


@pytest.mark.parametrize("seed", [10**300, 2**63, -1])
def test_a_seed_out_of_range_is_refused_with_a_clear_message(tmp_path, capsys, seed):
    data = {**make_result(TRACK, "my-method"), "seed": seed}
    path = _file(tmp_path, data)
    with pytest.raises(ResultError, match=r"seed: .*(64-bit integer range|within 0\.\.9223372036854775807)"):
        load_result(path)
    out = _board(tmp_path)
    assert main(["leaderboard", "add", str(path), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "seed" in err and "File name too long" not in err and len(err) < 600


def test_files_too_large_or_not_regular_are_refused_without_reading_them(tmp_path):
    big = tmp_path / "big.json"
    big.write_text(" " * (MAX_FILE_BYTES + 1))
    with pytest.raises(ResultError, match=f"larger than {MAX_FILE_BYTES} bytes"):
        load_result(big)
    fifo = tmp_path / "fifo.json"
    os.mkfifo(fifo)  # nothing writes to it: reading would wait for ever
    with pytest.raises(ResultError, match="not a regular file"):
        load_result(fifo)


@pytest.mark.parametrize(
    "args, message",
    [
        (["--seeds", str(10**9)], r"seeds must be within 1\.\.1000"),
        (["--workers", str(10**6)], r"--workers must be within 1\.\.1024"),
        (["record", TRACK, "scripted", "--seed", str(10**300)], r"--seed must be within 0\.\.9223372036854775807"),
        (["record", TRACK, "scripted", "--episodes", str(10**9)], r"--episodes must be within 1\.\.1000"),
    ],
)
def test_command_line_counts_are_bounded(tmp_path, capsys, args, message):
    with pytest.raises(SystemExit):
        main(["leaderboard", *args, "--out", str(tmp_path / "board")])
    err = capsys.readouterr().err
    assert re.search(message, err) and len(err) < 1000
    assert not (tmp_path / "board").exists()


def test_a_malformed_leaderboard_summary_is_ignored_with_a_message(tmp_path, capsys):
    out = _board(tmp_path)
    for summary in ("[1]", '{"suite": "smoke", "done": 1, "runs": 1, "wall_time_s": 1e400}',
                    '{"suite": "smoke", "done": 1, "runs": 1, "wall_time_s": "10", "hardware": {}}'):  # fmt: skip
        (out / "leaderboard.json").write_text(summary)
        assert main(["leaderboard", "tables", "--suite", "smoke", "--out", str(out)]) == 0
        assert f"ignored: {out / 'leaderboard.json'}" in capsys.readouterr().err
        assert "Wall time of the suite" not in (out / "README.md").read_text()


def test_a_result_file_away_from_its_place_is_refused(tmp_path):
    out = _board(tmp_path)
    copied = out / "results" / "corner_kick-macro" / "scripted" / "seed00.json"
    copied.write_bytes(result_path(out, TRACK, "scripted", 0).read_bytes())
    with pytest.raises(ResultError, match="seed00.json: holds corner_kick/macro / scripted / seed 0, whose file is"):
        load_results(out)


# -- markdown -------------------------------------------------------------------------------------------------------
def test_markdown_escapes_what_would_break_a_row_or_add_markup():
    assert md_text("a|b") == "a\\|b"
    assert md_text("x\ny\r\tz\x00") == "x\\\\ny\\\\r\\\\tz\\\\x00"  # visible, one line
    assert md_text("`code` <img src=x> & [link](http://x) *b* _i_ \\") == (
        "\\`code\\` &lt;img src=x&gt; &amp; \\[link\\](http://x) \\*b\\* \\_i\\_ \\\\"
    )
    assert md_text("sac") == "sac" and md_text("my-method.v2+x") == "my-method.v2+x"


def test_strings_from_files_cannot_break_the_tables(tmp_path):
    results = [make_result(TRACK, "random", score=-1.0), make_result(TRACK, "scripted", score=2.0)]
    results.append(make_result(TRACK, "my_method", score=1.0))  # "_" is markup: escaped, not italics
    write_tables(results, tmp_path, suite_name="smoke", hardware="cpu | x\n\n# <script>alert(1)</script>")
    readme = (tmp_path / "README.md").read_text()
    line = next(row for row in readme.splitlines() if row.startswith("Hardware:"))
    assert line == "Hardware: cpu \\| x\\\\n\\\\n# &lt;script&gt;alert(1)&lt;/script&gt;."
    assert "<script>" not in readme
    page = (tmp_path / "corner_kick" / "macro.md").read_text()
    header, _, *rows = [row for row in page.split("## Methods")[1].splitlines() if row.startswith("|")]
    assert "| my\\_method | external |" in page
    assert all(len(re.split(r"(?<!\\)\|", row)) == len(header.split("|")) for row in rows)  # no cell split
