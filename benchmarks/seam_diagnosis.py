"""What the seam pixels of an SVG are: on the border, a sub-pixel polygon, or the rest.

Run from the repository root::

    python benchmarks/seam_diagnosis.py gallery/34-teapot.svg [more.svg ...] [--scales 1 2] [--fine 8]

For each SVG and scale, the seam pixels of svgfacets/measure/seams.py (32 and
8 levels) are split into

* ``border``: on the canvas's outer pixel ring;
* ``sub-pixel``: the antialiased colour lies within ``levels`` of the colours
  of a crisp raster drawn ``--fine`` times finer over the pixel's 3 x 3
  neighbourhood: a polygon thinner than a pixel, which the crisp raster at
  the pixel grid misses (it samples pixel centres), supplies the colour.
  The background showing through a shared edge (the conflation artefact)
  is never in a crisp raster, at any resolution, so is not counted here;
* ``rest``: neither; listed (x, y) for a look.

Also printed: the largest difference, over the seam pixels, between the
antialiased colour and the box-filtered fine crisp raster (the picture's
exact coverage, conflation-free).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from svgfacets.measure.seams import FINE_LEVELS, SEAM_LEVELS, crisp, over_white, seam_pixels


def diagnose(text: str, scale: float, levels: float, fine: int) -> dict:
    count, mask = seam_pixels(text, scale, levels)
    smooth = over_white(text, scale)
    h, w = mask.shape
    samples = over_white(crisp(text), scale * fine)[:h * fine, :w * fine].reshape(h, fine, w, fine, 3)
    low = np.pad(samples.min(axis=(1, 3)), ((1, 1), (1, 1), (0, 0)), mode="edge")
    high = np.pad(samples.max(axis=(1, 3)), ((1, 1), (1, 1), (0, 0)), mode="edge")
    low = np.minimum.reduce([low[dy:dy + h, dx:dx + w] for dy in range(3) for dx in range(3)])
    high = np.maximum.reduce([high[dy:dy + h, dx:dx + w] for dy in range(3) for dx in range(3)])
    within = ~np.any((smooth < low - levels) | (smooth > high + levels), axis=-1)
    border = np.zeros_like(mask)
    border[[0, -1], :] = border[:, [0, -1]] = True
    off = np.abs(smooth - samples.mean(axis=(1, 3))).max(axis=-1)[mask]
    rest = mask & ~border & ~within
    return {"count": count, "border": int((mask & border).sum()), "sub-pixel": int((mask & ~border & within).sum()),
            "rest": int(rest.sum()), "rest at": np.argwhere(rest)[:, ::-1][:12].tolist(),
            "off exact": float(off.max()) if len(off) else 0.0}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("svgs", nargs="+", type=Path)
    parser.add_argument("--scales", nargs="+", type=float, default=[1, 2])
    parser.add_argument("--fine", type=int, default=8, help="the fine crisp raster's samples per pixel and axis")
    args = parser.parse_args()
    for path in args.svgs:
        text = path.read_text()
        for scale in args.scales:
            for levels in (SEAM_LEVELS, FINE_LEVELS):
                r = diagnose(text, scale, levels, args.fine)
                print(f"{path.stem} {scale:g}x {levels}: {r['count']} = border {r['border']} + sub-pixel "
                      f"{r['sub-pixel']} + rest {r['rest']} {r['rest at'] or ''}; "
                      f"largest |antialiased - exact coverage| {r['off exact']:.0f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
