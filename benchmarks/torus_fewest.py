"""How far the torus's tolerance counts are from the fewest that fit, measured.

``python benchmarks/torus_fewest.py [SIZE] [TOLERANCE]`` (default 200 px,
0.5 px): the counts ``torus(tolerance=...)`` chooses, then a scan of
``steps = [around, tube]`` (around in steps of 2, the fewest tube steps that
fit for each) for the fewest facets whose silhouette stays within the
tolerance, every candidate measured like ``svgfacets bench`` does: the
Hausdorff distance at 8x against the exact picture (resolution 1/8 px).
Slow (seconds per candidate); prints each better candidate as found.
"""

from __future__ import annotations

import dataclasses
import sys
import time

from svgfacets import tolerance as tolerances
from svgfacets.measure import bench
from svgfacets.measure.reference import reference
from svgfacets.shapes import torus


def main(argv=None) -> None:
    argv = sys.argv[1:] if argv is None else argv
    size = int(argv[0]) if argv else 200
    tolerance = float(argv[1]) if len(argv) > 1 else 0.5
    canvas = dataclasses.replace(bench.sweep_canvas(size), precision=None)
    scene = bench.torus_scene(size, 8).replace(shapes=(torus(tolerance=tolerance),), canvas=canvas)
    resolved = tolerances.resolve(scene)
    chosen = resolved.shapes[0].steps
    ref, classifier, cache = reference(resolved), bench.Classifier(bench.probe(resolved)), {}

    def error(steps):
        candidate = resolved.replace(shapes=(torus(steps=steps),))
        result = bench.errors(candidate, ref, classifier)
        return bench.fine_hausdorff(candidate, ref, result, classifier, 8, cache)

    print(f"{size} x {size}, tolerance {tolerance} px, precision {resolved.canvas.precision}: chosen "
          f"{chosen[0]} x {chosen[1]} = {chosen[0] * chosen[1]} facets, error {error(list(chosen)):.3f} px",
          flush=True)
    started, best = time.perf_counter(), None
    for around in range(max(3, chosen[0] // 3), chosen[0] + 1, 2):
        for tube in range(3, chosen[1] + 1):
            if best is not None and around * tube >= best[0]:
                break
            measured = error([around, tube])
            if measured <= tolerance:
                best = (around * tube, around, tube, measured)
                print(f"  {around} x {tube} = {around * tube} facets, error {measured:.3f} px", flush=True)
                break
    if best is None:
        print("no fewer counts fit")
    else:
        print(f"fewest found: {best[1]} x {best[2]} = {best[0]} facets; chosen / fewest = "
              f"{chosen[0] * chosen[1] / best[0]:.2f} ({time.perf_counter() - started:.0f} s)")


if __name__ == "__main__":
    main()
