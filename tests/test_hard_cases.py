"""Hard cases: degenerate tessellations, grazing and vertical light, edge-on
cameras, extreme scales, coincident and self-intersecting shapes, extreme
coordinates and wrapped azimuths.

Every case either renders a picture checked against an independent answer,
or raises a clear ``SceneError``. Every test runs with Python warnings turned
into errors (the autouse fixture below; only the analytic reference's own
numerics are exempt), and every render is checked for 'nan'/'inf' in its text
and parsed as XML. Cases where the package fails are strict xfails whose
reason gives the file, the line and what goes wrong.

Independent answers and tolerances:

- spheres: the analytic per-pixel classes of ``tests/helpers.py`` (sphere,
  lit ground, shadow, background); zero wrong pixels farther than 1 px from
  an analytic boundary (the tessellations used are within 0.3 px of the true
  sphere at these sizes);
- a coarse sphere (3 meridians): the pixel count of the raster against the
  area of the convex hull of its vertices, computed here from the README's
  definition and projection formulas, within the hull's perimeter (1 px);
- tori lit along their axis: the shadow's area, measured by rasterising the
  shadow path alone with cairosvg (nonzero rule, so overlaps count once),
  within 0.5 % of the exact area of the tessellated annulus or disc;
- scaled scenes (1e-6 and 1e6, and 1e-200 to 1e200): the raster equals the
  unscaled one with at most 10 pixels differing, by at most 2 levels
  (measured: identical bytes);
- eye edge-on (alpha 0): the ground's path is a flat zero-area polygon; a
  sphere's raster is the analytic disc of radius R * zoom (every pixel more
  than 1 px inside painted, none more than 1 px outside), a torus's the
  2 (R + r) by 2 r band within 2 px;
- coincident twin spheres: the analytic classes, and no pixel outside the
  3 x 3 neighbourhood colour range of the single sphere's raster by more
  than 4 levels;
- probe pixels: the colour family (ramp) of the shape that must be in front.
"""

from __future__ import annotations

import math
import re
import warnings
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import svgfacets
from svgfacets import Camera, Canvas, Ground, Light, Scene, SceneError
from svgfacets import Stats, prepare
from helpers import classify_raster, eye_basis, plain_ids, sphere_figure_classes

SVG_NS = "{http://www.w3.org/2000/svg}"
WHITE = "#ffffff"


@pytest.fixture(autouse=True)
def warnings_are_errors():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        yield


# --------------------------------------------------------------------------
# Helpers

def render_checked(scene, stats=None):
    """Render, and check the text: no nan/inf, well-formed XML."""
    text = svgfacets.render(scene, stats=stats)
    lowered = text.lower()
    assert "nan" not in lowered and "inf" not in lowered
    ET.fromstring(text.encode("utf-8"))
    return text


def view_of(scene):
    return prepare(scene).view


def wrong_pixels(scene):
    """Pixels of the wrong class beyond 1 px of an analytic boundary, and class counts."""
    text = render_checked(scene)
    view = view_of(scene)
    with warnings.catch_warnings():
        # the reference's own numerics (e.g. 0 * inf on rays parallel to the
        # ground) are not what is under test here
        warnings.simplefilter("ignore", RuntimeWarning)
        expected, distance = sphere_figure_classes(scene, view)
    got = classify_raster(svgfacets.rasterize(text), scene)
    far = distance > 1.0
    return int(((got != expected) & far).sum()), np.bincount(expected[far].ravel(), minlength=4)


def figure(sphere=None, *, light=None, camera=None, ground=None, size=160, background=WHITE, shapes=None):
    """A sphere above the seed's ground on a white canvas (the unlit side stays visible)."""
    return Scene(shapes if shapes is not None else [sphere or svgfacets.sphere(meridians=32, parallels=16)],
                 ground=ground or Ground(), canvas=Canvas(width=size, height=size, background=background),
                 light=light or Light(), camera=camera or Camera())


def description(text):
    return ET.fromstring(text.encode("utf-8")).find(f"{SVG_NS}desc").text


def has_shadow(text):
    return 'clip-path="url(#ground)"' in plain_ids(text)


def hull_area_perimeter(points):
    """Andrew's monotone chain: area and perimeter of the convex hull of 2D points."""
    pts = sorted(set(map(tuple, np.round(points, 9).tolist())))

    def half(seq):
        chain = []
        for p in seq:
            while len(chain) >= 2 and ((chain[-1][0] - chain[-2][0]) * (p[1] - chain[-2][1])
                                       - (chain[-1][1] - chain[-2][1]) * (p[0] - chain[-2][0])) <= 0:
                chain.pop()
            chain.append(p)
        return chain

    loop = np.array(half(pts)[:-1] + half(pts[::-1])[:-1])
    x, y = loop[:, 0], loop[:, 1]
    area = 0.5 * abs(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))
    perimeter = np.sum(np.linalg.norm(loop - np.roll(loop, -1, axis=0), axis=1))
    return area, perimeter


def facet_paths(text):
    """The non-empty path data drawn for the shapes (the ``#facets`` group)."""
    group = ET.fromstring(plain_ids(text).encode("utf-8")).find(f".//{SVG_NS}g[@id='facets']")
    return [] if group is None else [p.get("d") for p in group.iter(f"{SVG_NS}path") if p.get("d")]


def painted_pixels(text, background=(255, 255, 255)):
    rgb = svgfacets.rasterize(text)[..., :3].astype(int)
    return int(np.any(rgb != np.array(background), axis=-1).sum())


def shadow_only_area(text, scene):
    """Area (px^2) of the shadow path alone, rasterised by cairosvg (nonzero fill)."""
    match = re.search(r'<path clip-path="url\(#ground\)" d="([^"]*)"', plain_ids(text))
    assert match, "no shadow path"
    w, h, s = scene.canvas.width, scene.canvas.height, prepare(scene).units
    alone = (f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" '
             f'viewBox="0 0 {w * s} {h * s}"><path d="{match.group(1)}" fill="#000000"/></svg>')
    return float(svgfacets.rasterize(alone)[..., 3].astype(float).sum() / 255.0)


# --------------------------------------------------------------------------
# Polar caps and coarse tessellations

@pytest.mark.parametrize("cap", [0.0, 1e-9])
def test_polar_cap_zero_drops_the_fans_and_still_matches_the_sphere(cap):
    sphere = svgfacets.sphere(meridians=32, parallels=16, cap=cap)
    scene = figure(sphere)
    stats = Stats()
    text = render_checked(scene, stats)
    # Both polar fans collapse to the pole: 2 x 32 triangles of zero area.
    assert stats.facets == sphere.facet_count() == 32 * 18
    assert stats.dropped == 2 * 32
    assert description(text).startswith(f"{32 * 18} facets, {2 * 32} of zero area dropped")
    assert stats.dropped + stats.culled + stats.drawn == stats.facets
    wrong, counts = wrong_pixels(scene)
    assert wrong == 0
    assert np.all(counts > 200)


# Found while writing these tests (LinAlgError from the exact order's plane
# fit, visibility.py _plane_depth, on facets that are slivers on screen);
# fixed in visibility.exact_order by leaving edge-on facets out of the order.
@pytest.mark.parametrize("parallels, cap", [(1, 0.0), (1, 1e-12), (2, 1e-6), (3, 1e-6)])
def test_degenerate_polar_facets_beside_another_shape(parallels, cap):
    scene = Scene([svgfacets.sphere(meridians=12, parallels=parallels, cap=cap),
                   svgfacets.sphere(meridians=12, parallels=6, center=(0.2, 0, 0))],
                  canvas=Canvas(width=120, height=120, background=WHITE))
    text = render_checked(scene)
    assert painted_pixels(text) > 1000


@pytest.mark.parametrize("parallels", [1, 2, 3])
def test_three_meridians(parallels):
    sphere = svgfacets.sphere(meridians=3, parallels=parallels)
    scene = Scene([sphere], canvas=Canvas(width=160, height=160, background=WHITE))
    stats = Stats()
    text = render_checked(scene, stats)
    assert stats.facets == sphere.facet_count() == 3 * (parallels + 2)
    assert stats.dropped == 0
    assert stats.culled + stats.drawn == stats.facets - stats.dropped
    assert description(text).startswith(f"{3 * (parallels + 2)} facets, 0 of zero area dropped")
    # Independent answer: the silhouette of this convex polyhedron is the
    # hull of its vertices, built from the README's definition.
    cap = math.radians(90 / (parallels + 1))
    lat = np.linspace(-math.pi / 2 + cap, math.pi / 2 - cap, parallels + 1)
    lon = 2 * math.pi * np.arange(3) / 3
    ring = [(math.cos(b) * math.cos(a), math.cos(b) * math.sin(a), math.sin(b)) for a in lon for b in lat]
    vertices = np.array(ring + [(0, 0, 1), (0, 0, -1)])
    view = view_of(scene)
    _, right, up = eye_basis(45, 225)
    screen = np.stack([view.origin[0] + view.zoom * vertices @ right,
                       view.origin[1] - view.zoom * vertices @ up], axis=1)
    area, perimeter = hull_area_perimeter(screen)
    assert abs(painted_pixels(text) - area) < perimeter


# --------------------------------------------------------------------------
# Light: horizontal, grazing, below the horizon, vertical, parallel to facets

@pytest.mark.parametrize("direction, shadow", [
    ((0, -1, 0), False),          # exactly horizontal
    ((0, -1, 1e-9), False),       # above the horizon, but within shadow.HORIZON (1e-6)
    ((0, -1, 1e-3), True),        # just above: a shadow ~1000 units long, clipped to the ground
    ((0, -1, -1e-3), False),      # just below
    ((0, 0, 1), True),            # straight down
    ((0, 0, -1), False),          # straight up: the ground gets no light from above
])
def test_light_near_and_at_the_horizon_and_vertical(direction, shadow):
    scene = figure(light=Light(direction=direction))
    text = render_checked(scene)
    assert has_shadow(text) == shadow
    wrong, counts = wrong_pixels(scene)
    assert wrong == 0
    assert counts[0] > 1000 and counts[1] > 500 and counts[2] > 500
    if direction == (0, 0, 1):
        assert counts[3] > 100      # the disc under the sphere


def test_light_straight_down_is_parallel_to_the_equator_band():
    # 15 parallels: one band straddles the equator symmetrically, so its
    # facets contain the light direction (N . S = 0 up to rounding).
    scene = figure(svgfacets.sphere(meridians=32, parallels=15), light=Light(direction=(0, 0, 1)))
    wrong, counts = wrong_pixels(scene)
    assert wrong == 0 and counts[3] > 100




@pytest.mark.parametrize("steps, minor", [
    ((24, 9), 0.4),       # odd tube steps: the inner equator band is parallel to the light
    ((24, 12), 1.0),      # r = R: the hole closes on the axis (triangles there)
    pytest.param((24, 12), 1.5, id="r>R-even"),    # r > R: self-intersecting (bow-ties at the axis)
    pytest.param((24, 9), 1.5, id="r>R-odd"),
])
def test_torus_lit_along_its_axis(steps, minor):
    scene = Scene([svgfacets.torus(steps=steps, minor_radius=minor)],
                  ground=Ground(z=-2, corners=[[3, 3], [-3, 3], [-3, -3], [3, -3]]),
                  canvas=Canvas(width=200, height=200), light=Light(direction=(0, 0, 1)))
    stats = Stats()
    text = render_checked(scene, stats)
    assert stats.dropped == 0 and stats.facets == steps[0] * steps[1]
    # Straight down, the shadow is the tessellated torus seen from above: the
    # ring between two regular n-gons whose circumradii are R + r cos(theta)
    # at its largest and smallest over the tube's grid (a full n-gon when
    # the tube reaches the axis).
    around, tube = steps
    radii = 1.0 + minor * np.cos(2 * np.pi * np.arange(tube) / tube)
    outer, inner = radii.max(), max(radii.min(), 0.0)
    polygon = around / 2 * math.sin(2 * math.pi / around)
    view = view_of(scene)
    exact = polygon * (outer ** 2 - inner ** 2) * view.zoom ** 2 * math.sin(math.radians(45))
    assert abs(shadow_only_area(text, scene) - exact) / exact < 0.005


@pytest.mark.parametrize("minor", [1.0, 1.5])
def test_torus_reaching_its_axis_covers_it_seen_from_above(minor):
    # r = R closes the hole; r > R overlaps itself there. Seen from above
    # the axis is covered either way (even tube steps put a grid ring on it).
    scene = Scene([svgfacets.torus(steps=[24, 12], minor_radius=minor)],
                  canvas=Canvas(width=160, height=160, background=WHITE), camera=Camera(alpha=90))
    stats = Stats()
    text = render_checked(scene, stats)
    assert stats.dropped == 0
    rgb = svgfacets.rasterize(text)[..., :3].astype(int)
    assert not np.all(rgb[75:85, 75:85] == 255, axis=-1).any()
    # The outline is the 24-gon of circumradius R + r.
    view = view_of(scene)
    area, perimeter = hull_area_perimeter(
        view.zoom * (1 + minor) * np.stack([np.cos(np.arange(24) * np.pi / 12),
                                            np.sin(np.arange(24) * np.pi / 12)], axis=1))
    assert abs(painted_pixels(text) - area) < perimeter


def test_torus_lit_along_a_horizontal_axis():
    # Rotated onto its side and lit horizontally along its axis: no shadow
    # (light at the horizon), every facet's shading still defined.
    scene = Scene([svgfacets.torus(steps=[24, 9], rotate=[90, 0, 0])], ground=Ground(z=-1.5),
                  canvas=Canvas(width=160, height=160), light=Light(direction=(0, 1, 0)))
    text = render_checked(scene)
    assert not has_shadow(text)
    assert painted_pixels(text, (20, 0, 0)) > 2000


# --------------------------------------------------------------------------
# The camera: edge-on, straight down, straight up; wrapped azimuths

@pytest.mark.parametrize("shape", ["sphere", "torus"])
def test_eye_edge_on_to_the_ground(shape):
    # alpha = 0: the ground projects to a segment (zero area) and so does its
    # shadow; the sphere's silhouette is still the disc of radius R * zoom.
    body = (svgfacets.sphere(meridians=32, parallels=16) if shape == "sphere"
            else svgfacets.torus(steps=[24, 12]))
    scene = figure(body, camera=Camera(alpha=0))
    text = render_checked(scene)
    ground = re.search(r'<path d="([^"]*)" fill="#00a000"', text).group(1)
    ys = {int(v) for v in re.findall(r"M-?\d+ (-?\d+)", ground)}
    assert re.fullmatch(r"M-?\d+ -?\d+l(-?\d+ 0 ?)+z", ground), ground   # a flat, zero-area polygon
    assert len(ys) == 1
    view = view_of(scene)
    rgb = svgfacets.rasterize(text)[..., :3].astype(int)
    painted = np.any(rgb != 255, axis=-1)
    if shape == "sphere":
        # Analytic disc, pixels more than 1 px from its rim.
        centre = view.project(np.zeros(3))
        u, v = np.meshgrid(np.arange(160) + 0.5, np.arange(160) + 0.5)
        r = np.hypot(u - centre[0], v - centre[1])
        radius = view.zoom
        assert painted[r < radius - 1].all()
        assert not painted[r > radius + 1].any()
    else:
        # Seen edge-on, the torus is a band 2 r high and 2 (R + r) wide.
        height = np.flatnonzero(painted.any(axis=1))
        width = np.flatnonzero(painted.any(axis=0))
        assert abs(len(height) - 0.8 * view.zoom) <= 2
        assert abs(len(width) - 2.8 * view.zoom) <= 2


@pytest.mark.parametrize("alpha", [90, -90])
def test_eye_straight_down_and_straight_up(alpha):
    wrong, counts = wrong_pixels(figure(camera=Camera(alpha=alpha)))
    assert wrong == 0
    assert counts[0] > 500 and counts[2] > 500
    if alpha == 90:
        assert counts[1] > 500 and counts[3] > 500      # from below, the ground hides both


@pytest.mark.parametrize("alpha", [90, -90])
def test_torus_seen_along_its_axis(alpha):
    scene = Scene([svgfacets.torus(steps=[24, 12])], canvas=Canvas(width=160, height=160, background=WHITE),
                  camera=Camera(alpha=alpha))
    text = render_checked(scene)
    # Seen along its axis the torus is a ring; its hole shows the background.
    rgb = svgfacets.rasterize(text)[..., :3].astype(int)
    assert np.all(rgb[80, 80] == 255)
    assert painted_pixels(text) > 3000


@pytest.mark.parametrize("azimuth", [0, 90, 360, -360, 720])
def test_azimuths(azimuth):
    scene = figure(camera=Camera(azimuth=azimuth))
    wrong, counts = wrong_pixels(scene)
    assert wrong == 0
    assert np.all(counts > 500)


def test_azimuths_a_full_turn_apart_give_the_same_picture():
    rasters = [svgfacets.rasterize(render_checked(figure(camera=Camera(azimuth=a)))).astype(int)
               for a in (0, 360, -360, 720)]
    for other in rasters[1:]:
        difference = np.abs(other - rasters[0]).max(axis=-1)
        assert (difference > 0).sum() <= 10 and difference.max() <= 2


# --------------------------------------------------------------------------
# Scale: the same scene at 1e-6 and 1e6 (and 1e-200 to 1e200) gives the same picture

def scaled_scene(k, shape):
    ground = Ground(z=-0.9 * k, corners=[[2.5 * k, 2.5 * k], [-2.5 * k, 2.5 * k],
                                         [-2.5 * k, -2.5 * k], [2.5 * k, -2.5 * k]])
    if shape == "sphere":
        body = svgfacets.sphere(meridians=24, parallels=12, radius=0.8 * k, center=(0.3 * k, -0.2 * k, 0.1 * k))
    else:
        body = svgfacets.torus(steps=[24, 12], major_radius=k, minor_radius=0.4 * k,
                               center=(0.3 * k, -0.2 * k, 0.1 * k), rotate=(20, 0, 0))
    return Scene([body], ground=ground, canvas=Canvas(width=160, height=160),
                 light=Light(direction=(1, 0.5, 1.5)))


@pytest.mark.parametrize("shape", ["sphere", "torus"])
@pytest.mark.parametrize("k", [1e-6, 1e6])
def test_scaled_scene_gives_the_same_picture(shape, k):
    base = svgfacets.rasterize(render_checked(scaled_scene(1.0, shape))).astype(int)
    stats = Stats()
    got = svgfacets.rasterize(render_checked(scaled_scene(k, shape), stats)).astype(int)
    assert stats.dropped == 0
    difference = np.abs(got - base).max(axis=-1)
    assert (difference > 0).sum() <= 10 and difference.max() <= 2


@pytest.mark.parametrize("k", [1e-200, 1e-100, 1e100, 1e200])
def test_scene_scaled_far_beyond_1e6_gives_the_same_picture(k):
    # Brought to a scale near 1 by a power of two (svgfacets.units): neither
    # the areas of facets 1e-200 wide (1e-400) underflow, nor squares at 1e200.
    base = svgfacets.rasterize(render_checked(scaled_scene(1.0, "sphere"))).astype(int)
    stats = Stats()
    got = svgfacets.rasterize(render_checked(scaled_scene(k, "sphere"), stats)).astype(int)
    assert stats.dropped == 0 and stats.drawn > 100
    difference = np.abs(got - base).max(axis=-1)
    assert (difference > 0).sum() <= 10 and difference.max() <= 2


def test_scene_scaled_to_the_float_limits_is_refused_naming_the_key():
    with pytest.raises(SceneError, match="between -1e\\+290 and 1e\\+290") as error:
        scaled_scene(1e300, "sphere")             # beyond the largest number in scene units
    assert error.value.key == "z"
    with pytest.raises(SceneError, match="at least 1e-290") as error:
        render_checked(scaled_scene(1e-300, "sphere"))
    assert error.value.key == "ground"


# --------------------------------------------------------------------------
# Coincident, touching and self-intersecting shapes

def test_two_identical_spheres_at_the_same_place():
    one = figure()
    two = figure(shapes=[svgfacets.sphere(meridians=32, parallels=16)] * 2)
    stats = Stats()
    render_checked(two, stats)
    assert stats.facets == 2 * 32 * 18 and stats.dropped == 0
    wrong, counts = wrong_pixels(two)
    assert wrong == 0 and np.all(counts > 200)
    # Coplanar twins carry the same colours, so whichever is drawn last the
    # picture is the single sphere's, up to antialiasing: no pixel leaves the
    # colour range of its 3 x 3 neighbourhood in the single sphere's raster
    # by more than 4 levels (the seam rule of tests/helpers.py).
    a = svgfacets.rasterize(svgfacets.render(one))[..., :3].astype(int)
    b = svgfacets.rasterize(svgfacets.render(two))[..., :3].astype(int)
    padded = np.pad(a, ((1, 1), (1, 1), (0, 0)), mode="edge")
    window = np.stack([padded[i:i + a.shape[0], j:j + a.shape[1]] for i in range(3) for j in range(3)])
    outside = np.any((b < window.min(axis=0) - 4) | (b > window.max(axis=0) + 4), axis=-1)
    assert outside.sum() == 0


def test_torus_and_sphere_touching():
    # The sphere of radius R - r at the torus's centre touches the inner
    # equator of the tube all around.
    torus = svgfacets.torus(steps=[32, 16], ramp="blue")
    sphere = svgfacets.sphere(meridians=32, parallels=16, radius=0.6, ramp="red")
    scene = Scene([torus, sphere], ground=Ground(z=-1), canvas=Canvas(width=200, height=200))
    text = render_checked(scene)
    view = view_of(scene)
    eye, _, _ = eye_basis(45, 225)
    rgb = svgfacets.rasterize(text)[..., :3].astype(int)

    def at(point):
        x, y = view.project(np.asarray(point, float))
        return rgb[int(y), int(x)]

    # The sphere's point nearest the eye: its line of sight misses the tube
    # (it passes 0.71 from the tube's centre circle, more than r = 0.4).
    front_of_sphere = at(0.6 * eye)
    assert front_of_sphere[0] > 2 * max(front_of_sphere[1], front_of_sphere[2], 10)     # red ramp
    # The tube's point nearest the eye, on the near side: the blue ramp.
    near = np.array([eye[0], eye[1], 0]) / math.hypot(eye[0], eye[1])
    front_of_tube = at(near * 1.0 + 0.4 * eye)
    assert front_of_tube[2] > front_of_tube[0]


def test_torus_with_a_vanishing_tube():
    # r = 1e-9: 2e-9 * zoom px thick, below the 0.1 px grid: nothing is
    # painted but the ground, and nothing breaks.
    scene = Scene([svgfacets.torus(steps=[24, 12], minor_radius=1e-9)], ground=Ground(),
                  canvas=Canvas(width=160, height=160))
    stats = Stats()
    text = render_checked(scene, stats)
    assert stats.facets == 24 * 12 and stats.dropped == 0
    assert facet_paths(text) == []
    assert facet_paths(render_checked(scene.replace(shapes=[svgfacets.torus(steps=[24, 12])])))   # control


# --------------------------------------------------------------------------
# Radius 0, tiny spheres, huge coordinates

def test_sphere_of_radius_zero_is_a_scene_error():
    with pytest.raises(SceneError) as info:
        svgfacets.sphere(radius=0)
    assert str(info.value) == "radius: must be > 0, got 0"
    with pytest.raises(SceneError) as info:
        svgfacets.scene.scene_from_dict({"shape": [{"kind": "sphere", "radius": 0}]})
    assert info.value.key == "shape[0].radius" and "must be > 0" in info.value.message


def test_tiny_sphere_fills_the_canvas_when_alone():
    scene = Scene([svgfacets.sphere(meridians=32, parallels=16, radius=1e-12, center=(1e-12, 0, 0))],
                  canvas=Canvas(width=160, height=160, background=WHITE))
    stats = Stats()
    text = render_checked(scene, stats)
    assert stats.dropped == 0
    view = view_of(scene)
    centre = view.project(np.array([1e-12, 0, 0]))
    radius = 1e-12 * view.zoom
    assert 50 < radius < 60                 # fitted: (160 - 2 * 24) / 2 px
    painted = np.any(svgfacets.rasterize(text)[..., :3] != 255, axis=-1)
    u, v = np.meshgrid(np.arange(160) + 0.5, np.arange(160) + 0.5)
    r = np.hypot(u - centre[0], v - centre[1])
    assert painted[r < radius - 1].all()
    assert not painted[r > radius + 1].any()


def test_tiny_sphere_on_the_seed_ground_is_too_small_to_see():
    scene = figure(svgfacets.sphere(meridians=32, parallels=16, radius=1e-12), background="#140000")
    text = render_checked(scene)
    assert facet_paths(text) == []


HUGE = [lambda: svgfacets.sphere(meridians=24, parallels=12, center=[1e300, 0, 0]),
        lambda: svgfacets.torus(steps=[24, 12], center=[1e300, 0, 0])]


@pytest.mark.parametrize("make", HUGE, ids=["sphere", "torus"])
def test_coordinates_at_1e300_are_refused_naming_the_key(make):
    # Numbers beyond 1e12 would lose the picture's precision: a clear error.
    with pytest.raises(SceneError) as error:
        make()
    assert error.value.key == "center[0]" and "1e+12" in error.value.message


@pytest.mark.parametrize("camera, filled", [(dict(zoom=1e18), True), (dict(zoom=30, origin=(1e20, 50)), False),
                                            (dict(zoom=1e11), True), (dict(zoom=30, origin=(1e11, 50)), False)],
                         ids=["zoom=1e18", "origin=1e20", "zoom=1e11", "origin=1e11"])
def test_extreme_zoom_and_origin_are_refused_or_drawn(camera, filled):
    try:
        scene = Scene([svgfacets.sphere(meridians=12, parallels=6)], camera=Camera(**camera),
                      canvas=Canvas(width=100, height=100, background=WHITE))
        text = render_checked(scene)
    except SceneError as error:
        assert error.key in ("zoom", "origin") or error.key.startswith("origin[")
        return
    # zoom 1e18 about the fitted origin: the sphere covers the whole canvas;
    # origin 1e20 px away: nothing of it is on the canvas.
    assert painted_pixels(text) == (100 * 100 if filled else 0)


def test_huge_radius_is_refused_or_drawn():
    try:
        scene = Scene([svgfacets.sphere(meridians=24, parallels=12, radius=1e200)],
                      canvas=Canvas(width=160, height=160, background=WHITE))
        text = render_checked(scene)
    except SceneError as error:
        assert error.key == "radius"
        return
    assert painted_pixels(text) > 5000


def test_a_collapsed_wireframe_writes_no_path_without_data():
    scene = Scene([svgfacets.sphere(meridians=12, parallels=6, radius=1e-12, style="wireframe")],
                  ground=Ground(), canvas=Canvas(width=120, height=120))
    text = render_checked(scene)
    for path in ET.fromstring(text.encode()).iter(f"{SVG_NS}path"):
        assert path.get("d"), ET.tostring(path)


def test_a_degenerate_facet_in_the_exact_order_does_not_stop_the_render():
    """Found by tests/test_properties.py: tiny tessellations seen almost edge-on made
    a facet's depth-plane fit singular (numpy.linalg.LinAlgError)."""
    from svgfacets.scene import scene_from_dict
    scene = scene_from_dict({
        "canvas": {"width": 40, "height": 40, "precision": 0, "margin": 0.0},
        "camera": {"alpha": 6.0, "azimuth": 0.0}, "light": {"direction": [1.0, 0.0, 0.0]},
        "shape": [{"kind": "torus", "steps": [3, 3]}, {"kind": "sphere", "meridians": 3, "parallels": 1},
                  {"kind": "sphere", "meridians": 3, "parallels": 2}],
        "ground": {"z": -1.192092896e-07}})
    assert svgfacets.render(scene).rstrip().endswith("</svg>")
