"""The exactness oracle: a z-buffer of the render's own planar facets.

:func:`draw_list` lists the polygons the pipeline orders (through the same
stages as :func:`svgfacets.render`); :func:`zbuffer` finds the nearest of
them at each sample, independently of any order; and
:func:`wrong_pixels_against_zbuffer` counts the pixels of the cairosvg
raster whose colour is not that nearest facet's.

A perspective camera gets its own z-buffer, which shares nothing with the
renderer's view space (:meth:`svgfacets.projection.View.warp`):
:func:`perspective_zbuffer` projects the world facets by the camera's
formula, culls them by the eye point, clips them at the near plane and
finds the nearest at each sample by casting the ray from the eye through
it onto each facet's world plane; the ground takes part as an occluder. Shared by the tests
(``tests/helpers.py``) and ``svgfacets bench``.
"""

from __future__ import annotations

import numpy as np

from ..colors import css_color, parse_color
from ..frame import prepare
from ..geometry import clip_halfspace, depth_planes, pad_corners, signed_area2
from ..ordering import arrange
from ..render import render
from .raster import rasterize


def draw_list(scene):
    """The visible facets as the pipeline orders them: screen polygons (px) and colours.

    Returns ``(screen (n, K, 2) float, rgb (n, 3) uint8, shape (n,) int,
    depth (n, K) float)`` (view-space depth: :mod:`svgfacets.projection`): per batch (side of the ground), first the facets
    that overlap nothing, then the ordered ones (or their fragments). The
    tests rasterise this independently of the SVG.
    """
    frame = prepare(scene)
    polygons, owners_of = [], []
    for batch in arrange(frame).batches:
        width = max(batch.facets.corners.shape[1], batch.polygons.shape[1])
        polygons.append(np.concatenate([pad_corners(batch.facets.corners[batch.free], width),
                                        pad_corners(batch.polygons, width)]))
        owners = np.concatenate([np.flatnonzero(batch.free), batch.parents])
        owners_of.append((batch.facets.shape[owners], batch.facets.index[owners], batch.facets.palette[owners]))
    width = max(p.shape[1] for p in polygons)
    polygons = np.concatenate([pad_corners(p, width) for p in polygons])
    shapes = np.concatenate([s for s, _, _ in owners_of])
    indices = np.concatenate([i for _, i, _ in owners_of])
    rows = np.concatenate([r for _, _, r in owners_of])
    return (frame.view.project(polygons), frame.palettes[rows, indices], shapes, frame.view.depth(polygons))


def pixel_candidates(polygons, width, height, pad=0):
    """Every (facet, pixel) pair whose pixel meets the facet's bounding box.

    Returns ``(facet, px, py)``, three int arrays of the same length.
    """
    low = np.floor(polygons.min(axis=1)).astype(int) - pad
    high = np.ceil(polygons.max(axis=1)).astype(int) + pad
    low = np.clip(low, 0, [width, height])
    high = np.clip(high, 0, [width, height])
    span = np.maximum(high - low, 0)
    counts = span[:, 0] * span[:, 1]
    facet = np.repeat(np.arange(len(polygons)), counts)
    offset = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
    px = low[facet, 0] + offset % np.maximum(span[facet, 0], 1)
    py = low[facet, 1] + offset // np.maximum(span[facet, 0], 1)
    return facet, px, py


def edge_values(polygons, facet, points):
    """Edge functions ``(m, k)`` of each point against its facet's edges, >= 0 inside."""
    start = polygons[facet]
    end = np.roll(polygons, -1, axis=1)[facet]
    sign = np.sign(signed_area2(polygons))[facet]
    edge = end - start
    rel = points[:, None, :] - start
    return sign[:, None] * (edge[..., 0] * rel[..., 1] - edge[..., 1] * rel[..., 0])


def erode(mask, steps=1):
    """Binary erosion by the 3 x 3 square, ``steps`` times (edges count as outside)."""
    for _ in range(steps):
        padded = np.pad(mask, 1, constant_values=False)
        out = np.ones_like(mask)
        for dy in range(3):
            for dx in range(3):
                out &= padded[dy:dy + mask.shape[0], dx:dx + mask.shape[1]]
        mask = out
    return mask


def zbuffer(polygons, depths, width, height, factor=4, with_depth=False):
    """Nearest facet at each of ``factor`` x ``factor`` samples per pixel.

    Parameters
    ----------
    polygons : (n, k, 2) float, screen px (convex, planar facets)
    depths : (n, k) float, depth of each corner (larger = farther)

    Returns ``(h * factor, w * factor) int``: facet index, -1 for none (and,
    ``with_depth``, the depth there, ``inf`` for none).
    Depth is interpolated on each facet's plane, an affine function of the
    screen position under the parallel projection; equal depths keep the
    lower index.
    """
    big = polygons * factor
    w, h = width * factor, height * factor
    best = np.full(h * w, np.inf)
    winner = np.full(h * w, -1, dtype=np.int64)
    plane = depth_planes(big, depths)
    for chunk in np.array_split(np.arange(len(big)), max(1, len(big) // 3000)):
        part = big[chunk]
        facet, px, py = pixel_candidates(part, w, h)
        points = np.stack([px + 0.5, py + 0.5], axis=1)
        inside = np.all(edge_values(part, facet, points) >= 0, axis=1)
        index, px, py = chunk[facet[inside]], px[inside], py[inside]
        depth = plane[index, 0] * (px + 0.5) + plane[index, 1] * (py + 0.5) + plane[index, 2]
        keep_nearest(py * w + px, depth, index, best, winner)
    if with_depth:
        return winner.reshape(h, w), best.reshape(h, w)
    return winner.reshape(h, w)


def keep_nearest(flat, depth, index, best, winner) -> None:
    """Record, at each sample ``flat``, the nearest facet ``index`` (``depth``) if nearer than ``best``
    (equal depths keep the lower index); ``best`` and ``winner`` are updated in place."""
    order = np.lexsort((index, depth, flat))
    flat, depth, index = flat[order], depth[order], index[order]
    first = np.r_[True, flat[1:] != flat[:-1]]
    flat, depth, index = flat[first], depth[first], index[first]
    better = depth < best[flat]
    best[flat[better]] = depth[better]
    winner[flat[better]] = index[better]


def perspective_zbuffer(frame, width, height, factor=4):
    """Nearest world facet at each of ``factor`` x ``factor`` samples per pixel, seen from the eye.

    For a perspective ``frame`` (:func:`svgfacets.prepare`), from its world
    facets (``frame.world``: their colours are the render's) and the
    camera's numbers only: a facet of a closed shape is kept when its
    normal points towards the eye point (``N . (E - p) > 0``); each is
    clipped at the near plane (``d <= distance - near``, d measured from
    the target along the eye vector) and projected by the camera's formula
    ``origin + zoom * D / (D - d) * (r, -u)``; at each sample inside it, the
    ray from the eye through the sample's point on the target's plane meets
    the facet's plane at ``E + t (P - E)``, and the least ``t`` wins (equal
    ``t`` keep the lower index). The ground polygon takes part last.

    Returns ``(winner (h * factor, w * factor) int, rgb (n, 3) uint8,
    ground int)``: an index into ``rgb`` (-1: nothing), and the ground's
    index (-1 without a ground).
    """
    view, world = frame.view, frame.world
    eye, right, up, target = (np.asarray(v, float) for v in (view.eye, view.right, view.up, view.target))
    distance, zoom = view.distance, view.zoom
    origin = np.asarray(view.target_screen())
    point = target + distance * eye
    facing = np.einsum("ij,ij->i", world.normal, point - world.corners.mean(axis=1))
    keep = world.two_sided | (facing > 0)
    corners, normals = world.corners[keep], world.normal[keep]
    rgb = frame.palettes[world.palette[keep], world.index[keep]]
    ground = -1
    if frame.scene.ground is not None:
        polygon = pad_corners(frame.scene.ground.polygon(), max(corners.shape[1], len(frame.scene.ground.corners)))
        corners = np.concatenate([pad_corners(corners, polygon.shape[0]), polygon[None]])
        normals = np.concatenate([normals, [[0.0, 0.0, 1.0]]])
        rgb = np.concatenate([rgb, [[0, 0, 0]]]).astype(np.uint8)
        ground = len(corners) - 1
    depth_along = np.einsum("nkj,j->nk", corners - target, eye)
    ahead = (distance - view.near) - depth_along
    corners, count = clip_halfspace(corners, ahead, width=corners.shape[1] + 1)
    rel = np.where((count >= 3)[:, None, None], corners - target, 0.0)     # none behind the eye
    d, r, u = rel @ eye, rel @ right, rel @ up
    scale = distance / (distance - d)
    screen = origin + zoom * scale[..., None] * np.stack([r, -u], axis=-1)
    area = 0.5 * np.abs(signed_area2(screen))
    usable = (count >= 3) & (area > 1e-9)
    big = screen * factor
    w, h = width * factor, height * factor
    best = np.full(h * w, np.inf)
    winner = np.full(h * w, -1, dtype=np.int64)
    chosen = np.flatnonzero(usable)
    anchor = corners.mean(axis=1)
    for chunk in np.array_split(chosen, max(1, len(chosen) // 3000)):
        if len(chunk) == 0:
            continue
        part = big[chunk]
        facet, px, py = pixel_candidates(part, w, h)
        samples = np.stack([px + 0.5, py + 0.5], axis=1)
        inside = np.all(edge_values(part, facet, samples) >= 0, axis=1)
        index, px, py = chunk[facet[inside]], px[inside], py[inside]
        # The sample's point on the target's plane, and the ray to it from the eye.
        a = ((px + 0.5) / factor - origin[0]) / zoom
        b = -((py + 0.5) / factor - origin[1]) / zoom
        ray = a[:, None] * right + b[:, None] * up - distance * eye
        n = normals[index]
        t = np.einsum("ij,ij->i", n, anchor[index] - point) / np.einsum("ij,ij->i", n, ray)
        keep_nearest(py * w + px, t, index, best, winner)
    return winner.reshape(h, w), rgb, ground


def wrong_pixels_against_zbuffer(scene, scale=1, factor=4):
    """Pixels whose colour is not that of the nearest facet, away from edges.

    The facets are the render's own visible ones (:func:`draw_list`); for a
    perspective camera, the world facets seen from the eye
    (:func:`perspective_zbuffer`, independent of the renderer's warp), with
    the ground: its pixels must show its colour, its shadow's, or a blend
    of the two (a pixel the shadow's edge crosses).
    A pixel counts when all its ``factor**2`` samples see the same facet and
    its 8 neighbours do too (the 1 px band around edges is left out); it is
    wrong when its cairosvg colour differs from that facet's colour by more
    than 2 levels in some channel. Returns ``(wrong, checked)``. A colour
    bar is left out of the render checked: it lies beside the canvas, and
    the figure keeps its place without it (``tests/test_colorbar.py``).
    """
    if scene.colorbar is not None:
        scene = scene.replace(colorbar=None)
    width, height = scene.canvas.width * scale, scene.canvas.height * scale
    ground = -1
    if scene.camera.projection == "perspective":
        if scale != 1:
            raise ValueError("the perspective z-buffer samples the canvas at scale 1 only")
        winner, rgb, ground = perspective_zbuffer(prepare(scene), width, height, factor)
    else:
        screen, rgb, _, depth = draw_list(scene)
        winner = zbuffer(screen * scale, depth, width, height, factor)
    blocks = winner.reshape(height, factor, width, factor)
    first = blocks[:, 0, :, 0]
    uniform = np.all(blocks == first[:, None, :, None], axis=(1, 3)) & (first >= 0)
    same_as_neighbours = uniform.copy()
    padded = np.pad(first, 1, constant_values=-2)
    for dy in range(3):
        for dx in range(3):
            same_as_neighbours &= padded[dy:dy + height, dx:dx + width] == first
    checked = erode(uniform, 1) & same_as_neighbours
    raster = rasterize(render(scene), scale=scale)[..., :3].astype(int)
    expected = np.asarray(rgb, dtype=int)[np.maximum(first, 0)]
    wrong = checked & np.any(np.abs(raster - expected) > 2, axis=-1)
    if ground >= 0:
        # The ground's pixels: lit, shadowed, or a blend of the two where
        # the shadow's edge crosses them (within 2 levels of that segment).
        lit, dark = (np.array(parse_color(c), float) for c in (scene.ground.color, scene.ground.shadow_color))
        on = first == ground
        step = dark - lit
        t = np.clip(((raster[on] - lit) @ step) / max(float(step @ step), 1e-12), 0.0, 1.0)
        off = np.abs(raster[on] - (lit + t[:, None] * step)).max(axis=1) > 2
        wrong[on] = checked[on] & off
    return int(wrong.sum()), int(checked.sum())


def seen_by_brute_force(frame, points: np.ndarray, margin: float):
    """Whether each world point is seen among the frame's facets, by testing every facet.

    Independent of :mod:`svgfacets.sightlines`: a point is hidden when some
    facet (front- or back-facing, each cut into a fan of triangles) contains
    its screen position and lies nearer along the view than the point by
    more than ``margin`` (scene units). Returns ``(seen, unsure)``: unsure
    where a facet's depth is within ``margin`` of the point's or the point
    lies within ``margin * zoom`` px of a facet's edge in screen (the
    ambiguous places, left out of comparisons).
    """
    corners = frame.facets.corners
    k = corners.shape[1]
    triangles = np.concatenate([corners[:, [0, j, j + 1]] for j in range(1, k - 1)])
    screen, depth = frame.view.project(triangles), frame.view.depth(triangles)
    area = signed_area2(screen)
    keep = np.abs(area) > 1e-12
    screen, depth, area = screen[keep], depth[keep], area[keep]
    plane = depth_planes(screen, depth)
    where, own = frame.view.project(points), frame.view.depth(points)
    edge_px = margin * frame.view.zoom
    seen = np.ones(len(points), dtype=bool)
    unsure = np.zeros(len(points), dtype=bool)
    lengths = np.linalg.norm(np.roll(screen, -1, axis=1) - screen, axis=2)
    for chunk in np.array_split(np.arange(len(points)), max(1, len(points) * len(screen) // 2_000_000)):
        s = where[chunk]
        start = screen[None]
        edge = np.roll(screen, -1, axis=1)[None] - start
        rel = s[:, None, None, :] - start
        cross = np.sign(area)[None, :, None] * (edge[..., 0] * rel[..., 1] - edge[..., 1] * rel[..., 0])
        distance = cross / np.maximum(lengths[None], 1e-300)            # px from each edge, >= 0 inside
        inside = np.all(distance >= 0, axis=2)
        near_edge = inside & (distance.min(axis=2) < edge_px)
        facet_depth = plane[None, :, 0] * s[:, None, 0] + plane[None, :, 1] * s[:, None, 1] + plane[None, :, 2]
        gap = own[chunk, None] - facet_depth                             # > 0: the facet is nearer
        seen[chunk] = ~np.any(inside & (gap > margin), axis=1)
        unsure[chunk] = np.any(inside & (np.abs(gap) <= margin), axis=1) | np.any(near_edge, axis=1)
    return seen, unsure


def blended_zbuffer(scene, scale=1, factor=4):
    """The picture a scene with translucent shapes should show, from z-buffers alone.

    Independently of the order, the hidden-polygon removal and the SVG: one
    z-buffer of the opaque shapes' facets (back faces of closed shapes
    culled) gives each sample its colour, or the background's; then, for
    each translucent shape, farthest first by the mean depth of its facets,
    a z-buffer of its own facets gives its nearest facet, which is
    composited at its opacity (``a * facet + (1 - a) * below``) where it is
    nearer than the opaque one. Scenes without a ground only.

    Returns ``(expected (h, w, 3) float, uniform (h, w) bool)``: the colour
    of each pixel, and whether every sample of the pixel and of its 8
    neighbours has that colour (the pixels worth checking: facets of one
    colour may meet there, but no edge between colours is near).
    """
    if scene.ground is not None:
        raise ValueError("blended_zbuffer: scenes without a ground only")
    frame = prepare(scene)
    facets = frame.facets
    seen = facets.two_sided | (facets.normal @ frame.view.eye > 1e-12)
    facets = facets.take(seen)
    rgb = frame.palettes[facets.palette, facets.index].astype(float)
    width, height = scene.canvas.width * scale, scene.canvas.height * scale
    screen = frame.view.project(facets.corners) * scale
    depth = frame.view.depth(facets.corners)
    opacity = np.array([s.opacity for s in scene.shapes])[facets.shape]
    solid = np.flatnonzero(opacity == 1)
    winner, near = zbuffer(screen[solid], depth[solid], width, height, factor, with_depth=True)
    background = np.array([int(css_color(scene.canvas.background)[i:i + 2], 16) for i in (1, 3, 5)], float)
    colour = np.where((winner >= 0)[..., None], rgb[solid][np.maximum(winner, 0)], background)
    means = [(-depth[facets.shape == k].mean(), k) for k in np.unique(facets.shape[opacity < 1])]
    for _, k in sorted(means):
        alpha = scene.shapes[k].opacity
        mine = np.flatnonzero(facets.shape == k)
        found, there = zbuffer(screen[mine], depth[mine], width, height, factor, with_depth=True)
        shown = (found >= 0) & (there < near)
        colour = np.where(shown[..., None], alpha * rgb[mine][np.maximum(found, 0)] + (1 - alpha) * colour, colour)
    blocks = colour.reshape(height, factor, width, factor, 3)
    low, high = blocks.min(axis=(1, 3)), blocks.max(axis=(1, 3))
    pad_low = np.pad(low, ((1, 1), (1, 1), (0, 0)), constant_values=-1.0)
    pad_high = np.pad(high, ((1, 1), (1, 1), (0, 0)), constant_values=999.0)
    spread = np.zeros((height, width))
    for dy in range(3):
        for dx in range(3):
            spread = np.maximum(spread, np.max(pad_high[dy:dy + height, dx:dx + width] - low, axis=-1))
            spread = np.maximum(spread, np.max(high - pad_low[dy:dy + height, dx:dx + width], axis=-1))
    return blocks[:, 0, :, 0], spread <= 0.5


def wrong_pixels_blended(scene, scale=1, factor=4, levels=3):
    """``(wrong, checked)``: pixels of the cairosvg raster more than ``levels`` off the
    colour :func:`blended_zbuffer` expects, among those it checks.

    Pixels on an edge between facets of one colour are checked too (unlike
    :func:`wrong_pixels_against_zbuffer`); cairosvg leaves up to 3 levels of
    conflation on some of them where the two facets are drawn in different
    paths (measured: a one-colour 24 x 12 torus alone, 160 x 128, has 87
    pixels more than 2 levels off and none more than 3), hence 3 levels.
    """
    expected, checked = blended_zbuffer(scene, scale, factor)
    raster = rasterize(render(scene), scale=scale)[..., :3].astype(float)
    wrong = checked & np.any(np.abs(raster - expected) > levels, axis=-1)
    return int(wrong.sum()), int(checked.sum())
