"""The compiled separating-axis test (svgfacets/pairs_kernels.py) against the numpy code of pairs.py.

``pairs.overlap_pairs`` with ``SVGFACETS_KERNELS=numpy`` is the reference:
with ``numba`` it must give the same arrays (values, dtype, order), and the
same ``None`` and budget notes past a :class:`~svgfacets.pairs.Tally`, on
the screen polygons of the generated hard scenes and on random float and
integer polygons: heaps, slivers, polygons of no area or no length, and
neighbours that touch or overlap by about the slack.
"""

from __future__ import annotations

import numpy as np
import pytest

import svgfacets
from svgfacets import hidden, ordering, pairs, translucency
from svgfacets.measure import meshes

pairs_kernels = pytest.importorskip("svgfacets.pairs_kernels", reason="numba is not installed")
overlap_pairs = pairs.overlap_pairs         # (the tests below record the renders' calls)


@pytest.fixture
def settled(monkeypatch):
    """Counts the calls of the compiled tests, by name (so that a test knows which ran):
    ``settle`` (candidates made by numpy) and ``cell_settle`` (made in the grid's cells)."""
    counted = []
    for name in ("settle", "cell_settle"):
        compiled = getattr(pairs_kernels, name)

        def counting(*args, _compiled=compiled, _name=name):
            counted.append(_name)
            return _compiled(*args)

        monkeypatch.setattr(pairs_kernels, name, counting)
    return counted


def both(monkeypatch, screen, slack=0.5, limit=None):
    """``overlap_pairs`` (and the tally's note) with numpy, then with numba."""
    out = []
    for mode in ("numpy", "numba"):
        monkeypatch.setenv("SVGFACETS_KERNELS", mode)
        tally = None if limit is None else pairs.Tally(limit)
        out.append((overlap_pairs(screen, slack, tally), None if tally is None else tally.needed))
    return out


def same(reference, compiled):
    (expected, needed), (got, got_needed) = reference, compiled
    assert got_needed == needed
    if expected is None:
        assert got is None
        return
    assert got is not None
    for e, g in zip(expected, got):
        assert g.dtype == e.dtype and g.shape == e.shape and np.array_equal(g, e)


def _polygons(seed, count=500, spread=40.0, integer=False):
    """Random triangles and quads (triangles as quads), some folded, slivers,
    polygons of no area and of one point, some much larger than the rest."""
    rng = np.random.default_rng(seed)
    centre = rng.uniform(0, spread, (count, 1, 2))
    angle = np.sort(rng.uniform(0, 2 * np.pi, (count, 4)), axis=1)
    radius = rng.uniform(0.5, 6, (count, 1)) * np.where(rng.random((count, 1)) < 0.02, 8.0, 1.0)
    polygons = centre + radius[..., None] * np.stack([np.cos(angle), np.sin(angle)], axis=-1)
    triangles = rng.random(count) < 0.4
    polygons[triangles, 3] = polygons[triangles, 2]
    folded = rng.random(count) < 0.05
    polygons[folded] = polygons[folded][:, [0, 2, 1, 3]]
    thin = rng.random(count) < 0.1                                   # slivers: a quad squashed flat
    polygons[thin, :, 1] = polygons[thin, :1, 1] + (polygons[thin, :, 1] - polygons[thin, :1, 1]) * 1e-3
    line = rng.random(count) < 0.03                                  # no area: corners on a line
    polygons[line, 2:] = polygons[line, 1:2]
    point = rng.random(count) < 0.02
    polygons[point, 1:] = polygons[point, :1]
    if integer:
        return np.rint(polygons).astype(np.int64)
    grid = rng.random(count) < 0.3
    polygons[grid] = np.rint(polygons[grid])
    return polygons


def _tiles(shift):
    """A grid of unit squares (neighbours share edges), and a copy moved by ``shift``:
    overlaps of exactly, just under and just over the slack."""
    x, y = np.meshgrid(np.arange(12.0), np.arange(12.0))
    corner = np.stack([x.ravel(), y.ravel()], -1)[:, None, :]
    square = corner + np.array([[0, 0], [1, 0], [1, 1], [0, 1.0]])
    return np.concatenate([square, square + [shift, 0.0]])


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("integer", [False, True])
def test_random_polygons_give_the_same_pairs(monkeypatch, settled, seed, integer):
    screen = _polygons(seed, integer=integer)
    for slack in (0.0, 0.5, 1e-6, 2.0):
        reference, compiled = both(monkeypatch, screen, slack)
        assert len(reference[0][0]) > 200                             # a hard case: many overlaps
        same(reference, compiled)
    assert "cell_settle" in settled, "the compiled test did not run"


@pytest.mark.parametrize("shift", [0.0, 0.5, 0.5 - 1e-12, 0.5 + 1e-12, 1.0, 0.25, 1e-9])
def test_overlaps_about_the_slack_give_the_same_pairs(monkeypatch, settled, shift):
    screen = _tiles(shift)
    for slack in (0.5, 0.25, 0.0, 1e-9):
        same(*both(monkeypatch, screen, slack))
    assert "cell_settle" in settled


def test_a_few_large_among_many_small_give_the_same_pairs(monkeypatch, settled):
    """Boxes too different in size for the grid: the sweep's candidates."""
    screen = _polygons(7, count=300)
    screen[:40] *= [[60.0, 0.02]]                                   # long thin strips across everything
    screen[:40, :, 0] *= 2000.0
    same(*both(monkeypatch, screen, 0.5, limit=10 ** 6))            # (the grid's records over the budget)
    assert settled == ["settle"]


def test_a_sparse_grid_gives_the_same_pairs(monkeypatch, settled):
    """Small facets far apart: more cells than a table of them is worth, the
    candidates made by numpy's grid code."""
    screen = _polygons(5, count=300, spread=40.0)
    screen[::3] += np.random.default_rng(5).uniform(0, 3e4, (100, 1, 2))
    screen[1::3] += [[2e4, 0]]
    same(*both(monkeypatch, screen, 0.5))
    assert settled == ["settle"]


@pytest.mark.filterwarnings("ignore:invalid value:RuntimeWarning")
def test_non_finite_corners_give_the_same_pairs(monkeypatch, settled):
    screen = _polygons(3, count=300)
    screen[5, 2] = np.nan
    screen[9, 1, 0] = np.inf
    same(*both(monkeypatch, screen, 0.5))
    assert settled == ["settle"]                                    # (no grid of non-finite boxes: the sweep)


@pytest.mark.parametrize("limit", [1, 400, 2_000, 6_000, 23_000, 30_000, 10 ** 9])
def test_the_budget_gives_the_same_none_and_notes(monkeypatch, limit):
    for screen in (_polygons(1), _polygons(2, integer=True), _tiles(0.5)):
        reference, compiled = both(monkeypatch, screen, 0.5, limit)
        if limit in (1, 10 ** 9):                                   # (between them: some of each)
            assert (reference[0] is None) == (limit == 1)
        same(reference, compiled)


@pytest.mark.parametrize("name", sorted(meshes.SCENES))
def test_hard_scenes_give_the_same_pairs_and_bytes(monkeypatch, settled, name):
    """The screen polygons each render asks pairs of, settled both ways, and the SVG."""
    scene = meshes.SCENES[name](size=260)
    screens = []
    for module in (pairs, ordering, hidden, translucency):
        def recording(screen, *args, **kwargs):
            screens.append((screen.copy(), args, dict(kwargs)))
            return overlap_pairs(screen, *args, **kwargs)

        monkeypatch.setattr(module, "overlap_pairs", recording)
    monkeypatch.setenv("SVGFACETS_KERNELS", "numpy")
    numpy_svg = svgfacets.render(scene)
    monkeypatch.setenv("SVGFACETS_KERNELS", "numba")
    assert svgfacets.render(scene) == numpy_svg
    assert screens and settled
    for screen, args, kwargs in screens[:len(screens) // 2]:
        slack = kwargs.get("slack", args[0] if args else 0.5)
        same(*both(monkeypatch, screen, slack))
