"""How fast the Utah teapot renders, and where the exact order spends its time.

Run from the repository root::

    PYTHONPATH=. python benchmarks/teapot_speed.py            # ~1 minute on 2 cores
    PYTHONPATH=. python benchmarks/teapot_speed.py --runs 7

The scene is gallery/34-teapot.toml (32 patches of 8 x 8 cells, 440 x 320
px, exact order). Then the same teapot with some of its parts left out
(:data:`svgfacets.teapot_data.PARTS`): the handle and the spout pass
through the body, and the lid's rim lies on the body's, so their facets
cross the body's; the facets in cycles of the exact order, which it must
cut (``svgfacets render -v`` says how many), come from there. Times are
the medians of ``--runs`` interleaved rounds after a warm-up
(``svgfacets.measure.timing``), of ``svgfacets.render`` alone (no PNG).
"""

from __future__ import annotations

import argparse
import statistics
from pathlib import Path

import numpy as np

import svgfacets
from svgfacets import teapot_data
from svgfacets.measure.bench import machine
from svgfacets.measure.timing import samples

ROOT = Path(__file__).resolve().parent.parent
PARTS = np.array(teapot_data.PARTS)
VARIANTS = {
    "the teapot (gallery 34)": None,
    "without handle and spout": ("handle", "spout"),
    "without the lid": ("lid",),
    "rim, body and bottom only": ("handle", "spout", "lid"),
}


def scene_of(base, left_out):
    if left_out is None:
        return base
    shape = base.shapes[0]
    keep = ~np.isin(PARTS, left_out)
    part = svgfacets.bezier(vertices=teapot_data.VERTICES, patches=teapot_data.PATCHES[keep],
                            resolution=shape.resolution, ramp=shape.ramp)
    return base.replace(shapes=(part,))


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=5, help="timed rounds (default 5)")
    args = parser.parse_args(argv)
    base = svgfacets.load_scene(ROOT / "gallery" / "34-teapot.toml")
    scenes = {name: scene_of(base, left_out) for name, left_out in VARIANTS.items()}
    jobs = {name: (lambda scene=scene: svgfacets.render(scene)) for name, scene in scenes.items()}
    times = {name: statistics.median(values) for name, values in samples(jobs, args.runs).items()}
    print(f"# The Utah teapot: render speed\n\n{machine()}; median of {args.runs} interleaved rounds\n")
    print("| scene | facets | median render | what the exact order did |")
    print("|---|---|---|---|")
    for name, scene in scenes.items():
        stats = svgfacets.Stats()
        svgfacets.render(scene, stats=stats)
        order = stats.order.split("; ", 1)[1] if "; " in stats.order else stats.order
        print(f"| {name} | {scene.shapes[0].facet_count():,} | {times[name]:,.0f} ms | {order} |")


if __name__ == "__main__":
    main()
