"""Lines, labels and axes on hard inputs: a perspective camera, text in real
viewers, two figures in one page, and crowded axes boxes (issue 12).

Independent answers:

- perspective visibility: rays from the eye point (``target + distance * e``,
  the issue 14 formula) to sampled points of each line, tested against every
  world facet by brute force (:func:`seen_by_rays`): it never uses the
  renderer's warp, its clipping or :mod:`svgfacets.sightlines`;
- perspective positions: ``origin + zoom * D / (D - d) * (r, -u)`` written
  out here (``formula``) from the README's eye, right and up vectors;
- text: the same SVG rasterised by cairosvg, by headless Chromium and
  through PDF (cairosvg's ``svg2pdf``, then poppler's ``pdftoppm``), each
  label's ink box compared; text extents for the crowding check from the
  font's own glyph boxes (PIL's FreeType), not from svgfacets' estimate.
"""

from __future__ import annotations

import functools
import html
import os
import re
import shutil
import subprocess

import numpy as np
import pytest

import svgfacets
from svgfacets import Camera, Canvas, Scene, strokes
from svgfacets.elements import Axes, line
from helpers import eye_basis, parse_path, plain_ids
from test_browser import BROWSER, document


def formula(points, camera=None):
    """The issue's perspective, from the camera's numbers only: ``origin + zoom * D / (D - d) * (r, -u)``."""
    camera = camera or CAMERA
    eye, right, up = eye_basis(camera["alpha"], camera["azimuth"])
    rel = np.asarray(points, float) - np.asarray(camera["target"], float)
    d, r, u = rel @ eye, rel @ right, rel @ up
    k = camera["zoom"] * camera["distance"] / (camera["distance"] - d)
    return np.stack([camera["origin"][0] + k * r, camera["origin"][1] - k * u], axis=-1)


CAMERA = dict(alpha=30.0, azimuth=200.0, target=(0.0, 0.0, 0.0), distance=3.2, zoom=45.0, origin=(100.0, 100.0))


def perspective(**changes):
    return Camera(projection="perspective", **{**CAMERA, **changes})


def eye_point(camera=None):
    camera = camera or CAMERA
    eye, _, _ = eye_basis(camera["alpha"], camera["azimuth"])
    return np.asarray(camera["target"], float) + camera["distance"] * eye


def seen_by_rays(frame, points, origin, margin_px=0.5):
    """Whether each world point is seen from ``origin`` (an eye point), by every world facet.

    A point ``P`` is hidden when the segment from ``origin`` to ``P`` meets
    a facet (fan triangles of ``frame.world``, front and back faces alike)
    short of ``P``. Unsure: where moving every meeting by ``margin_px`` (at
    the meeting's distance from the eye: along the ray, and across the
    triangle's edges) would change the answer.
    Returns ``(seen, unsure)``.
    """
    corners = frame.world.corners
    k = corners.shape[1]
    tri = np.concatenate([corners[:, [0, j, j + 1]] for j in range(1, k - 1)])
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    n = np.cross(b - a, c - a)
    area = np.linalg.norm(n, axis=1)
    keep = area > 1e-12
    a, b, c, n = a[keep], b[keep], c[keep], n[keep] / area[keep, None]
    E = np.asarray(origin, float)
    seen = np.ones(len(points), bool)
    unsure = np.zeros(len(points), bool)
    edges = [(a, b), (b, c), (c, a)]
    for chunk in np.array_split(np.arange(len(points)), max(1, len(points) * len(a) // 1_000_000)):
        ray = points[chunk] - E                                          # (m, 3)
        length = np.linalg.norm(ray, axis=1)
        denominator = ray @ n.T                                          # (m, T)
        with np.errstate(divide="ignore", invalid="ignore"):
            s = ((a - E) * n).sum(axis=1)[None] / denominator
        s = np.where(np.abs(denominator) > 1e-15, s, np.inf)
        hit = E + s[..., None] * ray[:, None]                            # (m, T, 3)
        # Distance from the hit to each edge line, inwards, in the triangle's plane.
        inside_distance = np.full(s.shape, np.inf)
        for p, q in edges:
            along = q - p
            inward = np.cross(n, along)
            inward /= np.linalg.norm(inward, axis=1, keepdims=True)
            third = a + b + c - p - q
            sign = np.sign(((third - p) * inward).sum(axis=1))
            inside_distance = np.minimum(inside_distance, sign * ((hit - p) * inward).sum(axis=2))
        short = (1.0 - s) * length[:, None]                              # world distance from the hit to P
        scale = frame.view.zoom * CAMERA["distance"] / np.maximum(s * length[:, None], 1e-12)
        ahead = (s > 0) & np.isfinite(s)
        margin = margin_px / scale
        # Hidden for sure: well inside a facet well short of P; maybe: with the margins the other way.
        surely = np.any(ahead & (inside_distance >= margin) & (short > margin), axis=1)
        maybe = np.any(ahead & (inside_distance >= -margin) & (short > -margin), axis=1)
        seen[chunk] = ~surely
        unsure[chunk] = surely != maybe
    return seen, unsure


def polylines(d, units):
    """Screen polylines (px) of an open path's data."""
    return [loop / units for loop in parse_path(d)]


def distance_to(points, lines):
    """Screen distance from each point ``(m, 2)`` to the nearest of ``lines`` (polylines), inf without any."""
    best = np.full(len(points), np.inf)
    for poly in lines:
        if len(poly) < 2:
            continue
        p0, p1 = poly[:-1], poly[1:]
        step = p1 - p0
        rel = points[:, None] - p0[None]
        t = np.clip((rel * step).sum(-1) / np.maximum((step * step).sum(-1), 1e-300), 0, 1)
        gap = np.linalg.norm(rel - t[..., None] * step, axis=-1)
        best = np.minimum(best, gap.min(axis=1))
    return best


def line_marks(overlay, count):
    """Per line (coloured ``colour_of(i)``): its seen and hidden path data ('' when none)."""
    found = [["", ""] for _ in range(count)]
    for mark in overlay.marks:
        if mark.width is not None:
            found[int(mark.color[1:], 16)][mark.dash is not None] += mark.d
    return found


def colour_of(number):
    return f"#{number:06x}"


# --------------------------------------------------------------------------
# 1. Lines in perspective


def close_scene(segments):
    shapes = [svgfacets.torus(steps=[32, 16]), svgfacets.box(center=(0.3, 1.2, 0.2), size=(0.6, 0.6, 1.4))]
    marks = [line(s, color=colour_of(i), width=1, hidden="dashed") for i, s in enumerate(segments)]
    return Scene(shapes + marks, camera=perspective(), canvas=Canvas(width=200, height=200))


def random_segments(count, seed):
    rng = np.random.default_rng(seed)
    return rng.uniform([-1.8, -1.5, -0.8], [1.8, 2.0, 0.9], size=(count, 2, 3))


def test_perspective_lines_are_hidden_as_rays_from_the_eye_say():
    """Every line drawn as seen (solid) or hidden (dashed) where rays from the
    eye to its points meet no facet or some facet, on the drawn paths."""
    segments = np.concatenate([[[[0, 0, -1.5], [0, 0, 1.5]], [[-2.2, 0, 0], [2.2, 0, 0]]], random_segments(30, 3)])
    scene = close_scene(segments)
    frame = svgfacets.prepare(scene)
    overlay = strokes.overlay(frame)
    samples = 41
    t = np.linspace(0, 1, samples)
    points = segments[:, :1] + t[None, :, None] * (segments[:, 1:] - segments[:, :1])      # (S, samples, 3)
    flat = points.reshape(-1, 3)
    expected, unsure = seen_by_rays(frame, flat, eye_point())
    expected, unsure = expected.reshape(len(segments), samples), unsure.reshape(len(segments), samples)
    # The parallel projection's answer differs somewhere: the test tells them apart.
    far = eye_point() + 1e6 * (eye_point() - np.asarray(CAMERA["target"]))
    assert (seen_by_rays(frame, flat, far)[0].reshape(expected.shape) != expected).sum() > 20
    where = formula(flat).reshape(len(segments), samples, 2)
    judged_seen = judged_hidden = 0
    for number, (seen_mark, hidden_mark) in enumerate(line_marks(overlay, len(segments))):
        seen_lines = polylines(seen_mark, frame.units)
        hidden_lines = polylines(hidden_mark, frame.units)
        to_seen = distance_to(where[number], seen_lines)
        to_hidden = distance_to(where[number], hidden_lines)
        # Every sample lies on the line's drawn image (rounded to 0.1 px).
        assert np.all(np.minimum(to_seen, to_hidden) < 0.1), number
        # Leave out the unsure samples and the two either side of a change of the oracle's answer.
        change = np.zeros(samples, bool)
        flips = np.flatnonzero(expected[number, 1:] != expected[number, :-1])
        change[flips] = change[flips + 1] = True
        judged = ~unsure[number] & ~change
        judged_seen += (judged & expected[number]).sum()
        judged_hidden += (judged & ~expected[number]).sum()
        drawn_seen = to_seen < 0.1
        drawn_hidden = to_hidden < 0.1
        wrong = judged & ((expected[number] & ~drawn_seen) | (~expected[number] & ~drawn_hidden))
        assert not wrong.any(), (number, np.flatnonzero(wrong))
    # Some random segments graze the tube (unsure along much of their length).
    assert judged_seen > 0.25 * expected.size and judged_hidden > 0.25 * expected.size


def test_perspective_line_ends_land_where_the_formula_says():
    segments = np.array([[[-1.0, 2.0, 1.5], [1.5, 2.2, 1.8]], [[0.5, -1.0, 1.2], [-0.7, 0.3, 2.0]]])
    scene = Scene([svgfacets.sphere(radius=0.3, meridians=8, parallels=4)]
                  + [line(s, width=1, hidden="show") for s in segments],
                  camera=perspective(), canvas=Canvas(width=200, height=200))
    frame = svgfacets.prepare(scene)
    marks = [m for m in strokes.overlay(frame).marks if m.width is not None]
    assert len(marks) == 2
    for mark, segment in zip(marks, segments):
        (drawn,) = parse_path(mark.d)
        expected = np.rint(formula(segment) * frame.units)
        assert np.abs(drawn[[0, -1]] - expected).max() <= 1                # units of 0.1 px
        # The line is straight on screen (a line stays a line in perspective).
        middle = formula(segment.mean(axis=0))
        assert distance_to(middle[None], [drawn / frame.units])[0] < 0.1


def test_a_line_reaching_behind_the_eye_is_clipped_not_inverted():
    """A line from in front of the eye to behind it: the drawn part is the
    image of its part in front, running away from the front end's image
    towards where points near the eye land; the part behind the eye,
    which the formula would put on the other side, is not drawn."""
    eye, right, up = eye_basis(CAMERA["alpha"], CAMERA["azimuth"])
    E = eye_point()
    front = E - 2.0 * eye + 0.4 * right + 0.2 * up                    # in front of the eye
    back = E + 1.5 * eye + 0.3 * right - 0.5 * up                      # behind it
    scene = Scene([svgfacets.sphere(radius=0.3, meridians=8, parallels=4), line([front, back], hidden="show")],
                  camera=perspective(), canvas=Canvas(width=200, height=200))
    frame = svgfacets.prepare(scene)
    marks = [m for m in strokes.overlay(frame).marks if m.width is not None]
    assert len(marks) == 1
    (drawn,) = parse_path(marks[0].d)
    drawn = drawn / frame.units
    start = formula(front)
    assert np.abs(drawn[0] - start).max() < 0.1
    t = np.linspace(0, 1, 2001)
    points = front + t[:, None] * (back - front)
    ahead = (E - points) @ eye                                          # > 0: in front of the eye
    assert ahead[0] > 0 > ahead[-1]
    image = formula(points)
    on = distance_to(image, [drawn])
    # In front (and off the near plane, a hundredth of the distance): on the drawn line.
    assert np.all(on[ahead > 0.02 * CAMERA["distance"]] < 0.1)
    # Behind the eye the formula inverts: those images are not drawn.
    behind = ahead < -0.05
    assert behind.sum() > 100 and np.all(on[behind] > 5)
    # The drawn line runs from the front end's image away from the inverted images.
    direction = drawn[-1] - drawn[0]
    assert np.all((image[behind] - start) @ direction < 0)
    assert np.linalg.norm(direction) > 1000                               # out to the near plane's huge scale


def test_a_line_wholly_behind_the_eye_and_a_label_there_are_not_drawn():
    eye, right, _ = eye_basis(CAMERA["alpha"], CAMERA["azimuth"])
    E = eye_point()
    scene = Scene([svgfacets.sphere(radius=0.3, meridians=8, parallels=4),
                   line([E + 0.5 * eye, E + 1.0 * eye + right], width=2),
                   svgfacets.label("behind", E + eye, always=True), svgfacets.point(E + eye, label="P"),
                   svgfacets.label("front", (0, 0, 0.6), always=True)],
                  camera=perspective(), canvas=Canvas(width=200, height=200))
    overlay = strokes.overlay(svgfacets.prepare(scene))
    assert not [m for m in overlay.marks if m.width is not None]
    assert [c.text for c in overlay.captions] == ["front"]


def test_a_polyline_partly_behind_the_eye_keeps_its_front_and_no_head_at_the_cut():
    """Segments wholly behind the eye are dropped from the polyline (this
    raised an IndexError); its arrow heads stay on its ends in front: none
    is drawn where the near plane cuts it."""
    eye, right, up = eye_basis(CAMERA["alpha"], CAMERA["azimuth"])
    E = eye_point()
    points = np.array([E - 2.5 * eye + 0.3 * right, E - 2.0 * eye + 0.4 * right + 0.2 * up,
                       E + 1.5 * eye + 0.3 * right - 0.5 * up, E + 2.0 * eye - right])
    scene = Scene([svgfacets.sphere(radius=0.3, meridians=8, parallels=4), line(points, arrow="both", hidden="show")],
                  camera=perspective(), canvas=Canvas(width=200, height=200))
    marks = strokes.overlay(svgfacets.prepare(scene)).marks
    stroked = [m for m in marks if m.width is not None]
    heads = [parse_path(m.d)[0] / 10 for m in marks if m.width is None]
    assert len(stroked) == 1
    (drawn,) = parse_path(stroked[0].d)
    start = formula(points[0])
    assert np.abs(drawn[0] / 10 - start).max() < 0.1 and np.abs(drawn[1] / 10 - formula(points[1])).max() < 0.1
    # One head, at the start (its tip on the start's image); none at the cut, out at the near plane's scale.
    assert len(heads) == 1 and np.abs(heads[0][0] - start).max() < 0.1


def test_axes_in_perspective_land_where_the_formula_says():
    camera = dict(CAMERA, azimuth=40.0)
    arrows = Scene([svgfacets.torus(steps=[24, 12]), Axes(style="arrows", length=1.8, hidden="show")],
                   camera=Camera(projection="perspective", **camera), canvas=Canvas(width=200, height=200))
    frame = svgfacets.prepare(arrows)
    overlay = strokes.overlay(frame)
    # Seen and hidden runs alike (hidden = "show"): every point drawn lies on
    # one axis's image, and each axis's image runs from the origin's to the tip's.
    drawn = np.concatenate([loop for m in overlay.marks if m.width is not None for loop in parse_path(m.d)])
    origin = formula(np.zeros(3), camera)
    tips = formula(1.8 * np.eye(3), camera)
    images = [np.stack([origin, tip]) for tip in tips]
    assert distance_to(drawn / frame.units, images).max() < 0.1
    for tip in tips:
        for end in (origin, tip):
            assert np.abs(drawn - np.rint(end * frame.units)).max(axis=1).min() <= 1
    # The letters stand beyond the tips (seen from the eye), along the axes' images.
    assert seen_by_rays(frame, 1.8 * np.eye(3), eye_point(camera))[0].all()
    assert [c.text for c in overlay.captions] == ["x", "y", "z"]
    for caption, tip in zip(overlay.captions, tips):
        along = tip - origin
        letter = np.array([caption.x, caption.y]) / frame.units
        assert (letter - origin) @ along > along @ along
    # The box: its 12 edges between the formula's images of its 8 corners.
    span = ((-1.0, 1.0), (-1.2, 1.4), (-0.4, 0.6))
    box = Scene([svgfacets.sphere(radius=0.4, meridians=12, parallels=6), Axes(style="box", range=span, hidden="show")],
                camera=perspective(), canvas=Canvas(width=200, height=200))
    frame = svgfacets.prepare(box)
    overlay = strokes.overlay(frame)
    loops = [loop / frame.units for m in overlay.marks if m.width is not None for loop in parse_path(m.d)]
    corners = np.array([[x, y, z] for x in span[0] for y in span[1] for z in span[2]])
    images = formula(corners)
    edges = [images[[i, j]] for i in range(8) for j in range(i + 1, 8) if bin(i ^ j).count("1") == 1]
    assert len(edges) == 12
    drawn = np.concatenate(loops)
    # Every corner's image is drawn, and every run lies along an edge's image or is a tick starting on one.
    assert np.abs(drawn[:, None] - images[None]).max(axis=2).min(axis=0).max() <= 0.1
    along = [distance_to(loop, edges).max() < 0.1 for loop in loops]
    ticks = [loop for loop, on in zip(loops, along) if not on]
    assert len(ticks) >= 9
    assert distance_to(np.array([t[0] for t in ticks]), edges).max() < 0.1
    assert all(len(t) == 2 and np.linalg.norm(t[1] - t[0]) > 1 for t in ticks)


@pytest.mark.parametrize("alpha, azimuth, distance", [(30, 200, 3.2), (-20, 60, 2.2)])
def test_curves_on_a_sphere_end_at_the_perspective_silhouette(alpha, azimuth, distance):
    """Seen from the eye point E, a point P of the unit sphere is on its
    outline where (P - E) . P = 0: on a parallel at latitude b, where
    cos b (Ex cos t + Ey sin t) + Ez sin b = 1. The visible arc of each
    parallel ends within 1 px of those two points (smaller than the half
    a parallel camera sees)."""
    camera = dict(CAMERA, alpha=alpha, azimuth=azimuth, distance=distance, zoom=40.0)
    rings = []
    for latitude in (0.0, 25.0, -30.0):
        b = np.radians(latitude)
        t = np.radians(azimuth) + np.linspace(np.pi, 3 * np.pi, 401)      # from the far side: one arc seen
        rings.append(np.column_stack([np.cos(b) * np.cos(t), np.cos(b) * np.sin(t), np.full_like(t, np.sin(b))]))
    scene = Scene([svgfacets.sphere()] + [line(r, color=colour_of(i)) for i, r in enumerate(rings)],
                  camera=Camera(projection="perspective", **camera), canvas=Canvas(width=200, height=200))
    frame = svgfacets.prepare(scene)
    marks = line_marks(strokes.overlay(frame), len(rings))
    E = eye_point(camera)
    h, phase = np.hypot(E[0], E[1]), np.arctan2(E[1], E[0])
    for latitude, (seen, _) in zip((0.0, 25.0, -30.0), marks):
        b = np.radians(latitude)
        c = (1 - E[2] * np.sin(b)) / (np.cos(b) * h)
        assert abs(c) < 1
        ends = phase + np.array([np.arccos(c), -np.arccos(c)])
        true = formula(np.column_stack([np.cos(b) * np.cos(ends), np.cos(b) * np.sin(ends), np.full(2, np.sin(b))]),
                       camera)
        (arc,) = polylines(seen, frame.units)                  # one arc: no flicker
        found = arc[[0, -1]]
        gap = np.linalg.norm(found[:, None] - true[None], axis=2)
        assert min(gap[0, 0] + gap[1, 1], gap[0, 1] + gap[1, 0]) < 2.0, gap
        assert gap.min(axis=1).max() < 1.0, gap
        # A parallel camera's outline (P . e = 0) lies well away: the check tells them apart.
        e = (E - np.asarray(camera["target"])) / camera["distance"]
        flat = phase + np.arccos(-e[2] * np.sin(b) / (np.cos(b) * np.hypot(e[0], e[1]))) * np.array([1, -1])
        parallel = formula(np.column_stack([np.cos(b) * np.cos(flat), np.cos(b) * np.sin(flat), np.full(2, np.sin(b))]),
                           camera)
        assert np.linalg.norm(found[:, None] - parallel[None], axis=2).min() > 3
        # The arc seen is the one facing the eye: its middle's (P - E) . P < 0.
        middle = np.array([np.cos(b) * np.cos(phase), np.cos(b) * np.sin(phase), np.sin(b)])
        assert distance_to(formula(middle, camera)[None], [arc])[0] < 0.1 and (middle - E) @ middle < 0


def test_box_edges_in_perspective_are_seen_where_a_face_faces_the_eye_point():
    """A hidden-line box close up: an edge is seen when one of its two faces
    faces the eye point, N . (E - p) > 0 (in perspective, not N . e: the
    box is chosen so that the two differ on a face)."""
    camera = dict(CAMERA, alpha=20.0, azimuth=30.0, distance=2.5, zoom=40.0, target=(0.0, 0.0, 0.0))
    E = eye_point(camera)
    size = np.array([1.0, 3.0, 1.0])
    box = svgfacets.box(size=tuple(size), edges="creases", edges_hidden="dashed")
    scene = Scene([box], camera=Camera(projection="perspective", **camera), canvas=Canvas(width=200, height=200))
    frame = svgfacets.prepare(scene)
    d = {True: "", False: ""}
    for mark in strokes.overlay(frame).marks:
        d[mark.dash is None] += mark.d
    seen_lines, hidden_lines = polylines(d[True], frame.units), polylines(d[False], frame.units)
    half = size / 2
    faces = [(axis, sign) for axis in range(3) for sign in (-1, 1)]
    facing = {f: (E[f[0]] - f[1] * half[f[0]]) * f[1] > 0 for f in faces}
    e = (E - np.asarray(camera["target"])) / camera["distance"]
    assert any(facing[f] != (e[f[0]] * f[1] > 0) for f in faces)
    corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * half
    count = 0
    for i in range(8):
        for j in range(i + 1, 8):
            differ = np.flatnonzero(corners[i] != corners[j])
            if len(differ) != 1:
                continue
            count += 1
            others = [k for k in range(3) if k != differ[0]]
            seen = any(facing[(k, int(np.sign(corners[i][k])))] for k in others)
            middle = formula(np.linspace(corners[i], corners[j], 7)[1:-1], camera)
            on = distance_to(middle, seen_lines if seen else hidden_lines)
            assert np.all(on < 0.1), (i, j, seen)
    assert count == 12


# --------------------------------------------------------------------------
# 4. An axes box's text does not crowd


FONT_FILE = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"


@functools.cache
def dejavu(size):
    from PIL import ImageFont

    return ImageFont.truetype(FONT_FILE, size=size)


def ink_boxes(captions, units):
    """Each caption's ink box (x0, y0, x1, y1) px, from DejaVu Sans' own glyphs (FreeType, through PIL)."""
    boxes = []
    for c in captions:
        font = dejavu(c.size)
        left, top, right, bottom = font.getbbox(c.text, anchor={"start": "ls", "middle": "ms", "end": "rs"}[c.anchor])
        x, y = c.x / units, c.y / units
        boxes.append((x + left, y + top, x + right, y + bottom))
    return np.array(boxes)


def overlapping(boxes):
    a, b = boxes[:, None], boxes[None]
    hit = (a[..., 0] < b[..., 2]) & (b[..., 0] < a[..., 2]) & (a[..., 1] < b[..., 3]) & (b[..., 1] < a[..., 3])
    return np.argwhere(np.triu(hit, 1))


@pytest.mark.skipif(not os.path.exists(FONT_FILE), reason="DejaVu Sans is not installed")
@pytest.mark.parametrize("projection", ["parallel", "perspective"])
def test_axes_box_text_never_overlaps_and_stays_on_the_canvas(projection):
    """The ripple's box (gallery 24) on small canvases, and a long flat box
    with dense ticks, from views all round: no two texts' ink boxes meet
    (with the text placed in 3D, as before, every one of these 48 views had
    two that did), every text is on the canvas, and each axis keeps its title."""
    ripple = svgfacets.surface(z="exp(-x*x - y*y) * cos(0.5*(x*x + y*y))", x=[-2, 2], y=[-2, 2], resolution=[8, 8])
    cases = [(ripple, Axes(style="box", range=((-2, 2), (-2, 2), (-0.2, 1)), ticks=5, size=11), 200, 170),
             (svgfacets.sphere(radius=0.5, meridians=8, parallels=4),
              Axes(style="box", range=((-1, 1), (-2, 3), (0, 0.5)), ticks=12), 200, 180)]
    views = 0
    for shape, axes, width, height in cases:
        for alpha in (50, 15, 80, -35):
            for azimuth in (0, 135, 290):
                scene = Scene([shape, axes], camera=Camera(projection=projection, alpha=alpha, azimuth=azimuth),
                              canvas=Canvas(width=width, height=height))
                frame = svgfacets.prepare(scene)
                captions = strokes.overlay(frame).captions
                boxes = ink_boxes(captions, frame.units)
                assert len(overlapping(boxes)) == 0, (alpha, azimuth, [(captions[i].text, captions[j].text)
                                                                       for i, j in overlapping(boxes)])
                assert boxes[:, :2].min() >= 0 and np.all(boxes[:, 2:] <= (width, height)), (alpha, azimuth)
                texts = [c.text for c in captions]
                assert all(texts.count(t) == 1 for t in "xyz"), texts
                views += 1
    assert views == 24


# --------------------------------------------------------------------------
# 2 and 3. Text in a browser and through PDF; two figures with lines in one page

W, H = 200, 180
WHITE = "#ffffff"


def text_scene(font=None):
    """Labels with markup characters, an axes box (minus signs U+2212), a labelled point."""
    extra = {} if font is None else {"font": font}
    return Scene([svgfacets.sphere(radius=0.6, meridians=16, parallels=8),
                  Axes(style="box", range=((-1, 1), (-1, 1), (-1, 1)), ticks=3, color="#000000", size=11, **extra),
                  svgfacets.point((0, 0, 0.6), label='P&Q <"1">', color="#000000"),
                  svgfacets.label("a < b & 'c'", (-1, 1, 1), always=True, size=12, color="#000000",
                                  offset=(-30, -16), **extra)],
                 canvas=Canvas(width=W, height=H, background=WHITE), camera=Camera(alpha=30, azimuth=235))


def without_text(svg):
    return re.sub(r"<text[^>]*>.*?</text>", "", svg)


def lines_figures():
    """Two different figures with lines, markers, arrow heads, dashes and labels."""
    first = Scene([svgfacets.sphere(meridians=24, parallels=12),
                   svgfacets.curve("cos(t)", "sin(t)", "0", t=(0, 6.2832), samples=120, color="#ffd080",
                                   hidden="dashed", width=2),
                   line([[0, 0, 0.8], [0, 0, 1.6]], arrow="end", width=2, color="#00a000"),
                   svgfacets.point((0, 0, 1), label="N", marker="square"),
                   svgfacets.point((1, 0, 0), marker="cross", size=8), svgfacets.point((0, -1, 0), label="S&W")],
                  canvas=Canvas(width=W, height=H), camera=Camera(alpha=30, azimuth=235))
    second = Scene([svgfacets.torus(steps=[32, 16], ramp="gold"),
                    Axes(style="arrows", length=1.8, hidden="dashed", width=1.5),
                    line([[-1.5, -1.5, 0.6], [1.5, 1.5, 0.6]], arrow="both", color="#0000ff", hidden="faint"),
                    svgfacets.point((1, 0, 0.4), label="on <top>", marker="circle", size=6)],
                   canvas=Canvas(width=W, height=H, background=WHITE), camera=Camera(alpha=40, azimuth=300))
    return svgfacets.render(first), svgfacets.render(second)


def pdf_raster(svg, folder, name):
    """``(h, w, 3) int``: the SVG through cairosvg's PDF, rasterised by poppler at 96 dpi (1 px a px)."""
    import cairosvg

    pdf = folder / f"{name}.pdf"
    cairosvg.svg2pdf(bytestring=svg.encode("utf-8"), write_to=str(pdf))
    subprocess.run(["pdftoppm", "-r", "96", "-png", "-singlefile", str(pdf), str(folder / name)],
                   check=True, capture_output=True, timeout=60)
    from PIL import Image

    return np.asarray(Image.open(folder / f"{name}.png").convert("RGB")).astype(np.int64)


def cairo_raster(svg):
    return svgfacets.rasterize(svg)[..., :3].astype(np.int64)


@pytest.fixture(scope="module")
def shot(tmp_path_factory):
    """One Chromium screenshot: row 0, the text figure, the same without its
    text, the text figure with a font that does not exist; row 1, the two
    lines figures alone, then both inlined in one document; row 2, both
    together with the id prefix taken out (the clash the prefix prevents)."""
    if BROWSER is None:
        pytest.skip("no chromium or chromium-browser on PATH (Debian: apt-get install chromium)")
    folder = tmp_path_factory.mktemp("lines-browser")
    svg = svgfacets.render(text_scene())
    missing = svgfacets.render(text_scene("NoSuchFontFamily"))
    first, second = lines_figures()
    rows = [[document([(svg, W)]), document([(without_text(svg), W)]), document([(missing, W)])],
            [document([(first, W)]), document([(second, W)]), document([(first, W), (second, W)])],
            [document([(plain_ids(first), W), (plain_ids(second), W)])]]
    parts = []
    for r, row in enumerate(rows):
        x = 0
        for doc in row:
            width = 2 * W if doc.count("<svg") == 2 else W
            parts.append(f'<iframe style="position:absolute;left:{x}px;top:{r * H}px;width:{width}px;height:{H}px;'
                         f'border:0" srcdoc="{html.escape(doc, quote=True)}"></iframe>')
            x += width
    page = ('<!DOCTYPE html><html><head><meta charset="utf-8"></head><body style="margin:0;background:#ffffff">'
            + "".join(parts) + "</body></html>")
    image = browser_shot(page, (4 * W, 3 * H), folder)
    cell = lambda r, c, span=1: image[r * H:(r + 1) * H, c * W:(c + span) * W]
    return dict(folder=folder, svg=svg, missing=missing, first=first, second=second,
                text=cell(0, 0), bare=cell(0, 1), missing_text=cell(0, 2),
                first_alone=cell(1, 0), second_alone=cell(1, 1), together=cell(1, 2, 2), clash=cell(2, 0, 2))


def browser_shot(page, size, folder):
    """``(h, w, 3) int``: Chromium's screenshot of ``page`` at 1 device pixel a px; skips
    where the browser takes none (one launch: no separate probe as tests/test_browser.py makes)."""
    from PIL import Image

    path, png = folder / "page.html", folder / "page.png"
    path.write_text(page, encoding="utf-8")
    command = [BROWSER, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
               "--force-device-scale-factor=1", f"--window-size={size[0]},{size[1]}",
               f"--user-data-dir={folder / 'profile'}", f"--screenshot={png}", path.as_uri()]
    try:
        result = subprocess.run(command, capture_output=True, timeout=180)
    except (OSError, subprocess.TimeoutExpired) as error:
        pytest.skip(f"{BROWSER} could not be run: {error}")
    if not png.exists():
        pytest.skip(f"{BROWSER} took no screenshot: {result.stderr.decode(errors='replace').strip()[-300:]}")
    image = np.asarray(Image.open(png).convert("RGB")).astype(np.int64)
    assert image.shape[:2] == (size[1], size[0]), image.shape
    return image


def text_windows(svg_scene):
    """Per caption: its text and a window (x0, y0, x1, y1) px around its ink box, 3 px wider each side."""
    frame = svgfacets.prepare(svg_scene)
    captions = strokes.overlay(frame).captions
    boxes = ink_boxes(captions, frame.units)
    windows = np.rint(boxes + [-3, -3, 3, 3]).astype(int)
    return [c.text for c in captions], windows


def ink_box(with_text, without, window):
    """The bounding box (x0, y0, x1, y1) of the pixels that the text changes in ``window``, and their count."""
    x0, y0, x1, y1 = window
    changed = np.abs(with_text[y0:y1, x0:x1] - without[y0:y1, x0:x1]).max(axis=-1) > 48
    ys, xs = np.nonzero(changed)
    if len(xs) == 0:
        return None, 0
    return np.array([x0 + xs.min(), y0 + ys.min(), x0 + xs.max() + 1, y0 + ys.max() + 1]), int(changed.sum())


def check_text_as_cairosvg(name, with_text, without):
    """Each text's ink box in another renderer's raster within 2 px of cairosvg's, about as much ink,
    and no ink anywhere else."""
    svg = svgfacets.render(text_scene())
    # What is written: entities for the markup characters, U+2212 for the minus.
    assert "P&amp;Q &lt;\"1\"&gt;" in svg and "a &lt; b &amp; 'c'" in svg and "\u22121" in svg
    texts, windows = text_windows(text_scene())
    assert len(texts) >= 10 and {"P&Q <\"1\">", "a < b & 'c'", "x", "y", "z", "\u22121"} <= set(texts)
    # The windows lie on the canvas and apart: each holds one text.
    assert windows[:, :2].min() >= 0 and windows[:, 2].max() <= W and windows[:, 3].max() <= H
    assert len(overlapping(windows.astype(float))) == 0
    assert with_text.shape == without.shape == (H, W, 3), name
    cairo = cairo_raster(svg), cairo_raster(without_text(svg))
    for text, window in zip(texts, windows):
        reference, count = ink_box(*cairo, window)
        assert reference is not None and count >= 8, text
        box, other = ink_box(with_text, without, window)
        assert box is not None, (name, text)                              # nothing is missing
        assert np.abs(box - reference).max() <= 2, (name, text, box, reference)
        assert 0.6 < other / count < 1.6, (name, text, other, count)
    outside = np.ones((H, W), bool)
    for x0, y0, x1, y1 in windows:
        outside[y0:y1, x0:x1] = False
    assert not (np.abs(with_text - without).max(axis=-1)[outside] > 48).any(), name


def test_text_lands_where_cairosvg_puts_it_in_chromium(shot):
    check_text_as_cairosvg("chromium", shot["text"], shot["bare"])


@pytest.mark.skipif(shutil.which("pdftoppm") is None, reason="no pdftoppm (Debian: apt-get install poppler-utils)")
def test_text_lands_where_cairosvg_puts_it_through_pdf(tmp_path):
    svg = svgfacets.render(text_scene())
    check_text_as_cairosvg("pdf", pdf_raster(svg, tmp_path, "text"), pdf_raster(without_text(svg), tmp_path, "bare"))


def test_a_missing_font_falls_back_and_no_text_is_lost(shot):
    """A family list naming no installed font: cairosvg (fontconfig) draws
    its default sans-serif, here DejaVu Sans, the same pixels as the default
    list; Chromium draws its own default (a serif), a little wider or
    narrower, but every text is there, at its anchor."""
    texts, windows = text_windows(text_scene())
    assert np.array_equal(cairo_raster(shot["missing"]), cairo_raster(shot["svg"]))
    for text, window in zip(texts, windows):
        x0, y0, x1, y1 = window
        grown = (max(x0 - 6, 0), y0, min(x1 + 6, W), y1)
        box, count = ink_box(shot["missing_text"], shot["bare"], grown)
        assert box is not None and count >= 5, text
        reference, _ = ink_box(shot["text"], shot["bare"], window)
        assert abs((box[1] + box[3]) - (reference[1] + reference[3])) <= 6, text      # on the same line



def test_two_figures_with_lines_in_one_page_look_as_each_alone(shot):
    """Inlined side by side in one document, each figure draws as alone
    (every id carries the figure's prefix: its facets, clip paths and
    silhouette are its own; lines, markers and heads are plain paths with
    their paint as attributes). With the prefix taken out, the second
    figure draws the first one's facets: the comparison sees that."""
    first, second = shot["first"], shot["second"]
    ids = [set(re.findall(r'\bid="([^"]+)"', text)) for text in (first, second)]
    assert ids[0] and ids[1] and not ids[0] & ids[1]
    for text, own in zip((first, second), ids):
        used = set(re.findall(r'(?:url\(#|href="#)([^")]+)', text))
        assert used and used <= own
        assert "<marker" not in text and "<style" not in text
    for svg, alone, together in ((first, shot["first_alone"], shot["together"][:, :W]),
                                 (second, shot["second_alone"], shot["together"][:, W:])):
        assert alone.std() > 10
        # Two iframes of one document differ by up to 15 levels on a few hundred
        # antialiased pixels (tests/test_browser.py saw the same); a clash is thousands past 32.
        assert int((np.abs(together - alone).max(axis=-1) > 32).sum()) == 0
        assert np.abs(together - alone).mean() < 0.03
        # Alone, the browser draws the lines where cairosvg does (antialiasing aside).
        cairo = cairo_raster(svg)
        assert (np.abs(alone - cairo).max(axis=-1) > 96).mean() < 0.01
    clash = int((np.abs(shot["clash"][:, W:] - shot["second_alone"]).max(axis=-1) > 32).sum())
    assert clash > 1000, clash
