"""Lines, points, labels and axes: exact occlusion against independent answers.

Oracles: the analytic silhouette of a sphere (curves drawn on it), the
analytic pierce point of a segment through a plane, and a brute-force test
of every facet at points sampled along the lines
(:func:`svgfacets.measure.oracle.seen_by_brute_force`), which knows
nothing of the sweep in :mod:`svgfacets.sightlines`.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import svgfacets
from svgfacets import sightlines
from svgfacets.elements import Axes, label, line, nice_ticks, point, tick_text
from svgfacets.measure.oracle import seen_by_brute_force
from svgfacets.measure.raster import rasterize
from svgfacets.scene import scene_from_dict
from svgfacets.validate import SceneError


def frame_of(*shapes, size=200, **scene):
    return svgfacets.prepare(svgfacets.Scene(list(shapes), canvas=svgfacets.Canvas(width=size, height=size), **scene))


def seen_at(pieces, segment, t):
    """Whether the runs say segment[i] is seen at t[i]."""
    order = np.lexsort((pieces.t0, pieces.segment))
    key = pieces.segment[order] + pieces.t0[order] / 2.0
    run = np.searchsorted(key, segment + np.asarray(t) / 2.0, side="right") - 1
    assert np.all(pieces.segment[order][run] == segment)
    return pieces.seen[order][run]


def check_against_brute_force(frame, segments, samples=41, smooth=False):
    """Every sample agrees with the brute-force oracle, away from its ambiguous places."""
    pieces = sightlines.cut(segments, 0.25, frame, smooth=smooth)
    t = np.linspace(0.0, 1.0, samples)
    seg = np.repeat(np.arange(len(segments)), samples)
    tt = np.tile(t, len(segments))
    points = segments[seg, 0] + tt[:, None] * (segments[seg, 1] - segments[seg, 0])
    expected, unsure = seen_by_brute_force(frame, points, 0.5 / frame.view.zoom)
    got = seen_at(pieces, seg, tt)
    # Also leave out samples next to an oracle change (the change lies between samples).
    change = np.zeros(len(points), dtype=bool)
    flips = np.flatnonzero((expected[1:] != expected[:-1]) & (seg[1:] == seg[:-1]))
    change[flips] = change[flips + 1] = True
    judged = ~unsure & ~change
    assert judged.sum() > 0.5 * len(points)
    wrong = np.flatnonzero(judged & (got != expected))
    assert len(wrong) == 0, f"{len(wrong)} samples disagree, first at segment {seg[wrong[0]]} t={tt[wrong[0]]}"
    return expected, got


# --- curves on a sphere against its analytic silhouette -----------------------

@pytest.mark.parametrize("alpha, azimuth", [(45, 225), (20, 100), (-30, 10)])
def test_parallels_end_within_a_pixel_of_the_true_silhouette(alpha, azimuth):
    frame = frame_of(svgfacets.sphere(), size=400, camera=svgfacets.Camera(alpha=alpha, azimuth=azimuth))
    eye = frame.view.eye
    for latitude in (0.0, 30.0, -35.0):
        b = np.radians(latitude)
        t = np.linspace(0, 2 * np.pi, 401)
        ring = np.column_stack([np.cos(b) * np.cos(t), np.cos(b) * np.sin(t), np.full_like(t, np.sin(b))])
        pieces = sightlines.cut(np.stack([ring[:-1], ring[1:]], axis=1), 0.25, frame)
        # Analytic: the ring's points with normal . eye = 0 (the normal is the point itself).
        # cos b (ex cos t + ey sin t) + ez sin b = 0
        h = np.hypot(eye[0], eye[1])
        c = -eye[2] * np.sin(b) / (np.cos(b) * h)
        assert abs(c) < 1
        phase = np.arctan2(eye[1], eye[0])
        ends = np.array([phase + np.arccos(c), phase - np.arccos(c)])
        true = np.column_stack([np.cos(b) * np.cos(ends), np.cos(b) * np.sin(ends), np.full(2, np.sin(b))])
        changes = np.flatnonzero(np.diff(pieces.seen.astype(int)) != 0) + 1
        runs_seen = pieces.seen[np.r_[0, changes]]
        assert len(changes) == 2, "the visible part is one arc: no flicker"
        seg, tt = pieces.segment[changes], pieces.t0[changes]
        found = ring[seg] + tt[:, None] * (ring[seg + 1] - ring[seg])
        distance = np.linalg.norm(frame.view.project(found)[:, None] - frame.view.project(true)[None], axis=2).min(axis=1)
        assert distance.max() < 1.0, distance
        # The seen arc is the one facing the eye.
        middle = pieces.segment[np.flatnonzero(pieces.seen)[0]]
        assert runs_seen.sum() >= 1 and ring[middle] @ eye > -0.05


def test_meridians_do_not_flicker_on_a_coarse_sphere_with_a_tolerance():
    frame = frame_of(svgfacets.sphere(tolerance=0.2), size=300)
    for longitude in range(0, 180, 30):
        a = np.radians(longitude)
        t = np.linspace(-np.pi / 2, np.pi / 2, 200)
        arc = np.column_stack([np.cos(t) * np.cos(a), np.cos(t) * np.sin(a), np.sin(t)])
        pieces = sightlines.cut(np.stack([arc[:-1], arc[1:]], axis=1), 0.25, frame)
        assert np.count_nonzero(np.diff(pieces.seen.astype(int))) <= 1


# --- hard cases against the brute-force oracle ----------------------------------

def tilted_square():
    return svgfacets.mesh(vertices=[[-1, -1, -0.3], [1, -1, 0.3], [1, 1, 0.3], [-1, 1, -0.3]], faces=[[0, 1, 2, 3]])


def test_segment_piercing_a_facet_changes_at_the_pierce_point():
    frame = frame_of(tilted_square())
    a, b = np.array([0.2, -0.1, -1.5]), np.array([-0.1, 0.3, 1.5])
    pieces = sightlines.cut(np.array([[a, b]]), 0.25, frame)
    # Analytic pierce point of the plane z = 0.3 x.
    s = (0.3 * a[0] - a[2]) / ((b[2] - a[2]) - 0.3 * (b[0] - a[0]))
    pierce = frame.view.project(a + s * (b - a))
    changes = pieces.t1[:-1]
    at = frame.view.project(a + changes[:, None] * (b - a))
    nearest = int(np.argmin(np.linalg.norm(at - pierce, axis=1)))
    assert np.linalg.norm(at[nearest] - pierce) < 0.5
    # Just past the pierce point, going up (towards the eye: alpha 45), the line is seen.
    assert pieces.seen[nearest + 1] and not pieces.seen[nearest]
    check_against_brute_force(frame, np.array([[a, b]]), samples=201)


def test_segment_in_a_facets_plane_is_seen():
    frame = frame_of(tilted_square())
    a, b = np.array([-0.8, -0.5, -0.24]), np.array([0.8, 0.5, 0.24])
    pieces = sightlines.cut(np.array([[a, b]]), 0.25, frame)
    assert pieces.seen.all()


def test_line_behind_a_box_silhouette_and_box_edges():
    frame = frame_of(svgfacets.box(size=(1, 1, 1)), size=200)
    rng = np.random.default_rng(1)
    segments = rng.uniform(-1.2, 1.2, size=(60, 2, 3))
    check_against_brute_force(frame, segments)


def test_axis_through_a_torus_hole():
    frame = frame_of(svgfacets.torus(), size=200, camera=svgfacets.Camera(alpha=60, azimuth=200))
    z_axis = np.array([[[0, 0, -2.0], [0, 0, 2.0]], [[-3.0, 0, 0], [3.0, 0, 0]]])
    expected, got = check_against_brute_force(frame, z_axis, samples=301)
    # The z axis shows through the hole: seen where it is inside it and above the torus.
    assert got[:301].any() and got[301:].any() and not got[301:].all()


def test_hidden_lines_points_and_zero_length_segments():
    frame = frame_of(svgfacets.sphere(meridians=24, parallels=12))
    behind = -frame.view.eye * 1.5
    inside = np.zeros(3)
    segments = np.array([[behind, behind + [0.1, 0.1, 0]], [inside, inside], [behind, behind],
                         [frame.view.eye * 1.5, frame.view.eye * 1.5]])
    pieces = sightlines.cut(segments, 0.25, frame)
    assert list(pieces.segment) == [0, 1, 2, 3]
    assert list(pieces.seen) == [False, False, False, True]


def test_many_segments_among_interpenetrating_shapes():
    shapes = [svgfacets.torus(), svgfacets.sphere(radius=0.7, meridians=24, parallels=12, center=(1.2, 0, 0)),
              svgfacets.box(size=(0.8, 0.8, 2.5), center=(-1, 0.5, 0))]
    frame = frame_of(*shapes, size=200)
    rng = np.random.default_rng(7)
    segments = rng.uniform(-2.5, 2.5, size=(150, 2, 3))
    check_against_brute_force(frame, segments, samples=21)


def test_ground_hides_what_lies_under_it():
    frame = frame_of(svgfacets.sphere(meridians=12, parallels=6), ground=svgfacets.Ground(z=-1.0))
    under = np.array([[[0.5, 0.5, -1.5], [-0.5, 1.0, -1.5]]])
    above = np.array([[[1.5, 2.0, -0.9], [1.0, 2.5, -0.9]]])
    on = np.array([[[1.5, 2.0, -1.0], [1.0, 2.5, -1.0]]])
    assert not sightlines.cut(under, 0.25, frame).seen.any()
    assert sightlines.cut(above, 0.25, frame).seen.all()
    assert sightlines.cut(on, 0.25, frame).seen.all()


# --- edges of shapes --------------------------------------------------------------

def test_box_creases_seen_and_hidden_as_a_hidden_line_drawing():
    frame = frame_of(svgfacets.box(size=(1, 1, 1), edges="creases", edges_hidden="dashed"), size=200)
    from svgfacets.strokes import edge_strokes
    edges = edge_strokes(frame, 0, "#000000")
    segments = edges.points.reshape(-1, 2, 3)
    assert len(segments) == 12
    pieces = sightlines.cut(segments, 0.25, frame, smooth=False)
    px = np.linalg.norm(np.diff(frame.view.project(segments), axis=1)[:, 0], axis=1)
    seen_px = np.bincount(pieces.segment, weights=(pieces.t1 - pieces.t0) * pieces.seen * px[pieces.segment],
                          minlength=12)
    # Independent answer: an edge is seen when one of its two faces faces the eye.
    eye = frame.view.eye
    middle = segments.mean(axis=1)
    faces_seen = np.array([sum(1 for axis in range(3) if abs(m[axis]) > 0.49 and np.sign(m[axis]) * eye[axis] > 0)
                           for m in middle])
    assert np.allclose(seen_px[faces_seen > 0], px[faces_seen > 0])
    # A hidden edge is seen only within the snap distance of the seen corner it starts from.
    assert np.all(seen_px[faces_seen == 0] <= 0.25 + 1e-9)
    assert (faces_seen > 0).sum() == 9


def test_sphere_outline_edges_are_seen():
    frame = frame_of(svgfacets.sphere(meridians=24, parallels=12, edges="outline"))
    from svgfacets.strokes import edge_strokes
    edges = edge_strokes(frame, 0, "#000000")
    pieces = sightlines.cut(edges.points.reshape(-1, 2, 3), 0.25, frame, smooth=False)
    assert pieces.seen.mean() > 0.98


# --- the drawing ------------------------------------------------------------------

def test_line_in_front_and_behind_in_the_raster():
    scene = svgfacets.Scene([svgfacets.box(size=(1, 1, 1)),
                             line([[-0.3, -0.3, 2], [0.3, 0.3, 2]], color="#0000ff", width=3),
                             line([[-0.3, -0.3, -2], [0.3, 0.3, -2]], color="#00ff00", width=3,
                                  hidden="omit")],
                            canvas=svgfacets.Canvas(width=120, height=120), camera=svgfacets.Camera(alpha=90))
    frame = svgfacets.prepare(scene)
    image = rasterize(svgfacets.render(scene))[..., :3].astype(int)
    x, y = np.rint(frame.view.project(np.array([0.0, 0.0, 2.0]))).astype(int)
    assert tuple(image[y, x]) == (0, 0, 255)
    assert not np.any(np.all(image == (0, 255, 0), axis=-1))


def test_scene_file_elements_and_escaped_text():
    data = {
        "canvas": {"width": 160, "height": 160},
        "shape": [{"kind": "sphere", "meridians": 24, "parallels": 12, "edges": "outline"}],
        "line": [{"points": [[0, 0, 0], [0, 0, 2]], "arrow": "end", "hidden": "dashed"},
                 {"x": "cos(t)", "y": "sin(t)", "z": "0", "t": [0, 6.2832], "samples": 100, "hidden": "faint"}],
        "point": [{"at": [0, 0, 1], "label": "N", "marker": "square"}],
        "label": [{"text": "a < b & c", "at": [1, 0, 0], "always": True}],
        "axes": {"style": "box", "ticks": 3},
    }
    scene = scene_from_dict(data, "scene.toml")
    assert len(scene.marks) == 5
    text = svgfacets.render(scene)
    assert "a &lt; b &amp; c" in text and "stroke-dasharray" in text
    assert text == svgfacets.render(scene_from_dict(data, "scene.toml"))      # same bytes


def test_python_api_accepts_marks_with_the_shapes():
    scene = svgfacets.Scene([svgfacets.sphere(meridians=12, parallels=6), point((0, 0, 1)),
                             label("N", (0, 0, 1.1)), Axes()])
    assert len(scene.shapes) == 1 and len(scene.marks) == 3
    assert "<text" in svgfacets.render(scene)


@pytest.mark.parametrize("entry, key", [
    ({"line": [{"points": [[0, 0, float("nan")], [1, 1, 1]]}]}, "line[0].points[0][2]"),
    ({"line": [{"points": [[0, 0, float("inf")], [1, 1, 1]]}]}, "line[0].points[0][2]"),
    ({"line": [{"x": "log(t)", "y": "t", "z": "t", "t": [-1, 1]}]}, "line[0].x"),
    ({"line": [{"points": [[0, 0, 0], [1, 1, 1]], "width": 0}]}, "line[0].width"),
    ({"line": [{"points": [[0, 0, 0], [1, 1, 1]], "hidden": "ghost"}]}, "line[0].hidden"),
    ({"line": [{"x": "t"}]}, "line[0].points"),
    ({"line": [{"points": [[0, 0, 0]], "colour": "red"}]}, "line[0].colour"),
    ({"point": [{"at": [0, 0, 0], "marker": "star"}]}, "point[0].marker"),
    ({"point": [{"at": [0, 0, 0], "size": -1}]}, "point[0].size"),
    ({"label": [{"text": "bell \x07", "at": [0, 0, 0]}]}, "label[0].text"),
    ({"label": [{"text": "x", "at": [0, 0, 0], "font": "a; b{}"}]}, "label[0].font"),
    ({"axes": {"style": "cube"}}, "axes.style"),
    ({"axes": {"range": [[0, 1], [1, 0], [0, 1]]}}, "axes.range[1]"),
    ({"shape": [{"kind": "box", "edges": "some"}]}, "shape[0].edges"),
])
def test_bad_input_names_the_key(entry, key):
    with pytest.raises(SceneError) as error:
        scene_from_dict(entry, "bad.toml")
    assert error.value.key == key, str(error.value)
    assert "\n" not in str(error.value)


@pytest.mark.parametrize("low, high, count", [(0, 1, 5), (-3.2, 7.9, 6), (1e-6, 3e-6, 4), (-2, 2, 5), (0, 1000, 3)])
def test_nice_ticks_are_round_and_within_the_range(low, high, count):
    values = nice_ticks(low, high, count)
    step = np.diff(values)
    assert np.allclose(step, step[0]) and values[0] >= low - 1e-12 and values[-1] <= high + 1e-12
    mantissa = step[0] / 10 ** np.floor(np.log10(step[0]))
    assert min(abs(mantissa - m) for m in (1, 2, 2.5, 5)) < 1e-9
    assert count - 2 <= len(values) <= count + 1
    assert values[0] - step[0] < low and values[-1] + step[0] > high      # no round value left out


def test_tick_text():
    assert tick_text(np.array([-1.0, 0.0, 2.5])) == ["\u22121.0", "0.0", "2.5"]


# --- the speed-ups against brute force ------------------------------------------

@pytest.mark.parametrize("z", ["0", "0.3*x + 0.2*y", "0.2*x*y"])
def test_a_line_hidden_all_along_is_one_hidden_run(z):
    """Under a surface of many facets, segments the brute-force test finds hidden at every
    sample come out as one hidden run each: no zero-length seen gaps where facets meet
    (they split a dashed path and restarted its dashes)."""
    frame = frame_of(svgfacets.surface(z=z, x=(-1, 1), y=(-1, 1), resolution=(20, 20)))
    segments = np.array([[[-0.4, -0.3, -0.2], [0.35, 0.4, -0.2]], [[-0.35, 0.3, -0.2], [0.4, -0.35, -0.2]],
                         [[-0.45, 0.0, -0.2], [0.45, 0.05, -0.2]]])
    t = np.linspace(0, 1, 201)
    points = segments[:, None, 0] + t[None, :, None] * (segments[:, None, 1] - segments[:, None, 0])
    seen, _ = seen_by_brute_force(frame, points.reshape(-1, 3), 0.5 / frame.view.zoom)
    assert not seen.any()
    pieces = sightlines.cut(segments, 0.25, frame)
    assert list(pieces.segment) == [0, 1, 2] and not pieces.seen.any()
    scene = svgfacets.Scene([svgfacets.surface(z=z, x=(-1, 1), y=(-1, 1), resolution=(20, 20)),
                             line(segments[0], hidden="dashed")], canvas=svgfacets.Canvas(width=200, height=200))
    dashed = [m for m in svgfacets.strokes.overlay(svgfacets.prepare(scene)).marks if m.dash]
    assert len(dashed) == 1 and dashed[0].d.count("M") == 1


@pytest.mark.parametrize("lanes_from", [0, None])
def test_box_pairs_are_the_overlapping_boxes(monkeypatch, lanes_from):
    """Every pair of overlapping boxes once (touching counts; points; a third coordinate
    tested too), against all pairs tested one by one; with the 16-bit candidate test
    (which these few boxes skip unless it is asked for from 0 candidates) and without."""
    from svgfacets import pairs
    from svgfacets.pairs import box_pairs
    if lanes_from is not None:
        monkeypatch.setattr(pairs, "LANES_FROM", lanes_from)
    rng = np.random.default_rng(7)
    for dims in (2, 3):
        for _ in range(20):
            na, nb = rng.integers(1, 60, 2)
            low_a = rng.random((na, dims)) * 10
            high_a = low_a + rng.random((na, dims)) ** 4 * 6 * (rng.random((na, 1)) > 0.2)     # some points
            low_b = np.round(rng.random((nb, dims)) * 10, 1)
            high_b = low_b + np.round(rng.random((nb, dims)) ** 2 * 4, 1)
            i, j = box_pairs(low_a.T, high_a.T, low_b.T, high_b.T)
            expected = {(a, b) for a in range(na) for b in range(nb)
                        if np.all(low_a[a] <= high_b[b]) and np.all(low_b[b] <= high_a[a])}
            assert len(i) == len(expected) and set(zip(i.tolist(), j.tolist())) == expected
            assert np.all(np.diff(i) >= 0)
            # Not exact: every overlapping pair once, and others only within a
            # step (a 32,000th of a cell, no more than the largest box) in x and
            # y (the third coordinate is not tested).
            i, j = box_pairs(low_a.T, high_a.T, low_b.T, high_b.T, exact=False)
            loose = set(zip(i.tolist(), j.tolist()))
            step = float((high_b[:, :2] - low_b[:, :2]).max()) / 16_000
            assert len(loose) == len(i) and expected <= loose
            for a, b in loose - expected:
                miss = np.maximum(low_a[a, :2] - high_b[b, :2], low_b[b, :2] - high_a[a, :2])
                assert miss.max() <= step


def test_point_classes_are_exact_equality():
    """The hashed labels of corner points group exactly the equal points (-0.0 is 0.0;
    mirrored points, which share a naive hash of the bits, stay apart), against all
    pairs compared one by one."""
    rng = np.random.default_rng(3)
    base = rng.random((40, 3)) - 0.5
    points = np.concatenate([base, base * [-1, -1, 1], base * [-1, 1, -1], base[:10], np.zeros((3, 3)),
                             -np.zeros((2, 3)), base[:5] + 1e-16])
    label = sightlines._point_classes(points)
    same = (points[:, None, :] == points[None, :, :]).all(axis=2)
    assert np.array_equal(label[:, None] == label[None, :], same)


def test_a_curve_takes_t_as_formulas_of_its_params_as_a_surface_takes_u():
    """[[line]] t = [0, "4*pi"] as parametric u = [0, "2*pi"]: the same curve as the numbers."""
    from svgfacets.scene import scene_from_dict

    spiral = {"x": "cos(t)", "y": "sin(t)", "z": "t / 10", "samples": 64}
    by_formula = scene_from_dict({"line": [{**spiral, "t": [0, "4*pi"]}]}).marks[0]
    by_number = scene_from_dict({"line": [{**spiral, "t": [0, 4 * math.pi]}]}).marks[0]
    assert by_formula.t == by_number.t == (0.0, 4 * math.pi)
    assert np.array_equal(by_formula._curve, by_number._curve)
    with_params = svgfacets.Line(**spiral, t=["-a*pi", "a*pi"], params={"a": 2})
    assert with_params.t == (-2 * math.pi, 2 * math.pi)
    with pytest.raises(svgfacets.SceneError, match=r"^t\[1\]: function '__import__' is not allowed"):
        svgfacets.Line(**spiral, t=[0, "__import__('os')"])
    with pytest.raises(svgfacets.SceneError, match=r"^t\[0\]: name 'x' is not allowed"):
        svgfacets.Line(**spiral, t=["x", 1])
