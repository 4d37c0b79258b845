"""``prepare(scene) -> Frame``: everything the stages need, derived from the scene once.

A frame holds the tessellated facets with their normals (two-sided ones
turned towards the eye) and ramp indices, the fitted view, the SVG's
integer coordinate units per px, the scene's size (for tolerances), the
colour tables and whether the scene is one closed convex shape. Every stage
after it takes the frame (or plain arrays), never the scene alone, so no
value is derived twice.

>>> import svgfacets
>>> frame = svgfacets.prepare(svgfacets.Scene([svgfacets.sphere(meridians=8, parallels=4)]))
>>> len(frame.facets), frame.units, frame.convex
(48, 10, True)
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .coloring import color, hex_tables
from .facets import Facets, tessellate
from .geometry import RELATIVE_TOLERANCE
from .lighting import clamped, shade
from .projection import View, fit_view
from . import tolerance

#: Screen coordinates are clamped to this many px around the canvas before
#: they become integers (far beyond any canvas; no int64 overflow).
GUARD = 1e12


@dataclass(frozen=True)
class Frame:
    """A scene prepared for drawing.

    Attributes
    ----------
    scene : Scene
        The scene with its tolerances resolved into step counts.
    facets : Facets
        Every facet of nonzero area, normals towards the side seen, shaded.
    view : View
        The fitted projection.
    units : int
        SVG coordinate units per px (``10 ** precision``): coordinates are
        written as integers in a viewBox scaled by it.
    size : float
        The largest shape's extent, the scale of every relative tolerance.
    palettes : (rows, 256, 3) uint8
        The colour tables: a facet's colour is ``palettes[facet.palette,
        facet.index]``. One row per shape coloured by its ramp (row = shape
        when no shape is coloured by value), or by value unlit (its
        colormap), and one per level used by a shape coloured by value lit
        (:mod:`svgfacets.coloring`).
    tables : (rows, 256) str
        The same as ``'#rrggbb'``, formatted once.
    wire : (shapes,) bool
        Shapes drawn as wireframes.
    convex : bool
        One closed convex shape: culling alone orders it.
    made, dropped : int
        Facets tessellated, and of those the zero-area ones left out.
    ranges : (shapes, 2) float
        Each shape's ``[low, high]`` of colour by value (NaN for the others).
    """

    scene: object
    facets: Facets
    view: View
    units: int
    size: float
    palettes: np.ndarray
    tables: np.ndarray
    wire: np.ndarray
    convex: bool
    made: int
    dropped: int
    ranges: np.ndarray | None = None

    @property
    def tolerance(self) -> float:
        """The scene-relative tolerance of side-of-plane and zero tests."""
        return RELATIVE_TOLERANCE * self.size

    def to_units(self, points: np.ndarray) -> np.ndarray:
        """World points ``(..., 3)`` -> integer SVG coordinates ``(..., 2)``."""
        return snap(self.view.project(points), self.units)


def prepare(scene) -> Frame:
    """Resolve tolerances, tessellate, fit the view, turn two-sided facets
    towards the eye and shade: the :class:`Frame` every stage draws from."""
    scene = tolerance.resolve(scene)
    size = max([s.extent() for s in scene.shapes], default=1.0)
    facets, dropped = tessellate(scene.shapes, size)
    view = fit_view(scene, facets.corners)
    # An open surface is seen from both sides: shade the side facing the eye.
    away = facets.two_sided & (facets.normal @ view.eye < 0)
    normal = np.where(away[:, None], -facets.normal, facets.normal)
    # Each shape's rule for facets turned away from the light (unlit = "auto").
    clamp = np.array([clamped(scene.light, s) for s in scene.shapes], dtype=bool)[facets.shape]
    facets = facets.replace(normal=normal, index=shade(normal, scene.light, view.eye, clamp))
    palette, index, palettes, ranges = color(scene, facets)
    facets = facets.replace(palette=palette, index=index)
    precision = 1 if scene.canvas.precision is None else scene.canvas.precision
    shapes = scene.shapes
    return Frame(
        scene=scene, facets=facets, view=view, units=10 ** precision, size=size,
        palettes=palettes, tables=hex_tables(palettes) if shapes else None,
        wire=np.array([s.style == "wireframe" for s in shapes], dtype=bool),
        convex=len(shapes) == 1 and shapes[0].convex and shapes[0].closed,
        made=len(facets) + dropped, dropped=dropped, ranges=ranges)


def keeping(frame: Frame, shapes: np.ndarray) -> Frame:
    """The frame with only the facets of the shapes marked in ``shapes (shapes,) bool``.

    Shape indices, colour tables and the view stay the frame's; ``convex``
    is that of the shapes kept.
    """
    kept = np.flatnonzero(shapes)
    only = frame.scene.shapes[kept[0]] if len(kept) == 1 else None
    return replace(frame, facets=frame.facets.take(shapes[frame.facets.shape]),
                   convex=only is not None and only.convex and only.closed)


def snap(screen: np.ndarray, units: int) -> np.ndarray:
    """Screen px -> integer SVG coordinates (``units`` per px)."""
    return np.rint(np.clip(screen, -GUARD, GUARD) * units).astype(np.int64)
