"""Measuring svgfacets: the exact reference, picture metrics, the z-buffer
oracle, rasterising and the speed-against-error bench.

The renderer never imports this package; it imports the renderer's public
stages (:func:`svgfacets.frame.prepare`, :func:`svgfacets.ordering.arrange`,
:func:`svgfacets.render`).

* :mod:`.reference`: ray-cast exact pictures of the analytic shapes;
* :mod:`.metrics`: silhouettes, shading, Hausdorff distances, diff images, PNG files;
* :mod:`.oracle`: the z-buffer of the render's own facets, wrong-pixel counts;
* :mod:`.raster`: SVG -> RGBA arrays through cairosvg;
* :mod:`.timing`: the one interleaved timing loop;
* :mod:`.bench`: ``svgfacets bench``, the speed-against-error report.
"""

from .metrics import compare
from .raster import rasterize
from .reference import reference

__all__ = ["compare", "rasterize", "reference"]
