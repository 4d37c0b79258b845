"""Painter's order against the exact order on the hard scenes, measured in one run.

Run from the repository root: ``python benchmarks/bench_visibility.py``.
For each scene and method: the median render time (SVG text, 7 runs after
a warm-up), facets in, polygons out (fragments included), bytes, and wrong
pixels against the z-buffer oracle of tests/helpers.py. Then the target
case: two interlocked tori of 96 x 48 facets each. Writes the table to
benchmarks/visibility.md too.
"""

import platform
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))

import svgfacets  # noqa: E402
from svgfacets.render import Stats  # noqa: E402
from helpers import wrong_pixels_against_zbuffer  # noqa: E402

SCENES = ["14-tori-chain", "15-woven-bars", "16-crossing-quads", "17-sunk-sphere",
          "18-torus-and-sphere", "19-long-and-small"]
RUNS = 7


def median_time(scene):
    svgfacets.render(scene)
    times = []
    for _ in range(RUNS):
        started = time.perf_counter()
        svgfacets.render(scene)
        times.append(time.perf_counter() - started)
    return statistics.median(times)


def polygons_out(scene):
    """The render's stats: facets in (visible after culling), polygons drawn, hidden, bytes."""
    stats = Stats()
    text = svgfacets.render(scene, stats=stats)
    return stats.facets - stats.dropped - stats.culled, stats.drawn, stats.hidden, len(text.encode())


def row(name, scene, order, oracle=True):
    scene = scene.replace(order=order)
    facets_in, out, hidden, size = polygons_out(scene)
    seconds = median_time(scene)
    wrong = wrong_pixels_against_zbuffer(scene)[0] if oracle else "-"
    return f"| {name} | {order} | {1000 * seconds:.1f} | {facets_in} | {out} | {hidden} | {size:,} | {wrong} |"


def main():
    lines = [f"# Painter against exact order", "",
             f"Machine: {platform.machine()}, Python {platform.python_version()}; medians of {RUNS} runs "
             "in one process (absolute times are noisy; compare within a row pair).", "",
             "| scene | order | median ms | facets in | polygons drawn | hidden (left out) | bytes | wrong pixels |",
             "|---|---|---:|---:|---:|---:|---:|---:|"]
    for name in SCENES:
        scene = svgfacets.load_scene(ROOT / "gallery" / f"{name}.toml")
        scene = scene.replace(canvas=svgfacets.Canvas(width=400, height=320))
        for order in ("painter", "exact"):
            lines.append(row(name, scene, order, oracle=name != "17-sunk-sphere"))
            print(lines[-1], flush=True)
    tori = svgfacets.Scene([svgfacets.torus(minor_radius=0.3, steps=[96, 48]),
                            svgfacets.torus(minor_radius=0.3, steps=[96, 48], center=(1, 0, 0), rotate=(90, 0, 30))])
    for order in ("painter", "exact"):
        lines.append(row("tori 2 x 96 x 48, 800 x 800", tori, order, oracle=True))
        print(lines[-1], flush=True)
    lines += ["", "The sunk sphere has no z-buffer entry (the ground is not a facet of the oracle): "
              "tests/test_visibility.py checks it against the analytic figure instead."]
    (ROOT / "benchmarks" / "visibility.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
