r"""Distance norms for set plays: one metric per feature type of the seed, each with values in [0, 1].

The seed (section 3.2) clusters set plays in two levels with fuzzy c-means and "new distance norms
for features represented as a list of Steps, binary trees, a list of Cartesian pairs, and a list of
strings", without publishing them. This module defines them, each a *metric* (identity, symmetry,
triangle inequality) on the feature it compares, so that the relational clustering of
:mod:`.fuzzy` sees a proper dissimilarity. On :class:`~.language.Setplay` objects the distances are
pseudometrics: they ignore what the seed's features leave out (names, role names outside
conditions, behaviour targets and points, the ball of the scene), so two plays that differ only
there are at distance 0.

Scalars (counts and times)
    :math:`d(a, b) = \min(|a - b| / s, 1)` with a documented scale :math:`s`
    (:func:`scalar_distance`). :math:`|a - b|/s` is a metric and so is :math:`\min(d, 1)` of a
    metric :math:`d`: if :math:`d(x, y)` or :math:`d(y, z)` is clipped, the right side of the
    triangle inequality is at least 1; otherwise :math:`\min(d(x, z), 1) \le d(x, z) \le d(x, y) +
    d(y, z)`.

Boolean expression trees (conditions)
    The Zhang-Shasha (1989) edit distance :math:`T(a, b)` between ordered labelled trees, with
    unit insertion and deletion costs and a rename cost given by a metric :math:`\ell` on node
    labels with values in [0, 1] (:func:`tree_distance`). A label is a node's *kind* (its op with
    its role, target and play mode, as in :attr:`~.language.Condition.label`) and its numbers
    (region bounds, the ``time_after`` value); :math:`\ell = 1` between kinds, and within a kind
    the largest change of a number over its scale, clipped at 1 (:func:`label_distance`), so
    ``time_after(1)`` renamed ``time_after(1.5)`` costs 0.25 rather than a full rename (very small
    scales give the 0/1 cost on :attr:`~.language.Condition.label`). Tai's tree edit distance with a
    metric cost function (renames a metric, bounded by 2 = a deletion plus an insertion) is a metric
    on ordered forests. It is normalised by the *Steinhaus transform* with the empty forest
    :math:`\varnothing` as base point,

    .. math:: \delta(a, b) = \frac{2 T(a, b)}{T(a, \varnothing) + T(b, \varnothing) + T(a, b)}
              = \frac{2 T(a, b)}{|a| + |b| + T(a, b)}

    (:func:`condition_distance`; :math:`|a|` the number of nodes: emptying a tree takes one
    deletion per node). The Steinhaus transform of a metric is a metric for any base point (Deza &
    Deza, *Encyclopedia of Distances*, "metric transforms"), and :math:`\delta \le 1` because
    :math:`T(a, b) \le |a| + |b|`. Unlike :math:`T / (1 + T)` it is relative to the trees' sizes (one
    renamed leaf matters more in a one-node tree than in a ten-node one) and reaches 1 for trees
    with nothing in common.

Lists of Cartesian pairs (player positions)
    The OSPA metric of Schuhmacher, Vo & Vo (2008) of order :math:`p = 1` and cut-off :math:`c`
    between point sets :math:`X = \{x_1..x_m\}` and :math:`Y = \{y_1..y_n\}`, :math:`m \le n`,
    divided by :math:`c`:

    .. math:: d(X, Y) = \frac{1}{c\,n}\Big(\min_{\pi} \sum_{i=1}^{m} \min(\|x_i - y_{\pi(i)}\|, c)
              + c\,(n - m)\Big)

    over injections :math:`\pi`; :math:`d(\varnothing, \varnothing) = 0`,
    :math:`d(\varnothing, Y) = 1` (:func:`points_distance`). OSPA is a metric on finite point sets
    for :math:`1 \le p < \infty` (Schuhmacher et al. 2008) with values in :math:`[0, c]`. The default cut-off is
    :data:`CUTOFF` = 10 m, a third of the league's 30 m pitch: a participant placed 10 m or more
    away from every counterpart, or one with no counterpart, counts as fully different. Role names
    are ignored: the sets are matched by the optimal assignment (exact: a hand-written Hungarian
    algorithm, :func:`min_cost_assignment`, or brute force for tiny sets; the matrices use a
    vectorised exact dynamic programme over subsets).

Lists of strings (behaviours of the participants)
    The Levenshtein distance :math:`L(a, b)` (unit insertions, deletions and substitutions) is a
    metric on sequences; it is normalised by the Steinhaus transform with the empty list as base
    point, :math:`2L/(|a| + |b| + L)`, which is Yujian & Bo's (2007) normalised Levenshtein metric
    (:func:`strings_distance`). Plain :math:`L / \max(|a|, |b|)` is *not* a metric in general.

A step (the nine features (v.i)..(v.ix) of the seed)
    The weighted mean of (v.i) our players in the step and (v.ii) their players in the step
    (scalars, scale :attr:`DistanceParams.players_scale`), (v.iii) wait time and (v.iv) abort time
    (scalars; an abort time of 0, "no limit", is encoded as :data:`NO_LIMIT` s so it is at
    distance 1 from any finite limit), (v.v) our and (v.vi) their players' positions (OSPA),
    (v.vii) the next step (scalar on ``next_step - id``, 0 for a finishing step, scale
    :attr:`DistanceParams.next_scale`), (v.viii) the transition condition (trees) and (v.ix) the
    behaviours list (strings: the action of each of our placements in order, ``"wait"`` for a
    participant without a behaviour, since it then stands where the step placed it, which is what
    ``wait`` does) (:func:`step_distance`, weights :class:`StepWeights`, equal by default: the seed
    gives none). A convex combination of metrics is a metric.

Lists of steps (feature (v))
    The weighted edit distance :math:`G(a, b)` between the step sequences in chain order
    (``steps[0]`` then ``next_step``), with substitution cost the step distance (in [0, 1]) and
    insertion and deletion cost 1. Since the substitution cost is a metric on steps and
    :math:`\le 2` (the cost of a deletion plus an insertion), the costs form a metric on steps plus
    the empty symbol and :math:`G` is a metric (Wagner & Fischer 1974). :math:`G(a, \varnothing)`
    is the length of :math:`a`, so the Steinhaus transform :math:`2G/(|a| + |b| + G)` (Yujian & Bo's
    normalised generalised Levenshtein distance) is a metric in [0, 1] (:func:`steps_distance`).
    Dividing :math:`G` by the longer length is not a metric in general. This is the level-2
    distance.

Set plays, level 1 (features (i)..(iv))
    The weighted mean (:class:`Level1Weights`, equal by default) of our players number, their
    players number (scalars, scale ``players_scale``), the abort condition (trees) and the number
    of steps (scalar, scale ``steps_scale``) (:func:`level1_distance`).

Mirrored plays (optional)
    With ``DistanceParams(mirror=True)`` both set-play distances compare a play with the other and
    with its reflection across the x axis and take the smaller: the quotient pseudometric under
    the reflection, a metric on the features up to the reflection (see :class:`DistanceParams`).
    Off by default.

Matrices
    :func:`distance_matrix` evaluates any of these on all pairs; :func:`level1_matrix` and
    :func:`level2_matrix` are the fast paths (features extracted once per set play and per step,
    tree, string and point-set distances computed once per distinct value, the edit-distance
    recursion vectorised over all pairs of the same lengths). They agree with
    :func:`distance_matrix` up to rounding.

References
    K. Zhang, D. Shasha, SIAM J. Computing 18(6), 1989. K.-C. Tai, J. ACM 26(3), 1979.
    D. Schuhmacher, B.-T. Vo, B.-N. Vo, IEEE Trans. Signal Processing 56(8), 2008.
    L. Yujian, L. Bo, IEEE Trans. PAMI 29(6), 2007. R. A. Wagner, M. J. Fischer, J. ACM 21(1), 1974.
    H. W. Kuhn, Naval Research Logistics 2, 1955 (the Hungarian algorithm).
    M. M. Deza, E. Deza, *Encyclopedia of Distances*, Springer (the Steinhaus transform).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Hashable, Sequence
from dataclasses import dataclass, fields
from functools import lru_cache
from itertools import permutations

import numpy as np

from .language import Condition, Setplay, Step

__all__ = [
    "CUTOFF",
    "NO_LIMIT",
    "StepWeights",
    "Level1Weights",
    "DistanceParams",
    "DEFAULT_PARAMS",
    "StepFeatures",
    "SetplayFeatures",
    "scalar_distance",
    "node_label",
    "condition_key",
    "label_distance",
    "tree_distance",
    "condition_distance",
    "min_cost_assignment",
    "points_distance",
    "levenshtein",
    "strings_distance",
    "step_features",
    "step_distance",
    "chain",
    "setplay_features",
    "steps_distance",
    "level1_distance",
    "level2_distance",
    "distance_matrix",
    "level1_matrix",
    "level2_matrix",
]

CUTOFF = 10.0  # m: OSPA cut-off, a third of the league's 30 m pitch
NO_LIMIT = 1.0e6  # s: how an abort time of 0 ("no limit") enters the abort-time scalar


# -- parameters ------------------------------------------------------------------------------------
def _check_weights(obj: object) -> None:
    values = [getattr(obj, f.name) for f in fields(obj)]
    if any(not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0 for v in values) or sum(values) <= 0:
        raise ValueError(f"{type(obj).__name__} must be finite and non-negative with a positive sum, got {values}")


@dataclass(frozen=True)
class StepWeights:
    """Weights of the nine step features (v.i)..(v.ix); normalised to sum 1 when used."""

    our_count: float = 1.0  # (v.i) our players in the step
    their_count: float = 1.0  # (v.ii) their players in the step
    wait_time: float = 1.0  # (v.iii)
    abort_time: float = 1.0  # (v.iv)
    our_positions: float = 1.0  # (v.v) our players' positions (OSPA)
    their_positions: float = 1.0  # (v.vi) their players' positions (OSPA)
    next_step: float = 1.0  # (v.vii)
    condition: float = 1.0  # (v.viii) the transition condition (trees)
    behaviours: float = 1.0  # (v.ix) the behaviours list (strings)

    def __post_init__(self) -> None:
        _check_weights(self)

    def normalised(self) -> tuple[float, ...]:
        values = tuple(float(getattr(self, f.name)) for f in fields(self))
        total = sum(values)
        return tuple(v / total for v in values)


@dataclass(frozen=True)
class Level1Weights:
    """Weights of the level-1 features (i)..(iv); normalised to sum 1 when used."""

    our_players: float = 1.0  # (i)
    their_players: float = 1.0  # (ii)
    abort: float = 1.0  # (iii) the abort condition (trees)
    steps: float = 1.0  # (iv) the number of steps

    def __post_init__(self) -> None:
        _check_weights(self)

    def normalised(self) -> tuple[float, ...]:
        values = tuple(float(getattr(self, f.name)) for f in fields(self))
        total = sum(values)
        return tuple(v / total for v in values)


@dataclass(frozen=True)
class DistanceParams:
    """Weights and scales of the set-play distances.

    A scalar scale is the difference at which a feature counts as fully different (distance 1):

    * ``players_scale`` = 5 players (our or their players, in the play or in a step; set plays
      involve a few players of each side, at most 11);
    * ``steps_scale`` = 5 steps;
    * ``wait_scale`` = 5 s (wait times are a second or two);
    * ``abort_scale`` = 30 s (a step's abort time is seconds to tens of seconds; "no limit" is
      :data:`NO_LIMIT`, so it is at distance 1 from every finite limit);
    * ``next_scale`` = 2 (``next_step - id``, 0 for a finishing step: a chain's ordinary step is
      at 0.5 from a finishing one);
    * ``cutoff`` = :data:`CUTOFF` m, the OSPA cut-off;
    * ``region_scale`` = 5 m and ``value_scale`` = 2 s: renaming a condition node into one of the
      same kind costs the largest change of a region bound over 5 m, or of a ``time_after``
      value over 2 s, at most 1 (:func:`label_distance`); very small scales give the plain 0/1
      cost on labels.

    The time scales are wide on purpose: how long two spectators let the same step run is mostly
    their own timing, not the play (on the synthetic demonstrations, with ``mirror``, 2 s and 10 s
    scales lowered the level-2 clustering's adjusted Rand index against the play ideas from about
    0.5 to 0.35).

    ``mirror`` compares set plays up to the reflection ``y -> -y`` (FCPortugal's inversion,
    :meth:`~.language.Setplay.mirrored`): :math:`d'(a, b) = \\min(d(a, b), d(a, \\sigma b))`.
    The reflection is an isometry of every feature distance (positions are reflected, condition
    labels renamed one to one, counts, times and actions unchanged) and an involution, so
    :math:`d'` is the quotient pseudometric on the pairs :math:`\\{a, \\sigma a\\}`: still a
    metric (triangle inequality included) on the features. The plays' ``invertible`` flag is not
    consulted: using it for some pairs only would break the triangle inequality. Off by default
    (the seed compares the features as drawn); it needs :class:`~.language.Setplay` objects. On
    the synthetic demonstrations (every idea drawn on one side and mirrored in half of them) it
    raised the level-2 clustering's adjusted Rand index against the play ideas from about 0.35 to
    0.55.
    """

    step_weights: StepWeights = StepWeights()
    level1_weights: Level1Weights = Level1Weights()
    players_scale: float = 5.0
    steps_scale: float = 5.0
    wait_scale: float = 5.0
    abort_scale: float = 30.0
    next_scale: float = 2.0
    cutoff: float = CUTOFF
    region_scale: float = 5.0
    value_scale: float = 2.0
    mirror: bool = False

    def __post_init__(self) -> None:
        for name in _SCALES:
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
                raise ValueError(f"DistanceParams.{name} must be a finite positive number, got {v!r}")
        if not isinstance(self.step_weights, StepWeights) or not isinstance(self.level1_weights, Level1Weights):
            raise ValueError("DistanceParams needs StepWeights and Level1Weights")
        if not isinstance(self.mirror, bool):
            raise ValueError(f"DistanceParams.mirror must be True or False, got {self.mirror!r}")


_SCALES = (
    "players_scale",
    "steps_scale",
    "wait_scale",
    "abort_scale",
    "next_scale",
    "cutoff",
    "region_scale",
    "value_scale",
)
DEFAULT_PARAMS = DistanceParams()


# -- scalars ---------------------------------------------------------------------------------------
def scalar_distance(a: float, b: float, scale: float) -> float:
    """``min(|a - b| / scale, 1)``: a metric on the reals with values in [0, 1]."""
    if not scale > 0:
        raise ValueError(f"scale must be positive, got {scale!r}")
    return min(abs(float(a) - float(b)) / scale, 1.0)


def _scalar_matrix(values: Sequence[float], scale: float) -> np.ndarray:
    v = np.asarray(values, dtype=float)
    return np.minimum(np.abs(v[:, None] - v[None, :]) / scale, 1.0)


# -- trees -----------------------------------------------------------------------------------------
NodeLabel = tuple  # (kind, region bounds (0 or 4 floats), value (0 or 1 float))
TreeKey = tuple  # (NodeLabel, child_key, child_key, ...): what the tree distance sees of a condition


Roles = tuple  # (our_players, their_players) of a set play: names -> canonical "ours0", "theirs1"


def _canonical(name: str | None, roles: Roles | None) -> str | None:
    """A role's canonical name (its side and place in the set play's role lists): how a spectator
    names the roles does not change what the play does."""
    if name is None or roles is None:
        return name
    ours, theirs = roles
    if name in ours:
        return f"ours{ours.index(name)}"
    if name in theirs:
        return f"theirs{theirs.index(name)}"
    return name  # "us", "them"


def node_label(c: Condition, roles: Roles | None = None) -> NodeLabel:
    """A node's label for the tree distance: its *kind* (the op and its role, target and play mode:
    ``"player_in:ours1"``, roles canonical when the set play's ``roles`` are given) and its numbers
    (the region's bounds, the ``time_after`` value)."""
    fields_ = (c.op, _canonical(c.role, roles), _canonical(c.target, roles), c.mode)
    kind = ":".join(str(f) for f in fields_ if f is not None)
    r = c.region
    region = () if r is None else (float(r.x_min), float(r.x_max), float(r.y_min), float(r.y_max))
    value = () if c.value is None else (float(c.value),)
    return (kind, region, value)


def condition_key(c: Condition, roles: Roles | None = None) -> TreeKey:
    """The condition as nested tuples ``(node_label, *children)``: the tree distance depends on this only."""
    return (node_label(c, roles), *(condition_key(k, roles) for k in c.children))


def label_distance(a: NodeLabel, b: NodeLabel, region_scale: float, value_scale: float) -> float:
    """Rename cost between node labels, a metric in [0, 1]: 1 between different kinds, else
    ``min(1, max(max_k |bound_k(a) - bound_k(b)| / region_scale, |value(a) - value(b)| / value_scale))``.

    Within a kind it is a clipped (scaled) Chebyshev distance on the numbers, a metric; across kinds
    the triangle inequality holds because one of the two other sides is across kinds too (cost 1).
    """
    if a == b:
        return 0.0
    if a[0] != b[0] or len(a[1]) != len(b[1]) or len(a[2]) != len(b[2]):
        return 1.0
    d = 0.0
    for x, y in zip(a[1], b[1]):
        d = max(d, abs(x - y) / region_scale)
    for x, y in zip(a[2], b[2]):
        d = max(d, abs(x - y) / value_scale)
    return min(d, 1.0)


@lru_cache(maxsize=1 << 14)
def _postorder(key: TreeKey) -> tuple[tuple[NodeLabel, ...], tuple[int, ...], tuple[int, ...]]:
    """Post-order labels, leftmost-leaf indices and keyroots of a tree (Zhang & Shasha's tables)."""
    labels: list[NodeLabel] = []
    lml: list[int] = []

    def walk(node: TreeKey) -> int:
        first = None
        for child in node[1:]:
            leftmost = walk(child)
            first = leftmost if first is None else first
        labels.append(node[0])
        lml.append(len(labels) - 1 if first is None else first)
        return lml[-1]

    walk(key)
    # a keyroot is the root or a node with a left sibling: the highest post-order index per leftmost leaf
    last: dict[int, int] = {}
    for i, leftmost in enumerate(lml):
        last[leftmost] = i
    return tuple(labels), tuple(lml), tuple(sorted(last.values()))


def _zhang_shasha(ka: TreeKey, kb: TreeKey, region_scale: float, value_scale: float) -> float:
    """Ordered tree edit distance, unit insertions and deletions, renames by :func:`label_distance`
    (Zhang & Shasha 1989, O(|a| |b| min(depth, leaves)^2))."""
    la, lma, kra = _postorder(ka)
    lb, lmb, krb = _postorder(kb)
    na, nb = len(la), len(lb)
    ren = [[label_distance(x, y, region_scale, value_scale) for y in lb] for x in la]
    td = [[0.0] * nb for _ in range(na)]
    for i in kra:
        li = lma[i]
        rows = i - li + 2
        for j in krb:
            lj = lmb[j]
            cols = j - lj + 2
            fd = [[0.0] * cols for _ in range(rows)]
            for x in range(1, rows):
                fd[x][0] = float(x)
            first = fd[0]
            for y in range(1, cols):
                first[y] = float(y)
            for x in range(1, rows):
                ix = li + x - 1
                lix = lma[ix]
                row, up, rename = fd[x], fd[x - 1], ren[ix]
                for y in range(1, cols):
                    jy = lj + y - 1
                    if lix == li and lmb[jy] == lj:  # both prefixes are whole trees
                        v = min(up[y] + 1.0, row[y - 1] + 1.0, up[y - 1] + rename[jy])
                        row[y] = v
                        td[ix][jy] = v
                    else:
                        row[y] = min(up[y] + 1.0, row[y - 1] + 1.0, fd[lix - li][lmb[jy] - lj] + td[ix][jy])
    return td[na - 1][nb - 1]


@lru_cache(maxsize=1 << 16)
def _tree_keys_distance(ka: TreeKey, kb: TreeKey, region_scale: float, value_scale: float) -> float:
    return _zhang_shasha(ka, kb, region_scale, value_scale)


def _ted(ka: TreeKey, kb: TreeKey, params: DistanceParams) -> float:
    if ka == kb:
        return 0.0
    if kb < ka:  # one cache entry per unordered pair, and an exactly symmetric value
        ka, kb = kb, ka
    return _tree_keys_distance(ka, kb, float(params.region_scale), float(params.value_scale))


def _key(c: Condition | TreeKey) -> TreeKey:
    return condition_key(c) if isinstance(c, Condition) else c


@lru_cache(maxsize=1 << 14)
def _tree_size(key: TreeKey) -> int:
    return len(_postorder(key)[0])


def tree_distance(a: Condition | TreeKey, b: Condition | TreeKey, params: DistanceParams = DEFAULT_PARAMS) -> float:
    """The raw tree edit distance: the least total cost of node insertions and deletions (1 each)
    and renames (:func:`label_distance`) turning ``a`` into ``b`` (ordered trees, Zhang-Shasha)."""
    return _ted(_key(a), _key(b), params)


def _steinhaus(d: float, size_a: float, size_b: float) -> float:
    """``2 d / (|a| + |b| + d)``, the Steinhaus transform about the empty object (0 when all are 0)."""
    total = size_a + size_b + d
    return 2.0 * d / total if total > 0 else 0.0


def condition_distance(
    a: Condition | TreeKey, b: Condition | TreeKey, params: DistanceParams = DEFAULT_PARAMS
) -> float:
    """Tree edit distance normalised to [0, 1] by the Steinhaus transform: ``2T / (|a| + |b| + T)``."""
    ka, kb = _key(a), _key(b)
    return _steinhaus(_ted(ka, kb, params), _tree_size(ka), _tree_size(kb))


# -- point sets ------------------------------------------------------------------------------------
def _hungarian(cost: list[list[float]]) -> list[int]:
    """Column of each row in a minimum-cost assignment, ``rows <= cols`` (Kuhn-Munkres with
    potentials, O(rows^2 cols))."""
    n, m = len(cost), len(cost[0])
    inf = math.inf
    u = [0.0] * (n + 1)
    v = [0.0] * (m + 1)
    p = [0] * (m + 1)  # p[j]: the row (1-based) assigned to column j; column 0 is a sentinel
    way = [0] * (m + 1)
    for i in range(1, n + 1):
        p[0] = i
        j0 = 0
        minv = [inf] * (m + 1)
        used = [False] * (m + 1)
        while True:
            used[j0] = True
            i0 = p[j0]
            row = cost[i0 - 1]
            delta, j1 = inf, 0
            for j in range(1, m + 1):
                if not used[j]:
                    cur = row[j - 1] - u[i0] - v[j]
                    if cur < minv[j]:
                        minv[j], way[j] = cur, j0
                    if minv[j] < delta:
                        delta, j1 = minv[j], j
            for j in range(m + 1):
                if used[j]:
                    u[p[j]] += delta
                    v[j] -= delta
                else:
                    minv[j] -= delta
            j0 = j1
            if p[j0] == 0:
                break
        while j0:  # augment along the alternating path
            j1 = way[j0]
            p[j0] = p[j1]
            j0 = j1
    out = [0] * n
    for j in range(1, m + 1):
        if p[j]:
            out[p[j] - 1] = j - 1
    return out


@lru_cache(maxsize=64)
def _injections(m: int, n: int) -> np.ndarray:
    """All injections of m rows into n columns, (k, m)."""
    return np.array(list(permutations(range(n), m)), dtype=np.intp).reshape(-1, m)


_BRUTE_FORCE = 120  # injections up to which enumeration beats the Hungarian loop in Python
_SUBSET_DP = 12  # most columns for the vectorised subset DP


def min_cost_assignment(cost: np.ndarray) -> tuple[float, np.ndarray]:
    """An exact minimum-cost assignment of a rectangular cost matrix.

    Returns the total cost and the ``(row, col)`` pairs, ``min(rows, cols)`` of them, each row and
    each column used at most once (every row when ``rows <= cols``).
    """
    c = np.asarray(cost, dtype=float)
    if c.ndim != 2:
        raise ValueError(f"cost must be a matrix, got shape {c.shape}")
    if not np.all(np.isfinite(c)):
        raise ValueError("cost must be finite")
    m, n = c.shape
    if m == 0 or n == 0:
        return 0.0, np.zeros((0, 2), dtype=np.intp)
    flip = m > n
    if flip:
        c, (m, n) = c.T, (n, m)
    if m == 1:
        cols = np.array([int(np.argmin(c[0]))])
    elif math.perm(n, m) <= _BRUTE_FORCE:
        inj = _injections(m, n)
        cols = inj[int(np.argmin(c[np.arange(m), inj].sum(axis=1)))]
    else:
        cols = np.array(_hungarian(c.tolist()))
    rows = np.arange(m)
    total = float(c[rows, cols].sum())
    pairs = np.stack([cols, rows] if flip else [rows, cols], axis=1)
    return total, pairs[np.argsort(pairs[:, 0])]


def _as_points(p: object) -> np.ndarray:
    a = np.asarray(p, dtype=float)
    if a.size == 0:
        return np.zeros((0, 2))
    if a.ndim != 2 or a.shape[1] != 2:
        raise ValueError(f"points must be (x, y) pairs, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError("points must be finite")
    return a


def points_distance(p: object, q: object, cutoff: float = CUTOFF) -> float:
    """OSPA distance (order 1, cut-off ``cutoff`` m) between two point sets, divided by the cut-off.

    ``p`` and ``q`` are sequences of ``(x, y)`` (or ``(k, 2)`` arrays); their order is irrelevant.
    """
    if not cutoff > 0:
        raise ValueError(f"cutoff must be positive, got {cutoff!r}")
    a, b = _as_points(p), _as_points(q)
    m, n = len(a), len(b)
    if m == 0 or n == 0:
        return 0.0 if m == n else 1.0
    if m > n:
        a, b, m, n = b, a, n, m
    c = np.minimum(np.sqrt(((a[:, None, :] - b[None, :, :]) ** 2).sum(axis=-1)), cutoff)
    total, _ = min_cost_assignment(c)
    return (total + cutoff * (n - m)) / (n * cutoff)


@lru_cache(maxsize=16)
def _subset_tables(t: int) -> tuple[np.ndarray, list[list[tuple[np.ndarray, np.ndarray]]]]:
    """For the subset DP over t columns: popcounts, and per row i and column j the masks of
    popcount i without bit j and their images with it."""
    masks = np.arange(1 << t)
    pop = np.array([bin(x).count("1") for x in range(1 << t)])
    steps = []
    for i in range(t):
        level = masks[pop == i]
        per_col = []
        for j in range(t):
            src = level[(level >> j) & 1 == 0]
            per_col.append((src, src | (1 << j)))
        steps.append(per_col)
    return pop, steps


def _batch_assignment(c: np.ndarray) -> np.ndarray:
    """Exact minimum assignment cost of each (s, t) matrix of c (P, s, t), s <= t: a DP over the
    sets of used columns, vectorised over P (O(P s 2^t))."""
    p, s, t = c.shape
    if s == 1:
        return c[:, 0, :].min(axis=1)
    if math.perm(t, s) <= _BRUTE_FORCE:
        inj = _injections(s, t)
        return c[:, np.arange(s)[None, :], inj].sum(axis=2).min(axis=1)
    if t > _SUBSET_DP:  # 2^t states per pair: beyond a team's 11 players, one Hungarian per pair
        return np.array([min_cost_assignment(x)[0] for x in c])
    pop, steps = _subset_tables(t)
    dp = np.full((p, 1 << t), np.inf)
    dp[:, 0] = 0.0
    for i in range(s):
        new = np.full((p, 1 << t), np.inf)
        for j, (src, dst) in enumerate(steps[i]):
            new[:, dst] = np.minimum(new[:, dst], dp[:, src] + c[:, i, j, None])
        dp = new
    return dp[:, pop == s].min(axis=1)


def _points_matrix(sets: Sequence[np.ndarray], cutoff: float) -> np.ndarray:
    """Pairwise OSPA distances / cut-off between point sets, vectorised per pair of set sizes."""
    k = len(sets)
    out = np.zeros((k, k))
    sizes = np.array([len(s) for s in sets])
    groups = {int(s): np.flatnonzero(sizes == s) for s in np.unique(sizes)}
    order = sorted(groups)
    for gi, s in enumerate(order):
        for t in order[gi:]:
            rows, cols = groups[s], groups[t]
            if s == 0:
                out[np.ix_(rows, cols)] = out[np.ix_(cols, rows)] = 0.0 if t == 0 else 1.0
                continue
            a = np.stack([sets[i] for i in rows])  # (Na, s, 2)
            b = np.stack([sets[j] for j in cols])  # (Nb, t, 2)
            per_pair = s * t + (min(1 << t, 1 << _SUBSET_DP) if math.perm(t, s) > _BRUTE_FORCE else math.perm(t, s) * s)
            chunk = max(1, (1 << 21) // (len(cols) * per_pair))
            for lo in range(0, len(rows), chunk):
                ar = a[lo : lo + chunk]
                diff = ar[:, None, :, None, :] - b[None, :, None, :, :]
                cost = np.minimum(np.sqrt((diff**2).sum(axis=-1)), cutoff).reshape(-1, s, t)
                total = _batch_assignment(cost).reshape(len(ar), len(cols))
                value = (total + cutoff * (t - s)) / (t * cutoff)
                out[np.ix_(rows[lo : lo + chunk], cols)] = value
                out[np.ix_(cols, rows[lo : lo + chunk])] = value.T
    out = np.triu(out, 1)  # one value per pair (i < j): a block of equal sizes is computed both ways
    return out + out.T


# -- strings ---------------------------------------------------------------------------------------
def levenshtein(a: Sequence[Hashable], b: Sequence[Hashable]) -> int:
    """Unit-cost edit distance between two sequences (of strings, or of any comparable items)."""
    if len(a) < len(b):
        a, b = b, a
    prev = list(range(len(b) + 1))
    for x, ca in enumerate(a, 1):
        cur = [x] + [0] * len(b)
        for y, cb in enumerate(b, 1):
            cur[y] = min(prev[y] + 1, cur[y - 1] + 1, prev[y - 1] + (ca != cb))
        prev = cur
    return prev[-1]


def strings_distance(a: Sequence[str], b: Sequence[str]) -> float:
    """Yujian & Bo's normalised Levenshtein metric ``2L / (|a| + |b| + L)``, in [0, 1]."""
    return _steinhaus(float(levenshtein(tuple(a), tuple(b))), len(a), len(b))


# -- steps -----------------------------------------------------------------------------------------
@dataclass(frozen=True)
class StepFeatures:
    """What the step distance sees of a step: the seed's nine features."""

    our_count: int
    their_count: int
    wait_time: float
    abort_time: float  # NO_LIMIT for a step without a limit (abort_time 0)
    our_positions: tuple[tuple[float, float], ...]
    their_positions: tuple[tuple[float, float], ...]
    next_offset: int  # next_step - id; 0 for a finishing step
    condition: TreeKey
    behaviours: tuple[str, ...]  # the action of each of our placements, in order


@lru_cache(maxsize=1 << 15)
def step_features(step: Step, roles: Roles | None = None) -> StepFeatures:
    """The nine features of a step (see the module docs); ``roles`` (the set play's our and their
    role names) make the transition condition's roles canonical."""
    action = {b.role: b.action for b in step.behaviours}
    return StepFeatures(
        our_count=len(step.ours),
        their_count=len(step.theirs),
        wait_time=float(step.wait_time),
        abort_time=float(step.abort_time) if step.abort_time > 0 else NO_LIMIT,
        our_positions=tuple((float(p.x), float(p.y)) for p in step.ours),
        their_positions=tuple((float(p.x), float(p.y)) for p in step.theirs),
        next_offset=0 if step.next_step is None else int(step.next_step) - int(step.id),
        condition=condition_key(step.condition, roles),
        behaviours=tuple(action.get(p.role, "wait") for p in step.ours),
    )


def _features(s: Step | StepFeatures) -> StepFeatures:
    return s if isinstance(s, StepFeatures) else step_features(s)


def step_distance(a: Step | StepFeatures, b: Step | StepFeatures, params: DistanceParams = DEFAULT_PARAMS) -> float:
    """Weighted mean of the nine per-step feature distances, in [0, 1]."""
    fa, fb = _features(a), _features(b)
    w = params.step_weights.normalised()
    parts = (
        lambda: scalar_distance(fa.our_count, fb.our_count, params.players_scale),
        lambda: scalar_distance(fa.their_count, fb.their_count, params.players_scale),
        lambda: scalar_distance(fa.wait_time, fb.wait_time, params.wait_scale),
        lambda: scalar_distance(fa.abort_time, fb.abort_time, params.abort_scale),
        lambda: points_distance(fa.our_positions, fb.our_positions, params.cutoff),
        lambda: points_distance(fa.their_positions, fb.their_positions, params.cutoff),
        lambda: scalar_distance(fa.next_offset, fb.next_offset, params.next_scale),
        lambda: condition_distance(fa.condition, fb.condition, params),
        lambda: strings_distance(fa.behaviours, fb.behaviours),
    )
    total = 0.0
    for wk, part in zip(w, parts):
        if wk > 0:  # skip what does not count (the OSPA and tree parts are the slow ones)
            total += wk * part()
    return total


def _unique_index(keys: Sequence[Hashable]) -> tuple[list, np.ndarray]:
    index: dict = {}
    inverse = np.array([index.setdefault(k, len(index)) for k in keys], dtype=np.intp)
    return list(index), inverse


def _pairwise_unique(keys: Sequence[Hashable], fn: Callable[[Hashable, Hashable], float]) -> np.ndarray:
    """fn on all pairs of ``keys``, evaluated once per pair of distinct values."""
    uniq, inverse = _unique_index(keys)
    u = len(uniq)
    m = np.zeros((u, u))
    for i in range(u):
        for j in range(i + 1, u):
            m[i, j] = m[j, i] = fn(uniq[i], uniq[j])
    return m[np.ix_(inverse, inverse)]


def _step_matrix(steps: Sequence[StepFeatures], params: DistanceParams) -> np.ndarray:
    """step_distance on all pairs of ``steps``, vectorised."""
    w = params.step_weights.normalised()

    def points(attr: str) -> np.ndarray:
        uniq, inverse = _unique_index([getattr(s, attr) for s in steps])
        m = _points_matrix([_as_points(p) for p in uniq], params.cutoff)
        return m[np.ix_(inverse, inverse)]

    parts = (
        lambda: _scalar_matrix([s.our_count for s in steps], params.players_scale),
        lambda: _scalar_matrix([s.their_count for s in steps], params.players_scale),
        lambda: _scalar_matrix([s.wait_time for s in steps], params.wait_scale),
        lambda: _scalar_matrix([s.abort_time for s in steps], params.abort_scale),
        lambda: points("our_positions"),
        lambda: points("their_positions"),
        lambda: _scalar_matrix([s.next_offset for s in steps], params.next_scale),
        lambda: _pairwise_unique([s.condition for s in steps], lambda x, y: condition_distance(x, y, params)),
        lambda: _pairwise_unique([s.behaviours for s in steps], strings_distance),
    )
    total = np.zeros((len(steps), len(steps)))
    for wk, part in zip(w, parts):
        if wk > 0:
            total += wk * part()
    np.fill_diagonal(total, 0.0)
    return total


# -- set plays -------------------------------------------------------------------------------------
def chain(sp: Setplay) -> tuple[Step, ...]:
    """The steps in chain order: ``steps[0]``, then each ``next_step``; steps the chain misses (a
    set play :func:`~.language.check_setplay` would reject) follow in their listed order."""
    first_index: dict[int, int] = {}
    for i, s in enumerate(sp.steps):
        first_index.setdefault(s.id, i)
    order: list[int] = []
    i: int | None = 0 if sp.steps else None
    while i is not None and i not in order:
        order.append(i)
        nxt = sp.steps[i].next_step
        i = first_index.get(nxt) if nxt is not None else None
    order.extend(k for k in range(len(sp.steps)) if k not in order)
    return tuple(sp.steps[k] for k in order)


@dataclass(frozen=True)
class SetplayFeatures:
    """What the set-play distances see of a set play: features (i)..(iv) and the step chain (v)."""

    our_players: int
    their_players: int
    abort: TreeKey
    n_steps: int
    steps: tuple[StepFeatures, ...]  # in chain order


def setplay_features(sp: Setplay | SetplayFeatures) -> SetplayFeatures:
    """The features of a set play, extracted once (step features are cached per step)."""
    if isinstance(sp, SetplayFeatures):
        return sp
    return SetplayFeatures(
        our_players=len(sp.our_players),
        their_players=len(sp.their_players),
        abort=condition_key(sp.abort, (sp.our_players, sp.their_players)),
        n_steps=len(sp.steps),
        steps=tuple(step_features(s, (sp.our_players, sp.their_players)) for s in chain(sp)),
    )


def _edit_distance(sub: np.ndarray) -> np.ndarray:
    """Weighted edit distance of each pair of sequences, given their substitution costs
    ``sub`` (P, la, lb); insertions and deletions cost 1."""
    p, la, lb = sub.shape
    prev = np.tile(np.arange(lb + 1, dtype=float), (p, 1))
    for x in range(1, la + 1):
        cur = np.empty((p, lb + 1))
        cur[:, 0] = x
        for y in range(1, lb + 1):
            indel = np.minimum(prev[:, y], cur[:, y - 1]) + 1.0
            cur[:, y] = np.minimum(indel, prev[:, y - 1] + sub[:, x - 1, y - 1])
        prev = cur
    return prev[:, lb]


def _mirrored(sp: Setplay | SetplayFeatures) -> SetplayFeatures:
    if not isinstance(sp, Setplay):
        raise ValueError("DistanceParams(mirror=True) needs Setplay objects, not their features")
    return setplay_features(sp.mirrored())


def _steps_g(sa: tuple[StepFeatures, ...], sb: tuple[StepFeatures, ...], params: DistanceParams) -> float:
    sub = np.array([[step_distance(x, y, params) for y in sb] for x in sa]).reshape(1, len(sa), len(sb))
    return float(_edit_distance(sub)[0])


def steps_distance(
    a: Setplay | SetplayFeatures, b: Setplay | SetplayFeatures, params: DistanceParams = DEFAULT_PARAMS
) -> float:
    """Level-2 distance: the normalised weighted edit distance ``2G / (|a| + |b| + G)`` between the
    step chains (substitution: :func:`step_distance`; insertion, deletion: 1)."""
    sa, sb = setplay_features(a).steps, setplay_features(b).steps
    if not sa and not sb:
        return 0.0
    g = _steps_g(sa, sb, params)
    if params.mirror and g > 0:
        g = min(g, _steps_g(sa, _mirrored(b).steps, params))
    return _steinhaus(g, len(sa), len(sb))


level2_distance = steps_distance


def level1_distance(
    a: Setplay | SetplayFeatures, b: Setplay | SetplayFeatures, params: DistanceParams = DEFAULT_PARAMS
) -> float:
    """Level-1 distance: weighted mean over our players number, their players number, the abort
    condition and the number of steps, in [0, 1]."""
    fa, fb = setplay_features(a), setplay_features(b)
    w = params.level1_weights.normalised()
    abort = 0.0
    if w[2] > 0:
        abort = condition_distance(fa.abort, fb.abort, params)
        if params.mirror and abort > 0:  # the other features do not change in the mirror
            abort = min(abort, condition_distance(fa.abort, _mirrored(b).abort, params))
    parts = (
        scalar_distance(fa.our_players, fb.our_players, params.players_scale),
        scalar_distance(fa.their_players, fb.their_players, params.players_scale),
        abort,
        scalar_distance(fa.n_steps, fb.n_steps, params.steps_scale),
    )
    total = 0.0
    for wk, d in zip(w, parts):
        total += wk * d
    return total


# -- matrices --------------------------------------------------------------------------------------
def distance_matrix(items: Sequence, metric: Callable[[object, object], float]) -> np.ndarray:
    """``metric`` on all pairs (each unordered pair once): symmetric, zero diagonal, (n, n)."""
    n = len(items)
    out = np.zeros((n, n))
    for i in range(n):
        for j in range(i + 1, n):
            out[i, j] = out[j, i] = metric(items[i], items[j])
    return out


def _symmetric_upper(m: np.ndarray) -> np.ndarray:
    upper = np.triu(m, 1)
    return upper + upper.T


def level1_matrix(setplays: Sequence[Setplay | SetplayFeatures], params: DistanceParams = DEFAULT_PARAMS) -> np.ndarray:
    """:func:`level1_distance` on all pairs, vectorised (equals ``distance_matrix(sps, level1_distance)``)."""
    feats = [setplay_features(sp) for sp in setplays]
    n = len(feats)
    w = params.level1_weights.normalised()
    total = np.zeros((n, n))
    total += w[0] * _scalar_matrix([f.our_players for f in feats], params.players_scale)
    total += w[1] * _scalar_matrix([f.their_players for f in feats], params.players_scale)
    if w[2] > 0:
        keys = [f.abort for f in feats]
        if params.mirror:
            keys += [_mirrored(sp).abort for sp in setplays]
        both = _pairwise_unique(keys, lambda x, y: condition_distance(x, y, params))
        abort = both[:n, :n]
        if params.mirror:
            abort = _symmetric_upper(np.minimum(abort, both[:n, n:]))
        total += w[2] * abort
    total += w[3] * _scalar_matrix([f.n_steps for f in feats], params.steps_scale)
    np.fill_diagonal(total, 0.0)
    return total


def level2_matrix(setplays: Sequence[Setplay | SetplayFeatures], params: DistanceParams = DEFAULT_PARAMS) -> np.ndarray:
    """:func:`steps_distance` on all pairs: the step distances once per pair of distinct steps, then
    the edit-distance recursion vectorised over the pairs of set plays with the same chain lengths."""
    feats = [setplay_features(sp) for sp in setplays]
    n = len(feats)
    out = np.zeros((n, n))
    if n < 2:
        return out
    chains = [f.steps for f in feats]
    if params.mirror:
        chains += [_mirrored(sp).steps for sp in setplays]  # chains[n + j]: the mirror of play j
    uniq, inverse = _unique_index([s for c in chains for s in c])
    s_matrix = _step_matrix(uniq, params)
    lengths = np.array([len(c) for c in chains])
    starts = np.concatenate([[0], np.cumsum(lengths)])
    seqs = [inverse[starts[k] : starts[k + 1]] for k in range(len(chains))]
    rows, cols = np.triu_indices(n, 1)
    shape_key = lengths[rows] * (lengths.max() + 1) + lengths[cols]
    for key in np.unique(shape_key):
        sel = shape_key == key
        i_idx, j_idx = rows[sel], cols[sel]
        la, lb = int(lengths[i_idx[0]]), int(lengths[j_idx[0]])
        if la == 0 or lb == 0:
            d = np.full(len(i_idx), 1.0 if la + lb > 0 else 0.0)
        else:
            a = np.stack([seqs[i] for i in i_idx])  # (P, la)
            b = np.stack([seqs[j] for j in j_idx])  # (P, lb)
            g = _edit_distance(s_matrix[a[:, :, None], b[:, None, :]])
            if params.mirror:
                bm = np.stack([seqs[n + j] for j in j_idx])
                g = np.minimum(g, _edit_distance(s_matrix[a[:, :, None], bm[:, None, :]]))
            d = 2.0 * g / (la + lb + g)
        out[i_idx, j_idx] = d
        out[j_idx, i_idx] = d
    return out
