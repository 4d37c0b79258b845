"""svgfacets: shaded 3D facet scenes as small, seam-free SVG figures.

>>> import svgfacets
>>> scene = svgfacets.Scene([svgfacets.sphere()], ground=svgfacets.Ground())
>>> svg_text = svgfacets.render(scene)          # or render(scene, "out.svg")
"""

__version__ = "0.1.0"

from .elements import Axes, Label, Line, Point, curve, label, line, point
from .figures import Figure, figure
from .frame import Frame, prepare
from .render import Stats, render
from .scene import Animation, Camera, Canvas, Colorbar, Ground, Light, Scene, load_scene, seed_scene
from .shapes import (Bezier, Box, Grid, Lampshade, Mesh, Parametric, Pyramids, Revolution, Revolve, Sphere,
                     Surface, Torus, bezier, box, grid, lampshade, mesh, parametric, pyramids, revolution, revolve,
                     sphere, surface, teapot, torus)
from .validate import SceneError

#: Measuring names kept at the top level, imported from svgfacets.measure on first use.
_MEASURING = {"compare": "metrics", "rasterize": "raster", "reference": "reference"}


def __getattr__(name):
    if name in _MEASURING:
        from importlib import import_module
        module = import_module(f".measure.{_MEASURING[name]}", __name__)
        return getattr(module, name)
    raise AttributeError(f"module 'svgfacets' has no attribute {name!r}")


__all__ = [
    "Animation", "Axes", "Bezier", "Box", "Camera", "Canvas", "Colorbar", "Figure", "Frame", "Grid", "Ground",
    "Label", "Lampshade", "Light", "Line", "Mesh", "Parametric", "Point", "Pyramids", "Revolution",
    "Revolve", "Scene", "SceneError", "Sphere", "Stats", "Surface", "Torus", "bezier", "box", "compare",
    "curve", "figure", "grid", "label", "lampshade", "line", "load_scene", "mesh", "parametric", "point",
    "prepare", "pyramids", "rasterize", "reference", "render", "revolution", "revolve", "seed_scene",
    "sphere", "surface", "teapot", "torus",
]
