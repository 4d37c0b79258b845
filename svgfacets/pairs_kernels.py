"""Compiled loops for :mod:`svgfacets.pairs` (numba), imported only when used.

:func:`settle` is the test :func:`svgfacets.pairs.overlap_pairs` puts each
candidate pair to, written as the plain loop over the candidates it is:
the two boxes must overlap by more than the slack, and then no edge normal
of either facet may separate them (``_apart``, both ways). The numpy code
is the reference the tests hold this to: the same products and sums in the
same order (``nx * x + ny * y``), a NaN among a facet's projections making
its smallest and largest NaN (as numpy's ``min`` and ``max`` do), so the same
pairs are kept, in candidate order.

Imported only through :func:`svgfacets.hidden.kernels`, like
:mod:`svgfacets.hidden_kernels` (whose cache rules it shares).
"""

from __future__ import annotations

import numpy as np

from .hidden_kernels import _jit


@_jit
def _apart(normals, own_low, own_high, usable, points, a, b, slack):
    """Whether an edge normal of facet ``a`` separates facet ``b`` from it (``pairs._apart``)."""
    k = points.shape[1]
    for e in range(normals.shape[1]):
        if not usable[a, e]:
            continue
        nx, ny = normals[a, e, 0], normals[a, e, 1]
        lowest, highest, nan = np.inf, -np.inf, False
        for j in range(k):
            value = nx * points[b, j, 0] + ny * points[b, j, 1]
            if value != value:
                nan = True
            lowest = min(lowest, value)
            highest = max(highest, value)
        if nan:                  # numpy's min and max are NaN: no comparison holds
            continue
        if own_high[a, e] <= lowest + slack or highest <= own_low[a, e] + slack:
            return True
    return False


@_jit
def settle(points, low, high, normals, own_low, own_high, usable, first, second, slack):
    """The candidates ``(first[i], second[i])`` whose boxes overlap by more than
    ``slack`` and that no edge normal of either facet separates: ``(a, b)``, in
    candidate order."""
    m = len(first)
    kept_a = np.empty(m, np.int64)
    kept_b = np.empty(m, np.int64)
    kept = 0
    for q in range(m):
        a, b = first[q], second[q]
        if not (low[a, 0] < high[b, 0] - slack and low[b, 0] < high[a, 0] - slack
                and low[a, 1] < high[b, 1] - slack and low[b, 1] < high[a, 1] - slack):
            continue
        if _apart(normals, own_low, own_high, usable, points, a, b, slack):
            continue
        if _apart(normals, own_low, own_high, usable, points, b, a, slack):
            continue
        kept_a[kept], kept_b[kept] = a, b
        kept += 1
    return kept_a[:kept].copy(), kept_b[:kept].copy()
