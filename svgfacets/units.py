"""Scene units: one exact power-of-two rescale that brings a scene's scale near 1.

A scene may be drawn at any scale: a sphere of radius 1e-200 on a ground
of 2.5e-200, with the fitted camera (or a zoom of 1e200 px per unit),
gives the picture of the sphere of radius 1. Floats do not make that
automatic: the area of a facet 1e-200 wide is 1e-400, which underflows
to 0 (every facet would be dropped as of zero area), and at 1e200 the
squares of coordinates overflow. So :func:`normalised`, the renderer's
first step (:func:`svgfacets.frame.prepare`), multiplies every number in
scene units by one power of two, ``2 ** -k``, before anything else is
computed from them:

- the fields marked :data:`~svgfacets.validate.LENGTH` (coordinates,
  lengths: shapes' centres, radii, vertices, grids, a surface's x and y
  ranges, the ground's corners and height, the lines' points, the labels'
  and points' anchors, the axes' origin, length, range and ticks, the
  camera's distance and target), by ``2 ** -k``;
- the camera's ``zoom`` (px per unit, :data:`~svgfacets.validate.PER_LENGTH`),
  by ``2 ** k``;
- a formula in scene units (a surface's ``z``, a surface of revolution's,
  a parametric surface's ``x``, ``y`` and ``z``) is wrapped to take and give
  the scaled numbers (:class:`svgfacets.shapes.Rescaled`); a curve becomes
  its samples, the teapot its patches, a grid's column and row numbers (its
  ``x`` and ``y`` left out) numbers given.

What is not in scene units stays: px (the canvas, the camera's origin,
widths, sizes, tolerances), angles, the light's direction (a direction)
and values (a colour range, the values of colour by value, which for
``color_by = "x"``, ``"y"`` or ``"z"`` the frame turns back into the
scene's own numbers, :attr:`svgfacets.frame.Frame.scale_exponent`, as the
axes do for their tick labels).

A power of two keeps every float's mantissa: the scaled numbers are
exactly the given ones times ``2 ** -k`` (while neither underflows), so a
scene scaled by ``2 ** j`` draws, with the zoom fitted, the very bytes of
the unscaled one. Scenes whose scale lies within ``2 ** +-BAND`` (5.4e-20
to 1.8e19) are not touched (``k = 0``: their output is what it always
was); others are brought to a scale in ``[0.5, 1)``.

The scale is the largest magnitude in scene units: of each shape's size
and centre, the ground, the marks and a perspective camera's distance and
target. Too small a scale, where floats lose the digits of the scene's
details, is refused (:data:`SMALLEST_SCALE`), as numbers beyond
:data:`~svgfacets.validate.MAX_COORDINATE` are when they are read, and so
is a given zoom that puts the scene's points beyond ``10 ** MAX_PX_POWER``
px from the screen's origin.
"""

from __future__ import annotations

import math
from dataclasses import fields, replace

import numpy as np

from .validate import MAX_COORDINATE, SceneError, field_unit

#: Scenes whose scale lies in ``[2 ** -BAND, 2 ** BAND)`` (5.4e-20 to 1.8e19,
#: around the bound of 1e12 that every number once had) are drawn as they are.
BAND = 64

#: How far (px) from the screen's origin a given zoom may put the scene's
#: points (and how near at least), as a power of ten: what the pipeline
#: computes in px before it clamps to :data:`svgfacets.frame.GUARD` stays
#: finite (measured: overflows from about 1e140 px). A fitted zoom fills the
#: canvas.
MAX_PX_POWER = 100

#: The smallest scale a scene may have: a detail 1e-16 of it (what a float's
#: 16 digits tell apart) is then still a normal float (from 2.2e-308 down,
#: floats lose digits).
SMALLEST_SCALE = 1e-290


def times(value, j: int):
    """``value`` times ``2 ** j`` exactly: a number, a tuple of numbers or of tuples of them
    (returned as such), or an array (NaN stays NaN)."""
    if isinstance(value, np.ndarray):
        return np.ldexp(value.astype(np.float64), j)
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return math.ldexp(float(value), j)
    array = np.ldexp(np.asarray(value, dtype=np.float64), j)
    return _tuples(array.tolist())


def _tuples(items):
    return tuple(_tuples(item) for item in items) if isinstance(items, list) else items


def scaled(item, j: int):
    """A shape, ground, camera or mark with every number in scene units times ``2 ** j``
    (``2 ** -j`` for those per unit, the zoom), rebuilt from its fields; ``item`` itself for ``j = 0``.

    The fields marked :class:`~svgfacets.validate.Unit` are scaled, and the
    item's own ``_scaled_fields(j)``, if it has one, gives the changes of the
    others (formulas, a curve's samples, the defaults of a grid's x and y).
    """
    if j == 0:
        return item
    changes = {}
    for f in fields(item):
        unit = field_unit(type(item), f.name)
        value = getattr(item, f.name)
        if unit is not None and value is not None:
            changes[f.name] = times(value, unit.power * j)
    more = getattr(item, "_scaled_fields", None)
    if more is not None:
        changes.update(more(j))
    return replace(item, **changes)


def exponent(scale: float) -> int:
    """The ``k`` of a scene of ``scale``: 0 within ``2 ** +-BAND``, else the one that makes
    ``scale * 2 ** -k`` lie in ``[0.5, 1)``."""
    if scale == 0:
        return 0
    _, e = math.frexp(scale)                    # scale = m 2**e, 0.5 <= m < 1
    return 0 if -BAND < e <= BAND else e


def scale_of(scene) -> tuple[float, str]:
    """The scene's scale, the largest magnitude among its numbers in scene units
    (each shape's size and centre, the ground, the marks, a perspective camera's
    distance and target), and the key of what holds it."""
    found = [(0.0, "")]
    for i, shape in enumerate(scene.shapes):
        found.append((max(shape.extent(), *map(abs, shape.center)), f"shape[{i}]"))
    if scene.ground is not None:
        g = scene.ground
        found.append((max(abs(g.z), float(np.abs(np.asarray(g.corners)).max())), "ground"))
    for mark, key in zip(scene.marks, mark_keys(scene.marks)):
        found.append((mark.magnitude(), key))
    camera = scene.camera
    if camera.projection == "perspective":
        if camera.distance is not None:
            found.append((camera.distance, "camera.distance"))
        if camera.target is not None:
            found.append((max(map(abs, camera.target)), "camera.target"))
    return max(found, key=lambda item: item[0])


def mark_keys(marks) -> list[str]:
    """Each mark's key in a scene file: ``line[0]``, ``point[2]``, ``label[1]``, ``axes``."""
    keys, counts = [], {}
    for mark in marks:
        name = mark.KEY
        keys.append(name if name == "axes" else f"{name}[{counts.get(name, 0)}]")
        counts[name] = counts.get(name, 0) + 1
    return keys


def normalised(scene):
    """``(scene, k)``: the scene with every number in scene units times ``2 ** -k`` (the zoom
    times ``2 ** k``), ``k`` from its scale (:func:`exponent`); the scene itself for ``k = 0``.

    Raises :class:`SceneError` for a scale below :data:`SMALLEST_SCALE`, and
    for a zoom that puts the scene's points more than ``10 ** MAX_PX_POWER`` px
    from the screen's origin (or all within ``10 ** -MAX_PX_POWER``).
    """
    scale, key = scale_of(scene)
    if 0 < scale < SMALLEST_SCALE:
        raise SceneError(key, f"holds the scene's largest coordinate or length, {scale:g}: a scene's scale "
                              f"must be at least {SMALLEST_SCALE:g} (below, floats lose the digits of its details)")
    camera = scene.camera
    if camera.zoom is not None and scale > 0:
        reach = math.log10(camera.zoom) + math.log10(scale)         # px, as a power of ten
        if abs(reach) > MAX_PX_POWER:
            raise SceneError("camera.zoom", f"puts the scene's points up to about 1e{reach:.0f} px from the screen's "
                                            f"origin ({camera.zoom:g} px per unit, coordinates up to {scale:g}): "
                                            f"the zoom must keep that between 1e-{MAX_PX_POWER} and "
                                            f"1e{MAX_PX_POWER} px")
    k = exponent(scale)
    if k == 0:
        return scene, 0
    shapes = tuple(_within(scaled, s, -k, f"shape[{i}]", scale) for i, s in enumerate(scene.shapes))
    ground = None if scene.ground is None else _within(scaled, scene.ground, -k, "ground", scale)
    marks = tuple(_within(scaled, m, -k, key, scale) for m, key in zip(scene.marks, mark_keys(scene.marks)))
    return replace(scene, shapes=shapes, ground=ground, camera=scaled(camera, -k), marks=marks), k


def _within(make, item, j: int, key: str, scale: float):
    """``make(item, j)``, an error (a number in scene units that underflows: far smaller
    than the scene's scale) named at ``key``."""
    try:
        with np.errstate(under="ignore"):
            return make(item, j)
    except SceneError as error:
        raise SceneError(f"{key}.{error.key}", f"{error.message}, once the scene is brought to a scale near 1 "
                                               f"(its largest coordinate or length is {scale:g}: this number is "
                                               "too far from it in scale to be drawn with it)") from None
