"""The documentation site builds with ``mkdocs build --strict`` (warnings are errors), as CI builds it.

One build (a module fixture, a few seconds) into a temporary folder; the checks read its HTML:
each environment page opens with its module docstring's standard table and shows a picture the
environment rendered, the CLI page has every subcommand's ``--help`` and the performance page
the committed benchmark numbers.
"""

from __future__ import annotations

import ast
import html
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

pytest.importorskip("mkdocs", reason="the docs extra: pip install -e '.[docs]'")
pytest.importorskip("material", reason="the docs extra: pip install -e '.[docs]'")

# page (site path) -> the module whose docstring it is, the picture it shows
ENV_PAGES = {
    "environments/vsss_v0/index.html": ("envs/vsss/vsss.py", "images/vsss_v0.gif"),
    "environments/corner_kick_v0/index.html": ("envs/corner_kick/corner_kick.py", "images/corner_kick_v0.gif"),
    "environments/full_match_v0/index.html": ("envs/full_match/full_match.py", "images/full_match_v0.png"),
    "environments/full_match_v0_setplay/index.html": ("envs/full_match/selection.py",
                                                      "images/full_match_v0_setplay.png"),
    "environments/gymnasium/index.html": ("envs/gymnasium_envs.py", "images/gymnasium_vsss_attacker.png"),
}  # fmt: skip


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("site")
    done = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(out), "--config-file",
         str(ROOT / "mkdocs.yml")],
        cwd=ROOT, capture_output=True, text=True, timeout=300,
        env={**os.environ, "NO_MKDOCS_2_WARNING": "1"},  # mkdocs-material's banner about its successor
    )  # fmt: skip
    assert done.returncode == 0, f"mkdocs build --strict failed:\n{done.stdout}\n{done.stderr}"
    return out


def _text(page: str) -> str:
    """A page's HTML with tags' attributes kept, entities decoded and runs of whitespace as one space."""
    return re.sub(r"\s+", " ", html.unescape(page))


def _first_table_row(source: str) -> list[str]:
    """The cells of the first Markdown table row of a module's docstring, as text (backticks dropped)."""
    doc = ast.get_docstring(ast.parse((ROOT / source).read_text(encoding="utf-8")))
    row = next(line for line in doc.splitlines() if line.lstrip().startswith("|"))
    return [cell.strip().replace("`", "") for cell in row.strip().strip("|").split("|")]


def _strip_tags(fragment: str) -> str:
    return re.sub(r"<[^>]+>", "", fragment)


@pytest.mark.parametrize("page", sorted(ENV_PAGES))
def test_environment_page_opens_with_its_standard_table_and_a_rendered_picture(site, page):
    source, picture = ENV_PAGES[page]
    text = _text((site / page).read_text(encoding="utf-8"))
    rows = [_strip_tags(r) for r in re.findall(r"<tr>(.*?)</tr>", text)]
    cells = _first_table_row(source)
    assert rows, f"{page} has no table"
    assert all(cell in rows[0] for cell in cells), f"{page}: first table row {rows[0]!r} lacks {cells}"
    # the picture follows the standard table, and it was rendered into docs/images and shipped
    images = re.findall(r"<img [^>]*src=\"([^\"]+)\"", text)
    assert any(src.endswith(picture) for src in images), (page, images)
    assert text.index("</table>") < text.index(f'{Path(picture).name}"')
    assert (site / picture).is_file() and (ROOT / "docs" / picture).stat().st_size > 1000


def test_cli_page_has_every_subcommands_help(site):
    from soccerzoo.cli import build_parser

    text = _text((site / "cli/index.html").read_text(encoding="utf-8"))
    parser = build_parser()
    (commands,) = [a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction"]
    for name, sub in commands.choices.items():
        assert f"$ soccerzoo {name} --help" in text, name
        assert f"usage: soccerzoo {name}" in text, name
        for action in sub._actions:  # every option of the subcommand is on the page
            for option in action.option_strings:
                assert option in text, (name, option)


def test_performance_page_renders_the_committed_benchmark_output(site):
    text = _text((site / "performance/index.html").read_text(encoding="utf-8"))
    files = sorted((ROOT / "benchmark" / "results").glob("throughput_*.json"))
    assert files, "no committed benchmark output in benchmark/results/"
    for file in files:
        data = json.loads(file.read_text(encoding="utf-8"))
        assert data["commit"] in text and data["date"] in text and data["machine"]["cpu"] in text
        for row in data["results"]:
            assert row["name"].strip() in text, row["name"]


def test_performance_page_renders_the_committed_training_benchmark(site):
    text = _text((site / "performance/index.html").read_text(encoding="utf-8"))
    files = sorted((ROOT / "benchmark" / "results").glob("training*.json"))
    assert [f.name for f in files][:1] == ["training.json"]
    for file in files:
        data = json.loads(file.read_text(encoding="utf-8"))
        assert data["commit"] in text and data["date"] in text and data["command"] in text, file.name
        for row in data["results"]:
            assert row["name"] in text and row["what"] in text, (file.name, row["name"])
        for key in data["scaling"]:
            assert key in text, (file.name, key)


def test_full_match_page_renders_the_committed_levels_table(site):
    page = _text((site / "environments/full_match_v0/index.html").read_text(encoding="utf-8"))
    cells = re.sub(r"\s+", " ", re.sub(r"<[^>]+>", " ", page))  # the tables' cells as words
    data = json.loads((ROOT / "benchmark" / "results" / "full_match_levels.json").read_text(encoding="utf-8"))
    assert data["commit"] in page and data["date"] in page and "ITAndroids" in page
    for row in data["results"]:
        assert f" {row['opponent']} {row['wins']} {row['draws']} {row['losses']} {row['goals_scored']:.2f} " in cells


def test_vsss_page_renders_the_committed_curriculum_calibration(site):
    page = _text((site / "environments/vsss_v0/index.html").read_text(encoding="utf-8"))
    cells = re.sub(r"\s+", " ", re.sub(r"<[^>]+>", " ", page))
    data = json.loads((ROOT / "benchmark" / "results" / "vsss_curriculum.json").read_text(encoding="utf-8"))
    assert data["commit"] in page
    for row in data["levels"]:
        assert f" {row['policy']} {row['difficulty']:g} {row['episodes']} {row['scored']:.1%} " in cells, row
    for climb in data["climbs"]:
        assert f" {climb['policy']} {climb['episodes']} ({climb['worlds']}) {climb['final_difficulty']:g} " in cells


def test_leaderboard_and_baselines_pages_carry_the_committed_readmes(site):
    board = _text((site / "leaderboard/index.html").read_text(encoding="utf-8"))
    assert "SoccerZoo leaderboard" in board and "vsss/attacker" in board
    assert (site / "leaderboard/vsss/attacker/index.html").is_file()  # the tables' own links work
    baselines = _text((site / "baselines/index.html").read_text(encoding="utf-8"))
    for module in ("dqn.py", "ddpg.py", "td3.py", "sac.py", "ppo.py"):
        assert module in baselines


def test_the_pictures_are_small():
    images = list((ROOT / "docs" / "images").iterdir())
    assert images and sum(p.stat().st_size for p in images) < 400_000
