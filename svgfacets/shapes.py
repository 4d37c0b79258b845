"""Shapes: small frozen descriptions that tessellate into facet arrays.

``Sphere(...).corners()`` and ``Torus(...).corners()`` return
``(n, 4, 3) float64`` corners; a triangle repeats its last corner. Corners
run counter-clockwise seen from outside, so Newell normals point outwards.
Grids are built by slicing and ``np.roll``; ``tests/test_shapes.py`` checks
that they equal the seed's ``(k + NN + 1) % NNN`` numbering.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, fields, replace
from collections.abc import Callable
from functools import cached_property
from typing import Annotated, Literal

import numpy as np

from . import colormaps, colors, datafile, grids, heightfield, meshfile, meshtools, teapot_data, values as value_data
from .colormaps import COLOR_BY, Colormap
from .colors import Color, Ramp
from .elements import AUTO, HIDDEN, LineColor, Px, formula_ends
from .expression import as_function, evaluate_finite
from .geometry import RELATIVE_TOLERANCE, place, rotation
from .validate import (LENGTH, MAX_COORDINATE, Bounds, Meaning, SceneError, Vec2, Vec3, _show, boolean,
                       check_budget, checked, choice, masks_as_holes, no_masks, number, unknown_keys, vector)

#: A number that must be > 0 (px: tolerances).
Positive = Annotated[float, Bounds(0, low_open=True)]
#: A length in scene units that must be > 0, or >= 0 (:data:`svgfacets.validate.LENGTH`).
PositiveLength = Annotated[float, Bounds(0, low_open=True), LENGTH]
Length = Annotated[float, Bounds(0), LENGTH]
#: A point or a list of points in scene units.
Point3 = Annotated[Vec3, LENGTH]

#: How far from the origin a shape may lie, in units of its own size
#: (:meth:`Shape.extent`): farther, the float's 16 digits keep fewer than 4
#: for the shape itself. (For a shape of size 1, the bound of 1e12 on every
#: number that scenes always had.)
REACH = 1e12

STYLES = ("shaded", "wireframe")

#: Which edges of a shape are drawn as lines (:mod:`svgfacets.strokes`).
EDGES = ("none", "outline", "creases", "all")

#: A formula of a scene file (svgfacets.expression), or any vectorised function in the API.
Formula = Annotated[str, Meaning("a formula: numbers, the variables, the params, pi, e, + - * / **, "
                                 "parentheses and exp sin cos tan sqrt log abs arctan2 hypot minimum maximum")]

#: Values to colour a shape by: numbers, rows of numbers, or a file of them.
Values = Annotated[tuple[float, ...] | tuple[tuple[float, ...], ...] | str,
                   Meaning("one number per vertex (mesh, surface) or per facet, as a list, rows of a grid, "
                           "or a .npy or .csv file relative to the scene file")] | np.ndarray


def _stops(value, key: str, what: str):
    """A ramp's or colormap's name, or its colour stops as tuples (lists from TOML turned to tuples)."""
    if not isinstance(value, (str, list, tuple)):
        raise SceneError(key, f"must be a {what} name or a list of colour stops, got {value!r}")
    return value if isinstance(value, str) else tuple(tuple(s) if isinstance(s, list) else s for s in value)

@dataclass(frozen=True)
class Shape:
    """Fields common to every shape: colour ramp, style and rotation, colour by value, opacity.

    ``color_by`` (``"x"``, ``"y"``, ``"z"`` or ``"values"``) colours the
    shape by a value instead of its ramp: each facet takes the ``colormap``
    entry of its value over ``range`` (the data's by default), shaded by the
    lighting when ``lit`` (:mod:`svgfacets.colormaps`). A facet's value is
    the mean of its distinct corners' coordinate, or of the ``values`` of its
    vertices, or its own value when ``values`` has one per facet.
    ``opacity`` below 1 draws the shape's front surface as a translucent
    group over what lies behind it (:mod:`svgfacets.translucency`).
    """

    center: Point3 = (0.0, 0.0, 0.0)
    ramp: Ramp = "red"
    style: Literal[STYLES] = "shaded"
    rotate: Vec3 = (0.0, 0.0, 0.0)
    tolerance: Positive | None = None
    shading_tolerance: Positive | None = None
    edges: Literal[EDGES] = "none"
    edges_hidden: Literal[HIDDEN] = "omit"
    edges_color: LineColor = AUTO
    edges_width: Px = 1.0
    crease: Annotated[float, Bounds(0, 180)] = 30.0
    color_by: Literal[COLOR_BY] | None = None
    values: Values | None = None
    colormap: Colormap = "viridis"
    range: Vec2 | None = None
    lit: bool = False
    opacity: Annotated[float, Bounds(0, 1)] = 1.0

    closed = True   # back faces can be culled
    value_holes = False     # NaN accepted in values where no facet uses them (a grid's holes)
    convex = True   # visible facets never overlap each other in projection
    auto_unlit = "background"   # the rule unlit = "auto" takes (svgfacets.lighting.clamped)

    def for_zoom(self, zoom: float, light) -> "Shape":
        """The shape with step counts chosen for ``tolerance`` at ``zoom`` px per unit.

        Shapes without a tolerance rule return themselves
        (:mod:`svgfacets.tolerance` calls this for every shape).
        """
        return self

    def _check_common(self):
        # Its magnitude is checked by _check_place, against the shape's size.
        self._set("center", vector(self.center, "center", 3, magnitude=float("inf")))
        self._set("rotate", checked(self, "rotate"))
        self._set("style", choice(self.style, "style", STYLES))
        self._set("edges", choice(self.edges, "edges", EDGES))
        self._set("edges_hidden", choice(self.edges_hidden, "edges_hidden", HIDDEN))
        if self.edges_color != AUTO:
            colors.parse_color(self.edges_color, "edges_color")
        self._set("edges_width", number(self.edges_width, "edges_width", low=0, low_open=True, high=1000))
        self._set("crease", checked(self, "crease"))
        for name in ("tolerance", "shading_tolerance"):
            if getattr(self, name) is not None:
                self._set(name, checked(self, name))
        ramp = _stops(self.ramp, "ramp", "ramp")
        self._set("ramp", ramp)
        colors.ramp(ramp)  # validates
        self._check_coloring()

    def _check_coloring(self):
        """The colour-by-value and opacity fields; ``values`` is checked against the
        facet and vertex counts by :meth:`check_values`, once the shape's own fields are."""
        self._set("opacity", checked(self, "opacity"))
        boolean(self.lit, "lit")
        colormap = _stops(self.colormap, "colormap", "colormap")
        self._set("colormap", colormap)
        colormaps.colormap(colormap)        # validates
        if self.range is not None:
            low, high = vector(self.range, "range", 2, magnitude=MAX_COORDINATE)      # x, y or z values too
            if not high > low:
                raise SceneError("range", f"must be [low, high] with low < high, got [{low:g}, {high:g}]")
            self._set("range", (low, high))
        if self.color_by is not None:
            choice(self.color_by, "color_by", COLOR_BY)
            if self.style == "wireframe":
                raise SceneError("color_by", "needs style = 'shaded' (a wireframe is drawn in its ramp's colour)")
        if self.opacity < 1 and self.style == "wireframe":
            raise SceneError("opacity", "must be 1 for a wireframe (only shaded shapes can be translucent)")
        if self.values is None:
            self._set("_values", None)
            if self.color_by == "values":
                raise SceneError("values", "is missing: color_by = 'values' needs one value per vertex or facet")
            return
        if self.color_by != "values":
            raise SceneError("values", f"needs color_by = 'values', got color_by = {self.color_by!r}")
        if self.tolerance is not None or self.shading_tolerance is not None:
            raise SceneError("values", "cannot be given with tolerance or shading_tolerance "
                                       "(the tolerance chooses the facet count the values must match)")
        array = value_data.as_values(self.values, "values", holes=self.value_holes)
        self._set("_values", array)
        self._set("values", tuple(array.tolist()) if array.ndim == 1 else tuple(map(tuple, array.tolist())))

    def _check_place(self):
        """The centre's magnitude, once the shape's own fields are checked: within
        :data:`REACH` times the shape's size (:meth:`extent`), and
        :data:`~svgfacets.validate.MAX_COORDINATE`."""
        size = self.extent()
        bound = min(MAX_COORDINATE, REACH * size)
        for i, value in enumerate(self.center):
            if abs(value) <= bound:
                continue
            if bound == MAX_COORDINATE:
                raise SceneError(f"center[{i}]", f"must lie between -{bound:g} and {bound:g} "
                                                 f"(beyond, the picture loses its precision), got {value:g}")
            raise SceneError(f"center[{i}]", f"must lie between -{bound:g} and {bound:g}, {REACH:g} times the "
                                             f"shape's size ({size:g}): farther from the origin, the shape loses "
                                             f"its precision, got {value:g}")

    def _scaled_fields(self, k: int) -> dict:
        """The fields not marked in scene units that change when the shape is scaled by ``2 ** k``
        (:func:`svgfacets.units.scaled`): its formulas."""
        return {}

    def vertex_count(self) -> int | None:
        """How many vertices ``values`` may give one value each (``None``: values per facet only)."""
        return None

    def value_facet_count(self) -> int:
        """How many values ``values`` has with one per facet (a mesh: per face)."""
        return self.facet_count()

    def check_values(self, facets: int | None = None, vertices: int | None = None) -> None:
        """Refuse ``values`` of the wrong length: one per facet, or one per vertex where the shape
        has them (``facets`` and ``vertices``: those counts, when not yet the shape's own)."""
        if self._values is None:
            return
        facets = self.value_facet_count() if facets is None else facets
        vertices = self.vertex_count() if vertices is None else vertices
        count = self._values.size
        if self._values.ndim == 1 and count in (facets, vertices):
            return
        if self._values.ndim == 2 and count in (facets, vertices):
            raise SceneError("values", f"must be a flat list of {count} numbers for a {self.kind} "
                                       f"(rows are for a surface's grid), got rows of shape {self._values.shape}")
        each = f"{facets:,} (one per facet)" + ("" if vertices is None else f" or {vertices:,} (one per vertex)")
        raise SceneError("values", f"must have {each} numbers, got {count:,}")

    def facet_values(self, corners: np.ndarray) -> np.ndarray | None:
        """``(n,) float``: the value of each facet ``corners()`` made, or ``None`` without ``color_by``."""
        if self.color_by is None:
            return None
        if self.color_by != "values":
            return value_data.corner_means(corners, "xyz".index(self.color_by))
        if self._values.size != self.vertex_count():
            return self._facet_order(self._values).astype(np.float64)
        return value_data.facet_means(self._vertex_order(self._values), self.facet_vertices())

    def data_range(self) -> tuple[float, float] | None:
        """The ``values`` given: ``(min, max)`` (``None`` for x, y, z, measured on the facets)."""
        if self._values is None:
            return None
        return float(np.nanmin(self._values)), float(np.nanmax(self._values))

    def _facet_order(self, values: np.ndarray) -> np.ndarray:
        """Per-facet values in the order of ``corners()``."""
        return values.ravel()

    def _vertex_order(self, values: np.ndarray) -> np.ndarray:
        """Per-vertex values in the numbering of :meth:`facet_vertices`."""
        return values.ravel()

    def facet_vertices(self) -> np.ndarray:
        """``(n, 4) int``: each facet's vertex indices (shapes with :meth:`vertex_count`)."""
        raise NotImplementedError  # pragma: no cover

    def _set(self, name, value):
        object.__setattr__(self, name, value)

    @property
    def kind(self) -> str:
        return type(self).__name__.lower()

    def palette(self, light=None) -> np.ndarray:
        """The shape's colour per ramp index, ``(256, 3) uint8``."""
        return colors.ramp(self.ramp)

    def corners(self) -> np.ndarray:  # pragma: no cover - abstract
        raise NotImplementedError

    def facet_count(self) -> int:
        """How many facets ``corners()`` will return (checked before allocating)."""
        raise NotImplementedError  # pragma: no cover

    def extent(self) -> float:
        """A length that bounds the shape's size (for tolerances)."""
        raise NotImplementedError  # pragma: no cover


@dataclass(frozen=True)
class Sphere(Shape):
    """A UV sphere closed at both poles.

    ``meridians`` slices of longitude; along each, ``parallels`` intervals of
    latitude from ``-90 + cap`` to ``90 - cap`` degrees, then a fan of
    triangles to each pole. ``cap`` defaults to half a latitude step, so the
    polar triangles are as tall as half a band.
    """

    radius: PositiveLength = 1.0
    meridians: Annotated[int, Bounds(3)] = 150
    parallels: Annotated[int, Bounds(1)] = 150
    cap: Annotated[float, Bounds(0, 45)] | None = None

    def __post_init__(self):
        self._check_common()
        for name in ("radius", "meridians", "parallels"):
            self._set(name, checked(self, name))
        check_budget("meridians", self.facet_count())
        if self.cap is not None:
            self._set("cap", checked(self, "cap"))
        self._check_place()

    def facet_count(self) -> int:
        return self.meridians * (self.parallels + 2)

    def for_zoom(self, zoom, light, counts=None):
        """``counts``: ``(meridians, parallels)`` measured to fit the tolerance
        (:func:`svgfacets.tolerance.sphere_counts`); without them, the
        sagitta rule, half the tolerance each way."""
        if self.tolerance is None and self.shading_tolerance is None:
            return self
        around, along = 3, 1
        if self.tolerance:
            if counts is None:
                around = steps_for(self.radius * zoom, self.tolerance / 2)
                counts = around, max(1, -(-around // 2) - 1)
            around, along = counts
        if self.shading_tolerance is not None:
            angle = self.shading_tolerance / max(light.diffuse, 1e-9)     # |d index / d angle| <= diffuse
            around = max(around, int(np.ceil(2 * np.pi / angle)))
            along = max(along, int(np.ceil(np.pi / angle)) - 1)
        return replace(self, meridians=around, parallels=along, tolerance=None, shading_tolerance=None)

    def profile(self, parallels: int, cap_degrees: float) -> np.ndarray:
        """``[radius, z]`` from the south pole to the north pole: ``parallels + 3`` points."""
        cap = np.deg2rad(cap_degrees)
        # seed: lambda from -pi/2 + l in NN steps dl = (pi - 2 l) / NN; phi in steps 2 pi / N
        lat = np.linspace(-np.pi / 2 + cap, np.pi / 2 - cap, parallels + 1)
        profile = self.radius * np.column_stack([np.cos(lat), np.sin(lat)])
        # The poles close the profile: the seed's north fan of triangles
        # (the last point of a meridian, its east neighbour and the pole), and
        # the south fan the seed's listing leaves open.
        return np.vstack([[0.0, -self.radius], profile, [0.0, self.radius]])

    @property
    def cap_degrees(self) -> float:
        return 90.0 / (self.parallels + 1) if self.cap is None else self.cap

    def extent(self) -> float:
        return self.radius

    def corners(self) -> np.ndarray:
        grid = turn(self.profile(self.parallels, self.cap_degrees), self.meridians)        # seed: k, (k+NN+1) % NNN, (k+NN+2) % NNN, k+1
        quads = grid[:, 1:-1].reshape(-1, 4, 3)
        north = grid[:, -1]
        south = np.roll(grid[:, 0], 2, axis=1)         # start at the ring, as the north fan does
        return place(np.concatenate([quads, north, south]), self.center, self.rotate)


@dataclass(frozen=True)
class Torus(Shape):
    """A torus about the z axis: major radius R, tube radius r.

    ``steps = [around the axis, around the tube]``; facet corners are the
    seed's ``k``, ``(k + NN) % NNN``, the diagonal point and ``k + 1`` (the
    seed completes a screen parallelogram; the true fourth grid point keeps
    the facet planar, being an isosceles trapezoid).
    """

    major_radius: PositiveLength = 1.0
    minor_radius: PositiveLength = 0.4
    steps: Annotated[tuple[int, int], Bounds(3)] = (96, 48)

    closed = True
    convex = False

    def __post_init__(self):
        self._check_common()
        for name in ("major_radius", "minor_radius", "steps"):
            self._set(name, checked(self, name))
        check_budget("steps", self.facet_count())
        self._check_place()

    def facet_count(self) -> int:
        return self.steps[0] * self.steps[1]

    def for_zoom(self, zoom, light):
        if self.tolerance is None and self.shading_tolerance is None:
            return self
        around, tube = 3, 3
        if self.tolerance:
            around = steps_for((self.major_radius + self.minor_radius) * zoom, self.tolerance / 2)
            tube = steps_for(self.minor_radius * zoom, self.tolerance / 2)
        if self.shading_tolerance is not None:
            angle = self.shading_tolerance / max(light.diffuse, 1e-9)
            around = max(around, int(np.ceil(2 * np.pi / angle)))
            tube = max(tube, int(np.ceil(2 * np.pi / angle)))
        return replace(self, steps=(around, tube), tolerance=None, shading_tolerance=None)

    def extent(self) -> float:
        return self.major_radius + self.minor_radius

    def corners(self) -> np.ndarray:
        around, tube = self.steps
        phi = 2 * np.pi * np.arange(around) / around
        theta = 2 * np.pi * np.arange(tube) / tube
        ring = self.major_radius + self.minor_radius * np.cos(theta)[None, :]
        grid = np.stack(
            [ring * np.cos(phi)[:, None], ring * np.sin(phi)[:, None],
             np.broadcast_to(self.minor_radius * np.sin(theta)[None, :], (around, tube))], axis=-1)
        next_phi = np.roll(grid, -1, axis=0)       # seed: (k + NN) % NNN
        next_theta = np.roll(grid, -1, axis=1)     # seed: k + 1, or k + 1 - NN at the seam
        diagonal = np.roll(next_phi, -1, axis=1)
        corners = np.stack([grid, next_phi, diagonal, next_theta], axis=2).reshape(-1, 4, 3)
        return place(corners, self.center, self.rotate)


def _second_derivatives(function, xs, ys, samples=201):
    """Largest |f_xx| and |f_yy| of f over the rectangle, by finite differences."""
    gx, gy = np.meshgrid(np.linspace(*xs, samples), np.linspace(*ys, samples), indexing="ij")
    z = np.broadcast_to(function(x=gx, y=gy), gx.shape)
    hx, hy = (xs[1] - xs[0]) / (samples - 1), (ys[1] - ys[0]) / (samples - 1)
    fxx = np.abs(np.diff(z, 2, axis=0)).max() / hx ** 2
    fyy = np.abs(np.diff(z, 2, axis=1)).max() / hy ** 2
    return float(fxx), float(fyy)


def _cells(span: float, curvature: float, tolerance: float) -> int:
    """Cells over ``span`` so that chords miss a curve of ``curvature`` by <= tolerance."""
    if curvature <= 0:
        return 1
    longest = np.sqrt(8 * tolerance / curvature)
    return max(1, int(np.ceil(span / longest)))


def steps_for(radius_px: float, tolerance_px: float) -> int:
    """The fewest chords around a circle of ``radius_px`` whose sagitta
    ``radius (1 - cos(pi / n))`` stays within ``tolerance_px`` (at least 3)."""
    if tolerance_px >= radius_px:
        return 3
    return max(3, int(np.ceil(np.pi / np.arccos(1.0 - tolerance_px / radius_px) - 1e-9)))


def turn(profile, steps: int) -> np.ndarray:
    """Turn a profile about the z axis into a grid of quads.

    Parameters
    ----------
    profile : (m, 2) float
        ``[radius, z]`` points in order (radius 0 puts a point on the axis,
        which makes the adjacent quads triangles with a repeated corner).
    steps : int
        Slices around the axis, starting on +x.

    Returns
    -------
    (steps, m - 1, 4, 3) float
        Quad ``[i, j]`` has corners ``P(i, j), P(i + 1, j), P(i + 1, j + 1),
        P(i, j + 1)``: counter-clockwise seen from the side the profile's
        left faces (outside, for a profile running upwards at positive
        radius).
    """
    profile = np.asarray(profile, dtype=float)
    angle = 2 * np.pi * np.arange(steps) / steps
    radius, height = profile[:, 0], profile[:, 1]
    grid = np.empty((steps, len(profile), 3))
    grid[..., 0] = np.cos(angle)[:, None] * radius
    grid[..., 1] = np.sin(angle)[:, None] * radius
    grid[..., 2] = height
    east = np.roll(grid, -1, axis=0)
    quads = np.empty((steps, len(profile) - 1, 4, 3))
    quads[:, :, 0], quads[:, :, 1] = grid[:, :-1], east[:, :-1]
    quads[:, :, 2], quads[:, :, 3] = east[:, 1:], grid[:, 1:]
    return quads


def _profile(value, key: str) -> np.ndarray:
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) < 2:
        raise SceneError(key, "must be a list of at least 2 [radius, z] points")
    points = np.array([vector(p, f"{key}[{i}]", 2, magnitude=MAX_COORDINATE) for i, p in enumerate(value)])
    if np.any(points[:, 0] < 0):
        raise SceneError(key, "radii must be >= 0")
    return points


@dataclass(frozen=True)
class Revolve(Shape):
    """Any profile of ``[radius, z]`` points turned about the z axis.

    Closed (culled, one-sided) when the profile starts and ends on the axis;
    otherwise open and two-sided: the side facing the eye is shaded.
    """

    profile: Annotated[tuple[Vec2, ...], LENGTH] = ((1.0, 0.0), (1.0, 1.0))
    steps: Annotated[int, Bounds(3)] = 48

    convex = False

    def __post_init__(self):
        self._check_common()
        self._set("profile", tuple(map(tuple, _profile(self.profile, "profile").tolist())))
        self._set("steps", checked(self, "steps"))
        check_budget("steps", self.facet_count())
        self._check_place()

    @property
    def closed(self) -> bool:
        return self.profile[0][0] == 0 and self.profile[-1][0] == 0

    def facet_count(self) -> int:
        return self.steps * (len(self.profile) - 1)

    def extent(self) -> float:
        return float(np.abs(np.asarray(self.profile)).max())

    def corners(self) -> np.ndarray:
        return place(turn(self.profile, self.steps).reshape(-1, 4, 3), self.center, self.rotate)


@dataclass(frozen=True)
class Lampshade(Shape):
    """The seed's truncated cone: radius ``bottom_radius`` at z = 0 to
    ``top_radius`` at ``height``, open at both ends (two-sided: the inside
    seen through the top is shaded with inward normals, the seed's second
    remedy). ``lid = true`` closes the top (the seed's first remedy).

    ``steps``: slices around the axis (vertical strips, as the seed draws
    them), or ``[around, along]`` for a finer grid.
    """

    bottom_radius: PositiveLength = 1.0
    top_radius: Length = 0.5
    height: PositiveLength = 1.0
    steps: int | tuple[int, int] = 48
    lid: bool = False

    closed = False
    convex = False

    def __post_init__(self):
        self._check_common()
        for name in ("bottom_radius", "top_radius", "height"):
            self._set(name, checked(self, name))
        if isinstance(self.steps, (list, tuple)):
            steps = vector(self.steps, "steps", 2, low=1, integer=True)
        else:
            steps = (number(self.steps, "steps", integer=True), 1)
        if steps[0] < 3:
            raise SceneError("steps", f"must have at least 3 slices around the axis, got {steps[0]}")
        self._set("steps", steps)
        boolean(self.lid, "lid")
        check_budget("steps", self.facet_count())
        self._check_place()

    def facet_count(self) -> int:
        return self.steps[0] * (self.steps[1] + (1 if self.lid else 0))

    def for_zoom(self, zoom, light):
        if self.tolerance is None:
            return self
        around = steps_for(max(self.bottom_radius, self.top_radius) * zoom, self.tolerance)
        return replace(self, steps=(around, self.steps[1]), tolerance=None, shading_tolerance=None)

    def extent(self) -> float:
        return max(self.bottom_radius, self.top_radius, self.height)

    def corners(self) -> np.ndarray:
        around, along = self.steps
        t = np.linspace(0.0, 1.0, along + 1)
        # seed: x = (1 - 0.5 z) cos(phi), y = (1 - 0.5 z) sin(phi), 0 <= z <= 1
        profile = np.column_stack([self.bottom_radius + (self.top_radius - self.bottom_radius) * t,
                                   self.height * t])
        if self.lid:
            profile = np.vstack([profile, [0.0, self.height]])
        return place(turn(profile, around).reshape(-1, 4, 3), self.center, self.rotate)


@dataclass(frozen=True)
class Pyramids(Shape):
    """The seed's pyramid of pyramids: nested regular tetrahedra.

    Level 0 is one regular tetrahedron whose horizontal base has its
    centroid at ``center`` and its vertices at ``length`` from it, one of
    them on +x; its apex is ``length * sqrt 2`` above. Level n puts four
    level n-1 pyramids of half the length at the corners (the seed's
    ``pyramide(xg, yg, zg, L, n)`` calling itself four times): 4^n
    tetrahedra. The facets come in the recursion's order, children taken
    from far to near for the seed's view (+x, then the vertex at 120
    degrees, then 240, then the top one).

    ``colors = [lit, unlit]`` paints faces turned towards the light in the
    first colour and the others in the second (the seed's two colours);
    without it the ramp shades them like any shape.
    """

    length: PositiveLength = 1.0
    level: Annotated[int, Bounds(0, 10)] = 2
    colors: tuple[Color, Color] | None = None

    closed = True
    convex = False

    def __post_init__(self):
        self._check_common()
        self._set("length", checked(self, "length"))
        self._set("level", checked(self, "level"))
        if self.colors is not None:
            if isinstance(self.colors, str) or not hasattr(self.colors, "__len__") or len(self.colors) != 2:
                raise SceneError("colors", "must be a list of two colours: [lit, unlit]")
            for i, c in enumerate(self.colors):
                colors.parse_color(c, f"colors[{i}]")
            self._set("colors", tuple(self.colors))
        check_budget("level", self.facet_count())
        self._check_place()

    def facet_count(self) -> int:
        return 4 * 4 ** self.level

    def extent(self) -> float:
        return self.length * np.sqrt(2)

    def palette(self, light=None) -> np.ndarray:
        if self.colors is None:
            return super().palette(light)
        lit, unlit = (colors.parse_color(c) for c in self.colors)
        split = int(light.ambient) if light is not None else 25
        table = np.empty((256, 3), dtype=np.uint8)
        table[: split + 1], table[split + 1:] = unlit, lit      # index ambient + diffuse cos > ambient: lit
        return table

    def corners(self) -> np.ndarray:
        # One level of the recursion for every tetrahedron at once: offsets of
        # the four children's base centroids, in drawing order.
        apex = np.sqrt(2.0)
        angle = np.deg2rad([0.0, 120.0, 240.0])
        children = np.array([[np.cos(a) / 2, np.sin(a) / 2, 0.0] for a in angle] + [[0.0, 0.0, apex / 2]])
        centers = np.zeros((1, 3))
        for level in range(self.level):
            size = 0.5 ** level
            centers = (centers[:, None, :] + size * children[None, :, :]).reshape(-1, 3)
        size = 0.5 ** self.level
        base = np.array([[np.cos(a), np.sin(a), 0.0] for a in angle])
        top = np.array([0.0, 0.0, apex])
        b0, b1, b2 = base
        faces = np.array([[b0, b2, b1, b1], [b0, b1, top, top], [b1, b2, top, top], [b2, b0, top, top]])
        corners = (centers[:, None, None, :] + size * faces[None]).reshape(-1, 4, 3) * self.length
        return place(corners, self.center, self.rotate)


@dataclass(frozen=True)
class Box(Shape):
    """A rectangular box of ``size = [sx, sy, sz]`` centred on ``center``."""

    size: Annotated[Vec3, Bounds(0, low_open=True), LENGTH] = (1.0, 1.0, 1.0)

    def __post_init__(self):
        self._check_common()
        self._set("size", checked(self, "size"))
        self._check_place()

    def facet_count(self) -> int:
        return 6

    def extent(self) -> float:
        return float(max(self.size))

    def corners(self) -> np.ndarray:
        half = np.asarray(self.size) / 2
        cube = np.array([[[-1, -1, -1], [-1, 1, -1], [1, 1, -1], [1, -1, -1]],     # bottom, normal -z
                         [[-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]],         # top
                         [[-1, -1, -1], [1, -1, -1], [1, -1, 1], [-1, -1, 1]],     # -y
                         [[1, 1, -1], [-1, 1, -1], [-1, 1, 1], [1, 1, 1]],         # +y
                         [[-1, 1, -1], [-1, -1, -1], [-1, -1, 1], [-1, 1, 1]],     # -x
                         [[1, -1, -1], [1, 1, -1], [1, 1, 1], [1, -1, 1]]], float)  # +x
        return place(cube * half, self.center, self.rotate)


@dataclass(frozen=True)
class Mesh(Shape):
    """Any mesh: ``vertices`` (V, 3) and ``faces``, lists of vertex indices.

    Faces run counter-clockwise seen from outside; they may have any number
    of corners. Triangles, and planar convex faces (a quad, or a fan of quads
    for more corners), are drawn as they are; a face that is not planar or
    not convex is cut into triangles by ear clipping (``split_faces`` counts
    them). ``closed = true`` culls back faces; an open mesh is two-sided.
    ``closed = "auto"`` merges coincident vertices (within 1e-9 of the mesh
    size) and finds out: closed when every edge is shared by exactly two
    faces and the faces can be wound consistently; faces wound the wrong way
    are then flipped (``flipped_faces``) so that each part has positive
    volume, and a surface that cannot be oriented is two-sided. The answer
    replaces ``"auto"`` (``closed`` is then true or false, and ``vertices``
    and ``faces`` are the merged, re-wound ones). A closed mesh whose every
    vertex lies behind every face's plane is convex and needs no order.
    """

    vertices: Annotated[tuple[Vec3, ...], LENGTH] | np.ndarray = ()
    faces: tuple[tuple[int, ...], ...] | np.ndarray = ()
    closed: bool | Literal["auto"] = True

    #: Under ``unlit = "auto"``: the cosine clamped at 0, so that no visible
    #: facet takes the background colour (:func:`svgfacets.lighting.clamped`).
    auto_unlit = "ambient"

    def __post_init__(self):
        self._check_common()
        given = no_masks(self.vertices, "vertices")
        try:
            vertices = np.asarray(given, dtype=float) if len(given) else np.zeros((0, 3))
        except (TypeError, ValueError):
            raise SceneError("vertices", "must be a list of at least 3 [x, y, z] points") from None
        if vertices.ndim != 2 or vertices.shape[1] != 3 or len(vertices) < 3:
            raise SceneError("vertices", "must be a list of at least 3 [x, y, z] points")
        if not np.all(np.isfinite(vertices)):
            raise SceneError("vertices", "must be finite numbers")
        if np.abs(vertices).max() > MAX_COORDINATE:
            raise SceneError("vertices", f"must lie between -{MAX_COORDINATE:g} and {MAX_COORDINATE:g}")
        if np.ptp(vertices, axis=0).max() == 0:
            raise SceneError("vertices", f"all lie at {_show(vertices[0].tolist())}: a mesh needs vertices at "
                                         "different places (numbers that differ in their first 16 digits)")
        flat, lengths = meshtools.parse_faces(self.faces, len(vertices))
        if not (isinstance(self.closed, bool) or self.closed == "auto"):
            raise SceneError("closed", f"must be true, false or \"auto\", got {self.closed!r}")
        check_budget("faces", len(lengths))
        self.check_values(facets=len(lengths), vertices=len(vertices))
        given = len(vertices)
        flipped = 0
        if self.closed == "auto":
            vertices, flat, lengths, kept, alive = meshtools.merge_vertices(vertices, flat, lengths, details=True)
            if not len(lengths):
                raise SceneError("faces", "every face has fewer than 3 distinct corners")
            closed, flat, flipped = meshtools.orient(vertices, flat, lengths)
            self._set("closed", closed)
            if self._values is not None:        # the values follow the merged vertices, or the faces kept
                values = self._values[kept] if self._values.size == given else self._values[alive]
                self._set("_values", values)
                self._set("values", tuple(values.tolist()))
        pieces, split, owner = meshtools.pieces(vertices, flat, lengths, owners=True)
        check_budget("faces", len(pieces))
        self._set("vertices", tuple(zip(*vertices.T.tolist())))
        self._set("faces", meshtools.to_tuples(flat, lengths))
        self._set("_points", vertices)
        self._set("_pieces", pieces)
        self._set("_piece_face", owner)
        self._set("split_faces", split)
        self._set("flipped_faces", flipped)
        self._check_place()

    def facet_count(self) -> int:
        return len(self._pieces)

    def vertex_count(self) -> int:
        return len(self._points)

    def value_facet_count(self) -> int:
        return len(self.faces)

    def facet_vertices(self) -> np.ndarray:
        return self._pieces

    def _facet_order(self, values):
        return values[self._piece_face]

    def extent(self) -> float:
        return float(np.abs(self._points).max())

    def notes(self) -> str:
        """What was done to the faces, for ``svgfacets render -v``."""
        return (f"{len(self.faces):,} faces, {len(self._pieces):,} facets, "
                f"{'closed' if self.closed else 'open (two-sided)'}, "
                f"{self.split_faces:,} split into triangles, {self.flipped_faces:,} flipped")

    @cached_property
    def convex(self) -> bool:
        # Computed once per mesh: the renderer asks several times a render.
        if not self.closed or len(self._pieces) * len(self._points) > 1_000_000:
            return False
        # In units of the mesh's size, a power of two: products of three
        # coordinates neither underflow nor overflow at any scale.
        k = -math.frexp(self.extent())[1]
        corners = np.ldexp(self.corners() - np.asarray(self.center), k)
        normals = np.cross(corners[:, 2] - corners[:, 0], corners[:, 3] - corners[:, 1])
        points = np.ldexp(self._points, k)
        if any(self.rotate):
            points = points @ rotation(self.rotate).T
        heights = np.einsum("fd,vd->fv", normals, points) - np.einsum("fd,fd->f", normals, corners[:, 0])[:, None]
        size = math.ldexp(self.extent(), k)
        return bool(np.all(heights <= 1e-9 * size * np.linalg.norm(normals, axis=1)[:, None]))

    def corners(self) -> np.ndarray:
        return place(self._points[self._pieces], self.center, self.rotate)


def mesh(vertices, faces=None, **params) -> Mesh:
    """A mesh from numpy arrays or lists, a mesh object, or a mesh file.

    ``mesh(vertices, faces)``: ``vertices`` (V, 3), ``faces`` an integer
    array (any integer dtype) or a list of index lists of any lengths.
    ``mesh(obj)``: an object with ``vertices`` and ``faces`` (a
    ``trimesh.Trimesh``) or ``points`` and ``cells`` (a ``meshio.Mesh``:
    its triangle, quad and polygon cells). ``mesh("part.stl")``: a file read
    through trimesh (:func:`svgfacets.meshfile.load_mesh`), ``closed =
    "auto"`` unless given.
    """
    if faces is None:
        if isinstance(vertices, (str, os.PathLike)):
            vertices, faces = meshfile.load_mesh(vertices)
            params.setdefault("closed", "auto")
        else:
            vertices, faces = _mesh_object(vertices)
    vertices = no_masks(vertices, "vertices")
    try:
        vertices = np.asarray(vertices, dtype=float)
    except (TypeError, ValueError):
        raise SceneError("vertices", "must be a list of at least 3 [x, y, z] points") from None
    return Mesh(vertices=vertices, faces=faces, **params)


def _mesh_object(obj):
    """``(vertices, faces)`` of a trimesh-like or meshio-like object."""
    if hasattr(obj, "vertices") and hasattr(obj, "faces"):
        return np.asarray(obj.vertices, dtype=float), np.asarray(obj.faces)
    if hasattr(obj, "points") and hasattr(obj, "cells"):
        cells = obj.cells
        blocks = cells.items() if isinstance(cells, dict) else ((getattr(b, "type", ""), b.data) for b in cells)
        faces = []
        for kind, data in blocks:
            if kind in ("triangle", "quad") or str(kind).startswith("polygon"):
                data = np.asarray(data) if not isinstance(data, list) else data
                faces.extend(data if isinstance(data, list) else list(data))
        if not faces:
            raise SceneError("faces", "the mesh object has no triangle, quad or polygon cells")
        points = np.asarray(obj.points, dtype=float)
        if points.ndim == 2 and points.shape[1] == 2:         # meshio keeps 2D points as (n, 2)
            points = np.column_stack([points, np.zeros(len(points))])
        if len({len(f) for f in faces}) == 1:
            faces = np.asarray(faces)
        return points, faces
    raise SceneError("vertices", "must be vertices and faces, or a mesh object with vertices and faces "
                                 f"(trimesh) or points and cells (meshio), got {type(obj).__name__}")


def box(**params) -> Box:
    """A box; see :class:`Box`."""
    return Box(**params)


SEED_SURFACE = "exp(-x*x - y*y) * cos(0.5*(x*x + y*y))"


def _params(value, key: str = "params") -> dict:
    if not isinstance(value, dict):
        raise SceneError(key, f"must be a table of name = number, got {value!r}")
    return {name: number(v, f"{key}.{name}") for name, v in value.items()}


def _function(spec, variables, params, key):
    """A vectorised function of ``variables`` from a whitelisted expression or a callable."""
    return as_function(spec, variables, params, key)


def _heights(function, key, variables, arrays):
    return evaluate_finite(function, key, **dict(zip(variables, arrays)))


@dataclass(frozen=True)
class Rescaled:
    """The formula of a shape scaled by ``2 ** k`` (:func:`svgfacets.units.scaled`):
    ``2 ** k * f(...)``, with the variables that are lengths (``lengths``: a
    surface's x and y, not a parametric surface's u and v) divided by
    ``2 ** k`` first, so that ``f`` sees the numbers it was written for
    (and an error names them). It is called as any function a shape is
    given: the arrays positionally, in the order of ``variables``, then the
    parameters, which ``f`` already holds."""

    function: Callable
    variables: tuple
    lengths: tuple
    k: int
    key: str

    def __call__(self, *arrays, **params):
        given = {name: np.ldexp(a, -self.k) if name in self.lengths else a for name, a in zip(self.variables, arrays)}
        return np.ldexp(evaluate_finite(self.function, self.key, **given), self.k)


def _rescaled(shape, name: str, variables: tuple, lengths: tuple, k: int) -> Rescaled:
    return Rescaled(as_function(getattr(shape, name), variables, shape.params, name), variables, lengths, k, name)


@dataclass(frozen=True)
class Surface(Shape):
    """A height field ``z = f(x, y)`` over a rectangle, two-sided.

    ``z`` is an expression in ``x``, ``y`` and the names of ``params``
    (scene files: a whitelisted string, never Python's eval), or any
    vectorised callable in the API. ``resolution = [nx, ny]`` cells.
    """

    z: Formula | Callable = SEED_SURFACE
    x: Annotated[Vec2, LENGTH] = (-2.0, 2.0)
    y: Annotated[Vec2, LENGTH] = (-2.0, 2.0)
    resolution: Annotated[tuple[int, int], Bounds(1)] = (60, 60)
    params: dict[str, float] | None = None

    closed = False
    convex = False

    def __post_init__(self):
        self._check_common()
        for name in ("x", "y"):
            low, high = vector(getattr(self, name), name, 2, magnitude=MAX_COORDINATE)
            if not high > low:
                raise SceneError(name, f"must be [min, max] with max > min, got [{low}, {high}]")
            self._set(name, (low, high))
        self._set("resolution", checked(self, "resolution"))
        self._set("params", _params(self.params or {}))
        check_budget("resolution", self.facet_count())
        if _is_array(self.z):
            raise SceneError("z", 'must be a formula of x and y or a function; heights from data are kind = "grid" '
                                  '(svgfacets.grid, or svgfacets.surface with an array z)')
        _function(self.z, ("x", "y"), self.params, "z")      # refuse a bad expression now
        self._check_place()

    def _scaled_fields(self, k):
        return {"z": _rescaled(self, "z", ("x", "y"), ("x", "y"), k)}

    def facet_count(self) -> int:
        return self.resolution[0] * self.resolution[1]

    # Values on the grid, as numpy's meshgrid and matplotlib's plot_surface lay
    # them out: row j is y_j, column i is x_i; (ny + 1, nx + 1) at the
    # vertices, (ny, nx) per cell; a flat list is those rows one after another.

    def vertex_count(self) -> int:
        return (self.resolution[0] + 1) * (self.resolution[1] + 1)

    def check_values(self, facets=None, vertices=None) -> None:
        nx, ny = self.resolution
        if self._values is not None and self._values.ndim == 2:
            if self._values.shape not in ((ny + 1, nx + 1), (ny, nx)):
                raise SceneError("values", f"must be rows of shape ({ny + 1}, {nx + 1}) (one per vertex: "
                                           f"a row per y, a column per x) or ({ny}, {nx}) (one per cell), "
                                           f"got {self._values.shape}")
            return
        super().check_values(facets, vertices)

    def facet_vertices(self) -> np.ndarray:
        nx, ny = self.resolution
        i, j = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")     # the facets' order: x major
        corner = (j * (nx + 1) + i).ravel()
        return np.stack([corner, corner + 1, corner + nx + 2, corner + nx + 1], axis=1)

    def _facet_order(self, values):
        nx, ny = self.resolution
        return values.reshape(ny, nx).T.ravel()

    def for_zoom(self, zoom, light):
        if self.tolerance is None:
            return self
        # A chord of length h on a curve of curvature k (<= |f''|) misses it
        # by k h^2 / 8: half the tolerance to each direction of the grid.
        fx, fy = _second_derivatives(_function(self.z, ("x", "y"), self.params, "z"), self.x, self.y)
        counts = [_cells(span, curvature, self.tolerance / 2 / zoom)
                  for span, curvature in ((self.x[1] - self.x[0], fx), (self.y[1] - self.y[0], fy))]
        return replace(self, resolution=tuple(counts), tolerance=None, shading_tolerance=None)

    def extent(self) -> float:
        return float(max(map(abs, self.x + self.y)))

    def corners(self) -> np.ndarray:
        nx, ny = self.resolution
        gx, gy = np.meshgrid(np.linspace(*self.x, nx + 1), np.linspace(*self.y, ny + 1), indexing="ij")
        gz = _heights(_function(self.z, ("x", "y"), self.params, "z"), "z", ("x", "y"), (gx, gy))
        grid = np.stack([gx, gy, np.broadcast_to(gz, gx.shape)], axis=-1)
        quads = np.empty((nx, ny, 4, 3))
        quads[:, :, 0], quads[:, :, 1] = grid[:-1, :-1], grid[1:, :-1]
        quads[:, :, 2], quads[:, :, 3] = grid[1:, 1:], grid[:-1, 1:]
        return place(quads.reshape(-1, 4, 3), self.center, self.rotate)


@dataclass(frozen=True)
class Revolution(Shape):
    """A surface of revolution ``z = f(r)``, ``r = sqrt(x^2 + y^2)``, over a
    disc of ``radius``; ``steps = [around, along]``; two-sided."""

    z: Formula | Callable = "exp(-r*r) * cos(0.5*r*r)"
    radius: PositiveLength = 2.0
    steps: tuple[Annotated[int, Bounds(3)], Annotated[int, Bounds(1)]] = (96, 40)     # [around, along]
    params: dict[str, float] | None = None

    closed = False
    convex = False

    def __post_init__(self):
        self._check_common()
        self._set("radius", checked(self, "radius"))
        self._set("steps", checked(self, "steps"))
        self._set("params", _params(self.params or {}))
        check_budget("steps", self.facet_count())
        _function(self.z, ("r",), self.params, "z")
        self._check_place()

    def _scaled_fields(self, k):
        return {"z": _rescaled(self, "z", ("r",), ("r",), k)}

    def facet_count(self) -> int:
        return self.steps[0] * self.steps[1]

    def for_zoom(self, zoom, light):
        if self.tolerance is None:
            return self
        function = _function(self.z, ("r",), self.params, "z")
        r = np.linspace(0.0, self.radius, 2001)
        z = np.broadcast_to(_heights(function, "z", ("r",), (r,)), r.shape)
        curvature = float(np.abs(np.diff(z, 2)).max() / (r[1] - r[0]) ** 2) if len(r) > 2 else 0.0
        along = _cells(self.radius, curvature, self.tolerance / 2 / zoom)
        around = steps_for(self.radius * zoom, self.tolerance / 2)
        return replace(self, steps=(around, along), tolerance=None, shading_tolerance=None)

    def extent(self) -> float:
        return self.radius

    def corners(self) -> np.ndarray:
        around, along = self.steps
        r = np.linspace(0.0, self.radius, along + 1)
        z = np.broadcast_to(_heights(_function(self.z, ("r",), self.params, "z"), "z", ("r",), (r,)), r.shape)
        return place(turn(np.column_stack([r, z]), around).reshape(-1, 4, 3), self.center, self.rotate)


# --------------------------------------------------------------------------
# Surfaces from data, parametric surfaces and Bezier patches: vertex grids
# (svgfacets.grids) whose coinciding border vertices are welded.

#: Rows of numbers in a scene file (``nan`` is a TOML float).
Rows = tuple[tuple[float, ...], ...]
NUMBERS = (int, float, np.integer, np.floating)


def _is_array(value) -> bool:
    """A numpy array or a list of numbers or rows, as opposed to a formula or a function."""
    return isinstance(value, (np.ndarray, list, tuple))


def _table(value, key: str) -> np.ndarray:
    """``(m, n) float``: rows of numbers (NaN kept, masked entries of a numpy masked array as NaN),
    from a numpy array or lists of rows."""
    value = masks_as_holes(value)
    if isinstance(value, np.ndarray):
        if value.dtype.kind not in "iuf":
            raise SceneError(key, f"must hold numbers, got an array of {value.dtype}")
        if value.ndim != 2:
            raise SceneError(key, f"must be a 2D array (rows of numbers), got shape {value.shape}")
        array = value.astype(np.float64)
    else:
        if isinstance(value, (str, bytes, dict)) or not hasattr(value, "__len__"):
            raise SceneError(key, f"must be rows of numbers such as [[0, 1], [1, 2]], got {_show(value)}")
        rows = list(value)
        for i, row in enumerate(rows):
            if isinstance(row, (str, bytes, dict)) or not hasattr(row, "__len__"):
                raise SceneError(f"{key}[{i}]", f"must be a row (a list of numbers), got {_show(row)}")
            if len(row) != len(rows[0]):
                raise SceneError(key, f"has ragged rows: row {i} has {len(row)} numbers, row 0 has "
                                      f"{len(rows[0])} (every row must have as many)")
            bad = next((j for j, item in enumerate(row)
                        if isinstance(item, (bool, np.bool_)) or not isinstance(item, NUMBERS)), None)
            if bad is not None:
                raise SceneError(f"{key}[{i}][{bad}]", f"must be a number (nan for a missing one), got {_show(row[bad])}")
        array = np.array(rows, dtype=np.float64).reshape(len(rows), len(rows[0]) if rows else 0)
    infinite = np.isinf(array)
    if infinite.any():
        i, j = np.argwhere(infinite)[0]
        raise SceneError(f"{key}[{i}][{j}]", f"must be a finite number or nan (a hole), got {array[i, j]}")
    big = np.abs(np.nan_to_num(array)) > MAX_COORDINATE
    if big.any():
        i, j = np.argwhere(big)[0]
        raise SceneError(f"{key}[{i}][{j}]", f"must lie between -{MAX_COORDINATE:g} and {MAX_COORDINATE:g}, "
                                             f"got {array[i, j]:g}")
    return array


def _axis(value, key: str, along: str, count: int, shape: tuple) -> np.ndarray:
    """One coordinate of a grid's vertices, ``(m, n) float``, from ``x`` or ``y`` as given.

    ``along`` is ``"columns"`` (x: ``x[j]`` for ``z[i][j]``) or ``"rows"``
    (y: ``y[i]``); ``count`` is how many of them z has.
    """
    if value is None:
        values = np.arange(count, dtype=np.float64)
    elif _is_array(value) and len(value) and all(_is_array(row) for row in value):
        array = _table(value, key)
        if array.shape != shape:
            raise SceneError(key, f"is {array.shape[0]} x {array.shape[1]} but z is {shape[0]} x {shape[1]}: "
                                  "a 2D x or y gives a coordinate per value of z")
        return array
    elif isinstance(value, np.ndarray) and value.ndim != 1:
        raise SceneError(key, f"must be a 1D or 2D array, got shape {value.shape}")
    else:
        value = no_masks(value, key)
        if isinstance(value, np.ndarray):
            value = value.tolist() if value.dtype.kind in "iuf" else list(value)
        if isinstance(value, (str, bytes, dict)) or not hasattr(value, "__len__"):
            raise SceneError(key, f"must be a list of numbers, [min, max], or rows of numbers, got {_show(value)}")
        values = np.array([number(v, f"{key}[{i}]", magnitude=MAX_COORDINATE) for i, v in enumerate(value)],
                          dtype=np.float64)
        if len(values) == 2 and count != 2:
            values = np.linspace(values[0], values[1], count)      # [min, max], spread evenly
        elif len(values) != count:
            raise SceneError(key, f"has {len(values)} values but z has {count} {along}: give one per "
                                  f"{along[:-1]} (z[i][j] lies at x[j], y[i]), [min, max], or a 2D array of z's shape")
    return np.broadcast_to(values[None, :] if along == "columns" else values[:, None], shape)


def _welded(points: np.ndarray) -> np.ndarray:
    """``points (p, m, n, 3)`` with coinciding border vertices welded, within
    the relative tolerance (:data:`svgfacets.geometry.RELATIVE_TOLERANCE`) of their span."""
    finite = points[np.all(np.isfinite(points), axis=-1)]
    span = float(np.ptp(finite, axis=0).max()) if len(finite) else 0.0
    return grids.weld(points, RELATIVE_TOLERANCE * (span or 1.0))


def _grid_pieces(shape, points: np.ndarray, key: str) -> None:
    """Welded ``points (p, m, n, 3)`` into the shape's facets: its complete cells, each
    kept when planar and convex (a mesh face's rule), else cut into two triangles (:func:`svgfacets.grids.pieces`)."""
    points = _welded(points)
    vertices, faces = grids.cells(points)
    check_budget(key, len(faces))
    pieces, split = grids.pieces(vertices, faces)
    check_budget(key, len(pieces))
    shape._set("_points", points)
    shape._set("_vertices", vertices)
    shape._set("_pieces", pieces)
    shape._set("split_cells", split)


def _grid_corners(shape) -> np.ndarray:
    return place(shape._vertices[shape._pieces], shape.center, shape.rotate)


def _extent(points: np.ndarray) -> float:
    finite = points[np.all(np.isfinite(points), axis=-1)]
    return float(np.abs(finite).max()) or 1.0


class _OnGrid:
    """``values`` on a vertex grid (grid, parametric and Bezier surfaces): one per
    vertex of the grid or one per cell, as laid out by :meth:`_layout`; a cell cut
    into two triangles gives both its value. NaN is accepted where no facet uses
    it (at a hole), refused elsewhere."""

    value_holes = True

    def _layout(self, values: np.ndarray) -> np.ndarray:
        """Values as the user lays them out -> ``(p, m, n)`` or ``(p, m - 1, n - 1)`` of ``_points``."""
        p, m, n, _ = self._points.shape
        return values.reshape(p, m, n) if values.size == p * m * n else values.reshape(p, m - 1, n - 1)

    def _shapes(self) -> tuple[tuple, tuple]:
        """The 2D layouts accepted: one value per vertex, one per cell (``None``: flat lists only)."""
        return None, None

    def vertex_count(self) -> int:
        p, m, n, _ = self._points.shape
        return p * m * n

    def value_facet_count(self) -> int:
        p, m, n, _ = self._points.shape
        return p * (m - 1) * (n - 1)

    def facet_vertices(self) -> np.ndarray:
        return self._pieces

    def facet_count(self) -> int:
        return len(self._pieces)

    def extent(self) -> float:
        return _extent(self._points)

    def corners(self) -> np.ndarray:
        return _grid_corners(self)

    def check_values(self, facets=None, vertices=None) -> None:
        if self._values is not None and self._values.ndim == 2:
            each, cell = self._shapes()
            if each is None:
                raise SceneError("values", f"must be a flat list for a {self.kind} ({self.vertex_count():,} per "
                                           f"vertex or {self.value_facet_count():,} per cell, patch by patch), "
                                           f"got rows of shape {self._values.shape}")
            if self._values.shape not in (each, cell):
                raise SceneError("values", f"must be rows of shape {each} (one per vertex) or {cell} (one per "
                                           f"cell), got {self._values.shape}")
        else:
            Shape.check_values(self, facets, vertices)
        if self._values is not None and np.isnan(self.facet_values(None)).any():
            raise SceneError("values", "is nan (or masked) where the surface is drawn (nan and masked values are only for its holes)")

    def _vertex_order(self, values):
        return self._layout(values).ravel()

    def _facet_order(self, values):
        p, m, n, _ = self._points.shape
        k = self._pieces
        i, j = (k // n) % m, k % n          # a cell's pieces touch its corner (i, j) row and column, no lower
        cell = (k[:, 0] // (m * n)) * (m - 1) * (n - 1) + i.min(axis=1) * (n - 1) + j.min(axis=1)
        return self._layout(values).ravel()[cell]


@dataclass(frozen=True)
class Grid(_OnGrid, Shape):
    """A surface from data: heights ``z`` on a grid, two-sided; ``z[i][j]`` lies at ``(x[j], y[i])``.

    The convention of ``numpy.meshgrid(x, y)`` (its default indexing) and of
    matplotlib's ``plot_surface(X, Y, Z)``: rows of ``z`` follow ``y``, its
    columns follow ``x``. ``x`` and ``y`` are each 1D (one value per column,
    or per row, of ``z``; or ``[min, max]``, spread evenly; left out, the
    column or row numbers 0, 1, 2, ...) or 2D of ``z``'s shape (any grid of
    points, as ``plot_surface`` takes). A NaN in ``z`` (or in a 2D ``x`` or
    ``y``) is a missing vertex: the cells that touch it are left out, a hole.
    Border vertices that coincide (a grid that wraps around) are welded.
    """

    z: (Annotated[Rows, Meaning("rows of heights: z[i][j] lies at (x[j], y[i]); nan leaves a hole"), LENGTH]
        | np.ndarray | None) = None
    x: (Annotated[tuple[float, ...], Meaning("one x per column of z, or [min, max] spread evenly"), LENGTH]
        | Annotated[Rows, Meaning("an x per value of z"), LENGTH] | np.ndarray | None) = None
    y: (Annotated[tuple[float, ...], Meaning("one y per row of z, or [min, max] spread evenly"), LENGTH]
        | Annotated[Rows, Meaning("a y per value of z"), LENGTH] | np.ndarray | None) = None

    closed = False
    convex = False

    def __post_init__(self):
        self._check_common()
        if self.z is None or (_is_array(self.z) and len(self.z) == 0):
            raise SceneError("z", 'is missing: give z = [[...], ...] rows of heights (or data = "file.npy" or "file.csv")')
        heights = _table(self.z, "z")
        rows, columns = heights.shape
        if rows < 2 or columns < 2:
            raise SceneError("z", f"must have at least 2 rows of 2 numbers (one cell), got {rows} x {columns}")
        check_budget("z", (rows - 1) * (columns - 1))
        xs = _axis(self.x, "x", "columns", columns, heights.shape)
        ys = _axis(self.y, "y", "rows", rows, heights.shape)
        # u along x (columns), v along y (rows): cell normals follow dP/dx x dP/dy, upwards.
        points = np.stack([xs, ys, heights], axis=-1).transpose(1, 0, 2)[None]
        missing = ~np.all(np.isfinite(points), axis=-1)
        points[missing] = np.nan
        cells = grids.complete_cells(points)
        if cells == 0:
            raise SceneError("z", "has no cell whose four corners are numbers (each touches a nan), so nothing is "
                                  "left to draw")
        self._set("z", tuple(map(tuple, heights.tolist())))
        for name, value in (("x", self.x), ("y", self.y)):
            if isinstance(value, np.ndarray) or (_is_array(value) and len(value) and _is_array(value[0])):
                array = np.asarray(value, dtype=np.float64)
                self._set(name, tuple(map(tuple, array.tolist())) if array.ndim == 2 else tuple(array.tolist()))
            elif value is not None:
                self._set(name, tuple(float(v) for v in value))
        _grid_pieces(self, points, "z")
        self._check_place()

    def _scaled_fields(self, k):
        rows, columns = len(self.z), len(self.z[0])       # left out, x and y are the column and row numbers
        return {name: tuple(np.ldexp(np.arange(count, dtype=np.float64), k).tolist())
                for name, count in (("x", columns), ("y", rows)) if getattr(self, name) is None}

    def _shapes(self):
        rows, columns = len(self.z), len(self.z[0])
        return (rows, columns), (rows - 1, columns - 1)

    def _layout(self, values):
        _, m, n, _ = self._points.shape          # m columns of z (x), n rows (y)
        rows = values.reshape((n, m) if values.size == m * n else (n - 1, m - 1))
        return rows.T[None]

    @property
    def lattice(self) -> heightfield.Lattice | None:
        """The lattice when the grid is a height field over one (1D monotone ``x`` and ``y``,
        however given), which orders it without pair tests (:mod:`svgfacets.heightfield`); else ``None``."""
        return heightfield.lattice(self._points, self._pieces)


#: ``[start, end]`` of a parameter: numbers, or formulas of the params such as ``"2*pi"``.
Span = tuple[float | Formula, float | Formula]


def _span(value, key: str, params: dict) -> tuple[float, float]:
    """``[start, end]`` with end > start; each a number or a formula of the params only."""
    start, end = formula_ends(value, key, params)
    if not end > start:
        raise SceneError(key, f"must be [start, end] with end > start, got [{start:g}, {end:g}]")
    return start, end


@dataclass(frozen=True)
class Parametric(_OnGrid, Shape):
    """A parametric surface ``(x(u, v), y(u, v), z(u, v))`` over ``u`` and ``v`` ranges, two-sided.

    ``x``, ``y`` and ``z`` are formulas of ``u``, ``v`` and the ``params``
    (scene files: whitelisted strings, never Python's eval), or vectorised
    callables ``f(u, v, **params)`` in the API. ``u = [start, end]`` and
    ``v = [start, end]`` (numbers, or formulas of the params such as
    ``"2*pi"``) are cut into ``resolution = [nu, nv]`` cells, ends included.
    Where the parameter wraps (a torus at ``u = 0`` and ``2 pi``, a Moebius
    strip, whose ends meet reversed) or a row collapses to a point (a pole),
    the border vertices that coincide are welded, so the mesh has no crack;
    cells that collapse become triangles or are dropped (zero area).
    The default is a torus.
    """

    x: Formula | Callable = "(1 + 0.4*cos(v)) * cos(u)"
    y: Formula | Callable = "(1 + 0.4*cos(v)) * sin(u)"
    z: Formula | Callable = "0.4*sin(v)"
    u: Span = (0.0, "2*pi")
    v: Span = (0.0, "2*pi")
    resolution: Annotated[tuple[int, int], Bounds(1)] = (48, 24)
    params: dict[str, float] | None = None

    closed = False
    convex = False
    auto_unlit = "ambient"      # a closed or folded surface, like a mesh: no holes cut into its silhouette

    def __post_init__(self):
        self._check_common()
        self._set("params", _params(self.params or {}))
        for name in ("x", "y", "z"):
            if _is_array(getattr(self, name)):
                raise SceneError(name, "must be a formula of u and v or a function f(u, v); for arrays of points "
                                       "use svgfacets.grid(x=X, y=Y, z=Z) (or parametric() with three arrays)")
        spans = [_span(getattr(self, name), name, self.params) for name in ("u", "v")]
        self._set("resolution", checked(self, "resolution"))
        check_budget("resolution", self.resolution[0] * self.resolution[1])
        functions = [as_function(getattr(self, name), ("u", "v"), self.params, name) for name in ("x", "y", "z")]
        nu, nv = self.resolution
        u, v = np.meshgrid(np.linspace(*spans[0], nu + 1), np.linspace(*spans[1], nv + 1), indexing="ij")
        points = np.stack([evaluate_finite(f, name, u=u, v=v) for f, name in zip(functions, "xyz")], axis=-1)
        big = np.abs(points) > MAX_COORDINATE
        if big.any():
            at = np.argwhere(big)[0]
            raise SceneError("xyz"[at[2]], f"gives {points[tuple(at)]:g} at u={u[at[0], at[1]]:g}, v={v[at[0], at[1]]:g}: "
                                           f"it must lie between -{MAX_COORDINATE:g} and {MAX_COORDINATE:g}")
        _grid_pieces(self, points[None], "resolution")
        self._check_place()

    def _scaled_fields(self, k):
        return {name: _rescaled(self, name, ("u", "v"), (), k) for name in ("x", "y", "z")}

    def _shapes(self):
        nu, nv = self.resolution
        return (nu + 1, nv + 1), (nu, nv)


#: Bezier models shipped with the package (``model = "teapot"``).
MODELS = ("teapot",)


def _control_points(patches, vertices) -> np.ndarray:
    """``(p, 4, 4, 3) float``: 16 points per patch, or 16 indices into ``vertices``."""
    if vertices is not None:
        try:
            points = np.asarray(vertices, dtype=np.float64)
        except (TypeError, ValueError):
            raise SceneError("vertices", "must be a list of [x, y, z] points") from None
        if points.ndim != 2 or points.shape[1] != 3 or not len(points):
            raise SceneError("vertices", "must be a list of [x, y, z] points")
        if not np.all(np.isfinite(points)) or np.abs(points).max() > MAX_COORDINATE:
            raise SceneError("vertices", f"must be finite numbers between -{MAX_COORDINATE:g} and {MAX_COORDINATE:g}")
    if patches is None or isinstance(patches, (str, bytes, dict)) or not hasattr(patches, "__len__") or not len(patches):
        raise SceneError("patches", "must be a list of patches: each 16 [x, y, z] control points, or 16 indices "
                                    "into vertices (rows of 4 along u)")
    if isinstance(patches, np.ndarray):
        if vertices is None and patches.ndim == 4:          # (p, 4, 4, 3)
            patches = patches.reshape(len(patches), 16, -1)
        patches = patches.tolist()
    control = []
    for k, patch in enumerate(patches):
        where = f"patches[{k}]"
        if isinstance(patch, (str, bytes, dict)) or not hasattr(patch, "__len__") or len(patch) != 16:
            what = "vertex indices" if vertices is not None else "[x, y, z] control points"
            got = f"{len(patch)} items" if hasattr(patch, "__len__") and not isinstance(patch, (str, dict)) else _show(patch)
            raise SceneError(where, f"must be 16 {what} (rows of 4 along u), got {got}")
        if vertices is None:
            control.append([vector(p, f"{where}[{i}]", 3, magnitude=MAX_COORDINATE) for i, p in enumerate(patch)])
        else:
            control.append(points[[number(i, f"{where}[{j}]", integer=True, low=0, high=len(points) - 1)
                                   for j, i in enumerate(patch)]])
    return np.asarray(control, dtype=np.float64).reshape(-1, 4, 4, 3)


@dataclass(frozen=True)
class Bezier(_OnGrid, Shape):
    """Bicubic Bezier patches, two-sided, each cut into ``resolution = [nu, nv]`` cells.

    ``patches``: each 16 ``[x, y, z]`` control points, or, with
    ``vertices``, 16 indices into them (counted from 0), in rows of 4 along
    ``u``: point ``4 i + j`` is ``P[i][j]`` of
    ``S(u, v) = sum B_i(u) B_j(v) P[i][j]``. ``model = "teapot"`` takes the
    Utah teapot's 32 patches (:mod:`svgfacets.teapot_data`) instead. Patch edges
    and degenerate corners that coincide are welded; collapsed cells become
    triangles or are dropped.
    """

    patches: (Annotated[tuple[tuple[Vec3, ...], ...], Meaning("patches of 16 [x, y, z] control points")]
              | Annotated[tuple[tuple[int, ...], ...], Meaning("patches of 16 indices into vertices, from 0")]
              | np.ndarray | None) = None
    vertices: tuple[Vec3, ...] | np.ndarray | None = None
    model: Literal[MODELS] | None = None
    resolution: Annotated[tuple[int, int], Bounds(1)] = (8, 8)

    closed = False
    convex = False
    auto_unlit = "ambient"

    def __post_init__(self):
        self._check_common()
        self._set("resolution", checked(self, "resolution"))
        if self.model is not None:
            choice(self.model, "model", MODELS)
            for name in ("patches", "vertices"):
                value = getattr(self, name)
                if value is not None and not (_is_array(value) and len(value) == 0):
                    raise SceneError(name, "cannot be given with model (the model holds the patches)")
            control = teapot_data.VERTICES[teapot_data.PATCHES].reshape(-1, 4, 4, 3)
        else:
            control = _control_points(self.patches, self.vertices)
            self._set("patches", tuple(tuple(map(tuple, p)) for p in control.reshape(-1, 16, 3).tolist())
                      if self.vertices is None else tuple(tuple(int(i) for i in p) for p in self.patches))
            if self.vertices is not None:
                self._set("vertices", tuple(map(tuple, np.asarray(self.vertices, dtype=np.float64).tolist())))
        self._set("_control", control)
        check_budget("resolution", len(control) * self.resolution[0] * self.resolution[1])
        _grid_pieces(self, grids.bezier_points(control, self.resolution), "resolution")
        self._check_place()

    def _scaled_fields(self, k):
        if self.vertices is not None:             # the patches are indices into them
            return {"vertices": np.ldexp(np.asarray(self.vertices, dtype=np.float64), k)}
        return {"model": None, "patches": np.ldexp(self._control, k)}


KINDS = {"sphere": Sphere, "torus": Torus, "box": Box, "mesh": Mesh, "surface": Surface,
         "revolution": Revolution, "revolve": Revolve, "lampshade": Lampshade, "pyramids": Pyramids,
         "grid": Grid, "parametric": Parametric, "bezier": Bezier}


def sphere(**params) -> Sphere:
    """A sphere; see :class:`Sphere` for the parameters."""
    return Sphere(**params)


def torus(**params) -> Torus:
    """A torus; see :class:`Torus` for the parameters."""
    return Torus(**params)


def surface(**params) -> Surface | Grid:
    """A height field: ``z = f(x, y)`` from a formula or a function (:class:`Surface`),
    or heights from data, ``z`` an array or ``data`` a file (:class:`Grid`, as :func:`grid`)."""
    if "data" in params or _is_array(params.get("z")):
        return grid(**params)
    return Surface(**params)


def grid(data=None, **params) -> Grid:
    """A surface from data; see :class:`Grid`. ``data``: a ``.npy`` or ``.csv``
    file of ``z`` (:func:`svgfacets.datafile.read_grid`) instead of ``z``."""
    for name in ("resolution", "params"):
        if name in params:
            raise SceneError(name, "is for a formula z; heights from data have their own cells")
    if data is not None:
        if "z" in params:
            raise SceneError("z", "cannot be given with data (the file holds z)")
        params["z"] = datafile.read_grid(data, "data")
    unknown_keys(params, [f.name for f in fields(Grid)], "")
    return Grid(**params)


def parametric(**params) -> Parametric | Grid:
    """A parametric surface; see :class:`Parametric`. With ``x``, ``y`` and
    ``z`` all arrays (the vertex grid itself, ``(m, n)`` each), a :class:`Grid` of those points."""
    if all(_is_array(params.get(name)) for name in "xyz"):
        for name in ("u", "v", "resolution", "params"):
            if name in params:
                raise SceneError(name, "is for formulas or functions; arrays of points are the grid itself")
        return Grid(**params)
    return Parametric(**params)


def bezier(**params) -> Bezier:
    """Bicubic Bezier patches; see :class:`Bezier`."""
    return Bezier(**params)


def teapot(**params) -> Bezier:
    """The Utah teapot: ``Bezier(model="teapot", resolution=(8, 8), ...)``."""
    return Bezier(model="teapot", **params)


def revolution(**params) -> Revolution:
    """A surface of revolution z = f(r); see :class:`Revolution`."""
    return Revolution(**params)


def revolve(**params) -> Revolve:
    """A profile turned about z; see :class:`Revolve`."""
    return Revolve(**params)


def lampshade(**params) -> Lampshade:
    """The seed's truncated cone; see :class:`Lampshade`."""
    return Lampshade(**params)


def pyramids(**params) -> Pyramids:
    """The seed's pyramid of pyramids; see :class:`Pyramids` (``colors`` = [lit, unlit])."""
    return Pyramids(**params)


def make(kind: str, params: dict) -> Shape:
    """Build a shape of ``kind`` from a parameter table (scene files)."""
    cls = KINDS[kind]
    unknown_keys(params, [f.name for f in fields(cls)], "")
    return cls(**params)
