"""Which parts of line segments the eye sees: each segment cut exactly at the facets in front of it.

The occluders are the frame's facets, cut into triangles (a quad into two),
and the ground. Everything is linear along a segment ``p(t) = a + t (b - a)``,
``0 <= t <= 1``, under the parallel projection, so each (segment, triangle)
pair gives intervals of ``t`` by clipping against a few half-lines
``alpha + beta t >= 0`` at once for all pairs:

- *covers*: the segment's screen image lies inside the triangle's (three
  edge half-planes) and the triangle's plane lies nearer than the segment
  along the view ray, by more than the scene's tolerance (one half-line:
  depth differences are linear in ``t``; they change sign at most once);
- *on*: the segment lies within ``snap`` of the triangle in 3D (between the
  two planes at ``+-snap`` from its plane, and within ``snap`` of its three
  edges, measured in its plane).

The rule for a point of a segment, counted with sweeps over sorted interval
ends (no loop over segments or facets):

- hidden where a front-facing triangle covers it and it is not on that
  triangle: a line lying on a surface (a meridian on a sphere, an edge of a
  box) is not hidden by the facets it lies on, however its chords and the
  facets approximate the true surface;
- hidden where it is on a back-facing triangle of a closed shape and on no
  front-facing one: a curve on the far side of a sphere is hidden even where
  the tessellated outline, which lies inside the true one, does not cover it
  (a curve on a shape ends where its surface turns away, within ``snap`` of
  the true silhouette);
- hidden where the ground covers it (winding number, so any simple ground
  polygon) and it lies more than ``snap`` beyond the ground's plane.

``snap`` is in px (converted to scene units through the zoom). The
candidate pairs come from :func:`svgfacets.pairs.box_pairs` (a grid of
cells the size of a typical facet), boxes widened by ``snap``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .pairs import box_pairs

#: Pairs processed at a time (about 2 kB of work arrays each).
CHUNK = 100_000

#: Sweep channels: covered by a far front triangle, covered by a nearby
#: one, on a front side, on a back side, the ground's winding number.
CHANNELS = 5


@dataclass
class Pieces:
    """A partition of every segment's ``[0, 1]`` into seen and hidden runs, segment by segment.

    ``segment``, ``t0``, ``t1``: ``(m,)``; ``seen``: ``(m,) bool``. Runs of
    one segment follow each other, and two runs in a row differ in ``seen``.
    """

    segment: np.ndarray
    t0: np.ndarray
    t1: np.ndarray
    seen: np.ndarray


@dataclass
class Occluders:
    """Triangles (world and screen corners, normals) and the ground, ready to cut segments."""

    world: np.ndarray        # (T, 3, 3)
    screen: np.ndarray       # (T, 3, 2) px
    normal: np.ndarray       # (T, 3) unit, towards the side seen (front) or outwards (back)
    front: np.ndarray        # (T,) bool: facing the eye (or two-sided)
    closed: np.ndarray       # (T,) bool: of a closed shape
    facing: np.ndarray       # (T, 3) corner normals . eye (closed shapes: smoothed across shallow edges)
    reach: np.ndarray        # (T,) longest edge
    ground: np.ndarray | None = None    # (k, 3) world corners


#: Corners whose facets' normals differ by less than this (degrees) share a
#: smoothed normal; sharper edges (a box's) keep each facet's own.
CREASE = 30.0


def occluders(frame) -> Occluders:
    """The frame's facets as triangles: front-facing (two-sided ones always) and the
    back faces of closed shapes; degenerate triangles left out."""
    facets, view = frame.facets, frame.view
    corners = facets.corners
    k = corners.shape[1]
    fan = np.stack([np.zeros(k - 2, np.int64), np.arange(1, k - 1), np.arange(2, k)], axis=1)
    world = corners[:, fan].reshape(-1, 3, 3)
    owner = np.repeat(np.arange(len(corners)), k - 2)
    cross = np.cross(world[:, 1] - world[:, 0], world[:, 2] - world[:, 0])
    length = np.linalg.norm(cross, axis=1)
    keep = length > (frame.tolerance ** 2)
    world, owner, cross, length = world[keep], owner[keep], cross[keep], length[keep]
    flip = np.where(np.einsum("ij,ij->i", cross, facets.normal[owner]) < 0, -1.0, 1.0)[:, None]
    cross *= flip
    normal = cross / length[:, None]
    front = facets.two_sided[owner] | (facets.normal[owner] @ view.eye > 1e-12)
    closed = ~facets.two_sided[owner]
    # Smoothed corner normals: the area-weighted mean over the corners at one point.
    vertex = same_points(world.reshape(-1, 3))
    summed = np.zeros((int(vertex.max()) + 1 if len(vertex) else 0, 3))
    np.add.at(summed, vertex, np.repeat(cross, 3, axis=0))
    smooth = summed[vertex] / np.maximum(np.linalg.norm(summed[vertex], axis=1, keepdims=True), 1e-300)
    own = np.repeat(normal, 3, axis=0)
    shallow = np.einsum("ij,ij->i", smooth, own) > np.cos(np.radians(CREASE))
    corner_normal = np.where(shallow[:, None], smooth, own).reshape(-1, 3, 3)
    reach = np.linalg.norm(world - np.roll(world, -1, axis=1), axis=2).max(axis=1)
    ground = getattr(frame, "ground", None)          # in view space, like the facets
    return Occluders(world, view.project(world), normal, front, closed, corner_normal @ view.eye, reach, ground)


def same_points(points: np.ndarray) -> np.ndarray:
    """``(n,) int``: one label per distinct point (exact coordinates), by one lexicographic sort."""
    if len(points) == 0:
        return np.zeros(0, np.int64)
    order = np.lexsort(points.T[::-1])
    ordered = points[order]
    new = np.r_[True, np.any(ordered[1:] != ordered[:-1], axis=1)]
    label = np.empty(len(points), np.int64)
    label[order] = np.cumsum(new) - 1
    return label


def cut(segments: np.ndarray, snap, frame, found: Occluders | None = None, smooth=True) -> Pieces:
    """Seen and hidden runs of ``segments (S, 2, 3)`` (world), ``snap (S,)`` px each.

    ``smooth (S,)``: judge the segment against the smoothed surface of closed
    shapes (curves drawn on them: the module docstring's rule), or, where
    False, against the facets as drawn (the facets' own edges: on a facet
    turned away is hidden, on one turned towards the eye is not). A segment
    whose ends coincide is a point: one run, seen or not.
    """
    view, tolerance = frame.view, frame.tolerance
    found = occluders(frame) if found is None else found
    count = len(segments)
    if count == 0:
        return Pieces(np.zeros(0, np.int64), np.zeros(0), np.zeros(0), np.zeros(0, bool))
    snap = np.broadcast_to(np.asarray(snap, dtype=float), (count,))
    smooth = np.broadcast_to(np.asarray(smooth, dtype=bool), (count,))
    near = snap / view.zoom                                         # scene units
    screen = view.project(segments)                                # (S, 2, 2)
    low, high = screen.min(axis=1), screen.max(axis=1)
    widen = np.asarray(snap, dtype=float)[:, None] + 1e-9 * (1.0 + np.abs(screen).max())
    seg, tri = box_pairs(low - widen, high + widen, found.screen.min(axis=1), found.screen.max(axis=1))
    events = [_bounds(count)]
    for start in range(0, len(seg), CHUNK):
        s, t = seg[start:start + CHUNK], tri[start:start + CHUNK]
        events.append(_pair_events(segments[s], screen[s], near[s], smooth[s], s, found, t, view.eye, tolerance))
    if found.ground is not None:
        events.append(_ground_events(segments, screen, near, found.ground, view))
    return _sweep(events)


def _interval(alpha: np.ndarray, beta: np.ndarray):
    """Where ``alpha + beta t >= 0`` for every column, within [0, 1]: ``lo, hi, nonempty``."""
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = -alpha / beta
    lo = np.max(np.where(beta > 0, ratio, 0.0), axis=1, initial=0.0)
    hi = np.min(np.where(beta < 0, ratio, 1.0), axis=1, initial=1.0)
    held = np.all((beta != 0) | (alpha >= 0), axis=1)
    return lo, hi, held & (lo < hi)


def _meet(first, second):
    """The intersection of two interval arrays ``(lo, hi, nonempty)``."""
    lo, hi = np.maximum(first[0], second[0]), np.minimum(first[1], second[1])
    return lo, hi, first[2] & second[2] & (lo < hi)


def _within(a, u, q, n, inward, distance):
    """Where ``a + t u`` lies within ``distance`` of triangle ``q``'s plane and of its edges, in its plane."""
    plane_a = np.einsum("md,md->m", n, a - q[:, 0])
    plane_u = np.einsum("md,md->m", n, u)
    edge_a = np.einsum("mkd,mkd->mk", inward, a[:, None] - q)
    edge_u = np.einsum("mkd,md->mk", inward, u)
    alpha = np.column_stack([plane_a + distance, distance - plane_a, edge_a + distance[:, None]])
    beta = np.column_stack([plane_u, -plane_u, edge_u])
    return _interval(alpha, beta), (plane_a, plane_u, edge_a, edge_u)


def _pair_events(world, screen, near, curved, seg, found: Occluders, tri, eye, tolerance):
    """The sweep events of candidate pairs (segment ``seg[i]``, triangle ``tri[i]``)."""
    a, u = world[:, 0], world[:, 1] - world[:, 0]
    q, n = found.world[tri], found.normal[tri]
    front, closed = found.front[tri], found.closed[tri]
    edge = np.roll(q, -1, axis=1) - q
    inward = np.cross(n[:, None, :], edge)
    inward /= np.maximum(np.linalg.norm(inward, axis=2, keepdims=True), 1e-300)
    # On: within `near` of the triangle; nearby: within one of its edge lengths.
    on, (plane_a, plane_u, edge_a, edge_u) = _within(a, u, q, n, inward, near)
    nearby, _ = _within(a, u, q, n, inward, np.maximum(found.reach[tri], near))
    # Which way the smoothed surface faces at the point: linear in t through
    # its barycentric coordinates (edge distances over the heights).
    height = np.einsum("mkd,mkd->mk", inward, np.roll(q, -2, axis=1) - q)
    height = np.where(np.abs(height) > 0, height, 1.0)
    facing = np.roll(found.facing[tri], -2, axis=1)          # the corner opposite each edge
    side_a = (edge_a / height * facing).sum(axis=1)
    side_u = (edge_u / height * facing).sum(axis=1)
    towards = _interval(side_a[:, None], side_u[:, None])
    away = _interval(-side_a[:, None], -side_u[:, None])
    on_front = _meet(on, towards)
    on_back = _meet(on, away)
    # Covers: inside in screen, and the plane nearer along the view ray.
    qs = found.screen[tri]
    start, step = screen[:, 0], screen[:, 1] - screen[:, 0]
    sedge = np.roll(qs, -1, axis=1) - qs
    area = _cross2(qs[:, 1] - qs[:, 0], qs[:, 2] - qs[:, 0])
    sign = np.sign(area)[:, None]
    ahead = n @ eye
    way = np.where(ahead < 0, -1.0, 1.0)
    alpha = np.column_stack([sign * _cross2(sedge, start[:, None] - qs), -way * plane_a - tolerance * np.abs(ahead)])
    beta = np.column_stack([sign * _cross2(sedge, step[:, None]), -way * plane_u])
    cover = list(_interval(alpha, beta))
    cover[2] &= front & (np.abs(area) > 0) & (np.abs(ahead) > 1e-12)
    cover_on = _meet(cover, on)
    smooth = closed & curved
    cover_nearby = _only(_meet(cover, nearby), smooth)
    parts = [
        (cover, (1, 0, 0, 0, 0)),              # far: covered by a front triangle ...
        (cover_nearby, (-1, 1, 0, 0, 0)),      # ... nearby (a closed shape's facet within reach) ...
        (_only(cover_on, ~smooth), (-1, 0, 0, 0, 0)),    # ... except where the segment lies on it
        (_only(cover_on, smooth), (0, -1, 0, 0, 0)),
        (_only(on_front, smooth), (0, 0, 1, 0, 0)),       # on the side turned towards the eye
        (_only(on, ~smooth & front), (0, 0, 1, 0, 0)),
        (_only(on_back, smooth), (0, 0, 0, 1, 0)),        # on the side turned away
        (_only(on, ~smooth & ~front), (0, 0, 0, 1, 0)),
    ]
    return _events(seg, parts)


def _only(interval, mask):
    return interval[0], interval[1], interval[2] & mask


def _ground_events(world, screen, near, ground: np.ndarray, view):
    """Events of the ground: covered (winding of its fan triangles) and more than ``near`` beyond its plane."""
    plane = np.cross(ground[1] - ground[0], ground[2] - ground[0])
    facing = float(plane @ view.eye)
    if facing == 0 or len(ground) < 3:
        return None
    plane = plane * np.sign(facing) / np.linalg.norm(plane)             # towards the eye
    corners = view.project(ground)
    fan = np.stack([np.zeros(len(ground) - 2, np.int64), np.arange(1, len(ground) - 1),
                    np.arange(2, len(ground))], axis=1)
    qs = corners[fan]                                                   # (F, 3, 2)
    area = _cross2(qs[:, 1] - qs[:, 0], qs[:, 2] - qs[:, 0])
    keep = area != 0
    qs, area = qs[keep], area[keep]
    count, fans = len(world), len(qs)
    seg = np.repeat(np.arange(count), fans)
    q = np.tile(qs, (count, 1, 1))
    sign = np.tile(np.sign(area), count)[:, None]
    start, step = screen[seg, 0], screen[seg, 1] - screen[seg, 0]
    sedge = np.roll(q, -1, axis=1) - q
    height_a = (world[seg, 0] - ground[0]) @ plane
    height_u = (world[seg, 1] - world[seg, 0]) @ plane
    alpha = np.column_stack([sign * _cross2(sedge, start[:, None] - q), -height_a - near[seg]])
    beta = np.column_stack([sign * _cross2(sedge, step[:, None]), -height_u])
    lo, hi, inside = _interval(alpha, beta)
    weight = sign[:, 0].astype(np.int64)
    return _events(seg, [((lo, hi, inside & (weight > 0)), (0, 0, 0, 0, 1)),
                         ((lo, hi, inside & (weight < 0)), (0, 0, 0, 0, -1))])


def _cross2(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def _events(seg, parts):
    """Interval starts (+weights) and ends (-weights): ``(segment, t, weights (e, 4))``."""
    segs, ts, weights = [], [], []
    for (lo, hi, mask), weight in parts:
        picked = np.flatnonzero(mask)
        w = np.asarray(weight, dtype=np.int64)
        segs += [seg[picked], seg[picked]]
        ts += [lo[picked], hi[picked]]
        weights += [np.broadcast_to(w, (len(picked), CHANNELS)), np.broadcast_to(-w, (len(picked), CHANNELS))]
    return np.concatenate(segs), np.concatenate(ts), np.concatenate(weights)


def _bounds(count: int):
    """Each segment's ends, as events of no weight."""
    seg = np.repeat(np.arange(count), 2)
    return seg, np.tile([0.0, 1.0], count), np.zeros((2 * count, CHANNELS), np.int64)


def _sweep(events) -> Pieces:
    """Runs between sorted events, hidden by the rule of the module docstring."""
    events = [e for e in events if e is not None]
    seg = np.concatenate([e[0] for e in events])
    t = np.clip(np.concatenate([e[1] for e in events]), 0.0, 1.0)
    weights = np.concatenate([e[2] for e in events])
    order = np.lexsort((t, seg))
    seg, t, weights = seg[order], t[order], weights[order]
    level = np.cumsum(weights, axis=0)       # every segment's weights sum to zero
    far, nearby, on_front, on_back, ground = level.T
    hidden = (far > 0) | (((nearby > 0) | (on_back > 0)) & (on_front == 0)) | (ground != 0)
    # Run i goes from event i to event i + 1 of the same segment, in the state after event i.
    keep = (seg[:-1] == seg[1:]) & (t[1:] > t[:-1])
    index = np.flatnonzero(keep)
    run_seg, t0, t1, seen = seg[index], t[index], t[index + 1], ~hidden[index]
    # Merge neighbouring runs of one segment in the same state.
    new = np.r_[True, (run_seg[1:] != run_seg[:-1]) | (seen[1:] != seen[:-1])]
    starts = np.flatnonzero(new)
    ends = np.r_[starts[1:], len(run_seg)] - 1
    return Pieces(run_seg[starts], t0[starts], t1[ends], seen[starts])
