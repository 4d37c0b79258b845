"""projection.py: the seed's parallel projection, its depth, and the fitted camera.

References: the seed's formulas ``xe = xorig + A (x - y)``,
``ye = yorig - B (x + y) - C z``, ``dist = x + y - c z`` and its eye vector
``O`` (SEED-SPEC), evaluated in plain Python; hand-projected points; and the
rotation of the scene about z that a change of azimuth amounts to.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from svgfacets.projection import basis, view

FEW = settings(max_examples=40, deadline=None)

ALPHAS = [45.0, 30.0, 10.0, 60.0, 80.0, -20.0]


def seed_view(alpha, zoom, origin, points=np.zeros((1, 3))):
    return view(alpha, 225.0, zoom, origin, points, 800, 800, 24)


def seed_screen(p, alpha_deg, zoom, xorig, yorig):
    """SEED-SPEC: A = zoom / sqrt 2, B = zoom sin(alpha) / sqrt 2, C = zoom cos(alpha)."""
    a = math.radians(alpha_deg)
    A, B, C = zoom / math.sqrt(2), zoom * math.sin(a) / math.sqrt(2), zoom * math.cos(a)
    x, y, z = p
    return xorig + A * (x - y), yorig - B * (x + y) - C * z


def seed_dist(p, alpha_deg):
    c = math.sqrt(2) * math.tan(math.radians(alpha_deg))
    return p[0] + p[1] - c * p[2]


def rot_z(degrees):
    t = math.radians(degrees)
    return np.array([[math.cos(t), -math.sin(t), 0], [math.sin(t), math.cos(t), 0], [0, 0, 1]])


# --------------------------------------------------------------------------
# The seed's view (azimuth 225)

@pytest.mark.parametrize("alpha", ALPHAS)
def test_project_equals_seed_formulas(alpha):
    rng = np.random.default_rng(int(alpha) + 100)
    points = rng.uniform(-3, 3, size=(200, 3))
    zoom, origin = 137.5, (412.0, 377.25)
    screen = seed_view(alpha, zoom, origin).project(points)
    expected = np.array([seed_screen(p, alpha, zoom, *origin) for p in points.tolist()])
    assert_allclose(screen, expected, rtol=0, atol=1e-9)


def test_project_by_hand_at_45_degrees():
    # zoom 100, origin (400, 400), alpha 45: C = 100 / sqrt 2, A = 100 / sqrt 2, B = 50.
    v = seed_view(45.0, 100.0, (400.0, 400.0))
    h = 100 / math.sqrt(2)
    points = np.array([[0, 0, 0], [0, 0, 1], [1, 0, 0], [0, 1, 0], [1, 1, 0], [-1, 1, 0]], float)
    expected = [[400, 400], [400, 400 - h], [400 + h, 350], [400 - h, 350], [400, 300], [400 - 2 * h, 400]]
    assert_allclose(v.project(points), expected, atol=1e-12)
    # Broadcasting over (..., 3).
    assert v.project(np.zeros((2, 5, 3))).shape == (2, 5, 2)


@pytest.mark.parametrize("alpha", ALPHAS)
def test_depth_is_seed_dist_times_cos_alpha_over_sqrt2(alpha):
    rng = np.random.default_rng(int(alpha) + 107)
    points = rng.uniform(-3, 3, size=(200, 3))
    v = seed_view(alpha, 50.0, (0.0, 0.0))
    factor = math.cos(math.radians(alpha)) / math.sqrt(2)
    assert factor > 0
    expected = np.array([factor * seed_dist(p, alpha) for p in points.tolist()])
    assert_allclose(v.depth(points), expected, rtol=0, atol=1e-12)
    # Same order as the seed's dist: back to front = decreasing dist.
    dist = np.array([seed_dist(p, alpha) for p in points.tolist()])
    assert np.array_equal(np.argsort(-v.depth(points)), np.argsort(-dist))


@pytest.mark.parametrize("alpha", ALPHAS)
def test_eye_vector_is_seed_O(alpha):
    a = math.radians(alpha)
    O = [-math.cos(a) / math.sqrt(2), -math.cos(a) / math.sqrt(2), math.sin(a)]
    assert_allclose(seed_view(alpha, 1.0, (0, 0)).eye, O, atol=1e-15)
    # O is perpendicular to the seed's screen plane x + y - c z = 0 (its normal (1, 1, -c)),
    # on the other side from that normal.
    c = math.sqrt(2) * math.tan(a)
    normal = np.array([1, 1, -c])
    assert_allclose(np.cross(O, normal), 0, atol=1e-12)
    assert np.dot(O, normal) < 0


# --------------------------------------------------------------------------
# Any alpha / azimuth

angles = st.tuples(st.floats(-89.9, 89.9), st.floats(-360, 720))


@FEW
@given(angles)
def test_basis_is_orthonormal_and_right_handed(angles):
    eye, right, up = basis(*angles)
    m = np.stack([right, up, eye])
    assert_allclose(m @ m.T, np.eye(3), atol=1e-12)
    # Screen x (right) x screen y (up) = towards the viewer: the picture is not mirrored.
    assert_allclose(np.cross(right, up), eye, atol=1e-12)
    assert abs(right[2]) == 0.0                   # the horizon stays horizontal


@FEW
@given(angles, st.tuples(*[st.floats(-10, 10)] * 3), st.floats(0.01, 5))
def test_moving_towards_the_eye_reduces_depth_and_keeps_the_screen_point(angles, point, t):
    v = view(*angles, 80.0, (300.0, 200.0), np.zeros((1, 3)), 600, 400, 10)
    p = np.array(point)
    closer = p + t * v.eye
    assert v.depth(closer) < v.depth(p)
    assert_allclose(v.depth(p) - v.depth(closer), t, rtol=1e-9, atol=1e-9)
    # Parallel projection: moving along the eye direction does not move the picture.
    assert_allclose(v.project(closer), v.project(p), atol=1e-9)


def test_azimuth_convention():
    # Azimuth 0: the eye is on the +x side, so larger x is nearer; 90: the +y side.
    v0 = view(30.0, 0.0, 1.0, (0, 0), np.zeros((1, 3)), 10, 10, 0)
    assert v0.depth(np.array([1.0, 0, 0])) < v0.depth(np.array([-1.0, 0, 0]))
    v90 = view(30.0, 90.0, 1.0, (0, 0), np.zeros((1, 3)), 10, 10, 0)
    assert v90.depth(np.array([0, 1.0, 0])) < v90.depth(np.array([0, -1.0, 0]))
    # A higher point is always nearer for alpha > 0 (the eye looks down).
    assert v0.depth(np.array([0, 0, 1.0])) < v0.depth(np.zeros(3))


@FEW
@given(st.floats(-80, 80), st.floats(-360, 360), st.tuples(*[st.floats(-5, 5)] * 3))
def test_azimuth_plus_90_is_the_scene_turned_by_90(alpha, azimuth, point):
    # basis(alpha, az + 90) = Rz(90) applied to basis(alpha, az), so
    #   project_{az+90}(p) = origin + zoom (p . Rz(90) right, ...) = project_az(Rz(-90) p),
    # i.e. turning the camera by +90 is turning the scene by -90; equivalently
    #   project_{az+90}(Rz(+90) q) = project_az(q).
    a = view(alpha, azimuth, 70.0, (100.0, 120.0), np.zeros((1, 3)), 200, 200, 0)
    b = view(alpha, azimuth + 90, 70.0, (100.0, 120.0), np.zeros((1, 3)), 200, 200, 0)
    p = np.array(point)
    assert_allclose(b.project(p), a.project(rot_z(-90) @ p), atol=1e-9)
    assert_allclose(b.project(rot_z(90) @ p), a.project(p), atol=1e-9)
    assert_allclose(b.depth(rot_z(90) @ p), a.depth(p), atol=1e-9)


# --------------------------------------------------------------------------
# Fitting

@FEW
@given(st.integers(0, 10_000), st.floats(-80, 80), st.floats(0, 360),
       st.integers(50, 1200), st.integers(50, 1200), st.floats(0, 20))
def test_fit_puts_points_inside_the_margins(seed, alpha, azimuth, width, height, margin):
    rng = np.random.default_rng(seed)
    points = rng.normal(size=(rng.integers(2, 30), 3)) * rng.uniform(0.1, 10) + rng.uniform(-5, 5, 3)
    v = view(alpha, azimuth, None, None, points, width, height, margin)
    screen = v.project(points)
    low, high = screen.min(axis=0), screen.max(axis=0)
    size = np.array([width, height], float)
    tol = 1e-9 * size.max()
    assert np.all(low >= margin - tol) and np.all(high <= size - margin + tol)
    # Touches the margins on at least one axis (the zoom is as large as fits)...
    touching = (np.abs(low - margin) < 1e-7 * size) & (np.abs(high - (size - margin)) < 1e-7 * size)
    assert touching.any()
    # ... and is centred on both.
    assert_allclose((low + high) / 2, size / 2, atol=1e-7 * size.max())


def test_fit_keeps_a_given_zoom_or_origin():
    points = np.array([[-1, -1, -1], [1, 1, 1], [2, -1, 0.5]], float)
    fixed_zoom = view(45, 225, 10.0, None, points, 400, 300, 20)
    assert fixed_zoom.zoom == 10.0
    screen = fixed_zoom.project(points)
    assert_allclose((screen.min(axis=0) + screen.max(axis=0)) / 2, [200, 150], atol=1e-9)
    fixed_origin = view(45, 225, None, (50.0, 60.0), points, 400, 300, 20)
    assert fixed_origin.origin == (50.0, 60.0)
    assert_allclose(fixed_origin.project(np.zeros(3)), [50, 60], atol=1e-12)
    both = view(45, 225, 3.0, (1.0, 2.0), points, 400, 300, 20)
    assert both.zoom == 3.0 and both.origin == (1.0, 2.0)


def test_fit_of_a_single_point_or_nothing_is_finite():
    for points in (np.zeros((0, 3)), np.array([[1.0, 2.0, 3.0]])):
        v = view(45, 225, None, None, points, 400, 300, 20)
        assert np.isfinite(v.zoom) and v.zoom > 0
        assert np.all(np.isfinite(v.origin))
