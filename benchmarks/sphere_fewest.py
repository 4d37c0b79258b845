"""How far the sphere's tolerance counts are from the fewest that fit, over views.

``python benchmarks/sphere_fewest.py`` (about 25 s): for 8 canvases,
tolerances and camera angles, the counts ``sphere(tolerance=...)`` chooses
against the brute-force search of ``tests/test_tolerance.py``
(``chosen_and_fewest``: every count of meridians the equator allows, each
with the fewest parallels that fit, by the tests' own hull, against the
tolerance less the grid's rounding).
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CASES = [(120, 0.5, 45, -135), (200, 1.0, 45, -135), (160, 0.5, 70, 33), (140, 0.25, 20, 10),
         (400, 0.5, 45, -135), (300, 1.0, 30, 10), (150, 0.5, 45, -135), (600, 0.5, 60, 80)]


def tests_module():
    sys.path.insert(0, str(ROOT / "tests"))          # the tests' helpers
    spec = importlib.util.spec_from_file_location("test_tolerance", ROOT / "tests" / "test_tolerance.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def main() -> None:
    search = tests_module().chosen_and_fewest
    print("| canvas | tolerance | alpha, azimuth | chosen | facets | fewest | ratio |")
    print("|---:|---:|---|---|---:|---:|---:|")
    for size, tolerance, alpha, azimuth in CASES:
        chosen, fewest, _, _ = search(size, tolerance, alpha, azimuth)
        print(f"| {size} | {tolerance:g} | {alpha:g}, {azimuth:g} | {chosen.meridians} x {chosen.parallels} | "
              f"{chosen.facet_count()} | {fewest} | {chosen.facet_count() / fewest:.2f} |", flush=True)


if __name__ == "__main__":
    main()
