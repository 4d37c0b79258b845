"""Benchmark svgfacets' render pipeline against a bare-numpy floor and a naive svgwrite writer.

Run from the repository root::

    python benchmarks/bench_render.py            # default run counts (~15-25 s)
    python benchmarks/bench_render.py --runs 15  # more runs per measurement

Prints a Markdown report and writes the same text to ``benchmarks/results.md``.
Every time is the MEDIAN of several runs in this one process, after a warm-up
run; absolute milliseconds are noisy (machine, load, CPU frequency), the
ratios between measurements taken in the same run are what to compare.
See benchmarks/README.md for what each number means.
"""

from __future__ import annotations

import argparse
import gc
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402
import svgwrite  # noqa: E402

import svgfacets  # noqa: E402
from svgfacets import svg  # noqa: E402
from svgfacets.colors import hex_color  # noqa: E402
from svgfacets.render import (  # noqa: E402
    Stats, compose, cull, facets_and_normals, ground_sides, resolve_view, shade, shadow_layer,
)

XML_HEADER = '<?xml version="1.0" encoding="utf-8"?>\n'
TARGET_RATIO = 3.0


# --------------------------------------------------------------------------- timing

def interleaved(jobs: dict, runs: int) -> dict[str, list[float]]:
    """Time every job once per round, ``runs`` rounds, after one warm-up round.

    Interleaving puts every measurement under the same drift (CPU frequency,
    other load), so ratios of medians taken here are far steadier than
    medians taken one job after the other. A job returns ``None`` (timed
    here) or a dict of sub-timings in ms (it timed itself: the stages).
    """
    samples: dict[str, list[float]] = {}
    for round_ in range(runs + 1):
        for name, fn in jobs.items():
            gc.collect()
            start = time.perf_counter()
            result = fn()
            ms = (time.perf_counter() - start) * 1e3
            if round_ == 0:
                continue  # warm-up
            if isinstance(result, dict):
                for sub, value in result.items():
                    samples.setdefault(sub, []).append(value)
            else:
                samples.setdefault(name, []).append(ms)
    return samples


# --------------------------------------------------------------------------- the pipeline, stage by stage

STAGES = ("tessellate + normals", "view", "shade", "shadow", "cull", "compose", "to_svg")


def staged_render(scene, clock: dict[str, float] | None = None) -> tuple[str, Stats]:
    """``render(scene)`` with each stage's call timed (same calls, same order as render.py)."""
    stats = Stats()
    t = time.perf_counter
    marks = [t()]
    facets, normals = facets_and_normals(scene, stats)
    marks.append(t())
    camera = resolve_view(scene, facets)
    # render() orients two-sided facets towards the eye right after the view; counted here.
    two_sided = (~np.array([s.closed for s in scene.shapes], dtype=bool)[facets.shape]
                 if len(facets) else np.zeros(0, bool))
    normals = np.where((two_sided & (normals @ camera.eye < 0))[:, None], -normals, normals)
    marks.append(t())
    indices = shade(normals, scene.light, camera.eye)
    marks.append(t())
    shadow = shadow_layer(scene, facets, normals, two_sided, camera)
    marks.append(t())
    visible = cull(normals, camera.eye, ~two_sided)
    stats.culled = int((~visible).sum())
    sides, ground_slot = ground_sides(scene, facets.take(visible), normals[visible], indices[visible], camera)
    marks.append(t())
    picture = compose(scene, sides, ground_slot, camera, shadow, stats)
    marks.append(t())
    text = XML_HEADER + svg.to_svg(picture)
    marks.append(t())
    if clock is not None:
        for name, a, b in zip(STAGES, marks, marks[1:]):
            clock[name] = (b - a) * 1e3
    return text, stats


def stage_job(scene):
    """A job for :func:`interleaved`: one staged render, its stage times and their sum."""
    def run():
        clock: dict[str, float] = {}
        staged_render(scene, clock)
        clock["sum of stages"] = sum(clock.values())
        return clock
    return run


# --------------------------------------------------------------------------- baselines

def visible_geometry(scene):
    """The culled front facets of the scene, projected to screen px with render()'s view,
    plus their ramp colours (for the naive baseline). Computed once, outside the timings."""
    stats = Stats()
    facets, normals = facets_and_normals(scene, stats)
    camera = resolve_view(scene, facets)
    closed = np.array([s.closed for s in scene.shapes], dtype=bool)[facets.shape]
    visible = cull(normals, camera.eye, closed)
    indices = shade(normals, scene.light, camera.eye)[visible]
    screen = camera.project(facets.corners[visible])           # (m, 4, 2) float px
    ramp = scene.shapes[0].palette(scene.light)
    fills = [hex_color(c) for c in ramp[indices]]
    return screen, fills, facets, normals, camera


def _svg_open(width, height, viewbox=None) -> str:
    vb = viewbox or f"0 0 {width} {height}"
    return (f'{XML_HEADER}<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
            f'viewBox="{vb}">\n')


def floor_polygons_1f(screen, width, height) -> str:
    """One <polygon> per facet, px rounded to 1 decimal, one %-format over the flat array."""
    m, k, _ = screen.shape
    template = '<polygon points="' + " ".join(["%.1f,%.1f"] * k) + '"/>\n'
    body = (template * m) % tuple(np.round(screen, 1).ravel().tolist())
    return _svg_open(width, height) + body + "</svg>\n"


def floor_polygons_int(screen, width, height) -> str:
    """One <polygon> per facet on the 1/10 px integer grid (viewBox x10), %d-formatted."""
    m, k, _ = screen.shape
    grid = np.rint(screen * 10).astype(np.int64)
    template = '<polygon points="' + " ".join(["%d,%d"] * k) + '"/>\n'
    body = (template * m) % tuple(grid.ravel().tolist())
    return _svg_open(width, height, f"0 0 {width * 10} {height * 10}") + body + "</svg>\n"


def floor_path_int(screen, width, height) -> str:
    """All facets as subpaths of one <path>, on the 1/10 px integer grid."""
    m, k, _ = screen.shape
    grid = np.rint(screen * 10).astype(np.int64)
    template = "M%d %d" + "L%d %d" + " %d %d" * (k - 2) + "z"
    body = (template * m) % tuple(grid.ravel().tolist())
    return (_svg_open(width, height, f"0 0 {width * 10} {height * 10}")
            + f'<path d="{body}"/>\n</svg>\n')


FLOORS = {
    "polygon per facet, %.1f": floor_polygons_1f,
    "polygon per facet, int grid": floor_polygons_int,
    "one path, int grid": floor_path_int,
}


def naive_svgwrite(screen, fills, width, height) -> str:
    """What tools typically do: one validated svgwrite <polygon> per visible facet."""
    drawing = svgwrite.Drawing(size=(width, height), profile="full", debug=True)
    for points, fill in zip(np.round(screen, 1).tolist(), fills):
        drawing.add(drawing.polygon(points=points, fill=fill))
    return XML_HEADER + drawing.tostring()


def bare_pipeline(scene, floor):
    """Floor + the minimum geometry: tessellate, normals, cull, project, format."""
    def run():
        stats = Stats()
        facets, normals = facets_and_normals(scene, stats)
        camera = resolve_view(scene, facets)
        visible = normals @ camera.eye > 1e-12
        screen = camera.project(facets.corners[visible])
        return floor(screen, scene.canvas.width, scene.canvas.height)
    return run


# --------------------------------------------------------------------------- report

def machine() -> str:
    try:
        nproc = subprocess.run(["nproc"], capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        nproc = str(len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count())
    return (f"nproc {nproc}, {platform.machine()}, {platform.system()} {platform.release()}; "
            f"Python {platform.python_version()}, numpy {np.__version__}, "
            f"svgwrite {getattr(svgwrite, '__version__', '?')}, svgfacets {svgfacets.__version__}")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=11, help="timed rounds, each a median sample (>= 7; default 11)")
    parser.add_argument("--out", type=Path, default=HERE / "results.md")
    args = parser.parse_args(argv)
    runs = max(7, args.runs)
    wall = time.perf_counter()

    scene = svgfacets.seed_scene()
    width, height = scene.canvas.width, scene.canvas.height
    torus_scene = svgfacets.Scene([svgfacets.torus()], ground=svgfacets.Ground(z=-0.5))

    # Correctness first: the staged pipeline must produce render()'s bytes exactly.
    text = svgfacets.render(scene)
    staged_text, stats = staged_render(scene)
    torus_stats = Stats()
    torus_text = svgfacets.render(torus_scene, stats=torus_stats)
    for a, b in ((text, staged_text), (torus_text, staged_render(torus_scene)[0])):
        if a != b:
            print("ERROR: staged pipeline differs from render(); update staged_render()", file=sys.stderr)
            return 1

    # Baseline inputs, computed once outside the timings.
    screen, fills, *_ = visible_geometry(scene)
    if len(screen) != stats.drawn:
        print(f"ERROR: baseline has {len(screen)} facets, render drew {stats.drawn}", file=sys.stderr)
        return 1
    floor_bytes = {name: len(fn(screen, width, height).encode()) for name, fn in FLOORS.items()}
    naive_bytes = len(naive_svgwrite(screen, fills, width, height).encode())

    jobs = {"render": lambda: svgfacets.render(scene), "stages": stage_job(scene)}
    for name, fn in FLOORS.items():
        jobs["floor: " + name] = lambda fn=fn: fn(screen, width, height)
    for name, fn in FLOORS.items():
        jobs["floor+geometry: " + name] = bare_pipeline(scene, fn)
    jobs["naive svgwrite"] = lambda: naive_svgwrite(screen, fills, width, height)
    jobs["torus render"] = lambda: svgfacets.render(torus_scene)
    jobs["torus stages"] = lambda: {"torus " + k: v for k, v in stage_job(torus_scene)().items()}
    samples = interleaved(jobs, runs)
    med = {name: float(np.median(v)) for name, v in samples.items()}

    render_ms = med["render"]
    floor_ms = {name: med["floor: " + name] for name in FLOORS}
    strict_name = min(floor_ms, key=floor_ms.get)
    floor_name = "polygon per facet, %.1f"          # the brief's definition, literally
    floor = floor_ms[floor_name]
    ratio = render_ms / floor
    paired = float(np.median(np.array(samples["render"]) / np.array(samples["floor: " + floor_name])))
    geometry_name = min(FLOORS, key=lambda n: med["floor+geometry: " + n])
    geometry_ms = med["floor+geometry: " + geometry_name]
    naive_ms = med["naive svgwrite"]
    spread = (min(samples["render"]), max(samples["render"]))
    elapsed = time.perf_counter() - wall

    lines = [
        "# svgfacets render benchmark",
        "",
        f"Machine: {machine()}.",
        "",
        f"Every time is the median of {runs} rounds in one process after a warm-up round; each round "
        "runs every measurement once, interleaved, timed with `time.perf_counter`. Absolute "
        f"milliseconds are noisy (this run's end-to-end render ranged {spread[0]:.1f}-{spread[1]:.1f} ms); "
        "compare the ratios, which are measured side by side.",
        "",
        "## Default scene (`seed_scene()`: 150 x 150 sphere, ground, shadow, 800x800)",
        "",
        "| stage | median ms | share |",
        "|---|---:|---:|",
    ]
    total = med["sum of stages"]
    for name in STAGES:
        lines.append(f"| {name} | {med[name]:.2f} | {med[name] / total:.0%} |")
    lines += [
        f"| **sum of stages** | **{total:.2f}** | 100% |",
        f"| **end to end `render()`** | **{render_ms:.2f}** | |",
        "",
        "*view* includes render()'s two-sided normal flip; *cull* includes `facets.take`; "
        "*compose* = colour bands (outline union per ramp index) + silhouette union + ground + "
        "path formatting; *to_svg* = svgwrite tree + `tostring()` + XML header. "
        "Shares are of the median sum of stages.",
        "",
        "## Ratios",
        "",
        "| comparison | ratio |",
        "|---|---:|",
        f"| **render / floor** (one `<polygon>` per visible facet, px `%.1f`, {floor:.2f} ms) | **{ratio:.1f}x** "
        f"(target <= {TARGET_RATIO:.0f}x: {'met' if ratio <= TARGET_RATIO else 'NOT met'}; "
        f"median of paired rounds {paired:.1f}x) |",
        f"| render / strict floor (fastest variant: {strict_name}, {floor_ms[strict_name]:.2f} ms) "
        f"| {render_ms / floor_ms[strict_name]:.1f}x |",
        f"| render / (fastest floor + bare geometry: tessellate, normals, cull, project; {geometry_name}, "
        f"{geometry_ms:.2f} ms) "
        f"| {render_ms / geometry_ms:.1f}x |",
        f"| naive svgwrite (`<polygon>` per facet, debug=True; {naive_ms:.1f} ms) / render | {naive_ms / render_ms:.1f}x |",
        "",
        "Floor variants (formatting only; input: the projected visible facets, precomputed):",
        "",
        "| floor variant | median ms | + bare geometry ms | bytes | render / floor |",
        "|---|---:|---:|---:|---:|",
    ]
    for name in FLOORS:
        lines.append(f"| {name} | {floor_ms[name]:.2f} | {med['floor+geometry: ' + name]:.2f} | "
                     f"{floor_bytes[name]:,} | {render_ms / floor_ms[name]:.1f}x |")
    lines += [
        "",
        "## Output size and counts",
        "",
        "| scene | facets in | culled | drawn | paths (layers) | `<path` elements | bytes | render median ms |",
        "|---|---:|---:|---:|---:|---:|---:|---:|",
        f"| seed sphere | {stats.facets:,} | {stats.culled:,} | {stats.drawn:,} | {stats.paths} | "
        f"{text.count('<path')} | {len(text.encode()):,} | {render_ms:.2f} |",
        f"| torus, ground z=-0.5 | {torus_stats.facets:,} | {torus_stats.culled:,} | {torus_stats.drawn:,} | "
        f"{torus_stats.paths} | {torus_text.count('<path')} | {len(torus_text.encode()):,} | "
        f"{med['torus render']:.2f} |",
        "",
        f"For scale, the seed sphere as naive svgwrite SVG: {naive_bytes:,} bytes (floors: see above).",
        "",
        "Torus stages (median ms): "
        + ", ".join(f"{n} {med['torus ' + n]:.2f}" for n in STAGES)
        + f"; sum {med['torus sum of stages']:.2f}.",
        "",
        f"Benchmark wall time: {elapsed:.1f} s.",
        "",
    ]
    report = "\n".join(lines)
    print(report)
    args.out.write_text(report)
    return 0


if __name__ == "__main__":
    sys.exit(main())
