"""Seam pixels of an SVG's cairosvg raster, by the rule of issue 11.

Self-contained (numpy and cairosvg only, nothing from svgfacets' pipeline),
so that it measures any SVG: svgfacets' own, a peer's, one edited by hand.

The rule: rasterise the SVG as it is (antialiased), and again with
``shape-rendering="crispEdges"`` set on the root ``<svg>`` element.
cairosvg maps ``crispEdges`` to ``cairo.ANTIALIAS_NONE`` and the property
is inherited (``cairosvg/surface.py``: ``SHAPE_ANTIALIAS``; checked in
``tests/test_seams_meshes.py``: every crisp pixel of two triangles is one
of their exact colours). With antialiasing off, every pixel takes the
colour of one polygon, so conflation cannot happen there. A *seam pixel*
is one whose antialiased colour lies more than ``levels`` levels, in some
channel, outside the [min, max] of the crisp raster's colours over its
3 x 3 neighbourhood: an edge pixel honestly mixes the colours next to it,
so stays within that range; a pixel where the background (or a polygon
drawn behind) shows through the antialiased shared edge of two polygons
leaves it.

Transparent pixels are composited over white first (what a page shows).

On the canvas's border the 3 x 3 neighbourhood reaches past the picture:
the crisp raster is then drawn with a margin around the canvas (the root's
size and ``viewBox`` grown), so that a polygon's edge in the last pixel
column, whose colour the crisp raster shows only beyond the canvas, is not
counted as a seam (it was: 10 of the 10 pixels the rule found on gallery
figure 51, ``tests/test_seams_surfaces.py``). Where nothing is drawn in the
margin, or the SVG's size is not given in px, the border pixel's own
crisp colour stands in for the pixels beyond it, as the rule first did.
"""

from __future__ import annotations

import re

import numpy as np

from .raster import rasterize

#: The issue's threshold (levels of 255).
SEAM_LEVELS = 32
#: The stricter count reported alongside.
FINE_LEVELS = 8


def seam_pixels(svg_text, scale: float = 1, levels: float = SEAM_LEVELS):
    """``(count, mask)``: the seam pixels of ``svg_text`` at ``scale``, ``levels`` levels.

    ``mask`` is an ``(h, w) bool`` array. For the count at several
    thresholds from one pair of rasters, use :func:`seam_counts`.
    """
    smooth, low, high = _rasters(svg_text, scale)
    mask = _outside(smooth, low, high, levels)
    return int(mask.sum()), mask


def seam_counts(svg_text, scale: float = 1, levels=(SEAM_LEVELS, FINE_LEVELS)) -> dict:
    """``{levels: count}`` for each threshold, from one pair of rasters (default 32 and 8)."""
    smooth, low, high = _rasters(svg_text, scale)
    return {level: int(_outside(smooth, low, high, level).sum()) for level in levels}


def crisp(svg_text) -> str:
    """The same SVG with ``shape-rendering="crispEdges"`` on its root element (antialiasing off).

    An attribute the root already has is replaced.
    """
    text = svg_text.decode("utf-8") if isinstance(svg_text, bytes) else svg_text
    match = re.search(r"<svg\b[^>]*>", text)
    if match is None:
        raise ValueError("no <svg> element")
    tag = re.sub(r'\sshape-rendering\s*=\s*("[^"]*"|\'[^\']*\')', "", match.group(0))
    tag = tag.replace("<svg", '<svg shape-rendering="crispEdges"', 1)
    return text[:match.start()] + tag + text[match.end():]


def over_white(svg_text, scale: float = 1) -> np.ndarray:
    """``(h, w, 3) float``: cairosvg's raster of ``svg_text`` at ``scale``, composited over white."""
    rgba = rasterize(svg_text, scale=scale).astype(np.float64)
    alpha = rgba[..., 3:4] / 255.0
    return rgba[..., :3] * alpha + 255.0 * (1.0 - alpha)


def seams_between(smooth: np.ndarray, sharp: np.ndarray, levels: float = SEAM_LEVELS) -> np.ndarray:
    """``(h, w) bool``: the rule on two rasters of one picture from any renderer
    (``(h, w, 3)``, over white): antialiased ``smooth`` against crisp ``sharp``.

    For the rasters of another renderer (a browser's screenshots of the SVG
    and of :func:`crisp` of it); :func:`seam_pixels` uses cairosvg's.
    """
    smooth, sharp = np.asarray(smooth, np.float64), np.asarray(sharp, np.float64)
    if sharp.shape != smooth.shape:
        raise ValueError(f"crisp raster is {sharp.shape}, antialiased {smooth.shape}")
    return _outside(smooth, *_crisp_range(sharp), levels)


def _rasters(svg_text, scale):
    """The antialiased raster and the crisp raster's 3 x 3 channel-wise min and max."""
    smooth = over_white(svg_text, scale)
    beyond = crisp_with_border(svg_text, scale, smooth.shape[:2])
    if beyond is not None:
        return (smooth, *_crisp_range(*beyond))
    sharp = over_white(crisp(svg_text), scale)
    if sharp.shape != smooth.shape:
        raise ValueError(f"crisp raster is {sharp.shape}, antialiased {smooth.shape}")
    return (smooth, *_crisp_range(sharp))


def _crisp_range(sharp, padded=None):
    """Channel-wise min and max over each pixel's 3 x 3 neighbourhood; ``padded
    (h + 2, w + 2, 3)``, where given, holds the crisp pixels around the picture."""
    h, w = sharp.shape[:2]
    if padded is None:
        padded = np.pad(sharp, ((1, 1), (1, 1), (0, 0)), mode="edge")
    windows = [padded[dy:dy + h, dx:dx + w] for dy in range(3) for dx in range(3)]
    return np.minimum.reduce(windows), np.maximum.reduce(windows)


def crisp_with_border(svg_text, scale, size):
    """``(sharp (h, w, 3), padded (h + 2, w + 2, 3))``: the crisp raster, from one drawing of
    the picture grown by a margin, and it with the crisp pixels just past the canvas around it
    (the edge pixel where nothing is drawn there); ``None`` where the margin cannot be drawn
    (a size not in px, or a margin that is not a whole number of raster pixels).

    The grown picture is the crisp one moved by whole pixels, so its inside is the
    crisp raster itself (``tests/test_seams_surfaces.py`` checks that it is)."""
    text = svg_text.decode("utf-8") if isinstance(svg_text, bytes) else svg_text
    margin = 1.0 / scale if scale < 1 else 1.0       # px: at least one raster pixel
    step = margin * scale
    if abs(step - round(step)) > 1e-9:
        return None
    step = int(round(step))
    grown = _grown(crisp(text), margin)
    if grown is None:
        return None
    rgba = rasterize(grown, scale=scale)
    h, w = size
    if rgba.shape[:2] != (h + 2 * step, w + 2 * step):
        return None
    rgba = rgba.astype(np.float64)
    alpha = rgba[..., 3:4] / 255.0
    full = rgba[..., :3] * alpha + 255.0 * (1.0 - alpha)
    sharp = full[step:step + h, step:step + w]
    rows = np.r_[step - 1, step:step + h, step + h]
    columns = np.r_[step - 1, step:step + w, step + w]
    ring = full[np.ix_(rows, columns)]
    drawn = rgba[np.ix_(rows, columns)][..., 3] > 0
    edge = np.pad(sharp, ((1, 1), (1, 1), (0, 0)), mode="edge")
    return sharp, np.where(drawn[..., None], ring, edge)


_LENGTH = r'\s{0}\s*=\s*"\s*([0-9.eE+-]+)\s*(px)?\s*"'


def _grown(text, margin: float):
    """``text`` with its root's width, height and viewBox grown by ``margin`` px on every side,
    or ``None`` when its size is not given in px (or its viewBox cannot be read)."""
    match = re.search(r"<svg\b[^>]*>", text)
    tag = match.group(0)
    sizes = [re.search(_LENGTH.format(key), tag) for key in ("width", "height")]
    if not all(sizes):
        return None
    width, height = (float(size.group(1)) for size in sizes)
    box = re.search(r'\sviewBox\s*=\s*"([^"]*)"', tag)
    if box is None:
        x, y, box_width, box_height = 0.0, 0.0, width, height
    else:
        values = re.split(r"[\s,]+", box.group(1).strip())
        if len(values) != 4:
            return None
        x, y, box_width, box_height = (float(v) for v in values)
    if width <= 0 or height <= 0:
        return None
    sx, sy = box_width / width, box_height / height
    new = re.sub(_LENGTH.format("width"), f' width="{width + 2 * margin!r}"', tag, count=1)
    new = re.sub(_LENGTH.format("height"), f' height="{height + 2 * margin!r}"', new, count=1)
    view = (f'viewBox="{x - margin * sx!r} {y - margin * sy!r} '
            f'{box_width + 2 * margin * sx!r} {box_height + 2 * margin * sy!r}"')
    new = re.sub(r'\sviewBox\s*=\s*"[^"]*"', "", new).replace("<svg", f"<svg {view}", 1)
    return text[:match.start()] + new + text[match.end():]


def _outside(smooth, low, high, levels):
    return np.any((smooth < low - levels) | (smooth > high + levels), axis=-1)
