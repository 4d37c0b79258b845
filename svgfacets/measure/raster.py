"""Rasterising SVG text with cairosvg into numpy arrays (for checks and users)."""

from __future__ import annotations

import numpy as np


def rasterize(svg, width: int | None = None, height: int | None = None, scale: float = 1.0) -> np.ndarray:
    """Render SVG text (or bytes) to an ``(h, w, 4) uint8`` RGBA array.

    ``width``/``height`` force the output size in px; otherwise the SVG's own
    size times ``scale``. Colours are un-premultiplied (straight alpha).
    """
    try:
        from cairosvg.parser import Tree
        from cairosvg.surface import PNGSurface
    except ImportError as error:  # pragma: no cover - cairosvg is a dependency
        raise ImportError("rasterize needs cairosvg: pip install cairosvg") from error
    data = svg.encode("utf-8") if isinstance(svg, str) else bytes(svg)
    tree = Tree(bytestring=data)
    surface = PNGSurface(tree, None, 96, scale=scale, output_width=width, output_height=height)
    image = surface.cairo
    image.flush()
    h, w, stride = image.get_height(), image.get_width(), image.get_stride()
    buffer = np.frombuffer(image.get_data(), dtype=np.uint8).reshape(h, stride)[:, : 4 * w]
    bgra = buffer.reshape(h, w, 4)
    rgba = bgra[..., [2, 1, 0, 3]].astype(np.float64)
    alpha = rgba[..., 3:4]
    rgb = np.where(alpha > 0, np.rint(rgba[..., :3] * 255.0 / np.maximum(alpha, 1)), 0)
    surface.finish()
    return np.concatenate([np.clip(rgb, 0, 255), alpha], axis=-1).astype(np.uint8)
