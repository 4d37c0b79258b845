"""Lines, points, labels and axes: what a scene draws over its shapes.

These are descriptions, checked when made, like the shapes. The pipeline
(:mod:`svgfacets.strokes`) turns them into world segments and cuts those
exactly where a facet passes in front (:mod:`svgfacets.sightlines`).

>>> import svgfacets
>>> equator = svgfacets.curve(x="cos(t)", y="sin(t)", z="0", t=[0, 2 * 3.14159265], samples=90)
>>> equator.polyline().shape
(90, 3)
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Annotated, Literal

import numpy as np

from . import colors
from .expression import as_function, evaluate_finite
from .validate import (LENGTH, MAX_COORDINATE, Bounds, Meaning, SceneError, Vec2, Vec3, _show, boolean, checked,
                       choice, no_masks, number, text, vector)

#: What becomes of the parts of a line that a facet hides.
HIDDEN = ("omit", "dashed", "faint", "show")
ARROWS = ("none", "end", "both")
MARKERS = ("circle", "square", "cross")
ANCHORS = ("start", "middle", "end")
AXES_STYLES = ("arrows", "box")

#: The font families of text, first found wins: DejaVu Sans is what cairosvg
#: finds on Debian and most Linux machines, Liberation Sans and Arial have the
#: same metrics as Helvetica, and ``sans-serif`` is every renderer's own fallback.
FONT = "DejaVu Sans, Liberation Sans, Arial, Helvetica, sans-serif"

#: Opacity of the ``"faint"`` hidden style.
FAINT = 0.3

#: ``"auto"`` colours: white on a dark background, black on a light one.
AUTO = "auto"

Px = Annotated[float, Bounds(0, low_open=True)]
LineColor = Annotated[str, Meaning('a CSS colour, or "auto": white on a dark background, black on a light one')]
Formula = Annotated[str, Meaning("a formula of t: numbers, t, the params, pi, e, + - * / **, parentheses and "
                                 "exp sin cos tan sqrt log abs arctan2 hypot minimum maximum")]
Dash = Annotated[tuple[float, ...], Meaning("dash and gap lengths in px, e.g. [4, 2]")]
Snap = Annotated[float, Bounds(0), Meaning(
    "px: a line this close to a facet (in 3D) is drawn as lying on it, so that curves drawn on a "
    "surface do not flicker in and out of its facets")]


def _set(obj, name, value):
    object.__setattr__(obj, name, value)


def _color(value, key: str) -> str:
    if value == AUTO:
        return AUTO
    colors.parse_color(value, key)
    return value


def _dash(value, key: str):
    if value is None:
        return None
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) == 0:
        raise SceneError(key, f"must be a list of dash and gap lengths in px, e.g. [4, 2], got {value!r}")
    return tuple(number(v, f"{key}[{i}]", low=0, low_open=True, high=10_000) for i, v in enumerate(value))


def formula_ends(value, key: str, params: dict) -> tuple[float, float]:
    """``[start, end]``: numbers, or formulas of the params only such as ``"4*pi"`` (a curve's
    ``t``; a parametric surface's ``u`` and ``v``), read by the formulas' whitelist."""
    if isinstance(value, (str, bytes, dict)) or not hasattr(value, "__len__") or len(value) != 2:
        raise SceneError(key, f"must be [start, end]: two numbers or formulas such as \"2*pi\", got {_show(value)}")
    ends = []
    for i, item in enumerate(value):
        where = f"{key}[{i}]"
        if isinstance(item, str):
            item = float(evaluate_finite(as_function(item, (), params, where), where))
        ends.append(number(item, where))
    return ends[0], ends[1]


def _points(value, key: str) -> np.ndarray:
    """``(n, 3)`` finite points from a list of [x, y, z] or an array."""
    value = no_masks(value, key)
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise SceneError(key, "must be a list of [x, y, z] points of numbers") from None
    if array.ndim != 2 or array.shape[1] != 3 or len(array) == 0:
        raise SceneError(key, f"must be a list of [x, y, z] points, got an array of shape {list(array.shape)}")
    bad = ~np.isfinite(array) | (np.abs(array) > MAX_COORDINATE)
    if bad.any():
        i, j = map(int, np.argwhere(bad)[0])
        raise SceneError(f"{key}[{i}][{j}]", f"must be a finite number within +-{MAX_COORDINATE:g}, "
                                             f"got {array[i, j]!r}")
    return array


@dataclass(frozen=True)
class Stroke:
    """How a line is drawn: colour, width (px), dash, and its hidden parts' style."""

    color: LineColor = AUTO
    width: Px = 1.0
    dash: Dash | None = None
    hidden: Literal[HIDDEN] = "omit"
    snap: Snap = 0.25

    def _check_stroke(self):
        _set(self, "color", _color(self.color, "color"))
        _set(self, "width", number(self.width, "width", low=0, low_open=True, high=1000))
        _set(self, "dash", _dash(self.dash, "dash"))
        _set(self, "hidden", choice(self.hidden, "hidden", HIDDEN))
        _set(self, "snap", number(self.snap, "snap", low=0, high=1000))


@dataclass(frozen=True)
class Line(Stroke):
    """A polyline through ``points``, or a curve ``x(t), y(t), z(t)``.

    ``points``: ``[[x, y, z], ...]`` (at least one; one point draws
    nothing). Or ``x``, ``y``, ``z``: formulas of ``t`` and the names of
    ``params`` (whitelisted, never Python's eval; in Python also callables
    or arrays of ``samples`` values), sampled at ``samples`` evenly spaced
    values over ``t = [start, end]``. ``arrow``: heads at the end or both ends.
    """

    points: Annotated[tuple[Vec3, ...], Meaning("[[x, y, z], ...]: a polyline")] | None = None
    x: Formula | Callable | None = None
    y: Formula | Callable | None = None
    z: Formula | Callable | None = None
    t: tuple[float | Annotated[str, Meaning('a formula of the params, such as "4*pi"')],
             float | Annotated[str, Meaning('a formula of the params, such as "4*pi"')]] = (0.0, 1.0)
    samples: Annotated[int, Bounds(2, 1_000_000)] = 200
    params: dict[str, float] | None = None
    arrow: Literal[ARROWS] = "none"

    def __post_init__(self):
        self._check_stroke()
        _set(self, "arrow", choice(self.arrow, "arrow", ARROWS))
        formulas = [name for name in ("x", "y", "z") if getattr(self, name) is not None]
        if self.points is not None:
            if formulas:
                raise SceneError(formulas[0], "cannot be given with points (a line is points or a curve x, y, z of t)")
            array = _points(self.points, "points")
            _set(self, "points", tuple(map(tuple, array.tolist())))
            _set(self, "_curve", array)
            return
        if len(formulas) != 3:
            missing = [name for name in ("x", "y", "z") if getattr(self, name) is None]
            raise SceneError("points", f"is missing: give points, or the curve's x, y and z formulas of t "
                                       f"({', '.join(missing)} missing)")
        params = {name: number(v, f"params.{name}") for name, v in (self.params or {}).items()} \
            if isinstance(self.params or {}, dict) else None
        if params is None:
            raise SceneError("params", f"must be a table of name = number, got {self.params!r}")
        _set(self, "params", params)
        start, end = formula_ends(self.t, "t", params)
        if not end != start:
            raise SceneError("t", f"must be [start, end] with end != start, got [{start}, {end}]")
        _set(self, "t", (start, end))
        _set(self, "samples", checked(self, "samples"))
        _set(self, "_curve", self._sample())       # fails now, naming the key, if a formula does
        for name in ("x", "y", "z"):                # arrays kept as tuples: lines compare and hash
            if not isinstance(getattr(self, name), (str, Callable)):
                _set(self, name, tuple(np.asarray(getattr(self, name), dtype=float).tolist()))

    def _sample(self) -> np.ndarray:
        t = np.linspace(self.t[0], self.t[1], self.samples)
        columns = []
        for name in ("x", "y", "z"):
            spec = getattr(self, name)
            if not isinstance(spec, (str, Callable)):
                values = _column(spec, name, self.samples)
            else:
                function = as_function(spec, ("t",), self.params, name)
                values = np.broadcast_to(evaluate_finite(function, name, t=t), t.shape)
            columns.append(values)
        return _points(np.column_stack(columns), "points")

    def polyline(self) -> np.ndarray:
        """``(n, 3)`` world points, in order."""
        return self._curve

    KEY = "line"

    def magnitude(self) -> float:
        """The largest coordinate's magnitude (the scene's scale, :func:`svgfacets.units.scale_of`)."""
        return float(np.abs(self._curve).max())

    def _scaled_fields(self, k: int) -> dict:
        """Scaled by ``2 ** k`` (:func:`svgfacets.units.scaled`), a curve becomes its samples."""
        return {"points": np.ldexp(self._curve, k), "x": None, "y": None, "z": None}


def _column(values, key: str, samples: int) -> np.ndarray:
    array = np.asarray(values, dtype=np.float64) if not isinstance(values, (str, bytes)) else None
    if array is None or array.shape != (samples,):
        raise SceneError(key, f"must be a formula of t, a function, or {samples} numbers (samples)")
    return array


@dataclass(frozen=True)
class Text:
    """Text settings: size (px), colour, font families."""

    size: Px = 12.0
    color: LineColor = AUTO
    font: Annotated[str, Meaning("a CSS font-family list")] = FONT

    def _check_text(self):
        _set(self, "size", number(self.size, "size", low=0, low_open=True, high=10_000))
        _set(self, "color", _color(self.color, "color"))
        _set(self, "font", _font(self.font, "font"))


def _font(value, key: str) -> str:
    value = text(value, key)
    if not value.strip() or any(c in value for c in "<>&;{}"):
        raise SceneError(key, f"must be a CSS font-family list such as {FONT!r}, got {value!r}")
    return value


@dataclass(frozen=True)
class Label(Text):
    """Text anchored at a 3D point, moved by ``offset`` px (right, down).

    Hidden when a facet hides its anchor, unless ``always``. ``text`` is
    plain text, written escaped: nothing in it is ever run or formatted.
    """

    text: str = ""
    at: Annotated[Vec3, LENGTH] = (0.0, 0.0, 0.0)
    offset: Vec2 = (0.0, 0.0)
    anchor: Literal[ANCHORS] = "start"
    always: bool = False

    def __post_init__(self):
        self._check_text()
        _set(self, "text", text(self.text, "text"))
        _set(self, "at", checked(self, "at"))
        _set(self, "offset", checked(self, "offset"))
        _set(self, "anchor", choice(self.anchor, "anchor", ANCHORS))
        boolean(self.always, "always")

    KEY = "label"

    def magnitude(self) -> float:
        return max(map(abs, self.at))


@dataclass(frozen=True)
class Point:
    """A marker at ``at``: ``size`` px across, with an optional label beside it."""

    at: Annotated[Vec3, LENGTH] = (0.0, 0.0, 0.0)
    size: Px = 5.0
    color: LineColor = AUTO
    marker: Literal[MARKERS] = "circle"
    label: str | None = None
    hidden: Literal[HIDDEN] = "omit"

    def __post_init__(self):
        _set(self, "at", checked(self, "at"))
        _set(self, "size", number(self.size, "size", low=0, low_open=True, high=10_000))
        _set(self, "color", _color(self.color, "color"))
        _set(self, "marker", choice(self.marker, "marker", MARKERS))
        if self.label is not None:
            _set(self, "label", text(self.label, "label"))
        _set(self, "hidden", choice(self.hidden, "hidden", HIDDEN))

    KEY = "point"

    def magnitude(self) -> float:
        return max(map(abs, self.at))


@dataclass(frozen=True)
class Axes(Stroke):
    """Axes: three arrows from ``origin`` with their letters, or a box with ticks.

    ``style = "arrows"``: arrows along +x, +y, +z of ``length`` (default:
    0.75 of the scene's largest extent from the origin), lettered with
    ``labels``. ``style = "box"``: the 12 edges of the box ``range``
    (default: the shapes' bounding box), with about ``ticks`` nicely
    rounded ticks per axis (or explicit ``ticks = [[...], [...], [...]]``),
    their values, and the ``labels`` as axis titles, on the edges nearest
    the viewer. Lines follow the same occlusion rules as any other line.
    """

    style: Literal[AXES_STYLES] = "arrows"
    origin: Annotated[Vec3, LENGTH] = (0.0, 0.0, 0.0)
    length: Annotated[float, Bounds(0, low_open=True), LENGTH] | None = None
    range: Annotated[tuple[Vec2, Vec2, Vec2], LENGTH] | None = None
    ticks: Annotated[int, Bounds(0, 50)] | tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]] = 5
    labels: tuple[str, str, str] = ("x", "y", "z")
    size: Px = 12.0
    font: Annotated[str, Meaning("a CSS font-family list")] = FONT

    def __post_init__(self):
        self._check_stroke()
        _set(self, "style", choice(self.style, "style", AXES_STYLES))
        _set(self, "origin", checked(self, "origin"))
        if self.length is not None:
            _set(self, "length", number(self.length, "length", low=0, low_open=True, magnitude=MAX_COORDINATE))
        if self.range is not None:
            if isinstance(self.range, (str, bytes)) or not hasattr(self.range, "__len__") or len(self.range) != 3:
                raise SceneError("range", "must be [[x0, x1], [y0, y1], [z0, z1]]")
            spans = []
            for i, span in enumerate(self.range):
                low, high = vector(span, f"range[{i}]", 2, magnitude=MAX_COORDINATE)
                if not high > low:
                    raise SceneError(f"range[{i}]", f"must be [low, high] with high > low, got [{low}, {high}]")
                spans.append((low, high))
            _set(self, "range", tuple(spans))
        if isinstance(self.ticks, (int, float)) and not isinstance(self.ticks, bool):
            _set(self, "ticks", int(number(self.ticks, "ticks", low=0, high=50, integer=True)))
        elif isinstance(self.ticks, (list, tuple)) and len(self.ticks) == 3:
            _set(self, "ticks", tuple(tuple(number(v, f"ticks[{i}][{j}]", magnitude=MAX_COORDINATE) for j, v in enumerate(
                _list(axis, f"ticks[{i}]"))) for i, axis in enumerate(self.ticks)))
        else:
            raise SceneError("ticks", f"must be a number of ticks (0 to 50) or three lists of values, got {self.ticks!r}")
        if isinstance(self.labels, (str, bytes)) or not hasattr(self.labels, "__len__") or len(self.labels) != 3:
            raise SceneError("labels", f"must be three strings [x, y, z], got {self.labels!r}")
        _set(self, "labels", tuple(text(v, f"labels[{i}]") for i, v in enumerate(self.labels)))
        _set(self, "size", number(self.size, "size", low=0, low_open=True, high=10_000))
        _set(self, "font", _font(self.font, "font"))

    KEY = "axes"

    def magnitude(self) -> float:
        numbers = [*self.origin, self.length or 0.0, *(np.ravel(self.range) if self.range is not None else ())]
        if isinstance(self.ticks, tuple):
            numbers += [v for axis in self.ticks for v in axis]
        return float(np.abs(numbers).max())

    def _scaled_fields(self, k: int) -> dict:
        """Explicit ticks are places along the axes (their text stays the scene's numbers:
        :func:`svgfacets.strokes.axes_marks`)."""
        return {"ticks": tuple(tuple(math.ldexp(v, k) for v in axis) for axis in self.ticks)} \
            if isinstance(self.ticks, tuple) else {}

    def reach(self, corners: np.ndarray) -> float:
        """The arrows' length: ``length``, else 1.25 times the farthest corner from the origin (per axis)."""
        if self.length is not None:
            return self.length
        far = float(np.abs(corners - np.asarray(self.origin)).max()) * 1.25 if len(corners) else 0.0
        return far or 1.0

    def span(self, corners: np.ndarray) -> np.ndarray:
        """The box, ``(3, 2)``: ``range``, else the corners' bounding box (a flat side made 1 thick)."""
        if self.range is not None:
            return np.asarray(self.range, dtype=float)
        if not len(corners):
            return np.array([[-1.0, 1.0]] * 3)
        span = np.stack([corners.min(axis=0), corners.max(axis=0)], axis=1)
        span[:, 1] = np.where(span[:, 1] > span[:, 0], span[:, 1], span[:, 0] + 1.0)
        return span

    def points(self, corners: np.ndarray) -> np.ndarray:
        """Points the camera must fit: the arrows' tips, or the box's corners, with room for the text."""
        if self.style == "arrows":
            return np.asarray(self.origin) + np.vstack([np.zeros(3), 1.1 * self.reach(corners) * np.eye(3)])
        span = self.span(corners)
        centre, half = span.mean(axis=1), (span[:, 1] - span[:, 0]) / 2
        grow = 1.0 + 0.3 * np.linalg.norm(half) / np.maximum(half, 1e-300)       # the titles' room, per axis
        return centre + np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)]) * half * np.minimum(grow, 3.0)


def mark_points(marks, corners: np.ndarray) -> np.ndarray:
    """``(m, 3)``: every point of the marks that the camera fits, as it fits the shapes' ``corners``."""
    found = [np.zeros((0, 3))]
    for mark in marks:
        if isinstance(mark, Line):
            found.append(mark.polyline())
        elif isinstance(mark, (Point, Label)):
            found.append(np.asarray(mark.at, dtype=float)[None])
        elif isinstance(mark, Axes):
            found.append(mark.points(corners))
    return np.concatenate(found)


def _list(value, key):
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__"):
        raise SceneError(key, f"must be a list of numbers, got {value!r}")
    return value


def nice_ticks(low: float, high: float, count: int) -> np.ndarray:
    """About ``count`` round values (1, 2, 2.5 or 5 times a power of ten apart) within [low, high].

    >>> nice_ticks(-2.0, 2.0, 5).tolist()
    [-2.0, -1.0, 0.0, 1.0, 2.0]
    """
    if count <= 0 or not high > low:
        return np.zeros(0)
    raw = (high - low) / max(count - 1, 1)
    power = 10.0 ** math.floor(math.log10(raw))
    step = min((m * power for m in (1, 2, 2.5, 5, 10) if m * power >= raw * (1 - 1e-9)), default=10 * power)
    first = math.ceil(low / step - 1e-9)
    last = math.floor(high / step + 1e-9)
    return np.arange(first, last + 1) * step


def tick_text(values: np.ndarray) -> list[str]:
    """Tick values as short text with the decimals their spacing needs, minus as U+2212;
    in powers of ten (``2.5e\u2212201``, ``1e200``) where 10 decimals are not enough or
    the values reach 1e15.

    >>> tick_text(np.array([-0.5, 0.0, 0.5]))
    ['\u22120.5', '0.0', '0.5']
    >>> tick_text(np.array([0.0, 2.5e-201, 5e-201]))
    ['0', '2.5e\u2212201', '5.0e\u2212201']
    """
    if len(values) == 0:
        return []
    step = np.min(np.diff(values)) if len(values) > 1 else abs(values[0]) or 1.0
    within = 1e-9 * max(step, 1e-300)
    decimals = 0
    while decimals < 10 and np.any(np.abs(np.round(values, decimals) - values) > within):
        decimals += 1
    if np.any(np.abs(np.round(values, decimals) - values) > within) or np.abs(values).max() >= 1e15:
        return _powers_of_ten(values, within)
    out = []
    for v in values.tolist():
        shown = f"{v:.{decimals}f}"
        if float(shown) == 0:
            shown = f"{0:.{decimals}f}"
        out.append(shown.replace("-", "\u2212"))
    return out


def _powers_of_ten(values: np.ndarray, within: float) -> list[str]:
    """Values as ``m e n`` with the fewest digits of ``m`` that write each within ``within``."""
    for digits in range(17):
        texts = [f"{v:.{digits}e}" for v in values.tolist()]
        if all(abs(float(t) - v) <= within for t, v in zip(texts, values.tolist())):
            break
    out = []
    for t in texts:
        mantissa, power = t.split("e")
        if float(mantissa) == 0:
            out.append("0")
            continue
        out.append(f"{mantissa}e{int(power)}".replace("-", "\u2212"))
    return out


ELEMENTS = {"line": Line, "point": Point, "label": Label}


def line(points, **style) -> Line:
    """A polyline through ``points`` (``[[x, y, z], ...]`` or an ``(n, 3)`` array); see :class:`Line`."""
    return Line(points=points, **style)


def curve(x, y, z, t=(0.0, 1.0), samples: int = 200, **style) -> Line:
    """A curve ``x(t), y(t), z(t)``: formulas, callables of ``t`` or arrays of ``samples`` values."""
    return Line(x=x, y=y, z=z, t=t, samples=samples, **style)


def point(at, **style) -> Point:
    """A marker at ``at``; see :class:`Point`."""
    return Point(at=at, **style)


def label(text: str, at, **style) -> Label:
    """Text at the 3D point ``at``; see :class:`Label`."""
    return Label(text=text, at=at, **style)
