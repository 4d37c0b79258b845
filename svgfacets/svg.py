"""SVG text from integer outlines, through svgwrite (validation off).

Coordinates are integers in a viewBox scaled by ``10 ** precision``: a shared
vertex is the same integer in every path that uses it, nothing is rounded
twice, and path data needs no decimal points. Paths use relative ``l``
commands after an absolute ``M``, formatted for whole arrays at once.

The facets are defined once in ``<defs>`` and drawn twice with ``<use>``:
first with a stroke in each path's own colour, clipped to the silhouette
(the *underlay*; for one convex shape, to the silhouette moved half a pixel
inwards, off the antialiased rim), then exactly, its strokes made invisible.
Antialiasing lets the underlay, not the background, show through the shared
edges: that is what removes the seams (the conflation artefact) without
moving any edge, for the cost of one ``stroke`` attribute per path.

A figure is self-contained: every id starts with a prefix made from a hash
of the figure's own content (:func:`figure_prefix`), and every paint is a
presentation attribute of its path (no ``<style>``, no class), so any number
of figures can be inlined in one HTML page.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field

import numpy as np

#: Width (px) of the underlay's stroke; see tests/test_seams.py and the README.
#: ``None`` leaves the underlay out (only for measuring what it buys).
UNDERLAY_WIDTH: float | None = 0.5

_PIECES = np.array(["M%d %d", "M%d %dz", "l%d %d", "l%d %dz", " %d %d", " %d %dz"])
_PIECES = np.concatenate([_PIECES, np.char.add("|", _PIECES)])


def path_data(points: np.ndarray, starts: np.ndarray, closed: bool = True) -> str:
    """Path data for loops on the integer grid.

    Parameters
    ----------
    points : (p, 2) int
        Loop vertices, loop after loop.
    starts : (L + 1,) int
        Loop ``i`` is ``points[starts[i]:starts[i + 1]]``.
    closed : bool
        Close every loop with ``z`` (polygons) or leave it open (polylines).

    >>> path_data(np.array([[10, 20], [30, 20], [30, 5]]), np.array([0, 3]))
    'M10 20l20 0 0-15z'
    """
    return grouped_path_data(points, starts, np.zeros(len(starts) - 1, np.int64), 1, closed)[0]


def grouped_path_data(points, starts, loop_groups, count: int, closed: bool = True) -> list[str]:
    """Path data of each group of loops, formatted in one pass.

    ``loop_groups`` (L,) gives each loop's group, sorted; returns ``count``
    strings (empty for a group without loops).
    """
    points = np.asarray(points, dtype=np.int64)
    starts = np.asarray(starts, dtype=np.int64)
    loop_groups = np.asarray(loop_groups, dtype=np.int64)
    if len(points) == 0:
        return [""] * count
    points, starts = _drop_repeats(points, starts)
    total = len(points)
    first = np.zeros(total, dtype=bool)
    first[starts[:-1]] = True
    second = np.zeros(total + 1, dtype=bool)
    second[starts[:-1] + 1] = True
    second = second[:total] & ~first
    last = np.zeros(total, dtype=bool)
    last[starts[1:] - 1] = closed
    opens = np.zeros(total, dtype=bool)
    new_group = np.ones(len(loop_groups), dtype=bool)
    new_group[1:] = loop_groups[1:] != loop_groups[:-1]
    opens[starts[:-1][new_group]] = True
    values = np.where(first[:, None], points, points - np.roll(points, 1, axis=0))
    kind = np.where(first, 0, np.where(second, 2, 4)) + last + 6 * opens
    text = "".join(_PIECES[kind].tolist()) % tuple(values.ravel().tolist())
    pieces = text.replace(" -", "-").split("|")[1:]
    result = [""] * count
    for group, piece in zip(loop_groups[new_group].tolist(), pieces):
        result[group] = piece
    return result


def polygons_data(polygons: np.ndarray) -> str:
    """Path data for ``(m, k, 2)`` integer polygons, one closed subpath each."""
    m, k, _ = polygons.shape
    return path_data(polygons.reshape(-1, 2), np.arange(0, m * k + 1, k))


def _drop_repeats(points: np.ndarray, starts: np.ndarray):
    """Remove a vertex equal to the one before it in its loop (zero-length edges)."""
    count = len(points)
    same = np.zeros(count, dtype=bool)
    same[1:] = np.all(points[1:] == points[:-1], axis=1)
    same[starts[:-1]] = False
    if not same.any():
        return points, starts
    keep = ~same
    kept_before = np.concatenate([[0], np.cumsum(keep)])
    return points[keep], kept_before[starts]


@dataclass
class Layer:
    """One ``<path>``: data on the integer grid, fill and stroke colours.

    ``width`` is an own stroke width in px (wireframes); ``None`` lets the
    underlay/overlay ``<use>`` decide.
    """

    d: str
    fill: str | None
    stroke: str | None = None
    width: float | None = None


@dataclass
class Picture:
    """Everything the SVG shows, already reduced to path data."""

    width: int
    height: int
    units: int                      # viewBox units per px, 10 ** precision
    background: str
    title: str
    description: str
    ground: Layer | None = None
    shadow: Layer | None = None     # clipped to the ground
    groups: list = field(default_factory=list)   # (layers, silhouette) batches, back to front
    ground_slot: int = 0            # how many groups come before the ground
    marks: list = field(default_factory=list, repr=False)     # svgfacets.strokes.Mark: lines, heads, markers
    captions: list = field(default_factory=list, repr=False)  # svgfacets.strokes.Caption: text
    # Drawn after everything: (layers, silhouette, opacity) of each translucent
    # shape's front surface (svgfacets.translucency), and the colour bar. Left
    # out of repr (and so of the hash of figures without them).
    overlays: list = field(default_factory=list, repr=False)
    colorbar: object = field(default=None, repr=False)
    # (marks, captions) drawn before the translucent groups: lines seen through them.
    beneath: tuple = field(default=((), ()), repr=False)


def to_svg(picture: Picture) -> str:
    """The SVG document as text (deterministic: same picture, same bytes).

    Every id starts with :func:`figure_prefix` of the picture, so that
    different figures inlined in one HTML page never resolve each other's
    references; no paint goes through CSS (an inline ``<style>`` applies
    to the whole page, and some renderers ignore it).
    """
    import svgwrite     # on first use: its grammar costs a tenth of a second, which `import svgfacets` must not pay

    s = picture.units
    prefix = figure_prefix(picture)
    # A colour bar widens the picture beyond the canvas, on its side.
    left, top, right, bottom = picture.colorbar.room if picture.colorbar else (0, 0, 0, 0)
    width, height = picture.width + left + right, picture.height + top + bottom
    drawing = svgwrite.Drawing(size=(width, height), profile="full", debug=False)
    drawing.viewbox(-left * s, -top * s, width * s, height * s)
    drawing.set_desc(title=picture.title, desc=picture.description or None)
    if picture.colorbar:
        drawing.add(drawing.rect(insert=(-left * s, -top * s), size=(width * s, height * s), fill=picture.background))
    else:
        drawing.add(drawing.rect(size=(picture.width * s, picture.height * s), fill=picture.background))
    for slot, (layers, silhouette) in enumerate(picture.groups):
        if slot == picture.ground_slot:
            _ground(drawing, picture, prefix)
        # The nearest batch is "facets"; one beyond the ground is "facets-0".
        _facets(drawing, layers, silhouette, s, prefix, "" if slot == len(picture.groups) - 1 else f"-{slot}")
    if picture.ground_slot >= len(picture.groups):
        _ground(drawing, picture, prefix)
    _overlay(drawing, *picture.beneath, s)
    for number, (layers, silhouette, opacity) in enumerate(picture.overlays):
        group = drawing.add(drawing.g(opacity=number_text(opacity, 4)))
        _facets(drawing, layers, silhouette, s, prefix, f"-translucent-{number}", group)
    _overlay(drawing, picture.marks, picture.captions, s)
    if picture.colorbar:
        _colorbar(drawing, picture.colorbar, s)
    return drawing.tostring()


def _overlay(drawing, marks, captions, s: int) -> None:
    """Lines, markers and text over what is drawn so far, each with its paint as attributes."""
    if marks:
        # Solid lines get round caps of their own and dashes none (butt, the default), rather
        # than a group's round caps that dashes override: cairosvg ignores a "butt" that
        # overrides an inherited cap, and would round every dash.
        group = drawing.add(drawing.g(stroke_linejoin="round"))
        for mark in marks:
            attributes = {"fill": "none", "stroke": mark.color, "stroke_width": number_text(mark.width * s)} \
                if mark.width is not None else {"fill": mark.color}
            if mark.dash:
                attributes["stroke_dasharray"] = " ".join(number_text(v * s) for v in mark.dash)
            elif mark.width is not None:
                attributes["stroke_linecap"] = "round"
            if mark.opacity != 1.0:
                attributes["opacity"] = number_text(mark.opacity)
            group.add(drawing.path(d=mark.d, **attributes))
    for caption in captions:
        attributes = {"font_size": number_text(caption.size * s), "font_family": caption.font,
                      "fill": caption.color}
        if caption.anchor != "start":
            attributes["text_anchor"] = caption.anchor
        if caption.opacity != 1.0:
            attributes["opacity"] = number_text(caption.opacity)
        drawing.add(drawing.text(caption.text, insert=(caption.x, caption.y), **attributes))


def figure_prefix(picture: Picture) -> str:
    """``"sf"`` and 8 hex digits of a hash of everything the picture draws, then ``-``.

    The same picture always gets the same prefix (same bytes); two
    different ones get different prefixes but for a 1 in 4 billion chance.
    """
    extras = ((picture.overlays,) if picture.overlays else ()) + ((picture.colorbar,) if picture.colorbar else ())
    drawn = repr((picture, UNDERLAY_WIDTH) + extras)
    if picture.marks or picture.captions:
        drawn += repr((picture.marks, picture.captions))
    if any(picture.beneath):
        drawn += repr(picture.beneath)
    digest = hashlib.sha256(drawn.encode("utf-8")).hexdigest()
    return f"sf{digest[:8]}-"


def _ground(drawing, picture: Picture, prefix: str) -> None:
    """The ground, and the shadow clipped to it."""
    if picture.ground is None:
        return
    drawing.add(drawing.path(d=picture.ground.d, fill=picture.ground.fill))
    if picture.shadow is not None and picture.shadow.d:
        clip = drawing.defs.add(drawing.clipPath(id=f"{prefix}ground"))
        clip.add(drawing.path(d=picture.ground.d))
        drawing.add(drawing.path(d=picture.shadow.d, fill=picture.shadow.fill, clip_path=f"url(#{prefix}ground)"))


def _facets(drawing, layers, silhouette: str, s: int, prefix: str, suffix: str, parent=None) -> None:
    """Facet paths defined once, drawn as the underlay then exactly (see the module doc),
    into ``parent`` (a group; by default the drawing).

    Ids ``{prefix}facets{suffix}`` and ``{prefix}silhouette{suffix}``.
    """
    parent = drawing if parent is None else parent
    if not layers:
        return
    # The paths of the underlay's colours keep a stroke of their own colour;
    # the exact drawing must hide it. A path's own stroke attribute wins over
    # anything the <use> sets, so `stroke="none"` there would not remove it;
    # a zero width alone is drawn as a hairline by Skia; a zero width and a
    # zero opacity hide it everywhere. Wireframe paths then restore their
    # own opacity (only in a batch that mixes them with filled ones).
    hides = any(layer.width is None for layer in layers)
    group = drawing.defs.add(drawing.g(id=f"{prefix}facets{suffix}"))
    for layer in layers:
        attributes = _attributes(layer, s)
        if hides and layer.width is not None:
            attributes["stroke_opacity"] = "1"
        group.add(drawing.path(d=layer.d, **attributes))
    if UNDERLAY_WIDTH and silhouette and hides:
        clip = drawing.defs.add(drawing.clipPath(id=f"{prefix}silhouette{suffix}"))
        clip.add(drawing.path(d=silhouette))
        parent.add(drawing.use(f"#{prefix}facets{suffix}", stroke_width=number_text(UNDERLAY_WIDTH * s),
                               stroke_linejoin="round", clip_path=f"url(#{prefix}silhouette{suffix})"))
    if hides:
        parent.add(drawing.use(f"#{prefix}facets{suffix}", stroke_width="0", stroke_opacity="0"))
    else:
        parent.add(drawing.use(f"#{prefix}facets{suffix}"))


def _attributes(layer: Layer, units: int) -> dict:
    """A layer's fill and stroke as presentation attributes (svgwrite names)."""
    attributes = {"fill": layer.fill or "none"}
    if layer.stroke:
        attributes["stroke"] = layer.stroke
    if layer.width is not None:
        attributes["stroke_width"] = number_text(layer.width * units)
        attributes["stroke_linejoin"] = "round"
    return attributes


def number_text(value: float, decimals: int = 3) -> str:
    """A number for SVG text: at most ``decimals`` decimals, no trailing zeros."""
    text = f"{value:.{decimals}f}".rstrip("0").rstrip(".")
    return text or "0"



#: The colour bar's text: fonts that cairosvg (through fontconfig), Chromium and PDF viewers find.
FONTS = "DejaVu Sans, Liberation Sans, Arial, Helvetica, sans-serif"


def _colorbar(drawing, bar, s: int) -> None:
    """The colour bar (:class:`svgfacets.colorbar.Bar`): its levels, outline, ticks and text."""
    def u(value):
        return int(round(value * s))

    levels = drawing.add(drawing.g())
    for x, y, w, h, colour in bar.levels:
        levels.add(drawing.path(d=f"M{u(x)} {u(y)}h{u(w)}v{u(h)}h{-u(w)}z", fill=colour))
    x, y, w, h = bar.box
    line = number_text(s)
    drawing.add(drawing.path(d=f"M{u(x)} {u(y)}h{u(w)}v{u(h)}h{-u(w)}z", fill="none", stroke=bar.color,
                             stroke_width=line))
    if bar.ticks:
        d = "".join(f"M{u(x0)} {u(y0)}L{u(x1)} {u(y1)}" for x0, y0, x1, y1 in bar.ticks)
        drawing.add(drawing.path(d=d, fill="none", stroke=bar.color, stroke_width=line))
    if bar.texts:
        texts = drawing.add(drawing.g(font_family=FONTS, font_size=number_text(bar.font_size * s), fill=bar.color))
        for x, y, content, anchor, turned in bar.texts:
            extra = {"transform": f"rotate(-90 {u(x)} {u(y)})"} if turned else {}
            texts.add(drawing.text(content, insert=(u(x), u(y)), text_anchor=anchor, **extra))
