"""Colour by value: probe pixels against the colormap (unlit) and the lighting (lit), values
per vertex and per facet, files, ranges, bands, seams and bad input."""

from __future__ import annotations

import math
import re
import tomllib

import numpy as np
import pytest

import svgfacets as sf
from svgfacets import colormaps
from svgfacets.measure.seams import seam_counts
from svgfacets.scene import scene_from_dict
from svgfacets.validate import SceneError

from helpers import seed_index
from test_bad_input import cli_fails

ZOOM, ORIGIN, SIZE = 60.0, (100.0, 100.0), 200


def seed_screen(x, y, z, alpha=math.radians(45)):
    """The seed's parallel projection (SEED-SPEC.md), written out."""
    a, b, c = ZOOM / math.sqrt(2), ZOOM * math.sin(alpha) / math.sqrt(2), ZOOM * math.cos(alpha)
    return ORIGIN[0] + a * (x - y), ORIGIN[1] - b * (x + y) - c * z


def plane_scene(z="0.5 * x", n=8, **shape):
    """An n x n plane over [-1, 1]^2 under the seed's camera, zoom and origin given."""
    surface = sf.surface(z=z, x=(-1, 1), y=(-1, 1), resolution=(n, n), **shape)
    return sf.Scene([surface], canvas=sf.Canvas(width=SIZE, height=SIZE, background="#ffffff"),
                    camera=sf.Camera(zoom=ZOOM, origin=ORIGIN))


def cell_centres(n=8, slope=0.5):
    """Each cell's centre (x, y, z) of the plane z = slope * x, cell (i, j) at x_i, y_j."""
    step = 2.0 / n
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    x, y = -1 + (i + 0.5) * step, -1 + (j + 0.5) * step
    return x.ravel(), y.ravel(), slope * x.ravel()


def probes(rgba, x, y, z):
    """The raster's colour at each projected point (the pixel containing it)."""
    u, v = seed_screen(x, y, z)
    return rgba[np.floor(v).astype(int), np.floor(u).astype(int), :3].astype(int)


def test_unlit_probe_pixels_are_the_colormap_colours():
    """Each cell of z = x / 2, coloured by x, shows viridis at the level of its centre's x
    (the mean of its corners) over the data's range [-1, 1]."""
    scene = plane_scene(color_by="x")
    rgba = sf.rasterize(sf.render(scene))
    x, y, z = cell_centres()
    level = np.floor((x + 1) / 2 * 255 + 0.5).astype(int)
    assert np.array_equal(probes(rgba, x, y, z), colormaps.colormap("viridis")[level].astype(int))


def test_a_data_grid_shows_the_colormap_of_its_values_at_probe_points():
    """Heights and values as arrays (z[i][j] at (x[j], y[i])): the plane z = x / 2 as data, valued
    v = x + y / 2 at its vertices; each cell shows viridis at the level of its centre's v (the mean
    of its corners, v being linear) over the values' range [-1.5, 1.5]."""
    n = 8
    xs = np.linspace(-1, 1, n + 1)
    heights = np.tile(0.5 * xs, (n + 1, 1))                    # row i: y = xs[i]; column j: x = xs[j]
    values = xs[None, :] + 0.5 * xs[:, None]
    grid = sf.surface(z=heights, x=xs, y=xs, color_by="values", values=values)
    scene = sf.Scene([grid], canvas=sf.Canvas(width=SIZE, height=SIZE, background="#ffffff"),
                     camera=sf.Camera(zoom=ZOOM, origin=ORIGIN))
    rgba = sf.rasterize(sf.render(scene))
    x, y, z = cell_centres()
    level = np.floor((x + 0.5 * y + 1.5) / 3 * 255 + 0.5).astype(int)
    assert np.array_equal(probes(rgba, x, y, z), colormaps.colormap("viridis")[level].astype(int))


def test_lit_probe_pixels_follow_the_seed_lighting():
    """Lit, each cell shows its level's colour shaded at its seed index (ambient 25 + diffuse 180
    (N . S), the highlight where R . O > 0.92), as colormaps.lit_rows shades it."""
    scene = plane_scene(color_by="y", colormap="magma", lit=True)
    rgba = sf.rasterize(sf.render(scene))
    x, y, z = cell_centres()
    normal = np.array([-0.5, 0.0, 1.0]) / math.sqrt(1.25)
    light = np.array([0.0, -1.0, 1.0]) / math.sqrt(2)
    eye = np.array([-0.5, -0.5, math.sqrt(0.5)])
    index = seed_index(normal, light, eye)
    assert 25 < index < 205                               # a shade darker than the colormap's own
    level = np.floor((y + 1) / 2 * 255 + 0.5).astype(int)
    table = colormaps.colormap("magma")
    expected = colormaps.lit_rows(table[level])[:, index].astype(int)
    assert np.array_equal(probes(rgba, x, y, z), expected)
    assert np.all(expected <= table[level])               # and darker than unlit, channel by channel


def test_range_clamps_and_a_constant_field_works():
    x, y, z = cell_centres()
    rgba = sf.rasterize(sf.render(plane_scene(color_by="x", range=(-0.5, 0.5), colormap="gray")))
    level = np.clip(np.floor((x + 0.5) * 255 + 0.5), 0, 255).astype(int)
    assert np.array_equal(probes(rgba, x, y, z)[:, 0], level)
    assert (level == 0).sum() == 16 and (level == 255).sum() == 16       # clamped at both ends
    flat = sf.rasterize(sf.render(plane_scene(z="0", color_by="z", colormap="gray")))
    assert np.all(probes(flat, x, y, 0 * z) == 128)                      # a constant: the middle colour


def test_values_per_vertex_and_per_cell_on_a_surface():
    """Values at the grid's vertices (rows of y, columns of x, as numpy's meshgrid makes them)
    give the picture of color_by = "z" when they are the heights; values per cell (their
    means) give it too over the same range."""
    n = 6
    gx, gy = np.meshgrid(np.linspace(-1, 1, n + 1), np.linspace(-1, 1, n + 1))      # (n + 1, n + 1), rows: y
    heights = gx * gx - 0.5 * gy
    formula = dict(z="x*x - 0.5*y", x=(-1, 1), y=(-1, 1), resolution=(n, n))
    canvas = sf.Canvas(width=120, height=120)
    by_z = sf.render(sf.Scene([sf.surface(color_by="z", **formula)], canvas=canvas))
    vertex = sf.render(sf.Scene([sf.surface(color_by="values", values=heights, **formula)], canvas=canvas))
    flat = sf.render(sf.Scene([sf.surface(color_by="values", values=heights.ravel().tolist(), **formula)],
                              canvas=canvas))
    assert vertex == by_z == flat
    cells = (heights[:-1, :-1] + heights[1:, :-1] + heights[:-1, 1:] + heights[1:, 1:]) / 4     # (n, n), rows: y
    low, high = heights.min(), heights.max()
    per_cell = sf.render(sf.Scene([sf.surface(color_by="values", values=cells, range=(low, high), **formula)],
                                  canvas=canvas))
    assert per_cell == by_z
    with pytest.raises(SceneError, match=r"shape\[0\]\.values: must be rows of shape \(7, 7\)"):
        sf.Scene([sf.surface(color_by="values", values=heights[:, :-1], **formula)])      # checked with the scene


def test_values_per_vertex_and_per_face_on_a_mesh_follow_the_merge():
    """A mesh given with split (duplicated) vertices and closed = "auto": per-vertex values
    follow the merged vertices, per-face values the faces; both equal color_by = "z"."""
    box = sf.box(size=(1, 2, 3)).corners()                        # 6 quads, 24 corners
    vertices, faces = box.reshape(-1, 3), np.arange(24).reshape(6, 4)
    canvas = sf.Canvas(width=120, height=120)
    by_z = sf.render(sf.Scene([sf.mesh(vertices, faces, closed="auto", color_by="z")], canvas=canvas))
    vertex = sf.mesh(vertices, faces, closed="auto", color_by="values", values=vertices[:, 2])
    assert len(vertex.vertices) == 8 and len(vertex.values) == 8
    assert sf.render(sf.Scene([vertex], canvas=canvas)) == by_z
    face = sf.mesh(vertices, faces, closed="auto", color_by="values", values=box[..., 2].mean(axis=1),
                   range=(-1.5, 1.5))
    assert sf.render(sf.Scene([face], canvas=canvas)) == by_z


def test_values_from_files_relative_to_the_scene_file(tmp_path):
    values = np.linspace(0, 1, 16)
    (tmp_path / "data").mkdir()
    np.save(tmp_path / "data" / "v.npy", values)
    np.savetxt(tmp_path / "data" / "v.csv", values.reshape(4, 4), delimiter=",")
    inline = ", ".join(repr(float(v)) for v in values)
    shape = '[[shape]]\nkind = "surface"\nresolution = [4, 4]\ncolor_by = "values"\n'
    texts = {}
    for name, value in (("inline", f"[{inline}]"), ("npy", '"data/v.npy"'), ("csv", '"data/v.csv"')):
        path = tmp_path / f"{name}.toml"
        path.write_text("[canvas]\nwidth = 100\nheight = 100\n" + shape + f"values = {value}\n")
        texts[name] = sf.render(sf.load_scene(path))
    assert texts["inline"] == texts["npy"] == texts["csv"]
    np.save(tmp_path / "data" / "objects.npy", np.array([{"a": 1}] * 16, dtype=object))
    for name, piece in (("missing.npy", "does not exist"), ("objects.npy", "which are not read (they would need pickle)"),
                       ("v.txt", ".npy or .csv")):
        path = tmp_path / "bad.toml"
        path.write_text(shape + f'values = "data/{name}"\n')
        with pytest.raises(SceneError) as info:
            sf.load_scene(path)
        assert info.value.key == "shape[0].values" and piece in info.value.message, str(info.value)


def test_faces_that_share_a_colour_merge_into_bands():
    """Unlit, one path per level used: at most 256 colours however many facets; lit, one per
    (level, lighting index) pair used."""
    scene = sf.Scene([sf.surface(color_by="z", resolution=(40, 40))], canvas=sf.Canvas(width=160, height=160))
    frame = sf.prepare(scene)
    text = sf.render(scene)
    fills = re.findall(r'<path d="[^"]*" fill="(#[0-9a-f]{6})"', text)
    assert len(fills) == len(set(fills)) == len(np.unique(frame.facets.index)) < 256 < 1600
    lit = scene.replace(shapes=(scene.shapes[0].__class__(color_by="z", lit=True, resolution=(40, 40)),))
    frame = sf.prepare(lit)
    pairs = {(int(r), int(i)) for r, i in zip(frame.facets.palette, frame.facets.index)}
    assert sf.render(lit).count("<path") <= len(pairs) + 2


def test_a_colour_by_value_surface_has_no_seams():
    """The seam rule of svgfacets/measure/seams.py (antialiased against crispEdges), at 1x and 2x."""
    for lit in (False, True):
        scene = sf.Scene([sf.surface(color_by="z", lit=lit, resolution=(30, 30))], canvas=sf.Canvas(width=160, height=128))
        text = sf.render(scene)
        assert seam_counts(text) == {32: 0, 8: 0}
        if not lit:
            assert seam_counts(text, scale=2)[32] == 0


def test_colour_by_works_on_every_kind():
    for shape in (sf.sphere(meridians=12, parallels=6, color_by="z"), sf.torus(steps=(12, 6), color_by="x", lit=True),
                  sf.pyramids(level=1, color_by="y"), sf.lampshade(steps=(12, 3), color_by="z"),
                  sf.revolution(steps=(12, 4), color_by="z", colormap="coolwarm"),
                  sf.sphere(meridians=4, parallels=1, color_by="values", values=list(range(12))),
                  sf.grid(z=np.outer(np.arange(4.0), np.arange(5.0)), color_by="z"),
                  sf.parametric(x="u", y="v", z="u*v", u=[0, 1], v=[0, 1], resolution=[4, 3], color_by="values",
                                values=np.arange(20.0).reshape(5, 4)),
                  sf.teapot(resolution=(2, 2), color_by="values", values=np.arange(32 * 9.0)),
                  sf.teapot(resolution=(2, 2), color_by="values", values=np.arange(32 * 4.0))):
        text = sf.render(sf.Scene([shape], canvas=sf.Canvas(width=80, height=80)))
        assert text.count("<path") > 2


# --------------------------------------------------------------------------
# Bad input: one line naming the key

SURFACE = '[[shape]]\nkind = "surface"\nresolution = [4, 4]\n'


@pytest.mark.parametrize("extra, key, pieces", [
    ('color_by = "z"\ncolormap = "jet"\n', "shape[0].colormap", ["'viridis', 'magma', 'cividis', 'coolwarm', 'gray'"]),
    ('color_by = "values"\nvalues = [1, 2, 3]\n', "shape[0].values", ["16 (one per facet)", "25 (one per vertex)", "got 3"]),
    ('color_by = "values"\nvalues = [1, nan, 3]\n', "shape[0].values", ["finite", "nan"]),
    ('color_by = "values"\n', "shape[0].values", ["missing"]),
    ('values = [1, 2]\n', "shape[0].values", ["color_by = 'values'"]),
    ('color_by = "z"\nrange = [1, 1]\n', "shape[0].range", ["low < high"]),
    ('color_by = "z"\nrange = [2, 1]\n', "shape[0].range", ["low < high"]),
    ('color_by = "w"\n', "shape[0].color_by", ["'x', 'y', 'z', 'values'"]),
    ('opacity = 1.5\n', "shape[0].opacity", ["<= 1"]),
    ('opacity = -0.1\n', "shape[0].opacity", [">= 0"]),
    ('opacity = nan\n', "shape[0].opacity", ["finite", "nan"]),
    ('color_by = "z"\nrange = [0, inf]\n', "shape[0].range[1]", ["finite", "inf"]),
    ('lit = 1\n', "shape[0].lit", ["true or false"]),
    ('color_by = "z"\nstyle = "wireframe"\n', "shape[0].color_by", ["shaded"]),
    ('color_by = "values"\nvalues = [[1, 2], [3]]\n', "shape[0].values", ["rows of numbers of one length"]),
    ('color_by = "values"\nvalues = [true, 2]\n', "shape[0].values", ["not true or false"]),
], ids=lambda v: v if isinstance(v, str) and v.startswith("shape") else None)
def test_bad_values_are_one_line_errors(tmp_path, capsys, extra, key, pieces):
    text = SURFACE + extra
    with pytest.raises(SceneError) as info:
        scene_from_dict(tomllib.loads(text))
    assert info.value.key == key, str(info.value)
    for piece in pieces:
        assert piece in info.value.message, (piece, str(info.value))
    cli_fails(tmp_path, capsys, text, [key] + pieces)


def test_bad_values_from_python_name_the_bare_key():
    with pytest.raises(SceneError) as info:
        sf.sphere(color_by="values", values=np.array([1.0, np.nan]))
    assert info.value.key == "values"
    with pytest.raises(SceneError) as info:
        sf.Scene([sf.sphere(meridians=4, parallels=1, color_by="values", values=[1.0, 2.0])])
    assert info.value.key == "shape[0].values" and "12 (one per facet)" in info.value.message
    with pytest.raises(SceneError, match="tolerance"):
        sf.sphere(color_by="values", values=[1.0], tolerance=0.5)


def test_the_exact_reference_declines_what_it_cannot_trace():
    """svgfacets.reference traces ramp shading on the canvas: colour by value, translucency
    and a colour bar are refused (svgfacets bench then leaves those gallery rows without errors)."""
    from svgfacets.measure.reference import reference
    for scene in (plane_scene(color_by="x"), plane_scene(opacity=0.5),
                  plane_scene(color_by="x").replace(colorbar=sf.Colorbar())):
        with pytest.raises(NotImplementedError):
            reference(scene)


def test_colour_by_value_in_perspective_matches_the_rays_from_the_eye():
    """Two shapes coloured by value (so colour rows are not shape numbers) in perspective, against
    the perspective z-buffer, whose colours come from the world facets' rows."""
    from svgfacets.measure.oracle import wrong_pixels_against_zbuffer
    scene = sf.Scene([sf.torus(steps=(24, 12), color_by="z", colormap="magma"),
                      sf.sphere(radius=0.55, meridians=24, parallels=12, center=(0, 0, 0.3), color_by="x", lit=True)],
                     camera=sf.Camera(projection="perspective", distance=6), canvas=sf.Canvas(width=200, height=160))
    wrong, checked = wrong_pixels_against_zbuffer(scene)
    assert wrong == 0 and checked > 3000


def test_grid_values_per_vertex_and_per_cell_in_the_layout_of_z():
    """A grid's values as z is laid out (rows of y): per vertex, each facet gets its distinct corners'
    mean; per cell, the cell's own value, both triangles of a cut cell too; NaN only at holes."""
    x, y = np.linspace(0, 6, 7), np.linspace(0, 4, 5)
    z = 0.1 * np.outer(y ** 2, np.sin(x))                       # bent cells: they are cut in two
    z[2, 3] = np.nan                                             # a hole: the 4 cells around it
    per_vertex = np.add.outer(10 * y, x)                         # value 10 y + x at (x, y)
    per_vertex[2, 3] = np.nan                                    # allowed at the hole
    grid = sf.grid(z=z, x=x, y=y, color_by="values", values=per_vertex)
    sf.Scene([grid])
    assert grid.split_cells > 10
    corners = grid.corners()
    values = grid.facet_values(corners)
    distinct = [np.unique(c, axis=0) for c in corners]
    expected = [np.mean(10 * c[:, 1] + c[:, 0]) for c in distinct]
    assert len(values) == grid.facet_count() and np.allclose(values, expected)
    cell = np.add.outer(10 * np.arange(4), np.arange(6)).astype(float)   # cell (i, j) spans y[i..i+1], x[j..j+1]
    by_cell = sf.grid(z=z, x=x, y=y, color_by="values", values=cell)
    low = np.array([c.min(axis=0) for c in corners])
    assert np.array_equal(by_cell.facet_values(corners), 10 * low[:, 1] + low[:, 0])
    bad = per_vertex.copy()
    bad[0, 0] = np.nan
    with pytest.raises(SceneError, match=r"values: is nan \(or masked\) where the surface is drawn"):
        sf.Scene([sf.grid(z=z, x=x, y=y, color_by="values", values=bad)])
    with pytest.raises(SceneError, match=r"values: must be rows of shape \(5, 7\) \(one per vertex\) or \(4, 6\)"):
        sf.Scene([sf.grid(z=z, x=x, y=y, color_by="values", values=np.ones((7, 5)))])


def test_the_zbuffer_oracle_checks_a_figure_with_a_colour_bar():
    """The bar widens the SVG beside the canvas; the oracle checks the figure, which keeps its place."""
    from svgfacets.measure.oracle import wrong_pixels_against_zbuffer
    scene = sf.Scene([sf.surface(color_by="z", resolution=(6, 6))],
                     canvas=sf.Canvas(width=140, height=110), colorbar=sf.Colorbar())
    wrong, checked = wrong_pixels_against_zbuffer(scene)
    assert wrong == 0 and checked > 600


def test_lit_colour_by_value_has_no_specular_patch():
    """lit = true on data coloured by value: ambient + diffuse * cos alone (matplotlib's shaded
    surfaces have no highlight either), while the same surface in a ramp keeps the seed's
    specular patch. Checked against the seed's formula computed here from the frame's normals."""
    x = np.linspace(-1, 1, 16)
    xs, ys = np.meshgrid(x, x)
    z = 0.4 * np.sin(2 * xs) * np.cos(2 * ys)
    light = sf.Light()
    direction = np.asarray(light.direction, dtype=float)

    def frame(**colour):
        return sf.prepare(sf.Scene([sf.grid(z=z, x=x, y=x, lit=True, **colour)], light=light))

    for facets, specular in ((frame(color_by="values", values=z, colormap="viridis").facets, False),
                             (frame().facets, True)):
        cosine = facets.normal @ direction
        plain = np.trunc(np.round(light.ambient + light.diffuse * np.maximum(cosine, 0.0), 9))
        plain = np.clip(np.maximum(plain, 0), 0, 255)
        if specular:
            assert (facets.index > plain).sum() > 0                # the seed's highlight is there
        else:
            assert np.array_equal(facets.index, plain.astype(np.int64))
