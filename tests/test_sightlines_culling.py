"""Back faces left out of line occlusion change nothing, and the box test behind it;
front facets wholly behind a segment or beside its box, whose covers are not asked, cover none of it.

:func:`svgfacets.sightlines.occluders` given the segments' largest ``snap``
leaves out the back faces of closed shapes that lie inside the outline. The
independent answer is the same cut with every back face kept: the runs must
be equal, number for number, on curves on shapes (judged against the smooth
surface), shapes' own edges, and lines anywhere around them.
"""

from __future__ import annotations

import numpy as np
import pytest

import svgfacets
from svgfacets import sightlines
from svgfacets.pairs import meets_any


def frame_of(*shapes, size=200, **camera):
    scene = svgfacets.Scene(list(shapes), canvas=svgfacets.Canvas(width=size, height=size),
                            **({"camera": svgfacets.Camera(**camera)} if camera else {}))
    return svgfacets.prepare(scene)


def globe_segments(samples=120):
    found = []
    for lon in np.radians(np.arange(0, 360, 15)):
        t = np.linspace(-np.pi / 2, np.pi / 2, samples)
        found.append(np.column_stack([np.cos(t) * np.cos(lon), np.cos(t) * np.sin(lon), np.sin(t)]))
    for lat in np.radians(np.arange(-75, 90, 15)):
        t = np.linspace(0, 2 * np.pi, samples)
        found.append(np.column_stack([np.cos(lat) * np.cos(t), np.cos(lat) * np.sin(t), np.full(samples, np.sin(lat))]))
    return np.concatenate([np.stack([c[:-1], c[1:]], axis=1) for c in found])


def knot_segments(samples=600):
    t = np.linspace(0, 2 * np.pi, samples)
    u, v = 2 * t, 3 * t                      # a (2, 3) torus knot on the default torus
    radius = 1.0 + 0.4 * np.cos(v)
    points = np.column_stack([radius * np.cos(u), radius * np.sin(u), 0.4 * np.sin(v)])
    return np.stack([points[:-1], points[1:]], axis=1)


def random_segments(count, seed, low=(-1.6, -1.6, -1.0), high=(1.6, 1.6, 1.0)):
    rng = np.random.default_rng(seed)
    return rng.uniform(low, high, size=(count, 2, 3))


def same_runs(frame, segments, snap, smooth):
    whole = sightlines.cut(segments, snap, frame, sightlines.occluders(frame), smooth=smooth)
    culled = sightlines.cut(segments, snap, frame, sightlines.occluders(frame, float(np.max(snap))), smooth=smooth)
    for name in ("segment", "t0", "t1", "seen"):
        assert np.array_equal(getattr(whole, name), getattr(culled, name)), name
    return whole


@pytest.mark.parametrize("alpha, azimuth", [(30, 45), (80, 10), (-20, 200)])
def test_curves_on_a_sphere_are_cut_alike_without_its_deep_back_faces(alpha, azimuth):
    frame = frame_of(svgfacets.sphere(meridians=48, parallels=24), alpha=alpha, azimuth=azimuth)
    pieces = same_runs(frame, globe_segments(), 0.5, True)
    assert pieces.seen.any() and not pieces.seen.all()


def test_a_knot_on_a_torus_and_lines_through_it_are_cut_alike():
    frame = frame_of(svgfacets.torus(steps=[48, 24]), alpha=35, azimuth=20)
    same_runs(frame, knot_segments(), 0.5, True)
    same_runs(frame, random_segments(400, 1), np.random.default_rng(2).uniform(0.1, 2.0, 400), False)


def test_edges_of_a_box_and_lines_in_perspective_are_cut_alike():
    box = svgfacets.box(size=(1.2, 0.8, 0.6))
    frame = frame_of(box, svgfacets.sphere(center=(0.9, 0.2, 0.3), radius=0.5, meridians=32, parallels=16),
                     projection="perspective", distance=4.0)
    corners = np.array([[x, y, z] for x in (-0.6, 0.6) for y in (-0.4, 0.4) for z in (-0.3, 0.3)])
    pairs = [(i, j) for i in range(8) for j in range(i + 1, 8) if bin(i ^ j).count("1") == 1]
    edges = np.array([[corners[i], corners[j]] for i, j in pairs])
    same_runs(frame, edges, 0.25, False)
    same_runs(frame, random_segments(300, 3), 0.25, True)


def test_a_sphere_keeps_only_the_back_faces_that_reach_its_outline():
    frame = frame_of(svgfacets.sphere(), size=800, alpha=30, azimuth=45)
    every = sightlines.occluders(frame)
    kept = sightlines.occluders(frame, 0.5)
    back_every, back_kept = (~every.front).sum(), (~kept.front).sum()
    assert back_every > 11250 and back_kept < 0.3 * back_every     # (11,250 back quads, a few split)
    # Each kept back face, grown by what a point within snap of it may stray
    # (spread * snap px), reaches the true outline, a circle.
    centre, radius = frame.view.project(np.zeros(3)), frame.view.zoom * 1.0
    box, grow = kept.box[:, ~kept.front], 0.5 * kept.spread[~kept.front]
    far_corner = np.hypot(np.maximum(np.abs(box[0] - centre[0]), np.abs(box[2] - centre[0])),
                          np.maximum(np.abs(box[1] - centre[1]), np.abs(box[3] - centre[1])))
    assert np.all(far_corner + np.sqrt(2) * grow > radius - 16)     # (16: a facet's size, the outline edges' boxes)


def test_a_mesh_said_closed_but_open_keeps_every_back_face():
    """Seen through a hole, back faces are not inside the outline: none is left out."""
    corners = svgfacets.prepare(svgfacets.Scene([svgfacets.sphere(meridians=24, parallels=12)])).world.corners
    vertices = corners[:-6].reshape(-1, 3)                   # six facets off: a hole
    faces = np.arange(len(vertices)).reshape(len(corners) - 6, -1)
    frame = frame_of(svgfacets.mesh(vertices, faces, closed=True), alpha=30, azimuth=45)
    every = sightlines.occluders(frame)
    assert (~every.front).sum() > 100
    assert sightlines.occluders(frame, 0.5).forms.shape[2] == every.forms.shape[2]
    closed = frame_of(svgfacets.mesh(corners.reshape(-1, 3), np.arange(corners.size // 3).reshape(len(corners), -1),
                                     closed=True), alpha=30, azimuth=45)
    assert sightlines.occluders(closed, 0.5).forms.shape[2] < sightlines.occluders(closed).forms.shape[2]


def test_meets_any_finds_every_meeting_box_and_errs_by_at_most_a_cell():
    rng = np.random.default_rng(7)
    low_a = rng.uniform(0, 100, (500, 2))
    high_a = low_a + rng.uniform(0, 6, (500, 2))
    low_b = rng.uniform(0, 100, (60, 2))
    high_b = low_b + rng.uniform(0, 3, (60, 2))
    got = meets_any(low_a.T, high_a.T, low_b.T, high_b.T)

    def meeting(grow):
        return np.any((low_a[:, None] - grow <= high_b[None]).all(-1) & (low_b[None] <= high_a[:, None] + grow).all(-1), axis=1)

    truth = meeting(0.0)
    assert truth.sum() > 20 and (~truth).sum() > 20
    assert np.all(got[truth])
    span = max(high_a.max(), high_b.max()) - min(low_a.min(), low_b.min())
    cell = max(np.max(high_a - low_a, axis=1).mean() / 2, span / 511)
    assert not np.any(got & ~meeting(2 * cell))


def seen_length(pieces, count):
    return np.bincount(pieces.segment, (pieces.t1 - pieces.t0) * pieces.seen, minlength=count)


def test_a_quad_hides_what_its_two_triangles_hide():
    """A planar convex quad is one occluder; lines behind, through and on it are seen
    as where the same quad given as two triangles stands."""
    corners = np.array([[-1.0, -0.8, 0.0], [1.1, -0.9, 0.0], [0.9, 1.0, 0.0], [-1.2, 0.7, 0.0]])
    quad = frame_of(svgfacets.mesh(corners, [[0, 1, 2, 3]], closed=False), alpha=50, azimuth=30)
    halves = frame_of(svgfacets.mesh(corners, [[0, 1, 2], [0, 2, 3]], closed=False), alpha=50, azimuth=30)
    assert sightlines.occluders(quad).forms.shape[2] == 1
    assert sightlines.occluders(halves).forms.shape[2] == 2
    rng = np.random.default_rng(5)
    segments = rng.uniform([-1.5, -1.5, -1.0], [1.5, 1.5, 1.0], size=(300, 2, 3))
    lying = rng.uniform([-0.6, -0.6, 0.0], [0.6, 0.6, 0.0], size=(100, 2, 3))       # in its plane, inside
    for group in (segments, lying):
        a = sightlines.cut(group, 0.25, quad, smooth=False)
        b = sightlines.cut(group, 0.25, halves, smooth=False)
        assert np.allclose(seen_length(a, len(group)), seen_length(b, len(group)), rtol=0, atol=1e-9)
    assert seen_length(sightlines.cut(lying, 0.25, quad, smooth=False), len(lying)).min() == 1.0


@pytest.mark.parametrize("closed", [True, False])
def test_runs_do_not_depend_on_how_many_pairs_are_worked_at_a_time(monkeypatch, closed):
    """Pairs are worked CHUNK at a time; the segments covered from end to end are read from
    every chunk's intervals (a bug once paired one chunk's starts with another's ends)."""
    sphere = svgfacets.sphere(meridians=32, parallels=16)
    shape = sphere if closed else svgfacets.mesh(*_open_hemisphere(sphere), closed=False)
    frame = frame_of(shape, alpha=30, azimuth=45)
    segments = np.concatenate([globe_segments(60), random_segments(300, 9)])
    whole = sightlines.cut(segments, 0.25, frame, smooth=closed)
    monkeypatch.setattr(sightlines, "CHUNK", 97)
    chunked = sightlines.cut(segments, 0.25, frame, smooth=closed)
    assert np.array_equal(whole.segment, chunked.segment) and np.array_equal(whole.seen, chunked.seen)
    assert np.allclose(whole.t0, chunked.t0, rtol=0, atol=1e-12) and np.allclose(whole.t1, chunked.t1, rtol=0, atol=1e-12)
    assert (~whole.seen).sum() > 100


def _open_hemisphere(sphere):
    corners = svgfacets.prepare(svgfacets.Scene([sphere])).world.corners
    keep = corners[:, :, 2].mean(axis=1) > -0.2            # an open bowl, two-sided
    vertices = corners[keep].reshape(-1, 3)
    return vertices, np.arange(len(vertices)).reshape(-1, corners.shape[1])


def test_a_front_facet_wholly_behind_a_segment_or_beside_its_box_covers_none_of_it():
    """The premises of two shortcuts in cutting: where a front facet's nearest corner
    is no nearer than a segment's farthest end, or its screen box misses the segment's,
    its full cover test (screen edges and plane) finds nothing, on every such pair
    around a torus and a box."""
    frame = frame_of(svgfacets.torus(steps=[32, 16]), svgfacets.box(size=(0.8, 0.8, 0.8), center=(1.0, 0.0, 0.3)),
                     alpha=25, azimuth=35)
    found = sightlines.occluders(frame)
    segments = np.concatenate([knot_segments(400), random_segments(400, 12)])
    depth = frame.view.depth(segments)
    seg, tri = np.nonzero(np.ones((len(segments), len(found.ahead)), dtype=bool))       # every pair
    screen = frame.view.project(segments)
    rows = np.concatenate([segments[:, 0].T, (segments[:, 1] - segments[:, 0]).T,
                           screen[:, 0].T, (screen[:, 1] - screen[:, 0]).T])
    behind = found.covers[tri] & (found.depth[0][tri] >= depth.max(axis=1)[seg])
    assert behind.sum() > 10_000
    assert not sightlines._covered(rows, seg[behind], tri[behind], found, frame.tolerance).any()
    # (the control: front facets wholly in front of a segment cover some of them)
    ahead = found.covers[tri] & (found.depth[1][tri] < depth.min(axis=1)[seg])
    assert sightlines._covered(rows, seg[ahead], tri[ahead], found, frame.tolerance).sum() > 100
    # Nor does a front facet whose screen box misses the segment's own.
    own = np.stack([screen.min(axis=1).T, screen.max(axis=1).T])
    apart = found.covers[tri] & ~sightlines._box_meets(seg, tri, own, found)
    assert apart.sum() > 100_000
    assert not sightlines._covered(rows, seg[apart], tri[apart], found, frame.tolerance).any()
