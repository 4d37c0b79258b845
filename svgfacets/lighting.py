"""The seed's lighting: ambient + diffuse + a specular patch, as ramp indices."""

from __future__ import annotations

import numpy as np


def clamped(light, shape) -> bool:
    """Whether ``shape``'s facets have their cosine clamped at 0 under ``light``.

    ``unlit = "auto"`` takes the shape's ``auto_unlit``: ``"background"`` for
    the seed's analytic shapes (the gallery keeps the seed's look), and
    ``"ambient"`` for meshes, whose unlit parts would otherwise vanish into
    the background and cut holes in their silhouette.
    """
    rule = getattr(shape, "auto_unlit", "background") if light.unlit == "auto" else light.unlit
    return rule == "ambient"


def shade(normals: np.ndarray, light, eye: np.ndarray, clamp=None, specular=True) -> np.ndarray:
    """Ramp index per facet.

    Parameters
    ----------
    normals : (n, 3) float
        Unit normals, oriented towards the side that is seen.
    light : Light
        ``direction`` (unit, towards the source), ``ambient``, ``diffuse``,
        ``specular_threshold``, ``specular_gain``, ``background_index`` and
        ``unlit`` (``"background"`` or ``"ambient"``).
    eye : (3,) or (n, 3) float
        Unit vector towards the eye (a parallel view), or from each facet
        to the eye (a perspective one).
    clamp : bool or (n,) bool, optional
        Facets whose cosine is clamped at 0 (the ``"ambient"`` rule); the
        others follow the ``"background"`` rule. By default, from
        ``light.unlit`` alone (``"auto"`` then means the seed's
        ``"background"``); :func:`svgfacets.frame.prepare` passes each
        facet's shape's rule (:func:`clamped`).
    specular : bool or (n,) bool, optional
        Facets that get the specular patch (default all). Colour by value
        gets none (:func:`svgfacets.frame.prepare`): a flat patch per facet
        whitens whole triangles of a data surface, and its colour is the data's.

    Returns
    -------
    (n,) int64 in 0..255

    The seed computes ``icolor = ambient + diffuse * (N . S)`` into an int
    (truncation); if that falls below the background index (20) the facet is
    painted the background colour, else ``(R . O - 0.92) * 55 / 0.08`` is
    added when ``R . O > 0.92`` with ``R = 2 (S . N) N - S``. With
    ``unlit = "ambient"`` the cosine is clamped at 0 instead (the seed's
    torus: ``30 + 205 * max(cos, 0)``). Indices above 255 are clamped (the
    seed's 25 + 180 + 55 would overrun its table).
    """
    s = np.asarray(light.direction, dtype=float)
    cosine = normals @ s
    if clamp is None:
        clamp = light.unlit == "ambient"
    clamp = np.broadcast_to(np.asarray(clamp, dtype=bool), cosine.shape)
    index = _trunc(light.ambient + light.diffuse * np.where(clamp, np.maximum(cosine, 0.0), cosine))
    reflected = 2 * cosine[:, None] * normals - s
    mirror = reflected @ eye if np.ndim(eye) == 1 else np.einsum("ij,ij->i", reflected, eye)
    threshold = light.specular_threshold
    gain = light.specular_gain / max(1.0 - threshold, 1e-12)
    lit = np.asarray(specular, dtype=bool) & (cosine > 0) & (mirror > threshold) & (index >= light.background_index)
    index = np.where(lit, _trunc(index + (mirror - threshold) * gain), index)
    index = np.where(~clamp & (index < light.background_index), light.background_index, index)
    return np.clip(index, 0, 255).astype(np.int64)


def _trunc(values: np.ndarray) -> np.ndarray:
    """The C cast to int (truncation), read on values rounded to 1e-9.

    An index that is whole in exact arithmetic (25 + 180 * 0, or a full
    highlight at R . O = 1) often lands a hair below in floating point;
    rounding first keeps it on its level instead of one below.
    """
    return np.trunc(np.round(values, 9))
