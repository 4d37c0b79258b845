"""Accuracy of the default figure, measured: shadow, silhouette, seams, bytes.

Run from the repository root: ``python benchmarks/accuracy.py``. It uses the
independent references of the test suite (tests/helpers.py): the exact
shadow ellipse, the analytic per-pixel classification of the figure, and
the seam rule (a pixel inside the silhouette, beyond its 1 px rim, whose
colour leaves the range of the facets touching it by more than 4 levels).
"""

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

import svgfacets  # noqa: E402
import svgfacets.svg  # noqa: E402
from svgfacets.render import grid_scale  # noqa: E402
from helpers import seam_pixels, loop_area, point_segment_distance  # noqa: E402
from test_render import ellipse_outline, shadow_loops, view_of, white, wrong_pixels  # noqa: E402


def main():
    scene = svgfacets.seed_scene()
    text = svgfacets.render(scene)
    view = view_of(scene)
    unit = grid_scale(scene)
    loop = shadow_loops(text)[0]
    area = abs(loop_area(loop)) / unit ** 2
    exact = np.pi / scene.light.direction[2] * view.zoom ** 2 * np.sin(np.deg2rad(scene.camera.alpha))
    outline, _ = ellipse_outline(scene, view)
    boundary = max(point_segment_distance(outline, loop).max(),
                   np.min(np.linalg.norm(loop[:, None, :] - outline[None, ::4, :], axis=-1), axis=1).max()) / unit
    print(f"default figure: {len(text.encode()):,} bytes of SVG")
    print(f"shadow area {area:.1f} px^2, exact ellipse {exact:.1f} px^2: error {100 * (area - exact) / exact:+.3f} %")
    print(f"shadow outline vs exact ellipse: Hausdorff distance {boundary:.3f} px")
    wrong, counts = wrong_pixels(white(scene))
    print(f"analytic classes (background, sphere, ground, shadow) beyond 1 px of a boundary: "
          f"{wrong} wrong of {counts.sum():,} pixels")
    for scale in (1, 2):
        started = time.perf_counter()
        count, _, interior = seam_pixels(scene, scale=scale)
        print(f"seam pixels at {scale}x: {count} of {interior:,} interior pixels ({time.perf_counter() - started:.1f} s)")
    svgfacets.svg.UNDERLAY_WIDTH = None
    count, _, interior = seam_pixels(scene, scale=1)
    without = svgfacets.render(scene)
    print(f"without the underlay: {count} seam pixels at 1x; underlay costs "
          f"{len(text.encode()) - len(without.encode()):,} bytes")


if __name__ == "__main__":
    main()
