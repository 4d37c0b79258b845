"""Surfaces from data (kind grid), parametric surfaces and Bezier patches (svgfacets/grids.py).

Independent answers: the given arrays themselves, brute-force counts of
complete cells, the analytic sphere and torus, the topology of a torus and
a Moebius strip (edges shared by two facets; one boundary loop), linear
precision and partition of unity of the Bernstein basis, pixel probes, and
the z-buffer oracle for the teapot and a Klein bottle.
"""

from __future__ import annotations

import collections

import numpy as np
import pytest

import svgfacets as sf
from svgfacets import grids, teapot_data
from svgfacets.frame import prepare
from svgfacets.measure.raster import rasterize
from svgfacets.scene import load_scene, scene_from_dict

from helpers import wrong_pixels_against_zbuffer

WHITE = (255, 255, 255)


def edge_counts(corners: np.ndarray) -> collections.Counter:
    """How many facets use each edge (an unordered pair of corners, exactly), zero-length edges left out."""
    counts = collections.Counter()
    for quad in corners:
        for a, b in zip(quad, np.roll(quad, -1, axis=0)):
            a, b = tuple(a), tuple(b)
            if a != b:
                counts[frozenset((a, b))] += 1
    return counts


# --------------------------------------------------------------------------
# Surfaces from data

def test_data_surface_vertices_are_the_given_arrays_with_the_meshgrid_convention():
    x = np.array([-1.0, 0.0, 0.5, 2.0, 3.0])           # 5 columns
    y = np.array([10.0, 11.0, 13.0])                   # 3 rows
    z = np.arange(15, dtype=float).reshape(3, 5) ** 1.5
    shape = sf.surface(z=z, x=x, y=y)
    assert isinstance(shape, sf.Grid) and shape.facet_count() == 2 * 4 + shape.split_cells
    corners = shape.corners()
    X, Y = np.meshgrid(x, y)                           # numpy's default: X[i, j] = x[j], Y[i, j] = y[i]
    expected = {(X[i, j], Y[i, j], z[i, j]) for i in range(3) for j in range(5)}
    assert {tuple(p) for p in corners.reshape(-1, 3)} == expected
    for quad in corners:                               # each facet is one cell of the grid
        columns = sorted({int(np.flatnonzero(x == p[0])[0]) for p in quad})
        rows = sorted({int(np.flatnonzero(y == p[1])[0]) for p in quad})
        assert len(columns) == 2 == len(rows) and columns[1] - columns[0] == 1 and rows[1] - rows[0] == 1
        for p in quad:
            assert p[2] == z[np.flatnonzero(y == p[1])[0], np.flatnonzero(x == p[0])[0]]
    # The same surface from 2D X and Y (plot_surface's form) and from [min, max] ranges.
    assert np.array_equal(sf.surface(z=z, x=X, y=Y).corners(), corners)
    even = sf.grid(z=z, x=[0, 4], y=[0, 2])
    assert np.array_equal(even.corners(), sf.grid(z=z).corners())     # left out: the column and row numbers
    assert {tuple(p[:2]) for p in even.corners().reshape(-1, 3)} == {(j, i) for i in range(3) for j in range(5)}


def test_a_polar_grid_from_2d_arrays_closes_its_seam_and_centre():
    r, t = np.meshgrid(np.linspace(0, 1, 5), np.linspace(0, 2 * np.pi, 13))
    X, Y = r * np.cos(t), r * np.sin(t)
    shape = sf.surface(z=1 - r ** 2, x=X, y=Y)
    frame = prepare(sf.Scene([shape]))
    counts = edge_counts(frame.facets.corners)
    boundary = [e for e, c in counts.items() if c == 1]
    assert len(boundary) == 12                          # only the rim r = 1: the seam t = 0, 2 pi is shared
    assert all(c == 2 for e, c in counts.items() if e not in boundary)
    assert len(frame.facets) == 12 * 4                  # the centre's cells are triangles, none of zero area


def complete_cells_brute_force(z):
    return sum(1 for i in range(z.shape[0] - 1) for j in range(z.shape[1] - 1)
               if not np.isnan(z[i:i + 2, j:j + 2]).any())


def test_nan_vertices_leave_holes():
    z = np.zeros((7, 9))
    z[3, 4] = np.nan                                    # a vertex: its 4 cells
    z[0, 8] = np.nan                                    # a corner: 1 cell
    z[6, 2:4] = np.nan                                  # two on the edge: 3 cells
    shape = sf.grid(z=z, x=[-2, 2], y=[-1.5, 1.5])
    assert shape.facet_count() == complete_cells_brute_force(z) == 48 - 4 - 1 - 3
    scene = sf.Scene([shape], canvas=sf.Canvas(width=120, height=100, background="#ffffff"))
    frame = prepare(scene)
    assert len(frame.facets) == 40
    rgb = rasterize(sf.render(scene))[..., :3]
    hole = np.rint(frame.view.project(np.array([0.0, 0.0, 0.0]))).astype(int)       # z[3, 4] lies at (0, 0)
    solid = np.rint(frame.view.project(np.array([-1.25, -0.75, 0.0]))).astype(int)  # inside cell [1, 1]
    assert tuple(rgb[hole[1], hole[0]]) == WHITE
    assert np.abs(rgb[solid[1], solid[0]].astype(int) - WHITE).max() > 100


def test_a_data_surface_from_npy_and_csv_files_beside_the_scene(tmp_path):
    z = np.array([[0.0, 1.0, 2.0], [1.0, np.nan, 3.0], [2.0, 3.0, 4.0], [3.0, 4.0, 5.0]])
    np.save(tmp_path / "h.npy", z)
    (tmp_path / "data").mkdir()
    (tmp_path / "data" / "h.csv").write_text("# heights\n0,1,2\n1,nan,3\n2,3,4\n3,4,5\n")
    expected = sf.grid(z=z, x=[0, 1], y=[0, 3]).corners()
    for name in ("h.npy", "data/h.csv"):
        scene_file = tmp_path / f"scene-{name.replace('/', '-')}.toml"
        scene_file.write_text(f'[[shape]]\nkind = "grid"\ndata = "{name}"\nx = [0, 1]\ny = [0, 3]\n')
        shape = load_scene(scene_file).shapes[0]
        assert np.array_equal(shape.corners(), expected) and shape.facet_count() == 2
    inline = scene_from_dict({"shape": [{"kind": "grid", "z": z.tolist(), "x": [0, 1], "y": [0, 3]}]})
    assert np.array_equal(inline.shapes[0].corners(), expected)
    assert np.array_equal(sf.surface(data=tmp_path / "h.npy", x=[0, 1], y=[0, 3]).corners(), expected)


def test_the_formula_surface_is_unchanged():
    shape = sf.surface(z="x*y", x=(0, 1), y=(0, 2), resolution=(2, 2))
    assert isinstance(shape, sf.Surface)
    corners = shape.corners()
    np.testing.assert_allclose(corners[..., 2], corners[..., 0] * corners[..., 1])


# --------------------------------------------------------------------------
# Parametric surfaces

def test_parametric_sphere_and_torus_vertices_lie_on_the_analytic_surfaces():
    sphere = sf.parametric(x="R*cos(u)*cos(v)", y="R*sin(u)*cos(v)", z="R*sin(v)", v=("-pi/2", "pi/2"),
                           params={"R": 1.5}, resolution=(16, 8))
    points = sphere.corners().reshape(-1, 3)
    np.testing.assert_allclose(np.linalg.norm(points, axis=1), 1.5, rtol=1e-12)
    torus = sf.parametric(resolution=(12, 8))           # the default: R = 1, r = 0.4
    points = torus.corners().reshape(-1, 3)
    np.testing.assert_allclose((np.hypot(points[:, 0], points[:, 1]) - 1) ** 2 + points[:, 2] ** 2, 0.16,
                               rtol=1e-12)
    # The poles: each cell at a pole is a triangle, and every edge but none is shared by two facets.
    frame = prepare(sf.Scene([sphere]))
    assert len(frame.facets) == 16 * 8
    assert all(c == 2 for c in edge_counts(frame.facets.corners).values())


def test_a_parametric_torus_has_its_seams_welded():
    torus = sf.parametric(resolution=(24, 12))
    counts = edge_counts(torus.corners())
    assert len(counts) == 2 * 24 * 12 and set(counts.values()) == {2}      # closed: no edge on its own


def test_a_moebius_strip_closes_reversed_into_one_boundary():
    strip = sf.parametric(x="(1 + v/2*cos(u/2))*cos(u)", y="(1 + v/2*cos(u/2))*sin(u)", z="v/2*sin(u/2)",
                          v=(-0.5, 0.5), resolution=(30, 4))
    counts = edge_counts(strip.corners())
    boundary = [e for e, c in counts.items() if c == 1]
    assert set(counts.values()) == {1, 2}
    assert len(boundary) == 2 * 30                      # one edge loop, twice round: the strip has one side
    graph = collections.defaultdict(set)
    for edge in boundary:
        a, b = tuple(edge)
        graph[a].add(b)
        graph[b].add(a)
    assert all(len(n) == 2 for n in graph.values())
    start = next(iter(graph))
    seen, previous, here = {start}, None, start
    while True:                                         # walk the loop: it visits every boundary vertex
        here, previous = next(p for p in graph[here] if p != previous), here
        if here == start:
            break
        seen.add(here)
    assert len(seen) == len(graph) == 60


def test_no_background_shows_through_the_torus_seam():
    torus = sf.parametric(resolution=(16, 10), rotate=(0, 0, 200))     # the seam u = 0 turned towards the eye
    scene = sf.Scene([torus], canvas=sf.Canvas(width=160, height=120, background="#ffffff"))
    frame = prepare(scene)
    rgb = rasterize(sf.render(scene))[..., :3].astype(int)
    v = np.linspace(0, 2 * np.pi, 400)
    seam = np.stack([1 + 0.4 * np.cos(v), np.zeros_like(v), 0.4 * np.sin(v)], axis=1)
    seam = seam @ sf.shapes.rotation((0, 0, 200)).T
    facing = seam @ frame.view.eye > -0.2               # the part of the seam seen, not its back behind the tube
    pixels = np.unique(np.floor(frame.view.project(seam[facing])).astype(int), axis=0)
    inside = pixels[(pixels[:, 0] > 0) & (pixels[:, 1] > 0)]
    assert len(inside) > 20
    light = [tuple(p) for p in inside if np.abs(rgb[p[1] - 1:p[1] + 2, p[0] - 1:p[0] + 2] - 255).max() > 60
             and rgb[p[1], p[0]].min() > 200]
    assert not light, light


def test_the_parametric_form_takes_callables_and_arrays():
    by_formula = sf.parametric(x="u*cos(v)", y="u*sin(v)", z="u*u", u=(0.1, 1), v=(0, 3), resolution=(3, 4))
    by_function = sf.parametric(x=lambda u, v, k: u * np.cos(v), y=lambda u, v, k: u * np.sin(v),
                                z=lambda u, v, k: k * u * u, params={"k": 1.0}, u=(0.1, 1), v=(0, 3),
                                resolution=(3, 4))          # each called f(u, v, **params)
    np.testing.assert_allclose(by_function.corners(), by_formula.corners(), rtol=1e-15)
    u, v = np.meshgrid(np.linspace(0.1, 1, 4), np.linspace(0, 3, 5), indexing="ij")
    by_arrays = sf.parametric(x=u * np.cos(v), y=u * np.sin(v), z=u * u)
    assert isinstance(by_arrays, sf.Grid)
    assert {tuple(p) for p in by_arrays.corners().reshape(-1, 3)} == \
        {tuple(p) for p in by_formula.corners().reshape(-1, 3)}


def test_a_klein_bottle_passing_through_itself_matches_the_zbuffer():
    klein = sf.parametric(x="(2 + cos(u/2)*sin(v) - sin(u/2)*sin(2*v)) * cos(u)",
                          y="(2 + cos(u/2)*sin(v) - sin(u/2)*sin(2*v)) * sin(u)",
                          z="sin(u/2)*sin(v) + cos(u/2)*sin(2*v)", resolution=(16, 8))
    scene = sf.Scene([klein], canvas=sf.Canvas(width=160, height=120))
    wrong, checked = wrong_pixels_against_zbuffer(scene)
    assert checked > 1000 and wrong == 0


# --------------------------------------------------------------------------
# Bezier patches

def test_bernstein_rows_are_a_partition_of_unity():
    t = np.linspace(0, 1, 101)
    basis = grids.bernstein(t)
    assert basis.min() >= 0
    np.testing.assert_allclose(basis.sum(axis=1), 1, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(basis[[0, -1]], [[1, 0, 0, 0], [0, 0, 0, 1]])


def test_a_planar_and_a_bilinear_patch_are_reproduced():
    i, j = np.meshgrid(np.arange(4) / 3, np.arange(4) / 3, indexing="ij")
    A = np.array([[2.0, 0.5, 0.0], [-1.0, 1.0, 0.0], [0.3, -0.2, 1.0]])
    flat = np.stack([i, j, np.zeros_like(i)], axis=-1) @ A.T + [1.0, 2.0, 3.0]       # an affine plane
    points = grids.bezier_points(flat[None], (5, 7))[0]
    u, v = np.meshgrid(np.linspace(0, 1, 6), np.linspace(0, 1, 8), indexing="ij")
    np.testing.assert_allclose(points, np.stack([u, v, np.zeros_like(u)], axis=-1) @ A.T + [1, 2, 3], atol=1e-14)
    saddle = np.stack([i, j, i * j], axis=-1)
    shape = sf.bezier(patches=[saddle.reshape(16, 3).tolist()], resolution=(5, 5))
    corners = shape.corners().reshape(-1, 3)
    np.testing.assert_allclose(corners[:, 2], corners[:, 0] * corners[:, 1], atol=1e-15)
    assert shape.facet_count() == 2 * 25        # no cell of z = x y is planar: each is cut in two


def test_patch_corners_are_the_corner_control_points():
    control = np.random.default_rng(4).normal(size=(3, 4, 4, 3))
    points = grids.bezier_points(control, (4, 6))
    for a, b in ((0, 0), (0, -1), (-1, 0), (-1, -1)):
        np.testing.assert_array_equal(points[:, a, b], control[:, a, b])


def test_the_teapot_data_and_its_degenerate_patches():
    assert teapot_data.VERTICES.shape == (306, 3) and teapot_data.PATCHES.shape == (32, 16)
    teapot = sf.teapot(resolution=(4, 4))
    indexed = sf.bezier(vertices=teapot_data.VERTICES, patches=teapot_data.PATCHES, resolution=(4, 4))
    np.testing.assert_array_equal(teapot.corners(), indexed.corners())
    corners = teapot.corners()
    assert len(corners) == 32 * 16 + teapot.split_cells
    distinct = np.array([len({tuple(p) for p in quad}) for quad in corners])
    assert distinct.min() == 3                          # no facet collapsed below a triangle
    # The lid's 4 top patches and the bottom's 4 start from one point, the knob's top and the bottom's
    # centre: the facets there are triangles meeting at that point, as many as cells around it.
    for apex in ((0.0, 0.0, 3.15), (0.0, 0.0, 0.0)):
        fan = [quad for quad in corners if any(tuple(p) == apex for p in quad)]
        assert len(fan) == 4 * 4 and all(len({tuple(p) for p in quad}) == 3 for quad in fan)


def test_the_teapot_matches_the_zbuffer():
    scene = sf.Scene([sf.teapot(resolution=(3, 3))], canvas=sf.Canvas(width=160, height=120))
    wrong, checked = wrong_pixels_against_zbuffer(scene)
    assert checked > 400 and wrong == 0


# --------------------------------------------------------------------------
# Bad input: one line naming the key

NAN = float("nan")

BAD_SHAPES = [
    ({"kind": "grid"}, "shape[0].z", "is missing"),
    ({"kind": "grid", "z": [[0, 1, 2], [1, 2]]}, "shape[0].z", "ragged rows: row 1 has 2"),
    ({"kind": "grid", "z": [[0, 1], [1, "a"]]}, "shape[0].z[1][1]", "must be a number"),
    ({"kind": "grid", "z": [[0, 1], [1, True]]}, "shape[0].z[1][1]", "must be a number"),
    ({"kind": "grid", "z": [[0, 1], 5]}, "shape[0].z[1]", "must be a row"),
    ({"kind": "grid", "z": "x*y"}, "shape[0].z", "rows of numbers"),
    ({"kind": "grid", "z": [[0, 1], [1, float("inf")]]}, "shape[0].z[1][1]", "finite number or nan"),
    ({"kind": "grid", "z": [[0, 1], [1, 1e300]]}, "shape[0].z[1][1]", "must lie between"),
    ({"kind": "grid", "z": [[0, 1, 2]]}, "shape[0].z", "at least 2 rows of 2"),
    ({"kind": "grid", "z": [[0], [1]]}, "shape[0].z", "at least 2 rows of 2"),
    ({"kind": "grid", "z": [[NAN, NAN], [NAN, NAN]]}, "shape[0].z", "no cell whose four corners are numbers"),
    ({"kind": "grid", "z": [[0, NAN, 0], [0, 0, NAN]]}, "shape[0].z", "no cell whose four corners are numbers"),
    ({"kind": "grid", "z": [[0, 1, 2], [1, 2, 3]], "x": [0, 1, 2, 3]}, "shape[0].x", "has 4 values but z has 3 columns"),
    ({"kind": "grid", "z": [[0, 1, 2], [1, 2, 3]], "y": [0, 1, 2]}, "shape[0].y", "has 3 values but z has 2 rows"),
    ({"kind": "grid", "z": [[0, 1, 2], [1, 2, 3]], "x": [[0, 1], [0, 1]]}, "shape[0].x", "is 2 x 2 but z is 2 x 3"),
    ({"kind": "grid", "z": [[0, 1], [1, 2]], "x": [0, NAN]}, "shape[0].x[1]", "finite number"),
    ({"kind": "grid", "z": [[0, 1], [1, 2]], "x": "wide"}, "shape[0].x", "a list of numbers"),
    ({"kind": "grid", "z": [[0, 1], [1, 2]], "resolution": [4, 4]}, "shape[0].resolution", "unknown key"),
    ({"kind": "surface", "z": [[0, 1], [1, 2]]}, "shape[0].z", "kind = \"grid\""),
    ({"kind": "parametric", "x": "u + w"}, "shape[0].x", "'w'"),
    ({"kind": "parametric", "z": "__import__('os')"}, "shape[0].z", ""),
    ({"kind": "parametric", "z": "log(v)"}, "shape[0].z", "NaN or infinity"),
    ({"kind": "parametric", "u": [1, 1]}, "shape[0].u", "end > start"),
    ({"kind": "parametric", "u": [0, "2*pie"]}, "shape[0].u[1]", "'pie'"),
    ({"kind": "parametric", "u": [0, "u"]}, "shape[0].u[1]", "'u'"),
    ({"kind": "parametric", "v": 3}, "shape[0].v", "[start, end]"),
    ({"kind": "parametric", "v": [0, True]}, "shape[0].v[1]", "must be a number"),
    ({"kind": "parametric", "x": [[0, 1], [1, 2]]}, "shape[0].x", "svgfacets.grid"),
    ({"kind": "parametric", "resolution": [0, 4]}, "shape[0].resolution[0]", "must be >= 1"),
    ({"kind": "parametric", "resolution": [10 ** 7, 10 ** 7]}, "shape[0].resolution", "facet budget"),
    ({"kind": "bezier"}, "shape[0].patches", "16 [x, y, z] control points"),
    ({"kind": "bezier", "patches": [[[0, 0, 0]] * 15]}, "shape[0].patches[0]", "must be 16 [x, y, z] control points"),
    ({"kind": "bezier", "patches": [[[0, 0, 0]] * 15 + [[0, 0]]]}, "shape[0].patches[0][15]", "3 numbers"),
    ({"kind": "bezier", "patches": [[[0, 0, "a"]] * 16]}, "shape[0].patches[0][0][2]", "must be a number"),
    ({"kind": "bezier", "vertices": [[0, 0, 0], [1, 0, 0]], "patches": [[0, 1] * 7 + [0, 2]]},
     "shape[0].patches[0][15]", "must be <= 1"),
    ({"kind": "bezier", "vertices": [[0, 0, 0], [1, 0, 0]], "patches": [[0, 1] * 8, [0, 1]]},
     "shape[0].patches[1]", "must be 16 vertex indices"),
    ({"kind": "bezier", "vertices": [[0, 0]], "patches": [[0] * 16]}, "shape[0].vertices", "[x, y, z] points"),
    ({"kind": "bezier", "vertices": [[0, 0, NAN]], "patches": [[0] * 16]}, "shape[0].vertices", "finite"),
    ({"kind": "bezier", "model": "coffeepot"}, "shape[0].model", "'teapot'"),
    ({"kind": "bezier", "model": "teapot", "patches": [[[0, 0, 0]] * 16]}, "shape[0].patches", "cannot be given with model"),
    ({"kind": "bezier", "model": "teapot", "resolution": [8, 0]}, "shape[0].resolution[1]", "must be >= 1"),
]


@pytest.mark.parametrize("entry, key, piece", BAD_SHAPES, ids=[f"{k}-{i}" for i, (_, k, _) in enumerate(BAD_SHAPES)])
def test_bad_shapes_are_one_line_naming_the_key(entry, key, piece):
    with pytest.raises(sf.SceneError) as info:
        scene_from_dict({"shape": [entry]})
    assert info.value.key == key, str(info.value)
    assert piece in info.value.message and "\n" not in str(info.value)


def write(path, content):
    if isinstance(content, np.ndarray):
        np.save(path, content, allow_pickle=True)
    elif isinstance(content, bytes):
        path.write_bytes(content)
    elif content is not None:
        path.write_text(content)
    return path


@pytest.mark.parametrize("name, content, piece", [
    ("missing.npy", None, "missing.npy does not exist"),
    ("h.txt", "1 2\n3 4\n", "must be a .npy or .csv file"),
    ("bad.csv", "1,2,3\n4,abc,6\n", "a bad cell at row 2, column 2: expected a number (or nan)"),
    ("empty-cell.csv", "1,,3\n4,5,6\n", "a bad cell"),
    ("ragged.csv", "1,2,3\n4,5\n", "the number of columns changed from 3 to 2 at row 2"),
    ("inf.csv", "1,2\n3,inf\n", "inf.csv: z[1][1] must be a finite number or nan"),
    ("holes.csv", "nan,1\n2,3\n", "holes.csv: z has no cell"),
    ("empty.csv", "", "holds no numbers"),
    ("row.csv", "1,2,3\n", "z must have at least 2 rows"),
    ("binary.csv", b"\xff\xfe\x00", ""),
    ("objects.npy", np.array([{"a": 1}, None], dtype=object), "holds Python objects, which are not read"),
    ("cube.npy", np.zeros((2, 2, 2)), "3D array"),
    ("words.npy", np.array([["a", "b"], ["c", "d"]]), "must be numbers"),
    ("junk.npy", b"not numpy at all", "not a .npy file numpy can read (no valid .npy header; a pickle is never read)"),
    ("pickle.npy", b"\x80\x04K\x01.", "not a .npy file"),
], ids=lambda value: value if isinstance(value, str) and "." in value and len(value) < 20 else "")
def test_bad_data_files_are_one_line_naming_data(tmp_path, name, content, piece):
    write(tmp_path / name, content)
    scene_file = tmp_path / "scene.toml"
    scene_file.write_text(f'[[shape]]\nkind = "grid"\ndata = "{name}"\n')
    with pytest.raises(sf.SceneError) as info:
        load_scene(scene_file)
    assert info.value.key == "shape[0].data", str(info.value)
    assert piece in info.value.message and "\n" not in str(info.value)


def test_a_folder_in_place_of_a_data_file_cannot_be_read(tmp_path):
    (tmp_path / "h.npy").mkdir()
    with pytest.raises(sf.SceneError) as info:
        sf.grid(data=tmp_path / "h.npy")
    assert info.value.key == "data" and "cannot be read" in info.value.message


def test_data_and_z_together_are_refused(tmp_path):
    np.save(tmp_path / "h.npy", np.zeros((2, 2)))
    with pytest.raises(sf.SceneError) as info:
        scene_from_dict({"shape": [{"kind": "grid", "data": str(tmp_path / "h.npy"), "z": [[0, 1], [1, 2]]}]})
    assert info.value.key == "shape[0].z" and "cannot be given with data" in info.value.message
    with pytest.raises(sf.SceneError) as info:
        scene_from_dict({"shape": [{"kind": "grid", "data": 5}]})
    assert info.value.key == "shape[0].data"


def test_bad_arrays_from_python():
    with pytest.raises(sf.SceneError) as info:
        sf.surface(z=np.zeros((2, 2, 2)))
    assert info.value.key == "z" and "2D array" in info.value.message
    with pytest.raises(sf.SceneError) as info:
        sf.surface(z=np.array([["a", "b"], ["c", "d"]]))
    assert info.value.key == "z" and "numbers" in info.value.message
    with pytest.raises(sf.SceneError) as info:
        sf.surface(z=np.zeros((3, 4)), x=np.zeros((4, 3)))
    assert info.value.key == "x" and "is 4 x 3 but z is 3 x 4" in info.value.message
    with pytest.raises(sf.SceneError) as info:
        sf.surface(z=np.zeros((3, 4)), resolution=(2, 2))
    assert info.value.key == "resolution"
    with pytest.raises(sf.SceneError) as info:
        sf.parametric(x=np.zeros((2, 2)), y=np.zeros((2, 2)), z=np.zeros((2, 2)), u=(0, 1))
    assert info.value.key == "u"
    with pytest.raises(sf.SceneError) as info:
        sf.bezier(vertices=np.zeros((3, 3)), patches=np.full((1, 16), 3))
    assert info.value.key == "patches[0][0]" and "must be <= 2" in info.value.message


def test_cells_that_are_not_planar_or_not_convex_are_cut_inside():
    vertices = np.array([[0, 0, 0], [2, 0, 0], [2, 2, 0], [0, 2, 0],         # a square: kept whole
                         [0, 0, 0], [4, 0, 0], [1, 1, 0], [0, 4, 0],         # a dart, concave at corner 2
                         [0, 0, 0], [1, 0, 0], [1, 1, 1], [0, 1, 0],         # not planar
                         [0, 0, 0], [1, 0, 0], [1, 0, 0], [0, 1, 0]], float)  # a collapsed edge: a triangle
    faces = np.arange(16).reshape(4, 4)
    faces[3, 2] = 13                                    # the welded corner has one index
    pieces, cut = grids.pieces(vertices, faces)
    assert cut == 2 and len(pieces) == 1 + 2 + 2 + 1
    np.testing.assert_array_equal(pieces[0], faces[0])
    np.testing.assert_array_equal(pieces[-1], [12, 13, 15, 15])
    dart = vertices[pieces[1:3]][:, :3, :2]
    a, b = dart[:, 1] - dart[:, 0], dart[:, 2] - dart[:, 0]
    areas = 0.5 * (a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0])
    outline = vertices[4:8, :2]
    shoelace = 0.5 * np.sum(outline[:, 0] * np.roll(outline[:, 1], -1) - np.roll(outline[:, 0], -1) * outline[:, 1])
    assert np.all(areas > 0) and np.isclose(areas.sum(), shoelace)    # both halves inside, covering it
