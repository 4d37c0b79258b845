"""Facets: corners plus parallel per-facet arrays, never one object per facet."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Facets:
    """A batch of planar facets.

    Attributes
    ----------
    corners : (n, 4, 3) float64
        Counter-clockwise seen from outside; a triangle repeats a corner.
    shape : (n,) int64
        Index of the shape each facet came from (into ``Scene.shapes``).
    """

    corners: np.ndarray
    shape: np.ndarray

    def __len__(self) -> int:
        return len(self.corners)

    def take(self, index) -> "Facets":
        """The facets selected by a mask or an index array, in that order."""
        return Facets(self.corners[index], self.shape[index])

    @staticmethod
    def concat(parts) -> "Facets":
        parts = list(parts)
        if not parts:
            return Facets(np.zeros((0, 4, 3)), np.zeros(0, np.int64))
        if len(parts) == 1:
            return parts[0]
        return Facets(np.concatenate([p.corners for p in parts]),
                      np.concatenate([p.shape for p in parts]))


def tessellate(shapes) -> Facets:
    """All shapes' facets in one batch, tagged with their shape index."""
    from .validate import SceneError

    parts = []
    for index, shape in enumerate(shapes):
        try:
            corners = np.asarray(shape.corners(), dtype=np.float64)
        except SceneError as error:           # e.g. an expression that gives NaN
            raise error.within(f"shape[{index}]") from None
        parts.append(Facets(corners, np.full(len(corners), index, dtype=np.int64)))
    return Facets.concat(parts)
