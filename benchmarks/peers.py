"""Compare svgfacets with matplotlib's mplot3d and svg3d on the seed's sphere, in one run.

Run from the repository root::

    pip install '.[bench]'                 # matplotlib and svg3d (both optional)
    python benchmarks/peers.py             # ~80 s on 2 cores

Every tool draws the same facets: the seed's 150 x 150 UV sphere
(``svgfacets.sphere().corners()``, zero-area facets dropped as render() does),
coloured by svgfacets' own shading (``svgfacets.lighting.shade`` on every
facet, the red ramp). The peers get all the facets and sort them themselves,
as their users do; svgfacets renders ``seed_scene()`` (the sphere, plus its
ground and cast shadow). The peers are framed so that the sphere lands on
the same pixels as in svgfacets' picture (same zoom, same centre), so seam
counts compare like for like.

Times are the median of ``--runs`` interleaved rounds after one warm-up round
(``svgfacets.measure.timing``, as in bench_render.py): each round renders with every tool once. A peer
that does not import is skipped with a note. Prints a Markdown report and
writes it to ``benchmarks/peers.md``. See benchmarks/README.md.
"""

from __future__ import annotations

import argparse
import io
import re
import sys
import time
from pathlib import Path

import numpy as np

import svgfacets
import svgfacets.svg
from svgfacets.measure.bench import machine
from svgfacets.measure.oracle import draw_list, erode, zbuffer
from svgfacets.measure.seams import seam_pixels
from svgfacets.measure.timing import samples

HERE = Path(__file__).resolve().parent
#: A pixel more than this many levels outside the range of its samples is a seam pixel.
SEAM_LEVELS = 4
XML_HEADER = '<?xml version="1.0" encoding="utf-8" ?>\n'
FACTOR = 4                       # the reference raster's samples per pixel, per axis
METHODS = ("difference", "range")   # seam methods, in order of preference
TARGETS = {"matplotlib": 25.0, "svg3d": 50.0}    # svgfacets at least this many times faster


# --------------------------------------------------------------------------- the common input

class Sphere:
    """The seed's sphere facets, their colours and svgfacets' framing of them."""

    def __init__(self, scene):
        frame = svgfacets.prepare(scene)
        facets = frame.facets
        self.corners = facets.corners                                 # (n, 4, 3)
        self.rgb = frame.palettes[facets.shape, facets.index]        # (n, 3) uint8
        self.fills = ["#%02x%02x%02x" % tuple(c) for c in self.rgb.tolist()]
        self.view = frame.view
        self.width, self.height = scene.canvas.width, scene.canvas.height


# --------------------------------------------------------------------------- matplotlib

def matplotlib_job(sphere: Sphere):
    """Poly3DCollection of every facet, ortho, elev 45 / azim -135, 8 x 8 in at 100 dpi."""
    from matplotlib.figure import Figure
    from mpl_toolkits.mplot3d import proj3d
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    facecolors = sphere.rgb / 255.0

    def figure(rect):
        fig = Figure(figsize=(8, 8), dpi=100)
        ax = fig.add_axes(rect, projection="3d")
        ax.add_collection3d(Poly3DCollection(sphere.corners, facecolors=facecolors))
        ax.set_xlim(-1, 1)
        ax.set_ylim(-1, 1)
        ax.set_zlim(-1, 1)
        ax.set_box_aspect((1, 1, 1))
        ax.set_proj_type("ortho")
        ax.view_init(elev=45, azim=-135)
        ax.set_axis_off()
        return fig, ax

    def mapping(rect):
        """Screen px (y down) of the world origin, and px per world unit."""
        fig, ax = figure(rect)
        fig.canvas.draw()
        points = np.array([[0.0, 0.0, 0.0], sphere.view.right, sphere.view.up])
        x, y, _ = proj3d.proj_transform(points[:, 0], points[:, 1], points[:, 2], ax.get_proj())
        px = ax.transData.transform(np.column_stack([x, y]))
        px[:, 1] = fig.bbox.height - px[:, 1]
        zoom = np.linalg.norm(px[1:] - px[0], axis=1)
        return px[0], zoom

    # Frame the sphere as svgfacets does: scale and move the axes (outside the timings).
    centre, zoom = mapping((0, 0, 1, 1))
    k = sphere.view.zoom / zoom.mean()
    target = np.array(sphere.view.origin)
    middle = target - k * (centre - np.array([sphere.width, sphere.height]) / 2)
    rect = (middle[0] / sphere.width - k / 2, 1 - middle[1] / sphere.height - k / 2, k, k)
    centre, zoom = mapping(rect)
    misfit = max(np.abs(centre - target).max(), np.abs(zoom - sphere.view.zoom).max())

    def run():
        fig, _ = figure(rect)
        buffer = io.StringIO()
        fig.savefig(buffer, format="svg")
        return buffer.getvalue()

    import matplotlib
    return run, f"matplotlib {matplotlib.__version__}", misfit


# --------------------------------------------------------------------------- svg3d

def orthographic(half: float, near: float, far: float) -> np.ndarray:
    """OpenGL's glOrtho for a square [-half, half] view, transposed (svg3d multiplies row vectors)."""
    m = np.zeros((4, 4))
    m[0, 0] = m[1, 1] = 1.0 / half
    m[2, 2] = -2.0 / (far - near)
    m[2, 3] = -(far + near) / (far - near)
    m[3, 3] = 1.0
    return m.T


def svg3d_job(sphere: Sphere):
    """svg3d's Engine/View/Mesh with an orthographic projection; the shader returns each face's fill."""
    import svg3d
    import svgwrite
    from svg3d.view import Viewport

    fills = sphere.fills
    faces = list(sphere.corners)
    distance = 10.0
    look_at = svg3d.get_lookat_matrix(np.zeros(3), sphere.view.eye * distance, (0.0, 0.0, 1.0))
    # NDC [-1, 1] covers +-half world units; the viewport maps that to svgfacets' px.
    half = max(sphere.width, sphere.height) / sphere.view.zoom
    side = 2 * half * sphere.view.zoom
    ox, oy = sphere.view.origin
    viewport = Viewport(ox - side / 2, oy - side / 2, side, side)
    projection = orthographic(half, distance - 2, distance + 2)

    def shader(face_index, mesh):
        return {"fill": fills[face_index]}

    def run():
        mesh = svg3d.Mesh(faces, shader=shader)
        view = svg3d.View(look_at, projection, [mesh], viewport=viewport)
        # Engine.render(filename, size, viewbox) is exactly these calls, then drawing.save().
        drawing = svgwrite.Drawing(size=(sphere.width, sphere.height),
                                   viewBox=f"0 0 {sphere.width} {sphere.height}")
        svg3d.Engine([view])._draw(drawing)
        return XML_HEADER + drawing.tostring()

    from importlib.metadata import version
    return run, f"svg3d {version('svg3d')}", 0.0


PEERS = {"matplotlib": ("matplotlib", matplotlib_job), "svg3d": ("svg3d", svg3d_job)}


# --------------------------------------------------------------------------- seams

def crisp(text: str) -> str:
    """The same SVG drawn without antialiasing (cairosvg honours an inherited shape-rendering)."""
    return re.sub(r"<svg\b", '<svg shape-rendering="crispEdges"', text, count=1)


def opaque(rgba: np.ndarray) -> np.ndarray:
    """RGB float over white (what a page shows behind a transparent SVG)."""
    alpha = rgba[..., 3:4].astype(float) / 255.0
    return rgba[..., :3].astype(float) * alpha + 255.0 * (1.0 - alpha)


def seam_counts(text: str, width: int, height: int, silhouette=None) -> dict[str, int]:
    """Seam pixels of ``text``'s cairosvg raster by two methods, and the pixels checked.

    A pixel is checked when it lies inside the silhouette, beyond its 1 px
    rim. Both methods compare the 800 x 800 raster with a conflation-free
    reference: the same SVG drawn without antialiasing at 4x (``crisp``), so
    that every sample is exactly one facet's colour.

    * ``difference``: a seam pixel differs by more than 4 levels in some
      channel from the reference averaged over its 4 x 4 samples;
    * ``range``: a seam pixel leaves [min - 4, max + 4], in some channel, of
      the colours of the reference's samples in and around it (its 4 x 4
      samples and the ring of samples around them, 6 x 6): the tests' rule
      (tests/helpers.py), with the facets that touch the pixel read from the
      peer's own picture instead of svgfacets' geometry.

    ``silhouette`` is the (h, w) count of covered samples (16 = inside); by
    default, the reference's samples that are not the page (white or
    transparent), with each row filled between its ends (the sphere is convex).
    """
    image = opaque(svgfacets.rasterize(text, width=width, height=height))
    big = svgfacets.rasterize(crisp(text), width=width * FACTOR, height=height * FACTOR)
    samples = np.rint(opaque(big)).astype(np.uint8)
    reference = samples.reshape(height, FACTOR, width, FACTOR, 3).mean(axis=(1, 3))
    if silhouette is None:
        rows = ~((big[..., 3] == 0) | np.all(big == 255, axis=-1))
        index = np.arange(rows.shape[1])
        found = rows.any(axis=1)
        first = np.where(found, np.argmax(rows, axis=1), rows.shape[1])
        last = np.where(found, rows.shape[1] - 1 - np.argmax(rows[:, ::-1], axis=1), -1)
        inside = (index >= first[:, None]) & (index <= last[:, None])
        silhouette = inside.reshape(height, FACTOR, width, FACTOR).sum(axis=(1, 3))
    checked = erode(silhouette == FACTOR * FACTOR, 1)
    low, high = _block_range(samples, height, width)
    outside = np.any((image < low - SEAM_LEVELS) | (image > high + SEAM_LEVELS), axis=-1)
    differs = np.any(np.abs(image - reference) > SEAM_LEVELS, axis=-1)
    return {"difference": int((checked & differs).sum()), "range": int((checked & outside).sum()),
            "checked": int(checked.sum())}


def _block_range(samples: np.ndarray, height: int, width: int):
    """Channel-wise min and max over each pixel's samples plus a one-sample ring (6 x 6)."""
    padded = np.pad(samples, ((1, 1), (1, 1), (0, 0)), mode="edge")
    span = FACTOR + 2
    low_rows = np.minimum.reduce([padded[k:k + FACTOR * height:FACTOR] for k in range(span)])
    high_rows = np.maximum.reduce([padded[k:k + FACTOR * height:FACTOR] for k in range(span)])
    low = np.minimum.reduce([low_rows[:, k:k + FACTOR * width:FACTOR] for k in range(span)])
    high = np.maximum.reduce([high_rows[:, k:k + FACTOR * width:FACTOR] for k in range(span)])
    return low.astype(float), high.astype(float)


def svgfacets_silhouette(scene) -> np.ndarray:
    """Covered samples per pixel of svgfacets' drawn facets: the z-buffer oracle's samples
    (:func:`svgfacets.measure.oracle.zbuffer`, pixel-centre samples on a 4 x 4 grid)."""
    screen, _, _, depth = draw_list(scene)
    width, height = scene.canvas.width, scene.canvas.height
    winner = zbuffer(screen, depth, width, height, factor=FACTOR)
    return (winner >= 0).reshape(height, FACTOR, width, FACTOR).sum(axis=(1, 3))


def without_underlay(fn):
    saved = svgfacets.svg.UNDERLAY_WIDTH
    svgfacets.svg.UNDERLAY_WIDTH = None
    try:
        return fn()
    finally:
        svgfacets.svg.UNDERLAY_WIDTH = saved


# --------------------------------------------------------------------------- run

def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5, help="timed rounds after one warm-up (default 5)")
    parser.add_argument("--out", type=Path, default=HERE / "peers.md")
    args = parser.parse_args(argv)
    runs = max(1, args.runs)
    wall = time.perf_counter()

    scene = svgfacets.seed_scene()
    sphere = Sphere(scene)
    width, height = sphere.width, sphere.height
    jobs = {"svgfacets": lambda: svgfacets.render(scene)}
    versions = {"svgfacets": f"svgfacets {svgfacets.__version__}"}
    notes = []
    texts = {"svgfacets": jobs["svgfacets"]()}
    for name, (module, make) in PEERS.items():
        try:
            __import__(module)
        except ImportError as error:
            note = f"{name}: skipped ({module} does not import: {error}; `pip install '.[bench]'`)"
            print(note, file=sys.stderr)
            notes.append(note)
            continue
        try:
            run, version, misfit = make(sphere)
            texts[name] = run()          # kept for sizes and seams (the timed runs' are not)
        except Exception as error:       # an API this script does not know: skip, say why
            note = f"{name}: skipped (it failed: {type(error).__name__}: {error})"
            print(note, file=sys.stderr)
            notes.append(note)
            continue
        jobs[name], versions[name] = run, version
        if misfit > 0.05:
            notes.append(f"{name}: framing differs from svgfacets' by up to {misfit:.2f} px")

    median = {name: float(np.median(v)) for name, v in samples(jobs, runs, collect=True).items()}
    timing = time.perf_counter() - wall

    # The seam method, checked on svgfacets' own output first: it must find
    # 0 seam pixels, and many once the underlay is disabled.
    silhouette = svgfacets_silhouette(scene)
    counts = {"svgfacets": seam_counts(texts["svgfacets"], width, height, silhouette)}
    bare = seam_counts(without_underlay(lambda: svgfacets.render(scene)), width, height, silhouette)
    exact = (seam_pixels(texts["svgfacets"])[0],
             seam_pixels(without_underlay(lambda: svgfacets.render(scene)))[0])
    passes = {m: counts["svgfacets"][m] == 0 and bare[m] > 1000 for m in METHODS}
    method = next((m for m in METHODS if passes[m]), None)
    for m in METHODS:
        if not passes[m]:
            print(f"seam method '{m}' fails on svgfacets' output ({counts['svgfacets'][m]:,} with the "
                  f"underlay, {bare[m]:,} without); "
                  + (f"using '{method}'" if method else "no method passes"), file=sys.stderr)
    for name in jobs:
        if name != "svgfacets":
            counts[name] = seam_counts(texts[name], width, height)
    elapsed = time.perf_counter() - wall

    base = median["svgfacets"]
    size = {name: len(text.encode("utf-8")) for name, text in texts.items()}
    shown = method or METHODS[-1]
    seams = {name: counts[name][shown] for name in jobs}
    lines = [
        "# svgfacets against other SVG renderers",
        "",
        f"Machine: {machine()}" + "".join(f", {v}" for k, v in versions.items() if k != "svgfacets") + ".",
        "",
        f"Command: `python benchmarks/peers.py{f' --runs {runs}' if runs != 5 else ''}`. "
        f"The same {len(sphere.corners):,} facets (the seed's "
        "150 x 150 UV sphere) in svgfacets' colours, 800 x 800 px, orthographic, elevation 45, "
        "azimuth 225 (matplotlib's -135), the sphere on the same pixels in every picture. "
        "svgfacets renders `seed_scene()` (with the ground and the cast shadow); the peers get "
        "every facet and sort them themselves. Each time is the median of "
        f"{runs} interleaved rounds after a warm-up, in this one process; the ratio is the tool's "
        "median over svgfacets' from the same rounds.",
        "",
        "| tool | median ms | ratio | bytes | seam pixels (of checked) |",
        "|---|---:|---:|---:|---:|",
    ]
    for name in jobs:
        ratio = "1x" if name == "svgfacets" else f"{median[name] / base:.1f}x"
        lines.append(f"| {versions[name]} | {median[name]:.1f} | {ratio} | {size[name]:,} | "
                     f"{seams[name]:,} (of {counts[name]['checked']:,}) |")
    lines += [
        "",
        f"Seam pixels (method: *{shown}*): inside the tool's own silhouette, beyond its 1 px rim, "
        "pixels of the cairosvg raster (`svgfacets.rasterize`, 800 x 800) compared with the same "
        "SVG drawn without antialiasing (`shape-rendering=\"crispEdges\"` on the root) at "
        "3200 x 3200, where every sample is one facet's colour. *difference*: more than 4 levels "
        "from the 4 x 4 average, in some channel. *range*: more than 4 levels outside the range "
        "of the sample colours in and around the pixel (6 x 6 samples), in some channel: the "
        "tests' rule, with the facets touching the pixel read from the tool's own picture. "
        "Pages behind transparent SVGs are white.",
        "",
        "Check of the methods on svgfacets' output (seam pixels with the underlay, and with "
        "`svgfacets.svg.UNDERLAY_WIDTH = None`; it must give 0, and many):",
        "",
        "| method | with the underlay | without | check |",
        "|---|---:|---:|---|",
    ]
    for m in METHODS:
        lines.append(f"| {m} | {counts['svgfacets'][m]:,} | {bare[m]:,} | {'passed' if passes[m] else 'FAILED'} |")
    lines += [
        f"| issue 11's rule (`svgfacets.measure.seams.seam_pixels`: antialiased against crispEdges "
        f"raster, 3 x 3 range, 32 levels) | "
        f"{exact[0]:,} | {exact[1]:,} | reference |",
        "",
        ("The table uses the first method that passes." if method else
         "NO method passed: the seam counts above do not measure seams."),
        "",
        "The other method's counts, for the record: " + ", ".join(
            f"{n} {counts[n][[m for m in METHODS if m != shown][0]]:,}" for n in jobs) + ".",
        "",
        "## Against the project's targets",
        "",
        "| target | measured | |",
        "|---|---|---|",
    ]
    if len(jobs) == 1:
        lines.append("| (no peer ran) | | |")
    for name, times in TARGETS.items():
        if name in median:
            ratio = median[name] / base
            lines.append(f"| at least {times:.0f}x faster than {name} | {ratio:.1f}x | "
                         f"{'met' if ratio >= times else 'NOT met'} |")
    peers_seams = {n: seams[n] for n in jobs if n != "svgfacets"}
    if peers_seams:
        many = all(v >= 10_000 for v in peers_seams.values())
        listed = ", ".join(f"{n} {v:,}" for n, v in peers_seams.items())
        lines.append(f"| 0 seam pixels where the peers show tens of thousands | svgfacets "
                     f"{seams['svgfacets']:,}; {listed} | "
                     f"{'met' if seams['svgfacets'] == 0 and many and method else 'NOT met'} |")
    if "matplotlib" in size:
        share = size["svgfacets"] / size["matplotlib"]
        lines.append(f"| at most half matplotlib's bytes | {share:.1%} of them | "
                     f"{'met' if share <= 0.5 else 'NOT met'} |")
    lines += [""]
    if notes:
        lines += ["Notes: " + "; ".join(notes) + ".", ""]
    lines += [f"Wall time: {elapsed:.0f} s ({timing:.0f} s of it timing).", ""]
    report = "\n".join(lines)
    print(report)
    args.out.write_text(report)
    return 0 if method else 1


if __name__ == "__main__":
    sys.exit(main())
