"""How much of a mesh's visible area takes the background index, by ``unlit`` rule.

For each hard mesh of svgfacets/measure/meshes.py and three light directions, the
share of the pixels inside the silhouette (a 4x z-buffer of the render's
own facets, :mod:`svgfacets.measure.oracle`) whose nearest facet has the
ramp's colour at the background index: under the seed's rule
(``unlit = "background"``) that is the background colour for the red ramp,
a hole in the silhouette; under ``"auto"`` (meshes clamp the cosine at 0)
it should be none.

    PYTHONPATH=. python benchmarks/unlit_area.py
"""

from __future__ import annotations

from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent

import numpy as np  # noqa: E402

import svgfacets  # noqa: E402
from svgfacets.measure.oracle import draw_list, zbuffer  # noqa: E402

from svgfacets.measure import meshes  # noqa: E402

LIGHTS = {"default [0, -1, 1]": (0.0, -1.0, 1.0), "side [1, -1, 0]": (1.0, -1.0, 0.0),
          "behind [1, 1, 1]": (1.0, 1.0, 1.0)}


def background_share(scene) -> float:
    """Share of the silhouette's samples whose nearest facet shows the background index's colour."""
    screen, rgb, shape, depth = draw_list(scene)
    palettes = svgfacets.prepare(scene).palettes
    winner = zbuffer(screen, depth, scene.canvas.width, scene.canvas.height, 4)
    at_background = np.all(rgb == palettes[shape, scene.light.background_index], axis=1)
    return float(at_background[winner[winner >= 0]].mean())


def main() -> None:
    print("| mesh | light | background: share of visible area | auto |")
    print("|---|---|---:|---:|")
    for name, make in meshes.SCENES.items():
        base = make()
        for label, direction in LIGHTS.items():
            shares = [background_share(base.replace(light=svgfacets.Light(direction=direction, unlit=rule)))
                      for rule in ("background", "auto")]
            print(f"| {name} | {label} | {100 * shares[0]:.1f}% | {100 * shares[1]:.1f}% |")


if __name__ == "__main__":
    main()
