"""``prepare(scene) -> Frame``: everything the stages need, derived from the scene once.

The scene is first brought to a scale near 1 by a power of two
(:func:`svgfacets.units.normalised`; a scene of ordinary scale is left as
it is), so that nothing computed from it underflows or overflows, at any
scale; ``scale_exponent`` says by which. A frame holds the tessellated
facets with their normals (two-sided ones turned towards the eye) and ramp
indices, in view space (the world itself for a parallel camera; warped,
after clipping at the near plane, for a perspective one:
:mod:`svgfacets.projection`) and in the world (for the cast shadow), the
ground in view space, the fitted view, the SVG's integer coordinate units
per px, the scene's size (for tolerances), the colour tables and whether
the scene is one closed convex shape. Every stage after it takes the frame
(or plain arrays), never the scene alone, so no value is derived twice.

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
from .geometry import RELATIVE_TOLERANCE, unit_normals
from .lighting import clamped, shade
from .projection import View, fit_view
from . import tolerance, units

#: Screen coordinates are clamped to this many px around the canvas before
#: they become integers (far beyond any canvas; no int64 overflow).
GUARD = 1e12


@dataclass(frozen=True)
class Frame:
    """A scene prepared for drawing.

    Attributes
    ----------
    scene : Scene
        The scene with its tolerances resolved into step counts, every
        number in scene units times ``2 ** -scale_exponent``.
    facets : Facets
        Every facet of nonzero area, normals towards the side seen, shaded,
        in view space (``view.warp``): what the stages order and draw.
    world : Facets
        The same facets in the world, unclipped, with their world normals
        (``facets`` itself for a parallel view): what casts the shadow.
    ground : (k, 3) float or None
        The ground polygon in view space (``None``: no ground, or none of
        it in front of the near plane).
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
    clipped : int
        Perspective: facets with no part (of nonzero area) in front of the near plane.
    ranges : (shapes, 2) float
        Each shape's ``[low, high]`` of colour by value (NaN for the others).
    scale_exponent : int
        ``k``: every number in scene units was divided by ``2 ** k``
        (:func:`svgfacets.units.normalised`; 0 for a scene of ordinary scale).
        Whatever the frame shows as the scene's own numbers (the values of
        colour by x, y or z, the axes' tick labels) is multiplied back by it
        (:meth:`in_scene_units`).
    """

    scene: object
    facets: Facets
    world: Facets
    ground: np.ndarray | None
    view: View
    units: int
    size: float
    palettes: np.ndarray
    tables: np.ndarray
    wire: np.ndarray
    convex: bool
    made: int
    dropped: int
    clipped: int = 0
    ranges: np.ndarray | None = None
    scale_exponent: int = 0

    @property
    def tolerance(self) -> float:
        """The scene-relative tolerance of side-of-plane and zero tests."""
        return RELATIVE_TOLERANCE * self.size

    def in_scene_units(self, values):
        """Coordinates of the frame ``values`` (an array or a number) as the scene gave them."""
        return np.ldexp(values, self.scale_exponent) if self.scale_exponent else values

    def to_units(self, points: np.ndarray) -> np.ndarray:
        """View-space points ``(..., 3)`` -> integer SVG coordinates ``(..., 2)``."""
        return snap(self.view.project(points), self.units)


def prepare(scene) -> Frame:
    """Resolve tolerances, tessellate, fit the view, turn two-sided facets
    towards the eye, shade, and bring the facets into view space: the
    :class:`Frame` every stage draws from."""
    scene, k = units.normalised(scene)
    scene = tolerance.resolve(scene, k)
    size = max([s.extent() for s in scene.shapes], default=1.0)
    world, dropped = tessellate(scene.shapes, size, k)
    view = fit_view(scene, world.corners, k)
    # An open surface is seen from both sides: shade the side facing the eye.
    away = world.two_sided & (view.facing(world.normal, world.corners) < 0)
    normal = np.where(away[:, None], -world.normal, world.normal)
    # Each shape's rule for facets turned away from the light (unlit = "auto").
    clamp = np.array([clamped(scene.light, s) for s in scene.shapes], dtype=bool)[world.shape]
    # Colour by value is lit by ambient and diffuse alone: a specular patch would whiten whole facets.
    specular = np.array([s.color_by is None for s in scene.shapes], dtype=bool)[world.shape]
    world = world.replace(normal=normal, index=shade(normal, scene.light, view.eye_directions(world.corners), clamp,
                                                     specular))
    palette, index, palettes, ranges = color(scene, world, k)
    world = world.replace(palette=palette, index=index)
    facets = in_view(world, away, view, size)
    ground = None
    if scene.ground is not None:
        polygon, kept = view.in_view(scene.ground.polygon()[None])
        ground = polygon[0] if kept[0] else None
    precision = 1 if scene.canvas.precision is None else scene.canvas.precision
    shapes = scene.shapes
    return Frame(
        scene=scene, facets=facets, world=world, ground=ground, view=view, units=10 ** precision, size=size,
        palettes=palettes, tables=hex_tables(palettes) if shapes else None,
        wire=np.array([s.style == "wireframe" for s in shapes], dtype=bool),
        convex=len(shapes) == 1 and shapes[0].convex and shapes[0].closed,
        made=len(world) + dropped, dropped=dropped, clipped=len(world) - len(facets),
        ranges=ranges, scale_exponent=k)


def in_view(world: Facets, away: np.ndarray, view: View, size: float) -> Facets:
    """The world's facets in view space: clipped at the near plane, warped,
    with view-space unit normals (turned as ``away`` turned the world's).

    A parallel view returns ``world`` itself. Parts of zero area (by the
    same rule as :func:`svgfacets.facets.tessellate`) are left out.
    """
    if not view.perspective:
        return world
    corners, kept = view.in_view(world.corners)
    normal, areas = unit_normals(corners)
    normal = np.where(away[kept][:, None], -normal, normal)
    facets = world.take(kept).replace(corners=corners, normal=normal)
    solid = areas > (RELATIVE_TOLERANCE * size) ** 2
    return facets if solid.all() else facets.take(solid)


def keeping(frame: Frame, shapes: np.ndarray) -> Frame:
    """The frame with only the facets of the shapes marked in ``shapes (shapes,) bool``.

    Shape indices, colour tables and the view stay the frame's; ``convex``
    is that of the shapes kept.
    """
    kept = np.flatnonzero(shapes)
    only = frame.scene.shapes[kept[0]] if len(kept) == 1 else None
    facets = frame.facets.take(shapes[frame.facets.shape])
    world = facets if frame.world is frame.facets else frame.world.take(shapes[frame.world.shape])
    return replace(frame, facets=facets, world=world,
                   convex=only is not None and only.convex and only.closed)


def snap(screen: np.ndarray, units: int) -> np.ndarray:
    """Screen px -> integer SVG coordinates (``units`` per px)."""
    return np.rint(np.clip(screen, -GUARD, GUARD) * units).astype(np.int64)
