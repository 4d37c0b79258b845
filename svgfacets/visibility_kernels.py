"""Compiled loops for :mod:`svgfacets.visibility` (numba), imported only when used.

:func:`depth_spans` is the per-pair work of
``visibility._pair_constraints``: each pair's overlap
(``_clip_convex``: the subject clipped by every edge of the other), and the
largest and smallest difference of the two depth planes over its corners,
written as the plain loop over the pairs it is. The numpy code is the
reference the tests hold this to. Its clipped polygons are padded (each
row repeats its last corner up to the array's width), which only repeats
corners: the loop keeps each overlap's own corners, whose largest and
smallest differences are the same numbers.

Imported only through :func:`svgfacets.hidden.kernels`, like
:mod:`svgfacets.hidden_kernels` (whose cache rules it shares).
"""

from __future__ import annotations

import numpy as np

from .hidden_kernels import _area2, _grown, _jit, crossing


@_jit
def _clip(points, count, nx, ny, offset, out):
    """``clip_halfspace`` of one row (``points[:count]``) to ``nx x + ny y + offset >= 0``,
    written to ``out``; returns the count (the row's first corner when nothing is kept)."""
    kept = 0
    for j in range(count):
        s, t = points[j], points[(j + 1) % count]
        s_value = (nx * s[0] + ny * s[1]) + offset
        e_value = (nx * t[0] + ny * t[1]) + offset
        s_in, e_in = s_value >= 0, e_value >= 0
        if s_in:
            out[kept, 0], out[kept, 1] = s[0], s[1]
            kept += 1
        if s_in != e_in:
            out[kept, 0], out[kept, 1] = crossing(s[0], s[1], t[0], t[1], s_value, e_value)
            kept += 1
    if kept == 0:
        out[0, 0], out[0, 1] = points[0, 0], points[0, 1]
        kept = 1
    return kept


@_jit
def depth_spans(flat, planes, a, b):
    """``(high, low)``: per pair, the largest and smallest ``depth_a - depth_b`` over
    the corners of ``flat[a]`` clipped to ``flat[b]`` (NaN where numpy's max and min give NaN)."""
    k = flat.shape[1]
    high = np.empty(len(a))
    low = np.empty(len(a))
    normal = np.empty((k, 2))
    offset = np.empty(k)
    proper = np.empty(k, np.bool_)
    terms = np.empty(k)
    current = np.empty((4 * k, 2))
    following = np.empty((4 * k, 2))
    for q in range(len(a)):
        clip = flat[b[q]]
        sign = np.sign(_area2(clip, k, k, terms))
        for e in range(k):
            p, r = clip[e], clip[(e + 1) % k]
            ex, ey = r[0] - p[0], r[1] - p[1]
            normal[e, 0], normal[e, 1] = sign * -ey, sign * ex
            offset[e] = -(normal[e, 0] * p[0] + normal[e, 1] * p[1])
        count = k
        current[:k] = flat[a[q]]
        for e in range(k):
            following = _grown(following, 2 * count)
            count = _clip(current, count, normal[e, 0], normal[e, 1], offset[e], following)
            current, following = following, current
        pa, pb = planes[a[q]], planes[b[q]]
        top, bottom, nan = -np.inf, np.inf, False
        for j in range(count):
            x, y = current[j, 0], current[j, 1]
            difference = ((pa[0] * x + pa[1] * y) + pa[2]) - ((pb[0] * x + pb[1] * y) + pb[2])
            if difference != difference:
                nan = True
            top = max(top, difference)
            bottom = min(bottom, difference)
        high[q], low[q] = (np.nan, np.nan) if nan else (top, bottom)
    return high, low
