"""The pipeline: scene -> frame -> order -> hidden polygons -> layers -> SVG.

Each stage lives in its own module and receives the prepared
:class:`~svgfacets.frame.Frame` (or plain arrays); this module only
strings them together and counts what they did.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import paint, svg, translucency
from .colorbar import colorbar
from .colors import css_color
from .frame import Frame, prepare
from .geometry import pad_corners
from .hidden import seen_parts
from .layers import bands, runs, silhouette, wire_edges
from .ordering import Arrangement, Batch, arrange
from .shadow import shadow_layer
from .strokes import overlay
from .svg import Layer, Picture, polygons_data
from .writer import write_output


@dataclass
class Stats:
    """What a render did, for ``--verbose`` and the SVG's ``<desc>``."""

    facets: int = 0
    dropped: int = 0
    clipped: int = 0    # perspective: facets wholly behind the near plane
    culled: int = 0
    hidden: int = 0     # polygons (facets or fragments) that later ones cover
    drawn: int = 0      # polygons drawn
    paths: int = 0
    order: str = ""


def render(scene, path=None, *, stats: Stats | None = None, scale: float = 1.0) -> str:
    """Render ``scene`` to SVG text; write it to ``path`` (.svg, .png, .pdf) if given.

    ``scale``: raster pixels per px for a PNG. ``stats``, if given, is
    filled in with what the render did. A PNG or PDF is painted from the
    picture itself (:mod:`svgfacets.paint`), not from the SVG text.

    >>> import svgfacets
    >>> text = svgfacets.render(svgfacets.Scene([svgfacets.sphere(meridians=8, parallels=4)]))
    >>> "<path" in text
    True
    """
    drawn = picture(scene, stats)
    text = XML_HEADER + svg.to_svg(drawn)
    if path is not None:
        write_output(text, path, scale=scale, painter=lambda suffix: paint.encode(drawn, suffix, scale))
    return text


def picture(scene, stats: Stats | None = None) -> Picture:
    """Everything ``scene`` shows, as the SVG writer and the painter take it: the pipeline."""
    stats = stats if stats is not None else Stats()
    frame = prepare(scene)
    translucent = translucency.translucent_shapes(frame)
    if translucent or any(s.opacity < 1 for s in scene.shapes):
        drawn = compose_translucent(frame, translucent, stats)
    else:
        shadow = shadow_layer(frame)
        arrangement = arrange(frame)
        drawn = compose(frame, arrangement, shadow, stats)
    drawn.colorbar = colorbar(frame.scene, frame.ranges)
    if drawn.overlays and (scene.marks or any(s.edges != "none" for s in scene.shapes)):
        beneath, above = translucency.through(frame, overlay)
        drawn.beneath = beneath.marks, beneath.captions
    else:
        above = overlay(frame)
    drawn.marks, drawn.captions = above.marks, above.captions
    return drawn


XML_HEADER = '<?xml version="1.0" encoding="utf-8"?>\n'


def compose(frame: Frame, arrangement: Arrangement, shadow: Layer | None, stats: Stats) -> Picture:
    """Draw each batch (hidden polygons left out, layers and silhouette) into a picture."""
    stats.facets, stats.dropped, stats.clipped = frame.made, frame.dropped, frame.clipped
    stats.culled, stats.order = arrangement.culled, arrangement.method
    ground = cover = None
    if frame.ground is not None:
        cover = frame.to_units(frame.ground)[None]
        ground = Layer(polygons_data(cover), css_color(frame.scene.ground.color))
    if ground is None or not frame.view.looks_down_on(frame.scene.ground.z):
        shadow = None                           # no ground, or the shadow lies on the side not seen
    groups = [draw(frame, batch, cover if slot < arrangement.ground_slot else None, stats)
              for slot, batch in enumerate(arrangement.batches)]
    stats.paths = sum(len(layers) for layers, _ in groups)
    canvas = frame.scene.canvas
    return Picture(canvas.width, canvas.height, frame.units, css_color(canvas.background), canvas.title,
                   describe(frame.scene, stats), ground, shadow, groups, arrangement.ground_slot)


def compose_translucent(frame: Frame, translucent: list, stats: Stats) -> Picture:
    """The opaque shapes' picture, then each translucent shape's front surface as a group at its
    opacity (:mod:`svgfacets.translucency`)."""
    solid = translucency.opaque(frame)
    picture = compose(solid, arrange(solid), shadow_layer(solid), stats)
    cover = None if frame.ground is None else frame.to_units(frame.ground)[None]
    for shape in translucent:
        layers, outline = translucency.front_surface(frame, shape, visible, cover, Stats())
        if layers:
            picture.overlays.append((layers, outline, frame.scene.shapes[shape].opacity))
            stats.paths += len(layers)
    picture.description = describe(frame.scene, stats, len(translucent))
    return picture


def describe(scene, stats: Stats, translucent: int = 0) -> str:
    """The SVG's ``<desc>``: the canvas's own, or what the render did."""
    return scene.canvas.description or (
        f"{stats.facets} facets, {stats.dropped} of zero area dropped, "
        + (f"{stats.clipped} behind the near plane, " if stats.clipped else "") + f"{stats.culled} culled, "
        f"{stats.hidden} hidden; order: {stats.order or 'none'}; {stats.paths} paths"
        + (f"; {translucent} translucent" if translucent else ""))


def draw(frame: Frame, batch: Batch, cover, stats: Stats):
    """Layers and silhouette of one batch (one side of the ground).

    ``cover (1, k, 2)`` int: the ground in SVG units when it is drawn after
    the batch (for the batch beyond it): it may hide some of the batch's facets.
    """
    facets, tables = batch.facets, frame.tables
    stats.hidden += batch.occluded
    if len(facets) == 0:
        return [], ""
    screen = frame.to_units(facets.corners)
    wire = frame.wire[facets.shape]
    if frame.convex and frame.scene.order == "auto" and wire.any():
        stats.drawn += len(facets)
        return wire_edges(screen, tables[0]), ""
    seen = visible(frame, batch, screen, wire, cover, stats)
    layers = drawn_layers(seen, facets, wire, tables, frame.scene.canvas.background)
    if frame.convex:
        return layers, silhouette(screen, True, frame.units)
    return layers, silhouette(screen[~wire & seen.drawn], False, frame.units)


@dataclass
class Drawn:
    """What is drawn of a batch, in SVG units, with the facet each polygon comes from.

    ``banded (m, K, 2)`` are drawn in any order (they overlap nothing else
    drawn), by colour bands; ``rank (m,)``, where given, is their place in
    the exact order (:func:`svgfacets.layers.bands`). ``ordered (p, K, 2)``
    are drawn in the order of their ``slots (p,)`` (ascending), slot ``i``
    being a part of facet ``parents[i]``. ``drawn (n,)``: the facets some
    part of which is drawn.
    """

    banded: np.ndarray
    owners: np.ndarray
    rank: np.ndarray | None
    ordered: np.ndarray
    slots: np.ndarray
    parents: np.ndarray
    drawn: np.ndarray


def visible(frame: Frame, batch: Batch, screen, wire, cover, stats: Stats) -> Drawn:
    """A batch's polygons cut to what is seen (:func:`svgfacets.hidden.seen_parts`), as :class:`Drawn`."""
    ordered = frame.to_units(batch.polygons)
    seen = seen_parts(batch, screen, ordered, wire, cover, frame.units)
    stats.hidden += seen.hidden
    polygons, slots, parents = seen.drawn_in_order(ordered, batch.parents)
    # Wireframe facets that overlap nothing are drawn one by one (a band
    # would lose their inner edges), before the ordered ones.
    lone = np.flatnonzero(seen.free & wire)
    if len(lone):
        polygons.insert(0, screen[lone])
        slots = [np.arange(len(lone))] + [s + len(lone) for s in slots]
        parents = np.concatenate([lone, parents])
    drawn = seen.free.copy()
    drawn[parents] = True
    drawn[seen.free_owner] = True
    stats.drawn += int(seen.free.sum()) + len(np.unique(seen.free_owner)) + len(parents) - len(lone)
    free = seen.free & ~wire
    banded = [screen[free], seen.free_pieces]
    owners = [np.flatnonzero(free), seen.free_owner]
    rank = None
    if seen.apart and not wire.any():
        # Everything drawn meets nothing else: the order no longer matters,
        # and each colour becomes one band over the whole batch.
        banded += polygons
        owners += [parents[np.concatenate(slots)]]
        rank = np.concatenate([np.full(len(owners[0]) + len(owners[1]), -1.0), np.concatenate(slots)])
        polygons, parents = [], parents[:0]
    width = max(p.shape[1] for p in banded)
    banded = np.concatenate([pad_corners(p, width) for p in banded])
    if len(parents):
        width = max(p.shape[1] for p in polygons)
        polygons, slots = np.concatenate([pad_corners(p, width) for p in polygons]), np.concatenate(slots)
        by_slot = np.argsort(slots, kind="stable")
        polygons, slots = polygons[by_slot], slots[by_slot]
    else:
        polygons, slots = np.zeros((0, screen.shape[1], 2), np.int64), np.zeros(0, np.int64)
    return Drawn(banded, np.concatenate(owners), rank, polygons, slots, parents, drawn)


def drawn_layers(seen: Drawn, facets, wire, tables, background) -> list:
    """The colour bands of what is drawn in any order, then the runs of what is drawn in order."""
    layers = bands(seen.banded, facets.palette[seen.owners], facets.index[seen.owners], tables, seen.rank)
    if len(seen.parents):
        parents = seen.parents
        layers += runs(seen.ordered, seen.slots, facets.index[parents], facets.palette[parents],
                       wire[parents], tables, background)
    return layers
