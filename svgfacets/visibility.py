"""Exact hidden surfaces: an order proven right for every pair of facets that overlap.

The painter's sort compares one depth per facet; it is wrong when facets
overlap cyclically, cross, or when a long facet is farther by its centre
yet in front where it overlaps a small one. Here the order comes from the
pairs that actually overlap on screen:

1. :func:`svgfacets.pairs.overlap_pairs` finds them (sweep + separating
   axes); facets in no pair can be drawn at any time.
2. For each pair, the overlap polygon (one facet clipped by the other's
   edges) is found, and the two facets' depths are compared at its
   corners: the farther facet must be drawn first. If the difference
   changes sign inside the overlap, the facets cross.
3. The constraints form a graph. Its acyclic part is ordered by peeling
   facets with no unmet constraint, whole arrays at a time (Kahn). What is
   left holds the cycles: its strongly connected components are found
   (Tarjan), and only the facets of a component with more than one facet,
   or of a crossing pair, are split, by a small BSP tree (Fuchs, Kedem and
   Naylor) built over that component alone.

Tolerances are relative to the scene's size (``size``), so a scene scaled
by 1e-6 or 1e6 is ordered the same way.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass

import numpy as np

from . import pairs as pairing
from .hidden import kernels
from .geometry import (RELATIVE_TOLERANCE, clip_halfspace, depth_planes, inward_halfplanes, newell,
                       signed_area2, stack_padded, trim_repeats)


class TooManyPairs(RuntimeError):
    """The exact order would examine too many pairs (see pairs.PAIR_BUDGET)."""


@dataclass
class Ordered:
    """The outcome of :func:`exact_order`.

    Attributes
    ----------
    free : (n,) bool
        Facets that overlap no other: drawn in any order.
    polygons : (m, K, 3) float
        The other facets, or their fragments, in drawing order (back to
        front); a short polygon repeats its last corner.
    parents : (m,) int
        The facet each polygon comes from (fragments keep their parent's
        colour and shape).
    pairs, cyclic, split : int
        Overlapping pairs, facets in cycles, facets split.
    overlaps : (a, b) int arrays
        Those pairs of facets (``a < b``).
    """

    free: np.ndarray
    polygons: np.ndarray
    parents: np.ndarray
    pairs: int = 0
    cyclic: int = 0
    split: int = 0
    overlaps: tuple = (np.zeros(0, np.int64), np.zeros(0, np.int64))

    def within(self, chosen: np.ndarray, n: int) -> "Ordered":
        """This order of the facets ``chosen`` (indices, ascending) among ``n``:
        the others overlap none and are free."""
        free = np.ones(n, dtype=bool)
        free[chosen] = self.free
        a, b = self.overlaps
        return Ordered(free, self.polygons, chosen[self.parents], self.pairs, self.cyclic, self.split,
                       (chosen[a], chosen[b]))


def exact_order(corners: np.ndarray, screen: np.ndarray, normals: np.ndarray, eye: np.ndarray,
                depth_of, size: float, tally: pairing.Tally | None = None) -> Ordered:
    """Order facets exactly.

    Parameters
    ----------
    corners : (n, k, 3) float
        The visible facets (planar, convex).
    screen : (n, k, 2) float
        Their projection, px.
    normals : (n, 3) float
        Unit normals, turned towards the eye.
    eye : (3,) float
        Unit vector towards the eye.
    depth_of : callable
        World points ``(..., 3)`` -> depth ``(...)`` (larger = farther).
    size : float
        The scene's size, for tolerances.
    tally : svgfacets.pairs.Tally, optional
        The pair budget (default: :func:`svgfacets.pairs.pair_budget`); over
        it, :class:`TooManyPairs` is raised and the tally says how many would do.
    """
    n = len(corners)
    tolerance = RELATIVE_TOLERANCE * size
    tally = pairing.Tally(pairing.pair_budget()) if tally is None else tally
    pairs = pairing.overlap_pairs(screen, slack=1e-6 * max(1.0, float(np.abs(screen).max(initial=1.0))), tally=tally)
    if pairs is None:
        raise TooManyPairs(f"more than {tally.limit:,} candidate pairs of overlapping facets")
    a, b = pairs
    # A facet seen edge-on projects to a segment: it hides nothing and has no
    # depth plane on screen, so it takes no part in the order.
    projected = 0.5 * np.abs(signed_area2(screen))
    flat = projected <= 1e-9 * max(1.0, float(np.abs(screen).max(initial=1.0)))
    keep = ~flat[a] & ~flat[b]
    a, b = a[keep], b[keep]
    free = np.ones(n, dtype=bool)
    free[a] = free[b] = False
    if len(a) == 0:
        return Ordered(free, np.zeros((0, corners.shape[1], 3)), np.zeros(0, np.int64))
    behind, front, crossing = _pair_constraints(corners, screen, depth_of, a, b, tolerance)
    involved = np.flatnonzero(~free)
    key = depth_of(corners).mean(axis=1)
    order, cycles = peel(n, behind, front, involved, key)
    pieces, parents = [], []
    cyclic = split = 0
    if len(cycles):
        components = _components(cycles, behind, front, crossing)
    else:
        components = []
    # The peeled prefix, then the components in topological order.
    for index in order:
        pieces.append(corners[index])
        parents.append(index)
    for component in components:
        if len(component) == 1 and not crossing.get(component[0], False):
            pieces.append(corners[component[0]])
            parents.append(component[0])
            continue
        cyclic += len(component)
        fragments, owners = _bsp_order(component, corners, normals, eye, tolerance, size)
        split += int(np.sum(np.bincount(owners) > 1))
        pieces.extend(fragments)
        parents.extend(owners)
    polygons = stack_padded(pieces)
    return Ordered(free, polygons, np.asarray(parents, dtype=np.int64), len(a), cyclic, split, (a, b))


# --------------------------------------------------------------------------
# Pair constraints


def _pair_constraints(corners, screen, depth_of, a, b, tolerance):
    """Directed constraints ``behind[i] -> front[i]`` and crossing facets."""
    flat = trim_repeats(screen)
    # Each facet's depth plane once, whatever the number of pairs it is in.
    involved = np.unique(np.concatenate([a, b]))
    planes = np.zeros((len(corners), 3))
    planes[involved] = depth_planes(screen[involved], depth_of(corners[involved]))
    compiled = kernels(len(a), "visibility_kernels")
    if compiled is None:
        overlap = _clip_convex(flat[a], flat[b])
        da = _depth_at(planes[a], overlap)
        db = _depth_at(planes[b], overlap)
        difference = da - db          # > 0: a farther
        high = difference.max(axis=1)
        low = difference.min(axis=1)
    else:                             # the same numbers, one pair at a time (visibility_kernels.py)
        high, low = compiled.depth_spans(np.ascontiguousarray(flat, np.float64), planes, a.astype(np.int64),
                                         b.astype(np.int64))
    a_behind = (low >= -tolerance) & (high > tolerance)
    b_behind = (high <= tolerance) & (low < -tolerance)
    crosses = (high > tolerance) & (low < -tolerance)
    behind = np.concatenate([a[a_behind], b[b_behind], a[crosses], b[crosses]])
    front = np.concatenate([b[a_behind], a[b_behind], b[crosses], a[crosses]])
    crossing = {int(i): True for i in np.concatenate([a[crosses], b[crosses]])}
    return behind, front, crossing


def _depth_at(planes, points):
    """Depth of each plane under its screen points ``(m, P, 2)``."""
    return planes[:, None, 0] * points[..., 0] + planes[:, None, 1] * points[..., 1] + planes[:, None, 2]


def _clip_convex(subject: np.ndarray, clip: np.ndarray) -> np.ndarray:
    """``subject`` clipped by each edge of ``clip`` (both convex, (m, k, 2)).

    Returns (m, K, 2) corners of the overlap; an empty overlap keeps some
    point of the subject (its depth comparison is then harmless: such pairs
    come only from the separating-axis slack).
    """
    normals, offsets, _ = inward_halfplanes(clip)
    result = subject
    for i in range(clip.shape[1]):
        result = _clip_halfplane(result, normals[:, i], offsets[:, i])
    return result


def _clip_halfplane(polygons, normal, offset):
    """Keep ``normal . p + offset >= 0`` of (m, K, 2) polygons."""
    values = (normal[:, None, :] * polygons).sum(-1) + offset[:, None]
    return clip_halfspace(polygons, values)[0]


# --------------------------------------------------------------------------
# The graph


def peel(n, behind, front, involved, key):
    """Kahn's algorithm, a frontier at a time; returns (order, stalled nodes).

    ``behind[i] -> front[i]`` (int arrays) are the constraints among the
    facets ``involved`` (of ``n``); each frontier (the facets whose every
    constraint is met) is drawn by decreasing ``key (n,) float``, then index.
    The stalled nodes are those in or behind cycles.
    """
    indegree = np.bincount(front, minlength=n)
    by_source = np.argsort(behind, kind="stable")
    sources, targets = behind[by_source], front[by_source]
    starts = np.searchsorted(sources, np.arange(n + 1))
    alive = np.zeros(n, dtype=bool)
    alive[involved] = True
    order = []
    frontier = involved[indegree[involved] == 0]
    while len(frontier):
        frontier = frontier[np.lexsort((frontier, -key[frontier]))]      # farther first among equals
        order.append(frontier)
        alive[frontier] = False
        lengths = starts[frontier + 1] - starts[frontier]
        edges = np.repeat(starts[frontier], lengths) + (
            np.arange(lengths.sum()) - np.repeat(np.cumsum(lengths) - lengths, lengths))
        hit = targets[edges]
        np.subtract.at(indegree, hit, 1)
        candidates = np.unique(hit)
        frontier = candidates[alive[candidates] & (indegree[candidates] == 0)]
    order = np.concatenate(order) if order else np.zeros(0, np.int64)
    return order, np.flatnonzero(alive)


def _components(nodes, behind, front, crossing):
    """Strongly connected components of the stalled subgraph, in topological order.

    Tarjan's algorithm, iterative; a Python loop over the facets caught in
    or behind cycles only (the rest were peeled by whole arrays).
    """
    members = set(int(v) for v in nodes)
    successors = {v: [] for v in members}
    for s, t in zip(behind.tolist(), front.tolist()):
        if s in members and t in members:
            successors[s].append(t)
    index, low, on_stack, stack, result = {}, {}, set(), [], []
    counter = 0
    for root in sorted(members):
        if root in index:
            continue
        work = [(root, iter(successors[root]))]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack.add(root)
        while work:
            node, children = work[-1]
            advanced = False
            for child in children:
                if child not in index:
                    index[child] = low[child] = counter
                    counter += 1
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(successors[child])))
                    advanced = True
                    break
                if child in on_stack:
                    low[node] = min(low[node], index[child])
            if advanced:
                continue
            work.pop()
            if work:
                parent = work[-1][0]
                low[parent] = min(low[parent], low[node])
            if low[node] == index[node]:
                component = []
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    component.append(member)
                    if member == node:
                        break
                result.append(sorted(component))
    # Tarjan emits components in reverse topological order.
    return result[::-1]


# --------------------------------------------------------------------------
# BSP over one component


def _bsp_order(component, corners, normals, eye, tolerance, size):
    """Fragments of the component's facets, back to front, by a BSP tree."""
    polygons = [(_unique_corners(corners[i]), i) for i in component]
    minimum_area = (1e-7 * size) ** 2
    out_polygons, out_owners = [], []
    limit = sys.getrecursionlimit()
    sys.setrecursionlimit(max(limit, 10_000))
    try:
        _bsp(polygons, normals, eye, tolerance, minimum_area, out_polygons, out_owners)
    finally:
        sys.setrecursionlimit(limit)
    return out_polygons, out_owners


def _bsp(polygons, normals, eye, tolerance, minimum_area, out_polygons, out_owners):
    if not polygons:
        return
    if len(polygons) == 1:
        out_polygons.append(polygons[0][0])
        out_owners.append(polygons[0][1])
        return
    # Every corner's signed distance to a plane, for all the polygons at once: one row of
    # corners, each polygon's from starts[j] on (np.maximum.reduceat takes each one's span).
    points = np.concatenate([polygon for polygon, _ in polygons])
    starts = np.cumsum([0] + [len(polygon) for polygon, _ in polygons[:-1]])

    def distances(normal, origin):
        d = (points - origin) @ normal
        return d, np.maximum.reduceat(d, starts), np.minimum.reduceat(d, starts)

    # The splitter that cuts the fewest others (ties: the first).
    best, best_cuts = 0, None
    for i, (polygon, owner) in enumerate(polygons[:16]):
        _, high, low = distances(normals[owner], polygon[0])
        cuts = int(np.count_nonzero((high > tolerance) & (low < -tolerance)))
        if best_cuts is None or cuts < best_cuts:
            best, best_cuts = i, cuts
    splitter, owner = polygons[best]
    n, p0 = normals[owner], splitter[0]
    d_all, high, low = distances(n, p0)
    ends = np.append(starts[1:], len(points))
    front, back, coplanar = [], [], [(splitter, owner)]
    for i, (polygon, who) in enumerate(polygons):
        if i == best:
            continue
        if high[i] <= tolerance and low[i] >= -tolerance:
            coplanar.append((polygon, who))
        elif low[i] >= -tolerance:
            front.append((polygon, who))
        elif high[i] <= tolerance:
            back.append((polygon, who))
        else:
            ahead, behind = _split(polygon, d_all[starts[i]:ends[i]], tolerance)
            if _area(ahead) > minimum_area:
                front.append((ahead, who))
            if _area(behind) > minimum_area:
                back.append((behind, who))
    facing = float(n @ eye)
    # The eye is on the front side when the normal leans towards it: draw the
    # back side first. (Edge-on: the sides cannot overlap on screen.)
    first, last = (back, front) if facing >= 0 else (front, back)
    _bsp(first, normals, eye, tolerance, minimum_area, out_polygons, out_owners)
    for polygon, who in coplanar:
        out_polygons.append(polygon)
        out_owners.append(who)
    _bsp(last, normals, eye, tolerance, minimum_area, out_polygons, out_owners)


def _split(polygon, d, tolerance):
    """Split a convex polygon by the plane of signed distances ``d``."""
    ahead, behind = [], []
    count = len(polygon)
    for i in range(count):
        j = (i + 1) % count
        p, q, dp, dq = polygon[i], polygon[j], d[i], d[j]
        if dp >= -tolerance:
            ahead.append(p)
        if dp <= tolerance:
            behind.append(p)
        if (dp > tolerance and dq < -tolerance) or (dp < -tolerance and dq > tolerance):
            point = p + (dp / (dp - dq)) * (q - p)
            ahead.append(point)
            behind.append(point)
    return np.array(ahead), np.array(behind)


def _area(polygon) -> float:
    """Area of one planar 3D polygon ``(k, 3)``."""
    return float(np.linalg.norm(newell(polygon[None])[0])) if len(polygon) >= 3 else 0.0


def _unique_corners(polygon):
    keep = np.any(polygon != np.roll(polygon, 1, axis=0), axis=1)
    return polygon[keep] if keep.any() else polygon[:1]
