"""ordering.py: the painter's order and back-face culling against the seed's own loops.

References: the seed's O(n^2) exchange sort (``b[i] = i; for i < NNN - 1,
for j > i: if dist[b[j]] > dist[b[i]] swap``) run in plain Python, a
``sorted`` with an explicit (key, index) tie rule, a per-facet loop for
``N . O > 0``, and the seed's visibility test ``dist[k] < 0`` on the sphere.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from svgfacets import Sphere, Torus
from svgfacets.geometry import unit_normals
from svgfacets.ordering import cull, painter

FEW = settings(max_examples=40, deadline=None)

A45 = math.radians(45)
SEED_EYE = np.array([-math.cos(A45) / math.sqrt(2), -math.cos(A45) / math.sqrt(2), math.sin(A45)])
C45 = math.sqrt(2) * math.tan(A45)


def seed_exchange_sort(dist):
    """The seed's listing, verbatim."""
    NNN = len(dist)
    b = list(range(NNN))
    for i in range(NNN - 1):
        for j in range(i + 1, NNN):
            if dist[b[j]] > dist[b[i]]:
                b[i], b[j] = b[j], b[i]
    return b


def seed_dist(points):
    return [x + y - C45 * z for x, y, z in points.tolist()]


# --------------------------------------------------------------------------
# painter

@FEW
@given(st.lists(st.floats(-1e6, 1e6), min_size=1, max_size=60, unique=True))
def test_painter_equals_seed_exchange_sort_on_distinct_keys(keys):
    order = painter(np.array(keys))
    assert order.tolist() == seed_exchange_sort(keys)


def test_painter_equals_seed_exchange_sort_on_random_keys():
    rng = np.random.default_rng(3)
    for n in (2, 17, 50):
        keys = rng.normal(size=n)
        assert len(set(keys.tolist())) == n
        assert painter(keys).tolist() == seed_exchange_sort(keys.tolist())


def test_painter_on_the_seed_torus_corner_dist():
    # The seed sorts torus facets by dist of their corner k, dist = x + y - c z.
    # The seed's torus is symmetric in x <-> y, so its dists have exact ties; a small
    # turn about z (7 degrees) removes them without changing anything else.
    torus = Torus(steps=(12, 6), rotate=(0, 0, 7))
    dist = seed_dist(torus.corners()[:, 0])
    assert len(set(dist)) == len(dist) == 72
    assert painter(np.array(dist)).tolist() == seed_exchange_sort(dist)


def test_painter_on_the_untouched_seed_torus_agrees_up_to_ties():
    dist = seed_dist(Torus(steps=(12, 6)).corners()[:, 0])
    assert len(set(dist)) < len(dist)                 # ties do occur here
    order = painter(np.array(dist)).tolist()
    seed = seed_exchange_sort(dist)
    # Same sequence of keys (both back to front), the same facets, ties by index.
    assert [dist[i] for i in order] == [dist[i] for i in seed]
    assert sorted(order) == list(range(len(dist)))
    for a, b in zip(order, order[1:]):
        if dist[a] == dist[b]:
            assert a < b


@FEW
@given(st.lists(st.integers(-5, 5), max_size=80))
def test_painter_is_a_stable_permutation_by_decreasing_key(keys):
    order = painter(np.array(keys, dtype=float))
    assert order.dtype == np.int64
    assert sorted(order.tolist()) == list(range(len(keys)))
    assert order.tolist() == sorted(range(len(keys)), key=lambda i: (-keys[i], i))


def test_painter_does_not_modify_its_input_and_is_deterministic():
    keys = np.array([3.0, 1.0, 3.0, 2.0, 1.0])
    before = keys.copy()
    assert painter(keys).tolist() == [0, 2, 3, 1, 4]
    assert painter(keys).tolist() == [0, 2, 3, 1, 4]
    assert np.array_equal(keys, before)
    assert painter(np.zeros(0)).tolist() == []


# --------------------------------------------------------------------------
# cull

def test_cull_keeps_exactly_the_front_facets_of_closed_shapes():
    rng = np.random.default_rng(11)
    normals = rng.normal(size=(500, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    eye = np.array([0.3, -0.5, 0.8])
    eye /= np.linalg.norm(eye)
    closed = rng.random(500) < 0.7
    keep = cull(normals, eye, closed)
    for k in range(500):
        facing = sum(normals[k, i] * eye[i] for i in range(3)) > 0
        assert keep[k] == (facing or not closed[k]), k
    assert cull(normals, eye, np.ones(500, bool)).sum() == sum(
        1 for n in normals.tolist() if sum(a * b for a, b in zip(n, eye.tolist())) > 0)
    assert cull(normals, eye, np.zeros(500, bool)).all()


def test_cull_drops_edge_on_and_zero_normals_of_closed_shapes():
    eye = np.array([0.0, 0.0, 1.0])
    normals = np.array([[1.0, 0, 0], [0, 0, 0], [0, 0, 1.0], [0, 0, -1.0]])
    assert cull(normals, eye, np.ones(4, bool)).tolist() == [False, False, True, False]
    assert cull(normals, eye, np.zeros(4, bool)).tolist() == [True, True, True, True]


@pytest.mark.parametrize("N, NN", [(150, 150), (24, 12), (7, 3)])
def test_cull_agrees_with_the_seeds_dist_test_on_the_sphere(N, NN):
    """The seed keeps facet k when dist[k] = x + y - c z < 0 at its corner k.

    For a sphere at the origin dist(p) is a positive multiple of -p . O, so the
    test says "corner k lies on the visible hemisphere", while cull tests the
    facet's own normal. A facet whose corners all lie strictly on one side has a
    normal on that side too (its circumcentre direction is inside its corners'
    spread), so the two may disagree only on facets straddling the silhouette.
    """
    sphere = Sphere(meridians=N, parallels=NN)
    corners = sphere.corners()
    normals, _ = unit_normals(corners)
    keep = cull(normals, SEED_EYE, np.ones(len(corners), bool))
    dist = np.array([seed_dist(facet) for facet in corners])      # (n, 4): every corner's dist
    seed_keep = dist[:, 0] < 0                                     # seed: corner k (the first)
    straddles = (dist.min(axis=1) < 1e-9) & (dist.max(axis=1) > -1e-9)
    disagree = keep != seed_keep
    assert not np.any(disagree & ~straddles)
    # The straddling band is a thin ring: O(N + NN) facets out of N (NN + 2).
    assert straddles.sum() <= 4 * (N + NN + 2)
    assert abs(int(keep.sum()) - len(corners) / 2) <= straddles.sum()


# --------------------------------------------------------------------------
# Overlapping pairs: the grid of cells finds what all pairs would


def _all_pairs(screen, slack):
    """Every pair (i < j) checked directly: boxes, then the separating axes (O(n^2), small n)."""
    from svgfacets.pairs import separated
    n = len(screen)
    i, j = np.triu_indices(n, 1)
    low, high = screen.min(axis=1), screen.max(axis=1)
    near = np.all((low[i] < high[j] - slack) & (low[j] < high[i] - slack), axis=1)
    i, j = i[near], j[near]
    keep = ~separated(screen[i], screen[j], slack) & ~separated(screen[j], screen[i], slack)
    return set(zip(i[keep].tolist(), j[keep].tolist()))


@pytest.mark.parametrize("seed", range(6))
def test_overlap_pairs_equal_all_pairs_checked_directly(seed):
    from svgfacets.pairs import overlap_pairs
    rng = np.random.default_rng(seed)
    n = 300
    centre = rng.uniform(0, 200, (n, 1, 2))
    # mostly small facets, a few long and a few huge ones, integer and float corners
    size = np.where(rng.random((n, 1, 1)) < 0.9, rng.uniform(1, 8, (n, 1, 1)), rng.uniform(20, 150, (n, 1, 1)))
    angle = rng.uniform(0, 2 * np.pi, (n, 1)) + np.array([0, 1.7, 3.1, 4.6])
    quads = centre + size * np.stack([np.cos(angle), np.sin(angle) * rng.uniform(0.05, 1, (n, 1))], axis=-1)
    if seed % 2:
        quads = np.rint(quads * 10)
    a, b = overlap_pairs(quads, slack=0.5)
    got = list(zip(a.tolist(), b.tolist()))
    assert len(got) == len(set(got)) and all(x < y for x, y in got)
    assert set(got) == _all_pairs(quads, 0.5)


def test_overlap_pairs_of_a_fine_torus_stay_under_the_budget(monkeypatch):
    """131,072 facets of a 512 x 256 torus: the grid keeps its candidates few, so the
    exact order runs under a budget of 8 million, where an x sweep alone goes over it."""
    import svgfacets
    from svgfacets import pairs as pairing
    from svgfacets.pairs import overlap_pairs
    monkeypatch.setattr(pairing, "PAIR_BUDGET", 8_000_000)
    scene = svgfacets.Scene([svgfacets.torus(steps=[512, 256])], canvas=svgfacets.Canvas(width=400, height=400))
    frame = svgfacets.prepare(scene)
    facets, view = frame.facets, frame.view
    front = facets.normal @ view.eye > 0
    screen = view.project(facets.corners[front]) * 10
    assert len(screen) == 65536
    pairs = overlap_pairs(screen)
    assert pairs is not None            # (an x sweep alone would examine 18.8 million)
    from svgfacets.pairs import sweep_candidates
    assert sweep_candidates(screen.min(axis=1), screen.max(axis=1), 0.5, pairing.Tally(8_000_000)) is None
