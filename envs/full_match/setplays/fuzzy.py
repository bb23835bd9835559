r"""Relational fuzzy c-means (NERFCM), the Fuzzy Silhouette and the search for the number of clusters.

The seed (sections 3.2 and 4.1) clusters set plays with fuzzy c-means "modified" to use its new
distance norms, and picks the number of clusters :math:`C` by the Fuzzy Silhouette over
:math:`\sqrt{n}/2 \le C \le 2\sqrt{n}` with 10 random initialisations per value.

Why relational
    Object-data FCM (FACTS B.3) needs centroids :math:`v_i = \sum_j u_{ij}^m x_j / \sum_j u_{ij}^m`:
    there is no weighted mean of boolean expression trees, point sets or step lists, so plugging a
    custom distance into FCM's distance call (what ``fcmeans`` and ``scikit-fuzzy`` allow) still
    averages feature vectors. Relational FCM (Hathaway, Davenport & Bezdek 1989) works on the
    matrix :math:`R = [d_{jk}^2]` of squared dissimilarities only: a cluster is the vector
    :math:`v_i = u_i^m / \sum_j u_{ij}^m` of weights over the objects, and

    .. math:: d_{ij} = (R v_i)_j - \tfrac12\, v_i^\top R v_i

    is the squared distance of object :math:`j` to the (implicit) prototype :math:`i`. When
    :math:`R` holds squared Euclidean distances of points :math:`x_j`, :math:`d_{ij} = \|x_j -
    \bar x_i\|^2` with :math:`\bar x_i` FCM's centroid, so RFCM *is* FCM, iterate for iterate
    (tested). The memberships are FCM's, :math:`u_{ij} = 1 / \sum_k (d_{ij} / d_{kj})^{1/(m-1)}`,
    and the objective :math:`J_m = \sum_i \sum_j \sum_k u_{ij}^m u_{ik}^m r_{jk} /
    (2 \sum_j u_{ij}^m)` equals :math:`\sum_i \sum_j u_{ij}^m d_{ij}`.

Why NERF
    The set-play metrics are not Euclidean, so :math:`d_{ij}` can go negative and the
    memberships break. NERFCM (Hathaway & Bezdek 1994) repairs :math:`R` on the fly with the
    *beta-spread* :math:`R_\beta = R + \beta (M - I)` (:math:`M` all ones), which adds
    :math:`\tfrac{\beta}{2} \|v_i - e_j\|^2` to every :math:`d_{ij}`; when some :math:`d_{ij} < 0` it
    raises :math:`\beta` by the least amount that makes all of them non-negative,

    .. math:: \Delta\beta = \max_{d_{ij} < 0} \frac{-2 d_{ij}}{\|v_i - e_j\|^2},

    updates the :math:`d_{ij}` and goes on with :math:`R_{\beta + \Delta\beta}`. An object left at
    :math:`d_{ij} = 0` from some clusters shares its membership equally among them (the singular
    case of FCM). A large enough :math:`\beta` makes any dissimilarity Euclidean, so the repair
    always succeeds. :math:`\beta` is kept as a number: the relational distances on
    :math:`R_\beta` are those on :math:`R` plus :math:`\tfrac{\beta}{2}\|v_i - e_j\|^2`, so
    :math:`R` is never copied.

Stopping
    An update is the last when no membership changes by ``tol`` or more (FCM's rule), or when the
    memberships come back to those of two updates before and the update only permuted the
    clusters (each row within ``tol`` of a row of the previous memberships). The second case is a
    fixed fuzzy partition whose cluster labels swap at every update, which NERFCM can reach
    because :math:`R_\beta` is only repaired as far as the distances need, not made Euclidean, so
    the objective need not decrease (seen on the level-1 set-play distances: two clusters trading
    their members forever). Both count as converged.

Identical objects
    Objects with equal rows of :math:`R` (at dissimilarity 0 from each other, alike to all
    others: set plays with the same level-1 features) are iterated once, with their multiplicity.
    They start with identical memberships (random initial memberships are drawn per distinct
    object) and then keep them, also under the beta-spread, whose term depends on an object's own
    weight; the result is the iteration on all objects from that start, in a fraction of the time
    (the level-1 features of a few hundred demonstrations take under a hundred distinct values).

Fuzzy Silhouette (Campello & Hruschka 2006, FACTS B.4)
    With crisp labels from the largest membership, :math:`a_j` the mean dissimilarity of :math:`j`
    to the other members of its cluster, :math:`b_j` the least mean dissimilarity to the members of
    another cluster, :math:`s_j = (b_j - a_j) / \max(a_j, b_j)` (0 in a singleton cluster), and

    .. math:: FS = \frac{\sum_j (u_{pj} - u_{qj})^\alpha s_j}{\sum_j (u_{pj} - u_{qj})^\alpha}

    with :math:`p, q` the largest and second-largest memberships of :math:`j`. :math:`\alpha = 0`
    gives the crisp average silhouette. It is computed on the dissimilarities :math:`D` themselves
    (not on :math:`R = D^2`).

References
    R. J. Hathaway, J. W. Davenport, J. C. Bezdek, Pattern Recognition 22(2):205-212, 1989.
    R. J. Hathaway, J. C. Bezdek, Pattern Recognition 27(3):429-437, 1994.
    R. J. G. B. Campello, E. R. Hruschka, Fuzzy Sets and Systems 157(21):2858-2875, 2006.
    P. J. Rousseeuw, J. Comput. Appl. Math. 20:53-65, 1987 (the silhouette).
    L. Hubert, P. Arabie, Journal of Classification 2:193-218, 1985 (the adjusted Rand index).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field

import numpy as np

__all__ = [
    "NerfcmResult",
    "ClusterSearch",
    "nerfcm",
    "fcm_objective",
    "silhouette_values",
    "crisp_silhouette",
    "fuzzy_silhouette",
    "adjusted_rand_index",
    "search_clusters",
    "restart_seed",
]


# -- validation ------------------------------------------------------------------------------------
def _check_dissimilarity(matrix: object, name: str = "D") -> np.ndarray:
    """The matrix as floats if it is a dissimilarity matrix, else ValueError naming the problem."""
    a = np.asarray(matrix, dtype=float)
    if a.ndim != 2 or a.shape[0] != a.shape[1]:
        raise ValueError(f"{name} must be a square matrix, got shape {a.shape}")
    if a.shape[0] < 2:
        raise ValueError(f"{name} must hold at least 2 objects, got {a.shape[0]}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be finite (it has NaN or infinite entries)")
    if np.any(a < 0):
        raise ValueError(f"{name} must be non-negative (min {a.min():g})")
    if np.any(np.diag(a) != 0):
        raise ValueError(f"{name} must have a zero diagonal (max {np.abs(np.diag(a)).max():g})")
    scale = max(1.0, float(a.max()))
    asym = float(np.abs(a - a.T).max())
    if asym > 1e-9 * scale:
        raise ValueError(f"{name} must be symmetric (max |{name} - {name}.T| = {asym:g})")
    return a


def _check_c(c: object, n: int) -> int:
    if isinstance(c, bool) or not isinstance(c, (int, np.integer)) or not 2 <= c <= n - 1:
        raise ValueError(f"the number of clusters c must be an integer in 2..{n - 1} (n = {n}), got {c!r}")
    return int(c)


def _check_m(m: object) -> float:
    if isinstance(m, bool) or not isinstance(m, (int, float)) or not np.isfinite(m) or m <= 1:
        raise ValueError(f"the fuzzifier m must be a finite number > 1, got {m!r}")
    return float(m)


def _check_memberships(u: object, n: int) -> np.ndarray:
    a = np.asarray(u, dtype=float)
    if a.ndim != 2 or a.shape[1] != n or a.shape[0] < 2:
        raise ValueError(f"memberships must have shape (c, {n}) with c >= 2, got {a.shape}")
    if not np.all(np.isfinite(a)) or np.any(a < 0) or np.any(a > 1 + 1e-9):
        raise ValueError("memberships must be finite and in [0, 1]")
    if np.abs(a.sum(axis=0) - 1).max() > 1e-6:
        raise ValueError("each object's memberships must sum to 1 (columns of u)")
    return a


# -- NERFCM ----------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class NerfcmResult:
    """One NERFCM run.

    Attributes:
        u: memberships, (c, n); each column sums to 1.
        objective: :math:`J_m` of ``u`` on the *given* squared dissimilarities R (comparable
            between runs whatever beta each reached).
        iterations: membership updates done.
        converged: the last update changed no membership by ``tol`` or more, possibly up to a
            relabelling of the clusters (see the module docs); False when ``max_iter`` ran out.
        beta: the final beta-spread (0 when R never needed repair, e.g. Euclidean R).
        m: the fuzzifier.
        initial: the starting memberships, (c, n).
    """

    u: np.ndarray
    objective: float
    iterations: int
    converged: bool
    beta: float
    m: float
    initial: np.ndarray = field(repr=False)

    @property
    def labels(self) -> np.ndarray:
        """Crisp labels: the cluster of largest membership (ties to the lowest index)."""
        return np.argmax(self.u, axis=0)


def fcm_objective(r: object, u: object, m: float) -> float:
    """:math:`J_m = \\sum_i (w_i^\\top R w_i) / (2 \\sum_j w_{ij})`, :math:`w_i = u_i^m` (the
    relational form of FCM's :math:`\\sum_{ij} u_{ij}^m \\|x_j - v_i\\|^2`), for squared
    dissimilarities ``r`` (n, n) and memberships ``u`` (c, n)."""
    rr = _check_dissimilarity(r, "R")
    return _objective(rr, None, _check_memberships(u, rr.shape[0]), _check_m(m))


def _objective(r: np.ndarray, counts: np.ndarray | None, u: np.ndarray, m: float) -> float:
    w = u * u if m == 2.0 else u**m
    if counts is not None:
        w = w * counts  # every copy of an object weighs in
    s = w.sum(axis=1)
    quad = np.einsum("ik,ik->i", w @ r, w)
    ok = s > 0  # an all-zero row (a cluster nobody belongs to) contributes nothing
    return float((quad[ok] / (2.0 * s[ok])).sum())


def _memberships(d: np.ndarray, m: float, singular: bool) -> np.ndarray:
    """FCM memberships from non-negative squared distances d (c, k). With ``singular`` (some d is
    0), a column with zeros shares its membership equally among its zero entries."""
    if not singular:
        inv = 1.0 / d if m == 2.0 else (d.min(axis=0) / d) ** (1.0 / (m - 1.0))  # ratios <= 1: no overflow
        return inv / inv.sum(axis=0)
    dmin = d.min(axis=0)
    zero = dmin <= 0.0
    ok = ~zero
    u = np.empty_like(d)
    inv = (dmin[ok] / d[:, ok]) ** (1.0 / (m - 1.0))
    u[:, ok] = inv / inv.sum(axis=0)
    hit = d[:, zero] <= 0.0
    u[:, zero] = hit / hit.sum(axis=0)
    return u


def _rng(seed: int | np.random.Generator | None) -> np.random.Generator:
    return seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)


def _random_memberships(c: int, n: int, rng: np.random.Generator) -> np.ndarray:
    u = rng.random((c, n)) + 1e-12  # never an all-zero column
    return u / u.sum(axis=0)


@dataclass(frozen=True, eq=False)
class _Distinct:
    """The distinct objects of R (equal rows: objects at dissimilarity 0 from each other and alike
    to all others), their multiplicities and each object's distinct index."""

    r: np.ndarray  # (k, k)
    counts: np.ndarray | None  # (k,), None when all objects are distinct
    inverse: np.ndarray | None  # (n,)
    first: np.ndarray | None  # (k,): an object of each distinct kind

    @classmethod
    def of(cls, r: np.ndarray) -> _Distinct:
        first, inverse, counts = np.unique(r, axis=0, return_index=True, return_inverse=True, return_counts=True)[1:]
        if len(first) == r.shape[0]:
            return cls(r, None, None, None)
        return cls(r[np.ix_(first, first)], counts.astype(float), inverse.reshape(-1), first)

    def reduce(self, d: np.ndarray) -> np.ndarray:
        return d if self.first is None else d[np.ix_(self.first, self.first)]

    def expand(self, u: np.ndarray) -> np.ndarray:
        return u if self.inverse is None else u[:, self.inverse]


def _nerfcm(
    r: np.ndarray, counts: np.ndarray | None, u: np.ndarray, m: float, tol: float, max_iter: int
) -> tuple[np.ndarray, int, bool, float]:
    """The NERFCM iteration from memberships u (c, k) on the squared dissimilarities r (k, k) of
    k objects, object g standing for ``counts[g]`` identical ones (all 1 when None) that share its
    memberships. Returns (u, iterations, converged, beta). Inputs are already checked.

    beta is kept as a number: R_beta's relational distances are R's plus (beta / 2) ||v_i - e_j||^2,
    which needs no copy of R, and stays exact with multiplicities (the object's own weight v_ij
    enters, and is shared by identical objects).
    """
    beta = 0.0
    eps = 1e-12 * max(1.0, float(r.max()))  # a negative d above -eps is rounding, not non-Euclidean
    converged = False
    iterations = 0
    older = None  # the memberships before u: a 2-cycle of relabellings is a fixed partition
    while iterations < max_iter:
        iterations += 1
        w = u * u if m == 2.0 else u**m
        wn = w if counts is None else w * counts
        total = wn.sum(axis=1, keepdims=True)
        v = w / total  # (c, k): an object's weight in prototype i
        a = v if counts is None else wn / total  # (c, k): the weight of all copies of the object
        rv = a @ r  # (R v_i)_j (R symmetric)
        d = rv - 0.5 * np.einsum("ik,ik->i", rv, a)[:, None]
        low = float(d.min())
        if beta > 0.0 or low < -eps:
            gap = np.einsum("ik,ik->i", a, v)[:, None] - 2.0 * v + 1.0  # ||v_i - e_j||^2
            if beta > 0.0:
                d += 0.5 * beta * gap
                low = float(d.min())
            if low < -eps:
                # the beta-spread: the least increase that makes every d_ij >= 0 (Hathaway & Bezdek 1994)
                neg = (d < 0.0) & (gap > 0.0)
                dbeta = float(np.max(-2.0 * d[neg] / gap[neg]))
                d += 0.5 * dbeta * gap
                beta += dbeta
                low = float(d.min())
        np.maximum(d, 0.0, out=d)
        new = _memberships(d, m, singular=low <= 0.0)
        change = float(np.abs(new - u).max())
        if change < tol or (older is not None and float(np.abs(new - older).max()) < tol and _relabelled(new, u, tol)):
            u = new
            converged = True
            break
        older, u = u, new
    return u, iterations, converged, beta


def _relabelled(a: np.ndarray, b: np.ndarray, tol: float) -> bool:
    """Whether the rows of a are those of b, each within tol, in some order (a perfect matching of
    the rows, found by augmenting paths)."""
    close = np.abs(a[:, None, :] - b[None, :, :]).max(axis=2) < tol  # (c, c)
    options = [np.flatnonzero(row).tolist() for row in close]
    owner = [-1] * len(options)  # owner[j]: the row of a matched to row j of b

    def augment(i: int, seen: list[bool]) -> bool:
        for j in options[i]:
            if not seen[j]:
                seen[j] = True
                if owner[j] < 0 or augment(owner[j], seen):
                    owner[j] = i
                    return True
        return False

    return all(augment(i, [False] * len(options)) for i in range(len(options)))


def _run(distinct: _Distinct, u: np.ndarray, m: float, tol: float, max_iter: int) -> tuple[NerfcmResult, np.ndarray]:
    """NERFCM on the distinct objects; the result for all objects, and the distinct memberships."""
    uk, iterations, converged, beta = _nerfcm(distinct.r, distinct.counts, u, m, tol, max_iter)
    objective = _objective(distinct.r, distinct.counts, uk, m)
    result = NerfcmResult(distinct.expand(uk), objective, iterations, converged, beta, m, distinct.expand(u))
    return result, uk


def nerfcm(
    r: object,
    c: int,
    m: float = 2.0,
    *,
    seed: int | np.random.Generator | None = None,
    u0: object | None = None,
    tol: float = 1e-5,
    max_iter: int = 500,
) -> NerfcmResult:
    """Non-Euclidean relational fuzzy c-means on squared dissimilarities ``r`` (= D**2), (n, n).

    Args:
        r: squared dissimilarities: square, symmetric, finite, non-negative, zero diagonal.
        c: number of clusters, 2..n-1.
        m: fuzzifier, > 1.
        seed: seeds the random initial memberships when ``u0`` is not given (an int or a numpy
            Generator; the same seed gives the same result). They are uniform draws, each
            column normalised, one per *distinct* object: identical objects (equal rows of
            ``r``) start, and so stay, with identical memberships, and the iteration runs on the
            distinct objects with multiplicities, exactly as on all of them, in a fraction of
            the time when there are many duplicates (level-1 features often coincide).
        u0: initial memberships (c, n), columns summing to 1 (then every object is iterated).
        tol: stop when no membership changes by ``tol`` or more in an update.
        max_iter: most membership updates.
    """
    rr = _check_dissimilarity(r, "R")
    n = rr.shape[0]
    c = _check_c(c, n)
    m = _check_m(m)
    tol, max_iter = _check_stop(tol, max_iter)
    if u0 is None:
        distinct = _Distinct.of(rr)
        u = _random_memberships(c, distinct.r.shape[0], _rng(seed))
    else:
        distinct = _Distinct(rr, None, None, None)
        u = _check_memberships(u0, n)
        if u.shape[0] != c:
            raise ValueError(f"u0 has {u.shape[0]} clusters, expected c = {c}")
        u = u.copy()
    return _run(distinct, u, m, tol, max_iter)[0]


def _check_stop(tol: object, max_iter: object) -> tuple[float, int]:
    if isinstance(tol, bool) or not isinstance(tol, (int, float)) or not np.isfinite(tol) or tol < 0:
        raise ValueError(f"tol must be a finite number >= 0, got {tol!r}")
    if isinstance(max_iter, bool) or not isinstance(max_iter, (int, np.integer)) or max_iter < 1:
        raise ValueError(f"max_iter must be an integer >= 1, got {max_iter!r}")
    return float(tol), int(max_iter)


# -- silhouettes -----------------------------------------------------------------------------------
def silhouette_values(d: object, labels: object) -> np.ndarray:
    """Rousseeuw's silhouette :math:`s_j` of each object for crisp ``labels`` on dissimilarities ``d``.

    Only clusters with members exist (a label nobody has is no cluster). :math:`s_j = 0` when
    :math:`j` is alone in its cluster, when there is a single cluster (no :math:`b_j`), and when
    :math:`a_j = b_j = 0`.
    """
    dd = _check_dissimilarity(d)
    lab = np.asarray(labels)
    if lab.shape != (dd.shape[0],):
        raise ValueError(f"labels must have shape ({dd.shape[0]},), got {lab.shape}")
    return _silhouette(dd, lab)


def _silhouette(dd: np.ndarray, lab: np.ndarray, counts: np.ndarray | None = None) -> np.ndarray:
    """Silhouettes of the objects of dd (k, k), object g standing for ``counts[g]`` identical
    ones (at dissimilarity 0 from each other) with the same label."""
    n = dd.shape[0]
    _, own = np.unique(lab, return_inverse=True)
    own = own.reshape(-1)
    k = int(own.max()) + 1
    if k < 2:
        return np.zeros(n)
    onehot = np.zeros((n, k))
    onehot[np.arange(n), own] = 1.0 if counts is None else counts
    sizes = onehot.sum(axis=0)
    sums = dd @ onehot  # (n, k): total dissimilarity of j to each cluster (d_jj = 0)
    size = sizes[own]
    with np.errstate(divide="ignore", invalid="ignore"):
        a = sums[np.arange(n), own] / (size - 1.0)
        means = sums / sizes
    means[np.arange(n), own] = np.inf
    b = means.min(axis=1)
    top = np.maximum(a, b)
    s = np.zeros(n)
    ok = (size > 1) & (top > 0)
    s[ok] = (b[ok] - a[ok]) / top[ok]
    return s


def crisp_silhouette(d: object, labels: object) -> float:
    """The average silhouette width of crisp ``labels``."""
    return float(silhouette_values(d, labels).mean())


def fuzzy_silhouette(d: object, u: object, alpha: float = 1.0) -> float:
    """Campello & Hruschka's Fuzzy Silhouette of memberships ``u`` (c, n) on dissimilarities ``d``.

    :math:`FS = \\sum_j (u_{pj} - u_{qj})^\\alpha s_j / \\sum_j (u_{pj} - u_{qj})^\\alpha`, the
    :math:`s_j` of :func:`silhouette_values` for the argmax labels (ties to the lowest cluster).
    ``alpha = 0`` gives the crisp average silhouette (``0**0 = 1``). When no object has a
    membership above its second largest (all weights 0, e.g. all memberships equal), the index is
    undefined (0/0) and is defined here as 0: no object is assigned with any confidence, so there
    is no evidence of structure.
    """
    dd = _check_dissimilarity(d)
    uu = _check_memberships(u, dd.shape[0])
    if isinstance(alpha, bool) or not isinstance(alpha, (int, float)) or not np.isfinite(alpha) or alpha < 0:
        raise ValueError(f"alpha must be a finite number >= 0, got {alpha!r}")
    s = _silhouette(dd, np.argmax(uu, axis=0))
    return _weighted_silhouette(uu, s, float(alpha))


def _weighted_silhouette(u: np.ndarray, s: np.ndarray, alpha: float, counts: np.ndarray | None = None) -> float:
    top2 = np.partition(u, u.shape[0] - 2, axis=0)[-2:]
    w = np.power(np.maximum(top2[1] - top2[0], 0.0), alpha)
    if counts is not None:
        w = w * counts
    total = float(w.sum())
    return float((w * s).sum() / total) if total > 0 else 0.0


# -- adjusted Rand index ---------------------------------------------------------------------------
def adjusted_rand_index(labels_a: object, labels_b: object) -> float:
    """Hubert & Arabie's adjusted Rand index of two partitions of the same objects.

    :math:`ARI = (\\sum_{ij} \\binom{n_{ij}}{2} - E) / (\\tfrac12 (A + B) - E)` with
    :math:`A = \\sum_i \\binom{a_i}{2}`, :math:`B = \\sum_j \\binom{b_j}{2}`,
    :math:`E = A B / \\binom{n}{2}` (:math:`n_{ij}` the contingency table, :math:`a, b` its
    margins). 1 for identical partitions (up to relabelling), about 0 for independent ones. The
    denominator vanishes only when both partitions are all singletons or both a single cluster,
    i.e. identical: 1 then (and for n < 2).
    """
    a, b = np.asarray(labels_a), np.asarray(labels_b)
    if a.ndim != 1 or a.shape != b.shape:
        raise ValueError(f"label arrays must be 1-d and of equal length, got shapes {a.shape} and {b.shape}")
    n = a.shape[0]
    if n < 2:
        return 1.0
    _, ia = np.unique(a, return_inverse=True)
    _, ib = np.unique(b, return_inverse=True)
    table = np.zeros((ia.max() + 1, ib.max() + 1), dtype=np.int64)
    np.add.at(table, (ia, ib), 1)
    comb = lambda x: x * (x - 1) / 2.0
    index = float(comb(table).sum())
    sa, sb = float(comb(table.sum(axis=1)).sum()), float(comb(table.sum(axis=0)).sum())
    expected = sa * sb / comb(n)
    top = 0.5 * (sa + sb)
    if top == expected:
        return 1.0
    return (index - expected) / (top - expected)


# -- the search over c -----------------------------------------------------------------------------
def restart_seed(seed: int, c: int, restart: int) -> np.random.Generator:
    """The generator of restart ``restart`` for ``c`` clusters: ``SeedSequence([seed, c, restart])``,
    so each run is reproducible on its own and independent of the other values searched."""
    return np.random.default_rng(np.random.SeedSequence([seed, c, restart]))


@dataclass(frozen=True, eq=False)
class ClusterSearch:
    """The result of :func:`search_clusters`.

    Attributes:
        c_values: the numbers of clusters tried, in the order given.
        fs: the silhouette curve: the kept run's Fuzzy Silhouette for each c, (len(c_values),).
        fs_all: every run's FS, (len(c_values), restarts).
        objectives: every run's J_m, (len(c_values), restarts).
        best_c: c*, the c of the largest FS (ties to the smallest c).
        u: the memberships of c*'s kept run, (c*, n).
        labels: its crisp labels (argmax), (n,).
        runs: the kept run for each c.
    """

    c_values: tuple[int, ...]
    fs: np.ndarray
    fs_all: np.ndarray
    objectives: np.ndarray
    best_c: int
    u: np.ndarray
    labels: np.ndarray
    runs: dict[int, NerfcmResult] = field(repr=False)

    @property
    def curve(self) -> dict[int, float]:
        """c -> best FS."""
        return {c: float(f) for c, f in zip(self.c_values, self.fs)}


def search_clusters(
    d: object,
    c_values: Iterable[int],
    restarts: int = 10,
    m: float = 2.0,
    seed: int = 0,
    alpha: float = 1.0,
    *,
    tol: float = 1e-5,
    max_iter: int = 500,
    on_run: Callable[[], None] | None = None,
) -> ClusterSearch:
    """NERFCM on ``R = d**2`` for each c of ``c_values``, ``restarts`` times each, scored by the
    Fuzzy Silhouette on ``d``: the seed's procedure for choosing :math:`C^{(1)}` and :math:`C^{(2)}`.

    Restart ``k`` for ``c`` starts from random memberships drawn from :func:`restart_seed`
    ``(seed, c, k)``, one column per distinct object as in :func:`nerfcm`. A run whose crisp
    partition leaves a cluster empty (prototypes that coincide, as on data with many identical
    objects) is not a partition into c clusters: its FS is NaN, and it is kept only when every run
    of that c is (its FS then stays NaN and c cannot be chosen). Otherwise, for each c the run
    with the best FS is kept (ties, to 1e-12, go to the lower objective, then to the earlier
    restart); c* is the c with the largest kept FS (ties to the smallest c).

    Args:
        d: dissimilarities (n, n): square, symmetric, finite, non-negative, zero diagonal.
        c_values: the numbers of clusters to try, each in 2..n-1, no repeats.
        restarts: random initialisations per c, >= 1.
        m: fuzzifier, > 1.
        seed: non-negative integer; the run for (c, restart) depends on (seed, c, restart) only.
        alpha: the Fuzzy Silhouette's exponent, >= 0.
        tol, max_iter: NERFCM's stopping rule (:func:`nerfcm`).
        on_run: called after each of the ``len(c_values) * restarts`` runs (progress bars).

    Raises:
        ValueError: naming the first argument that is not as above.
    """
    dd = _check_dissimilarity(d)
    n = dd.shape[0]
    cs = tuple(c_values)
    if not cs:
        raise ValueError("c_values must not be empty")
    cs = tuple(_check_c(c, n) for c in cs)
    if len(set(cs)) != len(cs):
        raise ValueError(f"c_values repeat a value: {list(cs)}")
    m = _check_m(m)
    if isinstance(restarts, bool) or not isinstance(restarts, (int, np.integer)) or restarts < 1:
        raise ValueError(f"restarts must be an integer >= 1, got {restarts!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
    if isinstance(alpha, bool) or not isinstance(alpha, (int, float)) or not np.isfinite(alpha) or alpha < 0:
        raise ValueError(f"alpha must be a finite number >= 0, got {alpha!r}")
    tol, max_iter = _check_stop(tol, max_iter)
    r = dd * dd
    distinct = _Distinct.of(r)
    k_distinct = distinct.r.shape[0]
    dk = distinct.reduce(dd)  # silhouettes on the distinct objects, weighted by their counts
    fs_all = np.zeros((len(cs), restarts))
    objectives = np.zeros((len(cs), restarts))
    runs: dict[int, NerfcmResult] = {}
    for ci, c in enumerate(cs):
        candidates = []
        for k in range(restarts):
            u0 = _random_memberships(c, k_distinct, restart_seed(int(seed), c, k))
            run, uk = _run(distinct, u0, m, tol, max_iter)
            crisp = np.argmax(uk, axis=0)
            if np.unique(crisp).size < c:  # coincident prototypes: not a partition into c clusters
                fs_all[ci, k] = np.nan
            else:
                s_k = _silhouette(dk, crisp, distinct.counts)
                fs_all[ci, k] = _weighted_silhouette(uk, s_k, float(alpha), distinct.counts)
            objectives[ci, k] = run.objective
            candidates.append(run)
            if on_run is not None:
                on_run()
        runs[c] = candidates[_kept(fs_all[ci], objectives[ci])]
    fs = np.array([fs_all[ci, _kept(fs_all[ci], objectives[ci])] for ci in range(len(cs))])
    if np.all(np.isnan(fs)):
        raise ValueError(f"no number of clusters in {list(cs)} gave that many non-empty clusters in any restart")
    top = np.nanmax(fs)
    best_c = min(c for c, f in zip(cs, fs) if f >= top - 1e-12)
    return ClusterSearch(
        c_values=cs,
        fs=fs,
        fs_all=fs_all,
        objectives=objectives,
        best_c=best_c,
        u=runs[best_c].u,
        labels=runs[best_c].labels,
        runs=runs,
    )


def _kept(fs: np.ndarray, objectives: np.ndarray) -> int:
    """Index of the kept restart: the best FS; within 1e-12 of it, the lower objective, then the earlier."""
    fs = np.where(np.isnan(fs), -10.0, fs)  # degenerate runs (empty clusters, FS NaN) only when nothing else
    best = 0
    for k in range(1, len(fs)):
        if fs[k] > fs[best] + 1e-12 or (abs(fs[k] - fs[best]) <= 1e-12 and objectives[k] < objectives[best]):
            best = k
    return best
