"""Curves and outlines on parametric surfaces, across their welded seams, against the true surfaces.

A parametric surface is two-sided: the frame turns each facet seen from
behind towards the eye, against its corners' winding. A Moebius strip's
winding flips at its welded seam (its ends meet reversed), so which facets
are turned depends on where ``u`` starts, not on the geometry; a torus
parametrised the other way round has every facet seen turned. A curve drawn
exactly on the surface must be hidden where the surface covers it and only
there, and ``edges = "outline"`` must draw the border and the folds, never the
seam, wherever the parameter starts.

Oracles, independent of the facets and of :mod:`svgfacets.sightlines`
(and, for a line just behind a flat two-sided surface seen from either side,
the brute-force test of every facet,
:func:`svgfacets.measure.oracle.seen_by_brute_force`):

- the Moebius strip is ruled, ``S = C(u) + v D(u)``: the ray from a point
  ``P`` towards the eye meets ruling ``u`` where ``det[C(u) - P, D(u), e] = 0``
  (sign changes on a fine grid of ``u``, refined by bisection), hitting the
  strip where ``|v|`` is within its half-width; its fold is where
  ``n . e = 0``, linear in ``v`` along each ruling;
- the torus: the real roots of its quartic along the ray (the eigenvalues of
  the companion matrix); its contour where ``n . e = 0``;
- the unit sphere: ``P`` is hidden where ``P . e < 0``; its contour is the
  great circle ``P . e = 0``.

Judged: samples off the curve's own contour band (``|n . e| < 0.15``, where
the tessellated outline may differ from the true one), more than 1.5 px on
screen from a change of the oracle's answer, and whose answer is the same
with the surface met beyond 0.05 px or beyond 1.5 px in depth (a layer that
close is within the facets' chord error and ``snap`` of the point).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import svgfacets as sf
from svgfacets import sightlines
from svgfacets.geometry import rotation
from svgfacets.measure.oracle import seen_by_brute_force
from svgfacets.measure.raster import rasterize
from svgfacets.strokes import edge_strokes

HALF = 0.8                        # the strip's half-width in v
STRIP = dict(x="(1 + v/2*cos(u/2)) * cos(u)", y="(1 + v/2*cos(u/2)) * sin(u)", z="v/2*sin(u/2)",
             v=(-HALF, HALF), resolution=(72, 6))
TILT = (35, 0, -60)               # gallery/31-moebius.toml's
TORUS = {"outward": dict(x="(1 + 0.4*cos(v))*cos(u)", y="(1 + 0.4*cos(v))*sin(u)", z="0.4*sin(v)",
                         resolution=(48, 24)),
         "inward": dict(x="(1 + 0.4*cos(u))*cos(v)", y="(1 + 0.4*cos(u))*sin(v)", z="0.4*sin(u)",
                        resolution=(24, 48))}          # u about the tube: the facets' winding turned inwards
HEIGHTS = {"planar": ("0.1*u + 0.05*v", lambda u, v: 0.1 * u + 0.05 * v),
           "twisted": ("0.3*u*v", lambda u, v: 0.3 * u * v)}
SPHERE = {"outward": dict(x="cos(u)*cos(v)", y="sin(u)*cos(v)", z="sin(v)"),
          "inward": dict(x="cos(u)*cos(v)", y="-sin(u)*cos(v)", z="sin(v)")}


def strip_point(u, v):
    """The Moebius strip at ``(u, v)``, before its rotation."""
    u, v = np.broadcast_arrays(np.asarray(u, float), np.asarray(v, float))
    return np.stack([(1 + v / 2 * np.cos(u / 2)) * np.cos(u), (1 + v / 2 * np.cos(u / 2)) * np.sin(u),
                     v / 2 * np.sin(u / 2)], axis=-1)


def torus_point(u, v):
    """The torus R = 1, r = 0.4 at angle ``u`` about its axis and ``v`` about its tube."""
    u, v = np.broadcast_arrays(np.asarray(u, float), np.asarray(v, float))
    return np.stack([(1 + 0.4 * np.cos(v)) * np.cos(u), (1 + 0.4 * np.cos(v)) * np.sin(u), 0.4 * np.sin(v)], axis=-1)


def sphere_point(u, v):
    u, v = np.broadcast_arrays(np.asarray(u, float), np.asarray(v, float))
    return np.stack([np.cos(u) * np.cos(v), np.sin(u) * np.cos(v), np.sin(v)], axis=-1)


def rulings(u, turn):
    """``C(u), D(u)`` of the strip ``C + v D``, rotated by ``turn``."""
    c = strip_point(u, 0.0)
    return c @ turn.T, (strip_point(u, 1.0) - c) @ turn.T


def strip_reach(points, turn, eye):
    """How far the ray from each point towards the eye runs to its farthest meeting
    with the strip (``-inf``: none): ruling ``u`` is met where
    ``(C - P) . (D x e) = 0``, at ``v`` and ``s`` from ``C + v D = P + s e``."""
    grid = np.linspace(0.0, 2 * np.pi, 8001)
    c, d = rulings(grid, turn)
    w = np.cross(d, eye)
    value = np.einsum("ij,ij->i", c, w)[None, :] - points @ w.T
    k, j = np.nonzero(np.sign(value[:, 1:]) != np.sign(value[:, :-1]))
    low, high, at = grid[j], grid[j + 1], points[k]

    def det(u):
        c, d = rulings(u, turn)
        return np.einsum("ij,ij->i", c - at, np.cross(d, eye))

    sign = np.sign(det(low))
    for _ in range(45):
        middle = 0.5 * (low + high)
        same = np.sign(det(middle)) == sign
        low, high = np.where(same, middle, low), np.where(same, high, middle)
    c, d = rulings(0.5 * (low + high), turn)
    system = np.stack([d, -np.broadcast_to(eye, d.shape)], axis=-1)      # (v, s) by least squares
    v, s = np.einsum("nij,nj->ni", np.linalg.pinv(system), at - c).T
    reach = np.full(len(points), -np.inf)
    meet = np.abs(v) <= HALF
    np.maximum.at(reach, k[meet], s[meet])
    return reach


def torus_reach(points, turn, eye):
    """The farthest real root of the torus's quartic along ``P + s e`` (local frame), ``-inf`` if none."""
    p, e = points @ turn, eye @ turn
    big, small = 1.0, 0.4
    b = p @ e
    c = np.einsum("ij,ij->i", p, p) + big ** 2 - small ** 2
    flat = e[0] ** 2 + e[1] ** 2
    across = p[:, 0] * e[0] + p[:, 1] * e[1]
    level = p[:, 0] ** 2 + p[:, 1] ** 2
    a3, a2 = 4 * b, 4 * b * b + 2 * c - 4 * big ** 2 * flat
    a1, a0 = 4 * b * c - 8 * big ** 2 * across, c * c - 4 * big ** 2 * level
    companion = np.zeros((len(p), 4, 4))
    companion[:, 0] = -np.stack([a3, a2, a1, a0], axis=1)
    companion[:, [1, 2, 3], [0, 1, 2]] = 1.0
    roots = np.linalg.eigvals(companion)
    return np.where(np.abs(roots.imag) < 1e-7, roots.real, -np.inf).max(axis=1)


def sphere_reach(points, turn, eye):
    return -2.0 * (points @ eye)                   # the unit sphere's second root along P + s e


def normals(point, u, v, turn):
    h = 1e-6
    du = point(u + h, v) - point(u - h, v)
    dv = point(u, v + h) - point(u, v - h)
    n = np.cross(du, dv) @ turn.T
    return n / np.linalg.norm(n, axis=-1, keepdims=True)


def frame_of(shape, size=(200, 150), **camera):
    return sf.prepare(sf.Scene([shape], canvas=sf.Canvas(width=size[0], height=size[1]),
                               **({"camera": sf.Camera(**camera)} if camera else {})))


def check_curve(shape, point, reach_of, u, v, frame):
    """The runs of the curve ``point(u, v)`` drawn on ``shape`` agree with the ray
    cast at every judged sample (the module docstring); ``reach_of(points, turn,
    eye)`` says how far each point's ray towards the eye meets the surface at
    most. Returns the hidden fraction of the judged samples."""
    turn = rotation(shape.rotate)
    points = point(u, v) @ turn.T
    segments = np.stack([points[:-1], points[1:]], axis=1)
    pieces = sightlines.cut(segments, 0.25, frame, smooth=True)          # a line's default snap
    got = ~pieces.seen[np.searchsorted(pieces.segment, np.arange(len(segments)))]   # at each segment's start
    start, view = points[:-1], frame.view
    reach = reach_of(start, turn, view.eye)
    expected = reach > 0.05 / view.zoom
    judged = expected == (reach > 1.5 / view.zoom)
    judged &= np.abs(normals(point, u[:-1], v[:-1], turn) @ view.eye) > 0.15
    screen = view.project(start)
    for change in np.flatnonzero(expected[1:] != expected[:-1]):
        judged &= np.linalg.norm(screen - 0.5 * (screen[change] + screen[change + 1]), axis=1) > 1.5
    assert judged.mean() > 0.6
    wrong = np.flatnonzero(judged & (got != expected))
    assert len(wrong) == 0, (f"{len(wrong)} of {judged.sum()} samples disagree with the ray cast, first at "
                             f"u = {u[wrong[0]]:.3f}, v = {v[wrong[0]]:.3f} "
                             f"(drawn {'hidden' if got[wrong[0]] else 'seen'})")
    return float(expected[judged].mean())


# --- curves on the surfaces ---------------------------------------------------

@pytest.mark.parametrize("alpha", [45, -45], ids=["from its front", "from behind"])
@pytest.mark.parametrize("height, across, behind_px, seen", [
    ("planar", 0.3, 0.15, True),              # planar cells (whole quads to the cut), within snap: on it
    ("planar", 0.3, 2.0, False),              # ... beyond snap: covered
    ("twisted", 0.5, 0.15, True),             # twisted cells (two triangles each), along their edges v = 0.5
], ids=["planar, on", "planar, covered", "twisted, on"])
def test_a_line_behind_a_two_sided_surface_is_on_it_within_snap_from_either_side(height, across, behind_px, seen,
                                                                                alpha):
    # A two-sided surface seen from behind has its facets turned towards the
    # eye against their winding: the line must be judged as from the front.
    formula, surface = HEIGHTS[height]
    grid = sf.parametric(x="u", y="v", z=formula, u=(-1, 1), v=(-1, 1), resolution=(4, 4))
    frame = frame_of(grid, (200, 200), alpha=alpha)
    t = np.linspace(-0.9, 0.9, 61)
    on = np.column_stack([t, np.full_like(t, across), surface(t, across)])      # (z is linear along it)
    points = on - frame.view.eye * behind_px / frame.view.zoom         # moved away from the eye
    segments = np.stack([points[:-1], points[1:]], axis=1)
    pieces = sightlines.cut(segments, 0.25, frame, smooth=True)
    expected, _ = seen_by_brute_force(frame, points, 0.25 / frame.view.zoom)
    assert np.all(expected == seen)
    assert np.all(pieces.seen == seen) and len(pieces.seen) == len(segments)


@pytest.mark.parametrize("start", [0.0, np.pi], ids=["from 0", "from pi"])
@pytest.mark.parametrize("camera", [{}, {"alpha": 20, "azimuth": 100}], ids=["gallery view", "low view"])
def test_curves_on_a_moebius_strip_are_hidden_where_the_strip_covers_them_wherever_its_seam_is(start, camera):
    strip = sf.parametric(**STRIP, u=(start, start + 2 * np.pi), rotate=TILT)
    frame = frame_of(strip, **camera)
    u = np.linspace(0.0, 2 * np.pi, 721)
    fractions = [check_curve(strip, strip_point, strip_reach, u, v, frame)
                 for v in (0.0 * u, 0.5 * np.cos(u / 2))]       # the centre line; a curve meeting itself reversed
    if camera:
        assert all(0.2 < f < 0.8 for f in fractions)            # the strip hides much of itself there


@pytest.mark.parametrize("wound", ["outward", "inward"])
def test_curves_on_a_torus_wound_either_way_are_hidden_where_it_covers_them(wound):
    torus = sf.parametric(**TORUS[wound], rotate=(0, 0, 200))        # the seam u = 0 turned towards the eye
    frame = frame_of(torus)
    s = np.linspace(0.0, 2 * np.pi, 721)
    for about_axis, about_tube in ((s, np.pi + 0 * s),      # the inner equator: the surface lies behind its chords
                                   (0 * s, s),              # round the tube along a seam
                                   (2 * s, 3 * s)):         # a (2, 3) knot across both seams
        check_curve(torus, torus_point, torus_reach, about_axis, about_tube, frame)


@pytest.mark.parametrize("wound", ["outward", "inward"])
def test_curves_on_a_sphere_across_its_seam_are_hidden_on_its_far_side(wound):
    sphere = sf.parametric(**SPHERE[wound], u=(0, "2*pi"), v=("-pi/2", "pi/2"), resolution=(36, 18),
                           rotate=(0, 0, 225))                # the seam u = 0 turned towards the eye
    frame = frame_of(sphere)
    s = np.linspace(0.0, 2 * np.pi, 721)
    for longitude, latitude in ((s, np.radians(20) + 0 * s), (0 * s, s - np.pi / 2)):   # a parallel; the seam
        fraction = check_curve(sphere, sphere_point, sphere_reach, longitude, latitude, frame)
        assert 0.2 < fraction < 0.8


# --- outlines -----------------------------------------------------------------

def strip_outline(turn, eye, count=4000):
    """Points of the strip's true outline: its fold (``n . e = 0``, linear in ``v``
    along each ruling: ``n = (C' + v D') x D``) within the strip, and its border ``v = +-HALF``."""
    u = np.linspace(0.0, 2 * np.pi, count)
    h = 1e-6
    c, d = rulings(u, turn)
    (c_ahead, d_ahead), (c_back, d_back) = rulings(u + h, turn), rulings(u - h, turn)
    dc, dd = (c_ahead - c_back) / (2 * h), (d_ahead - d_back) / (2 * h)
    v = -(np.cross(dc, d) @ eye) / (np.cross(dd, d) @ eye)
    inside = np.abs(v) <= HALF
    return np.concatenate([c[inside] + v[inside, None] * d[inside], c + HALF * d, c - HALF * d])


def torus_outline(turn, eye, count=4000):
    """The torus's contour: about the tube, ``n . e = 0`` twice for each ``u``."""
    u = np.linspace(0.0, 2 * np.pi, count)
    e = eye @ turn
    root = np.arctan2(-(np.cos(u) * e[0] + np.sin(u) * e[1]), e[2])    # cos v (cos u e_x + sin u e_y) + sin v e_z = 0
    return np.concatenate([torus_point(u, root), torus_point(u, root + np.pi)]) @ turn.T


def sphere_outline(turn, eye, count=4000):
    a = np.cross(eye, [0.3, 0.5, 0.8])
    a /= np.linalg.norm(a)
    t = np.linspace(0.0, 2 * np.pi, count)[:, None]
    return np.cos(t) * a + np.sin(t) * np.cross(eye, a)


def outline_edges(shape, mode="outline", size=(160, 120)):
    frame = frame_of(dataclasses.replace(shape, edges=mode), size)
    return frame, edge_strokes(frame, 0, "#000000").points.reshape(-1, 2, 3)


def screen_distances(frame, points, curve):
    """px from each of ``points`` to the nearest of ``curve``'s points, on screen."""
    a, b = frame.view.project(points), frame.view.project(curve)
    return np.sqrt(((a[:, None] - b[None]) ** 2).sum(axis=-1)).min(axis=1)


def check_outline(shape, true_outline, chord, mode="outline"):
    """Every drawn edge lies on the true outline and the true outline is drawn,
    within the facets' chord error (``chord``, scene units: ``radius * (1 - cos
    step)`` of the grid's coarsest curve) and 0.1 px. Returns the frame and the edges.

    (Where the true outline crosses a seam, an edge of the staircase of grid
    edges that follows it may run along the seam: that one lies on the outline.)"""
    frame, ends = outline_edges(shape, mode)
    turn = rotation(shape.rotate)
    truth = true_outline(turn, frame.view.eye)
    w = np.linspace(0.0, 1.0, 5)[None, :, None]
    along = (ends[:, :1] + w * (ends[:, 1:] - ends[:, :1])).reshape(-1, 3)
    within = chord * frame.view.zoom + 0.1
    off = screen_distances(frame, along, truth)
    assert off.max() < within, f"an edge lies {off.max():.2f} px off the true outline (chord error {within:.2f} px)"
    cover = screen_distances(frame, truth[::7], along)
    assert cover.max() < within + 0.5, f"the true outline is {cover.max():.2f} px from the nearest edge"
    return frame, ends


@pytest.mark.parametrize("start", [0.0, np.pi], ids=["from 0", "from pi"])
def test_a_moebius_strip_outline_is_its_border_and_folds_not_its_seam(start):
    strip = sf.parametric(**STRIP, u=(start, start + 2 * np.pi), rotate=TILT)
    frame, ends = check_outline(strip, strip_outline, (1 + HALF / 2) * (1 - np.cos(2 * np.pi / 72)))
    turn = rotation(TILT)
    seam = strip_point(start, np.linspace(-HALF, HALF, 7)) @ turn.T      # the welded row: u = start (+ 2 pi)
    if screen_distances(frame, seam[1:-1], strip_outline(turn, frame.view.eye)).min() > 2.0:   # no fold near it
        on_seam = np.linalg.norm(ends[:, :, None] - seam[None, None], axis=-1).min(axis=2) < 1e-9
        assert not np.all(on_seam, axis=1).any(), "an edge along the seam"
    else:
        assert start != 0.0                      # (from 0, in this view, the seam is far from every fold)


def test_a_moebius_strip_has_no_crease_at_its_seam():
    strip = sf.parametric(**STRIP, rotate=TILT)
    frame, ends = outline_edges(strip, "creases")
    u = np.linspace(0, 2 * np.pi, 4000)
    border = np.concatenate([strip_point(u, HALF), strip_point(u, -HALF)]) @ rotation(TILT).T
    assert len(ends)
    assert screen_distances(frame, ends.reshape(-1, 3), border).max() < 0.1     # a smooth strip: its border only


@pytest.mark.parametrize("wound", ["outward", "inward"])
def test_a_torus_and_a_sphere_outline_is_their_contour_not_their_seams(wound):
    torus = sf.parametric(**TORUS[wound], rotate=(0, 0, 200))
    check_outline(torus, torus_outline, 0.4 * (1 - np.cos(2 * np.pi / 24)))       # its seams in view
    sphere = sf.parametric(**SPHERE[wound], u=(0, "2*pi"), v=("-pi/2", "pi/2"), resolution=(36, 18),
                           rotate=(0, 0, 225))
    check_outline(sphere, sphere_outline, 1 - np.cos(np.pi / 18))


def test_no_outline_is_drawn_across_the_moebius_seam_in_the_raster():
    strip = sf.parametric(**STRIP, rotate=TILT, edges="outline", edges_hidden="show", edges_width=1.5)
    canvas = sf.Canvas(width=160, height=120, background="#ffffff")
    drawn, bare = (rasterize(sf.render(sf.Scene([shape], canvas=canvas)))[..., :3].astype(int)
                   for shape in (strip, dataclasses.replace(strip, edges="none")))
    inked = np.abs(drawn - bare).max(axis=-1) > 40
    frame = frame_of(strip, (160, 120))
    turn = rotation(TILT)
    seam = strip_point(0.0, np.linspace(-HALF, HALF, 400)) @ turn.T
    far = screen_distances(frame, seam, strip_outline(turn, frame.view.eye)) > 3.0    # from any true outline
    pixels = np.unique(np.floor(frame.view.project(seam[far])).astype(int), axis=0)
    assert len(pixels) > 10
    assert not inked[pixels[:, 1], pixels[:, 0]].any(), \
        f"{inked[pixels[:, 1], pixels[:, 0]].sum()} of {len(pixels)} pixels along the seam are inked"
    # The probe sees a line where there is one: along the border.
    border = np.unique(np.floor(frame.view.project(strip_point(np.linspace(0.5, 1.5, 60), HALF) @ turn.T)).astype(int),
                       axis=0)
    assert inked[border[:, 1], border[:, 0]].mean() > 0.5
