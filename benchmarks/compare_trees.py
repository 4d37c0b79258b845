"""Render time of two checkouts of svgfacets, measured side by side in alternation.

Run from the repository root::

    python benchmarks/compare_trees.py /path/to/old-checkout .          # 15 rounds
    python benchmarks/compare_trees.py OLD NEW --rounds 31

Each tree gets one worker process with ``PYTHONPATH`` set to it, so each
imports its own package. The driver asks the workers in turn (old, new, old,
new, ...), one round at a time, and only one worker runs at a time; a round
renders ``seed_scene()`` once and every gallery scene (the ``gallery/*.toml``
of the NEW tree, as each tree's ``load_scene`` reads them) once, after a
warm-up round. It prints the medians over the rounds and the new / old ratios:
the check that a refactoring left the speed unchanged.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

WORKER = r"""
import json, sys, time
import svgfacets
paths = json.loads(sys.argv[1])
scenes = {"seed": svgfacets.seed_scene()}
scenes.update({p.rsplit("/", 1)[-1][:-5]: svgfacets.load_scene(p) for p in paths})
print(json.dumps({"file": svgfacets.__file__}), flush=True)
for line in sys.stdin:
    times = {}
    for name, scene in scenes.items():
        started = time.perf_counter()
        svgfacets.render(scene)
        times[name] = (time.perf_counter() - started) * 1e3
    print(json.dumps(times), flush=True)
"""


def worker(tree: Path, paths: list[str]) -> subprocess.Popen:
    env = dict(os.environ, PYTHONPATH=str(tree))
    process = subprocess.Popen([sys.executable, "-c", WORKER, json.dumps(paths)], env=env, cwd=tree,
                               stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    loaded = json.loads(process.stdout.readline())["file"]
    if not loaded.startswith(str(tree.resolve())):
        raise SystemExit(f"{tree}: the worker imported {loaded}, not this tree's package")
    return process


def ask(process: subprocess.Popen) -> dict:
    process.stdin.write("go\n")
    process.stdin.flush()
    return json.loads(process.stdout.readline())


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("old", type=Path)
    parser.add_argument("new", type=Path)
    parser.add_argument("--rounds", type=int, default=15)
    args = parser.parse_args(argv)
    paths = sorted(str(p.resolve()) for p in (args.new / "gallery").glob("*.toml"))
    workers = {"old": worker(args.old.resolve(), paths), "new": worker(args.new.resolve(), paths)}
    for process in workers.values():
        ask(process)                                         # warm-up round
    rounds = {"old": [], "new": []}
    for _ in range(max(1, args.rounds)):
        for name, process in workers.items():
            rounds[name].append(ask(process))
    for process in workers.values():
        process.stdin.close()
        process.wait()
    gallery = [p.rsplit("/", 1)[-1][:-5] for p in paths]
    median = {name: {scene: statistics.median(r[scene] for r in rs) for scene in rs[0]}
              for name, rs in rounds.items()}
    # The gallery's total per round (every scene once), then the median of those totals.
    total = {name: statistics.median(sum(r[s] for s in gallery) for r in rs) for name, rs in rounds.items()}
    print(f"{args.rounds} alternating rounds after a warm-up; old = {args.old}, new = {args.new}")
    print("| scene | old median ms | new median ms | new / old |")
    print("|---|---:|---:|---:|")
    for scene in ["seed"] + gallery:
        a, b = median["old"][scene], median["new"][scene]
        print(f"| {scene} | {a:.1f} | {b:.1f} | {b / a:.3f} |")
    ratios = [median["new"][s] / median["old"][s] for s in gallery]
    print(f"| all {len(gallery)} gallery scenes, total per round (median) | {total['old']:.1f} | "
          f"{total['new']:.1f} | {total['new'] / total['old']:.3f} |")
    print(f"| median of the {len(gallery)} per-scene ratios | | | {statistics.median(ratios):.3f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
