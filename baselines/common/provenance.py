"""Which SoccerZoo produced a result: the installed version and, where it is known, the commit.

Both come from the installed distribution's metadata, never from whatever git repository
happens to surround the code:

* the version is the distribution's (``importlib.metadata``), ``"unknown"`` when SoccerZoo
  runs without being installed;
* the commit comes from PEP 610's ``direct_url.json``, which pip writes at install time:

  - installed from a VCS URL (``pip install git+https://...@ref``): its ``vcs_info.commit_id``;
  - an editable install (``pip install -e DIR``, ``dir_info.editable``): ``git rev-parse HEAD``
    in DIR, and only when DIR is itself the top level of a git repository (a SoccerZoo folder
    inside someone else's repository records no commit of theirs), with ``+dirty`` when
    tracked files differ from that commit;
  - anything else (a wheel, an sdist, a plain ``pip install DIR``): ``"unknown"``.

Setuptools leaves a ``soccerzoo.egg-info`` folder in the source tree of an editable install,
which shadows the installed metadata when Python runs from that folder; the distribution that
carries a ``direct_url.json`` is preferred for that reason.

Importing this module imports neither torch nor anything else heavy (``soccerzoo --version``
uses it).
"""

from __future__ import annotations

import json
import subprocess
from importlib import metadata as importlib_metadata
from pathlib import Path
from typing import Any
from urllib.parse import unquote, urlparse

__all__ = ["DISTRIBUTION", "UNKNOWN", "version", "commit", "describe"]

DISTRIBUTION = "soccerzoo"
UNKNOWN = "unknown"
GIT_TIMEOUT_S = 5


def version() -> str:
    """The installed distribution's version (``"unknown"`` if SoccerZoo is not installed)."""
    dist = _distribution()
    if dist is not None and dist.version:
        return str(dist.version)
    try:
        return importlib_metadata.version(DISTRIBUTION)
    except importlib_metadata.PackageNotFoundError:
        return UNKNOWN


def commit() -> str:
    """The commit SoccerZoo was installed from (see the module docs); ``"unknown"`` otherwise."""
    dist = _distribution()
    if dist is None:
        return UNKNOWN
    direct_url = _direct_url(dist)
    if direct_url is None:
        return UNKNOWN
    vcs = direct_url.get("vcs_info")
    if isinstance(vcs, dict):
        commit_id = vcs.get("commit_id")
        return commit_id if isinstance(commit_id, str) and commit_id else UNKNOWN
    dir_info = direct_url.get("dir_info")
    if isinstance(dir_info, dict) and dir_info.get("editable") is True:
        folder = _local_folder(direct_url.get("url"))
        return _git_commit(folder) if folder is not None else UNKNOWN
    return UNKNOWN


def describe() -> str:
    """``"soccerzoo VERSION (commit COMMIT)"``, what ``soccerzoo --version`` prints."""
    return f"{DISTRIBUTION} {version()} (commit {commit()})"


def _distribution() -> Any:
    """The installed distribution: the first one with a ``direct_url.json``, else the first found."""
    found = list(importlib_metadata.distributions(name=DISTRIBUTION))
    for dist in found:
        if _read(dist, "direct_url.json") is not None:
            return dist
    return found[0] if found else None


def _read(dist: Any, name: str) -> str | None:
    try:
        return dist.read_text(name)
    except (OSError, UnicodeDecodeError):
        return None


def _direct_url(dist: Any) -> dict[str, Any] | None:
    text = _read(dist, "direct_url.json")
    if text is None:
        return None
    try:
        data = json.loads(text)
    except ValueError:
        return None
    return data if isinstance(data, dict) else None


def _local_folder(url: Any) -> Path | None:
    """The folder of a ``file://`` URL, or ``None``."""
    if not isinstance(url, str):
        return None
    parsed = urlparse(url)
    if parsed.scheme != "file" or parsed.netloc not in ("", "localhost"):
        return None
    folder = Path(unquote(parsed.path))
    return folder if folder.is_dir() else None


def _git(folder: Path, *args: str) -> str | None:
    try:
        return subprocess.run(["git", "-C", str(folder), *args], capture_output=True, text=True,
                              timeout=GIT_TIMEOUT_S, check=True).stdout.strip()  # fmt: skip
    except (OSError, subprocess.SubprocessError):
        return None


def _git_commit(folder: Path) -> str:
    """HEAD of the repository whose top level is ``folder`` (``+dirty`` with local changes)."""
    top = _git(folder, "rev-parse", "--show-toplevel")
    if not top or Path(top).resolve() != folder.resolve():
        return UNKNOWN  # not a repository, or a folder inside another one: not our commit
    head = _git(folder, "rev-parse", "HEAD")
    if not head:
        return UNKNOWN
    dirty = _git(folder, "status", "--porcelain", "--untracked-files=no")
    return head + ("+dirty" if dirty else "")
