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
cells the size of a typical facet) against each facet's screen box, then
each of its triangles whose own box the segment's (widened by ``snap``)
meets; pairs whose depth ranges show they can add nothing, or only a
cover, are settled before any interval is made (:func:`_settle`).

Work that cannot change what is seen is left out, each shortcut checked
against the full rule (``tests/test_sightlines_culling.py``):

- back faces deep inside a closed shape's outline (:func:`_deep_back`);
- a planar convex quad turned one way throughout is one occluder, not two
  triangles (:func:`_whole_quads`);
- a front triangle wholly behind the segment (its nearest corner beyond the
  segment's farthest end) covers none of it, nor one whose screen box misses
  the segment's own (not widened by ``snap``);
- far covers first: a segment they cover from end to end drops its other
  pairs; the other pairs' covers next, cheap, and their nearby and *on*
  parts only where a cover is found, or where the segment may lie on a side
  turned away; *on front* runs only for segments that something may hide
  nearby or that lie on such a side;
- only segments with events are swept; the rest are one run each.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from .pairs import box_pairs, meets_any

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
    """The frame's facets as convex polygons, and the ground, ready to cut segments.

    Each occluder (a triangle, or a planar convex quad turned one way
    throughout; ``E`` edges, 3 or 4, a triangle among quads repeating an
    edge that is always met) carries the linear forms every pair evaluates
    (so that no pair recomputes them), coordinates first so that a pair's
    gather gives contiguous rows: ``forms (E + 2, 4, T)``, form ``k`` giving
    for a view-space point ``p`` the value ``forms[k, :3] . p - forms[k, 3]``:
    its signed distance from the plane (towards the side seen for a front
    one, outwards for a back one), its distances inside the ``E`` edges in
    the plane (edge ``k`` from corner ``k`` to ``k + 1``), and the facing of
    the smoothed normal there (``normal . eye``: for a triangle linear
    through the barycentric coordinates, closed shapes' corner normals
    smoothed across shallow edges; for a quad its sign, the same at every
    corner); ``edges (E, 3, T)`` the same for the screen edges at a screen
    point (``>= 0`` inside, scaled by twice the area).
    """

    forms: np.ndarray        # (E + 2, 4, T): plane, E edges, smoothed facing
    edges: np.ndarray        # (E, 3, T): screen edges
    ahead: np.ndarray        # (T,) normal . eye
    front: np.ndarray        # (T,) bool: facing the eye (or two-sided)
    closed: np.ndarray       # (T,) bool: of a closed shape
    covers: np.ndarray       # (T,) bool: can hide what lies behind (front, not edge-on)
    turns: np.ndarray        # (T,) bool: a corner's smoothed normal not towards the eye
    reach: np.ndarray        # (T,) longest edge (of a quad, or its diagonal: its triangles')
    depth: np.ndarray        # (2, T) nearest and farthest corner depth
    box: np.ndarray          # (4, T) least x and y of the screen corners, then greatest
    spread: np.ndarray       # (T,) how far a point within d of the plane and the edges
                             # may lie from the triangle, per unit of d
    cells: tuple             # (C,) first triangle and triangle count of each facet kept
    cell_box: tuple          # (2, C) rows: lowest and highest screen corner of each
    ground: np.ndarray | None = None    # (k, 3) view-space corners


#: Corners whose facets' normals differ by less than this (degrees) share a
#: smoothed normal; sharper edges (a box's) keep each facet's own.
CREASE = 30.0


def occluders(frame, margin: float | None = None) -> Occluders:
    """The frame's facets as occluders (triangles, and quads where one serves:
    :func:`_whole_quads`): front-facing (two-sided ones always) and the back
    faces of closed shapes; degenerate triangles left out.

    ``margin``: the largest ``snap`` (px) of the segments to be cut. Given,
    the back faces that can change nothing for such segments are left out
    too (:func:`_deep_back`): on a sphere, all but a ring at the outline.

    Worked in rows (``(3, T)`` arrays, one contiguous row per coordinate):
    every step is a few whole-row operations.
    """
    facets, view = frame.facets, frame.view
    corners = facets.corners
    n, k = corners.shape[:2]
    fans = k - 2                                  # triangles (0, i, i + 1) of each facet
    rows = np.ascontiguousarray(corners.transpose(2, 0, 1))                    # (3, n, k)
    labels = _point_classes(corners.reshape(-1, 3)).reshape(n, k)
    # Triangle t = facet * fans + i: corners as rows, and their point labels.
    tri = [np.repeat(rows[:, :, 0], fans, axis=1), rows[:, :, 1:k - 1].reshape(3, -1), rows[:, :, 2:].reshape(3, -1)]
    vertex = [np.repeat(labels[:, 0], fans), labels[:, 1:k - 1].ravel(), labels[:, 2:].ravel()]
    owner = np.repeat(np.arange(n), fans)
    cross = _cross(tri[1] - tri[0], tri[2] - tri[0])
    length = np.sqrt(_dot(cross, cross))
    keep = length > (frame.tolerance ** 2)
    # (every triangle but those that repeat a point: a facet's repeated corner, no edge at all)
    real = (vertex[0] != vertex[1]) & (vertex[1] != vertex[2]) & (vertex[2] != vertex[0])
    every_vertex = _pick(real, *vertex)
    every_closed = ~facets.two_sided[_pick(real, owner)[0]]
    # Everything below is worked on every triangle, the degenerate ones with
    # no normal (nothing facing, hiding nothing), and the triangles kept are
    # taken out once, at the end.
    facet_normal = _take(facets.normal.T, owner)
    # The normal is the facet's (turned towards the side seen), so it may point
    # against the corners' winding: a two-sided facet seen from behind (turned
    # towards the eye by the frame), on a Moebius strip wherever the strip's
    # orientation, which flips at its seam, points away. `wound` is -1 there:
    # the in-plane edge forms are made from the winding, not from the normal.
    wound = np.where(_dot(cross, facet_normal) < 0, -1.0, 1.0)
    cross *= np.where(keep, wound, 0.0)
    normal = cross / np.where(keep, length, 1.0)
    towards = facets.normal @ view.eye > 1e-12
    front = (facets.two_sided | towards)[owner]
    closed = ~facets.two_sided[owner]
    eye = view.eye[:, None]
    # Smoothed corner normals: the area-weighted mean over the corners at one
    # point (summed in triangle order, corner by corner: np.add.at's order).
    every = np.stack(vertex, axis=1).ravel()
    count = int(every.max()) + 1 if len(every) else 0
    summed = np.stack([np.bincount(every, np.repeat(cross[axis], 3), minlength=count) for axis in range(3)])
    unit = summed / np.maximum(np.sqrt(_dot(summed, summed)), 1e-300)
    ahead = _dot(normal, eye)
    # (the facing of a corner's smoothed normal is its point's: one number
    # gathered, not the normal's three)
    unit_ahead = _dot(unit, eye)
    facing = []
    for corner in range(3):
        at = vertex[corner]
        shallow = _dot([unit[0][at], unit[1][at], unit[2][at]], normal) > np.cos(np.radians(CREASE))
        facing.append(np.where(shallow, unit_ahead[at], ahead))
    # Screen corners (by view.project, as the segments are).
    screen = [np.ascontiguousarray(view.project(c.T).T) for c in tri]
    area = ((screen[1][0] - screen[0][0]) * (screen[2][1] - screen[0][1])
            - (screen[1][1] - screen[0][1]) * (screen[2][0] - screen[0][0]))
    covers = front & (np.abs(area) > 0) & (np.abs(ahead) > 1e-12)
    if margin is not None:
        keep &= ~_deep_back(tri, vertex, screen, facing, front, closed, covers, margin, every_vertex, every_closed)
    # A planar convex quad whose corners all face one way (everywhere but at
    # the outline, on a sphere) is one occluder: its two triangles' covers
    # join at the diagonal, and which side is on is the same everywhere.
    whole = _whole_quads(k, tri, owner, keep, normal, wound, facing, frame.tolerance)
    single = keep.copy()
    single[whole] = single[whole + 1] = False
    parts = []
    if len(whole):
        quad = [_take(tri[0], whole), _take(tri[1], whole), _take(tri[2], whole), _take(tri[2], whole + 1)]
        parts.append(_polygons(quad, [_take(screen[0], whole), _take(screen[1], whole), _take(screen[2], whole),
                                      _take(screen[2], whole + 1)], _take(normal, whole), None,
                               np.where(facing[0][whole] > 0, 1.0, -1.0), view, k, wound[whole],
                               extra=np.sqrt(_dot(quad[2] - quad[0], quad[2] - quad[0]))))
        parts[-1].update(front=front[whole], closed=closed[whole], covers=covers[whole], ahead=ahead[whole],
                         turns=facing[0][whole] < 0, first=np.arange(len(whole)), many=np.ones(len(whole), np.int64))
    if single.any() or not parts:
        pick = np.flatnonzero(single)
        part = _polygons([_take(c, pick) for c in tri], [_take(c, pick) for c in screen], _take(normal, pick),
                         [f[pick] for f in facing], None, view, max(k, 3) if parts else 3, wound[pick])
        owned = owner[pick]
        first = np.flatnonzero(np.r_[True, owned[1:] != owned[:-1]]) if len(owned) else np.zeros(0, np.int64)
        part.update(front=front[pick], closed=closed[pick], covers=covers[pick], ahead=ahead[pick],
                    turns=np.minimum(np.minimum(facing[0][pick], facing[1][pick]), facing[2][pick]) <= 0,
                    first=first, many=np.diff(np.r_[first, len(owned)]))
        parts.append(part)
    offset = np.cumsum([0] + [len(q["ahead"]) for q in parts[:-1]])
    joined = {name: np.concatenate([q[name] for q in parts], axis=-1) for name in parts[0] if name not in ("first", "many")}
    first = np.concatenate([q["first"] + o for q, o in zip(parts, offset)])
    many = np.concatenate([q["many"] for q in parts])
    box = joined["box"]
    return Occluders(
        forms=joined["forms"], edges=joined["edges"], ahead=joined["ahead"], front=joined["front"],
        closed=joined["closed"], covers=joined["covers"], reach=joined["reach"], turns=joined["turns"],
        depth=joined["depth"], box=box, cells=(first, many),
        cell_box=(np.stack([np.minimum.reduceat(box[axis], first) for axis in range(2)]),
                  np.stack([np.maximum.reduceat(box[2 + axis], first) for axis in range(2)]))
        if len(first) else (box[:2], box[2:]),
        spread=joined["spread"],
        ground=getattr(frame, "ground", None))           # in view space, like the facets


def _whole_quads(k, tri, owner, keep, normal, wound, facing, tolerance) -> np.ndarray:
    """First triangles (indices) of the facets to keep as one quad: both fan
    triangles kept, the fourth corner within ``tolerance`` of the first
    triangle's plane, every corner turning the way the first triangle winds
    about the normal (convex; ``wound``: :func:`occluders`), and the four
    corners' smoothed normals all towards the eye or all away (none edge-on)."""
    if k != 4 or len(owner) < 2:
        return np.zeros(0, np.int64)
    first = np.flatnonzero((owner[1:] == owner[:-1]) & keep[1:] & keep[:-1])
    second = first + 1
    corners = [_take(tri[0], first), _take(tri[1], first), _take(tri[2], first), _take(tri[2], second)]
    n = _take(normal, first)
    ok = np.abs(_dot(n, corners[3] - corners[0])) <= tolerance
    side = [corners[(j + 1) % 4] - corners[j] for j in range(4)]
    way = wound[first]
    for j in range(4):
        ok &= way * _dot(_cross(side[j], side[(j + 1) % 4]), n) > 0
    values = [facing[0][first], facing[1][first], facing[2][first], facing[2][second]]
    ahead = np.minimum.reduce(values) > 0
    away = np.maximum.reduce(values) < 0
    return first[ok & (ahead | away)]


def _polygons(corners, screen, normal, facing, sign, view, edges_out, wound, extra=None) -> dict:
    """The forms of convex planar polygons (``corners``: ``k`` rows ``(3, m)``, in
    order; ``screen``: their screen rows ``(2, m)``), as :class:`Occluders`
    holds them, with ``edges_out >= k`` edge forms (the ones past ``k`` always
    met). ``wound (m,)``: 1 where the corners turn counter-clockwise about
    ``normal``, -1 where clockwise (the normal turned against the winding):
    each edge form is ``wound`` times ``normal x edge``, so that it points
    inside either way. The facing form: through the corners' ``facing`` values (a
    triangle: linear in its barycentric coordinates), or the constant
    ``sign`` (a polygon facing one way throughout). ``extra``: another
    length for ``reach`` (a quad's diagonal, its triangles' longest side)."""
    count = len(corners)
    m = corners[0].shape[1]
    side = [corners[(j + 1) % count] - corners[j] for j in range(count)]   # edge j: corner j to j + 1
    lengths = [np.sqrt(_dot(e, e)) for e in side]
    reach = functools.reduce(np.maximum, lengths + ([extra] if extra is not None else []))
    # Written row by row into the forms (one pass each, no stacked temporaries).
    forms = np.empty((edges_out + 2, 4, m))
    forms[0, :3] = normal
    forms[0, 3] = _dot(normal, corners[0])
    inward, offsets = [], []
    for j, e in enumerate(side):
        row = forms[1 + j]
        row[0] = normal[1] * e[2] - normal[2] * e[1]
        row[1] = normal[2] * e[0] - normal[0] * e[2]
        row[2] = normal[0] * e[1] - normal[1] * e[0]
        row[:3] /= np.maximum(np.sqrt(_dot(row, row)), 1e-300)
        row[:3] *= wound
        row[3] = _dot(row, corners[j])
        inward.append(row[:3])
        offsets.append(row[3])
    forms[1 + count:1 + edges_out, :3] = 0.0
    forms[1 + count:1 + edges_out, 3] = -1.0                                  # always met
    last = edges_out + 1
    forms[last] = 0.0
    if facing is not None:
        for j in range(3):
            height = _dot(inward[j], corners[(j + 2) % 3] - corners[j])
            weight = facing[(j + 2) % 3] / np.where(np.abs(height) > 0, height, 1.0)   # the corner opposite edge j
            forms[last, :3] += weight * inward[j]
            forms[last, 3] += weight * offsets[j]
    else:
        forms[last, 3] = -sign
    area = sum(screen[j][0] * screen[(j + 1) % count][1] - screen[(j + 1) % count][0] * screen[j][1]
               for j in range(count))
    orient = np.sign(area)
    edges = np.empty((edges_out, 3, m))
    for j in range(count):
        following = screen[(j + 1) % count]
        np.multiply(-orient, following[1] - screen[j][1], out=edges[j, 0])
        np.multiply(orient, following[0] - screen[j][0], out=edges[j, 1])
        edges[j, 2] = edges[j, 0] * screen[j][0] + edges[j, 1] * screen[j][1]
    edges[count:, :2] = 0.0
    edges[count:, 2] = -1.0                                                   # always met
    depth = [view.depth(np.ascontiguousarray(c.T)) for c in corners]      # (the matrix product's rounding is the layout's)
    return dict(forms=forms, edges=edges, reach=reach,
                depth=np.stack([functools.reduce(np.minimum, depth), functools.reduce(np.maximum, depth)]),
                box=np.stack([functools.reduce(pick, [c[axis] for c in screen]) for pick in (np.minimum, np.maximum)
                              for axis in range(2)]),
                spread=_spread(side, lengths))


def _spread(side, lengths) -> np.ndarray:
    """How far (per unit of ``d``) a point within ``d`` of a convex polygon's plane
    and of its edges (``side``: edge vectors in order; ``lengths``) may lie from
    the polygon: it lies in the polygon grown about its inside, whose corners
    move out by ``d / sin(half the corner's angle)``, and off the plane by
    ``d`` at most."""
    half_sine = None
    for j in range(len(side)):
        cosine = -_dot(side[j], side[j - 1]) / np.maximum(lengths[j] * lengths[j - 1], 1e-300)
        sine = np.sqrt(np.clip((1.0 - cosine) / 2.0, 0.0, 1.0))
        half_sine = sine if half_sine is None else np.minimum(half_sine, sine)
    return 1.0 + 1.0 / np.maximum(half_sine, 1e-300) + 1e-6


def _deep_back(tri, vertex, screen, facing, front, closed, covers, margin, every_vertex, every_closed) -> np.ndarray:
    """``(T,) bool``: the back faces of closed shapes that can change nothing, for
    segments judged within ``margin`` px of a triangle (their ``snap``).

    A back face adds only *on* runs: on its back side (hidden), or on its
    front side where its smoothed normal turns to the eye. The second needs a
    corner facing the eye: such faces are kept. The first changes a point
    only where no triangle that can hide anything covers it or has it on its
    front. Along every ray through a closed, consistently wound surface the
    first face met faces the eye, so the images of the triangles that hide
    fill the surface's outline, and their union ends only at their edges
    whose other side is a triangle that does not hide: both ends of such an
    edge are *mixed* points (met by triangles that hide and ones that do
    not). A back face whose image, grown by ``margin`` times its spread (where
    the points within ``snap`` of it project), meets no edge of a hiding triangle with
    a mixed end lies inside, and is left out.

    ``every_vertex``: the point labels of every triangle of three points,
    degenerate ones included (counted as not hiding), and ``every_closed``
    which are of closed shapes: unless every directed edge of those has its
    reverse (the surfaces are closed and consistently wound; checked by a
    hash sum), nothing is left out.
    """
    count = len(front)
    candidate = ~front & closed
    for f in facing:
        candidate &= f < 0
    if not candidate.any() or not _closed_surfaces(_pick(every_closed, *every_vertex)):
        return np.zeros(count, dtype=bool)
    points = int(max(v.max() for v in every_vertex)) + 1
    met = np.bincount(np.concatenate(every_vertex), minlength=points)
    hiding = np.bincount(np.concatenate(_pick(covers, *vertex)), minlength=points)
    mixed = (hiding > 0) & (hiding < met)
    ends, other = [], []
    for j in range(3):
        k = (j + 1) % 3
        pick = np.flatnonzero(covers & (mixed[vertex[j]] | mixed[vertex[k]]))
        ends.append(_take(screen[j], pick))
        other.append(_take(screen[k], pick))
    p, q = np.concatenate(ends, axis=1), np.concatenate(other, axis=1)
    which = np.flatnonzero(candidate)
    corners = [_take(c, which) for c in tri]
    side = [corners[1] - corners[0], corners[2] - corners[1], corners[0] - corners[2]]
    grow = margin * _spread(side, [np.sqrt(_dot(e, e)) for e in side])
    low = np.stack([np.take(np.minimum(np.minimum(screen[0][axis], screen[1][axis]), screen[2][axis]), which) - grow
                    for axis in range(2)])
    high = np.stack([np.take(np.maximum(np.maximum(screen[0][axis], screen[1][axis]), screen[2][axis]), which) + grow
                     for axis in range(2)])
    candidate[which[meets_any(low, high, np.minimum(p, q), np.maximum(p, q))]] = False
    return candidate


def _closed_surfaces(vertex) -> bool:
    """Whether every directed edge of the triangles ``vertex`` (three label arrays)
    has its reverse among them: the sum over edges ``a -> b`` of
    ``h(a) g(b) - h(b) g(a)`` (wrapping 64-bit, ``h`` and ``g`` fixed hashes of
    the labels) is zero when it does, and not zero otherwise but with a
    chance of 2 ** -64. Triangles that repeat a corner add nothing."""
    if len(vertex[0]) == 0:
        return True
    labels = np.arange(int(max(v.max() for v in vertex)) + 1, dtype=np.uint64)
    with np.errstate(over="ignore"):
        hashes = []
        for salt in (1, 2):
            x = (labels + np.uint64(salt)) * np.uint64(0x9E3779B97F4A7C15)
            x ^= x >> np.uint64(31)
            x *= np.uint64(0xBF58476D1CE4E5B9)
            hashes.append(x ^ (x >> np.uint64(29)))
        h, g = ([np.take(x, v) for v in vertex] for x in hashes)       # each corner's, gathered once
        total = np.uint64(0)
        for j in range(3):
            k = (j + 1) % 3
            total += (h[j] * g[k]).sum(dtype=np.uint64) - (h[k] * g[j]).sum(dtype=np.uint64)
    return bool(total == 0)


def _pick(mask, *arrays) -> list:
    """Each of ``arrays`` where ``mask`` holds (the mask read once; numpy's
    boolean index is several times slower than ``take`` on a mask with no
    pattern)."""
    index = np.flatnonzero(mask)
    return [np.take(a, index, axis=-1) for a in arrays]


def _take(rows, index):
    """``rows[:, index]`` for ``(d, m)`` rows (numpy's fancy index along the
    second axis is several times slower than ``take``)."""
    return np.take(rows, index, axis=1)


def _dot(a, b):
    """Row-wise dot products of ``(3, m)`` rows (or a ``(3, 1)`` column)."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross(a, b):
    """Row-wise cross products of ``(3, m)`` rows."""
    return np.stack([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def _point_classes(points: np.ndarray) -> np.ndarray:
    """``(n,) int``: equal labels for equal points (exact coordinates), and
    different ones for different points, from 0 to the number of distinct
    points (in no particular order: what reads them only groups by them).

    A hash of each point's bits picks a slot in a table of at least ``4 n``;
    each slot holds one of its points (one write each), and a point equal
    to its slot's takes that point's index. The few others, whose slot holds
    a different point, are labelled by :func:`same_points`, after ``n``; the
    labels are then numbered in order. No sort of every point.
    """
    n = len(points)
    if n == 0:
        return np.zeros(0, np.int64)
    bits = np.ascontiguousarray(points + 0.0).view(np.uint64)       # (+ 0.0: -0.0 is 0.0)
    columns = [np.ascontiguousarray(bits[:, axis]) for axis in range(3)]
    # A hash (wrapping arithmetic): each coordinate's high bits (the sign)
    # folded down before it is mixed in, or (-x, -y) would meet (x, y).
    key = np.zeros(n, np.uint64)
    for column in columns:
        key = key * np.uint64(0x9E3779B97F4A7C15) + (column ^ (column >> np.uint64(29)))
    size = max(int(4 * n - 1).bit_length(), 4)
    slot = (key >> np.uint64(64 - size)).astype(np.intp)
    table = np.empty(1 << size, np.int64)
    table[slot] = np.arange(n)               # (where slots repeat, any one of their points)
    label = np.take(table, slot)
    other = np.flatnonzero(np.any([np.take(column, label) != column for column in columns], axis=0))
    if len(other):
        label[other] = n + same_points(np.take(points, other, axis=0))
    # Dense labels, 0 to the count of distinct points (arrays indexed by them stay small).
    used = np.zeros(2 * n, dtype=bool)
    used[label] = True
    return np.take(np.cumsum(used) - 1, label)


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
    snap_max = float(np.max(snap)) if np.size(snap) else 0.0
    found = occluders(frame, snap_max) if found is None else found
    count = len(segments)
    if count == 0:
        return Pieces(np.zeros(0, np.int64), np.zeros(0), np.zeros(0), np.zeros(0, bool))
    snap = np.broadcast_to(np.asarray(snap, dtype=float), (count,))
    smooth = np.broadcast_to(np.asarray(smooth, dtype=bool), (count,))
    near = snap / view.zoom                                         # scene units
    screen = view.project(segments)                                # (S, 2, 2)
    slack = 1e-9 * (1.0 + np.abs(screen).max())                     # (far beyond rounding)
    widen = np.asarray(snap, dtype=float) + slack
    # Pairs of a segment and a facet's box, then of the segment and each of
    # the facet's triangles whose own box it meets (half the boxes to sort).
    own = [np.stack([pick(screen[:, 0, axis], screen[:, 1, axis]) for axis in range(2)])
           for pick in (np.minimum, np.maximum)]
    low, high = own[0] - widen, own[1] + widen
    tight = own[0] - slack, own[1] + slack                          # the segment's own box: what a cover can meet
    seg, cell = box_pairs(low, high, *found.cell_box, exact=False)     # (each pair is cut exactly)
    first, many = found.cells
    many = many[cell]
    alone = many == 1                    # a facet of one occluder: its box is the facet's, met
    seg_alone, cell_alone = _pick(alone, seg, cell)
    tri_alone = first[cell_alone]
    seg, cell, many = _pick(~alone, seg, cell, many)
    seg = np.repeat(seg, many)
    tri = np.repeat(first[cell] - np.cumsum(many) + many, many) + np.arange(len(seg))
    meet = _box_meets(seg, tri, (low, high), found)
    seg, tri = (np.concatenate(pair) for pair in zip((seg_alone, tri_alone), _pick(meet, seg, tri)))
    # Each segment as rows (coordinates first, so that a gather gives
    # contiguous rows): its start and step in view space, then on screen.
    rows = np.concatenate([segments[:, 0].T, (segments[:, 1] - segments[:, 0]).T,
                           screen[:, 0].T, (screen[:, 1] - screen[:, 0]).T])
    seg, tri, close, nearby, covers = _settle(segments, near, smooth, found, seg, tri, view)
    hides = found.covers[tri]
    # Covered only: the far covers, first. A segment they cover from end to
    # end is hidden whatever else is found: its other pairs are dropped.
    far_seg, far_tri = _pick(covers, seg, tri)
    far_seg, far_tri = _pick(_box_meets(far_seg, far_tri, tight, found), far_seg, far_tri)
    far = _chunked(rows, near, smooth, far_seg, far_tri, found, tolerance, (True, False, False))
    full = _covered_whole(count, far)
    far = _keep_events(far, ~full[far[0]])
    open_ = ~full[seg]
    close, nearby, hides = close & open_, nearby & open_, hides & open_
    # A pair that hides nothing where the segment is not on its triangle: the
    # cover first, on every pair that can have one (cheap: screen edges and
    # the plane); the rest only where it is not empty.
    ask = (close & hides) | nearby
    covered = np.zeros(len(seg), dtype=bool)
    asked = np.flatnonzero(ask)
    asked = asked[_box_meets(np.take(seg, asked), np.take(tri, asked), tight, found)]
    covered[asked] = _covered(rows, np.take(seg, asked), np.take(tri, asked), found, tolerance)
    every_part = close & hides & covered
    nearby = nearby & covered
    # On only: a back face (or one hiding nothing), or a front one whose cover
    # is empty. Runs on a front side matter only to a segment that something
    # hides nearby or lies on a back side: such pairs are made only for those.
    on_only = close & ~hides
    turned = on_only | every_part | nearby | (close & hides & ~covered & found.turns[tri] & found.closed[tri] & smooth[seg])
    needs = np.zeros(count, dtype=bool)
    needs[seg[turned]] = True
    on_only |= close & hides & ~covered & needs[seg]
    events = [far]
    for pick, parts in ((every_part, (True, True, True)), (on_only, (False, False, True)), (nearby, (True, True, False))):
        events.append(_chunked(rows, near, smooth, *_pick(pick, seg, tri), found, tolerance, parts))
    if found.ground is not None:
        events.append(_ground_events(segments, screen, near, found.ground, view))
    # Only segments with events are swept; the others are one run each:
    # hidden if covered from end to end, else seen.
    events = _join(events)
    busy = np.zeros(count, dtype=bool)
    busy[events[0]] = True
    return _with_single_runs(_sweep([_bounds(np.flatnonzero(busy)), events]), busy, ~full)


def _box_meets(seg, tri, box, found: Occluders) -> np.ndarray:
    """``(m,) bool``: whether segment ``seg[i]``'s screen box (``box``: rows of lows,
    then of highs) meets triangle ``tri[i]``'s (a triangle can cover a segment only
    where its own box does)."""
    meet = np.ones(len(seg), dtype=bool)
    for axis in range(2):
        meet &= np.take(found.box[axis], tri) <= np.take(box[1][axis], seg)
        meet &= np.take(box[0][axis], seg) <= np.take(found.box[2 + axis], tri)
    return meet


def _chunked(rows, near, smooth, seg, tri, found, tolerance, parts):
    """:func:`_pair_events` of pairs ``seg, tri`` with ``parts``, :data:`CHUNK` pairs at a time."""
    found_events = [_pair_events(np.take(rows, seg[i:i + CHUNK], axis=1), near[seg[i:i + CHUNK]],
                                 smooth[seg[i:i + CHUNK]], seg[i:i + CHUNK], found, tri[i:i + CHUNK], tolerance, *parts)
                    for i in range(0, len(seg), CHUNK)]
    return _join(found_events)


def _join(events):
    """One ``(segment, t, code)`` triple of event lists."""
    events = [e for e in events if e is not None]
    if not events:
        return np.zeros(0, np.int64), np.zeros(0), np.zeros(0, np.int8)
    return tuple(np.concatenate([e[k] for e in events]) for k in range(3))


def _keep_events(events, mask):
    return tuple(_pick(mask, *events))


def _covered_whole(count, events) -> np.ndarray:
    """``(count,) bool``: the segments the cover intervals ``events`` cover from 0
    to 1: sorted by segment and start, no start beyond the ends before it (a
    running maximum, offset by twice the segment number, so that it runs per
    segment). Starts carry odd codes, ends even ones, each in the order of
    the other (:func:`_events`, chunk after chunk)."""
    start = events[2] % 2 == 1
    (seg, lo), hi = _pick(start, events[0], events[1]), _pick(~start, events[1])[0]
    half = len(seg)
    full = np.zeros(count, dtype=bool)
    if half == 0:
        return full
    order = np.lexsort((lo, seg))
    seg, lo, hi = seg[order], lo[order], hi[order]
    reach = np.maximum.accumulate(hi + 2.0 * seg) - 2.0 * seg
    first = np.r_[True, seg[1:] != seg[:-1]]
    gap = np.where(first, lo > 0.0, lo > np.r_[0.0, reach[:-1]])
    last = np.r_[seg[1:] != seg[:-1], True]
    full[seg[last]] = reach[last] >= 1.0
    full[seg[gap]] = False
    return full


def _settle(segments, near, smooth, found: Occluders, seg, tri, view):
    """Candidate pairs that can add anything, and what they can add:
    ``seg, tri`` and three masks: every part (``close``: the segment may lie
    on the triangle), covered and nearby only, covered only.

    A segment can be on a triangle only where their depth ranges lie within
    ``near`` times the triangle's ``spread``, and nearby within its reach
    times that; beyond, a front triangle can only cover it, and only if its
    nearest corner is nearer than the segment's farthest end (elsewhere its
    plane lies behind the segment wherever it is inside the triangle); a back
    one adds nothing.
    """
    depth = view.depth(segments)
    seg_far = np.take(np.maximum(depth[:, 0], depth[:, 1]), seg)
    tri_near = np.take(found.depth[0], tri)
    gap = np.maximum(np.maximum(tri_near - seg_far,
                                np.take(np.minimum(depth[:, 0], depth[:, 1]), seg) - np.take(found.depth[1], tri)), 0.0)
    spread = found.spread[tri]
    distance = near[seg]
    close = gap <= distance * spread
    covers = ~close & found.covers[tri] & (tri_near < seg_far)
    nearby = covers & smooth[seg] & found.closed[tri] & (gap <= np.maximum(found.reach[tri], distance) * spread)
    useful = close | covers
    return _pick(useful, seg, tri, close, nearby, covers & ~nearby)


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


def _pair_events(ends, near, curved, seg, found: Occluders, tri, tolerance, covered=True, nearby=True, on=True):
    """The sweep events of candidate pairs (segment ``seg[i]``, triangle ``tri[i]``).

    ``ends (10, m)``: each pair's segment start and step in view space,
    then on screen, as rows. ``covered``, ``nearby``, ``on``: which parts
    the pairs can have (:func:`_settle`): a triangle that hides nothing
    can only be lain on; one the segment is not on can only cover it, and
    be nearby.
    """
    a, u, start, step = ends[0:3], ends[3:6], ends[6:8], ends[8:10]
    sides = found.edges.shape[0]
    # The plane, then the edges, then the facing: the first rows needed (a view, then one gather).
    rows = 1 + (sides if nearby or on else 0) + (1 if on else 0)
    forms = np.take(found.forms[:rows], tri, axis=2)
    value_a, value_u = _values(forms, a), _values(forms, u, offsets=False)
    plane_a, plane_u = value_a[0], value_u[0]
    smooth = found.closed[tri] & curved
    parts = []
    if covered:
        cover = _cover(start, step, plane_a, plane_u, found, tri, tolerance)
        parts.append((cover, (1, 0, 0, 0, 0)))          # far: covered by a front triangle ...
    edge_a, edge_u = value_a[1:sides + 1], value_u[1:sides + 1]
    if covered and nearby:
        # Nearby: within one of its edge lengths of the triangle.
        close = _within(plane_a, plane_u, edge_a, edge_u, np.maximum(found.reach[tri], near))
        parts.append((_only(_meet(cover, close), smooth), (-1, 1, 0, 0, 0)))   # ... nearby (a closed shape's facet within reach) ...
    if on:
        # On: within `near` of the triangle. Which way the smoothed surface
        # faces there: linear in t through its barycentric coordinates.
        lying = _within(plane_a, plane_u, edge_a, edge_u, near)
        side_a, side_u = value_a[sides + 1], value_u[sides + 1]
        on_front = _meet(lying, _interval([side_a], [side_u]))
        on_back = _meet(lying, _interval([-side_a], [-side_u]))
        front = found.front[tri]
        if covered:
            cover_on = _meet(cover, lying)
            parts += [(_only(cover_on, ~smooth), (-1, 0, 0, 0, 0)),    # ... except where the segment lies on it
                      (_only(cover_on, smooth), (0, -1, 0, 0, 0))]
        parts += [
            (_only(on_front, smooth), (0, 0, 1, 0, 0)),       # on the side turned towards the eye
            (_only(lying, ~smooth & front), (0, 0, 1, 0, 0)),
            (_only(on_back, smooth), (0, 0, 0, 1, 0)),        # on the side turned away
            (_only(lying, ~smooth & ~front), (0, 0, 0, 1, 0)),
        ]
    return _events(seg, parts)


def _cover(start, step, plane_a, plane_u, found: Occluders, tri, tolerance):
    """Where the triangle covers the segment: inside it on screen, and its plane
    nearer along the view ray by more than ``tolerance`` (an interval array)."""
    edges = np.take(found.edges, tri, axis=2)
    ahead = found.ahead[tri]
    way = np.where(ahead < 0, -1.0, 1.0)
    cover = list(_interval([*_values(edges, start), -way * plane_a - tolerance * np.abs(ahead)],
                           [*_values(edges, step, offsets=False), -way * plane_u]))
    cover[2] &= found.covers[tri]
    return cover


def _covered(rows, seg, tri, found: Occluders, tolerance) -> np.ndarray:
    """``(m,) bool``: whether triangle ``tri[i]`` covers any of segment ``seg[i]``."""
    result = np.zeros(len(seg), dtype=bool)
    for i in range(0, len(seg), CHUNK):
        s, t = seg[i:i + CHUNK], tri[i:i + CHUNK]
        # The plane first: nearer than the segment at neither end (a linear
        # difference), it covers none of it; the screen edges only for the rest.
        plane = np.take(found.forms[0], t, axis=1)
        start, step = np.take(rows[0:3], s, axis=1), np.take(rows[3:6], s, axis=1)
        plane_a, plane_u = _values([plane], start)[0], _values([plane], step, offsets=False)[0]
        ahead = found.ahead[t]
        way, slack = np.where(ahead < 0, -1.0, 1.0), tolerance * np.abs(ahead)
        ahead_a = -way * plane_a - slack
        maybe = np.flatnonzero(((ahead_a >= 0) | (ahead_a - way * plane_u >= 0)) & found.covers[t])
        screen = np.take(rows[6:10], s[maybe], axis=1)
        result[i + maybe] = _cover(screen[0:2], screen[2:4], plane_a[maybe], plane_u[maybe], found, t[maybe],
                                   tolerance)[2]
    return result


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


#: The weights events carry, as codes into this table: 0 for none, then
#: each weight of :func:`_pair_events` and :func:`_ground_events` (odd) and
#: its negation (even), the interval's start and end.
_WEIGHTS = [(1, 0, 0, 0, 0), (-1, 1, 0, 0, 0), (-1, 0, 0, 0, 0), (0, -1, 0, 0, 0),
            (0, 0, 1, 0, 0), (0, 0, 0, 1, 0), (0, 0, 0, 0, 1), (0, 0, 0, 0, -1)]
_TABLE = np.array([(0,) * CHANNELS] + [v for w in _WEIGHTS for v in (w, tuple(-x for x in w))], dtype=np.int32)


def _events(seg, parts):
    """Interval starts and ends: ``(segment, t, weight code)`` (codes into ``_TABLE``)."""
    segs, ts, codes = [], [], []
    for (lo, hi, mask), weight in parts:
        picked = np.flatnonzero(mask)
        code = 2 * _WEIGHTS.index(weight) + 1
        segs += [seg[picked], seg[picked]]
        ts += [lo[picked], hi[picked]]
        codes += [np.full(len(picked), code, np.int8), np.full(len(picked), code + 1, np.int8)]
    return np.concatenate(segs), np.concatenate(ts), np.concatenate(codes)


def _bounds(segments: np.ndarray):
    """Each of ``segments``' ends, as events of no weight."""
    return np.repeat(segments, 2), np.tile([0.0, 1.0], len(segments)), np.zeros(2 * len(segments), np.int8)


def _with_single_runs(pieces: Pieces, swept: np.ndarray, seen: np.ndarray) -> Pieces:
    """``pieces`` of the segments ``swept`` (a mask), with one run from 0 to 1 for each
    other segment, seen where ``seen`` says; segment by segment, in order."""
    single = np.flatnonzero(~swept)
    if len(single) == 0:
        return pieces
    runs = np.bincount(pieces.segment, minlength=len(swept))
    before = np.cumsum(runs) - runs                              # a segment's first run in `pieces`
    runs[single] = 1
    offset = np.cumsum(runs) - runs                              # ... and in the result
    where = offset[pieces.segment] + np.arange(len(pieces.segment)) - before[pieces.segment]
    total = int(runs.sum())
    segment, t0, t1, shown = np.empty(total, np.int64), np.zeros(total), np.ones(total), np.empty(total, bool)
    segment[where], t0[where], t1[where], shown[where] = pieces.segment, pieces.t0, pieces.t1, pieces.seen
    segment[offset[single]], shown[offset[single]] = single, seen[single]
    return Pieces(segment, t0, t1, shown)


def _sweep(events) -> Pieces:
    """Runs between sorted events, hidden by the rule of the module docstring."""
    events = [e for e in events if e is not None]
    seg = np.concatenate([e[0] for e in events])
    t = np.clip(np.concatenate([e[1] for e in events]), 0.0, 1.0)
    code = np.concatenate([e[2] for e in events])
    if len(seg) == 0:
        return Pieces(np.zeros(0, np.int64), np.zeros(0), np.zeros(0), np.zeros(0, bool))
    order = _event_order(seg, t)
    seg, t, code = seg[order], t[order], code[order]
    far, nearby, on_front, on_back, ground = _running_sums(seg, code)
    hidden = (far > 0) | (((nearby > 0) | (on_back > 0)) & (on_front == 0)) | (ground != 0)
    # Run i goes from event i to event i + 1 of the same segment, in the state after event i.
    keep = (seg[:-1] == seg[1:]) & (t[1:] > t[:-1])
    index = np.flatnonzero(keep)
    run_seg, t0, t1, seen = seg[index], t[index], t[index + 1], ~hidden[index]
    seen = _absorb_slivers(run_seg, t1 - t0, seen)
    # Merge neighbouring runs of one segment in the same state.
    new = np.r_[True, (run_seg[1:] != run_seg[:-1]) | (seen[1:] != seen[:-1])]
    starts = np.flatnonzero(new)
    ends = np.r_[starts[1:], len(run_seg)] - 1
    return Pieces(run_seg[starts], t0[starts], t1[ends], seen[starts])


def _event_order(seg, t) -> np.ndarray:
    """The order of events by segment, then ``t``: one sort of the float key
    ``seg + t / 2``, then, where rounding made the keys of unequal ``t`` equal
    (ends a few ulps apart, where facets share an edge), those runs of equal
    keys sorted again by ``t``: the order of the two-key sort, at the price
    of one."""
    key = seg + 0.5 * t
    order = np.argsort(key)
    sorted_key, sorted_t = key[order], t[order]
    wrong = np.flatnonzero(sorted_t[1:] < sorted_t[:-1])
    wrong = wrong[seg[order[wrong]] == seg[order[wrong + 1]]]     # (within a segment: equal keys)
    if len(wrong):
        run = np.cumsum(np.r_[False, sorted_key[1:] != sorted_key[:-1]])
        fix = np.flatnonzero(np.isin(run, run[wrong]))
        picked = order[fix]
        order[fix] = picked[np.lexsort((t[picked], run[fix]))]
    return order


#: Bits of each channel's count in one packed running sum (signed, so
#: counts from -2048 to 2047).
_BITS = 12
_PACKED = (_TABLE.astype(np.int64) << (_BITS * np.arange(CHANNELS, dtype=np.int64))).sum(axis=1)


def _running_sums(seg, code) -> list:
    """Each channel's running sum over events sorted by segment: one cumulative
    sum of the channels packed in an int64 (each field signed), unpacked;
    five sums where a segment has so many events that a field could overflow."""
    if len(seg) == 0 or np.bincount(seg).max() >= 2 ** (_BITS - 1):
        return [np.cumsum(column[code]) for column in _TABLE.T]
    packed = np.cumsum(_PACKED[code])
    sums, half, mask = [], 1 << (_BITS - 1), (1 << _BITS) - 1
    for _ in range(CHANNELS):
        field = ((packed + half) & mask) - half
        sums.append(field)
        packed = (packed - field) >> _BITS
    return sums


#: Runs shorter than this (a fraction of their segment) are rounding, not
#: geometry: where two facets share an edge, the one's interval may end a
#: few ulps before the other's begins.
SLIVER = 1e-9


def _absorb_slivers(segment, length, seen):
    """``seen`` with each run shorter than :data:`SLIVER` taking its segment's previous
    longer run's state (or, at the segment's start, the next one's), so that
    the merge joins it: a sliver would break a path (and restart its dashes)."""
    short = length < SLIVER
    if not short.any():
        return seen
    position = np.arange(len(seen))
    before = np.maximum.accumulate(np.where(short, -1, position))
    after = np.minimum.accumulate(np.where(short, len(seen), position)[::-1])[::-1]
    use_before = short & (before >= 0) & (segment[np.maximum(before, 0)] == segment)
    use_after = short & ~use_before & (after < len(seen)) & (segment[np.minimum(after, len(seen) - 1)] == segment)
    seen = seen.copy()
    seen[use_before] = seen[before[use_before]]
    seen[use_after] = seen[after[use_after]]
    return seen
