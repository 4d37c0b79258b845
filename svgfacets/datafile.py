"""Grids of numbers from files: ``.npy`` (numpy's format) and ``.csv``, read with numpy only.

``.npy`` files are read with ``numpy.load(allow_pickle=False)``: a file
holding Python objects (which only pickle could rebuild, and unpickling can
run code) is refused, never unpickled. ``.csv`` files are read with
``numpy.loadtxt``: numbers separated by commas, one row a line, ``nan`` for
a missing value, lines starting with ``#`` ignored. Every problem is one
:class:`~svgfacets.validate.SceneError` line naming the key.
"""

from __future__ import annotations

import math
import os
import re
import warnings
from pathlib import Path

import numpy as np

from .validate import SceneError, facet_budget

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
    ``shown`` (default: the path) and never quote its contents (a cell is
    named by its row and column). The sizes are checked before memory is
    taken: a ``.npy`` header's shape and a file's bytes against
    :func:`number_budget`. A one-row or one-column ``.csv`` is 1D where
    ``dims`` allows it.
    """
    name = shown or str(path)
    path = Path(path)
    suffix = Path(name).suffix.lower()
    if suffix not in SUFFIXES:
        raise SceneError(key, f"must be a .npy or .csv file, got {name!r}")
    if not path.exists():
        raise SceneError(key, f"{name} does not exist")
    if not path.is_file():
        raise SceneError(key, f"{name} cannot be read (not a regular file)")
    budget = number_budget()
    try:
        size = path.stat().st_size
        if suffix == ".npy":
            with open(path, "rb") as handle:
                _check_npy_header(handle, name, key, budget)
            array = np.load(path, allow_pickle=False)
        else:
            if size > CSV_BYTES_PER_NUMBER * budget:
                raise SceneError(key, f"{name} has {size:,} bytes, over the {CSV_BYTES_PER_NUMBER * budget:,} "
                                      f"read for the budget of {budget:,} numbers {BUDGET_HINT}")
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", UserWarning)      # "input contained no data": refused below
                array = np.loadtxt(path, delimiter=",", dtype=np.float64, ndmin=2, comments="#")
    except SceneError:
        raise
    except OSError as error:
        raise SceneError(key, f"{name} cannot be read ({error.strerror or 'a read error'})") from None
    except UnicodeDecodeError:
        raise SceneError(key, f"{name} is not a csv text file (not UTF-8 text)") from None
    except (ValueError, EOFError) as error:
        raise SceneError(key, f"{name}: {_reason(str(error), suffix)}") from None
    if not isinstance(array, np.ndarray):
        raise SceneError(key, f"{name} holds {type(array).__name__}, not one array")
    if array.dtype.kind not in "iuf":
        raise SceneError(key, f"{name} holds {array.dtype} values; they must be numbers (integers or floats)")
    if array.size > budget:
        raise SceneError(key, f"{name} holds {array.size:,} numbers, over the budget of {budget:,} {BUDGET_HINT}")
    if array.ndim == 2 and 1 in dims and 1 in array.shape and suffix == ".csv":
        array = array.ravel()
    if array.ndim not in dims:
        wanted = " or ".join(f"{d}D" for d in dims) + (" (rows x columns)" if 2 in dims else "")
        raise SceneError(key, f"{name} holds a {array.ndim}D array of shape {array.shape}; it must be {wanted}")
    if array.size == 0:
        raise SceneError(key, f"{name} holds no numbers")
    return array.astype(np.float64)


#: The bytes of ``.csv`` read per number of the budget (a number, its comma and room for comments).
CSV_BYTES_PER_NUMBER = 64
BUDGET_HINT = "(the facet budget; raise it with the environment variable SVGFACETS_MAX_FACETS)"


def number_budget() -> int:
    """The most numbers a data file may hold: the facet budget (``SVGFACETS_MAX_FACETS``),
    since a grid of that many heights already makes that many facets."""
    return facet_budget()


def _check_npy_header(handle, name: str, key: str, budget: int) -> None:
    """Refuse a ``.npy`` file by its header alone: a shape over ``budget`` numbers, a dtype that is
    not numbers, or data shorter than the header announces; nothing is allocated before."""
    try:
        version = np.lib.format.read_magic(handle)
        reader = {(1, 0): np.lib.format.read_array_header_1_0, (2, 0): np.lib.format.read_array_header_2_0}
        if version not in reader:
            raise SceneError(key, f"{name}: a .npy file of format version {version[0]}.{version[1]}; "
                                  "versions 1.0 and 2.0 are read")
        shape, _, dtype = reader[version](handle)
    except SceneError:
        raise
    except Exception:        # numpy quotes the header it could not parse: say only what was expected
        raise SceneError(key, f"{name}: not a .npy file numpy can read (no valid .npy header; "
                              "a pickle is never read)") from None
    count = math.prod(shape)
    if count > budget:
        raise SceneError(key, f"{name}: its header announces {count:,} numbers (shape {tuple(shape)}), "
                              f"over the budget of {budget:,} {BUDGET_HINT}")
    if dtype.hasobject:
        raise SceneError(key, f"{name}: holds Python objects, which are not read (they would need pickle)")
    if dtype.kind not in "biuf":
        raise SceneError(key, f"{name} holds {dtype} values; they must be numbers (integers or floats)")
    remaining = os.fstat(handle.fileno()).st_size - handle.tell()
    if remaining < count * dtype.itemsize:
        raise SceneError(key, f"{name}: truncated: its header announces {count * dtype.itemsize:,} bytes "
                              f"of data, the file holds {remaining:,}")


#: A csv cell numpy could not read: only its row and column are kept (the text is never shown).
_BAD_CELL = re.compile(r"could not convert string .* at row (\d+), column (\d+)", re.DOTALL)
#: numpy's messages for ragged csv rows, which quote no data.
_RAGGED = re.compile(r"the number of columns changed from \d+ to \d+ at row \d+")


def _reason(message: str, suffix: str) -> str:
    """What was wrong, without the file's text: numpy's message when it quotes
    nothing from the file, csv rows counted from 1 as its columns are."""
    if suffix == ".npy":
        if "Object arrays" in message:
            return "holds Python objects, which are not read (they would need pickle)"
        return "not a .npy file numpy can read (a bad header or truncated data; a pickle is never read)"
    cell = _BAD_CELL.search(message)
    if cell:                         # numpy counts these rows from 0, ragged rows from 1
        return (f"a bad cell at row {int(cell.group(1)) + 1}, column {cell.group(2)}: "
                "expected a number (or nan)")
    ragged = _RAGGED.search(message)
    if ragged:
        return ragged.group(0)
    return "not a csv file of numbers (numbers separated by commas, one row a line)"
