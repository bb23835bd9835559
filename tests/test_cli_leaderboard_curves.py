"""The smoke leaderboard's learning curves have several points per method, and a plot's numbers
agree with its table (the plot data, not the image)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

pytest.importorskip("torchrl")

from soccerzoo.cli import main  # noqa: E402
from soccerzoo.leaderboards import tables  # noqa: E402
from soccerzoo.leaderboards.plots import curve_data  # noqa: E402
from soccerzoo.leaderboards.runner import baseline_config, plan  # noqa: E402
from soccerzoo.leaderboards.suites import get_suite  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore:PettingZoo in TorchRL is tested")


def test_every_smoke_baseline_evaluates_during_training(tmp_path):
    specs = [s for s in plan(get_suite("smoke"), tmp_path) if s.kind == "baseline"]
    assert specs
    for spec in specs:
        train = baseline_config(spec).train
        assert 0 < train.eval_every < train.steps, (spec.track, spec.method)
        whole = -(-train.steps // train.frames_per_batch) * train.frames_per_batch
        assert whole // max(train.eval_every, train.frames_per_batch) >= 2, (spec.track, spec.method)


@pytest.fixture(scope="module")
def smoke_board(tmp_path_factory):
    out = tmp_path_factory.mktemp("board")
    code = main(["leaderboard", "--suite", "smoke", "--tracks", "corner_kick/macro", "--algos", "td3", "sac",
                 "--workers", "1", "--out", str(out), "--no-progress"])  # fmt: skip
    assert code == 0
    results = [json.loads(p.read_text()) for p in sorted((out / "results").rglob("*.json"))]
    return out, results


def test_smoke_curves_have_more_than_one_point(smoke_board):
    _out, results = smoke_board
    baselines = [r for r in results if r["kind"] == "baseline"]
    assert {r["method"] for r in baselines} == {"td3", "sac"}
    data = curve_data(results)
    for method, curve in data["methods"].items():
        assert len(curve["steps"]) >= 2 and len(set(curve["steps"])) == len(curve["steps"]), method


def test_plot_numbers_agree_with_the_table(smoke_board):
    out, results = smoke_board
    data = curve_data(results)
    summaries = tables.summarise(results)["corner_kick/macro"]
    page = (out / "corner_kick" / "macro.md").read_text()
    rows = {line.split("|")[1].strip(): line for line in page.splitlines() if line.startswith("| ")}
    for method, curve in data["methods"].items():
        s = summaries[method]
        assert curve["table_return"] == pytest.approx(s.return_mean)
        assert tables._pm(s.return_mean, s.return_std) in rows[method]  # the number the table prints
    for ref, value in data["references"].items():
        assert value == pytest.approx(summaries[ref].return_mean)
        assert tables._pm(summaries[ref].return_mean, summaries[ref].return_std) in rows[ref]
    # where the curve's last point is not the table's number, the plot says why
    protocol = results[0]["protocol"]["episodes"]
    assert f"({protocol} held-out episodes)" in data["note"]
    assert "evaluations during training" in data["note"]
    assert Path(out / "plots").is_dir() and any((out / "plots").glob("*curves.png"))


def test_a_curriculum_run_records_its_training_curve_and_plots_it(tmp_path):
    """The VSSS seed's Figures 5-6 (the moving average of training returns at the difficulty of
    the moment) and SAC's temperature, from the result file to the training plot."""
    code = main(["leaderboard", "--suite", "smoke", "--tracks", "vsss/attacker", "--algos", "sac",
                 "--workers", "1", "--out", str(tmp_path), "--no-progress"])  # fmt: skip
    assert code == 0
    result = json.loads((tmp_path / "results" / "vsss-attacker" / "sac" / "seed0.json").read_text())
    curve = result["training_curve"]
    assert curve and [p["step"] for p in curve] == sorted(p["step"] for p in curve)
    assert all(0 < p["step"] <= result["env_steps"] for p in curve)
    assert {p["difficulty"] for p in curve} <= {0.1, 0.25, 0.55, 1.0}
    assert any("alpha" in p for p in curve) and all(p["alpha"] > 0 for p in curve if "alpha" in p)
    assert (tmp_path / "plots" / "vsss-attacker-training.png").stat().st_size > 0
    assert "vsss-attacker-training.png" in (tmp_path / "vsss" / "attacker.md").read_text()
