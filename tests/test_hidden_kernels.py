"""The compiled kernels (svgfacets/hidden_kernels.py, visibility_kernels.py) against the numpy code they repeat.

The numpy functions of svgfacets/hidden.py and visibility.py are the
reference: the kernels must give the same arrays, bit for bit, and so the
same SVG bytes, on
generated hard scenes (tori through each other, a knot, a folded open
sphere, crowded thin facets) and on random float polygons that overlap in
heaps. The first run compiles the kernels (about 20 s of CPU, then cached
beside the module); later runs load them.
"""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import svgfacets
from svgfacets import hidden
from svgfacets.measure import meshes

kernels = pytest.importorskip("svgfacets.hidden_kernels", reason="numba is not installed")
from svgfacets import visibility, visibility_kernels  # noqa: E402  (after the skip)


@pytest.fixture
def calls(monkeypatch):
    """Counts the compiled subtractions run (so that a test knows the kernel ran)."""
    counted = []
    compiled = kernels.subtract_all

    def counting(*args):
        counted.append(len(args[1]))
        return compiled(*args)

    monkeypatch.setattr(kernels, "subtract_all", counting)
    return counted


@pytest.fixture
def spans(monkeypatch):
    """Counts the pairs whose constraints the compiled code found."""
    counted = []
    compiled = visibility_kernels.depth_spans

    def counting(flat, planes, a, b):
        counted.append(len(a))
        return compiled(flat, planes, a, b)

    monkeypatch.setattr(visibility_kernels, "depth_spans", counting)
    return counted


def both(monkeypatch, run):
    """``run()`` with the numpy functions, then with the compiled ones."""
    monkeypatch.setenv("SVGFACETS_KERNELS", "numpy")
    reference = run()
    monkeypatch.setenv("SVGFACETS_KERNELS", "numba")
    return reference, run()


@pytest.mark.parametrize("n", [*range(1, 40), 64, 127, 128, 129, 136, 255, 256, 300, 1000, 4099])
def test_row_sums_are_numpys_to_the_bit(n):
    rng = np.random.default_rng(n)
    rows = rng.standard_normal((60, n)) * 10.0 ** rng.integers(-12, 12, (60, n))
    rows[rng.random((60, n)) < 0.2] = 0.0
    rows[rng.random((60, n)) < 0.2] = -0.0
    rows[:10] = np.where(rng.random((10, n)) < 0.5, 0.0, -0.0)        # all zeros: the sign of the sum
    expected = rows.sum(axis=-1)
    got = np.array([kernels._pairwise(row, 0, n) for row in rows])
    assert np.array_equal(got.view(np.int64), expected.view(np.int64))      # the same bits, signed zeros too


@pytest.mark.parametrize("name", sorted(meshes.SCENES))
def test_hard_scenes_give_the_same_bytes(monkeypatch, calls, spans, name):
    scene = meshes.SCENES[name](size=260)
    numpy_svg, numba_svg = both(monkeypatch, lambda: svgfacets.render(scene))
    assert calls, "the compiled subtraction did not run"
    assert spans, "the compiled pair constraints did not run"
    assert sum(calls) > 100, "too few polygons with occluders for a hard case"
    assert numba_svg == numpy_svg


def _heap(seed, count=400, spread=30.0):
    """Random triangles and quads piled on one spot, float corners (some on the
    integer grid, some folded, some of no area), in drawing order."""
    rng = np.random.default_rng(seed)
    centre = rng.uniform(0, spread, (count, 1, 2))
    angle = np.sort(rng.uniform(0, 2 * np.pi, (count, 4)), axis=1)
    radius = rng.uniform(1, 12, (count, 1))
    polygons = centre + radius[..., None] * np.stack([np.cos(angle), np.sin(angle)], axis=-1)
    triangles = rng.random(count) < 0.4
    polygons[triangles, 3] = polygons[triangles, 2]         # triangles as quads
    grid = rng.random(count) < 0.3
    polygons[grid] = np.rint(polygons[grid])
    folded = rng.random(count) < 0.05
    polygons[folded] = polygons[folded][:, [0, 2, 1, 3]]
    flat = rng.random(count) < 0.02
    polygons[flat, 1:] = polygons[flat, :1]
    return polygons


@pytest.mark.parametrize("seed", range(6))
def test_visible_parts_are_the_same_arrays_on_heaps_of_float_polygons(monkeypatch, calls, seed):
    polygons = _heap(seed)
    candidates = np.random.default_rng(seed).random(len(polygons)) < 0.9
    reference, compiled = both(monkeypatch, lambda: hidden.visible_parts(polygons, candidates, unit=10.0))
    assert calls, "the compiled subtraction did not run"
    state = reference[0]
    assert (state == hidden.CLIPPED).sum() > 20 and (state == hidden.HIDDEN).sum() > 20    # a hard case
    for expected, got in zip(reference, compiled):
        assert got.dtype == expected.dtype and got.shape == expected.shape
        assert np.array_equal(got.view(np.uint8), expected.view(np.uint8))


def test_many_pieces_and_many_occluders_are_given_up_alike(monkeypatch, calls):
    """A comb of thin slivers over a big square: pieces beyond MAX_PIECES, and
    polygons with more than MAX_OCCLUDERS_CLIPPED occluders."""
    square = np.array([[[0, 0], [100, 0], [100, 100], [0, 100]]], float)
    x = np.linspace(1, 99, 70)
    teeth = np.stack([np.stack([x, np.full_like(x, -5)], -1), np.stack([x + 0.6, np.full_like(x, -5)], -1),
                      np.stack([x + 0.6, np.full_like(x, 105)], -1), np.stack([x, np.full_like(x, 105)], -1)], 1)
    second = square + 0.5
    polygons = np.concatenate([square, second, teeth[:40], teeth[40:] + [0.3, 0]])
    reference, compiled = both(monkeypatch, lambda: hidden.visible_parts(polygons, np.ones(len(polygons), bool)))
    assert calls
    assert reference[0][0] == hidden.WHOLE and reference[0][1] == hidden.WHOLE      # given up: drawn whole
    for expected, got in zip(reference, compiled):
        assert got.shape == expected.shape and np.array_equal(got, expected)


@pytest.mark.parametrize("seed", range(4))
def test_pair_constraints_are_the_same_numbers(monkeypatch, spans, seed):
    """Pairs of random float triangles and quads (some not overlapping at all,
    some of no area), random depth planes, some of them NaN."""
    polygons = _heap(seed, count=300, spread=15.0)
    rng = np.random.default_rng(seed)
    a, b = np.triu_indices(len(polygons), 1)
    pick = rng.random(len(a)) < 0.3
    a, b = a[pick], b[pick]
    planes = rng.standard_normal((len(polygons), 3))
    planes[rng.random(len(polygons)) < 0.01, 1] = np.nan
    corners = np.zeros(polygons.shape[:2] + (3,))

    def constraints():
        return visibility._pair_constraints(corners, polygons, lambda c: c[..., 2], a, b, 1e-9)

    monkeypatch.setattr(visibility, "depth_planes", lambda screen, depths: planes[np.unique(np.concatenate([a, b]))])
    reference, compiled = both(monkeypatch, constraints)
    assert spans == [len(a)]
    assert len(reference[0]) > 1000 and len(reference[2]) > 100           # many constraints, many crossings
    for expected, got in zip(reference[:2], compiled[:2]):
        assert np.array_equal(got, expected)
    assert reference[2] == compiled[2]
    # and the spans themselves, against numpy's clip and depths
    flat = np.ascontiguousarray(polygons)
    overlap = visibility._clip_convex(flat[a], flat[b])
    difference = visibility._depth_at(planes[a], overlap) - visibility._depth_at(planes[b], overlap)
    high, low = visibility_kernels.depth_spans(flat, planes, a, b)
    assert np.array_equal(high, difference.max(axis=1), equal_nan=True)
    assert np.array_equal(low, difference.min(axis=1), equal_nan=True)
    assert np.isnan(high).any()


def test_the_switch(monkeypatch):
    monkeypatch.setenv("SVGFACETS_KERNELS", "numpy")
    assert hidden.kernels(10 ** 9) is None
    monkeypatch.setenv("SVGFACETS_KERNELS", "numba")
    assert hidden.kernels(1) is kernels
    monkeypatch.setenv("SVGFACETS_KERNELS", "auto")
    assert hidden.kernels(hidden.KERNEL_PAIRS) is kernels
    assert hidden.kernels(hidden.KERNEL_PAIRS_LOADED - 1) is None       # too small even when loaded
    assert hidden.kernels(hidden.KERNEL_PAIRS, "visibility_kernels") is visibility_kernels
    monkeypatch.setenv("SVGFACETS_KERNELS", "fast")
    with pytest.raises(ValueError, match="numpy, numba or auto"):
        hidden.kernels(1)


def _python(code, **env):
    result = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True,
                            env={**os.environ, **env}, timeout=120)
    assert result.returncode == 0, result.stderr
    return result.stdout


def test_small_scenes_never_import_numba():
    """``import svgfacets`` and the seed figure (and a hard scene below
    KERNEL_PAIRS) load none of numba under ``auto``."""
    out = _python("""
        import sys
        import svgfacets
        from svgfacets.measure import meshes
        assert not any(m.split('.')[0] in ('numba', 'llvmlite') for m in sys.modules), 'import'
        svgfacets.render(svgfacets.seed_scene())
        svgfacets.render(meshes.crossing_tori_scene())
        print(sorted(m for m in sys.modules if m.split('.')[0] in ('numba', 'llvmlite') or 'kernels' in m))
    """, SVGFACETS_KERNELS="auto")
    assert out.strip() == "[]"


def test_kernels_compile_in_the_process_where_no_cache_can_be_written(tmp_path):
    """With no cache folder to write (numba finds no locator), the kernels are
    compiled without one, and still work."""
    out = _python("""
        import numpy as np
        from numba.core import caching
        (getattr(caching, "CacheImpl", None) or caching._CacheImpl)._locator_classes = []      # nowhere to write
        from svgfacets import hidden_kernels
        print(type(hidden_kernels._pairwise_leaf._cache).__name__, hidden_kernels._pairwise_leaf(np.arange(5.0), 1, 3))
    """)
    assert out.split() == ["NullCache", "6.0"]
