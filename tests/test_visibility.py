"""Exact hidden surfaces: the hard scenes against the z-buffer oracle (tests/helpers.py)."""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import svgfacets
from svgfacets import Stats
from helpers import (classify_raster, seam_pixels, sphere_figure_classes, wrong_pixels_against_zbuffer)
from test_render import view_of

GALLERY = Path(__file__).resolve().parent.parent / "gallery"


def hard(name, order=None, width=240, height=200):
    scene = svgfacets.load_scene(GALLERY / f"{name}.toml")
    scene = scene.replace(canvas=svgfacets.Canvas(width=width, height=height))
    return scene.replace(order=order) if order else scene


FAILING_PAINTER = ["14-tori-chain", "15-woven-bars", "16-crossing-quads", "19-long-and-small"]


@pytest.mark.parametrize("name", FAILING_PAINTER + ["18-torus-and-sphere"])
def test_exact_order_has_no_wrong_pixel(name):
    size = (480, 400) if name == "18-torus-and-sphere" else (240, 200)    # small facets need room
    for order in ("exact", "auto"):
        wrong, checked = wrong_pixels_against_zbuffer(hard(name, order, *size))
        assert checked > 2000
        assert wrong == 0, order


@pytest.mark.parametrize("name", FAILING_PAINTER)
def test_the_painters_order_gets_them_wrong(name):
    wrong, _ = wrong_pixels_against_zbuffer(hard(name, "painter"))
    assert wrong > 0


@pytest.mark.parametrize("steps, painter_fails", [((24, 12), False), ((12, 8), False), ((8, 6), True)])
def test_interlocked_tori_from_fine_to_coarse(steps, painter_fails):
    """A centroid sort of small facets gets chain links right; coarse ones it does not."""
    shapes = [svgfacets.torus(minor_radius=0.3, steps=list(steps)),
              svgfacets.torus(minor_radius=0.3, steps=list(steps), center=(1, 0, 0), rotate=(90, 0, 30))]
    canvas = svgfacets.Canvas(width=240, height=200)
    painter, _ = wrong_pixels_against_zbuffer(svgfacets.Scene(shapes, order="painter", canvas=canvas))
    exact, _ = wrong_pixels_against_zbuffer(svgfacets.Scene(shapes, order="exact", canvas=canvas))
    assert exact == 0
    assert (painter > 0) == painter_fails


@pytest.mark.parametrize("order, right", [("auto", True), ("exact", True), ("painter", False)])
def test_sunk_sphere_against_the_analytic_figure(order, right):
    """The ground's plane orders what lies below it; the shadow is the upper half's.

    The painter's algorithm as the seed draws it (ground first, then the
    sorted facets) paints the buried half over the ground.
    """
    scene = hard("17-sunk-sphere", order, width=240, height=240).replace(
        canvas=svgfacets.Canvas(width=240, height=240, background="#ffffff"))
    view = view_of(scene)
    expected, distance = sphere_figure_classes(scene, view)
    got = classify_raster(svgfacets.rasterize(svgfacets.render(scene)), scene)
    far = distance > 1
    wrong = int(((got != expected) & far).sum())
    assert (wrong == 0) if right else (wrong > 100)
    counts = np.bincount(expected[far].ravel(), minlength=4)
    assert np.all(counts > 100)


def test_coarse_torus_with_a_sphere_through_its_hole():
    """At the gallery's tessellation both orders are right; with a coarse torus
    the painter's sort draws wrong facets on top, the exact order none."""
    shapes = [svgfacets.torus(minor_radius=0.25, steps=[6, 4]),
              svgfacets.sphere(radius=0.7, meridians=32, parallels=16, ramp="blue")]
    canvas = svgfacets.Canvas(width=300, height=240)
    assert wrong_pixels_against_zbuffer(svgfacets.Scene(shapes, order="painter", canvas=canvas))[0] > 0
    assert wrong_pixels_against_zbuffer(svgfacets.Scene(shapes, order="exact", canvas=canvas))[0] == 0


def test_auto_keeps_the_cheap_path_for_one_convex_shape():
    stats = Stats()
    svgfacets.render(svgfacets.Scene([svgfacets.sphere(meridians=24, parallels=12)]), stats=stats)
    assert stats.order.startswith("cull")
    stats = Stats()
    text = svgfacets.render(hard("15-woven-bars"), stats=stats)
    assert stats.order.startswith("exact") and "in cycles" in stats.order and " split" in stats.order
    assert "exact;" in text                             # the SVG's <desc> says so too


def test_only_facets_in_cycles_are_split():
    stats = Stats()
    svgfacets.render(hard("19-long-and-small"), stats=stats)     # no cycle: nothing to split
    assert "0 in cycles, 0 split" in stats.order
    stats = Stats()
    svgfacets.render(hard("16-crossing-quads"), stats=stats)     # a crossing: both are in the cycle
    assert "2 in cycles, 1 split" in stats.order


def test_fragments_open_no_seams():
    scene = hard("15-woven-bars", width=300, height=240)
    count, _, interior = seam_pixels(scene)
    assert interior > 3000
    assert count == 0


def scaled(scene, factor):
    """The same scene with every length multiplied by ``factor``."""
    shapes = []
    for shape in scene.shapes:
        changes = {"center": tuple(factor * c for c in shape.center)}
        if isinstance(shape, svgfacets.Box):
            changes["size"] = tuple(factor * c for c in shape.size)
        if isinstance(shape, svgfacets.Mesh):
            changes["vertices"] = tuple(tuple(factor * c for c in v) for v in shape.vertices)
        if isinstance(shape, svgfacets.Torus):
            changes.update(major_radius=factor * shape.major_radius, minor_radius=factor * shape.minor_radius)
        shapes.append(replace(shape, **changes))
    return scene.replace(shapes=tuple(shapes))


@pytest.mark.parametrize("name", ["15-woven-bars", "16-crossing-quads", "14-tori-chain"])
@pytest.mark.parametrize("factor", [1e-6, 1e6])
def test_scaled_scenes_give_the_same_picture(name, factor):
    scene = hard(name)
    base = svgfacets.rasterize(svgfacets.render(scene)).astype(int)
    other = svgfacets.rasterize(svgfacets.render(scaled(scene, factor))).astype(int)
    differing = np.any(np.abs(base - other) > 2, axis=-1)
    assert differing.sum() <= 4
    wrong, _ = wrong_pixels_against_zbuffer(scaled(scene, factor))
    assert wrong == 0


def test_box_faces_point_outwards_and_the_box_is_convex():
    box = svgfacets.box(center=(1, 2, 3), size=(1, 2, 3), rotate=(10, 20, 30))
    corners = box.corners()
    normals = np.cross(corners[:, 2] - corners[:, 0], corners[:, 3] - corners[:, 1])
    assert np.all(np.einsum("ij,ij->i", normals, corners.mean(axis=1) - (1, 2, 3)) > 0)
    areas = 0.5 * np.linalg.norm(normals, axis=1)
    assert np.isclose(areas.sum(), 2 * (1 * 2 + 2 * 3 + 1 * 3))
    assert box.convex and box.closed


def test_mesh_from_numpy_arrays():
    vertices = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)
    faces = np.array([[0, 2, 1], [0, 1, 3], [1, 2, 3], [2, 0, 3]])
    tetra = svgfacets.mesh(vertices, faces)
    assert tetra.closed and tetra.convex
    dent = svgfacets.mesh(np.vstack([vertices, [[0.2, 0.2, 0.2]]]),
                          [[0, 2, 1], [0, 1, 4], [1, 3, 4], [0, 4, 3], [1, 2, 3], [2, 0, 3]])
    assert not dent.convex
    hexagon = svgfacets.mesh([[np.cos(a), np.sin(a), 0] for a in np.linspace(0, 2 * np.pi, 6, endpoint=False)],
                             [[0, 1, 2, 3, 4, 5]], closed=False)
    corners = hexagon.corners()
    area = 0.5 * np.linalg.norm(np.cross(corners[:, 2] - corners[:, 0], corners[:, 3] - corners[:, 1]), axis=1).sum()
    assert np.isclose(area, 3 * np.sqrt(3) / 2)          # the fan covers the hexagon exactly


@pytest.mark.parametrize("params, key", [
    (dict(vertices=[[0, 0, 0], [1, 0, 0]], faces=[[0, 1, 1]]), "vertices"),
    (dict(vertices=[[0, 0, 0], [1, 0, 0], [0, 1, 0]], faces=[[0, 1, 5]]), "faces[0][2]"),
    (dict(vertices=[[0, 0, 0], [1, 0, 0], [0, 1, 0]], faces=[[0, 1]]), "faces[0]"),
    (dict(vertices=[[0, 0, 0], [1, 0, 0], [0, 1, float("nan")]], faces=[[0, 1, 2]]), "vertices"),
])
def test_bad_meshes_name_the_key(params, key):
    with pytest.raises(svgfacets.SceneError) as error:
        svgfacets.mesh(**params)
    assert error.value.key == key
