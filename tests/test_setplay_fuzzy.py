"""NERFCM, the Fuzzy Silhouette, the adjusted Rand index and the search over the number of clusters."""

from __future__ import annotations

import numpy as np
import pytest

from soccerzoo.envs.full_match.setplays import fuzzy


def euclidean(x: np.ndarray) -> np.ndarray:
    return np.sqrt(((x[:, None, :] - x[None, :, :]) ** 2).sum(axis=-1))


def blobs(seed: int = 0, k: int = 4, per: int = 12, spread: float = 0.3) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    centres = np.array([[0.0, 0.0], [10.0, 0.0], [0.0, 10.0], [10.0, 10.0], [5.0, 20.0]])[:k]
    x = np.concatenate([c + spread * rng.standard_normal((per, 2)) for c in centres])
    return x, np.repeat(np.arange(k), per)


def reference_fcm(x: np.ndarray, u: np.ndarray, m: float, iterations: int) -> np.ndarray:
    """Plain object-data FCM (FACTS B.3): centroids, squared Euclidean distances, memberships."""
    for _ in range(iterations):
        w = u**m
        v = (w @ x) / w.sum(axis=1, keepdims=True)
        d2 = ((x[None, :, :] - v[:, None, :]) ** 2).sum(axis=-1)
        u = 1.0 / ((d2[:, None, :] / d2[None, :, :]) ** (1.0 / (m - 1.0))).sum(axis=1)
    return u


# -- NERFCM ----------------------------------------------------------------------------------------
@pytest.mark.parametrize("m", [2.0, 1.6, 3.0])
def test_nerfcm_is_fcm_on_euclidean_data(m):
    rng = np.random.default_rng(1)
    x = rng.uniform(0, 5, (30, 2))
    u0 = rng.random((3, 30))
    u0 /= u0.sum(axis=0)
    for iterations in (1, 5, 40):
        res = fuzzy.nerfcm(euclidean(x) ** 2, 3, m, u0=u0, tol=0.0, max_iter=iterations)
        assert res.iterations == iterations
        ref = reference_fcm(x, u0, m, iterations)
        assert np.allclose(res.u, ref, atol=1e-9)
        assert res.beta == 0.0
    # the relational objective is FCM's sum_ij u_ij^m ||x_j - v_i||^2
    w = res.u**m
    v = (w @ x) / w.sum(axis=1, keepdims=True)
    j_fcm = (w * ((x[None, :, :] - v[:, None, :]) ** 2).sum(axis=-1)).sum()
    assert res.objective == pytest.approx(j_fcm, rel=1e-9)
    assert fuzzy.fcm_objective(euclidean(x) ** 2, res.u, m) == pytest.approx(j_fcm, rel=1e-9)


def test_nerfcm_recovers_blobs_and_is_deterministic():
    x, truth = blobs()
    r = euclidean(x) ** 2
    res = fuzzy.nerfcm(r, 4, seed=3)
    assert res.converged
    assert fuzzy.adjusted_rand_index(res.labels, truth) == 1.0
    again = fuzzy.nerfcm(r, 4, seed=3)
    assert np.array_equal(res.u, again.u) and res.iterations == again.iterations
    gen = fuzzy.nerfcm(r, 4, seed=np.random.default_rng(3))
    assert np.array_equal(res.u, gen.u)
    assert not np.array_equal(res.u, fuzzy.nerfcm(r, 4, seed=4).u)


def star(leaves: int) -> np.ndarray:
    """A centre at 1 from each leaf, leaves at 2 from each other: a metric with no Euclidean
    embedding (the leaves' simplex has circumradius above 1)."""
    d = np.full((leaves + 1, leaves + 1), 2.0)
    d[0, :] = d[:, 0] = 1.0
    np.fill_diagonal(d, 0.0)
    return d


def test_beta_spread_engages_on_non_euclidean_data():
    d = np.zeros((14, 14))
    d[:7, :7] = star(6)
    d[7:, 7:] = star(6)
    d[:7, 7:] = d[7:, :7] = 6.0
    np.fill_diagonal(d, 0.0)
    for seed in range(5):
        res = fuzzy.nerfcm(d**2, 2, seed=seed)
        assert res.beta > 0
        assert np.all(np.isfinite(res.u))
        assert np.all((res.u >= 0) & (res.u <= 1))
        assert np.allclose(res.u.sum(axis=0), 1.0)
        assert fuzzy.adjusted_rand_index(res.labels, np.repeat([0, 1], 7)) == 1.0


def test_beta_spread_value_on_one_star():
    # with uniform memberships every prototype weighs all 7 objects equally: the centre's relational
    # distance is 6/7 - (12 + 120) / 49 / 2 < 0, and beta must lift it exactly to 0
    d = star(6)
    u0 = np.full((2, 7), 0.5)
    res = fuzzy.nerfcm(d**2, 2, u0=u0, tol=0.0, max_iter=1)
    v = np.full(7, 1 / 7)
    dc = 6 / 7 - 0.5 * (v @ d**2 @ v)
    gap = (v @ v) - 2 / 7 + 1
    assert res.beta == pytest.approx(-2 * dc / gap)
    assert np.allclose(res.u[:, 0], 0.5)  # the centre sits on both prototypes (singular case)


def test_duplicates_are_iterated_once_exactly():
    x, _ = blobs(seed=2, k=3, per=6)
    x = np.concatenate([x, x[:5], x[:2]])  # duplicated objects
    r = euclidean(x) ** 2
    fast = fuzzy.nerfcm(r, 3, seed=5)
    assert np.allclose(fast.initial[:, -2:], fast.initial[:, :2])  # identical objects start alike
    full = fuzzy.nerfcm(r, 3, u0=fast.initial)  # every object iterated
    assert np.allclose(fast.u, full.u, atol=1e-10)
    assert fast.iterations == full.iterations
    assert fast.objective == pytest.approx(full.objective)


def test_nerfcm_validation():
    x, _ = blobs()
    r = euclidean(x) ** 2
    with pytest.raises(ValueError, match="square"):
        fuzzy.nerfcm(r[:5], 2)
    with pytest.raises(ValueError, match="symmetric"):
        bad = r.copy()
        bad[0, 1] += 1
        fuzzy.nerfcm(bad, 2)
    with pytest.raises(ValueError, match="finite"):
        bad = r.copy()
        bad[0, 1] = bad[1, 0] = np.nan
        fuzzy.nerfcm(bad, 2)
    with pytest.raises(ValueError, match="non-negative"):
        bad = r.copy()
        bad[0, 1] = bad[1, 0] = -1
        fuzzy.nerfcm(bad, 2)
    with pytest.raises(ValueError, match="diagonal"):
        bad = r.copy()
        bad[0, 0] = 1
        fuzzy.nerfcm(bad, 2)
    with pytest.raises(ValueError, match="clusters"):
        fuzzy.nerfcm(r, 1)
    with pytest.raises(ValueError, match="clusters"):
        fuzzy.nerfcm(r, len(r))
    with pytest.raises(ValueError, match="fuzzifier"):
        fuzzy.nerfcm(r, 2, m=1.0)
    with pytest.raises(ValueError, match="sum to 1"):
        fuzzy.nerfcm(r, 2, u0=np.full((2, len(r)), 0.2))
    with pytest.raises(ValueError, match="max_iter"):
        fuzzy.nerfcm(r, 2, max_iter=0)


# -- silhouettes -----------------------------------------------------------------------------------
def test_fuzzy_silhouette_by_hand():
    pts = np.array([0.0, 1.0, 5.0, 6.0, 20.0])
    d = np.abs(pts[:, None] - pts[None, :])
    u = np.array(
        [
            [0.9, 0.8, 0.3, 0.1, 0.1],
            [0.1, 0.2, 0.7, 0.9, 0.2],
            [0.0, 0.0, 0.0, 0.0, 0.7],
        ]
    )
    # labels 0 0 1 1 2; point 4 is alone (s = 0)
    s0 = (min(5.5, 20) - 1) / 5.5  # a = 1, b = min(mean(5, 6), 20)
    s1 = (min(4.5, 19) - 1) / 4.5
    s2 = (min(4.5, 15) - 1) / 4.5
    s3 = (min(5.5, 14) - 1) / 5.5
    s = np.array([s0, s1, s2, s3, 0.0])
    assert np.allclose(fuzzy.silhouette_values(d, [0, 0, 1, 1, 2]), s)
    w = np.array([0.8, 0.6, 0.4, 0.8, 0.5])  # largest minus second-largest membership
    assert fuzzy.fuzzy_silhouette(d, u) == pytest.approx((w * s).sum() / w.sum())
    assert fuzzy.fuzzy_silhouette(d, u, alpha=2.0) == pytest.approx((w**2 * s).sum() / (w**2).sum())
    assert fuzzy.fuzzy_silhouette(d, u, alpha=0.0) == pytest.approx(s.mean())
    assert fuzzy.crisp_silhouette(d, [0, 0, 1, 1, 2]) == pytest.approx(s.mean())


def test_alpha_zero_is_the_crisp_silhouette():
    x, _ = blobs(seed=4)
    d = euclidean(x)
    res = fuzzy.nerfcm(d**2, 5, seed=0)
    assert fuzzy.fuzzy_silhouette(d, res.u, alpha=0.0) == pytest.approx(fuzzy.crisp_silhouette(d, res.labels))


def test_silhouette_edge_cases():
    d = np.abs(np.arange(4.0)[:, None] - np.arange(4.0)[None, :])
    # all memberships equal: no object is assigned with any confidence -> 0 (documented)
    assert fuzzy.fuzzy_silhouette(d, np.full((2, 4), 0.5)) == 0.0
    # one cluster only: no b_j, every s_j = 0
    assert np.array_equal(fuzzy.silhouette_values(d, [1, 1, 1, 1]), np.zeros(4))
    # an empty argmax cluster (row 1 never the largest) is no cluster: same as two clusters
    u = np.array([[0.8, 0.7, 0.1, 0.2], [0.15, 0.2, 0.0, 0.1], [0.05, 0.1, 0.9, 0.7]])
    labels = np.argmax(u, axis=0)
    assert set(labels) == {0, 2}
    assert np.allclose(fuzzy.silhouette_values(d, labels), fuzzy.silhouette_values(d, [0, 0, 1, 1]))
    assert np.isfinite(fuzzy.fuzzy_silhouette(d, u))
    # coincident objects: a = b = 0 -> s = 0
    assert np.array_equal(fuzzy.silhouette_values(np.zeros((3, 3)), [0, 0, 1]), np.zeros(3))
    with pytest.raises(ValueError, match="memberships"):
        fuzzy.fuzzy_silhouette(d, np.full((1, 4), 1.0))
    with pytest.raises(ValueError, match="alpha"):
        fuzzy.fuzzy_silhouette(d, u, alpha=-1.0)


# -- adjusted Rand index ---------------------------------------------------------------------------
def test_adjusted_rand_index_known_values():
    assert fuzzy.adjusted_rand_index([0, 0, 1, 1], [0, 0, 1, 1]) == 1.0
    assert fuzzy.adjusted_rand_index([0, 0, 1, 1], [5, 5, 3, 3]) == 1.0  # relabelling
    assert fuzzy.adjusted_rand_index(["a", "a", "b"], [1, 1, 0]) == 1.0
    assert fuzzy.adjusted_rand_index([0, 0, 1, 1], [0, 0, 1, 2]) == pytest.approx(4 / 7)
    assert fuzzy.adjusted_rand_index([0, 0, 1, 1], [0, 1, 0, 1]) == pytest.approx(-0.5)
    assert fuzzy.adjusted_rand_index([0, 0, 0, 0], [0, 1, 2, 3]) == 0.0
    assert fuzzy.adjusted_rand_index([0, 1, 2], [2, 0, 1]) == 1.0  # all singletons
    assert fuzzy.adjusted_rand_index([0, 0, 0, 1, 1, 1], [0, 0, 1, 1, 2, 2]) == pytest.approx(0.8 / 3.3)
    # Hubert & Arabie's contingency formula on a 3 x 3 table, by hand
    a = [0] * 5 + [1] * 5 + [2] * 5
    b = [0, 0, 0, 0, 1] + [1, 1, 1, 2, 2] + [2, 2, 2, 0, 0]
    # n_ij: [[4,1,0],[0,3,2],[2,0,3]] -> sum C(n_ij,2) = 6+3+1+1+3 = 14; margins 5,5,5 and 6,4,5
    index, sa, sb = 14.0, 30.0, 15.0 + 6.0 + 10.0
    expected = sa * sb / 105.0
    assert fuzzy.adjusted_rand_index(a, b) == pytest.approx((index - expected) / (0.5 * (sa + sb) - expected))
    with pytest.raises(ValueError):
        fuzzy.adjusted_rand_index([0, 1], [0, 1, 2])


# -- the search over c -----------------------------------------------------------------------------
def test_search_clusters_picks_the_blobs():
    x, truth = blobs(seed=6, k=4)
    d = euclidean(x)
    res = fuzzy.search_clusters(d, range(2, 8), restarts=3, seed=1)
    assert res.best_c == 4
    assert res.c_values == tuple(range(2, 8))
    assert res.fs.shape == (6,) and res.fs_all.shape == (6, 3) and res.objectives.shape == (6, 3)
    assert np.allclose(res.fs, res.fs_all.max(axis=1))
    assert res.curve[4] == res.fs.max()
    assert res.u.shape == (4, len(x))
    assert fuzzy.adjusted_rand_index(res.labels, truth) == 1.0
    # the kept runs' FS are the fuzzy silhouettes of their memberships
    for c, run in res.runs.items():
        assert fuzzy.fuzzy_silhouette(d, run.u) == pytest.approx(res.curve[c], abs=1e-12)
    again = fuzzy.search_clusters(d, range(2, 8), restarts=3, seed=1)
    assert np.array_equal(res.fs_all, again.fs_all) and np.array_equal(res.u, again.u)
    # each run depends only on (seed, c, restart): a sub-search repeats its values
    sub = fuzzy.search_clusters(d, [5, 3], restarts=2, seed=1)
    assert np.array_equal(sub.fs_all, res.fs_all[[3, 1], :2])


def test_search_clusters_with_duplicates_matches_the_full_silhouette():
    x, _ = blobs(seed=8, k=3, per=5)
    x = np.concatenate([x, x[:4]])
    d = euclidean(x)
    res = fuzzy.search_clusters(d, [2, 3, 4], restarts=2, seed=0)
    for c, run in res.runs.items():
        assert fuzzy.fuzzy_silhouette(d, run.u) == pytest.approx(res.curve[c], abs=1e-12)


def test_search_clusters_validation():
    x, _ = blobs()
    d = euclidean(x)
    with pytest.raises(ValueError, match="clusters"):
        fuzzy.search_clusters(d, [1, 2])
    with pytest.raises(ValueError, match="clusters"):
        fuzzy.search_clusters(d, [len(d)])
    with pytest.raises(ValueError, match="empty"):
        fuzzy.search_clusters(d, [])
    with pytest.raises(ValueError, match="restarts"):
        fuzzy.search_clusters(d, [2], restarts=0)
    with pytest.raises(ValueError, match="fuzzifier"):
        fuzzy.search_clusters(d, [2], m=0.5)
    with pytest.raises(ValueError, match="symmetric"):
        bad = d.copy()
        bad[0, 3] += 0.5
        fuzzy.search_clusters(bad, [2])
    with pytest.raises(ValueError, match="diagonal"):
        fuzzy.search_clusters(d + 1.0, [2])
    with pytest.raises(ValueError, match="seed"):
        fuzzy.search_clusters(d, [2], seed=-1)
