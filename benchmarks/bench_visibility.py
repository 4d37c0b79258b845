"""Painter's order against the exact order on the hard scenes: section 4 of ``svgfacets bench`` alone.

Run from the repository root::

    python benchmarks/bench_visibility.py              # ~1 min; writes benchmarks/visibility.md
    python benchmarks/bench_visibility.py --quick      # no 800 x 800 tori, 3 timing rounds
    python benchmarks/bench_visibility.py --runs 9 --out /tmp/visibility.md

The measuring is :func:`svgfacets.measure.bench.visibility_section` (the
scenes are :func:`svgfacets.measure.bench.hard_scenes`): for each hard scene
and each order, the median render time of interleaved rounds, bytes, facets
in, polygons drawn and hidden (left out), and the wrong pixels against a
z-buffer of the render's own facets (against the exact picture for the sunk
sphere). This script only picks the configuration and writes the Markdown.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from svgfacets.measure import bench

HERE = Path(__file__).resolve().parent


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="leave out the 800 x 800 tori; 3 rounds")
    parser.add_argument("--runs", help=f"timed rounds (default {bench.BASE.runs}, 3 with --quick)")
    parser.add_argument("--out", type=Path, default=HERE / "visibility.md")
    args = parser.parse_args(argv)
    cfg = bench.config(quick=args.quick, runs=args.runs)
    started = time.perf_counter()
    body = bench.visibility_section(cfg, bench.stderr_progress)
    seconds = time.perf_counter() - started
    command = "python benchmarks/bench_visibility.py" + "".join(f" {a}" for a in (argv if argv is not None else sys.argv[1:]))
    text = "\n".join([
        "# Painter against exact order", "",
        f"Written by `{command}` ({seconds:.0f} s): `svgfacets bench`'s section 4 alone "
        "(`svgfacets.measure.bench.visibility_section`). "
        f"Machine: {bench.machine()}. Median ms of {cfg.runs} interleaved rounds, one process; absolute "
        "times are noisy, compare within a row pair.", "",
        body, ""])
    args.out.write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
