"""Each facet's colour as a row of the colour tables and an index into it.

A shape coloured by its ramp has one row, its ramp (the seed's; the index
is the lighting's, :func:`svgfacets.lighting.shade`). A shape coloured by
value, unlit, has one row, its colormap, and each facet's index is the
level of its value (:func:`svgfacets.colormaps.levels`). Lit, it has one
row per level its facets use, that colour shaded at every lighting index
(:func:`svgfacets.colormaps.lit_rows`), and the index stays the lighting's.
A row and an index make at most 256 x 256 colours per shape, however many
facets: faces that share both share a colour band.
"""

from __future__ import annotations

import numpy as np

from . import colormaps

#: Two hex digits of each byte, for formatting whole tables at once.
_HEX = np.array([f"{i:02x}" for i in range(256)])


def color(scene, facets, scale_exponent: int = 0):
    """``(palette (n,), index (n,), palettes (rows, 256, 3) uint8, ranges (shapes, 2))``.

    ``facets`` carry their shape, lighting index and value; ``ranges`` is
    each shape's ``[low, high]`` of colour by value (NaN for the others).
    Corners times ``2 ** scale_exponent`` are the scene's own coordinates
    (a normalised scene's, :func:`svgfacets.units.normalised`).
    """
    shapes, light = scene.shapes, scene.light
    palette, index = facets.palette.copy(), facets.index.copy()
    rows, ranges = [], np.full((len(shapes), 2), np.nan)
    mine = _by_shape(facets.shape, len(shapes))
    for number, shape in enumerate(shapes):
        members = mine[number]
        if shape.color_by is None:
            palette[members] = len(rows)
            rows.append(shape.palette(light)[None])
            continue
        corners = facets.corners[members]
        low, high = ranges[number] = value_range(shape, facets.value[members],
                                                 np.ldexp(corners, scale_exponent) if scale_exponent else corners)
        table = colormaps.colormap(shape.colormap)
        level = colormaps.levels(facets.value[members], low, high)
        if not shape.lit:
            palette[members] = len(rows)
            index[members] = level
            rows.append(table[None])
            continue
        used, rank = np.unique(level, return_inverse=True)
        palette[members] = len(rows) + rank.reshape(-1)
        rows.extend(colormaps.lit_rows(table[used]))
    palettes = np.concatenate([r.reshape(-1, 256, 3) for r in rows]) if rows else np.zeros((0, 256, 3), np.uint8)
    return palette, index, palettes, ranges


def value_range(shape, values, corners) -> tuple[float, float]:
    """A shape's ``range``, else its data's: the ``values`` given, or its corners' coordinate."""
    if shape.range is not None:
        return shape.range
    given = shape.data_range()
    if given is None:
        if len(corners) == 0:
            return colormaps.value_range(0.0, 0.0)
        axis = "xyz".index(shape.color_by)
        given = float(corners[..., axis].min()), float(corners[..., axis].max())
    return colormaps.value_range(*given)


def hex_tables(palettes: np.ndarray) -> np.ndarray:
    """``(rows, 256) str``: every colour as ``'#rrggbb'``, formatted in whole arrays."""
    r, g, b = (_HEX[palettes[..., c]] for c in range(3))
    return np.char.add(np.char.add(np.char.add("#", r), g), b)


def _by_shape(shape: np.ndarray, count: int) -> list:
    """The facet indices of each shape, ``count`` arrays (one sort, no per-facet loop)."""
    order = np.argsort(shape, kind="stable")
    bounds = np.searchsorted(shape[order], np.arange(count + 1))
    return [order[bounds[k]:bounds[k + 1]] for k in range(count)]
