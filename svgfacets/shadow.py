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

from .geometry import clip_above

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
        whole = polygons[~below]
        pad = np.repeat(whole[:, -1:], cut.shape[1] - whole.shape[1], axis=1)
        polygons = np.concatenate([np.concatenate([whole, pad], axis=1), cut[kept]])
    height = polygons[..., 2:3] - ground_z
    return polygons - height * (s / s[2])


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
