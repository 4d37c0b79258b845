"""Compiled loops for :mod:`svgfacets.hidden` (numba), imported only when used.

:func:`subtract_all` is :func:`svgfacets.hidden._subtract_all` written as
the plain loops it is, over the pieces of every round, and :func:`held`
is ``_inside(points, occluders).sum(axis=1)``. The numpy functions in
``hidden.py`` are the reference the tests hold these to: they repeat its
arithmetic operation for operation on the same padded rows (a row of an
array ``W`` wide is its own corners, then its last corner repeated up to
``W``), so they give the same bits. A sum along a row follows numpy's
pairwise summation (:func:`_pairwise`), whose grouping depends on the
row's width: that is why the widths numpy's arrays would have are tracked
round by round and edge by edge.

Nothing imports this module but :func:`svgfacets.hidden.kernels`, and only
for a stage big enough to pay for loading it. The compiled code is cached
beside this file (``__pycache__``), or in numba's per-user cache folder when
the package folder is read-only; where neither can be written it is
compiled in each process.
"""

from __future__ import annotations

import numba
import numpy as np


def _jit(function):
    try:
        return numba.njit(cache=True, nogil=True)(function)
    except RuntimeError:        # "cannot cache function ...: no locator available": nowhere to write
        return numba.njit(cache=False, nogil=True)(function)


@_jit
def crossing(sx, sy, tx, ty, s_value, e_value):
    """Where the edge from (sx, sy) to (tx, ty) crosses ``value = 0``: interpolated from the end
    of lower value towards the higher one, as ``geometry._crossings`` does (so that two polygons
    sharing an edge get bit-identical cuts)."""
    if s_value <= e_value:
        low_x, low_y, high_x, high_y, low_value = sx, sy, tx, ty, s_value
    else:
        low_x, low_y, high_x, high_y, low_value = tx, ty, sx, sy, e_value
    span = np.abs(e_value - s_value)
    f = -low_value / span if span > 0 else 0.0
    return low_x + f * (high_x - low_x), low_y + f * (high_y - low_y)


@_jit
def _pairwise(terms, start, n):
    """``terms[start:start + n].sum()`` as numpy adds a contiguous row: 0.0 plus
    numpy's ``pairwise_sum`` (from -0.0 below 8 terms, in 8 running sums up to
    128, as the sum of two halves split at a multiple of 8 beyond; here with a
    stack instead of recursion)."""
    if n <= 128:
        return 0.0 + _pairwise_leaf(terms, start, n)
    first = np.empty(64, np.int64)      # the ranges being summed, and how far each has got
    size = np.empty(64, np.int64)
    stage = np.empty(64, np.int64)
    sums = np.empty(64)
    first[0], size[0], stage[0] = start, n, 0
    top, held = 1, 0
    while top:
        t = top - 1
        if size[t] <= 128:
            sums[held] = _pairwise_leaf(terms, first[t], size[t])
            held += 1
            top -= 1
            continue
        half = size[t] // 2
        half -= half % 8
        if stage[t] == 0:
            stage[t] = 1
            first[top], size[top], stage[top] = first[t], half, 0
            top += 1
        elif stage[t] == 1:
            stage[t] = 2
            first[top], size[top], stage[top] = first[t] + half, size[t] - half, 0
            top += 1
        else:
            sums[held - 2] = sums[held - 2] + sums[held - 1]
            held -= 1
            top -= 1
    return 0.0 + sums[0]


@_jit
def _pairwise_leaf(terms, start, n):
    """numpy's ``pairwise_sum`` of at most 128 terms."""
    if n < 8:
        total = -0.0
        for i in range(start, start + n):
            total += terms[i]
        return total
    r0, r1, r2, r3 = terms[start], terms[start + 1], terms[start + 2], terms[start + 3]
    r4, r5, r6, r7 = terms[start + 4], terms[start + 5], terms[start + 6], terms[start + 7]
    i = 8
    while i < n - n % 8:
        j = start + i
        r0 += terms[j]
        r1 += terms[j + 1]
        r2 += terms[j + 2]
        r3 += terms[j + 3]
        r4 += terms[j + 4]
        r5 += terms[j + 5]
        r6 += terms[j + 6]
        r7 += terms[j + 7]
        i += 8
    total = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        total += terms[start + i]
        i += 1
    return total


@_jit
def _area2(xy, count, width, terms):
    """``signed_area2`` of one row: ``xy[:count]`` padded to ``width`` by its last corner."""
    for j in range(width):
        a = xy[min(j, count - 1)]
        b = xy[min((j + 1) % width, count - 1)]
        terms[j] = a[0] * b[1] - b[0] * a[1]
    return _pairwise(terms, 0, width)


@_jit
def _compact_into(points, count, out, at):
    """``_compact`` of one row: ``points[:count]`` less each corner equal to the one
    before, written to ``out[at:]``; returns how many."""
    kept = 0
    for j in range(count):
        if j == 0 or points[j, 0] != points[j - 1, 0] or points[j, 1] != points[j - 1, 1]:
            out[at + kept, 0] = points[j, 0]
            out[at + kept, 1] = points[j, 1]
            kept += 1
    return kept


@_jit
def _halfplanes(occluder, count, width, normal, offset, proper, terms):
    """``inward_halfplanes`` of one row (``occluder[:count]`` padded to ``width``)."""
    sign = np.sign(_area2(occluder, count, width, terms))
    for e in range(width):
        a = occluder[min(e, count - 1)]
        b = occluder[min((e + 1) % width, count - 1)]
        ex, ey = b[0] - a[0], b[1] - a[1]
        nx, ny = sign * -ey, sign * ex
        normal[e, 0], normal[e, 1] = nx, ny
        offset[e] = -(nx * a[0] + ny * a[1])
        proper[e] = ex != 0 or ey != 0


@_jit
def _grown(buffer, need):
    """``buffer`` with room for ``need`` rows (doubled when it has to grow)."""
    if need <= len(buffer):
        return buffer
    bigger = np.empty((max(need, 2 * len(buffer)),) + buffer.shape[1:], buffer.dtype)
    bigger[:len(buffer)] = buffer
    return bigger


@_jit
def held(polygons, back, front):
    """``_inside(polygons[back], polygons[front]).sum(axis=1)``: how many of each
    back polygon's corners lie in its front (convex, closed, to rounding)."""
    k = polygons.shape[1]
    out = np.zeros(len(back), np.int64)
    normal = np.empty((k, 2))
    offset = np.empty(k)
    proper = np.empty(k, np.bool_)
    terms = np.empty(k)
    for q in range(len(back)):
        _halfplanes(polygons[front[q]], k, k, normal, offset, proper, terms)
        points = polygons[back[q]]
        inside = 0
        for c in range(k):
            ok = True
            for e in range(k):
                if proper[e]:
                    value = (normal[e, 0] * points[c, 0] + normal[e, 1] * points[c, 1]) + offset[e]
                    length = np.sqrt(normal[e, 0] * normal[e, 0] + normal[e, 1] * normal[e, 1])
                    if not value >= -(1e-9 * length):
                        ok = False
                        break
            inside += ok
        out[q] = inside
    return out


@_jit
def subtract_all(polygons, tested, first, number, front, speck, max_pieces):
    """``_subtract_all`` in loops: ``(visible (m,) bool, pieces (p, K, 2), owner (p,))``,
    the pieces and owners in the order numpy finds them (round by round)."""
    m, k = polygons.shape[0], polygons.shape[1]
    visible = np.zeros(m, np.bool_)
    # The pieces of a round: rows of a flat corner array (start, count),
    # as wide as numpy's array would be (width).
    count_p = len(tested)
    corners = np.empty((max(count_p * k, 1), 2))
    start = np.empty(count_p, np.int64)
    count = np.empty(count_p, np.int64)
    owner = tested.copy()
    for i in range(count_p):
        start[i], count[i] = i * k, k
        corners[i * k:(i + 1) * k] = polygons[tested[i]]
    width = k
    # What is found: rows of a flat corner array, and the widest array they came in.
    f_corners = np.empty((max(count_p * k, 16), 2))
    f_start = np.empty(max(count_p, 16), np.int64)
    f_count = np.empty(max(count_p, 16), np.int64)
    f_owner = np.empty(max(count_p, 16), np.int64)
    found, f_used, f_width = 0, 0, 0
    per_owner = np.zeros(m, np.int64)
    step = 0
    while count_p:
        alive = 0
        for i in range(count_p):
            o = owner[i]
            if number[o] <= step:           # pieces survive every occluder
                visible[o] = True
                f_width = max(f_width, width)
                f_corners = _grown(f_corners, f_used + count[i])
                f_start, f_count, f_owner = _grown(f_start, found + 1), _grown(f_count, found + 1), _grown(f_owner, found + 1)
                f_corners[f_used:f_used + count[i]] = corners[start[i]:start[i] + count[i]]
                f_start[found], f_count[found], f_owner[found] = f_used, count[i], o
                f_used += count[i]
                found += 1
            else:
                start[alive], count[alive], owner[alive] = start[i], count[i], o
                alive += 1
        count_p = alive
        if count_p == 0:
            break
        # The occluders of this round, compacted, as wide as the widest.
        occluders = np.empty((count_p, k, 2))
        o_count = np.empty(count_p, np.int64)
        o_width = 3
        for i in range(count_p):
            o_count[i] = _compact_into(polygons[front[first[owner[i]] + step]], k, occluders[i], 0)
            o_width = max(o_width, o_count[i])
        normal = np.empty((count_p, o_width, 2))
        offset = np.empty((count_p, o_width))
        proper = np.empty((count_p, o_width), np.bool_)
        terms = np.empty(max(o_width, 4 * width))
        # A piece wholly beyond one edge is untouched; wholly within all, gone.
        cut = np.empty(count_p, np.int64)
        q = 0
        n_corners = corners.shape[0]
        new_corners = np.empty((max(n_corners, 16), 2))
        new_start = np.empty(max(count_p, 16), np.int64)
        new_count = np.empty(max(count_p, 16), np.int64)
        new_owner = np.empty(max(count_p, 16), np.int64)
        made, used = 0, 0
        for i in range(count_p):
            _halfplanes(occluders[i], o_count[i], o_width, normal[i], offset[i], proper[i], terms)
            apart, within = False, True
            for e in range(o_width):
                nx, ny, off = normal[i, e, 0], normal[i, e, 1], offset[i, e]
                rounding = 1e-9 * np.sqrt(nx * nx + ny * ny)
                below, above = True, True
                for c in range(start[i], start[i] + count[i]):
                    value = (nx * corners[c, 0] + ny * corners[c, 1]) + off
                    below = below and value <= rounding
                    above = above and value >= -rounding
                apart = apart or (below and proper[i, e])
                within = within and (above or not proper[i, e])
            if apart:
                new_corners[used:used + count[i]] = corners[start[i]:start[i] + count[i]]
                new_start[made], new_count[made], new_owner[made] = used, count[i], owner[i]
                used += count[i]
                made += 1
            elif not within:
                cut[q] = i
                q += 1
        new_width = width
        if q:
            # What is left of each cut piece within the edges so far, as wide as the widest.
            r_width = width
            r_corners = np.empty((q * width, 2))
            r_count = np.empty(q, np.int64)
            for r in range(q):
                i = cut[r]
                r_corners[r * width:r * width + count[i]] = corners[start[i]:start[i] + count[i]]
                r_count[r] = count[i]
            for e in range(o_width):
                slots = 2 * r_width
                values = np.empty(r_width)
                inner = np.empty((slots, 2))
                outer = np.empty((slots, 2))
                next_corners = np.empty((q * slots, 2))
                next_width = 3
                for r in range(q):
                    i = cut[r]
                    row = r_corners[r * r_width:r * r_width + r_count[r]]
                    last = r_count[r] - 1
                    nx, ny, off = normal[i, e, 0], normal[i, e, 1], offset[i, e]
                    for j in range(r_width):
                        p = row[min(j, last)]
                        values[j] = (p[0] * nx + p[1] * ny) + off
                    n_in, n_out = 0, 0
                    for j in range(r_width):
                        s, t = row[min(j, last)], row[min((j + 1) % r_width, last)]
                        s_value, e_value = values[j], values[(j + 1) % r_width]
                        cut_x, cut_y = crossing(s[0], s[1], t[0], t[1], s_value, e_value)
                        s_in, e_in = s_value >= 0, e_value >= 0
                        if s_in or s_in != e_in:
                            inner[n_in, 0], inner[n_in, 1] = (s[0], s[1]) if s_in else (cut_x, cut_y)
                            n_in += 1
                        if s_in and not e_in:
                            inner[n_in, 0], inner[n_in, 1] = cut_x, cut_y
                            n_in += 1
                        s_in, e_in = s_value <= 0, e_value <= 0
                        if s_in or s_in != e_in:
                            outer[n_out, 0], outer[n_out, 1] = (s[0], s[1]) if s_in else (cut_x, cut_y)
                            n_out += 1
                        if s_in and not e_in:
                            outer[n_out, 0], outer[n_out, 1] = cut_x, cut_y
                            n_out += 1
                    if n_in == 0:               # nothing kept: the row's first corner
                        inner[0] = row[0]
                        n_in = 1
                    kept = _compact_into(inner, n_in, next_corners, r * slots)
                    r_count[r] = kept
                    next_width = max(next_width, kept)
                    if n_out == 0:
                        outer[0] = row[0]
                        n_out = 1
                    if proper[i, e] and np.abs(0.5 * _area2(outer, n_out, slots, terms)) > speck:
                        new_corners = _grown(new_corners, used + n_out)
                        new_start, new_count, new_owner = (_grown(new_start, made + 1), _grown(new_count, made + 1),
                                                           _grown(new_owner, made + 1))
                        piece = _compact_into(outer, n_out, new_corners, used)
                        new_start[made], new_count[made], new_owner[made] = used, piece, owner[i]
                        used += piece
                        made += 1
                        new_width = max(new_width, piece)
                # the rows of next_corners are `slots` apart; repack them `next_width` apart
                r_corners = np.empty((q * next_width, 2))
                for r in range(q):
                    r_corners[r * next_width:r * next_width + r_count[r]] = next_corners[r * slots:r * slots + r_count[r]]
                r_width = next_width
                terms = _grown(terms, 4 * r_width)
        # Polygons cut into too many pieces count as visible and give none.
        made_owner = new_owner[:made].copy()
        for i in range(made):
            per_owner[made_owner[i]] += 1
        count_p = 0
        corners, start, count, owner = new_corners, new_start, new_count, new_owner
        for i in range(made):
            o = made_owner[i]
            if per_owner[o] > max_pieces:
                visible[o] = True
            else:
                start[count_p], count[count_p], owner[count_p] = start[i], count[i], o
                count_p += 1
        for i in range(made):
            per_owner[made_owner[i]] = 0
        width = new_width
        step += 1
    pieces = np.empty((found, max(f_width, 1), 2))
    for r in range(found):
        for j in range(f_width):
            pieces[r, j] = f_corners[f_start[r] + min(j, f_count[r] - 1)]
    return visible, pieces, f_owner[:found].copy()
