"""The perspective camera on the hard scenes: wrong pixels against the oracle, and time against parallel.

Run from the repository root::

    python benchmarks/perspective.py                # ~1 min; writes benchmarks/perspective.md
    python benchmarks/perspective.py --runs 3 --out /tmp/perspective.md

For each scene: the gallery's hard scenes (14 to 19, at their gallery size)
seen through a perspective camera at its default distance and at a close
one (alpha 25, azimuth 200, distance 3; 4 for the sunk sphere and the torus
with the sphere, whose scenes reach farther), and the gallery's perspective
scenes (50 to 52) as they are: the wrong pixels of the render against
:func:`svgfacets.measure.oracle.wrong_pixels_against_zbuffer`, whose
perspective z-buffer casts rays from the eye onto the world facets (it does
not use the renderer's warp) with the ground taking part; and the median
render time of the perspective scene and of the same scene with the
parallel camera (same alpha and azimuth, fitted), in interleaved rounds of
one run (:func:`svgfacets.measure.timing.interleaved`), with their ratio.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import svgfacets
from svgfacets import Camera
from svgfacets.measure.oracle import wrong_pixels_against_zbuffer
from svgfacets.measure.timing import interleaved

HERE = Path(__file__).resolve().parent
GALLERY = HERE.parent / "gallery"
HARD = ["14-tori-chain", "15-woven-bars", "16-crossing-quads", "17-sunk-sphere", "18-torus-and-sphere",
        "19-long-and-small"]
OWN = ["50-tori-chain-perspective", "51-pillar-corridor", "52-sphere-grid"]


def scenes():
    """``(label, perspective scene, the same seen in parallel)``."""
    for name in HARD:
        base = svgfacets.load_scene(GALLERY / f"{name}.toml")
        far = 4.0 if name in ("17-sunk-sphere", "18-torus-and-sphere") else 3.0
        for label, camera in (("default distance", Camera(projection="perspective")),
                              (f"distance {far:g}", Camera(projection="perspective", alpha=25, azimuth=200,
                                                          distance=far))):
            yield f"{name}, {label}", base.replace(camera=camera), base.replace(
                camera=Camera(alpha=camera.alpha, azimuth=camera.azimuth))
    for name in OWN:
        scene = svgfacets.load_scene(GALLERY / f"{name}.toml")
        c = scene.camera
        parallel = None if c.zoom is not None else scene.replace(camera=Camera(alpha=c.alpha, azimuth=c.azimuth))
        yield name, scene, parallel


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=7, help="timed rounds (default 7)")
    parser.add_argument("--out", type=Path, default=HERE / "perspective.md")
    args = parser.parse_args(argv)
    started = time.perf_counter()
    rows = []
    for label, scene, parallel in scenes():
        print(label, file=sys.stderr)
        wrong, checked = wrong_pixels_against_zbuffer(scene)
        jobs = {"perspective": lambda s=scene: svgfacets.render(s)}
        if parallel is not None:
            jobs["parallel"] = lambda s=parallel: svgfacets.render(s)
        times = interleaved(jobs, args.runs)
        ratio = f"{times['perspective'] / times['parallel']:.2f}" if parallel is not None else "-"
        stats = svgfacets.Stats()
        svgfacets.render(scene, stats=stats)
        rows.append(f"| {label} | {wrong} | {checked:,} | {times['perspective']:.0f} | "
                    f"{times['parallel']:.0f} | {ratio} | {stats.clipped} |" if parallel is not None else
                    f"| {label} | {wrong} | {checked:,} | {times['perspective']:.0f} | - | - | {stats.clipped} |")
    command = "python benchmarks/perspective.py" + "".join(f" {a}" for a in (argv if argv is not None else sys.argv[1:]))
    text = "\n".join([
        "# Perspective camera: exactness and time", "",
        f"`{command}` ({time.perf_counter() - started:.0f} s; {args.runs} interleaved rounds, medians).", "",
        "Wrong pixels: against the perspective z-buffer oracle (rays from the eye onto the world facets, the "
        "ground included; pixels within 1 px of a change of facet are not checked). Times: one render to SVG "
        "text, ms; the parallel scene has the same alpha and azimuth, fitted (none for the corridor, whose eye "
        "stands inside the scene). Clipped: facets wholly behind the near plane.", "",
        "| scene | wrong | checked | perspective ms | parallel ms | ratio | clipped |",
        "|---|---:|---:|---:|---:|---:|---:|",
        *rows, ""])
    args.out.write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
