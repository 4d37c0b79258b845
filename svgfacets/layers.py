"""Facet polygons reduced to SVG layers: colour bands, painter-ordered runs,
wireframe edges and the silhouette that clips the underlay.

Everything here works on integer SVG coordinates (``units`` per px), where
shared vertices are equal bit for bit, so shared edges cancel exactly in
:func:`svgfacets.outline.union`.
"""

from __future__ import annotations

import numpy as np

from . import outline
from .colors import css_color
from .svg import Layer, grouped_path_data, path_data


def silhouette(screen: np.ndarray, convex: bool, units: int) -> str:
    """Path data of the outline that clips the underlay, for shaded polygons ``screen (n, k, 2)``.

    The bands of one convex shape cover its projection: their hull. That
    underlay is clipped to it less half a pixel, off the antialiased rim,
    whose pixels then keep their exact coverage. Otherwise the union of
    the polygons.
    """
    if convex:
        loop = np.rint(outline.inset(outline.hull(screen.reshape(-1, 2)), 0.5 * units)).astype(np.int64)
        return path_data(loop, [0, len(loop)]) if len(loop) >= 3 else ""
    return path_data(*outline.union(screen)[:2]) if len(screen) else ""


def bands(screen, rows, indices, tables, rank=None) -> list[Layer]:
    """One path per colour: the outline of all polygons of one colour row and index
    (``rows`` and ``indices`` per polygon, into ``tables``: a shape's ramp, or its colormap).

    For polygons whose drawing order does not matter (the visible facets of
    one closed convex shape, facets that overlap nothing, or polygons cut
    to their visible parts): same-coloured neighbours merge, so inner edges
    vanish from the file and the raster. ``rank (m,)``, where given, is each
    polygon's place in the exact order: bands are then drawn by their
    polygons' mean rank (roughly back to front), so where two cut pieces
    overlap by their rounding to the grid the nearer one is on top.
    """
    if len(screen) == 0:
        return []
    values, group = np.unique((255 - indices) * len(tables) + rows, return_inverse=True)
    if rank is None:
        # Brightest first: the underlay's strokes of darker bands then lie over
        # brighter ones, never the reverse (measured: fewer out-of-range pixels
        # where narrow specular bands crowd together, tests/test_seams.py).
        sequence = np.arange(len(values))
    else:
        mean = np.bincount(group, weights=rank, minlength=len(values)) / np.bincount(group, minlength=len(values))
        sequence = np.argsort(mean, kind="stable")
    place = np.empty_like(sequence)
    place[sequence] = np.arange(len(sequence))
    points, starts, loop_group = outline.union(screen, place[group])
    data = grouped_path_data(points, starts, loop_group, len(values))
    values = values[sequence]
    colors = tables[values % len(tables), 255 - values // len(tables)].tolist()
    return [Layer(d, c, c) for d, c in zip(data, colors) if d]


def runs(polygons, slots, indices, rows, wire, tables, background) -> list[Layer]:
    """Painter-ordered paths: consecutive polygons of one colour share a path.

    ``polygons (p, k, 2)`` int are drawn in the order of their ``slots
    (p,)`` (ascending; a polygon cut to its visible pieces has several
    polygons in one slot); ``indices``, ``rows`` (of ``tables``) and ``wire`` are per slot.
    Merging only consecutive slots keeps the drawing order exactly; a
    wireframe facet is its own path (filled with the background, stroked in
    the ramp's full colour), so later facets hide the lines behind them.
    """
    key = rows * 256 + indices
    new = np.ones(len(key), dtype=bool)
    new[1:] = (key[1:] != key[:-1]) | wire[1:] | wire[:-1]
    run = np.cumsum(new) - 1
    points, starts, loop_run = outline.union(polygons, run[slots])
    data = grouped_path_data(points, starts, loop_run, int(run[-1]) + 1)
    first = np.flatnonzero(new)
    fills = tables[rows[first], indices[first]].tolist()
    lines = tables[rows[first], 205].tolist()
    back = css_color(background)
    layers = []
    for d, fill, line, is_wire in zip(data, fills, lines, wire[first].tolist()):
        if d:
            layers.append(Layer(d, back, line, width=1.0) if is_wire else Layer(d, fill, fill))
    return layers


def wire_edges(screen, table) -> list[Layer]:
    """The seed's ``facettes()``: every edge of the visible facets, once."""
    start = screen.reshape(-1, 2)
    end = np.roll(screen, -1, axis=1).reshape(-1, 2)
    proper = np.any(start != end, axis=1)
    start, end = start[proper], end[proper]
    swap = _less(end, start)[:, None]
    pairs = np.concatenate([np.where(swap, end, start), np.where(swap, start, end)], axis=1)
    unique = np.unique(pairs, axis=0)
    d = path_data(unique.reshape(-1, 2), np.arange(0, 2 * len(unique) + 1, 2), closed=False)
    return [Layer(d, None, table[205], width=1.0)] if d else []


def _less(a, b):
    """Row-wise lexicographic ``a < b`` for (n, 2) int arrays."""
    return (a[:, 0] < b[:, 0]) | ((a[:, 0] == b[:, 0]) & (a[:, 1] < b[:, 1]))
