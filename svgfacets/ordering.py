"""Visibility: back-face culling and the painter's order, as index arrays."""

from __future__ import annotations

import numpy as np


def facing(normals: np.ndarray, eye: np.ndarray) -> np.ndarray:
    """``(n,) float``: cosine between each unit normal and the eye direction."""
    return normals @ eye


def cull(normals: np.ndarray, eye: np.ndarray, closed: np.ndarray) -> np.ndarray:
    """Mask of facets to keep, ``(n,) bool``.

    A facet of a closed shape is kept when it faces the eye (``N . O > 0``,
    the seed's ``dist < 0`` generalised to any position and shape); an edge-on
    facet, which projects to a segment, is dropped. Facets of open
    (two-sided) shapes are always kept.
    """
    return ~closed | (facing(normals, eye) > 1e-12)


def painter(depths: np.ndarray) -> np.ndarray:
    """Back-to-front order: decreasing depth, ties by increasing index.

    Parameters
    ----------
    depths : (n,) float
        One depth per facet, larger = farther.

    Returns
    -------
    (n,) int64 permutation: draw ``order[0]`` first.

    A stable sort, so identical input gives the identical order; it equals
    the seed's O(n^2) exchange sort on distinct keys (tests/test_ordering.py).
    """
    return np.lexsort((np.arange(len(depths)), -depths))


#: Candidate pairs examined at most by :func:`overlapping`; beyond that every
#: facet is taken to overlap (the painter's order is then kept for all).
PAIR_BUDGET = 4_000_000


def overlapping(screen: np.ndarray, slack: float = 0.5) -> np.ndarray:
    """Facets whose projection overlaps another's interior, ``(n,) bool``.

    A facet that overlaps nothing can be drawn at any time without changing
    the picture, so an order is only needed for the others. ``None`` pairs
    (over the budget) count every facet as overlapping.
    """
    hits = np.zeros(len(screen), dtype=bool)
    pairs = overlap_pairs(screen, slack)
    if pairs is None:
        return np.ones(len(screen), dtype=bool)
    hits[pairs[0]] = True
    hits[pairs[1]] = True
    return hits


def overlap_pairs(screen: np.ndarray, slack: float = 0.5):
    """Pairs of facets whose projections overlap, ``(a, b)`` index arrays.

    Parameters
    ----------
    screen : (n, k, 2) float or int
        Projected facets (convex, or taken by their convex hull).
    slack : float
        Overlaps thinner than this (screen units) are contacts, not overlaps:
        neighbours sharing an edge never count.

    Candidates come from a sweep over x intervals, then y intervals; each
    pair is settled by the separating-axis test on both facets' edge
    normals: exact for convex facets, conservative otherwise. Returns
    ``None`` when the sweep would examine more than :data:`PAIR_BUDGET`
    candidates.
    """
    n = len(screen)
    empty = (np.zeros(0, np.int64), np.zeros(0, np.int64))
    if n < 2:
        return empty
    points = screen.astype(np.float64)
    low_x, high_x = points[..., 0].min(axis=1), points[..., 0].max(axis=1)
    low_y, high_y = points[..., 1].min(axis=1), points[..., 1].max(axis=1)
    order = np.argsort(low_x, kind="stable")
    sorted_low = low_x[order]
    # For each facet (in x order), the later facets whose x interval starts
    # before this one's ends.
    reach = np.searchsorted(sorted_low, high_x[order] - slack, side="left")
    counts = np.maximum(reach - np.arange(n) - 1, 0)
    total = int(counts.sum())
    if total > PAIR_BUDGET:
        return None
    first = np.repeat(np.arange(n), counts)
    second = first + 1 + (np.arange(total) - np.repeat(np.cumsum(counts) - counts, counts))
    a, b = order[first], order[second]
    near = (low_y[a] < high_y[b] - slack) & (low_y[b] < high_y[a] - slack)
    a, b = a[near], b[near]
    if len(a) == 0:
        return empty
    together = ~_separated(points[a], points[b], slack) & ~_separated(points[b], points[a], slack)
    a, b = a[together], b[together]
    swap = a > b
    return np.where(swap, b, a), np.where(swap, a, b)


def _separated(first: np.ndarray, second: np.ndarray, slack: float) -> np.ndarray:
    """Pairs split by an edge normal of ``first``: (m,) bool."""
    edges = np.roll(first, -1, axis=1) - first                   # (m, k, 2)
    normals = np.stack([-edges[..., 1], edges[..., 0]], axis=-1)
    length = np.linalg.norm(normals, axis=-1)
    usable = length > 0
    normals = normals / np.where(usable, length, 1.0)[..., None]
    own = np.einsum("mkd,mjd->mkj", normals, first)               # (m, edges, corners)
    other = np.einsum("mkd,mjd->mkj", normals, second)
    apart = (own.max(axis=2) <= other.min(axis=2) + slack) | (other.max(axis=2) <= own.min(axis=2) + slack)
    return np.any(apart & usable, axis=1)
