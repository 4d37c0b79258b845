"""Issue 11's cause, tested: do partly hidden polygons under visible facets make the seams?

Run from the repository root (needs shapely, for this experiment only)::

    pip install shapely
    python benchmarks/seam_cause.py          # ~1 min; writes benchmarks/seam_cause.md

For each hard mesh of svgfacets/measure/meshes.py, the drawn polygons of the render
(:func:`svgfacets.measure.oracle.draw_list`: screen px, colours, drawing order) are
written as SVGs of one ``<path>`` per polygon, in that order, in variants:

* ``all``: every polygon, as the ordered list has them;
* ``all+underlay``: the same, drawn twice as svgfacets draws (svg.py): first
  stroked 0.5 px in its own colour and clipped to the silhouette, then exactly;
* ``hidden.py dropped+underlay``: the polygons that
  :func:`svgfacets.hidden.covered` finds covered left out (what the render
  does, here on the whole list on the 0.1 px grid), with the underlay;
* ``hidden dropped+underlay``: every polygon with no visible area left out
  (shapely: ``P_i - union(P_j, j > i)`` is empty), with the underlay;
* ``visible parts``: each polygon replaced by its part that nothing drawn
  after it covers (shapely: ``P_i - union(P_j, j > i)``), so nothing lies
  under anything: the exact visible map, no underlay;
* ``visible parts+underlay``: the same, with the underlay.

Seam pixels are counted by svgfacets/measure/seams.py (32 and 8 levels), and the
render's own SVG is counted too. If the underlay removes the seams of the
visible map but not those of the painter's list, the seams come from what
lies under the visible facets' shared edges: partly hidden polygons.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import shapely
from shapely.geometry import Polygon

import svgfacets
from svgfacets.colors import css_color
from svgfacets.hidden import covered
from svgfacets.measure.oracle import draw_list
from svgfacets.measure import meshes
from svgfacets.measure.seams import seam_counts

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent



UNDERLAY = 0.5      # px, as svgfacets.svg.UNDERLAY_WIDTH


def log(*parts):
    print(*parts, file=sys.stderr, flush=True)


def polygon_d(points) -> str:
    return "M" + "L".join(f"{x:.2f} {y:.2f}" for x, y in points) + "z"


def geometry_d(geometry) -> str:
    """Path data of a shapely (multi)polygon: every ring a subpath (drawn evenodd)."""
    parts = []
    for polygon in getattr(geometry, "geoms", [geometry]):
        if not isinstance(polygon, Polygon) or polygon.is_empty:
            continue
        for ring in [polygon.exterior, *polygon.interiors]:
            parts.append(polygon_d(np.asarray(ring.coords)[:-1]))
    return "".join(parts)


def document(scene, items, silhouette, underlay: bool) -> str:
    """SVG of ``items`` [(d, colour)] in order, over the canvas background."""
    w, h = scene.canvas.width, scene.canvas.height
    paths = "".join(f'<path d="{d}" fill="{c}" stroke="{c}" fill-rule="evenodd"/>' for d, c in items if d)
    head = (f'<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" '
            f'width="{w}" height="{h}" viewBox="0 0 {w} {h}">'
            f'<rect width="{w}" height="{h}" fill="{css_color(scene.canvas.background)}"/>')
    defs = f'<defs><g id="f">{paths}</g>'
    if underlay:
        defs += f'<clipPath id="s"><path d="{silhouette}" clip-rule="evenodd"/></clipPath>'
        uses = (f'<use xlink:href="#f" stroke-width="{UNDERLAY}" stroke-linejoin="round" clip-path="url(#s)"/>'
                '<use xlink:href="#f" stroke-width="0"/>')
    else:
        uses = '<use xlink:href="#f" stroke-width="0"/>'
    return head + defs + "</defs>" + uses + "</svg>"


def visible_parts(shapes):
    """``P_i - union(P_j for j > i intersecting P_i)`` for each polygon, in drawing order."""
    tree = shapely.STRtree(shapes)
    first, second = tree.query(shapes, predicate="intersects")
    later = second > first
    first, second = first[later], second[later]
    order = np.argsort(first, kind="stable")
    first, second = first[order], second[order]
    starts = np.searchsorted(first, np.arange(len(shapes) + 1))
    parts = []
    for i, shape in enumerate(shapes):
        covers = second[starts[i]:starts[i + 1]]
        parts.append(shape if len(covers) == 0 else shape.difference(shapely.union_all(shapes[covers])))
    return parts


def experiment(name, scene) -> dict:
    screen, rgb, _, _ = draw_list(scene)
    colours = ["#%02x%02x%02x" % tuple(c) for c in np.asarray(rgb).tolist()]
    shapes = np.array([shapely.make_valid(Polygon(p)) if not Polygon(p).is_valid else Polygon(p)
                       for p in screen], dtype=object)
    parts = visible_parts(shapes)
    area = np.array([p.area for p in parts])
    whole = np.array([s.area for s in shapes])
    hidden = area < 1e-6
    partly = ~hidden & (area < whole - 1e-6)
    found = covered(np.rint(screen * 10), np.ones(len(screen), bool), unit=10)
    silhouette = geometry_d(shapely.union_all(shapes))
    all_items = [(polygon_d(p), c) for p, c in zip(screen, colours)]
    kept_items = [item for item, h in zip(all_items, hidden) if not h]
    found_items = [item for item, h in zip(all_items, found) if not h]
    part_items = [(geometry_d(p), c) for p, c, h in zip(parts, colours, hidden) if not h]
    variants = {
        "render": svgfacets.render(scene),
        "all": document(scene, all_items, silhouette, False),
        "all+underlay": document(scene, all_items, silhouette, True),
        "hidden.py dropped+underlay": document(scene, found_items, silhouette, True),
        "hidden dropped+underlay": document(scene, kept_items, silhouette, True),
        "visible parts": document(scene, part_items, silhouette, False),
        "visible parts+underlay": document(scene, part_items, silhouette, True),
    }
    counts = {key: seam_counts(text) for key, text in variants.items()}
    log(name, {k: (v[32], v[8]) for k, v in counts.items()})
    return {"polygons": len(screen), "hidden": int(hidden.sum()), "missed": int((hidden & ~found).sum()),
            "partly": int(partly.sum()), "counts": counts}


def main() -> int:
    rows = {name: experiment(name, build()) for name, build in meshes.SCENES.items()}
    keys = list(next(iter(rows.values()))["counts"])
    lines = ["# Seam cause experiment (issue 11)", "",
             "Written by `python benchmarks/seam_cause.py` (its docstring says what each variant is). "
             "Seam pixels by svgfacets/measure/seams.py, as `32 levels / 8 levels`; svgfacets/measure/meshes.py scenes, 180 px.", "",
             "| mesh | polygons | fully hidden | of which hidden.py misses | partly hidden | "
             + " | ".join(keys) + " |",
             "|---|---:|---:|---:|---:|" + "---:|" * len(keys)]
    for name, row in rows.items():
        cells = " | ".join(f"{row['counts'][k][32]} / {row['counts'][k][8]}" for k in keys)
        lines.append(f"| {name} | {row['polygons']} | {row['hidden']} | {row['missed']} | {row['partly']} | {cells} |")
    text = "\n".join(lines) + "\n"
    (HERE / "seam_cause.md").write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
