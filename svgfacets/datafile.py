"""Grids of numbers from files: ``.npy`` (numpy's format) and ``.csv``, read with numpy only.

``.npy`` files are read with ``numpy.load(allow_pickle=False)``: a file
holding Python objects (which only pickle could rebuild, and unpickling can
run code) is refused, never unpickled. ``.csv`` files are read with
``numpy.loadtxt``: numbers separated by commas, one row a line, ``nan`` for
a missing value, lines starting with ``#`` ignored. Every problem is one
:class:`~svgfacets.validate.SceneError` line naming the key.
"""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import numpy as np

from .validate import SceneError

SUFFIXES = (".npy", ".csv")


def read_grid(path, key: str = "data", shown: str | None = None) -> np.ndarray:
    """A 2D ``float64`` array from a ``.npy`` or ``.csv`` file (:func:`read_array`)."""
    return read_array(path, key, shown, dims=(2,))


def read_array(path, key: str = "data", shown: str | None = None, dims: tuple = (2,)) -> np.ndarray:
    """A ``float64`` array of one of ``dims`` dimensions from a ``.npy`` or ``.csv`` file.

    Values are as stored (NaN and infinities included: the shape that
    uses them judges them). Raises :class:`SceneError` at ``key`` for a
    missing or unreadable file, another suffix, a file numpy cannot read
    without pickle, a bad csv cell or ragged rows, values that are not
    numbers, or an array of other dimensions; messages name the file as
    ``shown`` (default: the path). A one-row or one-column ``.csv`` is 1D
    where ``dims`` allows it.
    """
    path = Path(path)
    name = shown or str(path)
    suffix = path.suffix.lower()
    if suffix not in SUFFIXES:
        raise SceneError(key, f"must be a .npy or .csv file, got {name!r}")
    if not path.exists():
        raise SceneError(key, f"{name} does not exist")
    try:
        if suffix == ".npy":
            array = np.load(path, allow_pickle=False)
        else:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", UserWarning)      # "input contained no data": refused below
                array = np.loadtxt(path, delimiter=",", dtype=np.float64, ndmin=2, comments="#")
    except OSError as error:
        raise SceneError(key, f"{name} cannot be read ({error.strerror or error})") from None
    except UnicodeDecodeError:
        raise SceneError(key, f"{name} is not a csv text file (not UTF-8 text)") from None
    except ValueError as error:
        raise SceneError(key, f"{name}: {_reason(str(error), suffix)}") from None
    if not isinstance(array, np.ndarray):
        raise SceneError(key, f"{name} holds {type(array).__name__}, not one array")
    if array.dtype.kind not in "iuf":
        raise SceneError(key, f"{name} holds {array.dtype} values; they must be numbers (integers or floats)")
    if array.ndim == 2 and 1 in dims and 1 in array.shape and suffix == ".csv":
        array = array.ravel()
    if array.ndim not in dims:
        wanted = " or ".join(f"{d}D" for d in dims) + (" (rows x columns)" if 2 in dims else "")
        raise SceneError(key, f"{name} holds a {array.ndim}D array of shape {array.shape}; it must be {wanted}")
    if array.size == 0:
        raise SceneError(key, f"{name} holds no numbers")
    return array.astype(np.float64)


def _reason(message: str, suffix: str) -> str:
    """numpy's reason, its csv rows counted from 1 as its columns are."""
    if suffix == ".npy":
        if "Object arrays" in message:
            return "holds Python objects, which are not read (they would need pickle)"
        if "pickle" in message:          # no .npy header: numpy takes it for a pickle, which is never read
            return "not a .npy file (no .npy header; a pickle is never read)"
        return f"not a .npy file numpy can read ({message})"
    message = message.replace("; use `usecols` to select a subset and avoid this error", "").rstrip(".")
    if "could not convert" in message:        # numpy counts these rows from 0, ragged rows from 1
        message = re.sub(r"at row (\d+)", lambda m: f"at row {int(m.group(1)) + 1}", message)
        return f"a bad cell: {message}"
    return message
