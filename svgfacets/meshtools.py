"""Mesh faces as numpy arrays: parsing, splitting n-gons, merging, orienting.

Faces are held in CSR form: ``flat`` (all vertex indices, face after face)
and ``lengths`` (corners per face); ``offsets`` are the cumulative lengths.
Everything here works on whole arrays, grouped by face length where a face's
corners have to be seen together; only the parsing of ragged Python lists
walks the faces in Python (the data are Python objects then).
"""

from __future__ import annotations

import itertools
import numbers

import numpy as np

from .validate import SceneError, number

#: Relative tolerance for a face to count as planar (distance of a corner to
#: the face's plane over the face's size).
PLANAR = 1e-6
#: Coincident vertices merged by ``closed = "auto"``: within this fraction of the mesh size.
MERGE = 1e-9


def offsets_of(lengths: np.ndarray) -> np.ndarray:
    return np.concatenate([[0], np.cumsum(lengths)[:-1]]).astype(np.int64)


def parse_faces(faces, vertex_count: int) -> tuple[np.ndarray, np.ndarray]:
    """``(flat, lengths)`` int64 from an integer array or a list of index lists.

    Accepts numpy integer arrays of any integer dtype, lists of lists or of
    numpy rows, numpy integer scalars, integral floats; refuses anything else
    with the key of the first bad entry (``faces[i][j]``).
    """
    if isinstance(faces, np.ndarray) and faces.dtype != object:
        if faces.ndim != 2 or faces.shape[0] == 0:
            raise SceneError("faces", "must list at least one face of at least 3 vertex indices")
        if faces.shape[1] < 3:
            raise SceneError("faces[0]", "must list at least 3 vertex indices")
        flat, lengths = faces.ravel(), np.full(len(faces), faces.shape[1], np.int64)
        return _checked(flat, lengths, vertex_count, lambda k: faces.flat[k])
    if isinstance(faces, (str, bytes, dict)) or not hasattr(faces, "__len__"):
        raise SceneError("faces", "must be a list of faces, each a list of vertex indices")
    faces = list(faces)
    if not faces:
        raise SceneError("faces", "must list at least one face")
    for i, face in enumerate(faces):        # Python objects: each face is looked at once
        if isinstance(face, (str, bytes, dict)) or not hasattr(face, "__len__") or len(face) < 3:
            raise SceneError(f"faces[{i}]", "must list at least 3 vertex indices")
    lengths = np.fromiter(map(len, faces), np.int64, len(faces))
    values = list(itertools.chain.from_iterable(faces))
    kinds = set(map(type, values))
    if not all(issubclass(t, (numbers.Integral, numbers.Real)) and not issubclass(t, (bool, np.bool_))
               for t in kinds):
        k = next(k for k, v in enumerate(values)
                 if isinstance(v, (bool, np.bool_)) or not isinstance(v, (numbers.Integral, numbers.Real)))
        _refuse(values[k], k, lengths, vertex_count)
    return _checked(np.asarray(values), lengths, vertex_count, values.__getitem__)


def _checked(flat, lengths, vertex_count, value_at):
    """Range and integer checks on the whole array; the first bad entry is named."""
    if flat.dtype.kind == "f":
        bad = ~np.isfinite(flat) | (flat != np.round(flat)) | (flat < 0) | (flat > vertex_count - 1)
    elif flat.dtype.kind in "iu":
        bad = (flat < 0) | (flat > vertex_count - 1) if flat.dtype.kind == "i" else flat > vertex_count - 1
    else:
        bad = np.ones(len(flat), bool)
    if bad.any():
        k = int(np.argmax(bad))
        _refuse(value_at(k), k, lengths, vertex_count)
    return flat.astype(np.int64), lengths


def _refuse(value, k, lengths, vertex_count):
    offsets = offsets_of(lengths)
    i = int(np.searchsorted(offsets, k, side="right") - 1)
    key = f"faces[{i}][{k - offsets[i]}]"
    if isinstance(value, np.generic) and not isinstance(value, np.bool_):
        value = value.item()                 # np.int64(7) is the integer 7
    number(value, key, low=0, high=vertex_count - 1, integer=True)
    raise SceneError(key, f"must be an integer vertex index, got {value!r}")  # pragma: no cover


def to_tuples(flat, lengths) -> tuple:
    """Faces as a tuple of tuples (the frozen dataclass field)."""
    if len(lengths) and np.all(lengths == lengths[0]):
        return tuple(zip(*flat.reshape(len(lengths), int(lengths[0])).T.tolist()))
    return tuple(tuple(part.tolist()) for part in np.split(flat, np.cumsum(lengths)[:-1]))


def _fan_pattern(k: int) -> np.ndarray:
    """Local corner indices of the quad fan that covers a convex k-gon."""
    pieces, j = [], 1
    while j < k - 1:
        piece = [0, *range(j, min(j + 3, k))]
        pieces.append(piece + [piece[-1]] * (4 - len(piece)))
        j += 2 if k - j > 2 else 1
    return np.array(pieces)


def pieces(vertices: np.ndarray, flat: np.ndarray, lengths: np.ndarray, owners: bool = False):
    """Facets ``(P, 4)`` of vertex indices (a triangle repeats its last) and the count of split faces.

    Triangles stay; planar convex quads stay; planar convex n-gons become a
    fan of quads; every other face (non-planar or non-convex) is cut into
    triangles by ear clipping, all faces of one length at once. With
    ``owners``, also the face each facet comes from, ``(P,) int``.
    """
    offsets = offsets_of(lengths)
    out, order, split = [], [], 0
    for k in np.unique(lengths):
        rows = np.flatnonzero(lengths == k)
        index = flat[offsets[rows][:, None] + np.arange(k)]
        if k == 3:
            out.append(index[:, [0, 1, 2, 2]])
            order.append(np.repeat(rows, 1))
            continue
        good, xy = _planar_convex(vertices[index])
        if good.any():
            pattern = _fan_pattern(k)
            out.append(index[good][:, pattern].reshape(-1, 4))
            order.append(np.repeat(rows[good], len(pattern)))
        if (~good).any():
            triangles = ear_clip(xy[~good])
            bad_index = index[~good]
            local = bad_index[np.arange(len(bad_index))[:, None, None], triangles]
            out.append(local[..., [0, 1, 2, 2]].reshape(-1, 4))
            order.append(np.repeat(rows[~good], k - 2))
            split += int((~good).sum())
    # The facets in the faces' own order (the "given" drawing order keeps its meaning).
    order = np.concatenate(order)
    keep = np.argsort(order, kind="stable")
    if owners:
        return np.concatenate(out)[keep], split, order[keep]
    return np.concatenate(out)[keep], split


def in_own_units(vectors: np.ndarray, axes) -> np.ndarray:
    """``vectors`` divided by a power of two near their largest magnitude over ``axes`` (per
    remaining index): exactly (every mantissa kept), so that products of a few of them neither
    underflow nor overflow whatever the scale, and every test on them decides as it would at
    scale 1. All zero stays zero."""
    biggest = np.abs(vectors).max(axis=axes, keepdims=True)
    _, exponent = np.frexp(np.where(biggest > 0, biggest, 1.0))
    return np.ldexp(vectors, -exponent)


def _frame(points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Newell unit normals, and 2D coordinates in the face's plane (counter-clockwise), scaled to ~1."""
    local = in_own_units(points - points.mean(axis=1, keepdims=True), (1, 2))
    normal = np.cross(local, np.roll(local, -1, axis=1)).sum(axis=1)
    length = np.linalg.norm(normal, axis=1)
    n = np.where(length[:, None] > 0, normal / np.where(length > 0, length, 1)[:, None], [0.0, 0.0, 1.0])
    helper = np.where(np.abs(n[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    u = np.cross(n, helper)
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    v = np.cross(n, u)
    size = np.abs(local).max(axis=(1, 2))
    size = np.where(size > 0, size, 1.0)
    xy = np.stack([np.einsum("fkd,fd->fk", local, u), np.einsum("fkd,fd->fk", local, v)], axis=-1)
    height = np.abs(np.einsum("fkd,fd->fk", local, n)).max(axis=1)
    return height / size, xy / size[:, None, None], length > 0


def planar_convex(points: np.ndarray) -> np.ndarray:
    """``(F,) bool``: which faces ``points (F, k, 3)`` are planar (within :data:`PLANAR`) and
    convex, the faces a mesh keeps whole (zero-area ones too: the renderer drops them)."""
    return _planar_convex(points)[0]


def _planar_convex(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Which faces are planar and convex (turning one way, once around), and their 2D corners."""
    height, xy, area = _frame(points)
    edge = np.roll(xy, -1, axis=1) - xy
    before = np.roll(edge, 1, axis=1)
    cross = before[..., 0] * edge[..., 1] - before[..., 1] * edge[..., 0]
    dot = (before * edge).sum(axis=-1)
    turning = np.arctan2(cross, dot).sum(axis=1)
    convex = np.all(cross >= -1e-12, axis=1) & (np.abs(turning - 2 * np.pi) < 1e-6)
    # A zero-area face stays as it is: the renderer drops it.
    return (height <= PLANAR) & convex | ~area, xy


def ear_clip(xy: np.ndarray) -> np.ndarray:
    """Triangles ``(m, k - 2, 3)`` (local corner indices) of m counter-clockwise simple k-gons.

    One ear is cut from every polygon per step: a convex corner whose
    triangle holds no other remaining corner. A polygon with no ear left
    (rounding, or a self-intersecting face) cuts its most convex corner.
    Cost ``m k^3`` for all.
    """
    m, k = xy.shape[:2]
    rows = np.arange(m)
    remaining = np.tile(np.arange(k), (m, 1))
    triangles = np.empty((m, k - 2, 3), np.int64)
    for step in range(k - 3):
        r = remaining.shape[1]
        p = xy[rows[:, None], remaining]                       # (m, r, 2)
        a, c = np.roll(p, 1, axis=1), np.roll(p, -1, axis=1)
        turn = _cross2(p - a, c - p)
        # inside[f, i, j]: corner j lies in (or on) the triangle of ear i
        q = p[:, None, :, :]
        inside = ((_cross2(p - a, c - a)[..., None] > 0)
                  & (_cross2((p - a)[:, :, None], q - a[:, :, None]) >= -1e-12)
                  & (_cross2((c - p)[:, :, None], q - p[:, :, None]) >= -1e-12)
                  & (_cross2((a - c)[:, :, None], q - c[:, :, None]) >= -1e-12))
        j = np.arange(r)
        own = (j[None, :] == j[:, None]) | (j[None, :] == (j[:, None] - 1) % r) | (j[None, :] == (j[:, None] + 1) % r)
        # corners that coincide with the ear's own corners do not block it
        same = (np.all(q == a[:, :, None], axis=-1) | np.all(q == p[:, :, None], axis=-1)
                | np.all(q == c[:, :, None], axis=-1))
        blocked = (inside & ~own[None] & ~same).any(axis=2)
        ear = (turn > 1e-12) & ~blocked
        choice = np.where(ear.any(axis=1), np.argmax(ear, axis=1), np.argmax(turn, axis=1))
        triangles[:, step] = np.stack([remaining[rows, choice - 1], remaining[rows, choice],
                                       remaining[rows, (choice + 1) % r]], axis=1)
        remaining = remaining[np.arange(r)[None, :] != choice[:, None]].reshape(m, r - 1)
    triangles[:, k - 3] = remaining
    return triangles


def _cross2(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def merge_vertices(vertices, flat, lengths, details: bool = False):
    """Coincident vertices (within ``MERGE`` of the mesh size) merged; faces that
    collapse lose their repeated corners, and faces left with fewer than 3 are dropped.

    Returns ``(vertices, flat, lengths)``; the kept vertices stay in their
    first order (:func:`coincident` says which vertices merge). With
    ``details``, also the original index of each kept vertex and the mask
    of the faces kept.
    """
    size = float(np.ptp(vertices, axis=0).max()) or 1.0
    label = coincident(vertices, MERGE * size)
    n = len(vertices)
    keep_vertex = label == np.arange(n)
    rank = np.cumsum(keep_vertex) - 1
    merged = vertices[keep_vertex]
    flat = rank[label][flat]
    following = flat[_next(lengths)]
    keep = flat != following
    new_lengths = np.add.reduceat(keep, offsets_of(lengths)) if len(flat) else lengths
    face_of = np.repeat(np.arange(len(lengths)), lengths)
    alive = new_lengths >= 3
    keep &= alive[face_of]
    if details:
        return merged, flat[keep], new_lengths[alive], np.flatnonzero(keep_vertex), alive
    return merged, flat[keep], new_lengths[alive]


def coincident(vertices: np.ndarray, tolerance: float) -> np.ndarray:
    """For each of ``vertices (n, 3)``, the least index of the vertices it coincides with.

    Points are snapped to cells of twice ``tolerance`` on eight grids, each
    shifted by half a cell along some of the axes: two points within the
    tolerance along every axis share a cell on at least one of them (the
    gap between two points crosses at most one of a cell edge and its
    half-shifted twin). Points sharing a cell take the least index among
    them, repeated until nothing changes (so chains of near points join).
    Returns ``label (n,) int64``: ``label[i] == i`` for the vertices kept.
    """
    n = len(vertices)
    if n == 0:
        return np.zeros(0, np.int64)
    scaled = (vertices - vertices.min(axis=0)) / (2 * tolerance)
    grids = []
    for shift in itertools.product((0.0, 0.5), repeat=3):
        grids.append(_rows(np.floor(scaled + shift).astype(np.int64)))
    label = np.arange(n)
    while True:
        new = label
        for cell in grids:
            least = np.full(int(cell.max()) + 1, n)
            np.minimum.at(least, cell, new)
            new = np.minimum(new, least[cell])
        new = new[new]
        if np.array_equal(new, label):
            return label
        label = new


def components(n: int, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Connected components of n nodes joined by the edges ``a[i] - b[i]``: each
    node's label is the least node of its component.

    Hooking and pointer jumping (Shiloach-Vishkin style): every round hooks
    each tree's root onto the least root it touches, then jumps pointers to
    the roots; a few rounds, each a pass over the edges.
    """
    label = np.arange(n)
    while True:
        la, lb = label[a], label[b]
        high, low = np.maximum(la, lb), np.minimum(la, lb)
        join = high != low
        if not join.any():
            return label
        np.minimum.at(label, high[join], low[join])
        while True:
            jumped = label[label]
            if np.array_equal(jumped, label):
                break
            label = jumped


def _rows(keys: np.ndarray) -> np.ndarray:
    """A group number per row of an integer array, equal rows alike (a lexsort: faster than unique(axis=0))."""
    order = np.lexsort(keys.T[::-1])
    ordered = keys[order]
    starts = np.concatenate([[True], np.any(ordered[1:] != ordered[:-1], axis=1)])
    group = np.empty(len(keys), np.int64)
    group[order] = np.cumsum(starts) - 1
    return group


def _next(lengths):
    """For each position of ``flat``, the position of the next corner of its face (cyclic)."""
    offsets = offsets_of(lengths)
    position = np.arange(int(lengths.sum()))
    following = position + 1
    following[offsets + lengths - 1] = offsets
    return following


def orient(vertices, flat, lengths) -> tuple[bool, np.ndarray, int]:
    """Is the surface closed, and its faces with consistent outward winding.

    Closed: every edge is shared by exactly two faces, and the faces can be
    wound so that each shared edge is traversed once each way (orientable).
    Then faces are flipped (over the face adjacency, every component at once:
    connected components by hooking and pointer jumping, parities by a breadth-first
    sweep from each component's least face) so that each component has positive
    signed volume. Returns ``(closed, flat, flipped)``; an open or non-orientable
    surface keeps its faces.
    """
    if len(flat) == 0:
        return False, flat, 0
    start, end = flat, flat[_next(lengths)]
    face_of = np.repeat(np.arange(len(lengths)), lengths)
    count = len(vertices)
    key = np.minimum(start, end) * count + np.maximum(start, end)
    order = np.argsort(key, kind="stable")
    _, uses = np.unique(key, return_counts=True)
    if not np.all(uses == 2):
        return False, flat, 0
    first, second = order[0::2], order[1::2]
    fa, fb = face_of[first], face_of[second]
    same = (start[first] < end[first]) == (start[second] < end[second])   # same direction: one must flip
    if np.any((fa == fb) & same):
        return False, flat, 0
    n = len(lengths)
    label = components(n, fa, fb)
    # parities: breadth-first from each component's least face, all components at
    # once; each step looks only at the edges of the faces reached by the last one
    parity = np.full(n, -1, np.int64)
    frontier = np.flatnonzero(label == np.arange(n))
    parity[frontier] = 0
    source = np.concatenate([fa, fb])
    order = np.argsort(source, kind="stable")
    target = np.concatenate([fb, fa])[order]
    flip_across = np.concatenate([same, same]).astype(np.int64)[order]
    first_edge = np.searchsorted(source[order], np.arange(n + 1))
    degree = np.diff(first_edge)
    while len(frontier):
        counts = degree[frontier]
        ends = np.cumsum(counts)
        edge = np.repeat(first_edge[frontier] - (ends - counts), counts) + np.arange(int(ends[-1]) if len(ends) else 0)
        reached = target[edge]
        new = parity[reached] < 0
        reached, edge = reached[new], edge[new]
        parity[reached] = parity[np.repeat(frontier, counts)[new]] ^ flip_across[edge]
        frontier = np.unique(reached)
    if np.any((parity[fa] ^ parity[fb]) != same):
        return False, flat, 0                      # non-orientable: two-sided
    # signed volume per component, with the parities applied (a flip negates a face's share),
    # in units of the mesh's size (products of three coordinates)
    vertices = in_own_units(vertices, (0, 1))
    centre = vertices.mean(axis=0)
    offsets = offsets_of(lengths)
    position = np.arange(len(flat))
    inner = (position - offsets[face_of] >= 1) & (position - offsets[face_of] <= lengths[face_of] - 2)
    p0 = vertices[flat[offsets[face_of[inner]]]] - centre
    p1 = vertices[flat[inner]] - centre
    p2 = vertices[flat[position[inner] + 1]] - centre
    share = np.einsum("ij,ij->i", p0, np.cross(p1, p2))
    face_volume = np.bincount(face_of[inner], weights=share, minlength=n) * np.where(parity == 1, -1.0, 1.0)
    volume = np.bincount(label, weights=face_volume, minlength=n)
    flip = (parity == 1) ^ (volume[label] < 0)
    if not flip.any():
        return True, flat, 0
    local = position - offsets[face_of]
    source_position = np.where(flip[face_of], offsets[face_of] + lengths[face_of] - 1 - local, position)
    return True, flat[source_position], int(flip.sum())
