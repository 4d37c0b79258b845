"""Speed against error, measured in one run: the report of ``svgfacets bench``.

For the sphere figure and a torus at a sweep of tessellation levels, for
every gallery scene, for the seed's dot-grid shadow against the polygon
shadow, for the painter's order against the exact order and for the
coordinate precision: the median render time, the bytes, the facets drawn
and the errors. :func:`run` measures and returns the Markdown (and a PNG
plot when matplotlib imports); :func:`write` writes them atomically.

Errors are measured against :func:`svgfacets.reference.reference`, the exact
per-pixel picture of the TRUE shapes under the render's own camera, and
visibility against the z-buffer of the render's own facets
(:func:`svgfacets.metrics.wrong_pixels_against_zbuffer`). The method is
described in benchmarks/README.md, "Speed against error".
"""

from __future__ import annotations

import dataclasses
import io
import math
import os
import platform
import re
import sys
import time
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path

import numpy as np

from .. import tolerance
from ..animation import frame_scenes
from ..colors import hex_color, parse_color
from ..frame import prepare
from ..render import Stats, render
from ..scene import Camera, Canvas, Ground, Scene, gallery_scenes, load_scene, seed_scene
from ..shadow import dot_grid, shadow_layer
from ..shapes import sphere, torus
from ..writer import OutputError, write_atomic
from .metrics import distance_transform, hausdorff, outline
from .oracle import wrong_pixels_against_zbuffer
from .raster import rasterize
from .reference import reference
from .timing import interleaved

MARKDOWN = "speed_vs_error.md"
PLOT = "speed_vs_error.png"
WHITE = "#ffffff"
#: Levels 4 to 1024: the torus needs 3 steps around its tube, and 1024 x 512
#: facets stay under the default facet limit.
LEVEL_RANGE = (4, 1024)
RUNS_RANGE = (1, 101)
#: Levels (Euclidean RGB) a colour may miss its two-colour blend model by.
RESIDUAL = 12.0
BG, SHAPE, GROUND, SHADOW = 0, 1, 2, 3
DASH = "—"

#: The hard visibility scenes of the gallery (bench_visibility.py's set).
HARD = ("14-tori-chain", "15-woven-bars", "16-crossing-quads", "17-sunk-sphere",
        "18-torus-and-sphere", "19-long-and-small")


@dataclass(frozen=True)
class Config:
    """What one run measures.

    ``size``: canvas px of the sweep, shadow and precision scenes; ``shrink``:
    factor on the gallery and visibility scenes' canvases; ``fine``: the
    supersampling of the sub-pixel Hausdorff measurement; ``big_tori``: also
    time two 96 x 48 tori at 800 x 800 (their z-buffer check is at 2 samples
    per pixel and axis, the others at 4); ``seed_steps``: the sphere of the
    shadow and precision sections (the seed's 150 x 150); ``dot_step``: the
    dot grid's spacing (the seed's 0.01); ``gallery``: the names of the
    gallery scenes measured (``None``: all of them). The tests run a tiny one.
    """

    levels: tuple = (8, 16, 32, 64, 128, 256, 512)
    runs: int = 5
    size: int = 400
    shrink: float = 1.0
    fine: int = 8
    big_tori: bool = True
    seed_steps: int = 150
    dot_step: float = 0.01
    quick: bool = False
    tolerances: tuple = (2.0, 1.0, 0.5, 0.25)
    gallery: tuple | None = None


#: The configuration the command line starts from (tests swap in a tiny one).
BASE = Config()
QUICK_LEVELS = (8, 16, 32, 64, 128, 256)


def config(quick: bool = False, levels=None, runs=None, base: Config | None = None) -> Config:
    """The run's configuration from the command line's values (strings allowed).

    Raises :class:`~svgfacets.writer.OutputError` with a one-line message for
    a level or a run count out of range.
    """
    base = BASE if base is None else base
    chosen = base.levels if not quick else tuple(n for n in base.levels if n in QUICK_LEVELS) or base.levels
    if levels is not None:
        chosen = tuple(sorted({_integer(v, "--levels", *LEVEL_RANGE) for v in levels}))
    rounds = (3 if quick else base.runs) if runs is None else _integer(runs, "--runs", *RUNS_RANGE)
    return dataclasses.replace(base, levels=chosen, runs=rounds, quick=quick,
                               big_tori=base.big_tori and not quick)


def _integer(value, name: str, low: int, high: int) -> int:
    what = "whole numbers" if name == "--levels" else "a whole number"
    try:
        number = int(str(value), 10)
    except ValueError:
        raise OutputError(f"{name}: must be {what} from {low} to {high}, got {value!r}") from None
    if not low <= number <= high:
        raise OutputError(f"{name}: must be {what} from {low} to {high}, got {number}")
    return number


def check_folder(path) -> Path:
    """Refuse an output folder that is a file or cannot be created or written, before any work."""
    folder = Path(path)
    if folder.exists() and not folder.is_dir():
        raise OutputError(f"{folder}: exists and is not a directory")
    existing = folder
    while not existing.exists():
        existing = existing.parent
    if not existing.is_dir() or not os.access(existing, os.W_OK):
        raise OutputError(f"{folder}: directory {str(existing)!r} is not writable")
    return folder


# --------------------------------------------------------------------------- scenes

def sweep_canvas(size: int, precision: int = 1) -> Canvas:
    return Canvas(width=size, height=size, background=WHITE, precision=precision)


def sphere_scene(size: int, n: int | None = None, precision: int = 1) -> Scene:
    """The seed figure on a white canvas; ``n``: meridians = n, parallels = n / 2."""
    scene = seed_scene().replace(canvas=sweep_canvas(size, precision))
    if n is not None:
        scene = scene.replace(shapes=(sphere(meridians=n, parallels=max(1, n // 2)),))
    return scene


def seed_figure(cfg: Config, precision: int = 1) -> Scene:
    """The seed figure on a white ``cfg.size`` canvas, its sphere ``seed_steps`` x ``seed_steps``."""
    scene = sphere_scene(cfg.size, precision=precision)
    ball = dataclasses.replace(scene.shapes[0], meridians=cfg.seed_steps, parallels=cfg.seed_steps)
    return scene.replace(shapes=(ball,))


def torus_scene(size: int, n: int) -> Scene:
    return Scene([torus(steps=[n, max(3, n // 2)])], ground=Ground(z=-0.5), canvas=sweep_canvas(size))


def shrink(scene: Scene, factor: float) -> Scene:
    """The same scene on a canvas ``factor`` times the size (zoom, origin and margin too)."""
    if factor == 1:
        return scene
    c, cam = scene.canvas, scene.camera
    canvas = dataclasses.replace(c, width=max(8, round(c.width * factor)),
                                 height=max(8, round(c.height * factor)), margin=c.margin * factor)
    camera = dataclasses.replace(
        cam, zoom=None if cam.zoom is None else cam.zoom * factor,
        origin=None if cam.origin is None else tuple(v * factor for v in cam.origin))
    return scene.replace(canvas=canvas, camera=camera)


def first_frame(scene: Scene) -> Scene:
    """An animated scene's first frame, without its [animation]; others as they are."""
    if scene.animation is None:
        return scene
    return frame_scenes(scene, scene.animation)[0].replace(animation=None)


def palettes(scene: Scene) -> np.ndarray:
    """``(shapes, 256, 3)`` float: every shape's ramp colours."""
    return np.stack([s.palette(scene.light) for s in scene.shapes]).astype(float)


def probe_colours(scene: Scene) -> list[str]:
    """Background, ground and shadow colours far from every ramp colour and each other.

    Greedy over the 125 colours of a 5-level grid: each pick is the colour
    farthest from the ramps and the colours picked before it.
    """
    levels = np.array([0, 64, 128, 192, 255], float)
    grid = np.stack(np.meshgrid(levels, levels, levels, indexing="ij"), -1).reshape(-1, 3)
    taken = palettes(scene).reshape(-1, 3)
    picked = []
    for _ in range(3):
        nearest = np.sqrt(((grid[:, None] - taken[None]) ** 2).sum(-1)).min(axis=1)
        best = grid[int(np.argmax(nearest))]
        picked.append(hex_color(best))
        taken = np.vstack([taken, best])
    return picked


def probe(scene: Scene) -> Scene:
    """The same scene, same geometry and bytes, but for three colours that can be told
    from every ramp colour: errors are read from this twin's raster (the red ramp's
    highlight, up to (255, 250, 250), cannot be told from a white page)."""
    page, ground, shadow = probe_colours(scene)
    out = scene.replace(canvas=dataclasses.replace(scene.canvas, background=page))
    if scene.ground is not None:
        out = out.replace(ground=dataclasses.replace(scene.ground, color=ground, shadow_color=shadow))
    return out


# --------------------------------------------------------------------------- timing

def renders(scenes: dict, runs: int):
    """Each scene's SVG text and Stats, and its median render time (ms, interleaved; the
    first render, which gives the text, is the warm-up round)."""
    stats = {key: Stats() for key in scenes}
    texts = {key: render(scene, stats=stats[key]) for key, scene in scenes.items()}
    times = interleaved({key: (lambda s=scene: render(s)) for key, scene in scenes.items()}, runs, warm_up=False)
    return texts, stats, times


# --------------------------------------------------------------------------- classifying a raster

class Classifier:
    """Raster colours -> class (background, shape, ground, shadow) and ramp index.

    Every distinct colour of the picture is fitted as a blend ``a * p + (1 - a) * q``
    of two of the scene's pure colours (a ramp colour with the background,
    ground or shadow, or two of those three), which is what antialiasing makes
    at an edge. A colour not within :data:`RESIDUAL` levels of any such blend
    (two ramp colours at a band edge, say) is inside a shape. A blend's pixel
    takes the class of its larger part, so an edge pixel is "shape" when about
    half of it or more is covered: the raster's counterpart of the reference's
    pixel-centre sample. The ramp index of a shape pixel is that of the nearest
    colour of any of the scene's ramps.
    """

    def __init__(self, scene: Scene):
        self.ramps = palettes(scene)
        self.ramp = self.ramps.reshape(-1, 3)
        others = [(BG, scene.canvas.background)]
        if scene.ground is not None:
            others += [(GROUND, scene.ground.color), (SHADOW, scene.ground.shadow_color)]
        self.other_classes = np.array([c for c, _ in others])
        self.others = np.array([parse_color(colour) for _, colour in others], float)
        i, j = np.triu_indices(len(others))
        self.pairs = i, j
        self.keys = np.zeros(0, np.int64)          # packed colours seen so far, sorted
        self.values = np.zeros((0, 2), np.int64)   # their (class, index)

    @staticmethod
    def _blend(x, p, q):
        """Best blend of p (weight a) and q for every colour x: (residual, a), shapes (m, k)."""
        d = p - q
        dd = np.maximum((d * d).sum(-1), 1e-12)
        a = np.clip(((x[:, None, :] - q[None]) * d[None]).sum(-1) / dd, 0, 1)
        fit = q[None] + a[..., None] * d[None]
        return np.linalg.norm(x[:, None, :] - fit, axis=-1), a

    def _triangle(self, x):
        """Best blend of the three non-shape colours (weights >= 0, sum 1) for every colour x:
        (residual, class of the largest weight); residual inf outside the triangle."""
        c = self.others
        basis = np.stack([c[0] - c[2], c[1] - c[2]], 1)                 # (3, 2)
        w01 = (x - c[2]) @ np.linalg.pinv(basis).T                     # (m, 2)
        weights = np.column_stack([w01, 1 - w01.sum(1)])
        residual = np.linalg.norm(x - weights @ c, axis=1)
        return np.where(weights.min(1) >= -0.02, residual, np.inf), self.other_classes[weights.argmax(1)]

    def nearest_index(self, colours: np.ndarray) -> np.ndarray:
        """Ramp index (0..255) of the nearest ramp colour, for (m, 3) colours."""
        return np.concatenate([np.argmin(((part[:, None] - self.ramp[None]) ** 2).sum(-1), axis=1) % 256
                               for part in np.array_split(colours, max(1, len(colours) // 2048))])

    def classify(self, colours: np.ndarray):
        """(class, ramp index) of (m, 3) colours, in blocks that bound the memory."""
        parts = [self._classify(part) for part in np.array_split(colours, max(1, len(colours) // 2048))]
        return np.concatenate([p[0] for p in parts]), np.concatenate([p[1] for p in parts])

    def _classify(self, colours):
        m, rows = len(colours), np.arange(len(colours))
        i, j = self.pairs
        res_o, a_o = self._blend(colours, self.others[i], self.others[j])
        best_o = np.argmin(res_o, axis=1)
        r_o, a_best = res_o[rows, best_o], a_o[rows, best_o]
        other = np.where(a_best >= 0.5, self.other_classes[i[best_o]], self.other_classes[j[best_o]])
        if len(self.others) == 3:             # where page, ground and shadow meet: three-colour blends
            r_t, c_t = self._triangle(colours)
            other = np.where(r_t < r_o, c_t, other)
            r_o = np.minimum(r_o, r_t)
        # Blends of a ramp colour with each non-shape colour: (m, k, ramp) at once.
        fits = [self._blend(colours, self.ramp, np.broadcast_to(o, self.ramp.shape)) for o in self.others]
        res_s = np.stack([r for r, _ in fits], 1)
        a_s = np.stack([a for _, a in fits], 1)
        flat = res_s.reshape(m, -1).argmin(axis=1)
        q_s, k_s = np.divmod(flat, len(self.ramp))
        r_s, a_r = res_s[rows, q_s, k_s], a_s[rows, q_s, k_s]
        classes = np.full(m, SHAPE, np.int64)
        plain = (r_o <= RESIDUAL) & (r_o <= r_s)
        classes[plain] = other[plain]
        minor = ~plain & (r_s <= RESIDUAL) & (a_r < 0.5)
        classes[minor] = self.other_classes[q_s[minor]]
        return classes, self.nearest_index(colours)

    def __call__(self, rgba: np.ndarray):
        """``(classes, index)``, both (h, w); index -1 off the shapes."""
        rgb = rgba[..., :3].astype(np.int64)
        packed = (rgb[..., 0] << 16) | (rgb[..., 1] << 8) | rgb[..., 2]
        values, inverse = np.unique(packed.ravel(), return_inverse=True)
        new = values[~np.isin(values, self.keys)]
        if len(new):
            colours = np.stack([(new >> 16) & 255, (new >> 8) & 255, new & 255], -1).astype(float)
            keys = np.concatenate([self.keys, new])
            table = np.concatenate([self.values, np.stack(self.classify(colours), 1)])
            order = np.argsort(keys)
            self.keys, self.values = keys[order], table[order]
        table = self.values[np.searchsorted(self.keys, values)][inverse.ravel()]
        classes = table[:, 0].reshape(packed.shape)
        index = np.where(classes == SHAPE, table[:, 1].reshape(packed.shape), -1)
        return classes, index


# --------------------------------------------------------------------------- errors

def iou(a: np.ndarray, b: np.ndarray) -> float:
    union = np.count_nonzero(a | b)
    return 1.0 if union == 0 else np.count_nonzero(a & b) / union


def errors(scene: Scene, ref, classifier: Classifier | None = None) -> dict:
    """Silhouette, shading and shadow errors of ``scene``'s render against ``ref``.

    Read from the measuring twin (:func:`probe`). Keys: ``sym`` (pixels in one
    silhouette only), ``haus`` (Hausdorff px between the outlines), ``s_mean``
    and ``s_p95`` (|ramp index difference| inside both), ``shadow_iou``,
    ``shadow_haus``, ``shadow_sym``; also the twin's SVG text and classes.
    """
    twin = probe(scene)
    classifier = classifier or Classifier(twin)
    text = render(twin)
    classes, index = classifier(rasterize(text))
    mine, exact = classes == SHAPE, ref.shape >= 0
    both = (index >= 0) & exact
    canonical = classifier.nearest_index(classifier.ramps[ref.shape[both], ref.index[both]])
    diff = np.abs(index[both] - canonical)
    shadow = classes == SHADOW
    return dict(sym=int(np.count_nonzero(mine ^ exact)), haus=hausdorff(outline(mine), outline(exact)),
                s_mean=float(diff.mean()) if diff.size else 0.0,
                s_p95=float(np.percentile(diff, 95)) if diff.size else 0.0,
                shadow_iou=iou(shadow, ref.shadow), shadow_haus=hausdorff(outline(shadow), outline(ref.shadow)),
                shadow_sym=int(np.count_nonzero(shadow ^ ref.shadow)), text=text, classes=classes)


def crop_box(mask: np.ndarray, pad: int = 4):
    rows, cols = np.flatnonzero(mask.any(axis=1)), np.flatnonzero(mask.any(axis=0))
    y0, y1 = max(rows[0] - pad, 0), min(rows[-1] + pad + 1, mask.shape[0])
    x0, x1 = max(cols[0] - pad, 0), min(cols[-1] + pad + 1, mask.shape[1])
    return int(x0), int(y0), int(x1 - x0), int(y1 - y0)


def cropped_svg(text: str, box, fine: int) -> str:
    """The same SVG bytes, with the root's viewBox narrowed to ``box`` (px) and ``fine`` x its size."""
    x0, y0, w, h = box
    root_end = text.index(">", text.index("<svg")) + 1
    root = text[:root_end]
    view_box = [float(v) for v in re.split(r"[\s,]+", re.search(r'viewBox="([^"]*)"', root).group(1).strip())]
    u = view_box[2] / float(re.search(r'\swidth="([\d.]+)', root).group(1))     # viewBox units per px
    root = re.sub(r'viewBox="[^"]*"', f'viewBox="{x0 * u:g},{y0 * u:g},{w * u:g},{h * u:g}"', root)
    root = re.sub(r'\swidth="[^"]*"', f' width="{w * fine}"', root, count=1)
    root = re.sub(r'\sheight="[^"]*"', f' height="{h * fine}"', root, count=1)
    return root + text[root_end:]


def fine_reference(scene, view, box, fine):
    """The exact shape mask over ``box`` at ``fine`` x: the same camera, zoomed (no ground:
    it lies behind the sweep's shapes, so the shape mask is the same)."""
    x0, y0, w, h = box
    zoomed = scene.replace(
        ground=None, canvas=Canvas(width=w * fine, height=h * fine, background=WHITE),
        camera=Camera(alpha=scene.camera.alpha, azimuth=scene.camera.azimuth, zoom=view.zoom * fine,
                      origin=((view.origin[0] - x0) * fine, (view.origin[1] - y0) * fine)))
    return reference(zoomed).shape >= 0


def fine_hausdorff(scene, ref, result, classifier, fine, cache: dict) -> float:
    """Silhouette Hausdorff px measured at ``fine`` x over the shapes' box (resolution 1 / fine px)."""
    box = crop_box((ref.shape >= 0) | (result["classes"] == SHAPE))
    key = (ref.view.zoom, tuple(ref.view.origin), box)
    if cache.get("key") != key:
        cache.update(key=key, mask=fine_reference(scene, ref.view, box, fine))
    classes, _ = classifier(rasterize(cropped_svg(result["text"], box, fine)))
    return hausdorff(outline(classes == SHAPE), outline(cache["mask"])) / fine


# --------------------------------------------------------------------------- 6. tolerance mode

def tolerance_section(cfg: Config, progress) -> str:
    """Shapes given ``tolerance = t`` px: the counts and decimals chosen, the cost, the error met."""
    auto = dataclasses.replace(sweep_canvas(cfg.size), precision=None)       # decimals from the tolerance
    makers = {"sphere figure": lambda t: sphere_scene(cfg.size).replace(shapes=(sphere(tolerance=t),), canvas=auto),
              "torus": lambda t: torus_scene(cfg.size, 8).replace(shapes=(torus(tolerance=t),), canvas=auto)}
    rows = []
    for name, make in makers.items():
        scenes = {t: make(t) for t in cfg.tolerances}
        texts, stats, times = renders(scenes, cfg.runs)
        first = scenes[cfg.tolerances[0]]
        ref, classifier, cache = reference(first), Classifier(probe(first)), {}
        for t, scene in scenes.items():
            resolved = tolerance.resolve(scene)
            shape = resolved.shapes[0]
            counts = (f"{shape.meridians} x {shape.parallels}" if shape.kind == "sphere"
                      else " x ".join(map(str, shape.steps)))
            result = errors(scene, ref, classifier)
            fine = fine_hausdorff(scene, ref, result, classifier, cfg.fine, cache)
            rows.append([name, f"{t:g}", counts, str(resolved.canvas.precision), fmt(times[t], 1),
                         count(len(texts[t].encode())), count(stats[t].drawn), fmt(fine, 3),
                         "yes" if fine <= t + 1 / cfg.fine else "NO"])
            progress(f"  {name}, tolerance {t:g}: {counts}, precision {resolved.canvas.precision}, "
                     f"{len(texts[t].encode()):,} B, Hausdorff {fine:.3f} px")
    headers = ["shape", "tolerance px", "counts chosen", "precision", "median ms", "bytes", "polygons drawn",
               f"Hausdorff px (at {cfg.fine}x)", "within tolerance"]
    note = (f"The silhouette Hausdorff distance is measured at {cfg.fine}x against the exact picture, so it "
            f"reads to 1/{cfg.fine} px: *within* allows that much. The sphere's counts are the fewest that "
            "fit (its hull error is measured); the torus's come from the sagitta rule, half the tolerance "
            "each way, a bound that its measured error stays under.")
    return table(headers, rows, ["---", "---:", "---", "---:", "---:", "---:", "---:", "---:", "---"]) + "\n\n" + note


# --------------------------------------------------------------------------- Markdown

def table(headers, rows, align=None) -> str:
    align = align or ["---"] + ["---:"] * (len(headers) - 1)
    lines = ["| " + " | ".join(headers) + " |", "|" + "|".join(align) + "|"]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def fmt(value, digits=2) -> str:
    if value is None:
        return DASH
    if isinstance(value, float) and math.isinf(value):
        return "inf"
    return f"{value:.{digits}f}"


def count(value) -> str:
    return DASH if value is None else f"{value:,}"


# --------------------------------------------------------------------------- 1. tessellation sweep

def sweep(name: str, make, cfg: Config, progress):
    """One row per level: time, bytes, facets, silhouette and shading errors (+ shadow)."""
    scenes = {n: make(n) for n in cfg.levels}
    texts, stats, times = renders(scenes, cfg.runs)
    classifier = Classifier(probe(scenes[cfg.levels[0]]))
    refs, fine_cache, data = {}, {}, []
    for n, scene in scenes.items():
        view = prepare(scene).view          # the reference is redone when the fitted view moves
        key = (view.zoom, tuple(view.origin))
        if key not in refs:
            refs = {key: reference(scene)}
        ref = refs[key]
        result = errors(scene, ref, classifier)
        assert len(result["text"]) == len(texts[n]), "the measuring twin must differ in colours only"
        fine = fine_hausdorff(scene, ref, result, classifier, cfg.fine, fine_cache)
        steps = f"{n} x {max(1, n // 2)}" if name == "sphere" else f"{n} x {max(3, n // 2)}"
        row = dict(result, n=n, steps=steps, ms=times[n], bytes=len(texts[n].encode()),
                   facets=stats[n].facets, drawn=stats[n].drawn, fine=fine)
        data.append(row)
        progress(f"  {name} {steps}: {row['ms']:.1f} ms, {row['bytes']:,} B, silhouette {row['sym']} px, "
                 f"Hausdorff {fmt(row['haus'])} px (at {cfg.fine}x: {fmt(fine, 3)})")
    headers = ["steps", "median ms", "bytes", "facets in", "facets drawn", "silhouette px (sym. diff.)",
               "Hausdorff px (1x)", f"Hausdorff px (at {cfg.fine}x)", "shading mean", "shading p95"]
    rows = [[r["steps"], fmt(r["ms"], 1), count(r["bytes"]), count(r["facets"]), count(r["drawn"]),
             count(r["sym"]), fmt(r["haus"]), fmt(r["fine"], 3), fmt(r["s_mean"]), fmt(r["s_p95"], 1)]
            for r in data]
    if name == "sphere":
        headers += ["shadow IoU", "shadow Hausdorff px"]
        rows = [cells + [fmt(r["shadow_iou"], 4), fmt(r["shadow_haus"])] for cells, r in zip(rows, data)]
    return table(headers, rows), data


# --------------------------------------------------------------------------- 2. gallery

def gallery_paths(cfg: Config) -> list:
    """The gallery scenes a run measures: ``cfg.gallery``'s, or all."""
    return [p for p in gallery_scenes() if cfg.gallery is None or p.stem in cfg.gallery]


def gallery_section(cfg: Config, progress) -> tuple[str, list[dict]]:
    """Every gallery scene (an animation's first frame): time, bytes, facets, and errors
    where :func:`svgfacets.reference.reference` can trace its shapes."""
    paths = gallery_paths(cfg)
    if not paths:
        return "No gallery scenes were found (is the package installed whole?).", []
    sources = {p.stem: load_scene(p) for p in paths}
    scenes = {name: first_frame(shrink(s, cfg.shrink)) for name, s in sources.items()}
    texts, stats, times = renders(scenes, cfg.runs)
    data = []
    for name, scene in scenes.items():
        try:
            ref = reference(scene)
        except NotImplementedError:
            ref = None
        result = errors(scene, ref) if ref is not None else {}
        shadowed = scene.ground is not None and scene.ground.shadow and ref is not None
        row = dict(name=name, animated=sources[name].animation is not None, ms=times[name],
                   bytes=len(texts[name].encode()), facets=stats[name].facets, drawn=stats[name].drawn,
                   hidden=stats[name].hidden, paths=stats[name].paths, size=f"{scene.canvas.width} x {scene.canvas.height}",
                   kinds=", ".join(sorted({f"{s.kind}" + (" (wire)" if s.style == "wireframe" else "")
                                           for s in scene.shapes})),
                   sym=result.get("sym"), haus=result.get("haus"), s_mean=result.get("s_mean"),
                   s_p95=result.get("s_p95"), shadow_iou=result.get("shadow_iou") if shadowed else None)
        data.append(row)
        progress(f"  {name}: {row['ms']:.1f} ms, {row['bytes']:,} B, {row['drawn']:,} polygons drawn"
                 + ("" if ref is None else f", silhouette {row['sym']} px"))
    headers = ["scene", "shapes", "canvas", "median ms", "bytes", "facets in", "polygons drawn", "hidden",
               "paths", "silhouette px (sym. diff.)", "Hausdorff px", "shadow IoU", "shading mean", "shading p95"]
    rows = [[r["name"] + (" (frame 1)" if r["animated"] else ""), r["kinds"], r["size"], fmt(r["ms"], 1),
             count(r["bytes"]), count(r["facets"]), count(r["drawn"]), count(r["hidden"]), count(r["paths"]),
             count(r["sym"]),
             fmt(r["haus"]), fmt(r["shadow_iou"], 4), fmt(r["s_mean"]), fmt(r["s_p95"], 1)] for r in data]
    note = (f"{DASH}: no exact reference. `svgfacets.reference` traces spheres, tori, surfaces and surfaces "
            "of revolution, shaded (not wireframes), with the ground and its shadow; boxes, meshes, "
            "pyramids and lampshades have none. Errors are at 1x (a 1x Hausdorff distance is 0, 1, 1.41, "
            "... px); the shading error is in ramp steps, the nearest colour of any of the scene's ramps. "
            "The animation is measured on its first frame.")
    return table(headers, rows, ["---", "---"] + ["---:"] * (len(headers) - 2)) + "\n\n" + note, data


# --------------------------------------------------------------------------- 3. dot grid vs polygon

def dot_circles(points, view, precision, fill) -> str:
    """The seed's drawing of the dot grid: a 1 px circle per shadowed ground point."""
    u = 10 ** precision
    screen = np.rint(view.project(points) * u).astype(np.int64)
    circle = '<circle cx="%d" cy="%d" r="' + str(u) + '" />'
    return f'<g fill="{fill}">' + (circle * len(screen)) % tuple(screen.ravel().tolist()) + "</g>"


def with_dots(plain: str, scene: Scene, circles: str) -> str:
    """``plain`` (a Ground(shadow=False) render) with ``circles`` just after the ground path."""
    marker = f'fill="{hex_color(parse_color(scene.ground.color))}" />'
    at = plain.index(marker) + len(marker)
    return plain[:at] + circles + plain[at:]


def shadows_section(cfg: Config, progress) -> str:
    scene = seed_figure(cfg)
    ball, ground = scene.shapes[0], scene.ground
    frame = prepare(scene)
    camera = frame.view
    precision = scene.canvas.precision
    no_shadow = scene.replace(ground=Ground(shadow=False))

    def dots():
        return dot_grid(scene.light.direction, ball.center, ball.radius, ground.z, step=cfg.dot_step)

    jobs = {"dots": dots,
            "dots drawn": lambda: dot_circles(dots(), camera, precision, ground.shadow_color),
            "polygon": lambda: shadow_layer(frame),
            "render": lambda: render(scene),
            "render, no shadow": lambda: render(no_shadow)}
    times = interleaved(jobs, cfg.runs)
    ref = reference(scene)
    twin, twin_plain = probe(scene), probe(no_shadow)
    classifier = Classifier(twin)
    points = dots()
    circles = dot_circles(points, camera, precision, ground.shadow_color)
    polygon_svg, plain_svg = render(scene), render(no_shadow)
    dot_svg = with_dots(plain_svg, scene, circles)
    twin_dots = with_dots(render(twin_plain), twin, dot_circles(points, camera, precision, twin.ground.shadow_color))
    results = {}
    for label, text in (("polygon", render(twin)), ("dot grid", twin_dots)):
        mine = classifier(rasterize(text))[0] == SHADOW
        results[label] = (iou(mine, ref.shadow), hausdorff(outline(mine), outline(ref.shadow)),
                          int(np.count_nonzero(mine ^ ref.shadow)))
        progress(f"  {label}: shadow IoU {results[label][0]:.4f}")
    rows = [
        [f"dot grid (seed, step {cfg.dot_step:g})", fmt(times["dots"]), fmt(times["dots drawn"]),
         f"{len(points):,} dots",
         count(len(circles.encode())), count(len(dot_svg.encode())), fmt(results["dot grid"][0], 4),
         count(results["dot grid"][2]), fmt(results["dot grid"][1])],
        ["polygon (svgfacets)", fmt(times["polygon"]), fmt(times["render"] - times["render, no shadow"]), "1 path",
         count(len(polygon_svg.encode()) - len(plain_svg.encode())), count(len(polygon_svg.encode())),
         fmt(results["polygon"][0], 4), count(results["polygon"][2]), fmt(results["polygon"][1])],
    ]
    headers = ["shadow", "geometry ms", "geometry + drawing ms", "elements", "shadow bytes",
               "figure bytes", "IoU", "px in one only", "Hausdorff px"]
    note = (f"Render times of the whole figure: {fmt(times['render'], 1)} ms with the shadow, "
            f"{fmt(times['render, no shadow'], 1)} ms without. For the dot grid, *geometry + drawing* is "
            "`dot_grid` plus projecting the points and writing the circles; for the polygon it is the "
            "render time with the shadow minus the render time without (noisy: a difference of two medians). "
            "*shadow bytes*: the `<g>` of circles, or what the shadow adds to the SVG (its path and clip path).")
    return table(headers, rows) + "\n\n" + note


# --------------------------------------------------------------------------- 4. painter against exact

def hard_scenes(cfg: Config) -> dict:
    """The visibility cases: the gallery's hard scenes, a coarse torus through a sphere, big tori."""
    paths = {p.stem: p for p in gallery_scenes()}
    cases = {name: shrink(load_scene(paths[name]), cfg.shrink) for name in HARD if name in paths}
    canvas = shrink(Scene(canvas=Canvas(width=300, height=240)), cfg.shrink).canvas
    cases["coarse torus (6 x 4), sphere through it"] = Scene(
        [torus(minor_radius=0.25, steps=[6, 4]), sphere(radius=0.7, meridians=32, parallels=16, ramp="blue")],
        canvas=canvas)
    if cfg.big_tori:
        cases["two tori 96 x 48, 800 x 800"] = Scene(
            [torus(minor_radius=0.3, steps=[96, 48]),
             torus(minor_radius=0.3, steps=[96, 48], center=(1, 0, 0), rotate=(90, 0, 30))])
    return cases


def wrong_against_reference(scene: Scene, ref) -> tuple[int, int]:
    """Pixels whose class (background, shape, ground, shadow) is not the exact picture's
    ``ref``, more than 1 px from any class boundary of it: for a scene whose ground
    hides shapes (the z-buffer has no ground). Returns ``(wrong, checked)``."""
    got = errors(scene, ref)["classes"]
    exact = ref.classes
    padded = np.pad(exact, 1, mode="edge")
    edge = ((padded[1:-1, :-2] != exact) | (padded[1:-1, 2:] != exact)
            | (padded[:-2, 1:-1] != exact) | (padded[2:, 1:-1] != exact))
    far = distance_transform(edge) > 1
    return int(np.count_nonzero((got != exact) & far)), int(np.count_nonzero(far))


def visibility_section(cfg: Config, progress) -> str:
    cases = hard_scenes(cfg)
    scenes = {(name, order): scene.replace(order=order) for name, scene in cases.items()
              for order in ("painter", "exact")}
    texts, stats, times = renders(scenes, cfg.runs)
    refs = {name: reference(scene) for name, scene in cases.items() if name == "17-sunk-sphere"}
    rows = []
    for (name, order), scene in scenes.items():
        if name in refs:
            wrong, checked = wrong_against_reference(scene, refs[name])
            oracle = "exact picture"
        else:
            factor = 2 if name.startswith("two tori") else 4
            wrong, checked = wrong_pixels_against_zbuffer(scene, factor=factor)
            oracle = f"z-buffer, {factor} x {factor}"
        rows.append([name, order, fmt(times[name, order], 1), count(len(texts[name, order].encode())),
                     count(stats[name, order].facets), count(stats[name, order].drawn),
                     count(stats[name, order].hidden), count(wrong), count(checked), oracle])
        progress(f"  {name}, {order}: {times[name, order]:.1f} ms, {wrong:,} wrong pixels of {checked:,}")
    headers = ["scene", "order", "median ms", "bytes", "facets in", "polygons drawn", "hidden (left out)",
               "wrong pixels", "pixels checked", "against"]
    note = ("*wrong pixels*: against a z-buffer of the render's own facets, the pixels away from edges "
            "(all samples and the 8 neighbours see one facet) whose colour is not that facet's; for the sunk "
            "sphere, whose ground hides half of it, the pixels more than 1 px from a boundary of the exact "
            "picture whose class (page, shape, ground, shadow) differs. The painter's order draws the ground "
            "first, as the seed does.")
    return table(headers, rows, ["---", "---"] + ["---:"] * 7 + ["---"]) + "\n\n" + note


# --------------------------------------------------------------------------- 5. precision

def precision_section(cfg: Config, progress) -> str:
    scenes = {p: seed_figure(cfg, precision=p) for p in (0, 1, 2, 3)}
    texts, _, times = renders(scenes, cfg.runs)
    ref = reference(scenes[1])           # precision does not change the camera
    classifier = Classifier(probe(scenes[1]))
    rows = []
    for p, scene in scenes.items():
        r = errors(scene, ref, classifier)
        rows.append([str(p), f"{10.0 ** -p:g} px", fmt(times[p], 1), count(len(texts[p].encode())),
                     count(r["sym"]), fmt(r["haus"]), fmt(r["s_mean"]), fmt(r["shadow_iou"], 4),
                     fmt(r["shadow_haus"])])
        progress(f"  precision {p}: {len(texts[p].encode()):,} B, silhouette {r['sym']} px")
    headers = ["precision", "grid", "median ms", "bytes", "silhouette px (sym. diff.)", "Hausdorff px",
               "shading mean", "shadow IoU", "shadow Hausdorff px"]
    return table(headers, rows)


# --------------------------------------------------------------------------- what to pick

def pick(data, fine: int) -> str:
    """Which sphere level keeps the fine silhouette Hausdorff error within 0.5 and 0.25 px."""
    parts = []
    for limit, label in ((0.5, "on screen (1x)"), (0.25, "for print at 2x")):
        row = next((r for r in data if r["fine"] <= limit), None)
        if row is None:
            parts.append(f"{label}, no level measured keeps the silhouette within {limit} px")
        else:
            parts.append(f"{label}, the coarsest sphere level whose silhouette Hausdorff error is "
                         f"<= {limit} px is **{row['steps']}** ({fmt(row['fine'], 3)} px; "
                         f"{fmt(row['ms'], 1)} ms, {row['bytes']:,} bytes, {row['drawn']:,} facets drawn)")
    joined = "; ".join(parts)
    text = "**What to pick.** " + joined[0].upper() + joined[1:] + "."
    text += (f" The Hausdorff error used here is the one measured at {fine}x over the sphere's box "
             f"(resolution 1/{fine} px); the 1x pixel Hausdorff cannot resolve half a pixel (it is 0, 1, "
             "1.41, ... px).")
    return text


# --------------------------------------------------------------------------- plot

def plot(sphere_data, torus_data, fine: int, size: int) -> bytes | None:
    """PNG bytes of the log-log plots of time and bytes against silhouette error; None
    without matplotlib."""
    try:
        from matplotlib.figure import Figure
    except ImportError:
        return None
    figure = Figure(figsize=(10, 8))
    axes = figure.subplots(2, 2)
    for name, data in (("sphere figure", sphere_data), ("torus", torus_data)):
        ms, size_b = [r["ms"] for r in data], [r["bytes"] for r in data]
        sym = [max(r["sym"], 0.5) for r in data]                 # 0 has no place on a log scale
        fine_h = [max(r["fine"], 0.5 / fine) for r in data]
        for ax, x, y in ((axes[0, 0], ms, sym), (axes[0, 1], size_b, sym),
                         (axes[1, 0], ms, fine_h), (axes[1, 1], size_b, fine_h)):
            ax.loglog(x, y, "o-", label=name)
    axes[0, 0].set_ylabel("silhouette px in one only (1x)")
    axes[1, 0].set_ylabel(f"silhouette Hausdorff px (at {fine}x)")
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
    figure.suptitle(f"svgfacets: speed against silhouette error ({size} x {size})")
    figure.tight_layout()
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=100)
    return buffer.getvalue()


# --------------------------------------------------------------------------- the run

@dataclass
class Report:
    """What :func:`run` measured: the Markdown, the plot (None without matplotlib), seconds."""

    markdown: str
    png: bytes | None
    seconds: float


def stderr_progress(message: str) -> None:
    print(f"svgfacets bench: {message}", file=sys.stderr, flush=True)


def machine() -> str:
    """Platform, Python, numpy and cairosvg: what the timings depend on."""
    try:
        cairo = metadata.version("cairosvg")
    except metadata.PackageNotFoundError:
        cairo = "?"
    return (f"{platform.system()} {platform.machine()} ({os.cpu_count()} CPUs), "
            f"Python {platform.python_version()}, numpy {np.__version__}, cairosvg {cairo}")


def run(cfg: Config | None = None, progress=None) -> Report:
    """Measure everything once, tables in order; ``progress(line)`` (default: to stderr)
    as each table and row is measured."""
    cfg = BASE if cfg is None else cfg
    progress = progress or stderr_progress
    started = time.perf_counter()
    sections = []
    steps = 7

    def section(k, title, measure):
        progress(f"[{k}/{steps}] {title}")
        body = measure()
        sections.append(f"## {title}\n\n{body}\n")

    size = f"{cfg.size} x {cfg.size}"
    results = {}

    def sweep_of(name, make):
        def measure():
            body, results[name] = sweep(name, make, cfg, progress)
            return body
        return measure

    section(1, f"1a. Sphere figure (seed scene, {size}): meridians = n, parallels = n / 2",
            sweep_of("sphere", lambda n: sphere_scene(cfg.size, n)))
    section(2, f"1b. Torus (`torus(steps=[n, n / 2])`, Ground(z=-0.5), {size})",
            sweep_of("torus", lambda n: torus_scene(cfg.size, n)))
    scale = "" if cfg.shrink == 1 else f", canvases x {cfg.shrink:g}"
    section(3, f"2. Gallery scenes{scale}", lambda: gallery_section(cfg, progress)[0])
    seed = f"{cfg.seed_steps} x {cfg.seed_steps}"
    section(4, f"3. The seed's dot-grid shadow against the polygon shadow (seed sphere {seed}, {size})",
            lambda: shadows_section(cfg, progress))
    section(5, f"4. Painter against exact order{scale}", lambda: visibility_section(cfg, progress))
    section(6, f"5. Coordinate precision (seed figure, {seed} sphere, {size})",
            lambda: precision_section(cfg, progress))
    section(7, f"6. Tolerance mode (sphere figure and torus, {size})", lambda: tolerance_section(cfg, progress))
    png = plot(results["sphere"], results["torus"], cfg.fine, cfg.size)
    seconds = time.perf_counter() - started
    plot_note = (f"Plot: `{PLOT}` (log-log, time and bytes against silhouette error)." if png is not None
                 else "No plot: matplotlib is not installed (`pip install '.[bench]'`).")
    head = ["# Speed against error", "", pick(results["sphere"], cfg.fine), "",
            f"Machine: {machine()}. Medians of {cfg.runs} interleaved rounds after a warm-up, one process"
            f"{' (--quick)' if cfg.quick else ''}; whole run {seconds:.0f} s. Absolute ms are noisy, compare "
            "within a table. Errors are against `svgfacets.reference.reference` (the true shapes, one ray per "
            "pixel centre, the render's camera); see benchmarks/README.md, \"Speed against error\", for how "
            f"masks and indices are read from the raster. {plot_note}", ""]
    return Report("\n".join(head) + "\n" + "\n".join(sections), png, seconds)


def write(report: Report, folder) -> list[Path]:
    """Write the Markdown and the plot (if any) into ``folder``, each atomically."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    written = [folder / MARKDOWN]
    try:
        write_atomic(written[0], report.markdown.encode("utf-8"))
        if report.png is not None:
            written.append(folder / PLOT)
            write_atomic(written[1], report.png)
    except OSError as error:
        raise OutputError(f"{written[-1]}: cannot be written ({error.strerror or error})") from None
    return written
