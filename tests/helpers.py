"""Shared test scenes, tolerances and independent references.

The references here share no code with the package's rendering path: a
numpy polygon rasteriser (point samples and conservative pixel coverage)
and analytic per-pixel classifications of the seed's figure. The z-buffer
oracle (``zbuffer``, ``wrong_pixels_against_zbuffer``) and the polygon
sampling it shares with the rasteriser here live in :mod:`svgfacets.measure.oracle`,
so that ``svgfacets bench`` can use them; they are imported from there.
"""

from __future__ import annotations

import math
import re

import numpy as np

import svgfacets
from svgfacets.measure.oracle import draw_list, edge_values, erode, pixel_candidates
from svgfacets.measure.oracle import wrong_pixels_against_zbuffer, zbuffer  # noqa: F401 (the tests' oracle)
from svgfacets.projection import basis

#: A pixel whose colour leaves the range of the facets under it by more than
#: this many levels in some channel is a seam pixel (the issue's definition).
SEAM_LEVELS = 4


#: The prefix every id of a figure starts with (``sf`` and 8 hex digits of a
#: hash of the figure, README "Use in documents and tests").
FIGURE_PREFIX = re.compile(r"sf[0-9a-f]{8}-")


def plain_ids(text: str) -> str:
    """``text`` with the figure's id prefix taken out of every id and reference
    (``id="sf0123abcd-ground"`` -> ``id="ground"``), for checks that name an element.

    Only ids and references are touched; ``tests/test_svg.py`` checks that
    every id carries the prefix.
    """
    text = re.sub(r'\bid="' + FIGURE_PREFIX.pattern, 'id="', text)
    return re.sub(r'(url\(#|href="#)' + FIGURE_PREFIX.pattern, r"\1", text)


def small_sphere_scene(size=160, meridians=24, parallels=12, **canvas):
    return svgfacets.Scene(
        [svgfacets.sphere(meridians=meridians, parallels=parallels)],
        ground=svgfacets.Ground(),
        canvas=svgfacets.Canvas(width=size, height=size, **canvas),
    )


# --------------------------------------------------------------------------
# Polygon rasterisation of convex polygons, whole arrays at once.

def point_raster(polygons, colors, width, height, factor=4, background=(0, 0, 0)):
    """Painter's raster of convex polygons, ``factor`` x ``factor`` point samples a pixel.

    Later polygons win (draw order). Returns ``(rgb (h, w, 3) float averaged
    over the samples, covered (h, w) int: samples covered by any polygon)``.
    """
    big = polygons * factor
    w, h = width * factor, height * factor
    winner = np.full(h * w, -1, dtype=np.int64)
    for chunk in np.array_split(np.arange(len(big)), max(1, len(big) // 4000)):
        part = big[chunk]
        facet, px, py = pixel_candidates(part, w, h)
        points = np.stack([px + 0.5, py + 0.5], axis=1)
        inside = np.all(edge_values(part, facet, points) >= 0, axis=1)
        flat = py[inside] * w + px[inside]
        np.maximum.at(winner, flat, chunk[facet[inside]])
    colors = np.asarray(colors, dtype=float)
    rgb = np.where((winner >= 0)[:, None], colors[np.maximum(winner, 0)], np.asarray(background, float))
    rgb = rgb.reshape(height, factor, width, factor, 3).mean(axis=(1, 3))
    covered = (winner >= 0).reshape(height, factor, width, factor).sum(axis=(1, 3))
    return rgb, covered


def coverage_range(polygons, colors, width, height):
    """Per pixel, the channel-wise min and max colour of the polygons touching it.

    A polygon touches a pixel when it meets the closed pixel square (exact
    separating-axis test for convex polygons). Pixels touched by none get
    min = 255, max = 0.
    """
    low = np.full((height * width, 3), 255.0)
    high = np.zeros((height * width, 3))
    colors = np.asarray(colors, dtype=float)
    corners = np.array([[0, 0], [1, 0], [0, 1], [1, 1]], dtype=float)
    for chunk in np.array_split(np.arange(len(polygons)), max(1, len(polygons) // 3000)):
        part = polygons[chunk]
        facet, px, py = pixel_candidates(part, width, height)
        best = None
        for corner in corners:
            points = np.stack([px + corner[0], py + corner[1]], axis=1)
            values = edge_values(part, facet, points)
            best = values if best is None else np.maximum(best, values)
        touch = np.all(best >= -1e-9, axis=1)
        flat = py[touch] * width + px[touch]
        np.minimum.at(low, flat, colors[chunk[facet[touch]]])
        np.maximum.at(high, flat, colors[chunk[facet[touch]]])
    return low.reshape(height, width, 3), high.reshape(height, width, 3)


def seam_pixels(scene, scale=1):
    """Seam pixels of a scene's cairosvg raster at ``scale``, by the issue's rule.

    Inside the silhouette (every sample covered), beyond its 1 px rim, a
    pixel is a seam pixel when its colour leaves [min - 4, max + 4] of the
    colours of the facets touching it in some channel. Returns
    ``(count, mask, interior pixel count)``.
    """
    screen, rgb, _, _ = draw_list(scene)
    width, height = scene.canvas.width * scale, scene.canvas.height * scale
    raster = svgfacets.rasterize(svgfacets.render(scene), scale=scale)[..., :3].astype(float)
    polygons = screen * scale
    _, covered = point_raster(polygons, rgb, width, height, factor=4)
    interior = erode(covered == 16, 1)
    low, high = coverage_range(polygons, rgb, width, height)
    outside = np.any((raster < low - SEAM_LEVELS) | (raster > high + SEAM_LEVELS), axis=-1)
    seams = outside & interior
    return int(seams.sum()), seams, int(interior.sum())


# --------------------------------------------------------------------------
# Analytic per-pixel reference of a sphere above a ground, with its shadow.

def pixel_rays(scene, view, scale=1):
    """Pixel centres as world-space lines ``origin + t * eye`` (origin on the screen plane)."""
    width, height = scene.canvas.width * scale, scene.canvas.height * scale
    u, v = np.meshgrid((np.arange(width) + 0.5) / scale, (np.arange(height) + 0.5) / scale)
    right_amount = (u - view.origin[0]) / view.zoom
    up_amount = -(v - view.origin[1]) / view.zoom
    return right_amount[..., None] * view.right + up_amount[..., None] * view.up


def sphere_figure_classes(scene, view, scale=1):
    """Analytic class per pixel: 0 background, 1 sphere, 2 lit ground, 3 shadow.

    Also returns the distance (px) of each pixel centre to the nearest class
    boundary, for excluding a band around edges.
    """
    sphere = scene.shapes[0]
    center, radius = np.asarray(sphere.center), sphere.radius
    ground = scene.ground
    eye = view.eye
    line = pixel_rays(scene, view, scale)
    rel = line - center
    along = rel @ eye
    miss = np.linalg.norm(rel - along[..., None] * eye, axis=-1)      # distance line-centre
    on_sphere = miss < radius
    # Point of the ground plane on each pixel's line.
    t = (ground.z - line[..., 2]) / eye[2]
    point = line + t[..., None] * eye
    corners = np.asarray(ground.corners)
    inside_ground, ground_edge = _inside_convex(point[..., :2], corners)
    s = np.asarray(scene.light.direction)
    rel_g = point - center
    off_axis = np.linalg.norm(rel_g - (rel_g @ s)[..., None] * s, axis=-1)
    shadowed = (off_axis < radius) & ((rel_g @ s) < 0)
    # Whichever surface the pixel's ray meets first is seen: the sphere's
    # entry point, or the ground polygon (depth = -eye . point).
    sphere_depth = np.where(on_sphere, -(center @ eye) - np.sqrt(np.maximum(radius ** 2 - miss ** 2, 0)), np.inf)
    ground_depth = np.where(inside_ground & (abs(eye[2]) > 1e-12), -t, np.inf)
    sees_sphere = on_sphere & (sphere_depth < ground_depth)
    sees_ground = inside_ground & ~sees_sphere
    classes = np.zeros(on_sphere.shape, dtype=np.int64)
    classes[sees_ground] = 2
    if eye[2] >= 0:
        classes[sees_ground & shadowed] = 3      # the shadow lies on the ground's upper side
    classes[sees_sphere] = 1
    zoom = view.zoom * scale
    # Lower bounds of each pixel's distance (px) to each boundary: a ground
    # vector shrinks on screen by at most sin(alpha) = eye_z, and the
    # distance to the light's axis changes by at most 1 per unit moved.
    foreshortening = abs(eye[2])
    d_sphere = np.abs(miss - radius) * zoom
    d_shadow = np.abs(off_axis - radius) * zoom * foreshortening
    d_ground = ground_edge * zoom * foreshortening
    # Where the sphere passes through the ground plane they meet on a circle:
    # a bound of the distance to it through the height of the sphere's
    # visible point above the plane (the sphere's surface rises at most as
    # steeply as it turns edge-on, so this is a lower bound only where the
    # entry point is not near the silhouette, which d_sphere covers).
    entry = line + sphere_depth[..., None] * -eye
    height = np.where(on_sphere, np.abs(entry[..., 2] - ground.z), np.inf)
    d_meet = height * zoom * foreshortening
    distance = np.minimum.reduce([d_sphere, np.where(sees_sphere, np.inf, d_shadow), d_ground,
                                  np.where(inside_ground & on_sphere, d_meet, np.inf)])
    return classes, distance


def _inside_convex(points, corners):
    """Inside test and distance to the boundary of a convex polygon (ground units)."""
    start = corners
    end = np.roll(corners, -1, axis=0)
    edge = end - start
    length = np.linalg.norm(edge, axis=1)
    area = np.sum(start[:, 0] * end[:, 1] - end[:, 0] * start[:, 1])
    sign = 1.0 if area > 0 else -1.0
    rel = points[..., None, :] - start
    signed = sign * (edge[:, 0] * rel[..., 1] - edge[:, 1] * rel[..., 0]) / length
    return np.all(signed >= 0, axis=-1), np.min(np.abs(signed), axis=-1)


def classify_raster(rgb, scene):
    """Class per pixel of a raster of the sphere figure, by nearest reference colour."""
    from svgfacets.colors import parse_color

    background = np.array(parse_color(scene.canvas.background), float)
    ground = np.array(parse_color(scene.ground.color), float)
    shadow = np.array(parse_color(scene.ground.shadow_color), float)
    rgb = rgb[..., :3].astype(float)
    refs = np.stack([background, ground, shadow])
    distance = np.linalg.norm(rgb[..., None, :] - refs, axis=-1)
    nearest = np.argmin(distance, axis=-1)
    exact = np.min(distance, axis=-1) <= 2.0
    classes = np.where(nearest == 0, 0, np.where(nearest == 1, 2, 3))
    # Anything that is none of the flat colours is sphere (red ramp).
    return np.where(exact, classes, 1)


# --------------------------------------------------------------------------
# Reading svgfacets' own path data back (M, l, z with integers).

def parse_path(d):
    """Loops of a path written as ``M x y l dx dy dx dy ... z``: list of (k, 2) int arrays."""
    import re

    loops = []
    for part in re.findall(r"M[^M]*", d):
        numbers = [int(v) for v in re.findall(r"-?\d+", part)]
        values = np.array(numbers, dtype=np.int64).reshape(-1, 2)
        loops.append(np.cumsum(values, axis=0))
    return loops


def loop_area(loop):
    x, y = loop[:, 0].astype(float), loop[:, 1].astype(float)
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def point_segment_distance(points, loop):
    """Distance from each point (m, 2) to the closed polyline ``loop`` (k, 2)."""
    a = loop.astype(float)
    b = np.roll(a, -1, axis=0)
    best = np.full(len(points), np.inf)
    for chunk in np.array_split(np.arange(len(points)), max(1, len(points) // 2000)):
        p = points[chunk][:, None, :]
        ab = b - a
        t = np.clip(np.sum((p - a) * ab, axis=-1) / np.maximum(np.sum(ab * ab, axis=-1), 1e-12), 0, 1)
        nearest = a + t[..., None] * ab
        best[chunk] = np.min(np.linalg.norm(p - nearest, axis=-1), axis=1)
    return best


# --------------------------------------------------------------------------
# Small oracles written out in plain Python, shared by several test files.

def monotone_chain(points):
    """Andrew's monotone chain, in plain Python, collinear points dropped."""
    pts = sorted(set(points))
    if len(pts) < 3:
        return pts

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def seed_index(normal, light, eye):
    """The seed's ramp index for one unit normal (unit light and eye), written out independently."""
    cos = float(normal @ light)
    index = np.trunc(round(25 + 180 * cos, 9))
    r = 2 * cos * normal - light
    if cos > 0 and r @ eye > 0.92 and index >= 20:
        index = np.trunc(round(index + (r @ eye - 0.92) * 55 / 0.08, 9))
    return int(min(max(20 if index < 20 else index, 0), 255))


#: A coarse torus through a sphere: facets that overlap and interleave, for
#: the pair budget's tests (prefix ``pair_budget = N`` to exceed it).
TORUS_THROUGH_SPHERE_TOML = """
[canvas]
width = 160
height = 128

[[shape]]
kind = "torus"
steps = [24, 12]

[[shape]]
kind = "sphere"
radius = 0.55
meridians = 16
parallels = 8
ramp = "blue"
"""


def eye_basis(alpha, azimuth):
    """The README's eye, right and up vectors, written out here."""
    a, z = math.radians(alpha), math.radians(azimuth)
    eye = np.array([math.cos(a) * math.cos(z), math.cos(a) * math.sin(z), math.sin(a)])
    right = np.array([-math.sin(z), math.cos(z), 0.0])
    up = np.array([-math.sin(a) * math.cos(z), -math.sin(a) * math.sin(z), math.cos(a)])
    return eye, right, up
