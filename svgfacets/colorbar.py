"""The colour bar: a shape's colormap beside the figure, ticked on its range.

Layout, in px (``t = (v - low) / (high - low)`` places a value ``v``):

* ``right``: the bar's left edge is ``GAP`` px right of the canvas, its
  centre level with the canvas's; ``t = 0`` at the bottom, 1 at the top, so
  ``y(v) = top + length (1 - t)``; ticks and their labels on the outer side,
  the label beyond them, turned to read upwards. ``left`` mirrors it.
* ``bottom``: the bar's top edge ``GAP`` px below the canvas, centred;
  ``x(v) = left + length t``; labels below. ``top`` mirrors it.

The bar is the 256 levels of the colormap, as the facets are quantised
(:func:`svgfacets.colormaps.levels`): level ``k`` covers ``t`` from
``(k - 1/2) / 255`` to ``(k + 1/2) / 255`` (half as much at either end).
Each level's rectangle runs on to the bar's far end and the next is drawn
over it, so neighbours share no antialiased edge (no seam). The SVG grows
by the room the bar, its ticks and text take on that side (text widths are
estimated at :data:`CHARACTER` em per character, generously).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import colormaps
from .colors import css_color, parse_color

#: px between the canvas and the bar, tick length, gap before a tick label,
#: before the label, and the free border beyond everything.
GAP, TICK, PAD, LABEL_PAD, BORDER = 12.0, 5.0, 3.0, 6.0, 8.0
#: Estimated width of a character of the tick labels, in em (DejaVu Sans
#: digits are 0.64 em), the ascent and descent of a line, and the height of
#: a digit (a tick's label is centred on it).
CHARACTER, ASCENT, DESCENT, DIGIT = 0.64, 0.76, 0.24, 0.73


@dataclass(frozen=True)
class Bar:
    """A colour bar ready to write, in px (the SVG writer scales to its units).

    ``levels``: ``(x, y, w, h, '#rrggbb')`` rectangles in drawing order;
    ``box``: the bar's ``(x, y, w, h)``; ``ticks``: ``(x0, y0, x1, y1)``
    segments; ``texts``: ``(x, y, text, anchor, turned)``; ``room``: the px
    added on the left, top, right and bottom of the canvas.
    """

    levels: tuple
    box: tuple
    ticks: tuple
    texts: tuple
    color: str
    font_size: float
    room: tuple


def nice_ticks(low: float, high: float, count: int) -> list[float]:
    """About ``count`` round values within ``[low, high]``: multiples of a step of 1, 2, 2.5 or 5
    times a power of ten, the smallest that gives at most ``count`` ticks.

    >>> nice_ticks(0.0, 1.0, 5), nice_ticks(-0.43, 1.0, 5)
    ([0.0, 0.25, 0.5, 0.75, 1.0], [0.0, 0.5, 1.0])
    """
    if count <= 0:
        return []
    span = high - low
    raw = span / max(count - 1, 1)
    power = 10.0 ** math.floor(math.log10(raw))
    for mantissa in (1, 2, 2.5, 5, 10):
        step = mantissa * power
        first, last = math.ceil(low / step - 1e-9), math.floor(high / step + 1e-9)
        if last - first + 1 <= count:
            break
    values = [k * step for k in range(first, last + 1)]
    decimals = max(0, -math.floor(math.log10(step) + 1e-9)) + (1 if mantissa == 2.5 else 0)
    return [round(v, decimals + 1) + 0.0 for v in values]


def tick_labels(values, explicit: bool) -> list[str]:
    """Tick values as text: all with the fewest decimals that write each exactly (as
    matplotlib's ``0.00 0.25 0.50``), or ``%g`` for lists given and for very large or small
    magnitudes; negatives with the minus sign U+2212, as the axes' ticks
    (:func:`svgfacets.elements.tick_text`)."""
    if not values:
        return []
    biggest = max(abs(v) for v in values)
    if explicit or biggest >= 1e5 or (biggest and biggest < 1e-3):
        return [_g(v).replace("-", "\u2212") for v in values]
    for decimals in range(0, 7):
        texts = [f"{v:.{decimals}f}" for v in values]
        if all(abs(float(t) - v) <= 1e-9 * max(1.0, biggest) for t, v in zip(texts, values)):
            break
    texts = [t[1:] if t.startswith("-") and float(t) == 0 else t for t in texts]      # no "-0.00"
    return [t.replace("-", "\u2212") for t in texts]       # the minus sign, as the axes' ticks write it


def _g(value: float) -> str:
    text = f"{value:.6g}"
    return "0" if float(text) == 0 else text


def text_color(background: str) -> str:
    """Black on a light background, white on a dark one (relative luminance 0.5)."""
    r, g, b = (c / 255.0 for c in parse_color(background))
    linear = [c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4 for c in (r, g, b)]
    return "#000000" if 0.2126 * linear[0] + 0.7152 * linear[1] + 0.0722 * linear[2] > 0.18 else "#ffffff"


def colorbar(scene, ranges) -> Bar | None:
    """The scene's colour bar, laid out beside its canvas, or ``None``."""
    settings = scene.colorbar
    if settings is None:
        return None
    number = scene.colorbar_shape
    shape = scene.shapes[number]
    low, high = (float(v) for v in ranges[number])
    table = colormaps.colormap(shape.colormap)
    canvas = scene.canvas
    upright = settings.position in ("right", "left")
    side = canvas.height if upright else canvas.width
    thickness, length = settings.size if settings.size is not None else (16.0, round(0.7 * side))
    if isinstance(settings.ticks, tuple):
        values = [v for v in settings.ticks if low - 1e-9 * (high - low) <= v <= high + 1e-9 * (high - low)]
        labels = tick_labels(values, True)
    else:
        values = nice_ticks(low, high, settings.ticks)
        labels = tick_labels(values, False)
    t = [(v - low) / (high - low) for v in values]
    size = settings.font_size
    widest = max((len(text) for text in labels), default=0) * CHARACTER * size
    start = np.maximum((np.arange(256) - 0.5) / 255.0, 0.0)
    keep = np.ones(256, dtype=bool)
    keep[1:] = np.any(table[1:] != table[:-1], axis=1)          # a level like the one before adds nothing
    colours = [css_color("rgb(%d, %d, %d)" % tuple(c)) for c in table[keep].tolist()]
    start = start[keep]
    ticks, texts = [], []
    label = settings.label
    if upright:
        top = (canvas.height - length) / 2.0
        left = canvas.width + GAP if settings.position == "right" else -GAP - thickness
        levels = tuple((left, top, thickness, length * (1 - a), c) for a, c in zip(start.tolist(), colours))
        outer = left + thickness if settings.position == "right" else left
        sign = 1.0 if settings.position == "right" else -1.0
        anchor = "start" if sign > 0 else "end"
        for value, text in zip(t, labels):
            y = top + length * (1 - value)
            ticks.append((outer, y, outer + sign * TICK, y))
            texts.append((outer + sign * (TICK + PAD), y + DIGIT / 2 * size, text, anchor, False))
        edge = outer + sign * (TICK + PAD + widest)
        if label:
            x = edge + LABEL_PAD + ASCENT * size if sign > 0 else edge - LABEL_PAD - DESCENT * size
            texts.append((x, top + length / 2, label, "middle", True))
            edge = x + DESCENT * size if sign > 0 else x - ASCENT * size
        far = edge + sign * BORDER
        low_y, high_y = top - size, top + length + size
        room = ((max(0.0, -far), max(0.0, -low_y), 0.0, max(0.0, high_y - canvas.height)) if sign < 0 else
                (0.0, max(0.0, -low_y), far - canvas.width, max(0.0, high_y - canvas.height)))
        box = (left, top, thickness, length)
    else:
        left = (canvas.width - length) / 2.0
        top = canvas.height + GAP if settings.position == "bottom" else -GAP - thickness
        levels = tuple((left + length * a, top, length * (1 - a), thickness, c) for a, c in zip(start.tolist(), colours))
        outer = top + thickness if settings.position == "bottom" else top
        sign = 1.0 if settings.position == "bottom" else -1.0
        for value, text in zip(t, labels):
            x = left + length * value
            ticks.append((x, outer, x, outer + sign * TICK))
            y = outer + TICK + PAD + ASCENT * size if sign > 0 else outer - TICK - PAD - DESCENT * size
            texts.append((x, y, text, "middle", False))
        edge = outer + sign * (TICK + PAD + (size if labels else 0.0))
        if label:
            y = edge + LABEL_PAD + ASCENT * size if sign > 0 else edge - LABEL_PAD - DESCENT * size
            texts.append((left + length / 2, y, label, "middle", False))
            edge = y + DESCENT * size if sign > 0 else y - ASCENT * size
        far = edge + sign * BORDER
        half = max([widest / 2] + [len(label) * CHARACTER * size / 2])
        low_x, high_x = min(left, left + length / 2 - half) - half, max(left + length, left + length / 2 + half) + half
        room = ((max(0.0, -low_x), max(0.0, -far), max(0.0, high_x - canvas.width), 0.0) if sign < 0 else
                (max(0.0, -low_x), 0.0, max(0.0, high_x - canvas.width), far - canvas.height))
        box = (left, top, length, thickness)
    room = tuple(int(math.ceil(r)) for r in room)
    color = css_color(settings.color) if settings.color else text_color(canvas.background)
    return Bar(levels, box, tuple(ticks), tuple(texts), color, size, room)
