"""Provenance: the version and commit SoccerZoo records come from its installed metadata
(PEP 610's ``direct_url.json``), never from a git repository that surrounds the install."""

from __future__ import annotations

import importlib.metadata
import json
import subprocess
import sys
from pathlib import Path

import pytest

import soccerzoo
from soccerzoo.baselines.common import provenance
from soccerzoo.cli import main


class FakeDist:
    """A distribution with the given version and ``direct_url.json`` (``None``: no such file)."""

    def __init__(self, version: str = "9.8.7", direct_url: dict | str | None = None):
        self.version = version
        self._direct_url = direct_url

    def read_text(self, name: str) -> str | None:
        if name != "direct_url.json" or self._direct_url is None:
            return None
        return self._direct_url if isinstance(self._direct_url, str) else json.dumps(self._direct_url)


def install(monkeypatch, *dists: FakeDist) -> None:
    def distributions(**kwargs):
        assert kwargs == {"name": "soccerzoo"}
        return iter(dists)

    monkeypatch.setattr(importlib.metadata, "distributions", distributions)

    def version(name):
        if not dists:
            raise importlib.metadata.PackageNotFoundError(name)
        return dists[0].version

    monkeypatch.setattr(importlib.metadata, "version", version)


def git(folder: Path, *args: str) -> str:
    return subprocess.run(["git", "-C", str(folder), "-c", "user.name=t", "-c", "user.email=t@t", *args],
                          check=True, capture_output=True, text=True).stdout.strip()  # fmt: skip


def make_repo(folder: Path) -> str:
    folder.mkdir(parents=True, exist_ok=True)
    git(folder, "init", "-q")
    (folder / "f.txt").write_text("x\n")
    git(folder, "add", "f.txt")
    git(folder, "commit", "-q", "-m", "one")
    return git(folder, "rev-parse", "HEAD")


def editable(folder: Path) -> dict:
    return {"url": folder.as_uri(), "dir_info": {"editable": True}}


def test_a_vcs_install_records_its_commit_id(monkeypatch):
    sha = "0123456789abcdef0123456789abcdef01234567"
    install(monkeypatch, FakeDist("1.2.3", {"url": "https://github.com/x/soccerzoo", "vcs_info": {"vcs": "git",
                                                                                                   "commit_id": sha}}))
    assert provenance.version() == "1.2.3"
    assert provenance.commit() == sha
    from soccerzoo.baselines.common.checkpoint import git_commit, package_versions

    assert git_commit() == sha
    assert package_versions()["soccerzoo"] == "1.2.3"


def test_an_editable_install_at_a_repository_top_level_records_its_head(monkeypatch, tmp_path):
    sha = make_repo(tmp_path / "checkout")
    install(monkeypatch, FakeDist(direct_url=editable(tmp_path / "checkout")))
    assert provenance.commit() == sha
    (tmp_path / "checkout" / "f.txt").write_text("changed\n")  # a tracked file changed: +dirty
    assert provenance.commit() == sha + "+dirty"


def test_an_editable_install_nested_in_another_repository_records_no_foreign_commit(monkeypatch, tmp_path):
    make_repo(tmp_path / "outer")
    nested = tmp_path / "outer" / "vendor" / "soccerzoo"
    nested.mkdir(parents=True)
    install(monkeypatch, FakeDist(direct_url=editable(nested)))
    assert provenance.commit() == "unknown"


def test_an_editable_install_outside_any_repository(monkeypatch, tmp_path):
    install(monkeypatch, FakeDist(direct_url=editable(tmp_path)))
    assert provenance.commit() == "unknown"
    install(monkeypatch, FakeDist(direct_url=editable(tmp_path / "gone")))  # the folder was removed
    assert provenance.commit() == "unknown"


@pytest.mark.parametrize(
    "direct_url",
    [
        None,  # a wheel from an index: no direct_url.json
        {"url": "file:///somewhere", "dir_info": {}},  # pip install DIR (not editable)
        {"url": "https://x/soccerzoo-1.0.tar.gz", "archive_info": {"hashes": {}}},
        "not json",
        {"url": "file:///x", "vcs_info": {"vcs": "git"}},  # no commit_id
    ],
    ids=["wheel", "dir", "archive", "damaged", "vcs-without-commit"],
)
def test_other_installs_record_unknown(monkeypatch, tmp_path, direct_url):
    if isinstance(direct_url, dict) and "dir_info" in direct_url:
        make_repo(tmp_path)  # even when the folder is a repository: a copy was installed, not the checkout
        direct_url = {**direct_url, "url": tmp_path.as_uri()}
    install(monkeypatch, FakeDist("2.0", direct_url))
    assert provenance.commit() == "unknown"
    assert provenance.version() == "2.0"


def test_a_non_editable_install_inside_a_repository_ignores_that_repository(monkeypatch, tmp_path):
    # the old behaviour ran git where the code lies: a site-packages inside someone's repository
    make_repo(tmp_path)
    install(monkeypatch, FakeDist("1.0", None))
    monkeypatch.chdir(tmp_path)
    assert provenance.commit() == "unknown"


def test_the_metadata_with_a_direct_url_wins_over_a_source_tree_egg_info(monkeypatch):
    sha = "f" * 40
    install(monkeypatch, FakeDist("0.0.1", None), FakeDist("1.0", {"url": "x", "vcs_info": {"commit_id": sha}}))
    assert provenance.commit() == sha
    assert provenance.version() == "1.0"


def test_not_installed(monkeypatch):
    install(monkeypatch)
    assert provenance.version() == "unknown"
    assert provenance.commit() == "unknown"


def test_version_flag_prints_version_and_commit(monkeypatch, capsys):
    sha = "a" * 40
    install(monkeypatch, FakeDist("3.1.4", {"url": "x", "vcs_info": {"commit_id": sha}}))
    with pytest.raises(SystemExit) as exit_:
        main(["--version"])
    assert exit_.value.code == 0
    assert capsys.readouterr().out.strip() == f"soccerzoo 3.1.4 (commit {sha})"


def test_dunder_version_is_the_installed_metadata():
    assert soccerzoo.__version__ == provenance.version()
    assert soccerzoo.__version__ != "unknown"  # the test environment installs soccerzoo


def test_python_dash_m_soccerzoo(tmp_path):
    # from a folder outside the checkout: the installed package, cheaply (no torch for --version)
    out = subprocess.run([sys.executable, "-X", "importtime", "-m", "soccerzoo", "--version"], capture_output=True,
                         text=True, cwd=tmp_path)  # fmt: skip
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith(f"soccerzoo {provenance.version()} (commit ")
    imported = {line.split("|")[-1].strip() for line in out.stderr.splitlines() if "|" in line}
    assert "torch" not in imported
    out = subprocess.run([sys.executable, "-m", "soccerzoo", "--help"], capture_output=True, text=True, cwd=tmp_path)
    assert out.returncode == 0 and "train" in out.stdout
    out = subprocess.run([sys.executable, "-c", "import sys, soccerzoo; print('importlib.metadata' in sys.modules "
                          "and 'soccerzoo.baselines' in sys.modules)"], capture_output=True, text=True, cwd=tmp_path)
    assert out.stdout.strip() == "False"  # importing the package reads no metadata
