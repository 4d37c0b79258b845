"""svgfacets: shaded 3D facet scenes as small, seam-free SVG figures.

>>> import svgfacets
>>> scene = svgfacets.Scene([svgfacets.sphere()], ground=svgfacets.Ground())
>>> svg_text = svgfacets.render(scene)          # or render(scene, "out.svg")
"""

__version__ = "0.1.0"

from .raster import rasterize
from .render import render
from .scene import Camera, Canvas, Ground, Light, Scene, load_scene, seed_scene
from .shapes import Sphere, Torus, sphere, torus
from .validate import SceneError

__all__ = [
    "Camera", "Canvas", "Ground", "Light", "Scene", "SceneError", "Sphere", "Torus",
    "load_scene", "rasterize", "render", "seed_scene", "sphere", "torus",
]
