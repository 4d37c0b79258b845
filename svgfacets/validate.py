"""Checks shared by the Python API and the scene-file loader.

Every check raises :class:`SceneError` naming the key and what is allowed, in
one line. The loader adds the file name and the key's full path
(``shape[0].radius``); the API reports the bare key.
"""

from __future__ import annotations

import difflib
import math
import os
import re
import typing
from dataclasses import dataclass
from functools import cache

import numpy as np

#: The largest number of facets a scene may ask for before anything is
#: allocated. About 2,000,000 facets keeps a render well within 2 GB (each
#: facet costs a few hundred bytes through the pipeline). Raise it with the
#: ``SVGFACETS_MAX_FACETS`` environment variable.
DEFAULT_FACET_BUDGET = 2_000_000


@dataclass(frozen=True)
class Meaning:
    """What a field's value is, for people and editors: ``Annotated[str,
    Meaning("a CSS colour")]``. The scene file's JSON Schema
    (:mod:`svgfacets.schema`) shows it as the key's description."""

    text: str


@dataclass(frozen=True)
class Bounds:
    """The range of a number field, or of each number of a list field:
    ``Annotated[int, Bounds(1, 100_000)]``, ``Annotated[tuple[int, int], Bounds(3)]``.

    :func:`checked` reads it to check the field, and the scene file's JSON
    Schema (:mod:`svgfacets.schema`) writes it as ``minimum`` and ``maximum``.
    ``low_open`` excludes ``low`` (``> 0`` rather than ``>= 0``), ``high_open``
    excludes ``high``.
    """

    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False


@dataclass(frozen=True)
class Unit:
    """A number field in scene units: ``Annotated[float, Bounds(0), LENGTH]``.

    ``power`` is 1 for coordinates and lengths, -1 for quantities per scene
    unit (a camera's ``zoom``, px per unit). Such a number is checked
    within :data:`MAX_COORDINATE` rather than :data:`MAX_MAGNITUDE` (a scene
    may have any scale), and :func:`svgfacets.units.normalised` multiplies it
    by ``2 ** (-power * k)`` when it brings the scene's scale near 1.
    """

    power: int = 1


LENGTH = Unit(1)
PER_LENGTH = Unit(-1)


def field_type(cls, name: str):
    """``(type, bounds, optional)`` of field ``name`` of the dataclass ``cls``,
    from its annotation: ``Annotated[int, Bounds(1)] | None`` gives ``(int, Bounds(1), True)``."""
    return _field_types(cls)[name]


@cache
def _field_types(cls) -> dict:
    found = {}
    for name, hint in typing.get_type_hints(cls, include_extras=True).items():
        args = typing.get_args(hint)
        optional = type(None) in args and typing.get_origin(hint) is not typing.Annotated
        if optional:
            rest = [a for a in args if a is not type(None)]
            hint = rest[0] if len(rest) == 1 else typing.Union[tuple(rest)]
        hint, bounds = _unwrap(hint)
        found[name] = (hint, bounds, optional)
    return found


def field_unit(cls, name: str) -> Unit | None:
    """The :class:`Unit` of field ``name`` of the dataclass ``cls`` (``None``: not in scene units)."""
    return _field_units(cls).get(name)


@cache
def _field_units(cls) -> dict:
    found = {}
    for name, hint in typing.get_type_hints(cls, include_extras=True).items():
        for part in (hint, *typing.get_args(hint)):
            if typing.get_origin(part) is typing.Annotated:
                unit = next((m for m in part.__metadata__ if isinstance(m, Unit)), None)
                if unit is not None:
                    found[name] = unit
                    break
    return found


def checked(obj, name: str):
    """Field ``name`` of the dataclass instance ``obj``, checked as its annotation says:
    a number (an integer for ``int``) within its :class:`Bounds`, or a list of
    as many such numbers as its ``tuple[...]`` has; ``None`` stays ``None`` for
    an optional field. A field in scene units (:class:`Unit`) may reach
    :data:`MAX_COORDINATE`, any other :data:`MAX_MAGNITUDE`. The error names
    the bare key, as :func:`number` does."""
    hint, bounds, optional = field_type(type(obj), name)
    value = getattr(obj, name)
    if value is None and optional:
        return None
    magnitude = MAX_COORDINATE if field_unit(type(obj), name) is not None else MAX_MAGNITUDE
    if hint in (int, float):
        return number(value, name, integer=hint is int, magnitude=magnitude, **_limits(bounds))
    items = typing.get_args(hint)
    if typing.get_origin(hint) is tuple and items and Ellipsis not in items:
        if len(set(items)) == 1 and items[0] in (int, float):      # one bound for every item
            return vector(value, name, len(items), integer=items[0] is int, magnitude=magnitude, **_limits(bounds))
        parts = [_unwrap(item) for item in items]                   # a bound per item
        if all(kind in (int, float) for kind, _ in parts):
            values = _sequence(value, name, len(parts))
            return tuple(number(v, f"{name}[{i}]", integer=kind is int, magnitude=magnitude, **_limits(limit))
                         for i, (v, (kind, limit)) in enumerate(zip(values, parts)))
    raise TypeError(f"{type(obj).__name__}.{name}: checked() needs a number or a fixed list of numbers, "
                    f"annotated {hint}")


def _unwrap(hint):
    """``(type, Bounds or None)`` of ``Annotated[type, Bounds(...)]`` or a bare type."""
    if typing.get_origin(hint) is typing.Annotated:
        return typing.get_args(hint)[0], next((m for m in hint.__metadata__ if isinstance(m, Bounds)), None)
    return hint, None


def _limits(bounds: Bounds | None) -> dict:
    if bounds is None:
        return {}
    return {"low": bounds.low, "high": bounds.high, "low_open": bounds.low_open, "high_open": bounds.high_open}


#: A list of 2 or 3 numbers (points, ranges, directions) in field annotations.
Vec2 = tuple[float, float]
Vec3 = tuple[float, float, float]

#: The largest magnitude of a number in a scene that is not in scene units
#: (px, colour values, parameters, light directions): beyond it, the picture
#: loses its precision.
MAX_MAGNITUDE = 1e12

#: The largest magnitude of a number in scene units (coordinates, lengths, a
#: camera's zoom, distance and target; :class:`Unit`). The renderer brings
#: a scene's scale near 1 by a power of two (:mod:`svgfacets.units`), so
#: any scale draws alike; this keeps what is computed before that (sums,
#: rotations, formulas) a factor 1e18 below the largest float (1.8e308),
#: as :data:`svgfacets.units.SMALLEST_SCALE` keeps a scene's details 1e16
#: above the floats that lose digits (2.2e-308).
MAX_COORDINATE = 1e290


class SceneError(ValueError):
    """A scene that cannot be rendered: names the key and what is allowed."""

    def __init__(self, key: str, message: str, file: str | None = None):
        self.key, self.message, self.file = key, message, file
        super().__init__(str(self))

    def __str__(self) -> str:
        where = f"{self.file}: " if self.file else ""
        return f"{where}{self.key}: {self.message}"

    def within(self, prefix: str | None = None, file: str | None = None) -> "SceneError":
        """The same error with the key nested under ``prefix`` and a file name."""
        key = f"{prefix}.{self.key}" if prefix else self.key
        return SceneError(key, self.message, file or self.file)


def facet_budget() -> int:
    """The facet budget in force: ``SVGFACETS_MAX_FACETS`` or the default."""
    value = environment_budget("SVGFACETS_MAX_FACETS")
    return DEFAULT_FACET_BUDGET if value is None else value


def environment_budget(name: str, low: int | None = None) -> int | None:
    """The integer in the environment variable ``name`` (at least ``low``), or ``None`` when unset.

    A bad value raises a :class:`BudgetError` naming the variable.
    """
    value = os.environ.get(name)
    if value is None:
        return None
    try:
        number = int(value)
    except ValueError:
        raise BudgetError(f"the environment variable {name} must be an integer, got {value!r}", key=name) from None
    if low is not None and number < low:
        raise BudgetError(f"the environment variable {name} must be an integer >= {low}, got {value!r}", key=name)
    return number


class BudgetError(SceneError):
    """A bad budget variable (``SVGFACETS_MAX_FACETS``, ``SVGFACETS_MAX_PAIRS``):
    not a key of the scene, so no key path."""

    def __init__(self, message: str, file: str | None = None, key: str = "SVGFACETS_MAX_FACETS"):
        super().__init__(key, message, file)

    def __str__(self) -> str:
        return self.message

    def within(self, prefix=None, file=None) -> "SceneError":
        return self


def check_budget(key: str, count: int) -> None:
    budget = facet_budget()
    if count > budget:
        raise SceneError(
            key,
            f"asks for {count:,} facets, over the facet budget of {budget:,} "
            "(raise it with the environment variable SVGFACETS_MAX_FACETS)",
        )


def number(value, key: str, *, low=None, high=None, low_open=False, high_open=False, integer=False,
           magnitude: float = MAX_MAGNITUDE) -> float:
    """A finite number (bool refused) within [low, high]; ``low_open`` excludes low, ``high_open`` high.

    Its magnitude may reach ``magnitude``: :data:`MAX_MAGNITUDE`, or
    :data:`MAX_COORDINATE` for a number in scene units."""
    kind = "an integer" if integer else "a number"
    value = _plain_number(value)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise SceneError(key, f"must be {kind}, got {_show(value)}")
    if integer and isinstance(value, float):
        if not value.is_integer():
            raise SceneError(key, f"must be {kind}, got {_show(value)}")
        value = int(value)
    if not math.isfinite(value):
        raise SceneError(key, f"must be a finite number, got {value}")
    if abs(value) > magnitude:
        raise SceneError(key, f"must lie between -{magnitude:g} and {magnitude:g} "
                              f"(beyond, the picture loses its precision), got {value:g}")
    if low is not None and (value < low or (low_open and value == low)):
        bound = f"> {low}" if low_open else f">= {low}"
        raise SceneError(key, f"must be {bound}, got {value}")
    if high is not None and (value > high or (high_open and value == high)):
        bound = f"< {high}" if high_open else f"<= {high}"
        raise SceneError(key, f"must be {bound}, got {value}")
    return int(value) if integer else float(value)


def _plain_number(value):
    """numpy's numbers (``np.float32(2)``, ``np.int64(20)``, a 0-d array of numbers) as Python's,
    so that values straight from numpy are taken as the same numbers written by hand;
    numpy's booleans stay booleans (refused as numbers, as ``true`` is)."""
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value[()]
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    return value


def vector(value, key: str, length: int, **limits) -> tuple:
    """A list of exactly ``length`` numbers."""
    return tuple(number(v, f"{key}[{i}]", **limits) for i, v in enumerate(_sequence(value, key, length)))


def _sequence(value, key: str, length: int) -> list:
    """``value`` as a list, if it is a list of exactly ``length`` items."""
    if isinstance(value, dict):
        raise SceneError(key, f"must be a list of {length} numbers, got a table")
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__"):
        raise SceneError(key, f"must be a list of {length} numbers, got {_show(value)}")
    values = list(value)
    if len(values) != length:
        raise SceneError(key, f"must be a list of {length} numbers, got {len(values)} items")
    return values


def boolean(value, key: str) -> bool:
    """``value`` if it is ``true`` or ``false`` (not 0, 1 or a string)."""
    if not isinstance(value, bool):
        raise SceneError(key, f"must be true or false, got {value!r}")
    return value


def choice(value, key: str, allowed) -> str:
    if not isinstance(value, str) or value not in allowed:
        options = ", ".join(repr(a) for a in allowed)
        raise SceneError(key, f"must be one of {options}, got {_show(value)}")
    return value


#: Characters XML 1.0 cannot hold (C0 controls but tab and newlines,
#: surrogates, U+FFFE and U+FFFF).
_NOT_XML = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\ud800-\udfff\ufffe\uffff]")


def text(value, key: str) -> str:
    """A string that XML can hold (it ends up in the SVG, escaped)."""
    if not isinstance(value, str):
        raise SceneError(key, f"must be a string, got {_show(value)}")
    bad = _NOT_XML.search(value)
    if bad:
        raise SceneError(key, f"contains the character {bad.group(0)!r} at {bad.start()}, which SVG cannot hold")
    return value


def unknown_keys(table: dict, allowed, prefix: str) -> None:
    """Refuse keys not in ``allowed``, suggesting the nearest valid name."""
    for name in table:
        if name not in allowed:
            near = difflib.get_close_matches(name, list(allowed), n=1)
            hint = f"; did you mean {near[0]!r}?" if near else ""
            valid = ", ".join(sorted(allowed))
            shown = name if name.isidentifier() else repr(name)      # no raw control characters
            key = f"{prefix}.{shown}" if prefix else shown
            raise SceneError(key, f"unknown key{hint} (valid: {valid})")


def _show(value) -> str:
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def masks_as_holes(value):
    """A numpy masked array with its masked entries as NaN, the hole a surface's
    z (and x, y) and ``values`` already take; any other value as it is."""
    if isinstance(value, np.ma.MaskedArray):
        if value.dtype.kind not in "biuf":
            return np.ma.getdata(value)          # not numbers: refused where it is read
        return np.ma.filled(value.astype(np.float64), np.nan)
    return value


def no_masks(value, key: str):
    """A numpy masked array's data when nothing is masked; a :class:`SceneError` at
    ``key`` when something is (coordinates where a hole means nothing: a mesh's
    vertices, a line's points, a 1D grid axis); any other value as it is."""
    if isinstance(value, np.ma.MaskedArray):
        if np.ma.is_masked(value):
            raise SceneError(key, "has masked values, which are holes only in a surface's z, its 2D x and y, "
                                  "and values; fill them (numpy.ma.filled) or leave those points out")
        return np.ma.getdata(value)
    return value
