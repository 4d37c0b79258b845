"""``unlit = "auto"``: a mesh's parts turned away from the light stay visible.

Under the seed's rule (``unlit = "background"``) a facet whose index
``ambient + diffuse * cos`` falls below the background index is painted the
background colour, which cuts holes into a mesh's silhouette. ``"auto"``
(the default) clamps the cosine at 0 for meshes and keeps the seed's rule
for its analytic shapes.

References: an icosphere built here with numpy, lit at right angles to the
eye, so that the unlit part of its projected disc is a circular segment
whose area is known in closed form; the disc itself comes from the mesh's
inradius and the camera's zoom, not from the picture.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import svgfacets
from svgfacets.lighting import clamped

SIZE = 160
#: Light at right angles to the default eye (-1/2, -1/2, 1/sqrt 2): half of
#: the visible hemisphere is turned away from it.
SIDE_LIGHT = (1.0, -1.0, 0.0)


def icosphere(subdivisions: int) -> tuple[np.ndarray, np.ndarray]:
    """A unit icosphere: vertices (V, 3), triangles (F, 3) counter-clockwise from outside."""
    t = (1 + 5 ** 0.5) / 2
    vertices = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t),
                (0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
             (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
             (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    points = [np.array(v, float) / np.linalg.norm(v) for v in vertices]
    for _ in range(subdivisions):
        middle, finer = {}, []

        def half(i, j):
            key = (min(i, j), max(i, j))
            if key not in middle:
                m = points[i] + points[j]
                points.append(m / np.linalg.norm(m))
                middle[key] = len(points) - 1
            return middle[key]

        for a, b, c in faces:
            ab, bc, ca = half(a, b), half(b, c), half(c, a)
            finer += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = finer
    vertices, faces = np.array(points), np.array(faces)
    corners = vertices[faces]
    outward = np.einsum("fd,fd->f", np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]),
                        corners.mean(axis=1)) > 0
    faces = np.where(outward[:, None], faces, faces[:, ::-1])
    return vertices, faces


def icosphere_scene(unlit=None, subdivisions=3):
    vertices, faces = icosphere(subdivisions)
    light = svgfacets.Light(direction=SIDE_LIGHT) if unlit is None else svgfacets.Light(direction=SIDE_LIGHT, unlit=unlit)
    scene = svgfacets.Scene([svgfacets.mesh(vertices, faces, closed=True)], light=light,
                            canvas=svgfacets.Canvas(width=SIZE, height=SIZE))
    return scene, vertices, faces


def inner_disc(scene, vertices, faces):
    """Pixels (rows, columns mask) surely inside the silhouette: the projection
    of the ball the mesh holds (its inradius), less 1.5 px; and that ball's radius."""
    corners = vertices[faces]
    normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    normals /= np.linalg.norm(normals, axis=1)[:, None]
    inradius = float(np.abs(np.einsum("fd,fd->f", normals, corners[:, 0])).min())
    view = svgfacets.prepare(scene).view
    cx, cy = view.project(np.zeros((1, 3)))[0]
    radius_px = inradius * view.zoom - 1.5
    v, u = np.mgrid[0:SIZE, 0:SIZE] + 0.5
    return (u - cx) ** 2 + (v - cy) ** 2 < radius_px ** 2, radius_px / view.zoom


def near_background(rgb, scene):
    background = np.array(svgfacets.colors.parse_color(scene.canvas.background), int)
    return np.all(np.abs(rgb[..., :3].astype(int) - background) <= 2, axis=-1)


def test_a_lit_mesh_has_no_background_coloured_pixel_inside_its_silhouette():
    scene, vertices, faces = icosphere_scene()
    assert scene.light.unlit == "auto"
    disc, _ = inner_disc(scene, vertices, faces)
    raster = svgfacets.rasterize(svgfacets.render(scene))
    assert disc.sum() > 0.6 * math.pi * (SIZE / 2 - 24) ** 2    # the disc is most of the sphere
    assert not (near_background(raster, scene) & disc).any()
    # ...and no facet was given the background index
    frame = svgfacets.prepare(scene)
    assert frame.facets.index.min() >= scene.light.ambient


def test_the_seeds_rule_asked_for_still_paints_unlit_facets_the_background():
    """``unlit = "background"`` explicitly: the unlit segment of the disc takes
    the background colour, as much of it as the closed form says."""
    scene, vertices, faces = icosphere_scene("background")
    disc, rho = inner_disc(scene, vertices, faces)
    raster = svgfacets.rasterize(svgfacets.render(scene))
    dark = near_background(raster, scene) & disc
    # index <= background + 2 (within 2 levels of it) where 25 + 180 cos < 23:
    # cos < -2/180, a chord at that distance from the centre (the light lies
    # in the screen plane); the segment beyond it, in a disc of radius rho.
    light = scene.light
    d = (light.ambient - light.background_index - 3) / light.diffuse / rho
    segment = (math.acos(d) - d * math.sqrt(1 - d * d)) / math.pi
    assert dark.sum() / disc.sum() == pytest.approx(segment, abs=0.03)


def test_auto_is_the_seeds_rule_for_analytic_shapes_and_the_clamp_for_meshes():
    side = svgfacets.Light(direction=SIDE_LIGHT)
    for shape in (svgfacets.sphere(meridians=24, parallels=12), svgfacets.torus(steps=[24, 12]), svgfacets.box()):
        assert not clamped(side, shape)
        same = [svgfacets.render(svgfacets.Scene([shape], light=svgfacets.Light(direction=SIDE_LIGHT, unlit=rule),
                                                 canvas=svgfacets.Canvas(width=SIZE, height=SIZE)))
                for rule in ("auto", "background")]
        assert same[0] == same[1]
    scene, _, _ = icosphere_scene(subdivisions=1)
    assert clamped(side, scene.shapes[0])
    ambient = scene.replace(light=svgfacets.Light(direction=SIDE_LIGHT, unlit="ambient"))
    assert svgfacets.render(scene) == svgfacets.render(ambient)
    background = scene.replace(light=svgfacets.Light(direction=SIDE_LIGHT, unlit="background"))
    assert svgfacets.render(scene) != svgfacets.render(background)


def test_a_mixed_scene_resolves_the_rule_per_shape():
    """A mesh beside a sphere: the mesh clamped, the sphere by the seed's rule, in one frame."""
    vertices, faces = icosphere(1)
    scene = svgfacets.Scene([svgfacets.mesh(vertices, faces, closed=True, center=(3, 0, 0)),
                             svgfacets.sphere(meridians=24, parallels=12)],
                            light=svgfacets.Light(direction=SIDE_LIGHT))
    frame = svgfacets.prepare(scene)
    light = scene.light
    cos = frame.facets.normal @ np.asarray(light.direction)
    raw = np.trunc(np.round(light.ambient + light.diffuse * cos, 9))
    mesh, sphere = frame.facets.shape == 0, frame.facets.shape == 1
    dark = raw < light.background_index
    assert (dark & mesh).any() and (dark & sphere).any()
    assert (frame.facets.index[dark & mesh] == light.ambient).all()
    assert (frame.facets.index[dark & sphere] == light.background_index).all()


def test_unlit_accepts_auto_and_names_it_when_wrong():
    with pytest.raises(svgfacets.SceneError) as info:
        svgfacets.Light(unlit="clamp")
    assert info.value.key == "unlit" and "'auto'" in info.value.message
