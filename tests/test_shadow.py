"""shadow.py: the cast shadow as ground polygons, against analytic shadow areas.

Geometry only (raster checks of the shadow live elsewhere). References:

* a ball of radius R under unit light S casts on a horizontal plane an
  ellipse of area ``pi R^2 / |S_z|`` (a disc of area pi R^2 seen at the
  incidence whose cosine is S_z);
* the upper half of a ball centred on the ground casts (for each chord
  across the light, from ``-rho / S_z`` to ``+rho``) the half ellipse on the
  side away from the light plus the half disc on the side of the light:
  ``(pi R^2 / 2) (1 + 1 / S_z)``;
* the seed's ``ombreportee()`` loops run in plain Python, and the ellipse
  ``x^2 + (y - 1)^2 / 2 < 1`` derived by hand for S = (0, -1, 1) / sqrt 2,
  ground z = -1, unit sphere at the origin.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

import svgfacets
from svgfacets.geometry import unit_normals
from svgfacets.outline import union
from svgfacets.shadow import cast_shadow, dot_grid

SEED_S = np.array([0.0, -1.0, 1.0]) / math.sqrt(2)
GRID = 1e4                                          # ground units -> integer grid for union()


def shadow_of(shape, direction=SEED_S, ground_z=-1.0, two_sided=False):
    corners = shape.corners()
    normals, _ = unit_normals(corners)
    return cast_shadow(corners, normals, np.full(len(corners), two_sided), direction, ground_z)


def union_loops(polygons):
    """Loops (ground units) of the union of shadow polygons, through outline.union on a fine grid."""
    grid = np.rint(polygons[..., :2] * GRID).astype(np.int64)
    points, starts, _ = union(grid)
    return [points[starts[i]:starts[i + 1]] / GRID for i in range(len(starts) - 1)]


def shoelace(loop):
    x, y = loop[:, 0], loop[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def inside(loops, points):
    """Nonzero winding of (m, 2) points against loops, vectorised over points."""
    total = np.zeros(len(points), dtype=np.int64)
    px, py = points[:, 0], points[:, 1]
    for loop in loops:
        for (x0, y0), (x1, y1) in zip(loop, np.roll(loop, -1, axis=0)):
            side = (x1 - x0) * (py - y0) - (px - x0) * (y1 - y0)
            up = (y0 <= py) & (py < y1) & (side > 0)
            down = (y1 <= py) & (py < y0) & (side < 0)
            total += up.astype(np.int64) - down.astype(np.int64)
    return total != 0


# --------------------------------------------------------------------------
# The seed's sphere

def test_default_sphere_shadow_is_the_ellipse_from_inside():
    polygons = shadow_of(svgfacets.Sphere())
    assert len(polygons) > 0
    assert_allclose(polygons[..., 2], -1.0, atol=1e-12)
    loops = union_loops(polygons)
    assert len(loops) == 1                        # one simply connected shadow
    area = sum(shoelace(loop) for loop in loops)
    ellipse = math.pi * 1.0 ** 2 / abs(SEED_S[2])                     # pi sqrt 2
    assert abs(area - ellipse) / ellipse < 0.005
    # The polygonal sphere is inscribed in the ball: its shadow lies inside the ellipse.
    assert area < ellipse
    assert (ellipse - area) / ellipse < 1e-3


@pytest.mark.parametrize("radius, center, direction, ground", [
    (0.7, (0.3, -0.2, 0.5), (1.0, 2.0, 1.5), -1.0),
    (2.0, (0.0, 0.0, 5.0), (0.0, 0.3, 1.0), 0.0),
    (1.0, (1.0, 1.0, 0.0), (-3.0, 1.0, 1.0), -2.0),
])
def test_sphere_shadow_area_for_other_lights(radius, center, direction, ground):
    s = np.array(direction) / np.linalg.norm(direction)
    sphere = svgfacets.Sphere(radius=radius, center=center, meridians=96, parallels=96)
    polygons = shadow_of(sphere, s, ground)
    assert_allclose(polygons[..., 2], ground, atol=1e-12)
    area = sum(shoelace(loop) for loop in union_loops(polygons))
    ellipse = math.pi * radius ** 2 / s[2]
    assert 0 < (ellipse - area) / ellipse < 0.005
    # Centred where the light's line through the centre meets the ground.
    hit = np.array(center) - s * (center[2] - ground) / s[2]
    flat = polygons[..., :2].reshape(-1, 2)
    assert_allclose((flat.min(axis=0) + flat.max(axis=0)) / 2, hit[:2], atol=1e-2 * radius / s[2])


def test_shadow_points_lie_on_the_ground_along_the_light():
    torus = svgfacets.Torus(steps=(24, 12), center=(0.2, 0.1, 1.5), rotate=(30, 20, 0))
    s = np.array([0.4, -0.3, 0.8]) / np.linalg.norm([0.4, -0.3, 0.8])
    corners = torus.corners()
    normals, _ = unit_normals(corners)
    polygons = cast_shadow(corners, normals, np.zeros(len(corners), bool), s, 0.25)
    lit = normals @ s > 0
    assert polygons.shape == (lit.sum(), 4, 3)          # nothing is below the ground: no clipping
    assert_allclose(polygons[..., 2], 0.25, atol=1e-12)
    # Each shadow corner is its facet corner moved along -S, never towards the light.
    moved = corners[lit] - polygons
    assert_allclose(np.cross(moved, s), 0.0, atol=1e-12)
    assert np.all(moved @ s >= -1e-12)


def test_two_sided_facet_casts_whichever_way_it_faces():
    # The unit square at z = 1 facing down (clockwise seen from above); light (0, -1, 1):
    # its shadow on z = 0 is the same square moved by +1 in y.
    square = np.array([[[0, 0, 1], [0, 1, 1], [1, 1, 1], [1, 0, 1]]], dtype=float)
    normals, _ = unit_normals(square)
    assert_allclose(normals, [[0, 0, -1]], atol=0)
    assert len(cast_shadow(square, normals, np.array([False]), SEED_S, 0.0)) == 0
    polygons = cast_shadow(square, normals, np.array([True]), SEED_S, 0.0)
    assert_allclose(polygons, [[[0, 1, 0], [0, 2, 0], [1, 2, 0], [1, 1, 0]]], atol=1e-15)


@pytest.mark.filterwarnings("error")
@pytest.mark.parametrize("direction", [(0, -1, 0), (1, 1, 0), (0, -1, -1), (0, 0, -1), (1, 0, 1e-9)])
def test_light_at_or_below_the_horizon_casts_nothing(direction):
    s = np.array(direction, float) / np.linalg.norm(direction)
    polygons = shadow_of(svgfacets.Sphere(meridians=24, parallels=12), s)
    assert polygons.ndim == 3 and len(polygons) == 0


@pytest.mark.filterwarnings("error")
def test_no_facets_cast_nothing():
    empty = np.zeros((0, 4, 3))
    assert len(cast_shadow(empty, np.zeros((0, 3)), np.zeros(0, bool), SEED_S, -1.0)) == 0


# --------------------------------------------------------------------------
# Shapes reaching below the ground

@pytest.mark.parametrize("radius, direction", [(1.0, SEED_S), (0.6, (0.5, 0.5, 1.0))])
def test_sphere_centred_on_the_ground_casts_its_upper_half(radius, direction):
    s = np.array(direction, float) / np.linalg.norm(direction)
    ground = -1.0
    sphere = svgfacets.Sphere(radius=radius, center=(0.0, 0.0, ground))
    polygons = shadow_of(sphere, s, ground)
    assert_allclose(polygons[..., 2], ground, atol=1e-12)
    area = sum(shoelace(loop) for loop in union_loops(polygons))
    # Half disc (light side) + half ellipse (far side).
    expected = math.pi * radius ** 2 / 2 * (1 + 1 / s[2])
    assert abs(area - expected) / expected < 0.005
    assert area < expected
    # Clearly not the whole ball's ellipse (what ignoring the ground would give).
    whole = math.pi * radius ** 2 / s[2]
    assert abs(area - expected) < 0.1 * (whole - expected)


def test_shape_wholly_below_the_ground_casts_nothing():
    sphere = svgfacets.Sphere(meridians=24, parallels=12, center=(0, 0, -5))
    polygons = shadow_of(sphere, SEED_S, -1.0)
    assert len(polygons) == 0


def test_facet_crossing_the_ground_casts_only_its_upper_part():
    # A vertical square x in [0, 1], z in [-1, 1] in the plane y = 0, facing the light
    # (0, -1, 1) / sqrt 2. Cut at the ground z = 0, its upper half z in [0, 1] falls
    # along -S to (x, z, 0): the unit square [0, 1] x [0, 1], area 1, by hand.
    square = np.array([[[0, 0, -1], [1, 0, -1], [1, 0, 1], [0, 0, 1]]], dtype=float)
    normals, _ = unit_normals(square)
    assert_allclose(normals, [[0, -1, 0]], atol=0)
    polygons = cast_shadow(square, normals, np.array([False]), SEED_S, 0.0)
    assert len(polygons) == 1
    assert_allclose(polygons[..., 2], 0.0, atol=1e-15)
    corners = {tuple(np.round(p, 12) + 0.0) for p in polygons[0, :, :2].tolist()}
    assert corners == {(0.0, 0.0), (0.0, 1.0), (1.0, 1.0), (1.0, 0.0)}
    assert_allclose(abs(shoelace(polygons[0, :, :2])), 1.0, rtol=1e-14)
    # Mixed batch: one facet crossing, one wholly above, one wholly below.
    above = square + [0, 0, 3]
    below = square - [0, 0, 3]
    batch = np.concatenate([square, above, below])
    polygons = cast_shadow(batch, np.repeat(normals, 3, axis=0), np.zeros(3, bool), SEED_S, 0.0)
    assert len(polygons) == 2
    assert sorted(round(abs(shoelace(p[:, :2])), 12) for p in polygons) == [1.0, 2.0]


# --------------------------------------------------------------------------
# The seed's dot grid

def seed_ombreportee(s, radius=1.0):
    """The seed's loops: for xx in [-1, 2), yy in [-1, 3) by 0.01 (accumulated), zz = -1."""
    sx, sy, sz = s
    shadowed = set()
    xx = -1.0
    while xx < 2.0:
        yy = -1.0
        while yy < 3.0:
            zz = -1.0
            q = -(sx * xx + sy * yy + sz * zz)
            if (xx + q * sx) ** 2 + (yy + q * sy) ** 2 + (zz + q * sz) ** 2 < radius * radius:
                shadowed.add((round((xx + 1) / 0.01), round((yy + 1) / 0.01)))
            yy += 0.01
        xx += 0.01
    return shadowed


def test_dot_grid_is_the_seeds_ombreportee():
    dots = dot_grid(SEED_S, (0, 0, 0), 1.0, -1.0)
    assert_allclose(dots[:, 2], -1.0, atol=0)
    got = {(round((x + 1) / 0.01), round((y + 1) / 0.01)) for x, y, _ in dots.tolist()}
    assert len(got) == len(dots)
    seed = seed_ombreportee(SEED_S)
    # Both grids agree except where a point sits on the ellipse to rounding.
    differ = got ^ seed
    for i, j in differ:
        x, y = -1 + 0.01 * i, -1 + 0.01 * j
        assert abs(x * x + (y - 1) ** 2 / 2 - 1) < 1e-9
    # By hand: the shadow is x^2 + (y - 1)^2 / 2 < 1, area pi sqrt 2.
    x, y = dots[:, 0], dots[:, 1]
    assert np.all(x * x + (y - 1) ** 2 / 2 < 1 + 1e-9)
    assert_allclose(len(dots) * 0.01 ** 2, math.pi * math.sqrt(2), rtol=0.01)


def test_dot_grid_agrees_with_the_polygon_shadow_except_near_the_boundary():
    loops = union_loops(shadow_of(svgfacets.Sphere()))
    xs, ys = np.arange(-1.0, 2.0, 0.01), np.arange(-1.0, 3.0, 0.01)
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    points = np.stack([gx.ravel(), gy.ravel()], axis=1)
    in_polygon = inside(loops, points)
    dots = dot_grid(SEED_S, (0, 0, 0), 1.0, -1.0)
    keys = np.rint((points + 1) / 0.01).astype(np.int64)
    dot_keys = {tuple(k) for k in np.rint((dots[:, :2] + 1) / 0.01).astype(np.int64).tolist()}
    in_dots = np.array([tuple(k) in dot_keys for k in keys.tolist()])
    # Distance (ground units) from each point's light line to the centre, minus R: the
    # polygonal shadow is within the ellipses of the sphere's in- and circumradius
    # (1 - 3e-4 and 1), so beyond a 2e-3 band both tests must agree.
    off_axis = np.sqrt(points[:, 0] ** 2 + (points[:, 1] - 1) ** 2 / 2)   # = |B + Q S| here
    far = np.abs(off_axis - 1.0) > 2e-3
    assert np.array_equal(in_polygon[far], in_dots[far])
    assert np.array_equal(in_dots[far], off_axis[far] < 1)
    # The band is thin and the shadowed fractions agree to its size.
    assert (~far).mean() < 0.01
    assert abs(in_polygon.mean() - in_dots.mean()) <= (~far).mean()
    assert in_dots.sum() > 40000
