"""Translucent shapes: each one's front surface, as a group drawn at its opacity over the rest.

What the picture shows, with ``opacity`` below 1 on some shapes:

1. the opaque shapes (and the ground and shadow) drawn exactly as if the
   translucent ones were absent, so nothing behind a translucent shape is
   hidden or left out of the file; translucent shapes cast no shadow;
2. then, for each translucent shape, farthest first (by the mean depth of
   its facets), its *front surface*: at each point, its nearest facet,
   wherever no opaque shape (or the ground) is nearer. That is what the
   scene of the opaque shapes and this one shows of this one, all taken
   as opaque: the exact order and the hidden-polygon removal find it, as
   for any picture.
3. That surface is drawn as one group (``<g opacity="...">``) of colour
   bands, with its own underlay, so no seam shows inside it; the group is
   composited once: colour ``a * shape + (1 - a) * behind``.

Lines, points and labels (:mod:`svgfacets.strokes`) show through
translucent shapes: they are drawn twice, as seen among the opaque shapes
alone (before the groups, so that a translucent shape in front tints
them), and where nothing at all hides them (after the groups, in front);
a translucent shape's own edges are drawn once, after, in their hidden
style where hidden.

Where two translucent shapes overlap on screen, the one drawn later (the
nearer by mean depth) is composited over the other, which is right
wherever it is also the nearer at that point (shapes apart in depth).

The group holds the shape's drawn polygons and, should any of them not be
cut to its visible part (a polygon with more occluders than
:data:`svgfacets.hidden.MAX_OCCLUDERS_CLIPPED` is drawn whole), every
polygon drawn after it that overlaps it: an opaque occluder drawn in the
group at its own colour leaves the picture as it was (``a O + (1 - a) O``).
"""

from __future__ import annotations

import copy
from dataclasses import replace

import numpy as np

from .frame import Frame, keeping
from .geometry import pad_corners
from .layers import bands, runs, silhouette
from .ordering import arrange
from .pairs import overlap_pairs


def translucent_shapes(frame: Frame) -> list[int]:
    """Indices of the shapes with opacity below 1 that have facets, farthest first."""
    shapes = frame.scene.shapes
    found = [i for i, s in enumerate(shapes) if s.opacity < 1]
    if not found:
        return []
    facets = frame.facets
    depth = frame.view.depth(facets.corners).mean(axis=1)
    total = np.bincount(facets.shape, weights=depth, minlength=len(shapes))
    count = np.bincount(facets.shape, minlength=len(shapes))
    found = [i for i in found if count[i] and shapes[i].opacity > 0]
    return sorted(found, key=lambda i: (-total[i] / count[i], i))


def opaque(frame: Frame) -> Frame:
    """The frame without its translucent shapes."""
    return keeping(frame, np.array([s.opacity == 1 for s in frame.scene.shapes], dtype=bool))


def through(frame: Frame, overlay) -> tuple:
    """``(beneath, above)``: what ``overlay(frame)`` (:func:`svgfacets.strokes.overlay`) draws
    beneath the translucent groups and above them.

    Beneath: the lines, points and labels as seen among the opaque shapes,
    hidden parts in their style. Above: only what no shape hides (hidden
    parts left out), and the translucent shapes' edges in their style; a
    label drawn above is not drawn beneath too.
    """
    scene = frame.scene
    beneath = overlay(opaque(frame))
    marks = tuple(_omitting(m, "hidden") if hasattr(m, "hidden") else m for m in scene.marks)
    shapes = tuple(_omitting(s, "edges_hidden") if s.opacity == 1 else s for s in scene.shapes)
    seen = copy.copy(scene)
    object.__setattr__(seen, "marks", marks)
    object.__setattr__(seen, "shapes", shapes)
    above = overlay(replace(frame, scene=seen))
    beneath.captions = [c for c in beneath.captions if c not in above.captions]
    return beneath, above


def _omitting(item, name: str):
    """A copy of the frozen ``item`` with its hidden style ``name`` set to ``"omit"``."""
    item = copy.copy(item)
    object.__setattr__(item, name, "omit")
    return item


def front_surface(frame: Frame, shape: int, visible, cover, stats):
    """``(layers, silhouette)`` of the group that draws ``shape``'s front surface.

    ``visible(frame, batch, screen, wire, cover, stats)`` is the pipeline's
    cutting of a batch to what is seen (:func:`svgfacets.render.visible`);
    ``cover`` the ground in SVG units, or ``None``.
    """
    scene = frame.scene
    mask = np.array([s.opacity == 1 or i == shape for i, s in enumerate(scene.shapes)], dtype=bool)
    sub = keeping(frame, mask)
    arrangement = arrange(sub)
    polygons, rows, indices, wires, sequence, mine = [], [], [], [], [], []
    for number, batch in enumerate(arrangement.batches):
        facets = batch.facets
        if len(facets) == 0:
            continue
        screen = sub.to_units(facets.corners)
        wire = sub.wire[facets.shape]
        seen = visible(sub, batch, screen, wire, cover if number < arrangement.ground_slot else None, stats)
        # Banded polygons come before the ordered ones of their batch, and
        # overlap nothing of it; a batch comes after the ones beyond it.
        banded = np.arange(len(seen.owners)) - len(seen.owners)
        for found, owners, rank in ((seen.banded, seen.owners, banded),
                                    (seen.ordered, seen.parents[seen.slots], seen.slots)):
            polygons.append(found)
            rows.append(facets.palette[owners])
            indices.append(facets.index[owners])
            wires.append(wire[owners])
            mine.append(facets.shape[owners] == shape)
            sequence.append(np.stack([np.full(len(owners), number), rank], axis=1))
    if not polygons:
        return [], ""
    width = max(p.shape[1] for p in polygons)
    polygons = np.concatenate([pad_corners(p, width) for p in polygons])
    rows, indices, wires, mine = map(np.concatenate, (rows, indices, wires, mine))
    sequence = np.concatenate(sequence)
    if not mine.any():
        return [], ""
    order = np.lexsort((sequence[:, 1], sequence[:, 0]))          # the drawing order of the batches
    polygons, rows, indices, wires, mine = polygons[order], rows[order], indices[order], wires[order], mine[order]
    sequence = sequence[order]
    candidates = np.arange(int(np.argmax(mine)), len(mine))       # from the first polygon of the shape on
    pairs = overlap_pairs(polygons[candidates])
    if pairs is None:                   # too many to look at: every later polygon may cover it
        chosen = candidates
        apart = False
    else:
        a, b = candidates[pairs[0]], candidates[pairs[1]]      # a drawn before b
        covering = mine[a] & ~mine[b]
        chosen = np.union1d(np.flatnonzero(mine), b[covering])
        inside = np.isin(a, chosen) & np.isin(b, chosen)
        apart = not inside.any()
    picked = polygons[chosen]
    background = scene.canvas.background
    if apart:
        layers = bands(picked, rows[chosen], indices[chosen], frame.tables)
    else:
        _, slots = np.unique(sequence[chosen], axis=0, return_inverse=True)
        slots = slots.reshape(-1)
        first_of = np.unique(slots, return_index=True)[1]
        layers = runs(picked, slots, indices[chosen][first_of], rows[chosen][first_of], wires[chosen][first_of],
                      frame.tables, background)
    outline = picked[~wires[chosen]]
    return layers, silhouette(outline, sub.convex, frame.units) if len(outline) else ""
