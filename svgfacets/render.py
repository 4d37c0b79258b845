"""The pipeline: scene -> facets -> normals -> shading -> visibility -> shadow -> SVG."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from . import outline, svg
from .colors import css_color, hex_table
from .facets import Facets, tessellate
from .geometry import clip_above, pad_corners, unit_normals
from .hidden import covered
from .lighting import shade
from .ordering import cull, overlap_pairs, painter
from .projection import View, view
from .scene import Scene
from .shadow import cast_shadow
from .svg import Layer, Picture, grouped_path_data, path_data, polygons_data
from .validate import SceneError
from .visibility import TooManyPairs, exact_order
from .writer import write_output


@dataclass
class Stats:
    """What a render did, for ``--verbose`` and the SVG's ``<desc>``."""

    facets: int = 0
    dropped: int = 0
    culled: int = 0
    hidden: int = 0     # polygons (facets or fragments) that later ones cover
    drawn: int = 0      # polygons drawn
    paths: int = 0
    order: str = ""


def render(scene: Scene, path=None, *, stats: Stats | None = None, scale: float = 1.0) -> str:
    """Render ``scene`` to SVG text; write it to ``path`` (.svg, .png, .pdf) if given.

    >>> import svgfacets
    >>> text = svgfacets.render(svgfacets.Scene([svgfacets.sphere(meridians=8, parallels=4)]))
    >>> "<path" in text
    True
    """
    stats = stats if stats is not None else Stats()
    scene = resolve_tolerances(scene)
    facets, normals, two_sided, indices, camera = lit_facets(scene, stats)
    shadow = shadow_layer(scene, facets, normals, two_sided, camera)
    visible = cull(normals, camera.eye, ~two_sided)
    stats.culled = int((~visible).sum())
    sides, ground_slot = ground_sides(scene, facets.take(visible), normals[visible], indices[visible], camera)
    picture = compose(scene, sides, ground_slot, camera, shadow, stats)
    text = '<?xml version="1.0" encoding="utf-8"?>\n' + svg.to_svg(picture)
    if path is not None:
        write_output(text, path, scale=scale)
    return text


def resolve_tolerances(scene: Scene) -> Scene:
    """Shapes given a ``tolerance`` (px) get the step counts that meet it.

    The zoom comes from the camera, or from fitting the shapes as given
    (their counts only matter here through the fitted size). Unless the
    canvas sets a precision, coordinates keep the fewest decimals whose
    rounding (at most ``sqrt(2) / 2 * 10 ** -precision`` px, a corner
    moved to the grid) stays within a fifth of the smallest tolerance;
    the tessellation gets what is left of each tolerance. (A fifth gave
    the smallest files of precisions 0 to 3 in 13 of 14 sphere scenes,
    tolerances 0.1 to 6 px: fewer decimals cost more facets.)
    """
    tolerances = [s.tolerance for s in scene.shapes if s.tolerance is not None]
    if not tolerances and not any(s.shading_tolerance is not None for s in scene.shapes):
        return scene
    canvas = scene.canvas
    if canvas.precision is None and tolerances:
        canvas = replace(canvas, precision=precision_for(min(tolerances)))
    rounding = ROUNDING / 10 ** (1 if canvas.precision is None else canvas.precision)
    facets, _ = facets_and_normals(scene, Stats())
    camera = resolve_view(scene, facets)
    shapes = tuple(
        (replace(s, tolerance=max(s.tolerance - rounding, s.tolerance / 5)) if s.tolerance is not None else s)
        .for_zoom(camera.zoom, scene.light, camera) for s in scene.shapes)
    return scene.replace(shapes=shapes, canvas=canvas)


#: How far (px per unit of the last decimal) rounding moves a corner at most.
ROUNDING = 0.5 * 2 ** 0.5


def precision_for(tolerance: float) -> int:
    """The fewest decimals (0 to 3) whose rounding stays within ``tolerance / 5`` px."""
    for precision in range(4):
        if ROUNDING / 10 ** precision <= tolerance / 5:
            return precision
    return 3


def lit_facets(scene: Scene, stats: Stats):
    """Facets, normals turned towards the side seen, two-sidedness, ramp indices, camera."""
    facets, normals = facets_and_normals(scene, stats)
    camera = resolve_view(scene, facets)
    closed = np.array([s.closed for s in scene.shapes], dtype=bool)
    two_sided = ~closed[facets.shape] if len(facets) else np.zeros(0, bool)
    # An open surface is seen from both sides: shade the side facing the eye.
    normals = np.where((two_sided & (normals @ camera.eye < 0))[:, None], -normals, normals)
    return facets, normals, two_sided, shade(normals, scene.light, camera.eye), camera


def facets_and_normals(scene: Scene, stats: Stats) -> tuple[Facets, np.ndarray]:
    """Tessellate every shape and drop zero-area facets (normals would be undefined)."""
    facets = tessellate(scene.shapes)
    normals, areas = unit_normals(facets.corners)
    size = max([s.extent() for s in scene.shapes], default=1.0)
    keep = areas > (1e-9 * size) ** 2
    stats.facets, stats.dropped = len(facets), int((~keep).sum())
    if stats.dropped == 0:
        return facets, normals
    return facets.take(keep), normals[keep]


def resolve_view(scene: Scene, facets: Facets) -> View:
    """The camera, fitted to the shapes and the ground unless zoom/origin are given."""
    points = [facets.corners.reshape(-1, 3)]
    if scene.ground is not None:
        points.append(scene.ground.polygon())
    c = scene.camera
    return view(c.alpha, c.azimuth, c.zoom, c.origin, np.concatenate(points),
                scene.canvas.width, scene.canvas.height, scene.canvas.margin)


#: Screen coordinates are clamped to this many px around the canvas before
#: they become integers (far beyond any canvas; no int64 overflow).
GUARD = 1e12


def grid(screen: np.ndarray, scale: int) -> np.ndarray:
    """Screen px -> the integer viewBox grid (10 ** precision units per px)."""
    return np.rint(np.clip(screen, -GUARD, GUARD) * scale).astype(np.int64)


def shadow_layer(scene, facets, normals, two_sided, camera) -> Layer | None:
    """The cast shadow as one nonzero path (the union of the lit facets' shadows)."""
    ground = scene.ground
    if ground is None or not ground.shadow:
        return None
    polygons = cast_shadow(facets.corners, normals, two_sided, scene.light.direction, ground.z)
    if len(polygons) == 0:
        return None
    flat = camera.project(polygons)
    if flat.shape[1] == 4:
        flat = untwist(flat)
    screen = grid(flat, grid_scale(scene))
    if one_convex_shape(scene):
        # The shadow of a convex body is convex: the hull of its corners' shadows.
        loop = outline.hull(screen.reshape(-1, 2))
        d = path_data(loop, np.array([0, len(loop)]))
    else:
        d = path_data(*outline.union(screen)[:2])
    return Layer(d, css_color(ground.shadow_color))


def untwist(quads: np.ndarray) -> np.ndarray:
    """Quads whose opposite edges cross (bow-ties, e.g. a self-intersecting
    torus's facets at its axis) become their two triangles.

    A nonzero fill would count a bow-tie's two lobes with opposite signs;
    as triangles, each is oriented on its own. ``(m, 4, 2)`` in and out.
    """
    a, b, c, d = (quads[:, i] for i in range(4))

    def crossing(p, q, r, t):
        """Where segment pq crosses segment rt strictly inside both, and whether."""
        e, f, g = q - p, t - r, r - p
        den = e[:, 0] * f[:, 1] - e[:, 1] * f[:, 0]
        safe = np.where(den != 0, den, 1.0)
        s = (g[:, 0] * f[:, 1] - g[:, 1] * f[:, 0]) / safe
        u = (g[:, 0] * e[:, 1] - g[:, 1] * e[:, 0]) / safe
        hit = (den != 0) & (s > 0) & (s < 1) & (u > 0) & (u < 1)
        return p + s[:, None] * e, hit

    point_ab, ab_cd = crossing(a, b, c, d)
    point_bc, bc_da = crossing(b, c, d, a)
    if not (ab_cd.any() or bc_da.any()):
        return quads
    pieces = [quads[~(ab_cd | bc_da)]]
    for hit, point, lobes in ((ab_cd, point_ab, ((1, 2), (3, 0))), (bc_da, point_bc, ((2, 3), (0, 1)))):
        if hit.any():
            for i, j in lobes:
                triangle = np.stack([point[hit], quads[hit, i], quads[hit, j], quads[hit, j]], axis=1)
                pieces.append(triangle)
    return np.concatenate(pieces)


def one_convex_shape(scene: Scene) -> bool:
    """True for a scene of one closed convex shape: culling alone orders it."""
    return len(scene.shapes) == 1 and scene.shapes[0].convex and scene.shapes[0].closed


def ground_sides(scene, facets, normals, indices, camera):
    """The visible facets on each side of the ground plane, far side first.

    The ground's plane is the root of a BSP tree: whatever lies beyond it
    (seen from the eye) is drawn before the ground and its shadow, the rest
    after. Facets crossing the plane are cut in two. Returns ``(sides,
    ground_slot)``: a list of ``(facets, normals, indices)`` and the
    position of the ground among them.
    """
    whole = [(facets, normals, indices)]
    if scene.ground is None or len(facets) == 0 or scene.order == "painter":
        # The painter's algorithm as the seed draws it: the ground first
        # (socle()), then the sorted facets, whatever lies below the ground.
        return whole, 0
    z = scene.ground.z
    heights = facets.corners[..., 2]
    above_eye = camera.eye[2] >= 0
    if above_eye and heights.min() >= z:
        return whole, 0                          # everything stands on the ground
    if not above_eye and heights.max() <= z:
        return whole, 1                          # everything hangs below it
    up = _side(facets, normals, indices, z, +1)
    down = _side(facets, normals, indices, z, -1)
    return ([down, up], 1) if above_eye else ([up, down], 1)


def _side(facets, normals, indices, z, sign):
    """The parts of the facets above (sign +1) or below (-1) the plane z."""
    corners = facets.corners * np.array([1.0, 1.0, sign])
    cut, kept = clip_above(corners, sign * z)
    cut = cut[kept] * np.array([1.0, 1.0, sign])
    return Facets(cut, facets.shape[kept]), normals[kept], indices[kept]


def compose(scene, sides, ground_slot, camera, shadow, stats) -> Picture:
    """Order the visible facets, colour them and reduce them to paths."""
    scale = grid_scale(scene)
    ground = g = None
    if scene.ground is not None:
        g = grid(camera.project(scene.ground.polygon()), scale)
        ground = Layer(polygons_data(g[None]), css_color(scene.ground.color))
        if camera.eye[2] < 0:
            shadow = None                       # the shadow lies on the side not seen
    # Every shape's colours as '#rrggbb', (shapes, 256), formatted once.
    tables = np.stack([hex_table(s.palette(scene.light)) for s in scene.shapes]) if scene.shapes else None
    groups, methods = [], []
    for slot, side in enumerate(sides):
        # The batch drawn before the ground may be hidden by it, in part or all.
        cover = g[None] if g is not None and slot < ground_slot else None
        groups.append(facet_group(scene, *side, camera, tables, stats, cover))
        methods.append(stats.order)
    if len(sides) > 1:
        # Name each side: the far side of the ground is drawn first.
        names = ("below the ground", "above the ground") if camera.eye[2] >= 0 else ("above the ground", "below the ground")
        stats.order = " | ".join(f"{name}: {method}" for name, method in zip(names, methods))
    stats.paths = sum(len(layers) for layers, _ in groups)
    description = scene.canvas.description or (
        f"{stats.facets} facets, {stats.dropped} of zero area dropped, {stats.culled} culled, "
        f"{stats.hidden} hidden; "
        f"order: {stats.order or 'none'}; {stats.paths} paths")
    return Picture(scene.canvas.width, scene.canvas.height, scale, css_color(scene.canvas.background),
                   scene.canvas.title, description, ground, shadow, groups, ground_slot)


def facet_group(scene, facets, normals, indices, camera, tables, stats, cover=None):
    """Layers and silhouette of one batch of facets (one side of the ground).

    ``cover`` (1, k, 2) int: a polygon drawn after the batch (the ground,
    for the batch beyond it), which may hide some of its facets.
    """
    scale = grid_scale(scene)
    screen = grid(camera.project(facets.corners), scale)
    styles = np.array([s.style == "wireframe" for s in scene.shapes], dtype=bool)
    wire = styles[facets.shape] if len(facets) else np.zeros(0, bool)
    silhouette, layers = "", []
    if one_convex_shape(scene) and scene.order == "auto" and wire.any():
        stats.order = "cull (one closed convex shape)"
        layers = wire_edges(screen, tables[0])
        stats.drawn += len(facets)
    elif len(facets):
        free, sequence, parents, stats.order, pairs = arrange(scene, facets, normals, camera, scale)
        ordered = grid(camera.project(sequence), scale)
        free, shown = drop_hidden(screen, free, ordered, wire, parents, pairs, cover, scale, stats)
        ordered, parents = ordered[shown], parents[shown]
        # Wireframe facets that overlap nothing are drawn one by one (a band
        # would lose their inner edges), before the ordered ones.
        lone = np.flatnonzero(free & wire)
        if len(lone):
            width = max(screen.shape[1], ordered.shape[1])
            ordered = np.concatenate([pad_corners(screen[lone], width), pad_corners(ordered, width)])
            parents = np.concatenate([lone, parents])
        drawn = free.copy()
        drawn[parents] = True
        stats.drawn += int(free.sum()) + len(ordered) - len(lone)
        free &= ~wire
        layers = bands(screen[free], facets.shape[free], indices[free], tables)
        if len(parents):
            layers += runs(ordered, indices[parents], facets.shape[parents],
                           wire[parents], tables, scene.canvas.background)
        shaded = ~wire & drawn
        if one_convex_shape(scene):
            # The bands of one convex shape cover its projection: their hull.
            # The underlay is clipped to it less half a pixel, off the
            # antialiased rim, whose pixels then keep their exact coverage.
            loop = np.rint(outline.inset(outline.hull(screen.reshape(-1, 2)), 0.5 * scale)).astype(np.int64)
            silhouette = path_data(loop, [0, len(loop)]) if len(loop) >= 3 else ""
        elif shaded.any():
            silhouette = path_data(*outline.union(screen[shaded])[:2])
    return layers, silhouette


def drop_hidden(screen, free, ordered, wire, parents, pairs, cover, scale, stats):
    """The facets and ordered polygons still seen once the later ones are drawn.

    The batch is drawn as its free facets (which overlap no other), then
    the ordered polygons, then ``cover``: a polygon that all those drawn
    after it cover entirely (:func:`svgfacets.hidden.covered`) is left out.
    Wireframe polygons stay (their strokes reach beyond them). ``pairs``
    are the overlapping facets that :func:`arrange` found (``None``: too
    many to look at, so only the cover is tried). Returns ``(free, shown)``: the free facets kept and a mask
    over ``ordered``.
    """
    shown = np.ones(len(ordered), dtype=bool)
    if cover is None and (len(ordered) < 2 or pairs is None):
        return free, shown              # nothing drawn later, or too many pairs to look at
    none = (np.zeros(0, np.int64), np.zeros(0, np.int64))
    inner = none if pairs is None else _fragment_pairs(pairs, parents, len(screen))
    lists, candidates = [ordered], [~wire[parents]]
    if cover is not None:
        lists, candidates = [screen[free], *lists, cover], [~wire[free], *candidates, np.zeros(len(cover), bool)]
    width = max(p.shape[1] for p in lists)
    polygons = np.concatenate([pad_corners(p, width) for p in lists])
    candidates = np.concatenate(candidates)
    before = len(lists[0]) if cover is not None else 0
    if cover is not None:
        # Free facets overlap no other facet; every polygon may lie under the cover.
        end = len(polygons) - len(cover)
        inner = (np.concatenate([inner[0] + before, np.repeat(np.arange(end), len(cover))]),
                 np.concatenate([inner[1] + before, np.tile(np.arange(end, len(polygons)), end)]))
    hidden = covered(polygons, candidates, unit=scale, pairs=inner)
    stats.hidden += int(hidden.sum())
    if cover is not None:
        free = free.copy()
        free[np.flatnonzero(free)[hidden[:before]]] = False
    return free, ~hidden[before:before + len(ordered)]


def _fragment_pairs(pairs, parents, n):
    """Pairs of facets -> pairs of the ordered polygons (fragments) they became, ``a < b``."""
    a, b = pairs
    order = np.argsort(parents, kind="stable")
    counts = np.bincount(parents, minlength=n)
    start = np.cumsum(counts) - counts
    combos = counts[a] * counts[b]
    row = np.repeat(np.arange(len(a)), combos)
    local = np.arange(int(combos.sum())) - np.repeat(np.cumsum(combos) - combos, combos)
    first = order[start[a][row] + local // counts[b][row]]
    second = order[start[b][row] + local % counts[b][row]]
    return np.minimum(first, second), np.maximum(first, second)


def arrange(scene, facets, normals, camera, scale):
    """Which facets need an order, and that order, by the scene's method.

    Returns ``(free, sequence, parents, description, pairs)``: ``free``
    (n,) marks facets that overlap no other (drawn in any order, as colour
    bands); ``sequence`` (m, K, 3) holds the others, or their fragments,
    back to front, and ``parents`` (m,) the facet of each; ``pairs`` the
    overlapping facets found, ``(a, b)`` arrays (``None`` when not known).

    * one closed convex shape (``auto``): culling alone, nothing to order;
    * ``painter``: the seed's sort on each facet's mean depth;
    * ``given``: the order the shapes made the facets in;
    * ``auto`` otherwise, and ``exact``: :func:`svgfacets.visibility.exact_order`,
      proven for every overlapping pair, splitting only facets in cycles.
    """
    n = len(facets)
    nothing = (np.zeros(0, np.int64), np.zeros(0, np.int64))
    if scene.order == "auto" and one_convex_shape(scene):
        return np.ones(n, bool), facets.corners[:0], np.zeros(0, np.int64), "cull (one closed convex shape)", nothing
    if scene.order in ("painter", "given"):
        order = (painter(camera.depth(facets.corners).mean(axis=1)) if scene.order == "painter"
                 else np.arange(n))
        pairs = overlap_pairs(grid(camera.project(facets.corners), scale))
        free = np.zeros(n, dtype=bool) if pairs is None else ~np.isin(np.arange(n), np.concatenate(pairs))
        kept = order[~free[order]]
        name = "painter (sorted by mean depth)" if scene.order == "painter" else "given (the facets' own order)"
        return (free, facets.corners[kept], kept, f"{name}; {int((~free).sum())} of {n} facets overlap others",
                pairs)
    size = max([s.extent() for s in scene.shapes], default=1.0)
    try:
        ordered = exact_order(facets.corners, camera.project(facets.corners), normals, camera.eye,
                              camera.depth, size)
    except TooManyPairs as error:
        if scene.order == "exact":
            raise SceneError("order", f"'exact' would examine {error}; use order = 'painter' or 'auto'") from None
        order = painter(camera.depth(facets.corners).mean(axis=1))
        return np.zeros(n, bool), facets.corners[order], order, f"painter (exact skipped: {error})", None
    drawn = int(ordered.free.sum()) + len(ordered.parents)
    return (ordered.free, ordered.polygons, ordered.parents,
            f"exact; {int((~ordered.free).sum())} of {n} facets overlap others ({ordered.pairs} pairs), "
            f"{ordered.cyclic} in cycles, {ordered.split} split; {drawn} polygons ordered",
            ordered.overlaps)


def draw_list(scene: Scene):
    """The visible facets as drawn: screen polygons (px) and colours, in order.

    Returns ``(screen (n, K, 2) float, rgb (n, 3) uint8, shape (n,) int,
    depth (n, K) float)``: first the facets that overlap nothing, then the
    ordered ones (or their fragments). The tests rasterise this
    independently of the SVG.
    """
    scene = resolve_tolerances(scene)
    facets, normals, two_sided, indices, camera = lit_facets(scene, Stats())
    visible = cull(normals, camera.eye, ~two_sided)
    sides, _ = ground_sides(scene, facets.take(visible), normals[visible], indices[visible], camera)
    ramps = np.stack([s.palette(scene.light) for s in scene.shapes])
    polygons, colors, shapes = [], [], []
    for facets, normals, indices in sides:
        free, sequence, parents, _, _ = arrange(scene, facets, normals, camera, grid_scale(scene))
        width = max(facets.corners.shape[1], sequence.shape[1])
        polygons.append(np.concatenate([pad_corners(facets.corners[free], width), pad_corners(sequence, width)]))
        owners = np.concatenate([np.flatnonzero(free), parents])
        colors.append(ramps[facets.shape[owners], indices[owners]])
        shapes.append(facets.shape[owners])
    width = max(p.shape[1] for p in polygons)
    polygons = np.concatenate([pad_corners(p, width) for p in polygons])
    return (camera.project(polygons), np.concatenate(colors), np.concatenate(shapes), camera.depth(polygons))


def bands(screen, shape, indices, tables) -> list[Layer]:
    """One path per colour: the outline of all facets of one shape and ramp index.

    For facets whose drawing order does not matter (the visible facets of
    one closed convex shape, or facets that overlap nothing): same-coloured
    neighbours merge, so inner edges vanish from the file and the raster.
    """
    if len(screen) == 0:
        return []
    # Brightest first: the underlay's strokes of darker bands then lie over
    # brighter ones, never the reverse (measured: fewer out-of-range pixels
    # where narrow specular bands crowd together, tests/test_seams.py).
    values, group = np.unique((255 - indices) * len(tables) + shape, return_inverse=True)
    points, starts, loop_group = outline.union(screen, group)
    data = grouped_path_data(points, starts, loop_group, len(values))
    colors = tables[values % len(tables), 255 - values // len(tables)].tolist()
    return [Layer(d, c, c) for d, c in zip(data, colors) if d]


def runs(screen, indices, shape, wire, tables, background) -> list[Layer]:
    """Painter-ordered paths: consecutive facets of one colour share a path.

    Merging only consecutive facets keeps the drawing order exactly; a
    wireframe facet is its own path (filled with the background, stroked in
    the ramp's full colour), so later facets hide the lines behind them.
    """
    key = shape * 256 + indices
    new = np.ones(len(key), dtype=bool)
    new[1:] = (key[1:] != key[:-1]) | wire[1:] | wire[:-1]
    run = np.cumsum(new) - 1
    points, starts, loop_run = outline.union(screen, run)
    data = grouped_path_data(points, starts, loop_run, int(run[-1]) + 1)
    first = np.flatnonzero(new)
    fills = tables[shape[first], indices[first]].tolist()
    lines = tables[shape[first], 205].tolist()
    back = css_color(background)
    layers = []
    for d, fill, line, is_wire in zip(data, fills, lines, wire[first].tolist()):
        if d:
            layers.append(Layer(d, back, line, width=1.0) if is_wire else Layer(d, fill, fill))
    return layers


def wire_edges(screen, table) -> list[Layer]:
    """The seed's ``facettes()``: every edge of the visible facets, once."""
    start = screen.reshape(-1, 2)
    end = np.roll(screen, -1, axis=1).reshape(-1, 2)
    proper = np.any(start != end, axis=1)
    start, end = start[proper], end[proper]
    swap = _less(end, start)[:, None]
    pairs = np.concatenate([np.where(swap, end, start), np.where(swap, start, end)], axis=1)
    unique = np.unique(pairs, axis=0)
    d = path_data(unique.reshape(-1, 2), np.arange(0, 2 * len(unique) + 1, 2), closed=False)
    return [Layer(d, None, table[205], width=1.0)] if d else []


def _less(a, b):
    """Row-wise lexicographic ``a < b`` for (n, 2) int arrays."""
    return (a[:, 0] < b[:, 0]) | ((a[:, 0] == b[:, 0]) & (a[:, 1] < b[:, 1]))


def grid_scale(scene: Scene) -> int:
    """viewBox units per px: ``10 ** precision`` (1 decimal unless resolved otherwise)."""
    return 10 ** (1 if scene.canvas.precision is None else scene.canvas.precision)


