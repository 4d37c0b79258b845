"""PNG and PDF painted straight from the picture onto a cairo surface.

cairosvg makes a PNG or a PDF by parsing the SVG text back into a tree of
elements and walking it in Python, which takes many times the render itself
for a figure of thousands of paths. The picture (:class:`svgfacets.svg.Picture`)
already holds every path's data, paint and order, so :func:`encode` draws it
with cairo (cairocffi, which cairosvg brings) in the order and with the rules
the SVG states, as cairosvg would draw that SVG: the same viewBox, the
underlay of the facets clipped to their silhouette and stroked at
:data:`~svgfacets.svg.UNDERLAY_WIDTH` in each path's colour, then the facets
exactly; the ground and its clipped shadow; translucent groups through an
alpha; lines (dashes, caps, joins), markers and text (cairo's toy text, the
first family of the list, as cairosvg does); the colour bar.

The PDF keeps every path a vector. cairosvg stays the renderer of the
checks: ``tests/test_paint.py`` holds this painter to cairosvg's raster of
the same SVG, pixel by pixel, on every gallery figure.
"""

from __future__ import annotations

import io
import math
import re

import numpy as np

from . import colors
from .svg import FONTS, UNDERLAY_WIDTH, Picture

_TOKEN = re.compile(r"[MmLlHhVvZzAa]|[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def encode(picture: Picture, suffix: str, scale: float = 1.0) -> bytes:
    """The bytes of ``picture`` as ``.png`` (``scale`` pixels per px) or ``.pdf`` (1 px = 0.75 pt)."""
    import cairocffi as cairo

    left, top, right, bottom = picture.colorbar.room if picture.colorbar else (0, 0, 0, 0)
    width, height = picture.width + left + right, picture.height + top + bottom
    out = io.BytesIO()
    if suffix == ".png":
        surface = cairo.ImageSurface(cairo.FORMAT_ARGB32, int(width * scale), int(height * scale))
        factor = scale
    else:
        surface = cairo.PDFSurface(out, width * 0.75, height * 0.75)
        surface.set_metadata(cairo.PDF_METADATA_CREATE_DATE, "")    # no date: the same scene, the same bytes
        factor = 0.75
    context = cairo.Context(surface)
    context.scale(factor / picture.units, factor / picture.units)
    context.translate(left * picture.units, top * picture.units)
    _draw(cairo, context, picture, vector=suffix == ".pdf")
    context._check_status()              # the calls made straight to cairo's library (_layer)
    if suffix == ".png":
        surface.write_to_png(out)
    surface.finish()
    return out.getvalue()


def _draw(cairo, ctx, picture: Picture, vector: bool) -> None:
    s = picture.units
    left, top, right, bottom = picture.colorbar.room if picture.colorbar else (0, 0, 0, 0)
    ctx.rectangle(-left * s, -top * s, (picture.width + left + right) * s, (picture.height + top + bottom) * s)
    _fill(ctx, picture.background)
    for slot, (layers, silhouette) in enumerate(picture.groups):
        if slot == picture.ground_slot:
            _ground(ctx, picture)
        _facets(cairo, ctx, layers, silhouette, s, vector)
    if picture.ground_slot >= len(picture.groups):
        _ground(ctx, picture)
    _overlay(cairo, ctx, *picture.beneath, s)
    for layers, silhouette, opacity in picture.overlays:
        ctx.push_group()
        _facets(cairo, ctx, layers, silhouette, s, vector)
        ctx.pop_group_to_source()
        ctx.paint_with_alpha(float(f"{opacity:.4f}"))
    _overlay(cairo, ctx, picture.marks, picture.captions, s)
    if picture.colorbar:
        _colorbar(cairo, ctx, picture.colorbar, s)


_HEX = re.compile(r"#[0-9a-fA-F]{6}")


def _rgb(color: str) -> tuple[float, float, float]:
    """A colour as cairo's channels: the facets' ``#rrggbb`` read at once, any other CSS colour by
    :func:`svgfacets.colors.parse_color` (the scene's own colours: the same parser as the scene's)."""
    if _HEX.fullmatch(color):
        value = int(color[1:], 16)
        return (value >> 16) / 255, ((value >> 8) & 255) / 255, (value & 255) / 255
    r, g, b = colors.parse_color(color)
    return r / 255, g / 255, b / 255


def _fill(ctx, color: str, alpha: float = 1.0, preserve: bool = False) -> None:
    ctx.set_source_rgba(*_rgb(color), alpha)
    ctx.fill_preserve() if preserve else ctx.fill()


def _ground(ctx, picture: Picture) -> None:
    if picture.ground is None:
        return
    _path(ctx, picture.ground.d)
    _fill(ctx, picture.ground.fill)
    if picture.shadow is not None and picture.shadow.d:
        ctx.save()
        _path(ctx, picture.ground.d)
        ctx.clip()
        _path(ctx, picture.shadow.d)
        _fill(ctx, picture.shadow.fill)
        ctx.restore()


def _facets(cairo, ctx, layers, silhouette: str, s: int, grouped: bool) -> None:
    """The underlay (clipped to the silhouette, stroked in each path's colour), then the
    facets exactly: the two ``<use>`` of :func:`svgfacets.svg._facets`."""
    if not layers:
        return
    hides = any(layer.width is None for layer in layers)
    ctx.set_line_join(cairo.LINE_JOIN_ROUND)
    paths = [d if d is not None else layer.d for d, layer in zip(_prepare([layer.d for layer in layers]), layers)]
    if UNDERLAY_WIDTH and silhouette and hides:
        if grouped:
            # PDF: the underlay as one group, clipped as a whole (the SVG's clip-path on the
            # <use>); cairo's PDF writer takes seconds over a clip applied to 10,000 paths
            ctx.push_group()
        else:
            # PNG: every path clipped, as cairosvg clips them (its raster is the checks' reference)
            ctx.save()
            _path(ctx, silhouette)
            ctx.clip()
        for layer, path in zip(layers, paths):
            _layer(ctx, layer, path, s, UNDERLAY_WIDTH * s)
        if grouped:
            ctx.pop_group_to_source()
            ctx.save()
            _path(ctx, silhouette)
            ctx.clip()
            ctx.paint()
        ctx.restore()
    for layer, path in zip(layers, paths):
        _layer(ctx, layer, path, s, None if hides else 1.0)


def _layer(ctx, layer, path, s: int, inherited: float | None) -> None:
    """One facet path (``path``: its data, prepared or as text): its fill, and its stroke at its own
    width, or at the ``<use>``'s ``inherited`` width (``None``: the exact drawing, whose inherited
    strokes are hidden). The calls go to cairo's library straight (cairocffi's wrappers check the
    status after each one; :func:`encode` checks it once, at the end): this runs for every path."""
    from cairocffi import cairo as library

    width = layer.width * s if layer.width is not None else inherited
    _path(ctx, path)
    stroke = layer.stroke if width else None
    pointer = ctx._pointer
    if layer.fill:
        library.cairo_set_source_rgb(pointer, *_rgb(layer.fill))
        (library.cairo_fill_preserve if stroke else library.cairo_fill)(pointer)
    if stroke:
        library.cairo_set_line_width(pointer, width)
        library.cairo_set_source_rgb(pointer, *_rgb(stroke))
        library.cairo_stroke(pointer)
    library.cairo_new_path(pointer)


def _overlay(cairo, ctx, marks, captions, s: int) -> None:
    for mark in marks:
        _path(ctx, mark.d)
        if mark.width is None:
            _fill(ctx, mark.color, mark.opacity)
            continue
        ctx.set_line_width(float(f"{mark.width * s:.3f}"))
        ctx.set_line_join(cairo.LINE_JOIN_ROUND)
        if mark.dash:
            ctx.set_dash([float(f"{v * s:.3f}") for v in mark.dash])
            ctx.set_line_cap(cairo.LINE_CAP_BUTT)
        else:
            ctx.set_line_cap(cairo.LINE_CAP_ROUND)
        ctx.set_source_rgba(*_rgb(mark.color), mark.opacity)
        ctx.stroke()
        ctx.set_dash([])
    for caption in captions:
        _text(cairo, ctx, caption.x, caption.y, caption.text, caption.size * s, caption.font, caption.anchor,
              caption.color, caption.opacity)


def _text(cairo, ctx, x, y, text, size, font, anchor, color, opacity=1.0, turned=False) -> None:
    """Text as cairosvg draws it: cairo's toy face of the first family, anchored by its extents."""
    ctx.save()
    ctx.select_font_face(font.split(",")[0].strip("\"' "), cairo.FONT_SLANT_NORMAL, cairo.FONT_WEIGHT_NORMAL)
    ctx.set_font_size(float(f"{size:.3f}"))
    x_bearing, _, width, _, _, _ = ctx.text_extents(text)
    shift = {"middle": -(width / 2 + x_bearing), "end": -(width + x_bearing)}.get(anchor, 0.0)
    ctx.translate(x, y)
    if turned:
        ctx.rotate(-math.pi / 2)
    ctx.set_source_rgba(*_rgb(color), opacity)
    x_now = shift
    for letter in text:                       # letter by letter, hinted glyphs, as cairosvg draws text
        advance = ctx.text_extents(letter)[4]
        if not letter.isspace():
            ctx.move_to(x_now, 0)
            ctx.show_text(letter)
        x_now += advance
    ctx.restore()


def _colorbar(cairo, ctx, bar, s: int) -> None:
    def u(value):
        return int(round(value * s))

    for x, y, w, h, colour in bar.levels:
        ctx.rectangle(u(x), u(y), u(w), u(h))
        _fill(ctx, colour)
    x, y, w, h = bar.box
    ctx.set_line_width(float(s))
    ctx.set_line_join(cairo.LINE_JOIN_MITER)
    ctx.set_line_cap(cairo.LINE_CAP_BUTT)
    ctx.rectangle(u(x), u(y), u(w), u(h))
    ctx.set_source_rgb(*_rgb(bar.color))
    ctx.stroke()
    if bar.ticks:
        for x0, y0, x1, y1 in bar.ticks:
            ctx.move_to(u(x0), u(y0))
            ctx.line_to(u(x1), u(y1))
        ctx.stroke()
    for x, y, content, anchor, turned in bar.texts:
        _text(cairo, ctx, u(x), u(y), content, float(f"{bar.font_size * s:.3f}"), FONTS, anchor, bar.color,
              turned=turned)


#: A facet layer's data: closed polygons, each ``M x y`` then relative ``l`` pairs and ``z``.
_POLYGONS = re.compile(r"(?:M-?\d+[ -]\d+l[-\d ]*z)+")
MOVE_TO, LINE_TO, CLOSE_PATH = 0, 1, 3       # cairo_path_data_type_t


def _path(ctx, d) -> None:
    """The SVG path data ``d`` as cairo's current path: prepared path data
    (:func:`_prepare`) in one call, a string of closed polygons through the same
    numpy parse, any other data token by token."""
    if isinstance(d, np.ndarray):
        return _append(ctx, d)
    if len(d) > 64 and _POLYGONS.fullmatch(d):
        prepared = _prepare([d])[0]
        if prepared is not None:
            return _append(ctx, prepared)
    _tokens(ctx, d)


def _prepare(paths: list) -> list:
    """Each path's cairo path data (``(n, 2) float64`` rows of ``cairo_path_data_t``), parsed
    with numpy all at once for the paths that are closed polygons ``M x y l dx dy ... z``
    (the facet layers: nearly all the data), ``None`` for the others (and for all, when
    this cairocffi has no cffi handles)."""
    try:
        from cairocffi import cairo as library, ffi  # noqa: F401 (checked here, used by _append)
    except ImportError:
        return [None] * len(paths)
    chosen = [i for i, d in enumerate(paths) if _POLYGONS.fullmatch(d)]
    result = [None] * len(paths)
    if not chosen:
        return result
    joined = "".join(paths[i] for i in chosen)
    spaced = joined.replace("l", " ").replace("z", " ").replace("-", " -")
    counts = np.fromiter((len(chunk.split()) // 2 for chunk in spaced.split("M")[1:]), dtype=np.int64)
    numbers = np.fromstring(spaced.replace("M", " "), sep=" ").reshape(-1, 2)   # noqa: NPY201 (text mode)
    if counts.sum() != len(numbers):
        return result
    # each polygon's first pair is absolute, the others steps from the one before
    first = np.zeros(len(numbers), dtype=bool)
    first[np.cumsum(counts) - counts] = True
    points = np.cumsum(numbers, axis=0)
    points -= np.repeat(points[first] - numbers[first], counts, axis=0)
    # cairo_path_data_t: a header (type, length) then its point; close_path is a header alone
    rows = 2 * counts + 1
    size = int(rows.sum())
    data = np.zeros((size, 2), dtype=np.float64)
    polygon_start = np.cumsum(rows) - rows
    within = np.arange(len(points)) - np.repeat(np.cumsum(counts) - counts, counts)
    header = np.repeat(polygon_start, counts) + 2 * within
    data[header + 1] = points
    headers = data.view(np.int32).reshape(size, 4)
    headers[header, 0] = np.where(first, MOVE_TO, LINE_TO)
    headers[header, 1] = 2
    close = polygon_start + 2 * counts
    headers[close, 0] = CLOSE_PATH
    headers[close, 1] = 1
    # each path's polygons: as many as its M's
    ends = np.cumsum([paths[i].count("M") for i in chosen])
    bounds = np.concatenate([[0], np.cumsum(rows)])[np.concatenate([[0], ends])]
    for i, low, high in zip(chosen, bounds[:-1].tolist(), bounds[1:].tolist()):
        result[i] = data[low:high]
    return result


def _append(ctx, data: np.ndarray) -> None:
    """Prepared rows of ``cairo_path_data_t`` appended to the current path in one call."""
    from cairocffi import cairo as library, ffi

    path = ffi.new("cairo_path_t *")
    path.status = 0
    path.data = ffi.cast("cairo_path_data_t *", ffi.from_buffer(data))
    path.num_data = len(data)
    library.cairo_append_path(ctx._pointer, path)


def _tokens(ctx, d: str) -> None:
    """The SVG path data ``d`` (the commands svgfacets writes: M m L l H h V v Z z A a), token by token."""
    tokens = _TOKEN.findall(d)
    command, i, count = "M", 0, len(tokens)
    x = y = start_x = start_y = 0.0
    while i < count:
        token = tokens[i]
        if token.isalpha():
            command = token
            i += 1
            if command in "Zz":
                ctx.close_path()
                x, y = start_x, start_y
            continue
        relative = command.islower()
        kind = command.upper()
        if kind in "ML":
            dx, dy = float(tokens[i]), float(tokens[i + 1])
            i += 2
            x, y = (x + dx, y + dy) if relative else (dx, dy)
            if kind == "M":
                ctx.move_to(x, y)
                start_x, start_y = x, y
                command = "l" if relative else "L"          # pairs after a moveto are linetos
            else:
                ctx.line_to(x, y)
        elif kind == "H":
            value = float(tokens[i])
            i += 1
            x = x + value if relative else value
            ctx.line_to(x, y)
        elif kind == "V":
            value = float(tokens[i])
            i += 1
            y = y + value if relative else value
            ctx.line_to(x, y)
        elif kind == "A":
            rx, ry, angle, large, sweep, ex, ey = (float(t) for t in tokens[i:i + 7])
            i += 7
            ex, ey = (x + ex, y + ey) if relative else (ex, ey)
            _arc(ctx, x, y, rx, ry, angle, bool(large), bool(sweep), ex, ey)
            x, y = ex, ey
        else:
            raise ValueError(f"path command {command!r} is not one svgfacets writes")


def _arc(ctx, x0, y0, rx, ry, angle, large, sweep, x1, y1) -> None:
    """An SVG elliptical arc from (x0, y0) to (x1, y1), by its centre (SVG 1.1, appendix F.6)."""
    if (x0, y0) == (x1, y1):
        return
    rx, ry = abs(rx), abs(ry)
    if rx == 0 or ry == 0:
        ctx.line_to(x1, y1)
        return
    phi = math.radians(angle)
    cos, sin = math.cos(phi), math.sin(phi)
    dx, dy = (x0 - x1) / 2, (y0 - y1) / 2
    xp, yp = cos * dx + sin * dy, -sin * dx + cos * dy
    grow = (xp / rx) ** 2 + (yp / ry) ** 2
    if grow > 1:
        rx, ry = rx * math.sqrt(grow), ry * math.sqrt(grow)
    num = max(rx * rx * ry * ry - rx * rx * yp * yp - ry * ry * xp * xp, 0.0)
    root = math.sqrt(num / (rx * rx * yp * yp + ry * ry * xp * xp)) * (-1 if large == sweep else 1)
    cxp, cyp = root * rx * yp / ry, -root * ry * xp / rx
    cx, cy = cos * cxp - sin * cyp + (x0 + x1) / 2, sin * cxp + cos * cyp + (y0 + y1) / 2
    start = math.atan2((yp - cyp) / ry, (xp - cxp) / rx)
    end = math.atan2((-yp - cyp) / ry, (-xp - cxp) / rx)
    ctx.save()
    ctx.translate(cx, cy)
    ctx.rotate(phi)
    ctx.scale(rx, ry)
    (ctx.arc if sweep else ctx.arc_negative)(0, 0, 1, start, end)
    ctx.restore()
