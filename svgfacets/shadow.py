"""The cast shadow on the ground, as geometry.

Under parallel light ``S`` a point ``p`` above the ground plane ``z = g``
shades the ground at ``p - S (p_z - g) / S_z``. The shadow of a closed shape
is the union of the projections of its facets that face the light (they
cover the shadow with one consistent orientation); a two-sided facet is
projected whichever way it faces. The union itself is taken in screen space
by :func:`svgfacets.outline.union` and written as one nonzero-filled path.

The seed instead tests a grid of ground points (step 0.01) against the
sphere; :func:`dot_grid` keeps that algorithm as a slow, independent
reference for the tests and the benchmark.
"""

from __future__ import annotations

import numpy as np

from . import outline
from .colors import css_color
from .geometry import clip_above, pad_corners
from .frame import snap
from .svg import Layer, path_data

#: A light closer to the horizon than this (|S_z|) casts no shadow on the
#: ground: the shadow would be unbounded.
HORIZON = 1e-6


def cast_shadow(corners: np.ndarray, normals: np.ndarray, two_sided: np.ndarray,
                direction, ground_z: float) -> np.ndarray:
    """Shadow polygons on the ground plane.

    Parameters
    ----------
    corners : (n, k, 3) float
    normals : (n, 3) float, unit
    two_sided : (n,) bool
    direction : (3,) unit vector towards the light
    ground_z : float

    Returns
    -------
    (m, k or 2k, 3) float
        Polygons lying in ``z = ground_z`` (parts below the ground are clipped
        off first, which may double the corner slots); empty when the light
        is at or below the horizon.
    """
    s = np.asarray(direction, dtype=float)
    if s[2] <= HORIZON or len(corners) == 0:
        return np.zeros((0, 2 * corners.shape[1], 3))
    lit = two_sided | (normals @ s > 0)
    polygons = corners[lit]
    below = np.any(polygons[..., 2] < ground_z, axis=1)
    if below.any():
        # Only facets reaching below the ground need clipping; the rest keep
        # their corners (padded by repeating the last one).
        cut, kept = clip_above(polygons[below], ground_z)
        polygons = np.concatenate([pad_corners(polygons[~below], cut.shape[1]), cut[kept]])
    height = polygons[..., 2:3] - ground_z
    return polygons - height * (s / s[2])


def shadow_layer(frame) -> Layer | None:
    """The cast shadow as one nonzero path (the union of the lit facets' shadows)."""
    ground = frame.scene.ground
    if ground is None or not ground.shadow:
        return None
    # Cast in the world, along the parallel light, by every facet (those
    # behind the eye too); then brought into view space like the ground.
    facets = frame.world
    polygons = cast_shadow(facets.corners, facets.normal, facets.two_sided, frame.scene.light.direction, ground.z)
    polygons = frame.view.in_view(polygons)[0]
    if len(polygons) == 0:
        return None
    flat = frame.view.project(polygons)
    if flat.shape[1] == 4:
        flat = untwist(flat)
    screen = snap(flat, frame.units)
    if frame.convex:
        # The shadow of a convex body is convex: the hull of its corners' shadows.
        loop = outline.hull(screen.reshape(-1, 2))
        d = path_data(loop, np.array([0, len(loop)]))
    else:
        d = path_data(*outline.union(screen)[:2])
    return Layer(d, css_color(ground.shadow_color))


def untwist(quads: np.ndarray) -> np.ndarray:
    """Quads whose opposite edges cross (bow-ties, e.g. a self-intersecting
    torus's facets at its axis) become their two triangles.

    A nonzero fill would count a bow-tie's two lobes with opposite signs;
    as triangles, each is oriented on its own. ``(m, 4, 2)`` in and out.
    """
    a, b, c, d = (quads[:, i] for i in range(4))

    def crossing(p, q, r, t):
        """Where segment pq crosses segment rt strictly inside both, and whether."""
        e, f, g = q - p, t - r, r - p
        den = e[:, 0] * f[:, 1] - e[:, 1] * f[:, 0]
        safe = np.where(den != 0, den, 1.0)
        s = (g[:, 0] * f[:, 1] - g[:, 1] * f[:, 0]) / safe
        u = (g[:, 0] * e[:, 1] - g[:, 1] * e[:, 0]) / safe
        hit = (den != 0) & (s > 0) & (s < 1) & (u > 0) & (u < 1)
        return p + s[:, None] * e, hit

    point_ab, ab_cd = crossing(a, b, c, d)
    point_bc, bc_da = crossing(b, c, d, a)
    if not (ab_cd.any() or bc_da.any()):
        return quads
    pieces = [quads[~(ab_cd | bc_da)]]
    for hit, point, lobes in ((ab_cd, point_ab, ((1, 2), (3, 0))), (bc_da, point_bc, ((2, 3), (0, 1)))):
        if hit.any():
            for i, j in lobes:
                triangle = np.stack([point[hit], quads[hit, i], quads[hit, j], quads[hit, j]], axis=1)
                pieces.append(triangle)
    return np.concatenate(pieces)


def dot_grid(direction, center, radius: float, ground_z: float, step: float = 0.01,
             x_range=(-1.0, 2.0), y_range=(-1.0, 3.0)) -> np.ndarray:
    """The seed's ``ombreportee()``: ground points shadowed by a sphere.

    A ground point B is shadowed when the line through B along S passes
    within ``radius`` of the centre: with ``Q = -(S . (B - c))``,
    ``|B - c + Q S|^2 < R^2``. Returns the shadowed points, ``(m, 3)``.
    """
    s = np.asarray(direction, dtype=float)
    xs = np.arange(x_range[0], x_range[1], step)
    ys = np.arange(y_range[0], y_range[1], step)
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    points = np.stack([gx.ravel(), gy.ravel(), np.full(gx.size, ground_z)], axis=1)
    rel = points - np.asarray(center, dtype=float)
    q = -(rel @ s)
    inside = np.einsum("ij,ij->i", rel + q[:, None] * s, rel + q[:, None] * s) < radius ** 2
    return points[inside]
