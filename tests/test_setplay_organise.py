"""Tests of the set-play organiser (the seed's two-level fuzzy clustering, its sections 3.2 and 4.1).

What is tested:

* ``c_range`` / ``search_range`` / ``distinct_count``: the numbers of clusters searched at each level
  (``floor(sqrt(n)/2) .. floor(2 sqrt(n))`` within ``2 .. n - 1``, and below the number of distinct
  objects);
* ``organise`` on generated demonstrations: the final ids ``0 .. C* - 1`` numbered level by level
  (recomputed from the ``level1`` / ``level2`` documents), the members of ``level2`` partitioning the
  plays, the searched ranges, the silhouettes, determinism (byte-equal artefacts), other seeds,
  ``OrganiseConfig`` validation, too few plays, the agreement with the play ideas, ``purity``;
* the shipped default artefact (``data/default_clusters.json``): it is the generated default dataset
  (n = 382, seed 0), organised, its agreement with the ideas is above the documented floors, it is
  reproduced bit for bit by ``organise`` (and, in a slow test, by the ``soccerzoo setplays`` commands,
  figures included);
* the artefact's IO (``save_clustering`` / ``load_clustering``): the round trip and the errors of
  malformed files, which name the file; ``SetplayClustering``'s validation;
* ``write_figures``: the CSV data of the seed's Figures 4 and 5 (consistent with the artefact) and the
  PNG plots, and CSV only without matplotlib;
* the ``soccerzoo setplays generate | check | cluster`` commands and their errors.
"""

from __future__ import annotations

import builtins
import csv
import dataclasses
import json
import math
import re
import time
from pathlib import Path

import numpy as np
import pytest

from soccerzoo.cli import main
from soccerzoo.envs.full_match.setplays.artefact import (
    DEFAULT_CLUSTERING,
    FORMAT,
    SetplayClustering,
    load_clustering,
    save_clustering,
)
from soccerzoo.envs.full_match.setplays.distances import DistanceParams, level1_matrix, level2_matrix
from soccerzoo.envs.full_match.setplays.files import read_setplays, setplay_to_dict, write_library, write_setplay
from soccerzoo.envs.full_match.setplays.fuzzy import adjusted_rand_index
from soccerzoo.envs.full_match.setplays.generator import generate_demonstrations
from soccerzoo.envs.full_match.setplays.language import SetplayError
from soccerzoo.envs.full_match.setplays.organise import (
    OrganiseConfig,
    c_range,
    distinct_count,
    organise,
    purity,
    search_range,
    summary,
    write_figures,
)

FIGURES = DEFAULT_CLUSTERING.parent.parent / "figures"
CSV_NAMES = (
    "figure4a_level1_silhouette.csv",
    "figure4b_level1_sizes.csv",
    "figure5a_level2_clusters.csv",
    "figure5b_level2_silhouette.csv",
)
PNG_NAMES = tuple(name.replace(".csv", ".png") for name in CSV_NAMES)
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
# the documented floors of the shipped artefact's agreement with the 14 play ideas (shipped: about
# 0.535 / 0.966 / 0.869)
FLOOR_ARI, FLOOR_PURITY, FLOOR_LEVEL1_PURITY = 0.45, 0.93, 0.85
FAST = OrganiseConfig(restarts=3)  # for the tests that organise several times


# -- fixtures ---------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def plays80():
    return generate_demonstrations(80, 0)


@pytest.fixture(scope="module")
def organised80(plays80):
    """80 generated plays organised with the seed's parameters (about 2 s)."""
    return organise(plays80)


@pytest.fixture(scope="module")
def plays60():
    return generate_demonstrations(60, 0)


@pytest.fixture(scope="module")
def shipped():
    return load_clustering()


def small_clustering(n: int = 3) -> SetplayClustering:
    """A hand-made valid clustering of ``n`` generated plays (no organising: instant)."""
    plays = generate_demonstrations(n, 0)
    return SetplayClustering(plays, [0] + [1] * (n - 1), 2, {"c_best": 2}, [], None, {"n": n})


def check_structure(cl: SetplayClustering) -> None:
    """The invariants of every artefact ``organise`` writes, recomputed from its documents."""
    n = len(cl.setplays)
    l1, l2 = cl.level1, cl.level2
    # final ids: exactly 0 .. C* - 1
    assert sorted(set(cl.clusters)) == list(range(cl.num_clusters))
    # level 1: the searched C are consecutive, inside c_range(n), and C(1) is one of them
    cs = l1["c_values"]
    assert cs == list(range(cs[0], cs[-1] + 1))
    assert set(cs) <= set(c_range(n))
    assert l1["c_best"] in cs
    assert len(l1["silhouette"]) == len(cs) == len(l1["all_silhouettes"])
    labels1 = np.asarray(l1["labels"])
    assert labels1.shape == (n,)
    assert sorted(set(labels1.tolist())) == list(range(l1["c_best"]))
    u = np.asarray(l1["memberships"])
    assert u.shape == (l1["c_best"], n)
    assert np.all(u >= 0) and np.allclose(u.sum(axis=0), 1.0, atol=1e-4)
    # silhouettes: in [-1, 1] or None; the best is the maximum of the curve, at C(1)
    curve = [v for v in l1["silhouette"] if v is not None]
    for v in curve + [v for row in l1["all_silhouettes"] for v in row if v is not None]:
        assert -1.0 <= v <= 1.0
    assert l1["silhouette"][cs.index(l1["c_best"])] == max(curve)
    # level 2: one group per level-1 cluster, in order; members = the crisp level-1 members; the
    # final id = offset of the level-1 cluster + level-2 label, level-2 labels 0 .. c_best - 1
    assert [g["cluster"] for g in l2] == list(range(l1["c_best"]))
    offset = 0
    everyone = []
    for g in l2:
        members = g["members"]
        assert members == np.flatnonzero(labels1 == g["cluster"]).tolist()
        assert len(g["labels"]) == len(members)
        assert sorted(set(g["labels"])) == list(range(g["c_best"]))
        for i, lab in zip(members, g["labels"]):
            assert cl.clusters[i] == offset + lab
        # the ids of one level-1 cluster are contiguous
        ids = sorted({cl.clusters[i] for i in members})
        assert ids == list(range(offset, offset + g["c_best"]))
        if g["c_values"]:
            assert g["c_values"] == list(range(g["c_values"][0], g["c_values"][-1] + 1))
            assert set(g["c_values"]) <= set(c_range(len(members)))
            values = [v for v in g["silhouette"] if v is not None]
            assert all(-1.0 <= v <= 1.0 for v in values)
            assert g["best_silhouette"] == max(values)
            assert g["c_best"] == g["c_values"][g["silhouette"].index(max(values))]
        else:  # too small (or too uniform) to split: stays whole
            assert g["c_best"] == 1 and g["best_silhouette"] is None and g["silhouette"] == []
        everyone.extend(members)
        offset += g["c_best"]
    assert offset == cl.num_clusters
    # the level-2 members partition the plays
    assert sorted(everyone) == list(range(n))
    assert cl.parameters["n"] == n


# -- 1. the searched numbers of clusters --------------------------------------------------------------
@pytest.mark.parametrize(
    "n, expected",
    [
        # floor(sqrt(382)/2) = 9, floor(2 sqrt(382)) = floor(39.09) = 39: 9 .. 39. The seed's Figure 4
        # shows 9 <= C(1) <= 38, one less at the top than its own formula; we follow the formula.
        (382, range(9, 40)),
        (3, range(2, 3)),  # at most n - 1
        (4, range(2, 4)),
        (10, range(2, 7)),  # floor(sqrt(10)/2) = 1, raised to 2; floor(2 sqrt(10)) = 6
        (16, range(2, 9)),
        (100, range(5, 21)),
        (2, range(2, 2)),
        (1, range(2, 2)),
        (0, range(2, 2)),
    ],
)
def test_c_range(n, expected):
    assert list(c_range(n)) == list(expected)


def test_c_range_empty_below_three_and_bounded_above():
    for n in range(3):
        assert len(c_range(n)) == 0
    for n in range(3, 600):
        cs = c_range(n)
        assert cs.start == max(2, math.floor(math.sqrt(n) / 2))
        assert cs.stop - 1 == min(n - 1, math.floor(2 * math.sqrt(n)))
        assert len(cs) >= 1


def test_c_range_negative_is_empty():
    assert len(c_range(-1)) == 0


def _line_matrix(xs):
    x = np.asarray(xs, dtype=float)
    return np.abs(x[:, None] - x[None, :])


def test_distinct_count_and_search_range_with_duplicates():
    d = _line_matrix([0, 0, 0, 1, 1, 5, 5, 5, 5, 9])  # 10 objects, 4 distinct
    assert distinct_count(d) == 4
    assert list(c_range(10)) == [2, 3, 4, 5, 6]
    # at most distinct - 1 clusters: 2 and 3 only
    assert list(search_range(d)) == [2, 3]
    # all distinct: the whole c_range
    assert distinct_count(_line_matrix(range(10))) == 10
    assert search_range(_line_matrix(range(10))) == c_range(10)
    # one distinct object, or two: nothing to search
    assert distinct_count(np.zeros((5, 5))) == 1
    assert len(search_range(np.zeros((5, 5)))) == 0
    assert len(search_range(_line_matrix([0, 0, 0, 3, 3, 3]))) == 0


def test_search_range_of_generated_matrices(plays80):
    params = DistanceParams(mirror=True)
    d1 = level1_matrix(plays80, params)
    k = distinct_count(d1)
    # the 14 ideas' variants give many distinct level-1 objects, but fewer than the plays: identical
    # signatures repeat, which is why search_range stops below the distinct count (23 for seed 0)
    assert 10 <= k < 80
    assert list(search_range(d1)) == [c for c in c_range(80) if c < k]
    # identical plays are one object, whatever their names
    twice = level2_matrix([plays80[0], dataclasses.replace(plays80[0], name="copy")] + list(plays80[1:4]), params)
    assert distinct_count(twice) == distinct_count(level2_matrix(plays80[:4], params))


# -- 2. organise --------------------------------------------------------------------------------------
def test_organise_structure(organised80):
    check_structure(organised80)
    assert organised80.level1["c_best"] in c_range(80)
    assert organised80.num_clusters >= organised80.level1["c_best"]
    assert organised80.elapsed_s is not None and organised80.elapsed_s > 0
    assert organised80.parameters == OrganiseConfig().as_dict() | {"n": 80}


def test_check_structure_catches_misnumbered_ids(organised80):
    """The invariant checker is not vacuous: ids permuted across level-1 clusters are caught."""
    cl = organised80
    top = cl.num_clusters - 1
    flipped = dataclasses.replace(cl, clusters=[top - c for c in cl.clusters])
    with pytest.raises(AssertionError):
        check_structure(flipped)
    level2 = [dict(g) for g in cl.level2]
    level2[0]["members"] = level2[0]["members"][1:]
    with pytest.raises(AssertionError):
        check_structure(dataclasses.replace(cl, level2=level2))


def test_organise_members_method(organised80):
    cl = organised80
    seen = []
    for c in range(cl.num_clusters):
        members = cl.members(c)
        assert members and all(cl.clusters[i] == c for i in members)
        seen.extend(members)
    assert sorted(seen) == list(range(80))


def test_organise_agreement(organised80, plays80):
    a = organised80.agreement
    assert a is not None
    ideas = [sp.idea for sp in plays80]
    assert a["labels"] == "idea"
    assert a["num_labels"] == len(set(ideas))
    assert a["adjusted_rand_index"] == pytest.approx(adjusted_rand_index(organised80.clusters, ideas))
    assert a["purity"] == pytest.approx(purity(organised80.clusters, ideas))
    assert a["level1_adjusted_rand_index"] == pytest.approx(adjusted_rand_index(organised80.level1["labels"], ideas))
    assert a["level1_purity"] == pytest.approx(purity(organised80.level1["labels"], ideas))
    for key in ("adjusted_rand_index", "level1_adjusted_rand_index"):
        assert -1.0 <= a[key] <= 1.0
    for key in ("purity", "level1_purity"):
        assert 0.0 < a[key] <= 1.0
    # a finer partition is at least as pure
    assert a["purity"] >= a["level1_purity"]
    # the clustering recovers the ideas far better than chance
    assert a["adjusted_rand_index"] > 0.3


def test_organise_progress_messages(plays60):
    lines = []
    cl = organise(plays60, FAST, progress=lines.append)
    assert len(lines) == 2
    assert lines[0].startswith(f"level 1: C(1) = {cl.level1['c_best']} ")
    assert lines[1] == f"level 2: C* = {cl.num_clusters} clusters in all"
    text = summary(cl)
    assert f"C* = {cl.num_clusters}" in text and "set plays: 60" in text and "agreement" in text


def test_organise_is_deterministic(plays60, tmp_path):
    a, b = organise(plays60, FAST), organise(list(plays60), FAST)
    assert a == b
    save_clustering(a, tmp_path / "a.json")
    save_clustering(b, tmp_path / "b.json")
    assert (tmp_path / "a.json").read_bytes() == (tmp_path / "b.json").read_bytes()


def test_organise_other_seed_is_valid(plays60):
    base = organise(plays60, FAST)
    other = organise(plays60, dataclasses.replace(FAST, seed=7))
    check_structure(other)
    assert other.parameters["seed"] == 7
    # other random starts: other restarts (the per-restart silhouettes differ)
    assert other.level1["all_silhouettes"] != base.level1["all_silhouettes"]


def test_organise_without_mirror_is_valid(plays60):
    cl = organise(plays60, OrganiseConfig(restarts=2, distances=DistanceParams(mirror=False)))
    check_structure(cl)
    assert cl.parameters["distances"]["mirror"] is False


def test_organise_tiny_libraries():
    for n in (3, 4, 5, 8):
        cl = organise(generate_demonstrations(n, 0), OrganiseConfig(restarts=2))
        check_structure(cl)
        assert len(cl.clusters) == n


def test_organise_refuses_fewer_than_three_plays():
    plays = generate_demonstrations(2, 0)
    for few in ([], plays[:1], plays):
        with pytest.raises(ValueError, match="at least 3 set plays"):
            organise(few)


def test_organise_library_with_two_distinct_plays():
    a, b = generate_demonstrations(2, 0)
    library = [dataclasses.replace(sp, name=f"{sp.name}_{k}") for k in range(3) for sp in (a, b)]
    try:
        cl = organise(library, OrganiseConfig(restarts=2))
    except ValueError as err:  # a clear refusal would do
        assert "distinct" in str(err)
    else:  # or a valid clustering
        check_structure(cl)


def test_organise_agreement_none_when_an_idea_is_missing():
    plays = generate_demonstrations(12, 0)
    plays[5] = dataclasses.replace(plays[5], idea="")
    cl = organise(plays, OrganiseConfig(restarts=2))
    assert cl.agreement is None
    check_structure(cl)
    assert "agreement" not in summary(cl)


@pytest.mark.parametrize(
    "field, value",
    [
        ("m", 1.0),
        ("m", 0.5),
        ("m", 10.5),
        ("m", float("nan")),
        ("m", "2"),
        ("m", True),
        ("m", None),
        ("restarts", 0),
        ("restarts", -3),
        ("restarts", 2.0),
        ("restarts", True),
        ("seed", -1),
        ("seed", 1.5),
        ("max_iter", 0),
        ("alpha", -0.1),
        ("alpha", float("nan")),
        ("alpha", "1"),
        ("tol", 0),
        ("tol", 1),
        ("tol", -1e-3),
        ("tol", None),
    ],
)
def test_organise_config_validation(field, value):
    with pytest.raises(ValueError, match=rf"^{field} must be"):
        OrganiseConfig(**{field: value})


def test_organise_config_accepts_boundaries():
    for kwargs in ({"m": 10}, {"m": 1.001}, {"m": 2}, {"restarts": 1}, {"alpha": 0}, {"alpha": 100}, {"tol": 0.5}):
        config = OrganiseConfig(**kwargs)
        ((key, value),) = kwargs.items()
        assert getattr(config, key) == value
    d = OrganiseConfig().as_dict()
    assert d["m"] == 2.0 and d["restarts"] == 10 and d["alpha"] == 1.0 and d["distances"]["mirror"] is True


def test_organise_config_validates_distances():
    with pytest.raises(ValueError, match="distances"):
        OrganiseConfig(distances="x")


def test_purity_hand_computed():
    # cluster 0: a a (2 of its majority), cluster 1: a b b (2): 4 of 5
    assert purity([0, 0, 1, 1, 1], ["a", "a", "a", "b", "b"]) == pytest.approx(0.8)
    assert purity([0, 0, 0, 0], ["a", "a", "b", "c"]) == pytest.approx(0.5)
    assert purity([0, 1, 2, 3], ["a", "a", "b", "c"]) == 1.0  # singletons are pure
    assert purity([7, 7, 3, 3], ["x", "x", "y", "y"]) == 1.0  # any ids
    assert purity([0, 1, 0, 1, 2, 2], list("aabbcc")) == pytest.approx(4 / 6)


# -- 3. the shipped default artefact -----------------------------------------------------------------
def test_shipped_artefact_is_the_default_dataset(shipped):
    assert len(shipped.setplays) == 382
    generated = generate_demonstrations(382, 0)
    assert {sp.name: sp for sp in shipped.setplays} == {sp.name: sp for sp in generated}
    # the folder is read in file-name order (one file per play, named after it)
    names = [sp.name for sp in shipped.setplays]
    assert names == sorted(names) and len(set(names)) == 382
    assert shipped.parameters == OrganiseConfig().as_dict() | {"n": 382}


def test_shipped_artefact_structure(shipped):
    assert shipped.num_clusters == max(shipped.clusters) + 1
    check_structure(shipped)
    assert shipped.level1["c_values"] == list(range(9, 40))  # c_range(382); the seed showed 9 .. 38


def test_shipped_agreement_above_floors(shipped):
    a = shipped.agreement
    assert a["num_labels"] == 14
    assert a["adjusted_rand_index"] >= FLOOR_ARI
    assert a["purity"] >= FLOOR_PURITY
    assert a["level1_purity"] >= FLOOR_LEVEL1_PURITY
    ideas = [sp.idea for sp in shipped.setplays]
    # the stored figures are those of the stored clusters
    assert a["adjusted_rand_index"] == pytest.approx(adjusted_rand_index(shipped.clusters, ideas))
    assert a["purity"] == pytest.approx(purity(shipped.clusters, ideas))
    assert a["level1_purity"] == pytest.approx(purity(shipped.level1["labels"], ideas))


def test_shipped_figure_data_matches_artefact(shipped, tmp_path, monkeypatch):
    _without_matplotlib(monkeypatch)
    write_figures(shipped, tmp_path)
    for name in CSV_NAMES:
        assert (tmp_path / name).read_text() == (FIGURES / name).read_text(), name
    for name in PNG_NAMES:
        assert (FIGURES / name).read_bytes().startswith(PNG_SIGNATURE)


# How far a rebuild on another CPU may land from the shipped organisation (see below)
REBUILD_SILHOUETTE_TOL = 0.02
REBUILD_CLUSTERS_TOL = 8
REBUILD_MIN_ARI = 0.75


def check_rebuild_matches_shipped(rebuilt: SetplayClustering, shipped: SetplayClustering) -> None:
    """A rebuild of the shipped artefact on this machine finds an organisation like it.

    Not byte for byte: the fuzzy clustering's restarts iterate to one of many nearby local
    optima, and the last bits of float arithmetic differ between CPUs (SIMD paths, the BLAS
    kernels OpenBLAS picks per CPU), which can tip a restart to another optimum. So the bounds
    are those of a different optimum, not of one machine's: the shipped curve has C = 17 only
    0.0025 below C = 15 in silhouette, so C(1) may be either of the near-best values. Measured
    (the shipped artefact: C(1) = 15, silhouette 0.8588, C* = 48): byte-identical on the AMD
    EPYC that built it; on an Intel Xeon C(1) = 15, silhouette 0.8596, C* = 51, adjusted Rand
    index 0.94 against the shipped clusters; with OpenBLAS's Sandybridge kernels forced
    (``OPENBLAS_CORETYPE``) 15, 0.8590, 49, 0.945; and with other restart seeds (1, 2), a
    stand-in for restarts tipped elsewhere, 15, 0.8685 and 0.8604, 52 and 45, 0.84 and 0.91.
    """
    assert rebuilt.level1["c_values"] == shipped.level1["c_values"]  # integer arithmetic: exact
    shipped_curve = dict(zip(shipped.level1["c_values"], shipped.level1["silhouette"]))
    best = max(x for x in shipped_curve.values() if x is not None)
    near_best = {c for c, x in shipped_curve.items() if x is not None and x >= best - REBUILD_SILHOUETTE_TOL / 2}
    assert rebuilt.level1["c_best"] in near_best, (rebuilt.level1["c_best"], near_best)
    rebuilt_best = max(x for x in rebuilt.level1["silhouette"] if x is not None)
    assert rebuilt_best == pytest.approx(best, abs=REBUILD_SILHOUETTE_TOL)
    assert abs(rebuilt.num_clusters - shipped.num_clusters) <= REBUILD_CLUSTERS_TOL
    assert adjusted_rand_index(rebuilt.clusters, shipped.clusters) >= REBUILD_MIN_ARI
    a = rebuilt.agreement
    assert a["adjusted_rand_index"] >= FLOOR_ARI
    assert a["purity"] >= FLOOR_PURITY
    assert a["level1_purity"] >= FLOOR_LEVEL1_PURITY


def test_organise_reproduces_shipped_artefact(shipped, tmp_path):
    """One full-size run (5-9 s): organise today finds the shipped organisation again, and
    writes it byte for byte the same on a second run (deterministic on one machine)."""
    started = time.perf_counter()
    cl = organise(shipped.setplays)
    print(f"organise(382 plays): {time.perf_counter() - started:.1f} s")
    check_rebuild_matches_shipped(cl, shipped)
    save_clustering(cl, tmp_path / "again.json")
    if (tmp_path / "again.json").read_bytes() != DEFAULT_CLUSTERING.read_bytes():
        # another CPU's optimum: the same machine must still reproduce its own result exactly
        save_clustering(organise(shipped.setplays), tmp_path / "twice.json")
        assert (tmp_path / "twice.json").read_bytes() == (tmp_path / "again.json").read_bytes()


@pytest.mark.slow
def test_cli_regenerates_shipped_artefact_and_figures(tmp_path, capsys):
    started = time.perf_counter()
    assert main(["setplays", "generate", "--out", str(tmp_path / "plays")]) == 0
    generated = time.perf_counter()
    out = tmp_path / "clusters.json"
    assert (
        main(["setplays", "cluster", str(tmp_path / "plays"), "--out", str(out), "--figures", str(tmp_path / "f")]) == 0
    )
    done = time.perf_counter()
    assert len(list((tmp_path / "plays").glob("*.json"))) == 382
    rebuilt = load_clustering(out)
    check_rebuild_matches_shipped(rebuilt, load_clustering())
    if out.read_bytes() == DEFAULT_CLUSTERING.read_bytes():  # the CPU that built the artefact
        for name in CSV_NAMES:
            assert (tmp_path / "f" / name).read_bytes() == (FIGURES / name).read_bytes(), name
    for name in PNG_NAMES:
        assert (tmp_path / "f" / name).read_bytes().startswith(PNG_SIGNATURE), name
    printed = capsys.readouterr().out
    assert f"C* = {rebuilt.num_clusters}" in printed
    with capsys.disabled():
        print(f"\n  generate: {generated - started:.1f} s, cluster: {done - generated:.1f} s")


# -- 4. the artefact's IO -------------------------------------------------------------------------------
def test_save_load_round_trip(organised80, tmp_path):
    path = tmp_path / "c.json"
    save_clustering(organised80, path)
    loaded = load_clustering(path)
    assert loaded == organised80
    assert loaded.elapsed_s is None  # not saved
    doc = json.loads(path.read_text())
    assert doc["format"] == FORMAT and doc["version"] == 1
    assert doc["num_clusters"] == organised80.num_clusters
    # saving what was loaded gives the same bytes
    save_clustering(loaded, tmp_path / "d.json")
    assert (tmp_path / "d.json").read_bytes() == path.read_bytes()


def test_save_load_hand_made(tmp_path):
    cl = small_clustering(4)
    save_clustering(cl, tmp_path / "sub" / "c.json")  # missing folders are created
    assert load_clustering(tmp_path / "sub" / "c.json") == cl
    assert load_clustering(str(tmp_path / "sub" / "c.json")) == cl


def _valid_doc(tmp_path) -> dict:
    save_clustering(small_clustering(3), tmp_path / "valid.json")
    return json.loads((tmp_path / "valid.json").read_text())


def _expect_error(path: Path, *fragments: str) -> SetplayError:
    with pytest.raises(SetplayError) as info:
        load_clustering(path)
    err = info.value
    assert isinstance(err, ValueError)
    assert str(path) in str(err)
    for fragment in fragments:
        assert fragment in str(err), (fragment, str(err))
    return err


def _mangled(doc: dict, **changes) -> dict:
    return {**doc, **changes}


@pytest.mark.parametrize(
    "change, fragments",
    [
        (lambda d: _mangled(d, format="soccerzoo-setplay"), ("format", FORMAT)),
        (lambda d: {k: v for k, v in d.items() if k != "format"}, ("format",)),
        (lambda d: [d], ("format",)),
        (lambda d: _mangled(d, version=2), ("version", "2")),
        (lambda d: {k: v for k, v in d.items() if k != "version"}, ("version",)),
        (lambda d: _mangled(d, clusters={"0": 0}), ("clusters", "must be a list")),
        (lambda d: _mangled(d, setplays="none"), ("setplays", "must be a list")),
        (lambda d: _mangled(d, num_clusters="2"), ("num_clusters", "must be an integer")),
        (lambda d: _mangled(d, num_clusters=True), ("num_clusters",)),
        (lambda d: _mangled(d, clusters=[0, 1, 5]), ("clusters", "clusters[2] = 5")),
        (lambda d: _mangled(d, clusters=[0, 1, -1]), ("clusters[2] = -1",)),
        (lambda d: _mangled(d, clusters=[0, 1, 1.0]), ("clusters[2]",)),
        (lambda d: _mangled(d, clusters=[0, 1, True]), ("clusters[2]",)),
        (lambda d: _mangled(d, num_clusters=3), ("clusters", "[2] have no set plays")),
        (lambda d: _mangled(d, num_clusters=0), ("num_clusters must be a positive integer",)),
        (lambda d: _mangled(d, clusters=[0, 1]), ("2 cluster labels for 3 set plays",)),
    ],
)
def test_load_malformed_documents(tmp_path, change, fragments):
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(change(_valid_doc(tmp_path))))
    _expect_error(path, *fragments)


def test_load_malformed_setplay_entry_names_its_index(tmp_path):
    doc = _valid_doc(tmp_path)
    doc["setplays"][1]["steps"] = "none"
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(doc))
    _expect_error(path, "setplays[1]", "steps")
    doc = _valid_doc(tmp_path)
    doc["setplays"][2]["steps"][0]["behaviours"][0]["action"] = "teleport"
    path.write_text(json.dumps(doc))
    _expect_error(path, "setplays[2]", "teleport")


def test_load_not_json_not_utf8_nan_missing(tmp_path):
    path = tmp_path / "bad.json"
    path.write_text('{"format": ')
    _expect_error(path, "invalid JSON", "line 1")
    path.write_bytes(b"\xff\xfe{}")
    _expect_error(path, "not UTF-8")
    doc = _valid_doc(tmp_path)
    doc["level1"] = {"silhouette": [float("nan")]}
    path.write_text(json.dumps(doc))  # json.dumps writes the NaN literal
    assert "NaN" in path.read_text()
    _expect_error(path, "NaN")
    doc["level1"] = {"silhouette": [float("inf")]}
    path.write_text(json.dumps(doc))
    _expect_error(path, "Infinity")
    _expect_error(tmp_path / "missing.json", "cannot read")


def test_load_folder_is_setplay_error(tmp_path):
    _expect_error(tmp_path, "not a file")


@pytest.mark.parametrize("version", [True, 1.0])
def test_load_refuses_non_integer_version(tmp_path, version):
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(_mangled(_valid_doc(tmp_path), version=version)))
    _expect_error(path, "version")


def test_setplay_clustering_validation():
    plays = generate_demonstrations(3, 0)
    for clusters, num, message in (
        ([0, 1], 2, "2 cluster labels for 3 set plays"),
        ([0, 0, 0], 0, "num_clusters must be a positive integer"),
        ([0, 0, 0], 1.0, "num_clusters must be a positive integer"),
        ([0, 0, 0], "1", "num_clusters must be a positive integer"),
        ([0, 1, 2], 2, r"clusters\[2\] = 2 is not a cluster id in 0..1"),
        ([0, -1, 1], 2, r"clusters\[1\] = -1"),
        ([0, 1, True], 2, r"clusters\[2\] = True"),
        ([0, 1, 1.0], 2, r"clusters\[2\] = 1.0"),
        ([0, 0, 2], 3, r"clusters \[1\] have no set plays"),
    ):
        with pytest.raises(ValueError, match=message):
            SetplayClustering(plays, clusters, num)
    cl = SetplayClustering(plays, [np.int64(1), 0, 1], 2)
    assert cl.clusters == [1, 0, 1] and all(type(c) is int for c in cl.clusters)
    assert cl.members(1) == [0, 2] and cl.members(0) == [1]


def test_setplay_clustering_refuses_bool_num_clusters(tmp_path):
    plays = generate_demonstrations(3, 0)
    with pytest.raises(ValueError, match="num_clusters"):
        SetplayClustering(plays, [0, 0, 0], True)


# -- 5. write_figures -------------------------------------------------------------------------------------
def _rows(path: Path) -> list[list[str]]:
    with path.open(newline="") as f:
        return list(csv.reader(f))


def _without_matplotlib(monkeypatch) -> None:
    real_import = builtins.__import__

    def fake_import(name, *args, **kwargs):
        if name == "matplotlib" or name.startswith("matplotlib."):
            raise ImportError(f"No module named {name!r} (hidden by the test)")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", fake_import)


def test_write_figures_csv_and_png(organised80, tmp_path):
    cl, folder = organised80, tmp_path / "figs"  # a folder that does not exist yet
    written = write_figures(cl, folder)
    assert [p.name for p in written] == list(CSV_NAMES) + list(PNG_NAMES)
    assert all(p.parent == folder and p.is_file() for p in written)
    assert sorted(p.name for p in folder.iterdir()) == sorted(CSV_NAMES + PNG_NAMES)  # no temporary files left
    l1, l2 = cl.level1, cl.level2

    rows = _rows(folder / "figure4a_level1_silhouette.csv")
    assert rows[0] == ["C1", "fuzzy_silhouette"]
    assert len(rows) == 1 + len(l1["c_values"])
    for row, c, f in zip(rows[1:], l1["c_values"], l1["silhouette"]):
        assert int(row[0]) == c
        if f is None:
            assert row[1] == ""
        else:
            assert float(row[1]) == f

    rows = _rows(folder / "figure4b_level1_sizes.csv")
    assert rows[0] == ["cluster", "set_plays"]
    assert [int(r[0]) for r in rows[1:]] == list(range(1, l1["c_best"] + 1))
    assert [int(r[1]) for r in rows[1:]] == [l1["labels"].count(c) for c in range(l1["c_best"])]
    assert sum(int(r[1]) for r in rows[1:]) == len(cl.setplays)

    rows = _rows(folder / "figure5a_level2_clusters.csv")
    assert rows[0] == ["cluster", "C2"]
    assert [(int(a), int(b)) for a, b in rows[1:]] == [(g["cluster"] + 1, g["c_best"]) for g in l2]
    assert sum(int(r[1]) for r in rows[1:]) == cl.num_clusters

    rows = _rows(folder / "figure5b_level2_silhouette.csv")
    assert rows[0] == ["cluster", "best_fuzzy_silhouette", "C2_values", "silhouettes"]
    assert len(rows) == 1 + len(l2)
    for row, g in zip(rows[1:], l2):
        assert int(row[0]) == g["cluster"] + 1
        if g["best_silhouette"] is None:
            assert row[1:] == ["", "", ""]
        else:
            assert float(row[1]) == g["best_silhouette"]
            assert [int(c) for c in row[2].split()] == g["c_values"]
            got = [float(v) for v in row[3].split()]
            want = [math.nan if v is None else v for v in g["silhouette"]]
            assert np.allclose(got, want, atol=1e-6, equal_nan=True)

    for name in PNG_NAMES:
        data = (folder / name).read_bytes()
        assert data.startswith(PNG_SIGNATURE) and len(data) > 1000
    # the plots carry no timestamp: the same bytes again
    again = write_figures(cl, tmp_path / "again")
    for a, b in zip(written, again):
        assert a.read_bytes() == b.read_bytes(), a.name


def test_write_figures_without_matplotlib(organised80, tmp_path, monkeypatch):
    write_figures(organised80, tmp_path / "with")
    _without_matplotlib(monkeypatch)
    with pytest.raises(ImportError):
        import matplotlib  # noqa: F401  (the patch works)
    written = write_figures(organised80, tmp_path / "without")
    assert [p.name for p in written] == list(CSV_NAMES)
    assert sorted(p.name for p in (tmp_path / "without").iterdir()) == sorted(CSV_NAMES)
    for name in CSV_NAMES:
        assert (tmp_path / "without" / name).read_bytes() == (tmp_path / "with" / name).read_bytes()


# -- 6. the commands ---------------------------------------------------------------------------------
def test_generate_then_check(tmp_path, capsys):
    folder = tmp_path / "plays"
    assert main(["setplays", "generate", "--n", "7", "--seed", "3", "--out", str(folder)]) == 0
    assert f"wrote 7 synthetic demonstrations (seed 3) to {folder}" in capsys.readouterr().out
    files = sorted(folder.glob("*.json"))
    assert len(files) == 7
    assert {sp.name: sp for sp in read_setplays(folder)} == {sp.name: sp for sp in generate_demonstrations(7, 3)}
    assert main(["setplays", "check", str(folder)]) == 0
    out = capsys.readouterr().out
    assert "7 of 7 files valid" in out
    assert out.count("ok: ") == 7 and "invalid" not in out


def test_generate_refuses_folder_with_setplays(tmp_path, capsys):
    folder = tmp_path / "plays"
    assert main(["setplays", "generate", "--n", "3", "--out", str(folder)]) == 0
    before = {p.name: p.read_bytes() for p in folder.iterdir()}
    with pytest.raises(SystemExit) as info:
        main(["setplays", "generate", "--n", "4", "--seed", "1", "--out", str(folder)])
    assert info.value.code == 2
    assert "--force" in capsys.readouterr().err
    assert {p.name: p.read_bytes() for p in folder.iterdir()} == before  # nothing written
    assert main(["setplays", "generate", "--n", "4", "--seed", "1", "--out", str(folder), "--force"]) == 0
    assert len(list(folder.glob("*.json"))) >= 4
    # --out naming a file
    (tmp_path / "file").write_text("x")
    with pytest.raises(SystemExit) as info:
        main(["setplays", "generate", "--n", "3", "--out", str(tmp_path / "file")])
    assert info.value.code == 2


def test_generate_refuses_folder_with_sexp_setplays(tmp_path):
    folder = tmp_path / "plays"
    folder.mkdir()
    (folder / "mine.sexp").write_text("(setplay)")
    with pytest.raises(SystemExit) as info:
        main(["setplays", "generate", "--n", "3", "--out", str(folder)])
    assert info.value.code == 2


@pytest.mark.parametrize("n", ["0", "-1", "100001", "x"])
def test_generate_bad_n_is_parser_error(tmp_path, n, capsys):
    with pytest.raises(SystemExit) as info:
        main(["setplays", "generate", "--n", n, "--out", str(tmp_path / "plays")])
    assert info.value.code == 2
    assert "error" in capsys.readouterr().err
    assert not (tmp_path / "plays").exists()


def test_check_reports_bad_file_and_place(tmp_path, capsys):
    folder = tmp_path / "plays"
    for sp in generate_demonstrations(2, 0):
        write_setplay(sp, folder / f"{sp.name}.json")
    bad, good = sorted(folder.glob("*.json"))
    doc = json.loads(bad.read_text())
    doc["steps"][0]["behaviours"][0]["action"] = "teleport"
    bad.write_text(json.dumps(doc))
    assert main(["setplays", "check", str(folder)]) == 1
    out = capsys.readouterr().out
    assert f"invalid: {bad}: steps[0].behaviours[0].action: unknown behaviour 'teleport'" in out
    assert f"ok: {good} (1 set play)" in out
    assert "1 of 2 files valid" in out
    # a file given by name, and a folder: each counted
    assert main(["setplays", "check", str(good)]) == 0
    assert "1 of 1 files valid" in capsys.readouterr().out


def test_check_missing_path_and_empty_folder(tmp_path, capsys):
    assert main(["setplays", "check", str(tmp_path / "missing.json")]) == 1
    out = capsys.readouterr().out
    assert f"invalid: {tmp_path / 'missing.json'}" in out and "0 of 1 files valid" in out
    (tmp_path / "empty").mkdir()
    assert main(["setplays", "check", str(tmp_path / "empty")]) == 1
    assert "no set-play files" in capsys.readouterr().out


def test_cluster_command(tmp_path, capsys):
    folder = tmp_path / "plays"
    assert main(["setplays", "generate", "--n", "30", "--out", str(folder)]) == 0
    capsys.readouterr()
    out = tmp_path / "out" / "clusters.json"
    assert main(["setplays", "cluster", str(folder), "--out", str(out), "--restarts", "2", "--seed", "5"]) == 0
    printed = capsys.readouterr().out
    cl = load_clustering(out)
    check_structure(cl)
    assert re.search(rf"^C\* = {cl.num_clusters}$", printed, re.M)
    assert "set plays: 30" in printed and "agreement with the" in printed
    assert cl.parameters["restarts"] == 2 and cl.parameters["seed"] == 5
    assert cl.parameters["distances"]["mirror"] is True
    # the plays are those of the folder, in file-name order
    assert [sp.name for sp in cl.setplays] == sorted(p.stem for p in folder.glob("*.json"))
    # the figures go next to --out by default
    figures = tmp_path / "out" / "clusters_figures"
    assert set(CSV_NAMES) <= {p.name for p in figures.iterdir()}
    assert f"figure files to {figures}" in printed
    # the same as organising in-process with the same parameters
    again = organise(read_setplays(folder), OrganiseConfig(restarts=2, seed=5))
    save_clustering(again, tmp_path / "again.json")
    assert (tmp_path / "again.json").read_bytes() == out.read_bytes()


def test_cluster_command_no_mirror(tmp_path, capsys):
    folder = tmp_path / "plays"
    main(["setplays", "generate", "--n", "20", "--out", str(folder)])
    out = tmp_path / "c.json"
    assert main(["setplays", "cluster", str(folder), "--out", str(out), "--restarts", "2", "--no-mirror",
                 "--figures", str(tmp_path / "f")]) == 0  # fmt: skip
    cl = load_clustering(out)
    assert cl.parameters["distances"]["mirror"] is False
    check_structure(cl)
    assert (tmp_path / "f" / CSV_NAMES[0]).is_file()


@pytest.mark.parametrize(
    "option, value", [("--m", "1"), ("--m", "0.5"), ("--restarts", "0"), ("--alpha", "-1"), ("--seed", "-2")]
)
def test_cluster_bad_options_are_parser_errors(tmp_path, option, value, capsys):
    folder = tmp_path / "plays"
    main(["setplays", "generate", "--n", "3", "--out", str(folder)])
    with pytest.raises(SystemExit) as info:
        main(["setplays", "cluster", str(folder), "--out", str(tmp_path / "c.json"), option, value])
    assert info.value.code == 2
    assert f"{option.lstrip('-')} must be" in capsys.readouterr().err
    assert not (tmp_path / "c.json").exists()


def test_cluster_refuses_two_plays(tmp_path, capsys):
    folder = tmp_path / "plays"
    main(["setplays", "generate", "--n", "2", "--out", str(folder)])
    with pytest.raises(SystemExit) as info:
        main(["setplays", "cluster", str(folder), "--out", str(tmp_path / "c.json")])
    assert info.value.code == 2
    assert "holds 2 set plays; organising needs at least 3" in capsys.readouterr().err
    assert not (tmp_path / "c.json").exists()


def test_cluster_bad_folder_is_error_status(tmp_path, capsys):
    (tmp_path / "plays").mkdir()
    (tmp_path / "plays" / "broken.json").write_text("{")
    assert main(["setplays", "cluster", str(tmp_path / "plays"), "--out", str(tmp_path / "c.json")]) == 1
    printed = capsys.readouterr().out
    assert printed.startswith("error: ") and "broken.json" in printed and "invalid JSON" in printed
    assert not (tmp_path / "c.json").exists()


def test_cluster_reads_a_library_file(tmp_path, capsys):
    plays = generate_demonstrations(10, 2)
    write_library(plays, tmp_path / "lib.json")
    out = tmp_path / "c.json"
    assert main(["setplays", "cluster", str(tmp_path / "lib.json"), "--out", str(out), "--restarts", "2"]) == 0
    cl = load_clustering(out)
    assert cl.setplays == plays  # a library keeps its order
    assert [setplay_to_dict(sp) for sp in cl.setplays] == [setplay_to_dict(sp) for sp in plays]
