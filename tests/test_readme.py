"""Every Python code block of the README (and of the documentation's home page) runs as written,
each on its own in a fresh interpreter (a block may not lean on the one before it). The
Quickstart's shell commands are what CI runs."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
BLOCKS = re.findall(r"^```python\n(.*?)^```", README.read_text(), flags=re.S | re.M)
# the documentation site's own first steps (the environment pages are docstrings)
DOCS_BLOCKS = re.findall(r"^```python\n(.*?)^```", (ROOT / "docs" / "index.md").read_text(), flags=re.S | re.M)


def test_the_readme_has_python_blocks():
    assert len(BLOCKS) >= 5  # environments, corner kick, full match, set plays, curriculum, clients


@pytest.mark.parametrize("index", range(len(BLOCKS)), ids=[f"block{i + 1}" for i in range(len(BLOCKS))])
def test_readme_block_runs_as_written(index, tmp_path):
    code = BLOCKS[index]
    # a fresh interpreter in an empty folder: nothing imported or written by another block
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, f"README block {index + 1} failed:\n{code}\n--- stderr ---\n{out.stderr[-3000:]}"


@pytest.mark.parametrize("index", range(len(DOCS_BLOCKS)), ids=[f"block{i + 1}" for i in range(len(DOCS_BLOCKS))])
def test_docs_index_block_runs_as_written(index, tmp_path):
    code = DOCS_BLOCKS[index]
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, f"docs/index.md block {index + 1} failed:\n{code}\n--- stderr ---\n{out.stderr[-3000:]}"
