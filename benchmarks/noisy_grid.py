"""Noisy data grids (issue 14's follow-up): two checkouts of svgfacets rendering the same grids in alternation.

Run from the repository root::

    python benchmarks/noisy_grid.py /work/main .                         # the table, one run each
    python benchmarks/noisy_grid.py OLD NEW --cases 200:0 200:0.02 --rounds 3
    python benchmarks/noisy_grid.py OLD NEW --timeout 300                 # give up on a render after 300 s
    python benchmarks/noisy_grid.py OLD NEW --cases 60:0.05 --seams       # and the seam pixels of each SVG

The grid is the lead's (``/tmp/grid_prof.py N NOISE`` in the task): ``x``
and ``y`` N values from -3 to 3, ``Z = sin(2X) cos(1.5Y) exp(-(X^2 + Y^2) / 8)
+ NOISE * normal(seed 1)``, ``svgfacets.surface(z=Z, x=X, y=Y, color_by="z")``
on an 800 x 600 canvas, the default camera. Each tree gets one worker process
with ``PYTHONPATH`` set to it; for each case the driver asks the old tree, then
the new one (one worker runs at a time), ``--rounds`` times, and prints the
medians of the seconds, the SVG's bytes and paths, the pairs the order found,
and the new / old ratios (``--seams``: the seam pixels of the first round's
SVGs, :func:`svgfacets.measure.seams.seam_counts`). A render over ``--timeout`` seconds is stopped (its
worker killed and restarted) and shown as ``>timeout``.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import select
import statistics
import subprocess
import sys
from pathlib import Path

WORKER = r"""
import json, sys, time
import numpy as np
import svgfacets as sf
print(json.dumps({"file": sf.__file__}), flush=True)
for line in sys.stdin:
    n, noise, seams = json.loads(line)
    x = np.linspace(-3, 3, n); X, Y = np.meshgrid(x, x)
    rng = np.random.default_rng(1)
    Z = np.sin(X * 2) * np.cos(Y * 1.5) * np.exp(-(X**2 + Y**2) / 8) + noise * rng.standard_normal(X.shape)
    scene = sf.Scene([sf.surface(z=Z, x=X, y=Y, color_by="z")], canvas=sf.Canvas(width=800, height=600))
    stats = sf.Stats()
    started = time.perf_counter()
    text = sf.render(scene, stats=stats)
    seconds = time.perf_counter() - started
    counts = None
    if seams:
        from svgfacets.measure.seams import seam_counts
        counts = seam_counts(text)
    print(json.dumps({"seconds": seconds, "bytes": len(text), "paths": stats.paths, "facets": stats.facets,
                      "order": stats.order, "seams": counts}), flush=True)
"""


class Worker:
    """One process importing one tree's package, rendering the cases it is sent."""

    def __init__(self, tree: Path):
        self.tree = tree
        self.start()

    def start(self):
        env = dict(os.environ, PYTHONPATH=str(self.tree))
        self.process = subprocess.Popen([sys.executable, "-c", WORKER], env=env, cwd=self.tree,
                                        stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
        loaded = json.loads(self.process.stdout.readline())["file"]
        if not loaded.startswith(str(self.tree.resolve())):
            raise SystemExit(f"{self.tree}: the worker imported {loaded}, not this tree's package")

    def render(self, n: int, noise: float, timeout: float, seams: bool) -> dict | None:
        self.process.stdin.write(json.dumps([n, noise, seams]) + "\n")
        self.process.stdin.flush()
        ready, _, _ = select.select([self.process.stdout], [], [], timeout)
        if not ready:                       # too slow: stop this worker (ours), start a fresh one
            self.process.kill()
            self.process.wait()
            self.start()
            return None
        return json.loads(self.process.stdout.readline())

    def close(self):
        self.process.stdin.close()
        self.process.wait()


def pairs_of(order: str) -> str:
    found = re.search(r"\((\d+) pairs\)", order)
    return f"{int(found.group(1)):,}" if found else "-"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("old", type=Path)
    parser.add_argument("new", type=Path)
    parser.add_argument("--cases", nargs="+", default=["200:0", "200:0.02", "300:0.02", "400:0.02"],
                        help="N:NOISE, the grid's vertices per side and the noise")
    parser.add_argument("--rounds", type=int, default=1)
    parser.add_argument("--timeout", type=float, default=600.0, help="seconds before a render is given up")
    parser.add_argument("--seams", action="store_true",
                        help="also count seam pixels (svgfacets.measure.seams.seam_counts, 32 and 8 levels) of each SVG")
    args = parser.parse_args(argv)
    trees = {"old": Worker(args.old), "new": Worker(args.new)}
    print(f"old: {args.old}   new: {args.new}   rounds: {args.rounds}")
    header = (f"{'N':>4} {'noise':>5} | {'old s':>7} {'old MB':>6} {'old paths':>9} {'old pairs':>9} | "
              f"{'new s':>7} {'new MB':>6} {'new paths':>9} {'new pairs':>9} | {'s new/old':>9} {'B new/old':>9}")
    print(header)
    print("-" * len(header))
    for case in args.cases:
        n, noise = case.split(":")
        n, noise = int(n), float(noise)
        results = {"old": [], "new": []}
        for _ in range(args.rounds):
            for name, worker in trees.items():
                results[name].append(worker.render(n, noise, args.timeout, args.seams))
        cells, medians = [], {}
        for name in ("old", "new"):
            done = [r for r in results[name] if r is not None]
            if len(done) < len(results[name]):
                medians[name] = None
                cells.append(f"{'>' + format(args.timeout, 'g'):>7} {'':>6} {'':>9} {'':>9}")
                continue
            seconds = statistics.median(r["seconds"] for r in done)
            size = statistics.median(r["bytes"] for r in done)
            medians[name] = (seconds, size)
            cells.append(f"{seconds:7.2f} {size / 1e6:6.2f} {done[0]['paths']:9,} {pairs_of(done[0]['order']):>9}")
        if medians["old"] and medians["new"]:
            ratio = f"{medians['new'][0] / medians['old'][0]:9.2f} {medians['new'][1] / medians['old'][1]:9.2f}"
        else:
            ratio = f"{'-':>9} {'-':>9}"
        print(f"{n:4d} {noise:5g} | {cells[0]} | {cells[1]} | {ratio}", flush=True)
        if args.seams:
            counts = [(r or {}).get("seams") for r in (results["old"][0], results["new"][0])]
            print(f"{'':10} | seams old {counts[0]}   new {counts[1]}", flush=True)
    for worker in trees.values():
        worker.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
