"""Height fields ordered by their cells along the view (svgfacets/heightfield.py).

Independent answers: the given axes themselves (the lattice read off the
vertices), a brute-force depth test at sample points of the screen (at
each point, the facets that cover it by barycentric coordinates on screen,
their depths interpolated from their corners: the nearest must be drawn
last, and a facet said to overlap nothing must be alone there), and the
z-buffer oracle on the raster.
"""

from __future__ import annotations

import numpy as np
import pytest

import svgfacets as sf
from svgfacets.frame import prepare
from svgfacets.ordering import arrange

from helpers import wrong_pixels_against_zbuffer

X = np.array([-3.0, -2.2, -1.0, -0.6, 0.3, 1.5, 2.0, 3.1])       # uneven steps
Y = np.linspace(2.0, -2.0, 7)                                   # decreasing


def heights(noise=0.6, seed=3):
    rng = np.random.default_rng(seed)
    return 0.5 * np.sin(X)[None, :] * np.cos(Y)[:, None] + noise * rng.standard_normal((len(Y), len(X)))


def noisy(**params):
    return sf.surface(z=heights(), x=X, y=Y, color_by="z", **params)


# --------------------------------------------------------------------------
# Which grids are height fields


@pytest.mark.parametrize("axes", ["1d", "meshgrid", "reversed"])
def test_lattice_is_read_off_the_vertices(axes):
    z = heights()
    if axes == "1d":
        shape, xs, ys = sf.surface(z=z, x=X, y=Y), X, Y
    elif axes == "meshgrid":
        gx, gy = np.meshgrid(X, Y)
        shape, xs, ys = sf.surface(z=z, x=gx, y=gy), X, Y
    else:
        shape, xs, ys = sf.surface(z=z[:, ::-1], x=X[::-1], y=Y), X[::-1], Y
    lattice = shape.lattice
    assert lattice is not None
    np.testing.assert_array_equal(lattice.columns, xs)
    np.testing.assert_array_equal(lattice.rows, ys)
    # Every cell of a noisy grid is cut (not planar), along one diagonal or the other.
    assert np.all(lattice.diagonals != 0)


def test_holes_keep_the_lattice_and_a_missing_row_takes_a_place_between():
    z = heights()
    z[2, 3] = np.nan
    z[4, :] = np.nan                # a whole row of y missing
    lattice = sf.surface(z=z, x=X, y=Y).lattice
    assert lattice is not None
    np.testing.assert_array_equal(lattice.columns, X)
    assert lattice.rows[3] > lattice.rows[4] > lattice.rows[5]
    np.testing.assert_array_equal(np.delete(lattice.rows, 4), np.delete(Y, 4))


def test_grids_off_a_lattice_are_not_height_fields():
    gx, gy = np.meshgrid(X, Y)
    bent = gx + 0.1 * gy            # x varies along a column
    assert sf.surface(z=heights(), x=bent, y=gy).lattice is None
    folded = X.copy()
    folded[[2, 3]] = folded[[3, 2]]  # x not monotone
    assert sf.surface(z=heights(), x=folded, y=Y).lattice is None


def test_other_shapes_perspective_and_painter_use_their_own_orders():
    grid = noisy()
    with_sphere = sf.Scene([grid, sf.sphere(center=(0, 0, 3), radius=0.5, meridians=8, parallels=4)])
    assert "height field" not in arrange(prepare(with_sphere)).method
    perspective = sf.Scene([grid], camera=sf.Camera(projection="perspective"))
    assert "height field" not in arrange(prepare(perspective)).method
    assert arrange(prepare(sf.Scene([grid], order="painter"))).method.startswith("painter")
    assert arrange(prepare(sf.Scene([grid], order="exact"))).method.startswith("height field")


# --------------------------------------------------------------------------
# The order, against brute force


def drawn_in_order(scene, side=None):
    """The batch's polygons as drawn (free ones first, then the ordered ones), their screen
    corners and depths, and which were free (``side``: which batch, when the ground splits them)."""
    frame = prepare(scene)
    batches = arrange(frame).batches
    assert len(batches) == 1 or side is not None
    batch = batches[side or 0]
    assert batch.method.startswith("height field")
    corners = np.concatenate([batch.facets.corners[batch.free], batch.polygons])
    free = np.zeros(len(corners), bool)
    free[:int(batch.free.sum())] = True
    return frame.view.project(corners), frame.view.depth(corners), free


def brute_force_errors(screen, depth, free, samples=80):
    """Sample points where the nearest covering polygon is not the last drawn, or a free one is not alone.

    The triangles (0, t, t + 1) of each polygon (convex) cover a point by its
    barycentric coordinates (> 1e-6 from every edge); its depth there is
    the corners' depths interpolated by them. Points where two depths are
    within 1e-9 are left out (touching facets).
    """
    low, high = screen.reshape(-1, 2).min(axis=0), screen.reshape(-1, 2).max(axis=0)
    gx, gy = np.meshgrid(np.linspace(low[0], high[0], samples), np.linspace(low[1], high[1], samples))
    points = np.stack([gx.ravel(), gy.ravel()], axis=1)
    nearest_depth = np.full(len(points), np.inf)
    nearest = np.full(len(points), -1)
    last = np.full(len(points), -1)
    count = np.zeros(len(points), int)
    tie = np.zeros(len(points), bool)
    for polygon in range(len(screen)):
        covered = np.zeros(len(points), bool)
        at = np.full(len(points), np.nan)
        for a, b, c in ((0, t, t + 1) for t in range(1, screen.shape[1] - 1)):
            p, q, r = screen[polygon, [a, b, c]]
            area = (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
            if abs(area) < 1e-12:
                continue
            wq = ((points[:, 0] - p[0]) * (r[1] - p[1]) - (points[:, 1] - p[1]) * (r[0] - p[0])) / area
            wr = ((q[0] - p[0]) * (points[:, 1] - p[1]) - (q[1] - p[1]) * (points[:, 0] - p[0])) / area
            wp = 1 - wq - wr
            inside = (wp > 1e-6) & (wq > 1e-6) & (wr > 1e-6)
            d = wp * depth[polygon, a] + wq * depth[polygon, b] + wr * depth[polygon, c]
            at = np.where(inside & ~covered, d, at)
            covered |= inside
        tie |= covered & (np.abs(at - nearest_depth) < 1e-9)
        closer = covered & (at < nearest_depth)
        nearest_depth = np.where(closer, at, nearest_depth)
        nearest = np.where(closer, polygon, nearest)
        last = np.where(covered, polygon, last)
        count += covered
    wrong = (count > 0) & ~tie & (nearest != last)
    lonely = (count > 1) & free[np.maximum(last, 0)] | (count > 1) & free[np.maximum(nearest, 0)]
    return int(wrong.sum()), int(lonely.sum()), int((count > 1).sum())


VIEWS = [(30, 225), (30, 0), (30, 90), (30, 180), (30, 270), (45, 17), (45, 110), (45, 200), (45, 300),
         (89, 40), (90, 0), (8, 60), (0, 45), (-30, 225), (-60, 135), (-89, 10), (-90, 0)]


@pytest.mark.parametrize("params", [{}, {"rotate": (25, -40, 70), "center": (1, 2, 3)}, {"rotate": (90, 0, 0)}],
                         ids=["level", "rotated", "on its side"])
def test_the_nearest_facet_is_drawn_last_at_every_sample(params):
    z = heights()
    z[2, 3] = np.nan                # a hole
    shape = sf.surface(z=z, x=X, y=Y, color_by="z", **params)
    overlapping = 0
    for alpha, azimuth in VIEWS:
        scene = sf.Scene([shape], camera=sf.Camera(alpha=alpha, azimuth=azimuth))
        wrong, lonely, overlaps = brute_force_errors(*drawn_in_order(scene))
        assert (wrong, lonely) == (0, 0), (alpha, azimuth)
        overlapping += overlaps
    assert overlapping > 10_000     # the views do fold the noisy grid over itself


def test_pieces_cut_at_the_ground_keep_their_facets_places():
    shape = noisy()
    ground = sf.Ground(z=0.1, corners=((-4, -4), (4, -4), (4, 4), (-4, 4)))
    overlapping = 0
    for alpha, azimuth in VIEWS[::2]:
        scene = sf.Scene([shape], ground=ground, camera=sf.Camera(alpha=alpha, azimuth=azimuth))
        for side in range(len(arrange(prepare(scene)).batches)):
            wrong, lonely, overlaps = brute_force_errors(*drawn_in_order(scene, side))
            assert (wrong, lonely) == (0, 0), (alpha, azimuth, side)
            overlapping += overlaps
    assert overlapping > 5_000


def test_a_reversed_order_is_caught_by_the_brute_force():
    screen, depth, free = drawn_in_order(sf.Scene([noisy()], camera=sf.Camera(alpha=30, azimuth=0)))
    ordered = np.flatnonzero(~free)
    turned = np.concatenate([np.flatnonzero(free), ordered[::-1]])
    assert brute_force_errors(screen[turned], depth[turned], free[turned])[0] > 100


def test_over_the_pair_budget_the_order_stays_exact():
    scene = sf.Scene([noisy()], camera=sf.Camera(alpha=30, azimuth=0), pair_budget=10)
    method = arrange(prepare(scene)).method
    assert method.startswith("height field") and "pair budget" in method
    wrong, lonely, _ = brute_force_errors(*drawn_in_order(scene))
    assert (wrong, lonely) == (0, 0)


# --------------------------------------------------------------------------
# On the raster


@pytest.mark.parametrize("alpha, azimuth", [(30, 0), (10, 45), (-35, 200)])
def test_no_wrong_pixel_against_the_zbuffer(alpha, azimuth):
    scene = sf.Scene([noisy()], camera=sf.Camera(alpha=alpha, azimuth=azimuth),
                     canvas=sf.Canvas(width=200, height=150))
    assert arrange(prepare(scene)).method.startswith("height field")
    wrong, checked = wrong_pixels_against_zbuffer(scene)
    assert checked > 1000
    assert wrong == 0


@pytest.mark.parametrize("z, azimuth", [([[2.0, 0.0], [0.0, 2.0]], 135), ([[2.0, 0.0], [0.0, 2.0]], 315),
                                        ([[0.0, 2.0], [2.0, 0.0]], 135), ([[0.0, 2.0], [2.0, 0.0]], 315)])
def test_the_two_triangles_of_a_folded_cell_far_one_first(z, azimuth):
    # One cell, high at two opposite corners (a ridge) or low there (a valley),
    # cut along the diagonal from (0, 0) to (1, 1): its two triangles fold;
    # seen low across the fold, one hides part of the other.
    ridge = sf.surface(z=z, x=[0, 1], y=[0, 1])
    assert ridge.lattice.diagonals.tolist() == [[1]]
    scene = sf.Scene([ridge], camera=sf.Camera(alpha=10, azimuth=azimuth))
    screen, depth, free = drawn_in_order(scene)
    assert len(screen) == 2 and not free.any()          # they overlap on screen
    wrong, _, overlaps = brute_force_errors(screen, depth, free)
    assert overlaps > 100 and wrong == 0
    assert brute_force_errors(screen[::-1], depth[::-1], free)[0] > 100
