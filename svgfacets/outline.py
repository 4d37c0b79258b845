"""Outlines of unions of polygons on an integer grid, by cancelling shared edges.

Polygons that all wind the same way (counter-clockwise on screen after
orientation) have, at every point, a winding number equal to the number of
polygons covering it. The sum of their boundaries keeps that winding number
when every edge traversed once in each direction is removed: what is left is
a small set of closed loops whose nonzero fill is exactly the union. This is
how svgfacets writes a cast shadow, a silhouette, or a band of same-coloured
facets as one path with no inner edges (so no seams inside it and few bytes).

Everything works on integer coordinates (screen px times 10**precision): two
facets that share a vertex in 3D share it bit for bit here, so their common
edges cancel exactly.
"""

from __future__ import annotations

import numpy as np

from .geometry import signed_area2


def orient(polygons: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Make every polygon wind positively; report the twice-signed areas.

    Parameters
    ----------
    polygons : (m, k, 2) int64

    Returns
    -------
    polygons : (m, k, 2) int64, reversed where their area was negative
    area2 : (m,) int64, twice the absolute area
    """
    area2 = signed_area2(polygons)
    flipped = np.where((area2 < 0)[:, None, None], polygons[:, ::-1], polygons)
    return flipped, np.abs(area2)


def union(polygons: np.ndarray, groups: np.ndarray | None = None):
    """Boundary loops of the union of each group of polygons.

    Parameters
    ----------
    polygons : (m, k, 2) int64
        Screen polygons on the integer grid; repeated corners allowed.
    groups : (m,) int, optional
        Polygons of different groups never cancel each other's edges (one
        group per colour band, say). Default: a single group.

    Returns
    -------
    points : (p, 2) int64
        Loop vertices, loop after loop.
    starts : (L + 1,) int64
        Loop ``i`` is ``points[starts[i]:starts[i + 1]]``.
    loop_groups : (L,) int64
        The group of each loop; loops are sorted by group.
    """
    m, k, _ = polygons.shape
    groups = np.zeros(m, dtype=np.int64) if groups is None else np.asarray(groups, dtype=np.int64)
    polygons, area2 = orient(polygons)
    polygons, groups = polygons[area2 > 0], groups[area2 > 0]
    if len(polygons) == 0:
        return _EMPTY
    # Vertex ids by position; shared by every group.
    positions, vertex = _vertex_ids(polygons.reshape(-1, 2))
    vertex = vertex.reshape(len(polygons), k)
    start, end = vertex.ravel(), np.roll(vertex, -1, axis=1).ravel()
    owner = np.repeat(groups, k)
    proper = start != end
    start, end, owner = start[proper], end[proper], owner[proper]
    count = len(positions)
    low, high = np.minimum(start, end), np.maximum(start, end)
    sign = np.where(start < end, 1, -1)
    edge = low * count + high
    return _cancel(owner, edge, sign, positions, count)


_EMPTY = (np.zeros((0, 2), np.int64), np.zeros(1, np.int64), np.zeros(0, np.int64))


def _cancel(owner, edge, sign, positions, count):
    """Net directed edges per (group, undirected edge), chained into loops."""
    keys, where = _unique_pairs(owner, edge)
    net = np.bincount(where, weights=sign).astype(np.int64)
    keep = net != 0
    keys, net = keys[keep], net[keep]
    if len(keys) == 0:
        return _EMPTY
    repeat = np.abs(net)
    group, pair = np.repeat(keys[:, 0], repeat), np.repeat(keys[:, 1], repeat)
    a, b = pair // count, pair % count
    forward = np.repeat(net > 0, repeat)
    start, end = np.where(forward, a, b), np.where(forward, b, a)
    # Ids that also carry the group keep the groups' loops apart.
    tagged_start, tagged_end = group * count + start, group * count + end
    loops, steps_left = _chain(tagged_start, tagged_end)
    # Edges come sorted by group (the keys are group-major), so ordering the
    # loops by their smallest edge index orders them by group too: each edge
    # goes to its loop's offset plus its position, with no further sort.
    lengths = np.bincount(loops, minlength=len(loops))
    offsets = np.cumsum(lengths) - lengths
    sequence = np.empty(len(loops), dtype=np.int64)
    sequence[offsets[loops] + lengths[loops] - 1 - steps_left] = np.arange(len(loops))
    leaders = np.flatnonzero(lengths)
    starts = np.append(offsets[leaders], len(loops)).astype(np.int64)
    return positions[start[sequence]], starts, group[leaders]


def _unique_pairs(first: np.ndarray, second: np.ndarray):
    """Distinct (first, second) pairs of non-negative ints, and each row's index."""
    span = int(second.max()) + 1 if len(second) else 1
    if (int(first.max()) + 1) * float(span) < 2.0 ** 62:
        key = first * span + second
        keys, where = np.unique(key, return_inverse=True)
        return np.stack([keys // span, keys % span], axis=1), where.ravel()
    keys, where = np.unique(np.stack([first, second], axis=1), axis=0, return_inverse=True)
    return keys, where.ravel()


def _vertex_ids(flat: np.ndarray):
    """Distinct (x, y) rows and each row's id, through one int64 key."""
    # Column by column: numpy's axis-0 reduction of an (n, 2) array is ~30x slower.
    low = np.array([flat[:, 0].min(), flat[:, 1].min()])
    span = np.array([flat[:, 0].max(), flat[:, 1].max()]) - low + 1
    if float(span[0]) * float(span[1]) < 2.0 ** 62:
        shifted = flat - low
        key = shifted[:, 0] * span[1] + shifted[:, 1]
        _, first, vertex = np.unique(key, return_index=True, return_inverse=True)
        return flat[first], vertex.ravel()
    unique, vertex = np.unique(flat, axis=0, return_inverse=True)
    return unique, vertex.ravel()


def _chain(start: np.ndarray, end: np.ndarray):
    """Link directed edges into closed loops.

    At every vertex as many edges arrive as leave (the edges are a sum of
    closed polygons); pairing the j-th arriving edge with the j-th leaving
    edge, vertex by vertex, gives a successor permutation whose cycles are
    closed loops. Each edge's loop (the smallest edge index in its cycle) and
    the number of edges after it on the loop come from pointer doubling,
    O(e log e), no Python loop over edges.
    """
    count = len(start)
    arriving = np.argsort(end, kind="stable")
    leaving = np.argsort(start, kind="stable")
    successor = np.empty(count, dtype=np.int64)
    successor[arriving] = leaving
    # Smallest index on each loop: after r doublings an edge has seen 2**r
    # successors; labels are final once every edge agrees with its successor
    # (then a label is constant along each loop, and the loop's minimum holds
    # its own index as label).
    label, jump = np.arange(count), successor.copy()
    while True:
        label = np.minimum(label, label[jump])
        if np.array_equal(label, label[successor]):
            break
        jump = jump[jump]
    # Rank along the loop: cut each cycle just before its leader, then count
    # the steps to the cut by pointer doubling (list ranking).
    itself = np.arange(count)
    is_leader = label == itself
    nxt = np.where(is_leader[successor], itself, successor)
    steps = (nxt != itself).astype(np.int64)
    while np.any(nxt != nxt[nxt]):
        steps = steps + steps[nxt]
        nxt = nxt[nxt]
    # steps = edges left to the loop's last edge; the leader has the most.
    return label, steps


def hull(points: np.ndarray) -> np.ndarray:
    """Convex hull of integer points, counter-clockwise in y-down screen terms.

    Parameters
    ----------
    points : (p, 2) int64

    Returns
    -------
    (h, 2) int64, the hull's vertices in order, collinear ones dropped.

    The union of the projected facets of a convex shape is its hull, so the
    silhouette and the shadow of one convex shape need no edge cancellation.
    Each column of x keeps only its lowest and highest point; then every
    point that makes a non-convex turn with its neighbours is removed, all
    at once, until none is left: a removed point is never a hull vertex of
    the whole set, so the passes converge to the hull (Andrew's chains,
    without the stack).
    """
    points = np.asarray(points, dtype=np.int64)
    if len(points) < 3:
        return points
    x, y = points[:, 0], points[:, 1]
    left = x.min()
    width = int(x.max() - left) + 1
    if width <= 8 * len(points):
        # Scatter into columns: no sort needed.
        column = x - left
        low = np.full(width, np.iinfo(np.int64).max)
        high = np.full(width, np.iinfo(np.int64).min)
        np.minimum.at(low, column, y)
        np.maximum.at(high, column, y)
        used = np.flatnonzero(high >= low)
        xs = used + left
        lows, highs = np.stack([xs, low[used]], axis=1), np.stack([xs, high[used]], axis=1)
    else:
        order = np.lexsort((y, x))
        x, y = x[order], y[order]
        column_start = np.flatnonzero(np.r_[True, x[1:] != x[:-1]])
        column_end = np.r_[column_start[1:], len(x)] - 1
        lows = np.stack([x[column_start], y[column_start]], axis=1)   # smallest y per column
        highs = np.stack([x[column_end], y[column_end]], axis=1)      # largest y per column
    top = _convex_chain(lows, sign=1)
    bottom = _convex_chain(highs, sign=-1)
    # Left to right along the small-y chain, back along the large-y chain.
    return _dedupe(np.concatenate([top, bottom[::-1]]))


def _convex_chain(chain: np.ndarray, sign: int) -> np.ndarray:
    """Drop points until every turn along the x-sorted chain bends one way."""
    while len(chain) > 2:
        a, b, c = chain[:-2], chain[1:-1], chain[2:]
        turn = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
        bad = sign * turn <= 0
        if not bad.any():
            break
        # A point on or beyond the chord of its neighbours is no hull vertex
        # of the whole set, whatever else goes in the same pass.
        keep = np.ones(len(chain), dtype=bool)
        keep[1:-1] = ~bad
        chain = chain[keep]
    return chain


def _dedupe(loop: np.ndarray) -> np.ndarray:
    if len(loop) < 2:
        return loop
    keep = np.any(loop != np.roll(loop, 1, axis=0), axis=1)
    return loop[keep] if keep.any() else loop[:1]


def inset(loop: np.ndarray, distance: float) -> np.ndarray:
    """A convex loop moved inwards by ``distance`` (its edges shifted, then
    re-intersected); ``(h, 2)`` float. Empty when the loop is too thin."""
    loop = np.asarray(loop, dtype=float)
    if len(loop) < 3:
        return loop[:0]
    turn = np.sign(signed_area2(loop))
    edge = np.roll(loop, -1, axis=0) - loop
    length = np.linalg.norm(edge, axis=1)
    keep = length > 0
    loop, edge, length = loop[keep], edge[keep], length[keep]
    inward = turn * np.stack([-edge[:, 1], edge[:, 0]], axis=1) / length[:, None]
    offset = np.einsum("ij,ij->i", inward, loop) + distance      # line: inward . p = offset
    a, b = inward, np.roll(inward, 1, axis=0)                     # edge i and edge i - 1
    c, e = offset, np.roll(offset, 1)
    det = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    safe = np.where(np.abs(det) > 1e-12, det, 1.0)
    points = np.stack([(c * b[:, 1] - e * a[:, 1]) / safe, (a[:, 0] * e - b[:, 0] * c) / safe], axis=1)
    points = np.where((np.abs(det) > 1e-12)[:, None], points, loop + distance * a)
    # Too thin: the moved edges cross over; nothing is left.
    if np.sign(signed_area2(points)) != turn:
        return points[:0]
    return points
