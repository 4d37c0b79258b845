"""svgfacets: shaded 3D facet scenes as small, seam-free SVG figures.

>>> import svgfacets
>>> scene = svgfacets.Scene([svgfacets.sphere()], ground=svgfacets.Ground())
>>> svg_text = svgfacets.render(scene)          # or render(scene, "out.svg")
"""

__version__ = "0.1.0"

from .metrics import compare
from .raster import rasterize
from .render import render
from .scene import Camera, Canvas, Ground, Light, Scene, load_scene, seed_scene
from .shapes import (Box, Lampshade, Mesh, Pyramids, Revolution, Revolve, Sphere, Surface, Torus,
                     box, lampshade, mesh, pyramids, revolution, revolve, revolved, sphere, surface,
                     torus)
from .validate import SceneError

__all__ = [
    "Box", "Camera", "compare", "Canvas", "Ground", "Lampshade", "Mesh", "box", "mesh", "Light", "Pyramids", "Revolution", "Revolve",
    "Scene", "SceneError", "Sphere", "Surface", "Torus", "lampshade", "load_scene", "pyramids",
    "rasterize", "render", "revolution", "revolve", "revolved", "seed_scene", "sphere", "surface",
    "torus",
]
