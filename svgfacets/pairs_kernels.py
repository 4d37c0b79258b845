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

from .hidden_kernels import _grown, _jit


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
def _overlap(points, low, high, normals, own_low, own_high, usable, a, b, slack):
    """Whether facets ``a`` and ``b`` overlap by more than ``slack``: their boxes, then the
    separating-axis test on the edge normals of each (``overlap_pairs``' test, pair by pair)."""
    if not (low[a, 0] < high[b, 0] - slack and low[b, 0] < high[a, 0] - slack
            and low[a, 1] < high[b, 1] - slack and low[b, 1] < high[a, 1] - slack):
        return False
    if _apart(normals, own_low, own_high, usable, points, a, b, slack):
        return False
    return not _apart(normals, own_low, own_high, usable, points, b, a, slack)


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
        if not _overlap(points, low, high, normals, own_low, own_high, usable, a, b, slack):
            continue
        kept_a[kept], kept_b[kept] = a, b
        kept += 1
    return kept_a[:kept].copy(), kept_b[:kept].copy()


@_jit
def cell_sizes(first, last, columns, cells):
    """How many boxes list themselves in each cell (``np.bincount`` of ``pairs._cell_pairs``'
    keys): boxes from cell ``first`` to ``last``, keys ``y * columns + x`` from the lowest cell."""
    x0, y0 = first[:, 0].min(), first[:, 1].min()
    sizes = np.zeros(cells, np.int64)
    for f in range(len(first)):
        for y in range(first[f, 1], last[f, 1] + 1):
            row = (y - y0) * columns - x0
            for x in range(first[f, 0], last[f, 0] + 1):
                sizes[row + x] += 1
    return sizes


@_jit
def cell_settle(first, last, columns, sizes, points, low, high, normals, own_low, own_high, usable, slack):
    """:func:`settle` on the candidates of ``pairs._cell_pairs`` (the pairs of boxes
    sharing a cell, each in the first cell both boxes meet), made here cell by
    cell instead of as arrays: ``(a, b)``, the boxes in each cell in index order."""
    cells = len(sizes)
    x0, y0 = first[:, 0].min(), first[:, 1].min()
    ends = np.empty(cells, np.int64)          # (each cell's start while it is filled, then its end)
    total = 0
    for c in range(cells):
        ends[c] = total
        total += sizes[c]
    members = np.empty(total, np.int64)
    for f in range(len(first)):
        for y in range(first[f, 1], last[f, 1] + 1):
            row = (y - y0) * columns - x0
            for x in range(first[f, 0], last[f, 0] + 1):
                members[ends[row + x]] = f
                ends[row + x] += 1
    kept_a = np.empty(1024, np.int64)
    kept_b = np.empty(1024, np.int64)
    kept = 0
    for c in range(cells):
        begin, end = ends[c] - sizes[c], ends[c]
        if end - begin < 2:
            continue
        cx, cy = c % columns + x0, c // columns + y0
        for i in range(begin, end):
            a = members[i]
            for j in range(i + 1, end):
                b = members[j]
                if max(first[a, 0], first[b, 0]) != cx or max(first[a, 1], first[b, 1]) != cy:
                    continue            # a pair meets in several cells: kept in the first they share
                if not _overlap(points, low, high, normals, own_low, own_high, usable, a, b, slack):
                    continue
                if kept == len(kept_a):
                    kept_a, kept_b = _grown(kept_a, kept + 1), _grown(kept_b, kept + 1)
                kept_a[kept], kept_b[kept] = a, b
                kept += 1
    return kept_a[:kept].copy(), kept_b[:kept].copy()
