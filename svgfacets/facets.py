"""Facets: corners plus parallel per-facet arrays, never one object per facet."""

from __future__ import annotations

from dataclasses import dataclass, fields, replace

import numpy as np

from .geometry import RELATIVE_TOLERANCE, unit_normals
from .validate import SceneError


@dataclass(frozen=True)
class Facets:
    """A batch of planar facets and what each one carries.

    Attributes
    ----------
    corners : (n, k, 3) float64
        Counter-clockwise seen from outside; a triangle repeats a corner.
    shape : (n,) int64
        Index of the shape each facet came from (into ``Scene.shapes``).
    normal : (n, 3) float64
        Unit normals; for a two-sided facet, turned towards the eye once
        the frame is prepared (:func:`svgfacets.frame.prepare`). A frame's
        ``facets`` are in view space, corners and normals
        (:mod:`svgfacets.projection`); its ``world`` keeps the world's.
    index : (n,) int64
        Ramp index (0..255) from the lighting; 0 until shaded.
    two_sided : (n,) bool
        Facets of open shapes, seen (and shaded) from either side.
    palette : (n,) int64
        The row of the frame's colour tables the facet's colour is read from
        (with ``index``): its shape's until the frame is prepared, then its
        shape's, or its colormap's, or its value's lit shades
        (:func:`svgfacets.coloring.color`).
    value : (n,) float64
        The facet's value for colour by value; NaN for shapes coloured by
        their ramp.

    Every array is sliced together by :meth:`take` and joined by
    :meth:`concat`, so nothing drifts out of step.
    """

    corners: np.ndarray
    shape: np.ndarray
    normal: np.ndarray
    index: np.ndarray
    two_sided: np.ndarray
    palette: np.ndarray
    value: np.ndarray

    def __len__(self) -> int:
        return len(self.corners)

    def take(self, index) -> "Facets":
        """The facets selected by a mask or an index array, in that order."""
        return Facets(*(getattr(self, f.name)[index] for f in fields(self)))

    def replace(self, **changes) -> "Facets":
        return replace(self, **changes)

    @staticmethod
    def concat(parts) -> "Facets":
        parts = list(parts)
        if not parts:
            return empty()
        if len(parts) == 1:
            return parts[0]
        return Facets(*(np.concatenate([getattr(p, f.name) for p in parts]) for f in fields(Facets)))


def empty(corners: int = 4) -> Facets:
    return Facets(np.zeros((0, corners, 3)), np.zeros(0, np.int64), np.zeros((0, 3)),
                  np.zeros(0, np.int64), np.zeros(0, bool), np.zeros(0, np.int64), np.zeros(0))


def tessellate(shapes, size: float, scale_exponent: int = 0) -> tuple[Facets, int]:
    """All shapes' facets in one batch, less those of zero area (no normal).

    ``size`` is the scene's size: a facet of area below
    ``(RELATIVE_TOLERANCE * size) ** 2`` counts as zero. Returns the facets
    (normals as made, ramp index 0) and how many were dropped. The values of
    colour by x, y or z are the coordinates times ``2 ** scale_exponent``:
    the scene's own numbers, when the shapes are those of a normalised
    scene (:func:`svgfacets.units.normalised`).
    """
    corners, owners, values = [], [], []
    for number, shape in enumerate(shapes):
        try:
            made = np.asarray(shape.corners(), dtype=np.float64)
            value = shape.facet_values(made)
            if value is not None and scale_exponent and shape.color_by in ("x", "y", "z"):
                value = np.ldexp(value, scale_exponent)
        except SceneError as error:           # e.g. an expression that gives NaN
            raise error.within(f"shape[{number}]") from None
        corners.append(made)
        owners.append(np.full(len(made), number, dtype=np.int64))
        values.append(np.full(len(made), np.nan) if value is None else value)
    if not corners:
        return empty(), 0
    corners = np.concatenate(corners) if len(corners) > 1 else corners[0]
    owner = np.concatenate(owners)
    normals, areas = unit_normals(corners)
    closed = np.array([s.closed for s in shapes], dtype=bool)
    keep = areas > (RELATIVE_TOLERANCE * size) ** 2
    facets = Facets(corners, owner, normals, np.zeros(len(corners), np.int64), ~closed[owner], owner,
                    np.concatenate(values))
    dropped = int((~keep).sum())
    return (facets if dropped == 0 else facets.take(keep)), dropped
