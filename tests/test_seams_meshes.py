"""Seams on hard meshes (issue 11), by the rule of svgfacets/measure/seams.py.

The rule compares cairosvg's antialiased raster with the same SVG drawn
with ``shape-rendering="crispEdges"``: a pixel more than 32 levels outside
the crisp colours of its 3 x 3 neighbourhood is a seam pixel.
"""

import re

import numpy as np
import pytest

import svgfacets
from svgfacets.measure.meshes import SCENES, triangles
from svgfacets.measure.seams import FINE_LEVELS, SEAM_LEVELS, crisp, over_white as rasterize, seam_counts, seam_pixels

SIZE = 40
HEAD = (f'<svg xmlns="http://www.w3.org/2000/svg" width="{SIZE}" height="{SIZE}">'
        f'<rect width="{SIZE}" height="{SIZE}" fill="#000000"/>')
# A square cut along its diagonal: two abutting white triangles over black.
LOWER = f"M0 0L{SIZE} 0L0 {SIZE}z"
UPPER = f"M{SIZE} 0L{SIZE} {SIZE}L0 {SIZE}z"


def two_paths():
    return HEAD + f'<path d="{LOWER}" fill="#ffffff"/><path d="{UPPER}" fill="#ffffff"/></svg>'


def one_path():
    return HEAD + f'<path d="{LOWER}{UPPER}" fill="#ffffff"/></svg>'


# --------------------------------------------------------------------------- the rule itself

def test_two_abutting_paths_seam_along_their_shared_edge():
    count, mask = seam_pixels(two_paths())
    assert mask.shape == (SIZE, SIZE)
    # The diagonal crosses one pixel per row: each of them, and nothing else.
    rows, columns = np.nonzero(mask)
    assert count == SIZE
    assert np.all(np.abs(rows + columns - (SIZE - 1)) <= 1)
    assert seam_counts(two_paths()) == {SEAM_LEVELS: SIZE, FINE_LEVELS: SIZE}


def test_one_path_has_no_seam():
    assert seam_pixels(one_path())[0] == 0
    assert seam_counts(one_path()) == {SEAM_LEVELS: 0, FINE_LEVELS: 0}


def test_a_silhouette_edge_is_no_seam():
    """Antialiasing against the background mixes colours that are next to each other."""
    text = HEAD + '<path d="M5 5L35 7L9 33z" fill="#ffffff"/></svg>'
    smooth = rasterize(text)
    assert len(np.unique(smooth[..., 0])) > 5           # the edge is antialiased
    assert seam_pixels(text)[0] == 0


def test_seams_scale_with_the_raster():
    assert seam_pixels(two_paths(), scale=2)[0] == 2 * SIZE


def test_cairosvg_honours_crisp_edges_on_the_root():
    """Antialiasing off: every pixel is exactly one of the colours drawn."""
    text = HEAD + '<path d="M5 5L35 7L9 33z" fill="#ff8000"/><path d="M35 7L30 38L9 33z" fill="#0080ff"/></svg>'
    assert crisp(text).count("crispEdges") == 1
    colours = {tuple(c) for c in rasterize(crisp(text)).reshape(-1, 3).astype(int).tolist()}
    assert colours == {(0, 0, 0), (255, 128, 0), (0, 128, 255)}
    assert crisp(crisp(text)).count("crispEdges") == 1  # replaced, not doubled


def test_crisp_edges_reach_svgfacets_uses_and_clip_paths():
    """svgfacets draws its facets through <use> and a clipPath: crisp there too."""
    scene = SCENES["crossing_tori"]()
    text = svgfacets.render(scene)
    fills = set(re.findall(r"(?:fill|stroke)[:=]\"?(#[0-9a-f]{6})", text))
    drawn = {"#%02x%02x%02x" % tuple(c) for c in rasterize(crisp(text)).reshape(-1, 3).astype(int).tolist()}
    assert len(drawn) > 10
    assert drawn <= fills


# --------------------------------------------------------------------------- the hard meshes

@pytest.mark.parametrize("name", sorted(SCENES))
def test_meshes_are_hard_and_small(name):
    scene = SCENES[name]()
    assert 500 < triangles(scene) < 5000
    assert max(scene.canvas.width, scene.canvas.height) <= 200
    # Never one closed convex shape (which culling alone orders).
    assert len(scene.shapes) > 1 or not scene.shapes[0].convex


@pytest.mark.parametrize("name", sorted(SCENES))
def test_hard_meshes_have_no_seam_pixels(name):
    count, _ = seam_pixels(svgfacets.render(SCENES[name]()))
    assert count == 0
