"""The ray-cast reference (svgfacets.measure.reference) against independent answers.

Independent answers and tolerances:

- sphere, ground and shadow: the analytic classes of ``tests/helpers.py``
  (``sphere_figure_classes``), equal on every pixel farther than 1 px from an
  analytic boundary (measured: equal on every pixel);
- the ramp index at sphere pixels: :func:`svgfacets.lighting.shade` of the
  analytic normal, and the seed's formula written out again here;
- torus: from straight above its silhouette is the annulus of area
  ``4 pi R r`` (within 1 %; measured 0.2 % at 200 px); edge-on a band
  ``2 (R + r)`` by ``2 r`` (within 2 px); standing up (rotated 90 degrees
  about x) and seen from above, a stadium ``4 R r + pi r^2`` (1 %); the
  depth at sampled pixels, and the shadow of sampled ground points, against
  the roots of the ray's quartic by ``numpy.roots``;
- surface: the depth at sampled pixels against the first sign change of
  ``z - f`` on a dense sampling of the ray; a surface of revolution is the
  same as the surface ``z = f(sqrt(x^2 + y^2))`` where both are seen;
- against the SVG render: the raster's non-background mask equals the
  reference's except within 1 px of the outline (the distance measured on a
  5x finer reference), and the raster's ramp index differs inside by a
  small mean, bounded below from the facets' angular size.
"""

from __future__ import annotations

import numpy as np
import pytest

import svgfacets
from svgfacets.lighting import shade
from svgfacets.measure.reference import TOLERANCE, reference
from helpers import pixel_rays, seed_index, sphere_figure_classes


def white(scene):
    c = scene.canvas
    return scene.replace(canvas=svgfacets.Canvas(width=c.width, height=c.height, background="#ffffff"))


def raster_mask(scene):
    """Pixels of the render's raster that are not the (white) background."""
    rgb = svgfacets.rasterize(svgfacets.render(scene))[..., :3].astype(int)
    return rgb, np.any(rgb != 255, axis=-1)


def near_outline(scene, factor=5):
    """Pixels whose centre lies within 1 px of the outline of the shapes' union.

    Measured on the reference at ``factor`` (odd) times the resolution: the
    fine samples within 1 px of a pixel centre (the centre is one of them)
    are not all on shapes or all off them.
    """
    fine = reference(scene, scale=factor).shape >= 0
    h, w = scene.canvas.height, scene.canvas.width
    rows, cols = np.mgrid[0:h, 0:w]
    centre_r, centre_c = rows * factor + factor // 2, cols * factor + factor // 2
    padded = np.pad(fine, factor, mode="edge")
    low, high = np.ones((h, w), bool), np.zeros((h, w), bool)
    for dy in range(-factor, factor + 1):
        for dx in range(-factor, factor + 1):
            if dx * dx + dy * dy <= factor * factor:
                seen = padded[centre_r + dy + factor, centre_c + dx + factor]
                low &= seen
                high |= seen
    return low != high


# --------------------------------------------------------------------------
# Sphere, ground and shadow against the analytic figure

SPHERE_SCENES = {
    "seed": svgfacets.seed_scene().replace(canvas=svgfacets.Canvas(width=200, height=200)),
    "moved": svgfacets.Scene(
        [svgfacets.sphere(center=(0.3, -0.2, 0.1), radius=0.8, meridians=96, parallels=64)],
        ground=svgfacets.Ground(z=-0.9, corners=[[2.5, 2.5], [-2.5, 2.5], [-2.5, -2.5], [2.5, -2.5]]),
        camera=svgfacets.Camera(alpha=30, azimuth=300), light=svgfacets.Light(direction=(1, 0.5, 1.5)),
        canvas=svgfacets.Canvas(width=240, height=200)),
    "below": svgfacets.Scene(
        [svgfacets.sphere(center=(0, 0, -0.5), meridians=48, parallels=24)], ground=svgfacets.Ground(z=0.0),
        camera=svgfacets.Camera(alpha=-30), canvas=svgfacets.Canvas(width=200, height=200)),
}


@pytest.mark.parametrize("name, scale", [("seed", 1), ("seed", 2), ("moved", 1), ("below", 1)])
def test_sphere_ground_and_shadow_match_the_analytic_classes(name, scale):
    scene = SPHERE_SCENES[name]
    ref = reference(scene, scale=scale)
    expected, distance = sphere_figure_classes(scene, ref.view, scale)
    far = distance > 1.0
    assert int(((ref.classes != expected) & far).sum()) == 0
    # The seed's shadow: class 3 is the analytic ellipse test.
    assert np.array_equal(ref.shadow[far], (expected == 3)[far])
    counts = np.bincount(expected[far].ravel(), minlength=4)
    if name == "below":
        assert counts[3] == 0 and not ref.shadow.any()      # the shadow is on the side not seen
        assert counts[2] > 1000
    else:
        assert np.all(counts > 300 * scale ** 2)
    assert np.array_equal(ref.index >= 0, ref.shape >= 0)
    assert np.all(np.isinf(ref.depth[expected == 0]))


def test_sphere_index_is_the_seed_shading_of_the_analytic_normal():
    scene = SPHERE_SCENES["seed"]
    ref = reference(scene)
    view, light = ref.view, scene.light
    eye, s = np.asarray(view.eye), np.asarray(light.direction)
    line = pixel_rays(scene, view)
    along = line @ eye
    miss2 = np.einsum("...i,...i->...", line, line) - along ** 2
    on = ref.shape == 0
    assert np.array_equal(on, miss2 < 1.0)             # the unit sphere at the origin
    point = line[on] + np.sqrt(1.0 - miss2[on])[:, None] * eye
    assert np.allclose(ref.depth[on], -(point @ eye), atol=1e-12)
    analytic = shade(point, light, eye)                 # unit normal = the point itself
    assert np.array_equal(ref.index[on], analytic)
    brightest = np.unravel_index(np.argmax(np.where(on, ref.index, -1)), on.shape)
    assert ref.index[brightest] > 205                   # in the specular patch
    normal = line[brightest] + np.sqrt(1.0 - miss2[brightest]) * eye
    assert ref.index[brightest] == seed_index(normal, s, eye) == shade(normal[None], light, eye)[0]
    ramp = scene.shapes[0].palette(light)
    assert np.array_equal(ref.rgb[on], ramp[ref.index[on]])


def test_nearest_of_two_spheres_wins():
    a = svgfacets.sphere(center=(0.4, 0.0, 0.0), radius=0.7, meridians=24, parallels=12)
    b = svgfacets.sphere(center=(-0.5, -0.3, 0.2), radius=0.6, ramp="blue", meridians=24, parallels=12)
    scene = svgfacets.Scene([a, b], canvas=svgfacets.Canvas(width=160, height=160))
    ref = reference(scene)
    line = pixel_rays(scene, ref.view)
    eye = np.asarray(ref.view.eye)
    depths = []
    for shape in (a, b):
        rel = line - np.asarray(shape.center)
        along = rel @ eye
        miss2 = np.einsum("...i,...i->...", rel, rel) - along ** 2
        entry = along - np.sqrt(np.maximum(shape.radius ** 2 - miss2, 0))   # depth t of o - t eye
        depths.append(np.where(miss2 < shape.radius ** 2, entry, np.inf))
    nearest = np.where(np.isinf(np.minimum(*depths)), -1, np.argmin(depths, axis=0))
    assert np.array_equal(ref.shape, nearest)
    assert (nearest == 0).sum() > 1000 and (nearest == 1).sum() > 1000
    assert np.allclose(ref.depth[nearest >= 0], np.minimum(*depths)[nearest >= 0], atol=1e-12)


# --------------------------------------------------------------------------
# Torus

def torus_scene(alpha, size=200, azimuth=225.0, **params):
    return svgfacets.Scene([svgfacets.torus(**params)], camera=svgfacets.Camera(alpha=alpha, azimuth=azimuth),
                           canvas=svgfacets.Canvas(width=size, height=size))


@pytest.mark.parametrize("R, r", [(1.0, 0.4), (1.5, 0.3), (1.0, 0.1)])
def test_torus_from_above_covers_the_annulus(R, r):
    ref = reference(torus_scene(90, major_radius=R, minor_radius=r))
    area = 4 * np.pi * R * r * ref.view.zoom ** 2
    assert abs((ref.shape >= 0).sum() / area - 1) < 0.01


@pytest.mark.parametrize("R, r", [(1.0, 0.4), (1.5, 0.3)])
def test_torus_edge_on_is_a_band(R, r):
    ref = reference(torus_scene(0, major_radius=R, minor_radius=r))
    seen = ref.shape >= 0
    rows, cols = np.flatnonzero(seen.any(axis=1)), np.flatnonzero(seen.any(axis=0))
    assert abs(len(rows) - 2 * r * ref.view.zoom) <= 2
    assert abs(len(cols) - 2 * (R + r) * ref.view.zoom) <= 2
    assert np.ptp(rows) + 1 == len(rows) and np.ptp(cols) + 1 == len(cols)


def test_standing_torus_from_above_is_a_stadium():
    # (Azimuth 200: at 225 the stadium's long straight edges run along the
    # pixel diagonals, where counting pixel centres is biased by up to 1 %.)
    R, r = 1.0, 0.3
    scene = torus_scene(90, azimuth=200, major_radius=R, minor_radius=r, rotate=(90, 0, 0), center=(0.2, -0.1, 0.3))
    ref = reference(scene, samples=3)
    area = (4 * R * r + np.pi * r * r) * ref.view.zoom ** 2
    assert abs((ref.shape >= 0).sum() / area - 1) < 0.01         # measured 0.17 %
    assert abs(ref.coverage[..., 1].sum() / area - 1) < 0.002     # measured 0.02 %


def quartic_roots(origin, direction, R, r):
    """Roots s of the torus's implicit f along ``origin + s direction`` (torus frame)."""
    b = origin @ direction
    a = np.polymul([1.0, 2 * b, origin @ origin + R * R - r * r], [1.0, 2 * b, origin @ origin + R * R - r * r])
    d2 = direction[:2] @ direction[:2]
    q = np.array([0, 0, d2, 2 * (origin[:2] @ direction[:2]), origin[:2] @ origin[:2]])
    return np.roots(a - 4 * R * R * q)


def test_torus_depth_and_shadow_match_the_quartic_roots():
    R, r, turn = 1.0, 0.35, (25.0, -15.0, 40.0)
    center = np.array([0.1, 0.2, 0.0])
    scene = svgfacets.Scene(
        [svgfacets.torus(major_radius=R, minor_radius=r, rotate=turn, center=tuple(center))],
        ground=svgfacets.Ground(z=-0.8, corners=[[3, 3], [-3, 3], [-3, -3], [3, -3]]),
        light=svgfacets.Light(direction=(1, -0.5, 1.2)), camera=svgfacets.Camera(alpha=55, azimuth=200),
        canvas=svgfacets.Canvas(width=200, height=200))
    ref = reference(scene)
    from svgfacets.geometry import rotation
    frame = rotation(turn)
    eye, light = np.asarray(ref.view.eye), np.asarray(scene.light.direction)
    line = pixel_rays(scene, ref.view)
    rng = np.random.default_rng(5)
    hits = np.argwhere(ref.shape == 0)
    checked = 0
    for y, x in hits[rng.choice(len(hits), 300, replace=False)]:
        roots = quartic_roots((line[y, x] - center) @ frame, -eye @ frame, R, r)
        real = roots[np.abs(roots.imag) < 1e-6].real
        if len(real) == 0:                                # a grazing ray: a double root
            continue
        assert abs(ref.depth[y, x] - real.min()) < 1e-6
        checked += 1
    assert checked > 280
    ground = np.argwhere(ref.ground)
    agree = 0
    picks = ground[rng.choice(len(ground), 400, replace=False)]
    for y, x in picks:
        t = (line[y, x, 2] - scene.ground.z) / eye[2]
        point = line[y, x] - t * eye
        roots = quartic_roots((point - center) @ frame, light @ frame, R, r)
        real = roots[np.abs(roots.imag) < 1e-6].real
        agree += bool(np.any(real > 0)) == bool(ref.shadow[y, x])
    assert agree >= len(picks) - 1                        # at most one grazing ray
    assert ref.shadow.sum() > 1000


def test_supersampled_coverage_and_colour():
    scene = torus_scene(90, size=120, major_radius=1.0, minor_radius=0.4)
    point, fine = reference(scene), reference(scene, samples=3)
    assert np.allclose(fine.coverage.sum(axis=-1), 1.0)
    area = 4 * np.pi * 1.0 * 0.4 * fine.view.zoom ** 2
    assert abs(fine.coverage[..., 1].sum() / area - 1) < 0.002
    assert np.array_equal(point.index, fine.index) and np.array_equal(point.shape, fine.shape)
    whole = fine.coverage[..., 1] == 1
    assert np.all(np.abs(fine.rgb[whole].astype(int) - point.rgb[whole]) <= 60)   # mean of 9 shades
    empty = fine.coverage[..., 0] == 1
    assert np.array_equal(fine.rgb[empty], point.rgb[empty])


# --------------------------------------------------------------------------
# Height fields

def test_surface_depth_is_the_first_crossing_along_the_ray():
    shape = svgfacets.surface(resolution=(30, 30), rotate=(10, 0, 20))
    scene = svgfacets.Scene([shape], camera=svgfacets.Camera(alpha=25, azimuth=240),
                            canvas=svgfacets.Canvas(width=140, height=140))
    ref = reference(scene)
    from svgfacets.geometry import rotation
    frame = rotation(shape.rotate)
    eye = np.asarray(ref.view.eye)
    line = pixel_rays(scene, ref.view)
    f = lambda x, y: np.exp(-x * x - y * y) * np.cos(0.5 * (x * x + y * y))
    t = np.linspace(-4, 4, 40_001)
    rng = np.random.default_rng(3)
    # Sampled pixels on the surface, and as many off it.
    hit, miss = np.argwhere(ref.shape == 0), np.argwhere(ref.shape < 0)
    picks = np.concatenate([hit[rng.choice(len(hit), 40, replace=False)],
                            miss[rng.choice(len(miss), 40, replace=False)]])
    for y, x in picks:
        p = (line[y, x] - np.outer(t, eye)) @ frame
        inside = (np.abs(p[:, 0]) <= 2) & (np.abs(p[:, 1]) <= 2)
        g = np.where(inside, p[:, 2] - f(p[:, 0], p[:, 1]), np.nan)
        change = np.flatnonzero(np.sign(g[1:]) * np.sign(g[:-1]) < 0)
        if ref.shape[y, x] == 0:
            assert len(change) and abs(ref.depth[y, x] - t[change[0]]) <= t[1] - t[0]
            q = (line[y, x] - ref.depth[y, x] * eye) @ frame
            # bisection to TOLERANCE * size (2e-9) moves g by at most (1 + |grad f|) times that
            assert abs(q[2] - f(q[0], q[1])) < 5 * TOLERANCE * 2
        else:
            assert len(change) == 0


def test_revolution_equals_the_surface_of_the_same_function():
    # A fixed zoom and origin, so both scenes share the camera.
    camera = svgfacets.Camera(alpha=35, azimuth=210, zoom=30.0, origin=(80.0, 90.0))
    canvas = svgfacets.Canvas(width=160, height=160)
    disc = svgfacets.revolution(z="exp(-r*r) * cos(0.5*r*r)", radius=2.0)
    square = svgfacets.surface(z="exp(-x*x - y*y) * cos(0.5*(x*x + y*y))", x=(-2, 2), y=(-2, 2))
    a = reference(svgfacets.Scene([disc], camera=camera, canvas=canvas))
    b = reference(svgfacets.Scene([square], camera=camera, canvas=canvas))
    assert a.view.zoom == b.view.zoom and a.view.origin == b.view.origin
    hit = a.shape >= 0
    assert hit.sum() > 5000
    # The square holds the disc: it is hit wherever the disc is, never farther.
    assert np.all(b.shape[hit] >= 0)
    assert np.all(b.depth[hit] <= a.depth[hit] + 1e-7)
    same = np.zeros_like(hit)
    same[hit] = np.abs(b.depth[hit] - a.depth[hit]) < 1e-7
    assert same.sum() > 0.9 * hit.sum()
    assert np.mean(a.index[same] == b.index[same]) > 0.9999


# --------------------------------------------------------------------------
# Against the SVG render

def test_fine_sphere_render_and_reference():
    scene = white(svgfacets.Scene([svgfacets.sphere()], canvas=svgfacets.Canvas(width=150, height=150)))
    ref = reference(scene)
    rgb, mask = raster_mask(scene)
    line = pixel_rays(scene, ref.view)
    miss = np.sqrt(np.einsum("...i,...i->...", line, line) - (line @ ref.view.eye) ** 2)
    distance = np.abs(miss - 1.0) * ref.view.zoom           # px to the silhouette
    assert np.array_equal(mask[distance > 1], (ref.shape >= 0)[distance > 1])
    inside = (miss < 1.0) & (distance > 1)
    diff = rgb[..., 0][inside] - ref.index[inside]          # red ramp: R = index
    # Bound: a 150 x 150 facet spans 2.4 x 1.2 degrees, so a point's normal
    # is within 1.34 degrees (0.0234 rad) of its facet's; the diffuse index
    # moves at most 180 levels a radian, 4.2 levels, and on average about
    # half that, plus up to 1 level of truncation: a mean under 3.1 levels.
    # Measured: mean 0.73, max 5.
    assert np.abs(diff).mean() < 1.5
    assert np.abs(diff).max() <= 8


@pytest.mark.parametrize("shape", [svgfacets.surface(resolution=(120, 120)),
                                   svgfacets.revolution(steps=(192, 80))], ids=["surface", "revolution"])
def test_height_field_mask_matches_the_render(shape):
    scene = white(svgfacets.Scene([shape], canvas=svgfacets.Canvas(width=200, height=200)))
    ref = reference(scene)
    rgb, mask = raster_mask(scene)
    near = near_outline(scene)
    wrong = (mask != (ref.shape >= 0)) & ~near
    assert int(wrong.sum()) == 0
    assert (~near & mask).sum() > 5000
    inside = (ref.shape >= 0) & mask & ~near
    assert np.abs(rgb[..., 0][inside] - ref.index[inside]).mean() < 1.5   # measured 0.6


def test_the_camera_is_the_renders_even_with_a_tolerance():
    from svgfacets import tolerance
    from svgfacets.projection import view as fit
    scene = svgfacets.Scene([svgfacets.torus(tolerance=0.5), svgfacets.sphere(center=(1.5, 0, 0), radius=0.3,
                                                                             meridians=6, parallels=3)],
                            ground=svgfacets.Ground(z=-0.5), canvas=svgfacets.Canvas(width=90, height=70))
    resolved = tolerance.resolve(scene)
    points = np.concatenate([s.corners().reshape(-1, 3) for s in resolved.shapes] + [scene.ground.polygon()])
    c, canvas = scene.camera, scene.canvas
    camera = fit(c.alpha, c.azimuth, None, None, points, canvas.width, canvas.height, canvas.margin)
    view = reference(scene).view
    assert view.zoom == camera.zoom and view.origin == camera.origin
    assert np.array_equal(view.eye, camera.eye)


def test_other_kinds_are_refused_by_name():
    for shape, name in [(svgfacets.box(), "box"), (svgfacets.lampshade(), "lampshade"),
                        (svgfacets.pyramids(level=0), "pyramids")]:
        with pytest.raises(NotImplementedError, match=name):
            reference(svgfacets.Scene([shape], canvas=svgfacets.Canvas(width=20, height=20)))
    with pytest.raises(NotImplementedError, match="wireframe"):
        reference(svgfacets.Scene([svgfacets.sphere(style="wireframe", meridians=8, parallels=4)],
                                  canvas=svgfacets.Canvas(width=20, height=20)))
