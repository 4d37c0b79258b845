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
    x, y = polygons[..., 0], polygons[..., 1]
    area2 = (x * np.roll(y, -1, axis=1) - np.roll(x, -1, axis=1) * y).sum(axis=1)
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
    if groups is None:
        groups = np.zeros(m, dtype=np.int64)
    polygons, area2 = orient(polygons)
    polygons, groups = polygons[area2 > 0], np.asarray(groups)[area2 > 0]
    if len(polygons) == 0:
        return np.zeros((0, 2), np.int64), np.zeros(1, np.int64), np.zeros(0, np.int64)
    # Vertex ids: one per distinct (group, x, y).
    flat = polygons.reshape(-1, 2)
    owner = np.repeat(groups, k).astype(np.int64)
    unique, vertex = _vertex_ids(owner, flat)
    vertex = vertex.reshape(len(polygons), k)
    start, end = vertex.ravel(), np.roll(vertex, -1, axis=1).ravel()
    proper = start != end
    start, end = start[proper], end[proper]
    # Cancel opposite edges: net count per undirected edge.
    low, high = np.minimum(start, end), np.maximum(start, end)
    sign = np.where(start < end, 1, -1)
    key = low * len(unique) + high
    keys, where = np.unique(key, return_inverse=True)
    net = np.bincount(where, weights=sign).astype(np.int64)
    keep = net != 0
    keys, net = keys[keep], net[keep]
    repeat = np.abs(net)
    a, b = keys // len(unique), keys % len(unique)
    a, b = np.repeat(a, repeat), np.repeat(b, repeat)
    forward = np.repeat(net > 0, repeat)
    start, end = np.where(forward, a, b), np.where(forward, b, a)
    if len(start) == 0:
        return np.zeros((0, 2), np.int64), np.zeros(1, np.int64), np.zeros(0, np.int64)
    loops, position = _chain(start, end)
    edge_group = unique[start, 0]
    sequence = np.lexsort((position, loops, edge_group))
    changes = np.flatnonzero(np.diff(loops[sequence])) + 1
    first = np.concatenate([[0], changes]).astype(np.int64)
    points = unique[start[sequence], 1:]
    starts = np.append(first, len(sequence)).astype(np.int64)
    return points, starts, edge_group[sequence][first]


def _vertex_ids(owner: np.ndarray, flat: np.ndarray):
    """Distinct (group, x, y) rows and each row's id, through one int64 key."""
    table = np.stack([owner, flat[:, 0], flat[:, 1]], axis=1)
    low = table.min(axis=0)
    span = table.max(axis=0) - low + 1
    if float(span[0]) * float(span[1]) * float(span[2]) < 2.0 ** 62:
        shifted = table - low
        key = (shifted[:, 0] * span[1] + shifted[:, 1]) * span[2] + shifted[:, 2]
        keys, first, vertex = np.unique(key, return_index=True, return_inverse=True)
        return table[first], vertex
    unique, vertex = np.unique(table, axis=0, return_inverse=True)
    return unique, vertex.ravel()


def _chain(start: np.ndarray, end: np.ndarray):
    """Link directed edges into closed loops.

    At every vertex as many edges arrive as leave (the edges are a sum of
    closed polygons); pairing the j-th arriving edge with the j-th leaving
    edge, vertex by vertex, gives a successor permutation whose cycles are
    closed loops. Each edge's loop (the smallest edge index in its cycle) and
    position along it come from pointer doubling, O(e log e), no Python loop
    over edges.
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
    # steps = distance to the loop's last edge; the leader has the largest.
    return label, -steps
