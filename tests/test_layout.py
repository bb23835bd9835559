"""The package's layout: baselines never import benchmark, and the catalogue is the one list of environments."""

from __future__ import annotations

import argparse
import ast
import subprocess
import sys
from pathlib import Path

import gymnasium
import pytest

import soccerzoo.envs  # noqa: F401 - registers the environments
from soccerzoo.envs import catalog

ROOT = Path(__file__).resolve().parents[1]


def _imports(path: Path) -> list[str]:
    """Every module ``path`` imports, anywhere in it (lazy imports inside functions too), relative
    ones as written with their leading dots."""
    names = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
        if isinstance(node, ast.Import):
            names += [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = "." * node.level + (node.module or "")
            names += [base] if node.module else [f"{base}{alias.name}" for alias in node.names]
    return names


def _resolved(name: str, path: Path) -> str:
    """The absolute module name of import ``name`` written in file ``path`` (under the root)."""
    level = len(name) - len(name.lstrip("."))
    if not level:
        return name
    package = ["soccerzoo", *path.relative_to(ROOT).parent.parts]
    return ".".join([*package[: len(package) - level + 1], name[level:]]).rstrip(".")


def test_baselines_never_import_benchmark():
    offenders = [
        f"{path.relative_to(ROOT)}: {name}"
        for path in sorted((ROOT / "baselines").rglob("*.py"))
        for name in _imports(path)
        if _resolved(name, path) == "soccerzoo.benchmark" or _resolved(name, path).startswith("soccerzoo.benchmark.")
    ]
    assert not offenders, "baselines must not import benchmark (benchmark measures baselines):\n" + "\n".join(offenders)


def test_the_import_check_sees_relative_and_lazy_imports(tmp_path):
    probe = tmp_path / "probe.py"
    probe.write_text("import soccerzoo.benchmark\ndef f():\n    from ...benchmark.machine import cpu_model\n"
                     "    from ... import benchmark\n")  # fmt: skip
    where = ROOT / "baselines" / "common" / "probe.py"
    assert sorted(_resolved(n, where) for n in _imports(probe)) == [
        "soccerzoo.benchmark", "soccerzoo.benchmark", "soccerzoo.benchmark.machine"]  # fmt: skip
    assert _resolved("..benchmark", ROOT / "baselines" / "train.py") == "soccerzoo.benchmark"


def test_catalogue_imports_no_environment():
    code = (
        "import sys, soccerzoo.envs.catalog\n"
        "allowed = {'soccerzoo.envs', 'soccerzoo.envs.catalog', 'soccerzoo.envs.registration'}\n"
        "loaded = [m for m in sys.modules if m in ('torch', 'pybullet') or m.startswith('soccerzoo.')]\n"
        "heavy = [m for m in loaded if m not in allowed]\n"
        "assert not heavy, heavy\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True, cwd=ROOT.parent)


def test_registries_are_the_catalogue():
    from pettingzoo import aec_registry, parallel_registry

    from soccerzoo.baselines.common import config, envs
    from soccerzoo.baselines.common.checkpoint import EPISODE_LIMITS
    from soccerzoo.envs.gymnasium_envs import GYMNASIUM_IDS
    from soccerzoo.envs.registration import ENVIRONMENTS

    ids = {e.pettingzoo_id for e in catalog.ENVIRONMENTS}
    assert {i for i in parallel_registry if i.startswith("soccerzoo/")} == ids
    assert {i for i in aec_registry if i.startswith("soccerzoo/")} == ids
    assert ENVIRONMENTS == {e.pettingzoo_id: e.module for e in catalog.ENVIRONMENTS}
    gym_ids = {g.id for e in catalog.ENVIRONMENTS for g in e.gymnasium}
    assert set(GYMNASIUM_IDS) == gym_ids
    assert {i for i in gymnasium.registry if i.startswith("soccerzoo/")} == gym_ids
    assert tuple(envs.ENVS) == tuple(config.ENVS) == tuple(EPISODE_LIMITS) == catalog.NAMES
    for e in catalog.ENVIRONMENTS:
        assert envs.ENVS[e.name] == (e.pettingzoo_id, e.module)


def _env_choices(parser: argparse.ArgumentParser, path: str = "soccerzoo") -> dict[str, tuple]:
    """``{"soccerzoo train": choices, ...}``: the ``--env`` choices of every (sub)command."""
    found = {}
    for action in parser._actions:
        if "--env" in action.option_strings:
            found[path] = tuple(action.choices or ())
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                found |= _env_choices(sub, f"{path} {name}")
    return found


def test_every_env_option_offers_the_catalogue():
    from soccerzoo.cli import build_parser

    choices = _env_choices(build_parser())
    assert {"soccerzoo train", "soccerzoo evaluate", "soccerzoo watch", "soccerzoo heatmap"} <= set(choices)
    for command, offered in choices.items():
        assert offered == catalog.NAMES, command


@pytest.mark.parametrize("entry", catalog.ENVIRONMENTS, ids=catalog.NAMES)
def test_catalogue_entries_are_their_modules(entry):
    import importlib

    from soccerzoo.baselines.common.config import default_config_path

    if entry.extra == "corner-kick":
        pytest.importorskip("pybullet")
    module = importlib.import_module(entry.module)
    assert callable(module.parallel_env) and callable(module.env)
    assert hasattr(module, "batched_env") == entry.batched
    assert catalog.get(entry.name) is entry
    for variant in entry.variants:  # every variant's algorithms have a shipped config
        for algo in variant.algorithms:
            assert default_config_path(entry.name, algo, dict(variant.when)).is_file(), (entry.name, variant, algo)
    with pytest.raises(KeyError, match="vsss"):
        catalog.get("no_such_env")
