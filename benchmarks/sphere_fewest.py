"""How far the sphere's tolerance counts are from the fewest that fit, over views.

``python benchmarks/sphere_fewest.py`` (about a minute): for 8 canvases,
tolerances and camera angles, the counts ``sphere(tolerance=...)`` chooses
against a brute-force search (every count of meridians the equator allows,
each with the fewest parallels that fit), both measured with the tests' own
hull (``tests/test_tolerance.py``: ``_hull_error``) against the tolerance
less the grid's rounding.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np

import svgfacets as sf
from svgfacets.render import Stats, facets_and_normals, resolve_tolerances, resolve_view

ROOT = Path(__file__).resolve().parent.parent
CASES = [(120, 0.5, 45, -135), (200, 1.0, 45, -135), (160, 0.5, 70, 33), (140, 0.25, 20, 10),
         (400, 0.5, 45, -135), (300, 1.0, 30, 10), (150, 0.5, 45, -135), (600, 0.5, 60, 80)]


def hull_error():
    spec = importlib.util.spec_from_file_location("test_tolerance", ROOT / "tests" / "test_tolerance.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module._hull_error


def main() -> None:
    error = hull_error()
    print("| canvas | tolerance | alpha, azimuth | chosen | facets | fewest | ratio |")
    print("|---:|---:|---|---|---:|---:|---:|")
    for size, tolerance, alpha, azimuth in CASES:
        scene = sf.Scene([sf.sphere(tolerance=tolerance)], canvas=sf.Canvas(width=size, height=size),
                         camera=sf.Camera(alpha=alpha, azimuth=azimuth))
        resolved = resolve_tolerances(scene)
        chosen = resolved.shapes[0]
        budget = tolerance - np.sqrt(2) / 2 * 10.0 ** -resolved.canvas.precision
        view = resolve_view(scene, facets_and_normals(scene, Stats())[0])
        fewest = None
        for m in range(6, 2 * chosen.meridians + 1):
            if view.zoom * (1 - np.cos(np.pi / m)) > budget:
                continue
            if fewest is not None and m * 3 >= fewest:
                break
            for p in range(1, 3 * chosen.parallels + 2):
                if fewest is not None and m * (p + 2) >= fewest:
                    break
                if error(view, m, p) <= budget:
                    fewest = m * (p + 2)
                    break
        print(f"| {size} | {tolerance:g} | {alpha:g}, {azimuth:g} | {chosen.meridians} x {chosen.parallels} | "
              f"{chosen.facet_count()} | {fewest} | {chosen.facet_count() / fewest:.2f} |", flush=True)


if __name__ == "__main__":
    main()
