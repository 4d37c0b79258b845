"""Data values for colour by value: read from a file or taken from Python, checked, one per facet.

Files are read with numpy only: ``.npy`` with ``allow_pickle=False`` (so a
file never runs code), ``.csv`` as comma-separated numbers (``#`` starts a
comment line). Nothing else is accepted.
"""

from __future__ import annotations

import os

import numpy as np

from . import datafile
from .validate import MAX_MAGNITUDE, SceneError, masks_as_holes

def read_values(path, key: str = "values", holes: bool = False) -> np.ndarray:
    """The numbers of a ``.npy`` or ``.csv`` file, checked as :func:`as_values` checks a list (1D or 2D)."""
    return as_values(datafile.read_array(path, key, dims=(1, 2)), key, str(path), holes)


def as_values(data, key: str = "values", source: str | None = None, holes: bool = False) -> np.ndarray:
    """``data`` (a list, nested lists or an array) checked: finite numbers, a 1D or 2D grid.

    With ``holes``, NaN is accepted too (a surface's missing vertex; the
    shape refuses it where it draws), but not infinities.

    Returns a read-only float64 array.
    """
    where = f"{source}: " if source else ""
    if isinstance(data, (str, os.PathLike)):
        return read_values(data, key, holes)
    data = masks_as_holes(data)
    if isinstance(data, np.ndarray) and data.dtype.kind not in "biuf":
        raise SceneError(key, f"{where}must hold numbers, got an array of {data.dtype}")
    try:
        array = np.array(data, dtype=np.float64)
    except (TypeError, ValueError):
        raise SceneError(key, f"{where}must be a list of numbers (or rows of numbers of one length)") from None
    if isinstance(data, (list, tuple)) and _has_bool(data):
        raise SceneError(key, f"{where}must be numbers, not true or false")
    if array.ndim not in (1, 2) or array.size == 0:
        raise SceneError(key, f"{where}must be a non-empty list of numbers, or rows of them, "
                              f"got an array of shape {array.shape}")
    bad = np.isinf(array) if holes else ~np.isfinite(array)
    if bad.any():
        at = int(np.flatnonzero(bad.ravel())[0])
        raise SceneError(key, f"{where}must be finite numbers, got {array.ravel()[at]} at item {at}")
    if np.nanmax(np.abs(array), initial=0.0) > MAX_MAGNITUDE:
        raise SceneError(key, f"{where}must lie between -{MAX_MAGNITUDE:g} and {MAX_MAGNITUDE:g}")
    array.setflags(write=False)
    return array


def _has_bool(items) -> bool:
    return any(isinstance(v, bool) or (isinstance(v, (list, tuple)) and any(isinstance(w, bool) for w in v))
               for v in items)


def facet_means(values: np.ndarray, vertices: np.ndarray) -> np.ndarray:
    """``(n,)``: the mean of ``values`` over each facet's distinct vertices.

    ``vertices (n, k) int`` lists each facet's vertex indices; a triangle
    repeats one (``[a, b, c, c]``), which counts once.
    """
    vertices = np.asarray(vertices, dtype=np.int64)
    first = np.ones(vertices.shape, dtype=bool)
    for j in range(1, vertices.shape[1]):
        first[:, j] = np.all(vertices[:, :j] != vertices[:, j:j + 1], axis=1)
    taken = np.where(first, values[vertices], 0.0)
    return taken.sum(axis=1) / first.sum(axis=1)


def corner_means(corners: np.ndarray, axis: int) -> np.ndarray:
    """``(n,)``: the mean coordinate ``axis`` (0, 1, 2 for x, y, z) of each facet's distinct corners.

    ``corners (n, k, 3)``; a corner equal to an earlier one of its facet (a
    triangle's repeated last corner) counts once.
    """
    corners = np.asarray(corners, dtype=np.float64)
    first = np.ones(corners.shape[:2], dtype=bool)
    for j in range(1, corners.shape[1]):
        first[:, j] = ~np.any(np.all(corners[:, :j] == corners[:, j:j + 1], axis=2), axis=1)
    taken = np.where(first, corners[..., axis], 0.0)
    return taken.sum(axis=1) / first.sum(axis=1)
