"""The numbers README.md gives for colour by value, the colour bar and translucent shapes, in one run.

    PYTHONPATH=. python benchmarks/colour_by_value.py

Prints, for the gallery figures 40 to 43: bytes and paths, with and without
the colour bar, the same surface shaded by its ramp, and seam pixels by
svgfacets/measure/seams.py at 1x and 2x (32 and 8 levels); for 42, the
torus alone and the sphere opaque; and the translucency oracle
(svgfacets.measure.oracle.wrong_pixels_blended) on the scenes of
tests/test_translucency.py. Nothing is written.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

import svgfacets as sf
from svgfacets.measure.oracle import blended_zbuffer, wrong_pixels_blended
from svgfacets.measure.seams import seam_counts

GALLERY = Path(__file__).resolve().parent.parent / "gallery"


def size(scene):
    text = sf.render(scene)
    return f"{len(text.encode()):,} bytes, {text.count('<path'):,} paths"


def main() -> None:
    for name in ("40-surface-by-height", "41-surface-by-height-lit", "42-translucent-sphere", "43-values-from-a-file"):
        scene = sf.load_scene(GALLERY / f"{name}.toml")
        text = sf.render(scene)
        print(f"{name}: {size(scene)}; seams 1x {seam_counts(text)}, 2x {seam_counts(text, scale=2)}")
        if scene.colorbar is not None:
            print(f"  without the colour bar: {size(scene.replace(colorbar=None))}")
    scene = sf.load_scene(GALLERY / "40-surface-by-height.toml")
    print(f"40's surface shaded by its ramp: {size(scene.replace(colorbar=None, shapes=(sf.surface(ramp='blue'),)))}")
    scene = sf.load_scene(GALLERY / "42-translucent-sphere.toml")
    torus, sphere = scene.shapes
    print(f"42, torus alone: {size(scene.replace(shapes=(torus,)))}; "
          f"seams {seam_counts(sf.render(scene.replace(shapes=(torus,))))}")
    opaque = sphere.__class__(radius=sphere.radius, center=sphere.center, meridians=sphere.meridians,
                              parallels=sphere.parallels, ramp=sphere.ramp)
    print(f"42, sphere opaque: {size(scene.replace(shapes=(torus, opaque)))}")

    def torus_and_sphere(opacity, flat):
        red, blue = (["#c03020", "#c03020"], ["#2050ff", "#2050ff"]) if flat else ("red", "blue")
        return sf.Scene([sf.torus(steps=(24, 12), ramp=red),
                         sf.sphere(radius=0.55, meridians=24, parallels=12, ramp=blue, center=(0, 0, 0.3),
                                   opacity=opacity)], canvas=sf.Canvas(width=160, height=128))

    flat = torus_and_sphere(0.5, True)
    expected, checked = blended_zbuffer(flat)
    alone, _ = blended_zbuffer(flat.replace(shapes=flat.shapes[:1]))
    blended = checked & np.any(np.abs(expected - alone) > 8, axis=-1)
    opaque_raster = sf.rasterize(sf.render(torus_and_sphere(1, True)))[..., :3]
    print(f"oracle, one-colour torus and sphere at 0.5: wrong, checked {wrong_pixels_blended(flat)}; "
          f"{int(blended.sum()):,} blended; drawn opaque, {int(np.sum(blended & np.any(np.abs(opaque_raster - expected) > 8, axis=-1))):,} of them off by more than 8")
    alone_flat = flat.replace(shapes=flat.shapes[:1])
    print(f"oracle, the one-colour torus alone: over 2 levels {wrong_pixels_blended(alone_flat, levels=2)}, "
          f"over 3 {wrong_pixels_blended(alone_flat, levels=3)}")
    print(f"oracle, shaded: {wrong_pixels_blended(torus_and_sphere(0.5, False))}")
    two = sf.Scene([sf.torus(steps=(24, 12)),
                    sf.sphere(radius=0.45, meridians=24, parallels=12, ramp="blue", opacity=0.5, center=(0, 0, 0.3)),
                    sf.sphere(radius=0.3, meridians=24, parallels=12, ramp="green", opacity=0.7,
                              center=(-1.2, -1.2, 0.6))], canvas=sf.Canvas(width=160, height=128))
    print(f"oracle, two translucent spheres: {wrong_pixels_blended(two)}")
    box = sf.Scene([sf.box(size=(3, 3, 0.5), center=(1, 1, -0.9), opacity=0.6, ramp="gold"),
                    sf.sphere(radius=0.6, meridians=32, parallels=16)], canvas=sf.Canvas(width=120, height=120))
    print(f"oracle, translucent box behind a sphere: {wrong_pixels_blended(box)}")


if __name__ == "__main__":
    main()
