"""Pair finding (``pairs.overlap_pairs``) with the numpy path against the compiled test (pairs_kernels.py).

Run from the repository root, with numba installed (``pip install -e '.[fast]'``)::

    python benchmarks/pairs_kernel.py --runs 7             # ~2 min on 2 cores
    python benchmarks/pairs_kernel.py --models cow --runs 3

In one process, per model (read from ``/work/shared/models``,
``--models-dir``): the model is rendered once (``svgfacets render``,
``SVGFACETS_KERNELS=numpy``) while every call of ``overlap_pairs`` is
recorded (its screen polygons, slack and budget). Then, in interleaved
rounds (numpy, numba, numpy, ...; the kernels loaded and compiled before
the first round), the recorded calls are repeated (*stage*: their summed
time per round) and the whole render is repeated (*render*), the medians
of ``--runs`` rounds printed as a Markdown table. *render numba, pairs in
numpy* is ``SVGFACETS_KERNELS=numba`` with only the pair test left to
numpy: the render before this kernel. Every round's pairs and SVG must be
the same bytes in all modes (else it stops).
"""

from __future__ import annotations

import argparse
import contextlib
import hashlib
import io
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numba
import numpy as np

from svgfacets import cli, pairs, pairs_kernels  # noqa: F401  (pairs_kernels: numba loaded up front)

MODELS_DIR = Path("/work/shared/models")


def render(path, out, mode, pair_test=True):
    """One in-process render: (seconds, SHA-256 of the SVG)."""
    os.environ["SVGFACETS_KERNELS"] = mode
    choose = pairs.kernels
    if not pair_test:
        pairs.kernels = lambda size, name="hidden_kernels": None if name == "pairs_kernels" else choose(size, name)
    try:
        t = time.perf_counter()
        with contextlib.redirect_stdout(io.StringIO()):
            cli.main(["render", str(path), "-o", out])
        seconds = time.perf_counter() - t
    finally:
        pairs.kernels = choose
    return seconds, hashlib.sha256(Path(out).read_bytes()).hexdigest()


def record(path, out):
    """The render's calls of overlap_pairs: ``(screen, slack, budget limit)``."""
    calls, reference = [], pairs.overlap_pairs

    def recording(screen, slack=0.5, tally=None):
        calls.append((screen.copy(), slack, None if tally is None else tally.limit))
        return reference(screen, slack, tally)

    modules = [m for m in list(sys.modules.values())
               if getattr(m, "__name__", "").startswith("svgfacets") and getattr(m, "overlap_pairs", None) is reference]
    for module in modules:
        module.overlap_pairs = recording
    try:
        render(path, out, "numpy")
    finally:
        for module in modules:
            module.overlap_pairs = reference
    return calls


def stage(calls, mode):
    """The recorded calls once: (seconds, SHA-256 of their pairs, candidates, pairs)."""
    os.environ["SVGFACETS_KERNELS"] = mode
    digest, found, seconds = hashlib.sha256(), 0, 0.0
    for screen, slack, limit in calls:
        tally = pairs.Tally(pairs.pair_budget() if limit is None else limit)
        t = time.perf_counter()
        result = pairs.overlap_pairs(screen, slack, tally)
        seconds += time.perf_counter() - t
        if result is None:
            digest.update(b"None" + repr(tally.needed).encode())
        else:
            for array in result:
                digest.update(array.dtype.str.encode() + array.tobytes())
            found += len(result[0])
    return seconds, digest.hexdigest(), found


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--models", nargs="+", default=["stanford-bunny", "beetle-alt"])
    parser.add_argument("--models-dir", type=Path, default=MODELS_DIR)
    parser.add_argument("--runs", type=int, default=7)
    args = parser.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as folder:
        out = os.path.join(folder, "out.svg")
        # compile or load every kernel before timing anything
        render(args.models_dir / f"{args.models[0]}.obj", out, "numba")
        for name in args.models:
            path = args.models_dir / f"{name}.obj"
            calls = record(path, out)
            times = {key: [] for key in ("stage numpy", "stage numba", "render numpy", "render numba",
                                         "render numba, pairs in numpy")}
            digests, svgs = set(), set()
            for round_ in range(args.runs):
                for mode in ("numpy", "numba"):
                    seconds, digest, found = stage(calls, mode)
                    times[f"stage {mode}"].append(seconds)
                    digests.add(digest)
                for key, mode, pair_test in (("render numpy", "numpy", True), ("render numba", "numba", True),
                                             ("render numba, pairs in numpy", "numba", False)):
                    seconds, sha = render(path, out, mode, pair_test)
                    times[key].append(seconds)
                    svgs.add(sha)
                print(f"{name} round {round_ + 1}: " + ", ".join(f"{k} {v[-1]:.3f}" for k, v in times.items()),
                      file=sys.stderr, flush=True)
            if len(digests) != 1 or len(svgs) != 1:
                raise SystemExit(f"{name}: the modes differ ({len(digests)} pair digests, {len(svgs)} SVGs)")
            candidates = sum(len(screen) for screen, _, _ in calls)
            rows.append((name, len(calls), candidates, found, {k: statistics.median(v) for k, v in times.items()}))
    print(f"`python benchmarks/pairs_kernel.py --runs {args.runs}`: medians of {args.runs} interleaved rounds, "
          f"seconds, numba {numba.__version__}, numpy {np.__version__}.\n")
    print("| model | calls | facets | pairs | stage numpy | stage numba | stage x | render numpy | render numba "
          "| render numba, pairs in numpy | same pairs and SVG |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name, count, facets, found, m in rows:
        print(f"| {name} | {count} | {facets:,} | {found:,} | {m['stage numpy']:.3f} | {m['stage numba']:.3f} "
              f"| {m['stage numpy'] / m['stage numba']:.1f}x | {m['render numpy']:.2f} | {m['render numba']:.2f} "
              f"| {m['render numba, pairs in numpy']:.2f} | yes |")


if __name__ == "__main__":
    main()
