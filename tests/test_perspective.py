"""The perspective camera: positions, the warp's properties, near-plane
clipping, ground and shadow, and the hard scenes against the z-buffer oracle.

Independent answers:

- screen positions: the issue's formula ``origin + zoom * D / (D - d) *
  (r, -u)`` written out here from the README's eye, right and up vectors
  (``eye_basis``), on the SVG's own path and on the frame's facets;
- the warp: coplanarity of warped planar polygons, the order along a ray
  from the eye, the side of a warped plane, all checked numerically;
- near-plane clipping: each pixel's ray from the eye meets a floor that
  reaches behind the eye (analytic coverage), and the screen winding of
  clipped facets against the world's facing (an inverted polygon winds
  the other way);
- the seed's sphere, ground and shadow: per-pixel classes by casting rays
  from the eye (sphere, ground, the seed's own shadow test ``|B - c + Q S| < R``);
- the exact order: :func:`svgfacets.measure.oracle.perspective_zbuffer`,
  rays from the eye onto the world facets, which never uses the renderer's
  warp; the painter's order must fail there (the oracle has teeth).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

import svgfacets
from svgfacets import Camera, Canvas, Ground, Light, Scene, SceneError
from svgfacets.geometry import signed_area2
from svgfacets.lighting import shade
from svgfacets.measure.oracle import wrong_pixels_against_zbuffer
from svgfacets.projection import HALF_ANGLE, NEAR
from helpers import classify_raster, eye_basis, parse_path, plain_ids

GALLERY = Path(__file__).resolve().parent.parent / "gallery"
WHITE = "#ffffff"


def formula(points, alpha, azimuth, target, distance, zoom, origin):
    """The issue's perspective: ``origin + zoom * D / (D - d) * (r, -u)``, all measured from the target."""
    eye, right, up = eye_basis(alpha, azimuth)
    rel = np.asarray(points, float) - np.asarray(target, float)
    d, r, u = rel @ eye, rel @ right, rel @ up
    k = zoom * distance / (distance - d)
    return np.stack([origin[0] + k * r, origin[1] - k * u], axis=-1)


CAMERA = dict(alpha=30.0, azimuth=200.0, target=(0.2, 0.1, 0.0), distance=3.0, zoom=100.0, origin=(80.0, 70.0))


def perspective(**changes):
    return Camera(projection="perspective", **{**CAMERA, **changes})


# --------------------------------------------------------------------------
# Where points land


def test_a_triangle_lands_where_the_formula_says():
    vertices = [[0, 0, 0], [1, 0, 0.5], [0.3, 1, -0.2]]
    triangle = svgfacets.mesh(vertices=vertices, faces=[[0, 1, 2]], closed=False)
    scene = Scene([triangle], camera=perspective(), canvas=Canvas(width=160, height=140))
    text = svgfacets.render(scene)
    d = plain_ids(text).split('<g id="facets"><path d="')[1].split('"')[0]
    (loop,) = parse_path(d)
    expected = np.rint(formula(vertices, **CAMERA) * 10).astype(np.int64)     # precision 1: 10 units a px
    assert sorted(map(tuple, loop.tolist())) == sorted(map(tuple, expected.tolist()))


@pytest.mark.parametrize("alpha, azimuth", [(30, 200), (-20, 45), (70, 300)])
def test_every_corner_lands_where_the_formula_says(alpha, azimuth):
    camera = dict(CAMERA, alpha=alpha, azimuth=azimuth, distance=4.0)
    scene = Scene([svgfacets.torus(steps=[12, 8]), svgfacets.sphere(meridians=8, parallels=4, center=(0.5, 0, 1))],
                  camera=Camera(projection="perspective", **camera))
    frame = svgfacets.prepare(scene)
    world = frame.world.corners
    assert frame.clipped == 0 and frame.facets.corners.shape == world.shape
    assert_allclose(frame.view.project(frame.facets.corners), formula(world, **camera), rtol=0, atol=1e-9)


def test_the_target_plane_keeps_the_zoom_and_the_origin_is_the_targets():
    camera = perspective()
    view = svgfacets.prepare(Scene([svgfacets.sphere(meridians=8, parallels=4)], camera=camera)).view
    eye, right, up = eye_basis(CAMERA["alpha"], CAMERA["azimuth"])
    target = np.array(CAMERA["target"])
    on_plane = target + np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]]) @ np.stack([right, up, eye])
    screen = view.project(view.warp(on_plane))
    assert_allclose(screen[0], CAMERA["origin"], atol=1e-9)
    assert_allclose(screen[1] - screen[0], [CAMERA["zoom"], 0], atol=1e-9)
    assert_allclose(screen[2] - screen[0], [0, -CAMERA["zoom"]], atol=1e-9)


def test_defaults_centre_the_target_and_fit_the_scene():
    """Target: the middle of the box around the scene; distance: its bounding
    sphere about the target fills a cone of HALF_ANGLE; zoom and origin: the
    projected points fill the canvas less the margin, centred."""
    shapes = [svgfacets.box(center=(1, 2, 0.5), size=(2, 1, 1)), svgfacets.box(center=(-1, 0, 0), size=(1, 1, 3))]
    canvas = Canvas(width=300, height=200, margin=20)
    frame = svgfacets.prepare(Scene(shapes, camera=Camera(projection="perspective"), canvas=canvas))
    points = np.concatenate([s.corners().reshape(-1, 3) for s in shapes])
    low, high = points.min(axis=0), points.max(axis=0)
    target = (low + high) / 2
    distance = np.linalg.norm(points - target, axis=1).max() / math.sin(math.radians(HALF_ANGLE))
    view = frame.view
    assert_allclose(view.target, target, atol=1e-12)
    assert view.distance == pytest.approx(distance, rel=1e-12)
    screen = formula(points, 45, 225, target, distance, view.zoom, view.target_screen())
    span = screen.max(axis=0) - screen.min(axis=0)
    middle = (screen.max(axis=0) + screen.min(axis=0)) / 2
    assert min(260 / span[0], 160 / span[1]) == pytest.approx(1.0, rel=1e-9)      # fills it on one axis
    assert_allclose(middle, [150, 100], atol=1e-6)


def test_parallel_ignores_distance_and_target():
    scene = Scene([svgfacets.torus(steps=[12, 8])], ground=Ground())
    keyed = scene.replace(camera=Camera(distance=2.0, target=(1, 1, 1)))
    assert svgfacets.render(keyed) == svgfacets.render(scene)


# --------------------------------------------------------------------------
# The warp


def test_the_warp_keeps_planes_rays_and_sides():
    view = svgfacets.prepare(Scene([svgfacets.sphere(meridians=8, parallels=4)], camera=perspective())).view
    rng = np.random.default_rng(5)
    # Planar polygons stay planar.
    base, a, b = rng.uniform(-1, 1, (3, 50, 3))
    polygons = base[:, None] + rng.uniform(-1, 1, (50, 6, 1)) * a[:, None] + rng.uniform(-1, 1, (50, 6, 1)) * b[:, None]
    warped = view.warp(polygons)
    normal = np.cross(warped[:, 1] - warped[:, 0], warped[:, 2] - warped[:, 0])
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    off = np.einsum("nkj,nj->nk", warped - warped[:, :1], normal)
    assert np.abs(off).max() < 1e-9
    # A ray from the eye becomes a line along the eye vector, its order kept.
    eye_point = view.target + view.distance * view.eye
    direction = rng.normal(size=3)
    direction -= 3 * view.eye
    ray = eye_point + np.linspace(0.5, 6, 40)[:, None] * direction
    image = view.warp(ray)
    across = image - image[0]
    assert_allclose(across - np.outer(across @ view.eye, view.eye), 0, atol=1e-9)
    assert np.all(np.diff(view.depth(image)) > 0)
    # A warped plane keeps each point on its side.
    points = rng.uniform(-2, 2, (500, 3))
    points = points[(points - view.target) @ view.eye < view.distance * (1 - 2 * NEAR)]
    n, c = np.array([0.3, -0.2, 1.0]), 0.4
    wn, wc = view.warp_plane(n, c)
    assert np.array_equal(np.sign(points @ n + c), np.sign(view.warp(points) @ wn + wc))


def test_segments_are_cut_at_the_near_plane():
    view = svgfacets.prepare(Scene([svgfacets.sphere(meridians=8, parallels=4)], camera=perspective())).view
    eye_point = view.target + view.distance * view.eye
    starts = np.array([view.target, view.target, eye_point + view.eye])
    ends = np.array([view.target + 0.5, eye_point + 2 * view.eye, eye_point + 3 * view.eye])
    a, b, kept = view.clip_segments(starts, ends)
    assert kept.tolist() == [True, True, False]
    assert_allclose(a, starts[:2])
    assert_allclose(b[0], ends[0])
    assert (b[1] - view.target) @ view.eye == pytest.approx(view.distance * (1 - NEAR))


# --------------------------------------------------------------------------
# The near plane


def test_clipped_facets_keep_their_winding():
    """Triangles reaching behind the eye: each part drawn winds as the world
    facet faces the eye; a corner behind the eye, projected as it is, would
    flip it."""
    camera = perspective(distance=1.5)
    view = svgfacets.prepare(Scene([svgfacets.sphere(meridians=8, parallels=4)], camera=camera)).view
    eye_point = view.target + view.distance * view.eye
    rng = np.random.default_rng(11)
    triangles = eye_point + rng.uniform(-2, 2, (400, 3, 3))
    parts, kept = view.in_view(triangles)
    normals = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
    facing = np.einsum("ij,ij->i", normals, eye_point - triangles[:, 0])
    ahead = view.distance * (1 - NEAR) - (triangles - view.target) @ view.eye
    crossing = (ahead.min(axis=1) < 0) & (ahead.max(axis=1) > 0)
    assert crossing.sum() > 100 and kept[crossing].sum() > 100
    winding = signed_area2(view.project(parts))          # y down: negative = counter-clockwise on screen
    big = np.abs(winding) > 1e-6
    assert np.array_equal(np.sign(winding[big]), -np.sign(facing[kept][big]))
    # In view space the near plane d = D - near lies at d w = D (D - near) / near.
    limit = view.distance * (1 - NEAR) / NEAR
    assert np.all(np.einsum("nkj,j->nk", parts - view.target, view.eye) <= limit * (1 + 1e-9))


def floor_coverage(camera, width, height, half_width=3.0, y_range=(-20.0, 20.0)):
    """Pixels whose ray from the eye meets the floor z = 0 (|x| <= half_width, y in y_range) ahead of the eye."""
    eye, right, up = eye_basis(camera.alpha, camera.azimuth)
    target, distance = np.asarray(camera.target, float), camera.distance
    eye_point = target + distance * eye
    u, v = np.meshgrid(np.arange(width) + 0.5, np.arange(height) + 0.5)
    a = (u - camera.origin[0]) / camera.zoom
    b = -(v - camera.origin[1]) / camera.zoom
    ray = a[..., None] * right + b[..., None] * up - distance * eye
    t = np.divide(-eye_point[2], ray[..., 2], out=np.full(a.shape, -1.0), where=ray[..., 2] != 0)
    hit = eye_point + t[..., None] * ray
    return (t > 0) & (np.abs(hit[..., 0]) <= half_width) & (hit[..., 1] >= y_range[0]) & (hit[..., 1] <= y_range[1])


def test_a_floor_reaching_behind_the_eye_is_clipped_not_inverted():
    camera = Camera(projection="perspective", alpha=20, azimuth=270, target=(0, 2, 0), distance=6,
                    zoom=20, origin=(80, 60))
    floor = svgfacets.mesh(vertices=[[-3, -20, 0], [3, -20, 0], [3, 20, 0], [-3, 20, 0]], faces=[[0, 1, 2, 3]],
                           closed=False, ramp="green")
    scene = Scene([floor], camera=camera, canvas=Canvas(width=160, height=160, background=WHITE))
    stats = svgfacets.Stats()
    raster = svgfacets.rasterize(svgfacets.render(scene, stats=stats))[..., :3].astype(int)
    painted = np.any(np.abs(raster - 255) > 2, axis=-1)
    expected = floor_coverage(camera, 160, 160)
    # Away from the floor's outline (1 px), the raster is the analytic coverage.
    near_edge = np.zeros_like(expected)
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            near_edge |= np.roll(np.roll(expected, dy, 0), dx, 1) != expected
    assert expected.sum() > 5000 and (~expected).sum() > 5000
    assert int(((painted != expected) & ~near_edge).sum()) == 0
    assert stats.clipped == 0 and stats.drawn == 1


def test_the_eye_inside_the_scene_needs_a_zoom():
    boxes = [svgfacets.box(center=(0, y, 0.5)) for y in (-4, 0, 4)]
    with pytest.raises(SceneError) as info:
        svgfacets.render(Scene(boxes, camera=Camera(projection="perspective", alpha=5, azimuth=270,
                                                    target=(0, 2, 0.5), distance=4)))
    assert info.value.key == "camera.distance"
    assert "must be more than" in info.value.message and "camera.zoom" in info.value.message
    least = float(info.value.message.split("must be more than ")[1].split(" ")[0])
    fitted = Scene(boxes, camera=Camera(projection="perspective", alpha=5, azimuth=270, target=(0, 2, 0.5),
                                        distance=least), canvas=Canvas(width=120, height=100))
    stats = svgfacets.Stats()
    svgfacets.render(fitted, stats=stats)                   # the distance it names is allowed
    assert stats.clipped == 0
    stats = svgfacets.Stats()
    scene = Scene(boxes, camera=Camera(projection="perspective", alpha=5, azimuth=270, target=(0, 2, 0.5),
                                       distance=4, zoom=80), canvas=Canvas(width=120, height=100))
    text = svgfacets.render(scene, stats=stats)
    assert stats.clipped > 0 and "behind the near plane" in text
    assert wrong_pixels_against_zbuffer(scene)[0] == 0


@pytest.mark.parametrize("table, words", [
    ({"projection": "fisheye"}, "must be one of 'parallel', 'perspective'"),
    ({"projection": "perspective", "distance": 0}, "must be > 0"),
    ({"projection": "perspective", "target": [0, 0]}, "target"),
])
def test_bad_cameras_are_refused_at_their_key(table, words):
    with pytest.raises(SceneError) as info:
        svgfacets.scene.scene_from_dict({"camera": table})
    assert info.value.key.startswith("camera.") and words in str(info.value)


# --------------------------------------------------------------------------
# Lighting, ground and shadow


def test_the_highlight_looks_towards_the_eye_point():
    """A flat two-sided grid: the seed's shading with, for each facet, the
    unit vector from its centroid to the eye, not one eye vector."""
    plane = svgfacets.surface(z="0*x", x=[-2, 2], y=[-2, 2], resolution=[16, 16])
    light = Light(direction=(0.2, 0.1, 1.0), specular_threshold=0.97)
    scene = Scene([plane], camera=perspective(alpha=60, distance=2.5), light=light)
    frame = svgfacets.prepare(scene)
    eye, _, _ = eye_basis(60, CAMERA["azimuth"])
    eye_point = np.array(CAMERA["target"]) + 2.5 * eye
    towards = eye_point - frame.world.corners.mean(axis=1)
    towards /= np.linalg.norm(towards, axis=1, keepdims=True)
    expected = shade(frame.world.normal, light, towards, np.zeros(len(towards), bool))
    assert np.array_equal(frame.world.index, expected)
    assert len(np.unique(expected)) > 3                          # the highlight is a patch, not the whole plane
    assert not np.array_equal(expected, shade(frame.world.normal, light, frame.view.eye))


def sphere_ground_classes(scene, view, offsets=(-1.5, 0.0, 1.5)):
    """Per pixel, the class by rays from the eye (0 background, 1 sphere, 2 ground, 3 shadow),
    and whether every point within ``offsets`` of the centre has that class."""
    sphere, ground = scene.shapes[0], scene.ground
    center, radius = np.asarray(sphere.center, float), sphere.radius
    light = np.asarray(scene.light.direction, float)
    eye, right, up = eye_basis(scene.camera.alpha, scene.camera.azimuth)
    eye_point = view.target + view.distance * eye
    origin = view.target_screen()
    corners = np.asarray(ground.corners, float)
    w, h = scene.canvas.width, scene.canvas.height
    found = []
    for dy in offsets:
        for dx in offsets:
            u, v = np.meshgrid(np.arange(w) + 0.5 + dx, np.arange(h) + 0.5 + dy)
            ray = (((u - origin[0]) / view.zoom)[..., None] * right - ((v - origin[1]) / view.zoom)[..., None] * up
                   - view.distance * eye)
            rel = eye_point - center
            a, b, c = (ray * ray).sum(-1), 2 * (ray * rel).sum(-1), rel @ rel - radius ** 2
            disc = b * b - 4 * a * c
            t_sphere = np.where(disc > 0, (-b - np.sqrt(np.maximum(disc, 0))) / (2 * a), np.inf)
            down = ray[..., 2] < 0
            t_ground = np.where(down, (ground.z - eye_point[2]) / np.where(down, ray[..., 2], -1.0), np.inf)
            spot = eye_point + np.where(np.isfinite(t_ground), t_ground, 0.0)[..., None] * ray
            inside = ((spot[..., 0] >= corners[:, 0].min()) & (spot[..., 0] <= corners[:, 0].max())
                      & (spot[..., 1] >= corners[:, 1].min()) & (spot[..., 1] <= corners[:, 1].max()))
            towards = spot - center
            q = -(towards @ light)                           # the seed's shadow test
            shadowed = ((towards + q[..., None] * light) ** 2).sum(-1) < radius ** 2
            on_ground = inside & np.isfinite(t_ground) & (t_ground < t_sphere)
            found.append(np.where(t_sphere < np.inf, 1, np.where(on_ground, np.where(shadowed, 3, 2), 0)))
    found = np.stack(found)
    return found[len(found) // 2], np.all(found == found[0], axis=0)


@pytest.mark.parametrize("alpha, azimuth, distance", [(45, 225, None), (35, 200, 3.5)])
def test_sphere_ground_and_shadow_in_perspective(alpha, azimuth, distance):
    scene = Scene([svgfacets.sphere(meridians=64, parallels=32)], ground=Ground(),
                  camera=Camera(projection="perspective", alpha=alpha, azimuth=azimuth, distance=distance),
                  canvas=Canvas(width=160, height=160, background=WHITE))
    view = svgfacets.prepare(scene).view
    expected, settled = sphere_ground_classes(scene, view)
    got = classify_raster(svgfacets.rasterize(svgfacets.render(scene)), scene)
    counts = np.bincount(expected[settled].ravel(), minlength=4)
    assert np.all(counts > 200)
    assert int(((got != expected) & settled).sum()) == 0


# --------------------------------------------------------------------------
# The hard scenes against the z-buffer oracle


def hard(name, camera, width=240, height=200):
    scene = svgfacets.load_scene(GALLERY / f"{name}.toml")
    return scene.replace(canvas=Canvas(width=width, height=height), camera=camera)


CLOSE = Camera(projection="perspective", alpha=25, azimuth=200, distance=3.0)


@pytest.mark.parametrize("name, camera", [
    ("14-tori-chain", Camera(projection="perspective")), ("14-tori-chain", CLOSE),
    ("15-woven-bars", CLOSE), ("16-crossing-quads", CLOSE), ("19-long-and-small", Camera(projection="perspective")),
])
def test_hard_scenes_in_perspective_have_no_wrong_pixel(name, camera):
    wrong, checked = wrong_pixels_against_zbuffer(hard(name, camera))
    assert checked > 2000
    assert wrong == 0


def test_sunk_sphere_and_torus_with_sphere_in_perspective():
    sunk = hard("17-sunk-sphere", Camera(projection="perspective", alpha=25, azimuth=200, distance=4.0), 240, 240)
    sunk = sunk.replace(shapes=(svgfacets.sphere(center=(0, 0, -1), meridians=24, parallels=12),))
    for scene, least in ((sunk, 4000), (hard("18-torus-and-sphere", Camera(projection="perspective", distance=4.0),
                                              320, 260), 10000)):
        wrong, checked = wrong_pixels_against_zbuffer(scene)
        assert checked > least
        assert wrong == 0
    # The painter's order as the seed draws it paints the buried half over the ground.
    assert wrong_pixels_against_zbuffer(sunk.replace(order="painter"))[0] > 100


def test_the_painters_order_is_wrong_in_perspective_too():
    wrong, _ = wrong_pixels_against_zbuffer(hard("15-woven-bars", CLOSE).replace(order="painter"))
    assert wrong > 50
