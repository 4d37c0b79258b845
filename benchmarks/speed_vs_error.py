"""Speed against error: tessellation level, shadow method and precision, measured in one run.

Run from the repository root: ``python benchmarks/speed_vs_error.py`` (``--quick``
drops the 512 level and takes fewer timing rounds). Writes
``benchmarks/speed_vs_error.md`` and, when matplotlib imports,
``benchmarks/speed_vs_error.png``; prints every table as it is produced.

Every error is measured against :func:`svgfacets.reference.reference`, the
exact per-pixel picture of the TRUE shapes under the render's own camera.
See the "Speed against error" section of benchmarks/README.md for the method.
"""

from __future__ import annotations

import argparse
import math
import platform
import re
import statistics
import sys
import time
from pathlib import Path

import numpy as np

import svgfacets as sf
from svgfacets.colors import parse_color
from svgfacets.metrics import hausdorff, outline
from svgfacets.reference import reference
from svgfacets.render import Stats, lit_facets, shadow_layer
from svgfacets.shadow import dot_grid

HERE = Path(__file__).resolve().parent
OUT_MD = HERE / "speed_vs_error.md"
OUT_PNG = HERE / "speed_vs_error.png"
SIZE = 400
WHITE = "#ffffff"
FINE = 8            # supersampling of the fine (sub-pixel) Hausdorff measurement
RESIDUAL = 12.0     # levels (Euclidean RGB) a colour may miss its two-colour blend model by

BG, SHAPE, GROUND, SHADOW = 0, 1, 2, 3


# --------------------------------------------------------------------------- scenes

def canvas(precision: int = 1, width: int = SIZE, height: int = SIZE) -> sf.Canvas:
    return sf.Canvas(width=width, height=height, background=WHITE, precision=precision)


#: Colours of the measuring twin: far from every ramp colour (the red ramp runs from
#: dark reds to (255, 250, 250), too close to a white page) and from each other.
PROBE = dict(background="#0000ff", ground="#00ff00", shadow="#00ffff")


def probe(scene: sf.Scene) -> sf.Scene:
    """The same scene, same geometry and same bytes but for three colour strings, in the
    measuring colours: errors are read from this twin's raster."""
    out = scene.replace(canvas=_with(scene.canvas, background=PROBE["background"]))
    if scene.ground is not None:
        out = out.replace(ground=_with(scene.ground, color=PROBE["ground"], shadow_color=PROBE["shadow"]))
    return out


def _with(obj, **changes):
    import dataclasses
    return dataclasses.replace(obj, **changes)


def sphere_scene(n: int | None = None, precision: int = 1) -> sf.Scene:
    """The seed figure on a 400 x 400 white canvas; ``n``: meridians = n, parallels = n / 2."""
    scene = sf.seed_scene().replace(canvas=canvas(precision))
    if n is not None:
        scene = scene.replace(shapes=(sf.sphere(meridians=n, parallels=max(1, n // 2)),))
    return scene


def torus_scene(n: int) -> sf.Scene:
    return sf.Scene([sf.torus(steps=[n, max(3, n // 2)])], ground=sf.Ground(z=-0.5), canvas=canvas())


# --------------------------------------------------------------------------- timing

def interleaved(jobs: dict, runs: int) -> dict:
    """One warm-up round, then ``runs`` rounds each running every job once; medians in ms."""
    for job in jobs.values():
        job()
    times = {name: [] for name in jobs}
    for _ in range(runs):
        for name, job in jobs.items():
            started = time.perf_counter()
            job()
            times[name].append((time.perf_counter() - started) * 1e3)
    return {name: statistics.median(values) for name, values in times.items()}


# --------------------------------------------------------------------------- classifying a raster

class Classifier:
    """Raster colours -> class (background, shape, ground, shadow) and ramp index.

    Every distinct colour of the picture is fitted as a blend ``a * p + (1 - a) * q``
    of two of the scene's pure colours (ramp colour with background / ground /
    shadow, or two of those three), which is what antialiasing makes at an edge.
    A colour not within :data:`RESIDUAL` levels of any such blend (a blend of
    two ramp colours at a band edge, say) is inside the shape. A blend's pixel
    takes the class of its larger part, so an edge pixel is "shape" when about
    half of it or more is covered: the raster's counterpart of the reference's
    pixel-centre sample. The ramp index of a shape pixel is that of the nearest
    ramp colour.
    """

    def __init__(self, scene: sf.Scene):
        self.ramp = scene.shapes[0].palette(scene.light).astype(float)
        others = [(BG, scene.canvas.background)]
        if scene.ground is not None:
            others += [(GROUND, scene.ground.color), (SHADOW, scene.ground.shadow_color)]
        self.other_classes = np.array([c for c, _ in others])
        self.others = np.array([parse_color(colour) for _, colour in others], float)
        self.cache: dict[int, tuple[int, int]] = {}

    @staticmethod
    def _blend(x, p, q):
        """Best blend of p (weight a) and q for every colour x: (residual, a), shapes (m, k)."""
        d = p - q                                          # (k, 3)
        dd = np.maximum((d * d).sum(-1), 1e-12)
        a = np.clip(((x[:, None, :] - q[None]) * d[None]).sum(-1) / dd, 0, 1)
        fit = q[None] + a[..., None] * d[None]
        return np.linalg.norm(x[:, None, :] - fit, axis=-1), a

    def nearest_index(self, colours: np.ndarray) -> np.ndarray:
        out = np.empty(len(colours), np.int64)
        for start in range(0, len(colours), 4096):
            part = colours[start:start + 4096]
            out[start:start + 4096] = np.argmin(((part[:, None, :] - self.ramp[None]) ** 2).sum(-1), axis=1)
        return out

    def classify_colours(self, colours: np.ndarray):
        m = len(colours)
        classes = np.full(m, SHAPE, np.int64)
        k = len(self.others)
        # Blends of two non-shape colours (or one alone).
        pairs = [(i, j) for i in range(k) for j in range(k) if i <= j]
        p = self.others[[i for i, _ in pairs]]
        q = self.others[[j for _, j in pairs]]
        res_o, a_o = self._blend(colours, p, q)
        best_o = np.argmin(res_o, axis=1)
        r_o = res_o[np.arange(m), best_o]
        a_best = a_o[np.arange(m), best_o]
        pi = np.array([i for i, _ in pairs])[best_o]
        qi = np.array([j for _, j in pairs])[best_o]
        other_class = np.where(a_best >= 0.5, self.other_classes[pi], self.other_classes[qi])
        # Blends of a ramp colour with a non-shape colour.
        r_s = np.full(m, np.inf)
        a_s = np.zeros(m)
        q_s = np.zeros(m, np.int64)
        for j in range(k):
            res, a = self._blend(colours, self.ramp, np.broadcast_to(self.others[j], self.ramp.shape))
            best = np.argmin(res, axis=1)
            r = res[np.arange(m), best]
            better = r < r_s
            r_s[better], a_s[better], q_s[better] = r[better], a[np.arange(m), best][better], j
        non_shape_blend = (r_o <= RESIDUAL) & (r_o <= r_s)
        classes[non_shape_blend] = other_class[non_shape_blend]
        minor_shape = ~non_shape_blend & (r_s <= RESIDUAL) & (a_s < 0.5)
        classes[minor_shape] = self.other_classes[q_s[minor_shape]]
        return classes, self.nearest_index(colours)

    def __call__(self, rgba: np.ndarray):
        rgb = rgba[..., :3].astype(np.int64)
        packed = (rgb[..., 0] << 16) | (rgb[..., 1] << 8) | rgb[..., 2]
        values, inverse = np.unique(packed.ravel(), return_inverse=True)
        todo = [v for v in values.tolist() if v not in self.cache]
        if todo:
            todo_arr = np.array(todo, np.int64)
            colours = np.stack([(todo_arr >> 16) & 255, (todo_arr >> 8) & 255, todo_arr & 255], -1).astype(float)
            classes, index = self.classify_colours(colours)
            for v, c, i in zip(todo, classes.tolist(), index.tolist()):
                self.cache[v] = (c, i)
        table = np.array([self.cache[v] for v in values.tolist()], np.int64)
        classes = table[inverse, 0].reshape(packed.shape)
        index = np.where(classes == SHAPE, table[inverse, 1].reshape(packed.shape), -1)
        return classes, index


# --------------------------------------------------------------------------- errors

def mask_errors(mine: np.ndarray, exact: np.ndarray) -> tuple[int, float]:
    """Symmetric-difference pixels and Hausdorff px between the two masks' outlines."""
    return int(np.count_nonzero(mine ^ exact)), hausdorff(outline(mine), outline(exact))


def iou(a: np.ndarray, b: np.ndarray) -> float:
    union = np.count_nonzero(a | b)
    return 1.0 if union == 0 else np.count_nonzero(a & b) / union


def shading_errors(classifier, index, exact) -> tuple[float, float]:
    """|ramp index difference| inside both masks; the reference's index goes through its
    colour and the nearest-colour rule too, so equal colours count as equal indices."""
    both = (index >= 0) & (exact.shape >= 0)
    if not both.any():
        return 0.0, 0.0
    canonical = classifier.nearest_index(classifier.ramp[exact.index[both]])
    diff = np.abs(index[both] - canonical)
    return float(diff.mean()), float(np.percentile(diff, 95))


def crop_box(mask: np.ndarray, pad: int = 4):
    rows, cols = np.flatnonzero(mask.any(axis=1)), np.flatnonzero(mask.any(axis=0))
    y0, y1 = max(rows[0] - pad, 0), min(rows[-1] + pad + 1, mask.shape[0])
    x0, x1 = max(cols[0] - pad, 0), min(cols[-1] + pad + 1, mask.shape[1])
    return int(x0), int(y0), int(x1 - x0), int(y1 - y0)


def cropped_svg(text: str, box, precision: int, fine: int) -> str:
    """The same SVG bytes, with the root's viewBox narrowed to ``box`` (px) and ``fine`` x its size."""
    x0, y0, w, h = box
    u = 10 ** precision
    root_end = text.index(">", text.index("<svg")) + 1
    root = text[:root_end]
    root = re.sub(r'viewBox="[^"]*"', f'viewBox="{x0 * u},{y0 * u},{w * u},{h * u}"', root)
    root = re.sub(r'\swidth="[^"]*"', f' width="{w * fine}"', root, count=1)
    root = re.sub(r'\sheight="[^"]*"', f' height="{h * fine}"', root, count=1)
    return root + text[root_end:]


def fine_reference(scene, view, box, fine):
    """The exact shape mask over ``box`` at ``fine`` x: the same camera, zoomed (no ground:
    it lies behind these shapes, so the shape mask is the same)."""
    x0, y0, w, h = box
    zoomed = scene.replace(
        ground=None, canvas=canvas(width=w * fine, height=h * fine),
        camera=sf.Camera(alpha=scene.camera.alpha, azimuth=scene.camera.azimuth, zoom=view.zoom * fine,
                         origin=((view.origin[0] - x0) * fine, (view.origin[1] - y0) * fine)))
    return reference(zoomed).shape >= 0


# --------------------------------------------------------------------------- tables

def table(headers, rows, align=None) -> str:
    align = align or ["---"] + ["---:"] * (len(headers) - 1)
    lines = ["| " + " | ".join(headers) + " |", "|" + "|".join(align) + "|"]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def fmt(value, digits=2):
    if isinstance(value, float) and math.isinf(value):
        return "inf"
    return f"{value:.{digits}f}"


# --------------------------------------------------------------------------- 1. tessellation sweep

def sweep(name, make, levels, runs, shadow: bool):
    scenes = {n: make(n) for n in levels}
    stats, texts = {}, {}
    for n, scene in scenes.items():
        stats[n] = Stats()
        texts[n] = sf.render(scene, stats=stats[n])
    times = interleaved({n: (lambda s=scene: sf.render(s)) for n, scene in scenes.items()}, runs)
    classifier = Classifier(probe(scenes[levels[0]]))
    refs: dict = {}
    fine_refs: dict = {}
    rows, data = [], []
    for n in levels:
        scene = scenes[n]
        ref = refs.get("r")
        # The camera is fitted to the facets and the ground; the ground fixes it here,
        # but a reference is recomputed whenever the fitted view changes.
        facets_view = lit_facets(scene, Stats())[4]
        key = (facets_view.zoom, facets_view.origin)
        if refs.get("key") != key:
            ref = reference(scene)
            refs.update(key=key, r=ref)
        probe_text = sf.render(probe(scene))
        assert len(probe_text) == len(texts[n]), "the measuring twin must differ in colours only"
        raster = sf.rasterize(probe_text)
        classes, index = classifier(raster)
        exact = ref.shape >= 0
        sym, haus = mask_errors(classes == SHAPE, exact)
        s_mean, s_p95 = shading_errors(classifier, index, ref)
        box = crop_box(exact | (classes == SHAPE))
        if fine_refs.get("key") != (key, box):
            fine_refs.update(key=(key, box), m=fine_reference(scene, ref.view, box, FINE))
        fine_classes, _ = classifier(sf.rasterize(cropped_svg(probe_text, box, scene.canvas.precision, FINE)))
        fine_haus = hausdorff(outline(fine_classes == SHAPE), outline(fine_refs["m"])) / FINE
        row = dict(n=n, steps=(f"{n} x {n // 2}" if name == "sphere" else f"{n} x {max(3, n // 2)}"),
                   ms=times[n], bytes=len(texts[n].encode()), facets=stats[n].facets, drawn=stats[n].drawn,
                   sym=sym, haus=haus, fine=fine_haus, s_mean=s_mean, s_p95=s_p95)
        cells = [row["steps"], fmt(row["ms"], 1), f"{row['bytes']:,}", f"{row['drawn']:,}", f"{sym:,}",
                 fmt(haus), fmt(fine_haus, 3), fmt(s_mean), fmt(s_p95, 1)]
        if shadow:
            mine = classes == SHADOW
            row["shadow_iou"] = iou(mine, ref.shadow)
            row["shadow_haus"] = hausdorff(outline(mine), outline(ref.shadow))
            cells += [fmt(row["shadow_iou"], 4), fmt(row["shadow_haus"])]
        print(f"  {name} {row['steps']}: {fmt(row['ms'], 1)} ms, {row['bytes']:,} B, "
              f"silhouette {sym} px / {fmt(haus)} px / fine {fmt(fine_haus, 3)} px", flush=True)
        rows.append(cells)
        data.append(row)
    headers = ["steps", "median ms", "bytes", "facets drawn", "silhouette px (sym. diff.)",
               "Hausdorff px (1x)", f"Hausdorff px (at {FINE}x)", "shading mean", "shading p95"]
    if shadow:
        headers += ["shadow IoU", "shadow Hausdorff px"]
    return table(headers, rows), data


# --------------------------------------------------------------------------- 2. dot grid vs polygon

def dot_circles(points, view, precision, fill="#004000") -> str:
    """The seed's drawing of the dot grid: a 1 px circle per shadowed ground point."""
    u = 10 ** precision
    screen = np.rint(view.project(points) * u).astype(np.int64)
    r = u  # 1 px
    return f'<g fill="{fill}">' + "".join(
        '<circle cx="%d" cy="%d" r="%d" />' % (x, y, r) for x, y in screen.tolist()) + "</g>"


def shadows(runs):
    scene = sphere_scene()
    sphere = scene.shapes[0]
    light, ground = scene.light.direction, scene.ground
    facets, normals, two_sided, _, camera = lit_facets(scene, Stats())
    precision = scene.canvas.precision
    no_shadow = scene.replace(ground=sf.Ground(shadow=False))

    def dots():
        return dot_grid(light, sphere.center, sphere.radius, ground.z)

    def dots_drawn():
        return dot_circles(dots(), camera, precision)

    jobs = {
        "dot grid (dot_grid only)": dots,
        "dot grid + 1 px circles": dots_drawn,
        "polygon (shadow_layer)": lambda: shadow_layer(scene, facets, normals, two_sided, camera),
        "render with shadow": lambda: sf.render(scene),
        "render, Ground(shadow=False)": lambda: sf.render(no_shadow),
    }
    times = interleaved(jobs, runs)
    ref = reference(scene)
    twin = probe(scene)
    classifier = Classifier(twin)

    polygon_svg = sf.render(scene)
    plain_svg = sf.render(no_shadow)
    marker = f'fill="{ground.color}" />'
    at = plain_svg.index(marker) + len(marker)
    circles = dot_circles(dots(), camera, precision)
    dot_svg = plain_svg[:at] + circles + plain_svg[at:]
    count = len(dots())
    # The measured twins: the same drawings in the measuring colours.
    twin_plain = sf.render(probe(no_shadow))
    marker = f'fill="{twin.ground.color}" />'
    at = twin_plain.index(marker) + len(marker)
    twin_dots = twin_plain[:at] + dot_circles(dots(), camera, precision, twin.ground.shadow_color) + twin_plain[at:]

    results = {}
    for label, text in (("polygon", sf.render(twin)), ("dot grid", twin_dots)):
        classes, _ = classifier(sf.rasterize(text))
        mine = classes == SHADOW
        results[label] = (iou(mine, ref.shadow), hausdorff(outline(mine), outline(ref.shadow)),
                          int(np.count_nonzero(mine ^ ref.shadow)))
    shadow_cost = times["render with shadow"] - times["render, Ground(shadow=False)"]
    rows = [
        ["dot grid (seed, step 0.01)", fmt(times["dot grid (dot_grid only)"], 2),
         fmt(times["dot grid + 1 px circles"], 2), f"{count:,} dots",
         f"{len(circles.encode()):,}", f"{len(dot_svg.encode()):,}",
         fmt(results["dot grid"][0], 4), f"{results['dot grid'][2]:,}", fmt(results["dot grid"][1])],
        ["polygon (svgfacets)", fmt(times["polygon (shadow_layer)"], 2), fmt(shadow_cost, 2), "1 path",
         f"{len(polygon_svg.encode()) - len(plain_svg.encode()):,}", f"{len(polygon_svg.encode()):,}",
         fmt(results["polygon"][0], 4), f"{results['polygon'][2]:,}", fmt(results["polygon"][1])],
    ]
    headers = ["shadow", "geometry ms", "geometry + drawing ms", "elements", "shadow bytes",
               "figure bytes", "IoU", "px in one only", "Hausdorff px"]
    note = (f"Render times of the whole figure: {fmt(times['render with shadow'], 1)} ms with the shadow, "
            f"{fmt(times['render, Ground(shadow=False)'], 1)} ms without. For the dot grid, *geometry + drawing* "
            "is `dot_grid` plus projecting the points and writing the circles; for the polygon it is the "
            "render time with the shadow minus the render time without (noisy: a difference of two medians). "
            "*shadow bytes*: the `<g>` of circles, or what the shadow adds to the SVG (its path and clip path).")
    return table(headers, rows), note


# --------------------------------------------------------------------------- 3. visibility

def visibility_section() -> str:
    path = HERE / "visibility.md"
    if not path.exists():
        return "benchmarks/visibility.md does not exist: run `python benchmarks/bench_visibility.py` to make it."
    text = path.read_text().strip()
    body = "\n".join(line for line in text.splitlines() if not line.startswith("# "))
    return ("Copied from benchmarks/visibility.md (made by `python benchmarks/bench_visibility.py`; "
            "not re-timed here):\n\n" + body.strip())


# --------------------------------------------------------------------------- 4. precision

def precision_section(runs):
    scenes = {p: sphere_scene(precision=p) for p in (0, 1, 2, 3)}
    times = interleaved({p: (lambda s=s: sf.render(s)) for p, s in scenes.items()}, runs)
    ref = reference(scenes[1])     # precision does not change the camera
    classifier = Classifier(probe(scenes[1]))
    rows = []
    for p, scene in scenes.items():
        text = sf.render(scene)
        classes, index = classifier(sf.rasterize(sf.render(probe(scene))))
        sym, haus = mask_errors(classes == SHAPE, ref.shape >= 0)
        shadow = classes == SHADOW
        s_mean, s_p95 = shading_errors(classifier, index, ref)
        rows.append([str(p), f"{10.0 ** -p:g} px", fmt(times[p], 1), f"{len(text.encode()):,}", f"{sym:,}",
                     fmt(haus), fmt(s_mean), fmt(iou(shadow, ref.shadow), 4),
                     fmt(hausdorff(outline(shadow), outline(ref.shadow)))])
        print(f"  precision {p}: {len(text.encode()):,} B, silhouette {sym} px", flush=True)
    headers = ["precision", "grid", "median ms", "bytes", "silhouette px (sym. diff.)", "Hausdorff px",
               "shading mean", "shadow IoU", "shadow Hausdorff px"]
    return table(headers, rows)


# --------------------------------------------------------------------------- 5. what to pick

def pick(data) -> str:
    def first(limit):
        for row in data:
            if row["fine"] <= limit:
                return row
        return None

    parts = []
    for limit, label in ((0.5, "on screen (1x)"), (0.25, "for print at 2x")):
        row = first(limit)
        if row is None:
            parts.append(f"{label}, no level measured keeps the silhouette within {limit} px")
        else:
            parts.append(f"{label}, the coarsest sphere level whose silhouette Hausdorff error is "
                         f"<= {limit} px is **{row['steps']}** ({fmt(row['fine'], 3)} px; "
                         f"{fmt(row['ms'], 1)} ms, {row['bytes']:,} bytes, {row['drawn']:,} facets drawn)")
    default = next((r for r in data if r["n"] == 256), None)
    text = "**What to pick.** " + "; ".join(parts)[0].upper() + "; ".join(parts)[1:] + "."
    text += (f" The Hausdorff error used here is the one measured at {FINE}x over the sphere's box "
             f"(resolution 1/{FINE} px); the 1x pixel Hausdorff cannot resolve half a pixel (it is 0, 1, "
             "1.41, ... px) and stays at 1 px even for fine meshes, because some true edge passes "
             "within a hair of a pixel centre.")
    if default is not None:
        text += (f" For scale: the 256 x 128 level costs {fmt(default['ms'], 1)} ms and "
                 f"{default['bytes']:,} bytes.")
    return text


# --------------------------------------------------------------------------- plot

def plot(sphere_data, torus_data) -> str:
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return "matplotlib is not importable (`pip install '.[bench]'`): no plot was made."
    fig, axes = plt.subplots(2, 2, figsize=(10, 8))
    for name, data in (("sphere figure", sphere_data), ("torus", torus_data)):
        ms = [r["ms"] for r in data]
        size = [r["bytes"] for r in data]
        sym = [max(r["sym"], 0.5) for r in data]
        fine = [r["fine"] for r in data]
        for ax, x in ((axes[0, 0], ms), (axes[0, 1], size)):
            ax.loglog(x, sym, "o-", label=name)
        for ax, x in ((axes[1, 0], ms), (axes[1, 1], size)):
            ax.loglog(x, fine, "o-", label=name)
    axes[0, 0].set_ylabel("silhouette px in one only (1x)")
    axes[1, 0].set_ylabel(f"silhouette Hausdorff px (at {FINE}x)")
    for ax in axes[:, 0]:
        ax.set_xlabel("median render ms")
    for ax in axes[:, 1]:
        ax.set_xlabel("SVG bytes")
    for ax in axes.ravel():
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    for ax in axes[1]:
        ax.axhline(0.5, color="grey", ls="--", lw=0.8)
        ax.axhline(0.25, color="grey", ls=":", lw=0.8)
    fig.suptitle("svgfacets: speed against silhouette error (400 x 400)")
    fig.tight_layout()
    fig.savefig(OUT_PNG, dpi=100)
    plt.close(fig)
    return f"Plot: `benchmarks/{OUT_PNG.name}`."


# --------------------------------------------------------------------------- main

def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="levels up to 256 and 3 timing rounds")
    parser.add_argument("--runs", type=int, default=None, help="timing rounds (default 5, 3 with --quick)")
    args = parser.parse_args(argv)
    runs = args.runs or (3 if args.quick else 5)
    levels = [8, 16, 32, 64, 128, 256] + ([] if args.quick else [512])
    started = time.perf_counter()

    sections = []

    def emit(title, body):
        print(f"\n## {title}\n\n{body}\n", flush=True)
        sections.append(f"## {title}\n\n{body}\n")

    print("1. tessellation sweep: sphere figure", flush=True)
    sphere_table, sphere_data = sweep("sphere", lambda n: sphere_scene(n), levels, runs, shadow=True)
    emit("1a. Sphere figure (seed scene, 400 x 400): meridians = n, parallels = n / 2", sphere_table)
    print("1. tessellation sweep: torus", flush=True)
    torus_table, torus_data = sweep("torus", torus_scene, levels, runs, shadow=False)
    emit("1b. Torus (`torus(steps=[n, n / 2])`, Ground(z=-0.5), 400 x 400)", torus_table)

    print("2. dot grid vs polygon shadow", flush=True)
    shadow_table, shadow_note = shadows(runs)
    emit("2. The seed's dot-grid shadow against the polygon shadow (seed sphere 150 x 150, 400 x 400)",
         shadow_table + "\n\n" + shadow_note)

    emit("3. Painter against exact order", visibility_section())

    print("4. precision", flush=True)
    emit("4. Coordinate precision (seed figure, 150 x 150 sphere, 400 x 400)", precision_section(runs))

    plot_note = plot(sphere_data, torus_data)
    print(plot_note)
    elapsed = time.perf_counter() - started
    head = [
        "# Speed against error",
        "",
        pick(sphere_data),
        "",
        f"Machine: {platform.machine()}, Python {platform.python_version()}; medians of {runs} interleaved "
        f"rounds after a warm-up, one process{' (--quick)' if args.quick else ''}; whole run "
        f"{elapsed:.0f} s. Absolute ms are noisy, compare within a table. Errors are against "
        "`svgfacets.reference.reference` (the true shapes, one ray per pixel centre, the render's camera), "
        "on a white background; see benchmarks/README.md, \"Speed against error\", for how masks and "
        f"indices are read from the raster. {plot_note}",
        "",
    ]
    OUT_MD.write_text("\n".join(head) + "\n" + "\n".join(sections))
    print("\n" + "\n".join(head[:3]))
    print(f"wrote {OUT_MD.relative_to(HERE.parent)} in {elapsed:.0f} s")


if __name__ == "__main__":
    main()
