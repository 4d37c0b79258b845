"""Tolerance mode: step counts and decimals chosen for a tolerance in px.

A shape given ``tolerance`` (px) gets the step counts whose outline stays
within it at the fitted zoom; ``shading_tolerance`` (ramp steps) bounds the
shading jump between neighbours. Unless the canvas sets a precision,
coordinates keep the fewest decimals whose rounding stays within a fifth of
the smallest tolerance. The sphere's counts are measured (its outline is
the hull of its corners, :func:`sphere_outline_error`); other shapes use
their own sagitta or curvature rules (``Shape.for_zoom``).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from .facets import tessellate
from .geometry import place
from .outline import hull
from .projection import View, fit_view
from .shapes import Sphere, steps_for

#: How far (px per unit of the last decimal) rounding moves a corner at most.
ROUNDING = 0.5 * 2 ** 0.5


def resolve(scene, scale_exponent: int = 0):
    """The scene with every tolerance turned into step counts (and a precision).

    The zoom comes from the camera, or from fitting the shapes as given
    (their counts only matter here through the fitted size). The
    tessellation gets what is left of each tolerance once rounding to the
    grid is taken off. (A fifth for the rounding gave the smallest files of
    precisions 0 to 3 in 13 of 14 sphere scenes, tolerances 0.1 to 6 px:
    fewer decimals cost more facets.) ``scale_exponent``: that of a
    normalised scene (:func:`svgfacets.units.normalised`), for errors.
    """
    tolerances = [s.tolerance for s in scene.shapes if s.tolerance is not None]
    if not tolerances and not any(s.shading_tolerance is not None for s in scene.shapes):
        return scene
    canvas = scene.canvas
    if canvas.precision is None and tolerances:
        canvas = replace(canvas, precision=precision_for(min(tolerances)))
    rounding = ROUNDING / 10 ** (1 if canvas.precision is None else canvas.precision)
    view = first_view(scene, scale_exponent)
    shapes = []
    for shape in scene.shapes:
        if shape.tolerance is not None:
            shape = replace(shape, tolerance=max(shape.tolerance - rounding, shape.tolerance / 5))
        if isinstance(shape, Sphere) and shape.tolerance:
            shape = shape.for_zoom(view.zoom, scene.light, sphere_counts(shape, shape.tolerance, view))
        else:
            shape = shape.for_zoom(view.zoom, scene.light)
        shapes.append(shape)
    return scene.replace(shapes=tuple(shapes), canvas=canvas)


def first_view(scene, scale_exponent: int = 0) -> View:
    """The view fitted to the shapes as given, before their tolerances choose counts."""
    size = max([s.extent() for s in scene.shapes], default=1.0)
    return fit_view(scene, tessellate(scene.shapes, size)[0].corners, scale_exponent)


def precision_for(tolerance: float) -> int:
    """The fewest decimals (0 to 3) whose rounding stays within ``tolerance / 5`` px."""
    for precision in range(4):
        if ROUNDING / 10 ** precision <= tolerance / 5:
            return precision
    return 3


def sphere_counts(sphere: Sphere, tolerance: float, view: View) -> tuple[int, int]:
    """The fewest facets whose outline stays within ``tolerance`` px: ``(meridians, parallels)``.

    For each count of meridians from the least the equator's polygon allows,
    the fewest parallels that fit (counting up from half that count, as the
    error rises and falls with how the vertices meet the outline) are taken
    by measuring the outline (:func:`sphere_outline_error`); a count stops
    once it cannot beat the best total found.
    """
    around = steps_for(sphere.radius * view.zoom, tolerance)
    # Measured on views from 30 to 70 degrees: the fewest parallels
    # that fit are 1.05 to 3.7 times half the meridians' rule; start at 1.
    least_along = max(1, around // 2 - 1)
    best = None
    m = around
    while best is None or m * (least_along + 2) < best[0]:
        for p in range(least_along, 4 * m):
            if best is not None and m * (p + 2) >= best[0]:
                break
            if sphere_outline_error(sphere, m, p, view, tolerance) <= tolerance:
                best = (m * (p + 2), m, p)
                break
        m += 1
    return best[1], best[2]


def sphere_outline_error(sphere: Sphere, meridians: int, parallels: int, view: View,
                         within: float | None = None) -> float:
    """How far (px) the outline of a sphere's facets falls inside the true circle.

    The facets of a convex shape project onto the hull of their corners:
    the error is the radius minus the hull's nearest approach to the
    centre. With ``within``, corners deeper than that inside the circle
    are left out of the hull: the answer is exact when it is at most
    ``within`` (the hull's corners all lie outside that depth) and
    above ``within`` otherwise.
    """
    cap = 90.0 / (parallels + 1) if sphere.cap is None else sphere.cap
    profile = sphere.profile(parallels, cap)
    angle = 2 * np.pi * np.arange(meridians) / meridians            # as shapes.turn() turns it
    rings = np.stack([np.cos(angle)[:, None] * profile[None, 1:-1, 0],
                      np.sin(angle)[:, None] * profile[None, 1:-1, 0],
                      np.broadcast_to(profile[None, 1:-1, 1], (meridians, parallels + 1))], axis=-1)
    poles = np.array([[0.0, 0.0, profile[0, 1]], [0.0, 0.0, profile[-1, 1]]])
    corners = place(np.concatenate([rings.reshape(-1, 3), poles]), sphere.center, sphere.rotate)
    flat = np.stack([corners @ view.right, -(corners @ view.up)], axis=1) * view.zoom
    centre = np.array([np.dot(sphere.center, view.right), -np.dot(sphere.center, view.up)]) * view.zoom
    radius = sphere.radius * view.zoom
    flat = flat - centre
    if within is not None:
        flat = flat[(flat * flat).sum(axis=1) >= (radius - within) ** 2 * (1 - 1e-9)]
        if len(flat) < 3:
            return np.inf
    unit = 1e-6 * max(1.0, float(np.abs(flat).max()))
    loop = hull(np.rint(flat / unit).astype(np.int64)) * unit
    if len(loop) < 3:
        return np.inf
    start, edge = loop, np.roll(loop, -1, axis=0) - loop
    t = np.clip(-(start * edge).sum(axis=1) / np.maximum((edge * edge).sum(axis=1), 1e-300), 0, 1)
    nearest = np.linalg.norm(start + t[:, None] * edge, axis=1).min()
    if within is not None and not _encloses(loop):
        return np.inf
    return float(radius - nearest)


def _encloses(loop: np.ndarray) -> bool:
    """Whether a convex loop holds the origin strictly inside."""
    edge = np.roll(loop, -1, axis=0) - loop
    cross = edge[:, 0] * -loop[:, 1] - edge[:, 1] * -loop[:, 0]
    return bool(np.all(cross > 0) or np.all(cross < 0))
