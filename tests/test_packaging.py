"""The distribution: a plain wheel installs and imports on its own, in a clean venv."""

from __future__ import annotations

import email.parser
import subprocess
import sys
import sysconfig
import venv
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_wheel_installs_and_runs_in_a_clean_venv(tmp_path):
    wheels = tmp_path / "wheels"
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", str(wheels), str(ROOT)],
        check=True,
    )
    (wheel,) = wheels.glob("soccerzoo-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    # only the soccerzoo namespace goes into site-packages
    tops = {n.split("/")[0] for n in names}
    assert all(top == "soccerzoo" or top.endswith(".dist-info") for top in tops), tops
    assert not any(n.startswith(("soccerzoo/tests/", "soccerzoo/build/")) for n in names)
    for package in ("soccerzoo/__init__.py", "soccerzoo/__main__.py", "soccerzoo/cli.py", "soccerzoo/envs/catalog.py",
                    "soccerzoo/envs/__init__.py", "soccerzoo/envs/engine/discs.py", "soccerzoo/envs/vsss/vsss.py",
                    "soccerzoo/envs/corner_kick/scene.py", "soccerzoo/envs/engine/skills.py",
                    "soccerzoo/baselines/__init__.py", "soccerzoo/benchmark/throughput.py",
                    "soccerzoo/envs/recording/recorder.py", "soccerzoo/leaderboards/runner.py",
                    "soccerzoo/baselines/configs/vsss_sac.toml"):  # fmt: skip
        assert package in names, package
    # the licence (PEP 639: an SPDX expression and the file in the metadata) and the PEP 561 marker
    assert "soccerzoo/py.typed" in names
    (dist_info,) = {n.split("/")[0] for n in names if n.split("/")[0].endswith(".dist-info")}
    assert f"{dist_info}/licenses/LICENSE" in names, sorted(n for n in names if n.startswith(dist_info))
    with zipfile.ZipFile(wheel) as zf:
        metadata = email.parser.Parser().parsestr(zf.read(f"{dist_info}/METADATA").decode())
        licence = zf.read(f"{dist_info}/licenses/LICENSE").decode()
    assert metadata["License-Expression"] == "MIT"
    assert metadata.get_all("License-File") == ["LICENSE"]
    assert "MIT License" in licence and "Copyright (c) 2026 SoccerZoo developers" in licence
    classifiers = metadata.get_all("Classifier")
    assert "Programming Language :: Python :: 3.11" in classifiers and "Typing :: Typed" in classifiers
    assert not any(c.startswith("License ::") for c in classifiers)  # not with a license expression
    assert metadata["Requires-Python"] == ">=3.11" and "Project-URL" not in metadata  # no public host yet

    env_dir = tmp_path / "venv"
    venv.create(env_dir, with_pip=False)
    python = env_dir / "bin" / "python"
    site = subprocess.run(
        [str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
        check=True, capture_output=True, text=True,
    ).stdout.strip()  # fmt: skip
    with zipfile.ZipFile(wheel) as zf:
        zf.extractall(site)  # what pip does for a pure wheel
    # the dependencies come from this interpreter, appended after the venv's own site-packages
    (Path(site) / "deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    code = (
        "import soccerzoo.envs, pettingzoo\n"
        "from soccerzoo.envs import vsss_v0\n"
        f"assert soccerzoo.envs.__file__.startswith({site!r}), soccerzoo.envs.__file__\n"
        "env = pettingzoo.make('parallel', 'soccerzoo/vsss-v0')\n"
        "obs, _ = env.reset(seed=0)\n"
        "env.step({'blue_0': [1.0, 1.0]})\n"
        "ck = pettingzoo.make('parallel', 'soccerzoo/corner-kick-v0')\n"
        "ck.reset(seed=0)\n"
        "_, r, *_ = ck.step({'crosser': [0.0, 0.0], 'kicker': [0.0] * 5})\n"
        "assert set(r) == {'crosser', 'kicker'}\n"
        "import soccerzoo.cli\n"
        "print('ok')\n"
    )
    out = subprocess.run([str(python), "-c", code], check=True, capture_output=True, text=True, cwd=tmp_path)
    assert out.stdout.strip() == "ok"
