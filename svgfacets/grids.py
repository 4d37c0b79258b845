"""Vertex grids to facets: welded borders, the quads of complete cells, Bezier patches.

A grid is ``points (p, m, n, 3) float``: ``p`` grids of ``m x n`` vertices
(a parametric surface's ``u`` along the first axis and ``v`` along the
second; one Bezier patch per grid). Cell ``[i, j]`` is the quad
``P(i, j), P(i + 1, j), P(i + 1, j + 1), P(i, j + 1)``, whose Newell normal
follows ``dP/du x dP/dv``. A vertex with a NaN coordinate is missing: the
cells that touch it are left out (a hole).

Seams and poles lie on the borders of the parameter rectangle: a torus's
row ``u = 0`` is its row ``u = 2 pi``, a Moebius strip's is the same row
reversed, a sphere's first column is one point, two Bezier patches share
an edge. :func:`weld` finds the border vertices that coincide within a
tolerance and makes them equal bit for bit, so that facets meeting there
share their corners exactly (no crack, and the drawing's shared-edge
rules apply); a cell whose corners collapse is then a triangle (a
repeated corner) or of zero area, which :func:`svgfacets.facets.tessellate`
drops. :func:`cells` gives the complete cells as faces on the grids'
vertices, and :func:`pieces` keeps the planar convex ones and cuts the
others (most cells of a curved surface are not planar) into two triangles.
"""

from __future__ import annotations

import numpy as np

from .meshtools import coincident, in_own_units, planar_convex


def border_mask(m: int, n: int) -> np.ndarray:
    """``(m, n) bool``: the first and last rows and columns."""
    mask = np.zeros((m, n), bool)
    mask[[0, -1], :] = True
    mask[:, [0, -1]] = True
    return mask


def weld(points: np.ndarray, tolerance: float) -> np.ndarray:
    """The grids with coinciding border vertices made identical.

    Parameters
    ----------
    points : (p, m, n, 3) float
        Vertex grids; NaN marks a missing vertex (never welded).
    tolerance : float
        Border vertices within it of each other (along every axis, chains
        included: :func:`svgfacets.meshtools.coincident`) take the
        coordinates of the first of them in C order.

    Returns
    -------
    (p, m, n, 3) float
        A new array; interior vertices are unchanged.
    """
    points = np.array(points, dtype=np.float64)
    mask = border_mask(*points.shape[1:3])
    border = points[:, mask].reshape(-1, 3)
    finite = np.flatnonzero(np.all(np.isfinite(border), axis=1))
    if len(finite) and tolerance > 0:
        label = coincident(border[finite], tolerance)
        border[finite] = border[finite][label]
        points[:, mask] = border.reshape(len(points), -1, 3)
    return points


def quads(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Every cell of the grids as a quad, and which cells are complete.

    Parameters
    ----------
    points : (p, m, n, 3) float

    Returns
    -------
    corners : (p * (m - 1) * (n - 1), 4, 3) float
        Cell ``[g, i, j]`` at ``(g * (m - 1) + i) * (n - 1) + j``, corners
        ``P(i, j), P(i + 1, j), P(i + 1, j + 1), P(i, j + 1)``.
    complete : (p * (m - 1) * (n - 1),) bool
        The cells whose four corners are all numbers.
    """
    p, m, n, _ = points.shape
    corners = np.empty((p, m - 1, n - 1, 4, 3))
    corners[..., 0, :], corners[..., 1, :] = points[:, :-1, :-1], points[:, 1:, :-1]
    corners[..., 2, :], corners[..., 3, :] = points[:, 1:, 1:], points[:, :-1, 1:]
    corners = corners.reshape(-1, 4, 3)
    return corners, np.all(np.isfinite(corners), axis=(1, 2))


def cells(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The complete cells of the grids as faces on their vertices.

    Returns ``vertices (p * m * n, 3)`` (the grids' points in C order) and
    ``faces (c, 4) int``, the corners of each complete cell in the order of
    :func:`quads`, cells in that order too.
    """
    p, m, n, _ = points.shape
    number = np.arange(p * m * n).reshape(p, m, n)
    faces = np.stack([number[:, :-1, :-1], number[:, 1:, :-1], number[:, 1:, 1:], number[:, :-1, 1:]],
                     axis=-1).reshape(-1, 4)
    _, complete = quads(points)
    return points.reshape(-1, 3), faces[complete]


def pieces(vertices: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, int]:
    """Facets of cells: ``(P, 4)`` vertex indices (a triangle repeats its last), and how many cells were cut.

    Parameters
    ----------
    vertices : (V, 3) float
    faces : (c, 4) int
        Cells, corners in order; coinciding corners (a welded pole) allowed.

    A cell of 4 distinct corners that is planar and convex
    (:func:`svgfacets.meshtools.planar_convex`, the rule for a mesh's
    faces) stays whole; any other is cut into two triangles along the
    diagonal whose triangles' normals agree best (for a planar cell that is
    not convex, the diagonal inside it). A cell with 3 distinct corners is
    a triangle, the first of the coinciding corners kept; with fewer, it
    is left out. Cells keep their order, a cut cell's two triangles in a row.
    """
    corners = vertices[faces]
    same = np.all(corners[:, :, None] == corners[:, None, :], axis=-1)
    first = np.stack([~same[:, i, :i].any(axis=1) for i in range(4)], axis=1)
    distinct = first.sum(axis=1)
    whole = distinct == 4
    whole[whole] = planar_convex(corners[whole])
    cut = (distinct == 4) & ~whole
    triangle = distinct == 3
    # A triangle: its distinct corners in order, the last repeated.
    order = np.argsort(~first, axis=1, kind="stable")
    kept = np.take_along_axis(faces, order, axis=1)[:, [0, 1, 2, 2]]
    # Two triangles along 0-2 or along 1-3: the one whose halves bend least (in units of the cell's
    # coordinates: products of two differences neither underflow nor overflow).
    c = in_own_units(corners[cut], (1, 2))
    a = np.cross(c[:, 1] - c[:, 0], c[:, 2] - c[:, 0]), np.cross(c[:, 2] - c[:, 0], c[:, 3] - c[:, 0])
    b = np.cross(c[:, 1] - c[:, 0], c[:, 3] - c[:, 0]), np.cross(c[:, 2] - c[:, 1], c[:, 3] - c[:, 1])
    agree_a = np.einsum("ij,ij->i", *a) / np.maximum(np.linalg.norm(a[0], axis=1) * np.linalg.norm(a[1], axis=1), 1e-300)
    agree_b = np.einsum("ij,ij->i", *b) / np.maximum(np.linalg.norm(b[0], axis=1) * np.linalg.norm(b[1], axis=1), 1e-300)
    f = faces[cut]
    along_a = np.stack([f[:, [0, 1, 2, 2]], f[:, [0, 2, 3, 3]]], axis=1)
    along_b = np.stack([f[:, [0, 1, 3, 3]], f[:, [1, 2, 3, 3]]], axis=1)
    halves = np.where((agree_a >= agree_b)[:, None, None], along_a, along_b)
    # Every cell's pieces at its place: 1 for a whole cell or a triangle, 2 for a cut one, 0 if it collapsed.
    count = np.where(cut, 2, np.where(whole | triangle, 1, 0))
    out = np.empty((int(count.sum()), 4), np.int64)
    start = np.cumsum(count) - count
    out[start[whole]] = faces[whole]
    out[start[triangle]] = kept[triangle]
    out[start[cut]] = halves[:, 0]
    out[start[cut] + 1] = halves[:, 1]
    return out, int(cut.sum())


def complete_cells(points: np.ndarray) -> int:
    """How many cells of ``points (p, m, n, 3)`` have four corners that are numbers."""
    present = np.all(np.isfinite(points), axis=-1)
    return int(np.count_nonzero(present[:, :-1, :-1] & present[:, 1:, :-1] & present[:, 1:, 1:] & present[:, :-1, 1:]))


def bernstein(t: np.ndarray) -> np.ndarray:
    """The cubic Bernstein polynomials at ``t (k,)``: ``(k, 4)``, rows summing to 1.

    ``B0 = (1 - t)^3, B1 = 3 t (1 - t)^2, B2 = 3 t^2 (1 - t), B3 = t^3``.
    """
    t = np.asarray(t, dtype=np.float64)[:, None]
    s = 1.0 - t
    return np.hstack([s ** 3, 3 * t * s * s, 3 * t * t * s, t ** 3])


def bezier_points(control: np.ndarray, resolution: tuple[int, int]) -> np.ndarray:
    """Bicubic patches evaluated on a grid, with whole-array Bernstein matrices.

    Parameters
    ----------
    control : (p, 4, 4, 3) float
        Control points ``P[i][j]``; the surface is
        ``S(u, v) = sum_ij B_i(u) B_j(v) P[i][j]`` for ``u, v`` in [0, 1].
    resolution : (nu, nv)
        Cells per patch along ``u`` and ``v``.

    Returns
    -------
    (p, nu + 1, nv + 1, 3) float
        ``S`` at ``u = a / nu``, ``v = b / nv``; the corners of each grid
        are its corner control points.
    """
    nu, nv = resolution
    along_u = bernstein(np.linspace(0.0, 1.0, nu + 1))
    along_v = bernstein(np.linspace(0.0, 1.0, nv + 1))
    return np.einsum("ai,pijd,bj->pabd", along_u, np.asarray(control, dtype=np.float64), along_v, optimize=True)
