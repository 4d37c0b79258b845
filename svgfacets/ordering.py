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
