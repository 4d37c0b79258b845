"""geometry.py: Newell normals, rotations, placement and clipping, against hand answers.

References used here: hand-derived area vectors, exact rational arithmetic
(``fractions.Fraction``) on the very floats stored, rotation matrices built
by Rodrigues' formula (not the code's explicit sines and cosines), and
areas of convex polygons cut by a horizontal plane.
"""

from __future__ import annotations

import math
import warnings
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from svgfacets.geometry import clip_above, newell, place, rotation, unit_normals

FEW = settings(max_examples=40, deadline=None)

UNIT_SQUARE = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], dtype=float)


# --------------------------------------------------------------------------
# References

def exact_area_vector(polygon) -> np.ndarray:
    """Newell's sum in exact rationals on the floats as stored: 1/2 sum p_i x p_{i+1}."""
    p = [[Fraction(float(c)) for c in corner] for corner in polygon]
    total = [Fraction(0)] * 3
    for i in range(len(p)):
        a, b = p[i], p[(i + 1) % len(p)]
        total[0] += a[1] * b[2] - a[2] * b[1]
        total[1] += a[2] * b[0] - a[0] * b[2]
        total[2] += a[0] * b[1] - a[1] * b[0]
    return np.array([float(t / 2) for t in total])


def rodrigues(axis, degrees) -> np.ndarray:
    """Rotation by ``degrees`` about ``axis`` (right-hand rule), Rodrigues' formula."""
    k = np.asarray(axis, dtype=float)
    k = k / np.linalg.norm(k)
    t = math.radians(degrees)
    cross = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(t) * cross + (1 - math.cos(t)) * cross @ cross


def x_then_y_then_z(rx, ry, rz) -> np.ndarray:
    return rodrigues([0, 0, 1], rz) @ rodrigues([0, 1, 0], ry) @ rodrigues([1, 0, 0], rx)


def shoelace_xz(polygon) -> float:
    """Unsigned area of a polygon lying in a vertical plane through the y axis direction."""
    return float(np.linalg.norm(exact_area_vector(polygon)))


# --------------------------------------------------------------------------
# newell / unit_normals

def test_newell_unit_square_both_orders():
    assert_allclose(newell(UNIT_SQUARE[None]), [[0, 0, 1]], atol=0)
    assert_allclose(newell(UNIT_SQUARE[None, ::-1]), [[0, 0, -1]], atol=0)


A, B, C = [0, 0, 0], [2, 0, 0], [0, 3, 0]


@pytest.mark.parametrize("quad", [[A, A, B, C], [A, B, B, C], [A, B, C, C], [B, C, A, A]])
def test_newell_triangle_written_as_quad(quad):
    # Right triangle with legs 2 (x) and 3 (y): area 3, normal +z; any corner repeated.
    quad = np.array(quad, dtype=float)[None]
    assert quad.shape == (1, 4, 3)
    assert_allclose(newell(quad), [[0, 0, 3]], atol=1e-15)
    assert_allclose(newell(quad[:, ::-1]), [[0, 0, -3]], atol=1e-15)
    normals, areas = unit_normals(quad)
    assert_allclose(normals, [[0, 0, 1]], atol=1e-15)
    assert_allclose(areas, [3.0], rtol=1e-15)


def test_newell_tilted_parallelogram_and_other_corner_counts():
    # Parallelogram spanned by u, v: area vector u x v, by hand.
    u, v = np.array([2.0, -1.0, 0.0]), np.array([2.0, 4.0, -5.0])
    expected = np.array([5.0, 10.0, 10.0])            # u x v
    p = np.array([0.5, -0.25, 3.0])
    quad = np.array([p, p + u, p + u + v, p + v])
    assert_allclose(newell(quad[None])[0], expected, rtol=1e-14)
    assert_allclose(unit_normals(quad[None])[0][0], [1 / 3, 2 / 3, 2 / 3], rtol=1e-14)
    # The same region as a pentagon (a midpoint added on one side): k = 5 path.
    pentagon = np.array([p, p + u / 2, p + u, p + u + v, p + v])
    assert_allclose(newell(pentagon[None])[0], expected, rtol=1e-14)
    # A triangle (k = 3): half the parallelogram.
    assert_allclose(newell(quad[None, :3])[0], expected / 2, rtol=1e-14)
    # Regular hexagon of circumradius 2 in the plane x = 1: area 3 sqrt(3) / 2 * 4, normal +x.
    t = np.arange(6) * np.pi / 3
    hexagon = np.stack([np.ones(6), 2 * np.cos(t), 2 * np.sin(t)], axis=1)
    assert_allclose(newell(hexagon[None])[0], [6 * np.sqrt(3), 0, 0], rtol=1e-14, atol=1e-14)


@pytest.mark.parametrize("corners", [
    [[1, 2, 3]] * 4,                                       # a point
    [[0, 0, 0], [1, 1, 1], [2, 2, 2], [3, 3, 3]],          # collinear
    [[0, 0, 0], [1, 0, 0], [1, 0, 0], [0, 0, 0]],          # a segment traversed twice
    [[1e8, 1e8, 1e8]] * 4,                                 # a point far away
])
def test_unit_normals_zero_area_gives_zero_normal_and_no_nan(corners):
    corners = np.array(corners, dtype=float)[None]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        normals, areas = unit_normals(corners)
    assert np.all(np.isfinite(normals))
    assert_allclose(normals, [[0, 0, 0]], atol=0)
    assert_allclose(areas, [0.0], atol=0)


def test_unit_normals_mixes_zero_and_nonzero_facets():
    corners = np.stack([UNIT_SQUARE, np.zeros((4, 3)), 2 * UNIT_SQUARE[::-1]])
    normals, areas = unit_normals(corners)
    assert_allclose(normals, [[0, 0, 1], [0, 0, 0], [0, 0, -1]], atol=0)
    assert_allclose(areas, [1, 0, 4], atol=0)


def test_tiny_facet_far_away_exact_corners_keep_their_normal():
    # Corners exactly representable at 1e8 (multiples of 2**-12, ulp(1e8) = 2**-26):
    # the differences are exact, so the normal must be (1, 2, 2) / 3 to rounding.
    h = 2.0 ** -12
    u, v = np.array([2.0, -1.0, 0.0]) * h, np.array([2.0, 4.0, -5.0]) * h
    for origin in ([0.0, 0.0, 0.0], [1e8, 1e8, 1e8], [1e8, -3e8, 2e8]):
        p = np.array(origin)
        quad = np.array([p, p + u, p + u + v, p + v])
        assert np.all(quad - p == np.array([0 * u, u, u + v, v]))   # truly exact corners
        normals, areas = unit_normals(quad[None])
        assert_allclose(normals[0], [1 / 3, 2 / 3, 2 / 3], atol=1e-6)
        assert_allclose(areas[0], 15 * h * h, rtol=1e-6)


@pytest.mark.parametrize("k", [3, 4, 5])
def test_tiny_facet_far_away_matches_exact_arithmetic(k):
    # A ~1e-3 facet at ~1e8: compare with Newell's sum done in exact rationals on
    # the stored floats (a naive float sum of p_i x p_{i+1} loses everything here).
    rng = np.random.default_rng(k)
    t = np.sort(rng.uniform(0, 2 * np.pi, k))
    u, v = np.array([0.6, 0.8, 0.0]), np.array([0.0, 0.0, 1.0])
    local = 1e-3 * (np.cos(t)[:, None] * u + np.sin(t)[:, None] * v)
    polygon = np.array([1e8 + 0.123, -2e8 + 0.456, 1e8 - 0.789]) + local
    exact = exact_area_vector(polygon)
    normals, areas = unit_normals(polygon[None])
    assert_allclose(normals[0], exact / np.linalg.norm(exact), atol=1e-6)
    assert_allclose(areas[0], np.linalg.norm(exact), rtol=1e-6)


# --------------------------------------------------------------------------
# rotation / place

def test_rotation_quarter_turns_by_hand():
    ex, ey, ez = np.eye(3)
    assert_allclose(rotation((90, 0, 0)) @ ey, ez, atol=1e-15)
    assert_allclose(rotation((0, 90, 0)) @ ez, ex, atol=1e-15)
    assert_allclose(rotation((0, 0, 90)) @ ex, ey, atol=1e-15)
    # Order: x first, then y, then z.  x: ey -> ez; y: ez -> ex.  (y first would give ez.)
    assert_allclose(rotation((90, 90, 0)) @ ey, ex, atol=1e-15)
    # x: ey -> ez; z leaves ez alone.  (z first would give -ex, then x: -ex.)
    assert_allclose(rotation((90, 0, 90)) @ ey, ez, atol=1e-15)
    # y: ex -> -ez; z leaves it.  (z first: ex -> ey, then y leaves ey.)
    assert_allclose(rotation((0, 90, 90)) @ ex, -ez, atol=1e-15)
    assert_allclose(rotation((0, 0, 0)), np.eye(3), atol=0)


@FEW
@given(st.tuples(*[st.floats(-720, 720, allow_nan=False)] * 3))
def test_rotation_matches_rodrigues_composition_and_is_orthonormal(angles):
    r = rotation(angles)
    assert_allclose(r, x_then_y_then_z(*angles), atol=1e-12)
    assert_allclose(r @ r.T, np.eye(3), atol=1e-12)
    assert_allclose(np.linalg.det(r), 1.0, atol=1e-12)


def test_place_rotates_about_origin_then_translates():
    # place() may move a fresh array in place (its docstring), so each call gets a copy.
    rng = np.random.default_rng(1)
    corners = rng.normal(size=(5, 4, 3))
    center = np.array([1.5, -2.0, 0.25])
    angles = (30.0, -45.0, 120.0)
    placed = place(corners.copy(), center, angles)
    m = x_then_y_then_z(*angles)
    expected = np.empty_like(corners)
    for i in range(corners.shape[0]):
        for j in range(corners.shape[1]):
            expected[i, j] = m @ corners[i, j] + center
    assert_allclose(placed, expected, atol=1e-12)
    # The origin goes to the centre whatever the rotation; no rotation = translation;
    # neither = identity.
    assert_allclose(place(np.zeros((1, 1, 3)), center, angles)[0, 0], center, atol=0)
    assert_allclose(place(corners.copy(), center, (0, 0, 0)), corners + center, atol=0)
    assert_allclose(place(corners.copy(), (0, 0, 0), (0, 0, 0)), corners, atol=0)
    assert_allclose(place(corners.copy(), (0, 0, 0), angles), expected - center, atol=1e-12)


# --------------------------------------------------------------------------
# clip_above

VERTICAL_SQUARE = np.array([[0, 0, -1], [1, 0, -1], [1, 0, 1], [0, 0, 1]], dtype=float)


def test_clip_square_half_below_keeps_upper_half():
    clipped, kept = clip_above(VERTICAL_SQUARE[None], 0.0)
    assert clipped.shape == (1, 8, 3) and kept.tolist() == [True]
    assert np.all(clipped[0, :, 2] >= 0)
    # Area vector of the upper half [0, 1] x [0, 1] in the xz plane, same orientation.
    assert_allclose(newell(clipped)[0], newell(VERTICAL_SQUARE[None])[0] / 2, atol=1e-15)
    # Its distinct corners are exactly the upper half's.
    distinct = {tuple(p) for p in clipped[0].tolist()}
    assert distinct == {(1, 0, 0), (1, 0, 1), (0, 0, 1), (0, 0, 0)}


def test_clip_wholly_above_unchanged_wholly_below_dropped():
    clipped, kept = clip_above(VERTICAL_SQUARE[None], -1.0)     # touching the plane counts as above
    assert kept.tolist() == [True]
    assert_allclose(newell(clipped)[0], newell(VERTICAL_SQUARE[None])[0], atol=1e-15)
    clipped, kept = clip_above(VERTICAL_SQUARE[None], -5.0)
    assert kept.tolist() == [True]
    assert_allclose(newell(clipped)[0], [0, -2, 0], atol=1e-15)
    _, kept = clip_above(VERTICAL_SQUARE[None], 1.5)
    assert kept.tolist() == [False]
    # A batch mixing the three cases.
    batch = np.stack([VERTICAL_SQUARE, VERTICAL_SQUARE + [0, 0, 10], VERTICAL_SQUARE - [0, 0, 10]])
    clipped, kept = clip_above(batch, 0.0)
    assert kept.tolist() == [True, True, False]
    assert_allclose(np.linalg.norm(newell(clipped[:2]), axis=1), [1.0, 2.0], atol=1e-14)


def test_clip_triangle_written_as_quad():
    # Triangle (0,0,0), (2,0,0), (0,0,2) in the xz plane, last corner repeated; cut at z = 1
    # keeps the small triangle of legs 1: area 1/2.
    tri = np.array([[0, 0, 0], [2, 0, 0], [0, 0, 2], [0, 0, 2]], dtype=float)
    clipped, kept = clip_above(tri[None], 1.0)
    assert kept.tolist() == [True]
    assert_allclose(np.linalg.norm(newell(clipped)[0]), 0.5, rtol=1e-15)


def test_clip_shared_edge_gives_identical_cut_points():
    # Two facets sharing an edge, traversed in opposite directions, get bit-identical cuts.
    a = np.array([[0.0, 0, -0.3], [1.0, 0.1, -0.3], [1.3, 0.2, 0.7], [0.1, 0.05, 0.9]])
    b = np.array([a[1], [2.0, 0.0, -0.2], [2.2, 0.3, 0.8], a[2]])
    clipped, kept = clip_above(np.stack([a, b]), 0.123)
    assert kept.all()
    on_plane = [{tuple(p) for p in poly.tolist() if p[2] == 0.123} for poly in clipped]
    assert len(on_plane[0] & on_plane[1]) == 1


def vertical_polygon(angle, center, radii, angles):
    """A convex polygon (corners on an ellipse) in the vertical plane through ``center``."""
    d = np.array([np.cos(angle), np.sin(angle), 0.0])
    t = np.sort(np.asarray(angles))
    return (np.asarray(center) + radii[0] * np.cos(t)[:, None] * d
            + radii[1] * np.sin(t)[:, None] * np.array([0, 0, 1.0]))


polygons = st.builds(
    vertical_polygon,
    st.floats(0, 2 * np.pi),
    st.tuples(st.floats(-3, 3), st.floats(-3, 3), st.floats(-3, 3)),
    st.tuples(st.floats(0.1, 3), st.floats(0.1, 3)),
    st.lists(st.floats(0, 2 * np.pi), min_size=3, max_size=8, unique=True).filter(
        lambda a: min(np.diff(np.sort(a))) > 1e-3 and 2 * np.pi - (max(a) - min(a)) > 1e-3),
)


@FEW
@given(polygons, st.floats(-1, 1))
def test_clip_areas_add_up_for_vertical_polygons(polygon, where):
    z = polygon[:, 2].min() + (where + 1) / 2 * np.ptp(polygon[:, 2])
    original = shoelace_xz(polygon)
    upper, kept_upper = clip_above(polygon[None], z)
    mirrored = polygon.copy()
    mirrored[:, 2] = 2 * z - mirrored[:, 2]           # reflect in the plane: its upper part is our lower part
    lower, kept_lower = clip_above(mirrored[None], z)
    area_upper = np.linalg.norm(newell(upper)[0]) if kept_upper[0] else 0.0
    area_lower = np.linalg.norm(newell(lower)[0]) if kept_lower[0] else 0.0
    assert area_upper <= original * (1 + 1e-12) + 1e-12
    assert area_lower <= original * (1 + 1e-12) + 1e-12
    assert_allclose(area_upper + area_lower, original, rtol=1e-9, atol=1e-12)
    if kept_upper[0]:
        assert np.all(upper[0, :, 2] >= z)
        # Still in the polygon's plane: same normal direction (unless a sliver).
        if area_upper > 1e-6:
            assert_allclose(unit_normals(upper)[0][0], unit_normals(polygon[None])[0][0], atol=1e-6)


# --------------------------------------------------------------------------
# The shared screen-polygon helpers (one of each: signed area, half-planes,
# depth planes, padding)

def test_signed_area2_is_the_shoelace_on_ints_and_floats():
    from svgfacets.geometry import signed_area2
    square = np.array([[[0, 0], [4, 0], [4, 3], [0, 3]]])         # counter-clockwise, y up
    assert signed_area2(square).tolist() == [24] and signed_area2(square).dtype.kind == "i"
    assert signed_area2(square[:, ::-1].astype(float)).tolist() == [-24.0]
    triangle = np.array([[[0.0, 0.0], [2.0, 0.0], [0.0, 2.0], [0.0, 2.0]]])   # a repeated corner adds nothing
    assert signed_area2(triangle).tolist() == [4.0]


def test_inward_halfplanes_hold_the_polygon_whatever_its_winding():
    from svgfacets.geometry import inward_halfplanes
    rng = np.random.default_rng(2)
    angles = np.sort(rng.uniform(0, 2 * np.pi, size=(20, 6)), axis=1)
    polygons = np.stack([np.cos(angles), np.sin(angles)], axis=-1) * 3 + 1
    polygons[::2] = polygons[::2, ::-1]                            # half of them clockwise
    normals, offsets, proper = inward_halfplanes(polygons)
    centroid = polygons.mean(axis=1)
    inside = np.einsum("qed,qd->qe", normals, centroid) + offsets
    outside = np.einsum("qed,qd->qe", normals, centroid + 10) + offsets
    assert proper.all() and (inside > 0).all() and (outside < 0).any(axis=1).all()


def test_depth_planes_recover_a_plane_and_survive_a_degenerate_facet():
    from svgfacets.geometry import depth_planes
    rng = np.random.default_rng(4)
    screen = rng.uniform(-50, 50, size=(10, 4, 2))
    truth = rng.normal(size=(10, 3))
    depths = truth[:, None, 0] * screen[..., 0] + truth[:, None, 1] * screen[..., 1] + truth[:, None, 2]
    np.testing.assert_allclose(depth_planes(screen, depths), truth, rtol=1e-9, atol=1e-9)
    # corners on one screen line: the normal equations are singular, the fit still answers
    line = np.array([[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [2.0, 2.0]]])
    planes = depth_planes(np.concatenate([screen, line]), np.concatenate([depths, [[0.0, 1.0, 2.0, 2.0]]]))
    np.testing.assert_allclose(planes[:10], truth, rtol=1e-6, atol=1e-6)
    assert np.isfinite(planes).all()
    u = line[0, :, 0]
    np.testing.assert_allclose(planes[10, 0] * u + planes[10, 1] * u + planes[10, 2], [0, 1, 2, 2], atol=1e-9)


def test_pad_corners_repeats_the_last_corner_for_batches_and_single_polygons():
    from svgfacets.geometry import pad_corners, stack_padded
    tri = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    assert pad_corners(tri, 5).tolist() == tri.tolist() + [[0.0, 1.0]] * 2
    assert pad_corners(tri[None], 4)[0, 3].tolist() == [0.0, 1.0]
    stacked = stack_padded([tri, np.zeros((5, 2))])
    assert stacked.shape == (2, 5, 2) and stacked[0, 4].tolist() == [0.0, 1.0]
