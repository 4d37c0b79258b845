"""Colour by value: colormaps, the quantisation of values to them, and their lit shades.

A colormap is a ``(256, 3) uint8`` table, like a ramp, but indexed by the
*value*: ``level = round(255 (v - low) / (high - low))``, clamped to 0..255.
The named ones (:data:`COLORMAPS`) ship as data (``colormap_tables.py``,
written by ``benchmarks/make_colormaps.py``, which says where each comes
from); a list of colour stops makes a custom one, read as a ramp is
(:func:`svgfacets.colors.ramp`).

Lit, a colour is shaded by the seed's lighting index ``k`` (0..255) the way
matplotlib's ``LightSource.blend_hsv`` shades a colormap (its default
``hsv_min_val = 0``, ``hsv_max_val = 1``, ``hsv_min_sat = 1``,
``hsv_max_sat = 0``), with the intensity

    i = (k - 205) / 205   for k <= 205     (dark: towards black)
    i = (k - 205) / 50    for k >  205     (the specular patch: towards white)

so that index 205, a facet facing the light squarely without highlight
(``ambient + diffuse`` for the seed's 25 + 180), shows the colormap's colour
exactly, as the seed's ramp reaches its full colour at 205 and whitens
above it. In HSV, for ``i < 0``: ``V' = (1 + i) V`` and ``S' = (1 + i) S - i``;
for ``i > 0``: ``V' = (1 - i) V + i`` and ``S' = (1 - i) S`` (a grey, ``S = 0``,
keeps ``S = 0``). Every channel is then non-decreasing in ``k``.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from . import colors
from .colormap_tables import TABLES
from .validate import SceneError

#: The named colormaps.
COLORMAPS = tuple(TABLES)

#: The lighting index at which a lit colour is the colormap's own (the seed's
#: ramp reaches its full colour there, and whitens above it).
FULL_INDEX = 205

#: A colormap in a field annotation: a name, colours spread evenly, or
#: ``[index, colour]`` stops from 0 to 255.
Colormap = Literal[COLORMAPS] | tuple[colors.Color, ...] | tuple[tuple[float, colors.Color], ...]

#: What a shape is coloured by (``None``: its ramp, by the lighting).
COLOR_BY = ("x", "y", "z", "values")


def table(name: str) -> np.ndarray:
    """The ``(256, 3) uint8`` table of a named colormap."""
    return np.frombuffer(bytes.fromhex("".join(TABLES[name])), dtype=np.uint8).reshape(256, 3)


def colormap(spec, key: str = "colormap") -> np.ndarray:
    """A ``(256, 3) uint8`` colormap from a name of :data:`COLORMAPS` or a list of colour stops.

    >>> colormap("gray")[128].tolist(), colormap(["#000000", "#ff0000"])[255].tolist()
    ([128, 128, 128], [255, 0, 0])
    """
    if isinstance(spec, str):
        if spec not in TABLES:
            raise SceneError(key, f"must be one of {', '.join(map(repr, COLORMAPS))} or a list of colour "
                                  f"stops, got {spec!r}")
        return table(spec)
    return colors.ramp(spec, key)


def value_range(low: float, high: float) -> tuple[float, float]:
    """The data's ``[low, high]``, widened when it is a single value.

    A constant field ``c`` gets ``[c - d, c + d]`` with ``d = |c| / 10`` (0.1
    for 0), as matplotlib's colour bar widens it: the value then takes the
    colormap's middle colour.
    """
    if high > low:
        return float(low), float(high)
    d = abs(low) / 10 or 0.1
    return float(low - d), float(low + d)


def levels(values: np.ndarray, low: float, high: float) -> np.ndarray:
    """``(n,) int64``: each value's entry of a 256-entry colormap over ``[low, high]``, clamped.

    >>> levels(np.array([-1.0, 0.0, 0.5, 1.0, 3.0]), 0.0, 1.0).tolist()
    [0, 0, 128, 255, 255]
    """
    scaled = (np.asarray(values, dtype=np.float64) - low) / (high - low) * 255.0
    # Halves go up, read on values rounded to 1e-9 (a value exactly between
    # two entries in exact arithmetic often lands a hair below).
    return np.clip(np.floor(np.round(scaled, 9) + 0.5), 0, 255).astype(np.int64)


def intensity(index) -> np.ndarray:
    """matplotlib's blend intensity ``i`` in [-1, 1] for the seed's lighting index (see the module doc)."""
    k = np.asarray(index, dtype=np.float64)
    return np.where(k <= FULL_INDEX, (k - FULL_INDEX) / FULL_INDEX, (k - FULL_INDEX) / (255 - FULL_INDEX))


def lit_rows(rgb: np.ndarray) -> np.ndarray:
    """``(m, 256, 3) uint8``: each colour ``rgb (m, 3) uint8`` shaded at every lighting index.

    Row ``[j, FULL_INDEX]`` is ``rgb[j]`` itself.
    """
    rgb = np.asarray(rgb, dtype=np.uint8)
    hsv = rgb_to_hsv(rgb.astype(np.float64) / 255.0)[:, None, :]
    hue, sat, val = (np.broadcast_to(hsv[..., c], (len(rgb), 256)).copy() for c in range(3))
    i = np.broadcast_to(intensity(np.arange(256))[None, :], hue.shape)
    coloured = np.abs(sat) > 1e-10
    sat = np.where(coloured & (i > 0), (1 - i) * sat, sat)
    sat = np.where(coloured & (i < 0), (1 + i) * sat - i, sat)
    val = np.where(i > 0, (1 - i) * val + i, np.where(i < 0, (1 + i) * val, val))
    shaded = hsv_to_rgb(np.stack([hue, np.clip(sat, 0, 1), np.clip(val, 0, 1)], axis=-1))
    out = np.rint(shaded * 255.0).astype(np.uint8)
    out[:, FULL_INDEX] = rgb          # exactly, not through two conversions
    return out


def rgb_to_hsv(rgb: np.ndarray) -> np.ndarray:
    """``(..., 3)`` RGB in [0, 1] -> HSV in [0, 1] (matplotlib's ``rgb_to_hsv``)."""
    r, g, b = np.moveaxis(rgb, -1, 0)
    high = rgb.max(axis=-1)
    span = high - rgb.min(axis=-1)
    sat = np.where(high > 0, span / np.where(high > 0, high, 1), 0.0)
    safe = np.where(span > 0, span, 1)
    hue = np.where(r == high, (g - b) / safe, np.where(g == high, 2 + (b - r) / safe, 4 + (r - g) / safe))
    hue = np.where(span > 0, (hue / 6.0) % 1.0, 0.0)
    return np.stack([hue, sat, high], axis=-1)


def hsv_to_rgb(hsv: np.ndarray) -> np.ndarray:
    """``(..., 3)`` HSV in [0, 1] -> RGB in [0, 1] (matplotlib's ``hsv_to_rgb``)."""
    h, s, v = np.moveaxis(hsv, -1, 0)
    sector = np.floor(h * 6.0)
    f = h * 6.0 - sector
    p, q, t = v * (1 - s), v * (1 - s * f), v * (1 - s * (1 - f))
    sector = sector.astype(np.int64) % 6
    choices = [(v, t, p), (q, v, p), (p, v, t), (p, q, v), (t, p, v), (v, p, q)]
    out = [np.choose(sector, [c[channel] for c in choices]) for channel in range(3)]
    return np.stack(out, axis=-1)
