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

import functools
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
    """Triangles (world and screen corners, normals) and the ground, ready to cut segments.

    Besides the corners, each triangle carries the linear forms every pair
    evaluates (so that no pair recomputes them), coordinates last so that
    a pair's gather gives contiguous rows: ``forms (5, 4, T)``, form ``k``
    giving for a view-space point ``p`` the value ``forms[k, :3] . p -
    forms[k, 3]``: its signed distance from the plane (towards ``normal``),
    its distances inside the three edges in the plane (edge ``k`` from
    corner ``k`` to ``k + 1``), and the smoothed normal's facing there
    (linear through the barycentric coordinates); ``edges (3, 3, T)`` the
    same for the screen edges of a screen point (``>= 0`` inside).
    """

    world: np.ndarray        # (T, 3, 3)
    screen: np.ndarray       # (T, 3, 2) px
    normal: np.ndarray       # (T, 3) unit, towards the side seen (front) or outwards (back)
    front: np.ndarray        # (T,) bool: facing the eye (or two-sided)
    closed: np.ndarray       # (T,) bool: of a closed shape
    facing: np.ndarray       # (T, 3) corner normals . eye (closed shapes: smoothed across shallow edges)
    reach: np.ndarray        # (T,) longest edge
    ground: np.ndarray | None = None    # (k, 3) world corners
    forms: np.ndarray | None = None          # (5, 4, T): plane, three edges, smoothed facing
    edges: np.ndarray | None = None          # (3, 3, T): screen edges, inward, scaled by twice the area
    ahead: np.ndarray | None = None          # (T,) normal . eye
    covers: np.ndarray | None = None         # (T,) bool: can hide what lies behind (front, not edge-on)
    depth: np.ndarray | None = None          # (T, 2) nearest and farthest corner depth
    box: tuple | None = None                 # (T, 2) lowest and highest screen corner
    spread: np.ndarray | None = None         # (T,) how far a point within d of the triangle
                                             # (plane and edges) may lie from it, per unit of d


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
    # Smoothed corner normals: the area-weighted mean over the corners at one
    # point. Points are labelled once per facet corner (a fan's corners are
    # facet corners), not once per triangle corner.
    labels = same_points(corners.reshape(-1, 3)).reshape(len(corners), k)
    vertex = labels[:, fan].reshape(-1, 3)[keep].reshape(-1)
    summed = np.zeros((int(vertex.max()) + 1 if len(vertex) else 0, 3))
    for axis in range(3):        # (np.add.at is slow; bincount adds in the same order)
        summed[:, axis] = np.bincount(vertex, np.repeat(cross[:, axis], 3), minlength=len(summed))
    smooth = summed[vertex] / np.maximum(np.linalg.norm(summed[vertex], axis=1, keepdims=True), 1e-300)
    own = np.repeat(normal, 3, axis=0)
    shallow = np.einsum("ij,ij->i", smooth, own) > np.cos(np.radians(CREASE))
    corner_normal = np.where(shallow[:, None], smooth, own).reshape(-1, 3, 3)
    side = np.roll(world, -1, axis=1) - world                                # edge k: corner k to k + 1
    lengths = np.linalg.norm(side, axis=2)
    reach = _most(lengths)
    facing = corner_normal @ view.eye
    screen = view.project(world)
    ground = getattr(frame, "ground", None)          # in view space, like the facets
    found = Occluders(world, screen, normal, front, closed, facing, reach, ground)
    # The forms of the pairs (see the class docstring).
    inward = np.cross(normal[:, None, :], side)
    inward /= np.maximum(np.linalg.norm(inward, axis=2, keepdims=True), 1e-300)
    inward_offset = np.einsum("tkd,tkd->tk", inward, world)
    height = np.einsum("tkd,tkd->tk", inward, np.roll(world, -2, axis=1) - world)
    height = np.where(np.abs(height) > 0, height, 1.0)
    weight = np.roll(facing, -2, axis=1) / height            # the corner opposite each edge
    forms = np.concatenate([normal[:, None], inward, np.einsum("tk,tkd->td", weight, inward)[:, None]], axis=1)
    offsets = np.column_stack([np.einsum("td,td->t", normal, world[:, 0]), inward_offset,
                               np.einsum("tk,tk->t", weight, inward_offset)])
    found.forms = np.ascontiguousarray(np.concatenate([forms, offsets[..., None]], axis=2).transpose(1, 2, 0))
    sedge = np.roll(screen, -1, axis=1) - screen
    area = _cross2(screen[:, 1] - screen[:, 0], screen[:, 2] - screen[:, 0])
    sign = np.sign(area)[:, None, None]
    edges = sign * np.stack([-sedge[..., 1], sedge[..., 0]], axis=-1)
    offsets = np.einsum("tkd,tkd->tk", edges, screen)
    found.edges = np.ascontiguousarray(np.concatenate([edges, offsets[..., None]], axis=2).transpose(1, 2, 0))
    found.ahead = normal @ view.eye
    found.covers = front & (np.abs(area) > 0) & (np.abs(found.ahead) > 1e-12)
    depth = view.depth(world)
    found.depth = np.column_stack([_least(depth), _most(depth)])
    found.box = (_least(screen), _most(screen))
    # A point within d of the plane and inside every edge pushed out by d lies
    # in the triangle grown about its incentre, whose corners move out by
    # d / sin(half the corner's angle), and off the plane by d at most.
    cosine = -np.einsum("tkd,tkd->tk", side, np.roll(side, 1, axis=1)) / np.maximum(
        lengths * np.roll(lengths, 1, axis=1), 1e-300)
    half_sine = _least(np.sqrt(np.clip((1.0 - cosine) / 2.0, 0.0, 1.0)))
    found.spread = 1.0 + 1.0 / np.maximum(half_sine, 1e-300) + 1e-6
    return found


def _least(values: np.ndarray) -> np.ndarray:
    """The least along axis 1 (a short one: numpy reduces short inner axes slowly)."""
    return functools.reduce(np.minimum, np.moveaxis(values, 1, 0))


def _most(values: np.ndarray) -> np.ndarray:
    """The greatest along axis 1."""
    return functools.reduce(np.maximum, np.moveaxis(values, 1, 0))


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

    Candidate pairs far apart in depth are settled before any interval is
    made: a segment can be *on* a triangle only within ``near`` times the
    triangle's ``spread`` of its depth range, and *nearby* within its reach
    times that; beyond, a front triangle can only cover it, and a back one
    does nothing.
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
    low, high = np.minimum(screen[:, 0], screen[:, 1]), np.maximum(screen[:, 0], screen[:, 1])
    widen = np.asarray(snap, dtype=float)[:, None] + 1e-9 * (1.0 + np.abs(screen).max())
    seg, tri = box_pairs(low - widen, high + widen, *found.box)
    depth = view.depth(segments)
    gap = np.maximum(np.maximum(found.depth[tri, 0] - np.maximum(depth[:, 0], depth[:, 1])[seg],
                                np.minimum(depth[:, 0], depth[:, 1])[seg] - found.depth[tri, 1]), 0.0)
    spread = found.spread[tri]
    close = gap <= near[seg] * spread                    # may be on the triangle: everything
    covers = ~close & found.covers[tri]                  # can only be covered (and nearby)
    nearby = covers & smooth[seg] & found.closed[tri] & (gap <= np.maximum(found.reach[tri], near[seg]) * spread)
    # Each segment as rows (coordinates first, so that a gather gives
    # contiguous rows): its start and step in view space, then on screen.
    rows = np.concatenate([segments[:, 0].T, (segments[:, 1] - segments[:, 0]).T,
                           screen[:, 0].T, (screen[:, 1] - screen[:, 0]).T])
    events = [_bounds(count)]
    for level, pick in ((2, close), (1, nearby), (0, covers & ~nearby)):
        s_all, t_all = seg[pick], tri[pick]
        for start in range(0, len(s_all), CHUNK):
            s, t = s_all[start:start + CHUNK], t_all[start:start + CHUNK]
            events.append(_pair_events(np.take(rows, s, axis=1), near[s], smooth[s], s, found, t, tolerance, level))
    if found.ground is not None:
        events.append(_ground_events(segments, screen, near, found.ground, view))
    return _sweep(events)


def _interval(alpha, beta):
    """Where ``alpha[k] + beta[k] t >= 0`` for every ``k``, within [0, 1]: ``lo, hi, nonempty``.

    ``alpha``, ``beta``: sequences of ``(m,)`` rows (one per half-line; a
    row each keeps every operation on contiguous arrays).
    """
    lo, hi, held = 0.0, 1.0, True
    with np.errstate(divide="ignore", invalid="ignore"):
        for a, b in zip(alpha, beta):
            ratio = -a / b
            lo = np.maximum(lo, np.where(b > 0, ratio, 0.0))
            hi = np.minimum(hi, np.where(b < 0, ratio, 1.0))
            held = held & ((b != 0) | (a >= 0))
    return lo, hi, held & (lo < hi)


def _meet(first, second):
    """The intersection of two interval arrays ``(lo, hi, nonempty)``."""
    lo, hi = np.maximum(first[0], second[0]), np.minimum(first[1], second[1])
    return lo, hi, first[2] & second[2] & (lo < hi)


def _within(plane_a, plane_u, edge_a, edge_u, distance):
    """Where ``a + t u`` lies within ``distance`` of a triangle's plane and of its edges, in its plane."""
    return _interval([plane_a + distance, distance - plane_a, *(e + distance for e in edge_a)],
                     [plane_u, -plane_u, *edge_u])


def _values(forms, points, offsets=True):
    """Each form of ``forms (k, d [+ 1], m)`` at ``points`` (``d`` rows of ``(m,)``): ``k`` rows."""
    values = []
    for form in forms:
        value = form[0] * points[0]
        for axis in range(1, len(points)):
            value += form[axis] * points[axis]
        values.append(value - form[len(points)] if offsets else value)
    return values


def _pair_events(ends, near, curved, seg, found: Occluders, tri, tolerance, level=2):
    """The sweep events of candidate pairs (segment ``seg[i]``, triangle ``tri[i]``).

    ``ends (10, m)``: each pair's segment start and step in view space,
    then on screen, as rows. ``level`` 2: every part; 1: only covered and
    nearby (the segment is not on the triangle); 0: only covered (not
    nearby either).
    """
    a, u, start, step = ends[0:3], ends[3:6], ends[6:8], ends[8:10]
    rows = 5 if level == 2 else 4 if level == 1 else 1
    forms = np.take(found.forms[:rows], tri, axis=2)
    value_a, value_u = _values(forms, a), _values(forms, u, offsets=False)
    plane_a, plane_u = value_a[0], value_u[0]
    # Covers: inside in screen, and the plane nearer along the view ray.
    edges = np.take(found.edges, tri, axis=2)
    ahead = found.ahead[tri]
    way = np.where(ahead < 0, -1.0, 1.0)
    cover = list(_interval([*_values(edges, start), -way * plane_a - tolerance * np.abs(ahead)],
                           [*_values(edges, step, offsets=False), -way * plane_u]))
    cover[2] &= found.covers[tri]
    smooth = found.closed[tri] & curved
    parts = [(cover, (1, 0, 0, 0, 0))]               # far: covered by a front triangle ...
    if level == 0:
        return _events(seg, parts)
    # On: within `near` of the triangle; nearby: within one of its edge lengths.
    edge_a, edge_u = value_a[1:4], value_u[1:4]
    nearby = _within(plane_a, plane_u, edge_a, edge_u, np.maximum(found.reach[tri], near))
    parts.append((_only(_meet(cover, nearby), smooth), (-1, 1, 0, 0, 0)))   # ... nearby (a closed shape's facet within reach) ...
    if level == 1:
        return _events(seg, parts)
    on = _within(plane_a, plane_u, edge_a, edge_u, near)
    # Which way the smoothed surface faces at the point: linear in t through
    # its barycentric coordinates.
    side_a, side_u = value_a[4], value_u[4]
    towards = _interval([side_a], [side_u])
    away = _interval([-side_a], [-side_u])
    on_front = _meet(on, towards)
    on_back = _meet(on, away)
    cover_on = _meet(cover, on)
    front = found.front[tri]
    parts += [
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
    lo, hi, inside = _interval(alpha.T, beta.T)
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
