"""A height field's exact back-to-front order, without a pair test.

A grid of heights ``z[i][j]`` over a rectilinear lattice (one ``x`` per
column, one ``y`` per row, each monotone) is a surface that every vertical
line meets once. Seen in a *parallel* projection, every view ray's
horizontal shadow is a line with the same direction ``h`` (the view
direction's horizontal part, in the grid's own frame). Going away from the
eye along a ray, its shadow moves along ``h``, so it crosses the lattice's
cells in an order monotone in both cell indices: with ``I``, ``J`` the
row and column numbers oriented along ``h`` (turned when ``h``'s
component along the axis is negative, either index when it is zero), a
cell ``A`` can be in front of a cell ``B`` at some point of the screen only
if ``I_A <= I_B`` and ``J_A <= J_B``. Two different cells ordered both
ways would be one cell, so drawing cells by decreasing ``I + J`` (cells of
equal sum never overlap on screen: one of their indices would have to
grow and the other shrink) is a valid painter's order.

A cell cut into two triangles along a diagonal: a ray's shadow crosses the
diagonal's line at most once, always from the same side (that of ``-h``)
to the other, so the triangle on ``h``'s side is the farther one and is
drawn first; with ``h`` along the diagonal, the two never overlap.

Edge cases: a view from straight above (``h = 0``) sees every point of the
surface once, nothing overlaps; holes (missing cells) only remove cells
from a valid order; pieces of facets (cut at the ground's plane) lie in
their facet's triangle and keep its place. The grid's own frame (before
``rotate`` and ``center``) is where the argument runs: a parallel view of
a rotated grid is a parallel view of the grid with the view direction
turned back. A perspective view has no common direction and is not
ordered here.

Functions work on whole arrays: :func:`lattice` reads the lattice off a
grid's vertices (or says there is none), :func:`cut_diagonals` which
diagonal each cell was cut along, and :func:`back_to_front` gives the
order of any facets lying in the lattice's cells.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Lattice:
    """The cells of a height field.

    Attributes
    ----------
    columns : (m,) float
        ``x`` of each column of vertices, strictly monotone (where cells use it).
    rows : (n,) float
        ``y`` of each row of vertices, strictly monotone (where cells use it).
    diagonals : (m - 1, n - 1) int8
        How each cell was drawn: 0 whole (or missing), +1 cut along
        ``(x_j, y_i) - (x_j+1, y_i+1)``, -1 along ``(x_j+1, y_i) - (x_j, y_i+1)``.
    """

    columns: np.ndarray
    rows: np.ndarray
    diagonals: np.ndarray


def lattice(points: np.ndarray, pieces: np.ndarray) -> Lattice | None:
    """The lattice of a grid's vertices, or ``None`` when they are not a height field on one.

    Parameters
    ----------
    points : (1, m, n, 3) float
        The (welded) vertex grid: ``points[0, j, i] = (x_j, y_i, z_ij)``,
        NaN where a vertex is missing.
    pieces : (P, 4) int
        The facets' corners as indices into ``points.reshape(-1, 3)``
        (:func:`svgfacets.grids.pieces`).

    A height field needs one grid (``p = 1``), every present vertex of a
    column at the same ``x`` and of a row at the same ``y`` (bit for bit),
    and those strictly monotone; a column or row with no vertex present
    takes an interpolated place (no cell uses it).
    """
    if points.ndim != 4 or points.shape[0] != 1 or points.shape[1] < 2 or points.shape[2] < 2:
        return None
    grid = points[0]
    present = np.all(np.isfinite(grid), axis=-1)
    columns = _axis_values(grid[..., 0], present)
    rows = _axis_values(grid[..., 1].T, present.T)
    if columns is None or rows is None:
        return None
    m, n = present.shape
    diagonals = np.zeros((m - 1, n - 1), np.int8)
    j, i = pieces // n, pieces % n
    j0, i0 = j.min(axis=1), i.min(axis=1)
    local = (j - j0[:, None]) * 2 + (i - i0[:, None])         # 0: (j, i), 1: (j, i+1), 2: (j+1, i), 3: (j+1, i+1)
    has = np.stack([np.any(local == k, axis=1) for k in range(4)], axis=1)
    triangle = has.sum(axis=1) == 3
    main = triangle & has[:, 0] & has[:, 3]
    anti = triangle & has[:, 1] & has[:, 2]
    diagonals[j0[main], i0[main]] = 1
    diagonals[j0[anti], i0[anti]] = -1
    return Lattice(columns, rows, diagonals)


def _axis_values(values: np.ndarray, present: np.ndarray) -> np.ndarray | None:
    """One value per leading index of ``values (m, n)`` (over its present entries), or ``None``."""
    low = np.where(present, values, np.inf).min(axis=1)
    high = np.where(present, values, -np.inf).max(axis=1)
    known = np.flatnonzero(np.isfinite(low))
    if len(known) < 2 or np.any(low[known] != high[known]):
        return None
    steps = np.diff(low[known])
    if not (np.all(steps > 0) or np.all(steps < 0)):
        return None
    return np.interp(np.arange(len(low)), known, low[known]) if len(known) < len(low) else low


def back_to_front(local: np.ndarray, grid: Lattice, direction: np.ndarray, colors: np.ndarray | None = None
                  ) -> np.ndarray | None:
    """An exact painter's order of facets lying in a height field's cells, seen along ``direction``.

    Parameters
    ----------
    local : (k, K, 3) float
        The facets (or pieces of them), in the grid's own frame.
    grid : Lattice
    direction : (3,) float
        The view direction (from the eye into the scene) in the grid's frame.
    colors : (k,) int, optional
        A colour key per facet: facets whose order is free (on one
        anti-diagonal of cells, same side of their cells' diagonals) are
        grouped by it, so that runs of one colour are long.

    Returns
    -------
    (k,) int64 permutation, farthest first, or ``None`` when some facet's
    centre lies outside the lattice.
    """
    k = len(local)
    centre = local.mean(axis=1)
    j = _cell(grid.columns, centre[:, 0])
    i = _cell(grid.rows, centre[:, 1])
    if j is None or i is None:
        return None
    h = direction[:2]
    # Farther along h = larger oriented index.
    sign_j = np.sign(h[0]) * np.sign(grid.columns[-1] - grid.columns[0])
    sign_i = np.sign(h[1]) * np.sign(grid.rows[-1] - grid.rows[0])
    steps = sign_j * j + sign_i * i
    # Within a cut cell: the side of its diagonal the facet lies on, times
    # the side h points to (> 0: the farther triangle).
    diagonal = grid.diagonals[j, i]
    x0, x1 = grid.columns[j], grid.columns[j + 1]
    start_y = np.where(diagonal > 0, grid.rows[i], grid.rows[i + 1])
    end_y = np.where(diagonal > 0, grid.rows[i + 1], grid.rows[i])
    dx, dy = x1 - x0, end_y - start_y
    side = np.sign(dx * (centre[:, 1] - start_y) - dy * (centre[:, 0] - x0))
    toward = np.sign(dx * h[1] - dy * h[0])
    farther = np.where(diagonal != 0, side * toward, 0.0)
    # Free among equals: the far triangles with the whole cells, then the near ones.
    near = (farther < 0).astype(np.int64)
    colors = np.zeros(k, np.int64) if colors is None else colors
    return np.lexsort((np.arange(k), colors, near, -steps))


def _cell(edges: np.ndarray, values: np.ndarray) -> np.ndarray | None:
    """The cell (between ``edges[c]`` and ``edges[c + 1]``) of each value, or ``None`` if one is outside."""
    flip = edges[-1] < edges[0]
    ascending = -edges if flip else edges
    values = -values if flip else values
    if np.any(values < ascending[0]) or np.any(values > ascending[-1]):
        return None
    return np.minimum(np.searchsorted(ascending, values, side="right") - 1, len(edges) - 2)
