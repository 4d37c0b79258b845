"""Comparing two pictures: silhouettes, shading, and a visual diff.

Two renders of a scene (say, at two tessellations, or before and after a
change) are compared pixel by pixel, with numpy only:

* the **silhouette** of a picture (:func:`masks`) is every pixel whose colour
  differs from the background by more than :data:`MASK_LEVELS` levels in some
  channel. Two silhouettes are compared by the size of their symmetric
  difference and by the Hausdorff distance between their outlines, which is
  exact (a Euclidean distance transform, :func:`distance_transform`);
* the **shading** is compared where both silhouettes cover the pixel: the
  mean and the 95th percentile of the largest channel difference;
* :func:`diff_image` draws where the pictures differ, and :func:`write_png`
  writes it (a small PNG encoder; :func:`read_png` decodes 8-bit RGB and
  RGBA PNG files, so PNG renders can be compared too);
* :func:`wrong_pixels_against_zbuffer` checks a render's visibility against
  a z-buffer of its own facets (:func:`zbuffer`): the tests' exactness oracle,
  also used by ``svgfacets bench``.

Colours are compared premultiplied by their alpha, as RGBA: for opaque
pictures (every svgfacets render) these are the plain 0..255 levels, and
fully transparent pixels are all alike whatever colour they carry.

>>> import numpy as np
>>> a = np.zeros((20, 20, 4), np.uint8); a[..., 3] = 255
>>> b = a.copy(); b[5:10, 5:10, 0] = 200
>>> compare(a, a).worst, compare(a, b).silhouette_pixels
(0.0, 25)
"""

from __future__ import annotations

import math
import os
import struct
import zlib
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

#: A pixel belongs to a silhouette when it differs from the background by
#: more than this many levels in some channel.
MASK_LEVELS = 8

#: A pixel counts as differing when the two pictures differ there by more
#: than this many levels in some channel (the seam tests' threshold).
DIFF_LEVELS = 4

#: The largest picture compared or decoded, in pixels (about 1 GB of work
#: arrays): 64 megapixels, e.g. 8000 x 8000.
MAX_PIXELS = 64_000_000

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


class ImageError(ValueError):
    """An input that is not a picture that can be compared: names it and why."""


# --------------------------------------------------------------------------
# The comparison


@dataclass(frozen=True)
class Comparison:
    """How far picture B is from picture A.

    Attributes
    ----------
    silhouette_pixels : int
        Pixels in exactly one of the two silhouettes (the symmetric difference).
    silhouette_hausdorff_px : float
        Hausdorff distance (px) between the two silhouettes' outlines: the
        farthest any outline pixel of one lies from the other's outline.
        0 when both pictures are empty, ``inf`` when exactly one is.
    shading_mean, shading_p95 : float
        Mean and 95th percentile of the largest channel difference (levels,
        0 to 255) over the pixels inside both silhouettes; 0 when no pixel is.
    differing_pixels : int
        Pixels whose largest channel difference exceeds :data:`DIFF_LEVELS`.
    total_pixels : int
        Pixels compared (``height * width``).
    tolerance : float or None
        The tolerance :meth:`ok` uses when it is given none.
    """

    silhouette_pixels: int
    silhouette_hausdorff_px: float
    shading_mean: float
    shading_p95: float
    differing_pixels: int
    total_pixels: int
    tolerance: float | None = None

    @property
    def worst(self) -> float:
        """One number for the whole comparison: the larger of the silhouette
        error in px (``silhouette_hausdorff_px``) and the shading error in
        percent of the full 0..255 range (``shading_p95 / 255 * 100``).

        ``worst <= T`` therefore means: no outline is more than T px from
        the other picture's outline, and 95 % of the shared pixels are
        within T % of full scale. 0 for identical pictures.
        """
        return max(self.silhouette_hausdorff_px, self.shading_p95 / 255.0 * 100.0)

    def ok(self, tolerance: float | None = None) -> bool:
        """``worst <= tolerance`` (by default the tolerance given to :func:`compare`)."""
        tolerance = self.tolerance if tolerance is None else tolerance
        if tolerance is None:
            raise ValueError("ok() needs a tolerance: pass one, or give compare() one")
        tolerance = float(tolerance)
        if not tolerance >= 0:
            raise ValueError(f"tolerance must be a number >= 0, got {tolerance}")
        return self.worst <= tolerance

    def as_dict(self) -> dict:
        """The fields, ``worst``, and ``ok`` (``None`` without a tolerance), as plain numbers."""
        result = asdict(self)
        result["worst"] = self.worst
        result["ok"] = None if self.tolerance is None else self.ok()
        return result

    def table(self) -> str:
        """The metrics as a short Markdown table (readable as plain text too)."""
        total = max(self.total_pixels, 1)
        rows = [
            ("silhouette pixels (in one only)",
             f"{self.silhouette_pixels:,} of {self.total_pixels:,} ({100 * self.silhouette_pixels / total:.2f} %)"),
            ("silhouette Hausdorff", f"{_number(self.silhouette_hausdorff_px)} px"),
            ("shading mean (inside both)", f"{self.shading_mean:.2f} levels"),
            ("shading p95 (inside both)", f"{self.shading_p95:.2f} levels"),
            (f"differing pixels (> {DIFF_LEVELS} levels)",
             f"{self.differing_pixels:,} of {self.total_pixels:,} ({100 * self.differing_pixels / total:.2f} %)"),
            ("worst (max of px, p95 %)", _number(self.worst)),
        ]
        if self.tolerance is not None:
            verdict = "ok" if self.ok() else "FAIL"
            rows.append(("tolerance", f"{_number(self.tolerance)}: {verdict}"))
        left = max(len(name) for name, _ in rows)
        right = max(len(value) for _, value in rows)
        lines = [f"| {'metric':<{left}} | {'value':>{right}} |", f"|{'-' * (left + 2)}|{'-' * (right + 1)}:|"]
        lines += [f"| {name:<{left}} | {value:>{right}} |" for name, value in rows]
        return "\n".join(lines)


def _number(value: float) -> str:
    return "inf" if math.isinf(value) else f"{value:.2f}"


def compare(a, b, background=None, tolerance: float | None = None) -> Comparison:
    """Compare picture ``b`` with picture ``a``.

    Parameters
    ----------
    a, b
        ``(h, w, 4)`` (or ``(h, w, 3)``) uint8 arrays of the same shape, or
        SVG text or bytes, PNG bytes, or paths of SVG or PNG files. SVGs are
        rasterised at their own size; when the two sizes differ, an SVG ``b``
        is rasterised at ``a``'s size (or an SVG ``a`` at ``b``'s when ``b``
        is a fixed raster). Two rasters of different shapes are refused.
    background
        The background colour of both pictures: ``(r, g, b)``, ``(r, g, b,
        a)``, or a colour string such as ``'#rrggbb'``. By default each
        picture's own, the most common colour of its border.
    tolerance
        Kept in the result for :meth:`Comparison.ok` and the table.

    Raises
    ------
    ValueError (:class:`ImageError`)
        Shapes that differ, or an input that is not a picture. A missing
        file raises ``FileNotFoundError`` (an ``OSError``).
    """
    if tolerance is not None:
        tolerance = float(tolerance)
        if not tolerance >= 0:
            raise ValueError(f"tolerance must be a number >= 0, got {tolerance}")
    first, second = pair(a, b)
    if first.shape[0] * first.shape[1] > MAX_PIXELS:
        raise ImageError(f"{first.shape[1]} x {first.shape[0]} px: more than {MAX_PIXELS:,} pixels to compare")
    mask_a = masks(first, background)
    mask_b = masks(second, background)
    difference = channel_difference(first, second)
    both = mask_a & mask_b
    shared = difference[both]
    if shared.size:
        mean, p95 = float(shared.mean()), float(np.percentile(shared, 95))
    else:
        mean = p95 = 0.0
    return Comparison(
        silhouette_pixels=int(np.count_nonzero(mask_a ^ mask_b)),
        silhouette_hausdorff_px=hausdorff(outline(mask_a), outline(mask_b)),
        shading_mean=mean,
        shading_p95=p95,
        differing_pixels=int(np.count_nonzero(difference > DIFF_LEVELS)),
        total_pixels=int(mask_a.size),
        tolerance=tolerance,
    )


def masks(rgba, background=None) -> np.ndarray:
    """The silhouette: ``(h, w) bool``, pixels that differ from the background
    by more than :data:`MASK_LEVELS` levels in some channel.

    ``background`` is ``(r, g, b)`` (opaque), ``(r, g, b, a)``, or a colour
    string (``'#rrggbb'``, ``'#rgb'``, ``'rgb(r, g, b)'``, a CSS name); by
    default the most common colour of the picture's border.
    """
    pixels = _premultiplied(as_rgba(rgba))
    colour = border_colour(pixels) if background is None else _premultiplied(background_rgba(background))
    return np.any(np.abs(pixels - colour) > MASK_LEVELS, axis=-1)


def background_rgba(background) -> np.ndarray:
    """A background colour as ``(4,) uint8`` RGBA (opaque unless given an alpha)."""
    if isinstance(background, str):
        from .colors import parse_color
        try:
            rgb = parse_color(background, "background")
        except ValueError as error:
            raise ValueError(str(error)) from None
        return np.array([*rgb, 255], np.uint8)
    values = np.asarray(background)
    if values.shape not in ((3,), (4,)) or not np.issubdtype(values.dtype, np.number):
        raise ValueError(f"background: must be (r, g, b), (r, g, b, a) or a colour string, got {background!r}")
    if not (np.all(np.isfinite(values)) and np.all((values >= 0) & (values <= 255))
            and np.all(values == np.round(values))):
        raise ValueError(f"background: levels must be whole numbers from 0 to 255, got {background!r}")
    if values.shape == (3,):
        values = np.append(values, 255)
    return values.astype(np.uint8)


def border_colour(rgba: np.ndarray) -> np.ndarray:
    """The most common colour of the picture's border (first and last rows
    and columns), ties going to the smallest packed RGBA value."""
    h, w = rgba.shape[:2]
    if h == 0 or w == 0:
        return np.zeros(4, rgba.dtype)
    edge = np.concatenate([rgba[0], rgba[-1], rgba[:, 0], rgba[:, -1]]).astype(np.int64)
    packed = ((edge[:, 0] * 256 + edge[:, 1]) * 256 + edge[:, 2]) * 256 + edge[:, 3]
    values, counts = np.unique(packed, return_counts=True)
    best = values[np.argmax(counts)]
    return np.array([(best >> shift) & 255 for shift in (24, 16, 8, 0)], dtype=rgba.dtype)


def channel_difference(a, b) -> np.ndarray:
    """``(h, w) int`` largest absolute channel difference (premultiplied RGBA)."""
    a, b = as_rgba(a), as_rgba(b)
    if a.shape != b.shape:
        raise ImageError(f"cannot compare pictures of different sizes: {_size(a)} and {_size(b)}")
    return np.abs(_premultiplied(a) - _premultiplied(b)).max(axis=-1)


def _premultiplied(rgba: np.ndarray) -> np.ndarray:
    """RGBA as int16 with the colour premultiplied by alpha (rounded); opaque pixels unchanged."""
    values = rgba.astype(np.int32)
    alpha = values[..., 3:4]
    colour = (values[..., :3] * alpha + 127) // 255
    return np.concatenate([colour, alpha], axis=-1).astype(np.int16)


def outline(mask: np.ndarray) -> np.ndarray:
    """Mask pixels with a non-mask 4-neighbour; beyond the picture counts as non-mask."""
    mask = np.asarray(mask, dtype=bool)
    padded = np.pad(mask, 1, constant_values=False)
    inner = (padded[:-2, 1:-1] & padded[2:, 1:-1] & padded[1:-1, :-2] & padded[1:-1, 2:])
    return mask & ~inner


def hausdorff(a: np.ndarray, b: np.ndarray) -> float:
    """Exact Hausdorff distance (px) between two pixel sets given as bool masks.

    0 when both are empty, ``inf`` when exactly one is.
    """
    a, b = np.asarray(a, dtype=bool), np.asarray(b, dtype=bool)
    has_a, has_b = bool(a.any()), bool(b.any())
    if not (has_a or has_b):
        return 0.0
    if has_a != has_b:
        return math.inf
    to_a, to_b = distance_transform(a), distance_transform(b)
    return float(max(to_b[a].max(), to_a[b].max()))


def distance_transform(features: np.ndarray) -> np.ndarray:
    """Exact Euclidean distance (px) from every pixel to the nearest ``True`` pixel.

    Felzenszwalb and Huttenlocher's two passes of the 1D squared distance
    transform (the lower envelope of parabolas), first down the columns, then
    along the rows, each vectorised over all columns or rows at once.
    ``inf`` everywhere when there is no feature pixel.
    """
    features = np.asarray(features, dtype=bool)
    if features.ndim != 2:
        raise ValueError(f"distance_transform needs a 2D mask, got shape {features.shape}")
    if features.size == 0 or not features.any():
        return np.full(features.shape, np.inf)
    columns = _squared_distance_1d(np.where(features, 0.0, np.inf).T).T
    return np.sqrt(_squared_distance_1d(columns))


def _squared_distance_1d(f: np.ndarray) -> np.ndarray:
    """``d[r, q] = min_p (q - p)^2 + f[r, p]`` along each row of ``f`` (``inf``: no point).

    The lower envelope of the parabolas rooted at ``(p, f[r, p])``, built
    left to right for all rows at once: ``v[r, :k[r] + 1]`` are the envelope's
    parabolas and ``z[r, i]`` where parabola ``i`` takes over. Infinite
    entries never join it. Every value is an integer, exact in float64, so
    the result is exact: an intersection rounded across an integer q only
    happens where both parabolas agree at q.
    """
    m, n = f.shape
    finite = np.isfinite(f)
    v = np.zeros((m, n), dtype=np.int64)
    z = np.full((m, n + 1), np.inf)
    z[:, 0] = -np.inf
    k = np.full(m, -1, dtype=np.int64)          # -1: no parabola yet
    for q in range(n):
        rows = np.flatnonzero(finite[:, q])
        if rows.size == 0:
            continue
        first = k[rows] < 0
        k[rows[first]] = 0
        v[rows[first], 0] = q
        rows = rows[~first]
        if rows.size == 0:
            continue
        lifted = f[rows, q] + q * q
        top = k[rows]
        start = np.empty(rows.size)
        todo = np.arange(rows.size)
        while todo.size:                        # pop the parabolas the new one hides
            r, t = rows[todo], top[todo]
            p = v[r, t]
            s = (lifted[todo] - (f[r, p] + p * p)) / (2.0 * (q - p))
            start[todo] = s
            hidden = s <= z[r, t]               # z[:, 0] = -inf: the first one never pops
            todo = todo[hidden]
            top[todo] -= 1
        top += 1
        k[rows] = top
        v[rows, top] = q
        z[rows, top] = start
    # Parabola of each q: how many take-over points lie below q (searchsorted
    # on all rows at once, each row shifted into its own range).
    z[np.arange(n + 1)[None, :] > k[:, None]] = np.inf   # drop entries of popped parabolas
    span = n + 3
    offsets = np.arange(m)[:, None] * span
    starts = np.clip(z[:, 1:], -1, n + 1) + offsets
    queries = np.arange(n)[None, :] + offsets
    index = np.searchsorted(starts.ravel(), queries.ravel(), side="left").reshape(m, n) - np.arange(m)[:, None] * n
    rows = np.arange(m)[:, None]
    p = v[rows, index]
    d = (np.arange(n)[None, :] - p) ** 2 + f[rows, p]
    d[k < 0] = np.inf
    return d


# --------------------------------------------------------------------------
# The exactness oracle: a z-buffer of the same planar facets
#
# Shared by the tests (tests/helpers.py imports it) and ``svgfacets bench``.


def pixel_candidates(polygons, width, height, pad=0):
    """Every (facet, pixel) pair whose pixel meets the facet's bounding box.

    Returns ``(facet, px, py)``, three int arrays of the same length.
    """
    low = np.floor(polygons.min(axis=1)).astype(int) - pad
    high = np.ceil(polygons.max(axis=1)).astype(int) + pad
    low = np.clip(low, 0, [width, height])
    high = np.clip(high, 0, [width, height])
    span = np.maximum(high - low, 0)
    counts = span[:, 0] * span[:, 1]
    facet = np.repeat(np.arange(len(polygons)), counts)
    offset = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
    px = low[facet, 0] + offset % np.maximum(span[facet, 0], 1)
    py = low[facet, 1] + offset // np.maximum(span[facet, 0], 1)
    return facet, px, py


def edge_values(polygons, facet, points):
    """Edge functions ``(m, k)`` of each point against its facet's edges, >= 0 inside."""
    start = polygons[facet]
    end = np.roll(polygons, -1, axis=1)[facet]
    x, y = polygons[..., 0], polygons[..., 1]
    sign = np.sign((x * np.roll(y, -1, axis=1) - np.roll(x, -1, axis=1) * y).sum(axis=1))[facet]
    edge = end - start
    rel = points[:, None, :] - start
    return sign[:, None] * (edge[..., 0] * rel[..., 1] - edge[..., 1] * rel[..., 0])


def erode(mask, steps=1):
    """Binary erosion by the 3 x 3 square, ``steps`` times (edges count as outside)."""
    for _ in range(steps):
        padded = np.pad(mask, 1, constant_values=False)
        out = np.ones_like(mask)
        for dy in range(3):
            for dx in range(3):
                out &= padded[dy:dy + mask.shape[0], dx:dx + mask.shape[1]]
        mask = out
    return mask


def zbuffer(polygons, depths, width, height, factor=4):
    """Nearest facet at each of ``factor`` x ``factor`` samples per pixel.

    Parameters
    ----------
    polygons : (n, k, 2) float, screen px (convex, planar facets)
    depths : (n, k) float, depth of each corner (larger = farther)

    Returns ``(h * factor, w * factor) int``: facet index, -1 for none.
    Depth is interpolated on each facet's plane, an affine function of the
    screen position under the parallel projection; equal depths keep the
    lower index.
    """
    big = polygons * factor
    w, h = width * factor, height * factor
    best = np.full(h * w, np.inf)
    winner = np.full(h * w, -1, dtype=np.int64)
    plane = depth_planes(big, depths)
    for chunk in np.array_split(np.arange(len(big)), max(1, len(big) // 3000)):
        part = big[chunk]
        facet, px, py = pixel_candidates(part, w, h)
        points = np.stack([px + 0.5, py + 0.5], axis=1)
        inside = np.all(edge_values(part, facet, points) >= 0, axis=1)
        index, px, py = chunk[facet[inside]], px[inside], py[inside]
        depth = plane[index, 0] * (px + 0.5) + plane[index, 1] * (py + 0.5) + plane[index, 2]
        flat = py * w + px
        order = np.lexsort((index, depth, flat))
        flat, depth, index = flat[order], depth[order], index[order]
        first = np.r_[True, flat[1:] != flat[:-1]]
        flat, depth, index = flat[first], depth[first], index[first]
        better = depth < best[flat]
        best[flat[better]] = depth[better]
        winner[flat[better]] = index[better]
    return winner.reshape(h, w)


def depth_planes(polygons, depths):
    """(n, 3) coefficients a, b, c with depth = a u + b v + c on each facet.

    Least squares over the corners: exact for planar facets, and a repeated
    corner does no harm.
    """
    u, v = polygons[..., 0], polygons[..., 1]
    design = np.stack([u, v, np.ones_like(u)], axis=-1)
    normal = np.einsum("nki,nkj->nij", design, design)
    right = np.einsum("nki,nk->ni", design, depths)
    return np.linalg.solve(normal, right[..., None])[..., 0]


def wrong_pixels_against_zbuffer(scene, scale=1, factor=4):
    """Pixels whose colour is not that of the nearest facet, away from edges.

    The facets are the render's own visible ones (:func:`svgfacets.render.draw_list`).
    A pixel counts when all its ``factor**2`` samples see the same facet and
    its 8 neighbours do too (the 1 px band around edges is left out); it is
    wrong when its cairosvg colour differs from that facet's colour by more
    than 2 levels in some channel. Returns ``(wrong, checked)``.
    """
    from .raster import rasterize
    from .render import draw_list, render

    screen, rgb, _, depth = draw_list(scene)
    width, height = scene.canvas.width * scale, scene.canvas.height * scale
    winner = zbuffer(screen * scale, depth, width, height, factor)
    blocks = winner.reshape(height, factor, width, factor)
    first = blocks[:, 0, :, 0]
    uniform = np.all(blocks == first[:, None, :, None], axis=(1, 3)) & (first >= 0)
    same_as_neighbours = uniform.copy()
    padded = np.pad(first, 1, constant_values=-2)
    for dy in range(3):
        for dx in range(3):
            same_as_neighbours &= padded[dy:dy + height, dx:dx + width] == first
    checked = erode(uniform, 1) & same_as_neighbours
    raster = rasterize(render(scene), scale=scale)[..., :3].astype(int)
    expected = np.asarray(rgb, dtype=int)[np.maximum(first, 0)]
    wrong = checked & np.any(np.abs(raster - expected) > 2, axis=-1)
    return int(wrong.sum()), int(checked.sum())


# --------------------------------------------------------------------------
# Inputs


def as_rgba(image) -> np.ndarray:
    """An ``(h, w, 4) uint8`` array from an ``(h, w, 3)`` or ``(h, w, 4)`` array of levels."""
    array = np.asarray(image)
    if array.ndim != 3 or array.shape[2] not in (3, 4):
        raise ImageError(f"a picture must be an (h, w, 4) RGBA or (h, w, 3) RGB array, got shape {array.shape}")
    if array.dtype != np.uint8:
        if not np.issubdtype(array.dtype, np.number) or array.size and (
                not np.all(np.isfinite(array)) or array.min() < 0 or array.max() > 255):
            raise ImageError(f"a picture's levels must be numbers from 0 to 255 (dtype {array.dtype})")
        array = np.rint(array).astype(np.uint8)
    if array.shape[2] == 3:
        array = np.concatenate([array, np.full(array.shape[:2] + (1,), 255, np.uint8)], axis=-1)
    return array


def pair(a, b) -> tuple[np.ndarray, np.ndarray]:
    """Both pictures as RGBA arrays of one size (see :func:`compare` for the rules)."""
    first, second = _source(a, "A"), _source(b, "B")
    image_a = first.raster()
    image_b = second.raster()
    if image_a.shape != image_b.shape:
        if second.svg is not None:
            image_b = second.raster(image_a.shape[1], image_a.shape[0])
        elif first.svg is not None:
            image_a = first.raster(image_b.shape[1], image_b.shape[0])
        else:
            raise ImageError(f"cannot compare pictures of different sizes: {first.name} is {_size(image_a)}, "
                             f"{second.name} is {_size(image_b)}")
    return image_a, image_b


def load_image(source, width: int | None = None, height: int | None = None) -> np.ndarray:
    """One picture as ``(h, w, 4) uint8``: an array, SVG text or bytes, PNG
    bytes, or the path of an SVG or PNG file (SVGs at ``width`` x ``height``
    when given, else at their own size)."""
    return _source(source, "picture").raster(width, height)


def _size(image: np.ndarray) -> str:
    return f"{image.shape[1]} x {image.shape[0]} px"


class _Source:
    """A named input: an SVG to rasterise at any size, or a fixed raster."""

    def __init__(self, name: str, svg: bytes | None = None, image: np.ndarray | None = None):
        self.name, self.svg, self.image = name, svg, image

    def raster(self, width: int | None = None, height: int | None = None) -> np.ndarray:
        if self.svg is None:
            return self.image
        return _rasterize(self.svg, self.name, width, height)


def _source(value, label: str) -> _Source:
    if isinstance(value, np.ndarray):
        return _Source(f"{label} (array)", image=as_rgba(value))
    if isinstance(value, (bytes, bytearray, memoryview)):
        data = bytes(value)
        if data.startswith(PNG_SIGNATURE):
            return _Source(f"{label} (PNG bytes)", image=decode_png(data, f"{label} (PNG bytes)"))
        return _Source(f"{label} (SVG bytes)", svg=_svg_bytes(data, f"{label} (SVG bytes)"))
    if isinstance(value, str) and value.lstrip().startswith("<"):
        return _Source(f"{label} (SVG text)", svg=_svg_bytes(value.encode("utf-8"), f"{label} (SVG text)"))
    if isinstance(value, (str, os.PathLike)):
        path = Path(value)
        if path.is_dir():
            raise ImageError(f"{path}: is a directory, not an SVG or PNG file")
        data = path.read_bytes()            # OSError (FileNotFoundError, ...) for the caller
        if data.startswith(PNG_SIGNATURE):
            return _Source(str(path), image=decode_png(data, str(path)))
        return _Source(str(path), svg=_svg_bytes(data, str(path)))
    if isinstance(value, (list, tuple)):
        return _Source(f"{label} (array)", image=as_rgba(np.asarray(value)))
    raise ImageError(f"{label}: expected an RGBA array, SVG text or bytes, or a path, got {type(value).__name__}")


def _svg_bytes(data: bytes, name: str) -> bytes:
    """``data`` if it starts as an SVG document (an ``<svg>`` root element).

    Only the document's start is parsed here (defusedxml, as cairosvg uses:
    no entity expansion); errors further on surface when it is rasterised.
    """
    if not data.strip():
        raise ImageError(f"{name}: is empty, not an SVG file")
    import io

    from defusedxml.ElementTree import iterparse
    try:
        for _, element in iterparse(io.BytesIO(data), events=("start",)):
            tag = str(element.tag).rsplit("}", 1)[-1]
            size = [_px(element.get(key)) for key in ("width", "height")]
            break
        else:                                   # pragma: no cover - a document has a root
            tag = ""
    except Exception as error:               # expat parse errors, refused entities and DTDs
        reason = str(error).splitlines()[0] if str(error) else type(error).__name__
        raise ImageError(f"{name}: not an SVG or PNG file ({reason})") from None
    if tag != "svg":
        raise ImageError(f"{name}: not an SVG file (its root element is <{tag}>, not <svg>)")
    if None not in size and size[0] * size[1] > MAX_PIXELS:
        raise ImageError(f"{name}: {size[0]:g} x {size[1]:g} px is more than {MAX_PIXELS:,} pixels to compare")
    return data


def _px(value) -> float | None:
    """A root ``width``/``height`` in px when it is a plain number (or ``...px``)."""
    try:
        return float(str(value).strip().removesuffix("px"))
    except ValueError:
        return None


def _rasterize(data: bytes, name: str, width: int | None, height: int | None) -> np.ndarray:
    from .raster import rasterize
    try:
        image = rasterize(data, width=width, height=height)
    except MemoryError:
        raise ImageError(f"{name}: too large to rasterise") from None
    except Exception as error:                # cairo and cairosvg errors: one line, the file named
        reason = str(error).splitlines()[0] if str(error) else type(error).__name__
        raise ImageError(f"{name}: cannot be rasterised ({reason})") from None
    if image.shape[0] * image.shape[1] == 0:
        raise ImageError(f"{name}: rasterises to an empty picture ({_size(image)})")
    return image


# --------------------------------------------------------------------------
# The visual diff


def diff_image(a, b) -> np.ndarray:
    """A picture of where ``b`` differs from ``a``: ``(h, w, 4) uint8``, opaque.

    A dimmed grey copy of ``a`` (its luminance, mapped to 48..176), with
    every pixel that differs by more than :data:`DIFF_LEVELS` levels in pure
    red, from rgb(128, 0, 0) for a small difference to rgb(255, 0, 0) for
    64 levels or more. Takes whatever :func:`compare` takes.
    """
    first, second = pair(a, b)
    difference = channel_difference(first, second)
    colour = _premultiplied(first)[..., :3].astype(np.float64)
    luminance = colour @ np.array([0.299, 0.587, 0.114])
    grey = np.rint(48 + luminance * (128 / 255)).astype(np.uint8)
    out = np.empty(first.shape, np.uint8)
    out[..., 0] = out[..., 1] = out[..., 2] = grey
    out[..., 3] = 255
    hot = difference > DIFF_LEVELS
    red = np.rint(128 + 127 * np.minimum(difference, 64) / 64).astype(np.uint8)
    out[hot, 0] = red[hot]
    out[hot, 1] = 0
    out[hot, 2] = 0
    return out


# --------------------------------------------------------------------------
# PNG, with the standard library


def encode_png(rgba) -> bytes:
    """PNG bytes of an ``(h, w, 4)`` (or ``(h, w, 3)``) uint8 array: 8-bit
    RGBA, filter 0 on every row, zlib level 6."""
    image = as_rgba(rgba)
    h, w = image.shape[:2]
    if h == 0 or w == 0:
        raise ImageError(f"a PNG needs at least one pixel, got {w} x {h}")
    raw = np.zeros((h, 1 + 4 * w), np.uint8)          # column 0: filter type 0 (None)
    raw[:, 1:] = image.reshape(h, 4 * w)
    header = struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0)
    return PNG_SIGNATURE + _chunk(b"IHDR", header) + _chunk(b"IDAT", zlib.compress(raw.tobytes(), 6)) + _chunk(b"IEND", b"")


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def write_png(path, rgba) -> Path:
    """Write ``rgba`` as a PNG file, atomically (:func:`svgfacets.writer.write_atomic`)."""
    from .writer import write_atomic
    target = Path(path)
    write_atomic(target, encode_png(rgba))
    return target


def read_png(path) -> np.ndarray:
    """An ``(h, w, 4) uint8`` array from an 8-bit RGB or RGBA PNG file."""
    path = Path(path)
    return decode_png(path.read_bytes(), str(path))


_COLOUR_TYPES = {0: "greyscale", 2: "RGB", 3: "palette", 4: "greyscale with alpha", 6: "RGBA"}


def decode_png(data: bytes, name: str = "PNG") -> np.ndarray:
    """Decode an 8-bit RGB or RGBA, non-interlaced PNG (filters 0 to 4).

    Anything else (palette, greyscale, 16-bit, interlaced, a bad checksum or
    truncated data) raises :class:`ImageError` naming ``name`` and the reason.
    """
    data = bytes(data)
    if not data.startswith(PNG_SIGNATURE):
        raise ImageError(f"{name}: not a PNG file (no PNG signature)")
    position, header, idat = len(PNG_SIGNATURE), None, []
    while True:
        if position + 8 > len(data):
            raise ImageError(f"{name}: truncated PNG (no IEND chunk)")
        length, kind = struct.unpack(">I4s", data[position:position + 8])
        body = data[position + 8:position + 8 + length]
        crc = data[position + 8 + length:position + 12 + length]
        if len(body) != length or len(crc) != 4:
            raise ImageError(f"{name}: truncated PNG (chunk {kind!r} is cut short)")
        if struct.unpack(">I", crc)[0] != zlib.crc32(kind + body) & 0xFFFFFFFF:
            raise ImageError(f"{name}: corrupt PNG (bad checksum in chunk {kind.decode('latin-1')!r})")
        position += 12 + length
        if header is None and kind != b"IHDR":
            raise ImageError(f"{name}: corrupt PNG (IHDR is not the first chunk)")
        if kind == b"IHDR":
            if length != 13 or header is not None:
                raise ImageError(f"{name}: corrupt PNG (bad IHDR chunk)")
            header = struct.unpack(">IIBBBBB", body)
            _check_header(header, name)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
        elif kind != b"PLTE" and not kind[0] & 0x20:   # a critical chunk this decoder does not know
            raise ImageError(f"{name}: unsupported PNG (critical chunk {kind.decode('latin-1')!r})")
    width, height, _, colour_type = header[:4]
    channels = 3 if colour_type == 2 else 4
    expected = height * (1 + width * channels)
    inflater = zlib.decompressobj()
    try:
        raw = inflater.decompress(b"".join(idat), expected + 1)
    except zlib.error as error:
        raise ImageError(f"{name}: corrupt PNG ({error})") from None
    if len(raw) != expected:
        raise ImageError(f"{name}: corrupt PNG ({len(raw):,} bytes of pixel data, expected {expected:,})")
    rows = np.frombuffer(raw, np.uint8).reshape(height, 1 + width * channels)
    filters = rows[:, 0]
    if filters.max() > 4:
        raise ImageError(f"{name}: corrupt PNG (filter type {int(filters.max())} on row "
                         f"{int(np.argmax(filters > 4))})")
    pixels = _unfilter(rows[:, 1:].reshape(height, width, channels), filters)
    return as_rgba(pixels)


def _check_header(header, name: str) -> None:
    width, height, depth, colour_type, compression, filtering, interlace = header
    if depth != 8 or colour_type not in (2, 6):
        kind = _COLOUR_TYPES.get(colour_type, f"colour type {colour_type}")
        raise ImageError(f"{name}: unsupported PNG ({depth}-bit {kind}); only 8-bit RGB and RGBA are read")
    if interlace != 0:
        raise ImageError(f"{name}: unsupported PNG (interlaced); only non-interlaced PNGs are read")
    if compression != 0 or filtering != 0:
        raise ImageError(f"{name}: corrupt PNG (unknown compression or filter method)")
    if width == 0 or height == 0:
        raise ImageError(f"{name}: corrupt PNG (size {width} x {height})")
    if width * height > MAX_PIXELS:
        raise ImageError(f"{name}: {width} x {height} px is more than {MAX_PIXELS:,} pixels")


def _unfilter(filtered: np.ndarray, filters: np.ndarray) -> np.ndarray:
    """Undo the PNG row filters (None, Sub, Up, Average, Paeth).

    Pixel (y, x) depends on (y, x-1), (y-1, x) and (y-1, x-1) only, so every
    anti-diagonal ``x + y = d`` is reconstructed at once from the previous
    two: ``h + w - 1`` vectorised steps whatever the filters are.
    """
    h, w, channels = filtered.shape
    if not filters.any():
        return filtered.copy()
    if np.all(filters != 1) and np.all(filters != 3) and np.all(filters != 4):
        # None and Up only: a running sum down the columns, restarted at None rows.
        out = filtered.astype(np.int64)
        for y in range(1, h):
            if filters[y] == 2:
                out[y] = (out[y] + out[y - 1]) & 255
        return out.astype(np.uint8)
    out = np.zeros((h + 1, w + 1, channels), np.int32)        # a zero row above, a zero column left
    source = filtered.astype(np.int32)
    kind = filters.astype(np.int64)
    for d in range(h + w - 1):
        y = np.arange(max(0, d - w + 1), min(h, d + 1))
        x = d - y
        left, up, corner = out[y + 1, x], out[y, x + 1], out[y, x]
        f = kind[y][:, None]
        estimate = left + up - corner
        pa, pb, pc = np.abs(estimate - left), np.abs(estimate - up), np.abs(estimate - corner)
        paeth = np.where((pa <= pb) & (pa <= pc), left, np.where(pb <= pc, up, corner))
        predictor = np.select([f == 1, f == 2, f == 3, f == 4],
                              [left, up, (left + up) >> 1, paeth], default=0)
        out[y + 1, x + 1] = (source[y, x] + predictor) & 255
    return out[1:, 1:].astype(np.uint8)
