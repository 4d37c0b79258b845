"""Any scale draws alike: scenes scaled far from 1 (issue 22, item 5).

The independent answer is the unscaled scene itself. The renderer brings
a scene's scale near 1 by one power of two (``svgfacets/units.py``), and a
power of two keeps every float's mantissa, so:

- a scene scaled by ``2 ** k`` (k = -660, 660: scales 2e-199 and 5e198),
  the zoom fitted or given in px per unit, gives the very bytes of the
  unscaled one: every kind of shape, lines, points, labels, curves, axes,
  the ground and its shadow, parallel and perspective cameras (a given
  distance and target too), tolerance mode, translucency;
- a scene scaled by 1e-200, 1e-100, 1e100 or 1e200 (not powers of two: the
  given numbers themselves round differently) gives the same picture,
  rasterised on a small canvas by cairosvg: few pixels differ, by little
  (the bound and the measured counts are with each test);
- what shows the scene's own numbers keeps them: the axes' tick labels and
  the colour bar's labels are the unscaled ones times the factor;
- the mesh and grid analyses made when a shape is built (merging, winding,
  splitting faces, convexity) decide as at scale 1, and the analytic
  reference traces the same picture;
- a scale floats cannot hold is refused in one line naming the key.

Every render runs with warnings as errors and is checked for nan/inf.
"""

from __future__ import annotations

import math
import re
import warnings

import numpy as np
import pytest

import svgfacets as sf
from svgfacets import Camera, Canvas, Ground, Light, Scene, SceneError, Stats, teapot_data, units
from svgfacets.elements import nice_ticks, tick_text
from svgfacets.scene import scene_from_dict

SIZE = 110


@pytest.fixture(autouse=True)
def warnings_are_errors():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        yield


def render(scene, stats=None) -> str:
    text = sf.render(scene, stats=stats)
    assert "nan" not in text.lower() and "inf" not in text.lower()
    return text


def differing(a: str, b: str, region=None) -> tuple[int, int]:
    """Pixels whose RGBA differ between two SVGs rasterised by cairosvg, and the largest difference."""
    x, y = sf.rasterize(a).astype(int), sf.rasterize(b).astype(int)
    if region is not None:
        x, y = x[region], y[region]
    d = np.abs(x - y).max(axis=-1)
    return int((d > 0).sum()), int(d.max())


# --------------------------------------------------------------------------
# Scenes whose every number in scene units is times s

# A closed box with its top corner raised (a non-planar face: split in two)
# and one face wound the wrong way (flipped by closed = "auto").
BOX = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1.3], [0, 1, 1]], float) - 0.5
BOX_FACES = [[0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4], [2, 3, 7, 6], [0, 4, 7, 3], [1, 5, 6, 2]]


def ground(s):
    return Ground(z=-1.2 * s, corners=[[2.5 * s, 2.5 * s], [-2.5 * s, 2.5 * s], [-2.5 * s, -2.5 * s], [2.5 * s, -2.5 * s]])


def balls(s):
    """Sphere and torus on the ground, with lines, a curve, a point and a label, and the axes."""
    return [sf.sphere(meridians=16, parallels=8, radius=0.6 * s, center=(-0.9 * s, 0.4 * s, 0.0)),
            sf.torus(steps=[20, 10], major_radius=0.8 * s, minor_radius=0.3 * s, center=(0.6 * s, -0.5 * s, 0.1 * s),
                     rotate=(30, 10, 0)),
            sf.line([[-s, -s, 0], [s, s, 0], [s, -s, s]], hidden="dashed", arrow="end"),
            sf.curve(x=f"{s!r}*cos(t)", y=f"{s!r}*sin(t)", z="0", t=[0, 6.283], samples=40),
            sf.point((0, 0, 0.8 * s), label="top"), sf.label("here", (0.5 * s, -s, 0.5 * s)),
            sf.Axes(origin=(-1.5 * s, -1.5 * s, -s))]


def surfaces(s):
    """A mesh, a grid, a formula surface, a parametric surface and Bezier patches, side by side."""
    heights = s * np.add.outer(np.sin(np.linspace(0, 3, 7)), np.cos(np.linspace(0, 2, 8))) * 0.3
    patch = teapot_data.VERTICES[teapot_data.PATCHES].reshape(-1, 4, 4, 3)[:4] * (0.3 * s)
    return [sf.mesh(BOX * s, BOX_FACES, closed="auto", rotate=(15, 25, 0), center=(-1.2 * s, -1.2 * s, 0)),
            sf.grid(z=heights.tolist(), x=[0.3 * s, 1.8 * s], y=[-1.8 * s, -0.3 * s]),
            sf.surface(z=f"0.3*{s!r}*exp(-(x/{s!r})**2-(y/{s!r})**2)", x=(-1.8 * s, -0.3 * s), y=(0.3 * s, 1.8 * s),
                       resolution=(8, 8)),
            sf.parametric(x=f"{s!r}*(1.1+(0.5+0.2*cos(v))*cos(u))", y=f"{s!r}*(1.1+(0.5+0.2*cos(v))*sin(u))",
                          z=f"{s!r}*0.2*sin(v)", resolution=(14, 6)),
            sf.bezier(patches=patch, resolution=(3, 3), center=(0, 0, 0.4 * s))]


def solids(s):
    """A box, the seed's lampshade, pyramids and a profile turned about z."""
    return [sf.box(size=(s, 0.7 * s, 0.5 * s), center=(-1.2 * s, -1.0 * s, 0), rotate=(10, 20, 30)),
            sf.lampshade(bottom_radius=0.6 * s, top_radius=0.3 * s, height=0.8 * s, steps=[16, 2],
                         center=(1.0 * s, -1.0 * s, -0.5 * s)),
            sf.pyramids(length=0.7 * s, level=1, center=(-1.0 * s, 1.0 * s, -0.6 * s)),
            sf.revolve(profile=[[0, -0.6 * s], [0.6 * s, 0], [0.2 * s, 0.6 * s], [0, 0.6 * s]], steps=12,
                       center=(1.0 * s, 1.0 * s, 0))]


def scene(s, shapes=balls, camera=None, **more):
    """The shapes at scale s on the ground, with the camera's distance and target times s, its zoom over s."""
    camera = dict(camera or {})
    if "distance" in camera:
        camera["distance"] *= s
    if "target" in camera:
        camera["target"] = tuple(v * s for v in camera["target"])
    if "zoom" in camera:
        camera["zoom"] /= s
    return Scene(shapes(s), ground=ground(s), canvas=Canvas(width=SIZE, height=SIZE),
                 light=Light(direction=(1, 0.5, 1.5)), camera=Camera(**camera), **more)


CAMERAS = {"parallel": {}, "zoom": {"zoom": 25.0},
           "perspective": {"projection": "perspective"},
           "perspective, given": {"projection": "perspective", "distance": 9.0, "target": (0.2, -0.1, 0.0), "zoom": 30.0}}


# --------------------------------------------------------------------------
# Powers of two: the same bytes

@pytest.mark.parametrize("k", [-660, 660])
@pytest.mark.parametrize("camera", list(CAMERAS))
def test_shapes_and_marks_scaled_by_a_power_of_two_draw_the_same_bytes(camera, k):
    base = render(scene(1.0, balls, CAMERAS[camera]))
    assert render(scene(2.0 ** k, balls, CAMERAS[camera])) == base


@pytest.mark.parametrize("k", [-660, 660])
@pytest.mark.parametrize("camera", ["parallel", "perspective"])
@pytest.mark.parametrize("shapes", [surfaces, solids], ids=["surfaces", "solids"])
def test_meshes_grids_surfaces_and_solids_scaled_by_a_power_of_two_draw_the_same_bytes(shapes, camera, k):
    base = render(scene(1.0, shapes, CAMERAS[camera]))
    assert render(scene(2.0 ** k, shapes, CAMERAS[camera])) == base


@pytest.mark.parametrize("k", [-660, 660])
def test_tolerance_mode_and_translucency_scaled_by_a_power_of_two_draw_the_same_bytes(k):
    def shapes(s):
        return [sf.sphere(radius=0.8 * s, tolerance=1.0),
                sf.bezier(patches=teapot_data.VERTICES[teapot_data.PATCHES].reshape(-1, 4, 4, 3)[:8] * s,
                          resolution=(2, 2), opacity=0.5, center=(0, 0, -0.3 * s)),
                sf.revolution(z=f"0.5*{s!r}*exp(-(r/{s!r})**2)", radius=1.2 * s, steps=(16, 5), tolerance=2.0,
                              center=(0, 0, -1.1 * s))]
    assert render(scene(2.0 ** k, shapes)) == render(scene(1.0, shapes))


def test_a_scene_of_ordinary_scale_is_left_as_it_is():
    # Byte for byte the output it always had: no rescale within 2 ** +-64.
    for s in (1.0, 1e-19, 1e18, 1e-6, 1e12):          # the largest number: the ground's 2.5 s
        given = scene(s)
        assert units.normalised(given) == (given, 0)
    for s in (1e-20, 1e20):                           # beyond: the scale brought into [0.5, 1)
        k = units.normalised(scene(s))[1]
        assert 0.5 <= math.ldexp(2.5 * s, -k) < 1


# --------------------------------------------------------------------------
# Any factor: the same picture

# Measured: 0 pixels (of 110 x 110) differ from the unscaled picture, for
# both scenes, each camera of CAMERAS and each factor (before the rescale,
# at 1e-200 every facet was dropped as of zero area: 1,029 to 2,073 pixels
# off; at 1e-100, 71 to 521, some facets split differently and marks lost;
# 1e100 and 1e200 were refused). The bound allows for the given numbers'
# own rounding, as tests/test_hard_cases.py does for 1e-6 and 1e6.
FACTORS = [1e-200, 1e-100, 1e100, 1e200]


@pytest.mark.parametrize("camera, factors", [("parallel", FACTORS), ("perspective", [1e-200, 1e200])])
def test_shapes_and_marks_at_any_factor_draw_the_same_picture(camera, factors):
    base = render(scene(1.0, balls, CAMERAS[camera]))
    for s in factors:
        stats = Stats()
        count, most = differing(render(scene(s, balls, CAMERAS[camera]), stats), base)
        assert stats.dropped == 0 and stats.drawn > 100
        assert count <= 10 and most <= 2, (s, count, most)


def test_meshes_grids_and_surfaces_at_any_factor_draw_the_same_picture():
    base = render(scene(1.0, surfaces))
    for s in (1e-200, 1e-100, 1e200):
        count, most = differing(render(scene(s, surfaces)), base)
        assert count <= 10 and most <= 2, (s, count, most)


def test_a_scene_file_at_1e_minus_200_draws_the_picture_at_1():
    def table(s):
        return {"canvas": {"width": SIZE, "height": SIZE},
                "camera": {"zoom": 30 / s},
                "ground": {"z": -1.0 * s, "corners": [[2 * s, 2 * s], [-2 * s, 2 * s], [-2 * s, -2 * s], [2 * s, -2 * s]]},
                "shape": [{"kind": "sphere", "radius": 0.8 * s, "meridians": 16, "parallels": 8},
                          {"kind": "mesh", "vertices": (BOX * s + [0, 0, -0.5 * s]).tolist(), "faces": BOX_FACES,
                           "closed": "auto"}],
                "line": [{"points": [[-s, 0, 0], [s, 0, s]]}]}
    count, most = differing(render(scene_from_dict(table(1e-200))), render(scene_from_dict(table(1.0))))
    assert count <= 10 and most <= 2


# --------------------------------------------------------------------------
# The scene's own numbers

def texts(svg: str) -> list[str]:
    return re.findall(r">([^<>]+)</text>", svg)


def numbers(labels) -> np.ndarray:
    return np.array([float(t.replace("\u2212", "-")) for t in labels])


@pytest.mark.parametrize("s", [1e-200, 2.0 ** -660, 1e200])
def test_tick_labels_are_the_scenes_own_numbers(s):
    def axes_scene(s):
        return Scene([sf.sphere(meridians=12, parallels=6, radius=s)], marks=(sf.Axes(style="box", ticks=5),),
                     canvas=Canvas(width=260, height=260))
    base = texts(render(axes_scene(1.0)))
    got = texts(render(axes_scene(s)))
    assert got[-3:] == base[-3:] == ["x", "y", "z"]
    # Round numbers of the scene's own: at 1e-200 and 1e200 the same places
    # as at 1 (-1, -0.5, 0, 0.5, 1 times the factor); at 2 ** -660 round ones
    # of their own (1e-199 apart), the same count within the box.
    values, expected = numbers(got[:-3]), numbers(base[:-3])
    if s in (1e-200, 1e200):
        assert len(values) == len(expected) and np.allclose(values, expected * s, rtol=1e-12, atol=0)
    assert np.all(np.abs(values) <= s * (1 + 1e-12))
    assert any("e" in t for t in got[:-3])                  # not 0.0000000000


def test_tick_text_writes_numbers_of_any_size():
    assert tick_text(np.array([0.0, 2.5e-201, 5e-201])) == ["0", "2.5e\u2212201", "5.0e\u2212201"]
    assert tick_text(np.array([-2e200, 0.0, 2e200])) == ["\u22122e200", "0", "2e200"]
    assert tick_text(np.array([0.25, 0.5])) == ["0.25", "0.50"]          # as before: decimals
    for low, high in ((-3e-250, 7e-250), (1e-20, 4e-20), (0.0, 3e18)):
        values = nice_ticks(low, high, 6)
        assert np.allclose(numbers(tick_text(values)), values, rtol=1e-12, atol=0)


@pytest.mark.parametrize("s", [1e-200, 1e200])
def test_colour_by_height_keeps_the_scenes_values(s):
    def valued(s):
        return Scene([sf.sphere(meridians=16, parallels=8, radius=s, color_by="z")], colorbar=sf.Colorbar(),
                     canvas=Canvas(width=SIZE, height=SIZE))
    base_frame, frame = sf.prepare(valued(1.0)), sf.prepare(valued(s))
    assert np.allclose(frame.ranges, base_frame.ranges * s, rtol=1e-12, atol=0)
    assert np.array_equal(frame.facets.index, base_frame.facets.index)
    base, got = render(valued(1.0)), render(valued(s))
    assert np.allclose(numbers(texts(got)), numbers(texts(base)) * s, rtol=1e-12, atol=0)
    # The figure itself (left of the bar) is the same picture.
    count, most = differing(got, base, (slice(None), slice(0, SIZE)))
    assert count == 0


# --------------------------------------------------------------------------
# What a shape works out when it is built

@pytest.mark.parametrize("s", [1e-200, 1e200])
def test_mesh_analyses_decide_as_at_scale_1(s):
    # BOX_FACES has its last face wound inwards; here the first four are too (and the
    # first face's winding is the one that must change, which only the volume's sign tells).
    inverted = [face[::-1] for face in BOX_FACES[:4]] + BOX_FACES[4:]
    for faces, flipped in ((BOX_FACES, 1), (inverted, 5)):
        one, far = sf.mesh(BOX, faces, closed="auto"), sf.mesh(BOX * s, faces, closed="auto")
        assert (one.closed, one.flipped_faces, one.split_faces) == (True, flipped, 1)
        assert (far.closed, far.flipped_faces, far.split_faces, far.faces) == (True, flipped, 1, one.faces)
        assert np.array_equal(far._pieces, one._pieces)
    cube = BOX.copy()
    cube[6, 2] = 0.5
    assert sf.mesh(cube * s, BOX_FACES, closed="auto").convex and sf.mesh(cube, BOX_FACES, closed="auto").convex
    assert not sf.mesh(BOX * s, BOX_FACES, closed="auto").convex        # the raised corner: not convex


@pytest.mark.parametrize("s", [1e-200, 1e200])
def test_grid_cells_are_cut_as_at_scale_1(s):
    rng = np.random.default_rng(3)
    heights = rng.normal(size=(6, 7))
    one, far = sf.grid(z=heights.tolist()), sf.grid(z=(heights * s).tolist(), x=[0, 6 * s], y=[0, 5 * s])
    assert one.split_cells == far.split_cells > 0 and np.array_equal(one._pieces, far._pieces)


# --------------------------------------------------------------------------
# Scales floats cannot hold: one line naming the key

def test_a_shape_too_small_for_its_place_is_refused():
    # At x = 1, a radius of 1e-200 is below the float's precision: every
    # corner would be 1.0.
    with pytest.raises(SceneError) as error:
        sf.sphere(radius=1e-200, center=(1, 1, 1))
    assert error.value.key == "center[0]" and "1e+12 times the shape's size (1e-200)" in error.value.message
    with pytest.raises(SceneError) as error:
        scene_from_dict({"shape": [{"kind": "torus", "major_radius": 1e-200, "minor_radius": 1e-201,
                                    "center": [0, 3, 0]}]}, "s.toml")
    assert str(error.value).startswith("s.toml: shape[0].center[1]: must lie between")
    sf.sphere(radius=1e-200, center=(1e-189, 0, 0))           # within 1e12 times its size


def test_a_mesh_whose_vertices_coincide_is_refused():
    with pytest.raises(SceneError) as error:
        sf.mesh(1 + 1e-200 * np.eye(3), [[0, 1, 2]])
    assert error.value.key == "vertices" and "all lie at [1.0, 1.0, 1.0]" in error.value.message


def test_numbers_near_the_float_limits_are_refused():
    with pytest.raises(SceneError, match=r"^radius: must lie between -1e\+290 and 1e\+290"):
        sf.sphere(radius=1e300)
    with pytest.raises(SceneError, match=r"^corners\[0\]\[0\]: must lie between -1e\+290 and 1e\+290"):
        Ground(corners=[[1e295, 0], [0, 1], [1, 1]])
    with pytest.raises(SceneError) as error:
        render(Scene([sf.sphere(radius=1e-300)]))
    assert error.value.key == "shape[0]" and "at least 1e-290" in error.value.message
    sf.sphere(radius=1e290)                                  # the largest allowed


def test_a_zoom_beyond_reach_is_refused():
    render(Scene([sf.sphere(radius=1e-200, meridians=8, parallels=4)], camera=Camera(zoom=1e200)))
    with pytest.raises(SceneError) as error:
        render(Scene([sf.sphere(meridians=8, parallels=4)], camera=Camera(zoom=1e150)))
    assert error.value.key == "camera.zoom" and "1e150 px" in error.value.message
    with pytest.raises(SceneError) as error:
        render(Scene([sf.sphere(meridians=8, parallels=4)], camera=Camera(zoom=1e-150)))
    assert error.value.key == "camera.zoom"


def test_a_number_too_small_beside_the_scene_is_named():
    # A radius 1e-330 times the ground's: brought to a scale near 1, it underflows to 0.
    far = Ground(z=-1e200, corners=[[1e200, 1e200], [-1e200, 1e200], [-1e200, -1e200]])
    with pytest.raises(SceneError) as error:
        render(Scene([sf.sphere(radius=1e-130, meridians=8, parallels=4)], ground=far))
    assert error.value.key == "shape[0].radius" and "too far from it in scale" in error.value.message


@pytest.mark.parametrize("s", [1e-200, 2.0 ** 660])
def test_the_analytic_reference_traces_any_scale(s):
    # svgfacets.reference traces the true shapes at the scale the renderer draws at.
    def traced(s):
        return sf.reference(Scene([sf.sphere(radius=0.8 * s, meridians=24, parallels=12),
                                   sf.torus(major_radius=s, minor_radius=0.3 * s, center=(0, 0, -0.5 * s), steps=[24, 12])],
                                  ground=ground(s), canvas=Canvas(width=60, height=60)))
    one, far = traced(1.0), traced(s)
    assert np.array_equal(far.shape, one.shape) and np.array_equal(far.ground, one.ground)
    assert np.abs(far.rgb.astype(int) - one.rgb.astype(int)).max() == 0
