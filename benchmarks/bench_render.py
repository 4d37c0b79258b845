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
import sys
import time
from pathlib import Path

import numpy as np
import svgwrite

import svgfacets
from svgfacets import svg
from svgfacets.colors import hex_color
from svgfacets.measure.bench import machine as bench_machine
from svgfacets.measure.timing import samples as interleaved
from svgfacets.ordering import arrange, cull
from svgfacets.render import XML_HEADER, Stats, compose
from svgfacets.shadow import shadow_layer

HERE = Path(__file__).resolve().parent
TARGET_RATIO = 3.0


# --------------------------------------------------------------------------- the pipeline, stage by stage

STAGES = ("prepare", "shadow", "arrange", "compose", "to_svg")


def staged_render(scene, clock: dict[str, float] | None = None) -> tuple[str, Stats]:
    """``render(scene)`` with each stage's call timed: the same public calls, in the same
    order, as :func:`svgfacets.render.render`."""
    stats = Stats()
    t = time.perf_counter
    marks = [t()]
    frame = svgfacets.prepare(scene)
    marks.append(t())
    shadow = shadow_layer(frame)
    marks.append(t())
    arrangement = arrange(frame)
    marks.append(t())
    picture = compose(frame, arrangement, shadow, stats)
    marks.append(t())
    text = XML_HEADER + svg.to_svg(picture)
    marks.append(t())
    if clock is not None:
        for name, a, b in zip(STAGES, marks, marks[1:]):
            clock[name] = (b - a) * 1e3
    return text, stats


def stage_job(scene):
    """A job for the timing loop: one staged render, its stage times and their sum."""
    def run():
        clock: dict[str, float] = {}
        staged_render(scene, clock)
        clock["sum of stages"] = sum(clock.values())
        return clock
    return run


# --------------------------------------------------------------------------- baselines

def front_facets(frame):
    """The frame's facets that face the eye (two-sided ones always), as render() culls them."""
    facets = frame.facets
    return facets.take(cull(facets.normal, frame.view.eye, ~facets.two_sided))


def visible_geometry(scene):
    """The culled front facets of the scene, projected to screen px with render()'s view,
    plus their ramp colours (for the naive baseline). Computed once, outside the timings."""
    frame = svgfacets.prepare(scene)
    visible = front_facets(frame)
    screen = frame.view.project(visible.corners)                 # (m, 4, 2) float px
    fills = [hex_color(c) for c in frame.palettes[visible.shape, visible.index]]
    return screen, fills, frame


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
    """Floor + the minimum geometry: tessellate, normals, view, shade (all in prepare), cull,
    project, format."""
    def run():
        frame = svgfacets.prepare(scene)
        screen = frame.view.project(front_facets(frame).corners)
        return floor(screen, scene.canvas.width, scene.canvas.height)
    return run


# --------------------------------------------------------------------------- report

def machine() -> str:
    """The bench's machine line plus the versions this report depends on."""
    return (f"{bench_machine()}, svgwrite {getattr(svgwrite, '__version__', '?')}, "
            f"svgfacets {svgfacets.__version__}")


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
    samples = interleaved(jobs, runs, collect=True)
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
        "The stages are render()'s own public calls: *prepare* = `svgfacets.prepare` (tolerances, "
        "tessellation, normals, view, two-sided flip, shading, colour tables); *shadow* = "
        "`shadow.shadow_layer`; *arrange* = `ordering.arrange` (cull, ground split, order); *compose* = "
        "`render.compose` (hidden polygons, colour bands or painter runs, silhouette, ground, path "
        "formatting); *to_svg* = `svg.to_svg` + the XML header. "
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
        f"| render / (fastest floor + bare geometry: `prepare`, cull, project; {geometry_name}, "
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
