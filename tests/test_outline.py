"""outline.py: union loops by edge cancellation, checked by winding numbers and areas.

References: cell counts and perimeters of unit-cell sets, winding numbers
computed edge by edge in plain Python (Sunday's crossing rule), and the
number of input polygons covering a sample point.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from svgfacets import outline
from svgfacets.outline import union
from helpers import monotone_chain

FEW = settings(max_examples=40, deadline=None)


# --------------------------------------------------------------------------
# Plain-Python references

def loops_of(result):
    points, starts, groups = result
    loops = [points[starts[i]:starts[i + 1]].tolist() for i in range(len(starts) - 1)]
    return loops, list(np.asarray(groups).tolist())


def signed_area2(loop):
    """Twice the signed area (shoelace, positive = counter-clockwise with y up), exact ints."""
    return sum(int(x0) * int(y1) - int(x1) * int(y0)
               for (x0, y0), (x1, y1) in zip(loop, loop[1:] + loop[:1]))


def winding(loops, px, py):
    """Winding number of all loops around (px, py)."""
    total = 0
    for loop in loops:
        for (x0, y0), (x1, y1) in zip(loop, loop[1:] + loop[:1]):
            side = (x1 - x0) * (py - y0) - (px - x0) * (y1 - y0)
            if y0 <= py < y1 and side > 0:
                total += 1
            elif y1 <= py < y0 and side < 0:
                total -= 1
    return total


def cell(i, j, reverse=False):
    square = [[i, j], [i + 1, j], [i + 1, j + 1], [i, j + 1]]
    return square[::-1] if reverse else square


def as_array(polygons):
    return np.array(polygons, dtype=np.int64).reshape(len(polygons), -1, 2)


# --------------------------------------------------------------------------
# Unit cells

cells = st.sets(st.tuples(st.integers(0, 6), st.integers(0, 6)), min_size=1, max_size=30)


@FEW
@given(cells, st.data())
def test_union_of_unit_cells(chosen, data):
    chosen = sorted(chosen)
    reversed_ = data.draw(st.lists(st.booleans(), min_size=len(chosen), max_size=len(chosen)))
    polygons = as_array([cell(i, j, r) for (i, j), r in zip(chosen, reversed_)])
    loops, groups = loops_of(union(polygons))
    assert groups == [0] * len(loops)
    # Area: the summed signed area of the loops is the number of cells.
    assert sum(signed_area2(loop) for loop in loops) == 2 * len(chosen)
    # Closed loops of unit, axis-aligned steps (including the closing step).
    for loop in loops:
        assert len(loop) >= 4
        for (x0, y0), (x1, y1) in zip(loop, loop[1:] + loop[:1]):
            assert abs(x1 - x0) + abs(y1 - y0) == 1
    # Exactly the boundary edges survive: 4 per cell minus 2 per shared side.
    shared = sum((i + 1, j) in chosen for i, j in chosen) + sum((i, j + 1) in chosen for i, j in chosen)
    assert sum(len(loop) for loop in loops) == 4 * len(chosen) - 2 * shared
    # Nonzero fill of the loops is exactly the chosen cells, winding 1.
    inside = set(chosen)
    for i in range(-1, 8):
        for j in range(-1, 8):
            assert winding(loops, i + 0.5, j + 0.5) == (1 if (i, j) in inside else 0)


def test_ring_has_outer_and_inner_loops_of_opposite_orientation():
    ring = [(i, j) for i in range(3) for j in range(3) if (i, j) != (1, 1)]
    loops, _ = loops_of(union(as_array([cell(i, j) for i, j in ring])))
    assert len(loops) == 2
    assert sorted(signed_area2(loop) for loop in loops) == [-2, 18]     # outer 9, hole -1
    assert winding(loops, 1.5, 1.5) == 0
    assert winding(loops, 0.5, 1.5) == 1


@pytest.mark.parametrize("square", [cell(0, 0), cell(0, 0, reverse=True)])
def test_orientation_is_normalised(square):
    loops, _ = loops_of(union(as_array([square])))
    assert len(loops) == 1 and signed_area2(loops[0]) == 2
    assert sorted(map(tuple, loops[0])) == [(0, 0), (0, 1), (1, 0), (1, 1)]


@pytest.mark.parametrize("pair", [
    [cell(0, 0), cell(0, 0)],
    [cell(0, 0), cell(0, 0, reverse=True)],
])
def test_identical_polygons_give_winding_two(pair):
    loops, _ = loops_of(union(as_array(pair)))
    assert sum(signed_area2(loop) for loop in loops) == 4
    assert sum(len(loop) for loop in loops) == 8                # two loops, or one loop twice
    assert winding(loops, 0.5, 0.5) == 2
    assert winding(loops, 1.5, 0.5) == 0


def test_groups_never_cancel_each_other():
    loops, groups = loops_of(union(as_array([cell(0, 0), cell(0, 0)]), np.array([0, 1])))
    assert groups == [0, 1]
    assert [signed_area2(loop) for loop in loops] == [2, 2]
    # Adjacent cells: one loop of 6 edges in one group, two loops of 4 in two groups.
    adjacent = as_array([cell(0, 0), cell(1, 0)])
    loops, groups = loops_of(union(adjacent))
    assert [len(loop) for loop in loops] == [6] and groups == [0]
    loops, groups = loops_of(union(adjacent, np.array([3, 1])))
    assert [len(loop) for loop in loops] == [4, 4] and groups == [1, 3]   # sorted by group
    # Loops come grouped and sorted by group, whatever the input order.
    polygons = as_array([cell(5, 5), cell(0, 0), cell(2, 0), cell(1, 0)])
    loops, groups = loops_of(union(polygons, np.array([2, 0, 1, 0])))
    assert groups == sorted(groups) == [0, 1, 2]
    assert [signed_area2(loop) for loop in loops] == [4, 2, 2]


def test_total_union_of_all_groups():
    polygons = as_array([cell(0, 0), cell(1, 0), cell(0, 1), cell(5, 5)])
    per_group, everything = union(polygons, np.array([0, 1, 1, 2])), union(polygons)
    loops, groups = loops_of(per_group)
    assert groups == [0, 1, 2]
    all_loops, all_groups = loops_of(everything)
    plain, _ = loops_of(union(polygons))
    assert sorted(signed_area2(loop) for loop in all_loops) == sorted(signed_area2(loop) for loop in plain)
    assert sum(len(loop) for loop in all_loops) == 8 + 4        # L-shape + lone cell
    assert all_groups == [0, 0]


@pytest.mark.parametrize("degenerate", [
    [[3, 4]] * 4,                                    # a point
    [[0, 0], [1, 1], [2, 2], [3, 3]],                # collinear
    [[0, 0], [2, 0], [1, 0], [0, 0]],                # collinear, folding back
    [[0, 0], [5, 0], [5, 0], [0, 0]],                # a segment there and back
])
def test_degenerate_polygons_are_dropped(degenerate):
    points, starts, groups = union(as_array([degenerate]))
    assert len(points) == 0 and starts.tolist() == [0] and len(groups) == 0
    loops, _ = loops_of(union(as_array([degenerate, cell(10, 10)])))
    assert len(loops) == 1 and signed_area2(loops[0]) == 2


def test_empty_input():
    points, starts, groups = union(np.zeros((0, 4, 2), np.int64))
    assert points.shape == (0, 2) and starts.tolist() == [0] and len(groups) == 0


def test_coordinates_too_wide_for_one_int64_key():
    # Spans of ~4e9 in x and y (product > 2**62) take the slower vertex-id path.
    big = 10 ** 9
    polygons = as_array([
        [[0, 0], [big, 0], [big, big], [0, big]],
        [[big, 0], [2 * big, 0], [2 * big, big], [big, big]],
        [[3 * big, 3 * big], [4 * big, 3 * big], [4 * big, 4 * big], [3 * big, 4 * big]],
    ])
    loops, _ = loops_of(union(polygons))
    assert sorted(len(loop) for loop in loops) == [4, 6]
    assert sum(signed_area2(loop) for loop in loops) == 2 * 3 * big * big


# --------------------------------------------------------------------------
# General polygons: the winding number is the number of covering polygons

triangle = st.lists(st.tuples(st.integers(0, 9), st.integers(0, 9)), min_size=3, max_size=3)


def covers(polygon, px, py):
    return abs(winding([polygon], px, py))


def on_an_edge(polygons, px100, py100):
    """Exact test (coordinates times 100) of a sample point lying on a polygon edge's line segment."""
    for t in polygons:
        for (x0, y0), (x1, y1) in zip(t, t[1:] + t[:1]):
            x0, y0, x1, y1 = 100 * x0, 100 * y0, 100 * x1, 100 * y1
            if (x1 - x0) * (py100 - y0) == (px100 - x0) * (y1 - y0) and \
                    min(x0, x1) <= px100 <= max(x0, x1) and min(y0, y1) <= py100 <= max(y0, y1):
                return True
    return False


@FEW
@given(st.lists(triangle, min_size=1, max_size=8))
def test_winding_equals_number_of_covering_polygons(triangles):
    quads = [t + [t[-1]] for t in triangles]              # triangles written as quads
    loops, _ = loops_of(union(as_array(quads)))
    for i in range(10):
        for j in range(10):
            if on_an_edge(quads, 100 * i + 37, 100 * j + 71):
                continue
            px, py = i + 0.37, j + 0.71
            assert winding(loops, px, py) == sum(covers(t, px, py) for t in quads)
    area2 = sum(abs(signed_area2(t)) for t in quads)
    assert sum(signed_area2(loop) for loop in loops) == area2


# --------------------------------------------------------------------------
# hull (the convex shortcut for one convex shape's silhouette)


@pytest.mark.skipif(not hasattr(outline, "hull"), reason="outline.hull not present")
@FEW
@given(st.lists(st.tuples(st.integers(-50, 50), st.integers(-50, 50)), min_size=3, max_size=60))
def test_hull_matches_monotone_chain(points):
    expected = monotone_chain(points)
    if len(expected) < 3:
        return
    got = outline.hull(np.array(points, dtype=np.int64)).tolist()
    assert sorted(map(tuple, got)) == sorted(expected)
    # In order around the hull: same area as the reference polygon.
    assert abs(signed_area2(got)) == abs(signed_area2([list(p) for p in expected]))
