"""svgfacets: shaded 3D facet scenes as small, seam-free SVG figures.

>>> import svgfacets
>>> scene = svgfacets.Scene([svgfacets.sphere()], ground=svgfacets.Ground())
>>> svg_text = svgfacets.render(scene)          # or render(scene, "out.svg")

The names below are loaded on first use (PEP 562): ``import svgfacets``
costs almost nothing, and ``svgfacets --version`` loads no numpy. The first
``svgfacets.Scene`` (or any other name) imports the modules that define it.
"""

import sys
import types
from importlib import import_module

__version__ = "0.1.0"

#: Each public name and the module that defines it.
_NAMES = {
    "elements": ("Axes", "Label", "Line", "Point", "curve", "label", "line", "point"),
    "figures": ("Figure", "figure"),
    "frame": ("Frame", "prepare"),
    "render": ("Stats", "render"),
    "scene": ("Animation", "Camera", "Canvas", "Colorbar", "Ground", "Light", "Scene", "load_scene", "seed_scene"),
    "shapes": ("Bezier", "Box", "Grid", "Lampshade", "Mesh", "Parametric", "Pyramids", "Revolution",
               "Revolve", "Sphere", "Surface", "Torus", "bezier", "box", "grid", "lampshade", "mesh", "parametric",
               "pyramids", "revolution", "revolve", "sphere", "surface", "teapot", "torus"),
    "validate": ("SceneError",),
    # measuring names kept at the top level, from svgfacets.measure
    "measure.metrics": ("compare",),
    "measure.raster": ("rasterize",),
    "measure.reference": ("reference",),
}
_MODULE_OF = {name: module for module, names in _NAMES.items() for name in names}


def __getattr__(name):
    module = _MODULE_OF.get(name)
    if module is None:
        raise AttributeError(f"module 'svgfacets' has no attribute {name!r}")
    value = getattr(import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_MODULE_OF))


class _Package(types.ModuleType):
    """The package module, whose ``render`` stays the function: importing the
    submodule ``svgfacets.render`` (reachable as ``sys.modules["svgfacets.render"]``)
    must not rebind the name, as the import system otherwise does."""

    def __setattr__(self, name, value):
        if name == "render" and isinstance(value, types.ModuleType):
            return
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package

__all__ = [
    "Animation", "Axes", "Bezier", "Box", "Camera", "Canvas", "Colorbar", "Figure", "Frame", "Grid", "Ground",
    "Label", "Lampshade", "Light", "Line", "Mesh", "Parametric", "Point", "Pyramids", "Revolution",
    "Revolve", "Scene", "SceneError", "Sphere", "Stats", "Surface", "Torus", "bezier", "box", "compare",
    "curve", "figure", "grid", "label", "lampshade", "line", "load_scene", "mesh", "parametric", "point",
    "prepare", "pyramids", "rasterize", "reference", "render", "revolution", "revolve", "seed_scene",
    "sphere", "surface", "teapot", "torus",
]
