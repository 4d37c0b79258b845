"""Tolerance-driven tessellation, checked against the exact reference (svgfacets.measure.reference).

A shape given ``tolerance = t`` (px) must draw an outline within t px of the
true shape's. Measured on rasters at 4x (pixels of 1/4 px), so the check
allows t + 1/4 px for the raster's own quantisation.
"""

import numpy as np
import pytest

import svgfacets
from svgfacets.measure.metrics import hausdorff
from svgfacets.measure.reference import reference
from svgfacets.tolerance import first_view, resolve as resolve_tolerances
from helpers import monotone_chain

FACTOR = 4
WHITE = "#ffffff"


def outline_distance(scene):
    """Hausdorff distance (px) between the render's and the reference's shape masks."""
    resolved = resolve_tolerances(scene)
    raster = svgfacets.rasterize(svgfacets.render(resolved), scale=FACTOR)[..., :3]
    drawn = np.any(raster != 255, axis=-1)
    exact = reference(resolved, scale=FACTOR).shape >= 0
    return hausdorff(drawn, exact) / FACTOR, resolved.shapes[0]


@pytest.mark.parametrize("shape", [
    svgfacets.sphere(tolerance=0.5),
    svgfacets.torus(tolerance=0.5),
    svgfacets.surface(tolerance=0.5),
], ids=["sphere", "torus", "ripple surface"])
def test_tolerance_is_met_against_the_reference(shape):
    scene = svgfacets.Scene([shape], canvas=svgfacets.Canvas(width=160, height=160, background=WHITE))
    distance, resolved = outline_distance(scene)
    assert distance <= 0.5 + 1 / FACTOR
    # and it was not met by brute force: the counts are modest
    assert resolved.facet_count() < 3000


def test_a_coarser_tessellation_breaks_the_tolerance():
    """The check itself can fail: the sphere's chosen counts, divided by 3, miss 0.5 px."""
    scene = svgfacets.Scene([svgfacets.sphere(tolerance=0.5)], canvas=svgfacets.Canvas(width=160, height=160, background=WHITE))
    chosen = resolve_tolerances(scene).shapes[0]
    coarse = svgfacets.sphere(meridians=max(3, chosen.meridians // 3), parallels=max(1, chosen.parallels // 3))
    distance, _ = outline_distance(scene.replace(shapes=(coarse,)))
    assert distance > 0.5 + 1 / FACTOR


def _hull_error(view, meridians, parallels):
    """The outline error of a UV sphere: radius minus the hull's nearest approach (own code)."""
    points = view.project(svgfacets.sphere(meridians=meridians, parallels=parallels).corners().reshape(-1, 3))
    hull = np.array(monotone_chain(map(tuple, np.round(points, 9).tolist())))
    centre = view.project(np.zeros(3))
    a, b = hull, np.roll(hull, -1, axis=0)
    t = np.clip(((centre - a) * (b - a)).sum(1) / ((b - a) ** 2).sum(1), 0, 1)
    return view.zoom - np.linalg.norm(a + t[:, None] * (b - a) - centre, axis=1).min()


def chosen_and_fewest(size, tolerance, alpha, azimuth):
    """The sphere's chosen counts and a brute-force search with the test's own hull:
    every count of meridians the equator allows, each with the fewest parallels
    that fit. Returns ``(chosen sphere, fewest facets, view, budget)``.

    What fits is what leaves room for the rounding of corners to the SVG's
    grid (sqrt(2)/2 of its last decimal): the outline then stays within the
    tolerance however the corners round.
    """
    scene = svgfacets.Scene([svgfacets.sphere(tolerance=tolerance)], canvas=svgfacets.Canvas(width=size, height=size),
                            camera=svgfacets.Camera(alpha=alpha, azimuth=azimuth))
    resolved = resolve_tolerances(scene)
    chosen = resolved.shapes[0]
    budget = tolerance - np.sqrt(2) / 2 * 10.0 ** -resolved.canvas.precision
    view = first_view(scene)
    fewest = None
    for meridians in range(6, 2 * chosen.meridians + 1):
        if view.zoom * (1 - np.cos(np.pi / meridians)) > budget:
            continue
        if fewest is not None and meridians * 3 >= fewest:
            break
        for parallels in range(1, 3 * chosen.parallels + 2):
            facets = meridians * (parallels + 2)
            if fewest is not None and facets >= fewest:
                break
            if _hull_error(view, meridians, parallels) <= budget:
                fewest = facets
                break
    return chosen, fewest, view, budget


@pytest.mark.parametrize("size, tolerance, alpha, azimuth", [
    (120, 0.5, 45, -135), (200, 1.0, 45, -135), (160, 0.5, 70, 33), (140, 0.25, 20, 10)])
def test_sphere_counts_are_within_a_quarter_of_the_fewest_that_fit(size, tolerance, alpha, azimuth):
    chosen, fewest, view, budget = chosen_and_fewest(size, tolerance, alpha, azimuth)
    assert _hull_error(view, chosen.meridians, chosen.parallels) <= budget
    assert chosen.facet_count() <= 1.25 * fewest


@pytest.mark.parametrize("tolerance, decimals", [(6.0, 0), (3.0, 1), (1.0, 1), (0.5, 1), (0.25, 2), (0.1, 2),
                                                 (0.03, 3)])
def test_coordinates_keep_the_decimals_the_tolerance_needs(tolerance, decimals):
    """Rounding moves a corner by at most sqrt(2)/2 of the last decimal: it gets a
    fifth of the tolerance, so the fewest decimals that fit it."""
    scene = svgfacets.Scene([svgfacets.sphere(tolerance=tolerance)], canvas=svgfacets.Canvas(width=60, height=60))
    resolved = resolve_tolerances(scene)
    assert resolved.canvas.precision == decimals
    assert np.sqrt(2) / 2 * 10.0 ** -decimals <= tolerance / 5
    assert decimals == 0 or np.sqrt(2) / 2 * 10.0 ** -(decimals - 1) > tolerance / 5
    # a precision the canvas sets is kept
    fixed = scene.replace(canvas=svgfacets.Canvas(width=60, height=60, precision=2))
    assert resolve_tolerances(fixed).canvas.precision == 2


def test_a_loose_tolerance_writes_integers_and_still_meets_it():
    canvas = svgfacets.Canvas(width=160, height=160, background=WHITE)
    loose = svgfacets.Scene([svgfacets.sphere(tolerance=6.0)], canvas=canvas)
    distance, _ = outline_distance(loose)
    assert distance <= 6.0 + 1 / FACTOR
    text = svgfacets.render(loose)
    assert 'viewBox="0,0,160,160"' in text
    tenths = svgfacets.render(loose.replace(canvas=svgfacets.Canvas(width=160, height=160, background=WHITE,
                                                                       precision=1)))
    assert len(text) < len(tenths)
