"""shapes.py: the sphere and torus grids against the seed's own numbering and formulas.

References: the seed's point loops and facet corner indices rebuilt in plain
Python, the analytic areas 4 pi R^2 and 4 pi^2 R r, the exact area of the
inscribed polyhedra summed trapezoid by trapezoid from their side lengths,
and rotation matrices built by Rodrigues' formula.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from svgfacets import Sphere, Torus
from svgfacets.geometry import newell, unit_normals


# --------------------------------------------------------------------------
# The seed's loops, verbatim in Python

def seed_sphere_points(N, NN, R, ll):
    """Seed: phi = 0; for i < N { lambda = -pi/2 + ll; for j <= NN { x[k] = ...; lambda += dl } phi += dp }."""
    x, y, z = [], [], []
    phi, dp, dl = 0.0, 2.0 * math.pi / N, (math.pi - 2.0 * ll) / NN
    for _ in range(N):
        lam = -math.pi / 2.0 + ll
        for _ in range(NN + 1):
            x.append(R * math.cos(lam) * math.cos(phi))
            y.append(R * math.cos(lam) * math.sin(phi))
            z.append(R * math.sin(lam))
            lam += dl
        phi += dp
    return np.array([x, y, z]).T


def seed_sphere_facets(N, NN, R, ll):
    """Corners of the seed's facets, in k order: quads, then north-pole triangles."""
    p = seed_sphere_points(N, NN, R, ll)
    NNN = N * (NN + 1)
    pole = np.array([0.0, 0.0, R])     # seed writes (0, 0, 1): its slip, true for R = 1 only
    quads, triangles = [], []
    for k in range(NNN):
        if (k + 1) % (NN + 1) != 0:
            quads.append([p[k], p[(k + NN + 1) % NNN], p[(k + NN + 2) % NNN], p[k + 1]])
        else:
            triangles.append([p[k], p[(k + NN + 1) % NNN], pole, pole])
    return np.array(quads), np.array(triangles), p


def seed_torus_points(N, NN, R, r):
    x, y, z = [], [], []
    phi, d, dd = 0.0, 2.0 * math.pi / N, 2.0 * math.pi / NN
    for _ in range(N):
        theta = 0.0
        for _ in range(NN):
            x.append((R + r * math.cos(theta)) * math.cos(phi))
            y.append((R + r * math.cos(theta)) * math.sin(phi))
            z.append(r * math.sin(theta))
            theta += dd
        phi += d
    return np.array([x, y, z]).T


def seed_torus_facets(N, NN, R, r):
    """Facet k: k, (k+NN) % NNN, the diagonal grid point, k+1 (or k+1-NN at the seam)."""
    p = seed_torus_points(N, NN, R, r)
    NNN = N * NN

    def up(k):   # seed: k + 1, or k + 1 - NN when k % NN == NN - 1
        return k + 1 - NN if k % NN == NN - 1 else k + 1

    facets = []
    for k in range(NNN):
        right = (k + NN) % NNN
        facets.append([p[k], p[right], p[up(right)], p[up(k)]])
    return np.array(facets)


def rodrigues(axis, degrees):
    k = np.asarray(axis, float) / np.linalg.norm(axis)
    t = math.radians(degrees)
    cross = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(t) * cross + (1 - math.cos(t)) * cross @ cross


def turn(rx, ry, rz):
    return rodrigues([0, 0, 1], rz) @ rodrigues([0, 1, 0], ry) @ rodrigues([1, 0, 0], rx)


# --------------------------------------------------------------------------
# Grids equal the seed's numbering

@pytest.mark.parametrize("cap", [10.0, 3.0])
def test_sphere_grid_equals_seed_numbering(cap):
    N, NN, R = 8, 5, 1.7
    quads, north, _ = seed_sphere_facets(N, NN, R, math.radians(cap))
    corners = Sphere(radius=R, meridians=N, parallels=NN, cap=cap).corners()
    assert corners.shape == (N * (NN + 2), 4, 3)
    # Layout: the N * NN quads in the seed's k order, then the N north triangles,
    # then the N south triangles (the seed leaves the south cap open).
    assert_allclose(corners[: N * NN], quads, atol=1e-12)
    assert_allclose(corners[N * NN: N * (NN + 1)], north, atol=1e-12)


def test_sphere_default_cap_is_half_a_latitude_step():
    # cap = l with dl = (pi - 2 l) / NN = 2 l  <=>  l = pi / (2 (NN + 1)).
    N, NN = 8, 5
    quads, north, _ = seed_sphere_facets(N, NN, 1.0, math.pi / (2 * (NN + 1)))
    corners = Sphere(meridians=N, parallels=NN).corners()
    assert_allclose(corners[: N * NN], quads, atol=1e-12)
    assert_allclose(corners[N * NN: N * (NN + 1)], north, atol=1e-12)
    # The polar triangles' apex is one cap away from the last ring: as tall as half a band.
    last_ring = quads[NN - 1, 3]
    assert_allclose(math.degrees(math.asin(last_ring[2])), 90 - 90 / (NN + 1), atol=1e-12)


def test_sphere_south_cap_closes_on_the_south_pole():
    N, NN, R, cap = 8, 5, 1.7, 10.0
    _, _, p = seed_sphere_facets(N, NN, R, math.radians(cap))
    south = Sphere(radius=R, meridians=N, parallels=NN, cap=cap).corners()[N * (NN + 1):]
    NNN = N * (NN + 1)
    for i in range(N):
        k = i * (NN + 1)                      # first point of meridian i
        expected = [p[(k + NN + 1) % NNN], p[k], [0, 0, -R], [0, 0, -R]]
        assert_allclose(south[i], expected, atol=1e-12)


def test_torus_grid_equals_seed_numbering():
    N, NN, R, r = 12, 6, 1.3, 0.45
    expected = seed_torus_facets(N, NN, R, r)
    corners = Torus(major_radius=R, minor_radius=r, steps=(N, NN)).corners()
    assert corners.shape == (N * NN, 4, 3)
    assert_allclose(corners, expected, atol=1e-12)


def test_facet_counts():
    for N, NN in [(3, 1), (8, 5), (150, 150)]:
        s = Sphere(meridians=N, parallels=NN)
        assert s.facet_count() == N * (NN + 2) == len(s.corners())
    for N, NN in [(3, 3), (12, 6), (96, 48)]:
        t = Torus(steps=(N, NN))
        assert t.facet_count() == N * NN == len(t.corners())


# --------------------------------------------------------------------------
# Orientation and closedness

SHAPES = [
    Sphere(meridians=24, parallels=12),
    Sphere(radius=2.5, meridians=7, parallels=3, cap=20.0),
    Sphere(meridians=150, parallels=150),
    Torus(steps=(24, 12)),
    Torus(major_radius=2.0, minor_radius=0.3, steps=(7, 3)),
    Torus(steps=(96, 48)),
]


def tube_centre_point(points, major_radius):
    """Nearest point of the torus's centre circle (radius R in z = 0) to each point."""
    horizontal = points * [1, 1, 0]
    return major_radius * horizontal / np.linalg.norm(horizontal, axis=-1, keepdims=True)


@pytest.mark.parametrize("shape", SHAPES, ids=lambda s: f"{s.kind}{s.facet_count()}")
def test_normals_point_outwards(shape):
    corners = shape.corners()
    normals, areas = unit_normals(corners)
    assert np.all(areas > 0)
    centroids = corners.mean(axis=1)
    if isinstance(shape, Sphere):
        away = centroids - np.asarray(shape.center)
    else:
        away = centroids - tube_centre_point(centroids, shape.major_radius)
    cosine = np.einsum("ij,ij->i", normals, away / np.linalg.norm(away, axis=1, keepdims=True))
    assert np.all(cosine > 0), cosine.min()
    if shape.facet_count() > 1000:          # fine tessellation: normal ~ radial direction
        assert np.all(cosine > 0.99), cosine.min()


@pytest.mark.parametrize("shape", SHAPES, ids=lambda s: f"{s.kind}{s.facet_count()}")
def test_closed_surface_area_vectors_sum_to_zero(shape):
    vectors = newell(shape.corners())
    total_area = np.linalg.norm(vectors, axis=1).sum()
    assert_allclose(vectors.sum(axis=0), 0.0, atol=1e-12 * total_area)


@pytest.mark.parametrize("shape", [Sphere(meridians=8, parallels=5), Torus(steps=(12, 6))],
                         ids=["sphere", "torus"])
def test_closed_surface_every_edge_has_its_reverse(shape):
    # Watertight and consistently oriented: each directed edge a -> b (a != b) is
    # matched by exactly one b -> a, corners being bit-identical copies.
    corners = shape.corners()
    edges = {}
    for facet in corners.tolist():
        for a, b in zip(facet, facet[1:] + facet[:1]):
            if a != b:
                edges[(tuple(a), tuple(b))] = edges.get((tuple(a), tuple(b)), 0) + 1
    assert all(count == 1 for count in edges.values())
    assert all((b, a) in edges for a, b in edges)


# --------------------------------------------------------------------------
# Areas

def sphere_polyhedron_area(N, NN, R, cap_deg):
    """Exact area of the inscribed UV polyhedron: isosceles trapezoids and polar triangles."""
    half = math.sin(math.pi / N)                 # half chord of a ring of radius 1, angle 2 pi / N
    inward = math.cos(math.pi / N)               # distance of that chord's midpoint, same ring
    l = math.radians(cap_deg)
    lat = [-math.pi / 2 + l + j * (math.pi - 2 * l) / NN for j in range(NN + 1)]
    total = 0.0
    for a, b in zip(lat, lat[1:]):
        width_a, width_b = 2 * R * math.cos(a) * half, 2 * R * math.cos(b) * half
        height = math.hypot(R * inward * (math.cos(a) - math.cos(b)), R * (math.sin(b) - math.sin(a)))
        total += N * (width_a + width_b) / 2 * height
    # Two polar fans (symmetric): base = chord of the last ring, apex = pole.
    top = lat[-1]
    height = math.hypot(R * inward * math.cos(top), R * (1 - math.sin(top)))
    total += 2 * N * (2 * R * math.cos(top) * half) * height / 2
    return total


def torus_polyhedron_area(N, NN, R, r):
    half, inward = math.sin(math.pi / N), math.cos(math.pi / N)
    total = 0.0
    for j in range(NN):
        a, b = 2 * math.pi * j / NN, 2 * math.pi * (j + 1) / NN
        rho_a, rho_b = R + r * math.cos(a), R + r * math.cos(b)
        height = math.hypot(inward * (rho_b - rho_a), r * (math.sin(b) - math.sin(a)))
        total += N * (2 * rho_a * half + 2 * rho_b * half) / 2 * height
    return total


@pytest.mark.parametrize("N, NN, R, cap", [(8, 5, 1.0, 10.0), (24, 12, 2.0, None), (150, 150, 1.0, None)])
def test_sphere_area_equals_inscribed_polyhedron(N, NN, R, cap):
    shape = Sphere(radius=R, meridians=N, parallels=NN, cap=cap)
    area = unit_normals(shape.corners())[1].sum()
    assert_allclose(area, sphere_polyhedron_area(N, NN, R, shape.cap_degrees), rtol=1e-12)


@pytest.mark.parametrize("N, NN, R, r", [(12, 6, 1.0, 0.4), (96, 48, 1.0, 0.4), (9, 5, 3.0, 1.2)])
def test_torus_area_equals_inscribed_polyhedron(N, NN, R, r):
    area = unit_normals(Torus(major_radius=R, minor_radius=r, steps=(N, NN)).corners())[1].sum()
    assert_allclose(area, torus_polyhedron_area(N, NN, R, r), rtol=1e-12)


def test_sphere_area_converges_to_4_pi_r2_from_below():
    R = 1.3
    exact = 4 * math.pi * R ** 2
    errors = []
    for n in (8, 16, 32, 64, 150):
        area = unit_normals(Sphere(radius=R, meridians=n, parallels=n).corners())[1].sum()
        assert area < exact
        errors.append((exact - area) / exact)
    assert all(b < a for a, b in zip(errors, errors[1:])), errors
    assert errors[-1] < 1e-3


def test_torus_area_converges_to_4_pi2_rr_from_below():
    R, r = 1.0, 0.4
    exact = 4 * math.pi ** 2 * R * r
    errors = []
    for n in (6, 12, 24, 48, 96):
        area = unit_normals(Torus(major_radius=R, minor_radius=r, steps=(2 * n, n)).corners())[1].sum()
        assert area < exact
        errors.append((exact - area) / exact)
    assert all(b < a for a, b in zip(errors, errors[1:])), errors
    assert errors[-1] < 1e-3


# --------------------------------------------------------------------------
# rotate / center

@pytest.mark.parametrize("make", [
    lambda **kw: Sphere(meridians=9, parallels=4, **kw),
    lambda **kw: Torus(steps=(10, 5), **kw),
], ids=["sphere", "torus"])
def test_rotate_then_center_moves_the_shape(make):
    center, angles = (0.5, -1.25, 2.0), (20.0, -35.0, 110.0)
    base = make().corners()
    moved = make(center=center, rotate=angles).corners()
    expected = base @ turn(*angles).T + np.array(center)
    assert_allclose(moved, expected, atol=1e-12)
    assert_allclose(make(center=center).corners(), base + np.array(center), atol=0)
    # Rotating about the origin keeps every corner's distance to the centre.
    assert_allclose(np.linalg.norm(make(rotate=angles).corners(), axis=-1),
                    np.linalg.norm(base, axis=-1), rtol=1e-12)


def test_moved_shapes_stay_outward_and_closed():
    sphere = Sphere(meridians=12, parallels=6, center=(3, -2, 1), rotate=(30, 60, 90))
    normals, _ = unit_normals(sphere.corners())
    away = sphere.corners().mean(axis=1) - np.array(sphere.center)
    assert np.all(np.einsum("ij,ij->i", normals, away) > 0)
    torus = Torus(steps=(16, 8), center=(1, 2, 3), rotate=(90, 0, 45))
    corners = torus.corners()
    # Back to the torus's own frame: p_local = M^T (p - c).
    local = (corners - np.array(torus.center)) @ turn(*torus.rotate)
    normals_local = unit_normals(local)[0]
    centroids = local.mean(axis=1)
    away = centroids - tube_centre_point(centroids, torus.major_radius)
    assert np.all(np.einsum("ij,ij->i", normals_local, away) > 0)
    assert_allclose(newell(corners).sum(axis=0), 0.0, atol=1e-12)
