"""Shapes: small frozen descriptions that tessellate into facet arrays.

``Sphere(...).corners()`` and ``Torus(...).corners()`` return
``(n, 4, 3) float64`` corners; a triangle repeats its last corner. Corners
run counter-clockwise seen from outside, so Newell normals point outwards.
Grids are built by slicing and ``np.roll``; ``tests/test_shapes.py`` checks
that they equal the seed's ``(k + NN + 1) % NNN`` numbering.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from . import colors
from .geometry import place
from .validate import SceneError, check_budget, choice, number, unknown_keys, vector

STYLES = ("shaded", "wireframe")


@dataclass(frozen=True)
class Shape:
    """Fields common to every shape: colour ramp, style and rotation."""

    center: tuple = (0.0, 0.0, 0.0)
    ramp: object = "red"
    style: str = "shaded"
    rotate: tuple = (0.0, 0.0, 0.0)

    closed = True   # back faces can be culled
    convex = True   # visible facets never overlap each other in projection

    def _check_common(self):
        self._set("center", vector(self.center, "center", 3))
        self._set("rotate", vector(self.rotate, "rotate", 3))
        self._set("style", choice(self.style, "style", STYLES))
        if not isinstance(self.ramp, (str, list, tuple)):
            raise SceneError("ramp", f"must be a ramp name or a list of colour stops, got {self.ramp!r}")
        ramp = self.ramp if isinstance(self.ramp, str) else tuple(
            tuple(s) if isinstance(s, list) else s for s in self.ramp)
        self._set("ramp", ramp)
        colors.ramp(ramp)  # validates

    def _set(self, name, value):
        object.__setattr__(self, name, value)

    @property
    def kind(self) -> str:
        return type(self).__name__.lower()

    def colors(self) -> np.ndarray:
        """The shape's ramp, ``(256, 3) uint8``."""
        return colors.ramp(self.ramp)

    def corners(self) -> np.ndarray:  # pragma: no cover - abstract
        raise NotImplementedError

    def facet_count(self) -> int:
        """How many facets ``corners()`` will return (checked before allocating)."""
        raise NotImplementedError  # pragma: no cover

    def extent(self) -> float:
        """A length that bounds the shape's size (for tolerances)."""
        raise NotImplementedError  # pragma: no cover

    def params(self) -> dict:
        return {f.name: getattr(self, f.name) for f in fields(self)}


@dataclass(frozen=True)
class Sphere(Shape):
    """A UV sphere closed at both poles.

    ``meridians`` slices of longitude; along each, ``parallels`` intervals of
    latitude from ``-90 + cap`` to ``90 - cap`` degrees, then a fan of
    triangles to each pole. ``cap`` defaults to half a latitude step, so the
    polar triangles are as tall as half a band.
    """

    radius: float = 1.0
    meridians: int = 150
    parallels: int = 150
    cap: float | None = None

    def __post_init__(self):
        self._check_common()
        self._set("radius", number(self.radius, "radius", low=0, low_open=True))
        self._set("meridians", number(self.meridians, "meridians", low=3, integer=True))
        self._set("parallels", number(self.parallels, "parallels", low=1, integer=True))
        check_budget("meridians", self.facet_count())
        if self.cap is not None:
            self._set("cap", number(self.cap, "cap", low=0, high=45, low_open=False))

    def facet_count(self) -> int:
        return self.meridians * (self.parallels + 2)

    @property
    def cap_degrees(self) -> float:
        return 90.0 / (self.parallels + 1) if self.cap is None else self.cap

    def extent(self) -> float:
        return self.radius

    def corners(self) -> np.ndarray:
        cap = np.deg2rad(self.cap_degrees)
        # seed: lambda from -pi/2 + l in NN steps dl = (pi - 2 l) / NN; phi in steps 2 pi / N
        lat = np.linspace(-np.pi / 2 + cap, np.pi / 2 - cap, self.parallels + 1)
        lon = 2 * np.pi * np.arange(self.meridians) / self.meridians
        ring = np.cos(lat)[None, :]
        grid = self.radius * np.stack(
            [ring * np.cos(lon)[:, None], ring * np.sin(lon)[:, None],
             np.broadcast_to(np.sin(lat)[None, :], (self.meridians, lat.size))], axis=-1)
        east = np.roll(grid, -1, axis=0)          # seed: point (k + NN + 1) % NNN
        count, bands = self.meridians, self.parallels
        corners = np.empty((count * (bands + 2), 4, 3))
        quads = corners[: count * bands].reshape(count, bands, 4, 3)
        quads[:, :, 0], quads[:, :, 1] = grid[:, :-1], east[:, :-1]
        quads[:, :, 2], quads[:, :, 3] = east[:, 1:], grid[:, 1:]
        # seed: the last point of a meridian starts a triangle closing on the north
        # pole; the seed's listing leaves the south cap open, we close it.
        top, bottom = corners[count * bands: count * (bands + 1)], corners[count * (bands + 1):]
        top[:, 0], top[:, 1], top[:, 2:] = grid[:, -1], east[:, -1], [0.0, 0.0, self.radius]
        bottom[:, 0], bottom[:, 1], bottom[:, 2:] = east[:, 0], grid[:, 0], [0.0, 0.0, -self.radius]
        return place(corners, self.center, self.rotate)


@dataclass(frozen=True)
class Torus(Shape):
    """A torus about the z axis: major radius R, tube radius r.

    ``steps = [around the axis, around the tube]``; facet corners are the
    seed's ``k``, ``(k + NN) % NNN``, the diagonal point and ``k + 1`` (the
    seed completes a screen parallelogram; the true fourth grid point keeps
    the facet planar, being an isosceles trapezoid).
    """

    major_radius: float = 1.0
    minor_radius: float = 0.4
    steps: tuple = (96, 48)

    closed = True
    convex = False

    def __post_init__(self):
        self._check_common()
        self._set("major_radius", number(self.major_radius, "major_radius", low=0, low_open=True))
        self._set("minor_radius", number(self.minor_radius, "minor_radius", low=0, low_open=True))
        steps = vector(self.steps, "steps", 2, low=3, integer=True)
        self._set("steps", steps)
        check_budget("steps", self.facet_count())

    def facet_count(self) -> int:
        return self.steps[0] * self.steps[1]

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


KINDS = {"sphere": Sphere, "torus": Torus}


def sphere(**params) -> Sphere:
    """A sphere; see :class:`Sphere` for the parameters."""
    return Sphere(**params)


def torus(**params) -> Torus:
    """A torus; see :class:`Torus` for the parameters."""
    return Torus(**params)


def make(kind: str, params: dict) -> Shape:
    """Build a shape of ``kind`` from a parameter table (scene files)."""
    cls = KINDS[kind]
    unknown_keys(params, [f.name for f in fields(cls)], "")
    return cls(**params)
