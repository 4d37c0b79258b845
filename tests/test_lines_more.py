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

import numpy as np
import pytest

import svgfacets
from svgfacets import Camera, Canvas, Scene, strokes
from svgfacets.elements import Axes, line
from helpers import eye_basis, parse_path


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
    segments = np.concatenate([[[[0, 0, -1.5], [0, 0, 1.5]], [[-2.2, 0, 0], [2.2, 0, 0]]], random_segments(40, 3)])
    scene = close_scene(segments)
    frame = svgfacets.prepare(scene)
    overlay = strokes.overlay(frame)
    samples = 61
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


def ink_boxes(captions, units):
    """Each caption's ink box (x0, y0, x1, y1) px, from DejaVu Sans' own glyphs (FreeType, through PIL)."""
    from PIL import ImageFont

    boxes = []
    for c in captions:
        font = ImageFont.truetype(FONT_FILE, size=c.size)
        left, top, right, bottom = font.getbbox(c.text, anchor={"start": "ls", "middle": "ms", "end": "rs"}[c.anchor])
        x, y = c.x / units, c.y / units
        boxes.append((x + left, y + top, x + right, y + bottom))
    return np.array(boxes)


def overlapping(boxes):
    a, b = boxes[:, None], boxes[None]
    hit = (a[..., 0] < b[..., 2]) & (b[..., 0] < a[..., 2]) & (a[..., 1] < b[..., 3]) & (b[..., 1] < a[..., 3])
    return np.argwhere(np.triu(hit, 1))


@pytest.mark.skipif(not __import__("os").path.exists(FONT_FILE), reason="DejaVu Sans is not installed")
@pytest.mark.parametrize("projection", ["parallel", "perspective"])
def test_axes_box_text_never_overlaps_and_stays_on_the_canvas(projection):
    """The ripple's box (gallery 24) on small canvases, and a long flat box
    with dense ticks, from views all round: no two texts' ink boxes meet
    (with the text placed in 3D, as before, every one of these 80 views had
    two that did), every text is on the canvas, and each axis keeps its title."""
    ripple = svgfacets.surface(z="exp(-x*x - y*y) * cos(0.5*(x*x + y*y))", x=[-2, 2], y=[-2, 2], resolution=[8, 8])
    cases = [(ripple, Axes(style="box", range=((-2, 2), (-2, 2), (-0.2, 1)), ticks=5, size=11), 200, 170),
             (svgfacets.sphere(radius=0.5, meridians=8, parallels=4),
              Axes(style="box", range=((-1, 1), (-2, 3), (0, 0.5)), ticks=12), 200, 180)]
    views = 0
    for shape, axes, width, height in cases:
        for alpha in (50, 15, 80, -35):
            for azimuth in (0, 30, 135, 200, 290):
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
    assert views == 40
