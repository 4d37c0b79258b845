"""The compiled kernels (svgfacets/hidden_kernels.py, visibility_kernels.py; numba) against the numpy path.

Run from the repository root, with numba installed (``pip install -e '.[fast]'``)::

    python benchmarks/kernels.py                    # ~6 min on 2 cores
    python benchmarks/kernels.py --runs 3 --models cow suzanne

Measures, and writes to ``benchmarks/kernels.md`` (progress to stderr):

1. **Renders.** ``svgfacets render MODEL.obj`` of each model (read from
   ``/work/shared/models``, ``--models-dir``; never copied into the
   repository) in a fresh process per run, once each with
   ``SVGFACETS_KERNELS=numpy``, ``numba`` and ``auto``, in interleaved
   rounds (every model and mode once per round, same order), medians of
   ``--runs`` rounds. Per run: the process's wall time (what a user waits,
   numba's load included), the render's own time, and the times of the
   visible-part stage (``hidden.visible_parts``) and of the pair
   constraints (``visibility._pair_constraints``). In ``numba`` runs the
   kernels are loaded before the render (timed apart: "load"), so that the
   stage time is the kernel's own; ``auto`` runs load them only if the stage
   asks. The SVG's SHA-256 of every run must be the same in all modes.
2. **Compile and load.** In a fresh process with an empty numba cache
   folder (``NUMBA_CACHE_DIR``): importing numba, importing the kernels
   module, the first call of each kernel (compiling it), CPU seconds too;
   then, in new processes with that cache, the same steps (loading it),
   median of 5. Also the read-only package folder: as user ``nobody`` (when
   run as root, with ``setpriv``), whose ``HOME`` cannot be written either:
   the kernels compile in the process and the bytes stay the same.
3. **Install size.** The files of numba and llvmlite, against those of
   svgfacets' own dependencies (``importlib.metadata``).
4. **Every gallery scene.** ``svgfacets gallery`` with ``numpy`` and then
   ``numba`` into two folders: every SVG and PNG must be the same bytes.
"""

from __future__ import annotations

import argparse
import hashlib
import importlib.metadata as metadata
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
MODELS_DIR = Path("/work/shared/models")
MODELS = ("stanford-bunny", "suzanne", "cow", "beetle-alt")
MODES = ("numpy", "numba", "auto")

#: One render in a fresh process; prints a JSON line.
DRIVER = r"""
import hashlib, json, os, sys, time
started = time.perf_counter()
import numpy as np
load = 0.0
if os.environ["SVGFACETS_KERNELS"] == "numba":      # load the kernels first, timed apart
    t = time.perf_counter()
    from svgfacets import hidden_kernels as k
    square = np.array([[[0, 0], [4, 0], [4, 4], [0, 4.]], [[1, 1], [5, 1], [5, 5], [1, 5.]]])
    k.held(square, np.array([0]), np.array([1]))
    k.subtract_all(square, np.array([0]), np.array([0, 0]), np.array([1, 0]), np.array([1]), 1e-6, 64)
    from svgfacets import visibility_kernels as v
    v.depth_spans(square, np.zeros((2, 3)), np.array([0]), np.array([1]))
    load = time.perf_counter() - t
from svgfacets import cli, hidden, visibility
stage, constraints, pairs = [], [], []
visible_parts, pair_constraints, kernels = hidden.visible_parts, visibility._pair_constraints, hidden.kernels
def timer(function, times):
    def timed(*args, **kwargs):
        t = time.perf_counter()
        result = function(*args, **kwargs)
        times.append(time.perf_counter() - t)
        return result
    return timed
def counted(size, name="hidden_kernels"):
    if name == "hidden_kernels":
        pairs.append(size)
    return kernels(size, name)
hidden.visible_parts, hidden.kernels = timer(visible_parts, stage), counted
visibility._pair_constraints, visibility.kernels = timer(pair_constraints, constraints), counted
out = sys.argv[2]
t = time.perf_counter()
cli.main(["render", sys.argv[1], "-o", out])
render = time.perf_counter() - t
print(json.dumps({"render": render, "stage": sum(stage), "constraints": sum(constraints), "pairs": pairs, "load": load,
                  "compiled": "svgfacets.hidden_kernels" in sys.modules,
                  "sha": hashlib.sha256(open(out, "rb").read()).hexdigest(),
                  "in_process": time.perf_counter() - started}))
"""

#: Compile or load the kernels in a fresh process; prints a JSON line.
COMPILE = r"""
import json, resource, time
def cpu():
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime
steps, t, c = {}, time.perf_counter(), cpu()
def step(name):
    global t, c
    steps[name] = (time.perf_counter() - t, cpu() - c)
    t, c = time.perf_counter(), cpu()
import numpy as np
import svgfacets
step("import svgfacets")
import numba
step("import numba")
from svgfacets import hidden_kernels as k
step("import svgfacets.hidden_kernels")
square = np.array([[[0, 0], [4, 0], [4, 4], [0, 4.]], [[1, 1], [5, 1], [5, 5], [1, 5.]]])
k.held(square, np.array([0]), np.array([1]))
step("first call of held")
k.subtract_all(square, np.array([0]), np.array([0, 0]), np.array([1, 0]), np.array([1]), 1e-6, 64)
step("first call of subtract_all")
from svgfacets import visibility_kernels as v
v.depth_spans(square, np.zeros((2, 3)), np.array([0]), np.array([1]))
step("first call of depth_spans")
print(json.dumps({"steps": steps, "cache": type(k.subtract_all._cache).__name__}))
"""


def log(*parts) -> None:
    print(*parts, file=sys.stderr, flush=True)


def run_json(code, args=(), env=None, user=None, cwd=None):
    command = [sys.executable, "-c", code, *args]
    if user:
        command = ["setpriv", f"--reuid={user}", "--regid=nogroup", "--clear-groups", *command]
    started = time.perf_counter()
    result = subprocess.run(command, capture_output=True, text=True, env={**os.environ, **(env or {})}, cwd=cwd)
    wall = time.perf_counter() - started
    if result.returncode:
        raise RuntimeError(result.stderr[-2000:])
    return json.loads(result.stdout.strip().splitlines()[-1]), wall


def renders(models, runs, folder):
    rows = {(model, mode): [] for model in models for mode in MODES}
    for round_ in range(runs + 1):          # round 0: warm-up (file caches), not kept
        for model in models:
            for mode in MODES:
                out = folder / f"{model}-{mode}.svg"
                data, wall = run_json(DRIVER, [str(MODELS_DIR / f"{model}.obj"), str(out)],
                                      env={"SVGFACETS_KERNELS": mode})
                data["wall"] = wall
                if round_:
                    rows[model, mode].append(data)
                log(f"round {round_} {model} {mode}: {wall:.2f} s, stage {data['stage']:.3f} s")
    return rows


def compile_and_load():
    cache = Path(tempfile.mkdtemp(prefix="svgfacets-numba-cache-"))
    try:
        first, _ = run_json(COMPILE, env={"NUMBA_CACHE_DIR": str(cache)})
        later = [run_json(COMPILE, env={"NUMBA_CACHE_DIR": str(cache)})[0] for _ in range(5)]
        size = sum(p.stat().st_size for p in cache.rglob("*") if p.is_file())
    finally:
        shutil.rmtree(cache)
    return first, later, size


def read_only(model):
    """As ``nobody``: the package folder and HOME not writable, no NUMBA_CACHE_DIR."""
    if os.geteuid() != 0 or not shutil.which("setpriv"):
        return None
    env = {"HOME": "/nonexistent", "XDG_CACHE_HOME": "/nonexistent/.cache"}
    folder = Path(tempfile.mkdtemp(prefix="svgfacets-nobody-"))
    folder.chmod(0o777)
    try:
        os.environ.pop("NUMBA_CACHE_DIR", None)
        compiled, wall = run_json(COMPILE, env=env, user="nobody", cwd=folder)
        out = folder / "out.svg"
        shas = {mode: run_json(DRIVER, [str(MODELS_DIR / f"{model}.obj"), str(out)],
                               env={"SVGFACETS_KERNELS": mode, **env}, user="nobody", cwd=folder)[0]["sha"]
                for mode in ("numpy", "numba")}
        return compiled, shas
    finally:
        shutil.rmtree(folder)


def distribution_size(name, seen):
    """Bytes of a distribution's files and of its requirements' (each counted once)."""
    key = re.sub(r"[-_.]+", "-", name).lower()
    if key in seen:
        return 0
    seen.add(key)
    try:
        dist = metadata.distribution(name)
    except metadata.PackageNotFoundError:
        return 0
    total = sum((dist.locate_file(f).stat().st_size for f in dist.files or () if dist.locate_file(f).exists()))
    for requirement in dist.requires or ():
        if "extra ==" in requirement:
            continue
        total += distribution_size(re.split(r"[ ;<>=!~\[(]", requirement.strip())[0], seen)
    return total


def gallery():
    folders = {}
    for mode in ("numpy", "numba"):
        folders[mode] = Path(tempfile.mkdtemp(prefix=f"svgfacets-gallery-{mode}-"))
        started = time.perf_counter()
        subprocess.run([sys.executable, "-m", "svgfacets", "gallery", "-o", str(folders[mode])], check=True,
                       env={**os.environ, "SVGFACETS_KERNELS": mode}, capture_output=True)
        log(f"gallery {mode}: {time.perf_counter() - started:.1f} s")
    names = sorted(p.name for p in folders["numpy"].iterdir())
    differ = [n for n in names if (folders["numpy"] / n).read_bytes() != (folders["numba"] / n).read_bytes()]
    missing = sorted(set(names) ^ {p.name for p in folders["numba"].iterdir()})
    for folder in folders.values():
        shutil.rmtree(folder)
    return names, differ, missing


def median(rows, key):
    return statistics.median(r[key] for r in rows)


def main():
    global MODELS_DIR
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--models", nargs="*", default=list(MODELS))
    parser.add_argument("--models-dir", type=Path, default=MODELS_DIR)
    parser.add_argument("--output", type=Path, default=HERE / "kernels.md")
    args = parser.parse_args()
    MODELS_DIR = args.models_dir
    import numba
    lines = ["# The compiled subtraction against the numpy path", "",
             f"`python benchmarks/kernels.py --runs {args.runs}` on {os.cpu_count()} cores (shared with other "
             f"jobs: times are comparable only within this run), numba {numba.__version__}, "
             f"Python {sys.version.split()[0]}.", ""]

    log("compile and load ...")
    first, later, cache_size = compile_and_load()
    lines += ["## Compile and load", "",
              "A fresh process with an empty numba cache folder (the first run on a machine), then new "
              f"processes with that cache (median of {len(later)}); seconds of wall time (CPU).", "",
              "| step | first run: compile | later runs: load from the cache |", "|---|---|---|"]
    for name, (wall, cpu) in first["steps"].items():
        w = statistics.median(run["steps"][name][0] for run in later)
        c = statistics.median(run["steps"][name][1] for run in later)
        lines.append(f"| {name} | {wall:.2f} ({cpu:.2f}) | {w:.2f} ({c:.2f}) |")
    total = lambda run: sum(v[0] for k, v in run["steps"].items() if k != "import svgfacets")      # noqa: E731
    lines += ["", f"Everything past `import svgfacets`: {total(first):.1f} s the first time, "
              f"{statistics.median(total(r) for r in later):.2f} s later (median). The cache: "
              f"{cache_size / 1e6:.1f} MB (`{first['cache']}`).", ""]

    log("read-only package folder ...")
    model = "cow" if "cow" in args.models else args.models[0]
    nobody = read_only(model)
    if nobody:
        compiled, shas = nobody
        steps = compiled["steps"]
        lines += ["As user `nobody` (the package folder and `HOME` not writable, no `NUMBA_CACHE_DIR`): "
                  f"numba finds no cache folder, the kernels use `{compiled['cache']}` and compile in the process "
                  f"({sum(v[0] for n, v in steps.items() if n.startswith('first call')):.1f} s); "
                  f"`svgfacets render {model}.obj` there gives "
                  + ("the same bytes with `SVGFACETS_KERNELS=numba` as with `numpy`."
                     if shas["numpy"] == shas["numba"] else "DIFFERENT bytes with numba and numpy."), ""]

    log("install size ...")
    base = distribution_size("svgfacets", set())
    fast = sum(distribution_size(name, {"numpy"}) for name in ("numba",))
    lines += ["## Install size", "",
              f"svgfacets' own dependencies (`pip install .`): {base / 1e6:.0f} MB of files; "
              f"numba and llvmlite add {fast / 1e6:.0f} MB (numpy is shared).", ""]

    log("renders ...")
    folder = Path(tempfile.mkdtemp(prefix="svgfacets-kernels-"))
    rows = renders(args.models, args.runs, folder)
    shutil.rmtree(folder)
    lines += ["## Renders", "",
              f"`SVGFACETS_KERNELS=MODE svgfacets render MODEL.obj -o out.svg`, a fresh process per run, medians of "
              f"{args.runs} interleaved rounds, seconds. *stage*: `visible_parts` (the subtraction and its setup); "
              "*constraints*: `visibility._pair_constraints` (each overlapping pair's overlap and depth span); "
              "*render*: the render's own time; *process*: the whole command, imports and numba's load included "
              "(*load*: the kernels loaded from the cache before the render, in `numba` runs).", "",
              "| model | pairs | stage numpy | stage numba | stage x | constraints numpy | constraints numba | "
              "render numpy | render numba | process numpy | process numba (load) | process auto | auto ran | "
              "same SVG bytes |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for model in args.models:
        np_rows, nb_rows, au_rows = rows[model, "numpy"], rows[model, "numba"], rows[model, "auto"]
        shas = {r["sha"] for mode in MODES for r in rows[model, mode]}
        stage_np, stage_nb = median(np_rows, "stage"), median(nb_rows, "stage")
        lines.append(
            f"| {model} | {', '.join(f'{p:,}' for p in np_rows[0]['pairs'])} | {stage_np:.3f} | {stage_nb:.3f} | "
            f"{stage_np / stage_nb:.0f}x | {median(np_rows, 'constraints'):.3f} | {median(nb_rows, 'constraints'):.3f} | "
            f"{median(np_rows, 'render'):.2f} | {median(nb_rows, 'render'):.2f} | "
            f"{median(np_rows, 'wall'):.2f} | {median(nb_rows, 'wall'):.2f} ({median(nb_rows, 'load'):.2f}) | "
            f"{median(au_rows, 'wall'):.2f} | {'numba' if au_rows[0]['compiled'] else 'numpy'} | "
            f"{'yes' if len(shas) == 1 else 'NO: ' + str(len(shas)) + ' different'} |")
    lines.append("")

    log("gallery ...")
    names, differ, missing = gallery()
    lines += ["## Every gallery scene", "",
              "`SVGFACETS_KERNELS=numpy svgfacets gallery -o A` and `SVGFACETS_KERNELS=numba svgfacets gallery -o B`: "
              f"{len(names)} files (SVG and PNG), "
              + ("all the same bytes." if not differ and not missing else
                 f"DIFFERENT: {differ}, missing: {missing}."), ""]
    args.output.write_text("\n".join(lines))
    log(f"wrote {args.output}")


if __name__ == "__main__":
    main()
